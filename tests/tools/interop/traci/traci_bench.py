#!/usr/bin/env python3
"""TraCI client-loop benchmark: round trips per second of "simulationStep + read one vehicle
subscription (position3D, speed)" with 100 vehicles, through SUMO's Python traci and (with
--libtraci-bench) C++ libtraci, against utm_traci_testserver and against a real
`sumo --remote-port` on a generated 10x10 grid with 100 vehicles, in the same run.

usage: traci_bench.py --server PATH/utm_traci_testserver [--libtraci-bench PATH]
                      [--steps 2000] [--drones 100] [--no-sumo]
"""
import argparse
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time

SUMO_HOME = os.environ.get("SUMO_HOME", "/usr/share/sumo")
sys.path.insert(0, os.path.join(SUMO_HOME, "tools"))
import traci  # noqa: E402
import traci.constants as tc  # noqa: E402


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def measure(conn, target, steps, vehicles):
    for _ in range(600):
        if conn.vehicle.getIDCount() >= vehicles:
            break
        conn.simulationStep()
    present = conn.vehicle.getIDCount()
    ego = conn.vehicle.getIDList()[0]
    conn.vehicle.subscribe(ego, [tc.VAR_POSITION3D, tc.VAR_SPEED])
    results = 0
    t0 = time.perf_counter()
    for _ in range(steps):
        conn.simulationStep()
        results += len(conn.vehicle.getSubscriptionResults(ego))
    dt = time.perf_counter() - t0
    assert results == 2 * steps, "subscription results missing"
    print("python %s vehicles=%d steps=%d rt_per_s=%.0f us_per_rt=%.1f"
          % (target, present, steps, steps / dt, 1e6 * dt / steps), flush=True)


def make_sumo_scenario(directory, vehicles):
    net = os.path.join(directory, "grid.net.xml")
    trips = os.path.join(directory, "bench.trips.xml")
    cfg = os.path.join(directory, "bench.sumocfg")
    subprocess.run(["netgenerate", "--grid", "--grid.number", "10", "--grid.length", "200",
                    "--default.lanenumber", "2", "--default.speed", "3", "-o", net],
                   check=True, stdout=subprocess.DEVNULL)
    subprocess.run([sys.executable, os.path.join(SUMO_HOME, "tools", "randomTrips.py"),
                    "-n", net, "-o", trips, "-b", "0", "-e", "1", "-p", str(1.0 / vehicles),
                    "--seed", "42", "--min-distance", "1000",
                    "--trip-attributes", 'departLane="best" departPos="random_free"'],
                   check=True, stdout=subprocess.DEVNULL)
    with open(cfg, "w") as f:
        f.write('<configuration>\n  <input><net-file value="%s"/><route-files value="%s"/>'
                '</input>\n  <time><step-length value="0.1"/></time>\n</configuration>\n'
                % (net, trips))
    return cfg


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True)
    ap.add_argument("--libtraci-bench")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--drones", type=int, default=100)
    ap.add_argument("--no-sumo", action="store_true")
    args = ap.parse_args()

    proc = subprocess.Popen([args.server, "--port", "0", "--drones", str(args.drones)],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    port = int(proc.stdout.readline().split()[1])
    conn = traci.connect(port, host="127.0.0.1")
    measure(conn, "utm_traci_testserver", args.steps, args.drones)
    conn.close()
    proc.wait(timeout=10)

    sumo = shutil.which("sumo")
    with tempfile.TemporaryDirectory() as tmp:
        cfg = None
        if not args.no_sumo and sumo:
            cfg = make_sumo_scenario(tmp, args.drones)
            port = free_port()
            sp = subprocess.Popen([sumo, "-c", cfg, "--remote-port", str(port), "--no-step-log",
                                   "--no-warnings", "--duration-log.disable"],
                                  stdout=subprocess.DEVNULL)
            conn = traci.connect(port, host="127.0.0.1", numRetries=100, waitBetweenRetries=0.05)
            measure(conn, "sumo", args.steps, args.drones)
            conn.close()
            sp.wait(timeout=10)
        if args.libtraci_bench:
            cmd = [args.libtraci_bench, "--server", args.server, "--drones", str(args.drones),
                   "--steps", str(args.steps)]
            if cfg:
                cmd += ["--sumo-cfg", cfg, "--sumo-binary", sumo]
            subprocess.run(cmd, check=True)


if __name__ == "__main__":
    main()
