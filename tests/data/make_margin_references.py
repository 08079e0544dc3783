#!/usr/bin/python3
"""Independent high-precision references for tests/frequency/margins_reference_test.cpp.

Run:  /usr/bin/python3 tests/data/make_margin_references.py > tests/data/margin_references.json

Everything is computed with mpmath (60 digits) from the factored forms below, with no locus
code: L(jw) as a product of factors, the unwrapped phase as a sum of continuous per-factor
angles, crossovers by dense sign scans refined with mpmath.findroot (bisection/Illinois), and
closed-loop poles as mpmath.polyroots of D + N (rational loops).

Loops:
  modes32:   K * prod_{i=1..16} w_i^2 / (s^2 + 2 zeta w_i s + w_i^2),
             w_i = 10 * 1000^((i-1)/15) (10 .. 1e4 rad/s), zeta = 0.05, K = 3 (order 32).
  hess_row6: Hess (1983) Table 1 row 6 with the plain K/s vehicle (paper NOTES.md):
             L = K_e e^(-tau0 s) Y_pn / (1 + Y_pn Y_f Y_m) * K/s,
             Y_pn = wn^2/(s^2 + 2 zn wn s + wn^2), Y_f = K1 s/(s + 1/T1), Y_m = K2,
             K_e = 0.77, tau0 = 0.5, zn = 0.707, wn = 10, K1 = 1, T1 = 0.2, K2 = 10, K = 1.
"""
import json

import mpmath as mp

mp.mp.dps = 60


def modes32():
    zeta = mp.mpf("0.05")
    K = mp.mpf(3)
    ws = [mp.mpf(10) * mp.power(1000, mp.mpf(i) / 15) for i in range(16)]

    def L(w):
        s = mp.mpc(0, w)
        v = mp.mpc(K)
        for wi in ws:
            v *= wi**2 / (s**2 + 2 * zeta * wi * s + wi**2)
        return v

    def phase(w):  # continuous: each mode turns from 0 to -pi
        return -mp.fsum(mp.atan2(2 * zeta * wi * w, wi**2 - w**2) for wi in ws)

    # D + N in ascending powers (N = K prod w_i^2 is a constant).
    den = [mp.mpf(1)]
    for wi in ws:
        q = [wi**2, 2 * zeta * wi, mp.mpf(1)]
        out = [mp.mpf(0)] * (len(den) + 2)
        for a, x in enumerate(den):
            for b, y in enumerate(q):
                out[a + b] += x * y
        den = out
    num0 = K
    for wi in ws:
        num0 *= wi**2
    cl = list(den)
    cl[0] += num0
    return dict(L=L, phase=phase, lo=mp.mpf("0.1"), hi=mp.mpf("1e6"), delay=0, cl=cl,
                points=400000,
                description="3*prod(w_i^2/(s^2+0.1 w_i s+w_i^2)), 16 modes 10..1e4 rad/s")


def hess_row6():
    Ke, tau0, zn, wn, K1, T1, K2, K = (mp.mpf("0.77"), mp.mpf("0.5"), mp.mpf("0.707"),
                                       mp.mpf(10), mp.mpf(1), mp.mpf("0.2"), mp.mpf(10),
                                       mp.mpf(1))

    def rational(s):
        ypn = wn**2 / (s**2 + 2 * zn * wn * s + wn**2)
        yf = K1 * s / (s + 1 / T1)
        return Ke * ypn / (1 + ypn * yf * K2) * K / s

    def L(w):
        s = mp.mpc(0, w)
        return rational(s) * mp.exp(-tau0 * s)

    return dict(L=L, rational=rational, lo=mp.mpf("0.01"), hi=mp.mpf("40"), delay=tau0,
                cl=None, points=200000,
                description="Hess 1983 Table 1 row 6, K/s vehicle, K = 1")


def rational_phase(loop, w, near):
    """Continuous phase of the rational part at w: analytic for modes32, else the principal
    argument put on the branch nearest `near` (the scan is fine enough for that)."""
    if "phase" in loop:
        return loop["phase"](w)
    a = mp.arg(loop["rational"](mp.mpc(0, w)))
    return a + 2 * mp.pi * mp.nint((near - a) / (2 * mp.pi))


def scan(loop):
    lo, hi, n = loop["lo"], loop["hi"], loop["points"]
    ws = [lo * mp.power(hi / lo, mp.mpf(k) / (n - 1)) for k in range(n)]
    rp = []
    prev = mp.mpf(0)
    for w in ws:
        prev = rational_phase(loop, w, prev)
        rp.append(prev)
    lm = [mp.log(abs(loop["L"](w))) for w in ws]
    return ws, lm, rp


def refine(f, a, b):
    return mp.findroot(f, (a, b), solver="anderson", tol=mp.mpf(10) ** -40)


def crossovers(loop):
    ws, lm, rp = scan(loop)
    T = loop["delay"]
    ph = [r - w * T for r, w in zip(rp, ws)]
    gains = []
    phases = []
    for k in range(len(ws) - 1):
        near = rp[k]
        total = lambda x: rational_phase(loop, x, near) - x * T
        if (lm[k] < 0) != (lm[k + 1] < 0):
            w = refine(lambda x: mp.log(abs(loop["L"](x))), ws[k], ws[k + 1])
            pm = mp.fmod(total(w) + mp.pi, 2 * mp.pi)
            if pm > mp.pi:
                pm -= 2 * mp.pi
            if pm <= -mp.pi:
                pm += 2 * mp.pi
            dm = (pm if pm >= 0 else pm + 2 * mp.pi) / w
            gains.append({"omega_rad_s": float(w), "phase_margin_deg": float(pm * 180 / mp.pi),
                          "delay_margin_s": float(dm)})
        lo_l = (ph[k] + mp.pi) / (2 * mp.pi)
        hi_l = (ph[k + 1] + mp.pi) / (2 * mp.pi)
        for j in range(int(mp.floor(min(lo_l, hi_l))) + 1, int(mp.floor(max(lo_l, hi_l))) + 1):
            level = -mp.pi + 2 * mp.pi * j
            w = refine(lambda x: total(x) - level, ws[k], ws[k + 1])
            mag = abs(loop["L"](w))
            phases.append({"omega_rad_s": float(w), "gain_margin": float(1 / mag),
                           "gain_margin_db": float(-20 * mp.log10(mag)),
                           "phase_deg": float(level * 180 / mp.pi)})
    return gains, phases


def closed_loop(loop):
    if loop["cl"] is None:
        return None
    desc = list(reversed(loop["cl"]))
    roots = mp.polyroots(desc, maxsteps=400, extraprec=400)
    rhp = sum(1 for r in roots if mp.re(r) > 0)
    return {"rhp_poles": rhp, "max_real_part": float(max(mp.re(r) for r in roots))}


def main():
    out = {}
    for name, make in (("modes32", modes32), ("hess_row6", hess_row6)):
        loop = make()
        gains, phases = crossovers(loop)
        out[name] = {"description": loop["description"], "gain_crossovers": gains,
                     "phase_crossovers": phases, "closed_loop": closed_loop(loop),
                     "scan_rad_s": [float(loop["lo"]), float(loop["hi"])]}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
