#include "io/toml_nesting.h"

#include <vector>

#include <fmt/format.h>

#include "io/toml_reader.h"

namespace hydroservo {
namespace {

// The index just past the string starting at `at` (basic "..", literal '..', either tripled),
// counting the newlines it spans into `line`. An unterminated string runs to the end, where
// toml++ reports it.
std::size_t SkipString(std::string_view text, std::size_t at, int& line) {
  const char quote = text[at];
  const bool triple = text.substr(at, 3) == std::string(3, quote);
  const std::string_view close = triple ? text.substr(at, 3) : text.substr(at, 1);
  for (std::size_t i = at + close.size(); i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') {
      if (i + 1 < text.size() && text[i + 1] == '\n') ++line;
      ++i;
    } else if (text.substr(i, close.size()) == close) {
      return i + close.size();
    } else if (text[i] == '\n') {
      ++line;
    }
  }
  return text.size();
}

}  // namespace

void CheckTomlNesting(std::string_view text, const std::string& file) {
  std::vector<char> open;  // the inline tables '{' and arrays '[' around the current character
  bool in_key = true;      // a key (or a [table] header) is being read, not a value
  bool in_header = false;
  int key_parts = 1;
  int line = 1;
  const auto start_key = [&] {
    in_key = true;
    key_parts = 1;
  };
  const auto fail = [&](const char* what) {
    throw ScenarioError(fmt::format("{}:{}: {} more than {} deep; a scenario nests a few levels",
                                    file, line, what, kMaxTomlNesting));
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"' || c == '\'') {
      i = SkipString(text, i, line) - 1;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '\n') {
      ++line;
      if (open.empty()) {
        start_key();
        in_header = false;
      }
    } else if (in_key) {
      if (c == '.' && ++key_parts > kMaxTomlNesting) fail("a dotted key or [table] name nests");
      if (c == '=') in_key = false;
      if (c == '[' && open.empty()) in_header = true;
      if (c == ']' && in_header) in_header = false;
      if (c == '}' && !open.empty()) {  // an empty inline table
        open.pop_back();
        in_key = false;
      }
    } else if (c == '{' || c == '[') {
      open.push_back(c);
      if (static_cast<int>(open.size()) > kMaxTomlNesting) fail("inline tables and arrays nest");
      if (c == '{') start_key();
    } else if ((c == '}' || c == ']') && !open.empty()) {
      open.pop_back();
    } else if (c == ',' && !open.empty() && open.back() == '{') {
      start_key();
    }
  }
}

}  // namespace hydroservo
