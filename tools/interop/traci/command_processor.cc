#include "tools/interop/traci/command_processor.h"

#include <libsumo/TraCIConstants.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "tools/interop/traci/framing.h"

namespace utm::traci {
namespace {

constexpr double kTimeEpsilon = 1e-6;  // [s]

bool IsInvalid(double v) { return v == libsumo::INVALID_DOUBLE_VALUE; }

std::string Hex(int v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s = "0x";
  s += kDigits[(v >> 4) & 0xF];
  s += kDigits[v & 0xF];
  return s;
}

int ResponseId(int command) { return command + 0x10; }

std::string DomainName(int command) {
  switch (command) {
    case libsumo::CMD_GET_VEHICLE_VARIABLE:
    case libsumo::CMD_SET_VEHICLE_VARIABLE:
    case libsumo::CMD_SUBSCRIBE_VEHICLE_VARIABLE:
    case libsumo::CMD_SUBSCRIBE_VEHICLE_CONTEXT:
      return "Vehicle";
    default:
      return "Simulation";
  }
}

/// Reads an integer-like typed value (int, byte or ubyte), as clients differ in what they send.
bool ReadIntegral(Reader& r, int* value) {
  const int type = r.UByte();
  switch (type) {
    case libsumo::TYPE_INTEGER:
      *value = r.Int();
      break;
    case libsumo::TYPE_BYTE:
      *value = r.Byte();
      break;
    case libsumo::TYPE_UBYTE:
      *value = r.UByte();
      break;
    default:
      r.Fail();
  }
  return r.ok();
}

/// The reason a request could not be read: the limit it broke, else `otherwise`.
std::string Why(const Reader& r, const std::string& what, const std::string& otherwise) {
  return what + ": " + (r.limit_error().empty() ? otherwise : r.limit_error() + ".");
}

bool ParseBool(const std::string& v, bool* out) {
  if (v == "1" || v == "true" || v == "True" || v == "on") {
    *out = true;
    return true;
  }
  if (v == "0" || v == "false" || v == "False" || v == "off") {
    *out = false;
    return true;
  }
  return false;
}

}  // namespace

CommandProcessor::CommandProcessor(Backend& backend, std::string version, CommandLimits limits)
    : backend_(backend), version_(std::move(version)), limits_(limits) {}

double CommandProcessor::StepTarget(double requested) const {
  return requested == 0.0 ? backend_.Time() + backend_.DeltaT() : requested;
}

bool CommandProcessor::Reached(double target) const {
  return backend_.Time() >= target - kTimeEpsilon;
}

CommandProcessor::Outcome CommandProcessor::ProcessMessage(ClientSession& session,
                                                           std::vector<std::uint8_t>&& body,
                                                           Writer* out) {
  session.message = std::move(body);
  session.resume_at = 0;
  session.commands_run = 0;
  return RunCommands(session, 0, out);
}

CommandProcessor::Outcome CommandProcessor::ProcessMessage(ClientSession& session,
                                                           std::span<const std::uint8_t> body,
                                                           Writer* out) {
  return ProcessMessage(session, std::vector<std::uint8_t>(body.begin(), body.end()), out);
}

std::size_t CommandProcessor::AnswerBudget(const Writer& out) const {
  return out.size() >= limits_.max_answer_bytes ? 0 : limits_.max_answer_bytes - out.size();
}

CommandProcessor::Outcome CommandProcessor::ResumeAfterStep(ClientSession& session, Writer* out) {
  Writer results;
  std::int32_t count = 0;
  std::string overflow;  // why results were left out
  const std::size_t budget = AnswerBudget(*out);
  const double now = backend_.Time();
  auto& subs = session.subscriptions;
  for (auto it = subs.begin(); it != subs.end();) {
    if (!IsInvalid(it->end) && now > it->end + kTimeEpsilon) {
      it = subs.erase(it);  // ended
      continue;
    }
    if (!IsInvalid(it->begin) && now < it->begin - kTimeEpsilon) {
      ++it;  // not yet active
      continue;
    }
    const std::size_t left = budget - std::min(budget, results.size());
    const ResultWrite written = WriteSubscriptionResult(*it, &results, left);
    if (written == ResultWrite::kGone) {
      it = subs.erase(it);  // the vehicle left the simulation, as SUMO drops the subscription
      continue;
    }
    if (written == ResultWrite::kTooLarge) {
      overflow = "Subscription results passed " + std::to_string(limits_.max_answer_bytes) +
                 " bytes, the server's limit; the results from '" + it->object_id +
                 "' on are left out of this step.";
      break;
    }
    ++count;
    ++it;
  }
  AppendStatus(*out, libsumo::CMD_SIMSTEP,
               overflow.empty() ? libsumo::RTYPE_OK : libsumo::RTYPE_ERR, overflow);
  out->Int(count);
  out->Raw(results.bytes());
  return RunCommands(session, session.resume_at, out);
}

void CommandProcessor::AfterStep() {
  for (auto it = parameters_.begin(); it != parameters_.end();) {
    if (backend_.Vehicle(it->first)) {
      ++it;
      continue;
    }
    for (const auto& [key, value] : it->second) {
      parameter_bytes_ -= key.size() + value.size() + kParameterEntryBytes;
    }
    it = parameters_.erase(it);
  }
}

bool CommandProcessor::StoreParameter(const std::string& id, const std::string& key,
                                      const std::string& value) {
  auto& stored = parameters_[id];
  const auto it = stored.find(key);
  const std::size_t old_bytes =
      it == stored.end() ? 0 : key.size() + it->second.size() + kParameterEntryBytes;
  const std::size_t new_bytes = key.size() + value.size() + kParameterEntryBytes;
  if (parameter_bytes_ - old_bytes + new_bytes > limits_.max_parameter_bytes) {
    if (stored.empty()) parameters_.erase(id);
    return false;
  }
  parameter_bytes_ = parameter_bytes_ - old_bytes + new_bytes;
  stored[key] = value;
  return true;
}

CommandProcessor::Outcome CommandProcessor::RunCommands(ClientSession& session, std::size_t from,
                                                        Writer* out) {
  CommandCursor cursor(std::span<const std::uint8_t>(session.message).subspan(from));
  CommandView cmd;
  while (true) {
    const CommandCursor::Result r = cursor.Next(&cmd);
    if (r == CommandCursor::Result::kEnd) return {};
    if (r == CommandCursor::Result::kMalformed) {
      AppendStatus(*out, cursor.malformed_id(), libsumo::RTYPE_ERR,
                   "Malformed command: length field does not fit the message.");
      return {};
    }
    // Bounds on one message (checked before the command runs): its answer stays bounded.
    if (++session.commands_run > limits_.max_commands_per_message) {
      AppendStatus(*out, cmd.id, libsumo::RTYPE_ERR,
                   "The message holds more than " +
                       std::to_string(limits_.max_commands_per_message) +
                       " commands, the server's limit; the rest of it is skipped.");
      return {};
    }
    if (out->size() >= limits_.max_answer_bytes) {
      AppendStatus(*out, cmd.id, libsumo::RTYPE_ERR,
                   "The answer to this message reached " +
                       std::to_string(limits_.max_answer_bytes) +
                       " bytes, the server's limit; the rest of the message is skipped.");
      return {};
    }
    switch (cmd.id) {
      case libsumo::CMD_GETVERSION:
        Version(out);
        break;
      case libsumo::CMD_SIMSTEP: {
        Reader reader(cmd.content);
        const double requested = reader.Double();
        if (!reader.ok() || !reader.at_end() || !std::isfinite(requested)) {
          AppendStatus(*out, cmd.id, libsumo::RTYPE_ERR,
                       "simulationStep needs exactly one finite double (target time).");
          break;
        }
        session.resume_at = from + cursor.position();
        return {Action::kStep, StepTarget(requested)};
      }
      case libsumo::CMD_SETORDER:
        SetOrder(session, cmd.content, out);
        break;
      case libsumo::CMD_CLOSE:
        AppendStatus(*out, cmd.id, libsumo::RTYPE_OK, "");
        return {Action::kClose, 0.0};
      case libsumo::CMD_GET_VEHICLE_VARIABLE:
      case libsumo::CMD_GET_SIM_VARIABLE:
        GetVariable(cmd.id, cmd.content, out);
        break;
      case libsumo::CMD_SET_VEHICLE_VARIABLE:
        SetVehicleVariable(cmd.content, out);
        break;
      case libsumo::CMD_SUBSCRIBE_VEHICLE_VARIABLE:
      case libsumo::CMD_SUBSCRIBE_SIM_VARIABLE:
      case libsumo::CMD_SUBSCRIBE_VEHICLE_CONTEXT:
        Subscribe(session, cmd.id, cmd.content, out);
        break;
      default:
        AppendStatus(*out, cmd.id, libsumo::RTYPE_NOTIMPLEMENTED,
                     "Command " + Hex(cmd.id) + " is not implemented by the UTM TraCI server.");
    }
  }
}

void CommandProcessor::Version(Writer* out) {
  AppendStatus(*out, libsumo::CMD_GETVERSION, libsumo::RTYPE_OK, "");
  Writer content;
  content.Int(libsumo::TRACI_VERSION);
  content.String(version_);
  AppendCommand(*out, libsumo::CMD_GETVERSION, content.bytes());
}

void CommandProcessor::SetOrder(ClientSession& session, std::span<const std::uint8_t> content,
                                Writer* out) {
  Reader reader(content, ReadLimits{limits_.max_string_bytes, limits_.max_list_items});
  const std::int32_t order = reader.Int();
  if (!reader.ok() || !reader.at_end()) {
    AppendStatus(*out, libsumo::CMD_SETORDER, libsumo::RTYPE_ERR,
                 "setOrder needs exactly one int32 (the client's order).");
    return;
  }
  std::string error;
  if (session.set_order && !session.set_order(order, &error)) {
    AppendStatus(*out, libsumo::CMD_SETORDER, libsumo::RTYPE_ERR, error);
    return;
  }
  AppendStatus(*out, libsumo::CMD_SETORDER, libsumo::RTYPE_OK, "");
}

VarStatus CommandProcessor::WriteVariable(int domain_command, int var, const std::string& id,
                                          Reader& arg, Writer& out, std::string* error) {
  if (domain_command == libsumo::CMD_GET_VEHICLE_VARIABLE ||
      domain_command == libsumo::CMD_SUBSCRIBE_VEHICLE_VARIABLE ||
      domain_command == libsumo::CMD_SUBSCRIBE_VEHICLE_CONTEXT) {
    return WriteVehicleVariable(backend_, parameters_, var, id, arg, out, error);
  }
  return WriteSimulationVariable(backend_, var, arg, out, error);
}

void CommandProcessor::GetVariable(int command, std::span<const std::uint8_t> content,
                                   Writer* out) {
  Reader reader(content, ReadLimits{limits_.max_string_bytes, limits_.max_list_items});
  const int var = reader.UByte();
  const std::string id = reader.String();
  if (!reader.ok()) {
    AppendStatus(*out, command, libsumo::RTYPE_ERR,
                 Why(reader, "Get " + DomainName(command) + " Variable", "truncated request."));
    return;
  }
  Writer value;
  std::string error;
  const VarStatus status = WriteVariable(command, var, id, reader, value, &error);
  if (status == VarStatus::kUnsupported) {
    AppendStatus(*out, command, libsumo::RTYPE_NOTIMPLEMENTED,
                 "Get " + DomainName(command) + " Variable: unsupported variable " + Hex(var) +
                     " specified.");
    return;
  }
  if (status == VarStatus::kError || !reader.at_end()) {
    AppendStatus(*out, command, libsumo::RTYPE_ERR,
                 !reader.limit_error().empty()
                     ? Why(reader, "Get " + DomainName(command) + " Variable", "")
                 : status == VarStatus::kError
                     ? error
                     : "Get " + DomainName(command) + " Variable: trailing bytes in request.");
    return;
  }
  AppendStatus(*out, command, libsumo::RTYPE_OK, "");
  Writer response;
  response.UByte(var);
  response.String(id);
  response.Raw(value.bytes());
  AppendCommand(*out, ResponseId(command), response.bytes());
}

void CommandProcessor::SetVehicleVariable(std::span<const std::uint8_t> content, Writer* out) {
  constexpr int kCmd = libsumo::CMD_SET_VEHICLE_VARIABLE;
  Reader r(content, ReadLimits{limits_.max_string_bytes, limits_.max_list_items});
  const int var = r.UByte();
  const std::string id = r.String();
  if (!r.ok()) {
    AppendStatus(*out, kCmd, libsumo::RTYPE_ERR,
                 Why(r, "Change Vehicle State", "truncated request."));
    return;
  }
  std::string error;
  if (var == libsumo::MOVE_TO_XY) {
    MoveToXY(id, r, out);
    return;
  }
  if (var == libsumo::VAR_SPEED) {
    const double speed = r.TypedDouble();
    if (!r.ok() || !r.at_end() || !std::isfinite(speed)) {
      AppendStatus(*out, kCmd, libsumo::RTYPE_ERR, "setSpeed needs one finite double [m/s].");
      return;
    }
    if (!backend_.SetSpeed(id, speed, &error)) {
      AppendStatus(*out, kCmd, libsumo::RTYPE_ERR, error);
      return;
    }
    AppendStatus(*out, kCmd, libsumo::RTYPE_OK, "");
    return;
  }
  if (var == libsumo::VAR_PARAMETER) {
    const std::int32_t n = r.Compound();
    const std::string key = n == 2 ? r.TypedString() : "";
    const std::string value = n == 2 ? r.TypedString() : "";
    if (!r.ok() || n != 2 || !r.at_end()) {
      AppendStatus(*out, kCmd, libsumo::RTYPE_ERR,
                   Why(r, "setParameter", "needs a compound of two strings (key, value)."));
      return;
    }
    const std::optional<VehicleState> state = backend_.Vehicle(id);
    if (!state) {
      AppendStatus(*out, kCmd, libsumo::RTYPE_ERR, "Vehicle '" + id + "' is not known.");
      return;
    }
    if (key == kExternalControlKey) {
      bool external = false;
      if (!ParseBool(value, &external)) {
        AppendStatus(*out, kCmd, libsumo::RTYPE_ERR,
                     "utm.external must be 1/0 or true/false, got '" + value + "'.");
        return;
      }
      if (!backend_.SetExternalControl(id, external, &error)) {
        AppendStatus(*out, kCmd, libsumo::RTYPE_ERR, error);
        return;
      }
    } else if (key == kAltitudeKey) {
      char* end = nullptr;
      const double z = std::strtod(value.c_str(), &end);
      if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(z)) {
        AppendStatus(*out, kCmd, libsumo::RTYPE_ERR,
                     "utm.z must be an altitude in metres, got '" + value + "'.");
        return;
      }
      if (!backend_.MoveToXY(id, state->position.x(), state->position.y(), z, std::nullopt,
                             &error)) {
        AppendStatus(*out, kCmd, libsumo::RTYPE_ERR, error);
        return;
      }
    } else if (!StoreParameter(id, key, value)) {
      AppendStatus(*out, kCmd, libsumo::RTYPE_ERR,
                   "setParameter: the stored parameters would pass " +
                       std::to_string(limits_.max_parameter_bytes) + " bytes, the server's limit.");
      return;
    }
    AppendStatus(*out, kCmd, libsumo::RTYPE_OK, "");
    return;
  }
  AppendStatus(*out, kCmd, libsumo::RTYPE_NOTIMPLEMENTED,
               "Change Vehicle State: unsupported variable " + Hex(var) + " specified.");
}

void CommandProcessor::MoveToXY(const std::string& id, Reader& r, Writer* out) {
  constexpr int kCmd = libsumo::CMD_SET_VEHICLE_VARIABLE;
  std::string error;
  // Compound: edge, lane, x, y[, angle[, keepRoute[, matchThreshold[, z (UTM extension)]]]].
  const std::int32_t n = r.Compound();
  std::string edge;
  int lane = 0;
  double x = 0.0;
  double y = 0.0;
  std::optional<double> angle;
  std::optional<double> z;
  if (r.ok() && n >= 4 && n <= 8) {
    edge = r.TypedString();
    ReadIntegral(r, &lane);
    x = r.TypedDouble();
    y = r.TypedDouble();
    if (n >= 5) {
      const double a = r.TypedDouble();
      if (!IsInvalid(a)) angle = a;
    }
    int keep_route = 0;
    if (n >= 6) ReadIntegral(r, &keep_route);
    if (n >= 7) r.TypedDouble();  // matchThreshold: no road network to match against
    if (n >= 8) z = r.TypedDouble();
  } else {
    r.Fail();
  }
  if (!r.ok() || !r.at_end()) {
    AppendStatus(*out, kCmd, libsumo::RTYPE_ERR,
                 Why(r, "moveToXY",
                     "needs a compound of 4 to 8 items: edge, lane, x, y, angle, keepRoute, "
                     "matchThreshold, z."));
    return;
  }
  if (!std::isfinite(x) || !std::isfinite(y) || (z && !std::isfinite(*z)) ||
      (angle && !std::isfinite(*angle))) {
    AppendStatus(*out, kCmd, libsumo::RTYPE_ERR, "moveToXY: coordinates must be finite.");
    return;
  }
  if (!backend_.MoveToXY(id, x, y, z, angle, &error)) {
    AppendStatus(*out, kCmd, libsumo::RTYPE_ERR, error);
    return;
  }
  AppendStatus(*out, kCmd, libsumo::RTYPE_OK, "");
}

void CommandProcessor::WriteSubscribedVariables(const Subscription& s, int domain_command,
                                                const std::string& id, Writer& content) {
  for (std::size_t i = 0; i < s.variables.size(); ++i) {
    Reader arg(s.args[i]);
    Writer value;
    std::string var_error;
    const VarStatus status =
        WriteVariable(domain_command, s.variables[i], id, arg, value, &var_error);
    content.UByte(s.variables[i]);
    if (status == VarStatus::kOk) {
      content.UByte(libsumo::RTYPE_OK);
      content.Raw(value.bytes());
    } else {
      content.UByte(libsumo::RTYPE_ERR);
      content.TypedString(status == VarStatus::kUnsupported ? "unsupported variable" : var_error);
    }
  }
}

CommandProcessor::ResultWrite CommandProcessor::WriteSubscriptionResult(const Subscription& s,
                                                                        Writer* out,
                                                                        std::size_t budget) {
  const bool vehicle = s.command != libsumo::CMD_SUBSCRIBE_SIM_VARIABLE;
  if (vehicle && !backend_.Vehicle(s.object_id)) return ResultWrite::kGone;
  Writer content;
  content.String(s.object_id);
  if (s.command == libsumo::CMD_SUBSCRIBE_VEHICLE_CONTEXT) {
    // Context: domain, variable count, object count, then per object its id and variables.
    const std::vector<std::string> near = backend_.VehiclesWithin(s.object_id, s.range);
    content.UByte(s.context_domain);
    content.UByte(static_cast<int>(s.variables.size()));
    content.Int(static_cast<std::int32_t>(near.size()));
    for (const std::string& id : near) {
      if (content.size() > budget) return ResultWrite::kTooLarge;
      content.String(id);
      WriteSubscribedVariables(s, s.context_domain, id, content);
    }
  } else {
    content.UByte(static_cast<int>(s.variables.size()));
    WriteSubscribedVariables(s, s.command, s.object_id, content);
  }
  if (content.size() + 6 > budget) return ResultWrite::kTooLarge;
  out->UByte(0);
  out->Int(static_cast<std::int32_t>(content.size() + 6));
  out->UByte(ResponseId(s.command));
  out->Raw(content.bytes());
  return ResultWrite::kWritten;
}

void CommandProcessor::Subscribe(ClientSession& session, int command,
                                 std::span<const std::uint8_t> content, Writer* out) {
  Reader r(content, ReadLimits{limits_.max_string_bytes, limits_.max_list_items});
  Subscription s;
  s.command = command;
  s.begin = r.Double();
  s.end = r.Double();
  s.object_id = r.String();
  const bool context = command == libsumo::CMD_SUBSCRIBE_VEHICLE_CONTEXT;
  if (context) {
    s.context_domain = r.UByte();
    s.range = r.Double();
  }
  const int n = r.UByte();
  std::size_t stored_bytes = s.object_id.size();
  for (int i = 0; i < n && r.ok(); ++i) {
    const int var = r.UByte();
    std::vector<std::uint8_t> arg;
    if (VariableHasParameter(var)) {
      const std::size_t start = r.position();
      r.TypedString();
      if (r.ok())
        arg.assign(content.begin() + static_cast<std::ptrdiff_t>(start),
                   content.begin() + static_cast<std::ptrdiff_t>(r.position()));
    }
    stored_bytes += arg.size();
    s.variables.push_back(var);
    s.args.push_back(std::move(arg));
  }
  if (!r.ok() || !r.at_end() || !std::isfinite(s.begin) || !std::isfinite(s.end)) {
    AppendStatus(*out, command, libsumo::RTYPE_ERR,
                 Why(r, "Subscription", "malformed request (begin, end, id, variables)."));
    return;
  }
  if (stored_bytes > limits_.max_string_bytes) {
    AppendStatus(*out, command, libsumo::RTYPE_ERR,
                 "Subscription: its id and parameter keys take " + std::to_string(stored_bytes) +
                     " bytes, over the server's limit of " +
                     std::to_string(limits_.max_string_bytes) + " bytes.");
    return;
  }
  if (context && r.ok() &&
      (s.context_domain != libsumo::CMD_GET_VEHICLE_VARIABLE || !std::isfinite(s.range) ||
       s.range < 0.0)) {
    AppendStatus(*out, command, libsumo::RTYPE_ERR,
                 "Context subscription: only the vehicle domain (" +
                     Hex(libsumo::CMD_GET_VEHICLE_VARIABLE) + ") with a finite range >= 0 m.");
    return;
  }
  auto same = [&](const Subscription& o) {
    return o.command == command && o.object_id == s.object_id &&
           o.context_domain == s.context_domain;
  };
  auto& subs = session.subscriptions;
  if (s.variables.empty()) {  // unsubscribe
    std::erase_if(subs, same);
    AppendStatus(*out, command, libsumo::RTYPE_OK, "");
    return;
  }
  if (!IsInvalid(s.end) && s.end < backend_.Time() - kTimeEpsilon) {
    AppendStatus(*out, command, libsumo::RTYPE_ERR, "Subscription has ended.");
    return;
  }
  if (subs.size() >= limits_.max_subscriptions && std::none_of(subs.begin(), subs.end(), same)) {
    AppendStatus(*out, command, libsumo::RTYPE_ERR,
                 "Subscription refused: a client may hold at most " +
                     std::to_string(limits_.max_subscriptions) + " subscriptions.");
    return;
  }
  // Evaluate once now (for a context: on the ego vehicle): this both validates the request and
  // gives the immediate answer.
  for (std::size_t i = 0; i < s.variables.size(); ++i) {
    Reader arg(s.args[i]);
    Writer ignored;
    std::string error;
    const VarStatus status =
        WriteVariable(command, s.variables[i], s.object_id, arg, ignored, &error);
    if (status != VarStatus::kOk) {
      AppendStatus(
          *out, command, libsumo::RTYPE_ERR,
          "Subscription to " + DomainName(command) + " '" + s.object_id + "' failed: " +
              (status == VarStatus::kUnsupported ? "unsupported variable " + Hex(s.variables[i])
                                                 : error));
      return;
    }
  }
  Writer result;
  if (WriteSubscriptionResult(s, &result, AnswerBudget(*out)) == ResultWrite::kTooLarge) {
    AppendStatus(*out, command, libsumo::RTYPE_ERR,
                 "Subscription refused: its result passes " +
                     std::to_string(limits_.max_answer_bytes) + " bytes, the server's limit.");
    return;
  }
  std::erase_if(subs, same);
  subs.push_back(std::move(s));
  AppendStatus(*out, command, libsumo::RTYPE_OK, "");
  out->Raw(result.bytes());
}

}  // namespace utm::traci
