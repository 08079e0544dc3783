#!/usr/bin/env bash
# Installs every Debian package locus needs, as root, on Debian 12 (bookworm).
#
#   bash cmake/install-deps.sh            build, run and test dependencies
#   bash cmake/install-deps.sh --peers    also the peer tools the benchmarks compare with (Octave;
#                                         SciPy and Matplotlib for the python-control snapshot
#                                         in ../shared/peers)
#   bash cmake/install-deps.sh --fuzz     also clang and its libFuzzer runtime
#
# Packages already present are left alone; apt-get is only called when one is missing.
set -euo pipefail

build=(g++ cmake ninja-build pkg-config git)
libs=(libeigen3-dev libsuitesparse-dev libspectra-dev libcli11-dev libtomlplusplus-dev
      nlohmann-json3-dev libgnuplot-iostream-dev libboost-iostreams-dev libboost-system-dev
      libboost-filesystem-dev gnuplot-nox)
tests=(libgtest-dev libgmock-dev googletest libbenchmark-dev python3 python3-mpmath
       pybind11-dev python3-pybind11 python3-numpy python3-pytest)
peers=(octave octave-control python3-scipy python3-matplotlib)
fuzz=(clang libclang-rt-14-dev)

want=("${build[@]}" "${libs[@]}" "${tests[@]}")
for arg in "$@"; do
  case "$arg" in
    --peers) want+=("${peers[@]}") ;;
    --fuzz) want+=("${fuzz[@]}") ;;
    *) echo "install-deps.sh: unknown option '$arg' (use --peers or --fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps.sh: all ${#want[@]} packages present"
  exit 0
fi
echo "install-deps.sh: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
