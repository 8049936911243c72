#include "tools/corridor_flight_cli.h"

#include "tools/data_paths.h"

namespace utm::tools {

void addCorridorFlightOptions(CLI::App& cmd, CorridorFlightCli& o) {
  // Shipped data by default (tools/data_paths.h); paths given as options keep their meaning.
  o.flight.hero_policy = shippedPath(o.flight.hero_policy);
  o.flight.adversary_policy = shippedPath(o.flight.adversary_policy);
  cmd.add_option("--controller", o.controller,
                 "Corridors: cooperative drones fly hero (learned policy), mvp, mvp-moves, orca, "
                 "guard (route follower through a one-step collision guard) or none")
      ->check(CLI::IsMember({"hero", "mvp", "mvp-moves", "orca", "guard", "none"}))
      ->capture_default_str();
  cmd.add_option("--policy", o.flight.hero_policy, "Corridors: Hero checkpoint (hero)")
      ->capture_default_str();
  cmd.add_option("--interceptor", o.interceptor,
                 "Corridors: interceptors fly the Adversary policy or scripted pursuit")
      ->check(CLI::IsMember({"policy", "pursuit"}))
      ->capture_default_str();
  cmd.add_option("--adversary-policy", o.flight.adversary_policy,
                 "Corridors: Adversary checkpoint (--interceptor policy)")
      ->capture_default_str();
}

CorridorFlightOptions toFlightOptions(const CorridorFlightCli& o) {
  CorridorFlightOptions f = o.flight;
  f.mode = policy::parseAvoidanceMode(o.controller);
  f.interceptors = policy::parseInterceptorMode(o.interceptor);
  return f;
}

}  // namespace utm::tools
