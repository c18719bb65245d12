r"""The wheel–ground interface: soft-soil contact models behind one protocol in the style of the Standard Tyre
Interface.

The protocol (:class:`WheelState`, :class:`ContactOutputs`, :class:`GroundContact` with ``evaluate``,
``evaluate_many``, ``initial_state``, ``record_pass``) lives in :mod:`terra.protocol` and is re-exported here.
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

from dataclasses import dataclass

import numpy as np

from terra._checks import check_scalar
from terra.batch_contact import Kinematics, SoilConstants, soft_soil_forces
from terra.contact import bekker_law
from terra.combined_shear import slip_ratios
from terra.contact_frame import contact_geometry, regularised_slip, slip_of_ratios, travel_weight
from terra.lateral import LateralSoil
from terra.multipass import RepetitiveLoading, reloading_pressure
from terra.protocol import ContactOutputs, ContactParts, GroundContact, StateLayout, WheelState  # noqa: F401
from terra.quadrature import KinkedLaw
from terra.rheology import RheologicalSoil, element_response, fresh_state
from terra.rheology_curves import quasi_static_curve as _quasi_static_curve, quasi_static_pressure  # noqa: F401
from terra.rigid_contact import RigidGroundContact  # noqa: F401  (re-exported: one model per module)
from terra.terrain import DeformableTerrain, Terrain
from terra.transient_shear import deflection_rate, relaxation_length, rim_speed_scale, transient_slip_ratio

__all__ = ["WheelState", "ContactOutputs", "GroundContact", "StateLayout", "SoftSoilContact", "RheologicalContact",
           "RigidGroundContact", "regularised_slip"]

_SHEAR_STATES = ("shear_x", "shear_y")


@dataclass(frozen=True)
class _SoilResult:
    """Blended soil forces of k wheels (arrays (k,)), the entry angle, the state rates of the deflection and the
    shear displacement the contact leaves at its exit (world x, y; (k, 2))."""

    F_z: np.ndarray
    F_x: np.ndarray
    M: np.ndarray
    R: np.ndarray
    F_y: np.ndarray
    p_bottom: np.ndarray
    theta_1: np.ndarray
    z_s: np.ndarray
    deflection_rate: object
    exit_shear: object


class _SoftSoilBase(GroundContact):
    """Shared soft-soil evaluation: terra's Eqs. 14–17 with a pressure law per wheel, plus the side force, for all
    wheels in one call of :func:`terra.batch_contact.soft_soil_forces`."""

    def __init__(self, wheel, lateral: LateralSoil | None, speed_floor: float, exit_angle: float,
                 transient_shear: bool):
        self.wheel = wheel
        self.radius = wheel.radius
        self.lateral = lateral
        self.speed_floor = check_scalar("speed_floor", speed_floor, 0.0, lo_open=True, unit="m/s")
        self.exit_angle = check_scalar("exit_angle", exit_angle, 0.0, np.pi / 2, hi_open=True, unit="rad")
        if not isinstance(transient_shear, bool):
            raise ValueError(f"transient_shear = {transient_shear!r} must be True or False")
        self.transient_shear = transient_shear
        self._constants = {}

    def _width(self) -> float:
        return self.wheel.width

    def _soil_constants(self, soil) -> SoilConstants:
        """Precomputed constants of ``soil`` (cached per soil object)."""
        hit = self._constants.get(id(soil))
        if hit is None or hit[0] is not soil:
            if len(self._constants) >= 64:      # a soil map that builds new Soil objects: keep the cache bounded
                self._constants.clear()
            hit = self._constants[id(soil)] = (soil, SoilConstants.of(soil, self.wheel))
        return hit[1]

    def _soils(self, terrain, pts) -> SoilConstants:
        """Constants of the soil under each wheel: one set if all wheels share the soil (the common case)."""
        if type(terrain) in (Terrain, DeformableTerrain) and not callable(terrain.soil_map):
            return self._soil_constants(terrain.soil_map)       # one soil everywhere (terrain.soil(x, y) is it)
        soils = [terrain.soil(x, y) for x, y in pts[:, :2].tolist()]
        first = soils[0]
        if all(s is first for s in soils):
            return self._soil_constants(first)
        return SoilConstants.stack([self._soil_constants(s) for s in soils])

    @staticmethod
    def _memory(terrain, geo):
        """What the soil under the contact points P remembers (:class:`terra.terrain.SoilMemory`): the reading at
        the lowest rim points q where P = q + z n has their x and y (a vertical normal), else read at P."""
        if geo.memory is not None and not geo.frame[:, :2, 2].any():
            return geo.memory
        return terrain.soil_memory(geo.point[:, 0], geo.point[:, 1])

    def _ratios(self, geo, states, theta_1):
        """Rolling and slip ratios the shear laws see (:mod:`terra.combined_shear`; with the transient shear those of
        the contact deflection, :mod:`terra.transient_shear`) and the rates of the deflection states."""
        rim = self.radius * geo.omega
        if not self.transient_shear:
            v_y = geo.v_y if self.lateral is not None else 0.0 * rim
            rolling, slip_x, slip_y = slip_ratios(rim, geo.v_x, v_y, self.speed_floor)
            return rolling, slip_x, slip_y, None
        # the deflection (u_bar_x, u_bar_y): adjacent columns of the states (StateLayout _SHEAR_STATES)
        first = self.state_layout.index("shear_x")
        u_bar = states[:, first:first + 2]
        contact = geo.in_contact
        # rim-speed scale D = max(|r omega|, v_floor) and rolling ratio rho = r omega / D (terra.combined_shear; the
        # slip ratios are those of the deflection below)
        D = rim_speed_scale(rim, self.speed_floor)
        rolling = rim / D
        L = relaxation_length(theta_1, self.exit_angle * contact if self.exit_angle else 0.0, self.radius)
        # slip velocity v_s = (r omega - v_x, v_y) in contact, (k, 2)
        v_s = np.zeros((len(rim), 2))
        np.subtract(rim, geo.v_x, out=v_s[:, 0])
        if self.lateral is not None:
            v_s[:, 1] = geo.v_y
        if not geo.touching:
            v_s[~contact] = 0.0
        # u_bar' = v_s - (D / L) u_bar; the laws see s = (1 - beta) u_bar / L + beta v_s / D
        D, L = D[:, None], L[:, None]
        s = transient_slip_ratio(u_bar, v_s, D, L)
        return rolling, s[:, 0], s[:, 1], deflection_rate(u_bar, v_s, D, L)

    def _entry_angle(self, geo):
        """Sinkage clipped to [0, r] and the entry angle theta_1 of each wheel."""
        z = np.minimum(np.maximum(geo.z, 0.0), self.radius)
        # entry angle from the sinkage: z = r (1 - cos theta_1)
        return z, np.arccos(1.0 - z / self.radius)

    def _evaluate_soil(self, geo, states, terrain, make_law, memory=None, exit_shear=False,
                       entry=None) -> _SoilResult:
        """Eqs. 14-17 (and the side force) for all wheels, blended between the forward-travelling branch and its
        mirror image (weight w of :func:`terra.contact_frame.travel_weight`); make_law(sc, z, memory, slip, rows)
        -> p(z'); ``memory`` the terrain's :class:`terra.terrain.SoilMemory` at the contact points if known;
        ``exit_shear``: also the shear displacement the contact leaves (for a rut's history); ``entry`` (z,
        theta_1) of :meth:`_entry_angle` if known."""
        floor = self.speed_floor
        z, theta_1 = self._entry_angle(geo) if entry is None else entry
        pts = geo.point
        if memory is None:
            memory = self._memory(terrain, geo)
        sc = self._soils(terrain, pts)
        rolling, slip_x, slip_y, rates = self._ratios(geo, states, theta_1)
        # the leading side follows the travel (terra.contact_frame.travel_weight); the shear the slip velocity
        weight = travel_weight(geo.v_x, floor)
        slip = slip_of_ratios(rolling, slip_x)
        share = geo.v_y / np.maximum(np.hypot(geo.v_x, geo.v_y), floor) if self.lateral is not None else 0.0 * z
        e_x, e_y = geo.frame[:, :2, 0], geo.frame[:, :2, 1]
        history = None
        if not memory.virgin and (memory.shear_x.any() or memory.shear_y.any()):
            history = (memory.shear_x * e_x[:, 0] + memory.shear_y * e_x[:, 1],
                       memory.shear_x * e_y[:, 0] + memory.shear_y * e_y[:, 1])
        k = len(z)
        if weight.min() == 1.0:
            # every wheel travels forwards: the forward branch alone, no blend
            kin = Kinematics(rolling, slip_x, slip_y, slip, share, *(history if history is not None else (None, None)))
            law = make_law(sc, z, memory, slip, None)
            K_e = None if history is None else memory.reload_fraction * sc.K
            res = soft_soil_forces(self.wheel, sc, theta_1, kin, self.exit_angle, law, self.lateral, z, K_e,
                                   exit_shear)
            F_z, F_x, M, R, F_y, p_bottom = (res.normal_force, res.drawbar_pull, -res.torque, res.rolling_resistance,
                                             res.lateral_force, res.p_bottom)
            j_x, j_y = res.exit_shear_x, res.exit_shear_y
        else:
            f_idx, b_idx = np.flatnonzero(weight > 0.0), np.flatnonzero(weight < 1.0)
            rows = np.concatenate([f_idx, b_idx])
            sign = np.concatenate([np.ones(len(f_idx)), -np.ones(len(b_idx))])
            share_w = np.concatenate([weight[f_idx], 1.0 - weight[b_idx]])
            sc_r = sc.take(rows)
            kin = Kinematics(sign * rolling[rows], sign * slip_x[rows], slip_y[rows], sign * slip[rows], share[rows],
                             None if history is None else sign * history[0][rows],
                             None if history is None else history[1][rows])
            law = make_law(sc_r, z[rows], memory, kin.slip, rows)
            K_e = None if history is None else memory.reload_fraction * sc_r.K
            res = soft_soil_forces(self.wheel, sc_r, theta_1[rows], kin, self.exit_angle, law, self.lateral, z[rows],
                                   K_e, exit_shear)
            # mirrored branch: drawbar pull, spin torque and the exit shear along e_x change sign
            parts = [res.normal_force, sign * res.drawbar_pull, -sign * res.torque, res.rolling_resistance,
                     res.lateral_force, res.p_bottom, sign * res.exit_shear_x, res.exit_shear_y]
            # F = w F_fwd + (1 - w) F_mirror: continuous through rest and through a reversal of the travel
            F_z, F_x, M, R, F_y, p_bottom, j_x, j_y = (np.bincount(rows, share_w * a, minlength=k) for a in parts)
        exit_world = j_x[:, None] * e_x + j_y[:, None] * e_y if exit_shear else None
        return _SoilResult(F_z, F_x, M, R, F_y, p_bottom, theta_1, memory.z_s, rates, exit_world)

    def _parts(self, geo, res: _SoilResult, F_n, p_dyn, extra_rates) -> ContactParts:
        """ContactParts of the soil result (the state rates in the order of ``state_layout``)."""
        k = len(F_n)
        rates = [r for r in (extra_rates, res.deflection_rate) if r is not None]
        # (one rate array is fresh: handed over as it is)
        state_dot = (rates[0] if len(rates) == 1 else np.concatenate(rates, axis=1)) if rates else np.zeros((k, 0))
        if self.wheel.grouser_count:
            arc = res.theta_1 + self.exit_angle * geo.in_contact if self.exit_angle else res.theta_1
            grousers = self.wheel.grouser_count * arc / (2 * np.pi)
        else:
            grousers = np.zeros(k)
        return ContactParts(F_x=res.F_x, F_y=res.F_y, F_z=F_n, M=res.M, at_point=None, state_dot=state_dot,
                            rut_depth=res.z_s, entry_angle=res.theta_1, grousers_in_contact=grousers,
                            rolling_resistance=res.R, p_dyn=p_dyn)

    def record_pass(self, wheel_state: WheelState, terrain, length_behind: float, state=None) -> int:
        if not hasattr(terrain, "record_pass"):
            return 0
        ws = wheel_state
        geo = contact_geometry(ws.position[None], ws.rotation[None], ws.velocity[None], ws.angular_velocity[None],
                               self.radius, terrain)
        if float(geo.z[0]) <= 0.0:
            return 0
        exit_shear = self._exit_shear(geo, state, terrain)[0]
        e_x = geo.frame[0, :, 0]
        point = geo.point[0] - geo.z[0] * geo.frame[0, :, 2]       # lowest rim point
        return terrain.record_pass(point, geo.frame[0, :, 2], float(np.arctan2(e_x[1], e_x[0])), self._width(),
                                   length_behind, self._virgin(terrain.soil(point[0], point[1])),
                                   self._unloading(terrain), exit_shear)

    def record_passes(self, positions, rotations, velocities, angular_velocities, terrain, lengths_behind) -> int:
        """:meth:`record_pass` of k wheels in one call (point states in the canonical order, arrays (k, 3), (k, 3, 3),
        (k, 3), (k, 3); ``lengths_behind`` (k,) m; steady exit shear): one contact geometry and one exit shear for
        the k wheels, then each wheel's cells in turn, as k calls of :meth:`record_pass` in that order (test: the
        same terrain to 1e-12). Returns the number of cells deepened."""
        if not hasattr(terrain, "record_pass"):
            return 0
        geo = contact_geometry(positions, rotations, velocities, angular_velocities, self.radius, terrain)
        rows = np.flatnonzero(geo.z > 0.0)
        if not len(rows):
            return 0
        if len(rows) < len(geo.z):   # the wheels in the soil only
            picked = (np.asarray(a, dtype=float)[rows] for a in (positions, rotations, velocities, angular_velocities))
            geo = contact_geometry(*picked, self.radius, terrain)
        exit_shear = self._exit_shear(geo, None, terrain)
        lowest = geo.point - geo.z[:, None] * geo.frame[:, :, 2]       # lowest rim points
        headings = np.arctan2(geo.frame[:, 1, 0], geo.frame[:, 0, 0])
        unloading, width, lengths = self._unloading(terrain), self._width(), np.asarray(lengths_behind, dtype=float)
        cells = 0
        for n, k in enumerate(rows):
            virgin = self._virgin(terrain.soil(lowest[n, 0], lowest[n, 1]))
            cells += terrain.record_pass(lowest[n], geo.frame[n, :, 2], float(headings[n]), width, float(lengths[k]),
                                         virgin, unloading, exit_shear[n])
        return cells

    def _exit_shear(self, geo, state, terrain):
        """The shear displacement (world x, y) the contacts of ``geo`` (k wheels) leave at their exit, (k, 2): with
        the given states (one wheel), or in steady state (the deflection of the present slip velocities)."""
        k = len(geo.z)
        states = np.asarray(self.initial_state() if state is None else state, dtype=float).reshape(1, -1)
        states = np.repeat(states, k, axis=0) if k > 1 else states
        if state is None and self.transient_shear:
            rim = self.radius * geo.omega
            theta_1 = np.arccos(1.0 - np.minimum(np.maximum(geo.z, 0.0), self.radius) / self.radius)
            # the steady deflection u_bar = L v_s / D (terra.transient_shear)
            D = rim_speed_scale(rim, self.speed_floor)
            L = relaxation_length(theta_1, self.exit_angle, self.radius)
            states[:, self.state_layout.index("shear_x")] = L / D * (rim - geo.v_x)
            states[:, self.state_layout.index("shear_y")] = L / D * geo.v_y
        return self._soil_result(geo, states, terrain, exit_shear=True).exit_shear

    def _unloading(self, terrain):
        """The unloading line the ruts of this model follow (None: the terrain's own)."""
        return None

    def _virgin(self, soil):
        raise NotImplementedError

    def _soil_result(self, geo, states, terrain, exit_shear=False) -> _SoilResult:
        raise NotImplementedError


class SoftSoilContact(_SoftSoilBase):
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

    def _soil_result(self, geo, states, terrain, exit_shear=False) -> _SoilResult:
        return self._evaluate_soil(geo, states, terrain, self._make_law, exit_shear=exit_shear)

    def _forces(self, geo, states, terrain) -> ContactParts:
        res = self._soil_result(geo, states, terrain)
        contact = geo.in_contact
        # soil pushes, never pulls: damping only while in contact, total normal force >= 0
        F_n = np.maximum(res.F_z - self.damping * geo.v_n, 0.0)
        if geo.touching:
            return self._parts(geo, res, F_n, res.p_bottom, None)
        return self._parts(geo, res, np.where(contact, F_n, 0.0), np.where(contact, res.p_bottom, 0.0), None)


class RheologicalContact(_SoftSoilBase):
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

    def _soil_result(self, geo, states, terrain, memory=None, p=None, exit_shear=False, entry=None) -> _SoilResult:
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
