"""The right-hand side of many states at once: the finite-difference columns of a stiff solver's Jacobian.

A finite-difference Jacobian evaluates dy/dt at m states (one per column, each perturbing one state, all at the
same time t). Column by column (:meth:`mbs.simulate._Problem.columns` without a batch), each one runs the generated
code, builds M and f and solves in Python: some 0.2 ms a column, 11 ms for the 55 columns of the MER rover.
:class:`ColumnBatch` evaluates all m columns with numpy over the columns: the same generated source compiled with
numpy's elementwise functions (:data:`mbs.code.NUMPY_NAMESPACE`), then the equations of :class:`mbs.system.System`
on stacks of arrays:

.. math:: M = J_u^T \\operatorname{diag}(d)\\, J_u,\\quad f = J_u^T h + J_P^T F_P + J_\\omega^T C^T T_P + B^T \\tau,
          \\quad \\dot u = M^{-1} f

(Kane's equations as in :meth:`mbs.system.System._mass_and_forcing` and :meth:`mbs.system.System._load_forces`;
h = d (g - a^0) less Euler's gyroscopic term). The loads of the m states come from one ``loads.many`` call
(:class:`mbs.coupling.BatchedLoads`). The result equals the column-by-column one to rounding (another order of
summation, LU instead of Cholesky), which the finite differences do not see. Models with a non-diagonal body
inertia, and batches with a non-finite derivative or a singular mass matrix, take the column-by-column path.

Symbol table
------------
=======  ==============  ================================================  =======
symbol   Python name     meaning                                           SI unit
=======  ==============  ================================================  =======
m        ``m``           columns (states) of the batch                     1
J_u      ``Ju``          body Jacobians (m, 6 n_b, n_u), root axes         m, 1
a^0      ``bias``        bias accelerations (m, 6 n_b)                     m/s^2
d        ``s._d``        body mass diagonal [m_b ..., I_b ...]             kg, kg m^2
h        ``h``           d (g - a^0) - [0; omega x I omega] (m, 6 n_b)     N, N m
R        ``R``           base -> world rotation per column (m, 3, 3)       1
F_P      ``F``           point forces, world axes (m, n_points, 3)         N
T_P      ``T``           point torques, world axes (m, n_points, 3)        N m
tau      ``tau``         joint torques (m, n_joints)                       N m, N
=======  ==============  ================================================  =======
"""
from __future__ import annotations

import functools
import weakref
from dataclasses import dataclass

import numpy as np

from .code import NUMPY_NAMESPACE, compile_source
from .coupling import StateBatch
from .state import State
from .quaternion import quaternion_rates, rotation_matrices
from .system import PointState

__all__ = ["ColumnBatch"]

_CYCLIC_1, _CYCLIC_2 = [1, 2, 0], [2, 0, 1]  # (j, k) of (i, j, k) cyclic
_BATCHES = weakref.WeakKeyDictionary()  # System -> its ColumnBatch or None (ColumnBatch.of)


def _distinct_rows(rows: np.ndarray):
    """(first, inverse): the indices of the distinct rows of ``rows`` (m, k), bit for bit, and for each row the
    index of its distinct row in ``rows[first]``."""
    rows = np.ascontiguousarray(rows)
    keys = rows.view(np.dtype((np.void, rows.itemsize * rows.shape[1]))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    return first, inverse.ravel()


@functools.lru_cache(maxsize=64)
def _compiled(source):
    """A generated source compiled over numpy arrays, once per source (a System made again for another gravity,
    as the tilt table's every chunk, shares its code)."""
    return compile_source(source, NUMPY_NAMESPACE)


@functools.lru_cache(maxsize=64)
def _evaluates_over_arrays(layout) -> bool:
    """Whether the generated function of ``layout`` gives over two columns of arrays what it gives on floats (a
    function numpy does not have, such as ``min``, fails)."""
    args = [[0.1 + 0.01 * i for i in range(len(symbols))] for _, symbols in layout.source.arg_groups]
    try:
        scalar = np.asarray(compile_source(layout.source)(*args), dtype=float)
        generated = _Generated(layout)
        pair = generated(2, *(np.tile(np.asarray(a, dtype=float)[:, None], 2) for a in args))
    except (TypeError, NameError, ValueError):
        return False
    return bool(np.allclose(pair[:, generated.var], scalar, rtol=1e-12, atol=1e-12))


class _Generated:
    """One generated function over arrays: fills an (m, size) buffer, its constant entries once per call."""

    def __init__(self, layout):
        self.fn = _compiled(layout.source)
        self.size, self.n_var = layout.size, len(layout.var_index)
        self.var = np.asarray(layout.var_index, dtype=np.intp)
        self.const = np.asarray(layout.const_index, dtype=np.intp)
        self.const_value = np.asarray(layout.const_value, dtype=float)
        self.blocks = {b.name: b.offset for b in layout.blocks}
        # one buffer row with the constant entries in place (copied into every row: cheaper than their scatter)
        self._constants = np.zeros(self.size)
        self._constants[self.const] = self.const_value

    def __call__(self, m: int, *args) -> np.ndarray:
        values = np.empty((self.n_var, m))
        for i, v in enumerate(self.fn(*args)):  # an output that does not depend on the columns is broadcast
            values[i] = v
        out = np.empty((m, self.size))
        out[:] = self._constants
        out[:, self.var] = values.T
        return out


@dataclass(frozen=True)
class Columns:
    """The kinematics of a batch of m states (:meth:`ColumnBatch.kinematics`): the states' q, u, z (m, .), the
    world kinematics of their points (one :class:`mbs.system.PointState` per state, what ``loads.many`` reads) and
    what :meth:`ColumnBatch.derivatives` needs (rotations, arguments of the generated code, point Jacobians).

    Examples
    --------
    The floating box, three columns: the corner's world position in each (the box at rest at the origin: its
    body-axes offset (0.2, 0.15, -0.1)), the rotations of the three attitudes:

    >>> from mbs.build import build_system
    >>> from mbs.examples import floating_box
    >>> box = build_system(floating_box(), cache=False)
    >>> y = np.r_[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, np.zeros(6)]
    >>> c = ColumnBatch.of(box).kinematics(0.0, np.repeat(y[:, None], 3, axis=1), (np.zeros(0),) * 3)
    >>> len(c.points), c.points[0].position.round(12).tolist(), c.R.shape
    (3, [[0.2, 0.15, -0.1]], (3, 3, 3))
    """

    Q: np.ndarray
    U: np.ndarray
    Z: np.ndarray
    points: list
    R: np.ndarray | None
    QJ: np.ndarray
    qpl: list
    u_ext: np.ndarray
    ap: np.ndarray
    P_J: np.ndarray
    P_Jw: np.ndarray
    P_C: np.ndarray
    world: PointState

    def state_batch(self, times, qp, up) -> StateBatch:
        """The states of the columns (``times`` (m,) their times; ``qp``, ``up`` the prescribed motion), what
        ``loads.many`` gets (:class:`mbs.coupling.StateBatch`)."""
        states = tuple(State(t, self.Q[k], self.U[k], self.Z[k], points, qp, up)
                       for k, (t, points) in enumerate(zip(times, self.points)))
        return StateBatch(states, self.world, self.U, self.Z)


class ColumnBatch:
    """dy/dt of a :class:`mbs.simulate._Problem` at the m columns of Y (n, m) at once (module docstring).

    Use :meth:`of` (None where the batch does not apply), :meth:`kinematics` (the states ``loads.many`` gets),
    :meth:`derivatives`; :meth:`mbs.simulate._Problem.columns` does, for a stiff solver's Jacobian.

    Examples
    --------
    The floating box with a batched spring at its corner: the columns of a Jacobian in one batch are the
    right-hand sides state by state:

    >>> from mbs.build import build_system
    >>> from mbs.examples import floating_box
    >>> from mbs.simulate import Loads, rhs_function
    >>> class Spring:
    ...     def __call__(self, t, state):
    ...         return Loads(point_force=-50.0 * state.points.position - 2.0 * state.points.velocity)
    ...     def many(self, states, outputs=False):
    ...         return [self(s.t, s) for s in states]
    >>> box = build_system(floating_box(), cache=False)
    >>> fun = rhs_function(box, loads=Spring())
    >>> y = np.r_[0.1, 0.0, 0.2, 0.8, 0.6, 0.0, 0.0, 0.3, 0.0, 0.0, 1.0, -2.0, 0.5]
    >>> Y = y[:, None] + np.diag(np.full(13, 1e-6))
    >>> single = np.column_stack([fun(0.0, Y[:, k].copy()) for k in range(13)])
    >>> type(fun._batch).__name__, bool(np.allclose(fun.columns(0.0, Y), single, rtol=1e-12, atol=1e-12))
    ('ColumnBatch', True)
    """

    def __init__(self, system):
        self.s = system
        self.eom = _Generated(system.code.functions["eom"])
        self.points = _Generated(system.code.functions["points"])
        self.bodies = _Generated(system.code.functions["bodies"])
        self._sqrt_d = np.sqrt(system._d)[:, None]

    @classmethod
    def of(cls, system) -> "ColumnBatch | None":
        """The batch of ``system`` (made once per system; the generated code compiled once per source), or None: a
        body inertia that is not diagonal, no points of interest, or generated code that does not evaluate over
        arrays (a function numpy does not have: checked on two columns against the generated code on floats)."""
        if system not in _BATCHES:
            _BATCHES[system] = cls._make(system)
        return _BATCHES[system]

    @classmethod
    def _make(cls, system) -> "ColumnBatch | None":
        if not system._diagonal or not system.n_points:
            return None
        if not all(_evaluates_over_arrays(system.code.functions[name]) for name in ("eom", "points", "bodies")):
            return None
        return cls(system)

    def kinematics(self, t: float, Y: np.ndarray, motion) -> "Columns":
        """The kinematics of the columns of Y (n, m) at time t, ``motion`` the prescribed (q_p, u_p, a_p) at t."""
        s = self.s
        m, n_q, n_u = Y.shape[1], s.n_q, s.n_u
        cols = np.ascontiguousarray(Y.T)  # (m, n): each state contiguous
        Q, U, Z = cols[:, :n_q], cols[:, n_q:n_q + n_u], cols[:, n_q + n_u:]
        qp, up, ap = motion
        R = rotation_matrices(Q[:, 3:7].T) if s.floating else None
        QJ = (Q[:, 7:] if s.floating else Q).T  # rows: one joint coordinate across the columns
        u_ext = np.concatenate((U, np.broadcast_to(up, (m, s.n_p))), axis=1) if s.n_p else U
        qpl = qp.tolist()
        world, P_J, P_Jw, P_C = self._points_world(self.points(m, QJ, qpl), Q, R, u_ext)
        points = [PointState(world[0][k], world[1][k], world[2][k], world[3][k]) for k in range(m)]
        return Columns(Q, U, Z, points, R, QJ, qpl, u_ext, ap, P_J, P_Jw, P_C, PointState(*world))

    def derivatives(self, c: "Columns", loads, n_extra: int) -> np.ndarray | None:
        """dy/dt (n, m) of the columns ``c`` with their ``loads`` (one per column), or None (a non-finite
        derivative, a singular mass matrix): the caller then evaluates column by column, which reports those."""
        E = self.eom(len(c.points), c.QJ, c.qpl, c.u_ext.T)
        M, f = self._mass_and_forcing(E, c.Q, c.R, c.u_ext, c.ap)
        f += self._load_forces(loads, c.R, c.P_J, c.P_Jw, c.P_C)
        try:
            udot = np.linalg.solve(M, f[:, :, None])[:, :, 0]
        except np.linalg.LinAlgError:
            return None
        parts = [self._qdot(c.Q, c.U, c.R), udot]
        if n_extra:
            parts.append(self._extra_rates(loads, n_extra))
        dy = np.concatenate(parts, axis=1)
        return dy.T if np.all(np.isfinite(dy)) else None

    def energies_and_points(self, Y: np.ndarray, QP: np.ndarray, UP: np.ndarray):
        """Kinetic and gravitational potential energy (m,) [J] and the world positions of the points (m, n_points,
        3) [m] of the states Y (n, m); ``QP``, ``UP`` (n_p, m) the prescribed coordinates and rates at each (the
        output samples of a run, :func:`mbs.outputs.outputs`; :meth:`mbs.system.System.energy` state by state).

        .. math:: T = \\tfrac12 \\sum_b m_b v_b^2 + \\omega_b^T I_b \\omega_b,\\qquad V = -\\sum_b m_b\\, g\\cdot r_b
        """
        s, m = self.s, Y.shape[1]
        nb, ne = s.n_dyn, s.n_ext
        cols = np.ascontiguousarray(Y.T)
        Q, U = cols[:, :s.n_q], cols[:, s.n_q:s.n_q + s.n_u]
        QJ = (Q[:, 7:] if s.floating else Q).T
        u_ext = np.concatenate((U, UP.T), axis=1) if s.n_p else U
        J = self.eom(m, QJ, QP, u_ext.T)[:, : 6 * nb * ne].reshape(m, 6 * nb, ne)
        vw = np.einsum("mkj,mj->mk", J, u_ext)  # [v_b; omega_b] (root axes, body axes)
        # kinetic energy of rigid bodies (every I_b diagonal): T = 1/2 sum m v.v + w.I w
        T = 0.5 * (vw * vw) @ s._d
        B = self.bodies(m, QJ, QP)
        nb_all, o = s.n_bodies, self.bodies.blocks["r"]
        r = B[:, o: o + 3 * nb_all].reshape(m, nb_all, 3)[:, s._dyn]
        P = self.points(m, QJ, QP)
        o = self.points.blocks["r"]
        p = P[:, o: o + 3 * s.n_points].reshape(m, s.n_points, 3)
        if s.floating:
            R = rotation_matrices(Q[:, 3:7].T)
            r = Q[:, None, :3] + np.einsum("mbj,mij->mbi", r, R)
            p = Q[:, None, :3] + np.einsum("mpj,mij->mpi", p, R)
        # gravitational potential: V = -sum m g.r
        V = -(r @ s.gravity) @ s.m
        return T, V, p

    def _points_world(self, P, Q, R, u_ext):
        """World kinematics of the points of every column (position, rotation, velocity, angular velocity) and
        the point Jacobians (root axes) the loads act through."""
        s, m, npnt, ne = self.s, P.shape[0], self.s.n_points, self.s.n_ext
        o = self.points.blocks
        P_r = P[:, o["r"]: o["r"] + 3 * npnt].reshape(m, npnt, 3)
        P_C = P[:, o["C"]: o["C"] + 9 * npnt].reshape(m, npnt, 3, 3)
        P_J = P[:, o["J"]: o["J"] + 3 * npnt * ne].reshape(m, 3 * npnt, ne)
        P_Jw = P[:, o["Jw"]: o["Jw"] + 3 * npnt * ne].reshape(m, 3 * npnt, ne)
        # v_P = J_P u, omega_P = C (J_omega,P u) in root axes, with the operations of System._points_world (the
        # contact, which cancels large terms at rest, sees the numbers of the column-by-column path)
        v_R = np.matmul(P_J, u_ext[:, :, None]).reshape(m, npnt, 3)
        w_R = np.einsum("mpij,mpj->mpi", P_C, np.matmul(P_Jw, u_ext[:, :, None]).reshape(m, npnt, 3))
        if R is None:
            return (P_r, P_C, v_R, w_R), P_J, P_Jw, P_C
        R_T = np.swapaxes(R, 1, 2)
        world = (Q[:, None, :3] + np.matmul(P_r, R_T), np.matmul(R[:, None], P_C), np.matmul(v_R, R_T),
                 np.matmul(w_R, R_T))
        return world, P_J, P_Jw, P_C

    def _mass_and_forcing(self, E, Q, R, u_ext, ap):
        """M (m, n, n) and f (m, n) without loads from the eom buffers E (m, size): Kane's M = J^T diag(d) J,
        f = J^T h, h = d (g - a^0) - [0; omega x I omega] (every I_b diagonal). M depends on q only: computed once
        for each distinct q of the columns ``Q`` (a Jacobian's columns perturb one state each: the u and z columns
        share the unperturbed q)."""
        s, m = self.s, E.shape[0]
        nb, n, ne = s.n_dyn, s.n_u, s.n_ext
        J = E[:, : 6 * nb * ne].reshape(m, 6 * nb, ne)
        Ju = J[:, :, :n]
        b0 = self.eom.blocks["bias"]
        acc = -E[:, b0: b0 + 6 * nb]  # [g - a^0; -alpha^0], g in root axes (R^T g) once per body
        g_R = np.broadcast_to(s.gravity, (m, 3)) if R is None else np.einsum("i,mij->mj", s.gravity, R)
        acc[:, : 3 * nb] += np.tile(g_R, nb)
        if s.n_p:
            acc -= np.einsum("mkj,j->mk", J[:, :, n:], ap)
        h = s._d * acc
        if s._gyroscopic:
            w = np.einsum("mkj,mj->mk", J[:, 3 * nb:], u_ext).reshape(m, nb, 3)
            # Euler's gyroscopic term (omega x I omega)_i = (I_k - I_j) omega_j omega_k, (i, j, k) cyclic
            h[:, 3 * nb:] -= (s._dI_cyclic * w[:, :, _CYCLIC_1] * w[:, :, _CYCLIC_2]).reshape(m, 3 * nb)
        first, inverse = _distinct_rows(Q)
        # M = J^T diag(d) J = A^T A with A = diag(sqrt d) J (d > 0: masses and principal inertias)
        A = Ju[first] * self._sqrt_d
        M = np.matmul(np.swapaxes(A, 1, 2), A)[inverse]
        return M, np.matmul(h[:, None, :], Ju)[:, 0]

    def _load_forces(self, loads, R, P_J, P_Jw, P_C):
        """Generalized forces (m, n) of the point forces and torques (world axes) and joint torques of ``loads``."""
        s, m, n = self.s, len(loads), self.s.n_u
        shape = (m, s.n_points, 3)
        if all(L is not None and L.point_force is not None and L.point_torque is not None for L in loads):
            # every column has its point loads (a rover's contacts): stacked in one call each
            F = np.reshape([L.point_force for L in loads], shape).astype(float, copy=False)
            T = np.reshape([L.point_torque for L in loads], shape).astype(float, copy=False)
            one_by_one = False
        else:
            F, T = np.zeros(shape), np.zeros(shape)
            one_by_one = True
        tau = np.zeros((m, len(s.joint_names)))
        for k, L in enumerate(loads):
            if L is None:
                continue
            if one_by_one and L.point_force is not None:
                F[k] = np.reshape(L.point_force, (s.n_points, 3))
            if one_by_one and L.point_torque is not None:
                T[k] = np.reshape(L.point_torque, (s.n_points, 3))
            for name, value in (L.joint_torque or {}).items():
                i = s._joint_index.get(name)
                if i is None:
                    raise ValueError(f"joint_torque: {name!r} is not an actuable joint; choose from {s.joint_names}")
                tau[k, i] = value
        if R is not None:  # world -> root axes: R^T F per row
            F, T = np.einsum("mpj,mji->mpi", F, R), np.einsum("mpj,mji->mpi", T, R)
        T_B = np.einsum("mpji,mpj->mpi", P_C, T)  # root -> body axes: C^T T
        # generalized active forces: F . v_P,r + T . omega_b,r + B^T tau
        return (np.einsum("mki,mk->mi", P_J[:, :, :n], F.reshape(m, -1))
                + np.einsum("mki,mk->mi", P_Jw[:, :, :n], T_B.reshape(m, -1)) + tau @ s.joint_map)

    def _qdot(self, Q, U, R):
        """dq/dt (m, n_q): x' = R v, the quaternion kinematics, q_joint' = u_joint (System.qdot)."""
        s = self.s
        if not s.floating:
            return U[:, : s.n_qj]
        return np.concatenate((np.einsum("mij,mj->mi", R, U[:, :3]), quaternion_rates(Q[:, 3:7].T, U[:, 3:6].T).T,
                               U[:, 6:]), axis=1)

    @staticmethod
    def _extra_rates(loads, n_extra):
        rates = np.empty((len(loads), n_extra))
        for k, L in enumerate(loads):
            if L is None or L.extra_rate is None:
                raise ValueError("loads must return Loads.extra_rate for the extra states")
            zd = np.asarray(L.extra_rate, dtype=float)
            if zd.shape != (n_extra,):
                raise ValueError(f"Loads.extra_rate must have shape ({n_extra},), got {zd.shape}")
            rates[k] = zd
        return rates
