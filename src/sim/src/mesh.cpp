#include "burrow/sim/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace burrow::sim {

namespace {

std::uint32_t pushVertex(TriangleMesh& mesh, const Vec3& v) {
  mesh.vertices.push_back(v.cast<float>());
  return static_cast<std::uint32_t>(mesh.vertices.size() - 1);
}

}  // namespace

void TriangleMesh::append(const TriangleMesh& other) {
  const auto offset = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) {
    triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
}

void TriangleMesh::transform(const Transform3& T) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (auto& v : vertices) {
    v = Tf * v;
  }
}

Eigen::AlignedBox3f TriangleMesh::bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& v : vertices) {
    box.extend(v);
  }
  return box;
}

void addQuad(TriangleMesh& mesh, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const auto ia = pushVertex(mesh, a);
  const auto ib = pushVertex(mesh, b);
  const auto ic = pushVertex(mesh, c);
  const auto id = pushVertex(mesh, d);
  mesh.triangles.push_back({ia, ib, ic});
  mesh.triangles.push_back({ia, ic, id});
}

void addOrientedBox(TriangleMesh& mesh, const Transform3& T_world_box, const Vec3& half_extents) {
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  // Corner k has x = bit 0, y = bit 1, z = bit 2 (0: -half, 1: +half).
  for (int k = 0; k < 8; ++k) {
    const Vec3 local((k & 1) ? half_extents.x() : -half_extents.x(),
                     (k & 2) ? half_extents.y() : -half_extents.y(),
                     (k & 4) ? half_extents.z() : -half_extents.z());
    pushVertex(mesh, T_world_box * local);
  }
  // Each face listed counter-clockwise seen from outside.
  static constexpr std::array<std::array<std::uint32_t, 4>, 6> kFaces{{
      {0, 2, 3, 1},  // -z
      {4, 5, 7, 6},  // +z
      {0, 1, 5, 4},  // -y
      {2, 6, 7, 3},  // +y
      {0, 4, 6, 2},  // -x
      {1, 3, 7, 5},  // +x
  }};
  for (const auto& f : kFaces) {
    mesh.triangles.push_back({base + f[0], base + f[1], base + f[2]});
    mesh.triangles.push_back({base + f[0], base + f[2], base + f[3]});
  }
}

void addBox(TriangleMesh& mesh, const Vec3& min, const Vec3& max) {
  Transform3 T = Transform3::Identity();
  T.translation() = 0.5 * (min + max);
  addOrientedBox(mesh, T, 0.5 * (max - min).cwiseAbs());
}

void addCylinder(TriangleMesh& mesh, const Vec3& base_center, double radius, double height,
                 int segments) {
  segments = std::max(segments, 3);
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  const auto n = static_cast<std::uint32_t>(segments);
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    const Vec3 rim(radius * std::cos(a), radius * std::sin(a), 0.0);
    pushVertex(mesh, base_center + rim);
    pushVertex(mesh, base_center + rim + Vec3(0.0, 0.0, height));
  }
  const auto bottom = pushVertex(mesh, base_center);
  const auto top = pushVertex(mesh, base_center + Vec3(0.0, 0.0, height));
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    const std::uint32_t b0 = base + 2 * i;
    const std::uint32_t t0 = b0 + 1;
    const std::uint32_t b1 = base + 2 * j;
    const std::uint32_t t1 = b1 + 1;
    mesh.triangles.push_back({b0, b1, t1});
    mesh.triangles.push_back({b0, t1, t0});
    mesh.triangles.push_back({bottom, b1, b0});
    mesh.triangles.push_back({top, t0, t1});
  }
}

}  // namespace burrow::sim
