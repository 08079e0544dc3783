"""Per-call time of locus.margin and locus.root_locus against python-control's margin and
root_locus_map on the same loops, in one run, printed as ratios (goal: locus >= 50x faster, the
Python call overhead included).

    PYTHONPATH=build/bench/python:../shared/peers/python-control \
        /usr/bin/python3 tests/bench/python_bench.py [--seconds S]

Loops: the row-6 loop of Hess (1983) (hess-row6, with its exact delay), a rational third-order
lag and exp(-0.5 s)/(s (s + 1)). python-control has no exact delay: it
gets each delay as its [4/4] Pade approximant (locus.to_control(g, pade=4)); locus keeps it
exact for margin and traces the same Pade-4 loop for the locus (a delay locus is not traced).
Each timing is the median of 5 repeats of a loop that runs for about --seconds / 5. Without
python-control the locus figures are printed alone, saying so.
"""

import argparse
import statistics
import sys
import time
import warnings

import locus


def per_call(f, seconds):
    """Median seconds per call of f() over 5 timed batches of about seconds/5 each."""
    f()
    n = 1
    while True:
        t = time.perf_counter()
        for _ in range(n):
            f()
        dt = time.perf_counter() - t
        if dt > seconds / 25:
            break
        n *= 2
    batch = max(1, int(n * (seconds / 5) / dt))
    times = []
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(batch):
            f()
        times.append((time.perf_counter() - t) / batch)
    return statistics.median(times)


def fmt(t):
    return f"{t * 1e6:10.1f} us" if t < 1e-2 else f"{t * 1e3:10.2f} ms"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=2.0, help="time per measurement (2 s)")
    args = ap.parse_args()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import control
    except ImportError as e:
        control = None
        print(f"python-control not importable ({e}): locus timings only")

    loops = {
        "hess-row6 (exact delay)": locus.pilot.scenario("hess-row6").loop,
        "2/(s+1)^3": locus.tf([2], [1, 3, 3, 1]),
        "exp(-0.5s)/(s(s+1))": locus.tf([1], [1, 1, 0], delay=0.5),
    }
    print(f"locus {locus.__version__}; per call, median of 5; python-control with Pade-4 delays")
    header = f"{'loop':26} {'query':16} {'locus':>13} {'python-control':>15} {'ratio':>8}"
    print(header)
    print("-" * len(header))
    ratios = []
    for name, g in loops.items():
        g4 = locus._locus.substitute_pade(g, 4) if g.delay > 0 else g
        t_margin = per_call(lambda: locus.margin(g), args.seconds)
        t_locus = per_call(lambda: locus.root_locus(g4), args.seconds)
        rows = [("margin", t_margin, None), ("root locus", t_locus, None)]
        if control is not None:
            c = locus.to_control(g, pade=4)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                c_margin = per_call(lambda: control.margin(c), args.seconds)
                c_locus = per_call(lambda: control.root_locus_map(c), args.seconds)
            rows = [("margin", t_margin, c_margin), ("root locus", t_locus, c_locus)]
        for query, t, c in rows:
            if c is None:
                print(f"{name:26} {query:16} {fmt(t):>13} {'-':>15} {'-':>8}")
            else:
                ratios.append(c / t)
                print(f"{name:26} {query:16} {fmt(t):>13} {fmt(c):>15} {c / t:7.1f}x")
    if ratios:
        print(f"smallest ratio {min(ratios):.1f}x (goal 50x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
