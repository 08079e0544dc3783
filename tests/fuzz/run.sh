#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang in their own tree and runs each one:
# first every file of tests/fuzz/regressions/<target>/ (inputs that once failed), then
# coverage-guided fuzzing from the seed corpus tests/fuzz/corpus/<target>/ for SECONDS.
#
#   tests/fuzz/run.sh [SECONDS] [BUILD_DIR] [TARGET...]   defaults: 20 s each, build/fuzz, all
#
# With TARGETs named, only those are fuzzed; every target still replays its regressions. CI
# (the fuzz.smoke test) fuzzes expression, scenario and mtx, and only replays analysis_fuzz's
# regressions: RootLocus is bounded in work (tol::kLocusMaxWork), but a trace that runs into the
# bound takes about a second in an optimised build and several under the sanitizers, near the
# 10 s time-out, so a short CI run of analysis_fuzz could fail at random on a slow machine.
#
# The corpus in the tree is never modified: fuzzing works on a copy. A finding (crash,
# sanitizer report, time-out > 10 s, a broken invariant) stops with a non-zero exit code and
# leaves the input in BUILD_DIR/artifacts/; add it to tests/fuzz/regressions/<target>/ once it
# is fixed. Needs clang++ and libFuzzer (bash cmake/install-deps.sh --fuzz).
set -euo pipefail
shopt -s nullglob
seconds="${1:-20}"
here="$(cd "$(dirname "$0")" && pwd)"
src="$(cd "$here/../.." && pwd)"
build="${2:-$src/build/fuzz}"
shift $(( $# < 2 ? $# : 2 ))
only=("$@")
command -v clang++ >/dev/null || {
  echo "fuzz: clang++ not found; install it with: bash cmake/install-deps.sh --fuzz" >&2
  exit 2
}
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$src" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DLOCUS_BUILD_FUZZ=ON -DLOCUS_BUILD_APPS=OFF \
    -DLOCUS_BUILD_PLOTS=OFF -DLOCUS_BUILD_TESTS=OFF -DLOCUS_BUILD_BENCH=OFF >/dev/null
fi
# Only the fuzzers and the modules they link (not every module of the library).
targets=()
for f in "$here"/*_fuzz.cpp; do targets+=("$(basename "$f" .cpp)"); done
mkdir -p "$build/artifacts"
cmake --build "$build" --target "${targets[@]}" >"$build/artifacts/build.log" 2>&1 || {
  echo "fuzz: building the fuzzers failed; the end of $build/artifacts/build.log:" >&2
  grep -E "error|Error|FAILED" "$build/artifacts/build.log" | head -n 20 >&2 || true
  tail -n 20 "$build/artifacts/build.log" >&2
  exit 1
}
status=0
for fuzzer in "$build"/bin/*_fuzz; do
  name="$(basename "$fuzzer" _fuzz)"
  regressions=("$here/regressions/$name"/*)
  if [[ ${#regressions[@]} -gt 0 ]]; then
    "$fuzzer" -timeout=10 "${regressions[@]}" >"$build/artifacts/$name.regressions.log" 2>&1 || {
      echo "fuzz: $name fails a regression input; see $build/artifacts/$name.regressions.log" >&2
      tail -n 20 "$build/artifacts/$name.regressions.log" >&2
      status=1
      continue
    }
  fi
  if [[ ${#only[@]} -gt 0 && ! " ${only[*]} " =~ " $name " ]]; then
    echo "fuzz: $name: ${#regressions[@]} regression inputs replayed, not fuzzed in this run"
    continue
  fi
  work="$(mktemp -d)"
  cp -r "$here/corpus/$name/." "$work/"
  if "$fuzzer" -max_total_time="$seconds" -timeout=10 -seed=1 -print_final_stats=1 \
       -artifact_prefix="$build/artifacts/$name-" "$work" >"$build/artifacts/$name.log" 2>&1; then
    runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/artifacts/$name.log" | grep -o '[0-9]*$' || true)"
    echo "fuzz: $name: ${runs:-?} inputs in ${seconds} s, ${#regressions[@]} regression inputs, no finding"
  else
    echo "fuzz: $name: FINDING; input and log in $build/artifacts/" >&2
    grep -E 'finding|ERROR|SUMMARY' "$build/artifacts/$name.log" >&2 || true
    status=1
  fi
  rm -rf "$work"
done
exit "$status"
