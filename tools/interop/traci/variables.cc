#include "tools/interop/traci/variables.h"

#include <libsumo/TraCIConstants.h>

#include <cmath>

namespace utm::traci {

bool VariableHasParameter(int var) {
  return var == libsumo::VAR_PARAMETER || var == libsumo::VAR_PARAMETER_WITH_KEY;
}

VarStatus WriteVehicleVariable(const Backend& backend, const VehicleParameters& parameters, int var,
                               std::string_view id, Reader& parameter, Writer& out,
                               std::string* error) {
  switch (var) {
    case libsumo::TRACI_ID_LIST:
      out.TypedStringList(backend.VehicleIds());
      return VarStatus::kOk;
    case libsumo::ID_COUNT:
      out.TypedInt(static_cast<std::int32_t>(backend.VehicleIds().size()));
      return VarStatus::kOk;
    case libsumo::VAR_POSITION:
    case libsumo::VAR_POSITION3D:
    case libsumo::VAR_SPEED:
    case libsumo::VAR_ANGLE:
    case libsumo::VAR_TYPE:
    case libsumo::VAR_ROUTE_ID:
    case libsumo::VAR_ROAD_ID:
    case libsumo::VAR_LANE_ID:
    case libsumo::VAR_LANEPOSITION:
    case libsumo::VAR_VEHICLECLASS:
    case libsumo::VAR_PARAMETER:
    case libsumo::VAR_PARAMETER_WITH_KEY:
      break;
    default:
      return VarStatus::kUnsupported;
  }
  const std::optional<VehicleState> state = backend.Vehicle(id);
  if (!state) {
    *error = "Vehicle '" + std::string(id) + "' is not known.";
    return VarStatus::kError;
  }
  switch (var) {
    case libsumo::VAR_POSITION:
      out.Position2D(state->position.x(), state->position.y());
      break;
    case libsumo::VAR_POSITION3D:
      out.Position3D(state->position.x(), state->position.y(), state->position.z());
      break;
    case libsumo::VAR_SPEED:
      out.TypedDouble(state->speed);
      break;
    case libsumo::VAR_ANGLE:
      out.TypedDouble(state->angle);
      break;
    case libsumo::VAR_TYPE:
      out.TypedString(state->type_id);
      break;
    case libsumo::VAR_ROUTE_ID:
      out.TypedString(state->route_id);
      break;
    case libsumo::VAR_ROAD_ID:
    case libsumo::VAR_LANE_ID:
      out.TypedString("");  // drones fly off the road network
      break;
    case libsumo::VAR_LANEPOSITION:
      out.TypedDouble(libsumo::INVALID_DOUBLE_VALUE);
      break;
    case libsumo::VAR_VEHICLECLASS:
      out.TypedString("custom1");
      break;
    case libsumo::VAR_PARAMETER:
    case libsumo::VAR_PARAMETER_WITH_KEY: {
      const std::string key = parameter.TypedString();
      if (!parameter.ok()) {
        *error = "Retrieval of a parameter requires its key as a string.";
        return VarStatus::kError;
      }
      std::string value;
      if (key == kExternalControlKey) {
        value = backend.IsExternallyControlled(id) ? "1" : "0";
      } else if (key == kAltitudeKey) {
        value = std::to_string(state->position.z());
      } else if (const auto it = parameters.find(id); it != parameters.end()) {
        if (const auto kv = it->second.find(key); kv != it->second.end()) value = kv->second;
      }
      if (var == libsumo::VAR_PARAMETER) {
        out.TypedString(value);
      } else {
        out.UByte(libsumo::TYPE_COMPOUND);
        out.Int(2);
        out.TypedString(key);
        out.TypedString(value);
      }
      break;
    }
    default:
      return VarStatus::kUnsupported;
  }
  return VarStatus::kOk;
}

VarStatus WriteSimulationVariable(const Backend& backend, int var, Reader& /*parameter*/,
                                  Writer& out, std::string* /*error*/) {
  switch (var) {
    case libsumo::VAR_TIME:
      out.TypedDouble(backend.Time());
      return VarStatus::kOk;
    case libsumo::VAR_TIME_STEP:
      out.TypedInt(static_cast<std::int32_t>(std::llround(backend.Time() * 1000.0)));
      return VarStatus::kOk;
    case libsumo::VAR_DELTA_T:
      out.TypedDouble(backend.DeltaT());
      return VarStatus::kOk;
    case libsumo::VAR_LOADED_VEHICLES_IDS:
      out.TypedStringList(backend.LoadedIds());
      return VarStatus::kOk;
    case libsumo::VAR_LOADED_VEHICLES_NUMBER:
      out.TypedInt(static_cast<std::int32_t>(backend.LoadedIds().size()));
      return VarStatus::kOk;
    case libsumo::VAR_DEPARTED_VEHICLES_IDS:
      out.TypedStringList(backend.DepartedIds());
      return VarStatus::kOk;
    case libsumo::VAR_DEPARTED_VEHICLES_NUMBER:
      out.TypedInt(static_cast<std::int32_t>(backend.DepartedIds().size()));
      return VarStatus::kOk;
    case libsumo::VAR_ARRIVED_VEHICLES_IDS:
      out.TypedStringList(backend.ArrivedIds());
      return VarStatus::kOk;
    case libsumo::VAR_ARRIVED_VEHICLES_NUMBER:
      out.TypedInt(static_cast<std::int32_t>(backend.ArrivedIds().size()));
      return VarStatus::kOk;
    case libsumo::VAR_MIN_EXPECTED_VEHICLES:
      out.TypedInt(backend.MinExpectedNumber());
      return VarStatus::kOk;
    default:
      return VarStatus::kUnsupported;
  }
}

}  // namespace utm::traci
