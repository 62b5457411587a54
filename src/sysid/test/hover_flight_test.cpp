// The simulated manual flight: it follows the profile, lands, and the command at steady hover is
// the model's thrust rating (the oracle the thrust-rating tests rely on).
#include "burrow/sysid/hover_flight.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "burrow/core/error.hpp"

namespace burrow::sysid {
namespace {

TEST(HoverFlight, FollowsTheProfileAndHoversAtTheThrustRating) {
  HoverFlightOptions o;
  o.altitude_noise_m = 0.0;
  o.stick_noise = 0.0;
  const HoverLog log = simulateHoverFlight(o);
  ASSERT_EQ(log.samples.size(), static_cast<std::size_t>(o.duration_s * o.sample_rate_hz) + 1);
  double u_sum = 0.0;
  int count = 0;
  for (const HoverSample& s : log.samples) {
    if (s.time_s > 12.0 && s.time_s < 16.0) {  // the first hover, settled
      EXPECT_NEAR(s.altitude_m, 1.0, 0.05) << s.time_s;
      u_sum += s.thrust_command;
      ++count;
    }
    if (s.time_s > 24.0 && s.time_s < 27.0) {
      EXPECT_NEAR(s.altitude_m, 1.5, 0.05) << s.time_s;
    }
  }
  EXPECT_NEAR(u_sum / count, o.vehicle.thrust_rating, 2e-3);
  EXPECT_NEAR(log.samples.front().altitude_m, 0.0, 1e-9);
  EXPECT_LT(log.samples.back().altitude_m, 0.02);  // landed
}

TEST(HoverFlight, IsDeterministicAndTheSeedMatters) {
  HoverFlightOptions o;
  const HoverLog a = simulateHoverFlight(o);
  const HoverLog b = simulateHoverFlight(o);
  o.seed = 2;
  const HoverLog c = simulateHoverFlight(o);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].thrust_command, b.samples[i].thrust_command);
    EXPECT_EQ(a.samples[i].altitude_m, b.samples[i].altitude_m);
    differs = differs || a.samples[i].altitude_m != c.samples[i].altitude_m;
  }
  EXPECT_TRUE(differs);
}

TEST(HoverFlight, BadOptionsAreConfigErrors) {
  HoverFlightOptions o;
  o.sample_rate_hz = 0.0;
  EXPECT_THROW((void)simulateHoverFlight(o), ConfigError);
  o = {};
  o.profile.clear();
  EXPECT_THROW((void)simulateHoverFlight(o), ConfigError);
  o = {};
  o.vehicle.thrust_rating = 1.2;
  EXPECT_THROW((void)simulateHoverFlight(o), ConfigError);
}

}  // namespace
}  // namespace burrow::sysid
