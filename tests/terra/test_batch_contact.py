"""The fused six-wheel evaluation (terra.batch_contact) against the public laws and against per-wheel calls."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import terra
from terra.batch_contact import Kinematics, SoilConstants, soft_soil_forces
from terra.combined_shear import slip_ratios
from terra.contact import contact_forces_at_velocities
from terra.contact_frame import regularised_slip
from terra.interface import RheologicalContact, SoftSoilContact, WheelState
from terra.lateral import LateralSoil, side_wall_bulldozing
from terra.multipass import RepetitiveLoading, reloading_law
from terra.rheology_curves import quasi_static_law
from terra.rheology_fit import fit_to_bekker
from terra.terrain import DeformableTerrain, FlatSurface, Terrain

WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")
CLAY = terra.soils.get("lean_clay_wes_22")          # cohesive: c > 0
LAT = LateralSoil(K_y=SOIL.K, unit_weight=1600 * 3.71)
FIT = fit_to_bekker(SOIL, WHEEL.width, (0.002, 0.05), 2e8, 1e-2).soil


def rutted_terrain():
    ground = DeformableTerrain(FlatSurface(0.0), SOIL, (-1.0, 1.0), (-1.0, 1.0), 0.01, RepetitiveLoading(2e7, 5e8),
                               0.3, 1600.0, 0.0)
    model = SoftSoilContact(WHEEL, None, 300.0, 1e-3, 0.0, transient_shear=False)
    for x in np.linspace(-0.5, 0.5, 11):
        model.record_pass(WheelState([x, 0.0, WHEEL.radius - 0.015], np.eye(3), [0.05, 0, 0], [0, 0.4, 0]), ground,
                          0.15)
    return ground


RUTS = rutted_terrain()


def six_wheels(rng):
    """Six wheels: random sinkage, heading, side slip and spin, plus a locked, a skidding and an airborne one."""
    P = np.column_stack([rng.uniform(-0.4, 0.4, 6), rng.uniform(-0.1, 0.1, 6),
                         WHEEL.radius - rng.uniform(0.002, 0.03, 6)])
    yaw = rng.uniform(-0.5, 0.5, 6)
    R = np.array([[[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]] for a in yaw])
    V = np.column_stack([rng.uniform(0.01, 0.1, 6), rng.uniform(-0.03, 0.03, 6), rng.uniform(-0.01, 0.01, 6)])
    spin = rng.uniform(0.1, 1.2, 6)
    P[5, 2], spin[5] = WHEEL.radius - 0.03, 0.95 * V[5, 0] / WHEEL.radius    # deep, slip -0.05: shear reverses
    V = np.einsum("kij,kj->ki", R, V)
    W = np.einsum("kij,kj->ki", R, np.column_stack([np.zeros(6), spin, np.zeros(6)]))
    W[1] = 0.0                                        # locked wheel: slip -1
    W[2] *= 0.3                                       # skidding: the shear reverses on the arc
    P[3, 2] = WHEEL.radius + 0.01                     # airborne
    return P, R, V, W


def models():
    return [SoftSoilContact(WHEEL, LAT, 2000.0, 5e-3, 0.0), SoftSoilContact(WHEEL, None, 300.0, 1e-3, 0.15),
            RheologicalContact(WHEEL, FIT, LAT, 5e-3, 0.0), RheologicalContact(WHEEL, FIT, LAT, 1e-3, 0.1)]


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from(range(4)), st.sampled_from(["flat", "ruts", "two soils"]))
def test_evaluate_many_equals_evaluate_per_wheel_in_every_field(seed, which, ground):
    rng = np.random.default_rng(seed)
    model = models()[which]
    terrain = {"flat": Terrain(FlatSurface(0.0), SOIL), "ruts": RUTS,
               "two soils": Terrain(FlatSurface(0.0), lambda x, y: SOIL if x < 0 else CLAY)}[ground]
    P, R, V, W = six_wheels(rng)
    if ground == "ruts":                              # the same sinkage below the rutted surface
        P[[0, 1, 2, 4, 5], 2] -= RUTS.rut_depth(P[[0, 1, 2, 4, 5], 0], P[[0, 1, 2, 4, 5], 1])
    S = np.tile(model.initial_state(), (6, 1)) + rng.uniform(0.0, 2e4, (6, model.n_states))
    f, m, sd, out = model.evaluate_many(0.0, P, R, V, W, S, terrain)
    assert not out.in_contact[3] and np.all(f[3] == 0) and np.all(m[3] == 0)
    for k in range(6):
        fk, mk, sdk, ok = model.evaluate(0.0, WheelState(P[k], R[k], V[k], W[k]), S[k], terrain)
        for a, b in ((f, fk), (m, mk), (sd, sdk)):
            np.testing.assert_allclose(a[k], b, rtol=1e-12, atol=1e-12 * (np.max(np.abs(a), initial=0.0) + 1e-300))
        for name, value in ok.__dict__.items():
            batch = np.asarray(getattr(out, name), dtype=float)
            np.testing.assert_allclose(batch[k], np.asarray(value, dtype=float), rtol=1e-12,
                                       atol=1e-12 * (np.max(np.abs(batch)) + 1e-300), err_msg=name)


SOILS = [SOIL, CLAY, terra.soils.get("marssim_sand"), terra.soils.get("lunar_nominal")]


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from([0.0, 0.2]), st.sampled_from(["virgin", "rut", "kink"]),
       st.booleans(), st.booleans())
def test_fused_kernel_is_the_public_laws_per_wheel(seed, exit_angle, ground, per_wheel_soils, history):
    """The fused kernel against the public laws, one wheel at a time (terra.contact.contact_forces_at_velocities
    and terra.lateral.side_wall_bulldozing with the same pressure law): random soils (one for all wheels or one per
    wheel, slip-sinkage included), entry angles, rim speeds and centre velocities of every sign (driving, skidding
    with a shear reversal, locked, spinning against the travel, creeping below v_floor, sliding sideways), exit
    angles, ruts (Wong's reloading line with its kink), the quasi-static curve with its threshold, shear history."""
    rng = np.random.default_rng(seed)
    k, floor = 8, 2e-3
    soils = [SOILS[j] for j in rng.integers(0, len(SOILS), k)] if per_wheel_soils else [SOILS[seed % 4]] * k
    sc = SoilConstants.stack([SoilConstants.of(s_, WHEEL) for s_ in soils]) if per_wheel_soils else \
        SoilConstants.of(soils[0], WHEEL)
    theta_1 = rng.uniform(0.02, 1.2, k)
    rim = rng.choice([1.0, -1.0], k) * rng.uniform(0.0, 0.1, k) * rng.choice([1.0, 1.0, 0.01, 0.0], k)
    v_x = rim * rng.uniform(0.0, 2.0, k) + rng.normal(0.0, 0.01, k) * rng.choice([1.0, 0.0, 0.1], k)
    v_y = rng.normal(0.0, 0.02, k) * rng.choice([1.0, 0.0], k)
    v_x[0], rim[0] = 0.05, 0.95 * 0.05          # skidding at -0.05: the shear reverses on the arc
    theta_1[0] = 0.9
    rolling, s_x, s_y = slip_ratios(rim, v_x, v_y, floor)
    slip = regularised_slip(v_x, rim, 1.0, floor)[0]
    share = v_y / np.maximum(np.hypot(v_x, v_y), floor)
    h = (rng.normal(0.0, 0.01, k), rng.normal(0.0, 0.005, k)) if history else None
    K_e = 0.1 * sc.K if history else None
    z = WHEEL.radius * (1 - np.cos(theta_1))
    bekker = np.array([s_.k_c / WHEEL.width + s_.k_phi for s_ in soils])[:, None]
    n = np.array([s_.n + s_.n_1 * max(i, 0) + s_.n_2 * max(-i, 0) for s_, i in zip(soils, slip)])[:, None]
    virgin = (lambda zp: bekker * np.maximum(zp, 0.0) ** n)
    if ground == "rut":
        z_s, z_u = (0.5 * z)[:, None], (1.2 * z)[:, None]
        law = reloading_law(z_s, z_u, virgin(z_u), np.full((k, 1), 3e7), virgin)
    elif ground == "kink":
        law = quasi_static_law(FIT)
    else:
        law = virgin
    kin = Kinematics(rolling, s_x, s_y, slip, share, *(h if history else (None, None)))
    got = soft_soil_forces(WHEEL, sc, theta_1, kin, exit_angle, law, LAT, z, K_e)
    for j in range(k):
        if ground == "rut":
            law_j = reloading_law(z_s[j, 0], z_u[j, 0], float(virgin(z_u)[j, 0]), 3e7,
                                  lambda zp, j=j: bekker[j, 0] * np.maximum(zp, 0.0) ** n[j, 0])
        elif ground == "kink":
            law_j = law
        else:
            law_j = lambda zp, j=j: bekker[j, 0] * np.maximum(zp, 0.0) ** n[j, 0]
        ref = contact_forces_at_velocities(WHEEL, soils[j], theta_1[j], rim[j], v_x[j], v_y[j], speed_floor=floor,
                                           exit_angle=exit_angle, pressure=law_j, lateral_modulus=LAT.K_y,
                                           shear_history=(h[0][j], h[1][j], 0.1 * soils[j].K) if history else None)
        side = ref.lateral_shear + side_wall_bulldozing(WHEEL, soils[j], LAT, theta_1[j], share[j],
                                                        exit_angle=exit_angle)
        expected = (ref.normal_force, ref.drawbar_pull, ref.torque, ref.rolling_resistance, side,
                    float(law_j(np.array(z[j]))))
        values = (got.normal_force, got.drawbar_pull, got.torque, got.rolling_resistance, got.lateral_force,
                  got.p_bottom)
        scale = max(abs(x) for x in expected)
        for value, want in zip(values, expected):
            assert abs(value[j] - want) <= 1e-11 * scale, (j, [float(v[j]) for v in values], expected)


def test_airborne_wheel_has_no_side_force_even_with_an_exit_angle_on_cohesive_soil():
    # theta_1 = 0: no arc in front or behind (the rear arc exists only behind a wheel that has sunk in)
    kin = Kinematics(np.ones(1), np.array([0.2]), np.array([0.5]), np.array([0.2]), np.array([0.4]))
    out = soft_soil_forces(WHEEL, SoilConstants.of(CLAY, WHEEL), np.zeros(1), kin, 0.3,
                           terra.contact.bekker_law(WHEEL, CLAY), LAT, np.zeros(1))
    assert all(float(getattr(out, f)[0]) == 0.0 for f in ("normal_force", "drawbar_pull", "torque",
                                                          "rolling_resistance", "lateral_force", "p_bottom"))


def test_soil_constants_stack_per_wheel():
    a, b = SoilConstants.of(SOIL, WHEEL), SoilConstants.of(CLAY, WHEEL)
    both = SoilConstants.stack([a, b, a])
    assert both.c.shape == (3, 1) and both.c[1, 0] == CLAY.c and both.K[2, 0] == SOIL.K
    assert math.isclose(a.D_1, terra.lateral.bulldozing_coefficients(SOIL.phi)[0], rel_tol=1e-15)


def test_soil_constants_cache_stays_bounded_for_a_soil_map_that_builds_new_soils():
    model = SoftSoilContact(WHEEL, LAT, 300.0, 1e-3, 0.0)
    fresh = Terrain(FlatSurface(0.0), lambda x, y: terra.Soil(**SOIL.__dict__))      # a new object every call
    ws = WheelState([0.0, 0.0, WHEEL.radius - 0.01], np.eye(3), [0.05, 0, 0], [0, 0.5, 0])
    S = model.initial_state()
    ref = model.evaluate(0.0, ws, S, Terrain(FlatSurface(0.0), SOIL))[0]
    for _ in range(100):
        f = model.evaluate(0.0, ws, S, fresh)[0]
    assert len(model._constants) <= 64
    np.testing.assert_array_equal(f, ref)
