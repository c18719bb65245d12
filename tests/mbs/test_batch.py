"""The batched finite-difference columns (mbs.batch.ColumnBatch) equal the column-by-column right-hand side:
floating base (quaternion columns, gyroscopic terms, point force and torque in world axes, extra states), fixed
base with a joint torque, the fall-back on a non-finite column, and the models the batch does not take."""
from __future__ import annotations

import numpy as np
import pytest

import mbs
import mbs.examples as ex
from mbs.batch import ColumnBatch
from mbs.simulate import Loads, rhs_function


class SpringAtPoint:
    """Batched loads: a spring-damper force at the point, a torque against the body's spin (world axes), a joint
    torque, and one extra state z with rate -z + x_P (a first-order lag of the point's x)."""

    def __init__(self, joint=None):
        self.joint = joint

    def __call__(self, t, state):
        p = state.points
        force = -40.0 * p.position - 3.0 * p.velocity + np.array([0.0, 0.0, 5.0 * state.z[0]])
        torque = -0.7 * p.angular_velocity + 0.1 * np.cross(p.rotation[0][:, 0], p.velocity[0])
        joint = None if self.joint is None else {self.joint: 2.0 * state.z[0] - 0.5 * float(state.u[-1])}
        return Loads(point_force=force, point_torque=torque, joint_torque=joint,
                     extra_rate=np.array([-state.z[0] + p.position[0, 0]]), outputs={"z": float(state.z[0])})

    def many(self, states, outputs=False):
        return [self(s.t, s) for s in states]


def _columns(system, y, rng, scale=1e-4):
    """A finite-difference-like set of columns: each state perturbed alone, plus three random states."""
    n = y.size
    return np.concatenate([y[:, None] + np.diag(scale * (1.0 + np.abs(y))),
                           y[:, None] + 0.05 * rng.standard_normal((n, 3))], axis=1)


@pytest.fixture(scope="module")
def box():
    return mbs.build_system(ex.floating_box(), cache=False)


@pytest.fixture(scope="module")
def double():
    return mbs.build_system(ex.double_pendulum(), cache=False)


def test_batch_equals_column_by_column_floating_base(box):
    fun = rhs_function(box, loads=SpringAtPoint(), extra_names=("lag",))
    assert fun._batch is not None
    rng = np.random.default_rng(5)
    e = rng.normal(size=4)
    y = np.concatenate([[0.1, -0.2, 0.3], e / np.linalg.norm(e), rng.normal(size=6) * [0.3, 0.3, 0.3, 2, -3, 4],
                        [0.4]])
    Y = _columns(box, y, rng)
    batched = fun.columns(0.3, Y)
    single = np.column_stack([fun(0.3, Y[:, k].copy()) for k in range(Y.shape[1])])
    assert fun.n_eval == 2 * Y.shape[1]
    assert np.allclose(batched, single, rtol=1e-12, atol=1e-12 * np.abs(single).max())
    # the gyroscopic term is there: without it the box's angular accelerations differ
    plain = rhs_function(box, loads=SpringAtPoint(), extra_names=("lag",))
    box_d = box._dI_cyclic.copy()
    try:
        box._dI_cyclic[:] = 0.0
        assert not np.allclose(plain.columns(0.3, Y)[10:13], single[10:13], rtol=1e-6)
    finally:
        box._dI_cyclic[:] = box_d


def test_batch_equals_column_by_column_fixed_base_with_joint_torque(double):
    fun = rhs_function(double, loads=SpringAtPoint(joint="elbow"), extra_names=("lag",))
    assert fun._batch is not None
    rng = np.random.default_rng(6)
    y = np.array([0.4, -0.7, 1.2, -0.5, 0.2])
    Y = _columns(double, y, rng)
    batched = fun.columns(0.0, Y)
    single = np.column_stack([fun(0.0, Y[:, k].copy()) for k in range(Y.shape[1])])
    assert np.allclose(batched, single, rtol=1e-12, atol=1e-12 * np.abs(single).max())
    torque_free = rhs_function(double, loads=SpringAtPoint(), extra_names=("lag",)).columns(0.0, Y)
    assert not np.allclose(torque_free, single, rtol=1e-6)   # the joint torque enters


def test_a_non_finite_column_falls_back_to_column_by_column(box):
    class NotFiniteBeyond(SpringAtPoint):
        def __call__(self, t, state):
            loads = super().__call__(t, state)
            if state.q[0] > 0.15:
                return Loads(point_force=np.full((1, 3), np.nan), extra_rate=loads.extra_rate)
            return loads

    fun = rhs_function(box, loads=NotFiniteBeyond(), extra_names=("lag",))
    y = np.concatenate([[0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], np.zeros(6), [0.0]])
    Y = np.repeat(y[:, None], 3, axis=1)
    Y[0, 1] = 0.2   # this column's force is NaN
    out = fun.columns(0.0, Y)
    assert np.all(np.isfinite(out)) and np.abs(out[:, 1]).max() == 1e100   # mbs's huge stand-in for NaN
    assert fun.non_finite == [0.0] and np.allclose(out[:, 0], fun(0.0, Y[:, 0].copy()))


def test_models_the_batch_does_not_take():
    inertia = ((0.05, 0.01, 0.0), (0.01, 0.04, 0.0), (0.0, 0.0, 0.03))   # products of inertia
    general = mbs.build_system(ex.floating_box(inertia=inertia), cache=False)
    assert ColumnBatch.of(general) is None
    assert rhs_function(general, loads=SpringAtPoint(), extra_names=("lag",))._batch is None
    pendulum = ex.pendulum_system()   # no points of interest
    assert ColumnBatch.of(pendulum) is None
    assert rhs_function(ex.pendulum_system(), loads=lambda t, s: Loads())._batch is None   # loads not batched


def test_output_samples_in_one_batch_equal_the_sample_by_sample_ones(box, double):
    from mbs.simulate import _outputs

    for system, loads, y0 in ((box, SpringAtPoint(), np.r_[0.1, 0.0, 0.2, 0.8, 0.6, 0.0, 0.0, 0.3, 0.0, 0.0, 1.0,
                                                            -2.0, 0.5, 0.1]),
                              (double, SpringAtPoint(joint="elbow"), np.r_[0.4, -0.7, 1.2, -0.5, 0.2])):
        n_q = system.n_q
        r = mbs.simulate(system, (0.0, 0.3), y0[:n_q], y0[n_q:n_q + system.n_u], loads=loads, z0=y0[-1:],
                         extra_names=("lag",), method="BDF", rtol=1e-6, atol=1e-8, t_eval=np.linspace(0.0, 0.3, 7))
        fun = rhs_function(system, loads=loads, extra_names=("lag",))
        assert fun._batch is not None
        batched = _outputs(fun, r.t, r.y)
        fun._batch = None
        single = _outputs(fun, r.t, r.y)
        assert sorted(batched) == sorted(single) and "kinetic_energy" in batched and "z" in batched
        for key, value in single.items():
            assert np.allclose(batched[key], value, rtol=1e-12, atol=1e-12), key
        T, V = system.energy(r.y[:n_q, 3], r.y[n_q:n_q + system.n_u, 3])
        assert np.isclose(batched["kinetic_energy"][3], T, rtol=1e-12) and np.isclose(
            batched["potential_energy"][3], V, rtol=1e-12)


def test_generated_code_that_does_not_evaluate_over_arrays_is_detected():
    from mbs.batch import _evaluates_over_arrays
    from mbs.code import FunctionLayout, GeneratedSource

    def layout(body):
        source = GeneratedSource("f", f"def f(q):\n    a, b, = q\n    return ({body},)\n", (("q", ("a", "b")),), 1,
                                 None, None)
        return FunctionLayout(source, 1, (0,), (), (), ())

    assert _evaluates_over_arrays(layout("sin(a) * b + sqrt(b)"))
    assert not _evaluates_over_arrays(layout("min(a, b)"))     # Python's min on arrays: numpy has no such name
