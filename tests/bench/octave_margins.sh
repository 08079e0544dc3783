#!/usr/bin/env bash
# Times Octave's control-package `margin` on the loops of margins_bench.cpp (the delay as a
# [4/4] Pade approximant, since Octave's margin has no delays), runs BM_Margins of
# margins_bench (exact delays), and prints the time per query of each and the ratio.
#
# Usage: tests/bench/octave_margins.sh [path/to/margins_bench]
#        (default: build/bench/bin/margins_bench, else build/dev/bin/margins_bench)
# Needs octave-cli with the control package, and /usr/bin/python3 to read the benchmark JSON.
set -euo pipefail
cd "$(dirname "$0")/../.."
bench="${1:-}"
if [[ -z "$bench" ]]; then
  for b in build/bench/bin/margins_bench build/dev/bin/margins_bench; do
    [[ -x "$b" ]] && bench="$b" && break
  done
fi
[[ -x "$bench" ]] || { echo "margins_bench not found; build it or pass its path" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

cat >"$tmp/octave_margins.m" <<'EOF'
pkg load control;
% [4/4] Pade approximant of exp(-T s): P(-sT)/P(sT), P(x) = sum c_k x^k,
% c_k = (2N-k)! N! / ((2N)! k! (N-k)!).
function G = pade44(T)
  N = 4;
  c = zeros(1, N + 1);
  for k = 0:N
    c(k + 1) = factorial(2*N - k) * factorial(N) / (factorial(2*N) * factorial(k) * factorial(N - k));
  end
  den = fliplr(c .* T .^ (0:N));             % descending powers of s
  num = fliplr(c .* (-T) .^ (0:N));
  G = tf(num, den);
end
% The loops of margins_bench.cpp.
function G = bench_loop(order, delay)
  G = tf(1.5, [1 0]);
  if mod(order, 2) == 0
    G = G * tf(50, [1 50]);
  end
  m = (order - 1 - (mod(order, 2) == 0)) / 2;
  for i = 0:m-1
    w = 2 * 100^(i / (m - 1));
    G = G * tf(w^2, [1 0.6*w w^2]);
  end
  if delay
    G = G * pade44(0.05);
  end
end
for order = [5 10 30]
  for delay = [0 1]
    G = bench_loop(order, delay);
    [gm, pm, wg, wp] = margin(G);  % warm-up
    reps = 0; t0 = cputime();
    while cputime() - t0 < 1.0 || reps < 3
      [gm, pm, wg, wp] = margin(G);
      reps = reps + 1;
    end
    t = (cputime() - t0) / reps;  % CPU seconds, as Google Benchmark's cpu_time
    printf('order:%d/delay:%d %.3f %.10g %.10g %.10g %.10g\n', order, delay, 1e6 * t, gm, pm, wg, wp);
  end
end
EOF
octave-cli -q "$tmp/octave_margins.m" 2>/dev/null | grep '^order' >"$tmp/octave.txt"
"$bench" --benchmark_filter='BM_Margins' --benchmark_min_time=1 --benchmark_out="$tmp/bench.json" \
  --benchmark_out_format=json >/dev/null 2>&1
/usr/bin/python3 - "$tmp/octave.txt" "$tmp/bench.json" <<'EOF'
import json, sys
octave = {}
for line in open(sys.argv[1]):
    f = line.split()
    octave[f[0]] = (float(f[1]), f[2:])
runs = json.load(open(sys.argv[2]))["benchmarks"]
locus = {}
for r in runs:
    kind, key = r["name"].split("/", 1)
    us = r["cpu_time"] if r["time_unit"] == "us" else r["cpu_time"] / 1000.0
    locus[(kind, key)] = us
print(f"{'loop':18} {'octave_us':>10} {'locus_us':>9} {'ratio':>6} {'coeffs_us':>10} {'ratio':>6}"
      f" {'no_poles_us':>12} {'ratio':>6}   octave margin: gm pm wg wp")
for key, (o_us, vals) in octave.items():
    full = locus.get(("BM_Margins", key))
    lite = locus.get(("BM_MarginsNoPoles", key))
    coef = locus.get(("BM_MarginsCoefficients", key))
    if full is None or lite is None or coef is None:
        continue
    print(f"{key:18} {o_us:10.1f} {full:9.1f} {o_us / full:6.1f} {coef:10.1f} {o_us / coef:6.1f}"
          f" {lite:12.1f} {o_us / lite:6.1f}   {' '.join(vals)}")
print("CPU time per query. locus: exact delay (0.05 s), Nyquist count; locus_us adds the "
      "closed-loop-pole second opinion; coeffs_us is locus_us on the loop given by its expanded "
      "coefficients (no factors to root one by one). octave: margin() with a [4/4] Pade delay.")
EOF
