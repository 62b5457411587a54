#include "burrow/cloud/processor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>

#include "burrow/cloud/synthetic_scan.hpp"
#include "burrow/core/error.hpp"
#include "burrow/core/transform.hpp"

namespace burrow {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// A pipeline that passes single points through unchanged (voxel with one point per voxel).
CloudFilterParams passThrough() {
  CloudFilterParams p;
  p.voxel_grid.min_points = 1;
  p.voxel_grid.leaf_size_m = 0.01;
  return p;
}

PointCloud cloudOf(std::initializer_list<Vec3f> points, double stamp = 0.0) {
  PointCloud c;
  c.stamp = stamp;
  for (const Vec3f& p : points) {
    c.points.push_back(Point{p.x(), p.y(), p.z()});
  }
  return c;
}

// Independent rotation: written out element-wise, R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 rzyx(double roll, double pitch, double yaw) {
  Mat3 rx;
  rx << 1, 0, 0, 0, std::cos(roll), -std::sin(roll), 0, std::sin(roll), std::cos(roll);
  Mat3 ry;
  ry << std::cos(pitch), 0, std::sin(pitch), 0, 1, 0, -std::sin(pitch), 0, std::cos(pitch);
  Mat3 rz;
  rz << std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1;
  return rz * ry * rx;
}

std::string configMessage(const CloudFilterParams& p) {
  try {
    p.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CloudProcessor, EmptyCloudIsEmpty) {
  CloudProcessor proc(CloudFilterParams{});
  const auto out = proc.process(PointCloud{}, State{});
  EXPECT_EQ(out.status, CloudStatus::Empty);
  EXPECT_EQ(out.counts.input, 0U);
  EXPECT_TRUE(out.points.empty());
  EXPECT_EQ(toString(out.status), "empty");
}

TEST(CloudProcessor, NothingSurvivingIsNoisy) {
  CloudProcessor proc(CloudFilterParams{});  // min 2 points per voxel
  // One isolated point per voxel: all rejected as noise.
  const auto out = proc.process(cloudOf({{2.0F, 0.0F, 0.0F}, {0.0F, 3.0F, 0.0F}}), State{});
  EXPECT_EQ(out.status, CloudStatus::Noisy);
  EXPECT_EQ(out.counts.input, 2U);
  EXPECT_EQ(out.counts.after_crop, 2U);
  EXPECT_EQ(out.counts.after_voxel, 0U);
}

TEST(CloudProcessor, InvalidAndOriginPointsAreDropped) {
  CloudProcessor proc(passThrough());
  const auto out = proc.process(cloudOf({{kNaN, 1.0F, 1.0F},
                                         {1.0F, kInf, 1.0F},
                                         {0.0F, 0.0F, 0.0F},
                                         {1e-4F, 0.0F, 0.0F},
                                         {2.0F, 1.0F, 0.5F}}),
                                State{}, Frame::Body);
  EXPECT_EQ(out.counts.valid, 1U);
  ASSERT_EQ(out.points.size(), 1U);
  EXPECT_NEAR(out.points[0].x(), 2.0F, 1e-5F);
  EXPECT_EQ(out.status, CloudStatus::Usable);

  CloudProcessor only_invalid(passThrough());
  const auto noisy = only_invalid.process(cloudOf({{kNaN, kNaN, kNaN}, {0.F, 0.F, 0.F}}), State{});
  EXPECT_EQ(noisy.status, CloudStatus::Noisy);
}

TEST(CloudProcessor, RangeFilter) {
  CloudFilterParams params = passThrough();
  params.min_range_m = 0.5;
  params.max_range_m = 50.0;
  CloudProcessor proc(params);
  const auto out = proc.process(
      cloudOf({{0.3F, 0.0F, 0.0F}, {0.0F, 0.6F, 0.0F}, {49.0F, 0.0F, 0.0F}, {0.0F, 0.0F, 60.0F}}),
      State{}, Frame::Body);
  EXPECT_EQ(out.counts.valid, 4U);
  EXPECT_EQ(out.counts.in_range, 2U);
  EXPECT_EQ(out.points.size(), 2U);

  params.range_filter = false;
  CloudProcessor off(params);
  EXPECT_EQ(off.process(cloudOf({{0.3F, 0.0F, 0.0F}}), State{}).counts.in_range, 1U);
}

TEST(CloudProcessor, CropBoxesRemoveTheWheelsInTheBodyFrame) {
  CloudFilterParams params = passThrough();
  params.T_body_sensor = makeTransform({}, Vec3(0.0, 0.0, 0.3));  // sensor 0.3 m above the IMU
  params.crop_boxes_body = {Box{Vec3(-0.3, 0.2, -0.3), Vec3(0.3, 0.5, 0.3)},
                            Box{Vec3(-0.3, -0.5, -0.3), Vec3(0.3, -0.2, 0.3)}};
  CloudProcessor proc(params);
  // Sensor-frame z = -0.3 is body z = 0: (0, 0.45, -0.3) lies in the left wheel box.
  const auto out = proc.process(
      cloudOf(
          {{0.0F, 0.45F, -0.3F}, {0.25F, -0.45F, -0.2F}, {0.0F, 0.8F, -0.3F}, {2.0F, 0.0F, 0.0F}}),
      State{}, Frame::Body);
  EXPECT_EQ(out.counts.in_range, 4U);
  EXPECT_EQ(out.counts.after_crop, 2U);
  ASSERT_EQ(out.points.size(), 2U);
  for (const Vec3f& p : out.points) {
    for (const Box& b : params.crop_boxes_body) {
      EXPECT_FALSE(b.contains(p));
    }
  }
  EXPECT_NEAR(out.points[1].z(), 0.3F, 1e-6F);  // (2, 0, 0) in the sensor frame

  params.crop = false;
  CloudProcessor no_crop(params);
  EXPECT_EQ(no_crop.process(cloudOf({{0.0F, 0.45F, -0.3F}}), State{}).counts.after_crop, 1U);
}

TEST(CloudProcessor, OdometryTransformMatchesTheAnalyticOne) {
  CloudFilterParams params = passThrough();
  const Mat3 r_bs = rzyx(0.0, 0.1, 0.2);
  params.T_body_sensor.linear() = r_bs;
  params.T_body_sensor.translation() = Vec3(0.1, -0.05, 0.2);
  CloudProcessor proc(params);

  State state;
  state.stamp = 12.5;
  state.position = Vec3(1.0, 2.0, 3.0);
  state.roll = 0.1;
  state.pitch = -0.2;
  state.yaw = 0.7;
  const Vec3 p_sensor(3.0, -1.0, 0.5);
  const auto out = proc.process(cloudOf({p_sensor.cast<float>()}, 12.5), state, Frame::Odometry);
  ASSERT_EQ(out.points.size(), 1U);
  EXPECT_EQ(out.frame, Frame::Odometry);
  EXPECT_DOUBLE_EQ(out.stamp, 12.5);
  const Vec3 p_body = r_bs * p_sensor + Vec3(0.1, -0.05, 0.2);
  const Vec3 expected = rzyx(0.1, -0.2, 0.7) * p_body + Vec3(1.0, 2.0, 3.0);
  EXPECT_NEAR(out.points[0].x(), expected.x(), 1e-5);
  EXPECT_NEAR(out.points[0].y(), expected.y(), 1e-5);
  EXPECT_NEAR(out.points[0].z(), expected.z(), 1e-5);
}

TEST(CloudProcessor, GravityAlignedOutputIgnoresYawAndTranslation) {
  CloudProcessor proc(passThrough());
  State a;
  a.roll = 0.15;
  a.pitch = 0.25;
  State b = a;
  b.yaw = 2.0;
  b.position = Vec3(10.0, -4.0, 2.0);
  const auto cloud = cloudOf({{3.0F, 1.0F, -0.5F}});
  const auto out_a = proc.process(cloud, a, Frame::GravityAlignedBody);
  const auto out_b = proc.process(cloud, b, Frame::GravityAlignedBody);
  ASSERT_EQ(out_a.points.size(), 1U);
  ASSERT_EQ(out_b.points.size(), 1U);
  EXPECT_EQ(out_a.frame, Frame::GravityAlignedBody);
  EXPECT_EQ(out_a.points[0], out_b.points[0]);
  const Vec3 expected = rzyx(0.15, 0.25, 0.0) * Vec3(3.0, 1.0, -0.5);
  EXPECT_NEAR(out_a.points[0].x(), expected.x(), 1e-5);
  EXPECT_NEAR(out_a.points[0].y(), expected.y(), 1e-5);
  EXPECT_NEAR(out_a.points[0].z(), expected.z(), 1e-5);
}

TEST(CloudProcessor, GroundTruncationUsesTheGravityAlignedHeight) {
  CloudFilterParams params = passThrough();
  params.ground_truncation = true;
  params.ground_truncation_below_m = 0.15;
  CloudProcessor proc(params);
  State level;
  level.position = Vec3(0.0, 0.0, 5.0);  // absolute height does not matter
  const auto cloud = cloudOf({{2.0F, 0.0F, -0.1F}, {2.0F, 0.0F, -0.2F}, {2.0F, 0.0F, 1.0F}});
  const auto out = proc.process(cloud, level, Frame::Odometry);
  EXPECT_EQ(out.counts.after_voxel, 3U);
  EXPECT_EQ(out.counts.output, 2U);

  // Pitched nose-down by 0.2 rad: body (2, 0, -0.1) is at z = -2 sin(0.2) - 0.1 cos(0.2) = -0.50.
  State pitched = level;
  pitched.pitch = 0.2;
  const auto out_pitched = proc.process(cloud, pitched, Frame::GravityAlignedBody);
  ASSERT_EQ(out_pitched.points.size(), 1U);  // only the high point survives
  EXPECT_GT(out_pitched.points[0].z(), -0.15F);

  proc.setGroundTruncation(false);
  EXPECT_EQ(proc.process(cloud, pitched).counts.output, 3U);
}

TEST(CloudProcessor, GroundSurfaceTruncationLetsARampThroughAndKeepsObstacles) {
  CloudFilterParams params = passThrough();
  params.ground_truncation = true;
  params.ground_truncation_below_m = 0.15;
  State s;
  // Body origin 0.2 m above the floor. A 9 deg ramp from x = 1 m: ring lines across it at
  // x = 1.5, 2.0, 2.5 m (0.08, 0.16, 0.24 m above the floor); a 0.3 m rock face to the left, hit
  // by two rings; a wall at x = 4 m.
  std::vector<Vec3f> pts;
  auto line = [&](float x, float z, float y0, float y1) {
    for (float y = y0; y <= y1; y += 0.05F) {
      pts.emplace_back(x, y, z);
    }
  };
  const float floor_z = -0.2F;
  line(1.0F, floor_z, -0.5F, 0.5F);
  for (float x : {1.5F, 2.0F, 2.5F}) {
    line(x, floor_z + (x - 1.0F) * std::tan(9.0F * std::numbers::pi_v<float> / 180.0F), -0.5F,
         0.5F);
  }
  const std::size_t ramp_points = pts.size();
  for (float z : {floor_z + 0.12F, floor_z + 0.25F}) {
    line(1.5F, z, 1.0F, 1.3F);  // the rock face: both rings in the same cells
  }
  for (float z = -0.2F; z <= 1.0F; z += 0.1F) {
    line(4.0F, z, -0.5F, 0.5F);
  }
  PointCloud cloud;
  for (const Vec3f& p : pts) {
    cloud.points.push_back(Point{p.x(), p.y(), p.z()});
  }
  params.ground_surface.enabled = false;
  const auto flat = CloudProcessor(params).process(cloud, s, Frame::Odometry);
  params.ground_surface.enabled = true;
  const auto surface = CloudProcessor(params).process(cloud, s, Frame::Odometry);

  auto count = [](const ProcessedCloud& c, auto pred) {
    return std::ranges::count_if(c.points, pred);
  };
  auto onRamp = [](const Vec3f& p) { return p.x() > 1.2F && p.x() < 3.0F && p.y() < 0.7F; };
  auto onRock = [](const Vec3f& p) { return p.y() > 0.9F; };
  auto onWall = [](const Vec3f& p) { return p.x() > 3.9F; };
  EXPECT_GT(count(flat, onRamp), 20) << "flat threshold: the ramp's upper rings are an obstacle";
  EXPECT_EQ(count(surface, onRamp), 0) << "ground surface: the whole ramp is ground";
  EXPECT_EQ(count(surface, onRock), count(flat, onRock)) << "the rock face stays";
  EXPECT_GT(count(surface, onRock), 0);
  EXPECT_EQ(count(surface, onWall), count(flat, onWall)) << "the wall stays above the floor band";
  EXPECT_LT(surface.points.size(), pts.size() - ramp_points + 1);

  params.ground_surface.max_slope_deg = 45.0;
  EXPECT_NE(configMessage(params).find("ground_surface.max_slope_deg"), std::string::npos);
}

TEST(CloudProcessor, FullPipelineOnATunnelScan) {
  SyntheticScene scene;
  scene.dust.push_back({Vec3(1.5, 1.2, 1.5), 0.6, 0.6});
  const PointCloud scan = syntheticScan(scene, makeTransform({}, Vec3(0.0, 0.0, 1.5)), {}, 3, 4.0);
  CloudFilterParams params;
  params.dust.enabled = true;
  params.crop_boxes_body = {Box{Vec3(-0.4, -0.4, -2.0), Vec3(0.4, 0.4, 2.0)}};
  CloudProcessor proc(params);
  State state;
  state.position = Vec3(0.0, 0.0, 1.5);
  ProcessedCloud out;
  proc.process(scan, state, Frame::Odometry, out);
  const auto& c = out.counts;
  EXPECT_EQ(out.status, CloudStatus::Usable);
  EXPECT_EQ(c.input, scan.size());
  EXPECT_GE(c.input, c.valid);
  EXPECT_GE(c.valid, c.in_range);
  EXPECT_GT(c.in_range, c.after_dust);  // the dust cloud was removed
  EXPECT_GE(c.after_dust, c.after_crop);
  EXPECT_GT(c.after_crop, c.after_voxel);
  EXPECT_EQ(c.after_voxel, c.output);
  EXPECT_EQ(c.output, out.points.size());
  for (const Vec3f& p : out.points) {  // everything lies on the tunnel surfaces
    EXPECT_LE(std::abs(p.y()), 2.0F + 0.15F);
    EXPECT_GE(p.z(), -0.01F);
    EXPECT_LE(p.z(), 3.01F);
  }

  // Re-processing into the same output reuses its memory.
  const Vec3f* data = out.points.data();
  proc.process(scan, state, Frame::Odometry, out);
  EXPECT_EQ(out.points.data(), data);
}

TEST(CloudProcessor, VoxelStageCanBeSwitchedOff) {
  CloudFilterParams params;
  params.voxel = false;
  CloudProcessor proc(params);
  const auto out = proc.process(cloudOf({{2.0F, 0.0F, 0.0F}, {0.0F, 3.0F, 0.0F}}), State{});
  EXPECT_EQ(out.counts.after_voxel, 2U);
  EXPECT_EQ(out.status, CloudStatus::Usable);
}

TEST(CloudProcessor, FiveMillionPoints) {
  PointCloud big;
  big.points.resize(5'000'000);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<float> u(-60.0F, 60.0F);
  for (Point& p : big.points) {
    p = Point{u(rng), u(rng), u(rng) * 0.1F, 10.0F, static_cast<std::uint16_t>(rng() % 16)};
  }
  big.points[17].x = kNaN;
  CloudFilterParams params;
  params.dust.enabled = true;
  CloudProcessor proc(params);
  const auto out = proc.process(big, State{});
  EXPECT_EQ(out.counts.input, 5'000'000U);
  EXPECT_EQ(out.counts.valid, 4'999'999U);
  EXPECT_EQ(out.status, CloudStatus::Usable);
  EXPECT_LT(out.points.size(), out.counts.after_crop);
}

TEST(CloudFilterParams, InvalidValuesThrowNamingTheField) {
  EXPECT_EQ(configMessage(CloudFilterParams{}), "");
  {
    CloudFilterParams p;
    p.voxel_grid.leaf_size_m = -1.0;
    EXPECT_EQ(configMessage(p), "voxel_grid.leaf_size_m must be > 0 (got -1)");
    EXPECT_THROW(CloudProcessor{p}, ConfigError);
  }
  {
    CloudFilterParams p;
    p.min_range_m = 10.0;
    p.max_range_m = 5.0;
    EXPECT_NE(configMessage(p).find("min_range_m"), std::string::npos);
  }
  {
    CloudFilterParams p;
    p.max_range_m = std::nan("");
    EXPECT_NE(configMessage(p).find("max_range_m"), std::string::npos);
  }
  {
    CloudFilterParams p;
    p.origin_epsilon_m = -1.0;
    EXPECT_NE(configMessage(p).find("origin_epsilon_m"), std::string::npos);
  }
  {
    CloudFilterParams p;
    p.crop_boxes_body = {Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}, Box{Vec3(0, 2, 0), Vec3(1, 1, 1)}};
    const std::string m = configMessage(p);
    EXPECT_NE(m.find("crop_boxes_body[1].min.y"), std::string::npos) << m;
    EXPECT_NE(m.find("2 > 1"), std::string::npos) << m;
  }
  {
    CloudFilterParams p;
    p.T_body_sensor.linear() *= 2.0;  // not a rotation
    EXPECT_NE(configMessage(p).find("T_body_sensor"), std::string::npos);
  }
  {
    CloudFilterParams p;
    p.dust.half_window = 0;
    EXPECT_NE(configMessage(p).find("dust.half_window"), std::string::npos);
  }
  {
    CloudFilterParams p;
    p.voxel_grid.min_points = 0;
    EXPECT_NE(configMessage(p).find("voxel_grid.min_points"), std::string::npos);
  }
  {
    CloudFilterParams p;
    p.ground_truncation_below_m = std::numeric_limits<double>::infinity();
    EXPECT_NE(configMessage(p).find("ground_truncation_below_m"), std::string::npos);
  }
}

// The far cut must not break dust pairs: a near dust (Strongest) return is recognised by the Last
// return of its firing, which lies beyond max_range_m here.
TEST(CloudProcessor, MaxRangeIsAppliedAfterTheDustFilter) {
  CloudFilterParams params;
  params.max_range_m = 6.0;
  params.voxel = false;
  params.dust.enabled = true;
  params.dust.dual_min_separation_m = 0.0;
  params.dust.dual_neighbour_fraction = 0.0;
  PointCloud raw;
  for (int a = 0; a < 60; ++a) {
    const float az = -0.3F + 0.01F * static_cast<float>(a);
    for (const auto& [range, type] : {std::pair{2.0F, ReturnType::Strongest},
                                      std::pair{20.0F, ReturnType::Last}}) {
      raw.points.push_back(Point{range * std::cos(az), range * std::sin(az), 0.0F, 100.0F, 3,
                                 type, 0});
    }
  }
  CloudProcessor processor(params);
  const ProcessedCloud out = processor.process(raw, State{}, Frame::Body);
  EXPECT_EQ(out.counts.in_range, 60U);  // the dust returns; the walls are beyond 6 m
  EXPECT_EQ(out.counts.after_dust, 0U);  // every dust return removed, the far walls cut after
  EXPECT_EQ(out.status, CloudStatus::Noisy);
}

}  // namespace
}  // namespace burrow
