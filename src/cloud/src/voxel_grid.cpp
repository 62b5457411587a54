#include "burrow/cloud/voxel_grid.hpp"

#include <algorithm>
#include <utility>

#include "voxel_key.hpp"

namespace burrow {
namespace {

constexpr std::size_t kInitialSlots = 1024;  // power of two
constexpr std::size_t kKeyBlock = 256;       // keys computed ahead of the probes (2 KiB)
// A multiply alone mixes the high (x) bits of the key poorly: x-neighbour voxels then cluster
// in the table. One xor-shift before and after the multiply (a short Murmur3 finalizer) spreads
// every axis over the slot bits taken from the top.
inline std::size_t slotOf(std::uint64_t key, unsigned shift) {
  key ^= key >> 33U;
  key *= 0xff51afd7ed558ccdULL;
  key ^= key >> 29U;
  return static_cast<std::size_t>(key >> shift);
}

unsigned log2Exact(std::size_t n) {
  unsigned b = 0;
  while ((std::size_t{1} << b) < n) {
    ++b;
  }
  return b;
}

}  // namespace

VoxelGrid::VoxelGrid(VoxelGridParams params) : params_(params) {
  params_.validate();
  inv_leaf_ = static_cast<float>(1.0 / params_.leaf_size_m);
  slots_.resize(kInitialSlots);
  shift_ = 64U - log2Exact(kInitialSlots);
}

void VoxelGrid::grow() {
  const std::size_t capacity = slots_.size() * 2;
  std::vector<Slot> old(capacity, Slot{});  // new slots have stamp 0 != generation_ (>= 1)
  old.swap(slots_);
  shift_ = 64U - log2Exact(capacity);
  const std::size_t mask = capacity - 1;
  for (const Slot& slot : old) {
    if (slot.stamp != generation_) {
      continue;
    }
    std::size_t s = slotOf(slot.key, shift_);
    while (slots_[s].stamp == generation_) {
      s = (s + 1) & mask;
    }
    slots_[s] = slot;
    order_[slot.voxel] = static_cast<std::uint32_t>(s);
  }
}

void VoxelGrid::filter(const std::vector<Vec3f>& in, std::vector<Vec3f>& out) {
  out.clear();
  order_.clear();
  order_.reserve(in.size());  // untouched capacity costs no memory traffic
  skipped_ = 0;
  if (++generation_ == 0) {  // stamp wrap-around: forget every slot explicitly
    std::fill(slots_.begin(), slots_.end(), Slot{});
    generation_ = 1;
  }
  std::size_t mask = slots_.size() - 1;
  const std::uint32_t gen = generation_;

  // Scans come ring by ring: consecutive points usually share a voxel. A run of them is summed
  // in registers from the slot's sums and stored once: the same additions in the same order as
  // one point at a time, without a store-to-load dependency through the slot per point.
  std::uint64_t last_key = detail::kInvalidVoxelKey - 1;  // neither a valid nor the invalid key
  std::size_t last_slot = 0;
  const bool nearest = params_.nearest_to_origin;
  nearest_.clear();
  std::uint64_t keys[kKeyBlock];
  for (std::size_t b = 0; b < in.size(); b += kKeyBlock) {
    const std::size_t n = std::min(kKeyBlock, in.size() - b);
    const Vec3f* block = in.data() + b;
    detail::voxelKeys(block, n, inv_leaf_, keys);  // four at a time with SSE2
    std::size_t i = 0;
    while (i < n) {
      const std::uint64_t key = keys[i];
      if (key == detail::kInvalidVoxelKey) {
        ++skipped_;
        ++i;
        continue;
      }
      if (key != last_key) {
        last_key = key;
        std::size_t s = slotOf(key, shift_);
        while (true) {
          Slot& slot = slots_[s];
          if (slot.stamp != gen) {  // new voxel: its first point is the run's first point
            const Vec3f& p = block[i];
            const auto voxel = static_cast<std::uint32_t>(order_.size());
            slot = Slot{key, gen, 1, p.x(), p.y(), p.z(), voxel};
            order_.push_back(static_cast<std::uint32_t>(s));
            if (nearest) {
              nearest_.push_back(Nearest{p, p.squaredNorm()});
            }
            ++i;
            if (order_.size() * 2 > slots_.size()) {  // keep the load factor <= 0.5
              grow();
              mask = slots_.size() - 1;
              s = order_[voxel];
            }
            break;
          }
          if (slot.key == key) {
            break;
          }
          s = (s + 1) & mask;
        }
        last_slot = s;
      }
      Slot& slot = slots_[last_slot];
      float sx = slot.sx;
      float sy = slot.sy;
      float sz = slot.sz;
      const std::size_t first = i;
      for (; i < n && keys[i] == key; ++i) {
        sx += block[i].x();
        sy += block[i].y();
        sz += block[i].z();
      }
      slot.sx = sx;
      slot.sy = sy;
      slot.sz = sz;
      slot.count += static_cast<std::uint32_t>(i - first);
      if (nearest) {
        Nearest& best = nearest_[slot.voxel];
        for (std::size_t j = first; j < i; ++j) {
          const float d2 = block[j].squaredNorm();
          if (d2 < best.d2) {
            best = Nearest{block[j], d2};
          }
        }
      }
    }
  }
  const std::uint32_t min_points = params_.min_points;
  for (std::size_t v = 0; v < order_.size(); ++v) {
    const Slot& slot = slots_[order_[v]];
    if (slot.count >= min_points) {
      if (nearest) {
        out.push_back(nearest_[v].p);
      } else {
        const float inv = 1.0F / static_cast<float>(slot.count);
        out.emplace_back(slot.sx * inv, slot.sy * inv, slot.sz * inv);
      }
    }
  }
}

std::vector<Vec3f> voxelFilterBruteForce(const std::vector<Vec3f>& in,
                                         const VoxelGridParams& params) {
  params.validate();
  const auto inv_leaf = static_cast<float>(1.0 / params.leaf_size_m);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;  // (key, input index)
  keyed.reserve(in.size());
  for (std::uint32_t i = 0; i < in.size(); ++i) {
    if (const auto key = detail::voxelKey(in[i], inv_leaf)) {
      keyed.emplace_back(*key, i);
    }
  }
  std::sort(keyed.begin(), keyed.end());  // by key, then by input index

  struct Group {
    std::uint32_t first;
    Vec3f centroid;
  };
  std::vector<Group> groups;
  for (std::size_t b = 0; b < keyed.size();) {
    std::size_t e = b;
    // Same float arithmetic in the same order as VoxelGrid::filter.
    float sx = 0.0F;
    float sy = 0.0F;
    float sz = 0.0F;
    Vec3f best = in[keyed[b].second];
    while (e < keyed.size() && keyed[e].first == keyed[b].first) {
      const Vec3f& p = in[keyed[e].second];
      sx += p.x();
      sy += p.y();
      sz += p.z();
      if (p.squaredNorm() < best.squaredNorm()) {  // input order within a key: first on ties
        best = p;
      }
      ++e;
    }
    if (e - b >= params.min_points) {
      const float inv = 1.0F / static_cast<float>(e - b);
      groups.push_back({keyed[b].second, params.nearest_to_origin
                                             ? best
                                             : Vec3f(sx * inv, sy * inv, sz * inv)});
    }
    b = e;
  }
  std::sort(groups.begin(), groups.end(),
            [](const Group& a, const Group& b) { return a.first < b.first; });
  std::vector<Vec3f> out;
  out.reserve(groups.size());
  for (const Group& g : groups) {
    out.push_back(g.centroid);
  }
  return out;
}

}  // namespace burrow
