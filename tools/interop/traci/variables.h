// Encoding of the TraCI vehicle and simulation variables the server supports, shared by the
// get commands and the variable subscriptions.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>

#include "tools/interop/traci/backend.h"
#include "tools/interop/traci/storage.h"

namespace utm::traci {

/// Generic per-vehicle parameters set with vehicle.setParameter (key -> value), by vehicle id.
using VehicleParameters =
    std::map<std::string, std::map<std::string, std::string, std::less<>>, std::less<>>;

/// Parameter key that switches a vehicle between its policy and the TraCI client.
inline constexpr std::string_view kExternalControlKey = "utm.external";
/// Parameter key that moves a vehicle vertically to the given altitude [m] (x, y kept).
inline constexpr std::string_view kAltitudeKey = "utm.z";

/// Result of encoding one variable.
enum class VarStatus {
  kOk,           ///< the typed value was appended
  kError,        ///< *error explains (e.g. unknown vehicle); nothing appended
  kUnsupported,  ///< the variable id is not supported; nothing appended
};

/// True when `var` of the given get command (CMD_GET_VEHICLE_VARIABLE or CMD_GET_SIM_VARIABLE)
/// carries a parameter after the object id (a typed string key for VAR_PARAMETER).
bool VariableHasParameter(int var);

/// Appends the typed value of vehicle variable `var` of vehicle `id`; `parameter` holds the
/// variable's parameter (see VariableHasParameter) and is read from. TRACI_ID_LIST and
/// ID_COUNT ignore `id`.
VarStatus WriteVehicleVariable(const Backend& backend, const VehicleParameters& parameters, int var,
                               std::string_view id, Reader& parameter, Writer& out,
                               std::string* error);

/// Appends the typed value of simulation variable `var`.
VarStatus WriteSimulationVariable(const Backend& backend, int var, Reader& parameter, Writer& out,
                                  std::string* error);

}  // namespace utm::traci
