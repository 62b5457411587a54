#include "burrow/terrain/terrain_report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "burrow/terrain/terrain_analyzer.hpp"
#include "synthetic_ground.hpp"

namespace burrow::terrain {
namespace {

std::filesystem::path freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("burrow_terrain_report_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

bool isPng(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic + 1, 3) == "PNG";
}

TEST(TerrainReport, WritesMapsCsvAndSummary) {
  TerrainParams params;
  params.resolution_m = 0.1;
  auto points =
      test::sampleGround(20000, 0, 2, 0, 1, test::inclinedPlane(deg2rad(15), -1.0), 0.003, 31);
  const auto map = FastTerrainAnalyzer{}.analyze(points, params);
  ASSERT_TRUE(map);
  const auto dir = freshDir("basic");
  const auto files =
      writeTerrainReport(*map, params, {"synthetic", "fast", points.size(), 1.0}, dir);
  ASSERT_TRUE(files) << files.error();
  EXPECT_EQ(files->size(), 7U);
  for (const char* png : {"elevation.png", "roughness.png", "slope.png", "step.png", "class.png"}) {
    EXPECT_TRUE(isPng(dir / png)) << png;
  }
  std::ifstream csv(dir / "grid.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("col,row,x_m,y_m,count,", 0), 0U);
  std::size_t rows = 0;
  std::size_t with_points = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 12) << line;
  }
  for (const auto c : map->count) {
    with_points += c > 0 ? 1 : 0;
  }
  EXPECT_EQ(rows, with_points);

  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["method"], "fast");
  EXPECT_EQ(j["grid"]["cells"].get<std::size_t>(), map->grid.cellCount());
  const auto counts = map->classCounts();
  EXPECT_EQ(j["cells"]["easy"].get<std::size_t>(), counts[1]);
  EXPECT_EQ(j["cells"]["difficult"].get<std::size_t>(), counts[2]);
  EXPECT_EQ(j["cells"]["unknown"].get<std::size_t>(), counts[0]);
  EXPECT_TRUE(j["timings_ms"].contains("analyze"));
  EXPECT_LE(j["ranges"]["slope_deg"]["min"].get<double>(), 15.0);
  EXPECT_GE(j["ranges"]["slope_deg"]["max"].get<double>(), 15.0);
  std::filesystem::remove_all(dir);
}

TEST(TerrainReport, EmptyAndHugeGridsStillDraw) {
  TerrainMap empty;
  empty.reset(GridSpec{});
  const auto dir = freshDir("edge");
  std::filesystem::create_directories(dir);
  EXPECT_TRUE(writeLayerPng(empty, MapLayer::Class, dir / "empty.png"));
  EXPECT_TRUE(isPng(dir / "empty.png"));
  TerrainMap strip;  // 100000 x 2 cells: sampled down to 4096 px
  GridSpec g;
  g.resolution_m = 0.01;
  g.cols = 100000;
  g.rows = 2;
  strip.reset(g);
  EXPECT_TRUE(writeLayerPng(strip, MapLayer::Elevation, dir / "strip.png"));
  EXPECT_TRUE(isPng(dir / "strip.png"));
  EXPECT_FALSE(writeLayerPng(strip, MapLayer::Slope, dir / "no_such_dir" / "x.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace burrow::terrain
