"""The named output time series of a run of :func:`mbs.simulate.simulate`, computed once per run (or chunk) at its
output samples: the base attitude (roll, pitch, yaw, tilt), the kinetic and potential energy, the world
positions of the points, and the loads' own outputs (``Loads.outputs``).

With batched loads (:class:`mbs.coupling.BatchedLoads`) and the column batch (:class:`mbs.batch.ColumnBatch`) the
samples' kinematics come from one evaluation of the generated code over the samples and their loads from one
``loads.many`` call (the same numbers as sample by sample); else sample by sample.

Symbol table
------------
=======  ====================  ====================================================  =======
symbol   Python name           meaning                                               SI unit
=======  ====================  ====================================================  =======
t        ``t``                 output sample times (n_t,)                            s
y        ``y``                 states at the samples (n_states, n_t)                 mixed
T        ``kinetic_energy``    kinetic energy                                        J
V        ``potential_energy``  gravitational potential energy                        J
theta    ``tilt``              angle between the base z axis and the world vertical  rad
=======  ====================  ====================================================  =======
"""
from __future__ import annotations

import numpy as np

from .quaternion import euler_angles, rotation_matrix
from .stepping import _RhsFailure

__all__ = ["outputs"]

_FAILURES = (_RhsFailure, ArithmeticError, ValueError, np.linalg.LinAlgError)


def outputs(problem, t, y) -> dict:
    """The named outputs (n_t,) of the samples ``t`` (n_t,), ``y`` (n_states, n_t) of a run of ``problem`` (an
    :class:`mbs.simulate._Problem`): NaN where a sample does not give a loads output.

    Examples
    --------
    The pendulum at rest at 0.3 rad, two samples: its potential energy -m g l cos(q) (1 kg, 1 m), no speed:

    >>> import math
    >>> import mbs.examples as ex
    >>> from mbs.simulate import rhs_function
    >>> out = outputs(rhs_function(ex.pendulum_system()), np.array([0.0, 1.0]), np.array([[0.3, 0.3], [0.0, 0.0]]))
    >>> out["kinetic_energy"].tolist(), bool(np.allclose(out["potential_energy"], -9.81 * math.cos(0.3)))
    ([0.0, 0.0], True)
    """
    s = problem.s
    names = []
    if s.floating:
        names += ["roll", "pitch", "yaw", "tilt"]
    names += ["kinetic_energy", "potential_energy"]
    names += [f"{p}_{c}" for p in s.point_names for c in "xyz"]
    motions = [problem.motion(tk) for tk in t]
    loads = _output_loads(problem, t, y, motions)
    columns = _mechanical_outputs(problem, t, y, motions)
    arr = np.column_stack(columns).reshape(t.size, len(names))
    out = {n: arr[:, i].copy() for i, n in enumerate(names)}
    user = {}
    for k in range(t.size if loads is not None else 0):
        L = loads[k]
        for key, val in ((L.outputs or {}) if L is not None else {}).items():
            column = user.get(key)
            if column is None:  # NaN where a sample does not give the output
                column = user[key] = np.full(t.size, np.nan)
            column[k] = val
    out.update(user)
    return out


def _sample_states(problem, t, y, motions):
    """The states of the samples for ``loads.many``: with the column batch, and the same prescribed motion at
    every sample (a held steering), from one evaluation of the generated code (an :class:`mbs.coupling.StateBatch`);
    else sample by sample."""
    first = motions[0]
    # the same prescribed (q_p, u_p, a_p) at every sample, compared as one array (NaN compares unequal)
    held = bool((np.array(motions) == np.array(first)).all())
    if problem._batch is not None and held:
        return problem._batch.kinematics(float(t[0]), y, first).state_batch(t.tolist(), *first[:2])
    return [problem._kinematics(t[k], y[:, k], problem.s._ws_rhs)[0] for k in range(t.size)]


def _output_loads(problem, t, y, motions):
    """The loads at every output sample (None where they fail), in one ``loads.many(states, outputs=True)`` call
    when the loads are batched (:class:`mbs.coupling.BatchedLoads`); None without loads."""
    if problem.loads is None:
        return None
    many = problem.many
    if many is not None and problem.s.n_points:
        problem.n_eval += t.size
        try:
            return many(_sample_states(problem, t, y, motions), outputs=True)
        except _FAILURES:
            problem.n_eval -= t.size  # one sample failed: sample by sample below (NaN where it fails)
    loads = []
    for k in range(t.size):
        try:
            loads.append(problem.evaluate(t[k], y[:, k])[1])
        except _FAILURES:
            loads.append(None)
    return loads


def _mechanical_outputs(problem, t, y, motions) -> list:
    """The columns (n_t,) or (n_t, k) of the outputs of the mechanics at the samples: roll, pitch, yaw, tilt
    (floating base), the kinetic and potential energy, the world positions of the points; with the column batch
    (:meth:`mbs.batch.ColumnBatch.energies_and_points`) in one evaluation of the generated code, else sample by
    sample."""
    s, cols = problem.s, []
    if s.floating:
        R = np.array([rotation_matrix(y[3:7, k]) for k in range(t.size)]).reshape(t.size, 3, 3)
        # tilt: angle between the base z axis and the world vertical
        tilt = np.arccos(np.clip(R[:, 2, 2], -1.0, 1.0))
        cols.append(np.column_stack((euler_angles(R), tilt)))
    if problem._batch is not None:
        QP, UP = (np.array([mo[i] for mo in motions]).reshape(t.size, s.n_p).T for i in (0, 1))
        T, V, p = problem._batch.energies_and_points(y, QP, UP)
        return cols + [T, V, p.reshape(t.size, -1)]
    rows = []
    for k in range(t.size):
        q, u = y[: s.n_q, k], y[s.n_q: s.n_q + s.n_u, k]
        qp, up, _ = motions[k]
        row = list(s.energy(q, u, qp, up))
        if s.n_points:
            row += s.point_state(q, u, qp, up).position.ravel().tolist()
        rows.append(row)
    return cols + [np.array(rows).reshape(t.size, -1)]
