#!/usr/bin/env bash
# --json on the commands that print a table of poles or a time response (damp, pzmap, step,
# impulse, lsim): bare --json prints the JSON on stdout, as every command's --json does;
# --json=FILE writes the same JSON to FILE and prints the table. Values against closed forms.
# `--json FILE` (a space) is refused with a hint, and a failing command writes no JSON file.
set -u
locus="$1"
source "$(dirname "$0")/lib.sh"

json_stdout() {  # NAME ARGS...: the JSON on stdout into $tmp/out, nothing else there
  local name="$1"
  shift
  local rc=0
  "$locus" "$@" >"$tmp/out" 2>"$tmp/err" || rc=$?
  [[ $rc -eq 0 ]] || fail "$name: exit $rc ($(head -c 300 "$tmp/err"))"
}

# damp of 1/(s^2 + s + 1): the pair -1/2 +- j sqrt(3)/2, zeta = 1/2, wn = 1.
json_stdout damp damp --json '1/(s^2+s+1)'
check damp 'len(j["poles"]) == 2 and all(abs(p["zeta"] - 0.5) < 1e-12 and abs(p["wn_rad_s"] - 1) < 1e-12 for p in j["poles"])'
# pzmap at K = 3 of 1/(s (s + 4)): s^2 + 4 s + 3 = (s + 1)(s + 3).
json_stdout pzmap pzmap --json --gain 3 '1/(s*(s+4))'
check pzmap 'sorted(round(p["re"], 12) for p in j["closed_loop"]["poles"]) == [-3.0, -1.0] and len(j["poles"]) == 2'
# Closed-loop step of 1/(s + 1): y = (1 - e^(-2t))/2, steady state 1/2.
json_stdout step step --closed-loop --time 3 --json '1/(s+1)'
check step 'abs(j["info"]["steady_state"] - 0.5) < 1e-12 and all(abs(y - 0.5 * (1 - math.exp(-2 * t))) < 1e-9 for t, y in zip(j["time_s"], j["response"]))'
# Impulse of 1/(s + 2): y = e^(-2t).
json_stdout impulse impulse --time 2 --json '1/(s+2)'
check impulse 'all(abs(y - math.exp(-2 * t)) < 1e-9 for t, y in zip(j["time_s"], j["response"]))'
# lsim of 1/(s + 1) with u = t (first-order hold is exact for a ramp): y = t - 1 + e^(-t).
printf 'time_s,u\n0,0\n0.5,0.5\n1,1\n1.5,1.5\n2,2\n' >"$tmp/ramp.csv"
json_stdout lsim lsim --input "$tmp/ramp.csv" --json '1/(s+1)'
check lsim 'all(abs(y - (t - 1 + math.exp(-t))) < 1e-9 for t, y in zip(j["time_s"], j["response"]))'

# --json=FILE: the same JSON in the file, the table on stdout.
"$locus" step --closed-loop --time 3 --json '1/(s+1)' >"$tmp/stdout.json"
"$locus" step --closed-loop --time 3 --json="$tmp/file.json" '1/(s+1)' >"$tmp/table" 2>"$tmp/err" ||
  fail "step --json=FILE: exit $? ($(cat "$tmp/err"))"
cmp -s "$tmp/stdout.json" "$tmp/file.json" || fail "step: --json=FILE differs from --json"
grep -q "^steady_state " "$tmp/table" || fail "step --json=FILE: no table on stdout"
grep -q "^wrote .*file.json" "$tmp/table" || fail "step --json=FILE: no 'wrote' line"
for c in damp pzmap; do
  "$locus" "$c" --json '1/(s^2+s+1)' >"$tmp/a.json"
  "$locus" "$c" --json="$tmp/b.json" '1/(s^2+s+1)' >"$tmp/table" || fail "$c --json=FILE: exit $?"
  cmp -s "$tmp/a.json" "$tmp/b.json" || fail "$c: --json=FILE differs from --json"
  grep -q "^wrote .*b.json" "$tmp/table" || fail "$c --json=FILE: no 'wrote' line"
done

# `--json FILE` with a space: the FILE would be the MODEL; refused, with the hint.
rc=0
"$locus" step --json "$tmp/space.json" '1/(s+1)' >/dev/null 2>"$tmp/err" || rc=$?
[[ $rc -eq 2 ]] || fail "step --json FILE: exit $rc, want 2"
grep -q -- "--json takes its file after '=': --json=$tmp/space.json" "$tmp/err" ||
  fail "step --json FILE: no hint ($(cat "$tmp/err"))"
[[ ! -e "$tmp/space.json" ]] || fail "step --json FILE: a file was written"
# A command whose --json only prints: --json=FILE refused, with the hint.
rc=0
"$locus" margins --json="$tmp/m.json" '1/(s*(s+1))' >/dev/null 2>"$tmp/err" || rc=$?
[[ $rc -eq 2 ]] || fail "margins --json=FILE: exit $rc, want 2"
grep -q "prints on stdout and takes no file" "$tmp/err" || fail "margins --json=FILE: no hint ($(cat "$tmp/err"))"
# Another parse error beside a good --json=FILE gets no --json hint.
rc=0
"$locus" step --json="$tmp/ok.json" --bogus '1/(s+1)' >/dev/null 2>"$tmp/err" || rc=$?
[[ $rc -eq 2 ]] || fail "step --bogus: exit $rc, want 2"
grep -q -- "--bogus" "$tmp/err" || fail "step --bogus: the option is not named ($(cat "$tmp/err"))"
! grep -q "takes no file\|takes its file" "$tmp/err" || fail "step --bogus: a wrong --json hint ($(cat "$tmp/err"))"
# A failing command leaves no JSON file.
rc=0
"$locus" step --time -1 --json="$tmp/bad.json" '1/(s+1)' >/dev/null 2>&1 || rc=$?
[[ $rc -eq 2 && ! -e "$tmp/bad.json" ]] || fail "step --time -1 --json=FILE: exit $rc, file $(ls "$tmp")"

# Every command's help shows --json without a value, or as --json[=FILE].
for c in $("$locus" --help | awk '/^Subcommands:/{p=1; next} p && NF {sub(",", "", $1); print $1}'); do
  line=$("$locus" "$c" --help | grep -E -- "^ +--json" || true)
  [[ -z "$line" ]] && continue
  grep -qE -- "^ +--json(\[=FILE\])? {2,}" <<<"$line" || fail "$c --help: --json shown as '$line'"
done

finish json_outputs
