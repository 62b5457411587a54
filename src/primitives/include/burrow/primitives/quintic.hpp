#pragma once
/// @file
/// Quintic polynomials per axis (thesis eq. 6.3-6.6): p(t) = sum c_i t^i, i = 0..5, meeting
/// position, velocity and acceleration at t = 0 and t = T.
///
/// Correction to the thesis: eq. 6.3 prints C_{1-3} = [x, xdot, xddot]. With eq. 6.6,
/// a(0) = 2 C_3, so the t^2 coefficient must be xddot / 2; this implementation uses c[2] = a0 / 2.

#include <array>

#include "burrow/core/types.hpp"

namespace burrow {

/// One axis. Coefficients c[0..5] [m, m/s, m/s^2, m/s^3, m/s^4, m/s^5].
/// Plain value type; all members are const and thread safe.
struct Quintic {
  std::array<double, 6> c{};

  /// Solves eq. 6.4-6.5 in closed form (no matrix inverse at run time).
  /// @param p0,v0,a0 position [m], velocity [m/s], acceleration [m/s^2] at t = 0
  /// @param p1,v1,a1 the same at t = T
  /// @param T duration [s]. @pre T > 0 and finite (not checked).
  /// @return the unique quintic meeting the six boundary conditions.
  static Quintic fromBoundary(double p0, double v0, double a0, double p1, double v1, double a1,
                              double T);
  /// Position at time t [s] (Horner; t is not clamped to [0, T]) [m].
  [[nodiscard]] double position(double t) const;
  /// First derivative at t [s] [m/s].
  [[nodiscard]] double velocity(double t) const;
  /// Second derivative at t [s] [m/s^2].
  [[nodiscard]] double acceleration(double t) const;
  /// Third derivative at t [s] [m/s^3].
  [[nodiscard]] double jerk(double t) const;
};

/// Three independent quintics (x, y, z) over [0, duration], in whichever frame the boundary
/// conditions were given (the planning frame for primitives).
struct Trajectory3 {
  std::array<Quintic, 3> axis{};
  double duration{1.0};  ///< [s]

  /// Per-axis Quintic::fromBoundary.
  /// @param p0,v0,a0 start position [m], velocity [m/s], acceleration [m/s^2]
  /// @param p1,v1,a1 end position, velocity, acceleration, in the same frame as the start
  /// @param duration [s]. @pre duration > 0 and finite (not checked).
  static Trajectory3 fromBoundary(const Vec3& p0, const Vec3& v0, const Vec3& a0, const Vec3& p1,
                                  const Vec3& v1, const Vec3& a1, double duration);
  /// Position at t [s] (not clamped to [0, duration]) [m].
  [[nodiscard]] Vec3 position(double t) const;
  /// Velocity at t [s] [m/s].
  [[nodiscard]] Vec3 velocity(double t) const;
  /// Acceleration at t [s] [m/s^2].
  [[nodiscard]] Vec3 acceleration(double t) const;
};

}  // namespace burrow
