"""Models: coefficient order, evaluation, the parser, interconnections, Pade, minreal."""

import cmath
import math

import numpy as np
import pytest

import locus


def test_tf_takes_highest_power_first():
    g = locus.tf([1, 2], [1, 3, 2])
    assert g.num.tolist() == [1.0, 2.0]
    assert g.den.tolist() == [1.0, 3.0, 2.0]
    assert g.num.dtype == np.float64
    assert g.delay == 0.0
    assert sorted(g.poles().real.tolist()) == pytest.approx([-2.0, -1.0], abs=1e-14)
    assert g.zeros().tolist() == pytest.approx([-2.0], abs=1e-14)
    assert g.poles().dtype == np.complex128
    assert g(1.0) == pytest.approx(3.0 / 6.0, rel=1e-15)
    assert g.dc_gain == 1.0


def test_evaluation_with_exact_delay_matches_closed_form():
    g = locus.tf([2.0], [1.0, 1.0], delay=0.5)
    w = np.array([0.1, 1.0, 10.0, 100.0])
    want = 2.0 * np.exp(-0.5j * w) / (1.0 + 1j * w)
    got = g.frequency_response(w)
    assert got.shape == (4,) and got.dtype == np.complex128
    np.testing.assert_allclose(got, want, rtol=1e-14)
    s = np.array([[1 + 1j, -0.5], [2j, 3.0]])
    np.testing.assert_allclose(g(s), 2.0 * np.exp(-0.5 * s) / (s + 1.0), rtol=1e-14)
    assert g(s).shape == (2, 2)
    assert isinstance(g(1j), complex)


def test_parse_matches_tf_and_takes_parameters():
    g = locus.parse("0.77*exp(-0.5*s)/s")
    assert g.num.tolist() == [0.77] and g.den.tolist() == [1.0, 0.0] and g.delay == 0.5
    h = locus.parse("K*exp(-tau*s)/(s*(s+1))", K=2, tau=0.25)
    assert h.num.tolist() == [2.0] and h.den.tolist() == [1.0, 1.0, 0.0] and h.delay == 0.25


def test_parse_error_carries_the_position_the_command_prints(locus_cli):
    with pytest.raises(locus.InputError) as info:
        locus.parse("1/(s+*2)")
    e = info.value
    assert isinstance(e, ValueError)
    assert e.position == 5 and e.text == "*" and e.input == "expression"
    assert str(e).startswith("expression, position 5 ('*'): ")
    rc, _, err = locus_cli("margins", "1/(s+*2)")
    assert rc == 2
    assert err.strip() == "locus: error: MODEL, position 5 ('*'): " + e.message


def test_bad_models_raise_input_error():
    with pytest.raises(locus.InputError):
        locus.tf([1], [0])
    with pytest.raises(locus.InputError) as info:
        locus.tf([1], [1, 1], delay=-1.0)
    assert "delay" in str(info.value)
    with pytest.raises(locus.InputError):
        locus.tf([[1, 2], [3, 4]], [1, 1])
    with pytest.raises(locus.InputError):
        locus.parse("K/s")  # K has no value
    with pytest.raises(TypeError):
        locus.as_tf(object())


def test_interconnections_closed_forms():
    a = locus.tf([1], [1, 1])
    b = locus.tf([1], [1, 2], delay=0.1)
    s = locus.series(a, b)
    assert s.den.tolist() == [1.0, 3.0, 2.0] and s.delay == pytest.approx(0.1)
    p = locus.parallel(a, locus.tf([1], [1, 2]))  # (2s + 3) / (s^2 + 3s + 2)
    assert p.num.tolist() == [2.0, 3.0] and p.den.tolist() == [1.0, 3.0, 2.0]
    f = locus.feedback(a)  # 1 / (s + 2)
    assert f.num.tolist() == [1.0] and f.den.tolist() == [1.0, 2.0]
    f2 = locus.feedback(a, 2.0, sign=+1)  # 1 / (s + 1 - 2)
    assert f2.den.tolist() == [1.0, -1.0]
    assert (a * 3).num.tolist() == [3.0]
    with pytest.raises(locus.InputError):
        locus.parallel(a, b)  # unequal delays
    with pytest.raises(locus.InputError):
        locus.feedback(b)  # a delay inside the loop


def test_pade_as_python_control_documents_it():
    # control.pade's docstring: pade(1, 3) and pade(1, 3, -2)
    num, den = locus.pade(1, 3)
    np.testing.assert_allclose(num, [-1.0, 12.0, -60.0, 120.0], rtol=1e-14)
    np.testing.assert_allclose(den, [1.0, 12.0, 60.0, 120.0], rtol=1e-14)
    num, den = locus.pade(1, 3, -2)
    np.testing.assert_allclose(num, [-6.0, 24.0], rtol=1e-14)
    np.testing.assert_allclose(den, [1.0, 6.0, 18.0, 24.0], rtol=1e-14)
    with pytest.raises(locus.InputError):
        locus.pade(1.0, 41)


def test_minreal_cancels_the_common_factor():
    g = locus.tf([1, 1], [1, 3, 2])  # (s+1)/((s+1)(s+2))
    m = locus.minreal(g)
    np.testing.assert_allclose(m.num / m.den[0], [1.0], rtol=1e-12)
    np.testing.assert_allclose(m.den / m.den[0], [1.0, 2.0], rtol=1e-12)


def test_any_object_with_num_and_den_is_accepted():
    class Siso:  # python-control's layout: num[0][0], den[0][0]
        num = [[np.array([1.0])]]
        den = [[np.array([1.0, 1.0, 0.0])]]

    g = locus.as_tf(Siso())
    assert g.den.tolist() == [1.0, 1.0, 0.0]
    gm, pm, wcg, wcp = locus.margin(Siso())
    assert math.isinf(gm) and math.isnan(wcg)
    assert wcp == pytest.approx(math.sqrt((math.sqrt(5.0) - 1.0) / 2.0), rel=1e-12)
    assert locus.as_tf(2.5).num.tolist() == [2.5]
    assert locus.as_tf("1/(s+1)").den.tolist() == [1.0, 1.0]


def test_str_and_repr():
    g = locus.tf([1, 2], [1, 3, 2], delay=0.5)
    assert "exp(-0.5*s)" in str(g)
    assert repr(g) == "TransferFunction([1.0, 2.0], [1.0, 3.0, 2.0], delay=0.5)"
    assert cmath.isclose(g(0.0), 1.0)
