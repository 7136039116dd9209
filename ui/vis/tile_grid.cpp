#include "vis/tile_grid.h"

#include <algorithm>
#include <cmath>

namespace scr::ui {

TileGrid fit_tile_grid(const TileGridSpace& s) {
  TileGrid best;
  best.tile_width = -1;
  const int tiles = std::max(1, s.tiles);
  for (int columns = tiles; columns >= 1; --columns) {
    const int rows = (tiles + columns - 1) / columns;
    const float by_width = (s.width - s.spacing_x * (columns - 1)) / columns;
    const float by_height = ((s.height - s.spacing_y * (rows - 1)) / rows - s.extra_height) / s.aspect;
    const float w = std::floor(std::min({by_width, by_height, s.max_tile_width}));
    if (w > best.tile_width) best = {columns, w, 0};
  }
  best.tile_width = std::max(best.tile_width, s.min_tile_width);
  best.tile_height = std::floor(best.tile_width * s.aspect);
  return best;
}

}  // namespace scr::ui
