// Tests of the morph-target basis that sink.gltf fits: exact to the tolerance, and minimal.
#include "modules/sink/morph_basis.h"

#include <gtest/gtest.h>

#include <random>

namespace exvis::sink {
namespace {

// T frames of n points: mean + sum_k c_k(t) d_k with `rank` random directions of decreasing
// size, plus uniform noise of +-noise.
Frames low_rank_frames(int frames, int points, int rank, double noise, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  Eigen::RowVectorXf mean(3 * points);
  for (int v = 0; v < 3 * points; ++v) mean(v) = 100.0f * uniform(rng);
  Frames x = mean.replicate(frames, 1);
  for (int k = 0; k < rank; ++k) {
    Eigen::RowVectorXf direction(3 * points);
    for (int v = 0; v < 3 * points; ++v) direction(v) = normal(rng) / static_cast<float>(k + 1);
    for (int t = 0; t < frames; ++t) {
      x.row(t) += std::sin(0.3f * static_cast<float>((k + 1) * t) + static_cast<float>(k)) *
                  direction;
    }
  }
  for (int t = 0; t < frames; ++t) {
    for (int v = 0; v < 3 * points; ++v) x(t, v) += static_cast<float>(noise) * uniform(rng);
  }
  return x;
}

double max_error(const MorphBasis& basis, const Frames& frames) {
  const Frames approximation =
      (basis.coefficients.cast<float>() * basis.components).rowwise() + basis.mean.transpose();
  return (approximation - frames).cwiseAbs().maxCoeff();
}

TEST(MorphBasis, LowRankFramesNeedExactlyTheirRank) {
  const Frames x = low_rank_frames(40, 30, 3, 0.0);
  StatusOr<MorphBasis> basis = fit_morph_basis(x, 1e-4);
  ASSERT_TRUE(basis.ok()) << basis.status().message();
  EXPECT_EQ(basis->components.rows(), 3);
  EXPECT_EQ(basis->coefficients.rows(), 40);
  EXPECT_EQ(basis->coefficients.cols(), 3);
  EXPECT_LE(basis->max_error, 1e-4 * basis->extent);
  // The reported error is the real one (an independent reconstruction).
  EXPECT_NEAR(max_error(*basis, x), basis->max_error, 1e-4);
  // The extent: the largest side of the bounding box of every point.
  double extent = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    float lo = x(0, axis), hi = x(0, axis);
    for (int t = 0; t < x.rows(); ++t) {
      for (int v = axis; v < x.cols(); v += 3) {
        lo = std::min(lo, x(t, v));
        hi = std::max(hi, x(t, v));
      }
    }
    extent = std::max(extent, static_cast<double>(hi - lo));
  }
  EXPECT_NEAR(basis->extent, extent, 1e-4);
}

TEST(MorphBasis, NoisyFramesKeepTheFewestComponentsWithinTheTolerance) {
  const Frames x = low_rank_frames(60, 20, 4, 0.05);
  const double tolerance = 1e-4;
  StatusOr<MorphBasis> basis = fit_morph_basis(x, tolerance);
  ASSERT_TRUE(basis.ok()) << basis.status().message();
  const double limit = tolerance * basis->extent;
  const Eigen::Index k = basis->components.rows();
  EXPECT_GT(k, 4);   // the noise (+-0.05) is above the limit (1e-4 x an extent of about 200)
  EXPECT_LE(k, 59);  // at most T - 1 directions carry variance
  EXPECT_LE(max_error(*basis, x), limit * 1.01);
  // One component fewer would not do.
  MorphBasis fewer = *basis;
  fewer.components = basis->components.topRows(k - 1);
  fewer.coefficients = basis->coefficients.leftCols(k - 1);
  EXPECT_GT(max_error(fewer, x), limit);
  // Components are orthonormal (rows of P^T).
  const Eigen::MatrixXd gram =
      (basis->components * basis->components.transpose()).cast<double>();
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(MorphBasis, StillSequencesHaveNoComponents) {
  Frames one = low_rank_frames(1, 10, 0, 0.0);
  StatusOr<MorphBasis> basis = fit_morph_basis(one, 1e-4);
  ASSERT_TRUE(basis.ok()) << basis.status().message();
  EXPECT_EQ(basis->components.rows(), 0);
  EXPECT_EQ(basis->coefficients.rows(), 1);
  EXPECT_EQ(basis->coefficients.cols(), 0);
  EXPECT_TRUE(basis->mean.isApprox(one.row(0).transpose()));

  const Frames still = one.replicate(5, 1);
  basis = fit_morph_basis(still, 1e-4);
  ASSERT_TRUE(basis.ok()) << basis.status().message();
  EXPECT_EQ(basis->components.rows(), 0);
  EXPECT_EQ(basis->max_error, 0.0);
}

TEST(MorphBasis, BadInputIsAnErrorNamingIt) {
  Frames x = low_rank_frames(5, 4, 2, 0.0);
  x(3, 7) = std::numeric_limits<float>::quiet_NaN();
  StatusOr<MorphBasis> basis = fit_morph_basis(x, 1e-4);
  ASSERT_FALSE(basis.ok());
  EXPECT_EQ(basis.status().message(), "morph basis: frame 3 has values that are not finite");
  basis = fit_morph_basis(Frames(0, 12), 1e-4);
  ASSERT_FALSE(basis.ok());
  EXPECT_EQ(basis.status().message(),
            "morph basis: expected T x 3n frames with T >= 1, got 0 x 12");
}

}  // namespace
}  // namespace exvis::sink
