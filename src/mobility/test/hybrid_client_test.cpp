#include "burrow/mobility/hybrid_client.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "burrow/core/error.hpp"

namespace burrow {
namespace {

using M = MobilityServiceMode;

constexpr MobilityMode kGround = MobilityMode::Ground;
constexpr MobilityMode kAerial = MobilityMode::Aerial;

// Downward height-sensor cloud: a 1 m x 1 m patch, z = slope * x + noise, in a gravity-aligned
// frame with the ground `below` the sensor.
std::vector<Vec3f> groundCloud(double sigma, double slope = 0.0, unsigned seed = 1,
                               double below = 0.5) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma > 0.0 ? sigma : 1.0);
  std::vector<Vec3f> cloud;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      const double x = -0.5 + 0.1 * i;
      const double y = -0.5 + 0.1 * j;
      const double z = -below + slope * x + (sigma > 0.0 ? noise(rng) : 0.0);
      cloud.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
  }
  return cloud;
}

std::vector<M> modes(const HybridPlan& plan) {
  std::vector<M> out;
  for (const auto& r : plan.requests) {
    out.push_back(r.mode);
  }
  return out;
}

const Clearance kOpen{0.1, 3.0};
const Waypoint kNextGround{Vec3(4.0, 1.0, 0.1), kGround};
const Waypoint kNextAerial{Vec3(4.0, 1.0, 1.6), kAerial};

struct Combination {
  MobilityMode previous;
  MobilityMode next;
  std::vector<M> expected;
  const char* name;
};

class ModeCombinationTest : public ::testing::TestWithParam<Combination> {};

TEST_P(ModeCombinationTest, RequestsFollowTheThesis) {
  const Combination& c = GetParam();
  const HybridClient client;
  const auto flat = groundCloud(0.0);
  const HybridPlan plan = client.plan(Waypoint{Vec3::Zero(), c.previous},
                                      c.next == kGround ? kNextGround : kNextAerial, kOpen, flat);
  EXPECT_EQ(plan.status, HybridStatus::Ok) << plan.reason;
  EXPECT_TRUE(plan.reason.empty());
  EXPECT_EQ(modes(plan), c.expected);
  const ServiceRequest& last = plan.requests.back();
  EXPECT_DOUBLE_EQ(last.target.x(), 4.0);
  EXPECT_DOUBLE_EQ(last.target.y(), 1.0);
  if (last.mode == M::FlyTo) {
    EXPECT_EQ(last.target_z_frame, ZFrame::Odometry);
    EXPECT_DOUBLE_EQ(last.target.z(), 1.6);
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, ModeCombinationTest,
    ::testing::Values(Combination{kGround, kGround, {M::DriveTo}, "ground_to_ground"},
                      Combination{kAerial, kAerial, {M::FlyTo}, "aerial_to_aerial"},
                      Combination{kGround, kAerial, {M::TakeOff, M::FlyTo}, "ground_to_aerial"},
                      Combination{kAerial, kGround, {M::Land, M::DriveTo}, "aerial_to_ground"}),
    [](const ::testing::TestParamInfo<Combination>& combo) { return combo.param.name; });

TEST(HybridClient, LowCeilingMeansNoTakeOffAndStuck) {
  const HybridClient client;
  const HybridPlan plan =
      client.plan(Waypoint{Vec3::Zero(), kGround}, kNextAerial, Clearance{0.1, 0.6});
  EXPECT_EQ(plan.status, HybridStatus::Stuck);
  EXPECT_TRUE(plan.requests.empty());
  EXPECT_NE(plan.reason.find("top clearance 0.6 m"), std::string::npos) << plan.reason;
}

TEST(HybridClient, UnknownTopClearanceAllowsTakeOff) {
  HybridClientParams p;
  p.takeoff_height_m = 1.3;
  const HybridClient client(p);
  const HybridPlan plan =
      client.plan(Waypoint{Vec3::Zero(), kGround}, kNextAerial, Clearance{0.1, std::nullopt});
  EXPECT_EQ(plan.status, HybridStatus::Ok);
  ASSERT_EQ(modes(plan), (std::vector<M>{M::TakeOff, M::FlyTo}));
  EXPECT_EQ(plan.requests.front().takeoff_height_m, 1.3);
}

TEST(HybridClient, RoughGroundStaysInTheAir) {
  const HybridClient client;
  const auto rough = groundCloud(0.2, 0.0, 3);
  const HybridPlan plan = client.plan(Waypoint{Vec3::Zero(), kAerial}, kNextGround, kOpen, rough);
  EXPECT_EQ(plan.status, HybridStatus::StayAirborne);
  EXPECT_TRUE(plan.ground.rough);
  EXPECT_NE(plan.reason.find("rough or sloped"), std::string::npos) << plan.reason;
  ASSERT_EQ(modes(plan), std::vector<M>{M::FlyTo});
  const ServiceRequest& fly = plan.requests.front();
  EXPECT_EQ(fly.target_z_frame, ZFrame::Ground);
  EXPECT_DOUBLE_EQ(fly.target.z(), client.params().stay_airborne_height_m);
  EXPECT_DOUBLE_EQ(fly.target.x(), 4.0);
}

TEST(HybridClient, SlopedGroundStaysInTheAir) {
  const HybridClient client;
  const auto sloped = groundCloud(0.0, std::tan(0.5));  // ~29 deg over the 1 m footprint
  const HybridPlan plan = client.plan(Waypoint{Vec3::Zero(), kAerial}, kNextGround, kOpen, sloped);
  EXPECT_EQ(plan.status, HybridStatus::StayAirborne);
  const auto gentle = groundCloud(0.005, std::tan(0.05));
  EXPECT_EQ(client.plan(Waypoint{Vec3::Zero(), kAerial}, kNextGround, kOpen, gentle).status,
            HybridStatus::Ok);
}

TEST(HybridClient, UnassessedGroundIsNotLandedOnByDefault) {
  const HybridClient client;
  const HybridPlan plan = client.plan(Waypoint{Vec3::Zero(), kAerial}, kNextGround, kOpen);
  EXPECT_EQ(plan.status, HybridStatus::StayAirborne);
  EXPECT_FALSE(plan.ground.assessed);
  EXPECT_NE(plan.reason.find("not assessed"), std::string::npos) << plan.reason;
  HybridClientParams p;
  p.land_on_unknown_ground = true;
  EXPECT_EQ(modes(HybridClient(p).plan(Waypoint{Vec3::Zero(), kAerial}, kNextGround, kOpen)),
            (std::vector<M>{M::Land, M::DriveTo}));
  // Already rolling: no cloud is no evidence against the ground.
  EXPECT_EQ(client.plan(Waypoint{Vec3::Zero(), kGround}, kNextGround, kOpen).status,
            HybridStatus::Ok);
}

TEST(HybridClient, RoughGroundWhileRollingFliesOrIsStuck) {
  const HybridClient client;
  const auto rough = groundCloud(0.2, 0.0, 5);
  HybridPlan plan = client.plan(Waypoint{Vec3::Zero(), kGround}, kNextGround, kOpen, rough);
  EXPECT_EQ(plan.status, HybridStatus::StayAirborne);
  EXPECT_EQ(modes(plan), (std::vector<M>{M::TakeOff, M::FlyTo}));
  EXPECT_EQ(plan.requests.back().target_z_frame, ZFrame::Ground);
  plan = client.plan(Waypoint{Vec3::Zero(), kGround}, kNextGround, Clearance{0.1, 0.5}, rough);
  EXPECT_EQ(plan.status, HybridStatus::Stuck);
  EXPECT_TRUE(plan.requests.empty());
}

TEST(AssessGround, VarianceMatchesTwoPassAndIgnoresNonFinite) {
  HybridClientParams p;
  auto cloud = groundCloud(0.1, 0.2, 9, 1000.0);  // far from the origin: Welford stays exact
  double mean = 0.0;
  for (const auto& q : cloud) {
    mean += q.z();
  }
  mean /= static_cast<double>(cloud.size());
  double var = 0.0;
  for (const auto& q : cloud) {
    var += (q.z() - mean) * (q.z() - mean);
  }
  var /= static_cast<double>(cloud.size());
  cloud.emplace_back(0.0F, 0.0F, std::numeric_limits<float>::quiet_NaN());
  const GroundAssessment a = assessGround(cloud, p);
  EXPECT_EQ(a.points, 100U);
  EXPECT_NEAR(a.mean_z_m, mean, 1e-9);
  EXPECT_NEAR(a.variance_m2, var, 1e-9);
  EXPECT_TRUE(a.assessed);
  EXPECT_FALSE(assessGround(std::vector<Vec3f>(3, Vec3f::Zero()), p).assessed);
}

TEST(HybridClientParams, ValidateNamesFieldAndValue) {
  HybridClientParams p;
  p.max_ground_variance_m2 = -1.0;
  try {
    p.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("hybrid.max_ground_variance_m2"), std::string::npos);
  }
  p = {};
  p.min_ground_points = 1;
  EXPECT_THROW(HybridClient{p}, ConfigError);
}

// Runs a plan on the mobility services with a point-mass vehicle over flat ground (z = 0; the
// vehicle rests with 0.1 m bottom clearance), sending each request on the previous one's
// completion event. Returns the final state.
State execute(MobilityServices& ms, const HybridPlan& plan, State s) {
  double t = 0.0;
  const double dt = 1.0 / 30.0;
  std::size_t next = 0;
  ServiceEvent awaited = ServiceEvent::None;
  for (int i = 0; i < 3000; ++i) {
    if (next < plan.requests.size() && awaited == ServiceEvent::None) {
      const TransitionResult r = ms.request(plan.requests[next]);
      EXPECT_TRUE(r.accepted) << r.reason;
      awaited = completionEvent(plan.requests[next].mode);
      ++next;
    }
    const Clearance c{s.position.z(), std::nullopt};
    const ServiceOutput out = ms.update(s, c, PlannerStatus::Running, t);
    if (out.event != ServiceEvent::None && out.event == awaited) {
      awaited = ServiceEvent::None;
      if (next == plan.requests.size()) {
        break;
      }
    }
    const double z_goal = out.z.control == ControlMode::Velocity
                              ? s.position.z() + out.z.velocity_mps * dt
                              : zInOdometry(out.z, s.position.z(), c);
    s.position.z() =
        std::max(0.1, s.position.z() + std::clamp(z_goal - s.position.z(), -0.02, 0.02));
    if (out.goal.frame == Frame::Odometry) {
      const Vec2 d = out.goal.position.head<2>() - s.position.head<2>();
      s.position.head<2>() += d.norm() > 0.03 ? Vec2(d.normalized() * 0.03) : d;
    }
    t += dt;
  }
  return s;
}

TEST(HybridClient, PlansExecuteOnTheMobilityServices) {
  const HybridClient client;
  const auto flat = groundCloud(0.0);
  {
    MobilityServices ms;  // rolling: Idle
    State s;
    s.position = Vec3(0.0, 0.0, 0.1);
    const HybridPlan plan = client.plan(Waypoint{s.position, kGround}, kNextAerial, kOpen, flat);
    s = execute(ms, plan, s);
    EXPECT_EQ(ms.mode(), M::Hover);  // fly-to reached
    EXPECT_NEAR(s.position.z(), 1.6, 0.31);
    EXPECT_NEAR((s.position.head<2>() - Vec2(4.0, 1.0)).norm(), 0.0, 0.31);
  }
  {
    MobilityServices ms(MobilityServicesParams{}, M::Hover);
    State s;
    s.position = Vec3(0.0, 0.0, 1.2);
    const HybridPlan plan = client.plan(Waypoint{s.position, kAerial}, kNextGround, kOpen, flat);
    s = execute(ms, plan, s);
    EXPECT_EQ(ms.mode(), M::Idle);  // landed, then drive-to reached
    EXPECT_NEAR(s.position.z(), 0.1, 1e-9);
    EXPECT_NEAR((s.position.head<2>() - Vec2(4.0, 1.0)).norm(), 0.0, 0.31);
  }
}

TEST(HybridStatus, Names) {
  EXPECT_EQ(toString(HybridStatus::Ok), "ok");
  EXPECT_EQ(toString(HybridStatus::StayAirborne), "stay_airborne");
  EXPECT_EQ(toString(HybridStatus::Stuck), "stuck");
}

}  // namespace
}  // namespace burrow
