#!/usr/bin/env bash
# The README's main command, after the build: what the simulator is for, in about a minute on
# 2 cores. A density sweep of the stock corridor scenarios/corridors/corridor_medium.pbtxt (25
# to 200 flights, 3 seeds) with the learned dense-traffic policy (policy/hero_fleet.ckpt) against
# MVP (BlueSky's resolver) and no avoidance; the sweep report with plots; a 3-D viewer page of one
# run (100 flights, the learned policy); then Table I of the paper with the shipped policies.
# Usage: tools/demo.sh [OUT_DIR]   (default build/demo; $UTM overrides the utm binary)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
utm="${UTM:-$root/build/tools/utm}"
out="${1:-$root/build/demo}"
cd "$root"
mkdir -p "$out"

echo "== density sweep: corridor_medium, 25-200 flights x 3 seeds, fleet policy vs mvp vs none"
"$utm" sweep scenarios/corridors/corridor_medium.pbtxt --densities 25,50,100,200 --seeds 3 \
  --controller fleet --controller mvp --controller none --threads 2 --out "$out/sweep" \
  2>"$out/sweep.log"
# The report's first table: who wins where.
sed -n '/^| flights/,/^$/p' "$out/sweep/report.md"

echo "== viewer page of one run (100 flights, seed 0, the learned policy)"
"$utm" view "$out/sweep" --density 100 --controller fleet -o "$out/sweep/view.html"

echo "== Table I"
"$utm" evaluate

echo
echo "Sweep report: $out/sweep/report.md (plots: $out/sweep/*.png)"
echo "3-D replay:   $out/sweep/view.html (open it in a browser; nothing is fetched)"
