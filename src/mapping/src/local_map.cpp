#include "burrow/mapping/local_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "burrow/core/error.hpp"

namespace burrow {

namespace {

void requireRange(double value, double lo, double hi, bool open, const char* name) {
  const bool ok =
      std::isfinite(value) && (open ? (value > lo && value < hi) : (value >= lo && value <= hi));
  if (!ok) {
    throw ConfigError(std::string("LocalMapParams.") + name + " must be in " + (open ? "(" : "[") +
                      std::to_string(lo) + ", " + std::to_string(hi) + (open ? ")" : "]") +
                      ", got " + std::to_string(value));
  }
}

octomap::point3d toOcto(const Vec3& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

// OcTree::deleteNode() deletes a node that still owns its (emptied) child array, which trips
// OctoMap's own assertion and leaks; crop therefore removes subtrees bottom-up itself.
void removeChild(octomap::OcTree& tree, octomap::OcTreeNode* parent, unsigned int i);

void clearDescendants(octomap::OcTree& tree, octomap::OcTreeNode* node) {
  for (unsigned int i = 0; i < 8; ++i) {
    if (tree.nodeChildExists(node, i)) {
      removeChild(tree, node, i);
    }
  }
}

void removeChild(octomap::OcTree& tree, octomap::OcTreeNode* parent, unsigned int i) {
  octomap::OcTreeNode* child = tree.getNodeChild(parent, i);
  if (tree.nodeHasChildren(child)) {
    clearDescendants(tree, child);
    // Expanding then pruning the now childless node frees its child array.
    tree.expandNode(child);
    tree.pruneNode(child);
  }
  tree.deleteNodeChild(parent, i);
}

// Removes the parts of the subtree (cube `center`, edge `size`) wholly outside the ball.
// @return true if the node itself must go (wholly outside, or no children left).
bool cropNode(octomap::OcTree& tree, octomap::OcTreeNode* node, const Vec3& center, double size,
              const Vec3& ball, double radius) {
  const Vec3 d = (center - ball).cwiseAbs();
  const double half = 0.5 * size;
  if ((d.array() - half).cwiseMax(0.0).matrix().squaredNorm() > radius * radius) {
    return true;  // the parent's removeChild frees the subtree
  }
  if ((d.array() + half).matrix().squaredNorm() <= radius * radius || !tree.nodeHasChildren(node)) {
    return false;  // wholly inside, or a coarse leaf across the boundary (queries mask it)
  }
  const double quarter = 0.25 * size;
  for (unsigned int i = 0; i < 8; ++i) {
    if (!tree.nodeChildExists(node, i)) {
      continue;
    }
    const Vec3 offset((i & 1U) ? quarter : -quarter, (i & 2U) ? quarter : -quarter,
                      (i & 4U) ? quarter : -quarter);
    if (cropNode(tree, tree.getNodeChild(node, i), center + offset, half, ball, radius)) {
      removeChild(tree, node, i);
    }
  }
  if (!tree.nodeHasChildren(node)) {
    tree.expandNode(node);  // frees the emptied child array, as in removeChild
    tree.pruneNode(node);
    return true;
  }
  node->updateOccupancyChildren();
  return false;
}

}  // namespace

void LocalMapParams::validate() const {
  constexpr double kBig = 1e6;
  requireRange(resolution_m, 0.0, kBig, true, "resolution_m");
  requireRange(max_range_m, 0.0, kBig, true, "max_range_m");
  requireRange(min_range_m, 0.0, max_range_m, false, "min_range_m");
  requireRange(radius_m, 0.0, kBig, true, "radius_m");
  requireRange(crop_interval_m, 0.0, kBig, false, "crop_interval_m");
  requireRange(prob_hit, 0.5, 1.0, true, "prob_hit");
  requireRange(prob_miss, 0.0, 0.5, true, "prob_miss");
  requireRange(clamp_min, 0.0, 0.5, true, "clamp_min");
  requireRange(clamp_max, 0.5, 1.0, true, "clamp_max");
  requireRange(occupancy_threshold, clamp_min, clamp_max, true, "occupancy_threshold");
  requireRange(max_state_gap_s, 0.0, kBig, true, "max_state_gap_s");
  requireRange(max_jump_m, 0.0, kBig, true, "max_jump_m");
}

struct LocalMap::Impl {
  explicit Impl(const LocalMapParams& p) : params(p), tree(p.resolution_m) {
    tree.setProbHit(p.prob_hit);
    tree.setProbMiss(p.prob_miss);
    tree.setClampingThresMin(p.clamp_min);
    tree.setClampingThresMax(p.clamp_max);
    tree.setOccupancyThres(p.occupancy_threshold);
  }

  [[nodiscard]] bool withinRadius(const Vec3& p) const {
    return center && (p - *center).squaredNorm() <= params.radius_m * params.radius_m;
  }

  LocalMapParams params;
  octomap::OcTree tree;
  octomap::Pointcloud scratch;
  std::optional<Vec3> center;
  std::optional<Vec3> last_crop_center;
  std::optional<State> last_state;
  std::optional<std::uint64_t> last_reset_count;
  std::uint64_t reset_count{0};
};

LocalMap::LocalMap(const LocalMapParams& params) {
  params.validate();
  impl_ = std::make_unique<Impl>(params);
}

LocalMap::~LocalMap() = default;
LocalMap::LocalMap(LocalMap&&) noexcept = default;
LocalMap& LocalMap::operator=(LocalMap&&) noexcept = default;

InsertStats LocalMap::insertScan(std::span<const Vec3f> points_odom,
                                 const Vec3& sensor_origin_odom) {
  InsertStats stats;
  if (!sensor_origin_odom.allFinite()) {
    stats.non_finite = points_odom.size();
    return stats;
  }
  Impl& m = *impl_;
  const Vec3f origin = sensor_origin_odom.cast<float>();
  const auto min_range2 = static_cast<float>(m.params.min_range_m * m.params.min_range_m);
  m.scratch.clear();
  m.scratch.reserve(points_odom.size());
  for (const Vec3f& p : points_odom) {
    if (!p.allFinite()) {
      ++stats.non_finite;
    } else if ((p - origin).squaredNorm() < min_range2) {
      ++stats.too_close;
    } else {
      m.scratch.push_back(p.x(), p.y(), p.z());
    }
  }
  stats.inserted = m.scratch.size();
  m.center = sensor_origin_odom;
  if (m.scratch.size() > 0) {
    // Returns beyond the radius would be cropped again: they only clear free space up to it.
    const double max_range = std::min(m.params.max_range_m, m.params.radius_m);
    m.tree.insertPointCloud(m.scratch, toOcto(sensor_origin_odom), max_range, false,
                            m.params.discretize);
  }
  if (!m.last_crop_center ||
      (sensor_origin_odom - *m.last_crop_center).norm() >= m.params.crop_interval_m) {
    crop(sensor_origin_odom, m.params.radius_m);
  }
  return stats;
}

InsertStats LocalMap::insertScan(const PointCloud& cloud_odom, const Vec3& sensor_origin_odom) {
  if (cloud_odom.frame != Frame::Odometry) {
    throw std::invalid_argument("LocalMap::insertScan: the cloud must be in the odometry frame");
  }
  std::vector<Vec3f> points;
  points.reserve(cloud_odom.size());
  for (const Point& p : cloud_odom.points) {
    points.push_back(p.xyz());
  }
  return insertScan(points, sensor_origin_odom);
}

void LocalMap::crop(const Vec3& center_odom, double radius_m) {
  Impl& m = *impl_;
  m.last_crop_center = center_odom;
  octomap::OcTreeNode* root = m.tree.getRoot();
  if (root == nullptr) {
    return;
  }
  const double root_size = m.tree.getNodeSize(0);
  if (cropNode(m.tree, root, Vec3::Zero(), root_size, center_odom, radius_m)) {
    m.tree.clear();
  }
}

void LocalMap::reset() {
  Impl& m = *impl_;
  m.tree.clear();
  m.center.reset();
  m.last_crop_center.reset();
  ++m.reset_count;
}

bool LocalMap::onLocalisation(bool lost, std::uint64_t reset_count) {
  Impl& m = *impl_;
  const bool estimator_reset = m.last_reset_count && *m.last_reset_count != reset_count;
  m.last_reset_count = reset_count;
  if (lost || estimator_reset) {
    reset();
    return true;
  }
  return false;
}

bool LocalMap::onState(const State& state) {
  Impl& m = *impl_;
  bool lost = false;
  if (!state.isFinite()) {
    m.last_state.reset();
    reset();
    return true;
  }
  if (m.last_state) {
    const double dt = state.stamp - m.last_state->stamp;
    if (!(dt > 0.0) || dt > m.params.max_state_gap_s) {
      lost = true;
    } else {
      const Vec3 predicted = m.last_state->position + m.last_state->velocity * dt;
      lost = (state.position - predicted).norm() > m.params.max_jump_m;
    }
  }
  m.last_state = state;
  if (lost) {
    reset();
  }
  return lost;
}

Occupancy LocalMap::occupancy(const Vec3& p_odom) const {
  const Impl& m = *impl_;
  if (!p_odom.allFinite() || !m.withinRadius(p_odom)) {
    return Occupancy::Unknown;
  }
  const octomap::OcTreeNode* node = m.tree.search(toOcto(p_odom));
  if (node == nullptr) {
    return Occupancy::Unknown;
  }
  return m.tree.isNodeOccupied(node) ? Occupancy::Occupied : Occupancy::Free;
}

void LocalMap::exportGrid(const Vec3& center_odom, const Index3& dims, VoxelGrid3& out) const {
  const Impl& m = *impl_;
  const double res = m.tree.getResolution();
  if ((dims.array() <= 0).any()) {
    throw ConfigError("LocalMap::exportGrid: dims must be positive");
  }
  // Align the grid with the octree (voxel boundaries at multiples of the resolution).
  const Vec3 center_cell = (center_odom / res).array().floor();
  const Vec3 origin = (center_cell - (dims / 2).cast<double>()) * res;
  out.reset(origin, res, dims, Occupancy::Unknown);
  if (!m.center || !center_odom.allFinite()) {
    return;
  }
  const Vec3 lo = origin + Vec3::Constant(0.5 * res);
  const Vec3 hi = origin + (dims.cast<double>().array() - 0.5).matrix() * res;
  const auto cells = out.cells();
  for (auto it = m.tree.begin_leafs_bbx(toOcto(lo), toOcto(hi)), end = m.tree.end_leafs_bbx();
       it != end; ++it) {
    const Occupancy value = m.tree.isNodeOccupied(*it) ? Occupancy::Occupied : Occupancy::Free;
    const octomap::point3d c = it.getCoordinate();
    const double size = it.getSize();
    const Vec3 corner = (Vec3(c.x(), c.y(), c.z()) - Vec3::Constant(0.5 * size) - origin) / res;
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    Index3 a;
    Index3 b;
    for (int d = 0; d < 3; ++d) {
      const auto first = static_cast<int>(std::lround(corner[d]));
      a[d] = std::max(0, first);
      b[d] = std::min(dims[d], first + n);
    }
    for (int z = a.z(); z < b.z(); ++z) {
      for (int y = a.y(); y < b.y(); ++y) {
        const std::size_t row = out.linear({0, y, z});
        std::fill(cells.begin() + static_cast<std::ptrdiff_t>(row + a.x()),
                  cells.begin() + static_cast<std::ptrdiff_t>(row + b.x()), value);
      }
    }
  }
  // Outside the radius the octree may still hold leaves not yet cropped.
  const double r = m.params.radius_m;
  const Vec3 far = (origin - *m.center)
                       .cwiseAbs()
                       .cwiseMax((origin + dims.cast<double>() * res - *m.center).cwiseAbs());
  if (far.squaredNorm() <= r * r) {
    return;
  }
  for (int z = 0; z < dims.z(); ++z) {
    for (int y = 0; y < dims.y(); ++y) {
      const Vec3 row_start = out.center({0, y, z});
      const double dy = row_start.y() - m.center->y();
      const double dz = row_start.z() - m.center->z();
      const double rest = r * r - dy * dy - dz * dz;
      const std::size_t row = out.linear({0, y, z});
      int x0 = dims.x();
      int x1 = dims.x();
      if (rest >= 0.0) {
        const double half = std::sqrt(rest);
        x0 =
            std::clamp(static_cast<int>(std::ceil((m.center->x() - half - origin.x()) / res - 0.5)),
                       0, dims.x());
        x1 = std::clamp(
            static_cast<int>(std::floor((m.center->x() + half - origin.x()) / res - 0.5)) + 1, x0,
            dims.x());
      }
      std::fill(cells.begin() + static_cast<std::ptrdiff_t>(row),
                cells.begin() + static_cast<std::ptrdiff_t>(row + x0), Occupancy::Unknown);
      std::fill(cells.begin() + static_cast<std::ptrdiff_t>(row + x1),
                cells.begin() + static_cast<std::ptrdiff_t>(row + dims.x()), Occupancy::Unknown);
    }
  }
}

VoxelGrid3 LocalMap::exportGrid(const Vec3& center_odom, const Index3& dims) const {
  VoxelGrid3 out;
  exportGrid(center_odom, dims, out);
  return out;
}

std::optional<Vec3> LocalMap::center() const { return impl_->center; }
std::size_t LocalMap::numLeafNodes() const { return impl_->tree.getNumLeafNodes(); }
bool LocalMap::empty() const { return impl_->tree.size() == 0; }
std::uint64_t LocalMap::resetCount() const { return impl_->reset_count; }
const LocalMapParams& LocalMap::params() const { return impl_->params; }

}  // namespace burrow
