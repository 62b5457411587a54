#include "burrow/exploration/frontiers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "burrow/core/validation.hpp"

namespace burrow::exploration {
namespace {

constexpr std::array<std::array<int, 3>, 6> kFaces{
    {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};

bool unknownSupport(const VoxelGrid3& grid, const Index3& cell) {
  const Index3 below = cell - Index3::UnitZ();
  if (grid.at(below) != Occupancy::Unknown) {
    return false;
  }
  for (std::size_t k = 0; k < 4; ++k) {  // the horizontal faces
    const auto& f = kFaces[k];
    if (grid.at(below + Index3(f[0], f[1], f[2])) == Occupancy::Free) {
      return false;  // free space beside it: the edge of the observed volume, not rock
    }
  }
  return true;
}

NodeClass classOf(const VoxelGrid3& grid, const AStarParams& params, const Index3& cell,
                  const FrontierOptions& options) {
  // Under UnknownPolicy::Occupied an unknown or occupied cell is Blocked; only free cells need
  // the A*'s full test (clearance cylinder, support).
  if (grid.at(cell) != Occupancy::Free) {
    return NodeClass::Blocked;
  }
  const NodeClass cls = classifyNode(grid, params, cell);
  if (cls == NodeClass::Air && options.unknown_support && unknownSupport(grid, cell)) {
    return NodeClass::Ground;
  }
  return cls;
}

// kFaces lists the four horizontal faces first.
std::uint8_t flagsFor(const VoxelGrid3& grid, NodeClass node_class, const Index3& cell,
                      const FrontierOptions& options) {
  if (node_class == NodeClass::Blocked || grid.at(cell) != Occupancy::Free) {
    return kNotFrontier;
  }
  const std::size_t faces = options.vertical_faces ? 6 : 4;
  for (std::size_t k = 0; k < faces; ++k) {
    const auto& f = kFaces[k];
    if (grid.at(cell + Index3(f[0], f[1], f[2])) == Occupancy::Unknown) {
      return node_class == NodeClass::Ground ? (kFrontier | kGroundFrontier) : kFrontier;
    }
  }
  return kNotFrontier;
}

}  // namespace

AStarParams knownSpaceParams(const AStarParams& params) {
  params.validate();
  AStarParams out = params;
  out.unknown_policy = UnknownPolicy::Occupied;
  out.max_expansions = 0;
  return out;
}

std::uint8_t frontierFlags(const VoxelGrid3& grid, const AStarParams& params, const Index3& cell,
                           const FrontierOptions& options) {
  return flagsFor(grid, classOf(grid, params, cell, options), cell, options);
}

NodeClass frontierNodeClass(const VoxelGrid3& grid, const AStarParams& params, const Index3& cell,
                            const FrontierOptions& options) {
  return classOf(grid, params, cell, options);
}

FrontierIndex::FrontierIndex(const AStarParams& params, const FrontierOptions& options)
    : params_(knownSpaceParams(params)), options_(options) {}

void FrontierIndex::rebuild(const VoxelGrid3& grid) {
  dims_ = grid.dims();
  origin_ = grid.origin();
  resolution_ = grid.resolution();
  const double res = grid.resolution();
  radius_ = static_cast<int>(std::floor(params_.clearance_m / res + 1e-9));
  up_ = static_cast<int>(std::floor(params_.body_height_m / res + 1e-9));
  support_ = std::max(1, static_cast<int>(std::floor(params_.wheel_height_m / res + 0.5 + 1e-9)));
  const std::size_t n = grid.size();
  if (n >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("FrontierIndex: grid has 2^32 cells or more");
  }
  cells_.assign(n, 0);
  slot_.assign(n, -1);
  mark_.assign(n, 0);
  stamp_ = 0;
  frontier_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (grid.cells()[i] != Occupancy::Free) {
      continue;  // Blocked, no frontier: the zero the vector holds (NodeClass::Blocked == 0)
    }
    const Index3 c = grid.unlinear(i);
    const NodeClass cls = classOf(grid, params_, c, options_);
    cells_[i] = static_cast<std::uint8_t>(cls);
    setFlags(static_cast<std::uint32_t>(i), flagsFor(grid, cls, c, options_));
  }
}

void FrontierIndex::setFlags(std::uint32_t linear, std::uint8_t flags) {
  cells_[linear] = static_cast<std::uint8_t>((cells_[linear] & 3U) | (flags << 2U));
  const bool is = flags != kNotFrontier;
  std::int32_t& slot = slot_[linear];
  if (is && slot < 0) {
    slot = static_cast<std::int32_t>(frontier_.size());
    frontier_.push_back(linear);
  } else if (!is && slot >= 0) {
    const std::uint32_t last = frontier_.back();
    frontier_[static_cast<std::size_t>(slot)] = last;
    slot_[last] = slot;
    frontier_.pop_back();
    slot = -1;
  }
}

void FrontierIndex::update(const VoxelGrid3& grid, std::span<const std::uint32_t> changed) {
  if (grid.dims() != dims_ || grid.origin() != origin_ || grid.resolution() != resolution_) {
    throw std::invalid_argument("FrontierIndex::update: grid geometry changed; call rebuild()");
  }
  if (++stamp_ == 0) {
    std::fill(mark_.begin(), mark_.end(), 0U);
    stamp_ = 1;
  }
  const std::uint32_t reclass = stamp_;
  // Pass 1: reclassify every cell whose cylinder or support contains a changed cell.
  std::vector<std::uint32_t> touched;
  touched.reserve(changed.size() * 8);
  for (const std::uint32_t d : changed) {
    const Index3 dc = grid.unlinear(d);
    const int r = options_.unknown_support ? std::max(radius_, 1) : radius_;
    for (int dz = -up_; dz <= support_; ++dz) {
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          const Index3 c = dc + Index3(dx, dy, dz);
          if (!grid.contains(c)) {
            continue;
          }
          const auto i = static_cast<std::uint32_t>(grid.linear(c));
          if (mark_[i] == reclass) {
            continue;
          }
          mark_[i] = reclass;
          cells_[i] = static_cast<std::uint8_t>(
              (cells_[i] & ~3U) | static_cast<std::uint8_t>(classOf(grid, params_, c, options_)));
          touched.push_back(i);
        }
      }
    }
  }
  // Pass 2: the frontier flags of those cells and of the face neighbours of the changed cells.
  for (const std::uint32_t d : changed) {
    const Index3 dc = grid.unlinear(d);
    for (const auto& f : kFaces) {
      const Index3 c = dc + Index3(f[0], f[1], f[2]);
      if (grid.contains(c)) {
        const auto i = static_cast<std::uint32_t>(grid.linear(c));
        if (mark_[i] != reclass) {
          mark_[i] = reclass;
          touched.push_back(i);
        }
      }
    }
  }
  for (const std::uint32_t i : touched) {
    setFlags(i, flagsFor(grid, nodeClass(i), grid.unlinear(i), options_));
  }
}

std::size_t FrontierIndex::groundFrontierCount() const {
  return static_cast<std::size_t>(std::count_if(frontier_.begin(), frontier_.end(), [&](auto i) {
    return (flags(i) & kGroundFrontier) != 0;
  }));
}

void ClusterParams::validate() const {
  validation::requirePositive("ClusterParams", "max_cluster_extent_m", max_cluster_extent_m);
  if (min_cluster_cells < 1) {
    validation::fail("ClusterParams", "min_cluster_cells", ">= 1", "0");
  }
}

std::vector<FrontierCluster> clusterFrontiers(const VoxelGrid3& grid, const FrontierIndex& index,
                                              const ClusterParams& params,
                                              std::span<const std::uint8_t> excluded_by_slot) {
  params.validate();
  if (!excluded_by_slot.empty() && excluded_by_slot.size() != index.frontierCells().size()) {
    throw std::invalid_argument("clusterFrontiers: excluded_by_slot has the wrong size");
  }
  std::vector<std::uint32_t> cells(index.frontierCells().begin(), index.frontierCells().end());
  std::sort(cells.begin(), cells.end());
  auto bucket = [&](const Index3& c) {
    const Vec3 p = grid.center(c);
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / params.max_cluster_extent_m)),
                           static_cast<int>(std::floor(p.y() / params.max_cluster_extent_m)),
                           static_cast<int>(std::floor(p.z() / params.max_cluster_extent_m)));
  };
  std::vector<char> seen(index.frontierCells().size(), 0);
  for (std::size_t k = 0; k < excluded_by_slot.size(); ++k) {
    seen[k] = excluded_by_slot[k] != 0 ? 1 : 0;  // never a seed, never joined
  }
  std::vector<FrontierCluster> clusters;
  std::vector<std::uint32_t> queue;
  for (const std::uint32_t seed : cells) {
    const std::int32_t seed_slot = index.frontierSlot(seed);
    if (seen[static_cast<std::size_t>(seed_slot)] != 0) {
      continue;
    }
    seen[static_cast<std::size_t>(seed_slot)] = 1;
    const Index3 seed_cell = grid.unlinear(seed);
    const Eigen::Vector3i b = bucket(seed_cell);
    queue.assign(1, seed);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const Index3 c = grid.unlinear(queue[q]);
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const Index3 n = c + Index3(dx, dy, dz);
            if ((dx == 0 && dy == 0 && dz == 0) || !grid.contains(n)) {
              continue;
            }
            const std::size_t ni = grid.linear(n);
            const std::int32_t s = index.frontierSlot(ni);
            if (s < 0 || seen[static_cast<std::size_t>(s)] != 0 || bucket(n) != b) {
              continue;
            }
            seen[static_cast<std::size_t>(s)] = 1;
            queue.push_back(static_cast<std::uint32_t>(ni));
          }
        }
      }
    }
    if (queue.size() < params.min_cluster_cells) {
      continue;
    }
    FrontierCluster cluster;
    cluster.cells = queue;
    std::sort(cluster.cells.begin(), cluster.cells.end());
    Vec3 sum = Vec3::Zero();
    for (const std::uint32_t i : cluster.cells) {
      sum += grid.center(grid.unlinear(i));
      if ((index.flags(i) & kGroundFrontier) != 0) {
        ++cluster.ground_cells;
      }
    }
    cluster.centroid_odom = sum / static_cast<double>(cluster.cells.size());
    double best = std::numeric_limits<double>::infinity();
    for (const std::uint32_t i : cluster.cells) {
      if (cluster.ground_cells > 0 && (index.flags(i) & kGroundFrontier) == 0) {
        continue;
      }
      const double d2 = (grid.center(grid.unlinear(i)) - cluster.centroid_odom).squaredNorm();
      if (d2 < best) {  // strict: ties keep the smaller linear index
        best = d2;
        cluster.goal_cell = i;
      }
    }
    cluster.goal_odom = grid.center(grid.unlinear(cluster.goal_cell));
    cluster.goal_mode = index.nodeClass(cluster.goal_cell) == NodeClass::Ground
                            ? MobilityMode::Ground
                            : MobilityMode::Aerial;
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

}  // namespace burrow::exploration
