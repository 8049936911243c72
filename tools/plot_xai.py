#!/usr/bin/env python3
"""Draw the explainability figures from the CSV files written by xai::writeReportData.

Usage:
  plot_xai.py --dir OUT [--training-log FILE ...] [--trajectory FILE] [--top N]
  plot_xai.py --compare DIR_A DIR_B [--labels A B] --out OUT [--top N]

Every figure is drawn only when its CSV exists in OUT (or is given explicitly), so the script
works on partial outputs. PNGs are written into OUT. Formats: docs/xai.md.

Figures:
  saliency_top.png        top-N mean |gradient| features (paper Fig. 5 style)
  saliency_grouped.png    saliency summed per feature group
  action_distance.png     taken-action frequency per adversary-distance bin (+ bin counts)
  entropy_episode.png     mean policy entropy per control step (+/- std, count of episodes)
  confident_ratio.png     confident-decision ratio over thresholds
  partial_dependence.png  PD (bold) and ICE lines of the most probable actions per feature
  deletion_curve.png      retained probability / decision agreement, saliency vs random order
  ig_completeness.png     integrated-gradients completeness error vs number of steps
  trajectory_ep<N>.png    3D Hero / Friend / Adversary paths (paper Figs. 2-4 style)
  training_curves.png     goal rate, collision + evasion rate, mean reward (last 100),
                          closest approach with the 1.5 m collision radius (paper Fig. 1)
  saliency_compare.png    (--compare) top features of two reports side by side (Fig. 5)
"""

import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (backend must be chosen first)

COLLISION_RADIUS_M = 1.5
AGENT_COLOURS = {"Hero": "tab:blue", "Friend": "tab:green", "Adversary": "tab:red"}
SCENARIO_COLOURS = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange"]


def read_csv(path):
    """Returns (header, rows as dicts) or None when the file does not exist."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        return reader.fieldnames or [], rows


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def save(fig, out_dir, name, written):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)


def plot_saliency_top(d, top, written):
    t = read_csv(os.path.join(d, "saliency.csv"))
    if not t or not t[1]:
        return
    rows = sorted(t[1], key=lambda r: -num(r["mean_abs_saliency"]))[:top]
    rows.reverse()  # largest at the top of a horizontal bar chart
    groups = sorted({r["group"] for r in t[1]})
    cmap = plt.get_cmap("tab10")
    colour = {g: cmap(i % 10) for i, g in enumerate(groups)}
    fig, ax = plt.subplots(figsize=(7, 0.35 * len(rows) + 1.5))
    ax.barh([r["feature"] for r in rows], [num(r["mean_abs_saliency"]) for r in rows],
            xerr=[num(r["std_abs_saliency"]) for r in rows], color=[colour[r["group"]] for r in rows],
            error_kw={"elinewidth": 0.6, "alpha": 0.5})
    handles = [plt.Rectangle((0, 0), 1, 1, color=colour[g]) for g in groups]
    ax.legend(handles, groups, fontsize=8, loc="lower right")
    ax.set_xlabel("mean |d target / d feature| over decisions")
    ax.set_title("Top %d gradient-saliency features" % len(rows))
    save(fig, d, "saliency_top.png", written)


def plot_saliency_grouped(d, written):
    t = read_csv(os.path.join(d, "grouped_saliency.csv"))
    if not t or not t[1]:
        return
    rows = t[1]
    fig, ax = plt.subplots(figsize=(7, 4))
    names = ["%s (%s)" % (r["group"], r["num_features"]) for r in rows]
    ax.bar(names, [num(r["sum"]) for r in rows], color="tab:blue")
    for i, r in enumerate(rows):
        ax.text(i, num(r["sum"]), "%.0f%%" % (100 * num(r["share"])), ha="center", va="bottom",
                fontsize=8)
    ax.set_ylabel("sum of mean |saliency| over the group")
    ax.set_title("Saliency by feature group (number of features)")
    plt.setp(ax.get_xticklabels(), rotation=30, ha="right")
    save(fig, d, "saliency_grouped.png", written)


def plot_action_distance(d, written):
    t = read_csv(os.path.join(d, "action_distance.csv"))
    if not t or not t[1]:
        return
    header, rows = t
    actions = [h[len("freq_"):] for h in header if h.startswith("freq_")]
    labels = []
    for r in rows:
        hi = num(r["bin_hi"])
        labels.append("%g-%s" % (num(r["bin_lo"]), "inf" if math.isinf(hi) else "%g" % hi))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    bottom = [0.0] * len(rows)
    cmap = plt.get_cmap("tab10")
    for i, a in enumerate(actions):
        vals = [num(r["freq_" + a]) if int(num(r["count"])) > 0 else 0.0 for r in rows]
        ax.bar(labels, vals, bottom=bottom, label=a, color=cmap(i % 10))
        bottom = [b + v for b, v in zip(bottom, vals)]
    for i, r in enumerate(rows):
        ax.text(i, 1.01, "n=%d" % int(num(r["count"])), ha="center", va="bottom", fontsize=7)
    ax.set_ylim(0, 1.12)
    ax.set_xlabel("Hero-Adversary distance bin (m)")
    ax.set_ylabel("fraction of decisions in bin")
    ax.set_title("Action distribution vs adversary distance")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    plt.setp(ax.get_xticklabels(), rotation=30, ha="right")
    save(fig, d, "action_distance.png", written)


def plot_entropy(d, written):
    t = read_csv(os.path.join(d, "entropy_episode.csv"))
    if not t or not t[1]:
        return
    rows = t[1]
    steps = [num(r["step"]) for r in rows]
    mean = [num(r["mean_entropy"]) for r in rows]
    std = [num(r["std_entropy"]) for r in rows]
    count = [num(r["count"]) for r in rows]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(steps, mean, color="tab:purple", label="mean entropy")
    ax.fill_between(steps, [m - s for m, s in zip(mean, std)], [m + s for m, s in zip(mean, std)],
                    color="tab:purple", alpha=0.2, label="+/- 1 std")
    ax.set_xlabel("control step")
    ax.set_ylabel("policy entropy (nats)")
    ax.set_ylim(bottom=0)
    ax2 = ax.twinx()
    ax2.plot(steps, count, color="grey", lw=0.8, ls=":", label="episodes at step")
    ax2.set_ylabel("episodes still flying")
    ax2.set_ylim(0, max(count) * 1.05 if count else 1)
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=8, loc="upper right")
    ax.set_title("Policy entropy over the flight episode")
    save(fig, d, "entropy_episode.png", written)


def plot_confident(d, written):
    t = read_csv(os.path.join(d, "confident_ratio.csv"))
    if not t or not t[1]:
        return
    rows = t[1]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([num(r["threshold"]) for r in rows], [100 * num(r["ratio"]) for r in rows], "o-")
    ax.set_xlabel("confidence threshold on max pi(a|s)")
    ax.set_ylabel("confident decisions (%)")
    ax.set_ylim(0, 105)
    ax.set_title("Confident decision ratio over thresholds")
    ax.grid(alpha=0.3)
    save(fig, d, "confident_ratio.png", written)


def plot_partial_dependence(d, written, max_ice=40):
    t = read_csv(os.path.join(d, "partial_dependence.csv"))
    if not t or not t[1]:
        return
    header, rows = t
    actions = [h[len("prob_"):] for h in header if h.startswith("prob_")]
    features = []
    for r in rows:
        if r["feature"] not in features:
            features.append(r["feature"])
    n = len(features)
    cols = min(n, 2)
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(6 * cols, 3.8 * nrows), squeeze=False)
    cmap = plt.get_cmap("tab10")
    for k, feat in enumerate(features):
        ax = axes[k // cols][k % cols]
        fr = [r for r in rows if r["feature"] == feat]
        pd_rows = sorted([r for r in fr if r["line"] == "-1"], key=lambda r: int(r["grid_index"]))
        x = [num(r["value"]) for r in pd_rows]
        # Show the two actions with the largest mean PD probability.
        means = {a: sum(num(r["prob_" + a]) for r in pd_rows) / max(len(pd_rows), 1)
                 for a in actions}
        shown = sorted(actions, key=lambda a: -means[a])[:2]
        for ai, a in enumerate(shown):
            c = cmap(actions.index(a) % 10)
            lines = {}
            for r in fr:
                if r["line"] != "-1" and int(r["line"]) < max_ice:
                    lines.setdefault(r["line"], []).append(r)
            for lr in lines.values():
                lr.sort(key=lambda r: int(r["grid_index"]))
                ax.plot([num(r["value"]) for r in lr], [num(r["prob_" + a]) for r in lr],
                        color=c, alpha=0.12, lw=0.7)
            ax.plot(x, [num(r["prob_" + a]) for r in pd_rows], color=c, lw=2.5,
                    label="PD pi(%s)" % a)
        ax.set_xlabel(feat + " (5th-95th percentile)")
        ax.set_ylabel("action probability")
        ax.set_ylim(-0.02, 1.02)
        ax.legend(fontsize=8)
        ax.set_title("Partial dependence + ICE: " + feat)
    for k in range(n, nrows * cols):
        axes[k // cols][k % cols].axis("off")
    save(fig, d, "partial_dependence.png", written)


def plot_deletion(d, written):
    t = read_csv(os.path.join(d, "deletion_curve.csv"))
    if not t or not t[1]:
        return
    rows = t[1]
    x = [num(r["fraction"]) for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, key, label in ((axes[0], "prob", "pi(original action)"),
                           (axes[1], "agreement", "greedy decision unchanged")):
        s = [num(r["saliency_" + key]) for r in rows]
        rnd = [num(r["random_" + key]) for r in rows]
        auc_s = sum(0.5 * (s[i] + s[i - 1]) * (x[i] - x[i - 1]) for i in range(1, len(x)))
        auc_r = sum(0.5 * (rnd[i] + rnd[i - 1]) * (x[i] - x[i - 1]) for i in range(1, len(x)))
        ax.plot(x, s, "o-", ms=3, color="tab:red", label="saliency order (AUC %.3f)" % auc_s)
        ax.plot(x, rnd, "s-", ms=3, color="tab:grey", label="random order (AUC %.3f)" % auc_r)
        ax.set_xlabel("fraction of features deleted (set to mean)")
        ax.set_ylabel(label)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Deletion curves")
    save(fig, d, "deletion_curve.png", written)


def plot_ig(d, written):
    t = read_csv(os.path.join(d, "ig_completeness.csv"))
    if not t or not t[1]:
        return
    rows = t[1]
    steps = [num(r["steps"]) for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4))
    for key, style in (("pooled_error", "o-"), ("mean_error", "s--"), ("max_error", "^:")):
        vals = [max(100 * num(r[key]), 1e-9) for r in rows]
        ax.plot(steps, vals, style, label=key.replace("_", " "))
    ax.axhline(5.0, color="k", ls="--", lw=0.8, label="5% criterion")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("Riemann steps")
    ax.set_ylabel("completeness error (%)")
    ax.set_title("Integrated gradients completeness")
    ax.legend(fontsize=8)
    save(fig, d, "ig_completeness.png", written)


def plot_trajectories(path, out_dir, written, max_episodes=4):
    t = read_csv(path)
    if not t or not t[1]:
        return
    episodes = {}
    for r in t[1]:
        episodes.setdefault(int(num(r["episode"])), []).append(r)
    for ep in sorted(episodes)[:max_episodes]:
        rows = episodes[ep]
        fig = plt.figure(figsize=(7, 6))
        ax = fig.add_subplot(projection="3d")
        agents = []
        for r in rows:
            if r["agent"] not in agents:
                agents.append(r["agent"])
        pos = {}
        for a in agents:
            ar = sorted([r for r in rows if r["agent"] == a], key=lambda r: int(num(r["step"])))
            xs = [num(r["x"]) for r in ar]
            ys = [num(r["y"]) for r in ar]
            zs = [num(r["z"]) for r in ar]
            pos[a] = {int(num(r["step"])): (num(r["x"]), num(r["y"]), num(r["z"])) for r in ar}
            c = AGENT_COLOURS.get(a, None)
            ax.plot(xs, ys, zs, color=c, lw=1.8, label=a)
            ax.scatter([xs[0]], [ys[0]], [zs[0]], color=c, marker="o", s=30)
            ax.scatter([xs[-1]], [ys[-1]], [zs[-1]], color=c, marker="*", s=80)
        title = "Episode %d" % ep
        if "Hero" in pos and "Adversary" in pos:
            best = None
            for s, p in pos["Hero"].items():
                q = pos["Adversary"].get(s)
                if q is None:
                    continue
                dist = math.dist(p, q)
                if best is None or dist < best[0]:
                    best = (dist, p, q)
            if best is not None:
                dist, p, q = best
                ax.plot([p[0], q[0]], [p[1], q[1]], [p[2], q[2]], "k--", lw=1)
                title += ": closest Hero-Adversary approach %.2f m" % dist
        ax.set_xlabel("x east (m)")
        ax.set_ylabel("y north (m)")
        ax.set_zlabel("z up (m)")
        ax.set_title(title + "\n(o start, * end)", fontsize=10)
        ax.legend(fontsize=8)
        save(fig, out_dir, "trajectory_ep%d.png" % ep, written)


def plot_training(paths, out_dir, written, window=100):
    data = {}
    order = []
    for path in paths:
        t = read_csv(path)
        if not t:
            continue
        for r in t[1]:
            s = r.get("scenario") or os.path.basename(path)
            if s not in data:
                data[s] = []
                order.append(s)
            data[s].append(r)
    if not data:
        return

    def rolling(v):
        out, acc = [], 0.0
        for i, x in enumerate(v):
            acc += x
            if i >= window:
                acc -= v[i - window]
            out.append(acc / min(i + 1, window))
        return out

    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    for k, s in enumerate(order):
        rows = sorted(data[s], key=lambda r: num(r["episode"]))
        ep = [num(r["episode"]) for r in rows]
        c = SCENARIO_COLOURS[k % len(SCENARIO_COLOURS)]
        axes[0][0].plot(ep, [100 * v for v in rolling([num(r["goal"]) for r in rows])], color=c,
                        label=s)
        axes[0][1].plot(ep, [100 * v for v in rolling([num(r["collision"]) for r in rows])],
                        color=c, label=s + " collision")
        axes[0][1].plot(ep, [100 * v for v in rolling([num(r["evasion"]) for r in rows])],
                        color=c, ls="--", label=s + " evasion")
        axes[1][0].plot(ep, rolling([num(r["reward"]) for r in rows]), color=c, label=s)
        axes[1][1].plot(ep, rolling([num(r["closest_approach"]) for r in rows]), color=c,
                        label=s)
    axes[0][0].axhline(70, color="k", ls=":", lw=0.8, label="70% target")
    axes[0][0].set_title("Hero goal-reach rate (last %d)" % window)
    axes[0][0].set_ylabel("%")
    axes[0][1].set_title("Collision (solid) and evasion (dashed) rate (last %d)" % window)
    axes[0][1].set_ylabel("%")
    axes[1][0].set_title("Mean reward (last %d episodes)" % window)
    axes[1][1].axhline(COLLISION_RADIUS_M, color="k", ls="--", lw=1,
                       label="collision radius %.1f m" % COLLISION_RADIUS_M)
    axes[1][1].set_title("Closest approach (last %d)" % window)
    axes[1][1].set_ylabel("m")
    for row in axes:
        for ax in row:
            ax.set_xlabel("episode")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle("Training progression")
    save(fig, out_dir, "training_curves.png", written)


def plot_compare(dirs, labels, out_dir, top, written):
    tables = []
    for d in dirs:
        t = read_csv(os.path.join(d, "saliency.csv"))
        if not t or not t[1]:
            print("plot_xai: no saliency.csv in %s" % d, file=sys.stderr)
            return
        tables.append({r["feature"]: num(r["mean_abs_saliency"]) for r in t[1]})
    fig, axes = plt.subplots(1, len(tables), figsize=(6 * len(tables), 0.35 * top + 1.8))
    colours = SCENARIO_COLOURS
    for k, (tab, label) in enumerate(zip(tables, labels)):
        ax = axes[k] if len(tables) > 1 else axes
        rows = sorted(tab.items(), key=lambda kv: -kv[1])[:top]
        rows.reverse()
        ax.barh([f for f, _ in rows], [v for _, v in rows], color=colours[k % len(colours)])
        ax.set_title("%s: top %d gradient-saliency features" % (label, len(rows)), fontsize=10)
        ax.set_xlabel("mean saliency")
    save(fig, out_dir, "saliency_compare.png", written)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dir", help="directory with the XAI CSVs; PNGs go here")
    ap.add_argument("--compare", nargs=2, metavar="DIR", help="two report directories")
    ap.add_argument("--labels", nargs=2, default=["Scenario 1", "Scenario 2"])
    ap.add_argument("--out", help="output directory for --compare")
    ap.add_argument("--training-log", action="append", default=[],
                    help="training-log CSV (repeatable; default DIR/training_log.csv)")
    ap.add_argument("--trajectory", help="trajectory CSV (default DIR/trajectory.csv)")
    ap.add_argument("--top", type=int, default=15, help="features in the top-saliency bars")
    ap.add_argument("--window", type=int, default=100, help="training moving-average window")
    args = ap.parse_args(argv)
    if args.compare:
        out = args.out or args.compare[0]
        os.makedirs(out, exist_ok=True)
        written = []
        plot_compare(args.compare, args.labels, out, args.top, written)
        for p in written:
            print(p)
        return 0 if written else 1
    if not args.dir:
        ap.error("--dir or --compare is required")
    d = args.dir
    if not os.path.isdir(d):
        print("plot_xai: no such directory: %s" % d, file=sys.stderr)
        return 2
    written = []
    plot_saliency_top(d, args.top, written)
    plot_saliency_grouped(d, written)
    plot_action_distance(d, written)
    plot_entropy(d, written)
    plot_confident(d, written)
    plot_partial_dependence(d, written)
    plot_deletion(d, written)
    plot_ig(d, written)
    plot_trajectories(args.trajectory or os.path.join(d, "trajectory.csv"), d, written)
    plot_training(args.training_log or [os.path.join(d, "training_log.csv")], d, written,
                  args.window)
    for p in written:
        print(p)
    if not written:
        print("plot_xai: no CSV found in %s" % d, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
