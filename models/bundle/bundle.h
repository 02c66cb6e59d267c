// Expression bundles: one trained expression model as a folder `NAME.bundle/` holding
// `bundle.yaml` and `.npy` arrays (readable by NumPy), relocatable (paths are relative).
//
// bundle.yaml (schema_version 1):
//   schema_version: 1
//   kind: exvis.expression
//   expression: happy
//   default_mode: level            # transform mode used when a pipeline does not choose one
//   dimensions: {values: 204, points: 68, components: 7}
//   arrays:                        # every array: file, dtype, shape, sha256; all are checked
//     shape_mean: {file: shape_mean.npy, dtype: float32, shape: [204], sha256: 3f...}
//     shape_components, shape_explained_variance, ica_unmixing, ica_mixing, ica_origin,
//     alignment_reference (optional), triangles (optional)
//   shape_model: {total_variance: 81.2}        # or {shared: ../face.shape, sha256: ...}
//   ica: {origin: zero}
//   alignment: {fit_points: [27, ...], with_scale: false}   # rigid alignment of novel inputs
//   signatures:                    # per-frame means (paper eq. 5, 6 divided by frames), eq. 7
//     neutral: {frames: 812, energy: [...], amplitude: [...], movement_energy: [...]}
//     expressive: {...}
//     weights: [...]
//     flips: [false, true, ...]
//   training: {pairs: [...with sha256...], neutral_frames, expressive_frames, pca: {...},
//              dtw: {...}, ica: {..., iterations, converged}, exvis_version, date}
//
// Saving writes a temporary folder and renames it into place: a failed save leaves nothing, and
// an existing bundle is replaced only with `overwrite`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"
#include "models/expression/expression_model.h"

namespace exvis::bundle {

inline constexpr int kSchemaVersion = 1;

struct InputFile {
  std::string path;    // as the corpus named it
  std::string sha256;  // of the file's bytes
};

struct PairRecord {
  std::string name;
  InputFile neutral;
  InputFile expressive;
  std::optional<InputFile> annotation;
};

struct Provenance {
  std::vector<PairRecord> pairs;
  long neutral_frames = 0;
  long expressive_frames = 0;
  expression::TrainingOptions options;
  int ica_iterations = 0;
  bool ica_converged = false;
  std::string exvis_version = EXVIS_VERSION;
  std::string date;  // ISO 8601 UTC
};

// How novel inputs are rigidly aligned before the transform (empty reference: not at all).
struct RigidReference {
  Eigen::VectorXf reference;  // 3n, the pose every frame is fitted to
  std::vector<int> fit_points;
  bool with_scale = false;
  bool empty() const { return reference.size() == 0; }
};

struct Bundle {
  expression::ExpressionModel model;
  Provenance provenance;
  RigidReference alignment;
  Topology topology;
  expression::TransformMode default_mode = expression::TransformMode::kPaper;
};

struct SaveOptions {
  bool overwrite = false;  // replace an existing folder
  // Store the shape model in a shared folder instead (written if absent, else checked equal).
  std::optional<std::filesystem::path> shared_shape;
};

Status save_bundle(const Bundle& bundle, const std::filesystem::path& folder,
                   const SaveOptions& options = {});

// Loads and checks every array (file present, dtype, shape, sha256), the schema version and the
// dimensions. Messages start with the bundle.yaml path and name the key.
StatusOr<Bundle> load_bundle(const std::filesystem::path& folder);

// Checks that a sequence fits the bundle: "happy.bundle: the shape model has 204 values per
// frame, the sequence 'take.csv' has 1404".
Status check_compatible(const Bundle& bundle, const std::filesystem::path& folder,
                        const Sequence& sequence);

// A few lines for people: expression, dimensions, training summary, the signatures table.
std::string describe_bundle(const Bundle& bundle);

}  // namespace exvis::bundle
