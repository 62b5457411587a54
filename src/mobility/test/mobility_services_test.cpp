#include "burrow/mobility/mobility_services.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "burrow/core/error.hpp"

namespace burrow {
namespace {

using M = MobilityServiceMode;

// Independent copy of the thesis table (§3.3.2, "Mobility services state machine transition"),
// row = from, column = to, in the order Idle, Hover, Take off, Land, Fly to, Fly forward,
// Drive to, Drive forward. Typed from the LaTeX source, not from the library.
constexpr std::array<const char*, 8> kThesisTable{
    "-0100011",  // Idle
    "0-011100",  // Hover
    "01-11100",  // Take off
    "011-1100",  // Land
    "01011100",  // Fly to
    "01011100",  // Fly forward
    "11100011",  // Drive to
    "10100011",  // Drive forward
};

char thesisCell(M from, M to) {
  return kThesisTable[static_cast<std::size_t>(from)][static_cast<std::size_t>(to)];
}

State stateAt(double x, double y, double z, double yaw = 0.0, double stamp = 0.0) {
  State s;
  s.stamp = stamp;
  s.position = Vec3(x, y, z);
  s.yaw = yaw;
  return s;
}

Clearance clearance(std::optional<double> bottom, std::optional<double> top = std::nullopt) {
  return Clearance{bottom, top};
}

ServiceRequest requestFor(M mode) {
  switch (mode) {
    case M::Idle:
      return ServiceRequest::idle();
    case M::Hover:
      return ServiceRequest::hover();
    case M::TakeOff:
      return ServiceRequest::takeOff();
    case M::Land:
      return ServiceRequest::land();
    case M::FlyTo:
      return ServiceRequest::flyTo(Vec3(50.0, 0.0, 1.0));
    case M::FlyForward:
      return ServiceRequest::flyForward();
    case M::DriveTo:
      return ServiceRequest::driveTo(50.0, 0.0);
    case M::DriveForward:
      return ServiceRequest::driveForward();
  }
  return ServiceRequest::idle();
}

// Shortest request sequence from Idle to `target` over the test's own table.
std::vector<M> pathFromIdle(M target) {
  std::array<int, 8> parent{};
  parent.fill(-1);
  std::deque<M> queue{M::Idle};
  parent[0] = 0;
  while (!queue.empty()) {
    const M m = queue.front();
    queue.pop_front();
    for (const M n : kMobilityServiceModes) {
      if (parent[static_cast<std::size_t>(n)] < 0 && thesisCell(m, n) == '1') {
        parent[static_cast<std::size_t>(n)] = static_cast<int>(m);
        queue.push_back(n);
      }
    }
  }
  std::vector<M> path;
  for (M m = target; m != M::Idle; m = static_cast<M>(parent[static_cast<std::size_t>(m)])) {
    path.insert(path.begin(), m);
  }
  return path;
}

// A cycle that completes nothing: 0.5 m above the ground, far from every goal.
constexpr double kBottom = 0.5;
ServiceOutput neutralUpdate(MobilityServices& ms, double t) {
  return ms.update(stateAt(0.0, 0.0, 0.5, 0.3), clearance(kBottom, 2.0), PlannerStatus::Running, t);
}

struct Pair {
  M from;
  M to;
};

class TransitionTableTest : public ::testing::TestWithParam<Pair> {};

TEST_P(TransitionTableTest, MatchesTheThesis) {
  const auto [from, to] = GetParam();
  const char cell = thesisCell(from, to);
  EXPECT_EQ(transitionAllowed(from, to), cell == '1');
  EXPECT_EQ(transitionCell(from, to) == TransitionCell::Same, cell == '-');

  MobilityServices ms;
  double t = 0.0;
  neutralUpdate(ms, t);
  for (const M step : pathFromIdle(from)) {
    const TransitionResult r = ms.request(requestFor(step));
    ASSERT_TRUE(r.accepted) << r.reason;
    neutralUpdate(ms, t += 0.1);
    ASSERT_EQ(ms.mode(), step);
  }
  ASSERT_EQ(ms.mode(), from);
  const ServiceOutput before = neutralUpdate(ms, t += 0.1);

  // Distinct goal so a restart is visible.
  ServiceRequest req = requestFor(to);
  if (to == M::FlyTo) {
    req = ServiceRequest::flyTo(Vec3(-20.0, 3.0, 1.5));
  } else if (to == M::DriveTo) {
    req = ServiceRequest::driveTo(-20.0, 3.0);
  }
  const TransitionResult r = ms.request(req);
  EXPECT_EQ(r.from, from);
  EXPECT_EQ(r.to, to);
  const ServiceOutput after = neutralUpdate(ms, t += 0.1);
  switch (cell) {
    case '1':
      EXPECT_TRUE(r.accepted) << r.reason;
      EXPECT_EQ(r.status, from == to ? TransitionStatus::Restarted : TransitionStatus::Started);
      EXPECT_TRUE(r.reason.empty());
      EXPECT_EQ(ms.mode(), to);
      EXPECT_EQ(after.mode, to);
      break;
    case '0':
      EXPECT_FALSE(r.accepted);
      EXPECT_EQ(r.status, TransitionStatus::Refused);
      EXPECT_FALSE(r.reason.empty());
      EXPECT_NE(r.reason.find(std::string(toString(from)) + " -> " + std::string(toString(to))),
                std::string::npos)
          << r.reason;
      EXPECT_EQ(ms.mode(), from);
      EXPECT_EQ(after.mode, from);
      EXPECT_EQ(after.goal.frame, before.goal.frame);
      EXPECT_TRUE(after.goal.position.isApprox(before.goal.position));
      EXPECT_EQ(after.z, before.z);
      break;
    default:  // '-': accepted no-op
      EXPECT_TRUE(r.accepted);
      EXPECT_EQ(r.status, TransitionStatus::Unchanged);
      EXPECT_FALSE(r.reason.empty());
      EXPECT_EQ(ms.mode(), from);
      EXPECT_TRUE(after.goal.position.isApprox(before.goal.position));
      break;
  }
}

std::vector<Pair> allPairs() {
  std::vector<Pair> pairs;
  for (const M from : kMobilityServiceModes) {
    for (const M to : kMobilityServiceModes) {
      pairs.push_back({from, to});
    }
  }
  return pairs;
}

INSTANTIATE_TEST_SUITE_P(AllPairs, TransitionTableTest, ::testing::ValuesIn(allPairs()),
                         [](const ::testing::TestParamInfo<Pair>& pair_info) {
                           return std::string(toString(pair_info.param.from)) + "_to_" +
                                  std::string(toString(pair_info.param.to));
                         });

TEST(MobilityServices, TableCountsAsInTheThesis) {
  int ones = 0;
  int dashes = 0;
  for (const M from : kMobilityServiceModes) {
    for (const M to : kMobilityServiceModes) {
      ones += transitionAllowed(from, to) ? 1 : 0;
      dashes += transitionCell(from, to) == TransitionCell::Same ? 1 : 0;
    }
  }
  EXPECT_EQ(ones, 31);  // 3 + 3 + 4 + 4 + 4 + 4 + 5 + 4
  EXPECT_EQ(dashes, 4);
}

TEST(MobilityServices, NamesRoundTrip) {
  for (const M m : kMobilityServiceModes) {
    EXPECT_EQ(parseMobilityServiceMode(toString(m)), m);
  }
  EXPECT_EQ(parseMobilityServiceMode("Take off"), M::TakeOff);
  EXPECT_EQ(parseMobilityServiceMode("fly forward"), M::FlyForward);
  EXPECT_EQ(parseMobilityServiceMode("takeoff"), M::TakeOff);
  EXPECT_FALSE(parseMobilityServiceMode("teleport"));
}

TEST(MobilityServices, MobilityModeOfEachService) {
  EXPECT_EQ(mobilityModeOf(M::Idle), MobilityMode::Ground);
  EXPECT_EQ(mobilityModeOf(M::DriveTo), MobilityMode::Ground);
  EXPECT_EQ(mobilityModeOf(M::DriveForward), MobilityMode::Ground);
  for (const M m : {M::Hover, M::TakeOff, M::Land, M::FlyTo, M::FlyForward}) {
    EXPECT_EQ(mobilityModeOf(m), MobilityMode::Aerial) << toString(m);
  }
}

TEST(MobilityServices, ParamsValidateNamesFieldAndValue) {
  MobilityServicesParams p;
  p.landing_filter_alpha = 1.5;
  try {
    p.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("landing_filter_alpha"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos);
  }
  p = {};
  p.takeoff_height_m = 0.2;  // 0.2 - 0.1 is below the landed clearance 0.15
  EXPECT_THROW(p.validate(), ConfigError);
  p = {};
  p.vertical.max_height_m = 0.1;
  EXPECT_THROW(MobilityServices{p}, ConfigError);
  EXPECT_NO_THROW(MobilityServicesParams{}.validate());
}

TEST(MobilityServices, NoStateYetGivesNoGoal) {
  MobilityServices ms;
  State bad = stateAt(0.0, 0.0, 0.0);
  bad.position.x() = std::numeric_limits<double>::quiet_NaN();
  const ServiceOutput out = ms.update(bad, clearance(0.1), PlannerStatus::Waiting, 0.0);
  EXPECT_FALSE(out.state_valid);
  EXPECT_FALSE(out.publish);
  EXPECT_EQ(out.mode, M::Idle);
}

TEST(MobilityServices, IdleHoldsOnTheGround) {
  MobilityServices ms;
  const ServiceOutput out =
      ms.update(stateAt(2.0, -1.0, 0.12, 0.7), clearance(0.1), PlannerStatus::Running, 0.0);
  EXPECT_TRUE(out.state_valid);
  EXPECT_EQ(out.mobility_mode, MobilityMode::Ground);
  EXPECT_EQ(out.goal.frame, Frame::Odometry);
  EXPECT_EQ(out.z.frame, ZFrame::Ground);
  EXPECT_DOUBLE_EQ(out.z.value_m, 0.0);
  EXPECT_NEAR(out.goal.position.x(), 2.0, 1e-12);
  EXPECT_NEAR(out.goal.position.y(), -1.0, 1e-12);
  EXPECT_NEAR(out.goal.position.z(), 0.02, 1e-12);  // z_ground = z_latest - bottom clearance
  ASSERT_TRUE(out.yaw_rad);
  EXPECT_DOUBLE_EQ(*out.yaw_rad, 0.7);
  // Later states do not move the hold point.
  const ServiceOutput later =
      ms.update(stateAt(2.5, -1.0, 0.12, 1.0), clearance(0.1), PlannerStatus::Running, 0.1);
  EXPECT_NEAR(later.goal.position.x(), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(*later.yaw_rad, 0.7);
}

TEST(MobilityServices, TakeOffClimbsInTheGroundFrameThenHovers) {
  MobilityServicesParams p;
  p.takeoff_height_m = 1.2;
  p.takeoff_tolerance_m = 0.05;
  MobilityServices ms(p);
  ms.update(stateAt(1.0, 2.0, 0.1, 0.4), clearance(0.1), PlannerStatus::Running, 0.0);
  ASSERT_TRUE(ms.request(ServiceRequest::takeOff()).accepted);

  double z = 0.1;
  double t = 0.0;
  ServiceOutput out;
  int cycles = 0;
  do {
    t += 1.0 / 30.0;
    out = ms.update(stateAt(1.0 + 0.01 * cycles, 2.0, z, 0.4), clearance(z), PlannerStatus::Running,
                    t);
    if (out.event == ServiceEvent::None) {
      EXPECT_EQ(out.mode, M::TakeOff);
      EXPECT_EQ(out.mobility_mode, MobilityMode::Aerial);
      EXPECT_EQ(out.goal.frame, Frame::Odometry);
      EXPECT_NEAR(out.goal.position.x(), 1.0, 1e-12);  // x, y latched at take-off start
      EXPECT_NEAR(out.goal.position.y(), 2.0, 1e-12);
      EXPECT_EQ(out.z.frame, ZFrame::Ground);
      EXPECT_DOUBLE_EQ(out.z.value_m, 1.2);
      EXPECT_NEAR(out.goal.position.z(), 1.2, 1e-9);  // flat ground at 0
      EXPECT_GE(std::abs(1.2 - z), 0.05);
    }
    z += 0.02;
    ++cycles;
  } while (out.event == ServiceEvent::None && cycles < 200);
  ASSERT_EQ(out.event, ServiceEvent::TakeOffComplete);
  const double z_done = z - 0.02;
  EXPECT_LT(std::abs(1.2 - z_done), 0.05);
  EXPECT_EQ(out.mode, M::Hover);
  EXPECT_EQ(ms.mode(), M::Hover);
  EXPECT_EQ(out.z.frame, ZFrame::Odometry);
  EXPECT_NEAR(out.z.value_m, z_done, 1e-12);
  EXPECT_TRUE(out.publish);
}

TEST(MobilityServices, TakeOffWithoutBottomClearanceNeverCompletes) {
  MobilityServices ms;
  ASSERT_TRUE(ms.request(ServiceRequest::takeOff(0.8)).accepted);
  for (int i = 0; i < 50; ++i) {
    const auto out =
        ms.update(stateAt(0, 0, 0.8), clearance(std::nullopt), PlannerStatus::Running, i * 0.1);
    EXPECT_EQ(out.event, ServiceEvent::None);
  }
  EXPECT_EQ(ms.mode(), M::TakeOff);
}

TEST(MobilityServices, HoverHoldsTheEntryState) {
  MobilityServices ms(MobilityServicesParams{}, M::Hover);
  const auto a = ms.update(stateAt(3.0, 4.0, 1.5, -0.2), clearance(1.5), PlannerStatus::Running, 0);
  const auto b = ms.update(stateAt(3.3, 4.1, 1.4, 0.1), clearance(1.4), PlannerStatus::Running, 1);
  for (const auto& out : {a, b}) {
    EXPECT_EQ(out.mobility_mode, MobilityMode::Aerial);
    EXPECT_EQ(out.goal.frame, Frame::Odometry);
    EXPECT_TRUE(out.goal.position.isApprox(Vec3(3.0, 4.0, 1.5)));
    EXPECT_EQ(out.z, (ZReference{ZFrame::Odometry, 1.5, ControlMode::Position, 0.0}));
    EXPECT_DOUBLE_EQ(*out.yaw_rad, -0.2);
  }
}

TEST(MobilityServices, LandFiltersNoisyHeightThenIdles) {
  MobilityServicesParams p;
  p.landing_filter_alpha = 0.2;
  p.landed_clearance_m = 0.15;
  p.land_speed_mps = 0.3;
  MobilityServices ms(p, M::Hover);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.06);

  const double dt = 1.0 / 30.0;
  const double rest = 0.08;  // bottom clearance when resting on the wheels
  double z = 1.0;
  ms.update(stateAt(5.0, 1.0, z, 0.5), clearance(z), PlannerStatus::Running, 0.0);
  ASSERT_TRUE(ms.request(ServiceRequest::land()).accepted);

  bool raw_would_have_landed_early = false;
  ServiceOutput out;
  double t = 0.0;
  int i = 0;
  for (; i < 1000; ++i) {
    t += dt;
    double reading = z + noise(rng);
    if (i % 17 == 5) {
      reading = 0.02;  // dropout-like spike near the ground
    }
    if (reading < p.landed_clearance_m && z > p.landed_clearance_m + 0.2) {
      raw_would_have_landed_early = true;
    }
    out = ms.update(stateAt(5.0, 1.0, z, 0.5), clearance(reading), PlannerStatus::Running, t);
    if (out.event == ServiceEvent::Landed) {
      break;
    }
    ASSERT_EQ(out.mode, M::Land);
    EXPECT_EQ(out.mobility_mode, MobilityMode::Aerial);
    EXPECT_EQ(out.z.frame, ZFrame::Ground);
    EXPECT_DOUBLE_EQ(out.z.value_m, 0.0);
    EXPECT_EQ(out.z.control, ControlMode::Velocity);
    EXPECT_DOUBLE_EQ(out.z.velocity_mps, -0.3);
    EXPECT_NEAR(out.goal.position.x(), 5.0, 1e-12);
    EXPECT_DOUBLE_EQ(*out.yaw_rad, 0.5);
    ASSERT_TRUE(out.filtered_bottom_m);
    // Not landed while the vehicle is clearly in the air.
    EXPECT_GT(z, p.landed_clearance_m - 0.1);
    z = std::max(rest, z + out.z.velocity_mps * dt);
  }
  ASSERT_EQ(out.event, ServiceEvent::Landed);
  EXPECT_TRUE(raw_would_have_landed_early);  // the filter is doing the work
  EXPECT_LT(z, p.landed_clearance_m + 0.05);
  EXPECT_EQ(out.mode, M::Idle);
  EXPECT_EQ(ms.mode(), M::Idle);
  EXPECT_EQ(out.mobility_mode, MobilityMode::Ground);
  EXPECT_NEAR(out.goal.position.x(), 5.0, 1e-12);  // latest state as the desired state
  // From idle the ground modes are available again.
  EXPECT_TRUE(ms.request(ServiceRequest::driveForward()).accepted);
}

TEST(MobilityServices, FlyToUsesOdometryXYAndGroundZThenHovers) {
  MobilityServices ms(MobilityServicesParams{}, M::Hover);
  ms.update(stateAt(0, 0, 1.0), clearance(1.0), PlannerStatus::Running, 0.0);
  ASSERT_TRUE(ms.request(ServiceRequest::flyTo(Vec3(4.0, 0.0, 1.5))).accepted);
  Vec3 p(0.0, 0.0, 1.0);
  ServiceOutput out;
  for (int i = 0; i < 200; ++i) {
    out = ms.update(stateAt(p.x(), p.y(), p.z()), clearance(p.z() - 0.2), PlannerStatus::Running,
                    0.1 * (i + 1));  // ground at z = 0.2
    if (out.event != ServiceEvent::None) {
      break;
    }
    EXPECT_EQ(out.goal.frame, Frame::Odometry);
    EXPECT_EQ(out.z.frame, ZFrame::Ground);
    EXPECT_DOUBLE_EQ(out.z.value_m, 1.5);
    EXPECT_NEAR(out.goal.position.x(), 4.0, 1e-12);
    EXPECT_NEAR(out.goal.position.z(), 1.7, 1e-9);  // ground 0.2 + 1.5
    EXPECT_FALSE(out.yaw_rad);
    p.x() += 0.1;
    p.z() += std::clamp(out.goal.position.z() - p.z(), -0.05, 0.05);
  }
  ASSERT_EQ(out.event, ServiceEvent::FlyToReached);
  EXPECT_EQ(out.mode, M::Hover);
  EXPECT_NEAR(p.x(), 4.0, 0.31);
}

TEST(MobilityServices, FlyToPreemptedByANewGoalMidWay) {
  MobilityServices ms(MobilityServicesParams{}, M::Hover);
  ms.update(stateAt(0, 0, 1.0), clearance(1.0), PlannerStatus::Running, 0.0);
  ASSERT_TRUE(ms.request(ServiceRequest::flyTo(Vec3(10.0, 0.0, 1.0))).accepted);
  for (int i = 1; i <= 20; ++i) {
    const auto out =
        ms.update(stateAt(0.25 * i, 0, 1.0), clearance(1.0), PlannerStatus::Running, 0.1 * i);
    ASSERT_EQ(out.event, ServiceEvent::None);
    EXPECT_NEAR(out.goal.position.x(), 10.0, 1e-12);
  }
  const TransitionResult r = ms.request(ServiceRequest::flyTo(Vec3(5.0, 6.0, 1.2)));
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.status, TransitionStatus::Restarted);
  const auto out = ms.update(stateAt(5.0, 0, 1.0), clearance(1.0), PlannerStatus::Running, 2.1);
  EXPECT_EQ(out.mode, M::FlyTo);
  EXPECT_TRUE(out.publish);  // a new goal goes out at once
  EXPECT_NEAR(out.goal.position.x(), 5.0, 1e-12);
  EXPECT_NEAR(out.goal.position.y(), 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(out.z.value_m, 1.2);
  // Land preempts fly-to as well.
  EXPECT_EQ(ms.request(ServiceRequest::land()).status, TransitionStatus::Started);
  EXPECT_EQ(ms.mode(), M::Land);
}

TEST(MobilityServices, FlyToInTheOdometryFrame) {
  MobilityServices ms(MobilityServicesParams{}, M::Hover);
  ASSERT_TRUE(ms.request(ServiceRequest::flyTo(Vec3(1.0, 1.0, 3.0), ZFrame::Odometry)).accepted);
  const auto out = ms.update(stateAt(0, 0, 1.0), clearance(0.7), PlannerStatus::Running, 0.0);
  EXPECT_EQ(out.z.frame, ZFrame::Odometry);
  EXPECT_NEAR(out.goal.position.z(), 3.0, 1e-12);
  const auto done = ms.update(stateAt(1.1, 1.0, 2.9), clearance(2.6), PlannerStatus::Running, 0.1);
  EXPECT_EQ(done.event, ServiceEvent::FlyToReached);
}

TEST(MobilityServices, FlyForwardIsABodyGoalWithThePlannedHeight) {
  MobilityServices ms(MobilityServicesParams{}, M::Hover);
  ms.update(stateAt(0, 0, 1.0), clearance(1.0), PlannerStatus::Running, 0.0);
  ASSERT_TRUE(ms.request(ServiceRequest::flyForward()).accepted);
  // Only the ground known: hold the height above the ground at entry (appendix z_d = z_latest).
  auto out = ms.update(stateAt(0, 0, 1.0, 0.3), clearance(1.1), PlannerStatus::Running, 0.1);
  EXPECT_EQ(out.mobility_mode, MobilityMode::Aerial);
  EXPECT_EQ(out.goal.frame, Frame::GravityAlignedBody);
  EXPECT_DOUBLE_EQ(out.goal.position.x(), 1.0);
  EXPECT_DOUBLE_EQ(out.goal.position.y(), 0.0);
  EXPECT_EQ(out.z.frame, ZFrame::Ground);
  EXPECT_NEAR(out.z.value_m, 1.1, 1e-12);
  EXPECT_NEAR(out.goal.position.z(), 0.0, 1e-12);
  ASSERT_TRUE(out.vertical_state);
  EXPECT_EQ(*out.vertical_state, VerticalState::Forward);
  // Both known: the middle of the passage.
  out = ms.update(stateAt(0.5, 0, 1.0), clearance(1.1, 0.9), PlannerStatus::Running, 0.2);
  EXPECT_NEAR(out.z.value_m, 1.0, 1e-12);
  EXPECT_NEAR(out.goal.position.z(), -0.1, 1e-12);  // a displacement in the body frame
  // No primitive free: the vertical state machine descends.
  out = ms.update(stateAt(0.5, 0, 1.0), clearance(1.1, 0.9), PlannerStatus::Stuck, 0.3);
  EXPECT_EQ(*out.vertical_state, VerticalState::Descending);
  EXPECT_LT(out.z.velocity_mps, 0.0);
}

TEST(MobilityServices, DriveToOnTheGroundThenIdles) {
  MobilityServices ms;
  ASSERT_TRUE(ms.request(ServiceRequest::driveTo(3.0, -2.0)).accepted);
  auto out = ms.update(stateAt(0, 0, 0.1), clearance(0.1), PlannerStatus::Running, 0.0);
  EXPECT_EQ(out.mobility_mode, MobilityMode::Ground);
  EXPECT_EQ(out.goal.frame, Frame::Odometry);
  EXPECT_EQ(out.z, (ZReference{ZFrame::Ground, 0.0, ControlMode::Position, 0.0}));
  EXPECT_TRUE(out.goal.position.isApprox(Vec3(3.0, -2.0, 0.0)));
  out = ms.update(stateAt(2.9, -1.9, 0.1), clearance(0.1), PlannerStatus::Running, 0.1);
  EXPECT_EQ(out.event, ServiceEvent::DriveToReached);
  EXPECT_EQ(out.mode, M::Idle);
}

TEST(MobilityServices, DriveForwardIsABodyGoalOnTheGround) {
  MobilityServicesParams p;
  p.drive_forward_distance_m = 1.0;
  MobilityServices ms(p);
  ASSERT_TRUE(ms.request(ServiceRequest::driveForward()).accepted);
  const auto out = ms.update(stateAt(7, 7, 0.1, 2.0), clearance(0.1), PlannerStatus::Running, 0.0);
  EXPECT_EQ(out.mobility_mode, MobilityMode::Ground);
  EXPECT_EQ(out.goal.frame, Frame::GravityAlignedBody);
  EXPECT_TRUE(out.goal.position.isApprox(Vec3(1.0, 0.0, -0.1)));
  EXPECT_EQ(out.z.frame, ZFrame::Ground);
  EXPECT_DOUBLE_EQ(out.z.value_m, 0.0);
  EXPECT_FALSE(out.yaw_rad);
}

TEST(MobilityServices, ArrivalCompletionCanBeDisabled) {
  MobilityServicesParams p;
  p.complete_on_arrival = false;
  MobilityServices ms(p);
  ASSERT_TRUE(ms.request(ServiceRequest::driveTo(0.0, 0.0)).accepted);
  const auto out = ms.update(stateAt(0, 0, 0.1), clearance(0.1), PlannerStatus::Running, 0.0);
  EXPECT_EQ(out.event, ServiceEvent::None);
  EXPECT_EQ(ms.mode(), M::DriveTo);
}

TEST(MobilityServices, InvalidRequestsLeaveTheModeUntouched) {
  MobilityServices ms(MobilityServicesParams{}, M::Hover);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const ServiceRequest& req :
       {ServiceRequest::flyTo(Vec3(nan, 0, 1)), ServiceRequest::flyTo(Vec3(1, 0, -1.0)),
        ServiceRequest::flyTo(Vec3(1, 0, 1), ZFrame::Body)}) {
    const TransitionResult r = ms.request(req);
    EXPECT_FALSE(r.accepted);
    EXPECT_EQ(r.status, TransitionStatus::Invalid);
    EXPECT_FALSE(r.reason.empty());
    EXPECT_EQ(ms.mode(), M::Hover);
  }
  MobilityServices ground;
  EXPECT_EQ(ground.request(ServiceRequest::takeOff(0.1)).status, TransitionStatus::Invalid);
  EXPECT_EQ(ground.request(ServiceRequest::driveTo(nan, 0.0)).status, TransitionStatus::Invalid);
  EXPECT_EQ(ground.mode(), M::Idle);
}

TEST(MobilityServices, RefusalsExplainThemselves) {
  MobilityServices ms(MobilityServicesParams{}, M::Hover);
  EXPECT_NE(ms.request(ServiceRequest::driveTo(1, 1)).reason.find("land first"), std::string::npos);
  MobilityServices ground;
  EXPECT_NE(ground.request(ServiceRequest::flyForward()).reason.find("take off first"),
            std::string::npos);
  MobilityServices landing(MobilityServicesParams{}, M::Land);
  EXPECT_NE(landing.request(ServiceRequest::idle()).reason.find("landing to complete"),
            std::string::npos);
}

TEST(MobilityServices, RepeatedTakeOffDoesNotRestartIt) {
  MobilityServices ms;
  ASSERT_TRUE(ms.request(ServiceRequest::takeOff(1.0)).accepted);
  ms.update(stateAt(1.0, 0, 0.1), clearance(0.1), PlannerStatus::Running, 0.0);
  const TransitionResult r = ms.request(ServiceRequest::takeOff(2.0));
  EXPECT_EQ(r.status, TransitionStatus::Unchanged);
  const auto out = ms.update(stateAt(1.5, 0, 0.3), clearance(0.3), PlannerStatus::Running, 0.1);
  EXPECT_DOUBLE_EQ(out.z.value_m, 1.0);            // the first request's height
  EXPECT_NEAR(out.goal.position.x(), 1.0, 1e-12);  // the first latch
}

TEST(MobilityServices, PublishesAtThirtyHertz) {
  MobilityServices ms;
  int published = 0;
  for (int i = 0; i < 1000; ++i) {  // 10 s at 100 Hz
    if (ms.update(stateAt(0, 0, 0.1), clearance(0.1), PlannerStatus::Running, 0.01 * i).publish) {
      ++published;
    }
  }
  EXPECT_GE(published, 299);
  EXPECT_LE(published, 301);
  // A mode change publishes at once.
  ASSERT_TRUE(ms.request(ServiceRequest::driveForward()).accepted);
  EXPECT_TRUE(
      ms.update(stateAt(0, 0, 0.1), clearance(0.1), PlannerStatus::Running, 10.001).publish);
}

TEST(MobilityServices, NonFiniteStatesAreIgnored) {
  MobilityServices ms(MobilityServicesParams{}, M::Hover);
  ms.update(stateAt(1, 2, 3), clearance(3), PlannerStatus::Running, 0.0);
  State bad = stateAt(0, 0, 0);
  bad.yaw = std::numeric_limits<double>::infinity();
  ASSERT_TRUE(ms.request(ServiceRequest::flyForward()).accepted);
  const auto out = ms.update(bad, clearance(3), PlannerStatus::Running, 0.1);
  EXPECT_TRUE(out.state_valid);
  EXPECT_TRUE(out.goal.position.allFinite());
  EXPECT_TRUE(std::isfinite(out.z.value_m));
}

}  // namespace
}  // namespace burrow
