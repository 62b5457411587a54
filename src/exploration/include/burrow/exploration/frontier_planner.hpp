#pragma once
/// @file
/// The mission replan: frontier clusters scored by path cost, energy and expected information gain
/// (issue 19; the cost of a path is the hybrid A*'s, thesis §7.4.1, so rolling to a frontier is
/// cheaper than flying to it).
///
/// One replan runs two Dijkstra searches over the known traversable graph of the exploration map
/// (the A*'s nodes and costs with unknown cells blocked): from the vehicle (the cost, rolled and
/// flown metres to every frontier) and from the base (the energy home from every cell, for the
/// vehicle and for each frontier). Then, for each cluster:
///   gain   = unknown volume seen from the goal by `gain_rays` rays up to `gain_range_m` (rays stop
///            at an occupied cell; cells beyond the grid count as unknown), capped at max_gain_m3;
///   energy = rolled m x ground J/m + flown m x air J/m (EnergyRates; setRates() may raise the
///            share flown);
///   score  = gain_weight_per_m3 x gain - cost_weight x path cost - energy_weight_per_kj x energy;
/// a frontier is *affordable* when energy there + ReturnParams budget of the energy home from it
/// fits the energy left. The best affordable frontier with gain >= min_gain_m3 is the goal.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "burrow/core/modes.hpp"
#include "burrow/core/types.hpp"
#include "burrow/exploration/battery.hpp"
#include "burrow/exploration/frontiers.hpp"
#include "burrow/mapping/voxel_grid3.hpp"

namespace burrow::exploration {

/// Costs from one source cell to every reachable known traversable cell (Dijkstra on the A*'s
/// 26-connected graph: entering a node costs step x resolution x its cost per metre; Dial's
/// bucket queue, exact because a bucket is as wide as the cheapest step). The source
/// may be a Blocked cell (the vehicle is there) but must lie in the grid. Not thread safe.
class CostField {
 public:
  /// Computes the field from the cell containing `source_odom` [m].
  /// @return false (and an empty field) if the source is not finite or outside the grid.
  bool compute(const VoxelGrid3& grid, const FrontierIndex& index, const Vec3& source_odom);

  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] bool reached(std::size_t linear) const {
    return valid_ && linear < nodes_.size() && (nodes_[linear].meta >> 7U) == stamp_;
  }
  /// Path cost from the source [ground-cost metres]; +inf if not reached.
  [[nodiscard]] double cost(std::size_t linear) const;
  /// Metres rolled / flown on the cheapest path (each step counts in the mode of the node it
  /// enters); +inf if not reached. Walks the path: O(its length).
  [[nodiscard]] double groundM(std::size_t linear) const;
  [[nodiscard]] double airM(std::size_t linear) const;
  /// Both at once: {rolled, flown} [m].
  [[nodiscard]] std::pair<double, double> lengthsM(std::size_t linear) const;
  /// The cheapest path from `linear` back to the source, as cells (first `linear`, last the
  /// source); empty if not reached.
  [[nodiscard]] std::vector<std::uint32_t> pathToSource(std::size_t linear) const;
  [[nodiscard]] std::size_t settled() const { return settled_; }  ///< nodes settled last compute
  [[nodiscard]] std::uint32_t sourceCell() const { return source_; }

 private:
  // 8 bytes: the field spans the whole grid (millions of cells) and the search touches its
  // traversable part at random, so the footprint is the speed.
  struct Node {
    float cost;
    std::uint32_t meta;  // stamp << 7 | air << 6 | closed << 5 | parent direction (26 = source)
  };
  std::vector<Node> nodes_;
  std::vector<std::vector<std::uint32_t>> buckets_;  // Dial's buckets, reused cyclically
  std::uint32_t stamp_{0};
  std::uint32_t source_{0};
  double resolution_{0.0};
  Index3 dims_{Index3::Zero()};
  bool valid_{false};
  std::size_t settled_{0};
};

/// Parameters of the frontier scoring.
struct FrontierScoreParams {
  double gain_range_m{8.0};          ///< information-gain rays reach this far [m], > 0
  std::size_t gain_rays{64};         ///< rays from each goal (a Fibonacci sphere), >= 1
  double max_gain_m3{200.0};         ///< gain is capped here [m^3], > 0
  double min_gain_m3{0.5};           ///< frontiers with less gain are not goals [m^3], >= 0
  double gain_weight_per_m3{1.0};    ///< score per m^3 of gain, >= 0
  double cost_weight{1.0};           ///< score per unit of path cost (ground-cost metres), >= 0
  double energy_weight_per_kj{1.0};  ///< score per kJ to get there, >= 0
  /// A frontier whose cheapest path flies more than this is not reachable [m], >= 0 (+inf:
  /// every path; a vehicle that cannot fly, e.g. a ground-only run of the simulator, sets a
  /// few voxels, so that a frontier it could only fly to is never its goal).
  double max_air_m{std::numeric_limits<double>::infinity()};

  /// @throws ConfigError naming the bad field and its value.
  void validate() const;
};

/// One scored frontier cluster.
struct ScoredFrontier {
  FrontierCluster cluster;
  /// The goal is reached by the vehicle's cost field, flying at most max_air_m, and not abandoned.
  bool reachable{false};
  double path_cost{0.0};      ///< hybrid A* cost from the vehicle [ground-cost m]
  double ground_m{0.0};       ///< rolled on the way [m]
  double air_m{0.0};          ///< flown on the way [m]
  double energy_j{0.0};       ///< energy to get there [J]
  double energy_home_j{0.0};  ///< energy from there home (+inf without a known way) [J]
  double gain_m3{0.0};        ///< expected information gain [m^3]
  bool affordable{false};     ///< energy_j + return budget from there <= energy left
  double score{0.0};          ///< see the file comment; -inf when unreachable
};

/// Outcome of a replan.
enum class ReplanStatus {
  Ok,                    ///< `best` holds the goal
  VehicleOutsideMap,     ///< the vehicle's position is not finite or outside the map
  NoFrontier,            ///< the map has no frontier cluster at all
  NoReachableFrontier,   ///< frontiers exist but none is reachable through known space
  NoAffordableFrontier,  ///< reachable frontiers exist but none fits the battery (or has gain)
};
std::string_view toString(ReplanStatus status);

/// Result of a replan.
struct ReplanResult {
  ReplanStatus status{ReplanStatus::NoFrontier};
  std::vector<ScoredFrontier> frontiers;  ///< every cluster, best score first
  std::optional<std::size_t> best;        ///< index into frontiers of the goal
  bool home_known{false};          ///< the base is reachable from the vehicle through known space
  double home_cost{0.0};           ///< path cost vehicle -> base (+inf if unknown)
  double home_ground_m{0.0};       ///< rolled on the way home [m]
  double home_air_m{0.0};          ///< flown on the way home [m]
  double energy_home_j{0.0};       ///< energy of the way home [J] (+inf if unknown)
  std::size_t frontier_cells{0};   ///< frontier cells in the index
  std::size_t settled_vehicle{0};  ///< Dijkstra nodes settled from the vehicle
  std::size_t settled_home{0};     ///< Dijkstra nodes settled from the base
};

/// Clusters and scores the frontiers of an index. Keeps its search scratch between calls.
/// Not thread safe.
class FrontierPlanner {
 public:
  /// @throws ConfigError if a parameter set is invalid.
  FrontierPlanner(const ClusterParams& cluster = {}, const FrontierScoreParams& score = {},
                  const ReturnParams& ret = {}, const sim::EnergyParams& energy = {});

  /// One replan: cluster, cost fields from the vehicle and from the base, gain, score.
  /// @param vehicle_odom, base_odom positions [m], odometry frame (the base may lie off the map:
  ///        then the way home is unknown)
  /// @param energy_left_j the battery's remaining energy [J]
  /// @param excluded_by_slot frontier cells left out of the clusters (clusterFrontiers)
  [[nodiscard]] ReplanResult replan(const VoxelGrid3& grid, const FrontierIndex& index,
                                    const Vec3& vehicle_odom, const Vec3& base_odom,
                                    double energy_left_j,
                                    std::span<const std::uint8_t> excluded_by_slot = {});

  /// Unknown volume visible from `from_odom` [m^3] (the gain model above).
  [[nodiscard]] double informationGain(const VoxelGrid3& grid, const Vec3& from_odom);

  /// Marks a goal abandoned: a cluster whose goal lies within `radius_m` of `goal_odom` counts as
  /// not reachable from now on (the mobility layer reached it and the frontier stayed: a cell the
  /// sensor cannot observe, e.g. under a roof grazed by the beams; or it could not get there). [m]
  void abandon(const Vec3& goal_odom, double radius_m);
  [[nodiscard]] std::size_t abandonedCount() const { return abandoned_.size(); }

  /// The field of the last replan from the base (its pathToSource is the way home).
  [[nodiscard]] const CostField& homeField() const { return home_; }
  [[nodiscard]] const CostField& vehicleField() const { return vehicle_; }
  [[nodiscard]] const EnergyRates& rates() const { return rates_; }
  /// Replaces the energy per metre of each mode used from the next replan on (for instance the
  /// rates the vehicle has realised so far, Explorer), and the smallest share of every way (to a
  /// frontier, home) costed as flown, in [0, 1]. Non-finite or negative values are ignored.
  void setRates(const EnergyRates& rates, double min_air_share = 0.0);
  [[nodiscard]] double minAirShare() const { return min_air_share_; }
  [[nodiscard]] const ReturnParams& returnParams() const { return return_; }

 private:
  [[nodiscard]] double wayJ(double ground_m, double air_m) const;

  ClusterParams cluster_;
  FrontierScoreParams score_;
  ReturnParams return_;
  EnergyRates rates_;
  double min_air_share_{0.0};
  std::vector<Vec3> rays_;
  std::vector<std::uint32_t> seen_;
  std::uint32_t seen_stamp_{0};
  CostField vehicle_;
  CostField home_;
  std::vector<std::pair<Vec3, double>> abandoned_;  // goal, radius [m]
};

}  // namespace burrow::exploration
