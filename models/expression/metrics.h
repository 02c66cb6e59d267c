// Objective measures of a transform (DESIGN.md "Evaluation"): distribution shift per component,
// and whether the speech movements survive.
#pragma once

#include <Eigen/Core>

#include "base/npy.h"

namespace exvis::expression {

// Quantile q in [0, 1] of the values with linear interpolation between order statistics
// (NumPy's default method). values must be non-empty.
double quantile(const Eigen::Ref<const Eigen::VectorXd>& values, double q);

// 1-D Wasserstein-1 (earth mover's) distance between two empirical distributions of any sizes:
// the integral of |F_a(x) - F_b(x)| dx.
double wasserstein_1d(const Eigen::Ref<const Eigen::VectorXd>& a,
                      const Eigen::Ref<const Eigen::VectorXd>& b);

// Share of `values` inside [quantile(reference, lo), quantile(reference, hi)].
double in_range_share(const Eigen::Ref<const Eigen::VectorXd>& values,
                      const Eigen::Ref<const Eigen::VectorXd>& reference, double lo = 0.05,
                      double hi = 0.95);

// Pearson correlation; 0 when either side is constant.
double pearson(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b);

// Per-frame 3-D distance between points p and q of T x 3n frames (e.g. the inner lips 62 and 66
// of the 68-landmark scheme: the mouth opening).
Eigen::VectorXd point_distance(const Eigen::Ref<const Frames>& frames, int p, int q);

}  // namespace exvis::expression
