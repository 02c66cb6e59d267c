// Dynamic time warping of two multi-dimensional sequences (rows = frames), with a Sakoe-Chiba
// band and step weights. Memory: two rows of costs plus 2 bits per cell inside the band for the
// backtrack, never the full n x m matrix of doubles.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "base/status.h"

namespace exvis::dtw {

struct DtwOptions {
  // Sakoe-Chiba band half-width as a fraction of the longer length, in (0, 1]; 0 = no band.
  // The band is centred on the diagonal from (0, 0) to (n-1, m-1), and always wide enough for
  // a path to exist.
  double band = 0.0;
  // Step weights multiply the local cost of the cell entered by that step.
  double diagonal_weight = 1.0;   // (i-1, j-1) -> (i, j)
  double vertical_weight = 1.0;   // (i-1, j)   -> (i, j)
  double horizontal_weight = 1.0; // (i, j-1)   -> (i, j)
};

struct DtwResult {
  // Minimal accumulated local cost; local cost = squared Euclidean distance between frames.
  double cost = 0.0;
  // Warping path from (0, 0) to (n-1, m-1): (index into a, index into b), monotone.
  std::vector<std::pair<int, int>> path;
};

StatusOr<DtwResult> dtw(const Eigen::Ref<const Eigen::MatrixXd>& a,
                        const Eigen::Ref<const Eigen::MatrixXd>& b, const DtwOptions& options = {});

// The query frames resampled onto the reference time line along a path from dtw(reference,
// query): row i is the mean of the query frames matched to reference frame i. Output n x d.
Eigen::MatrixXd warp_to_reference(const std::vector<std::pair<int, int>>& path,
                                  const Eigen::Ref<const Eigen::MatrixXd>& query, int reference_length);

}  // namespace exvis::dtw
