// source.openface_csv: an OpenFace 2 CSV (68 3-D landmarks per video frame) as a face sequence.
#include <filesystem>
#include <string>
#include <utility>

#include "base/sequence.h"
#include "base/status.h"
#include "formats/openface_csv.h"
#include "formats/rigid_align.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::source {

// Example config:
//   - id: neutral
//     type: source.openface_csv
//     params: {path: takes/01-01-01-01-01-01-01.csv, align: true, min_confidence: 0.8}
//
// Frames are T x 204 (68 landmarks, mm, OpenFace's camera coordinates: x right, y down, z away
// from the camera). With `align`, each frame is rigidly fitted (rotation + translation,
// Procrustes) on the stable landmarks (nose, eye corners) to the take's own generalized
// Procrustes mean, which removes head pose: the result is in the pose of the first frame,
// centred at the stable points' centroid. Without it, head motion stays in the frames (what
// transform.expression wants: it aligns to its bundle's reference and keeps the head motion).
class OpenFaceCsvNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Output<Sequence> kSequence{"sequence"};
  static constexpr pipeline::Param<std::filesystem::path> kPath{"path"};
  static constexpr pipeline::Param<bool> kAlign{"align"};
  static constexpr pipeline::Param<double> kMinConfidence{"min_confidence"};
  static constexpr pipeline::Param<std::string> kLowConfidence{"low_confidence"};
  static constexpr pipeline::Param<double> kFrameRate{"frame_rate"};

  static pipeline::Contract contract() {
    pipeline::Contract c("reads an OpenFace 2 CSV: 68 3-D landmarks per frame (mm)");
    c.output(kSequence, "T x 204 frames in mm at the video's frame rate, no topology");
    c.param(kPath, "the OpenFace CSV file").required();
    c.param(kAlign,
            "remove head pose: rigid Procrustes fit of every frame to the take's own mean on "
            "the stable landmarks (nose, eye corners)")
        .default_value(false);
    c.param(kMinConfidence,
            "frames below this tracking confidence are low (0: only frames with success = 0)")
        .at_least(0)
        .at_most(1)
        .default_value(0.0);
    c.param(kLowConfidence,
            "what to do with low frames: error (name the first), drop them, or keep them")
        .one_of({"error", "drop", "keep"})
        .default_value("error");
    c.param(kFrameRate, "frames per second; 0 measures it from the timestamp column")
        .at_least(0)
        .default_value(0.0);
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kPath);
    align_ = params.get(kAlign);
    options_.min_confidence = params.get(kMinConfidence);
    options_.frame_rate = params.get(kFrameRate);
    const std::string policy = params.get(kLowConfidence);
    options_.low_confidence = policy == "drop"   ? formats::LowConfidencePolicy::kDrop
                              : policy == "keep" ? formats::LowConfidencePolicy::kKeep
                                                 : formats::LowConfidencePolicy::kError;
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    if (ctx.has(kSequence)) return ok_status();  // preset by the caller
    StatusOr<formats::OpenFaceTake> take = formats::read_openface_csv(path_, options_);
    if (!take.ok()) return take.status();
    Sequence sequence = std::move(take->sequence);
    if (align_) {
      formats::RigidAlignOptions options;
      options.fit_points = formats::kOpenFaceStablePoints;
      StatusOr<formats::RigidAlignment> aligned = formats::align_to_mean(sequence.frames, options);
      if (!aligned.ok()) return aligned.status().with_context(sequence.name + ": rigid alignment");
      sequence.frames = std::move(aligned->frames);
    }
    ctx.set(kSequence, std::move(sequence));
    return ok_status();
  }

 private:
  std::filesystem::path path_;
  bool align_ = false;
  formats::OpenFaceOptions options_;
};

EXVIS_REGISTER_NODE(OpenFaceCsvNode, "source.openface_csv");

}  // namespace exvis::source
