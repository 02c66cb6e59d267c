// FastICA (Hyvarinen 1999, paper ref. [16]): fixed-point ICA with whitening, paper eq. 2-3.
//
// Samples are rows: X is N x m (N observations of m mixed signals, e.g. PCA coefficients per
// frame). The model is x = A s + mean, s = W (x - mean); with unit-variance whitening the
// sources have unit variance, as scikit-learn's whiten='unit-variance'.
//
// The iteration follows scikit-learn 1.2 (sklearn.decomposition.FastICA with whiten_solver='eigh'):
// the same whitening (eigenvectors of the centred scatter matrix, sorted by decreasing
// eigenvalue, each signed so its first entry is positive), the same start (the seed draws the
// initial matrix exactly as numpy.random.RandomState(seed).normal(size=(k, k))), the same update
// and the same stopping rule, so a seed gives the solution scikit-learn gives for that
// random_state, to rounding.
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
  double alpha = 1.0;        // logcosh: G(u) = log cosh(alpha u) / alpha, alpha in [1, 2]
  int components = 0;        // k; 0 = as many as input dimensions (m)
  int max_iterations = 200;  // parallel: updates of W; deflation: updates of each row of W
  // Parallel: stop when max_j | |<w_j, w_j_old>| - 1 | < tolerance (w_j = rows of the
  // rotation in whitened space); deflation: the same per component. As scikit-learn's tol.
  double tolerance = 1e-4;
  uint64_t seed = 0;  // in [0, 2^32): draws the start, see default_initial_unmixing()
  // Optional k x k start in whitened space (scikit-learn's w_init, R fastICA's w.init);
  // empty = default_initial_unmixing(k, seed).
  Eigen::MatrixXd initial_unmixing = {};
};

struct FastIcaResult {
  Eigen::MatrixXd unmixing;   // W, k x m: s = W (x - mean), each source of unit variance
  Eigen::MatrixXd mixing;     // A, m x k: x = A s + mean (pseudo-inverse of W)
  Eigen::VectorXd mean;       // m, mean of the training samples
  Eigen::MatrixXd whitening;  // K, k x m: K (x - mean) has identity covariance (divisor N)
  int iterations = 0;         // parallel: iterations; deflation: the most any component took
  bool converged = false;     // parallel: W settled; deflation: every component settled
  double final_change = 0.0;  // the convergence measure at the last iteration (largest over
                              // components for deflation)

  // N x k sources of N x m samples: s = W (x - mean). x must have mean.size() columns; a
  // matrix with another number of columns gives an empty result.
  Eigen::MatrixXd sources(const Eigen::Ref<const Eigen::MatrixXd>& x) const;
};

// Fits FastICA. Not converging within max_iterations is reported in the result (converged =
// false), not as an error; NaN input, too few samples or a singular covariance are errors.
// Deterministic: the same input, options and seed give bit-identical results, whatever the
// number of threads (samples are reduced in fixed blocks, in block order).
StatusOr<FastIcaResult> fast_ica(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                 const FastIcaOptions& options = {});

// The default k x k start for a seed: N(0, 1) draws, row by row, bit-identical to
// numpy.random.RandomState(seed).normal(size=(k, k)) (MT19937 and the polar method), which is
// what scikit-learn draws for random_state=seed. seed must be below 2^32 (an empty matrix
// otherwise, as for k < 1).
Eigen::MatrixXd default_initial_unmixing(int components, uint64_t seed);

// Amari index of the product P = W_est A_true (0 = perfect separation up to scale/permutation),
// normalised to [0, 1]: (1 / (2k(k-1))) * [sum_i (sum_j |p_ij| / max_j |p_ij| - 1) +
// sum_j (sum_i |p_ij| / max_i |p_ij| - 1)]. NaN when P is not square, is empty or has a row or
// column of zeros; 0 for a non-zero 1 x 1 P.
double amari_index(const Eigen::Ref<const Eigen::MatrixXd>& p);

}  // namespace exvis::ica
