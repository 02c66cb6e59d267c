// A small L2-regularised logistic-regression classifier on per-utterance statistics, and its
// leave-one-group-out evaluation: the objective stand-in for the viewers of a forced-choice test.
//
// Samples are rows of X (m x d), labels 0 / 1. Features are standardised with the training
// rows' mean and standard deviation before the fit, so the penalty treats them alike; the fit is
// Newton's method (iteratively reweighted least squares) on
//   sum_i log(1 + exp(-y'_i (w . z_i + c))) + (l2 / 2) |w|^2      (y' = +-1, bias not penalised).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "base/status.h"

namespace exvis::report {

struct LogisticOptions {
  double l2 = 1.0;        // penalty on the weights (standardised features)
  int max_iterations = 100;
  double tolerance = 1e-10;  // on the largest Newton step
};

struct LogisticModel {
  Eigen::VectorXd mean;     // d, of the training features
  Eigen::VectorXd scale;    // d, their standard deviation (1 where constant)
  Eigen::VectorXd weights;  // d, on the standardised features
  double bias = 0.0;
  int iterations = 0;

  // P(label 1 | x) for one sample (d values).
  double probability(const Eigen::Ref<const Eigen::VectorXd>& x) const;
};

// Fails on mismatched sizes, labels other than 0 / 1, non-finite features, or a single class.
StatusOr<LogisticModel> fit_logistic(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                     const std::vector<int>& labels,
                                     const LogisticOptions& options = {});

// Leave-one-group-out: for each group, fit on the rows of the other groups and predict the rows
// of the group (e.g. a group = the takes of one sentence pair, so neither take of a pair is seen
// while it is tested). Returns P(label 1) per row.
StatusOr<std::vector<double>> leave_group_out(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                              const std::vector<int>& labels,
                                              const std::vector<int>& groups,
                                              const LogisticOptions& options = {});

}  // namespace exvis::report
