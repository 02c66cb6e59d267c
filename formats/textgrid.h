// Praat TextGrid files (long "ooTextFile" and short text forms, UTF-8 or UTF-16): one tier read
// as a phone annotation, and annotations written back as TextGrids.
//
// Both text forms hold the same flat sequence of numbers, "strings" and <flags>; everything else
// ("xmin =", "item [1]:", "! comments") is a label for the human reader, as Praat's own reader
// treats it. Montreal Forced Aligner writes tiers "words" and "phones" (with several speakers,
// "<speaker> - phones"); the default tier is "phones".
//
// Example:
//   StatusOr<Annotation> phones = read_textgrid("take_03.TextGrid");       // tier "phones"
//   TextGridOptions words;  words.tier = "words";  words.keep_silence = false;
//   StatusOr<Annotation> w = read_textgrid("take_03.TextGrid", words);
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"
#include "formats/text_encoding.h"

namespace exvis::formats {

struct TextGridInterval {
  double start = 0.0;  // s
  double end = 0.0;    // s
  std::string text;
  int line = 0;  // line of its start time in the file
};

struct TextGridPoint {
  double time = 0.0;  // s
  std::string mark;
  int line = 0;
};

// One tier as written in the file, before any check of its intervals.
struct TextGridTier {
  std::string name;
  bool is_interval = true;                  // IntervalTier; false for a point tier (TextTier)
  double xmin = 0.0;                        // s
  double xmax = 0.0;                        // s
  std::vector<TextGridInterval> intervals;  // IntervalTier
  std::vector<TextGridPoint> points;        // TextTier
  int line = 0;                             // line of its class string
};

struct TextGrid {
  double xmin = 0.0;  // s
  double xmax = 0.0;  // s
  std::vector<TextGridTier> tiers;
  std::string name;  // the file, for messages
};

struct TextGridOptions {
  std::string tier = "phones";  // tier name; also matches a unique "<speaker> - phones"
  int tier_number = 0;          // 1-based, as Praat numbers tiers; when > 0 it wins over `tier`
  bool keep_silence = true;     // keep intervals with empty (or blank) text as silence
  std::string silence_label;    // the label kept silence gets ("" keeps the empty text)
};

// Parses a TextGrid in either text form and encoding; `name` stands for the file in messages.
StatusOr<TextGrid> parse_textgrid(std::string_view bytes, const std::string& name);
StatusOr<TextGrid> read_textgrid_file(const std::filesystem::path& path);

// The chosen interval tier as an annotation. Intervals must have start < end, follow each other
// without overlap, and lie within the tier; otherwise the error names the file line.
StatusOr<Annotation> textgrid_annotation(const TextGrid& grid, const TextGridOptions& options = {});
StatusOr<Annotation> read_textgrid(const std::filesystem::path& path,
                                   const TextGridOptions& options = {});

// A tier to write: its name and segments (in time order, start < end, not overlapping).
struct AnnotationTier {
  std::string name;
  Annotation annotation;
};

struct TextGridWriteOptions {
  bool short_form = false;  // Praat's short text form instead of the long one
  TextEncoding encoding = TextEncoding::kUtf8;
  std::optional<double> xmin;  // s; default 0 (or less, if a segment starts earlier)
  std::optional<double> xmax;  // s; default the last segment end of all tiers
};

// Gaps between segments (and before the first / after the last) become empty intervals, as an
// IntervalTier must cover [xmin, xmax] without holes.
StatusOr<std::string> format_textgrid(const std::vector<AnnotationTier>& tiers,
                                      const TextGridWriteOptions& options = {});
// Writes atomically (a temporary file renamed over `path`).
Status write_textgrid(const std::filesystem::path& path, const std::vector<AnnotationTier>& tiers,
                      const TextGridWriteOptions& options = {});

}  // namespace exvis::formats
