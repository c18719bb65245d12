"""Friction-limited stance (rovers.stance): does any admissible set of contact forces hold the rover?

Oracles: a rigid box on four contacts (it slides at atan(mu) or tips at atan(L / h), whichever is first); the
contact-polygon tip angle (rovers.statics.tip_over_angle, geometry only) as the limit of unbounded friction; the
brake-limited hold sin(alpha) = n tau_max / (r m g) of a rover whose braked wheels roll once their brakes slip;
the suspension statics (rovers.statics.static_wheel_loads) as an admissible point. Properties: the stance angle
never falls as friction rises; an admissible solution satisfies the equilibrium and its friction pyramid.
"""
import math
import re

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from rovers.rover_models import load_rover
from rovers.stance import (N_FACETS, StanceMatrices, admissible_forces, friction_stance_angle,
                           stance_matrices)
from rovers.statics import centre_of_mass, first_lift_angle, statics_model, tip_over_angle

G_MARS = 3.71


def _box(mass, half_length, half_width, height):
    """Rows: force (3) and moment about the centre of mass (3) of a rigid box on its four bottom corners."""
    corners = [(sx * half_length, sy * half_width, -height) for sx in (1, -1) for sy in (1, -1)]
    A = np.zeros((6, 12))
    for i, r in enumerate(corners):
        for k, e in enumerate(np.eye(3)):
            A[:3, 3 * i + k] = e
            A[3:, 3 * i + k] = np.cross(r, e)
    G = np.vstack([mass * np.eye(3), np.zeros((3, 3))])
    return StanceMatrices(G, A, np.zeros((6, 0)))


@pytest.fixture(scope="module")
def rovers_at_rest():
    out = {}
    for name in ("mer", "rcle"):
        rover = load_rover(name, (0.0, 0.0, -G_MARS))
        q, _ = rover.rest_state()
        qp = np.zeros(rover.system.n_p)
        out[name] = (rover, q, qp, stance_matrices(rover, q, qp))
    return out


@settings(max_examples=25)
@given(mu=st.floats(0.1, 3.0), half_length=st.floats(0.2, 1.0), half_width=st.floats(0.2, 1.0),
       height=st.floats(0.2, 1.0), lateral=st.booleans())
def test_box_slides_at_atan_mu_or_tips_at_the_polygon_angle(mu, half_length, half_width, height, lateral):
    """Closed form: alpha = min(atan(mu), atan(L / h)) with L the half extent along the slope."""
    m = _box(10.0, half_length, half_width, height)
    downhill, L = ((0.0, -1.0), half_width) if lateral else ((-1.0, 0.0), half_length)
    expected = min(math.atan(mu), math.atan2(L, height))
    assert friction_stance_angle(m, 9.81, downhill, mu, math.inf) == pytest.approx(expected, abs=2e-5)


@pytest.mark.parametrize("name", ["mer", "rcle"])
@pytest.mark.parametrize("downhill", [(-1.0, 0.0), (0.0, -1.0)])
def test_unbounded_friction_gives_the_contact_polygon_angle(rovers_at_rest, name, downhill):
    """With friction out of the way only the normal loads N >= 0 bind: the whole rover's moment balance about
    the downhill polygon edge, i.e. the geometric tip angle tan(alpha) = L / h of the centre of mass."""
    rover, q, qp, m = rovers_at_rest[name]
    r_com, _ = rover.system.body_state(q, qp)
    com = centre_of_mass(rover.system.m, r_com)
    contacts = rover.system.point_state(q, np.zeros(rover.system.n_u), qp, qp).position[rover.wheel_point]
    contacts = contacts - np.array([0.0, 0.0, rover.radius])
    polygon = tip_over_angle(contacts, com, downhill)
    assert friction_stance_angle(m, G_MARS, downhill, 1e3, math.inf) == pytest.approx(polygon, abs=math.radians(0.05))


def test_brake_limit_sets_the_hold_of_mer_facing_uphill(rovers_at_rest):
    """Each braked wheel passes at most tau_max / r of tangential force (moment balance of the wheel about its
    axle), so six of them hold the rover up to sin(alpha) = 6 tau_max / (r m g)."""
    rover, q, qp, m = rovers_at_rest["mer"]
    tau_max = 1.0
    expected = math.asin(6 * tau_max / (rover.radius * rover.total_mass * G_MARS))
    assert friction_stance_angle(m, G_MARS, (-1.0, 0.0), 2.5, tau_max) == pytest.approx(expected, abs=2e-5)


@settings(max_examples=8)
@given(mu_low=st.floats(0.3, 3.0), factor=st.floats(1.0, 3.0))
def test_stance_angle_never_falls_as_friction_rises(rovers_at_rest, mu_low, factor):
    _, _, _, m = rovers_at_rest["mer"]
    low = friction_stance_angle(m, G_MARS, (-1.0, 0.0), mu_low, 100.0)
    high = friction_stance_angle(m, G_MARS, (-1.0, 0.0), mu_low * factor, 100.0)
    assert high >= low - 2e-5


def test_mer_lateral_stance_bound_lies_between_the_first_lift_and_the_polygon(rovers_at_rest):
    """On a lateral tilt the exact suspension statics lift MER's uphill front wheel at 44.6 deg; the friction
    stance angle is an upper bound, so it cannot lie below that, nor above the polygon angle."""
    rover, q, qp, m = rovers_at_rest["mer"]
    lift, _ = first_lift_angle(statics_model(rover, q, qp), G_MARS, "lateral")
    bound = friction_stance_angle(m, G_MARS, (0.0, -1.0), 2.5, 100.0)
    unbounded = friction_stance_angle(m, G_MARS, (0.0, -1.0), 1e3, math.inf)
    assert lift <= bound <= unbounded + 1e-9


def test_admissible_solution_satisfies_equilibrium_and_the_friction_pyramid(rovers_at_rest):
    rover, _, _, m = rovers_at_rest["mer"]
    angle, mu, tau_max = math.radians(30.0), 1.2, 100.0
    g = G_MARS * np.array([-math.sin(angle), 0.0, -math.cos(angle)])
    sol = admissible_forces(m, g, mu, tau_max)
    assert sol is not None
    residual = m.G @ g + m.A @ sol.forces.ravel() + m.B @ sol.torques
    assert np.abs(residual).max() < 1e-6 * rover.total_mass * G_MARS
    N, T = sol.forces[:, 2], np.hypot(sol.forces[:, 0], sol.forces[:, 1])
    assert np.all(N >= -1e-9)
    # the circumscribed pyramid reaches mu / cos(pi / n_f) at its corners
    assert np.all(T <= mu / math.cos(math.pi / N_FACETS) * N + 1e-6)
    assert np.all(np.abs(sol.torques) <= tau_max + 1e-9)
    assert sol.forces[:, 2].sum() == pytest.approx(rover.total_mass * G_MARS * math.cos(angle), rel=1e-6)


def test_suspension_statics_loads_are_admissible_on_level_ground(rovers_at_rest):
    """The moment-balance loads of rovers.statics carry the rover with no friction at all."""
    rover, q, qp, m = rovers_at_rest["rcle"]
    from rovers.statics import static_wheel_loads

    N = static_wheel_loads(statics_model(rover, q, qp), G_MARS)
    F = np.column_stack([np.zeros(6), np.zeros(6), N]).ravel()
    assert np.abs(m.G @ [0.0, 0.0, -G_MARS] + m.A @ F).max() < 1e-9
    assert admissible_forces(m, (0.0, 0.0, -G_MARS), 1e-6, 1e-6) is not None


def test_a_lifted_wheel_takes_no_force(rovers_at_rest):
    """Without its middle wheels MER still stands on level ground (front and rear carry it), and the four-wheel
    stance is never held longer than the six-wheel one."""
    rover, q, qp, m6 = rovers_at_rest["mer"]
    m4 = stance_matrices(rover, q, qp, contacts=[0, 1, 4, 5])
    assert m4.A.shape == (m6.A.shape[0], 12) and m4.B.shape == m6.B.shape
    assert friction_stance_angle(m4, G_MARS, (-1.0, 0.0), 2.5, 100.0) <= \
        friction_stance_angle(m6, G_MARS, (-1.0, 0.0), 2.5, 100.0) + 2e-5


@pytest.mark.parametrize("kwargs, message", [
    (dict(mu=0.0), "friction coefficient mu must be finite and > 0, got 0.0"),
    (dict(mu=float("nan")), "friction coefficient mu must be finite and > 0, got nan"),
    (dict(tau_max=-1.0), "brake torque limit tau_max must be > 0 N m (inf for none), got -1.0"),
    (dict(n_facets=2), "n_facets must be an integer >= 3, got 2"),
    (dict(g=0.0), "gravity g must be finite and > 0 m/s^2, got 0.0"),
    (dict(downhill=(0.0, 0.0)), "downhill must be a finite non-zero (x, y) vector, got (0.0, 0.0)"),
    (dict(start=math.radians(95.0)), "start angle must be in [0, pi/2) rad, got 1.658"),
])
def test_bad_input_is_refused_with_the_quantity_named(kwargs, message):
    m = _box(10.0, 0.5, 0.5, 0.5)
    args = dict(matrices=m, g=9.81, downhill=(-1.0, 0.0), mu=0.5, tau_max=math.inf) | kwargs
    with pytest.raises(ValueError, match=re.escape(message)):
        friction_stance_angle(**args)


def test_bad_contacts_and_a_start_angle_the_rover_is_not_held_at(rovers_at_rest):
    rover, q, qp, _ = rovers_at_rest["mer"]
    with pytest.raises(ValueError, match=r"contacts must be distinct wheel indices in 0..5, got \[0, 0\]"):
        stance_matrices(rover, q, qp, contacts=[0, 0])
    # the box slides at atan(0.5) = 26.6 deg: from a start beyond it the bound is found below the start
    box = _box(10.0, 0.5, 0.5, 0.5)
    assert friction_stance_angle(box, 9.81, (-1.0, 0.0), 0.5, math.inf, start=math.radians(40)) == \
        pytest.approx(math.atan(0.5), abs=2e-5)
    # a box standing on its two uphill corners only is held nowhere
    lopsided = StanceMatrices(box.G, box.A[:, :6], box.B)
    with pytest.raises(ValueError, match="not held at rest at the start angle 40.00 deg"):
        friction_stance_angle(lopsided, 9.81, (-1.0, 0.0), 0.5, math.inf, start=math.radians(40))
