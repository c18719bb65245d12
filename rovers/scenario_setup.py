r"""The seven mobility scenarios as data for :func:`rovers.simulation.run`, and their results.

World frame = terrain (table) frame: x forward/uphill, y left, z normal to the terrain. A uniform slope of angle
alpha is simulated on a level terrain with gravity turned by alpha (exact for a uniform slope, and the tilt
table then only changes a number between chunks):

.. math:: g_{slope} = g\,(-\sin\alpha, 0, -\cos\alpha), \qquad
          g_{lateral} = g\,(0, -\sin\alpha, -\cos\alpha)

(the rover faces uphill on a slope; on the lateral tilt table its left side is raised). On soft soil the rover
starts with each wheel pressed in to its static sinkage (:meth:`rovers.rover_models.RoverModel.pressed_in_state`),
on rigid ground touching it (a 0.3 s LSODA touch-down).

=============  =====================  ==================================================================
scenario       ground                 what happens
=============  =====================  ==================================================================
flat           soft soil, ruts        settle 1 s with the drives holding, ramp to the speed in 1 s, drive
slope          soft soil, ruts        settle and start on level ground, tilt to the slope in 2 s while driving
driveaway      soft soil, ruts        settles on a steep slope, then the full speed command at once
tilt           rigid, high friction   braked wheels; table raised stepwise every chunk at ``tilt_rate``
hard-ground    rigid, mu-slip curve   settle, ramp, drive
obstacle       soft soil + bump       cosine bump under the left wheels only
passive-swing  none                   chassis fixed, suspension released from a deflected pose
=============  =====================  ==================================================================
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rovers.config import ScenarioConfig
from rovers.result import WHEELS, RoverResult

__all__ = ["setup", "finish", "gravity_vector", "LeftSideBump", "SETTLE_TIME", "RAMP_TIME"]

SETTLE_TIME = 1.0  # s with the drives holding (speed 0) before the ramp
RAMP_TIME = 1.0  # s from 0 to the commanded speed
OBSTACLE_GAP = 0.05  # m from the front wheels' rims to the start of the obstacle scenario's bump
IMMOBILE_WINDOW = 3.0  # s of driving over which an immobile rover is recognised (summary status "immobile")
TILT_IN = 2.0  # s over which the slope scenario's ground tilts from level to the slope (while driving)


def gravity_vector(g: float, angle: float, direction: str = "longitudinal") -> np.ndarray:
    """Gravity [m/s^2] in the terrain frame of a slope ``angle`` [rad] (module docstring).

    Examples
    --------
    >>> gravity_vector(3.71, 0.0).tolist()
    [-0.0, 0.0, -3.71]
    """
    s, c = math.sin(angle), math.cos(angle)
    # slope frame: g = g (-sin alpha, 0, -cos alpha) (longitudinal) or (0, -sin alpha, -cos alpha) (lateral)
    if direction == "lateral":
        return np.array([0.0, -g * s, -g * c])
    return np.array([-g * s, 0.0, -g * c])


@dataclass(frozen=True)
class LeftSideBump:
    r"""A cosine bump under the left wheels only, continuous in height and slope in x and y.

    .. math:: h = \frac{H}{2}\left(1 - \cos\frac{2\pi (x - x_0)}{\lambda_b}\right) w(y),\quad
              w(y) = \tfrac12\left(1 + \tanh\frac{y - y_0}{\ell}\right)

    with the side blend w rising from 0 to 1 around y_0 = 0.25 m over ell = 0.05 m (so only y > 0 wheels climb).

    Examples
    --------
    A 0.1 m bump, 0.4 m long, from x = 1 m: the full height H at its middle on the left (y > y_0), half of it on
    the blend's centre line y = y_0, nothing on the right and nothing before or after it along x:

    >>> bump = LeftSideBump(x_0=1.0, length=0.4, height_m=0.1)
    >>> round(float(bump.height(1.2, 0.6)), 6), float(bump.height(1.2, 0.25)), bool(bump.height(1.2, -0.6) < 1e-12)
    (0.1, 0.05, True)
    >>> np.round(bump.height(np.array([0.9, 1.0, 1.1, 1.2, 1.4, 1.5]), 0.6), 6).tolist()
    [0.0, 0.0, 0.05, 0.1, 0.0, 0.0]

    The gradient (dh/dx, dh/dy) matches central finite differences of the height:

    >>> x, y, e = 1.1, 0.27, 1e-6
    >>> dh_dx, dh_dy = bump.gradient(x, y)
    >>> fd_x = (bump.height(x + e, y) - bump.height(x - e, y)) / (2 * e)
    >>> fd_y = (bump.height(x, y + e) - bump.height(x, y - e)) / (2 * e)
    >>> bool(abs(dh_dx - fd_x) < 1e-7 and abs(dh_dy - fd_y) < 1e-7), bool(dh_dx > 0.5 and dh_dy > 0.4)
    (True, True)
    """

    x_0: float
    length: float
    height_m: float
    y_0: float = 0.25
    blend: float = 0.05

    def _parts(self, x, y):
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        u = (x - self.x_0) / self.length
        on = (u >= 0.0) & (u <= 1.0)
        w = 0.5 * (1.0 + np.tanh((y - self.y_0) / self.blend))
        return u, on, w

    def height(self, x, y):
        u, on, w = self._parts(x, y)
        # cosine bump: h = H/2 (1 - cos(2 pi u)) w(y)
        return np.where(on, 0.5 * self.height_m * (1.0 - np.cos(2.0 * np.pi * u)), 0.0) * w

    def gradient(self, x, y):
        u, on, w = self._parts(x, y)
        bump = np.where(on, 0.5 * self.height_m * (1.0 - np.cos(2.0 * np.pi * u)), 0.0)
        dbump = np.where(on, 0.5 * self.height_m * 2.0 * np.pi / self.length * np.sin(2.0 * np.pi * u), 0.0)
        dw = 0.5 / self.blend / np.cosh((np.asarray(y, dtype=float) - self.y_0) / self.blend) ** 2
        return dbump * w, bump * dw


TILT_DELAY = 1.0  # s the tilt table stays at its start angle (landing, settling)
# m/s: on the tilt table the rover is at rest in the table frame (quasi-static creep < 1 mm/s); it has lost its
# stance once its kinetic energy reaches 1/2 m v^2 at this speed
ONSET_SPEED = 0.005


def _table_angle(cfg, t: float) -> float:
    """Tilt-table angle [rad] at time t: the start angle for TILT_DELAY s, then rising at ``tilt_rate``."""
    return cfg.slope + cfg.tilt_rate * max(0.0, t - TILT_DELAY)


def _ramp(settle: float, ramp: float):
    def factor(t):
        return min(1.0, max(0.0, (t - settle) / ramp))
    return factor


def _ground(cfg: ScenarioConfig, rover, x_range, surface=None):
    import terra
    from terra.terrain import FlatSurface, Terrain

    from rovers import wheel_ground as wg

    surface = FlatSurface(0.0) if surface is None else surface
    if cfg.scenario in ("tilt", "hard-ground"):
        contact = wg.rigid_ground(rover.radius, rover.width, cfg.friction)
        return wg.SixWheelGround(contact, Terrain(surface, None))
    soil = terra.soils.get(cfg.soil)
    contact = (wg.rheological_soil if cfg.rheology else wg.soft_soil)(soil, cfg.gravity)
    terrain = wg.deformable_terrain(surface, soil, x_range, (-1.0, 1.0))
    return wg.SixWheelGround(contact, terrain)


def setup(cfg: ScenarioConfig):
    """(RunSpec, context dict) for the scenario of ``cfg``, ready for :func:`rovers.simulation.run`.

    Nothing is integrated here: the rover model is loaded (cached), the ground, gravity schedule, initial pose,
    drive command and stop conditions are set. ``context`` carries what :func:`finish` needs (``angle`` [rad],
    ``settle``: the time [s] the driving phase starts, ``direction`` for the tilt table).

    Examples
    --------
    The slope scenario settles and starts on level ground; once settled (1 s), ramped up (1 s) and tilted in
    (2 s) the gravity is turned by the slope, halfway through the tilt-in by half of it:

    >>> import math
    >>> from rovers.config import ScenarioConfig
    >>> cfg = ScenarioConfig(rover="mer", scenario="slope", soil="dry_sand", gravity=3.71, duration=8.0,
    ...                      slope=math.radians(20.0))
    >>> spec, context = setup(cfg)
    >>> spec.gravity(0.0).tolist(), context["settle"], spec.duration
    ([-0.0, 0.0, -3.71], 4.0, 8.0)
    >>> bool(np.allclose(spec.gravity(4.0), gravity_vector(3.71, math.radians(20.0))))
    True
    >>> bool(np.allclose(spec.gravity(3.0), gravity_vector(3.71, math.radians(10.0))))
    True

    The tilt table holds its start angle for 1 s, then rises at ``tilt_rate``; the wheels are braked
    (commanded speed 0 with the stiff :data:`rovers.drive.MER_BRAKE` hold), not driven:

    >>> from rovers.drive import MER_BRAKE
    >>> tilt = cfg.with_(scenario="tilt", soil="none", slope=0.0, tilt_rate=math.radians(1.0))
    >>> spec, context = setup(tilt)
    >>> spec.drive is MER_BRAKE, spec.command.values, context["direction"], spec.track_slide
    (True, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 'lateral', True)
    >>> bool(np.allclose(spec.gravity(11.0), gravity_vector(3.71, math.radians(10.0), "lateral")))
    True
    """
    from rovers.drive import MER_DRIVE, DriveCommand, DriveParameters
    from rovers.rover_models import load_rover
    from rovers.simulation import RunSpec

    if cfg.scenario == "passive-swing":
        return _passive_swing(cfg)
    spec, context = _setup_ground_scenario(cfg)
    spec.max_wall_time = cfg.max_wall_time
    return spec, context


def _setup_ground_scenario(cfg: ScenarioConfig):
    from rovers.drive import MER_BRAKE, MER_DRIVE, DriveCommand, DriveParameters
    from rovers.rover_models import load_rover
    from rovers.simulation import RunSpec
    from rovers.tilt_table import DIRECTIONS

    angle = cfg.slope if cfg.scenario in ("slope", "driveaway", "tilt") else 0.0
    direction = cfg.direction if cfg.scenario == "tilt" else "longitudinal"
    rover = load_rover(cfg.rover, gravity_vector(cfg.gravity, angle, direction))
    q0, u0 = rover.rest_state()
    drive = MER_DRIVE if not cfg.traction_control else DriveParameters(
        MER_DRIVE.k_p, MER_DRIVE.k_i, MER_DRIVE.max_torque, slip_target=0.3)
    travel = cfg.speed * cfg.duration
    surface = None
    if cfg.scenario == "obstacle":
        # the bump starts OBSTACLE_GAP ahead of the front wheels' rims
        surface = LeftSideBump(x_0=_front_rim_x(rover) + OBSTACLE_GAP, length=cfg.obstacle_length,
                               height_m=cfg.obstacle_height)
    ground = _ground(cfg, rover, (-1.0, travel + 1.5), surface)
    landing = 0.3
    if cfg.scenario not in ("tilt", "hard-ground"):
        # soft soil: start with each wheel pressed in to its static sinkage (a short, gentle touch-down; from zero
        # sinkage BDF needs the LSODA landing and the rover drops 2 cm)
        depths = _static_sinkages(cfg, rover, angle)
        q0, u0 = rover.pressed_in_state(depths)
        ground.presink = depths
        landing = 0.0
    spec = RunSpec(rover=rover, q0=q0, u0=u0, duration=cfg.duration, ground=ground, drive=drive,
                   gravity=lambda t, g=rover.system.gravity.copy(): g, method="BDF", rtol=1e-3, atol=1e-5,
                   max_step=0.1, chunk=1.0, immobile_window=0.0, landing=landing)
    context = {"angle": angle}
    if cfg.scenario == "tilt":
        # uphill wheels: the raised side (lateral), or all but the downhill rear pair (longitudinal: the rover tips
        # only once they have all lifted; a bogie's uphill wheel lifts long before)
        sign_w = (0, 2, 4) if direction == "lateral" else (0, 1, 2, 3)
        # braked wheels: a stiff hold of each wheel's spin angle (non-backdrivable gearmotors)
        spec.command = DriveCommand("speed", (0.0,) * 6)
        spec.drive = MER_BRAKE
        spec.uphill = -np.array(DIRECTIONS[direction])
        spec.uphill_wheels = sign_w
        spec.tip_when_all = direction == "longitudinal"
        spec.track_slide = True
        spec.max_tilt = angle + math.radians(25.0)
        # 1 s at the start angle to land and settle, then the table rises at tilt_rate
        spec.gravity = lambda t: gravity_vector(cfg.gravity, _table_angle(cfg, t), direction)
        spec.slide_after = TILT_DELAY
        spec.chunk = 0.1
        context["direction"] = direction
        return spec, context
    spec.command = DriveCommand.uniform_speed(cfg.speed, rover.radius)
    settle = SETTLE_TIME
    # driveaway: the full speed command is applied at once after settling (a start-up, not a gentle ramp)
    spec.ramp = _ramp(settle, RAMP_TIME if cfg.scenario != "driveaway" else 0.05)
    context["settle"] = settle
    if cfg.scenario == "slope" and angle > 0.0:
        # the rover settles and starts on level ground, then the ground tilts to the slope under it while it
        # drives (TILT_IN s); on a held start on the slope the contacts (no static friction) make the wheels
        # cross v = 0 under load, where the stiff integrators stall (docs/rovers.md)
        t0 = SETTLE_TIME + RAMP_TIME
        spec.gravity = lambda t: gravity_vector(cfg.gravity, angle * min(1.0, max(0.0, (t - t0) / TILT_IN)))
        spec.chunk = 0.25
        context["settle"] = t0 + TILT_IN
    # immobile: less than 10 % of the commanded travel over 3 s of driving (runs too short for a window: off)
    spec.immobile_after = context["settle"]
    spec.immobile_window = IMMOBILE_WINDOW if cfg.duration >= context["settle"] + IMMOBILE_WINDOW + 1.0 else 0.0
    return spec, context


def _front_rim_x(rover) -> float:
    """x [m] of the foremost rim point of the rover in its rest pose."""
    q, u = rover.rest_state()
    qp = np.zeros(rover.system.n_p)
    return float(np.max(rover.system.point_state(q, u, qp, qp).position[rover.wheel_point][:, 0]) + rover.radius)


def _level_static_loads(rover, g: float) -> np.ndarray:
    """Wheel loads [N] (FL..RR) of the suspension statics in the rest pose on level ground (rovers.statics)."""
    from rovers.statics import static_wheel_loads, statics_model

    q_rest, _ = rover.rest_state()
    return static_wheel_loads(statics_model(rover, q_rest, np.zeros(rover.system.n_p)), g)


def _static_sinkages(cfg: ScenarioConfig, rover, angle: float) -> np.ndarray:
    """Sinkage [m] of each wheel at rest: terra's steady state at zero slip under the static loads of the level
    suspension statics (times cos(angle) on a slope), the start depths of the soft-soil scenarios."""
    import terra

    loads = _level_static_loads(rover, cfg.gravity)
    wheel = terra.Wheel(rover.radius, rover.width)
    state = terra.steady_state(wheel, terra.soils.get(cfg.soil), loads * math.cos(angle), np.zeros(6))
    return np.asarray(state.sinkage, dtype=float)


def _passive_swing(cfg: ScenarioConfig):
    from rovers.rover_models import load_rover
    from rovers.simulation import RunSpec

    rover = load_rover(cfg.rover, (0.0, 0.0, -cfg.gravity), fixed_base=True)
    q0, u0 = rover.rest_state()
    a = cfg.swing_angle
    for k, name in enumerate(rover.system.q_names):
        joint = name[2:]
        if joint in rover.spin_joint:
            continue
        # deflect every suspension joint, alternating the sense
        q0[k] = a if k % 2 == 0 else -a
    spec = RunSpec(rover=rover, q0=q0, u0=u0, duration=cfg.duration, ground=None, command=None,
                   gravity=lambda t: np.array([0.0, 0.0, -cfg.gravity]), method="DOP853", rtol=1e-11,
                   atol=1e-12, chunk=cfg.duration, dt_out=0.01)
    return spec, {}


def _series(spec, raw):
    """Named series for RoverResult from the raw run output."""
    from mbs.quaternion import rotation_matrix, to_euler

    system = spec.rover.system
    idx = {n: i for i, n in enumerate(raw.state_names)}
    s = {}
    if system.floating:
        s["x"], s["y"], s["z"] = raw.y[idx["x"]], raw.y[idx["y"]], raw.y[idx["z"]]
        eul = np.array([to_euler(rotation_matrix(raw.y[3:7, k])) for k in range(raw.t.size)]).reshape(-1, 3)
        s["roll"], s["pitch"], s["yaw"] = eul[:, 0], eul[:, 1], eul[:, 2]
    for name in system.q_names:
        if name.startswith("q_") and name[2:] not in spec.rover.spin_joint:
            s[f"joint:{name[2:]}"] = raw.y[idx[name]]
    for key in ("slip", "sinkage", "normal_load", "drawbar_pull", "torque"):
        cols = [raw.outputs.get(f"{key}_{w}") for w in WHEELS]
        if all(c is not None for c in cols):
            s[key] = np.column_stack(cols)
    for key in ("kinetic_energy", "potential_energy"):
        if key in raw.outputs:
            s[key] = raw.outputs[key]
    return s


def finish(cfg: ScenarioConfig, spec, context, raw) -> RoverResult:
    """Turn the raw run into a RoverResult with the scenario's summary values.

    ``cfg``, ``spec`` and ``context`` are those of :func:`setup`, ``raw`` the
    :class:`rovers.simulation.RunOutput` of :func:`rovers.simulation.run`. The series are named for
    :class:`rovers.result.RoverResult` (``x``, ``roll``, ``joint:<name>``, per-wheel ``slip``...); ``extra``
    holds the scenario's summary values (energy drift, uphill distance, tip-over angles, ...).

    Examples
    --------
    A 0.2 s passive swing (chassis fixed, no ground): the suspension starts from its deflected pose, swings,
    and the total mechanical energy stays constant:

    >>> from rovers.config import ScenarioConfig
    >>> from rovers.simulation import run
    >>> cfg = ScenarioConfig(rover="mer", scenario="passive-swing", soil="none", gravity=3.71, duration=0.2)
    >>> spec, context = setup(cfg)
    >>> raw = run(spec)
    >>> result = finish(cfg, spec, context, raw)
    >>> result.status, result.t.size == raw.t.size, float(result.t[-1])
    ('completed', True, 0.2)
    >>> round(math.degrees(float(result.series["joint:rocker_left"][0])), 9)
    10.0
    >>> result.extra["energy_reference_J"] > 0.0, result.extra["energy_drift_rel"] < 1e-6
    (True, True)
    >>> bool(np.isnan(result.static_loads).all())  # the chassis is held: no static wheel loads
    True
    """
    from rovers.animation import animation_tracks

    rover = spec.rover
    series = _series(spec, raw)
    extra = {}
    static = np.full(6, np.nan) if rover.fixed_base else _level_static_loads(rover, cfg.gravity)
    status, message = raw.status, raw.message
    if cfg.scenario == "passive-swing":
        E = series["kinetic_energy"] + series["potential_energy"]
        swing = float(np.max(series["kinetic_energy"]))
        extra["energy_drift_rel"] = float(np.max(np.abs(E - E[0])) / max(swing, 1e-300))
        extra["energy_reference_J"] = swing
    if "normal_load" in series and context.get("settle", 0.0) > 0.0:
        k = int(np.searchsorted(raw.t, context["settle"] - 1e-9))
        if k < raw.t.size:
            extra["wheel_loads_settled_N"] = [float(v) for v in series["normal_load"][k]]
    if cfg.scenario in ("slope", "driveaway"):
        extra["slope_deg"] = math.degrees(cfg.slope)
        k0 = int(np.searchsorted(raw.t, context.get("settle", 0.0) - 1e-9)) if raw.t.size else 0
        extra["uphill_distance_m"] = float(series["x"][-1] - series["x"][min(k0, raw.t.size - 1)]) \
            if raw.t.size else 0.0
        extra["climb_time_s"] = max(0.0, float(raw.t[-1]) - context.get("settle", 0.0)) if raw.t.size else 0.0
        if raw.t.size:
            half = raw.t >= 0.5 * (raw.t[-1] + context.get("settle", 0.0))
            climbing = "slip" in series and bool(half.any()) and raw.t[-1] > context.get("settle", 0.0)
            extra["climb_mean_slip"] = float(np.mean(series["slip"][half])) if climbing else None
    if cfg.scenario == "tilt":
        extra.update(_tilt_summary(cfg, spec, context, raw, series))
    if cfg.scenario == "obstacle":
        extra["obstacle_height_m"] = cfg.obstacle_height
        extra["max_roll_deg"] = float(np.degrees(np.max(np.abs(series["roll"])))) if raw.t.size else None
    terrain = getattr(spec.ground, "terrain", None)
    tracks = animation_tracks(rover, raw, terrain) if raw.t.size >= 2 else ()
    return RoverResult(cfg, raw.t, series, status, message, raw.wall_time, rover.total_mass, static, extra,
                       tracks)


def _tilt_summary(cfg, spec, context, raw, series) -> dict:
    """Simulated stability limit and the quasi-static estimates from the deformed pose 1 s into the run.

    The estimates (:func:`rovers.tilt_table.quasi_static_estimates`) come from the pose the rover has settled
    into on the table (1 s after the start, at the start angle), the friction stance on the wheels loaded there:
    ``tip_over_polygon_deg``, ``first_lift_estimate_deg`` (with ``first_lift_wheel``, ``first_lift_exact``),
    ``friction_stance_deg``, and the binding one, ``stability_estimate_deg`` from ``stability_estimate_mode``;
    ``tip_over_estimate_deg`` is the smaller of the polygon and the exact lift angle (the tip-over alone).
    Simulated: ``motion_onset_angle_deg``, the table angle at which the rover starts to move after the
    touch-down (kinetic energy 1/2 m v^2 at :data:`ONSET_SPEED`; the stop checks need the motion to develop:
    a slide 0.5 s of it), ``stance_lost_angle_deg`` the earlier of that and the angle at which the run stopped
    ``tipped_over`` or ``slid``, ``tip_over_angle_deg`` the stop angle for ``tipped_over`` only.
    """
    from rovers.simulation import loaded_wheels
    from rovers.tilt_table import quasi_static_estimates

    rover = spec.rover
    t = np.asarray(raw.t)
    angle_end = _table_angle(cfg, t[-1] if t.size else 0.0)
    out = {"direction": context["direction"], "final_table_angle_deg": math.degrees(angle_end),
           "tip_over_angle_deg": math.degrees(angle_end) if raw.status == "tipped_over" else None}
    k = min(int(np.searchsorted(t, TILT_DELAY)), t.size - 1) if t.size else 0
    q = raw.y[:rover.system.n_q, k].copy()
    q[3:7] /= np.linalg.norm(q[3:7])
    loads = np.array([raw.outputs[f"normal_load_{w}"][k] for w in WHEELS]) if t.size else np.ones(6)
    # the wheels on the table in that pose (a bogie's uphill wheel may have lifted on landing)
    on_table = np.flatnonzero(loaded_wheels(loads))
    est = quasi_static_estimates(rover, q, context["direction"], cfg.gravity, cfg.friction, spec.drive.max_torque,
                                 start=_table_angle(cfg, t[k] if t.size else 0.0), contacts=on_table)
    out |= {"tip_over_polygon_deg": math.degrees(est.polygon), "first_lift_estimate_deg": math.degrees(est.first_lift),
            "first_lift_wheel": WHEELS[est.first_lift_wheel], "first_lift_exact": bool(est.first_lift_exact),
            "tip_over_estimate_deg": math.degrees(est.tip_over),
            "friction_stance_deg": None if est.friction_stance is None else math.degrees(est.friction_stance),
            "stability_estimate_deg": math.degrees(est.estimate), "stability_estimate_mode": est.mode}
    # the rover moves: T >= 1/2 m v_onset^2 after the touch-down
    T_onset = 0.5 * rover.total_mass * ONSET_SPEED ** 2
    moving = np.flatnonzero((t > TILT_DELAY) & (series["kinetic_energy"] >= T_onset))
    onset = _table_angle(cfg, t[moving[0]]) if moving.size else None
    out["motion_onset_angle_deg"] = None if onset is None else math.degrees(onset)
    lost = [a for a in (onset, angle_end if raw.status in ("tipped_over", "slid") else None) if a is not None]
    out["stance_lost_angle_deg"] = math.degrees(min(lost)) if lost else None
    return out
