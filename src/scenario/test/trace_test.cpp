// The per-cycle decision trace: one CSV row per planning cycle, consistent with the run.

#include "burrow/scenario/trace.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace burrow::scenario {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  out.push_back(field);
  return out;
}

TEST(CycleTrace, OneRowPerPlanningCycleConsistentWithTheRun) {
  ScenarioEnvironment e;
  e.name = "trace";
  e.origin = "trace_test";
  e.source.kind = EnvironmentSource::Kind::Generator;
  sim::CorridorParams p;
  p.width_m = 2.0;
  p.length_m = 6.0;
  e.source.generator = p;
  e.timeout_s = 10.0;
  e.success_margin_m = 1.0;
  e.lidar.azimuth_steps = 360;
  e.modes = {RunMode::Ground};
  Suite s;
  s.name = "trace_test";
  s.seed = 3;
  s.environments = {e};
  const auto runs = prepareRuns(s);
  ASSERT_EQ(runs.size(), 1U);

  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "burrow_trace_test.csv";
  RunResult result;
  {
    CycleTraceWriter writer(path);
    result = runOne(runs[0], s.sim, &writer);
  }
  ASSERT_EQ(result.status, Status::Successful) << result.reason;

  std::ifstream in(path);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, CycleTraceWriter::header());
  const std::vector<std::string> columns = splitCsv(line);
  auto col = [&](const std::string& name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    EXPECT_NE(it, columns.end()) << name;
    return static_cast<std::size_t>(it - columns.begin());
  };
  const std::size_t t_col = col("t_s");
  const std::size_t x_col = col("x_m");
  const std::size_t status_col = col("status");
  const std::size_t free_col = col("free");
  const std::size_t sel_col = col("selected");

  std::size_t rows = 0;
  double last_t = -1.0;
  double last_x = 0.0;
  std::size_t running_with_selection = 0;
  while (std::getline(in, line)) {
    const auto f = splitCsv(line);
    ASSERT_EQ(f.size(), columns.size()) << line;
    const double t = std::stod(f[t_col]);
    EXPECT_GT(t, last_t);
    last_t = t;
    last_x = std::stod(f[x_col]);
    const std::string& status = f[status_col];
    EXPECT_TRUE(status == "running" || status == "waiting" || status == "stuck") << status;
    if (status == "running") {
      EXPECT_FALSE(f[sel_col].empty());
      EXPECT_GT(std::stoul(f[free_col]), 0U) << "a free corridor has free primitives";
      ++running_with_selection;
    }
    ++rows;
  }
  EXPECT_EQ(rows, result.planner_cycles);
  EXPECT_GT(running_with_selection, rows / 2);
  EXPECT_LE(last_t, result.sim_time_s + 1e-6);
  ASSERT_FALSE(result.trajectory.empty());
  EXPECT_GT(last_x, result.trajectory.front().position.x() + 1.5)
      << "the vehicle moved along the corridor";
  EXPECT_NEAR(last_x, result.trajectory.back().position.x(), 0.2)
      << "the last cycle is within one LIDAR period of the end";
  std::filesystem::remove(path);
}

TEST(CycleTrace, UnwritablePathThrowsNamingIt) {
  try {
    CycleTraceWriter writer("/nonexistent_dir_for_burrow/trace.csv");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_for_burrow/trace.csv"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace burrow::scenario
