#pragma once
// Voxel indexing shared by VoxelGrid and its brute-force oracle, so both agree bit for bit.

#include <cstddef>
#include <cstdint>
#include <optional>

#include "burrow/core/types.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace burrow::detail {

inline constexpr int kVoxelIndexBits = 21;
inline constexpr std::int32_t kVoxelIndexHalf = 1 << (kVoxelIndexBits - 1);  // 2^20
inline constexpr float kVoxelIndexLimit = static_cast<float>(kVoxelIndexHalf);
/// Key of a skipped point (NaN/Inf or out of range); no valid key has the top bit set.
inline constexpr std::uint64_t kInvalidVoxelKey = ~std::uint64_t{0};

// floor(v) for |v| < 2^20 without a libm call; the caller has range-checked v.
inline std::int32_t floorToInt(float v) {
  const auto i = static_cast<std::int32_t>(v);
  return i - static_cast<std::int32_t>(v < static_cast<float>(i));
}

// Packs floor(p / leaf) into 63 bits, or kInvalidVoxelKey for NaN/Inf and out-of-range indices:
// the scalar definition voxelKeys() follows lane by lane. The comparisons are written so that NaN
// fails them, and a failed point is converted as 0 (no out-of-range float-to-int conversion).
inline std::uint64_t voxelKeyOrInvalid(const Vec3f& p, float inv_leaf) {
  float fx = p.x() * inv_leaf;
  float fy = p.y() * inv_leaf;
  float fz = p.z() * inv_leaf;
  const bool ok = (fx >= -kVoxelIndexLimit) & (fx < kVoxelIndexLimit) & (fy >= -kVoxelIndexLimit) &
                  (fy < kVoxelIndexLimit) & (fz >= -kVoxelIndexLimit) & (fz < kVoxelIndexLimit);
  fx = ok ? fx : 0.0F;
  fy = ok ? fy : 0.0F;
  fz = ok ? fz : 0.0F;
  const auto ux = static_cast<std::uint64_t>(floorToInt(fx) + kVoxelIndexHalf);
  const auto uy = static_cast<std::uint64_t>(floorToInt(fy) + kVoxelIndexHalf);
  const auto uz = static_cast<std::uint64_t>(floorToInt(fz) + kVoxelIndexHalf);
  const std::uint64_t key = (ux << (2 * kVoxelIndexBits)) | (uy << kVoxelIndexBits) | uz;
  return ok ? key : kInvalidVoxelKey;
}

// The keys of n points, into keys[0, n): voxelKeyOrInvalid() bit for bit. With SSE2 (every
// x86-64) four points at a time, the same float operations in the same order: a scalar loop of
// selects does not vectorise (GCC 12 does not if-convert it), and this pass was three quarters
// of the voxel grid's time. Elsewhere (ARM) the scalar loop.
inline void voxelKeys(const Vec3f* points, std::size_t n, float inv_leaf, std::uint64_t* keys) {
  std::size_t i = 0;
#if defined(__SSE2__)
  static_assert(sizeof(Vec3f) == 3 * sizeof(float), "Vec3f must be three packed floats");
  const auto* f = reinterpret_cast<const float*>(points);
  const __m128 inv = _mm_set1_ps(inv_leaf);
  const __m128 lo = _mm_set1_ps(-kVoxelIndexLimit);
  const __m128 hi = _mm_set1_ps(kVoxelIndexLimit);
  const __m128i half = _mm_set1_epi32(kVoxelIndexHalf);
  const __m128i zero = _mm_setzero_si128();
  // floor(v) + 2^20 per lane as in floorToInt(): truncate, minus one where v < trunc(v).
  auto index = [&](__m128 v) {
    const __m128i t = _mm_cvttps_epi32(v);
    const __m128i below = _mm_castps_si128(_mm_cmplt_ps(v, _mm_cvtepi32_ps(t)));
    return _mm_add_epi32(_mm_add_epi32(t, below), half);  // below is -1 or 0
  };
  for (; i + 4 <= n; i += 4) {
    const float* b = f + 3 * i;  // x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3
    const __m128 a0 = _mm_loadu_ps(b);
    const __m128 a1 = _mm_loadu_ps(b + 4);
    const __m128 a2 = _mm_loadu_ps(b + 8);
    const __m128 x = _mm_shuffle_ps(a0, _mm_shuffle_ps(a1, a2, _MM_SHUFFLE(1, 1, 2, 2)),
                                    _MM_SHUFFLE(2, 0, 3, 0));
    const __m128 y =
        _mm_shuffle_ps(_mm_shuffle_ps(a0, a1, _MM_SHUFFLE(0, 0, 1, 1)),
                       _mm_shuffle_ps(a1, a2, _MM_SHUFFLE(2, 2, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 z =
        _mm_shuffle_ps(_mm_shuffle_ps(a0, a1, _MM_SHUFFLE(1, 1, 2, 2)),
                       _mm_shuffle_ps(a2, a2, _MM_SHUFFLE(3, 3, 0, 0)), _MM_SHUFFLE(2, 0, 2, 0));
    __m128 fx = _mm_mul_ps(x, inv);
    __m128 fy = _mm_mul_ps(y, inv);
    __m128 fz = _mm_mul_ps(z, inv);
    // Ordered comparisons: NaN fails them.
    const __m128 ok = _mm_and_ps(_mm_and_ps(_mm_and_ps(_mm_cmpge_ps(fx, lo), _mm_cmplt_ps(fx, hi)),
                                            _mm_and_ps(_mm_cmpge_ps(fy, lo), _mm_cmplt_ps(fy, hi))),
                                 _mm_and_ps(_mm_cmpge_ps(fz, lo), _mm_cmplt_ps(fz, hi)));
    fx = _mm_and_ps(fx, ok);  // a failed lane is converted as 0
    fy = _mm_and_ps(fy, ok);
    fz = _mm_and_ps(fz, ok);
    const __m128i ix = index(fx);
    const __m128i iy = index(fy);
    const __m128i iz = index(fz);
    const __m128i bad = _mm_xor_si128(_mm_castps_si128(ok), _mm_set1_epi32(-1));
    auto pack = [&](__m128i ux, __m128i uy, __m128i uz, __m128i invalid) {
      return _mm_or_si128(_mm_or_si128(_mm_slli_epi64(ux, 2 * kVoxelIndexBits),
                                       _mm_slli_epi64(uy, kVoxelIndexBits)),
                          _mm_or_si128(uz, invalid));
    };
    const __m128i k01 = pack(_mm_unpacklo_epi32(ix, zero), _mm_unpacklo_epi32(iy, zero),
                             _mm_unpacklo_epi32(iz, zero), _mm_unpacklo_epi32(bad, bad));
    const __m128i k23 = pack(_mm_unpackhi_epi32(ix, zero), _mm_unpackhi_epi32(iy, zero),
                             _mm_unpackhi_epi32(iz, zero), _mm_unpackhi_epi32(bad, bad));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(keys + i), k01);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(keys + i + 2), k23);
  }
#endif
  for (; i < n; ++i) {
    keys[i] = voxelKeyOrInvalid(points[i], inv_leaf);
  }
}

inline std::optional<std::uint64_t> voxelKey(const Vec3f& p, float inv_leaf) {
  const std::uint64_t key = voxelKeyOrInvalid(p, inv_leaf);
  if (key == kInvalidVoxelKey) {
    return std::nullopt;
  }
  return key;
}

}  // namespace burrow::detail
