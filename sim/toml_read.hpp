// Every TOML file granseg reads (scenes, profiles, figures.toml, claims, outcomes) goes through
// here. toml++ parses nested tables and dotted keys by recursion, so a file nested tens of
// thousands deep (a 100 kB line of dotted keys) overflows the stack; such a file is refused
// before it reaches the parser, as a syntax error at the line where the nesting passes the limit.
#pragma once
#include <toml++/toml.h>

#include <cstddef>
#include <string>
#include <string_view>

namespace granseg {

// The deepest nesting of tables, arrays and dotted-key parts accepted. The scenes nest three
// deep (species.c.mass); a profile's deepest key is five.
inline constexpr int kMaxTomlNesting = 64;

// The first line (from 1) at which the document's nesting (open arrays and inline tables plus the
// parts of the key being read) passes `limit`; 0 if it never does. Strings and comments do not
// count.
std::size_t line_nested_beyond(std::string_view document, int limit);

// toml::parse_file and toml::parse, with the nesting refused first: throws toml::parse_error
// (its source() names the file and line) for a syntax error or nesting beyond kMaxTomlNesting.
toml::table read_toml_file(const std::string& path);
toml::table read_toml_text(std::string_view document, const std::string& source_name);

}  // namespace granseg
