#include "analysis/tables.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace granseg::analysis {

std::vector<double> Table::column(const std::string& name, const std::string& source) const {
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (columns[k] != name) continue;
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(r[k]);
    return v;
  }
  std::string names;
  for (const auto& c : columns) names += (names.empty() ? "" : ", ") + c;
  throw std::invalid_argument(source + ": no column '" + name + "' (columns: " + (names.empty() ? "none" : names) +
                              ")");
}

bool Table::has_column(const std::string& name) const {
  for (const auto& c : columns)
    if (c == name) return true;
  return false;
}

const std::string* Table::key(const std::string& name) const {
  for (const auto& [k, v] : keys)
    if (k == name) return &v;
  return nullptr;
}

double Table::number(const std::string& name, const std::string& source) const {
  const std::string* v = key(name);
  if (!v) throw std::invalid_argument(source + ": no key '" + name + "'");
  try {
    std::size_t used = 0;
    const double x = std::stod(*v, &used);
    if (used == v->size()) return x;
  } catch (const std::exception&) {}
  throw std::invalid_argument(source + ": key '" + name + "' = '" + *v + "' is not a number");
}

std::string format_table(const Table& t) {
  std::string out;
  for (const auto& c : t.comments) out += "# " + c + "\n";
  for (const auto& [k, v] : t.keys) out += "# " + k + " = " + v + "\n";
  if (!t.columns.empty()) {
    out += "#";
    for (const auto& c : t.columns) out += " " + c;
    out += "\n";
  }
  char buf[32];
  for (const auto& r : t.rows) {
    for (std::size_t k = 0; k < r.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%.17g", r[k]);
      if (k) out += ' ';
      out += buf;
    }
    out += "\n";
  }
  return out;
}

namespace {
void write_text(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    f << text;
    f.close();
    if (!f) {
      std::filesystem::remove(tmp);
      throw std::runtime_error("error while writing " + tmp);
    }
  }
  std::filesystem::rename(tmp, path);
}

// One block's lines (with their line numbers in the file) into a table.
Table parse_block(const std::string& path, const std::vector<std::pair<int, std::string>>& lines) {
  Table t;
  std::string header;
  for (const auto& [number, line] : lines) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line[0] == '#') {
      const std::string body = line.substr(
          line.find_first_not_of("# \t") == std::string::npos ? line.size() : line.find_first_not_of("# \t"));
      // A key is one word before " = "; a comment may contain " = " too ("block 0: C = 0.4").
      if (const auto eq = body.find(" = ");
          eq != std::string::npos && body.substr(0, eq).find(' ') == std::string::npos) {
        t.keys.emplace_back(body.substr(0, eq), body.substr(eq + 3));
      } else if (t.rows.empty()) {
        header = body;
        t.comments.push_back(body);
      }
      continue;
    }
    std::istringstream in(line);
    std::vector<double> row;
    std::string cell;
    while (in >> cell) {
      try {
        std::size_t used = 0;
        row.push_back(std::stod(cell, &used));
        if (used != cell.size()) throw std::invalid_argument(cell);
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(number) + ": '" + cell + "' is not a number");
      }
    }
    if (!t.rows.empty() && row.size() != t.rows.front().size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + std::to_string(row.size()) +
                               " columns, expected " + std::to_string(t.rows.front().size()));
    t.rows.push_back(std::move(row));
  }
  if (!header.empty()) {
    t.comments.pop_back();
    std::istringstream in(header);
    std::string name;
    while (in >> name) t.columns.push_back(name);
  }
  if (!t.rows.empty() && t.columns.size() != t.rows.front().size())
    throw std::runtime_error(path + ": the header line names " + std::to_string(t.columns.size()) +
                             " columns but rows have " + std::to_string(t.rows.front().size()));
  return t;
}
}  // namespace

void write_table(const std::string& path, const Table& t) { write_text(path, format_table(t)); }

std::string format_tables(const std::vector<Table>& tables) {
  std::string out;
  for (std::size_t k = 0; k < tables.size(); ++k) out += (k ? "\n\n" : "") + format_table(tables[k]);
  return out;
}

void write_tables(const std::string& path, const std::vector<Table>& tables) {
  write_text(path, format_tables(tables));
}

std::vector<Table> read_tables(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read table " + path);
  std::vector<Table> tables;
  std::vector<std::pair<int, std::string>> block;
  std::string line;
  int number = 0, blank = 0;
  auto flush = [&] {
    bool content = false;
    for (const auto& l : block) content = content || l.second.find_first_not_of(" \t\r") != std::string::npos;
    if (content) tables.push_back(parse_block(path, block));
    block.clear();
  };
  while (std::getline(f, line)) {
    ++number;
    const bool is_blank = line.find_first_not_of(" \t\r") == std::string::npos;
    blank = is_blank ? blank + 1 : 0;
    if (blank == 2) flush();
    if (!is_blank) block.emplace_back(number, line);
  }
  flush();
  return tables;
}

Table read_table(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read table " + path);
  std::vector<std::pair<int, std::string>> lines;
  std::string line;
  for (int number = 1; std::getline(f, line); ++number) lines.emplace_back(number, line);
  return parse_block(path, lines);
}

std::string significant(double v, int digits) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

}  // namespace granseg::analysis
