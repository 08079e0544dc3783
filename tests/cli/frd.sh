#!/usr/bin/env bash
# Frequency-response data as a MODEL (`locus bode|nyquist|nichols|margins FILE.csv`,
# lib/frequency/include/locus/frequency/frd.hpp) against closed forms, `locus measure --csv`
# output read with --column, a scenario's [model] frd, and inline state spaces above 40 states
# answered through their response function (a 60-lag chain, closed form prod a_i/(s + a_i)).
# Usage: frd.sh path/to/locus
set -u
locus="$1"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# L = 2 e^(-0.1 s) / (s (s + 1)) at 40 points per decade, 0.01 .. 100 rad/s, in the three forms;
# exact: w_c^2 = (sqrt(17) - 1)/2, PM = 90 - atan(w_c) - 0.1 w_c (deg); the phase crossover
# solves atan(w) + 0.1 w = pi/2, GM = w sqrt(1 + w^2)/2.
"$py" - "$tmp" <<'EOF'
import cmath, math, sys
d = sys.argv[1]
w = [0.01 * 10 ** (i / 40) for i in range(161)]
L = [2 * cmath.exp(-0.1j * x) / (1j * x * (1j * x + 1)) for x in w]
with open(d + "/db.csv", "w") as f:
    f.write("omega_rad_s,magnitude_db,phase_deg\n")
    for x in w:
        f.write("%.17g,%.17g,%.17g\n" % (x, 20 * math.log10(2 / (x * math.sqrt(1 + x * x))),
                                          -90 - math.degrees(math.atan(x)) - math.degrees(0.1 * x)))
with open(d + "/lin.csv", "w") as f:  # phases wrapped into (-180, 180]: unwrapped on reading
    f.write("omega_rad_s,magnitude,phase_deg\n")
    for x, l in zip(w, L):
        f.write("%.17g,%.17g,%.17g\n" % (x, abs(l), math.degrees(cmath.phase(l))))
with open(d + "/ri.csv", "w") as f:
    f.write("# L = 2 exp(-0.1 s)/(s (s + 1))\nomega_rad_s,re,im\n")
    for x, l in zip(w, L):
        f.write("%.17g,%.17g,%.17g\n" % (x, l.real, l.imag))
wc = math.sqrt((math.sqrt(17) - 1) / 2)
lo, hi = 0.1, 10.0
for _ in range(200):
    mid = (lo + hi) / 2
    lo, hi = (mid, hi) if math.atan(mid) + 0.1 * mid < math.pi / 2 else (lo, mid)
wp = (lo + hi) / 2
open(d + "/exact.txt", "w").write("%.17g %.17g %.17g %.17g\n" % (
    wc, 90 - math.degrees(math.atan(wc)) - math.degrees(0.1 * wc), wp,
    20 * math.log10(wp * math.sqrt(1 + wp * wp) / 2)))
EOF
read -r wc pm wp gm_db <"$tmp/exact.txt"

# Interpolation error (frd.hpp: (h^2/8) max|f''|/|f'| in ln w, h = ln(10)/40): about 1e-4
# relative in w and 1e-3 deg / dB here; the tolerances are that bound rounded up.
for form in db lin ri; do
  if ! "$locus" margins "$tmp/$form.csv" --open-loop-rhp-poles 0 --json >"$tmp/out" 2>"$tmp/err"; then
    fail "margins $form.csv: exit $? ($(cat "$tmp/err"))"
    continue
  fi
  check "$form method" "j['method'] == 'interpolated FRD' and j['delay_model'] == 'data'"
  check "$form wc" "len(j['gain_crossovers']) == 1 and abs(j['gain_crossovers'][0]['omega_rad_s'] / $wc - 1) < 3e-4"
  check "$form pm" "abs(j['phase_margin_deg'] - $pm) < 5e-3"
  check "$form wp" "abs(j['phase_crossovers'][0]['omega_rad_s'] / $wp - 1) < 3e-4"
  check "$form gm" "abs(j['gain_margin_db'] - $gm_db) < 5e-3"
  check "$form verdict" "j['closed_loop'] == 'stable' and j['closed_loop_stable'] is True and j['stability']['nyquist']['clockwise_encirclements'] == 0"
  check "$form data" "j['data']['points'] == 161 and j['data']['open_loop_rhp_poles'] == 0"
  check "$form peaks" "j['sensitivity_peak']['ms'] > 1 and abs(j['stability_margin']['value'] * j['sensitivity_peak']['ms'] - 1) < 1e-15 and j['bandwidth_rad_s'] is None"
done

# The same loop as a model: the data's margins agree to the interpolation error.
"$locus" margins '2*exp(-0.1*s)/(s*(s+1))' --json >"$tmp/model.json" || fail "margins model"
"$locus" margins "$tmp/db.csv" --open-loop-rhp-poles 0 --json >"$tmp/out" || fail "margins db"
check "vs model" "(lambda m: abs(j['phase_margin_deg'] - m['phase_margin_deg']) < 5e-3 and abs(j['gain_margin_db'] - m['gain_margin_db']) < 5e-3 and abs(j['delay_margin_s'] / m['delay_margin_s'] - 1) < 5e-4 and abs(j['sensitivity_peak']['ms'] / m['sensitivity_peak']['ms'] - 1) < 1e-3 and abs(j['disk_margin']['alpha'] / m['disk_margin']['alpha'] - 1) < 1e-3)(json.load(open('$tmp/model.json')))"

# Without P the verdict is undecided, and says why; the text table says the method.
"$locus" margins "$tmp/db.csv" --json >"$tmp/out" || fail "margins without P"
check "undecided" "j['closed_loop'] == 'undecided' and 'open-loop-rhp-poles' in j['closed_loop_reason'] and j['closed_loop_stable'] is None"
# Data that end above 0 dB: undecided whatever P.
head -n 82 "$tmp/db.csv" >"$tmp/short.csv"  # 0.01 .. 1 rad/s, |L(j1)| = sqrt(2)
"$locus" margins "$tmp/short.csv" --open-loop-rhp-poles 0 --json >"$tmp/out" || fail "margins short"
check "short undecided" "j['closed_loop'] == 'undecided' and '|L| >= 1' in j['closed_loop_reason']"
"$locus" margins "$tmp/db.csv" --open-loop-rhp-poles 0 >"$tmp/table" || fail "margins table"
grep -q "interpolated FRD" "$tmp/table" || fail "table names no method: $(head -5 "$tmp/table")"
grep -q "closed loop, unity negative feedback: STABLE" "$tmp/table" || fail "table verdict"

# bode / nyquist / nichols: the given points only; --range keeps those inside it.
"$locus" bode "$tmp/db.csv" >"$tmp/bode.csv" || fail "bode"
[[ $(wc -l <"$tmp/bode.csv") -eq 162 ]] || fail "bode rows: $(wc -l <"$tmp/bode.csv")"
cmp -s <(tail -n +2 "$tmp/bode.csv" | cut -d, -f1) <(tail -n +2 "$tmp/db.csv" | cut -d, -f1) ||
  fail "bode frequencies are not the given ones"
"$locus" bode "$tmp/ri.csv" --range 0.099:10.1 --json >"$tmp/out" || fail "bode --range"
check "bode range" "len(j['omega_rad_s']) == 81 and abs(j['omega_rad_s'][0] - 0.1) < 1e-15 and abs(j['phase_deg'][-1] - (-90 - math.degrees(math.atan(10)) - math.degrees(1))) < 1e-9"
"$locus" bode "$tmp/db.csv" --closed-loop --json >"$tmp/out" || fail "bode --closed-loop"
check "bode T" "j['response'] == 'T = L/(1 + L)' and abs(j['magnitude_db'][0] - 20 * math.log10(abs(1 / (1 + 1 / complex(0, -200))))) < 1e-3"
"$locus" nyquist "$tmp/lin.csv" --json >"$tmp/out" || fail "nyquist"
check "nyquist" "len(j['points']) == 161 and j['method'].startswith('frequency-response data')"
"$locus" nichols "$tmp/db.csv" --csv "$tmp/n.csv" >"$tmp/table" || fail "nichols"
[[ $(wc -l <"$tmp/n.csv") -eq 162 ]] || fail "nichols rows"
grep -q "161 of the 161 given points" "$tmp/table" || fail "nichols summary: $(head -3 "$tmp/table")"

# A scenario [model] frd, the path relative to the scenario's folder, P stated there.
mkdir -p "$tmp/sc"
cp "$tmp/db.csv" "$tmp/sc/loop.csv"
printf '[model]\nfrd = "loop.csv"\nopen_loop_rhp_poles = 0\n' >"$tmp/sc/frd.toml"
(cd / && "$locus" margins "$tmp/sc/frd.toml" --json) >"$tmp/out" || fail "scenario frd"
check "scenario" "j['closed_loop'] == 'stable' and abs(j['phase_margin_deg'] - $pm) < 5e-3"

# `locus measure --csv` output, a column chosen by name (the model columns: exact there).
if "$locus" measure hess-row2 -p P1=0 -p K=0.5 --time 60 --warmup 20 --csv "$tmp/m.csv" \
  >/dev/null 2>"$tmp/err"; then
  "$locus" margins "$tmp/m.csv" --column open_loop_model --json >"$tmp/out" ||
    fail "margins of measure --csv"
  check "measure column" "j['method'] == 'interpolated FRD' and j['data']['name'].endswith('column open_loop_model') and j['data']['points'] == 10"
  "$locus" bode "$tmp/m.csv" --column pilot_measured >"$tmp/pb.csv" || fail "bode of measure --csv"
  [[ $(wc -l <"$tmp/pb.csv") -eq 11 ]] || fail "bode of measure rows: $(wc -l <"$tmp/pb.csv")"
  "$locus" margins "$tmp/m.csv" >/dev/null 2>"$tmp/err" && fail "measure csv without --column accepted"
  grep -q "open_loop_measured, open_loop_model, pilot_measured, pilot_model" "$tmp/err" ||
    fail "no column list: $(cat "$tmp/err")"
else
  fail "measure: $(cat "$tmp/err")"
fi

# A failing command writes nothing.
"$locus" nichols "$tmp/m.csv" --column nope --csv "$tmp/none.csv" >/dev/null 2>&1
[[ $? -eq 2 && ! -e "$tmp/none.csv" ]] || fail "bad --column wrote a file or did not exit 2"

# Inline state space of 60 states (lags a_i = 0.5 + 0.05 i, y = 1.5 x_60): the response path.
"$py" - "$tmp" <<'EOF'
import cmath, math, sys
d = sys.argv[1]
n, k = 60, 1.5
a = [0.5 + 0.05 * (i + 1) for i in range(n)]
rows = []
for i in range(n):
    rows.append("[" + ", ".join(repr(-a[i] if j == i else (a[i] if j == i - 1 else 0.0))
                                for j in range(n)) + "]")
b = ", ".join(repr(a[0] if i == 0 else 0.0) for i in range(n))
c = ", ".join(repr(k if i == n - 1 else 0.0) for i in range(n))
open(d + "/chain60.toml", "w").write(
    "[model]\nstate_space = { a = [" + ",\n ".join(rows) + "], b = [" + b + "], c = [" + c + "] }\n")
G = lambda w: k * math.prod(x / complex(x, w) for x in a)
lo, hi = 1e-3, 10.0
for _ in range(200):
    mid = math.sqrt(lo * hi)
    lo, hi = (mid, hi) if abs(G(mid)) > 1 else (lo, mid)
wc = math.sqrt(lo * hi)
pm = 180 - math.degrees(sum(math.atan(wc / x) for x in a))
open(d + "/chain.txt", "w").write("%.17g %.17g\n" % (wc, pm))
EOF
read -r cwc cpm <"$tmp/chain.txt"
if "$locus" margins "$tmp/chain60.toml" --json >"$tmp/out" 2>"$tmp/err"; then
  check "chain wc" "abs(j['gain_crossovers'][0]['omega_rad_s'] / $cwc - 1) < 1e-10"
  check "chain pm" "abs(j['gain_crossovers'][0]['phase_margin_deg'] - $cpm) < 1e-8"
  check "chain path" "any('response-based' in n for n in j['notes'])"
else
  fail "margins chain60: $(cat "$tmp/err")"
fi
"$locus" margins "$tmp/chain60.toml" >"$tmp/table" || fail "margins chain60 table"
grep -q "answered through its response function" "$tmp/table" || fail "chain table names no path"
"$locus" nyquist "$tmp/chain60.toml" >"$tmp/table" || fail "nyquist chain60"
grep -q "answered through its response function" "$tmp/table" || fail "nyquist chain names no path"
"$locus" nichols "$tmp/chain60.toml" --json >"$tmp/out" || fail "nichols chain60"
check "nichols chain" "j['method'].startswith('response function')"

finish "frd"
