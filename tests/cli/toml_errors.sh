#!/usr/bin/env bash
# Every bad scenario in tests/data/bad/ gives exit 2 and names the file, the line and the key,
# for `locus run` and for a command that takes the file as its MODEL. Each file states what is
# expected in its first two lines: "# expect-line: N" (or "none": no line, e.g. a missing
# table) and "# expect-key: KEY" (or "none": a TOML syntax error has no key).
set -u
locus="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
data="${LOCUS_TEST_DATA_DIR:-$root/tests/data}/bad"
fail=0
count=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for f in "$data"/*.toml; do
  name=$(basename "$f")
  line=$(sed -n 's/^# expect-line: //p' "$f")
  key=$(sed -n 's/^# expect-key: //p' "$f")
  if [ -z "$line" ] || [ -z "$key" ]; then
    echo "FAIL: $name has no expect-line / expect-key header"; fail=$((fail + 1)); continue
  fi
  for cmd in run margins rlocus; do
    count=$((count + 1))
    "$locus" $cmd "$f" > "$tmp/out" 2> "$tmp/err"; rc=$?
    err=$(cat "$tmp/err")
    if [ $rc -ne 2 ]; then
      echo "FAIL: $cmd $name: exit $rc, expected 2: $err"; fail=$((fail + 1)); continue
    fi
    if [ "$line" != none ]; then
      if ! grep -qF "$name:$line:" "$tmp/err"; then
        echo "FAIL: $cmd $name: no '$name:$line:' in: $err"; fail=$((fail + 1))
      fi
    elif ! grep -qF "$name" "$tmp/err"; then
      echo "FAIL: $cmd $name: the file is not named in: $err"; fail=$((fail + 1))
    fi
    if [ "$key" != none ] && ! grep -qF "key '$key'" "$tmp/err"; then
      echo "FAIL: $cmd $name: no key '$key' in: $err"; fail=$((fail + 1))
    fi
    if [ -s "$tmp/out" ]; then
      echo "FAIL: $cmd $name: printed to stdout: $(cat "$tmp/out")"; fail=$((fail + 1))
    fi
  done
done
if [ $count -lt 30 ]; then echo "FAIL: only $count checks ran (bad files missing?)"; fail=$((fail + 1)); fi
if [ $fail -ne 0 ]; then echo "$fail failure(s)"; exit 1; fi
echo "toml_errors: $count checks passed"
