#include "burrow/mapping/voxel_grid3.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "burrow/core/error.hpp"

namespace burrow {

std::string_view toString(Occupancy occupancy) {
  switch (occupancy) {
    case Occupancy::Unknown:
      return "unknown";
    case Occupancy::Free:
      return "free";
    case Occupancy::Occupied:
      return "occupied";
  }
  return "invalid";
}

VoxelGrid3::VoxelGrid3(const Vec3& origin, double resolution, const Index3& dims, Occupancy fill) {
  reset(origin, resolution, dims, fill);
}

void VoxelGrid3::reset(const Vec3& origin, double resolution, const Index3& dims, Occupancy fill) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw ConfigError("VoxelGrid3: resolution must be positive, got " + std::to_string(resolution));
  }
  if ((dims.array() <= 0).any()) {
    throw ConfigError("VoxelGrid3: dims must be positive, got " + std::to_string(dims.x()) + " x " +
                      std::to_string(dims.y()) + " x " + std::to_string(dims.z()));
  }
  if (!origin.allFinite()) {
    throw ConfigError("VoxelGrid3: origin must be finite");
  }
  origin_ = origin;
  resolution_ = resolution;
  dims_ = dims;
  cells_.assign(static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) *
                    static_cast<std::size_t>(dims.z()),
                fill);
}

Index3 VoxelGrid3::cellOf(const Vec3& p) const {
  // Clamped so that far-away points do not overflow the int cast.
  const Vec3 q = ((p - origin_) / resolution_).array().floor().cwiseMax(-1e9).cwiseMin(1e9);
  return q.cast<int>();
}

std::optional<Index3> VoxelGrid3::find(const Vec3& p) const {
  if (!p.allFinite() || cells_.empty()) {
    return std::nullopt;
  }
  const Vec3 q = ((p - origin_) / resolution_).array().floor();
  if ((q.array() < 0.0).any() || q.x() >= dims_.x() || q.y() >= dims_.y() || q.z() >= dims_.z()) {
    return std::nullopt;
  }
  return Index3(q.cast<int>());
}

Vec3 VoxelGrid3::center(const Index3& cell) const {
  return origin_ + (cell.cast<double>().array() + 0.5).matrix() * resolution_;
}

Index3 VoxelGrid3::unlinear(std::size_t index) const {
  const auto nx = static_cast<std::size_t>(dims_.x());
  const auto ny = static_cast<std::size_t>(dims_.y());
  return {static_cast<int>(index % nx), static_cast<int>((index / nx) % ny),
          static_cast<int>(index / (nx * ny))};
}

Occupancy VoxelGrid3::atPoint(const Vec3& p) const {
  const auto cell = find(p);
  return cell ? cells_[linear(*cell)] : Occupancy::Unknown;
}

void VoxelGrid3::fillBox(const Vec3& min, const Vec3& max, Occupancy value) {
  if (cells_.empty()) {
    return;
  }
  // Cells whose centre c satisfies min <= c <= max: ceil((min - o) / r - 0.5) .. floor((max - o) /
  // r - 0.5).
  const Vec3 lo = ((min - origin_) / resolution_).array() - 0.5;
  const Vec3 hi = ((max - origin_) / resolution_).array() - 0.5;
  Index3 a;
  Index3 b;
  for (int d = 0; d < 3; ++d) {
    a[d] = std::max(0, static_cast<int>(std::ceil(lo[d] - 1e-9)));
    b[d] = std::min(dims_[d] - 1, static_cast<int>(std::floor(hi[d] + 1e-9)));
  }
  for (int z = a.z(); z <= b.z(); ++z) {
    for (int y = a.y(); y <= b.y(); ++y) {
      for (int x = a.x(); x <= b.x(); ++x) {
        cells_[linear({x, y, z})] = value;
      }
    }
  }
}

void VoxelGrid3::fill(Occupancy value) { std::fill(cells_.begin(), cells_.end(), value); }

std::size_t VoxelGrid3::count(Occupancy value) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), value));
}

}  // namespace burrow
