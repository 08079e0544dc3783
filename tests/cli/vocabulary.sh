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
plot_help=$("$locus" bode --help)
check 'grep -qE -- "--plot FILE +" <<<"$plot_help"' "bode --help: --plot FILE"
check 'grep -qE -- "--range LO:HI +" <<<"$plot_help"' "bode --help: --range LO:HI"
check 'grep -qE -- "-p,--param NAME=VALUE \.\.\. +" <<<"$plot_help"' "bode --help: -p NAME=VALUE ..."
check 'grep -qE -- "--delay exact\|pade:N +" <<<"$plot_help"' "bode --help: --delay exact|pade:N"
check 'grep -qE "^  MODEL REQUIRED +" <<<"$plot_help"' "bode --help: MODEL REQUIRED"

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
