"""The base of the candidate model extensions of the validation loop (:class:`Effect`, which changes nothing).

Each effect of :mod:`validation.effects` (the library) and of :mod:`validation.dependence` (the parameter
dependences) overrides the hooks it needs: per-point soil parameters, the pressure-sinkage exponent and modulus
(Eq. 1 of the seed paper), the wheel terra sees, the exit angle, and the predicted outputs. The base class
holds what every effect declares (parameters, start and neutral values, channels, covariates, required columns,
its law in one line) and the rule of when it is testable on a data set.

Symbols
-------
=========  =================  =====================================================  =========
symbol     Python name        meaning                                                SI unit
=========  =================  =====================================================  =========
n          ``n_pt``           per-point sinkage exponent of Eq. (1)                  -
theta_2    ``exit_angle``     exit angle                                             rad
=========  =================  =====================================================  =========
"""
from __future__ import annotations

import dataclasses

import numpy as np

__all__ = ["Effect"]


@dataclasses.dataclass(frozen=True)
class Effect:
    """A candidate model extension (base class: changes nothing).

    Attributes
    ----------
    name : str
        Library name (``slip_sinkage``, ``offset_drawbar_pull``, ...).
    parameters : tuple of Parameter
        Its parameters (SI bounds).
    start : dict
        Neutral (or near-neutral) start values.
    channels : tuple of str
        Channels it changes.
    covariates : tuple of str
        Covariates its residual signature follows (``constant`` = a bias).
    requires : tuple of str
        Columns the data must have for the effect to be testable.
    law : str
        One-line statement of the law.
    neutral : dict
        Parameter values at which the effect changes nothing (the nested baseline); empty = ``start``.
    physical : bool
        A named physical effect (preferred over a parameter dependence that explains the data as well).

    Examples
    --------
    >>> e = Effect(name="needs_velocity", requires=("velocity",))
    >>> e.applicable({"velocity": np.array([0.1, 0.1])}), e.applicable({"velocity": np.array([0.1, 0.2])})
    (False, True)
    >>> out = {"sinkage": np.array([0.01])}
    >>> e.modify_outputs({}, {}, None, None, out) is out   # the base class changes nothing
    True
    """

    name: str = "none"
    parameters: tuple = ()
    start: dict = dataclasses.field(default_factory=dict)
    neutral: dict = dataclasses.field(default_factory=dict)
    channels: tuple = ()
    covariates: tuple = ()
    requires: tuple = ()
    law: str = ""
    physical: bool = True

    #: the effect sets the exit angle theta_2 from the steady state (a fixed point)
    sets_exit_angle = False
    #: the effect switches on the steady-rolling rate term (parameter eta_v) of the pressure law
    rate_law = False

    @property
    def null(self) -> dict:
        """Parameter values at which the effect changes nothing: the nested model of the acceptance rule."""
        return dict(self.neutral or self.start)

    def pointwise(self, values, columns) -> dict:
        """Scalar soil parameters (c, phi, K, a_0, a_1) or ``shear_height`` given one value per row, arrays (N,)."""
        return {}

    def describe(self, values, stderr) -> str:
        """One line saying what the fitted effect means (the report's finding)."""
        pars = ", ".join(f"{p.name} = {values[p.name]:.4g}" + (f" +- {stderr[p.name]:.2g}" if stderr.get(p.name)
                                                                else "") + f" {p.unit}" for p in self.parameters)
        return f"{self.name}: {pars}"

    def pressure_sinkage(self, values, columns, n_pt, factor):
        """Per-point sinkage exponent (N, 1) and modulus factor (N, 1) of Eq. (1)."""
        return n_pt, factor

    def modify_wheel(self, values, wheel):
        """The wheel seen by terra (e.g. a larger shear radius)."""
        return wheel

    def exit_angle(self, values, wheel, result):
        """An exit angle theta_2 from the current steady state, or None when the effect sets none."""
        return None

    def modify_outputs(self, values, columns, wheel, result, out, soil=None, law=None):
        """Predicted channels after the effect (dict channel -> ndarray); ``soil`` and ``law`` are the terra.Soil
        and the pressure-sinkage callable the steady state used."""
        return out

    def applicable(self, columns: dict) -> bool:
        """True when the data has every required column with at least two distinct values."""
        for name in self.requires:
            x = columns.get(name)
            if x is None or len(np.unique(np.asarray(x)[np.isfinite(x)])) < 2:
                return False
        return True
