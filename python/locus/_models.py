"""Models: transfer functions, the expression parser, interconnections, Pade approximants."""

import functools
import numbers

import numpy as np

from . import _locus
from ._errors import input_error
from ._locus import TransferFunction


def tf(num, den, delay=0.0):
    """A transfer function N(s)/D(s) exp(-delay s).

    Parameters
    ----------
    num, den : array_like of float
        Coefficients of N and D, highest power of s first (numpy.polyval's order, as
        python-control's ``tf`` takes them): ``tf([1, 2], [1, 3, 2])`` is (s+2)/(s^2+3s+2).
    delay : float, optional
        Exact input delay T >= 0, seconds (default 0). It stays exact in every analysis unless
        a ``pade`` order is asked for.

    Returns
    -------
    TransferFunction

    Raises
    ------
    InputError
        Zero denominator, negative or non-finite delay.
    """
    return TransferFunction(num, den, float(delay))


def parse(text, /, **parameters):
    """Parse a transfer-function expression in s, as the command line's MODEL.

    Parameters
    ----------
    text : str
        For example ``"0.77*exp(-0.5*s)/s"`` or ``"K*exp(-tau*s)/(s*(s+1))"``. Operators
        ``+ - * / ^`` (integer powers), parentheses and ``exp(-T*s)`` for a delay (T >= 0, s);
        implicit multiplication is not accepted.
    **parameters : float
        Values of the names the expression uses (``K=2, tau=0.3``).

    Returns
    -------
    TransferFunction

    Raises
    ------
    InputError
        With ``position`` (0-based character offset) and ``text`` of the offending part, the
        message ``locus`` prints for the same expression.
    """
    return _locus.parse(text, {k: float(v) for k, v in parameters.items()})


def _coefficients(c, what):
    """A 1-D float array from a SISO coefficient container (plain, or python-control's [[c]])."""
    try:
        a = np.asarray(c, dtype=float)
    except (ValueError, TypeError):
        a = None
    if a is None or a.ndim not in (1, 3):
        if isinstance(c, (list, tuple)) and len(c) == 1 and len(c[0]) == 1:
            return np.asarray(c[0][0], dtype=float)
        raise input_error("expected the coefficients of a SISO system", input=what)
    if a.ndim == 3:
        if a.shape[:2] != (1, 1):
            raise input_error(f"a {a.shape[0]}x{a.shape[1]} system is not SISO", input=what)
        a = a[0, 0]
    return a


def as_tf(sys):
    """The locus TransferFunction of ``sys``.

    Accepts a TransferFunction (returned as is), a number (a static gain), an expression string
    (``parse``) or any object with ``num`` and ``den`` attributes (highest power first; SISO
    python-control transfer functions, whose ``num`` is ``[[array]]``) and an optional numeric
    ``delay`` attribute (s). A python-control StateSpace is converted with ``from_control``.
    """
    if isinstance(sys, TransferFunction):
        return sys
    if isinstance(sys, numbers.Real):
        return TransferFunction([float(sys)], [1.0])
    if isinstance(sys, str):
        return parse(sys)
    num = getattr(sys, "num", None)
    den = getattr(sys, "den", None)
    if num is None or den is None:
        if hasattr(sys, "A") and hasattr(sys, "B"):
            return from_control(sys)
        raise TypeError(f"cannot use a {type(sys).__name__} as a transfer function: give a "
                        "locus.TransferFunction, a number, an expression, or an object with "
                        "num and den (highest power first)")
    delay = getattr(sys, "delay", 0.0)
    delay = float(delay) if isinstance(delay, numbers.Real) else 0.0
    return TransferFunction(_coefficients(num, "num"), _coefficients(den, "den"), delay)


def series(*systems):
    """The product sys1 sys2 ... (delays add).

    Parameters
    ----------
    *systems : TransferFunction or anything ``as_tf`` accepts
    """
    if not systems:
        raise input_error("give at least one system", input="series")
    return functools.reduce(_locus.series, (as_tf(s) for s in systems))


def parallel(*systems):
    """The sum sys1 + sys2 + ... (the delays must be equal: else InputError, use ``pade``)."""
    if not systems:
        raise input_error("give at least one system", input="parallel")
    return functools.reduce(_locus.parallel, (as_tf(s) for s in systems))


def feedback(sys1, sys2=1, sign=-1):
    """Closed loop from r to y with forward path sys1 and feedback path sys2.

    ``sys1 / (1 + sys1 sys2)`` for sign = -1 (negative feedback, the default, python-control's
    convention), ``sys1 / (1 - sys1 sys2)`` for sign = +1. Both must be delay-free (a delay
    inside a loop gives a quasi-polynomial: substitute a Pade approximant first,
    ``as_tf(g)`` with ``to_control``'s ``pade`` or ``locus._locus.substitute_pade``).
    """
    if sign not in (-1, 1):
        raise input_error("sign must be -1 (negative feedback) or +1", input="sign",
                          text=str(sign))
    return _locus.feedback(as_tf(sys1), as_tf(sys2), int(sign))


def pade(T, n=1, numdeg=None):
    """Pade approximant of exp(-T s), as python-control's ``pade``.

    Parameters
    ----------
    T : float
        Delay, s (>= 0).
    n : int
        Denominator degree N (1 <= N <= 40; the roots are certified).
    numdeg : int, optional
        Numerator degree M (default N; a negative value counts from N: N + numdeg).

    Returns
    -------
    num, den : numpy.ndarray
        Coefficients in s, highest power first, den monic (leading coefficient 1), as
        python-control returns them. T = 0 gives ([1.], [1.]).

    Notes
    -----
    The coefficients are formed exactly in x = sT and the roots polished in extended
    precision (``locus pade``); ``locus._locus.pade_approximant`` also gives the poles, zeros
    and the band where the phase error stays below 1 degree.
    """
    if numdeg is None:
        numdeg = n
    elif numdeg < 0:
        numdeg += n
    p = _locus.pade_approximant(float(T), int(numdeg), int(n))
    num, den = p.num, p.den
    return num / den[0], den / den[0]


def minreal(sys, tol=None):
    """``sys`` with pole/zero pairs closer than ``tol`` cancelled.

    tol is relative to the larger modulus (absolute below 1); default 1e-8
    (tol::kPoleZeroCancel). The delay is kept.
    """
    g, _ = _locus.minreal(as_tf(sys), 0.0 if tol is None else float(tol))
    return g


def poles(sys):
    """Poles of sys (roots of the denominator), complex128 array, rad/s.

    A delay adds no poles (exp(-Ts) is entire).
    """
    return as_tf(sys).poles()


def zeros(sys):
    """Zeros of sys (roots of the numerator), complex128 array, rad/s."""
    return as_tf(sys).zeros()


def load_model(spec, /, **parameters):
    """Resolve a MODEL as every ``locus`` command does: an expression, a built-in scenario
    name (``"hess-row6"``) or a scenario file (``.toml``), with parameter overrides.

    Returns
    -------
    ModelSource
        ``loop`` (L at its nominal gain, exact delay), ``gain_name``, ``nominal_gain``,
        ``assumptions``, ``kind``, ``description``.
    """
    return _locus.load_model(spec, {k: float(v) for k, v in parameters.items()})


def from_control(sys):
    """A locus TransferFunction from a python-control system (imports ``control`` here only).

    Parameters
    ----------
    sys : control.TransferFunction or control.StateSpace
        Continuous-time and SISO.
    """
    import control  # noqa: F401  (python-control is optional; needed only here)

    if getattr(sys, "dt", 0) not in (0, None):
        raise input_error("a discrete-time system (dt = %r) has no continuous transfer "
                          "function" % (sys.dt,), input="from_control")
    if not isinstance(sys, control.TransferFunction):
        sys = control.tf(sys)
    return TransferFunction(_coefficients(sys.num, "num"), _coefficients(sys.den, "den"))


def to_control(g, pade=None):
    """A python-control TransferFunction of ``g`` (imports ``control`` here only).

    python-control has no exact delay: a ``g`` with a delay needs ``pade=N``, the [N/N]
    approximant that replaces it (else InputError).
    """
    import control

    g = as_tf(g)
    if g.delay > 0.0:
        if pade is None:
            raise input_error("python-control has no exact delay: give pade=N to replace "
                              "exp(-%gs) by its [N/N] approximant" % g.delay, input="to_control")
        g = _locus.substitute_pade(g, int(pade))
    return control.tf(g.num, g.den)
