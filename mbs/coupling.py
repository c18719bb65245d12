"""The protocol of the external loads of :func:`mbs.simulate.simulate`: a callable, optionally batched.

A model outside mbs (a wheel–ground contact, drives, aerodynamics) hands its forces to the equations of motion
through one object, called in every right-hand side:

.. code-block:: python

    loads(t, state) -> Loads                         # LoadsFunction
    loads.many(states, outputs=False) -> [Loads]     # BatchedLoads: the same for many states at once

``state`` is a :class:`mbs.simulate.State` (t, q, u, extra states z, the world kinematics of the points of
interest as a :class:`mbs.system.PointState`: position, rotation, velocity, angular velocity); the returned
:class:`mbs.simulate.Loads` carry point forces and torques in WORLD axes (the frame mbs adds J^T F in), joint
torques, the rates of the extra states and named outputs.

A :class:`BatchedLoads` also evaluates a list of states in one call: mbs then hands it the finite-difference
columns of a stiff solver's Jacobian (one state per column, all at the same time) and a chunk's output samples
(``outputs=True``); it must return exactly what the single calls would (a test holds the rover coupling to
that). An object without ``many`` is evaluated state by state. mbs hands ``many`` a :class:`StateBatch` where it
has the states' numbers stacked (the Jacobian's columns, the output samples): a sequence of states like any
other, whose arrays (m, ...) a ``many`` may read instead of stacking the states again.

A loads object may also say that it reads the configuration only through the points' kinematics (and t, u, z),
never ``state.q``: ``reads_coordinates = False`` (absent: True, it may read q). mbs then knows that the right-hand
side does not read the system's cyclic coordinates (:attr:`mbs.system.System.cyclic_coordinates`, e.g. a wheel's
spin angle) and leaves their finite-difference Jacobian columns out: they are zero (:mod:`mbs.jacobian`).

Examples
--------
A plain function is a :class:`LoadsFunction`; a class with ``many`` is also a :class:`BatchedLoads`:

>>> from mbs.simulate import Loads
>>> def gravity_free(t, state):
...     return Loads()
>>> isinstance(gravity_free, LoadsFunction), isinstance(gravity_free, BatchedLoads)
(True, False)
>>> class Damper:
...     def __call__(self, t, state):
...         return Loads(joint_torque={"hinge": -0.1 * float(state.u[0])})
...     def many(self, states, outputs=False):
...         return [self(s.t, s) for s in states]
>>> isinstance(Damper(), BatchedLoads)
True
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, Sequence, runtime_checkable

import numpy as np

from .system import PointState

if TYPE_CHECKING:  # annotations only: mbs.simulate imports this module
    from mbs.state import Loads, State

__all__ = ["LoadsFunction", "BatchedLoads", "StateBatch"]


@dataclass(frozen=True)
class StateBatch(Sequence):
    """The m states mbs hands to ``loads.many`` (a Jacobian's columns, a chunk's output samples): a sequence of
    :class:`mbs.simulate.State`, and the same numbers stacked over the states, for a ``many`` that reads arrays
    (``points``: a :class:`mbs.system.PointState` of (m, n_points, ...) arrays; ``u`` (m, n_u), ``z`` (m, n_z);
    ``states[k].points.position`` is ``points.position[k]``, and so on).

    Examples
    --------
    >>> from mbs.simulate import State
    >>> pts = PointState(np.zeros((2, 1, 3)), np.tile(np.eye(3), (2, 1, 1, 1)), np.ones((2, 1, 3)), np.zeros((2, 1, 3)))
    >>> u, z = np.array([[1.0], [2.0]]), np.zeros((2, 0))
    >>> states = tuple(State(0.0, np.zeros(1), u[k], z[k], PointState(*(a[k] for a in (pts.position, pts.rotation,
    ...                pts.velocity, pts.angular_velocity))), np.zeros(0), np.zeros(0)) for k in range(2))
    >>> batch = StateBatch(states, pts, u, z)
    >>> len(batch), float(batch[1].u[0]), batch.points.velocity.shape
    (2, 2.0, (2, 1, 3))
    """

    states: tuple
    points: PointState
    u: np.ndarray
    z: np.ndarray

    def __len__(self) -> int:
        return len(self.states)

    def __getitem__(self, k):
        return self.states[k]


@runtime_checkable
class LoadsFunction(Protocol):
    """``loads(t, state) -> Loads``: the loads at one state (world axes).

    Examples
    --------
    >>> isinstance(lambda t, state: None, LoadsFunction)
    True
    """

    def __call__(self, t: float, state: "State") -> "Loads":
        ...


@runtime_checkable
class BatchedLoads(LoadsFunction, Protocol):
    """A :class:`LoadsFunction` that also evaluates many states in one call (``many``), returning what the single
    calls would; ``outputs=False`` may leave out the named outputs (no Jacobian reads them).

    Examples
    --------
    >>> class Nothing:
    ...     def __call__(self, t, state):
    ...         return None
    >>> isinstance(Nothing(), BatchedLoads)          # no many(): evaluated state by state
    False
    """

    def many(self, states: Sequence["State"], outputs: bool = False) -> list:
        ...
