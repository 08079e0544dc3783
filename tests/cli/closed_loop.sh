#!/usr/bin/env bash
# `locus margins` closed-loop keys, `locus diskmargin` and `locus bode --closed-loop/--sensitivity`
# against closed forms (2/(s(s+1)): T = 2/(s^2 + s + 2); see tests/frequency/closed_loop_test.cpp
# for the derivations) and the rule that a failing command writes no file.
# Usage: closed_loop.sh path/to/locus
set -u
locus="$1"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

loop='2/(s*(s+1))'
"$locus" margins "$loop" --json >"$tmp/out" || fail "margins --json exit $?"
x='(1 + math.sqrt(2))'
check "Ms" "abs(j['sensitivity_peak']['ms'] - math.sqrt($x*($x+1)/($x*$x-3*$x+4))) < 1e-13"
check "w_Ms" "abs(j['sensitivity_peak']['omega_rad_s'] / math.sqrt($x) - 1) < 1e-10"
check "Mt" "abs(j['complementary_peak']['mt'] - 1/(2*0.35355339059327373*math.sqrt(1-0.125))) < 1e-13"
check "w_Mt" "abs(j['complementary_peak']['omega_rad_s'] / math.sqrt(1.5) - 1) < 1e-10"
check "sm" "abs(j['stability_margin']['value'] * j['sensitivity_peak']['ms'] - 1) < 1e-15"
check "bandwidth" "abs(j['bandwidth_rad_s'] - math.sqrt((3 + math.sqrt(16*10**0.3 - 7))/2)) < 1e-11"
check "dc" "j['dc_gain'] == {'open_loop': None, 'closed_loop': 1.0}"
check "disk" "abs(j['disk_margin']['alpha'] - 2/3) < 1e-14 and j['disk_margin']['skew'] == 0"
check "disk gm" "abs(j['disk_margin']['gain_margin'][0] - 0.5) < 1e-14 and abs(j['disk_margin']['gain_margin'][1] - 2) < 1e-13"
check "disk pm" "abs(j['disk_margin']['phase_margin_deg'] - 2*math.degrees(math.atan(1/3))) < 1e-12"

# --skew 1: alpha = 1/Ms.
"$locus" margins "$loop" --skew 1 --json >"$tmp/out" || fail "margins --skew 1 exit $?"
check "skew 1" "abs(j['disk_margin']['alpha'] * j['sensitivity_peak']['ms'] - 1) < 1e-14"

# diskmargin: JSON curve and CSV with units; the minimum is below every curve point.
"$locus" diskmargin "$loop" --json >"$tmp/out" || fail "diskmargin --json exit $?"
check "curve" "len(j['curve']['omega_rad_s']) == len(j['curve']['alpha']) > 50"
check "curve min" "min(j['curve']['alpha']) >= j['disk_margin']['alpha'] * (1 - 1e-15)"
"$locus" diskmargin "$loop" --csv "$tmp/dm.csv" >/dev/null || fail "diskmargin --csv exit $?"
head -1 "$tmp/dm.csv" | grep -qx 'omega_rad_s,alpha,gain_margin_lo,gain_margin_hi,gain_margin_lo_db,gain_margin_hi_db,phase_margin_deg' ||
  fail "diskmargin CSV header: $(head -1 "$tmp/dm.csv")"

# An unstable loop (K = 10 > 6 for K/(s(s+1)(s+2))): disk margin 0.
"$locus" diskmargin '10/(s*(s+1)*(s+2))' --json >"$tmp/out" || fail "unstable exit $?"
check "unstable" "j['disk_margin']['alpha'] == 0 and j['closed_loop_stable'] is False"

# bode --closed-loop of the delay loop: |T| from L(jw) at every point.
"$locus" bode '2*exp(-0.1*s)/(s*(s+1))' --closed-loop --json >"$tmp/out" 2>/dev/null ||
  fail "bode --closed-loop exit $?"
check "T with delay" "all(abs(10**(m/20) - abs((lambda L: L/(1+L))(2*complex(math.cos(0.1*w), -math.sin(0.1*w))/(1j*w*(1j*w+1))))) < 1e-12 * 10**(m/20) for w, m in zip(j['omega_rad_s'], j['magnitude_db']))"
"$locus" bode "$loop" --sensitivity --json >"$tmp/out" 2>/dev/null || fail "bode --sensitivity exit $?"
check "S" "all(abs(10**(m/20) - abs(1/(1 + 2/(1j*w*(1j*w+1))))) < 1e-12 * 10**(m/20) for w, m in zip(j['omega_rad_s'], j['magnitude_db']))"

# A failing command writes nothing.
if "$locus" diskmargin "$loop" --skew nan --csv "$tmp/none.csv" >"$tmp/stdout" 2>"$tmp/stderr"; then
  fail "--skew nan accepted"
fi
[ -e "$tmp/none.csv" ] && fail "--skew nan left a file"
[ -s "$tmp/stdout" ] && fail "--skew nan printed to stdout"
grep -q -- "--skew" "$tmp/stderr" || fail "--skew nan: $(cat "$tmp/stderr")"

finish "closed_loop.sh"
