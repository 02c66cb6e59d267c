// Posing the synthetic face: expression offsets point the right way, expression bends speech
// non-linearly (and closures still close), and bad parameters are refused with clear messages.
#include "models/synthetic/pose.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace exvis::synthetic {
namespace {

using ::testing::HasSubstr;

const FaceModel& face() {
  static const FaceModel model = *make_face({});
  return model;
}

Eigen::VectorXd speech(double jaw, double closure = 0, double rounding = 0, double spreading = 0,
                       double labiodental = 0) {
  Eigen::VectorXd s(kNumSpeechParams);
  s << jaw, closure, rounding, spreading, labiodental;
  return s;
}

Eigen::VectorXd expression(Expression e, double intensity = 1.0) {
  const auto profile = expression_profile(e);
  Eigen::VectorXd x(kNumExpressionParams);
  for (int q = 0; q < kNumExpressionParams; ++q) x[q] = intensity * profile[q];
  return x;
}

// A posed frame as n x 3 positions (double).
Eigen::MatrixXd posed(const Eigen::VectorXd& s, const Eigen::VectorXd& e) {
  StatusOr<Frames> frames = pose(face(), s.transpose(), e.transpose());
  EXPECT_TRUE(frames.ok()) << frames.status().to_string();
  return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(
             frames->data(), face().num_vertices(), 3)
      .cast<double>();
}

double opening(const Eigen::MatrixXd& p) {
  return (p.row(face().key_points.inner_upper_lip_mid) -
          p.row(face().key_points.inner_lower_lip_mid))
      .norm();
}
double mouth_width(const Eigen::MatrixXd& p) {
  return p(face().key_points.lip_corner_left, 0) - p(face().key_points.lip_corner_right, 0);
}
double lid_aperture(const Eigen::MatrixXd& p) {
  return p(face().key_points.upper_eyelid_left, 1) - p(face().key_points.lower_eyelid_left, 1);
}

TEST(PoseTest, NeutralRestParametersGiveTheRestMesh) {
  const Eigen::MatrixXd p = posed(speech(0), expression(Expression::kNeutral));
  const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>> rest(
      face().rest.data(), face().num_vertices(), 3);
  EXPECT_EQ((p - rest.cast<double>()).cwiseAbs().maxCoeff(), 0.0);
}

TEST(PoseTest, HappyRaisesAndWidensTheLipCornersAndRaisesTheCheeks) {
  const KeyPoints& k = face().key_points;
  const Eigen::MatrixXd neutral = posed(speech(0), expression(Expression::kNeutral));
  const Eigen::MatrixXd happy = posed(speech(0), expression(Expression::kHappy));
  for (int corner : {k.lip_corner_left, k.lip_corner_right}) {
    EXPECT_GT(happy(corner, 1) - neutral(corner, 1), 3.0) << "corner up";
    EXPECT_GT(std::abs(happy(corner, 0)) - std::abs(neutral(corner, 0)), 3.0) << "corner out";
  }
  // The cheeks rise (a vertex at the cheek centre moves up by most of the 4 mm).
  int cheek = 0;
  for (int v = 0; v < face().num_vertices(); ++v) {
    if (face().region(Region::kCheeks)[v] > face().region(Region::kCheeks)[cheek]) cheek = v;
  }
  EXPECT_GT(happy(cheek, 1) - neutral(cheek, 1), 3.0);
  EXPECT_LT(lid_aperture(happy), lid_aperture(neutral) - 1.0) << "eyes narrow in a smile";
  EXPECT_NEAR(happy(k.brow_mid_left, 1), neutral(k.brow_mid_left, 1), 1.0);
}

TEST(PoseTest, SadRaisesTheInnerBrowsAndLowersTheCorners) {
  const KeyPoints& k = face().key_points;
  const Eigen::MatrixXd neutral = posed(speech(0), expression(Expression::kNeutral));
  const Eigen::MatrixXd sad = posed(speech(0), expression(Expression::kSad));
  for (int inner : {k.brow_inner_left, k.brow_inner_right})
    EXPECT_GT(sad(inner, 1) - neutral(inner, 1), 2.5);
  // The inner end rises more than the outer one: the oblique sad brow.
  EXPECT_GT(sad(k.brow_inner_left, 1) - neutral(k.brow_inner_left, 1),
            sad(k.brow_outer_left, 1) - neutral(k.brow_outer_left, 1) + 2.0);
  for (int corner : {k.lip_corner_left, k.lip_corner_right})
    EXPECT_LT(sad(corner, 1) - neutral(corner, 1), -2.0);
}

TEST(PoseTest, AngryLowersAndDrawsTogetherTheBrowsAndPressesTheLips) {
  const KeyPoints& k = face().key_points;
  const Eigen::MatrixXd neutral = posed(speech(0), expression(Expression::kNeutral));
  const Eigen::MatrixXd angry = posed(speech(0), expression(Expression::kAngry));
  for (int brow : {k.brow_inner_left, k.brow_inner_right, k.brow_mid_left, k.brow_mid_right}) {
    EXPECT_LT(angry(brow, 1) - neutral(brow, 1), -3.0) << "brow down";
  }
  EXPECT_LT(angry(k.brow_inner_left, 0) - angry(k.brow_inner_right, 0),
            neutral(k.brow_inner_left, 0) - neutral(k.brow_inner_right, 0) - 2.0)
      << "brows drawn together";
  EXPECT_LT(lid_aperture(angry), lid_aperture(neutral) - 1.5);
  // Pressed lips: thinner (outer upper to outer lower lip) and a narrower mouth.
  const auto lip_height = [&](const Eigen::MatrixXd& p) {
    return p(k.outer_upper_lip_mid, 1) - p(k.outer_lower_lip_mid, 1);
  };
  EXPECT_LT(lip_height(angry), lip_height(neutral) - 2.0);
  EXPECT_LT(mouth_width(angry), mouth_width(neutral) - 1.0);
}

TEST(PoseTest, EmotionScalesTheJawOpening) {
  const double neutral = opening(posed(speech(10), expression(Expression::kNeutral)));
  const double happy = opening(posed(speech(10), expression(Expression::kHappy)));
  const double sad = opening(posed(speech(10), expression(Expression::kSad)));
  EXPECT_NEAR(neutral, 10.0 * std::sqrt(1.0625), 1e-3);
  EXPECT_NEAR(happy / neutral, 1.12, 1e-3);  // jaw gain +12 %
  EXPECT_NEAR(sad / neutral, 0.7 * (1.0 - kPressOpeningLoss * 0.2),
              1e-3);  // -30 %, lips pressed 0.2
}

TEST(PoseTest, SmileReducesRoundingButNotClosure) {
  const Eigen::VectorXd happy = expression(Expression::kHappy);
  const Eigen::VectorXd neutral = expression(Expression::kNeutral);
  // Rounding narrows the mouth; with the lips stretched by a smile it narrows it 60 % less.
  const double narrowing =
      mouth_width(posed(speech(3), neutral)) - mouth_width(posed(speech(3, 0, 1), neutral));
  const double narrowing_smiling =
      mouth_width(posed(speech(3), happy)) - mouth_width(posed(speech(3, 0, 1), happy));
  EXPECT_GT(narrowing, 4.0);
  EXPECT_NEAR(narrowing_smiling / narrowing, 1.0 - kSmileRoundingLoss, 0.02);
  // A closure is a closure under any expression...
  for (Expression e :
       {Expression::kNeutral, Expression::kHappy, Expression::kSad, Expression::kAngry}) {
    EXPECT_LT(opening(posed(speech(8, 1.0), expression(e))), 1e-3) << expression_name(e);
  }
  // ...but on the way there the smiling lips lag: at closure 0.9 they are further apart.
  const double closing =
      opening(posed(speech(8, 0.9), neutral)) / opening(posed(speech(8), neutral));
  const double closing_smiling =
      opening(posed(speech(8, 0.9), happy)) / opening(posed(speech(8), happy));
  EXPECT_NEAR(closing, 0.1, 1e-3);
  EXPECT_NEAR(closing_smiling, 1.0 - std::pow(0.9, 1.0 + kSmileClosureDelay), 1e-3);
}

TEST(PoseTest, SpeechAndExpressionDoNotAddUp) {
  // If the face were linear in speech + expression this would be zero everywhere.
  const Eigen::VectorXd s = speech(9, 0, 0.8), none = speech(0);
  const Eigen::VectorXd e = expression(Expression::kHappy),
                        neutral = expression(Expression::kNeutral);
  const Eigen::MatrixXd interaction =
      posed(s, e) - posed(s, neutral) - posed(none, e) + posed(none, neutral);
  EXPECT_GT(std::sqrt(interaction.rowwise().squaredNorm().maxCoeff()), 1.0);
}

TEST(PoseTest, CoefficientsAndFramesAgree) {
  Eigen::MatrixXd s(2, kNumSpeechParams), e(2, kNumExpressionParams);
  s << speech(5, 0.3, 0.2, 0.1, 0).transpose(), speech(2, 0, 0, 0.7, 0.4).transpose();
  e << expression(Expression::kSad, 0.5).transpose(),
      expression(Expression::kAngry, 0.8).transpose();
  StatusOr<Eigen::MatrixXd> c = field_coefficients(face(), s, e);
  StatusOr<Frames> frames = pose(face(), s, e);
  ASSERT_TRUE(c.ok() && frames.ok());
  ASSERT_EQ(c->rows(), 2);
  ASSERT_EQ(c->cols(), kNumFields);
  EXPECT_EQ(frames_from_coefficients(face(), *c), *frames);
  EXPECT_NEAR((*c)(0, kFieldJaw), 5.0 * (1.0 - 0.5 * 0.3), 1e-12);  // jaw gain of sad at 0.5
  EXPECT_NEAR((*c)(1, kFieldUpperLid), 0.65 * 0.8 * 2.2, 1e-12);
  const Eigen::VectorXd open = mouth_opening(face(), *frames);
  EXPECT_EQ(open, point_distance(*frames, face().key_points.inner_upper_lip_mid,
                                 face().key_points.inner_lower_lip_mid));
}

TEST(PoseTest, RefusesWrongShapesAndNonFiniteValues) {
  const Eigen::MatrixXd s = Eigen::MatrixXd::Zero(3, kNumSpeechParams);
  const Eigen::MatrixXd e = Eigen::MatrixXd::Zero(3, kNumExpressionParams);
  StatusOr<Frames> r = pose(face(), Eigen::MatrixXd::Zero(3, 4), e);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "pose: speech parameters have 4 columns, expected 5");
  r = pose(face(), s, Eigen::MatrixXd::Zero(2, kNumExpressionParams));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "pose: 3 frames of speech but 2 of expression parameters");
  Eigen::MatrixXd bad = e;
  bad(1, 2) = std::nan("");
  r = pose(face(), s, bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kNumerical);
  EXPECT_EQ(r.status().message(), "pose: expression parameter 2 is not finite at frame 1");
}

}  // namespace
}  // namespace exvis::synthetic
