"""Tests of terra.lateral: side force at a slip angle (Ishigami et al. 2007)."""
import math

import numpy as np
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

import terra
from terra.lateral import LateralSoil, bulldozing_coefficients, lateral_force
from terra.pressure_sinkage import bekker_pressure

WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")
LAT = LateralSoil(K_y=0.01, unit_weight=1600 * 9.81)


@settings(max_examples=30)
@given(st.floats(0.05, 1.2), st.floats(-0.9, 0.9), st.floats(-1.4, 1.4))
def test_zero_at_zero_slip_angle_and_odd_in_slip_angle(theta_1, slip, beta):
    f = lateral_force(WHEEL, SOIL, LAT, theta_1, slip, np.array([beta, -beta, 0.0])).lateral_force
    assert f[2] == 0.0
    assert f[0] == -f[1]
    assert np.sign(f[0]) == -np.sign(beta)              # opposes the lateral velocity


def test_grows_with_slip_angle():
    beta = np.radians(np.arange(1.0, 60.0, 4.0))
    f = lateral_force(WHEEL, SOIL, LAT, 0.45, 0.2, beta).lateral_force
    assert np.all(np.diff(np.abs(f)) > 0)


def test_lateral_shear_equals_quadrature_of_the_stress():
    # independent oracle: scipy quad of r b tau_y over the contact with the Wong-Reece stress built here
    theta_1, slip, beta = 0.45, 0.2, math.radians(15)
    r, b = WHEEL.radius, WHEEL.width
    theta_m = (SOIL.a_0 + SOIL.a_1 * slip) * theta_1

    def sigma(t):
        t_eq = t if t >= theta_m else theta_1 - t / theta_m * (theta_1 - theta_m)
        return bekker_pressure(r * (math.cos(t_eq) - math.cos(theta_1)), SOIL.k_c, SOIL.k_phi, SOIL.n, b)

    def tau_y(t):
        j_y = r * (1 - slip) * (theta_1 - t) * math.tan(beta)
        return (SOIL.c + sigma(t) * math.tan(SOIL.phi)) * (1 - math.exp(-j_y / LAT.K_y))

    expected = r * b * (quad(tau_y, 0, theta_m)[0] + quad(tau_y, theta_m, theta_1)[0])
    f = lateral_force(WHEEL, SOIL, LAT, theta_1, slip, beta)
    assert math.isclose(-f.shear, expected, rel_tol=1e-5)


def test_bulldozing_equals_quadrature_and_vanishes_without_soil_weight_and_cohesion():
    theta_1, beta = 0.45, math.radians(20)
    r = WHEEL.radius
    D_1, D_2 = bulldozing_coefficients(SOIL.phi)

    def integrand(t):
        h = r * (math.cos(t) - math.cos(theta_1))
        return D_1 * (SOIL.c * h + 0.5 * D_2 * LAT.unit_weight * h**2) * (r - h * math.cos(t))

    expected = math.sin(beta) * quad(integrand, 0, theta_1)[0]
    assert math.isclose(-lateral_force(WHEEL, SOIL, LAT, theta_1, 0.2, beta).bulldozing, expected, rel_tol=1e-5)
    dry = SOIL.replace(c=0.0)
    weightless = LateralSoil(K_y=0.01, unit_weight=0.0)
    assert lateral_force(WHEEL, dry, weightless, theta_1, 0.2, beta).bulldozing == 0.0


def test_bulldozing_coefficients_at_zero_friction():
    # X_c = 45 deg: D_1 = cot 45 + tan 45 = 2, D_2 = cot 45 + cot^2 45 tan 0 = 1
    D_1, D_2 = bulldozing_coefficients(1e-12)
    assert math.isclose(D_1, 2.0, rel_tol=1e-9) and math.isclose(D_2, 1.0, rel_tol=1e-9)


def test_locked_wheel_mobilises_nearly_the_full_lateral_shear_and_stays_continuous():
    # slip -1: v/(r omega) is infinite; capped at LATERAL_RATIO_CAP the shear approaches c + sigma tan(phi)
    def full(beta):
        return lateral_force(WHEEL, SOIL, LateralSoil(K_y=1e-9, unit_weight=LAT.unit_weight), 0.45, -1.0, beta).shear

    def locked(beta):
        return lateral_force(WHEEL, SOIL, LAT, 0.45, -1.0, beta).shear

    assert 0.95 < locked(math.radians(5)) / full(math.radians(5)) < 1.0
    assert 0.995 < locked(math.radians(30)) / full(math.radians(30)) < 1.0
    # ... and no jump at beta = 0 (the uncapped law would give the full shear at any beta != 0)
    assert abs(locked(1e-9)) < 1e-4 * abs(full(1e-9))


def test_bad_slip_angle_is_rejected():
    import pytest
    with pytest.raises(ValueError, match="slip angle beta"):
        lateral_force(WHEEL, SOIL, LAT, 0.45, 0.2, 2.0)
