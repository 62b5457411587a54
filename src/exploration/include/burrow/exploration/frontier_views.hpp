#pragma once
/// @file
/// Frontier cells the sensor cannot resolve (issue 19): a frontier cell whose unknown horizontal
/// neighbour was inside the sensor's view from several of the poses the vehicle actually took
/// (within range, within the vertical field of view, with a line of sight through observed free
/// space) and is still unknown is no frontier for this vehicle. Going there again does not make
/// it known: it is the rock behind a roof or a floor crossed by grazing beams, the gap between two
/// rings of the LIDAR at a wall's foot, a cell seen only edge on. Without this, a run that has
/// seen every reachable frontier keeps visiting such cells (and abandoning them one by one)
/// instead of returning home.
///
/// The test uses only poses the vehicle reached in its own mode, so a cell only a flying vehicle
/// could see from nearby stays a frontier for a flying run and is dropped for a ground run once
/// the ground poses had it in view (the ground run could not get there anyway, FrontierScoreParams
/// ::max_air_m). Cells never in view are kept: a frontier at the end of the beams or around a
/// corner is a way on.

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <unordered_map>
#include <vector>

#include "burrow/core/types.hpp"
#include "burrow/exploration/frontiers.hpp"
#include "burrow/mapping/voxel_grid3.hpp"

namespace burrow::exploration {

/// Parameters of the view count.
struct FrontierViewParams {
  bool enabled{true};  ///< false: every frontier cell counts (no view is recorded)
  /// An unknown neighbour farther than this from the sensor is not in view [m], > min_range_m.
  /// Well inside the exploration map's beam range: a VLP-16's rings are 2 deg apart, 0.28 m at
  /// 8 m, so nearer than this a 0.4 m cell in view lies between two rings at most partly.
  double range_m{8.0};
  double min_range_m{0.5};  ///< nearer is not in view (the LIDAR's minimum range) [m], >= 0
  /// Half the vertical field of view about the sensor's x-y plane [rad], in (0, pi/2]
  /// (VLP-16: 15 deg).
  double half_fov_rad{15.0 * std::numbers::pi / 180.0};
  /// A view counts only from a sensor origin at least this far from the one of the cell's last
  /// counted view [m], > 0: a vehicle standing still sees the same beams again.
  double view_spacing_m{1.0};
  /// A frontier cell in view this many times (distinct origins) and still a frontier cell is
  /// left out of the clusters, >= 1.
  int views_to_exclude{4};

  /// @throws ConfigError naming the bad field and its value.
  void validate() const;
};

/// Counts, per frontier cell, the scans that had one of its unknown horizontal neighbours in view.
/// Cells are keyed by their position (the grid's cell lattice), so the counts survive the growth of
/// the exploration map's mirror. Not thread safe.
class FrontierViews {
 public:
  /// @throws ConfigError if `params` is invalid.
  explicit FrontierViews(const FrontierViewParams& params = {});

  /// Records one scan's views: for every frontier cell of `index` with an unknown horizontal face
  /// neighbour (off the grid counts as unknown) whose centre lies within [min_range_m, range_m] of
  /// `origin_odom`, within half_fov_rad of the sensor's x-y plane (`R_odom_sensor`: the sensor's
  /// axes in the odometry frame) and whose line of sight from the origin crosses only Free cells
  /// (the last 1.5 cells before it are not checked: a grazing ray enters the roof's layer there).
  /// Call after the scan went into the grid and the index. Non-finite input records nothing.
  /// @return the number of cells whose count went up
  std::size_t observe(const VoxelGrid3& grid, const FrontierIndex& index, const Vec3& origin_odom,
                      const Mat3& R_odom_sensor);

  /// Views counted for the cell at linear index `linear` of `grid` (0 if none).
  [[nodiscard]] int views(const VoxelGrid3& grid, std::size_t linear) const;
  /// One entry per slot of index.frontierCells(): 1 where the cell was in view views_to_exclude
  /// times (for clusterFrontiers); empty when disabled or nothing is excluded.
  [[nodiscard]] std::vector<std::uint8_t> excludedSlots(const VoxelGrid3& grid,
                                                        const FrontierIndex& index) const;
  [[nodiscard]] const FrontierViewParams& params() const { return params_; }

 private:
  struct View {
    int count{0};
    Vec3f last_origin{Vec3f::Zero()};
  };
  [[nodiscard]] static std::uint64_t key(const VoxelGrid3& grid, const Index3& cell);
  [[nodiscard]] bool inView(const VoxelGrid3& grid, const Vec3& target, const Vec3& origin,
                            const Mat3& R_sensor_odom) const;

  FrontierViewParams params_;
  std::unordered_map<std::uint64_t, View> views_;
};

}  // namespace burrow::exploration
