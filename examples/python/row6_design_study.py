"""Row-6 design study: how the visual gain K_e of Hess's structural model sets the phase margin
of the displacement-control loop (Table 1 row 6, Figs. 10-12), and where the outer locus crosses
the j omega axis.

    PYTHONPATH=build/dev/python /usr/bin/python3 examples/python/row6_design_study.py [--plot FILE]

Prints a table of K_e against the phase margin, the crossover frequency and the delay margin,
the K_e that gives 45 deg of phase margin (locus.solve), and the exact-delay crossing of the
K_e locus (the gain at which the loop goes unstable). With --plot FILE and matplotlib installed,
draws the phase margin against K_e with the crossing marked.
"""

import argparse
import sys

import numpy as np

import locus


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plot", help="write the figure to this file (needs matplotlib)")
    ap.add_argument("--points", type=int, default=11, help="K_e values (default 11)")
    args = ap.parse_args()

    nominal = locus.pilot.scenario("hess-row6")
    print(f"hess-row6: {nominal.description}")
    print(f"  L(s) = {nominal.loop}")
    print(f"  loop gain {nominal.gain_name} = {nominal.nominal_gain:g} (Table 1)")

    k_e = np.linspace(0.5, 1.5, args.points)
    table = locus.sweep("hess-row6", {"K_e": k_e},
                        measures=["phase_margin_deg", "crossover_rad_s", "delay_margin_s",
                                  "closed_loop_stable"], jobs=0)
    print(f"\n{'K_e':>6} {'PM (deg)':>10} {'w_c (rad/s)':>12} {'DM (s)':>8} stable")
    for row in table:
        stable = {1.0: "yes", 0.0: "no"}.get(float(row["closed_loop_stable"]), "?")
        print(f"{row['K_e']:6.2f} {row['phase_margin_deg']:10.3f} {row['crossover_rad_s']:12.4f} "
              f"{row['delay_margin_s']:8.4f} {stable}")

    pm45 = locus.solve("hess-row6", "K_e", "phase_margin_deg", 45.0)
    print(f"\nK_e for a 45 deg phase margin: {pm45.value:.6f} "
          f"({pm45.evaluations} evaluations, bracket {pm45.bracket[0]:g}:{pm45.bracket[1]:g})")

    crossing = locus.jw_crossings(nominal.gain_function)[0]
    print(f"first j omega crossing of the K_e locus (exact delay): K_e = {crossing.gain:.6f} "
          f"at {crossing.omega_rad_s:.6f} rad/s")

    if args.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed: no plot", file=sys.stderr)
            return 0
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(table["K_e"], table["phase_margin_deg"], marker="o", label="phase margin")
        ax.axhline(0.0, color="grey", lw=0.8)
        ax.axvline(crossing.gain, color="red", ls="--",
                   label=f"j omega crossing, K_e = {crossing.gain:.3f}")
        ax.axvline(nominal.nominal_gain, color="black", ls=":", label="Table 1 K_e")
        ax.set_xlabel("K_e")
        ax.set_ylabel("phase margin (deg)")
        ax.set_title("Hess (1983) Table 1 row 6: phase margin against K_e")
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"wrote {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
