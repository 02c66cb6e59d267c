// HTK / HTS .lab reading and writing.
#include "formats/htk_lab.h"

#include <cmath>

#include "base/file_util.h"
#include "formats/text_encoding.h"
#include "formats/text_scan.h"

namespace exvis::formats {
namespace {

constexpr double kHtkUnitsPerSecond = 1e7;

// The next whitespace-separated word of `line` from `pos`; empty at the end.
std::string_view next_word(std::string_view line, size_t& pos) {
  while (pos < line.size() && is_blank(line[pos])) ++pos;
  const size_t start = pos;
  while (pos < line.size() && !is_blank(line[pos])) ++pos;
  return line.substr(start, pos - start);
}

std::string seconds(double t) { return format_number(t) + " s"; }

}  // namespace

StatusOr<Annotation> parse_htk_lab(std::string_view bytes, const std::string& name,
                                   const HtkLabOptions& options) {
  if (!(options.units_per_second > 0.0)) {
    return invalid_input(name + ": units per second must be positive, got " +
                         format_number(options.units_per_second));
  }
  StatusOr<std::string> text = decode_text(bytes, name);
  if (!text.ok()) return text.status();
  Annotation annotation;
  annotation.name = name;
  LineScanner lines(*text);
  std::string_view line;
  double previous_end = -INFINITY;
  while (lines.next(line)) {
    const std::string_view content = trim(line);
    if (content.empty()) continue;
    const std::string at = name + ":" + std::to_string(lines.line_number()) + ": ";
    if (content == "#!MLF!#") {
      return unsupported(at +
                         "master label files (#!MLF!#) are not supported; split it into one "
                         ".lab file per utterance");
    }
    if (content == "///") {
      return unsupported(at + "label alternatives ('///') are not supported");
    }
    size_t pos = 0;
    const std::string_view first = next_word(content, pos);
    const std::string_view second = next_word(content, pos);
    const std::string_view label = next_word(content, pos);
    double start = 0.0;
    double end = 0.0;
    if (label.empty() || !parse_number(first, start) || !parse_number(second, end)) {
      return invalid_input(at + "expected 'start end label' (times in 100 ns units), got " +
                           quote_value(content));
    }
    if (!std::isfinite(start) || !std::isfinite(end) || start < 0.0) {
      return invalid_input(at + "times must be finite and not negative, got " +
                           quote_value(content));
    }
    start /= options.units_per_second;
    end /= options.units_per_second;
    if (!(end > start)) {
      return invalid_input(at + "segment '" + std::string(label) + "' ends at " + seconds(end) +
                           ", not after its start " + seconds(start));
    }
    if (start < previous_end - 1e-9) {
      const Segment& prev = annotation.segments.back();
      return invalid_input(at + "segment '" + std::string(label) + "' starts at " + seconds(start) +
                           ", before the previous segment '" + prev.label + "' ends (" +
                           seconds(previous_end) + ")");
    }
    previous_end = end;
    annotation.segments.push_back({std::string(label), start, end});
  }
  if (annotation.segments.empty()) return invalid_input(name + ": empty file, expected segments");
  return annotation;
}

StatusOr<Annotation> read_htk_lab(const std::filesystem::path& path, const HtkLabOptions& options) {
  StatusOr<std::string> bytes = read_file(path);
  if (!bytes.ok()) return bytes.status();
  return parse_htk_lab(*bytes, path.string(), options);
}

StatusOr<std::string> format_htk_lab(const Annotation& annotation) {
  std::string out;
  long long previous_end = -1;
  for (size_t i = 0; i < annotation.segments.size(); ++i) {
    const Segment& s = annotation.segments[i];
    const std::string where = "segment " + std::to_string(i + 1) + " ('" + s.label + "')";
    if (s.label.empty() || s.label.find_first_of(" \t\r\n") != std::string::npos) {
      return invalid_input(where + ": a .lab label must be one word without spaces");
    }
    if (!std::isfinite(s.start) || !std::isfinite(s.end) || s.start < 0.0) {
      return invalid_input(where + ": times must be finite and not negative");
    }
    const long long start = std::llround(s.start * kHtkUnitsPerSecond);
    const long long end = std::llround(s.end * kHtkUnitsPerSecond);
    if (end <= start) {
      return invalid_input(where + " ends at " + seconds(s.end) + ", not after its start " +
                           seconds(s.start) + " (in 100 ns units)");
    }
    if (start < previous_end) {
      return invalid_input(where + " starts at " + seconds(s.start) +
                           ", before the previous segment ends");
    }
    previous_end = end;
    out += std::to_string(start) + " " + std::to_string(end) + " " + s.label + "\n";
  }
  return out;
}

Status write_htk_lab(const std::filesystem::path& path, const Annotation& annotation) {
  StatusOr<std::string> text = format_htk_lab(annotation);
  if (!text.ok()) return text.status().with_context(path.string());
  return write_file_atomically(path, *text);
}

}  // namespace exvis::formats
