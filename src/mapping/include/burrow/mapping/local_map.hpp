#pragma once
/// @file
/// Local mapper (thesis §3.3.3, §7.3.3 "Limited Field of View in the Elevation Angle"): an
/// OctoMap occupancy octree of the scans transformed into the odometry frame, kept within a
/// radius of the vehicle and reset when localisation is lost.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "burrow/core/point_cloud.hpp"
#include "burrow/core/state.hpp"
#include "burrow/core/types.hpp"
#include "burrow/mapping/voxel_grid3.hpp"

namespace burrow {

/// Parameters of LocalMap. Probabilities are OctoMap's sensor model.
struct LocalMapParams {
  double resolution_m{0.2};  ///< voxel edge [m], > 0
  double max_range_m{20.0};  ///< beams are integrated up to this range [m]; longer ones only clear
  double min_range_m{0.3};   ///< returns closer to the sensor are the vehicle itself: dropped [m]
  double radius_m{15.0};     ///< the map is kept within this radius of the vehicle [m]
  double crop_interval_m{1.0};      ///< the octree is cropped when the vehicle moved this far [m]
  double prob_hit{0.7};             ///< P(occupied | return in voxel), in (0.5, 1)
  double prob_miss{0.4};            ///< P(occupied | beam through voxel), in (0, 0.5)
  double clamp_min{0.12};           ///< lower clamping probability
  double clamp_max{0.97};           ///< upper clamping probability
  double occupancy_threshold{0.5};  ///< a known voxel above this probability is Occupied
  bool discretize{true};            ///< merge returns in the same voxel before ray casting (faster)
  double max_state_gap_s{0.5};      ///< onState: a longer gap between states is a dropout [s]
  double max_jump_m{0.5};  ///< onState: a larger deviation from constant velocity is a jump [m]

  /// @throws ConfigError naming the bad field and its value.
  void validate() const;
};

/// What insertScan did with a scan.
struct InsertStats {
  std::size_t inserted{0};    ///< returns passed to the octree (beyond-range ones only clear)
  std::size_t non_finite{0};  ///< NaN / infinite returns dropped
  std::size_t too_close{0};   ///< returns within min_range_m dropped
};

/// Occupancy octree around the vehicle (OctoMap, hidden behind a pimpl).
///
/// The map frame is the odometry frame. Voxel boundaries lie at multiples of the resolution, so
/// exported grids line up with the octree. Queries farther than radius_m from the last sensor
/// origin return Unknown even before the octree is cropped.
/// Not thread safe: one thread updates and queries (const queries may run concurrently with each
/// other but not with an update).
class LocalMap {
 public:
  /// @throws ConfigError if `params` is invalid.
  explicit LocalMap(const LocalMapParams& params = {});
  ~LocalMap();
  LocalMap(LocalMap&&) noexcept;
  LocalMap& operator=(LocalMap&&) noexcept;
  LocalMap(const LocalMap&) = delete;
  LocalMap& operator=(const LocalMap&) = delete;

  /// Integrates one scan: free space along every beam, occupied voxels at the returns. The sensor
  /// origin becomes the map centre; the octree is cropped to radius_m when it moved far enough.
  /// @param points_odom returns in the odometry frame [m]; non-finite ones are skipped
  /// @param sensor_origin_odom sensor position in the odometry frame [m]; if not finite the scan is
  ///        dropped whole (counted as non_finite)
  InsertStats insertScan(std::span<const Vec3f> points_odom, const Vec3& sensor_origin_odom);

  /// Same for a cloud. @throws std::invalid_argument unless `cloud_odom.frame` is Frame::Odometry.
  InsertStats insertScan(const PointCloud& cloud_odom, const Vec3& sensor_origin_odom);

  /// Deletes octree leaves lying wholly outside the ball (center, radius) [m], odometry frame.
  void crop(const Vec3& center_odom, double radius_m);

  /// Forgets everything (localisation lost). Increments resetCount().
  void reset();

  /// Convenience for an estimator that reports loss and counts its resets: resets the map when
  /// `lost` is true or `reset_count` differs from the last value seen.
  /// @return true if the map was reset.
  bool onLocalisation(bool lost, std::uint64_t reset_count);

  /// Watches the odometry for dropouts (a gap longer than max_state_gap_s, a non-finite state, or a
  /// stamp going back) and jumps (the position deviates from the constant-velocity prediction by
  /// more than max_jump_m), and resets the map on either.
  /// @return true if the map was reset.
  bool onState(const State& state);

  /// Occupancy of the voxel containing `p_odom` [m].
  [[nodiscard]] Occupancy occupancy(const Vec3& p_odom) const;

  /// Dense copy of the map around `center_odom`: `dims` voxels, aligned with the octree, with the
  /// cell containing `center_odom` at dims / 2. Voxels beyond the radius are Unknown.
  /// @throws ConfigError if a dimension is not positive.
  void exportGrid(const Vec3& center_odom, const Index3& dims, VoxelGrid3& out) const;
  [[nodiscard]] VoxelGrid3 exportGrid(const Vec3& center_odom, const Index3& dims) const;

  /// Centre of the map (last sensor origin) [m]; nullopt before the first scan or after a reset.
  [[nodiscard]] std::optional<Vec3> center() const;
  [[nodiscard]] std::size_t numLeafNodes() const;
  [[nodiscard]] bool empty() const;
  [[nodiscard]] std::uint64_t resetCount() const;
  [[nodiscard]] const LocalMapParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace burrow
