#include "burrow/io/point_cloud_io.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace burrow::io {
namespace {

const std::filesystem::path kRealPcd =
    std::filesystem::path(BURROW_TEST_DATA_DIR) / "nebula_vlp16_1673400472138016708.pcd";

class PointCloudIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("burrow_io_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& bytes) const {
    const auto path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  std::filesystem::path dir_;
};

TEST_F(PointCloudIo, RealNebulaPcdLoadsWithRingsAndReturnTypes) {
  const auto cloud = readPointCloud(kRealPcd);
  ASSERT_TRUE(cloud.has_value()) << cloud.error();
  EXPECT_EQ(cloud->size(), 14831U);
  std::array<std::size_t, 16> per_ring{};
  std::array<std::size_t, 4> per_type{};
  for (const Point& p : cloud->points) {
    ASSERT_LE(p.ring, 15);
    ++per_ring[p.ring];
    ++per_type[static_cast<std::size_t>(p.return_type)];
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    EXPECT_GE(p.intensity, 0.0F);
    EXPECT_LE(p.intensity, 255.0F);
  }
  // This sweep has no return on ring 0 (the lowest laser); rings 1..15 all have points.
  EXPECT_EQ(per_ring[0], 0U);
  for (std::size_t r = 1; r < 16; ++r) {
    EXPECT_GT(per_ring[r], 0U) << "ring " << r;
  }
  // Dual-return VLP-16: identical returns, and strongest/last pairs from the nebula codes.
  EXPECT_GT(per_type[static_cast<std::size_t>(ReturnType::Both)], 0U);
  EXPECT_GT(per_type[static_cast<std::size_t>(ReturnType::Strongest)], 0U);
  EXPECT_GT(per_type[static_cast<std::size_t>(ReturnType::Last)], 0U);
}

TEST_F(PointCloudIo, WriteReadRoundTrip) {
  PointCloud cloud;
  cloud.stamp = 1673400472.138016708;
  cloud.frame = Frame::Body;
  for (int i = 0; i < 100; ++i) {
    cloud.points.push_back(Point{0.5F * i, -0.25F * i, 0.01F * i, static_cast<float>(i % 256),
                                 static_cast<std::uint16_t>(i % 16),
                                 static_cast<ReturnType>(i % 4)});
  }
  cloud.points.push_back(Point{std::numeric_limits<float>::quiet_NaN(), 1.0F, 2.0F});  // kept
  const auto path = dir_ / "round_trip.PCD";  // extension is case-insensitive
  ASSERT_TRUE(writePcd(path, cloud).has_value());
  const auto back = readPointCloud(path);
  ASSERT_TRUE(back.has_value()) << back.error();
  ASSERT_EQ(back->size(), cloud.size());
  EXPECT_DOUBLE_EQ(back->stamp, cloud.stamp);
  EXPECT_EQ(back->frame, Frame::Body);
  for (std::size_t i = 0; i + 1 < cloud.size(); ++i) {
    const Point& a = cloud.points[i];
    const Point& b = back->points[i];
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(a.intensity, b.intensity);
    EXPECT_EQ(a.ring, b.ring);
    EXPECT_EQ(a.return_type, b.return_type);
  }
  EXPECT_TRUE(std::isnan(back->points.back().x));

  PointCloud empty;
  ASSERT_TRUE(writePcd(dir_ / "empty_cloud.pcd", empty).has_value());
  const auto empty_back = readPointCloud(dir_ / "empty_cloud.pcd");
  ASSERT_TRUE(empty_back.has_value()) << empty_back.error();
  EXPECT_TRUE(empty_back->empty());
}

TEST_F(PointCloudIo, RealCloudSurvivesARoundTrip) {
  const auto cloud = readPointCloud(kRealPcd);
  ASSERT_TRUE(cloud.has_value());
  ASSERT_TRUE(writePcd(dir_ / "copy.pcd", *cloud).has_value());
  const auto copy = readPointCloud(dir_ / "copy.pcd");
  ASSERT_TRUE(copy.has_value()) << copy.error();
  ASSERT_EQ(copy->size(), cloud->size());
  for (std::size_t i = 0; i < cloud->size(); i += 97) {
    EXPECT_EQ(copy->points[i].x, cloud->points[i].x);
    EXPECT_EQ(copy->points[i].ring, cloud->points[i].ring);
    EXPECT_EQ(copy->points[i].return_type, cloud->points[i].return_type);
  }
}

TEST_F(PointCloudIo, AsciiPcdAndPly) {
  const auto pcd =
      write("a.pcd",
            "VERSION 0.7\nFIELDS x y z ring\nSIZE 4 4 4 2\nTYPE F F F U\nCOUNT 1 1 1 1\n"
            "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 4\nnan 0 0 1\n");
  const auto a = readPointCloud(pcd);
  ASSERT_TRUE(a.has_value()) << a.error();
  ASSERT_EQ(a->size(), 2U);
  EXPECT_EQ(a->points[0].ring, 4);
  EXPECT_TRUE(std::isnan(a->points[1].x));

  const auto ply = write("b.ply",
                         "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                         "property float y\nproperty float z\nproperty float intensity\n"
                         "end_header\n1 2 3 50\n4 5 6 60\n");
  const auto b = readPointCloud(ply);
  ASSERT_TRUE(b.has_value()) << b.error();
  ASSERT_EQ(b->size(), 2U);
  EXPECT_FLOAT_EQ(b->points[1].y, 5.0F);
  EXPECT_FLOAT_EQ(b->points[1].intensity, 60.0F);
}

void expectError(const std::expected<PointCloud, std::string>& result,
                 const std::filesystem::path& path, const std::string& problem) {
  ASSERT_FALSE(result.has_value());
  EXPECT_NE(result.error().find(path.filename().string()), std::string::npos) << result.error();
  EXPECT_NE(result.error().find(problem), std::string::npos) << result.error();
}

TEST_F(PointCloudIo, BadFilesGiveErrorsNotCrashes) {
  expectError(readPointCloud(dir_ / "missing.pcd"), dir_ / "missing.pcd", "no such file");
  expectError(readPointCloud(write("empty.pcd", "")), dir_ / "empty.pcd", "empty file");
  expectError(readPointCloud(write("garbage.pcd", std::string(5000, '\x7f') + "\n\x01\x02")),
              dir_ / "garbage.pcd", "PCD");
  expectError(readPointCloud(write("garbage.ply", "\x01\x02\x03 nonsense")), dir_ / "garbage.ply",
              "PLY");
  expectError(readPointCloud(write("cloud.xyz", "1 2 3\n")), dir_ / "cloud.xyz",
              "unsupported extension");
  expectError(readPointCloud(dir_), dir_, "not a regular file");

  // Header claims far more points than the file holds.
  expectError(readPointCloud(write("huge.pcd",
                                   "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                   "COUNT 1 1 1\nWIDTH 100000000\nHEIGHT 1\nPOINTS 100000000\n"
                                   "DATA binary\n\x01\x02\x03\x04")),
              dir_ / "huge.pcd", "truncated");
  expectError(readPointCloud(write("overflow.pcd",
                                   "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                   "COUNT 1 1 1\nWIDTH 18446744073709551615\nHEIGHT 3\n"
                                   "POINTS 1\nDATA binary\n")),
              dir_ / "overflow.pcd", "WIDTH");
  expectError(readPointCloud(write("huge.ply",
                                   "ply\nformat binary_little_endian 1.0\n"
                                   "element vertex 4000000000\nproperty float x\n"
                                   "property float y\nproperty float z\nend_header\n")),
              dir_ / "huge.ply", "");
  expectError(readPointCloud(write("noxyz.pcd",
                                   "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
                                   "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n")),
              dir_ / "noxyz.pcd", "x");
  expectError(readPointCloud(write("compressed.pcd",
                                   "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                   "COUNT 1 1 1\nWIDTH 10\nHEIGHT 1\nPOINTS 10\n"
                                   "DATA binary_compressed\n\xff\xff\xff\x7f\x78\x00\x00\x00")),
              dir_ / "compressed.pcd", "compressed");
  // Truncated copy of the real file.
  std::string bytes(static_cast<std::size_t>(std::filesystem::file_size(kRealPcd)), '\0');
  std::ifstream(kRealPcd, std::ios::binary)
      .read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  expectError(readPointCloud(write("cut.pcd", bytes.substr(0, bytes.size() / 2))), dir_ / "cut.pcd",
              "truncated");
}

TEST_F(PointCloudIo, WriteToABadPathFails) {
  const auto result = writePcd(dir_ / "no" / "such" / "dir" / "x.pcd", PointCloud{});
  ASSERT_FALSE(result.has_value());
  EXPECT_NE(result.error().find("x.pcd"), std::string::npos);
}

}  // namespace
}  // namespace burrow::io
