#pragma once
/// @file
/// Frontiers of the exploration map (thesis §3.4.1 "Transition to a frontier"; Yamauchi 1997,
/// "A frontier-based approach for autonomous exploration"): observed free cells the vehicle can
/// occupy, beside a cell never observed.
///
/// Definitions (docs/mission.md), on a VoxelGrid3 in the odometry frame:
/// - a cell's node class is the hybrid A*'s classifyNode() with UnknownPolicy::Occupied (only
///   observed free space is traversable, so every frontier is reachable through known space);
///   with `unknown_support` (default) a free Air cell right above an Unknown cell with no Free
///   cell beside it (rock, not the edge of the observed volume) is Ground: the LIDAR's grazing
///   beams cross the voxel layer of a floor lying on a voxel boundary without ever hitting it, so
///   the floor beyond a few metres reads free above never-observed rock, and the A*'s rule (an
///   occupied cell below) would make it air;
/// - a **frontier cell** is Free, not Blocked, and has at least one of its 4 horizontal face
///   neighbours Unknown (a neighbour outside the grid is Unknown); with `vertical_faces` the face
///   neighbours above and below count too. Horizontal only is the default: the free cells of a
///   floor (or roof) lying on a voxel boundary, crossed by grazing beams and never hit, have the
///   never-observed rock below (above) them, which is no way on; a tunnel or a shaft still ends
///   in cells with unknown beside them where the beams stop;
/// - a **ground frontier cell** is a frontier cell whose class is Ground (the rolling layer); the
///   other frontier cells are only reachable flying (3-D frontiers).
///
/// FrontierIndex keeps the node classes and the frontier cells of a grid up to date from the list
/// of cells a scan changed, so a replan does not rescan the map.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "burrow/core/modes.hpp"
#include "burrow/core/types.hpp"
#include "burrow/mapping/astar.hpp"
#include "burrow/mapping/voxel_grid3.hpp"

namespace burrow::exploration {

/// Frontier flags of one cell.
enum FrontierFlag : std::uint8_t {
  kNotFrontier = 0,
  kFrontier = 1,        ///< a frontier cell (3-D)
  kGroundFrontier = 2,  ///< a frontier cell of class Ground (always together with kFrontier)
};

/// Variants of the definitions above.
struct FrontierOptions {
  bool vertical_faces{false};  ///< unknown cells above and below also make a frontier
  bool unknown_support{true};  ///< a free cell right above unknown rock is a Ground node
};

/// The graph parameters the frontier index and the scorer use: `params` with unknown cells
/// Blocked (UnknownPolicy::Occupied). @throws ConfigError if `params` is invalid.
[[nodiscard]] AStarParams knownSpaceParams(const AStarParams& params);

/// Frontier flags of `cell` by the definition above, computed from scratch (the reference the
/// incremental index is tested against). `params` must already be knownSpaceParams().
[[nodiscard]] std::uint8_t frontierFlags(const VoxelGrid3& grid, const AStarParams& params,
                                         const Index3& cell, const FrontierOptions& options = {});
/// The node class of `cell` by the definition above (classifyNode + unknown_support).
[[nodiscard]] NodeClass frontierNodeClass(const VoxelGrid3& grid, const AStarParams& params,
                                          const Index3& cell, const FrontierOptions& options = {});

/// Incremental node classes and frontier cells of one VoxelGrid3.
/// Not thread safe.
class FrontierIndex {
 public:
  /// @param params graph parameters (clearance, body and wheel height, ground cost, air factor);
  ///        the unknown policy is forced to Occupied. @throws ConfigError if invalid.
  /// @param options variants of the definitions (see the file).
  explicit FrontierIndex(const AStarParams& params = {}, const FrontierOptions& options = {});

  /// Classifies every cell of `grid` and finds every frontier cell: O(cells).
  void rebuild(const VoxelGrid3& grid);

  /// Brings the index up to date after the occupancy of the in-grid cells `changed` (linear
  /// indices of `grid`) changed. The grid's geometry must be the one of the last rebuild().
  /// O(changed x neighbourhood). @throws std::invalid_argument if the geometry differs.
  void update(const VoxelGrid3& grid, std::span<const std::uint32_t> changed);

  /// Linear indices of the current frontier cells (unordered).
  [[nodiscard]] std::span<const std::uint32_t> frontierCells() const { return frontier_; }
  /// Node class of an in-grid cell (the cache).
  [[nodiscard]] NodeClass nodeClass(std::size_t linear) const {
    return static_cast<NodeClass>(cells_[linear] & 3U);
  }
  /// Frontier flags of an in-grid cell (the cache).
  [[nodiscard]] std::uint8_t flags(std::size_t linear) const {
    return static_cast<std::uint8_t>(cells_[linear] >> 2U);
  }
  [[nodiscard]] const AStarParams& params() const { return params_; }
  [[nodiscard]] const FrontierOptions& options() const { return options_; }
  /// Position of an in-grid cell in frontierCells(), or -1 if it is no frontier cell.
  [[nodiscard]] std::int32_t frontierSlot(std::size_t linear) const { return slot_[linear]; }
  /// Number of frontier cells of class Ground.
  [[nodiscard]] std::size_t groundFrontierCount() const;

 private:
  void setFlags(std::uint32_t linear, std::uint8_t flags);

  AStarParams params_;
  FrontierOptions options_;
  Index3 dims_{Index3::Zero()};
  Vec3 origin_{Vec3::Zero()};
  double resolution_{0.0};
  std::vector<std::uint8_t> cells_;  // class (2 bits) | flags << 2
  std::vector<std::uint32_t> frontier_;
  std::vector<std::int32_t> slot_;  // position in frontier_, -1 if none
  std::vector<std::uint32_t> mark_;
  std::uint32_t stamp_{0};
  int radius_{0};
  int up_{0};
  int support_{1};
};

/// Parameters of frontier clustering.
struct ClusterParams {
  /// Clusters are connected components (26-connectivity) of frontier cells that also lie in the
  /// same cube of this edge [m] (a fixed lattice from the grid frame's origin), so a long
  /// frontier splits into goals at most about this far apart. > 0.
  double max_cluster_extent_m{4.0};
  std::size_t min_cluster_cells{3};  ///< smaller components are noise and are dropped, >= 1

  /// @throws ConfigError naming the bad field and its value.
  void validate() const;
};

/// One cluster of frontier cells.
struct FrontierCluster {
  std::vector<std::uint32_t> cells;  ///< linear indices of its frontier cells
  Vec3 centroid_odom{Vec3::Zero()};  ///< mean of the cell centres [m], odometry frame
  /// The representative goal: the cluster's cell nearest the centroid among its ground frontier
  /// cells if it has any (a rolling goal), else among all its cells (a flying goal) [m].
  Vec3 goal_odom{Vec3::Zero()};
  std::uint32_t goal_cell{0};                    ///< linear index of the goal cell
  MobilityMode goal_mode{MobilityMode::Ground};  ///< Ground iff the goal cell is a Ground node
  std::size_t ground_cells{0};  ///< how many of its cells are ground frontier cells
};

/// Clusters the index's frontier cells. Deterministic: clusters are ordered by their smallest
/// linear index and every cluster's cells are sorted. @throws ConfigError if `params` is invalid.
/// @param excluded_by_slot empty, or one entry per frontierCells() slot: a non-zero entry leaves
///        that cell out as if it were no frontier cell (FrontierViews::excludedSlots: cells the
///        sensor cannot resolve)
[[nodiscard]] std::vector<FrontierCluster> clusterFrontiers(
    const VoxelGrid3& grid, const FrontierIndex& index, const ClusterParams& params = {},
    std::span<const std::uint8_t> excluded_by_slot = {});

}  // namespace burrow::exploration
