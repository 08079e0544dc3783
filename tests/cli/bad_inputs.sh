#!/usr/bin/env bash
# The catalogue of bad inputs (tests/data/bad/cases.tsv): every case runs `locus ARGS` with
# $DATA = tests/data/bad and $OUT = an empty folder, within 60 s (20 s for an id hang-*: an input
# that once hung), and checks
#   * the exit code of the manifest (2 for bad input; 0 where the answer is a row with an error);
#   * exit 2: every expected text is on stderr (the input, the position / file:line / key and
#     the reason), stderr starts with a "locus: error:" line or CLI11's option message, nothing
#     is on stdout, and nothing is left in $OUT (no csv/json/png, not even a temporary file);
#   * exit 0: every expected text is in what the command wrote ($OUT files and stdout);
# and that every subcommand of `locus --help` has at least one case.
# Usage: bad_inputs.sh path/to/locus [MANIFEST]
set -u
locus="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
DATA="${LOCUS_TEST_DATA_DIR:-$root/tests/data}/bad"
manifest="${2:-$DATA/cases.tsv}"  # a second argument: another manifest (e.g. cases being written)
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
count=0
declare -A covered=()

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

while IFS=$'\t' read -r id want args expects; do
  [[ -z "$id" || "$id" == \#* ]] && continue
  count=$((count + 1))
  OUT="$tmp/out-$count"
  mkdir -p "$OUT"
  covered[${args%% *}]=1
  # A case named hang-* is an input that once hung: it must answer within 20 s (sanitizers
  # included), the others within 60 s.
  bound=60
  [[ "$id" == hang-* ]] && bound=20
  # $DATA and $OUT in ARGS are expanded here; the rest are shell words as written.
  (cd "$tmp" && eval "timeout $bound \"\$locus\" $args") >"$tmp/stdout" 2>"$tmp/stderr" </dev/null
  rc=$?
  err="$(cat "$tmp/stderr")"
  if [[ $rc -eq 124 ]]; then
    fail "$id: no answer within $bound s"
    continue
  fi
  if [[ $rc -ne $want ]]; then
    fail "$id: exit $rc, expected $want: $(head -c 600 "$tmp/stderr")"
    continue
  fi
  if [[ $want -eq 0 ]]; then
    written="$(cat "$tmp/stdout" "$OUT"/* 2>/dev/null)"
  else
    written="$err"
    if [[ -s "$tmp/stdout" ]]; then
      fail "$id: printed to stdout on error: $(head -c 300 "$tmp/stdout")"
    fi
    left="$(ls -A "$OUT")"
    if [[ -n "$left" ]]; then
      fail "$id: left files behind: $left"
    fi
    if ! grep -qE '^(locus: error: |--|The following argument|[A-Za-z].*: )' "$tmp/stderr"; then
      fail "$id: no error line on stderr: $err"
    fi
  fi
  IFS=$'\t' read -r -a texts <<<"$expects"
  if [[ ${#texts[@]} -eq 0 ]]; then
    fail "$id: the manifest gives no expected text"
  fi
  for text in "${texts[@]}"; do
    if [[ "$written" != *"$text"* ]]; then
      fail "$id: '$text' not in: $(head -c 600 <<<"$written")"
    fi
  done
  rm -rf "$OUT"
done <"$manifest"

# Every subcommand listed by `locus --help` has cases.
commands="$("$locus" --help | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && NF {sub(",", "", $1); print $1}')"
[[ -n "$commands" ]] || fail "no subcommands in locus --help"
for c in $commands; do
  [[ -n "${covered[$c]:-}" ]] || fail "subcommand '$c' has no case in cases.tsv"
done
if [[ $count -lt 250 ]]; then fail "only $count cases ran (manifest missing lines?)"; fi

if [[ $failures -ne 0 ]]; then
  echo "$failures failure(s) in $count cases"
  exit 1
fi
echo "bad_inputs: $count cases passed, every subcommand covered"
