r"""The wheel–ground interface: one protocol for every ground model, in the style of the Standard Tyre Interface.

A multibody code holds one contact model per wheel type and, in every right-hand-side evaluation, calls

.. code-block:: python

    force, torque, state_dot, outputs = model.evaluate(t, wheel_state, state, terrain)

* ``wheel_state`` (:class:`WheelState`): wheel centre position [m], rotation matrix of the wheel carrier
  (columns: carrier x forward, y along the axle to the left, z up, in world coordinates), centre velocity
  [m/s] and angular velocity of the wheel [rad/s], all in the world frame (x, y horizontal, z up);
* ``state``: the model's own states, shape ``(model.n_states,)``, starting from ``model.initial_state()``;
  ``state_dot`` is their time derivative (append both to the multibody state vector);
* ``terrain``: a :mod:`terra.terrain` object giving height, normal, soil and loading state at (x, y);
* ``force``, ``torque``: shape (3,), acting on the wheel at its centre, in the **wheel-carrier frame** C [N, N m],
  i.e. ``R.T @ f_world``. Only the second column of R (the axle) enters the contact geometry, so any frame whose
  y axis is the axle (the carrier, or the spinning wheel body) may be passed; map back with ``R @ force``;
* ``outputs``: :class:`ContactOutputs` (slip, slip angle, sinkage, rut depth, grousers in contact, contact point,
  the contact-frame forces, ...), like STI's extra outputs.

:meth:`GroundContact.evaluate_many` does the same for k wheels at once (arrays with a leading axis k), which is
what a six-wheel rover should call. Between integration steps (never inside a right-hand side),
:meth:`GroundContact.record_pass` commits a wheel's rut to a :class:`terra.terrain.DeformableTerrain`.

Contact frame (road-tangential plane)
-------------------------------------
With the terrain normal n at the contact point and the axle direction y_w (carrier y):
e_x = (y_w x n)/|y_w x n| (heading projected on the road plane), e_y = n x e_x, e_z = n. The lowest rim point
towards the ground is q = c - r d, d = (n - (n.y_w) y_w)/|..|; the normal is sampled below the centre, then at q (one
fixed-point step).
Penetration (sinkage below the local surface) z = (h(q) - q_z) n_z; contact point P = q + z n. Velocities:
v_x = v.e_x, v_y = v.e_y, sinkage velocity z' = -v.n; spin omega = w.y_w. Slip (signed, errata convention)
i = (r omega - v_x)/max(|r omega|, |v_x|, v_floor) clipped to [-1, 1], the slip of forward rolling; a wheel rolling
backwards is the mirror image with slip -i. The soft-soil laws (not odd in i: compaction resistance opposes the
travel) are blended between the two, F = w F(i) + (1 - w) F_mirror(-i), with the forward weight
w = (1 + (v_x + r omega)/max(|v_x| + |r omega|, v_floor))/2, which is continuous everywhere, including where the
rim and the centre move in opposite directions and at rest (see :func:`regularised_slip`). At rest the compaction
resistances cancel and the odd part of the law, with i ~ slip velocity / v_floor, acts as a regularised static
friction (a wheel held only by friction creeps at speeds of order v_floor). The reported slip is i, mirrored (-i)
for a wheel rolling backwards (w < 1/2 and omega <= 0, as :func:`terra.slip.longitudinal_slip`); a wheel spinning
forwards while its centre slides back reports +1;
slip angle beta = atan2(v_y, max(|v_x|, v_floor)).

Implementations: :class:`SoftSoilContact` (steady-state terra with Wong's reloading in ruts),
:class:`RheologicalContact` (terra with the rheological soil, state p_dyn), :class:`RigidGroundContact`
(penalty normal force and the mu–slip curve of :mod:`terra.rigid_ground`).

Symbol table
------------
=========  ====================  ================================================  ======
symbol     Python                meaning                                           unit
=========  ====================  ================================================  ======
c          ``position``          wheel centre                                      m
R          ``rotation``          carrier-to-world rotation matrix                  --
z          ``sinkage``           penetration below the local (rutted) surface      m
z_s        ``rut_depth``         rut depth at the contact point                    m
theta_1    ``theta_1``           entry angle, arccos(1 - z/r)                      rad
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
.. [2] ASTRA 2006 paper, section "Wheel-soil interface to MBS environment" and Fig. 7 (tyre frame on the road).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terra._checks import check_scalar
from terra.batch_contact import SoilConstants, soft_soil_forces
from terra.contact import bekker_law
from terra.contact_frame import _cross, contact_geometry, regularised_slip
from terra.lateral import LateralSoil
from terra.multipass import reloading_pressure
from terra.rheology import RheologicalSoil, fresh_state, quasi_static_pressure


@dataclass(frozen=True)
class WheelState:
    """Kinematic state of one wheel, world frame (see module docstring); arrays are copied as floats.

    Examples
    --------
    >>> import numpy as np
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
    >>> import numpy as np, terra
    >>> from terra.terrain import FlatSurface, Terrain
    >>> model = SoftSoilContact(terra.wheels.MER, None, damping=0.0, speed_floor=1e-3, exit_angle=0.0)
    >>> ground = Terrain(FlatSurface(0.0), terra.soils.get("dry_sand"))
    >>> P = np.array([[0.0, 0.3, 0.12], [1.0, -0.3, 0.14]])                # the second wheel is in the air
    >>> R, V, W = np.tile(np.eye(3), (2, 1, 1)), np.tile([0.05, 0, 0], (2, 1)), np.tile([0, 0.5, 0], (2, 1))
    >>> out = model.evaluate_many(0.0, P, R, V, W, np.zeros((2, 0)), ground)[3]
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


class GroundContact:
    """Base of the wheel–ground models: the STI-style protocol (subclasses implement ``_forces``).

    Attributes
    ----------
    n_states : int
        Number of the model's own state variables.
    radius : float
        Wheel radius used for the contact geometry, m.

    Examples
    --------
    Every model answers the same calls (here rigid ground, which has no states):

    >>> import numpy as np
    >>> from terra.rigid_ground import SURFACES
    >>> from terra.terrain import FlatSurface, Terrain
    >>> model = RigidGroundContact(0.13, 0.16, 1e6, 0.0, SURFACES["dry_cobblestone"], 1e-3)
    >>> ws = WheelState([0, 0, 0.13 - 2e-4], np.eye(3), [0.0, 0, 0], [0, 0.0, 0])       # at rest, pressed in
    >>> f, m, sd, out = model.evaluate(0.0, ws, model.initial_state(), Terrain(FlatSurface(0.0), None))
    >>> model.n_states, sd.shape, round(float(f[2]), 9), float(f[0])       # k z, no traction at rest
    (0, (0,), 200.0, 0.0)
    """

    n_states = 0
    radius: float
    speed_floor: float

    def initial_state(self) -> np.ndarray:
        """The model's states at the start (fresh soil), shape (n_states,)."""
        return np.zeros(self.n_states)

    def evaluate(self, t, wheel_state: WheelState, state, terrain):
        """Forces on one wheel: returns (force (3,), torque (3,), state_derivative (n_states,), ContactOutputs).

        ``force`` and ``torque`` act at the wheel centre, in the wheel-carrier frame C.
        """
        ws = wheel_state
        f, m, sd, out = self.evaluate_many(t, ws.position[None], ws.rotation[None], ws.velocity[None],
                                           ws.angular_velocity[None],
                                           np.asarray(state, dtype=float).reshape(1, self.n_states), terrain)
        single = {k: float(v[0]) for k, v in out.__dict__.items() if k not in _ARRAYS}
        single["in_contact"] = bool(out.in_contact[0])
        return f[0], m[0], sd[0], ContactOutputs(contact_point=out.contact_point[0],
                                                 contact_frame=out.contact_frame[0], **single)

    def evaluate_many(self, t, positions, rotations, velocities, angular_velocities, states, terrain):
        """Batched :meth:`evaluate` for k wheels: positions (k, 3), rotations (k, 3, 3), velocities (k, 3),
        angular_velocities (k, 3), states (k, n_states). Returns forces (k, 3), torques (k, 3) in each
        wheel's carrier frame, state derivatives (k, n_states) and ContactOutputs with arrays of leading axis k.

        The soft-soil models evaluate all k wheels in one fused pass (:mod:`terra.batch_contact`); only the
        shapes are checked here, the parameters were validated at construction."""
        k = np.shape(positions)[0] if np.ndim(positions) == 2 else -1
        for name, value, shape in (("positions", positions, (k, 3)), ("rotations", rotations, (k, 3, 3)),
                                   ("velocities", velocities, (k, 3)), ("angular_velocities", angular_velocities, (k, 3)),
                                   ("states", states, (k, self.n_states))):
            if np.shape(value) != shape or k < 1:
                raise ValueError(f"{name} has shape {np.shape(value)}, expected {shape} (k wheels)")
        geo = contact_geometry(positions, rotations, velocities, angular_velocities, self.radius, terrain)
        slip, weight = regularised_slip(geo["v_x"], geo["omega"], self.radius, self.speed_floor)
        # slip angle beta = atan(v_y / v_x), floored at rest
        beta = np.arctan2(geo["v_y"], np.maximum(np.abs(geo["v_x"]), self.speed_floor))
        beta = np.minimum(np.maximum(beta, -1.5), 1.5)
        parts, sd, extra = self._forces(geo, slip, weight, beta, np.asarray(states, dtype=float), terrain)
        F_x, F_y, F_z, M = parts
        frame, rotation = geo["frame"], geo["rotation"]
        f_world = np.add.reduce(frame * np.concatenate([F_x[:, None], F_y[:, None], F_z[:, None]], axis=1)[:, None, :],
                                axis=2)
        # lateral force acts at the contact point; the soil's spin torque about the axle
        arm = geo["point"] - geo["centre"]
        at_point = F_y[:, None] * frame[:, :, 1]
        rigid = extra.pop("rigid_force")
        if rigid is not None:
            at_point = at_point + rigid
        tau_world = M[:, None] * rotation[:, :, 1] + _cross(arm, at_point)
        # carrier frame: (R^T f_world, R^T tau_world), as rows f^T R
        carrier = np.concatenate([f_world[:, None], tau_world[:, None]], axis=1) @ rotation
        force, torque = carrier[:, 0], carrier[:, 1]
        # reported slip: mirrored for a wheel rolling backwards (centre and rim both backwards, or a locked wheel
        # sliding back); a wheel spinning forwards while its centre slides back reports full slip, +1
        backwards = (weight < 0.5) & (geo["omega"] <= 0.0)
        out = ContactOutputs(in_contact=geo["z"] > 0, slip=np.where(backwards, -slip, slip),
                             slip_angle=beta, sinkage=np.maximum(geo["z"], 0.0),
                             contact_point=geo["point"], contact_frame=frame, normal_force=F_z,
                             longitudinal_force=F_x, lateral_force=F_y, spin_torque=M, **extra)
        return force, torque, sd, out

    def record_pass(self, wheel_state: WheelState, terrain, length_behind: float) -> int:
        """Commit this wheel's rut to ``terrain`` (a DeformableTerrain; other terrains: no-op). Returns the
        number of cells deepened. Call between integration steps; ``length_behind`` should cover the distance
        travelled since the last call (plus a cell), m."""
        if not hasattr(terrain, "record_pass"):
            return 0
        ws = wheel_state
        geo = contact_geometry(ws.position[None], ws.rotation[None], ws.velocity[None],
                               ws.angular_velocity[None], self.radius, terrain)
        if float(geo["z"][0]) <= 0.0:
            return 0
        e_x = geo["frame"][0, :, 0]
        point = geo["point"][0] - geo["z"][0] * geo["frame"][0, :, 2]       # lowest rim point
        return terrain.record_pass(point, geo["frame"][0, :, 2], float(np.arctan2(e_x[1], e_x[0])), self._width(),
                                   length_behind, self._virgin(terrain.soil(point[0], point[1])))

    def _width(self) -> float:
        raise NotImplementedError

    def _virgin(self, soil):
        raise NotImplementedError

    def _forces(self, geo, slip, weight, beta, states, terrain):
        raise NotImplementedError


class _SoftSoilBase(GroundContact):
    """Shared soft-soil evaluation: terra's Eqs. 14–17 with a pressure law per wheel, plus the side force, for all
    wheels in one call of :func:`terra.batch_contact.soft_soil_forces`."""

    def __init__(self, wheel, lateral: LateralSoil | None, speed_floor: float, exit_angle: float):
        self.wheel = wheel
        self.radius = wheel.radius
        self.lateral = lateral
        self.speed_floor = check_scalar("speed_floor", speed_floor, 0.0, lo_open=True, unit="m/s")
        self.exit_angle = check_scalar("exit_angle", exit_angle, 0.0, np.pi / 2, hi_open=True, unit="rad")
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
        soils = [terrain.soil(x, y) for x, y in pts[:, :2].tolist()]
        first = soils[0]
        if all(s is first for s in soils):
            return self._soil_constants(first)
        return SoilConstants.stack([self._soil_constants(s) for s in soils])

    def _evaluate_soil(self, geo, slip, weight, beta, terrain, make_law, state=None):
        """Eqs. 14-17 (and the side force) for all wheels, blended between forward rolling (slip i, weight w) and
        its mirror image (slip -i, weight 1 - w; see :func:`regularised_slip`); make_law(sc, z, z_s, z_u, p_u, k_u)
        -> p(z'); ``state`` the terrain's loading state at the contact points if already known."""
        z = np.minimum(np.maximum(geo["z"], 0.0), self.radius)
        # entry angle from the sinkage: z = r (1 - cos theta_1)
        theta_1 = np.arccos(1.0 - z / self.radius)
        pts = geo["point"]
        if state is None:
            state = terrain.loading_state(pts[:, 0], pts[:, 1])
        sc = self._soils(terrain, pts)
        law = make_law(sc, z, *state)

        def branch(i, sign):
            F_z, DP, M, R, F_y, p_bottom = soft_soil_forces(self.wheel, sc, theta_1, i, beta, self.exit_angle, law,
                                                            self.lateral, z)
            # mirrored branch: drawbar pull and spin torque change sign with the rolling direction
            return [F_z, sign * DP, -sign * M, R, F_y, p_bottom]

        forward, backward = bool((weight > 0.0).any()), bool((weight < 1.0).any())
        if forward and not backward:
            parts = branch(slip, 1.0)
        elif backward and not forward:
            parts = branch(-slip, -1.0)
        else:
            w = weight
            # F = w F(i) + (1 - w) F_mirror(-i): continuous through rest and through opposite rim/centre motion
            parts = [w * a + (1.0 - w) * b for a, b in zip(branch(slip, 1.0), branch(-slip, -1.0))]
        F_z, F_x, M, R, F_y, p_bottom = parts
        if self.wheel.grouser_count:
            grousers = self.wheel.grouser_count * (theta_1 + self.exit_angle * (z > 0)) / (2 * np.pi)
        else:
            grousers = np.zeros_like(theta_1)
        return {"theta_1": theta_1, "z_s": state[0], "F_z": F_z, "F_x": F_x, "M": M,
                "R": R, "F_y": F_y, "grousers": grousers, "p_bottom": p_bottom}

    def _outputs(self, res, n_wheels):
        return {"rut_depth": res["z_s"], "entry_angle": res["theta_1"], "grousers_in_contact": res["grousers"],
                "rolling_resistance": res["R"], "rigid_force": None}


def _virgin_only(z_s, z_u) -> bool:
    """True where no wheel stands on a rut: Wong's reloading line reduces to the virgin curve."""
    return not (z_u.any() or z_s.any())


class SoftSoilContact(_SoftSoilBase):
    """Steady-state terra (Bekker, Wong–Reece, Janosi–Hanamoto) evaluated at the current sinkage and slip.

    In a rut the pressure–sinkage law is Wong's reloading line of the terrain cell (:mod:`terra.multipass`).
    No states. A linear damper along n, ``damping`` [N s/m], represents the energy the soil dissipates on a
    vertical bounce (Bekker's law alone is a nonlinear elastic spring in this use).

    Parameters
    ----------
    wheel : terra.Wheel
    lateral : terra.lateral.LateralSoil or None
        Side-force parameters; None gives no side force.
    damping : float
        Normal damping coefficient, N s/m, >= 0.
    speed_floor : float
        v_floor of the slip regularisation, m/s, > 0 (e.g. 1e-3).
    exit_angle : float
        theta_2, rad, in [0, pi/2).

    Examples
    --------
    >>> import numpy as np, terra
    >>> from terra.terrain import Terrain, FlatSurface
    >>> model = SoftSoilContact(terra.wheels.MER, None, damping=0.0, speed_floor=1e-3, exit_angle=0.0)
    >>> ground = Terrain(FlatSurface(0.0), terra.soils.get("dry_sand"))
    >>> ws = WheelState([0, 0, 0.13 - 0.01], np.eye(3), [0.05, 0, 0], [0, 0.05 / 0.13 / 0.8, 0])
    >>> force, torque, sd, out = model.evaluate(0.0, ws, model.initial_state(), ground)
    >>> round(out.slip, 6), round(out.sinkage, 6), bool(force[2] > 0 and torque[1] < 0)
    (0.2, 0.01, True)
    """

    def __init__(self, wheel, lateral: LateralSoil | None, damping: float, speed_floor: float, exit_angle: float):
        super().__init__(wheel, lateral, speed_floor, exit_angle)
        self.damping = check_scalar("normal damping", damping, 0.0, unit="N s/m")

    def _virgin(self, soil):
        return bekker_law(self.wheel, soil)

    @staticmethod
    def _make_law(sc, z, z_s, z_u, p_u, k_u):
        bekker, n = sc.bekker, sc.n

        def virgin(zp):
            # Bekker pressure-sinkage, Eq. (1): p = (k_c/b + k_phi) z^n
            return bekker * np.maximum(zp, 0.0) ** n

        if _virgin_only(z_s, z_u):
            return virgin
        z_s, z_u, p_u, k_u = (a[:, None] for a in (z_s, z_u, p_u, k_u))
        # Wong's reloading in the rut: local depth below the original surface is z_s + z'
        return lambda zp: reloading_pressure(z_s + zp, z_u, p_u, k_u, virgin)

    def _forces(self, geo, slip, weight, beta, states, terrain):
        res = self._evaluate_soil(geo, slip, weight, beta, terrain, self._make_law)
        contact = geo["z"] > 0
        # soil pushes, never pulls: damping only while in contact, total normal force >= 0
        F_n = np.where(contact, np.maximum(res["F_z"] - self.damping * geo["v_n"], 0.0), 0.0)
        extra = self._outputs(res, len(F_n))
        extra["p_dyn"] = np.where(contact, res["p_bottom"], 0.0)
        return (res["F_x"], res["F_y"], F_n, res["M"]), np.zeros((len(F_n), 0)), extra


class RheologicalContact(_SoftSoilBase):
    """terra with the rheological soil (Eqs. 18–24): one state p_dyn per wheel, a lumped element at the
    wheel's lowest point.

    The element sees the depth below the original surface, z_s + z, and the sinkage velocity z' = -v.n; its
    plastic memory is the larger of its own p_dyn and the memory of the soil under the wheel (mu_p for virgin
    soil, the cell's p_u in a rut). Rolling renews the soil under the wheel: the state relaxes at the rate
    |v_x| / l, l = max(r sin theta_1, 0.05 r) the contact length, towards the memory p_in of the arriving soil,
    which the front of the rim has loaded quasi-statically to the present depth: p_in = max(cell memory,
    p_qs(z_s + z)). A rolling wheel thus forgets its loading transient within about one contact length, while a
    wheel at rest keeps it (creep, unloading).
    The contact pressure p at the lowest point
    (switching rule of :mod:`terra.rheology`) scales the rim distribution of the quasi-static curve (Wong's
    reloading line in a rut): sigma(z') = p * p_shape(z') / p_shape(z). In the quasi-static limit
    (eta -> 0) this is terra with pressure law p_qs, so :func:`terra.tpm` with that law is its steady state.

    Parameters
    ----------
    wheel : terra.Wheel
    rheology : terra.rheology.RheologicalSoil
    lateral : terra.lateral.LateralSoil or None
    speed_floor : float
        m/s, > 0.
    exit_angle : float
        rad, in [0, pi/2).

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
    >>> model.initial_state().tolist() == [fresh_state(soil)], bool(sd[0] > 0), bool(f[2] > 0)
    (True, True, True)
    >>> out.p_dyn == fresh_state(soil)                  # the output is the state itself
    True
    """

    n_states = 1

    def __init__(self, wheel, rheology: RheologicalSoil, lateral: LateralSoil | None, speed_floor: float,
                 exit_angle: float):
        super().__init__(wheel, lateral, speed_floor, exit_angle)
        if not isinstance(rheology, RheologicalSoil):
            raise ValueError(f"rheology must be a terra.rheology.RheologicalSoil, got {type(rheology).__name__}")
        self.rheology = rheology

    def initial_state(self) -> np.ndarray:
        return np.array([fresh_state(self.rheology)])

    def _virgin(self, soil):
        rh = self.rheology
        return lambda z: quasi_static_pressure(z, rh)

    def _element(self, geo, states, loading):
        rh = self.rheology
        z_s, z_u, p_u, k_u = loading
        p_dyn = states[:, 0]
        z_el, z_dot = z_s + geo["z"], -geo["v_n"]
        # plastic memory of the soil arriving under the wheel: the front of the rim has loaded it quasi-statically to
        # the present depth, on top of what it remembers (virgin: mu_p; a rut cell: its p_u)
        p_cell = np.where(z_u > 0, np.maximum(p_u, rh.mu_p), rh.mu_p)
        z_qs = np.maximum(z_el, 0.0)
        # steady state of Eq. (21), p_qs (terra.rheology.quasi_static_pressure), at the present depth
        p_qs = np.where(z_qs > 0.0, np.maximum(rh.c_f * (rh.mu_v * z_qs + rh.mu_p) / (rh.c_f + rh.mu_v), 0.0), 0.0)
        p_in = np.maximum(p_cell, p_qs)
        p_eff = np.maximum(p_dyn, p_cell)
        contact = (geo["z"] > 0) | ((geo["z"] >= 0) & (z_dot > 0))
        # Eq. (19) solved for z_pl; Eq. (18) with the plastic element locked: p_tr = c_f (z_el - z_pl) + eta z_el'
        z_pl = (p_eff - rh.mu_p) / rh.mu_v
        p_tr = rh.c_f * (z_el - z_pl) + rh.eta * z_dot
        # switching rule (terra.rheology.contact_pressure): p_dyn while yielding, p_tr (>= 0) while locked
        p = np.where(contact & (z_el > 0.0), np.maximum(np.minimum(p_tr, p_eff), 0.0), 0.0)
        # Eq. (20) with Eqs. (18)-(19) (terra.rheology.state_derivative): mu_v/eta max(0, p_tr - p_dyn) ...
        p_dot = rh.mu_v / rh.eta * np.maximum(p_tr - p_eff, 0.0)
        # ... plus renewal: rolling replaces the soil under the wheel at the rate |v_x| / l, l the contact length
        theta_1 = np.arccos(1.0 - np.minimum(np.maximum(geo["z"], 0.0), self.radius) / self.radius)
        length = np.maximum(self.radius * np.sin(theta_1), 0.05 * self.radius)
        p_dot = np.where(contact, p_dot + np.abs(geo["v_x"]) / length * (p_in - p_dyn), 0.0)
        return p, p_dot

    def _forces(self, geo, slip, weight, beta, states, terrain):
        pts = geo["point"]
        loading = terrain.loading_state(pts[:, 0], pts[:, 1])
        p, p_dot = self._element(geo, states, loading)
        floor = 1e-9 * max(self.rheology.mu_v * self.radius, 1.0)
        rh = self.rheology
        c_f, mu_v, mu_p, c_sum = rh.c_f, rh.mu_v, rh.mu_p, rh.c_f + rh.mu_v

        def virgin(z):
            # steady state of Eq. (21), the quasi-static curve p_qs (terra.rheology.quasi_static_pressure)
            return np.where(z > 0.0, np.maximum(c_f * (mu_v * z + mu_p) / c_sum, 0.0), 0.0)

        def make_law(sc, z, z_s, z_u, p_u, k_u):
            plain = _virgin_only(z_s, z_u)
            z, z_s, z_u, p_u, k_u, p_c = (a[:, None] for a in (z, z_s, z_u, p_u, k_u, p))
            shape = virgin if plain else (lambda zp: reloading_pressure(z_s + zp, z_u, p_u, k_u, virgin))
            shape_ref = shape(z)
            ok = shape_ref > floor
            scale = np.where(ok, p_c / np.where(ok, shape_ref, 1.0), 0.0)
            if ok.all():
                return lambda zp: scale * shape(zp)
            # sigma(z') = p * p_shape(z') / p_shape(z); linear shape where the quasi-static curve is still zero
            return lambda zp: np.where(ok, scale * shape(zp), p_c * zp / np.maximum(z, 1e-12))

        res = self._evaluate_soil(geo, slip, weight, beta, terrain, make_law, loading)
        F_n = np.where(geo["z"] > 0, np.maximum(res["F_z"], 0.0), 0.0)
        extra = self._outputs(res, len(F_n))
        extra["p_dyn"] = states[:, 0].copy()
        return (res["F_x"], res["F_y"], F_n, res["M"]), p_dot[:, None], extra


# rigid ground lives in its own module (one model per module); re-exported here, the protocol's home
from terra.rigid_contact import RigidGroundContact  # noqa: E402  (needs GroundContact above)
