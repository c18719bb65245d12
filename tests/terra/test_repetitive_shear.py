"""Repetitive shear in ruts (terra.repetitive_shear) and one unloading law per soil model (terra.multipass)."""
import math

import numpy as np
from hypothesis import given, settings, strategies as st
from scipy.optimize import brentq

import terra
from terra.interface import RheologicalContact, SoftSoilContact, WheelState
from terra.multipass import RepetitiveLoading
from terra.repetitive_shear import reloaded_displacement
from terra.rheology_fit import fit_to_bekker
from terra.terrain import DeformableTerrain, FlatSurface

WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")
LAW = RepetitiveLoading(2e7, 5e8)           # PLACEHOLDER unloading stiffness (the single-wheel testbed's default)


@settings(max_examples=200)
@given(st.floats(-0.05, 0.05), st.floats(-0.05, 0.05), st.floats(-0.03, 0.03), st.floats(-0.03, 0.03),
       st.floats(1e-4, 0.01))
def test_reloaded_soil_mobilises_at_least_its_virgin_displacement_and_at_most_the_history_more(j_x, j_y, h_x, h_y,
                                                                                            K_e):
    j_m = float(reloaded_displacement(j_x, j_y, h_x, h_y, K_e))
    size = math.hypot(j_x, j_y)
    along = max((h_x * j_x + h_y * j_y) / size, 0.0) if size > 0 else 0.0
    assert size - 1e-15 <= j_m <= size + along + 1e-15
    # virgin soil, and shear against the history: no gain; at rest: nothing mobilised
    assert float(reloaded_displacement(j_x, j_y, 0.0, 0.0, K_e)) == float(np.hypot(j_x, j_y))
    assert float(reloaded_displacement(0.0, 0.0, h_x, h_y, K_e)) == 0.0
    if along == 0.0:
        assert j_m == float(np.hypot(j_x, j_y))


def test_far_beyond_the_reload_displacement_the_soil_continues_its_virgin_curve_from_the_history():
    assert math.isclose(float(reloaded_displacement(0.05, 0.0, 0.013, 0.0, 0.002)), 0.063, rel_tol=1e-9)
    # the history counts only along the new shear: at 90 deg nothing, at 60 deg half
    assert float(reloaded_displacement(0.0, 0.05, 0.013, 0.0, 1e-6)) == 0.05
    assert math.isclose(float(reloaded_displacement(0.025, 0.025 * math.sqrt(3), 0.013, 0.0, 1e-6)), 0.0565,
                        rel_tol=1e-9)


def _rut_and_second_pass(model, law):
    """A first wheel at the TPM of 60 N, 2 N m commits its rut along x (0.05 m/s); returns the terrain and the
    steady state of a second wheel at x = 0 in that rut: (drawbar pull at slip 0.2, slip for 2 N m)."""
    ground = DeformableTerrain(FlatSurface(0.0), SOIL, (-1.0, 1.0), (-0.3, 0.3), 0.005, law, 0.5, 1600.0, 0.0)
    first = terra.tpm(WHEEL, SOIL, 60.0, 2.0)

    def ws(x, depth, slip):
        return WheelState([x, 0.0, WHEEL.radius - depth], np.eye(3), [0.05, 0.0, 0.0],
                          [0.0, 0.05 / (WHEEL.radius * (1 - slip)), 0.0])

    for x in np.arange(-0.6, 0.8, 0.01):
        model.record_pass(ws(x, first.sinkage, first.slip), ground, 0.03)
    z_s = float(ground.rut_depth(0.0, 0.0))
    S = model.initial_state()

    def out(slip, z):
        return model.evaluate(0.0, ws(0.0, z_s + z, slip), S, ground)[3]

    def steady(slip):
        z = brentq(lambda z: out(slip, z).normal_force - 60.0, 1e-6, 0.05, xtol=1e-13)
        return out(slip, z)

    s_2 = brentq(lambda s: -steady(s).spin_torque - 2.0, 0.0, 0.999, xtol=1e-10)
    return ground, steady(0.2), s_2, first


def test_a_following_wheel_gains_net_traction_in_the_rut():
    """Single-wheel multipass on dry sand (60 N, 2 N m, Wong's PLACEHOLDER unloading line). Before the rut kept its
    shear the second pass at slip 0.2 pulled -1.39 N against the first pass's -0.41 N and needed slip 0.89 instead
    of 0.27 for the same 2 N m, the opposite of multipass tests (Holm 1969): the stiff rut gives a short arc that
    mobilised little shear. With the displacement the first wheel left (about 13 mm, against K = 20 mm):"""
    model = SoftSoilContact(WHEEL, None, 0.0, 1e-3, 0.0, transient_shear=False)
    ground, second, s_2, first = _rut_and_second_pass(model, LAW)
    first_at_02 = terra.steady_state(WHEEL, SOIL, 60.0, 0.2)
    assert math.isclose(first_at_02.drawbar_pull, -0.4075, abs_tol=5e-4)          # the first pass, unchanged
    assert second.longitudinal_force > first_at_02.drawbar_pull + 5.0                # net traction gained
    assert s_2 < first.slip                                                          # less slip for 2 N m
    # the history the rut keeps: the first wheel's shear displacement at its exit, Eq. 12 at theta = 0
    theta_1, k = first.entry_angle, 1 - first.slip
    j_exit = WHEEL.radius * (theta_1 - k * math.sin(theta_1))
    assert math.isclose(float(ground.shear_history(0.0, 0.0)[0]), j_exit, rel_tol=1e-9)


class MidPlaneContact(SoftSoilContact):
    """The soft-soil contact reading the ruts under its mid-plane only (before it read them across its width)."""

    def reading_width(self):
        return None


def test_without_the_history_the_second_pass_loses_traction_as_before():
    # the identity that pins the history as the cause: a rut whose history is wiped gives the old numbers (read at
    # the mid-plane, as then), and across the wheel's width the same loss against the first pass (-0.41 N)
    for model, expected in ((MidPlaneContact(WHEEL, None, 0.0, 1e-3, 0.0, transient_shear=False), -1.3855),
                            (SoftSoilContact(WHEEL, None, 0.0, 1e-3, 0.0, transient_shear=False), None)):
        ground, second, s_2, _ = _rut_and_second_pass(model, LAW)
        ground.shear_x[:] = ground.shear_y[:] = 0.0
        z_s = float(ground.rut_depth(0.0, 0.0))
        ws = lambda z: WheelState([0.0, 0.0, WHEEL.radius - z_s - z], np.eye(3), [0.05, 0.0, 0.0],
                                  [0.0, 0.05 / (WHEEL.radius * 0.8), 0.0])
        z = brentq(lambda z: model.evaluate(0.0, ws(z), [], ground)[3].normal_force - 60.0, 1e-6, 0.05, xtol=1e-13)
        pull = model.evaluate(0.0, ws(z), [], ground)[3].longitudinal_force
        if expected is not None:
            assert math.isclose(pull, expected, abs_tol=5e-4)
        else:
            assert pull < -0.4075 - 0.9


def test_a_wheel_parked_in_a_rut_feels_no_shear():
    model = SoftSoilContact(WHEEL, None, 0.0, 1e-3, 0.0, transient_shear=False)
    ground = _rut_and_second_pass(model, LAW)[0]
    z_s = float(ground.rut_depth(0.0, 0.0))
    at_rest = WheelState([0.0, 0.0, WHEEL.radius - z_s - 0.003], np.eye(3), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    out = model.evaluate(0.0, at_rest, [], ground)[3]
    assert out.normal_force > 0 and out.longitudinal_force == 0.0 and out.spin_torque == 0.0


def test_the_rheological_soil_unloads_along_its_own_stiffness_whatever_the_terrain_says():
    # one soil, one unloading law: the element unloads along c_f (k_0 = c_f, A_u = 0); the steady soft-soil contact
    # follows the terrain's Wong line
    fit = fit_to_bekker(SOIL, WHEEL.width, (0.002, 0.05), 2e8, 1e-2).soil
    for model, k_u in ((RheologicalContact(WHEEL, fit, None, 1e-3, 0.0), lambda z_u: fit.c_f),
                       (SoftSoilContact(WHEEL, None, 0.0, 1e-3, 0.0), LAW.unloading_stiffness)):
        ground = DeformableTerrain(FlatSurface(0.0), SOIL, (-0.5, 0.5), (-0.3, 0.3), 0.01, LAW, 0.3, 1600.0, 0.0)
        ws = WheelState([0.1, 0.0, WHEEL.radius - 0.012], np.eye(3), [0.05, 0.0, 0.0], [0.0, 0.45, 0.0])
        assert model.record_pass(ws, ground, 0.1) > 0
        i, j = np.unravel_index(np.argmax(ground.z_u), ground.z_u.shape)
        z_u, p_u = ground.z_u[i, j], ground.p_u[i, j]
        assert math.isclose(ground.layer_thickness - ground.thickness[i, j], z_u - p_u / k_u(z_u), rel_tol=1e-12)
        assert math.isclose(float(ground.k_u[i, j]), k_u(z_u), rel_tol=1e-12)
        # read at a cell centre whose eight neighbours are rutted as well (the reading takes nine cells,
        # terra.cell_reading): the slope of the same line, k_u affine in z_u
        rutted = ground.z_u > 0.0
        interior = rutted[1:-1, 1:-1] & rutted[:-2, 1:-1] & rutted[2:, 1:-1] & rutted[1:-1, :-2] & rutted[1:-1, 2:]
        interior &= rutted[:-2, :-2] & rutted[2:, 2:] & rutted[:-2, 2:] & rutted[2:, :-2]
        i, j = np.argwhere(interior)[0] + 1
        _, z_u_read, _, k_u_read = ground.loading_state(*(a[i, j] for a in ground.cell_centres()))
        assert math.isclose(float(k_u_read), k_u(float(z_u_read)), rel_tol=1e-12)
