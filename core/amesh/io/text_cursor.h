// File: amesh/io/text_cursor.h  (private to core/amesh/io)
//
// TextCursor: a fast whitespace tokenizer over an in-memory text file that keeps the line
// number of the last token for error messages. Numbers are parsed in place with
// std::from_chars (no copies, no locale); a token must be entirely a number to count as one
// ("1.5abc" is rejected). Optional '#' comments run to the end of the line (Medit).
//
//   TextCursor c(text, /*hash_comments=*/true);
//   double x;
//   if (c.read_double(x) != TextCursor::kOk) return error_at(c.line(), c.last_token());
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>

namespace amesh::io::detail {

class TextCursor {
 public:
  enum Result { kOk = 0, kEnd, kBad };

  TextCursor(std::string_view text, bool hash_comments)
      : begin_(text.data()),
        p_(text.data()),
        end_(text.data() + text.size()),
        hash_(hash_comments) {}

  // Skips blanks (and comments); false at the end of the text.
  bool skip_blank() {
    while (p_ < end_) {
      const char c = *p_;
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++p_;
      } else if (hash_ && c == '#') {
        while (p_ < end_ && *p_ != '\n') ++p_;
      } else {
        return true;
      }
    }
    return false;
  }

  // The next whitespace-delimited token (empty at the end).
  std::string_view token() {
    if (!skip_blank()) {  // at the end, errors name the line of the last token
      tok_ = {};
      return tok_;
    }
    tok_line_ = line_;
    const char* s = p_;
    while (p_ < end_ && !is_blank(*p_)) ++p_;
    tok_ = std::string_view(s, static_cast<std::size_t>(p_ - s));
    return tok_;
  }

  // The next token without consuming it.
  std::string_view peek() {
    const char* p = p_;
    std::int64_t line = line_;
    std::string_view tok = tok_;
    std::int64_t tok_line = tok_line_;
    std::string_view t = token();
    p_ = p;
    line_ = line;
    tok_ = tok;
    tok_line_ = tok_line;
    return t;
  }

  Result read_int(std::int64_t& v) { return read_number(v); }
  Result read_double(double& v) { return read_number(v); }

  // A Gmsh string: "double quoted" on one line (a bare token is accepted too).
  Result read_quoted(std::string& s) {
    if (!skip_blank()) return kEnd;
    tok_line_ = line_;
    if (*p_ != '"') {
      s = std::string(token());
      return kOk;
    }
    const char* start = p_++;
    while (p_ < end_ && *p_ != '"' && *p_ != '\n') ++p_;
    if (p_ >= end_ || *p_ != '"') {
      tok_ = std::string_view(start, static_cast<std::size_t>(p_ - start));
      return kBad;
    }
    s.assign(start + 1, p_);
    ++p_;
    tok_ = std::string_view(start, static_cast<std::size_t>(p_ - start));
    return kOk;
  }

  // Moves past the rest of the current line.
  void skip_line() {
    while (p_ < end_ && *p_ != '\n') ++p_;
  }

  std::int64_t line() const { return tok_line_; }  // line of the last token (1-based)
  std::int64_t cur_line() const { return line_; }  // line of the read position
  std::string_view last_token() const { return tok_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }
  bool at_end() { return !skip_blank(); }

 private:
  static bool is_blank(char c) {
    return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
  }

  template <typename T>
  Result read_number(T& v) {
    if (!skip_blank()) {
      tok_ = {};
      return kEnd;
    }
    tok_line_ = line_;
    const char* s = p_;
    const char* q = s;
    if (*q == '+' && q + 1 < end_) ++q;  // from_chars rejects a leading '+'
    auto r = std::from_chars(q, end_, v);
    const bool clean = r.ec == std::errc() && (r.ptr == end_ || is_blank(*r.ptr));
    const char* e = r.ec == std::errc() ? r.ptr : q;
    while (e < end_ && !is_blank(*e)) ++e;  // the whole token, for messages
    tok_ = std::string_view(s, static_cast<std::size_t>(e - s));
    p_ = e;
    return clean ? kOk : kBad;
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  bool hash_;
  std::int64_t line_ = 1;
  std::int64_t tok_line_ = 1;
  std::string_view tok_;
};

// Case-insensitive ASCII comparison (Medit keywords).
inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace amesh::io::detail
