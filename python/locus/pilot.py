"""Hess's structural model of the pilot and the built-in scenarios (``locus scenarios``).

>>> row6 = locus.pilot.scenario("hess-row6", K_e=0.9)
>>> row6.loop            # L = Y_de Y_p Y_c, exact delay
>>> row6.pilot.parameters
"""

from . import _locus
from ._locus import StructuralModel, Scenario, ScenarioParameter  # noqa: F401


def scenarios():
    """The built-in scenarios: a list of (name, description)."""
    return _locus.scenario_list()


def parameters(name):
    """The parameters of a built-in scenario: a list of ScenarioParameter (name, default
    (None for Table 1's "-"), description with the unit)."""
    return _locus.scenario_parameters(name)


def scenario(name, /, **overrides):
    """A built-in scenario with parameter overrides.

    Parameters
    ----------
    name : str
        ``"hess-row1"`` ... ``"hess-row6"``, ``"hess-fig13"`` (``scenarios()``).
    **overrides : float
        Parameter values (``K_e=0.9``, ``tau0=0.2``, ``K_v=2``); an unknown name raises
        InputError listing the valid ones.

    Returns
    -------
    Scenario
        ``pilot`` (StructuralModel), ``vehicle`` (Y_c), ``loop`` (L as the commands analyse
        it), ``gain_name``, ``nominal_gain``, ``gain_function`` (L / nominal gain),
        ``values``, ``assumptions``.
    """
    return _locus.scenario(name, {k: float(v) for k, v in overrides.items()})


def structural_model(**values):
    """A StructuralModel from named parameters (k, K_e, K_edot, K1, K2, P1, T1, T2, tau0,
    tau1, zeta_n, omega_n; a missing one is unset). Validated: InputError names the
    parameter."""
    return _locus.structural_model({k: float(v) for k, v in values.items()})


def table1(row):
    """The structural-model parameters of Table 1 row 1..6 (unset entries nan)."""
    return _locus.table1_model(int(row))


def parameter_names():
    """The twelve structural-model parameter names in Table 1's order."""
    return _locus.structural_model_parameter_names()
