// Text encodings of annotation files: UTF-8 (with or without BOM) and UTF-16 (Praat's choice for
// non-ASCII text), detected from the byte-order mark or, without one, from the zero bytes of ASCII.
//
// Internal to exvis_formats.
#pragma once

#include <string>
#include <string_view>

#include "base/status.h"

namespace exvis::formats {

enum class TextEncoding {
  kUtf8,     // no byte-order mark
  kUtf16Be,  // with byte-order mark FE FF, as Praat writes non-ASCII TextGrids
  kUtf16Le,  // with byte-order mark FF FE
};

// Returns the text as UTF-8 without a byte-order mark; refuses invalid UTF-8 or UTF-16, naming
// the line. `name` is the file, for messages.
StatusOr<std::string> decode_text(std::string_view bytes, const std::string& name);

// Encodes UTF-8 text (assumed valid) in `encoding`, with the byte-order mark for UTF-16.
std::string encode_text(std::string_view utf8, TextEncoding encoding);

}  // namespace exvis::formats
