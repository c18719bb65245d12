"""Validation report, section 2: terra checked against its equations (independent quadrature with
scipy.integrate.quad, the rheological element, combined and multipass shear, the steady-state entries).

The section function returns ``(html_parts, json_dict)`` (:mod:`validation.report_terra`'s convention).

Symbols
-------
=========  ==============  ================================================  =========
symbol     Python name     meaning                                           SI unit
=========  ==============  ================================================  =========
theta_1    ``theta_1``     entry angle                                       rad
s          ``slip``        signed slip                                       -
F_z        ``F_z``         normal force, Eq. (15)                            N
F          ``F``           tractive effort, Eq. (14)                         N
R          ``R``           compaction resistance, Eq. (2)                    N
M          ``M``           torque, Eq. (17)                                  N m
p_dyn      ``p_dyn``       dynamic soil pressure, Eqs. (21)-(22)             Pa
beta       ``beta``        slip angle                                        rad
=========  ==============  ================================================  =========
"""
from __future__ import annotations

import math

import numpy as np

from validation import html as H

__all__ = ["terra_section", "terra_laws_section_parts", "terra_steady_entry", "QUAD_POINTS"]


def _quad_forces(wheel, soil, theta_1, slip):
    """Eqs. (14)-(17) by scipy.integrate.quad over terra's own stress laws (independent quadrature)."""
    from scipy.integrate import quad
    from terra.pressure_sinkage import bekker_pressure
    from terra.shear import janosi_hanamoto
    from terra.shear_displacement import shear_displacement, shear_reversal_angle
    from terra.stress_distribution import max_stress_angle, normal_stress

    r, r_s, b = wheel.radius, wheel.shear_radius, wheel.width
    theta_m = float(max_stress_angle(theta_1, slip, soil.a_0, soil.a_1))

    def law(z):
        return bekker_pressure(z, soil.k_c, soil.k_phi, soil.n, b)

    def sigma(t):
        return float(normal_stress(np.array([t]), theta_1, theta_m, r, law)[0])

    def tau(t):
        j = shear_displacement(np.array([t]), theta_1, slip, r_s)
        return float(janosi_hanamoto(np.array([sigma(t)]), j, soil.c, soil.phi, soil.K)[0])

    t0, has = shear_reversal_angle(theta_1, slip)
    pts = [theta_m] + ([float(t0)] if bool(has) else [])
    opts = dict(points=pts, limit=400, epsabs=0.0, epsrel=1e-11)
    I_sc = quad(lambda t: sigma(t) * math.cos(t), 0.0, theta_1, **opts)[0]
    I_ss = quad(lambda t: sigma(t) * math.sin(t), 0.0, theta_1, **opts)[0]
    I_tc = quad(lambda t: tau(t) * math.cos(t), 0.0, theta_1, **opts)[0]
    I_ts = quad(lambda t: tau(t) * math.sin(t), 0.0, theta_1, **opts)[0]
    I_t = quad(tau, 0.0, theta_1, **opts)[0]
    # Eqs. (14), (15), (2), (17)
    return {"F_z": r * b * I_sc + r_s * b * I_ts, "F": r_s * b * I_tc, "R": r * b * I_ss, "M": r_s ** 2 * b * I_t}


#: (entry angle [rad], slip) points of the quadrature check: driving, rolling, skidding with shear reversal
QUAD_POINTS = ((0.30, 0.2), (0.50, 0.6), (0.40, 0.0), (0.45, -0.3), (0.70, -0.8))


def _rheology_check():
    """Eq. (22) (errata form) against a numerical solution of Eq. (21) at constant sinkage velocity."""
    from scipy.integrate import solve_ivp
    from terra.rheology import RheologicalSoil, pressure_rate
    from terra.rheology_curves import closed_form_pressure

    # a slow soil, so that the transient of Eq. (22) spans the first ~5 mm of sinkage
    soil = RheologicalSoil(c_f=1e6, eta=1e5, mu_v=1.2e6, mu_p=2e3)
    z_dot = 0.1
    t_end = 0.03 / z_dot
    sol = solve_ivp(lambda t, p: [pressure_rate(p[0], z_dot * t, z_dot, soil)], (0.0, t_end), [0.0],
                    method="LSODA", rtol=1e-10, atol=1e-6, dense_output=True)
    z = np.linspace(0.0, 0.03, 61)
    p_ode = sol.sol(z / z_dot)[0]
    p_cf = closed_form_pressure(z, z_dot, soil)
    err = float(np.max(np.abs(p_ode - p_cf)) / np.max(np.abs(p_cf)))
    return z, p_ode, p_cf, err


def terra_section(ctx: dict):
    """terra against its equations: quadrature vs scipy quad, load balance, Eq. (22) vs Eq. (21), curves.

    Parameters
    ----------
    ctx : dict
        Report context (not used by this section).

    Returns
    -------
    parts : list of str
        HTML fragments (tables, paragraphs, one figure).
    data : dict
        The checks' figures: ``quadrature_worst_relative_error``, ``load_balance_relative_error``,
        ``tpm_60N_2Nm`` and, with terra.rheology, ``rheology_eq22_vs_eq21_relative_error``.

    Examples
    --------
    >>> parts, data = terra_section({})
    >>> data["quadrature_worst_relative_error"] < 1e-8, data["load_balance_relative_error"] < 1e-9
    (True, True)
    >>> abs(data["tpm_60N_2Nm"]["torque_Nm"] - 2.0) < 1e-9, sum(p.startswith("<figure>") for p in parts)
    (True, 2)
    """
    import terra

    wheel, soil = terra.wheels.MER, terra.soils.get("dry_sand")
    rows, worst = [], 0.0
    for theta_1, slip in QUAD_POINTS:
        f = terra.contact_forces(wheel, soil, theta_1, slip)
        q = _quad_forces(wheel, soil, theta_1, slip)
        ours = {"F_z": f.normal_force, "F": f.tractive_effort, "R": f.rolling_resistance, "M": f.torque}
        rel = {k: abs(ours[k] - q[k]) / max(abs(q[k]), 1e-9 * abs(q["F_z"])) for k in q}
        worst = max(worst, *rel.values())
        rows.append([theta_1, slip, ours["F_z"], q["F_z"], rel["F_z"], ours["F"], q["F"], rel["F"], rel["R"],
                     rel["M"]])
    parts = [H.paragraph("terra's region-wise Gauss-Legendre contact integrals (Eqs. 14-17) against "
                         "scipy.integrate.quad of the same integrands (MER wheel, dry sand), split at the "
                         "maximum-stress angle and, when skidding, at the shear-reversal angle."),
             H.table(["theta_1 [rad]", "slip [-]", "F_z terra [N]", "F_z quad [N]", "rel. err F_z", "F terra [N]",
                      "F quad [N]", "rel. err F", "rel. err R", "rel. err M"], rows,
                     f"Largest relative difference: {worst:.2g}.")]
    loads = np.array([30.0, 60.0, 90.0])
    r = terra.steady_state(wheel, soil, loads, 0.3)
    balance = float(np.max(np.abs(np.asarray(r.normal_force) - loads) / loads))
    t = terra.tpm(wheel, soil, 60.0, 2.0)
    parts.append(H.paragraph(f"Load balance of the steady state (Eq. 15 carries W = 30, 60, 90 N at slip 0.3): "
                             f"largest relative error {balance:.2g}. TPM round trip (W = 60 N, M_y = 2 N m): torque "
                             f"{t.torque:.9g} N m at slip {t.slip:.4g}, sinkage {t.sinkage * 1e3:.4g} mm."))
    out = {"quadrature_worst_relative_error": worst, "load_balance_relative_error": balance,
           "tpm_60N_2Nm": {"slip": t.slip, "sinkage_m": t.sinkage, "torque_Nm": t.torque}}
    try:
        z, p_ode, p_cf, err = _rheology_check()
        out["rheology_eq22_vs_eq21_relative_error"] = err
        parts.append(H.paragraph(f"Rheological soil: the corrected closed form of Eq. (22) against solve_ivp of "
                                 f"Eq. (21) (c_f = 1e6 Pa/m, eta = 1e5 Pa s/m, mu_v = 1.2e6 Pa/m, mu_p = 2 kPa) at "
                                 f"z' = 0.1 m/s, 0 <= z <= 30 mm: largest relative difference "
                                 f"{err:.2g}."))
    except ImportError:
        parts.append(H.notice("terra.rheology (issue 3) has not landed: the Eq. (21)/(22) check is skipped."))
    slips = np.linspace(-0.9, 0.9, 61)
    fig, axes = H.figure(1, 2, 9.6, 3.6)
    for W, col in zip(loads, ("tab:blue", "tab:green", "tab:red")):
        rr = terra.steady_state(wheel, soil, W, slips)
        axes[0, 0].plot(slips, rr.drawbar_pull, color=col, label=f"W = {W:.0f} N")
        axes[0, 1].plot(slips, np.asarray(rr.sinkage) * 1e3, color=col, label=f"W = {W:.0f} N")
    axes[0, 0].set_xlabel("slip s [-]")
    axes[0, 0].set_ylabel("drawbar pull F_d [N]")
    axes[0, 1].set_xlabel("slip s [-]")
    axes[0, 1].set_ylabel("sinkage z_0 [mm]")
    for ax in axes[0]:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    parts.append(H.figure_html(fig, "terra steady state, MER wheel (r = 0.13 m, b = 0.16 m) on dry sand: drawbar "
                                    "pull and sinkage against signed slip at three loads. What to see: F_d rises "
                                    "monotonically with slip and crosses zero at small positive slip; a skidding "
                                    "wheel (s < 0) brakes."))
    law_parts, law_data = terra_laws_section_parts(wheel, soil)
    parts += ["<h3>Combined slip and multipass (issue 16)</h3>"] + law_parts
    out.update(law_data)
    return parts, out


def _independent_lateral_shear(wheel, soil, theta_1, slip, beta):
    """The lateral shear as Ishigami et al. (2007) saturate it, independently of the longitudinal shear (terra's
    law before the combined shear of issue 16): tau_y = (c + sigma tan phi)(1 - exp(-|j_y|/K)), j_y with the
    velocity ratio capped at 20; by scipy quad. For the comparison only."""
    from scipy.integrate import quad
    from terra.pressure_sinkage import bekker_pressure
    from terra.slip import velocity_ratio
    from terra.stress_distribution import max_stress_angle, normal_stress

    r_s, b = wheel.shear_radius, wheel.width
    theta_m = float(max_stress_angle(theta_1, slip, soil.a_0, soil.a_1))
    law = lambda z: bekker_pressure(z, soil.k_c, soil.k_phi, soil.n, b)
    ratio = min(float(velocity_ratio(slip)), 20.0)

    def tau_y(t):
        sigma = float(normal_stress(np.array([t]), theta_1, theta_m, wheel.radius, law)[0])
        j_y = r_s * ratio * (theta_1 - t) * math.tan(abs(beta))
        return (soil.c + sigma * math.tan(soil.phi)) * -math.expm1(-j_y / soil.K)

    return r_s * b * quad(tau_y, 0.0, theta_1, points=[theta_m], limit=200, epsrel=1e-10)[0]


def _combined_shear_check(wheel, soil):
    """Shear resultant over the Mohr-Coulomb capacity against the slip angle, locked and driven (108 N)."""
    betas = np.radians(np.linspace(1.0, 89.0, 45))
    out = {}
    for slip in (-1.0, 0.2):
        theta_1 = float(terra_steady_entry(wheel, soil, 108.0, slip))
        import terra
        cap = abs(terra.contact_forces(wheel, soil.replace(K=1e-12), theta_1, -1.0).torque) / wheel.shear_radius
        new, old = [], []
        for beta in betas:
            f = terra.contact_forces(wheel, soil, theta_1, slip, slip_angle=beta)
            plain = terra.contact_forces(wheel, soil, theta_1, slip)
            new.append(math.hypot(f.torque / wheel.shear_radius, f.lateral_shear) / cap)
            old.append(math.hypot(plain.torque / wheel.shear_radius,
                                  _independent_lateral_shear(wheel, soil, theta_1, slip, beta)) / cap)
        one = terra.contact_forces(wheel, soil, theta_1, slip, slip_angle=math.radians(1.0))
        old_one = _independent_lateral_shear(wheel, soil, theta_1, slip, math.radians(1.0))
        out[slip] = {"beta_deg": np.degrees(betas), "combined": np.array(new), "independent": np.array(old),
                     "side_over_traction_1deg": abs(one.lateral_shear / one.tractive_effort),
                     "side_over_traction_1deg_independent": abs(old_one / terra.contact_forces(
                         wheel, soil, theta_1, slip).tractive_effort)}
    return out


def terra_steady_entry(wheel, soil, load, slip):
    """Entry angle of terra's steady state carrying ``load`` at ``slip`` (a helper of the checks below).

    Examples
    --------
    >>> import terra
    >>> t = terra_steady_entry(terra.wheels.MER, terra.soils.get("dry_sand"), 60.0, 0.2)
    >>> round(float(t), 4)
    0.4696
    """
    import terra
    return terra.steady_state(wheel, soil, load, slip).entry_angle


def _multipass_check(wheel, soil):
    """Drawbar pull against slip of a first wheel (fresh soil) and of a second one in its rut, with and without
    the shear the rut keeps (60 N, dry sand, Wong's PLACEHOLDER unloading line 2e7 + 5e8 z_u)."""
    from scipy.optimize import brentq

    import terra
    from terra.interface import SoftSoilContact, WheelState
    from terra.multipass import RepetitiveLoading
    from terra.terrain import DeformableTerrain, FlatSurface

    model = SoftSoilContact(wheel, None, 0.0, 1e-3, 0.0, transient_shear=False)
    ground = DeformableTerrain(FlatSurface(0.0), soil, (-1.0, 1.0), (-0.3, 0.3), 0.005, RepetitiveLoading(2e7, 5e8),
                               0.5, 1600.0, 0.0)
    first = terra.tpm(wheel, soil, 60.0, 2.0)

    def ws(x, depth, slip):
        return WheelState([x, 0.0, wheel.radius - depth], np.eye(3), [0.05, 0.0, 0.0],
                          [0.0, 0.05 / (wheel.radius * (1 - slip)), 0.0])

    for x in np.arange(-0.6, 0.8, 0.01):
        model.record_pass(ws(x, first.sinkage, first.slip), ground, 0.03)
    z_s = float(ground.rut_depth(0.0, 0.0))

    def second(slip):
        out = lambda z: model.evaluate(0.0, ws(0.0, z_s + z, slip), [], ground)[3]
        z = brentq(lambda z: out(z).normal_force - 60.0, 1e-6, 0.05, xtol=1e-12)
        return out(z).longitudinal_force

    slips = np.linspace(0.05, 0.6, 12)
    with_history = np.array([second(s) for s in slips])
    kept_x, kept_y = ground.shear_x.copy(), ground.shear_y.copy()
    ground.shear_x[:] = ground.shear_y[:] = 0.0
    without = np.array([second(s) for s in slips])
    ground.shear_x[:], ground.shear_y[:] = kept_x, kept_y
    fresh = np.asarray(terra.steady_state(wheel, soil, 60.0, slips).drawbar_pull)
    return {"slip": slips, "first": fresh, "second": with_history, "second_without_history": without,
            "rut_depth_m": z_s, "first_tpm_slip": first.slip}


def terra_laws_section_parts(wheel, soil):
    """HTML parts and data of the combined-slip and multipass checks (issue 16) for :func:`terra_section`.

    Examples
    --------
    >>> import terra
    >>> parts, data = terra_laws_section_parts(terra.wheels.MER, terra.soils.get("dry_sand"))
    >>> data["combined_shear"]["locked_resultant_over_capacity_max"] <= 1.0 + 1e-9
    True
    >>> data["multipass"]["second_pass_drawbar_pull_at_slip_0.2_N"] > data["multipass"]["first_pass_drawbar_pull_at_slip_0.2_N"]
    True
    """
    comb = _combined_shear_check(wheel, soil)
    mp = _multipass_check(wheel, soil)
    at_02 = lambda a: float(np.interp(0.2, mp["slip"], a))
    data = {"combined_shear": {
                "locked_resultant_over_capacity_max": float(comb[-1.0]["combined"].max()),
                "locked_resultant_over_capacity_max_independent": float(comb[-1.0]["independent"].max()),
                "locked_side_over_traction_1deg": comb[-1.0]["side_over_traction_1deg"],
                "locked_side_over_traction_1deg_independent": comb[-1.0]["side_over_traction_1deg_independent"]},
            "multipass": {"first_pass_drawbar_pull_at_slip_0.2_N": at_02(mp["first"]),
                          "second_pass_drawbar_pull_at_slip_0.2_N": at_02(mp["second"]),
                          "second_pass_without_shear_history_at_slip_0.2_N": at_02(mp["second_without_history"]),
                          "rut_depth_m": mp["rut_depth_m"]}}
    fig, axes = H.figure(1, 2, 9.6, 3.6)
    ax = axes[0, 0]
    for slip, col in ((-1.0, "tab:red"), (0.2, "tab:blue")):
        c = comb[slip]
        ax.plot(c["beta_deg"], c["combined"], "-", color=col, lw=2.0, label=f"one displacement vector, slip {slip:g}")
        ax.plot(c["beta_deg"], c["independent"], "--", color=col, label=f"independent saturation, slip {slip:g}")
    ax.axhline(1.0, color="0.4", lw=0.8, ls=":", zorder=0)
    ax.set_xlabel("slip angle beta [deg]")
    ax.set_ylabel("shear resultant / Mohr-Coulomb capacity [-]")
    ax.legend(fontsize=6)
    ax.grid(alpha=0.3)
    ax = axes[0, 1]
    ax.plot(mp["slip"], mp["first"], "k-", label="first pass (fresh soil)")
    ax.plot(mp["slip"], mp["second"], "-", color="tab:green", label="second pass, rut keeps its shear")
    ax.plot(mp["slip"], mp["second_without_history"], "--", color="tab:green", label="second pass, no shear history")
    ax.set_xlabel("slip s [-]")
    ax.set_ylabel("drawbar pull F_d [N]")
    ax.legend(fontsize=6)
    ax.grid(alpha=0.3)
    c = data["combined_shear"]
    m = data["multipass"]
    parts = [H.paragraph(
        f"Shear in one direction (terra.combined_shear): the longitudinal and lateral shear are components of one "
        f"stress along one shear-displacement vector, so the resultant of a locked MER wheel at 108 N never exceeds "
        f"the Mohr-Coulomb capacity (largest ratio {c['locked_resultant_over_capacity_max']:.4f}; saturated "
        f"independently, as before: {c['locked_resultant_over_capacity_max_independent']:.3f}); at a 1 deg slip "
        f"angle its side shear is {c['locked_side_over_traction_1deg']:.4f} of its traction (tan 1 deg = "
        f"{math.tan(math.radians(1)):.4f}; independently: {c['locked_side_over_traction_1deg_independent']:.3f})."),
             H.paragraph(
        f"Repetitive shear (terra.repetitive_shear): a second wheel in the rut of a first (60 N, 2 N m; rut "
        f"{m['rut_depth_m'] * 1e3:.1f} mm) pulls {m['second_pass_drawbar_pull_at_slip_0.2_N']:.2f} N at slip 0.2 "
        f"against the first pass's {m['first_pass_drawbar_pull_at_slip_0.2_N']:.2f} N; without the shear the rut "
        f"keeps, {m['second_pass_without_shear_history_at_slip_0.2_N']:.2f} N (the short arc of the stiff rut "
        f"mobilises little shear)."),
             H.figure_html(fig, "Left: shear resultant over the capacity against the slip angle, MER wheel at 108 N "
                                "on dry sand, locked (red) and driven at slip 0.2 (blue); solid: terra, dashed: the "
                                "lateral shear saturating on its own (terra before). What to see: the solid lines "
                                "stay at or below 1 (the locked wheel is fully mobilised at every angle), the "
                                "dashed locked line reaches 1.41. Right: drawbar pull against slip of a first pass and of a second pass in its "
                                "rut. What to see: the following wheel gains net traction when the rut keeps the "
                                "shear it was driven to (Holm 1969), and loses it when it does not.")]
    return parts, data
