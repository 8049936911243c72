#!/usr/bin/env python3
"""Integration test of `utm serve` with SUMO's own clients (unmodified Python traci, or the C++
libtraci client serve_libtraci_client with --libtraci-client).

Session 1 reproduces the episode: 100 steps, the 3D position, angle and speed of every drone read
through TraCI (getters and a vehicle subscription) must match `utm run --fcd-output` of the same
scenario and seed, the departed/arrived lists (simulation subscription) must match the FCD's
vehicle sets, and the server's own --fcd-output must equal the reference for the steps it ran.
Session 2 interferes: moveToXY of a policy-flown drone, the utm.external hand-over (the drone
holds its pose, then flies on with its policy), an error reply, and a clean close.

usage: serve_python_test.py --utm PATH/utm --scenario S.pbtxt [--libtraci-client PATH]
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

SUMO_HOME = os.environ.get("SUMO_HOME", "/usr/share/sumo")
sys.path.insert(0, os.path.join(SUMO_HOME, "tools"))
import traci  # noqa: E402
import traci.constants as tc  # noqa: E402

STEPS = 100
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what, flush=True)


def read_fcd(path):
    """{time string: {id: (x, y, z, angle, speed)}} in file order."""
    steps = {}
    for ts in ET.parse(path).getroot().iter("timestep"):
        steps[ts.get("time")] = {
            v.get("id"): tuple(float(v.get(k)) for k in ("x", "y", "z", "angle", "speed"))
            for v in ts.iter("vehicle")}
    return steps


def start_server(utm, scenario, *extra):
    proc = subprocess.Popen([utm, "serve", scenario, "--port", "0", *extra],
                            stdout=subprocess.PIPE, text=True)
    line = proc.stdout.readline().split()
    if len(line) != 2 or line[0] != "LISTENING":
        proc.kill()
        raise RuntimeError("utm serve did not report its port: %r" % line)
    return proc, int(line[1])


def angle_diff(a, b):
    d = abs(a - b) % 360.0
    return min(d, 360.0 - d)


def compare(ref, observed, label):
    """observed: list of (time, id, x, y, z, angle, speed); FCD prints 3 (2 for angle) decimals."""
    n = 0
    for t, vid, x, y, z, angle, speed in observed:
        key = "%.2f" % t
        exp = ref.get(key, {}).get(vid)
        check(exp is not None, "%s: %s at t=%s not in the reference FCD" % (label, vid, key))
        if exp is None:
            continue
        ok = (abs(x - exp[0]) <= 6e-4 and abs(y - exp[1]) <= 6e-4 and abs(z - exp[2]) <= 6e-4
              and angle_diff(angle, exp[3]) <= 6e-3 and abs(speed - exp[4]) <= 6e-4)
        check(ok, "%s: %s at t=%s: traci %s vs fcd %s" % (label, vid, key,
                                                          (x, y, z, angle, speed), exp))
        n += 1
    return n


def python_session1(port, ref, min_positions):
    conn = traci.connect(port, host="127.0.0.1")
    check(conn.getVersion()[0] == 20, "TraCI version 20")
    dt = conn.simulation.getDeltaT()
    ids0 = conn.vehicle.getIDList()
    check(sorted(ids0) == sorted(ref["0.00"].keys()), "vehicles at t=0: %s" % (ids0,))
    for vid in ids0:
        check(conn.vehicle.getVehicleClass(vid) == "custom1", "vClass custom1")
    conn.simulation.subscribe([tc.VAR_TIME, tc.VAR_DEPARTED_VEHICLES_IDS,
                               tc.VAR_ARRIVED_VEHICLES_IDS])
    sub_id = ids0[0]
    conn.vehicle.subscribe(sub_id, [tc.VAR_POSITION3D, tc.VAR_SPEED, tc.VAR_ANGLE, tc.VAR_TYPE])
    observed, sub_observed = [], []
    present = set(ids0)
    for step in range(1, STEPS + 1):
        conn.simulationStep()
        t = conn.simulation.getTime()
        check(abs(t - step * dt) < 1e-9, "time after step %d: %s" % (step, t))
        sim = conn.simulation.getSubscriptionResults()
        check(abs(sim[tc.VAR_TIME] - t) < 1e-12, "subscribed time")
        if step == 1:
            check(sorted(sim[tc.VAR_DEPARTED_VEHICLES_IDS]) == sorted(ids0),
                  "departed at the first step")
        present |= set(sim[tc.VAR_DEPARTED_VEHICLES_IDS])
        for a in sim[tc.VAR_ARRIVED_VEHICLES_IDS]:
            check(a in present, "arrived %s was present" % a)
            present.discard(a)
        ids = conn.vehicle.getIDList()
        check(set(ids) == present, "id list at step %d: %s vs %s" % (step, ids, present))
        check(conn.vehicle.getIDCount() == len(ids), "id count")
        for vid in ids:
            x, y, z = conn.vehicle.getPosition3D(vid)
            x2, y2 = conn.vehicle.getPosition(vid)
            check((x, y) == (x2, y2), "position vs position3D")
            observed.append((t, vid, x, y, z, conn.vehicle.getAngle(vid),
                             conn.vehicle.getSpeed(vid)))
            check(conn.vehicle.getTypeID(vid) in ("hero", "friend", "adversary"), "type id")
        res = conn.vehicle.getSubscriptionResults(sub_id)
        if sub_id in ids:
            check(res and res[tc.VAR_TYPE] in ("hero", "friend", "adversary"), "sub type")
            if res:
                x, y, z = res[tc.VAR_POSITION3D]
                sub_observed.append((t, sub_id, x, y, z, res[tc.VAR_ANGLE], res[tc.VAR_SPEED]))
        if not ids and conn.simulation.getMinExpectedNumber() == 0:
            # Episode over: the remaining steps run on an empty simulation.
            pass
    n = compare(ref, observed, "getters")
    m = compare(ref, sub_observed, "subscription")
    check(n >= min_positions, "at least %d positions compared (got %d)" % (min_positions, n))
    check(m >= min(STEPS, 30), "subscription positions compared (got %d)" % m)
    conn.close()
    print("python session 1: %d getter and %d subscription positions match the FCD" % (n, m))


def python_session2(port):
    conn = traci.connect(port, host="127.0.0.1")
    for _ in range(5):
        conn.simulationStep()
    ids = conn.vehicle.getIDList()
    check(len(ids) >= 2, "drones after 5 steps")
    ext, pol = ids[0], ids[1]
    # Hand `ext` to this client, move it, it holds.
    conn.vehicle.setParameter(ext, "utm.external", "1")
    check(conn.vehicle.getParameter(ext, "utm.external") == "1", "utm.external read back")
    x, y, z = conn.vehicle.getPosition3D(ext)
    conn.vehicle.moveToXY(ext, "", 0, x + 2.0, y + 1.0, keepRoute=2)
    check(conn.vehicle.getPosition3D(ext) == (x + 2.0, y + 1.0, z), "moveToXY at once")
    for _ in range(3):
        conn.simulationStep()
        p = conn.vehicle.getPosition3D(ext)
        check(max(abs(p[0] - x - 2.0), abs(p[1] - y - 1.0), abs(p[2] - z)) < 1e-9,
              "external drone holds its pose: %s" % (p,))
    check(conn.vehicle.getSpeed(ext) < 1e-9, "held drone speed 0")
    conn.vehicle.setParameter(ext, "utm.z", str(z + 1.5))
    check(abs(conn.vehicle.getPosition3D(ext)[2] - (z + 1.5)) < 1e-9, "utm.z sets the altitude")
    conn.vehicle.setParameter(ext, "utm.external", "0")
    held = conn.vehicle.getPosition3D(ext)
    conn.simulationStep()
    if ext in conn.vehicle.getIDList():
        p = conn.vehicle.getPosition3D(ext)
        d = math.dist(p, held)
        check(0.1 < d < 0.76, "released drone flies on with its policy (moved %.3f m)" % d)
    # Move a policy-flown drone: it continues from the new pose.
    if pol in conn.vehicle.getIDList():
        px, py, pz = conn.vehicle.getPosition3D(pol)
        conn.vehicle.moveToXY(pol, "", 0, px - 1.0, py + 0.5, keepRoute=2)
        conn.simulationStep()
        if pol in conn.vehicle.getIDList():
            p = conn.vehicle.getPosition3D(pol)
            check(math.dist(p, (px - 1.0, py + 0.5, pz)) < 0.76, "policy continues from the move")
    # A pose outside the airspace is refused with an error; the connection stays usable.
    try:
        conn.vehicle.moveToXY(pol, "", 0, 1e6, 1e6, keepRoute=2)
        check(False, "moveToXY outside the airspace accepted")
    except traci.TraCIException:
        pass
    try:
        conn.vehicle.getPosition3D("no-such-drone")
        check(False, "unknown vehicle accepted")
    except traci.TraCIException:
        pass
    conn.simulationStep()
    conn.close()
    print("python session 2: moveToXY, external hand-over, errors ok")


def read_csv(path):
    rows = []
    with open(path) as f:
        for line in f:
            p = line.split(",")
            rows.append((p[0], float(p[1]), p[2], *map(float, p[3:8])))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--utm", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--libtraci-client")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        run_scenario(args, args.scenario, tmp, True)
        # The stock episodes end within 35-65 steps; a generated 12-drone scenario whose episode
        # outlasts the 100 steps checks the reproduction over all of them.
        long_scenario = os.path.join(tmp, "long.pbtxt")
        write_long_scenario(long_scenario)
        run_scenario(args, long_scenario, tmp, False, min_positions=12 * STEPS)
    if failures:
        print("%d failure(s)" % len(failures))
        return 1
    print("PASS")
    return 0


def write_long_scenario(path):
    """A Hero and 11 Friends on crossing-free 150 m legs, GPS noise and start jitter on."""
    with open(path, "w") as f:
        f.write('name: "long12"\nairspace { min { x: -10 y: -10 z: 0 } max { x: 170 y: 80 z: 30 } }\n')
        for i in range(12):
            f.write('agent { id: "u%d" role: %s start { x: 0 y: %d z: 0 } goal { x: 150 y: %d z: 0 } '
                    'controller { route_follower {} } }\n'
                    % (i, "HERO" if i == 0 else "FRIEND", 6 * i, 6 * i))
        f.write("sensors { gps_noise_sigma_m: 0.05 }\nrandomization { start_jitter_m: 0.3 }\n"
                "seed: 5\n")


def run_scenario(args, scenario, tmp, interfere, min_positions=STEPS):
    if True:
        ref_path = os.path.join(tmp, "ref.xml")
        subprocess.run([args.utm, "run", scenario, "--fcd-output", ref_path], check=True,
                       stdout=subprocess.DEVNULL)
        ref = read_fcd(ref_path)
        served_path = os.path.join(tmp, "served.xml")
        s1, port1 = start_server(args.utm, scenario, "--fcd-output", served_path)
        s2, port2 = (start_server(args.utm, scenario) if interfere else (None, 0))
        try:
            if args.libtraci_client:
                csv = os.path.join(tmp, "libtraci.csv")
                rc = subprocess.run([args.libtraci_client, "--port", str(port1), "--port2",
                                     str(port2), "--steps", str(STEPS), "--out", csv]).returncode
                check(rc == 0, "libtraci client exit status %d" % rc)
                rows = read_csv(csv)
                n = compare(ref, [r[1:] for r in rows if r[0] == "get"], "libtraci getters")
                m = compare(ref, [r[1:] for r in rows if r[0] == "sub"], "libtraci subscription")
                check(n >= min_positions and m >= min(STEPS, 30),
                      "libtraci positions compared: %d, %d" % (n, m))
                print("libtraci: %d getter and %d subscription positions match the FCD" % (n, m))
            else:
                python_session1(port1, ref, min_positions)
                if interfere:
                    python_session2(port2)
            check(s1.wait(timeout=30) == 0, "server 1 exits 0 after close")
            if s2:
                check(s2.wait(timeout=30) == 0, "server 2 exits 0 after close")
        finally:
            for s in (s1, s2):
                if s and s.poll() is None:
                    s.kill()
                    s.wait()
        served = read_fcd(served_path)
        check(len(served) >= min(STEPS, len(ref)), "served FCD has %d steps" % len(served))
        for t, vehicles in served.items():
            check(ref.get(t) == vehicles, "served FCD at t=%s equals the reference" % t)


if __name__ == "__main__":
    sys.exit(main())
