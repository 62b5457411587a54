#include "burrow/vehicle/energy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "burrow/core/error.hpp"

namespace burrow::sim {
namespace {

TEST(EnergyParams, DefaultsEqualTheMomentumTheoryDerivation) {
  const EnergyParams defaults;
  const EnergyParams derived = energyParamsFrom(PropulsionFacts{});
  const auto expectClose = [](double a, double b, const char* name) {
    EXPECT_NEAR(a, b, 5e-4 * std::abs(b)) << name;
  };
  expectClose(defaults.hover_power_w, derived.hover_power_w, "hover_power_w");
  expectClose(defaults.rolling_power_w, derived.rolling_power_w, "rolling_power_w");
  expectClose(defaults.rolling_power_per_mps_w, derived.rolling_power_per_mps_w,
              "rolling_power_per_mps_w");
  expectClose(defaults.flying_power_per_mps_w, derived.flying_power_per_mps_w,
              "flying_power_per_mps_w");
  expectClose(defaults.climb_power_per_mps_w, derived.climb_power_per_mps_w,
              "climb_power_per_mps_w");
  expectClose(defaults.idle_power_w, derived.idle_power_w, "idle_power_w");
}

TEST(EnergyParams, HoverPowerScalesWithWeightToThe1Point5AndInverseRotorDiameter) {
  PropulsionFacts facts;
  const double base = energyParamsFrom(facts).hover_power_w;
  facts.mass_kg *= 2.0;
  EXPECT_NEAR(energyParamsFrom(facts).hover_power_w / base, std::pow(2.0, 1.5), 1e-12);
  facts = PropulsionFacts{};
  facts.rotor_diameter_m *= 2.0;  // disk area x4 -> power / 2
  EXPECT_NEAR(energyParamsFrom(facts).hover_power_w / base, 0.5, 1e-12);
  facts = PropulsionFacts{};
  facts.figure_of_merit = 1.0;
  facts.drive_efficiency = 1.0;  // the ideal momentum-theory power T^1.5 / sqrt(2 rho A)
  const double thrust = 2.5 * 9.80665;
  const double area = 4.0 * 3.14159265358979323846 * 0.127 * 0.127;
  EXPECT_NEAR(energyParamsFrom(facts).hover_power_w,
              std::pow(thrust, 1.5) / std::sqrt(2.0 * 1.225 * area), 1e-9);
}

TEST(EnergyMeter, RollingUsesLessEnergyThanHoveringForTheSameTime) {
  EnergyMeter rolling;
  EnergyMeter flying;
  for (int i = 0; i < 100; ++i) {
    rolling.add(MobilityMode::Ground, 1.0, 0.1);
    flying.add(MobilityMode::Aerial, 0.0, 0.1);
  }
  EXPECT_LT(rolling.joules(), flying.joules());
  EXPECT_LT(rolling.joules(), 0.25 * flying.joules());  // the weight is carried by the ground
  // Even rolling at full speed versus hovering in place.
  EXPECT_LT(EnergyParams{}.power(MobilityMode::Ground, 1.5),
            EnergyParams{}.power(MobilityMode::Aerial, 0.0));
}

TEST(EnergyMeter, SplitsEnergyAndTimeByMode) {
  const EnergyParams p;
  EnergyMeter meter(p);
  meter.add(MobilityMode::Ground, 0.5, 10.0);
  meter.add(MobilityMode::Aerial, 1.0, 5.0);
  meter.add(MobilityMode::Ground, -0.5, 2.0);  // reversing costs the same as forward
  const double ground =
      (p.idle_power_w + p.rolling_power_w + 0.5 * p.rolling_power_per_mps_w) * 12.0;
  const double aerial = (p.idle_power_w + p.hover_power_w + 1.0 * p.flying_power_per_mps_w) * 5.0;
  EXPECT_NEAR(meter.joulesIn(MobilityMode::Ground), ground, 1e-9);
  EXPECT_NEAR(meter.joulesIn(MobilityMode::Aerial), aerial, 1e-9);
  EXPECT_DOUBLE_EQ(meter.joules(),
                   meter.joulesIn(MobilityMode::Ground) + meter.joulesIn(MobilityMode::Aerial));
  EXPECT_DOUBLE_EQ(meter.secondsIn(MobilityMode::Ground), 12.0);
  EXPECT_DOUBLE_EQ(meter.secondsIn(MobilityMode::Aerial), 5.0);
  meter.reset();
  EXPECT_EQ(meter.joules(), 0.0);
  EXPECT_EQ(meter.secondsIn(MobilityMode::Ground), 0.0);
}

TEST(EnergyMeter, IntegrationIsExactForConstantPower) {
  const EnergyParams p;
  const double power = p.power(MobilityMode::Aerial, 0.8);
  EnergyMeter one;
  one.add(MobilityMode::Aerial, 0.8, 7.25);
  EXPECT_DOUBLE_EQ(one.joules(), power * 7.25);
  // Many steps whose durations are exact binary fractions sum exactly too.
  EnergyMeter many;
  for (int i = 0; i < 58; ++i) {
    many.add(MobilityMode::Aerial, 0.8, 0.125);
  }
  EXPECT_NEAR(many.joules(), power * 7.25, 1e-9 * power * 7.25);
}

TEST(EnergyMeter, ClimbCostsAndDescentIsNotCredited) {
  const EnergyParams p;
  EnergyMeter level;
  EnergyMeter climb;
  EnergyMeter descend;
  level.add(MobilityMode::Aerial, 0.5, 0.0, 1.0);
  climb.add(MobilityMode::Aerial, 0.5, 0.4, 1.0);
  descend.add(MobilityMode::Aerial, 0.5, -0.4, 1.0);
  EXPECT_NEAR(climb.joules() - level.joules(), 0.4 * p.climb_power_per_mps_w, 1e-9);
  EXPECT_DOUBLE_EQ(descend.joules(), level.joules());
  EnergyMeter ground;
  ground.add(MobilityMode::Ground, 0.5, 0.4, 1.0);  // vertical speed is irrelevant when rolling
  EXPECT_DOUBLE_EQ(ground.joules(), p.power(MobilityMode::Ground, 0.5));
}

TEST(EnergyMeter, IgnoresInvalidSteps) {
  EnergyMeter meter;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  meter.add(MobilityMode::Ground, 1.0, -1.0);
  meter.add(MobilityMode::Ground, 1.0, 0.0);
  meter.add(MobilityMode::Ground, 1.0, nan);
  meter.add(MobilityMode::Aerial, 1.0, std::numeric_limits<double>::infinity());
  EXPECT_EQ(meter.joules(), 0.0);
  meter.add(MobilityMode::Aerial, nan, 1.0);  // unknown speed counts as 0
  EXPECT_DOUBLE_EQ(meter.joules(), EnergyParams{}.power(MobilityMode::Aerial, 0.0));
}

TEST(EnergyParams, InvalidValuesThrowNamingTheField) {
  const auto message = [](const auto& params) -> std::string {
    try {
      params.validate();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return {};
  };
  EnergyParams p;
  p.hover_power_w = -1.0;
  EXPECT_NE(message(p).find("EnergyParams.hover_power_w"), std::string::npos) << message(p);
  EXPECT_THROW(EnergyMeter{p}, ConfigError);
  p = EnergyParams{};
  p.idle_power_w = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(p).find("idle_power_w"), std::string::npos);
  PropulsionFacts f;
  f.figure_of_merit = 1.2;
  EXPECT_NE(message(f).find("PropulsionFacts.figure_of_merit"), std::string::npos);
  EXPECT_NE(message(f).find("1.2"), std::string::npos);
  EXPECT_THROW((void)energyParamsFrom(f), ConfigError);
  f = PropulsionFacts{};
  f.rotor_count = 0;
  EXPECT_NE(message(f).find("rotor_count"), std::string::npos);
  EXPECT_TRUE(message(EnergyParams{}).empty());
  EXPECT_TRUE(message(PropulsionFacts{}).empty());
}

}  // namespace
}  // namespace burrow::sim
