#include "prescan.h"

#include <fmt/format.h>

#include <vector>

#include "vbi/core/error.h"

namespace vbi::scene {

namespace {

// A single pass over TOML text (https://toml.io/en/v1.0.0): strings and comments are
// skipped, keys are counted segment by segment, brackets and braces of values nest.
class Scanner {
 public:
  Scanner(std::string_view text, const std::string& file) : s_(text), file_(file) {}

  void run() {
    while (i_ < s_.size()) {
      skip_blank();
      if (i_ >= s_.size()) break;
      char c = s_[i_];
      if (c == '\n' || c == '\r') {
        advance();
      } else if (c == '#') {
        skip_comment();
      } else if (c == '[') {
        header();
      } else {
        int depth = key(header_depth_, '=');
        if (i_ < s_.size() && s_[i_] == '=') {
          advance();
          value(depth);
        }
        skip_to_line_end();
      }
    }
  }

 private:
  void advance() {
    if (s_[i_] == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    ++i_;
  }
  void skip_blank() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t')) advance();
  }
  void skip_comment() {
    while (i_ < s_.size() && s_[i_] != '\n') advance();
  }
  void skip_to_line_end() {
    while (i_ < s_.size() && s_[i_] != '\n') {
      if (s_[i_] == '#') return skip_comment();
      if (s_[i_] == '"' || s_[i_] == '\'')
        string();
      else
        advance();
    }
  }
  void check(int depth) const {
    if (depth > kMaxKeyDepth)
      throw InputError(SourceLocation{file_, line_, column_}, "",
                       fmt::format("keys and values nest deeper than {} levels", kMaxKeyDepth));
  }
  // Skips a basic, literal or multi-line string starting at i_.
  void string() {
    const char q = s_[i_];
    const bool multi = s_.compare(i_, 3, std::string(3, q)) == 0;
    for (int k = 0; k < (multi ? 3 : 1); ++k) advance();
    while (i_ < s_.size()) {
      if (q == '"' && s_[i_] == '\\') {
        advance();
        if (i_ < s_.size()) advance();
        continue;
      }
      if (s_[i_] == q && (!multi || s_.compare(i_, 3, std::string(3, q)) == 0)) {
        for (int k = 0; k < (multi ? 3 : 1); ++k) advance();
        // A multi-line string may end in up to two more quotes.
        while (multi && i_ < s_.size() && s_[i_] == q) advance();
        return;
      }
      if (!multi && s_[i_] == '\n') return;  // unterminated: toml++ reports it
      advance();
    }
  }
  // A key up to `end` ('=' or ']'): returns base + its segment count.
  int key(int base, char end) {
    int depth = base + 1;
    check(depth);
    while (i_ < s_.size() && s_[i_] != end && s_[i_] != '\n') {
      if (s_[i_] == '"' || s_[i_] == '\'') {
        string();
      } else if (s_[i_] == '.') {
        check(++depth);
        advance();
      } else if (s_[i_] == '#' || s_[i_] == '{' || s_[i_] == '}') {
        return depth;  // malformed; toml++ reports it
      } else {
        advance();
      }
    }
    return depth;
  }
  void header() {
    advance();
    if (i_ < s_.size() && s_[i_] == '[') advance();
    header_depth_ = key(0, ']');
    skip_to_line_end();
  }
  // A value whose key sits at `depth`; arrays and inline tables nest one level each.
  void value(int depth) {
    std::vector<std::pair<char, int>> open;  // bracket and the depth inside it
    int here = depth;
    for (;;) {
      if (i_ >= s_.size()) return;
      char c = s_[i_];
      if (c == '"' || c == '\'') {
        string();
      } else if (c == '#') {
        skip_comment();
      } else if (c == '\n') {
        if (open.empty()) return;
        advance();
      } else if (c == '[' || c == '{') {
        check(++here);
        open.emplace_back(c, here);
        advance();
        if (c == '{') here = inline_key(here);
      } else if (c == ']' || c == '}') {
        advance();
        if (open.empty()) return;
        open.pop_back();
        here = open.empty() ? depth : open.back().second;
        if (open.empty()) return;
      } else if (c == ',') {
        advance();
        if (!open.empty() && open.back().first == '{') here = inline_key(open.back().second);
      } else {
        advance();
      }
    }
  }
  // A key inside an inline table at `table`: returns the level its value nests from.
  int inline_key(int table) {
    skip_blank();
    if (i_ >= s_.size() || s_[i_] == '}' || s_[i_] == '\n') return table;
    int d = key(table, '=');
    if (i_ < s_.size() && s_[i_] == '=') advance();
    return d;
  }

  std::string_view s_;
  const std::string& file_;
  std::size_t i_ = 0;
  int line_ = 1, column_ = 1;
  int header_depth_ = 0;
};

}  // namespace

void prescan(std::string_view text, const std::string& file_name) {
  if (text.size() > kMaxSceneBytes)
    throw InputError(
        SourceLocation{file_name}, "",
        fmt::format("the scene is {:.1f} MiB; at most {} MiB are read",
                    static_cast<double>(text.size()) / (1 << 20), kMaxSceneBytes >> 20));
  Scanner(text, file_name).run();
}

}  // namespace vbi::scene
