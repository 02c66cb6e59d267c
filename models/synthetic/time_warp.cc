// The smooth monotone time warp of expressive takes and its inverse (time_warp.h).
#include "models/synthetic/time_warp.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace exvis::synthetic {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

TimeWarp TimeWarp::identity(double duration) {
  TimeWarp warp;
  warp.neutral_duration_ = duration;
  warp.expressive_duration_ = duration;
  return warp;
}

StatusOr<TimeWarp> TimeWarp::make(double neutral_duration, double tempo, double nonuniformity,
                                  double phase1, double phase2) {
  if (!(neutral_duration > 0.0) || !std::isfinite(neutral_duration)) {
    return invalid_input("time warp: neutral duration must be positive and finite, got " +
                         std::to_string(neutral_duration) + " s");
  }
  if (!(tempo > 0.0) || !std::isfinite(tempo)) {
    return invalid_input("time warp: tempo must be positive and finite, got " +
                         std::to_string(tempo));
  }
  if (!(nonuniformity >= 0.0 && nonuniformity < 1.0)) {
    return invalid_input(
        "time warp: nonuniformity must be in [0, 1) to keep the warp monotone, got " +
        std::to_string(nonuniformity));
  }
  if (!std::isfinite(phase1) || !std::isfinite(phase2)) {
    return invalid_input("time warp: phases must be finite");
  }
  TimeWarp warp;
  warp.neutral_duration_ = neutral_duration;
  warp.expressive_duration_ = neutral_duration / tempo;
  warp.a1_ = 0.65 * nonuniformity;
  warp.a2_ = 0.35 * nonuniformity;
  warp.p1_ = phase1;
  warp.p2_ = phase2;
  return warp;
}

double TimeWarp::phi(double tau) const {
  return tau + a1_ * (std::sin(kTwoPi * tau + p1_) - std::sin(p1_)) / kTwoPi +
         a2_ * (std::sin(2.0 * kTwoPi * tau + p2_) - std::sin(p2_)) / (2.0 * kTwoPi);
}

double TimeWarp::phi_derivative(double tau) const {
  return 1.0 + a1_ * std::cos(kTwoPi * tau + p1_) + a2_ * std::cos(2.0 * kTwoPi * tau + p2_);
}

double TimeWarp::neutral_time(double expressive_time) const {
  // A uniform warp is a plain scaling; exact, so the identity maps frame times to themselves.
  if (a1_ == 0.0 && a2_ == 0.0)
    return std::clamp(expressive_time * tempo(), 0.0, neutral_duration_);
  const double tau = std::clamp(expressive_time / expressive_duration_, 0.0, 1.0);
  return std::clamp(neutral_duration_ * phi(tau), 0.0, neutral_duration_);
}

double TimeWarp::rate(double expressive_time) const {
  const double tau = std::clamp(expressive_time / expressive_duration_, 0.0, 1.0);
  return tempo() * phi_derivative(tau);
}

double TimeWarp::expressive_time(double neutral_time) const {
  if (a1_ == 0.0 && a2_ == 0.0)
    return std::clamp(neutral_time / tempo(), 0.0, expressive_duration_);
  const double target = std::clamp(neutral_time / neutral_duration_, 0.0, 1.0);
  // phi is strictly increasing with phi' in [1 - a, 1 + a]: Newton steps kept inside a
  // shrinking bracket converge in a handful of iterations.
  double lo = 0.0, hi = 1.0, tau = target;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double f = phi(tau) - target;
    if (f > 0.0)
      hi = tau;
    else
      lo = tau;
    double next = tau - f / phi_derivative(tau);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - tau) * expressive_duration_ < 1e-13) {
      tau = next;
      break;
    }
    tau = next;
  }
  return tau * expressive_duration_;
}

}  // namespace exvis::synthetic
