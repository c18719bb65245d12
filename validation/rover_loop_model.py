r"""The rover-level model the rover loop fits: the quasi-static climb as a function of soil and effects.

:class:`RoverSlipModel` maps parameter values to the predicted travel slip at each slope (the rover's pitch) by
:func:`validation.rover_level.predict_rover_slip` (rover statics with load transfer, terra's steady state at
every wheel, one common slip). It follows the model protocol of :mod:`validation.fitting` (``parameters``,
``start_values``, ``predict_rows``), so the single-wheel loop's least squares, multi-start and uncertainty
(:mod:`validation.fitting`, :mod:`validation.multistart`) fit it unchanged.

Baseline: smooth wheels on fresh soil, the file's soil with phi and K fitted (k_c, k_phi, n, c held at the
soil's values: a slip-vs-slope curve alone does not separate them); when the data carry the mean wheel sinkage at
each slope, k_phi is fitted too (``fit_k_phi``: it sets the sinkage's level, which a library soil does not
know for the test's sand). The predicted sinkage is the mean over the six wheels of the depth below the
undisturbed surface (at the grouser tips for a grousered wheel). A slope the model does not climb steadily
(no slip below 1 pulls the rover up) predicts slip 1: the rover embeds.

Candidate effects (:data:`EFFECTS`, one parameter each, null in brackets):

* ``grousers``: grouser height h_g [0] (terra's shear radius r + h_g; the rover's grouser count);
* ``slip_sinkage``: Ding's slip-sinkage growth n_1 [0], exponent n + n_1 s;
* ``multipass``: the middle and rear wheels reload the ruts of the wheels ahead (the dynamic model's rut law,
  with the shear the rut keeps); a switch [off], counted as one parameter;
* ``phi_slope``: the friction angle linear in the slope, :math:`\varphi(\vartheta) = \varphi + d_\varphi
  \vartheta` [d_phi = 0];
* ``K_slope``: the shear modulus log-linear in the slope, :math:`\ln K(\vartheta) = \ln K + d_K \vartheta`
  [d_K = 0].

The dependence family is on the slope, not on the slip: the slip is the model's output (a phi depending on it
would be a terra law, not a parameter of this model).

Symbol table
------------
=============  ==================  ===============================================  ======
symbol         Python name         meaning                                          unit
=============  ==================  ===============================================  ======
vartheta       ``slope``           slope as the rover's pitch                       rad
s              ``slip``            travel slip 1 - travelled / commanded            1
phi            ``phi``             angle of internal shearing resistance            rad
K              ``K``               Janosi-Hanamoto shear modulus                    m
h_g            ``h_g``             grouser height                                   m
n_1            ``n_1``             slip-sinkage growth of the sinkage exponent      1
d_phi          ``d_phi``           slope dependence of phi                          rad/rad
d_K            ``d_logK``          slope dependence of ln K                         1/rad
k_phi          ``k_phi``           frictional modulus (fitted with sinkage data)    N/m^(n+2)
=============  ==================  ===============================================  ======
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

import terra
from rovers.quasi_static import QuasiStaticOptions, QuasiStaticRover, rover_wheel
from rovers.rover_models import load_rover
from validation.rover_level import LinearPitch, predict_rover_slip
from validation.wheel_model import Parameter
from validation.wheel_prediction import RowPrediction

__all__ = ["rover_model", "linear_pitch", "RoverEffect", "EFFECTS", "BASELINE", "K_PHI", "RoverSlipModel", "EMBEDDED_SLIP", "DEFAULT_GROUSERS"]

#: slip predicted at a slope without a steady climb (the rover embeds)
EMBEDDED_SLIP = 1.0
#: grouser count of a grousered wheel when the rover's description has none (Curiosity-class: 24)
DEFAULT_GROUSERS = 24
#: fixed-point steps of the pitch -> terrain slope solve (one: smooth in the parameters, error < 1e-3 deg)
PITCH_STEPS = 1
#: commanded speed handed to the quasi-static model (recorded only: its steady state is rate-independent)
_SPEED = 0.05

#: the fitted baseline parameters (bounds: loose to dense sands, Wong 2008 Table 2.3 spans phi 28-36 deg)
BASELINE = (Parameter("phi", "rad", math.radians(15.0), math.radians(50.0), description="friction angle"),
            Parameter("K", "m", 1.0e-3, 0.2, log=True, description="shear modulus"))
#: fitted beside phi and K when the data carry sinkage: the level of the sinkage (Eq. 1's frictional modulus;
#: Wong 2008 Table 2.3 spans about 1e5 to 5e6 N/m^(n+2) for sands and loams)
K_PHI = Parameter("k_phi", "N/m^(n+2)", 1.0e4, 1.0e8, log=True, description="frictional modulus of Eq. 1")


@dataclasses.dataclass(frozen=True)
class RoverEffect:
    """A candidate effect of the rover loop: its parameter (None for a switch), null value and dof.

    Examples
    --------
    >>> EFFECTS["grousers"].parameter.name, EFFECTS["grousers"].null, EFFECTS["multipass"].dof
    ('h_g', 0.0, 1)
    """

    name: str
    parameter: Parameter | None
    null: float
    description: str
    dof: int = 1

    @property
    def parameters(self) -> tuple:
        """The fitted parameters it adds (none for a switch)."""
        return () if self.parameter is None else (self.parameter,)


#: the candidates, one parameter each (module docstring)
EFFECTS = {
    "grousers": RoverEffect("grousers", Parameter("h_g", "m", 0.0, 0.03, description="grouser height"), 0.0,
                            "grousers: soil sheared at the grouser tips, radius r + h_g"),
    "slip_sinkage": RoverEffect("slip_sinkage", Parameter("n_1", "-", 0.0, 1.5, description="n + n_1 s"), 0.0,
                                "slip-dependent sinkage exponent n + n_1 s (Ding et al. 2011)"),
    "multipass": RoverEffect("multipass", None, 0.0, "middle and rear wheels in the ruts of the wheels ahead "
                             "(Wong's reloading, the rut's shear history kept): a switch"),
    "phi_slope": RoverEffect("phi_slope", Parameter("d_phi", "rad/rad", -1.0, 1.0, description="phi + d_phi slope"),
                             0.0, "friction angle linear in the slope"),
    "K_slope": RoverEffect("K_slope", Parameter("d_logK", "1/rad", -10.0, 10.0, description="ln K + d_logK slope"),
                           0.0, "shear modulus log-linear in the slope"),
}


@functools.lru_cache(maxsize=8)
def rover_model(rover: str, gravity: float):
    """The rover description ``rover`` (a shipped name or a rover file) built for ``gravity`` [m/s^2], once per
    process (the model itself holds only the name: it is sent to worker processes).

    Examples
    --------
    >>> rover_model("scarecrow", 9.81) is rover_model("scarecrow", 9.81)
    True
    """
    return load_rover(rover, (0.0, 0.0, -float(gravity)))


@functools.lru_cache(maxsize=8)
def linear_pitch(rover: str, gravity: float) -> LinearPitch:
    """The first-order chassis pitch of :func:`rover_model` (``rover``, ``gravity``), once per process."""
    return LinearPitch.of(rover_model(rover, gravity))


def _per_row(values, name, n):
    return np.broadcast_to(np.asarray(values[name], dtype=float), (n,))


@dataclasses.dataclass(frozen=True)
class RoverSlipModel:
    """Quasi-static rover slip against the slope, with effects (module docstring).

    Attributes
    ----------
    rover : str
        A shipped rover name or the path of a rover file (:func:`rover_model`).
    soil : terra.Soil
        Start soil; k_c, k_phi, n, c, a_0, a_1 held.
    gravity : float
        g [m/s^2].
    effects : tuple of str
        Names of :data:`EFFECTS` switched on, in order.
    fit_k_phi : bool
        Fit k_phi (:data:`K_PHI`) beside phi and K: the data carry sinkage, whose level k_phi sets (held at the
        soil's value otherwise: the slip curve alone does not separate it).

    Examples
    --------
    >>> m = RoverSlipModel("scarecrow", terra.soils.get("dry_sand"), 9.81)
    >>> [p.name for p in m.with_effect("grousers").parameters], m.with_effect("multipass").name
    (['phi', 'K', 'h_g'], 'baseline + multipass')
    >>> s = m.predict(m.start_values(), {"slope": np.radians([6.0, 10.0])})["slip"]
    >>> bool(0.0 < s[0] < s[1] < 1.0)
    True
    """

    rover: str
    soil: object
    gravity: float
    effects: tuple = ()
    fit_k_phi: bool = False

    def __post_init__(self):
        unknown = [e for e in self.effects if e not in EFFECTS]
        if unknown:
            raise ValueError(f"unknown rover-loop effect(s) {unknown}; known: {', '.join(EFFECTS)}")

    @property
    def name(self) -> str:
        """``baseline`` or ``baseline + effect + ...``."""
        return " + ".join(("baseline",) + self.effects)

    @property
    def parameters(self) -> tuple:
        """Fitted parameters: phi, K (k_phi with sinkage data), then each effect's."""
        return self._baseline + tuple(p for e in self.effects for p in EFFECTS[e].parameters)

    @property
    def _baseline(self) -> tuple:
        return BASELINE + ((K_PHI,) if self.fit_k_phi else ())

    @property
    def dof(self) -> int:
        """Parameters counted by the likelihood ratio (a switch counts one)."""
        return len(self._baseline) + sum(EFFECTS[e].dof for e in self.effects)

    def with_effect(self, name: str) -> "RoverSlipModel":
        """This model with one more effect."""
        return dataclasses.replace(self, effects=self.effects + (name,))

    def start_values(self) -> dict:
        """The soil's phi and K, every effect parameter at its null."""
        v = {"phi": float(self.soil.phi), "K": float(self.soil.K)}
        if self.fit_k_phi:
            v["k_phi"] = float(self.soil.k_phi)
        v.update({p.name: EFFECTS[e].null for e in self.effects for p in EFFECTS[e].parameters})
        return v

    def _row_keys(self, values, slope):
        """Per-row (phi, K, h_g, n_1, k_phi) after the slope dependences."""
        n = slope.size
        phi, K = _per_row(values, "phi", n).copy(), _per_row(values, "K", n).copy()
        if "phi_slope" in self.effects:
            # phi(vartheta) = phi + d_phi vartheta
            phi = phi + _per_row(values, "d_phi", n) * slope
        if "K_slope" in self.effects:
            # ln K(vartheta) = ln K + d_K vartheta
            K = K * np.exp(_per_row(values, "d_logK", n) * slope)
        h_g = _per_row(values, "h_g", n) if "grousers" in self.effects else np.zeros(n)
        n_1 = _per_row(values, "n_1", n) if "slip_sinkage" in self.effects else np.zeros(n)
        k_phi = _per_row(values, "k_phi", n) if self.fit_k_phi else np.full(n, float(self.soil.k_phi))
        return np.column_stack([np.clip(phi, 1e-3, 0.5 * math.pi - 1e-3), np.clip(K, 1e-5, 1.0), h_g, n_1, k_phi])

    def _quasi_static(self, h_g, n_1):
        options = QuasiStaticOptions(grousers=False, multipass="multipass" in self.effects, slip_sinkage=float(n_1))
        qs = QuasiStaticRover.of(rover_model(self.rover, self.gravity), options)
        if h_g > 0.0:
            try:
                own = rover_wheel(rover_model(self.rover, self.gravity), True)
                count = own.grouser_count or DEFAULT_GROUSERS
            except ValueError:
                count = DEFAULT_GROUSERS
            qs = dataclasses.replace(qs, wheel=terra.Wheel(qs.wheel.radius, qs.wheel.width, count, float(h_g)))
        return options, qs

    def predict_rows(self, values: dict, columns: dict) -> RowPrediction:
        """Predicted slip (and mean grouser-tip sinkage) at the rows' slopes; every row is "carried" (a slope
        without a steady climb predicts :data:`EMBEDDED_SLIP`, its sinkage NaN)."""
        slope = np.asarray(columns["slope"], dtype=float)
        keys = self._row_keys(values, slope)
        slip, sinkage = np.full(slope.size, EMBEDDED_SLIP), np.full(slope.size, np.nan)
        unique, group = np.unique(keys, axis=0, return_inverse=True)
        models = {}
        for g, (phi, K, h_g, n_1, k_phi) in enumerate(unique):
            rows = np.flatnonzero(group.ravel() == g)
            if (h_g, n_1) not in models:
                models[(h_g, n_1)] = self._quasi_static(h_g, n_1)
            options, qs = models[(h_g, n_1)]
            soil = self.soil.replace(phi=float(phi), K=float(K), k_phi=float(k_phi))
            try:
                p = predict_rover_slip(rover_model(self.rover, self.gravity), soil, self.gravity, _SPEED, slope[rows],
                                       options, slope_is_pitch=True, model=qs,
                                       with_limit=False, pitch_steps=PITCH_STEPS,
                                       pitch_of=linear_pitch(self.rover, self.gravity))
            except (ValueError, RuntimeError, FloatingPointError):
                continue          # a soil that cannot carry the rover (or no settled pitch): it embeds
            ok = np.isfinite(p.slip)
            slip[rows[ok]] = p.slip[ok]
            sinkage[rows[ok]] = p.grouser_sinkage[ok]
        return RowPrediction(outputs={"slip": slip, "sinkage": sinkage}, carried=np.ones(slope.size, dtype=bool),
                             overload=np.zeros(slope.size))

    def predict(self, values: dict, columns: dict) -> dict:
        """Predicted channels (dict channel -> (N,) array) for parameter ``values`` at the rows of ``columns``."""
        return self.predict_rows(values, columns).outputs
