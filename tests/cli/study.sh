#!/usr/bin/env bash
# `locus sweep`, `locus merge`, `locus solve`: identical bytes for --jobs 1 and --jobs N, shards
# merged (GNU-parallel style, any order) equal the unsharded run, bad specs exit 2 with no file,
# solve against the closed-form gain of K/(s(s+1)(s+2)) for a 45 deg phase margin, its exit
# codes (2: no sign change, 1: no convergence), and the --plot PNG.
# Usage: study.sh path/to/locus
set -u
locus="$1"
root="$(cd "$(dirname "$0")/../.." && pwd)"
source "$(dirname "$0")/lib.sh"

# --jobs 1 and --jobs 3 write the same bytes (CSV and JSON).
for ext in csv json; do
  "$locus" sweep hess-row6 --param T1=5:0.2:9 --param K_v=0.5:2:2 --jobs 1 --out "$tmp/j1.$ext" ||
    fail "sweep --jobs 1 ($ext)"
  "$locus" sweep hess-row6 --param T1=5:0.2:9 --param K_v=0.5:2:2 --jobs 3 --out "$tmp/j3.$ext" ||
    fail "sweep --jobs 3 ($ext)"
  cmp -s "$tmp/j1.$ext" "$tmp/j3.$ext" || fail "--jobs 1 and --jobs 3 differ ($ext)"
done
head -1 "$tmp/j1.csv" | grep -q '^T1_s,K_v,gain_margin,gain_margin_db,phase_margin_deg,' ||
  fail "CSV header: $(head -1 "$tmp/j1.csv")"
[ "$(wc -l < "$tmp/j1.csv")" -eq 19 ] || fail "18 rows expected"

# Shards 1..4 of 4, merged in reverse order, equal the unsharded run, byte for byte.
for ext in csv json; do
  for i in 1 2 3 4; do
    "$locus" sweep hess-row6 --param T1=5:0.2:9 --param K_v=0.5:2:2 --shard "$i/4" --jobs 1 \
      --out "$tmp/shard-$i.$ext" || fail "shard $i ($ext)"
  done
  "$locus" merge "$tmp"/shard-4.$ext "$tmp"/shard-2.$ext "$tmp"/shard-3.$ext "$tmp"/shard-1.$ext \
    --out "$tmp/merged.$ext" || fail "merge ($ext)"
  cmp -s "$tmp/merged.$ext" "$tmp/j1.$ext" || fail "merged shards differ from the unsharded run ($ext)"
  "$locus" merge "$tmp"/shard-1.$ext "$tmp"/shard-3.$ext > /dev/null 2> "$tmp/err"
  [ $? -eq 2 ] && grep -q "missing" "$tmp/err" || fail "merge with a missing shard must exit 2 ($ext)"
done

# Bad specs and options: exit 2, the option named, no output file.
bad() {
  local what="$1"
  shift
  "$locus" sweep "$@" --out "$tmp/bad.csv" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$what: exit $rc, expected 2"
  grep -q -- "$what" "$tmp/err" || fail "$what: not named in: $(cat "$tmp/err")"
  [ ! -e "$tmp/bad.csv" ] || fail "$what: output file written"
  rm -f "$tmp/bad.csv"
}
bad --param hess-row6 --param T1=5:0.2
bad --param hess-row6 --param T1=5:0.2:x
bad --param hess-row6 --param T1=-1:1:4:log
bad --param hess-row6 --param T1
bad T9 hess-row6 --param T9=1:2:3
bad --measure hess-row6 --param T1=1:2:3 --measure phase_margin
bad --shard hess-row6 --param T1=1:2:3 --shard 5/4
bad --delay hess-row6 --param T1=1:2:3 --delay pade:0
bad --out hess-row6 --param T1=1:2:3 --out "$tmp/x.txt"
bad inner_real_root "1/(s+K)" --param K=1:2:3 --measure inner_real_root

# A failing point is a row with its error, the sweep still succeeds.
"$locus" sweep hess-row6 --param T1=-1:1:3 --measure phase_margin_deg > "$tmp/fail.csv" 2> "$tmp/err" ||
  fail "a failing point must not fail the sweep"
sed -n 2p "$tmp/fail.csv" | grep -q '^-1,,0,.*T1' || fail "error row: $(sed -n 2p "$tmp/fail.csv")"

# solve: K of K/(s(s+1)(s+2)) for PM = 45 deg against w = (sqrt(17) - 3)/2,
# K = w sqrt(w^2 + 1) sqrt(w^2 + 4).
if "$locus" solve "K/(s*(s+1)*(s+2))" --find K --such-that phase_margin_deg=45 --bracket 0.1:5 \
  --json > "$tmp/solve.json"; then
  "$py" - "$tmp/solve.json" <<'PY' || fail "solve result against the closed form"
import json, math, sys
d = json.load(open(sys.argv[1]))
w = (math.sqrt(17) - 3) / 2
k = w * math.sqrt(w * w + 1) * math.sqrt(w * w + 4)
assert abs(d["value"] - k) <= d["tolerance"] + 1e-15 * k, (d["value"], k)
assert abs(d["residual"]) <= d["residual_tolerance"], d
assert d["iterations"] > 0 and d["evaluations"] >= d["iterations"], d
PY
else
  fail "solve exited non-zero"
fi
"$locus" solve "K/(s*(s+1)*(s+2))" --find K --such-that phase_margin_deg=45 --bracket 2:5 \
  > /dev/null 2> "$tmp/err"
[ $? -eq 2 ] && grep -q "does not bracket" "$tmp/err" || fail "non-bracketing solve must exit 2"
"$locus" solve "K/(s*(s+1)*(s+2))" --find K --such-that phase_margin_deg=45 --bracket 0.1:5 \
  --max-evaluations 2 > /dev/null 2> "$tmp/err"
[ $? -eq 1 ] && grep -q "did not converge" "$tmp/err" || fail "non-converging solve must exit 1"

# The example study and its plot.
if "$locus" sweep "$root/examples/manipulator-study.toml" --param T1=5:0.2:7 \
  --measure phase_margin_deg,crossover_rad_s,jw_crossing,inner_real_root \
  --out "$tmp/study.csv" --plot "$tmp/study.png"; then
  head -c 8 "$tmp/study.png" | od -An -c | grep -q 'P   N   G' || fail "--plot did not write a PNG"
else
  fail "example study"
fi

finish study
