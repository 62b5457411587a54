#include "burrow/config/yaml_node.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace burrow::config {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return {};
}

TEST(YamlNode, ReadsTypedValuesAndKeepsDefaults) {
  const auto root = YamlNode::loadString("a: 1.5\nb: 3\nc: true\nd: hello\nv: [1, 2, 3]\n", "t.yaml");
  double a = 0.0;
  int b = 0;
  bool c = false;
  std::string d;
  Vec3 v = Vec3::Zero();
  double missing = 7.0;
  root.read("a", a);
  root.read("b", b);
  root.read("c", c);
  root.read("d", d);
  root.read("v", v);
  root.read("missing", missing);
  EXPECT_DOUBLE_EQ(a, 1.5);
  EXPECT_EQ(b, 3);
  EXPECT_TRUE(c);
  EXPECT_EQ(d, "hello");
  EXPECT_EQ(v, Vec3(1, 2, 3));
  EXPECT_DOUBLE_EQ(missing, 7.0);
}

TEST(YamlNode, ErrorNamesFileLineKeyAndValue) {
  const auto root = YamlNode::loadString("planner:\n  horizon_m: abc\n", "planner.yaml");
  double h = 0.0;
  const std::string msg = errorOf([&] { root.child("planner").read("horizon_m", h); });
  EXPECT_NE(msg.find("planner.yaml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("planner.horizon_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("abc"), std::string::npos) << msg;
}

TEST(YamlNode, RejectsNonFiniteAndOutOfRange) {
  const auto root = YamlNode::loadString("x: .nan\ny: -1\nz: 1e400\n", "f.yaml");
  double x = 0.0;
  std::uint32_t y = 0;
  double z = 0.0;
  EXPECT_THROW(root.read("x", x), ConfigError);
  EXPECT_THROW(root.read("y", y), ConfigError);
  EXPECT_THROW(root.read("z", z), ConfigError);
}

TEST(YamlNode, SyntaxErrorHasLine) {
  const std::string msg = errorOf([] { YamlNode::loadString("a: 1\nb: [1, 2\n", "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml:"), std::string::npos) << msg;
}

TEST(YamlNode, MissingFileIsConfigError) {
  const std::string msg = errorOf([] { YamlNode::loadFile("/nonexistent/burrow.yaml"); });
  EXPECT_NE(msg.find("/nonexistent/burrow.yaml"), std::string::npos);
}

TEST(YamlNode, UnknownKeysAreRejected) {
  const auto root = YamlNode::loadString("horizon_m: 1\nhorizn_m: 2\n", "k.yaml");
  const std::string msg = errorOf([&] { root.rejectUnknownKeys({"horizon_m"}); });
  EXPECT_NE(msg.find("horizn_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("k.yaml:2"), std::string::npos) << msg;
}

TEST(YamlNode, DegreesAreConverted) {
  const auto root = YamlNode::loadString("fov_deg: 90\n");
  double r = 0.0;
  root.readDegrees("fov_deg", r);
  EXPECT_NEAR(r, std::numbers::pi / 2.0, 1e-12);
}

TEST(YamlNode, WrongShapesAreErrorsNotCrashes) {
  const auto root = YamlNode::loadString("a: [1, 2]\nb: {c: 1}\nv: [1, 2]\n", "s.yaml");
  double a = 0.0;
  std::string b;
  Vec3 v;
  EXPECT_THROW(root.read("a", a), ConfigError);
  EXPECT_THROW(root.read("b", b), ConfigError);
  EXPECT_THROW(root.read("v", v), ConfigError);
  EXPECT_THROW((void)root.child("zzz"), ConfigError);
  EXPECT_THROW((void)root.child("a").keys(), ConfigError);
}

}  // namespace
}  // namespace burrow::config
