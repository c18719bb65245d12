"""Write the loop's outputs: ``loop.json`` and a self-contained ``report.html`` (plots inline).

The report shows the tables of the loop (:mod:`validation.loop_tables`: errors before and after, diagnosis, every
candidate tried), measured
against predicted channels over slip, and the held-out residuals before and after against every covariate.
"""
from __future__ import annotations

import json
import os

import numpy as np

from rovers import strict_json
from validation import html as H
from validation.loop_nulls import null_reasons
from validation.loop_tables import (diagnosis_table, effects_table, error_table, parameter_table, plates_table,
                                     steps_table)
from validation.measured import SI_UNITS

#: axis labels of the known columns, with units
LABELS = {
    "slip": "slip s [-]", "normal_load": "normal load W [N]", "drawbar_pull": "drawbar pull F_d [N]",
    "torque": "torque M [N m]", "sinkage": "sinkage z_0 [m]", "slip_angle": "slip angle beta [rad]",
    "lateral_force": "lateral force F_y [N]", "velocity": "velocity v [m/s]", "run_index": "run index [-]",
    "pass_index": "pass index [-]",
}


def label(name: str, units: dict | None = None) -> str:
    """Axis label with unit for a column name.

    Examples
    --------
    >>> label("sinkage"), label("temperature_K", {"temperature_K": "K"})
    ('sinkage z_0 [m]', 'temperature_K [K]')
    """
    if name in LABELS:
        return LABELS[name]
    unit = (units or {}).get(name, SI_UNITS.get(name, "-"))
    return f"{name} [{unit}]"


def json_ready(obj):
    """``obj`` with plain JSON types only: NaN and infinities become ``null`` (strict JSON has no NaN).

    Dicts, lists, tuples and arrays are converted element by element, numpy scalars to Python numbers, and any
    other object to its ``str``; the files are then written with ``allow_nan=False``.

    Examples
    --------
    >>> json_ready({"score": float("nan"), "p": np.float64(0.25), "n": np.int64(3), "ok": np.bool_(True),
    ...             "x": np.array([1.0, np.inf]), "steps": ({"gain": -np.inf},)})
    {'score': None, 'p': 0.25, 'n': 3, 'ok': True, 'x': [1.0, None], 'steps': [{'gain': None}]}
    >>> import json
    >>> json.dumps(json_ready([np.nan]), allow_nan=False)
    '[null]'
    """
    if isinstance(obj, dict):
        return {str(k): json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [json_ready(v) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj) if np.isfinite(obj) else None
    if obj is None or isinstance(obj, str):
        return obj
    return str(obj)


def write_loop_json(result, path) -> None:
    """Write ``result.to_json()`` to ``path`` (strict JSON: a NaN, e.g. of a step not cross-validated, is ``null``).

    Parameters
    ----------
    result : LoopResult
    path : str or path-like
        The JSON file to write (overwritten).

    Examples
    --------
    >>> import json, os, tempfile
    >>> from validation.loop import run_loop
    >>> from validation.synthetic import synthetic_data
    >>> result = run_loop(synthetic_data(n_points=8), folds=2, fitted=("phi",), max_effects=0, workers=1)
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = os.path.join(tmp, "loop.json")
    ...     write_loop_json(result, path)
    ...     with open(path, encoding="utf-8") as fh:
    ...         doc = json.load(fh)
    >>> doc["n_points"], doc["folds"], doc["channels"], doc["effects_added"]
    (8, 2, ['drawbar_pull', 'torque', 'sinkage'], [])
    """
    doc = result.to_json()
    # every null with its specific reason (validation.loop_nulls) under null_reasons
    strict_json.write_json(path, json_ready(doc), indent=1, reasons=null_reasons(doc, strict=False))


def curves_figure(result, channel: str) -> str:
    """Measured vs predicted over slip: data, held-out predictions, and model curves at the median covariates.

    Parameters
    ----------
    result : LoopResult
    channel : str
        One of ``result.channels``.

    Returns
    -------
    str
        HTML ``<figure>`` with the plot inline.

    Examples
    --------
    >>> import dataclasses
    >>> from validation.loop import run_loop
    >>> from validation.synthetic import synthetic_data
    >>> d = synthetic_data(n_points=8)
    >>> d = dataclasses.replace(d, columns={k: v for k, v in d.columns.items() if k not in ("torque", "sinkage")})
    >>> result = run_loop(d, folds=2, fitted=("phi",), max_effects=0, workers=1)
    >>> s = curves_figure(result, "drawbar_pull")
    >>> s.startswith("<figure><img"), "drawbar_pull against slip" in s
    (True, True)
    """
    data = result.data
    cols = {k: np.asarray(v, dtype=float) for k, v in data.columns.items()}
    fig, axes = H.figure(1, 1, 6.4, 3.8)
    ax = axes[0, 0]
    s = cols["slip"]
    ax.plot(s, cols[channel], "ko", ms=4, label="measured")
    ax.plot(s, result.baseline.predicted[channel], "x", color="tab:red", ms=5, label="baseline, held-out")
    ax.plot(s, result.final.predicted[channel], "+", color="tab:blue", ms=6, label="final, held-out")
    grid = np.linspace(s.min(), s.max(), 60)
    line = {k: np.full(60, np.nanmedian(v)) for k, v in cols.items()}
    line["slip"] = grid
    for cv, style, name in ((result.baseline, "r--", "baseline"), (result.final, "b-", "final")):
        try:
            y = cv.model.predict(cv.fit.values, line)[channel]
            ax.plot(grid, y, style, lw=1.2, label=f"{name} model at median W = {line['normal_load'][0]:.3g} N")
        except (ValueError, RuntimeError):
            pass
    ax.set_xlabel(label("slip"))
    ax.set_ylabel(label(channel))
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return H.figure_html(fig, f"{channel} against slip: measured points (black), each point's held-out prediction "
                              "by the baseline (red x) and the final model (blue +), and both full-data models "
                              "along slip at the median load and covariates. What to see: where the baseline "
                              "curve leaves the points and whether the final model follows them.")


def residuals_figure(result, channel: str) -> str:
    """Held-out residuals before and after against every covariate.

    Parameters
    ----------
    result : LoopResult
    channel : str
        One of ``result.channels``.

    Returns
    -------
    str
        HTML ``<figure>``: one panel per covariate that varies.

    Examples
    --------
    >>> import dataclasses
    >>> from validation.loop import run_loop
    >>> from validation.synthetic import synthetic_data
    >>> d = synthetic_data(n_points=8)
    >>> d = dataclasses.replace(d, columns={k: v for k, v in d.columns.items() if k not in ("torque", "sinkage")})
    >>> result = run_loop(d, folds=2, fitted=("phi",), max_effects=0, workers=1)
    >>> s = residuals_figure(result, "drawbar_pull")
    >>> s.startswith("<figure><img"), "Held-out residual of drawbar_pull (measured - predicted, N)" in s
    (True, True)
    """
    data = result.data
    covs = [c for c in data.covariates if len(np.unique(data.columns[c][np.isfinite(data.columns[c])])) > 1]
    n = max(len(covs), 1)
    ncols = min(n, 3)
    nrows = int(np.ceil(n / ncols))
    fig, axes = H.figure(nrows, ncols, 3.3 * ncols, 2.7 * nrows)
    for k, cov in enumerate(covs):
        ax = axes[k // ncols, k % ncols]
        x = data.columns[cov]
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.plot(x, result.baseline.held_out[channel], "x", color="tab:red", ms=4, label="baseline")
        ax.plot(x, result.final.held_out[channel], "+", color="tab:blue", ms=5, label="final")
        ax.set_xlabel(label(cov, data.units))
        ax.set_ylabel(f"{channel} residual [{SI_UNITS[channel]}]", fontsize=8)
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=7)
    for k in range(len(covs), nrows * ncols):
        axes[k // ncols, k % ncols].axis("off")
    return H.figure_html(fig, f"Held-out residual of {channel} (measured - predicted, {SI_UNITS[channel]}) against "
                              "every covariate, baseline (red) and final model (blue). What to see: a trend or "
                              "offset in red that the blue points no longer show; a trend left in blue is listed "
                              "as unexplained.")


def loop_sections(result, level: int = 2) -> list:
    """The report body (list of HTML fragments), reusable inside the validation report.

    Parameters
    ----------
    result : LoopResult
    level : int
        HTML heading level of the section titles.

    Returns
    -------
    list of str

    Examples
    --------
    >>> import dataclasses
    >>> from validation.loop import run_loop
    >>> from validation.synthetic import synthetic_data
    >>> d = synthetic_data(n_points=8)
    >>> d = dataclasses.replace(d, columns={k: v for k, v in d.columns.items() if k not in ("torque", "sinkage")})
    >>> result = run_loop(d, folds=2, fitted=("phi",), max_effects=0, workers=1)
    >>> parts = loop_sections(result, level=3)
    >>> [p for p in parts if p.startswith("<h3>")]
    ['<h3>Data</h3>', '<h3>Findings</h3>', '<h3>Diagnosis</h3>', '<h3>Loop steps</h3>', '<h3>Measured vs predicted</h3>', '<h3>Residuals against covariates</h3>']
    >>> sum(p.startswith("<figure>") for p in parts)   # curves and residuals of the one channel
    2
    """
    h = f"h{level}"
    parts = [f"<{h}>Data</{h}>",
             H.paragraph(f"{result.data.source}: {result.n_points} points, channels {', '.join(result.channels)}, "
                         f"covariates {', '.join(result.data.covariates)}; {len(result.folds)}-fold "
                         f"cross-validation (same folds for every model)."),
             H.paragraph("Diagnosis rule: " + result.settings["diagnosis_rule"] + f" (alpha = {result.settings['alpha']})."),
             H.paragraph("Acceptance rule: " + result.settings["acceptance_rule"]
                         + f" (min_gain = {result.settings['min_gain']}, alpha = {result.settings['alpha']})."),
             ]
    for n in result.notes:
        parts.append(H.notice(n))
    found = ", ".join(result.effects_added) if result.effects_added else "none"
    parts += [f"<{h}>Findings</{h}>", H.paragraph(f"Effects added: {found}."),
              H.paragraph("Unexplained structure: " + (", ".join(f"{u['channel']} follows {u['covariate']}"
                                                                 for u in result.unexplained) or "none") + "."),
              effects_table(result), error_table(result),
              parameter_table(result.baseline, "Baseline parameters (full-data fit)."),
              parameter_table(result.final, "Final model parameters (full-data fit)."),
              f"<{h}>Diagnosis</{h}>",
              diagnosis_table(result.diagnoses[0], "Diagnosis of the baseline's held-out residuals."),
              diagnosis_table(result.diagnoses[-1], "Diagnosis of the final model's held-out residuals."),
              f"<{h}>Loop steps</{h}>", steps_table(result),
              f"<{h}>Measured vs predicted</{h}>"]
    parts += [curves_figure(result, c) for c in result.channels]
    parts.append(f"<{h}>Residuals against covariates</{h}>")
    parts += [residuals_figure(result, c) for c in result.channels]
    return parts


def write_loop_report(result, out_dir, plates=None) -> dict:
    """Write ``loop.json`` (with ``plates`` when given) and ``report.html`` into ``out_dir``; returns the paths.

    Parameters
    ----------
    result : LoopResult
    out_dir : str or path-like
        Created if missing; the two files in it are overwritten.
    plates : BekkerFit, optional
        Adds a plate-fit section to the report and ``plates`` to loop.json.

    Returns
    -------
    dict of str -> str
        ``{"loop.json": path, "report.html": path}``.

    Examples
    --------
    >>> import json, os, tempfile
    >>> import dataclasses
    >>> from validation.loop import run_loop
    >>> from validation.synthetic import synthetic_data
    >>> d = synthetic_data(n_points=8)
    >>> d = dataclasses.replace(d, columns={k: v for k, v in d.columns.items() if k not in ("torque", "sinkage")})
    >>> result = run_loop(d, folds=2, fitted=("phi",), max_effects=0, workers=1)
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     paths = write_loop_report(result, os.path.join(tmp, "out"))
    ...     with open(paths["report.html"], encoding="utf-8") as fh:
    ...         html_text = fh.read()
    ...     with open(paths["loop.json"], encoding="utf-8") as fh:
    ...         doc = json.load(fh)
    >>> sorted(paths), doc["channels"], "<h1>rovermob loop: synthetic:baseline</h1>" in html_text
    (['loop.json', 'report.html'], ['drawbar_pull'], True)
    """
    os.makedirs(out_dir, exist_ok=True)
    paths = {"loop.json": os.path.join(out_dir, "loop.json"), "report.html": os.path.join(out_dir, "report.html")}
    doc = result.to_json()
    if plates is not None:
        doc["plates"] = plates.as_dict()
    strict_json.write_json(paths["loop.json"], json_ready(doc), indent=1, reasons=null_reasons(doc, strict=False))
    parts = loop_sections(result)
    if plates is not None:
        parts = ["<h2>Plate fit</h2>", plates_table(plates)] + parts
    with open(paths["report.html"], "w", encoding="utf-8") as fh:
        fh.write(H.page(f"rovermob loop: {os.path.basename(result.data.source)}", parts))
    return paths
