// `burrow terrain INPUT --resolution R --out DIR`: ground traversability maps of a scan
// (thesis chapter 8). The cloud is taken to be in the gravity-aligned frame of the vehicle
// (z up, origin at the vehicle); ground is what lies between --min-z and --max-z.

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "burrow/config/terrain_config.hpp"
#include "burrow/terrain/ransac_terrain_analyzer.hpp"
#include "burrow/terrain/terrain_analyzer.hpp"
#include "burrow/terrain/terrain_report.hpp"
#include "commands.hpp"
#ifdef BURROW_TERRAIN_HAS_IO
#include "burrow/io/point_cloud_io.hpp"
#endif

namespace burrow::apps {
namespace {

struct TerrainOptions {
  std::string input;
  std::string out;
  std::string config;
  std::string method{"fast"};
  double resolution_m{0.0};  // 0: from the config
  double min_z_m{NAN};
  double max_z_m{NAN};
  double window_m{NAN};
  int neighbourhood{-1};
  std::uint64_t max_cells{0};
};

int runTerrain(const TerrainOptions& o) {
  using Clock = std::chrono::steady_clock;
  config::TerrainConfig cfg;
  if (!o.config.empty()) {
    cfg = config::loadTerrainConfigFile(o.config);  // ConfigError -> exit 2 in main
  }
  terrain::TerrainParams& params = cfg.analysis;
  if (o.resolution_m != 0.0) {
    params.resolution_m = o.resolution_m;
  }
  if (!std::isnan(o.min_z_m)) {
    params.ground.min_z_m = o.min_z_m;
  }
  if (!std::isnan(o.max_z_m)) {
    params.ground.max_z_m = o.max_z_m;
  }
  if (!std::isnan(o.window_m)) {
    params.ground.window_half_size_m = o.window_m;
  }
  if (o.neighbourhood >= 0) {
    params.neighbourhood_radius_cells = static_cast<std::uint32_t>(o.neighbourhood);
  }
  if (o.max_cells > 0) {
    params.max_cells = o.max_cells;
  }
  params.validate("terrain");  // ConfigError names the option's field

  std::unique_ptr<terrain::TerrainAnalyzer> analyzer;
  if (o.method == "fast") {
    analyzer = std::make_unique<terrain::FastTerrainAnalyzer>();
  } else if (o.method == "ransac") {
    analyzer = std::make_unique<terrain::RansacTerrainAnalyzer>(cfg.ransac);
  } else {
    fmt::print(stderr, "burrow terrain: --method must be fast or ransac (got '{}')\n", o.method);
    return 2;
  }

#ifdef BURROW_TERRAIN_HAS_IO
  const auto read_start = Clock::now();
  auto cloud = io::readPointCloud(o.input);
  if (!cloud) {
    fmt::print(stderr, "burrow terrain: cannot read {}: {}\n", o.input, cloud.error());
    return 2;
  }
  std::vector<Vec3f> points;
  points.reserve(cloud->size());
  for (const Point& p : cloud->points) {
    points.push_back(p.xyz());
  }
  const double read_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - read_start).count();
#else
  fmt::print(stderr, "burrow terrain: built without burrow::io, cannot read {}\n", o.input);
  return 2;
  std::vector<Vec3f> points;
  const double read_ms = 0.0;
#endif
  if (points.empty()) {
    fmt::print(stderr, "burrow terrain: {} has no points\n", o.input);
    return 2;
  }

  auto map = analyzer->analyze(points, params);
  if (!map) {
    fmt::print(stderr, "burrow terrain: {}: {}\n", o.input, map.error().message);
    return 2;
  }
  if (map->stats.ground_points == 0) {
    fmt::print(stderr,
               "burrow terrain: {}: no ground points: {} points, {} non-finite, {} outside z in "
               "[{}, {}] m{} (the cloud must be gravity-aligned, origin at the vehicle)\n",
               o.input, map->stats.input_points, map->stats.non_finite_points,
               map->stats.out_of_range_points, params.ground.min_z_m, params.ground.max_z_m,
               params.ground.window_half_size_m > 0.0 ? " or outside the window" : "");
    return 2;
  }

  const terrain::ReportInfo info{o.input, std::string(analyzer->name()), points.size(), read_ms};
  const auto files = terrain::writeTerrainReport(*map, params, info, o.out);
  if (!files) {
    fmt::print(stderr, "burrow terrain: {}\n", files.error());
    return 2;
  }
  const auto counts = map->classCounts();
  const auto& g = map->grid;
  fmt::print("{}: {} points, {} ground, {} non-finite\n", o.input, points.size(),
             map->stats.ground_points, map->stats.non_finite_points);
  fmt::print("grid {} x {} cells of {} m ({} cells) from ({:.3f}, {:.3f}) m\n", g.cols, g.rows,
             g.resolution_m, g.cellCount(), g.origin_x_m, g.origin_y_m);
  fmt::print("cells: easy {}, difficult {}, untraversable {}, unknown {}\n", counts[1], counts[2],
             counts[3], counts[0]);
  fmt::print("{} analysis {:.1f} ms (read {:.1f} ms)\n", analyzer->name(), map->stats.total_ms,
             read_ms);
  fmt::print("wrote {} files to {}\n", files->size(), o.out);
  return 0;
}

}  // namespace

void registerTerrainCommand(CLI::App& app, Action& action) {
  auto options = std::make_shared<TerrainOptions>();
  CLI::App* cmd = app.add_subcommand(
      "terrain",
      "Ground traversability maps (elevation, roughness, slope, step, class) of a .pcd/.ply "
      "cloud in the gravity-aligned frame: PNGs, grid.csv, summary.json");
  cmd->add_option("input", options->input, "Point cloud (.pcd or .ply)")->required();
  cmd->add_option("--resolution", options->resolution_m, "Cell size [m] (default: config, 0.05)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", options->out, "Output directory")->required();
  cmd->add_option("--config", options->config, "YAML with `terrain` / `landing` sections")
      ->check(CLI::ExistingFile);
  cmd->add_option("--method", options->method, "fast | ransac (the thesis's reference)");
  cmd->add_option("--min-z", options->min_z_m, "Lowest ground point [m] (default -5)");
  cmd->add_option("--max-z", options->max_z_m, "Highest ground point [m] (default 0)");
  cmd->add_option("--window", options->window_m,
                  "Half size of a square grid around the origin [m] (default: bounding box)");
  cmd->add_option("--neighbourhood", options->neighbourhood,
                  "Fit each cell over (2k+1)^2 cells (fast method)");
  cmd->add_option("--max-cells", options->max_cells, "Largest grid allowed (default 2000000)");
  cmd->callback([options, &action] { action = [options] { return runTerrain(*options); }; });
}

}  // namespace burrow::apps
