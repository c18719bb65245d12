"""The contact quadrature rule (terra.quadrature): exactness, breaks, and pressure laws with a kink."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import terra
from terra.multipass import reloading_law, reloading_pressure, rut_depth
from terra.quadrature import DW, N_NODES, N_PLAIN, U3, WV, V, contact_rule, front_break, rear_image, \
    shared_stress_index
from terra.rheology_curves import quasi_static_law, quasi_static_pressure
from terra.rheology_fit import fit_to_bekker
from terra.stress_distribution import equivalent_front_angle
from tests.terra.reference_integrals import velocity_integrals

WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")


def test_the_rule_tables_integrate_what_they_should():
    # end-clustered rule: int_0^1 of a power (1 - theta)^p maps to u^(3p+2) 3, exact for the Gauss degree
    assert math.isclose(DW.sum(), 1.0, rel_tol=1e-14) and math.isclose(WV.sum(), 1.0, rel_tol=1e-14)
    assert math.isclose((DW * U3**5).sum(), 1 / 6, rel_tol=1e-13)
    np.testing.assert_allclose(V[::-1], 1.0 - V, atol=1e-15)          # symmetric: the rear plain nodes share stress


@settings(max_examples=50)
@given(st.floats(0.05, 1.5), st.floats(0.0, 1.0), st.floats(0.0, 0.5), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_breaks_split_the_arc_without_changing_its_length(theta_1, m_frac, theta_2, f_frac, r_frac):
    t1, t2 = np.array([[theta_1]]), theta_2
    tm = m_frac * t1
    front = np.array([[tm[0, 0] + f_frac * (theta_1 - tm[0, 0])]])
    rear = np.array([[-theta_2 + r_frac * (tm[0, 0] + theta_2)]])
    theta, w = contact_rule(t1, tm, t2, front, rear)
    assert theta.shape == (1, 2 * (N_NODES + N_PLAIN))
    assert math.isclose(w.sum(), theta_1 + theta_2, rel_tol=1e-12, abs_tol=1e-15)
    assert np.all(theta <= theta_1 + 1e-15) and np.all(theta >= -theta_2 - 1e-15)
    # a cubic is integrated exactly on every piece
    exact = (theta_1**4 - theta_2**4) / 4
    assert math.isclose((w * theta**3).sum(), exact, rel_tol=1e-10, abs_tol=1e-14)


@settings(max_examples=50)
@given(st.floats(0.1, 1.3), st.floats(0.1, 0.9), st.floats(0.0, 0.4), st.floats(0.01, 0.99))
def test_the_rear_image_of_a_front_break_carries_its_stress(theta_1, m_frac, theta_2, k_frac):
    theta_m = m_frac * theta_1
    theta_k = theta_m + k_frac * (theta_1 - theta_m)
    back = rear_image(theta_k, theta_1, theta_m, theta_2)
    assert math.isclose(equivalent_front_angle(back, theta_1, theta_m, theta_2), theta_k, rel_tol=1e-12)
    # the shared-stress index maps each rear node onto a front node with the same Wong-Reece stress angle
    t1, tm = np.array([[theta_1]]), np.array([[theta_m]])
    theta, _ = contact_rule(t1, tm, theta_2, np.array([[theta_k]]), np.array([[back]]))
    n_half = N_NODES + N_PLAIN
    star = equivalent_front_angle(theta[:, n_half:], t1, tm, theta_2)
    np.testing.assert_allclose(theta[0, shared_stress_index(1)][n_half:], star[0], atol=1e-13)


@settings(max_examples=50)
@given(st.lists(st.floats(0.0, 1.5), min_size=1, max_size=6), st.floats(0.0, 1.0), st.floats(1e-9, 0.3))
def test_one_kink_for_all_wheels_gives_the_breaks_of_per_wheel_kinks(theta_1, m_frac, z_k):
    # front_break takes a float kink (the rheological curve's threshold) on a shorter path: the same angles
    t1 = np.array(theta_1)[:, None]
    tm = m_frac * t1
    assert np.array_equal(front_break(t1, tm, z_k, 0.13), front_break(t1, tm, np.full_like(t1, z_k), 0.13))


def test_a_kink_outside_the_front_region_is_no_break():
    assert front_break(0.5, 0.2, 0.13 * (np.cos(0.1) - np.cos(0.5)), 0.13) == 0.2     # behind theta_m
    assert front_break(0.5, 0.2, -1.0, 0.13) == 0.2 and front_break(0.5, 0.2, 0.0, 0.13) == 0.2


def _relative_errors(law, theta_1, slip, breaks):
    f = terra.contact_forces(WHEEL, SOIL, theta_1, slip, pressure=law)
    ref = velocity_integrals(WHEEL.radius, WHEEL.width, 0.0, SOIL.k_c, SOIL.k_phi, SOIL.n, SOIL.c, SOIL.phi, SOIL.K,
                             SOIL.a_0, SOIL.a_1, theta_1, slip, 0.0, 1.0, 1.0 - slip, 0.0, 0.0, breaks=breaks,
                             pressure=law)
    return max(abs(f.normal_force / ref[0] - 1), abs(f.torque / ref[3] - 1), abs(f.drawbar_pull / (ref[1] - ref[2]) - 1))


def _image_breaks(theta_1, slip, z_k):
    theta_m = (SOIL.a_0 + SOIL.a_1 * slip) * theta_1
    theta_k = math.acos(math.cos(theta_1) + z_k / WHEEL.radius)
    return [theta_k, (theta_1 - theta_k) * theta_m / (theta_1 - theta_m)]


@pytest.mark.parametrize("z_e", [0.002, 0.004, 0.008])
def test_a_rut_reloading_line_meeting_the_virgin_curve_is_integrated_to_1e_10(z_e):
    # the first wheel sank 14.1 mm (60 N, dry sand); Wong's line (PLACEHOLDER k_0, A_u) meets the virgin curve at
    # z_u; without the split the error was 1.7e-5 to 2.0e-3 (drawbar pull at 2 mm)
    bekker = terra.contact.bekker_law(WHEEL, SOIL)
    z_u = 0.0141
    p_u, k_u = float(bekker(z_u)), 2e7 + 5e8 * z_u
    z_s = float(rut_depth(z_u, p_u, k_u))
    theta_1, slip = math.acos(1 - z_e / WHEEL.radius), 0.2
    breaks = _image_breaks(theta_1, slip, z_u - z_s)
    assert _relative_errors(reloading_law(z_s, z_u, p_u, k_u, bekker), theta_1, slip, breaks) < 1e-10
    plain = lambda z: reloading_pressure(z_s + z, z_u, p_u, k_u, bekker)
    assert _relative_errors(plain, theta_1, slip, breaks) > 1e-6            # the kink is what the split is for


@pytest.mark.parametrize("z", [0.005, 0.012, 0.02])
def test_the_quasi_static_curve_with_its_threshold_is_integrated_to_1e_10(z):
    fit = fit_to_bekker(SOIL, WHEEL.width, (0.002, 0.05), 2e8, 1e-2).soil          # mu_p < 0: z_0 = 0.66 mm
    law = quasi_static_law(fit)
    theta_1, slip = math.acos(1 - z / WHEEL.radius), 0.2
    breaks = _image_breaks(theta_1, slip, law.kink)
    assert _relative_errors(law, theta_1, slip, breaks) < 1e-10
    assert _relative_errors(lambda zz: quasi_static_pressure(zz, fit), theta_1, slip, breaks) > 1e-6
