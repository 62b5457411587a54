#include "burrow/vehicle/vehicle_model.hpp"

namespace burrow::sim {

VehicleModel::~VehicleModel() = default;

}  // namespace burrow::sim
