# Shared by the tests/cli scripts: source it after `locus="$1"`.
#   fail MESSAGE        counts a failure and prints it
#   check NAME EXPR     a Python expression over `j`, the JSON in $tmp/out (json, math imported)
#   finish NAME         prints the count and exits 1 after a failure, else "NAME: all passed"
# Sets py (Debian's python3), failures and tmp (a folder removed on exit).
py=/usr/bin/python3
failures=0
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

check() {
  local name="$1" expr="$2"
  if ! "$py" -c "
import json, math, sys
j = json.load(open('$tmp/out'))
sys.exit(0 if ($expr) else 1)
" 2>"$tmp/pyerr"; then
    fail "$name: $expr ($(cat "$tmp/pyerr"; head -c 400 "$tmp/out"))"
  fi
}

finish() {
  if [[ $failures -ne 0 ]]; then
    echo "$failures failure(s)"
    exit 1
  fi
  echo "$1: all passed"
}
