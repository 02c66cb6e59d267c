// PCA shape model of face frames, paper eq. 1 and 4: x = mean + P b, b = P^T (x - mean).
//
// Frames are rows: a T x 3n float matrix, frame t = (x0, y0, z0, x1, ...) of n vertices or
// landmarks. Eq. 4 in the paper prints b = P^T (mean - x), which contradicts eq. 1; exvis uses
// x - mean throughout.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "base/npy.h"
#include "base/status.h"

namespace exvis::shape {

struct PcaOptions {
  // Components to keep: a count, or (when components == 0) the smallest count whose explained
  // variance reaches variance_fraction of the total.
  int components = 0;
  double variance_fraction = 0.95;
  // kAuto: exact eigendecomposition when min(T, 3n) is small, randomized subspace iteration on
  // the implicitly centred data otherwise (never a second copy of the frames).
  enum class Solver { kAuto, kExact, kRandomized };
  Solver solver = Solver::kAuto;
  uint64_t seed = 0;
};

struct ShapeModel {
  Eigen::VectorXf mean;                // 3n
  RowMatrixXf components;              // k x 3n, row j = unit-norm principal direction j (P^T)
  Eigen::VectorXd explained_variance;  // k, variance along each component (ddof = 1)
  double total_variance = 0.0;         // sum of the per-dimension variances (ddof = 1)

  int dims() const { return static_cast<int>(mean.size()); }
  int size() const { return static_cast<int>(components.rows()); }
  double explained_fraction() const;

  // b = P^T (x - mean): T x k coefficients, row = frame.
  Eigen::MatrixXd project(const Eigen::Ref<const Frames>& frames) const;
  // x = mean + P b into a caller-owned T x 3n buffer (reuse it across calls: no allocation).
  void reconstruct(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                   Eigen::Ref<Frames> out) const;
  Frames reconstruct(const Eigen::Ref<const Eigen::MatrixXd>& coefficients) const;
};

// Fits the shape model to T >= 2 frames. Errors name the bad frame (NaN/Inf) or the option.
StatusOr<ShapeModel> fit_shape_model(const Eigen::Ref<const Frames>& frames,
                                     const PcaOptions& options = {});

}  // namespace exvis::shape
