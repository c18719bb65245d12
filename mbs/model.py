"""A multibody model as plain data: bodies, a tree of joints, points of interest, linear joint constraints.

The model is the first of the three stages (model -> :mod:`mbs.kane` derivation -> :mod:`mbs.system` numbers).
Everything here is validated at construction, so a bad model fails before any symbolic work.

Symbol table
------------
============  ==================  ===========================================================  ==========
symbol        Python name         meaning                                                      SI unit
============  ==================  ===========================================================  ==========
m_b           ``mass_kg``         mass of body b                                               kg
c_b           ``com``             centre of mass of b in the body frame                        m
I_b           ``inertia``         central inertia tensor of b in the body frame                kg m^2
o_j           ``origin``          joint origin in the parent body frame                        m
a_j           ``axis``            joint axis (unit) in the parent frame (= child frame)        1
q_j           (joint name)        joint coordinate: angle (revolute) or slide (prismatic)      rad or m
c_k, b        ``coefficients``,   linear constraint sum_k c_k q_k = b between joint coords     1, rad
              ``rhs``
g             ``gravity``         gravitational acceleration, world frame                      m/s^2
============  ==================  ===========================================================  ==========

Conventions
-----------
* The world frame N is inertial; ``"world"`` is the reserved parent name of the tree root.
* A child body frame coincides with its joint frame: at q_j = 0 it is parallel to the parent frame with its
  origin at ``origin``; a revolute joint rotates it by q_j about ``axis`` (right hand), a prismatic joint
  slides it by q_j along ``axis``, a fixed joint does neither.
* A ``"free"`` joint (6 DOF, parent ``"world"``) makes its child the floating base (the rover chassis). Its
  coordinates are the world position of the body origin and a unit quaternion; its speeds are body-axis
  (see :mod:`mbs.kinematics`).
* A body with ``mass_kg == 0`` and an all-zero inertia is a massless connector frame (e.g. the slider of a
  planar base); any other body needs a positive mass and a positive-definite inertia.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import numpy as np

WORLD = "world"
JOINT_KINDS = ("revolute", "prismatic", "fixed", "free")

__all__ = ["Body", "Joint", "Point", "LinearConstraint", "Model", "ModelError", "box_inertia", "cylinder_inertia",
           "WORLD", "spin_symmetric_bodies"]


class ModelError(ValueError):
    """A multibody model that cannot be built (raised at construction, before any derivation).

    A subclass of ValueError; the message names the part, the quantity, its value and what is allowed.

    Examples
    --------
    >>> Body("bob", -1.0, (0, 0, 0), box_inertia(1.0, 0.1, 0.1, 0.1))
    Traceback (most recent call last):
    ...
    mbs.model.ModelError: body 'bob': mass_kg must be finite and >= 0, got -1.0
    >>> bob = Body("bob", 1.0, (0, 0, -1.0), box_inertia(1.0, 0.1, 0.1, 0.1))
    >>> try:
    ...     Model("pendulum", (bob,), (Joint("hinge", "revolute", "world", "bob", axis=(0, 1, 0)),))
    ... except ValueError as exc:
    ...     print(type(exc).__name__, "-", exc)
    ModelError - model gravity (m/s^2, world frame) is required, e.g. (0, 0, -3.71) for Mars
    """


def _vector3(name: str, value) -> tuple[float, float, float]:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise ModelError(f"{name} must be 3 finite numbers, got {value!r}")
    return tuple(float(v) for v in arr)


def box_inertia(mass_kg: float, lx: float, ly: float, lz: float) -> tuple[tuple[float, ...], ...]:
    """Central inertia of a solid box with edges lx, ly, lz (m) along the body axes.

    .. math:: I_{xx} = \\tfrac{m}{12}(l_y^2 + l_z^2),\\ \\text{and cyclically}

    Examples
    --------
    >>> box_inertia(12.0, 1.0, 1.0, 1.0)[0]
    (2.0, 0.0, 0.0)
    """
    m = float(mass_kg)
    # solid box: I_xx = m (l_y^2 + l_z^2) / 12, cyclic
    d = (m * (ly**2 + lz**2) / 12.0, m * (lx**2 + lz**2) / 12.0, m * (lx**2 + ly**2) / 12.0)
    return tuple(tuple(d[i] if i == j else 0.0 for j in range(3)) for i in range(3))


def cylinder_inertia(mass_kg: float, radius: float, length: float, axis: int) -> tuple[tuple[float, ...], ...]:
    """Central inertia of a solid cylinder of given radius and length (m) whose axis is body axis ``axis``.

    .. math:: I_{aa} = \\tfrac{1}{2} m r^2,\\quad I_{\\perp} = \\tfrac{m}{12}(3 r^2 + l^2)

    Examples
    --------
    >>> cylinder_inertia(2.0, 1.0, 0.0, axis=1)[1][1]
    1.0
    """
    if axis not in (0, 1, 2):
        raise ModelError(f"cylinder axis must be 0, 1 or 2, got {axis!r}")
    m = float(mass_kg)
    # solid cylinder: I_axis = m r^2 / 2, I_perp = m (3 r^2 + l^2) / 12
    d = [m * (3 * radius**2 + length**2) / 12.0] * 3
    d[axis] = 0.5 * m * radius**2
    return tuple(tuple(d[i] if i == j else 0.0 for j in range(3)) for i in range(3))


@dataclass(frozen=True)
class Body:
    """A rigid body: mass (kg), centre of mass in its frame (m), central inertia in its frame (kg m^2).

    Examples
    --------
    >>> Body("bob", mass_kg=1.0, com=(0, 0, 0), inertia=box_inertia(1.0, 0.1, 0.1, 0.1)).mass_kg
    1.0
    """

    name: str
    mass_kg: float
    com: tuple[float, float, float]
    inertia: tuple[tuple[float, float, float], ...]

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.isidentifier() or self.name == WORLD:
            raise ModelError(f"body name must be a Python identifier other than 'world', got {self.name!r}")
        m = float(self.mass_kg)
        if not np.isfinite(m) or m < 0.0:
            raise ModelError(f"body {self.name!r}: mass_kg must be finite and >= 0, got {self.mass_kg!r}")
        object.__setattr__(self, "mass_kg", m)
        object.__setattr__(self, "com", _vector3(f"body {self.name!r} com", self.com))
        inertia = np.asarray(self.inertia, dtype=float)
        if inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)):
            raise ModelError(f"body {self.name!r}: inertia must be a finite 3x3 matrix, got {self.inertia!r}")
        if not np.allclose(inertia, inertia.T, rtol=0.0, atol=1e-12 * max(1.0, np.abs(inertia).max())):
            raise ModelError(f"body {self.name!r}: inertia must be symmetric, got {inertia.tolist()}")
        eig = np.linalg.eigvalsh(inertia)
        if m == 0.0:
            if np.any(inertia != 0.0):
                raise ModelError(f"body {self.name!r}: a massless body (mass_kg = 0) needs a zero inertia")
        elif eig.min() <= 1e-12 * max(eig.max(), 1e-300):
            raise ModelError(
                f"body {self.name!r}: singular inertia, eigenvalues {eig.tolist()} kg m^2; all must be > 0"
            )
        elif eig.sum() < 2.0 * eig.max() * (1.0 - 1e-9):
            raise ModelError(
                f"body {self.name!r}: inertia eigenvalues {eig.tolist()} violate the triangle inequality "
                "(I1 + I2 >= I3) of a physical body"
            )
        object.__setattr__(self, "inertia", tuple(tuple(float(v) for v in row) for row in inertia))


@dataclass(frozen=True)
class Joint:
    """A joint from ``parent`` (a body name or ``"world"``) to ``child``; see the module conventions.

    ``prescribed=True`` makes a revolute/prismatic coordinate a known function of time (steering), not a DOF.

    Examples
    --------
    >>> Joint("hinge", "revolute", parent="world", child="bob", origin=(0, 0, 0), axis=(0, 1, 0)).axis
    (0.0, 1.0, 0.0)
    """

    name: str
    kind: str
    parent: str
    child: str
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    prescribed: bool = False

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise ModelError(f"joint name must be a Python identifier, got {self.name!r}")
        if self.kind not in JOINT_KINDS:
            raise ModelError(f"joint {self.name!r}: kind must be one of {JOINT_KINDS}, got {self.kind!r}")
        object.__setattr__(self, "origin", _vector3(f"joint {self.name!r} origin", self.origin))
        axis = np.asarray(_vector3(f"joint {self.name!r} axis", self.axis))
        norm = np.linalg.norm(axis)
        if norm < 1e-12:
            raise ModelError(f"joint {self.name!r}: axis must be non-zero, got {self.axis!r}")
        object.__setattr__(self, "axis", tuple(float(v) for v in axis / norm))
        if self.kind == "free" and self.parent != WORLD:
            raise ModelError(f"joint {self.name!r}: a free joint must have parent 'world', got {self.parent!r}")
        if self.prescribed and self.kind not in ("revolute", "prismatic"):
            raise ModelError(f"joint {self.name!r}: only revolute/prismatic joints can be prescribed")

    @property
    def n_coordinates(self) -> int:
        """Number of scalar joint coordinates (1 for revolute/prismatic, 0 fixed, 7 free)."""
        return {"revolute": 1, "prismatic": 1, "fixed": 0, "free": 7}[self.kind]


@dataclass(frozen=True)
class Point:
    """A point of interest (wheel centre, contact point) fixed on ``body`` at ``position`` (m, body frame).

    Examples
    --------
    >>> Point("tip", body="bob", position=(0, 0, -1)).position
    (0.0, 0.0, -1.0)
    """

    name: str
    body: str
    position: tuple[float, float, float]

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise ModelError(f"point name must be a Python identifier, got {self.name!r}")
        object.__setattr__(self, "position", _vector3(f"point {self.name!r} position", self.position))


@dataclass(frozen=True)
class LinearConstraint:
    """A linear holonomic constraint sum_k c_k q_k = b between 1-coordinate joints.

    ``dependent`` names the joint whose coordinate is eliminated (it must carry a non-zero coefficient).
    The MER differential is ``LinearConstraint("differential", (("rocker_left", 1.0), ("rocker_right", 1.0)),
    dependent="rocker_right")``: theta_left = -theta_right relative to the chassis.

    Examples
    --------
    >>> LinearConstraint("tie", (("a", 1.0), ("b", 1.0)), dependent="b").rhs
    0.0
    """

    name: str
    coefficients: tuple[tuple[str, float], ...]
    dependent: str
    rhs: float = 0.0

    def __post_init__(self):
        coeffs = tuple((str(j), float(c)) for j, c in self.coefficients)
        if not coeffs or not all(np.isfinite(c) for _, c in coeffs):
            raise ModelError(f"constraint {self.name!r}: coefficients must be finite, got {self.coefficients!r}")
        if len({j for j, _ in coeffs}) != len(coeffs):
            raise ModelError(f"constraint {self.name!r}: a joint appears twice in {self.coefficients!r}")
        if dict(coeffs).get(self.dependent, 0.0) == 0.0:
            raise ModelError(
                f"constraint {self.name!r}: dependent joint {self.dependent!r} needs a non-zero coefficient"
            )
        object.__setattr__(self, "coefficients", coeffs)
        object.__setattr__(self, "rhs", float(self.rhs))


@dataclass(frozen=True)
class Model:
    """A validated multibody model (tree of joints rooted at ``"world"``).

    Parameters
    ----------
    name : str
        Identifier used in cache keys, generated docstrings and LaTeX.
    bodies, joints, points, constraints : tuple
        The data; every body is the child of exactly one joint.
    gravity : tuple of 3 floats
        Gravitational acceleration in the world frame, m/s^2. Not part of the derivation: it is a run-time
        number, so one derivation serves Mars and Earth (see :meth:`mbs.system.System.with_gravity`).

    Examples
    --------
    >>> bob = Body("bob", 1.0, (0, 0, -1.0), box_inertia(1.0, 0.01, 0.01, 0.01))
    >>> m = Model("pendulum", (bob,), (Joint("hinge", "revolute", "world", "bob", axis=(0, 1, 0)),),
    ...           gravity=(0, 0, -9.81))
    >>> m.dof
    1
    """

    name: str
    bodies: tuple[Body, ...]
    joints: tuple[Joint, ...]
    points: tuple[Point, ...] = ()
    constraints: tuple[LinearConstraint, ...] = ()
    gravity: tuple[float, float, float] = field(default=None)  # required; None is rejected below

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise ModelError(f"model name must be a Python identifier, got {self.name!r}")
        for attr in ("bodies", "joints", "points", "constraints"):
            object.__setattr__(self, attr, tuple(getattr(self, attr)))
        if self.gravity is None:
            raise ModelError("model gravity (m/s^2, world frame) is required, e.g. (0, 0, -3.71) for Mars")
        object.__setattr__(self, "gravity", _vector3("model gravity", self.gravity))
        if not self.bodies:
            raise ModelError("a model needs at least one body")
        _check_unique("body", [b.name for b in self.bodies])
        _check_unique("joint", [j.name for j in self.joints])
        _check_unique("point", [p.name for p in self.points])
        self._check_tree()
        body_names = {b.name for b in self.bodies}
        for p in self.points:
            if p.body not in body_names:
                raise ModelError(f"point {p.name!r}: body {p.body!r} does not exist; bodies: {sorted(body_names)}")
        self._check_constraints()
        if self.dof <= 0:
            raise ModelError(
                f"model {self.name!r} has no degree of freedom left ({self.dof}): the joints give "
                f"{self.dof + len(self.constraints)} and the constraints remove {len(self.constraints)}"
            )

    def _check_tree(self):
        body_names = {b.name for b in self.bodies}
        parent_of: dict[str, str] = {}
        for j in self.joints:
            if j.parent != WORLD and j.parent not in body_names:
                raise ModelError(f"joint {j.name!r}: parent {j.parent!r} does not exist; bodies: {sorted(body_names)}")
            if j.child not in body_names:
                raise ModelError(f"joint {j.name!r}: child {j.child!r} does not exist; bodies: {sorted(body_names)}")
            if j.child in parent_of:
                raise ModelError(f"body {j.child!r} is the child of two joints (a closed loop); use a constraint")
            parent_of[j.child] = j.parent
        for b in self.bodies:
            if b.name not in parent_of:
                raise ModelError(f"body {b.name!r} is not attached: no joint has it as child")
            seen, node = [b.name], parent_of[b.name]
            while node != WORLD:
                if node in seen:
                    raise ModelError(f"the joints form a cycle: {' -> '.join(seen + [node])}")
                seen.append(node)
                node = parent_of[node]
        free = [j for j in self.joints if j.kind == "free"]
        if len(free) > 1:
            raise ModelError("at most one free (floating-base) joint is supported")
        if free and sum(j.parent == WORLD for j in self.joints) > 1:
            raise ModelError(f"with the free joint {free[0].name!r}, no other joint may have parent 'world'")

    def _check_constraints(self):
        joints = {j.name: j for j in self.joints}
        dependents = [c.dependent for c in self.constraints]
        _check_unique("constraint dependent joint", dependents)
        for c in self.constraints:
            for jname, _ in c.coefficients:
                j = joints.get(jname)
                if j is None or j.n_coordinates != 1 or j.prescribed:
                    raise ModelError(
                        f"constraint {c.name!r}: {jname!r} is not a free revolute/prismatic joint of the model"
                    )
                if jname != c.dependent and jname in dependents:
                    raise ModelError(f"constraint {c.name!r}: {jname!r} is eliminated by another constraint")

    @property
    def dof(self) -> int:
        """Degrees of freedom: 6 for a free joint, 1 per non-prescribed revolute/prismatic, minus constraints."""
        n = sum(6 if j.kind == "free" else j.n_coordinates for j in self.joints if not j.prescribed)
        return n - len(self.constraints)

    def body(self, name: str) -> Body:
        """The body called ``name``."""
        for b in self.bodies:
            if b.name == name:
                return b
        raise KeyError(f"no body {name!r} in model {self.name!r}")

    @property
    def total_mass_kg(self) -> float:
        """Sum of the body masses, kg."""
        return float(sum(b.mass_kg for b in self.bodies))

    def kinematic_hash(self) -> str:
        """SHA-256 of everything that enters the symbolic derivation (not the values of masses, inertias, gravity).

        Two models with equal hashes share a derivation; the masses are numbers applied at run time.
        """
        parts = [self.name]
        parts += [f"B{b.name}{b.com!r}{b.mass_kg == 0.0}" for b in self.bodies]
        parts += [f"J{j.name}{j.kind}{j.parent}{j.child}{j.origin!r}{j.axis!r}{j.prescribed}" for j in self.joints]
        parts += [f"P{p.name}{p.body}{p.position!r}" for p in self.points]
        parts += [f"C{c.name}{c.coefficients!r}{c.dependent}{c.rhs!r}" for c in self.constraints]
        parts += [f"H{sorted(spin_symmetric_bodies(self))}"]  # hub frames depend on the inertia symmetry
        return hashlib.sha256("|".join(parts).encode()).hexdigest()


def _check_unique(what: str, names: list[str]) -> None:
    seen = set()
    for n in names:
        if n in seen:
            raise ModelError(f"{what} name {n!r} is used twice")
        seen.add(n)


def spin_symmetric_bodies(model: Model) -> frozenset[str]:
    """Bodies whose own revolute joint angle drops out of the equations (spinning wheels).

    A body qualifies when it is the child of a non-prescribed revolute joint, has no children, its centre of
    mass and all its points lie on the joint axis, and its inertia is invariant under rotation about the axis
    (the axis is a principal axis and the two transverse moments are equal). Such a body is described in its
    *hub frame*, the joint frame before the spin rotation: its mass distribution looks the same at every spin
    angle, so sin/cos of the spin never appear (mbs-performance-notes: fewer operations, same physics). Its
    angular velocity (body axes) is then taken in hub axes: omega = omega_parent + a u_spin.

    Examples
    --------
    >>> wheel = Body("wheel", 2.0, (0, 0, 0), cylinder_inertia(2.0, 0.13, 0.16, axis=1))
    >>> m = Model("w", (wheel,), (Joint("spin", "revolute", "world", "wheel", axis=(0, 1, 0)),), gravity=(0, 0, -9.81))
    >>> sorted(spin_symmetric_bodies(m))
    ['wheel']
    """
    parents = {j.parent for j in model.joints}
    out = set()
    for j in model.joints:
        if j.kind != "revolute" or j.prescribed or j.child in parents:
            continue
        b, a = model.body(j.child), np.asarray(j.axis)
        on_axis = [np.asarray(b.com)] + [np.asarray(p.position) for p in model.points if p.body == b.name]
        if any(np.linalg.norm(np.cross(x, a)) > 1e-12 for x in on_axis):
            continue
        I = np.asarray(b.inertia)
        Ia = I @ a
        P = np.eye(3) - np.outer(a, a)
        transverse = P @ I @ P
        t = np.trace(transverse) / 2.0
        if np.allclose(Ia, (a @ Ia) * a, atol=1e-12 * max(1.0, np.abs(I).max())) and np.allclose(
                transverse, t * P, atol=1e-12 * max(1.0, np.abs(I).max())):
            out.add(b.name)
    return frozenset(out)
