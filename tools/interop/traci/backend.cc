#include "tools/interop/traci/backend.h"

namespace utm::traci {

bool Backend::SetSpeed(std::string_view id, double /*speed*/, std::string* error) {
  if (error) *error = "Vehicle '" + std::string(id) + "': setSpeed is not supported here.";
  return false;
}

std::vector<std::string> Backend::VehiclesWithin(std::string_view id, double radius_m) const {
  std::vector<std::string> out;
  const std::optional<VehicleState> ego = Vehicle(id);
  if (!ego) return out;
  for (std::string& other : VehicleIds()) {
    const std::optional<VehicleState> v = Vehicle(other);
    if (v && (v->position - ego->position).squaredNorm() <= radius_m * radius_m) {
      out.push_back(std::move(other));
    }
  }
  return out;
}

}  // namespace utm::traci
