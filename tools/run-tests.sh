#!/usr/bin/env bash
# Builds the project and runs the whole test suite with ctest.
#   bash tools/run-tests.sh              Release build in build/, all tests
#   bash tools/run-tests.sh --sanitize   AddressSanitizer + UBSan build in build-asan/
# Extra arguments after the flag are passed to ctest (e.g. -R Loader).
set -euo pipefail
cd "$(dirname "$0")/.."

build=build
flags=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  build=build-asan
  # -O1 -g1 (line tables): ASan's usual setting; full -g at -O2 took ~20 of the
  # 34 CI minutes on 2 cores.
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
    -DUTM_SANITIZE=ON -DUTM_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
jobs=$(nproc 2>/dev/null || echo 2)

cmake -S . -B "$build" "${flags[@]}"
cmake --build "$build" -j"$jobs"
ctest --test-dir "$build" --output-on-failure -j"$jobs" "$@"
