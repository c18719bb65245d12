"""One reading of a deformable terrain's cells per contact call (height and soil memory together, across the wheel's
width) gives the numbers of two separate readings, on flat and sloped ruts, before and after a rut is laid."""
import numpy as np
import pytest

from terra.contact_frame import contact_geometry
from terra.terrain import FlatSurface, SlopeSurface
from tests.terra.test_record_passes import MODELS, six_wheels, terrain


class PointReadings:
    """The terrain seen through height and soil_memory only (no height_and_memory): two readings per call."""

    def __init__(self, terrain):
        self.terrain = terrain

    def height(self, x, y):
        return self.terrain.height(x, y)

    def normal(self, x, y):
        return self.terrain.normal(x, y)

    def soil(self, x, y):
        return self.terrain.soil(x, y)

    def soil_memory(self, x, y, lateral=None, width=None):
        return self.terrain.soil_memory(x, y, lateral, width)


class TwoReadings(PointReadings):
    """The terrain's height and memory across a wheel from two separate readings of its cells (the rut depth, then
    the soil memory)."""

    def height_and_memory(self, x, y, lateral=None, width=None):
        rut = self.terrain._read(x, y, slice(0, 1), lateral, width)[0]
        return self.terrain.surface.height(x, y) - rut, self.terrain.soil_memory(x, y, lateral, width)


def rutted(surface, P, R, v, w, lengths):
    ground = terrain(surface)
    MODELS["rheological"].record_passes(P, R, v, w, ground, lengths)
    return ground


@pytest.mark.parametrize("width", [None, 0.16])
@pytest.mark.parametrize("sloped", [False, True])
def test_the_memory_read_with_the_height_is_the_soil_memory_at_the_lowest_rim_points(sloped, width):
    surface = SlopeSurface(0.1, 0.3, 0.0) if sloped else FlatSurface(0.0)
    P, R, v, w, _ = six_wheels(np.random.default_rng(7))
    P[:, 2] += surface.height(P[:, 0], P[:, 1])
    ground = rutted(surface, P, R, v, w, np.full(6, 0.3))
    at = P - 0.06 * R[:, :, 0]                                    # 6 cm back, in the ruts
    geo = contact_geometry(at, R, v, w, 0.13, ground, width)
    q = geo.point - geo.z[:, None] * geo.frame[:, :, 2]
    if width is None:
        plain = contact_geometry(at, R, v, w, 0.13, PointReadings(ground))
        assert plain.memory is None and np.array_equal(geo.z, plain.z)
    # (across the width: along the contact frame's e_y, its horizontal components)
    expected = ground.soil_memory(q[:, 0], q[:, 1], None if width is None else geo.frame[:, :2, 1], width)
    assert np.any(expected.z_s > 0.0)                             # the reading sees a rut
    for name in ("z_s", "z_u", "p_u", "k_u", "shear_x", "shear_y"):
        np.testing.assert_allclose(getattr(geo.memory, name), getattr(expected, name), rtol=1e-14, atol=1e-18)


@pytest.mark.parametrize("name", sorted(MODELS))
@pytest.mark.parametrize("sloped", [False, True])
def test_a_contact_call_reads_the_cells_once_with_the_numbers_of_two_readings(name, sloped):
    model = MODELS[name]
    surface = SlopeSurface(0.1, 0.3, 0.0) if sloped else FlatSurface(0.0)
    P, R, v, w, _ = six_wheels(np.random.default_rng(11))
    P[:, 2] += surface.height(P[:, 0], P[:, 1])
    ground = rutted(surface, P, R, v, w, np.full(6, 0.3))
    states = np.tile(model.initial_state(), (6, 1))
    for step in range(2):                  # then a deeper rut under the wheels: the next call must see it
        at = P - (0.06 + 0.04 * step) * R[:, :, 0]
        once = model.evaluate_many(0.0, at, R, v, w, states, ground, frame="world")
        twice = model.evaluate_many(0.0, at, R, v, w, states, TwoReadings(ground), frame="world")
        assert np.any(once[3].rut_depth > 0.0)
        for a, b in zip(once[:3] + tuple(vars(once[3]).values()), twice[:3] + tuple(vars(twice[3]).values())):
            # (the mean across the width summed in another order for one field than for six: to rounding)
            np.testing.assert_allclose(a, b, rtol=1e-14, atol=1e-15)
        before = ground.soil_memory(at[:, 0], at[:, 1]).z_u
        MODELS["rheological"].record_passes(P - [0.0, 0.0, 0.01], R, v, w, ground, np.full(6, 0.3))
        assert step or np.any(ground.soil_memory(at[:, 0], at[:, 1]).z_u > before)
