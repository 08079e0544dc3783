#!/usr/bin/env bash
# The install and find_package(locus) test: installs BUILD_DIR into a scratch prefix, then
# configures, builds and runs tests/consumer (every C++ block of the README) against it, twice:
#   1. COMPONENTS core only, with SuiteSparse made unfindable (CMAKE_DISABLE_FIND_PACKAGE_...):
#      a user of polynomials needs Eigen, not SuiteSparse;
#   2. the whole package (locus::locus, locus::plots).
#
#   tests/consumer/run.sh BUILD_DIR SOURCE_DIR WORK_DIR CXX_COMPILER [FLAGS]
# FLAGS (e.g. -fsanitize=address,undefined) are the compile and link flags the installed
# libraries were built with.
set -euo pipefail
build="$1" src="$2" work="$3" cxx="$4" flags="${5:-}"
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
for f in bin/locus include/locus/locus.hpp include/locus/core/polynomial.hpp \
         lib/cmake/locus/locusConfig.cmake lib/cmake/locus/locusConfigVersion.cmake; do
  [[ -e "$prefix/$f" ]] || { echo "consumer: the install has no $f" >&2; exit 1; }
done
"$prefix/bin/locus" pade 0.5 1 >/dev/null

run_consumer() {  # NAME EXTRA-CMAKE-ARGS...
  local name="$1"; shift
  local b="$work/$name"
  cmake -S "$src/tests/consumer" -B "$b" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" \
    -DLOCUS_CONSUMER_README="$src/README.md" "$@" >"$b.configure.log" 2>&1 || {
    cat "$b.configure.log" >&2; echo "consumer: $name: configure failed" >&2; exit 1; }
  grep "README block" "$b.configure.log" | sed "s/^-- /consumer: $name: /"
  cmake --build "$b" >"$b.build.log" 2>&1 || {
    tail -n 40 "$b.build.log" >&2; echo "consumer: $name: build failed" >&2; exit 1; }
  while read -r program; do
    [[ -n "$program" ]] || continue
    (cd "$b" && "./$program") >"$b.$program.out" 2>&1 || {
      cat "$b.$program.out" >&2; echo "consumer: $name: $program failed" >&2; exit 1; }
    echo "consumer: $name: $program ran: $(head -n 1 "$b.$program.out")"
  done <"$b/programs.txt"
}
run_consumer core-only -DLOCUS_CONSUMER_COMPONENTS=core -DCMAKE_DISABLE_FIND_PACKAGE_SuiteSparse=ON
run_consumer full
echo "consumer: passed"
