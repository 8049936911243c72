#include "policy/controller_parameters.h"

#include "policy/collision_guard.h"

namespace utm::policy {

std::vector<NamedParameter> controllerParameters(const Fleet& fleet, AvoidanceMode mode,
                                                 const MvpOptions& mvp, const OrcaOptions& orca,
                                                 const IntruderObservationParams& fleet_obs,
                                                 const FleetShield& shield) {
  const World& w = fleet.world;
  const ConflictParams& c = fleet.conflict;
  const bool velocity = velocityCommanded(mode);
  std::vector<NamedParameter> out = {
      {"velocity_commands", velocity ? 1.0 : 0.0},
      {"dt_s", w.sim.dt},
      {"collision_radius_m", c.collision_radius_m},
      {"protected_radius_m", c.protected_radius_m},
      {"protected_half_height_m", c.protected_half_height_m},
      {"lookahead_s", c.lookahead_s},
  };
  if (velocity) {
    out.emplace_back("max_speed_mps", w.sim.velocity.max_speed);
    out.emplace_back("max_climb_rate_mps", w.sim.velocity.max_climb_rate);
    out.emplace_back("max_accel_mps2", w.sim.velocity.max_accel);
  } else {
    out.emplace_back("move_delta_m", w.sim.move_delta);
  }
  switch (mode) {
    case AvoidanceMode::kHero:
      out.emplace_back("sensing_range_m", w.sensors.camera_range);
      break;
    case AvoidanceMode::kMvp:
    case AvoidanceMode::kMvpMoves:
      out.emplace_back("sensing_range_m",
                       ConflictDetector(c).ReachFor(velocity ? w.sim.velocity.max_speed
                                                             : w.sim.move_delta / w.sim.dt));
      out.emplace_back("resolution_factor", mvp.resolution_factor);
      out.emplace_back("min_tcpa_s", mvp.min_tcpa_s);
      out.emplace_back("vertical", mvp.vertical ? 1.0 : 0.0);
      break;
    case AvoidanceMode::kOrca: {
      const OrcaParameters p = orcaParameters(w, c, orca);
      out.emplace_back("sensing_range_m", p.sensing_range_m);
      out.emplace_back("time_horizon_s", p.time_horizon_s);
      out.emplace_back("zone_radius_m", p.zone_radius_m);
      out.emplace_back("zone_half_height_m", p.zone_half_height_m);
      out.emplace_back("partner_radius_m", p.partner_radius_m);
      out.emplace_back("max_neighbors", p.max_neighbors);
      out.emplace_back("control_step_s", p.control_step_s);
      out.emplace_back("radius_factor", orca.radius_factor);
      break;
    }
    case AvoidanceMode::kFleet:
    case AvoidanceMode::kHybrid:
      out.emplace_back("sensing_range_m", fleet_obs.sensing_range_m);
      out.emplace_back("max_intruders", fleet_obs.max_intruders);
      out.emplace_back("horizon_s", fleet_obs.horizon_s);
      out.emplace_back("guard_keep_out_m", CollisionGuard(w, c).keepOut());
      out.emplace_back("guard_reach_m", CollisionGuard(w, c).reach());
      if (mode == AvoidanceMode::kHybrid) {
        out.emplace_back("shield_time_to_loss_s", shield.time_to_loss_s);
        out.emplace_back("shield_resolution_factor", mvp.resolution_factor);
      }
      break;
    case AvoidanceMode::kGuard:
      out.emplace_back("guard_keep_out_m", CollisionGuard(w, c).keepOut());
      out.emplace_back("guard_reach_m", CollisionGuard(w, c).reach());
      break;
    case AvoidanceMode::kNone:
      break;
  }
  return out;
}

}  // namespace utm::policy
