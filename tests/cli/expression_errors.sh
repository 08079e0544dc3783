#!/usr/bin/env bash
# `locus poles MODEL`: every bad expression exits 2 with a message naming its position (and a
# caret line), writes nothing to stdout; ("--" ends the options, so that "-s^2" is a MODEL); good expressions exit 0 with parseable JSON whose
# gain and delay are the values written in the expression.
# Usage: expression_errors.sh path/to/locus
set -u
locus="$1"
source "$(dirname "$0")/lib.sh"

# bad EXPRESSION POSITION [EXTRA-ARGS...]
bad() {
  local expr="$1" position="$2"
  shift 2
  "$locus" poles "$@" -- "$expr" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [[ $rc -ne 2 ]]; then
    fail "'$expr': exit $rc, expected 2"
  elif ! grep -q "position $position\b" "$tmp/err"; then
    fail "'$expr': stderr does not name position $position: $(cat "$tmp/err")"
  elif ! grep -q '^ *\^' "$tmp/err"; then
    fail "'$expr': no caret line on stderr: $(cat "$tmp/err")"
  elif [[ -s "$tmp/out" ]]; then
    fail "'$expr': wrote to stdout on error: $(cat "$tmp/out")"
  fi
}

# good EXPRESSION GAIN DELAY_S POLES ZEROS [EXTRA-ARGS...]: JSON parses, values match.
good() {
  local expr="$1" gain="$2" delay="$3" npoles="$4" nzeros="$5"
  shift 5
  "$locus" poles --json "$@" -- "$expr" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [[ $rc -ne 0 ]]; then
    fail "'$expr': exit $rc, expected 0: $(cat "$tmp/err")"
    return
  fi
  if ! python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
gain, delay, npoles, nzeros = float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
# A delay loop also says how the delay was taken ("exact" without --delay).
keys = {"gain", "delay_s", "poles", "zeros", "accuracy"} | ({"delay_model"} if delay > 0 else set())
assert set(d) == keys, d.keys()
assert delay == 0 or d["delay_model"] == "exact", d["delay_model"]
assert abs(d["gain"] - gain) <= 1e-15 * abs(gain), (d["gain"], gain)
assert d["delay_s"] == delay, (d["delay_s"], delay)
assert len(d["poles"]) == npoles and len(d["zeros"]) == nzeros, (len(d["poles"]), len(d["zeros"]))
for z in d["poles"] + d["zeros"]:
    assert set(z) == {"re", "im"}, z
' "$tmp/out" "$gain" "$delay" "$npoles" "$nzeros"; then
    fail "'$expr': JSON check failed: $(cat "$tmp/out")"
  fi
  # The human table runs too.
  "$locus" poles "$@" -- "$expr" >"$tmp/table" 2>"$tmp/err" || fail "'$expr': table exit $?"
}

# Unbalanced parentheses, trailing operators, truncated input.
bad '(s+1' 0
bad '1/(s*(s+0.25)' 2
bad 's+1)' 3
bad 's+' 1
bad '2*s/' 3
bad 's^' 1
bad '0.77*exp(-0.5*s' 8
bad '()' 0
bad '(s+1)(s+2)' 5
bad 's**2' 2
bad 's^2^3' 3
# Names.
bad 'K*s' 0
bad 'K*exp(-tau*s)' 0 --param tau=0.1
bad '1/(S+1)' 3
# Numbers.
bad '1e' 0
bad '1..2' 0
bad '2s' 0
bad '0x1.8' 0
bad 'nan' 0
bad 'inf' 0
bad '1e999' 0
bad 's+1e-400' 2
# Delays.
bad 'exp(s)' 4
bad 'exp(-s*s)' 4
bad 'exp(-s-1)' 4
bad '1/exp(-s)' 2
bad 'exp(-s)+1' 7
bad 'exp(-s)^-1' 0
# Powers and division.
bad 's^1.5' 2
bad 's^100000' 2
bad '0/0' 2
bad '1/0' 2
bad '1/(s-s)' 2
# Characters and emptiness.
bad 's@1' 1
bad 's+1,5' 3
bad $'s\xe2\x88\x921' 1
bad '' 0
bad '   ' 0

# Good forms: gain (lead N / lead D), delay, number of poles and zeros (with multiplicity).
good '0.167*(s+0.475)*(s^2+2*0.99*0.163*s+0.163^2)/(s*(s+0.25))' 0.167 0 2 3
good '0.77*exp(-0.5*s)/s' 0.77 0.5 1 0
good 'K*exp(-tau*s)/(s*(s+1))' 2.5 0.25 2 0 --param K=2.5 --param tau=1/4
good '1/(s*(s+1)^3)' 1 0 4 0
good '(s+1)^-2' 1 0 2 0
good '2/s/s' 2 0 2 0
good '-s^2' -1 0 0 2
good '0x1.8p1*exp(-0.1*s)*exp(-0.2*s)' 3 0.30000000000000004 0 0
good '100*(s+5)/(s*(s^2+14.14*s+100))*0.77*exp(-0.5*s)' 77 0.5 3 1

# A multiple pole is listed once in the table with its multiplicity, three times in JSON.
"$locus" poles '1/(s+1)^3' >"$tmp/table" 2>&1 || fail "multiplicity table: exit $?"
grep -Eq '^ +-1 +0 +1 +1 +3$' "$tmp/table" || fail "multiplicity 3 not in table: $(cat "$tmp/table")"

# A bad --param value is bad input too.
"$locus" poles 'K*s' --param 'K=1e' >/dev/null 2>"$tmp/err"
rc=$?
[[ $rc -eq 2 ]] || fail "--param K=1e: exit $rc, expected 2"
grep -q "position 0" "$tmp/err" || fail "--param K=1e: no position: $(cat "$tmp/err")"

finish expression_errors
