#!/usr/bin/env bash
# `locus pade T N [--num-order M] [--phase-error-deg DEG] [--json]`: JSON shape and values
# against exact rationals and the 50-digit mpmath data (tests/data/pade_*.csv), the human output,
# T = 0, and exit 2 with the argument named (nothing on stdout) for every bad input.
# Usage: pade.sh path/to/locus
set -u
locus="$1"
data="${LOCUS_TEST_DATA_DIR:?LOCUS_TEST_DATA_DIR must name tests/data}"
# Only the standard library is needed; /usr/bin/python3 starts faster than a pyenv shim.
python=python3
[[ -x /usr/bin/python3 ]] && python=/usr/bin/python3
source "$(dirname "$0")/lib.sh"

# json_check ARGS... -- PYTHON: runs `locus pade --json ARGS`, then PYTHON with d = the JSON.
json_check() {
  local args=()
  while [[ "$1" != "--" ]]; do
    args+=("$1")
    shift
  done
  shift
  "$locus" pade --json "${args[@]}" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [[ $rc -ne 0 ]]; then
    fail "pade ${args[*]} --json: exit $rc: $(cat "$tmp/err")"
    return
  fi
  if ! "$python" -c '
import csv, json, math, sys
d = json.load(open(sys.argv[1]))
data = sys.argv[2]
for key in ("delay_s", "order", "num", "den", "poles", "band_rad_s"):
    assert key in d, "missing key " + key
for z in d["poles"] + d["zeros"]:
    assert set(z) == {"re", "im"}, z
def close(a, b, rel):
    assert abs(a - b) <= rel * abs(b), (a, b)
def reference_roots(m, n, kind):
    rows = csv.DictReader(open(data + "/pade_poles.csv"))
    return [complex(float(r["re"]), float(r["im"])) for r in rows
            if int(r["num_order"]) == m and int(r["den_order"]) == n and r["kind"] == kind]
def reference_band(m, n, deg):
    for r in csv.DictReader(open(data + "/pade_band.csv")):
        if (int(r["num_order"]), int(r["den_order"]), float(r["phase_error_deg"])) == (m, n, deg):
            return float(r["band_x"])
    raise KeyError((m, n, deg))
def same_roots(got, ref, scale, rel):
    got = [complex(z["re"], z["im"]) * scale for z in got]
    assert len(got) == len(ref), (len(got), len(ref))
    for z in ref:
        best = min(got, key=lambda w: abs(w - z))
        assert abs(best - z) <= rel * abs(z), (best, z)
        got.remove(best)
'"$1" "$tmp/out" "$data"; then
    fail "pade ${args[*]} --json: check failed: $(cat "$tmp/out")"
  fi
}

# [2/2] of exp(-0.5 s): x = s/2, N/D = (12 - 6x + x^2)/(12 + 6x + x^2), poles (-3 +- j sqrt 3)/T.
json_check 0.5 2 -- '
assert d["delay_s"] == 0.5 and d["order"] == 2 and d["num_order"] == 2
for got, want in zip(d["den"], [1 / 48, 0.25, 1.0]):
    close(got, want, 4e-16)
for got, want in zip(d["num"], [1 / 48, -0.25, 1.0]):
    close(got, want, 4e-16)
assert len(d["den"]) == 3 and len(d["num"]) == 3
same_roots(d["poles"], [complex(-6, 2 * math.sqrt(3)), complex(-6, -2 * math.sqrt(3))], 1, 1e-15)
same_roots(d["zeros"], [complex(6, 2 * math.sqrt(3)), complex(6, -2 * math.sqrt(3))], 1, 1e-15)
close(d["band_rad_s"] * 0.5, reference_band(2, 2, 1.0), 1e-12)
assert d["phase_error_deg"] == 1.0
'

# Order 30 in s with T = 0.2: poles * T against the 50-digit values in x.
json_check 0.2 30 -- '
assert len(d["den"]) == 31 and d["den"][-1] == 1.0
same_roots(d["poles"], reference_roots(30, 30, "pole"), 0.2, 1e-10)
close(d["band_rad_s"] * 0.2, reference_band(30, 30, 1.0), 1e-12)
'

# [28/30] with T = 1 and a 1 degree bound: poles and zeros against mpmath.
json_check 1 30 --num-order 28 -- '
assert d["num_order"] == 28 and len(d["num"]) == 29 and len(d["den"]) == 31
same_roots(d["poles"], reference_roots(28, 30, "pole"), 1, 1e-10)
same_roots(d["zeros"], reference_roots(28, 30, "zero"), 1, 1e-10)
close(d["band_rad_s"], reference_band(28, 30, 1.0), 1e-12)
'

# A different phase bound: [1/1] at 5 degrees.
json_check 2 1 --phase-error-deg 5 -- '
close(d["band_rad_s"] * 2, reference_band(1, 1, 5.0), 1e-12)
assert d["phase_error_deg"] == 5.0
'

# T = 0: exactly 1, band unbounded (null in JSON).
json_check 0 4 -- '
assert d["num"] == [1.0] and d["den"] == [1.0] and d["poles"] == [] and d["zeros"] == []
assert d["band_rad_s"] is None
'

# Human output: says DESCENDING, lists poles, zeros and the band.
if "$locus" pade 0.5 3 >"$tmp/text" 2>"$tmp/err"; then
  for want in "DESCENDING" "num  \[-0.0010416666666666667, 0.025, -0.25, 1\]" \
    "den  \[0.0010416666666666667, 0.025, 0.25, 1\]" "^poles (3)" "^zeros (3)" \
    "accurate band: omega <= 6.152001538" "-9.28874141850434"; do
    grep -q -- "$want" "$tmp/text" || fail "pade 0.5 3: output lacks '$want': $(cat "$tmp/text")"
  done
else
  fail "pade 0.5 3: exit $?: $(cat "$tmp/err")"
fi
"$locus" pade 0 3 >"$tmp/text" 2>&1 || fail "pade 0 3: exit $?"
grep -q "exactly" "$tmp/text" || fail "pade 0 3: does not say the result is exact"
"$locus" --help | grep -q "pade" || fail "locus --help does not list pade"

# bad NAME ARGS...: exit 2, stderr names NAME, stdout empty.
bad() {
  local name="$1"
  shift
  "$locus" pade "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [[ $rc -ne 2 ]]; then
    fail "pade $*: exit $rc, expected 2"
  elif ! grep -q -- "$name" "$tmp/err"; then
    fail "pade $*: stderr does not name '$name': $(cat "$tmp/err")"
  elif [[ -s "$tmp/out" ]]; then
    fail "pade $*: wrote to stdout on error: $(cat "$tmp/out")"
  fi
}
bad "T ('-0.5')" -- -0.5 3
bad "T ('abc')" abc 3
bad "T ('nan')" nan 3
bad "T ('inf')" inf 3
bad "error: T: " "" 3
bad "T ('1e-7')" 1e-7 40   # coefficients below the double range
bad "N ('0')" 0.5 0
bad "N ('41')" 0.5 41
bad "N ('3.5')" 0.5 3.5
bad "N ('x')" 0.5 x
bad "--num-order ('-1')" 0.5 3 --num-order -1
bad "--num-order ('41')" 0.5 3 --num-order 41
bad "--phase-error-deg" 0.5 3 --phase-error-deg 100
bad "--phase-error-deg" 0.5 3 --phase-error-deg nan
bad "N" 0.5

finish pade
