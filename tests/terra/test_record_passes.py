"""record_passes, the six ruts of a rover in one call, against record_pass wheel by wheel (to 1e-12)."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import terra
from terra.interface import RheologicalContact, SoftSoilContact, WheelState
from terra.multipass import RepetitiveLoading
from terra.rheology_fit import fit_to_bekker
from terra.terrain import DeformableTerrain, FlatSurface, SlopeSurface

WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")
FIT = fit_to_bekker(SOIL, WHEEL.width, (0.002, 0.05), 2e8, 1e-2).soil
FIELDS = ("thickness", "rho", "z_u", "p_u", "k_u", "shear_x", "shear_y")
MODELS = {"soft, transient shear": SoftSoilContact(WHEEL, None, 300.0, 1e-3, 0.0, transient_shear=True),
          "soft, steady shear": SoftSoilContact(WHEEL, None, 300.0, 1e-3, 0.0, transient_shear=False),
          "rheological": RheologicalContact(WHEEL, FIT, None, speed_floor=1e-3, exit_angle=0.0,
                                            transient_shear=True)}


def terrain(surface):
    return DeformableTerrain(surface, SOIL, (-1.5, 1.5), (-1.0, 1.0), 0.02, RepetitiveLoading(2e7, 5e8), 0.3,
                             1600.0, 0.3)


def six_wheels(rng):
    """A rocker-bogie's six wheels (two lines of three) at random sinkage, heading and spin, one in the air."""
    x = np.repeat([0.55, 0.0, -0.55], 2) + rng.uniform(-0.05, 0.05, 6)
    y = np.tile([0.5, -0.5], 3) + rng.uniform(-0.02, 0.02, 6)
    z = WHEEL.radius - rng.uniform(0.002, 0.03, 6)
    z[rng.integers(6)] = WHEEL.radius + 0.01                      # airborne: no rut
    yaw = rng.uniform(-0.3, 0.3, 6)
    R = np.array([[[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]] for a in yaw])
    v = R[:, :, 0] * rng.uniform(0.0, 0.06, 6)[:, None] + R[:, :, 1] * rng.uniform(-0.01, 0.01, 6)[:, None]
    w = R[:, :, 1] * rng.uniform(0.0, 0.6, 6)[:, None]
    return np.column_stack([x, y, z]), R, v, w, rng.uniform(0.0, 0.2, 6)


@pytest.mark.parametrize("name", sorted(MODELS))
@settings(max_examples=6, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31 - 1), sloped=st.booleans())
def test_record_passes_lays_the_ruts_of_record_pass_wheel_by_wheel(name, seed, sloped):
    model = MODELS[name]
    surface = SlopeSurface(0.1, 0.3, 0.0) if sloped else FlatSurface(0.0)
    P, R, v, w, lengths = six_wheels(np.random.default_rng(seed))
    if sloped:
        P[:, 2] += surface.height(P[:, 0], P[:, 1])
    one_by_one, batched = terrain(surface), terrain(surface)
    for _ in range(2):                                           # a second pass: wheels over their own ruts
        n_each = sum(model.record_pass(WheelState(P[k], R[k], v[k], w[k]), one_by_one, float(lengths[k]))
                     for k in range(6))
        n_all = model.record_passes(P, R, v, w, batched, lengths)
        assert n_all == n_each
        P = P + 0.3 * v
    assert n_each >= 0 and np.any(one_by_one.z_u > 0.0)
    for field in FIELDS:
        np.testing.assert_allclose(getattr(batched, field), getattr(one_by_one, field), rtol=1e-12, atol=1e-15,
                                   err_msg=field)
