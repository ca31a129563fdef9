#include "csv_table.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "binary_io.h"

namespace lw {
namespace {
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

int CsvTable::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw CsvError(origin + ": missing column '" + name + "'");
  return int(it - columns.begin());
}

int CsvTable::findColumn(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : int(it - columns.begin());
}

std::string csvText(const CsvTable& table, int significant_digits) {
  std::ostringstream s;
  for (std::size_t c = 0; c < table.columns.size(); ++c) s << (c ? "," : "") << table.columns[c];
  s << '\n';
  s.precision(significant_digits);
  for (const std::vector<double>& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) s << ',';
      s << row[c];
    }
    s << '\n';
  }
  return s.str();
}

CsvTable parseCsvTable(const std::string& text, const std::string& origin) {
  CsvTable table;
  table.origin = origin;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.empty() || line == "\r") throw CsvError(origin + ": empty file, expected a CSV header");
  if (line.back() == '\r') line.pop_back();
  table.columns = fields(line);
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> values = fields(line);
    if (values.size() != table.columns.size())
      throw CsvError(origin + ":" + std::to_string(line_no) + ": " + std::to_string(values.size()) + " fields, the header has " +
                     std::to_string(table.columns.size()));
    std::vector<double> row(values.size());
    for (std::size_t c = 0; c < values.size(); ++c) {
      const char* begin = values[c].c_str();
      char* end = nullptr;
      errno = 0;
      row[c] = std::strtod(begin, &end);
      const bool overflow = errno == ERANGE && std::abs(row[c]) == HUGE_VAL;
      if (end == begin || *end != '\0' || overflow || !std::isfinite(row[c]))
        throw CsvError(origin + ":" + std::to_string(line_no) + ": column '" + table.columns[c] + "' is not a finite number: '" +
                       values[c] + "'");
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

CsvTable readCsvTable(const std::string& path) {
  std::string text;
  try {
    text = readWholeFile(path);
  } catch (const std::exception& e) {
    throw CsvError(e.what());
  }
  return parseCsvTable(text, path);
}

}  // namespace lw
