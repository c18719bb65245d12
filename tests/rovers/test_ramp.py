"""Tests of rovers.scenario.Ramp, the drive command's C^1 smoothstep ramp: ends, slope 0 at both ends (where the
linear ramp has kinks), monotone, the same commanded travel as the linear ramp (scipy.integrate.quad)."""
import numpy as np
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from rovers.scenario import Ramp

RAMPS = st.builds(Ramp, st.floats(0.0, 5.0), st.floats(0.05, 3.0))


def slopes(f, t, e=1e-7):
    """(left, right) one-sided derivatives of f at t."""
    return (f(t) - f(t - e)) / e, (f(t + e) - f(t)) / e


@settings(max_examples=50, deadline=None, derandomize=True)
@given(ramp=RAMPS, s=st.floats(0.0, 1.0))
def test_smoothstep_between_0_and_1_and_monotone(ramp, s):
    t = ramp.start + s * ramp.duration
    # rho = 3 s^2 - 2 s^3, written independently as its Bernstein form s^2 (3 - 2 s) = s^2 (1 + 2 (1 - s))
    assert abs(ramp(t) - s * s * (1.0 + 2.0 * (1.0 - s))) < 1e-12
    assert 0.0 <= ramp(t) <= 1.0 and ramp(t + 1e-3) >= ramp(t)
    assert ramp(ramp.start - 1.0) == 0.0 and ramp(ramp.start + ramp.duration + 1.0) == 1.0


@settings(max_examples=30, deadline=None, derandomize=True)
@given(ramp=RAMPS)
def test_c1_at_both_ends_where_the_linear_ramp_has_kinks(ramp):
    linear = lambda t: min(1.0, max(0.0, (t - ramp.start) / ramp.duration))          # noqa: E731
    for t in (ramp.start, ramp.start + ramp.duration):
        left, right = slopes(ramp, t)
        assert abs(left - right) < 1e-5 / ramp.duration
        # the linear ramp's slope jumps by 1/T there: the check above fails for it
        left, right = slopes(linear, t)
        assert abs(left - right) > 0.9 / ramp.duration


@settings(max_examples=20, deadline=None, derandomize=True)
@given(ramp=RAMPS)
def test_the_same_commanded_travel_as_the_linear_ramp(ramp):
    # integral of rho over the ramp = T / 2, the linear ramp's: the commanded distance after it is unchanged
    travel = quad(ramp, ramp.start, ramp.start + ramp.duration, epsabs=1e-13)[0]
    assert abs(travel - 0.5 * ramp.duration) < 1e-10
    # the largest slope 3 / (2 T), half way
    assert np.isclose(slopes(ramp, ramp.start + 0.5 * ramp.duration)[1], 1.5 / ramp.duration, rtol=1e-5)
