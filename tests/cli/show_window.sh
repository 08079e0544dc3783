#!/usr/bin/env bash
# --show on every command that draws: without a display the command still succeeds, writes any
# --plot file, and says in a note why no window opened. (Whether a window really opens needs a
# display and a gnuplot with a window terminal; plots/tests/render_test.cpp covers the notices.)
set -u
locus="$1"
source "$(dirname "$0")/lib.sh"
unset DISPLAY WAYLAND_DISPLAY

run_show() {  # NAME ARGS...: exit 0, the "no display" note, nothing on stderr besides notes
  local name="$1"
  shift
  local rc=0
  "$locus" "$@" >"$tmp/stdout" 2>"$tmp/stderr" || rc=$?
  if [[ $rc -ne 0 ]]; then
    fail "$name: exit $rc ($(head -c 300 "$tmp/stderr"))"
    return
  fi
  grep -q "locus: note: no display (DISPLAY is not set)" "$tmp/stderr" ||
    fail "$name: no 'no display' note ($(head -c 300 "$tmp/stderr"))"
  if grep -v "^locus: note:" "$tmp/stderr" | grep -q .; then
    fail "$name: unexpected stderr: $(head -c 300 "$tmp/stderr")"
  fi
}

m='1/(s*(s+1)*(s+2))'
run_show margins margins --show "$m"
run_show bode bode --show "$m"
run_show nyquist nyquist --show "$m"
run_show nichols nichols --show "$m"
run_show pzmap pzmap --show "$m"
run_show rlocus rlocus --show "$m"
run_show step step --closed-loop --show "$m"
run_show impulse impulse --closed-loop --show "$m"
printf 'time_s,u\n0,0\n1,1\n2,1\n' >"$tmp/u.csv"
run_show lsim lsim --input "$tmp/u.csv" --show '1/(s+1)'
run_show diskmargin diskmargin --show "$m"
run_show sweep sweep --no-progress -p K=1:2:3 --show 'K/(s*(s+1)*(s+2))'

# With --plot, the file is written as well; the sweep's and diskmargin's line plots too.
run_show sweep-plot sweep --no-progress -p K=1:2:3 --measure phase_margin_deg --plot "$tmp/sweep.png" --show \
  'K/(s*(s+1)*(s+2))'
[[ -s "$tmp/sweep.png" ]] || fail "sweep --plot --show: no $tmp/sweep.png"
grep -q "^K,phase_margin_deg" "$tmp/stdout" || fail "sweep --plot --show: no CSV on stdout"
run_show diskmargin-plot diskmargin --plot "$tmp/dm.svg" --show "$m"
grep -q "</svg>" "$tmp/dm.svg" || fail "diskmargin --plot --show: no $tmp/dm.svg"

finish show_window
