#pragma once
/// @file
/// The 2D grid of the terrain map in the gravity-aligned x-y plane.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "burrow/core/types.hpp"

namespace burrow::terrain {

/// A regular grid: `cols` cells along x, `rows` along y, cell (col, row) covering
/// [origin_x + col * res, origin_x + (col + 1) * res) x [origin_y + row * res, ...).
/// Cells are stored row-major: index = row * cols + col.
struct GridSpec {
  double resolution_m{0.05};  ///< cell side [m]
  double origin_x_m{0.0};     ///< x of the grid's min corner [m]
  double origin_y_m{0.0};     ///< y of the grid's min corner [m]
  std::uint32_t cols{0};      ///< cells along x
  std::uint32_t rows{0};      ///< cells along y

  [[nodiscard]] std::size_t cellCount() const {
    return static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  }
  [[nodiscard]] std::size_t index(std::uint32_t col, std::uint32_t row) const {
    return static_cast<std::size_t>(row) * cols + col;
  }
  /// Centre of a cell [m].
  [[nodiscard]] Vec2 cellCentre(std::uint32_t col, std::uint32_t row) const {
    return {origin_x_m + (col + 0.5) * resolution_m, origin_y_m + (row + 0.5) * resolution_m};
  }
  /// Cell containing (x, y) [m]; false outside the grid or for NaN. Every binning in the terrain
  /// module goes through this, so that all analyses put a point in the same cell.
  [[nodiscard]] bool locate(double x, double y, std::uint32_t& col, std::uint32_t& row) const {
    return locate(x, y, 1.0 / resolution_m, col, row);
  }
  /// Same with the inverse resolution precomputed [1/m] (for loops over many points).
  [[nodiscard]] bool locate(double x, double y, double inv_resolution, std::uint32_t& col,
                            std::uint32_t& row) const {
    const double fx = std::floor((x - origin_x_m) * inv_resolution);
    const double fy = std::floor((y - origin_y_m) * inv_resolution);
    if (!(fx >= 0.0 && fy >= 0.0 && fx < cols && fy < rows)) {
      return false;
    }
    col = static_cast<std::uint32_t>(fx);
    row = static_cast<std::uint32_t>(fy);
    return true;
  }
  /// Index of the cell containing (x, y) [m], or nullopt outside the grid or for NaN.
  [[nodiscard]] std::optional<std::size_t> indexOf(double x, double y) const {
    std::uint32_t col = 0;
    std::uint32_t row = 0;
    if (!locate(x, y, col, row)) {
      return std::nullopt;
    }
    return index(col, row);
  }
};

}  // namespace burrow::terrain
