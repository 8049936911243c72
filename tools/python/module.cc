// The compiled core of the Python package utmsim (tools/python/utmsim/__init__.py wraps it in
// Gymnasium / PettingZoo conventions; docs/python.md). Bindings only: the environments and the
// policy are tools/python/{hero_env,fleet_env,checkpoint_policy}.h.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "scenarios/scenario_error.h"
#include "tools/experiments/fleet_bench.h"
#include "tools/kind_hint.h"
#include "tools/python/checkpoint_policy.h"
#include "tools/python/fleet_env.h"
#include "tools/python/hero_env.h"
#include "tools/run_summary.h"
#include "utm/observation_layout.h"

namespace py = pybind11;

namespace utm::python {
namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;
using MaskArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

std::span<float> mutableSpan(FloatArray& a) {
  return {a.mutable_data(), static_cast<std::size_t>(a.size())};
}

py::list featureList(const std::vector<Feature>& features) {
  py::list out;
  for (const Feature& f : features) {
    out.append(py::make_tuple(f.name, f.group, f.unit, f.lo, f.hi));
  }
  return out;
}

/// Positions [m] of every drone, n x 3 (a copy).
py::array_t<double> positions(const SimState& s) {
  py::array_t<double> out({static_cast<py::ssize_t>(s.pos.size()), py::ssize_t{3}});
  auto m = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < s.pos.size(); ++i) {
    const auto r = static_cast<py::ssize_t>(i);
    m(r, 0) = s.pos[i].x();
    m(r, 1) = s.pos[i].y();
    m(r, 2) = s.pos[i].z();
  }
  return out;
}

py::dict episodeDict(const policy::EpisodeSummary& e) {
  py::dict d;
  d["outcome"] = episodeStatusName(e.outcome);
  d["steps"] = e.steps;
  d["min_separation_adversary_m"] = e.min_sep_adversary;
  d["min_separation_friend_m"] = e.min_sep_friend;
  d["geofence_violations"] = e.geofence_hits;
  d["hero_geofence_violations"] = e.hero_geofence_hits;
  d["adversary_passes"] = e.passes;
  d["engaged"] = e.engaged;
  d["hero_flown_m"] = e.hero_flown;
  return d;
}

py::dict metricsDict(const RunMetrics& m) {
  py::dict d;
  d["steps"] = m.steps;
  d["time_s"] = m.time_s;
  d["collisions"] = m.collisions;
  d["nmac_events"] = m.nmac_events;
  d["loss_events"] = m.loss_events;
  d["conflicts"] = m.conflicts;
  d["los_pair_time_s"] = m.los_pair_time_s;
  d["los_flight_time_s"] = m.los_flight_time_s;
  d["max_severity"] = m.max_severity;
  d["mean_severity"] = m.mean_severity;
  d["intrusion_prevention_rate"] = m.intrusion_prevention_rate;
  d["geofence_violations"] = m.geofence_violations;
  d["flights"] = m.flights;
  d["flights_ended"] = m.flights_ended;
  d["goals_reached"] = m.goals_reached;
  d["goal_rate"] = m.goal_rate;
  d["mean_path_efficiency"] = m.mean_path_efficiency;
  d["mean_delay_s"] = m.mean_delay_s;
  d["mean_nominal_time_s"] = m.mean_nominal_time_s;
  d["conflict_flights"] = m.conflict_flights;
  d["multi_conflict_flights"] = m.multi_conflict_flights;
  return d;
}

std::optional<ObservationLayout> layoutArg(const std::optional<std::string>& name) {
  if (!name) return std::nullopt;
  const auto l = parseLayout(*name);
  if (!l) throw py::value_error("layout must be 'paper' or 'ego', not '" + *name + "'");
  return l;
}

FleetEnvOptions fleetOptions(int max_intruders, const std::optional<std::string>& interceptors) {
  FleetEnvOptions o;
  o.max_intruders = max_intruders;
  o.interceptor_policy = interceptors.value_or("");
  return o;
}

void bindHeroEnv(py::module_& m) {
  py::class_<HeroEnv>(m, "HeroEnv")
      .def(py::init([](const std::string& path, std::optional<std::uint64_t> seed,
                       const std::optional<std::string>& layout) {
             return std::make_unique<HeroEnv>(path, seed, layoutArg(layout));
           }),
           py::arg("path"), py::arg("seed") = py::none(), py::arg("layout") = py::none())
      .def_property_readonly("obs_dim", &HeroEnv::obsDim)
      .def_property_readonly("layout",
                             [](const HeroEnv& e) { return std::string(layoutName(e.layout())); })
      .def_property_readonly("features", [](const HeroEnv& e) { return featureList(e.features()); })
      .def(
          "reset",
          [](HeroEnv& e, std::optional<std::uint64_t> seed) {
            FloatArray obs(e.obsDim());
            e.reset(seed, mutableSpan(obs));
            return obs;
          },
          py::arg("seed") = py::none())
      .def("step",
           [](HeroEnv& e, int action) {
             FloatArray obs(e.obsDim());
             const HeroStep r = e.step(action, mutableSpan(obs));
             return py::make_tuple(obs, r.reward, r.terminated, r.truncated);
           })
      .def_property_readonly("running", &HeroEnv::running)
      .def_property_readonly("episode", &HeroEnv::episode)
      .def_property_readonly("base_seed", &HeroEnv::baseSeed)
      .def_property_readonly("episode_seed", &HeroEnv::episodeSeed)
      .def_property_readonly("step_count", [](const HeroEnv& e) { return e.state().step; })
      .def_property_readonly("time_s", [](const HeroEnv& e) { return e.state().time; })
      .def_property_readonly("max_steps", [](const HeroEnv& e) { return e.world().sim.max_steps; })
      .def_property_readonly("agent_ids",
                             [](const HeroEnv& e) {
                               std::vector<std::string> ids;
                               for (const auto& a : e.world().agents) ids.push_back(a.id);
                               return ids;
                             })
      .def_property_readonly("hero_index", [](const HeroEnv& e) { return e.world().hero; })
      .def("positions", [](const HeroEnv& e) { return positions(e.state()); })
      .def("episode_summary", [](const HeroEnv& e) { return episodeDict(e.episodeSummary()); })
      .def("summary_json", [](const HeroEnv& e) {
        // As `utm run --json` prints it (invalid UTF-8 replaced).
        return tools::runSummaryJson(e.baseWorld(), e.baseSeed(), e.stats())
            .dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
      });
}

void bindFleetEnv(py::module_& m) {
  py::class_<FleetEnv>(m, "FleetEnv")
      .def(py::init([](const std::string& path, std::optional<std::uint64_t> seed,
                       int max_intruders, const std::optional<std::string>& interceptors) {
             return FleetEnv::fromCorridor(path, seed, fleetOptions(max_intruders, interceptors));
           }),
           py::arg("path"), py::arg("seed") = py::none(), py::arg("max_intruders") = 8,
           py::arg("interceptor_policy") = py::none())
      .def_static(
          "synthetic",
          [](int drones, double density, double interceptor_share, std::uint64_t seed,
             int max_intruders, const std::optional<std::string>& interceptors) {
            if (drones < 1 || !(density > 0) ||
                !(interceptor_share >= 0 && interceptor_share < 1)) {
              throw py::value_error(
                  "drones must be >= 1, density_per_km2 > 0 and interceptor_share in [0, 1)");
            }
            FleetFactory factory = [=](std::uint64_t s) {
              return experiments::syntheticFleet(drones, density, interceptor_share, s);
            };
            return std::make_unique<FleetEnv>(std::move(factory), seed,
                                              fleetOptions(max_intruders, interceptors));
          },
          py::arg("drones"), py::arg("density_per_km2") = 1000.0,
          py::arg("interceptor_share") = 0.05, py::arg("seed") = 42, py::arg("max_intruders") = 8,
          py::arg("interceptor_policy") = py::none())
      .def("reset", &FleetEnv::reset, py::arg("seed") = py::none())
      .def(
          "step",
          [](FleetEnv& e, const IntArray& actions) {
            FloatArray rewards(e.numAgents());
            e.step({actions.data(), static_cast<std::size_t>(actions.size())},
                   mutableSpan(rewards));
            return rewards;
          },
          py::arg("actions"))
      .def(
          "observe",
          [](FleetEnv& e, const IntArray& agents) {
            FloatArray out(
                {static_cast<py::ssize_t>(agents.size()), static_cast<py::ssize_t>(e.obsDim())});
            e.observe({agents.data(), static_cast<std::size_t>(agents.size())}, mutableSpan(out));
            return out;
          },
          py::arg("agents"))
      .def(
          "allowed_moves",
          [](FleetEnv& e, const IntArray& agents) {
            py::array_t<std::uint8_t> out(agents.size());
            e.allowedMoves({agents.data(), static_cast<std::size_t>(agents.size())},
                           {out.mutable_data(), static_cast<std::size_t>(agents.size())});
            return out;
          },
          py::arg("agents"))
      .def("statuses",
           [](const FleetEnv& e) {
             py::array_t<std::uint8_t> out(e.numAgents());
             auto m = out.mutable_unchecked<1>();
             for (int a = 0; a < e.numAgents(); ++a) m(a) = static_cast<std::uint8_t>(e.status(a));
             return out;
           })
      .def_property_readonly("obs_dim", &FleetEnv::obsDim)
      .def_property_readonly("max_intruders", &FleetEnv::maxIntruders)
      .def_property_readonly("num_agents", &FleetEnv::numAgents)
      .def_property_readonly("names",
                             [](const FleetEnv& e) {
                               std::vector<std::string> names;
                               names.reserve(static_cast<std::size_t>(e.numAgents()));
                               for (int a = 0; a < e.numAgents(); ++a) names.push_back(e.name(a));
                               return names;
                             })
      .def_property_readonly("features",
                             [](const FleetEnv& e) { return featureList(e.features()); })
      .def_property_readonly("done", &FleetEnv::done)
      .def_property_readonly("drones", [](const FleetEnv& e) { return e.fleet().size(); })
      .def_property_readonly("airborne", [](const FleetEnv& e) { return e.sim().airborne(); })
      .def_property_readonly("step_count", [](const FleetEnv& e) { return e.sim().state().step; })
      .def_property_readonly("max_steps", [](const FleetEnv& e) { return e.fleet().max_steps; })
      .def_property_readonly("fleet_seed", &FleetEnv::fleetSeed)
      .def_property_readonly("episode", &FleetEnv::episode)
      .def("positions", [](const FleetEnv& e) { return positions(e.sim().state()); })
      .def("metrics", [](const FleetEnv& e) { return metricsDict(e.sim().metrics().Summary()); });
}

void bindPolicy(py::module_& m) {
  py::class_<CheckpointPolicy>(m, "Policy")
      .def(py::init<const std::string&>(), py::arg("checkpoint"))
      .def_property_readonly("obs_dim", &CheckpointPolicy::obsDim)
      .def_property_readonly("num_actions", &CheckpointPolicy::numActions)
      .def_property_readonly(
          "set_network", [](const CheckpointPolicy& p) { return p.checkpoint().isSetNetwork(); })
      .def_property_readonly(
          "role",
          [](const CheckpointPolicy& p) {
            return p.checkpoint().role == policy::PolicyRole::kHero ? "hero" : "adversary";
          })
      .def_property_readonly(
          "layout",
          [](const CheckpointPolicy& p) { return std::string(layoutName(p.checkpoint().layout)); })
      .def(
          "act_one",
          [](CheckpointPolicy& p, const FloatArray& obs) {
            return p.act({obs.data(), static_cast<std::size_t>(obs.size())});
          },
          py::arg("obs"))
      .def(
          "act_batch",
          [](CheckpointPolicy& p, const FloatArray& obs) {
            if (obs.ndim() != 2) throw py::value_error("act_batch takes an (N, D) array");
            const auto n = static_cast<int>(obs.shape(0));
            py::array_t<int> actions(n);
            p.actBatch({obs.data(), static_cast<std::size_t>(obs.size())}, n,
                       {actions.mutable_data(), static_cast<std::size_t>(n)});
            return actions;
          },
          py::arg("obs"))
      .def(
          "act_batch_allowed",
          [](CheckpointPolicy& p, const FloatArray& obs, const MaskArray& allowed) {
            if (obs.ndim() != 2) throw py::value_error("act_batch takes an (N, D) array");
            const auto n = static_cast<int>(obs.shape(0));
            py::array_t<int> actions(n);
            p.actBatchAllowed({obs.data(), static_cast<std::size_t>(obs.size())}, n,
                              {allowed.data(), static_cast<std::size_t>(allowed.size())},
                              {actions.mutable_data(), static_cast<std::size_t>(n)});
            return actions;
          },
          py::arg("obs"), py::arg("allowed"));
}

}  // namespace
}  // namespace utm::python

PYBIND11_MODULE(_core, m) {
  m.doc() = "Compiled core of utmsim (use the utmsim package, docs/python.md)";
  // pybind11's translator signature takes the pointer by value.
  py::register_exception_translator([](std::exception_ptr p) {  // NOLINT(performance-*)
    try {
      if (p) std::rethrow_exception(p);
    } catch (const utm::scenario::ScenarioError& e) {
      PyErr_SetString(PyExc_ValueError, utm::tools::loadErrorMessage(e).c_str());
    }
  });
  utm::python::bindHeroEnv(m);
  utm::python::bindFleetEnv(m);
  utm::python::bindPolicy(m);
}
