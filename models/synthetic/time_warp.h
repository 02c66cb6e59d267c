// The known time warp between an expressive take and its neutral twin: a smooth, strictly
// monotone map from expressive time t to neutral time u, with a global tempo and a slow
// non-uniform part, so DTW has a real (and checkable) warp to recover.
//
//   u(t) = D_n phi(t / D_e),   D_e = D_n / tempo,
//   phi(tau) = tau + a1 (sin(2 pi tau + p1) - sin p1) / (2 pi) + a2 (sin(4 pi tau + p2) - sin p2) /
//   (4 pi)
// with a1 = 0.65 a, a2 = 0.35 a. phi(0) = 0, phi(1) = 1, and the local rate
//   du/dt = tempo (1 + a1 cos(2 pi tau + p1) + a2 cos(4 pi tau + p2))
// stays within tempo (1 -/+ a): a > 0 speeds up and slows down within the take.
// tempo > 1: the expressive take is faster (shorter) than the neutral one.
#pragma once

#include "base/status.h"

namespace exvis::synthetic {

class TimeWarp {
 public:
  // u = t on [0, duration].
  static TimeWarp identity(double duration);
  // neutral_duration > 0, tempo > 0, nonuniformity a in [0, 1) (monotone), phases in radians.
  static StatusOr<TimeWarp> make(double neutral_duration, double tempo, double nonuniformity,
                                 double phase1, double phase2);

  double neutral_duration() const { return neutral_duration_; }        // s
  double expressive_duration() const { return expressive_duration_; }  // s
  double tempo() const { return neutral_duration_ / expressive_duration_; }
  // Bounds of the local rate du/dt over the take: tempo (1 - a) and tempo (1 + a).
  double min_rate() const { return tempo() * (1.0 - a1_ - a2_); }
  double max_rate() const { return tempo() * (1.0 + a1_ + a2_); }

  double neutral_time(double expressive_time) const;  // u(t), s; clamped to the take
  double expressive_time(double neutral_time) const;  // t(u), the inverse, to 1e-12 s
  double rate(double expressive_time) const;          // du/dt

 private:
  double phi(double tau) const;
  double phi_derivative(double tau) const;

  double neutral_duration_ = 0.0;
  double expressive_duration_ = 0.0;
  double a1_ = 0.0, a2_ = 0.0, p1_ = 0.0, p2_ = 0.0;
};

}  // namespace exvis::synthetic
