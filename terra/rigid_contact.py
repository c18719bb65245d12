r"""Rigid ground for the wheel–ground protocol of :mod:`terra.interface`: a penalty normal force and the
mu–slip curve of :mod:`terra.rigid_ground` (Fig. 3 of the ASTRA 2006 paper).

Symbol table
------------
=======  =============  ================================================  =====
symbol   Python         meaning                                           unit
=======  =============  ================================================  =====
k        ``stiffness``  penalty stiffness                                 N/m
d        ``damping``    penalty damping                                   N s/m
z        ``z``          penetration of the lowest rim point               m
v_n      ``v_n``        centre velocity along the normal                  m/s
i, i_y   ``slip``       longitudinal and lateral slip                     --
mu       ``mu``         friction coefficient of the Burckhardt curve      --
=======  =============  ================================================  =====
"""
from __future__ import annotations

import numpy as np

from terra._checks import check_scalar
from terra.interface import GroundContact, WheelState  # noqa: F401  (WheelState for the examples)


class RigidGroundContact(GroundContact):
    r"""Rigid ground: penalty normal force and the mu–slip curve of :mod:`terra.rigid_ground` (Fig. 3).

    .. math:: F_z = \max(0,\ k\,z - d\,v_n), \qquad F_x = \mu(i) F_z, \qquad F_y = -\mu(i_y) F_z

    with the lateral slip i_y = v_y / max(|v_x|, |r omega|, v_floor) clipped to [-1, 1] on the same curve, and
    the forces applied at the contact point (their moment about the centre is in the returned torque).
    No states.

    Parameters
    ----------
    radius : float
        Wheel radius, m.
    width : float
        Wheel width, m (only for the rut bookkeeping: rigid ground leaves none).
    stiffness, damping : float
        Penalty k, N/m, > 0, and d, N s/m, >= 0.
    curve : terra.rigid_ground.BurckhardtCurve
    speed_floor : float
        m/s, > 0.

    Examples
    --------
    >>> import numpy as np
    >>> from terra.rigid_ground import SURFACES
    >>> from terra.terrain import Terrain, FlatSurface
    >>> import terra
    >>> model = RigidGroundContact(0.13, 0.16, 1e6, 1e3, SURFACES["dry_cobblestone"], 1e-3)
    >>> ws = WheelState([0, 0, 0.13 - 1e-4], np.eye(3), [0.1, 0, 0], [0, 0.1 / 0.13 / 0.9, 0])
    >>> f, m, sd, out = model.evaluate(0.0, ws, model.initial_state(), Terrain(FlatSurface(0.0), None))
    >>> round(float(f[2]), 6), round(out.slip, 6), bool(f[0] > 0 and m[1] < 0)
    (100.0, 0.1, True)
    """

    def __init__(self, radius: float, width: float, stiffness: float, damping: float, curve, speed_floor: float):
        self.radius = check_scalar("wheel radius", radius, 0.0, lo_open=True, unit="m")
        self.width = check_scalar("wheel width", width, 0.0, lo_open=True, unit="m")
        self.stiffness = check_scalar("penalty stiffness", stiffness, 0.0, lo_open=True, unit="N/m")
        self.damping = check_scalar("penalty damping", damping, 0.0, unit="N s/m")
        self.curve = curve
        self.speed_floor = check_scalar("speed_floor", speed_floor, 0.0, lo_open=True, unit="m/s")

    def record_pass(self, wheel_state, terrain, length_behind: float) -> int:
        """Rigid ground keeps no ruts: always 0."""
        return 0

    def _forces(self, geo, slip, weight, beta, states, terrain):
        from terra.rigid_ground import friction_coefficient

        z = geo["z"]
        contact = z > 0
        # penalty normal force, soil/rock pushes only
        F_z = np.where(contact, np.maximum(self.stiffness * z - self.damping * geo["v_n"], 0.0), 0.0)
        # mu(i) is odd in the slip, so the forward and mirrored branches coincide: F_x = mu(i) F_z, continuous at
        # rest (i ~ slip velocity / v_floor there: regularised Coulomb friction)
        F_x = friction_coefficient(slip, self.curve) * F_z
        scale = np.maximum(np.maximum(np.abs(geo["v_x"]), np.abs(self.radius * geo["omega"])), self.speed_floor)
        slip_y = np.minimum(np.maximum(geo["v_y"] / scale, -1.0), 1.0)
        F_y = -friction_coefficient(slip_y, self.curve) * F_z
        frame = geo["frame"]
        f_contact = F_x[:, None] * frame[:, :, 0]
        zero = np.zeros_like(z)
        extra = {"rut_depth": zero, "entry_angle": zero, "grousers_in_contact": zero, "rolling_resistance": zero,
                 "p_dyn": zero, "rigid_force": f_contact}
        # the longitudinal force acts at the contact point: its moment is added by evaluate_many (rigid_force)
        return (F_x, F_y, F_z, zero), np.zeros((len(z), 0)), extra
