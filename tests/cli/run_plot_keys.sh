#!/usr/bin/env bash
# `locus run` of a scenario with delay = "exact" and rlocus plots (examples/tracking-loop-exact.toml):
# the margins are printed (exact delay), the exact-delay locus is traced in the plot's window and
# drawn with its crossing labelled, and the [[plot]] keys (title, delay, gains, window, xlim,
# ylim) apply to their plot only. The crossing gain is K = 2 x GM = 5.3057853925562 (30-digit
# mpmath: GM 2.6528926962781 at 2.9662096399391 rad/s, README), drawn as "K = 5.306".
set -u
locus="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
py=/usr/bin/python3
[ -x "$py" ] || py=python3
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset DISPLAY WAYLAND_DISPLAY
# The example with SVG files, whose texts can be read back.
sed -e 's/-rlocus\.png"/-rlocus.svg"/' "$root/examples/tracking-loop-exact.toml" > "$tmp/t.toml"

if ! "$locus" run "$tmp/t.toml" > "$tmp/run.out" 2> "$tmp/run.err"; then
  echo "FAIL: run: $(cat "$tmp/run.err")"; fail=$((fail + 1))
fi
grep -q "gain margin    2.65289269628 (" "$tmp/run.out" ||
  { echo "FAIL: exact-delay margins not printed: $(cat "$tmp/run.out")"; fail=$((fail + 1)); }
for f in tracking-loop-exact-rlocus.svg tracking-loop-pade-rlocus.svg tracking-loop-exact-bode.svg; do
  grep -q "wrote $tmp/$f" "$tmp/run.out" || { echo "FAIL: run did not write $f"; fail=$((fail + 1)); }
done
"$py" - "$tmp" <<'PY' || { echo "FAIL: plot contents"; fail=$((fail + 1)); }
import sys, xml.etree.ElementTree as ET
d = sys.argv[1]
def texts(name):
    root = ET.parse(f"{d}/{name}").getroot()
    return ["".join(t.itertext()).strip() for t in root.iter("{http://www.w3.org/2000/svg}text")]
exact = texts("tracking-loop-exact-rlocus.svg")
assert "Root locus of Tracking loop K exp(-tau s)/(s (T s + 1)), [[plot]] keys in K, exact delay" in exact, exact
assert "K = 5.306" in exact, exact            # the first crossing, labelled with its gain
assert "Full view" not in exact, exact         # an exact-delay locus is drawn in its window only
pade = texts("tracking-loop-pade-rlocus.svg")
assert "Tracking loop, delay as [2/2] Pade, 0.0001 <= K <= 20" in pade, pade   # plot.title
assert "K = 5.307" in pade, pade              # the Pade(2) crossing, 2 x its GM 2.65331618848
assert "Full view" not in pade, pade           # xlim and ylim given: that view only
PY
# The JSON lists each plot with its delay model.
"$locus" run "$tmp/t.toml" --json > "$tmp/run.json" 2> /dev/null
"$py" - "$tmp/run.json" <<'PY' || { echo "FAIL: run --json plots"; fail=$((fail + 1)); }
import json, sys
j = json.load(open(sys.argv[1]))
delays = [p["delay"] for p in j["plots"]]
assert delays == ["exact", "pade:2", "exact"], delays
assert j["margins"]["delay_model"] == "exact", j["margins"]["delay_model"]
PY
# locus rlocus of the same file traces the same exact-delay locus: its crossing gain is the
# nominal K times the exact gain margin.
"$locus" rlocus "$tmp/t.toml" --json > "$tmp/r.json" 2> /dev/null
"$py" - "$tmp/r.json" <<'PY' || { echo "FAIL: rlocus crossing"; fail=$((fail + 1)); }
import json, sys
j = json.load(open(sys.argv[1]))
c = j["jw_crossings"][0]
assert abs(c["gain"] - 5.3057853925562) < 1e-9 * 5.3, c
assert abs(c["omega_rad_s"] - 2.9662096399391) < 1e-9 * 3, c
PY

if [ $fail -ne 0 ]; then echo "$fail failure(s)"; exit 1; fi
echo "run_plot_keys: all passed"
