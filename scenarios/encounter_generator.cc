#include "scenarios/encounter_generator.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "scenarios/build_helpers.h"
#include "scenarios/scenario_error.h"
#include "scenarios/text_diagnostics.h"
#include "utm/rng.h"
#include "utm/route_planner.h"

namespace utm::scenario {

namespace {

constexpr std::uint64_t kEncounterStream = 0x656e'636f'756e'7465ull;
/// Uniform draws used by one attempt (counter slots reserved per attempt).
constexpr std::uint64_t kDrawsPerAttempt = 16;
/// Trial episodes generated at construction to reject impossible files early.
constexpr int kTrialEpisodes = 16;

double lerp(double lo, double hi, double u) { return lo + (hi - lo) * u; }

}  // namespace

std::pair<double, double> rangeOr(const Range& r, bool has, double lo, double hi) {
  if (!has) return {lo, hi};
  return {r.has_min() ? r.min() : lo, r.has_max() ? r.max() : hi};
}

EncounterGenerator::EncounterGenerator(const Scenario& s, World base,
                                       const std::string& display_name)
    : base_(std::move(base)) {
  const Encounters& e = s.encounters();
  const auto set = [](Interval& out, std::pair<double, double> v) { out = {v.first, v.second}; };
  set(length_, rangeOr(e.mission_length_m(), e.has_mission_length_m(), 20, 120));
  set(heading_, rangeOr(e.heading_deg(), e.has_heading_deg(), 0, 360));
  set(cruise_, rangeOr(e.cruise_altitude_m(), e.has_cruise_altitude_m(), 6, 15));
  set(target_, rangeOr(e.target_fraction(), e.has_target_fraction(), 0.3, 0.95));
  set(adv_range_, rangeOr(e.adversary_range_m(), e.has_adversary_range_m(), 8, 30));
  set(adv_bearing_, rangeOr(e.adversary_bearing_deg(), e.has_adversary_bearing_deg(), -180, 180));
  set(adv_alt_, rangeOr(e.adversary_altitude_m(), e.has_adversary_altitude_m(), -6, 6));
  set(offset_, rangeOr(e.friend_offset_m(), e.has_friend_offset_m(), 2.5, 5));
  const double gps = base_.sensors.gps_sigma;
  set(gps_, rangeOr(e.gps_noise_sigma_m(), e.has_gps_noise_sigma_m(), gps, gps));
  const double dropout = base_.sensors.camera_dropout;
  set(dropout_, rangeOr(e.camera_dropout(), e.has_camera_dropout(), dropout, dropout));
  const double gust = base_.sim.gust_sigma;
  set(gust_, rangeOr(e.gust_sigma_m(), e.has_gust_sigma_m(), gust, gust));
  box_ = e.has_airspace_margin_m();
  set(box_margin_, rangeOr(e.airspace_margin_m(), box_, 0, 0));
  side_ = e.friend_side();
  for (const int m : e.adversary_mode()) {
    modes_.push_back(toAdversaryMode(static_cast<AdversaryRules::Mode>(m)));
  }
  if (modes_.empty()) modes_.push_back(base_.rules.mode);
  margin_ = e.boundary_margin_m();
  clearance_margin_ = s.planning().clearance_margin_m();
  for (int k = 0; k < kTrialEpisodes; ++k) {
    World w = base_;
    bool ok = false;
    for (int attempt = 0; attempt < kMaxAttempts && !ok; ++attempt) {
      ok = tryDraw(deriveSeed(kEncounterStream, k), attempt, w);
    }
    if (!ok) {
      throw locateBuildError(
          ScenarioError(display_name, 0, 0, "encounters",
                        fmt::format("no encounter fits the airspace and obstacles in {} draws "
                                    "(trial episode {}): widen the airspace or narrow the ranges",
                                    kMaxAttempts, k)),
          Scenario::descriptor());
    }
  }
}

std::shared_ptr<const World> EncounterGenerator::generate(std::uint64_t episode_seed) const {
  auto w = std::make_shared<World>(base_);
  const std::uint64_t key = deriveSeed(episode_seed, kEncounterStream);
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    if (tryDraw(key, attempt, *w)) return w;
  }
  throw std::runtime_error(fmt::format("{}: no encounter fits in {} draws for episode seed {}",
                                       base_.name, kMaxAttempts, episode_seed));
}

bool EncounterGenerator::tryDraw(std::uint64_t key, std::uint64_t attempt, World& w) const {
  std::uint64_t slot = attempt * kDrawsPerAttempt;
  const auto draw = [&](const Interval& i) {
    return lerp(i.lo, i.hi, counterUniform(key, slot++));
  };
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double psi = draw(heading_) * kDeg;
  const double length = draw(length_);
  const double cruise = draw(cruise_);
  const double fraction = draw(target_);
  const double adv_range = draw(adv_range_);
  const double adv_bearing = draw(adv_bearing_) * kDeg;
  const double adv_alt = draw(adv_alt_);
  const double offset = draw(offset_);
  const double side_draw = counterUniform(key, slot++);
  const double mode_draw = counterUniform(key, slot++);
  const double cx = counterUniform(key, slot++);
  const double cy = counterUniform(key, slot++);
  const double gps = draw(gps_);
  const double dropout = draw(dropout_);
  const double gust = draw(gust_);
  const double box_margin = draw(box_margin_);

  const utm::Vec3 dir(std::cos(psi), std::sin(psi), 0.0);
  const utm::Vec3 left(-dir.y(), dir.x(), 0.0);
  const double side = side_ == Encounters::LEFT    ? 1.0
                      : side_ == Encounters::RIGHT ? -1.0
                                                   : (side_draw < 0.5 ? 1.0 : -1.0);
  const bool has_friend = w.friend_ >= 0;
  const utm::Vec3 half = 0.5 * length * dir;
  const utm::Vec3 lateral = has_friend ? utm::Vec3(side * offset * left) : utm::Vec3::Zero();
  // Horizontal extent of the four route ends around the mission centre.
  utm::Vec3 rlo = (-half).cwiseMin(half).cwiseMin(lateral - half).cwiseMin(lateral + half);
  utm::Vec3 rhi = (-half).cwiseMax(half).cwiseMax(lateral - half).cwiseMax(lateral + half);
  const Aabb& a = base_.airspace;
  const double x0 = a.lo.x() + margin_ - rlo.x(), x1 = a.hi.x() - margin_ - rhi.x();
  const double y0 = a.lo.y() + margin_ - rlo.y(), y1 = a.hi.y() - margin_ - rhi.y();
  if (x0 > x1 || y0 > y1 || cruise < a.lo.z() || cruise > a.hi.z()) return false;
  const utm::Vec3 centre(lerp(x0, x1, cx), lerp(y0, y1, cy), a.lo.z());

  const auto fly = [&](AgentSpec& spec, const utm::Vec3& start, const utm::Vec3& goal) {
    spec.start = start;
    spec.goal = goal;
    spec.route = {utm::Vec3(start.x(), start.y(), cruise), utm::Vec3(goal.x(), goal.y(), cruise),
                  goal};
    spec.nominal_length = polylineLength(start, spec.route);
  };
  const auto clear = [&](const AgentSpec& spec) {
    utm::Vec3 prev = spec.start;
    for (const utm::Vec3& p : spec.route) {
      if (!segmentClear(prev, p, w.obstacles, clearance_margin_)) return false;
      prev = p;
    }
    return true;
  };
  AgentSpec& hero = w.agents[w.hero];
  fly(hero, centre - half, centre + half);
  if (!clear(hero)) return false;
  if (has_friend) {
    AgentSpec& f = w.agents[w.friend_];
    fly(f, centre - half + lateral, centre + half + lateral);
    if (!clear(f)) return false;
  }

  // Target zone: the point at `fraction` of the Hero's nominal route.
  utm::Vec3 target = hero.goal;
  double along = fraction * hero.nominal_length;
  utm::Vec3 prev = hero.start;
  for (const utm::Vec3& p : hero.route) {
    const double seg = (p - prev).norm();
    if (along <= seg && seg > 0.0) {
      target = prev + (p - prev) * (along / seg);
      break;
    }
    along -= seg;
    prev = p;
  }
  w.rules.target_zone = target;
  w.rules.mode =
      modes_[std::min(modes_.size() - 1, static_cast<std::size_t>(mode_draw * modes_.size()))];
  if (w.adversary >= 0) {
    const double bearing = psi + adv_bearing;
    utm::Vec3 start(target.x() + adv_range * std::cos(bearing),
                    target.y() + adv_range * std::sin(bearing), cruise + adv_alt);
    start.z() = std::clamp(start.z(), a.lo.z(), a.hi.z());
    if (start.x() < a.lo.x() + margin_ || start.x() > a.hi.x() - margin_ ||
        start.y() < a.lo.y() + margin_ || start.y() > a.hi.y() - margin_) {
      return false;
    }
    for (const utm::Obstacle& o : w.obstacles) {
      if (o.contains(start, w.sim.collision_radius)) return false;
    }
    const double keep = 2.0 * w.sim.collision_radius;
    if ((start - hero.start).norm() < keep) return false;
    if (has_friend && (start - w.agents[w.friend_].start).norm() < keep) return false;
    w.agents[w.adversary].start = start;
    w.agents[w.adversary].goal = start;
  }
  if (box_) {
    utm::Vec3 lo = target, hi = target;
    const auto grow = [&](const utm::Vec3& p) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    };
    for (const AgentSpec& spec : w.agents) {
      grow(spec.start);
      grow(spec.goal);
    }
    const utm::Vec3 m(box_margin, box_margin, 0.0);
    const Aabb file = base_.airspace;
    w.airspace.lo = (lo - m).cwiseMax(file.lo);
    w.airspace.hi = (hi + m).cwiseMin(file.hi);
    w.airspace.lo.z() = file.lo.z();
    w.airspace.hi.z() = file.hi.z();
  }
  w.sim.cruise_altitude = cruise;
  w.sensors.gps_sigma = gps;
  w.sensors.camera_dropout = dropout;
  w.sim.gust_sigma = gust;
  return true;
}

}  // namespace utm::scenario
