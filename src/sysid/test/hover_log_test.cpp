// Parsing hover logs: good files in their variants, and every malformed kind names file, line,
// column and value.
#include "burrow/sysid/hover_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace burrow::sysid {
namespace {

std::expected<HoverLog, std::string> parse(const std::string& text,
                                           const HoverLogColumns& columns = {}) {
  std::istringstream in(text);
  return parseHoverLogCsv(in, "hover.csv", columns);
}

void expectError(const std::string& text, const std::string& fragment,
                 const HoverLogColumns& columns = {}) {
  const auto log = parse(text, columns);
  ASSERT_FALSE(log.has_value()) << text;
  EXPECT_NE(log.error().find(fragment), std::string::npos) << log.error();
}

TEST(HoverLog, ParsesColumnsInAnyOrderAndIgnoresOthers) {
  const auto log = parse(
      "# a comment\n"
      "altitude_m, extra ,time_s,thrust\n"
      "1.0,x,0.0,0.62\n"
      "\n"
      "1.01,y,0.1,+0.64\r\n");
  ASSERT_TRUE(log.has_value()) << log.error();
  ASSERT_EQ(log->samples.size(), 2U);
  EXPECT_FALSE(log->has_vertical_velocity);
  EXPECT_DOUBLE_EQ(log->samples[1].time_s, 0.1);
  EXPECT_DOUBLE_EQ(log->samples[1].thrust_command, 0.64);
  EXPECT_DOUBLE_EQ(log->samples[1].altitude_m, 1.01);
  EXPECT_TRUE(std::isnan(log->samples[0].vertical_velocity_mps));
  EXPECT_EQ(log->source, "hover.csv");
}

TEST(HoverLog, ReadsTheVerticalVelocityAndRenamedColumnsWithATimeScale) {
  const HoverLogColumns c{"%time", "field.thrust", "z", "vz", 1e-9};
  const auto log = parse("%time,field.thrust,z,vz\n1000000000,0.5,1,0.01\n1500000000,0.5,1,0\n", c);
  ASSERT_TRUE(log.has_value()) << log.error();
  EXPECT_TRUE(log->has_vertical_velocity);
  EXPECT_DOUBLE_EQ(log->samples[0].time_s, 1.0);
  EXPECT_DOUBLE_EQ(log->samples[1].time_s, 1.5);
  EXPECT_DOUBLE_EQ(log->samples[0].vertical_velocity_mps, 0.01);
}

TEST(HoverLog, WriteThenParseRoundTrips) {
  HoverLog log;
  log.has_vertical_velocity = true;
  log.samples = {{0.0, 0.6, 1.0, 0.0}, {0.02, 0.61, 1.001, 0.05}};
  std::ostringstream out;
  writeHoverLogCsv(out, log);
  const auto back = parse(out.str());
  ASSERT_TRUE(back.has_value()) << back.error();
  ASSERT_EQ(back->samples.size(), 2U);
  EXPECT_TRUE(back->has_vertical_velocity);
  EXPECT_NEAR(back->samples[1].thrust_command, 0.61, 1e-9);
  EXPECT_NEAR(back->samples[1].vertical_velocity_mps, 0.05, 1e-9);
}

TEST(HoverLog, MalformedLogsAreErrorsNamingLineColumnAndValue) {
  expectError("", "hover.csv: empty");
  expectError("# only a comment\n\n", "hover.csv: empty");
  expectError("time_s,thrust\n0,0.5\n", "hover.csv:1: header: no column 'altitude_m'");
  expectError("time_s,thrust,altitude_m\n", "hover.csv:1: no samples");
  expectError("time_s,thrust,altitude_m\n0,0.5,1\n0.1,nan,1\n",
              "hover.csv:3: column 'thrust': expected a finite number (got 'nan')");
  expectError("time_s,thrust,altitude_m\n0,0.5,abc\n",
              "hover.csv:2: column 'altitude_m': expected a finite number (got 'abc')");
  expectError("time_s,thrust,altitude_m\n0,0.5,\n",
              "hover.csv:2: column 'altitude_m': expected a finite number (got '')");
  expectError("time_s,thrust,altitude_m\n0,0.5,1e999\n", "column 'altitude_m'");
  expectError("time_s,thrust,altitude_m\n0,0.5\n", "hover.csv:2: expected at least 3 fields");
  expectError("time_s,thrust,altitude_m\n0,1.5,1\n",
              "hover.csv:2: column 'thrust': a normalised thrust command must be in [0, 1] "
              "(got '1.5')");
  expectError("time_s,thrust,altitude_m\n0,-0.1,1\n", "must be in [0, 1]");
  expectError("time_s,thrust,altitude_m\n0,0.5,1\n0,0.5,1\n",
              "hover.csv:3: column 'time_s': time must increase");
  expectError("time_s,thrust,altitude_m,vz_mps\n0,0.5,1,inf\n",
              "hover.csv:2: column 'vz_mps': expected a finite number (got 'inf')");
  HoverLogColumns bad_scale;
  bad_scale.time_scale = 0.0;
  expectError("time_s,thrust,altitude_m\n0,0.5,1\n", "time scale must be > 0", bad_scale);
}

TEST(HoverLog, AMissingFileIsAnError) {
  const auto log = readHoverLogCsv("/nonexistent/hover.csv");
  ASSERT_FALSE(log.has_value());
  EXPECT_EQ(log.error(), "/nonexistent/hover.csv: cannot open the file");
}

}  // namespace
}  // namespace burrow::sysid
