#include "burrow/exploration/frontier_planner.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <tuple>

#include "burrow/core/validation.hpp"

namespace burrow::exploration {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kSourceParent = 26;

struct Offset {
  int dx, dy, dz;
  float length;  // in cells
};

std::array<Offset, 26> makeOffsets() {
  std::array<Offset, 26> out{};
  std::size_t n = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) {
          continue;
        }
        out[n++] = {dx, dy, dz, static_cast<float>(std::sqrt(dx * dx + dy * dy + dz * dz))};
      }
    }
  }
  return out;
}

const std::array<Offset, 26> kOffsets = makeOffsets();

}  // namespace

bool CostField::compute(const VoxelGrid3& grid, const FrontierIndex& index,
                        const Vec3& source_odom) {
  valid_ = false;
  settled_ = 0;
  const auto src = grid.find(source_odom);
  if (!src) {
    return false;
  }
  constexpr std::uint32_t kMaxStamp = (1U << 25U) - 1U;
  if (nodes_.size() != grid.size() || dims_ != grid.dims()) {
    nodes_.assign(grid.size(), Node{0.0F, 0U});
    stamp_ = 0;
    dims_ = grid.dims();
  }
  if (++stamp_ > kMaxStamp) {
    for (auto& n : nodes_) {
      n.meta = 0;
    }
    stamp_ = 1;
  }
  const std::uint32_t live = stamp_ << 7U;
  constexpr std::uint32_t kClosed = 1U << 5U;
  constexpr std::uint32_t kAir = 1U << 6U;
  const AStarParams& p = index.params();
  const double res = grid.resolution();
  const auto ground_cost =
      static_cast<float>(res * nodeCostPerMetre(p, Occupancy::Free, NodeClass::Ground));
  const auto air_cost =
      static_cast<float>(res * nodeCostPerMetre(p, Occupancy::Free, NodeClass::Air));
  const std::int64_t sy = dims_.x();
  const std::int64_t sz = static_cast<std::int64_t>(dims_.x()) * dims_.y();
  // Dial's buckets: a bucket is as wide as the cheapest step (one cell rolled), so no node can
  // improve another of its own bucket and every node taken from the current bucket is final —
  // exact Dijkstra without a heap. The buckets are reused cyclically: no step spans more of them
  // than the dearest one (sqrt(3) cells flown).
  const float width = ground_cost;
  const auto n_buckets =
      static_cast<std::size_t>(std::ceil(std::sqrt(3.0F) * air_cost / width)) + 2;
  if (buckets_.size() != n_buckets) {
    buckets_.assign(n_buckets, {});
  }
  for (auto& b : buckets_) {
    b.clear();
  }
  auto bucketOf = [&](float cost) { return static_cast<std::size_t>(cost / width); };

  source_ = static_cast<std::uint32_t>(grid.linear(*src));
  resolution_ = res;
  nodes_[source_] = Node{0.0F, live | kSourceParent};
  buckets_[0].push_back(source_);
  std::size_t pending = 1;
  for (std::size_t current = 0; pending > 0; ++current) {
    std::vector<std::uint32_t>& bucket = buckets_[current % n_buckets];
    for (std::size_t q = 0; q < bucket.size(); ++q) {  // grows while it is read (rounding)
      --pending;
      const std::uint32_t ui32 = bucket[q];
      Node& u = nodes_[ui32];
      if ((u.meta & kClosed) != 0 || bucketOf(u.cost) != current) {
        continue;  // settled already, or a stale entry
      }
      u.meta |= kClosed;
      ++settled_;
      const float ucost = u.cost;
      const std::int64_t ui = ui32;
      const int x = static_cast<int>(ui % sy);
      const int y = static_cast<int>((ui / sy) % dims_.y());
      const int z = static_cast<int>(ui / sz);
      const bool interior =
          x > 0 && y > 0 && z > 0 && x + 1 < dims_.x() && y + 1 < dims_.y() && z + 1 < dims_.z();
      for (std::size_t k = 0; k < kOffsets.size(); ++k) {
        const Offset& o = kOffsets[k];
        if (!interior) {
          const int nx = x + o.dx;
          const int ny = y + o.dy;
          const int nz = z + o.dz;
          if (nx < 0 || ny < 0 || nz < 0 || nx >= dims_.x() || ny >= dims_.y() || nz >= dims_.z()) {
            continue;
          }
        }
        const auto vi = static_cast<std::uint32_t>(ui + o.dx + o.dy * sy + o.dz * sz);
        const NodeClass cls = index.nodeClass(vi);
        if (cls == NodeClass::Blocked) {
          continue;
        }
        const bool ground = cls == NodeClass::Ground;
        const float c = ucost + o.length * (ground ? ground_cost : air_cost);
        Node& v = nodes_[vi];
        if ((v.meta & ~0x7FU) == live && ((v.meta & kClosed) != 0 || v.cost <= c)) {
          continue;
        }
        // 25 - k is the opposite offset: the direction back to the parent.
        v = Node{c, live | (ground ? 0U : kAir) | static_cast<std::uint32_t>(25 - k)};
        buckets_[std::max(bucketOf(c), current) % n_buckets].push_back(vi);
        ++pending;
      }
    }
    bucket.clear();
  }
  valid_ = true;
  return true;
}

double CostField::cost(std::size_t linear) const {
  return reached(linear) ? static_cast<double>(nodes_[linear].cost) : kInf;
}
std::pair<double, double> CostField::lengthsM(std::size_t linear) const {
  if (!reached(linear)) {
    return {kInf, kInf};
  }
  const std::int64_t sy = dims_.x();
  const std::int64_t sz = static_cast<std::int64_t>(dims_.x()) * dims_.y();
  const double res = resolution_;
  double ground = 0.0;
  double air = 0.0;
  auto i = static_cast<std::int64_t>(linear);
  for (std::size_t guard = 0; guard <= nodes_.size(); ++guard) {
    const std::uint32_t meta = nodes_[static_cast<std::size_t>(i)].meta;
    const std::uint32_t dir = meta & 0x1FU;
    if (dir == kSourceParent) {
      return {ground, air};
    }
    const Offset& o = kOffsets[dir];
    ((meta & (1U << 6U)) != 0 ? air : ground) += static_cast<double>(o.length) * res;
    i += o.dx + o.dy * sy + o.dz * sz;
  }
  return {kInf, kInf};
}

double CostField::groundM(std::size_t linear) const { return lengthsM(linear).first; }
double CostField::airM(std::size_t linear) const { return lengthsM(linear).second; }

std::vector<std::uint32_t> CostField::pathToSource(std::size_t linear) const {
  std::vector<std::uint32_t> path;
  if (!reached(linear)) {
    return path;
  }
  const std::int64_t sy = dims_.x();
  const std::int64_t sz = static_cast<std::int64_t>(dims_.x()) * dims_.y();
  auto i = static_cast<std::int64_t>(linear);
  for (std::size_t guard = 0; guard <= nodes_.size(); ++guard) {
    path.push_back(static_cast<std::uint32_t>(i));
    const std::uint32_t dir = nodes_[static_cast<std::size_t>(i)].meta & 0x1FU;  // parent
    if (dir == kSourceParent) {
      return path;
    }
    const Offset& o = kOffsets[dir];
    i += o.dx + o.dy * sy + o.dz * sz;
  }
  return {};  // a cycle cannot happen in a Dijkstra tree; refuse rather than loop
}

void FrontierScoreParams::validate() const {
  validation::requirePositive("FrontierScoreParams", "gain_range_m", gain_range_m);
  if (gain_rays < 1) {
    validation::fail("FrontierScoreParams", "gain_rays", ">= 1", "0");
  }
  validation::requirePositive("FrontierScoreParams", "max_gain_m3", max_gain_m3);
  validation::requireNonNegative("FrontierScoreParams", "min_gain_m3", min_gain_m3);
  if (!(max_air_m >= 0.0)) {
    validation::fail("FrontierScoreParams", "max_air_m", ">= 0", max_air_m);
  }
  validation::requireNonNegative("FrontierScoreParams", "gain_weight_per_m3", gain_weight_per_m3);
  validation::requireNonNegative("FrontierScoreParams", "cost_weight", cost_weight);
  validation::requireNonNegative("FrontierScoreParams", "energy_weight_per_kj",
                                 energy_weight_per_kj);
}

std::string_view toString(ReplanStatus status) {
  switch (status) {
    case ReplanStatus::Ok:
      return "ok";
    case ReplanStatus::VehicleOutsideMap:
      return "vehicle_outside_map";
    case ReplanStatus::NoFrontier:
      return "no_frontier";
    case ReplanStatus::NoReachableFrontier:
      return "no_reachable_frontier";
    case ReplanStatus::NoAffordableFrontier:
      return "no_affordable_frontier";
  }
  return "unknown";
}

FrontierPlanner::FrontierPlanner(const ClusterParams& cluster, const FrontierScoreParams& score,
                                 const ReturnParams& ret, const sim::EnergyParams& energy)
    : cluster_(cluster), score_(score), return_(ret) {
  cluster_.validate();
  score_.validate();
  rates_ = energyRates(return_, energy);
  // Fibonacci sphere: nearly uniform, deterministic directions.
  const std::size_t n = score_.gain_rays;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z =
        n == 1 ? 0.0 : 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * static_cast<double>(i);
    rays_.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
}

double FrontierPlanner::informationGain(const VoxelGrid3& grid, const Vec3& from_odom) {
  if (!from_odom.allFinite() || grid.empty()) {
    return 0.0;
  }
  if (seen_.size() != grid.size()) {
    seen_.assign(grid.size(), 0U);
    seen_stamp_ = 0;
  }
  if (++seen_stamp_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0U);
    seen_stamp_ = 1;
  }
  const double res = grid.resolution();
  const double step = 0.5 * res;
  const auto steps = static_cast<std::size_t>(std::ceil(score_.gain_range_m / step));
  double unknown_cells = 0.0;
  for (const Vec3& dir : rays_) {
    for (std::size_t s = 1; s <= steps; ++s) {
      const double t = static_cast<double>(s) * step;
      const Index3 c = grid.cellOf(from_odom + dir * t);
      if (!grid.contains(c)) {
        // Beyond the map: every remaining cell along the ray is unknown (an estimate; rays do not
        // deduplicate out there).
        unknown_cells += (score_.gain_range_m - t) / res + 1.0;
        break;
      }
      const std::size_t i = grid.linear(c);
      const Occupancy occ = grid.cells()[i];
      if (occ == Occupancy::Occupied) {
        break;
      }
      if (occ == Occupancy::Unknown && seen_[i] != seen_stamp_) {
        seen_[i] = seen_stamp_;
        unknown_cells += 1.0;
      }
    }
  }
  return std::min(score_.max_gain_m3, unknown_cells * res * res * res);
}

ReplanResult FrontierPlanner::replan(const VoxelGrid3& grid, const FrontierIndex& index,
                                     const Vec3& vehicle_odom, const Vec3& base_odom,
                                     double energy_left_j,
                                     std::span<const std::uint8_t> excluded_by_slot) {
  ReplanResult out;
  out.frontier_cells = index.frontierCells().size();
  out.home_cost = kInf;
  out.energy_home_j = kInf;
  if (!vehicle_.compute(grid, index, vehicle_odom)) {
    out.status = ReplanStatus::VehicleOutsideMap;
    return out;
  }
  out.settled_vehicle = vehicle_.settled();
  const auto vehicle_cell = grid.find(vehicle_odom);
  if (home_.compute(grid, index, base_odom)) {
    out.settled_home = home_.settled();
    const std::size_t vi = grid.linear(*vehicle_cell);
    if (home_.reached(vi) || vi == home_.sourceCell()) {
      out.home_known = true;
      out.home_cost = home_.cost(vi);
      std::tie(out.home_ground_m, out.home_air_m) = home_.lengthsM(vi);
      out.energy_home_j = wayJ(out.home_ground_m, out.home_air_m);
    }
  }
  std::vector<FrontierCluster> clusters = clusterFrontiers(grid, index, cluster_, excluded_by_slot);
  if (clusters.empty()) {
    out.status = ReplanStatus::NoFrontier;
    return out;
  }
  bool any_reachable = false;
  for (FrontierCluster& c : clusters) {
    ScoredFrontier s;
    const std::uint32_t g = c.goal_cell;
    s.reachable = vehicle_.reached(g);
    if (s.reachable) {
      std::tie(s.ground_m, s.air_m) = vehicle_.lengthsM(g);
      s.reachable = s.air_m <= score_.max_air_m &&
                    std::none_of(abandoned_.begin(), abandoned_.end(), [&](const auto& a) {
                      return (a.first - c.goal_odom).norm() <= a.second;
                    });
    }
    s.score = -kInf;
    if (s.reachable) {
      any_reachable = true;
      s.path_cost = vehicle_.cost(g);
      s.energy_j = wayJ(s.ground_m, s.air_m);
      const auto [home_ground, home_air] = home_.lengthsM(g);
      s.energy_home_j = home_.reached(g) ? wayJ(home_ground, home_air) : kInf;
      s.gain_m3 = informationGain(grid, c.goal_odom);
      s.affordable = std::isfinite(s.energy_home_j) && std::isfinite(energy_left_j) &&
                     s.energy_j + returnBudgetJ(return_, s.energy_home_j) <= energy_left_j;
      s.score = score_.gain_weight_per_m3 * s.gain_m3 - score_.cost_weight * s.path_cost -
                score_.energy_weight_per_kj * s.energy_j / 1000.0;
    } else {
      s.path_cost = kInf;
      s.ground_m = kInf;
      s.air_m = kInf;
      s.energy_j = kInf;
      s.energy_home_j = kInf;
    }
    s.cluster = std::move(c);
    out.frontiers.push_back(std::move(s));
  }
  // Best score first; ties by goal cell, so the order is deterministic.
  std::stable_sort(out.frontiers.begin(), out.frontiers.end(),
                   [](const ScoredFrontier& a, const ScoredFrontier& b) {
                     if (a.score != b.score) {
                       return a.score > b.score;
                     }
                     return a.cluster.goal_cell < b.cluster.goal_cell;
                   });
  for (std::size_t i = 0; i < out.frontiers.size(); ++i) {
    const ScoredFrontier& s = out.frontiers[i];
    if (s.reachable && s.affordable && s.gain_m3 >= score_.min_gain_m3) {
      out.best = i;
      break;
    }
  }
  out.status = out.best ? ReplanStatus::Ok
                        : (any_reachable ? ReplanStatus::NoAffordableFrontier
                                         : ReplanStatus::NoReachableFrontier);
  return out;
}

void FrontierPlanner::setRates(const EnergyRates& rates, double min_air_share) {
  if (std::isfinite(rates.ground_j_per_m) && std::isfinite(rates.air_j_per_m) &&
      rates.ground_j_per_m >= 0.0 && rates.air_j_per_m >= 0.0) {
    rates_ = rates;
  }
  if (min_air_share >= 0.0 && min_air_share <= 1.0) {
    min_air_share_ = min_air_share;
  }
}

double FrontierPlanner::wayJ(double ground_m, double air_m) const {
  const double total = ground_m + air_m;
  const double air = std::max(air_m, min_air_share_ * total);
  return rates_.pathJ(total - air, air);
}

void FrontierPlanner::abandon(const Vec3& goal_odom, double radius_m) {
  if (goal_odom.allFinite() && radius_m >= 0.0 && std::isfinite(radius_m)) {
    abandoned_.emplace_back(goal_odom, radius_m);
  }
}

}  // namespace burrow::exploration
