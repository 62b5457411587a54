// Environments whose floor is not flat at z = 0 (issue 4 hybrid, issue 5 terrain): closed meshes,
// flags against what a rolling and a flying vehicle can reach, ground heights, parameters.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <deque>
#include <numbers>
#include <string>
#include <vector>

#include "burrow/core/error.hpp"
#include "burrow/sim/environments.hpp"
#include "burrow/sim/world.hpp"

namespace burrow::sim {
namespace {

const std::vector<std::string> kFloorNames{"rubble_field", "low_ceiling", "step_up_down",
                                           "vertical_shaft", "rock_field",  "steep_ramp",
                                           "gentle_ramp",  "gravel_bumps"};

Environment make(const std::string& name, std::uint64_t seed = 7) {
  auto env = makeBuiltinEnvironment(name, seed);
  EXPECT_TRUE(env.has_value()) << name;
  return std::move(*env);
}

/// Every ray of a spherical fan from `origin` hits a surface.
void expectNoEscape(const World& world, const Vec3& origin, const std::string& where) {
  for (int e = -8; e <= 8; ++e) {
    const double el = 0.5 * std::numbers::pi * e / 8.0;
    for (int a = 0; a < 360; ++a) {
      const double az = 2.0 * std::numbers::pi * a / 360.0 + 0.001 * e;
      const Vec3f d(static_cast<float>(std::cos(el) * std::cos(az)),
                    static_cast<float>(std::cos(el) * std::sin(az)),
                    static_cast<float>(std::sin(el)));
      const float r = world.castRay(origin.cast<float>(), d, 1000.0F);
      ASSERT_TRUE(std::isfinite(r)) << where << ": escaped at azimuth " << az << " elevation "
                                    << el;
    }
  }
}

Vec3 successCentre(const Environment& env, const World& world) {
  const Vec2 c = 0.5 * (env.success.min + env.success.max);
  const double top = env.ceiling_height_m - 0.05;
  const double g = groundHeightBelow(world, Vec3(c.x(), c.y(), top), 100.0).value_or(0.0);
  return {c.x(), c.y(), g + 0.6};
}

/// A rolling vehicle (0.7 m wide, 0.5 m tall): breadth-first search over a 0.1 m x-y grid on the
/// ground below; a step between neighbouring cells may rise or fall by at most 0.05 m (a 26 deg
/// slope, below kMaxRollableStepM), horizontal rays at 0.1, 0.3 and 0.5 m above the ground must
/// clear 0.35 m, and the space up to 0.55 m above the ground must be free.
bool rollable(const Environment& env, const World& world) {
  const double h = 0.1;
  const auto box = world.bounds();
  const Vec2 origin = env.start_position.head<2>();
  const int i0 = static_cast<int>(std::floor((box.min().x() - origin.x()) / h));
  const int j0 = static_cast<int>(std::floor((box.min().y() - origin.y()) / h));
  const int ni = static_cast<int>(std::ceil((box.max().x() - origin.x()) / h)) - i0 + 1;
  const int nj = static_cast<int>(std::ceil((box.max().y() - origin.y()) / h)) - j0 + 1;
  std::vector<char> seen(static_cast<std::size_t>(ni * nj), 0);
  struct Cell {
    int i, j;
    double g;
  };
  const auto g0 = groundHeightBelow(world, env.start_position, 2.0);
  if (!g0) {
    return false;
  }
  std::deque<Cell> queue{{-i0, -j0, *g0}};
  seen[static_cast<std::size_t>(-j0 * ni - i0)] = 1;
  std::array<Vec3f, 16> fan{};
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 16.0;
    fan[k] = Vec3f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0.0F);
  }
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    const Vec2 xy(origin.x() + (c.i + i0) * h, origin.y() + (c.j + j0) * h);
    if (env.success.contains(Vec3(xy.x(), xy.y(), c.g + 0.2))) {
      return true;
    }
    for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int a = c.i + di;
      const int b = c.j + dj;
      if (a < 0 || b < 0 || a >= ni || b >= nj) {
        continue;
      }
      char& s = seen[static_cast<std::size_t>(b * ni + a)];
      if (s != 0) {
        continue;
      }
      const Vec2 q(origin.x() + (a + i0) * h, origin.y() + (b + j0) * h);
      const auto g = groundHeightBelow(world, Vec3(q.x(), q.y(), c.g + 0.1), 0.2);
      if (!g || std::abs(*g - c.g) > 0.05) {
        continue;  // a wall, a step or a slope too steep (may be reached later from elsewhere)
      }
      const Vec3 foot(q.x(), q.y(), *g + 0.01);
      if (world.castRay(foot.cast<float>(), {0.0F, 0.0F, 1.0F}, 0.55F) < 0.54F) {
        continue;
      }
      bool clear = true;
      for (const double dz : {0.1, 0.3, 0.5}) {
        const Vec3f o(static_cast<float>(q.x()), static_cast<float>(q.y()),
                      static_cast<float>(*g + dz));
        for (const auto& d : fan) {
          clear = clear && world.castRay(o, d, 0.35F) >= 0.35F;
        }
      }
      const Vec3 from(xy.x(), xy.y(), c.g + 0.3);
      if (clear && !world.segmentHits(from, Vec3(q.x(), q.y(), *g + 0.3))) {
        s = 1;
        queue.push_back({a, b, *g});
      }
    }
  }
  return false;
}

/// A flying vehicle: 3D breadth-first search over a 0.2 m grid of points with >= 0.3 m clearance
/// (a 0.6 m sphere) and a kMinFlightHeadroomM tall column (0.5 m above and below) free.
bool flyable(const Environment& env, const World& world) {
  const double h = 0.2;
  const auto box = world.bounds();
  const Vec3 origin = successCentre(env, world);  // search backwards: start at the goal
  const Vec3 lo = box.min().cast<double>();
  const Vec3 hi = box.max().cast<double>();
  const Eigen::Vector3i n0 = ((lo - origin) / h).array().floor().cast<int>();
  const Eigen::Vector3i n1 = ((hi - origin) / h).array().ceil().cast<int>();
  const Eigen::Vector3i n = n1 - n0 + Eigen::Vector3i::Ones();
  std::vector<char> seen(static_cast<std::size_t>(n.prod()), 0);
  auto index = [&](const Eigen::Vector3i& c) {
    const Eigen::Vector3i k = c - n0;
    return static_cast<std::size_t>((k.z() * n.y() + k.y()) * n.x() + k.x());
  };
  auto point = [&](const Eigen::Vector3i& c) { return Vec3(origin + h * c.cast<double>()); };
  auto freeAt = [&](const Vec3& p) {
    if (world.distanceToSurface(p, 0.3) < 0.3) {
      return false;
    }
    const double up = world.castRay(p.cast<float>(), {0.0F, 0.0F, 1.0F}, 5.0F);
    const double down = world.castRay(p.cast<float>(), {0.0F, 0.0F, -1.0F}, 5.0F);
    return up + down >= kMinFlightHeadroomM;
  };
  const Vec3 goal = env.start_position;
  std::deque<Eigen::Vector3i> queue{Eigen::Vector3i::Zero()};
  seen[index(Eigen::Vector3i::Zero())] = 1;
  const std::array<Eigen::Vector3i, 6> steps{
      Eigen::Vector3i(1, 0, 0),  Eigen::Vector3i(-1, 0, 0), Eigen::Vector3i(0, 1, 0),
      Eigen::Vector3i(0, -1, 0), Eigen::Vector3i(0, 0, 1),  Eigen::Vector3i(0, 0, -1)};
  while (!queue.empty()) {
    const Eigen::Vector3i c = queue.front();
    queue.pop_front();
    const Vec3 p = point(c);
    if ((p - goal).head<2>().norm() < 0.5 && std::abs(p.z() - goal.z()) < 0.6) {
      return true;
    }
    for (const auto& d : steps) {
      const Eigen::Vector3i m = c + d;
      if ((m - n0).minCoeff() < 0 || (m - n0 - n).maxCoeff() >= 0) {
        continue;
      }
      char& s = seen[index(m)];
      if (s != 0) {
        continue;
      }
      s = 1;
      const Vec3 q = point(m);
      if (freeAt(q) && !world.segmentHits(p, q)) {
        queue.push_back(m);
      }
    }
  }
  return false;
}

class FloorEnvironmentTest : public ::testing::TestWithParam<std::string> {};

TEST_P(FloorEnvironmentTest, ClosedFromStartMiddleAndGoal) {
  const Environment env = make(GetParam());
  const World world(env.mesh);
  expectNoEscape(world, env.start_position, "start");
  expectNoEscape(world, successCentre(env, world), "success");
  // Low above the floor at a few stations along the route, where floor features meet the walls.
  for (double f : {0.3, 0.45, 0.6}) {
    const Vec2 xy = env.start_position.head<2>() +
                    f * (0.5 * (env.success.min + env.success.max) - env.start_position.head<2>());
    const auto g = groundHeightBelow(world, Vec3(xy.x(), xy.y(), env.ceiling_height_m - 0.01), 50);
    ASSERT_TRUE(g.has_value()) << f;
    expectNoEscape(world, Vec3(xy.x(), xy.y(), *g + 0.05), "station");
  }
}

TEST_P(FloorEnvironmentTest, FlagsMatchWhatRollingAndFlyingReach) {
  const Environment env = make(GetParam());
  const World world(env.mesh);
  EXPECT_EQ(rollable(env, world), !env.requires_flight) << GetParam();
  EXPECT_EQ(flyable(env, world), !env.requires_rolling) << GetParam();
  EXPECT_FALSE(env.requires_flight && env.requires_rolling);
  EXPECT_EQ(env.requires_rolling, env.min_headroom_m < kMinFlightHeadroomM);
  EXPECT_GT(env.min_headroom_m, 0.4);
}

TEST_P(FloorEnvironmentTest, StartsOnTheFlatFloorBelowTheCeiling) {
  const Environment env = make(GetParam());
  const World world(env.mesh);
  EXPECT_NEAR(*groundHeightBelow(world, env.start_position, 1.0), 0.0, 1e-4);
  EXPECT_NEAR(*groundHeight(env, world, env.start_position.head<2>()), 0.0, 1e-4);
  EXPECT_LE(world.bounds().max().z(), env.ceiling_height_m + 1e-4);
  EXPECT_GE(world.distanceToSurface(env.start_position, 5.0), 0.5);
}

INSTANTIATE_TEST_SUITE_P(Floors, FloorEnvironmentTest, ::testing::ValuesIn(kFloorNames),
                         [](const auto& param) { return param.param; });

// The same searches agree with the flags of the flat-floor suite too.
TEST(FloorEnvironments, FlagsOfTheWholeSuite) {
  for (const auto& name : builtinEnvironmentNames()) {
    const Environment env = make(name);
    const World world(env.mesh);
    EXPECT_EQ(rollable(env, world), !env.requires_flight) << name;
    EXPECT_EQ(flyable(env, world), !env.requires_rolling) << name;
  }
}

TEST(FloorEnvironments, SeededOnesAreDeterministic) {
  for (const char* name : {"rubble_field", "rock_field", "gravel_bumps"}) {
    const Environment a = make(name, 3);
    const Environment b = make(name, 3);
    const Environment c = make(name, 4);
    EXPECT_EQ(a.mesh.vertices, b.mesh.vertices) << name;
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles) << name;
    EXPECT_NE(a.mesh.vertices, c.mesh.vertices) << name;
  }
}

TEST(FloorEnvironments, StepHeights) {
  const Environment env = stepUpDown();
  const World world(env.mesh);
  EXPECT_TRUE(env.requires_flight);
  EXPECT_NEAR(*groundHeight(env, world, {5.0, 0.0}), 0.0, 1e-4);
  EXPECT_NEAR(*groundHeight(env, world, {10.0, 0.5}), 0.4, 1e-4);
  EXPECT_NEAR(*groundHeight(env, world, {15.0, -0.5}), 0.0, 1e-4);
  EXPECT_NEAR(env.min_headroom_m, 2.6, 1e-9);
  StepParams low;
  low.step_height_m = 0.05;
  EXPECT_FALSE(stepUpDown(low).requires_flight);
}

TEST(FloorEnvironments, RampSlopes) {
  for (const auto& [name, slope] : {std::pair{"steep_ramp", 35.0}, {"gentle_ramp", 9.0}}) {
    const Environment env = make(name);
    const World world(env.mesh);
    const double t = std::tan(slope * std::numbers::pi / 180.0);
    const double foot = 6.0;
    EXPECT_NEAR(*groundHeight(env, world, {foot - 0.5, 0.0}), 0.0, 1e-4) << name;
    EXPECT_NEAR(*groundHeight(env, world, {foot + 0.4 / t, 0.3}), 0.4, 1e-3) << name;
    EXPECT_NEAR(*groundHeight(env, world, {18.0, -0.3}), 1.0, 1e-4) << name;
    EXPECT_EQ(env.requires_flight, slope > kMaxRollableSlopeDeg) << name;
    EXPECT_NEAR(env.ceiling_height_m, 3.5, 1e-9);
    EXPECT_NEAR(env.min_headroom_m, 2.5, 1e-9);
  }
}

TEST(FloorEnvironments, LowCeilingGap) {
  const Environment env = make("low_ceiling");
  const World world(env.mesh);
  EXPECT_TRUE(env.requires_rolling);
  EXPECT_FALSE(env.requires_flight);
  EXPECT_NEAR(env.min_headroom_m, 0.6, 1e-9);
  const Vec3f under(9.0F, 0.0F, 0.1F);
  EXPECT_NEAR(world.castRay(under, {0.0F, 0.0F, 1.0F}, 5.0F), 0.5F, 1e-4F);
  EXPECT_NEAR(world.castRay({4.0F, 0.0F, 0.1F}, {0.0F, 0.0F, 1.0F}, 5.0F), 2.4F, 1e-4F);
  EXPECT_NEAR(*groundHeight(env, world, {9.0, 0.0}), 0.0, 1e-4);
}

TEST(FloorEnvironments, RocksAreTallAndRoughGravelIsLow) {
  for (const auto& [name, lo, hi] :
       {std::tuple{"rock_field", 0.15, 0.3}, {"rubble_field", 0.35, 0.7}}) {
    const Environment env = make(name);
    const World world(env.mesh);
    double top = 0.0;
    int raised = 0;
    int samples = 0;
    for (double x = 7.1; x < 11.9; x += 0.05) {
      for (double y = -1.0; y <= 1.0; y += 0.05) {
        const double g = *groundHeight(env, world, {x, y});
        top = std::max(top, g);
        raised += g > 0.1 ? 1 : 0;
        ++samples;
      }
    }
    EXPECT_LE(top, hi + 1e-3) << name;
    EXPECT_GE(top, lo) << name;
    EXPECT_GT(raised, samples / 3) << name;
    EXPECT_NEAR(*groundHeight(env, world, {5.0, 0.0}), 0.0, 1e-4) << name;
    EXPECT_NEAR(*groundHeight(env, world, {14.0, 0.0}), 0.0, 1e-4) << name;
  }
  const Environment gravel = make("gravel_bumps");
  const World world(gravel.mesh);
  double top = 0.0;
  double max_step = 0.0;
  int bumpy = 0;
  int samples = 0;
  for (double y = -1.0; y <= 1.0; y += 0.05) {
    double prev = *groundHeight(gravel, world, {6.9, y});
    for (double x = 6.95; x < 12.1; x += 0.05) {
      const double g = *groundHeight(gravel, world, {x, y});
      top = std::max(top, g);
      max_step = std::max(max_step, std::abs(g - prev));
      bumpy += g > 0.005 ? 1 : 0;
      ++samples;
      prev = g;
    }
  }
  EXPECT_LE(top, 0.04 + 1e-4);
  EXPECT_GE(top, 0.03);
  EXPECT_LT(max_step, 0.5 * kMaxRollableStepM);
  EXPECT_GT(bumpy, samples / 5);
  EXPECT_FALSE(gravel.requires_flight);
}

TEST(FloorEnvironments, VerticalShaftLevels) {
  const Environment env = verticalShaft();
  const World world(env.mesh);
  EXPECT_TRUE(env.requires_flight);
  EXPECT_NEAR(env.ceiling_height_m, 7.5, 1e-9);
  ASSERT_TRUE(env.success.z_min.has_value());
  EXPECT_NEAR(*env.success.z_min, 5.0, 1e-9);
  EXPECT_TRUE(env.success.contains({21.5, 0.0, 5.5}));
  EXPECT_FALSE(env.success.contains({21.5, 0.0, 1.0}));
  // Lower tunnel, shaft bottom, gallery.
  EXPECT_NEAR(*groundHeightBelow(world, {5.0, 0.0, 1.0}, 5.0), 0.0, 1e-4);
  EXPECT_NEAR(*groundHeightBelow(world, {11.0, 0.0, 6.0}, 10.0), 0.0, 1e-4);
  EXPECT_NEAR(*groundHeightBelow(world, {18.0, 0.0, 6.0}, 10.0), 5.0, 1e-4);
  EXPECT_FALSE(groundHeightBelow(world, {18.0, 0.0, 6.0}, 0.5).has_value());
  EXPECT_NEAR(*groundHeight(env, world, {18.0, 0.0}), 5.0, 1e-4);
  EXPECT_NEAR(*groundHeight(env, world, {5.0, 0.0}), 0.0, 1e-4);
  EXPECT_NEAR(*ceilingHeightAbove(world, {5.0, 0.0, 1.0}, 10.0), 2.5, 1e-4);
  EXPECT_NEAR(*ceilingHeightAbove(world, {11.0, 0.0, 1.0}, 10.0), 7.5, 1e-4);
  EXPECT_NEAR(*ceilingHeightAbove(world, {18.0, 0.0, 6.0}, 10.0), 7.5, 1e-4);
  EXPECT_FALSE(ceilingHeightAbove(world, {18.0, 0.0, 6.0}, 1.0).has_value());
  // The lower tunnel ends at the shaft; the shaft rises to the gallery ceiling.
  EXPECT_NEAR(world.castRay({5.0F, 0.0F, 1.0F}, {1.0F, 0.0F, 0.0F}, 50.0F), 7.5F, 1e-4F);
  EXPECT_NEAR(world.castRay({11.0F, 0.0F, 1.0F}, {0.0F, 0.0F, 1.0F}, 50.0F), 6.5F, 1e-4F);
}

TEST(FloorEnvironments, GroundHeightBelowSkipsUndersides) {
  const Environment env = make("rubble_field");
  const World world(env.mesh);
  // Inside the low-ceiling box a ray down starts under nothing and finds the floor.
  const Environment low = make("low_ceiling");
  const World low_world(low.mesh);
  EXPECT_NEAR(*groundHeightBelow(low_world, {9.0, 0.0, 1.5}, 5.0), 0.0, 1e-4);
  EXPECT_NEAR(*ceilingHeightAbove(low_world, {9.0, 0.0, 0.2}, 5.0), 0.6, 1e-4);
  EXPECT_NEAR(*ceilingHeightAbove(low_world, {4.0, 0.0, 0.2}, 5.0), 2.5, 1e-4);
  // Inside a rock, casting up passes its top: the ceiling.
  const Environment step = make("step_up_down");
  const World step_world(step.mesh);
  EXPECT_NEAR(*ceilingHeightAbove(step_world, {10.0, 0.0, 0.2}, 5.0), 3.0, 1e-4);
  EXPECT_NEAR(*groundHeightBelow(step_world, {10.0, 0.0, 1.0}, 5.0), 0.4, 1e-4);
  EXPECT_FALSE(groundHeightBelow(world, {5.0, 0.0, 1.0}, 0.0).has_value());
  EXPECT_FALSE(groundHeightBelow(world, {5.0, 0.0, std::nan("")}, 1.0).has_value());
}

TEST(FloorEnvironments, InvalidParamsThrow) {
  RockFieldParams r;
  r.min_height_m = 0.05;
  EXPECT_THROW(rockField(r), ConfigError);
  r = {};
  r.spacing_m = 1.0;  // gaps as wide as the vehicle
  EXPECT_THROW(rockField(r), ConfigError);
  r = {};
  r.field_length_m = 20.0;
  EXPECT_THROW(rockField(r), ConfigError);
  LowCeilingParams l;
  l.gap_m = 1.2;  // flyable
  EXPECT_THROW(lowCeiling(l), ConfigError);
  l.gap_m = 0.3;  // not even rollable
  EXPECT_THROW(lowCeiling(l), ConfigError);
  StepParams s;
  s.step_height_m = 2.0;
  EXPECT_THROW(stepUpDown(s), ConfigError);
  RampParams p;
  p.slope_deg = 1.0;
  EXPECT_THROW(ramp(p), ConfigError);
  p = {};
  p.slope_deg = 3.0;  // the ramp would run past the end
  EXPECT_THROW(ramp(p), ConfigError);
  GravelBumpsParams g;
  g.max_bump_height_m = 0.08;
  EXPECT_THROW(gravelBumps(g), ConfigError);
  g = {};
  g.min_bump_radius_m = 0.03;
  EXPECT_THROW(gravelBumps(g), ConfigError);
  VerticalShaftParams v;
  v.upper_floor_m = 2.0;
  EXPECT_THROW(verticalShaft(v), ConfigError);
  v = {};
  v.width_m = 0.5;
  EXPECT_THROW(verticalShaft(v), ConfigError);
}

}  // namespace
}  // namespace burrow::sim
