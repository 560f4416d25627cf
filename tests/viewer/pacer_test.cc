// The viewer's clock without a window: slow motion, the real-time cap, falling behind.

#include <s4c/viewer/pacer.h>

#include <gtest/gtest.h>

namespace s4c::viewer {
namespace {

TEST(Pacer, SimulatedTimeIsDueAtTheSlowMotionFactor) {
  Pacer p(0.25);
  p.Anchor(10.0, 2.0);
  EXPECT_DOUBLE_EQ(p.Due(2.0), 10.0);
  EXPECT_DOUBLE_EQ(p.Due(2.5), 12.0);  // half a simulated second takes two wall seconds at 1/4
  p.SetSlow(1.0, 12.0, 2.5);
  EXPECT_DOUBLE_EQ(p.Due(3.0), 12.5);  // no jump at the change
}

TEST(Pacer, RealTimeIsTheCapAndOneSixteenthTheFloor) {
  EXPECT_DOUBLE_EQ(Pacer(4.0).slow(), kFastest);
  EXPECT_DOUBLE_EQ(Pacer(0.001).slow(), kSlowest);
  Pacer p(1.0);
  p.SetSlow(p.slow() * 2, 0, 0);
  EXPECT_DOUBLE_EQ(p.slow(), 1.0);
  for (int i = 0; i < 10; ++i) p.SetSlow(p.slow() * 0.5, 0, 0);
  EXPECT_DOUBLE_EQ(p.slow(), 1.0 / 16);
}

TEST(Pacer, ARunThatFallsBehindIsReanchoredAndSaysSo) {
  Pacer p(1.0);
  p.Anchor(0.0, 0.0);
  EXPECT_FALSE(p.CatchUp(0.05, 0.002));  // 48 ms late: within kMaxLag, it catches up
  EXPECT_FALSE(p.Behind(0.05));
  EXPECT_TRUE(p.CatchUp(0.5, 0.1));      // 0.4 s late
  EXPECT_TRUE(p.Behind(0.6));
  EXPECT_DOUBLE_EQ(p.Due(0.1), 0.5);     // the schedule starts again from here, no burst
  EXPECT_FALSE(p.Behind(0.5 + Pacer::kBehindShown + 0.01));
}

TEST(Pacer, TheTimeAFrameTookToDrawIsMadeUpNotCountedAsLag) {
  Pacer p(1.0);
  p.Anchor(0.0, 0.0);
  // A frame took 0.3 s to draw: 0.35 s late is within what the run makes up for.
  EXPECT_FALSE(p.CatchUp(0.352, 0.002, 0.3));
  EXPECT_DOUBLE_EQ(p.Due(0.004), 0.004);  // the schedule stands: the run catches up
  EXPECT_TRUE(p.CatchUp(0.452, 0.002, 0.3));
}

TEST(RateMeter, MeasuresSimulatedOverWallSecondsInItsWindow) {
  RateMeter m(1.0);
  EXPECT_LT(m.Factor(), 0);
  for (int i = 0; i <= 100; ++i) m.Add(0.05 * i, 0.025 * i);  // half speed for 5 s
  EXPECT_NEAR(m.Factor(), 0.5, 1e-12);
  for (int i = 1; i <= 40; ++i) m.Add(5.0 + 0.05 * i, 2.5 + 0.05 * i);  // then 2 s at real time
  EXPECT_NEAR(m.Factor(), 1.0, 1e-12);  // the window holds only the last second
  m.Clear();
  EXPECT_LT(m.Factor(), 0);
}

}  // namespace
}  // namespace s4c::viewer
