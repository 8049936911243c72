// Flies one episode of a three-agent scenario file (Hero, Friend, Adversary) with the
// controllers its agents name, e.g. the shipped learned Hero of
// PREFIX/share/utm/scenarios/stock/scenario1.pbtxt, and prints what happened.
//   run_episode SCENARIO.pbtxt [SEED]
// Exit code 0, 2 for a bad scenario file (its located message on stderr), 1 for other errors.
#include <cstdint>
#include <exception>
#include <iostream>
#include <string>

#include "policy/controller_factory.h"
#include "policy/episode_runner.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "utm/sim_state.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: run_episode SCENARIO.pbtxt [SEED]\n";
    return 2;
  }
  try {
    const utm::scenario::Scenario file = utm::scenario::loadScenario(argv[1]);
    const utm::World world = utm::scenario::buildWorld(file, argv[1]);
    const auto controllers = utm::policy::makeControllers(file, world);
    const std::uint64_t seed = argc == 3 ? std::stoull(argv[2]) : world.seed;
    const utm::policy::EpisodeSummary s =
        utm::policy::runEpisode(world, utm::policy::rawPointers(controllers), seed);
    std::cout << "scenario " << world.name << " seed " << seed << ": "
              << utm::episodeStatusName(s.outcome) << " after " << s.steps << " steps, closest "
              << "adversary " << s.min_sep_adversary << " m, friend " << s.min_sep_friend
              << " m, Hero flew " << s.hero_flown << " m\n";
    return 0;
  } catch (const utm::scenario::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "run_episode: " << e.what() << "\n";
    return 1;
  }
}
