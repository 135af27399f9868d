#include "evaluation/evaluate/csv_fields.hpp"

#include <charconv>
#include <stdexcept>
#include <system_error>

namespace rgbdlab::eval::csv {
namespace {

// the whole of `text` as a T, or false
template <typename T>
bool ParseWhole(const std::string& text, T* value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && end == text.data() + text.size() && !text.empty();
}

}  // namespace

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

void Fail(const std::string& where, int line, const std::string& what) {
  throw std::invalid_argument(where + ":" + std::to_string(line) + ": " + what);
}

double ParseDouble(const std::string& text,
                   const char* column,
                   const std::string& where,
                   int line) {
  double value = 0.0;
  if (!ParseWhole(text, &value)) {
    Fail(where, line, std::string(column) + " \"" + text + "\" is not a number");
  }
  return value;
}

int ParseInt(const std::string& text, const char* column, const std::string& where, int line) {
  int value = 0;
  if (!ParseWhole(text, &value)) {
    Fail(where, line, std::string(column) + " \"" + text + "\" is not an integer");
  }
  return value;
}

std::uint64_t ParseIndex(const std::string& text,
                         const char* column,
                         const std::string& where,
                         int line) {
  std::uint64_t value = 0;
  if (!ParseWhole(text, &value)) {
    Fail(where, line, std::string(column) + " \"" + text + "\" is not a non-negative integer");
  }
  return value;
}

std::vector<std::string> SplitRecord(const std::string& line,
                                     size_t columns,
                                     const std::string& where,
                                     int line_number) {
  std::vector<std::string> fields = SplitFields(line);
  if (fields.size() != columns) {
    Fail(where,
         line_number,
         "expected " + std::to_string(columns) + " comma-separated fields, got " +
             std::to_string(fields.size()));
  }
  return fields;
}

}  // namespace rgbdlab::eval::csv
