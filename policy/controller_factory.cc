#include "policy/controller_factory.h"

#include <fmt/format.h>

#include <map>
#include <stdexcept>

#include "policy/checkpoint.h"
#include "policy/policy_controller.h"
#include "policy/reference_evader.h"
#include "policy/scripted_controllers.h"

namespace utm::policy {

std::vector<std::unique_ptr<Controller>> makeControllers(const scenario::Scenario& scenario,
                                                         const World& world) {
  std::map<std::string, Checkpoint> cache;
  std::vector<std::unique_ptr<Controller>> out;
  for (int i = 0; i < scenario.agent_size(); ++i) {
    const scenario::Controller& c = scenario.agent(i).controller();
    const bool adversary = world.agents[i].role == Role::kAdversary;
    if (c.has_policy()) {
      const std::string& path = c.policy().checkpoint();
      auto it = cache.find(path);
      if (it == cache.end()) it = cache.emplace(path, loadCheckpoint(path)).first;
      requireMlpPolicy(it->second, path);
      const PolicyRole want = adversary ? PolicyRole::kAdversary : PolicyRole::kHero;
      if (it->second.role != want) {
        throw std::runtime_error(fmt::format("{}: a {} policy cannot fly agent '{}'", path,
                                             adversary ? "hero" : "adversary", world.agents[i].id));
      }
      try {
        out.push_back(std::make_unique<PolicyController>(it->second, c.policy().greedy()));
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
      }
    } else if (c.has_reference_evader()) {
      if (adversary) {
        throw std::runtime_error(fmt::format(
            "agent '{}': reference_evader flies HERO and FRIEND agents only (this agent is "
            "ADVERSARY; use pursuit or policy)",
            world.agents[i].id));
      }
      const scenario::ReferenceEvader& e = c.reference_evader();
      try {
        out.push_back(std::make_unique<ReferenceEvader>(
            ReferenceEvaderParams{e.depth(), e.safety_margin_m(), e.separation_weight()}));
      } catch (const std::invalid_argument& err) {
        throw std::runtime_error(fmt::format("agent '{}': {}", world.agents[i].id, err.what()));
      }
    } else if (c.has_pursuit() || (adversary && !c.has_route_follower())) {
      out.push_back(std::make_unique<PursuitInterceptor>(c.pursuit().lead_time_s()));
    } else {
      out.push_back(std::make_unique<RouteFollower>());
    }
  }
  return out;
}

std::vector<Controller*> rawPointers(const std::vector<std::unique_ptr<Controller>>& owned) {
  std::vector<Controller*> out;
  out.reserve(owned.size());
  for (const auto& c : owned) out.push_back(c.get());
  return out;
}

}  // namespace utm::policy
