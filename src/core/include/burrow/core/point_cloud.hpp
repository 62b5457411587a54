#pragma once
/// @file
/// Point cloud types shared by sensors, processing and planning.

#include <cstdint>
#include <vector>

#include "burrow/core/frames.hpp"
#include "burrow/core/types.hpp"

namespace burrow {

/// Which return of a firing a point is (VLP-16 dual-return mode, thesis §6.3.2).
enum class ReturnType : std::uint8_t {
  Single = 0,     ///< single-return mode, or the driver did not say
  Strongest = 1,  ///< dual mode: the strongest return (dust is usually here)
  Last = 2,       ///< dual mode: the last return (the wall behind the dust)
  Both = 3,       ///< dual mode: strongest and last coincide
};

/// One LIDAR return. Coordinates are in the frame of the owning cloud [m].
struct Point {
  float x{0.0F};
  float y{0.0F};
  float z{0.0F};
  float intensity{0.0F};            ///< [0, 255] for the VLP-16
  std::uint16_t ring{0};            ///< laser index, 0 = lowest elevation
  ReturnType return_type{ReturnType::Single};
  std::uint8_t reserved{0};

  [[nodiscard]] Vec3f xyz() const { return {x, y, z}; }
};

/// A cloud with its acquisition time and frame.
struct PointCloud {
  double stamp{0.0};          ///< acquisition time [s] (end of the sweep)
  Frame frame{Frame::Sensor};
  std::vector<Point> points;

  [[nodiscard]] bool empty() const { return points.empty(); }
  [[nodiscard]] std::size_t size() const { return points.size(); }
};

}  // namespace burrow
