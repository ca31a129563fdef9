// A numeric CSV file as a table: a header of column names and rows of numbers, with errors that
// name the file, the line and the column. For LatentWalk's own output files read back (sim.csv);
// not a general CSV reader (no quoting, numbers only).
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace lw {

struct CsvError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CsvTable {
  std::string origin;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  // The index of a column; throws CsvError naming the file when it is missing.
  int column(const std::string& name) const;
  // The index of a column, or -1 (for columns later versions of a file added).
  int findColumn(const std::string& name) const;
};

CsvTable parseCsvTable(const std::string& text, const std::string& origin);
// The table as CSV text: the header, then each row at `significant_digits` (an integer value
// prints as one: 3, not 3.00000000).
std::string csvText(const CsvTable& table, int significant_digits);
CsvTable readCsvTable(const std::string& path);

}  // namespace lw
