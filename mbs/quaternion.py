"""Unit quaternions for the floating-base attitude (numeric; no singularity at any attitude).

Symbol table
------------
==========  ============  ===========================================================  =======
symbol      Python name   meaning                                                      SI unit
==========  ============  ===========================================================  =======
e           ``e``         attitude quaternion (e0 scalar, e1..e3 vector), base -> world  1
R           ``R``         rotation matrix base -> world                                1
omega       ``w``         base angular velocity in base axes                           rad/s
k           ``k_norm``    normalisation gain of the quaternion kinematics              1/s
phi, th, ps ``roll``...   roll, pitch, yaw (z-y-x sequence, for output only)           rad
==========  ============  ===========================================================  =======

References
----------
Schaub, H. and Junkins, J. L., *Analytical Mechanics of Space Systems*, AIAA, 2003, Eq. 3.79 (rotation
matrix from Euler parameters) and Eq. 3.104 (Euler-parameter kinematic differential equation).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["rotation_matrix", "rotation_matrices", "quaternion_rate", "quaternion_rates", "from_euler", "to_euler",
           "euler_angles"]


def rotation_matrix(e) -> np.ndarray:
    """Rotation matrix base -> world of the normalised quaternion ``e = (e0, e1, e2, e3)``.

    .. math:: R = (e_0^2 - \\mathbf e^T\\mathbf e) I + 2\\,\\mathbf e\\mathbf e^T + 2 e_0 [\\mathbf e]_\\times

    Examples
    --------
    >>> rotation_matrix([1.0, 0, 0, 0])
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    e0, e1, e2, e3 = e.tolist() if isinstance(e, np.ndarray) else (float(v) for v in e)
    s = 2.0 / (e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3)  # normalisation: R of e / |e|
    # Euler parameters to direction cosines (Schaub & Junkins 2003, Eq. 3.79)
    return np.array([
        1.0 - s * (e2 * e2 + e3 * e3), s * (e1 * e2 - e0 * e3), s * (e1 * e3 + e0 * e2),
        s * (e1 * e2 + e0 * e3), 1.0 - s * (e1 * e1 + e3 * e3), s * (e2 * e3 - e0 * e1),
        s * (e1 * e3 - e0 * e2), s * (e2 * e3 + e0 * e1), 1.0 - s * (e1 * e1 + e2 * e2),
    ]).reshape(3, 3)


def rotation_matrices(e: np.ndarray) -> np.ndarray:
    """:func:`rotation_matrix` of m quaternions at once: ``e`` (4, m), rows e0..e3 -> (m, 3, 3).

    .. math:: R = (e_0^2 - \\mathbf e^T\\mathbf e) I + 2\\,\\mathbf e\\mathbf e^T + 2 e_0 [\\mathbf e]_\\times

    Examples
    --------
    >>> e = np.array([[1.0, 0.0, 0.0, 0.0], [0.9, 0.1, -0.3, 0.2]]).T
    >>> R = rotation_matrices(e)
    >>> R.shape, bool(np.allclose(R[1], rotation_matrix(e[:, 1]), rtol=0.0, atol=1e-15))
    ((2, 3, 3), True)
    """
    e0, e1, e2, e3 = e
    s = 2.0 / (e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3)  # normalisation: R of e / |e|
    # Euler parameters to direction cosines (Schaub & Junkins 2003, Eq. 3.79)
    return np.array([
        1.0 - s * (e2 * e2 + e3 * e3), s * (e1 * e2 - e0 * e3), s * (e1 * e3 + e0 * e2),
        s * (e1 * e2 + e0 * e3), 1.0 - s * (e1 * e1 + e3 * e3), s * (e2 * e3 - e0 * e1),
        s * (e1 * e3 - e0 * e2), s * (e2 * e3 + e0 * e1), 1.0 - s * (e1 * e1 + e2 * e2),
    ]).T.reshape(-1, 3, 3)


def quaternion_rates(e: np.ndarray, w: np.ndarray, k_norm: float = 1.0) -> np.ndarray:
    """:func:`quaternion_rate` of m quaternions ``e`` (4, m) and body-axis angular velocities ``w`` (3, m) at
    once -> (4, m).

    .. math:: \\dot e = \\tfrac12\\, e \\otimes (0, \\omega) + k\\,(1 - e^T e)\\, e

    Examples
    --------
    >>> e, w = np.array([[1.0, 0.0, 0.0, 0.0], [0.9, 0.1, -0.3, 0.2]]).T, np.array([[0.0, 0.0, 2.0], [0.3, -1, 2]]).T
    >>> rates = quaternion_rates(e, w)
    >>> rates[:, 0].tolist(), bool(np.allclose(rates[:, 1], quaternion_rate(e[:, 1], w[:, 1]), rtol=0.0, atol=1e-15))
    ([0.0, 0.0, 0.0, 1.0], True)
    """
    e0, e1, e2, e3 = e
    wx, wy, wz = w
    return _euler_parameter_rate(e0, e1, e2, e3, wx, wy, wz, k_norm)


def quaternion_rate(e, w, k_norm: float = 1.0) -> np.ndarray:
    """Time derivative of the quaternion for body-axis angular velocity ``w``, with normalisation.

    .. math:: \\dot e = \\tfrac12\\, e \\otimes (0, \\omega) + k\\,(1 - e^T e)\\, e

    The second term drives |e| back to 1 (a stable manifold), so integration error does not accumulate.

    Examples
    --------
    >>> quaternion_rate([1.0, 0, 0, 0], [0, 0, 2.0])
    array([0., 0., 0., 1.])
    """
    e0, e1, e2, e3 = e.tolist() if isinstance(e, np.ndarray) else e
    wx, wy, wz = w.tolist() if isinstance(w, np.ndarray) else w
    return _euler_parameter_rate(e0, e1, e2, e3, wx, wy, wz, k_norm)


def _euler_parameter_rate(e0, e1, e2, e3, wx, wy, wz, k_norm):
    """The rate of :func:`quaternion_rate` from its components (floats, or arrays for
    :func:`quaternion_rates`)."""
    c = k_norm * (1.0 - (e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3))
    # Euler-parameter kinematic equation (Schaub & Junkins 2003, Eq. 3.104) plus normalisation term
    return np.array([
        0.5 * (-e1 * wx - e2 * wy - e3 * wz) + c * e0,
        0.5 * (e0 * wx - e3 * wy + e2 * wz) + c * e1,
        0.5 * (e3 * wx + e0 * wy - e1 * wz) + c * e2,
        0.5 * (-e2 * wx + e1 * wy + e0 * wz) + c * e3,
    ])


def from_euler(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Quaternion of the z-y-x (yaw, pitch, roll) sequence, angles in radians.

    Examples
    --------
    >>> np.round(from_euler(0.0, 0.0, math.pi / 2), 6)
    array([0.707107, 0.      , 0.      , 0.707107])
    """
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp_ = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([cr * cp * cy + sr * sp_ * sy, sr * cp * cy - cr * sp_ * sy,
                     cr * sp_ * cy + sr * cp * sy, cr * cp * sy - sr * sp_ * cy])


def to_euler(R: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw (z-y-x sequence, radians) of a rotation matrix base -> world (outputs only).

    Examples
    --------
    >>> [round(a, 6) for a in to_euler(rotation_matrix(from_euler(0.1, -0.2, 0.3)))]
    [0.1, -0.2, 0.3]
    """
    pitch = math.asin(max(-1.0, min(1.0, -R[2, 0])))
    return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])


def euler_angles(R: np.ndarray) -> np.ndarray:
    """:func:`to_euler` of m rotation matrices at once: ``R`` (m, 3, 3) -> (m, 3) roll, pitch, yaw (radians; the
    output samples of a run, :mod:`mbs.outputs`).

    Examples
    --------
    >>> R = np.array([rotation_matrix(from_euler(0.1, -0.2, 0.3)), np.eye(3)])
    >>> bool(np.allclose(euler_angles(R), [to_euler(R[0]), (0.0, 0.0, 0.0)], rtol=0.0, atol=1e-15))
    True
    """
    # z-y-x sequence: pitch = asin(-R_20), roll = atan2(R_21, R_22), yaw = atan2(R_10, R_00)
    pitch = np.arcsin(np.clip(-R[:, 2, 0], -1.0, 1.0))
    return np.column_stack((np.arctan2(R[:, 2, 1], R[:, 2, 2]), pitch, np.arctan2(R[:, 1, 0], R[:, 0, 0])))
