#!/usr/bin/env python3
"""Speed of a utmsim.FleetEnv step against the C++ fleet step (docs/python.md).

Both fly the synthetic fleet of `utm bench-fleet` (N drones at 1,000 drones/km^2, 5 %
interceptors on policy/adversary_phase2.ckpt, the cooperative drones on policy/hero_fleet.ckpt),
single-threaded, after 3 warm-up steps. The C++ figure is `utm bench-fleet`'s
fleet.<N>.fleet_policy_step_ms (FleetController::decide + FleetSim::advance); the Python step is
Policy.act on the observations FleetEnv returned plus FleetEnv.step (observations, rewards and
the PettingZoo dicts included), once with the actions as an array (one per row of
FleetEnv.last_observations) and once as a dict.

  PYTHONPATH=build/python /usr/bin/python3 tools/python/bench_fleet_env.py --build build
"""

import argparse
import json
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]


def time_python(utmsim, drones, steps, as_dict):
    env = utmsim.FleetEnv.synthetic(drones,
                                    interceptor_policy=ROOT / "policy/adversary_phase2.ckpt")
    policy = utmsim.Policy(ROOT / "policy/hero_fleet.ckpt")
    obs, _ = env.reset()
    elapsed = []
    for k in range(3 + steps):
        start = time.perf_counter()
        if as_dict:
            obs, *_ = env.step(policy.act(obs))
        else:
            obs, *_ = env.step(policy.act(env.last_observations))
        if k >= 3:
            elapsed.append(time.perf_counter() - start)
    return 1000.0 * sum(elapsed) / len(elapsed), len(env.agents)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build", help="build directory (holds tools/utm, python/)")
    ap.add_argument("--drones", type=int, default=1000)
    ap.add_argument("--steps", type=int, default=20, help="timed steps")
    args = ap.parse_args()
    build = pathlib.Path(args.build).resolve()
    sys.path.insert(0, str(build / "python"))
    import utmsim

    out = subprocess.run([str(build / "tools/utm"), "bench-fleet", "--sizes", str(args.drones),
                          "--steps", str(args.steps), "--threads", "1", "--json"],
                         check=True, capture_output=True, text=True, cwd=ROOT)
    cpp_ms = json.loads(out.stdout)["fleet"][str(args.drones)]["fleet_policy_step_ms"]
    array_ms, agents = time_python(utmsim, args.drones, args.steps, as_dict=False)
    dict_ms, _ = time_python(utmsim, args.drones, args.steps, as_dict=True)
    print(f"{args.drones} drones ({agents} agents flying at the end), {args.steps} steps")
    print(f"  C++ fleet step (utm bench-fleet)   {cpp_ms:8.3f} ms")
    for what, ms in (("array", array_ms), ("dict", dict_ms)):
        print(f"  FleetEnv step, {what:5} actions       {ms:8.3f} ms  "
              f"({cpp_ms / ms:.2f}x C++ speed)")


if __name__ == "__main__":
    main()
