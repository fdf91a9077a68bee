// Plain-text tables for gnuplot: '#' comment lines ("# key = value" metadata, the key one word), then one
// comment line naming the columns with their units, then whitespace-separated rows. A file may
// hold several tables ("blocks"), separated by two blank lines, which is how gnuplot's `index`
// counts them; the figure data tables are such files, read back by column and key name.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace granseg::analysis {

struct Table {
  std::vector<std::string> comments;                      // free text lines, written as "# <line>" before the header
  std::vector<std::pair<std::string, std::string>> keys;  // written as "# key = value"
  std::vector<std::string> columns;                       // names with units, e.g. "time_s", "W_m"
  std::vector<std::vector<double>> rows;
  // The values of the named column; throws std::invalid_argument listing the columns.
  std::vector<double> column(const std::string& name, const std::string& source) const;
  bool has_column(const std::string& name) const;
  const std::string* key(const std::string& name) const;  // nullptr when absent
  // The key's value as a number; throws std::invalid_argument naming `source` and the key.
  double number(const std::string& name, const std::string& source) const;
};

// Writes to "<path>.tmp" and renames it to path, so a failed write leaves no partial table.
void write_table(const std::string& path, const Table& table);
// Reads a table written by write_table (or any file in that form). The column names are the
// last '#' line before the first row that is not "key = value". Throws std::runtime_error
// naming the file and line on unreadable input.
Table read_table(const std::string& path);
// Renders the table as text (the same bytes write_table puts in the file).
std::string format_table(const Table& table);

// Several tables in one file, each as format_table renders it, two blank lines apart.
std::string format_tables(const std::vector<Table>& tables);
void write_tables(const std::string& path, const std::vector<Table>& tables);  // whole or not at all
// Reads every block; throws std::runtime_error naming the file and line on unreadable input.
std::vector<Table> read_tables(const std::string& path);

// v to `digits` significant figures (%g), as the tables' keys and the reports show numbers.
std::string significant(double v, int digits);

}  // namespace granseg::analysis
