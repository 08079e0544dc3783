#!/usr/bin/env bash
# `locus rlocus MODEL`: the special points of closed-form loops in JSON, the CSV of the traced
# points, delay loops with and without --pade, the 0-degree locus, a gain range over twelve
# decades, --at-point, a built-in scenario's gain variable, and every bad option exiting 2 with
# the option named and nothing on stdout.
# Usage: rlocus.sh path/to/locus
set -u
locus="$1"
source "$(dirname "$0")/lib.sh"

# run NAME PYTHON-CHECK ARGS...: runs `locus rlocus ARGS --json`, then the check on the JSON (d).
run() {
  local name="$1" check="$2"
  shift 2
  if ! "$locus" rlocus --json "$@" >"$tmp/out.json" 2>"$tmp/err"; then
    fail "$name: exit $?: $(cat "$tmp/err")"
    return
  fi
  if ! python3 - "$tmp/out.json" <<PY
import cmath, json, math, sys
d = json.load(open(sys.argv[1]))
def near(a, b, tol): assert abs(a - b) <= tol, (a, b, tol)
$check
PY
  then
    fail "$name: check failed"
  fi
}

third='1/(s*(s+1)*(s+2))'

run "third-order special points" '
for key in ["poles", "zeros", "asymptotes", "breakaway", "departure", "arrival", "jw_crossings",
            "branches", "at_gain"]:
    assert key in d, key
assert set(d["asymptotes"]) == {"centroid", "angles_deg"}
near(d["asymptotes"]["centroid"], -1.0, 1e-15)
assert [round(a, 9) for a in d["asymptotes"]["angles_deg"]] == [-60.0, 60.0, 180.0]
(b,) = d["breakaway"]
near(b["s"]["re"], -1 + 1 / math.sqrt(3), 2e-16)
assert b["s"]["im"] == 0 and b["multiplicity"] == 2
near(b["gain"], 2 / (3 * math.sqrt(3)), 2e-16)
(c,) = d["jw_crossings"]
near(c["omega_rad_s"], math.sqrt(2), 4e-16)
near(c["gain"], 6.0, 6e-15)
assert len(d["branches"]) == 3
for br in d["branches"]:
    assert br[0]["gain"] == 0.0 and set(br[0]) == {"gain", "re", "im"}
    assert all(p["gain"] <= q["gain"] for p, q in zip(br, br[1:]))
assert d["at_gain"]["gain"] == 1.0 and len(d["at_gain"]["poles"]) == 3
assert d["diagnostics"]["traced"] and d["diagnostics"]["jumps_detected"] == 0
assert d["gain_name"] == "K" and d["nominal_gain"] == 1.0
' "$third"

# Straight real-axis stretches by their ends (--all-points keeps the tracer's every step), and
# the gain marks at K = 10^n: at K = 1 they are the closed-loop poles of --at-gain 1.
if "$locus" rlocus "$third" --json >"$tmp/default.json" 2>"$tmp/err" &&
  "$locus" rlocus "$third" --json --all-points >"$tmp/all.json" 2>>"$tmp/err"; then
  python3 - "$tmp/default.json" "$tmp/all.json" <<'PY' || fail "--all-points / gain_marks check failed"
import json, sys
d = json.load(open(sys.argv[1]))
a = json.load(open(sys.argv[2]))
real = [br for br in d["branches"] if br[0]["re"] == -2.0 and br[0]["im"] == 0.0]
assert len(real) == 1 and len(real[0]) == 2, real
full = [br for br in a["branches"] if br[0]["re"] == -2.0][0]
assert len(full) > 2 and all(p["im"] == 0.0 for p in full), full
dropped = d["diagnostics"]["collinear_dropped"]
assert dropped > 0 and a["diagnostics"]["collinear_dropped"] == 0
assert d["diagnostics"]["points"] + dropped == a["diagnostics"]["points"]
assert d["diagnostics"]["certified"] == d["diagnostics"]["checkpoints"]
marks = [m for br in d["gain_marks"] for m in br if m["gain"] == 1.0]
assert len(d["gain_marks"]) == 3 and len(marks) == 3, d["gain_marks"]
poles = d["at_gain"]["poles"]
for m in marks:
    assert min(abs(complex(m["re"], m["im"]) - complex(p["re"], p["im"])) for p in poles) < 1e-9, m
PY
else
  fail "--all-points run: exit $?: $(cat "$tmp/err")"
fi

# CSV: one row per traced point, the same points as the JSON.
if "$locus" rlocus "$third" --json --csv "$tmp/points.csv" >"$tmp/out.json" 2>"$tmp/err"; then
  python3 - "$tmp/out.json" "$tmp/points.csv" <<'PY' || fail "csv does not match the JSON"
import csv, json, sys
d = json.load(open(sys.argv[1]))
rows = list(csv.reader(open(sys.argv[2])))
assert rows[0] == ["branch", "gain", "re", "im"], rows[0]
want = [(str(b), p["gain"], p["re"], p["im"]) for b, br in enumerate(d["branches"]) for p in br]
assert len(rows) - 1 == len(want), (len(rows), len(want))
for r, w in zip(rows[1:], want):
    assert r[0] == w[0] and float(r[1]) == w[1] and float(r[2]) == w[2] and float(r[3]) == w[3], (r, w)
PY
else
  fail "csv run: exit $?: $(cat "$tmp/err")"
fi

run "1/(s+1)^6 crosses at tan 30 deg" '
(c,) = d["jw_crossings"]
near(c["omega_rad_s"], math.tan(math.pi / 6), 1e-15)
near(c["gain"], 64 / 27, 4e-15)
assert sorted(round(x["angle_deg"], 9) for x in d["departure"]) == [-150, -90, -30, 30, 90, 150]
' "1/(s+1)^6"

run "exact delay: the branches in the default window" '
dg = d["diagnostics"]
assert dg["traced"] and dg["complete"] and d["delay_model"] == "exact" and d["pade_order"] is None
assert dg["checkpoints"] > 0 and dg["certified"] == dg["checkpoints"], dg
w = d["window"]
assert w["automatic"] and w["re_min"] < -2 < 0 < w["re_max"] and w["im_max"] > math.pi, w
# the crossings inside the window: w = (pi/2 + 2 pi l)/0.5 with K = w
assert d["jw_crossings"], d["jw_crossings"]
for l, c in enumerate(d["jw_crossings"]):
    x = (math.pi / 2 + 2 * math.pi * l) / 0.5
    near(c["omega_rad_s"], x, 4e-15 * x)
    near(c["gain"], x, 4e-15 * x)
    assert x <= w["im_max"]
(b,) = d["breakaway"]
near(b["s"]["re"], -2.0, 1e-15)
near(b["gain"], 2 * math.exp(-1), 1e-15)
# every branch point is a root of s + K exp(-0.5 s) and inside the window
for br in d["branches"]:
    for p in br:
        s = complex(p["re"], p["im"])
        assert abs(s + p["gain"] * cmath.exp(-0.5 * s)) <= 1e-9 * (abs(s) + abs(p["gain"] * cmath.exp(-0.5 * s))), p
        assert w["re_min"] - 1e-12 <= s.real <= w["re_max"] + 1e-12 and w["im_min"] - 1e-12 <= s.imag <= w["im_max"] + 1e-12
ends = [e for e in d["branch_ends"] if e["kind"] == "boundary"]
assert ends and all(e["boundary"]["edge"] in ("bottom", "right", "top", "left") for e in ends)
assert len(d["branch_starts"]) == len(d["branches"])
assert d["at_gain"]["certified"] and len(d["at_gain"]["poles"]) >= 1
' "exp(-0.5*s)/s"

run "pade trace converges to the exact crossing" '
assert d["diagnostics"]["traced"] and d["pade_order"] == 6 and len(d["branches"]) == 7
c, e = d["jw_crossings"][0], d["exact_delay_jw_crossings"][0]
near(e["omega_rad_s"], math.pi, 1e-14)
near(c["omega_rad_s"], math.pi, 1e-9)
near(c["gain"], math.pi, 1e-9)
' "exp(-0.5*s)/s" --pade 6

run "negative locus" '
(b,) = d["breakaway"]
near(b["s"]["re"], -1 - 1 / math.sqrt(3), 4e-16)
near(b["gain"], -2 / (3 * math.sqrt(3)), 2e-16)
assert d["negative"] is True
assert all(p["gain"] <= 0 for br in d["branches"] for p in br)
assert [round(a, 9) for a in d["asymptotes"]["angles_deg"]] == [-120.0, 0.0, 120.0]
' "$third" --negative --at-gain -1

run "twelve decades" '
for br in d["branches"]:
    assert br[0]["gain"] == 1e-6 and br[-1]["gain"] == 1e6, (br[0], br[-1])
assert d["gain_range"] == {"min": 1e-6, "max": 1e6, "automatic": False}
' "$third" --gains 1e-6:1e6

run "gain at a point" '
p = d["at_point"]
near(p["gain"], 6.0, 1e-13)
assert p["on_locus"] is True
' "$third" --at-point 0,1.4142135623730951

run "paper inner loop at K2 = 10" '
near(d["asymptotes"]["centroid"], (-5 - 14.14) / 2, 1e-14)
best = min(abs(complex(p["re"], p["im"]) + 0.4300506402272465) for p in d["at_gain"]["poles"])
assert best < 1e-14, best
' "100*s/((s^2+14.14*s+100)*(s+5))" --at-gain 10

run "scenario gain variable" '
assert d["gain_name"] == "K_e" and d["nominal_gain"] == 0.77
assert d["at_gain"]["gain"] == 0.77
assert d["diagnostics"]["traced"] and d["pade_order"] == 4
' hess-row6 --pade 4

# The table runs and names the special points.
if "$locus" rlocus "$third" >"$tmp/table" 2>"$tmp/err"; then
  for word in breakaway "jw crossings" asymptotes "closed-loop poles" branches; do
    grep -q "$word" "$tmp/table" || fail "table lacks '$word'"
  done
else
  fail "table: exit $?"
fi

# bad OPTION-NAME ARGS...: exit 2, the option named on stderr, nothing on stdout.
bad() {
  local name="$1"
  shift
  "$locus" rlocus "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [[ $rc -ne 2 ]]; then
    fail "$*: exit $rc, expected 2"
  elif ! grep -q -- "$name" "$tmp/err"; then
    fail "$*: stderr does not name '$name': $(cat "$tmp/err")"
  elif [[ -s "$tmp/out" ]]; then
    fail "$*: wrote to stdout: $(head -3 "$tmp/out")"
  fi
}
bad --gains "$third" --gains 5:1
bad --gains "$third" --gains abc
bad --gains "$third" --gains 1:x
bad --gains "$third" --gains -1:4
bad --at-point "$third" --at-point 1
bad --at-point "$third" --at-point 1,y
bad --pade "$third" --pade 0
bad --pade "$third" --pade 41
bad --at-gain "$third" --at-gain abc
bad improper "(s^2+1)/(s+1)"
bad MODEL "1/(s+"
bad "$tmp/no/such/dir/x.csv" "$third" --csv "$tmp/no/such/dir/x.csv"
[[ -e "$tmp/no/such/dir/x.csv" ]] && fail "a csv file was left behind"

finish rlocus
