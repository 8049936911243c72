#include "utm/conflict_detector.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "utm/parallel_chunks.h"

namespace utm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative speeds below this [m/s] count as zero (no motion along that axis / plane).
constexpr double kMinSpeed = 1e-9;
// Relative / absolute margins on the candidate reach [-] / [m] (rounding of the tests below).
constexpr double kReachRelMargin = 1e-9;
constexpr double kReachAbsMargin = 1e-6;
// Grid cell edge = reach * (1 + kCellMargin) so that the reach query scans 27 cells exactly
// (see SpatialGrid::FindPairs).
constexpr double kCellMargin = 2e-9;
// Hash buckets per chunk of the threaded candidate search and evaluation.
constexpr std::size_t kBucketChunk = 512;

void Require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(std::string("ConflictParams.") + field + " = " +
                                std::to_string(value) + ": " + rule);
  }
}

bool Finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

inline double SquaredDistance(const Vec3& a, const Vec3& b) {
  const double dx = b.x() - a.x();
  const double dy = b.y() - a.y();
  const double dz = b.z() - a.z();
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

void ConflictParams::Validate() const {
  const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  Require(pos(collision_radius_m), "collision_radius_m", collision_radius_m, "must be > 0");
  Require(pos(nmac_radius_m) && nmac_radius_m >= collision_radius_m, "nmac_radius_m", nmac_radius_m,
          "must be finite and >= collision_radius_m");
  Require(pos(nmac_half_height_m) && nmac_half_height_m >= collision_radius_m, "nmac_half_height_m",
          nmac_half_height_m, "must be finite and >= collision_radius_m");
  Require(pos(protected_radius_m) && protected_radius_m >= nmac_radius_m, "protected_radius_m",
          protected_radius_m, "must be finite and >= nmac_radius_m");
  Require(pos(protected_half_height_m) && protected_half_height_m >= nmac_half_height_m,
          "protected_half_height_m", protected_half_height_m,
          "must be finite and >= nmac_half_height_m");
  Require(std::isfinite(lookahead_s) && lookahead_s >= 0.0, "lookahead_s", lookahead_s,
          "must be finite and >= 0");
}

PairEncounter EvaluatePair(const ConflictParams& params, const Vec3& pa, const Vec3& va,
                           const Vec3& pb, const Vec3& vb) {
  PairEncounter e;
  const double dx = pb.x() - pa.x();
  const double dy = pb.y() - pa.y();
  const double dz = pb.z() - pa.z();
  const double du = vb.x() - va.x();
  const double dv = vb.y() - va.y();
  const double dw = vb.z() - va.z();

  const double dh2 = dx * dx + dy * dy;
  const double adz = std::abs(dz);
  const double r_pz = params.protected_radius_m;
  const double h_pz = params.protected_half_height_m;

  // Horizontal closest point of approach.
  const double dvh2 = du * du + dv * dv;
  const bool moving_h = dvh2 >= kMinSpeed * kMinSpeed;
  const double t_cpa = moving_h ? -(dx * du + dy * dv) / dvh2 : 0.0;
  const double cx = dx + du * t_cpa;
  const double cy = dy + dv * t_cpa;
  const double dcpa2 = cx * cx + cy * cy;

  // Interval of horizontal intrusion (|d_xy(t)| < R_pz).
  double tin_h = kInf, tout_h = -kInf;  // empty
  if (moving_h) {
    if (dcpa2 < r_pz * r_pz) {
      const double half = std::sqrt((r_pz * r_pz - dcpa2) / dvh2);
      tin_h = t_cpa - half;
      tout_h = t_cpa + half;
    }
  } else if (dh2 < r_pz * r_pz) {
    tin_h = -kInf;
    tout_h = kInf;
  }
  // Interval of vertical intrusion (|d_z(t)| < H_pz).
  double tin_v = kInf, tout_v = -kInf;
  if (std::abs(dw) >= kMinSpeed) {
    const double t1 = (-h_pz - dz) / dw;
    const double t2 = (h_pz - dz) / dw;
    tin_v = std::min(t1, t2);
    tout_v = std::max(t1, t2);
  } else if (adz < h_pz) {
    tin_v = -kInf;
    tout_v = kInf;
  }
  double t_in = std::max(tin_h, tin_v);
  double t_out = std::min(tout_h, tout_v);
  if (!(t_in < t_out)) t_in = t_out = kInf;

  const bool loss = dh2 < r_pz * r_pz && adz < h_pz;
  const bool predicted = t_in < t_out && t_out > 0.0 && t_in < params.lookahead_s;
  std::uint8_t flags = 0;
  if (loss || predicted) flags |= encounter_flag::kConflict;
  if (loss) flags |= encounter_flag::kLoss;
  if (dh2 < params.nmac_radius_m * params.nmac_radius_m && adz < params.nmac_half_height_m) {
    flags |= encounter_flag::kNmac;
  }
  const double d2 = dh2 + dz * dz;
  if (d2 < params.collision_radius_m * params.collision_radius_m) {
    flags |= encounter_flag::kCollision;
  }
  e.flags = flags;
  if (flags == 0) return e;

  const double horizontal = std::sqrt(dh2);
  e.distance_m = std::sqrt(d2);
  e.horizontal_m = horizontal;
  e.vertical_m = adz;
  e.t_cpa_s = t_cpa;
  e.d_cpa_horizontal_m = std::sqrt(dcpa2);
  e.d_cpa_vertical_m = std::abs(dz + dw * t_cpa);
  if (loss) {
    // The pair is inside the zone now: the interval contains 0 (guards rounding at the rim).
    if (t_in == kInf) {
      t_in = t_out = 0.0;
    } else {
      t_in = std::min(t_in, 0.0);
      t_out = std::max(t_out, 0.0);
    }
    e.severity = std::min(1.0 - horizontal / r_pz, 1.0 - adz / h_pz);
  }
  e.t_in_s = t_in;
  e.t_out_s = t_out;
  return e;
}

ConflictDetector::ConflictDetector(const ConflictParams& params, DetectionMode mode)
    : params_(params), mode_(mode) {
  params_.Validate();
}

double ConflictDetector::ReachFor(double max_speed_mps) const {
  const double zone = std::hypot(params_.protected_radius_m, params_.protected_half_height_m);
  const double speed = std::isfinite(max_speed_mps) ? std::max(max_speed_mps, 0.0) : 0.0;
  const double reach = zone + 2.0 * speed * params_.lookahead_s;
  return reach * (1.0 + kReachRelMargin) + kReachAbsMargin;
}

void ConflictDetector::set_threads(int threads) {
  threads_ = checkedThreads(threads, "ConflictDetector");
  workers_.resize(static_cast<std::size_t>(threads));
}

std::span<const PairEncounter> ConflictDetector::Detect(std::span<const Vec3> positions,
                                                        std::span<const Vec3> velocities,
                                                        std::span<const std::uint8_t> active) {
  assert(velocities.size() == positions.size());
  assert(active.empty() || active.size() == positions.size());
  const std::size_t n = std::min(positions.size(), velocities.size());
  const bool all_active = active.empty();
  const auto is_live = [&](std::size_t i) {
    return (all_active || (i < active.size() && active[i] != 0)) && Finite(positions[i]) &&
           Finite(velocities[i]);
  };

  encounters_.clear();
  stats_ = DetectionStats{};
  double max_speed2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_live(i)) continue;
    ++stats_.active;
    max_speed2 = std::max(max_speed2, velocities[i].squaredNorm());
  }
  stats_.max_speed_mps = std::sqrt(max_speed2);
  const double reach = ReachFor(stats_.max_speed_mps);
  stats_.reach_m = reach;
  const double reach2 = reach * reach;

  const auto evaluate = [&](std::int32_t i, std::int32_t j) {
    ++stats_.candidates;
    PairEncounter e =
        EvaluatePair(params_, positions[i], velocities[i], positions[j], velocities[j]);
    if (e.flags == 0) return;
    e.i = i;
    e.j = j;
    encounters_.push_back(e);
  };

  if (mode_ == DetectionMode::kGrid) {
    grid_.Build(positions.first(n), all_active ? active : active.first(std::min(n, active.size())),
                reach * (1.0 + kCellMargin));
    // Per-slot copies (slots are grouped by cell) so that the pair loop reads nearby memory.
    const std::span<const std::int32_t> index = grid_.slot_indices();
    slot_velocity_.resize(index.size());
    slot_live_.resize(index.size());
    for (std::size_t s = 0; s < index.size(); ++s) {
      slot_velocity_[s] = velocities[index[s]];
      slot_live_[s] = Finite(velocities[index[s]]) ? 1 : 0;  // the grid checked positions
    }
    // Candidate pairs into `out`; returns how many had live slots.
    const auto evaluate_slots = [&](std::span<const IndexPair> candidates,
                                    std::vector<PairEncounter>& out) {
      std::size_t evaluated = 0;
      for (const IndexPair& c : candidates) {
        const auto a = static_cast<std::size_t>(c.i), b = static_cast<std::size_t>(c.j);
        if (slot_live_[a] == 0 || slot_live_[b] == 0) continue;
        ++evaluated;
        PairEncounter e = EvaluatePair(params_, grid_.slot_position(a), slot_velocity_[a],
                                       grid_.slot_position(b), slot_velocity_[b]);
        if (e.flags == 0) continue;
        e.i = index[a];
        e.j = index[b];
        out.push_back(e);
      }
      return evaluated;
    };
    if (threads_ == 1) {
      grid_.FindSlotPairs(reach, &candidates_);
      stats_.candidates = evaluate_slots(candidates_, encounters_);
    } else {
      // Chunks of hash buckets: each worker finds its chunks' candidates and evaluates them.
      for (Worker& w : workers_) {
        w.encounters.clear();
        w.candidates = 0;
      }
      forEachChunk(grid_.num_buckets(), kBucketChunk, threads_,
                   [&](int worker, std::size_t begin, std::size_t end) {
                     Worker& w = workers_[static_cast<std::size_t>(worker)];
                     w.pairs.clear();
                     grid_.FindSlotPairsIn(reach, begin, end, w.members, &w.pairs);
                     w.candidates += evaluate_slots(w.pairs, w.encounters);
                   });
      for (const Worker& w : workers_) {
        stats_.candidates += w.candidates;
        encounters_.insert(encounters_.end(), w.encounters.begin(), w.encounters.end());
      }
    }
    // Candidates come in cell order (split among workers); the output is in (i, j) order, which
    // is unique because the keys are.
    std::sort(encounters_.begin(), encounters_.end(),
              [](const PairEncounter& x, const PairEncounter& y) {
                return x.i != y.i ? x.i < y.i : x.j < y.j;
              });
  } else {
    live_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (is_live(i)) live_.push_back(static_cast<std::int32_t>(i));
    }
    for (std::size_t a = 0; a < live_.size(); ++a) {
      const std::int32_t i = live_[a];
      const Vec3& pi = positions[i];
      for (std::size_t b = a + 1; b < live_.size(); ++b) {
        const std::int32_t j = live_[b];
        if (SquaredDistance(pi, positions[j]) <= reach2) evaluate(i, j);
      }
    }
  }
  return encounters_;
}

}  // namespace utm
