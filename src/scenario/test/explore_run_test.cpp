// Exploration runs (goal `explore`, issue 19) on short seeded tunnel networks: the explorer drives
// the vehicle out, sees the network's centre line and comes back to the base.

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "burrow/core/error.hpp"
#include "burrow/scenario/runner.hpp"

namespace burrow::scenario {
namespace {

ScenarioEnvironment network(std::uint64_t seed, ExploreStrategy strategy) {
  ScenarioEnvironment e;
  e.name = "net" + std::to_string(seed) + "_" + std::string(toString(strategy));
  e.origin = "explore_run_test";
  e.source.kind = EnvironmentSource::Kind::Generator;
  sim::TunnelNetworkParams p;
  p.length_m = 40.0;
  p.shaft_probability = 0.0;  // one level: every piece rolls
  p.seed = seed;
  e.source.generator = p;
  e.timeout_s = 240.0;
  e.stuck_time_s = 30.0;
  ExploreSetup x;
  x.strategy = strategy;
  x.battery.capacity_j = 60000.0;
  e.explore = x;
  e.lidar.azimuth_steps = 900;
  return e;
}

RunResult runGround(const ScenarioEnvironment& env) {
  Suite s;
  s.name = "explore_run_test";
  s.seed = 5;
  s.environments = {env};
  s.environments[0].modes = {RunMode::Ground};
  s.sim.record_replay = false;
  const auto runs = prepareRuns(s);
  EXPECT_EQ(runs.size(), 1U);
  return runOne(runs.at(0), s.sim);
}

// The targets on a sample: 0 collisions, back at the base, >= 90 % of the centre line seen.
// Three networks, all three must meet them (3/3: with a true rate p the chance of passing is p^3,
// so passing says p > 0.46 at 90 % confidence; the suite measures the rate, docs/evaluation.md).
TEST(ExploreRun, ShortNetworksAreExploredAndTheVehicleReturns) {
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    const RunResult r = runGround(network(seed, ExploreStrategy::FrontierScore));
    ASSERT_TRUE(r.exploration.has_value()) << r.id;
    const ExplorationResult& x = *r.exploration;
    EXPECT_NE(r.status, Status::Collided) << r.id << ": " << r.reason;
    EXPECT_EQ(r.status, Status::Successful) << r.id << ": " << r.reason;
    EXPECT_TRUE(x.returned) << r.id << ": " << x.outcome;
    EXPECT_EQ(x.outcome, "returned");
    EXPECT_GT(x.centreline_m, 39.0);
    EXPECT_NEAR(x.reachable_centreline_m, x.centreline_m, 1e-6);  // one level
    EXPECT_GE(x.seen_share, 0.9) << r.id;
    EXPECT_GT(x.known_volume_m3, 100.0);
    EXPECT_GT(x.energy_left_j, 0.0);
    EXPECT_NEAR(x.energy_left_j, x.capacity_j - r.energy_j, 1e-6);
    // The volume curve never falls and ends at the final known volume.
    ASSERT_GE(x.volume_over_time.size(), 2U);
    for (std::size_t i = 1; i < x.volume_over_time.size(); ++i) {
      EXPECT_GE(x.volume_over_time[i].second, x.volume_over_time[i - 1].second);
      EXPECT_GE(x.volume_over_time[i].first, x.volume_over_time[i - 1].first);
    }
    EXPECT_DOUBLE_EQ(x.volume_over_time.back().second, x.known_volume_m3);
  }
}

TEST(ExploreRun, BatteryTooSmallEndsAtTheBase) {
  ScenarioEnvironment e = network(1, ExploreStrategy::FrontierScore);
  e.explore->battery.capacity_j = 15000.0;  // below the 20 kJ reserve
  const RunResult r = runGround(e);
  ASSERT_TRUE(r.exploration.has_value());
  EXPECT_EQ(r.exploration->outcome, "battery too small") << r.reason;
  EXPECT_EQ(r.status, Status::Stuck);
  EXPECT_LT(r.distance_m, 0.5);
}

// A mission time limit below what the network needs: the run is commanded home in time, and says
// why (issue 19: a run the timeout would end out in the network comes home instead).
TEST(ExploreRun, ATimeLimitBringsTheVehicleHomeInTime) {
  ScenarioEnvironment e = network(2, ExploreStrategy::FrontierScore);
  e.explore->time_limit_s = 45.0;
  const RunResult r = runGround(e);
  ASSERT_TRUE(r.exploration.has_value());
  EXPECT_EQ(r.exploration->outcome, "returned") << r.reason;
  EXPECT_EQ(r.exploration->return_reason, "time limit") << r.reason;
  EXPECT_LT(r.sim_time_s, 60.0);
  EXPECT_NE(r.status, Status::Collided);
}

TEST(ExploreRun, BadSetupIsAConfigError) {
  ScenarioEnvironment e = network(1, ExploreStrategy::NearestFrontier);
  e.explore->waypoint_lookahead_m = 0.0;
  Suite s;
  s.environments = {e};
  EXPECT_THROW((void)prepareRuns(s), ConfigError);
  e.explore->waypoint_lookahead_m = 3.0;
  e.explore->time_limit_s = -1.0;
  s.environments = {e};
  EXPECT_THROW((void)prepareRuns(s), ConfigError);
  e.explore->time_limit_s.reset();
  e.explore->base = Vec3(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0);
  s.environments = {e};
  EXPECT_THROW((void)prepareRuns(s), ConfigError);
}

TEST(ExploreRun, StrategiesParseAndPrint) {
  for (const auto st : {ExploreStrategy::FrontierScore, ExploreStrategy::NearestFrontier,
                        ExploreStrategy::WallFollowing}) {
    EXPECT_EQ(parseExploreStrategy(toString(st)), st);
  }
  EXPECT_FALSE(parseExploreStrategy("greedy").has_value());
}

}  // namespace
}  // namespace burrow::scenario
