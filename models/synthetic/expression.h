// Facial expressions of the synthetic face: neutral, happy, sad, angry as facial actions, and
// their intensity over time (onset, sustain with slow fluctuation, offset).
//
// Expression parameters, one value each per frame (column order of expression truth):
//   kCornerRaise     lip corners up (+) or down (-), mm
//   kCornerStretch   lip corners apart (+) or together (-), mm each side
//   kLipPress        0..1, lips pressed thin (vermilion rolled in) and the opening narrowed
//   kCheekRaise      cheeks up and forward, mm
//   kBrowInnerRaise  inner brows up, mm
//   kBrowLower       brows down, mm
//   kBrowSqueeze     brows drawn together, mm each side
//   kLidNarrow       eye aperture made smaller, mm (upper lid 65 %, lower lid 35 %)
//   kJawGain         relative change of the speech jaw opening (-0.3 = 30 % smaller)
// These are what the face shows; how they bend the speech movements is in pose.h.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

#include "base/status.h"

namespace exvis::synthetic {

enum class Expression { kNeutral, kHappy, kSad, kAngry };

inline constexpr int kNumExpressionParams = 9;
enum ExpressionParam : int {
  kCornerRaise = 0,
  kCornerStretch = 1,
  kLipPress = 2,
  kCheekRaise = 3,
  kBrowInnerRaise = 4,
  kBrowLower = 5,
  kBrowSqueeze = 6,
  kLidNarrow = 7,
  kJawGain = 8,
};
inline constexpr std::array<std::string_view, kNumExpressionParams> kExpressionParamNames = {
    "corner_raise", "corner_stretch", "lip_press",  "cheek_raise", "brow_inner_raise",
    "brow_lower",   "brow_squeeze",   "lid_narrow", "jaw_gain"};

std::string_view expression_name(Expression expression);  // "happy"
// "happy" -> kHappy; unknown names fail listing the known ones.
StatusOr<Expression> parse_expression(std::string_view name);

// The facial actions of an expression at full intensity (intensity 1).
std::array<double, kNumExpressionParams> expression_profile(Expression expression);

// How strongly an expression shows over an utterance of `duration` seconds:
//   intensity(t) = peak rise(t) fall(t) (1 + fluctuation wobble(t) rise(t)),
// rise = smootherstep from 0 at t = 0 to 1 at t = onset, fall = 1 - (1 - end_level) times a
// smootherstep over the last `offset` seconds, wobble = two slow sinusoids (|wobble| <= 1).
struct ExpressionTrack {
  Expression expression = Expression::kNeutral;
  double peak = 1.0;            // sustained intensity, in [0, 2]
  double onset = 0.4;           // s
  double offset = 0.4;          // s
  double end_level = 0.5;       // share of the peak left at the last frame, in [0, 1]
  double fluctuation = 0.12;    // relative amplitude of the slow wobble, in [0, 0.5]
  double fluctuation_hz = 0.6;  // Hz, of the main wobble (the second runs at 1.7 times it)
  double phase = 0.0;           // rad
};

// ok when every field is in range; the message names the field and its range.
Status check_track(const ExpressionTrack& track);

double intensity_at(const ExpressionTrack& track, double t, double duration);

// Expression parameters at the given times (s): T x kNumExpressionParams, row = time, the
// profile scaled by the intensity. `intensity` (optional) receives the T intensities.
Eigen::MatrixXd expression_parameters(const ExpressionTrack& track,
                                      const Eigen::Ref<const Eigen::VectorXd>& times,
                                      double duration, Eigen::VectorXd* intensity = nullptr);

}  // namespace exvis::synthetic
