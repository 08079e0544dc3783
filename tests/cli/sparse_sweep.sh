#!/usr/bin/env bash
# `locus sweep` on sparse models (locus/study.hpp, "Sparse targets"): a pilot/vehicle chain with
# the chain's k and gain swept gives the same rows for --jobs 1 and 2, and every row equals the
# single-point `locus margins` of the chain written out as a spec; a sparse scenario file sweeps
# its [parameters] (a series gain) and a pilot parameter; names that are not parameters and
# --delay pade:N exit 2; the pole measures give a value or a row error, never an empty cell
# without a reason. The chain has 60 masses (120 states, total mass 1 kg), small enough for the
# ASan + UBSan CI build: at 300 masses the script ran past 300 s there (37 s optimised).
# Usage: sparse_sweep.sh path/to/locus
set -u
locus="$1"
source "$(dirname "$0")/lib.sh"

chain="mass-chain:60,m=0.016667,c=2.43,ends=free,output=velocity,pilot=hess-row6"
measures="gain_margin,phase_margin_deg,delay_margin_s,crossover_rad_s,closed_loop_stable"

# 1. Deterministic rows for any --jobs.
for jobs in 1 2; do
  if ! "$locus" sweep "$chain" --param k=2000:8000:2 --param gain=0.5:2:2 --measure "$measures" \
    --jobs "$jobs" --out "$tmp/j$jobs.csv" >"$tmp/out" 2>"$tmp/err"; then
    fail "sweep --jobs $jobs: exit $? ($(cat "$tmp/err"))"
  fi
done
# Equal to 1e-10 relative (not bit for bit: see the README, "Large sparse models").
"$py" -c "
import csv, math, sys
a = list(csv.reader(open('$tmp/j1.csv'))); b = list(csv.reader(open('$tmp/j2.csv')))
def same(x, y):
    if x == y: return True
    try: x, y = float(x), float(y)
    except ValueError: return False
    return abs(x - y) <= 1e-10 * max(abs(x), abs(y))
sys.exit(0 if len(a) == len(b) == 5 and all(same(x, y) for r, s in zip(a, b) for x, y in zip(r, s)) else 1)
" || fail "rows differ between --jobs 1 and --jobs 2"

# 2. Each row equals `locus margins` of the same chain with k and gain in the spec.
if [[ -s "$tmp/j1.csv" ]]; then
  tail -n +2 "$tmp/j1.csv" | while IFS=, read -r k gain gm pm dm wc stable point error; do
    spec="mass-chain:60,m=0.016667,k=$k,c=2.43,ends=free,output=velocity,gain=$gain,pilot=hess-row6"
    if ! "$locus" margins "$spec" --json >"$tmp/m.json" 2>"$tmp/err"; then
      echo "FAIL: margins $spec: exit $? ($(cat "$tmp/err"))"
      continue
    fi
    "$py" -c "
import json, sys
j = json.load(open('$tmp/m.json'))
row = dict(gm='$gm', pm='$pm', dm='$dm', wc='$wc', stable='$stable', error='$error')
near = lambda x, y: abs(float(x) - y) <= 1e-10 * abs(y)
ok = (row['error'] == '' and near(row['gm'], j['gain_margin'])
      and near(row['pm'], j['phase_margin_deg']) and near(row['dm'], j['delay_margin_s'])
      and near(row['wc'], j['phase_margin_omega_rad_s'])
      and (row['stable'] == 'true') == j['closed_loop_stable'])
sys.exit(0 if ok else 1)
" || echo "FAIL: row k=$k gain=$gain differs from locus margins: $gm $pm $dm $wc $stable '$error'"
  done >"$tmp/rowfails"
  if [[ -s "$tmp/rowfails" ]]; then
    cat "$tmp/rowfails"
    failures=$((failures + 1))
  fi
fi

# 3. A sparse scenario: a series gain from [parameters] and the pilot's tau0 swept.
cat >"$tmp/chain.toml" <<'TOML'
[parameters]
Kc = 1.0

[model]
mass_chain = "60,m=0.016667,k=5000,c=2.43,ends=free,output=velocity"
pilot = "hess-row6"
series = "Kc"
TOML
if ! "$locus" sweep "$tmp/chain.toml" --param Kc=1:2:2 --param tau0=0.1:0.2:2 \
  --measure jw_crossing,phase_margin_deg --json >"$tmp/s.json" 2>"$tmp/err"; then
  fail "sweep sparse scenario: exit $? ($(cat "$tmp/err"))"
else
  # Rows (Kc, tau0): (1, .1), (1, .2), (2, .1), (2, .2). Doubling Kc halves the gain K = 1/|L|
  # of the lowest j omega crossing (the phase does not change); tau0 moves the crossing.
  "$py" -c "
import json, sys
r = json.load(open('$tmp/s.json'))['rows']
gm = [x['values']['jw_crossing_gain'] for x in r]
wx = [x['values']['jw_crossing_rad_s'] for x in r]
ok = (all(x['error'] is None for x in r) and [x['parameters']['tau0_s'] for x in r] == [0.1, 0.2, 0.1, 0.2]
      and abs(gm[2] - gm[0] / 2) < 1e-9 * gm[0] and abs(gm[3] - gm[1] / 2) < 1e-9 * gm[1]
      and wx[1] < wx[0])
sys.exit(0 if ok else 1)
" || fail "sparse scenario sweep rows wrong: $(head -c 1500 "$tmp/s.json")"
fi

# 4. Not a parameter (the vehicle gain the chain replaces), and the Pade option: exit 2.
"$locus" sweep "$chain" --param K_v=1:2:2 --measure gain_margin >"$tmp/out" 2>"$tmp/err"
rc=$?
if [[ $rc -ne 2 ]] || ! grep -q "K_v" "$tmp/err" || [[ -s "$tmp/out" ]]; then
  fail "K_v on a sparse chain: exit $rc, stderr $(cat "$tmp/err")"
fi
"$locus" sweep "$chain" --param k=2000:3000:2 --delay pade:3 --measure gain_margin \
  >"$tmp/out" 2>"$tmp/err"
rc=$?
[[ $rc -eq 2 ]] || fail "--delay pade:3 on a sparse chain: exit $rc ($(cat "$tmp/err"))"

# 5. Pole measures: a value or a row error that says why.
if ! "$locus" sweep "$chain" --param k=2000:8000:2 --measure dominant_pole,dominant_damping,jw_crossing \
  --json >"$tmp/p.json" 2>"$tmp/err"; then
  fail "pole measures: exit $? ($(cat "$tmp/err"))"
else
  "$py" -c "
import json, sys
for x in json.load(open('$tmp/p.json'))['rows']:
    for name, v in x['values'].items():
        if v is None and not x['error']:
            sys.exit(1)
    d = x['values']['dominant_pole_re_1_s']
    if d is not None and not d < 0:
        sys.exit(1)
" || fail "pole measures: an empty cell without an error, or an unstable dominant pole: $(head -c 1500 "$tmp/p.json")"
fi

finish sparse_sweep
