// Text scanning shared by the exvis format readers: lines with numbers, trimming, number parsing.
//
// Internal to exvis_formats (not part of its public API). Works on string_views into one buffer
// that holds the whole file, so the hot loops of the readers allocate nothing per cell.
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>

namespace exvis::formats {

// Spaces and tabs (and a stray '\r' from CRLF files) are blank; newlines never reach here.
constexpr bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

constexpr std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// Parses the whole of `s` (already trimmed) as a number; false if anything is left over.
// A leading '+' is accepted (std::from_chars alone refuses it).
template <typename T>
bool parse_number(std::string_view s, T& value) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, value);
  return ec == std::errc() && ptr == end;
}

// Walks a buffer line by line; lines exclude the '\n' and a trailing '\r'. Line numbers are
// 1-based.
class LineScanner {
 public:
  explicit LineScanner(std::string_view text) : text_(text) {}

  // Moves to the next line; false at the end of the buffer.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++line_number_;
    return true;
  }
  int line_number() const { return line_number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_number_ = 0;
};

// A value as it appears in a message: quoted, and cut short when long.
inline std::string quote_value(std::string_view s) {
  constexpr size_t kMax = 40;
  if (s.size() <= kMax) return "'" + std::string(s) + "'";
  return "'" + std::string(s.substr(0, kMax)) + "...'";
}

// Appends the shortest text that reads back as the same float or double (writers round-trip).
template <typename T>
void append_number(std::string& out, T value) {
  char buffer[32];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (ec == std::errc()) out.append(buffer, ptr);
}

inline std::string format_number(double value) {
  std::string s;
  append_number(s, value);
  return s;
}

}  // namespace exvis::formats
