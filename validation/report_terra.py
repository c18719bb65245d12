"""Validation report, first sections: soil parameters and provenance, the measured single-wheel data against
the model with the loop's findings (terra against its equations: :mod:`validation.report_terra_laws`).

Each section function returns ``(html_parts, json_dict)`` and may raise :class:`NotLanded` when the capability
it shows is missing (an import error of the module, or NotImplementedError).

Symbols
-------
=========  ==============  ================================================  ==========
symbol     Python name     meaning                                           SI unit
=========  ==============  ================================================  ==========
z_0        ``z_0``         static sinkage of the wheel                       m
r, b       ``r, b``        wheel radius, width                               m
k_eq       ``k_eq``        equivalent modulus k_c / b + k_phi, Eq. (1)       N/m^(n+2)
n          ``n``           sinkage exponent                                  -
theta_1    ``theta_1``     entry angle, cos(theta_1) = 1 - z_0 / r           rad
F          ``F``           vertical force of the statically pressed wheel    N
=========  ==============  ================================================  ==========
"""
from __future__ import annotations

import importlib
import math

import numpy as np

from validation import html as H
from validation.loop_selftest import SELFTEST_CHANNELS, selftest_case, selftest_section  # noqa: F401 (moved there)


class NotLanded(Exception):
    """A capability the section needs has not landed in this version (message says which).

    ``rovermob validate`` catches it and writes a "not available yet" notice in place of the section.

    Examples
    --------
    >>> try:
    ...     raise NotLanded("module rovers.statics is not available in this version")
    ... except Exception as exc:
    ...     print(type(exc).__name__, "-", exc)
    NotLanded - module rovers.statics is not available in this version
    """


def need_module(module_name: str):
    """The module ``module_name`` imported, or :class:`NotLanded` naming it when this version does not have it.

    Examples
    --------
    >>> need_module("math").sqrt(4.0)
    2.0
    >>> try:
    ...     need_module("rovers.no_such_module")
    ... except NotLanded as exc:
    ...     print(str(exc).split(" (")[0])
    module rovers.no_such_module is not available in this version
    """
    try:
        return importlib.import_module(module_name)
    except ImportError as exc:
        raise NotLanded(f"module {module_name} is not available in this version ({exc})") from None


def soil_section(ctx: dict):
    """The soil library with its citations, and the Bekker plate fit with uncertainties.

    Parameters
    ----------
    ctx : dict
        Report context; the plate fit is stored in ``ctx["plates"]`` for the measured-data section.

    Returns
    -------
    parts : list of str
        HTML fragments (library table, plate-fit table and figure).
    data : dict
        ``{"soil_library": {name: {...}}, "plates": BekkerFit.as_dict()}``.

    Examples
    --------
    >>> import terra
    >>> ctx = {}
    >>> parts, data = soil_section(ctx)
    >>> len(data["soil_library"]) == len(terra.soils.names()), data["soil_library"]["dry_sand"]["phi_deg"]
    (True, 28.0)
    >>> ctx["plates"].n_runs, 1.2 < data["plates"]["n"] < 1.6
    (18, True)
    """
    import terra

    from validation.data import pavlov_plates_path
    from validation.plate_fit import bekker_plate_pressure, fit_bekker_plates, read_pressure_sinkage_csv

    rows, lib = [], {}
    for name in terra.soils.names():
        e = terra.soils.entry(name)
        s = e.soil
        rows.append([name, s.k_c, s.k_phi, s.n, s.c, math.degrees(s.phi), s.K, e.original_source])
        lib[name] = {"k_c": s.k_c, "k_phi": s.k_phi, "n": s.n, "c": s.c, "phi_deg": math.degrees(s.phi), "K": s.K,
                     "source": terra.soils.source(name)}
    tests = read_pressure_sinkage_csv(pavlov_plates_path())
    fit = fit_bekker_plates(tests)
    ctx["plates"] = fit
    fig, axes = H.figure(1, 1, 6.4, 3.8)
    ax = axes[0, 0]
    colours = {0.03: "tab:blue", 0.04: "tab:green", 0.05: "tab:red"}
    for b, col in colours.items():
        m = tests.is_plate & np.isclose(tests.b, b)
        ax.plot(tests.z[m][::4] * 1e3, tests.p[m][::4] / 1e3, ".", ms=2, color=col, alpha=0.4)
        z = np.linspace(0.0, 0.04, 100)
        ax.plot(z * 1e3, bekker_plate_pressure(z, b, fit.k_c, fit.k_phi, fit.n) / 1e3, "-", color=col,
                label=f"d = {2 * b * 1e3:.0f} mm: data and Eq. (1) fit")
    ax.set_xlabel("sinkage z [mm]")
    ax.set_ylabel("pressure p [kPa]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    se, sj = fit.stderr, fit.stderr_jackknife
    ptab = H.table(["parameter", "value", "std. error (Jacobian)", "std. error (leave-one-run-out)", "unit"],
                   [["k_c", fit.k_c, se["k_c"], sj["k_c"], "N/m^(n+1)"],
                    ["k_phi", fit.k_phi, se["k_phi"], sj["k_phi"], "N/m^(n+2)"],
                    ["n", fit.n, se["n"], sj["n"], "-"],
                    ["k_eq = k_c/b + k_phi at b = 0.05 m", fit.k_equivalent(0.05), None, None, "N/m^(n+2)"]],
                   f"Bekker Eq. (1) fitted to {fit.n_runs} plate records ({fit.n_points} samples, {fit.n_excluded} "
                   f"excluded below 1 mm sinkage), pressure RMSE {fit.rmse:.4g} Pa.")
    parts = [H.paragraph("Every soil of terra's library, with the source of its numbers (values as transcribed; "
                         "phi shown in degrees, everything else SI)."),
             H.table(["name", "k_c [N/m^(n+1)]", "k_phi [N/m^(n+2)]", "n [-]", "c [Pa]", "phi [deg]", "K [m]",
                      "original source"], rows, "terra.soils library."),
             "<h3>Bekker parameters from plate tests (Pavlov & Johnson, Soil Direct #90 sand)</h3>",
             H.paragraph("Plates of 60, 80 and 100 mm diameter (b = plate radius) pressed into the same sand; "
                         "scipy.optimize.least_squares on pressure residuals; uncertainties from the Jacobian and, "
                         "because samples within a record are not independent, from leave-one-record-out "
                         "jackknife."),
             ptab]
    if fit.poorly_identified:
        parts.append(H.notice("Identifiability: " + "; ".join(fit.poorly_identified) + ". The plates span only "
                              "30-50 mm radius, so k_c and k_phi trade off; their combination at the wheel width "
                              "(k_eq) is well determined. k_c < 0 means the pressure grows with plate size, as in "
                              "frictional sand."))
    parts.append(H.figure_html(fig, "Plate pressure against sinkage for the three plate sizes (dots: every fourth "
                                    "sample) and the fitted Bekker law (lines). What to see: one (k_c, k_phi, n) "
                                    "fits all sizes; the scatter between records of one size is the uncertainty."))
    return parts, {"soil_library": lib, "plates": fit.as_dict()}


def static_wheel_force(z_0, r, b, k_eq, n):
    r"""Vertical force of a rigid wheel pressed statically to sinkage z_0 (symmetric contact, no shear).

    .. math:: F = r b \int_{-\theta_1}^{\theta_1} k_{eq} \left[r(\cos\theta - \cos\theta_1)\right]^n
              \cos\theta \, d\theta, \qquad \cos\theta_1 = 1 - z_0 / r

    Bekker's Eq. (1) normal to the rim over the whole chord (Wong 2008); scipy.integrate.quad.

    Examples
    --------
    >>> round(static_wheel_force(0.01, 0.1, 0.05, 1e6, 1.0), 3)  # n = 1: closed form r b k (t - sin t cos t)
    29.363
    """
    from scipy.integrate import quad

    theta_1 = math.acos(1.0 - z_0 / r)
    # Bekker, Eq. (1), at the local sinkage r (cos(theta) - cos(theta_1)), vertical component cos(theta)
    integrand = lambda t: k_eq * (r * (math.cos(t) - math.cos(theta_1))) ** n * math.cos(t)
    return 2.0 * r * b * quad(integrand, 0.0, theta_1, epsrel=1e-10)[0]


def _static_wheel_check(plates):
    """Static smooth-wheel press tests against the plate-fitted law: figure and RMSE."""
    from validation.data import pavlov_plates_path
    from validation.plate_fit import read_pressure_sinkage_csv

    tests = read_pressure_sinkage_csv(pavlov_plates_path())
    r, b = 0.058, 0.05
    k_eq = plates.k_equivalent(b)
    fig, axes = H.figure(1, 1, 6.4, 3.6)
    ax = axes[0, 0]
    res, runs = [], sorted(set(tests.run[tests.probe == "wheel_smooth"]))
    for run in runs:
        m = (tests.run == run) & (tests.z > 0)
        model = np.array([static_wheel_force(z, r, b, k_eq, plates.n) for z in tests.z[m]])
        res.append(tests.force[m] - model)
        ax.plot(tests.z[m] * 1e3, tests.force[m], ".", ms=3, label=f"measured {run.split('_')[-1]}")
    z = np.linspace(1e-4, 0.045, 60)
    ax.plot(z * 1e3, [static_wheel_force(v, r, b, k_eq, plates.n) for v in z], "k-", label="Eq. (1), plate fit")
    ax.set_xlabel("sinkage z_0 [mm]")
    ax.set_ylabel("vertical force F [N]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    rmse = float(np.sqrt(np.mean(np.concatenate(res) ** 2)))
    caption = ("The smooth wheel pressed statically into the sand (three records) against the force the "
               "plate-fitted Bekker law predicts for the same wheel (symmetric contact, no shear). What to see: "
               "whether plate moduli transfer to the wheel; the rolling tests carry only 18-26 N.")
    return H.figure_html(fig, caption), rmse, len(runs)


def measured_section(ctx: dict):
    """The loop on the embedded Pavlov smooth-wheel data (plates fitted first), with its full report.

    Runs :func:`validation.loop.run_loop` on the 27 trials (five-fold cross-validation by default, every
    library effect a candidate: about 15 s), then renders it with :func:`measured_parts`, whose example runs
    a reduced loop on the same data.

    Parameters
    ----------
    ctx : dict
        Report context: ``ctx["plates"]`` (the plate fit of :func:`soil_section`, optional), ``ctx["folds"]``
        (default 5), ``ctx["progress"]`` (callable, optional). The loop result is stored in ``ctx["loop"]``.

    Returns
    -------
    parts, data
        As :func:`measured_parts`.
    """
    from validation.data import pavlov_smooth_wheel_path
    from validation.loop import run_loop
    from validation.measured import read_testbed_csv

    data = read_testbed_csv(pavlov_smooth_wheel_path())
    say = ctx.get("progress") or (lambda m: None)
    result = run_loop(data, plates=ctx.get("plates"), folds=ctx.get("folds", 5), progress=say)
    ctx["loop"] = result
    return measured_parts(result, ctx.get("plates"))


def measured_parts(result, plates=None):
    """The measured-data section rendered from a loop result on the Pavlov smooth-wheel data.

    Parameters
    ----------
    result : validation.loop.LoopResult
        The loop run on the embedded Pavlov & Johnson smooth-wheel data.
    plates : validation.plate_fit.BekkerFit, optional
        The plate fit; adds the static wheel press tests against the plate-fitted law.

    Returns
    -------
    parts : list of str
        HTML fragments: the data paragraph, the static-wheel check (with ``plates``) and the loop's report
        (:func:`validation.loop_report.loop_sections`, level 3).
    data : dict
        ``result.to_json()``, plus ``static_wheel_force_rmse_N`` (N) with ``plates``.

    Examples
    --------
    A reduced loop (two folds, only phi fitted, no effect tried) on the same 27 trials:

    >>> from validation.data import pavlov_plates_path, pavlov_smooth_wheel_path
    >>> from validation.loop import run_loop
    >>> from validation.measured import read_testbed_csv
    >>> from validation.plate_fit import fit_bekker_plates, read_pressure_sinkage_csv
    >>> plates = fit_bekker_plates(read_pressure_sinkage_csv(pavlov_plates_path()))
    >>> result = run_loop(read_testbed_csv(pavlov_smooth_wheel_path()), plates=plates, folds=2, fitted=("phi",),
    ...                   max_effects=0)
    >>> parts, data = measured_parts(result, plates)
    >>> data["n_points"], "<h3>Static wheel tests against the plate fit</h3>" in parts, "<h3>Findings</h3>" in parts
    (27, True, True)
    >>> 0.0 < data["static_wheel_force_rmse_N"] < 1e3, sum(p.startswith("<figure>") for p in parts) >= 2
    (True, True)
    """
    from validation.loop_report import loop_sections

    parts = [H.paragraph("Pavlov & Johnson's smooth wheel (r = 0.058 m, b = 0.05 m) in Soil Direct #90 sand, 27 "
                         "trials, slip -1 to 0.9. Baseline: terra's steady-state Wong-Reece wheel with Bekker's "
                         "k_eq and n from the plates (section 1) and c, phi, K fitted to the wheel data; then the "
                         "loop (validation.loop).")]
    out = result.to_json()
    if plates is not None:
        fig, rmse, n_runs = _static_wheel_check(plates)
        parts += ["<h3>Static wheel tests against the plate fit</h3>",
                  H.paragraph(f"{n_runs} static press tests of the same smooth wheel: force RMSE {rmse:.3g} N "
                              "against the plate-fitted law."), fig]
        out["static_wheel_force_rmse_N"] = rmse
    parts += loop_sections(result, level=3)
    return parts, out
