// The thrust rating from hover logs with a known rating: the simulated manual flight (the
// thesis's test flight) at several ratings, with and without noise and a v_z column; the
// confidence interval covers the truth; logs without hover are errors that say why.
#include "burrow/sysid/thrust_rating.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "burrow/core/error.hpp"
#include "burrow/sysid/hover_flight.hpp"

namespace burrow::sysid {
namespace {

class ThrustRatingRecovery : public ::testing::TestWithParam<double> {};

TEST_P(ThrustRatingRecovery, NoiselessFlightGivesTheModelsRating) {
  HoverFlightOptions o;
  o.vehicle.thrust_rating = GetParam();
  o.altitude_noise_m = 0.0;
  o.stick_noise = 0.0;
  const auto e = estimateThrustRating(simulateHoverFlight(o));
  ASSERT_TRUE(e.has_value()) << e.error();
  EXPECT_NEAR(e->thrust_rating, GetParam(), 2e-3);
  EXPECT_GE(e->segments.size(), 2U);  // the two hovers
  EXPECT_GT(e->hover_time_s, 10.0);
}

TEST_P(ThrustRatingRecovery, NoisyFlightIsWithinItsConfidenceInterval) {
  HoverFlightOptions o;
  o.vehicle.thrust_rating = GetParam();
  o.altitude_noise_m = 0.01;
  o.stick_noise = 0.006;
  const auto e = estimateThrustRating(simulateHoverFlight(o));
  ASSERT_TRUE(e.has_value()) << e.error();
  EXPECT_NEAR(e->thrust_rating, GetParam(), 0.01);
  EXPECT_LE(e->ci95_low, GetParam());
  EXPECT_GE(e->ci95_high, GetParam());
  EXPECT_GT(e->standard_error, 0.0);
  EXPECT_LT(e->standard_error, 0.005);
  EXPECT_GT(e->command_std_dev, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Ratings, ThrustRatingRecovery, ::testing::Values(0.45, 0.63, 0.8),
                         [](const auto& param_info) {
                           return "tr" + std::to_string(static_cast<int>(100 * param_info.param));
                         });

TEST(ThrustRating, CoverageOverSeedsIsNearNinetyFivePercent) {
  int covered = 0;
  constexpr int kSeeds = 40;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    HoverFlightOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.stick_noise = 0.006;
    const auto e = estimateThrustRating(simulateHoverFlight(o));
    ASSERT_TRUE(e.has_value()) << e.error();
    covered += e->ci95_low <= 0.63 && 0.63 <= e->ci95_high ? 1 : 0;
  }
  // 95 % nominal; blocks of 0.5 s are not fully independent, so allow down to 80 %.
  EXPECT_GE(covered, 32) << covered << " of " << kSeeds;
}

TEST(ThrustRating, UsesTheLoggedVerticalVelocity) {
  HoverFlightOptions o;
  o.log_vertical_velocity = true;
  const HoverLog log = simulateHoverFlight(o);
  ASSERT_TRUE(log.has_vertical_velocity);
  const auto e = estimateThrustRating(log);
  ASSERT_TRUE(e.has_value()) << e.error();
  EXPECT_NEAR(e->thrust_rating, 0.63, 0.01);
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    EXPECT_EQ(e->vertical_velocity_mps[i], log.samples[i].vertical_velocity_mps);
  }
}

TEST(ThrustRating, CorrectsForASteadyVerticalAcceleration) {
  // A synthetic segment accelerating at a = 0.02 m/s^2 from rest: u = TR (1 + a / g).
  HoverLog log;
  log.source = "ramp";
  log.has_vertical_velocity = true;
  const double tr = 0.6;
  const double a = 0.02;
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.02 * i;
    log.samples.push_back({t, tr * (1.0 + a / 9.81), 1.0 + 0.5 * a * t * t, a * t});
  }
  ThrustRatingOptions o;
  o.min_height_m = 0.0;  // the log never sits on the ground
  const auto e = estimateThrustRating(log, o);
  ASSERT_TRUE(e.has_value()) << e.error();
  EXPECT_NEAR(e->thrust_rating, tr, 1e-6);
  EXPECT_NEAR(e->segments.at(0).mean_acceleration_mps2, a, 1e-9);
}

TEST(ThrustRating, IgnoresTheVehicleSittingOnTheGround) {
  HoverLog log;
  log.source = "ground";
  for (int i = 0; i <= 500; ++i) {
    // On the floor (altitude 0) at a low command for 5 s, never airborne.
    log.samples.push_back({0.01 * i, 0.3, 0.0});
  }
  const auto e = estimateThrustRating(log);
  ASSERT_FALSE(e.has_value());
  EXPECT_NE(e.error().find("ground: no hover segment"), std::string::npos) << e.error();
}

TEST(ThrustRating, TooShortLogsAndClimbsWithoutHoverAreErrors) {
  HoverLog short_log;
  short_log.source = "short.csv";
  for (int i = 0; i < 5; ++i) {
    short_log.samples.push_back({0.1 * i, 0.6, 1.0});
  }
  auto e = estimateThrustRating(short_log);
  ASSERT_FALSE(e.has_value());
  EXPECT_NE(e.error().find("short.csv: too short"), std::string::npos) << e.error();

  HoverLog climb;
  climb.source = "climb.csv";
  for (int i = 0; i <= 500; ++i) {
    climb.samples.push_back({0.01 * i, 0.7, 0.5 + 0.3 * 0.01 * i});  // 0.3 m/s up
  }
  e = estimateThrustRating(climb);
  ASSERT_FALSE(e.has_value());
  EXPECT_NE(e.error().find("climb.csv: no hover segment"), std::string::npos) << e.error();
  EXPECT_NE(e.error().find("longest steady stretch: 0 s"), std::string::npos) << e.error();
}

TEST(ThrustRating, BadOptionsAreConfigErrors) {
  const HoverLog log = simulateHoverFlight();
  ThrustRatingOptions o;
  o.max_vertical_speed_mps = 0.0;
  EXPECT_THROW((void)estimateThrustRating(log, o), ConfigError);
  o = {};
  o.block_s = std::nan("");
  EXPECT_THROW((void)estimateThrustRating(log, o), ConfigError);
}

}  // namespace
}  // namespace burrow::sysid
