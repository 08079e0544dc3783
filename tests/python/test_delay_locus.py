"""The exact-delay root locus from Python (locus.root_locus of a loop with a delay), against
closed forms: Lambert W for K exp(-sT)/(s + a), the double root of exp(-s)/s, and the row-6
crossing against the margins."""

import math

import numpy as np
import pytest

import locus

mpmath = pytest.importorskip("mpmath")


def lambert_roots(K, T, a, window, kmax=40):
    """Every root of s + a + K exp(-sT) = 0 inside the window: W_k(-K T e^(aT))/T - a."""
    x0, x1, y0, y1 = window
    z = -K * T * mpmath.e ** (a * T)
    out = []
    for k in range(-kmax, kmax + 1):
        s = complex(mpmath.lambertw(z, k) / T - a)
        if x0 < s.real < x1 and y0 < s.imag < y1:
            out.append(s)
    return out


def test_first_order_lag_with_delay_every_point_and_root_against_lambert_w():
    K, T, a = 2.0, 0.5, 1.0
    g = locus.tf([1.0], [1.0, a], delay=T)
    window = (-12.0, 4.0, -40.0, 40.0)
    r = locus.root_locus(g, gains=(0.0, 20.0), window=window, at_gain=K)
    assert tuple(r.window) == window and not r.window_automatic
    assert r.diagnostics.traced and r.diagnostics.complete
    assert len(r.branches) >= 1 and len(r.branches) == len(r.entries) == len(r.exits)
    for b, k in zip(r.branches, r.branch_gains):
        assert b.dtype == np.complex128 and b.shape == k.shape
        # each point is a root of s + a + K exp(-s T) (relative to the size of the terms)
        res = np.abs(b + a + k * np.exp(-b * T)) / (np.abs(b) + a + np.abs(k * np.exp(-b * T)))
        assert res.max() < 1e-10
    # every closed-loop root inside the window at K, and no other, to 1e-10 relative
    want = lambert_roots(K, T, a, window)
    got = list(r.at_gain.poles)
    assert r.at_gain.converged
    assert len(got) == len(want) and len(want) >= 5
    for s in want:
        d = min(abs(s - p) for p in got)
        assert d <= 1e-10 * max(1.0, abs(s))
    # the boundary crossings carry their gains: s + a + K e^(-sT) = 0 there too
    for c in r.crossings:
        assert abs(c.s + a + c.gain * np.exp(-c.s * T)) <= 1e-9 * (abs(c.s) + a + abs(c.gain))
        assert c.edge in ("bottom", "right", "top", "left")


def test_closed_loop_poles_in_window_equal_lambert_w():
    K, T, a = 5.0, 1.0, 0.0
    window = (-6.0, 2.0, -30.0, 30.0)
    c = locus.closed_loop_poles_in_window(locus.tf([1.0], [1.0, a], delay=T), K, window)
    want = lambert_roots(K, T, a, window)
    assert c.converged and len(c.poles) == len(want)
    for s in want:
        assert min(abs(s - p) for p in c.poles) <= 1e-10 * max(1.0, abs(s))


def test_double_root_of_exp_over_s_at_k_one_over_e():
    # 1 + K e^(-s)/s: s e^s = -K has a double root s = -1 at K = 1/e.
    r = locus.root_locus(locus.tf([1.0], [1.0, 0.0], delay=1.0), window=(-4, 1, -10, 10))
    b = [p for p in r.breakaway if abs(p.s + 1.0) < 1e-6]
    assert len(b) == 1
    assert b[0].s == pytest.approx(-1.0, abs=1e-12)
    assert b[0].gain == pytest.approx(1.0 / math.e, rel=1e-12)
    assert b[0].multiplicity == 2
    # and the first j omega crossing: w = pi/2 at K = pi/2
    assert r.jw_crossings[0].omega_rad_s == pytest.approx(math.pi / 2, rel=1e-12)
    assert r.jw_crossings[0].gain == pytest.approx(math.pi / 2, rel=1e-12)


def test_row6_crossing_equals_the_margins_phase_crossover():
    L = locus.pilot.scenario("hess-row6").loop
    r = locus.root_locus(L)
    assert r.window_automatic and r.diagnostics.complete
    m = locus.stability_margins(L, closed_loop_poles=False)
    p = m.phase_crossovers[0]
    c = r.jw_crossings[0]
    assert c.omega_rad_s == pytest.approx(p.omega_rad_s, rel=1e-10)
    assert c.gain == pytest.approx(p.gain_margin, rel=1e-10)
    re0, re1, im0, im1 = r.window
    assert re0 < 0.0 < re1 and im0 < c.omega_rad_s < im1


def test_pade_keeps_the_rational_locus_and_errors_name_the_window():
    g = locus.tf([1.0], [1.0, 0.0], delay=1.0)
    t = locus.root_locus(g, pade=4)
    assert t.diagnostics.traced and len(t.branches) == 5 and not hasattr(t, "crossings")
    with pytest.raises(locus.InputError, match="window"):
        locus.root_locus(g, window=(1, -1, -1, 1))
