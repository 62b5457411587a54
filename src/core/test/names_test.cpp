#include <gtest/gtest.h>

#include "burrow/core/frames.hpp"
#include "burrow/core/modes.hpp"

namespace burrow {
namespace {

TEST(Names, RoundTrip) {
  for (Frame f : {Frame::Sensor, Frame::Body, Frame::GravityAlignedBody, Frame::Odometry}) {
    EXPECT_EQ(parseFrame(toString(f)), f);
  }
  for (ZFrame f : {ZFrame::Odometry, ZFrame::Body, ZFrame::Ground, ZFrame::Ceiling}) {
    EXPECT_EQ(parseZFrame(toString(f)), f);
  }
  for (MobilityMode m : {MobilityMode::Ground, MobilityMode::Aerial}) {
    EXPECT_EQ(parseMobilityMode(toString(m)), m);
  }
  for (ControlMode m : {ControlMode::Position, ControlMode::Velocity}) {
    EXPECT_EQ(parseControlMode(toString(m)), m);
  }
  EXPECT_EQ(toString(PlannerStatus::Stuck), "stuck");
  EXPECT_FALSE(parseMobilityMode("flying").has_value());
  EXPECT_FALSE(parseFrame("").has_value());
}

}  // namespace
}  // namespace burrow
