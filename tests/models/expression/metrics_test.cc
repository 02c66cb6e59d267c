// Distribution and speech measures against values computed by hand (and by NumPy/SciPy).
#include "models/expression/metrics.h"

#include <random>

#include <gtest/gtest.h>

namespace exvis::expression {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

TEST(Quantile, LinearInterpolationLikeNumPy) {
  // np.quantile([4, 1, 3, 2], [0.05, 0.5, 0.95]) = [1.15, 2.5, 3.85]
  EXPECT_NEAR(quantile(vec({4, 1, 3, 2}), 0.05), 1.15, 1e-12);
  EXPECT_NEAR(quantile(vec({4, 1, 3, 2}), 0.5), 2.5, 1e-12);
  EXPECT_NEAR(quantile(vec({4, 1, 3, 2}), 0.95), 3.85, 1e-12);
  EXPECT_EQ(quantile(vec({7}), 0.3), 7.0);
}

TEST(Wasserstein, KnownValues) {
  EXPECT_NEAR(wasserstein_1d(vec({0, 1, 2}), vec({1, 2, 3})), 1.0, 1e-12);
  // scipy.stats.wasserstein_distance([0, 0, 1], [0, 1]) = 1/6
  EXPECT_NEAR(wasserstein_1d(vec({0, 0, 1}), vec({0, 1})), 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(wasserstein_1d(vec({3, 1, 2}), vec({2, 3, 1})), 0.0, 1e-12);
  EXPECT_NEAR(wasserstein_1d(vec({5}), vec({1, 2})), 3.5, 1e-12);
}

TEST(Wasserstein, EqualsMeanAbsoluteDifferenceOfSortedSamples) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd a(200), b(200);
  for (int i = 0; i < 200; ++i) {
    a(i) = normal(rng);
    b(i) = 0.5 + 2.0 * normal(rng);
  }
  Eigen::VectorXd sa = a, sb = b;
  std::sort(sa.begin(), sa.end());
  std::sort(sb.begin(), sb.end());
  EXPECT_NEAR(wasserstein_1d(a, b), (sa - sb).cwiseAbs().mean(), 1e-12);
}

TEST(InRange, ShareInsideThe5To95Range) {
  EXPECT_DOUBLE_EQ(in_range_share(vec({1, 1.2, 3.9, 2}), vec({1, 2, 3, 4})), 0.5);
  EXPECT_DOUBLE_EQ(in_range_share(vec({2, 3}), vec({1, 2, 3, 4})), 1.0);
}

TEST(Pearson, SignAndScaleInvariance) {
  const Eigen::VectorXd a = vec({1, 2, 4, 3});
  EXPECT_NEAR(pearson(a, 3.0 * a + Eigen::VectorXd::Constant(4, 1.0)), 1.0, 1e-12);
  EXPECT_NEAR(pearson(a, -a), -1.0, 1e-12);
  EXPECT_EQ(pearson(a, Eigen::VectorXd::Ones(4)), 0.0);
}

TEST(PointDistance, DistanceBetweenTwoPointsPerFrame) {
  Frames f = Frames::Zero(2, 9);
  f.row(0) << 0, 0, 0, 3, 4, 0, 9, 9, 9;
  f.row(1) << 1, 1, 1, 1, 1, 3, 0, 0, 0;
  const Eigen::VectorXd d = point_distance(f, 0, 1);
  EXPECT_DOUBLE_EQ(d(0), 5.0);
  EXPECT_DOUBLE_EQ(d(1), 2.0);
}

}  // namespace
}  // namespace exvis::expression
