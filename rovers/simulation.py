"""The coupled rover simulation: a :class:`rovers.scenario.Scenario` integrated with :func:`mbs.simulate`.

Stages: :func:`rovers.scenario_setup.scenario_for` makes the scenario record; :func:`prepare` builds what it
needs (the ground: terra contact model and terrain; the initial pose; the coupling of ground and drives,
:class:`rovers.coupling.RoverCoupling`); :func:`run` integrates it in *chunks* of ``Integration.chunk`` seconds;
:func:`rovers.verdicts.finish` turns the run into a :class:`rovers.result.RoverResult` with its verdict.
Between chunks (never inside a right-hand side) the deformable terrain records the ruts of the six wheels
(multipass), the tilt table is raised, the stop rules (:mod:`rovers.stop_rules`) are checked on the output
samples and progress is printed.

State vector y = [q, u, z], z laid out by :class:`rovers.coupling.ExtraStates` (the six PI integrators, then
the contact model's states of each wheel). The finite-difference columns of the stiff solver's Jacobian and a
chunk's output samples go through the contact model in one batched call
(:meth:`rovers.coupling.RoverCoupling.many`), and each chunk's solver starts from the last Jacobian of the
chunk before (:class:`mbs.simulate.JacobianCache`); ``Integration.batched_loads`` and
``Integration.carry_jacobian`` switch both off (the reference path).

Run statuses (:class:`RunOutput`): ``completed`` (the end was reached), a stop rule's status (``tipped_over``,
``slid``, ``lost_contact``, ``immobile``), ``failed`` (the integrator stopped: divergence, a stalled solver, the
wall-time budget).
"""
from __future__ import annotations

import contextlib
import math
import time
from dataclasses import dataclass, field

import numpy as np
from terra.steady_state import steady_state
from terra.terrain import FlatSurface, Terrain

from mbs.events import tip_over
from mbs.simulate import JacobianCache, simulate
from rovers.coupling import RoverCoupling
from rovers.result import WHEELS
from rovers.rover_models import load_rover
from rovers.scenario_setup import scenario_for
from rovers.statics import static_wheel_loads, statics_model
from rovers.stop_rules import Stop, check, loaded_wheels, slide_back_event, start_heading, trace_of
from rovers.verdicts import finish
from rovers.wheel_ground import (SixWheelGround, deformable_terrain, rheological_soil, rigid_ground, soft_soil,
                                 terrain_extent)

__all__ = ["RunOutput", "PreparedRun", "prepare", "run", "simulate_scenario", "loaded_wheels", "static_sinkages",
           "level_static_loads"]


@dataclass(frozen=True)
class RunOutput:
    """Raw output of :func:`run` (turned into a RoverResult by :func:`rovers.verdicts.finish`).

    Attributes
    ----------
    t : ndarray (n_t,)
        Output times [s], every ``Integration.dt_out`` s; consecutive chunks share their boundary sample once.
    y : ndarray (n_y, n_t)
        States named by ``state_names``: q, u, then the extra states (PI integrators ``x_I_<wheel>``, the contact
        states ``ground<k>_<wheel>``).
    state_names : tuple of str
    outputs : dict of ndarray (n_t,)
        Recorded outputs (energies, per-wheel ``slip_<wheel>``, ``normal_load_<wheel>``, ...).
    status, message : str
        ``completed``, a stop rule's status, or ``failed``; and what happened.
    wall_time : float
        Wall-clock time of the run [s]; ``nfev`` the right-hand side evaluations counted by the solvers (steps).
    gravity : ndarray (n_t, 3)
        Gravity [m/s^2] in force at each output time.
    n_rhs : int
        Every right-hand-side evaluation (steps, finite-difference Jacobian columns, output samples).
    n_jac : int
        Finite-difference Jacobians computed (a Jacobian carried over from the chunk before not counted).

    Examples
    --------
    Two chunks of 0.05 s sampled every 0.01 s give 11 samples with no duplicate at the chunk boundary:

    >>> from dataclasses import replace
    >>> from rovers.config import ScenarioConfig
    >>> cfg = ScenarioConfig(rover="mer", scenario="passive-swing", soil="none", gravity=3.71, duration=0.1)
    >>> scenario = scenario_for(cfg)
    >>> scenario = replace(scenario, integration=replace(scenario.integration, chunk=0.05))
    >>> out = run(prepare(scenario, load_rover("mer", fixed_base=True)))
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
    n_jac: int = 0


@dataclass(frozen=True)
class PreparedRun:
    """A scenario ready to integrate: the record, the rover, its ground, initial state and coupling.

    ``static_loads`` are the wheel loads [N] of the suspension statics at rest on level ground (NaN with the
    chassis held); ``ground`` is None without ground (its terrain records ruts while the run goes on).

    Examples
    --------
    >>> from rovers.config import ScenarioConfig
    >>> cfg = ScenarioConfig(rover="mer", scenario="hard-ground", soil="none", gravity=3.71, duration=2.0)
    >>> rover = load_rover("mer")
    >>> p = prepare(scenario_for(cfg, rover), rover)
    >>> type(p.ground.contact).__name__, round(float(p.static_loads.sum()), 6)
    ('RigidGroundContact', 645.54)
    """

    scenario: object
    rover: object
    ground: SixWheelGround | None
    coupling: RoverCoupling
    q0: np.ndarray
    u0: np.ndarray
    static_loads: np.ndarray


def level_static_loads(rover, g: float) -> np.ndarray:
    """Wheel loads [N] (FL..RR) of the suspension statics in the rest pose on level ground (rovers.statics).

    Examples
    --------
    >>> np.round(level_static_loads(load_rover("mer"), 3.71), 1).tolist()
    [105.4, 105.4, 123.9, 123.9, 93.4, 93.4]
    """
    q_rest, _ = rover.rest_state()
    return static_wheel_loads(statics_model(rover, q_rest, np.zeros(rover.system.n_p)), g)


def static_sinkages(rover, soil, g: float, angle: float) -> np.ndarray:
    """Sinkage [m] of each wheel at rest: terra's steady state at zero slip of the rover's wheel under the
    static loads of the level suspension statics times cos(angle) (``angle`` the slope the rover stands on at
    the start), the start depths of the soft-soil scenarios.

    Examples
    --------
    >>> import terra
    >>> z = static_sinkages(load_rover("mer"), terra.soils.get("dry_sand"), 3.71, 0.0)
    >>> bool(np.all((0.015 < z) & (z < 0.025))), bool(z[2] > z[0] > z[4])   # the middle wheels carry most
    (True, True)
    """
    loads = level_static_loads(rover, g) * math.cos(angle)
    state = steady_state(rover.wheel, soil, loads, np.zeros(6))
    return np.asarray(state.sinkage, dtype=float)


def _wheel_centres(rover) -> np.ndarray:
    q, u = rover.rest_state()
    qp = np.zeros(rover.system.n_p)
    return rover.system.point_state(q, u, qp, qp).position[rover.wheel_point]


def _ground(scenario, rover, g: float):
    """(SixWheelGround or None, start sinkages (6,) or None) of the scenario's ground."""
    ground = scenario.ground
    if ground.kind == "none":
        return None, None
    if ground.kind == "rigid":
        return SixWheelGround(rigid_ground(rover.radius, rover.width, ground.friction, ground.law),
                              Terrain(FlatSurface(0.0), None)), None
    soil = ground.soil.soil
    make = rheological_soil if ground.kind == "rheological soil" else soft_soil
    x_range, y_range = terrain_extent(_wheel_centres(rover), rover.radius, rover.width, ground.travel)
    surface = FlatSurface(0.0) if ground.surface is None else ground.surface
    depths = static_sinkages(rover, soil, g, scenario.gravity.angle(0.0))
    return SixWheelGround(make(soil, g, rover.wheel), deformable_terrain(surface, soil, x_range, y_range),
                          presink=depths), depths


def _deflected(rover, angle: float):
    """The rest pose with every suspension joint deflected by ``angle``, alternating the sense."""
    q0, u0 = rover.rest_state()
    for k, name in enumerate(rover.system.q_names):
        if name[2:] not in rover.spin_joint:
            q0[k] = angle if k % 2 == 0 else -angle
    return q0, u0


def prepare(scenario, rover) -> PreparedRun:
    """Build what ``scenario`` needs for ``rover`` (a :class:`rovers.rover_models.RoverModel`): the ground, the
    initial pose, the coupling. Nothing is integrated.

    Examples
    --------
    MER on dry sand starts with each wheel pressed in to its static sinkage (about 2 cm under the Mars loads):

    >>> from rovers.config import ScenarioConfig
    >>> rover = load_rover("mer")
    >>> p = prepare(scenario_for(ScenarioConfig(rover="mer", scenario="flat", soil="dry_sand", gravity=3.71,
    ...                                         duration=2.0), rover), rover)
    >>> qp = np.zeros(p.rover.system.n_p)
    >>> z = p.rover.system.point_state(p.q0, p.u0, qp, qp).position[p.rover.wheel_point][:, 2]
    >>> bool(np.all((0.01 < p.rover.radius - z) & (p.rover.radius - z < 0.03))), p.coupling.layout.size
    (True, 18)
    """
    g_vector = scenario.gravity(0.0)
    rover = rover.with_gravity(g_vector)
    g = float(np.linalg.norm(g_vector))
    ground, depths = _ground(scenario, rover, g)
    if scenario.start == "pressed in":
        q0, u0 = rover.pressed_in_state(depths)
    elif scenario.start == "deflected":
        q0, u0 = _deflected(rover, scenario.swing_angle)
    else:
        q0, u0 = rover.rest_state()
    coupling = RoverCoupling(rover, ground, scenario.drive, scenario.command, scenario.ramp, scenario.max_wall_time)
    static = np.full(6, np.nan) if rover.fixed_base else level_static_loads(rover, g)
    return PreparedRun(scenario, rover, ground, coupling, q0, u0, static)


class _Samples:
    """The output samples of the chunks so far (what the stop rules read, and the run's output), kept as whole
    arrays extended at every chunk (the stop rules read them after every chunk)."""

    def __init__(self, n_y: int):
        self.t, self.y, self.gravity = np.zeros(0), np.zeros((n_y, 0)), np.zeros((0, 3))
        self.outputs = {}

    def add(self, res, g):
        first = 0 if not self.t.size else 1  # chunks share their boundary sample
        n = res.t.size - first
        if n <= 0:
            return
        before = self.t.size
        self.t = np.concatenate((self.t, res.t[first:]))
        self.y = np.concatenate((self.y, res.y[:, first:]), axis=1)
        self.gravity = np.concatenate((self.gravity, np.repeat(np.asarray(g, dtype=float)[None], n, axis=0)))
        # a key missing from a chunk (e.g. a chunk that failed before any output) is NaN there
        for k in set(self.outputs) | set(res.outputs):
            old = self.outputs.get(k, None)
            new = np.asarray(res.outputs[k])[first:] if k in res.outputs else np.full(n, np.nan)
            self.outputs[k] = new.copy() if old is None and not before else np.concatenate(
                (np.full(before, np.nan) if old is None else old, new))

    def arrays(self):
        return self.t, self.y, dict(self.outputs), self.gravity


def run(prepared: PreparedRun, progress=None) -> RunOutput:
    """Integrate ``prepared`` chunk by chunk; stops early on a stop rule, keeps what it computed.

    ``progress``: a file (e.g. sys.stderr) for a line of progress every few seconds of wall time.

    Examples
    --------
    The passive swing (chassis fixed, no ground): 0.2 s in one chunk, sampled every 0.01 s; the total
    mechanical energy is conserved to the integrator's tolerance:

    >>> from rovers.config import ScenarioConfig
    >>> cfg = ScenarioConfig(rover="mer", scenario="passive-swing", soil="none", gravity=3.71, duration=0.2)
    >>> rover = load_rover("mer", fixed_base=True)
    >>> raw = run(prepare(scenario_for(cfg, rover), rover))
    >>> raw.status, raw.message, raw.t.size, float(raw.t[-1]), raw.nfev > 0
    ('completed', 'reached the end of the run', 21, 0.2, True)
    >>> E = raw.outputs["kinetic_energy"] + raw.outputs["potential_energy"]
    >>> bool(np.ptp(E) < 1e-6 * raw.outputs["kinetic_energy"].max())
    True
    """
    scenario, rover, coupling = prepared.scenario, prepared.rover, prepared.coupling
    options = scenario.integration
    loads = coupling if options.batched_loads else coupling.single_state()
    # the stiff solver of each chunk starts from the last Jacobian of the one before (mbs.simulate.JacobianCache)
    jacobian = JacobianCache() if options.carry_jacobian else None
    names = coupling.layout.names
    sys0 = rover.system
    rules = scenario.stops
    tip = [tip_over(sys0, rules.max_tilt)] if rules.max_tilt is not None and sys0.floating else []
    q_start = np.asarray(prepared.q0, dtype=float)
    best = 0.0  # the most forward point reached along the start heading [m] (the sliding-back rule)
    q, u, z = np.asarray(prepared.q0, dtype=float), np.asarray(prepared.u0, dtype=float), coupling.initial_state()
    prescribed = rover.prescribed()
    samples = _Samples(len(sys0.state_names) + len(names))
    status, message, nfev, n_rhs, n_jac = "completed", "reached the end of the run", 0, 0, 0
    settled = None  # (method, step size [s]) the last chunk's solver had settled on: the next one starts there
    start = last_report = time.perf_counter()
    t = 0.0
    while t < scenario.duration - 1e-12:
        t1 = min(t + options.chunk, scenario.duration)
        g = np.asarray(scenario.gravity(t), dtype=float)
        system = sys0.with_gravity(g) if not np.array_equal(g, sys0.gravity) else sys0
        tries = ((options.method, options.rtol, options.atol),) + options.fallback
        if t < options.landing:  # the touch-down from zero sinkage: BDF's first steps stall there, LSODA does not
            t1 = min(t1, options.landing)
            tries = options.fallback + tries
        events = tip + ([slide_back_event(q_start, best, rules.slide_back)] if rules.slide_back is not None and
                        sys0.floating else [])
        # a chunk whose steps shrink below min_mean_step on average has stalled: it fails (and is retried)
        max_steps = max(1000, int(math.ceil((t1 - t) / options.min_mean_step)))
        for method, rtol, atol in tries:
            state_atol = options.state_atol(atol, system.n_q, system.n_u, len(names))
            t_eval = np.linspace(t, t1, max(2, int(round((t1 - t) / options.dt_out)) + 1))
            first_step = _first_step(settled, method, t1 - t, options)
            # the terrain's cells stay as they are until the commit after the chunk (its readings skip untouched cells)
            with contextlib.nullcontext() if prepared.ground is None else prepared.ground.frozen():
                res = simulate(system, (t, t1), q, u, loads=loads, z0=z, extra_names=names, prescribed=prescribed,
                               events=events, method=method, rtol=rtol, atol=state_atol, max_step=options.max_step,
                               t_eval=t_eval, jacobian_cache=jacobian, max_steps=max_steps, first_step=first_step,
                               newton_tol=options.newton_tol)
            settled = None if res.step_size is None or res.status < 0 else (method, res.step_size)
            nfev += res.nfev
            n_rhs += res.n_rhs
            n_jac += res.njev
            if res.status >= 0:
                break  # else: retry the chunk with the next (more robust) integrator
        samples.add(res, g)
        if res.status < 0:
            status, message = "failed", res.message
            break
        if res.status == 1:  # a terminal event: the tilt (mbs.events.tip_over) or sliding back
            status, message = _event_stop(res, rules)
            break
        n_q, n_u = system.n_q, system.n_u
        q, u, z = res.y[:n_q, -1].copy(), res.y[n_q:n_q + n_u, -1], res.y[n_q + n_u:, -1]
        if system.floating:  # renormalise the attitude quaternion between chunks (mbs checks |e| = 1)
            q[3:7] /= np.linalg.norm(q[3:7])
        t = float(res.t[-1])
        if sys0.floating:
            best = max(best, float(np.max((res.y[:2].T - q_start[:2]) @ start_heading(q_start))))
        stop = _check_stops(prepared, samples, t >= scenario.duration - 1e-12) if system.floating else None
        if stop is not None:
            status, message = stop.status, stop.message
            break
        if prepared.ground is not None:
            prepared.ground.commit(res, rover)  # multipass: record the ruts between chunks
        now = time.perf_counter()
        if progress is not None and now - last_report > 2.0:
            print(f"  t = {t:7.2f} / {scenario.duration:g} s simulated, {now - start:6.1f} s wall", file=progress,
                  flush=True)
            last_report = now
    wall = time.perf_counter() - start
    t_all, y_all, out_all, g_all = samples.arrays()
    # the solvers' Jacobian calls, less the chunk starts that took the carried one
    n_jac -= 0 if jacobian is None else jacobian.reused
    return RunOutput(t_all, y_all, sys0.state_names + names, out_all, status, message, wall, nfev, g_all, n_rhs,
                     n_jac)


def _first_step(settled, method: str, span: float, options) -> float | None:
    """The first step [s] of a chunk ``span`` s long integrated with ``method``: the step size the chunk before
    settled on (``settled``: (method, step) or None) when it ran the same method and ``options.carry_step``, within
    ``span`` and ``options.max_step``; else None (the solver picks its own, scipy's ``select_initial_step``)."""
    if not options.carry_step or settled is None or settled[0] != method:
        return None
    return min(settled[1], span, options.max_step)


def _event_stop(res, rules) -> tuple:
    """(status, message) of the terminal event that ended the chunk ``res``."""
    name, times = next((name, ts) for name, ts in res.t_events.items() if len(ts))
    t_stop = float(times[-1])
    if name == "tip_over":
        return "tipped_over", (f"chassis tilt beyond {math.degrees(rules.max_tilt):.1f} deg from the terrain normal "
                               f"at t = {t_stop:.3f} s")
    return "slid", (f"slid back {rules.slide_back:.3f} m from the most forward point it reached (the start heading; "
                    f"downhill on a slope), t = {t_stop:.3f} s")


def _check_stops(prepared: PreparedRun, samples: _Samples, final: bool) -> Stop | None:
    t, y, out, g = samples.arrays()
    if t.size < 2 or "yaw" not in out:
        return None
    return check(prepared.scenario.stops, trace_of(prepared.rover, prepared.scenario, t, y, out, g), final)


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
    rover = load_rover(config.rover, (0.0, 0.0, -config.gravity), fixed_base=config.scenario == "passive-swing")
    prepared = prepare(scenario_for(config, rover), rover)
    raw = run(prepared, progress=progress)
    return finish(config, prepared, raw)
