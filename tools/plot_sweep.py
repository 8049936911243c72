#!/usr/bin/env python3
"""Plots a `utm sweep` table: one PNG per metric vs peak concurrent drones, one line per
controller, with the 95 % interval over seeds as a shaded band (columns <metric>_lo and
<metric>_hi; no band where they are empty, e.g. with one seed).

Usage: plot_sweep.py SWEEP_CSV OUT_DIR
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METRICS = [
    ("collisions_per_flight", "collisions per flight"),
    ("coop_collisions_per_flight", "collisions per cooperative flight"),
    ("los_per_flight", "LoS events per flight"),
    ("coop_los_per_flight", "LoS events per cooperative flight"),
    ("nmac_events", "NMAC events"),
    ("collisions_per_flight_hour", "collisions per flight hour"),
    ("los_per_flight_hour", "LoS events per flight hour"),
    ("nmac_per_flight_hour", "NMAC events per flight hour"),
    ("los_time_per_flight_hour_s", "LoS pair time per flight hour [s]"),
    ("intrusion_prevention_rate", "intrusion prevention rate"),
    ("mean_severity", "mean intrusion severity"),
    ("multi_conflict_share", "share of conflicting drones in multi-aircraft conflicts"),
    ("goal_rate", "goal rate"),
    ("coop_goal_rate", "goal rate of cooperative flights"),
    ("mean_path_efficiency", "path efficiency (flown / nominal)"),
    ("extra_path_pct", "extra path [%]"),
    ("mean_delay_s", "mean delay [s]"),
    ("delay_pct", "delay [% of nominal flight time]"),
    ("dep", "domino effect parameter (vs none)"),
    ("steady_collisions_per_flight_hour", "steady state: collisions per flight hour"),
    ("steady_los_per_flight_hour", "steady state: LoS events per flight hour"),
    ("steady_nmac_per_flight_hour", "steady state: NMAC events per flight hour"),
    ("steady_goal_rate", "steady state: goal rate"),
    ("decision_transparency", "decision transparency (hero)"),
    ("attribution_consistency", "attribution consistency (hero)"),
]


def number(text):
    """The float in a CSV cell, or None when empty or not finite."""
    if text in (None, ""):
        return None
    value = float(text)
    return value if math.isfinite(value) else None


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[1])))
    os.makedirs(sys.argv[2], exist_ok=True)
    controllers = sorted({r["controller"] for r in rows})
    for key, label in METRICS:
        fig, ax = plt.subplots(figsize=(5, 3.5))
        drawn = False
        for c in controllers:
            pts = []
            for r in rows:
                y = number(r.get(key))
                if r["controller"] != c or y is None:
                    continue
                pts.append((float(r["peak_airborne"]), y, number(r.get(key + "_lo")),
                            number(r.get(key + "_hi"))))
            if not pts:
                continue
            pts.sort()
            (line,) = ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=c)
            band = [p for p in pts if p[2] is not None and p[3] is not None]
            if band:
                ax.fill_between([p[0] for p in band], [p[2] for p in band],
                                [p[3] for p in band], color=line.get_color(), alpha=0.2,
                                linewidth=0)
            drawn = True
        if not drawn:
            plt.close(fig)
            continue
        ax.set_xlabel("peak concurrent drones")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        # Written beside the target and renamed, so a killed run leaves no half PNG.
        target = os.path.join(sys.argv[2], key + ".png")
        tmp = os.path.join(sys.argv[2], "." + key + ".png.tmp")
        fig.savefig(tmp, dpi=110, format="png")
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, target)
        plt.close(fig)


if __name__ == "__main__":
    main()
