// HTK / HTS label files (.lab): one segment a line, "start end label", times in 100 ns units.
//
// Further columns after the label (scores, auxiliary labels) are ignored. Master label files
// (#!MLF!#) and label alternatives (///) are refused with a message that says so.
//
// Example:
//   StatusOr<Annotation> phones = read_htk_lab("take_03.lab");
//   phones->segments[0];  // {"sil", 0.0, 0.35}
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "base/sequence.h"
#include "base/status.h"

namespace exvis::formats {

struct HtkLabOptions {
  double units_per_second = 1e7;  // HTK's 100 ns units; 1 reads files that are in seconds
};

// Segments must have start < end and follow each other without overlap (gaps are allowed);
// otherwise the error names the line. `name` stands for the file in messages.
StatusOr<Annotation> parse_htk_lab(std::string_view bytes, const std::string& name,
                                   const HtkLabOptions& options = {});
StatusOr<Annotation> read_htk_lab(const std::filesystem::path& path,
                                  const HtkLabOptions& options = {});

// One "start end label" line per segment, times rounded to whole 100 ns units.
StatusOr<std::string> format_htk_lab(const Annotation& annotation);
// Writes atomically (a temporary file renamed over `path`).
Status write_htk_lab(const std::filesystem::path& path, const Annotation& annotation);

}  // namespace exvis::formats
