#include "tools/python/fleet_env.h"

#include <algorithm>
#include <stdexcept>

#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "tools/experiments/role_checkpoint.h"
#include "utm/actions.h"
#include "utm/rng.h"

namespace utm::python {

FleetEnv::FleetEnv(FleetFactory factory, std::uint64_t base_seed, FleetEnvOptions options)
    : factory_(std::move(factory)), options_(std::move(options)), base_seed_(base_seed) {
  params_.max_intruders = options_.max_intruders;
  params_.validate();
  options_.rewards.validate();
  if (!options_.interceptor_policy.empty()) {
    const policy::Checkpoint ck = experiments::loadRoleCheckpoint(
        options_.interceptor_policy, policy::PolicyRole::kAdversary, "Adversary",
        "pass interceptor_policy=None for scripted pursuit");
    adversary_ = std::make_unique<policy::Actor>(ck.policy, ck.normalizer);
  }
}

std::unique_ptr<FleetEnv> FleetEnv::fromCorridor(const std::string& path,
                                                 std::optional<std::uint64_t> seed,
                                                 FleetEnvOptions options) {
  auto corridor = std::make_shared<const scenario::CorridorScenario>(scenario::loadCorridor(path));
  const std::uint64_t base = seed.value_or(corridor->seed());
  FleetFactory factory = [corridor, path](std::uint64_t fleet_seed) {
    return scenario::buildCorridorFleet(*corridor, fleet_seed, {}, path);
  };
  return std::make_unique<FleetEnv>(std::move(factory), base, std::move(options));
}

const std::string& FleetEnv::name(int a) const { return fleet_->world.agents[slots_[a]].id; }

std::vector<Feature> FleetEnv::features() const {
  return intruderFeatureSchema(fleet_->world, params_);
}

void FleetEnv::reset(std::optional<std::uint64_t> seed) {
  if (seed) {
    base_seed_ = *seed;
    episode_ = -1;
  }
  ++episode_;
  fleet_seed_ = base_seed_ + static_cast<std::uint64_t>(episode_);
  // Tear down in dependency order: tracker, controller and sim refer to the fleet.
  tracker_.reset();
  others_.reset();
  sim_.reset();
  fleet_ = std::make_unique<Fleet>(
      policy::configureFleet(factory_(fleet_seed_), policy::AvoidanceMode::kNone));
  const Fleet& f = *fleet_;
  params_.zones = f.conflict;
  params_.validate();
  sim_.emplace(f, deriveSeed(fleet_seed_, 0));
  others_.emplace(f, policy::AvoidanceMode::kNone, nullptr, policy::MvpOptions{},
                  adversary_ ? policy::InterceptorMode::kPolicy : policy::InterceptorMode::kPursuit,
                  adversary_ ? std::make_unique<policy::Actor>(*adversary_) : nullptr);
  tracker_.emplace(f, options_.rewards);
  guard_.emplace(f.world, f.conflict);
  slots_.clear();
  cooperative_.assign(static_cast<std::size_t>(f.size()), 0);
  for (int i = 0; i < f.size(); ++i) {
    if (f.kind[i] != FlightKind::kCooperative) continue;
    cooperative_[i] = 1;
    slots_.push_back(i);
  }
  actions_.assign(static_cast<std::size_t>(f.size()), 0);
  slot_rewards_.assign(static_cast<std::size_t>(f.size()), 0.0f);
  sim_->sense();
  skipIdle();
}

void FleetEnv::advanceOthers() {
  others_->decide(*sim_, actions_);
  sim_->advance(actions_);
  sim_->sense();
}

void FleetEnv::skipIdle() {
  const auto any_agent = [this] {
    return std::any_of(slots_.begin(), slots_.end(),
                       [this](int i) { return sim_->state().flying(i); });
  };
  while (!sim_->done() && !any_agent()) advanceOthers();
  if (sim_->done()) sim_->finish();
}

void FleetEnv::step(std::span<const int> actions, std::span<float> rewards) {
  if (!sim_) throw std::logic_error("step() before reset()");
  if (sim_->done()) throw std::logic_error("step() after the run ended; call reset()");
  if (actions.size() != slots_.size() || rewards.size() != slots_.size()) {
    throw std::invalid_argument(
        "step(): " + std::to_string(slots_.size()) + " actions and rewards expected, got " +
        std::to_string(actions.size()) + " and " + std::to_string(rewards.size()));
  }
  const SimState& s = sim_->state();
  for (std::size_t a = 0; a < slots_.size(); ++a) {
    if (s.flying(slots_[a]) && (actions[a] < 0 || actions[a] >= kNumActions)) {
      throw std::invalid_argument("action " + std::to_string(actions[a]) + " of agent " +
                                  name(static_cast<int>(a)) + " is outside [0, 6)");
    }
  }
  // The fleet phase's step (training/fleet_ppo.cc): the others decide, the agents' actions
  // replace the cooperative drones' decisions, then one simultaneous advance.
  others_->decide(*sim_, actions_);
  for (std::size_t a = 0; a < slots_.size(); ++a) actions_[slots_[a]] = actions[a];
  tracker_->before(*sim_);
  sim_->advance(actions_);
  sim_->sense();
  tracker_->after(*sim_, slot_rewards_);
  for (std::size_t a = 0; a < slots_.size(); ++a) rewards[a] = slot_rewards_[slots_[a]];
  skipIdle();
}

int FleetEnv::slotOf(int agent) const {
  if (agent < 0 || agent >= numAgents()) {
    throw std::out_of_range("agent index " + std::to_string(agent) + " outside [0, " +
                            std::to_string(numAgents()) + ")");
  }
  return slots_[agent];
}

void FleetEnv::allowedMoves(std::span<const int> agents, std::span<std::uint8_t> out) {
  if (out.size() != agents.size()) {
    throw std::invalid_argument("allowedMoves(): output of " + std::to_string(out.size()) +
                                " entries for " + std::to_string(agents.size()) + " agents");
  }
  std::fill(out.begin(), out.end(), policy::CollisionGuard::kAllMoves);
  if (!sim_ || agents.empty()) return;
  const SimState& s = sim_->state();
  guard_->index(s, sim_->activeMask());
  for (std::size_t r = 0; r < agents.size(); ++r) {
    const int i = slotOf(agents[r]);
    if (s.flying(i)) out[r] = guard_->allowedMoves(fleet_->world, s, i, guard_scratch_);
  }
}

void FleetEnv::observe(std::span<const int> agents, std::span<float> out) {
  const int d = obsDim();
  const int k = params_.max_intruders;
  if (out.size() != agents.size() * static_cast<std::size_t>(d)) {
    throw std::invalid_argument("observe(): output of " + std::to_string(out.size()) +
                                " floats for " + std::to_string(agents.size()) + " agents");
  }
  std::fill(out.begin(), out.end(), 0.0f);
  if (!sim_ || agents.empty()) return;
  const SimState& s = sim_->state();
  // Cell a hair larger than the sensing range, as FleetController::decideFleet.
  grid_.Build(s.pos, sim_->activeMask(), params_.sensing_range_m * (1.0 + 1e-6));
  std::vector<float> mask(static_cast<std::size_t>(k));
  for (std::size_t r = 0; r < agents.size(); ++r) {
    const int i = slotOf(agents[r]);
    if (!s.flying(i)) continue;
    buildIntruderObservation(fleet_->world, s, grid_, cooperative_, i, fleet_->partner[i], params_,
                             out.subspan(r * d, static_cast<std::size_t>(d)), mask, scratch_);
  }
}

}  // namespace utm::python
