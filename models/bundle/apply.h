// A bundle applied to a sequence as captured: head pose kept, expression changed.
//
// When the bundle carries a rigid-alignment reference (landmark corpora do), every frame is
// fitted to it on the bundle's fit points, as the training frames were, transformed there, and
// moved back by the inverse fit; otherwise the frames are transformed as they are.
//
//   StatusOr<Sequence> happy = bundle::apply_bundle(bundle, "happy.bundle", neutral, {});
#pragma once

#include <filesystem>

#include "base/sequence.h"
#include "base/status.h"
#include "models/bundle/bundle.h"

namespace exvis::bundle {

struct ApplyOptions {
  expression::TransformMode mode = expression::TransformMode::kLevel;
  expression::Reconstruction reconstruction = expression::Reconstruction::kResidual;
  // 1: the transform as trained; 0: the neutral input; between: frames blended linearly.
  double intensity = 1.0;
};

// Errors name the bundle folder or the sequence: frames that do not fit the bundle
// (check_compatible), no frames, an intensity outside [0, 2], a failed rigid fit.
StatusOr<Sequence> apply_bundle(const Bundle& bundle, const std::filesystem::path& folder,
                                const Sequence& input, const ApplyOptions& options);

// The sequence's frames in the bundle's space: fitted to its reference pose when it has one,
// else as they are (the space the bundle's ICs are measured in).
StatusOr<Frames> frames_in_bundle_pose(const Bundle& bundle, const Sequence& input);

}  // namespace exvis::bundle
