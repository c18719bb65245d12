r"""The wheel–ground protocol in the style of the Standard Tyre Interface: wheel state, outputs, the base class.

A multibody code holds one contact model per wheel type and, in every right-hand-side evaluation, calls

.. code-block:: python

    force, torque, state_dot, outputs = model.evaluate(t, wheel_state, state, terrain)
    forces, torques, state_dots, outputs = model.evaluate_many(t, positions, rotations, velocities,
                                                               angular_velocities, states, terrain,
                                                               frame="carrier")

* ``wheel_state`` (:class:`WheelState`): wheel centre position [m], rotation matrix of the wheel carrier
  (columns: carrier x forward, y along the axle to the left, z up, in world coordinates), centre velocity
  [m/s] and angular velocity of the wheel [rad/s], all in the world frame (x, y horizontal, z up);
* ``state``: the model's own states, shape ``(model.n_states,)``, named by ``model.state_layout``, starting
  from ``model.initial_state()``; ``state_dot`` is their time derivative (append both to the multibody state
  vector);
* ``terrain``: a :mod:`terra.terrain` object giving height, normal, soil and loading state at (x, y);
* ``force``, ``torque``: shape (3,), acting on the wheel at its centre, in the **wheel-carrier frame** C [N, N m],
  i.e. ``R.T @ f_world`` (STI); with ``frame="world"`` in world axes, as a multibody code that sums forces in
  world axes needs them (no rotation there and back). Only the second column of R (the axle) enters the contact
  geometry, so any frame whose y axis is the axle (the carrier, or the spinning wheel body) may be passed;
* ``outputs``: :class:`ContactOutputs` (slip, slip angle, sinkage, rut depth, grousers in contact, contact point,
  the contact-frame forces, ...), like STI's extra outputs.

The implementations live in :mod:`terra.interface` (soft soil, rheological soil) and :mod:`terra.rigid_contact`
(rigid ground); everything here is re-exported from :mod:`terra.interface`.

Symbol table
------------
=========  ====================  ================================================  ======
symbol     Python                meaning                                           unit
=========  ====================  ================================================  ======
c          ``position``          wheel centre                                      m
R          ``rotation``          carrier-to-world rotation matrix                  --
z          ``sinkage``           penetration below the local (rutted) surface      m
i          ``slip``              signed longitudinal slip                          --
beta       ``slip_angle``        slip angle                                        rad
F_z        ``normal_force``      force along n                                     N
F_x        ``longitudinal_force`` force along e_x (drawbar pull)                   N
F_y        ``lateral_force``     force along e_y                                   N
M          ``spin_torque``       soil torque about the axle (on the wheel)         N m
=========  ====================  ================================================  ======

References
----------
.. [1] A. van Oosten, H.-J. Unrau, G. Riedel, E. Bakker, "Standard tyre interface", Vehicle System Dynamics 31
       (suppl.), 1999 (the STI calling convention).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terra.contact_frame import contact_geometry, cross_rows, forward_slip, regularised_slip

#: the frames ``evaluate_many`` can hand its forces over in
FRAMES = ("carrier", "world")


@dataclass(frozen=True)
class WheelState:
    """Kinematic state of one wheel, world frame (see module docstring); arrays are copied as floats.

    Examples
    --------
    >>> ws = WheelState(position=[0, 0, 0.12], rotation=np.eye(3), velocity=[0.05, 0, 0],
    ...                 angular_velocity=[0, 0.4, 0])
    >>> ws.position.shape, ws.rotation.shape
    ((3,), (3, 3))
    """

    position: np.ndarray
    rotation: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray

    def __post_init__(self) -> None:
        for name, shape in (("position", (3,)), ("rotation", (3, 3)), ("velocity", (3,)),
                            ("angular_velocity", (3,))):
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != shape or not np.all(np.isfinite(a)):
                raise ValueError(f"wheel_state.{name} must be a finite array of shape {shape}, got {a!r}")
            object.__setattr__(self, name, a)


@dataclass(frozen=True)
class StateLayout:
    """Names of a contact model's own states per wheel, in their order; slices by name.

    Examples
    --------
    >>> layout = StateLayout(("p_dyn", "shear_x", "shear_y"))
    >>> layout.index("shear_x"), layout.size, layout.take(np.arange(6.0).reshape(2, 3), "shear_y").tolist()
    (1, 3, [2.0, 5.0])
    """

    names: tuple

    @property
    def size(self) -> int:
        """Number of states per wheel."""
        return len(self.names)

    def index(self, name: str) -> int:
        """Column of the state ``name``."""
        if name not in self.names:
            raise ValueError(f"state {name!r} is not one of this model's states {self.names}")
        return self.names.index(name)

    def take(self, states, name: str):
        """The column ``name`` of a (k, n_states) state array."""
        return states[:, self.index(name)]


@dataclass(frozen=True)
class ContactOutputs:
    """Extra outputs of one evaluation (floats; arrays with a leading axis k from ``evaluate_many``).

    Attributes
    ----------
    in_contact : bool
    slip, slip_angle : signed slip (-), slip angle beta (rad)
    sinkage : penetration z below the local surface, m (the tyre sinkage z_e of Fig. 4)
    rut_depth : rut depth z_s at the contact point before this wheel, m
    entry_angle : theta_1, rad
    grousers_in_contact : N_g (theta_1 + theta_2) / (2 pi)
    contact_point : shape (3,) or (k, 3), world frame, m
    contact_frame : shape (3, 3) or (k, 3, 3), columns e_x, e_y, n in world coordinates
    normal_force, longitudinal_force, lateral_force : along n, e_x, e_y, N
    rolling_resistance : compaction resistance R (soft soil; 0 on rigid ground), N
    spin_torque : soil torque on the wheel about its axle (terra's Eq. 17 M, as a torque on the wheel), N m;
        0 on rigid ground, where the moment of the traction at the contact point is in the returned torque
    p_dyn : dynamic soil pressure (rheological model) or the pressure at the deepest point, Pa

    Examples
    --------
    >>> import terra
    >>> from terra.interface import SoftSoilContact
    >>> from terra.terrain import FlatSurface, Terrain
    >>> model = SoftSoilContact(terra.wheels.MER, None, damping=0.0, speed_floor=1e-3, exit_angle=0.0)
    >>> ground = Terrain(FlatSurface(0.0), terra.soils.get("dry_sand"))
    >>> P = np.array([[0.0, 0.3, 0.12], [1.0, -0.3, 0.14]])                # the second wheel is in the air
    >>> R, V, W = np.tile(np.eye(3), (2, 1, 1)), np.tile([0.05, 0, 0], (2, 1)), np.tile([0, 0.5, 0], (2, 1))
    >>> out = model.evaluate_many(0.0, P, R, V, W, np.tile(model.initial_state(), (2, 1)), ground)[3]
    >>> out.in_contact.tolist(), np.round(out.sinkage, 12).tolist(), out.contact_frame.shape
    ([True, False], [0.01, 0.0], (2, 3, 3))
    >>> bool(out.normal_force[0] > 0 and out.normal_force[1] == 0 and out.contact_point[0, 2] == 0)
    True
    """

    in_contact: object
    slip: object
    slip_angle: object
    sinkage: object
    rut_depth: object
    entry_angle: object
    grousers_in_contact: object
    contact_point: np.ndarray
    contact_frame: np.ndarray
    normal_force: object
    longitudinal_force: object
    lateral_force: object
    rolling_resistance: object
    spin_torque: object
    p_dyn: object


_ARRAYS = ("in_contact", "contact_point", "contact_frame")


@dataclass(frozen=True)
class ContactParts:
    """What a ground model's ``_forces`` hands back to :meth:`GroundContact.evaluate_many` (arrays (k,) unless
    noted): the contact-frame forces F_x, F_y, F_z and the spin torque M; a force (k, 3) in world axes that acts
    at the contact point besides F_y (rigid ground's traction) or None; the state derivatives (k, n_states); the
    rut depth, entry angle, grousers in contact, rolling resistance and p_dyn outputs.

    Examples
    --------
    >>> zero = np.zeros(2)
    >>> parts = ContactParts(zero, zero, np.array([60.0, 0.0]), zero, None, np.zeros((2, 0)), zero, zero, zero, zero,
    ...                      zero)
    >>> parts.F_z.tolist(), parts.state_dot.shape
    ([60.0, 0.0], (2, 0))
    """

    F_x: np.ndarray
    F_y: np.ndarray
    F_z: np.ndarray
    M: np.ndarray
    at_point: object
    state_dot: np.ndarray
    rut_depth: np.ndarray
    entry_angle: np.ndarray
    grousers_in_contact: np.ndarray
    rolling_resistance: np.ndarray
    p_dyn: np.ndarray


def _shape(a) -> tuple:
    """np.shape without its Python wrapper for arrays (the hot path checks five shapes per call)."""
    return a.shape if type(a) is np.ndarray else np.shape(a)


class GroundContact:
    """Base of the wheel–ground models: the STI-style protocol (subclasses implement ``_forces``).

    Attributes
    ----------
    n_states : int
        Number of the model's own state variables per wheel.
    state_layout : StateLayout
        Their names, in order.
    radius : float
        Wheel radius used for the contact geometry, m.

    Examples
    --------
    Every model answers the same calls (here rigid ground, which has no states):

    >>> from terra.rigid_ground import SURFACES
    >>> from terra.interface import RigidGroundContact
    >>> from terra.terrain import FlatSurface, Terrain
    >>> model = RigidGroundContact(0.13, 0.16, 1e6, 0.0, SURFACES["dry_cobblestone"], 1e-3)
    >>> ws = WheelState([0, 0, 0.13 - 2e-4], np.eye(3), [0.0, 0, 0], [0, 0.0, 0])       # at rest, pressed in
    >>> f, m, sd, out = model.evaluate(0.0, ws, model.initial_state(), Terrain(FlatSurface(0.0), None))
    >>> model.n_states, sd.shape, round(float(f[2]), 9), float(f[0])       # k z, no traction at rest
    (0, (0,), 200.0, 0.0)
    """

    state_layout = StateLayout(())
    radius: float
    speed_floor: float

    def reading_width(self):
        """The width b [m] across which the contact reads a terrain's memory (ruts), or None: at the mid-plane
        (:func:`terra.contact_frame.contact_geometry`). A soft-soil contact reads across its wheel."""
        return None

    @property
    def n_states(self) -> int:
        """Number of states per wheel (``state_layout.size``)."""
        return self.state_layout.size

    def initial_state(self) -> np.ndarray:
        """The model's states at the start (fresh soil, no deflection), shape (n_states,)."""
        return np.zeros(self.n_states)

    def evaluate(self, t, wheel_state: WheelState, state, terrain, *, frame: str = "carrier"):
        """Forces on one wheel: returns (force (3,), torque (3,), state_derivative (n_states,), ContactOutputs).

        ``force`` and ``torque`` act at the wheel centre, in the wheel-carrier frame C (``frame="world"``: in
        world axes).
        """
        ws = wheel_state
        f, m, sd, out = self.evaluate_many(t, ws.position[None], ws.rotation[None], ws.velocity[None],
                                           ws.angular_velocity[None],
                                           np.asarray(state, dtype=float).reshape(1, self.n_states), terrain,
                                           frame=frame)
        single = {k: float(v[0]) for k, v in out.__dict__.items() if k not in _ARRAYS}
        single["in_contact"] = bool(out.in_contact[0])
        return f[0], m[0], sd[0], ContactOutputs(contact_point=out.contact_point[0],
                                                 contact_frame=out.contact_frame[0], **single)

    def evaluate_many(self, t, positions, rotations, velocities, angular_velocities, states, terrain, *,
                      frame: str = "carrier"):
        """Batched :meth:`evaluate` for k wheels: positions (k, 3), rotations (k, 3, 3), velocities (k, 3),
        angular_velocities (k, 3), states (k, n_states). Returns forces (k, 3), torques (k, 3) in each wheel's
        carrier frame (``frame="carrier"``, the STI convention) or in world axes (``frame="world"``), state
        derivatives (k, n_states) and ContactOutputs with arrays of leading axis k.

        The soft-soil models evaluate all k wheels in one fused pass (:mod:`terra.batch_contact`); only the
        shapes are checked here, the parameters were validated at construction."""
        k = _shape(positions)[0] if len(_shape(positions)) == 2 else -1
        for name, value, shape in (("positions", positions, (k, 3)), ("rotations", rotations, (k, 3, 3)),
                                   ("velocities", velocities, (k, 3)), ("angular_velocities", angular_velocities, (k, 3)),
                                   ("states", states, (k, self.n_states))):
            if _shape(value) != shape or k < 1:
                raise ValueError(f"{name} has shape {np.shape(value)}, expected {shape} (k wheels)")
        if frame not in FRAMES:
            raise ValueError(f"frame = {frame!r} is not one of {FRAMES}")
        geo = contact_geometry(positions, rotations, velocities, angular_velocities, self.radius, terrain,
                               self.reading_width())
        # slip angle beta = atan(v_y / v_x), floored at rest (reported)
        beta = np.arctan2(geo.v_y, np.maximum(np.abs(geo.v_x), self.speed_floor))
        parts = self._forces(geo, np.asarray(states, dtype=float), terrain)
        force, torque = self._wrench(geo, parts, frame)
        # reported slip: mirrored for a wheel rolling backwards (centre and rim both backwards, or a locked wheel
        # sliding back); a wheel spinning forwards while its centre slides back reports full slip, +1
        slip = forward_slip(geo.v_x, geo.omega, self.radius, self.speed_floor)
        turning_back = geo.omega <= 0.0
        if turning_back.any():
            backwards = (regularised_slip(geo.v_x, geo.omega, self.radius, self.speed_floor)[1] < 0.5) & turning_back
            slip = np.where(backwards, -slip, slip)
        out = ContactOutputs(in_contact=geo.in_contact, slip=slip, slip_angle=beta,
                             sinkage=np.maximum(geo.z, 0.0), rut_depth=parts.rut_depth,
                             entry_angle=parts.entry_angle, grousers_in_contact=parts.grousers_in_contact,
                             contact_point=geo.point, contact_frame=geo.frame, normal_force=parts.F_z,
                             longitudinal_force=parts.F_x, lateral_force=parts.F_y,
                             rolling_resistance=parts.rolling_resistance, spin_torque=parts.M, p_dyn=parts.p_dyn)
        return force, torque, parts.state_dot, out

    @staticmethod
    def _wrench(geo, parts: ContactParts, frame: str):
        """Force and torque at the wheel centre in the frame asked for."""
        e = geo.frame
        lateral = e[:, :, 1] * parts.F_y[:, None]
        f_world = e[:, :, 0] * parts.F_x[:, None] + lateral + e[:, :, 2] * parts.F_z[:, None]
        # lateral force (and rigid ground's traction) act at the contact point; the soil's spin torque about the axle
        at_point = lateral
        if parts.at_point is not None:
            at_point = at_point + parts.at_point
        tau_world = parts.M[:, None] * geo.rotation[:, :, 1] + cross_rows(geo.point - geo.centre, at_point)
        if frame == "world":
            return f_world, tau_world
        # carrier frame: (R^T f_world, R^T tau_world), as rows f^T R
        carrier = np.concatenate([f_world[:, None], tau_world[:, None]], axis=1) @ geo.rotation
        return carrier[:, 0], carrier[:, 1]

    def record_pass(self, wheel_state: WheelState, terrain, length_behind: float, state=None) -> int:
        """Commit this wheel's rut to ``terrain`` (a DeformableTerrain; other terrains: no-op). Returns the
        number of cells deepened. Call between integration steps; ``length_behind`` should cover the distance
        travelled since the last call (plus a cell), m. ``state`` (the model's states of this wheel) refines the
        shear the rut keeps (default: the steady one of the present velocities)."""
        return 0

    def record_passes(self, positions, rotations, velocities, angular_velocities, terrain, lengths_behind) -> int:
        """:meth:`record_pass` of k wheels (point states (k, 3), (k, 3, 3), (k, 3), (k, 3); ``lengths_behind`` (k,)
        m), wheel by wheel (a soft-soil contact does it in one batch). Returns the number of cells deepened."""
        return sum(self.record_pass(WheelState(*row), terrain, float(length))
                   for *row, length in zip(positions, rotations, velocities, angular_velocities, lengths_behind))

    def _forces(self, geo, states, terrain) -> ContactParts:
        raise NotImplementedError
