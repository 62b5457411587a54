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
