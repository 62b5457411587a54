#pragma once
/// @file
/// A 2D ground-traversability layer for the hybrid A* (issue 5 "Planner use", thesis ch. 8 and
/// §8.5 "future work": the terrain cost as the ground-node cost).
///
/// An x-y grid in the frame of the VoxelGrid3 it is planned with (the odometry frame), one
/// Traversability per cell. AStarPlanner looks up the cell below every ground node: Difficult
/// costs more, Untraversable is closed to rolling (the node becomes an air node), Unknown follows
/// AStarParams::unknown_terrain_policy. burrow::terrain::TerrainMapper fills one from scans.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "burrow/core/types.hpp"

namespace burrow {

/// Integer cell index (x, y) in a TraversabilityLayer.
using Index2 = Eigen::Vector2i;

/// Ground class of one cell (thesis §8.2). Unknown = no data, never "easy".
enum class Traversability : std::uint8_t {
  Unknown = 0,
  Easy = 1,
  Difficult = 2,
  Untraversable = 3,
};

std::string_view toString(Traversability traversability);

/// Dense x-y grid of Traversability. Cell (i, j) covers
/// [origin + (i, j) * resolution, origin + (i + 1, j + 1) * resolution), x-fastest storage.
/// Not thread safe for writes; concurrent const access is safe.
class TraversabilityLayer {
 public:
  TraversabilityLayer() = default;

  /// @param origin minimum corner of cell (0, 0), grid / odometry frame [m]
  /// @param resolution cell edge [m], > 0
  /// @param dims cells along x and y, each > 0
  /// @param fill initial class of every cell
  /// @throws ConfigError if the resolution or a dimension is not positive or `origin` not finite.
  TraversabilityLayer(const Vec2& origin, double resolution, const Index2& dims,
                      Traversability fill = Traversability::Unknown);

  /// Re-initialises the layer (reuses the allocation when it does not grow). @throws ConfigError
  void reset(const Vec2& origin, double resolution, const Index2& dims,
             Traversability fill = Traversability::Unknown);

  [[nodiscard]] const Vec2& origin() const { return origin_; }     ///< min corner [m]
  [[nodiscard]] double resolution() const { return resolution_; }  ///< cell edge [m]
  [[nodiscard]] const Index2& dims() const { return dims_; }
  [[nodiscard]] std::size_t size() const { return cells_.size(); }
  [[nodiscard]] bool empty() const { return cells_.empty(); }

  [[nodiscard]] bool contains(const Index2& cell) const {
    return cell.x() >= 0 && cell.y() >= 0 && cell.x() < dims_.x() && cell.y() < dims_.y();
  }
  /// Cell containing `xy` [m], or nullopt outside the layer or for a non-finite point.
  [[nodiscard]] std::optional<Index2> find(const Vec2& xy) const;
  /// Centre of `cell` [m].
  [[nodiscard]] Vec2 center(const Index2& cell) const;
  /// Class of `cell`; Unknown outside the layer.
  [[nodiscard]] Traversability at(const Index2& cell) const {
    return contains(cell) ? cells_[linear(cell)] : Traversability::Unknown;
  }
  /// Class at the point `xy` [m]; Unknown outside the layer.
  [[nodiscard]] Traversability atPoint(const Vec2& xy) const;
  /// Sets an in-layer cell; cells outside are ignored.
  void set(const Index2& cell, Traversability value) {
    if (contains(cell)) {
      cells_[linear(cell)] = value;
    }
  }
  /// Sets every cell whose centre lies in the box [min, max] [m].
  void fillBox(const Vec2& min, const Vec2& max, Traversability value);

  [[nodiscard]] std::size_t linear(const Index2& cell) const {
    return static_cast<std::size_t>(cell.x()) +
           static_cast<std::size_t>(dims_.x()) * static_cast<std::size_t>(cell.y());
  }
  [[nodiscard]] std::span<const Traversability> cells() const { return cells_; }
  [[nodiscard]] std::span<Traversability> cells() { return cells_; }
  /// Number of cells of class `value`.
  [[nodiscard]] std::size_t count(Traversability value) const;

 private:
  Vec2 origin_{Vec2::Zero()};
  double resolution_{1.0};
  Index2 dims_{Index2::Zero()};
  std::vector<Traversability> cells_;
};

}  // namespace burrow
