#pragma once
/// @file
/// Dense 3D occupancy grid: the planning view of the local map (thesis §3.3.3-3.3.4).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "burrow/core/types.hpp"

namespace burrow {

/// Integer cell index (x, y, z) in a VoxelGrid3.
using Index3 = Eigen::Vector3i;

/// Occupancy of one voxel.
enum class Occupancy : std::uint8_t {
  Unknown = 0,   ///< never observed (or outside the map)
  Free = 1,      ///< a beam passed through it
  Occupied = 2,  ///< a beam ended in it
};

std::string_view toString(Occupancy occupancy);

/// Axis-aligned dense voxel grid. Cell (i, j, k) covers
/// [origin + (i, j, k) * resolution, origin + (i + 1, j + 1, k + 1) * resolution).
/// Storage is x-fastest: linear = i + nx * (j + ny * k).
/// Not thread safe for writes; concurrent const access is safe.
class VoxelGrid3 {
 public:
  VoxelGrid3() = default;

  /// @param origin minimum corner of cell (0, 0, 0) [m], in the frame of the map (usually odometry)
  /// @param resolution edge length of a cell [m], > 0
  /// @param dims number of cells along x, y, z, each > 0
  /// @param fill initial occupancy of every cell
  /// @throws ConfigError if the resolution or a dimension is not positive.
  VoxelGrid3(const Vec3& origin, double resolution, const Index3& dims,
             Occupancy fill = Occupancy::Unknown);

  /// Re-initialises the grid (reuses the allocation when the size does not grow).
  /// @throws ConfigError as the constructor.
  void reset(const Vec3& origin, double resolution, const Index3& dims,
             Occupancy fill = Occupancy::Unknown);

  [[nodiscard]] const Vec3& origin() const { return origin_; }     ///< min corner [m]
  [[nodiscard]] double resolution() const { return resolution_; }  ///< cell edge [m]
  [[nodiscard]] const Index3& dims() const { return dims_; }
  [[nodiscard]] std::size_t size() const { return cells_.size(); }
  [[nodiscard]] bool empty() const { return cells_.empty(); }

  /// True when `cell` lies inside the grid.
  [[nodiscard]] bool contains(const Index3& cell) const {
    return cell.x() >= 0 && cell.y() >= 0 && cell.z() >= 0 && cell.x() < dims_.x() &&
           cell.y() < dims_.y() && cell.z() < dims_.z();
  }
  /// Index of the cell containing the finite point `p` [m], which may lie outside the grid.
  [[nodiscard]] Index3 cellOf(const Vec3& p) const;
  /// Index of the cell containing `p` [m], or nullopt outside the grid or for non-finite `p`.
  [[nodiscard]] std::optional<Index3> find(const Vec3& p) const;
  /// Centre of `cell` [m] (defined outside the grid too).
  [[nodiscard]] Vec3 center(const Index3& cell) const;
  /// Linear storage index of an in-grid cell.
  [[nodiscard]] std::size_t linear(const Index3& cell) const {
    return static_cast<std::size_t>(cell.x()) +
           static_cast<std::size_t>(dims_.x()) *
               (static_cast<std::size_t>(cell.y()) +
                static_cast<std::size_t>(dims_.y()) * static_cast<std::size_t>(cell.z()));
  }
  /// Cell of a linear storage index.
  [[nodiscard]] Index3 unlinear(std::size_t index) const;

  /// Occupancy of `cell`; Unknown outside the grid.
  [[nodiscard]] Occupancy at(const Index3& cell) const {
    return contains(cell) ? cells_[linear(cell)] : Occupancy::Unknown;
  }
  /// Occupancy at point `p` [m]; Unknown outside the grid.
  [[nodiscard]] Occupancy atPoint(const Vec3& p) const;
  /// Sets an in-grid cell; cells outside are ignored.
  void set(const Index3& cell, Occupancy value) {
    if (contains(cell)) {
      cells_[linear(cell)] = value;
    }
  }
  /// Sets every cell whose centre lies in the box [min, max] [m].
  void fillBox(const Vec3& min, const Vec3& max, Occupancy value);
  /// Sets every cell to `value`.
  void fill(Occupancy value);

  [[nodiscard]] std::span<const Occupancy> cells() const { return cells_; }
  [[nodiscard]] std::span<Occupancy> cells() { return cells_; }
  /// Number of cells with the given occupancy.
  [[nodiscard]] std::size_t count(Occupancy value) const;

 private:
  Vec3 origin_{Vec3::Zero()};
  double resolution_{1.0};
  Index3 dims_{Index3::Zero()};
  std::vector<Occupancy> cells_;
};

}  // namespace burrow
