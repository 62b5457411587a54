// results.json, index.html and the PNG views are written and well formed.

#include "burrow/scenario/report.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace burrow::scenario {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(Report, WritesJsonHtmlAndPngs) {
  ScenarioEnvironment e;
  e.name = "tiny";
  e.origin = "report_test";
  e.source.kind = EnvironmentSource::Kind::Generator;
  e.source.generator = sim::CorridorParams{2.0, 6.0, 2.5};
  e.timeout_s = 3.0;
  e.lidar.azimuth_steps = 360;
  e.modes = {RunMode::Ground};
  ScenarioEnvironment off = e;
  off.name = "off";
  off.enabled = false;
  Suite suite;
  suite.name = "report_test";
  suite.environments = {e, off};
  const auto runs = prepareRuns(suite);
  const SuiteResult result = runSuite(runs, suite.sim, {.jobs = 1, .on_finished = {}, .make_observer = {}});

  const auto dir = std::filesystem::temp_directory_path() / "burrow_report_test";
  std::filesystem::remove_all(dir);
  writeReport(result, suite, dir);

  const std::string json = slurp(dir / "results.json");
  for (const char* key :
       {"\"name\"", "\"status\"", "\"sim_time_s\"", "\"wall_time_s\"", "\"distance_m\"",
        "\"energy_j\"", "\"min_clearance_m\"", "\"not testing\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  const std::string html = slurp(dir / "index.html");
  EXPECT_NE(html.find("img/tiny_ground_top.png"), std::string::npos);
  EXPECT_NE(html.find("img/tiny_ground_side.png"), std::string::npos);
  for (const char* png : {"img/tiny_ground_top.png", "img/tiny_ground_side.png"}) {
    const std::string bytes = slurp(dir / png);
    ASSERT_GT(bytes.size(), 8U) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
  const std::string table = formatTable(result);
  EXPECT_NE(table.find("tiny"), std::string::npos);
  EXPECT_NE(table.find("not testing"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace burrow::scenario
