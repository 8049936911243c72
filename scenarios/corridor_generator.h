// Corridor generator: deterministic random corridor scenarios (scenarios/corridor.proto) for
// training and evaluating fleet policies on corridor shapes they have never seen
// (docs/corridors.md, "Generated corridors").
//
// One seed gives one corridor: a box volume or a polyline tube (straight, L, Z or zig-zag),
// vertiports laid out at the ends, along the sides or in clustered hubs, buildings (boxes and
// vertical cylinders) placed clear of the pads and, in tubes, of the centreline, a cruise band
// with 2-4 layers, a traffic mix and a concurrent demand. Every draw comes from utm::Rng streams
// derived from the seed (utm::deriveSeed); nothing else (no clock, no global state) enters, so
// the same (seed, options) gives the same message and byte-identical text with any standard
// library. The discrete choices (box or tube, centreline points, cruise levels, vertiport count
// and layout, building count) are drawn once per seed; geometry that does not fit (overlapping
// pads, no room for a building, a tube that folds onto itself, a band above the ceiling) is
// redrawn as a whole from the next derived stream, so the discrete choices keep their
// documented distributions and the geometry is conditioned on fitting.
//
// Seeds: there is no built-in train/test split. Callers pick disjoint seed ranges, e.g. training
// on seeds [0, 1e6) and evaluating on [1e9, 1e9 + N); held-out evaluation uses seeds nobody has
// trained or tuned on.
#pragma once

#include <cstdint>

#include "scenarios/corridor.pb.h"

namespace utm::scenario {

/// Closed interval [min, max] a value is drawn from uniformly; min <= max (min == max: fixed).
struct UniformRange {
  double min = 0.0;
  double max = 0.0;
};

/// Closed integer interval [min, max] a count is drawn from uniformly; min <= max.
struct CountRange {
  int min = 0;
  int max = 0;
};

/// What the generator varies and within which ranges. Lengths [m], angles [deg], times [s].
/// The defaults give corridors of the stock files' scale (scenarios/corridors/).
struct CorridorGeneratorOptions {
  /// Probability that a corridor is a polyline tube (else a box), in [0, 1].
  double tube_share = 0.5;

  // Box corridors: an axis-aligned box from (0, 0, 0), its long side along x or y (even odds).
  UniformRange box_length_m{300.0, 1200.0};  ///< long side, > 0 [m]
  /// Short side, > 0, min <= box_length_m.min [m]; drawn up to the drawn length.
  UniformRange box_width_m{100.0, 400.0};

  // Polyline tubes, translated so that their bounding box starts at (0, 0). The centreline has
  // 2 (straight), 3 (L: one bend), 4 (Z: two opposite bends) or 5 and more points (zig-zag:
  // bends alternating left and right); the first heading is uniform in [0, 360) deg. The length
  // is split among the segments in proportions uniform in [0.5, 1.5]. Shapes with a segment
  // shorter than 1.5 x the width, or whose non-adjacent segments come closer than the width +
  // 10 m, are redrawn.
  CountRange tube_points{2, 5};               ///< centreline points, >= 2
  UniformRange tube_length_m{300.0, 1200.0};  ///< centreline length, > 0 [m]
  UniformRange bend_deg{30.0, 150.0};         ///< heading change at each bend, within [0, 180)
  UniformRange tube_width_m{40.0, 100.0};     ///< full width, > 0 [m]

  /// Ceiling [m]: the box's top, the tube's altitude_max_m + headroom_m. > 0.
  UniformRange ceiling_m{45.0, 80.0};
  /// Cruise levels (altitude_layers), >= 1.
  CountRange altitude_layers{2, 4};
  /// Lower edge of the cruise band (altitude_min_m), > 0 [m]; its top is lowered to leave
  /// min_layer_spacing_m x (layers - 1) below ceiling - min_headroom_m.
  UniformRange cruise_min_m{15.0, 30.0};
  /// Band thickness altitude_max_m - altitude_min_m, >= 0 [m]; raised to
  /// min_layer_spacing_m x (layers - 1) when thinner, capped at ceiling - min_headroom_m.
  UniformRange cruise_band_m{10.0, 30.0};
  double min_layer_spacing_m = 5.0;  ///< between neighbouring cruise levels, >= 0 [m]
  double min_headroom_m = 5.0;       ///< ceiling - altitude_max_m, >= 0.1 [m]

  // Vertiports, laid out (even odds) at the two ends, alternating along the two sides, or in
  // 2-3 clustered hubs; pad discs inside the volume / tube, >= 5 m apart.
  CountRange vertiports{2, 8};  ///< >= 2
  /// Pad radius, > 0 [m]; capped at the tube's half-width. min <= tube_width_m.min / 2.
  UniformRange pad_radius_m{10.0, 30.0};

  // Buildings from the ground, centre inside the volume / tube (box corridors: the whole
  // footprint), each at least building_gap_m from the others and keeping the take-off columns
  // and pad-to-centreline links clear (planning margin + 5 m). Box corridors: a building spans
  // at most 40 % of the width, so with the gap no chain of buildings walls the corridor off.
  // Tubes: at least centreline_clearance_m from the centreline.
  CountRange buildings{0, 8};                      ///< >= 0
  double cylinder_share = 0.5;                     ///< probability a building is a cylinder, [0, 1]
  UniformRange building_size_m{10.0, 50.0};        ///< box side / cylinder diameter, > 0 [m]
  UniformRange building_height_ceiling{0.4, 1.3};  ///< height as a fraction of the ceiling, > 0
  double building_gap_m = 25.0;                    ///< horizontal gap between buildings, >= 0 [m]
  /// Tubes: horizontal distance of every building from the centreline, >= the planning margin
  /// (1 m, the loader's requirement) [m].
  double centreline_clearance_m = 5.0;

  // Traffic mix and demand (separation, simulation and sensors keep the schema defaults, as in
  // the stock files; planning { octree_resolution_m: 1 }).
  /// mix.cooperative; mix.noncooperative = 1 - it. Within [0, 1]. Default: the stock 2 : 1.
  UniformRange cooperative_fraction{2.0 / 3.0, 2.0 / 3.0};
  UniformRange interceptor_rate{0.1, 0.1};  ///< mix.interceptor_rate, within [0, 1]
  int flights = 100;                        ///< demand.concurrent.flights, >= 1
  /// demand.concurrent.departure_window_s per metre of corridor length (box: long side; tube:
  /// centreline), >= 0 [s/m]. Default: the stock 20 s for 800 m.
  double departure_window_s_per_m = 0.025;
};

/// Redraws tried per seed before generateCorridor gives up.
inline constexpr int kCorridorGeneratorMaxAttempts = 1000;

/// The corridor of `seed` (any value): a CorridorScenario named "generated_<seed>" with
/// `seed: <seed>` that the loader accepts (checked: the generator prints it with
/// google::protobuf::TextFormat and parses it back through parseCorridor). Coordinates are
/// rounded to 0.1 m. Throws std::invalid_argument naming the offending option when `options`
/// is out of range, std::runtime_error when no draw fits within
/// kCorridorGeneratorMaxAttempts (options too tight, e.g. many large pads in small boxes), and
/// std::logic_error when the loader rejects the result (a generator bug).
CorridorScenario generateCorridor(std::uint64_t seed, const CorridorGeneratorOptions& options = {});

}  // namespace utm::scenario
