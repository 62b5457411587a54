#include <algorithm>
#include <cmath>
#include <vector>

#include "burrow/terrain/plane_fit.hpp"
#include "burrow/terrain/terrain_analyzer.hpp"

namespace burrow::terrain {
namespace {

// Writes a fitted plane into the map layers; z_ref is added back to heights.
void storePlane(const PlaneFit& fit, double z_ref, std::size_t i, TerrainMap& map) {
  const Vec3& n = fit.normal;
  const double nz = std::max(std::abs(n.z()), 1e-3);
  map.plane_z_m[i] = static_cast<float>(fit.heightAt(0.0, 0.0) + z_ref);
  map.plane_dzdx[i] = static_cast<float>(-n.x() / nz);
  map.plane_dzdy[i] = static_cast<float>(-n.y() / nz);
  map.roughness_m2[i] = static_cast<float>(fit.variance_m2);
  map.slope_rad[i] = static_cast<float>(fit.slope_rad);
}

}  // namespace

void FastTerrainAnalyzer::fitCells(std::span<const Vec3f> ground,
                                   std::span<const std::uint32_t> cells,
                                   const TerrainParams& params, TerrainMap& map) const {
  const GridSpec& g = map.grid;
  if (ground.empty() || g.cellCount() == 0) {
    return;
  }
  // Moments with x, y about the grid origin and z about one reference height (double precision
  // leaves ~1e-14 m^2 of cancellation error on a 100 m grid), moved to each cell's centre before
  // its fit.
  const double z_ref = ground.front().z();
  std::vector<PlaneMoments> moments(g.cellCount());
  // The accumulators are fetched ahead: the random access into the moments array is what costs
  // at fine resolutions.
  constexpr std::size_t kAhead = 16;
  const double res = g.resolution_m;
  for (std::size_t k = 0; k < ground.size(); ++k) {
    if (k + kAhead < ground.size()) {
      __builtin_prefetch(&moments[cells[k + kAhead]], 1);
    }
    const Vec3f& p = ground[k];
    moments[cells[k]].add(p.x() - g.origin_x_m, p.y() - g.origin_y_m, p.z() - z_ref);
  }

  const auto radius = static_cast<std::int64_t>(params.neighbourhood_radius_cells);
  const double footprint = static_cast<double>(2 * radius + 1) * g.resolution_m;
  const double min_spread = params.min_planar_spread_fraction * footprint;
  const double min_points = params.min_points_per_cell;
  for (std::uint32_t r = 0; r < g.rows; ++r) {
    for (std::uint32_t c = 0; c < g.cols; ++c) {
      const std::size_t i = g.index(c, r);
      const PlaneMoments& own = moments[i];
      if (own.n == 0.0) {
        continue;
      }
      map.count[i] = static_cast<std::uint32_t>(own.n);
      map.elevation_m[i] = static_cast<float>(own.sz / own.n + z_ref);
      if (radius == 0 && own.n < min_points) {
        continue;
      }
      // Frame of the fit: this cell's centre.
      const Vec3 to_centre(-(c + 0.5) * res, -(r + 0.5) * res, 0.0);
      PlaneMoments window;
      if (radius == 0) {
        window.merge(own, to_centre);
      } else {
        const std::int64_t r0 = std::max<std::int64_t>(0, r - radius);
        const std::int64_t r1 = std::min<std::int64_t>(g.rows - 1, r + radius);
        const std::int64_t c0 = std::max<std::int64_t>(0, c - radius);
        const std::int64_t c1 = std::min<std::int64_t>(g.cols - 1, c + radius);
        for (std::int64_t rr = r0; rr <= r1; ++rr) {
          for (std::int64_t cc = c0; cc <= c1; ++cc) {
            const PlaneMoments& m =
                moments[g.index(static_cast<std::uint32_t>(cc), static_cast<std::uint32_t>(rr))];
            if (m.n > 0.0) {
              window.merge(m, to_centre);
            }
          }
        }
      }
      if (window.n < min_points) {
        continue;
      }
      const auto fit = window.fit();
      if (!fit || fit->minor_spread_m < min_spread) {
        ++map.stats.degenerate_cells;
        continue;
      }
      storePlane(*fit, z_ref, i, map);
    }
  }
}

}  // namespace burrow::terrain
