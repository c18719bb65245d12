"""Integration of a :class:`mbs.system.System` with scipy's ODE solvers, extra states, loads and events.

The state is ``y = [q, u, z]``: generalized coordinates, generalized speeds (``System.state_names``) and the
caller's extra states ``z`` (soil states, drive-controller states), in that order.

At every right-hand-side call the user's ``loads(t, state)`` receives a :class:`State` (q, u, z and the world
kinematics of every point of interest) and returns :class:`Loads`: forces/torques at the points (world axes),
joint torques, the derivatives of the extra states and optional named outputs. Kane's equations then give
du/dt:

.. math:: M(q)\\,\\dot u = f(q, u, t) + J_P(q)^T F_P + B^T \\tau

The step loop (:mod:`mbs.stepping`) drives a scipy ``OdeSolver`` (``DOP853``, ``RK45``, ``Radau``, ``BDF``,
``LSODA``) directly, the way ``solve_ivp`` does, so that a failure inside the right-hand side (a singular mass
matrix, a non-finite derivative, a ValueError from a soil model) ends the run with ``status = -1`` and keeps
every step computed so far. Events follow the ``solve_ivp`` convention (``event(t, y) -> float``, ``terminal``,
``direction``).

Symbol table
------------
======  =============  ========================================  ==========
symbol  Python name    meaning                                   SI unit
======  =============  ========================================  ==========
t       ``t``          time                                      s
y       ``y``          state [q, u, z]                           mixed
z       ``z``          extra states                              caller's
F_P     ``point_force`` force at point P, world axes             N
tau     ``joint_torque`` joint torque                            N m
======  =============  ========================================  ==========
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .batch import ColumnBatch
from .coupling import BatchedLoads
from .jacobian import JacobianCache
from .outputs import outputs as _outputs
from .quaternion import rotation_matrix
from .stepping import _HUGE, _METHODS, _RhsFailure, integrate_steps
from .state import Loads, State
from .system import PointState, System, solve_spd

__all__ = ["Loads", "State", "Event", "SimulationResult", "JacobianCache", "simulate", "constant", "rhs_function"]

@dataclass(frozen=True)
class Event:
    """An event ``function(t, y) -> float`` (zero crossing), as in :func:`scipy.integrate.solve_ivp`.

    ``terminal=True`` stops the run; ``direction`` > 0 triggers only on rising, < 0 only on falling crossings.

    Examples
    --------
    The pendulum released at 0.3 rad first passes the bottom (q falling through 0) after a quarter period,
    sqrt(l/g) K(sin^2(theta_0 / 2)) (complete elliptic integral K; l = (m l^2 + I_yy) / (m l) for the
    small box bob):

    >>> import math
    >>> from scipy.special import ellipk
    >>> import mbs.examples as ex
    >>> bottom = Event("bottom", lambda t, y: y[0], terminal=True, direction=-1.0)
    >>> r = simulate(ex.pendulum_system(), (0.0, 2.0), [0.3], [0.0], events=[bottom])
    >>> l_eff = (1.0 + 2 * 0.01**2 / 12) / 1.0
    >>> t_quarter = math.sqrt(l_eff / 9.81) * float(ellipk(math.sin(0.15) ** 2))
    >>> r.status, abs(float(r.t_events["bottom"][0]) - t_quarter) < 1e-6
    (1, True)
    """

    name: str
    function: Callable[[float, np.ndarray], float]
    terminal: bool = True
    direction: float = 0.0


@dataclass(frozen=True, repr=False)
class SimulationResult:
    """Result of :func:`simulate` (scipy-like field names).

    Attributes
    ----------
    t : ndarray (n_t,)
    y : ndarray (n_states, n_t)
        States in the order of ``state_names`` ([q, u, z]).
    state_names : tuple of str
    status : int
        0 reached the end of ``t_span``; 1 a terminal event occurred; -1 integration failed (see message).
    message : str
    nfev, njev, nlu : int
        Right-hand-side evaluations counted by the solver (its steps), Jacobian evaluations, LU decompositions.
    t_events : dict name -> ndarray
        Times at which each event occurred.
    outputs : dict name -> ndarray (n_t,)
        Named time series: base ``roll``, ``pitch``, ``yaw``, ``tilt`` (rad, floating base only),
        ``kinetic_energy``, ``potential_energy`` (J), ``<point>_x/_y/_z`` (m, world), plus ``Loads.outputs``.
    n_rhs : int
        Every right-hand-side evaluation: the solver's ``nfev`` plus the finite-difference Jacobian columns of the
        stiff solvers and the evaluations for ``outputs`` (the measure of the cost of a run).
    step_size : float or None
        The step size [s] the solver had settled on before the end of ``t_span`` cut its last step short (the
        step it would take next, BDF's and Radau's ``h_abs``, else the last step), a ``first_step`` for a run
        continued from here; None when no step was taken.

    Examples
    --------
    >>> import mbs.examples as ex
    >>> r = simulate(ex.pendulum_system(), (0.0, 2.0), [0.3], [0.0])
    >>> r
    SimulationResult(status=0, message='reached the end of t_span', t=[0 .. 2] (... samples), y.shape=(2, ...), ...)
    >>> r.success, r.state_names, r.y.shape == (2, r.t.size), float(r.state("q_hinge")[0])
    (True, ('q_hinge', 'u_hinge'), True, 0.3)
    >>> energy = r.outputs["kinetic_energy"] + r.outputs["potential_energy"]  # conserved without loads
    >>> float(np.ptp(energy)) < 1e-7
    True
    """

    t: np.ndarray
    y: np.ndarray
    state_names: tuple[str, ...]
    status: int
    message: str
    nfev: int
    njev: int
    nlu: int
    t_events: dict = field(default_factory=dict)
    outputs: dict = field(default_factory=dict)
    n_rhs: int = 0
    step_size: float | None = None

    @property
    def success(self) -> bool:
        """True unless the integration failed (a terminal event is a success)."""
        return self.status >= 0

    def state(self, name: str) -> np.ndarray:
        """Time series of one state by name."""
        return self.y[self.state_names.index(name)]

    def __repr__(self):
        return (f"SimulationResult(status={self.status}, message={self.message!r}, t=[{self.t[0]:.4g} .. "
                f"{self.t[-1]:.4g}] ({self.t.size} samples), y.shape={self.y.shape}, nfev={self.nfev}, "
                f"outputs={sorted(self.outputs)[:6]}{'...' if len(self.outputs) > 6 else ''})")


def constant(value: float) -> Callable[[float], tuple[float, float, float]]:
    """A prescribed motion held at ``value`` (rad or m): returns t -> (value, 0, 0).

    Examples
    --------
    >>> constant(0.2)(5.0)
    (0.2, 0.0, 0.0)
    """
    v = float(value)
    return lambda t: (v, 0.0, 0.0)


_EMPTY_LIST: list = []
_EMPTY = np.zeros(0)
_MAX_BAD = 60  # non-finite evaluations without an accepted step before the run is stopped


@dataclass(frozen=True)
class _PointJacobians:
    """A copy of the point-Jacobian buffers of a workspace (what ``System._load_forces`` reads)."""

    P_J: np.ndarray
    P_Jw: np.ndarray
    P_C: np.ndarray


class _Problem:
    """The right-hand side dy/dt = F(t, y) of a system with loads, prescribed motion and extra states."""

    def __init__(self, system: System, loads, prescribed, n_extra):
        self.s, self.loads, self.n_extra = system, loads, n_extra
        missing = set(system.prescribed_names) - set(prescribed or {})
        extra = set(prescribed or {}) - set(system.prescribed_names)
        if missing or extra:
            raise ValueError(f"prescribed must give exactly the prescribed joints {system.prescribed_names}: "
                             f"missing {sorted(missing)}, unknown {sorted(extra)}")
        self.prescribed = [prescribed[n] for n in system.prescribed_names]
        # the batched form of the loads (mbs.coupling.BatchedLoads), or None: state by state
        self.many = loads.many if isinstance(loads, BatchedLoads) else None
        self.non_finite: list[float] = []  # times at which the derivative was not finite
        self.bad_in_step = 0  # non-finite evaluations since the last accepted step
        self.max_steps = 200_000
        self.n_eval = 0  # every evaluation (solver steps, Jacobian columns, outputs)
        self.settled_step = None  # the solver's step size before the end of t_span cut it (mbs.stepping) [s]
        if n_extra and loads is None:
            raise ValueError("extra states need a loads function returning Loads.extra_rate")
        # fixed base, no loads, no prescribed joints, no extra states, q = q_joint: u is dq/dt as it stands
        self._lean = (loads is None and not system.floating and not system.n_p and not n_extra
                      and system.n_q == system.n_u)
        # a Jacobian's columns all at once with numpy (mbs.batch), with batched loads; None: column by column
        self._batch = ColumnBatch.of(system) if self.many is not None and not self._lean else None
        # the states dy/dt does not read: the cyclic coordinates (System.cyclic_coordinates), where the loads read
        # the configuration only through the points (mbs.coupling: loads.reads_coordinates False) or there are none
        reads_q = loads is not None and getattr(loads, "reads_coordinates", True)
        base = 7 if system.floating else 0
        self.unread_states = np.array([] if reads_q else [base + system.code.q_names.index(name)
                                                           for name in system.cyclic_coordinates], dtype=np.intp)

    def motion(self, t):
        if not self.prescribed:
            return _EMPTY, _EMPTY, _EMPTY
        vals = np.array([f(t) for f in self.prescribed], dtype=float).reshape(len(self.prescribed), 3)
        return vals[:, 0], vals[:, 1], vals[:, 2]

    def evaluate(self, t, y):
        """(dy/dt, Loads or None)."""
        kin = self._kinematics(t, y, self.s._ws_rhs)
        L = None if self.loads is None else self.loads(t, kin[0])
        return self._finish(t, kin, L, self.s._ws_rhs), L

    def _kinematics(self, t, y, ws):
        """(State, R, lists for the generated code) at (t, y); fills the points buffer of ``ws``."""
        s = self.s
        n_q = s.n_q
        q, u = y[:n_q], y[n_q: n_q + s.n_u]
        qp, up, ap = self.motion(t)
        if s.floating:
            qj, R = q[7:], rotation_matrix(q[3:7])
        else:
            qj, R = q, None
        qjl, qpl = qj.tolist(), qp.tolist()
        u_ext = np.concatenate((u, up)) if s.n_p else u
        points = None
        if self.loads is not None and s.n_points:
            ws.points(qjl, qpl)
            points = s._points_world(ws, q, R, u_ext)
        return State(t, q, u, y[n_q + s.n_u:], points, qp, up), R, ap, qjl, qpl, u_ext

    def _finish(self, t, kin, L, point_jacobians, mechanics=None):
        """dy/dt from the kinematics ``kin`` and the loads L (``point_jacobians``: the points buffer the loads'
        point forces act through: the workspace itself, or a copy for a batch). ``mechanics``: a list, empty to
        keep copies of this state's M and f (without loads) in it, or holding those of a state with the same
        q and u to reuse."""
        self.n_eval += 1
        s, ws = self.s, self.s._ws_rhs
        state, R, ap, qjl, qpl, u_ext = kin
        q, u, up = state.q, state.u, state.up
        if mechanics:
            M, f = mechanics[0].copy(), mechanics[1].copy()
        else:
            ws.eom(qjl, qpl, u_ext.tolist())
            M, f = s._mass_and_forcing(ws, R, u, up, ap, u_ext)
            if mechanics is not None:
                mechanics.extend((M.copy(), f.copy()))
        if L is not None and (L.point_force is not None or L.point_torque is not None or L.joint_torque):
            f = f + s._load_forces(point_jacobians, R, L.point_force, L.point_torque, L.joint_torque)
        n_q, n_qu = s.n_q, s.n_q + s.n_u
        dy = np.empty(n_qu + self.n_extra)  # [dq/dt, du/dt, dz/dt], a new array at every call
        try:
            dy[n_q:n_qu] = solve_spd(M, f)
        except np.linalg.LinAlgError as exc:
            raise _RhsFailure(f"singular mass matrix at t = {t:.6g} s ({exc})") from None
        s._qdot_into(dy[:n_q], q, u, R)
        if self.n_extra:
            if L is None or L.extra_rate is None:
                raise ValueError("loads must return Loads.extra_rate for the extra states")
            zd = np.asarray(L.extra_rate, dtype=float)
            if zd.shape != (self.n_extra,):
                raise ValueError(f"Loads.extra_rate must have shape ({self.n_extra},), got {zd.shape}")
            dy[n_qu:] = zd
        if not math.isfinite(np.add.reduce(dy)):  # NaN or inf somewhere
            # a trial stage of a too-long step can leave the physical range: hand the solver a huge finite
            # derivative so that it rejects the step and retries shorter (NaN would poison its step control)
            self.non_finite.append(t)
            self.bad_in_step += 1
            if self.bad_in_step > _MAX_BAD:
                raise _RhsFailure(f"non-finite state derivative in {self.bad_in_step} evaluations in a row, "
                                  f"first at t = {self.non_finite[-self.bad_in_step]:.6g} s")
            dy = np.nan_to_num(dy, nan=_HUGE, posinf=_HUGE, neginf=-_HUGE)
        return dy

    def __call__(self, t, y):
        if self._lean:
            return self._lean_rhs(t, y)
        return self.evaluate(t, y)[0]

    def _lean_rhs(self, t, y):
        """dy/dt of a fixed-base model without loads, prescribed joints or extra states (the common case of
        small teaching models): the same equations as :meth:`evaluate` with its branches resolved once."""
        s = self.s
        self.n_eval += 1
        u = y[s.n_q:]
        s._ws_rhs.eom(y[: s.n_q].tolist(), _EMPTY_LIST, u.tolist())
        M, f = s._mass_and_forcing(s._ws_rhs, None, u, _EMPTY, _EMPTY)
        try:
            udot = solve_spd(M, f)
        except np.linalg.LinAlgError as exc:
            raise _RhsFailure(f"singular mass matrix at t = {t:.6g} s ({exc})") from None
        dy = np.concatenate((u, udot))
        if not math.isfinite(np.add.reduce(dy)):
            return self.evaluate(t, y)[0]  # the general path handles (and counts) the non-finite case
        return dy

    def columns(self, t, Y):
        """dy/dt for every column of Y (n, m): the finite-difference columns of a Jacobian.

        With batched loads (:class:`mbs.coupling.BatchedLoads`) the loads of all m columns come from one call
        of ``loads.many``, and the mechanics of all m with numpy over the columns (:class:`mbs.batch.ColumnBatch`;
        a batch it cannot take, or a model it does not apply to, goes column by column, the mechanics per
        column); else column by column."""
        if self._batch is not None:
            motion = self.motion(t)
            c = self._batch.kinematics(t, Y, motion)
            dy = self._batch.derivatives(c, self.many(c.state_batch([t] * Y.shape[1], *motion[:2])), self.n_extra)
            if dy is not None:
                self.n_eval += Y.shape[1]
                return dy
        out = np.empty(Y.shape)
        many = self.many
        if many is None or self._lean or not self.s.n_points:
            for k in range(Y.shape[1]):
                out[:, k] = self(t, Y[:, k])
            return out
        ws, n_qu = self.s._ws_rhs, self.s.n_q + self.s.n_u
        kins, jacobians, mechanics = [], [], []
        for k in range(Y.shape[1]):
            y = Y[:, k]
            if k and np.array_equal(y[:n_qu], Y[:n_qu, k - 1]):
                # the same q and u as the column before (an extra state perturbed): its kinematics, M and f
                st, *rest = kins[-1]
                kins.append((State(t, st.q, st.u, y[n_qu:], st.points, st.qp, st.up), *rest))
                jacobians.append(jacobians[-1])
                mechanics.append(mechanics[-1])
                continue
            kins.append(self._kinematics(t, y, ws))
            # the point Jacobians of this column, for its point loads after the batch (the buffer is reused)
            jacobians.append(_PointJacobians(ws.P_J.copy(), ws.P_Jw.copy(), ws.P_C.copy()))
            mechanics.append([])
        loads = many([kin[0] for kin in kins])
        for k, (kin, L) in enumerate(zip(kins, loads)):
            out[:, k] = self._finish(t, kin, L, jacobians[k], mechanics[k])
        return out


def rhs_function(system: System, *, loads=None, prescribed=None, extra_names=()):
    """The right-hand side ``fun(t, y) -> dy/dt`` that :func:`simulate` integrates (for ``solve_ivp`` directly).

    ``y = [q, u, z]``; arguments as in :func:`simulate`. Each call returns a new array.

    Examples
    --------
    >>> import mbs.examples as ex
    >>> fun = rhs_function(ex.pendulum_system())
    >>> [round(float(v), 4) for v in fun(0.0, np.array([0.1, 0.0]))]
    [0.0, -0.9793]
    """
    return _Problem(system, loads, prescribed, len(tuple(extra_names)))


def _check_inputs(system, t_span, q0, u0, z0, extra_names, method, rtol, atol):
    if method not in _METHODS:
        raise ValueError(f"method must be one of {sorted(_METHODS)}, got {method!r}")
    t0, t1 = (float(v) for v in t_span)
    if not (np.isfinite(t0) and np.isfinite(t1) and t1 > t0):
        raise ValueError(f"t_span must be two finite times with t_end > t_start, got {t_span!r}")
    q0, u0, z0 = (np.asarray(v, dtype=float).ravel() for v in (q0, u0, z0))
    for name, v, n, names in (("q0", q0, system.n_q, system.q_names), ("u0", u0, system.n_u, system.u_names),
                              ("z0", z0, len(extra_names), extra_names)):
        if v.shape != (n,) or not np.all(np.isfinite(v)):
            raise ValueError(f"{name} must be {n} finite numbers {tuple(names)}, got {v.tolist()}")
    if system.floating and abs(np.linalg.norm(q0[3:7]) - 1.0) > 1e-6:
        raise ValueError(f"q0 quaternion e0..e3 must have unit norm, got |e| = {np.linalg.norm(q0[3:7]):.6g}")
    y0 = np.concatenate((q0, u0, z0))
    atol_array = np.asarray(atol, dtype=float)
    if not (rtol > 0 and atol_array.shape in ((), y0.shape) and np.all(atol_array > 0)
            and np.all(np.isfinite(atol_array))):
        raise ValueError(f"rtol and atol must be > 0 (atol a finite number, or one per state: {y0.size}), got "
                         f"rtol={rtol!r}, atol={atol!r}")
    return t0, t1, y0


def simulate(system: System, t_span, q0, u0, *, loads=None, z0=(), extra_names=(), prescribed=None,
             events=(), method="DOP853", rtol=1e-8, atol=1e-10, max_step=np.inf, t_eval=None,
             first_step=None, outputs=True, max_steps=200_000, jacobian_cache=None,
             newton_tol=None) -> SimulationResult:
    """Integrate the equations of motion over ``t_span``.

    Parameters
    ----------
    system : System
    t_span : (float, float)
        Start and end time, s.
    q0, u0 : array_like
        Initial coordinates and speeds (``system.q_names``, ``system.u_names``; unit quaternion if floating).
    loads : :class:`mbs.coupling.LoadsFunction`, optional
        ``loads(t, state: State) -> Loads``: external loads, joint torques, extra-state derivatives and outputs
        (module docstring). A :class:`mbs.coupling.BatchedLoads` also has ``loads.many(states, outputs=False) ->
        list of Loads`` (each State with its own time; the outputs only when asked for), which must give the
        loads of the single calls: then the finite-difference columns of a stiff solver's Jacobian and the output
        samples get their loads from one call each.
    z0, extra_names : sequences, optional
        Initial values and names of extra states appended to [q, u].
    prescribed : mapping joint name -> callable ``t -> (value, rate, acceleration)``
        Required for every prescribed joint (e.g. steering angles, rad); see :func:`constant`.
    events : sequence of :class:`Event`
    method : str
        ``"DOP853"`` (default: explicit 8th order, robust with contacts switching on and off), ``"LSODA"``
        (fastest measured for stiff wheel-ground contact at rtol 1e-6, atol 1e-8, but it can stall with
        atol 1e-10 when contacts toggle at the tolerance level; see docs/mbs.md), ``"BDF"``, ``"Radau"``,
        ``"RK45"``, ``"RK23"``.
    rtol, atol, max_step, first_step : float
        Solver tolerances and step limits (as in :func:`scipy.integrate.solve_ivp`); ``atol`` may also be one
        value per state of y = [q, u, z] (e.g. a velocity state in m/s held to another tolerance than a position
        in m).
    t_eval : array_like, optional
        Times at which to store the solution (dense output); default: every solver step.
    outputs : bool
        Compute the named output time series.
    max_steps : int
        Stop with ``status = -1`` after this many accepted steps (guards against a stalled integration).
    jacobian_cache : JacobianCache, optional
        BDF and Radau start from the Jacobian cached there (a run integrated in pieces) and store theirs there;
        ignored by the other methods.
    newton_tol : float, optional
        BDF only (ignored by the other methods): the tolerance of its Newton iteration's convergence test, in
        units of the error test's tolerance atol + rtol |y|, 0 < newton_tol < 1; None (default) keeps scipy's,
        min(0.03, rtol^0.5). 0.1 is the default coefficient of CVODE's Newton test (``nlscoef``, which CVODE
        scales by its error constant: the same number, not the same test); the rover scenarios take 0.1
        (:class:`rovers.scenario.Integration`).

    Returns
    -------
    SimulationResult

    Examples
    --------
    >>> import mbs.examples as ex
    >>> r = simulate(ex.pendulum_system(), (0.0, 1.0), [0.1], [0.0], t_eval=[0.0, 0.5, 1.0])
    >>> r.status, r.y.shape
    (0, (2, 3))
    """
    extra_names = tuple(extra_names)
    t0, t1, y0 = _check_inputs(system, t_span, q0, u0, z0, extra_names, method, rtol, atol)
    if newton_tol is not None and not (isinstance(newton_tol, (int, float)) and 0.0 < newton_tol < 1.0):
        raise ValueError(f"newton_tol must be a number in (0, 1) (the Newton test's tolerance, in units of the "
                         f"error test's) or None, got {newton_tol!r}")
    problem = _Problem(system, loads, prescribed, len(extra_names))
    options = {"rtol": rtol, "atol": atol, "max_step": max_step}
    if newton_tol is not None and method == "BDF":
        options["newton_tol"] = newton_tol
    if first_step is not None:
        options["first_step"] = first_step
    jac = jacobian_cache.function(problem, y0.size, atol) if jacobian_cache is not None else None
    if jac is not None and method in ("BDF", "Radau"):
        options["jac"] = jac
    t_eval = None if t_eval is None else np.asarray(t_eval, dtype=float)
    if not (isinstance(max_steps, int) and max_steps > 0):
        raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
    problem.max_steps = max_steps
    with np.errstate(over="ignore", invalid="ignore"):  # trial stages may overflow; handled in _Problem
        ts, ys, t_events, status, message, solver = integrate_steps(problem, t0, t1, y0, method, options,
                                                                    events, t_eval)
    t_arr = np.array(ts)
    y_arr = np.array(ys).T.reshape(y0.size, t_arr.size)
    out = _outputs(problem, t_arr, y_arr) if outputs and t_arr.size else {}
    return SimulationResult(
        t=t_arr, y=y_arr, state_names=system.state_names + extra_names, status=status, message=message,
        nfev=int(solver.nfev), njev=int(getattr(solver, "njev", 0)), nlu=int(getattr(solver, "nlu", 0)),
        t_events={k: np.array(v) for k, v in t_events.items()}, outputs=out, n_rhs=problem.n_eval,
        step_size=problem.settled_step,
    )
