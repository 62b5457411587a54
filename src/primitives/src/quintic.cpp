#include "burrow/primitives/quintic.hpp"

namespace burrow {

Quintic Quintic::fromBoundary(double p0, double v0, double a0, double p1, double v1, double a1,
                              double T) {
  Quintic q;
  // Thesis eq. 6.3 prints C_3 = xddot; with p = sum C_i t^(i-1) the t^2 coefficient must be
  // xddot / 2 so that p''(0) = a0 (eq. 6.6 gives a(0) = 2 C_3).
  q.c[0] = p0;
  q.c[1] = v0;
  q.c[2] = 0.5 * a0;
  // B of eq. 6.4: boundary differences minus what c0..c2 already contribute at t = T.
  const double dp = p1 - (p0 + v0 * T + q.c[2] * T * T);
  const double dv = v1 - (v0 + a0 * T);
  const double da = a1 - a0;
  // A^-1 B in closed form (A is the 3x3 matrix of eq. 6.5).
  const double inv_t = 1.0 / T;
  const double inv_t2 = inv_t * inv_t;
  const double inv_t3 = inv_t2 * inv_t;
  q.c[3] = (10.0 * dp - 4.0 * dv * T + 0.5 * da * T * T) * inv_t3;
  q.c[4] = (-15.0 * dp + 7.0 * dv * T - da * T * T) * inv_t3 * inv_t;
  q.c[5] = (6.0 * dp - 3.0 * dv * T + 0.5 * da * T * T) * inv_t3 * inv_t2;
  return q;
}

double Quintic::position(double t) const {
  return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
}

double Quintic::velocity(double t) const {
  return c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
}

double Quintic::acceleration(double t) const {
  return 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
}

double Quintic::jerk(double t) const { return 6.0 * c[3] + t * (24.0 * c[4] + t * 60.0 * c[5]); }

Trajectory3 Trajectory3::fromBoundary(const Vec3& p0, const Vec3& v0, const Vec3& a0,
                                      const Vec3& p1, const Vec3& v1, const Vec3& a1,
                                      double duration) {
  Trajectory3 traj;
  traj.duration = duration;
  for (int i = 0; i < 3; ++i) {
    traj.axis[i] = Quintic::fromBoundary(p0[i], v0[i], a0[i], p1[i], v1[i], a1[i], duration);
  }
  return traj;
}

Vec3 Trajectory3::position(double t) const {
  return {axis[0].position(t), axis[1].position(t), axis[2].position(t)};
}

Vec3 Trajectory3::velocity(double t) const {
  return {axis[0].velocity(t), axis[1].velocity(t), axis[2].velocity(t)};
}

Vec3 Trajectory3::acceleration(double t) const {
  return {axis[0].acceleration(t), axis[1].acceleration(t), axis[2].acceleration(t)};
}

}  // namespace burrow
