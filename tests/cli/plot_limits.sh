#!/usr/bin/env bash
# --xlim LO:HI and --ylim LO:HI on every plotting command (each subcommand of `locus --help`
# whose help has --plot FILE): the help names the command's own axes; a bad range is exit 2
# with a "locus: error:" naming the option and the command's help, and no file written; and the
# limits become the plot's view (tick labels that only that view has: 1.3..1.4 gives a tick
# "1.35", -37.5..-12.5 a tick "-35", a Nichols phase view -300..-250 deg the tick "-270").
set -u
locus="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
source "$root/tests/cli/lib.sh"
unset DISPLAY WAYLAND_DISPLAY

commands=$("$locus" --help | awk '/^Subcommands:/{p=1; next} p && NF {sub(",", "", $1); print $1}')
plotting=""
for c in $commands; do
  help=$("$locus" "$c" --help)
  grep -qE -- '--plot FILE +' <<<"$help" || continue
  plotting="$plotting $c"
  grep -qE -- '--xlim LO:HI +The plot' <<<"$help" || fail "$c --help: no --xlim LO:HI"
  grep -qE -- '--ylim LO:HI +The plot' <<<"$help" || fail "$c --help: no --ylim LO:HI"
  # The command's own axes, not the list of every kind of figure.
  ! grep -q -- '(Bode), real part (Nyquist' <<<"$help" || fail "$c --help: --xlim names no axis of its own"
done
for want in pzmap margins bode nyquist diskmargin nichols rlocus step impulse lsim sweep simulate measure; do
  grep -qw "$want" <<<"$plotting" || fail "$want is not among the plotting commands ($plotting)"
done

loop='4*exp(-0.3*s)/(s*(s+2))'
"$py" -c "print('time_s,u'); [print(f'{i * 0.05:.2f},1') for i in range(101)]" > "$tmp/u.csv"
# args COMMAND: the command's arguments, its plot aside.
args() {
  case "$1" in
    pzmap | rlocus | margins | bode | diskmargin | nyquist | nichols) echo "$loop" ;;
    step | impulse) echo "$loop --closed-loop --gain 0.5 --time 4" ;;
    lsim) echo "$loop --closed-loop --gain 0.5 --input $tmp/u.csv" ;;
    sweep) echo "K*exp(-0.3*s)/(s*(s+2)) -p K=1:2:3 --measure gain_margin --no-progress" ;;
    simulate | measure) echo "hess-row6 --time 20 --warmup 5 --quiet" ;;
  esac
}
for c in $plotting; do
  # shellcheck disable=SC2046
  "$locus" "$c" $(args "$c") --xlim 2:1 --plot "$tmp/bad.svg" > /dev/null 2> "$tmp/err"
  rc=$?
  [[ $rc -eq 2 ]] || fail "$c --xlim 2:1: exit $rc, not 2"
  grep -q -- "^locus: error: --xlim: '2:1': LO must be below HI (locus $c --help lists the options)$" "$tmp/err" ||
    fail "$c --xlim 2:1: not a locus error naming --xlim and the command's help ($(cat "$tmp/err"))"
  [[ ! -e "$tmp/bad.svg" ]] || fail "$c --xlim 2:1 left a plot file"
  rm -f "$tmp/bad.svg"
done

# ticks FILE: the SVG's text elements, one a line, U+2212 written as '-'.
ticks() { "$py" "$root/plots/tests/svg_check.py" "$1" | sed -n 's/^TEXT\t//p' | sed 's/\xe2\x88\x92/-/g; s/^ *//'; }
# The horizontal view of the linear-x figures, the vertical one of every figure but the s-plane
# and Nyquist ones (equal scales there: plots/tests/plot_spec_test.cpp checks those views) and
# simulate's (the time plot of step and lsim, but 20000 samples a signal: seconds to draw). One
# command per code path: bode is margins', impulse step's (frequency_command, time_response_cli).
for c in nichols step lsim sweep; do
  lim=1.3:1.4 tick=1.35
  [[ $c == nichols ]] && lim=-300:-250 tick=-270
  "$locus" "$c" $(args "$c") --xlim "$lim" --plot "$tmp/x_$c.svg" > /dev/null 2> "$tmp/err" ||
    { fail "$c --xlim $lim: $(cat "$tmp/err")"; continue; }
  ticks "$tmp/x_$c.svg" | grep -qx -- "$tick" || fail "$c --xlim $lim: no tick $tick ($(ticks "$tmp/x_$c.svg" | tr '\n' ' '))"
done
for c in margins diskmargin nichols step lsim sweep measure; do
  "$locus" "$c" $(args "$c") --ylim -37.5:-12.5 --plot "$tmp/y_$c.svg" > /dev/null 2> "$tmp/err" ||
    { fail "$c --ylim -37.5:-12.5: $(cat "$tmp/err")"; continue; }
  ticks "$tmp/y_$c.svg" | grep -qx -- '-35' || fail "$c --ylim -37.5:-12.5: no tick -35 ($(ticks "$tmp/y_$c.svg" | tr '\n' ' '))"
done
# The time plots are titled as the frequency plots: what, the model (a scenario's description),
# the loop and the delay model.
ticks "$tmp/x_step.svg" | grep -qxF 'Step response: 4*exp(-0.3*s)/(s*(s+2)), closed loop, exact delay' ||
  fail "step plot title ($(ticks "$tmp/x_step.svg" | tail -1))"
finish plot_limits
