// sink.gltf: writes a face sequence as a glTF 2.0 binary (.glb) animation, atomically.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "base/file_util.h"
#include "base/sequence.h"
#include "base/status.h"
#include "formats/gltf.h"
#include "modules/sink/morph_basis.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::sink {
namespace {

std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace

// Example config:
//   - id: glb
//     type: sink.gltf
//     inputs: {sequence: happy.sequence}
//     params: {path: out/happy.glb, mode: morph, position_scale: 0.001}   # mm -> m
//
// Two modes (formats/gltf.h):
//   morph: the base mesh is the sequence's mean frame, the morph targets are the sequence's own
//     PCA components and the weights their per-frame coefficients. The node fits that PCA itself
//     (exact solver) and keeps the fewest components that reproduce every value of every frame
//     within `tolerance` x the largest side of the sequence's bounding box, so the file shows
//     the input, not an approximation of it; a still sequence becomes a still mesh. (A basis
//     given as an input, e.g. a bundle's shape model, would drop what it does not represent.)
//     How many components that takes depends on the data: meshes from a
//     model need few; tracked landmarks carry noise in every direction. Measured on a RAVDESS
//     OpenFace take (98 frames, face ~0.15 m): tolerance 1e-4 (15 um) keeps 92 components
//     (142 kB, baked: 149 kB), 1e-3 keeps 26 (42 kB), 3e-3 keeps 16 (27 kB).
//   baked: the base mesh is frame 0 and frame t is morph target t - 1, switched on at time t.
// Landmarks without triangles are written as points. The file appears only when complete.
class GltfSinkNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Input<Sequence> kSequence{"sequence"};
  static constexpr pipeline::Output<std::filesystem::path> kFile{"file"};
  static constexpr pipeline::Param<std::filesystem::path> kPath{"path"};
  static constexpr pipeline::Param<std::string> kMode{"mode"};
  static constexpr pipeline::Param<double> kPositionScale{"position_scale"};
  static constexpr pipeline::Param<bool> kNormals{"normals"};
  static constexpr pipeline::Param<bool> kCameraAxes{"camera_axes"};
  static constexpr pipeline::Param<double> kTolerance{"tolerance"};

  static pipeline::Contract contract() {
    pipeline::Contract c("writes a face sequence as an animated glTF binary (.glb)");
    c.input(kSequence, "the frames to write, at their frame rate")
        .output(kFile, "the .glb file written");
    c.param(kPath, "the .glb file to write (its folder is created)").required();
    c.param(kMode,
            "morph: the sequence's own PCA as morph targets (exact to `tolerance`); baked: one "
            "morph target per frame")
        .one_of({"morph", "baked"})
        .default_value("morph");
    c.param(kPositionScale, "multiplies every position: 0.001 turns mm (OpenFace) into metres")
        .greater_than(0)
        .default_value(0.001);
    c.param(kNormals, "write per-vertex normals (needs triangles)").default_value(false);
    c.param(kCameraAxes,
            "the data are in camera coordinates (y down, z away from the camera, as OpenFace's): "
            "turn the node so that the face is upright in glTF (y up)")
        .default_value(true);
    c.param(kTolerance,
            "morph mode: largest error allowed in any value, as a fraction of the sequence's "
            "bounding-box size")
        .greater_than(0)
        .less_than(1)
        .default_value(1e-4);
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kPath);
    morph_ = params.get(kMode) == "morph";
    options_.position_scale = params.get(kPositionScale);
    options_.normals = params.get(kNormals);
    options_.camera_to_gltf_axes = params.get(kCameraAxes);
    tolerance_ = params.get(kTolerance);
    options_.name = path_.stem().string();  // node, mesh and animation name in viewers
    if (options_.name.empty()) options_.name = "face";
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    if (ctx.has(kFile)) return ok_status();  // written before (e.g. by a resumed batch)
    const Sequence& sequence = ctx.get(kSequence);
    if (sequence.num_frames() == 0) {
      return invalid_input("the sequence '" + sequence.name + "' has no frames");
    }
    if (Status s = prepare_output(path_); !s.ok()) return s;
    if (Status s = morph_ ? write_morph(sequence) : write_glb_baked(path_, sequence, options_);
        !s.ok()) {
      return s;
    }
    ctx.set(kFile, path_);
    return ok_status();
  }

 private:
  Status write_morph(const Sequence& sequence) {
    StatusOr<MorphBasis> basis = fit_morph_basis(sequence.frames, tolerance_);
    if (!basis.ok()) return basis.status().with_context("'" + sequence.name + "'");
    if (basis->max_error > tolerance_ * basis->extent) {
      return numerical_error("'" + sequence.name + "': the sequence's own PCA reproduces it only to " +
                             format_number(basis->max_error) + " (data units), expected " +
                             format_number(tolerance_ * basis->extent) + "; use mode: baked");
    }
    if (basis->components.rows() == 0) {
      // No movement beyond the tolerance: a still mesh of the mean frame.
      return write_glb_baked(path_, basis->mean.transpose(), sequence.frame_rate, sequence.topology,
                             options_);
    }
    std::vector<std::string> names;
    for (Eigen::Index k = 0; k < basis->components.rows(); ++k) {
      names.push_back("pc" + std::to_string(k + 1));
    }
    return write_glb_morph_targets(path_, basis->mean, basis->components, basis->coefficients,
                                   sequence.frame_rate, sequence.topology, names, options_);
  }

  std::filesystem::path path_;
  bool morph_ = true;
  double tolerance_ = 1e-4;
  formats::GlbOptions options_;
};

EXVIS_REGISTER_NODE(GltfSinkNode, "sink.gltf");

}  // namespace exvis::sink
