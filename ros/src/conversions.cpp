#include "burrow_ros/conversions.hpp"

#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "burrow/core/angles.hpp"
#include "burrow/core/transform.hpp"

#ifdef BURROW_ROS_HAS_CONTROL
#include "burrow/mobility/z_reference.hpp"
#endif

namespace burrow_ros {
namespace {

using burrow::Frame;
using sensor_msgs::PointField;

std::size_t sizeOf(std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
    case PointField::UINT8:
      return 1;
    case PointField::INT16:
    case PointField::UINT16:
      return 2;
    case PointField::INT32:
    case PointField::UINT32:
    case PointField::FLOAT32:
      return 4;
    case PointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

template <class T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

double readAs(const std::uint8_t* p, std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
      return load<std::int8_t>(p);
    case PointField::UINT8:
      return load<std::uint8_t>(p);
    case PointField::INT16:
      return load<std::int16_t>(p);
    case PointField::UINT16:
      return load<std::uint16_t>(p);
    case PointField::INT32:
      return load<std::int32_t>(p);
    case PointField::UINT32:
      return load<std::uint32_t>(p);
    case PointField::FLOAT32:
      return load<float>(p);
    case PointField::FLOAT64:
      return load<double>(p);
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

struct FieldRef {
  std::uint32_t offset{0};
  std::uint8_t datatype{0};
};

bool finite(const geometry_msgs::Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
bool finite(const geometry_msgs::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const geometry_msgs::Quaternion& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

void addField(sensor_msgs::PointCloud2& msg, const std::string& name, std::uint32_t offset,
              std::uint8_t datatype) {
  PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = datatype;
  f.count = 1;
  msg.fields.push_back(f);
}

geometry_msgs::Point point(const burrow::Vec3& v) {
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}
geometry_msgs::Point point(const burrow::Vec3f& v) {
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

std_msgs::ColorRGBA rgba(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

}  // namespace

const std::string& FrameNames::name(Frame frame) const {
  switch (frame) {
    case Frame::Sensor:
      return sensor;
    case Frame::Body:
      return body;
    case Frame::GravityAlignedBody:
      return stabilized;
    case Frame::Odometry:
      break;
  }
  return odom;
}

std::optional<Frame> FrameNames::frameOf(std::string_view frame_id) const {
  // tf2 frame ids carry no leading slash; tolerate the tf1 spelling.
  if (!frame_id.empty() && frame_id.front() == '/') {
    frame_id.remove_prefix(1);
  }
  if (frame_id == odom) return Frame::Odometry;
  if (frame_id == stabilized) return Frame::GravityAlignedBody;
  if (frame_id == body) return Frame::Body;
  if (frame_id == sensor) return Frame::Sensor;
  return std::nullopt;
}

ros::Time toRosTime(double t_s) {
  if (!std::isfinite(t_s) || t_s <= 0.0) {
    return ros::Time(0, 0);
  }
  return ros::Time(t_s);
}

Result<burrow::PointCloud> fromMessage(const sensor_msgs::PointCloud2& msg,
                                       const CloudOptions& options) {
  if (msg.header.stamp.isZero()) {
    return std::unexpected("cloud has no stamp (header.stamp is 0)");
  }
  if (msg.is_bigendian) {
    return std::unexpected("big-endian clouds are not supported");
  }
  std::optional<FieldRef> x, y, z, intensity, ring, return_type;
  for (const auto& f : msg.fields) {
    const std::size_t size = sizeOf(f.datatype);
    if (size == 0) {
      if (f.name == "x" || f.name == "y" || f.name == "z") {
        return std::unexpected("field '" + f.name + "' has unknown datatype " +
                               std::to_string(f.datatype));
      }
      continue;
    }
    if (static_cast<std::size_t>(f.offset) + size > msg.point_step) {
      return std::unexpected("field '" + f.name + "' at offset " + std::to_string(f.offset) +
                             " does not fit the point step " + std::to_string(msg.point_step));
    }
    const FieldRef ref{f.offset, f.datatype};
    if (f.name == "x")
      x = ref;
    else if (f.name == "y")
      y = ref;
    else if (f.name == "z")
      z = ref;
    else if (f.name == "intensity")
      intensity = ref;
    else if (f.name == "ring")
      ring = ref;
    else if (f.name == "return_type")
      return_type = ref;
  }
  if (!x || !y || !z) {
    std::string names;
    for (const auto& f : msg.fields) {
      names += (names.empty() ? "" : ", ") + f.name;
    }
    return std::unexpected(
        "cloud lacks x, y, z fields (has: " + (names.empty() ? std::string("none") : names) + ")");
  }
  const std::size_t count = static_cast<std::size_t>(msg.width) * msg.height;
  if (count == 0 && !options.allow_empty) {
    return std::unexpected("empty cloud (width * height = 0)");
  }
  if (count > 0 && msg.point_step == 0) {
    return std::unexpected("point step is 0");
  }
  if (msg.height > 1 && msg.row_step < static_cast<std::size_t>(msg.width) * msg.point_step) {
    return std::unexpected("row step " + std::to_string(msg.row_step) +
                           " shorter than width * point step");
  }
  const std::size_t row_step =
      msg.height > 1 ? msg.row_step : static_cast<std::size_t>(msg.width) * msg.point_step;
  const std::size_t needed =
      msg.height == 0
          ? 0
          : (msg.height - 1) * row_step + static_cast<std::size_t>(msg.width) * msg.point_step;
  if (msg.data.size() < needed) {
    return std::unexpected("data holds " + std::to_string(msg.data.size()) + " bytes, " +
                           std::to_string(needed) + " needed for " + std::to_string(count) +
                           " points");
  }
  burrow::PointCloud cloud;
  cloud.stamp = toSeconds(msg.header.stamp);
  cloud.frame = Frame::Sensor;
  cloud.points.resize(count);
  std::size_t i = 0;
  for (std::uint32_t r = 0; r < msg.height; ++r) {
    const std::uint8_t* row = msg.data.data() + r * row_step;
    for (std::uint32_t c = 0; c < msg.width; ++c, ++i) {
      const std::uint8_t* p = row + static_cast<std::size_t>(c) * msg.point_step;
      burrow::Point& q = cloud.points[i];
      q.x = static_cast<float>(readAs(p + x->offset, x->datatype));
      q.y = static_cast<float>(readAs(p + y->offset, y->datatype));
      q.z = static_cast<float>(readAs(p + z->offset, z->datatype));
      if (intensity)
        q.intensity = static_cast<float>(readAs(p + intensity->offset, intensity->datatype));
      if (ring) {
        const double v = readAs(p + ring->offset, ring->datatype);
        q.ring = v >= 0.0 && v <= 65535.0 ? static_cast<std::uint16_t>(v) : 0;
      }
      if (return_type) {
        const double v = readAs(p + return_type->offset, return_type->datatype);
        q.return_type = v >= 0.0 && v <= 3.0 ? static_cast<burrow::ReturnType>(static_cast<int>(v))
                                             : burrow::ReturnType::Single;
      }
      // NaN points (organised clouds) stay: the cloud processor drops them and counts them.
    }
  }
  return cloud;
}

void toMessage(const burrow::PointCloud& cloud, const std::string& frame_id,
               sensor_msgs::PointCloud2& msg) {
  msg.header.stamp = toRosTime(cloud.stamp);
  msg.header.frame_id = frame_id;
  msg.fields.clear();
  addField(msg, "x", 0, PointField::FLOAT32);
  addField(msg, "y", 4, PointField::FLOAT32);
  addField(msg, "z", 8, PointField::FLOAT32);
  addField(msg, "intensity", 12, PointField::FLOAT32);
  addField(msg, "ring", 16, PointField::UINT16);
  addField(msg, "return_type", 18, PointField::UINT8);
  msg.is_bigendian = false;
  msg.point_step = 20;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(cloud.points.size());
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = false;
  msg.data.assign(static_cast<std::size_t>(msg.row_step), 0);
  std::uint8_t* out = msg.data.data();
  for (const auto& p : cloud.points) {
    std::memcpy(out + 0, &p.x, 4);
    std::memcpy(out + 4, &p.y, 4);
    std::memcpy(out + 8, &p.z, 4);
    std::memcpy(out + 12, &p.intensity, 4);
    std::memcpy(out + 16, &p.ring, 2);
    out[18] = static_cast<std::uint8_t>(p.return_type);
    out += msg.point_step;
  }
}

void toMessage(const burrow::ProcessedCloud& cloud, const std::string& frame_id,
               sensor_msgs::PointCloud2& msg) {
  msg.header.stamp = toRosTime(cloud.stamp);
  msg.header.frame_id = frame_id;
  msg.fields.clear();
  addField(msg, "x", 0, PointField::FLOAT32);
  addField(msg, "y", 4, PointField::FLOAT32);
  addField(msg, "z", 8, PointField::FLOAT32);
  msg.is_bigendian = false;
  msg.point_step = 12;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(cloud.points.size());
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data.resize(static_cast<std::size_t>(msg.row_step));
  if (!cloud.points.empty()) {
    static_assert(sizeof(burrow::Vec3f) == 12);
    std::memcpy(msg.data.data(), cloud.points.data(), msg.data.size());
  }
}

Result<burrow::State> fromMessage(const nav_msgs::Odometry& msg, const FrameNames& frames) {
  if (msg.header.stamp.isZero()) {
    return std::unexpected("odometry has no stamp (header.stamp is 0)");
  }
  if (frames.frameOf(msg.header.frame_id) != Frame::Odometry) {
    return std::unexpected("odometry in frame '" + msg.header.frame_id + "', expected '" +
                           frames.odom + "'");
  }
  const auto& pose = msg.pose.pose;
  if (!finite(pose.position) || !finite(pose.orientation)) {
    return std::unexpected("odometry pose is not finite");
  }
  if (!finite(msg.twist.twist.linear) || !finite(msg.twist.twist.angular)) {
    return std::unexpected("odometry twist is not finite");
  }
  burrow::Quat q(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > 0.1) {
    return std::unexpected("odometry quaternion has norm " + std::to_string(norm) +
                           " (not a rotation)");
  }
  q.normalize();
  const burrow::Mat3 R = q.toRotationMatrix();
  const auto rpy = burrow::rollPitchYawFromRotation(R);
  burrow::State s;
  s.stamp = toSeconds(msg.header.stamp);
  s.position = {pose.position.x, pose.position.y, pose.position.z};
  s.roll = rpy.roll;
  s.pitch = rpy.pitch;
  s.yaw = rpy.yaw;
  const auto& v = msg.twist.twist.linear;
  const auto& w = msg.twist.twist.angular;
  s.velocity = R * burrow::Vec3(v.x, v.y, v.z);
  s.yaw_rate = (R * burrow::Vec3(w.x, w.y, w.z)).z();
  return s;
}

void toMessage(const burrow::State& state, const FrameNames& frames, nav_msgs::Odometry& msg) {
  msg.header.stamp = toRosTime(state.stamp);
  msg.header.frame_id = frames.odom;
  msg.child_frame_id = frames.body;
  const burrow::Mat3 R = burrow::rotationFromRollPitchYaw({state.roll, state.pitch, state.yaw});
  const burrow::Quat q(R);
  msg.pose.pose.position = point(state.position);
  msg.pose.pose.orientation.w = q.w();
  msg.pose.pose.orientation.x = q.x();
  msg.pose.pose.orientation.y = q.y();
  msg.pose.pose.orientation.z = q.z();
  const burrow::Vec3 v_body = R.transpose() * state.velocity;
  const burrow::Vec3 w_body = R.transpose() * burrow::Vec3(0.0, 0.0, state.yaw_rate);
  msg.twist.twist.linear.x = v_body.x();
  msg.twist.twist.linear.y = v_body.y();
  msg.twist.twist.linear.z = v_body.z();
  msg.twist.twist.angular.x = w_body.x();
  msg.twist.twist.angular.y = w_body.y();
  msg.twist.twist.angular.z = w_body.z();
}

Result<burrow::Goal> fromMessage(const geometry_msgs::PoseStamped& msg, const FrameNames& frames) {
  if (!finite(msg.pose.position)) {
    return std::unexpected("goal position is not finite");
  }
  const auto frame = frames.frameOf(msg.header.frame_id);
  const burrow::Vec3 p(msg.pose.position.x, msg.pose.position.y, msg.pose.position.z);
  if (frame == Frame::Odometry) {
    return burrow::Goal::inOdometry(p);
  }
  if (frame == Frame::GravityAlignedBody || frame == Frame::Body) {
    return burrow::Goal{Frame::GravityAlignedBody, p};
  }
  return std::unexpected("goal in frame '" + msg.header.frame_id + "', expected '" + frames.odom +
                         "', '" + frames.stabilized + "' or '" + frames.body + "'");
}

void toMessage(const burrow::Goal& goal, double stamp, const FrameNames& frames,
               geometry_msgs::PoseStamped& msg) {
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = frames.name(goal.frame);
  msg.pose.position = point(goal.position);
  msg.pose.orientation.w = 1.0;
  msg.pose.orientation.x = msg.pose.orientation.y = msg.pose.orientation.z = 0.0;
}

Result<double> fromMessage(const sensor_msgs::Range& msg) {
  if (!std::isfinite(msg.range)) {
    return std::unexpected("range is not finite (no return)");
  }
  if (msg.range < msg.min_range || msg.range > msg.max_range) {
    return std::unexpected("range " + std::to_string(msg.range) + " outside [" +
                           std::to_string(msg.min_range) + ", " + std::to_string(msg.max_range) +
                           "]");
  }
  return static_cast<double>(msg.range);
}

void toMessage(const burrow::PositionTarget& t, const FrameNames& frames,
               burrow_msgs::PositionTarget& msg) {
  using M = burrow_msgs::PositionTarget;
  msg.header.stamp = toRosTime(t.stamp);
  msg.header.frame_id = frames.name(t.xy_frame);
  msg.mobility_mode =
      t.mobility_mode == burrow::MobilityMode::Aerial ? M::MOBILITY_AERIAL : M::MOBILITY_GROUND;
  msg.xy_control =
      t.xy_control == burrow::ControlMode::Velocity ? M::CONTROL_VELOCITY : M::CONTROL_POSITION;
  msg.z_control =
      t.z_control == burrow::ControlMode::Velocity ? M::CONTROL_VELOCITY : M::CONTROL_POSITION;
  msg.xy_frame = t.xy_frame == Frame::Odometry ? M::FRAME_ODOMETRY : M::FRAME_GRAVITY_ALIGNED_BODY;
  switch (t.z_frame) {
    case burrow::ZFrame::Odometry:
      msg.z_frame = M::Z_ODOMETRY;
      break;
    case burrow::ZFrame::Body:
      msg.z_frame = M::Z_BODY;
      break;
    case burrow::ZFrame::Ground:
      msg.z_frame = M::Z_GROUND;
      break;
    case burrow::ZFrame::Ceiling:
      msg.z_frame = M::Z_CEILING;
      break;
  }
  msg.position = point(t.position);
  msg.velocity.x = t.velocity.x();
  msg.velocity.y = t.velocity.y();
  msg.velocity.z = t.velocity.z();
  msg.yaw = t.yaw;
  msg.yaw_rate = t.yaw_rate;
}

Result<burrow::PositionTarget> fromMessage(const burrow_msgs::PositionTarget& msg) {
  using M = burrow_msgs::PositionTarget;
  burrow::PositionTarget t;
  t.stamp = toSeconds(msg.header.stamp);
  if (msg.mobility_mode > M::MOBILITY_AERIAL || msg.xy_control > M::CONTROL_VELOCITY ||
      msg.z_control > M::CONTROL_VELOCITY || msg.xy_frame > M::FRAME_GRAVITY_ALIGNED_BODY ||
      msg.z_frame > M::Z_CEILING) {
    return std::unexpected("position target has an unknown mode, control or frame value");
  }
  t.mobility_mode = msg.mobility_mode == M::MOBILITY_AERIAL ? burrow::MobilityMode::Aerial
                                                            : burrow::MobilityMode::Ground;
  t.xy_control = msg.xy_control == M::CONTROL_VELOCITY ? burrow::ControlMode::Velocity
                                                       : burrow::ControlMode::Position;
  t.z_control = msg.z_control == M::CONTROL_VELOCITY ? burrow::ControlMode::Velocity
                                                     : burrow::ControlMode::Position;
  t.xy_frame = msg.xy_frame == M::FRAME_ODOMETRY ? Frame::Odometry : Frame::GravityAlignedBody;
  constexpr burrow::ZFrame kZ[] = {burrow::ZFrame::Odometry, burrow::ZFrame::Body,
                                   burrow::ZFrame::Ground, burrow::ZFrame::Ceiling};
  t.z_frame = kZ[msg.z_frame];
  t.position = {msg.position.x, msg.position.y, msg.position.z};
  t.velocity = {msg.velocity.x, msg.velocity.y, msg.velocity.z};
  t.yaw = msg.yaw;
  t.yaw_rate = msg.yaw_rate;
  const bool xy_ok =
      t.xy_control == burrow::ControlMode::Position
          ? std::isfinite(t.position.x()) && std::isfinite(t.position.y()) && std::isfinite(t.yaw)
          : std::isfinite(t.velocity.x()) && std::isfinite(t.velocity.y()) &&
                std::isfinite(t.yaw_rate);
  const bool z_ok = t.z_control == burrow::ControlMode::Position ? std::isfinite(t.position.z())
                                                                 : std::isfinite(t.velocity.z());
  if (!xy_ok || !z_ok) {
    return std::unexpected("position target has non-finite values in its controlled fields");
  }
  return t;
}

void toTwist(const burrow::PositionTarget& t, const burrow::State& latest, double horizon_s,
             double max_speed_mps, const FrameNames& frames, geometry_msgs::TwistStamped& msg) {
  msg.header.stamp = toRosTime(t.stamp);
  msg.header.frame_id = frames.stabilized;
  const double c = std::cos(latest.yaw);
  const double s = std::sin(latest.yaw);
  auto toBody = [&](const burrow::Vec3& v_odom) {
    return burrow::Vec3(c * v_odom.x() + s * v_odom.y(), -s * v_odom.x() + c * v_odom.y(),
                        v_odom.z());
  };
  const double horizon = horizon_s > 0.0 ? horizon_s : 1.0;
  burrow::Vec3 v = burrow::Vec3::Zero();
  double yaw_rate = 0.0;
  if (t.xy_control == burrow::ControlMode::Velocity) {
    const burrow::Vec3 vxy(t.velocity.x(), t.velocity.y(), 0.0);
    v = t.xy_frame == Frame::Odometry ? toBody(vxy) : vxy;
    yaw_rate = t.yaw_rate;
  } else {
    const burrow::Vec3 d = t.xy_frame == Frame::Odometry
                               ? toBody(burrow::Vec3(t.position.x() - latest.position.x(),
                                                     t.position.y() - latest.position.y(), 0.0))
                               : burrow::Vec3(t.position.x(), t.position.y(), 0.0);
    v = d / horizon;
    const double yaw_error =
        t.xy_frame == Frame::Odometry ? burrow::angleDifference(t.yaw, latest.yaw) : t.yaw;
    yaw_rate = yaw_error / horizon;
  }
  if (t.z_control == burrow::ControlMode::Velocity) {
    v.z() = t.velocity.z();
  } else if (t.z_frame == burrow::ZFrame::Odometry) {
    v.z() = (t.position.z() - latest.position.z()) / horizon;
  } else if (t.z_frame == burrow::ZFrame::Body) {
    v.z() = t.position.z() / horizon;
  }
  const double speed = std::hypot(v.x(), v.y());
  if (max_speed_mps > 0.0 && speed > max_speed_mps) {
    v.x() *= max_speed_mps / speed;
    v.y() *= max_speed_mps / speed;
  }
  msg.twist.linear.x = std::isfinite(v.x()) ? v.x() : 0.0;
  msg.twist.linear.y = std::isfinite(v.y()) ? v.y() : 0.0;
  msg.twist.linear.z = std::isfinite(v.z()) ? v.z() : 0.0;
  msg.twist.angular.x = 0.0;
  msg.twist.angular.y = 0.0;
  msg.twist.angular.z = std::isfinite(yaw_rate) ? yaw_rate : 0.0;
}

void toMessage(const burrow::PlanResult& plan, double stamp, std::string_view planner,
               const std::string& frame_id, burrow_msgs::PlannerStatus& msg) {
  using M = burrow_msgs::PlannerStatus;
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = frame_id;
  switch (plan.status) {
    case burrow::PlannerStatus::Waiting:
      msg.status = M::WAITING;
      break;
    case burrow::PlannerStatus::Running:
      msg.status = M::RUNNING;
      break;
    case burrow::PlannerStatus::Stuck:
      msg.status = M::STUCK;
      break;
  }
  msg.reason = plan.reason;
  msg.planner = std::string(planner);
  msg.selected = plan.selected ? static_cast<std::int32_t>(*plan.selected) : -1;
  msg.primitives = static_cast<std::uint32_t>(plan.primitives.primitives.size());
  msg.free = msg.near_collision = msg.collision = msg.infeasible = 0;
  for (const auto& e : plan.evaluations) {
    switch (e.classification) {
      case burrow::PrimitiveClass::Free:
        ++msg.free;
        break;
      case burrow::PrimitiveClass::NearCollision:
        ++msg.near_collision;
        break;
      case burrow::PrimitiveClass::Collision:
        ++msg.collision;
        break;
      case burrow::PrimitiveClass::Infeasible:
        ++msg.infeasible;
        break;
    }
  }
}

std_msgs::ColorRGBA colorOf(burrow::PrimitiveClass c) {
  switch (c) {
    case burrow::PrimitiveClass::Free:
      return rgba(0.1F, 0.3F, 1.0F, 0.8F);
    case burrow::PrimitiveClass::NearCollision:
      return rgba(1.0F, 0.6F, 0.0F, 0.8F);
    case burrow::PrimitiveClass::Collision:
      return rgba(1.0F, 0.0F, 0.0F, 0.8F);
    case burrow::PrimitiveClass::Infeasible:
      break;
  }
  return rgba(0.5F, 0.5F, 0.5F, 0.4F);
}

void toMarkers(const burrow::PlanResult& plan, double stamp, const std::string& frame_id,
               visualization_msgs::MarkerArray& msg) {
  using visualization_msgs::Marker;
  msg.markers.resize(3);
  for (auto& m : msg.markers) {
    m.header.stamp = toRosTime(stamp);
    m.header.frame_id = frame_id;
    m.pose.orientation.w = 1.0;
    m.points.clear();
    m.colors.clear();
  }
  Marker& all = msg.markers[0];
  all.ns = "primitives";
  all.id = 0;
  all.type = Marker::LINE_LIST;
  all.action = Marker::ADD;
  all.scale.x = 0.02;
  all.color = rgba(1.0F, 1.0F, 1.0F, 1.0F);
  const auto& set = plan.primitives;
  const std::size_t spp = set.samples_per_primitive;
  for (std::size_t i = 0; i < set.primitives.size(); ++i) {
    const auto cls = i < plan.evaluations.size() ? plan.evaluations[i].classification
                                                 : burrow::PrimitiveClass::Infeasible;
    const auto color = colorOf(cls);
    const burrow::Primitive& prim = set.primitives[i];
    if (spp == 0 || (i + 1) * spp > set.samples.size()) {
      continue;
    }
    // Each segment from the start through the samples.
    burrow::Vec3f prev = prim.trajectory.position(0.0).cast<float>();
    for (std::size_t k = 0; k < spp; ++k) {
      const burrow::Vec3f& cur = set.samples[i * spp + k];
      all.points.push_back(point(prev));
      all.points.push_back(point(cur));
      all.colors.push_back(color);
      all.colors.push_back(color);
      prev = cur;
    }
  }
  if (all.points.empty()) {
    all.action = Marker::DELETE;
  }

  Marker& sel = msg.markers[1];
  sel.ns = "selected";
  sel.id = 1;
  sel.type = Marker::LINE_STRIP;
  sel.scale.x = 0.06;
  sel.color = rgba(0.0F, 1.0F, 0.2F, 1.0F);
  sel.action = Marker::DELETE;
  if (plan.selected && *plan.selected < set.primitives.size() && spp > 0 &&
      (*plan.selected + 1) * spp <= set.samples.size()) {
    sel.action = Marker::ADD;
    sel.points.push_back(point(set.primitives[*plan.selected].trajectory.position(0.0)));
    for (std::size_t k = 0; k < spp; ++k) {
      sel.points.push_back(point(set.samples[*plan.selected * spp + k]));
    }
  }

  Marker& target = msg.markers[2];
  target.ns = "target";
  target.id = 2;
  target.type = Marker::SPHERE;
  target.scale.x = target.scale.y = target.scale.z = 0.15;
  target.color = rgba(0.0F, 1.0F, 0.2F, 1.0F);
  target.action = Marker::DELETE;
  if (plan.status != burrow::PlannerStatus::Waiting &&
      plan.target.xy_control == burrow::ControlMode::Position && plan.target.position.allFinite()) {
    target.action = Marker::ADD;
    target.pose.position = point(plan.target.position);
  }
}

void toMessage(const burrow::Transform3& T_a_b, double stamp, const std::string& parent,
               const std::string& child, geometry_msgs::TransformStamped& msg) {
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = parent;
  msg.child_frame_id = child;
  const burrow::Quat q(T_a_b.rotation());
  msg.transform.translation.x = T_a_b.translation().x();
  msg.transform.translation.y = T_a_b.translation().y();
  msg.transform.translation.z = T_a_b.translation().z();
  msg.transform.rotation.w = q.w();
  msg.transform.rotation.x = q.x();
  msg.transform.rotation.y = q.y();
  msg.transform.rotation.z = q.z();
}

void toMessage(double stamp, bool use_planner, burrow::MobilityServiceMode service_mode,
               burrow::MobilityMode mobility_mode, const burrow::Goal& goal,
               const std::optional<std::string>& stuck_reason, const FrameNames& frames,
               burrow_msgs::MissionStatus& msg) {
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = frames.odom;
  msg.use_planner = use_planner;
  msg.service_mode = std::string(burrow::toString(service_mode));
  msg.mobility_mode = std::string(burrow::toString(mobility_mode));
  msg.goal = point(goal.position);
  msg.goal_frame = frames.name(goal.frame);
  msg.stuck = stuck_reason.has_value();
  msg.stuck_reason = stuck_reason.value_or(std::string());
}

#ifdef BURROW_ROS_HAS_TERRAIN

std::int8_t toOccupancy(burrow::terrain::TerrainClass terrain_class) {
  using burrow::terrain::TerrainClass;
  switch (terrain_class) {
    case TerrainClass::Easy:
      return 0;
    case TerrainClass::Difficult:
      return 50;
    case TerrainClass::Untraversable:
      return 100;
    case TerrainClass::Unknown:
      break;
  }
  return -1;
}

Result<burrow::terrain::TerrainClass> terrainClassFromOccupancy(std::int8_t value) {
  using burrow::terrain::TerrainClass;
  switch (value) {
    case 0:
      return TerrainClass::Easy;
    case 50:
      return TerrainClass::Difficult;
    case 100:
      return TerrainClass::Untraversable;
    case -1:
      return TerrainClass::Unknown;
    default:
      return std::unexpected("occupancy " + std::to_string(value) +
                             " is not a terrain class (0, 50, 100 or -1)");
  }
}

void toMessage(const burrow::terrain::TerrainMap& map, double stamp, const std::string& frame_id,
               double origin_z_m, nav_msgs::OccupancyGrid& msg) {
  const auto& g = map.grid;
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = frame_id;
  msg.info.map_load_time = msg.header.stamp;
  msg.info.resolution = static_cast<float>(g.resolution_m);
  msg.info.width = g.cols;
  msg.info.height = g.rows;
  msg.info.origin.position.x = g.origin_x_m;
  msg.info.origin.position.y = g.origin_y_m;
  msg.info.origin.position.z = std::isfinite(origin_z_m) ? origin_z_m : 0.0;
  msg.info.origin.orientation.w = 1.0;
  msg.info.origin.orientation.x = msg.info.origin.orientation.y = msg.info.origin.orientation.z =
      0.0;
  const std::size_t n = g.cellCount();
  msg.data.assign(n, -1);
  for (std::size_t i = 0; i < n && i < map.cls.size(); ++i) {
    msg.data[i] = toOccupancy(map.cls[i]);
  }
}

void toMessage(const burrow::terrain::TerrainMap& map, double stamp, const std::string& frame_id,
               sensor_msgs::PointCloud2& msg) {
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = frame_id;
  msg.fields.clear();
  const char* names[] = {"x", "y", "z", "elevation", "roughness", "slope", "class", "cost"};
  std::uint32_t offset = 0;
  for (const char* name : names) {
    addField(msg, name, offset, PointField::FLOAT32);
    offset += 4;
  }
  msg.is_bigendian = false;
  msg.point_step = offset;
  msg.height = 1;
  msg.is_dense = false;
  msg.data.clear();
  const auto& g = map.grid;
  const auto at = [](const std::vector<float>& layer, std::size_t i) {
    return i < layer.size() ? layer[i] : std::numeric_limits<float>::quiet_NaN();
  };
  std::uint32_t count = 0;
  for (std::uint32_t row = 0; row < g.rows; ++row) {
    for (std::uint32_t col = 0; col < g.cols; ++col) {
      const std::size_t i = g.index(col, row);
      const float elevation = at(map.elevation_m, i);
      if (!std::isfinite(elevation)) {
        continue;  // no ground point in the cell
      }
      const burrow::Vec2 c = g.cellCentre(col, row);
      const float plane = at(map.plane_z_m, i);
      const float values[] = {
          static_cast<float>(c.x()),
          static_cast<float>(c.y()),
          std::isfinite(plane) ? plane : elevation,
          elevation,
          at(map.roughness_m2, i),
          at(map.slope_rad, i),
          static_cast<float>(i < map.cls.size() ? static_cast<int>(map.cls[i]) : 0),
          at(map.cost, i)};
      const std::size_t base = msg.data.size();
      msg.data.resize(base + msg.point_step);
      std::memcpy(msg.data.data() + base, values, sizeof values);
      ++count;
    }
  }
  msg.width = count;
  msg.row_step = msg.point_step * msg.width;
}

void toMessage(std::span<const burrow::PathNode> path, double stamp, const std::string& frame_id,
               nav_msgs::Path& msg) {
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = frame_id;
  msg.poses.resize(path.size());
  double yaw = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i + 1 < path.size()) {
      const burrow::Vec3 d = path[i + 1].position - path[i].position;
      if (d.head<2>().norm() > 1e-9) {
        yaw = std::atan2(d.y(), d.x());
      }
    }
    auto& pose = msg.poses[i];
    pose.header = msg.header;
    pose.pose.position = point(path[i].position);
    pose.pose.orientation.w = std::cos(0.5 * yaw);
    pose.pose.orientation.x = 0.0;
    pose.pose.orientation.y = 0.0;
    pose.pose.orientation.z = std::sin(0.5 * yaw);
  }
}

#endif

#ifdef BURROW_ROS_HAS_CONTROL

Result<burrow::vehicle::RigidBodyState> rigidBodyFromMessage(const nav_msgs::Odometry& msg,
                                                             const FrameNames& frames) {
  auto state = fromMessage(msg, frames);  // the same checks and rejections
  if (!state) {
    return std::unexpected(state.error());
  }
  const auto& o = msg.pose.pose.orientation;
  burrow::vehicle::RigidBodyState s;
  s.stamp_s = state->stamp;
  s.position_m = state->position;
  s.velocity_mps = state->velocity;
  s.attitude = burrow::Quat(o.w, o.x, o.y, o.z).normalized();
  const auto& w = msg.twist.twist.angular;
  s.angular_velocity_radps = burrow::Vec3(w.x, w.y, w.z);
  s.rotor_speed_radps.setZero();
  return s;
}

burrow::PositionTarget withControllerZ(const burrow::PositionTarget& target, double z_odom,
                                       const burrow::Clearance& clearance) {
  if (target.z_frame != burrow::ZFrame::Ground && target.z_frame != burrow::ZFrame::Ceiling) {
    return target;
  }
  burrow::PositionTarget t = target;
  if (t.z_control == burrow::ControlMode::Position) {
    const burrow::ZReference ref{target.z_frame, target.position.z(), burrow::ControlMode::Position,
                                 0.0};
    t.position.z() = burrow::zInOdometry(ref, z_odom, clearance);
  }
  t.z_frame = burrow::ZFrame::Odometry;
  return t;
}

void toMessage(const burrow::vehicle::RotorVector& speed_radps, double max_speed_radps,
               burrow::MobilityMode mode, bool safe_command, double stamp,
               const std::string& frame_id, burrow_msgs::RotorCommand& msg) {
  using M = burrow_msgs::RotorCommand;
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = frame_id;
  msg.mobility_mode =
      mode == burrow::MobilityMode::Aerial ? M::MOBILITY_AERIAL : M::MOBILITY_GROUND;
  msg.max_rotor_speed_radps = max_speed_radps;
  msg.safe_command = safe_command;
  for (int i = 0; i < 4; ++i) {
    const double w = std::isfinite(speed_radps[i]) ? std::max(0.0, speed_radps[i]) : 0.0;
    msg.rotor_speed_radps[i] = w;
    msg.throttle[i] = max_speed_radps > 0.0 ? std::clamp(w / max_speed_radps, 0.0, 1.0) : 0.0;
  }
}

std::string statusName(burrow::control::CommandStatus status) {
  using burrow::control::CommandStatus;
  switch (status) {
    case CommandStatus::Ok:
      return "ok";
    case CommandStatus::NonFiniteState:
      return "non_finite_state";
    case CommandStatus::NonFiniteTarget:
      return "non_finite_target";
    case CommandStatus::UnsupportedFrame:
      return "unsupported_frame";
    case CommandStatus::BadTimeStep:
      return "bad_time_step";
  }
  return "unknown";
}

std::string statusName(burrow::control::RollingStatus status) {
  using burrow::control::RollingStatus;
  switch (status) {
    case RollingStatus::Ok:
      return "ok";
    case RollingStatus::NonFiniteState:
      return "non_finite_state";
    case RollingStatus::NonFiniteTarget:
      return "non_finite_target";
    case RollingStatus::UnsupportedFrame:
      return "unsupported_frame";
    case RollingStatus::BadTimeStep:
      return "bad_time_step";
  }
  return "unknown";
}

void toMessage(const burrow::control::FlightCommand& command, burrow_msgs::ControllerStatus& msg) {
  msg.status = statusName(command.status);
  msg.reason = command.status == burrow::control::CommandStatus::Ok
                   ? std::string()
                   : std::string(burrow::control::toString(command.status));
  msg.velocity_setpoint.x = command.velocity_setpoint_mps.x();
  msg.velocity_setpoint.y = command.velocity_setpoint_mps.y();
  msg.velocity_setpoint.z = command.velocity_setpoint_mps.z();
  msg.collective_thrust_n = command.collective_thrust_n;
  msg.saturated = command.tilt_limited || command.thrust_limited;
}

void toMessage(const burrow::control::RollingCommand& command, burrow_msgs::ControllerStatus& msg) {
  msg.status = statusName(command.status);
  msg.reason = command.status == burrow::control::RollingStatus::Ok
                   ? std::string()
                   : std::string(burrow::control::toString(command.status));
  msg.velocity_setpoint.x = command.speed_setpoint_mps;
  msg.velocity_setpoint.y = 0.0;
  msg.velocity_setpoint.z = 0.0;
  msg.collective_thrust_n = command.collective_thrust_n;
  msg.saturated = command.pitch_limited;
}

#endif

#ifdef BURROW_ROS_HAS_EXPLORATION

Result<double> energyFromMessage(const sensor_msgs::BatteryState& msg, double capacity_j) {
  if (!msg.present) {
    return std::unexpected("battery not present");
  }
  if (std::isfinite(msg.percentage) && msg.percentage >= 0.0F && msg.percentage <= 1.0F &&
      std::isfinite(capacity_j) && capacity_j > 0.0) {
    return static_cast<double>(msg.percentage) * capacity_j;
  }
  if (std::isfinite(msg.charge) && std::isfinite(msg.voltage) && msg.charge >= 0.0F &&
      msg.voltage >= 0.0F) {
    return static_cast<double>(msg.charge) * static_cast<double>(msg.voltage) * 3600.0;
  }
  return std::unexpected(
      "battery state has neither a percentage in [0, 1] nor a charge and "
      "voltage (percentage " +
      std::to_string(msg.percentage) + ", charge " + std::to_string(msg.charge) + " Ah, voltage " +
      std::to_string(msg.voltage) + " V)");
}

std_msgs::ColorRGBA colorOf(const burrow::exploration::ScoredFrontier& frontier, bool goal) {
  if (goal) {
    return rgba(0.0F, 1.0F, 0.2F, 0.9F);
  }
  if (!frontier.reachable) {
    return rgba(0.5F, 0.5F, 0.5F, 0.5F);
  }
  if (frontier.affordable) {
    return rgba(0.1F, 0.4F, 1.0F, 0.8F);
  }
  return rgba(1.0F, 0.6F, 0.0F, 0.8F);
}

void toMarkers(const burrow::exploration::ReplanResult& replan, const burrow::VoxelGrid3& grid,
               const std::optional<burrow::Vec3>& goal_odom, const burrow::Vec3& base_odom,
               double stamp, const std::string& frame_id, visualization_msgs::MarkerArray& msg) {
  using visualization_msgs::Marker;
  msg.markers.resize(4);
  for (auto& m : msg.markers) {
    m.header.stamp = toRosTime(stamp);
    m.header.frame_id = frame_id;
    m.pose = geometry_msgs::Pose();
    m.pose.orientation.w = 1.0;
    m.points.clear();
    m.colors.clear();
    m.action = Marker::ADD;
  }
  const double res = grid.empty() ? 0.4 : grid.resolution();
  Marker& cells = msg.markers[0];
  cells.ns = "frontier_cells";
  cells.id = 0;
  cells.type = Marker::CUBE_LIST;
  cells.scale.x = cells.scale.y = cells.scale.z = 0.9 * res;
  cells.color = rgba(1.0F, 1.0F, 1.0F, 1.0F);
  Marker& goals = msg.markers[1];
  goals.ns = "frontier_goals";
  goals.id = 1;
  goals.type = Marker::SPHERE_LIST;
  goals.scale.x = goals.scale.y = goals.scale.z = 2.0 * res;
  goals.color = rgba(1.0F, 1.0F, 1.0F, 1.0F);
  for (std::size_t i = 0; i < replan.frontiers.size(); ++i) {
    const auto& f = replan.frontiers[i];
    const auto color = colorOf(f, replan.best == i);
    for (const std::uint32_t c : f.cluster.cells) {
      if (c >= grid.size()) {
        continue;  // not this grid's cell
      }
      cells.points.push_back(point(grid.center(grid.unlinear(c))));
      cells.colors.push_back(color);
    }
    if (f.cluster.goal_odom.allFinite()) {
      goals.points.push_back(point(f.cluster.goal_odom));
      goals.colors.push_back(color);
    }
  }
  if (cells.points.empty()) {
    cells.action = Marker::DELETE;
  }
  if (goals.points.empty()) {
    goals.action = Marker::DELETE;
  }
  Marker& goal = msg.markers[2];
  goal.ns = "mission_goal";
  goal.id = 2;
  goal.type = Marker::SPHERE;
  goal.scale.x = goal.scale.y = goal.scale.z = 0.5;
  goal.color = rgba(0.0F, 1.0F, 0.2F, 1.0F);
  goal.action = Marker::DELETE;
  if (goal_odom && goal_odom->allFinite()) {
    goal.action = Marker::ADD;
    goal.pose.position = point(*goal_odom);
  }
  Marker& base = msg.markers[3];
  base.ns = "base";
  base.id = 3;
  base.type = Marker::CUBE;
  base.scale.x = base.scale.y = 0.6;
  base.scale.z = 0.1;
  base.color = rgba(1.0F, 1.0F, 0.0F, 0.9F);
  if (base_odom.allFinite()) {
    base.pose.position = point(base_odom);
  } else {
    base.action = Marker::DELETE;
  }
}

void toMessage(const burrow::exploration::MissionOutput& out,
               const burrow::exploration::Explorer& explorer, double energy_left_j, double stamp,
               const std::string& frame_id, burrow_msgs::ExplorationStatus& msg) {
  namespace ex = burrow::exploration;
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = frame_id;
  msg.behaviour = std::string(ex::toString(out.state));
  msg.outcome = std::string(ex::toString(out.outcome));
  msg.return_reason = std::string(ex::toString(explorer.mission().returnReason()));
  const ex::ReplanResult& r = explorer.lastReplan();
  msg.replan_status = std::string(ex::toString(r.status));
  msg.has_goal = out.goal_odom.has_value();
  msg.goal = point(out.goal_odom.value_or(burrow::Vec3::Zero()));
  msg.goal_mode = std::string(burrow::toString(out.mode));
  msg.clusters = static_cast<std::uint32_t>(r.frontiers.size());
  msg.frontier_cells =
      static_cast<std::uint32_t>(explorer.map().frontiers().frontierCells().size());
  msg.energy_left_j = energy_left_j;
  msg.energy_home_j = r.energy_home_j;
  msg.known_volume_m3 = explorer.map().knownVolumeM3();
  msg.map_trusted = explorer.map().trusted();
  const auto& log = explorer.mission().transitions();
  msg.last_transition.clear();
  if (!log.empty()) {
    const auto& t = log.back();
    msg.last_transition = std::string(ex::toString(t.from)) + " -> " +
                          std::string(ex::toString(t.to)) + ": " + t.reason;
  }
}

#endif

Result<double> checkStamp(double stamp, double now, double max_age_s) {
  if (!std::isfinite(stamp) || stamp <= 0.0) {
    return std::unexpected("no valid stamp");
  }
  const double age = now - stamp;
  if (max_age_s > 0.0 && age > max_age_s) {
    return std::unexpected("stale: " + std::to_string(age) + " s old (limit " +
                           std::to_string(max_age_s) + " s)");
  }
  if (max_age_s > 0.0 && age < -max_age_s) {
    return std::unexpected("stamp " + std::to_string(-age) + " s in the future");
  }
  return age;
}

}  // namespace burrow_ros
