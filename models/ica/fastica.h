// FastICA (Hyvarinen 1999, paper ref. [16]): fixed-point ICA with whitening, paper eq. 2-3.
//
// Samples are rows: X is N x m (N observations of m mixed signals, e.g. PCA coefficients per
// frame). The model is x = A s + mean, s = W (x - mean); with unit-variance whitening the
// sources have unit variance, as scikit-learn's whiten='unit-variance'.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "base/status.h"

namespace exvis::ica {

enum class IcaAlgorithm { kParallel, kDeflation };  // parallel = symmetric decorrelation
enum class IcaContrast { kLogcosh, kExp, kCube };

struct FastIcaOptions {
  IcaAlgorithm algorithm = IcaAlgorithm::kParallel;
  IcaContrast contrast = IcaContrast::kLogcosh;
  double alpha = 1.0;          // logcosh: G(u) = log cosh(alpha u) / alpha, alpha in [1, 2]
  int components = 0;          // 0 = as many as input dimensions
  int max_iterations = 200;
  double tolerance = 1e-4;     // stop when max_j (1 - |<w_j, w_j_old>|) < tolerance
  uint64_t seed = 0;           // initial unmixing matrix drawn from N(0, 1) with this seed
};

struct FastIcaResult {
  Eigen::MatrixXd unmixing;   // W, k x m: s = W (x - mean)
  Eigen::MatrixXd mixing;     // A, m x k: x = A s + mean (pseudo-inverse of W)
  Eigen::VectorXd mean;       // m, mean of the training samples
  int iterations = 0;         // parallel: iterations; deflation: the most any component took
  bool converged = false;
  double final_change = 0.0;  // the convergence measure at the last iteration

  // N x k sources of N x m samples: s = W (x - mean).
  Eigen::MatrixXd sources(const Eigen::Ref<const Eigen::MatrixXd>& x) const;
};

// Fits FastICA. Not converging within max_iterations is reported in the result (converged =
// false), not as an error; NaN input, too few samples or a singular covariance are errors.
StatusOr<FastIcaResult> fast_ica(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                 const FastIcaOptions& options = {});

// Amari index of the product P = W_est A_true (0 = perfect separation up to scale/permutation).
double amari_index(const Eigen::Ref<const Eigen::MatrixXd>& p);

}  // namespace exvis::ica
