#include "burrow/mobility/mobility_services.hpp"

#include <cctype>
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

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

std::string normalise(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    out.push_back(c == ' ' || c == '-'
                      ? '_'
                      : static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

std::string refusalHint(MobilityServiceMode from, MobilityServiceMode to) {
  const bool from_aerial = mobilityModeOf(from) == MobilityMode::Aerial;
  const bool to_aerial = mobilityModeOf(to) == MobilityMode::Aerial;
  if (from == MobilityServiceMode::Land && !to_aerial) {
    return "; wait for the landing to complete (it idles)";
  }
  if (from_aerial && !to_aerial) {
    return "; land first";
  }
  if (!from_aerial && to_aerial) {
    return "; take off first";
  }
  if (to == MobilityServiceMode::TakeOff) {
    return "; already airborne";
  }
  return "";
}

}  // namespace

std::string_view toString(MobilityServiceMode mode) {
  switch (mode) {
    case MobilityServiceMode::Idle:
      return "idle";
    case MobilityServiceMode::Hover:
      return "hover";
    case MobilityServiceMode::TakeOff:
      return "take_off";
    case MobilityServiceMode::Land:
      return "land";
    case MobilityServiceMode::FlyTo:
      return "fly_to";
    case MobilityServiceMode::FlyForward:
      return "fly_forward";
    case MobilityServiceMode::DriveTo:
      return "drive_to";
    case MobilityServiceMode::DriveForward:
      return "drive_forward";
  }
  return "unknown";
}

std::optional<MobilityServiceMode> parseMobilityServiceMode(std::string_view text) {
  const std::string key = normalise(text);
  for (const MobilityServiceMode mode : kMobilityServiceModes) {
    if (key == toString(mode)) {
      return mode;
    }
  }
  if (key == "takeoff") {
    return MobilityServiceMode::TakeOff;
  }
  return std::nullopt;
}

MobilityMode mobilityModeOf(MobilityServiceMode mode) {
  switch (mode) {
    case MobilityServiceMode::Idle:
    case MobilityServiceMode::DriveTo:
    case MobilityServiceMode::DriveForward:
      return MobilityMode::Ground;
    case MobilityServiceMode::Hover:
    case MobilityServiceMode::TakeOff:
    case MobilityServiceMode::Land:
    case MobilityServiceMode::FlyTo:
    case MobilityServiceMode::FlyForward:
      return MobilityMode::Aerial;
  }
  return MobilityMode::Ground;
}

std::string_view toString(TransitionStatus status) {
  switch (status) {
    case TransitionStatus::Started:
      return "started";
    case TransitionStatus::Restarted:
      return "restarted";
    case TransitionStatus::Unchanged:
      return "unchanged";
    case TransitionStatus::Refused:
      return "refused";
    case TransitionStatus::Invalid:
      return "invalid";
  }
  return "unknown";
}

std::string_view toString(ServiceEvent event) {
  switch (event) {
    case ServiceEvent::None:
      return "none";
    case ServiceEvent::TakeOffComplete:
      return "take_off_complete";
    case ServiceEvent::Landed:
      return "landed";
    case ServiceEvent::FlyToReached:
      return "fly_to_reached";
    case ServiceEvent::DriveToReached:
      return "drive_to_reached";
  }
  return "unknown";
}

ServiceEvent completionEvent(MobilityServiceMode mode) {
  switch (mode) {
    case MobilityServiceMode::TakeOff:
      return ServiceEvent::TakeOffComplete;
    case MobilityServiceMode::Land:
      return ServiceEvent::Landed;
    case MobilityServiceMode::FlyTo:
      return ServiceEvent::FlyToReached;
    case MobilityServiceMode::DriveTo:
      return ServiceEvent::DriveToReached;
    default:
      return ServiceEvent::None;
  }
}

void MobilityServicesParams::validate() const {
  require(positive(takeoff_height_m), "mobility.takeoff_height_m", takeoff_height_m, "must be > 0");
  require(positive(takeoff_tolerance_m), "mobility.takeoff_tolerance_m", takeoff_tolerance_m,
          "must be > 0");
  require(positive(land_speed_mps), "mobility.land_speed_mps", land_speed_mps, "must be > 0");
  require(std::isfinite(landing_filter_alpha) && landing_filter_alpha > 0.0 &&
              landing_filter_alpha <= 1.0,
          "mobility.landing_filter_alpha", landing_filter_alpha, "must be in (0, 1]");
  require(positive(landed_clearance_m), "mobility.landed_clearance_m", landed_clearance_m,
          "must be > 0");
  require(takeoff_height_m - takeoff_tolerance_m > landed_clearance_m, "mobility.takeoff_height_m",
          takeoff_height_m,
          "minus mobility.takeoff_tolerance_m must exceed mobility.landed_clearance_m");
  require(positive(fly_forward_distance_m), "mobility.fly_forward_distance_m",
          fly_forward_distance_m, "must be > 0");
  require(positive(drive_forward_distance_m), "mobility.drive_forward_distance_m",
          drive_forward_distance_m, "must be > 0");
  require(positive(fly_to_tolerance_m), "mobility.fly_to_tolerance_m", fly_to_tolerance_m,
          "must be > 0");
  require(positive(drive_to_tolerance_m), "mobility.drive_to_tolerance_m", drive_to_tolerance_m,
          "must be > 0");
  require(positive(publish_rate_hz), "mobility.publish_rate_hz", publish_rate_hz, "must be > 0");
  vertical.validate();
}

MobilityServices::MobilityServices(MobilityServicesParams params, MobilityServiceMode initial)
    : params_((params.validate(), params)),
      mode_(initial),
      request_{initial, Vec3::Zero(), ZFrame::Ground, std::nullopt},
      vertical_(params_.vertical) {}

TransitionResult MobilityServices::request(const ServiceRequest& req) {
  TransitionResult result;
  result.from = mode_;
  result.to = req.mode;
  if (static_cast<std::size_t>(req.mode) >= kMobilityServiceModeCount) {
    result.status = TransitionStatus::Invalid;
    result.reason = "unknown mobility service mode " + std::to_string(static_cast<int>(req.mode));
    return result;
  }
  std::string invalid;
  if (req.mode == MobilityServiceMode::FlyTo) {
    if (!req.target.allFinite()) {
      invalid = "fly_to target is not finite";
    } else if (req.target_z_frame != ZFrame::Ground && req.target_z_frame != ZFrame::Odometry) {
      invalid = "fly_to target z frame must be ground or odometry (got " +
                std::string(toString(req.target_z_frame)) + ")";
    } else if (req.target_z_frame == ZFrame::Ground && req.target.z() <= 0.0) {
      invalid = "fly_to height above the ground must be > 0 (got " +
                std::to_string(req.target.z()) + "); land instead";
    }
  } else if (req.mode == MobilityServiceMode::DriveTo && !req.target.head<2>().allFinite()) {
    invalid = "drive_to target is not finite";
  } else if (req.mode == MobilityServiceMode::TakeOff && req.takeoff_height_m &&
             !(std::isfinite(*req.takeoff_height_m) &&
               *req.takeoff_height_m - params_.takeoff_tolerance_m > params_.landed_clearance_m)) {
    invalid = "take_off height must exceed landed_clearance_m + takeoff_tolerance_m (got " +
              std::to_string(*req.takeoff_height_m) + ")";
  }
  if (!invalid.empty()) {
    result.status = TransitionStatus::Invalid;
    result.reason = std::move(invalid);
    return result;
  }

  const std::string pair = std::string(toString(mode_)) + " -> " + std::string(toString(req.mode));
  switch (transitionCell(mode_, req.mode)) {
    case TransitionCell::Same:
      result.accepted = true;
      result.status = TransitionStatus::Unchanged;
      result.reason = "already in " + std::string(toString(mode_)) + "; nothing changed";
      return result;
    case TransitionCell::Refused:
      result.status = TransitionStatus::Refused;
      result.reason = "refused: " + pair +
                      " is 0 in the mobility services transition table (thesis §3.3.2)" +
                      refusalHint(mode_, req.mode);
      return result;
    case TransitionCell::Allowed:
      break;
  }
  result.accepted = true;
  result.status = req.mode == mode_ ? TransitionStatus::Restarted : TransitionStatus::Started;
  enter(req);
  return result;
}

void MobilityServices::enter(const ServiceRequest& req) {
  mode_ = req.mode;
  request_ = req;
  latched_ = false;
  filtered_bottom_m_.reset();
  force_publish_ = true;
}

void MobilityServices::complete(MobilityServiceMode next, const State& latest) {
  mode_ = next;
  request_ = ServiceRequest{next, Vec3::Zero(), ZFrame::Ground, std::nullopt};
  hold_ = latest;
  latched_ = true;
  filtered_bottom_m_.reset();
  force_publish_ = true;
}

ServiceOutput MobilityServices::update(const State& latest, const Clearance& clearance,
                                       PlannerStatus planner_status, double t) {
  if (latest.isFinite()) {
    last_state_ = latest;
  }
  if (!last_state_) {
    ServiceOutput out;
    out.mode = mode_;
    out.mobility_mode = mobilityModeOf(mode_);
    return out;
  }
  const State& s = *last_state_;
  if (!latched_) {
    hold_ = s;
    latched_ = true;
    if (mode_ == MobilityServiceMode::FlyForward) {
      // Appendix: z_d = z_latest with z in the ground frame, i.e. the current height above ground.
      vertical_.reset(finite(clearance.bottom_m) ? clearance.bottom_m : std::nullopt);
    }
  }

  ServiceEvent event = ServiceEvent::None;
  std::optional<double> filtered;
  const bool has_bottom = finite(clearance.bottom_m);
  switch (mode_) {
    case MobilityServiceMode::TakeOff: {
      const double desired = request_.takeoff_height_m.value_or(params_.takeoff_height_m);
      if (has_bottom && std::abs(desired - *clearance.bottom_m) < params_.takeoff_tolerance_m) {
        event = ServiceEvent::TakeOffComplete;
        complete(MobilityServiceMode::Hover, s);
      }
      break;
    }
    case MobilityServiceMode::Land: {
      if (has_bottom) {
        const double a = params_.landing_filter_alpha;
        filtered_bottom_m_ = filtered_bottom_m_
                                 ? a * *clearance.bottom_m + (1.0 - a) * *filtered_bottom_m_
                                 : *clearance.bottom_m;
      }
      filtered = filtered_bottom_m_;
      if (filtered && *filtered < params_.landed_clearance_m) {
        event = ServiceEvent::Landed;
        complete(MobilityServiceMode::Idle, s);
      }
      break;
    }
    case MobilityServiceMode::FlyTo: {
      if (!params_.complete_on_arrival) {
        break;
      }
      const double tol = params_.fly_to_tolerance_m;
      const bool xy_ok = (s.position.head<2>() - request_.target.head<2>()).norm() <= tol;
      bool z_ok = false;
      if (request_.target_z_frame == ZFrame::Odometry) {
        z_ok = std::abs(s.position.z() - request_.target.z()) <= tol;
      } else if (has_bottom) {
        z_ok = std::abs(*clearance.bottom_m - request_.target.z()) <= tol;
      }
      if (xy_ok && z_ok) {
        event = ServiceEvent::FlyToReached;
        complete(MobilityServiceMode::Hover, s);
      }
      break;
    }
    case MobilityServiceMode::DriveTo: {
      if (params_.complete_on_arrival &&
          (s.position.head<2>() - request_.target.head<2>()).norm() <=
              params_.drive_to_tolerance_m) {
        event = ServiceEvent::DriveToReached;
        complete(MobilityServiceMode::Idle, s);
      }
      break;
    }
    default:
      break;
  }

  ServiceOutput out = goalFor(s, clearance, planner_status);
  out.event = event;
  out.filtered_bottom_m = filtered;
  out.state_valid = true;

  const double period = 1.0 / params_.publish_rate_hz;
  const bool backwards = last_t_ && std::isfinite(t) && t < *last_t_;
  if (force_publish_ || !next_publish_t_ || !std::isfinite(t) || backwards ||
      t >= *next_publish_t_) {
    out.publish = true;
    force_publish_ = false;
    if (std::isfinite(t)) {
      // Keep the slots of the 30 Hz grid while the caller keeps up, so its jitter does not slow it.
      const bool on_grid =
          next_publish_t_ && !backwards && t >= *next_publish_t_ && t < *next_publish_t_ + period;
      next_publish_t_ = on_grid ? *next_publish_t_ + period : t + period;
    }
  }
  if (std::isfinite(t)) {
    last_t_ = t;
  }
  return out;
}

ServiceOutput MobilityServices::goalFor(const State& s, const Clearance& clearance,
                                        PlannerStatus planner_status) {
  ServiceOutput out;
  out.mode = mode_;
  out.mobility_mode = mobilityModeOf(mode_);
  const double z_now = s.position.z();
  const auto odometryGoal = [&](double x, double y) {
    out.goal = Goal::inOdometry(Vec3(x, y, zInOdometry(out.z, z_now, clearance)));
  };
  const auto bodyGoal = [&](double forward_m) {
    out.goal = Goal{Frame::GravityAlignedBody,
                    Vec3(forward_m, 0.0, zInOdometry(out.z, z_now, clearance) - z_now)};
  };

  switch (mode_) {
    case MobilityServiceMode::Idle:
      out.z = {ZFrame::Ground, 0.0, ControlMode::Position, 0.0};
      odometryGoal(hold_.position.x(), hold_.position.y());
      out.yaw_rad = hold_.yaw;
      break;
    case MobilityServiceMode::Hover:
      out.z = {ZFrame::Odometry, hold_.position.z(), ControlMode::Position, 0.0};
      odometryGoal(hold_.position.x(), hold_.position.y());
      out.yaw_rad = hold_.yaw;
      break;
    case MobilityServiceMode::TakeOff:
      out.z = {ZFrame::Ground, request_.takeoff_height_m.value_or(params_.takeoff_height_m),
               ControlMode::Position, 0.0};
      odometryGoal(hold_.position.x(), hold_.position.y());
      out.yaw_rad = hold_.yaw;
      break;
    case MobilityServiceMode::Land:
      out.z = {ZFrame::Ground, 0.0, ControlMode::Velocity, -params_.land_speed_mps};
      odometryGoal(hold_.position.x(), hold_.position.y());
      out.yaw_rad = hold_.yaw;
      break;
    case MobilityServiceMode::FlyTo:
      out.z = {request_.target_z_frame, request_.target.z(), ControlMode::Position, 0.0};
      odometryGoal(request_.target.x(), request_.target.y());
      break;
    case MobilityServiceMode::FlyForward: {
      const VerticalCommand cmd = vertical_.update(planner_status, clearance, z_now);
      out.z = cmd.z;
      out.vertical_state = cmd.state;
      bodyGoal(params_.fly_forward_distance_m);
      break;
    }
    case MobilityServiceMode::DriveTo:
      out.z = {ZFrame::Ground, 0.0, ControlMode::Position, 0.0};
      odometryGoal(request_.target.x(), request_.target.y());
      break;
    case MobilityServiceMode::DriveForward:
      out.z = {ZFrame::Ground, 0.0, ControlMode::Position, 0.0};
      bodyGoal(params_.drive_forward_distance_m);
      break;
  }
  return out;
}

}  // namespace burrow
