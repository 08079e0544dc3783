#!/usr/bin/env bash
# The Debian package test: CPack makes the .deb of BUILD_DIR, dpkg -x unpacks it into a scratch
# root (nothing is installed on the machine), and the command is run from there; the package's
# control fields and its CMake package files are checked.
#
#   tests/package/deb_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build="$1" work="$2"
rm -rf "$work"
mkdir -p "$work"
command -v dpkg-deb >/dev/null || { echo "deb: dpkg-deb not found" >&2; exit 1; }
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work" >"$work/cpack.log" 2>&1 || {
  tail -n 30 "$work/cpack.log" >&2; echo "deb: cpack failed" >&2; exit 1; }
debs=("$work"/*.deb)
[[ ${#debs[@]} -eq 1 && -f "${debs[0]}" ]] || { echo "deb: expected one .deb in $work" >&2; exit 1; }
deb="${debs[0]}"
version="$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build/CPackConfig.cmake")"
[[ "$(dpkg-deb -f "$deb" Package)" == locus ]] || { echo "deb: Package is not locus" >&2; exit 1; }
[[ "$(dpkg-deb -f "$deb" Version)" == "$version" ]] || {
  echo "deb: Version is $(dpkg-deb -f "$deb" Version), the build says $version" >&2; exit 1; }
dpkg -x "$deb" "$work/root"
for f in usr/bin/locus usr/include/locus/locus.hpp usr/lib/cmake/locus/locusConfig.cmake; do
  [[ -e "$work/root/$f" ]] || { echo "deb: the package has no /$f" >&2; exit 1; }
done
out="$("$work/root/usr/bin/locus" pade 0.5 3)"
first="$(head -n 1 <<<"$out")"
[[ "$first" == "Pade approximant [3/3] of exp(-0.5*s)" ]] || {
  echo "deb: unexpected output of the unpacked locus: $first" >&2; exit 1; }
[[ "$("$work/root/usr/bin/locus" --version)" == *"$version"* ]] || {
  echo "deb: locus --version does not say $version" >&2; exit 1; }
# The Python package, when the build has it: in Debian's dist-packages, importable from there
# (LOCUS_PYTHON_PRELOAD: the sanitizer runtimes a sanitized extension needs in the interpreter).
python_note=""
if grep -q "^LOCUS_BUILD_PYTHON:BOOL=ON" "$build/CMakeCache.txt" && [[ -d "$build/python/locus" ]]; then
  site="$work/root/usr/lib/python3/dist-packages"
  for f in locus/__init__.py locus/_models.py locus/_version.py; do
    [[ -e "$site/$f" ]] || { echo "deb: the package has no /usr/lib/python3/dist-packages/$f" >&2; exit 1; }
  done
  ext=("$site"/locus/_locus*.so)
  [[ -f "${ext[0]}" ]] || { echo "deb: the package has no compiled locus/_locus*.so" >&2; exit 1; }
  py="$(cd "$work" && env PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 \
        ${LOCUS_PYTHON_PRELOAD:+LD_PRELOAD="$LOCUS_PYTHON_PRELOAD" ASAN_OPTIONS=detect_leaks=0} \
        /usr/bin/python3 -c 'import locus; print(locus.__file__, locus.__version__, round(locus.margin(locus.tf([2], [1, 3, 3, 1]))[0], 9))')"
  [[ "$py" == "$site/locus/__init__.py $version 4.0"* ]] || {
    echo "deb: the unpacked Python package printed: $py" >&2; exit 1; }
  python_note="; import locus from dist-packages: gm = ${py##* }"
fi
echo "deb: $(basename "$deb") ($(du -h "$deb" | cut -f1)): unpacked, /usr/bin/locus ran: $first$python_note"
