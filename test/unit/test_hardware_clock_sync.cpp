// Controller clock -> host clock: jitter removed, drift followed, reboots and wraps handled.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cotton_rover/hardware/clock_sync.h"

using cotton_rover::hardware::ClockSync;

TEST(ClockSync, JitterDoesNotReachTheStamps) {
  ClockSync sync;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> delay(0.002, 0.040);  // serial + scheduling
  const double host0 = 1000.0;
  double worst = 0.0;
  for (int i = 0; i < 400; ++i) {
    const uint32_t ms = 5000 + 50 * i;  // 20 Hz statuses
    const double sampled = host0 + ms * 1e-3;
    const double stamp = sync.toHost(ms, sampled + delay(rng));
    if (i > 40) worst = std::max(worst, std::fabs(stamp - sampled));
  }
  // After a couple of seconds the stamp is within the smallest delay seen (>= 2 ms) plus a bit.
  EXPECT_LT(worst, 0.005);
  // Consecutive stamps are exactly 50 ms apart once the minimum has settled.
  const double a = sync.toHost(5000 + 50 * 400, host0 + 5.0 + 50 * 400e-3 + 0.03);
  const double b = sync.toHost(5000 + 50 * 401, host0 + 5.0 + 50 * 401e-3 + 0.01);
  EXPECT_NEAR(b - a, 0.050, 1e-9);
}

TEST(ClockSync, RebootRestartsAndWrapIsContinuous) {
  ClockSync sync;
  EXPECT_NEAR(sync.toHost(10000, 100.0), 100.0, 1e-12);
  EXPECT_NEAR(sync.toHost(10050, 100.06), 100.05, 1e-9);
  // Reboot: the controller clock starts again near 0.
  EXPECT_NEAR(sync.toHost(20, 101.0), 101.0, 1e-12);
  EXPECT_NEAR(sync.toHost(70, 101.08), 101.05, 1e-9);
  // 32-bit wrap of millis() is not a reboot.
  ClockSync wrap;
  wrap.toHost(0xFFFFFFF0u, 50.0);
  EXPECT_NEAR(wrap.toHost(0x00000020u, 50.1), 50.048, 1e-6);
}

TEST(ClockSync, NeverStampsInTheFuture) {
  ClockSync sync;
  sync.toHost(1000, 10.0);
  // A frame that seems to arrive "early" (the controller clock runs fast) is stamped at receipt.
  EXPECT_LE(sync.toHost(1100, 10.05), 10.05);
}
