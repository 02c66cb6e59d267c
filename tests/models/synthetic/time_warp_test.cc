// The known time warp of expressive takes: endpoints, monotonicity, rate bounds, inverse.
#include "models/synthetic/time_warp.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace exvis::synthetic {
namespace {

using ::testing::StartsWith;

TEST(TimeWarpTest, IdentityMapsTimeToItself) {
  const TimeWarp warp = TimeWarp::identity(2.5);
  for (double t : {0.0, 0.3, 1.7, 2.5}) {
    EXPECT_EQ(warp.neutral_time(t), t);
    EXPECT_NEAR(warp.expressive_time(t), t, 1e-12);
    EXPECT_EQ(warp.rate(t), 1.0);
  }
  EXPECT_EQ(warp.tempo(), 1.0);
}

TEST(TimeWarpTest, WarpIsSmoothMonotoneAndWithinItsRateBounds) {
  for (double tempo : {0.85, 1.0, 1.12}) {
    StatusOr<TimeWarp> warp = TimeWarp::make(2.4, tempo, 0.1, 0.7, 2.9);
    ASSERT_TRUE(warp.ok()) << warp.status().to_string();
    EXPECT_NEAR(warp->expressive_duration(), 2.4 / tempo, 1e-12);
    EXPECT_EQ(warp->neutral_time(0.0), 0.0);
    EXPECT_NEAR(warp->neutral_time(warp->expressive_duration()), 2.4, 1e-12);
    EXPECT_NEAR(warp->min_rate(), tempo * 0.9, 1e-12);
    EXPECT_NEAR(warp->max_rate(), tempo * 1.1, 1e-12);
    const double step = 1e-4;
    double lowest = 1e9, highest = 0.0;
    for (double t = 0.0; t + step <= warp->expressive_duration(); t += step) {
      const double slope = (warp->neutral_time(t + step) - warp->neutral_time(t)) / step;
      EXPECT_NEAR(slope, warp->rate(t + 0.5 * step), 1e-5) << "rate is the derivative";
      lowest = std::min(lowest, slope);
      highest = std::max(highest, slope);
    }
    EXPECT_GE(lowest, warp->min_rate() - 1e-6);
    EXPECT_LE(highest, warp->max_rate() + 1e-6);
    EXPECT_GT(highest - lowest, 0.05 * tempo) << "non-uniform: it speeds up and slows down";
  }
}

TEST(TimeWarpTest, InverseUndoesTheWarp) {
  StatusOr<TimeWarp> warp = TimeWarp::make(3.1, 0.9, 0.2, 4.0, 1.0);
  ASSERT_TRUE(warp.ok());
  for (int i = 0; i <= 100; ++i) {
    const double u = 3.1 * i / 100.0;
    EXPECT_NEAR(warp->neutral_time(warp->expressive_time(u)), u, 1e-11);
  }
  // Outside the take the warp holds its ends.
  EXPECT_EQ(warp->neutral_time(-1.0), 0.0);
  EXPECT_NEAR(warp->neutral_time(100.0), 3.1, 1e-12);
}

TEST(TimeWarpTest, RefusesWarpsThatCannotBeMonotone) {
  EXPECT_THAT(TimeWarp::make(0.0, 1.0, 0.1, 0, 0).status().message(),
              StartsWith("time warp: neutral duration"));
  EXPECT_THAT(TimeWarp::make(2.0, -1.0, 0.1, 0, 0).status().message(),
              StartsWith("time warp: tempo must be"));
  EXPECT_EQ(TimeWarp::make(2.0, 1.0, 1.0, 0, 0).status().message(),
            "time warp: nonuniformity must be in [0, 1) to keep the warp monotone, got 1.000000");
  EXPECT_THAT(TimeWarp::make(2.0, 1.0, 0.1, INFINITY, 0).status().message(),
              StartsWith("time warp: phases"));
}

}  // namespace
}  // namespace exvis::synthetic
