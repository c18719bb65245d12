"""Six wheels on the ground: terra's STI-style wheel–ground models wired to the rover's wheel kinematics.

:class:`SixWheelGround` evaluates one :class:`terra.interface.GroundContact` for all six wheels at once
(``evaluate_many``, arguments in the canonical order of point states: position, rotation, velocity, angular
velocity), hands the forces and torques over in world axes (the frame mbs adds J^T F in), and between
integration chunks commits the six ruts to a deformable terrain (multipass: the middle and rear wheels then run
in the ruts of the front wheels). :func:`soft_soil`, :func:`rheological_soil` and :func:`rigid_ground` build
the contact models with the parameters below; :func:`terrain_extent` sizes the terrain grid for a rover.

The rotation passed as "carrier" rotation is the wheel's hub frame from mbs (its y column is the axle; the spin
angle is not in it). terra hands the forces and torques over in world axes (``evaluate_many(..., frame="world")``),
the frame in which mbs sums J^T F: no rotation into the carrier frame and back.

Contact parameters (PLACEHOLDER where marked; SI units)
--------------------------------------------------------
=========================  ==================  =======================================================
name                       value               meaning / source
=========================  ==================  =======================================================
``SOFT_DAMPING``           500 N s/m           normal damper of the steady-state soft-soil contact: 0.5
                                               of critical on dry sand (Bekker contact stiffness 8.1e3 to
                                               9.0e3 N/m at the static loads 93-124 N, terra.steady_state.
                                               normal_stiffness; 29 kg wheel share); 2000 was 2x critical
``SPEED_FLOOR``            0.005 m/s           slip regularisation v_floor (below the 0.05 m/s drive)
``LATERAL_K_Y``            K of the soil       lateral shear modulus K_y = K (Ishigami et al. 2007 use
                                               a value close to the longitudinal K)
``SOIL_DENSITY``           1600 kg/m^3         bulk density for the bulldozing unit weight (PLACEHOLDER)
``REPETITIVE``             k_0 2e7 Pa/m,       Wong's unloading slope k_u = k_0 + A_u z_u of the steady
                           A_u 5e8 Pa/m^2      soft-soil contact's ruts (terra's examples; PLACEHOLDER);
                                               the rheological contact unloads its ruts along its own
                                               c_f (k_0 = c_f, A_u = 0: one soil, one unloading law)
``RHEOLOGY_C_F``           2e8 Pa/m            elastic stiffness c_f (Project Chrono's Mars SCM demo)
``RHEOLOGY_TAU``           1e-2 s              creep time eta/c_f (PLACEHOLDER). Chrono's demo gives
                                               3e4 / 2e8 = 1.5e-4 s, which makes the element so stiff
                                               that a run goes at 0.006x real time (LSODA); 1e-2 s is
                                               still 100x shorter than the ~1 s a 0.05 m/s wheel takes
                                               to cross its contact patch, so the soil stays
                                               quasi-static at the drive's time scale
``RIGID_STIFFNESS``        1e6 N/m             penalty stiffness (0.1 mm under a Mars wheel load)
``RIGID_DAMPING``          3000 N s/m          penalty damping (~0.3 of critical)
``RIGID_LAW``              coulomb             the default friction law of rigid ground: Coulomb
                                               friction regularised over a small slip (issue 16: a metal
                                               wheel on rock has no rubber-tyre slip peak); the other
                                               law of ``GROUND_LAWS``, burckhardt, is the tyre curve
``RIGID_COULOMB``          mu 0.6, s_0 0.01    terra.rigid_ground.METAL_ON_ROCK (both PLACEHOLDER there);
                                               ``friction`` replaces mu, s_0 stays
``RIGID_SURFACE``          dry_cobblestone     Burckhardt curve of terra.rigid_ground (peak mu 1.0),
                                               scaled to ``friction`` (the peak)
=========================  ==================  =======================================================
"""
from __future__ import annotations

import contextlib

import numpy as np

from terra.interface import RheologicalContact, RigidGroundContact, SoftSoilContact, WheelState
from terra.lateral import LateralSoil
from terra.multipass import RepetitiveLoading
from terra.rheology_curves import quasi_static_pressure
from terra.rheology_fit import fit_to_bekker
from terra.rigid_ground import METAL_ON_ROCK, SURFACES, BurckhardtCurve, CoulombCurve
from terra.terrain import DeformableTerrain

from rovers.config import GROUND_LAWS, check_ground_law
from rovers.result import WHEELS

__all__ = ["SixWheelGround", "soft_soil", "rheological_soil", "rigid_ground", "deformable_terrain", "terrain_extent"]

SOFT_DAMPING = 500.0  # N s/m: 0.5 of critical at MER's static loads on dry sand (table)
SPEED_FLOOR = 0.005  # m/s
SOIL_DENSITY = 1600.0  # kg/m^3, PLACEHOLDER
REPETITIVE = (2e7, 5e8)  # (k_0 Pa/m, A_u Pa/m^2), PLACEHOLDER
RHEOLOGY_C_F = 2e8  # Pa/m, Chrono Mars SCM demo elastic stiffness
RHEOLOGY_TAU = 1e-2  # s, PLACEHOLDER (see table)
RHEOLOGY_FIT_RANGE = (0.002, 0.05)  # m, sinkage range of the Bekker fit
RIGID_STIFFNESS = 1e6  # N/m
RIGID_DAMPING = 3000.0  # N s/m
RIGID_LAW = GROUND_LAWS[0]  # "coulomb"
RIGID_COULOMB = METAL_ON_ROCK  # mu 0.6, s_0 0.01 (PLACEHOLDER in terra.rigid_ground)
RIGID_SURFACE = "dry_cobblestone"


def _lateral(soil, gravity):
    return LateralSoil(K_y=soil.K, unit_weight=SOIL_DENSITY * gravity)


def soft_soil(soil, gravity: float, wheel):
    """Steady-state soft-soil contact (terra Eqs. 1-17, side force, Wong reloading in ruts), no states.

    ``soil`` is a :class:`terra.Soil`, ``gravity`` [m/s^2] sets the soil's unit weight for the side force
    (bulldozing), ``wheel`` a :class:`terra.Wheel` (the rover's: radius, width, grousers).

    Examples
    --------
    >>> import terra
    >>> sand = terra.soils.get("dry_sand")
    >>> contact = soft_soil(sand, 3.71, terra.wheels.MER)
    >>> contact.n_states, contact.damping == SOFT_DAMPING, contact.radius      # the contact deflection (x, y)
    (2, True, 0.13)
    >>> contact.lateral.K_y == sand.K, round(contact.lateral.unit_weight, 9) == SOIL_DENSITY * 3.71
    (True, True)
    """
    return SoftSoilContact(wheel, _lateral(soil, gravity), damping=SOFT_DAMPING, speed_floor=SPEED_FLOOR,
                           exit_angle=0.0)


def rheological_soil(soil, gravity: float, wheel):
    """Rheological soft-soil contact (Eqs. 18-24): c_f, tau as in the module table, mu_v, mu_p fitted to Bekker.

    Examples
    --------
    Three states per wheel (p_dyn and the contact deflection); the element's creep time eta / c_f is
    ``RHEOLOGY_TAU``:

    >>> import terra
    >>> contact = rheological_soil(terra.soils.get("dry_sand"), 3.71, terra.wheels.MER)
    >>> contact.n_states, contact.rheology.c_f == RHEOLOGY_C_F
    (3, True)
    >>> round(contact.rheology.eta / contact.rheology.c_f, 12) == RHEOLOGY_TAU, bool(contact.rheology.mu_v > 0)
    (True, True)
    """
    fit = fit_to_bekker(soil, wheel.width, RHEOLOGY_FIT_RANGE, RHEOLOGY_C_F, RHEOLOGY_TAU)
    return RheologicalContact(wheel, fit.soil, _lateral(soil, gravity), speed_floor=SPEED_FLOOR, exit_angle=0.0)


def rigid_ground(radius: float, width: float, peak_friction: float | None = None, law: str = RIGID_LAW):
    """Rigid ground: penalty contact and the friction law ``law`` (:data:`rovers.config.GROUND_LAWS`).

    ``"coulomb"`` (the default): Coulomb friction regularised over the slip s_0 of ``RIGID_COULOMB``,
    mu tanh(i / s_0) with mu = ``peak_friction`` (None: ``RIGID_COULOMB.mu``, 0.6); a metal wheel on rock.
    ``"burckhardt"``: the Burckhardt tyre curve ``RIGID_SURFACE``, scaled to peak at ``peak_friction`` if given.
    Both act on the combined slip (terra's friction circle). An unknown ``law`` is a ValueError naming the laws.

    Examples
    --------
    Coulomb by default, with the friction asked for; the tyre curve keeps its shape and peaks at it:

    >>> contact = rigid_ground(0.13, 0.16, peak_friction=0.8)
    >>> type(contact.curve).__name__, contact.curve.mu, contact.curve.regularising_slip
    ('CoulombCurve', 0.8, 0.01)
    >>> rigid_ground(0.13, 0.16).curve.mu == RIGID_COULOMB.mu
    True
    >>> from terra.rigid_ground import SURFACES
    >>> tyre = rigid_ground(0.13, 0.16, peak_friction=0.6, law="burckhardt")
    >>> round(tyre.curve.peak_mu, 9), tyre.curve.c_2 == SURFACES[RIGID_SURFACE].c_2
    (0.6, True)
    >>> tyre.stiffness == RIGID_STIFFNESS, tyre.n_states
    (True, 0)
    >>> rigid_ground(0.13, 0.16, law="tyre")
    Traceback (most recent call last):
    ...
    ValueError: ground law must be one of coulomb, burckhardt, got 'tyre'
    """
    if check_ground_law(law) == "coulomb":
        mu = RIGID_COULOMB.mu if peak_friction is None else peak_friction
        curve = CoulombCurve(mu, RIGID_COULOMB.regularising_slip)
    else:
        curve = SURFACES[RIGID_SURFACE]
        if peak_friction is not None:
            k = peak_friction / curve.peak_mu
            curve = BurckhardtCurve(curve.c_1 * k, curve.c_2, curve.c_3 * k)
    return RigidGroundContact(radius, width, RIGID_STIFFNESS, RIGID_DAMPING, curve, SPEED_FLOOR)


def deformable_terrain(surface, soil, x_range, y_range, cell_size=0.02):
    """A terra DeformableTerrain on ``surface`` that keeps ruts (layer 0.3 m, pure compaction).

    ``x_range``, ``y_range`` [m] bound the grid of square cells of ``cell_size`` [m].

    Examples
    --------
    >>> import terra
    >>> from terra.terrain import FlatSurface
    >>> ground = deformable_terrain(FlatSurface(0.0), terra.soils.get("dry_sand"), (0.0, 2.0), (-1.0, 1.0))
    >>> ground.thickness.shape, ground.layer_thickness, ground.berm_fraction, float(ground.height(1.0, 0.0))
    ((100, 100), 0.3, 0.0, 0.0)
    """
    return DeformableTerrain(surface, soil, x_range, y_range, cell_size, RepetitiveLoading(*REPETITIVE),
                             layer_thickness=0.3, density=SOIL_DENSITY, berm_fraction=0.0)


def terrain_extent(wheel_centres, radius: float, width: float, travel: float):
    """(x_range, y_range) [m] of a terrain grid for a rover whose wheel centres at rest are ``wheel_centres``
    (k, 3) and that is commanded ``travel`` [m] forward.

    The grid reaches at least 0.25 m behind the rear rims, 0.8 m beyond the front rims after the travel and
    0.2 m beside the outer wheel edges, and never less than MER's grid (-1 m .. travel + 1.5 m, y +-1 m). Off the
    grid the soil is virgin (no ruts), so a rover that leaves it still runs on soil.

    Examples
    --------
    MER (wheel centres up to 0.605 m behind, 0.569 m ahead, 0.621 m out): MER's grid; Scarecrow's is larger:

    >>> mer = np.array([[0.569, 0.553, 0.13], [-0.046, 0.621, 0.13], [-0.605, 0.553, 0.13]])
    >>> [[float(v) for v in r] for r in terrain_extent(mer, 0.13, 0.16, 0.5)] == [[-1.0, 2.0], [-1.0, 1.0]]
    True
    >>> scarecrow = np.array([[1.095, 1.063, 0.25], [-0.089, 1.194, 0.25], [-1.163, 1.063, 0.25]])
    >>> [tuple(round(v, 3) for v in r) for r in terrain_extent(scarecrow, 0.25, 0.4, 0.5)]
    [(-1.663, 2.645), (-1.594, 1.594)]
    """
    c = np.asarray(wheel_centres, dtype=float)
    rear, front = float(np.min(c[:, 0])) - radius, float(np.max(c[:, 0])) + radius
    side = float(np.max(np.abs(c[:, 1]))) + 0.5 * width
    x_range = (min(-1.0, rear - 0.25), max(travel + 1.5, front + travel + 0.8))
    half = max(1.0, side + 0.2)
    return x_range, (-half, half)


class SixWheelGround:
    """The six wheel–ground contacts of a rover (one terra contact model, one terrain).

    Parameters
    ----------
    contact : terra.interface.GroundContact
        Any contact model; its ``n_states`` states per wheel (0 for the steady soils, 1 for the rheological
        soil, more for a model with e.g. a transient shear displacement) are handled generically.
    terrain : terra terrain (plain or deformable)
    presink : array (6,), optional
        Start sinkage [m] of each wheel (FL..RR; 0: touching); a rheological soil starts at its quasi-static
        state there.

    Examples
    --------
    Six wheels at rest on rigid ground, each pressed 0.1 mm in: the penalty spring gives k z = 100 N, straight
    up in world axes, and no traction:

    >>> from terra.terrain import FlatSurface, Terrain
    >>> ground = SixWheelGround(rigid_ground(0.13, 0.16), Terrain(FlatSurface(0.0), None))
    >>> centres = np.column_stack([[0.57, 0.57, 0.0, 0.0, -0.6, -0.6], [0.55, -0.55] * 3, np.full(6, 0.13 - 1e-4)])
    >>> rest, axes = np.zeros((6, 3)), np.repeat(np.eye(3)[None], 6, axis=0)
    >>> F, T, rates, out = ground.evaluate(0.0, centres, axes, rest, rest, ground.initial_state())
    >>> np.round(F[:, 2], 9).tolist(), bool(np.all(F[:, :2] == 0.0)), rates.shape
    ([100.0, 100.0, 100.0, 100.0, 100.0, 100.0], True, (0,))
    >>> sorted(out)
    ['drawbar_pull', 'forward_speed', 'normal_load', 'sinkage', 'slip']

    On sand, driven at 20 % slip 10 mm deep, the wheels carry load; from fresh soil (zero contact deflection) the
    shear builds up (the deflection's rates are the slip velocity, terra.transient_shear) before they pull; a
    rheological contact adds p_dyn:

    >>> import terra
    >>> sand = terra.soils.get("dry_sand")
    >>> soft = SixWheelGround(soft_soil(sand, 3.71, terra.wheels.MER), Terrain(FlatSurface(0.0), sand))
    >>> centres[:, 2] = 0.13 - 0.01
    >>> v, w = np.tile([0.05, 0.0, 0.0], (6, 1)), np.tile([0.0, 0.05 / 0.13 / 0.8, 0.0], (6, 1))
    >>> F, T, rates, out = soft.evaluate(0.0, centres, axes, v, w, soft.initial_state())
    >>> np.round(out["slip"], 9).tolist() == [0.2] * 6, bool(np.all(F[:, 2] > 0) and np.all(rates[::2] > 0))
    (True, True)
    >>> SixWheelGround(rheological_soil(sand, 3.71, terra.wheels.MER), soft.terrain).state_names[:2]
    ('ground0_FL', 'ground1_FL')
    """

    def __init__(self, contact, terrain, presink=None):
        self.contact, self.terrain = contact, terrain
        self.presink = np.zeros(6) if presink is None else np.asarray(presink, dtype=float)
        #: states per wheel of the contact model
        self.n_states = int(contact.n_states)
        self.state_names = tuple(f"ground{k}_{w}" for w in WHEELS for k in range(self.n_states))

    def initial_state(self) -> np.ndarray:
        """Soil states of the six wheels, shape (6 n_states,), wheel by wheel: fresh soil; for a rheological
        contact whose wheels start pressed in (``presink``), the quasi-static state of Eq. (21) at that depth,
        p_dyn = p_qs(z), the soil a wheel pressed in slowly leaves behind."""
        states = np.tile(self.contact.initial_state(), (6, 1))
        rheology = getattr(self.contact, "rheology", None)
        if rheology is not None and np.any(self.presink > 0.0):
            # p_dyn = max(p_qs(z), fresh state) per wheel
            states[:, 0] = np.maximum(quasi_static_pressure(self.presink, rheology), states[:, 0])
        return states.ravel()

    def evaluate(self, t, positions, rotations, velocities, angular_velocities, states):
        """World-axes force and torque on each wheel centre (k, 3), state rates (k n_states,), output arrays (k,).

        Arguments in the canonical order of point states (as terra's ``evaluate_many``): positions (k, 3),
        rotations (k, 3, 3), velocities (k, 3), angular velocities (k, 3), world axes; ``states`` the contact
        states of the k wheels, wheel by wheel (k n_states,). k = 6 for the rover; a multiple of 6 evaluates
        several rover states at once (the finite-difference columns of a Jacobian): the wheels are independent.
        """
        states = np.asarray(states, dtype=float).reshape(len(positions), self.n_states)
        # terra hands the wrench over in world axes, the frame mbs sums J^T F in (no rotation and its inverse)
        F, T, rates, out = self.contact.evaluate_many(t, positions, rotations, velocities, angular_velocities,
                                                      states, self.terrain, frame="world")
        e_x = out.contact_frame[:, :, 0]
        v_x = np.add.reduce(velocities * e_x, axis=1)
        outputs = {"slip": out.slip, "sinkage": out.sinkage, "normal_load": out.normal_force,
                   "drawbar_pull": out.longitudinal_force, "forward_speed": v_x}
        return F, T, np.asarray(rates, dtype=float).ravel(), outputs

    def frozen(self):
        """The context a chunk is integrated in: the terrain's cells do not change inside it (between two commits),
        so that a deformable terrain's readings skip the cells no wheel touched
        (:meth:`terra.terrain.DeformableTerrain.frozen_cells`, the same numbers); no context for a terrain
        without cells."""
        frozen_cells = getattr(self.terrain, "frozen_cells", None)
        return contextlib.nullcontext() if frozen_cells is None else frozen_cells()

    def commit(self, res, rover) -> int:
        """Record the six ruts after a chunk ``res`` (an mbs SimulationResult); returns cells deepened."""
        if not hasattr(self.terrain, "record_pass"):
            return 0
        system = rover.system
        n_q, n_u = system.n_q, system.n_u
        y_end, y_start = res.y[:, -1], res.y[:, 0]
        qp = np.zeros(system.n_p)
        ps = system.point_state(y_end[:n_q], y_end[n_q:n_q + n_u], qp, qp)
        p0 = system.point_state(y_start[:n_q], y_start[n_q:n_q + n_u], qp, qp).position
        k = list(rover.wheel_point)
        travelled = np.linalg.norm(ps.position[k, :2] - p0[k, :2], axis=1)
        # the six ruts in one call (terra's record_passes: one contact geometry and exit shear for the six wheels)
        return self.contact.record_passes(ps.position[k], ps.rotation[k], ps.velocity[k], ps.angular_velocity[k],
                                          self.terrain, travelled + 2.0 * self.terrain.cell_size)
