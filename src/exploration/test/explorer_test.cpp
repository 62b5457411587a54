#include "burrow/exploration/explorer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "burrow/core/error.hpp"
#include "scan_helpers.hpp"

namespace burrow::exploration {
namespace {

using testing::boxScan;

// A straight tunnel, 4 m wide and 2.8 m high, closed at both ends: x in [-2, length].
struct Tunnel {
  Vec3 lo{-2.0, -2.0, 0.0};
  Vec3 hi{24.0, 2.0, 2.8};
};

ExplorerParams params() {
  ExplorerParams p;
  p.map.max_range_m = 8.0;
  p.replan_period_s = 0.0;
  return p;
}

ExplorerInput at(double t, const Vec3& p, double energy_j) {
  ExplorerInput in;
  in.time_s = t;
  in.position_odom = p;
  in.energy_left_j = energy_j;
  return in;
}

const Vec3 kBase(0.0, 0.0, 0.5);

TEST(Explorer, FirstDecisionGoesDownTheTunnel) {
  Explorer e(kBase, params());
  const Tunnel tunnel;
  e.insertScan(boxScan(kBase, tunnel.lo, tunnel.hi), kBase);
  const MissionOutput out = e.step(at(0.0, kBase, 300000.0));
  ASSERT_EQ(out.state, MissionState::TransitionToFrontier) << toString(e.lastReplan().status);
  ASSERT_TRUE(out.goal_odom);
  EXPECT_GT(out.goal_odom->x(), 4.0);  // ahead, near the end of the beams
  EXPECT_EQ(out.mode, MobilityMode::Ground);
  EXPECT_TRUE(e.lastReplan().home_known);
}

TEST(Explorer, BadInputAtTheBase) {
  const Tunnel tunnel;
  {
    const Vec3 in_wall(0.0, 2.2, 1.0);  // behind the wall's face at y = 2
    Explorer e(in_wall, params());
    e.insertScan(boxScan(kBase, tunnel.lo, tunnel.hi), kBase);
    EXPECT_FALSE(e.baseFree());
    EXPECT_EQ(e.step(at(0.0, kBase, 300000.0)).outcome, MissionOutcome::BaseNotFree);
  }
  {
    Explorer e(kBase, params());
    e.insertScan(boxScan(kBase, tunnel.lo, tunnel.hi), kBase);
    EXPECT_TRUE(e.baseFree());
    EXPECT_EQ(e.step(at(0.0, kBase, 1000.0)).outcome, MissionOutcome::BatteryTooSmall);
  }
  {
    Explorer e(kBase, params());  // no scan yet: the base is not known to be free
    EXPECT_FALSE(e.baseFree());
    EXPECT_EQ(e.step(at(0.0, kBase, 300000.0)).outcome, MissionOutcome::BaseNotFree);
  }
  {
    // A small closed room seen whole: nothing to explore.
    Explorer e(kBase, params());
    const Vec3 lo(-1.6, -1.6, 0.0);
    const Vec3 hi(1.6, 1.6, 2.0);
    for (const Vec3& o : {kBase, Vec3(0.8, 0.8, 1.2), Vec3(-0.8, -0.8, 1.2), Vec3(0.8, -0.8, 1.2),
                          Vec3(-0.8, 0.8, 1.2)}) {
      e.insertScan(boxScan(o, lo, hi, 0, 360, 180), o);
    }
    MissionOutput out = e.step(at(0.0, kBase, 300000.0));
    ASSERT_EQ(out.state, MissionState::Land)
        << toString(e.lastReplan().status) << " " << e.lastReplan().frontier_cells;
    ExplorerInput in = at(1.0, kBase, 300000.0);
    in.landed = true;
    EXPECT_EQ(e.step(in).outcome, MissionOutcome::NoReachableFrontier);
  }
}

// A kinematic stand-in for the mobility layer: moves 0.5 m per step towards the goal (or along
// the push direction), scans, drains the battery at the energy model's power.
std::string logText(const std::vector<MissionTransition>& log) {
  std::string out;
  for (const auto& t : log) {
    out += std::to_string(t.time_s) + " s " + std::string(toString(t.from)) + " -> " +
           std::string(toString(t.to)) + ": " + t.reason + "\n";
  }
  return out;
}

struct RunResult {
  MissionOutcome outcome{MissionOutcome::Running};
  double min_energy_j{0.0};
  double max_x{0.0};
  bool used_trail{false};
  std::vector<MissionTransition> log;
};

// How the stand-in moves: `mode` reported (and drained) at `speed_mps`.
struct Motion {
  MobilityMode mode{MobilityMode::Ground};
  double speed_mps{1.0};
};

// The returns of a scan whose end point lies in a patch of the wall at y = 2 (x 8-10 m, z up to
// 0.8 m) are dropped: the patch is never observed (a gap between the rings at a wall's foot).
std::vector<Vec3f> blindPatch(std::vector<Vec3f> scan) {
  std::erase_if(scan, [](const Vec3f& q) {
    return q.y() > 1.95F && q.x() > 8.0F && q.x() < 10.0F && q.z() < 0.8F;
  });
  return scan;
}

RunResult explore(double battery_j, bool lose_localisation, MissionCommand late_command,
                  const ExplorerParams& xp = params(), const Motion& motion = {},
                  bool blind = false) {
  Explorer e(kBase, xp);
  const Tunnel tunnel;
  Battery battery({.capacity_j = battery_j}, {});
  Vec3 p = kBase;
  RunResult run;
  for (int k = 0; k < 400; ++k) {
    const double t = 0.5 * k;
    const auto scan = boxScan(p, tunnel.lo, tunnel.hi, 0, 120, 60);
    e.insertScan(blind ? blindPatch(scan) : scan, p);
    ExplorerInput in = at(t, p, battery.remainingJ());
    in.mode = motion.mode;
    in.localisation_ok = !(lose_localisation && k >= 20);
    in.command = k >= 30 ? late_command : MissionCommand::Continue;
    in.landed = e.mission().state() == MissionState::Land;
    const MissionOutput out = e.step(in);
    if (out.state == MissionState::Finished) {
      break;
    }
    if (out.state == MissionState::ReturnToBase && !e.map().trusted()) {
      run.used_trail = true;
    }
    Vec3 target = p;
    if (out.goal_odom) {
      target = *out.goal_odom;
    } else if (out.state == MissionState::PushFrontier) {
      target = p + out.push_direction;
    }
    Vec3 d = target - p;
    d.z() = 0.0;  // rolling
    const double step = std::min(0.5 * motion.speed_mps, d.norm());
    if (step > 1e-9) {
      p += d.normalized() * step;
    }
    battery.drain(motion.mode, motion.speed_mps, 0.0, 0.5);
    if (battery.empty()) {
      break;
    }
    run.max_x = std::max(run.max_x, p.x());
  }
  run.outcome = battery.empty() ? MissionOutcome::BatteryEmpty : e.mission().outcome();
  run.min_energy_j = battery.remainingJ();
  run.log = e.mission().transitions();
  return run;
}

TEST(Explorer, ExploresTheTunnelAndComesBack) {
  const RunResult run = explore(300000.0, false, MissionCommand::Continue);
  EXPECT_EQ(run.outcome, MissionOutcome::Returned) << logText(run.log);
  EXPECT_GT(run.max_x, 14.0);  // reached far enough to see the closed end
  bool explored = false;
  for (const auto& t : run.log) {
    explored = explored || t.reason.find("explored") != std::string::npos;
  }
  EXPECT_TRUE(explored);
}

TEST(Explorer, ReturnsForTheBatteryWithItsReserveLeft) {
  ExplorerParams p = params();
  // Enough for about 30 m rolled and the reserve.
  const double rate = energyRates(p.mission.ret, p.energy).ground_j_per_m;
  const double battery = p.mission.ret.reserve_j + 30.0 * rate;
  const RunResult run = explore(battery, false, MissionCommand::Continue);
  EXPECT_EQ(run.outcome, MissionOutcome::Returned) << logText(run.log);
  EXPECT_GT(run.min_energy_j, 0.5 * p.mission.ret.reserve_j);
  bool energy = false;
  for (const auto& t : run.log) {
    energy = energy || t.reason.find("energy") != std::string::npos;
  }
  EXPECT_TRUE(energy);
}

TEST(Explorer, AfterALocalisationLossTheTrailLeadsHome) {
  const RunResult run = explore(300000.0, true, MissionCommand::ReturnHome);
  EXPECT_TRUE(run.used_trail);
  EXPECT_EQ(run.outcome, MissionOutcome::Returned) << logText(run.log);
}

// Issue 19: the hybrid mission flew where the exploration map's path home rolls, and the return
// budget, costed on the map path's roll / fly mix, ran the battery empty on the way home. Here the
// mobility layer flies the whole way along the tunnel floor (the map path home rolls) with a small
// reserve: costed on the map path's mix, the return comes too late.
TEST(Explorer, TheWayHomeIsCostedAtTheMixTheVehicleFlew) {
  ExplorerParams p = params();
  p.mission.ret.reserve_j = 2000.0;
  const Motion flying{MobilityMode::Aerial, 1.0};
  p.realised_rates = false;
  const RunResult nominal = explore(14000.0, false, MissionCommand::Continue, p, flying);
  EXPECT_EQ(nominal.outcome, MissionOutcome::BatteryEmpty) << logText(nominal.log);
  p.realised_rates = true;
  const RunResult realised = explore(14000.0, false, MissionCommand::Continue, p, flying);
  EXPECT_EQ(realised.outcome, MissionOutcome::Returned) << logText(realised.log);
  EXPECT_GT(realised.min_energy_j, 0.5 * p.mission.ret.reserve_j);
}

// Flying at half the cruise speed draws about twice the nominal energy per metre (hover power):
// the realised rate, not the nominal one, costs the way home.
TEST(Explorer, TheWayHomeIsCostedAtTheRealisedEnergyPerMetre) {
  ExplorerParams p = params();
  p.mission.ret.reserve_j = 2000.0;
  const Motion slow{MobilityMode::Aerial, 0.5};
  p.realised_rates = false;
  const RunResult nominal = explore(14000.0, false, MissionCommand::Continue, p, slow);
  EXPECT_EQ(nominal.outcome, MissionOutcome::BatteryEmpty) << logText(nominal.log);
  p.realised_rates = true;
  const RunResult realised = explore(14000.0, false, MissionCommand::Continue, p, slow);
  EXPECT_EQ(realised.outcome, MissionOutcome::Returned) << logText(realised.log);
  EXPECT_GT(realised.min_energy_j, 0.5 * p.mission.ret.reserve_j);
}

// A patch of wall never observed (its returns are lost) is a frontier the vehicle cannot resolve
// by going there: it keeps the mission busy. Once the patch was in view from a few poses it is no
// frontier, and the vehicle comes home with the tunnel explored.
TEST(Explorer, AFrontierTheSensorCannotResolveDoesNotKeepItOut) {
  ExplorerParams p = params();
  p.views.enabled = false;
  const RunResult kept = explore(300000.0, false, MissionCommand::Continue, p, {}, true);
  EXPECT_NE(kept.outcome, MissionOutcome::Returned) << logText(kept.log);
  p.views.enabled = true;
  const RunResult dropped = explore(300000.0, false, MissionCommand::Continue, p, {}, true);
  EXPECT_EQ(dropped.outcome, MissionOutcome::Returned) << logText(dropped.log);
  EXPECT_GT(dropped.max_x, 14.0);
}

TEST(Explorer, Validation) {
  ExplorerParams p;
  p.trail_spacing_m = 0.0;
  EXPECT_THROW(Explorer(kBase, p), ConfigError);
  p = ExplorerParams{};
  p.realised_rate_min_m = 0.0;
  EXPECT_THROW(Explorer(kBase, p), ConfigError);
  p = ExplorerParams{};
  p.views.views_to_exclude = 0;
  EXPECT_THROW(Explorer(kBase, p), ConfigError);
}

}  // namespace
}  // namespace burrow::exploration
