#include "burrow/sim/environments.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <numbers>

#include "burrow/core/error.hpp"
#include "burrow/sim/world.hpp"

namespace burrow::sim {
namespace {

class BuiltinTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BuiltinTest, BuildsClosedWithAClearStart) {
  const auto env = makeBuiltinEnvironment(GetParam(), 7);
  ASSERT_TRUE(env.has_value()) << env.error();
  EXPECT_EQ(env->name, GetParam());
  ASSERT_FALSE(env->mesh.empty());
  const World world(env->mesh);
  const Vec3& start = env->start_position;

  // Clearance at the start: >= 0.5 m, or half the narrowest width for corridors under 1 m.
  const double required = std::min(0.5, 0.5 * env->min_width_m - 0.01);
  EXPECT_GE(world.distanceToSurface(start, 10.0), required);
  EXPECT_GE(env->min_width_m, 0.8 - 1e-9);
  EXPECT_GT(env->ceiling_height_m, start.z());

  // No holes: every ray of a fan from the start (horizontal and tilted) hits a surface.
  for (int e = -2; e <= 2; ++e) {
    for (int a = 0; a < 720; ++a) {
      const double az = 2.0 * std::numbers::pi * a / 720.0;
      const double el = 0.35 * e;
      const Vec3f d(static_cast<float>(std::cos(el) * std::cos(az)),
                    static_cast<float>(std::cos(el) * std::sin(az)),
                    static_cast<float>(std::sin(el)));
      const float r = world.castRay(start.cast<float>(), d, 1000.0F);
      ASSERT_TRUE(std::isfinite(r)) << "escaped at azimuth " << az << " elevation " << el;
    }
  }
  EXPECT_NEAR(world.castRay(start.cast<float>(), {0.0F, 0.0F, -1.0F}, 100.0F), start.z(), 1e-4);

  // The success region is inside the bounds and does not contain the start.
  const auto box = world.bounds();
  EXPECT_GE(env->success.min.x(), box.min().x());
  EXPECT_GE(env->success.min.y(), box.min().y());
  EXPECT_LE(env->success.max.x(), box.max().x());
  EXPECT_LE(env->success.max.y(), box.max().y());
  EXPECT_FALSE(env->success.contains(start));

  const auto ground = groundHeight(*env, world, start.head<2>());
  ASSERT_TRUE(ground.has_value());
  EXPECT_NEAR(*ground, 0.0, 1e-4);
}

// Breadth-first search over a 0.1 m grid at height z for cells with clearance >= radius.
bool reachable(const Environment& env, const World& world, double z, double radius) {
  const double h = 0.1;
  const auto box = world.bounds();
  const Vec2 origin = env.start_position.head<2>();
  const int i0 = static_cast<int>(std::floor((box.min().x() - origin.x()) / h));
  const int j0 = static_cast<int>(std::floor((box.min().y() - origin.y()) / h));
  const int ni = static_cast<int>(std::ceil((box.max().x() - origin.x()) / h)) - i0 + 1;
  const int nj = static_cast<int>(std::ceil((box.max().y() - origin.y()) / h)) - j0 + 1;
  std::vector<char> seen(static_cast<std::size_t>(ni * nj), 0);
  std::deque<std::pair<int, int>> queue{{-i0, -j0}};
  seen[static_cast<std::size_t>(-j0 * ni - i0)] = 1;
  while (!queue.empty()) {
    const auto [i, j] = queue.front();
    queue.pop_front();
    const Vec3 p(origin.x() + (i + i0) * h, origin.y() + (j + j0) * h, z);
    if (env.success.contains(p)) {
      return true;
    }
    for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int a = i + di;
      const int b = j + dj;
      if (a < 0 || b < 0 || a >= ni || b >= nj) {
        continue;
      }
      char& s = seen[static_cast<std::size_t>(b * ni + a)];
      if (s != 0) {
        continue;
      }
      s = 1;
      const Vec3 q(origin.x() + (a + i0) * h, origin.y() + (b + j0) * h, z);
      // The step must not cross a wall (thin walls are thinner than the grid's blind spots).
      if (world.distanceToSurface(q, radius) >= radius && !world.segmentHits(p, q)) {
        queue.emplace_back(a, b);
      }
    }
  }
  return false;
}

// Flat floors only: with raised floors and low ceilings a search at one height says nothing;
// floor_environments_test searches on the ground below and in 3D for every built-in.
class FlatFloorTest : public ::testing::TestWithParam<std::string> {};

std::vector<std::string> flatFloorNames() {
  const std::vector<std::string> floors{"rubble_field", "low_ceiling", "step_up_down",
                                        "vertical_shaft", "rock_field", "steep_ramp",
                                        "gentle_ramp", "gravel_bumps"};
  std::vector<std::string> names;
  for (const auto& n : builtinEnvironmentNames()) {
    if (std::find(floors.begin(), floors.end(), n) == floors.end()) {
      names.push_back(n);
    }
  }
  return names;
}

TEST_P(FlatFloorTest, PassableOnTheGroundUnlessFlightIsRequired) {
  const auto env = makeBuiltinEnvironment(GetParam(), 7);
  ASSERT_TRUE(env.has_value());
  const World world(env->mesh);
  // A 0.7 m wide vehicle at the start height.
  EXPECT_EQ(reachable(*env, world, env->start_position.z(), 0.35), !env->requires_flight);
}

std::string paramName(const ::testing::TestParamInfo<std::string>& param) {
  std::string name = param.param;
  for (char& c : name) {
    c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Suite, BuiltinTest, ::testing::ValuesIn(builtinEnvironmentNames()),
                         paramName);
INSTANTIATE_TEST_SUITE_P(Suite, FlatFloorTest, ::testing::ValuesIn(flatFloorNames()), paramName);

TEST(EnvironmentsTest, NamesCoverTheSuite) {
  const auto names = builtinEnvironmentNames();
  EXPECT_EQ(names.size(), 26U);
  for (const char* n : {"corridor_0.8", "corridor_1.2", "corridor_2",   "corridor_4",
                        "corner_30",    "corner_60",    "corner_90",    "corner_120",
                        "curve_r2",     "curve_r4",     "sinusoid_maze", "vertical_sinusoid",
                        "t_junction",   "y_junction",   "multi_path",   "rough_tunnel",
                        "dusty_tunnel", "barrier_tunnel", "rubble_field", "low_ceiling",
                        "step_up_down", "vertical_shaft", "rock_field", "steep_ramp",
                        "gentle_ramp",  "gravel_bumps"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  const auto unknown = makeBuiltinEnvironment("moon_base");
  ASSERT_FALSE(unknown.has_value());
  EXPECT_NE(unknown.error().find("moon_base"), std::string::npos);
  EXPECT_NE(unknown.error().find("corridor_2"), std::string::npos);
}

TEST(EnvironmentsTest, SameSeedSameMesh) {
  for (const char* name : {"sinusoid_maze", "rough_tunnel", "dusty_tunnel", "vertical_sinusoid"}) {
    const auto a = makeBuiltinEnvironment(name, 3);
    const auto b = makeBuiltinEnvironment(name, 3);
    const auto c = makeBuiltinEnvironment(name, 4);
    ASSERT_TRUE(a && b && c);
    EXPECT_EQ(a->mesh.vertices, b->mesh.vertices) << name;
    EXPECT_EQ(a->mesh.triangles, b->mesh.triangles) << name;
    const bool differs = a->mesh.vertices != c->mesh.vertices ||
                         (!a->dust.empty() && a->dust[0].center != c->dust[0].center);
    EXPECT_TRUE(differs) << name;
  }
}

TEST(EnvironmentsTest, CorridorGeometry) {
  CorridorParams p;
  p.width_m = 1.2;
  p.length_m = 10.0;
  p.height_m = 2.0;
  const Environment env = corridor(p);
  const World world(env.mesh);
  const Vec3f o(3.0F, 0.0F, 1.0F);
  EXPECT_NEAR(world.castRay(o, {0.0F, 1.0F, 0.0F}, 10.0F), 0.6F, 1e-4F);
  EXPECT_NEAR(world.castRay(o, {0.0F, -1.0F, 0.0F}, 10.0F), 0.6F, 1e-4F);
  EXPECT_NEAR(world.castRay(o, {0.0F, 0.0F, 1.0F}, 10.0F), 1.0F, 1e-4F);
  EXPECT_NEAR(world.castRay(o, {1.0F, 0.0F, 0.0F}, 20.0F), 7.0F, 1e-3F);
  EXPECT_NEAR(world.castRay(o, {-1.0F, 0.0F, 0.0F}, 20.0F), 3.0F, 1e-3F);
  EXPECT_TRUE(env.success.contains({9.5, 0.0, 0.6}));
  EXPECT_FALSE(env.requires_flight);
}

TEST(EnvironmentsTest, BarrierNeedsFlight) {
  const Environment env = barrierTunnel();
  const World world(env.mesh);
  EXPECT_TRUE(env.requires_flight);
  EXPECT_NEAR(*groundHeight(env, world, {10.0, 0.0}), 1.5, 1e-4);
  // Flying at 2.25 m the barrier is passable.
  EXPECT_TRUE(reachable(env, world, 2.25, 0.35));
}

TEST(EnvironmentsTest, VerticalSinusoidAlternatesFloorAndCeiling) {
  const Environment env = verticalSinusoid();
  const World world(env.mesh);
  int floor_obstacles = 0;
  int ceiling_obstacles = 0;
  for (double x = 2.0; x < 28.0; x += 0.1) {
    const Vec2 xy(x, 1.0 * std::sin(2.0 * std::numbers::pi * x / 20.0));
    const double g = *groundHeight(env, world, xy);
    const float up = world.castRay(Vec3f(xy.x(), xy.y(), 1.5F), {0.0F, 0.0F, 1.0F}, 10.0F);
    floor_obstacles += g > 1.0 ? 1 : 0;
    ceiling_obstacles += up < 1.0F ? 1 : 0;
  }
  EXPECT_GT(floor_obstacles, 5);
  EXPECT_GT(ceiling_obstacles, 5);
  EXPECT_TRUE(env.requires_flight);
}

TEST(EnvironmentsTest, DustyTunnelHasDustInside) {
  const Environment env = dustyTunnel();
  ASSERT_EQ(env.dust.size(), 3U);
  for (const auto& d : env.dust) {
    EXPECT_GT(d.center.x(), 0.0);
    EXPECT_LT(d.center.x(), 30.0);
    EXPECT_GT(d.density, 0.0);
  }
}

TEST(EnvironmentsTest, InvalidParamsThrow) {
  CorridorParams c;
  c.width_m = 0.1;
  EXPECT_THROW(corridor(c), ConfigError);
  CornerParams k;
  k.angle_deg = 170.0;
  EXPECT_THROW(corner(k), ConfigError);
  CurveParams v;
  v.radius_m = 0.5;
  EXPECT_THROW(curve(v), ConfigError);
  SinusoidMazeParams m;
  m.doorway_width_m = 0.5;
  EXPECT_THROW(sinusoidMaze(m), ConfigError);
  RoughTunnelParams r;
  r.roughness_m = 1.0;
  EXPECT_THROW(roughTunnel(r), ConfigError);
  BarrierTunnelParams b;
  b.barrier_height_m = 2.9;
  EXPECT_THROW(barrierTunnel(b), ConfigError);
}

TEST(EnvironmentsTest, RegionContains) {
  Region r{{0.0, 0.0}, {1.0, 2.0}, std::nullopt, 3.0};
  EXPECT_TRUE(r.contains({0.5, 1.0, -100.0}));
  EXPECT_FALSE(r.contains({0.5, 1.0, 3.5}));
  EXPECT_FALSE(r.contains({1.5, 1.0, 0.0}));
}

}  // namespace
}  // namespace burrow::sim
