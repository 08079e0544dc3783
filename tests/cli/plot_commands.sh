#!/usr/bin/env bash
# --plot on bode, margins, nyquist, nichols and rlocus for known loops, headless (pngcairo and
# svg terminals): PNG signature and size, SVG well-formed with the expected labels and one path
# per root-locus branch; the expected numbers are closed forms computed here. And: no plot file
# is left behind when a command fails.
set -u
locus="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
py=/usr/bin/python3
[ -x "$py" ] || py=python3
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset DISPLAY WAYLAND_DISPLAY

run() {  # run NAME COMMAND...: must exit 0
  if ! "${@:2}" > "$tmp/$1.out" 2> "$tmp/$1.err"; then
    echo "FAIL: $1: exit $? : $(cat "$tmp/$1.err")"; fail=$((fail + 1)); return 1
  fi
}

# check_png FILE WIDTH HEIGHT: PNG signature, IHDR size, > 10 kB.
check_png() {
  "$py" - "$@" <<'PY' || { echo "FAIL: png $1"; fail=$((fail + 1)); }
import struct, sys, os
path, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
data = open(path, "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG signature"
assert data[12:16] == b"IHDR", "no IHDR"
width, height = struct.unpack(">II", data[16:24])
assert (width, height) == (w, h), (width, height)
assert len(data) > 10000, f"only {len(data)} bytes"
assert data[-8:-4] == b"IEND", "truncated (no IEND)"
PY
}

# check_svg FILE LABEL...: well-formed SVG containing every LABEL in its <text> elements.
check_svg() {
  "$py" - "$@" <<'PY' || { echo "FAIL: svg $1"; fail=$((fail + 1)); }
import sys, xml.etree.ElementTree as ET
SVG = "{http://www.w3.org/2000/svg}"
root = ET.parse(sys.argv[1]).getroot()
assert root.tag == SVG + "svg", root.tag
texts = ["".join(t.itertext()) for t in root.iter(SVG + "text")]
missing = [l for l in sys.argv[2:] if not any(l in t for t in texts)]
assert not missing, f"missing labels {missing}; have {texts}"
PY
}

# --- Bode and margins of L = 2/(s(s+1)(s+2)): GM = 3 (9.54 dB) at sqrt(2) rad/s; the gain
# crossover solves w^2 (w^2 + 1)(w^2 + 4) = 4, PM = 180 - 90 - atan(w) - atan(w/2).
loop="2/(s*(s+1)*(s+2))"
labels=$("$py" - <<'PY'
import math
lo, hi = 0.1, 2.0
for _ in range(200):
    w = (lo + hi) / 2
    if w*w*(w*w+1)*(w*w+4) > 4: hi = w
    else: lo = w
pm = 90 - math.degrees(math.atan(w) + math.atan(w / 2))
def short(x): return f"{x:.3g}"
print(f"GM = {short(20*math.log10(3))} dB at {short(math.sqrt(2))} rad/s")
print(f"PM = {short(pm)}° at {short(w)} rad/s")
PY
)
gm_label=$(echo "$labels" | sed -n 1p)
pm_label=$(echo "$labels" | sed -n 2p)
run bode_svg "$locus" bode "$loop" --plot "$tmp/bode.svg" &&
  check_svg "$tmp/bode.svg" "Magnitude (dB)" "Phase (deg)" "Frequency ω (rad/s)" "$gm_label" "$pm_label"
run bode_png "$locus" bode "$loop" --plot "$tmp/bode.png" && check_png "$tmp/bode.png" 800 800
if [ -s "$tmp/bode_png.out" ] && ! grep -q "wrote $tmp/bode.png" "$tmp/bode_png.out"; then
  echo "FAIL: bode --plot prints: $(cat "$tmp/bode_png.out")"; fail=$((fail + 1))
fi
run margins_svg "$locus" margins "$loop" --plot "$tmp/margins.svg" &&
  check_svg "$tmp/margins.svg" "$gm_label" "$pm_label" "Magnitude (dB)"
run margins_png "$locus" margins "$loop" --plot "$tmp/margins.PNG" && check_png "$tmp/margins.PNG" 800 800

# The headline margins are labelled (MATLAB's margin plot), the other crossovers are dots: the
# phase -90 - 0.5 w (deg, w in rad/s) of 2 exp(-0.5 s)/s crosses -180 - 360 k at w = pi (1 + 4 k):
# pi (GM 20 log10(pi/2) = 3.92 dB, the headline) and 5 pi (17.9 dB) within --range 0.1:20.
run margins_delay "$locus" margins "2*exp(-0.5*s)/s" --range 0.1:20 --plot "$tmp/delay.svg" &&
  "$py" - "$tmp/delay.svg" <<'PY' || { echo "FAIL: margins delay labels"; fail=$((fail + 1)); }
import math, sys, xml.etree.ElementTree as ET
SVG = "{http://www.w3.org/2000/svg}"
texts = ["".join(t.itertext()) for t in ET.parse(sys.argv[1]).getroot().iter(SVG + "text")]
# (a boxed label is written twice in gnuplot's SVG: background and text)
gms = sorted({t for t in texts if t.startswith("GM = ")})
pms = sorted({t for t in texts if t.startswith("PM = ")})
# phase crossovers: -90 - 0.5 w (deg) = -180 - 360 k  ->  w = pi (1 + 4 k); the smallest GM
assert gms == [f"GM = {20 * math.log10(math.pi / 2):.3g} dB at {math.pi:.3g} rad/s"], gms
# gain crossover at w = 2, PM = 90 - 2 * 0.5 rad = 90 - 57.3 deg
assert pms == [f"PM = {90 - math.degrees(1.0):.3g}° at 2 rad/s"], pms
PY

# --- Nyquist and Nichols of 1/(s+1)^3 (a phase crossover at sqrt(3), GM 8 = 18.1 dB)
run nyquist_svg "$locus" nyquist "1/(s+1)^3" --plot "$tmp/nyquist.svg" --csv "$tmp/nyquist.csv" &&
  check_svg "$tmp/nyquist.svg" "Real part of L(jω)" "Imaginary part of L(jω)"
run nyquist_png "$locus" nyquist "1/(s+1)^3" --plot "$tmp/nyquist.png" && check_png "$tmp/nyquist.png" 800 600
"$py" - "$tmp/nyquist.csv" <<'PY' || { echo "FAIL: nyquist csv"; fail=$((fail + 1)); }
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert list(rows[0].keys()) == ["omega_rad_s", "real", "imag"], rows[0].keys()
assert len(rows) > 100
for r in rows:
    w = float(r["omega_rad_s"]); l = 1 / complex(1, w) ** 3
    assert abs(float(r["real"]) - l.real) <= 1e-13 and abs(float(r["imag"]) - l.imag) <= 1e-13, r
PY
run nichols_svg "$locus" nichols "1/(s+1)^3" --plot "$tmp/nichols.svg" --json &&
  check_svg "$tmp/nichols.svg" "Open-loop phase (deg)" "Open-loop magnitude (dB)"
"$py" - "$tmp/nichols_svg.out" <<'PY' || { echo "FAIL: nichols json"; fail=$((fail + 1)); }
import json, math, sys
d = json.load(open(sys.argv[1]))
assert d["delay_model"] == "exact"
for p in d["points"]:
    w = p["omega_rad_s"]
    assert abs(p["magnitude_db"] + 60 * math.log10(math.hypot(1, w))) < 1e-10, p
    assert abs(p["phase_deg"] + 3 * math.degrees(math.atan(w))) < 1e-10, p
PY
run nichols_png "$locus" nichols "1/(s+1)^3" --plot "$tmp/nichols.png" && check_png "$tmp/nichols.png" 800 600
grep -q "GM 8\|18.06" "$tmp/nyquist_svg.out" || grep -q "phase crossover" "$tmp/nyquist_svg.out" ||
  { echo "FAIL: nyquist summary: $(cat "$tmp/nyquist_svg.out")"; fail=$((fail + 1)); }

# --- Root locus of 1/(s(s+1)(s+2)): three branches, one path each; j omega crossing at K = 6
run rlocus_svg "$locus" rlocus "1/(s*(s+1)*(s+2))" --at-gain 2 --zeta 0.2,0.5,0.7 --wn 1,2 \
  --plot "$tmp/rlocus.svg" &&
  check_svg "$tmp/rlocus.svg" "Real axis σ (1/s)" "Imaginary axis jω (rad/s)" "K = 6" \
    "ζ = 0.5" "Closed-loop poles, K = 2" "Open-loop poles" "Breakaway points"
"$py" - "$tmp/rlocus.svg" <<'PY' || { echo "FAIL: rlocus branches"; fail=$((fail + 1)); }
import sys, xml.etree.ElementTree as ET
SVG = "{http://www.w3.org/2000/svg}"
groups = {}
for g in ET.parse(sys.argv[1]).getroot().iter(SVG + "g"):
    if (g.get("id") or "").startswith("gnuplot_plot_"):
        t = g.find(SVG + "title")
        groups[t.text if t is not None else ""] = [p for p in g.iter(SVG + "path") if p.get("d")]
# the branches are the untitled plot groups (no key entries, as MATLAB's and python-control's)
branches = {k: v for k, v in groups.items() if k.startswith("gnuplot_plot_")}
assert len(branches) == 3, sorted(groups)
# one path per branch (the key sample is its own path, so at most 2 with the key entry)
for k, v in branches.items():
    assert 1 <= len(v) <= 2, (k, len(v))
PY
run rlocus_png "$locus" rlocus "1/(s*(s+1)*(s+2))" --plot "$tmp/rlocus.png" && check_png "$tmp/rlocus.png" 800 600

# --- No plot file left behind when the command fails
nofile() {  # nofile NAME FILE COMMAND...: must exit 2 and leave no FILE (nor a temporary)
  "${@:3}" > "$tmp/$1.out" 2> "$tmp/$1.err"; rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL: $1: exit $rc, expected 2: $(cat "$tmp/$1.err")"; fail=$((fail + 1)); fi
  if [ -e "$2" ]; then echo "FAIL: $1: $2 was left behind"; fail=$((fail + 1)); fi
  if ls -a "$(dirname "$2")" 2> /dev/null | grep -q "locus-staged\|\.tmp"; then
    echo "FAIL: $1: a temporary file was left behind: $(ls -a "$(dirname "$2")")"; fail=$((fail + 1))
  fi
}
mkdir -p "$tmp/fail"
nofile bad_model "$tmp/fail/a.svg" "$locus" bode "1/(s+" --plot "$tmp/fail/a.svg"
nofile bad_ext "$tmp/fail/a.pdf" "$locus" margins "1/s" --plot "$tmp/fail/a.pdf"
nofile bad_dir "$tmp/nodir/a.svg" "$locus" margins "1/s" --plot "$tmp/nodir/a.svg"
nofile bad_range "$tmp/fail/b.svg" "$locus" nyquist "1/s" --range 10:1 --plot "$tmp/fail/b.svg"
nofile bad_zeta "$tmp/fail/c.svg" "$locus" rlocus "1/(s*(s+1))" --zeta 0.5,1.5 --plot "$tmp/fail/c.svg"
# the exact-delay locus with a window through a pole: refused, nothing drawn
nofile delay_locus "$tmp/fail/d.svg" "$locus" rlocus "exp(-0.1*s)/(s*(s+1))" --window -1:1,-2:2 --plot "$tmp/fail/d.svg"
# the plot would succeed but the CSV cannot be written: neither file is made
nofile csv_fails "$tmp/fail/e.svg" "$locus" bode "1/(s+1)" --csv "$tmp/nodir/e.csv" --plot "$tmp/fail/e.svg"
# an existing plot file is kept as it was when the command fails
echo keep > "$tmp/fail/keep.svg"
"$locus" bode "1/(s+" --plot "$tmp/fail/keep.svg" > /dev/null 2>&1
[ "$(cat "$tmp/fail/keep.svg")" = keep ] || { echo "FAIL: an existing plot was replaced"; fail=$((fail + 1)); }

if [ $fail -ne 0 ]; then echo "$fail failure(s)"; exit 1; fi
echo "plot_commands: all passed"
