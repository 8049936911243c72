#!/usr/bin/env bash
# `utm view` on bad input (ctest viewer_cli): exit 2 with a located message and no page for a
# bad FCD file, a missing file, a sweep folder without sweep.json and a scene option given with
# a sweep folder; exit 1 naming the bundle when it is missing; a page for a good FCD file.
# Usage: view_cli_test.sh UTM_BINARY SOURCE_DIR
set -uo pipefail
utm="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail=0
expect() {  # expect CODE PATTERN ARGS...: utm view ARGS exits CODE, stderr matches PATTERN
  local code="$1" pattern="$2"
  shift 2
  "$utm" view "$@" -o "$work/page.html" >"$work/out" 2>"$work/err"
  local rc=$?
  if [ "$rc" -ne "$code" ] || ! grep -q -- "$pattern" "$work/err"; then
    echo "FAIL: utm view $*: exit $rc (want $code), stderr: $(cat "$work/err")"
    fail=1
  fi
  if [ "$code" -ne 0 ] && [ -e "$work/page.html" ]; then
    echo "FAIL: utm view $*: wrote a page despite the error"
    fail=1
  fi
  rm -f "$work/page.html"
}

printf '<fcd-export>\n  <timestep time="0">\n    <vehicle id="a" x="1" y="oops"/>\n' >"$work/bad.xml"
expect 2 "bad.xml:3:30: error: y=\"oops\": not a finite number" "$work/bad.xml"
expect 2 "no such file" "$work/missing.xml"
mkdir "$work/empty"
expect 2 "not a sweep folder" "$work/empty"
expect 2 "brings its own corridor" "$work/empty" --scenario "$src/scenarios/stock/scenario1.pbtxt"
printf '<fcd-export><timestep time="0"><vehicle id="a" x="1" y="2"/></timestep></fcd-export>\n' \
  >"$work/good.xml"
expect 2 "nope.pbtxt" "$work/good.xml" --scenario "$work/nope.pbtxt"
UTM_VIEWER_BUNDLE="$work/none.js" expect 1 "viewer bundle" "$work/good.xml"
# A good file gives a page, unless the build has no bundle (then the error above is all).
if "$utm" view "$work/good.xml" -o "$work/page.html" 2>"$work/err"; then
  grep -q '"id":"a"' "$work/page.html" || { echo "FAIL: the page lacks drone a"; fail=1; }
elif ! grep -q "viewer bundle" "$work/err"; then
  echo "FAIL: good FCD: $(cat "$work/err")"
  fail=1
fi
exit $fail
