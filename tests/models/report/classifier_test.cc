// Logistic regression: recovers a known linear rule, separates what is separable, and is at
// chance on labels that carry no information.
#include "models/report/classifier.h"

#include <random>

#include <gtest/gtest.h>

namespace exvis::report {
namespace {

TEST(Logistic, RecoversTheDirectionOfAKnownRule) {
  // Labels drawn from P(1 | x) = sigmoid(2 x0 - x1); x2 is noise.
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  const int m = 4000;
  Eigen::MatrixXd x(m, 3);
  std::vector<int> y(m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < 3; ++j) x(i, j) = g(rng);
    const double p = 1.0 / (1.0 + std::exp(-(2 * x(i, 0) - x(i, 1))));
    y[static_cast<size_t>(i)] = u(rng) < p;
  }
  LogisticOptions o;
  o.l2 = 1e-3;
  StatusOr<LogisticModel> model = fit_logistic(x, y, o);
  ASSERT_TRUE(model.ok()) << model.status().message();
  // Weights are on standardised features (unit variance here): close to the true ones.
  EXPECT_NEAR(model->weights[0] / model->scale[0], 2.0, 0.2);
  EXPECT_NEAR(model->weights[1] / model->scale[1], -1.0, 0.15);
  EXPECT_NEAR(model->weights[2], 0.0, 0.15);
  EXPECT_NEAR(model->probability(Eigen::Vector3d(1, 2, 0)), 0.5, 0.06);
  EXPECT_GT(model->probability(Eigen::Vector3d(2, 0, 0)), 0.95);
}

TEST(Logistic, LeaveGroupOutSeparatesShiftedClassesAndNotRandomLabels) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  const int groups = 12;
  Eigen::MatrixXd x(2 * groups, 4);
  std::vector<int> y, grp, random_y;
  for (int i = 0; i < groups; ++i) {
    for (int c = 0; c < 2; ++c) {
      for (int j = 0; j < 4; ++j) x(2 * i + c, j) = g(rng) + (c == 1 && j == 2 ? 10.0 : 0.0);
      y.push_back(c);
      grp.push_back(i);
    }
  }
  StatusOr<std::vector<double>> p = leave_group_out(x, y, grp);
  ASSERT_TRUE(p.ok()) << p.status().message();
  for (size_t i = 0; i < y.size(); ++i) EXPECT_EQ((*p)[i] >= 0.5, y[i] == 1) << i;

  // Labels independent of the features: over many draws the accuracy is about 1/2.
  int correct = 0, total = 0;
  std::bernoulli_distribution coin(0.5);
  for (int draw = 0; draw < 40; ++draw) {
    random_y.clear();
    for (int i = 0; i < groups; ++i) {
      const int first = coin(rng);
      random_y.push_back(first);
      random_y.push_back(1 - first);
    }
    StatusOr<std::vector<double>> q = leave_group_out(x.leftCols(2), random_y, grp);
    ASSERT_TRUE(q.ok());
    for (size_t i = 0; i < random_y.size(); ++i) correct += ((*q)[i] >= 0.5) == (random_y[i] == 1);
    total += static_cast<int>(random_y.size());
  }
  EXPECT_NEAR(static_cast<double>(correct) / total, 0.5, 0.08);
}

TEST(Logistic, ErrorsNameTheProblem) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(4, 2);
  StatusOr<LogisticModel> one = fit_logistic(x, {1, 1, 1, 1});
  ASSERT_FALSE(one.ok());
  EXPECT_NE(one.status().message().find("all of one class"), std::string::npos);
  StatusOr<LogisticModel> bad = fit_logistic(x, {0, 1, 2, 0});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("label 2 is 2, expected 0 or 1"), std::string::npos);
  EXPECT_FALSE(fit_logistic(x, {0, 1}).ok());
}

}  // namespace
}  // namespace exvis::report
