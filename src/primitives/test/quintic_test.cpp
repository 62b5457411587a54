#include "burrow/primitives/quintic.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace burrow {
namespace {

struct Boundary {
  double p0, v0, a0, p1, v1, a1, T;
};

Boundary randomBoundary(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-100.0, 100.0);
  std::uniform_real_distribution<double> vel(-10.0, 10.0);
  std::uniform_real_distribution<double> acc(-10.0, 10.0);
  std::uniform_real_distribution<double> dur(0.1, 10.0);
  return {pos(rng), vel(rng), acc(rng), pos(rng), vel(rng), acc(rng), dur(rng)};
}

// Scale of the boundary data at t = T in metres, for tolerances relative to the problem size.
double positionScale(const Boundary& b) {
  return 1.0 + std::abs(b.p0) + std::abs(b.p1) + (std::abs(b.v0) + std::abs(b.v1)) * b.T +
         (std::abs(b.a0) + std::abs(b.a1)) * b.T * b.T;
}

constexpr int kCases = 1000;

TEST(Quintic, MeetsBoundaryConditionsOnRandomInputs) {
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < kCases; ++i) {
    const Boundary b = randomBoundary(rng);
    const Quintic q = Quintic::fromBoundary(b.p0, b.v0, b.a0, b.p1, b.v1, b.a1, b.T);
    const double tol_p = 1e-10 * positionScale(b);
    const double tol_v = tol_p / b.T;
    const double tol_a = tol_v / b.T;
    SCOPED_TRACE(testing::Message() << "case " << i << " T=" << b.T);
    EXPECT_NEAR(q.position(0.0), b.p0, tol_p);
    EXPECT_NEAR(q.velocity(0.0), b.v0, tol_v);
    EXPECT_NEAR(q.acceleration(0.0), b.a0, tol_a);
    EXPECT_NEAR(q.position(b.T), b.p1, tol_p);
    EXPECT_NEAR(q.velocity(b.T), b.v1, tol_v);
    EXPECT_NEAR(q.acceleration(b.T), b.a1, tol_a);
  }
}

TEST(Quintic, FirstThreeCoefficientsAreStartStateWithHalfAcceleration) {
  // The thesis (eq. 6.3) prints C_3 = xddot; the t^2 coefficient is xddot / 2.
  const Quintic q = Quintic::fromBoundary(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 1.5);
  EXPECT_DOUBLE_EQ(q.c[0], 1.0);
  EXPECT_DOUBLE_EQ(q.c[1], 2.0);
  EXPECT_DOUBLE_EQ(q.c[2], 1.5);
}

TEST(Quintic, MatchesGenericLinearSolveOfEq64) {
  // Oracle: solve the 3x3 system C_{4-6} = A^-1 B of eq. 6.4-6.5 numerically.
  std::mt19937_64 rng(7);
  for (int i = 0; i < kCases; ++i) {
    const Boundary b = randomBoundary(rng);
    const double T = b.T;
    Eigen::Matrix3d A;
    A << std::pow(T, 3), std::pow(T, 4), std::pow(T, 5), 3 * T * T, 4 * std::pow(T, 3),
        5 * std::pow(T, 4), 6 * T, 12 * T * T, 20 * std::pow(T, 3);
    const Eigen::Vector3d B{b.p1 - (b.p0 + b.v0 * T + 0.5 * b.a0 * T * T), b.v1 - (b.v0 + b.a0 * T),
                            b.a1 - b.a0};
    const Eigen::Vector3d expected = A.fullPivLu().solve(B);
    const Quintic q = Quintic::fromBoundary(b.p0, b.v0, b.a0, b.p1, b.v1, b.a1, T);
    SCOPED_TRACE(testing::Message() << "case " << i << " T=" << T);
    for (int k = 0; k < 3; ++k) {
      const double tol = 1e-9 * positionScale(b) / std::pow(T, k + 3);
      EXPECT_NEAR(q.c[k + 3], expected[k], tol);
    }
  }
}

TEST(Quintic, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const Boundary b = randomBoundary(rng);
    const Quintic q = Quintic::fromBoundary(b.p0, b.v0, b.a0, b.p1, b.v1, b.a1, b.T);
    const double h = 1e-5 * b.T;
    const double t = unit(rng) * b.T;
    const double tol_v = 1e-6 * positionScale(b) / b.T;
    const double tol_a = tol_v / b.T;
    const double tol_j = tol_a / b.T;
    SCOPED_TRACE(testing::Message() << "case " << i << " T=" << b.T << " t=" << t);
    EXPECT_NEAR((q.position(t + h) - q.position(t - h)) / (2 * h), q.velocity(t), tol_v);
    EXPECT_NEAR((q.velocity(t + h) - q.velocity(t - h)) / (2 * h), q.acceleration(t), tol_a);
    EXPECT_NEAR((q.acceleration(t + h) - q.acceleration(t - h)) / (2 * h), q.jerk(t), tol_j);
  }
}

TEST(Quintic, RestToRestIsTheMinimumJerkProfile) {
  const Quintic q = Quintic::fromBoundary(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0);
  EXPECT_NEAR(q.c[3], 10.0, 1e-12);
  EXPECT_NEAR(q.c[4], -15.0, 1e-12);
  EXPECT_NEAR(q.c[5], 6.0, 1e-12);
  EXPECT_NEAR(q.position(0.5), 0.5, 1e-12);  // symmetric
}

TEST(Quintic, ConstantVelocityStaysLinear) {
  const Quintic q = Quintic::fromBoundary(1.0, 2.0, 0.0, 1.0 + 2.0 * 3.0, 2.0, 0.0, 3.0);
  for (int k = 2; k < 6; ++k) {
    EXPECT_NEAR(q.c[k], 0.0, 1e-12) << "c[" << k << "]";
  }
  EXPECT_NEAR(q.position(1.7), 1.0 + 2.0 * 1.7, 1e-12);
}

TEST(Trajectory3, IsThreeIndependentAxes) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    Boundary axis[3];
    for (auto& b : axis) {
      b = randomBoundary(rng);
    }
    const double T = axis[0].T;
    const Vec3 p0{axis[0].p0, axis[1].p0, axis[2].p0};
    const Vec3 v0{axis[0].v0, axis[1].v0, axis[2].v0};
    const Vec3 a0{axis[0].a0, axis[1].a0, axis[2].a0};
    const Vec3 p1{axis[0].p1, axis[1].p1, axis[2].p1};
    const Vec3 v1{axis[0].v1, axis[1].v1, axis[2].v1};
    const Vec3 a1{axis[0].a1, axis[1].a1, axis[2].a1};
    const Trajectory3 traj = Trajectory3::fromBoundary(p0, v0, a0, p1, v1, a1, T);
    ASSERT_EQ(traj.duration, T);
    const double t = unit(rng) * T;
    for (int k = 0; k < 3; ++k) {
      const Boundary& b = axis[k];
      const Quintic q = Quintic::fromBoundary(b.p0, b.v0, b.a0, b.p1, b.v1, b.a1, T);
      EXPECT_EQ(traj.axis[k].c, q.c);
      EXPECT_DOUBLE_EQ(traj.position(t)[k], q.position(t));
      EXPECT_DOUBLE_EQ(traj.velocity(t)[k], q.velocity(t));
      EXPECT_DOUBLE_EQ(traj.acceleration(t)[k], q.acceleration(t));
    }
    double scale = 0.0;
    for (const auto& b : axis) {
      scale = std::max(scale, positionScale({b.p0, b.v0, b.a0, b.p1, b.v1, b.a1, T}));
    }
    const double tol = 1e-10 * scale;
    EXPECT_LT((traj.position(0.0) - p0).norm(), tol);
    EXPECT_LT((traj.velocity(0.0) - v0).norm(), tol / T);
    EXPECT_LT((traj.acceleration(0.0) - a0).norm(), tol / (T * T));
    EXPECT_LT((traj.position(T) - p1).norm(), tol);
    EXPECT_LT((traj.velocity(T) - v1).norm(), tol / T);
    EXPECT_LT((traj.acceleration(T) - a1).norm(), tol / (T * T));
  }
}

}  // namespace
}  // namespace burrow
