#!/usr/bin/env bash
# The README's images come from examples/ by one command, examples/gallery.sh: it runs with this
# locus, writes a PNG for every image of docs/images/ and no other, and every docs/images/ file
# the README shows is one of them (so no committed image is left that the command does not make).
set -u
locus="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
source "$root/tests/cli/lib.sh"
unset DISPLAY WAYLAND_DISPLAY

if "$locus" bode '1/(s+1)' --plot "$tmp/probe.png" 2>&1 >/dev/null | grep -q 'built without plots'; then
  echo "gallery: skipped (locus built without plots)"
  exit 0
fi

if ! bash "$root/examples/gallery.sh" "$locus" "$tmp/images" > "$tmp/log" 2>&1; then
  fail "examples/gallery.sh exits non-zero: $(tail -5 "$tmp/log")"
fi
made=$(cd "$tmp/images" 2>/dev/null && ls | sort)
committed=$(cd "$root/docs/images" && ls | sort)
[[ "$made" == "$committed" ]] || fail "gallery.sh makes [$(echo $made)], docs/images holds [$(echo $committed)]"
for f in $made; do
  "$py" - "$tmp/images/$f" <<'PY' || fail "$f: not a PNG of at least 600 x 400 px and 10 kB"
import os, struct, sys
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
w, h = struct.unpack(">II", data[16:24])
assert w >= 600 and h >= 400 and len(data) > 10000, (w, h, len(data))
PY
done
# Each command the script runs is echoed with its --plot file: one per image.
[[ $(grep -c -- '^locus .* --plot ' "$tmp/log") -eq $(wc -w <<<"$made") ]] ||
  fail "one locus command per image ($(cat "$tmp/log"))"
# Every image the README shows is made by the script.
for f in $(grep -oE 'docs/images/[A-Za-z0-9_.-]+\.png' "$root/README.md" | sort -u); do
  [[ -f "$tmp/images/$(basename "$f")" ]] || fail "README shows $f, gallery.sh does not make it"
done
finish gallery
