// Dynamic time warping of two multi-dimensional sequences (rows = frames), with a Sakoe-Chiba
// band and step weights. Memory: three anti-diagonals of costs plus 2 bits per cell inside the
// band for the backtrack, never the full n x m matrix of doubles.
//
// Recurrence (a: n x d, b: m x d, c(i, j) = |a_i - b_j|^2, squared Euclidean):
//   D(0, 0) = c(0, 0)
//   D(i, j) = min(D(i-1, j-1) + w_diagonal   * c(i, j),
//                 D(i-1, j)   + w_vertical   * c(i, j),
//                 D(i,   j-1) + w_horizontal * c(i, j))
// over the cells inside the window; cells outside it are unreachable. cost = D(n-1, m-1).
// Ties are broken deterministically in the order diagonal, vertical, horizontal: the backtrack
// takes the diagonal step whenever it is among the minima, then the vertical one (advance in a).
//
// Example:
//   StatusOr<DtwResult> r = dtw(neutral_coefficients, expressive_coefficients, {.band = 0.1});
//   if (!r.ok()) return r.status();
//   Frames warped = warp_to_reference(r->path, expressive.frames, neutral.num_frames());
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "base/npy.h"
#include "base/status.h"

namespace exvis::dtw {

// A warping path: (index into a, index into b) pairs from (0, 0) to (n-1, m-1), each step
// (1, 1), (1, 0) or (0, 1).
using Path = std::vector<std::pair<int, int>>;

struct DtwOptions {
  // Sakoe-Chiba band half-width as a fraction of the longer length, in (0, 1]; 0 = no band.
  // The band is centred on the diagonal from (0, 0) to (n-1, m-1), and always wide enough for
  // a path to exist (see sakoe_chiba_window).
  double band = 0.0;
  // Step weights multiply the local cost of the cell entered by that step; positive, finite.
  double diagonal_weight = 1.0;    // (i-1, j-1) -> (i, j)
  double vertical_weight = 1.0;    // (i-1, j)   -> (i, j)
  double horizontal_weight = 1.0;  // (i, j-1)   -> (i, j)
};

struct DtwResult {
  // Minimal accumulated (weighted) local cost; local cost = squared Euclidean distance between
  // frames. sqrt(cost) is the "DTW distance" of dtaidistance and similar packages (unit weights).
  double cost = 0.0;
  // Warping path from (0, 0) to (n-1, m-1): (index into a, index into b), monotone.
  Path path;
};

// The cells of the n x m grid a path may visit: row i (a frame of a) may be matched with the
// frames first[i]..last[i] (inclusive) of b. A valid window has first[0] = 0,
// last[n-1] = m-1, first[i] <= last[i], both non-decreasing, and first[i+1] <= last[i] + 1, so
// that a path always exists.
struct Window {
  std::vector<int> first;
  std::vector<int> last;
};

// The Sakoe-Chiba window for band fraction `band` in [0, 1] (0 = every cell): row i holds the
// columns j with |j - c_i| <= band * max(n, m), c_i = i (m-1) / (n-1) the diagonal from (0, 0)
// to (n-1, m-1), widened to contain the diagonal staircase (row i from floor(i (m-1) / (n-1))
// up to one before the next row's start) so that a path exists for every band.
StatusOr<Window> sakoe_chiba_window(int n, int m, double band);

// Checks the rules of Window for an n x m grid; the message names the first offending row.
Status check_window(const Window& window, int n, int m);

// a: n x d, b: m x d (rows = frames). Fails on empty sequences, different d, NaN or Inf values
// (naming the sequence, row and column), a band outside [0, 1] or weights that are not
// positive and finite.
StatusOr<DtwResult> dtw(const Eigen::Ref<const Eigen::MatrixXd>& a,
                        const Eigen::Ref<const Eigen::MatrixXd>& b, const DtwOptions& options = {});

// As above on an explicit window (e.g. one that keeps matching phone segments together);
// options.band must be 0 then, the window replaces it.
StatusOr<DtwResult> dtw(const Eigen::Ref<const Eigen::MatrixXd>& a,
                        const Eigen::Ref<const Eigen::MatrixXd>& b, const Window& window,
                        const DtwOptions& options = {});

// Checks that `path` is a warping path for an n x m grid (starts at (0, 0), ends at
// (n-1, m-1), steps (1, 1), (1, 0) or (0, 1)); the message names the first bad entry.
Status check_path(const Path& path, int n, int m);

// The query frames resampled onto the reference time line along a path from dtw(reference,
// query): row i is the mean of the query frames matched to reference frame i. Output n x d.
// The path must pass check_path(path, reference_length, query.rows()).
Eigen::MatrixXd warp_to_reference(const std::vector<std::pair<int, int>>& path,
                                  const Eigen::Ref<const Eigen::MatrixXd>& query,
                                  int reference_length);

// The same for face frames (T x 3n floats, row-major): reads each query row once along the
// path and writes only the output, reference_length x 3n.
Frames warp_to_reference(const Path& path, const Eigen::Ref<const Frames>& query,
                         int reference_length);

// Both sequences expanded along the path: row l of `a` is a.row(path[l].first) and row l of
// `b` is b.row(path[l].second), so the pair has path.size() rows each and matched frames share
// a row (the paper's equal-length, frame-matched training pairs).
struct AlignedPair {
  Eigen::MatrixXd a;  // L x d
  Eigen::MatrixXd b;  // L x d
};
AlignedPair expand_along_path(const Path& path, const Eigen::Ref<const Eigen::MatrixXd>& a,
                              const Eigen::Ref<const Eigen::MatrixXd>& b);

struct AlignedFrames {
  Frames a;  // L x 3n
  Frames b;  // L x 3n
};
AlignedFrames expand_along_path(const Path& path, const Eigen::Ref<const Frames>& a,
                                const Eigen::Ref<const Frames>& b);

}  // namespace exvis::dtw
