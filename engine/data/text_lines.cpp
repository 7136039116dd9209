#include "data/text_lines.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/error.h"

namespace scr {

std::string without_bom(const std::string& text) {
  return text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? text.substr(3) : text;
}

std::vector<TextLine> text_lines(const std::string& text) {
  std::vector<TextLine> out;
  std::istringstream in(without_bom(text));
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    TextLine t;
    t.number = number;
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
