"""The step loop of :func:`mbs.simulate.simulate`: a scipy ``OdeSolver`` driven step by step, events and stops.

Driving the solver directly (the way ``solve_ivp`` does) lets a failure inside the right-hand side (a singular
mass matrix, a non-finite derivative, a ValueError from a soil model) end the run with ``status = -1`` and keep
every step computed so far. Stops: the solver's own failure, more than ``max_steps`` accepted steps, more than
:data:`_MAX_TINY_STEPS` consecutive steps below 1e-13 s, a state beyond 1e50, a terminal event. Events follow
the ``solve_ivp`` convention (``event(t, y) -> float``, ``terminal``, ``direction``), located by brentq on the
dense output.

Symbol table
------------
======  =============  ========================================  ==========
symbol  Python name    meaning                                   SI unit
======  =============  ========================================  ==========
t       ``t``          time                                      s
y       ``y``          state [q, u, z]                           mixed
g_e     ``g_old``      event function values at the last step    caller's
======  =============  ========================================  ==========
"""
from __future__ import annotations

import numpy as np
from scipy import integrate
from scipy.linalg import lapack

__all__ = ["integrate_steps"]

_GETRS = lapack.dgetrs  # what scipy.linalg.lu_solve calls for a real dense LU


class _BDF(integrate.BDF):
    """scipy's BDF, its dense LU solves (about three per step) sent straight to LAPACK ``getrs``, the routine
    ``scipy.linalg.lu_solve`` calls (the same numbers), without lu_solve's wrappers (about 20 us a solve).

    A right-hand side that is not finite raises ValueError, as lu_solve's check does; the LU factors are checked
    where scipy makes them (``lu_factor``).

    ``newton_tol``: the tolerance of the Newton iteration's convergence test, on the weighted norm of the
    remaining correction (scipy's ``newton_tol``, which the step reads); None keeps scipy's own,
    max(10 eps / rtol, min(0.03, rtol^0.5)). The iteration stops when rate / (1 - rate) ||dy|| < newton_tol, the
    norm in units of the tolerance atol + rtol |y| that the step's error test holds to 1. A scipy without that
    attribute keeps its own test.

    Examples
    --------
    >>> import mbs.examples as ex
    >>> from mbs.simulate import simulate
    >>> a = simulate(ex.pendulum_system(), (0.0, 1.0), [0.3], [0.0], method="BDF")
    >>> b = integrate.solve_ivp(lambda t, y: [y[1], -9.81 * 1.0 / (1.0 + 2 * 0.01**2 / 12) * np.sin(y[0])],
    ...                         (0.0, 1.0), [0.3, 0.0], method="BDF", rtol=1e-8, atol=1e-10)
    >>> bool(np.allclose(a.y[:, -1], b.y[:, -1], atol=1e-6))
    True
    """

    def __init__(self, *args, newton_tol=None, **kwargs):
        super().__init__(*args, **kwargs)
        if newton_tol is not None and hasattr(self, "newton_tol"):
            self.newton_tol = float(newton_tol)
        if not isinstance(self.J, np.ndarray) or self.J.dtype != np.float64:
            return  # a sparse or complex problem: scipy's own solves
        self.solve_lu = self._solve_dense

    @staticmethod
    def _solve_dense(LU, b):
        if not np.isfinite(b).all():
            raise ValueError("array must not contain infs or NaNs")
        x, info = _GETRS(LU[0], LU[1], b, overwrite_b=True)
        if info != 0:
            raise ValueError(f"illegal value in {-info}-th argument of internal gesv|posv")
        return x


_METHODS = {"DOP853": integrate.DOP853, "RK45": integrate.RK45, "RK23": integrate.RK23,
            "Radau": integrate.Radau, "BDF": _BDF, "LSODA": integrate.LSODA}
_HUGE = 1e100  # stands in for a non-finite derivative (see mbs.simulate._Problem.evaluate)


class _RhsFailure(RuntimeError):
    """A right-hand side that cannot be evaluated (raised by mbs.simulate._Problem): the run stops there."""


_MAX_TINY_STEPS = 50  # consecutive accepted steps shorter than 1e-13 s before the run is stopped
def _events_in_step(events, g_old, t_old, t_new, y_new, dense, t_events):
    """Zero crossings of the events within one accepted step (brentq on the dense output).

    Records the event times in ``t_events`` (up to the first terminal one), updates ``g_old`` and returns
    (time, name) of the first terminal event, or None.
    """
    found = []
    for i, e in enumerate(events):
        g_new = float(e.function(t_new, y_new))
        crossed = (g_old[i] < 0 <= g_new or g_old[i] > 0 >= g_new) and g_old[i] != g_new
        rising = g_new > g_old[i]
        if crossed and (e.direction == 0 or (e.direction > 0) == rising):
            from scipy.optimize import brentq  # imported on first use (slow import)

            found.append((brentq(lambda tt: e.function(tt, dense(tt)), t_old, t_new, xtol=1e-12), e))
        g_old[i] = g_new
    t_stop = None
    for t_root, e in sorted(found, key=lambda x: x[0]):
        t_events[e.name].append(t_root)
        if e.terminal:
            t_stop = (t_root, e.name)
            break
    return t_stop


def _settled_step(solver):
    """The step [s] ``solver`` would take next: the implicit solvers' ``h_abs``, else the last step's size."""
    h = getattr(solver, "h_abs", None)
    h = solver.step_size if h is None else h
    return float(h) if h is not None and np.isfinite(h) and h > 0.0 else None


class _NoSolver:
    """Stands in for a solver whose construction failed (its first right-hand side raised)."""

    nfev = njev = nlu = 0


def integrate_steps(problem, t0, t1, y0, method, options, events, t_eval):
    """Integrate ``problem`` (a callable ``f(t, y)`` with the attributes of ``mbs.simulate._Problem``) from t0 to t1.

    Returns ``(ts, ys, t_events, status, message, solver)``: the stored times and states (every step, or the
    ``t_eval`` samples from the dense output), event times by name, status 0 (end reached), 1 (terminal event)
    or -1 (stopped, reason in ``message``), and the solver (for its counters).

    Examples
    --------
    >>> import mbs.examples as ex
    >>> from mbs.simulate import simulate
    >>> r = simulate(ex.pendulum_system(), (0.0, 5.0), [0.1], [0.0], max_steps=3)
    >>> r.status, r.message.startswith("stopped after 3 steps"), r.t.size   # the start and three steps kept
    (-1, True, 4)
    """
    try:  # the solver evaluates the right-hand side once when it is built: a failure there is a stop, too
        solver = _METHODS[method](problem, t0, y0, t1, **options)
    except (_RhsFailure, ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
        return ([t0], [y0.copy()], {e.name: [] for e in events}, -1,
                f"stopped at t = {t0:.6g} s: {type(exc).__name__}: {exc}", _NoSolver())
    ts, ys, eval_i = [], [], 0
    if t_eval is None:
        ts.append(t0)
        ys.append(y0.copy())
    elif t_eval.size and t_eval[0] == t0:
        ts.append(t0)
        ys.append(y0.copy())
        eval_i = 1
    t_events = {e.name: [] for e in events}
    g_old = [float(e.function(t0, y0)) for e in events]
    status, message, tiny, n_steps = None, "", 0, 0
    while status is None:
        t_old = solver.t
        try:
            msg = solver.step()
        except (_RhsFailure, ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            status, message = -1, f"stopped at t = {t_old:.6g} s: {type(exc).__name__}: {exc}"
            break
        if solver.status == "failed":
            status, message = -1, f"solver failed at t = {solver.t:.6g} s: {msg}"
            if problem.non_finite:
                message += (f" (non-finite state derivatives in {len(problem.non_finite)} evaluations, "
                            f"first at t = {problem.non_finite[0]:.6g} s)")
            break
        t_new, y_new = solver.t, solver.y.copy()
        problem.bad_in_step = 0
        if solver.status != "finished":  # the last step is cut short by t1: the one before tells the step size
            problem.settled_step = _settled_step(solver)
        n_steps += 1
        if n_steps > problem.max_steps:
            status, message = -1, (f"stopped after {problem.max_steps} steps at t = {t_new:.6g} s (mean step "
                                   f"{(t_new - t0) / n_steps:.3g} s): integration stalled; try looser atol, "
                                   "another method or a larger max_steps")
            break
        tiny = tiny + 1 if t_new - t_old <= 1e-13 * max(1.0, abs(t_new)) else 0
        if tiny > _MAX_TINY_STEPS:
            status, message = -1, f"step size collapsed at t = {t_new:.6g} s ({tiny} steps below 1e-13 s)"
            if problem.non_finite:
                message += (f"; non-finite state derivatives in {len(problem.non_finite)} evaluations, "
                            f"first at t = {problem.non_finite[0]:.6g} s")
            break
        if not np.all(np.abs(y_new) < _HUGE * 1e-50):
            status, message = -1, f"diverged at t = {t_new:.6g} s: a state exceeded 1e50 or is not finite"
            break
        dense = solver.dense_output() if (events or t_eval is not None) else None
        t_stop = _events_in_step(events, g_old, t_old, t_new, y_new, dense, t_events)
        if t_stop is not None:
            t_new, y_new = t_stop[0], dense(t_stop[0])
            status, message = 1, f"terminal event '{t_stop[1]}' at t = {t_new:.6g} s"
        elif solver.status == "finished":
            status, message = 0, "reached the end of t_span"
        if t_eval is None:
            ts.append(t_new)
            ys.append(y_new)
        else:
            while eval_i < t_eval.size and t_eval[eval_i] <= t_new:
                ts.append(t_eval[eval_i])
                ys.append(dense(t_eval[eval_i]) if t_eval[eval_i] != t_new else y_new)
                eval_i += 1
    return ts, ys, t_events, status, message, solver
