#include "burrow/terrain/terrain_analyzer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "burrow/core/error.hpp"

namespace burrow::terrain {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string describeTooLarge(double cols, double rows, double resolution, std::uint64_t max_cells) {
  std::ostringstream out;
  out << "the ground spans " << cols * resolution << " m x " << rows * resolution
      << " m: at resolution " << resolution << " m that is " << cols << " x " << rows << " = "
      << cols * rows << " cells, above max_cells " << max_cells
      << " (coarsen the resolution, set ground.window_half_size_m or raise max_cells)";
  return out.str();
}

}  // namespace

std::expected<TerrainMap, TerrainError> TerrainAnalyzer::analyze(
    std::span<const Vec3f> points, const TerrainParams& params) const {
  try {
    params.validate();
  } catch (const ConfigError& e) {
    return std::unexpected(TerrainError{TerrainErrorCode::InvalidParams, e.what()});
  }
  const double res = params.resolution_m;
  GridSpec grid;
  grid.resolution_m = res;
  const double half = params.ground.window_half_size_m;
  if (half > 0.0) {
    const double cells_per_side = std::ceil(2.0 * half / res);
    if (cells_per_side * cells_per_side > static_cast<double>(params.max_cells)) {
      return std::unexpected(
          TerrainError{TerrainErrorCode::GridTooLarge,
                       describeTooLarge(cells_per_side, cells_per_side, res, params.max_cells)});
    }
    grid.cols = grid.rows = static_cast<std::uint32_t>(cells_per_side);
    grid.origin_x_m = grid.origin_y_m = -0.5 * cells_per_side * res;
    return analyze(points, params, grid);
  }

  // Bounding box of the ground points decides the grid; nothing is allocated before the check.
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = min_x;
  double max_x = -min_x;
  double max_y = -min_x;
  for (const Vec3f& p : points) {
    if (!p.allFinite() || p.z() < params.ground.min_z_m || p.z() > params.ground.max_z_m) {
      continue;
    }
    min_x = std::min<double>(min_x, p.x());
    max_x = std::max<double>(max_x, p.x());
    min_y = std::min<double>(min_y, p.y());
    max_y = std::max<double>(max_y, p.y());
  }
  if (min_x <= max_x) {
    const double cols = std::floor((max_x - min_x) / res) + 1.0;
    const double rows = std::floor((max_y - min_y) / res) + 1.0;
    if (!(cols * rows <= static_cast<double>(params.max_cells))) {
      return std::unexpected(TerrainError{TerrainErrorCode::GridTooLarge,
                                          describeTooLarge(cols, rows, res, params.max_cells)});
    }
    grid.origin_x_m = min_x;
    grid.origin_y_m = min_y;
    grid.cols = static_cast<std::uint32_t>(cols);
    grid.rows = static_cast<std::uint32_t>(rows);
  }
  return analyze(points, params, grid);
}

std::expected<TerrainMap, TerrainError> TerrainAnalyzer::analyze(std::span<const Vec3f> points,
                                                                 const TerrainParams& params,
                                                                 const GridSpec& grid) const {
  const auto start = Clock::now();
  try {
    params.validate();
  } catch (const ConfigError& e) {
    return std::unexpected(TerrainError{TerrainErrorCode::InvalidParams, e.what()});
  }
  if (!(grid.resolution_m > 0.0) || !std::isfinite(grid.origin_x_m) ||
      !std::isfinite(grid.origin_y_m)) {
    return std::unexpected(TerrainError{TerrainErrorCode::InvalidParams,
                                        "grid: resolution must be > 0, origin finite"});
  }
  if (grid.cellCount() > params.max_cells || grid.cellCount() >= 0xFFFFFFFFULL) {
    return std::unexpected(
        TerrainError{TerrainErrorCode::GridTooLarge,
                     describeTooLarge(grid.cols, grid.rows, grid.resolution_m, params.max_cells)});
  }

  TerrainMap map;
  map.reset(grid);
  map.thresholds = params.thresholds();
  map.stats.input_points = points.size();
  std::vector<Vec3f> ground;
  std::vector<std::uint32_t> cells;
  ground.reserve(points.size());
  cells.reserve(points.size());
  std::uint32_t col = 0;
  std::uint32_t row = 0;
  const double inv_res = 1.0 / grid.resolution_m;
  for (const Vec3f& p : points) {
    if (!p.allFinite()) {
      ++map.stats.non_finite_points;
    } else if (p.z() < params.ground.min_z_m || p.z() > params.ground.max_z_m ||
               !grid.locate(p.x(), p.y(), inv_res, col, row)) {
      ++map.stats.out_of_range_points;
    } else {
      ground.push_back(p);
      cells.push_back(static_cast<std::uint32_t>(grid.index(col, row)));
    }
  }
  map.stats.ground_points = ground.size();
  map.stats.select_ms = msSince(start);

  const auto fit_start = Clock::now();
  fitCells(ground, cells, params, map);
  map.stats.fit_ms = msSince(fit_start);

  const auto classify_start = Clock::now();
  classifyCells(params, map);
  map.stats.classify_ms = msSince(classify_start);
  map.stats.total_ms = msSince(start);
  return map;
}

void classifyCells(const TerrainParams& params, TerrainMap& map) {
  const GridSpec& g = map.grid;
  const ClassThresholds t = params.thresholds();
  map.thresholds = t;
  const double half = 0.5 * g.resolution_m;
  // Plane heights of two neighbours at their shared edge: equal on a continuous slope, so only a
  // real discontinuity counts as a step (neighbouring mean heights would not tell them apart).
  auto edgeStep = [&](std::size_t a, std::size_t b, const std::vector<float>& gradient) {
    const double za = map.plane_z_m[a] + gradient[a] * half;
    const double zb = map.plane_z_m[b] - gradient[b] * half;
    return static_cast<float>(std::abs(za - zb));
  };
  for (std::uint32_t row = 0; row < g.rows; ++row) {
    for (std::uint32_t col = 0; col < g.cols; ++col) {
      const std::size_t i = g.index(col, row);
      if (!map.hasPlane(i)) {
        continue;
      }
      if (col + 1 < g.cols && map.hasPlane(i + 1)) {
        const float s = edgeStep(i, i + 1, map.plane_dzdx);
        map.step_m[i] = std::isnan(map.step_m[i]) ? s : std::max(map.step_m[i], s);
        map.step_m[i + 1] = std::isnan(map.step_m[i + 1]) ? s : std::max(map.step_m[i + 1], s);
      }
      const std::size_t up = i + g.cols;
      if (row + 1 < g.rows && map.hasPlane(up)) {
        const float s = edgeStep(i, up, map.plane_dzdy);
        map.step_m[i] = std::isnan(map.step_m[i]) ? s : std::max(map.step_m[i], s);
        map.step_m[up] = std::isnan(map.step_m[up]) ? s : std::max(map.step_m[up], s);
      }
    }
  }

  auto excess = [](double value, double easy, double max) {
    return max > easy ? std::clamp((value - easy) / (max - easy), 0.0, 1.0) : 1.0;
  };
  for (std::size_t i = 0; i < g.cellCount(); ++i) {
    if (!map.hasPlane(i)) {
      map.cls[i] = TerrainClass::Unknown;
      map.cost[i] = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    const double slope = map.slope_rad[i];
    const double rough = std::sqrt(std::max(0.0F, map.roughness_m2[i]));
    const double step = std::isnan(map.step_m[i]) ? 0.0 : map.step_m[i];
    if (slope > t.max_slope_rad || rough > t.max_roughness_m || step > t.max_step_m) {
      map.cls[i] = TerrainClass::Untraversable;
      map.cost[i] = kUntraversableCost;
    } else if (slope <= t.easy_max_slope_rad && rough <= t.easy_max_roughness_m &&
               step <= t.easy_max_step_m) {
      map.cls[i] = TerrainClass::Easy;
      map.cost[i] = 0.0F;
    } else {
      map.cls[i] = TerrainClass::Difficult;
      const double c = std::max({excess(slope, t.easy_max_slope_rad, t.max_slope_rad),
                                 excess(rough, t.easy_max_roughness_m, t.max_roughness_m),
                                 excess(step, t.easy_max_step_m, t.max_step_m)});
      map.cost[i] = static_cast<float>(std::max(c, 1e-3));
    }
  }
}

}  // namespace burrow::terrain
