#include "burrow/exploration/frontier_views.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "burrow/core/validation.hpp"

namespace burrow::exploration {

void FrontierViewParams::validate() const {
  validation::requireNonNegative("FrontierViewParams", "min_range_m", min_range_m);
  validation::requirePositive("FrontierViewParams", "range_m", range_m);
  if (!(range_m > min_range_m)) {
    validation::fail("FrontierViewParams", "range_m", "> min_range_m", range_m);
  }
  if (!(half_fov_rad > 0.0) || !(half_fov_rad <= 0.5 * std::numbers::pi)) {
    validation::fail("FrontierViewParams", "half_fov_rad", "in (0, pi/2]", half_fov_rad);
  }
  validation::requirePositive("FrontierViewParams", "view_spacing_m", view_spacing_m);
  if (views_to_exclude < 1) {
    validation::fail("FrontierViewParams", "views_to_exclude", ">= 1", views_to_exclude);
  }
}

namespace {
const FrontierViewParams& validated(const FrontierViewParams& p) {
  p.validate();
  return p;
}
constexpr std::array<std::array<int, 2>, 4> kHorizontal{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
}  // namespace

FrontierViews::FrontierViews(const FrontierViewParams& params) : params_(validated(params)) {}

std::uint64_t FrontierViews::key(const VoxelGrid3& grid, const Index3& cell) {
  // The cell's index on the lattice through the grid's cells, from its centre: independent of
  // where the (growing) grid starts. 21 bits per axis, offset to be non-negative.
  const Vec3 c = grid.center(cell) / grid.resolution();
  const auto q = [](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v)) + (1 << 20)) &
           0x1FFFFFULL;
  };
  return q(c.x()) | (q(c.y()) << 21U) | (q(c.z()) << 42U);
}

bool FrontierViews::inView(const VoxelGrid3& grid, const Vec3& target, const Vec3& origin,
                           const Mat3& R_sensor_odom) const {
  const Vec3 d = target - origin;
  const double dist = d.norm();
  if (dist < params_.min_range_m || dist > params_.range_m) {
    return false;
  }
  const Vec3 v = R_sensor_odom * d;
  if (std::abs(std::atan2(v.z(), v.head<2>().norm())) > params_.half_fov_rad) {
    return false;
  }
  const double res = grid.resolution();
  const double step = 0.5 * res;
  const double end = dist - 1.5 * res;
  const Vec3 u = d / dist;
  for (double t = step; t < end; t += step) {
    if (grid.atPoint(origin + u * t) != Occupancy::Free) {
      return false;
    }
  }
  return true;
}

std::size_t FrontierViews::observe(const VoxelGrid3& grid, const FrontierIndex& index,
                                   const Vec3& origin_odom, const Mat3& R_odom_sensor) {
  if (!params_.enabled || grid.empty() || !origin_odom.allFinite() || !R_odom_sensor.allFinite()) {
    return 0;
  }
  const Mat3 R_sensor_odom = R_odom_sensor.transpose();
  const double res = grid.resolution();
  const double reach2 = std::pow(params_.range_m + res, 2);
  std::size_t counted = 0;
  for (const std::uint32_t linear : index.frontierCells()) {
    const Index3 c = grid.unlinear(linear);
    const Vec3 p = grid.center(c);
    if ((p - origin_odom).squaredNorm() > reach2) {
      continue;
    }
    bool seen = false;
    for (const auto& o : kHorizontal) {
      const Index3 n(c.x() + o[0], c.y() + o[1], c.z());
      if (grid.at(n) == Occupancy::Unknown &&
          inView(grid, grid.center(n), origin_odom, R_sensor_odom)) {
        seen = true;
        break;
      }
    }
    if (!seen) {
      continue;
    }
    View& v = views_[key(grid, c)];
    const Vec3f o = origin_odom.cast<float>();
    if (v.count == 0 || (o - v.last_origin).norm() >= params_.view_spacing_m) {
      ++v.count;
      v.last_origin = o;
      ++counted;
    }
  }
  return counted;
}

int FrontierViews::views(const VoxelGrid3& grid, std::size_t linear) const {
  if (grid.empty() || linear >= grid.size()) {
    return 0;
  }
  const auto it = views_.find(key(grid, grid.unlinear(linear)));
  return it == views_.end() ? 0 : it->second.count;
}

std::vector<std::uint8_t> FrontierViews::excludedSlots(const VoxelGrid3& grid,
                                                       const FrontierIndex& index) const {
  std::vector<std::uint8_t> out;
  if (!params_.enabled || views_.empty()) {
    return out;
  }
  const auto cells = index.frontierCells();
  out.assign(cells.size(), 0);
  bool any = false;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (views(grid, cells[k]) >= params_.views_to_exclude) {
      out[k] = 1;
      any = true;
    }
  }
  if (!any) {
    out.clear();
  }
  return out;
}

}  // namespace burrow::exploration
