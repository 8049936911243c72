#!/usr/bin/env python3
"""Acceptance test of `utm serve CORRIDOR.pbtxt` with SUMO's unmodified Python traci.

300 steps of a corridor fleet: at least 20 vehicles seen; the departed and arrived lists
(simulation subscription) reproduce vehicle.getIDList() at every step, and
getMinExpectedNumber() is never below the vehicle count; a context subscription around one drone
(vehicle domain, 50 m, VAR_POSITION3D) returns exactly the drones whose getPosition3D lies
within 50 m of it (3-D distance, ego included), every step it is subscribed; a variable
subscription gives the same positions as the getters; setSpeed hands a drone over (it flies
along its heading at that speed) and -1 gives it back; moveToXY places an externally controlled
drone, which then holds its pose. Loopback only, a free port, bounded time.

usage: serve_corridor_test.py --utm PATH/utm --corridor C.pbtxt [--steps 300] [serve options...]
Prints the mean wall time per simulationStep (client side) as `step_ms <value>`.
"""
import argparse
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_python_test import start_server, traci, tc  # noqa: E402

RANGE = 50.0
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what, flush=True)


def within(positions, ego):
    p = positions[ego]
    return {v for v, q in positions.items() if math.dist(p, q) <= RANGE}


def session(port, steps):
    conn = traci.connect(port, host="127.0.0.1")
    conn.simulation.subscribe([tc.VAR_DEPARTED_VEHICLES_IDS, tc.VAR_ARRIVED_VEHICLES_IDS])
    present, seen = set(), set()
    ego = None
    context_checks = nonempty = 0
    handover = {}
    step_s = 0.0
    for k in range(steps):
        t0 = time.perf_counter()
        conn.simulationStep()
        step_s += time.perf_counter() - t0
        sim = conn.simulation.getSubscriptionResults()
        departed = sim[tc.VAR_DEPARTED_VEHICLES_IDS]
        arrived = sim[tc.VAR_ARRIVED_VEHICLES_IDS]
        check(not (set(departed) & present), "step %d: departed twice: %s" % (k, departed))
        check(set(arrived) <= present | set(departed), "step %d: unknown arrivals" % k)
        present |= set(departed)
        present -= set(arrived)
        seen |= set(departed)
        ids = conn.vehicle.getIDList()
        check(set(ids) == present, "step %d: getIDList %d vs departed-arrived %d"
              % (k, len(ids), len(present)))
        check(conn.simulation.getMinExpectedNumber() >= len(ids), "step %d: min expected" % k)
        positions = {v: conn.vehicle.getPosition3D(v) for v in ids}

        # Context subscription: the drones within RANGE of the ego, from the previous step on.
        if ego is not None and ego in positions:
            got = conn.vehicle.getContextSubscriptionResults(ego)
            expected = within(positions, ego)
            check(set(got) == expected, "step %d: context of %s: %s vs %s"
                  % (k, ego, sorted(got), sorted(expected)))
            for v, values in got.items():
                check(math.dist(values[tc.VAR_POSITION3D], positions[v]) < 1e-9,
                      "step %d: context position of %s" % (k, v))
            context_checks += 1
            nonempty += len(expected) > 1
        elif ids and (ego is None or ego not in positions):
            # (Re)subscribe around the drone with the most neighbours right now.
            ego = max(ids, key=lambda v: len(within(positions, v)))
            conn.vehicle.subscribeContext(ego, tc.CMD_GET_VEHICLE_VARIABLE, RANGE,
                                          [tc.VAR_POSITION3D])
            conn.vehicle.subscribe(ego, [tc.VAR_POSITION3D, tc.VAR_SPEED])

        if ego in positions:
            sub = conn.vehicle.getSubscriptionResults(ego)
            if sub:
                check(math.dist(sub[tc.VAR_POSITION3D], positions[ego]) < 1e-9,
                      "step %d: variable subscription of %s" % (k, ego))

        # Hand-over at step 150: setSpeed on one drone, moveToXY + utm.external on another.
        others = sorted(v for v in ids if v != ego)
        if k == 150 and len(others) >= 2:
            a, b = others[0], others[1]
            conn.vehicle.setSpeed(a, 3.0)
            handover["speed"] = (a, positions[a])
            x, y, z = positions[b]
            conn.vehicle.setParameter(b, "utm.external", "1")
            conn.vehicle.moveToXY(b, "", 0, x + 1.0, y, keepRoute=2)
            handover["hold"] = (b, (x + 1.0, y, z))
        elif k > 150 and "speed" in handover:
            a, start = handover["speed"]
            b, held = handover["hold"]
            if k <= 160 and a in positions:
                check(abs(math.dist(positions[a], start) - 3.0 * 0.1 * (k - 150)) < 1e-6,
                      "step %d: %s flies at the set speed" % (k, a))
                check(abs(conn.vehicle.getSpeed(a) - 3.0) < 1e-9, "step %d: getSpeed %s" % (k, a))
            if k == 160 and a in positions:
                conn.vehicle.setSpeed(a, -1)
                handover["released"] = positions[a]
            if k == 161 and a in positions:
                check(math.dist(positions[a], handover["released"]) > 0.7,
                      "step %d: %s flies on with its controller" % (k, a))
            if b in positions:
                check(math.dist(positions[b], held) < 1e-9, "step %d: %s holds its pose" % (k, b))
    check(len(seen) >= 20, "only %d vehicles seen" % len(seen))
    check(context_checks >= steps // 2, "only %d context checks" % context_checks)
    check(nonempty > 0, "no context result had a neighbour besides the ego")
    check("speed" in handover, "no hand-over done")
    check(conn.simulation.getTime() > steps * 0.1 - 1e-6, "time")
    print("seen %d vehicles, %d context checks (%d with neighbours), step_ms %.3f"
          % (len(seen), context_checks, nonempty, 1000.0 * step_s / steps), flush=True)
    conn.close()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--utm", required=True)
    ap.add_argument("--corridor", required=True)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--libtraci-client", help="also run this libtraci client against a server")
    args, extra = ap.parse_known_args()
    proc, port = start_server(args.utm, args.corridor, *extra)
    try:
        session(port, args.steps)
        proc.wait(timeout=30)
        check(proc.returncode == 0, "utm serve exit code %s" % proc.returncode)
    finally:
        if proc.poll() is None:
            proc.kill()
    if args.libtraci_client:
        proc, port = start_server(args.utm, args.corridor, *extra)
        try:
            rc = subprocess.run([args.libtraci_client, "--port", str(port), "--steps",
                                 str(args.steps)], timeout=240).returncode
            check(rc == 0, "libtraci corridor client exit code %s" % rc)
            proc.wait(timeout=30)
            check(proc.returncode == 0, "utm serve exit code %s (libtraci)" % proc.returncode)
        finally:
            if proc.poll() is None:
                proc.kill()
    if failures:
        print("%d failure(s)" % len(failures))
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
