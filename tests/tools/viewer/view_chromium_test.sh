#!/usr/bin/env bash
# The `utm view` page in headless Chromium (ctest viewer_chromium): a page written from a short
# Scenario 1 run with --fcd-explain loads without console errors, and at two times (URL hash
# #t=...) the drones are drawn at different places (the page's status JSON) and the screenshots
# differ. Exit 77 (ctest SKIP_RETURN_CODE) when chromium or the viewer bundle is absent.
# Usage: view_chromium_test.sh UTM_BINARY SOURCE_DIR
set -euo pipefail
utm="$1"
src="$2"
chromium="${UTM_CHROMIUM:-chromium}"
if ! command -v "$chromium" >/dev/null 2>&1; then
  echo "SKIP: no $chromium (Debian package chromium)"
  exit 77
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

cd "$src"
"$utm" run scenarios/stock/scenario1.pbtxt --fcd-output "$work/run.fcd.xml" --fcd-explain \
  >/dev/null
set +e
"$utm" view "$work/run.fcd.xml" --scenario scenarios/stock/scenario1.pbtxt -o "$work/view.html" \
  2>"$work/view.err"
rc=$?
set -e
if [ $rc -ne 0 ]; then
  cat "$work/view.err"
  if grep -q "viewer bundle" "$work/view.err"; then echo "SKIP: no viewer bundle"; exit 77; fi
  exit 1
fi

# Chromium: software WebGL, a fixed window, virtual time so the page settles; one run per time
# writes both the DOM and the screenshot. The two times run in parallel.
browse() {  # browse HASH OUT_PREFIX
  "$chromium" --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader \
    --use-angle=swiftshader --window-size=1000,700 --virtual-time-budget=1000 \
    --user-data-dir="$2.profile" --enable-logging=stderr --v=0 --dump-dom \
    --screenshot="$2.png" "file://$work/view.html#$1" >"$2.out" 2>"$2.err" || true
}
browse "t=2&drone=hero" "$work/at2" &
browse "t=5&drone=hero" "$work/at5" &
wait

/usr/bin/python3 - "$work" <<'PY'
import html, json, re, sys
work = sys.argv[1]
status = {}
for t in (2, 5):
    dom = open(f"{work}/at{t}.out").read()
    m = re.search(r'<pre id="utm-status"[^>]*>(.*?)</pre>', dom, re.S)
    assert m, f"t={t}: no status element in the DOM"
    s = json.loads(html.unescape(m.group(1)))
    assert s["ready"] and not s["errors"], f"t={t}: page not ready: {s}"
    assert abs(s["t"] - t) < 1e-6, s["t"]
    assert s["selected"] == "hero", s
    assert len(s["drones"]) >= 2, s
    status[t] = {d[0]: (d[1], d[2]) for d in s["drones"]}
    info = re.search(r'<div id="info">(.*?)</div>', dom, re.S).group(1)
    assert "decision" in info and "top features" in info, f"t={t}: no decision shown: {info}"
    # Console messages of the page (software WebGL's "GL Driver Message" notes are the driver's).
    for line in open(f"{work}/at{t}.err", errors="replace"):
        if ("CONSOLE" in line and "GL Driver Message" not in line) or "Uncaught" in line:
            raise AssertionError(f"t={t}: console message: {line.strip()}")
moved = [d for d in status[2] if d in status[5] and
         max(abs(a - b) for a, b in zip(status[2][d], status[5][d])) > 5]
assert moved, f"no drone moved on screen between t=2 and t=5: {status}"
a = open(f"{work}/at2.png", "rb").read()
b = open(f"{work}/at5.png", "rb").read()
assert len(a) > 10000 and len(b) > 10000, "screenshots missing or empty"
assert a != b, "screenshots at t=2 and t=5 are identical"
print(f"ok: {len(moved)} drones moved on screen: " +
      ", ".join(f"{d} {status[2][d]} -> {status[5][d]}" for d in moved))
PY
