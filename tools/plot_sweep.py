#!/usr/bin/env python3
"""Plots a `utm sweep` table: one PNG per metric vs density, one line per controller.

Usage: plot_sweep.py SWEEP_CSV OUT_DIR
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METRICS = [
    ("collisions_per_flight", "collisions per flight"),
    ("los_per_flight", "LoS events per flight"),
    ("nmac_events", "NMAC events"),
    ("intrusion_prevention_rate", "intrusion prevention rate"),
    ("mean_severity", "mean intrusion severity"),
    ("goal_rate", "goal rate"),
    ("mean_path_efficiency", "path efficiency (flown / nominal)"),
    ("mean_delay_s", "mean delay [s]"),
    ("decision_transparency", "decision transparency (hero)"),
    ("attribution_consistency", "attribution consistency (hero)"),
]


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
            pts = [(float(r["peak_airborne"]), float(r[key])) for r in rows
                   if r["controller"] == c and r.get(key) not in (None, "", "nan")]
            if not pts:
                continue
            pts.sort()
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=c)
            drawn = True
        if not drawn:
            plt.close(fig)
            continue
        ax.set_xlabel("peak concurrent drones")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(sys.argv[2], key + ".png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
