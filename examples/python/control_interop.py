"""python-control interoperability: a loop built in python-control, analysed by locus with its
exact delay, and compared with python-control's own answers on a Pade approximant.

    PYTHONPATH=build/dev/python:../shared/peers/python-control \
        /usr/bin/python3 examples/python/control_interop.py

python-control (and SciPy, which it needs) is optional for locus; this example needs it.
"""

import sys
import warnings

import numpy as np

import locus

try:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import control
except ImportError as e:
    print(f"this example needs python-control ({e}); see its header", file=sys.stderr)
    sys.exit(0)


def main():
    # Plant and controller in python-control; the 0.3 s transport delay only locus keeps exact.
    plant = control.tf([1.0], [1.0, 1.0, 0.0])
    controller = control.tf([2.0, 1.0], [1.0, 4.0])
    delay = 0.3

    loop = locus.series(locus.from_control(controller * plant), locus.tf([1], [1], delay=delay))
    print(f"L(s) = {loop}")

    gm, pm, wcg, wcp = locus.margin(loop)
    print(f"locus, exact delay:      gm = {gm:.6f}  pm = {pm:.4f} deg  "
          f"wcg = {wcg:.6f}  wcp = {wcp:.6f} rad/s")
    for n in (2, 4, 8):
        approx = locus.to_control(loop, pade=n)
        cgm, cpm, cwg, cwp = control.margin(approx)
        print(f"python-control, Pade {n}: gm = {cgm:.6f}  pm = {cpm:.4f} deg  "
              f"wcg = {cwg:.6f}  wcp = {cwp:.6f} rad/s")

    report = locus.stability_margins(loop)
    print(f"every phase crossover up to {report.range.hi_rad_s:.4g} rad/s: "
          f"{len(report.phase_crossovers)}, closed loop stable: {report.closed_loop_stable}")

    # The root locus of the delay-free part, beside python-control's closed-loop poles.
    g = locus.from_control(controller * plant)
    r = locus.root_locus(g)
    print(f"root locus: {len(r.branches)} branches, asymptote centroid "
          f"{r.asymptote_centroid:.4f}, breakaway at "
          + ", ".join(f"s = {b.s.real:.4f} (K = {b.gain:.4f})" for b in r.breakaway))
    k = [0.5, 1.0, 2.0]
    ours = locus.closed_loop_poles(g, k)
    theirs = control.root_locus_map(controller * plant, gains=k).loci
    worst = max(np.abs(np.sort_complex(a) - np.sort_complex(b)).max()
                for a, b in zip(ours, theirs))
    print(f"closed-loop poles at K = {k}: largest difference to python-control {worst:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
