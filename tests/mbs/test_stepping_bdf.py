"""mbs.stepping's BDF (its dense LU solves straight to LAPACK getrs) is scipy's BDF, bit for bit."""
import numpy as np
import pytest
from scipy import integrate

from mbs.stepping import _BDF


def robertson(t, y):
    """Robertson's stiff chemical kinetics (Hairer & Wanner, Solving ODEs II, Sect. IV.1)."""
    a, b, c = y
    return np.array([-0.04 * a + 1e4 * b * c, 0.04 * a - 1e4 * b * c - 3e7 * b * b, 3e7 * b * b])


def test_the_bdf_of_mbs_gives_scipys_bdf_bit_for_bit():
    ours = integrate.solve_ivp(robertson, (0.0, 40.0), [1.0, 0.0, 0.0], method=_BDF, rtol=1e-6, atol=1e-10)
    scipy_bdf = integrate.solve_ivp(robertson, (0.0, 40.0), [1.0, 0.0, 0.0], method="BDF", rtol=1e-6, atol=1e-10)
    assert ours.status == 0 and ours.t.size > 20 and ours.nlu > 3
    assert np.array_equal(ours.t, scipy_bdf.t) and np.array_equal(ours.y, scipy_bdf.y)
    assert (ours.nfev, ours.njev, ours.nlu) == (scipy_bdf.nfev, scipy_bdf.njev, scipy_bdf.nlu)


def test_a_non_finite_right_hand_side_in_a_solve_raises_as_scipys_does():
    solver = _BDF(robertson, 0.0, np.array([1.0, 0.0, 0.0]), 1.0)
    LU = solver.lu(np.eye(3) - 0.1 * solver.J)
    assert np.allclose(solver.solve_lu(LU, np.array([1.0, 2.0, 3.0])),
                       np.linalg.solve(np.eye(3) - 0.1 * solver.J, [1.0, 2.0, 3.0]), rtol=1e-12)
    with pytest.raises(ValueError, match="infs or NaNs"):
        solver.solve_lu(LU, np.array([1.0, np.nan, 3.0]))
