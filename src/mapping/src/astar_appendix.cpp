// The thesis's appendix algorithm, kept literal on purpose (O(N^2)): the test oracle and the
// benchmark reference for AStarPlanner. Do not optimise it.
#include <cstdlib>

#include "astar_common.hpp"
#include "burrow/mapping/astar.hpp"

namespace burrow {

namespace {

PathResult appendix(const VoxelGrid3& grid, const TraversabilityLayer* terrain, const Vec3& start,
                    const Vec3& goal, const AStarParams& params) {
  params.validate();
  PathResult result;
  const detail::Classifier classifier(grid, params, terrain);
  detail::Endpoints ends;
  if (const auto status = detail::prepare(grid, classifier, start, goal, ends)) {
    result.status = *status;
    return result;
  }

  const std::size_t n = grid.size();
  const auto occupancy = grid.cells();
  std::vector<Index3> cell(n);
  std::vector<std::uint8_t> node_class(n);  // detail::Kind: the class, refined by the terrain
  std::vector<double> cost_to_go(n);
  for (std::size_t i = 0; i < n; ++i) {
    cell[i] = grid.unlinear(i);
    node_class[i] = classifier.kind(cell[i]);
    cost_to_go[i] =
        detail::octileDistance(cell[i], ends.goal) * grid.resolution() * params.ground_cost;
  }
  const std::size_t start_index = grid.linear(ends.start);
  const std::size_t goal_index = grid.linear(ends.goal);
  node_class[start_index] = ends.start_mode == MobilityMode::Ground ? detail::kGround : detail::kAir;

  // "Set all the cost to reach values to infinity except the starting node's, to 0;
  //  set all predecessor nodes to NaN."
  std::vector<double> cost_to_reach(n, detail::kInf);
  std::vector<std::int64_t> predecessor(n, -1);
  std::vector<bool> checked(n, false);
  cost_to_reach[start_index] = 0.0;

  while (!checked[goal_index]) {
    // "For each unchecked node ... find the node with the minimum cost."
    std::int64_t current = -1;
    double best = detail::kInf;
    for (std::size_t i = 0; i < n; ++i) {
      if (!checked[i] && cost_to_reach[i] + cost_to_go[i] < best) {
        best = cost_to_reach[i] + cost_to_go[i];
        current = static_cast<std::int64_t>(i);
      }
    }
    if (current < 0) {
      result.status = PathStatus::NoPath;
      return result;
    }
    const auto cur = static_cast<std::size_t>(current);
    checked[cur] = true;
    ++result.expansions;
    if (cur == goal_index) {
      break;
    }
    if (params.max_expansions != 0 && result.expansions >= params.max_expansions) {
      result.status = PathStatus::ExpansionLimit;
      return result;
    }
    // "For each node NodeI: if there is a path from the current node to NodeI ..."
    for (std::size_t i = 0; i < n; ++i) {
      const Index3 d = cell[i] - cell[cur];
      const int dx = std::abs(d.x());
      const int dy = std::abs(d.y());
      const int dz = std::abs(d.z());
      if (i == cur || dx > 1 || dy > 1 || dz > 1 || node_class[i] == detail::kBlocked) {
        continue;
      }
      const double step = std::sqrt(static_cast<double>(dx + dy + dz)) * grid.resolution();
      const double through =
          cost_to_reach[cur] + step * detail::kindCostPerMetre(
                                       params, occupancy[i] == Occupancy::Unknown, node_class[i]);
      if (through < cost_to_reach[i]) {
        cost_to_reach[i] = through;
        predecessor[i] = current;
      }
    }
  }

  result.status = PathStatus::Found;
  result.cost = cost_to_reach[goal_index];
  detail::buildPath(
      grid, ends, [&](std::int64_t i) { return predecessor[static_cast<std::size_t>(i)]; },
      [&](std::int64_t i) { return detail::classOf(node_class[static_cast<std::size_t>(i)]); },
      result.path);
  return result;
}

}  // namespace

PathResult planPathAppendix(const VoxelGrid3& grid, const Vec3& start, const Vec3& goal,
                            const AStarParams& params) {
  return appendix(grid, nullptr, start, goal, params);
}

PathResult planPathAppendix(const VoxelGrid3& grid, const TraversabilityLayer& terrain,
                            const Vec3& start, const Vec3& goal, const AStarParams& params) {
  return appendix(grid, &terrain, start, goal, params);
}

}  // namespace burrow
