r"""The soft-soil evaluation both soft-soil contacts of :mod:`terra.interface` share: terra's Eqs. 14–17 and the
side force for k wheels in one call, blended between the travelling branch and its mirror image, with the transient
shear, and the commit of the ruts the wheels leave.

:class:`SoftSoilBase` is the base of :class:`terra.interface.SoftSoilContact` and
:class:`terra.interface.RheologicalContact`; a subclass supplies its pressure law (``make_law``), its states and its
virgin loading curve. The contact frame, which side meets fresh soil (the travel weight w of
:func:`terra.contact_frame.travel_weight`, F = w F_fwd + (1 - w) F_mirror) and the transient shear (the contact
deflection u_bar of :mod:`terra.transient_shear`) are described in :mod:`terra.interface`.

Symbol table
------------
=========  ====================  ================================================  ======
symbol     Python                meaning                                           unit
=========  ====================  ================================================  ======
z          ``z``                 sinkage, clipped to [0, r]                        m
z_s        ``z_s``               rut depth at the contact point                    m
theta_1    ``theta_1``           entry angle, arccos(1 - z/r)                      rad
w          ``weight``            weight of the forward-travelling branch           --
r omega    ``rim``               rim speed                                         m/s
D          ``D``                 rim-speed scale max(|r omega|, v_floor)           m/s
L          ``L``                 relaxation length of the contact deflection       m
u_bar      ``u_bar``             contact deflection (states shear_x, shear_y)      m
v_s        ``v_s``               slip velocity (r omega - v_x, v_y)                m/s
F_z        ``F_z``               force along n                                     N
F_x        ``F_x``               force along e_x (drawbar pull)                    N
F_y        ``F_y``               force along e_y                                   N
M          ``M``                 soil torque about the axle (on the wheel)         N m
R          ``R``                 compaction (rolling) resistance                   N
=========  ====================  ================================================  ======
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terra._checks import check_scalar
from terra.batch_contact import Kinematics, SoilConstants, soft_soil_forces
from terra.combined_shear import slip_ratios
from terra.contact_frame import contact_geometry, slip_of_ratios, travel_weight
from terra.lateral import LateralSoil
from terra.protocol import ContactParts, GroundContact, WheelState
from terra.terrain import DeformableTerrain, Terrain
from terra.transient_shear import deflection_rate, relaxation_length, rim_speed_scale, transient_slip_ratio

__all__ = ["SoftSoilBase", "SoilResult"]


@dataclass(frozen=True)
class SoilResult:
    """Blended soil forces of k wheels (arrays (k,)), the entry angle, the state rates of the deflection and the
    shear displacement the contact leaves at its exit (world x, y; (k, 2)).

    Examples
    --------
    >>> import dataclasses
    >>> [f.name for f in dataclasses.fields(SoilResult)][:7]     # F_z, F_x, M, R, F_y [N, N m], p [Pa], rad
    ['F_z', 'F_x', 'M', 'R', 'F_y', 'p_bottom', 'theta_1']
    """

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


class SoftSoilBase(GroundContact):
    """Shared soft-soil evaluation: terra's Eqs. 14–17 with a pressure law per wheel, plus the side force, for all
    wheels in one call of :func:`terra.batch_contact.soft_soil_forces`.

    Examples
    --------
    The base of both soft-soil contacts; its settings are checked before anything is evaluated:

    >>> import terra
    >>> from terra.interface import RheologicalContact, SoftSoilContact
    >>> issubclass(SoftSoilContact, SoftSoilBase), issubclass(RheologicalContact, SoftSoilBase)
    (True, True)
    >>> SoftSoilBase(terra.wheels.MER, None, speed_floor=0.0, exit_angle=0.0, transient_shear=False)
    Traceback (most recent call last):
    ...
    ValueError: speed_floor = 0 m/s is outside the allowed range (0, inf)
    """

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

    def reading_width(self):
        """The wheel's width b [m]: a soft-soil contact reads a terrain's memory (ruts) across its whole width
        (:func:`terra.contact_frame.contact_geometry`; a subclass returning None reads at the mid-plane)."""
        return self._width()

    def _width(self) -> float:
        """The wheel's width b, m: what its ruts cover and what it reads of a terrain's memory."""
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

    def _memory(self, terrain, geo):
        """What the soil under the contact points P remembers (:class:`terra.terrain.SoilMemory`) across the
        wheel's width: the reading at the lowest rim points q where P = q + z n has their x and y (a vertical
        normal), else read at P."""
        if geo.memory is not None and not geo.frame[:, :2, 2].any():
            return geo.memory
        width = self.reading_width()
        return terrain.soil_memory(geo.point[:, 0], geo.point[:, 1], None if width is None else geo.frame[:, :2, 1],
                                   width)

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
                       entry=None) -> SoilResult:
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
        return SoilResult(F_z, F_x, M, R, F_y, p_bottom, theta_1, memory.z_s, rates, exit_world)

    def _parts(self, geo, res: SoilResult, F_n, p_dyn, extra_rates) -> ContactParts:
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
                               self.radius, terrain, self.reading_width())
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
        the k wheels, then the k wheels' cells at once (a terrain's ``record_passes``, else each wheel's in turn):
        the terrain of k calls of :meth:`record_pass` in that order, bit for bit. Returns the number of cells
        deepened."""
        if not hasattr(terrain, "record_pass"):
            return 0
        geo = contact_geometry(positions, rotations, velocities, angular_velocities, self.radius, terrain,
                               self.reading_width())
        rows = np.flatnonzero(geo.z > 0.0)
        if not len(rows):
            return 0
        if len(rows) < len(geo.z):   # the wheels in the soil only
            picked = (np.asarray(a, dtype=float)[rows] for a in (positions, rotations, velocities, angular_velocities))
            geo = contact_geometry(*picked, self.radius, terrain, self.reading_width())
        exit_shear = self._exit_shear(geo, None, terrain)
        lowest = geo.point - geo.z[:, None] * geo.frame[:, :, 2]       # lowest rim points
        headings = np.arctan2(geo.frame[:, 1, 0], geo.frame[:, 0, 0])
        unloading, width, lengths = self._unloading(terrain), self._width(), np.asarray(lengths_behind, dtype=float)
        virgins = [self._virgin(terrain.soil(x, y)) for x, y in lowest[:, :2].tolist()]
        if hasattr(terrain, "record_passes"):
            # the k ruts at once (terra.terrain.DeformableTerrain.record_passes: the same cells as k record_pass)
            return terrain.record_passes(lowest, geo.frame[:, :, 2], headings, width, lengths[rows], virgins,
                                         unloading, exit_shear)
        cells = 0
        for n, k in enumerate(rows):
            cells += terrain.record_pass(lowest[n], geo.frame[n, :, 2], float(headings[n]), width, float(lengths[k]),
                                         virgins[n], unloading, exit_shear[n])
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

    def _soil_result(self, geo, states, terrain, exit_shear=False) -> SoilResult:
        raise NotImplementedError
