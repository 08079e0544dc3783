#!/usr/bin/env bash
# Sparse state-space models on the command line: `locus margins` and `locus bode` accept the
# mass-chain generator spec and scenario files naming Matrix Market files; a bad Matrix Market
# file exits 2 naming the file and the line, with nothing on stdout and no output file.
# Usage: sparse.sh path/to/locus
set -u
locus="$1"
source "$(dirname "$0")/lib.sh"

# 1. The generator with Hess's pilot in series, margins as JSON: issue 3's schema, a crossover.
if ! "$locus" margins "mass-chain:200,c=0.05,ends=free,output=velocity,pilot=hess-row6" --json \
  >"$tmp/out" 2>"$tmp/err"; then
  fail "margins mass-chain: exit $? ($(cat "$tmp/err"))"
elif ! "$py" -c "
import json, sys
j = json.load(open('$tmp/out'))
ok = all(k in j for k in ('gain_crossovers', 'phase_crossovers', 'phase_margin_deg',
                          'closed_loop_stable', 'range_rad_s'))
sys.exit(0 if ok and len(j['gain_crossovers']) >= 1 else 1)
"; then
  fail "margins mass-chain JSON lacks keys or crossovers: $(head -c 400 "$tmp/out")"
fi

# 2. Bode of the generator to a CSV file.
if ! "$locus" bode "mass-chain:500" --points 50 --csv "$tmp/b.csv" >"$tmp/out" 2>"$tmp/err"; then
  fail "bode mass-chain: exit $? ($(cat "$tmp/err"))"
elif [[ "$(head -1 "$tmp/b.csv")" != "omega_rad_s,magnitude_db,phase_deg" ]]; then
  fail "bode CSV header: $(head -1 "$tmp/b.csv")"
fi

# 3. Matrix Market scenario: x = [q, v], A = [[0, 1], [-2, -0.5]], B = [0, 1], C = [1, 1],
#    G = (s + 1)/(s^2 + 0.5 s + 2); with 10 in series: |L(jw)|^2 = 100 (1 + w^2) /
#    ((2 - w^2)^2 + 0.25 w^2).
cat >"$tmp/A.mtx" <<'EOF'
%%MatrixMarket matrix coordinate real general
2 2 3
1 2 1
2 1 -2
2 2 -0.5
EOF
cat >"$tmp/B.mtx" <<'EOF'
%%MatrixMarket matrix array real general
2 1
0
1
EOF
cat >"$tmp/C.mtx" <<'EOF'
%%MatrixMarket matrix coordinate real general
1 2 2
1 1 1
1 2 1
EOF
cat >"$tmp/m.toml" <<'EOF'
[model]
state_space = { a = "A.mtx", b = "B.mtx", c = "C.mtx", open_loop_rhp_poles = 0 }
series = "10"
EOF
if ! "$locus" margins "$tmp/m.toml" --json >"$tmp/out" 2>"$tmp/err"; then
  fail "margins Matrix Market scenario: exit $? ($(cat "$tmp/err"))"
else
  # |L(jw)| = 1: (2 - w^2)^2 + 0.25 w^2 = 100 (1 + w^2), with u = w^2:
  # u^2 - 103.75 u - 96 = 0, u = (103.75 + sqrt(103.75^2 + 384)) / 2.
  "$py" -c "
import json, math, sys
j = json.load(open('$tmp/out'))
w = math.sqrt((103.75 + math.sqrt(103.75**2 + 384)) / 2)
g = j['gain_crossovers']
sys.exit(0 if len(g) == 1 and abs(g[0]['omega_rad_s'] - w) < 1e-9 * w
         and j['closed_loop_stable'] is True else 1)
" || fail "Matrix Market loop: gain crossover or stability wrong: $(head -c 600 "$tmp/out")"
fi

# 4. A bad entry on line 4 of C.mtx: exit 2, stderr names C.mtx and line 4, no CSV written.
cat >"$tmp/C.mtx" <<'EOF'
%%MatrixMarket matrix coordinate real general
1 2 1
% the next line has a bad value
1 1 one
EOF
"$locus" bode "$tmp/m.toml" --csv "$tmp/bad.csv" >"$tmp/out" 2>"$tmp/err"
rc=$?
if [[ $rc -ne 2 ]]; then
  fail "bad C.mtx: exit $rc, expected 2 ($(cat "$tmp/err"))"
elif ! grep -q "C.mtx:4" "$tmp/err"; then
  fail "bad C.mtx: stderr does not name C.mtx:4: $(cat "$tmp/err")"
elif [[ -s "$tmp/out" || -e "$tmp/bad.csv" ]]; then
  fail "bad C.mtx: output written"
fi

# 5. A sparse scenario refused by a command that needs a transfer function (rlocus): exit 2.
cat >"$tmp/C.mtx" <<'EOF'
%%MatrixMarket matrix coordinate real general
1 2 2
1 1 1
1 2 1
EOF
"$locus" rlocus "$tmp/m.toml" >"$tmp/out" 2>"$tmp/err"
rc=$?
[[ $rc -eq 2 ]] || fail "rlocus on a sparse scenario: exit $rc, expected 2 ($(cat "$tmp/err"))"

# 6. Bad generator keys exit 2 naming the key.
"$locus" margins "mass-chain:10,ends=hinged" >"$tmp/out" 2>"$tmp/err"
rc=$?
if [[ $rc -ne 2 ]] || ! grep -q "ends" "$tmp/err"; then
  fail "mass-chain:10,ends=hinged: exit $rc, stderr $(cat "$tmp/err")"
fi

finish sparse
