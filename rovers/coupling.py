"""One path from the soil to the equations of motion: the rover's loads as an :class:`mbs.coupling.BatchedLoads`.

In every right-hand side, for the state y = [q, u, z]:

1. mbs gives the wheel-centre kinematics in world axes (:class:`mbs.system.PointState`: position, rotation,
   velocity, angular velocity; the canonical order of point states in mbs, rovers and terra);
2. :class:`rovers.wheel_ground.SixWheelGround` hands them to terra's contact model (``evaluate_many``, six
   wheels at once) and returns each wheel's force and torque at its centre in world axes, and the rates of the
   contact states;
3. the drive (:mod:`rovers.drive`) gives the motor torque on each spin joint from the PI speed loop (its
   integrators are extra states);
4. mbs adds J^T F for the contact loads and B^T tau for the motor torques and solves M u' = f.

The extra states z have a named layout (:class:`ExtraStates`): the block ``drive`` (the six PI integrators
``x_I_<wheel>``), then the block ``contact`` (``n_states`` states per wheel of whatever contact model the
ground has, wheel by wheel: none for the steady soils, ``p_dyn`` for the rheological soil, more for a model with
e.g. a transient shear displacement). :meth:`RoverCoupling.many` evaluates many states in one call of 6 m
wheels (the finite-difference columns of a stiff solver's Jacobian, a chunk's output samples; the wheels do not
interact); :meth:`RoverCoupling.single_state` is the same coupling without the batch (the reference path).

Symbol table
------------
=========  ===================  ===============================================  ======
symbol     Python name          meaning                                          unit
=========  ===================  ===============================================  ======
F_i, T_i   ``force, torque``    contact force and torque on wheel i, world axes  N, N m
tau_i      ``T_m``              motor torque on spin joint i                     N m
x_I        ``x_i``              PI integrator states                             rad
omega_i    ``omega``            wheel spin rate relative to its carrier          rad/s
v_i        ``v_fwd``            forward speed of wheel centre i over the ground  m/s
=========  ===================  ===============================================  ======
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from mbs.coupling import StateBatch
from mbs.simulate import Loads
from rovers.drive import command_torques
from rovers.result import WHEELS

__all__ = ["StateBlock", "ExtraStates", "RoverCoupling", "WallTimeExceeded", "distinct_rows"]

#: per-wheel outputs recorded from the right-hand side (names ``f"{key}_{wheel}"``)
CONTACT_OUTPUTS = ("slip", "sinkage", "normal_load", "drawbar_pull")


def distinct_rows(rows: np.ndarray):
    """(first, inverse) of the distinct rows of a 2-D float array, bit for bit: ``rows[first]`` are the distinct
    rows (in order of first appearance) and ``rows[first][inverse]`` equals ``rows``.

    Bitwise, not by value: -0.0 and 0.0 are different rows (a contact law may take the sign of a zero).

    Examples
    --------
    >>> rows = np.array([[1.0, 2.0], [3.0, 4.0], [1.0, 2.0], [0.0, -0.0], [0.0, 0.0]])
    >>> first, inverse = distinct_rows(rows)
    >>> first.tolist(), inverse.tolist(), bool(np.array_equal(rows[first][inverse], rows))
    ([0, 1, 3, 4], [0, 1, 0, 2, 3], True)
    """
    rows = np.ascontiguousarray(rows, dtype=float)
    keys = rows.view(np.dtype((np.void, rows.itemsize * rows.shape[1]))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    # np.unique sorts the keys: renumber the distinct rows in order of first appearance
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    return first[order], rank[inverse.ravel()]


class WallTimeExceeded(FloatingPointError):
    """The run's wall-clock budget ran out (a stalled integrator); mbs stops the chunk with status -1.

    Examples
    --------
    >>> issubclass(WallTimeExceeded, ArithmeticError)   # mbs.stepping ends a run on ArithmeticError
    True
    """


@dataclass(frozen=True)
class StateBlock:
    """A named block of extra states: ``per_wheel`` states for each of the six wheels, wheel by wheel.

    Examples
    --------
    >>> block = ExtraStates.for_contact(("p_dyn",)).blocks[1]
    >>> block.name, block.per_wheel, block.names[:2]
    ('contact', 1, ('p_dyn_FL', 'p_dyn_FR'))
    """

    name: str
    per_wheel: int
    names: tuple


@dataclass(frozen=True)
class ExtraStates:
    """The layout of the rover's extra states z (after q and u): named blocks, sliced by name.

    Examples
    --------
    The PI integrators and a contact model with two states per wheel (say p_dyn and a shear displacement):

    >>> layout = ExtraStates.for_contact(("p", "j"))
    >>> layout.size, layout.names[:2], layout.names[6:9]
    (18, ('x_I_FL', 'x_I_FR'), ('p_FL', 'j_FL', 'p_FR'))
    >>> z = np.arange(18.0)
    >>> layout.block(z, "drive").tolist(), layout.per_wheel(z, "contact")[1].tolist()
    ([0.0, 1.0, 2.0, 3.0, 4.0, 5.0], [8.0, 9.0])
    >>> ExtraStates.for_contact(()).block(z[:6], "contact").shape
    (0,)
    """

    blocks: tuple

    @classmethod
    def for_contact(cls, contact_state_names) -> "ExtraStates":
        """The drive block (one PI integrator per wheel) and a contact block with the given per-wheel states."""
        drive = StateBlock("drive", 1, tuple(f"x_I_{w}" for w in WHEELS))
        names = tuple(contact_state_names)
        contact = StateBlock("contact", len(names), tuple(f"{n}_{w}" for w in WHEELS for n in names))
        return cls((drive, contact))

    @property
    def names(self) -> tuple:
        return tuple(n for b in self.blocks for n in b.names)

    @property
    def size(self) -> int:
        return sum(len(b.names) for b in self.blocks)

    def slice(self, name: str) -> slice:
        """Where block ``name`` lies in z."""
        start = 0
        for b in self.blocks:
            if b.name == name:
                return slice(start, start + len(b.names))
            start += len(b.names)
        raise KeyError(f"no extra-state block {name!r}; blocks: {[b.name for b in self.blocks]}")

    def block(self, z, name: str) -> np.ndarray:
        """The states of block ``name`` in z, flat."""
        return z[self.slice(name)]

    def per_wheel(self, z, name: str) -> np.ndarray:
        """The states of block ``name`` as (6, per_wheel)."""
        b = next(b for b in self.blocks if b.name == name)
        return self.block(z, name).reshape(6, b.per_wheel)


class RoverCoupling:
    """The loads of a rover on the ground (:class:`mbs.coupling.BatchedLoads`): contacts, drives, outputs.

    Parameters
    ----------
    rover : rovers.rover_models.RoverModel
    ground : rovers.wheel_ground.SixWheelGround or None
        None: no ground (the passive swing).
    drive : rovers.drive.DriveParameters or None
    command : rovers.drive.DriveCommand or None
        None: no motor torque (free wheels).
    ramp : callable ``t -> float`` or None
        Factor on the command (0 while the rover settles, then up to 1).
    max_wall_time : float or None
        Wall-clock budget [s] from construction; beyond it every call raises :class:`WallTimeExceeded`.
    distinct_wheels : bool
        :meth:`many` evaluates each distinct wheel input once and shares its result (default True: the same
        numbers, fewer contact evaluations for a Jacobian's columns); False: every wheel of every state.

    Examples
    --------
    MER at rest on sand, pressed in 2 cm, the drives holding: the six contacts carry it, and the single and the
    batched evaluation agree:

    >>> import terra
    >>> from mbs.simulate import rhs_function
    >>> from terra.terrain import FlatSurface, Terrain
    >>> from rovers.drive import DriveCommand
    >>> from rovers.rover_models import load_rover
    >>> from rovers.wheel_ground import SixWheelGround, soft_soil
    >>> rover = load_rover("mer", (0.0, 0.0, -3.71))
    >>> sand = terra.soils.get("dry_sand")
    >>> ground = SixWheelGround(soft_soil(sand, 3.71, rover.wheel), Terrain(FlatSurface(0.0), sand))
    >>> coupling = RoverCoupling(rover, ground, rover.drive, DriveCommand("speed", (0.0,) * 6))
    >>> coupling.layout.names[:2], coupling.layout.names[6:8], coupling.layout.size  # 6 PI + 6 x 2 shear deflections
    (('x_I_FL', 'x_I_FR'), ('ground0_FL', 'ground1_FL'), 18)
    >>> q0, u0 = rover.pressed_in_state(np.full(6, 0.02))
    >>> fun = rhs_function(rover.system, loads=coupling, prescribed=rover.prescribed(),
    ...                    extra_names=coupling.layout.names)
    >>> dy, loads = fun.evaluate(0.0, np.concatenate([q0, u0, coupling.initial_state()]))
    >>> bool(np.all(loads.point_force[rover.wheel_point, 2] > 0)), sorted(loads.outputs)[:2]
    (True, ['drawbar_pull_FL', 'drawbar_pull_FR'])
    >>> state = fun._kinematics(0.0, np.concatenate([q0, u0, coupling.initial_state()]), rover.system._ws_rhs)[0]
    >>> batch = coupling.many([state, state], outputs=True)
    >>> bool(np.array_equal(batch[1].point_force, loads.point_force)), batch[0].outputs == loads.outputs
    (True, True)
    """

    #: the loads read the configuration only through the wheel points' kinematics, never ``state.q``
    #: (mbs.coupling): the wheels' spin angles, which no generated function reads, do not enter them
    reads_coordinates = False

    def __init__(self, rover, ground=None, drive=None, command=None, ramp=None, max_wall_time=None,
                 distinct_wheels=True):
        self.rover, self.ground, self.drive, self.command, self.ramp = rover, ground, drive, command, ramp
        #: :meth:`many` evaluates each distinct wheel input once (False: all 6 m wheels, the path before)
        self.distinct_wheels = bool(distinct_wheels)
        #: wheels :meth:`many` handed to the contact model (with ``distinct_wheels``), a measure of its cost
        self.wheel_evaluations = 0
        contact_names = () if ground is None else tuple(f"ground{k}" for k in range(ground.n_states))
        #: the layout of the extra states z: drive block, then the contact block
        self.layout = ExtraStates.for_contact(contact_names)
        self._drive_z, self._contact_z = self.layout.slice("drive"), self.layout.slice("contact")
        self._commanded = None if command is None else np.asarray(command.values, dtype=float)
        self.max_wall_time = max_wall_time
        self._deadline = None if max_wall_time is None else time.perf_counter() + max_wall_time
        self._n_points = rover.system.n_points
        self._output_names = [f"{key}_{w}" for key in CONTACT_OUTPUTS for w in WHEELS]
        self._torque_names = [f"torque_{w}" for w in WHEELS]

    def initial_state(self) -> np.ndarray:
        """z at the start: PI integrators 0, the contact states of the ground's initial state."""
        z = np.zeros(self.layout.size)
        if self.ground is not None:
            z[self._contact_z] = self.ground.initial_state()
        return z

    def _check(self, t, positions):
        if self._deadline is not None and time.perf_counter() > self._deadline:
            raise WallTimeExceeded(f"wall-time budget of {self.max_wall_time:g} s exceeded at t = {t:.6g} s "
                                   "(a stalled integrator or a run longer than the budget allows; raise the budget "
                                   "to let it finish)")
        if not np.all(np.isfinite(positions)):
            raise FloatingPointError(f"non-finite wheel position at t = {t:.6g} s")

    def _contacts(self, t, points, contact_states):
        """The six (or 6 m) wheels' contact: world-axes force, torque (k, 3), contact-state rates, outputs."""
        wp = self.rover.wheel_point
        return self.ground.evaluate(t, points.position[wp], points.rotation[wp], points.velocity[wp],
                                    points.angular_velocity[wp], contact_states)

    def _drives(self, times, omega, x_i, v_fwd):
        """Motor torques and PI integrator rates (k, 6) of k states at once: ``times`` (k,) for the ramp, spin
        rates ``omega``, integrators ``x_i`` and forward speeds ``v_fwd``, each (k, 6)."""
        if self.command is None:
            return np.zeros(omega.shape), np.zeros(omega.shape)
        factor = np.ones((len(times), 1)) if self.ramp is None else np.array([[self.ramp(t)] for t in times])
        return command_torques(self.drive, self.command.mode, factor * self._commanded, omega, x_i, v_fwd,
                               self.rover.radius)

    def _loads(self, F, T, contact_rates, out, T_m, x_dot, with_outputs) -> Loads:
        """Loads of one state from its six wheels' contact force and torque (6, 3) (None: no ground), contact
        rates, contact outputs and its motor torques and integrator rates (6,)."""
        force = torque = None
        if F is not None:
            force = np.zeros((self._n_points, 3))
            torque = np.zeros((self._n_points, 3))
            force[self.rover.wheel_point], torque[self.rover.wheel_point] = F, T
        joint_torque = None if self.command is None else dict(zip(self.rover.spin_joint, T_m.tolist()))
        outputs = None
        if with_outputs:
            outputs = dict(zip(self._torque_names, T_m.tolist()))
            if out is not None:
                outputs.update(zip(self._output_names,
                                   np.concatenate([out[key] for key in CONTACT_OUTPUTS]).tolist()))
        return Loads(point_force=force, point_torque=torque, joint_torque=joint_torque,
                     extra_rate=np.concatenate((x_dot, contact_rates)), outputs=outputs)

    def __call__(self, t, state) -> Loads:
        """The loads at one state (with the outputs)."""
        omega, x_i = state.u[self.rover.spin_u][None], state.z[self._drive_z][None]
        if self.ground is None:
            if self._deadline is not None:
                self._check(t, np.zeros(0))
            T_m, x_dot = self._drives((t,), omega, x_i, np.zeros((1, 6)))
            return self._loads(None, None, np.zeros(0), None, T_m[0], x_dot[0], True)
        self._check(t, state.points.position[self.rover.wheel_point])
        F, T, rates, out = self._contacts(t, state.points, state.z[self._contact_z])
        T_m, x_dot = self._drives((t,), omega, x_i, out["forward_speed"][None])
        return self._loads(F, T, rates, out, T_m[0], x_dot[0], True)

    def many(self, states, outputs=False) -> list:
        """The loads of many states (each with its own time): the six wheels of all m states in one contact call,
        each distinct wheel input once (:func:`distinct_rows`; the columns of a finite-difference Jacobian perturb
        one state each, so most of their wheels see the unperturbed state), the m states' drives in one call; the
        outputs only when asked for."""
        if self.ground is None:
            return [self(state.t, state) for state in states]
        m = len(states)
        P, C, V, W, S, omega, x_i = self._stacked(states)
        t = states[0].t
        self._check(t, P)
        F, T, rates, out = self._distinct_contacts(t, P, C, V, W, S)
        T_m, x_dot = self._drives([st.t for st in states], omega, x_i, out["forward_speed"].reshape(m, 6))
        if outputs:
            n_z = self._contact_z.stop - self._contact_z.start
            return [self._loads(F[6 * k:6 * k + 6], T[6 * k:6 * k + 6], rates[n_z * k:n_z * (k + 1)],
                                {key: value[6 * k:6 * k + 6] for key, value in out.items()}, T_m[k], x_dot[k], True)
                    for k in range(m)]
        return self._many_loads(F.reshape(m, 6, 3), T.reshape(m, 6, 3), rates.reshape(m, -1), T_m, x_dot)

    def _stacked(self, states):
        """The six wheels' inputs of m states stacked, wheel by wheel: positions (6 m, 3), rotations (6 m, 3, 3),
        velocities, angular velocities (6 m, 3), contact states (6 m n_states,), and the drives' spin rates and
        integrators (m, 6); read from the arrays of an :class:`mbs.coupling.StateBatch` (the same numbers)."""
        wp, spin = self.rover.wheel_point, self.rover.spin_u
        if isinstance(states, StateBatch):
            pts = states.points
            P, C, V, W = (a[:, wp].reshape(-1, *a.shape[2:])
                          for a in (pts.position, pts.rotation, pts.velocity, pts.angular_velocity))
            return P, C, V, W, states.z[:, self._contact_z].ravel(), states.u[:, spin], states.z[:, self._drive_z]
        P, C, V, W = (np.concatenate([getattr(st.points, name)[wp] for st in states])
                      for name in ("position", "rotation", "velocity", "angular_velocity"))
        S = np.concatenate([st.z[self._contact_z] for st in states])
        return (P, C, V, W, S, np.stack([st.u[spin] for st in states]),
                np.stack([st.z[self._drive_z] for st in states]))

    def _many_loads(self, F, T, contact_rates, T_m, x_dot) -> list:
        """The loads of m states without outputs, as :meth:`_loads` state by state (the same numbers), assembled
        over the m states at once: contact forces and torques (m, 6, 3), contact rates (m, n_z), motor torques and
        integrator rates (m, 6)."""
        m, wp = len(F), self.rover.wheel_point
        force, torque = np.zeros((m, self._n_points, 3)), np.zeros((m, self._n_points, 3))
        force[:, wp], torque[:, wp] = F, T
        extra_rate = np.concatenate((x_dot, contact_rates), axis=1)
        if self.command is None:
            return [Loads(point_force=force[k], point_torque=torque[k], extra_rate=extra_rate[k]) for k in range(m)]
        joints = self.rover.spin_joint
        return [Loads(point_force=force[k], point_torque=torque[k], joint_torque=dict(zip(joints, row)),
                      extra_rate=extra_rate[k]) for k, row in enumerate(T_m.tolist())]

    def _distinct_contacts(self, t, P, C, V, W, S):
        """The ground's evaluation of k wheels (as :meth:`rovers.wheel_ground.SixWheelGround.evaluate`) with each
        distinct wheel input (position, rotation, velocity, angular velocity, contact states) evaluated once: a
        wheel's contact depends on its own inputs and the terrain only. ``distinct_wheels=False``: every wheel."""
        k, n_s = len(P), self.ground.n_states
        S = S.reshape(k, n_s)
        if not self.distinct_wheels:
            return self.ground.evaluate(t, P, C, V, W, S.ravel())
        first, inverse = distinct_rows(np.concatenate([P, C.reshape(k, 9), V, W, S], axis=1))
        self.wheel_evaluations += len(first)
        if len(first) == k:
            return self.ground.evaluate(t, P, C, V, W, S.ravel())
        F, T, rates, out = self.ground.evaluate(t, P[first], C[first], V[first], W[first], S[first].ravel())
        rates = rates.reshape(len(first), n_s)[inverse].ravel()
        return F[inverse], T[inverse], rates, {key: value[inverse] for key, value in out.items()}

    def single_state(self) -> "SingleStateCoupling":
        """This coupling without its batched form: mbs then evaluates state by state (the reference path)."""
        return SingleStateCoupling(self)


class SingleStateCoupling:
    """A :class:`RoverCoupling` seen as a plain :class:`mbs.coupling.LoadsFunction` (no ``many``).

    Examples
    --------
    >>> from mbs.coupling import BatchedLoads
    >>> from rovers.rover_models import load_rover
    >>> single = RoverCoupling(load_rover("mer", fixed_base=True)).single_state()
    >>> isinstance(single, BatchedLoads), single.layout.size
    (False, 6)
    """

    def __init__(self, coupling: RoverCoupling):
        self.coupling = coupling
        self.layout = coupling.layout

    def initial_state(self) -> np.ndarray:
        return self.coupling.initial_state()

    def __call__(self, t, state) -> Loads:
        return self.coupling(t, state)
