"""The two rovers as numeric systems, with the wheel bookkeeping the scenarios need.

The rover *data* live in :mod:`rovers.mer` and :mod:`rovers.rcle` (bodies, joints, points, constraints, as
:class:`mbs.Model`); this module builds their :class:`mbs.System` (derived once, then loaded from the mbs disk
cache), and maps the model's names to the wheel order used everywhere in ``rovers/``: FL, FR, ML, MR, RL, RR
(points ``centre_<front|middle|rear>_<left|right>``, spin joints ``spin_<...>_<...>``).

A fixed-base variant (chassis held fixed, for the passive-swing energy check) replaces the free joint of the
chassis by a fixed joint; it is another model and has its own derivation.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from rovers.config import ROVERS
from rovers.result import WHEELS

__all__ = ["RoverModel", "load_rover", "WHEEL_TAGS"]

#: wheel code -> (position, side) in the mbs model's names
WHEEL_TAGS = {"FL": ("front", "left"), "FR": ("front", "right"), "ML": ("middle", "left"),
              "MR": ("middle", "right"), "RL": ("rear", "left"), "RR": ("rear", "right")}


@dataclass(frozen=True)
class RoverModel:
    """A rover ready to simulate.

    Attributes
    ----------
    name : str
        ``"mer"`` or ``"rcle"``.
    system : mbs.System
        The numeric equations (gravity as given to :func:`load_rover`).
    module : module
        :mod:`rovers.mer` or :mod:`rovers.rcle` (data, ``initial_state``).
    wheel_point : ndarray of int, shape (6,)
        Index of each wheel centre (FL..RR) in ``system.point_names``.
    spin_joint : tuple of str, length 6
        Spin joint of each wheel, FL..RR.
    spin_u : ndarray of int, shape (6,)
        Index of each wheel's spin speed in u.
    radius, width : float
        Wheel radius and width [m].
    fixed_base : bool

    Examples
    --------
    MER's wheel bookkeeping, in the order FL, FR, ML, MR, RL, RR; at rest every wheel centre is one radius above
    the ground z = 0:

    >>> mer = load_rover("mer", (0.0, 0.0, -3.71))
    >>> [mer.system.point_names[k] for k in mer.wheel_point[:3]], mer.system.u_names[mer.spin_u[0]]
    (['centre_front_left', 'centre_front_right', 'centre_middle_left'], 'u_spin_front_left')
    >>> q0, u0 = mer.rest_state()
    >>> qp = np.zeros(mer.system.n_p)
    >>> centres = mer.system.point_state(q0, u0, qp, qp).position[mer.wheel_point]
    >>> bool(np.allclose(centres[:, 2], mer.radius)), mer.radius, round(mer.total_mass, 6)
    (True, 0.13, 174.0)
    >>> sorted(mer.prescribed())                                    # the four steering joints, held at 0 rad
    ['steer_front_left', 'steer_front_right', 'steer_rear_left', 'steer_rear_right']
    >>> mer.with_gravity((0.0, 0.0, -9.81)).system.gravity.tolist()
    [0.0, 0.0, -9.81]
    """

    name: str
    system: object
    module: object
    wheel_point: np.ndarray
    spin_joint: tuple
    spin_u: np.ndarray
    radius: float
    width: float
    fixed_base: bool

    @property
    def total_mass(self) -> float:
        """[kg]"""
        return float(self.system.m.sum())

    def prescribed(self) -> dict:
        """Steering held straight: every prescribed joint at 0 rad (for :func:`mbs.simulate`)."""
        from mbs.simulate import constant

        return {n: constant(0.0) for n in self.system.prescribed_names}

    def rest_state(self, x=0.0, y=0.0, z=0.0):
        """(q0, u0): the model's rest pose (all joint angles 0) with the chassis frame origin at (x, y, z)."""
        if self.fixed_base:
            return np.zeros(self.system.n_q), np.zeros(self.system.n_u)
        return self.module.initial_state(x, y, z)

    def pressed_in_state(self, depths):
        r"""(q0, u0): the rest pose lowered so that wheel k's lowest rim point lies ``depths[k]`` [m] below the
        ground z = 0 (FL, FR, ML, MR, RL, RR), solving for chassis height, roll, pitch and the suspension angles.

        Six wheel heights :math:`z_k(q) = r - d_k` for six unknowns (chassis z, roll, pitch and the three
        suspension coordinates of either rover), by least squares from the rest pose (exact when it converges;
        the residual is checked).

        Examples
        --------
        >>> import numpy as np
        >>> mer = load_rover("mer", (0.0, 0.0, -3.71))
        >>> d = np.array([0.020, 0.020, 0.022, 0.022, 0.018, 0.018])
        >>> q0, u0 = mer.pressed_in_state(d)
        >>> qp = np.zeros(mer.system.n_p)
        >>> z = mer.system.point_state(q0, u0, qp, qp).position[mer.wheel_point][:, 2]
        >>> bool(np.allclose(z, mer.radius - d, atol=1e-9)), bool(np.all(u0 == 0))
        (True, True)
        """
        from scipy.optimize import least_squares

        from mbs.quaternion import from_euler

        depths = np.asarray(depths, dtype=float)
        if depths.shape != (6,) or not np.all(np.isfinite(depths)) or np.any(depths < 0) or \
                np.any(depths >= self.radius):
            raise ValueError(f"wheel depths must be 6 values in [0, {self.radius:g}) m, got {depths.tolist()}")
        q_rest, u_rest = self.rest_state()
        names = self.system.q_names
        joints = [k for k, n in enumerate(names) if n.startswith("q_") and n[2:] not in self.spin_joint]
        qp = np.zeros(self.system.n_p)

        def pose(x):
            q = q_rest.copy()
            q[2] = x[0]
            q[3:7] = from_euler(x[1], x[2], 0.0)
            q[joints] = x[3:]
            return q

        def residual(x):
            z = self.system.point_state(pose(x), u_rest, qp, qp).position[self.wheel_point][:, 2]
            return z - (self.radius - depths)

        sol = least_squares(residual, np.zeros(3 + len(joints)), xtol=1e-14, ftol=1e-14, gtol=1e-14)
        if np.max(np.abs(sol.fun)) > 1e-9:
            raise ValueError(f"no pose puts the wheels at depths {depths.tolist()} m (residual "
                             f"{np.max(np.abs(sol.fun)):.3g} m)")
        return pose(sol.x), u_rest

    def with_gravity(self, gravity) -> "RoverModel":
        """The same rover under another gravity vector [m/s^2] (no re-derivation)."""
        from dataclasses import replace

        return replace(self, system=self.system.with_gravity(tuple(float(v) for v in gravity)))


def _fixed_base(model):
    from mbs.model import Joint, Model

    joints = tuple(Joint(j.name, "fixed", j.parent, j.child, j.origin, j.axis) if j.kind == "free" else j
                   for j in model.joints)
    return Model(f"{model.name}_fixed_base", model.bodies, joints, model.points, model.constraints,
                 gravity=model.gravity)


@lru_cache(maxsize=8)
def _system(name: str, fixed_base: bool):
    from mbs.build import build_system

    module = importlib.import_module(f"rovers.{name}")
    model = module.model((0.0, 0.0, -1.0))
    if fixed_base:
        model = _fixed_base(model)
    return module, build_system(model)


def load_rover(name: str, gravity, fixed_base: bool = False) -> RoverModel:
    """The rover ``name`` ("mer" or "rcle") under ``gravity`` (3-vector, m/s^2, world axes).

    Examples
    --------
    >>> r = load_rover("mer", (0.0, 0.0, -3.71))
    >>> r.spin_joint[0], round(r.total_mass, 6)
    ('spin_front_left', 174.0)
    """
    if name not in ROVERS:
        raise ValueError(f"unknown rover {name!r}; known rovers: {', '.join(ROVERS)}")
    module, system = _system(name, bool(fixed_base))
    system = system.with_gravity(tuple(float(v) for v in gravity))
    points, joints = [], []
    for w in WHEELS:
        pos, side = WHEEL_TAGS[w]
        point, joint = f"centre_{pos}_{side}", f"spin_{pos}_{side}"
        if point not in system.point_names or f"u_{joint}" not in system.u_names:
            raise ValueError(f"rover model {name!r} lacks wheel point {point!r} or spin joint {joint!r}")
        points.append(system.point_names.index(point))
        joints.append(joint)
    spin_u = np.array([system.u_names.index(f"u_{j}") for j in joints])
    radius = float(getattr(module, "WHEEL_RADIUS_M"))
    width = float(getattr(module, "WHEEL_WIDTH_M", 0.16))
    return RoverModel(name, system, module, np.array(points), tuple(joints), spin_u, radius, width,
                      bool(fixed_base))
