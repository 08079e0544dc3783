"""locus: root-locus and stability analysis of pilot/vehicle loops, from Python.

The analyses run in the C++ library (the compiled extension ``locus._locus``) with the GIL
released; results are NumPy arrays and objects with attributes. Coefficients are given highest
power of s first, as NumPy and python-control write them; frequencies are in rad/s, delays in s,
phases in degrees, gains as ratios unless a name says ``_db``.

Models
    tf, parse, series, parallel, feedback, pade, minreal, poles, zeros, as_tf,
    from_control, to_control, load_model, TransferFunction
Analyses
    margin, stability_margins, disk_margins, root_locus (exact-delay locus in a window for a
    delay loop),
    bode, nyquist, nichols, closed_loop_poles, closed_loop_poles_in_window, jw_crossings
Studies
    sweep, solve
The pilot model and the paper
    locus.pilot (scenario, structural_model, ...), locus.paper (reproduce)
Errors
    InputError (a ValueError: message, input, position, ...), NumericalError (an
    ArithmeticError)
"""

from . import _locus
from ._locus import (
    InputError,
    NumericalError,
    TransferFunction,
    StabilityMargins,
    RootLocus,
    FrequencyData,
    NyquistData,
    SolveResult,
    SPlaneWindow,
    WindowCrossing,
)
from ._models import (
    tf,
    parse,
    series,
    parallel,
    feedback,
    pade,
    minreal,
    poles,
    zeros,
    as_tf,
    from_control,
    to_control,
    load_model,
)
from ._analyses import (
    margin,
    stability_margins,
    disk_margins,
    root_locus,
    bode,
    nyquist,
    nichols,
    closed_loop_poles,
    closed_loop_poles_in_window,
    jw_crossings,
)
from ._studies import sweep, solve, measures
from . import pilot, paper
from ._version import __version__

# Tracebacks name the classes as users import them (locus.InputError, not locus._locus...).
for _cls in (InputError, NumericalError, TransferFunction, StabilityMargins, RootLocus,
             FrequencyData, NyquistData, SolveResult, SPlaneWindow, WindowCrossing):
    _cls.__module__ = "locus"
del _cls

__all__ = [
    "InputError", "NumericalError", "TransferFunction", "StabilityMargins", "RootLocus",
    "FrequencyData", "NyquistData", "SolveResult", "SPlaneWindow", "WindowCrossing",
    "tf", "parse", "series", "parallel", "feedback", "pade", "minreal", "poles", "zeros",
    "as_tf", "from_control", "to_control", "load_model",
    "margin", "stability_margins", "disk_margins", "root_locus", "bode", "nyquist", "nichols",
    "closed_loop_poles", "closed_loop_poles_in_window", "jw_crossings", "sweep", "solve", "measures", "pilot", "paper",
    "__version__",
]
