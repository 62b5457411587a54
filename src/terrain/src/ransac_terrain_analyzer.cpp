#include "burrow/terrain/ransac_terrain_analyzer.hpp"

#include <pcl/console/print.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "burrow/terrain/plane_fit.hpp"

namespace burrow::terrain {
namespace {

// Restores PCL's console verbosity on scope exit: per-cell failures would otherwise flood stderr.
class QuietPcl {
 public:
  QuietPcl() : previous_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(previous_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL previous_;
};

}  // namespace

RansacTerrainAnalyzer::RansacTerrainAnalyzer(RansacParams params) : params_(params) {
  params_.validate("ransac");
}

void RansacTerrainAnalyzer::fitCells(std::span<const Vec3f> ground,
                                     std::span<const std::uint32_t> cells,
                                     const TerrainParams& params, TerrainMap& map) const {
  const GridSpec& g = map.grid;
  if (ground.empty() || g.cellCount() == 0) {
    return;
  }
  const QuietPcl quiet;
  const double z_ref = ground.front().z();
  const double res = g.resolution_m;
  const double min_spread = params.min_planar_spread_fraction * res;

  // Points of one cell, in cell-local coordinates (PCL works in float).
  pcl::PointCloud<pcl::PointXYZ>::Ptr cell(new pcl::PointCloud<pcl::PointXYZ>);
  // What SACSegmentation(SACMODEL_PLANE, SAC_RANSAC, optimize coefficients) runs, without the
  // segmentation module (whose CMake pulls in VTK): PCL's plane model (fixed seed) and RANSAC,
  // then the least-squares refit on the inliers.
  cell->push_back(pcl::PointXYZ(0.0F, 0.0F, 0.0F));
  const auto model = std::make_shared<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(cell, false);
  pcl::RandomSampleConsensus<pcl::PointXYZ> sac(model, params_.distance_threshold_m);
  sac.setMaxIterations(static_cast<int>(params_.max_iterations));
  pcl::Indices inliers;
  pcl::Indices all;
  // Sized here so that PCL assigns into them without reallocating: Eigen's allocator differs
  // between PCL's build and an AddressSanitizer build of this file.
  Eigen::VectorXf raw = Eigen::VectorXf::Zero(4);
  Eigen::VectorXf coefficients = Eigen::VectorXf::Zero(4);

  cell->clear();
  auto fitCell = [&](std::uint32_t col, std::uint32_t row) {
    const std::size_t i = g.index(col, row);
    const std::size_t n = cell->size();
    map.count[i] = static_cast<std::uint32_t>(n);
    if (n == 0) {
      return;
    }
    PlaneMoments moments;
    for (const auto& p : cell->points) {
      moments.add(p.x, p.y, p.z);
    }
    map.elevation_m[i] = static_cast<float>(moments.sz / moments.n + z_ref);
    if (n < params.min_points_per_cell) {
      return;
    }
    // Same degeneracy rule as the fast analysis, so both leave the same cells Unknown.
    const auto pca = moments.fit();
    if (!pca || pca->minor_spread_m < min_spread) {
      ++map.stats.degenerate_cells;
      return;
    }
    cell->width = static_cast<std::uint32_t>(n);
    cell->height = 1;
    // setInputCloud keeps the previous cell's indices: set them explicitly.
    model->setInputCloud(cell);
    all.resize(n);
    std::iota(all.begin(), all.end(), 0);
    model->setIndices(all);
    if (!sac.computeModel()) {
      ++map.stats.degenerate_cells;
      return;
    }
    sac.getInliers(inliers);
    sac.getModelCoefficients(raw);
    model->optimizeModelCoefficients(inliers, raw, coefficients);
    if (inliers.empty() || coefficients.size() != 4) {
      ++map.stats.degenerate_cells;
      return;
    }
    // a x + b y + c z + d = 0, normalised, oriented up.
    Vec3 normal(coefficients[0], coefficients[1], coefficients[2]);
    double d = coefficients[3];
    const double norm = normal.norm();
    if (!(norm > 0.0)) {
      ++map.stats.degenerate_cells;
      return;
    }
    normal /= norm;
    d /= norm;
    if (normal.z() < 0.0) {
      normal = -normal;
      d = -d;
    }
    double sum_sq = 0.0;
    for (const auto& p : cell->points) {
      const double dist = normal.x() * p.x + normal.y() * p.y + normal.z() * p.z + d;
      sum_sq += dist * dist;
    }
    const double nz = std::max(std::abs(normal.z()), 1e-3);
    map.plane_z_m[i] = static_cast<float>(-d / nz + z_ref);
    map.plane_dzdx[i] = static_cast<float>(-normal.x() / nz);
    map.plane_dzdy[i] = static_cast<float>(-normal.y() / nz);
    map.roughness_m2[i] = static_cast<float>(sum_sq / static_cast<double>(n));
    // The thesis's acos(|n||v| / (n . v)) inverted: the angle is acos(n . v / (|n||v|)).
    map.slope_rad[i] = static_cast<float>(slopeOfNormal(normal));
  };

  auto pushLocal = [&](const Vec3f& p, std::uint32_t col, std::uint32_t row) {
    const Vec2 c = g.cellCentre(col, row);
    cell->push_back(pcl::PointXYZ(static_cast<float>(p.x() - c.x()),
                                  static_cast<float>(p.y() - c.y()),
                                  static_cast<float>(p.z() - z_ref)));
  };

  if (params_.gather == RansacGather::KdTree) {
    // The thesis: the elevation map as a 2D cloud, a KD-tree search for each grid square.
    pcl::PointCloud<pcl::PointXYZ>::Ptr flat(new pcl::PointCloud<pcl::PointXYZ>);
    flat->reserve(ground.size());
    for (const Vec3f& p : ground) {
      flat->push_back(pcl::PointXYZ(p.x(), p.y(), 0.0F));
    }
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(flat);
    const double radius = 0.5 * std::sqrt(2.0) * res * (1.0 + 1e-6);
    std::vector<int> found;
    std::vector<float> sq_dist;
    for (std::uint32_t row = 0; row < g.rows; ++row) {
      for (std::uint32_t col = 0; col < g.cols; ++col) {
        const Vec2 c = g.cellCentre(col, row);
        cell->clear();
        const pcl::PointXYZ query(static_cast<float>(c.x()), static_cast<float>(c.y()), 0.0F);
        if (tree.radiusSearch(query, radius, found, sq_dist) > 0) {
          for (const int k : found) {
            // The circle around the square also finds neighbours' points: keep the square's.
            if (cells[static_cast<std::size_t>(k)] == g.index(col, row)) {
              pushLocal(ground[static_cast<std::size_t>(k)], col, row);
            }
          }
        }
        fitCell(col, row);
      }
    }
    return;
  }

  // Bucket gather: counting sort of the points by cell.
  std::vector<std::uint32_t> start(g.cellCount() + 1, 0U);
  for (const std::uint32_t i : cells) {
    ++start[i];
  }
  std::exclusive_scan(start.begin(), start.end(), start.begin(), 0U);
  std::vector<std::uint32_t> order(ground.size());
  std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < ground.size(); ++k) {
    order[next[cells[k]]++] = static_cast<std::uint32_t>(k);
  }
  for (std::uint32_t r = 0; r < g.rows; ++r) {
    for (std::uint32_t c = 0; c < g.cols; ++c) {
      const std::size_t i = g.index(c, r);
      cell->clear();
      for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
        pushLocal(ground[order[k]], c, r);
      }
      fitCell(c, r);
    }
  }
}

}  // namespace burrow::terrain
