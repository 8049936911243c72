// The command-line options that choose how a corridor fleet flies (`utm serve CORRIDOR`,
// `utm cosim CORRIDOR`): --controller, --policy, --interceptor, --adversary-policy, as in
// `utm sweep` but for one run.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "tools/loaded_corridor.h"

namespace utm::tools {

/// The options as given (names; parsed by toFlightOptions).
struct CorridorFlightCli {
  std::string controller =
      "hero";  ///< policy::AvoidanceMode name: hero, mvp, mvp-moves, orca, guard, none
  std::string interceptor = "policy";  ///< policy::InterceptorMode name: policy, pursuit
  CorridorFlightOptions flight;        ///< checkpoint paths (and the seed, set by the caller)
};

/// Registers the four options on `cmd`, writing into `o` (which must outlive the parse).
void addCorridorFlightOptions(CLI::App& cmd, CorridorFlightCli& o);

/// o.flight with the mode names parsed (the CLI checks restrict them to valid names).
CorridorFlightOptions toFlightOptions(const CorridorFlightCli& o);

}  // namespace utm::tools
