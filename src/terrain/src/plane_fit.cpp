#include "burrow/terrain/plane_fit.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace burrow::terrain {

double slopeOfNormal(const Vec3& normal) {
  const double norm = normal.norm();
  if (!(norm > 0.0)) {
    return 0.0;
  }
  return std::acos(std::clamp(std::abs(normal.z()) / norm, 0.0, 1.0));
}

double PlaneFit::heightAt(double x, double y) const {
  if (std::abs(normal.z()) < 1e-9) {
    return centroid.z();
  }
  return centroid.z() -
         (normal.x() * (x - centroid.x()) + normal.y() * (y - centroid.y())) / normal.z();
}

void PlaneMoments::merge(const PlaneMoments& o, const Vec3& offset) {
  const double ox = offset.x();
  const double oy = offset.y();
  const double oz = offset.z();
  n += o.n;
  sxx += o.sxx + 2.0 * ox * o.sx + o.n * ox * ox;
  syy += o.syy + 2.0 * oy * o.sy + o.n * oy * oy;
  szz += o.szz + 2.0 * oz * o.sz + o.n * oz * oz;
  sxy += o.sxy + ox * o.sy + oy * o.sx + o.n * ox * oy;
  sxz += o.sxz + ox * o.sz + oz * o.sx + o.n * ox * oz;
  syz += o.syz + oy * o.sz + oz * o.sy + o.n * oy * oz;
  sx += o.sx + o.n * ox;
  sy += o.sy + o.n * oy;
  sz += o.sz + o.n * oz;
}

std::optional<PlaneFit> PlaneMoments::fit() const {
  if (n < 3.0) {
    return std::nullopt;
  }
  const double inv = 1.0 / n;
  const Vec3 mean(sx * inv, sy * inv, sz * inv);
  Mat3 cov;
  cov(0, 0) = sxx * inv - mean.x() * mean.x();
  cov(1, 1) = syy * inv - mean.y() * mean.y();
  cov(2, 2) = szz * inv - mean.z() * mean.z();
  cov(0, 1) = cov(1, 0) = sxy * inv - mean.x() * mean.y();
  cov(0, 2) = cov(2, 0) = sxz * inv - mean.x() * mean.z();
  cov(1, 2) = cov(2, 1) = syz * inv - mean.y() * mean.z();

  // Closed form (Cardano + cross products); eigenvalues ascending.
  Eigen::SelfAdjointEigenSolver<Mat3> solver;
  solver.computeDirect(cov);
  PlaneFit result;
  result.centroid = mean;
  result.count = static_cast<std::size_t>(n);
  Vec3 normal = solver.eigenvectors().col(0);
  if (!normal.allFinite() || !(normal.norm() > 0.0)) {
    return std::nullopt;
  }
  normal.normalize();
  if (normal.z() < 0.0) {
    normal = -normal;
  }
  result.normal = normal;
  result.variance_m2 = std::max(0.0, solver.eigenvalues()(0));
  result.minor_spread_m = std::sqrt(std::max(0.0, solver.eigenvalues()(1)));
  result.slope_rad = slopeOfNormal(normal);
  return result;
}

}  // namespace burrow::terrain
