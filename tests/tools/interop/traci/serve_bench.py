#!/usr/bin/env python3
"""Benchmark of `utm serve`: TraCI round trips per second of "simulationStep + read one vehicle
subscription (position3D, speed)" through SUMO's Python traci with 100 drones flying the real
UTM simulator (route followers, generated scenario), beside the same client loop against a real
`sumo --remote-port` with 100 vehicles on a generated 10x10 grid, in the same run (the loop and
the SUMO network come from traci_bench.py).

usage: serve_bench.py --utm PATH/utm [--steps 2000] [--drones 100] [--no-sumo]
"""
import argparse
import os
import shutil
import socket
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import traci_bench  # noqa: E402  (puts SUMO's tools on the path)
import traci  # noqa: E402


def write_scenario(path, drones, max_steps):
    """`drones` drones on parallel 2 km legs 5 m apart: d0 is the Hero (the scenario format needs
    one), the others Friends; the episode ends at the Hero's goal (~2,700 steps) or at `max_steps`."""
    with open(path, "w") as f:
        f.write('name: "bench%d"\n' % drones)
        f.write('airspace { min { x: -10 y: -10 z: 0 } max { x: 2010 y: %d z: 30 } }\n'
                % (5 * drones + 10))
        for i in range(drones):
            f.write('agent { id: "d%d" role: %s start { x: 0 y: %d z: 0 } '
                    'goal { x: 2000 y: %d z: 0 } controller { route_follower {} } }\n'
                    % (i, "HERO" if i == 0 else "FRIEND", 5 * i, 5 * i))
        # Enough steps for the measurement, within the loader's drones x steps bound.
        f.write("simulation { max_steps: %d }\nseed: 1\n" % max_steps)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--utm", required=True)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--drones", type=int, default=100)
    ap.add_argument("--no-sumo", action="store_true")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        scenario = os.path.join(tmp, "bench.pbtxt")
        write_scenario(scenario, args.drones, args.steps + 100)
        proc = subprocess.Popen([args.utm, "serve", scenario, "--port", "0"],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        port = int(proc.stdout.readline().split()[1])
        conn = traci.connect(port, host="127.0.0.1")
        traci_bench.measure(conn, "utm_serve", args.steps, args.drones)
        conn.close()
        rc = proc.wait(timeout=30)
        if rc != 0:
            print("utm serve exited with %d" % rc)
            return 1
        sumo = shutil.which("sumo")
        if not args.no_sumo and sumo:
            cfg = traci_bench.make_sumo_scenario(tmp, args.drones)
            with socket.socket() as s:
                s.bind(("127.0.0.1", 0))
                port = s.getsockname()[1]
            sp = subprocess.Popen([sumo, "-c", cfg, "--remote-port", str(port), "--no-step-log",
                                   "--no-warnings", "--duration-log.disable"],
                                  stdout=subprocess.DEVNULL)
            conn = traci.connect(port, host="127.0.0.1", numRetries=100, waitBetweenRetries=0.05)
            traci_bench.measure(conn, "sumo", args.steps, args.drones)
            conn.close()
            sp.wait(timeout=10)
    return 0


if __name__ == "__main__":
    sys.exit(main())
