// OpenFace 2 CSV reader: 68 3-D facial landmarks per video frame, with timestamps and confidence.
//
// OpenFace (FeatureExtraction) writes one row per video frame. exvis reads the columns it needs by
// name (names are trimmed: OpenFace pads them with spaces): `timestamp` (s), `confidence` (0-1),
// `success` (0/1, when present), `frame`, and X_0..X_67, Y_0..Y_67, Z_0..Z_67 (mm, camera
// coordinates: head pose is still in them, see rigid_align.h). Every other column is ignored.
//
// Example:
//   StatusOr<OpenFaceTake> take = read_openface_csv("01-01-03-02-01-01-01.csv");
//   take->sequence.frames;      // T x 204, row t = (x0, y0, z0, x1, ...) in mm
//   take->sequence.frame_rate;  // 29.97 for RAVDESS
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"

namespace exvis::formats {

inline constexpr int kOpenFaceLandmarks = 68;

// What to do with a frame whose confidence is below the threshold or whose `success` is 0
// (OpenFace lost the face; its landmarks are then zeros or stale).
enum class LowConfidencePolicy {
  kKeep,   // keep the frame, list it in OpenFaceTake::flagged
  kDrop,   // remove the frame from the sequence, list it in OpenFaceTake::flagged
  kError,  // fail, naming the first such frame
};

struct OpenFaceOptions {
  // Frames with confidence below this are flagged; 0 flags only failed (`success` = 0) frames.
  double min_confidence = 0.0;
  LowConfidencePolicy low_confidence = LowConfidencePolicy::kKeep;
  // Frames per second; 0 measures it from the `timestamp` column (see OpenFaceTake).
  double frame_rate = 0.0;
};

// A frame that failed the confidence check.
struct FlaggedFrame {
  int row = 0;            // 0-based data row in the file
  int line = 0;           // 1-based line in the file
  int frame = 0;          // OpenFace's `frame` column (row + 1 when the column is absent)
  double timestamp = 0;   // s
  double confidence = 0;  // 1 when the file has no `confidence` column
  bool failed = false;    // `success` was 0
};

struct OpenFaceTake {
  // T x 204 frames in mm (camera coordinates), no topology. frame_rate: options.frame_rate, or
  // measured: the median interval between consecutive timestamps counts the frame steps of each
  // interval (a gap of two frames counts two), and the rate is steps / (last - first timestamp).
  // This is exact for timestamps rounded to the millisecond (OpenFace writes 0.033, 0.067, ...,
  // whose median interval alone would say 30.3 fps for a 29.97 fps video).
  Sequence sequence;
  Eigen::VectorXd timestamps;         // s, one per row of sequence.frames
  Eigen::VectorXd confidence;         // one per row of sequence.frames (1 without the column)
  std::vector<FlaggedFrame> flagged;  // in file order; kept or dropped as the policy says
  int rows_in_file = 0;
};

// Reads an OpenFace CSV file; messages start with the path as given ("take_03.csv:118: ...").
StatusOr<OpenFaceTake> read_openface_csv(const std::filesystem::path& path,
                                         const OpenFaceOptions& options = {});

// Parses CSV text already in memory; `name` stands for the file in messages.
StatusOr<OpenFaceTake> parse_openface_csv(std::string_view text, const std::string& name,
                                          const OpenFaceOptions& options = {});

// The frame rate that a column of timestamps (s, increasing) implies, as described above.
StatusOr<double> frame_rate_from_timestamps(const Eigen::Ref<const Eigen::VectorXd>& timestamps,
                                            const std::string& name);

}  // namespace exvis::formats
