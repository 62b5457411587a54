#include "burrow/sim/mesh.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <utility>

namespace burrow::sim {
namespace {

// Every edge of a closed, consistently wound surface is used once in each direction.
bool closedAndConsistent(const TriangleMesh& m) {
  std::map<std::pair<Eigen::Vector3f, Eigen::Vector3f>, int,
           bool (*)(const std::pair<Eigen::Vector3f, Eigen::Vector3f>&,
                    const std::pair<Eigen::Vector3f, Eigen::Vector3f>&)>
      edges([](const auto& a, const auto& b) {
        auto key = [](const auto& e) {
          return std::make_tuple(e.first.x(), e.first.y(), e.first.z(), e.second.x(), e.second.y(),
                                 e.second.z());
        };
        return key(a) < key(b);
      });
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      ++edges[{m.vertices[t[k]], m.vertices[t[(k + 1) % 3]]}];
    }
  }
  for (const auto& [e, count] : edges) {
    if (count != 1) {
      return false;
    }
    const auto it = edges.find({e.second, e.first});
    if (it == edges.end() || it->second != 1) {
      return false;
    }
  }
  return true;
}

// Signed volume by the divergence theorem: > 0 when the faces point outwards.
double signedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]].cast<double>();
    const Vec3 b = m.vertices[t[1]].cast<double>();
    const Vec3 c = m.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

// Every face normal points away from the centroid of the solid (convex solids only).
bool facesOutward(const TriangleMesh& m, const Vec3& centroid) {
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]].cast<double>();
    const Vec3 b = m.vertices[t[1]].cast<double>();
    const Vec3 c = m.vertices[t[2]].cast<double>();
    if ((b - a).cross(c - a).dot((a + b + c) / 3.0 - centroid) <= 0.0) {
      return false;
    }
  }
  return true;
}

TEST(MeshTest, BoxIsClosedAndOutward) {
  TriangleMesh m;
  addBox(m, {-1.0, -2.0, 0.0}, {3.0, 1.0, 0.5});
  EXPECT_EQ(m.triangles.size(), 12U);
  EXPECT_TRUE(closedAndConsistent(m));
  EXPECT_NEAR(signedVolume(m), 4.0 * 3.0 * 0.5, 1e-5);
  EXPECT_TRUE(facesOutward(m, {1.0, -0.5, 0.25}));
  EXPECT_TRUE(m.bounds().isApprox(Eigen::AlignedBox3f(Vec3f(-1, -2, 0), Vec3f(3, 1, 0.5))));
}

TEST(MeshTest, OrientedBoxAndCylinder) {
  TriangleMesh box;
  Transform3 T = Transform3::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Vec3(0.2, 0.3, 1.0).normalized()).toRotationMatrix();
  T.translation() = Vec3(1.0, 2.0, 3.0);
  addOrientedBox(box, T, {0.5, 1.0, 1.5});
  EXPECT_TRUE(closedAndConsistent(box));
  EXPECT_NEAR(signedVolume(box), 1.0 * 2.0 * 3.0, 1e-4);
  EXPECT_TRUE(facesOutward(box, T.translation()));

  TriangleMesh cyl;
  addCylinder(cyl, {1.0, -1.0, 0.5}, 0.5, 2.0, 32);
  EXPECT_TRUE(closedAndConsistent(cyl));
  const double polygon_area = 0.5 * 32 * 0.25 * std::sin(2.0 * std::numbers::pi / 32);
  EXPECT_NEAR(signedVolume(cyl), polygon_area * 2.0, 1e-4);
  EXPECT_TRUE(facesOutward(cyl, {1.0, -1.0, 1.5}));
}

TEST(MeshTest, QuadNormalFollowsCornerOrder) {
  TriangleMesh m;
  addQuad(m, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
  ASSERT_EQ(m.triangles.size(), 2U);
  for (const auto& t : m.triangles) {
    const Vec3f n =
        (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    EXPECT_GT(n.z(), 0.0F);
  }
}

TEST(MeshTest, AppendAndTransform) {
  TriangleMesh a;
  addBox(a, {0, 0, 0}, {1, 1, 1});
  TriangleMesh b;
  addBox(b, {2, 0, 0}, {3, 1, 1});
  a.append(b);
  EXPECT_EQ(a.triangles.size(), 24U);
  EXPECT_EQ(a.vertices.size(), 16U);
  EXPECT_TRUE(closedAndConsistent(a));
  a.transform(Transform3(Eigen::Translation3d(0.0, 0.0, 5.0)));
  EXPECT_NEAR(a.bounds().min().z(), 5.0F, 1e-6F);
  EXPECT_NEAR(a.bounds().max().x(), 3.0F, 1e-6F);
  EXPECT_TRUE(TriangleMesh{}.empty());
  EXPECT_TRUE(TriangleMesh{}.bounds().isEmpty());
}

class LoadMeshTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937_64 rng(
        std::hash<std::string>{}(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    dir_ = std::filesystem::temp_directory_path() / ("burrow_mesh_test_" + std::to_string(rng()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::filesystem::path dir_;
};

// A unit square in z = 0 as two triangles, in the three formats.
constexpr const char* kObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";  // a quad: must be triangulated
constexpr const char* kStl =
    "solid square\n"
    "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 1 1 0\n endloop\n"
    "endfacet\n"
    "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 1 0\n  vertex 0 1 0\n endloop\n"
    "endfacet\n"
    "endsolid square\n";
constexpr const char* kPly =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

TEST_F(LoadMeshTest, LoadsObjStlPlyWithScaleAndPose) {
  Transform3 pose = Transform3::Identity();
  pose.translation() = Vec3(10.0, 0.0, 1.0);
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"square.obj", kObj}, {"square.STL", kStl}, {"square.ply", kPly}}) {
    const auto mesh = loadMesh(write(name, text), 2.0, pose);
    ASSERT_TRUE(mesh.has_value()) << name << ": " << mesh.error();
    EXPECT_EQ(mesh->triangles.size(), 2U) << name;
    const auto box = mesh->bounds();
    EXPECT_NEAR(box.min().x(), 10.0F, 1e-5F) << name;
    EXPECT_NEAR(box.max().x(), 12.0F, 1e-5F) << name;
    EXPECT_NEAR(box.max().y(), 2.0F, 1e-5F) << name;
    EXPECT_NEAR(box.min().z(), 1.0F, 1e-5F) << name;
  }
}

TEST_F(LoadMeshTest, ErrorsNameTheFile) {
  const auto missing = loadMesh(dir_ / "missing.obj");
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().find("missing.obj"), std::string::npos);

  const auto empty = loadMesh(write("empty.obj", ""));
  ASSERT_FALSE(empty.has_value());
  EXPECT_NE(empty.error().find("empty.obj"), std::string::npos);

  const auto unsupported = loadMesh(write("mesh.xyz", kObj));
  ASSERT_FALSE(unsupported.has_value());
  EXPECT_NE(unsupported.error().find("unsupported"), std::string::npos);

  for (const char* name : {"garbage.obj", "garbage.stl", "garbage.ply"}) {
    const auto garbage = loadMesh(write(name, "\x01\x02 this is not a mesh \xff\xfe\n"));
    ASSERT_FALSE(garbage.has_value()) << name;
    EXPECT_NE(garbage.error().find(name), std::string::npos) << garbage.error();
  }

  const auto points_only = loadMesh(write("points.obj", "v 0 0 0\nv 1 0 0\n"));
  EXPECT_FALSE(points_only.has_value());

  EXPECT_FALSE(loadMesh(write("ok.obj", kObj), 0.0).has_value());
  EXPECT_FALSE(loadMesh(write("ok2.obj", kObj), -1.0).has_value());
}

}  // namespace
}  // namespace burrow::sim
