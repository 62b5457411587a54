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

/// atan2 within ~1e-7 rad (float), monotone, with std::atan2's signs at +-pi and zero: the
/// filter orders points by azimuth and fits lines over a few 0.2 deg steps, and libm's atan2f
/// was a tenth of its time. Polynomial: Abramowitz & Stegun 4.4.49 (|error| <= 2e-8 on [0, 1]).
float fastAtan2(float y, float x) {
  const float ax = std::abs(x);
  const float ay = std::abs(y);
  if (!(ax > 0.0F || ay > 0.0F)) {
    return std::atan2(y, x);
  }
  const bool swap = ay > ax;
  const float t = swap ? ax / ay : ay / ax;  // in [0, 1]
  const float t2 = t * t;
  float r = -0.0040540580F;
  r = r * t2 + 0.0218612288F;
  r = r * t2 - 0.0559098861F;
  r = r * t2 + 0.0964200441F;
  r = r * t2 - 0.1390853351F;
  r = r * t2 + 0.1994653599F;
  r = r * t2 - 0.3332985605F;
  r = r * t2 + 0.9999993329F;
  r *= t;
  constexpr float kHalfPi = 1.57079632679F;
  constexpr float kPi = 3.14159265359F;
  if (swap) {
    r = kHalfPi - r;
  }
  if (x < 0.0F) {
    r = kPi - r;
  }
  return std::signbit(y) ? -r : r;
}

bool isPair(ReturnType a, ReturnType b) {
  return (a == ReturnType::Strongest && b == ReturnType::Last) ||
         (a == ReturnType::Last && b == ReturnType::Strongest);
}

/// Insertion sort of [first, last) that gives up after `budget` element moves (then the range
/// is a permutation of the input, partly sorted). Linear on nearly sorted input.
template <typename It, typename Less>
bool insertionSortWithin(It first, It last, Less less, std::size_t budget) {
  std::size_t moves = 0;
  for (It i = first + (first == last ? 0 : 1); i < last; ++i) {
    const auto value = *i;
    It j = i;
    while (j > first && less(value, *(j - 1))) {
      *j = *(j - 1);
      --j;
      if (++moves > budget) {
        *j = value;
        return false;
      }
    }
    *j = value;
  }
  return true;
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
  const auto kd = static_cast<double>(k);
  // Sliding sums of the window, O(1) per window instead of O(k). Values are taken relative to a
  // reference sample that is reset (and the sums recomputed exactly) every kRebase windows, so
  // the sums stay small and round-off neither cancels nor accumulates.
  constexpr std::size_t kRebase = 64;
  double a_ref = 0.0;
  double r_ref = 0.0;
  double sa = 0.0;
  double sr = 0.0;
  double saa_raw = 0.0;
  double sar_raw = 0.0;
  double srr_raw = 0.0;
  for (std::size_t c = 0; c < windows; ++c) {
    if (c % kRebase == 0) {
      a_ref = seq_azimuth_[c];
      r_ref = seq_range_[c];
      sa = sr = saa_raw = sar_raw = srr_raw = 0.0;
      for (std::size_t j = c; j < c + k; ++j) {
        const double da = seq_azimuth_[j] - a_ref;
        const double dr = seq_range_[j] - r_ref;
        sa += da;
        sr += dr;
        saa_raw += da * da;
        sar_raw += da * dr;
        srr_raw += dr * dr;
      }
    } else {
      const double da_out = seq_azimuth_[c - 1] - a_ref;
      const double dr_out = seq_range_[c - 1] - r_ref;
      const double da_in = seq_azimuth_[c + k - 1] - a_ref;
      const double dr_in = seq_range_[c + k - 1] - r_ref;
      sa += da_in - da_out;
      sr += dr_in - dr_out;
      saa_raw += da_in * da_in - da_out * da_out;
      sar_raw += da_in * dr_in - da_out * dr_out;
      srr_raw += dr_in * dr_in - dr_out * dr_out;
    }
    // Window [c, c + k): least-squares line range = r0 + slope * azimuth, residual variance.
    const double saa = std::max(0.0, saa_raw - sa * sa / kd);
    const double sar = sar_raw - sa * sr / kd;
    const double srr = std::max(0.0, srr_raw - sr * sr / kd);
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
    azimuth_[i] = fastAtan2(p.y, p.x);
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
    // Range noise makes the two returns of one firing differ in azimuth by an ulp or so, which
    // leaves the ring nearly sorted: an insertion sort with a budget of a few moves per point.
    // The order by (azimuth, index) is total, so every path gives the same permutation.
    if (!std::is_sorted(first, last, by_azimuth)) {
      const auto descent = std::is_sorted_until(first, last, by_azimuth);
      const auto count = static_cast<std::size_t>(last - first);
      if (std::is_sorted(descent, last, by_azimuth) && !by_azimuth(*first, *(last - 1))) {
        std::rotate(first, descent, last);
      } else if (!insertionSortWithin(first, last, by_azimuth, 2 * count + 64)) {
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
