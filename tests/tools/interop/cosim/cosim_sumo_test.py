#!/usr/bin/env python3
"""Integration test of `utm cosim` with a real SUMO (the Debian `sumo` binary).

Run 1: 200 steps. UTM and SUMO must report the same time after every step (k * dt), SUMO's own
FCD output must cover those 200 steps, each drone launched from a van must start at the van's
position as SUMO itself recorded it (SUMO's --fcd-output vs the UTM --fcd-output, same time),
(SUMO's FCD labels that state t - dt, see below), and the POI mirrored into SUMO must read back at the drone's position with its altitude.
Run 2: long enough for both deliveries to be delivered and recovered at their parked vans.

usage: cosim_sumo_test.py --utm PATH/utm --scenario scenarios/cosim/delivery.cosim.pbtxt
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what, flush=True)


def read_fcd(path):
    steps = {}
    for ts in ET.parse(path).getroot().iter("timestep"):
        steps[round(float(ts.get("time")), 6)] = {
            v.get("id"): (float(v.get("x")), float(v.get("y")), float(v.get("z", "0")))
            for v in ts.iter("vehicle")}
    return steps


def run(utm, scenario, tmp, steps, tag):
    report = os.path.join(tmp, tag + ".json")
    utm_fcd = os.path.join(tmp, tag + "-utm.xml")
    sumo_fcd = os.path.join(tmp, tag + "-sumo.xml")
    proc = subprocess.run([utm, "cosim", scenario, "--steps", str(steps), "--report-json", report,
                           "--fcd-output", utm_fcd, "--sumo-arg=--fcd-output",
                           "--sumo-arg=" + sumo_fcd], stdout=subprocess.PIPE, text=True,
                          timeout=150)
    print(proc.stdout, end="")
    check(proc.returncode == 0, "%s: utm cosim exit status %d" % (tag, proc.returncode))
    with open(report) as f:
        rep = json.load(f)
    return rep, read_fcd(utm_fcd), read_fcd(sumo_fcd)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--utm", required=True)
    ap.add_argument("--scenario", required=True)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        rep, utm_fcd, sumo_fcd = run(args.utm, args.scenario, tmp, 200, "run1")
        dt = rep["dt"]
        lock = rep["lockstep"]
        check(len(lock) == 201, "201 lockstep records (got %d)" % len(lock))
        for k, (step, t_utm, t_sumo) in enumerate(lock):
            check(step == k and abs(t_utm - k * dt) < 1e-9 and abs(t_sumo - t_utm) < 1e-9,
                  "step %d: utm %s sumo %s" % (k, t_utm, t_sumo))
        sumo_times = sorted(sumo_fcd)
        check(sumo_times and abs(sumo_times[-1] - 199 * dt) < 1e-6,
              "SUMO's FCD ends at step 199's start time (got %s)" % sumo_times[-1:])
        check(len(sumo_times) == 200, "SUMO wrote 200 FCD steps (got %d)" % len(sumo_times))
        launches = {l["drone"]: l for l in rep["launches"]}
        check(set(launches) == {"drone_a", "drone_b"}, "both drones launched: %s" % launches)
        for drone, van, t_launch in (("drone_a", "van0", 5.0), ("drone_b", "van1", 8.0)):
            l = launches.get(drone)
            if not l:
                continue
            check(l["vehicle"] == van and abs(l["time"] - t_launch) < 1e-9,
                  "%s launched by %s at %s" % (drone, l["vehicle"], l["time"]))
            t = round(l["time"], 6)
            # SUMO labels its outputs with the time the step began: the state TraCI reports
            # at time t (after the step t - dt -> t) is SUMO's FCD timestep t - dt.
            van_pos = sumo_fcd.get(round(t - dt, 6), {}).get(van)
            drone_pos = utm_fcd.get(t, {}).get(drone)
            check(van_pos is not None and drone_pos is not None,
                  "%s: van and drone in the FCD files at t=%s" % (drone, t))
            if van_pos and drone_pos:
                # SUMO prints 2 decimals, the UTM FCD 3.
                check(abs(van_pos[0] - drone_pos[0]) <= 0.006 and
                      abs(van_pos[1] - drone_pos[1]) <= 0.006,
                      "%s starts at %s's position: drone %s, van (SUMO FCD) %s"
                      % (drone, van, drone_pos, van_pos))
                check(abs(drone_pos[2]) < 1e-9, "%s starts on the ground" % drone)
            check(math.dist(l["vehicle_pos"], l["drone_pos"]) < 1e-9,
                  "%s: placed at the position read from SUMO" % drone)
            # Not shown before the launch, flying after it.
            before = utm_fcd.get(round(t - dt, 6), {})
            check(drone not in before, "%s not in the air before its launch" % drone)
            later = utm_fcd.get(round(t + 3.0, 6), {}).get(drone)
            check(later is not None and later[2] > 5.0, "%s climbs after launch: %s" % (drone, later))
        pois = {p["drone"]: p for p in rep["poi_checks"]}
        for drone, l in launches.items():
            p = pois.get(drone)
            check(p is not None and p["poi"] is not None and
                  math.dist(p["poi"], l["drone_pos"]) < 1e-6,
                  "%s mirrored as a SUMO POI at its position: %s" % (drone, p))

        rep2, utm2, _ = run(args.utm, args.scenario, tmp, 900, "run2")
        check(rep2["phases"] == {"drone_a": "recovered", "drone_b": "recovered"},
              "both drones recovered: %s" % rep2["phases"])
        for r in rep2["recoveries"]:
            d = math.dist(r["drone_pos"], r["vehicle_pos"])
            check(d <= 1.0 + 1e-9, "%s recovered within 1 m of %s (%.3f m)"
                  % (r["drone"], r["vehicle"], d))
        print("costs (us):", rep2["cost_us"])
    if failures:
        print("%d failure(s)" % len(failures))
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
