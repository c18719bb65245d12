"""Parameter sweeps of the rover scenarios on any ``concurrent.futures.Executor``.

A sweep is many independent scenario runs; each is one task submitted to an executor: a
``ProcessPoolExecutor`` by default (``workers`` processes), a ``ThreadPoolExecutor``, or a dask distributed
``Client`` (anything with ``get_executor()``, which returns dask's ``concurrent.futures`` executor), so the
same sweep runs on a laptop or a cluster. dask is an optional dependency (``pip install rovermob[dask]``).

A slope counts as *climbed* only when its run says so: the summary's ``climbed`` is True
(:func:`rovers.verdicts.climb_verdict`: the run reached the end, at least ``MIN_CLIMB_TIME`` s on the full slope,
and the chassis advanced uphill by at least ``CLIMB_FRACTION`` of the commanded travel v_cmd T_climb there, a
travel efficiency 1 - s_eff >= 0.2). A run too short to reach its climbing phase is *not evaluated*
(``climbed`` None): it never counts towards the highest slope climbed.

Symbol table
------------
=========  ====================  ==========================================  =====
symbol     Python name           meaning                                     unit
=========  ====================  ==========================================  =====
alpha_k    ``angles``            slope angles of the sweep                   rad
s_k        ``mean_slip``         mean wheel slip of run k (second half)      1
d_k        ``distance``          chassis travel of run k                     m
alpha_max  ``highest_climbed``   highest slope climbed                       rad
=========  ====================  ==========================================  =====
"""
from __future__ import annotations

import concurrent.futures as cf
import math
import multiprocessing
import os
from dataclasses import dataclass

import numpy as np

from rovers.config import ScenarioConfig
from rovers.outdir import staged_directory
from rovers.outputs import write_outputs
from rovers.result import summary
from rovers.simulation import simulate_scenario
from rovers.verdicts import CLIMB_FRACTION, MIN_CLIMB_TIME, climb_verdict

__all__ = ["CLIMB_FRACTION", "MIN_CLIMB_TIME", "MAX_SWEEP_RUNS", "parse_angles", "run_dir_name", "SweepResult",
           "slope_sweep", "run_summary", "as_executor"]

#: the most runs one sweep may start (each is a full scenario run); checked before anything is allocated
MAX_SWEEP_RUNS = 1000
#: decimals of a degree kept in run folder names; angles closer than this are refused as duplicates
_NAME_DECIMALS = 9


def parse_angles(text: str) -> np.ndarray:
    """Angles in degrees from ``START:STOP:STEP`` (STOP included) or a comma list; each in [0, 90).

    At most :data:`MAX_SWEEP_RUNS` angles (counted before any array is made), no angle twice (to
    1e-9 deg, the precision of the run folder names, see :func:`run_dir_name`). Range values are rounded to
    12 significant digits, so ``0:0.3:0.1`` gives 0.3, not 0.30000000000000004.

    Examples
    --------
    >>> parse_angles("0:30:7.5").tolist()
    [0.0, 7.5, 15.0, 22.5, 30.0]
    >>> parse_angles("5,10").tolist()
    [5.0, 10.0]
    >>> parse_angles("0:30:0.0001")
    Traceback (most recent call last):
    ...
    ValueError: --angles '0:30:0.0001' gives 300001 runs; a sweep is capped at 1000 runs (MAX_SWEEP_RUNS): use a
    larger step or a shorter range
    >>> parse_angles("5,5.0")
    Traceback (most recent call last):
    ...
    ValueError: --angles '5,5.0' lists the angle 5 deg twice
    """
    try:
        if ":" in text:
            start, stop, step = (float(v) for v in text.split(":"))
            if not all(math.isfinite(v) for v in (start, stop, step)):
                raise ValueError("START, STOP and STEP must be finite numbers")
            if not step > 0.0:
                raise ValueError(f"angle step must be > 0 deg, got {step!r}")
            count = (stop - start) / step + 1e-9
            if not count < MAX_SWEEP_RUNS:  # also an overflow to inf
                raise OverflowError(f"{count + 1:.6g}")
            n = math.floor(count) + 1
            if n < 1:
                raise ValueError(f"empty angle range {text!r}")
            angles = np.array([float(f"{start + step * k:.12g}") for k in range(n)])
        else:
            cells = text.split(",")
            if len(cells) > MAX_SWEEP_RUNS:
                raise OverflowError(len(cells))
            angles = np.array([float(v) for v in cells])
    except OverflowError as exc:
        raise ValueError(f"--angles {text!r} gives {exc.args[0]} runs; a sweep is capped at {MAX_SWEEP_RUNS} runs "
                         "(MAX_SWEEP_RUNS): use a larger step or a shorter range") from None
    except ValueError as exc:
        raise ValueError(f"angles must be START:STOP:STEP or a comma list in degrees, got {text!r} ({exc})") \
            from None
    if not np.all((angles >= 0.0) & (angles < 90.0)):
        raise ValueError(f"every slope angle must lie in [0, 90) deg, got {angles.tolist()}")
    names = [run_dir_name(math.radians(a)) for a in angles]
    for k, name in enumerate(names):
        if name in names[:k]:
            raise ValueError(f"--angles {text!r} lists the angle {angles[k]:g} deg twice")
    return angles


def run_dir_name(angle: float) -> str:
    """The run folder name of a slope angle [rad]: unique and lossless to 1e-9 deg, sorted as the angles are.

    Two decimals at least (``slope_05.00``), more when the angle has them (``slope_05.001``).

    Examples
    --------
    >>> [run_dir_name(math.radians(a)) for a in (5.0, 5.001, 5.002, 7.5, 30.0, 0.123456789)]
    ['slope_05.00', 'slope_05.001', 'slope_05.002', 'slope_07.50', 'slope_30.00', 'slope_00.123456789']
    """
    deg = round(math.degrees(angle), _NAME_DECIMALS)
    whole, _, frac = f"{deg:.{_NAME_DECIMALS}f}".partition(".")
    return f"slope_{int(whole):02d}.{frac.rstrip('0').ljust(2, '0')}"


def run_summary(config: ScenarioConfig, out_dir: str | None = None) -> dict:
    """Run one scenario (in a worker) and return its summary dict; with ``out_dir`` also write its files.

    The files are ``summary.json`` and ``timeseries.csv`` (no plots, no animation: a sweep has many runs).

    Examples
    --------
    Any scenario will do; a 0.2 s passive swing is quick:

    >>> import tempfile
    >>> cfg = ScenarioConfig(rover="mer", scenario="passive-swing", soil="none", gravity=3.71, duration=0.2)
    >>> s = run_summary(cfg)
    >>> s["status"], s["scenario"], s["sim_time_s"], s["energy_drift_rel"] < 1e-6
    ('completed', 'passive-swing', 0.2, True)
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     written = run_summary(cfg, os.path.join(tmp, "run"))
    ...     files = sorted(os.listdir(os.path.join(tmp, "run")))
    >>> files, written["status"]
    (['summary.json', 'timeseries.csv'], 'completed')
    """
    result = simulate_scenario(config, progress=None)
    if out_dir is not None:
        with staged_directory(out_dir) as stage:  # the run folder appears complete or not at all
            return write_outputs(result, stage, plots=False, animation=False)
    return summary(result)


@dataclass(frozen=True)
class SweepResult:
    """A slope sweep.

    Attributes
    ----------
    angles : ndarray, shape (n,)
        Slope angles [rad].
    mean_slip, distance : ndarray, shape (n,)
        Mean wheel slip [-] and chassis travel [m] of each run.
    climbed : ndarray of bool, shape (n,)
        The run's climb verdict was True (False where it was False or not evaluated).
    status : tuple of str, length n
    highest_climbed : float or None
        The highest angle [rad] climbed, None if none was.
    summaries : tuple of dict
        The full summary of each run.
    evaluated : ndarray of bool, shape (n,)
        The run's climb verdict was evaluated (True or False, not None); default all.

    Examples
    --------
    Normally made by :func:`slope_sweep`; by hand:

    >>> r = SweepResult(np.radians([0.0, 10.0, 20.0]), np.array([0.05, 0.3, 0.95]), np.array([0.45, 0.3, 0.02]),
    ...                 np.array([True, True, False]), ("completed",) * 3, math.radians(10.0), ({}, {}, {}))
    >>> r
    SweepResult(3 slopes, highest climbed 10 deg)
    >>> np.degrees(r.angles[~r.climbed]).tolist(), bool(r.evaluated.all())
    ([20.0], True)
    """

    angles: np.ndarray
    mean_slip: np.ndarray
    distance: np.ndarray
    climbed: np.ndarray
    status: tuple
    highest_climbed: float | None
    summaries: tuple
    evaluated: np.ndarray | None = None

    def __post_init__(self):
        if self.evaluated is None:
            object.__setattr__(self, "evaluated", np.ones(len(self.angles), dtype=bool))

    def __repr__(self):
        best = "none" if self.highest_climbed is None else f"{math.degrees(self.highest_climbed):.3g} deg"
        skipped = int(np.sum(~self.evaluated))
        return (f"SweepResult({self.angles.size} slopes, highest climbed {best}"
                + (f", {skipped} not evaluated)" if skipped else ")"))


def as_executor(executor) -> cf.Executor:
    """A ``concurrent.futures.Executor`` from an executor or a dask distributed ``Client``.

    Examples
    --------
    An executor passes through; a dask ``Client`` (here a stand-in with its ``get_executor``) gives its executor:

    >>> with cf.ThreadPoolExecutor(max_workers=1) as pool:
    ...     same = as_executor(pool) is pool
    ...     class FakeClient:
    ...         def get_executor(self):
    ...             return pool
    ...     via_client = as_executor(FakeClient()) is pool
    >>> same, via_client
    (True, True)
    >>> as_executor(4)
    Traceback (most recent call last):
        ...
    TypeError: executor must be a concurrent.futures.Executor or a dask Client, got <class 'int'>
    """
    if isinstance(executor, cf.Executor):
        return executor
    if hasattr(executor, "get_executor"):  # dask.distributed.Client
        return executor.get_executor()
    raise TypeError(f"executor must be a concurrent.futures.Executor or a dask Client, got {type(executor)!r}")


def slope_sweep(base: ScenarioConfig, angles, executor=None, workers: int | None = None,
                out_dir: str | None = None, progress=None, runner=None) -> SweepResult:
    """Run ``base`` (scenario ``slope``) at each slope angle [rad] of ``angles``, in parallel.

    Parameters
    ----------
    base : ScenarioConfig
        Scenario ``slope``; its ``slope`` is replaced by each angle.
    angles : array_like of float
        Slope angles [rad], each in [0, pi/2).
    executor : concurrent.futures.Executor or dask Client, optional
        Where the runs go; default a new ``ProcessPoolExecutor(workers)`` with the ``spawn`` start method
        (closed afterwards).
    workers : int, optional
        Processes of the default executor (default: the CPU count), >= 1.
    out_dir : str, optional
        Write each run's summary and timeseries to ``out_dir/slope_<deg>`` as well.
    progress : file-like, optional
        One line per finished run.
    runner : callable ``(config, out_dir) -> summary dict``, optional
        What each task runs (default :func:`run_summary`); must be picklable for process pools.

    Returns
    -------
    SweepResult

    Examples
    --------
    A real sweep runs 10 s of simulation per angle; here a stand-in ``runner`` returns the summary a run would,
    with the travel efficiency 1 - s falling linearly to 0 at 0.5 rad (28.6 deg) and its climb verdict
    (:func:`rovers.verdicts.climb_verdict`: at least ``CLIMB_FRACTION`` = 0.2 of the commanded travel, i.e. up to
    0.4 rad, 22.9 deg); the run at 1 deg is too short (0.5 s on the full slope: not evaluated) and does not count:

    >>> from rovers.verdicts import climb_verdict
    >>> def runner(config, out_dir):
    ...     slip, climb_time = config.slope / 0.5, 0.5 if round(math.degrees(config.slope)) == 1 else 8.0
    ...     uphill = config.speed * climb_time * (1.0 - slip)
    ...     return {"status": "completed", "mean_slip": slip, "distance_m": 0.0, "climb_time_s": climb_time,
    ...             "uphill_distance_m": uphill, "climbed": climb_verdict("completed", climb_time, uphill, 0.05)[0]}
    >>> base = ScenarioConfig(rover="mer", scenario="slope", soil="dry_sand", gravity=3.71, duration=10.0)
    >>> with cf.ThreadPoolExecutor(max_workers=2) as pool:
    ...     r = slope_sweep(base, np.radians([0.0, 1.0, 10.0, 20.0, 25.0]), executor=pool, runner=runner)
    >>> r
    SweepResult(5 slopes, highest climbed 20 deg, 1 not evaluated)
    >>> r.climbed.tolist(), r.evaluated.tolist(), np.round(r.mean_slip, 3).tolist()
    ([True, False, True, True, False], [True, False, True, True, True], [0.0, 0.035, 0.349, 0.698, 0.873])

    Only a ``slope`` scenario can be swept:

    >>> slope_sweep(base.with_(scenario="flat"), [0.0], runner=runner)
    Traceback (most recent call last):
        ...
    ValueError: slope_sweep needs a 'slope' scenario config, got 'flat'
    """
    if base.scenario != "slope":
        raise ValueError(f"slope_sweep needs a 'slope' scenario config, got {base.scenario!r}")
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers!r}")
    configs = [base.with_(slope=float(a)) for a in np.atleast_1d(np.asarray(angles, dtype=float))]
    if len(configs) > MAX_SWEEP_RUNS:
        raise ValueError(f"a sweep of {len(configs)} angles is over the cap of {MAX_SWEEP_RUNS} runs (MAX_SWEEP_RUNS)")
    names = [run_dir_name(c.slope) for c in configs]
    if len(set(names)) < len(names):
        raise ValueError(f"slope angles must differ by more than 1e-{_NAME_DECIMALS} deg (one run folder each), got "
                         f"{[math.degrees(c.slope) for c in configs]}")
    dirs = [None if out_dir is None else os.path.join(out_dir, name) for name in names]
    runner = run_summary if runner is None else runner
    owned = executor is None
    # spawn, not fork: a forked child of a process with BLAS threads can deadlock
    pool = cf.ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) \
        if owned else as_executor(executor)
    interrupted, futures = False, {}
    try:
        futures = {pool.submit(runner, c, d): k for k, (c, d) in enumerate(zip(configs, dirs))}
        summaries = [None] * len(configs)
        for fut in cf.as_completed(futures):
            k = futures[fut]
            summaries[k] = fut.result()
            if progress is not None:
                s = summaries[k]
                print(f"slope {math.degrees(configs[k].slope):6.2f} deg: {s['status']}, "
                      f"mean slip {s['mean_slip']}", file=progress, flush=True)
    except KeyboardInterrupt:
        interrupted = True
        for fut in futures:
            fut.cancel()
        raise
    finally:
        if owned:
            _shutdown(pool, now=interrupted)
    return _collect(base, configs, summaries)


def _shutdown(pool: cf.ProcessPoolExecutor, now: bool) -> None:
    """Shut the sweep's own pool down; after a Ctrl-C without waiting, its workers stopped (their runs are lost)."""
    if not now:
        pool.shutdown()
        return
    workers = list(getattr(pool, "_processes", {}).values())  # no public handle on the worker processes
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in workers:
        proc.terminate()
    for proc in workers:
        proc.join(timeout=5.0)


def _collect(base, configs, summaries) -> SweepResult:
    """The sweep's result from the runs' summaries: a slope is climbed only where its summary's ``climbed`` is
    True; None is not evaluated."""
    angles = np.array([c.slope for c in configs])
    slip = np.array([np.nan if s.get("climb_mean_slip", s["mean_slip"]) is None
                     else s.get("climb_mean_slip", s["mean_slip"]) for s in summaries], dtype=float)
    uphill = np.array([np.nan if s.get("uphill_distance_m", s["distance_m"]) is None
                       else s.get("uphill_distance_m", s["distance_m"]) for s in summaries], dtype=float)
    # a run's own climb verdict; a summary without one (a stand-in runner) gets the same rule from its status,
    # climb time (default: the whole run) and uphill distance
    verdicts = [s["climbed"] if "climbed" in s else
                climb_verdict(s["status"], s.get("climb_time_s", base.duration), s.get("uphill_distance_m",
                                                                                     s["distance_m"]), base.speed)[0]
                for s in summaries]
    climbed = np.array([v is True for v in verdicts])
    evaluated = np.array([v is not None for v in verdicts])
    highest = float(angles[climbed].max()) if climbed.any() else None
    return SweepResult(angles, slip, uphill, climbed, tuple(s["status"] for s in summaries), highest,
                       tuple(summaries), evaluated)
