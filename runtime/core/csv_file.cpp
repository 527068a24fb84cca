#include "runtime/core/csv_file.hpp"

#include <fstream>
#include <sstream>

namespace imp {

Result<std::vector<CsvRow>> readCsvRows(std::istream& in, const std::string& path, std::string_view header) {
  std::string line;
  if (!std::getline(in, line) || line != header)
    return fail(ErrorCode::InvalidArgument, path + ":1: expected the header '" + std::string(header) + "'");
  std::vector<CsvRow> rows;
  for (int lineNo = 2; std::getline(in, line); ++lineNo) {
    if (line.empty()) continue;
    CsvRow row;
    row.line = lineNo;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.fields.push_back(std::move(cell));
    row.last = in.peek() == std::char_traits<char>::eof();
    rows.push_back(std::move(row));
  }
  return rows;
}

Result<std::vector<CsvRow>> readCsvFile(const std::string& path, std::string_view header, std::string_view missing) {
  std::ifstream in(path);
  if (!in) return fail(ErrorCode::NotFound, path + ": " + std::string(missing));
  return readCsvRows(in, path, header);
}

}  // namespace imp
