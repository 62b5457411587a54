#pragma once
/// @file
/// Mid-level planner: hybrid ground/air A* over the local map's voxels (thesis §3.3.4, §7.3.3
/// "Mid-level Planning", §7.4.1 "Hybrid Planning", appendix "A* Path Planning Algorithm").
///
/// Every cell of a VoxelGrid3 is a node, 26-connected. A node is
/// - Blocked: occupied, within the collision cylinder of an occupied cell (clearance), or unknown
///   under UnknownPolicy::Occupied;
/// - Ground: not blocked and resting on a supporting surface: an occupied cell straight below
///   whose top is within the wheel height of the node centre;
/// - Air: any other traversable node.
/// Entering a node costs step length [m] x ground_cost x (air_cost_factor for air nodes)
/// x (unknown_cost_factor for unknown nodes under UnknownPolicy::Penalised); steps are 1, sqrt(2)
/// or sqrt(3) cells. The heuristic is the obstacle-free 26-connected distance to the goal cell
/// times ground_cost, which is admissible and consistent because every factor is >= 1.
///
/// Optionally a TraversabilityLayer (x-y grid in the frame of the voxel grid) gives the terrain
/// under each ground node (issue 5 "Planner use"): Easy costs as before, Difficult costs
/// difficult_cost_factor times more, Untraversable is closed to rolling (the node is an Air node:
/// the path flies there), Unknown (or outside the layer) follows unknown_terrain_policy. Without a
/// layer the planner is exactly the one above.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "burrow/core/modes.hpp"
#include "burrow/core/types.hpp"
#include "burrow/mapping/traversability_layer.hpp"
#include "burrow/mapping/voxel_grid3.hpp"

namespace burrow {

/// How unknown voxels are treated by the planner.
enum class UnknownPolicy {
  Free,       ///< traversable at the normal cost (optimistic exploration)
  Occupied,   ///< not traversable (they do not inflate their neighbours)
  Penalised,  ///< traversable at unknown_cost_factor times the normal cost
};

/// Classification of a voxel for planning.
enum class NodeClass : std::uint8_t { Blocked, Ground, Air };

/// Outcome of a planning request.
enum class PathStatus {
  Found,            ///< path holds an optimal path from the start cell to the goal cell
  NoPath,           ///< the goal cannot be reached from the start
  StartOutsideMap,  ///< start not finite or outside the grid
  GoalOutsideMap,   ///< goal not finite or outside the grid (clamp it into the map first)
  StartBlocked,     ///< the start cell is occupied
  GoalBlocked,      ///< the goal cell is blocked (occupied, inflated or excluded unknown)
  ExpansionLimit,   ///< max_expansions reached before the goal
};

std::string_view toString(UnknownPolicy policy);
std::string_view toString(NodeClass node_class);
std::string_view toString(PathStatus status);
std::optional<UnknownPolicy> parseUnknownPolicy(std::string_view text);

/// Parameters of the mid-level planner. Defaults follow thesis §7.4.1 (air nodes cost 5x).
struct AStarParams {
  double ground_cost{1.0};      ///< cost per metre of a ground node, > 0
  double air_cost_factor{5.0};  ///< air node cost / ground node cost, >= 1
  double wheel_height_m{0.2};   ///< largest height of a node centre above its support [m], >= 0
  double clearance_m{0.2};      ///< radius of the collision cylinder around a node centre [m], >= 0
  double body_height_m{0.2};  ///< height of the collision cylinder above the node centre [m], >= 0
  UnknownPolicy unknown_policy{UnknownPolicy::Penalised};
  double unknown_cost_factor{2.0};  ///< cost multiplier of unknown nodes under Penalised, >= 1
  /// True: an unknown cell resting on a support is a ground node like a free one. False: only
  /// cells observed free are ground nodes; unknown ones are air nodes (nobody rolls through space
  /// never seen: the unobserved interior of a wall, above its occupied face, is no road).
  bool unknown_ground{true};
  std::size_t max_expansions{0};    ///< expansions before ExpansionLimit; 0 = unlimited

  /// @name Terrain (only with a TraversabilityLayer)
  ///@{
  /// Cost multiplier of a ground node over Difficult terrain, >= 1.
  double difficult_cost_factor{3.0};
  /// Ground nodes over Unknown terrain (no data, or outside the layer): Free = as Easy, Occupied =
  /// closed to rolling (Air, like Untraversable), Penalised = x unknown_terrain_cost_factor.
  UnknownPolicy unknown_terrain_policy{UnknownPolicy::Free};
  double unknown_terrain_cost_factor{1.5};  ///< >= 1, under unknown_terrain_policy = Penalised
  ///@}

  /// @throws ConfigError naming the bad field and its value.
  void validate() const;
};

/// One node of a path.
struct PathNode {
  Vec3 position{Vec3::Zero()};              ///< cell centre, in the frame of the grid [m]
  MobilityMode mode{MobilityMode::Ground};  ///< Ground for ground nodes, Aerial for air nodes
  Index3 cell{Index3::Zero()};              ///< index in the grid
};

/// Result of planPath / planPathAppendix / AStarPlanner::plan.
struct PathResult {
  PathStatus status{PathStatus::NoPath};
  std::vector<PathNode> path;  ///< start cell first, goal cell last; empty unless Found
  double cost{0.0};            ///< cost of the path (units of ground_cost x metres); 0 unless Found
  std::size_t expansions{0};   ///< nodes taken off the open list

  [[nodiscard]] bool found() const { return status == PathStatus::Found; }
};

/// Classification of `cell` (Blocked outside the grid).
/// @throws nothing; `params` is assumed valid.
[[nodiscard]] NodeClass classifyNode(const VoxelGrid3& grid, const AStarParams& params,
                                     const Index3& cell);
/// As above, with the terrain layer: a node that rests on a support over Untraversable terrain
/// (or Unknown terrain under unknown_terrain_policy = Occupied) is Air.
[[nodiscard]] NodeClass classifyNode(const VoxelGrid3& grid, const TraversabilityLayer& terrain,
                                     const AStarParams& params, const Index3& cell);

/// Cost per metre of entering a traversable node with occupancy `occupancy` and class
/// `node_class`; for a Ground node, `terrain` is the class of the layer cell below it (Easy when
/// there is no layer). A Ground node over Untraversable terrain costs +infinity (it cannot exist).
[[nodiscard]] double nodeCostPerMetre(const AStarParams& params, Occupancy occupancy,
                                      NodeClass node_class,
                                      Traversability terrain = Traversability::Easy);

/// A* with a 4-ary heap (lazy deletion of stale entries) and nodes classified the first time they
/// are reached. Keeps its scratch memory (8 bytes per cell) between calls, so planning at the
/// sensor rate on a fixed-size grid does not allocate after the first call. The search
/// accumulates costs in float; PathResult::cost is re-summed in double along the returned path, so
/// it equals the optimum up to float rounding (~1e-6 relative) and may break near-ties differently
/// from planPathAppendix. Grids must have fewer than 2^32 cells.
/// Not thread safe: use one planner per thread.
class AStarPlanner {
 public:
  /// @throws ConfigError if `params` is invalid.
  explicit AStarPlanner(const AStarParams& params = {});

  /// Plans from the cell containing `start` to the cell containing `goal` (grid frame, [m]).
  /// The start may lie in an inflated or unknown cell (the vehicle is there) but not in an
  /// occupied one; the goal must be traversable.
  [[nodiscard]] PathResult plan(const VoxelGrid3& grid, const Vec3& start, const Vec3& goal);

  /// As above, with ground-node costs from `terrain` (same frame as `grid`, any resolution and
  /// extent; each voxel column takes the layer cell containing its centre). Costs one lookup per
  /// voxel column of the grid per call on top of the search.
  [[nodiscard]] PathResult plan(const VoxelGrid3& grid, const TraversabilityLayer& terrain,
                                const Vec3& start, const Vec3& goal);

  [[nodiscard]] const AStarParams& params() const { return params_; }

 private:
  PathResult search(const VoxelGrid3& grid, const TraversabilityLayer* terrain, const Vec3& start,
                    const Vec3& goal);

  // 8 bytes each: the search touches millions of them.
  struct Cell {
    float g;             // cost to reach (the reported cost is re-summed in double)
    std::uint32_t meta;  // stamp << 9 | parent direction << 4 | closed << 3 | node kind
  };
  struct HeapEntry {
    std::uint64_t key;  // bits of f = g + h (>= 0, so they order as integers), then ~bits of g
    std::uint32_t index;
  };
  AStarParams params_;
  std::vector<Cell> cells_;
  std::vector<HeapEntry> heap_;
  std::uint32_t stamp_{0};
};

/// One-shot AStarPlanner::plan. Thread safe.
/// @throws ConfigError if `params` is invalid.
[[nodiscard]] PathResult planPath(const VoxelGrid3& grid, const Vec3& start, const Vec3& goal,
                                  const AStarParams& params = {});
/// One-shot AStarPlanner::plan with a terrain layer. Thread safe.
[[nodiscard]] PathResult planPath(const VoxelGrid3& grid, const TraversabilityLayer& terrain,
                                  const Vec3& start, const Vec3& goal,
                                  const AStarParams& params = {});

/// The thesis's Algorithm (appendix "A* Path Planning Algorithm") as written: every iteration
/// scans all unchecked nodes for the least cost-to-reach + cost-to-go, then every node for a
/// path from the current one. O(N^2) in the number of voxels: an oracle for tests and the
/// reference of the benchmark, not for use on the vehicle. Same nodes, costs, statuses and
/// heuristic as planPath, so its cost is equal (its path may differ between equal-cost ties).
/// @throws ConfigError if `params` is invalid.
[[nodiscard]] PathResult planPathAppendix(const VoxelGrid3& grid, const Vec3& start,
                                          const Vec3& goal, const AStarParams& params = {});
/// The appendix algorithm on the graph with a terrain layer (the oracle of plan(grid, terrain, ...)).
[[nodiscard]] PathResult planPathAppendix(const VoxelGrid3& grid,
                                          const TraversabilityLayer& terrain, const Vec3& start,
                                          const Vec3& goal, const AStarParams& params = {});

/// The point `lookahead_m` along a found path from its first node (thesis §3.3.4: the waypoint
/// 1 m away sent to the local planner), interpolated between cell centres, with the mode of the
/// node being entered there. A path shorter than the lookahead yields its last node.
/// @return nullopt unless `result` is Found with a non-empty path.
[[nodiscard]] std::optional<PathNode> nextWaypoint(const PathResult& result,
                                                   double lookahead_m = 1.0);

}  // namespace burrow
