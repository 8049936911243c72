#!/usr/bin/env python3
"""`utm cosim CORRIDOR.pbtxt --sumo-cfg F` with the Debian `sumo`: a corridor fleet in lockstep
with SUMO, its drones mirrored as POIs. Checks the exit code, UTM time = SUMO time = k * dt at
every step, and that at least 20 drones were mirrored at once.

usage: cosim_corridor_test.py --utm PATH/utm --corridor C.pbtxt --sumo-cfg F.sumocfg
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

STEPS = 200


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--utm", required=True)
    ap.add_argument("--corridor", required=True)
    ap.add_argument("--sumo-cfg", required=True)
    args = ap.parse_args()
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        report = os.path.join(tmp, "report.json")
        r = subprocess.run([args.utm, "cosim", args.corridor, "--sumo-cfg", args.sumo_cfg,
                            "--steps", str(STEPS), "--controller", "none", "--interceptor",
                            "pursuit", "--report-json", report],
                           capture_output=True, text=True, timeout=240)
        print(r.stdout, r.stderr)
        if r.returncode != 0:
            print("FAIL: exit code", r.returncode)
            return 1
        rep = json.load(open(report))
    dt = rep["dt"]
    if len(rep["lockstep"]) != STEPS + 1:
        failures.append("lockstep has %d entries" % len(rep["lockstep"]))
    for step, utm_t, sumo_t in rep["lockstep"]:
        if abs(utm_t - step * dt) > 1e-6 or abs(sumo_t - step * dt) > 1e-6:
            failures.append("step %d: utm %s sumo %s" % (step, utm_t, sumo_t))
    if rep["peak_mirrored"] < 20:
        failures.append("only %d drones mirrored" % rep["peak_mirrored"])
    for f in failures[:20]:
        print("FAIL:", f)
    print("ok" if not failures else "%d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
