"""The pilot model, the scenarios and the paper from Python."""

import json
import math

import numpy as np
import pytest

import locus


def test_row6_inner_closed_loop_is_table1s():
    # structural_model.hpp: row 6 of Table 1 gives 100 (s + 5) / (s^3 + 19.14 s^2 + 1170.7 s + 500)
    row6 = locus.pilot.scenario("hess-row6")
    g = row6.pilot.inner_closed_loop()
    scale = g.den[0]
    np.testing.assert_allclose(g.num / scale, [100.0, 500.0], rtol=1e-12)
    np.testing.assert_allclose(g.den / scale, [1.0, 19.14, 1170.7, 500.0], rtol=1e-12)


def test_scenario_overrides_and_parameters():
    base = locus.pilot.scenario("hess-row6")
    s = locus.pilot.scenario("hess-row6", K_e=0.9)
    assert s.gain_name == "K_e" and s.nominal_gain == 0.9 and s.pilot.K_e == 0.9
    assert s.values["K_e"] == 0.9 and base.values["K_e"] == base.pilot.K_e
    p = s.pilot.parameters
    assert list(p) == locus.pilot.parameter_names()
    assert p["k"] == 1 and p["T2"] is None  # row 6: k = 1, T2 not used
    # L is linear in K_e: the loop at 0.9 is 0.9 times the per-unit-gain function of the default
    w = np.array([0.3, 0.8, 2.0])
    np.testing.assert_allclose(s.loop.frequency_response(w),
                               0.9 * base.gain_function.frequency_response(w), rtol=1e-12)
    names = [q.name for q in locus.pilot.parameters("hess-row6")]
    assert "K_e" in names and "K_v" in names
    assert ("hess-row6" in [n for n, _ in locus.pilot.scenarios()])


def test_scenario_errors_name_the_key():
    with pytest.raises(locus.InputError) as info:
        locus.pilot.scenario("hess-row6", K_x=1.0)
    assert info.value.key == "K_x" or "K_x" in str(info.value)
    with pytest.raises(locus.InputError):
        locus.pilot.scenario("hess-row7")
    with pytest.raises(locus.InputError) as info:
        locus.pilot.structural_model(k=1, K_e=-1.0)
    assert "K_e" in str(info.value) or "K1" in str(info.value)


def test_table1_row6_parameters():
    m = locus.pilot.table1(6)
    assert m.k == 1 and m.K_e == 0.77
    assert math.isnan(m.T2)


def test_paper_summary_equals_the_command(locus_cli, tmp_path):
    summary = locus.paper.reproduce(tmp_path / "py")
    with open(tmp_path / "py" / "summary.json") as f:
        assert json.load(f) == summary
    rc, _, err = locus_cli("paper", "--out", str(tmp_path / "cli"))
    assert rc == 0, err
    with open(tmp_path / "cli" / "summary.json") as f:
        cmd = json.load(f)
    cmd.pop("files")
    cmd.pop("time_histories", None)
    assert summary == cmd
    # and the Fig. 10 loop from the scenario gives the same margins
    r = locus.stability_margins(locus.pilot.scenario("hess-row6").loop)
    assert summary["fig10"]["phase_margin_deg"] == r.phase_margin_deg
    assert summary["fig10"]["crossover_rad_s"] == r.phase_margin_omega_rad_s
    assert {c["verdict"] for c in summary["claims"]} <= {"agree", "disagree", "gap"}
