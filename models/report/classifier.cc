// Logistic regression by Newton's method, and leave-one-group-out evaluation.
#include "models/report/classifier.h"

#include <cmath>
#include <set>
#include <string>

#include <Eigen/Cholesky>

namespace exvis::report {
namespace {

double sigmoid(double v) {
  return v >= 0.0 ? 1.0 / (1.0 + std::exp(-v)) : std::exp(v) / (1.0 + std::exp(v));
}

}  // namespace

double LogisticModel::probability(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const Eigen::VectorXd z = (x - mean).cwiseQuotient(scale);
  return sigmoid(weights.dot(z) + bias);
}

StatusOr<LogisticModel> fit_logistic(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                     const std::vector<int>& labels, const LogisticOptions& options) {
  const Eigen::Index m = x.rows(), d = x.cols();
  if (m != static_cast<Eigen::Index>(labels.size())) {
    return invalid_input("logistic regression: " + std::to_string(m) + " samples but " +
                         std::to_string(labels.size()) + " labels");
  }
  if (m < 2 || d < 1) return invalid_input("logistic regression needs at least 2 samples and 1 feature");
  if (!x.allFinite()) return invalid_input("logistic regression: a feature is not finite");
  int ones = 0;
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != 0 && labels[i] != 1) {
      return invalid_input("logistic regression: label " + std::to_string(i) + " is " +
                           std::to_string(labels[i]) + ", expected 0 or 1");
    }
    ones += labels[i];
  }
  if (ones == 0 || ones == m) return invalid_input("logistic regression: the training samples are all of one class");
  if (!(options.l2 > 0.0)) return invalid_input("logistic regression: l2 must be positive");

  LogisticModel model;
  model.mean = x.colwise().mean().transpose();
  const Eigen::MatrixXd centred = x.rowwise() - model.mean.transpose();
  model.scale = (centred.colwise().squaredNorm() / static_cast<double>(m)).cwiseSqrt().transpose();
  for (Eigen::Index j = 0; j < d; ++j) {
    if (!(model.scale[j] > 1e-12 * (1.0 + std::abs(model.mean[j])))) model.scale[j] = 1.0;
  }
  // Design matrix with the bias as the last column.
  Eigen::MatrixXd z(m, d + 1);
  z.leftCols(d) = centred.array().rowwise() / model.scale.transpose().array();
  z.col(d).setOnes();
  Eigen::VectorXd y(m);
  for (Eigen::Index i = 0; i < m; ++i) y[i] = labels[static_cast<size_t>(i)];
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(d + 1);
  Eigen::VectorXd penalty = Eigen::VectorXd::Constant(d + 1, options.l2);
  penalty[d] = 1e-8;  // keeps the Hessian positive definite without biasing the intercept
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::VectorXd eta = z * theta;
    Eigen::VectorXd p(m), w(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      p[i] = sigmoid(eta[i]);
      w[i] = std::max(p[i] * (1.0 - p[i]), 1e-12);
    }
    const Eigen::VectorXd gradient = z.transpose() * (p - y) + penalty.cwiseProduct(theta);
    Eigen::MatrixXd hessian = z.transpose() * w.asDiagonal() * z;
    hessian.diagonal() += penalty;
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    if (!step.allFinite()) return invalid_input("logistic regression: the Newton step is not finite");
    theta -= step;
    model.iterations = it + 1;
    if (step.cwiseAbs().maxCoeff() < options.tolerance) break;
  }
  model.weights = theta.head(d);
  model.bias = theta[d];
  return model;
}

StatusOr<std::vector<double>> leave_group_out(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                              const std::vector<int>& labels,
                                              const std::vector<int>& groups,
                                              const LogisticOptions& options) {
  if (groups.size() != labels.size() || static_cast<Eigen::Index>(groups.size()) != x.rows()) {
    return invalid_input("leave-one-group-out: " + std::to_string(x.rows()) + " samples, " +
                         std::to_string(labels.size()) + " labels and " +
                         std::to_string(groups.size()) + " groups");
  }
  const std::set<int> distinct(groups.begin(), groups.end());
  if (distinct.size() < 2) return invalid_input("leave-one-group-out needs at least 2 groups");
  std::vector<double> probability(groups.size(), 0.0);
  for (int g : distinct) {
    std::vector<Eigen::Index> train;
    std::vector<int> train_labels;
    for (size_t i = 0; i < groups.size(); ++i) {
      if (groups[i] != g) {
        train.push_back(static_cast<Eigen::Index>(i));
        train_labels.push_back(labels[i]);
      }
    }
    Eigen::MatrixXd xt(static_cast<Eigen::Index>(train.size()), x.cols());
    for (size_t r = 0; r < train.size(); ++r) xt.row(static_cast<Eigen::Index>(r)) = x.row(train[r]);
    StatusOr<LogisticModel> model = fit_logistic(xt, train_labels, options);
    if (!model.ok()) return model.status().with_context("without group " + std::to_string(g));
    for (size_t i = 0; i < groups.size(); ++i) {
      if (groups[i] == g) probability[i] = model->probability(x.row(static_cast<Eigen::Index>(i)).transpose());
    }
  }
  return probability;
}

}  // namespace exvis::report
