#include "burrow/exploration/goal_watchdog.hpp"

#include <gtest/gtest.h>

#include <string>

#include "burrow/core/error.hpp"
#include "scan_helpers.hpp"

namespace burrow::exploration {
namespace {

using testing::boxScan;

const Vec3 kBase(0.0, 0.0, 0.5);

// A tunnel (x in [-2, 24], 4 m wide, 2.8 m high) seen once from the base: its far end is a
// frontier the explorer keeps as its goal while the vehicle does not move.
Explorer tunnelExplorer() {
  ExplorerParams p;
  p.map.max_range_m = 8.0;
  p.replan_period_s = 0.0;
  Explorer e(kBase, p);
  e.insertScan(boxScan(kBase, Vec3(-2.0, -2.0, 0.0), Vec3(24.0, 2.0, 2.8)), kBase);
  return e;
}

ExplorerInput at(double t, const Vec3& p) {
  ExplorerInput in;
  in.time_s = t;
  in.position_odom = p;
  in.energy_left_j = 300000.0;
  return in;
}

struct Abandonment {
  double t_s{-1.0};
  Vec3 goal{Vec3::Zero()};
};

/// Steps explorer and watchdog at 10 Hz with the vehicle held at `position` until the first
/// abandonment or `t_end_s`.
Abandonment firstAbandonment(Explorer& e, GoalWatchdog& w, const Vec3& position, double t_end_s) {
  for (int i = 0; i * 0.1 <= t_end_s; ++i) {
    const double t = i * 0.1;
    const MissionOutput out = e.step(at(t, position));
    if (const auto g = w.update(e, out.state, position, t)) {
      return {t, *g};
    }
  }
  return {};
}

TEST(GoalWatchdog, AbandonsAGoalTheVehicleStaysNearAfterTheNearTimeout) {
  Explorer e = tunnelExplorer();
  const MissionOutput first = e.step(at(0.0, kBase));
  ASSERT_EQ(first.state, MissionState::TransitionToFrontier);
  ASSERT_TRUE(e.lastReplan().best);
  const Vec3 goal = e.lastReplan().frontiers[*e.lastReplan().best].cluster.goal_odom;
  // Held within the near radius of the goal.
  const Vec3 near = goal - Vec3(1.0, 0.0, 0.0);
  GoalWatchdogParams p;
  p.near_timeout_s = 3.0;
  GoalWatchdog w(p);
  const Abandonment a = firstAbandonment(e, w, near, 30.0);
  ASSERT_GE(a.t_s, 0.0) << "never abandoned";
  EXPECT_NEAR(a.t_s, 3.0, 0.11);
  EXPECT_LT((a.goal - goal).norm(), 1.0);
  EXPECT_EQ(w.abandoned(), 1U);
  // The explorer replans without it.
  e.step(at(a.t_s + 0.1, near));
  if (e.lastReplan().best) {
    EXPECT_GT((e.lastReplan().frontiers[*e.lastReplan().best].cluster.goal_odom - a.goal).norm(),
              p.abandon_radius_m);
  }
}

TEST(GoalWatchdog, AFarGoalIsAbandonedOnlyAfterThePursueTime) {
  Explorer e = tunnelExplorer();
  GoalWatchdogParams p;
  p.near_radius_m = 0.5;  // the vehicle at the base is never near the far end
  p.near_timeout_s = 2.0;
  p.pursue_factor = 4.0;
  GoalWatchdog w(p);
  const Abandonment a = firstAbandonment(e, w, kBase, 30.0);
  ASSERT_GE(a.t_s, 0.0) << "never abandoned";
  EXPECT_NEAR(a.t_s, 8.0, 0.11);
}

TEST(GoalWatchdog, NothingWhileNotExploring) {
  Explorer e = tunnelExplorer();
  GoalWatchdogParams p;
  p.near_timeout_s = 0.5;
  p.near_radius_m = 100.0;
  GoalWatchdog w(p);
  for (int i = 0; i < 50; ++i) {
    e.step(at(0.1 * i, kBase));
    EXPECT_FALSE(w.update(e, MissionState::ReturnToBase, kBase, 0.1 * i));
  }
  EXPECT_EQ(w.abandoned(), 0U);
}

TEST(GoalWatchdog, BadParametersNameTheField) {
  for (const auto& [field, set] :
       std::vector<std::pair<std::string, void (*)(GoalWatchdogParams&)>>{
           {"near_radius_m", [](GoalWatchdogParams& p) { p.near_radius_m = 0.0; }},
           {"near_timeout_s", [](GoalWatchdogParams& p) { p.near_timeout_s = -1.0; }},
           {"pursue_factor", [](GoalWatchdogParams& p) { p.pursue_factor = 0.5; }},
           {"same_goal_m", [](GoalWatchdogParams& p) { p.same_goal_m = std::nan(""); }},
           {"abandon_radius_m", [](GoalWatchdogParams& p) { p.abandon_radius_m = 0.0; }}}) {
    GoalWatchdogParams p;
    set(p);
    try {
      GoalWatchdog w(p);
      ADD_FAILURE() << field << ": no error";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace burrow::exploration
