// PCA shape model: frame statistics, the exact and randomized solvers, projection and
// reconstruction kernels (paper eq. 1 and 4).
//
// Both solvers see the centred frames as one matrix A (s x L, s = min(T, 3n)): A = X_c when
// there are fewer frames than values (blocks of A = a few columns of X, all frames), A = X_c^T
// otherwise (blocks = a few whole frames). A block is centred while it is copied into a small
// buffer (about 1 MB, in the arithmetic of the pass), so the frames are never copied whole and
// no cancellation between X and the mean enters the products; both products of a power step
// use the block while it is in cache, so a step reads the frames once. The small side carries
// the basis: the Gram matrix A A^T is s x s.
#include "models/shape/shape_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#if defined(__AVX__)
#include <immintrin.h>  // non-temporal stores for large reconstructions
#endif
#include <tbb/blocked_range.h>
#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace exvis::shape {
namespace {

using Eigen::Index;
using Precision = PcaOptions::Precision;
using Solver = PcaOptions::Solver;

template <typename S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using RowMat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;

// Every reducing pass splits its blocks into this many fixed chunks, sums each chunk in block
// order into its own accumulator and adds the accumulators in chunk order, so the result does
// not depend on the number of threads or on how they were scheduled.
constexpr int kChunks = 8;
// The exact solver's s x s accumulators are large: two chunks (one per core here).
constexpr int kGramChunks = 2;
// Bytes of one packed block of A; it is read twice per pass and should stay in cache meanwhile
// (measured on 5,000 x 70,110 frames: 4 MB blocks, 832 bytes of each frame, pack 40 % faster
// than 1 MB blocks with the same products).
constexpr Index kBlockBytes = Index{4} << 20;
// A component whose variance is at most this fraction of the largest has none: its direction
// would be rounding noise.
constexpr double kZeroVariance = 1e-10;
// Relative residual that float rounding leaves for a component of variance lambda_j, as a
// multiple of lambda_1 / lambda_j (measured: float passes stall at about 2e-8 lambda_1 /
// lambda_j on the scikit-learn oracle, whose noise components are 1e-7 of the first).
constexpr double kFloatFloor = 3e-8;
// Variance-fraction selection forgives this much rounding in the cumulative sum, so that a
// fraction of 1 keeps the components that carry variance and no more.
constexpr double kFractionSlack = 1e-12;

// "value 2004 (vertex 668, y)" for 3n columns; "value 7" otherwise.
std::string value_name(Index column, Index dims) {
  std::string name = "value " + std::to_string(column);
  if (dims % 3 == 0) {
    static constexpr std::array<const char*, 3> kAxes = {"x", "y", "z"};
    name += " (vertex " + std::to_string(column / 3) + ", " + kAxes[column % 3] + ")";
  }
  return name;
}

Status first_non_finite(const Eigen::Ref<const Frames>& x) {
  for (Index t = 0; t < x.rows(); ++t) {
    for (Index c = 0; c < x.cols(); ++c) {
      const float v = x(t, c);
      if (!std::isfinite(v)) {
        return invalid_input("frame " + std::to_string(t) + ", " + value_name(c, x.cols()) +
                             " is " + (std::isnan(v) ? "nan" : "inf") +
                             ": frames must be finite");
      }
    }
  }
  return internal_error("frame statistics are not finite but every value is");
}

struct FrameStats {
  Eigen::VectorXd mean;          // 3n
  double total_variance = 0.0;   // sum of the per-value variances, ddof = 1
};

// Mean and total variance from the sums of x - x_0 and (x - x_0)^2 over the frames; a NaN or Inf
// anywhere has made its column's sums non-finite, and only then are the frames scanned for it.
StatusOr<FrameStats> stats_from_sums(const Eigen::Ref<const Frames>& x, const Eigen::ArrayXd& s1,
                                     const Eigen::ArrayXd& s2) {
  if (!s1.allFinite() || !s2.allFinite()) return first_non_finite(x);
  FrameStats stats;
  const double n = static_cast<double>(x.rows());
  stats.mean = x.row(0).transpose().cast<double>() + (s1 / n).matrix();
  stats.total_variance = ((s2 - s1.square() / n).max(0.0) / (n - 1.0)).sum();
  if (!(stats.total_variance > 0.0)) {
    return numerical_error("the " + std::to_string(x.rows()) +
                           " frames are all the same (total variance 0): a shape model needs "
                           "frames that differ");
  }
  return stats;
}

// One pass over the frames: the mean and the variances, accumulated in double as deviations
// from the first frame (no cancellation for data far from the origin).
StatusOr<FrameStats> frame_stats(const Eigen::Ref<const Frames>& x) {
  const Index frames = x.rows();
  const Index dims = x.cols();
  Eigen::ArrayXd s1 = Eigen::ArrayXd::Zero(dims);
  Eigen::ArrayXd s2 = Eigen::ArrayXd::Zero(dims);
  const Eigen::ArrayXd first = x.row(0).transpose().cast<double>().array();
  // Columns are independent, so any split gives the same sums.
  tbb::parallel_for(tbb::blocked_range<Index>(0, dims, 2048), [&](const auto& range) {
    const Index c0 = range.begin();
    const Index w = range.size();
    auto sum = s1.segment(c0, w);
    auto sum_sq = s2.segment(c0, w);
    const auto origin = first.segment(c0, w);
    Eigen::ArrayXd v(w);
    for (Index t = 1; t < frames; ++t) {
      v = x.row(t).segment(c0, w).transpose().cast<double>().array() - origin;
      sum += v;
      sum_sq += v.square();
    }
  });
  return stats_from_sums(x, s1, s2);
}

// Running sums of x - x_0 (x_0 = the first frame) and of its square, per value, in double.
struct ShiftSums {
  double* sum = nullptr;
  double* sum_sq = nullptr;
};

// Rounds n up to whole 64-byte lines of S.
template <typename S>
Index padded(Index n) {
  constexpr Index kLine = 64 / Index{sizeof(S)};
  return (n + kLine - 1) / kLine * kLine;
}

// The centred frames as A (s x L), handed out block by block (see the file comment). A packed
// block is column-major with 64-byte aligned columns, `ld()` apart.
template <typename S>
class CentredBlocks {
 public:
  // `shift` is subtracted from every frame: the mean, or (for a first pass that computes the
  // statistics) the first frame.
  CentredBlocks(const Eigen::Ref<const Frames>& x, const Eigen::VectorXd& shift)
      : x_(x), shift_(shift.cast<S>()), by_columns_(x.rows() <= x.cols()) {
    ld_ = padded<S>(small());
    const Index fit = std::max<Index>(1, kBlockBytes / (ld_ * Index{sizeof(S)}));
    // Column blocks: whole 64-byte lines of each frame; frame blocks: as many frames as fit.
    width_ = by_columns_ ? std::min(large(), std::max<Index>(16, fit / 16 * 16))
                         : std::min(large(), fit);
    blocks_ = (large() + width_ - 1) / width_;
  }
  void set_shift(const Eigen::VectorXd& shift) { shift_ = shift.cast<S>(); }

  bool by_columns() const { return by_columns_; }
  Index small() const { return by_columns_ ? x_.rows() : x_.cols(); }
  Index large() const { return by_columns_ ? x_.cols() : x_.rows(); }
  Index ld() const { return ld_; }
  Index blocks() const { return blocks_; }
  Index buffer_size() const { return ld_ * width_; }
  // Blocks [chunk_begin(c), chunk_begin(c + 1)) form chunk c of `chunks`.
  Index chunk_begin(int c, int chunks) const { return blocks_ * c / chunks; }

  using Block = Eigen::Map<const Mat<S>, Eigen::Unaligned, Eigen::OuterStride<>>;

  // Packs block b of A (frames minus the shift) into `buffer` (aligned, buffer_size()) and calls
  // f(a, first): a is the s x w block, `first` its first index along L. In float the shift is
  // rounded to float first: the offset that leaves is the same for every frame (along 1, which
  // the solvers remove). With `sums` (and the first frame as the shift) the block's values are
  // also added to sums (indexed by value: a column block adds to its own columns only).
  template <typename F>
  void visit(Index b, S* buffer, F&& f, const ShiftSums* sums = nullptr) const {
    const Index first = b * width_;
    const Index w = std::min(width_, large() - first);
    const Index stride = x_.outerStride();
    if (by_columns_) {
      // A few values of each frame, transposed: frames become rows of the block. Each frame's
      // values lie in another page, so they are fetched kAhead frames ahead.
      constexpr Index kAhead = 16;
      const Index frames = x_.rows();
      const S* m = shift_.data() + first;
      for (Index t0 = 0; t0 < frames; t0 += kPacketRows) {
        const Index rows = std::min(kPacketRows, frames - t0);
        for (Index r = 0; r < rows; ++r) {
          if (t0 + r + kAhead < frames) {
            const float* ahead = x_.data() + (t0 + r + kAhead) * stride + first;
            for (Index j = 0; j < w; j += 16) __builtin_prefetch(ahead + j);
          }
          if (sums != nullptr) {
            add_sums(x_.data() + (t0 + r) * stride + first, m, sums->sum + first,
                     sums->sum_sq + first, w);
          }
        }
        transpose_rows(x_.data() + t0 * stride + first, stride, m, rows, w, buffer + t0);
      }
    } else {
      for (Index r = 0; r < w; ++r) {
        const float* in = x_.data() + (first + r) * stride;
        S* out = buffer + r * ld_;
        if (sums != nullptr) add_sums(in, shift_.data(), sums->sum, sums->sum_sq, x_.cols());
        for (Index j = 0; j < x_.cols(); ++j) out[j] = static_cast<S>(in[j]) - shift_[j];
      }
    }
    f(Block(buffer, small(), w, Eigen::OuterStride<>(ld_)), first);
  }

 private:
  using Packet = typename Eigen::internal::packet_traits<S>::type;
  static constexpr Index kPacketRows = Eigen::internal::packet_traits<S>::size;

  // The difference of two floats is exact in double, so the sums are too.
  static void add_sums(const float* in, const S* shift, double* sum, double* sum_sq, Index n) {
    for (Index j = 0; j < n; ++j) {
      const double v = static_cast<double>(in[j]) - static_cast<double>(shift[j]);
      sum[j] += v;
      sum_sq[j] += v * v;
    }
  }

  // out(t, j) = in[t * stride + j] - shift[j] for t < rows, j < w, into the block's column-major
  // layout (out points at row 0 of column 0). Whole square tiles go through registers.
  void transpose_rows(const float* in, Index stride, const S* shift, Index rows, Index w,
                      S* out) const {
    Index j0 = 0;
    if constexpr (std::is_same_v<S, float>) {
      if (rows == kPacketRows) {
        using Eigen::internal::ploadu;
        for (; j0 + kPacketRows <= w; j0 += kPacketRows) {
          // A block of SIMD registers; GCC notes that the template argument drops the vector
          // type's alignment attribute, which Eigen's own code does the same way.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
          Eigen::internal::PacketBlock<Packet, kPacketRows> tile;
#pragma GCC diagnostic pop
          const Packet m = ploadu<Packet>(shift + j0);
          for (Index r = 0; r < kPacketRows; ++r) {
            tile.packet[r] = Eigen::internal::psub(ploadu<Packet>(in + r * stride + j0), m);
          }
          Eigen::internal::ptranspose(tile);
          for (Index k = 0; k < kPacketRows; ++k) {
            Eigen::internal::pstore(out + (j0 + k) * ld_, tile.packet[k]);
          }
        }
      }
    }
    for (Index j = j0; j < w; ++j) {
      for (Index r = 0; r < rows; ++r) {
        out[j * ld_ + r] = static_cast<S>(in[r * stride + j]) - shift[j];
      }
    }
  }

  const Eigen::Ref<const Frames>& x_;
  Vec<S> shift_;
  bool by_columns_;
  Index ld_ = 0;
  Index width_ = 1;
  Index blocks_ = 0;
};

// The kept count: a request, or the variance fraction to reach.
struct Target {
  Index components = 0;  // 0: by fraction
  double fraction = 1.0;
};

// Smallest m whose leading values (descending, in A A^T units) reach fraction * trace; the
// count stops before the first value without variance (so a fraction of 1 keeps exactly the
// components that carry variance). 0 when `values` do not reach it and may not be all.
Index count_for_fraction(const Eigen::VectorXd& values, double fraction, double trace) {
  const double goal = fraction * trace * (1.0 - kFractionSlack);
  double sum = 0.0;
  for (Index j = 0; j < values.size(); ++j) {
    if (!(values(j) > kZeroVariance * values(0))) return j;
    sum += values(j);
    if (sum >= goal) return j + 1;
  }
  return 0;
}

Status check_variances(const Eigen::VectorXd& values, Index k, Index frames) {
  for (Index j = 0; j < k; ++j) {
    if (!(values(j) > kZeroVariance * values(0))) {
      return numerical_error("component " + std::to_string(j + 1) + " of " + std::to_string(k) +
                             " has no variance: the " + std::to_string(frames) +
                             " frames span only " + std::to_string(j) +
                             " dimensions, keep at most " + std::to_string(j) + " components");
    }
  }
  return ok_status();
}

// Unit-norm, mutually orthogonal rows (modified Gram-Schmidt in order, which keeps the leading
// directions), then each row signed so that its entry of largest magnitude is positive.
void finish_components(RowMatrixXd& v) {
  for (Index j = 0; j < v.rows(); ++j) {
    for (Index i = 0; i < j; ++i) v.row(j) -= v.row(i).dot(v.row(j)) * v.row(i);
    v.row(j).normalize();
    Index at = 0;
    v.row(j).cwiseAbs().maxCoeff(&at);
    if (v(j, at) < 0.0) v.row(j) = -v.row(j);
  }
}

// Eigenpairs of a symmetric matrix (lower triangle read), largest first.
void descending_eigen(const Eigen::MatrixXd& h, Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(h);
  values = solver.eigenvalues().reverse();
  vectors = solver.eigenvectors().rowwise().reverse();
}

struct Solution {
  RowMatrixXd components;        // k x 3n, not yet finished (finish_components)
  Eigen::VectorXd values;        // k, eigenvalues of A A^T (variance x (T - 1))
};

// Exact solver: the s x s Gram matrix of A in double, all its eigenpairs, then the kept ones.
StatusOr<Solution> exact_solve(const Eigen::Ref<const Frames>& x, const FrameStats& stats,
                               const Target& target, PcaFitInfo& info) {
  const CentredBlocks<double> blocks(x, stats.mean);
  const Index s = blocks.small();
  std::array<Eigen::MatrixXd, kGramChunks> gram;
  tbb::parallel_for(0, kGramChunks, [&](int c) {
    gram[c] = Eigen::MatrixXd::Zero(s, s);
    Vec<double> buffer(blocks.buffer_size());
    for (Index b = blocks.chunk_begin(c, kGramChunks); b < blocks.chunk_begin(c + 1, kGramChunks);
         ++b) {
      blocks.visit(b, buffer.data(), [&](const auto& a, Index) {
        gram[c].selfadjointView<Eigen::Lower>().rankUpdate(a);
      });
    }
  });
  ++info.passes;
  for (int c = 1; c < kGramChunks; ++c) gram[0] += gram[c];
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  descending_eigen(gram[0], values, vectors);
  gram = {};

  const double trace = stats.total_variance * static_cast<double>(x.rows() - 1);
  Index k = target.components;
  if (k == 0) k = count_for_fraction(values, target.fraction, trace);
  if (k == 0) k = std::min<Index>(values.size(), x.rows() - 1);
  if (Status st = check_variances(values, k, x.rows()); !st.ok()) return st;

  Solution out;
  out.values = values.head(k);
  out.components.resize(k, x.cols());
  if (!blocks.by_columns()) {
    out.components = vectors.leftCols(k).transpose();
    return out;
  }
  // Right singular vectors v_j = A^T u_j / sigma_j, block by block (disjoint columns).
  const Eigen::MatrixXd scaled =
      vectors.leftCols(k) * out.values.cwiseSqrt().cwiseInverse().asDiagonal();
  tbb::enumerable_thread_specific<Vec<double>> buffers(
      [&] { return Vec<double>(blocks.buffer_size()); });
  tbb::parallel_for(Index{0}, blocks.blocks(), [&](Index b) {
    blocks.visit(b, buffers.local().data(), [&](const auto& a, Index first) {
      out.components.middleCols(first, a.cols()).noalias() = scaled.transpose() * a;
    });
  });
  ++info.passes;
  return out;
}

// Orthonormal basis of the columns of m (thin Householder QR).
Eigen::MatrixXd orthonormal(const Eigen::MatrixXd& m) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  return qr.householderQ() * Eigen::MatrixXd::Identity(m.rows(), m.cols());
}

Eigen::MatrixXd gaussian(Index rows, Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (Index j = 0; j < cols; ++j) {
    for (Index i = 0; i < rows; ++i) m(i, j) = normal(rng);
  }
  return m;
}

// Where a float run of the randomized solver hands over to a double one.
struct Subspace {
  Eigen::MatrixXd start;  // s x b orthonormal start block; empty: a random one
  int passes = 0;         // passes over the frames so far
};

enum class Outcome { kConverged, kPrecisionLimited };

template <typename S>
struct PassScratch {
  Vec<S> block;  // one packed block of A
  Mat<S> w;      // its W_b when W is not kept
};

// ---- float kernels of a power step on a packed block (column-major, aligned columns) ----
// They do what Eigen's general products do here at about twice the speed: the products are
// thin (b = components + oversampling columns), which Eigen's kernels handle poorly.

using FloatPacket = Eigen::internal::packet_traits<float>::type;
constexpr Index kFloatPacket = Eigen::internal::packet_traits<float>::size;

// out(i, j) = a(:, i) . q(:, j) over s rows, for I x J pairs (columns aligned, ld apart).
template <int I, int J>
void dot_tile(const float* a, Index lda, const float* q, Index ldq, Index s, float* out,
              Index ldo) {
  using Eigen::internal::pload;
  using Eigen::internal::pmadd;
  FloatPacket acc[I][J];  // NOLINT: a std::array of SIMD types drops their alignment attributes
  for (int i = 0; i < I; ++i) {
    for (int j = 0; j < J; ++j) acc[i][j] = Eigen::internal::pset1<FloatPacket>(0.0f);
  }
  Index t = 0;
  for (; t + kFloatPacket <= s; t += kFloatPacket) {
    FloatPacket av[I];  // NOLINT
    for (int i = 0; i < I; ++i) av[i] = pload<FloatPacket>(a + i * lda + t);
    for (int j = 0; j < J; ++j) {
      const FloatPacket qv = pload<FloatPacket>(q + j * ldq + t);
      for (int i = 0; i < I; ++i) acc[i][j] = pmadd(av[i], qv, acc[i][j]);
    }
  }
  for (int i = 0; i < I; ++i) {
    for (int j = 0; j < J; ++j) {
      float sum = Eigen::internal::predux(acc[i][j]);
      for (Index u = t; u < s; ++u) sum += a[i * lda + u] * q[j * ldq + u];
      out[i + j * ldo] = sum;
    }
  }
}

// Register tiles of the two kernels: I x J (dot) and R x J (axpy) accumulators plus the
// operands of one step fill the SIMD registers (32 with AVX-512, 16 below). Measured on
// 5,000 x 70,110 frames with AVX-512, a power step went from 0.22 s (4 x 4 and 2 x 8 tiles) to
// 0.155 s: the thin products are bound by loads from L2, and larger tiles load less per FMA.
#if defined(__AVX512F__)
constexpr int kDotI = 4;
constexpr int kDotJ = 6;
constexpr int kAxpyR = 4;
constexpr int kAxpyJ = 6;
#else
constexpr int kDotI = 3;
constexpr int kDotJ = 4;
constexpr int kAxpyR = 2;
constexpr int kAxpyJ = 6;
#endif

using DotFn = void (*)(const float*, Index, const float*, Index, Index, float*, Index);
template <int I, int... J>
constexpr std::array<DotFn, sizeof...(J)> dot_row(std::integer_sequence<int, J...>) {
  return {&dot_tile<I, J + 1>...};
}
template <int... I>
constexpr std::array<std::array<DotFn, kDotJ>, sizeof...(I)> dot_table(
    std::integer_sequence<int, I...>) {
  return {dot_row<I + 1>(std::make_integer_sequence<int, kDotJ>())...};
}
constexpr std::array<std::array<DotFn, kDotJ>, kDotI> kDot =
    dot_table(std::make_integer_sequence<int, kDotI>());

// W_b = A_b^T Q (w x b, column-major, ldw): kDotI columns of A_b at a time against all of Q,
// so A_b is read once and Q stays in L2.
void block_t_times(const float* a, Index lda, Index s, Index w, const float* q, Index ldq,
                   Index b, float* wb, Index ldw) {
  for (Index i0 = 0; i0 < w; i0 += kDotI) {
    const Index ni = std::min<Index>(kDotI, w - i0);
    for (Index j0 = 0; j0 < b; j0 += kDotJ) {
      const Index nj = std::min<Index>(kDotJ, b - j0);
      kDot[ni - 1][nj - 1](a + i0 * lda, lda, q + j0 * ldq, ldq, s, wb + i0 + j0 * ldw, ldw);
    }
  }
}

// y(t0 .. t0 + R P, j) += sum_i a(t, i) wb(i, j) for J columns j (P = packet size).
template <int R, int J>
void axpy_tile(const float* a, Index lda, Index w, const float* wb, Index ldw, float* y,
               Index ldy) {
  using Eigen::internal::pload;
  using Eigen::internal::pmadd;
  using Eigen::internal::pset1;
  // The block's product is summed from zero and then added to Y: summed into Y's running
  // total, every step would round at the size of that total (measured: 6x the residual).
  FloatPacket acc[R][J];  // NOLINT: a std::array of SIMD types drops their alignment attributes
  for (int r = 0; r < R; ++r) {
    for (int j = 0; j < J; ++j) acc[r][j] = pset1<FloatPacket>(0.0f);
  }
  for (Index i = 0; i < w; ++i) {
    FloatPacket av[R];  // NOLINT
    for (int r = 0; r < R; ++r) av[r] = pload<FloatPacket>(a + i * lda + r * kFloatPacket);
    for (int j = 0; j < J; ++j) {
      const FloatPacket c = pset1<FloatPacket>(wb[i + j * ldw]);
      for (int r = 0; r < R; ++r) acc[r][j] = pmadd(av[r], c, acc[r][j]);
    }
  }
  for (int j = 0; j < J; ++j) {
    float* yj = y + j * ldy;
    for (int r = 0; r < R; ++r) {
      float* at = yj + r * kFloatPacket;
      Eigen::internal::pstore(at, Eigen::internal::padd(pload<FloatPacket>(at), acc[r][j]));
    }
  }
}

using AxpyFn = void (*)(const float*, Index, Index, const float*, Index, float*, Index);
template <int R, int... J>
constexpr std::array<AxpyFn, sizeof...(J)> axpy_table(std::integer_sequence<int, J...>) {
  return {&axpy_tile<R, J + 1>...};
}
constexpr std::array<AxpyFn, kAxpyJ> kAxpy =
    axpy_table<kAxpyR>(std::make_integer_sequence<int, kAxpyJ>());
// One packet of rows: what is left of a chunk after the kAxpyR-packet tiles.
constexpr std::array<AxpyFn, kAxpyJ> kAxpyOne =
    axpy_table<1>(std::make_integer_sequence<int, kAxpyJ>());

// Y += A_b W_b (s x b, column-major, ldy, aligned): rows in chunks that stay in L2 while all
// columns of Y are updated from them.
void block_times(const float* a, Index lda, Index s, Index w, const float* wb, Index ldw,
                 Index b, float* y, Index ldy) {
  constexpr Index kRows = kAxpyR * kFloatPacket;
  constexpr Index kChunkRows = 256;
  for (Index r0 = 0; r0 < s; r0 += kChunkRows) {
    const Index r1 = std::min(s, r0 + kChunkRows);
    for (Index j0 = 0; j0 < b; j0 += kAxpyJ) {
      const Index nj = std::min<Index>(kAxpyJ, b - j0);
      Index t = r0;
      for (; t + kRows <= r1; t += kRows) {
        kAxpy[nj - 1](a + t, lda, w, wb + j0 * ldw, ldw, y + j0 * ldy + t, ldy);
      }
      for (; t + kFloatPacket <= r1; t += kFloatPacket) {
        kAxpyOne[nj - 1](a + t, lda, w, wb + j0 * ldw, ldw, y + j0 * ldy + t, ldy);
      }
      for (; t < r1; ++t) {
        for (Index j = j0; j < j0 + nj; ++j) {
          float sum = 0.0f;
          for (Index i = 0; i < w; ++i) sum += a[i * lda + t] * wb[i + j * ldw];
          y[j * ldy + t] += sum;
        }
      }
    }
  }
}

// One pass over A for an orthonormal block Q (s x b): for each block of A, W_b = A_b^T Q and
// Y += A_b W_b while A_b is in cache, so Y = A A^T Q. W = A^T Q goes to columns
// [w_col, w_col + b) of *w when w is given. With `sums` (one per chunk) the pass also
// accumulates the frame statistics.
template <typename S>
void power_pass(const CentredBlocks<S>& blocks,
                tbb::enumerable_thread_specific<PassScratch<S>>& scratch,
                std::array<Mat<S>, kChunks>& partial, const Eigen::MatrixXd& q, Mat<S>* w,
                Index w_col, Eigen::MatrixXd& y,
                const std::array<ShiftSums, kChunks>* sums = nullptr) {
  const Index s = blocks.small();
  const Index ld = blocks.ld();
  const Index b = q.cols();
  Mat<S> qs = Mat<S>::Zero(ld, b);  // aligned columns, like the packed blocks
  qs.topRows(s) = q.cast<S>();
  tbb::parallel_for(0, kChunks, [&](int c) {
    PassScratch<S>& local = scratch.local();
    local.block.resize(blocks.buffer_size());
    partial[c].setZero(ld, b);
    for (Index i = blocks.chunk_begin(c, kChunks); i < blocks.chunk_begin(c + 1, kChunks); ++i) {
      blocks.visit(i, local.block.data(), [&](const auto& a, Index first) {
        const Index width = a.cols();
        S* wb = nullptr;
        Index ldw = width;
        if (w != nullptr) {
          wb = w->data() + w_col * w->rows() + first;
          ldw = w->rows();
        } else {
          local.w.resize(width, b);
          wb = local.w.data();
        }
        if constexpr (std::is_same_v<S, float>) {
          block_t_times(a.data(), ld, s, width, qs.data(), ld, b, wb, ldw);
          block_times(a.data(), ld, s, width, wb, ldw, b, partial[c].data(), ld);
        } else {
          Eigen::Map<Mat<S>, 0, Eigen::OuterStride<>> wmap(wb, width, b, Eigen::OuterStride<>(ldw));
          wmap.noalias() = a.transpose() * qs.topRows(s);
          partial[c].topRows(s).noalias() += a * wmap;
        }
      }, sums != nullptr ? &(*sums)[c] : nullptr);
    }
  });
  y = partial[0].topRows(s).template cast<double>();
  for (int c = 1; c < kChunks; ++c) y += partial[c].topRows(s).template cast<double>();
  // G 1 = 0 for A = X_c: what Y has along 1 comes from the shift (the rounding of the float
  // mean, or the first frame in a first pass; Q is orthogonal to 1).
  if (blocks.by_columns()) y.rowwise() -= y.colwise().mean();
}

// Orthonormal basis of the columns of z after removing their part in span(basis) (twice, which
// is enough in floating point); columns that vanish come back as orthonormal fill-ins.
Eigen::MatrixXd orthonormal_complement(Eigen::MatrixXd z, const Eigen::MatrixXd& basis) {
  for (int twice = 0; twice < 2; ++twice) z -= basis * (basis.transpose() * z);
  Eigen::MatrixXd q = orthonormal(z);
  q -= basis * (basis.transpose() * q);
  return orthonormal(q);
}

// Randomized block Krylov iteration (Halko, Martinsson & Tropp 2011, sec. 4.3-4.5; Musco &
// Musco 2015) on G = A A^T with a Rayleigh-Ritz step after every pass. The basis K grows by one
// block a pass: the residuals G u - theta u of the leading Ritz vectors, orthogonalised against
// K, so span(K) is the block Krylov space of the random start. The Rayleigh-Ritz step uses
// everything computed so far (G K and A^T K are kept), which converges in fewer passes than
// subspace iteration's last block alone. When K reaches its size limit it restarts from its
// leading Ritz vectors, whose G K and A^T K are combinations of the stored ones (no extra pass).
// Components: v_j = A^T K u_j / sqrt(theta_j) for A = X_c, K u_j for A = X_c^T.
//
// Without statistics yet (stats.mean empty), the first pass computes them: it shifts the frames
// by the first frame x_0 instead of the mean. For A = X_c that changes A A^T Q only along 1
// (Q is orthogonal to 1), which is removed; for A = X_c^T it adds T c c^T Q, c = mean - x_0,
// which is subtracted once the mean is known.
template <typename S>
StatusOr<Outcome> krylov_solve(const Eigen::Ref<const Frames>& x, FrameStats& stats,
                               const Target& target, const PcaOptions& options,
                               Subspace& state, Solution& out, PcaFitInfo& info) {
  const bool first_pass_stats = stats.mean.size() == 0;
  const Eigen::VectorXd first_frame = x.row(0).transpose().cast<double>();
  CentredBlocks<S> blocks(x, first_pass_stats ? first_frame : stats.mean);
  const bool keep_w = blocks.by_columns();
  const Index s = blocks.small();
  const Index large = blocks.large();
  const Index s_max = std::min<Index>(x.rows() - 1, x.cols());  // rank of the centred frames
  const bool by_fraction = target.components == 0;
  // The basis may grow while its storage (K, G K in double, A^T K in S) stays under 256 MB.
  const Index column_bytes = 2 * s * Index{sizeof(double)} +
                             (keep_w ? 2 * large * Index{sizeof(S)} : 0);
  const Index memory_cap = std::max<Index>(2, (Index{256} << 20) / column_bytes);
  // Block size b; the basis holds up to four blocks. Blocks of half the rank or more: one
  // block of the whole rank makes the first Rayleigh-Ritz step exact.
  auto block_for = [&](Index kept) {
    const Index b = std::min(s_max, kept + options.oversampling);
    return 2 * b > std::min(s_max, memory_cap) ? std::min(s_max, memory_cap) : b;
  };
  auto basis_limit = [&](Index b) { return std::max(b, std::min({s_max, 4 * b, memory_cap})); };
  Index b = block_for(by_fraction ? std::min<Index>(s_max, 10) : target.components);

  std::mt19937_64 rng(options.seed);
  auto random_block = [&](Index cols) {
    Eigen::MatrixXd z = gaussian(s, cols, rng);
    if (blocks.by_columns()) z.rowwise() -= z.colwise().mean();  // A^T 1 = 0: stay off 1
    return z;
  };
  Eigen::MatrixXd q = state.start.size() > 0 ? state.start : orthonormal(random_block(b));
  b = q.cols();

  tbb::enumerable_thread_specific<PassScratch<S>> scratch;
  std::array<Mat<S>, kChunks> partial;
  Eigen::MatrixXd basis(s, 0);   // K, orthonormal columns
  Eigen::MatrixXd g_basis(s, 0); // G K
  Mat<S> w_basis;                // A^T K (A = X_c only)
  Mat<S> w_spare;                // where a restart writes the combined A^T K
  Index m = 0;                   // columns of K
  Eigen::MatrixXd y;
  Eigen::VectorXd theta;
  Eigen::MatrixXd u;
  double previous_worst = std::numeric_limits<double>::infinity();
  double reference_worst = previous_worst;  // progress is a halving of this
  int stalled_steps = 0;
  int steps_since_growth = 0;
  for (;;) {
    const Index nb = q.cols();
    if (keep_w && w_basis.cols() < m + nb) w_basis.conservativeResize(large, basis_limit(b));
    if (first_pass_stats && m == 0 && state.passes == 0) {
      // Sums per value: one set for column blocks (each owns its columns), one per chunk for
      // frame blocks, added in chunk order.
      const Index sets = blocks.by_columns() ? 1 : kChunks;
      std::vector<Eigen::ArrayXd> s1(sets, Eigen::ArrayXd::Zero(x.cols()));
      std::vector<Eigen::ArrayXd> s2(sets, Eigen::ArrayXd::Zero(x.cols()));
      std::array<ShiftSums, kChunks> sums;
      for (int c = 0; c < kChunks; ++c) sums[c] = {s1[c % sets].data(), s2[c % sets].data()};
      power_pass<S>(blocks, scratch, partial, q, keep_w ? &w_basis : nullptr, m, y, &sums);
      for (Index i = 1; i < sets; ++i) {
        s1[0] += s1[i];
        s2[0] += s2[i];
      }
      StatusOr<FrameStats> computed = stats_from_sums(x, s1[0], s2[0]);
      if (!computed.ok()) return computed.status();
      stats = *std::move(computed);
      if (!blocks.by_columns()) {
        const Eigen::VectorXd c = stats.mean - first_frame;
        y -= static_cast<double>(x.rows()) * c * (c.transpose() * q);
      }
      blocks.set_shift(stats.mean);
    } else {
      power_pass<S>(blocks, scratch, partial, q, keep_w ? &w_basis : nullptr, m, y);
    }
    ++info.passes;
    ++state.passes;
    basis.conservativeResize(s, m + nb);
    basis.rightCols(nb) = q;
    g_basis.conservativeResize(s, m + nb);
    g_basis.rightCols(nb) = y;
    m += nb;

    // Rayleigh-Ritz on span(K): H = K^T G K.
    Eigen::MatrixXd h = basis.transpose() * g_basis;
    h = 0.5 * (h + h.transpose()).eval();
    descending_eigen(h, theta, u);
    const Eigen::MatrixXd gu = g_basis * u;
    const Eigen::MatrixXd ku = basis * u;
    const Eigen::MatrixXd r = gu - ku * theta.asDiagonal();
    const Eigen::VectorXd residual = r.colwise().norm().transpose();

    const double trace = stats.total_variance * static_cast<double>(x.rows() - 1);
    Index k = target.components;
    if (by_fraction) k = count_for_fraction(theta, target.fraction, trace);
    const bool fraction_short = by_fraction && k == 0;
    if (fraction_short) k = m;  // not reached yet: every Ritz pair must converge and more come
    // Components without variance count as converged: check_variances reports them.
    double worst = 0.0;
    for (Index j = 0; j < std::min(k, m); ++j) {
      if (theta(j) > kZeroVariance * theta(0)) {
        worst = std::max(worst, residual(j) / (options.tolerance * theta(j)));
      }
    }
    info.block_size = static_cast<int>(m);
    info.max_relative_residual = worst * options.tolerance;

    if (!(fraction_short && m < s_max) && worst <= 1.0) {
      if (Status st = check_variances(theta, k, x.rows()); !st.ok()) return st;
      out.values = theta.head(k);
      if (keep_w) {
        // v_j = A^T K u_j / sqrt(theta_j), in fixed column blocks.
        const Mat<S> combine =
            (u.leftCols(k) * out.values.cwiseSqrt().cwiseInverse().asDiagonal()).cast<S>();
        out.components.resize(k, large);
        constexpr Index kRows = 4096;
        tbb::parallel_for(Index{0}, (large + kRows - 1) / kRows, [&](Index i) {
          const Index r0 = i * kRows;
          const Index n = std::min(kRows, large - r0);
          out.components.middleCols(r0, n) =
              (combine.transpose() * w_basis.block(r0, 0, n, m).transpose())
                  .template cast<double>();
        });
      } else {
        out.components = ku.leftCols(k).transpose();
      }
      return Outcome::kConverged;
    }
    if (state.passes >= options.max_iterations) {
      Index at = 0;
      while (at + 1 < k && residual(at) <= options.tolerance * theta(at)) ++at;
      return not_converged(
          "randomized pca did not converge in " + std::to_string(options.max_iterations) +
          " passes: component " + std::to_string(at + 1) + " has relative residual " +
          std::to_string(residual(at) / theta(at)) + " > tolerance " +
          std::to_string(options.tolerance) + " (raise max_iterations or use the exact solver)");
    }

    // A residual that falls slowly (eigenvalues close to those just past the block): a larger
    // block; more components wanted by the fraction: a larger block. A float residual that no
    // longer falls has hit float rounding: hand over to double.
    const double rate = worst / previous_worst;
    previous_worst = worst;
    if (worst < 0.5 * reference_worst) {
      reference_worst = worst;
      stalled_steps = 0;
    } else {
      ++stalled_steps;
    }
    ++steps_since_growth;
    const double predicted = rate < 1.0 ? std::log(worst) / -std::log(rate)
                                        : std::numeric_limits<double>::infinity();
    if constexpr (std::is_same_v<S, float>) {
      // Float rounding leaves a relative residual of about kFloatFloor theta_1 / theta_j; hand
      // over at once when that is far above the tolerance, or when the residual stopped falling.
      const double floor = kFloatFloor * theta(0) / std::max(theta(std::min(k, m) - 1), 1e-300);
      if ((m > nb && floor > 100.0 * options.tolerance) || stalled_steps >= 3) {
        state.start = ku.leftCols(std::min(b, m));
        return Outcome::kPrecisionLimited;
      }
    }
    Index next_b = b;
    if (k + options.oversampling > b) next_b = block_for(k);
    if (fraction_short || (steps_since_growth >= 3 && predicted > 12.0)) {
      next_b = std::max(next_b, block_for(2 * b));
    }
    if (next_b > b) {
      b = next_b;
      steps_since_growth = 0;
      stalled_steps = 0;
      previous_worst = std::numeric_limits<double>::infinity();
      reference_worst = previous_worst;
    }
    // Restart from the leading Ritz vectors when the next block would not fit.
    const Index limit = basis_limit(b);
    if (m + b > limit) {
      const Index keep = std::max<Index>(0, std::min(m, limit - b));
      basis = ku.leftCols(keep);
      g_basis = gu.leftCols(keep);
      if (keep_w) {
        w_spare.resize(large, std::max(limit, w_basis.cols()));
        const Mat<S> combine = u.leftCols(keep).cast<S>();
        constexpr Index kRows = 4096;
        tbb::parallel_for(Index{0}, (large + kRows - 1) / kRows, [&](Index i) {
          const Index r0 = i * kRows;
          const Index n = std::min(kRows, large - r0);
          w_spare.block(r0, 0, n, keep).noalias() = w_basis.block(r0, 0, n, m) * combine;
        });
        std::swap(w_basis, w_spare);
      }
      m = keep;
    }
    // Next block: the residuals of the leading Ritz vectors (random columns if fewer).
    const Index from_r = std::min(b, r.cols());
    Eigen::MatrixXd z(s, std::min(b, s_max - m));
    const Index take = std::min(from_r, z.cols());
    z.leftCols(take) = r.leftCols(take);
    if (z.cols() > take) z.rightCols(z.cols() - take) = random_block(z.cols() - take);
    q = orthonormal_complement(z, basis);
  }
}

// Fills `stats` in its first pass.
StatusOr<Solution> randomized(const Eigen::Ref<const Frames>& x, FrameStats& stats,
                              const Target& target, const PcaOptions& options, PcaFitInfo& info) {
  const bool single = options.precision == Precision::kFloat ||
                      (options.precision == Precision::kAuto &&
                       static_cast<int64_t>(x.rows()) * x.cols() >= kFloatMinValues);
  Subspace state;
  Solution out;
  if (single) {
    info.single_precision = true;
    StatusOr<Outcome> outcome = krylov_solve<float>(x, stats, target, options, state, out, info);
    if (!outcome.ok()) return outcome.status();
    if (*outcome == Outcome::kConverged) return out;
    if (options.precision == Precision::kFloat) {
      return not_converged("randomized pca in float stalled at relative residual " +
                           std::to_string(info.max_relative_residual) + " > tolerance " +
                           std::to_string(options.tolerance) +
                           ": the kept components are too weak for float arithmetic (use "
                           "precision kDouble or kAuto, or a larger tolerance)");
    }
    info.single_precision = false;
  }
  StatusOr<Outcome> outcome = krylov_solve<double>(x, stats, target, options, state, out, info);
  if (!outcome.ok()) return outcome.status();
  return out;
}

Status check_options(const Eigen::Ref<const Frames>& frames, const PcaOptions& o) {
  const Index s_max = std::min<Index>(frames.rows() - 1, frames.cols());
  if (o.components < 0) {
    return invalid_input("components must be >= 0 (0 = choose by variance_fraction), got " +
                         std::to_string(o.components));
  }
  if (o.components > s_max) {
    return invalid_input(std::to_string(o.components) + " components requested, but " +
                         std::to_string(frames.rows()) + " frames of " +
                         std::to_string(frames.cols()) + " values allow at most " +
                         std::to_string(s_max) + " (min(T - 1, 3n))");
  }
  if (o.components == 0 && !(o.variance_fraction > 0.0 && o.variance_fraction <= 1.0)) {
    return invalid_input("variance_fraction must be in (0, 1], got " +
                         std::to_string(o.variance_fraction));
  }
  if (o.oversampling < 0) {
    return invalid_input("oversampling must be >= 0, got " + std::to_string(o.oversampling));
  }
  if (o.max_iterations < 1) {
    return invalid_input("max_iterations must be >= 1, got " + std::to_string(o.max_iterations));
  }
  if (!(o.tolerance > 0.0 && o.tolerance < 1.0)) {
    return invalid_input("tolerance must be in (0, 1), got " + std::to_string(o.tolerance));
  }
  return ok_status();
}

// ---- reconstruction kernel: out = mean + sum_c b_c P_c, two frames at a time ----

using Packet = Eigen::internal::packet_traits<float>::type;
constexpr Index kPacket = Eigen::internal::packet_traits<float>::size;
constexpr int kMaxGroup = 12;      // coefficients per sweep: 2 x 12 broadcasts fit in registers
constexpr Index kTile = 512;       // columns of P (12 x 2 KB) copied to L1 for a frame block
constexpr Index kFrameBlock = 64;  // frames that share one copy of a tile of P
// Outputs from this size on are written with non-temporal stores (far beyond the caches; below
// it, measured, ordinary stores into a buffer the caches hold are faster).
constexpr Index kStreamBytes = Index{64} << 20;

// Keeps a loaded packet in a register. Without it GCC folds the load into both frames' FMAs,
// loading every value of P twice, and the kernel becomes load-bound (measured: 20 % slower).
inline void keep_in_register(Packet& p) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  asm("" : "+x"(p));
#else
  (void)p;
#endif
}

// Copies n floats, with non-temporal stores where dst is aligned: an output far larger than the
// caches goes to memory without first being read into them (measured: 20 % faster there).
void stream_copy(float* dst, const float* src, Index n) {
#if defined(__AVX__)
#if defined(__AVX512F__)
  constexpr Index kWidth = 16;
#else
  constexpr Index kWidth = 8;
#endif
  constexpr uintptr_t kAlign = kWidth * sizeof(float);
  Index head = static_cast<Index>(((kAlign - (reinterpret_cast<uintptr_t>(dst) % kAlign)) % kAlign) /
                                  sizeof(float));
  head = std::min(head, n);
  Index i = 0;
  for (; i < head; ++i) dst[i] = src[i];
  for (; i + kWidth <= n; i += kWidth) {
#if defined(__AVX512F__)
    _mm512_stream_ps(dst + i, _mm512_loadu_ps(src + i));
#else
    _mm256_stream_ps(dst + i, _mm256_loadu_ps(src + i));
#endif
  }
  for (; i < n; ++i) dst[i] = src[i];
#else
  std::memcpy(dst, src, static_cast<size_t>(n) * sizeof(float));
#endif
}

// Makes the non-temporal stores of this thread visible before its task ends.
void stream_fence() {
#if defined(__AVX__)
  _mm_sfence();
#endif
}

// out_f = start_f + sum_{c < K} coef_f[c] * comp[c] over n columns, for two frames f; comp
// rows are kTile apart and 64-byte aligned. start is the mean (first group of coefficients) or
// the frame's own partial sums (later groups).
template <int K>
void combine_pair(const float* comp, const float* start0, const float* start1,
                  const float* coef0, const float* coef1, float* out0, float* out1, Index n) {
  using Eigen::internal::pload;
  using Eigen::internal::ploadu;
  using Eigen::internal::pmadd;
  using Eigen::internal::pset1;
  using Eigen::internal::pstoreu;
  Packet b0[K];  // NOLINT: a std::array of SIMD types drops their alignment attributes
  Packet b1[K];  // NOLINT
  for (int c = 0; c < K; ++c) {
    b0[c] = pset1<Packet>(coef0[c]);
    b1[c] = pset1<Packet>(coef1[c]);
  }
  Index j = 0;
  for (; j + kPacket <= n; j += kPacket) {
    Packet a0 = ploadu<Packet>(start0 + j);
    Packet a1 = ploadu<Packet>(start1 + j);
    for (int c = 0; c < K; ++c) {
      Packet p = pload<Packet>(comp + c * kTile + j);
      keep_in_register(p);
      a0 = pmadd(p, b0[c], a0);
      a1 = pmadd(p, b1[c], a1);
    }
    pstoreu(out0 + j, a0);
    pstoreu(out1 + j, a1);
  }
  for (; j < n; ++j) {
    float a0 = start0[j];
    float a1 = start1[j];
    for (int c = 0; c < K; ++c) {
      a0 += coef0[c] * comp[c * kTile + j];
      a1 += coef1[c] * comp[c * kTile + j];
    }
    out0[j] = a0;
    out1[j] = a1;
  }
}

using CombineFn = void (*)(const float*, const float*, const float*, const float*, const float*,
                           float*, float*, Index);

template <int... K>
constexpr std::array<CombineFn, sizeof...(K)> combine_table(std::integer_sequence<int, K...>) {
  return {&combine_pair<K + 1>...};
}
constexpr std::array<CombineFn, kMaxGroup> kCombine =
    combine_table(std::make_integer_sequence<int, kMaxGroup>());

// Frames [f0, f1) x columns [c0, c1) of out = mean + B P^T (f1 - f0 <= kFrameBlock). With
// `stream` (and at most kMaxGroup components) each pair of rows is made in an L1 buffer and
// copied out with non-temporal stores.
void reconstruct_block(const ShapeModel& model, const Eigen::Ref<const Eigen::MatrixXd>& coef,
                       Eigen::Ref<Frames>& out, Index f0, Index f1, Index c0, Index c1,
                       bool stream) {
  const Index k = model.size();
  stream = stream && k <= kMaxGroup;
  // A tile of P in aligned memory (rows kTile apart): the frames sweep it from L1.
  alignas(64) std::array<float, kMaxGroup * kTile> comp;
  alignas(64) std::array<float, 2 * kTile> pair;
  std::array<float, kFrameBlock * kMaxGroup> b;
  for (Index j0 = c0; j0 < c1; j0 += kTile) {
    const Index n = std::min(kTile, c1 - j0);
    const float* mean = model.mean.data() + j0;
    if (k == 0) {
      for (Index f = f0; f < f1; ++f) out.row(f).segment(j0, n) = model.mean.segment(j0, n);
    }
    for (Index g0 = 0; g0 < k; g0 += kMaxGroup) {
      const Index group = std::min<Index>(kMaxGroup, k - g0);
      for (Index c = 0; c < group; ++c) {
        std::memcpy(comp.data() + c * kTile, &model.components(g0 + c, j0), n * sizeof(float));
      }
      for (Index f = f0; f < f1; ++f) {
        for (Index c = 0; c < group; ++c) {
          b[(f - f0) * kMaxGroup + c] = static_cast<float>(coef(f, g0 + c));
        }
      }
      const CombineFn combine = kCombine[group - 1];
      for (Index f = f0; f < f1; f += 2) {
        const Index g = std::min(f + 1, f1 - 1);  // an odd last frame is paired with itself
        const float* start0 = g0 == 0 ? mean : &out(f, j0);
        const float* start1 = g0 == 0 ? mean : &out(g, j0);
        const float* b0 = &b[(f - f0) * kMaxGroup];
        const float* b1 = &b[(g - f0) * kMaxGroup];
        if (stream) {
          combine(comp.data(), start0, start1, b0, b1, pair.data(), pair.data() + kTile, n);
          stream_copy(&out(f, j0), pair.data(), n);
          if (g != f) stream_copy(&out(g, j0), pair.data() + kTile, n);
        } else {
          combine(comp.data(), start0, start1, b0, b1, &out(f, j0), &out(g, j0), n);
        }
      }
    }
  }
  if (stream) stream_fence();
}

}  // namespace

double ShapeModel::explained_fraction() const {
  return total_variance > 0.0 ? explained_variance.sum() / total_variance : 0.0;
}

Status ShapeModel::check_frames(const Eigen::Ref<const Frames>& frames,
                                const std::string& what) const {
  if (frames.cols() != dims()) {
    return invalid_input(what + ": " + std::to_string(frames.cols()) +
                         " values a frame, the shape model expects " + std::to_string(dims()));
  }
  return ok_status();
}

Status ShapeModel::check_coefficients(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                      const std::string& what) const {
  if (coefficients.cols() != size()) {
    return invalid_input(what + ": " + std::to_string(coefficients.cols()) +
                         " coefficients a frame, the shape model has " + std::to_string(size()) +
                         " components");
  }
  return ok_status();
}

Eigen::MatrixXd ShapeModel::project(const Eigen::Ref<const Frames>& frames) const {
  const Index count = frames.rows();
  const Index d = dims();
  const Index k = size();
  Eigen::MatrixXd b(count, k);
  constexpr Index kRows = 16;
  constexpr Index kCols = 2048;
  const Index blocks = (count + kRows - 1) / kRows;
  // Fixed frame blocks: every frame's coefficients are summed the same way whatever the split.
  tbb::parallel_for(Index{0}, blocks, [&](Index block) {
    const Index f0 = block * kRows;
    const Index rows = std::min(kRows, count - f0);
    RowMatrixXf centred(rows, std::min(kCols, d));
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(rows, k);
    for (Index j0 = 0; j0 < d; j0 += kCols) {
      const Index n = std::min(kCols, d - j0);
      auto c = centred.leftCols(n);
      c.noalias() = frames.block(f0, j0, rows, n).rowwise() - mean.segment(j0, n).transpose();
      sum.noalias() += (c * components.middleCols(j0, n).transpose()).cast<double>();
    }
    b.middleRows(f0, rows) = sum;
  });
  return b;
}

void ShapeModel::reconstruct(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                             Eigen::Ref<Frames> out) const {
  const Index count = coefficients.rows();
  const Index d = dims();
  const Index frame_blocks = (count + kFrameBlock - 1) / kFrameBlock;
  // Few frames: split the columns too, so both cores work.
  const Index column_parts = frame_blocks >= 8 ? 1 : 8;
  const Index part = ((d + column_parts - 1) / column_parts + kTile - 1) / kTile * kTile;
  const bool stream = count * d * Index{sizeof(float)} >= kStreamBytes;
  tbb::parallel_for(
      tbb::blocked_range2d<Index>(0, frame_blocks, 1, 0, (d + part - 1) / part, 1),
      [&](const tbb::blocked_range2d<Index>& r) {
        for (Index fb = r.rows().begin(); fb < r.rows().end(); ++fb) {
          for (Index cp = r.cols().begin(); cp < r.cols().end(); ++cp) {
            reconstruct_block(*this, coefficients, out, fb * kFrameBlock,
                              std::min(count, (fb + 1) * kFrameBlock), cp * part,
                              std::min(d, (cp + 1) * part), stream);
          }
        }
      });
}

Frames ShapeModel::reconstruct(const Eigen::Ref<const Eigen::MatrixXd>& coefficients) const {
  Frames out(coefficients.rows(), dims());
  reconstruct(coefficients, out);
  return out;
}

StatusOr<ShapeModel> fit_shape_model(const Eigen::Ref<const Frames>& frames,
                                     const PcaOptions& options, PcaFitInfo* info) {
  if (frames.rows() < 2) {
    return invalid_input("a shape model needs at least 2 frames, got " +
                         std::to_string(frames.rows()));
  }
  if (frames.cols() < 1) return invalid_input("frames have no values (0 columns)");
  if (Status st = check_options(frames, options); !st.ok()) return st;

  PcaFitInfo local_info;
  PcaFitInfo& fit_info = info != nullptr ? *info : local_info;
  fit_info = PcaFitInfo{};
  const Target target{options.components, options.variance_fraction};
  const Index s = std::min(frames.rows(), frames.cols());
  Solver solver = options.solver;
  if (solver == Solver::kAuto) {
    const bool small = s <= kExactMaxDimension ||
                       (options.components > 0 &&
                        s <= 8 * (Index{options.components} + options.oversampling));
    solver = small ? Solver::kExact : Solver::kRandomized;
  }
  fit_info.solver = solver;
  FrameStats stats;
  StatusOr<Solution> solution = Solution{};
  if (solver == Solver::kExact) {
    StatusOr<FrameStats> computed = frame_stats(frames);
    if (!computed.ok()) return computed.status();
    ++fit_info.passes;
    stats = *std::move(computed);
    solution = exact_solve(frames, stats, target, fit_info);
  } else {
    solution = randomized(frames, stats, target, options, fit_info);
  }
  if (!solution.ok()) return solution.status();

  finish_components(solution->components);
  ShapeModel model;
  model.mean = stats.mean.cast<float>();
  model.components = solution->components.cast<float>();
  model.explained_variance = solution->values / static_cast<double>(frames.rows() - 1);
  model.total_variance = stats.total_variance;
  return model;
}

}  // namespace exvis::shape
