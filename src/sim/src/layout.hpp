#pragma once
// Internal: 2D free-space layouts and their extrusion into wall meshes (see environments.hpp).

#include <cstdint>
#include <functional>
#include <vector>

#include "burrow/core/types.hpp"
#include "burrow/sim/mesh.hpp"

namespace burrow::sim::detail {

using Loop = std::vector<Vec2>;

/// Free space = union of free shapes minus the union of solid shapes, as a signed distance
/// (negative in free space). Polygons must be convex; their distance is the max over the edge
/// half-planes, exact on the boundary, which is all marching squares needs.
class Layout {
 public:
  void addFreePolygon(std::vector<Vec2> convex) { add(free_, makePolygon(std::move(convex))); }
  void addFreeDisc(const Vec2& c, double r) { add(free_, makeDisc(c, r)); }
  /// Rectangle of full `width` along a -> b with flat ends.
  void addFreeRect(const Vec2& a, const Vec2& b, double width);
  /// Thick polyline: trapezoids between consecutive centre points (width per point), joints
  /// filled with discs (`miter` false) or mitred wedges (`miter` true).
  void addFreePath(const std::vector<Vec2>& centre, const std::vector<double>& widths, bool miter);
  void addSolidPolygon(std::vector<Vec2> convex) { add(solid_, makePolygon(std::move(convex))); }
  void addSolidDisc(const Vec2& c, double r) { add(solid_, makeDisc(c, r)); }
  void addSolidRect(const Vec2& a, const Vec2& b, double width);

  /// Signed distance (approximate away from the boundary) [m]; < 0 in free space.
  [[nodiscard]] double value(const Vec2& p) const;
  /// Bounds of the free shapes.
  [[nodiscard]] Eigen::AlignedBox2d bounds() const;

  /// Wall contours: closed loops with the free space on the left (counter-clockwise around free
  /// regions, clockwise around pillars), simplified to within `tolerance` [m].
  [[nodiscard]] std::vector<Loop> contours(double resolution, double tolerance) const;

 private:
  struct Shape {
    bool disc{false};
    std::vector<Vec2> points;   // polygon vertices (CCW)
    std::vector<Vec2> normals;  // outward edge normals
    Vec2 center{Vec2::Zero()};
    double radius{0.0};
    Eigen::AlignedBox2d box;
    [[nodiscard]] double sdf(const Vec2& p) const;
  };
  static Shape makePolygon(std::vector<Vec2> convex);
  static Shape makeDisc(const Vec2& c, double r);
  static void add(std::vector<Shape>& shapes, Shape s);
  static std::vector<Vec2> rectCorners(const Vec2& a, const Vec2& b, double wa, double wb);

  std::vector<Shape> free_;
  std::vector<Shape> solid_;
};

/// How walls are extruded from the contours.
struct WallOptions {
  double height{2.5};        // [m]
  double roughness{0.0};     // displacement amplitude [m]; 0: flat walls
  double feature_size{1.5};  // noise correlation length [m]
  double resolution{0.25};   // mesh spacing of rough walls [m]
  std::uint64_t seed{1};
};

/// Walls between z = 0 and z = height, faces towards the free space.
TriangleMesh extrudeWalls(const std::vector<Loop>& loops, const WallOptions& options);

/// Floor (z = 0, facing up), ceiling (z = height, facing down) and four side walls (facing in)
/// over `box`.
TriangleMesh enclosure(const Eigen::AlignedBox2d& box, double height);

/// Adds a closed solid over the x-y `box` from z = 0 up to `height(x, y)` (clamped to >= 0),
/// sampled every ~`resolution` [m]: a heightfield top facing up, four side walls and a bottom
/// facing out.
void addHeightfield(TriangleMesh& mesh, const Eigen::AlignedBox2d& box, double resolution,
                    const std::function<double(const Vec2&)>& height);

/// Adds a closed prism: the convex polygon `profile_xz` (x, z vertices, either orientation)
/// extruded along y from `y0` to `y1` (> y0), faces outward.
void addPrismY(TriangleMesh& mesh, std::vector<Vec2> profile_xz, double y0, double y1);

/// The boundary of a union of axis-aligned boxes of free space, faces towards the free space.
/// The boxes are cut on the grid of all their bounds, so shared edges use identical vertices and
/// no ray from inside escapes.
TriangleMesh boxSpace(const std::vector<Eigen::AlignedBox3d>& free_boxes);

/// Smooth value noise in [-1, 1] (two octaves), correlation length ~ `feature_size`.
double valueNoise(const Vec3& p, double feature_size, std::uint64_t seed);

/// Deterministic uniform [0, 1) from a 64-bit engine, independent of the standard library.
template <class Engine>
double uniform01(Engine& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace burrow::sim::detail
