#include "models/bundle/apply.h"

#include <cmath>
#include <string>
#include <vector>

#include "formats/rigid_align.h"

namespace exvis::bundle {
namespace {

StatusOr<formats::RigidAlignment> fit_to_reference(const RigidReference& alignment,
                                                   const Sequence& input) {
  formats::RigidAlignOptions fit;
  fit.fit_points = alignment.fit_points;
  fit.with_scale = alignment.with_scale;
  StatusOr<formats::RigidAlignment> aligned =
      formats::align_to_reference(input.frames, alignment.reference, fit);
  if (!aligned.ok()) {
    return aligned.status().with_context("'" + input.name +
                                         "': rigid alignment to the bundle's reference");
  }
  return aligned;
}

}  // namespace

StatusOr<Frames> frames_in_bundle_pose(const Bundle& bundle, const Sequence& input) {
  if (bundle.alignment.empty()) return input.frames;
  StatusOr<formats::RigidAlignment> aligned = fit_to_reference(bundle.alignment, input);
  if (!aligned.ok()) return aligned.status();
  return std::move(aligned->frames);
}

StatusOr<Sequence> apply_bundle(const Bundle& bundle, const std::filesystem::path& folder,
                                const Sequence& input, const ApplyOptions& options) {
  if (Status s = check_compatible(bundle, folder, input); !s.ok()) return s;
  if (input.num_frames() == 0) return invalid_input("the sequence '" + input.name + "' has no frames");
  if (!(options.intensity >= 0.0 && options.intensity <= 2.0)) {
    return invalid_input("intensity must be in [0, 2], got " + std::to_string(options.intensity));
  }
  const RigidReference& alignment = bundle.alignment;
  std::vector<formats::RigidTransform> back;
  const Frames* posed = &input.frames;  // the frames in the bundle's pose
  formats::RigidAlignment aligned;      // filled when the bundle has a reference pose
  if (!alignment.empty()) {
    StatusOr<formats::RigidAlignment> fit = fit_to_reference(alignment, input);
    if (!fit.ok()) return fit.status();
    aligned = *std::move(fit);
    back.reserve(aligned.transforms.size());
    for (const formats::RigidTransform& t : aligned.transforms) {
      back.push_back(formats::inverse_of(t));
    }
    posed = &aligned.frames;
  }
  StatusOr<Frames> transformed =
      expression::transform_frames(bundle.model, *posed, options.mode, options.reconstruction);
  if (!transformed.ok()) return transformed.status().with_context("'" + input.name + "'");

  Sequence output;
  output.frames = back.empty() ? *std::move(transformed) : formats::apply_transforms(*transformed, back);
  if (options.intensity != 1.0) {
    output.frames = input.frames + static_cast<float>(options.intensity) * (output.frames - input.frames);
  }
  output.frame_rate = input.frame_rate;
  output.topology = input.topology.empty() ? bundle.topology : input.topology;
  output.name = input.name + " (" + bundle.model.expression + ")";
  return output;
}

}  // namespace exvis::bundle
