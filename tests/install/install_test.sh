#!/usr/bin/env bash
# Acceptance of `cmake --install` (ctest install_examples, cmake/UtmInstall.cmake):
#   install_test.sh BUILD_DIR EXAMPLES_DIR SCRATCH
# 1. installs BUILD_DIR into SCRATCH/stage, then moves the prefix to SCRATCH/prefix (the
#    installed tree must not depend on where it was installed);
# 2. configures and builds EXAMPLES_DIR against it with find_package(utm) and runs both
#    examples on the installed data;
# 3. runs the installed `utm` from an empty working directory: its defaults resolve inside
#    SCRATCH/prefix/share/utm (not the source tree), `utm evaluate` flies the installed
#    policies, `utm run` an installed stock scenario, and a policy removed from the prefix is
#    missed there even though the source tree still has it.
set -euo pipefail
build=$1 examples=$2 scratch=$3
rm -rf "$scratch"
mkdir -p "$scratch/cwd"
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$scratch/stage" > "$scratch/install.log"
mv "$scratch/stage" "$scratch/prefix"
T=$scratch/prefix
for f in bin/utm lib/cmake/utm/utmConfig.cmake lib/cmake/utm/utmConfigVersion.cmake \
         lib/cmake/utm/utmTargets.cmake include/utm/utm/world.h include/utm/scenarios/scenario.pb.h \
         include/utm/policy/checkpoint.pb.h share/utm/policy/hero_robust.ckpt \
         share/utm/scenarios/stock/scenario1.pbtxt share/utm/scenarios/corridors/corridor_low.pbtxt \
         share/utm/tools/plot_sweep.py share/doc/utm/LICENSE; do
  [ -e "$T/$f" ] || fail "not installed: $f"
done

launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$examples" -B "$scratch/examples" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$T" "${launcher[@]}" > "$scratch/examples-configure.log" ||
  { cat "$scratch/examples-configure.log"; fail "examples do not configure"; }
cmake --build "$scratch/examples" -j2 > "$scratch/examples-build.log" ||
  { cat "$scratch/examples-build.log"; fail "examples do not build"; }

cd "$scratch/cwd"
out=$("$scratch/examples/run_episode" "$T/share/utm/scenarios/stock/scenario1.pbtxt")
echo "$out"
[[ $out == "scenario "*" seed "*": "*" after "*" steps"* ]] || fail "run_episode printed: $out"
out=$("$scratch/examples/corridor_fleet" "$T/share/utm/scenarios/corridors/corridor_low.pbtxt" 8)
echo "$out"
[[ $out == "corridor "*" drones, "*" goal rate "* ]] || fail "corridor_fleet printed: $out"
set +e
"$scratch/examples/run_episode" /nonexistent.pbtxt 2> err.txt
code=$?
set -e
[ "$code" = 2 ] || fail "run_episode of a missing file exited $code, not 2"

unset UTM_DATA_DIR
help=$("$T/bin/utm" sweep --help)
grep -qF "$T/share/utm/policy/hero_corridor.ckpt" <<< "$help" ||
  fail "utm sweep's default policy is not the installed one: $(grep -F hero_corridor <<< "$help")"
"$T/bin/utm" evaluate --episodes 5 > evaluate.txt || fail "installed utm evaluate failed"
grep -q "Scenario 2, final Hero" evaluate.txt || fail "utm evaluate printed: $(cat evaluate.txt)"
"$T/bin/utm" run "$T/share/utm/scenarios/stock/scenario1.pbtxt" > run.txt ||
  fail "installed utm run failed"
echo "utm run: $(head -1 run.txt)"
rm "$T/share/utm/policy/paper/hero_scenario1.ckpt"
set +e
"$T/bin/utm" evaluate --episodes 5 > /dev/null 2> missing.txt
code=$?
set -e
[ "$code" != 0 ] || fail "utm evaluate ran without an installed checkpoint (source tree used?)"
grep -qF "$T/share/utm/policy/paper/hero_scenario1.ckpt" missing.txt ||
  fail "the missing checkpoint is not named in the prefix: $(cat missing.txt)"
echo "install_test: OK"
