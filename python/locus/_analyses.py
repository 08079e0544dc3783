"""Analyses: margins (every crossover), frequency curves, the root locus, closed-loop poles."""

import numbers

import numpy as np

from . import _locus
from ._errors import input_error
from ._models import as_tf


def _range(omega_range):
    if omega_range is None:
        return 0.0, 0.0
    lo, hi = omega_range
    return float(lo), float(hi)


def _loop(sys, pade):
    g = as_tf(sys)
    if pade is not None and g.delay > 0.0:
        g = _locus.substitute_pade(g, int(pade))
    return g


def margin(sys):
    """Gain and phase margins of the unity negative-feedback loop around L = sys.

    python-control's ``margin`` conventions: returns ``(gm, pm, wcg, wcp)``.

    Parameters
    ----------
    sys : TransferFunction or anything ``locus.as_tf`` accepts
        The open loop L(s) = N(s)/D(s) exp(-T s). The delay is exact (no Pade approximant).

    Returns
    -------
    gm : float
        Gain margin as a ratio, 1/|L(j wcg)| (not dB); ``inf`` when there is no phase
        crossover.
    pm : float
        Phase margin, degrees, in (-180, 180]; ``inf`` when there is no gain crossover.
    wcg : float
        Phase-crossover frequency (where gm is measured), rad/s; ``nan`` when none.
    wcp : float
        Gain-crossover frequency (where pm is measured), rad/s; ``nan`` when none.

    Notes
    -----
    Method (``locus margins``): every gain crossover |L(jw)| = 1 and every phase crossover
    arg L(jw) = -180 - 360k deg (any k, on the unwrapped phase, so the crossings a delay alone
    causes are all seen) is bracketed on a grid whose intervals are each proven free of
    crossings, proven monotone or bisected, then refined by safeguarded Newton in ln w to
    1e-12 relative, on the coefficient-based response with the exact delay. With several
    crossovers the headline values follow MATLAB's ``margin``: the gain margin with the
    smallest |gm in dB| and the phase margin with the smallest |pm|.

    Limits: only crossings at finite w > 0 are listed (and w = 0 when L(0) < 0); a phase that
    only tends to -180 deg as w -> 0 or inf gives no crossover (python-control and MATLAB may
    list one at 0 or inf). The reported range is ``DefaultFrequencyRange`` (from the poles,
    zeros and delay); ``stability_margins`` gives every crossover, the delay margins, the
    Nyquist stability verdict and the notes.
    """
    return _locus.margin(as_tf(sys))


def stability_margins(sys, pade=None, omega_range=None, closed_loop_poles=True):
    """Every crossover, margin and the closed-loop stability of the loop around L = sys.

    Parameters
    ----------
    sys : TransferFunction or anything ``locus.as_tf`` accepts
        The open loop L(s).
    pade : int, optional
        Replace the delay by its [N/N] Pade approximant first (default: exact delay).
    omega_range : (float, float), optional
        Range of the reported crossovers, rad/s (default: from the poles, zeros and delay).
        The Nyquist count always covers all frequencies.
    closed_loop_poles : bool
        Compute the closed-loop-pole second opinion (default True).

    Returns
    -------
    StabilityMargins
        The attributes of ``locus margins --json`` (``to_dict()`` is that JSON): the lists
        ``gain_crossovers`` (omega_rad_s, phase_margin_deg, delay_margin_s, ...) and
        ``phase_crossovers`` (omega_rad_s, gain_margin, gain_margin_db, ...), their NumPy
        columns (``gain_crossover_frequencies``, ``phase_margins_deg``, ``delay_margins_s``,
        ``phase_crossover_frequencies``, ``gain_margins``), the headline ``gain_margin``,
        ``gain_margin_db``, ``phase_margin_deg``, ``delay_margin_s`` with their frequencies,
        ``closed_loop_stable`` (Nyquist, True/False/None), ``nyquist``, ``closed_loop_poles``
        and ``notes``. Margins without a crossover are inf, their frequencies nan.

    Notes
    -----
    Method and limits as ``help(locus.margin)``; delay margin per gain crossover
    (PM wrapped to [0, 360) deg, in rad) / w_c, MATLAB allmargin's DelayMargin.
    """
    lo, hi = _range(omega_range)
    return _locus.stability_margins(as_tf(sys), 0 if pade is None else int(pade), lo, hi,
                                    bool(closed_loop_poles))


def disk_margins(sys, skew=0.0, omega_range=None, full=False):
    """Disk margin of the unity negative-feedback loop around L = sys (exact delay).

    python-control's ``disk_margins(L, omega, skew)`` conventions for the result, without its
    frequency grid: the smallest alpha over all frequencies is found and refined (not sampled).

    Parameters
    ----------
    sys : TransferFunction or anything ``locus.as_tf`` accepts
        The open loop L(s).
    skew : float
        sigma: 0 balanced (S - T)/2, 1 the sensitivity S, -1 the complementary T.
    omega_range : (float, float), optional
        Frequencies searched, rad/s (default: from the poles, zeros and delay).
    full : bool
        Return the whole ``DiskMarginReport`` (frequency, interval, curve, notes) instead.

    Returns
    -------
    DM : float
        The disk margin alpha_min = 1 / max_w |S + (sigma - 1)/2|.
    DGM : float
        Disk-based gain margin, dB: min(-gain_lo_db, gain_hi_db) (inf when unbounded).
    DPM : float
        Disk-based phase margin, deg.

    Notes
    -----
    Seiler, Packard and Gahinet (IEEE CSM 2020), as python-control's and MATLAB's: alpha(w) =
    1/|S(jw) + (sigma - 1)/2| is minimised as the peak of |S + (sigma - 1)/2| (the search of the
    closed-loop peaks of ``locus margins``: a grid refined around 1 + L, then the zero of
    d ln|F|/d ln w by Brent's method). The gain interval and phase margin follow from alpha in
    closed form. Meaningful only for a stable closed loop; the Nyquist verdict is computed
    first (``report.closed_loop_stable``; a note says when it is not stable or undecided).
    """
    lo, hi = _range(omega_range)
    r = _locus.disk_margins(as_tf(sys), float(skew), lo, hi)
    if full:
        return r
    v = r.margin
    return v.alpha, min(-v.gain_lo_db, v.gain_hi_db), v.phase_deg


def bode(sys, omega=None, omega_range=None, points=None, pade=None, adaptive=True):
    """Bode data of sys: magnitude (dB) and unwrapped phase (deg) against omega (rad/s).

    Parameters
    ----------
    omega : array_like, optional
        Frequencies, rad/s (> 0). Default: ``points`` log-spaced points over ``omega_range``
        (default range from the poles, zeros and delay; 200 points) plus, when ``adaptive``,
        points at resonances, crossovers and steep phase changes.
    pade : int, optional
        Replace the delay by its [N/N] Pade approximant (default: exact delay).

    Returns
    -------
    FrequencyData
        ``omega`` (rad/s), ``magnitude_db`` (20 log10 |L|), ``phase_deg`` (continuous: from
        the factored response, so the phase of a delay decreases without wrapping), float64
        arrays of one length; ``range``, ``notes``.
    """
    g = _loop(sys, pade)
    if omega is not None:
        return _locus.bode_at(g, np.asarray(omega, dtype=float))
    lo, hi = _range(omega_range)
    return _locus.bode(g, lo, hi, 0 if points is None else int(points), bool(adaptive))


def nyquist(sys, omega=None, omega_range=None, points=None, pade=None, adaptive=True):
    """Nyquist data of sys: L(j omega) for omega > 0 (rad/s), exact delay by default.

    Returns
    -------
    NyquistData
        ``omega``, ``real``, ``imag`` (float64 arrays of one length). The negative
        frequencies are the mirror image (conjugates).
    """
    g = _loop(sys, pade)
    if omega is not None:
        return _locus.nyquist_at(g, np.asarray(omega, dtype=float))
    lo, hi = _range(omega_range)
    return _locus.nyquist(g, lo, hi, 0 if points is None else int(points), bool(adaptive))


def nichols(sys, omega=None, omega_range=None, points=None, pade=None, adaptive=True):
    """Nichols data of sys: magnitude (dB) against unwrapped phase (deg), with omega (rad/s).

    Returns
    -------
    FrequencyData
        As ``bode`` (plot ``phase_deg`` on x, ``magnitude_db`` on y).
    """
    g = _loop(sys, pade)
    if omega is not None:
        return _locus.bode_at(g, np.asarray(omega, dtype=float))
    lo, hi = _range(omega_range)
    return _locus.nichols(g, lo, hi, 0 if points is None else int(points), bool(adaptive))


def root_locus(G, gains=None, window=None, pade=None, negative=False, at_gain=None,
               all_points=False):
    """Root locus of 1 + K G(s) = 0: continuous branches and exact special points.

    Parameters
    ----------
    G : TransferFunction or anything ``locus.as_tf`` accepts
        Proper (deg N <= deg D). With a delay (and no ``pade``) the exact-delay locus is traced:
        the branches of D(s) + K N(s) exp(-s T) = 0 inside a window of the s-plane, with no
        approximant (``locus rlocus`` with a delay does the same).
    gains : (float, float) or array_like, optional
        The |K| range (K_min, K_max); an array gives its smallest and largest |K|. Default:
        automatic, up to where every branch is within tolerance of its zero or asymptote,
        past every breakaway and crossing (a delay locus: a decade past the last event in the
        window).
    window : (re_min, re_max, im_min, im_max), optional
        With a delay: the window the exact-delay locus is traced in (1/s, rad/s); default: the
        dominant region (the j omega crossings, the poles, zeros and breakaway points near
        them; ``result.window``, ``result.window_automatic``). Without a delay: a plot window;
        ``result.windowed_branches`` then gives each branch with the points outside it replaced
        by nan (a plotted line breaks there); the trace is the same.
    pade : int, optional
        Trace G with its delay replaced by the [N/N] Pade approximant (a rational locus).
    negative : bool
        The 0-degree locus, K <= 0.
    at_gain : float, optional
        A signed K at which the closed-loop poles are given (``result.at_gain``; with a delay,
        every pole inside the window, certified by the argument principle on its boundary).
    all_points : bool
        Keep every traced point of straight real-axis stretches (default: their ends; rational
        loci only).

    Returns
    -------
    RootLocus
        ``branches`` (list of complex128 arrays, s), ``branch_gains`` (list of float64 arrays,
        signed K, same lengths), ``poles``, ``zeros``, ``asymptote_centroid``,
        ``asymptote_angles_deg``, ``breakaway`` (s, gain, multiplicity), ``departure``,
        ``arrival`` (angles, deg), ``jw_crossings`` (omega_rad_s, gain), ``gain_marks``
        (each branch at |K| = 10^n), ``branch_ends``, ``at_gain``, ``diagnostics``. A delay
        locus adds ``window`` (``SPlaneWindow``), ``window_automatic``, ``crossings`` (every
        ``WindowCrossing`` of the boundary: s, gain, edge, entering) and per branch
        ``entries`` and ``exits`` (a ``WindowCrossing`` or None).

    Notes
    -----
    Predictor-corrector continuation in ln|K| with chord-error step control; breakaway points
    crossed with their local expansion; continuity proven at every decade of |K| by disjoint
    inclusion discs of the roots of D + K N (``diagnostics.certified``). A delay locus proves
    at each checkpoint that the number of roots inside the window (argument principle on its
    boundary) equals the number of branches present; branches start at poles or enter through
    the boundary, and end at zeros or leave through it.
    """
    kmin, kmax = 0.0, 0.0
    if gains is not None:
        k = np.abs(np.asarray(gains, dtype=float).ravel())
        if k.size < 2:
            raise input_error("give (K_min, K_max) or an array of gains", input="gains")
        kmin, kmax = float(k.min()), float(k.max())
        if not kmax > kmin:
            raise input_error("needs K_min < K_max", input="gains")
    box = None
    if window is not None:
        box = [float(v) for v in window]
        if len(box) != 4:
            raise input_error("give (re_min, re_max, im_min, im_max)", input="window")
        x0, x1, y0, y1 = box
        if not (x0 < x1 and y0 < y1):
            raise input_error("needs re_min < re_max and im_min < im_max", input="window")
    g = as_tf(G)
    if g.delay > 0.0 and pade is None:
        return _locus.delay_root_locus(g, box, kmin, kmax, bool(negative),
                                       None if at_gain is None else float(at_gain))
    g = _loop(g, pade)
    r = _locus.root_locus(g, kmin, kmax, bool(negative),
                          None if at_gain is None else float(at_gain), bool(all_points))
    if box is not None:
        x0, x1, y0, y1 = box
        out = []
        for b in r.branches:
            b = b.copy()
            outside = (b.real < x0) | (b.real > x1) | (b.imag < y0) | (b.imag > y1)
            b[outside] = complex(np.nan, np.nan)
            out.append(b)
        r.window = tuple(box)
        r.windowed_branches = out
    return r


def closed_loop_poles_in_window(G, K, window):
    """Every closed-loop pole of 1 + K G = 0 inside a window of the s-plane, exact delay.

    Parameters
    ----------
    G : TransferFunction or anything ``locus.as_tf`` accepts (with or without delay)
    K : float
        Signed gain.
    window : (re_min, re_max, im_min, im_max)
        The rectangle (1/s, rad/s).

    Returns
    -------
    ClosedLoopPolesAtGain
        ``poles`` (complex128), ``converged`` (the count of roots by the argument principle on
        the boundary matched the roots found) and ``message``.
    """
    return _locus.closed_loop_poles_in_window(as_tf(G), float(K), [float(v) for v in window])


def closed_loop_poles(G, K):
    """Closed-loop poles of 1 + K G = 0: the roots of D + K N.

    Parameters
    ----------
    G : TransferFunction (delay-free, proper)
    K : float or array_like
        Signed gain(s).

    Returns
    -------
    numpy.ndarray
        complex128, shape (deg D,) for a scalar K, (len(K), deg D) for an array (each row in
        the root finder's order, not matched to branches: ``root_locus`` gives continuous
        branches).
    """
    g = as_tf(G)
    if isinstance(K, numbers.Real):
        return _locus.closed_loop_poles(g, np.array([float(K)]))[0]
    return _locus.closed_loop_poles(g, np.asarray(K, dtype=float).ravel())


def jw_crossings(G, gain_max=None, negative=False):
    """The j omega axis crossings of 1 + K G = 0 (exact delay by the phase condition).

    Returns
    -------
    list of JwCrossing
        ``omega_rad_s`` (>= 0, rad/s) and ``gain`` (signed K), lowest frequency first.
    """
    return _locus.jw_crossings(as_tf(G), 0.0 if gain_max is None else float(gain_max),
                               bool(negative))
