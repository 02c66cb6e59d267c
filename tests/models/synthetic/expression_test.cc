// Expression names, profiles and intensity envelopes of the synthetic face.
#include "models/synthetic/expression.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace exvis::synthetic {
namespace {

using ::testing::HasSubstr;

TEST(ExpressionTest, NamesRoundTripAndUnknownNamesListTheKnownOnes) {
  for (Expression e :
       {Expression::kNeutral, Expression::kHappy, Expression::kSad, Expression::kAngry}) {
    StatusOr<Expression> parsed = parse_expression(expression_name(e));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, e);
  }
  StatusOr<Expression> bad = parse_expression("joyful");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(),
            "unknown expression 'joyful'; expected one of neutral, happy, sad, angry");
}

TEST(ExpressionTest, ProfilesSayWhatEachExpressionDoes) {
  const auto neutral = expression_profile(Expression::kNeutral);
  for (double v : neutral) EXPECT_EQ(v, 0.0);
  const auto happy = expression_profile(Expression::kHappy);
  EXPECT_GT(happy[kCornerRaise], 0.0);
  EXPECT_GT(happy[kCornerStretch], 0.0);
  EXPECT_GT(happy[kCheekRaise], 0.0);
  EXPECT_GT(happy[kLidNarrow], 0.0);
  const auto sad = expression_profile(Expression::kSad);
  EXPECT_LT(sad[kCornerRaise], 0.0);
  EXPECT_GT(sad[kBrowInnerRaise], 0.0);
  EXPECT_LT(sad[kJawGain], 0.0);
  const auto angry = expression_profile(Expression::kAngry);
  EXPECT_GT(angry[kBrowLower], 0.0);
  EXPECT_GT(angry[kBrowSqueeze], 0.0);
  EXPECT_GT(angry[kLipPress], 0.5);
  EXPECT_GT(angry[kLidNarrow], 0.0);
  EXPECT_LT(angry[kCornerStretch], 0.0);
}

TEST(ExpressionTest, IntensityRisesSustainsWithAWobbleAndFalls) {
  ExpressionTrack track;
  track.expression = Expression::kHappy;
  track.peak = 0.9;
  track.onset = 0.4;
  track.offset = 0.3;
  track.end_level = 0.5;
  track.fluctuation = 0.12;
  track.fluctuation_hz = 0.6;
  track.phase = 1.0;
  const double duration = 3.0;
  EXPECT_EQ(intensity_at(track, 0.0, duration), 0.0);
  // At the end: the end level of the peak, up to the wobble.
  EXPECT_NEAR(intensity_at(track, duration, duration), 0.9 * 0.5, 0.9 * 0.5 * 0.12 + 1e-9);
  double lo = 1e9, hi = -1e9, previous = 0.0, largest_step = 0.0;
  for (int ms = 0; ms <= 3000; ++ms) {
    const double v = intensity_at(track, ms / 1000.0, duration);
    if (ms >= 400 && ms <= 2700) lo = std::min(lo, v), hi = std::max(hi, v);
    if (ms > 0) largest_step = std::max(largest_step, std::abs(v - previous));
    previous = v;
  }
  // Sustain: within the wobble around the peak, and it does move (slowly).
  EXPECT_GE(lo, 0.9 * (1.0 - 0.12) - 1e-9);
  EXPECT_LE(hi, 0.9 * (1.0 + 0.12) + 1e-9);
  EXPECT_GT(hi - lo, 0.05);
  // Smooth: no step over 1 ms larger than the onset's steepest slope allows (1.875 / onset).
  EXPECT_LT(largest_step, 0.9 * 1.13 * 1.875 / 0.4 / 1000.0 + 1e-3);
  // Neutral shows nothing.
  track.expression = Expression::kNeutral;
  EXPECT_EQ(intensity_at(track, 1.5, duration), 0.0);
}

TEST(ExpressionTest, ParametersAreTheProfileScaledByTheIntensity) {
  ExpressionTrack track;
  track.expression = Expression::kAngry;
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(31, 0.0, 1.5);
  Eigen::VectorXd intensity;
  const Eigen::MatrixXd x = expression_parameters(track, times, 1.5, &intensity);
  ASSERT_EQ(x.rows(), 31);
  ASSERT_EQ(x.cols(), kNumExpressionParams);
  ASSERT_EQ(intensity.size(), 31);
  const auto profile = expression_profile(Expression::kAngry);
  for (int t = 0; t < 31; ++t) {
    EXPECT_DOUBLE_EQ(intensity[t], intensity_at(track, times[t], 1.5));
    for (int q = 0; q < kNumExpressionParams; ++q)
      EXPECT_DOUBLE_EQ(x(t, q), intensity[t] * profile[q]);
  }
}

TEST(ExpressionTest, TrackFieldsOutOfRangeAreNamed) {
  EXPECT_TRUE(check_track({}).ok());
  ExpressionTrack track;
  track.peak = -1.0;
  EXPECT_EQ(check_track(track).message(),
            "expression track: peak = -1.000000, expected a value in [0, 2]");
  track = {};
  track.fluctuation = 0.7;
  EXPECT_THAT(check_track(track).message(),
              HasSubstr("fluctuation = 0.700000, expected a value in [0, 0.5]"));
  track = {};
  track.onset = std::nan("");
  EXPECT_THAT(check_track(track).message(), HasSubstr("onset"));
  track = {};
  track.end_level = 2.0;
  EXPECT_THAT(check_track(track).message(), HasSubstr("end_level"));
}

}  // namespace
}  // namespace exvis::synthetic
