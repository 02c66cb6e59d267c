// glTF 2.0 binary (.glb) output of face animations, in two modes.
//
// Morph-target mode (exact and small): the base mesh is the mean shape, the K shape-model
// components are morph targets (POSITION displacements), and their per-frame coefficients are
// an animation of the morph weights (one key per frame at the sequence's frame rate, LINEAR).
// A viewer then shows x(t) = mean + sum_k b_k(t) P_k, the shape model's reconstruction (paper
// eq. 1). The target names are in mesh.extras.targetNames.
//
// Baked mode (any sequence): the base mesh is the first frame and frame t (t >= 1) is morph
// target t - 1, with the weight animation switching from one target to the next at each frame
// (one-hot keys: LINEAR blends neighbouring frames, STEP holds each frame). Long sequences store
// the weights as a sparse accessor (T nonzeros instead of T x (T - 1) values).
//
// Without triangles the points are written as a POINTS primitive (landmarks); with a topology,
// as an indexed triangle mesh. Files are written atomically and pass the Khronos glTF validator.
//
// Example:
//   GlbOptions options;
//   options.position_scale = 0.001;      // OpenFace mm -> glTF metres
//   options.camera_to_gltf_axes = true;  // OpenFace camera (y down, z forward) -> glTF (y up)
//   write_glb_baked("happy.glb", seq.frames, seq.frame_rate, seq.topology, options);
//   write_glb_morph_targets("happy_pca.glb", mean, components, coefficients, 29.97,
//                           mesh.topology, {"pc1", "pc2", "pc3"}, options);
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "base/npy.h"
#include "base/sequence.h"
#include "base/status.h"

namespace exvis::formats {

enum class WeightInterpolation { kLinear, kStep };

struct GlbOptions {
  std::string name = "face";  // node, mesh and animation name
  // Multiplies every position and displacement (glTF's unit is the metre; OpenFace gives mm).
  double position_scale = 1.0;
  // Rotates the node by 180 degrees about x, turning camera coordinates (x right, y down, z away
  // from the camera, as OpenFace's) into glTF's (y up, the face looking along +z). The data stay
  // as given; only the node transform changes.
  bool camera_to_gltf_axes = false;
  // Per-vertex normals (needs triangles) and their per-target changes. In morph-target mode a
  // target's normal change is the first-order change per unit weight (exact for small weights).
  bool normals = false;
  WeightInterpolation baked_interpolation = WeightInterpolation::kLinear;  // baked mode only
  // Baked mode: above this many weight values (T x (T - 1)), the weights are stored sparse.
  int64_t max_dense_weights = int64_t{1} << 22;
};

// mean: 3n; components: K x 3n (row k = displacement of target k, per unit weight);
// coefficients: T x K (row t = the weights at time t / frame_rate s); target_names: K or empty
// (then "component_1", ...).
StatusOr<std::string> glb_morph_targets(const Eigen::Ref<const Eigen::VectorXf>& mean,
                                        const Eigen::Ref<const RowMatrixXf>& components,
                                        const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                        double frame_rate, const Topology& topology,
                                        const std::vector<std::string>& target_names,
                                        const GlbOptions& options = {});
Status write_glb_morph_targets(const std::filesystem::path& path,
                               const Eigen::Ref<const Eigen::VectorXf>& mean,
                               const Eigen::Ref<const RowMatrixXf>& components,
                               const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                               double frame_rate, const Topology& topology,
                               const std::vector<std::string>& target_names,
                               const GlbOptions& options = {});

// frames: T x 3n at frame_rate frames per second. One frame gives a still mesh.
StatusOr<std::string> glb_baked(const Eigen::Ref<const Frames>& frames, double frame_rate,
                                const Topology& topology, const GlbOptions& options = {});
Status write_glb_baked(const std::filesystem::path& path, const Eigen::Ref<const Frames>& frames,
                       double frame_rate, const Topology& topology, const GlbOptions& options = {});
Status write_glb_baked(const std::filesystem::path& path, const Sequence& sequence,
                       const GlbOptions& options = {});

}  // namespace exvis::formats
