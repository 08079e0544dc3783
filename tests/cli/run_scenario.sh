#!/usr/bin/env bash
# `locus run SCENARIO` makes every [[plot]] of the file (relative to the file's folder) and
# prints the margins summary; every command applies the file's [analysis] options unless its
# own option is given, and says which it used. A failing plot leaves no plot file behind.
set -u
locus="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
py=/usr/bin/python3
[ -x "$py" ] || py=python3
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset DISPLAY WAYLAND_DISPLAY
mkdir -p "$tmp/study" "$tmp/elsewhere"
cp "$root/examples/tracking-loop.toml" "$tmp/study/"
sc="$tmp/study/tracking-loop.toml"

# run from another folder: the plots go next to the scenario file
if ! (cd "$tmp/elsewhere" && "$locus" run "$sc" > "$tmp/run.out" 2> "$tmp/run.err"); then
  echo "FAIL: run: $(cat "$tmp/run.err")"; fail=$((fail + 1))
fi
for f in tracking-loop-bode.svg tracking-loop-nyquist.svg tracking-loop-nichols.svg \
         tracking-loop-rlocus.png; do
  [ -s "$tmp/study/$f" ] || { echo "FAIL: run did not write $f"; fail=$((fail + 1)); }
  grep -q "wrote $tmp/study/$f" "$tmp/run.out" || { echo "FAIL: run did not say it wrote $f"; fail=$((fail + 1)); }
done
[ -z "$(ls -A "$tmp/elsewhere")" ] || { echo "FAIL: run wrote into the working folder"; fail=$((fail + 1)); }
"$py" - "$tmp/study" <<'PY' || { echo "FAIL: run plot files"; fail=$((fail + 1)); }
import sys, xml.etree.ElementTree as ET
d = sys.argv[1]
for f in ["bode", "nyquist", "nichols"]:
    root = ET.parse(f"{d}/tracking-loop-{f}.svg").getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
png = open(f"{d}/tracking-loop-rlocus.png", "rb").read()
assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000
PY
grep -q "phase margin" "$tmp/run.out" || { echo "FAIL: no margins summary: $(cat "$tmp/run.out")"; fail=$((fail + 1)); }
grep -q "delay = pade:2 (\[analysis\])" "$tmp/run.err" ||
  { echo "FAIL: run does not say which analysis options it used: $(cat "$tmp/run.err")"; fail=$((fail + 1)); }

# margins takes delay and range from the file; the command line overrides them
"$locus" margins "$sc" --json > "$tmp/m1.json" 2> "$tmp/m1.err"
"$locus" margins "$sc" --json --delay exact --range 0.1:10 > "$tmp/m2.json" 2> "$tmp/m2.err"
"$py" - "$tmp/m1.json" "$tmp/m2.json" <<'PY' || { echo "FAIL: margins analysis"; fail=$((fail + 1)); }
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["delay_model"] == "pade:2" and a["range_rad_s"] == [0.01, 8.0], (a["delay_model"], a["range_rad_s"])
assert b["delay_model"] == "exact" and b["range_rad_s"] == [0.1, 10.0], (b["delay_model"], b["range_rad_s"])
PY
grep -q "range_rad_s = \[0.01, 8\] (\[analysis\])" "$tmp/m1.err" || { echo "FAIL: m1 note: $(cat "$tmp/m1.err")"; fail=$((fail + 1)); }
grep -q "delay = exact (--delay)" "$tmp/m2.err" || { echo "FAIL: m2 note: $(cat "$tmp/m2.err")"; fail=$((fail + 1)); }
grep -q "not used by this command: analysis.points, analysis.gains, analysis.at_gain" "$tmp/m1.err" ||
  { echo "FAIL: m1 does not list the unused keys: $(cat "$tmp/m1.err")"; fail=$((fail + 1)); }

# bode: range and points from the file
"$locus" bode "$sc" --json > "$tmp/b.json" 2> "$tmp/b.err"
"$py" - "$tmp/b.json" <<'PY' || { echo "FAIL: bode analysis"; fail=$((fail + 1)); }
import json, sys
d = json.load(open(sys.argv[1]))
assert d["base_points"] == 300 and d["range_rad_s"] == [0.01, 8.0] and d["delay_model"] == "pade:2", d["base_points"]
PY

# rlocus: delay (as --pade 4), gains and at_gain from the file; --at-gain overrides
"$locus" rlocus "$sc" --json > "$tmp/r1.json" 2> "$tmp/r1.err"
"$locus" rlocus "$sc" --json --at-gain 0.5 > "$tmp/r2.json" 2> "$tmp/r2.err"
"$py" - "$tmp/r1.json" "$tmp/r2.json" <<'PY' || { echo "FAIL: rlocus analysis"; fail=$((fail + 1)); }
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["pade_order"] == 2 and a["at_gain"]["gain"] == 2.0, (a["pade_order"], a["at_gain"])
assert a["gain_range"]["min"] == 1e-4 and a["gain_range"]["max"] == 20.0, a["gain_range"]
assert b["at_gain"]["gain"] == 0.5
PY
grep -q "at_gain = 0.5 (--at-gain)" "$tmp/r2.err" || { echo "FAIL: r2 note: $(cat "$tmp/r2.err")"; fail=$((fail + 1)); }

# a scenario whose second plot cannot be made (a window for a Pade locus, which has none): no
# plot at all
cat > "$tmp/study/bad-run.toml" <<'TOML'
[model]
expression = "2*exp(-0.2*s)/(s*(s+1))"
[[plot]]
type = "bode"
file = "bad-bode.svg"
[[plot]]
type = "rlocus"
file = "bad-rlocus.svg"
delay = "pade:2"
window = { re = [-4.0, 1.0], im = [-5.0, 5.0] }
TOML
"$locus" run "$tmp/study/bad-run.toml" > "$tmp/bad.out" 2> "$tmp/bad.err"; rc=$?
[ $rc -eq 2 ] || { echo "FAIL: bad run exit $rc: $(cat "$tmp/bad.err")"; fail=$((fail + 1)); }
grep -q "bad-run.toml:10:10, key 'plot\[1\].window'" "$tmp/bad.err" || { echo "FAIL: bad run message: $(cat "$tmp/bad.err")"; fail=$((fail + 1)); }
[ ! -s "$tmp/bad.out" ] || { echo "FAIL: bad run printed: $(cat "$tmp/bad.out")"; fail=$((fail + 1)); }
for f in bad-bode.svg bad-rlocus.svg; do
  [ ! -e "$tmp/study/$f" ] || { echo "FAIL: $f left behind"; fail=$((fail + 1)); }
done
if ls -a "$tmp/study" | grep -q locus-staged; then echo "FAIL: temporary left"; fail=$((fail + 1)); fi

# run wants a scenario file
"$locus" run "1/(s+1)" > /dev/null 2> "$tmp/nf.err"; rc=$?
[ $rc -eq 2 ] || { echo "FAIL: run of an expression: exit $rc"; fail=$((fail + 1)); }

# --delay overrides the file's analysis.delay: exact gives PM = 90 - K tau (deg) for
# K exp(-tau s)/s, K = 0.77, tau = 0.5; pade:2 the [2/2] model's (another number).
here="$(cd "$(dirname "$0")/../.." && pwd)"
pm() {
  python3 -c 'import json, sys; j = json.load(sys.stdin); print(j["margins"]["phase_margin_deg"], j["analysis"])'
}
exact=$(cd "$tmp" && "$locus" run "$here/examples/integrator-delay.toml" --json 2>/dev/null | pm)
pade=$(cd "$tmp" && "$locus" run "$here/examples/integrator-delay.toml" --json --delay pade:2 2>/dev/null | pm)
python3 -c 'import math, sys; e = float(sys.argv[1].split()[0]); assert abs(e - (90 - 0.385 * 180 / math.pi)) < 1e-9, e' "$exact" ||
  { echo "FAIL: run exact PM: $exact"; fail=$((fail + 1)); }
case "$pade" in
  *"delay = pade:2 (--delay)"*) ;;
  *) echo "FAIL: run --delay pade:2 not taken: $pade"; fail=$((fail + 1)) ;;
esac
[ "${pade%% *}" != "${exact%% *}" ] || { echo "FAIL: --delay pade:2 gave the exact PM"; fail=$((fail + 1)); }

if [ $fail -ne 0 ]; then echo "$fail failure(s)"; exit 1; fi
echo "run_scenario: all passed"
