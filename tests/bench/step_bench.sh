#!/usr/bin/env bash
# Step response of hess-row6 closed at K_e = 0.77 over 30 s: locus (step_bench, BM_StepRow6:
# exact delay) against python-control's step_response with the delay as its [4/4] Pade
# approximant (control.pade(0.5, 4)), on the same time grid, in one run; prints the time per
# response of each, the ratio and the largest difference between the two responses (the Pade
# approximant's error, since locus's samples are exact).
#
# Usage: tests/bench/step_bench.sh [path/to/step_bench]
#        (default: build/bench/bin/step_bench, else build/dev/bin/step_bench)
# python-control: the snapshot in ../shared/peers/python-control (or PYTHON_CONTROL=dir), run by
# /usr/bin/python3 with numpy and scipy; without it only locus's time is printed, saying so.
set -euo pipefail
cd "$(dirname "$0")/../.."
bench="${1:-}"
if [[ -z "$bench" ]]; then
  for b in build/bench/bin/step_bench build/dev/bin/step_bench; do
    [[ -x "$b" ]] && bench="$b" && break
  done
fi
[[ -x "$bench" ]] || { echo "step_bench not found; build it or pass its path" >&2; exit 2; }
peer="${PYTHON_CONTROL:-../shared/peers/python-control}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$bench" --loop >"$tmp/loop.txt"
"$bench" --benchmark_filter=BM_StepRow6 --benchmark_format=json --benchmark_min_time=2 \
  >"$tmp/bench.json"
PEER="$peer" LOOP="$tmp/loop.txt" BENCH="$tmp/bench.json" /usr/bin/python3 - <<'PY'
import json, os, sys, time
bench = json.load(open(os.environ["BENCH"]))["benchmarks"][0]
unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[bench["time_unit"]]
t_locus = bench["real_time"] * unit
rows = {}
for line in open(os.environ["LOOP"]):
    key, *vals = line.split()
    rows[key] = [float(v) for v in vals]
print(f"loop: hess-row6 closed at K_e = 0.77, {len(rows['times'])} samples over 30 s")
print(f"locus          {t_locus * 1e3:9.3f} ms per step response (exact delay, "
      f"{int(bench['levels'])} delay levels, overshoot {bench['overshoot_pct']:.6f} %)")
peer = os.environ["PEER"]
if not os.path.isdir(os.path.join(peer, "control")):
    print(f"python-control: not found at {peer}: skipped")
    sys.exit(0)
sys.path.insert(0, peer)
try:
    import numpy as np
    import control
except ImportError as e:
    print(f"python-control: cannot be imported ({e}): skipped")
    sys.exit(0)
G = control.tf(rows["num"], rows["den"])
num, den = control.pade(rows["delay"][0], 4)
T = control.feedback(G * control.tf(num, den), 1)
t = np.array(rows["times"])
control.step_response(T, t)  # warm-up
n, start = 0, time.perf_counter()
while True:
    resp = control.step_response(T, t)
    n += 1
    if time.perf_counter() - start > 2.0 and n >= 5:
        break
t_pc = (time.perf_counter() - start) / n
y_pc = np.asarray(resp.outputs).ravel()
diff = np.max(np.abs(y_pc - np.array(rows["response"])))
print(f"python-control {t_pc * 1e3:9.3f} ms per step response (Pade [4/4] delay, "
      f"control {control.__version__})")
print(f"ratio          {t_pc / t_locus:9.2f} x (python-control time / locus time)")
print(f"max |y_locus - y_pade4| = {diff:.3e} (the Pade approximant's error)")
PY
