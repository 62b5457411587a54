#include "burrow/sysid/hover_flight.hpp"

#include <algorithm>
#include <cmath>

#include "burrow/core/validation.hpp"
#include "burrow/vehicle/normal_stream.hpp"

namespace burrow::sysid {
namespace {

double setpointAt(const std::vector<std::pair<double, double>>& profile, double t) {
  if (t <= profile.front().first) {
    return profile.front().second;
  }
  for (std::size_t i = 1; i < profile.size(); ++i) {
    if (t <= profile[i].first) {
      const auto& [t0, z0] = profile[i - 1];
      const auto& [t1, z1] = profile[i];
      return t1 > t0 ? z0 + (z1 - z0) * (t - t0) / (t1 - t0) : z1;
    }
  }
  return profile.back().second;
}

}  // namespace

void HoverFlightOptions::validate() const {
  constexpr std::string_view kPrefix = "HoverFlightOptions";
  vehicle.validate(std::string(kPrefix) + ".vehicle");
  if (profile.empty()) {
    throw ConfigError("HoverFlightOptions.profile must not be empty");
  }
  for (std::size_t i = 0; i < profile.size(); ++i) {
    if (!std::isfinite(profile[i].first) || !std::isfinite(profile[i].second) ||
        profile[i].second < 0.0 || (i > 0 && profile[i].first < profile[i - 1].first)) {
      throw ConfigError("HoverFlightOptions.profile[" + std::to_string(i) +
                        "] must have a finite, non-decreasing time and a height >= 0");
    }
  }
  validation::requirePositive(kPrefix, "duration_s", duration_s);
  validation::requirePositive(kPrefix, "sample_rate_hz", sample_rate_hz);
  validation::requireNonNegative(kPrefix, "altitude_noise_m", altitude_noise_m);
  validation::requireNonNegative(kPrefix, "vertical_velocity_noise_mps",
                                 vertical_velocity_noise_mps);
  validation::requireNonNegative(kPrefix, "stick_noise", stick_noise);
  validation::requirePositive(kPrefix, "stick_correlation_s", stick_correlation_s);
}

HoverLog simulateHoverFlight(const HoverFlightOptions& o) {
  o.validate();
  vehicle::RigidBodyOptions body_options;
  body_options.floor_height_m = 0.0;
  vehicle::RigidBody body(o.vehicle, body_options);
  vehicle::RigidBodyState start;
  body.reset(start);
  sim::NormalStream noise(o.seed);

  constexpr double kDt = 1e-3;
  const auto steps = static_cast<long>(std::llround(o.duration_s / kDt));
  const long log_every = std::max(1L, std::lround(1.0 / (o.sample_rate_hz * kDt)));
  // The pilot: u = u_i + k_p e + k_d (v_sp - v_z) on the altitude, u_i integrating k_i e; gains per
  // unit of the command (a 0.01 change is ~0.16 m/s^2 at TR 0.63).
  constexpr double kP = 0.2;
  constexpr double kD = 0.3;
  constexpr double kI = 0.15;
  constexpr double kTakeOffRate = 0.25;  // [1/s]
  constexpr double kPilotRate = 0.02;    // the pilot reacts every 20 ms
  double u_i = 0.0;
  double stick = 0.0;
  double u = 0.0;
  const double decay = std::exp(-kPilotRate / o.stick_correlation_s);
  const long pilot_every = std::lround(kPilotRate / kDt);

  HoverLog log;
  log.source = "simulated manual flight";
  log.has_vertical_velocity = o.log_vertical_velocity;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * kDt;
    const vehicle::RigidBodyState& s = body.state();
    if (k % pilot_every == 0) {
      const double z_sp = setpointAt(o.profile, t);
      const double vz_sp = (setpointAt(o.profile, t + kPilotRate) - z_sp) / kPilotRate;
      const double e = z_sp - s.position_m.z();
      const bool on_floor = s.position_m.z() < 0.02;
      const bool landed = z_sp <= 0.0 && on_floor;
      if (landed) {
        u_i = std::max(0.0, u_i - 0.5 * kPilotRate);  // throttle down on the floor
      } else if (on_floor) {
        u_i = std::min(1.0, u_i + kTakeOffRate * kPilotRate);  // throttle up until it lifts
      } else {
        u_i = std::clamp(u_i + kI * e * kPilotRate, 0.0, 1.0);
      }
      stick = decay * stick + o.stick_noise * std::sqrt(1.0 - decay * decay) * noise();
      u = std::clamp(u_i + kP * e + kD * (vz_sp - s.velocity_mps.z()) + (landed ? 0.0 : stick), 0.0,
                     1.0);
      const double speed = o.vehicle.rotorSpeedForThrust(u * o.vehicle.maxRotorThrustN());
      body.setRotorCommands(vehicle::RotorVector::Constant(speed));
    }
    if (k % log_every == 0) {
      HoverSample sample;
      sample.time_s = t;
      sample.thrust_command = u;
      sample.altitude_m = s.position_m.z() + o.altitude_noise_m * noise();
      if (o.log_vertical_velocity) {
        sample.vertical_velocity_mps = s.velocity_mps.z() + o.vertical_velocity_noise_mps * noise();
      }
      log.samples.push_back(sample);
    }
    body.step(kDt);
  }
  return log;
}

}  // namespace burrow::sysid
