#pragma once
/// @file
/// Terrain analysis (thesis §8.4): ground selection, elevation / roughness / slope / step maps,
/// classification into easy / difficult / untraversable (§8.2). Two implementations share the
/// selection and the classification and differ only in the per-cell plane fit:
/// FastTerrainAnalyzer (one pass of moment sums, closed-form PCA) and RansacTerrainAnalyzer
/// (the thesis's per-cell PCL RANSAC, as a reference; ransac_terrain_analyzer.hpp).

#include <cstdint>
#include <expected>
#include <span>
#include <string>
#include <string_view>

#include "burrow/core/types.hpp"
#include "burrow/terrain/grid.hpp"
#include "burrow/terrain/terrain_map.hpp"
#include "burrow/terrain/terrain_params.hpp"

namespace burrow::terrain {

/// Why an analysis produced no map.
enum class TerrainErrorCode {
  InvalidParams,  ///< TerrainParams::validate failed
  GridTooLarge,   ///< the extent at this resolution needs more than max_cells cells
};

struct TerrainError {
  TerrainErrorCode code{TerrainErrorCode::InvalidParams};
  std::string message;
};

/// Interface of the analyses. Implementations hold no mutable state: `analyze` may be called
/// concurrently on one object (RansacTerrainAnalyzer excepted, see there).
class TerrainAnalyzer {
 public:
  virtual ~TerrainAnalyzer() = default;

  /// Analyses a cloud in the gravity-aligned body frame (z up, origin at the vehicle).
  /// Non-finite points are skipped; points outside params.ground are dropped. The grid is the
  /// window of params.ground, or the bounding box of the ground points (an empty grid if none).
  /// @param points_gravity_aligned points [m], gravity-aligned body frame.
  /// @return the map, or an error for invalid parameters or a grid above params.max_cells.
  [[nodiscard]] std::expected<TerrainMap, TerrainError> analyze(
      std::span<const Vec3f> points_gravity_aligned, const TerrainParams& params) const;

  /// As above on a given grid (params.ground.window_half_size_m is ignored; points outside the
  /// grid are dropped). An empty cloud gives a map of Unknown cells.
  [[nodiscard]] std::expected<TerrainMap, TerrainError> analyze(
      std::span<const Vec3f> points_gravity_aligned, const TerrainParams& params,
      const GridSpec& grid) const;

  /// Short name for reports ("fast", "ransac").
  [[nodiscard]] virtual std::string_view name() const = 0;

 protected:
  /// Fills count, elevation_m, plane_z_m, plane_dzdx/dzdy, roughness_m2 and slope_rad of `map`
  /// (already reset to the grid) from the ground points, all inside the grid; increments
  /// stats.degenerate_cells. `cells[k]` is the grid index of `ground[k]`: every analysis bins a
  /// point into the same cell.
  virtual void fitCells(std::span<const Vec3f> ground, std::span<const std::uint32_t> cells,
                        const TerrainParams& params, TerrainMap& map) const = 0;
};

/// Per-cell sums in one pass over the points, then a closed-form plane per cell (optionally over
/// a neighbourhood window). O(points + cells); no allocation besides the map and one buffer.
class FastTerrainAnalyzer final : public TerrainAnalyzer {
 public:
  [[nodiscard]] std::string_view name() const override { return "fast"; }

 protected:
  void fitCells(std::span<const Vec3f> ground, std::span<const std::uint32_t> cells,
                const TerrainParams& params, TerrainMap& map) const override;
};

/// Step heights, classes and costs of a map whose plane layers are filled (used by `analyze`;
/// public so that callers can re-classify a map with other thresholds).
void classifyCells(const TerrainParams& params, TerrainMap& map);

}  // namespace burrow::terrain
