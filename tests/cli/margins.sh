#!/usr/bin/env bash
# `locus margins` and `locus bode`: closed-form values through the JSON (issue 3's schema), the
# table's 'inf' for missing crossovers, bad options exit 2 naming the option with nothing on
# stdout and no file written, the Bode CSV header with units.
# Usage: margins.sh path/to/locus
set -u
locus="$1"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# bad OPTION-NAME ARGS...: exit 2, stderr names the option, stdout empty.
bad() {
  local option="$1"
  shift
  "$locus" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [[ $rc -ne 2 ]]; then
    fail "'$*': exit $rc, expected 2"
  elif ! grep -q -- "$option" "$tmp/err"; then
    fail "'$*': stderr does not name $option: $(cat "$tmp/err")"
  elif [[ -s "$tmp/out" ]]; then
    fail "'$*': wrote to stdout on error: $(cat "$tmp/out")"
  fi
}

# --- margins: K/(s(s+1)(s+2)), K = 2: phase crossover sqrt(2), GM 6/K = 3, stable.
if "$locus" margins --json "2/(s*(s+1)*(s+2))" >"$tmp/out" 2>"$tmp/err"; then
  check keys "list(j)[:11] == ['delay_model','range_rad_s','gain_crossovers','phase_crossovers','gain_margin','gain_margin_db','phase_margin_deg','delay_margin_s','closed_loop_stable','gain_margin_omega_rad_s','phase_margin_omega_rad_s']"
  check delay_model "j['delay_model'] == 'exact'"
  check w_pc "abs(j['phase_crossovers'][0]['omega_rad_s'] - math.sqrt(2)) < 1e-12"
  check gm "abs(j['gain_margin'] - 3) < 1e-12 and abs(j['gain_margin_db'] - 20*math.log10(3)) < 1e-10"
  check entry_keys "sorted(j['gain_crossovers'][0]) == ['delay_margin_s','omega_rad_s','phase_margin_deg','rel_error_bound']"
  check pc_keys "sorted(j['phase_crossovers'][0]) == ['gain_margin','gain_margin_db','omega_rad_s','rel_error_bound']"
  check pc_bound "1e-12 <= j['phase_crossovers'][0]['rel_error_bound'] <= 2e-12"
  check accuracy "j['crossover_accuracy'] == {'stated_rel': 1e-12, 'met': True, 'worst_rel_error_bound': j['crossover_accuracy']['worst_rel_error_bound']} and j['phase_crossovers_truncated'] is False"
  check stable "j['closed_loop_stable'] is True"
else
  fail "margins K=2: exit $?: $(cat "$tmp/err")"
fi

# K = 10: unstable (GM 0.6 < 1, Z = 2).
if "$locus" margins --json "10/(s*(s+1)*(s+2))" >"$tmp/out" 2>"$tmp/err"; then
  check gm10 "abs(j['gain_margin'] - 0.6) < 1e-12"
  check unstable "j['closed_loop_stable'] is False and j['stability']['nyquist']['closed_loop_rhp_poles'] == 2"
else
  fail "margins K=10: exit $?"
fi

# K e^(-sT)/s: w_c = K, PM = 90 - K T (deg), DM = pi/(2K) - T.
if "$locus" margins --json "2*exp(-0.3*s)/s" >"$tmp/out" 2>"$tmp/err"; then
  check wc "abs(j['gain_crossovers'][0]['omega_rad_s'] - 2) < 1e-12"
  check pm "abs(j['phase_margin_deg'] - (90 - 0.6*180/math.pi)) < 1e-9"
  check dm "abs(j['delay_margin_s'] - (math.pi/4 - 0.3)) < 1e-12"
  check turns "len(j['phase_crossovers']) >= 5"
  check delay_note "any('infinitely many phase crossovers' in n for n in j['notes'])"
else
  fail "margins delay: exit $?: $(cat "$tmp/err")"
fi
if "$locus" margins --json --delay pade:4 "2*exp(-0.3*s)/s" >"$tmp/out" 2>"$tmp/err"; then
  check pade "j['delay_model'] == 'pade:4' and j['stability']['closed_loop_poles']['model'] == 'rational'"
else
  fail "margins --delay pade:4: exit $?: $(cat "$tmp/err")"
fi

# No crossover at all: margins null in JSON with notes, 'inf' in the table.
if "$locus" margins --json "0.5/(s+1)" >"$tmp/out" 2>"$tmp/err"; then
  check nulls "j['gain_margin'] is None and j['phase_margin_deg'] is None and j['delay_margin_s'] is None"
  check notes "any('infinite' in n for n in j['notes'])"
else
  fail "margins no crossover: exit $?"
fi
"$locus" margins "0.5/(s+1)" >"$tmp/table" 2>&1 || fail "margins table: exit $?"
grep -q "gain margin    inf" "$tmp/table" || fail "table lacks 'gain margin    inf': $(cat "$tmp/table")"
grep -q "phase margin   inf" "$tmp/table" || fail "table lacks 'phase margin   inf'"

# --range limits the lists.
if "$locus" margins --json --range 1:30 "2*exp(-0.3*s)/s" >"$tmp/out" 2>"$tmp/err"; then
  check range "j['range_rad_s'] == [1, 30] and len(j['phase_crossovers']) == 2"
else
  fail "margins --range: exit $?"
fi

for r in 10:1 0:10 -1:10 nan:10 1:inf abc 1:2:3 1: :5 1e-400:1; do
  bad --range margins --range "$r" "1/(s+1)"
done
for d in pade:0 pade:x pade:41 pade: foo Exact; do
  bad --delay margins --delay "$d" "1/(s+1)"
done
bad MODEL margins "1/(s+"

# --- bode
if "$locus" bode --points 50 --csv "$tmp/bode.csv" "0.1/(s*(s^2+0.002*s+100))" >"$tmp/out" \
  2>"$tmp/err"; then
  [[ "$(head -1 "$tmp/bode.csv")" == "omega_rad_s,magnitude_db,phase_deg" ]] ||
    fail "bode CSV header: $(head -1 "$tmp/bode.csv")"
  rows=$(($(wc -l <"$tmp/bode.csv") - 1))
  [[ $rows -gt 50 ]] || fail "bode: $rows rows, expected more than the 50 base points"
  "$py" - "$tmp/bode.csv" <<'EOF' || fail "bode CSV values"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for r in rows:
    w = float(r["omega_rad_s"])
    mag = 0.1 / (w * math.hypot(100 - w * w, 0.002 * w))
    ph = -90 - math.degrees(math.atan2(0.002 * w, 100 - w * w))
    assert abs(float(r["magnitude_db"]) - 20 * math.log10(mag)) < 1e-8, r
    assert abs(float(r["phase_deg"]) - ph) < 1e-7, r
assert any(abs(float(r["omega_rad_s"]) - 10) < 1e-10 for r in rows)  # the phase crossover
EOF
else
  fail "bode --csv: exit $?: $(cat "$tmp/err")"
fi
if "$locus" bode --json --range 0.1:10 "1/(s+1)" >"$tmp/out" 2>"$tmp/err"; then
  check bode_json "j['range_rad_s'] == [0.1, 10] and len(j['omega_rad_s']) == len(j['phase_deg'])"
else
  fail "bode --json: exit $?"
fi
"$locus" bode --points 20 "1/(s+1)" >"$tmp/out" 2>"$tmp/err" || fail "bode stdout: exit $?"
[[ "$(head -1 "$tmp/out")" == "omega_rad_s,magnitude_db,phase_deg" ]] || fail "bode stdout header"

for p in 0 1 x -5 2.5 99999999; do
  bad --points bode --points "$p" "1/(s+1)"
done
bad --range bode --range 5:5 "1/(s+1)"
# No partial file on error: a bad option writes nothing; an unwritable path exits 2.
rm -f "$tmp/never.csv"
"$locus" bode --range 2:1 --csv "$tmp/never.csv" "1/(s+1)" >/dev/null 2>&1
[[ -e "$tmp/never.csv" ]] && fail "bode wrote a file despite a bad --range"
"$locus" bode --csv "$tmp/no/such/dir/x.csv" "1/(s+1)" >/dev/null 2>"$tmp/err"
rc=$?
[[ $rc -eq 2 ]] || fail "bode to an unwritable path: exit $rc, expected 2"
ls "$tmp"/no >/dev/null 2>&1 && fail "bode created a directory"

finish "margins.sh"
