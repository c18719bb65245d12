r"""The wheel–ground interface: soft-soil contact models behind one protocol in the style of the Standard Tyre
Interface.

The protocol (:class:`WheelState`, :class:`ContactOutputs`, :class:`GroundContact` with ``evaluate``,
``evaluate_many``, ``initial_state``, ``record_pass``) lives in :mod:`terra.protocol` and is re-exported here; the
evaluation the two soft-soil models share (the branch blend, the transient shear, the rut commit) in
:mod:`terra.soft_soil_base`.
Implementations: :class:`SoftSoilContact` (steady-state terra with Wong's reloading in ruts),
:class:`RheologicalContact` (terra with the rheological soil, state p_dyn), :class:`RigidGroundContact`
(:mod:`terra.rigid_contact`: penalty normal force and a friction law of :mod:`terra.rigid_ground`).

Contact frame (road-tangential plane)
-------------------------------------
With the terrain normal n at the contact point and the axle direction y_w (carrier y):
e_x = (y_w x n)/|y_w x n| (heading projected on the road plane), e_y = n x e_x, e_z = n. The lowest rim point
towards the ground is q = c - r d, d = (n - (n.y_w) y_w)/|..|; the normal is sampled below the centre, then at q (one
fixed-point step). Penetration (sinkage below the local surface) z = (h(q) - q_z) n_z; contact point P = q + z n.
Velocities: v_x = v.e_x, v_y = v.e_y, sinkage velocity z' = -v.n; spin omega = w.y_w (:mod:`terra.contact_frame`).

Which side meets fresh soil, and the shear
------------------------------------------
The soft-soil laws are not odd in the motion (the compaction resistance opposes the travel). The leading side of
the contact, where the wheel meets fresh soil and where the entry angle θ_1 lies, follows the centre's velocity:
the forces are blended between the wheel travelling forwards and its mirror image travelling backwards,
F = w F_fwd + (1 - w) F_mirror with the travel weight w of :func:`terra.contact_frame.travel_weight` (1 for
v_x > v_floor, 0 for v_x < -v_floor, smooth through rest, where the two compaction resistances cancel). In each
branch the shear follows the slip velocity (rim speed r omega, centre velocity v_x, v_y: :mod:`terra.combined_shear`,
rim points entering at the front edge when the wheel turns forwards in that branch's frame, at the rear edge when
it turns backwards). A wheel spinning forwards while its centre slides back is therefore evaluated in the
mirrored branch: fresh soil behind it (compaction resistance forwards, against the travel) and the rim driving
the soil backwards (shear forwards).

Transient shear
---------------
With ``transient_shear=True`` (the default) the soft-soil models carry, per wheel, the contact deflection of
:mod:`terra.transient_shear` (states ``shear_x``, ``shear_y`` [m]): the laws see the effective slip velocity
u = (V/L) u_bar in place of the instantaneous one, so drive-away and slide-back are transients with the transit
time L/V (about 1.3 s for MER at 0.05 m/s); in steady rolling the forces are those of the steady laws. The
reported slip is that of the instantaneous velocities, i, mirrored (-i) for a wheel rolling backwards
(:func:`terra.contact_frame.regularised_slip`); a wheel spinning forwards while its centre slides back reports
+1; slip angle beta = atan2(v_y, max(|v_x|, v_floor)).

Symbol table
------------
=========  ====================  ================================================  ======
symbol     Python                meaning                                           unit
=========  ====================  ================================================  ======
z          ``sinkage``           penetration below the local (rutted) surface      m
z_s        ``rut_depth``         rut depth at the contact point                    m
theta_1    ``theta_1``           entry angle, arccos(1 - z/r)                      rad
w          ``weight``            weight of the forward-travelling branch           --
r omega    ``rim``               rim speed                                         m/s
u_bar      ``shear_x, shear_y``  contact deflection (states)                       m
F_z        ``normal_force``      force along n                                     N
F_x        ``longitudinal_force`` force along e_x (drawbar pull)                   N
F_y        ``lateral_force``     force along e_y                                   N
M          ``spin_torque``       soil torque about the axle (on the wheel)         N m
=========  ====================  ================================================  ======

References
----------
.. [1] A. van Oosten, H.-J. Unrau, G. Riedel, E. Bakker, "Standard tyre interface", Vehicle System Dynamics 31
       (suppl.), 1999 (the STI calling convention).
.. [2] ASTRA 2006 paper, section "Wheel-soil interface to MBS environment" and Fig. 7 (tyre frame on the road).
"""
from __future__ import annotations

import numpy as np

from terra._checks import check_scalar
from terra.contact import bekker_law
from terra.contact_frame import regularised_slip  # noqa: F401  (re-exported)
from terra.lateral import LateralSoil
from terra.multipass import RepetitiveLoading, reloading_pressure
from terra.protocol import ContactOutputs, ContactParts, GroundContact, StateLayout, WheelState  # noqa: F401
from terra.quadrature import KinkedLaw
from terra.rheology import RheologicalSoil, element_response, fresh_state
from terra.rheology_curves import quasi_static_curve as _quasi_static_curve, quasi_static_pressure  # noqa: F401
from terra.rigid_contact import RigidGroundContact  # noqa: F401  (re-exported: one model per module)
from terra.soft_soil_base import SoftSoilBase, SoilResult

__all__ = ["WheelState", "ContactOutputs", "GroundContact", "StateLayout", "SoftSoilContact", "RheologicalContact",
           "RigidGroundContact", "regularised_slip"]

_SHEAR_STATES = ("shear_x", "shear_y")


class SoftSoilContact(SoftSoilBase):
    """Steady-state terra (Bekker, Wong–Reece, combined Janosi–Hanamoto shear) at the current sinkage and slip
    velocities, with the transient shear of :mod:`terra.transient_shear`.

    In a rut the pressure–sinkage law is Wong's reloading line of the terrain cell (:mod:`terra.multipass`) and the
    shear continues from the displacement the rut keeps (:mod:`terra.repetitive_shear`). States: the contact
    deflection (``shear_x``, ``shear_y``) with ``transient_shear=True``, none otherwise. A linear damper along n,
    ``damping`` [N s/m], represents the energy the soil dissipates on a vertical bounce (Bekker's law alone is a
    nonlinear elastic spring in this use).

    Parameters
    ----------
    wheel : terra.Wheel
    lateral : terra.lateral.LateralSoil or None
        Side-force parameters; None gives a planar model (no side force, v_y ignored).
    damping : float
        Normal damping coefficient, N s/m, >= 0.
    speed_floor : float
        v_floor of the slip regularisation, m/s, > 0 (e.g. 1e-3).
    exit_angle : float
        theta_2, rad, in [0, pi/2).
    transient_shear : bool
        Carry the contact deflection states (default True); False: the steady laws at every instant.

    Examples
    --------
    >>> import numpy as np, terra
    >>> from terra.terrain import Terrain, FlatSurface
    >>> model = SoftSoilContact(terra.wheels.MER, None, damping=0.0, speed_floor=1e-3, exit_angle=0.0,
    ...                         transient_shear=False)
    >>> ground = Terrain(FlatSurface(0.0), terra.soils.get("dry_sand"))
    >>> ws = WheelState([0, 0, 0.13 - 0.01], np.eye(3), [0.05, 0, 0], [0, 0.05 / 0.13 / 0.8, 0])
    >>> force, torque, sd, out = model.evaluate(0.0, ws, model.initial_state(), ground)
    >>> round(out.slip, 6), round(out.sinkage, 6), bool(force[2] > 0 and torque[1] < 0)
    (0.2, 0.01, True)
    >>> SoftSoilContact(terra.wheels.MER, None, 0.0, 1e-3, 0.0).state_layout.names
    ('shear_x', 'shear_y')
    """

    def __init__(self, wheel, lateral: LateralSoil | None, damping: float, speed_floor: float, exit_angle: float,
                 transient_shear: bool = True):
        super().__init__(wheel, lateral, speed_floor, exit_angle, transient_shear)
        self.damping = check_scalar("normal damping", damping, 0.0, unit="N s/m")
        self.state_layout = StateLayout(_SHEAR_STATES if transient_shear else ())

    def _virgin(self, soil):
        return bekker_law(self.wheel, soil)

    @staticmethod
    def _make_law(sc, z, memory, slip, rows):
        bekker = sc.bekker
        # Ding et al. (2011) slip-sinkage: n = n_0 + n_1 i (driving), n_0 + n_2 |i| (skidding)
        n = sc.n + (sc.n_1 * np.maximum(slip, 0.0)[:, None] + sc.n_2 * np.maximum(-slip, 0.0)[:, None]
                    if sc.slip_sinkage else 0.0)

        def virgin(zp):
            # Bekker pressure-sinkage, Eq. (1): p = (k_c/b + k_phi) z^n
            return bekker * np.maximum(zp, 0.0) ** n

        if memory.virgin:
            return virgin
        pick = (lambda a: a) if rows is None else (lambda a: a[rows])
        z_s, z_u, p_u, k_u = (pick(a)[:, None] for a in (memory.z_s, memory.z_u, memory.p_u, memory.k_u))
        # Wong's reloading in the rut: local depth below the original surface is z_s + z', kink at z_u - z_s
        return KinkedLaw(lambda zp: reloading_pressure(z_s + zp, z_u, p_u, k_u, virgin),
                         np.where(z_u > 0.0, z_u - z_s, 0.0))

    def _soil_result(self, geo, states, terrain, exit_shear=False) -> SoilResult:
        return self._evaluate_soil(geo, states, terrain, self._make_law, exit_shear=exit_shear)

    def _forces(self, geo, states, terrain) -> ContactParts:
        res = self._soil_result(geo, states, terrain)
        contact = geo.in_contact
        # soil pushes, never pulls: damping only while in contact, total normal force >= 0
        F_n = np.maximum(res.F_z - self.damping * geo.v_n, 0.0)
        if geo.touching:
            return self._parts(geo, res, F_n, res.p_bottom, None)
        return self._parts(geo, res, np.where(contact, F_n, 0.0), np.where(contact, res.p_bottom, 0.0), None)


class RheologicalContact(SoftSoilBase):
    """terra with the rheological soil (Eqs. 18–24): the state p_dyn per wheel, a lumped element at the
    wheel's lowest point (plus the contact deflection of :mod:`terra.transient_shear`).

    The element sees the depth below the original surface, z_s + z, and the sinkage velocity z' = -v.n; its
    plastic memory is the larger of its own p_dyn and the memory of the soil under the wheel (mu_p for virgin
    soil, the cell's p_u in a rut). Rolling renews the soil under the wheel: the state relaxes at the rate
    |v_x| / l, l = max(r sin theta_1, 0.05 r) the contact length, towards the memory p_in of the arriving soil,
    which the front of the rim has loaded quasi-statically to the present depth: p_in = max(cell memory,
    p_qs(z_s + z)). A rolling wheel thus forgets its loading transient within about one contact length, while a
    wheel at rest keeps it (creep, unloading).
    The contact pressure p at the lowest point (switching rule, :func:`terra.rheology.element_response`) scales
    the rim distribution of the quasi-static curve (Wong's reloading line in a rut): sigma(z') = p p_shape(z') /
    p_shape(z). In the quasi-static limit (eta -> 0) this is terra with pressure law p_qs, so :func:`terra.tpm`
    with that law is its steady state. The ruts it leaves unload along the element's own elastic stiffness c_f
    (k_0 = c_f, A_u = 0), whatever the terrain's default.

    Parameters
    ----------
    wheel : terra.Wheel
    rheology : terra.rheology.RheologicalSoil
    lateral : terra.lateral.LateralSoil or None
    speed_floor : float
        m/s, > 0.
    exit_angle : float
        rad, in [0, pi/2).
    transient_shear : bool
        Carry the contact deflection states (default True).

    Examples
    --------
    A wheel at rest, pressed 10 mm into fresh soil: the element yields (p_dyn rises), and the pressure on the rim
    is the plastic element's, so the wheel carries p_dyn times its quasi-static load shape.

    >>> import numpy as np, terra
    >>> from terra.rheology import RheologicalSoil, fresh_state
    >>> from terra.terrain import FlatSurface, Terrain
    >>> soil = RheologicalSoil(c_f=2e8, eta=2e6, mu_v=1.2e6, mu_p=2e3)
    >>> model = RheologicalContact(terra.wheels.MER, soil, None, speed_floor=1e-3, exit_angle=0.0)
    >>> ws = WheelState([0, 0, 0.13 - 0.01], np.eye(3), [0.0, 0, 0], [0, 0.0, 0])
    >>> ground = Terrain(FlatSurface(0.0), terra.soils.get("dry_sand"))     # shear parameters c, phi, K
    >>> f, m, sd, out = model.evaluate(0.0, ws, model.initial_state(), ground)
    >>> model.state_layout.names, model.initial_state().tolist() == [fresh_state(soil), 0.0, 0.0]
    (('p_dyn', 'shear_x', 'shear_y'), True)
    >>> bool(sd[0] > 0), bool(f[2] > 0), out.p_dyn == fresh_state(soil)      # the output is the state itself
    (True, True, True)
    """

    def __init__(self, wheel, rheology: RheologicalSoil, lateral: LateralSoil | None, speed_floor: float,
                 exit_angle: float, transient_shear: bool = True):
        super().__init__(wheel, lateral, speed_floor, exit_angle, transient_shear)
        if not isinstance(rheology, RheologicalSoil):
            raise ValueError(f"rheology must be a terra.rheology.RheologicalSoil, got {type(rheology).__name__}")
        self.rheology = rheology
        self.state_layout = StateLayout(("p_dyn",) + (_SHEAR_STATES if transient_shear else ()))
        self._p_qs = _quasi_static_curve(rheology)

    def initial_state(self) -> np.ndarray:
        state = np.zeros(self.n_states)
        state[self.state_layout.index("p_dyn")] = fresh_state(self.rheology)
        return state

    def _virgin(self, soil):
        rh = self.rheology
        return lambda z: quasi_static_pressure(z, rh)

    def _unloading(self, terrain):
        # one soil, one unloading law: the element unloads along its elastic stiffness (k_0 = c_f, A_u = 0)
        return RepetitiveLoading(self.rheology.c_f, 0.0, terrain.repetitive_loading.shear_reload)

    def _element(self, geo, p_dyn, memory, theta_1):
        """Contact pressure at the lowest point and d p_dyn / dt (switching rule plus rolling renewal); theta_1 the
        entry angle."""
        rh = self.rheology
        # depth of the element below the original surface (z_s = 0 in virgin soil)
        z_el, z_dot = (geo.z if memory.virgin else memory.z_s + geo.z), -geo.v_n
        # plastic memory of the soil arriving under the wheel: the front of the rim has loaded it quasi-statically to
        # the present depth, on top of what it remembers (virgin: mu_p; a rut cell: its p_u)
        p_cell = np.where(memory.z_u > 0, np.maximum(memory.p_u, rh.mu_p), rh.mu_p)
        # steady state of Eq. (21), p_qs (terra.rheology_curves.quasi_static_pressure), at the present depth
        p_in = np.maximum(p_cell, self._p_qs(z_el))
        # the element is loaded in the soil (z > 0), or at the surface while pressing in (z >= 0, z' > 0)
        contact, touching = geo.in_contact, geo.touching
        if not touching:
            contact = contact | ((geo.z >= 0) & (z_dot > 0))
            touching = bool(contact.all())
        # switching rule and Eq. (20) (terra.rheology.element_response) on the larger of state and memory
        p, p_dot = element_response(np.maximum(p_dyn, p_cell), z_el if touching else np.where(contact, z_el, 0.0),
                                    z_dot, rh)
        # ... plus renewal: rolling replaces the soil under the wheel at the rate |v_x| / l, l the contact length
        length = np.maximum(self.radius * np.sin(theta_1), 0.05 * self.radius)
        p_dot = p_dot + np.abs(geo.v_x) / length * (p_in - p_dyn)
        return p, (p_dot if touching else np.where(contact, p_dot, 0.0))

    def _law_factory(self, p):
        """make_law for :meth:`_evaluate_soil`: sigma(z') = p p_shape(z') / p_shape(z), kinked like p_shape."""
        rh = self.rheology
        floor = 1e-9 * max(rh.mu_v * self.radius, 1.0)
        z_0 = max(-rh.mu_p / rh.mu_v, 0.0)
        virgin = self._p_qs

        def make_law(sc, z, memory, slip, rows):
            pick = (lambda a: a) if rows is None else (lambda a: a[rows])
            z, p_c = z[:, None], pick(p)[:, None]
            if memory.virgin:
                shape, kink = virgin, z_0
            else:
                z_s, z_u, p_u, k_u = (pick(a)[:, None] for a in (memory.z_s, memory.z_u, memory.p_u, memory.k_u))
                shape = (lambda zp: reloading_pressure(z_s + zp, z_u, p_u, k_u, virgin))
                # the kink of the reloading line, or the threshold of p_qs where no wheel passed
                kink = np.where(z_u > 0.0, z_u - z_s, z_0)
            shape_ref = shape(z)
            ok = shape_ref > floor
            if ok.all():
                # sigma(z') = p * p_shape(z') / p_shape(z)
                scale = p_c / shape_ref
                return KinkedLaw(lambda zp: scale * shape(zp), kink)
            scale = np.where(ok, p_c / np.where(ok, shape_ref, 1.0), 0.0)
            # sigma(z') = p * p_shape(z') / p_shape(z); linear shape where the quasi-static curve is still zero
            return KinkedLaw(lambda zp: np.where(ok, scale * shape(zp), p_c * zp / np.maximum(z, 1e-12)),
                             np.where(ok, kink, 0.0))

        return make_law

    def _soil_result(self, geo, states, terrain, memory=None, p=None, exit_shear=False, entry=None) -> SoilResult:
        if memory is None:
            memory = self._memory(terrain, geo)
        if entry is None:
            entry = self._entry_angle(geo)
        if p is None:
            p = self._element(geo, self.state_layout.take(states, "p_dyn"), memory, entry[1])[0]
        return self._evaluate_soil(geo, states, terrain, self._law_factory(p), memory, exit_shear, entry)

    def _forces(self, geo, states, terrain) -> ContactParts:
        memory = self._memory(terrain, geo)
        p_dyn = self.state_layout.take(states, "p_dyn")
        entry = self._entry_angle(geo)
        p, p_dot = self._element(geo, p_dyn, memory, entry[1])
        res = self._soil_result(geo, states, terrain, memory, p, entry=entry)
        F_n = np.maximum(res.F_z, 0.0) if geo.touching else np.where(geo.in_contact, np.maximum(res.F_z, 0.0), 0.0)
        return self._parts(geo, res, F_n, p_dyn.copy(), p_dot[:, None])
