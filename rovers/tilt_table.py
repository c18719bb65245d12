r"""Quasi-static limits of a rover on a tilt table: contact polygon, first wheel lift, friction stance.

Three angles from one (deformed) pose of the rover on a rigid table whose slope rises towards ``downhill``:

contact polygon (:func:`rovers.statics.tip_over_angle`)
    .. math:: \tan\alpha^* = L / h

    the line of gravity through the centre of mass leaves the support polygon. Friction unbounded.
first wheel lift (:func:`rovers.statics.first_lift_angle`)
    the suspension statics N(alpha) = A cos(alpha) + B sin(alpha) lift a wheel. They leave out the tangential
    contact forces and are exact only when every pivot axis is parallel to them (MER on a lateral tilt: all
    its axes along y); on a rocker-bogie with a differential and no joint stops the stance is lost there.
friction stance (:func:`rovers.stance.friction_stance_angle`)
    the largest angle at which any contact forces within the friction cone and brake torques within their
    limit hold the rover: an upper bound on the angle at which it can stand.

The estimate is the smallest of the polygon angle, the lift angle where exact, and the friction stance angle.

Symbol table
------------
============  ========================  ==============================================  ==========
symbol        Python name               meaning                                         SI unit
============  ========================  ==============================================  ==========
alpha*        ``polygon``               contact-polygon tip angle                       rad
alpha_lift    ``first_lift``            first wheel lift of the suspension statics      rad
alpha_f       ``friction_stance``       friction stance angle                           rad
alpha_est     ``estimate``              the smallest of the applicable three            rad
mu            ``mu``                    peak friction coefficient of the table          1
tau_max       ``tau_max``               brake torque limit                              N m
============  ========================  ==============================================  ==========
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["TiltEstimates", "quasi_static_estimates"]

MODE_TIE = math.radians(0.05)  # rad: an estimate within this of the smallest counts as binding (in mode order)
DIRECTIONS = {"lateral": (0.0, -1.0), "longitudinal": (-1.0, 0.0)}  # downhill in the table plane (facing +x)


@dataclass(frozen=True)
class TiltEstimates:
    """The quasi-static tilt-table angles of one pose [rad].

    Attributes
    ----------
    polygon, first_lift : float
        The first two angles of the module docstring.
    friction_stance : float or None
        The third; None when no admissible contact forces hold the pose, neither at the start angle nor on the
        level table (it does not count towards the estimate then).
    first_lift_wheel : int
        Index (FL, FR, ML, MR, RL, RR) of the wheel the statics lift first.
    first_lift_exact : bool
        Whether the lift statics are exact for this rover and direction.
    estimate : float
        The smallest of ``polygon``, ``first_lift`` (if exact) and ``friction_stance``.
    mode : str
        Which one: ``"contact polygon"``, ``"first wheel lift"`` or ``"friction"`` (the first in that order
        within 0.05 deg of the smallest: the friction bound meets the polygon angle when friction does not bind).

    Examples
    --------
    >>> e = TiltEstimates(0.9, 0.8, 0.85, 0, True)
    >>> round(e.estimate, 9), e.mode, e.tip_over
    (0.8, 'first wheel lift', 0.8)
    >>> TiltEstimates(0.9, 0.8, 0.85, 0, False).mode
    'friction'
    >>> TiltEstimates(0.9, 0.8, None, 0, False).mode
    'contact polygon'
    """

    polygon: float
    first_lift: float
    friction_stance: float | None
    first_lift_wheel: int
    first_lift_exact: bool

    @property
    def _modes(self) -> dict:
        lift = self.first_lift if self.first_lift_exact else math.inf
        friction = math.inf if self.friction_stance is None else self.friction_stance
        return {"contact polygon": self.polygon, "first wheel lift": lift, "friction": friction}

    @property
    def mode(self) -> str:
        """The binding limit (see the class docstring)."""
        modes = self._modes
        smallest = min(modes.values())
        return next(name for name, a in modes.items() if a <= smallest + MODE_TIE)

    @property
    def estimate(self) -> float:
        """The binding angle [rad]."""
        return self._modes[self.mode]

    @property
    def tip_over(self) -> float:
        """The tip-over alone [rad]: the polygon angle, or the first lift if exact and smaller."""
        return min(self.polygon, self.first_lift) if self.first_lift_exact else self.polygon


def _lift_statics_exact(model, direction: str) -> bool:
    # exact only if the tangential (downhill) contact forces have no moment about any pivot axis: every pivot axis
    # parallel to them (MER on a lateral tilt, all axes along y)
    tangential = np.array([0.0, 1.0, 0.0]) if direction == "lateral" else np.array([1.0, 0.0, 0.0])
    return all(abs(abs(np.dot(term[2], tangential)) - np.linalg.norm(term[2])) < 1e-6
               for row in model.balances for term in row.terms)


def quasi_static_estimates(rover, q, direction: str, g: float, mu: float, tau_max: float, start: float = 0.0,
                           contacts=None, qp=None) -> TiltEstimates:
    r"""The quasi-static tilt-table angles of a rover (:class:`rovers.rover_models.RoverModel`) in pose ``q``.

    ``direction`` is ``"lateral"`` (left side raised) or ``"longitudinal"`` (rover facing uphill); ``g`` the
    gravity magnitude [m/s^2]; ``mu``, ``tau_max`` the table friction and brake limit [N m] of the friction
    stance, which is scanned up from ``start`` [rad] on the wheels ``contacts`` (default all six: pass the
    loaded ones of a pose with a lifted wheel). Contacts are the wheel centres minus the radius along the table
    normal z.

    Examples
    --------
    MER at rest, lateral tilt on a mu = 2.5 table: the differential lifts the uphill front wheel (exact
    statics) long before the polygon angle, and before friction binds:

    >>> from rovers.rover_models import load_rover
    >>> mer = load_rover("mer", (0.0, 0.0, -3.71))
    >>> q, _ = mer.rest_state()
    >>> e = quasi_static_estimates(mer, q, "lateral", 3.71, 2.5, 100.0)
    >>> e.mode, round(math.degrees(e.estimate), 1), round(math.degrees(e.polygon), 1)
    ('first wheel lift', 44.6, 56.2)
    >>> quasi_static_estimates(mer, q, "sideways", 3.71, 2.5, 100.0)
    Traceback (most recent call last):
        ...
    ValueError: direction must be one of ['lateral', 'longitudinal'], got 'sideways'
    """
    from rovers.stance import friction_stance_angle, stance_matrices
    from rovers.statics import centre_of_mass, first_lift_angle, statics_model, tip_over_angle

    if direction not in DIRECTIONS:
        raise ValueError(f"direction must be one of {sorted(DIRECTIONS)}, got {direction!r}")
    system = rover.system
    qp = np.zeros(system.n_p) if qp is None else np.asarray(qp, dtype=float)
    downhill = DIRECTIONS[direction]
    r_com, _ = system.body_state(q, qp)
    com = centre_of_mass(system.m, r_com)
    centres = system.point_state(q, np.zeros(system.n_u), qp, qp).position[rover.wheel_point]
    polygon = tip_over_angle(centres - np.array([0.0, 0.0, rover.radius]), com, downhill)
    model = statics_model(rover, q, qp)
    lift, wheel = first_lift_angle(model, g, direction)
    try:
        friction = friction_stance_angle(stance_matrices(rover, q, qp, contacts=contacts), g, downhill, mu,
                                         tau_max, start=start)
    except ValueError as exc:
        if "not held at rest" not in str(exc):
            raise
        friction = None
    return TiltEstimates(polygon, lift, friction, wheel, _lift_statics_exact(model, direction))
