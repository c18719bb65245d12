r"""Rover-level validation: the quasi-static rover model as a function of the soil, and the prediction's soil.

:func:`predict_rover_slip` maps (rover, soil parameters, gravity, speed, slopes, options) to the predicted
travel slip and sinkage at each slope: the quasi-static climb of :mod:`rovers.quasi_static` (the rover statics
with load transfer, terra's steady state at every wheel, one common slip), vectorised over the slopes, with the
soil a :class:`terra.Soil` so that a fit (the rover-level loop) can vary it, and every assumption an explicit
option (:class:`rovers.quasi_static.QuasiStaticOptions`: grousers, multipass, slip-dependent sinkage).

Slope as the rover's pitch
    Heverly et al. (2013) give the slope as the rover's measured pitch. On a uniform slope alpha the chassis
    pitches further by delta when its wheels sink unequally (the rear ones deeper); delta is the chassis pitch of
    the pose whose wheels stand at the predicted depths (:meth:`rovers.rover_models.RoverModel.pressed_in_state`),
    and the rover's pitch is

    .. math:: \vartheta = \alpha + \delta(\alpha)

    With ``slope_is_pitch`` the slopes given are pitches and alpha is found by the fixed point
    :math:`\alpha_{j+1} = \vartheta - \delta(\alpha_j)` (delta varies slowly: two or three iterations).

Soil for Dumont Dunes (:func:`dumont_dunes_soil`)
    No terramechanics characterisation (Bekker k_c, k_phi, n; c, phi; Janosi K) of Dumont Dunes sand was found
    in the public record searched (Heverly et al. 2013 gives none; the Artemis papers that tested at the dunes,
    Zhou et al. 2014 and Arvidson et al. 2016, were not readable beyond their abstracts). The prediction uses
    the library's ``dry_sand`` as a STAND-IN: Wong's dry sand (Land Locomotion Laboratory), the only dry,
    cohesion-poor sand set of a classical terramechanics table in the library; second-hand (transcribed from a
    public file citing Wong 2008), K = 0.02 m the transcriber's choice. Never fitted to the slope data.

Symbol table
------------
=========  ====================  ===============================================  ==========
symbol     Python name           meaning                                          SI unit
=========  ====================  ===============================================  ==========
alpha      ``slope``             terrain slope                                    rad
vartheta   ``pitch``             rover pitch (nose up), alpha + delta             rad
delta      --                    chassis pitch relative to the slope              rad
s          ``slip``              travel slip 1 - travelled / commanded            1
z          ``sinkage``           mean wheel depth below the undisturbed surface   m
g, v       ``gravity, speed``    gravity, commanded speed                         m/s^2, m/s
=========  ====================  ===============================================  ==========

References
----------
M. Heverly et al. (2013). Traverse performance characterization for the Mars Science Laboratory rover.
J. Field Robotics 30(6), 835-846, doi:10.1002/rob.21481.
J. Y. Wong (2008). Theory of Ground Vehicles, 4th ed., Wiley (terrain values, dry sand).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import terra
from mbs.quaternion import rotation_matrix, to_euler
from rovers.quasi_static import QuasiStaticOptions, QuasiStaticRover, climb

__all__ = ["SoilChoice", "dumont_dunes_soil", "RoverLevelPrediction", "predict_rover_slip", "chassis_pitch",
           "LinearPitch",
           "DUMONT_STANDIN"]

#: the library soil standing in for Dumont Dunes sand (module docstring)
DUMONT_STANDIN = "dry_sand"
_PITCH_TOL = 1e-7  # rad, fixed point on the terrain slope
_PITCH_ITER = 8


@dataclass(frozen=True)
class SoilChoice:
    """A soil chosen for a prediction, with where its numbers come from.

    Attributes
    ----------
    name : str
        Library name.
    soil : terra.Soil
    source : str
        terra's citation of the set (original source and the file it was transcribed from).
    basis : str
        Why it was chosen, first-hand or second-hand, stand-in or measured for the site.

    Examples
    --------
    >>> dumont_dunes_soil().name
    'dry_sand'
    """

    name: str
    soil: terra.Soil
    source: str
    basis: str


def dumont_dunes_soil() -> SoilChoice:
    """The soil of the Scarecrow prediction: a library STAND-IN for Dumont Dunes sand (module docstring).

    Examples
    --------
    >>> choice = dumont_dunes_soil()
    >>> choice.name, choice.soil.n, choice.soil.c, round(math.degrees(choice.soil.phi), 9), choice.soil.K
    ('dry_sand', 1.1, 1040.0, 28.0, 0.02)
    >>> "STAND-IN" in choice.basis and choice.source.startswith("Wong J.Y.")
    True
    """
    return SoilChoice(DUMONT_STANDIN, terra.soils.get(DUMONT_STANDIN), terra.soils.source(DUMONT_STANDIN),
                      "STAND-IN: no published Bekker/Janosi characterisation of Dumont Dunes sand was found; Wong's "
                      "dry sand (LLL), second-hand (library transcription), K = 0.02 m the transcriber's choice; "
                      "not fitted to the slope data")


@dataclass(frozen=True)
class RoverLevelPrediction:
    """Predicted rover-level slope test (arrays over the k slopes asked for).

    Attributes
    ----------
    slope : (k,) array
        Terrain slope alpha [rad].
    pitch : (k,) array
        Rover pitch alpha + delta [rad] (NaN where not climbing).
    slip : (k,) array
        Travel slip (the common slip) [-], NaN where not climbing.
    sinkage : (k,) array
        Mean depth of the six rims below the undisturbed surface [m].
    grouser_sinkage : (k,) array
        The same for the grouser tips (rim depth + grouser height; = sinkage for a smooth wheel) [m].
    wheel_sinkage : (k, 6) array
        Rim depth of each wheel [m].
    status : tuple of str
        :data:`rovers.quasi_static.STATUSES` per slope.
    climbed : (k,) bool array
    limit : float or None
        Terrain slope at which the slip reaches max_slip [rad].
    speed : float
        Commanded speed [m/s] (recorded; the quasi-static steady state does not depend on it).
    options : QuasiStaticOptions

    Examples
    --------
    Made by :func:`predict_rover_slip`:

    >>> from rovers.rover_models import load_rover
    >>> p = predict_rover_slip(load_rover("mer", (0.0, 0.0, -3.71)), terra.soils.get("dry_sand"), 3.71, 0.05,
    ...                        np.radians([3.0]), QuasiStaticOptions(grousers=False, multipass=False))
    >>> p
    RoverLevelPrediction(1 slopes, 1 climbed, limit 8.98 deg)
    """

    slope: np.ndarray
    pitch: np.ndarray
    slip: np.ndarray
    sinkage: np.ndarray
    grouser_sinkage: np.ndarray
    wheel_sinkage: np.ndarray
    status: tuple
    climbed: np.ndarray
    limit: float | None
    speed: float
    options: QuasiStaticOptions

    def __repr__(self):
        lim = "none" if self.limit is None else f"{math.degrees(self.limit):.3g} deg"
        return f"RoverLevelPrediction({self.slope.size} slopes, {int(self.climbed.sum())} climbed, limit {lim})"


def chassis_pitch(rover, wheel_depths) -> np.ndarray:
    """Chassis pitch delta [rad] (nose up > 0) relative to the slope of the pose whose rims stand at
    ``wheel_depths`` (k, 6) [m] below the surface; NaN rows give NaN.

    Examples
    --------
    Equal depths leave the chassis level; deeper rear wheels pitch it nose up:

    >>> from rovers.rover_models import load_rover
    >>> mer = load_rover("mer", (0.0, 0.0, -3.71))
    >>> d = chassis_pitch(mer, [[0.02] * 6, [0.019, 0.019, 0.024, 0.024, 0.026, 0.026]])
    >>> abs(float(d[0])) < 1e-12, round(math.degrees(float(d[1])), 2)
    (True, 0.39)
    """
    depths = np.atleast_2d(np.asarray(wheel_depths, dtype=float))
    out = np.full(depths.shape[0], np.nan)
    for k, d in enumerate(depths):
        if np.all(np.isfinite(d)):
            q, _ = rover.pressed_in_state(d)
            # z-y-x Euler pitch about y (left): positive is nose down, so nose up is -pitch
            out[k] = -to_euler(rotation_matrix(q[3:7]))[1]
    return out


@dataclass(frozen=True)
class LinearPitch:
    r"""The chassis pitch to first order in the wheel depths: a fit's fast stand-in for :func:`chassis_pitch`.

    Equal depths leave the chassis parallel to the slope (delta = 0 exactly), so the first-order Taylor expansion
    of the pose kinematics about any equal-depth pose is

    .. math:: \delta(d) \approx \sum_k G_k \left(d_k - \bar d\right), \qquad
              G_k = \partial \delta / \partial d_k

    with G from central differences of :func:`chassis_pitch` (it does not depend on the common depth: the
    suspension's geometry is rigid). The error is second order in the depth differences over the wheelbase:
    Scarecrow 1.1e-3 deg, MER 4.2e-3 deg for depth differences up to 20 mm (pitches up to 0.45 and 0.87 deg);
    the exact solve costs 12 ms per pose.

    Examples
    --------
    >>> from rovers.rover_models import load_rover
    >>> mer = load_rover("mer", (0.0, 0.0, -3.71))
    >>> d = [[0.02] * 6, [0.019, 0.019, 0.024, 0.024, 0.026, 0.026], [np.nan] * 6]
    >>> lin, exact = LinearPitch.of(mer)(d), chassis_pitch(mer, d)
    >>> bool(abs(lin[0]) < 1e-15), bool(abs(lin[1] - exact[1]) < 1e-5), bool(np.isnan(lin[2]))
    (True, True, True)
    """

    gradient: np.ndarray

    @classmethod
    def of(cls, rover, depth: float = 0.03, step: float = 1e-4) -> "LinearPitch":
        """G of ``rover`` by central differences of :func:`chassis_pitch` about the depth ``depth`` [m]."""
        eye = step * np.eye(6)
        # G_k = (delta(d + h e_k) - delta(d - h e_k)) / (2 h)
        up, down = chassis_pitch(rover, depth + eye), chassis_pitch(rover, depth - eye)
        return cls((up - down) / (2.0 * step))

    def __call__(self, wheel_depths) -> np.ndarray:
        """delta [rad] of each row of ``wheel_depths`` (k, 6) [m]; NaN rows give NaN."""
        d = np.atleast_2d(np.asarray(wheel_depths, dtype=float))
        # delta = sum_k G_k (d_k - mean d)
        return (d - d.mean(axis=1, keepdims=True)) @ self.gradient


def _check_speed(speed):
    if not (isinstance(speed, (int, float)) and math.isfinite(speed) and 0.0 < speed <= 5.0):
        raise ValueError(f"speed must lie in (0, 5] m/s, got {speed!r}")
    return float(speed)


def predict_rover_slip(rover, soil, gravity: float, speed: float, slopes, options: QuasiStaticOptions, *,
                       slope_is_pitch: bool = False, model: QuasiStaticRover | None = None,
                       with_limit: bool = True, pitch_steps: int | None = None,
                       pitch_of=None) -> RoverLevelPrediction:
    """Predicted travel slip and sinkage of ``rover`` at each of ``slopes`` [rad] on ``soil`` (module docstring).

    Parameters
    ----------
    rover : rovers.rover_models.RoverModel
    soil : terra.Soil
    gravity : float
        g [m/s^2], in (0, 100].
    speed : float
        Commanded speed [m/s], in (0, 5]; recorded only (the steady state is rate-independent).
    slopes : array_like (k,)
        Terrain slopes alpha, or rover pitches with ``slope_is_pitch`` [rad], each in [0, pi/2).
    options : rovers.quasi_static.QuasiStaticOptions
    slope_is_pitch : bool
        The slopes are the rover's pitch (as Heverly et al. measure them): solve for the terrain slope.
    model : rovers.quasi_static.QuasiStaticRover, optional
        The rover already reduced with these options (saves its statics in a fit's loop).
    with_limit : bool
        Also solve for the climb limit (the slope at which the slip reaches ``options.max_slip``); False: ``limit``
        is None and the call is cheaper (a fit that needs only the slips).
    pitch_steps : int, optional
        With ``slope_is_pitch``: take exactly this many fixed-point steps (>= 1) instead of iterating to the
        tolerance; the result is then a smooth function of the soil (forward-difference Jacobians of a fit stay
        clean) and cheaper. One step leaves an error of about delta' delta in the slope (Scarecrow: below
        1e-3 deg, delta' ~ 0.003 and delta ~ 0.1 deg).
    pitch_of : callable, optional
        delta of wheel depths (k, 6) [m]: default :func:`chassis_pitch` (exact); a fit passes
        :class:`LinearPitch` (first order, 1e4 times cheaper).

    Examples
    --------
    MER on dry sand at Mars gravity with grousers, ruts followed: the slip rises with the slope, and asked at the
    pitch the terrain slope comes out a little lower (the rear wheels sink deeper):

    >>> from rovers.rover_models import load_rover
    >>> mer = load_rover("mer", (0.0, 0.0, -3.71))
    >>> opts = QuasiStaticOptions(grousers=True, multipass=True)
    >>> p = predict_rover_slip(mer, terra.soils.get("dry_sand"), 3.71, 0.05, np.radians([2.0, 6.0]), opts)
    >>> p.status, bool(p.slip[1] > p.slip[0]), bool(np.all(p.pitch > p.slope))
    (('climbing', 'climbing'), True, True)
    >>> q = predict_rover_slip(mer, terra.soils.get("dry_sand"), 3.71, 0.05, np.radians([6.0]), opts,
    ...                        slope_is_pitch=True)
    >>> bool(abs(q.pitch[0] - math.radians(6.0)) < 1e-6), bool(q.slope[0] < math.radians(6.0))
    (True, True)
    """
    speed = _check_speed(speed)
    if pitch_steps is not None and not (isinstance(pitch_steps, int) and 1 <= pitch_steps <= _PITCH_ITER):
        raise ValueError(f"pitch_steps must be a whole number in [1, {_PITCH_ITER}], got {pitch_steps!r}")
    if model is None:
        model = QuasiStaticRover.of(rover, options)
    elif model.options != options or model.name != rover.name:
        raise ValueError(f"model was reduced for rover {model.name!r} with other options than those given")
    wanted = np.atleast_1d(np.asarray(slopes, dtype=float))
    alpha = wanted
    pitch = pitch_of if pitch_of is not None else (lambda depths: chassis_pitch(rover, depths))
    r = climb(model, soil, gravity, alpha, with_limit=with_limit)
    delta = pitch(r.sinkage)
    steps = (pitch_steps or _PITCH_ITER) if slope_is_pitch else 0
    for _ in range(steps):
        # the pitch asked for: alpha = vartheta - delta(alpha); a slope that does not climb keeps alpha = vartheta
        new = np.clip(np.where(np.isfinite(delta), wanted - delta, wanted), 0.0, 0.5 * np.pi - 1e-9)
        if pitch_steps is None and np.max(np.abs(new - alpha)) <= _PITCH_TOL:
            break
        alpha = new
        r = climb(model, soil, gravity, alpha, with_limit=with_limit)
        delta = pitch(r.sinkage)
    else:
        if slope_is_pitch and pitch_steps is None:
            raise RuntimeError(f"terrain slope for the pitches asked did not settle in {_PITCH_ITER} iterations")
    h_g = model.wheel.grouser_height
    mean = np.mean(r.sinkage, axis=1)
    return RoverLevelPrediction(r.slope, r.slope + delta, r.slip, mean, mean + h_g, r.sinkage, r.status, r.climbed,
                                r.limit, speed, options)
