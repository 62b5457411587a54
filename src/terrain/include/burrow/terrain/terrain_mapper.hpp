#pragma once
/// @file
/// Ground traversability for the hybrid A* (issue 5 "Planner use"): accumulates the ground points
/// of successive scans in the odometry frame, runs the fast analysis (thesis §8.4) on demand and
/// converts the classes into the planner's TraversabilityLayer (burrow::mapping).
///
/// Typical use, once per scan and once per mid-level planning cycle:
/// @code
///   terrain::TerrainMapper mapper(params);            // one per vehicle
///   mapper.insertScan(points_odom, state.position);   // every scan (cloud already in odometry)
///   local_map.insertScan(points_odom, sensor_origin); // the voxel map, as before
///   auto layer = mapper.layer();                      // before planning
///   if (layer) result = astar.plan(grid, *layer, start, goal);
/// @endcode

#include <cstddef>
#include <deque>
#include <expected>
#include <span>
#include <string_view>
#include <vector>

#include "burrow/core/types.hpp"
#include "burrow/mapping/traversability_layer.hpp"
#include "burrow/terrain/terrain_analyzer.hpp"
#include "burrow/terrain/terrain_map.hpp"
#include "burrow/terrain/terrain_params.hpp"

namespace burrow::terrain {

/// Parameters of TerrainMapper.
struct TerrainMapperParams {
  /// Resolution, cell rules, classes and vehicle capability of the analysis. `analysis.ground`
  /// is not used (the z range and the window are the fields below). Default resolution 0.2 m:
  /// the voxel size of the local map, and coarse enough that the flanks of single pebbles
  /// (gravel_bumps) do not read as too steep.
  TerrainParams analysis{.resolution_m = 0.2};
  /// Ground points are those from `min_dz_m` to `max_dz_m` relative to the vehicle's z at the
  /// scan (thesis §8.4.1: "below the height of the vehicle") [m]; min_dz_m < max_dz_m.
  double min_dz_m{-3.0};
  double max_dz_m{0.0};
  /// Half size of the square x-y window around the latest vehicle position that is kept and
  /// analysed [m], > 0; (2 * it / resolution)^2 must stay within analysis.max_cells.
  double window_half_size_m{5.0};
  /// Memory bounds: at most this many scans and ground points are kept (the oldest scans go
  /// first; a single scan above max_points is decimated evenly), each >= 1.
  std::size_t max_scans{20};
  std::size_t max_points{300'000};
  /// Untraversable cells grow by this radius in the layer (cells whose centre is within it of an
  /// untraversable cell's centre) [m], >= 0: the planner checks the terrain under the node centre
  /// only, so half the wheel track keeps the wheels off the rocks.
  double inflate_untraversable_m{0.0};

  /// @throws ConfigError naming the field ("TerrainMapperParams.<field>") and the value.
  void validate() const;
};

/// What insertScan did with a scan.
struct TerrainInsertStats {
  std::size_t input_points{0};
  std::size_t non_finite_points{0};
  std::size_t out_of_range_points{0};  ///< outside the z range or the window
  std::size_t kept_points{0};          ///< stored as ground points (after decimation)
  std::size_t dropped_scans{0};        ///< older scans evicted by the caps or the window
};

/// Rolling ground-point map and its traversability. Frames: odometry (gravity aligned, z up), the
/// same frame as the LocalMap / VoxelGrid3 the layer is planned with.
/// Memory: at most max_points stored points (12 bytes each) plus one analysis grid.
/// Not thread safe: one instance per vehicle / thread.
class TerrainMapper {
 public:
  /// @throws ConfigError if `params` is invalid.
  explicit TerrainMapper(const TerrainMapperParams& params = {});

  /// Adds the ground points of one scan and moves the window to `vehicle_odom`.
  /// @param points_odom the scan in the odometry frame [m] (transformed by the state at its
  ///        stamp, as for LocalMap::insertScan); non-finite points are skipped.
  /// @param vehicle_odom body origin at the scan, odometry frame [m]; must be finite (else the
  ///        scan is ignored and every point counts as out of range).
  TerrainInsertStats insertScan(std::span<const Vec3f> points_odom, const Vec3& vehicle_odom);

  /// Runs FastTerrainAnalyzer over the stored points on the grid of the window around the latest
  /// vehicle position (cell boundaries at multiples of the resolution, so cells stay put as the
  /// vehicle moves). Before any scan: a map of Unknown cells around the origin.
  /// @return the terrain map (odometry frame x-y), or the analysis error.
  [[nodiscard]] std::expected<TerrainMap, TerrainError> analyze();

  /// analyze() converted by toTraversabilityLayer (with inflate_untraversable_m).
  [[nodiscard]] std::expected<TraversabilityLayer, TerrainError> layer();

  /// Forgets every point (e.g. when localisation is lost, as LocalMap::reset).
  void reset();

  [[nodiscard]] std::size_t pointCount() const { return points_; }
  [[nodiscard]] std::size_t scanCount() const { return scans_.size(); }
  /// Grid the next analyze() uses.
  [[nodiscard]] GridSpec grid() const;
  [[nodiscard]] const TerrainMapperParams& params() const { return params_; }

 private:
  struct Scan {
    std::vector<Vec3f> points;
    Eigen::AlignedBox2f box;
  };
  TerrainMapperParams params_;
  TerrainParams analysis_;  // params_.analysis with a wide-open ground selection
  std::deque<Scan> scans_;
  std::size_t points_{0};
  Vec3 vehicle_{Vec3::Zero()};
  std::vector<Vec3f> scratch_;
  FastTerrainAnalyzer analyzer_;
};

/// The planner's class of a terrain class (same four values).
[[nodiscard]] Traversability toTraversability(TerrainClass terrain_class);

/// The classes of `map` as a TraversabilityLayer on the same grid (same origin, resolution and
/// cells; x = column, y = row), with untraversable cells grown by `inflate_untraversable_m` [m].
/// An empty map gives an empty layer (all Unknown to the planner).
[[nodiscard]] TraversabilityLayer toTraversabilityLayer(const TerrainMap& map,
                                                        double inflate_untraversable_m = 0.0);

}  // namespace burrow::terrain
