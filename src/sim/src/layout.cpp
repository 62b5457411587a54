#include "layout.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace burrow::sim::detail {

namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

Vec2 leftNormal(const Vec2& d) { return {-d.y(), d.x()}; }

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Douglas-Peucker on points[first..last] (inclusive), marking kept indices.
void simplifyRange(const Loop& points, std::size_t first, std::size_t last, double tolerance,
                   std::vector<bool>& keep) {
  std::vector<std::pair<std::size_t, std::size_t>> stack{{first, last}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j <= i + 1) {
      continue;
    }
    double worst = -1.0;
    std::size_t worst_k = i;
    for (std::size_t k = i + 1; k < j; ++k) {
      const double d = pointSegmentDistance(points[k], points[i], points[j % points.size()]);
      if (d > worst) {
        worst = d;
        worst_k = k;
      }
    }
    if (worst > tolerance) {
      keep[worst_k] = true;
      stack.emplace_back(i, worst_k);
      stack.emplace_back(worst_k, j);
    }
  }
}

Loop simplifyLoop(const Loop& loop, double tolerance) {
  const std::size_t n = loop.size();
  if (n < 4) {
    return loop;
  }
  std::size_t far = 0;
  double far_d = -1.0;
  for (std::size_t k = 1; k < n; ++k) {
    const double d = (loop[k] - loop[0]).squaredNorm();
    if (d > far_d) {
      far_d = d;
      far = k;
    }
  }
  std::vector<bool> keep(n, false);
  keep[0] = true;
  keep[far] = true;
  simplifyRange(loop, 0, far, tolerance, keep);
  simplifyRange(loop, far, n, tolerance, keep);  // index n wraps to 0
  Loop out;
  for (std::size_t k = 0; k < n; ++k) {
    if (keep[k] && (out.empty() || (loop[k] - out.back()).norm() > 1e-6)) {
      out.push_back(loop[k]);
    }
  }
  while (out.size() > 1 && (out.front() - out.back()).norm() <= 1e-6) {
    out.pop_back();
  }
  return out;
}

std::uint64_t hash64(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return x;
}

double latticeValue(std::int64_t i, std::int64_t j, std::int64_t k, std::uint64_t seed) {
  std::uint64_t h = hash64(seed ^ 0x9e3779b97f4a7c15ULL);
  h = hash64(h ^ static_cast<std::uint64_t>(i));
  h = hash64(h ^ static_cast<std::uint64_t>(j));
  h = hash64(h ^ static_cast<std::uint64_t>(k));
  return static_cast<double>(h >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}

double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

double noiseOctave(const Vec3& p, std::uint64_t seed) {
  const Vec3 f(std::floor(p.x()), std::floor(p.y()), std::floor(p.z()));
  const auto i = static_cast<std::int64_t>(f.x());
  const auto j = static_cast<std::int64_t>(f.y());
  const auto k = static_cast<std::int64_t>(f.z());
  const Vec3 t = p - f;
  const double u = fade(t.x());
  const double v = fade(t.y());
  const double w = fade(t.z());
  double result = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1;
    const int dy = (c >> 1) & 1;
    const int dz = (c >> 2) & 1;
    const double weight = (dx ? u : 1.0 - u) * (dy ? v : 1.0 - v) * (dz ? w : 1.0 - w);
    result += weight * latticeValue(i + dx, j + dy, k + dz, seed);
  }
  return result;
}

}  // namespace

double valueNoise(const Vec3& p, double feature_size, std::uint64_t seed) {
  const Vec3 q = p / feature_size;
  return 0.7 * noiseOctave(q, seed) + 0.3 * noiseOctave(2.0 * q + Vec3(17.3, 5.1, 9.7), seed + 1);
}

double Layout::Shape::sdf(const Vec2& p) const {
  if (disc) {
    return (p - center).norm() - radius;
  }
  double d = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    d = std::max(d, normals[i].dot(p - points[i]));
  }
  return d;
}

Layout::Shape Layout::makePolygon(std::vector<Vec2> convex) {
  Shape s;
  double area = 0.0;
  for (std::size_t i = 0; i < convex.size(); ++i) {
    area += cross2(convex[i], convex[(i + 1) % convex.size()]);
  }
  if (area < 0.0) {
    std::reverse(convex.begin(), convex.end());
  }
  for (std::size_t i = 0; i < convex.size(); ++i) {
    const Vec2 e = convex[(i + 1) % convex.size()] - convex[i];
    if (e.norm() < 1e-9) {
      continue;
    }
    s.points.push_back(convex[i]);
    s.normals.push_back(-leftNormal(e).normalized());  // outward for CCW
    s.box.extend(convex[i]);
  }
  return s;
}

Layout::Shape Layout::makeDisc(const Vec2& c, double r) {
  Shape s;
  s.disc = true;
  s.center = c;
  s.radius = r;
  s.box.extend(c - Vec2(r, r));
  s.box.extend(c + Vec2(r, r));
  return s;
}

void Layout::add(std::vector<Shape>& shapes, Shape s) {
  if (s.disc ? s.radius > 0.0 : s.points.size() >= 3) {
    shapes.push_back(std::move(s));
  }
}

std::vector<Vec2> Layout::rectCorners(const Vec2& a, const Vec2& b, double wa, double wb) {
  const Vec2 n = leftNormal((b - a).normalized());
  return {a - 0.5 * wa * n, b - 0.5 * wb * n, b + 0.5 * wb * n, a + 0.5 * wa * n};
}

void Layout::addFreeRect(const Vec2& a, const Vec2& b, double width) {
  addFreePolygon(rectCorners(a, b, width, width));
}

void Layout::addSolidRect(const Vec2& a, const Vec2& b, double width) {
  addSolidPolygon(rectCorners(a, b, width, width));
}

void Layout::addFreePath(const std::vector<Vec2>& centre, const std::vector<double>& widths,
                         bool miter) {
  for (std::size_t i = 0; i + 1 < centre.size(); ++i) {
    if ((centre[i + 1] - centre[i]).norm() > 1e-9) {
      addFreePolygon(rectCorners(centre[i], centre[i + 1], widths[i], widths[i + 1]));
    }
  }
  for (std::size_t i = 1; i + 1 < centre.size(); ++i) {
    const double half = 0.5 * widths[i];
    if (!miter) {
      addFreeDisc(centre[i], half);
      continue;
    }
    const Vec2 d0 = (centre[i] - centre[i - 1]).normalized();
    const Vec2 d1 = (centre[i + 1] - centre[i]).normalized();
    const double turn = std::atan2(cross2(d0, d1), d0.dot(d1));
    if (std::abs(turn) < 1e-6) {
      continue;
    }
    if (std::abs(turn) > 0.8 * std::numbers::pi) {
      addFreeDisc(centre[i], half);  // a mitre would be too long
      continue;
    }
    // The outer side of the turn is on the right for a left turn.
    const double side = turn > 0.0 ? -1.0 : 1.0;
    const Vec2 n0 = side * leftNormal(d0);
    const Vec2 n1 = side * leftNormal(d1);
    const Vec2 bisector = (n0 + n1).normalized();
    const Vec2 tip = centre[i] + bisector * (half / std::cos(0.5 * turn));
    addFreePolygon({centre[i], centre[i] + half * n0, tip, centre[i] + half * n1});
  }
}

double Layout::value(const Vec2& p) const {
  double f = std::numeric_limits<double>::infinity();
  for (const auto& s : free_) {
    f = std::min(f, s.sdf(p));
  }
  for (const auto& s : solid_) {
    f = std::max(f, -s.sdf(p));
  }
  return f;
}

Eigen::AlignedBox2d Layout::bounds() const {
  Eigen::AlignedBox2d box;
  for (const auto& s : free_) {
    box.extend(s.box);
  }
  return box;
}

std::vector<Loop> Layout::contours(double resolution, double tolerance) const {
  const double h = resolution;
  const Eigen::AlignedBox2d box = bounds();
  const Vec2 origin = box.min() - Vec2(3.0 * h, 3.0 * h);
  const auto nx = static_cast<std::size_t>(std::ceil((box.sizes().x() + 6.0 * h) / h)) + 1;
  const auto ny = static_cast<std::size_t>(std::ceil((box.sizes().y() + 6.0 * h) / h)) + 1;
  const double cap = 4.0 * h;
  std::vector<double> f(nx * ny, cap);
  auto gridPoint = [&](std::size_t i, std::size_t j) {
    return Vec2(origin.x() + static_cast<double>(i) * h, origin.y() + static_cast<double>(j) * h);
  };
  // Each shape only touches the grid near its bounds; elsewhere the value is capped.
  auto forEachNear = [&](const Shape& s, auto&& fn) {
    const Vec2 lo = (s.box.min() - origin) / h - Vec2::Constant(3.0);
    const Vec2 hi = (s.box.max() - origin) / h + Vec2::Constant(3.0);
    const auto i0 = static_cast<std::size_t>(std::max(0.0, std::floor(lo.x())));
    const auto j0 = static_cast<std::size_t>(std::max(0.0, std::floor(lo.y())));
    const auto i1 = std::min(nx - 1, static_cast<std::size_t>(std::max(0.0, std::ceil(hi.x()))));
    const auto j1 = std::min(ny - 1, static_cast<std::size_t>(std::max(0.0, std::ceil(hi.y()))));
    for (std::size_t j = j0; j <= j1; ++j) {
      for (std::size_t i = i0; i <= i1; ++i) {
        fn(f[j * nx + i], s.sdf(gridPoint(i, j)));
      }
    }
  };
  for (const auto& s : free_) {
    forEachNear(s, [](double& v, double d) { v = std::min(v, d); });
  }
  for (const auto& s : solid_) {
    forEachNear(s, [](double& v, double d) { v = std::max(v, -d); });
  }
  for (auto& v : f) {
    if (std::abs(v) < 1e-9) {
      v = -1e-9;  // no crossing exactly on a grid point; touching free shapes join
    }
  }

  // Crossing vertices on grid edges: horizontal edge (i,j)-(i+1,j) has id 2*(j*nx+i), vertical
  // edge (i,j)-(i,j+1) has id 2*(j*nx+i)+1.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> edge_vertex(2 * nx * ny, kNone);
  std::vector<Vec2> positions;
  auto crossing = [&](std::size_t i0, std::size_t j0, std::size_t i1, std::size_t j1,
                      std::size_t edge_id) {
    std::uint32_t& slot = edge_vertex[edge_id];
    if (slot == kNone) {
      const double a = f[j0 * nx + i0];
      const double b = f[j1 * nx + i1];
      const double t = a / (a - b);
      slot = static_cast<std::uint32_t>(positions.size());
      positions.push_back(gridPoint(i0, j0) + t * (gridPoint(i1, j1) - gridPoint(i0, j0)));
    }
    return slot;
  };
  std::vector<std::uint32_t> next;
  auto link = [&](std::uint32_t from, std::uint32_t to) {
    if (next.size() <= std::max(from, to)) {
      next.resize(static_cast<std::size_t>(std::max(from, to)) + 1, kNone);
    }
    next[from] = to;
  };

  for (std::size_t j = 0; j + 1 < ny; ++j) {
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      // Corners counter-clockwise: (i,j), (i+1,j), (i+1,j+1), (i,j+1).
      const std::array<std::pair<std::size_t, std::size_t>, 4> c{
          {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}}};
      std::array<bool, 4> inside{};
      int count = 0;
      for (int k = 0; k < 4; ++k) {
        inside[k] = f[c[k].second * nx + c[k].first] < 0.0;
        count += inside[k] ? 1 : 0;
      }
      if (count == 0 || count == 4) {
        continue;
      }
      const std::array<std::size_t, 4> edge_ids{2 * (j * nx + i), 2 * (j * nx + i + 1) + 1,
                                                2 * ((j + 1) * nx + i), 2 * (j * nx + i) + 1};
      // Walk the cell boundary CCW; an exit goes free -> solid, an entry solid -> free.
      std::array<std::uint32_t, 4> verts{};
      std::array<bool, 4> is_exit{};
      int n = 0;
      for (int k = 0; k < 4; ++k) {
        const int k1 = (k + 1) % 4;
        if (inside[k] == inside[k1]) {
          continue;
        }
        // Edge endpoints in canonical (increasing) order for the shared vertex.
        const auto& p = c[k];
        const auto& q = c[k1];
        const bool forward = (p.first < q.first) || (p.second < q.second);
        verts[n] = forward ? crossing(p.first, p.second, q.first, q.second, edge_ids[k])
                           : crossing(q.first, q.second, p.first, p.second, edge_ids[k]);
        is_exit[n] = inside[k];
        ++n;
      }
      bool center_inside = true;
      if (n == 4) {
        double sum = 0.0;
        for (int k = 0; k < 4; ++k) {
          sum += f[c[k].second * nx + c[k].first];
        }
        center_inside = sum < 0.0;
      }
      for (int k = 0; k < n; ++k) {
        if (!is_exit[k]) {
          continue;
        }
        // A free centre joins the free corners: pair with the next entry, else the previous one.
        const int partner = center_inside ? (k + 1) % n : (k + n - 1) % n;
        link(verts[k], verts[partner]);
      }
    }
  }

  std::vector<Loop> loops;
  std::vector<bool> used(positions.size(), false);
  for (std::uint32_t start = 0; start < positions.size(); ++start) {
    if (used[start] || start >= next.size() || next[start] == kNone) {
      continue;
    }
    Loop loop;
    std::uint32_t v = start;
    while (v != kNone && !used[v]) {
      used[v] = true;
      loop.push_back(positions[v]);
      v = v < next.size() ? next[v] : kNone;
    }
    Loop simple = simplifyLoop(loop, tolerance);
    if (simple.size() >= 3) {
      loops.push_back(std::move(simple));
    }
  }
  return loops;
}

TriangleMesh extrudeWalls(const std::vector<Loop>& loops, const WallOptions& options) {
  TriangleMesh mesh;
  const bool rough = options.roughness > 0.0;
  const int rows =
      rough ? std::max(1, static_cast<int>(std::ceil(options.height / options.resolution))) : 1;
  for (const Loop& simple : loops) {
    Loop loop;
    if (rough) {
      for (std::size_t k = 0; k < simple.size(); ++k) {
        const Vec2& a = simple[k];
        const Vec2& b = simple[(k + 1) % simple.size()];
        const int pieces =
            std::max(1, static_cast<int>(std::ceil((b - a).norm() / options.resolution)));
        for (int s = 0; s < pieces; ++s) {
          loop.push_back(a + (b - a) * (static_cast<double>(s) / pieces));
        }
      }
    } else {
      loop = simple;
    }
    const std::size_t n = loop.size();
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (std::size_t k = 0; k < n; ++k) {
      Vec2 outward = Vec2::Zero();  // into the solid: right of the walking direction
      if (rough) {
        const Vec2 d0 = (loop[k] - loop[(k + n - 1) % n]).normalized();
        const Vec2 d1 = (loop[(k + 1) % n] - loop[k]).normalized();
        outward = -leftNormal(d0 + d1);
        outward = outward.norm() > 1e-9 ? outward.normalized() : -leftNormal(d1);
      }
      for (int r = 0; r <= rows; ++r) {
        const double z = options.height * r / rows;
        Vec2 p = loop[k];
        if (rough) {
          p += outward * (options.roughness * valueNoise(Vec3(loop[k].x(), loop[k].y(), z),
                                                         options.feature_size, options.seed));
        }
        mesh.vertices.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(z));
      }
    }
    const auto stride = static_cast<std::uint32_t>(rows + 1);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t c0 = base + static_cast<std::uint32_t>(k) * stride;
      const std::uint32_t c1 = base + static_cast<std::uint32_t>((k + 1) % n) * stride;
      for (std::uint32_t r = 0; r < stride - 1; ++r) {
        // a = (k+1, r), b = (k, r), c = (k, r+1), d = (k+1, r+1): normal towards the free side.
        mesh.triangles.push_back({c1 + r, c0 + r, c0 + r + 1});
        mesh.triangles.push_back({c1 + r, c0 + r + 1, c1 + r + 1});
      }
    }
  }
  return mesh;
}

TriangleMesh enclosure(const Eigen::AlignedBox2d& box, double height) {
  TriangleMesh mesh;
  const Vec2 lo = box.min();
  const Vec2 hi = box.max();
  const Vec3 c00(lo.x(), lo.y(), 0.0);
  const Vec3 c10(hi.x(), lo.y(), 0.0);
  const Vec3 c11(hi.x(), hi.y(), 0.0);
  const Vec3 c01(lo.x(), hi.y(), 0.0);
  const Vec3 up(0.0, 0.0, height);
  addQuad(mesh, c00, c10, c11, c01);                      // floor, facing up
  addQuad(mesh, c00 + up, c01 + up, c11 + up, c10 + up);  // ceiling, facing down
  // Side walls facing inwards: the solid rock between the walls is closed too.
  addQuad(mesh, c00, c00 + up, c10 + up, c10);
  addQuad(mesh, c10, c10 + up, c11 + up, c11);
  addQuad(mesh, c11, c11 + up, c01 + up, c01);
  addQuad(mesh, c01, c01 + up, c00 + up, c00);
  return mesh;
}

void addHeightfield(TriangleMesh& mesh, const Eigen::AlignedBox2d& box, double resolution,
                    const std::function<double(const Vec2&)>& height) {
  const Vec2 size = box.sizes();
  const int nx = std::max(1, static_cast<int>(std::ceil(size.x() / resolution)));
  const int ny = std::max(1, static_cast<int>(std::ceil(size.y() / resolution)));
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  auto index = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const Vec2 xy(box.min().x() + size.x() * i / nx, box.min().y() + size.y() * j / ny);
      const double z = std::max(0.0, height(xy));
      mesh.vertices.emplace_back(static_cast<float>(xy.x()), static_cast<float>(xy.y()),
                                 static_cast<float>(z));
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      // Counter-clockwise seen from above: normal up.
      mesh.triangles.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
      mesh.triangles.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
    }
  }
  // Sides: each boundary edge of the top down to z = 0, and the bottom, facing out.
  auto bottomOf = [&](std::uint32_t top) {
    Vec3f v = mesh.vertices[top];
    v.z() = 0.0F;
    mesh.vertices.push_back(v);
    return static_cast<std::uint32_t>(mesh.vertices.size() - 1);
  };
  std::vector<std::uint32_t> ring;  // boundary vertices counter-clockwise seen from above
  for (int i = 0; i < nx; ++i) ring.push_back(index(i, 0));
  for (int j = 0; j < ny; ++j) ring.push_back(index(nx, j));
  for (int i = nx; i > 0; --i) ring.push_back(index(i, ny));
  for (int j = ny; j > 0; --j) ring.push_back(index(0, j));
  std::vector<std::uint32_t> low;
  low.reserve(ring.size());
  for (const auto v : ring) low.push_back(bottomOf(v));
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const std::size_t k1 = (k + 1) % ring.size();
    // Walking counter-clockwise, the outside is on the right: a-b on the bottom, then up.
    mesh.triangles.push_back({low[k], low[k1], ring[k1]});
    mesh.triangles.push_back({low[k], ring[k1], ring[k]});
  }
  const Vec3 lo(box.min().x(), box.min().y(), 0.0);
  const Vec3 hi(box.max().x(), box.max().y(), 0.0);
  addQuad(mesh, lo, Vec3(lo.x(), hi.y(), 0.0), hi, Vec3(hi.x(), lo.y(), 0.0));  // facing down
}

void addPrismY(TriangleMesh& mesh, std::vector<Vec2> profile_xz, double y0, double y1) {
  // Orient the profile counter-clockwise in (x, z); seen from -y that is clockwise, so the cap at
  // y0 (facing -y) lists the vertices in reverse.
  double area = 0.0;
  for (std::size_t i = 0; i < profile_xz.size(); ++i) {
    area += cross2(profile_xz[i], profile_xz[(i + 1) % profile_xz.size()]);
  }
  if (area < 0.0) {
    std::reverse(profile_xz.begin(), profile_xz.end());
  }
  const std::size_t n = profile_xz.size();
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  for (const double y : {y0, y1}) {
    for (const Vec2& q : profile_xz) {
      mesh.vertices.emplace_back(static_cast<float>(q.x()), static_cast<float>(y),
                                 static_cast<float>(q.y()));
    }
  }
  const auto a = [&](std::size_t i) { return base + static_cast<std::uint32_t>(i % n); };
  const auto b = [&](std::size_t i) { return base + static_cast<std::uint32_t>(n + i % n); };
  for (std::size_t i = 1; i + 1 < n; ++i) {
    // (x, z) counter-clockwise has normal -y under (x, y, z): (e_x, 0, e_z) x (f_x, 0, f_z).
    mesh.triangles.push_back({a(0), a(i), a(i + 1)});
    mesh.triangles.push_back({b(0), b(i + 1), b(i)});
  }
  for (std::size_t i = 0; i < n; ++i) {
    mesh.triangles.push_back({a(i), b(i), b(i + 1)});
    mesh.triangles.push_back({a(i), b(i + 1), a(i + 1)});
  }
}

TriangleMesh boxSpace(const std::vector<Eigen::AlignedBox3d>& free_boxes) {
  std::array<std::vector<double>, 3> cuts;
  for (const auto& b : free_boxes) {
    for (int d = 0; d < 3; ++d) {
      cuts[d].push_back(b.min()[d]);
      cuts[d].push_back(b.max()[d]);
    }
  }
  for (auto& c : cuts) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  const std::array<int, 3> n{static_cast<int>(cuts[0].size()) - 1,
                             static_cast<int>(cuts[1].size()) - 1,
                             static_cast<int>(cuts[2].size()) - 1};
  auto isFree = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) {
      return false;
    }
    const Vec3 c(0.5 * (cuts[0][i] + cuts[0][i + 1]), 0.5 * (cuts[1][j] + cuts[1][j + 1]),
                 0.5 * (cuts[2][k] + cuts[2][k + 1]));
    return std::any_of(free_boxes.begin(), free_boxes.end(),
                       [&](const Eigen::AlignedBox3d& b) { return b.contains(c); });
  };
  TriangleMesh mesh;
  for (int k = 0; k < n[2]; ++k) {
    for (int j = 0; j < n[1]; ++j) {
      for (int i = 0; i < n[0]; ++i) {
        if (!isFree(i, j, k)) {
          continue;
        }
        const Vec3 lo(cuts[0][i], cuts[1][j], cuts[2][k]);
        const Vec3 hi(cuts[0][i + 1], cuts[1][j + 1], cuts[2][k + 1]);
        // Each face towards a solid neighbour, facing into this free cell.
        if (!isFree(i, j, k - 1)) {  // floor, facing up
          addQuad(mesh, lo, {hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()},
                  {lo.x(), hi.y(), lo.z()});
        }
        if (!isFree(i, j, k + 1)) {  // ceiling, facing down
          addQuad(mesh, {lo.x(), lo.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}, hi,
                  {hi.x(), lo.y(), hi.z()});
        }
        if (!isFree(i - 1, j, k)) {  // facing +x
          addQuad(mesh, lo, {lo.x(), hi.y(), lo.z()}, {lo.x(), hi.y(), hi.z()},
                  {lo.x(), lo.y(), hi.z()});
        }
        if (!isFree(i + 1, j, k)) {  // facing -x
          addQuad(mesh, {hi.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), hi.z()}, hi,
                  {hi.x(), hi.y(), lo.z()});
        }
        if (!isFree(i, j - 1, k)) {  // facing +y
          addQuad(mesh, lo, {lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()},
                  {hi.x(), lo.y(), lo.z()});
        }
        if (!isFree(i, j + 1, k)) {  // facing -y
          addQuad(mesh, {lo.x(), hi.y(), lo.z()}, {hi.x(), hi.y(), lo.z()}, hi,
                  {lo.x(), hi.y(), hi.z()});
        }
      }
    }
  }
  return mesh;
}

}  // namespace burrow::sim::detail
