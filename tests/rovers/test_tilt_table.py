"""Tilt-table estimates (rovers.tilt_table): which quasi-static limit binds, from independent computations."""
import math

import numpy as np
import pytest

from rovers.rover_models import load_rover
from rovers.stance import friction_stance_angle, stance_matrices
from rovers.statics import first_lift_angle, statics_model
from rovers.tilt_table import TiltEstimates, quasi_static_estimates


def test_a_tie_goes_to_the_geometric_limit_and_an_inexact_lift_never_binds():
    assert TiltEstimates(0.9, 2.0, 0.9 + 1e-6, 0, True).mode == "contact polygon"
    inexact = TiltEstimates(0.9, 0.5, 0.95, 2, False)
    assert inexact.mode == "contact polygon" and inexact.estimate == 0.9


@pytest.mark.parametrize("direction, mode", [("lateral", "first wheel lift"), ("longitudinal", "friction")])
def test_mer_at_rest_binds_as_its_suspension_dictates(direction, mode):
    """MER's lateral lift statics are exact (all pivot axes along y) and bind first; longitudinally they are
    not exact, and the friction stance of the six-wheel stance lies below the polygon angle at mu = 2.5."""
    mer = load_rover("mer", (0.0, 0.0, -3.71))
    q, _ = mer.rest_state()
    qp = np.zeros(mer.system.n_p)
    e = quasi_static_estimates(mer, q, direction, 3.71, 2.5, 100.0)
    downhill = (0.0, -1.0) if direction == "lateral" else (-1.0, 0.0)
    assert e.mode == mode
    assert e.first_lift_exact is (direction == "lateral")
    assert e.first_lift == first_lift_angle(statics_model(mer, q, qp), 3.71, direction)[0]
    assert e.friction_stance == friction_stance_angle(stance_matrices(mer, q, qp), 3.71, downhill, 2.5, 100.0)
    assert e.estimate < e.polygon - math.radians(4.0)
