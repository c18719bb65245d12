r"""A scenario as data: one frozen record of what a run does (ground, gravity schedule, drive, stop rules, reports).

:func:`rovers.scenario_setup.scenario_for` makes one :class:`Scenario` per scenario name from a
:class:`rovers.config.ScenarioConfig` and the rover; :func:`rovers.simulation.run` integrates it and
:func:`rovers.verdicts.finish` turns the run into a :class:`rovers.result.RoverResult` with the verdict. Nothing
in a record changes during a run.

World frame = terrain (table) frame: x forward/uphill, y left, z normal to the terrain. A uniform slope of angle
alpha is a level terrain with gravity turned by alpha (exact for a uniform slope; the tilt table then only
changes a number between chunks):

.. math:: g_{slope} = g\,(-\sin\alpha, 0, -\cos\alpha), \qquad
          g_{lateral} = g\,(0, -\sin\alpha, -\cos\alpha)

Symbol table
------------
===========  ====================  ==============================================  ======
symbol       Python name           meaning                                         unit
===========  ====================  ==============================================  ======
g            ``g``                 gravity (magnitude)                             m/s^2
alpha        ``angle``             slope or table angle                            rad
alpha_dot    ``rate``              tilt-table rate                                 rad/s
t_d          ``drive_start``       start of the drive command (end of settling)    s
t_e          ``evaluate_from``     start of the phase the verdict judges           s
===========  ====================  ==============================================  ======
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rovers.stop_rules import StopRules

__all__ = ["gravity_vector", "Ground", "ConstantGravity", "SlopeTiltIn", "TiltTable", "Ramp", "Integration",
           "Scenario", "REPORTS"]

#: summary blocks a scenario can ask for (rovers.verdicts.finish)
REPORTS = ("motion", "settled loads", "climb", "tilt table", "obstacle", "energy")


def gravity_vector(g: float, angle: float, direction: str = "longitudinal") -> np.ndarray:
    """Gravity [m/s^2] in the terrain frame of a slope ``angle`` [rad] (module docstring).

    Examples
    --------
    >>> gravity_vector(3.71, 0.0).tolist()
    [-0.0, 0.0, -3.71]
    >>> np.round(gravity_vector(3.71, math.radians(90.0), "lateral"), 12).tolist()
    [0.0, -3.71, -0.0]
    """
    s, c = math.sin(angle), math.cos(angle)
    # slope frame: g = g (-sin alpha, 0, -cos alpha) (longitudinal) or (0, -sin alpha, -cos alpha) (lateral)
    if direction == "lateral":
        return np.array([0.0, -g * s, -g * c])
    return np.array([-g * s, 0.0, -g * c])


@dataclass(frozen=True)
class Ground:
    """What the wheels stand on.

    ``kind``: ``"soft soil"`` (terra's steady state, ruts), ``"rheological soil"`` (Eqs. 18-24, ruts),
    ``"rigid"`` (penalty contact and the friction law ``law`` with the coefficient ``friction``), ``"none"``.
    ``soil`` is a :class:`rovers.soil_file.SoilChoice` (soft grounds), ``surface`` the terrain's shape (a terra
    surface or :class:`rovers.surfaces.LeftSideBump`; None: flat), ``travel`` the commanded travel [m] the terrain
    grid must hold. ``law`` (rigid ground): ``"coulomb"``, Coulomb friction regularised over a small slip (a metal
    wheel on rock; ``friction`` is mu), or ``"burckhardt"``, the tyre curve with its slip peak (``friction`` is the
    peak), :func:`rovers.wheel_ground.rigid_ground`.

    Examples
    --------
    >>> Ground("rigid", friction=1.0).soft, Ground("soft soil").soft, Ground("rigid", friction=1.0).law
    (False, True, 'coulomb')
    """

    kind: str
    soil: object = None
    friction: float | None = None
    surface: object = None
    travel: float = 0.0
    law: str = "coulomb"

    @property
    def soft(self) -> bool:
        return self.kind in ("soft soil", "rheological soil")


@dataclass(frozen=True)
class ConstantGravity:
    """Gravity constant in time: ``vector`` [m/s^2], world (terrain) axes.

    Examples
    --------
    >>> ConstantGravity((0.0, 0.0, -3.71))(5.0).tolist()
    [0.0, 0.0, -3.71]
    """

    vector: tuple

    def __call__(self, t: float) -> np.ndarray:
        return np.array(self.vector, dtype=float)

    def angle(self, t: float) -> float:
        """Slope angle [rad] of the gravity relative to the terrain normal at t."""
        g = np.array(self.vector, dtype=float)
        return math.atan2(math.hypot(g[0], g[1]), -g[2])


@dataclass(frozen=True)
class SlopeTiltIn:
    """A slope that tilts in under the rover: level until ``start``, then rising to ``angle`` over ``duration``
    (longitudinal: the rover faces uphill).

    Examples
    --------
    >>> tilt = SlopeTiltIn(3.71, math.radians(20.0), start=2.0, duration=2.0)
    >>> bool(np.allclose(tilt(3.0), gravity_vector(3.71, math.radians(10.0)))), round(math.degrees(tilt.angle(9.0)), 9)
    (True, 20.0)
    """

    g: float
    final_angle: float
    start: float
    duration: float

    def angle(self, t: float) -> float:
        """Slope angle [rad] at t."""
        return self.final_angle * min(1.0, max(0.0, (t - self.start) / self.duration))

    def __call__(self, t: float) -> np.ndarray:
        return gravity_vector(self.g, self.angle(t))


@dataclass(frozen=True)
class TiltTable:
    """A tilt table: the start angle for ``delay`` s (landing, settling), then rising at ``rate`` [rad/s].

    Examples
    --------
    >>> table = TiltTable(3.71, math.radians(30.0), math.radians(1.0), 1.0, "lateral")
    >>> round(math.degrees(table.angle(11.0)), 9), bool(table(0.0)[1] < 0.0)
    (40.0, True)
    """

    g: float
    start_angle: float
    rate: float
    delay: float
    direction: str

    def angle(self, t: float) -> float:
        """Table angle [rad] at t."""
        return self.start_angle + self.rate * max(0.0, t - self.delay)

    def __call__(self, t: float) -> np.ndarray:
        return gravity_vector(self.g, self.angle(t), self.direction)


@dataclass(frozen=True)
class Ramp:
    """The factor on the drive command: 0 until ``start``, rising linearly to 1 over ``duration`` s.

    Examples
    --------
    >>> ramp = Ramp(1.0, 1.0)
    >>> ramp(0.5), ramp(1.5), ramp(3.0)
    (0.0, 0.5, 1.0)
    """

    start: float
    duration: float

    def __call__(self, t: float) -> float:
        return min(1.0, max(0.0, (t - self.start) / self.duration))


@dataclass(frozen=True)
class Integration:
    """How :func:`rovers.simulation.run` integrates.

    ``method``, ``rtol``, ``atol``, ``max_step``: the solver of :func:`mbs.simulate` (``max_step`` 0.25 s, a quarter
    of a chunk: steady driving is not held at 10 steps a second as with the 0.1 s before; MER flat gives the same
    summary figures to 3-4 digits with 12 % fewer evaluations; 0.5 s saved a few more, but one path of the 3 s
    run of tests/perf_correctness then strayed 1.07 % from the rtol 1e-6 wheel loads, beyond that test's 1 %);
    ``chunk`` [s] the length of the integration chunks (between them the ruts are committed and the stop rules checked), ``dt_out`` [s] the
    output sampling; ``fallback`` integrators (method, rtol, atol) to retry a chunk with when ``method`` fails in
    it; ``landing`` [s]: the first seconds (a touch-down from zero sinkage) are integrated with ``fallback``
    first; ``carry_jacobian``: each chunk's stiff solver starts from the last Jacobian of the chunk before
    (:class:`mbs.simulate.JacobianCache`); ``carry_step``: and from the step size the chunk before had settled on
    (instead of a fresh start with scipy's initial step, two short order-1 steps of about 0.01 s in each chunk);
    ``batched_loads``: contacts of a Jacobian's columns and of the output samples in one call
    (:meth:`rovers.coupling.RoverCoupling.many`). The three False: the reference path.
    ``min_mean_step`` [s]: a chunk whose accepted steps average less than this has stalled; it fails (the next
    integrator of ``fallback`` retries it; after the last the run stops ``failed``) instead of grinding on.
    ``rate_time`` [s]: the absolute tolerance of the speeds u (m/s, rad/s) is ``atol / rate_time``, that of the
    coordinates q (m, rad) and the extra states z ``atol`` (:meth:`state_atol`; for every integrator of the chunk,
    ``fallback`` included): a speed error of atol / rate_time moves a coordinate by atol in rate_time. The
    default 1 s holds every state to atol. A shorter one trades accuracy for speed (as a multibody code that
    error-tests the positions only): 0.01 s gives MER flat 20 s 30 % fewer right-hand sides, and 2-5 times the
    error against an rtol 1e-6 run (chassis travel 0.14 mm instead of 0.055 mm, slip 2.3e-4 instead of 1.4e-5,
    wheel loads 3.6 % instead of 1.2 %; benchmarks/bench_rover_tolerances.py, docs/rovers.md).
    ``newton_tol``: the tolerance of BDF's Newton convergence test (:func:`mbs.simulate.simulate`), 0.1 instead of
    scipy's 0.03 at rtol 1e-3 (None: scipy's). 0.1 is the default coefficient of CVODE's test (``nlscoef``; CVODE
    scales it by its error constant, so it is the same number, not the same test). MER flat 20 s takes 568
    solver evaluations instead of 631 and 20 Jacobians instead of 27; the travel is the same to 2e-5 of it. It is
    no gain everywhere: over 15 other 10 s runs (MER, RCL-E, Scarecrow; flat on three soils, the obstacle, the
    driveaway) 7.5 % fewer right-hand sides in all, but more in 4 of them, at most 12 % (docs/rovers.md).

    Examples
    --------
    >>> Integration().method, Integration(chunk=0.25).chunk, Integration().fallback
    ('BDF', 0.25, (('LSODA', 0.0001, 1e-06),))
    """

    method: str = "BDF"
    rtol: float = 1e-3
    atol: float = 1e-5
    max_step: float = 0.25
    chunk: float = 1.0
    dt_out: float = 0.05
    fallback: tuple = (("LSODA", 1e-4, 1e-6),)
    landing: float = 0.0
    carry_jacobian: bool = True
    carry_step: bool = True
    batched_loads: bool = True
    min_mean_step: float = 5e-5
    rate_time: float = 1.0
    newton_tol: float | None = 0.1

    def __post_init__(self):
        if not (math.isfinite(self.rate_time) and self.rate_time > 0):
            raise ValueError(f"Integration.rate_time must be a finite time > 0 s, got {self.rate_time!r}")
        if self.newton_tol is not None and not 0.0 < self.newton_tol < 1.0:
            raise ValueError(f"Integration.newton_tol must be in (0, 1) (the Newton test's tolerance, in units of the "
                             f"error test's) or None, got {self.newton_tol!r}")

    def state_atol(self, atol: float, n_q: int, n_u: int, n_z: int) -> np.ndarray:
        """The absolute tolerance of each state of y = [q, u, z]: ``atol`` for q and z, ``atol / rate_time`` for u.

        Examples
        --------
        >>> Integration(rate_time=0.01).state_atol(1e-5, 2, 1, 1).tolist()
        [1e-05, 1e-05, 0.001, 1e-05]
        """
        tolerance = np.full(n_q + n_u + n_z, float(atol))
        tolerance[n_q:n_q + n_u] = atol / self.rate_time
        return tolerance


@dataclass(frozen=True)
class Scenario:
    """One scenario run as data.

    Attributes
    ----------
    name : str
        The scenario (``flat``, ``slope``, ...).
    duration : float
        Simulated time [s].
    ground : Ground
    gravity : ConstantGravity, SlopeTiltIn or TiltTable
        ``gravity(t)`` [m/s^2] in the world (= terrain) frame, evaluated at the start of each chunk;
        ``gravity.angle(t)`` the slope.
    start : str
        Initial pose: ``"pressed in"`` (soft soil: each wheel at its static sinkage), ``"touching"`` (rigid
        ground: the rest pose, wheels on the surface), ``"deflected"`` (passive swing: the suspension deflected
        by ``swing_angle``).
    drive : rovers.drive.DriveParameters or None
    command : rovers.drive.DriveCommand or None
        None: free wheels (no motor torque).
    ramp : Ramp or None
        Factor on the command (None: the full command from t = 0).
    drive_start : float or None
        When the drive command starts [s] (the end of settling); None without a drive.
    evaluate_from : float or None
        Start [s] of the phase the verdict judges: driving on the full slope (slope), driving (flat, driveaway,
        hard ground, obstacle); None: the scenario has its own verdict (tilt table, passive swing).
    stops : rovers.stop_rules.StopRules
    reports : tuple of str
        Summary blocks of :data:`REPORTS` (:func:`rovers.verdicts.finish`).
    integration : Integration
    fixed_base : bool
        The chassis held fixed (passive swing).
    swing_angle : float
        Deflection [rad] of the suspension joints (``start == "deflected"``).
    max_wall_time : float or None
        Wall-clock budget [s] of the run.

    Examples
    --------
    >>> from rovers.config import ScenarioConfig
    >>> from rovers.scenario_setup import scenario_for
    >>> s = scenario_for(ScenarioConfig(rover="mer", scenario="flat", soil="dry_sand", gravity=3.71, duration=5.0))
    >>> s.name, s.ground.kind, s.start, s.drive_start, s.evaluate_from, s.reports
    ('flat', 'soft soil', 'pressed in', 1.0, 1.0, ('motion', 'settled loads'))
    """

    name: str
    duration: float
    ground: Ground
    gravity: object
    start: str
    drive: object = None
    command: object = None
    ramp: Ramp | None = None
    drive_start: float | None = None
    evaluate_from: float | None = None
    stops: StopRules = StopRules()
    reports: tuple = ()
    integration: Integration = Integration()
    fixed_base: bool = False
    swing_angle: float = 0.0
    max_wall_time: float | None = None
