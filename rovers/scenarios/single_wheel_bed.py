r"""The dynamic single-wheel testbed (the seed paper's Figs. 8–11): a wheel on a carriage, driven by a constant torque.

The model and its integration; ``rovermob simulate single-wheel`` (:mod:`rovers.scenarios.single_wheel`) builds
it from the command line and writes the outputs. :func:`comparison_validity` says whether a run may be compared
with the standalone TPM at all (the run stopped early, ended within its load ramp, never touched the soil, or
never reached a steady state: then not).

The carriage holds the wheel's height free (vertical DOF z_c) and its forward speed free (DOF x) or prescribed
(``--speed``, default 0.05 m/s; ``--speed free`` with an optional ``--drawbar-load``). The wheel is lowered onto
the soil: it starts touching the surface at rest and the load W and the
drive torque T are applied together along a smooth ramp :math:`W(t) = W\,u(t)`, :math:`T(t) = T\,u(t)`,
:math:`u = \tfrac12(1 - \cos(\pi t / t_r))` for t < t_r, 1 after (``--drop-height`` starts it above the surface
instead). Equations of motion (scipy ``solve_ivp``, no multibody code needed):

.. math::

    m \ddot z_c = F_z - W(t), \qquad m \ddot x = F_x - F_D u(t) \;(\text{free}) \;\text{or}\; \dot x = V, \qquad
    I_w \dot\omega = T(t) + M_y, \qquad [\dot p_{dyn} = \text{Eq. (21) with the switching rule}]

with m = W / g the carried mass (g = 9.81 m/s^2, a testbed on Earth), F_x, F_z, M_y from the wheel–ground
interface (:mod:`terra.interface`) and I_w the wheel's spin inertia. The state vector is
``[x, v_x, z_c, v_z, omega]`` (+ ``p_dyn`` for the rheological soil).

Symbol table
------------
======  ================  ===========================================  ======
symbol  Python            meaning                                      unit
======  ================  ===========================================  ======
W       ``load``          wheel load (weight carried)                  N
T       ``torque``        drive torque                                 N m
V       ``speed``         prescribed carriage speed                    m/s
m       ``mass``          carried mass W / g                           kg
I_w     ``inertia``       wheel spin inertia                           kg m^2
t_r     ``ramp_time``     duration of the load/torque ramp             s
z_c     ``z_c``           wheel centre height above the soil surface   m
======  ================  ===========================================  ======
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

import terra
from terra.interface import WheelState

from rovers.checks import check_scalar

__all__ = ["GRAVITY", "COLUMNS", "STEADY_WINDOW", "MIN_RELAXATION_TIME", "SingleWheelBed", "SingleWheelResult",
           "Validity", "simulate", "steady_block", "tpm_block", "comparison_validity"]

GRAVITY = 9.81           # m/s^2, a single-wheel testbed on Earth
COLUMNS = ("t_s", "normal_force_N", "sinkage_m", "slip", "drawbar_pull_N", "rolling_resistance_N",
           "grousers_in_contact", "p_dyn_Pa", "x_m", "velocity_m_s", "omega_rad_s", "load_N", "torque_Nm",
           "rut_depth_m", "pass_index")
STEADY_WINDOW = 1.0      # s: the steady state is the mean over the last second of the run
#: s: shortest creep time eta / c_f of the rheological soil the integrator follows in reasonable time (the
#: element's time scale is then 1e5 times shorter than the 1 s of the steady window; the quasi-static limit is
#: reached already at 1e-3 s, the default, which settles on the TPM within 0.1 %)
MIN_RELAXATION_TIME = 1e-5
LOAD_TOLERANCE = 0.05    # the wheel carries its load: mean F_z in the steady window within 5 % of W
STEADY_TOLERANCE = 0.05  # steady: the net force that accelerates the carriage or the rim is below 5 % of W


class WallTimeExceeded(RuntimeError):
    """The wall-clock budget of a single-wheel run ran out (raised in the right-hand side, ends the run).

    Examples
    --------
    >>> str(WallTimeExceeded("wall-time budget of 1 s exceeded at t = 0.3 s"))
    'wall-time budget of 1 s exceeded at t = 0.3 s'
    """


@dataclass(frozen=True)
class SingleWheelBed:
    """Inputs of one single-wheel run (SI units). ``speed`` None means the forward speed is free.

    ``wheel`` and ``soil`` come from :mod:`terra.wheels` and :mod:`terra.soils`, ``contact`` is the wheel–ground
    model (:class:`terra.interface.SoftSoilContact` or ``RheologicalContact``); the symbols are those of the
    module's table. Validated on construction.

    Examples
    --------
    >>> import terra
    >>> from terra.interface import SoftSoilContact
    >>> contact = SoftSoilContact(terra.wheels.MER, None, damping=300.0, speed_floor=1e-3, exit_angle=0.0)
    >>> bed = SingleWheelBed(terra.wheels.MER, terra.soils.get("dry_sand"), contact, load=60.0, torque=2.0,
    ...                      duration=5.0, speed=0.05, ramp_time=2.0, drop_height=0.0, inertia=0.021)
    >>> round(bed.mass, 4)  # the carried mass W / g on an Earth testbed
    6.1162
    >>> SingleWheelBed(terra.wheels.MER, bed.soil, contact, load=-5.0, torque=2.0, duration=5.0, speed=0.05,
    ...                ramp_time=2.0, drop_height=0.0, inertia=0.021)
    Traceback (most recent call last):
    ...
    ValueError: load = -5 N is outside the allowed range (0, inf)

    A rheological soil whose creep time the integrator cannot follow is refused before any work:

    >>> from terra.interface import RheologicalContact
    >>> from terra.rheology_fit import fit_to_bekker
    >>> fast = fit_to_bekker(bed.soil, 0.16, (0.004, 0.02), 2e8, 1e-9).soil
    >>> SingleWheelBed(terra.wheels.MER, bed.soil, RheologicalContact(terra.wheels.MER, fast, None, 1e-3, 0.0),
    ...                load=60.0, torque=2.0, duration=5.0, speed=0.05, ramp_time=2.0, drop_height=0.0, inertia=0.021)
    Traceback (most recent call last):
    ...
    ValueError: rheological relaxation time eta / c_f = 1e-09 s is below 1e-05 s: the soil element is then ...
    """

    wheel: object
    soil: object
    contact: object
    load: float
    torque: float
    duration: float
    speed: float | None
    ramp_time: float
    drop_height: float
    inertia: float
    drawbar_load: float = 0.0

    def __post_init__(self) -> None:
        check_scalar("load", self.load, 0.0, lo_open=True, unit="N")
        check_scalar("torque", self.torque, unit="N m")
        check_scalar("duration", self.duration, 0.0, lo_open=True, unit="s")
        check_scalar("ramp_time", self.ramp_time, 0.0, lo_open=True, unit="s")
        check_scalar("drop_height", self.drop_height, 0.0, unit="m")
        check_scalar("wheel inertia", self.inertia, 0.0, lo_open=True, unit="kg m^2")
        check_scalar("drawbar load", self.drawbar_load, unit="N")
        if self.speed is not None and self.drawbar_load != 0.0:
            raise ValueError(f"drawbar load = {self.drawbar_load:g} N needs a free carriage (speed None, CLI "
                             "--speed free); with a prescribed speed the carriage takes the drawbar pull")
        if self.speed is not None:
            check_scalar("speed", self.speed, unit="m/s")
        rheology = getattr(self.contact, "rheology", None)
        if rheology is not None and rheology.eta / rheology.c_f < MIN_RELAXATION_TIME:
            raise ValueError(f"rheological relaxation time eta / c_f = {rheology.eta / rheology.c_f:.3g} s is below "
                             f"{MIN_RELAXATION_TIME:g} s: the soil element is then so much stiffer than everything "
                             "else that the integrator takes hours; its quasi-static limit is reached already at "
                             "1e-3 s (the default) or with --model steady")

    @property
    def mass(self) -> float:
        return self.load / GRAVITY


@dataclass(frozen=True)
class SingleWheelResult:
    """A single-wheel run: ``t`` (n_t,), ``columns`` dict of arrays (n_t,) named as :data:`COLUMNS`, the
    solver's ``status`` (0 finished, 1 stopped by an event, -1 failed) and ``message``.

    Examples
    --------
    3000 N on one MER wheel in dry sand: the wheel sinks to its axle, the run stops with status 1 and keeps the
    samples computed before:

    >>> import numpy as np, terra
    >>> from terra.interface import SoftSoilContact
    >>> from terra.terrain import FlatSurface, Terrain
    >>> soil = terra.soils.get("dry_sand")
    >>> contact = SoftSoilContact(terra.wheels.MER, None, damping=300.0, speed_floor=1e-3, exit_angle=0.0)
    >>> bed = SingleWheelBed(terra.wheels.MER, soil, contact, load=3000.0, torque=0.0, duration=0.5, speed=0.05,
    ...                      ramp_time=0.2, drop_height=0.0, inertia=0.021)
    >>> res = simulate(bed, Terrain(FlatSurface(0.0), soil), np.linspace(0.0, 0.5, 11))
    >>> res
    SingleWheelResult(n_t=6, status=1, message='stopped: the wheel sank to its axle (the soil cannot carry the load)')
    >>> res.t.shape, sorted(res.columns) == sorted(COLUMNS), bool(res.columns["sinkage_m"][-1] > 0.05)
    ((6,), True, True)
    """

    t: object
    columns: dict
    status: int
    message: str

    def __repr__(self) -> str:
        return f"SingleWheelResult(n_t={len(self.t)}, status={self.status}, message={self.message!r})"


def _ramp(t: float, t_r: float) -> float:
    # smooth ramp u = (1 - cos(pi t / t_r)) / 2: zero rate at both ends, little residual oscillation
    return 1.0 if t >= t_r else 0.5 * (1.0 - math.cos(math.pi * t / t_r))


def _wheel_state(y, speed):
    v_x = speed if speed is not None else y[1]
    return WheelState(np.array([y[0], 0.0, y[2]]), np.eye(3), np.array([v_x, 0.0, y[3]]),
                      np.array([0.0, y[4], 0.0]))


def simulate(bed: SingleWheelBed, terrain, t_eval, pass_index: int = 1, max_wall_time: float | None = None,
             progress=None) -> SingleWheelResult:
    """Integrate the testbed with ``solve_ivp`` (LSODA) and evaluate the outputs at ``t_eval`` (n_t,) s.

    On a terrain that remembers (:class:`terra.terrain.DeformableTerrain`) the wheel's rut is committed at the
    end of every 0.5 s segment (``record_pass``), after the segment's outputs were evaluated. ``max_wall_time``
    [s]: a run beyond this wall-clock budget stops with status -1 and keeps the segments before; ``progress``: a
    file (e.g. sys.stderr) for a line every few seconds of wall time.

    Examples
    --------
    >>> import numpy as np, terra
    >>> from terra.interface import SoftSoilContact
    >>> from terra.terrain import FlatSurface, Terrain
    >>> soil = terra.soils.get("dry_sand")
    >>> contact = SoftSoilContact(terra.wheels.MER, None, damping=300.0, speed_floor=1e-3, exit_angle=0.0)
    >>> bed = SingleWheelBed(terra.wheels.MER, soil, contact, load=60.0, torque=2.0, duration=0.5, speed=0.05,
    ...                      ramp_time=0.3, drop_height=0.0, inertia=0.021)
    >>> res = simulate(bed, Terrain(FlatSurface(0.0), soil), np.linspace(0.0, 0.5, 6))
    >>> res.status, bool(abs(res.columns["normal_force_N"][-1] - 60.0) < 1.0)
    (0, True)
    >>> simulate(bed, Terrain(FlatSurface(0.0), soil), np.linspace(0.0, 0.5, 6), max_wall_time=1e-9).message
    'stopped at t = 0 s: wall-time budget of 1e-09 s exceeded at t = 0 s'
    """
    if max_wall_time is not None:
        check_scalar("max wall time", max_wall_time, 0.0, lo_open=True, unit="s")
    deadline = None if max_wall_time is None else time.perf_counter() + max_wall_time
    m, r = bed.mass, bed.wheel.radius
    v_0 = 0.0 if bed.speed is None else bed.speed
    y0 = np.concatenate([[0.0, v_0, float(terrain.height(0.0, 0.0)) + r + bed.drop_height, 0.0, v_0 / r],
                         bed.contact.initial_state()])

    def rhs(t, y):
        if deadline is not None and time.perf_counter() > deadline:
            raise WallTimeExceeded(f"wall-time budget of {max_wall_time:g} s exceeded at t = {t:.6g} s")
        f, tq, sd, out = bed.contact.evaluate(t, _wheel_state(y, bed.speed), y[5:], terrain)
        u = _ramp(t, bed.ramp_time)
        a_x = 0.0 if bed.speed is not None else (f[0] - bed.drawbar_load * u) / m
        return np.concatenate([[v_0 if bed.speed is not None else y[1], a_x, y[3], (f[2] - bed.load * u) / m,
                                (bed.torque * u + tq[1]) / bed.inertia], sd])

    def sunk(t, y):          # the axle reaches the surface: the soil cannot carry the load
        return y[2] - float(terrain.height(y[0], 0.0)) - 0.05 * r
    sunk.terminal = True

    atol = np.concatenate([[1e-6, 1e-6, 1e-8, 1e-6, 1e-5], 1e-3 + 0 * y0[5:]])
    return _segments(bed, terrain, rhs, sunk, y0, atol, np.asarray(t_eval, dtype=float), pass_index, progress)


def _segments(bed, terrain, rhs, sunk, y0, atol, t_eval, pass_index, progress=None) -> SingleWheelResult:
    """Integrate in segments of 0.5 s (a failure keeps what came before), committing ruts between segments."""
    ts, ys, cols, y, t_0 = [], [], [], y0, 0.0
    start = last_report = time.perf_counter()
    status, message = 0, "The solver successfully reached the end of the integration interval."
    while t_0 < bed.duration:
        t_1 = min(t_0 + 0.5, bed.duration)
        last = t_1 >= bed.duration
        sel = t_eval[(t_eval >= t_0) & ((t_eval < t_1) | last)]
        try:
            sol = solve_ivp(rhs, (t_0, t_1), y, method="LSODA", t_eval=sel, events=sunk, rtol=1e-6, atol=atol,
                            max_step=0.02, dense_output=True)
        except (ValueError, WallTimeExceeded) as exc:  # a model input out of range, the budget: stop, keep the rest
            status, message = -1, f"stopped at t = {t_0:g} s: {exc}"
            break
        ts.append(sol.t)
        cols.append(_outputs(bed, terrain, sol.t, sol.y, pass_index))
        if hasattr(terrain, "record_pass") and sol.y.shape[1]:
            y_end = sol.y[:, -1]
            travelled = abs(y_end[0] - (ys[-1][0, -1] if ys else 0.0)) + 3 * terrain.cell_size
            bed.contact.record_pass(_wheel_state(y_end, bed.speed), terrain, travelled)
        ys.append(sol.y)
        if sol.status != 0:
            status = sol.status
            message = ("stopped: the wheel sank to its axle (the soil cannot carry the load)" if sol.status == 1
                       else f"stopped: {sol.message}")
            break
        y, t_0 = sol.sol(t_1), t_1
        now = time.perf_counter()
        if progress is not None and now - last_report > 2.0:
            print(f"  pass {pass_index}: t = {t_0:7.2f} / {bed.duration:g} s simulated, {now - start:6.1f} s wall",
                  file=progress, flush=True)
            last_report = now
    t = np.concatenate(ts) if ts else np.zeros(0)
    columns = {name: np.concatenate([c[name] for c in cols]) if cols else np.zeros(0) for name in COLUMNS}
    return SingleWheelResult(t, columns, int(status), str(message))


def _outputs(bed: SingleWheelBed, terrain, t, Y, pass_index: int) -> dict:
    cols = {name: np.zeros(len(t)) for name in COLUMNS}
    for k in range(len(t)):
        y = Y[:, k]
        _, _, _, out = bed.contact.evaluate(t[k], _wheel_state(y, bed.speed), y[5:], terrain)
        u = _ramp(t[k], bed.ramp_time)
        row = {"t_s": t[k], "normal_force_N": out.normal_force, "sinkage_m": out.sinkage, "slip": out.slip,
               "drawbar_pull_N": out.longitudinal_force, "rolling_resistance_N": out.rolling_resistance,
               "grousers_in_contact": out.grousers_in_contact, "p_dyn_Pa": out.p_dyn, "x_m": y[0],
               "velocity_m_s": bed.speed if bed.speed is not None else y[1], "omega_rad_s": y[4],
               "load_N": bed.load * u, "torque_Nm": bed.torque * u, "rut_depth_m": out.rut_depth,
               "pass_index": pass_index}
        for name, value in row.items():
            cols[name][k] = value
    return cols


def steady_block(columns: dict, t_end: float) -> dict:
    """Time averages over the second before ``t_end``: sinkage_m, slip, drawbar_pull_N, rolling_resistance_N.

    Examples
    --------
    Uniform samples of a sinkage growing linearly in time average to its value in the middle of the last second:

    >>> import numpy as np
    >>> t = np.linspace(0.0, 3.0, 301)
    >>> columns = {"t_s": t, "sinkage_m": 0.01 * t, "slip": np.where(t < 2.0, 0.0, 0.2),
    ...            "drawbar_pull_N": 5.0 + 0 * t, "rolling_resistance_N": 10.0 - t}
    >>> block = steady_block(columns, 3.0)
    >>> {key: round(value, 12) for key, value in block.items()}
    {'sinkage_m': 0.025, 'slip': 0.2, 'drawbar_pull_N': 5.0, 'rolling_resistance_N': 7.5}
    """
    last = (columns["t_s"] >= t_end - STEADY_WINDOW) & (columns["t_s"] <= t_end)
    return {key: float(np.mean(columns[key][last])) for key in ("sinkage_m", "slip", "drawbar_pull_N",
                                                                 "rolling_resistance_N")}


def tpm_block(bed: SingleWheelBed, pressure) -> dict:
    """The standalone TPM (terra.tpm) for the same wheel, soil, load and torque, same keys as steady_block.

    ``pressure`` None is Bekker's pressure law; :func:`build` gives the rheological soil's quasi-static one.

    Examples
    --------
    The dynamic testbed (60 N, 2 N m, 0.05 m/s on dry sand, 2 s) settles onto the standalone TPM's steady state:

    >>> import numpy as np, terra
    >>> from terra.interface import SoftSoilContact
    >>> from terra.terrain import FlatSurface, Terrain
    >>> soil = terra.soils.get("dry_sand")
    >>> contact = SoftSoilContact(terra.wheels.MER, None, damping=300.0, speed_floor=1e-3, exit_angle=0.0,
    ...                           transient_shear=False)        # settles within 2 s without the shear transient
    >>> bed = SingleWheelBed(terra.wheels.MER, soil, contact, load=60.0, torque=2.0, duration=2.0, speed=0.05,
    ...                      ramp_time=0.5, drop_height=0.0, inertia=0.021)
    >>> tpm = tpm_block(bed, None)
    >>> round(tpm["sinkage_m"], 4), round(tpm["slip"], 3)
    (0.0141, 0.266)
    >>> res = simulate(bed, Terrain(FlatSurface(0.0), soil), np.linspace(0.0, 2.0, 41))
    >>> steady = steady_block(res.columns, 2.0)
    >>> sorted(steady) == sorted(tpm), all(abs(steady[k] / tpm[k] - 1.0) < 1e-3 for k in tpm)
    (True, True)
    """
    r = terra.tpm(bed.wheel, bed.soil, bed.load, bed.torque, pressure=pressure)
    return {"sinkage_m": float(r.sinkage), "slip": float(r.slip), "drawbar_pull_N": float(r.drawbar_pull),
            "rolling_resistance_N": float(r.rolling_resistance)}


@dataclass(frozen=True)
class Validity:
    """Whether a run may be compared with the standalone TPM: ``valid``, and the ``reasons`` it may not.

    Examples
    --------
    >>> Validity(False, ("the wheel never touched the soil",))
    Validity(valid=False, reasons=('the wheel never touched the soil',))
    """

    valid: bool
    reasons: tuple = ()

    def text(self) -> str:
        """One line for the summary and the console."""
        return "valid" if self.valid else "not valid: " + "; ".join(self.reasons)


def comparison_validity(bed: SingleWheelBed, res: SingleWheelResult, t_end: float) -> Validity:
    """Whether the steady block of ``res`` (the last :data:`STEADY_WINDOW` before ``t_end``) is a steady state of
    the testbed that the TPM's steady state may be compared with. Not when:

    * the run stopped early (the wheel sank to its axle, the integration failed, the wall-time budget);
    * the window does not lie after the load ramp (t_end < t_r + STEADY_WINDOW);
    * the run kept no samples (it stopped within its first 0.5 s segment);
    * the wheel never touched the soil (no normal force at any time), or does not carry its load in the window
      (mean F_z off W by more than :data:`LOAD_TOLERANCE`);
    * the carriage or the wheel runs away: the net force that accelerates the carriage, m |dv/dt|, or the wheel
      rim, I_w |d omega/dt| / r (mean rates over the window), exceeds :data:`STEADY_TOLERANCE` W: the forces of the
      TPM's steady state do not balance. (A free carriage pulled back by exactly the TPM's drawbar pull has a
      steady slip at any speed; its speed may drift slowly while the forces balance: that is steady.)

    Examples
    --------
    >>> import terra
    >>> from terra.interface import SoftSoilContact
    >>> from terra.terrain import FlatSurface, Terrain
    >>> soil = terra.soils.get("dry_sand")
    >>> contact = SoftSoilContact(terra.wheels.MER, None, damping=300.0, speed_floor=1e-3, exit_angle=0.0)
    >>> bed = SingleWheelBed(terra.wheels.MER, soil, contact, load=60.0, torque=2.0, duration=2.0, speed=0.05,
    ...                      ramp_time=0.5, drop_height=0.0, inertia=0.021)
    >>> res = simulate(bed, Terrain(FlatSurface(0.0), soil), np.linspace(0.0, 2.0, 41))
    >>> comparison_validity(bed, res, 2.0)
    Validity(valid=True, reasons=())
    >>> early = comparison_validity(bed, res, 1.2)        # the window 0.2-1.2 s overlaps the 0.5 s load ramp
    >>> early.valid, early.reasons[0]
    (False, 'the run (1.2 s) ends within the load ramp (0.5 s) and the 1 s steady window after it (needs ...')
    """
    reasons = []
    if res.status != 0:
        reasons.append(f"the run stopped early ({res.message})")
    if t_end < bed.ramp_time + STEADY_WINDOW - 1e-9:
        reasons.append(f"the run ({t_end:g} s) ends within the load ramp ({bed.ramp_time:g} s) and the "
                       f"{STEADY_WINDOW:g} s steady window after it (needs a duration of at least "
                       f"{bed.ramp_time + STEADY_WINDOW:g} s)")
    c = res.columns
    if not len(res.t):  # nothing was kept: whether the wheel touched the soil is unknown, not "never"
        return Validity(False, tuple(reasons) + ("the run kept no samples",))
    if not np.any(c["normal_force_N"] > 0.0):
        reasons.append(f"the wheel never touched the soil (started {bed.drop_height:g} m above it; no contact force)")
        return Validity(False, tuple(reasons))
    window = (c["t_s"] >= t_end - STEADY_WINDOW) & (c["t_s"] <= t_end)
    if not window.any():
        return Validity(False, tuple(reasons) + ("no samples in the steady window",))
    F_z = float(np.mean(c["normal_force_N"][window]))
    if abs(F_z - bed.load) > LOAD_TOLERANCE * bed.load:
        reasons.append(f"the wheel does not carry its load in the steady window (mean F_z = {F_z:.4g} N for "
                       f"W = {bed.load:g} N)")
    t = c["t_s"][window]
    dt = max(float(t[-1] - t[0]), 1e-9)
    v, omega = c["velocity_m_s"][window], c["omega_rad_s"][window]
    # net forces of the window's mean accelerations: m dv/dt on the carriage, I_w domega/dt / r at the rim
    for what, force, rate in (("carriage", bed.mass * abs(float(v[-1] - v[0])) / dt, f"{float(v[0]):.4g} -> "
                               f"{float(v[-1]):.4g} m/s"),
                              ("wheel", bed.inertia * abs(float(omega[-1] - omega[0])) / dt / bed.wheel.radius,
                               f"{float(omega[0]):.4g} -> {float(omega[-1]):.4g} rad/s")):
        if force > STEADY_TOLERANCE * bed.load:
            reasons.append(f"no steady state: the {what} runs away ({rate} over the last {dt:.3g} s: a net force of "
                           f"{force:.4g} N, more than {STEADY_TOLERANCE:g} of the load W = {bed.load:g} N)")
    return Validity(not reasons, tuple(reasons))
