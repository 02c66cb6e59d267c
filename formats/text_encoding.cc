// UTF-8 / UTF-16 decoding and encoding for annotation files.
#include "formats/text_encoding.h"

#include <cstdint>
#include <cstdio>

namespace exvis::formats {
namespace {

void append_utf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::string hex_byte(unsigned char b) {
  char buffer[8];
  std::snprintf(buffer, sizeof(buffer), "0x%02x", b);
  return buffer;
}

StatusOr<std::string> decode_utf16(std::string_view bytes, bool big_endian,
                                   const std::string& name) {
  if (bytes.size() % 2 != 0) {
    return invalid_input(name + ": UTF-16 text has an odd number of bytes (" +
                         std::to_string(bytes.size()) + "), the file is truncated");
  }
  std::string out;
  out.reserve(bytes.size() / 2);
  int line = 1;
  auto unit = [&](size_t i) -> uint32_t {
    const auto a = static_cast<unsigned char>(bytes[i]);
    const auto b = static_cast<unsigned char>(bytes[i + 1]);
    return big_endian ? (uint32_t{a} << 8 | b) : (uint32_t{b} << 8 | a);
  };
  for (size_t i = 0; i < bytes.size(); i += 2) {
    uint32_t cp = unit(i);
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      const uint32_t low = i + 3 < bytes.size() ? unit(i + 2) : 0;
      if (low < 0xDC00 || low > 0xDFFF) {
        return invalid_input(name + ":" + std::to_string(line) +
                             ": invalid UTF-16 (a high surrogate without its low half)");
      }
      cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
      i += 2;
    } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
      return invalid_input(name + ":" + std::to_string(line) +
                           ": invalid UTF-16 (a low surrogate without its high half)");
    }
    if (cp == '\n') ++line;
    append_utf8(out, cp);
  }
  return out;
}

Status check_utf8(std::string_view s, const std::string& name) {
  int line = 1;
  for (size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (c == '\n') ++line;
      ++i;
      continue;
    }
    const int extra = c >= 0xC2 && c <= 0xDF   ? 1
                      : c >= 0xE0 && c <= 0xEF ? 2
                      : c >= 0xF0 && c <= 0xF4 ? 3
                                               : -1;
    bool good = extra > 0;
    for (int k = 1; good && k <= extra; ++k) {
      good = i + static_cast<size_t>(k) < s.size() &&
             (static_cast<unsigned char>(s[i + static_cast<size_t>(k)]) & 0xC0) == 0x80;
    }
    if (!good) {
      return invalid_input(name + ":" + std::to_string(line) + ": invalid UTF-8 (byte " +
                           hex_byte(c) + "); save the file as UTF-8 or UTF-16");
    }
    i += static_cast<size_t>(extra) + 1;
  }
  return ok_status();
}

}  // namespace

StatusOr<std::string> decode_text(std::string_view bytes, const std::string& name) {
  auto byte = [&](size_t i) { return static_cast<unsigned char>(bytes[i]); };
  if (bytes.size() >= 2 && byte(0) == 0xFE && byte(1) == 0xFF) {
    return decode_utf16(bytes.substr(2), true, name);
  }
  if (bytes.size() >= 2 && byte(0) == 0xFF && byte(1) == 0xFE) {
    return decode_utf16(bytes.substr(2), false, name);
  }
  if (bytes.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF) {
    bytes.remove_prefix(3);
  } else if (bytes.size() >= 2 && byte(0) != 0 && byte(1) == 0) {
    return decode_utf16(bytes, false, name);  // ASCII in UTF-16LE without a byte-order mark
  } else if (bytes.size() >= 2 && byte(0) == 0 && byte(1) != 0) {
    return decode_utf16(bytes, true, name);
  }
  if (Status s = check_utf8(bytes, name); !s.ok()) return s;
  return std::string(bytes);
}

std::string encode_text(std::string_view utf8, TextEncoding encoding) {
  if (encoding == TextEncoding::kUtf8) return std::string(utf8);
  const bool big = encoding == TextEncoding::kUtf16Be;
  std::string out;
  out.reserve(2 * utf8.size() + 2);
  auto put = [&](uint32_t u) {
    const char hi = static_cast<char>(u >> 8);
    const char lo = static_cast<char>(u & 0xFF);
    out += big ? hi : lo;
    out += big ? lo : hi;
  };
  put(0xFEFF);
  for (size_t i = 0; i < utf8.size();) {
    const auto c = static_cast<unsigned char>(utf8[i]);
    uint32_t cp = c;
    int extra = c < 0x80 ? 0 : c < 0xE0 ? 1 : c < 0xF0 ? 2 : 3;
    if (extra > 0) cp = c & (0x3F >> extra);
    for (int k = 1; k <= extra && i + static_cast<size_t>(k) < utf8.size(); ++k) {
      cp = (cp << 6) | (static_cast<unsigned char>(utf8[i + static_cast<size_t>(k)]) & 0x3F);
    }
    i += static_cast<size_t>(extra) + 1;
    if (cp >= 0x10000) {
      cp -= 0x10000;
      put(0xD800 + (cp >> 10));
      put(0xDC00 + (cp & 0x3FF));
    } else {
      put(cp);
    }
  }
  return out;
}

}  // namespace exvis::formats
