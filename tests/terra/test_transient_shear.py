"""Transient shear (terra.transient_shear): the contact deflection builds with the rim's travel, the steady laws
are its steady state, and a driven wheel settles instead of ringing."""
import math

import numpy as np
from hypothesis import given, settings, strategies as st
from scipy.integrate import solve_ivp

import terra
from terra.interface import RheologicalContact, SoftSoilContact, WheelState
from terra.lateral import LateralSoil
from terra.rheology_fit import fit_to_bekker
from terra.terrain import FlatSurface, Terrain
from terra.transient_shear import NON_LAGGING, deflection_rate, relaxation_length, rim_speed_scale, \
    transient_slip_ratio

WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")
FLAT = Terrain(FlatSurface(0.0), SOIL)
LAT = LateralSoil(SOIL.K, 1600 * 3.71)
FLOOR = 1e-3


def wheel(z, v_x, rim, v_y=0.0):
    return WheelState([0.0, 0.0, WHEEL.radius - z], np.eye(3), [v_x, v_y, 0.0], [0.0, rim / WHEEL.radius, 0.0])


def test_the_deflection_relaxes_with_the_transit_time():
    # closed form of u' = v_s - (D / L) u at constant inputs: u = u_ss + (u_0 - u_ss) exp(-t D / L), u_ss = L v_s / D
    v_s, D, L = 0.01, 0.05, 0.065
    sol = solve_ivp(lambda t, u: deflection_rate(u, v_s, D, L), (0.0, 5.0), [0.0], rtol=1e-10, atol=1e-14,
                    dense_output=True)
    t = np.linspace(0.0, 5.0, 11)
    np.testing.assert_allclose(sol.sol(t)[0], L * v_s / D * -np.expm1(-t * D / L), rtol=1e-8, atol=1e-14)
    # the laws see the steady slip ratio v_s / D in steady state; beta of a step at once
    assert math.isclose(transient_slip_ratio(L * v_s / D, v_s, D, L), v_s / D, rel_tol=1e-14)
    assert math.isclose(transient_slip_ratio(0.0, v_s, D, L), NON_LAGGING * v_s / D, rel_tol=1e-14)
    # the transit time L / D of MER at 0.05 m/s with a 0.5 rad arc: 1.3 s
    assert math.isclose(float(relaxation_length(0.5, 0.0, 0.13) / rim_speed_scale(0.05, FLOOR)), 1.3, rel_tol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.002, 0.03), st.floats(-0.1, 0.1), st.floats(-0.1, 0.1), st.floats(-0.03, 0.03))
def test_at_its_steady_deflection_the_transient_contact_is_the_steady_one(z, v_x, rim, v_y):
    steady = SoftSoilContact(WHEEL, LAT, 0.0, FLOOR, 0.0, transient_shear=False)
    transient = SoftSoilContact(WHEEL, LAT, 0.0, FLOOR, 0.0)
    theta_1 = math.acos(1 - z / WHEEL.radius)
    L, D = relaxation_length(theta_1, 0.0, WHEEL.radius), rim_speed_scale(rim, FLOOR)
    state = [L / D * (rim - v_x), L / D * v_y]                 # u_bar = L v_s / D
    f_s, m_s, _, _ = steady.evaluate(0.0, wheel(z, v_x, rim, v_y), [], FLAT)
    f_t, m_t, rate, _ = transient.evaluate(0.0, wheel(z, v_x, rim, v_y), state, FLAT)
    scale = np.abs(np.concatenate([f_s, m_s])).max()
    np.testing.assert_allclose(np.concatenate([f_t, m_t]), np.concatenate([f_s, m_s]), atol=1e-10 * scale)
    np.testing.assert_allclose(rate, 0.0, atol=1e-15)


def test_drive_away_from_rest_builds_the_traction_over_the_transit_time():
    # a wheel at the 108 N sinkage starts turning at 0.05 m/s while its centre is held: the steady law gives the
    # full traction of slip 1 at once; with the deflection only the rim's geometric shear (Eq. 12 at zero slip)
    # and the non-lagging fraction act at once, the slip part builds up over the transit time L / D
    z = terra.steady_state(WHEEL, SOIL, 108.0, 0.0).sinkage
    model = SoftSoilContact(WHEEL, None, 0.0, FLOOR, 0.0)
    ws = wheel(z, 0.0, 0.05)
    F_ss = SoftSoilContact(WHEEL, None, 0.0, FLOOR, 0.0, transient_shear=False).evaluate(0.0, ws, [], FLAT)[0][0]
    sol = solve_ivp(lambda t, u: model.evaluate(t, ws, u, FLAT)[2], (0.0, 10.0), model.initial_state(),
                    rtol=1e-9, atol=1e-12, dense_output=True)
    transit = float(relaxation_length(math.acos(1 - z / WHEEL.radius), 0.0, WHEEL.radius) / 0.05)
    t = np.linspace(0.0, 10.0, 201)
    pull = np.array([model.evaluate(0.0, ws, sol.sol(tk), FLAT)[0][0] for tk in t])
    assert 1.3 < transit < 1.6             # at 108 N; 1.3 s at 60 N
    assert pull[0] < 0.6 * F_ss and np.all(np.diff(pull) > 0)            # no jump to the steady traction
    # the slip part: 63 % of its rise within 0.5 to 2 transit times, the steady traction after 10 s
    t_63 = np.interp(pull[0] + 0.632 * (F_ss - pull[0]), pull, t)
    assert 0.5 * transit < t_63 < 2.0 * transit
    assert math.isclose(pull[-1], F_ss, rel_tol=1e-3)


def test_a_driven_wheel_with_a_constant_torque_settles_on_the_tpm():
    # the single-wheel testbed in miniature: 60 N, 2 N m ramped in, centre at 0.05 m/s, wheel inertia 0.021 kg m^2.
    # A pure lag (beta = 0) ends in a limit cycle here (omega between -1 and 3.4 rad/s)
    model = SoftSoilContact(WHEEL, None, 300.0, FLOOR, 0.0)
    tpm = terra.tpm(WHEEL, SOIL, 60.0, 2.0)
    m = 60.0 / 3.71

    def rhs(t, y):        # y: centre height, its rate, spin, deflection; load and torque ramped in over 1 s
        u = 1.0 if t >= 1.0 else 0.5 * (1 - math.cos(math.pi * t))
        ws = WheelState([0.0, 0.0, y[0]], np.eye(3), [0.05, 0.0, y[1]], [0.0, y[2], 0.0])
        f, tq, sd, _ = model.evaluate(t, ws, y[3:], FLAT)
        return np.concatenate([[y[1], (f[2] - 60.0 * u) / m, (2.0 * u + tq[1]) / 0.021], sd])

    y0 = np.concatenate([[WHEEL.radius, 0.0, 0.05 / WHEEL.radius], model.initial_state()])   # touching the soil
    sol = solve_ivp(rhs, (0.0, 6.0), y0, method="LSODA", rtol=1e-7, atol=1e-9, max_step=0.02)
    assert sol.status == 0
    slip = 1 - 0.05 / (WHEEL.radius * sol.y[2])
    late = sol.t > 5.0
    assert np.all(np.abs(slip[late] - tpm.slip) < 1e-3 * abs(tpm.slip) + 1e-4)


def test_the_rheological_contact_carries_the_deflection_after_p_dyn():
    fit = fit_to_bekker(SOIL, WHEEL.width, (0.005, 0.03), 2e8, 1e-3).soil
    model = RheologicalContact(WHEEL, fit, None, FLOOR, 0.0)
    ws = wheel(0.012, 0.04, 0.05)
    rate = model.evaluate(0.0, ws, [fit.mu_p, 0.0, 0.0], FLAT)[2]
    shear = model.state_layout.index("shear_x")
    # from zero deflection the state grows at the slip velocity r omega - v_x
    assert math.isclose(rate[shear], 0.01, rel_tol=1e-12) and rate[model.state_layout.index("shear_y")] == 0.0
