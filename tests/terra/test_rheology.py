"""Tests of terra.rheology: Eqs. (18)-(24) of the ASTRA 2006 paper, the switching rule and the Bekker fit."""
import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st
from scipy.integrate import solve_ivp

import terra
from terra.interface import _quasi_static_curve
from terra.pressure_sinkage import bekker_pressure
from terra.rheology import (RheologicalSoil, contact_pressure, creep_time_constant, fresh_state, plastic_sinkage,
                            pressure_rate, state_derivative, trial_pressure)
from terra.rheology_curves import closed_form_pressure, quasi_static_pressure
from terra.rheology_fit import fit_to_bekker

SOIL = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)

params = st.fixed_dictionaries({
    "c_f": st.floats(1e6, 1e9), "eta": st.floats(1e3, 1e7), "mu_v": st.floats(1e5, 1e7), "mu_p": st.floats(0, 2e4)})


@settings(max_examples=15)
@given(params, st.floats(1e-4, 0.1))
def test_eq21_integrated_at_constant_sinkage_velocity_is_closed_form_eq22(p, z_dot):
    # assumptions of Eq. 22: z_el = z, z_el' = z' (Eqs. 23-24), z' constant, z = 0 and p_dyn = 0 at t = 0
    soil = RheologicalSoil(**p)
    t_end = 0.05 / z_dot
    sol = solve_ivp(lambda t, y: [pressure_rate(y[0], z_dot * t, z_dot, soil)], (0, t_end), [0.0],
                    method="LSODA", rtol=1e-10, atol=1e-6, dense_output=True)
    t = np.linspace(0, t_end, 9)
    expected = closed_form_pressure(z_dot * t, z_dot, soil)
    np.testing.assert_allclose(sol.sol(t)[0], expected, rtol=1e-6, atol=1e-3)


def test_switched_model_started_at_zero_pressure_also_gives_eq22():
    z_dot = 0.01
    sol = solve_ivp(lambda t, y: [state_derivative(y[0], z_dot * t, z_dot, SOIL)], (0, 3.0), [0.0],
                    method="LSODA", rtol=1e-10, atol=1e-6, dense_output=True)
    t = np.linspace(0, 3.0, 7)
    np.testing.assert_allclose(sol.sol(t)[0], closed_form_pressure(z_dot * t, z_dot, SOIL), rtol=1e-6, atol=1e-3)


def test_eq21_is_what_eqs_18_to_20_give():
    # independent derivation with sympy: eliminate z_pl from Eqs. (18)-(20) and solve for p_dyn'
    c_f, eta, mu_v, mu_p, z, zd, p, pd = sp.symbols("c_f eta mu_v mu_p z zd p pd")
    z_pl = (p - mu_p) / mu_v            # Eq. 19
    z_pl_dot = pd / mu_v                # Eq. 20
    eq18 = sp.Eq(p, c_f * (z - z_pl) + eta * (zd - z_pl_dot))
    pd_expr = sp.solve(eq18, pd)[0]
    f = sp.lambdify((c_f, eta, mu_v, mu_p, z, zd, p), pd_expr)
    rng = np.random.default_rng(1)
    for _ in range(5):
        zz, vv, pp = rng.uniform(0, 0.05), rng.uniform(-0.1, 0.1), rng.uniform(0, 5e4)
        assert np.isclose(pressure_rate(pp, zz, vv, SOIL), f(SOIL.c_f, SOIL.eta, SOIL.mu_v, SOIL.mu_p, zz, vv, pp),
                          rtol=1e-12)


def test_quasi_static_loading_reproduces_bekker_within_band():
    # band: 3 % between 10 and 40 mm for dry sand (n = 1.1) fitted over that range
    wheel, soil = terra.wheels.MER, terra.soils.get("dry_sand")
    fit = fit_to_bekker(soil, wheel.width, (0.01, 0.04), elastic_stiffness=2e8, relaxation_time=1e-3)
    rh, z_dot = fit.soil, 1e-4                   # 0.1 mm/s: z' tau is 1e-7 m, quasi-static
    sol = solve_ivp(lambda t, y: [state_derivative(y[0], z_dot * t, z_dot, rh)], (0, 400.0), [fresh_state(rh)],
                    method="LSODA", rtol=1e-8, atol=1e-3, dense_output=True)
    z = np.linspace(0.01, 0.04, 13)
    p = contact_pressure(sol.sol(z / z_dot)[0], z, z_dot, rh)
    p_bekker = bekker_pressure(z, soil.k_c, soil.k_phi, soil.n, wheel.width)
    assert np.max(np.abs(p / p_bekker - 1)) < 0.03


def test_unloading_keeps_the_plastic_sinkage_and_reloading_is_elastic():
    p_dyn = float(quasi_static_pressure(0.02, SOIL))        # state after quasi-static loading to 20 mm
    z_pl = float(plastic_sinkage(p_dyn, SOIL))
    # unloading: the plastic element is locked, the state does not move and the soil springs back to z_pl
    assert state_derivative(p_dyn, 0.019, -0.01, SOIL) == 0.0
    assert contact_pressure(p_dyn, z_pl, 0.0, SOIL) == 0.0
    assert np.isclose(contact_pressure(p_dyn, z_pl + 1e-5, 0.0, SOIL), SOIL.c_f * 1e-5)
    # reloading beyond the earlier sinkage yields again
    assert state_derivative(p_dyn, 0.0201, 0.0, SOIL) > 0.0
    assert 0 < z_pl < 0.02


@settings(max_examples=30)
@given(st.floats(0, 0.05), st.floats(-0.2, 0.2), st.floats(0, 6e4))
def test_switching_rule_never_lowers_the_state_and_pressure_is_bounded(z, z_dot, p_dyn):
    assert state_derivative(p_dyn, z, z_dot, SOIL) >= 0.0
    p = contact_pressure(p_dyn, z, z_dot, SOIL)
    assert 0.0 <= p <= max(p_dyn, 0.0) + 1e-9
    # continuity at the switch: yielding and locked branches meet where p_tr = p_dyn
    p_tr = trial_pressure(p_dyn, z, z_dot, SOIL)
    if z > 0 and abs(p_tr - p_dyn) < 1e-9:
        assert np.isclose(p, p_dyn)


def test_quasi_static_curve_is_the_steady_state_of_eq21():
    z = np.linspace(1e-3, 0.05, 7)
    np.testing.assert_allclose(pressure_rate(quasi_static_pressure(z, SOIL), z, 0.0, SOIL), 0.0, atol=1e-3)


def test_fit_recovers_a_soil_whose_curve_is_affine():
    # a Bekker soil with n = 1 and k_c = 0 is exactly linear: p = k_phi z, so the fit is exact with mu_p = 0
    soil = terra.Soil(k_c=0.0, k_phi=1.5e6, n=1.0, c=1000.0, phi=0.5, K=0.01)
    fit = fit_to_bekker(soil, 0.16, (0.005, 0.05), 2e8, 1e-3)
    assert fit.max_relative_error < 1e-9
    assert np.isclose(fit.soil.quasi_static_slope, 1.5e6, rtol=1e-9)
    assert abs(fit.soil.mu_p) < 1e-3
    assert np.isclose(fit.soil.eta, 2e8 * 1e-3)


def test_creep_time_constant_limits():
    s = RheologicalSoil(c_f=1e9, eta=1e8, mu_v=1e6, mu_p=0.0)
    assert np.isclose(creep_time_constant(s, 0.0, True), s.tau, rtol=1e-12)
    assert np.isclose(creep_time_constant(s, -1e5, False), s.tau, rtol=2e-3)
    # a pressure falling faster with sinkage (P' more negative) shortens the locked creep
    assert creep_time_constant(s, -1e7, False) < creep_time_constant(s, -1e4, False)
    with pytest.raises(ValueError, match="yielding"):
        creep_time_constant(s, -1e5, True)         # a sinking wheel cannot keep yielding


def test_yielding_time_constant_is_the_linearisation_of_eq21():
    # massless contact whose required pressure rises with sinkage, P(z) = P_0 + k z (0 < k < S): integrate Eq. 21
    # with p_dyn = P(z) solved for z', and compare the decay of the transient with the formula
    s = RheologicalSoil(c_f=5e6, eta=1e6, mu_v=1.4e6, mu_p=2e3)
    P_0, k = 8e3, 2e5
    P = lambda z: P_0 + k * z

    def z_dot(t, y):
        z = y[0]
        return [(-(s.c_f + s.mu_v) / s.eta * P(z) + s.c_f * s.mu_v / s.eta * z + s.c_f * s.mu_p / s.eta) / (k - s.mu_v)]
    sol = solve_ivp(z_dot, (0, 3.0), [0.0], method="LSODA", rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.linspace(1.0, 3.0, 21)
    z = sol.sol(t)[0]
    z_inf = (s.c_f * s.mu_p - (s.c_f + s.mu_v) * P_0) / ((s.c_f + s.mu_v) * k - s.c_f * s.mu_v)
    tau_fit = -1.0 / np.polyfit(t, np.log(np.abs(z - z_inf)), 1)[0]
    assert np.isclose(tau_fit, creep_time_constant(s, k, True), rtol=1e-6)
    # and it is a yielding state: the trial pressure exceeds p_dyn = P(z) while sinking
    zz = float(sol.sol(1.0)[0])
    assert trial_pressure(P(zz), zz, z_dot(1.0, [zz])[0], s) > P(zz)


@pytest.mark.parametrize("kw, name", [({"c_f": -1.0}, "c_f"), ({"eta": 0.0}, "eta"), ({"mu_v": 0.0}, "mu_v"),
                                      ({"mu_p": float("nan")}, "mu_p")])
def test_bad_parameters_name_the_quantity(kw, name):
    good = dict(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)
    with pytest.raises(ValueError, match=name):
        RheologicalSoil(**{**good, **kw})


def test_fit_rejects_a_soft_elastic_part():
    with pytest.raises(ValueError, match="elastic_stiffness c_f"):
        fit_to_bekker(terra.soils.get("dry_sand"), 0.16, (0.01, 0.04), 1e5, 1e-3)
    with pytest.raises(ValueError, match="sinkage_range"):
        fit_to_bekker(terra.soils.get("dry_sand"), 0.16, (0.04, 0.01), 2e8, 1e-3)


def test_closed_form_rejects_non_positive_sinkage_velocity():
    with pytest.raises(ValueError, match="sinkage velocity"):
        closed_form_pressure(0.01, 0.0, SOIL)


@settings(max_examples=100, deadline=None)
@given(st.floats(1e3, 5e4), st.floats(-0.01, 0.05), st.floats(-0.05, 0.05), st.floats(1e6, 1e9), st.floats(1e3, 1e7),
       st.floats(1e5, 5e6), st.floats(-5e3, 5e3))
def test_the_batched_element_is_the_switching_rule_of_the_public_laws(p_dyn, z, z_dot, c_f, eta, mu_v, mu_p):
    from terra.rheology import contact_pressure, element_response, state_derivative
    soil = RheologicalSoil(c_f=c_f, eta=eta, mu_v=mu_v, mu_p=mu_p)
    p, p_dot = element_response(np.array([p_dyn]), np.array([z]), np.array([z_dot]), soil)
    assert math.isclose(float(p[0]), float(contact_pressure(p_dyn, z, z_dot, soil)), rel_tol=1e-12, abs_tol=1e-9)
    assert math.isclose(float(p_dot[0]), float(state_derivative(p_dyn, z, z_dot, soil)), rel_tol=1e-12,
                        abs_tol=1e-6)


def test_steady_rolling_pressure_is_eq22_after_its_transient_and_linear_in_the_rate():
    from terra.rheology_curves import rolling_pressure_law, rolling_sinkage_rate, steady_rolling_pressure
    soil = RheologicalSoil(c_f=2e8, eta=2e6, mu_v=1.2e6, mu_p=2e3)
    z = np.array([0.01, 0.02, 0.04])
    for z_dot in (0.001, 0.01):
        # Eq. (22) integrated by solve_ivp (Eq. 21 at constant z') to z, against the steady-rolling law there
        sol = solve_ivp(lambda t, p: pressure_rate(p, z_dot * t, z_dot, soil), (0, z[-1] / z_dot), [0.0],
                        rtol=1e-10, atol=1e-6, dense_output=True)
        np.testing.assert_allclose(steady_rolling_pressure(z, z_dot, soil), sol.sol(z / z_dot)[0], rtol=1e-6)
    slope = (steady_rolling_pressure(0.02, 0.02, soil) - steady_rolling_pressure(0.02, 0.01, soil)) / 0.01
    assert math.isclose(slope, (soil.mu_v / (soil.c_f + soil.mu_v)) ** 2 * soil.eta, rel_tol=1e-9)
    # a wheel rolling at v loads the soil under its front at z' = v tan(theta); faster rolling, more pressure
    assert math.isclose(float(rolling_sinkage_rate(0.0, 0.4, 0.13, 0.05)), 0.05 * math.tan(0.4), rel_tol=1e-12)
    slow, fast = rolling_pressure_law(soil, 0.4, 0.13, 0.01), rolling_pressure_law(soil, 0.4, 0.13, 0.1)
    assert fast(0.005) > slow(0.005) > quasi_static_pressure(0.005, soil) and float(slow(0.0)) == 0.0


@settings(max_examples=40)
@given(st.floats(1e6, 1e9), st.floats(1e5, 1e7), st.floats(-2e4, 2e4),
       st.lists(st.floats(-0.05, 0.1), min_size=1, max_size=8))
def test_the_contact_copy_of_the_quasi_static_curve_is_the_public_law(c_f, mu_v, mu_p, z):
    # terra.interface keeps p_qs fast for its hot path (no z > 0 mask when mu_p <= 0): the same numbers everywhere,
    # on both sides of mu_p = 0 and of z = 0
    soil = RheologicalSoil(c_f=c_f, eta=3e4, mu_v=mu_v, mu_p=mu_p)
    z = np.array(z + [0.0, -mu_p / mu_v])
    assert np.array_equal(_quasi_static_curve(soil)(z), quasi_static_pressure(z, soil))
