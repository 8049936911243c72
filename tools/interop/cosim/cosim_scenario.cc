#include "tools/interop/cosim/cosim_scenario.h"

#include <google/protobuf/text_format.h>

#include <string>

#include "policy/controller_factory.h"
#include "scenarios/loader.h"
#include "scenarios/text_diagnostics.h"
#include "scenarios/world_builder.h"

namespace utm::cosim {

namespace {

using scenario::FieldPath;
using scenario::formatNumber;
using scenario::quoteText;

// Checks the co-simulation file's own fields (everything but the UTM scenario it names).
void checkFields(const proto::CosimScenario& spec, scenario::Diagnostics& d) {
  const FieldPath root(proto::CosimScenario::descriptor());
  d.checkScalars(spec, root);
  d.atMostEntries(spec, root, "delivery", kMaxDeliveries, "cosim_scenario.h");
  d.throwFirst();
  if (!spec.has_utm_scenario() || spec.utm_scenario().empty()) {
    d.complain(root("utm_scenario"), "missing (the UTM scenario .pbtxt, relative to this file)");
  }
  for (int i = 0; i < spec.delivery_size(); ++i) {
    const proto::Delivery& del = spec.delivery(i);
    const FieldPath at = root("delivery", i);
    if (del.vehicle().empty()) d.complain(at("vehicle"), "missing (the SUMO vehicle id)");
    if (del.drone().empty()) d.complain(at("drone"), "missing (the agent id of a FRIEND drone)");
    d.nonNegative(del, at, "launch_time_s");
    d.nonNegative(del, at, "dwell_s");
  }
}

}  // namespace

CosimSetup loadCosimScenario(const std::filesystem::path& file) {
  const std::string name = file.string();
  const std::string text = scenario::readTextFile(file);
  CosimSetup out;
  google::protobuf::TextFormat::ParseInfoTree tree;
  scenario::parseText(text, name, out.spec, tree);
  scenario::Diagnostics d(tree, name);
  checkFields(out.spec, d);
  d.throwFirst();

  const std::filesystem::path dir = file.parent_path();
  out.utm_scenario = dir / out.spec.utm_scenario();
  if (out.spec.has_sumo_cfg() && !out.spec.sumo_cfg().empty()) {
    out.sumo_cfg = dir / out.spec.sumo_cfg();
  }
  const scenario::Scenario s = scenario::loadScenario(out.utm_scenario);
  out.world = scenario::buildWorld(s, out.utm_scenario.string());
  out.controllers = policy::makeControllers(s, out.world);

  const FieldPath root(proto::CosimScenario::descriptor());
  for (int k = 0; k < out.spec.delivery_size(); ++k) {
    const proto::Delivery& del = out.spec.delivery(k);
    const FieldPath at = root("delivery", k)("drone");
    int index = -1;
    for (int i = 0; i < out.world.size(); ++i) {
      if (out.world.agents[i].id == del.drone()) index = i;
    }
    if (index < 0) {
      d.fail(at, quoteText(del.drone()), "not an agent of " + out.utm_scenario.string());
      continue;
    }
    if (out.world.agents[index].role != Role::kFriend) {
      d.fail(at, quoteText(del.drone()), "must be a drone with role FRIEND");
      continue;
    }
    DeliverySpec spec;
    spec.drone = index;
    spec.vehicle = del.vehicle();
    spec.launch_time_s = del.launch_time_s();
    spec.recover = del.recover();
    spec.dwell_s = del.dwell_s();
    out.deliveries.push_back(spec);
  }
  d.throwFirst();
  return out;
}

}  // namespace utm::cosim
