// Parameter validation for burrow::cloud. Messages name the field and the bad value.

#include <cmath>
#include <string>

#include "burrow/cloud/dust_filter.hpp"
#include "burrow/cloud/ground_surface.hpp"
#include "burrow/cloud/processor.hpp"
#include "burrow/cloud/voxel_grid.hpp"
#include "format.hpp"

namespace burrow {
namespace {

using detail::throwBadField;

void requirePositive(std::string_view field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throwBadField(field, "finite and > 0", value);
  }
}

void requireNonNegative(std::string_view field, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    throwBadField(field, "finite and >= 0", value);
  }
}

void requireFinite(std::string_view field, double value) {
  if (!std::isfinite(value)) {
    throwBadField(field, "finite", value);
  }
}

void validateBox(const Box& box, std::size_t index) {
  const std::string prefix = "crop_boxes_body[" + std::to_string(index) + "]";
  constexpr const char* kAxes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    requireFinite(prefix + ".min." + kAxes[a], box.min[a]);
    requireFinite(prefix + ".max." + kAxes[a], box.max[a]);
    if (box.min[a] > box.max[a]) {
      throwBadField(prefix + ".min." + kAxes[a], std::string("<= max.") + kAxes[a],
                    detail::formatValue(box.min[a]) + " > " + detail::formatValue(box.max[a]));
    }
  }
}

}  // namespace

void VoxelGridParams::validate() const {
  if (!std::isfinite(leaf_size_m) || leaf_size_m <= 0.0) {
    throwBadField("voxel_grid.leaf_size_m", "> 0", leaf_size_m);
  }
  if (leaf_size_m < kMinLeafSizeM) {
    throwBadField("voxel_grid.leaf_size_m", ">= " + detail::formatValue(kMinLeafSizeM),
                  leaf_size_m);
  }
  if (min_points == 0) {
    throwBadField("voxel_grid.min_points", ">= 1", min_points);
  }
}

void DustFilterParams::validate() const {
  if (half_window < 1 || half_window > 1000) {
    throwBadField("dust.half_window", "in [1, 1000]", half_window);
  }
  requirePositive("dust.variance_threshold_m2", variance_threshold_m2);
  requirePositive("dust.max_dust_range_m", max_dust_range_m);
  requireNonNegative("dust.dual_min_separation_m", dual_min_separation_m);
  requireNonNegative("dust.dual_neighbour_fraction", dual_neighbour_fraction);
  requireNonNegative("dust.majority_fraction", majority_fraction);
}

void GroundSurfaceParams::validate() const {
  auto inRange = [](std::string_view field, double value, double lo, double hi, bool open_lo) {
    if (!std::isfinite(value) || value > hi || (open_lo ? value <= lo : value < lo)) {
      throwBadField(field,
                    std::string("in ") + (open_lo ? "(" : "[") + detail::formatValue(lo) + ", " +
                        detail::formatValue(hi) + "]",
                    value);
    }
  };
  inRange("ground_surface.cell_m", cell_m, 0.05, 2.0, false);
  inRange("ground_surface.radius_m", radius_m, cell_m, 50.0, false);
  if (!std::isfinite(max_slope_deg) || max_slope_deg <= 0.0 || max_slope_deg >= 45.0) {
    throwBadField("ground_surface.max_slope_deg", "in (0, 45)", max_slope_deg);
  }
  inRange("ground_surface.max_step_m", max_step_m, 0.0, 0.5, false);
  inRange("ground_surface.max_gap_m", max_gap_m, 0.0, radius_m, false);
  inRange("ground_surface.max_spread_m", max_spread_m, 0.0, 2.0, true);
  inRange("ground_surface.margin_m", margin_m, 0.0, 0.5, false);
}

void CloudFilterParams::validate() const {
  requireNonNegative("origin_epsilon_m", origin_epsilon_m);
  requireNonNegative("min_range_m", min_range_m);
  requirePositive("max_range_m", max_range_m);
  if (min_range_m >= max_range_m) {
    throwBadField("min_range_m", "< max_range_m (" + detail::formatValue(max_range_m) + ")",
                  min_range_m);
  }
  dust.validate();

  const Eigen::Matrix4d m = T_body_sensor.matrix();
  if (!m.allFinite()) {
    throw ConfigError("T_body_sensor must be finite (got a NaN or Inf entry)");
  }
  const Mat3 r = T_body_sensor.linear();
  const double orthogonality_error = (r.transpose() * r - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality_error > 1e-6 || r.determinant() < 0.0) {
    throwBadField("T_body_sensor.rotation", "a proper rotation (R^T R = I, det = +1)",
                  "orthogonality error " + detail::formatValue(orthogonality_error) + ", det " +
                      detail::formatValue(r.determinant()));
  }
  for (std::size_t i = 0; i < crop_boxes_body.size(); ++i) {
    validateBox(crop_boxes_body[i], i);
  }
  voxel_grid.validate();
  requireFinite("ground_truncation_below_m", ground_truncation_below_m);
  ground_surface.validate();
}

std::string_view toString(CloudStatus status) {
  switch (status) {
    case CloudStatus::Empty:
      return "empty";
    case CloudStatus::Noisy:
      return "noisy";
    case CloudStatus::Usable:
      return "usable";
  }
  return "unknown";
}

}  // namespace burrow
