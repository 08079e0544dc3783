#!/usr/bin/env bash
# -p NAME=VALUE fixes a value in every command that reads a model (param_option.sh checks the
# numbers for the frequency commands and rlocus): each subcommand of `locus --help` whose help has
# -p,--param runs with -p, and two values give two different results, so the value is used.
set -u
locus="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
source "$root/tests/cli/lib.sh"

"$py" -c "print('time_s,u'); [print(f'{i * 0.05:.2f},1') for i in range(41)]" > "$tmp/u.csv"
loop='K*exp(-tau*s)/(s*(s+2))'
# args COMMAND VALUE: the command's arguments with K (or the pilot's K_e) set to VALUE.
args() {
  case "$1" in
    margins | bode | nyquist | nichols | diskmargin | rlocus | pzmap | poles)
      echo "$loop -p tau=0.3 -p K=$2" ;;
    damp) echo "$loop -p tau=0.3 -p K=$2 --closed-loop --delay pade:2" ;;
    step | impulse) echo "$loop -p tau=0.3 -p K=$2 --closed-loop --time 2" ;;
    lsim) echo "$loop -p tau=0.3 -p K=$2 --closed-loop --input $tmp/u.csv" ;;
    run) echo "$root/examples/tracking-loop.toml -p K=$2" ;;
    sweep) echo "$loop -p tau=0.2:0.3:2 -p K=$2 --measure phase_margin_deg --no-progress" ;;
    solve) echo "$loop -p K=$2 --find tau --such-that phase_margin_deg=30 --bracket 0.01:5" ;;
    simulate | measure) echo "hess-row6 -p K_e=$2 --time 20 --warmup 5 --quiet" ;;
    *) echo "UNTESTED" ;;
  esac
}
commands=$("$locus" --help | awk '/^Subcommands:/{p=1; next} p && NF {sub(",", "", $1); print $1}')
n=0
for c in $commands; do
  grep -qE -- '-p,--param NAME=' <<<"$("$locus" "$c" --help)" || continue
  n=$((n + 1))
  [[ "$(args "$c" 1)" != UNTESTED ]] || { fail "$c takes -p but this test has no case for it"; continue; }
  # shellcheck disable=SC2046
  a=$("$locus" "$c" $(args "$c" 0.5) 2> "$tmp/err") || { fail "$c -p K=0.5: $(cat "$tmp/err")"; continue; }
  # shellcheck disable=SC2046
  b=$("$locus" "$c" $(args "$c" 0.7) 2> "$tmp/err") || { fail "$c -p K=0.7: $(cat "$tmp/err")"; continue; }
  [[ "$a" != "$b" ]] || fail "$c: -p K=0.5 and -p K=0.7 give the same output"
done
[[ $n -ge 17 ]] || fail "only $n commands take -p (want every command that reads a model)"
finish param_everywhere
