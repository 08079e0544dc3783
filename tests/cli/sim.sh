#!/usr/bin/env bash
# `locus simulate` and `locus measure`: the CSV header and row count, identical bytes for one
# seed and different bytes for another, no progress bar when stderr is not a terminal, the
# measured table against the model for P1 = 0 (the sampled loop: the zero-order hold lags by
# half a step, so the phase is within omega dt / 2 rad plus 0.05 deg, the magnitude within
# 0.02 dB), a CSV command, and bad input exits 2 naming the option with no file written.
# Row 2 runs with K = 0.5: at the scenario's K = 1 its loop is unstable (locus margins: GM < 1).
# Usage: sim.sh path/to/locus
set -u
locus="$1"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# bad OPTION-TEXT ARGS...: exit 2, stderr names it, stdout empty, no $tmp/bad.csv.
bad() {
  local option="$1"
  shift
  rm -f "$tmp/bad.csv"
  "$locus" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [[ $rc -ne 2 ]]; then
    fail "'$*': exit $rc, expected 2 ($(cat "$tmp/err"))"
  elif ! grep -q -- "$option" "$tmp/err"; then
    fail "'$*': stderr does not name $option: $(cat "$tmp/err")"
  elif [[ -s "$tmp/out" ]]; then
    fail "'$*': wrote to stdout on error: $(cat "$tmp/out")"
  elif [[ -e "$tmp/bad.csv" ]]; then
    fail "'$*': wrote a file on error"
  fi
}

# --- simulate: CSV, reproducibility -----------------------------------------------------------
run="simulate hess-row1 --time 6 --warmup 1 --step 0.002 --remnant-rms 0.2 --components 5"
if "$locus" $run --seed 5 --csv "$tmp/a.csv" >"$tmp/out" 2>"$tmp/err"; then
  head -1 "$tmp/a.csv" | grep -qx \
    'time_s,command,error,displayed_error,switch_position,pilot_command,remnant,pilot_output,vehicle_input,output' ||
    fail "CSV header: $(head -1 "$tmp/a.csv")"
  rows=$(($(wc -l <"$tmp/a.csv") - 1))
  [[ $rows -eq 3000 ]] || fail "CSV rows: $rows, expected 3000 (6 s / 2 ms; 5 sines: a 5 s window holds 5 prime cycle counts in the default band)"
  [[ -s "$tmp/err" ]] && fail "stderr is not a terminal, yet: $(cat "$tmp/err")"
  grep -q 'delay line     tau0 0.14 s = 70 steps' "$tmp/out" || fail "delay line: $(cat "$tmp/out")"
  grep -q 'step check' "$tmp/out" || fail "no step check line"
else
  fail "simulate: $(cat "$tmp/err")"
fi
"$locus" $run --seed 5 --csv "$tmp/b.csv" >/dev/null 2>&1 || fail "simulate (repeat)"
cmp -s "$tmp/a.csv" "$tmp/b.csv" || fail "same seed, different bytes"
"$locus" $run --seed 6 --csv "$tmp/c.csv" >/dev/null 2>&1 || fail "simulate (seed 6)"
cmp -s "$tmp/a.csv" "$tmp/c.csv" && fail "seeds 5 and 6 gave the same bytes"

# --- measure: P1 = 0, no remnant: the measured table equals the model ------------------------
if "$locus" measure hess-row2 -p P1=0 -p K=0.5 --time 260 --warmup 200 --csv "$tmp/m.csv" \
  >"$tmp/out" 2>"$tmp/err"; then
  if ! "$py" - "$tmp/m.csv" <<'EOF'; then
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 10, len(rows)
import math
dt = 0.001
for r in rows:
    w = float(r['omega_rad_s'])
    lag = math.degrees(w * dt / 2) + 0.05
    assert abs(float(r['pilot_measured_db']) - float(r['pilot_model_db'])) < 0.02, r
    assert abs(float(r['pilot_measured_deg']) - float(r['pilot_model_deg'])) < lag, r
    # Y_p Y_c: two holds (u_c and u_v), a full step of lag
    assert abs(float(r['open_loop_measured_db']) - float(r['open_loop_model_db'])) < 0.02, r
    assert abs(float(r['open_loop_measured_deg']) - float(r['open_loop_model_deg'])) < 2 * lag, r
    assert float(r['remnant_share']) < 1e-8, r
EOF
    fail "measure table: $(cat "$tmp/m.csv")"
  fi
else
  fail "measure: $(cat "$tmp/err")"
fi

# --- a CSV command ------------------------------------------------------------------------------
printf 'time_s,value\n0,0\n1,1\n100,1\n' >"$tmp/cmd.csv"
"$locus" simulate hess-row2 -p K=0.5 --forcing-csv "$tmp/cmd.csv" --time 20 --warmup 0 \
  --step 0.005 --csv "$tmp/s.csv" >"$tmp/out" 2>"$tmp/err" || fail "CSV command: $(cat "$tmp/err")"

# --- bad input ------------------------------------------------------------------------------------
bad --step simulate hess-row2 --step 0.05 --csv "$tmp/bad.csv"
bad --step simulate hess-row2 --step -1 --csv "$tmp/bad.csv"
bad --warmup simulate hess-row2 --time 5 --warmup 10 --csv "$tmp/bad.csv"
bad --param simulate hess-row2 -p P1=abc --csv "$tmp/bad.csv"
bad SCENARIO simulate no-such-scenario --csv "$tmp/bad.csv"
bad "P1" simulate hess-row2 -p P1=2 --csv "$tmp/bad.csv"
bad "$tmp/missing.csv" simulate hess-row2 --forcing-csv "$tmp/missing.csv" --csv "$tmp/bad.csv"
bad forcing measure hess-row2 --time 5 --warmup 1 --components 30 --band 0.3:4000 --csv "$tmp/bad.csv"
bad remnant simulate hess-row2 --remnant-rms 1 --remnant-filter "s+1" --csv "$tmp/bad.csv"

finish "sim.sh"
