#include "burrow/mapping/traversability_layer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "burrow/core/error.hpp"

namespace burrow {

std::string_view toString(Traversability traversability) {
  switch (traversability) {
    case Traversability::Unknown:
      return "unknown";
    case Traversability::Easy:
      return "easy";
    case Traversability::Difficult:
      return "difficult";
    case Traversability::Untraversable:
      return "untraversable";
  }
  return "invalid";
}

TraversabilityLayer::TraversabilityLayer(const Vec2& origin, double resolution, const Index2& dims,
                                         Traversability fill) {
  reset(origin, resolution, dims, fill);
}

void TraversabilityLayer::reset(const Vec2& origin, double resolution, const Index2& dims,
                                Traversability fill) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw ConfigError("TraversabilityLayer: resolution must be positive, got " +
                      std::to_string(resolution));
  }
  if ((dims.array() <= 0).any()) {
    throw ConfigError("TraversabilityLayer: dims must be positive, got " +
                      std::to_string(dims.x()) + " x " + std::to_string(dims.y()));
  }
  if (!origin.allFinite()) {
    throw ConfigError("TraversabilityLayer: origin must be finite");
  }
  origin_ = origin;
  resolution_ = resolution;
  dims_ = dims;
  cells_.assign(static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()), fill);
}

std::optional<Index2> TraversabilityLayer::find(const Vec2& xy) const {
  if (!xy.allFinite() || cells_.empty()) {
    return std::nullopt;
  }
  const Vec2 q = ((xy - origin_) / resolution_).array().floor();
  if ((q.array() < 0.0).any() || q.x() >= dims_.x() || q.y() >= dims_.y()) {
    return std::nullopt;
  }
  return Index2(q.cast<int>());
}

Vec2 TraversabilityLayer::center(const Index2& cell) const {
  return origin_ + (cell.cast<double>() + Vec2::Constant(0.5)) * resolution_;
}

Traversability TraversabilityLayer::atPoint(const Vec2& xy) const {
  const auto c = find(xy);
  return c ? cells_[linear(*c)] : Traversability::Unknown;
}

void TraversabilityLayer::fillBox(const Vec2& min, const Vec2& max, Traversability value) {
  for (int j = 0; j < dims_.y(); ++j) {
    for (int i = 0; i < dims_.x(); ++i) {
      const Vec2 c = center(Index2(i, j));
      if ((c.array() >= min.array()).all() && (c.array() <= max.array()).all()) {
        cells_[linear(Index2(i, j))] = value;
      }
    }
  }
}

std::size_t TraversabilityLayer::count(Traversability value) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), value));
}

}  // namespace burrow
