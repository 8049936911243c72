#include "training/corridor_env.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "utm/actions.h"
#include "utm/feature_schema.h"
#include "utm/rng.h"
#include "utm/route_progress.h"

namespace utm::training {

namespace {
constexpr int kMaxLearnerDraws = 32;  // learner draws per reset before giving up
}  // namespace

CorridorEnv::CorridorEnv(std::shared_ptr<const std::vector<Fleet>> fleets,
                         const policy::Actor& peer, CorridorRewards rewards)
    : fleets_(std::move(fleets)), peer_(peer), rewards_(rewards) {
  if (!fleets_ || fleets_->empty()) {
    throw std::invalid_argument("CorridorEnv: the fleet pool is empty");
  }
  for (const Fleet& f : *fleets_) {
    if (std::find(f.kind.begin(), f.kind.end(), FlightKind::kCooperative) == f.kind.end()) {
      throw std::invalid_argument("CorridorEnv: a fleet of the pool has no cooperative flight");
    }
  }
  if (peer_.obsDim() != kHeroObsDim || peer_.numActions() != kNumActions) {
    throw std::invalid_argument("CorridorEnv: the peer policy is not a 36-D Hero policy");
  }
  if (!(rewards_.separation_range > 0.0)) {
    throw std::invalid_argument("CorridorEnv: separation_range must be > 0");
  }
}

int CorridorEnv::obsDim() const { return kHeroObsDim; }

int CorridorEnv::numActions() const { return kNumActions; }

void CorridorEnv::setPeerPolicy(const policy::Actor& actor) {
  peer_ = actor;
  if (controller_) *controller_->hero() = actor;
}

double CorridorEnv::remaining() const {
  const SimState& s = sim_->state();
  return remainingRouteLength(sim_->fleet().world.agents[learner_], s.waypoint[learner_],
                              s.pos[learner_]);
}

void CorridorEnv::observe(std::span<float> obs) const {
  const auto all = controller_->lastObservations();
  const auto slots = controller_->lastCooperative();
  const auto it = std::find(slots.begin(), slots.end(), learner_);
  const auto k = static_cast<Eigen::Index>(it - slots.begin());
  std::copy_n(all.col(k).data(), kHeroObsDim, obs.begin());
}

void CorridorEnv::measure() {
  sim_->sense();
  const Fleet& f = sim_->fleet();
  nearest_ = std::numeric_limits<double>::infinity();
  for (const PairEncounter& e : sim_->encounters()) {
    if (e.i != learner_ && e.j != learner_) continue;
    const int other = e.i == learner_ ? e.j : e.i;
    if (other != f.partner[learner_]) nearest_ = std::min(nearest_, e.distance_m);
  }
  min_sep_ = std::min(min_sep_, nearest_);
}

bool CorridorEnv::senseAndDecide() {
  measure();
  if (sim_->state().status[learner_] == AgentStatus::kCrashed || sim_->done()) return false;
  controller_->decide(*sim_, actions_);
  return true;
}

void CorridorEnv::reset(std::uint64_t seed, std::span<float> obs) {
  Rng rng(seed);
  fleet_index_ = static_cast<int>(rng.below(fleets_->size()));
  const Fleet& f = (*fleets_)[static_cast<std::size_t>(fleet_index_)];
  std::vector<int> coop;
  for (int i = 0; i < f.size(); ++i) {
    if (f.kind[i] == FlightKind::kCooperative) coop.push_back(i);
  }
  // A learner that takes off on top of another drone (within the collision radius on the pad)
  // cannot avoid the crash of its first step: draw another one and run the fleet again.
  for (int attempt = 0; attempt < kMaxLearnerDraws; ++attempt) {
    learner_ = coop[rng.below(coop.size())];
    controller_.reset();
    sim_.emplace(f, rng.next());
    controller_.emplace(f, policy::AvoidanceMode::kHero, std::make_unique<policy::Actor>(peer_));
    actions_.assign(static_cast<std::size_t>(f.size()), static_cast<int>(Action::kForwardLevel));
    min_sep_ = std::numeric_limits<double>::infinity();
    steps_ = 0;
    outcome_ = EpisodeStatus::kRunning;
    // Fly the fleet until the learner is in the air (departures before its own are simulated).
    while (senseAndDecide() && sim_->state().status[learner_] == AgentStatus::kScheduled) {
      sim_->advance(actions_);
    }
    if (sim_->state().flying(learner_) && nearest_ >= f.world.sim.collision_radius) break;
  }
  if (!sim_->state().flying(learner_) || nearest_ < f.world.sim.collision_radius) {
    throw std::runtime_error("CorridorEnv: no learner got off the ground in " +
                             std::to_string(kMaxLearnerDraws) + " draws");
  }
  const AgentSpec& a = f.world.agents[learner_];
  step_limit_ =
      std::max(200, static_cast<int>(std::ceil(3.0 * a.nominal_length / f.world.sim.move_delta)));
  prev_remaining_ = remaining();
  observe(obs);
}

StepResult CorridorEnv::step(int action, std::span<float> obs) {
  StepResult r;
  actions_[static_cast<std::size_t>(learner_)] = action;
  sim_->advance(actions_);
  ++steps_;
  measure();  // closest approach of this step, its collision included
  const AgentStatus status = sim_->state().status[learner_];
  double reward = -rewards_.step_penalty;
  if (status == AgentStatus::kLanded) {
    reward += rewards_.progress_per_m * prev_remaining_ + rewards_.goal;
    outcome_ = EpisodeStatus::kGoalReached;
    r.terminated = true;
  } else if (status == AgentStatus::kCrashed || !senseAndDecide()) {
    if (sim_->state().status[learner_] == AgentStatus::kCrashed) {
      reward += rewards_.collision;
      outcome_ = EpisodeStatus::kCollision;
      r.terminated = true;
    } else {
      outcome_ = EpisodeStatus::kTimeout;
      r.truncated = true;
    }
  } else {
    const double now = remaining();
    reward += rewards_.progress_per_m * (prev_remaining_ - now);
    prev_remaining_ = now;
    if (nearest_ < rewards_.separation_range) {
      reward -= rewards_.separation_weight * (1.0 - nearest_ / rewards_.separation_range);
    }
    if (steps_ >= step_limit_) {
      outcome_ = EpisodeStatus::kTimeout;
      r.truncated = true;
    }
  }
  r.reward = static_cast<float>(reward);
  // After a landing, a crash or the end of the run this is the learner's last computed
  // observation (the step before); truncations bootstrap from it.
  observe(obs);
  return r;
}

EpisodeInfo CorridorEnv::episodeInfo() const {
  EpisodeInfo info;
  info.outcome = static_cast<int>(outcome_);
  info.values["steps"] = steps_;
  info.values["min_sep_adversary"] = min_sep_;
  info.values["engaged"] = min_sep_ < rewards_.separation_range ? 1.0 : 0.0;
  info.values["passes"] = 0;
  info.values["fleet"] = fleet_index_;
  int flights = 0;
  for (const FlightKind k : sim_->fleet().kind) flights += k != FlightKind::kInterceptor;
  info.values["flights"] = flights;
  return info;
}

}  // namespace utm::training
