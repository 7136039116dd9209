#include "data/text_lines.h"

#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "core/text.h"

namespace scr {

std::string without_bom(const std::string& text) {
  return text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? text.substr(3) : text;
}

std::vector<TextLine> field_lines(const std::string& text) {
  std::vector<TextLine> out;
  const std::vector<std::string> lines = text_lines(without_bom(text));
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string line = lines[i].substr(0, lines[i].find('#'));
    TextLine t;
    t.number = static_cast<int>(i) + 1;
    std::string cur;
    for (char c : line + ' ') {
      if (c == ' ' || c == '\t' || c == '\r') {
        if (!cur.empty()) t.fields.push_back(std::move(cur)), cur.clear();
      } else {
        cur.push_back(c);
      }
    }
    if (!t.fields.empty()) out.push_back(std::move(t));
  }
  return out;
}

double parse_finite(const std::string& field, const std::string& where, const std::string& what) {
  const char* s = field.c_str();
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (field.empty() || end == s || *end != '\0' || !std::isfinite(v))
    fail(where, what + " must be a finite number, found '" + field + "'");
  return v;
}

}  // namespace scr
