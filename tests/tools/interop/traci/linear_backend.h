// Deterministic test double for utm::traci::Backend: N drones fly straight lines at constant
// velocity. Drone i (id "d<i>") departs in Step() number (i % 3) + 1 at p0(i) and flies
// p(t) = p0(i) + v(i) (t - t_depart) until it arrives after lifetime(i) steps. The closed form
// (not an accumulated sum) keeps positions exactly reproducible by clients:
//   p0(i) = (10 i, -5 i, 20 + 2 (i % 5)),  v(i) = (1 + 0.1 i, 0.5 - 0.05 i, 0.1 (i % 3) - 0.1)
//   lifetime(i) = 40 + i steps when i % 7 == 1, else unbounded.
// moveToXY re-anchors the line at the new point; an externally controlled drone holds still.
#pragma once

#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "tools/interop/traci/backend.h"

namespace utm::traci::testing {

class LinearBackend : public Backend {
 public:
  /// drones >= 0; dt > 0 [s].
  LinearBackend(int drones, double dt) : dt_(dt) {
    for (int i = 0; i < drones; ++i) {
      Drone d;
      d.id = "d" + std::to_string(i);
      d.depart_step = i % 3 + 1;
      d.arrive_step = (i % 7 == 1) ? d.depart_step + 40 + i : -1;
      d.anchor = StartOf(i);
      d.velocity = VelocityOf(i);
      drones_.push_back(d);
    }
  }

  static Vec3 StartOf(int i) { return {10.0 * i, -5.0 * i, 20.0 + 2.0 * (i % 5)}; }
  static Vec3 VelocityOf(int i) { return {1.0 + 0.1 * i, 0.5 - 0.05 * i, 0.1 * (i % 3) - 0.1}; }

  double Time() const override { return step_ * dt_; }
  double DeltaT() const override { return dt_; }

  void Step() override {
    ++step_;
    loaded_.clear();
    departed_.clear();
    arrived_.clear();
    for (Drone& d : drones_) {
      if (step_ == 1) loaded_.push_back(d.id);
      if (step_ == d.depart_step) {
        d.active = true;
        d.anchor_time = Time();
        departed_.push_back(d.id);
      }
      if (d.active && step_ == d.arrive_step) {
        d.active = false;
        d.done = true;
        arrived_.push_back(d.id);
      }
    }
  }

  std::vector<std::string> VehicleIds() const override {
    std::vector<std::string> ids;
    for (const Drone& d : drones_) {
      if (d.active) ids.push_back(d.id);
    }
    return ids;
  }

  std::optional<VehicleState> Vehicle(std::string_view id) const override {
    const Drone* d = Find(id);
    if (d == nullptr) return std::nullopt;
    VehicleState s;
    s.position = PositionOf(*d);
    s.speed = d->external ? 0.0 : d->velocity.norm();
    const double heading = std::atan2(d->velocity.x(), d->velocity.y()) * 180.0 / std::numbers::pi;
    s.angle = d->angle ? *d->angle : std::fmod(heading + 360.0, 360.0);
    s.type_id = "quadcopter";
    s.route_id = "route_" + d->id;
    return s;
  }

  std::vector<std::string> LoadedIds() const override { return loaded_; }
  std::vector<std::string> DepartedIds() const override { return departed_; }
  std::vector<std::string> ArrivedIds() const override { return arrived_; }

  int MinExpectedNumber() const override {
    int n = 0;
    for (const Drone& d : drones_) n += d.done ? 0 : 1;
    return n;
  }

  bool MoveToXY(std::string_view id, double x, double y, std::optional<double> z,
                std::optional<double> angle, std::string* error) override {
    Drone* d = Find(id);
    if (d == nullptr) {
      *error = "Vehicle '" + std::string(id) + "' is not known.";
      return false;
    }
    if (std::abs(x) > 1e6 || std::abs(y) > 1e6) {
      *error = "moveToXY target is outside the world.";
      return false;
    }
    d->anchor = {x, y, z ? *z : PositionOf(*d).z()};
    d->anchor_time = Time();
    if (angle) d->angle = angle;
    return true;
  }

  bool SetExternalControl(std::string_view id, bool external, std::string* error) override {
    Drone* d = Find(id);
    if (d == nullptr) {
      *error = "Vehicle '" + std::string(id) + "' is not known.";
      return false;
    }
    if (d->external == external) return true;
    d->anchor = PositionOf(*d);
    d->anchor_time = Time();
    d->external = external;
    if (!external) d->angle.reset();
    return true;
  }

  bool IsExternallyControlled(std::string_view id) const override {
    const Drone* d = Find(id);
    return d != nullptr && d->external;
  }

 private:
  struct Drone {
    std::string id;
    int depart_step = 0;
    int arrive_step = -1;  // -1: never
    bool active = false;
    bool done = false;
    bool external = false;
    Vec3 anchor = Vec3::Zero();
    double anchor_time = 0.0;
    Vec3 velocity = Vec3::Zero();
    std::optional<double> angle;
  };

  Vec3 PositionOf(const Drone& d) const {
    if (d.external) return d.anchor;
    return d.anchor + d.velocity * (Time() - d.anchor_time);
  }

  const Drone* Find(std::string_view id) const {
    for (const Drone& d : drones_) {
      if (d.active && d.id == id) return &d;
    }
    return nullptr;
  }
  Drone* Find(std::string_view id) {
    return const_cast<Drone*>(static_cast<const LinearBackend*>(this)->Find(id));
  }

  double dt_;
  long step_ = 0;
  std::vector<Drone> drones_;
  std::vector<std::string> loaded_, departed_, arrived_;
};

}  // namespace utm::traci::testing
