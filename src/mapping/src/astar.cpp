#include "burrow/mapping/astar.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "astar_common.hpp"
#include "burrow/core/error.hpp"

namespace burrow {

namespace {

constexpr std::uint32_t kClassMask = 0x7U;  // a detail::Kind
constexpr std::uint32_t kUnclassified = 0x7U;
constexpr std::uint32_t kClosed = 0x8U;
constexpr std::uint32_t kDirShift = 4;
constexpr std::uint32_t kDirMask = 0x1FU << kDirShift;
constexpr std::uint32_t kStampShift = 9;
constexpr std::uint32_t kMaxStamp = 1U << 23;
constexpr float kInfF = std::numeric_limits<float>::infinity();

// Heap key: least f first; among equal f the deeper node (larger g), which cuts the expansions
// on the many ties of a grid. Non-negative floats order like their bit patterns, so the key is
// one integer and the heap compares without unpredictable floating-point branches.
std::uint64_t heapKey(float f, float g) {
  return static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(f)) << 32 |
         static_cast<std::uint64_t>(~std::bit_cast<std::uint32_t>(g));
}

// 4-ary min-heap on a vector: half the depth of a binary heap, with branch-free child selection.
template <typename Entry>
void heapPush(std::vector<Entry>& heap, const Entry& entry) {
  std::size_t i = heap.size();
  heap.push_back(entry);
  while (i > 0) {
    const std::size_t parent = (i - 1) / 4;
    if (entry.key >= heap[parent].key) {
      break;
    }
    heap[i] = heap[parent];
    i = parent;
  }
  heap[i] = entry;
}

template <typename Entry>
Entry heapPop(std::vector<Entry>& heap) {
  const Entry top = heap.front();
  const Entry last = heap.back();
  heap.pop_back();
  const std::size_t n = heap.size();
  if (n == 0) {
    return top;
  }
  std::size_t i = 0;
  for (;;) {
    const std::size_t first = 4 * i + 1;
    if (first >= n) {
      break;
    }
    std::size_t best = first;
    std::uint64_t best_key = heap[first].key;
    const std::size_t end = std::min(first + 4, n);
    for (std::size_t c = first + 1; c < end; ++c) {
      const std::uint64_t k = heap[c].key;
      const bool less = k < best_key;
      best = less ? c : best;
      best_key = less ? k : best_key;
    }
    if (best_key >= last.key) {
      break;
    }
    heap[i] = heap[best];
    i = best;
  }
  heap[i] = last;
  return top;
}

void requireAtLeast(double value, double bound, const char* name) {
  if (!(value >= bound) || !std::isfinite(value)) {
    throw ConfigError(std::string("AStarParams.") + name + " must be finite and >= " +
                      std::to_string(bound) + ", got " + std::to_string(value));
  }
}

}  // namespace

std::string_view toString(UnknownPolicy policy) {
  switch (policy) {
    case UnknownPolicy::Free:
      return "free";
    case UnknownPolicy::Occupied:
      return "occupied";
    case UnknownPolicy::Penalised:
      return "penalised";
  }
  return "invalid";
}

std::string_view toString(NodeClass node_class) {
  switch (node_class) {
    case NodeClass::Blocked:
      return "blocked";
    case NodeClass::Ground:
      return "ground";
    case NodeClass::Air:
      return "air";
  }
  return "invalid";
}

std::string_view toString(PathStatus status) {
  switch (status) {
    case PathStatus::Found:
      return "found";
    case PathStatus::NoPath:
      return "no_path";
    case PathStatus::StartOutsideMap:
      return "start_outside_map";
    case PathStatus::GoalOutsideMap:
      return "goal_outside_map";
    case PathStatus::StartBlocked:
      return "start_blocked";
    case PathStatus::GoalBlocked:
      return "goal_blocked";
    case PathStatus::ExpansionLimit:
      return "expansion_limit";
  }
  return "invalid";
}

std::optional<UnknownPolicy> parseUnknownPolicy(std::string_view text) {
  for (auto p : {UnknownPolicy::Free, UnknownPolicy::Occupied, UnknownPolicy::Penalised}) {
    if (toString(p) == text) {
      return p;
    }
  }
  return std::nullopt;
}

void AStarParams::validate() const {
  if (!(ground_cost > 0.0) || !std::isfinite(ground_cost)) {
    throw ConfigError("AStarParams.ground_cost must be finite and > 0, got " +
                      std::to_string(ground_cost));
  }
  requireAtLeast(air_cost_factor, 1.0, "air_cost_factor");
  requireAtLeast(wheel_height_m, 0.0, "wheel_height_m");
  requireAtLeast(clearance_m, 0.0, "clearance_m");
  requireAtLeast(body_height_m, 0.0, "body_height_m");
  requireAtLeast(unknown_cost_factor, 1.0, "unknown_cost_factor");
  requireAtLeast(difficult_cost_factor, 1.0, "difficult_cost_factor");
  requireAtLeast(unknown_terrain_cost_factor, 1.0, "unknown_terrain_cost_factor");
}

NodeClass classifyNode(const VoxelGrid3& grid, const AStarParams& params, const Index3& cell) {
  return detail::Classifier(grid, params).classify(cell);
}

NodeClass classifyNode(const VoxelGrid3& grid, const TraversabilityLayer& terrain,
                       const AStarParams& params, const Index3& cell) {
  return detail::Classifier(grid, params, &terrain).classify(cell);
}

double nodeCostPerMetre(const AStarParams& params, Occupancy occupancy, NodeClass node_class,
                        Traversability terrain) {
  std::uint8_t kind = static_cast<std::uint8_t>(node_class);
  if (node_class == NodeClass::Ground) {
    kind = detail::groundKind(params, terrain);
    if (kind == detail::kAir) {
      return detail::kInf;
    }
  }
  return detail::kindCostPerMetre(params, occupancy == Occupancy::Unknown, kind);
}

AStarPlanner::AStarPlanner(const AStarParams& params) : params_(params) { params_.validate(); }

PathResult AStarPlanner::plan(const VoxelGrid3& grid, const Vec3& start, const Vec3& goal) {
  return search(grid, nullptr, start, goal);
}

PathResult AStarPlanner::plan(const VoxelGrid3& grid, const TraversabilityLayer& terrain,
                              const Vec3& start, const Vec3& goal) {
  return search(grid, &terrain, start, goal);
}

PathResult AStarPlanner::search(const VoxelGrid3& grid, const TraversabilityLayer* terrain,
                                const Vec3& start, const Vec3& goal) {
  PathResult result;
  detail::Classifier classifier(grid, params_, terrain);
  detail::Endpoints ends;
  if (const auto status = detail::prepare(grid, classifier, start, goal, ends)) {
    result.status = *status;
    return result;
  }

  const std::size_t n = grid.size();
  if (n >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("AStarPlanner: the grid has too many cells");
  }
  if (cells_.size() < n) {
    cells_.resize(n, Cell{kInfF, 0});
  }
  classifier.prepareColumns();
  if (++stamp_ >= kMaxStamp) {  // the stamp wrapped: invalidate everything once
    for (auto& c : cells_) {
      c.meta = 0;
    }
    stamp_ = 1;
  }
  const std::uint32_t fresh = stamp_ << kStampShift | kUnclassified;
  auto touch = [this, fresh](std::size_t i) -> Cell& {
    Cell& c = cells_[i];
    if ((c.meta >> kStampShift) != stamp_) {
      c = Cell{kInfF, fresh};
    }
    return c;
  };

  const auto& nb = detail::neighbourhood();
  const Index3& dims = grid.dims();
  const std::int64_t sy = dims.x();
  const std::int64_t sz = static_cast<std::int64_t>(dims.x()) * dims.y();
  std::array<std::int64_t, 26> delta{};
  std::array<double, 26> step{};
  for (std::size_t k = 0; k < 26; ++k) {
    delta[k] = nb.offsets[k].x() + nb.offsets[k].y() * sy + nb.offsets[k].z() * sz;
    step[k] = nb.length[k] * grid.resolution();
  }
  const double h_scale = grid.resolution() * params_.ground_cost;
  const auto occupancy = grid.cells();
  // Cost per metre by whether the cell is unknown and by kind (Blocked, Ground, Air, terrain).
  std::array<std::array<double, detail::kKinds>, 2> cost_per_m{};
  for (int unknown = 0; unknown < 2; ++unknown) {
    for (std::uint8_t kind = 0; kind < detail::kKinds; ++kind) {
      cost_per_m[unknown][kind] = detail::kindCostPerMetre(params_, unknown != 0, kind);
    }
  }
  // Step costs by unknown, kind and direction, in float like g.
  std::array<std::array<std::array<float, 26>, detail::kKinds>, 2> step_cost{};
  for (int unknown = 0; unknown < 2; ++unknown) {
    for (std::size_t cls = 0; cls < detail::kKinds; ++cls) {
      for (std::size_t k = 0; k < 26; ++k) {
        step_cost[unknown][cls][k] = static_cast<float>(step[k] * cost_per_m[unknown][cls]);
      }
    }
  }
  const Index3 goal_cell = ends.goal;
  auto heuristic = [&](int x, int y, int z) {
    int a = std::abs(x - goal_cell.x());
    int b = std::abs(y - goal_cell.y());
    int c = std::abs(z - goal_cell.z());
    const int lo = std::min({a, b, c});
    const int hi = std::max({a, b, c});
    const int mid = a + b + c - lo - hi;
    constexpr double kSqrt2 = 1.4142135623730951;
    constexpr double kSqrt3 = 1.7320508075688772;
    return static_cast<float>(((kSqrt3 - kSqrt2) * lo + (kSqrt2 - 1.0) * mid + hi) * h_scale);
  };

  const auto start_index = grid.linear(ends.start);
  const auto goal_index = grid.linear(ends.goal);
  Cell& s = touch(start_index);
  s.g = 0.0F;
  s.meta = (s.meta & ~kClassMask) |
           static_cast<std::uint32_t>(ends.start_mode == MobilityMode::Ground ? detail::kGround
                                                                              : detail::kAir);
  heap_.clear();
  heap_.push_back({heapKey(heuristic(ends.start.x(), ends.start.y(), ends.start.z()), 0.0F),
                   static_cast<std::uint32_t>(start_index)});

  const auto nx = static_cast<std::size_t>(dims.x());
  const auto nxy = static_cast<std::size_t>(sz);
  bool reached = false;
  while (!heap_.empty()) {
    const HeapEntry top = heapPop(heap_);
    const std::size_t index = top.index;
    Cell& cur = cells_[index];
    if ((cur.meta & kClosed) != 0) {
      continue;  // a stale duplicate: the better entry (lower f, same h) closed the node first
    }
    cur.meta |= kClosed;
    ++result.expansions;
    if (index == goal_index) {
      reached = true;
      break;
    }
    if (params_.max_expansions != 0 && result.expansions >= params_.max_expansions) {
      result.status = PathStatus::ExpansionLimit;
      return result;
    }
    const auto cz = static_cast<int>(index / nxy);
    const std::size_t rest = index - static_cast<std::size_t>(cz) * nxy;
    const auto cy = static_cast<int>(rest / nx);
    const auto cx = static_cast<int>(rest - static_cast<std::size_t>(cy) * nx);
    const float g = cur.g;
    const bool interior =
        cx > 0 && cy > 0 && cz > 0 && cx + 1 < dims.x() && cy + 1 < dims.y() && cz + 1 < dims.z();
    for (std::size_t k = 0; k < 26; ++k) {
      const Index3& o = nb.offsets[k];
      const int vx = cx + o.x();
      const int vy = cy + o.y();
      const int vz = cz + o.z();
      if (!interior &&
          (vx < 0 || vy < 0 || vz < 0 || vx >= dims.x() || vy >= dims.y() || vz >= dims.z())) {
        continue;
      }
      const auto vi = static_cast<std::size_t>(static_cast<std::int64_t>(index) + delta[k]);
      Cell& nc = touch(vi);
      if ((nc.meta & kClosed) != 0) {
        continue;
      }
      if ((nc.meta & kClassMask) == kUnclassified) {
        nc.meta = (nc.meta & ~kClassMask) |
                  static_cast<std::uint32_t>(classifier.kindAt(Index3(vx, vy, vz), vi));
      }
      const std::uint32_t cls = nc.meta & kClassMask;
      if (cls == detail::kBlocked) {
        continue;
      }
      const float ng = g + step_cost[occupancy[vi] == Occupancy::Unknown ? 1 : 0][cls][k];
      if (ng < nc.g) {
        nc.g = ng;
        nc.meta = (nc.meta & ~kDirMask) | static_cast<std::uint32_t>(k) << kDirShift;
        heapPush(heap_, HeapEntry{heapKey(ng + heuristic(vx, vy, vz), ng),
                                  static_cast<std::uint32_t>(vi)});
      }
    }
  }
  if (!reached) {
    result.status = PathStatus::NoPath;
    return result;
  }
  result.status = PathStatus::Found;
  detail::buildPath(
      grid, ends,
      [&](std::int64_t i) {
        if (static_cast<std::size_t>(i) == start_index) {
          return std::int64_t{-1};
        }
        const std::uint32_t dir =
            (cells_[static_cast<std::size_t>(i)].meta & kDirMask) >> kDirShift;
        return i - delta[dir];
      },
      [this](std::int64_t i) {
        return detail::classOf(
            static_cast<std::uint8_t>(cells_[static_cast<std::size_t>(i)].meta & kClassMask));
      },
      result.path);
  // Re-sum the cost in double so that it does not carry the float rounding of the search.
  for (std::size_t i = 1; i < result.path.size(); ++i) {
    const PathNode& node = result.path[i];
    const auto cls = static_cast<std::size_t>(cells_[grid.linear(node.cell)].meta & kClassMask);
    const double length = (node.cell - result.path[i - 1].cell).cast<double>().norm();
    result.cost +=
        length * grid.resolution() *
        cost_per_m[grid.at(node.cell) == Occupancy::Unknown ? 1 : 0][cls];
  }
  return result;
}

PathResult planPath(const VoxelGrid3& grid, const Vec3& start, const Vec3& goal,
                    const AStarParams& params) {
  AStarPlanner planner(params);
  return planner.plan(grid, start, goal);
}

PathResult planPath(const VoxelGrid3& grid, const TraversabilityLayer& terrain, const Vec3& start,
                    const Vec3& goal, const AStarParams& params) {
  AStarPlanner planner(params);
  return planner.plan(grid, terrain, start, goal);
}

std::optional<PathNode> nextWaypoint(const PathResult& result, double lookahead_m) {
  if (!result.found() || result.path.empty()) {
    return std::nullopt;
  }
  const auto& path = result.path;
  double remaining = std::max(0.0, lookahead_m);
  if (remaining == 0.0 || path.size() == 1) {
    return path.front();
  }
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3 seg = path[i].position - path[i - 1].position;
    const double len = seg.norm();
    if (remaining <= len) {
      const double t = len > 0.0 ? remaining / len : 1.0;
      PathNode out = path[i];
      out.position = path[i - 1].position + t * seg;
      out.cell = t < 0.5 ? path[i - 1].cell : path[i].cell;
      return out;
    }
    remaining -= len;
  }
  return path.back();
}

}  // namespace burrow
