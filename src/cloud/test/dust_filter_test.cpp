#include "burrow/cloud/dust_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

#include "burrow/cloud/synthetic_scan.hpp"
#include "burrow/core/error.hpp"
#include "burrow/core/transform.hpp"

namespace burrow {
namespace {

// syntheticScan gives dust returns an intensity of 230 and surfaces at most 100.
bool isDust(const Point& p) { return p.intensity > 200.0F; }

// Angle between the point's direction and `dir` [rad].
double angleTo(const Point& p, const Vec3& dir) {
  return std::acos(std::clamp(Vec3(p.x, p.y, p.z).normalized().dot(dir.normalized()), -1.0, 1.0));
}

struct Census {
  std::size_t dust{0};
  std::size_t wall_far_from_dust{0};  // surface points outside the dust cone
  std::size_t wall_in_cone{0};        // surface points seen through or past the dust
  std::size_t last{0};
};

Census count(const std::vector<Point>& points, const std::vector<Vec3>& dust_dirs,
             double cone_rad) {
  Census c;
  for (const Point& p : points) {
    const bool far = std::all_of(dust_dirs.begin(), dust_dirs.end(),
                                 [&](const Vec3& d) { return angleTo(p, d) > cone_rad; });
    if (isDust(p)) {
      ++c.dust;
    } else if (far) {
      ++c.wall_far_from_dust;
    } else {
      ++c.wall_in_cone;
    }
    c.last += p.return_type == ReturnType::Last ? 1 : 0;
  }
  return c;
}

DustFilterParams enabledParams() {
  DustFilterParams params;
  params.enabled = true;
  return params;
}

// A dust cloud beside the left wall of the 4 m x 3 m tunnel, sensor at mid height.
SyntheticScene dustyTunnel(bool dual) {
  SyntheticScene scene;
  scene.dust.push_back({Vec3(1.5, 1.2, 1.5), 0.6, 0.6});
  scene.dust.push_back({Vec3(3.0, -0.5, 1.2), 0.7, 0.5});
  scene.dual_return = dual;
  return scene;
}

const Transform3 kSensor = makeTransform({}, Vec3(0.0, 0.0, 1.5));
constexpr double kCone = 0.75;  // [rad] generous cone around each dust cloud

std::vector<Vec3> dustDirections(const SyntheticScene& scene) {
  std::vector<Vec3> dirs;
  for (const DustVolume& d : scene.dust) {
    dirs.push_back(d.center - kSensor.translation());
  }
  return dirs;
}

TEST(DustFilter, DisabledIsANoOp) {
  auto points = syntheticScan(dustyTunnel(false), kSensor, {}, 3).points;
  const auto before = points;
  DustFilter filter(DustFilterParams{});  // enabled = false by default
  EXPECT_EQ(filter.apply(points), 0U);
  ASSERT_EQ(points.size(), before.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].x, before[i].x);
  }
}

TEST(DustFilter, CleanTunnelIsUntouchedIncludingGrazingWalls) {
  LidarModel lidar;
  lidar.range_noise_std_m = 0.01;
  auto points = syntheticScan(SyntheticScene{}, kSensor, lidar, 5).points;
  DustFilter filter(enabledParams());
  // Walls between 2 m and 8 m are seen at grazing angles: range changes by up to ~0.4 m over a
  // window, which the linear detrending absorbs.
  EXPECT_EQ(filter.apply(points), 0U);
}

TEST(DustFilter, SingleReturnDustIsRemovedAndWallsKept) {
  const SyntheticScene scene = dustyTunnel(false);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    auto points = syntheticScan(scene, kSensor, {}, seed).points;
    const Census before = count(points, dustDirections(scene), kCone);
    DustFilter filter(enabledParams());
    filter.apply(points);
    const Census after = count(points, dustDirections(scene), kCone);
    ASSERT_GT(before.dust, 100U);
    EXPECT_LE(after.dust, before.dust / 10) << "seed " << seed;  // >= 90 % of the dust removed
    // Every surface point away from the dust clouds survives.
    EXPECT_EQ(after.wall_far_from_dust, before.wall_far_from_dust) << "seed " << seed;
  }
}

TEST(DustFilter, DualReturnKeepsTheWallBehindTheDust) {
  const SyntheticScene scene = dustyTunnel(true);
  const auto dirs = dustDirections(scene);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    auto points = syntheticScan(scene, kSensor, {}, seed).points;
    const Census before = count(points, dirs, kCone);
    DustFilter filter(enabledParams());
    filter.apply(points);
    const Census after = count(points, dirs, kCone);
    ASSERT_GT(before.dust, 100U);
    EXPECT_LE(after.dust, before.dust / 10) << "seed " << seed;
    EXPECT_EQ(after.last, before.last) << "every Last return (the wall behind) is kept";
    EXPECT_EQ(after.wall_far_from_dust, before.wall_far_from_dust);
    // The wall seen between dust hits (Both returns) stays too: nearly all surface points.
    EXPECT_GE(after.wall_in_cone * 100, before.wall_in_cone * 98) << "seed " << seed;
  }
}

TEST(DustFilter, DualReturnWithoutPairingStillRemovesDust) {
  DustFilterParams params = enabledParams();
  params.dual_return = false;  // return types ignored: everything is judged as single returns
  const SyntheticScene scene = dustyTunnel(true);
  auto points = syntheticScan(scene, kSensor, {}, 9).points;
  const Census before = count(points, dustDirections(scene), kCone);
  DustFilter filter(params);
  filter.apply(points);
  EXPECT_LE(count(points, dustDirections(scene), kCone).dust, before.dust / 10);
}

TEST(DustFilter, FarDustIsNeverTouched) {
  SyntheticScene scene;
  scene.dust.push_back({Vec3(10.0, 1.0, 1.5), 0.8, 0.6});
  auto points = syntheticScan(scene, kSensor, {}, 11).points;
  const auto dust_before = std::count_if(points.begin(), points.end(), isDust);
  ASSERT_GT(dust_before, 10);
  DustFilterParams params = enabledParams();
  params.max_dust_range_m = 8.0;
  DustFilter filter(params);
  filter.apply(points);
  EXPECT_EQ(std::count_if(points.begin(), points.end(), isDust), dust_before);
}

TEST(DustFilter, InputOrderDoesNotMatter) {
  auto points = syntheticScan(dustyTunnel(true), kSensor, {}, 4).points;
  auto shuffled = points;
  std::mt19937_64 rng(123);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  DustFilter a(enabledParams());
  DustFilter b(enabledParams());
  EXPECT_EQ(a.apply(points), b.apply(shuffled));
  EXPECT_EQ(points.size(), shuffled.size());
}

// Rings in order but for neighbours swapped here and there (what range noise does to the two
// returns of one firing), rotated, or shuffled: the insertion-sort, rotation and full-sort paths
// keep the same points.
TEST(DustFilter, NearlySortedRotatedAndShuffledRingsKeepTheSamePoints) {
  const auto base = syntheticScan(dustyTunnel(true), kSensor, {}, 4).points;
  const auto keyOf = [](const Point& p) {
    return std::tuple(p.ring, p.x, p.y, p.z, static_cast<int>(p.return_type));
  };
  const auto kept = [&](std::vector<Point> points) {
    DustFilter f(enabledParams());
    f.apply(points);
    std::vector<decltype(keyOf(points[0]))> keys;
    for (const Point& p : points) {
      keys.push_back(keyOf(p));
    }
    std::sort(keys.begin(), keys.end());
    return keys;
  };
  const auto reference = kept(base);
  ASSERT_LT(reference.size(), base.size());  // the filter removed some dust

  // Swap every 7th pair of consecutive points of the same ring.
  auto nearly = base;
  std::vector<std::vector<std::size_t>> by_ring;
  for (std::size_t i = 0; i < nearly.size(); ++i) {
    by_ring.resize(std::max<std::size_t>(by_ring.size(), nearly[i].ring + 1U));
    by_ring[nearly[i].ring].push_back(i);
  }
  std::size_t swaps = 0;
  for (const auto& ring : by_ring) {
    for (std::size_t k = 0; k + 1 < ring.size(); k += 7) {
      std::swap(nearly[ring[k]], nearly[ring[k + 1]]);
      ++swaps;
    }
  }
  ASSERT_GT(swaps, 100U);
  EXPECT_EQ(kept(nearly), reference);

  auto rotated = base;
  std::rotate(rotated.begin(), rotated.begin() + static_cast<std::ptrdiff_t>(rotated.size() / 3),
              rotated.end());
  EXPECT_EQ(kept(rotated), reference);

  auto shuffled = base;
  std::mt19937_64 rng(7);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  EXPECT_EQ(kept(shuffled), reference);
}

TEST(DustFilter, NonFinitePointsAreIgnoredAndKept) {
  auto points = syntheticScan(dustyTunnel(false), kSensor, {}, 2).points;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  points.insert(points.begin() + 100, Point{nan, nan, nan, 0.0F, 3});
  points.push_back(Point{std::numeric_limits<float>::infinity(), 0.0F, 0.0F, 0.0F, 60000});
  DustFilter filter(enabledParams());
  filter.apply(points);
  const auto non_finite = std::count_if(points.begin(), points.end(),
                                        [](const Point& p) { return !std::isfinite(p.x); });
  EXPECT_EQ(non_finite, 2);
}

TEST(DustFilter, TinyRingsAreLeftAlone) {
  std::vector<Point> points{{1.0F, 0.0F, 0.0F}, {1.0F, 0.1F, 0.0F, 0.0F, 1}};
  DustFilter filter(enabledParams());
  EXPECT_EQ(filter.apply(points), 0U);
  std::vector<Point> empty;
  EXPECT_EQ(filter.apply(empty), 0U);
}

TEST(DustFilterParams, InvalidValuesThrowWithTheFieldName) {
  const auto message = [](DustFilterParams p) {
    try {
      p.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  DustFilterParams p;
  EXPECT_EQ(message(p), "");
  p.half_window = 0;
  EXPECT_NE(message(p).find("dust.half_window"), std::string::npos);
  p = {};
  p.variance_threshold_m2 = -0.1;
  EXPECT_NE(message(p).find("dust.variance_threshold_m2"), std::string::npos);
  p = {};
  p.max_dust_range_m = std::nan("");
  EXPECT_NE(message(p).find("dust.max_dust_range_m"), std::string::npos);
  p = {};
  p.dual_min_separation_m = -1.0;
  EXPECT_NE(message(p).find("dust.dual_min_separation_m"), std::string::npos);
}

}  // namespace
}  // namespace burrow

namespace burrow {
namespace {

// A dense dust cloud ahead in dual-return mode: runs of split firings are dust even where the
// chord through the cloud is short and the range variance is low.
TEST(DustFilterNeighbours, RunsOfSplitFiringsAreDust) {
  SyntheticScene scene;
  scene.tunnel_width_m = 4.0;
  scene.tunnel_height_m = 3.0;
  scene.dual_return = true;
  scene.dust.push_back({Vec3(1.6, 0.0, 0.4), 0.6, 0.9});
  scene.boxes.push_back({Vec3(8.0, -2.0, 0.0), Vec3(8.5, 2.0, 3.0)});
  const PointCloud cloud = syntheticScan(scene, makeTransform({0, 0, 0}, Vec3(0, 0, 0.2)), LidarModel{}, 3, 1.0);
  auto dustCount = [](const std::vector<Point>& pts) {
    return std::count_if(pts.begin(), pts.end(), [](const Point& p) { return p.intensity > 200.0F; });
  };
  DustFilterParams with;
  with.enabled = true;
  DustFilterParams without = with;
  without.dual_neighbour_fraction = 2.0;  // disables the rule
  auto a = cloud.points;
  auto b = cloud.points;
  DustFilter(with).apply(a);
  DustFilter(without).apply(b);
  const auto before = dustCount(cloud.points);
  ASSERT_GT(before, 1000);
  EXPECT_LT(dustCount(a), dustCount(b));
  EXPECT_LT(dustCount(a) * 10, before);
  // Every last return (the wall behind the dust) is kept.
  auto lasts = [](const std::vector<Point>& pts) {
    return std::count_if(pts.begin(), pts.end(), [](const Point& p) { return p.return_type == ReturnType::Last; });
  };
  EXPECT_EQ(lasts(a), lasts(cloud.points));
}

}  // namespace
}  // namespace burrow
