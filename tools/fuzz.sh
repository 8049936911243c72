#!/usr/bin/env bash
# Runs one libFuzzer target of tests/fuzz (docs/fuzzing.md) under ASan + UBSan, or a short
# smoke of all of them.
#
#   tools/fuzz.sh TARGET SECONDS [--runs N] [--build DIR]
#   tools/fuzz.sh --smoke [SECONDS] [--build DIR]     (every target, SECONDS each, default 15)
#
# TARGET: scenario_loader, corridor_loader, checkpoint_reader, octomap_reader, traci_command.
# Configures and builds the clang fuzz build (default build-fuzz-clang, ccache when
# /work/ccache.env or ccache is there) with only the fuzz targets and their libraries. The
# working corpus is DIR/fuzz-corpus/TARGET, seeded from tests/data, scenarios/ and
# tests/fuzz/seeds; findings go to DIR/fuzz-artifacts/TARGET/. Each input may take 10 s and
# 2 GiB. Prints executions, coverage and time; exits non-zero on a crash, leak or timeout
# (then replay the artifact with DIR/tests/fuzz/TARGET_fuzzer FILE).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
targets=(scenario_loader corridor_loader checkpoint_reader octomap_reader traci_command)
data="$root/tests/data/scenarios"

usage() {
  sed -n '5,6p' "$0" | sed 's/^# *//' >&2
  exit 2
}

seeds_of() {
  case "$1" in
    scenario_loader) echo "$data/good $data/bad $data/bad_run $root/scenarios/stock" ;;
    corridor_loader) echo "$data/bad_corridor $root/scenarios/corridors" ;;
    checkpoint_reader)
      echo "$root/tests/fuzz/seeds/checkpoint_reader $data/good/fixtures $data/bad_run/fixtures" ;;
    octomap_reader) echo "$data/good/fixtures $data/bad/fixtures" ;;
    traci_command) echo "$root/tests/fuzz/seeds/traci_command" ;;
    *) echo "fuzz.sh: unknown target '$1' (one of: ${targets[*]})" >&2; exit 2 ;;
  esac
}

smoke=0
seconds=""
runs=""
build="$root/build-fuzz-clang"
target=""
while [ $# -gt 0 ]; do
  case "$1" in
    --smoke) smoke=1 ;;
    --build) build="$2"; shift ;;
    --runs) runs="$2"; shift ;;
    -h|--help) usage ;;
    *)
      if [ -z "$target" ] && [ "$smoke" -eq 0 ]; then target="$1"
      elif [ -z "$seconds" ]; then seconds="$1"
      else usage
      fi ;;
  esac
  shift
done
if [ "$smoke" -eq 1 ]; then
  seconds="${seconds:-15}"
  selected=("${targets[@]}")
else
  if [ -z "$target" ] || [ -z "$seconds" ]; then usage; fi
  seeds_of "$target" >/dev/null
  selected=("$target")
fi
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: SECONDS must be a whole number" >&2; exit 2; }
[ -z "$runs" ] || [[ "$runs" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: --runs needs a number" >&2; exit 2; }

# The clang build: configured once, then only the selected fuzz targets are (re)built.
# shellcheck disable=SC1091  # this machine's shared ccache settings, when present
if [ -f /work/ccache.env ]; then source /work/ccache.env; fi
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
    "${launcher[@]}" -DUTM_BUILD_FUZZERS=ON -DUTM_BUILD_TESTS=OFF -DUTM_BUILD_BENCHMARKS=OFF \
    -DUTM_BUILD_PYTHON=OFF >/dev/null
fi
cmake --build "$build" -j"${FUZZ_JOBS:-2}" --target "${selected[@]/%/_fuzzer}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for t in "${selected[@]}"; do
  corpus="$build/fuzz-corpus/$t"
  artifacts="$build/fuzz-artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  log="$build/fuzz-artifacts/$t.log"
  extra=()
  if [ -n "$runs" ]; then extra=(-runs="$runs"); fi
  start=$(date +%s)
  # shellcheck disable=SC2046  # the seed folders are one word each
  if "$build/tests/fuzz/${t}_fuzzer" "$corpus" $(seeds_of "$t") -max_total_time="$seconds" \
    -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "${extra[@]}" >"$log" 2>&1; then
    result=ok
  else
    result="FAILED (see $log and $artifacts)"
    status=1
  fi
  elapsed=$(($(date +%s) - start))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  echo "fuzz $t: ${execs:-?} executions, ${cov:-cov: ?}, ${elapsed} s: $result"
  if [ "$result" != ok ]; then grep -E '^(==[0-9]+==|SUMMARY|fuzz target:|.*runtime error)' "$log" | head -5; fi
done
exit "$status"
