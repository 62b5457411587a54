#pragma once
// Shared by the heap A* and the appendix oracle so that both search the same graph.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "burrow/mapping/astar.hpp"

namespace burrow::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// The 26 neighbour offsets and their lengths [cells].
struct Neighbourhood {
  std::array<Index3, 26> offsets;
  std::array<double, 26> length;

  Neighbourhood() {
    int k = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) {
            continue;
          }
          offsets[k] = Index3(dx, dy, dz);
          length[k] = std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          ++k;
        }
      }
    }
  }
};

inline const Neighbourhood& neighbourhood() {
  static const Neighbourhood n;
  return n;
}

/// Internal node kinds: the NodeClass values, then ground nodes whose terrain changes the cost.
enum Kind : std::uint8_t {
  kBlocked = 0,
  kGround = 1,
  kAir = 2,
  kGroundDifficult = 3,      // over Difficult terrain
  kGroundUnknownTerrain = 4,  // over Unknown terrain under unknown_terrain_policy = Penalised
  kKinds = 5,
};

inline NodeClass classOf(std::uint8_t kind) {
  return kind >= kGroundDifficult ? NodeClass::Ground : static_cast<NodeClass>(kind);
}

/// Cost per metre of entering a node of `kind` (not Blocked).
inline double kindCostPerMetre(const AStarParams& params, bool unknown_voxel, std::uint8_t kind) {
  double cost = params.ground_cost;
  if (kind == kAir) {
    cost *= params.air_cost_factor;
  } else if (kind == kGroundDifficult) {
    cost *= params.difficult_cost_factor;
  } else if (kind == kGroundUnknownTerrain) {
    cost *= params.unknown_terrain_cost_factor;
  }
  if (unknown_voxel && params.unknown_policy == UnknownPolicy::Penalised) {
    cost *= params.unknown_cost_factor;
  }
  return cost;
}

/// Kind of a supported (would-be ground) node over terrain of class `t`.
inline std::uint8_t groundKind(const AStarParams& params, Traversability t) {
  switch (t) {
    case Traversability::Easy:
      return kGround;
    case Traversability::Difficult:
      return kGroundDifficult;
    case Traversability::Untraversable:
      return kAir;
    case Traversability::Unknown:
      break;
  }
  switch (params.unknown_terrain_policy) {
    case UnknownPolicy::Free:
      return kGround;
    case UnknownPolicy::Occupied:
      return kAir;
    case UnknownPolicy::Penalised:
      return kGroundUnknownTerrain;
  }
  return kGround;
}

/// Node classification of a grid under given parameters (see astar.hpp).
class Classifier {
 public:
  Classifier(const VoxelGrid3& grid, const AStarParams& params,
             const TraversabilityLayer* terrain = nullptr)
      : grid_(grid), params_(params), terrain_(terrain) {
    const double res = grid.resolution();
    const double r_cells = params.clearance_m / res;
    const int r = static_cast<int>(std::floor(r_cells + 1e-9));
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy <= r_cells * r_cells + 1e-9) {
          disc_.emplace_back(dx, dy);
        }
      }
    }
    up_ = static_cast<int>(std::floor(params.body_height_m / res + 1e-9));
    // The top of the support k cells below is (k - 0.5) * res under the node centre.
    support_ = std::max(1, static_cast<int>(std::floor(params.wheel_height_m / res + 0.5 + 1e-9)));
    radius_ = r;
    const auto& d = grid.dims();
    const std::int64_t sy = d.x();
    const std::int64_t sz = static_cast<std::int64_t>(d.x()) * d.y();
    for (int dz = 0; dz <= up_; ++dz) {
      for (const auto& [dx, dy] : disc_) {
        cylinder_.push_back(dx + dy * sy + dz * sz);
      }
    }
    stride_z_ = sz;
  }

  /// Looks the terrain of every voxel column up once (the layer cell containing the column's
  /// centre), for kindAt(). Without a layer it does nothing.
  void prepareColumns() {
    if (terrain_ == nullptr) {
      return;
    }
    // Axis-aligned grids: the layer column of a voxel column depends on x only and the layer row
    // on y only (the same floor() as TraversabilityLayer::find), so two short tables suffice.
    const Index3& d = grid_.dims();
    const TraversabilityLayer& t = *terrain_;
    auto layerIndex = [&](int axis, int n) {
      std::vector<int> out(static_cast<std::size_t>(n), -1);
      if (t.empty()) {
        return out;
      }
      for (int k = 0; k < n; ++k) {
        Index3 c = Index3::Zero();
        c[axis] = k;
        const double q = std::floor((grid_.center(c)[axis] - t.origin()[axis]) / t.resolution());
        if (q >= 0.0 && q < t.dims()[axis]) {
          out[static_cast<std::size_t>(k)] = static_cast<int>(q);
        }
      }
      return out;
    };
    const std::vector<int> li = layerIndex(0, d.x());
    const std::vector<int> lj = layerIndex(1, d.y());
    const std::uint8_t unknown = groundKind(params_, Traversability::Unknown);
    const auto cells = t.cells();
    columns_.resize(static_cast<std::size_t>(d.x()) * static_cast<std::size_t>(d.y()));
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        const int i = li[static_cast<std::size_t>(x)];
        const int j = lj[static_cast<std::size_t>(y)];
        columns_[static_cast<std::size_t>(x) + static_cast<std::size_t>(d.x()) * y] =
            i < 0 || j < 0 ? unknown : groundKind(params_, cells[t.linear(Index2(i, j))]);
      }
    }
  }

  /// kind() for an in-grid cell given its linear index: linear offsets away from the borders.
  /// Uses the column table of prepareColumns() when there is a layer.
  [[nodiscard]] std::uint8_t kindAt(const Index3& c, std::size_t index) const {
    const Index3& d = grid_.dims();
    if (c.x() < radius_ || c.y() < radius_ || c.x() + radius_ >= d.x() ||
        c.y() + radius_ >= d.y() || c.z() + up_ >= d.z() || c.z() < support_) {
      return kind(c);
    }
    const Occupancy* cell = grid_.cells().data() + index;
    if (*cell == Occupancy::Occupied ||
        (*cell == Occupancy::Unknown && params_.unknown_policy == UnknownPolicy::Occupied)) {
      return kBlocked;
    }
    for (const std::int64_t offset : cylinder_) {
      if (cell[offset] == Occupancy::Occupied) {
        return kBlocked;
      }
    }
    if (*cell == Occupancy::Unknown && !params_.unknown_ground) {
      return kAir;
    }
    for (int k = 1; k <= support_; ++k) {
      if (cell[-k * stride_z_] == Occupancy::Occupied) {
        if (columns_.empty()) {
          return kGround;
        }
        return columns_[static_cast<std::size_t>(c.x()) +
                        static_cast<std::size_t>(d.x()) * static_cast<std::size_t>(c.y())];
      }
    }
    return kAir;
  }

  [[nodiscard]] bool occupied(int x, int y, int z) const {
    return grid_.at(Index3(x, y, z)) == Occupancy::Occupied;
  }

  /// An occupied cell straight below within the wheel height.
  [[nodiscard]] bool supported(const Index3& c) const {
    for (int k = 1; k <= support_; ++k) {
      if (occupied(c.x(), c.y(), c.z() - k)) {
        return true;
      }
    }
    return false;
  }

  /// Internal kind of `c` (kBlocked outside the grid), looking the terrain up directly.
  [[nodiscard]] std::uint8_t kind(const Index3& c) const {
    if (!grid_.contains(c)) {
      return kBlocked;
    }
    const Occupancy occ = grid_.at(c);
    if (occ == Occupancy::Occupied ||
        (occ == Occupancy::Unknown && params_.unknown_policy == UnknownPolicy::Occupied)) {
      return kBlocked;
    }
    for (int dz = 0; dz <= up_; ++dz) {
      for (const auto& [dx, dy] : disc_) {
        if (occupied(c.x() + dx, c.y() + dy, c.z() + dz)) {
          return kBlocked;
        }
      }
    }
    if (!supported(c) || (occ == Occupancy::Unknown && !params_.unknown_ground)) {
      return kAir;
    }
    if (terrain_ == nullptr) {
      return kGround;
    }
    return groundKind(params_, terrain_->atPoint(grid_.center(c).head<2>()));
  }

  [[nodiscard]] NodeClass classify(const Index3& c) const { return classOf(kind(c)); }

 private:
  const VoxelGrid3& grid_;
  const AStarParams& params_;
  const TraversabilityLayer* terrain_{nullptr};
  std::vector<std::uint8_t> columns_;  // kind of a supported node per (x, y) column
  std::vector<std::pair<int, int>> disc_;
  std::vector<std::int64_t> cylinder_;  // linear offsets of disc_ x [0, up_]
  std::int64_t stride_z_{0};
  int radius_{0};
  int up_{0};
  int support_{1};
};

/// Obstacle-free 26-connected distance between two cells [cells].
inline double octileDistance(const Index3& a, const Index3& b) {
  std::array<int, 3> d{std::abs(a.x() - b.x()), std::abs(a.y() - b.y()), std::abs(a.z() - b.z())};
  std::sort(d.begin(), d.end());
  constexpr double kSqrt2 = 1.4142135623730951;
  constexpr double kSqrt3 = 1.7320508075688772;
  return (kSqrt3 - kSqrt2) * d[0] + (kSqrt2 - 1.0) * d[1] + d[2];
}

/// Start and goal cells after the checks shared by both planners.
struct Endpoints {
  Index3 start{Index3::Zero()};
  Index3 goal{Index3::Zero()};
  MobilityMode start_mode{MobilityMode::Ground};
};

inline std::optional<PathStatus> prepare(const VoxelGrid3& grid, const Classifier& classifier,
                                         const Vec3& start, const Vec3& goal, Endpoints& out) {
  const auto s = grid.find(start);
  if (!s) {
    return PathStatus::StartOutsideMap;
  }
  const auto g = grid.find(goal);
  if (!g) {
    return PathStatus::GoalOutsideMap;
  }
  if (grid.at(*s) == Occupancy::Occupied) {
    return PathStatus::StartBlocked;
  }
  if (classifier.classify(*g) == NodeClass::Blocked) {
    return PathStatus::GoalBlocked;
  }
  out.start = *s;
  out.goal = *g;
  out.start_mode = classifier.supported(*s) ? MobilityMode::Ground : MobilityMode::Aerial;
  return std::nullopt;
}

inline MobilityMode modeOf(NodeClass c) {
  return c == NodeClass::Air ? MobilityMode::Aerial : MobilityMode::Ground;
}

/// Walks `parent` back from the goal. `class_of(index)` gives the stored class of a node.
template <typename ParentFn, typename ClassFn>
void buildPath(const VoxelGrid3& grid, const Endpoints& ends, ParentFn parent_of, ClassFn class_of,
               std::vector<PathNode>& path) {
  path.clear();
  const auto start = static_cast<std::int64_t>(grid.linear(ends.start));
  for (auto i = static_cast<std::int64_t>(grid.linear(ends.goal)); i >= 0; i = parent_of(i)) {
    const Index3 cell = grid.unlinear(static_cast<std::size_t>(i));
    const MobilityMode mode = i == start ? ends.start_mode : modeOf(class_of(i));
    path.push_back(PathNode{grid.center(cell), mode, cell});
    if (i == start) {
      break;
    }
  }
  std::reverse(path.begin(), path.end());
}

}  // namespace burrow::detail
