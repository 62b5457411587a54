#include "burrow/planning/baselines.hpp"

#include <gtest/gtest.h>

#include "burrow/core/error.hpp"
#include "burrow/planning/planner_factory.hpp"
#include "test_scenes.hpp"

namespace burrow {
namespace {

std::vector<Vec3f> wallAt(double y, double x0 = -1.0, double x1 = 4.0) {
  std::vector<Vec3f> pts;
  for (double x = x0; x <= x1; x += 0.05) {
    for (double z = 0.0; z <= 1.0; z += 0.1) {
      pts.emplace_back(x, y, z);
    }
  }
  return pts;
}

PlanResult run(Planner& planner, const std::vector<Vec3f>& pts, const Goal& goal = Goal::wallFollowing()) {
  PointKdTree tree;
  tree.build(pts);
  PlanningInput in;
  in.obstacles = &tree;
  in.state = test::stateAt(0.0, 0.0, 0.0, 0.0);
  in.state.position.z() = 0.0;
  in.goal = goal;
  PlanResult out;
  planner.plan(in, out);
  return out;
}

TEST(WallFollower, SteersTowardsTheOffsetLine) {
  WallFollowerPlanner wf;
  // Wall on the left, 1 m away: too far from the 30 cm line -> turn left (positive yaw rate).
  auto far = run(wf, wallAt(1.0));
  EXPECT_EQ(far.status, PlannerStatus::Running);
  EXPECT_GT(far.target.yaw_rate, 0.0);
  EXPECT_EQ(far.target.xy_control, ControlMode::Velocity);
  EXPECT_GT(far.target.velocity.x(), 0.0);
  // 15 cm away: too close -> turn right.
  auto close = run(wf, wallAt(0.15));
  EXPECT_LT(close.target.yaw_rate, 0.0);
  // At the offset: straight.
  auto on = run(wf, wallAt(0.30));
  EXPECT_NEAR(on.target.yaw_rate, 0.0, 0.05);
  // Wall on the right, far: turn right.
  auto right = run(wf, wallAt(-1.0));
  EXPECT_LT(right.target.yaw_rate, 0.0);
}

TEST(WallFollower, NoWallDrivesStraightAndIsDeterministic) {
  WallFollowerPlanner wf;
  auto r = run(wf, {});
  EXPECT_EQ(r.status, PlannerStatus::Running);
  EXPECT_EQ(r.target.yaw_rate, 0.0);
  EXPECT_FALSE(r.reason.empty());
  auto a = run(wf, wallAt(0.7));
  auto b = run(wf, wallAt(0.7));
  EXPECT_EQ(a.target.yaw_rate, b.target.yaw_rate);
}

TEST(PotentialField, RepelledFromTheNearWall) {
  PotentialFieldPlanner apf;
  auto r = run(apf, wallAt(0.4));
  ASSERT_EQ(r.status, PlannerStatus::Running);
  EXPECT_LT(r.target.yaw_rate, 0.0);  // the wall on the left pushes to the right
  auto free = run(apf, {});
  EXPECT_NEAR(free.target.yaw_rate, 0.0, 1e-9);
  EXPECT_GT(free.target.velocity.x(), 0.0);
}

TEST(PotentialField, LocalMinimumIsStuck) {
  PotentialFieldParams p;
  p.repulsion_gain = 0.2;
  PotentialFieldPlanner apf(p);
  // A wall straight ahead, perpendicular to the goal direction, balances the attraction.
  std::vector<Vec3f> wall;
  for (double y = -2.0; y <= 2.0; y += 0.02) {
    wall.emplace_back(0.5, y, 0.0);
  }
  // Scan a range of distances; somewhere the forces cancel.
  bool stuck = false;
  for (double x = 0.2; x < 1.2 && !stuck; x += 0.01) {
    for (auto& q : wall) {
      q.x() = static_cast<float>(x);
    }
    stuck = run(apf, wall).status == PlannerStatus::Stuck;
  }
  EXPECT_TRUE(stuck);
}

TEST(PlannerFactory, MakesEveryKindAndRejectsUnknown) {
  PlannerConfig c;
  for (const auto& name : plannerNames()) {
    c.kind = name;
    auto p = makePlanner(c);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->name(), name);
  }
  c.kind = "teleport";
  EXPECT_THROW(makePlanner(c), ConfigError);
  c.kind = "wall_follower";
  c.wall_follower.forward_speed_mps = 0.0;
  EXPECT_THROW(makePlanner(c), ConfigError);
}

}  // namespace
}  // namespace burrow
