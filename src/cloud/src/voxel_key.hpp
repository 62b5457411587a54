#pragma once
// Voxel indexing shared by VoxelGrid and its brute-force oracle, so both agree bit for bit.

#include <cstdint>
#include <optional>

#include "burrow/core/types.hpp"

namespace burrow::detail {

inline constexpr int kVoxelIndexBits = 21;
inline constexpr std::int32_t kVoxelIndexHalf = 1 << (kVoxelIndexBits - 1);  // 2^20
inline constexpr float kVoxelIndexLimit = static_cast<float>(kVoxelIndexHalf);

// floor(v) for |v| < 2^20 without a libm call; the caller has range-checked v.
inline std::int32_t floorToInt(float v) {
  const auto i = static_cast<std::int32_t>(v);
  return i - static_cast<std::int32_t>(v < static_cast<float>(i));
}

// Packs floor(p / leaf) into 63 bits, or nullopt for NaN/Inf and out-of-range indices.
// The comparisons are written so that NaN fails them.
inline std::optional<std::uint64_t> voxelKey(const Vec3f& p, float inv_leaf) {
  const float fx = p.x() * inv_leaf;
  const float fy = p.y() * inv_leaf;
  const float fz = p.z() * inv_leaf;
  if (!(fx >= -kVoxelIndexLimit && fx < kVoxelIndexLimit && fy >= -kVoxelIndexLimit &&
        fy < kVoxelIndexLimit && fz >= -kVoxelIndexLimit && fz < kVoxelIndexLimit)) {
    return std::nullopt;
  }
  const auto ux = static_cast<std::uint64_t>(floorToInt(fx) + kVoxelIndexHalf);
  const auto uy = static_cast<std::uint64_t>(floorToInt(fy) + kVoxelIndexHalf);
  const auto uz = static_cast<std::uint64_t>(floorToInt(fz) + kVoxelIndexHalf);
  return (ux << (2 * kVoxelIndexBits)) | (uy << kVoxelIndexBits) | uz;
}

}  // namespace burrow::detail
