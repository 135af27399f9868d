#pragma once

/// The field parsing that the result folder's CSV readers (frames.csv, loops.csv) share: one
/// record per line, comma-separated, no quoting; every error names the file and line.

#include <cstdint>
#include <string>
#include <vector>

namespace rgbdlab::eval::csv {

/// Calls line_body(line_number, line) for every non-empty line of `text` in order, numbered from
/// 1 and without a trailing '\r'.
template <typename LineBody>
void ForEachLine(const std::string& text, const LineBody& line_body) {
  size_t start = 0;
  int line_number = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) line_body(line_number, line);
  }
}

/// The fields of a record line with exactly `columns` fields, else Fail() naming the count.
std::vector<std::string> SplitRecord(const std::string& line,
                                     size_t columns,
                                     const std::string& where,
                                     int line_number);

/// The comma-separated fields of `line` (an empty line gives one empty field).
std::vector<std::string> SplitFields(const std::string& line);

/// Throws std::invalid_argument "where:line: what".
[[noreturn]] void Fail(const std::string& where, int line, const std::string& what);

/// The whole of `text` as a double, else Fail() with `column "text" is not a number`.
double ParseDouble(const std::string& text, const char* column, const std::string& where, int line);

/// The whole of `text` as an int, else Fail() with `column "text" is not an integer`.
int ParseInt(const std::string& text, const char* column, const std::string& where, int line);

/// The whole of `text` as a non-negative 64-bit integer, else Fail() naming the column.
std::uint64_t ParseIndex(const std::string& text,
                         const char* column,
                         const std::string& where,
                         int line);

}  // namespace rgbdlab::eval::csv
