// Energy signatures, weights and eq. 8 on hand-computed cases (paper eq. 5-8).
#include "models/expression/signature.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace exvis::expression {
namespace {

Eigen::MatrixXd example_sources() {
  Eigen::MatrixXd s(3, 2);
  s << 1, -2,  //
      3, 0,    //
      2, 5;
  return s;
}

TEST(Signature, PerFrameMeansOfAbsAndValue) {
  StatusOr<Signature> sig = signature(example_sources());
  ASSERT_TRUE(sig.ok()) << sig.status().message();
  EXPECT_EQ(sig->frames, 3);
  EXPECT_DOUBLE_EQ(sig->energy(0), 2.0);
  EXPECT_DOUBLE_EQ(sig->energy(1), 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(sig->amplitude(0), 2.0);
  EXPECT_DOUBLE_EQ(sig->amplitude(1), 1.0);
}

TEST(Signature, PooledCountsEveryFrameOnce) {
  Eigen::MatrixXd a(1, 1), b(3, 1);
  a << 4;
  b << -1, -1, -2;
  StatusOr<Signature> sig = pooled_signature({a, b});
  ASSERT_TRUE(sig.ok());
  EXPECT_EQ(sig->frames, 4);
  EXPECT_DOUBLE_EQ(sig->energy(0), 8.0 / 4.0);
  EXPECT_DOUBLE_EQ(sig->amplitude(0), 0.0);
}

TEST(Signature, EmptyAndNonFiniteAreErrors) {
  StatusOr<Signature> empty = signature(Eigen::MatrixXd(0, 3));
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.status().message(), "empty sources (0 frames x 3 components)");
  Eigen::MatrixXd s = example_sources();
  s(2, 1) = std::numeric_limits<double>::quiet_NaN();
  StatusOr<Signature> bad = signature(s);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "non-finite source value at frame 2, component 1");
  StatusOr<Signature> pooled = pooled_signature({example_sources(), s});
  ASSERT_FALSE(pooled.ok());
  EXPECT_EQ(pooled.status().message(),
            "utterance 1: non-finite source value at frame 2, component 1");
}

TEST(Weights, RatioOfEnergies) {
  Signature n{Eigen::Vector2d(2.0, 4.0), Eigen::Vector2d(-1.0, 1.0), 10};
  Signature e{Eigen::Vector2d(3.0, 1.0), Eigen::Vector2d(1.0, 0.5), 10};
  StatusOr<Eigen::VectorXd> w = energy_weights(n, e);
  ASSERT_TRUE(w.ok());
  EXPECT_DOUBLE_EQ((*w)(0), 1.5);
  EXPECT_DOUBLE_EQ((*w)(1), 0.25);
  const std::vector<bool> flips = sign_flips(n, e);
  EXPECT_EQ(flips, (std::vector<bool>{true, false}));
}

TEST(Weights, ZeroNeutralEnergyNamesTheComponent) {
  Signature n{Eigen::Vector3d(2.0, 0.0, 1.0), Eigen::Vector3d::Zero(), 812};
  Signature e{Eigen::Vector3d(1.0, 1.0, 1.0), Eigen::Vector3d::Zero(), 812};
  StatusOr<Eigen::VectorXd> w = energy_weights(n, e);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), ErrorCode::kNumerical);
  EXPECT_EQ(w.status().message(),
            "component 1 has zero neutral energy (mean |s| = 0.000000 over 812 frames): the "
            "energy weight e_e/e_n is undefined");
}

TEST(PaperTransform, BothBranchesOfEquation8) {
  // Component 0 keeps its sign: u = w s. Component 1 flips around its utterance mean (mu = 1):
  // u = -w (s - mu) + mu.
  const Eigen::MatrixXd u = paper_transform(example_sources(), Eigen::Vector2d(2.0, 0.5), {false, true});
  Eigen::MatrixXd expected(3, 2);
  expected << 2, 2.5,  //
      6, 1.5,          //
      4, -1;
  EXPECT_TRUE(u.isApprox(expected, 1e-15)) << u;
  // The flip branch keeps the component's mean where it was.
  EXPECT_DOUBLE_EQ(u.col(1).mean(), example_sources().col(1).mean());
}

}  // namespace
}  // namespace exvis::expression
