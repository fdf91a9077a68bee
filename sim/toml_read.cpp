#include "sim/toml_read.hpp"

#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

namespace granseg {

namespace {

// Index just past the string that opens at `at` (quote " or '; tripled for multi-line), counting
// the newlines inside into *line.
std::size_t skip_string(std::string_view d, std::size_t at, std::size_t* line) {
  const char quote = d[at];
  const bool triple = d.substr(at, 3) == std::string(3, quote);
  std::size_t i = at + (triple ? 3 : 1);
  while (i < d.size()) {
    const char c = d[i];
    if (c == '\n') {
      ++*line;
      if (!triple) return i;  // an unclosed one-line string: the parser reports it
    }
    if (c == '\\' && quote == '"') {
      i += 2;
      continue;
    }
    if (c == quote && (!triple || d.substr(i, 3) == std::string(3, quote))) return i + (triple ? 3 : 1);
    ++i;
  }
  return i;
}

}  // namespace

std::size_t line_nested_beyond(std::string_view d, int limit) {
  std::size_t line = 1;
  std::vector<char> open;  // '[' arrays and '{' inline tables of the value being read
  bool key = true;         // reading a key (or a [table] header), not a value
  int key_parts = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const char c = d[i];
    if (c == '\n') {
      ++line;
      if (open.empty()) key = true, key_parts = 0;
      continue;
    }
    if (c == '#') {
      while (i + 1 < d.size() && d[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      i = skip_string(d, i, &line) - 1;
      continue;
    }
    if (key) {
      if (c == '.') ++key_parts;
      if (c == '=') key = false, key_parts = 0;
      if (c == '}' && !open.empty()) open.pop_back(), key = false;  // an empty inline table
    } else if (c == '[' || c == '{') {
      open.push_back(c);
      if (c == '{') key = true, key_parts = 0;
    } else if ((c == ']' || c == '}') && !open.empty()) {
      open.pop_back();
    } else if (c == ',' && !open.empty() && open.back() == '{') {
      key = true, key_parts = 0;
    }
    if (static_cast<int>(open.size()) + key_parts > limit) return line;
  }
  return 0;
}

toml::table read_toml_text(std::string_view document, const std::string& source_name) {
  if (const std::size_t line = line_nested_beyond(document, kMaxTomlNesting)) {
    const std::string why = "tables, arrays or dotted keys nested deeper than " + std::to_string(kMaxTomlNesting) +
                            " levels (not read: the parser recurses once per level)";
    throw toml::parse_error(why.c_str(), toml::source_position{static_cast<toml::source_index>(line), 1},
                            std::make_shared<const std::string>(source_name));
  }
  return toml::parse(document, source_name);
}

toml::table read_toml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw toml::parse_error("cannot be opened for reading", toml::source_position{1, 1},
                            std::make_shared<const std::string>(path));
  std::ostringstream text;
  text << in.rdbuf();
  return read_toml_text(text.str(), path);
}

}  // namespace granseg
