"""The coupled rover simulation: the mbs equations of motion, six wheel–ground contacts, drives, events.

Stages: a scenario is set up (:mod:`rovers.scenario_setup`: terrain, gravity, initial pose, drive command) into
a :class:`RunSpec`; :func:`run` integrates it with :func:`mbs.simulate` in *chunks* of ``RunSpec.chunk``
seconds. Between chunks (never inside a right-hand side) the deformable terrain records the ruts of the six
wheels (multipass), the tilt table is raised, the stop conditions are checked and progress is printed.

State vector y = [q, u, x_I (6 PI integrators), ground states (6 x n_g)]. In each right-hand side call:

1. mbs gives the wheel-centre kinematics (position, velocity, rotation, angular velocity, world axes);
2. the wheel–ground model (:mod:`rovers.wheel_ground`, wrapping terra's STI-style interface) gives each
   wheel's force and torque at its centre and its state derivatives;
3. the drive (:mod:`rovers.drive`) gives the motor torque on each spin joint from the PI speed loop;
4. mbs adds J^T F for the contact loads and B^T tau for the motor torques and solves M u' = f.

The finite-difference columns of the stiff solver's Jacobian (n + 1 states each) and a chunk's output samples
go through the contact model in one batched call (``loads.many``: 6 m wheels at once; the wheels do not
interact), and each chunk's solver starts from the last Jacobian of the chunk before
(:class:`mbs.simulate.JacobianCache`); ``RunSpec.batched_loads`` and ``RunSpec.carry_jacobian`` switch both off
(the reference path).

Stop conditions (status of :class:`rovers.result.RoverResult`):
``tipped_over`` — the chassis tilts more than ``RunSpec.max_tilt`` from the table normal, or an uphill wheel
carries less than 1 % of the mean wheel load (the six-wheel stance is lost); ``immobile`` — over the last
``immobile_window`` seconds of driving the chassis advanced (along its heading; sliding back counts as negative)
less than ``immobile_fraction`` of the commanded travel; ``slid`` — (tilt table) every loaded wheel slides downhill
faster than 2 cm/s on average over 0.5 s; ``left_terrain`` — the chassis leaves the terrain grid; ``failed`` — the
integrator stopped.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from rovers.drive import DriveCommand, DriveParameters, command_torques
from rovers.result import WHEELS

__all__ = ["RunSpec", "RunOutput", "run", "simulate_scenario", "loaded_wheels"]

#: per-wheel outputs recorded from the right-hand side (names in Loads.outputs: f"{key}_{wheel}")
WHEEL_OUTPUTS = ("slip", "sinkage", "normal_load", "drawbar_pull", "torque")
SLIDE_WINDOW = 0.5  # s over which the tilt table's slide check averages the downhill speed
SLIDE_SPEED = 0.02  # m/s: every loaded wheel sliding downhill faster than this (mean over SLIDE_WINDOW): slid
LIFT_FRACTION = 0.01  # a wheel carrying less than this fraction of the mean wheel load has lifted off


def loaded_wheels(loads) -> np.ndarray:
    """Which wheels carry load: at least :data:`LIFT_FRACTION` of the mean wheel load (bool array like ``loads``).

    Examples
    --------
    >>> loaded_wheels([100.0, 100.0, 0.5, 100.0, 100.0, 100.0]).tolist()
    [True, True, False, True, True, True]
    """
    loads = np.asarray(loads, dtype=float)
    return loads >= LIFT_FRACTION * max(loads.sum(), 1e-9) / loads.size


@dataclass
class RunSpec:
    """Everything :func:`run` needs (built by :mod:`rovers.scenario_setup`).

    Attributes
    ----------
    rover : rovers.rover_models.RoverModel
    q0, u0 : ndarray
        Initial coordinates and speeds.
    duration : float
        Simulated time [s].
    ground : rovers.wheel_ground.SixWheelGround or None
        The six wheel–ground contacts (None: no ground, e.g. passive swing).
    command : DriveCommand or None
        None: no motor torque (free wheels).
    drive : DriveParameters
    gravity : callable ``t -> (3,)`` [m/s^2]
        Gravity in the world (= terrain/table) frame; evaluated at the start of each chunk.
    chunk : float
        Chunk length [s]; output sampling ``dt_out`` [s].
    method, rtol, atol, max_step : integrator options for :func:`mbs.simulate`.
    fallback : tuple of (method, rtol, atol)
        Integrators to retry a chunk with when ``method`` fails in it (default LSODA at rtol 1e-4).
    landing : float
        The first ``landing`` seconds (touch-down from zero sinkage) are integrated with ``fallback`` first
        (the ground scenarios use 0.3 s: BDF's first steps from zero sinkage leave the rover hanging, with
        about zero wheel load, for most of the first chunk).
    max_wall_time : float or None
        Wall-clock budget [s] of the whole run; beyond it the run stops with status ``failed`` (a stalled
        integrator) and keeps what it computed.
    max_tilt : float
        Tilt [rad] of the chassis z axis from the world z beyond which the rover counts as tipped over.
    uphill : ndarray (2,) or None
        Unit uphill direction in the table plane (tilt scenario, slide detection).
    uphill_wheels : tuple of int or None
        Wheels on the uphill side (tilt scenario): tip-over when one carries < 1 % of the mean wheel load, or with
        ``tip_when_all`` when all of them do.
    tip_when_all : bool
        Tip-over only once every uphill wheel has lifted (a longitudinal tilt, where a bogie's uphill wheel lifts
        and the bogie stands on its other wheel long before the rover tips), not at the first one.
    ramp : callable ``t -> float``
        Factor on the drive command (0 while the rover settles, then up to 1).
    immobile_window, immobile_fraction : float
        Immobility check (see module docstring); window 0 disables it.
    immobile_after : float
        Start of the driving phase [s]: the check looks only at windows that begin after it (not at the rover
        held while it settles).
    track_slide : bool
        Stop with ``slid`` when every loaded wheel slides downhill (tilt table), checked after ``slide_after`` s (the
        uphill-wheel lift-off too).
    carry_jacobian : bool
        Start each chunk's stiff solver from the last Jacobian of the chunk before (:class:`mbs.simulate.
        JacobianCache`); False: a fresh finite-difference Jacobian at every chunk start (the reference).
    batched_loads : bool
        Evaluate the contacts of a Jacobian's finite-difference columns, and of a chunk's output samples, in one
        call of 6 m wheels (``loads.many``); False: one call per state (the reference). Both give the same loads.

    Examples
    --------
    :func:`rovers.scenario_setup.setup` builds a RunSpec for every scenario; one can also be built by hand. The
    MER suspension with its chassis held, no ground and no drive: without gravity it stays at rest exactly, under
    Mars gravity the rocker released from 0.1 rad swings back:

    >>> from rovers.rover_models import load_rover
    >>> rover = load_rover("mer", (0.0, 0.0, -3.71), fixed_base=True)
    >>> q0, u0 = rover.rest_state()
    >>> spec = RunSpec(rover=rover, q0=q0, u0=u0, duration=0.1, gravity=lambda t: np.zeros(3))
    >>> spec.ground is None, spec.command is None, spec.method, spec.chunk, round(math.degrees(spec.max_tilt), 9)
    (True, True, 'DOP853', 0.25, 60.0)
    >>> out = run(spec)
    >>> out.status, float(np.abs(out.y - out.y[:, :1]).max())
    ('completed', 0.0)
    >>> q0[rover.system.q_names.index("q_rocker_left")] = 0.1
    >>> out = run(RunSpec(rover=rover, q0=q0, u0=u0, duration=0.1, gravity=lambda t: np.array([0.0, 0.0, -3.71])))
    >>> bool(out.y[0, -1] < 0.099)
    True
    """

    rover: object
    q0: np.ndarray
    u0: np.ndarray
    duration: float
    ground: object = None
    command: DriveCommand | None = None
    drive: DriveParameters | None = None
    gravity: object = None
    chunk: float = 0.25
    dt_out: float = 0.05
    method: str = "DOP853"
    rtol: float = 1e-6
    atol: float = 1e-8
    max_step: float = np.inf
    fallback: tuple = (("LSODA", 1e-4, 1e-6),)
    landing: float = 0.0
    max_wall_time: float | None = None
    max_tilt: float = math.radians(60.0)
    uphill: np.ndarray | None = None
    uphill_wheels: tuple | None = None
    tip_when_all: bool = False
    ramp: object = None
    immobile_window: float = 0.0
    immobile_fraction: float = 0.1
    immobile_after: float = 0.0
    track_slide: bool = False
    slide_after: float = 0.0
    on_chunk: object = None
    carry_jacobian: bool = True
    batched_loads: bool = True


@dataclass
class RunOutput:
    """Raw output of :func:`run` (turned into a RoverResult by the scenario).

    Attributes
    ----------
    t : ndarray (n_t,)
        Output times [s], every ``RunSpec.dt_out`` s; consecutive chunks share their boundary sample once.
    y : ndarray (n_y, n_t)
        States named by ``state_names``: q, u, the six PI integrators ``x_I_<wheel>``, the ground states.
    outputs : dict of ndarray (n_t,)
        Recorded outputs (energies, per-wheel ``slip_<wheel>``, ``normal_load_<wheel>``, ...).
    status, message : str
        ``completed`` or the stop condition (module docstring) and what happened.
    wall_time : float
        Wall-clock time of the run [s]; ``nfev`` the right-hand side evaluations counted by the solvers (steps).
    n_rhs : int
        Every right-hand-side evaluation (steps, finite-difference Jacobian columns, output samples).
    gravity : ndarray (n_t, 3)
        Gravity [m/s^2] in force at each output time.

    Examples
    --------
    Two chunks of 0.05 s sampled every 0.01 s give 11 samples with no duplicate at the chunk boundary:

    >>> from rovers.rover_models import load_rover
    >>> rover = load_rover("mer", (0.0, 0.0, -3.71), fixed_base=True)
    >>> q0, u0 = rover.rest_state()
    >>> q0[0] = 0.1  # q_rocker_left
    >>> spec = RunSpec(rover=rover, q0=q0, u0=u0, duration=0.1, gravity=lambda t: np.array([0.0, 0.0, -3.71]),
    ...                chunk=0.05, dt_out=0.01)
    >>> out = run(spec)
    >>> out.status, out.t.size, bool(np.allclose(np.diff(out.t), 0.01))
    ('completed', 11, True)
    >>> out.y.shape == (len(out.state_names), 11), out.state_names[0], out.state_names[-1], out.gravity.shape
    (True, 'q_rocker_left', 'x_I_RR', (11, 3))

    Released from rest, the kinetic energy first grows as t^2, while the total energy stays constant:

    >>> T, V = out.outputs["kinetic_energy"], out.outputs["potential_energy"]
    >>> round(float(T[2] / T[1]), 2), bool(np.ptp(T + V) < 1e-6 * T.max())
    (4.0, True)
    """

    t: np.ndarray
    y: np.ndarray
    state_names: tuple
    outputs: dict
    status: str
    message: str
    wall_time: float
    nfev: int
    gravity: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    n_rhs: int = 0


def _loads_function(spec: RunSpec):
    """The ``loads(t, state) -> mbs.Loads`` callback coupling ground and drives.

    It carries the batched form ``loads.many(states, outputs=False) -> list of Loads`` that :mod:`mbs.simulate`
    uses for the finite-difference columns of a Jacobian and for the output samples: the six wheels of all m
    states go through the contact model in one call of 6 m wheels (each wheel's contact depends only on its own
    kinematics and soil state, so the forces are those of m single calls); the outputs, which no Jacobian reads,
    only when asked for.
    """
    from mbs.simulate import Loads

    rover, ground, command, drive, ramp = spec.rover, spec.ground, spec.command, spec.drive, spec.ramp
    n_pts = rover.system.n_points
    wp, su, joints = rover.wheel_point, rover.spin_u, rover.spin_joint
    n_g = 0 if ground is None else ground.n_states
    commanded = None if command is None else np.asarray(command.values, dtype=float)
    deadline = [None if spec.max_wall_time is None else time.perf_counter() + spec.max_wall_time]
    keys = ("slip", "sinkage", "normal_load", "drawbar_pull")
    names = [f"{key}_{w}" for key in keys for w in WHEELS]
    torque_names = [f"torque_{w}" for w in WHEELS]

    def check(t, positions):
        if deadline[0] is not None and time.perf_counter() > deadline[0]:
            raise FloatingPointError(f"wall-time budget of {spec.max_wall_time:g} s exceeded at t = {t:.6g} s "
                                     "(the integrator stalled)")
        if not np.all(np.isfinite(positions)):
            raise FloatingPointError(f"non-finite wheel position at t = {t:.6g} s")

    def assemble(t, state, contact, with_outputs):
        """Loads of one state from its six wheels' contact (F, T, zdot, out) or None (no ground)."""
        u, z = state.u, state.z
        omega = u[su]
        force = torque_pt = None
        if contact is not None:
            F, T, zdot, out = contact
            force = np.zeros((n_pts, 3))
            torque_pt = np.zeros((n_pts, 3))
            force[wp], torque_pt[wp] = F, T
            v_fwd = out["forward_speed"]
        else:
            zdot = np.zeros(0)
            v_fwd = np.zeros(6)
        if command is not None:
            values = commanded if ramp is None else ramp(t) * commanded
            T_m, x_dot = command_torques(drive, command.mode, values, omega, z[:6], v_fwd, rover.radius)
            joint_torque = dict(zip(joints, T_m.tolist()))
        else:
            T_m, x_dot, joint_torque = np.zeros(6), np.zeros(6), None
        outputs = None
        if with_outputs:
            outputs = dict(zip(torque_names, T_m.tolist()))
            if contact is not None:
                outputs.update(zip(names, np.concatenate([out[key] for key in keys]).tolist()))
        return Loads(point_force=force, point_torque=torque_pt, joint_torque=joint_torque,
                     extra_rate=np.concatenate((x_dot, zdot)), outputs=outputs)

    def loads(t, state):
        contact = None
        if ground is not None:
            p = state.points
            check(t, p.position[wp])
            contact = ground.evaluate(t, p.position[wp], p.velocity[wp], p.rotation[wp], p.angular_velocity[wp],
                                      state.u[su], state.z[6:6 + 6 * n_g])
        elif deadline[0] is not None:
            check(t, np.zeros(0))
        return assemble(t, state, contact, True)

    def many(states, outputs=False):
        if ground is None:
            return [loads(state.t, state) for state in states]
        t = states[0].t
        P, V, C, W = (np.concatenate([getattr(st.points, name)[wp] for st in states])
                      for name in ("position", "velocity", "rotation", "angular_velocity"))
        check(t, P)
        F, T, zdot, out = ground.evaluate(t, P, V, C, W, None,
                                          np.concatenate([st.z[6:6 + 6 * n_g] for st in states]))
        n_z = 6 * n_g
        return [assemble(st.t, st, (F[6 * k:6 * k + 6], T[6 * k:6 * k + 6], zdot[n_z * k:n_z * (k + 1)],
                                    {key: value[6 * k:6 * k + 6] for key, value in out.items()}), outputs)
                for k, st in enumerate(states)]

    loads.deadline = deadline
    if spec.batched_loads:
        loads.many = many
    return loads


def _extra(spec: RunSpec):
    names = tuple(f"x_I_{w}" for w in WHEELS)
    z0 = [np.zeros(6)]
    if spec.ground is not None:
        names += spec.ground.state_names
        z0.append(spec.ground.initial_state())
    return names, np.concatenate(z0)


def _wheels_xy(spec: RunSpec, system, q, u):
    """Horizontal wheel-centre positions (6, 2) for the slide check (tilt table only; else None)."""
    if not spec.track_slide:
        return None
    qp = np.zeros(system.n_p)
    return system.point_state(q, u, qp, qp).position[spec.rover.wheel_point][:, :2].copy()


def _check_stop(spec: RunSpec, res, history):
    """(status, message) when a stop condition holds at the end of a chunk, else None."""
    from mbs.quaternion import rotation_matrix

    sys = spec.rover.system
    y = res.y[:, -1]
    t = float(res.t[-1])
    if sys.floating:
        R = rotation_matrix(y[3:7])
        tilt = math.acos(max(-1.0, min(1.0, R[2, 2])))
        if tilt > spec.max_tilt:
            return "tipped_over", f"chassis tilt {math.degrees(tilt):.1f} deg at t = {t:.3f} s"
        has_loads = "normal_load_FL" in res.outputs
        loads = np.array([res.outputs[f"normal_load_{w}"][-1] for w in WHEELS]) if has_loads else np.ones(6)
        loaded = loaded_wheels(loads)
        if spec.uphill_wheels is not None and has_loads and t > spec.slide_after:
            # the stance is lost when an uphill wheel lifts (a rocker-bogie without joint stops then folds); not
            # during the touch-down (slide_after), when a lightly loaded uphill wheel may bounce off briefly
            lifted = ~loaded[list(spec.uphill_wheels)]
            if lifted.all() or (lifted.any() and not spec.tip_when_all):
                which = "every uphill wheel" if lifted.all() else "an uphill wheel"
                return "tipped_over", f"{which} lifted off at t = {t:.3f} s"
        if spec.track_slide and spec.uphill is not None and t > spec.slide_after + SLIDE_WINDOW:
            # the rover slides when every loaded wheel slides downhill: mean speed over the last SLIDE_WINDOW s
            # (not the instantaneous speed: braked wheels stick and slip in turn; and not the chassis alone: a
            # suspension folding over its braked rear wheels moves the chassis, but the rover has not slid)
            t_hist = np.array([h[0] for h in history])
            k = int(np.searchsorted(t_hist, t - SLIDE_WINDOW - 1e-9))
            dt = max(t - t_hist[k], 1e-9)
            v_down = -((history[-1][2] - history[k][2]) @ spec.uphill) / dt
            slowest = float(v_down[loaded].min()) if loaded.any() else float(v_down.min())
            if slowest > SLIDE_SPEED:
                return "slid", (f"all loaded wheels slide downhill, the slowest at {slowest:.3f} m/s (mean over "
                                f"{dt:.2f} s), t = {t:.3f} s")
        if spec.immobile_window > 0.0 and spec.command is not None and \
                t >= spec.immobile_after + spec.immobile_window:
            t_hist = np.array([h[0] for h in history])
            k = np.searchsorted(t_hist, t - spec.immobile_window)
            # progress along the chassis heading (a rover sliding back downhill does not advance)
            heading = R[:2, 0] / max(float(np.hypot(*R[:2, 0])), 1e-12)
            advance = float((y[:2] - history[k][1]) @ heading)
            commanded = float(np.mean(spec.command.values)) * spec.rover.radius * spec.immobile_window
            if commanded > 0 and advance < spec.immobile_fraction * commanded:
                verb = f"advanced {advance:.4f} m" if advance >= 0 else f"slid back {-advance:.4f} m"
                return "immobile", (f"{verb} in the last {spec.immobile_window:g} s "
                                    f"(commanded {commanded:.4f} m) at t = {t:.3f} s")
    return None


def run(spec: RunSpec, progress=None) -> RunOutput:
    """Integrate ``spec`` chunk by chunk; stops early on a stop condition, keeps what it computed.

    ``progress``: a file (e.g. sys.stderr) for a line of progress every few seconds of wall time.

    Examples
    --------
    The passive swing of :mod:`rovers.scenario_setup` (chassis fixed, no ground): 0.2 s in one chunk, sampled
    every 0.01 s; the total mechanical energy is conserved to the integrator's tolerance:

    >>> from rovers.config import ScenarioConfig
    >>> from rovers.scenario_setup import setup
    >>> spec, _ = setup(ScenarioConfig(rover="mer", scenario="passive-swing", soil="none", gravity=3.71,
    ...                                duration=0.2))
    >>> raw = run(spec)
    >>> raw.status, raw.message, raw.t.size, float(raw.t[-1]), raw.nfev > 0
    ('completed', 'reached the end of the run', 21, 0.2, True)
    >>> E = raw.outputs["kinetic_energy"] + raw.outputs["potential_energy"]
    >>> bool(np.ptp(E) < 1e-6 * raw.outputs["kinetic_energy"].max())
    True
    """
    from mbs.simulate import JacobianCache, simulate

    loads = _loads_function(spec)
    # the stiff solver of each chunk starts from the last Jacobian of the one before (mbs.simulate.JacobianCache)
    jacobian = JacobianCache() if spec.carry_jacobian else None
    names, z = _extra(spec)
    sys0 = spec.rover.system
    q, u = np.asarray(spec.q0, dtype=float), np.asarray(spec.u0, dtype=float)
    prescribed = spec.rover.prescribed()
    ts, ys, chunk_out, grav = [], [], [], []
    history = [(0.0, q[:2].copy(), _wheels_xy(spec, sys0, q, u))]
    status, message, nfev, n_rhs = "completed", "reached the end of the run", 0, 0
    start = last_report = time.perf_counter()
    t = 0.0
    while t < spec.duration - 1e-12:
        t1 = min(t + spec.chunk, spec.duration)
        g = np.asarray(spec.gravity(t), dtype=float)
        system = sys0.with_gravity(g) if not np.array_equal(g, sys0.gravity) else sys0
        res = None
        tries = ((spec.method, spec.rtol, spec.atol),) + spec.fallback
        if t < spec.landing:  # the touch-down from zero sinkage: BDF's first steps stall there, LSODA does not
            t1 = min(t1, spec.landing)
            tries = spec.fallback + tries
        for method, rtol, atol in tries:
            t_eval = np.linspace(t, t1, max(2, int(round((t1 - t) / spec.dt_out)) + 1))
            res = simulate(system, (t, t1), q, u, loads=loads, z0=z, extra_names=names, prescribed=prescribed,
                           method=method, rtol=rtol, atol=atol, max_step=spec.max_step, t_eval=t_eval,
                           jacobian_cache=jacobian)
            nfev += res.nfev
            n_rhs += res.n_rhs
            if res.status >= 0:
                break  # else: retry the chunk with the next (more robust) integrator
        first = 0 if not ts else 1  # chunks share their boundary sample
        if res.t.size > first:
            ts.append(res.t[first:])
            ys.append(res.y[:, first:])
            grav.append(np.repeat(g[None], res.t.size - first, axis=0))
            chunk_out.append(({k: np.asarray(v)[first:] for k, v in res.outputs.items()}, res.t.size - first))
        if res.status < 0:
            status, message = "failed", res.message
            break
        n_q, n_u = system.n_q, system.n_u
        q, u, z = res.y[:n_q, -1].copy(), res.y[n_q:n_q + n_u, -1], res.y[n_q + n_u:, -1]
        if system.floating:  # renormalise the attitude quaternion between chunks (mbs checks |e| = 1)
            q[3:7] /= np.linalg.norm(q[3:7])
        t = float(res.t[-1])
        history.append((t, q[:2].copy(), _wheels_xy(spec, system, q, u)))
        stop = _check_stop(spec, res, history)
        if stop is not None:
            status, message = stop
            break
        if spec.ground is not None:
            spec.ground.commit(res, spec.rover)  # multipass: record the ruts between chunks
        if spec.on_chunk is not None:
            spec.on_chunk(t, q, u)
        now = time.perf_counter()
        if progress is not None and now - last_report > 2.0:
            print(f"  t = {t:7.2f} / {spec.duration:g} s simulated, {now - start:6.1f} s wall", file=progress,
                  flush=True)
            last_report = now
    wall = time.perf_counter() - start
    t_all = np.concatenate(ts) if ts else np.zeros(0)
    y_all = np.concatenate(ys, axis=1) if ys else np.zeros((len(sys0.state_names) + len(names), 0))
    keys = {k for chunk, _ in chunk_out for k in chunk}
    # a key missing from a chunk (e.g. a chunk that failed before any output) is NaN there
    out_all = {k: np.concatenate([chunk.get(k, np.full(n, np.nan)) for chunk, n in chunk_out]) for k in keys}
    g_all = np.concatenate(grav) if grav else np.zeros((0, 3))
    return RunOutput(t_all, y_all, sys0.state_names + names, out_all, status, message, wall, nfev, g_all,
                     n_rhs)


def simulate_scenario(config, progress=None):
    """Run the scenario of ``config`` (:class:`rovers.config.ScenarioConfig`) -> :class:`rovers.result.RoverResult`.

    Examples
    --------
    >>> from rovers.config import ScenarioConfig
    >>> cfg = ScenarioConfig(rover="mer", scenario="passive-swing", soil="none", gravity=3.71, duration=0.2)
    >>> r = simulate_scenario(cfg)
    >>> r.status, r.extra["energy_drift_rel"] < 1e-6
    ('completed', True)
    """
    from rovers.scenario_setup import setup, finish

    spec, context = setup(config)
    raw = run(spec, progress=progress)
    return finish(config, spec, context, raw)
