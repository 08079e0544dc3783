#!/usr/bin/env bash
# --csv FILE on poles, pade, scenarios, margins, bode, nyquist, nichols and rlocus: the header
# carries the units, the rows hold closed-form values, --json still works beside it, and a CSV
# that cannot be written is exit 2 with no file.
set -u
locus="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
py=/usr/bin/python3
[ -x "$py" ] || py=python3
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

ok() {  # ok NAME COMMAND...
  if ! "${@:2}" > "$tmp/$1.out" 2> "$tmp/$1.err"; then
    echo "FAIL: $1: $(cat "$tmp/$1.err")"; fail=$((fail + 1))
  fi
}
ok poles "$locus" poles "2/((s+1)*(s^2+2*s+5))" --csv "$tmp/poles.csv"
ok pade "$locus" pade 0.5 1 --csv "$tmp/pade.csv"
ok scenarios "$locus" scenarios --csv "$tmp/scenarios.csv"
ok margins "$locus" margins "2/(s*(s+1)*(s+2))" --csv "$tmp/margins.csv"
ok bode "$locus" bode "1/(s+1)" --csv "$tmp/bode.csv"
ok nyquist "$locus" nyquist "1/(s+1)" --csv "$tmp/nyquist.csv"
ok nichols "$locus" nichols "1/(s+1)" --csv "$tmp/nichols.csv"
ok rlocus "$locus" rlocus "1/(s*(s+2))" --csv "$tmp/rlocus.csv"
ok poles_json "$locus" poles "1/(s+1)" --json --csv "$tmp/poles2.csv"
"$py" - "$tmp" <<'PY' || { echo "FAIL: csv contents"; fail=$((fail + 1)); }
import csv, json, math, sys
d = sys.argv[1]
def rows(name, header):
    r = list(csv.DictReader(open(f"{d}/{name}.csv")))
    assert r and list(r[0].keys()) == header, (name, r[0].keys() if r else r)
    return r
p = rows("poles", ["kind", "re_1_s", "im_rad_s", "wn_rad_s", "zeta", "multiplicity"])
poles = sorted((float(x["re_1_s"]), float(x["im_rad_s"])) for x in p if x["kind"] == "pole")
want = [(-1, -2), (-1, 0), (-1, 2)]
assert len(poles) == 3 and all(min(abs(complex(*x) - complex(*y)) for x in poles) < 1e-12 for y in want), poles
pair = [x for x in p if float(x["im_rad_s"]) > 0][0]
assert abs(float(pair["wn_rad_s"]) - math.sqrt(5)) < 1e-12 and abs(float(pair["zeta"]) - 1 / math.sqrt(5)) < 1e-12
# [1/1] Pade of exp(-0.5 s): (1 - 0.25 s)/(1 + 0.25 s), pole -4, zero +4
q = rows("pade", ["part", "power_of_s", "coefficient", "re_rad_s", "im_rad_s"])
coef = {(x["part"], x["power_of_s"]): float(x["coefficient"]) for x in q if x["part"] in ("num", "den")}
assert coef == {("num", "1"): -0.25, ("num", "0"): 1.0, ("den", "1"): 0.25, ("den", "0"): 1.0}, coef
assert [float(x["re_rad_s"]) for x in q if x["part"] == "pole"] == [-4.0]
assert [float(x["re_rad_s"]) for x in q if x["part"] == "zero"] == [4.0]
s = rows("scenarios", ["scenario", "parameter", "default", "description"])
assert len(s) > 10 and any(x["scenario"] == "hess-row6" for x in s)
# 2/(s(s+1)(s+2)): phase crossover at sqrt 2 with GM 3
m = rows("margins", ["kind", "omega_rad_s", "phase_deg", "phase_margin_deg", "delay_margin_s", "magnitude", "gain_margin", "gain_margin_db"])
ph = [x for x in m if x["kind"] == "phase"]
assert len(ph) == 1 and abs(float(ph[0]["omega_rad_s"]) - math.sqrt(2)) < 1e-11 and abs(float(ph[0]["gain_margin"]) - 3) < 1e-11, ph
gc = [x for x in m if x["kind"] == "gain"]
assert len(gc) == 1 and gc[0]["gain_margin"] == "", gc
rows("bode", ["omega_rad_s", "magnitude_db", "phase_deg"])
rows("nyquist", ["omega_rad_s", "real", "imag"])
rows("nichols", ["omega_rad_s", "phase_deg", "magnitude_db"])
r = rows("rlocus", ["branch", "gain", "re", "im"])
assert {x["branch"] for x in r} == {"0", "1"}
assert json.load(open(f"{d}/poles_json.out"))["poles"] == [{"re": -1.0, "im": 0.0}]
rows("poles2", ["kind", "re_1_s", "im_rad_s", "wn_rad_s", "zeta", "multiplicity"])
PY
for cmd in "poles 1/(s+1)" "pade 0.5 2" "scenarios" "margins 1/s" "bode 1/s" "nyquist 1/s" "nichols 1/s" "rlocus 1/(s*(s+1))"; do
  $locus $cmd --csv "$tmp/nodir/x.csv" > /dev/null 2> "$tmp/e.err"; rc=$?
  if [ $rc -ne 2 ] || ! grep -q "nodir/x.csv" "$tmp/e.err"; then
    echo "FAIL: $cmd --csv into a missing folder: exit $rc: $(cat "$tmp/e.err")"; fail=$((fail + 1))
  fi
done
[ ! -e "$tmp/nodir" ] || { echo "FAIL: a missing folder was created"; fail=$((fail + 1)); }
if [ $fail -ne 0 ]; then echo "$fail failure(s)"; exit 1; fi
echo "csv_outputs: all passed"
