#include "burrow/core/state_history.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

namespace burrow {
namespace {

State at(double t, double x, double yaw = 0.0) {
  State s;
  s.stamp = t;
  s.position = Vec3(x, 2 * x, 0);
  s.yaw = yaw;
  return s;
}

TEST(StateHistory, InterpolatesBetweenStates) {
  StateHistory h;
  ASSERT_EQ(h.push(at(1.0, 0.0)), StatePushResult::Accepted);
  ASSERT_EQ(h.push(at(1.1, 1.0)), StatePushResult::Accepted);
  auto s = h.lookup(1.025);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->position.x(), 0.25, 1e-9);
  EXPECT_NEAR(s->position.y(), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(s->stamp, 1.025);
}

TEST(StateHistory, YawInterpolatesAcrossPi) {
  StateHistory h;
  h.push(at(0.0, 0.0, std::numbers::pi - 0.1));
  h.push(at(0.1, 0.0, -std::numbers::pi + 0.1));
  auto s = h.lookup(0.05);
  ASSERT_TRUE(s);
  EXPECT_NEAR(std::abs(s->yaw), std::numbers::pi, 1e-9);
}

TEST(StateHistory, ReportsWhyThereIsNoState) {
  StateHistory h;
  EXPECT_EQ(h.lookup(0.0).error(), StateLookupError::Empty);
  h.push(at(1.0, 0));
  h.push(at(1.1, 1));
  h.push(at(2.0, 2));  // 0.9 s gap > max_gap
  EXPECT_EQ(h.lookup(0.5).error(), StateLookupError::TooOld);
  EXPECT_EQ(h.lookup(1.5).error(), StateLookupError::Gap);
  EXPECT_EQ(h.lookup(3.0).error(), StateLookupError::TooNew);
  EXPECT_EQ(h.lookup(std::numeric_limits<double>::quiet_NaN()).error(), StateLookupError::NonFinite);
  EXPECT_TRUE(h.lookup(2.01).has_value());  // within the extrapolation limit: the newest state
}

TEST(StateHistory, RejectsUnsortedAndNonFiniteStates) {
  StateHistory h;
  EXPECT_EQ(h.push(at(1.0, 0)), StatePushResult::Accepted);
  EXPECT_EQ(h.push(at(0.5, 0)), StatePushResult::OutOfOrder);
  EXPECT_EQ(h.push(at(1.0, 0)), StatePushResult::OutOfOrder);
  State bad = at(2.0, 0);
  bad.velocity.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(h.push(bad), StatePushResult::NonFinite);
  EXPECT_EQ(h.size(), 1U);
}

TEST(StateHistory, DropsOldStatesAndBoundsMemory) {
  StateHistoryParams p;
  p.max_age_s = 1.0;
  p.max_states = 50;
  StateHistory h(p);
  for (int i = 0; i < 1000; ++i) {
    h.push(at(i * 0.01, i));
  }
  EXPECT_LE(h.size(), 50U);
  EXPECT_EQ(h.lookup(0.0).error(), StateLookupError::TooOld);
  EXPECT_TRUE(h.lookup(9.985).has_value());
}

TEST(StateHistory, InvalidParamsThrow) {
  StateHistoryParams p;
  p.max_gap_s = 0.0;
  EXPECT_THROW(StateHistory{p}, std::invalid_argument);
  p = {};
  p.max_age_s = -1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace burrow
