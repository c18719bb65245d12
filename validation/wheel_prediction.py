r"""How a :class:`validation.wheel_model.WheelModel` predicts the measured channels, row by row.

1. **Rows of their own soil.** Effects that make a scalar soil parameter of terra (c, phi, K, a_0, a_1, the
   shear radius) a function of a covariate give each row its own value; all rows are still solved in one
   batch (:mod:`validation.row_soil`), or, where terra refuses per-row arrays (and for the shear radius, which
   does not broadcast through terra's force sums), one call per distinct soil.
2. **Pressure–sinkage law** per row (:class:`validation.steady_rows.PressureLaw`): Bekker's Eq. (1) at the wheel
   width with the per-row exponent and modulus factor of the effects; with a declared velocity, the
   steady-rolling rate term of Eq. (22); in a rut (declared pass index), Wong's reloading line.
3. **Passes.** With a declared pass index, pass i_p runs in the rut left by i_p - 1 earlier passes of the same
   wheel at the same load and slip: after each pass the largest depth z_u = z_s + z_0, its pressure p_u and
   the unloading slope k_u = k_0 + A_u z_u (terra.multipass) give the next rut z_s = z_u - p_u / k_u. The
   sinkage reported for pass i_p is its depth below the original surface, z_s + z_0.
4. **Fixed points.** An effect that sets the exit angle from the sinkage, and the rate term that needs the
   entry angle, are iterated (two updates after the first solve).
5. **Outputs**: drawbar pull, torque, sinkage of terra's steady state; with a declared slip angle the side
   force of :func:`terra.lateral.lateral_force` at the load-carrying entry angle; then each effect's output
   changes (offsets, front bulldozing). Rows terra cannot carry are NaN and reported (``carried``).

Symbols
-------
=========  ================  ===========================================================  =========
symbol     Python name       meaning                                                      SI unit
=========  ================  ===========================================================  =========
i_p        ``pass_index``    pass number (1 = fresh soil)                                 -
z_0        ``sinkage``       sinkage below the surface the wheel enters                   m
z_s        ``z_s``           rut depth left by the earlier passes                         m
z_u, p_u   ``z_u, p_u``      largest depth reached and its pressure                       m, Pa
k_u        ``k_u``           unloading slope k_0 + A_u z_u                                Pa/m
theta_1/2  ``entry/exit``    entry and exit angle                                         rad
=========  ================  ===========================================================  =========
"""
from __future__ import annotations

import dataclasses

import numpy as np

import terra
from terra.lateral import LateralSoil, lateral_force
from terra.multipass import rut_depth
from validation.row_soil import ROW_PARAMETERS, row_soil, subset_soil
from validation.steady_rows import PressureLaw, solve_rows

#: fixed-point updates of the exit angle / rate term after the first solve
FIXED_POINT_UPDATES = 2
#: further secant steps of the rate term's entry-angle fixed point
RATE_SECANT_STEPS = 3
#: largest |slip angle| passed to terra.lateral (its domain is the open interval (-pi/2, pi/2))
MAX_SLIP_ANGLE = 1.5


@dataclasses.dataclass(frozen=True)
class RowPrediction:
    """Predicted channels of every row; rows the soil cannot carry are NaN.

    Attributes
    ----------
    outputs : dict of str -> ndarray, shape (N,)
        drawbar_pull, torque, sinkage, lateral_force (NaN where not carried).
    carried : ndarray of bool, shape (N,)
    overload : ndarray, shape (N,)
        W / F_cap of the rows not carried (their load over the largest load the soil carries), 0 elsewhere.

    Examples
    --------
    >>> p = RowPrediction(outputs={"sinkage": np.array([0.01, np.nan])}, carried=np.array([True, False]),
    ...                   overload=np.array([0.0, 2.0]))
    >>> p.carried.tolist()
    [True, False]
    """

    outputs: dict
    carried: np.ndarray
    overload: np.ndarray


@dataclasses.dataclass(frozen=True)
class _Rows:
    """What terra needs for a set of rows: the soil, the wheel, the pressure law (per-row arrays sliced together)."""

    soil: object
    wheel: object
    law: PressureLaw

    def subset(self, index) -> "_Rows":
        return _Rows(subset_soil(self.soil, index), self.wheel, self.law.subset(index))


CHANNEL_NAMES = ("drawbar_pull", "torque", "sinkage", "lateral_force")


def predict_rows(model, values: dict, columns: dict) -> RowPrediction:
    """Every channel at every row (see the module docstring); rows terra cannot carry are NaN.

    A parameter value may be an array (one value per row, shape (N,)): the batched Jacobian of
    :mod:`validation.fitting` evaluates several parameter vectors in one call this way.

    Examples
    --------
    >>> from validation.wheel_model import WheelModel
    >>> m = WheelModel(terra.wheels.MER, terra.soils.get("dry_sand"), fixed={}, fitted=())
    >>> p = predict_rows(m, m.start_values(), {"slip": np.array([0.2, 0.2]), "normal_load": np.array([60.0, 1e6])})
    >>> p.carried.tolist(), bool(np.isnan(p.outputs["sinkage"][1])), bool(p.overload[1] > 1)
    ([True, False], True, True)
    """
    v = dict(values)
    N = len(columns["slip"])
    per_row = {k: np.broadcast_to(np.asarray(a, dtype=float), (N,)) for k, a in v.items() if np.ndim(a) > 0}
    for e in model.effects:
        per_row.update({k: np.broadcast_to(np.asarray(a, dtype=float), (N,)) for k, a in
                        e.pointwise(v, columns).items()})
    # a per-row shear radius does not broadcast through terra's force sums (r_s multiplies (N,) and (N, n)
    # arrays alike): one call per distinct radius
    if per_row and "shear_height" not in per_row:
        try:
            return RowPrediction(*_predict_group(model, v, columns, per_row))
        except (TypeError, ValueError):
            # terra refused per-row arrays somewhere (a math function: TypeError; a scalar max or if: ValueError):
            # one call per soil (which raises a genuine bad value itself)
            pass
    return _predict_by_soil(model, v, columns, per_row, N)


def _predict_by_soil(model, v, columns, per_row, N) -> RowPrediction:
    """One terra call per distinct per-row soil (the reference path of the batched one)."""
    out = {c: np.full(N, np.nan) for c in CHANNEL_NAMES}
    carried, overload = np.zeros(N, dtype=bool), np.zeros(N)
    groups = [(np.arange(N), {})]
    if per_row:
        names = sorted(per_row)
        table = np.column_stack([per_row[k] for k in names])
        uniq, inverse = np.unique(table, axis=0, return_inverse=True)
        inverse = np.asarray(inverse).reshape(-1)
        groups = [(np.flatnonzero(inverse == g), {k: float(uniq[g, j]) for j, k in enumerate(names)})
                  for g in range(len(uniq))]
    for idx, scalars in groups:
        sub = {k: np.asarray(x)[idx] for k, x in columns.items()}
        o, ok, ovl = _predict_group(model, dict(v, **scalars), sub, {})
        for c in out:
            out[c][idx] = o[c]
        carried[idx], overload[idx] = ok, ovl
    return RowPrediction(outputs=out, carried=carried, overload=overload)


def _rows(model, v, sub, per_row) -> _Rows:
    """Soil, wheel and pressure law of the rows ``sub`` (``per_row``: arrays of the rows' own values)."""
    M = len(sub["slip"])
    scalar = {k: (float(np.mean(a)) if np.ndim(a) else float(a)) for k, a in v.items()
              if k in ("k_eq", "n") + ROW_PARAMETERS}
    soil = terra.Soil(k_c=0.0, k_phi=scalar["k_eq"], n=scalar["n"], c=scalar["c"], phi=scalar["phi"], K=scalar["K"],
                      a_0=scalar["a_0"], a_1=min(scalar["a_1"], scalar["a_0"]))
    soil = row_soil(soil, {k: a for k, a in per_row.items() if k in ROW_PARAMETERS})
    wheel = model.wheel
    for e in model.effects:
        wheel = e.modify_wheel(v, wheel)
    if "shear_height" in v:
        # a dependence of the shear radius: the extra shear height of this group's rows
        wheel = dataclasses.replace(wheel, grouser_height=wheel.grouser_height + float(v["shear_height"]))
    n_pt = (np.asarray(per_row["n"], dtype=float)[:, None] if "n" in per_row else np.full((M, 1), scalar["n"]))
    factor = np.ones((M, 1))
    for e in model.effects:
        n_pt, factor = e.pressure_sinkage(v, sub, n_pt, factor)
    k_eq = np.asarray(per_row["k_eq"], dtype=float)[:, None] if "k_eq" in per_row else scalar["k_eq"]
    rate = (model.declared.rate or any(e.rate_law for e in model.effects)) and "velocity" in sub
    law = PressureLaw(k_eq=k_eq, n=n_pt, factor=factor, eta_v=float(v.get("eta_v", 0.0)) if rate else 0.0,
                      velocity=np.asarray(sub["velocity"], dtype=float)[:, None] if rate else None,
                      radius=model.wheel.radius)
    return _Rows(soil, wheel, law)


def _predict_group(model, v, sub, per_row):
    """Outputs, carried mask and overload of the rows ``sub``, pass after pass."""
    M = len(sub["slip"])
    ctx = _rows(model, v, sub, per_row)
    loading = model.declared.repetitive if "pass_index" in sub else None
    passes = np.ones(M) if loading is None else np.maximum(np.round(np.asarray(sub["pass_index"], float)), 1.0)
    out = {c: np.full(M, np.nan) for c in CHANNEL_NAMES}
    alive, overload = np.ones(M, dtype=bool), np.zeros(M)
    z_s, z_u, p_u = np.zeros((M, 1)), np.zeros((M, 1)), np.zeros((M, 1))
    for p in range(1, int(passes.max()) + 1):
        rows = np.flatnonzero(alive & (passes >= p))
        if not rows.size:
            break
        ctx_p = ctx.subset(rows)
        if p > 1:
            rut = (z_s[rows], z_u[rows], p_u[rows], loading.unloading_stiffness(z_u[rows]))
            ctx_p = dataclasses.replace(ctx_p, law=dataclasses.replace(ctx_p.law, rut=rut))
        ok, ovl, state, ctx_ok = _solve(model, ctx_p, sub["normal_load"][rows], sub["slip"][rows], v)
        alive[rows[~ok]], overload[rows[~ok]] = False, ovl[~ok]
        done = rows[ok]
        if not done.size:
            continue
        last = passes[done] == p
        if last.any():
            sel = {k: np.asarray(x)[done[last]] for k, x in sub.items()}
            o = _outputs(model, v, sel, ctx_ok.subset(np.flatnonzero(last)), _pick(state, last))
            # the sinkage of pass i_p below the original surface: rut depth plus the sinkage into the rut
            o["sinkage"] = o["sinkage"] + z_s[done[last], 0]
            for c in out:
                out[c][done[last]] = o[c]
        if loading is not None:
            z_e = np.asarray(state.sinkage, dtype=float)[:, None]
            depth, p_bottom = z_s[done] + z_e, ctx_ok.law(z_e)
            p_u[done] = np.where(depth > z_u[done], p_bottom, p_u[done])
            z_u[done] = np.maximum(depth, z_u[done])
            # terra.multipass: the rut left behind, z_s = z_u - p_u / k_u with k_u = k_0 + A_u z_u
            z_s[done] = rut_depth(z_u[done], p_u[done], loading.unloading_stiffness(z_u[done]))
    carried = ~np.isnan(out["sinkage"])
    return out, carried, np.where(carried, 0.0, np.maximum(overload, 1.0))


def _solve(model, ctx, load, slip, v):
    """Steady state with the exit-angle and rate fixed points; (carried, overload, state, rows carried).

    The rate term needs the entry angle it acts at: theta_1* = G(theta_1*), with G the entry angle solved with
    the rate term at theta_1*. G decreases with theta_1* (a deeper entry, a faster sinkage, a stiffer soil), so
    the root is one; after the solve without the rate term (x_0) and two plain updates, secant steps on
    G(x) - x converge it (``RATE_SECANT_STEPS``). The exit angle is updated alongside.
    """
    m = len(slip)
    carried, overload, theta_2 = np.ones(m, dtype=bool), np.zeros(m), np.zeros(m)
    exit_effects = [e for e in model.effects if e.sets_exit_angle]
    rate = ctx.law.eta_v > 0.0
    updates = FIXED_POINT_UPDATES + (RATE_SECANT_STEPS if rate else 0) if (exit_effects or rate) else 0
    active = np.arange(m)
    # first solve without the rate term (it needs an entry angle)
    ctx = dataclasses.replace(ctx, law=dataclasses.replace(ctx.law, theta_1=None))
    state, history = None, []           # (x, G(x)) of the rate fixed point, per active row
    for k in range(updates + 1):
        rs = solve_rows(ctx.wheel, ctx.soil, load[active], slip[active], theta_2[active], ctx.law)
        if not rs.carried.all():
            lost = active[~rs.carried]
            carried[lost], overload[lost] = False, rs.overload[~rs.carried]
            keep = np.flatnonzero(rs.carried)
            active, ctx = active[keep], ctx.subset(keep)
            history = [(x[keep], g[keep]) for x, g in history]
        state = rs.state
        if state is None or k == updates:
            break
        for e in exit_effects:
            theta_2[active] = e.exit_angle(v, ctx.wheel, state)
        if rate:
            x = ctx.law.theta_1[:, 0] if ctx.law.theta_1 is not None else None
            G = np.asarray(state.entry_angle, dtype=float)
            if x is not None:
                history = (history + [(x, G)])[-2:]
            x_next = G if len(history) < 2 or k < FIXED_POINT_UPDATES else _secant(history)
            ctx = dataclasses.replace(ctx, law=dataclasses.replace(ctx.law, theta_1=x_next[:, None]))
    return carried, overload, state, ctx


def _secant(history):
    """Secant step on F(x) = G(x) - x from the last two (x, G(x)) pairs, kept inside them (per row)."""
    (x0, g0), (x1, g1) = history
    f0, f1 = g0 - x0, g1 - x1
    denom = f1 - f0
    safe = np.abs(denom) > 1e-15
    x2 = np.where(safe, x1 - f1 * (x1 - x0) / np.where(safe, denom, 1.0), g1)
    return np.clip(x2, 1e-6, np.pi / 2)


def _pick(state, mask):
    """The rows ``mask`` of a terra.SteadyState (array fields)."""
    fields = {f.name: (np.asarray(getattr(state, f.name))[mask] if np.ndim(getattr(state, f.name)) else
                       getattr(state, f.name)) for f in dataclasses.fields(state)}
    return dataclasses.replace(state, **fields)


def _outputs(model, v, sub, ctx, state):
    """Channels of carried rows: terra's steady state, the declared side force, then the effects."""
    M = len(sub["slip"])
    out = {"drawbar_pull": np.asarray(state.drawbar_pull, dtype=float) * np.ones(M),
           "torque": np.asarray(state.torque, dtype=float) * np.ones(M),
           "sinkage": np.asarray(state.sinkage, dtype=float) * np.ones(M), "lateral_force": np.zeros(M)}
    if model.declared.lateral and "slip_angle" in sub:
        beta = np.clip(np.asarray(sub["slip_angle"], dtype=float), -MAX_SLIP_ANGLE, MAX_SLIP_ANGLE)
        # Ishigami et al. (2007), terra.lateral: side force at the load-carrying entry angle
        f = lateral_force(ctx.wheel, ctx.soil, LateralSoil(K_y=v["K_y"], unit_weight=v["unit_weight"]),
                          np.asarray(state.entry_angle, dtype=float), np.asarray(state.slip, dtype=float), beta,
                          exit_angle=np.asarray(state.exit_angle, dtype=float), pressure=ctx.law.hook())
        out["lateral_force"] = np.asarray(f.lateral_force, dtype=float) * np.ones(M)
    for e in model.effects:
        out = e.modify_outputs(v, sub, ctx.wheel, state, out, soil=ctx.soil, law=ctx.law.hook())
    return out
