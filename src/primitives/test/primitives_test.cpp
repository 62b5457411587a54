#include "burrow/primitives/primitives.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "burrow/core/angles.hpp"
#include "burrow/core/error.hpp"

namespace burrow {
namespace {

constexpr double kPi = std::numbers::pi;

PrimitiveParams aerialParams() {
  PrimitiveParams p;
  p.elevations_rad = {0.0, deg2rad(15.0), deg2rad(-15.0)};
  return p;
}

PrimitiveParams realSenseParams() {
  PrimitiveParams p;
  p.fov_rad = deg2rad(86.0);
  return p;
}

std::vector<const Primitive*> regular(const PrimitiveSet& set) {
  std::vector<const Primitive*> out;
  for (const auto& prim : set.primitives) {
    if (prim.kind == PrimitiveKind::Regular) {
      out.push_back(&prim);
    }
  }
  return out;
}

TEST(PrimitiveGenerator, CountsPerMode) {
  for (const bool yaw : {false, true}) {
    PrimitiveParams params = aerialParams();
    params.yaw_primitive = yaw;
    const PrimitiveGenerator gen(params);
    PrimitiveSet set;
    gen.generate({}, MobilityMode::Ground, set);
    EXPECT_EQ(set.primitives.size(), 51u + (yaw ? 1u : 0u));
    EXPECT_EQ(set.primitives.size(), gen.primitiveCount(MobilityMode::Ground));
    EXPECT_EQ(set.samples_per_primitive, 20u);
    EXPECT_EQ(set.samples.size(), set.primitives.size() * 20u);
    gen.generate({}, MobilityMode::Aerial, set);
    EXPECT_EQ(set.primitives.size(), 3u * 51u + (yaw ? 1u : 0u));
    EXPECT_EQ(set.primitives.size(), gen.primitiveCount(MobilityMode::Aerial));
    EXPECT_EQ(set.samples.size(), set.primitives.size() * 20u);
  }
}

TEST(PrimitiveGenerator, EndpointsAtHorizonAndTrajectoriesMeetThem) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-50.0, 50.0);
  std::uniform_real_distribution<double> vel(-1.0, 1.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const PrimitiveGenerator gen(aerialParams());
  const double T = gen.params().horizon_m / gen.params().speed_mps;
  PrimitiveSet set;
  for (int i = 0; i < 200; ++i) {
    PrimitiveStart start;
    start.position = {pos(rng), pos(rng), pos(rng)};
    start.velocity = {vel(rng), vel(rng), vel(rng)};
    start.acceleration = {vel(rng), vel(rng), vel(rng)};
    start.heading_rad = angle(rng);
    const MobilityMode mode = i % 2 == 0 ? MobilityMode::Aerial : MobilityMode::Ground;
    gen.generate(start, mode, set);
    for (std::size_t j = 0; j < set.primitives.size(); ++j) {
      const Primitive& prim = set.primitives[j];
      if (prim.kind != PrimitiveKind::Regular) {
        continue;
      }
      EXPECT_NEAR((prim.endpoint - start.position).norm(), 2.0, 1e-9);
      EXPECT_DOUBLE_EQ(prim.trajectory.duration, T);
      EXPECT_LT((prim.trajectory.position(T) - prim.endpoint).norm(), 1e-9);
      EXPECT_LT((prim.trajectory.position(0.0) - start.position).norm(), 1e-9);
      EXPECT_LT(prim.trajectory.acceleration(T).norm(), 1e-9);
      const Vec3f last = set.samples[(j + 1) * set.samples_per_primitive - 1];
      EXPECT_LT((last.cast<double>() - prim.endpoint).norm(), 1e-4);
    }
  }
}

TEST(PrimitiveGenerator, MatchesDirectQuinticSolveAndIsFeasible) {
  // Oracle: generate() builds the trajectories by linearity; compare with a direct solve from the
  // documented boundary conditions, and the flags with isFeasible().
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> pos(-20.0, 20.0);
  std::uniform_real_distribution<double> vel(-1.5, 1.5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  PrimitiveParams params = aerialParams();
  params.speed_mps = 1.2;
  params.horizon_m = 2.5;
  params.limits.max_speed_mps = 2.0;
  params.limits.max_acceleration_mps2 = 3.0;
  params.limits.max_yaw_rate_rad_s = 2.0;
  int feasible = 0;
  int infeasible = 0;
  PrimitiveSet set;
  for (int i = 0; i < 300; ++i) {
    params.limits.non_holonomic = i % 3 == 0;
    const PrimitiveGenerator gen(params);
    PrimitiveStart start;
    start.position = {pos(rng), pos(rng), pos(rng)};
    start.velocity = {vel(rng), vel(rng), 0.3 * vel(rng)};
    start.acceleration = {vel(rng), vel(rng), vel(rng)};
    start.heading_rad = angle(rng);
    const MobilityMode mode = i % 2 == 0 ? MobilityMode::Aerial : MobilityMode::Ground;
    gen.generate(start, mode, set);
    Vec3 v0 = start.velocity;
    Vec3 a0 = start.acceleration;
    if (mode == MobilityMode::Ground) {
      const Vec3 forward{std::cos(start.heading_rad), std::sin(start.heading_rad), 0.0};
      if (params.limits.non_holonomic) {
        v0 = v0.dot(forward) * forward;
      }
      v0.z() = 0.0;
      a0.z() = 0.0;
    }
    const double T = params.horizon_m / params.speed_mps;
    for (const Primitive* prim : regular(set)) {
      EXPECT_NEAR(prim->direction.norm(), 1.0, 1e-12);
      EXPECT_LT((prim->endpoint - start.position - params.horizon_m * prim->direction).norm(),
                1e-9);
      const Trajectory3 direct =
          Trajectory3::fromBoundary(start.position, v0, a0, prim->endpoint,
                                    params.speed_mps * prim->direction, Vec3::Zero(), T);
      for (int axis = 0; axis < 3; ++axis) {
        for (int c = 0; c < 6; ++c) {
          EXPECT_NEAR(prim->trajectory.axis[axis].c[c], direct.axis[axis].c[c],
                      1e-9 * (1.0 + std::abs(direct.axis[axis].c[c])));
        }
      }
      EXPECT_EQ(prim->feasible, isFeasible(direct, params.limits, params.samples));
      (prim->feasible ? feasible : infeasible) += 1;
    }
  }
  // Both outcomes occur, so the comparison above means something.
  EXPECT_GT(feasible, 1000);
  EXPECT_GT(infeasible, 1000);
}

TEST(PrimitiveGenerator, SamplesAreAtEvenTimesAfterTheStart) {
  const PrimitiveGenerator gen(aerialParams());
  PrimitiveStart start;
  start.position = {1.0, 2.0, 3.0};
  start.velocity = {0.5, 0.1, 0.0};
  PrimitiveSet set;
  gen.generate(start, MobilityMode::Aerial, set);
  const double T = 2.0;
  for (std::size_t j = 0; j < set.primitives.size(); ++j) {
    for (std::uint32_t k = 0; k < set.samples_per_primitive; ++k) {
      const Vec3 expected = set.primitives[j].trajectory.position((k + 1) * T / 20.0);
      const Vec3f sample = set.samples[j * set.samples_per_primitive + k];
      EXPECT_LT((sample.cast<double>() - expected).norm(), 1e-5);
    }
  }
}

TEST(PrimitiveGenerator, ElevationRowsInOrder) {
  const PrimitiveGenerator gen(aerialParams());
  PrimitiveSet set;
  PrimitiveStart start;
  start.position = {0.0, 0.0, 1.0};
  gen.generate(start, MobilityMode::Aerial, set);
  const std::vector<double> rows = {0.0, deg2rad(15.0), deg2rad(-15.0)};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t j = 0; j < 51; ++j) {
      const Primitive& prim = set.primitives[r * 51 + j];
      EXPECT_DOUBLE_EQ(prim.elevation_rad, rows[r]);
      const Vec3 d = prim.endpoint - start.position;
      EXPECT_NEAR(std::asin(d.z() / d.norm()), rows[r], 1e-12);
    }
  }
}

TEST(PrimitiveGenerator, GroundKeepsStartHeight) {
  const PrimitiveGenerator gen(aerialParams());  // elevation rows are ignored on the ground
  PrimitiveStart start;
  start.position = {3.0, -1.0, 1.3};
  start.velocity = {0.8, 0.2, 0.4};
  start.acceleration = {0.1, 0.0, -0.6};
  PrimitiveSet set;
  gen.generate(start, MobilityMode::Ground, set);
  ASSERT_EQ(set.primitives.size(), 52u);
  for (const Primitive* prim : regular(set)) {
    EXPECT_DOUBLE_EQ(prim->endpoint.z(), 1.3);
    EXPECT_DOUBLE_EQ(prim->elevation_rad, 0.0);
  }
  for (const Vec3f& s : set.samples) {
    EXPECT_NEAR(s.z(), 1.3F, 1e-6F);
  }
}

TEST(PrimitiveGenerator, RealSenseFieldOfViewIncludesBothEdges) {
  const PrimitiveGenerator gen(realSenseParams());
  PrimitiveSet set;
  gen.generate({}, MobilityMode::Ground, set);
  const auto prims = regular(set);
  ASSERT_EQ(prims.size(), 51u);
  const double half = deg2rad(43.0);
  EXPECT_NEAR(prims.front()->azimuth_rad, -half, 1e-12);
  EXPECT_NEAR(prims.back()->azimuth_rad, half, 1e-12);
  const double spacing = deg2rad(86.0) / 50.0;
  for (std::size_t j = 0; j < prims.size(); ++j) {
    EXPECT_LE(std::abs(prims[j]->azimuth_rad), half + 1e-12);
    const double direction = std::atan2(prims[j]->endpoint.y(), prims[j]->endpoint.x());
    EXPECT_LE(std::abs(direction), half + 1e-12);
    if (j > 0) {
      EXPECT_NEAR(prims[j]->azimuth_rad - prims[j - 1]->azimuth_rad, spacing, 1e-12);
    }
  }
  EXPECT_NEAR(prims[25]->azimuth_rad, 0.0, 1e-12);  // straight ahead for an odd count
}

TEST(PrimitiveGenerator, FullCircleHasNoDuplicateAtPi) {
  for (const std::uint32_t n : {51u, 8u, 1u, 2u}) {
    PrimitiveParams params;
    params.azimuth_count = n;
    const PrimitiveGenerator gen(params);
    PrimitiveSet set;
    gen.generate({}, MobilityMode::Ground, set);
    const auto prims = regular(set);
    ASSERT_EQ(prims.size(), n);
    bool has_zero = false;
    for (std::size_t j = 0; j < n; ++j) {
      const double az = prims[j]->azimuth_rad;
      EXPECT_GE(az, -kPi - 1e-12) << "n=" << n;
      EXPECT_LT(az, kPi - 1e-9) << "n=" << n;
      has_zero = has_zero || std::abs(az) < 1e-12;
      if (j > 0) {
        EXPECT_NEAR(az - prims[j - 1]->azimuth_rad, 2.0 * kPi / n, 1e-12) << "n=" << n;
      }
      for (std::size_t m = 0; m < j; ++m) {
        EXPECT_GT((prims[j]->endpoint - prims[m]->endpoint).norm(), 1e-6) << "n=" << n;
      }
    }
    EXPECT_TRUE(has_zero) << "n=" << n;
  }
}

TEST(PrimitiveGenerator, HeadingRotatesTheFan) {
  const PrimitiveGenerator gen(realSenseParams());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  PrimitiveSet base;
  PrimitiveSet rotated;
  PrimitiveStart start;
  start.position = {1.0, 1.0, 0.0};
  gen.generate(start, MobilityMode::Ground, base);
  for (int i = 0; i < 50; ++i) {
    start.heading_rad = angle(rng);
    gen.generate(start, MobilityMode::Ground, rotated);
    const Eigen::AngleAxisd rotation(start.heading_rad, Vec3::UnitZ());
    for (std::size_t j = 0; j < base.primitives.size(); ++j) {
      if (base.primitives[j].kind != PrimitiveKind::Regular) {
        continue;
      }
      EXPECT_DOUBLE_EQ(rotated.primitives[j].azimuth_rad, base.primitives[j].azimuth_rad);
      const Vec3 expected =
          start.position + rotation * (base.primitives[j].endpoint - start.position);
      EXPECT_LT((rotated.primitives[j].endpoint - expected).norm(), 1e-9);
      const Vec3 d = rotated.primitives[j].endpoint - start.position;
      EXPECT_NEAR(angleDifference(std::atan2(d.y(), d.x()), start.heading_rad),
                  rotated.primitives[j].azimuth_rad, 1e-9);
    }
  }
}

TEST(PrimitiveGenerator, FinalVelocityPointsAlongTheEndpointDirection) {
  PrimitiveParams params = aerialParams();
  params.speed_mps = 0.7;
  const PrimitiveGenerator gen(params);
  PrimitiveStart start;
  start.position = {-2.0, 4.0, 1.0};
  start.velocity = {0.3, -0.2, 0.1};
  start.heading_rad = 0.4;
  PrimitiveSet set;
  gen.generate(start, MobilityMode::Aerial, set);
  for (const Primitive* prim : regular(set)) {
    const double T = prim->trajectory.duration;
    EXPECT_NEAR(T, 2.0 / 0.7, 1e-12);
    const Vec3 expected = 0.7 * (prim->endpoint - start.position).normalized();
    EXPECT_LT((prim->trajectory.velocity(T) - expected).norm(), 1e-9);
    EXPECT_LT((prim->trajectory.velocity(0.0) - start.velocity).norm(), 1e-9);
  }
}

TEST(PrimitiveGenerator, NonHolonomicGroundProjectsStartVelocityOnHeading) {
  PrimitiveParams params;
  params.limits.non_holonomic = true;
  const PrimitiveGenerator gen(params);
  PrimitiveSet set;
  PrimitiveStart start;
  start.velocity = {0.3, 1.0, 0.2};
  start.acceleration = {0.1, 0.2, 0.5};
  start.heading_rad = kPi / 2.0;
  gen.generate(start, MobilityMode::Ground, set);
  for (const Primitive* prim : regular(set)) {
    EXPECT_LT((prim->trajectory.velocity(0.0) - Vec3(0.0, 1.0, 0.0)).norm(), 1e-12);
    EXPECT_LT((prim->trajectory.acceleration(0.0) - Vec3(0.1, 0.2, 0.0)).norm(), 1e-12);
  }
  // Reversing keeps its sign.
  start.velocity = {0.5, -0.4, 0.0};
  start.heading_rad = kPi;
  gen.generate(start, MobilityMode::Ground, set);
  EXPECT_LT((set.primitives[0].trajectory.velocity(0.0) - Vec3(0.5, 0.0, 0.0)).norm(), 1e-12);

  // Holonomic ground keeps the lateral velocity; aerial keeps everything.
  const PrimitiveGenerator holonomic{PrimitiveParams{}};
  start.velocity = {0.3, 1.0, 0.2};
  holonomic.generate(start, MobilityMode::Ground, set);
  EXPECT_LT((set.primitives[0].trajectory.velocity(0.0) - Vec3(0.3, 1.0, 0.0)).norm(), 1e-12);
  holonomic.generate(start, MobilityMode::Aerial, set);
  EXPECT_LT((set.primitives[0].trajectory.velocity(0.0) - start.velocity).norm(), 1e-12);
}

TEST(PrimitiveGenerator, FeasibilityFlags) {
  // Peak values along these primitives (start 1 m/s straight ahead, 2 m horizon, 2 s): speed
  // < 2.1 m/s, acceleration < 4 m/s^2, yaw rate ~1.6 (45 deg), ~3.9 (90 deg), ~9.3 rad/s (135 deg).
  // Speed and acceleration limits are set above those so only the yaw rate decides.
  PrimitiveParams params;
  params.azimuth_count = 8;  // azimuths every 45 deg: -180, +-135, +-90, +-45, 0
  params.limits.non_holonomic = true;
  params.limits.max_yaw_rate_rad_s = 0.5;
  params.limits.max_speed_mps = 3.0;
  params.limits.max_acceleration_mps2 = 10.0;
  PrimitiveStart start;
  start.velocity = {1.0, 0.0, 0.0};
  PrimitiveSet set;
  const PrimitiveGenerator tight(params);
  tight.generate(start, MobilityMode::Ground, set);
  ASSERT_EQ(set.primitives.size(), 9u);
  for (const Primitive* prim : regular(set)) {
    const double az = std::abs(prim->azimuth_rad);
    SCOPED_TRACE(testing::Message() << "azimuth " << rad2deg(prim->azimuth_rad));
    if (az < 1e-9) {
      EXPECT_TRUE(prim->feasible) << "straight ahead";
    } else if (az < kPi - 1e-9) {
      EXPECT_FALSE(prim->feasible) << "turn at speed with a tight yaw-rate limit";
    } else {
      // Straight back along the heading line: stop and reverse, no yaw needed.
      EXPECT_TRUE(prim->feasible);
    }
    EXPECT_EQ(prim->feasible, isFeasible(prim->trajectory, params.limits, params.samples));
  }

  params.limits.max_yaw_rate_rad_s = 5.0;
  const PrimitiveGenerator relaxed(params);
  relaxed.generate(start, MobilityMode::Ground, set);
  for (const Primitive* prim : regular(set)) {
    const double az = std::abs(prim->azimuth_rad);
    SCOPED_TRACE(testing::Message() << "azimuth " << rad2deg(prim->azimuth_rad));
    if (az < deg2rad(100.0)) {
      EXPECT_TRUE(prim->feasible);
    } else if (az < deg2rad(170.0)) {
      EXPECT_FALSE(prim->feasible) << "sharp reversal at speed";
    }
  }
  EXPECT_TRUE(set.primitives.back().feasible);  // the yaw primitive holds still

  params.limits.non_holonomic = false;
  params.limits.max_yaw_rate_rad_s = 0.5;
  const PrimitiveGenerator holonomic(params);
  holonomic.generate(start, MobilityMode::Ground, set);
  for (const Primitive& prim : set.primitives) {
    EXPECT_TRUE(prim.feasible) << "holonomic: yaw rate is not a constraint";
  }

  // The nominal speed as the limit: the curved primitives overshoot it by more than 5%.
  params.limits.max_speed_mps = 1.0;
  const PrimitiveGenerator at_limit(params);
  at_limit.generate(start, MobilityMode::Ground, set);
  EXPECT_TRUE(set.primitives[4].feasible);   // azimuth 0
  EXPECT_FALSE(set.primitives[5].feasible);  // azimuth 45 deg, peak speed ~1.2 m/s
}

TEST(IsFeasible, SpeedAccelerationAndVerticalLimits) {
  MotionLimits limits;
  const Vec3 zero = Vec3::Zero();
  // Straight at the limit speed: feasible (the 5% tolerance is not even needed).
  const Trajectory3 straight =
      Trajectory3::fromBoundary(zero, Vec3(1, 0, 0), zero, Vec3(2, 0, 0), Vec3(1, 0, 0), zero, 2.0);
  EXPECT_TRUE(isFeasible(straight, limits, 20));
  // Over the speed limit only at the very end: the check includes t = T.
  const Trajectory3 fast_end = Trajectory3::fromBoundary(zero, Vec3(1, 0, 0), zero, Vec3(2, 0, 0),
                                                         Vec3(1.2, 0, 0), zero, 2.0);
  EXPECT_FALSE(isFeasible(fast_end, limits, 2));
  // 3% over the speed limit is within the tolerance.
  const Trajectory3 slightly_fast = Trajectory3::fromBoundary(
      zero, Vec3(1.03, 0, 0), zero, Vec3(2.06, 0, 0), Vec3(1.03, 0, 0), zero, 2.0);
  EXPECT_TRUE(isFeasible(slightly_fast, limits, 20));
  // Acceleration over the limit at the start only.
  const Trajectory3 hard_start =
      Trajectory3::fromBoundary(zero, zero, Vec3(3, 0, 0), Vec3(0.5, 0, 0), zero, zero, 2.0);
  EXPECT_FALSE(isFeasible(hard_start, limits, 2));
  // Climbing at 0.8 m/s with a 0.5 m/s vertical limit.
  const Trajectory3 climb = Trajectory3::fromBoundary(zero, Vec3(0, 0, 0.8), zero, Vec3(0, 0, 1.6),
                                                      Vec3(0, 0, 0.8), zero, 2.0);
  EXPECT_FALSE(isFeasible(climb, limits, 20));
  limits.max_vertical_speed_mps = 1.0;
  EXPECT_TRUE(isFeasible(climb, limits, 20));
}

TEST(IsFeasible, YawRateIgnoredBelowTurnInPlaceSpeedAndWhenHolonomic) {
  MotionLimits limits;
  limits.max_yaw_rate_rad_s = 0.1;
  const Vec3 zero = Vec3::Zero();
  // A curve at speed: the heading must turn by 90 deg in 2 s.
  const Trajectory3 curve = Trajectory3::fromBoundary(zero, Vec3(1, 0, 0), zero, Vec3(1.4, 1.4, 0),
                                                      Vec3(0, 1, 0), zero, 2.0);
  limits.non_holonomic = false;
  limits.max_acceleration_mps2 = 100.0;
  limits.max_speed_mps = 10.0;
  EXPECT_TRUE(isFeasible(curve, limits, 20));
  limits.non_holonomic = true;
  EXPECT_FALSE(isFeasible(curve, limits, 20));
  // The same shape at 1/100 of the speed: always below the turn-in-place speed.
  const Trajectory3 slow = Trajectory3::fromBoundary(
      zero, Vec3(0.01, 0, 0), zero, Vec3(0.014, 0.014, 0), Vec3(0, 0.01, 0), zero, 2.0);
  EXPECT_TRUE(isFeasible(slow, limits, 20));
}

TEST(PrimitiveGenerator, VerticalSpeedLimitRejectsSteepRows) {
  PrimitiveParams params = aerialParams();
  params.speed_mps = 1.0;
  params.limits.max_vertical_speed_mps = 0.1;
  const PrimitiveGenerator gen(params);
  PrimitiveStart start;
  start.velocity = {1.0, 0.0, 0.0};
  PrimitiveSet set;
  gen.generate(start, MobilityMode::Aerial, set);
  const Primitive& level = set.primitives[25];  // row 0, straight ahead
  ASSERT_NEAR(level.azimuth_rad, 0.0, 1e-12);
  EXPECT_TRUE(level.feasible);
  EXPECT_FALSE(set.primitives[51 + 25].feasible);      // +15 deg
  EXPECT_FALSE(set.primitives[2 * 51 + 25].feasible);  // -15 deg
}

TEST(PrimitiveGenerator, YawPrimitiveIsLastAndOnlyWhenEnabled) {
  for (const double fov : {deg2rad(86.0), 2.0 * kPi}) {
    PrimitiveParams params = aerialParams();
    params.fov_rad = fov;
    PrimitiveStart start;
    start.position = {4.0, -3.0, 2.0};
    start.velocity = {0.5, 0.5, 0.0};
    start.heading_rad = 1.0;
    PrimitiveSet set;
    for (const MobilityMode mode : {MobilityMode::Ground, MobilityMode::Aerial}) {
      const PrimitiveGenerator gen(params);
      gen.generate(start, mode, set);
      const auto yaw_count =
          std::count_if(set.primitives.begin(), set.primitives.end(),
                        [](const Primitive& p) { return p.kind == PrimitiveKind::Yaw; });
      EXPECT_EQ(yaw_count, 1);
      const Primitive& yaw = set.primitives.back();
      EXPECT_EQ(yaw.kind, PrimitiveKind::Yaw);
      EXPECT_EQ(yaw.endpoint, start.position);
      EXPECT_NEAR(yaw.direction.z(), 0.0, 1e-12);
      EXPECT_NEAR(angleDifference(std::atan2(yaw.direction.y(), yaw.direction.x()),
                                  start.heading_rad + yaw.azimuth_rad),
                  0.0, 1e-12);
      EXPECT_TRUE(yaw.feasible);
      if (fov < 2.0 * kPi) {
        EXPECT_GT(std::abs(yaw.azimuth_rad), fov / 2.0);
        EXPECT_LE(std::abs(yaw.azimuth_rad), kPi);
      } else {
        EXPECT_DOUBLE_EQ(std::abs(yaw.azimuth_rad), kPi);
      }
      const std::size_t first = (set.primitives.size() - 1) * set.samples_per_primitive;
      for (std::size_t k = first; k < set.samples.size(); ++k) {
        EXPECT_EQ(set.samples[k], start.position.cast<float>());
      }
      for (const double t : {0.0, 0.5, yaw.trajectory.duration}) {
        EXPECT_LT((yaw.trajectory.position(t) - start.position).norm(), 1e-12);
        EXPECT_LT(yaw.trajectory.velocity(t).norm(), 1e-12);
      }

      params.yaw_primitive = false;
      const PrimitiveGenerator without(params);
      without.generate(start, mode, set);
      EXPECT_TRUE(std::none_of(set.primitives.begin(), set.primitives.end(),
                               [](const Primitive& p) { return p.kind == PrimitiveKind::Yaw; }));
      params.yaw_primitive = true;
    }
  }
}

TEST(PrimitiveGenerator, ReusesOutputMemory) {
  const PrimitiveGenerator gen(aerialParams());
  PrimitiveSet set;
  gen.generate({}, MobilityMode::Aerial, set);
  const auto* prims = set.primitives.data();
  const auto* samples = set.samples.data();
  PrimitiveStart start;
  start.heading_rad = 0.3;
  gen.generate(start, MobilityMode::Ground, set);
  gen.generate(start, MobilityMode::Aerial, set);
  EXPECT_EQ(set.primitives.data(), prims);
  EXPECT_EQ(set.samples.data(), samples);
}

struct InvalidCase {
  std::string field;
  std::function<void(PrimitiveParams&)> mutate;
};

TEST(PrimitiveParams, InvalidValuesThrowNamingTheField) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<InvalidCase> cases = {
      {"primitives.horizon_m", [](PrimitiveParams& p) { p.horizon_m = 0.0; }},
      {"primitives.horizon_m", [](PrimitiveParams& p) { p.horizon_m = -1.0; }},
      {"primitives.horizon_m", [&](PrimitiveParams& p) { p.horizon_m = kNan; }},
      {"primitives.speed_mps", [](PrimitiveParams& p) { p.speed_mps = 0.0; }},
      {"primitives.azimuth_count", [](PrimitiveParams& p) { p.azimuth_count = 0; }},
      {"primitives.samples", [](PrimitiveParams& p) { p.samples = 0; }},
      {"primitives.fov_rad", [](PrimitiveParams& p) { p.fov_rad = 0.0; }},
      {"primitives.fov_rad", [](PrimitiveParams& p) { p.fov_rad = 7.0; }},
      {"primitives.fov_rad", [&](PrimitiveParams& p) { p.fov_rad = kNan; }},
      {"primitives.elevations_rad", [](PrimitiveParams& p) { p.elevations_rad.clear(); }},
      {"primitives.elevations_rad[1]",
       [](PrimitiveParams& p) {
         p.elevations_rad = {0.0, kPi / 2.0};
       }},
      {"primitives.elevations_rad[0]", [&](PrimitiveParams& p) { p.elevations_rad = {kNan}; }},
      {"primitives.yaw_margin_rad", [](PrimitiveParams& p) { p.yaw_margin_rad = -0.1; }},
      {"primitives.limits.max_speed_mps", [](PrimitiveParams& p) { p.limits.max_speed_mps = 0.0; }},
      {"primitives.limits.max_acceleration_mps2",
       [&](PrimitiveParams& p) { p.limits.max_acceleration_mps2 = kNan; }},
      {"primitives.limits.max_yaw_rate_rad_s",
       [](PrimitiveParams& p) { p.limits.max_yaw_rate_rad_s = -1.0; }},
      {"primitives.limits.max_vertical_speed_mps",
       [](PrimitiveParams& p) { p.limits.max_vertical_speed_mps = 0.0; }},
      {"primitives.limits.turn_in_place_speed_mps",
       [](PrimitiveParams& p) { p.limits.turn_in_place_speed_mps = -0.1; }},
  };
  for (const auto& c : cases) {
    PrimitiveParams params;
    c.mutate(params);
    try {
      const PrimitiveGenerator gen(params);
      ADD_FAILURE() << "no ConfigError for " << c.field;
    } catch (const ConfigError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(c.field + " must be"), std::string::npos) << message;
      EXPECT_NE(message.find("(got "), std::string::npos) << message;
    }
  }
}

TEST(PrimitiveParams, MessageShowsTheBadValue) {
  PrimitiveParams params;
  params.horizon_m = 0.0;
  try {
    params.validate("planner.ground");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "planner.ground.horizon_m must be > 0 and finite (got 0)");
  }
  params.horizon_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(params.validate("x"), ConfigError);
}

TEST(PrimitiveParams, DefaultsAndThesisConfigurationsAreValid) {
  EXPECT_NO_THROW(PrimitiveParams{}.validate("p"));
  EXPECT_NO_THROW(aerialParams().validate("p"));
  EXPECT_NO_THROW(realSenseParams().validate("p"));
  PrimitiveParams tiny;
  tiny.azimuth_count = 1;
  tiny.samples = 1;
  tiny.limits.turn_in_place_speed_mps = 0.0;
  EXPECT_NO_THROW(tiny.validate("p"));
  const PrimitiveGenerator gen(tiny);
  PrimitiveSet set;
  gen.generate({}, MobilityMode::Aerial, set);
  EXPECT_EQ(set.primitives.size(), 2u);
  EXPECT_EQ(set.samples.size(), 2u);
}

}  // namespace
}  // namespace burrow
