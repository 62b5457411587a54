#pragma once
/// @file
/// Voxel-grid downsampling with a minimum number of points per voxel (thesis §6.2.1): voxels with
/// fewer points are rejected as noise; each kept voxel yields the centroid of its points.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "burrow/core/types.hpp"

namespace burrow {

/// Parameters of VoxelGrid.
struct VoxelGridParams {
  double leaf_size_m{0.15};     ///< voxel edge [m]
  std::uint32_t min_points{2};  ///< voxels with fewer points are dropped (noise filter)
  /// Point output per kept voxel. false (default, as pcl::VoxelGrid): the centroid of its
  /// points. true: its point nearest the frame's origin (the vehicle when filtering in the body
  /// frame), a measured surface point. A centroid of a voxel over an obstacle's corner or thin
  /// end lies inside the obstacle by up to half a leaf per axis, which a collision check with a
  /// few centimetres of margin cannot afford; the nearest point does not erode obstacles.
  bool nearest_to_origin{false};
  /// @throws ConfigError on leaf_size_m <= 0, below kMinLeafSizeM or non-finite, min_points == 0.
  void validate() const;
};

/// Smallest accepted leaf [m]; with 21-bit voxel indices it still covers +-104 m.
inline constexpr double kMinLeafSizeM = 1e-4;

/// Downsampler. Keeps its hash table between calls; not thread safe (one instance per thread).
///
/// Voxel (i, j, k) holds the points with floor(x / leaf) = i, etc. Indices are packed into a
/// 64-bit key, 21 bits per axis, so |index| < 2^20: points further than 2^20 * leaf from the
/// origin (157 km at 0.15 m) and non-finite points are skipped and counted in skipped().
class VoxelGrid {
 public:
  /// @throws ConfigError if params are invalid.
  explicit VoxelGrid(VoxelGridParams params = {});
  /// Appends the centroids of voxels holding >= min_points points to `out` (cleared first).
  /// Output order is deterministic for a given input order: voxels in order of first appearance.
  /// Allocates only when the input or the number of voxels exceeds every earlier call.
  /// @param in points [m], any frame; the output is in the same frame
  void filter(const std::vector<Vec3f>& in, std::vector<Vec3f>& out);
  [[nodiscard]] const VoxelGridParams& params() const { return params_; }
  /// Points skipped by the last filter() call (non-finite or voxel index out of range).
  [[nodiscard]] std::size_t skipped() const { return skipped_; }
  /// Occupied voxels in the last filter() call (before the min_points test).
  [[nodiscard]] std::size_t occupiedVoxels() const { return order_.size(); }

 private:
  struct Nearest {  // nearest_to_origin: the voxel's point with the smallest |p|^2 (first on ties)
    Vec3f p{Vec3f::Zero()};
    float d2{0.0F};
  };
  // A voxel's sums live in its hash slot (one cache line touched per point, not two). Float sums
  // as PCL's, plenty for the centroid of a voxel's points.
  struct alignas(32) Slot {
    std::uint64_t key{0};
    std::uint32_t stamp{0};  // slot is empty unless stamp == generation_
    std::uint32_t count{0};
    float sx{0.0F};
    float sy{0.0F};
    float sz{0.0F};
    std::uint32_t voxel{0};  // order of first appearance: index into order_ and nearest_
  };
  void grow();

  VoxelGridParams params_;
  float inv_leaf_{1.0F};
  std::vector<Slot> slots_;
  std::vector<std::uint32_t> order_;  // slot of each voxel, in order of first appearance
  std::vector<Nearest> nearest_;      // per voxel when params_.nearest_to_origin
  std::uint32_t generation_{0};
  unsigned shift_{64};
  std::size_t skipped_{0};
};

/// Reference: the same result computed by sorting every point by voxel (test oracle).
/// Same voxel indexing, skipping, representative and output order as VoxelGrid::filter().
/// O(n log n).
/// @throws ConfigError if params are invalid.
std::vector<Vec3f> voxelFilterBruteForce(const std::vector<Vec3f>& in,
                                         const VoxelGridParams& params);

}  // namespace burrow
