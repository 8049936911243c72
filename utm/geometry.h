// Geometric primitives shared by the whole simulator: vectors, axis-aligned boxes and the
// obstacle shapes a scenario can declare. Units are metres, world frame x east, y north, z up.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace utm {

/// A point or displacement in the world frame [m] (or a velocity [m/s]).
using Vec3 = Eigen::Vector3d;

/// Axis-aligned box [lo, hi] in the world frame [m]; valid when lo <= hi component-wise.
struct Aabb {
  Vec3 lo = Vec3::Zero();  ///< minimum corner [m]
  Vec3 hi = Vec3::Zero();  ///< maximum corner [m]

  /// True when p lies inside the box grown by `margin` [m] on every side (margin may be < 0).
  bool contains(const Vec3& p, double margin = 0.0) const;
  /// Euclidean distance [m] from p to the box surface; 0 inside.
  double distance(const Vec3& p) const;
  /// Distance [m] from p along unit direction d to where the ray leaves the box (>= 0; 0 when
  /// p is outside and moving away; +inf for a zero direction).
  double exitDistance(const Vec3& p, const Vec3& d) const;
  /// True when the segment [a, b] touches the closed box (an endpoint inside counts).
  /// Slab test; a degenerate segment (a == b) is the point test contains(a).
  bool intersectsSegment(const Vec3& a, const Vec3& b) const;
  /// Box extent hi - lo [m].
  Vec3 size() const { return hi - lo; }
};

/// A static obstacle (building, tower...). Boxes are axis aligned; cylinders are vertical.
struct Obstacle {
  enum class Shape { kBox, kCylinder };
  std::string id;             ///< scenario-given name, used in messages
  Shape shape = Shape::kBox;  ///< which of the fields below apply
  Aabb box;                   ///< kBox: the box [m]
  Vec3 base = Vec3::Zero();   ///< kCylinder: centre of the bottom disc [m]
  double radius = 0.0;        ///< kCylinder: radius [m], > 0
  double height = 0.0;        ///< kCylinder: height above `base` [m], > 0

  /// True when p is inside the obstacle grown by `margin` [m] (margin >= 0).
  bool contains(const Vec3& p, double margin = 0.0) const;
  /// Euclidean distance [m] from p to the obstacle surface; 0 inside.
  double distance(const Vec3& p) const;
  /// Tight axis-aligned bounding box of the obstacle [m].
  Aabb bounds() const;
  /// True when the segment [a, b] [m] touches the closed obstacle (the swept form of
  /// contains(): a move that passes through a thin obstacle between two outside points hits it).
  bool intersectsSegment(const Vec3& a, const Vec3& b) const;
};

}  // namespace utm
