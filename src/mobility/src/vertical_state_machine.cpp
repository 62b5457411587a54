#include "burrow/mobility/vertical_state_machine.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "burrow/core/error.hpp"

namespace burrow {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw ConfigError(std::string(field) + " " + rule + " (got " + std::to_string(value) + ")");
  }
}

bool finite(const std::optional<double>& v) { return v && std::isfinite(*v); }

}  // namespace

double zInOdometry(const ZReference& z, double z_odom, const Clearance& clearance) {
  switch (z.frame) {
    case ZFrame::Odometry:
      return z.value_m;
    case ZFrame::Body:
      return z_odom + z.value_m;
    case ZFrame::Ground:
      return finite(clearance.bottom_m) ? z_odom - *clearance.bottom_m + z.value_m : z_odom;
    case ZFrame::Ceiling:
      return finite(clearance.top_m) ? z_odom + *clearance.top_m - z.value_m : z_odom;
  }
  return z_odom;
}

void VerticalParams::validate() const {
  require(std::isfinite(min_ground_clearance_m) && min_ground_clearance_m > 0.0,
          "vertical.min_ground_clearance_m", min_ground_clearance_m, "must be > 0");
  require(std::isfinite(max_height_m) && max_height_m > min_ground_clearance_m,
          "vertical.max_height_m", max_height_m,
          "must be greater than vertical.min_ground_clearance_m");
  require(std::isfinite(ceiling_margin_m) && ceiling_margin_m >= 0.0, "vertical.ceiling_margin_m",
          ceiling_margin_m, "must be >= 0");
  require(std::isfinite(nominal_height_m) && nominal_height_m >= min_ground_clearance_m &&
              nominal_height_m <= max_height_m,
          "vertical.nominal_height_m", nominal_height_m,
          "must be within [vertical.min_ground_clearance_m, vertical.max_height_m]");
  require(std::isfinite(vertical_speed_mps) && vertical_speed_mps > 0.0,
          "vertical.vertical_speed_mps", vertical_speed_mps, "must be > 0");
  require(std::isfinite(height_tolerance_m) && height_tolerance_m > 0.0,
          "vertical.height_tolerance_m", height_tolerance_m, "must be > 0");
}

ZReference heightTarget(const Clearance& clearance, const VerticalParams& params,
                        std::optional<double> nominal_m) {
  const bool has_bottom = finite(clearance.bottom_m);
  const bool has_top = finite(clearance.top_m);
  if (has_bottom && has_top) {
    const double passage = *clearance.bottom_m + *clearance.top_m;
    const double middle = 0.5 * passage;
    const double upper = std::min(params.max_height_m, passage - params.ceiling_margin_m);
    const double lower = params.min_ground_clearance_m;
    const double h = upper < lower ? middle : std::clamp(middle, lower, upper);
    return {ZFrame::Ground, h, ControlMode::Position, 0.0};
  }
  if (has_bottom) {
    const double nominal =
        nominal_m && std::isfinite(*nominal_m) ? *nominal_m : params.nominal_height_m;
    return {ZFrame::Ground, std::clamp(nominal, params.min_ground_clearance_m, params.max_height_m),
            ControlMode::Position, 0.0};
  }
  if (has_top && *clearance.top_m < params.ceiling_margin_m) {
    return {ZFrame::Ceiling, params.ceiling_margin_m, ControlMode::Position, 0.0};
  }
  return {ZFrame::Body, 0.0, ControlMode::Position, 0.0};
}

std::string_view toString(VerticalState state) {
  switch (state) {
    case VerticalState::Forward:
      return "forward";
    case VerticalState::Descending:
      return "descending";
    case VerticalState::Climbing:
      return "climbing";
  }
  return "unknown";
}

VerticalStateMachine::VerticalStateMachine(VerticalParams params)
    : params_((params.validate(), params)) {}

void VerticalStateMachine::reset(std::optional<double> nominal_height_m) {
  state_ = VerticalState::Forward;
  nominal_m_ = nominal_height_m;
  ground_z_odom_.reset();
}

ZReference VerticalStateMachine::groundReference(double height_m, ControlMode control,
                                                 double velocity,
                                                 const Clearance& clearance) const {
  if (finite(clearance.bottom_m) || !ground_z_odom_) {
    return {ZFrame::Ground, height_m, control, velocity};
  }
  return {ZFrame::Odometry, *ground_z_odom_ + height_m, control, velocity};
}

VerticalCommand VerticalStateMachine::update(PlannerStatus status, const Clearance& clearance,
                                             double z_odom) {
  if (finite(clearance.bottom_m) && std::isfinite(z_odom)) {
    ground_z_odom_ = z_odom - *clearance.bottom_m;
  }
  std::optional<double> height;
  if (finite(clearance.bottom_m)) {
    height = *clearance.bottom_m;
  } else if (ground_z_odom_ && std::isfinite(z_odom)) {
    height = z_odom - *ground_z_odom_;
  }

  if (status == PlannerStatus::Running) {
    if (state_ != VerticalState::Forward && height) {
      nominal_m_ = *height;  // resume at the height where the primitive freed
    }
    state_ = VerticalState::Forward;
  } else if (status == PlannerStatus::Stuck && state_ == VerticalState::Forward) {
    state_ = VerticalState::Descending;
  }

  VerticalCommand cmd;
  cmd.height_known = height.has_value();
  const double tol = params_.height_tolerance_m;

  if (state_ == VerticalState::Descending) {
    if (!height || *height <= params_.min_ground_clearance_m + tol) {
      state_ = VerticalState::Climbing;
    } else {
      cmd.state = state_;
      cmd.z = groundReference(params_.min_ground_clearance_m, ControlMode::Velocity,
                              -params_.vertical_speed_mps, clearance);
      return cmd;
    }
  }

  if (state_ == VerticalState::Climbing) {
    cmd.state = state_;
    const bool has_top = finite(clearance.top_m);
    if (height) {
      double limit = params_.max_height_m;
      if (has_top) {
        limit = std::min(limit, *height + *clearance.top_m - params_.ceiling_margin_m);
      }
      limit = std::max(limit, params_.min_ground_clearance_m);
      if (*height >= limit - tol) {
        cmd.exhausted = true;
        cmd.z = groundReference(limit, ControlMode::Position, 0.0, clearance);
      } else {
        cmd.z =
            groundReference(limit, ControlMode::Velocity, params_.vertical_speed_mps, clearance);
      }
    } else if (has_top) {
      if (*clearance.top_m <= params_.ceiling_margin_m + tol) {
        cmd.exhausted = true;
        cmd.z = {ZFrame::Ceiling, params_.ceiling_margin_m, ControlMode::Position, 0.0};
      } else {
        cmd.z = {ZFrame::Ceiling, params_.ceiling_margin_m, ControlMode::Velocity,
                 params_.vertical_speed_mps};
      }
    } else {
      cmd.exhausted = true;
      cmd.z = {ZFrame::Body, 0.0, ControlMode::Position, 0.0};
    }
    return cmd;
  }

  cmd.state = VerticalState::Forward;
  const ZReference target = heightTarget(clearance, params_, nominal_m_);
  if (target.frame == ZFrame::Body && height) {
    // Bottom dropped out: hold the planned height over the last ground estimate.
    const double nominal = std::clamp(nominal_m_.value_or(params_.nominal_height_m),
                                      params_.min_ground_clearance_m, params_.max_height_m);
    cmd.z = groundReference(nominal, ControlMode::Position, 0.0, clearance);
  } else {
    cmd.z = target;
  }
  return cmd;
}

}  // namespace burrow
