#!/usr/bin/env bash
# One vocabulary: every subcommand's help names option values as a person would (FILE, N, LO:HI,
# never CLI11's TEXT/INT/FLOAT or a doubled FILE:FILE); MATLAB's margin and allmargin run
# margins; a mistyped subcommand is named, with the nearest one suggested, and exits 2.
set -u
locus="$1"
fail=0
check() { if ! eval "$1"; then echo "FAILED: $2"; fail=1; fi; }

commands=$("$locus" --help | awk '/^Subcommands:/{p=1; next} p && NF {sub(",", "", $1); print $1}')
check '[ $(wc -w <<<"$commands") -ge 10 ]' "locus --help lists the subcommands ($commands)"
for c in $commands; do
  help=$("$locus" "$c" --help)
  check '[ $? -eq 0 ]' "$c --help exits 0"
  bad=$(grep -E '^ +(-|[A-Z])' <<<"$help" | grep -oE ' (TEXT|INT|UINT|FLOAT|BOOLEAN)( |$)|([A-Z]+):\3' || true)
  check '[ -z "$bad" ]' "$c --help names its values ($bad)"
done
# A description does not repeat its option's placeholder ("--range LO:HI  WMIN:WMAX in rad/s").
for c in $commands; do
  repeated=$("$locus" "$c" --help | /usr/bin/python3 -c '
import re, sys
lines = sys.stdin.read().splitlines()
for i, line in enumerate(lines):
    if re.match(r"^ +-\S+ \S+$", line) and i + 1 < len(lines):
        line += "  " + lines[i + 1].strip()  # a long placeholder: the description wraps
    m = re.match(r"^ +(-\S+) (\S+)(?: \.\.\.)? {2,}(\S+)", line.rstrip())
    if m and re.match(r"^[A-Z][A-Z0-9_]*[=:,/|(]", m.group(3)) and m.group(3)[:2] != "MODEL":
        print(m.group(1), m.group(3))
')
  check '[ -z "$repeated" ]' "$c --help: a description starts with a placeholder ($repeated)"
done
plot_help=$("$locus" bode --help)
check 'grep -qE -- "--plot FILE +" <<<"$plot_help"' "bode --help: --plot FILE"
check 'grep -qE -- "--range LO:HI +" <<<"$plot_help"' "bode --help: --range LO:HI"
check 'grep -qE -- "-p,--param NAME=VALUE \.\.\. +" <<<"$plot_help"' "bode --help: -p NAME=VALUE ..."
check 'grep -qE -- "--delay exact\|pade:N +" <<<"$plot_help"' "bode --help: --delay exact|pade:N"
check 'grep -qE "^  MODEL REQUIRED +" <<<"$plot_help"' "bode --help: MODEL REQUIRED"
# Flags take no value: no placeholder after them.
for flag in '-h,--help' '--show' '--json' '--closed-loop' '--sensitivity'; do
  check '! grep -qE -- "^ +$flag [A-Z]" <<<"$plot_help"' "bode --help: $flag is a flag, shown without a value"
done

# --delay exact|pade:N on the commands that take the loop as it is, as on the frequency commands.
for c in poles pzmap damp step impulse lsim; do
  check 'grep -qE -- "--delay exact\|pade:N +" <<<"$("$locus" "$c" --help)"' "$c --help: --delay exact|pade:N"
done
# [2/2] Pade of exp(-0.5 s) = (s^2 - 12 s + 48)/(s^2 + 12 s + 48): zeros 6 +- j 2 sqrt(3).
zeros=$("$locus" poles --json --delay pade:2 -- 'exp(-0.5*s)/(s+1)' |
  python3 -c 'import json, sys; j = json.load(sys.stdin); assert j["delay_model"] == "pade:2"
z = sorted((w["re"], w["im"]) for w in j["zeros"]); import math
assert len(z) == 2 and all(abs(r - 6) < 1e-12 and abs(abs(i) - 2 * math.sqrt(3)) < 1e-12 for r, i in z), z
print("ok")')
check '[ "$zeros" = ok ]' "poles --delay pade:2: the zeros of the [2/2] Pade approximant ($zeros)"
# damp --closed-loop with [1/1]: (s + 1)(1 + s/4) + 1 - s/4 = (s^2 + 4 s + 8)/4, poles -2 +- 2j.
damp=$("$locus" damp --closed-loop --delay pade:1 -- 'exp(-0.5*s)/(s+1)')
check 'grep -qE "^  -2 \+ 2j " <<<"$damp" && grep -qE "^  -2 - 2j " <<<"$damp"' "damp --delay pade:1: -2 +- 2j ($damp)"
step_exact=$("$locus" step -- 'exp(-0.5*s)/(s+1)')
check 'grep -q "shifted by the delay" <<<"$step_exact"' "step: the exact delay by default"

model='2*exp(-0.3*s)/(s*(s+1))'
want=$("$locus" margins --json -- "$model")
for alias in margin allmargin; do
  got=$("$locus" "$alias" --json -- "$model")
  check '[ $? -eq 0 ] && [ "$got" = "$want" ]' "$alias is margins"
done

err=$("$locus" rootlocus -- "$model" 2>&1 >/dev/null)
rc=$?
check '[ $rc -eq 2 ]' "unknown command exits 2 (got $rc)"
check 'grep -q "unknown command '"'"'rootlocus'"'"'" <<<"$err"' "names the unknown command ($err)"
check 'grep -q "did you mean '"'"'rlocus'"'"'" <<<"$err"' "suggests rlocus ($err)"
err=$("$locus" bod 2>&1 >/dev/null)
check 'grep -q "did you mean '"'"'bode'"'"'" <<<"$err"' "bod: suggests bode ($err)"
err=$("$locus" zzzzzzzzzz 2>&1 >/dev/null)
rc=$?
check '[ $rc -eq 2 ] && ! grep -q "did you mean" <<<"$err"' "no suggestion for a word far from every name ($err)"
exit $fail
