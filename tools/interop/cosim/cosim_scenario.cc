#include "tools/interop/cosim/cosim_scenario.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "policy/controller_factory.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"

namespace utm::cosim {

namespace {

class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (text.empty())
      text = std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
  }
  std::string text;
};

}  // namespace

CosimSetup loadCosimScenario(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(name + ": error: cannot read co-simulation scenario");
  std::stringstream buf;
  buf << in.rdbuf();
  CosimSetup out;
  google::protobuf::TextFormat::Parser parser;
  FirstError errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(buf.str(), &out.spec)) {
    throw std::invalid_argument(name + ":" + errors.text);
  }
  const std::filesystem::path dir = file.parent_path();
  if (!out.spec.has_utm_scenario() || out.spec.utm_scenario().empty()) {
    throw std::invalid_argument(name + ": error: utm_scenario is required");
  }
  out.utm_scenario = dir / out.spec.utm_scenario();
  if (out.spec.has_sumo_cfg() && !out.spec.sumo_cfg().empty()) {
    out.sumo_cfg = dir / out.spec.sumo_cfg();
  }
  const scenario::Scenario s = scenario::loadScenario(out.utm_scenario);
  out.world = scenario::buildWorld(s, out.utm_scenario.string());
  out.controllers = policy::makeControllers(s, out.world);
  for (const proto::Delivery& d : out.spec.delivery()) {
    int index = -1;
    for (int i = 0; i < out.world.size(); ++i) {
      if (out.world.agents[i].id == d.drone()) index = i;
    }
    if (index < 0) {
      throw std::invalid_argument(name + ": error: delivery drone '" + d.drone() +
                                  "' is not an agent of " + out.utm_scenario.string());
    }
    if (out.world.agents[index].role != Role::kFriend) {
      throw std::invalid_argument(name + ": error: delivery drone '" + d.drone() +
                                  "' must have role FRIEND");
    }
    if (d.vehicle().empty()) {
      throw std::invalid_argument(name + ": error: delivery of '" + d.drone() +
                                  "' names no vehicle");
    }
    if (!(d.launch_time_s() >= 0.0) || !std::isfinite(d.launch_time_s())) {
      throw std::invalid_argument(name + ": error: launch_time_s of '" + d.drone() +
                                  "' must be >= 0 (got " + std::to_string(d.launch_time_s()) + ")");
    }
    if (!(d.dwell_s() >= 0.0) || !std::isfinite(d.dwell_s())) {
      throw std::invalid_argument(name + ": error: dwell_s of '" + d.drone() +
                                  "' must be >= 0 (got " + std::to_string(d.dwell_s()) + ")");
    }
    DeliverySpec spec;
    spec.drone = index;
    spec.vehicle = d.vehicle();
    spec.launch_time_s = d.launch_time_s();
    spec.recover = d.recover();
    spec.dwell_s = d.dwell_s();
    out.deliveries.push_back(spec);
  }
  return out;
}

}  // namespace utm::cosim
