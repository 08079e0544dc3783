"""Sweeps and solve: structured arrays, threads, and agreement with the single-point analyses."""

import math

import numpy as np
import pytest

import locus


def test_sweep_is_the_single_point_analysis_and_thread_independent():
    k = np.linspace(0.5, 1.5, 5)
    a = locus.sweep("hess-row6", {"K_e": k}, measures=["phase_margin_deg", "jw_crossing"],
                    jobs=1)
    b = locus.sweep("hess-row6", {"K_e": k}, measures=["phase_margin_deg", "jw_crossing"],
                    jobs=2)
    assert a.shape == (5,)
    assert a.dtype.names == ("point", "K_e", "phase_margin_deg", "jw_crossing_rad_s",
                             "jw_crossing_gain", "error")
    assert a.dtype["point"] == np.int64 and a.dtype["phase_margin_deg"] == np.float64
    assert a.tobytes() == b.tobytes()
    np.testing.assert_array_equal(a["K_e"], k)
    assert a["point"].tolist() == list(range(5))
    for row in a:
        pm = locus.stability_margins(locus.pilot.scenario("hess-row6", K_e=row["K_e"]).loop)
        assert row["phase_margin_deg"] == pm.phase_margin_deg
        assert row["error"] == ""
    # the crossing gain does not depend on the nominal K_e
    np.testing.assert_allclose(a["jw_crossing_gain"], a["jw_crossing_gain"][0], rtol=1e-9)


def test_sweep_of_an_expression_closed_form_and_grid_order():
    # K exp(-T s)/s: PM = 90 - K T (deg)
    r = locus.sweep("K*exp(-T*s)/s", {"K": [0.5, 1.0], "T": [0.1, 0.2, 0.3]},
                    measures=["phase_margin_deg"], jobs=2)
    assert r.shape == (6,)
    assert r["K"].tolist() == [0.5, 0.5, 0.5, 1.0, 1.0, 1.0]  # first axis slowest
    np.testing.assert_allclose(r["phase_margin_deg"], 90 - np.degrees(r["K"] * r["T"]),
                               rtol=1e-12)


def test_sweep_errors():
    with pytest.raises(locus.InputError):
        locus.sweep("hess-row6", {"K_x": [1.0]})
    with pytest.raises(locus.InputError):
        locus.sweep("hess-row6", {"K_e": [1.0]}, measures=["no_such_measure"])
    with pytest.raises(locus.InputError):
        locus.sweep("hess-row6", {"K_e": []})


def test_solve_closed_form():
    # PM = 90 - K T deg = 45 at T = 0.5: K = (pi/4)/0.5
    r = locus.solve("K*exp(-0.5*s)/s", "K", "phase_margin_deg", 45.0, bracket=(0.5, 3.0))
    assert r.value == pytest.approx(math.pi / 2, rel=1e-9)
    assert abs(r.residual) <= r.residual_tolerance
    with pytest.raises(locus.InputError):
        locus.solve("K*exp(-0.5*s)/s", "K", "phase_margin_deg", 45.0, bracket=(2.0, 3.0))


def test_measures_lists_columns():
    names = dict(locus.measures())
    assert names["jw_crossing"] == ["jw_crossing_rad_s", "jw_crossing_gain"]
