// Small text files of datasets (split files, list files, calibration files), line by line: a leading UTF-8 byte
// order mark is dropped, CR LF and LF both end a line, '#' starts a comment to the end of its line, blank lines
// are skipped, fields are separated by spaces and tabs.
#pragma once

#include <string>
#include <vector>

namespace scr {

struct TextLine {
  int number = 0;                   // 1-based line number in the file
  std::vector<std::string> fields;  // at least one
};

// The lines of `text` that hold a field after comments are cut (core/text.h's text_lines splits the lines).
std::vector<TextLine> field_lines(const std::string& text);
// `text` without a leading UTF-8 byte order mark (EF BB BF), which some Windows editors write.
std::string without_bom(const std::string& text);

// `field` as a finite number (strtod, the whole field); otherwise throws scr::Error("<where>: <what> must be a
// number, found '<field>'").
double parse_finite(const std::string& field, const std::string& where, const std::string& what);

}  // namespace scr
