// An exact morph-target basis for one sequence: its own PCA, with as many components as it takes
// to reproduce every frame to a tolerance (what sink.gltf writes in morph mode).
#pragma once

#include <Eigen/Core>

#include "base/npy.h"
#include "base/status.h"

namespace exvis::sink {

// x(t) ~ mean + sum_k coefficients(t, k) components.row(k) (paper eq. 1 with the sequence's own
// shape model), to within max_error in every value.
struct MorphBasis {
  Eigen::VectorXf mean;          // 3n, the mean frame
  RowMatrixXf components;        // K x 3n, orthonormal rows (PCA directions, largest first)
  Eigen::MatrixXd coefficients;  // T x K, row t = the weights of frame t
  double extent = 0.0;     // largest side of the box around every point of every frame (data units)
  double max_error = 0.0;  // max over frames and values of |reconstruction - frame| (data units)
};

// Fits the PCA of `frames` (T x 3n, exact solver) and keeps the fewest leading components for
// which every value of every frame is reproduced within tolerance * extent. A sequence that is
// already within that of its mean frame (one frame, or no movement) gets K = 0.
// Cost: the exact PCA, O(min(T, 3n)^2 max(T, 3n)), plus O(K T 3n) to measure the error.
StatusOr<MorphBasis> fit_morph_basis(const Eigen::Ref<const Frames>& frames, double tolerance);

}  // namespace exvis::sink
