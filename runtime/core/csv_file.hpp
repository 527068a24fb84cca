#pragma once
// Files of comma-separated rows under a fixed header line (a scene capture's poses.csv,
// a recording's index.csv and inputs.csv): one reader, so that each checks its header,
// skips blank lines and names "path:line" in its errors alike.
#include <charconv>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "hal/result.hpp"

namespace imp {

struct CsvRow {
  int line = 0;                     // in the file, from 1 (the header): for "path:line"
  std::vector<std::string> fields;  // split at each comma; an empty last field is dropped
  bool last = false;                // nothing follows it: a run killed mid-write tears only this row
};

// The rows after the header; `path:1: expected the header '...'` when the first line is
// not `header`. `path` only names the file in the error.
Result<std::vector<CsvRow>> readCsvRows(std::istream& in, const std::string& path, std::string_view header);
// The same from the file at `path`; NotFound "path: <missing>" when it cannot be opened.
Result<std::vector<CsvRow>> readCsvFile(const std::string& path, std::string_view header, std::string_view missing);

// One number of a row: the whole field or nothing.
template <class Number>
bool parseCsvField(const std::string& text, Number& out) {
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

}  // namespace imp
