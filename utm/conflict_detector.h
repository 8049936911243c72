// Pairwise conflict detection for a whole fleet, one step at a time: which pairs of active drones
// are in collision, near mid-air collision (NMAC), loss of separation (LoS) or conflict
// (predicted LoS within a look-ahead time), with their closest-point-of-approach geometry.
// Works on structure-of-arrays state (spans of positions, velocities and an active mask) and
// finds candidate pairs with a SpatialGrid, or, in brute-force mode, by testing all pairs; both
// modes give bit-identical output. Definitions: docs/conflicts-and-metrics.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "utm/geometry.h"
#include "utm/spatial_grid.h"

namespace utm {

/// Separation thresholds. Zones are vertical cylinders (radius, half-height) centred on a drone
/// except the collision zone, a sphere. Required nesting (checked by Validate):
/// 0 < collision_radius_m <= nmac_radius_m <= protected_radius_m and
/// collision_radius_m <= nmac_half_height_m <= protected_half_height_m, so every collision is an
/// NMAC, every NMAC a LoS and every LoS a conflict.
struct ConflictParams {
  double collision_radius_m = 1.5;       ///< 3-D centre distance below which pairs collide [m]
  double nmac_radius_m = 4.0;            ///< NMAC horizontal radius [m]
  double nmac_half_height_m = 2.0;       ///< NMAC vertical half-height [m]
  double protected_radius_m = 10.0;      ///< protected zone (LoS) horizontal radius [m]
  double protected_half_height_m = 5.0;  ///< protected zone (LoS) vertical half-height [m]
  double lookahead_s = 10.0;             ///< conflict look-ahead [s], >= 0

  /// Throws std::invalid_argument naming the offending field and value when a value is not
  /// finite, not positive (lookahead: negative) or breaks the nesting above.
  void Validate() const;
};

/// Bit flags of a pair's state this step (PairEncounter::flags).
namespace encounter_flag {
inline constexpr std::uint8_t kConflict = 1u << 0;  ///< LoS now, or LoS predicted within look-ahead
inline constexpr std::uint8_t kLoss = 1u << 1;      ///< horizontal < R_pz and vertical < H_pz
inline constexpr std::uint8_t kNmac = 1u << 2;      ///< horizontal < R_nmac and vertical < H_nmac
inline constexpr std::uint8_t kCollision = 1u << 3;  ///< 3-D distance < collision radius
}  // namespace encounter_flag

/// One pair of drones with at least one flag set, with its geometry at this step.
/// Relative quantities are drone j relative to drone i (d = p_j - p_i, dv = v_j - v_i).
struct PairEncounter {
  std::int32_t i = 0;         ///< smaller drone index
  std::int32_t j = 0;         ///< larger drone index
  std::uint8_t flags = 0;     ///< encounter_flag bits, never 0 in detector output
  double distance_m = 0.0;    ///< 3-D distance |d| [m]
  double horizontal_m = 0.0;  ///< horizontal distance hypot(d.x, d.y) [m]
  double vertical_m = 0.0;    ///< vertical distance |d.z| [m]
  /// Time of the horizontal closest point of approach [s] (straight-line extrapolation):
  /// -(d_xy . dv_xy) / |dv_xy|^2; negative when diverging; 0 when |dv_xy| < 1e-9 m/s.
  double t_cpa_s = 0.0;
  double d_cpa_horizontal_m = 0.0;  ///< horizontal distance at t_cpa [m]
  double d_cpa_vertical_m = 0.0;    ///< vertical distance |d.z + dv.z t_cpa| at t_cpa [m]
  /// Predicted LoS interval [t_in, t_out] [s] relative to now (t_in <= 0 while in LoS;
  /// +-infinity for unbounded sides; t_in = t_out = +infinity when no LoS is predicted ever).
  double t_in_s = 0.0;
  double t_out_s = 0.0;
  /// Intrusion severity in (0, 1] while in LoS, else 0:
  /// min(1 - horizontal / protected_radius, 1 - vertical / protected_half_height).
  double severity = 0.0;

  bool conflict() const { return (flags & encounter_flag::kConflict) != 0; }
  bool loss() const { return (flags & encounter_flag::kLoss) != 0; }
  bool nmac() const { return (flags & encounter_flag::kNmac) != 0; }
  bool collision() const { return (flags & encounter_flag::kCollision) != 0; }
};

/// Classifies one pair: drone a at position pa [m] with velocity va [m/s] and drone b likewise.
/// Returns the encounter with i = j = 0 (callers fill in the indices); flags == 0 when the pair
/// is clear of every zone and predicts no LoS within the look-ahead. Pure function; `params`
/// must be valid. Detector output is exactly EvaluatePair(params, p[i], v[i], p[j], v[j]).
PairEncounter EvaluatePair(const ConflictParams& params, const Vec3& pa, const Vec3& va,
                           const Vec3& pb, const Vec3& vb);

/// How the detector finds candidate pairs.
enum class DetectionMode : std::uint8_t {
  kGrid,        ///< spatial hash grid: cost ~ drones x neighbours within the reach
  kBruteForce,  ///< all N (N - 1) / 2 pairs: reference and benchmark baseline
};

/// Counters of the last Detect call.
struct DetectionStats {
  std::size_t active = 0;      ///< active drones with finite state
  std::size_t candidates = 0;  ///< pairs within the reach (the pairs EvaluatePair ran on)
  double reach_m = 0.0;        ///< candidate radius used this step [m]
  double max_speed_mps = 0.0;  ///< largest active speed |v| [m/s]
};

/// Per-step fleet conflict detector. Holds its buffers between steps: after warm-up (the
/// largest fleet and encounter count seen so far) Detect does not allocate.
/// Not thread-safe; use one detector per thread (it may run worker threads inside Detect, see
/// set_threads).
class ConflictDetector {
 public:
  /// Throws std::invalid_argument when params.Validate() does.
  explicit ConflictDetector(const ConflictParams& params = {},
                            DetectionMode mode = DetectionMode::kGrid);

  /// Switches the candidate search; outputs are identical in both modes.
  void set_mode(DetectionMode mode) { mode_ = mode; }
  /// Threads of the grid mode's pair evaluation (>= 1, default 1; the calling thread is one of
  /// them). Outputs are identical at any thread count. Throws std::invalid_argument for < 1.
  void set_threads(int threads);
  int threads() const { return threads_; }
  DetectionMode mode() const { return mode_; }
  const ConflictParams& params() const { return params_; }

  /// Detects all encounters among the active drones. positions [m] and velocities [m/s] have
  /// one entry per drone slot; `active` is empty (all active) or of the same size, nonzero =
  /// airborne. Drones with a non-finite position or velocity are skipped. Returns the pairs
  /// with any flag set, sorted by (i, j) ascending, i < j; the view stays valid until the next
  /// call. Precondition (asserted): velocities.size() == positions.size().
  std::span<const PairEncounter> Detect(std::span<const Vec3> positions,
                                        std::span<const Vec3> velocities,
                                        std::span<const std::uint8_t> active);

  /// The output of the last Detect call.
  std::span<const PairEncounter> encounters() const { return encounters_; }
  /// Counters of the last Detect call.
  const DetectionStats& stats() const { return stats_; }
  /// The neighbour index built by the last grid-mode Detect (its cell edge is the reach);
  /// other modules may query it for neighbours of a drone during the same step.
  const SpatialGrid& grid() const { return grid_; }

  /// Candidate radius [m] guaranteed to contain every pair with a flag set when no drone flies
  /// faster than max_speed_mps [m/s]: the largest zone's 3-D half-diagonal
  /// sqrt(R_pz^2 + H_pz^2) plus 2 * max_speed * lookahead, with a 1e-9 relative margin.
  double ReachFor(double max_speed_mps) const;

 private:
  ConflictParams params_;
  DetectionMode mode_;
  SpatialGrid grid_;
  std::vector<IndexPair> candidates_;    // grid: candidate pairs of slots
  std::vector<Vec3> slot_velocity_;      // grid: velocity per slot
  std::vector<std::uint8_t> slot_live_;  // grid: finite velocity per slot
  std::vector<std::int32_t> live_;       // brute force: active drones with finite state, ascending
  std::vector<PairEncounter> encounters_;
  DetectionStats stats_;
  int threads_ = 1;
  /// Grid mode with threads_ > 1: one per worker.
  struct Worker {
    std::vector<std::uint32_t> members;     // SpatialGrid::FindSlotPairsIn scratch
    std::vector<IndexPair> pairs;           // candidates of the current chunk
    std::vector<PairEncounter> encounters;  // found by this worker
    std::size_t candidates = 0;             // evaluated by this worker
  };
  std::vector<Worker> workers_;
};

}  // namespace utm
