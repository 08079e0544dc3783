"""Analyses against closed forms and against the command's JSON."""

import math

import numpy as np
import pytest

import locus


def test_margin_of_a_third_order_lag_closed_form():
    # L = 2/(s+1)^3: phase -3 atan(w) = -180 deg at w = sqrt(3), |L| = 2/8 there;
    # |L| = 1 at 1 + w^2 = 2^(2/3).
    gm, pm, wcg, wcp = locus.margin(locus.tf([2], [1, 3, 3, 1]))
    assert wcg == pytest.approx(math.sqrt(3.0), rel=1e-12)
    assert gm == pytest.approx(4.0, rel=1e-12)
    w = math.sqrt(2.0 ** (2.0 / 3.0) - 1.0)
    assert wcp == pytest.approx(w, rel=1e-12)
    assert pm == pytest.approx(180.0 - 3.0 * math.degrees(math.atan(w)), rel=1e-12)


def test_margin_with_exact_delay_closed_form():
    # L = K exp(-sT)/s: w_c = K, PM = 90 - K T (deg); phase crossover pi/(2T), GM = pi/(2 T K).
    K, T = 1.0, 0.5
    gm, pm, wcg, wcp = locus.margin(locus.tf([K], [1, 0], delay=T))
    assert wcp == pytest.approx(K, rel=1e-12)
    assert pm == pytest.approx(90.0 - math.degrees(K * T), rel=1e-12)
    assert wcg == pytest.approx(math.pi / (2 * T), rel=1e-12)
    assert gm == pytest.approx(math.pi / (2 * T * K), rel=1e-9)


def test_margin_without_crossovers_is_inf_and_nan():
    gm, pm, wcg, wcp = locus.margin(locus.tf([0.5], [1, 1]))
    assert math.isinf(gm) and math.isinf(pm)
    assert math.isnan(wcg) and math.isnan(wcp)


def test_stability_margins_mirror_the_margins_json(locus_json):
    expr = "exp(-0.5*s)/s"
    r = locus.stability_margins(locus.parse(expr))
    j = locus_json("margins", expr, "--json")
    assert r.to_dict() == j
    assert r.phase_margin_deg == j["phase_margin_deg"]
    assert r.gain_margin == j["gain_margin"]
    assert [g.omega_rad_s for g in r.gain_crossovers] == [
        g["omega_rad_s"] for g in j["gain_crossovers"]]
    assert r.phase_crossover_frequencies.tolist() == [
        p["omega_rad_s"] for p in j["phase_crossovers"]]
    assert r.gain_margins.tolist() == [p["gain_margin"] for p in j["phase_crossovers"]]
    assert r.closed_loop_stable is j["closed_loop_stable"] is True
    assert r.delay_margins_s.dtype == np.float64
    # every phase crossover of the delay: w_k = (pi/2 + 2 pi k)/T, gain margin w_k
    w = r.phase_crossover_frequencies
    k = np.arange(w.size)
    np.testing.assert_allclose(w, (math.pi / 2 + 2 * math.pi * k) / 0.5, rtol=1e-12)
    np.testing.assert_allclose(r.gain_margins, w, rtol=1e-9)


def test_stability_margins_of_a_scenario_equal_the_command(locus_json):
    r = locus.stability_margins(locus.pilot.scenario("hess-row6", K_e=0.9).loop)
    j = locus_json("margins", "hess-row6", "-p", "K_e=0.9", "--json")
    assert r.to_dict() == j


def test_bode_at_given_frequencies_closed_form():
    w = np.logspace(-2, 2, 9)
    b = locus.bode(locus.tf([1], [1, 1], delay=0.2), omega=w)
    assert b.omega.dtype == b.magnitude_db.dtype == b.phase_deg.dtype == np.float64
    assert b.omega.shape == b.magnitude_db.shape == b.phase_deg.shape == (9,)
    np.testing.assert_allclose(b.magnitude_db, -10 * np.log10(1 + w**2), rtol=1e-12,
                               atol=1e-13)
    # continuous phase: below -180 deg at 100 rad/s (delay 0.2 s: -1146 deg), not wrapped
    np.testing.assert_allclose(b.phase_deg, -np.degrees(np.arctan(w) + 0.2 * w), rtol=1e-12)


def test_bode_default_grid_is_ascending_and_adaptive():
    b = locus.bode(locus.tf([1], [1, 0.2, 1]))
    assert b.omega.size >= 200 and np.all(np.diff(b.omega) > 0)
    # resonance peak 1/(2 zeta sqrt(1 - zeta^2)), zeta = 0.1
    assert b.magnitude_db.max() == pytest.approx(-20 * math.log10(0.2 * math.sqrt(0.99)), abs=1e-3)
    with pytest.raises(locus.InputError):
        locus.bode(locus.tf([1], [1, 1]), omega=[1.0, -1.0])


def test_nyquist_and_nichols_data():
    g = locus.tf([1], [1, 1])
    w = np.array([0.5, 1.0, 2.0])
    n = locus.nyquist(g, omega=w)
    np.testing.assert_allclose(n.real + 1j * n.imag, 1 / (1 + 1j * w), rtol=1e-14)
    nd = locus.nyquist(g)
    assert nd.real.shape == nd.imag.shape == nd.omega.shape
    c = locus.nichols(g, omega=w)
    np.testing.assert_allclose(c.phase_deg, -np.degrees(np.arctan(w)), rtol=1e-13)


def test_root_locus_special_points_closed_form():
    # 1 + K/(s(s+2)): breakaway s = -1 at K = 1; asymptotes at -1, +-90 deg.
    r = locus.root_locus(locus.tf([1], [1, 2, 0]))
    assert r.asymptote_centroid == pytest.approx(-1.0, abs=1e-14)
    np.testing.assert_allclose(sorted(r.asymptote_angles_deg), [-90.0, 90.0])
    assert len(r.breakaway) == 1
    assert r.breakaway[0].s == pytest.approx(-1.0, abs=1e-12)
    assert r.breakaway[0].gain == pytest.approx(1.0, rel=1e-12)
    assert len(r.branches) == 2 == len(r.branch_gains)
    for b, k in zip(r.branches, r.branch_gains):
        assert b.dtype == np.complex128 and k.dtype == np.float64 and b.shape == k.shape
        assert k[0] == 0.0 and np.all(np.diff(k) >= 0)
        # every point is a root of s^2 + 2 s + K
        np.testing.assert_allclose(b**2 + 2 * b + k, 0, atol=1e-9 * (1 + np.abs(b) ** 2).max())
    assert r.diagnostics.traced and r.diagnostics.complete


def test_root_locus_window_and_gains():
    r = locus.root_locus(locus.tf([1], [1, 2, 0]), gains=(0, 10), window=(-3, 1, -2, 2))
    assert r.diagnostics.gain_max == pytest.approx(10.0)
    for b in r.windowed_branches:
        inside = ~np.isnan(b)
        assert np.all(np.abs(b[inside].imag) <= 2)
    assert any(np.isnan(b).any() for b in r.windowed_branches)  # |Im| = 3 at K = 10


def test_jw_crossings_closed_forms():
    # 1 + K/(s(s+1)(s+2)): w = sqrt(2), K = 6
    c = locus.jw_crossings(locus.tf([1], [1, 3, 2, 0]))
    assert c[0].omega_rad_s == pytest.approx(math.sqrt(2), rel=1e-12)
    assert c[0].gain == pytest.approx(6.0, rel=1e-12)
    # 1 + K exp(-s)/s: w = pi/2, K = pi/2 (exact delay, no Pade)
    c = locus.jw_crossings(locus.tf([1], [1, 0], delay=1.0))
    assert c[0].omega_rad_s == pytest.approx(math.pi / 2, rel=1e-12)
    assert c[0].gain == pytest.approx(math.pi / 2, rel=1e-12)


def test_closed_loop_poles_shapes_and_values():
    g = locus.tf([1], [1, 2, 0])
    p = locus.closed_loop_poles(g, 5.0)  # s^2 + 2 s + 5: -1 +- 2j
    assert p.shape == (2,) and p.dtype == np.complex128
    np.testing.assert_allclose(sorted(p, key=lambda z: z.imag), [-1 - 2j, -1 + 2j], rtol=1e-14)
    q = locus.closed_loop_poles(g, [0.0, 1.0, 5.0])
    assert q.shape == (3, 2)
    np.testing.assert_allclose(np.sort_complex(q[0]), [-2, 0], atol=1e-14)
    with pytest.raises(locus.InputError):
        locus.closed_loop_poles(locus.tf([1], [1, 0], delay=1.0), 1.0)


def test_errors_are_value_and_arithmetic_errors():
    assert issubclass(locus.InputError, ValueError)
    assert issubclass(locus.NumericalError, ArithmeticError)
    with pytest.raises(locus.InputError):
        locus.root_locus(locus.tf([1, 0, 0], [1, 1]))  # improper
    with pytest.raises(locus.InputError):
        locus.stability_margins(locus.tf([1], [1, 1], delay=1.0), pade=99)


def test_help_explains_method_and_limits():
    doc = locus.margin.__doc__
    for words in ("(gm, pm, wcg, wcp)", "rad/s", "Method", "Limits", "exact"):
        assert words in doc


def test_disk_margins_balanced_closed_form_and_the_margins_json():
    # L = 2/(s+1)^3 is stable in closed loop; alpha = 1/max|S - 1/2| over w, with S = 1/(1 + L).
    L = locus.tf([2], [1, 3, 3, 1])
    dm, dgm, dpm = locus.disk_margins(L)
    w = np.logspace(-3, 3, 200001)
    s = 1j * w
    S = 1.0 / (1.0 + 2.0 / (s + 1.0) ** 3)
    alpha_grid = 1.0 / np.abs(S - 0.5).max()
    assert dm == pytest.approx(alpha_grid, rel=1e-7) and dm <= alpha_grid * (1 + 1e-12)
    # balanced disk: lo = (2 - a)/(2 + a), hi = 1/lo, theta = 2 atan(a/2)
    assert dgm == pytest.approx(20 * math.log10((2 + dm) / (2 - dm)), rel=1e-12)
    assert dpm == pytest.approx(math.degrees(2 * math.atan(dm / 2)), rel=1e-12)
    r = locus.disk_margins(L, full=True)
    d = locus.stability_margins(L).closed_loop["disk_margin"]
    assert r.margin.alpha == pytest.approx(d["alpha"], rel=1e-14)
    assert r.closed_loop_stable is True and r.curve_alpha.shape == r.curve_omega.shape
    # skew 1: alpha = 1/Ms
    ms = locus.stability_margins(L).closed_loop["sensitivity_peak"]["ms"]
    assert locus.disk_margins(L, skew=1.0)[0] == pytest.approx(1.0 / ms, rel=1e-10)


def test_disk_margins_equal_python_control(control):
    L = locus.tf([2], [1, 3, 3, 1])
    w = np.logspace(-2, 2, 20001)
    for skew in (0.0, 1.0, -1.0):
        theirs = control.disk_margins(control.tf([2], [1, 3, 3, 1]), w, skew=skew)
        ours = locus.disk_margins(L, skew=skew)
        assert ours[0] == pytest.approx(theirs[0], rel=1e-6)
        assert ours[1] == pytest.approx(theirs[1], rel=1e-5)
        assert ours[2] == pytest.approx(theirs[2], rel=1e-5)
