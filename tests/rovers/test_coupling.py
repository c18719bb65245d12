"""The coupling from soil to equations of motion: a named layout of the extra states for any contact model (any
number of states per wheel), batched loads equal to single ones, forces handed to mbs in world axes."""
import numpy as np
import pytest

import terra
from mbs.coupling import BatchedLoads, LoadsFunction, StateBatch
from mbs.simulate import rhs_function
from terra.terrain import FlatSurface, Terrain
from rovers.coupling import ExtraStates, RoverCoupling
from rovers.drive import DriveCommand
from rovers.rover_models import load_rover
from rovers.wheel_ground import SixWheelGround, soft_soil

SAND = terra.soils.get("dry_sand")


class TwoStateContact:
    """terra's steady soft soil with two made-up states per wheel (say a pressure and a shear displacement):
    rates a = -a + x (the wheel's x) and b = 10 + k b, so that every wheel's rates tell where they came from."""

    n_states = 2

    def __init__(self, wheel):
        self.inner = soft_soil(SAND, 3.71, wheel)

    def initial_state(self):
        return np.array([1.0, 2.0])

    def evaluate_many(self, t, positions, rotations, velocities, angular_velocities, states, terrain,
                      frame="carrier"):
        inner_states = np.tile(self.inner.initial_state(), (len(positions), 1))   # the soil's own states held
        f, m, _, out = self.inner.evaluate_many(t, positions, rotations, velocities, angular_velocities,
                                                inner_states, terrain, frame=frame)
        rates = np.column_stack([-states[:, 0] + positions[:, 0], 10.0 + 3.0 * states[:, 1]])
        return f, m, rates, out


@pytest.fixture(scope="module")
def mer():
    return load_rover("mer", (0.0, 0.0, -3.71))


def test_any_number_of_contact_states_is_laid_out_by_name(mer):
    ground = SixWheelGround(TwoStateContact(mer.wheel), Terrain(FlatSurface(0.0), SAND))
    coupling = RoverCoupling(mer, ground, mer.drive, DriveCommand("speed", (0.3,) * 6))
    layout = coupling.layout
    assert layout.size == 6 + 12 and layout.names[6:9] == ("ground0_FL", "ground1_FL", "ground0_FR")
    z0 = coupling.initial_state()
    assert layout.per_wheel(z0, "contact").tolist() == [[1.0, 2.0]] * 6 and layout.block(z0, "drive").sum() == 0
    q0, u0 = mer.pressed_in_state(np.full(6, 0.02))
    fun = rhs_function(mer.system, loads=coupling, prescribed=mer.prescribed(), extra_names=layout.names)
    y = np.concatenate([q0, u0, z0])
    dy, loads = fun.evaluate(0.0, y)
    rates = layout.per_wheel(dy[mer.system.n_q + mer.system.n_u:], "contact")
    qp = np.zeros(mer.system.n_p)
    x = mer.system.point_state(q0, u0, qp, qp).position[mer.wheel_point][:, 0]
    assert np.allclose(rates[:, 0], -1.0 + x) and np.allclose(rates[:, 1], 16.0)   # each wheel's own states
    assert np.allclose(layout.block(dy[mer.system.n_q + mer.system.n_u:], "drive"), 0.3)  # PI: omega_ref - 0


def test_the_coupling_is_a_batched_loads_and_its_batch_equals_single_calls(mer):
    ground = SixWheelGround(TwoStateContact(mer.wheel), Terrain(FlatSurface(0.0), SAND))
    coupling = RoverCoupling(mer, ground, mer.drive, DriveCommand("speed", (0.3,) * 6))
    assert isinstance(coupling, BatchedLoads) and not isinstance(coupling.single_state(), BatchedLoads)
    assert isinstance(coupling.single_state(), LoadsFunction)
    fun = rhs_function(mer.system, loads=coupling, prescribed=mer.prescribed(), extra_names=coupling.layout.names)
    rng = np.random.default_rng(3)
    q0, u0 = mer.pressed_in_state(np.full(6, 0.02))
    Y = np.repeat(np.concatenate([q0, u0, coupling.initial_state()])[:, None], 5, axis=1)
    Y[mer.system.n_q:mer.system.n_q + mer.system.n_u] += 0.05 * rng.standard_normal((mer.system.n_u, 5))
    Y[-12:] += rng.standard_normal((12, 5))
    batched = fun.columns(0.5, Y)
    single = np.column_stack([fun(0.5, Y[:, k].copy()) for k in range(5)])
    assert np.allclose(batched, single, rtol=1e-12, atol=1e-12)


def test_a_jacobians_columns_in_one_batch_equal_the_column_by_column_ones(mer):
    """mbs.batch.ColumnBatch on MER (floating base, prescribed steering, contacts, drives): every state perturbed
    alone, quaternion and joint angles included, gives the right-hand sides of the column-by-column path."""
    ground = SixWheelGround(soft_soil(SAND, 3.71, mer.wheel), Terrain(FlatSurface(0.0), SAND))
    coupling = RoverCoupling(mer, ground, mer.drive, DriveCommand("speed", (0.3,) * 6))
    fun = rhs_function(mer.system, loads=coupling, prescribed=mer.prescribed(), extra_names=coupling.layout.names)
    assert fun._batch is not None
    q0, u0 = mer.pressed_in_state(np.full(6, 0.02))
    u0 = u0 + 0.05 * np.random.default_rng(4).standard_normal(u0.size)
    y = np.concatenate([q0, u0, coupling.initial_state() + 1e-3])
    Y = y[:, None] + np.diag(1e-6 * (1.0 + np.abs(y)))
    batched = fun.columns(0.5, Y)
    single = np.column_stack([fun(0.5, Y[:, k].copy()) for k in range(Y.shape[1])])
    assert np.allclose(batched, single, rtol=1e-10, atol=1e-12 * np.abs(single).max())


def test_forces_reach_mbs_in_world_axes(mer):
    """terra hands the force over in world axes (``frame="world"``), equal to R times its carrier-frame force
    (the STI convention); a wheel tilted about its axle must see the same world force as an upright one."""
    ground = SixWheelGround(soft_soil(SAND, 3.71, mer.wheel), Terrain(FlatSurface(0.0), SAND))
    centres = np.column_stack([[0.57, 0.57, 0.0, 0.0, -0.6, -0.6], [0.55, -0.55] * 3, np.full(6, 0.12)])
    v, w = np.tile([0.05, 0.0, 0.0], (6, 1)), np.tile([0.0, 0.5, 0.0], (6, 1))
    upright = np.repeat(np.eye(3)[None], 6, axis=0)
    a = 0.7  # a rotation about the axle (y): the wheel's spin angle, which must drop out
    spun = np.repeat(np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])[None], 6, axis=0)
    F0, T0, _, _ = ground.evaluate(0.0, centres, upright, v, w, ground.initial_state())
    F1, T1, _, _ = ground.evaluate(0.0, centres, spun, v, w, ground.initial_state())
    assert np.allclose(F0, F1, atol=1e-9) and np.allclose(T0, T1, atol=1e-9)
    assert np.all(F0[:, 2] > 0.0)                                     # the soil pushes up, in world z
    f_c, m_c, _, _ = ground.contact.evaluate_many(0.0, centres, spun, v, w, ground.initial_state().reshape(6, -1),
                                                  ground.terrain)                 # carrier frame (STI default)
    assert np.allclose(np.einsum("kij,kj->ki", spun, f_c), F1, atol=1e-9)
    assert np.allclose(np.einsum("kij,kj->ki", spun, m_c), T1, atol=1e-9)


def test_extra_state_blocks_are_sliced_by_name():
    layout = ExtraStates.for_contact(())
    assert layout.size == 6 and layout.slice("contact") == slice(6, 6)
    with pytest.raises(KeyError, match="no extra-state block 'soil'"):
        layout.slice("soil")


@pytest.mark.parametrize("command", [DriveCommand("speed", (0.3,) * 6), None])
def test_many_without_outputs_gives_each_states_own_loads(mer, command):
    """RoverCoupling.many(outputs=False) assembles the loads of all states at once: each state's point forces,
    torques, joint torques and extra rates are those that many(outputs=True) builds state by state, bit for bit,
    and equal to a call on that state alone to rounding (the wheels in another batch)."""
    ground = SixWheelGround(TwoStateContact(mer.wheel), Terrain(FlatSurface(0.0), SAND))
    coupling = RoverCoupling(mer, ground, mer.drive, command)
    fun = rhs_function(mer.system, loads=coupling, prescribed=mer.prescribed(), extra_names=coupling.layout.names)
    q0, u0 = mer.pressed_in_state(np.full(6, 0.02))
    rng = np.random.default_rng(5)
    states = []
    for _ in range(3):
        y = np.concatenate([q0, u0 + 0.05 * rng.standard_normal(u0.size), coupling.initial_state()
                            + rng.standard_normal(coupling.layout.size)])
        states.append(fun._kinematics(0.5, y, mer.system._ws_rhs)[0])
    for batched, with_outputs, state in zip(coupling.many(states), coupling.many(states, outputs=True), states):
        for name in ("point_force", "point_torque", "extra_rate"):
            assert np.array_equal(getattr(batched, name), getattr(with_outputs, name))
            assert np.allclose(getattr(batched, name), getattr(coupling(0.5, state), name), rtol=1e-12, atol=1e-9)
        assert batched.joint_torque == with_outputs.joint_torque and batched.outputs is None
        assert (batched.joint_torque is None) == (command is None)


def test_many_reads_a_state_batch_as_it_reads_the_states_one_by_one(mer):
    """mbs hands many() an mbs.coupling.StateBatch (the states and their stacked arrays; the Jacobian's columns,
    the output samples): its loads are bit for bit those of the same states as a plain list. The batch's arrays
    are made to disagree with its states in a copy, and then the loads must follow the arrays (they are read)."""
    ground = SixWheelGround(TwoStateContact(mer.wheel), Terrain(FlatSurface(0.0), SAND))
    coupling = RoverCoupling(mer, ground, mer.drive, DriveCommand("speed", (0.3,) * 6))
    fun = rhs_function(mer.system, loads=coupling, prescribed=mer.prescribed(), extra_names=coupling.layout.names)
    q0, u0 = mer.pressed_in_state(np.full(6, 0.02))
    rng = np.random.default_rng(6)
    Y = np.repeat(np.concatenate([q0, u0, coupling.initial_state()])[:, None], 4, axis=1)
    Y[mer.system.n_q:] += 0.05 * rng.standard_normal((Y.shape[0] - mer.system.n_q, 4))
    motion = fun.motion(0.5)
    batch = fun._batch.kinematics(0.5, Y, motion).state_batch([0.5] * 4, *motion[:2])
    assert isinstance(batch, StateBatch) and len(batch) == 4
    for outputs in (False, True):
        for a, b in zip(coupling.many(batch, outputs=outputs), coupling.many(list(batch), outputs=outputs)):
            for name in ("point_force", "point_torque", "extra_rate"):
                assert np.array_equal(getattr(a, name), getattr(b, name))
            assert a.joint_torque == b.joint_torque and a.outputs == b.outputs
    shifted = StateBatch(batch.states, batch.points, batch.u, batch.z + 1.0)   # arrays unlike the states
    rates = [L.extra_rate for L in coupling.many(shifted)]
    assert not np.allclose(rates, [L.extra_rate for L in coupling.many(batch)])


def test_the_coupling_reads_the_configuration_only_through_the_wheel_points(mer):
    """RoverCoupling.reads_coordinates is False (mbs leaves the spin angles' Jacobian columns out): its loads, single
    and batched, are the same to the bit whatever state.q holds, the points' kinematics being the same. A coupling
    that read q (a grouser phase from the spin angle, say) would fail here."""
    from dataclasses import replace as with_q

    ground = SixWheelGround(soft_soil(SAND, 3.71, mer.wheel), Terrain(FlatSurface(0.0), SAND))
    coupling = RoverCoupling(mer, ground, mer.drive, DriveCommand("speed", (0.3,) * 6))
    assert coupling.reads_coordinates is False
    fun = rhs_function(mer.system, loads=coupling, prescribed=mer.prescribed(), extra_names=coupling.layout.names)
    q0, u0 = mer.pressed_in_state(np.full(6, 0.02))
    state = fun._kinematics(0.7, np.concatenate([q0, u0 + 0.05, coupling.initial_state()]), mer.system._ws_rhs)[0]
    blind = with_q(state, q=np.full_like(state.q, np.nan))
    for a, b in [(coupling(0.7, state), coupling(0.7, blind))] + list(zip(coupling.many([state], outputs=True),
                                                                         coupling.many([blind], outputs=True))):
        assert np.array_equal(a.point_force, b.point_force) and np.array_equal(a.point_torque, b.point_torque)
        assert a.joint_torque == b.joint_torque and np.array_equal(a.extra_rate, b.extra_rate)
        assert a.outputs == b.outputs
