// Dynamic time warping along anti-diagonals: every cell of diagonal k = i + j depends only on
// diagonals k-1 and k-2, so each diagonal is a few straight loops the compiler vectorises, with
// no serial min-plus chain along a row. Memory: three diagonals of accumulated cost, one of local
// cost, and 2 bits per window cell for the backtrack.
#include "models/dtw/dtw.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <new>
#include <sstream>
#include <string>

namespace exvis::dtw {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Backtrack codes, 2 bits per cell, written branch-free by the recurrence: bit 0 says the
// vertical step beat the diagonal one, bit 1 that the horizontal step beat the better of the two.
// So 0 = entered from (i-1, j-1), 1 = from (i-1, j), 2 or 3 = from (i, j-1).
constexpr uint8_t kVerticalBit = 1;
constexpr uint8_t kHorizontalBit = 2;

// A parameter as the user would write it: 0.1, -2, 1e-07, inf, nan.
std::string format_number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

Status check_sequence(const Eigen::Ref<const Eigen::MatrixXd>& x, const char* name) {
  if (x.rows() == 0 || x.cols() == 0) {
    return invalid_input(std::string("dtw: sequence '") + name + "' is empty (" +
                         std::to_string(x.rows()) + " x " + std::to_string(x.cols()) +
                         "), at least one frame of at least one value expected");
  }
  if (x.rows() > std::numeric_limits<int>::max() / 2) {
    return invalid_input(std::string("dtw: sequence '") + name + "' has " +
                         std::to_string(x.rows()) + " frames, more than dtw can index");
  }
  if (x.allFinite()) return ok_status();
  // Report the first offending value in frame order.
  for (Eigen::Index row = 0; row < x.rows(); ++row) {
    for (Eigen::Index col = 0; col < x.cols(); ++col) {
      const double v = x(row, col);
      if (!std::isfinite(v)) {
        return numerical_error(std::string("dtw: sequence '") + name + "' row " +
                               std::to_string(row) + " column " + std::to_string(col) + " is " +
                               (std::isnan(v) ? "nan" : (v > 0 ? "+inf" : "-inf")) +
                               ", finite values expected");
      }
    }
  }
  return ok_status();
}

Status check_weight(double weight, const char* name) {
  if (std::isfinite(weight) && weight > 0.0) return ok_status();
  return invalid_input(std::string("dtw: ") + name + " expected positive and finite, got " +
                       format_number(weight));
}

Status check_inputs(const Eigen::Ref<const Eigen::MatrixXd>& a,
                    const Eigen::Ref<const Eigen::MatrixXd>& b, const DtwOptions& options) {
  if (Status s = check_sequence(a, "a"); !s.ok()) return s;
  if (Status s = check_sequence(b, "b"); !s.ok()) return s;
  if (a.cols() != b.cols()) {
    return invalid_input("dtw: sequences 'a' (" + std::to_string(a.rows()) + " x " +
                         std::to_string(a.cols()) + ") and 'b' (" + std::to_string(b.rows()) +
                         " x " + std::to_string(b.cols()) +
                         ") have different frame dimensions, equal column counts expected");
  }
  if (Status s = check_weight(options.diagonal_weight, "diagonal_weight"); !s.ok()) return s;
  if (Status s = check_weight(options.vertical_weight, "vertical_weight"); !s.ok()) return s;
  if (Status s = check_weight(options.horizontal_weight, "horizontal_weight"); !s.ok()) return s;
  return ok_status();
}

// Up to this many channels are summed in one pass over a diagonal, so that the local costs are
// loaded and stored once per pass rather than once per channel.
constexpr int kChannelsPerPass = 4;

// c[i] (+)= sum over kChannels channels of (a[i] - b[i + shift])^2, i = start..end; the
// channels are added in order, as a plain loop over the frame would.
template <int kChannels, bool kFirst>
void add_local_costs_fixed(const double* const* a, const double* const* b, int shift, int start,
                           int end, double* c) {
  for (int i = start; i <= end; ++i) {
    double sum = 0.0;
    if constexpr (!kFirst) sum = c[i];
    for (int k = 0; k < kChannels; ++k) {
      const double diff = a[k][i] - b[k][i + shift];
      sum += diff * diff;
    }
    c[i] = sum;
  }
}

void add_local_costs(const double* const* a, const double* const* b, int channels, bool first,
                     int shift, int start, int end, double* c) {
  switch (channels * 2 + (first ? 1 : 0)) {
    case 2:
      return add_local_costs_fixed<1, false>(a, b, shift, start, end, c);
    case 3:
      return add_local_costs_fixed<1, true>(a, b, shift, start, end, c);
    case 4:
      return add_local_costs_fixed<2, false>(a, b, shift, start, end, c);
    case 5:
      return add_local_costs_fixed<2, true>(a, b, shift, start, end, c);
    case 6:
      return add_local_costs_fixed<3, false>(a, b, shift, start, end, c);
    case 7:
      return add_local_costs_fixed<3, true>(a, b, shift, start, end, c);
    case 8:
      return add_local_costs_fixed<4, false>(a, b, shift, start, end, c);
    default:
      return add_local_costs_fixed<4, true>(a, b, shift, start, end, c);
  }
}

// Where the cells of each anti-diagonal k = i + j inside the window lie: rows
// start[k]..end[k], and their backtrack codes from byte offset[k] on, 4 cells a byte.
struct DiagonalLayout {
  std::vector<int> start;
  std::vector<int> end;
  std::vector<size_t> offset;  // num_diagonals + 1 entries
};

DiagonalLayout layout_diagonals(const Window& window, int n, int m) {
  const int num_diagonals = n + m - 1;
  DiagonalLayout layout;
  layout.start.resize(num_diagonals);
  layout.end.resize(num_diagonals);
  layout.offset.resize(num_diagonals + 1);
  // first[i] + i and last[i] + i increase strictly with i, so the rows of diagonal k that lie
  // in the window form one run, and both ends of the run move by at most one per diagonal.
  int start = 0;
  int end = -1;
  layout.offset[0] = 0;
  for (int k = 0; k < num_diagonals; ++k) {
    while (window.last[start] + start < k) ++start;
    while (end + 1 < n && window.first[end + 1] + end + 1 <= k) ++end;
    layout.start[k] = start;
    layout.end[k] = end;
    layout.offset[k + 1] = layout.offset[k] + static_cast<size_t>(end - start + 1 + 3) / 4;
  }
  return layout;
}

StatusOr<DtwResult> dtw_checked(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                const Eigen::Ref<const Eigen::MatrixXd>& b, const Window& window,
                                const DtwOptions& options) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(b.rows());
  const int d = static_cast<int>(a.cols());
  const double w_diagonal = options.diagonal_weight;
  const double w_vertical = options.vertical_weight;
  const double w_horizontal = options.horizontal_weight;

  const DiagonalLayout layout = layout_diagonals(window, n, m);
  const int num_diagonals = n + m - 1;
  std::unique_ptr<uint8_t[]> codes;
  try {
    // Uninitialised on purpose: every byte is written before the backtrack reads it.
    codes.reset(new uint8_t[layout.offset[num_diagonals]]);
  } catch (const std::bad_alloc&) {
    return invalid_input("dtw: the backtrack of a " + std::to_string(n) + " x " +
                         std::to_string(m) + " grid needs " +
                         std::to_string(layout.offset[num_diagonals] >> 20) +
                         " MiB, more than is free; use a band");
  }

  // b with its frames in reverse order, so that b(j = k - i) is read forwards along i.
  const Eigen::MatrixXd b_reversed = b.colwise().reverse();

  // Accumulated cost of diagonals k-2, k-1 and k, indexed by row + 1 so that row -1 exists;
  // the entries just outside each diagonal's run hold +inf (cells outside the window).
  std::vector<double> buffers(3 * static_cast<size_t>(n + 2), kInf);
  double* before_previous = buffers.data();
  double* previous = before_previous + (n + 2);
  double* current = previous + (n + 2);
  std::vector<double> local(n);
  std::vector<const double*> a_columns(d);
  std::vector<const double*> b_columns(d);
  for (int dim = 0; dim < d; ++dim) {
    a_columns[dim] = a.col(dim).data();
    b_columns[dim] = b_reversed.col(dim).data();
  }
  std::vector<uint8_t> step(static_cast<size_t>(n) + 4);

  // Diagonal 0 is the single cell (0, 0), entered by no step.
  previous[1] = (a.row(0) - b.row(0)).squaredNorm();
  codes[0] = 0;

  for (int k = 1; k < num_diagonals; ++k) {
    const int start = layout.start[k];
    const int end = layout.end[k];
    // Local costs c(i, k - i) for rows start..end, summed over the channels in order.
    double* c = local.data();
    const int shift = m - 1 - k;  // b_reversed row of (i, k - i) is i + shift
    for (int dim = 0; dim < d; dim += kChannelsPerPass) {
      add_local_costs(a_columns.data() + dim, b_columns.data() + dim,
                      std::min(kChannelsPerPass, d - dim), dim == 0, shift, start, end, c);
    }
    // The recurrence, branch-free so that it vectorises; strict comparisons keep the diagonal,
    // then the vertical step on ties.
    uint8_t* s = step.data();
    for (int i = start; i <= end; ++i) {
      const double from_diagonal = before_previous[i] + w_diagonal * c[i];   // (i-1, j-1)
      const double from_vertical = previous[i] + w_vertical * c[i];          // (i-1, j)
      const double from_horizontal = previous[i + 1] + w_horizontal * c[i];  // (i, j-1)
      const bool vertical = from_vertical < from_diagonal;
      const double best_two = vertical ? from_vertical : from_diagonal;
      const bool horizontal = from_horizontal < best_two;
      current[i + 1] = horizontal ? from_horizontal : best_two;
      s[i - start] = static_cast<uint8_t>(vertical * kVerticalBit + horizontal * kHorizontalBit);
    }
    // Row start-1 may still hold a finite cost from diagonal k-3; the next diagonals read it as
    // outside the window. Rows past `end` were never inside a run (runs only move forwards), so
    // they keep their initial +inf.
    current[start] = kInf;
    // Pack 4 codes a byte; the tail of the last byte is padded with zeros.
    const int count = end - start + 1;
    for (int pad = count; pad < ((count + 3) & ~3); ++pad) step[pad] = 0;
    uint8_t* out = codes.get() + layout.offset[k];
    for (int q = 0; q < (count + 3) / 4; ++q) {
      const uint8_t* group = step.data() + 4 * q;
      out[q] = static_cast<uint8_t>(group[0] | (group[1] << 2) | (group[2] << 4) | (group[3] << 6));
    }
    std::swap(before_previous, previous);
    std::swap(previous, current);
  }

  DtwResult result;
  result.cost = previous[n];  // diagonal n+m-2 holds only (n-1, m-1)
  if (!std::isfinite(result.cost)) {
    return numerical_error("dtw: the accumulated cost of the " + std::to_string(n) + " x " +
                           std::to_string(m) +
                           " alignment overflows a double; scale the sequences down");
  }

  // Backtrack from (n-1, m-1); every cell on the way has a finite cost, so its code points to
  // a cell inside the window.
  result.path.reserve(static_cast<size_t>(n + m - 1));
  int i = n - 1;
  int j = m - 1;
  result.path.emplace_back(i, j);
  while (i > 0 || j > 0) {
    const int k = i + j;
    const int o = i - layout.start[k];
    const int code = (codes[layout.offset[k] + o / 4] >> (2 * (o % 4))) & 3;
    if (code & kHorizontalBit) {
      --j;
    } else if (code & kVerticalBit) {
      --i;
    } else {
      --i;
      --j;
    }
    result.path.emplace_back(i, j);
  }
  std::reverse(result.path.begin(), result.path.end());
  return result;
}

template <typename Matrix, typename Query>
Matrix warp_rows(const Path& path, const Query& query, int reference_length) {
  Matrix out = Matrix::Zero(reference_length, query.cols());
  // A path visits the matches of each reference frame consecutively: sum them, then divide.
  size_t l = 0;
  while (l < path.size()) {
    const int i = path[l].first;
    assert(i >= 0 && i < reference_length && "path does not fit the reference");
    size_t count = 0;
    for (; l < path.size() && path[l].first == i; ++l, ++count) {
      out.row(i) += query.row(path[l].second);
    }
    out.row(i) /= static_cast<typename Matrix::Scalar>(count);
  }
  return out;
}

template <typename Matrix, typename Input>
void expand_rows(const Path& path, const Input& a, const Input& b, Matrix& out_a, Matrix& out_b) {
  const Eigen::Index length = static_cast<Eigen::Index>(path.size());
  out_a.resize(length, a.cols());
  out_b.resize(length, b.cols());
  for (Eigen::Index l = 0; l < length; ++l) {
    out_a.row(l) = a.row(path[l].first);
    out_b.row(l) = b.row(path[l].second);
  }
}

}  // namespace

StatusOr<Window> sakoe_chiba_window(int n, int m, double band) {
  if (n <= 0 || m <= 0) {
    return invalid_input("dtw: window of a " + std::to_string(n) + " x " + std::to_string(m) +
                         " grid, positive lengths expected");
  }
  if (!(band >= 0.0 && band <= 1.0)) {
    return invalid_input("dtw: band expected a fraction in [0, 1] (0 = no band), got " +
                         format_number(band));
  }
  Window window;
  window.first.assign(n, 0);
  window.last.assign(n, m - 1);
  if (band == 0.0) return window;
  const double half_width = band * std::max(n, m);
  for (int i = 0; i < n; ++i) {
    // The diagonal staircase: a path along the line from (0, 0) to (n-1, m-1).
    const int stair_first = n == 1 ? 0 : static_cast<int>(int64_t{i} * (m - 1) / (n - 1));
    const int next_first = n == 1 ? m : static_cast<int>(int64_t{i + 1} * (m - 1) / (n - 1));
    const int stair_last = i == n - 1 ? m - 1 : std::max(stair_first, next_first - 1);
    const double centre = n == 1 ? 0.0 : static_cast<double>(i) * (m - 1) / (n - 1);
    const double band_first = std::ceil(centre - half_width);
    const double band_last = std::floor(centre + half_width);
    window.first[i] = std::min(stair_first, static_cast<int>(std::max(band_first, 0.0)));
    window.last[i] = std::max(stair_last, static_cast<int>(std::min(band_last, m - 1.0)));
  }
  return window;
}

Status check_window(const Window& window, int n, int m) {
  if (static_cast<int>(window.first.size()) != n || static_cast<int>(window.last.size()) != n) {
    return invalid_input("dtw: window has " + std::to_string(window.first.size()) + " first and " +
                         std::to_string(window.last.size()) + " last entries, " +
                         std::to_string(n) + " (one per frame of 'a') expected");
  }
  if (n == 0) return invalid_input("dtw: window for an empty sequence 'a'");
  if (window.first[0] != 0) {
    return invalid_input("dtw: window row 0 starts at column " + std::to_string(window.first[0]) +
                         ", 0 expected (a path starts at (0, 0))");
  }
  if (window.last[n - 1] != m - 1) {
    return invalid_input("dtw: window row " + std::to_string(n - 1) + " ends at column " +
                         std::to_string(window.last[n - 1]) + ", " + std::to_string(m - 1) +
                         " expected (a path ends at (n-1, m-1))");
  }
  for (int i = 0; i < n; ++i) {
    const int first = window.first[i];
    const int last = window.last[i];
    if (first < 0 || last >= m || first > last) {
      return invalid_input("dtw: window row " + std::to_string(i) + " holds columns " +
                           std::to_string(first) + ".." + std::to_string(last) +
                           ", a non-empty range inside 0.." + std::to_string(m - 1) + " expected");
    }
    if (i > 0 && (first < window.first[i - 1] || last < window.last[i - 1])) {
      return invalid_input("dtw: window row " + std::to_string(i) + " (" + std::to_string(first) +
                           ".." + std::to_string(last) + ") starts or ends before row " +
                           std::to_string(i - 1) + " (" + std::to_string(window.first[i - 1]) +
                           ".." + std::to_string(window.last[i - 1]) +
                           "), non-decreasing bounds expected");
    }
    if (i > 0 && first > window.last[i - 1] + 1) {
      return invalid_input("dtw: window row " + std::to_string(i) + " starts at column " +
                           std::to_string(first) + " but row " + std::to_string(i - 1) +
                           " ends at " + std::to_string(window.last[i - 1]) +
                           ", no path can pass; rows must overlap or touch");
    }
  }
  return ok_status();
}

StatusOr<DtwResult> dtw(const Eigen::Ref<const Eigen::MatrixXd>& a,
                        const Eigen::Ref<const Eigen::MatrixXd>& b, const DtwOptions& options) {
  if (Status s = check_inputs(a, b, options); !s.ok()) return s;
  StatusOr<Window> window =
      sakoe_chiba_window(static_cast<int>(a.rows()), static_cast<int>(b.rows()), options.band);
  if (!window.ok()) return window.status();
  return dtw_checked(a, b, *window, options);
}

StatusOr<DtwResult> dtw(const Eigen::Ref<const Eigen::MatrixXd>& a,
                        const Eigen::Ref<const Eigen::MatrixXd>& b, const Window& window,
                        const DtwOptions& options) {
  if (Status s = check_inputs(a, b, options); !s.ok()) return s;
  if (options.band != 0.0) {
    return invalid_input("dtw: band " + format_number(options.band) +
                         " given together with a window; the window replaces the band, set it "
                         "to 0");
  }
  if (Status s = check_window(window, static_cast<int>(a.rows()), static_cast<int>(b.rows()));
      !s.ok()) {
    return s;
  }
  return dtw_checked(a, b, window, options);
}

Status check_path(const Path& path, int n, int m) {
  if (path.empty()) return invalid_input("dtw: path is empty, (0, 0) .. (n-1, m-1) expected");
  if (path.front() != std::pair<int, int>(0, 0)) {
    return invalid_input("dtw: path starts at (" + std::to_string(path.front().first) + ", " +
                         std::to_string(path.front().second) + "), (0, 0) expected");
  }
  for (size_t l = 1; l < path.size(); ++l) {
    const int di = path[l].first - path[l - 1].first;
    const int dj = path[l].second - path[l - 1].second;
    if (di < 0 || dj < 0 || di > 1 || dj > 1 || di + dj == 0) {
      return invalid_input("dtw: path entry " + std::to_string(l) + " (" +
                           std::to_string(path[l].first) + ", " + std::to_string(path[l].second) +
                           ") does not follow (" + std::to_string(path[l - 1].first) + ", " +
                           std::to_string(path[l - 1].second) +
                           ") by a step (1, 1), (1, 0) or (0, 1)");
    }
  }
  if (path.back() != std::pair<int, int>(n - 1, m - 1)) {
    return invalid_input("dtw: path ends at (" + std::to_string(path.back().first) + ", " +
                         std::to_string(path.back().second) + "), (" + std::to_string(n - 1) +
                         ", " + std::to_string(m - 1) + ") expected");
  }
  return ok_status();
}

Eigen::MatrixXd warp_to_reference(const std::vector<std::pair<int, int>>& path,
                                  const Eigen::Ref<const Eigen::MatrixXd>& query,
                                  int reference_length) {
  return warp_rows<Eigen::MatrixXd>(path, query, reference_length);
}

Frames warp_to_reference(const Path& path, const Eigen::Ref<const Frames>& query,
                         int reference_length) {
  return warp_rows<Frames>(path, query, reference_length);
}

AlignedPair expand_along_path(const Path& path, const Eigen::Ref<const Eigen::MatrixXd>& a,
                              const Eigen::Ref<const Eigen::MatrixXd>& b) {
  AlignedPair pair;
  expand_rows(path, a, b, pair.a, pair.b);
  return pair;
}

AlignedFrames expand_along_path(const Path& path, const Eigen::Ref<const Frames>& a,
                                const Eigen::Ref<const Frames>& b) {
  AlignedFrames pair;
  expand_rows(path, a, b, pair.a, pair.b);
  return pair;
}

}  // namespace exvis::dtw
