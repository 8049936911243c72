// SumoLink: a real SUMO as the GroundSim of a co-simulation. Starts `sumo --remote-port P`
// itself (posix_spawn, no shell) on a free loopback port and connects with libtraci
// Simulation::init(P). Drones are mirrored as SUMO POIs (type and layer configurable) with
// their altitude in the POI parameter "altitude" [m]. The libtraci headers stay inside
// sumo_link.cc (they must not share a translation unit with libsumo).
#pragma once

#include <sys/types.h>

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tools/interop/cosim/ground_sim.h"

namespace utm::cosim {

struct SumoLinkOptions {
  std::string binary = "sumo";          ///< sumo or sumo-gui; looked up in PATH when it has no '/'
  std::string config;                   ///< .sumocfg path, must exist
  double step_length = 0.1;             ///< passed as --step-length [s], > 0 (the shared step)
  std::vector<std::string> extra_args;  ///< appended to SUMO's command line
  std::string poi_type = "utm.drone";
  int poi_layer = 100;
  double connect_timeout_s = 30.0;  ///< give up connecting after this long [s], > 0
};

class SumoLink final : public GroundSim {
 public:
  /// Starts SUMO and connects. Throws std::invalid_argument for bad options (missing config,
  /// step_length <= 0) and std::runtime_error when SUMO cannot be started or connected to,
  /// or reports a step length other than step_length.
  explicit SumoLink(const SumoLinkOptions& options);
  /// Closes the connection and waits for SUMO to exit (kills it after 5 s).
  ~SumoLink() override;
  SumoLink(const SumoLink&) = delete;
  SumoLink& operator=(const SumoLink&) = delete;

  double Time() override;
  double DeltaT() override;
  void Step() override;
  std::optional<Vec3> VehiclePosition(const std::string& id) override;
  void ShowDrone(const std::string& id, const Vec3& p) override;
  void HideDrone(const std::string& id) override;

  /// Position of POI `id` as SUMO reports it (x, y; z = its "altitude" parameter), or nullopt.
  std::optional<Vec3> PoiPosition(const std::string& id);
  /// Ids of the vehicles SUMO has in the network now.
  std::vector<std::string> VehicleIds();
  /// Closes the connection (idempotent); SUMO then exits.
  void Close();
  /// The TCP port SUMO listens on.
  int port() const { return port_; }

 private:
  SumoLinkOptions options_;
  pid_t pid_ = -1;
  int port_ = 0;
  bool connected_ = false;
  std::set<std::string> shown_;
};

}  // namespace utm::cosim
