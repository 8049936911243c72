#!/usr/bin/env python3
"""`utm run --fcd-output` is accepted by SUMO's traceExporter.py (sumo-tools), with output
formats that need no network: POIs (--poi-output) and ns-2 mobility (--ns2mobility-output).
Checks traceExporter succeeds and that every FCD point comes out with its coordinates.

usage: fcd_traceexporter_test.py --utm PATH/utm --scenario S.pbtxt
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

SUMO_HOME = os.environ.get("SUMO_HOME", "/usr/share/sumo")
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what, flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--utm", required=True)
    ap.add_argument("--scenario", required=True)
    args = ap.parse_args()
    exporter = os.path.join(SUMO_HOME, "tools", "traceExporter.py")
    with tempfile.TemporaryDirectory() as tmp:
        fcd = os.path.join(tmp, "run.fcd.xml")
        subprocess.run([args.utm, "run", args.scenario, "--fcd-output", fcd, "--episodes", "2"],
                       check=True, stdout=subprocess.DEVNULL)
        points = {}
        ids = set()
        for ts in ET.parse(fcd).getroot().iter("timestep"):
            for v in ts.iter("vehicle"):
                points[(v.get("id"), float(ts.get("time")))] = (float(v.get("x")),
                                                                 float(v.get("y")))
                ids.add(v.get("id"))
        check(len(points) > 100 and len(ids) >= 6, "FCD has %d points of %d drones"
              % (len(points), len(ids)))

        poi = os.path.join(tmp, "run.poi.xml")
        ns2 = os.path.join(tmp, "run.ns2")
        proc = subprocess.run([sys.executable, exporter, "--fcd-input", fcd, "--poi-output", poi,
                               "--ns2mobility-output", ns2], capture_output=True, text=True,
                              timeout=60)
        check(proc.returncode == 0, "traceExporter exit status %d: %s" % (proc.returncode,
                                                                           proc.stderr[-500:]))
        if proc.returncode == 0:
            got = {}
            for p in ET.parse(poi).getroot().iter("poi"):
                vid, t = p.get("id").rsplit("_", 1)
                got[(vid, float(t))] = (float(p.get("lon")), float(p.get("lat")))
            check(len(got) == len(points), "POIs: %d of %d points" % (len(got), len(points)))
            bad = [k for k, xy in points.items()
                   if k not in got or abs(got[k][0] - xy[0]) > 1e-6 or abs(got[k][1] - xy[1]) > 1e-6]
            check(not bad, "POI coordinates differ at %s" % bad[:5])

            setdest = re.compile(r'\$ns_ at (\S+) "\$node_\((\d+)\) setdest (\S+) (\S+) (\S+)"')
            moves = [setdest.match(line) for line in open(ns2)]
            moves = [m for m in moves if m]
            # ns-2 gets one setdest per point except each node's first (its initial X_/Y_).
            check(len(moves) >= len(points) - 2 * len(ids),
                  "ns-2 setdest lines: %d for %d points" % (len(moves), len(points)))
            xs = sorted(round(x, 3) for x, _ in points.values())
            for m in moves[:50]:
                check(round(float(m.group(3)), 3) in xs, "ns-2 x %s is an FCD x" % m.group(3))
            print("traceExporter: %d POIs, %d ns-2 moves from %d FCD points"
                  % (len(got), len(moves), len(points)))
    if failures:
        print("%d failure(s)" % len(failures))
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
