#include "burrow/mobility/vertical_state_machine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "burrow/core/error.hpp"

namespace burrow {
namespace {

VerticalParams params() {
  VerticalParams p;
  p.min_ground_clearance_m = 0.5;
  p.max_height_m = 2.5;
  p.ceiling_margin_m = 0.5;
  p.nominal_height_m = 1.0;
  p.vertical_speed_mps = 0.3;
  p.height_tolerance_m = 0.05;
  return p;
}

TEST(HeightTarget, MiddleOfThePassage) {
  const ZReference z = heightTarget({1.0, 1.0}, params());  // ground at -1, ceiling at +1
  EXPECT_EQ(z.frame, ZFrame::Ground);
  EXPECT_DOUBLE_EQ(z.value_m, 1.0);
  EXPECT_EQ(z.control, ControlMode::Position);
  EXPECT_DOUBLE_EQ(heightTarget({0.6, 2.0}, params()).value_m, 1.3);
}

TEST(HeightTarget, BoundedByMaxHeightMinClearanceAndCeiling) {
  EXPECT_DOUBLE_EQ(heightTarget({1.0, 5.0}, params()).value_m, 2.5);  // middle 3.0 > max
  VerticalParams p = params();
  p.ceiling_margin_m = 0.8;
  p.min_ground_clearance_m = 0.2;
  // Passage 1.4 m: middle 0.7, but only 1.4 - 0.8 = 0.6 is allowed below the ceiling.
  EXPECT_DOUBLE_EQ(heightTarget({0.3, 1.1}, p).value_m, 0.6);
  // Too low for both bounds: the middle.
  EXPECT_DOUBLE_EQ(heightTarget({0.3, 0.3}, params()).value_m, 0.3);
}

TEST(HeightTarget, OneOrNoClearance) {
  const ZReference bottom_only = heightTarget({0.8, std::nullopt}, params());
  EXPECT_EQ(bottom_only.frame, ZFrame::Ground);
  EXPECT_DOUBLE_EQ(bottom_only.value_m, 1.0);  // nominal
  EXPECT_DOUBLE_EQ(heightTarget({0.8, std::nullopt}, params(), 3.0).value_m, 2.5);
  EXPECT_DOUBLE_EQ(heightTarget({0.8, std::nullopt}, params(), 0.1).value_m, 0.5);
  const ZReference top_only = heightTarget({std::nullopt, 2.0}, params());
  EXPECT_EQ(top_only.frame, ZFrame::Body);
  EXPECT_DOUBLE_EQ(top_only.value_m, 0.0);
  const ZReference low_ceiling = heightTarget({std::nullopt, 0.2}, params());
  EXPECT_EQ(low_ceiling.frame, ZFrame::Ceiling);
  EXPECT_DOUBLE_EQ(low_ceiling.value_m, 0.5);
  EXPECT_EQ(heightTarget({}, params()).frame, ZFrame::Body);
}

TEST(HeightTarget, PropertyWithinBoundsAndMiddleWhenFree) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.05, 4.0);
  const VerticalParams p = params();
  for (int i = 0; i < 2000; ++i) {
    const double b = u(rng);
    const double t = u(rng);
    const double h = heightTarget({b, t}, p).value_m;
    const double upper = std::min(p.max_height_m, b + t - p.ceiling_margin_m);
    const double middle = 0.5 * (b + t);
    if (upper >= p.min_ground_clearance_m) {
      EXPECT_GE(h, p.min_ground_clearance_m - 1e-12);
      EXPECT_LE(h, upper + 1e-12);
      if (middle >= p.min_ground_clearance_m && middle <= upper) {
        EXPECT_DOUBLE_EQ(h, middle);
      }
    } else {
      EXPECT_DOUBLE_EQ(h, middle);
    }
  }
}

TEST(ZInOdometry, EachFrame) {
  const Clearance c{0.4, 1.6};  // ground at z = 0.6, ceiling at z = 2.6
  EXPECT_DOUBLE_EQ(zInOdometry({ZFrame::Ground, 1.0}, 1.0, c), 1.6);
  EXPECT_DOUBLE_EQ(zInOdometry({ZFrame::Ceiling, 0.5}, 1.0, c), 2.1);
  EXPECT_DOUBLE_EQ(zInOdometry({ZFrame::Body, -0.2}, 1.0, c), 0.8);
  EXPECT_DOUBLE_EQ(zInOdometry({ZFrame::Odometry, 7.0}, 1.0, c), 7.0);
  EXPECT_DOUBLE_EQ(zInOdometry({ZFrame::Ground, 1.0}, 1.0, {}), 1.0);  // unknown: hold
}

TEST(VerticalParams, ValidateNamesFieldAndValue) {
  VerticalParams p = params();
  p.vertical_speed_mps = -2.0;
  try {
    p.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("vertical.vertical_speed_mps"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos);
  }
  p = params();
  p.nominal_height_m = 3.0;
  EXPECT_THROW(p.validate(), ConfigError);
  p = params();
  p.max_height_m = 0.4;
  EXPECT_THROW(VerticalStateMachine{p}, ConfigError);
}

// 1D corridor: ground at z = 0, ceiling at `ceiling`; the planner finds a free primitive only
// while the height is inside [free_lo, free_hi] (a gap in a vertical sine wave).
struct Corridor {
  double ceiling{4.0};
  double free_lo{-1.0};
  double free_hi{-1.0};
  double z{1.5};
  bool stuck_before_start{true};

  [[nodiscard]] Clearance clearance() const { return {z, ceiling - z}; }
  [[nodiscard]] PlannerStatus status() const {
    return z >= free_lo && z <= free_hi ? PlannerStatus::Running : PlannerStatus::Stuck;
  }
  void apply(const ZReference& ref, double dt) {
    const double target = zInOdometry(ref, z, clearance());
    if (ref.control == ControlMode::Velocity) {
      const double next = z + ref.velocity_mps * dt;
      z = ref.velocity_mps < 0.0 ? std::max(next, target) : std::min(next, target);
    } else {
      z += std::clamp(target - z, -0.3 * dt, 0.3 * dt);
    }
  }
};

TEST(VerticalStateMachine, DescendsThenClimbsThenResumesWhenAPrimitiveFrees) {
  VerticalStateMachine vsm(params());
  Corridor corridor;
  corridor.free_lo = 2.0;
  corridor.free_hi = 2.2;
  std::vector<VerticalState> visited;
  double min_z = corridor.z;
  const double dt = 0.05;
  for (int i = 0; i < 2000; ++i) {
    const VerticalCommand cmd = vsm.update(corridor.status(), corridor.clearance(), corridor.z);
    if (visited.empty() || visited.back() != cmd.state) {
      visited.push_back(cmd.state);
    }
    if (cmd.state == VerticalState::Forward && visited.size() > 1) {
      break;
    }
    EXPECT_FALSE(cmd.exhausted);
    EXPECT_TRUE(cmd.height_known);
    corridor.apply(cmd.z, dt);
    min_z = std::min(min_z, corridor.z);
  }
  const std::vector<VerticalState> expected{VerticalState::Descending, VerticalState::Climbing,
                                            VerticalState::Forward};
  EXPECT_EQ(visited, expected);
  EXPECT_NEAR(min_z, 0.5, 0.06);  // reached the minimum ground clearance
  EXPECT_GE(corridor.z, 2.0);     // resumed at the free height
  EXPECT_LE(corridor.z, 2.2);
  EXPECT_EQ(vsm.state(), VerticalState::Forward);
}

TEST(VerticalStateMachine, ResumesDuringTheDescent) {
  VerticalStateMachine vsm(params());
  Corridor corridor;
  corridor.free_lo = 0.9;
  corridor.free_hi = 1.0;
  VerticalCommand cmd;
  for (int i = 0; i < 400 && !(cmd.state == VerticalState::Forward && i > 0); ++i) {
    cmd = vsm.update(corridor.status(), corridor.clearance(), corridor.z);
    if (i > 0 && cmd.state == VerticalState::Forward) {
      break;
    }
    EXPECT_NE(cmd.state, VerticalState::Climbing);
    corridor.apply(cmd.z, 0.05);
  }
  EXPECT_EQ(cmd.state, VerticalState::Forward);
  EXPECT_GE(corridor.z, 0.9 - 1e-9);
  // With both clearances known, Forward holds the middle of the passage again.
  EXPECT_EQ(cmd.z.frame, ZFrame::Ground);
  EXPECT_DOUBLE_EQ(cmd.z.value_m, std::min(2.5, 0.5 * corridor.ceiling));
}

class ClimbLimitTest : public ::testing::TestWithParam<double> {};

TEST_P(ClimbLimitTest, ClimbsToMaxHeightOrCeilingLimitThenReportsExhausted) {
  const double ceiling = GetParam();
  const VerticalParams p = params();
  VerticalStateMachine vsm(p);
  Corridor corridor;
  corridor.ceiling = ceiling;
  corridor.z = 1.0;
  VerticalCommand cmd;
  double max_z = corridor.z;
  for (int i = 0; i < 4000; ++i) {
    cmd = vsm.update(PlannerStatus::Stuck, corridor.clearance(), corridor.z);
    if (cmd.exhausted) {
      break;
    }
    corridor.apply(cmd.z, 0.05);
    max_z = std::max(max_z, corridor.z);
    EXPECT_LE(corridor.z, ceiling - p.ceiling_margin_m + 1e-9);
  }
  ASSERT_TRUE(cmd.exhausted);
  EXPECT_EQ(cmd.state, VerticalState::Climbing);
  const double limit = std::min(p.max_height_m, ceiling - p.ceiling_margin_m);
  EXPECT_NEAR(max_z, limit, p.height_tolerance_m + 1e-9);
  EXPECT_EQ(cmd.z.control, ControlMode::Position);
  EXPECT_NEAR(cmd.z.value_m, limit, 1e-9);
  // A free primitive ends the search at once.
  EXPECT_EQ(vsm.update(PlannerStatus::Running, corridor.clearance(), corridor.z).state,
            VerticalState::Forward);
}

INSTANTIATE_TEST_SUITE_P(Ceilings, ClimbLimitTest, ::testing::Values(2.4, 3.0, 6.0));

TEST(VerticalStateMachine, WaitingChangesNothing) {
  VerticalStateMachine vsm(params());
  EXPECT_EQ(vsm.update(PlannerStatus::Waiting, {1.0, 1.0}, 1.0).state, VerticalState::Forward);
  EXPECT_EQ(vsm.update(PlannerStatus::Stuck, {1.0, 1.0}, 1.0).state, VerticalState::Descending);
  EXPECT_EQ(vsm.update(PlannerStatus::Waiting, {1.0, 1.0}, 1.0).state, VerticalState::Descending);
}

TEST(VerticalStateMachine, BottomDropoutUsesTheLastGroundEstimate) {
  VerticalStateMachine vsm(params());
  vsm.update(PlannerStatus::Running, {1.2, std::nullopt}, 3.2);  // ground at z = 2.0
  VerticalCommand cmd = vsm.update(PlannerStatus::Stuck, {std::nullopt, std::nullopt}, 3.1);
  EXPECT_EQ(cmd.state, VerticalState::Descending);
  EXPECT_TRUE(cmd.height_known);
  EXPECT_EQ(cmd.z.frame, ZFrame::Odometry);
  EXPECT_DOUBLE_EQ(cmd.z.value_m, 2.5);  // ground 2.0 + min clearance 0.5
  // Forward with the bottom gone holds the nominal height over the estimate.
  cmd = vsm.update(PlannerStatus::Running, {std::nullopt, std::nullopt}, 3.0);
  EXPECT_EQ(cmd.state, VerticalState::Forward);
  EXPECT_EQ(cmd.z.frame, ZFrame::Odometry);
  EXPECT_DOUBLE_EQ(cmd.z.value_m, 3.0);  // resumed at height 1.0 over the ground at 2.0
}

TEST(VerticalStateMachine, WithoutAGroundReferenceOnlyTheCeilingBoundsTheClimb) {
  VerticalStateMachine vsm(params());
  VerticalCommand cmd = vsm.update(PlannerStatus::Stuck, {std::nullopt, 2.0}, 1.0);
  EXPECT_EQ(cmd.state, VerticalState::Climbing);
  EXPECT_FALSE(cmd.height_known);
  EXPECT_EQ(cmd.z.frame, ZFrame::Ceiling);
  EXPECT_GT(cmd.z.velocity_mps, 0.0);
  cmd = vsm.update(PlannerStatus::Stuck, {std::nullopt, 0.52}, 2.5);
  EXPECT_TRUE(cmd.exhausted);
  vsm.reset();
  cmd = vsm.update(PlannerStatus::Stuck, {}, 1.0);
  EXPECT_TRUE(cmd.exhausted);
  EXPECT_EQ(cmd.z.frame, ZFrame::Body);
}

TEST(VerticalState, Names) {
  EXPECT_EQ(toString(VerticalState::Forward), "forward");
  EXPECT_EQ(toString(VerticalState::Descending), "descending");
  EXPECT_EQ(toString(VerticalState::Climbing), "climbing");
}

}  // namespace
}  // namespace burrow
