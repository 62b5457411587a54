#include "burrow/primitives/primitives.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "burrow/core/error.hpp"

namespace burrow {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Slack for floating-point round-off in the acceleration and yaw-rate checks.
constexpr double kLimitEpsilon = 1e-9;

std::string formatValue(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return {buffer, result.ptr};
}

[[noreturn]] void fail(std::string_view prefix, std::string_view field, std::string_view rule,
                       const std::string& value) {
  std::string message;
  message.append(prefix).append(".").append(field).append(" must be ").append(rule);
  message.append(" (got ").append(value).append(")");
  throw ConfigError(message);
}

void requirePositive(std::string_view prefix, std::string_view field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    fail(prefix, field, "> 0 and finite", formatValue(value));
  }
}

bool isFullCircle(double fov_rad) { return fov_rad >= kTwoPi - kFullCircleTolerance; }

std::uint32_t checkCount(std::uint32_t samples) { return std::max<std::uint32_t>(samples, 2); }

double checkTime(double duration, std::uint32_t k, std::uint32_t count) {
  return duration * static_cast<double>(k) / static_cast<double>(count - 1);
}

// MotionLimits in the squared form the per-sample check uses.
struct CheckLimits {
  explicit CheckLimits(const MotionLimits& limits)
      : speed_sq(square(kFeasibilitySpeedTolerance * limits.max_speed_mps)),
        vertical(kFeasibilitySpeedTolerance * limits.max_vertical_speed_mps),
        acceleration_sq(square(limits.max_acceleration_mps2 + kLimitEpsilon)),
        turn_speed_sq(square(limits.turn_in_place_speed_mps)),
        yaw_rate(limits.max_yaw_rate_rad_s + kLimitEpsilon),
        non_holonomic(limits.non_holonomic) {}
  static double square(double x) { return x * x; }
  double speed_sq;
  double vertical;
  double acceleration_sq;
  double turn_speed_sq;
  double yaw_rate;
  bool non_holonomic;
};

bool feasibleSample(const Vec3& v, const Vec3& a, const CheckLimits& limits) {
  const double horizontal_sq = v.x() * v.x() + v.y() * v.y();
  if (horizontal_sq + v.z() * v.z() > limits.speed_sq || std::abs(v.z()) > limits.vertical ||
      a.squaredNorm() > limits.acceleration_sq) {
    return false;
  }
  // Yaw rate of the horizontal velocity direction, |v x a|_z / |v_xy|^2, without the division.
  return !limits.non_holonomic || horizontal_sq <= limits.turn_speed_sq ||
         std::abs(v.x() * a.y() - v.y() * a.x()) <= limits.yaw_rate * horizontal_sq;
}

}  // namespace

void MotionLimits::validate(std::string_view prefix) const {
  requirePositive(prefix, "max_speed_mps", max_speed_mps);
  requirePositive(prefix, "max_acceleration_mps2", max_acceleration_mps2);
  requirePositive(prefix, "max_yaw_rate_rad_s", max_yaw_rate_rad_s);
  requirePositive(prefix, "max_vertical_speed_mps", max_vertical_speed_mps);
  if (!(turn_in_place_speed_mps >= 0.0) || !std::isfinite(turn_in_place_speed_mps)) {
    fail(prefix, "turn_in_place_speed_mps", ">= 0 and finite",
         formatValue(turn_in_place_speed_mps));
  }
}

void PrimitiveParams::validate(std::string_view prefix) const {
  requirePositive(prefix, "horizon_m", horizon_m);
  requirePositive(prefix, "speed_mps", speed_mps);
  if (azimuth_count == 0) {
    fail(prefix, "azimuth_count", ">= 1", "0");
  }
  if (!(fov_rad > 0.0) || !(fov_rad <= kTwoPi + kFullCircleTolerance)) {
    fail(prefix, "fov_rad", "in (0, 2 pi]", formatValue(fov_rad));
  }
  if (elevations_rad.empty()) {
    fail(prefix, "elevations_rad", "non-empty", "[]");
  }
  for (std::size_t i = 0; i < elevations_rad.size(); ++i) {
    const double e = elevations_rad[i];
    if (!(std::abs(e) < 0.5 * std::numbers::pi)) {
      fail(prefix, "elevations_rad[" + std::to_string(i) + "]", "in (-pi/2, pi/2)", formatValue(e));
    }
  }
  if (samples == 0) {
    fail(prefix, "samples", ">= 1", "0");
  }
  if (!(yaw_margin_rad >= 0.0) || !std::isfinite(yaw_margin_rad)) {
    fail(prefix, "yaw_margin_rad", ">= 0 and finite", formatValue(yaw_margin_rad));
  }
  limits.validate(std::string(prefix) + ".limits");
}

// The quintic is linear in its boundary conditions, and every regular primitive shares the start
// state and differs only in its unit direction d (endpoint = p0 + horizon d, final velocity =
// speed d, final acceleration 0). So
//   primitive(t) = common(t) + d * unit(t),
// common: (p0, v0, a0) -> (p0, 0, 0); unit: scalar (0, 0, 0) -> (horizon, speed, 0). unit is fixed
// per parameter set; common is solved once per generate(). Samples and feasibility then cost a few
// multiply-adds per primitive instead of full polynomial evaluations.
PrimitiveGenerator::PrimitiveGenerator(PrimitiveParams params) : params_(std::move(params)) {
  params_.validate("primitives");
  duration_s_ = params_.horizon_m / params_.speed_mps;
  cos_azimuth_.resize(params_.azimuth_count);
  sin_azimuth_.resize(params_.azimuth_count);
  for (std::uint32_t j = 0; j < params_.azimuth_count; ++j) {
    cos_azimuth_[j] = std::cos(azimuth(j));
    sin_azimuth_[j] = std::sin(azimuth(j));
  }
  unit_ =
      Quintic::fromBoundary(0.0, 0.0, 0.0, params_.horizon_m, params_.speed_mps, 0.0, duration_s_);
  const std::uint32_t n = params_.samples;
  unit_position_.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    unit_position_[k] = unit_.position(sampleTime(duration_s_, k, n));
  }
  const std::uint32_t n_check = checkCount(n);
  unit_velocity_.resize(n_check);
  unit_acceleration_.resize(n_check);
  for (std::uint32_t k = 0; k < n_check; ++k) {
    const double t = checkTime(duration_s_, k, n_check);
    unit_velocity_[k] = unit_.velocity(t);
    unit_acceleration_[k] = unit_.acceleration(t);
  }
}

std::size_t PrimitiveGenerator::primitiveCount(MobilityMode mode) const {
  const std::size_t rows = mode == MobilityMode::Ground ? 1 : params_.elevations_rad.size();
  return rows * params_.azimuth_count + (params_.yaw_primitive ? 1 : 0);
}

double PrimitiveGenerator::azimuth(std::uint32_t index) const {
  const std::uint32_t n = params_.azimuth_count;
  if (isFullCircle(params_.fov_rad)) {
    // Spacing 2 pi / n starting from the heading; indices past n/2 wrap to the negative side,
    // so 0 is always present and +pi never duplicates -pi.
    const std::uint32_t half = n / 2;
    return (static_cast<double>(index) - static_cast<double>(half)) *
           (kTwoPi / static_cast<double>(n));
  }
  if (n == 1) {
    return 0.0;
  }
  return -0.5 * params_.fov_rad +
         static_cast<double>(index) * params_.fov_rad / static_cast<double>(n - 1);
}

double PrimitiveGenerator::yawAzimuth() const {
  if (isFullCircle(params_.fov_rad)) {
    return std::numbers::pi;
  }
  return std::min(0.5 * params_.fov_rad + params_.yaw_margin_rad, std::numbers::pi);
}

void PrimitiveGenerator::generate(const PrimitiveStart& start, MobilityMode mode,
                                  PrimitiveSet& out) const {
  const bool ground = mode == MobilityMode::Ground;
  const std::size_t rows = ground ? 1 : params_.elevations_rad.size();
  const std::uint32_t n_az = params_.azimuth_count;
  const std::uint32_t n_samples = params_.samples;
  const std::size_t n_regular = rows * n_az;
  const std::size_t count = primitiveCount(mode);

  Vec3 v0 = start.velocity;
  Vec3 a0 = start.acceleration;
  const double cos_h = std::cos(start.heading_rad);
  const double sin_h = std::sin(start.heading_rad);
  if (ground) {
    if (params_.limits.non_holonomic) {
      const Vec3 forward{cos_h, sin_h, 0.0};
      v0 = v0.dot(forward) * forward;
    }
    // Rolling keeps the height: an estimated z velocity is terrain noise, not a command.
    v0.z() = 0.0;
    a0.z() = 0.0;
  }
  const Trajectory3 common = Trajectory3::fromBoundary(start.position, v0, a0, start.position,
                                                       Vec3::Zero(), Vec3::Zero(), duration_s_);

  out.primitives.resize(count);
  out.samples.resize(count * n_samples);
  out.samples_per_primitive = n_samples;

  std::size_t index = 0;
  for (std::size_t row = 0; row < rows; ++row) {
    const double elevation = ground ? 0.0 : params_.elevations_rad[row];
    const double cos_e = ground ? 1.0 : std::cos(elevation);
    const double sin_e = ground ? 0.0 : std::sin(elevation);
    for (std::uint32_t j = 0; j < n_az; ++j, ++index) {
      // cos/sin(heading + azimuth) by the angle-sum identities.
      const double cos_yaw = cos_h * cos_azimuth_[j] - sin_h * sin_azimuth_[j];
      const double sin_yaw = sin_h * cos_azimuth_[j] + cos_h * sin_azimuth_[j];
      Primitive& prim = out.primitives[index];
      prim.direction = Vec3{cos_e * cos_yaw, cos_e * sin_yaw, sin_e};
      prim.endpoint = start.position + params_.horizon_m * prim.direction;
      if (ground) {
        prim.endpoint.z() = start.position.z();
      }
      prim.trajectory.duration = duration_s_;
      for (int axis = 0; axis < 3; ++axis) {
        auto& c = prim.trajectory.axis[axis].c;
        const auto& base = common.axis[axis].c;
        const double d = prim.direction[axis];
        for (int i = 0; i < 6; ++i) {
          c[i] = base[i] + d * unit_.c[i];
        }
      }
      prim.azimuth_rad = azimuth(j);
      prim.elevation_rad = elevation;
      prim.kind = PrimitiveKind::Regular;
      prim.feasible = true;
    }
  }

  // Same checks as isFeasible (same times), evaluated through the decomposition above.
  const CheckLimits limits(params_.limits);
  const std::uint32_t n_check = checkCount(n_samples);
  for (std::uint32_t k = 0; k < n_check; ++k) {
    const double t = checkTime(duration_s_, k, n_check);
    const Vec3 v_common = common.velocity(t);
    const Vec3 a_common = common.acceleration(t);
    for (std::size_t i = 0; i < n_regular; ++i) {
      Primitive& prim = out.primitives[i];
      if (prim.feasible) {
        prim.feasible = feasibleSample(v_common + unit_velocity_[k] * prim.direction,
                                       a_common + unit_acceleration_[k] * prim.direction, limits);
      }
    }
  }
  for (std::uint32_t k = 0; k < n_samples; ++k) {
    const Vec3 p_common = common.position(sampleTime(duration_s_, k, n_samples));
    for (std::size_t i = 0; i < n_regular; ++i) {
      out.samples[i * n_samples + k] =
          (p_common + unit_position_[k] * out.primitives[i].direction).cast<float>();
    }
  }

  if (params_.yaw_primitive) {
    Primitive& prim = out.primitives[index];
    prim.trajectory =
        Trajectory3::fromBoundary(start.position, Vec3::Zero(), Vec3::Zero(), start.position,
                                  Vec3::Zero(), Vec3::Zero(), duration_s_);
    prim.endpoint = start.position;
    prim.azimuth_rad = yawAzimuth();
    const double yaw = start.heading_rad + prim.azimuth_rad;
    prim.direction = Vec3{std::cos(yaw), std::sin(yaw), 0.0};
    prim.elevation_rad = 0.0;
    prim.kind = PrimitiveKind::Yaw;
    prim.feasible = true;
    std::fill_n(out.samples.data() + index * n_samples, n_samples, start.position.cast<float>());
  }
}

bool isFeasible(const Trajectory3& trajectory, const MotionLimits& limits, std::uint32_t samples) {
  const CheckLimits check(limits);
  const std::uint32_t n = checkCount(samples);
  for (std::uint32_t k = 0; k < n; ++k) {
    const double t = checkTime(trajectory.duration, k, n);
    if (!feasibleSample(trajectory.velocity(t), trajectory.acceleration(t), check)) {
      return false;
    }
  }
  return true;
}

}  // namespace burrow
