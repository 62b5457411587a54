#pragma once
// Deterministic synthetic ground for the terrain tests (fixed seeds).

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "burrow/core/types.hpp"

namespace burrow::terrain::test {

/// `n` points uniform over [x0, x1) x [y0, y1), z = height(x, y) + N(0, sigma).
inline std::vector<Vec3f> sampleGround(std::size_t n, double x0, double x1, double y0, double y1,
                                       const std::function<double(double, double)>& height,
                                       double sigma, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(x0, x1);
  std::uniform_real_distribution<double> uy(y0, y1);
  std::normal_distribution<double> noise(0.0, sigma > 0.0 ? sigma : 1.0);
  std::vector<Vec3f> points;
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = ux(rng);
    const double y = uy(rng);
    const double z = height(x, y) + (sigma > 0.0 ? noise(rng) : 0.0);
    points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  }
  return points;
}

/// Plane through (0, 0, z0) rising along +x at `slope_rad`.
inline std::function<double(double, double)> inclinedPlane(double slope_rad, double z0) {
  return [=](double x, double /*y*/) { return z0 + std::tan(slope_rad) * x; };
}

}  // namespace burrow::terrain::test
