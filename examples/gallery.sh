#!/usr/bin/env bash
# The README's figures (docs/images/), every one drawn by the locus command from a file in this
# folder, so that the images show what a user gets:
#
#     examples/gallery.sh [LOCUS [DIR]]     (defaults: build/dev/bin/locus, docs/images)
#
#   bode.png               margins (Bode with the headline margins) of tracking-loop.toml, exact delay
#   rlocus.png             exact-delay root locus of tracking-loop.toml, its [2/2] Pade locus dashed
#   nyquist.png            Nyquist of lag-loop.toml: the whole curve, an inset around -1
#   nichols.png            Nichols of lag-loop.toml with its M contours
#   time.png               closed-loop step response of tracking-loop.toml, exact delay
#   manipulator-study.png  locus sweep of manipulator-study.toml over T1 (its comment's command)
#
# Each command runs from the repository's root, so the titles name examples/FILE. Exit status:
# the first failing command's (its message on stderr); files already written stay.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
locus="${1:-$root/build/dev/bin/locus}"
out="${2:-$root/docs/images}"
[[ "$locus" == */* ]] && locus="$(cd "$(dirname "$locus")" && pwd)/$(basename "$locus")"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
cd "$root"

draw() {  # draw FILE COMMAND ARGS...: locus COMMAND ARGS... --plot DIR/FILE, its report dropped
  local file="$1"
  shift
  echo "locus $* --plot $file"
  "$locus" "$@" --plot "$out/$file" > /dev/null
}

draw bode.png margins examples/tracking-loop.toml --delay exact --range 0.01:100
draw rlocus.png rlocus examples/tracking-loop.toml --delay exact --compare-pade 2
draw nyquist.png nyquist examples/lag-loop.toml
draw nichols.png nichols examples/lag-loop.toml
draw time.png step examples/tracking-loop.toml --delay exact --closed-loop --time 8
draw manipulator-study.png sweep examples/manipulator-study.toml --param T1=5:0.2:49 \
  --measure phase_margin_deg,crossover_rad_s,jw_crossing,inner_real_root --no-progress
