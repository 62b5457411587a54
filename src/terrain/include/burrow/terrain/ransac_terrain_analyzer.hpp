#pragma once
/// @file
/// The thesis's method (§8.4.2, Algorithm "Roughness and slope map creation"), kept as the
/// reference the fast analysis is checked and benchmarked against: for every grid square, the
/// points inside it are found with a KD-tree search on the 2D elevation cloud, a plane is fitted
/// with PCL's RANSAC (the plane model and RandomSampleConsensus that SACSegmentation runs, with
/// its least-squares refit on the inliers), roughness is the variance of the points about that
/// plane and slope the angle between its normal and the vertical. PCL stays inside the .cpp.

#include <cstdint>
#include <string_view>

#include "burrow/terrain/terrain_analyzer.hpp"

namespace burrow::terrain {

/// How the reference gathers each cell's points.
enum class RansacGather : std::uint8_t {
  KdTree,  ///< as in the thesis: a radius search per grid square on a KD-tree of the 2D cloud
  Bucket,  ///< one pass that buckets points by cell (isolates the cost of the RANSAC fits)
};

/// Parameters of the RANSAC reference.
struct RansacParams {
  double distance_threshold_m{0.01};  ///< inlier distance to the plane [m], > 0
  std::uint32_t max_iterations{100};  ///< RANSAC iterations per cell, >= 1
  RansacGather gather{RansacGather::KdTree};

  /// @throws ConfigError naming the field and the bad value.
  void validate(std::string_view prefix) const;
};

/// Per-cell PCL RANSAC. Deterministic (PCL's fixed seed). Not for concurrent use: it silences
/// PCL's console output (a process-wide setting) while it runs.
class RansacTerrainAnalyzer final : public TerrainAnalyzer {
 public:
  /// @throws ConfigError if `params` is invalid.
  explicit RansacTerrainAnalyzer(RansacParams params = {});
  [[nodiscard]] std::string_view name() const override { return "ransac"; }
  [[nodiscard]] const RansacParams& params() const { return params_; }

 protected:
  void fitCells(std::span<const Vec3f> ground, std::span<const std::uint32_t> cells,
                const TerrainParams& params, TerrainMap& map) const override;

 private:
  RansacParams params_;
};

}  // namespace burrow::terrain
