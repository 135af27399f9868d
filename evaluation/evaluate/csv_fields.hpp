#pragma once

/// The field parsing that the result folder's CSV readers (frames.csv, loops.csv) share: one
/// record per line, comma-separated, no quoting; every error names the file and line.

#include <cstdint>
#include <string>
#include <vector>

namespace rgbdlab::eval::csv {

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
