// OpenFace 2 CSV reader.
#include "formats/openface_csv.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "base/file_util.h"
#include "formats/text_scan.h"

namespace exvis::formats {
namespace {

constexpr int kValuesPerFrame = 3 * kOpenFaceLandmarks;  // 204

// What a CSV column feeds; values >= 0 are positions within a frame row (3 * landmark + axis).
enum Role : int {
  kIgnored = -1,
  kFrameNumber = -2,
  kTimestamp = -3,
  kConfidence = -4,
  kSuccess = -5,
};

struct Header {
  std::vector<int> roles;             // one per column
  std::vector<std::string> names;     // trimmed column names, for messages
  std::vector<int> landmarks_before;  // landmark columns among the first c columns, c = 0..n
  bool has_timestamp = false;
  bool has_confidence = false;
  bool has_success = false;
  bool has_frame = false;
};

std::string missing_list(const std::vector<std::string>& missing) {
  constexpr size_t kShown = 6;
  std::string s;
  for (size_t i = 0; i < missing.size() && i < kShown; ++i) {
    if (i > 0) s += ", ";
    s += "'" + missing[i] + "'";
  }
  if (missing.size() > kShown) s += ", ... (" + std::to_string(missing.size()) + " in all)";
  return s;
}

StatusOr<Header> parse_header(std::string_view line, const std::string& name,
                              const OpenFaceOptions& options) {
  Header header;
  std::unordered_map<std::string, int> column_of;
  size_t pos = 0;
  while (true) {
    const size_t comma = line.find(',', pos);
    const std::string_view field = trim(
        line.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
    const int column = static_cast<int>(header.names.size());
    std::string column_name(field);
    auto [it, inserted] = column_of.emplace(column_name, column);
    if (!inserted && !column_name.empty()) {
      return invalid_input(name + ":1: column '" + column_name + "' appears twice (columns " +
                           std::to_string(it->second + 1) + " and " + std::to_string(column + 1) +
                           ")");
    }
    header.names.push_back(std::move(column_name));
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  header.roles.assign(header.names.size(), kIgnored);

  std::vector<std::string> missing;
  auto assign = [&](const std::string& column_name, int role, bool required) {
    auto it = column_of.find(column_name);
    if (it == column_of.end()) {
      if (required) missing.push_back(column_name);
      return false;
    }
    header.roles[it->second] = role;
    return true;
  };
  header.has_frame = assign("frame", kFrameNumber, false);
  header.has_timestamp = assign("timestamp", kTimestamp, options.frame_rate <= 0.0);
  header.has_confidence = assign("confidence", kConfidence, false);
  header.has_success = assign("success", kSuccess, false);
  const char axes[3] = {'X', 'Y', 'Z'};
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < kOpenFaceLandmarks; ++i) {
      assign(std::string(1, axes[axis]) + "_" + std::to_string(i), 3 * i + axis, true);
    }
  }
  if (!missing.empty()) {
    return invalid_input(name + ":1: missing " + (missing.size() == 1 ? "column " : "columns ") +
                         missing_list(missing) + " (an OpenFace 2 CSV header with timestamp and " +
                         "X_0..X_67, Y_0..Y_67, Z_0..Z_67 is expected)");
  }
  header.landmarks_before.assign(header.roles.size() + 1, 0);
  for (size_t c = 0; c < header.roles.size(); ++c) {
    header.landmarks_before[c + 1] = header.landmarks_before[c] + (header.roles[c] >= 0 ? 1 : 0);
  }
  return header;
}

std::string where(const std::string& name, int line) {
  return name + ":" + std::to_string(line) + ": ";
}

}  // namespace

StatusOr<double> frame_rate_from_timestamps(const Eigen::Ref<const Eigen::VectorXd>& timestamps,
                                            const std::string& name) {
  const Eigen::Index n = timestamps.size();
  if (n < 2) {
    return invalid_input(name + ": cannot measure the frame rate from " + std::to_string(n) +
                         (n == 1 ? " frame" : " frames") + ", give it explicitly");
  }
  std::vector<double> intervals(static_cast<size_t>(n - 1));
  for (Eigen::Index i = 1; i < n; ++i) {
    intervals[static_cast<size_t>(i - 1)] = timestamps[i] - timestamps[i - 1];
  }
  std::vector<double> sorted = intervals;
  const size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid), sorted.end());
  const double median = sorted[mid];
  if (!(median > 0.0) || !std::isfinite(median)) {
    return invalid_input(name + ": timestamps do not increase (median frame interval " +
                         format_number(median) + " s)");
  }
  // Each interval is a whole number of frame steps; a dropped frame makes a step of two.
  double steps = 0.0;
  for (double dt : intervals) steps += std::max(1.0, std::round(dt / median));
  return steps / (timestamps[n - 1] - timestamps[0]);
}

StatusOr<OpenFaceTake> read_openface_csv(const std::filesystem::path& path,
                                         const OpenFaceOptions& options) {
  StatusOr<std::string> text = read_file(path);
  if (!text.ok()) return text.status();
  return parse_openface_csv(*text, path.string(), options);
}

StatusOr<OpenFaceTake> parse_openface_csv(std::string_view text, const std::string& name,
                                          const OpenFaceOptions& options) {
  if (text.size() >= 3 && std::memcmp(text.data(), "\xEF\xBB\xBF", 3) == 0) text.remove_prefix(3);
  LineScanner lines(text);
  std::string_view line;
  bool have_header = false;
  while (lines.next(line)) {
    if (!trim(line).empty()) {
      have_header = true;
      break;
    }
  }
  if (!have_header) return invalid_input(name + ": empty file, expected an OpenFace CSV header");
  if (options.min_confidence < 0.0 || options.min_confidence > 1.0) {
    return invalid_input(name + ": minimum confidence " + format_number(options.min_confidence) +
                         " is outside [0, 1]");
  }
  StatusOr<Header> parsed = parse_header(line, name, options);
  if (!parsed.ok()) return parsed.status();
  const Header& header = *parsed;
  const int columns = static_cast<int>(header.roles.size());

  // One row per remaining line at most; trimmed to the rows read at the end.
  const Eigen::Index capacity =
      static_cast<Eigen::Index>(std::count(text.begin(), text.end(), '\n')) + 1;
  OpenFaceTake take;
  Frames& frames = take.sequence.frames;
  frames.resize(capacity, kValuesPerFrame);
  take.timestamps.resize(capacity);
  take.confidence.resize(capacity);
  std::vector<double> all_timestamps;
  all_timestamps.reserve(static_cast<size_t>(capacity));

  Eigen::Index kept = 0;
  int row = 0;
  double previous_timestamp = 0.0;
  while (lines.next(line)) {
    if (trim(line).empty()) continue;
    const int line_number = lines.line_number();
    const int fields = static_cast<int>(std::count(line.begin(), line.end(), ',')) + 1;
    if (fields != columns) {
      const int found = header.landmarks_before[static_cast<size_t>(std::min(fields, columns))];
      if (found < kValuesPerFrame) {
        return invalid_input(where(name, line_number) + std::to_string(kValuesPerFrame) +
                             " landmark columns expected, found " + std::to_string(found));
      }
      return invalid_input(where(name, line_number) + std::to_string(columns) +
                           " columns expected (as in the header), found " + std::to_string(fields));
    }
    float* out = frames.row(kept).data();
    double timestamp = options.frame_rate > 0.0 ? row / options.frame_rate : 0.0;
    double confidence = 1.0;
    double success = 1.0;
    double frame_number = row + 1;
    size_t pos = 0;
    for (int c = 0; c < columns; ++c) {
      size_t comma = line.find(',', pos);
      if (comma == std::string_view::npos) comma = line.size();
      const int role = header.roles[static_cast<size_t>(c)];
      if (role != kIgnored) {
        const std::string_view field = trim(line.substr(pos, comma - pos));
        bool good = false;
        if (role >= 0) {
          good = parse_number(field, out[role]) && std::isfinite(out[role]);
        } else {
          double value = 0.0;
          good = parse_number(field, value) && std::isfinite(value);
          switch (role) {
            case kFrameNumber:
              frame_number = value;
              break;
            case kTimestamp:
              timestamp = value;
              break;
            case kConfidence:
              confidence = value;
              break;
            case kSuccess:
              success = value;
              break;
            default:
              break;
          }
        }
        if (!good) {
          return invalid_input(where(name, line_number) + "column '" +
                               header.names[static_cast<size_t>(c)] +
                               "': expected a finite number, got " + quote_value(field));
        }
      }
      pos = comma + 1;
    }
    if (row > 0 && !(timestamp > previous_timestamp)) {
      return invalid_input(where(name, line_number) + "timestamp " + format_number(timestamp) +
                           " s is not after the previous frame's " +
                           format_number(previous_timestamp) + " s");
    }
    previous_timestamp = timestamp;
    all_timestamps.push_back(timestamp);

    const bool failed = header.has_success && success == 0.0;
    const bool low = confidence < options.min_confidence;
    bool keep = true;
    if (failed || low) {
      const int frame = static_cast<int>(std::lround(frame_number));
      if (options.low_confidence == LowConfidencePolicy::kError) {
        if (failed) {
          return invalid_input(where(name, line_number) + "frame " + std::to_string(frame) +
                               ": OpenFace lost the face (success = 0)");
        }
        return invalid_input(where(name, line_number) + "frame " + std::to_string(frame) +
                             " has confidence " + format_number(confidence) +
                             ", below the minimum " + format_number(options.min_confidence));
      }
      take.flagged.push_back({row, line_number, frame, timestamp, confidence, failed});
      keep = options.low_confidence == LowConfidencePolicy::kKeep;
    }
    if (keep) {
      take.timestamps[kept] = timestamp;
      take.confidence[kept] = confidence;
      ++kept;
    }
    ++row;
  }
  if (row == 0) return invalid_input(name + ": no frames after the header");
  if (kept == 0) {
    return invalid_input(name + ": all " + std::to_string(row) +
                         " frames are below the minimum confidence " +
                         format_number(options.min_confidence) + " or failed");
  }
  frames.conservativeResize(kept, kValuesPerFrame);
  take.timestamps.conservativeResize(kept);
  take.confidence.conservativeResize(kept);
  take.rows_in_file = row;
  take.sequence.name = name;
  if (options.frame_rate > 0.0) {
    take.sequence.frame_rate = options.frame_rate;
  } else {
    StatusOr<double> rate = frame_rate_from_timestamps(
        Eigen::Map<const Eigen::VectorXd>(all_timestamps.data(),
                                          static_cast<Eigen::Index>(all_timestamps.size())),
        name);
    if (!rate.ok()) return rate.status();
    take.sequence.frame_rate = *rate;
  }
  return take;
}

}  // namespace exvis::formats
