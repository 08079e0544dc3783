#!/usr/bin/env bash
# The study of study_bench.cpp (hess-row6, T1 from 5 s to 0.2 s x K_v from 0.5 to 2) as an
# Octave loop: the row-6 loop written out from Table 1,
#   L(s) = K_e K_v wn^2 (s + 1/T1) e^(-tau0 s) / (s [(s^2 + 2 zeta wn s + wn^2)(s + 1/T1)
#          + K1 K2 wn^2 s]),
# with the delay as its [4/4] Pade approximant (Octave's margin has no delays), then margin()
# and isstable(feedback(L, 1)) per point. Octave takes about 50 ms per point, so it runs the
# 100-point T1 axis at K_V_VALUES evenly picked K_v values (default 2: 200 points, about 10 s)
# and reports points per second; then study_bench runs the full 10,000 points with exact delays
# on one core and on all cores, and the script prints the three rates and the ratios.
#
# Usage: tests/bench/octave_sweep.sh [path/to/study_bench] [K_V_VALUES]
set -euo pipefail
cd "$(dirname "$0")/../.."
bench="${1:-}"
kv_count="${2:-2}"
if [[ -z "$bench" ]]; then
  for b in build/bench/bin/study_bench build/dev/bin/study_bench; do
    [[ -x "$b" ]] && bench="$b" && break
  done
fi
[[ -x "$bench" ]] || { echo "study_bench not found; build it or pass its path" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

cat > "$tmp/sweep.m" <<OCTAVE
pkg load control;
Ke = 0.77; K1 = 1; K2 = 10; tau0 = 0.5; zeta = 0.707; wn = 10;
T1s = linspace(5, 0.2, 100);
Kvs = linspace(0.5, 2, 100);
Kvs = Kvs(round(linspace(1, 100, $kv_count)));
% [4/4] Pade approximant of exp(-tau0 s) = P(-s tau0)/P(s tau0), P(x) = sum c_k x^k with
% c_k = (2N-k)! N! / ((2N)! k! (N-k)!) (the control package has no pade()).
N = 4; c = zeros(1, N + 1);
for k = 0:N
  c(k + 1) = factorial(2*N - k) * factorial(N) / (factorial(2*N) * factorial(k) * factorial(N - k));
end
D = tf(fliplr(c .* (-tau0) .^ (0:N)), fliplr(c .* tau0 .^ (0:N)));
n = 0; pm_sum = 0;
t0 = tic;
for Kv = Kvs
  for T1 = T1s
    a = 1 / T1;
    den = conv([1 2*zeta*wn wn^2], [1 a]) + [0 0 K1*K2*wn^2 0];
    L = tf(Ke * Kv * wn^2 * [1 a], conv([1 0], den)) * D;
    [gm, pm, wcg, wcp] = margin(L);
    st = isstable(feedback(L, 1));
    pm_sum = pm_sum + pm;
    n = n + 1;
  end
end
t = toc(t0);
printf("octave_points %d\noctave_seconds %.6f\noctave_pm_sum %.6f\n", n, t, pm_sum);
OCTAVE
octave-cli --no-gui --quiet "$tmp/sweep.m" > "$tmp/octave.txt" 2> "$tmp/octave.err" ||
  { cat "$tmp/octave.err" >&2; exit 1; }
"$bench" --benchmark_format=json > "$tmp/bench.json" 2> /dev/null
/usr/bin/python3 - "$tmp/octave.txt" "$tmp/bench.json" <<'PY'
import json, sys
o = dict(line.split() for line in open(sys.argv[1]) if line.strip())
n, t = int(o["octave_points"]), float(o["octave_seconds"])
b = json.load(open(sys.argv[2]))["benchmarks"][0]
one, every, cores = b["points_per_s_1_core"], b["points_per_s_all_cores"], int(b["cores"])
octave = n / t
print(f"Octave loop (Pade [4/4], margin + isstable): {n} points in {t:.2f} s = {octave:.1f} points/s")
print(f"locus sweep, exact delay, 1 core:   {one:.1f} points/s (10000 points)")
print(f"locus sweep, exact delay, {cores} cores:  {every:.1f} points/s (x{every / one:.2f} over 1 core)")
print(f"ratio locus/Octave: {one / octave:.1f} (1 core), {every / octave:.1f} ({cores} cores)")
PY
