#include "burrow/cloud/dust_filter.hpp"

#include <algorithm>
#include <cmath>

namespace burrow {
namespace {

enum Flag : std::uint8_t {
  kSkip = 1U << 0,             // non-finite: never touched
  kPairedLast = 1U << 1,       // Last return of a dual firing: always kept
  kPairedStrongest = 1U << 2,  // Strongest return of a dual firing
  kSuspect = 1U << 3,          // ... and nearer than its Last by > dual_min_separation_m
  kRemove = 1U << 4,
};

// Both returns of one firing share the azimuth up to float rounding; VLP-16 steps are >= 1.7e-3.
constexpr float kPairAzimuthTolerance = 5e-4F;

bool isPair(ReturnType a, ReturnType b) {
  return (a == ReturnType::Strongest && b == ReturnType::Last) ||
         (a == ReturnType::Last && b == ReturnType::Strongest);
}

}  // namespace

DustFilter::DustFilter(DustFilterParams params) : params_(params) { params_.validate(); }

void DustFilter::scoreSequence() {
  const std::size_t m = seq_.size();
  if (m < 3) {
    for (const std::uint32_t i : seq_) {
      centred_var_[i] = 0.0F;
      eroded_var_[i] = 0.0F;
    }
    return;
  }
  const std::size_t w = std::min<std::size_t>(params_.half_window, (m - 1) / 2);
  const std::size_t k = 2 * w + 1;
  const std::size_t windows = m - 2 * w;
  // Gather once: the cloud is indexed in arbitrary order, the windows walk the sequence.
  seq_azimuth_.resize(m);
  seq_range_.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    seq_azimuth_[j] = azimuth_[seq_[j]];
    seq_range_[j] = range_[seq_[j]];
  }
  window_var_.resize(windows);
  const auto inv_k = 1.0 / static_cast<double>(k);
  for (std::size_t c = 0; c < windows; ++c) {
    // Window [c, c + k): least-squares line range = r0 + slope * azimuth, residual variance.
    const float* az = seq_azimuth_.data() + c;
    const float* rg = seq_range_.data() + c;
    double ma = 0.0;
    double mr = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
      ma += az[j];
      mr += rg[j];
    }
    ma *= inv_k;
    mr *= inv_k;
    double saa = 0.0;
    double sar = 0.0;
    double srr = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
      const double da = az[j] - ma;
      const double dr = rg[j] - mr;
      saa += da * da;
      sar += da * dr;
      srr += dr * dr;
    }
    double var = 0.0;
    if (saa > 1e-18) {
      var = std::max(0.0, srr - sar * sar / saa) / static_cast<double>(k - 2);
    } else {
      var = srr / static_cast<double>(k - 1);
    }
    window_var_[c] = static_cast<float>(var);
  }
  // Element i is the centre of window i - w; it lies in windows [i - 2w, i] (clamped).
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t lo = i >= 2 * w ? i - 2 * w : 0;
    const std::size_t hi = std::min(i, windows - 1);
    float eroded = window_var_[lo];
    for (std::size_t c = lo + 1; c <= hi; ++c) {
      eroded = std::min(eroded, window_var_[c]);
    }
    const std::size_t centre = std::clamp(i, w, m - 1 - w) - w;
    centred_var_[seq_[i]] = window_var_[centre];
    eroded_var_[seq_[i]] = eroded;
  }
}

std::size_t DustFilter::apply(std::vector<Point>& points) {
  if (!params_.enabled || points.empty()) {
    return 0;
  }
  const std::size_t n = points.size();
  range_.resize(n);
  azimuth_.resize(n);
  centred_var_.resize(n);
  eroded_var_.resize(n);
  remove_.assign(n, 0);

  std::uint32_t max_ring = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      remove_[i] = kSkip;
      continue;
    }
    range_[i] = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    azimuth_[i] = std::atan2(p.y, p.x);
    max_ring = std::max<std::uint32_t>(max_ring, p.ring);
  }

  // Counting sort by ring (stable), then by azimuth within each ring.
  ring_start_.assign(max_ring + 2, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if ((remove_[i] & kSkip) == 0) {
      ++ring_start_[points[i].ring + 1];
    }
  }
  for (std::size_t r = 1; r < ring_start_.size(); ++r) {
    ring_start_[r] += ring_start_[r - 1];
  }
  order_.resize(ring_start_.back());
  {
    // ring_start_[r] is reused as the write cursor of ring r - 1 below, so copy the starts.
    seq_.assign(ring_start_.begin(), ring_start_.end());
    for (std::uint32_t i = 0; i < n; ++i) {
      if ((remove_[i] & kSkip) == 0) {
        order_[seq_[points[i].ring]++] = i;
      }
    }
  }

  const auto by_azimuth = [this](std::uint32_t a, std::uint32_t b) {
    return azimuth_[a] < azimuth_[b] || (azimuth_[a] == azimuth_[b] && a < b);
  };
  const auto threshold = static_cast<float>(params_.variance_threshold_m2);
  const auto max_range = static_cast<float>(params_.max_dust_range_m);
  const auto separation = static_cast<float>(params_.dual_min_separation_m);

  for (std::size_t r = 0; r + 1 < ring_start_.size(); ++r) {
    const auto first = order_.begin() + ring_start_[r];
    const auto last = order_.begin() + ring_start_[r + 1];
    if (last - first < 1) {
      continue;
    }
    // Drivers emit rings in azimuth order, usually rotated once across +-pi: avoid a full sort.
    if (!std::is_sorted(first, last, by_azimuth)) {
      const auto descent = std::is_sorted_until(first, last, by_azimuth);
      if (std::is_sorted(descent, last, by_azimuth) && !by_azimuth(*first, *(last - 1))) {
        std::rotate(first, descent, last);
      } else {
        sort_scratch_.clear();
        for (auto it = first; it != last; ++it) {
          sort_scratch_.emplace_back(azimuth_[*it], *it);
        }
        std::sort(sort_scratch_.begin(), sort_scratch_.end());
        auto out = first;
        for (const auto& [az, idx] : sort_scratch_) {
          *out++ = idx;
        }
      }
    }

    bool any_pair = false;
    if (params_.dual_return) {
      for (auto it = first; it + 1 < last; ++it) {
        const std::uint32_t a = *it;
        const std::uint32_t b = *(it + 1);
        if (std::abs(azimuth_[a] - azimuth_[b]) < kPairAzimuthTolerance &&
            isPair(points[a].return_type, points[b].return_type)) {
          const std::uint32_t s = points[a].return_type == ReturnType::Strongest ? a : b;
          const std::uint32_t l = s == a ? b : a;
          remove_[l] |= kPairedLast;
          remove_[s] |= kPairedStrongest;
          if (range_[l] - range_[s] > separation) {
            remove_[s] |= kSuspect;
          }
          any_pair = true;
          ++it;
        }
      }
    }

    // Nearest return per firing first; the farthest sequence then overwrites the shared points.
    if (any_pair) {
      seq_.clear();
      for (auto it = first; it != last; ++it) {
        if ((remove_[*it] & kPairedLast) == 0) {
          seq_.push_back(*it);
        }
      }
      // An opaque object never returns twice; a split firing is a semi-transparent medium or an
      // edge. Edges give isolated split firings, a dust volume gives runs of them: a suspect
      // whose ring neighbours are mostly suspects too is dust whatever its range variance.
      if (params_.dual_neighbour_fraction <= 1.0) {
        const auto k = static_cast<std::ptrdiff_t>(params_.half_window);
        const auto m = static_cast<std::ptrdiff_t>(seq_.size());
        for (std::ptrdiff_t j = 0; j < m; ++j) {
          if ((remove_[seq_[j]] & kSuspect) == 0) {
            continue;
          }
          const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, j - k);
          const std::ptrdiff_t hi = std::min<std::ptrdiff_t>(m - 1, j + k);
          std::ptrdiff_t suspects = 0;
          for (std::ptrdiff_t q = lo; q <= hi; ++q) {
            suspects += (remove_[seq_[q]] & kSuspect) != 0 ? 1 : 0;
          }
          if (static_cast<double>(suspects) >= params_.dual_neighbour_fraction * static_cast<double>(hi - lo + 1) &&
              range_[seq_[j]] <= max_range) {
            remove_[seq_[j]] |= kRemove;
          }
        }
      }
      scoreSequence();
    }
    seq_.clear();
    for (auto it = first; it != last; ++it) {
      if ((remove_[*it] & kPairedStrongest) == 0) {
        seq_.push_back(*it);
      }
    }
    scoreSequence();

    for (auto it = first; it != last; ++it) {
      const std::uint32_t i = *it;
      const std::uint8_t flags = remove_[i];
      if ((flags & kPairedLast) != 0 || range_[i] > max_range) {
        continue;
      }
      const float score = (flags & kSuspect) != 0 ? centred_var_[i] : eroded_var_[i];
      if (score > threshold) {
        remove_[i] |= kRemove;
      }
    }

    if (params_.majority_fraction <= 1.0) {
      const auto k = static_cast<std::ptrdiff_t>(params_.half_window);
      const auto m = static_cast<std::ptrdiff_t>(seq_.size());
      majority_.assign(seq_.size(), 0);
      for (std::ptrdiff_t j = 0; j < m; ++j) {
        const std::uint32_t i = seq_[j];
        if ((remove_[i] & (kRemove | kPairedLast)) != 0 || range_[i] > max_range) {
          continue;
        }
        const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, j - k);
        const std::ptrdiff_t hi = std::min<std::ptrdiff_t>(m - 1, j + k);
        std::ptrdiff_t flagged = 0;
        for (std::ptrdiff_t q = lo; q <= hi; ++q) {
          flagged += (q != j && (remove_[seq_[q]] & kRemove) != 0) ? 1 : 0;
        }
        const auto others = static_cast<double>(hi - lo);
        if (others > 0.0 && static_cast<double>(flagged) >= params_.majority_fraction * others) {
          majority_[j] = 1;
        }
      }
      for (std::ptrdiff_t j = 0; j < m; ++j) {
        if (majority_[j] != 0) {
          remove_[seq_[j]] |= kRemove;
        }
      }
    }
  }

  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if ((remove_[i] & kRemove) == 0) {
      points[kept++] = points[i];
    }
  }
  const std::size_t removed = n - kept;
  points.resize(kept);
  return removed;
}

}  // namespace burrow
