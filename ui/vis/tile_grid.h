// How the Images panel lays out its tiles without ImGui (ui/panels/images_panel.cpp draws them): the number of
// columns and the tile size that show every tile, whole, in the space the panel has, as large as that allows.
#pragma once

namespace scr::ui {

struct TileGridSpace {
  float width = 0, height = 0;         // the panel's content region, pixels
  float aspect = 0.75f;                // an image's height / width
  float extra_height = 0;              // what a tile holds besides its image (title, colour bar, lines below)
  float spacing_x = 0, spacing_y = 0;  // between tiles
  float max_tile_width = 1e9f;         // never larger than the image itself (1:1 stays exact)
  float min_tile_width = 32;           // below this a tile is drawn at this width whatever fits
  int tiles = 5;
};

struct TileGrid {
  int columns = 1;
  float tile_width = 0, tile_height = 0;  // the image's part of a tile
};

// Of 1 to `tiles` columns (rows = tiles / columns, rounded up), the one whose tiles, all of them fitting both
// the width and the height, are widest; ties go to more columns.
TileGrid fit_tile_grid(const TileGridSpace& space);

}  // namespace scr::ui
