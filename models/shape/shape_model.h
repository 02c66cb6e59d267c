// PCA shape model of face frames, paper eq. 1 and 4: x = mean + P b, b = P^T (x - mean).
//
// Frames are rows: a T x 3n float matrix, frame t = (x0, y0, z0, x1, ...) of n vertices or
// landmarks. Eq. 4 in the paper prints b = P^T (mean - x), which contradicts eq. 1; exvis uses
// x - mean throughout.
//
// Fitting never copies the frames: the data are centred block by block as they are read (5,000
// x 70,110 float frames, 1.4 GB, need about 50 MB more while they are fitted). Components match
// exact PCA (scikit-learn's PCA(svd_solver='full')) up to sign; each component is signed so that
// its entry of largest magnitude is positive (the first such entry on ties).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "base/npy.h"
#include "base/status.h"

namespace exvis::shape {

struct PcaOptions {
  // Components to keep: a count, or (when components == 0) the smallest count whose explained
  // variance reaches variance_fraction of the total (1 = every component with variance).
  int components = 0;
  double variance_fraction = 0.95;
  // kExact: eigendecomposition, in double, of the smaller of the Gram matrix X_c X_c^T (T x T)
  // and the scatter matrix X_c^T X_c (3n x 3n). kRandomized: randomized block Krylov
  // subspace iteration (Halko, Martinsson & Tropp 2011; Musco & Musco 2015) on the implicitly
  // centred data from a seeded Gaussian start, with a Rayleigh-Ritz step after every pass over
  // the frames, run until the kept components converge (see tolerance).
  // kAuto: kExact for small problems (see kExactMaxDimension), kRandomized otherwise.
  enum class Solver { kAuto, kExact, kRandomized };
  Solver solver = Solver::kAuto;
  // Arithmetic of the randomized solver's passes over the frames. kFloat doubles the SIMD width
  // and halves the scratch memory; its rounding limits the relative residual of components whose
  // variance is far below the largest one (about 1e-7 x lambda_1 / lambda_j). kAuto: float for
  // data with at least kFloatMinValues values, double below. The statistics, the small
  // eigenproblems and the exact solver are always double.
  enum class Precision { kAuto, kFloat, kDouble };
  Precision precision = Precision::kAuto;
  // Randomized solver: block size = kept components + oversampling (the block grows by itself
  // when convergence is slow or the variance fraction needs more components), the cap on
  // passes over the frames, and the stopping rule: every kept component j has
  // ||C v_j - lambda_j v_j|| <= tolerance * lambda_j (C = covariance), so its direction is
  // within tolerance * lambda_j / gap_j of the exact one (gap_j = distance to the nearest other
  // eigenvalue) and its variance within tolerance^2 * lambda_j^2 / gap_j.
  int oversampling = 8;
  int max_iterations = 100;
  double tolerance = 1e-6;
  uint64_t seed = 0;  // draws the randomized start; same frames + options = bit-identical model
};

// kAuto uses the exact solver when min(T, 3n) <= kExactMaxDimension, or (for a component
// count k) when min(T, 3n) <= 8 (k + oversampling). The exact solver costs O(T 3n min(T, 3n));
// measured for 10 components on T x 70,110 frames: 0.19 s exact vs 0.15 s randomized at
// T = 300, 0.65 vs 0.28 s at 600, 3.7 vs 0.58 s at 1,200.
inline constexpr int kExactMaxDimension = 400;
// Values (T x 3n) from which kAuto runs the randomized solver in float.
inline constexpr int64_t kFloatMinValues = int64_t{1} << 22;

// How a fit went: for logs and benchmarks.
struct PcaFitInfo {
  PcaOptions::Solver solver = PcaOptions::Solver::kExact;  // the one used, never kAuto
  bool single_precision = false;  // randomized passes ran in float
  int passes = 0;                 // passes over the frames, the statistics pass included
  int block_size = 0;             // randomized: dimension of the final Krylov basis
  double max_relative_residual = 0.0;  // randomized: max_j ||C v_j - lambda_j v_j|| / lambda_j
};

struct ShapeModel {
  Eigen::VectorXf mean;                // 3n
  RowMatrixXf components;              // k x 3n, row j = unit-norm principal direction j (P^T)
  Eigen::VectorXd explained_variance;  // k, variance along each component (ddof = 1)
  double total_variance = 0.0;         // sum of the per-dimension variances (ddof = 1)

  int dims() const { return static_cast<int>(mean.size()); }
  int size() const { return static_cast<int>(components.rows()); }
  double explained_fraction() const;

  // ok when `frames` has dims() values a frame; `what` names the frames in the message.
  Status check_frames(const Eigen::Ref<const Frames>& frames, const std::string& what) const;
  // ok when `coefficients` has size() columns.
  Status check_coefficients(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                            const std::string& what) const;

  // b = P^T (x - mean): T x k coefficients, row = frame. Needs frames.cols() == dims().
  Eigen::MatrixXd project(const Eigen::Ref<const Frames>& frames) const;
  // x = mean + P b into a caller-owned T x 3n buffer (reuse it across calls: no allocation, and
  // memory that was written before is 50-100x faster to write than freshly allocated memory).
  // Needs coefficients.cols() == size(), out.rows() == coefficients.rows(), out.cols() == dims().
  void reconstruct(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                   Eigen::Ref<Frames> out) const;
  Frames reconstruct(const Eigen::Ref<const Eigen::MatrixXd>& coefficients) const;
};

// Fits the shape model to T >= 2 frames. Errors name the bad frame and value (NaN/Inf) or the
// option. `info`, when given, receives how the fit went.
StatusOr<ShapeModel> fit_shape_model(const Eigen::Ref<const Frames>& frames,
                                     const PcaOptions& options = {},
                                     PcaFitInfo* info = nullptr);

}  // namespace exvis::shape
