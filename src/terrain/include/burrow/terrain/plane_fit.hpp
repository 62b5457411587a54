#pragma once
/// @file
/// Closed-form least-squares plane fit from accumulated moments (principal component analysis).
/// The plane minimises the sum of squared orthogonal distances; its normal is the eigenvector of
/// the smallest eigenvalue of the points' covariance, and that eigenvalue is the variance of the
/// points about the plane (the thesis's roughness, §8.4.2).

#include <cstddef>
#include <optional>

#include "burrow/core/types.hpp"

namespace burrow::terrain {

/// A fitted plane.
struct PlaneFit {
  Vec3 centroid{Vec3::Zero()};  ///< mean of the points, in the points' frame [m]
  Vec3 normal{Vec3::UnitZ()};   ///< unit normal, oriented with normal.z() >= 0
  double variance_m2{0.0};      ///< mean squared orthogonal distance to the plane [m^2]
  /// Standard deviation of the points along the plane's second principal axis [m]; small when
  /// the points are (nearly) collinear and the plane is ill-defined.
  double minor_spread_m{0.0};
  double slope_rad{0.0};  ///< angle between the normal and +z [rad], in [0, pi/2]
  std::size_t count{0};

  /// Height of the plane at (x, y) [m]; the centroid's z when the plane is vertical.
  [[nodiscard]] double heightAt(double x, double y) const;
};

/// Angle between a normal and the vertical [rad], in [0, pi/2]: acos(|n.z| / |n|).
/// (The thesis's Algorithm "Roughness and slope map creation" writes acos(|n||v| / (n.v)),
/// which is the reciprocal of the cosine; this is the intended angle.)
double slopeOfNormal(const Vec3& normal);

/// Running first and second moments of 3D points, in coordinates relative to a fixed reference
/// (keep the reference near the points for precision). Mergeable, so that cells can be combined.
struct PlaneMoments {
  double n{0.0};
  double sx{0.0}, sy{0.0}, sz{0.0};
  double sxx{0.0}, sxy{0.0}, sxz{0.0}, syy{0.0}, syz{0.0}, szz{0.0};

  void add(double x, double y, double z) {
    n += 1.0;
    sx += x;
    sy += y;
    sz += z;
    sxx += x * x;
    sxy += x * y;
    sxz += x * z;
    syy += y * y;
    syz += y * z;
    szz += z * z;
  }
  /// Adds `other`, whose coordinates are `offset` + (this struct's coordinates) [m].
  /// That is: a point stored in `other` as p is at p + offset in this struct's frame.
  void merge(const PlaneMoments& other, const Vec3& offset);

  /// Least-squares plane; nullopt with fewer than 3 points. Coordinates of the result are in the
  /// moments' frame.
  [[nodiscard]] std::optional<PlaneFit> fit() const;
};

}  // namespace burrow::terrain
