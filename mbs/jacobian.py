"""The finite-difference Jacobian of a stiff solver, carried from one integration piece to the next.

A run integrated in chunks starts a new BDF or Radau solver in each chunk, and each start would compute a fresh
Jacobian by finite differences (n + 1 right-hand sides, or one batched call of the columns). :class:`JacobianCache`
hands the last one on. The differences are scipy's own (``num_jac``, the routine its solvers use), except that
the columns of the states the right-hand side does not read (``_Problem.unread_states``: the cyclic coordinates
of :attr:`mbs.system.System.cyclic_coordinates` when the loads read the configuration only through the points)
are zero and are not evaluated.

Symbol table
------------
======  ==============  ================================================  ==========
symbol  Python name     meaning                                           SI unit
======  ==============  ================================================  ==========
J       ``J``           d(dy/dt)/dy, finite differences                   1/s (mixed)
n       ``n``           number of states                                  1
======  ==============  ================================================  ==========
"""
from __future__ import annotations

import inspect

import numpy as np

try:  # private in scipy: tested with 1.11-1.17, the range pinned in pyproject.toml; see finite_differences()
    from scipy.integrate._ivp.common import num_jac as _scipy_num_jac
except ImportError:  # pragma: no cover (a scipy without it: the solvers use their own Jacobians)
    _scipy_num_jac = None

__all__ = ["JacobianCache", "finite_differences"]

#: the step factor scipy's num_jac starts every column from (EPS^0.5)
FIRST_FACTOR = float(np.finfo(float).eps) ** 0.5

#: the leading parameters of scipy's num_jac, in the order this module passes them (scipy 1.0-1.17)
NUM_JAC_PARAMETERS = ("fun", "t", "y", "f", "threshold", "factor")


def finite_differences():
    """scipy's ``num_jac`` when this scipy has it with the parameters :class:`JacobianCache` passes, else None.

    ``num_jac`` is private (``scipy.integrate._ivp.common``): a scipy that moved or changed it makes the cache
    step aside (the stiff solvers then compute their own Jacobians), never a failed run.

    Examples
    --------
    >>> finite_differences() is None or list(inspect.signature(finite_differences()).parameters)[:6] == list(
    ...     NUM_JAC_PARAMETERS)
    True
    """
    if _scipy_num_jac is None:
        return None
    try:
        names = tuple(inspect.signature(_scipy_num_jac).parameters)
    except (TypeError, ValueError):
        return None
    return _scipy_num_jac if names[:len(NUM_JAC_PARAMETERS)] == NUM_JAC_PARAMETERS else None


class JacobianCache:
    """The last finite-difference Jacobian of a stiff solver (BDF, Radau), handed on from one :func:`simulate`
    call to the next.

    A run integrated in chunks (:func:`rovers.simulation.run`) starts a new solver in each chunk; without the cache
    each start computes a fresh Jacobian by finite differences (n + 1 right-hand sides). With it, a solver starts
    from the Jacobian its predecessor computed last. The Jacobian only feeds the solver's Newton iteration: a
    stale one costs at most a Newton convergence failure, after which the solver asks for (and gets) a fresh
    one, so the accuracy of the solution is still set by ``rtol``, ``atol``. The finite differences are scipy's
    (``num_jac``, the same as the solvers' own, step factors carried over as well).

    Attributes
    ----------
    J : ndarray (n, n) or None
        Last Jacobian computed; None before the first.
    factor : ndarray (n,) or None
        Step factors of the finite differences (scipy's ``num_jac``).
    computed, reused : int
        Jacobians computed by finite differences; solver starts that took ``J`` instead.

    Examples
    --------
    The pendulum integrated with BDF in two pieces: the second start reuses the first piece's last Jacobian,
    and the solution matches the run in one piece to the tolerance:

    >>> import mbs.examples as ex
    >>> from mbs.simulate import simulate
    >>> system = ex.pendulum_system()
    >>> cache = JacobianCache()
    >>> a = simulate(system, (0.0, 0.5), [0.3], [0.0], method="BDF", rtol=1e-8, atol=1e-10, jacobian_cache=cache)
    >>> b = simulate(system, (0.5, 1.0), a.y[:1, -1], a.y[1:, -1], method="BDF", rtol=1e-8, atol=1e-10,
    ...              jacobian_cache=cache)
    >>> whole = simulate(system, (0.0, 1.0), [0.3], [0.0], method="BDF", rtol=1e-8, atol=1e-10)
    >>> cache.reused, cache.J.shape, bool(np.allclose(b.y[:, -1], whole.y[:, -1], atol=1e-6))
    (1, (2, 2), True)
    """

    def __init__(self):
        self.J = None
        self.factor = None
        self.computed = 0
        self.reused = 0

    def __repr__(self):
        shape = None if self.J is None else self.J.shape
        return f"JacobianCache(J.shape={shape}, computed={self.computed}, reused={self.reused})"

    def function(self, problem, n: int, atol):
        """The ``jac(t, y)`` for a new solver of ``problem`` (n states): its first call (the solver's start)
        returns the cached J, every later call (a Newton failure) finite differences. None if this scipy does not
        have the solvers' finite-difference routine as 1.0-1.17 keep it (the solver then uses its own)."""
        num_jac = finite_differences()
        if num_jac is None:
            return None

        start = [True]
        # the states the right-hand side does not read (mbs.simulate._Problem.unread_states): zero columns, not
        # evaluated
        unread = np.asarray(getattr(problem, "unread_states", ()), dtype=np.intp)
        read = np.setdiff1d(np.arange(n), unread)

        def jac(t, y):
            if start[0]:
                start[0] = False
                if self.J is not None and self.J.shape == (n, n):
                    self.reused += 1
                    return self.J
            f = problem(t, y)
            fun = _columns_reading(problem, y, f, read) if unread.size else problem.columns
            J, factor = num_jac(fun, t, y, f, atol, self.factor)
            if unread.size:
                # d(dy/dt)/dy_j = 0 exactly; the step factors there stay at their start value (nothing to adapt)
                J[:, unread] = 0.0
                factor[unread] = FIRST_FACTOR
            self.J, self.factor = J, factor
            self.computed += 1
            return self.J

        return jac


def _columns_reading(problem, y, f, read):
    """``problem.columns`` for the finite-difference columns about ``y`` (where dy/dt = ``f``), skipping every
    column that moves only states the right-hand side does not read (``read``: the indices of those it reads):
    there it returns ``f`` itself, the number an evaluation would give, without evaluating."""
    y_read = y[read, None]

    def columns(t, Y):
        moves = np.flatnonzero((Y[read] != y_read).any(axis=0))
        if moves.size == Y.shape[1]:
            return problem.columns(t, Y)
        out = np.repeat(f[:, None], Y.shape[1], axis=1)
        if moves.size:
            out[:, moves] = problem.columns(t, Y[:, moves])
        return out

    return columns
