// Viseme bundles: a trained viseme model as a folder `NAME.visemes/` holding `bundle.yaml` and
// `.npy` arrays (readable by NumPy), with the conventions of expression bundles
// (models/bundle/bundle.h): every array listed with file, dtype, shape and sha256 and checked
// on load; written to a temporary folder and renamed into place.
//
// bundle.yaml (schema_version 1):
//   schema_version: 1
//   kind: exvis.viseme
//   basis: ica                      # or pca
//   grouping: phones                # or the grouping's name
//   dimensions: {values: 3600, components: 4, classes: 31}
//   classes: [aa, ae, ...]          # row order of the class arrays
//   phones: {aa: aa, th: dh, ...}   # every phone the model knows -> its class
//   backed_off: {th: dh}            # untrained phones and the trained phone they use
//   arrays: {shape_mean, shape_components, shape_explained_variance, mixing, unmixing, offset,
//            targets (C x k), spread (C x k), dominance (C x k), width (C x k),
//            coarticulation (k x 3: anticipation s, carryover s, plateau), triangles (optional)}
//   shape_model: {total_variance: ...}
//   training: {takes: [...], frames, segments: [per class], rms_error, rms_baseline,
//              exvis_version}
#pragma once

#include <filesystem>

#include "base/status.h"
#include "models/viseme/viseme_model.h"

namespace exvis::viseme {

inline constexpr int kVisemeSchemaVersion = 1;

Status save_viseme_bundle(const VisemeModel& model, const std::filesystem::path& folder,
                          bool overwrite = false);

// Messages start with the bundle.yaml path and name the key.
StatusOr<VisemeModel> load_viseme_bundle(const std::filesystem::path& folder);

}  // namespace exvis::viseme
