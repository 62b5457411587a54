#include "burrow/planning/kd_tree.hpp"

#include <nanoflann.hpp>

namespace burrow {
namespace {

struct CloudAdaptor {
  const std::vector<Vec3f>* points{nullptr};
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points->size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][static_cast<Eigen::Index>(dim)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox& /*bb*/) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>,
                                                 CloudAdaptor, 3, std::uint32_t>;

// Keeps only the best point and prunes with a fixed initial bound (squared distance).
class BoundedNearestSet {
 public:
  using DistanceType = float;
  using IndexType = std::uint32_t;
  using CountType = std::size_t;

  explicit BoundedNearestSet(float bound_sq) : worst_(bound_sq) {}
  [[nodiscard]] std::size_t size() const { return found_ ? 1 : 0; }
  [[nodiscard]] bool full() const { return true; }
  bool addPoint(float dist, std::uint32_t index) {
    if (dist < worst_) {
      worst_ = dist;
      index_ = index;
      found_ = true;
    }
    return true;
  }
  [[nodiscard]] float worstDist() const { return worst_; }
  [[nodiscard]] bool found() const { return found_; }
  [[nodiscard]] std::uint32_t index() const { return index_; }

 private:
  float worst_;
  std::uint32_t index_{0};
  bool found_{false};
};

class RadiusIndexSet {
 public:
  using DistanceType = float;
  using IndexType = std::uint32_t;
  using CountType = std::size_t;

  RadiusIndexSet(float radius_sq, std::vector<std::uint32_t>& out) : radius_sq_(radius_sq), out_(out) {}
  [[nodiscard]] std::size_t size() const { return out_.size(); }
  [[nodiscard]] bool full() const { return true; }
  bool addPoint(float dist, std::uint32_t index) {
    if (dist < radius_sq_) {
      out_.push_back(index);
    }
    return true;
  }
  [[nodiscard]] float worstDist() const { return radius_sq_; }

 private:
  float radius_sq_;
  std::vector<std::uint32_t>& out_;
};

}  // namespace

struct PointKdTree::Index {
  CloudAdaptor adaptor;
  Tree tree;
  Index(const std::vector<Vec3f>* pts, std::uint32_t leaf)
      : adaptor{pts},
        tree(3, adaptor,
             nanoflann::KDTreeSingleIndexAdaptorParams(
                 leaf, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex)) {}
};

PointKdTree::PointKdTree(std::uint32_t leaf_size) : leaf_size_(leaf_size == 0 ? 1 : leaf_size) {}
PointKdTree::~PointKdTree() = default;
PointKdTree::PointKdTree(PointKdTree&& other) noexcept
    : points_(std::move(other.points_)), leaf_size_(other.leaf_size_) {
  if (other.index_) {
    index_ = std::make_unique<Index>(&points_, leaf_size_);
    index_->tree.buildIndex();
    other.index_.reset();
  }
}
PointKdTree& PointKdTree::operator=(PointKdTree&& other) noexcept {
  if (this != &other) {
    points_ = std::move(other.points_);
    leaf_size_ = other.leaf_size_;
    index_.reset();
    if (other.index_) {
      index_ = std::make_unique<Index>(&points_, leaf_size_);
      index_->tree.buildIndex();
      other.index_.reset();
    }
  }
  return *this;
}

void PointKdTree::build(std::span<const Vec3f> points) {
  points_.assign(points.begin(), points.end());
  if (!index_) {
    index_ = std::make_unique<Index>(&points_, leaf_size_);
  }
  index_->tree.buildIndex();
}

void PointKdTree::build(std::span<const Vec3f> points, const Vec3f& centre, float radius) {
  points_.clear();
  const float r2 = radius * radius;
  for (const Vec3f& p : points) {
    if ((p - centre).squaredNorm() <= r2) {
      points_.push_back(p);
    }
  }
  if (!index_) {
    index_ = std::make_unique<Index>(&points_, leaf_size_);
  }
  index_->tree.buildIndex();
}

NearestResult PointKdTree::nearest(const Vec3f& query, float max_distance) const {
  NearestResult r;
  if (points_.empty() || !index_ || !(max_distance > 0.0F)) {
    return r;
  }
  const float bound = std::isfinite(max_distance) ? max_distance * max_distance
                                                  : std::numeric_limits<float>::max();
  BoundedNearestSet set(bound);
  const float q[3] = {query.x(), query.y(), query.z()};
  index_->tree.findNeighbors(set, q, nanoflann::SearchParams(32, 0.0F, false));
  if (set.found()) {
    r.found = true;
    r.index = set.index();
    r.distance = std::sqrt(set.worstDist());
  }
  return r;
}

void PointKdTree::radiusSearch(const Vec3f& query, float radius, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (points_.empty() || !index_ || !(radius > 0.0F)) {
    return;
  }
  RadiusIndexSet set(radius * radius, out);
  const float q[3] = {query.x(), query.y(), query.z()};
  index_->tree.findNeighbors(set, q, nanoflann::SearchParams(32, 0.0F, false));
}

NearestResult bruteForceNearest(std::span<const Vec3f> points, const Vec3f& query, float max_distance) {
  NearestResult r;
  float best = std::isfinite(max_distance) ? max_distance * max_distance
                                           : std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float d = (points[i] - query).squaredNorm();
    if (d < best) {
      best = d;
      r.found = true;
      r.index = static_cast<std::uint32_t>(i);
    }
  }
  if (r.found) {
    r.distance = std::sqrt(best);
  }
  return r;
}

}  // namespace burrow
