// Converters: round trips and malformed messages (rejected with a reason, never a crash).

#include "burrow_ros/conversions.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "burrow/core/transform.hpp"
#ifdef BURROW_ROS_HAS_TERRAIN
#include "burrow/terrain/terrain_mapper.hpp"
#endif
#ifdef BURROW_ROS_HAS_CONTROL
#include "burrow/control/flight_controller.hpp"
#include "burrow/control/rolling_controller.hpp"
#endif
#ifdef BURROW_ROS_HAS_EXPLORATION
#include "burrow/exploration/explorer.hpp"
#endif

namespace {

using burrow_ros::fromMessage;
using burrow_ros::toMessage;

burrow::PointCloud makeCloud(std::size_t n) {
  burrow::PointCloud c;
  c.stamp = 12.5;
  for (std::size_t i = 0; i < n; ++i) {
    burrow::Point p;
    p.x = 1.0F + static_cast<float>(i);
    p.y = -0.5F * static_cast<float>(i);
    p.z = 0.25F;
    p.intensity = 40.0F + static_cast<float>(i);
    p.ring = static_cast<std::uint16_t>(i % 16);
    p.return_type = burrow::ReturnType::Last;
    c.points.push_back(p);
  }
  return c;
}

TEST(CloudConversion, RoundTripKeepsEveryField) {
  const auto cloud = makeCloud(37);
  sensor_msgs::PointCloud2 msg;
  toMessage(cloud, "velodyne", msg);
  EXPECT_EQ(msg.header.frame_id, "velodyne");
  const auto back = fromMessage(msg);
  ASSERT_TRUE(back) << back.error();
  ASSERT_EQ(back->size(), cloud.size());
  EXPECT_NEAR(back->stamp, cloud.stamp, 1e-9);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(back->points[i].x, cloud.points[i].x);
    EXPECT_EQ(back->points[i].y, cloud.points[i].y);
    EXPECT_EQ(back->points[i].z, cloud.points[i].z);
    EXPECT_EQ(back->points[i].intensity, cloud.points[i].intensity);
    EXPECT_EQ(back->points[i].ring, cloud.points[i].ring);
    EXPECT_EQ(back->points[i].return_type, burrow::ReturnType::Last);
  }
}

// The velodyne_pointcloud driver's layout: x y z (float32) pad intensity (float32) ring (uint16),
// point step 32, organised (height 16).
TEST(CloudConversion, ReadsTheVelodyneDriverLayout) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = ros::Time(3.0);
  msg.height = 2;
  msg.width = 3;
  msg.point_step = 32;
  msg.row_step = 96;
  auto field = [&](const char* name, std::uint32_t off, std::uint8_t type) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = off;
    f.datatype = type;
    f.count = 1;
    msg.fields.push_back(f);
  };
  field("x", 0, sensor_msgs::PointField::FLOAT32);
  field("y", 4, sensor_msgs::PointField::FLOAT32);
  field("z", 8, sensor_msgs::PointField::FLOAT32);
  field("intensity", 16, sensor_msgs::PointField::FLOAT32);
  field("ring", 20, sensor_msgs::PointField::UINT16);
  msg.data.assign(192, 0);
  for (int i = 0; i < 6; ++i) {
    const float x = static_cast<float>(i) + 0.5F;
    const std::uint16_t ring = static_cast<std::uint16_t>(i * 2);
    std::memcpy(&msg.data[i * 32], &x, 4);
    std::memcpy(&msg.data[i * 32 + 20], &ring, 2);
  }
  const auto c = fromMessage(msg);
  ASSERT_TRUE(c) << c.error();
  ASSERT_EQ(c->size(), 6U);
  EXPECT_FLOAT_EQ(c->points[5].x, 5.5F);
  EXPECT_EQ(c->points[5].ring, 10);
}

TEST(CloudConversion, RejectsMalformedClouds) {
  sensor_msgs::PointCloud2 good;
  toMessage(makeCloud(4), "velodyne", good);

  auto expectRejected = [](const sensor_msgs::PointCloud2& m, const char* what) {
    const auto r = fromMessage(m);
    ASSERT_FALSE(r) << what;
    EXPECT_FALSE(r.error().empty()) << what;
  };
  {
    auto m = good;
    m.fields.erase(m.fields.begin() + 1);  // no y
    expectRejected(m, "missing y field");
  }
  {
    auto m = good;
    m.fields.clear();
    expectRejected(m, "no fields");
  }
  {
    auto m = good;
    m.data.resize(m.data.size() - 1);
    expectRejected(m, "truncated data");
  }
  {
    auto m = good;
    m.fields[2].offset = 18;  // z straddles the point step
    expectRejected(m, "field outside point step");
  }
  {
    auto m = good;
    m.fields[0].datatype = 42;
    expectRejected(m, "unknown datatype");
  }
  {
    auto m = good;
    m.is_bigendian = true;
    expectRejected(m, "big endian");
  }
  {
    auto m = good;
    m.header.stamp = ros::Time(0, 0);
    expectRejected(m, "zero stamp");
  }
  {
    auto m = good;
    m.point_step = 0;
    expectRejected(m, "zero point step");
  }
  {
    sensor_msgs::PointCloud2 empty;
    toMessage(makeCloud(0), "velodyne", empty);
    expectRejected(empty, "empty cloud");
    EXPECT_TRUE(fromMessage(empty, burrow_ros::CloudOptions{.allow_empty = true}));
  }
  {
    sensor_msgs::PointCloud2 garbage;  // default-constructed
    garbage.header.stamp = ros::Time(1.0);
    garbage.width = 1000000;
    garbage.height = 1000000;
    expectRejected(garbage, "huge size without fields");
  }
}

TEST(CloudConversion, NanPointsAreKeptForTheProcessorToDrop) {
  auto cloud = makeCloud(3);
  cloud.points[1].x = std::numeric_limits<float>::quiet_NaN();
  sensor_msgs::PointCloud2 msg;
  toMessage(cloud, "velodyne", msg);
  const auto back = fromMessage(msg);
  ASSERT_TRUE(back);
  EXPECT_TRUE(std::isnan(back->points[1].x));
}

burrow::State makeState() {
  burrow::State s;
  s.stamp = 4.25;
  s.position = {1.0, -2.0, 0.5};
  s.roll = 0.1;
  s.pitch = -0.2;
  s.yaw = 2.5;
  s.velocity = {0.4, 0.3, -0.1};
  s.yaw_rate = 0.3;
  return s;
}

TEST(OdometryConversion, RoundTrip) {
  const burrow_ros::FrameNames frames;
  const auto s = makeState();
  nav_msgs::Odometry msg;
  toMessage(s, frames, msg);
  EXPECT_EQ(msg.header.frame_id, "odom");
  EXPECT_EQ(msg.child_frame_id, "base_link");
  const auto back = fromMessage(msg, frames);
  ASSERT_TRUE(back) << back.error();
  EXPECT_NEAR(back->stamp, s.stamp, 1e-9);
  EXPECT_TRUE(back->position.isApprox(s.position));
  EXPECT_NEAR(back->roll, s.roll, 1e-9);
  EXPECT_NEAR(back->pitch, s.pitch, 1e-9);
  EXPECT_NEAR(back->yaw, s.yaw, 1e-9);
  EXPECT_TRUE(back->velocity.isApprox(s.velocity, 1e-9));
  EXPECT_NEAR(back->yaw_rate, s.yaw_rate, 1e-9);
}

TEST(OdometryConversion, RejectsNanPosesWrongFramesAndMissingStamps) {
  const burrow_ros::FrameNames frames;
  nav_msgs::Odometry good;
  toMessage(makeState(), frames, good);
  {
    auto m = good;
    m.pose.pose.position.x = std::numeric_limits<double>::quiet_NaN();
    const auto r = fromMessage(m, frames);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("not finite"), std::string::npos);
  }
  {
    auto m = good;
    m.pose.pose.orientation.w = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(fromMessage(m, frames));
  }
  {
    auto m = good;
    m.twist.twist.angular.z = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(fromMessage(m, frames));
  }
  {
    auto m = good;
    m.pose.pose.orientation.x = m.pose.pose.orientation.y = m.pose.pose.orientation.z = 0.0;
    m.pose.pose.orientation.w = 0.0;  // zero quaternion
    EXPECT_FALSE(fromMessage(m, frames));
  }
  {
    auto m = good;
    m.header.frame_id = "map";
    const auto r = fromMessage(m, frames);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("map"), std::string::npos);
  }
  {
    auto m = good;
    m.header.stamp = ros::Time(0, 0);
    EXPECT_FALSE(fromMessage(m, frames));
  }
}

TEST(GoalConversion, OdometryAndBodyFrames) {
  const burrow_ros::FrameNames frames;
  geometry_msgs::PoseStamped msg;
  msg.pose.position.x = 3.0;
  msg.header.frame_id = "odom";
  auto g = fromMessage(msg, frames);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->frame, burrow::Frame::Odometry);
  msg.header.frame_id = "base_link";
  g = fromMessage(msg, frames);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->frame, burrow::Frame::GravityAlignedBody);
  msg.header.frame_id = "base_stabilized";
  EXPECT_TRUE(fromMessage(msg, frames));
  msg.header.frame_id = "velodyne";
  EXPECT_FALSE(fromMessage(msg, frames));
  msg.header.frame_id = "odom";
  msg.pose.position.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fromMessage(msg, frames));
}

TEST(RangeConversion, OutOfRangeIsUnknown) {
  sensor_msgs::Range r;
  r.min_range = 0.05F;
  r.max_range = 4.0F;
  r.range = 1.5F;
  ASSERT_TRUE(fromMessage(r));
  EXPECT_FLOAT_EQ(static_cast<float>(*fromMessage(r)), 1.5F);
  r.range = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(fromMessage(r));
  r.range = 5.0F;
  EXPECT_FALSE(fromMessage(r));
  r.range = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(fromMessage(r));
}

TEST(PositionTargetConversion, RoundTripAndBadEnums) {
  const burrow_ros::FrameNames frames;
  burrow::PositionTarget t;
  t.stamp = 7.0;
  t.mobility_mode = burrow::MobilityMode::Aerial;
  t.xy_control = burrow::ControlMode::Velocity;
  t.xy_frame = burrow::Frame::GravityAlignedBody;
  t.z_frame = burrow::ZFrame::Ground;
  t.position = {1, 2, 1.2};
  t.velocity = {0.5, -0.1, 0.0};
  t.yaw_rate = 0.2;
  burrow_msgs::PositionTarget msg;
  toMessage(t, frames, msg);
  EXPECT_EQ(msg.header.frame_id, "base_stabilized");
  const auto back = fromMessage(msg);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->mobility_mode, t.mobility_mode);
  EXPECT_EQ(back->xy_control, t.xy_control);
  EXPECT_EQ(back->xy_frame, t.xy_frame);
  EXPECT_EQ(back->z_frame, t.z_frame);
  EXPECT_TRUE(back->velocity.isApprox(t.velocity));
  msg.z_frame = 9;
  EXPECT_FALSE(fromMessage(msg));
  msg.z_frame = burrow_msgs::PositionTarget::Z_GROUND;
  msg.velocity.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fromMessage(msg));
}

TEST(TwistConversion, PositionTargetBecomesABodyFrameVelocity) {
  const burrow_ros::FrameNames frames;
  burrow::State s;
  s.yaw = M_PI / 2;  // facing +y
  burrow::PositionTarget t;
  t.position = {0.0, 2.0, 0.0};  // 2 m ahead
  t.yaw = M_PI / 2;
  geometry_msgs::TwistStamped twist;
  burrow_ros::toTwist(t, s, 2.0, 1.5, frames, twist);
  EXPECT_EQ(twist.header.frame_id, "base_stabilized");
  EXPECT_NEAR(twist.twist.linear.x, 1.0, 1e-9);
  EXPECT_NEAR(twist.twist.linear.y, 0.0, 1e-9);
  EXPECT_NEAR(twist.twist.angular.z, 0.0, 1e-9);
  t.position = {0.0, 20.0, 0.0};
  burrow_ros::toTwist(t, s, 2.0, 1.5, frames, twist);
  EXPECT_NEAR(twist.twist.linear.x, 1.5, 1e-9);  // clamped
}

TEST(MarkerConversion, ColoursByClassAndSelectedPrimitive) {
  burrow::PlanResult plan;
  plan.status = burrow::PlannerStatus::Running;
  plan.primitives.samples_per_primitive = 2;
  for (int i = 0; i < 2; ++i) {
    burrow::Primitive p;
    p.trajectory = burrow::Trajectory3::fromBoundary(
        burrow::Vec3::Zero(), burrow::Vec3::Zero(), burrow::Vec3::Zero(), burrow::Vec3(2, i, 0),
        burrow::Vec3::Zero(), burrow::Vec3::Zero(), 2.0);
    plan.primitives.primitives.push_back(p);
    plan.primitives.samples.emplace_back(1.0F, 0.5F * i, 0.0F);
    plan.primitives.samples.emplace_back(2.0F, 1.0F * i, 0.0F);
  }
  plan.evaluations.resize(2);
  plan.evaluations[0].classification = burrow::PrimitiveClass::Free;
  plan.evaluations[1].classification = burrow::PrimitiveClass::Collision;
  plan.selected = 0;
  visualization_msgs::MarkerArray msg;
  burrow_ros::toMarkers(plan, 5.0, "odom", msg);
  ASSERT_EQ(msg.markers.size(), 3U);
  const auto& all = msg.markers[0];
  EXPECT_EQ(all.header.frame_id, "odom");
  ASSERT_EQ(all.points.size(), 8U);  // 2 primitives x 2 segments x 2 ends
  ASSERT_EQ(all.colors.size(), all.points.size());
  EXPECT_GT(all.colors[0].b, 0.9F);  // free: blue
  EXPECT_LT(all.colors[0].r, 0.2F);
  EXPECT_GT(all.colors[4].r, 0.9F);  // collision: red
  EXPECT_LT(all.colors[4].b, 0.1F);
  EXPECT_EQ(msg.markers[1].action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(msg.markers[1].points.size(), 3U);
  plan.selected.reset();
  burrow_ros::toMarkers(plan, 5.0, "odom", msg);
  EXPECT_EQ(msg.markers[1].action, visualization_msgs::Marker::DELETE);
}

TEST(StampCheck, StaleAndFutureStampsAreRejected) {
  EXPECT_TRUE(burrow_ros::checkStamp(10.0, 10.2, 0.5));
  EXPECT_FALSE(burrow_ros::checkStamp(10.0, 11.0, 0.5));
  EXPECT_FALSE(burrow_ros::checkStamp(12.0, 11.0, 0.5));
  EXPECT_FALSE(burrow_ros::checkStamp(0.0, 11.0, 0.5));
  EXPECT_FALSE(burrow_ros::checkStamp(std::nan(""), 11.0, 0.5));
  EXPECT_TRUE(burrow_ros::checkStamp(1.0, 1000.0, 0.0));  // disabled
}

TEST(MissionStatusConversion, CarriesTheDecisionOfTheCycle) {
  const burrow_ros::FrameNames frames;
  burrow_msgs::MissionStatus msg;
  toMessage(7.5, true, burrow::MobilityServiceMode::FlyTo, burrow::MobilityMode::Aerial,
            burrow::Goal::inOdometry(burrow::Vec3(3.0, -1.0, 1.5)), std::nullopt, frames, msg);
  EXPECT_DOUBLE_EQ(msg.header.stamp.toSec(), 7.5);
  EXPECT_EQ(msg.header.frame_id, "odom");
  EXPECT_TRUE(msg.use_planner);
  EXPECT_EQ(msg.service_mode, "fly_to");
  EXPECT_EQ(msg.mobility_mode, "aerial");
  EXPECT_EQ(msg.goal_frame, "odom");
  EXPECT_DOUBLE_EQ(msg.goal.x, 3.0);
  EXPECT_DOUBLE_EQ(msg.goal.y, -1.0);
  EXPECT_DOUBLE_EQ(msg.goal.z, 1.5);
  EXPECT_FALSE(msg.stuck);
  EXPECT_TRUE(msg.stuck_reason.empty());
  toMessage(8.0, false, burrow::MobilityServiceMode::TakeOff, burrow::MobilityMode::Aerial,
            burrow::Goal::wallFollowing(), std::string("hybrid client: top clearance"), frames,
            msg);
  EXPECT_FALSE(msg.use_planner);
  EXPECT_EQ(msg.service_mode, "take_off");
  EXPECT_EQ(msg.goal_frame, "base_stabilized");
  EXPECT_TRUE(msg.stuck);
  EXPECT_EQ(msg.stuck_reason, "hybrid client: top clearance");
}

#ifdef BURROW_ROS_HAS_TERRAIN

using burrow::terrain::TerrainClass;

TEST(TerrainConversion, ClassesMapToOccupancyValuesAndBack) {
  EXPECT_EQ(burrow_ros::toOccupancy(TerrainClass::Easy), 0);
  EXPECT_EQ(burrow_ros::toOccupancy(TerrainClass::Difficult), 50);
  EXPECT_EQ(burrow_ros::toOccupancy(TerrainClass::Untraversable), 100);
  EXPECT_EQ(burrow_ros::toOccupancy(TerrainClass::Unknown), -1);
  for (const auto c : {TerrainClass::Unknown, TerrainClass::Easy, TerrainClass::Difficult,
                       TerrainClass::Untraversable}) {
    const auto back = burrow_ros::terrainClassFromOccupancy(burrow_ros::toOccupancy(c));
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(*back, c);
  }
  for (const std::int8_t v : {1, 49, 99, -2, 127}) {
    const auto bad = burrow_ros::terrainClassFromOccupancy(v);
    ASSERT_FALSE(bad) << int{v};
    EXPECT_NE(bad.error().find(std::to_string(v)), std::string::npos) << bad.error();
  }
}

/// A 4 x 3 map at 0.5 m from (-1, 2): one cell of each class, the rest without points.
burrow::terrain::TerrainMap smallMap() {
  burrow::terrain::GridSpec spec;
  spec.resolution_m = 0.5;
  spec.origin_x_m = -1.0;
  spec.origin_y_m = 2.0;
  spec.cols = 4;
  spec.rows = 3;
  burrow::terrain::TerrainMap map;
  map.reset(spec);
  const auto set = [&](std::uint32_t col, std::uint32_t row, TerrainClass c, float z, bool plane,
                       float cost) {
    const std::size_t i = spec.index(col, row);
    map.cls[i] = c;
    map.count[i] = 10;
    map.elevation_m[i] = z;
    if (plane) {
      map.plane_z_m[i] = z + 0.01F;
      map.roughness_m2[i] = 1e-4F;
      map.slope_rad[i] = 0.1F;
    }
    map.cost[i] = cost;
  };
  set(0, 0, TerrainClass::Easy, 0.1F, true, 0.0F);
  set(3, 0, TerrainClass::Difficult, 0.2F, true, 0.5F);
  set(1, 2, TerrainClass::Untraversable, 0.6F, true, burrow::terrain::kUntraversableCost);
  set(2, 1, TerrainClass::Unknown, 0.3F, false, std::numeric_limits<float>::quiet_NaN());
  return map;
}

TEST(TerrainConversion, OccupancyGridHasTheMapsCellsRowMajorFromTheMinCorner) {
  const auto map = smallMap();
  nav_msgs::OccupancyGrid msg;
  toMessage(map, 4.0, "odom", -0.25, msg);
  EXPECT_EQ(msg.header.frame_id, "odom");
  EXPECT_DOUBLE_EQ(msg.header.stamp.toSec(), 4.0);
  EXPECT_FLOAT_EQ(msg.info.resolution, 0.5F);
  EXPECT_EQ(msg.info.width, 4U);
  EXPECT_EQ(msg.info.height, 3U);
  EXPECT_DOUBLE_EQ(msg.info.origin.position.x, -1.0);
  EXPECT_DOUBLE_EQ(msg.info.origin.position.y, 2.0);
  EXPECT_DOUBLE_EQ(msg.info.origin.position.z, -0.25);
  EXPECT_DOUBLE_EQ(msg.info.origin.orientation.w, 1.0);
  ASSERT_EQ(msg.data.size(), 12U);
  // OccupancyGrid: index = row * width + col, (col, row) = (0, 0) at the origin.
  EXPECT_EQ(msg.data[0 * 4 + 0], 0);
  EXPECT_EQ(msg.data[0 * 4 + 3], 50);
  EXPECT_EQ(msg.data[2 * 4 + 1], 100);
  EXPECT_EQ(msg.data[1 * 4 + 2], -1);
  EXPECT_EQ(std::count(msg.data.begin(), msg.data.end(), -1), 12 - 3);
  // A cell's centre maps back to the same cell through the message's geometry.
  const auto& g = map.grid;
  const burrow::Vec2 c = g.cellCentre(1, 2);
  const auto col = static_cast<int>(std::floor((c.x() - msg.info.origin.position.x) / 0.5));
  const auto row = static_cast<int>(std::floor((c.y() - msg.info.origin.position.y) / 0.5));
  EXPECT_EQ(msg.data[row * 4 + col], 100);
  toMessage(map, 4.0, "odom", std::nan(""), msg);
  EXPECT_DOUBLE_EQ(msg.info.origin.position.z, 0.0);
}

TEST(TerrainConversion, CellsCloudHasOnePointPerCellWithGroundPoints) {
  const auto map = smallMap();
  sensor_msgs::PointCloud2 msg;
  toMessage(map, 4.0, "odom", msg);
  EXPECT_EQ(msg.header.frame_id, "odom");
  ASSERT_EQ(msg.fields.size(), 8U);
  EXPECT_EQ(msg.point_step, 32U);
  EXPECT_EQ(msg.height, 1U);
  ASSERT_EQ(msg.width, 4U);
  ASSERT_EQ(msg.data.size(), 4U * 32U);
  EXPECT_EQ(msg.row_step, 4U * 32U);
  // The xyz fields read like any cloud.
  const auto xyz = fromMessage(msg);
  ASSERT_TRUE(xyz) << xyz.error();
  ASSERT_EQ(xyz->size(), 4U);
  std::map<int, std::array<float, 8>> by_class;
  for (std::uint32_t i = 0; i < msg.width; ++i) {
    std::array<float, 8> v{};
    std::memcpy(v.data(), msg.data.data() + i * msg.point_step, 32);
    by_class[static_cast<int>(v[6])] = v;
  }
  ASSERT_EQ(by_class.size(), 4U);
  const auto& easy = by_class.at(1);
  EXPECT_FLOAT_EQ(easy[0], -0.75F);  // centre of (0, 0)
  EXPECT_FLOAT_EQ(easy[1], 2.25F);
  EXPECT_FLOAT_EQ(easy[2], 0.11F);  // the plane
  EXPECT_FLOAT_EQ(easy[3], 0.1F);   // the mean elevation
  EXPECT_FLOAT_EQ(easy[4], 1e-4F);
  EXPECT_FLOAT_EQ(easy[5], 0.1F);
  EXPECT_EQ(easy[7], 0.0F);
  EXPECT_FLOAT_EQ(by_class.at(2)[7], 0.5F);
  EXPECT_TRUE(std::isinf(by_class.at(3)[7]));
  EXPECT_FLOAT_EQ(by_class.at(3)[0], -0.25F);  // (1, 2)
  EXPECT_FLOAT_EQ(by_class.at(3)[1], 3.25F);
  const auto& unknown = by_class.at(0);  // points but no plane: z is the elevation, NaN fields
  EXPECT_FLOAT_EQ(unknown[2], 0.3F);
  EXPECT_TRUE(std::isnan(unknown[4]));
  EXPECT_TRUE(std::isnan(unknown[5]));
  EXPECT_TRUE(std::isnan(unknown[7]));
}

TEST(TerrainConversion, AnalysedFlatGroundIsEasyAndUnseenGroundUnknown) {
  // The real pipeline: a dense flat patch at z = 0 from x = 1 to 3, y = -1 to 1, analysed by the
  // terrain mapper; the grid marks the patch easy and the rest of the window unknown.
  burrow::terrain::TerrainMapper mapper;
  std::vector<burrow::Vec3f> points;
  for (double x = 1.0; x < 3.0; x += 0.02) {
    for (double y = -1.0; y < 1.0; y += 0.02) {
      points.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0F);
    }
  }
  mapper.insertScan(points, burrow::Vec3(0.0, 0.0, 0.5));
  const auto map = mapper.analyze();
  ASSERT_TRUE(map) << map.error().message;
  nav_msgs::OccupancyGrid msg;
  toMessage(*map, 1.0, "odom", 0.0, msg);
  int easy = 0, unknown = 0;
  for (std::uint32_t row = 0; row < msg.info.height; ++row) {
    for (std::uint32_t col = 0; col < msg.info.width; ++col) {
      const double x = msg.info.origin.position.x + (col + 0.5) * msg.info.resolution;
      const double y = msg.info.origin.position.y + (row + 0.5) * msg.info.resolution;
      const std::int8_t v = msg.data[row * msg.info.width + col];
      const bool inside = x > 1.2 && x < 2.8 && y > -0.8 && y < 0.8;
      const bool outside = x < 0.8 || x > 3.2 || y < -1.2 || y > 1.2;
      if (inside) {
        EXPECT_EQ(v, 0) << "(" << x << ", " << y << ")";
        easy += v == 0;
      } else if (outside) {
        EXPECT_EQ(v, -1) << "(" << x << ", " << y << ")";
        unknown += v == -1;
      }
    }
  }
  EXPECT_GT(easy, 40);
  EXPECT_GT(unknown, 100);
}

TEST(PathConversion, PosesAtTheNodesFacingTheNextOne) {
  std::vector<burrow::PathNode> path(4);
  path[0].position = {0.0, 0.0, 0.2};
  path[1].position = {1.0, 0.0, 0.2};
  path[2].position = {1.0, 1.0, 0.2};
  path[3].position = {1.0, 1.0, 1.0};  // straight up: keeps the previous heading
  path[3].mode = burrow::MobilityMode::Aerial;
  nav_msgs::Path msg;
  toMessage(path, 3.0, "odom", msg);
  EXPECT_EQ(msg.header.frame_id, "odom");
  ASSERT_EQ(msg.poses.size(), 4U);
  const auto yawOf = [](const geometry_msgs::Quaternion& q) {
    EXPECT_NEAR(q.x, 0.0, 1e-12);
    EXPECT_NEAR(q.y, 0.0, 1e-12);
    EXPECT_NEAR(q.w * q.w + q.z * q.z, 1.0, 1e-12);
    return 2.0 * std::atan2(q.z, q.w);
  };
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(msg.poses[i].header.frame_id, "odom");
    EXPECT_DOUBLE_EQ(msg.poses[i].pose.position.x, path[i].position.x());
    EXPECT_DOUBLE_EQ(msg.poses[i].pose.position.y, path[i].position.y());
    EXPECT_DOUBLE_EQ(msg.poses[i].pose.position.z, path[i].position.z());
  }
  EXPECT_NEAR(yawOf(msg.poses[0].pose.orientation), 0.0, 1e-12);
  EXPECT_NEAR(yawOf(msg.poses[1].pose.orientation), M_PI / 2, 1e-12);
  EXPECT_NEAR(yawOf(msg.poses[2].pose.orientation), M_PI / 2, 1e-12);
  EXPECT_NEAR(yawOf(msg.poses[3].pose.orientation), M_PI / 2, 1e-12);
  toMessage(std::vector<burrow::PathNode>{}, 3.0, "odom", msg);
  EXPECT_TRUE(msg.poses.empty());
}

#endif

}  // namespace

#ifdef BURROW_ROS_HAS_CONTROL
namespace {

TEST(RigidBodyConversion, PoseTwistAndBodyRatesFromOdometry) {
  const burrow_ros::FrameNames frames;
  const burrow::State s = makeState();
  nav_msgs::Odometry msg;
  toMessage(s, frames, msg);
  msg.twist.twist.angular.x = 0.4;  // a roll rate the planner's State cannot carry
  msg.twist.twist.angular.y = -0.2;
  msg.twist.twist.angular.z = 0.3;
  const auto b = burrow_ros::rigidBodyFromMessage(msg, frames);
  ASSERT_TRUE(b) << b.error();
  EXPECT_NEAR(b->stamp_s, s.stamp, 1e-9);
  EXPECT_TRUE(b->position_m.isApprox(s.position));
  EXPECT_TRUE(b->velocity_mps.isApprox(s.velocity, 1e-9)) << "rotated into the odometry frame";
  EXPECT_TRUE(b->angular_velocity_radps.isApprox(burrow::Vec3(0.4, -0.2, 0.3)))
      << "body rates stay in the body frame";
  const burrow::State back = b->toState();
  EXPECT_NEAR(back.roll, s.roll, 1e-9);
  EXPECT_NEAR(back.pitch, s.pitch, 1e-9);
  EXPECT_NEAR(back.yaw, s.yaw, 1e-9);
  EXPECT_TRUE(b->isFinite());
  EXPECT_TRUE(b->rotor_speed_radps.isZero());

  // The same rejections as the planner's converter.
  nav_msgs::Odometry bad = msg;
  bad.pose.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(burrow_ros::rigidBodyFromMessage(bad, frames));
  bad = msg;
  bad.twist.twist.angular.y = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(burrow_ros::rigidBodyFromMessage(bad, frames));
  bad = msg;
  bad.header.frame_id = "map";
  EXPECT_FALSE(burrow_ros::rigidBodyFromMessage(bad, frames));
  bad = msg;
  bad.pose.pose.orientation.w = 0.0;
  bad.pose.pose.orientation.x = bad.pose.pose.orientation.y = bad.pose.pose.orientation.z = 0.0;
  EXPECT_FALSE(burrow_ros::rigidBodyFromMessage(bad, frames));
}

TEST(ControllerTarget, GroundAndCeilingHeightsBecomeOdometryZ) {
  burrow::PositionTarget t;
  t.z_control = burrow::ControlMode::Position;
  t.position = {1.0, 2.0, 0.8};
  burrow::Clearance c;
  c.bottom_m = 0.5;
  c.top_m = 1.5;
  const double z = 3.0;  // the ground at 2.5, the ceiling at 4.5

  t.z_frame = burrow::ZFrame::Ground;
  auto r = burrow_ros::withControllerZ(t, z, c);
  EXPECT_EQ(r.z_frame, burrow::ZFrame::Odometry);
  EXPECT_NEAR(r.position.z(), 2.5 + 0.8, 1e-12);
  EXPECT_EQ(r.position.head<2>(), t.position.head<2>());

  t.z_frame = burrow::ZFrame::Ceiling;
  r = burrow_ros::withControllerZ(t, z, c);
  EXPECT_EQ(r.z_frame, burrow::ZFrame::Odometry);
  EXPECT_NEAR(r.position.z(), 4.5 - 0.8, 1e-12);

  // Unknown ground: hold the height, never an invented ground.
  t.z_frame = burrow::ZFrame::Ground;
  r = burrow_ros::withControllerZ(t, z, burrow::Clearance{});
  EXPECT_NEAR(r.position.z(), z, 1e-12);

  // Velocity along z keeps its value; Odometry and Body pass unchanged.
  t.z_control = burrow::ControlMode::Velocity;
  t.velocity = {0.0, 0.0, -0.4};
  r = burrow_ros::withControllerZ(t, z, c);
  EXPECT_EQ(r.z_frame, burrow::ZFrame::Odometry);
  EXPECT_DOUBLE_EQ(r.velocity.z(), -0.4);
  for (const auto f : {burrow::ZFrame::Odometry, burrow::ZFrame::Body}) {
    t.z_frame = f;
    t.z_control = burrow::ControlMode::Position;
    r = burrow_ros::withControllerZ(t, z, c);
    EXPECT_EQ(r.z_frame, f);
    EXPECT_DOUBLE_EQ(r.position.z(), 0.8);
  }
}

TEST(RotorCommandConversion, ThrottleIsTheFractionOfTheMaximumAndNeverNan) {
  burrow::vehicle::RotorVector w;
  w << 0.0, 300.0, 1200.0, std::numeric_limits<double>::quiet_NaN();
  burrow_msgs::RotorCommand msg;
  toMessage(w, 600.0, burrow::MobilityMode::Aerial, true, 7.5, "base_link", msg);
  EXPECT_EQ(msg.header.frame_id, "base_link");
  EXPECT_NEAR(msg.header.stamp.toSec(), 7.5, 1e-9);
  EXPECT_EQ(msg.mobility_mode, burrow_msgs::RotorCommand::MOBILITY_AERIAL);
  EXPECT_TRUE(msg.safe_command);
  EXPECT_DOUBLE_EQ(msg.max_rotor_speed_radps, 600.0);
  EXPECT_DOUBLE_EQ(msg.rotor_speed_radps[1], 300.0);
  EXPECT_DOUBLE_EQ(msg.throttle[0], 0.0);
  EXPECT_DOUBLE_EQ(msg.throttle[1], 0.5);
  EXPECT_DOUBLE_EQ(msg.throttle[2], 1.0) << "clamped";
  EXPECT_DOUBLE_EQ(msg.rotor_speed_radps[3], 0.0) << "NaN goes out as off";
  EXPECT_DOUBLE_EQ(msg.throttle[3], 0.0);
  toMessage(w, 600.0, burrow::MobilityMode::Ground, false, 7.5, "base_link", msg);
  EXPECT_EQ(msg.mobility_mode, burrow_msgs::RotorCommand::MOBILITY_GROUND);
  EXPECT_FALSE(msg.safe_command);
}

TEST(ControllerStatusConversion, NamesTheControllersStatusAndSetpoints) {
  using burrow::control::CommandStatus;
  using burrow::control::RollingStatus;
  // Every status has its own snake-case name.
  std::vector<std::string> names;
  for (const auto st :
       {CommandStatus::Ok, CommandStatus::NonFiniteState, CommandStatus::NonFiniteTarget,
        CommandStatus::UnsupportedFrame, CommandStatus::BadTimeStep}) {
    names.push_back(burrow_ros::statusName(st));
  }
  EXPECT_EQ(names, (std::vector<std::string>{"ok", "non_finite_state", "non_finite_target",
                                             "unsupported_frame", "bad_time_step"}));
  EXPECT_EQ(burrow_ros::statusName(RollingStatus::NonFiniteState), "non_finite_state");
  EXPECT_EQ(burrow_ros::statusName(RollingStatus::Ok), "ok");

  // A real flight controller step: hovering, asked to climb.
  const burrow::vehicle::MultirotorParams vehicle;
  burrow::control::FlightController flight(vehicle);
  burrow::vehicle::RigidBodyState state;
  state.stamp_s = 1.0;
  state.position_m = {0.0, 0.0, 1.0};
  burrow::PositionTarget target;
  target.mobility_mode = burrow::MobilityMode::Aerial;
  target.position = {0.0, 0.0, 1.5};
  const auto cmd = flight.update(target, state, 0.005);
  burrow_msgs::ControllerStatus msg;
  toMessage(cmd, msg);
  EXPECT_EQ(msg.status, "ok");
  EXPECT_TRUE(msg.reason.empty());
  EXPECT_GT(msg.velocity_setpoint.z, 0.0) << "climbs";
  EXPECT_GT(msg.collective_thrust_n, vehicle.mass_kg * vehicle.gravity_mps2 * 0.9);

  // A NaN state: the controller's safe command, and the status says so.
  state.position_m.x() = std::numeric_limits<double>::quiet_NaN();
  toMessage(flight.update(target, state, 0.005), msg);
  EXPECT_EQ(msg.status, "non_finite_state");
  EXPECT_FALSE(msg.reason.empty());

  burrow::control::RollingController rolling(vehicle);
  state.position_m = {0.0, 0.0, 0.2};
  target.mobility_mode = burrow::MobilityMode::Ground;
  target.position = {2.0, 0.0, 0.2};
  toMessage(rolling.update(target, state, 0.005), msg);
  EXPECT_EQ(msg.status, "ok");
  EXPECT_GT(msg.velocity_setpoint.x, 0.0) << "rolls forward to the target";
  EXPECT_DOUBLE_EQ(msg.velocity_setpoint.y, 0.0);
}

}  // namespace
#endif

#ifdef BURROW_ROS_HAS_EXPLORATION
namespace {

TEST(BatteryConversion, PercentageThenChargeTimesVoltage) {
  sensor_msgs::BatteryState b;
  b.present = true;
  b.percentage = 0.25F;
  b.charge = std::numeric_limits<float>::quiet_NaN();
  b.voltage = 15.0F;
  auto e = burrow_ros::energyFromMessage(b, 360000.0);
  ASSERT_TRUE(e) << e.error();
  EXPECT_NEAR(*e, 90000.0, 1e-6);

  b.percentage = std::numeric_limits<float>::quiet_NaN();  // unmeasured
  b.charge = 2.0F;                                         // Ah
  e = burrow_ros::energyFromMessage(b, 360000.0);
  ASSERT_TRUE(e) << e.error();
  EXPECT_NEAR(*e, 2.0 * 15.0 * 3600.0, 1e-3);

  b.percentage = 1.5F;  // not a fraction: the charge decides
  e = burrow_ros::energyFromMessage(b, 360000.0);
  ASSERT_TRUE(e);
  EXPECT_NEAR(*e, 108000.0, 1e-3);

  b.charge = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(burrow_ros::energyFromMessage(b, 360000.0));
  b.percentage = 0.5F;
  b.present = false;
  EXPECT_FALSE(burrow_ros::energyFromMessage(b, 360000.0));
}

TEST(FrontierMarkers, CellsAndGoalsColouredByClusterAndTheMissionGoal) {
  const burrow::VoxelGrid3 grid(burrow::Vec3(-1.0, -1.0, 0.0), 0.5, burrow::Index3(8, 4, 2));
  burrow::exploration::ReplanResult r;
  r.status = burrow::exploration::ReplanStatus::Ok;
  auto cluster = [&](std::initializer_list<burrow::Index3> cells, bool reachable, bool affordable) {
    burrow::exploration::ScoredFrontier f;
    for (const auto& c : cells) {
      f.cluster.cells.push_back(static_cast<std::uint32_t>(grid.linear(c)));
    }
    f.cluster.goal_odom = grid.center(*cells.begin());
    f.reachable = reachable;
    f.affordable = affordable;
    return f;
  };
  r.frontiers.push_back(cluster({{7, 1, 0}, {7, 2, 0}}, true, true));  // the goal
  r.frontiers.push_back(cluster({{0, 0, 1}}, true, false));            // too expensive
  r.frontiers.push_back(cluster({{3, 3, 1}, {4, 3, 1}, {5, 3, 1}}, false, false));
  r.best = 0;
  const burrow::Vec3 goal = grid.center({7, 1, 0});
  visualization_msgs::MarkerArray msg;
  burrow_ros::toMarkers(r, grid, goal, burrow::Vec3::Zero(), 3.0, "odom", msg);
  ASSERT_EQ(msg.markers.size(), 4U);
  for (const auto& m : msg.markers) {
    EXPECT_EQ(m.header.frame_id, "odom");
    EXPECT_EQ(m.action, visualization_msgs::Marker::ADD) << m.ns;
  }
  const auto& cells = msg.markers[0];
  EXPECT_EQ(cells.ns, "frontier_cells");
  EXPECT_EQ(cells.type, visualization_msgs::Marker::CUBE_LIST);
  ASSERT_EQ(cells.points.size(), 6U);
  ASSERT_EQ(cells.colors.size(), 6U);
  EXPECT_NEAR(cells.points[0].x, grid.center({7, 1, 0}).x(), 1e-9) << "at the cell centres";
  EXPECT_NEAR(cells.points[0].y, grid.center({7, 1, 0}).y(), 1e-9);
  EXPECT_NEAR(cells.scale.x, 0.45, 1e-9);
  const auto same = [](const std_msgs::ColorRGBA& a, const std_msgs::ColorRGBA& b) {
    return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a;
  };
  EXPECT_TRUE(same(cells.colors[0], burrow_ros::colorOf(r.frontiers[0], true)));
  EXPECT_TRUE(same(cells.colors[2], burrow_ros::colorOf(r.frontiers[1], false)));
  EXPECT_TRUE(same(cells.colors[5], burrow_ros::colorOf(r.frontiers[2], false)));
  EXPECT_FALSE(same(cells.colors[0], cells.colors[2]));
  EXPECT_FALSE(same(cells.colors[2], cells.colors[5]));
  EXPECT_GT(cells.colors[0].g, 0.9F) << "the goal's cluster is green";
  const auto& goals = msg.markers[1];
  EXPECT_EQ(goals.ns, "frontier_goals");
  EXPECT_EQ(goals.points.size(), 3U);
  EXPECT_EQ(msg.markers[2].ns, "mission_goal");
  EXPECT_NEAR(msg.markers[2].pose.position.x, goal.x(), 1e-9);
  EXPECT_EQ(msg.markers[3].ns, "base");

  // No frontiers, no goal: the lists and the goal are deleted (RViz drops the old ones).
  burrow_ros::toMarkers(burrow::exploration::ReplanResult{}, grid, std::nullopt,
                        burrow::Vec3::Zero(), 4.0, "odom", msg);
  EXPECT_EQ(msg.markers[0].action, visualization_msgs::Marker::DELETE);
  EXPECT_EQ(msg.markers[1].action, visualization_msgs::Marker::DELETE);
  EXPECT_EQ(msg.markers[2].action, visualization_msgs::Marker::DELETE);
  EXPECT_TRUE(msg.markers[0].points.empty());
}

TEST(ExplorationStatusConversion, BehaviourOutcomeAndLastTransition) {
  // No scan at the base: the mission refuses to start (base not in free space) and says so.
  burrow::exploration::Explorer explorer(burrow::Vec3(0.0, 0.0, 0.5));
  burrow::exploration::ExplorerInput in;
  in.time_s = 1.0;
  in.position_odom = burrow::Vec3(0.0, 0.0, 0.5);
  in.energy_left_j = 300000.0;
  const auto out = explorer.step(in);
  burrow_msgs::ExplorationStatus msg;
  toMessage(out, explorer, 300000.0, 1.0, "odom", msg);
  EXPECT_EQ(msg.header.frame_id, "odom");
  EXPECT_EQ(msg.behaviour, std::string(burrow::exploration::toString(out.state)));
  EXPECT_EQ(msg.behaviour, "finished");
  EXPECT_EQ(msg.outcome, "base_not_free");
  EXPECT_FALSE(msg.has_goal);
  EXPECT_DOUBLE_EQ(msg.energy_left_j, 300000.0);
  EXPECT_DOUBLE_EQ(msg.known_volume_m3, 0.0);
  EXPECT_TRUE(msg.map_trusted);
  EXPECT_EQ(msg.last_transition.rfind("start -> ", 0), 0U) << msg.last_transition;
}

}  // namespace
#endif
