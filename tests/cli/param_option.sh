#!/usr/bin/env bash
# -p/--param on every command that takes a MODEL: values reach the model, bad assignments exit 2.
# Closed form: K e^(-tau s)/s has PM = 90 - K tau 180/pi deg at omega = K.
set -u
locus="$1"
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; fi; }

pm=$("$locus" margins 'K*exp(-tau*s)/s' -p K=0.5 -p tau=0.2 --json |
     /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["phase_margin_deg"])')
check "margins -p gives PM = 90 - K tau 180/pi" \
  "/usr/bin/python3 -c 'import math,sys; sys.exit(abs($pm - (90 - 0.1*180/math.pi)) > 1e-9)'"

for cmd in bode nyquist nichols; do
  out=$("$locus" $cmd 'K/(s+a)' -p K=2 -p a=1 --json 2>/dev/null)
  check "$cmd accepts -p" "[ -n \"\$out\" ]"
done
first=$("$locus" bode 'K/(s+a)' -p K=2 -p a=1 --range 0.001:0.002 --points 2 | sed -n 2p | cut -d, -f2)
check "bode -p: |L(j0.001)| = 20 log10(2) dB" \
  "/usr/bin/python3 -c 'import math,sys; sys.exit(abs($first - 20*math.log10(2/math.hypot(1,0.001))) > 1e-9)'"

for cmd in margins bode nyquist nichols rlocus poles; do
  "$locus" $cmd 'K/s' -p K >/dev/null 2>err.txt
  rc=$?
  check "$cmd -p K: exit 2 (got $rc)" "[ $rc -eq 2 ]"
  check "$cmd -p K: message names --param" "grep -q -- '--param' err.txt"
  "$locus" $cmd 'K/s' -p K=s >/dev/null 2>err.txt
  rc=$?
  check "$cmd -p K=s: exit 2 (got $rc)" "[ $rc -eq 2 ]"
  check "$cmd -p K=s: message says constant" "grep -q 'constant' err.txt"
done
rm -f err.txt
exit $fail
