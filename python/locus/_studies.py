"""Studies: sweeps over parameter grids and inverse questions (``locus sweep``, ``locus solve``)."""

import numpy as np

from . import _locus
from ._errors import input_error


def measures():
    """The measures a sweep can compute: a list of (name, [output columns])."""
    return _locus.measure_list()


def sweep(model, axes, measures=None, jobs=0, pade=None, fixed=None, dataframe=False):
    """Evaluate measures at every point of a parameter grid (``locus sweep``).

    Parameters
    ----------
    model : str
        A MODEL as the commands take it: built-in scenario (``"hess-row6"``), scenario file,
        or expression (its names are the parameters).
    axes : dict of str to array_like
        Parameter name to its values, e.g. ``{"K_e": np.linspace(0.5, 1.5, 101)}``. Several
        axes give their Cartesian product, the first varying slowest.
    measures : list of str, optional
        Measure names or column names (``locus.measures()``), e.g. ``["phase_margin",
        "jw_crossing"]``; default every measure the model has.
    jobs : int
        Threads (0: every core). The result is identical whatever jobs is.
    pade : int, optional
        Replace the loop's delay by its [N/N] Pade approximant (default: exact).
    fixed : dict of str to float, optional
        Other parameters, fixed at every point.
    dataframe : bool
        Return a pandas DataFrame (pandas must be installed) instead of the array.

    Returns
    -------
    numpy.ndarray
        A structured array, one record per point in grid order, fields: ``point`` (int64),
        one float64 field per parameter column (named with its unit, e.g. ``K_e``, ``T1_s``),
        one float64 field per measure column (e.g. ``phase_margin_deg``; boolean columns
        such as ``closed_loop_stable`` hold 1.0/0.0; nan is an empty cell: no crossover or
        undecided), and ``error`` (str, empty when every measure was computed).

    Notes
    -----
    Every point is the single-point analysis of ``locus margins MODEL`` with those values;
    the C++ threads run with the GIL released. Unknown names, bad measures and empty axes
    raise InputError before any point is evaluated; a point that fails is a record whose
    ``error`` says why.
    """
    if not isinstance(model, str):
        raise input_error("give the MODEL as a string (scenario name, file or expression)",
                          input="model")
    if not isinstance(axes, dict) or not axes:
        raise input_error("give the axes as a dict of name to values", input="axes")
    ax = [(str(k), np.asarray(v, dtype=float).ravel().tolist()) for k, v in axes.items()]
    if isinstance(measures, str):
        measures = [measures]
    r = _locus.sweep(model, ax, list(measures or []), int(jobs), 0 if pade is None else int(pade),
                     {k: float(v) for k, v in (fixed or {}).items()})
    errors = r["errors"]
    width = max([1] + [len(e) for e in errors])
    names = ["point"] + r["parameter_columns"] + r["measure_columns"] + ["error"]
    formats = (["i8"] + ["f8"] * (len(r["parameter_columns"]) + len(r["measure_columns"]))
               + [f"U{width}"])
    out = np.empty(len(errors), dtype={"names": names, "formats": formats})
    out["point"] = r["point"]
    for j, c in enumerate(r["parameter_columns"]):
        out[c] = r["parameters"][:, j]
    for j, c in enumerate(r["measure_columns"]):
        out[c] = r["values"][:, j]
    out["error"] = errors
    if dataframe:
        try:
            import pandas
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("locus.sweep(dataframe=True) needs pandas") from e
        return pandas.DataFrame.from_records(out, index="point")
    return out


def solve(model, parameter, measure, target, bracket=None, fixed=None, pade=None,
          rel_tol=None, max_evaluations=None):
    """The value of one parameter at which a measure equals a target (``locus solve``).

    Parameters
    ----------
    model : str
        A MODEL (see ``sweep``).
    parameter : str
        The unknown, e.g. ``"K_e"``.
    measure : str
        A measure column, e.g. ``"phase_margin_deg"``.
    target : float
        The wanted value, in the measure's unit.
    bracket : (float, float), optional
        An interval with a sign change of measure - target; default: searched around the
        parameter's nominal value.
    fixed : dict, optional
        Other parameters' values.
    pade : int, optional
        [N/N] Pade approximant for the delay (default exact).
    rel_tol : float, optional
        Bracket tolerance relative to max(|lo|, |hi|) (default 1e-10).
    max_evaluations : int, optional
        Brent's limit (default 100).

    Returns
    -------
    SolveResult
        ``value``, ``measure_value``, ``residual``, ``bracket``, ``tolerance``,
        ``evaluations``, ``iterations``, ``assumptions``.

    Raises
    ------
    InputError
        The bracket does not bracket; unknown names.
    NumericalError
        Brent does not converge, the measure is undefined inside the bracket, or the point
        found is a jump of the measure.
    """
    return _locus.solve(model, parameter, measure, float(target),
                        None if bracket is None else (float(bracket[0]), float(bracket[1])),
                        {k: float(v) for k, v in (fixed or {}).items()},
                        0 if pade is None else int(pade),
                        0.0 if rel_tol is None else float(rel_tol),
                        0 if max_evaluations is None else int(max_evaluations))
