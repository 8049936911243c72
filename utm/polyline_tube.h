// Polyline-tube geofence of a corridor: the union of horizontal stadium-shaped segments
// (capsules) of half-width width / 2 around a horizontal centreline polyline, between a floor
// and a ceiling altitude. Used by scenarios/corridor_builder (routes) and utm/fleet_step
// (geofence violations). Definitions: docs/corridors.md, "Polyline-tube corridors".
#pragma once

#include <Eigen/Core>
#include <vector>

#include "utm/geometry.h"

namespace utm {

/// A horizontal point or direction (x east, y north) [m].
using Vec2 = Eigen::Vector2d;

/// Immutable polyline tube. A point p is inside when its horizontal (x, y) distance from the
/// centreline is <= width / 2 and floor <= p.z <= ceiling.
class PolylineTube {
 public:
  /// Nearest centreline point to a query point.
  struct Nearest {
    Vec2 point = Vec2::Zero();  ///< closest centreline point (x, y) [m]
    int segment = 0;            ///< index k of the segment centreline[k] -> centreline[k + 1]
    double distance = 0.0;      ///< horizontal distance from the query point [m], >= 0
  };

  /// `centreline`: >= 2 finite points, no two consecutive ones equal [m]; `width`: full width,
  /// finite and > 0 [m]; `floor` < `ceiling` [m]. Throws std::invalid_argument otherwise (the
  /// corridor loader reports these with file locations first).
  PolylineTube(std::vector<Vec2> centreline, double width, double floor, double ceiling);

  const std::vector<Vec2>& centreline() const { return centreline_; }
  double halfWidth() const { return half_width_; }  ///< width / 2 [m]
  double floor() const { return floor_; }           ///< lowest altitude [m]
  double ceiling() const { return ceiling_; }       ///< highest altitude [m]

  /// Nearest centreline point to p's horizontal projection (z ignored); ties go to the lower
  /// segment index.
  Nearest nearest(const Vec3& p) const;
  /// Horizontal distance [m] from p (z ignored) to the centreline. 1-Lipschitz in p.
  double distance(const Vec3& p) const { return nearest(p).distance; }
  /// True when p is inside the tube (distance <= half-width and floor <= z <= ceiling).
  bool contains(const Vec3& p) const;
  /// True when every point of segment [a, b] is inside the tube. Never true for a segment that
  /// leaves it: exact when both ends lie in one capsule (capsules are convex); otherwise the
  /// segment is sampled every <= kSegmentCheckStep metres (at most kMaxSegmentSamples samples,
  /// so longer segments get a wider spacing) and each sample must lie half the spacing inside
  /// the wall, which bounds every point in between because the distance is 1-Lipschitz (so a
  /// segment spanning capsules within half the spacing of the wall may be rejected). Costs at
  /// most kMaxSegmentSamples x centreline segments distance evaluations.
  bool containsSegment(const Vec3& a, const Vec3& b) const;
  /// Axis-aligned bounding box of the tube [m] (x, y of the capsules; z floor..ceiling).
  Aabb bounds() const;

  /// Sample spacing of containsSegment [m].
  static constexpr double kSegmentCheckStep = 0.5;
  /// Most samples of one containsSegment call (segments up to 2,048 m keep the 0.5 m spacing).
  static constexpr int kMaxSegmentSamples = 4096;

 private:
  std::vector<Vec2> centreline_;
  double half_width_;
  double floor_;
  double ceiling_;
};

}  // namespace utm
