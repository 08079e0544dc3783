"""Disk margins per call: locus.disk_margins against python-control's disk_margins, on the same
loops, in one run, printed as ratios with both answers (issue 23's benchmark).

    PYTHONPATH=build/dev/python:../shared/peers/python-control \
        /usr/bin/python3 tests/bench/disk_margin_bench.py [--seconds S] [--points N]

Loops (those of tests/bench/peers_bench.cpp whose closed loop is stable, and a third-order lag):
Hess row 6 (locus: the exact delay; python-control: its [4/4] Pade approximant), 1/(s(s+1)(s+2)),
2/(s+1)^3, and the order-30 loop with 14 pairs over three decades. locus refines the minimum of
alpha over all frequencies (its Nyquist verdict included); python-control evaluates its formula on
the grid it is given: N log-spaced points (default 1000) over the decade-rounded range of the
loop's poles and zeros, widened by two decades each side. Balanced disk (skew 0). Each timing is
the median of 5 batches of about --seconds/5. Without python-control the locus figures are
printed alone, saying so.
"""

import argparse
import math
import sys
import warnings

import numpy as np

import locus
from python_bench import per_call  # the same timing (median of 5 batches), same folder


def pair(w, zeta):
    p = complex(-zeta * w, w * math.sqrt(1 - zeta * zeta))
    return [p, p.conjugate()]


def loops():
    out = {"hess-row6 (exact delay)": locus.pilot.scenario("hess-row6").loop,
           "1/(s(s+1)(s+2))": locus.tf([1], [1, 3, 2, 0]),
           "2/(s+1)^3": locus.tf([2], [1, 3, 3, 1])}
    poles, k = [0.0, -20.0], 1.5 * 20.0
    for i in range(14):
        w = 0.5 * 1000.0 ** (i / 13.0)
        poles += pair(w, 0.05 + 0.02 * i)
        k *= w * w
    out["order 30 (14 pairs)"] = locus.tf([k], np.real(np.poly(poles)))
    return out


def grid(g, points):
    roots = [abs(r) for r in list(locus.poles(g)) + list(locus.zeros(g)) if abs(r) > 0]
    lo = math.floor(math.log10(min(roots))) - 2 if roots else -2
    hi = math.ceil(math.log10(max(roots))) + 2 if roots else 2
    if g.delay > 0:
        hi = max(hi, math.ceil(math.log10(10 / g.delay)) + 1)
    return np.logspace(lo, hi, points)


def fmt(t):
    return f"{t * 1e6:9.1f} us" if t < 1e-2 else f"{t * 1e3:9.2f} ms"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=2.0, help="time per measurement (2 s)")
    ap.add_argument("--points", type=int, default=1000, help="python-control's grid (1000)")
    args = ap.parse_args()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import control
    except ImportError as e:
        control = None
        print(f"python-control not importable ({e}): locus timings only")
    print(f"locus {locus.__version__}; balanced disk margin per call, median of 5; "
          f"python-control on {args.points} log-spaced frequencies, Pade-4 delays")
    head = (f"{'loop':26} {'locus':>12} {'alpha':>12} {'python-control':>15} {'alpha':>12} "
            f"{'ratio':>8}")
    print(head)
    print("-" * len(head))
    ratios = []
    for name, g in loops().items():
        t = per_call(lambda: locus.disk_margins(g), args.seconds)
        alpha = locus.disk_margins(g)[0]
        if control is None:
            print(f"{name:26} {fmt(t):>12} {alpha:12.8f} {'-':>15} {'-':>12} {'-':>8}")
            continue
        c = locus.to_control(g, pade=4)
        w = grid(g, args.points)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            tc = per_call(lambda: control.disk_margins(c, w), args.seconds)
            ca = float(control.disk_margins(c, w)[0])
        ratios.append(tc / t)
        print(f"{name:26} {fmt(t):>12} {alpha:12.8f} {fmt(tc):>15} {ca:12.8f} {tc / t:7.1f}x")
    if ratios:
        print(f"smallest ratio {min(ratios):.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
