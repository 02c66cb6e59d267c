// FastICA: whitening, the parallel and deflation fixed-point iterations (paper eq. 2-3) and the
// Amari index.
//
// Layout: the whitened samples are held once, component-major in blocks of kBlockSamples
// samples (row j of a block = whitened component j over its samples), so every pass streams
// contiguous rows. Each iteration runs over the blocks in parallel (oneTBB): per block Y = W Z_b
// (register-tiled kernel), the contrast g in place (vectorised), P_b = g(Y) Z_b^T into the
// block's own partial sum. The partials are then added in block order, so results never depend
// on the thread count or the schedule.
#include "models/ica/fastica.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace exvis::ica {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using ComponentMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Samples per block. The partition depends on N only, never on the number of threads, and the
// per-block partial sums are added in block order: bit-identical results from run to run and
// from 1 to many threads. A block of 256 samples x 20 components of doubles is 40 KiB, so the
// block and its projections stay in L1/L2 between the two products.
constexpr Index kBlockSamples = 256;

// A covariance eigenvalue at or below this fraction of the largest counts as zero: whitening
// would amplify rounding in that direction by more than 1e6.
constexpr double kSingularRatio = 1e-12;

constexpr uint64_t kSeedLimit = uint64_t{1} << 32;

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::string shape_string(Index rows, Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

class BlockPartition {
 public:
  explicit BlockPartition(Index samples) : samples_(samples) {}
  Index count() const { return (samples_ + kBlockSamples - 1) / kBlockSamples; }
  Index begin(Index block) const { return block * kBlockSamples; }
  Index size(Index block) const { return std::min(kBlockSamples, samples_ - begin(block)); }

 private:
  Index samples_;
};

// Runs body(block) for every block on the oneTBB pool. Each block writes only its own column
// of a partials matrix, so the schedule cannot change any result.
template <typename Body>
void for_each_block(const BlockPartition& blocks, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<Index>(0, blocks.count()),
                    [&](const tbb::blocked_range<Index>& range) {
                      for (Index b = range.begin(); b != range.end(); ++b) body(b);
                    });
}

// Sum of the columns of `partials` (one column per block), strictly in block order.
VectorXd sum_in_block_order(const MatrixXd& partials) {
  VectorXd total = partials.col(0);
  for (Index b = 1; b < partials.cols(); ++b) total += partials.col(b);
  return total;
}

// k x N samples stored block by block: block b holds its k rows of kBlockSamples doubles one
// after the other (row stride kBlockSamples), so that a block is one contiguous stream for the
// prefetchers rather than k streams N apart. The last block's rows are padded, never read.
class BlockedSamples {
 public:
  BlockedSamples(Index rows, Index samples)
      : rows_(rows),
        samples_(samples),
        data_(rows * BlockPartition(samples).count() * kBlockSamples) {}
  Index rows() const { return rows_; }
  Index samples() const { return samples_; }
  double* block(Index b) { return data_.data() + b * rows_ * kBlockSamples; }
  const double* block(Index b) const { return data_.data() + b * rows_ * kBlockSamples; }

 private:
  Index rows_;
  Index samples_;
  VectorXd data_;  // uninitialised: blocks are first written in parallel, by their own thread
};

// numpy.random.RandomState(seed).normal(): MT19937 seeded with init_genrand (as std::mt19937),
// doubles of 53 random bits from two 32-bit words, Marsaglia's polar method, the second value
// of each pair kept for the next call.
class LegacyNormal {
 public:
  explicit LegacyNormal(uint32_t seed) : engine_(seed) {}

  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double x1 = 0.0;
    double x2 = 0.0;
    double r2 = 0.0;
    do {
      x1 = 2.0 * uniform() - 1.0;
      x2 = 2.0 * uniform() - 1.0;
      r2 = x1 * x1 + x2 * x2;
    } while (r2 >= 1.0 || r2 == 0.0);
    const double f = std::sqrt(-2.0 * std::log(r2) / r2);
    spare_ = f * x1;
    has_spare_ = true;
    return f * x2;
  }

 private:
  double uniform() {
    const uint32_t a = static_cast<uint32_t>(engine_()) >> 5;
    const uint32_t b = static_cast<uint32_t>(engine_()) >> 6;
    return (a * 67108864.0 + b) / 9007199254740992.0;
  }

  std::mt19937 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

Status validate(const Eigen::Ref<const MatrixXd>& x, const FastIcaOptions& options, Index k) {
  const Index n = x.rows();
  const Index m = x.cols();
  if (n == 0 || m == 0) {
    return invalid_input("input is empty (" + shape_string(n, m) +
                         "); expected N samples (rows) x m dimensions (columns)");
  }
  if (options.components < 0 || options.components > m) {
    return invalid_input("components = " + std::to_string(options.components) +
                         " out of range: the input has " + std::to_string(m) +
                         " dimensions (columns); expected 1.." + std::to_string(m) +
                         ", or 0 for all");
  }
  if (n < k + 1) {
    return invalid_input("too few samples: " + std::to_string(n) + " rows for " +
                         std::to_string(k) + " components; at least " + std::to_string(k + 1) +
                         " expected (rows are samples)");
  }
  if (options.max_iterations < 1) {
    return invalid_input("max_iterations = " + std::to_string(options.max_iterations) +
                         ": at least 1 expected");
  }
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    return invalid_input("tolerance = " + format_number(options.tolerance) +
                         ": a finite positive number expected");
  }
  if (!(options.alpha >= 1.0 && options.alpha <= 2.0)) {
    return invalid_input("alpha = " + format_number(options.alpha) +
                         ": expected in [1, 2] (logcosh contrast)");
  }
  if (options.seed >= kSeedLimit) {
    return invalid_input("seed = " + std::to_string(options.seed) +
                         " out of range: expected below 2^32 (as numpy.random.RandomState)");
  }
  const MatrixXd& start = options.initial_unmixing;
  if (start.size() != 0) {
    if (start.rows() != k || start.cols() != k) {
      return invalid_input("initial_unmixing is " + shape_string(start.rows(), start.cols()) +
                           ", expected " + shape_string(k, k) + " (components x components)");
    }
    if (!start.allFinite()) return invalid_input("initial_unmixing has a nan or inf entry");
    const Index rank = Eigen::FullPivLU<MatrixXd>(start).rank();
    if (rank < k) {
      return invalid_input("initial_unmixing is singular (rank " + std::to_string(rank) + " of " +
                           std::to_string(k) + "); an invertible start is expected");
    }
  }
  return ok_status();
}

// The error for a non-finite input: the first offending sample (smallest row), and in that row
// the smallest column.
Status non_finite_error(const Eigen::Ref<const MatrixXd>& x) {
  Index row = x.rows();
  Index col = -1;
  for (Index c = 0; c < x.cols(); ++c) {
    for (Index r = 0; r < row; ++r) {
      if (!std::isfinite(x(r, c))) {
        row = r;
        col = c;
        break;
      }
    }
  }
  if (col < 0) {
    // Every value is finite, yet a column sum overflowed.
    return numerical_error(
        "the input values are too large: a column sum overflows to inf; "
        "rescale the samples");
  }
  const double value = x(row, col);
  const std::string what = std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  return numerical_error("row " + std::to_string(row) + ", column " + std::to_string(col) + " is " +
                         what +
                         ": samples must be finite (rows are samples, columns dimensions, "
                         "0-based)");
}

// The products of each iteration, Y = W Z and P = G Z^T (and those of whitening), on
// component-major blocks (rows of n contiguous samples with a row stride). With k ~ 20 a general
// GEMM spends as long packing its operands as multiplying them, so these kernels work on the rows
// in place: register tiles of Eigen packets (8 doubles with AVX-512), vectorised over samples.
namespace kernels {

namespace ei = Eigen::internal;
using Packet = ei::packet_traits<double>::type;
constexpr Index kLanes = ei::packet_traits<double>::size;

// The lanes of a packet added left to right (a fixed order, unlike a tree reduction we do not
// control).
double sum_lanes(const Packet& packet) {
  double lanes[kLanes];
  ei::pstoreu(lanes, packet);
  double sum = lanes[0];
  for (Index l = 1; l < kLanes; ++l) sum += lanes[l];
  return sum;
}

// R output rows of y = w z for the 2 * kLanes samples at z and y: 2R accumulators in registers.
template <int R>
void project_tile(const double* w, Index ldw, Index k, const double* z, Index ldz, double* y,
                  Index ldy) {
  Packet acc[R][2];
  for (int r = 0; r < R; ++r) acc[r][0] = acc[r][1] = ei::pset1<Packet>(0.0);
  for (Index j = 0; j < k; ++j) {
    const Packet z0 = ei::ploadu<Packet>(z + j * ldz);
    const Packet z1 = ei::ploadu<Packet>(z + j * ldz + kLanes);
    for (int r = 0; r < R; ++r) {
      const Packet wr = ei::pset1<Packet>(w[r * ldw + j]);
      acc[r][0] = ei::pmadd(wr, z0, acc[r][0]);
      acc[r][1] = ei::pmadd(wr, z1, acc[r][1]);
    }
  }
  for (int r = 0; r < R; ++r) {
    ei::pstoreu(y + r * ldy, acc[r][0]);
    ei::pstoreu(y + r * ldy + kLanes, acc[r][1]);
  }
}

// y (rows x n, row stride ldy) = w (rows x k, row-major, row stride ldw) z (k x n, row stride
// ldz). Samples outermost, so the k x 2 * kLanes slice of z stays in L1 for every row group.
void project(const double* w, Index ldw, Index rows, Index k, const double* z, Index ldz, Index n,
             double* y, Index ldy) {
  constexpr Index kStep = 2 * kLanes;
  const Index n_vec = n / kStep * kStep;
  for (Index t = 0; t < n_vec; t += kStep) {
    Index i = 0;
    for (; i + 8 <= rows; i += 8) {
      project_tile<8>(w + i * ldw, ldw, k, z + t, ldz, y + i * ldy + t, ldy);
    }
    for (; i + 4 <= rows; i += 4) {
      project_tile<4>(w + i * ldw, ldw, k, z + t, ldz, y + i * ldy + t, ldy);
    }
    for (; i < rows; ++i) {
      project_tile<1>(w + i * ldw, ldw, k, z + t, ldz, y + i * ldy + t, ldy);
    }
  }
  for (Index i = 0; i < rows; ++i) {
    for (Index t = n_vec; t < n; ++t) {
      double sum = 0.0;
      for (Index j = 0; j < k; ++j) sum += w[i * ldw + j] * z[j * ldz + t];
      y[i * ldy + t] = sum;
    }
  }
}

// An R x C tile of p(i, j) = sum_t g(i, t) z(j, t) over n samples: R x C accumulators in
// registers.
template <int R, int C>
void correlate_tile(const double* g, Index ldg, const double* z, Index ldz, Index n, double* p,
                    Index ldp) {
  const Index n_vec = n / kLanes * kLanes;
  Packet acc[R][C];
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < C; ++c) acc[r][c] = ei::pset1<Packet>(0.0);
  }
  for (Index t = 0; t < n_vec; t += kLanes) {
    Packet zc[C];
    for (int c = 0; c < C; ++c) zc[c] = ei::ploadu<Packet>(z + c * ldz + t);
    for (int r = 0; r < R; ++r) {
      const Packet gr = ei::ploadu<Packet>(g + r * ldg + t);
      for (int c = 0; c < C; ++c) acc[r][c] = ei::pmadd(gr, zc[c], acc[r][c]);
    }
  }
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < C; ++c) {
      double sum = sum_lanes(acc[r][c]);
      for (Index t = n_vec; t < n; ++t) sum += g[r * ldg + t] * z[c * ldz + t];
      p[r * ldp + c] = sum;
    }
  }
}

// p (a x b, row-major, row stride ldp) = g (a x n, row stride ldg) z^T (z: b x n, row stride
// ldz).
void correlate(const double* g, Index ldg, Index a, const double* z, Index ldz, Index b, Index n,
               double* p, Index ldp) {
  Index i = 0;
  for (; i + 4 <= a; i += 4) {
    Index j = 0;
    for (; j + 4 <= b; j += 4) {
      correlate_tile<4, 4>(g + i * ldg, ldg, z + j * ldz, ldz, n, p + i * ldp + j, ldp);
    }
    for (; j < b; ++j) {
      correlate_tile<4, 1>(g + i * ldg, ldg, z + j * ldz, ldz, n, p + i * ldp + j, ldp);
    }
  }
  for (; i < a; ++i) {
    Index j = 0;
    for (; j + 4 <= b; j += 4) {
      correlate_tile<1, 4>(g + i * ldg, ldg, z + j * ldz, ldz, n, p + i * ldp + j, ldp);
    }
    for (; j < b; ++j) {
      correlate_tile<1, 1>(g + i * ldg, ldg, z + j * ldz, ldz, n, p + i * ldp + j, ldp);
    }
  }
}

}  // namespace kernels

// The centred, whitened training samples and what produced them.
struct Whitened {
  VectorXd mean;           // m
  MatrixXd scatter;        // m x m: sum over samples of (x - mean)(x - mean)^T
  MatrixXd whitening;      // K, k x m: z = K (x - mean), (1/N) Z Z^T = I
  BlockedSamples z{0, 0};  // k x N, row j = whitened component j over all samples
};

// PCA whitening of the centred data, as scikit-learn's whiten_solver='eigh': eigenvectors of
// the scatter matrix by decreasing eigenvalue d_i, each signed so that its first entry is
// positive; K = sqrt(N) diag(d_i^-1/2) U_k^T.
StatusOr<Whitened> whiten(const Eigen::Ref<const MatrixXd>& x, Index k) {
  const Index n = x.rows();
  const Index m = x.cols();
  const BlockPartition blocks(n);
  Whitened out;

  MatrixXd partials(m, blocks.count());
  for_each_block(blocks, [&](Index b) {
    partials.col(b) = x.middleRows(blocks.begin(b), blocks.size(b)).colwise().sum().transpose();
  });
  out.mean = sum_in_block_order(partials) / static_cast<double>(n);
  if (!out.mean.allFinite()) return non_finite_error(x);

  // Each block is centred into a per-thread m x kBlockSamples component-major buffer rather
  // than copying the whole input.
  tbb::enumerable_thread_specific<ComponentMajor> centred_buffers(
      [m] { return ComponentMajor(m, kBlockSamples); });
  const auto centre = [&](Index b) -> const ComponentMajor& {
    ComponentMajor& buffer = centred_buffers.local();
    buffer.leftCols(blocks.size(b)) =
        (x.middleRows(blocks.begin(b), blocks.size(b)).rowwise() - out.mean.transpose())
            .transpose();
    return buffer;
  };

  partials.resize(m * m, blocks.count());
  for_each_block(blocks, [&](Index b) {
    const ComponentMajor& xc = centre(b);
    kernels::correlate(xc.data(), kBlockSamples, m, xc.data(), kBlockSamples, m, blocks.size(b),
                       partials.col(b).data(), m);
  });
  out.scatter = Eigen::Map<const MatrixXd>(sum_in_block_order(partials).data(), m, m);

  Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(out.scatter);
  if (eigen.info() != Eigen::Success) {
    return numerical_error("the eigendecomposition of the " + shape_string(m, m) +
                           " covariance did not converge");
  }
  // Eigen sorts increasingly; whitening uses the k largest.
  const VectorXd d = eigen.eigenvalues().reverse();
  MatrixXd u = eigen.eigenvectors().rowwise().reverse();
  const double largest = d(0);
  if (!(largest > 0.0)) {
    return numerical_error("covariance is zero: every column of the " + shape_string(n, m) +
                           " input is constant");
  }
  for (Index i = 0; i < k; ++i) {
    if (d(i) <= kSingularRatio * largest) {
      return numerical_error(
          "covariance is singular: eigenvalue " + std::to_string(i + 1) + " of " +
          std::to_string(m) + " (largest first) is " + format_number(d(i) / n) +
          " against a largest of " + format_number(largest / n) +
          "; the columns are linearly dependent (a constant, repeated or combined column); "
          "fit at most " +
          std::to_string(i) + " components");
    }
  }
  for (Index i = 0; i < k; ++i) {
    if (u(0, i) < 0.0) u.col(i) = -u.col(i);
  }
  out.whitening =
      (std::sqrt(static_cast<double>(n)) * d.head(k).cwiseSqrt().cwiseInverse()).asDiagonal() *
      u.leftCols(k).transpose();

  const ComponentMajor k_rows = out.whitening;
  out.z = BlockedSamples(k, n);
  for_each_block(blocks, [&](Index b) {
    const ComponentMajor& xc = centre(b);
    kernels::project(k_rows.data(), m, k, m, xc.data(), kBlockSamples, blocks.size(b),
                     out.z.block(b), kBlockSamples);
  });
  return out;
}

// The contrast functions, vectorised: std::tanh and std::exp are scalar, and Eigen's double exp
// spends a division per packet, so exp is evaluated here as 2^n e^r with |r| <= ln(2) / 2, a
// degree-12 Taylor polynomial (relative error below 4e-16) and an exponent scaling.
namespace contrasts {

namespace ei = Eigen::internal;
using kernels::kLanes;
using kernels::Packet;

#ifdef EIGEN_VECTORIZE_AVX512
inline Packet scale_by_power_of_two(const Packet& p, const Packet& n) {
  return _mm512_scalef_pd(p, n);  // p * 2^n in one instruction
}
#else
inline Packet scale_by_power_of_two(const Packet& p, const Packet& n) { return ei::pldexp(p, n); }
#endif

// exp(x) for x in [-708, 708] (clamped beyond: those results are never needed unclamped here).
inline Packet exp(Packet x) {
  x = ei::pmax(ei::pmin(x, ei::pset1<Packet>(708.0)), ei::pset1<Packet>(-708.0));
  const Packet n =
      ei::pfloor(ei::pmadd(x, ei::pset1<Packet>(1.4426950408889634), ei::pset1<Packet>(0.5)));
  // r = x - n ln 2, with ln 2 split in two (Cody and Waite) so that n ln 2 is exact.
  Packet r = ei::pmadd(n, ei::pset1<Packet>(-6.93145751953125e-1), x);
  r = ei::pmadd(n, ei::pset1<Packet>(-1.42860682030941723212e-6), r);
  constexpr double kInverseFactorials[] = {1.0 / 479001600.0,
                                           1.0 / 39916800.0,
                                           1.0 / 3628800.0,
                                           1.0 / 362880.0,
                                           1.0 / 40320.0,
                                           1.0 / 5040.0,
                                           1.0 / 720.0,
                                           1.0 / 120.0,
                                           1.0 / 24.0,
                                           1.0 / 6.0,
                                           0.5,
                                           1.0,
                                           1.0};
  Packet p = ei::pset1<Packet>(kInverseFactorials[0]);
  for (int i = 1; i < 13; ++i) p = ei::pmadd(p, r, ei::pset1<Packet>(kInverseFactorials[i]));
  return scale_by_power_of_two(p, n);
}

// Applies `op` (u -> g(u), writing g'(u) to its second argument) to the n values at u in place
// and returns the sum of g'(u). The tail shorter than a packet goes through the same packet code,
// zero-padded, so every sample is computed alike.
template <typename Op>
double transform(double* u, Index n, const Op& op) {
  Packet derivative_sum = ei::pset1<Packet>(0.0);
  Packet derivative;
  Index t = 0;
  for (; t + kLanes <= n; t += kLanes) {
    ei::pstoreu(u + t, op(ei::ploadu<Packet>(u + t), derivative));
    derivative_sum = ei::padd(derivative_sum, derivative);
  }
  double sum = kernels::sum_lanes(derivative_sum);
  if (t < n) {
    double lanes[kLanes] = {};
    double derivatives[kLanes];
    std::copy(u + t, u + n, lanes);
    ei::pstoreu(lanes, op(ei::ploadu<Packet>(lanes), derivative));
    ei::pstoreu(derivatives, derivative);
    std::copy(lanes, lanes + (n - t), u + t);
    for (Index i = 0; i < n - t; ++i) sum += derivatives[i];
  }
  return sum;
}

// Replaces the n values at u by g(u) = G'(u) and returns the sum of g'(u) = G''(u).
double apply(IcaContrast contrast, double alpha, double* u, Index n) {
  const Packet one = ei::pset1<Packet>(1.0);
  switch (contrast) {
    case IcaContrast::kLogcosh: {
      // G(u) = log cosh(alpha u) / alpha: g = tanh(alpha u) = 1 - 2 / (exp(2 alpha u) + 1),
      // which saturates to +-1 (error ~1e-16 absolute); g' = alpha (1 - g^2).
      const Packet two_alpha = ei::pset1<Packet>(2.0 * alpha);
      const Packet two = ei::pset1<Packet>(2.0);
      const double sum = transform(u, n, [&](const Packet& v, Packet& derivative) {
        const Packet g = ei::psub(one, ei::pdiv(two, ei::padd(exp(ei::pmul(two_alpha, v)), one)));
        derivative = ei::psub(one, ei::pmul(g, g));
        return g;
      });
      return alpha * sum;
    }
    case IcaContrast::kExp: {
      // G(u) = -exp(-u^2 / 2): g = u exp(-u^2 / 2), g' = (1 - u^2) exp(-u^2 / 2).
      const Packet minus_half = ei::pset1<Packet>(-0.5);
      return transform(u, n, [&](const Packet& v, Packet& derivative) {
        const Packet v2 = ei::pmul(v, v);
        const Packet e = exp(ei::pmul(minus_half, v2));
        derivative = ei::pmul(ei::psub(one, v2), e);
        return ei::pmul(v, e);
      });
    }
    case IcaContrast::kCube: {
      // G(u) = u^4 / 4: g = u^3, g' = 3 u^2.
      const double sum = transform(u, n, [&](const Packet& v, Packet& derivative) {
        derivative = ei::pmul(v, v);
        return ei::pmul(derivative, v);
      });
      return 3.0 * sum;
    }
  }
  return 0.0;
}

}  // namespace contrasts

// Per-thread buffers for one block of projections.
struct BlockScratch {
  ComponentMajor y;  // k x kBlockSamples: W z, then g(W z)
};

tbb::enumerable_thread_specific<BlockScratch> make_scratch(Index k) {
  return tbb::enumerable_thread_specific<BlockScratch>(
      [k] { return BlockScratch{ComponentMajor(k, kBlockSamples)}; });
}

// W <- (W W^T)^(-1/2) W.
MatrixXd symmetric_decorrelation(const MatrixXd& w) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(w * w.transpose());
  // Clipping guards the square root against rounding below zero, as scikit-learn does.
  const VectorXd s = eigen.eigenvalues().cwiseMax(std::numeric_limits<double>::min());
  return eigen.eigenvectors() * s.cwiseSqrt().cwiseInverse().asDiagonal() *
         eigen.eigenvectors().transpose() * w;
}

struct Rotation {
  MatrixXd w;  // k x k, orthonormal rows, in whitened space
  int iterations = 0;
  bool converged = false;
  double final_change = 0.0;
};

// Parallel FastICA (Hyvarinen 1999, symmetric): W <- sym(E[g(W z) z^T] - diag(E[g'(W z)]) W).
Rotation parallel_ica(const BlockedSamples& z, const MatrixXd& start,
                      const FastIcaOptions& options) {
  const Index k = z.rows();
  const Index n = z.samples();
  const BlockPartition blocks(n);
  auto scratch = make_scratch(k);
  MatrixXd partials(k * k + k, blocks.count());  // per block: g(Wz) z^T (k x k), sum g'(Wz)

  Rotation out;
  out.w = symmetric_decorrelation(start);
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    const ComponentMajor w_rows = out.w;
    for_each_block(blocks, [&](Index b) {
      BlockScratch& s = scratch.local();
      const Index size = blocks.size(b);
      const double* zb = z.block(b);
      kernels::project(w_rows.data(), k, k, k, zb, kBlockSamples, size, s.y.data(), kBlockSamples);
      double* derivative_sums = partials.col(b).data() + k * k;
      for (Index j = 0; j < k; ++j) {
        derivative_sums[j] =
            contrasts::apply(options.contrast, options.alpha, s.y.row(j).data(), size);
      }
      kernels::correlate(s.y.data(), kBlockSamples, k, zb, kBlockSamples, k, size,
                         partials.col(b).data(), k);
    });
    const VectorXd total = sum_in_block_order(partials);
    const double inv_n = 1.0 / static_cast<double>(n);
    // total holds g(Wz) z^T row by row, then the sums of g'(Wz).
    MatrixXd w1 = Eigen::Map<const ComponentMajor>(total.data(), k, k) * inv_n -
                  (total.tail(k) * inv_n).asDiagonal() * out.w;
    w1 = symmetric_decorrelation(w1);
    // As scikit-learn: max_j | |<w1_j, w_j>| - 1 |.
    out.final_change =
        ((w1.cwiseProduct(out.w).rowwise().sum().array().abs() - 1.0).abs()).maxCoeff();
    out.w = std::move(w1);
    out.iterations = iteration;
    if (out.final_change < options.tolerance) {
      out.converged = true;
      break;
    }
  }
  return out;
}

// Deflation FastICA: one row at a time, w <- E[z g(w^T z)] - E[g'(w^T z)] w, Gram-Schmidt
// against the rows found before, normalised.
Rotation deflation_ica(const BlockedSamples& z, const MatrixXd& start,
                       const FastIcaOptions& options) {
  const Index k = z.rows();
  const Index n = z.samples();
  const BlockPartition blocks(n);
  auto scratch = make_scratch(k);
  MatrixXd partials(k + 1, blocks.count());  // per block: z g(w^T z) (k), sum g'(w^T z)

  Rotation out;
  out.w = MatrixXd::Zero(k, k);
  out.converged = true;
  for (Index j = 0; j < k; ++j) {
    VectorXd w = start.row(j).transpose();
    w /= w.norm();
    bool converged = false;
    double change = 0.0;
    int iteration = 1;
    for (; iteration <= options.max_iterations; ++iteration) {
      for_each_block(blocks, [&](Index b) {
        BlockScratch& s = scratch.local();
        const Index size = blocks.size(b);
        const double* zb = z.block(b);
        kernels::project(w.data(), k, 1, k, zb, kBlockSamples, size, s.y.data(), kBlockSamples);
        partials(k, b) = contrasts::apply(options.contrast, options.alpha, s.y.data(), size);
        kernels::correlate(s.y.data(), kBlockSamples, 1, zb, kBlockSamples, k, size,
                           partials.col(b).data(), k);
      });
      const VectorXd total = sum_in_block_order(partials);
      const double inv_n = 1.0 / static_cast<double>(n);
      VectorXd w1 = total.head(k) * inv_n - (total(k) * inv_n) * w;
      const auto found = out.w.topRows(j);
      w1 -= found.transpose() * (found * w1);
      w1 /= w1.norm();
      change = std::abs(std::abs(w1.dot(w)) - 1.0);
      w = std::move(w1);
      if (change < options.tolerance) {
        converged = true;
        break;
      }
    }
    out.w.row(j) = w.transpose();
    out.iterations = std::max(out.iterations, std::min(iteration, options.max_iterations));
    out.converged = out.converged && converged;
    out.final_change = std::max(out.final_change, change);
  }
  return out;
}

}  // namespace

Eigen::MatrixXd FastIcaResult::sources(const Eigen::Ref<const Eigen::MatrixXd>& x) const {
  if (x.cols() != mean.size()) return Eigen::MatrixXd();
  return (x.rowwise() - mean.transpose()) * unmixing.transpose();
}

Eigen::MatrixXd default_initial_unmixing(int components, uint64_t seed) {
  if (components < 1 || seed >= kSeedLimit) return Eigen::MatrixXd();
  LegacyNormal normal(static_cast<uint32_t>(seed));
  Eigen::MatrixXd w(components, components);
  for (Index r = 0; r < components; ++r) {
    for (Index c = 0; c < components; ++c) w(r, c) = normal.next();
  }
  return w;
}

StatusOr<FastIcaResult> fast_ica(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                 const FastIcaOptions& options) {
  const Index k = options.components == 0 ? x.cols() : options.components;
  Status status = validate(x, options, k);
  if (!status.ok()) return std::move(status).with_context("fast_ica");

  StatusOr<Whitened> whitened = whiten(x, k);
  if (!whitened.ok()) return whitened.status().with_context("fast_ica");

  const MatrixXd start = options.initial_unmixing.size() != 0
                             ? options.initial_unmixing
                             : default_initial_unmixing(static_cast<int>(k), options.seed);
  const Rotation rotation = options.algorithm == IcaAlgorithm::kParallel
                                ? parallel_ica(whitened->z, start, options)
                                : deflation_ica(whitened->z, start, options);

  FastIcaResult result;
  result.mean = std::move(whitened->mean);
  result.whitening = std::move(whitened->whitening);
  result.unmixing = rotation.w * result.whitening;
  // Unit-variance sources, as scikit-learn: divide each row by the standard deviation (divisor
  // N) of its source, var_j = u_j^T S u_j / N with S the scatter matrix.
  const VectorXd variance =
      (result.unmixing * whitened->scatter).cwiseProduct(result.unmixing).rowwise().sum() /
      static_cast<double>(x.rows());
  result.unmixing = variance.cwiseSqrt().cwiseInverse().asDiagonal() * result.unmixing;
  if (!result.unmixing.allFinite()) {
    return numerical_error("fast_ica: the iteration broke down after " +
                           std::to_string(rotation.iterations) +
                           " iterations (the unmixing matrix became singular); try another "
                           "seed or initial_unmixing");
  }
  result.mixing = Eigen::CompleteOrthogonalDecomposition<MatrixXd>(result.unmixing).pseudoInverse();
  result.iterations = rotation.iterations;
  result.converged = rotation.converged;
  result.final_change = rotation.final_change;
  return result;
}

double amari_index(const Eigen::Ref<const Eigen::MatrixXd>& p) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Index k = p.rows();
  if (k == 0 || p.cols() != k || !p.allFinite()) return nan;
  const Eigen::ArrayXXd a = p.cwiseAbs().array();
  const Eigen::ArrayXd row_max = a.rowwise().maxCoeff();
  const Eigen::ArrayXd col_max = a.colwise().maxCoeff().transpose();
  if (row_max.minCoeff() == 0.0 || col_max.minCoeff() == 0.0) return nan;
  if (k == 1) return 0.0;
  const double rows = (a.rowwise().sum() / row_max - 1.0).sum();
  const double cols = (a.colwise().sum().transpose() / col_max - 1.0).sum();
  return (rows + cols) / (2.0 * static_cast<double>(k) * static_cast<double>(k - 1));
}

}  // namespace exvis::ica
