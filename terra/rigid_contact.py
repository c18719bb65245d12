r"""Rigid ground for the wheel–ground protocol of :mod:`terra.protocol`: a penalty normal force and a friction law
of :mod:`terra.rigid_ground` on the combined slip (the friction circle).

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
mu       ``mu``         friction coefficient of the curve                 --
=======  =============  ================================================  =====
"""
from __future__ import annotations

import numpy as np

from terra._checks import check_scalar
from terra.contact_frame import forward_slip
from terra.protocol import ContactParts, GroundContact, WheelState  # noqa: F401  (WheelState for the examples)
from terra.rigid_ground import BurckhardtCurve, CoulombCurve, friction_circle


class RigidGroundContact(GroundContact):
    r"""Rigid ground: penalty normal force and a friction law on the combined slip (friction circle).

    .. math:: F_z = \max(0,\ k\,z - d\,v_n), \qquad (F_x, F_y) = (\mu_x, -\mu_y) F_z, \qquad
              (\mu_x, \mu_y) = \mu(s)\,(i, i_y)/|(i, i_y)|

    with the regularised longitudinal slip i (:func:`terra.contact_frame.regularised_slip`) and the lateral slip
    i_y = v_y / max(|v_x|, |r omega|, v_floor) clipped to [-1, 1], the curve at the resultant slip
    (:func:`terra.rigid_ground.friction_circle`: |F_x, F_y| <= mu* F_z in every direction), and the forces
    applied at the contact point (their moment about the centre is in the returned torque). The curve is
    :class:`terra.rigid_ground.CoulombCurve` (a metal wheel on rock: :data:`terra.rigid_ground.METAL_ON_ROCK`)
    or a :class:`terra.rigid_ground.BurckhardtCurve` (a rubber tyre's peak). No states.

    Parameters
    ----------
    radius : float
        Wheel radius, m.
    width : float
        Wheel width, m (only for the rut bookkeeping: rigid ground leaves none).
    stiffness, damping : float
        Penalty k, N/m, > 0, and d, N s/m, >= 0.
    curve : terra.rigid_ground.CoulombCurve or terra.rigid_ground.BurckhardtCurve
    speed_floor : float
        m/s, > 0.

    Examples
    --------
    >>> import numpy as np
    >>> from terra.rigid_ground import SURFACES
    >>> from terra.terrain import Terrain, FlatSurface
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
        if not isinstance(curve, (BurckhardtCurve, CoulombCurve)):
            raise ValueError(f"curve must be a terra.rigid_ground.CoulombCurve or BurckhardtCurve, "
                             f"got {type(curve).__name__}")
        self.curve = curve
        self.speed_floor = check_scalar("speed_floor", speed_floor, 0.0, lo_open=True, unit="m/s")

    def _forces(self, geo, states, terrain) -> ContactParts:
        z = geo.z
        contact = z > 0
        # penalty normal force, soil/rock pushes only
        F_z = np.where(contact, np.maximum(self.stiffness * z - self.damping * geo.v_n, 0.0), 0.0)
        # mu(i) is odd in the slip, so the forward and mirrored branches coincide: F_x = mu_x F_z, continuous at
        # rest (i ~ slip velocity / v_floor there: regularised Coulomb friction)
        slip = forward_slip(geo.v_x, geo.omega, self.radius, self.speed_floor)
        scale = np.maximum(np.maximum(np.abs(geo.v_x), np.abs(self.radius * geo.omega)), self.speed_floor)
        slip_y = np.minimum(np.maximum(geo.v_y / scale, -1.0), 1.0)
        # friction circle: one force along the slip vector, the curve at the resultant slip
        mu_x, mu_y = friction_circle(slip, slip_y, self.curve)
        F_x, F_y = mu_x * F_z, -mu_y * F_z
        zero = np.zeros_like(z)
        # the longitudinal force acts at the contact point: its moment is added by evaluate_many (at_point)
        return ContactParts(F_x=F_x, F_y=F_y, F_z=F_z, M=zero, at_point=F_x[:, None] * geo.frame[:, :, 0],
                            state_dot=np.zeros((len(z), 0)), rut_depth=zero, entry_angle=zero,
                            grousers_in_contact=zero, rolling_resistance=zero, p_dyn=zero)
