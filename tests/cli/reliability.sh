#!/usr/bin/env bash
# Reliability, round two (issue 24), what the bad-input catalogue cannot see:
#   * all or nothing across outputs: `run` whose second [[plot]] is a directory leaves no first
#     plot; two [[plot]] on one file are refused; `margins --csv --plot DIR` leaves no CSV and
#     an existing CSV untouched;
#   * special files: a FIFO with no writer is refused at once, not read (no hang);
#   * a range whose end is a j omega axis pole says what the curve covers.
# Usage: reliability.sh path/to/locus
set -u
locus="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
data="${LOCUS_TEST_DATA_DIR:-$root/tests/data}/bad"
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset DISPLAY WAYLAND_DISPLAY
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }

# --- run: the second plot is a directory -> no plot at all ---------------------------------------
mkdir -p "$tmp/run1/a_directory.png"
cp "$data/scenario/plot_second_is_directory.toml" "$tmp/run1/"
"$locus" run "$tmp/run1/plot_second_is_directory.toml" >"$tmp/o" 2>"$tmp/e"
rc=$?
[ $rc -eq 2 ] || bad "run, second plot a directory: exit $rc: $(cat "$tmp/e")"
grep -q "a_directory.png: is a directory" "$tmp/e" || bad "run, second plot a directory: $(cat "$tmp/e")"
left="$(cd "$tmp/run1" && ls -A | grep -v '^plot_second_is_directory.toml$\|^a_directory.png$')"
[ -z "$left" ] || bad "run left files behind after failing: $left"

# --- run: two plots on one file -> refused, nothing written --------------------------------------
mkdir -p "$tmp/run2"
cp "$data/scenario/plot_same_file.toml" "$tmp/run2/"
"$locus" run "$tmp/run2/plot_same_file.toml" >"$tmp/o" 2>"$tmp/e"
rc=$?
[ $rc -eq 2 ] || bad "run, two plots on one file: exit $rc: $(cat "$tmp/e")"
grep -q "same-plot.png: two outputs of this command name one file" "$tmp/e" ||
  bad "run, two plots on one file: $(cat "$tmp/e")"
[ "$(ls -A "$tmp/run2")" = "plot_same_file.toml" ] || bad "run, two plots: left $(ls -A "$tmp/run2")"

# --- margins --csv --plot DIR: no CSV, an existing CSV unchanged ---------------------------------
mkdir -p "$tmp/m" "$tmp/m/plot.png"
"$locus" margins --csv "$tmp/m/m.csv" --plot "$tmp/m/plot.png" -- '1/(s*(s+1))' >"$tmp/o" 2>"$tmp/e"
rc=$?
[ $rc -eq 2 ] || bad "margins --plot DIR: exit $rc"
[ ! -e "$tmp/m/m.csv" ] || bad "margins --plot DIR left m.csv"
echo "previous" >"$tmp/m/m.csv"
"$locus" margins --csv "$tmp/m/m.csv" --plot "$tmp/m/plot.png" -- '1/(s*(s+1))' >"$tmp/o" 2>"$tmp/e"
[ "$(cat "$tmp/m/m.csv")" = "previous" ] || bad "margins --plot DIR changed an existing m.csv"
[ "$(ls -A "$tmp/m" | sort | tr '\n' ' ')" = "m.csv plot.png " ] || bad "margins left $(ls -A "$tmp/m")"

# --- a FIFO with no writer: refused at once ------------------------------------------------------
mkfifo "$tmp/f.toml" "$tmp/f.csv"
for cmd in "margins $tmp/f.toml" "rlocus $tmp/f.toml" "run $tmp/f.toml" "merge $tmp/f.csv" \
           "simulate --quiet --forcing-csv $tmp/f.csv --time 5 --warmup 1 hess-row6"; do
  start=$(date +%s)
  timeout 20 $locus $cmd >"$tmp/o" 2>"$tmp/e"
  rc=$?
  [ $rc -eq 2 ] || bad "$cmd: exit $rc (124: it blocked on the FIFO)"
  grep -q "is a FIFO, not a regular file" "$tmp/e" || bad "$cmd: $(cat "$tmp/e")"
  [ $(( $(date +%s) - start )) -le 10 ] || bad "$cmd took more than 10 s"
done

# --- bode --range whose lower end is a j omega axis pole ------------------------------------------
"$locus" bode --range 1:2 --csv "$tmp/b.csv" -- '1/(s^2+1)' >"$tmp/o" 2>"$tmp/e"
rc=$?
[ $rc -eq 0 ] || bad "bode --range 1:2 of 1/(s^2+1): exit $rc: $(cat "$tmp/e")"
grep -q "the range's lower end 1 rad/s is a pole on the j omega axis" "$tmp/e" ||
  bad "bode --range 1:2 does not say its lower end is an axis pole: $(cat "$tmp/e")"
first=$(sed -n 2p "$tmp/b.csv" | cut -d, -f1)
first10=$(/usr/bin/python3 -c "import sys; print('%.10g' % float(sys.argv[1]))" "$first")
grep -q "the curve runs from $first10 to 2 rad/s" "$tmp/e" ||
  bad "bode --range 1:2: the note does not name the first point $first: $(cat "$tmp/e")"

if [ $fail -ne 0 ]; then
  echo "$fail failure(s)"
  exit 1
fi
echo "reliability: all passed"
