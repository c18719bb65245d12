"""Cyclic coordinates: the joint coordinates no generated function of the right-hand side reads (mbs.code.
unread_entries, System.cyclic_coordinates), and the finite-difference Jacobian that leaves their columns out
(mbs.jacobian) when the loads declare that they read the configuration only through the points."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import mbs.examples as ex
from mbs.code import GeneratedSource, compile_source, unread_entries
from mbs.jacobian import JacobianCache, finite_differences
from mbs.simulate import Loads, rhs_function
from rovers.rover_models import load_rover

SPINS = tuple(f"q_spin_{w}_{s}" for s in ("left", "right") for w in ("front", "middle", "rear"))


def _source(body: str, groups=(("q", ("a", "b")), ("u", ("c",)))):
    return GeneratedSource("f", body, groups, 1, None, None)


def test_unread_entries_from_the_syntax_tree():
    src = _source("def f(q, u):\n    a, b, = q\n    c, = u\n    x0 = a * c\n    return (x0 + 1.0,)")
    assert unread_entries(src, "q") == ("b",) and unread_entries(src, "u") == ()
    # an entry read only in a nested expression counts as read
    assert unread_entries(_source("def f(q, u):\n    a, b, = q\n    c, = u\n    return (c * (1 + b),)"), "q") == ("a",)
    # an entry assigned but never loaded is unread
    assert unread_entries(_source("def f(q, u):\n    a, b, = q\n    c, = u\n    b = 2.0\n    return (a,)"), "q") == (
        "b",)


@pytest.mark.parametrize("body", [
    "def f(q, u):\n    return (q[1],)",                              # indexed: every entry read
    "def f(q, u):\n    a, b, = q\n    return (a + len(q),)",         # the argument used beside its unpacking
    "def f(q, u):\n    b, a, = q\n    return (a,)",                  # an unpacking in another order
    "def f(q, u):\n    a, b, = q\n    return (a,",                   # does not parse
])
def test_unread_entries_is_conservative(body):
    assert unread_entries(_source(body), "q") == ()


def test_pendulum_has_no_cyclic_coordinate():
    assert ex.pendulum_system().cyclic_coordinates == ()


@pytest.fixture(scope="module")
def mer():
    return load_rover("mer", (0.0, 0.0, -3.71))


def test_the_wheel_spin_angles_are_cyclic(mer):
    # the six spin angles of MER's axisymmetric wheels, and nothing else: the rocker and bogie angles place the
    # wheels
    assert mer.system.cyclic_coordinates == SPINS


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=32, max_size=32), st.integers(0, 8), st.floats(0.01, 3.0))
def test_cyclic_coordinates_do_not_reach_the_generated_outputs(mer, values, joint, delta):
    """Oracle by evaluation: moving a cyclic coordinate leaves the equations of motion and the points'
    kinematics the same to the bit; moving any other joint coordinate changes them."""
    s = mer.system
    code = s.code
    assert s.n_qj + s.n_p + s.n_ext == len(values) and s.n_qj == 9
    eom, points = (compile_source(code.functions[name].source) for name in ("eom", "points"))
    q, qp, u = values[:s.n_qj], values[s.n_qj:s.n_qj + s.n_p], values[s.n_qj + s.n_p:s.n_qj + s.n_p + s.n_ext]
    moved = list(q)
    moved[joint] += delta
    same = eom(q, qp, u) == eom(moved, qp, u) and points(q, qp) == points(moved, qp)
    assert same == (code.q_names[joint] in s.cyclic_coordinates)


class _Batched:
    """Loads with a ``many`` (so the columns go through mbs.batch): a spring on the front-left spin angle
    (``reads_q``: it reads state.q) or a damper on its rate (reads only u)."""

    def __init__(self, system, reads_q: bool, declare: bool):
        self.i_q = system.q_names.index("q_spin_front_left")
        self.i_u = system.u_names.index("u_spin_front_left")
        self.reads_q = reads_q
        if declare:
            self.reads_coordinates = False

    def __call__(self, t, state):
        tau = -2.0 * float(state.q[self.i_q]) if self.reads_q else -2.0 * float(state.u[self.i_u])
        return Loads(joint_torque={"spin_front_left": tau})

    def many(self, states, outputs=False):
        return [self(s.t, s) for s in states]


def _state(system, seed=3):
    rng = np.random.default_rng(seed)
    q = np.concatenate([[0.0, 0.0, 0.3], [1.0, 0.0, 0.0, 0.0], 0.2 * rng.standard_normal(system.n_qj)])
    u = 0.3 * rng.standard_normal(system.n_u)
    return np.concatenate([q, u])


def _jacobian(problem, y, atol=1e-6):
    cache = JacobianCache()
    jac = cache.function(problem, y.size, atol)
    jac(0.0, y)  # the first call of a new solver: no cached J yet, so finite differences
    return cache


def _spin_columns(system):
    return [system.q_names.index(name) for name in SPINS]


def test_the_jacobian_leaves_the_cyclic_columns_out(mer):
    s = mer.system
    if finite_differences() is None:
        pytest.skip("this scipy has no num_jac")
    y = _state(s)
    loads = _Batched(s, reads_q=False, declare=True)
    problem = rhs_function(s, loads=loads, prescribed=mer.prescribed())
    spins = _spin_columns(s)
    assert problem.unread_states.tolist() == spins
    cache = _jacobian(problem, y)
    # scipy's num_jac over every column, on a problem that evaluates them all (the same loads, undeclared)
    full = rhs_function(s, loads=_Batched(s, reads_q=False, declare=False), prescribed=mer.prescribed())
    assert full.unread_states.size == 0
    J_full, _ = finite_differences()(full.columns, 0.0, y, full(0.0, y), 1e-6, None)
    keep = np.setdiff1d(np.arange(y.size), spins)
    assert np.array_equal(cache.J[:, keep], J_full[:, keep])
    assert np.all(cache.J[:, spins] == 0.0)
    # what the full differences give there is rounding: the batch and the single path differ in the last bits
    assert np.abs(J_full[:, spins]).max() < 1e-5 * np.abs(J_full).max()
    # six evaluations fewer (the base f and the columns; the full one also retried the zero columns)
    assert problem.n_eval <= full.n_eval - len(spins)
    assert np.all(cache.factor[spins] == np.finfo(float).eps ** 0.5)


def test_loads_that_read_q_keep_every_column(mer):
    """A spring on a spin angle reads state.q: without the declaration its column is evaluated, and is not zero
    (it would be, wrongly, if the declaration were not asked for)."""
    s = mer.system
    if finite_differences() is None:
        pytest.skip("this scipy has no num_jac")
    y = _state(s)
    problem = rhs_function(s, loads=_Batched(s, reads_q=True, declare=False), prescribed=mer.prescribed())
    assert problem.unread_states.size == 0
    cache = _jacobian(problem, y)
    i_q, i_udot = s.q_names.index("q_spin_front_left"), s.n_q + s.u_names.index("u_spin_front_left")
    assert abs(cache.J[i_udot, i_q]) > 1.0


def test_no_loads_no_cyclic_column_read(mer):
    """Without loads nothing reads q but the generated code: the cyclic columns are left out."""
    problem = rhs_function(mer.system, prescribed=mer.prescribed())
    assert problem.unread_states.tolist() == _spin_columns(mer.system)
