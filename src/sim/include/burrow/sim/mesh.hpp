#pragma once
/// @file
/// Triangle meshes for the simulated worlds: builders for simple solids and a file loader.

#include <array>
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include "burrow/core/types.hpp"

namespace burrow::sim {

/// An indexed triangle soup in the world frame [m]. Triangles wind counter-clockwise when seen from
/// the side their normal points to ((v1 - v0) x (v2 - v0)). Faces need not form a closed surface;
/// the ray caster hits both sides.
struct TriangleMesh {
  std::vector<Vec3f> vertices;                          ///< [m]
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< indices into `vertices`

  /// Appends `other`, offsetting its indices.
  void append(const TriangleMesh& other);
  /// Applies `T` to every vertex: v <- T * v.
  void transform(const Transform3& T);
  /// Axis-aligned bounds of the vertices [m]; an empty box when there are none.
  [[nodiscard]] Eigen::AlignedBox3f bounds() const;
  /// True when there is no triangle.
  [[nodiscard]] bool empty() const { return triangles.empty(); }
  /// Number of triangles.
  [[nodiscard]] std::size_t size() const { return triangles.size(); }
};

/// Adds the quad a-b-c-d (two triangles a-b-c and a-c-d). The normal is (b - a) x (c - a):
/// list the corners counter-clockwise as seen from the side the face should face.
void addQuad(TriangleMesh& mesh, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Adds a closed axis-aligned box with outward-facing triangles (12 triangles, 8 vertices).
/// @param min, max opposite corners [m]; each component of `max` must be >= that of `min`.
void addBox(TriangleMesh& mesh, const Vec3& min, const Vec3& max);

/// Adds a closed box of the given size centred on `T_world_box` (outward faces).
/// @param half_extents half sizes along the box axes [m]
void addOrientedBox(TriangleMesh& mesh, const Transform3& T_world_box, const Vec3& half_extents);

/// Adds a closed vertical cylinder (z axis) with caps and outward faces.
/// @param base_center centre of the bottom cap [m]
/// @param radius [m], @param height [m] (> 0)
/// @param segments number of sides of the polygonal approximation (>= 3, clamped)
void addCylinder(TriangleMesh& mesh, const Vec3& base_center, double radius, double height,
                 int segments = 24);

/// Loads an OBJ, STL or PLY file (by extension, case-insensitive) with assimp, triangulated and
/// with identical vertices joined. Node transforms of the file are applied, then `scale`, then
/// `pose`: v_world = pose * (scale * v_file). Points and lines in the file are ignored.
/// @param scale uniform scale (> 0), e.g. 0.001 for a file in millimetres
/// @param pose T_world_file
/// @return the mesh, or an error naming the file when it is missing, unsupported, unreadable,
///         has no triangles or has non-finite vertices. Never throws.
std::expected<TriangleMesh, std::string> loadMesh(const std::filesystem::path& path,
                                                  double scale = 1.0,
                                                  const Transform3& pose = Transform3::Identity());

}  // namespace burrow::sim
