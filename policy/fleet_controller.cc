#include "policy/fleet_controller.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "policy/categorical.h"
#include "policy/scripted_controllers.h"
#include "utm/actions.h"
#include "utm/encounter.h"
#include "utm/feature_schema.h"
#include "utm/observation.h"
#include "utm/parallel_chunks.h"
#include "utm/step.h"
#include "utm/template_frame.h"

namespace utm::policy {

const char* avoidanceModeName(AvoidanceMode m) {
  switch (m) {
    case AvoidanceMode::kHero:
      return "hero";
    case AvoidanceMode::kMvp:
      return "mvp";
    case AvoidanceMode::kMvpMoves:
      return "mvp-moves";
    case AvoidanceMode::kNone:
      return "none";
    case AvoidanceMode::kOrca:
      return "orca";
    case AvoidanceMode::kFleet:
      return "fleet";
    case AvoidanceMode::kHybrid:
      return "hybrid";
    case AvoidanceMode::kGuard:
      return "guard";
  }
  return "unknown";
}

AvoidanceMode parseAvoidanceMode(const std::string& name) {
  if (name == "hero") return AvoidanceMode::kHero;
  if (name == "mvp") return AvoidanceMode::kMvp;
  if (name == "mvp-moves") return AvoidanceMode::kMvpMoves;
  if (name == "none") return AvoidanceMode::kNone;
  if (name == "orca") return AvoidanceMode::kOrca;
  if (name == "fleet") return AvoidanceMode::kFleet;
  if (name == "hybrid") return AvoidanceMode::kHybrid;
  if (name == "guard") return AvoidanceMode::kGuard;
  throw std::invalid_argument(
      "unknown controller '" + name +
      "' (expected hero, fleet, hybrid, mvp, mvp-moves, orca, guard or none)");
}

bool fleetPolicyMode(AvoidanceMode m) {
  return m == AvoidanceMode::kFleet || m == AvoidanceMode::kHybrid;
}

bool velocityCommanded(AvoidanceMode m) {
  return m == AvoidanceMode::kMvp || m == AvoidanceMode::kOrca;
}

const char* interceptorModeName(InterceptorMode m) {
  switch (m) {
    case InterceptorMode::kPolicy:
      return "policy";
    case InterceptorMode::kPursuit:
      return "pursuit";
  }
  return "unknown";
}

InterceptorMode parseInterceptorMode(const std::string& name) {
  if (name == "policy") return InterceptorMode::kPolicy;
  if (name == "pursuit") return InterceptorMode::kPursuit;
  throw std::invalid_argument("unknown interceptor mode '" + name +
                              "' (expected policy or pursuit)");
}

int selectIntruder(const World& world, const SimState& state, const SpatialGrid& grid, int self,
                   int partner, std::vector<std::int32_t>& scratch) {
  const double range = world.sensors.camera_range;
  grid.FindNeighbours(state.pos[self], range, &scratch);
  int best = -1;
  double best_ttc = std::numeric_limits<double>::infinity(), best_risk = -1.0,
         best_dist = std::numeric_limits<double>::infinity();
  for (const std::int32_t j : scratch) {
    if (j == self || j == partner || !state.flying(j)) continue;
    const Encounter e = evaluateEncounter(
        state.pos[j] - state.pos[self], state.vel[j] - state.vel[self], world.sim.collision_radius,
        world.sensors.ttc_cap, world.sim.separation_shaping);
    const bool better = e.ttc < best_ttc ||
                        (e.ttc == best_ttc &&
                         (e.risk > best_risk || (e.risk == best_risk && e.distance < best_dist)));
    if (better) {  // neighbours come in ascending index order: ties keep the lowest index
      best = j;
      best_ttc = e.ttc;
      best_risk = e.risk;
      best_dist = e.distance;
    }
  }
  return best;
}

FleetController::FleetController(const Fleet& fleet, AvoidanceMode mode,
                                 std::unique_ptr<Actor> hero, const MvpOptions& mvp,
                                 InterceptorMode interceptors, std::unique_ptr<Actor> adversary,
                                 const OrcaOptions& orca, std::unique_ptr<FleetActor> fleet_policy,
                                 const FleetShield& shield)
    : fleet_(fleet),
      mode_(mode),
      hero_(std::move(hero)),
      mvp_(fleet.conflict, mvp),
      interceptor_mode_(interceptors),
      adversary_(std::move(adversary)),
      fleet_policy_(std::move(fleet_policy)),
      shield_(shield),
      guard_(fleet.world, fleet.conflict),
      guard_scratch_(1) {
  if (mode_ == AvoidanceMode::kOrca) orca_.emplace(fleet.world, fleet.conflict, orca);
  if (interceptor_mode_ == InterceptorMode::kPolicy) {
    if (!adversary_) {
      throw std::invalid_argument("FleetController: policy interceptors need an Adversary policy");
    }
    if (adversary_->obsDim() != kAdversaryObsDim || adversary_->numActions() != kNumActions) {
      throw std::invalid_argument("FleetController: Adversary policy has " +
                                  std::to_string(adversary_->obsDim()) + " inputs and " +
                                  std::to_string(adversary_->numActions()) + " actions, expected " +
                                  std::to_string(kAdversaryObsDim) + " and 6");
    }
  }
  if (mode_ == AvoidanceMode::kHero) {
    if (!hero_) throw std::invalid_argument("FleetController: hero mode needs a Hero policy");
    if (hero_->obsDim() != kHeroObsDim || hero_->numActions() != kNumActions) {
      throw std::invalid_argument("FleetController: Hero policy has " +
                                  std::to_string(hero_->obsDim()) + " inputs and " +
                                  std::to_string(hero_->numActions()) + " actions, expected " +
                                  std::to_string(kHeroObsDim) + " and 6");
    }
  }
  if (fleetPolicyMode(mode_)) {
    if (!fleet_policy_) {
      throw std::invalid_argument(std::string("FleetController: ") + avoidanceModeName(mode_) +
                                  " mode needs a fleet policy");
    }
    fleet_params_.max_intruders = fleet_policy_->maxIntruders();
    fleet_params_.zones = fleet.conflict;
    fleet_params_.validate();
    if (fleet_policy_->obsDim() != fleet_params_.dim() ||
        fleet_policy_->numActions() != kNumActions) {
      throw std::invalid_argument(
          "FleetController: fleet policy has " + std::to_string(fleet_policy_->obsDim()) +
          " inputs and " + std::to_string(fleet_policy_->numActions()) + " actions, expected " +
          std::to_string(fleet_params_.dim()) + " and 6");
    }
  }
  fleet_scratch_.resize(1);
  const int n = fleet.size();
  coop_mask_.assign(n, 0);
  shielded_.assign(n, 0);
  intruder_.assign(n, -1);
  const ActionMode wanted = velocityCommanded(mode) ? ActionMode::kVelocity : ActionMode::kDiscrete;
  for (int i = 0; i < n; ++i) {
    coop_mask_[i] = fleet.kind[i] == FlightKind::kCooperative;
    const ActionMode m = fleet.world.agents[i].action_mode;
    if (coop_mask_[i] ? m != wanted : m != ActionMode::kDiscrete) {
      throw std::invalid_argument("FleetController: drone " + fleet.world.agents[i].id +
                                  " has the wrong action mode for " + avoidanceModeName(mode) +
                                  " (use policy::configureFleet)");
    }
  }
}

void FleetController::setThreads(int threads) {
  threads_ = checkedThreads(threads, "FleetController");
  fleet_scratch_.resize(static_cast<std::size_t>(threads));
  guard_scratch_.resize(static_cast<std::size_t>(threads));
  if (fleet_policy_) fleet_policy_->setThreads(threads);
}

Fleet configureFleet(const Fleet& fleet, AvoidanceMode mode) {
  Fleet f = fleet;
  const ActionMode m = velocityCommanded(mode) ? ActionMode::kVelocity : ActionMode::kDiscrete;
  for (int i = 0; i < f.size(); ++i) {
    if (f.kind[i] == FlightKind::kCooperative) f.world.agents[i].action_mode = m;
  }
  return f;
}

void FleetController::decide(const FleetSim& sim, std::span<int> actions,
                             std::span<Vec3> velocities) {
  const World& w = fleet_.world;
  const SimState& s = sim.state();
  const int n = fleet_.size();
  guard_overrides_.clear();
  // Non-cooperative flights and interceptors.
  interceptors_.clear();
  for (int i = 0; i < n; ++i) {
    if (!s.flying(i)) continue;
    if (fleet_.kind[i] == FlightKind::kNonCooperative) {
      actions[i] = routeFollowAction(w, s, i);
    } else if (fleet_.kind[i] == FlightKind::kInterceptor) {
      if (interceptor_mode_ == InterceptorMode::kPolicy) {
        interceptors_.push_back(i);
        continue;
      }
      const int t = fleet_.target(i);
      const Vec3 aim = s.pos[t] + fleet_.pursuit_lead_s * s.vel[t];
      actions[i] = closestAction(w, s, i, aim);
    }
  }
  decideInterceptors(s, actions);
  switch (mode_) {
    case AvoidanceMode::kNone:
      routeFollowAll(w, s, coop_mask_, actions);
      return;
    case AvoidanceMode::kMvp:
    case AvoidanceMode::kMvpMoves:
      mvp_.decide(w, s, sim.encounters(), coop_mask_, fleet_.partner, actions, velocities);
      return;
    case AvoidanceMode::kOrca:
      orca_->decide(w, s, coop_mask_, fleet_.partner, velocities);
      return;
    case AvoidanceMode::kFleet:
    case AvoidanceMode::kHybrid:
      decideFleet(sim, actions);
      return;
    case AvoidanceMode::kGuard:
      decideGuarded(sim, actions);
      return;
    case AvoidanceMode::kHero:
      break;
  }
  coop_.clear();
  for (int i = 0; i < n; ++i) {
    if (coop_mask_[i] && s.flying(i)) coop_.push_back(i);
  }
  if (coop_.empty()) return;
  // Cell a hair larger than the camera range: a query of radius camera_range then scans only the
  // 27 cells around the drone (SpatialGrid::FindNeighbours, k = 1).
  grid_.Build(s.pos, sim.activeMask(), w.sensors.camera_range * (1.0 + 1e-6));
  const auto m = static_cast<Eigen::Index>(coop_.size());
  if (obs_.cols() < m) obs_.resize(kHeroObsDim, std::max<Eigen::Index>(m, 2 * obs_.cols()));
  for (Eigen::Index k = 0; k < m; ++k) {
    const int i = coop_[k];
    const int p = fleet_.partner[i];
    const int partner = (p >= 0 && s.flying(p)) ? p : -1;
    intruder_[i] = selectIntruder(w, s, grid_, i, p, scratch_);
    const std::span<float> obs(obs_.col(k).data(), kHeroObsDim);
    buildHeroObservation(w, s, i, intruder_[i], partner, obs);
    toTemplateFrame(w, s, i, template_, obs);
  }
  batch_actions_.resize(coop_.size());
  hero_->greedyBatch(obs_.leftCols(m), batch_actions_);
  for (Eigen::Index k = 0; k < m; ++k) actions[coop_[k]] = batch_actions_[k];
}

void FleetController::decideFleet(const FleetSim& sim, std::span<int> actions) {
  const World& w = fleet_.world;
  const SimState& s = sim.state();
  coop_.clear();
  for (int i = 0; i < fleet_.size(); ++i) {
    if (coop_mask_[i] && s.flying(i)) coop_.push_back(i);
  }
  if (coop_.empty()) return;
  const int d = fleet_params_.dim();
  const int k = fleet_params_.max_intruders;
  grid_.Build(s.pos, sim.activeMask(), fleet_params_.sensing_range_m * (1.0 + 1e-6));
  const auto m = static_cast<Eigen::Index>(coop_.size());
  if (fleet_obs_.cols() < m) {
    const Eigen::Index cols = std::max<Eigen::Index>(m, 2 * fleet_obs_.cols());
    fleet_obs_.resize(d, cols);
    fleet_mask_.resize(k, cols);
  }
  forEachChunk(coop_.size(), FleetActor::kChunk, threads_,
               [&](int worker, std::size_t begin, std::size_t end) {
                 IntruderScratch& scratch = fleet_scratch_[static_cast<std::size_t>(worker)];
                 for (std::size_t c = begin; c < end; ++c) {
                   const int i = coop_[c];
                   const auto col = static_cast<Eigen::Index>(c);
                   buildIntruderObservation(
                       w, s, grid_, coop_mask_, i, fleet_.partner[i], fleet_params_,
                       {fleet_obs_.col(col).data(), static_cast<std::size_t>(d)},
                       {fleet_mask_.col(col).data(), static_cast<std::size_t>(k)}, scratch);
                 }
               });
  fleet_policy_->logitsBatch(fleet_obs_.leftCols(m), fleet_mask_.leftCols(m), fleet_logits_);
  if (mode_ == AvoidanceMode::kHybrid) {
    // The shield: the six-move MVP's action where the first intruder is close in time, as a
    // preference (moves ranked by how close their displacement is to MVP's) for the guard.
    shield_actions_.assign(actions.begin(), actions.end());
    mvp_.decide(w, s, sim.encounters(), coop_mask_, fleet_.partner, shield_actions_, {});
    std::fill(shielded_.begin(), shielded_.end(), 0);
    for (Eigen::Index c = 0; c < m; ++c) {
      const bool near = fleet_mask_(0, c) > 0 &&
                        fleet_obs_(int{kFleetOwnDim} + kFiTimeToLoss, c) < shield_.time_to_loss_s;
      if (!near) continue;
      const int i = coop_[c];
      const auto moves = moveDisplacements(w, s, i);
      const Vec3& chosen = moves[static_cast<std::size_t>(shield_actions_[i])];
      for (int a = 0; a < kNumActions; ++a) {
        fleet_logits_(a, c) = -static_cast<float>((moves[a] - chosen).norm());
      }
      shielded_[i] = 1;
    }
  }
  guardAll(sim, actions);
}

void FleetController::decideGuarded(const FleetSim& sim, std::span<int> actions) {
  const SimState& s = sim.state();
  coop_.clear();
  for (int i = 0; i < fleet_.size(); ++i) {
    if (coop_mask_[i] && s.flying(i)) coop_.push_back(i);
  }
  if (coop_.empty()) return;
  const auto m = static_cast<Eigen::Index>(coop_.size());
  if (fleet_logits_.cols() < m) {
    fleet_logits_.resize(kNumActions, std::max<Eigen::Index>(m, 2 * fleet_logits_.cols()));
  }
  // The route follower's preference: moves ranked by how close they end to the next waypoint
  // (its argmax is routeFollowAction's move).
  const World& w = fleet_.world;
  for (Eigen::Index c = 0; c < m; ++c) {
    const int i = coop_[c];
    const AgentSpec& a = w.agents[i];
    const Vec3 target = a.route.empty() ? a.goal : a.route[s.waypoint[i]];
    const auto moves = moveDisplacements(w, s, i);
    for (int k = 0; k < kNumActions; ++k) {
      fleet_logits_(k, c) = -static_cast<float>((s.pos[i] + moves[k] - target).norm());
    }
  }
  guardAll(sim, actions);
}

void FleetController::guardAll(const FleetSim& sim, std::span<int> actions) {
  const SimState& s = sim.state();
  guard_.index(s, sim.activeMask());
  const auto rows = static_cast<std::size_t>(fleet_logits_.rows());
  guard_overrides_.assign(guard_scratch_.size(), 0);
  forEachChunk(coop_.size(), FleetActor::kChunk, threads_,
               [&](int worker, std::size_t begin, std::size_t end) {
                 const auto t = static_cast<std::size_t>(worker);
                 for (std::size_t c = begin; c < end; ++c) {
                   const std::span<const float> logits(
                       fleet_logits_.col(static_cast<Eigen::Index>(c)).data(), rows);
                   const int a = guard_.act(fleet_.world, s, coop_[c], logits, guard_scratch_[t]);
                   guard_overrides_[t] += a != argmax(logits) ? 1 : 0;
                   actions[coop_[c]] = a;
                 }
               });
}

std::int64_t FleetController::lastGuardOverrides() const {
  std::int64_t n = 0;
  for (const std::int64_t k : guard_overrides_) n += k;
  return n;
}

void FleetController::decideInterceptors(const SimState& s, std::span<int> actions) {
  if (interceptors_.empty()) return;
  const auto m = static_cast<Eigen::Index>(interceptors_.size());
  if (adv_obs_.cols() < m) {
    adv_obs_.resize(kAdversaryObsDim, std::max<Eigen::Index>(m, 2 * adv_obs_.cols()));
  }
  for (Eigen::Index k = 0; k < m; ++k) {
    const int i = interceptors_[k];
    // A target that is gone (crashed at this sense()) reads as unseen; advance() then
    // deactivates the interceptor.
    buildAdversaryObservation(fleet_.world, s, i, fleet_.target(i),
                              std::span<float>(adv_obs_.col(k).data(), kAdversaryObsDim));
  }
  adv_actions_.resize(interceptors_.size());
  adversary_->greedyBatch(adv_obs_.leftCols(m), adv_actions_);
  for (Eigen::Index k = 0; k < m; ++k) actions[interceptors_[k]] = adv_actions_[k];
}

}  // namespace utm::policy

namespace utm::policy {

FleetRunResult runFleet(const Fleet& fleet, AvoidanceMode mode, const Actor* hero,
                        std::uint64_t seed, const FleetStepHook& hook, DetectionMode detection,
                        InterceptorMode interceptors, const Actor* adversary,
                        const FleetActor* fleet_policy) {
  const Fleet configured = configureFleet(fleet, mode);
  FleetSim sim(configured, seed, detection);
  FleetController controller(
      configured, mode,
      mode == AvoidanceMode::kHero && hero != nullptr ? std::make_unique<Actor>(*hero) : nullptr,
      {}, interceptors,
      interceptors == InterceptorMode::kPolicy && adversary != nullptr
          ? std::make_unique<Actor>(*adversary)
          : nullptr,
      {},
      fleetPolicyMode(mode) && fleet_policy != nullptr ? std::make_unique<FleetActor>(*fleet_policy)
                                                       : nullptr);
  const bool guarded = fleetPolicyMode(mode) || mode == AvoidanceMode::kGuard;
  std::vector<int> actions(fleet.size(), static_cast<int>(Action::kForwardLevel));
  std::vector<Vec3> velocities(velocityCommanded(mode) ? fleet.size() : 0, Vec3::Zero());
  FleetRunResult r;
  while (!sim.done()) {
    sim.sense();
    controller.decide(sim, actions, velocities);
    if (guarded) {
      r.guarded_decisions += static_cast<std::int64_t>(controller.lastCooperative().size());
      r.guard_overrides += controller.lastGuardOverrides();
    }
    if (hook) hook(sim, controller);
    sim.advance(actions, velocities);
    ++r.steps;
  }
  sim.finish();
  r.metrics = sim.metrics().Summary();
  r.drones = fleet.size();
  r.peak_airborne = sim.peakAirborne();
  std::vector<std::uint8_t> cooperative(fleet.size(), 0);
  for (int i = 0; i < fleet.size(); ++i) {
    cooperative[i] = fleet.kind[i] == FlightKind::kCooperative ? 1 : 0;
  }
  r.cooperative = sim.metrics().GroupTotals(cooperative);
  return r;
}

}  // namespace utm::policy
