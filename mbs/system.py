"""The numeric stage: a :class:`System` evaluates M(q), the forcing and the accelerations from generated code.

State layout (``System.state_names``)::

    q = [x, y, z, e0, e1, e2, e3,  q_<joint> ...]     (base pose only when the model has a free joint)
    u = [v_x, v_y, v_z, w_x, w_y, w_z, u_<joint> ...]  (base speeds only when floating)

x, y, z: world position of the base origin (m); e: attitude quaternion base -> world; v, w: velocity of the base
origin and angular velocity of the base, both in BASE axes (body-axis speeds); u_<joint> = d q_<joint>/dt.

External loads (all optional):

* ``point_force`` (n_points, 3) and ``point_torque`` (n_points, 3): force applied AT each point of interest and
  torque on the point's body, both in WORLD axes (N, N m), in the order of ``System.point_names``; they enter
  as J_P^T F (Kane's generalized active forces).
* ``joint_torque``: mapping joint name -> torque (N m) or force (N, prismatic) acting between parent and child
  along the joint axis (e.g. wheel drive torques); enters as B^T tau with B = d q_joint / d u.

Symbol table
------------
=======  =================  ================================================  =======
symbol   Python name        meaning                                           SI unit
=======  =================  ================================================  =======
R        ``R``              base -> world rotation (identity if fixed base)   1
g        ``gravity``        gravity, world axes                               m/s^2
q_p      ``qp``             prescribed joint coordinates                      rad, m
u_p      ``up``             prescribed joint rates                            rad/s
a_p      ``ap``             prescribed joint accelerations                    rad/s^2
F_P      ``point_force``    force at point P, world axes                      N
T_P      ``point_torque``   torque on the body of P, world axes               N m
tau      ``joint_torque``   joint torque / force                              N m, N
=======  =================  ================================================  =======
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

from . import kane
from .code import GeneratedCode, compile_source, unread_entries
from .model import Model
from .quaternion import quaternion_rate, rotation_matrix

__all__ = ["System", "PointState", "solve_spd"]

_EMPTY = np.zeros(0)
_CYCLIC_1, _CYCLIC_2 = np.array([1, 2, 0]), np.array([2, 0, 1])
_DPOSV = lapack.dposv  # (j, k) of (i, j, k) cyclic


@dataclass(frozen=True)
class PointState:
    """Kinematics of the points of interest at one instant, WORLD axes; arrays ordered as ``point_names``.

    The fields come in the canonical order of point states shared by mbs, rovers and terra
    (``terra.interface.GroundContact.evaluate_many``): position, rotation, velocity, angular velocity.

    Attributes
    ----------
    position : ndarray (n_points, 3)    world position, m
    rotation : ndarray (n_points, 3, 3) rotation body -> world of each point's body (columns = body axes);
        for a spinning wheel this is its hub frame (the wheel frame without the spin angle), see
        :func:`mbs.kinematics.spin_symmetric_bodies`
    velocity : ndarray (n_points, 3)    inertial velocity, m/s
    angular_velocity : ndarray (n_points, 3)  inertial angular velocity of each point's body, rad/s

    Examples
    --------
    The tip of a straight-down double pendulum (1 m + 0.8 m) with the shoulder turning at 1 rad/s about y:
    v = omega x r = (0, 1, 0) x (0, 0, -1.8) = (-1.8, 0, 0).

    >>> from mbs.build import build_system
    >>> from mbs.examples import double_pendulum
    >>> ps = build_system(double_pendulum(), cache=False).point_state([0.0, 0.0], [1.0, 0.0])
    >>> np.allclose(ps.position, [[0.0, 0.0, -1.8]]), np.allclose(ps.velocity, [[-1.8, 0.0, 0.0]])
    (True, True)
    >>> np.allclose(ps.rotation[0], np.eye(3)), np.allclose(ps.angular_velocity, [[0.0, 1.0, 0.0]])
    (True, True)
    """

    position: np.ndarray
    rotation: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray


class _Workspace:
    """Compiled generated functions with reusable output buffers and views of the arrays inside them.

    Every view (``Jv``, ``bias_v``, ``P_r``...) shows the values of the latest call. :class:`System` keeps two
    workspaces, one for the integrator's right-hand side and one for the public methods, so that a ``loads``
    callback calling public methods cannot overwrite the right-hand side's numbers.
    """

    def __init__(self, code: GeneratedCode, functions: dict):
        self.fn = functions
        nb, n, ne = len(code.dynamic_bodies), len(code.u_names), len(code.u_names) + len(code.qp_names)
        nb_all = len(code.body_names)
        npnt = len(code.point_names)
        self.buf, self.var = {}, {}
        for name, layout in code.functions.items():
            buf = np.zeros(layout.size)
            buf[list(layout.const_index)] = layout.const_value
            self.buf[name], self.var[name] = buf, np.asarray(layout.var_index, dtype=np.intp)
        self.n_var = {k: v.size for k, v in self.var.items()}
        blocks = {(f, b.name): b.offset for f, lay in code.functions.items() for b in lay.blocks}
        e = self.buf["eom"]
        J = e[: 6 * nb * ne].reshape(6 * nb, ne)  # rows: J_v of every body (3 each), then J_omega
        self.Jv, self.Jw = J[: 3 * nb, :n], J[3 * nb:, :n]
        self.Jpv, self.Jpw, self.Jw_ext = J[: 3 * nb, n:], J[3 * nb:, n:], J[3 * nb:]
        self.Ju, self.Jp = J[:, :n], J[:, n:]
        b0 = blocks[("eom", "bias")]
        self.bias = e[b0: b0 + 6 * nb]
        self.bias_v, self.bias_w = e[b0: b0 + 3 * nb], e[b0 + 3 * nb: b0 + 6 * nb]
        p = self.buf["points"]
        o = {k: blocks[("points", k)] for k in ("r", "C", "J", "Jw")}
        self.P_r = p[o["r"]: o["r"] + 3 * npnt].reshape(npnt, 3)
        self.P_C = p[o["C"]: o["C"] + 9 * npnt].reshape(npnt, 3, 3)
        self.P_J = p[o["J"]: o["J"] + 3 * npnt * ne].reshape(3 * npnt, ne)
        self.P_Jw = p[o["Jw"]: o["Jw"] + 3 * npnt * ne].reshape(3 * npnt, ne)
        g = self.buf["bodies"]
        o = {k: blocks[("bodies", k)] for k in ("r", "C")}
        self.B_r = g[o["r"]: o["r"] + 3 * nb_all].reshape(nb_all, 3)
        self.B_C = g[o["C"]: o["C"] + 9 * nb_all].reshape(nb_all, 3, 3)

        self.eom = self._bind("eom")
        self.points = self._bind("points")

    def _bind(self, name):
        buf, var, fn, n = self.buf[name], self.var[name], self.fn[name], self.n_var[name]

        def evaluate(*args):
            buf[var] = np.fromiter(fn(*args), float, n)

        return evaluate

    def __call__(self, name, *args):
        """Evaluate generated function ``name`` into its buffer."""
        self.buf[name][self.var[name]] = np.fromiter(self.fn[name](*args), float, self.n_var[name])


class System:
    """Numeric equations of motion of a model (from :func:`mbs.build_system` or ``System(model, code)``).

    Examples
    --------
    >>> from mbs.model import Body, Joint, Model, box_inertia
    >>> from mbs.derivation import derive, generate
    >>> bob = Body("bob", 2.0, (0, 0, -1.0), box_inertia(2.0, 0.01, 0.01, 0.01))
    >>> m = Model("pendulum", (bob,), (Joint("hinge", "revolute", "world", "bob", axis=(0, 1, 0)),),
    ...           gravity=(0, 0, -9.81))
    >>> s = System(m, generate(derive(m)))
    >>> round(float(s.mass_matrix([0.0])[0, 0]), 6)   # m l^2 + I_yy
    2.000033
    """

    def __init__(self, model: Model, code: GeneratedCode, gravity=None):
        if code.model_hash != model.kinematic_hash():
            raise ValueError(f"generated code is for another model (hash {code.model_hash[:12]}...)")
        self.model, self.code = model, code
        self.gravity = np.array(model.gravity if gravity is None else gravity, dtype=float)
        if self.gravity.shape != (3,) or not np.all(np.isfinite(self.gravity)):
            raise ValueError(f"gravity must be 3 finite numbers (m/s^2), got {gravity!r}")
        self.floating = code.floating
        self.n_u, self.n_qj, self.n_p = len(code.u_names), len(code.q_names), len(code.qp_names)
        self.n_q = self.n_qj + (7 if self.floating else 0)
        self.n_ext = self.n_u + self.n_p
        self.n_bodies, self.n_points = len(code.body_names), len(code.point_names)
        base_q = ("x", "y", "z", "e0", "e1", "e2", "e3") if self.floating else ()
        self.q_names = base_q + code.q_names
        self.u_names = code.u_names
        self.state_names = self.q_names + self.u_names
        self.point_names, self.body_names = code.point_names, code.body_names
        self.prescribed_names = tuple(n[2:] for n in code.qp_names)
        self.joint_names = code.joint_names
        self._joint_index = {n: i for i, n in enumerate(code.joint_names)}
        self.joint_map = np.array(code.joint_map, dtype=float).reshape(len(code.joint_names), self.n_u)
        self.joint_offset = np.array(code.joint_offset)
        functions = {name: compile_source(lay.source) for name, lay in code.functions.items()}
        self._ws, self._ws_rhs = _Workspace(code, functions), _Workspace(code, functions)
        self._dyn = np.asarray(code.dynamic_bodies, dtype=np.intp)
        self.n_dyn = self._dyn.size
        dyn_bodies = [model.body(code.body_names[i]) for i in code.dynamic_bodies]
        self.m = np.array([b.mass_kg for b in dyn_bodies])
        self.m3 = np.repeat(self.m, 3)
        self.I = np.array([b.inertia for b in dyn_bodies]).reshape(self.n_dyn, 3, 3)
        self._diagonal = bool(np.all(self.I == np.einsum("bii->bi", self.I)[:, :, None] * np.eye(3)))
        # diagonal of the block-diagonal body mass matrix [m_b I_3 ...; I_b ...] when every I_b is diagonal
        self._d = np.concatenate((self.m3, np.einsum("bii->bi", self.I).ravel()))
        nb = self.n_dyn
        self._acc = np.zeros(6 * nb)  # reusable [g - a^0; -alpha^0]
        self._G = np.zeros(6 * nb)  # [g in root axes, once per body; 0]
        self._G_g = self._G[: 3 * nb].reshape(nb, 3)
        self._G_g[:] = self.gravity
        dI = self._d[3 * nb:].reshape(nb, 3)
        self._dI_cyclic = dI[:, _CYCLIC_2] - dI[:, _CYCLIC_1]  # (I_z - I_y, I_x - I_z, I_y - I_x)
        self._dcol = self._d[:, None].copy()
        self._h = np.zeros(6 * nb)  # h = d * acc - [0; omega x I omega]
        self._h_w = self._h[3 * nb:].reshape(nb, 3)
        self._W5 = np.zeros((nb, 5))
        # omega x I omega vanishes identically when no body can turn about more than one of its axes (planar
        # models): decided from the structural zeros of the generated J_omega rows
        lay = code.functions["eom"]
        ne = self.n_ext
        nonzero = np.zeros(lay.size, dtype=bool)
        nonzero[list(lay.var_index)] = True
        nonzero[[i for i, v in zip(lay.const_index, lay.const_value) if v != 0.0]] = True
        rows = nonzero[: 6 * nb * ne].reshape(6 * nb, ne)[3 * nb:].any(axis=1).reshape(nb, 3)
        self._gyroscopic = bool(np.any(rows.sum(axis=1) > 1))
        self._point_body = np.asarray(code.point_body, dtype=np.intp)
        # joint coordinates that neither the equations of motion nor the points' kinematics read (see
        # cyclic_coordinates)
        unread = set(unread_entries(code.functions["eom"].source, "q"))
        unread &= set(unread_entries(code.functions["points"].source, "q"))
        self._cyclic = tuple(n for n in code.q_names if n in unread)

    def __repr__(self):
        return (f"System({self.model.name!r}: {self.n_u} DOF, {self.n_bodies} bodies, {self.n_points} points, "
                f"{self.n_p} prescribed, floating={self.floating})")

    @property
    def cyclic_coordinates(self) -> tuple[str, ...]:
        """The joint coordinates (names in ``q_names``) that the equations of motion and the points' kinematics do
        not read: M(q), f(q, u) and the points' positions, rotations, velocities and Jacobians are the same
        whatever their values, and dq/dt = u does not read them either.

        These are cyclic (ignorable) coordinates in Lagrange's sense that do not reach the points where loads act:
        the spin angle of an axisymmetric wheel. Read from the generated code (:func:`mbs.code.unread_entries`):
        the symbolic simplification has removed them from every expression. A right-hand side whose loads read
        the configuration only through the points (``loads.reads_coordinates`` False, :mod:`mbs.coupling`) does
        not depend on them, and its finite-difference Jacobian has zero columns there (:mod:`mbs.jacobian`).

        Examples
        --------
        >>> import mbs.examples as ex
        >>> ex.pendulum_system().cyclic_coordinates   # the hinge angle sets where the bob hangs
        ()
        """
        return self._cyclic

    def function_docs(self) -> dict[str, str]:
        """Docstrings of the generated functions (argument order), by function name."""
        return {k: f.__doc__ for k, f in self._ws.fn.items()}

    # --- helpers -------------------------------------------------------------------------------------------
    def with_gravity(self, gravity) -> "System":
        """The same equations with another gravity vector (m/s^2, world axes); no re-derivation.

        Examples
        --------
        >>> import mbs.examples as ex
        >>> float(ex.pendulum_system().with_gravity((0, 0, -3.71)).gravity[2])
        -3.71
        """
        return System(self.model, self.code, gravity=gravity)

    def _split(self, q):
        q = np.asarray(q, dtype=float)
        if q.shape != (self.n_q,):
            raise ValueError(f"q must have shape ({self.n_q},) {self.q_names}, got {q.shape}")
        if self.floating:
            return q[7:], rotation_matrix(q[3:7])
        return q, None

    def _prescribed(self, qp, up, ap):
        if self.n_p == 0:
            return _EMPTY, _EMPTY, _EMPTY
        out = []
        for name, v in (("qp", qp), ("up", up), ("ap", ap)):
            arr = np.zeros(self.n_p) if v is None else np.asarray(v, dtype=float)
            if arr.shape != (self.n_p,):
                raise ValueError(f"{name} must have shape ({self.n_p},) for {self.prescribed_names}, got {arr.shape}")
            out.append(arr)
        return tuple(out)

    def _speeds(self, u):
        u = np.asarray(u, dtype=float)
        if u.shape != (self.n_u,):
            raise ValueError(f"u must have shape ({self.n_u},) {self.u_names}, got {u.shape}")
        return u

    def generalized_joint_forces(self, joint_torque) -> np.ndarray:
        """Generalized forces Q = B^T tau of joint torques given as {joint name: N m (or N)}.

        Examples
        --------
        >>> import mbs.examples as ex
        >>> ex.pendulum_system().generalized_joint_forces({"hinge": 2.0})
        array([2.])
        """
        tau = np.zeros(len(self.joint_names))
        for name, value in joint_torque.items():
            i = self._joint_index.get(name)
            if i is None:
                raise ValueError(f"joint_torque: {name!r} is not an actuable joint; choose from {self.joint_names}")
            tau[i] = value
        return self.joint_map.T @ tau

    # --- the equations (``ws``: the workspace whose buffers hold the current evaluation) --------------------
    def _mass_and_forcing(self, ws, R, u, up, ap, u_ext=None):
        """M and f without external loads, from the eom buffer of ``ws`` (Kane's equations, mbs.kane); ``u_ext``
        [u, u_p] when the caller has it."""
        if u_ext is None:
            u_ext = np.concatenate((u, up)) if self.n_p else u
        g_R = self.gravity if R is None else self.gravity @ R  # world -> root axes: R^T g
        nb = self.n_dyn
        if not self._diagonal or self._gyroscopic:  # body angular velocities (only the gyroscopic terms need them)
            w = (ws.Jw_ext @ u_ext).reshape(nb, 3)
        if not self._diagonal:
            a0, al0 = ws.bias_v, ws.bias_w
            if self.n_p:
                a0 = a0 + ws.Jpv @ ap
                al0 = al0 + ws.Jpw @ ap
            M = kane.mass_matrix(self.m3, self.I, ws.Jv, ws.Jw)
            return M, kane.forcing(self.m3, self.I, ws.Jv, ws.Jw, a0, al0, w, g_R)
        # every I_b diagonal: the body mass matrix is the diagonal d = [m_b, m_b, m_b, ...; I_xx, I_yy, I_zz, ...]
        if R is not None:
            self._G_g[:] = g_R  # G = [g repeated per body; 0]
        acc = np.subtract(self._G, ws.bias, out=self._acc)  # [g - a^0; -alpha^0]
        if self.n_p:
            acc -= ws.Jp @ ap
        h = np.multiply(self._d, acc, out=self._h)
        if self._gyroscopic:
            W5 = self._W5  # [w_x, w_y, w_z, w_x, w_y]: cyclic shifts as slices
            W5[:, :3] = w
            W5[:, 3:] = w[:, :2]
            # Euler's gyroscopic term (omega x I omega)_i = (I_k - I_j) omega_j omega_k, (i, j, k) cyclic
            self._h_w -= self._dI_cyclic * W5[:, 1:4] * W5[:, 2:5]
        Ju = np.ascontiguousarray(ws.Ju)  # a copy without the prescribed columns: numpy's fast paths below
        # Kane: M = J^T diag(d) J, f = J^T h
        return Ju.T @ (self._dcol * Ju), Ju.T @ h

    def _load_forces(self, ws, R, point_force, point_torque, joint_torque):
        """Generalized forces of point loads (from the points buffer of ``ws``) and joint torques."""
        n, npnt = self.n_u, self.n_points
        Q = np.zeros(n)
        if point_force is not None and point_torque is not None and R is not None:
            # world -> root axes of forces and torques in one product (the same numbers row by row)
            FT_R = np.concatenate((np.reshape(point_force, (npnt, 3)), np.reshape(point_torque, (npnt, 3)))) @ R
            F_R, T_R = FT_R[:npnt], FT_R[npnt:]
        else:
            F_R = T_R = None
        if point_force is not None:
            if F_R is None:
                F = np.asarray(point_force, dtype=float).reshape(npnt, 3)
                F_R = F if R is None else F @ R  # world -> root axes: R^T F per row
            # generalized active force of a force at P: F . v_P,r
            Q += ws.P_J[:, :n].T @ F_R.ravel()
        if point_torque is not None:
            if T_R is None:
                T = np.asarray(point_torque, dtype=float).reshape(npnt, 3)
                T_R = T if R is None else T @ R
            T_B = np.einsum("pji,pj->pi", ws.P_C, T_R)  # root -> body axes: C^T T
            # generalized active force of a torque on body b: T . omega_b,r
            Q += ws.P_Jw[:, :n].T @ T_B.ravel()
        if joint_torque:
            Q += self.generalized_joint_forces(joint_torque)
        return Q

    def _points_world(self, ws, q, R, u_ext) -> PointState:
        """World kinematics of the points from the points buffer of ``ws``."""
        npnt = self.n_points
        v_R = (ws.P_J @ u_ext).reshape(npnt, 3)
        w_R = np.einsum("pij,pj->pi", ws.P_C, (ws.P_Jw @ u_ext).reshape(npnt, 3))
        if R is None:
            return PointState(position=ws.P_r.copy(), rotation=ws.P_C.copy(), velocity=v_R, angular_velocity=w_R)
        # root -> world axes of positions, velocities and angular velocities in one product (the same numbers)
        world = np.concatenate((ws.P_r, v_R, w_R)) @ R.T
        return PointState(position=q[:3] + world[:npnt], rotation=np.matmul(R, ws.P_C),
                          velocity=world[npnt: 2 * npnt], angular_velocity=world[2 * npnt:])

    def _evaluate(self, q, u, qp, up, ap, point_force=None, point_torque=None, joint_torque=None):
        qj, R = self._split(q)
        u = self._speeds(u)
        qp, up, ap = self._prescribed(qp, up, ap)
        ws = self._ws
        ws("eom", qj.tolist(), qp.tolist(), u.tolist() + up.tolist())
        M, f = self._mass_and_forcing(ws, R, u, up, ap)
        if point_force is not None or point_torque is not None:
            ws("points", qj.tolist(), qp.tolist())
        if point_force is not None or point_torque is not None or joint_torque:
            f = f + self._load_forces(ws, R, point_force, point_torque, joint_torque)
        return M, f, R

    def mass_matrix(self, q, qp=None) -> np.ndarray:
        """Mass matrix M(q), shape (n_u, n_u), for the generalized speeds ``u_names``."""
        qj, _ = self._split(q)
        qp, up, _ = self._prescribed(qp, None, None)
        self._ws("eom", qj.tolist(), qp.tolist(), [0.0] * self.n_ext)
        return kane.mass_matrix(self.m3, self.I, self._ws.Jv, self._ws.Jw)

    def forcing(self, q, u, qp=None, up=None, ap=None, point_force=None, point_torque=None,
                joint_torque=None) -> np.ndarray:
        """Forcing f of M du/dt = f, shape (n_u,); loads as in the module docstring."""
        return self._evaluate(q, u, qp, up, ap, point_force, point_torque, joint_torque)[1]

    def accelerations(self, q, u, qp=None, up=None, ap=None, point_force=None, point_torque=None,
                      joint_torque=None) -> np.ndarray:
        """du/dt = M^-1 f, shape (n_u,)."""
        M, f, _ = self._evaluate(q, u, qp, up, ap, point_force, point_torque, joint_torque)
        return solve_spd(M, f)

    def state_derivative(self, q, u, qp=None, up=None, ap=None) -> np.ndarray:
        """[dq/dt, du/dt] without external loads, shape (n_q + n_u,) (the benchmarked right-hand side)."""
        M, f, R = self._evaluate(q, u, qp, up, ap)
        return np.concatenate((self.qdot(q, u, R), solve_spd(M, f)))

    def qdot(self, q, u, R=None) -> np.ndarray:
        """dq/dt from the speeds: x' = R v, quaternion kinematics with normalisation, q_joint' = u_joint."""
        if self.floating and R is None:
            R = rotation_matrix(q[3:7])
        out = np.empty(self.n_q)
        self._qdot_into(out, q, np.asarray(u, dtype=float), R)
        return out

    def _qdot_into(self, out, q, u, R):
        """:meth:`qdot` written into ``out`` (n_q,) (the right-hand side's state derivative, without a copy); ``R``
        the root's rotation (floating base)."""
        if not self.floating:
            out[:] = u[: self.n_qj]
            return
        out[:3] = R @ u[0:3]
        out[3:7] = quaternion_rate(q[3:7], u[3:6])
        out[7:] = u[6:]

    def point_state(self, q, u, qp=None, up=None) -> PointState:
        """World-axes kinematics of every point of interest (see :class:`PointState`)."""
        qj, R = self._split(q)
        u = self._speeds(u)
        qp, up, _ = self._prescribed(qp, up, None)
        self._ws("points", qj.tolist(), qp.tolist())
        return self._points_world(self._ws, np.asarray(q, dtype=float), R, np.concatenate((u, up)))

    def body_state(self, q, qp=None):
        """Centre-of-mass world positions (n_b, 3) and rotations body -> world (n_b, 3, 3)."""
        qj, R = self._split(q)
        qp, _, _ = self._prescribed(qp, None, None)
        self._ws("bodies", qj.tolist(), qp.tolist())
        r, C = self._ws.B_r.copy(), self._ws.B_C.copy()
        if R is None:
            return r, C
        return np.asarray(q[:3], dtype=float) + r @ R.T, np.matmul(R, C)

    def _body_velocities(self, q, u, qp, up):
        """Centre-of-mass velocities (root axes) and angular velocities (body axes) of the massive bodies."""
        qj, R = self._split(q)
        u = self._speeds(u)
        qp, up, _ = self._prescribed(qp, up, None)
        self._ws("eom", qj.tolist(), qp.tolist(), u.tolist() + up.tolist())
        u_ext = np.concatenate((u, up))
        nb = self.n_dyn
        J = self._ws.buf["eom"][: 6 * nb * self.n_ext].reshape(6 * nb, self.n_ext)
        return (J[: 3 * nb] @ u_ext).reshape(nb, 3), (J[3 * nb:] @ u_ext).reshape(nb, 3), R

    def energy(self, q, u, qp=None, up=None) -> tuple[float, float]:
        """Kinetic and gravitational potential energy (J); V = -sum m_b g . r_b (zero at the world origin).

        .. math:: T = \\tfrac12 \\sum_b m_b v_b^2 + \\omega_b^T I_b \\omega_b,\\qquad V = -\\sum_b m_b\\, g\\cdot r_b
        """
        v, w, _ = self._body_velocities(q, u, qp, up)
        # kinetic energy of rigid bodies: T = 1/2 sum m v.v + w.I w
        T = 0.5 * float(np.sum(self.m * np.sum(v * v, axis=1)) + np.einsum("bi,bij,bj->", w, self.I, w))
        r = self.body_state(q, qp)[0][self._dyn]
        # gravitational potential: V = -sum m g.r
        V = -float(np.sum(self.m * (r @ self.gravity)))
        return T, V

    def momentum(self, q, u, qp=None, up=None) -> tuple[np.ndarray, np.ndarray]:
        """Linear momentum p (kg m/s) and angular momentum h about the world origin (kg m^2/s), world axes.

        .. math:: p = \\sum_b m_b v_b,\\qquad h = \\sum_b r_b \\times m_b v_b + C_b I_b \\omega_b
        """
        v, w, R = self._body_velocities(q, u, qp, up)
        r, C = (a[self._dyn] for a in self.body_state(q, qp))
        mv = self.m[:, None] * (v if R is None else v @ R.T)
        # angular momentum of rigid bodies about O: r x m v + C I omega (body spin part rotated to world)
        spin = np.einsum("bij,bjk,bk->bi", C, self.I, w)
        return mv.sum(axis=0), (kane.cross(r, mv) + spin).sum(axis=0)


def solve_spd(M: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Solve M x = f for a symmetric positive definite M (LAPACK dposv, Cholesky).

    Raises :class:`numpy.linalg.LinAlgError` when M is not positive definite. M and f are overwritten.

    Examples
    --------
    >>> solve_spd(np.array([[4.0, 0.0], [0.0, 2.0]]), np.array([2.0, 1.0]))
    array([0.5, 0.5])
    """
    # M is symmetric: its transpose is the Fortran-ordered array LAPACK wants (no copy); both are overwritten
    _, x, info = _DPOSV(M.T, f, overwrite_a=1, overwrite_b=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"mass matrix not positive definite (LAPACK dposv info = {info})")
    return x
