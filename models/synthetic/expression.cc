// Expression profiles and intensity envelopes (expression.h).
#include "models/synthetic/expression.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace exvis::synthetic {
namespace {

// 6 x^5 - 15 x^4 + 10 x^3 on [0, 1]: zero first and second derivatives at both ends.
double smootherstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);
}

bool in_range(double value, double lo, double hi) { return value >= lo && value <= hi; }

}  // namespace

std::string_view expression_name(Expression expression) {
  switch (expression) {
    case Expression::kNeutral:
      return "neutral";
    case Expression::kHappy:
      return "happy";
    case Expression::kSad:
      return "sad";
    case Expression::kAngry:
      return "angry";
  }
  return "neutral";
}

StatusOr<Expression> parse_expression(std::string_view name) {
  for (Expression e :
       {Expression::kNeutral, Expression::kHappy, Expression::kSad, Expression::kAngry}) {
    if (name == expression_name(e)) return e;
  }
  return invalid_input("unknown expression '" + std::string(name) +
                       "'; expected one of neutral, happy, sad, angry");
}

std::array<double, kNumExpressionParams> expression_profile(Expression expression) {
  // corner raise, corner stretch, lip press, cheek raise, brow inner raise, brow lower,
  // brow squeeze, lid narrow, jaw gain. Sizes as in posed expressions of adult faces: a broad
  // smile lifts the corners about 5 mm and widens the mouth about 10 mm.
  switch (expression) {
    case Expression::kNeutral:
      return {0, 0, 0, 0, 0, 0, 0, 0, 0};
    case Expression::kHappy:
      return {5.0, 5.0, 0.0, 4.0, 0.5, 0.0, 0.0, 1.8, 0.12};
    case Expression::kSad:
      return {-3.5, -0.5, 0.2, 0.0, 5.0, 0.8, 1.0, 1.2, -0.3};
    case Expression::kAngry:
      return {-1.0, -1.5, 1.0, 0.0, 0.0, 5.0, 3.0, 2.2, -0.2};
  }
  return {};
}

Status check_track(const ExpressionTrack& track) {
  const auto bad = [](const char* field, double value, const char* range) {
    return invalid_input("expression track: " + std::string(field) + " = " + std::to_string(value) +
                         ", expected " + range);
  };
  if (!in_range(track.peak, 0.0, 2.0)) return bad("peak", track.peak, "a value in [0, 2]");
  if (!in_range(track.onset, 0.0, 1e6)) return bad("onset", track.onset, "seconds >= 0");
  if (!in_range(track.offset, 0.0, 1e6)) return bad("offset", track.offset, "seconds >= 0");
  if (!in_range(track.end_level, 0.0, 1.0))
    return bad("end_level", track.end_level, "a value in [0, 1]");
  if (!in_range(track.fluctuation, 0.0, 0.5)) {
    return bad("fluctuation", track.fluctuation, "a value in [0, 0.5]");
  }
  if (!in_range(track.fluctuation_hz, 0.0, 100.0)) {
    return bad("fluctuation_hz", track.fluctuation_hz, "a frequency in [0, 100] Hz");
  }
  if (!std::isfinite(track.phase)) return bad("phase", track.phase, "a finite angle");
  return ok_status();
}

double intensity_at(const ExpressionTrack& track, double t, double duration) {
  if (track.expression == Expression::kNeutral) return 0.0;
  const double rise = track.onset > 0.0 ? smootherstep(t / track.onset) : 1.0;
  // With offset 0 the fall is a step at the very end.
  const double falling = track.offset > 0.0
                             ? smootherstep((t - (duration - track.offset)) / track.offset)
                             : (t >= duration ? 1.0 : 0.0);
  const double fall = 1.0 - (1.0 - track.end_level) * falling;
  const double w = 2.0 * std::numbers::pi * track.fluctuation_hz * t;
  const double wobble =
      0.6 * std::sin(w + track.phase) + 0.4 * std::sin(1.7 * w + 2.0 * track.phase);
  return std::max(0.0, track.peak * rise * fall * (1.0 + track.fluctuation * wobble * rise));
}

Eigen::MatrixXd expression_parameters(const ExpressionTrack& track,
                                      const Eigen::Ref<const Eigen::VectorXd>& times,
                                      double duration, Eigen::VectorXd* intensity) {
  const std::array<double, kNumExpressionParams> profile = expression_profile(track.expression);
  Eigen::MatrixXd out(times.size(), kNumExpressionParams);
  if (intensity != nullptr) intensity->resize(times.size());
  for (Eigen::Index row = 0; row < times.size(); ++row) {
    const double level = intensity_at(track, times[row], duration);
    for (int q = 0; q < kNumExpressionParams; ++q) out(row, q) = level * profile[q];
    if (intensity != nullptr) (*intensity)[row] = level;
  }
  return out;
}

}  // namespace exvis::synthetic
