"""python-control interoperability (skipped when python-control is not importable)."""

import math

import numpy as np
import pytest

import locus


def test_round_trip(control):
    g = control.tf([1, 2], [1, 3, 2, 0])
    h = locus.from_control(g)
    assert h.num.tolist() == [1.0, 2.0] and h.den.tolist() == [1.0, 3.0, 2.0, 0.0]
    back = locus.to_control(h)
    np.testing.assert_allclose(back.num[0][0], [1.0, 2.0])
    ss = control.ss(g)
    np.testing.assert_allclose(np.sort_complex(locus.from_control(ss).poles()),
                               np.sort_complex(h.poles()), atol=1e-10)
    with pytest.raises(locus.InputError):
        locus.to_control(locus.tf([1], [1, 0], delay=0.5))


def test_margin_agrees_with_python_control(control):
    for num, den in (([2], [1, 3, 3, 1]), ([10], [1, 6, 11, 6]), ([4], [1, 2, 2, 0])):
        ours = locus.margin(locus.tf(num, den))
        theirs = control.margin(control.tf(num, den))
        np.testing.assert_allclose(ours, theirs, rtol=1e-6, atol=1e-9)  # PM = 0 for the last


def test_delay_loop_against_pade_in_python_control(control):
    # python-control has no exact delay: with a Pade-10 approximant its margins approach ours
    g = locus.tf([1], [1, 1, 0], delay=0.3)
    ours = locus.margin(g)
    theirs = control.margin(locus.to_control(g, pade=10))
    np.testing.assert_allclose(ours, theirs, rtol=1e-6)


def test_pade_equals_python_control(control):
    for T, n, m in ((0.5, 4, None), (2.0, 6, 3), (1.0, 3, -2)):
        num, den = locus.pade(T, n, m)
        cnum, cden = control.pade(T, n, m)
        np.testing.assert_allclose(num, cnum, rtol=1e-12)
        np.testing.assert_allclose(den, cden, rtol=1e-12)


def test_root_locus_points_are_python_controls_roots(control):
    g = control.tf([1, 3], [1, 5, 6, 0])
    r = locus.root_locus(g)
    ks = np.concatenate(r.branch_gains)[::7]
    theirs = control.root_locus_map(g, gains=ks).loci
    ours = locus.closed_loop_poles(g, ks)
    for a, b in zip(ours, theirs):
        np.testing.assert_allclose(np.sort_complex(a), np.sort_complex(b), atol=1e-8)
    assert math.isfinite(r.asymptote_centroid)
