"""What a ``loads`` function of :func:`mbs.simulate.simulate` sees and returns: :class:`State` and :class:`Loads`.

At every right-hand-side call mbs hands ``loads(t, state)`` a :class:`State` (q, u, extra states z and the world
kinematics of the points of interest) and gets :class:`Loads` back (point forces and torques in world axes, joint
torques, the extra states' rates, named outputs); :mod:`mbs.coupling` states the protocol. Both are re-exported by
:mod:`mbs.simulate`.

Symbol table
------------
======  ==================  ========================================  ==========
symbol  Python name         meaning                                   SI unit
======  ==================  ========================================  ==========
t       ``t``               time                                      s
q, u    ``q``, ``u``        generalized coordinates, speeds           m, rad; m/s, rad/s
z       ``z``               extra states                              caller's
q_p     ``qp``, ``up``      prescribed coordinates and rates          rad, rad/s
F_P     ``point_force``     force at point P, world axes              N
T_P     ``point_torque``    torque on the body of P, world axes       N m
tau     ``joint_torque``    joint torque                              N m
======  ==================  ========================================  ==========
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .system import PointState

__all__ = ["State", "Loads"]


@dataclass(frozen=True)
class State:
    """What ``loads`` sees at one instant: time, q, u, extra states z, point kinematics (world axes).

    Examples
    --------
    A double pendulum (rods 1 m and 0.8 m, point ``tip`` at the end of the second): the first State handed to
    ``loads`` is the initial one, and the tip's world position is the closed form
    -(l_1 sin q_1 + l_2 sin(q_1 + q_2), 0, l_1 cos q_1 + l_2 cos(q_1 + q_2)).

    >>> import math
    >>> from mbs.build import build_system
    >>> from mbs.examples import double_pendulum
    >>> from mbs.simulate import simulate
    >>> seen = []
    >>> def loads(t, state):
    ...     seen.append(state)
    ...     return Loads()
    >>> result = simulate(build_system(double_pendulum(), cache=False), (0.0, 0.01), [0.2, -0.1], [0.0, 0.0],
    ...                   loads=loads)
    >>> first = seen[0]
    >>> first.t, first.q.tolist(), first.z.size, first.points.position.shape
    (0.0, [0.2, -0.1], 0, (1, 3))
    >>> q1, q2 = 0.2, -0.1
    >>> tip = [-(math.sin(q1) + 0.8 * math.sin(q1 + q2)), 0.0, -(math.cos(q1) + 0.8 * math.cos(q1 + q2))]
    >>> np.allclose(first.points.position[0], tip, rtol=0.0, atol=1e-12)
    True
    """

    t: float
    q: np.ndarray
    u: np.ndarray
    z: np.ndarray
    points: PointState
    qp: np.ndarray
    up: np.ndarray


@dataclass(frozen=True)
class Loads:
    """What ``loads`` returns; every field optional (None = zero / none).

    Attributes
    ----------
    point_force : array (n_points, 3)
        Force applied at each point of interest, WORLD axes, N (order ``System.point_names``).
    point_torque : array (n_points, 3)
        Torque on each point's body, WORLD axes, N m.
    joint_torque : mapping joint name -> float
        Torque (N m) or force (N) along the joint axis, acting on the child (reaction on the parent).
    extra_rate : array (n_extra,)
        dz/dt of the extra states (required when there are extra states).
    outputs : mapping name -> float
        Named quantities recorded as time series in :attr:`SimulationResult.outputs`.

    Examples
    --------
    A hinge torque equal to the gravity moment m g l sin(q) holds the 1 kg, 1 m pendulum at rest at 0.3 rad:

    >>> import math
    >>> import mbs.examples as ex
    >>> from mbs.simulate import simulate
    >>> def hold(t, state):
    ...     tau = 1.0 * 9.81 * 1.0 * math.sin(state.q[0])
    ...     return Loads(joint_torque={"hinge": tau}, outputs={"tau": tau})
    >>> r = simulate(ex.pendulum_system(), (0.0, 1.0), [0.3], [0.0], loads=hold)
    >>> np.allclose(r.y[:, -1], [0.3, 0.0], atol=1e-9), np.allclose(r.outputs["tau"], 9.81 * math.sin(0.3))
    (True, True)
    """

    point_force: np.ndarray | None = None
    point_torque: np.ndarray | None = None
    joint_torque: Mapping[str, float] | None = None
    extra_rate: np.ndarray | None = None
    outputs: Mapping[str, float] | None = None
