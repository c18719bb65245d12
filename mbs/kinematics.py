"""Symbolic tree kinematics: positions, velocities and their Jacobians, expressed in the root frame R.

The root frame R is the world N for a fixed-base model, or the floating base B0 (chassis) when the model has a
free joint. Because every velocity below is expressed in R, no expression depends on the base attitude: the
attitude enters only the run-time numbers (gravity and external forces are rotated into R numerically). This
is what keeps the derivation small and the generated code short (mbs-performance-notes: body-axis speeds halve
the derivation).

Symbol table
------------
==============  ===================  =========================================================  ========
symbol          Python name          meaning                                                    SI unit
==============  ===================  =========================================================  ========
q_k             ``q``                independent joint coordinate k                             rad or m
u_k             ``u``                generalized speed k (= dq_k/dt for a joint)                rad/s, m/s
v_0, omega_0    ``v_x..``, ``w_x..`` floating-base origin velocity and angular velocity in R   m/s, rad/s
q_p, u_p        ``qp``, ``up``       prescribed joint coordinate and its rate                   rad, rad/s
C_b             ``C``                rotation matrix body b -> R                                1
p_b             ``p``                position of the origin of b in R                           m
r_b             ``r``                position of the centre of mass of b in R                   m
v_b             ``v``                inertial velocity of the centre of mass, R components      m/s
omega_b         ``w``                inertial angular velocity of b, body-b components          rad/s
J_v, J_omega    ``Jv``, ``Jw``       Jacobians dv/du_ext, domega/du_ext (u_ext = [u, u_p])      m, 1
==============  ===================  =========================================================  ========

.. math::

    C_c = C_p\\,C_{pc}(q_j),\\qquad p_c = p_p + C_p\\,(o_j + a_j q_j^{\\text{prism}}),\\qquad
    \\omega_c = C_{pc}^T\\,\\omega_p + a_j\\,\\dot q_j^{\\text{rev}}

.. math::

    v = v_0 + \\omega_0 \\times r + \\sum_k \\frac{\\partial r}{\\partial q_k}\\dot q_k

References
----------
Kane, T. R. and Levinson, D. A., *Dynamics: Theory and Applications*, McGraw-Hill, 1985, ch. 2 (angular
velocity addition theorem, Eq. 2.4.1) and ch. 3 (velocity of a point moving on a rigid body, Eq. 3.6.1).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .model import WORLD, Model, spin_symmetric_bodies

__all__ = ["TreeKinematics", "tree_kinematics", "rotation_about", "spin_symmetric_bodies"]


def rotation_about(axis: tuple[float, float, float], angle: sp.Expr) -> sp.Matrix:
    """Rotation matrix child -> parent for a right-hand rotation ``angle`` about the unit ``axis``.

    .. math:: C = I\\cos\\theta + \\sin\\theta\\,[a]_\\times + (1 - \\cos\\theta)\\,a a^T  \\quad\\text{(Rodrigues)}

    Examples
    --------
    >>> import sympy as sp
    >>> rotation_about((0.0, 0.0, 1.0), sp.Symbol("t"))[0, 1]
    -sin(t)
    """
    a = [_number(x) for x in axis]
    c, s = sp.cos(angle), sp.sin(angle)
    skew = sp.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    outer = sp.Matrix(3, 1, a) * sp.Matrix(1, 3, a)
    # Rodrigues' rotation formula: C = I cos(theta) + sin(theta) [a]x + (1 - cos(theta)) a a^T
    return sp.eye(3) * c + skew * s + outer * (1 - c)


def _number(value: float) -> sp.Expr:
    """Integers stay exact (clean printed equations); other numbers become sympy Floats."""
    v = float(value)
    return sp.Integer(int(v)) if v.is_integer() else sp.Float(v)


def _vec(values) -> sp.Matrix:
    return sp.Matrix([_number(v) for v in values])


@dataclass(frozen=True)
class TreeKinematics:
    """Symbolic kinematics of every body and point, all in the root frame R (see the module table).

    ``u_ext`` is ``u + up``: the generalized speeds followed by the prescribed joint rates; Jacobians have one
    column per entry of ``u_ext``. ``a_bias``/``alpha_bias`` are the accelerations at zero ``du/dt`` and zero
    prescribed acceleration (the velocity-product terms).

    Examples
    --------
    A cart sliding along x carrying a rod hinged about y (centre of mass 0.3 m below the hinge):

    >>> import sympy as sp
    >>> from mbs.examples import pendulum_on_cart
    >>> kin = tree_kinematics(pendulum_on_cart())
    >>> kin.body_names, kin.u_ext, kin.floating
    (('cart', 'rod'), (u_slide, u_swing), False)
    >>> kin.Jv[1][:, 0].T, kin.Jw[1]  # the slide carries the rod along x; the hinge turns it about y
    (Matrix([[1, 0, 0]]), Matrix([
    [0, 0],
    [0, 1],
    [0, 0]]))

    At zero du/dt the rod's centre of mass has the centripetal acceleration -u^2 (r_rod - r_hinge); the hinge
    is the cart's centre of mass:

    >>> u = kin.u[1]
    >>> sp.simplify(kin.a_bias[1] + u**2 * (kin.r[1] - kin.r[0])) == sp.zeros(3, 1)
    True
    """

    floating: bool
    q: tuple[sp.Symbol, ...]  # independent joint coordinates (not the base pose)
    qp: tuple[sp.Symbol, ...]  # prescribed joint coordinates
    u: tuple[sp.Symbol, ...]  # generalized speeds (base speeds first when floating)
    up: tuple[sp.Symbol, ...]  # prescribed joint rates
    body_names: tuple[str, ...]
    C: tuple[sp.Matrix, ...]  # per body, body -> R
    r: tuple[sp.Matrix, ...]  # per body, centre of mass in R
    Jv: tuple[sp.Matrix, ...]  # per body, 3 x n_ext
    Jw: tuple[sp.Matrix, ...]  # per body, 3 x n_ext (body components)
    a_bias: tuple[sp.Matrix, ...]
    alpha_bias: tuple[sp.Matrix, ...]
    point_names: tuple[str, ...]
    point_body: tuple[int, ...]  # index into body_names
    point_r: tuple[sp.Matrix, ...]
    point_Jv: tuple[sp.Matrix, ...]
    joint_q: dict  # joint name -> sympy expression of its coordinate in q, qp (dependent joints included)

    @property
    def u_ext(self) -> tuple[sp.Symbol, ...]:
        return self.u + self.up


def _topological(model: Model):
    children: dict[str, list] = {}
    for j in model.joints:
        children.setdefault(j.parent, []).append(j)
    order, stack = [], list(reversed(children.get(WORLD, [])))
    while stack:
        j = stack.pop()
        order.append(j)
        stack.extend(reversed(children.get(j.child, [])))
    return order


def _coordinates(model: Model):
    """Symbols of coordinates and speeds, and each 1-coordinate joint's q and dq/dt as expressions."""
    dependent = {c.dependent: c for c in model.constraints}
    q, qp, u, up, joint_q, joint_qd = [], [], [], [], {}, {}
    floating = any(j.kind == "free" for j in model.joints)
    if floating:
        u += list(sp.symbols("v_x v_y v_z w_x w_y w_z", real=True))
    for j in model.joints:  # coordinates in the order the joints are declared
        if j.n_coordinates != 1 or j.name in dependent:
            continue
        qs, us = sp.Symbol(f"q_{j.name}", real=True), sp.Symbol(f"u_{j.name}", real=True)
        (qp if j.prescribed else q).append(qs)
        (up if j.prescribed else u).append(us)
        joint_q[j.name], joint_qd[j.name] = qs, us
    for name, c in dependent.items():
        coeffs = dict(c.coefficients)
        others = [(k, v) for k, v in c.coefficients if k != name]
        # linear constraint sum_k c_k q_k = b solved for the dependent coordinate
        joint_q[name] = (_number(c.rhs) - sum(_number(v) * joint_q[k] for k, v in others)) / _number(coeffs[name])
        joint_qd[name] = -sum(_number(v) * joint_qd[k] for k, v in others) / _number(coeffs[name])
    return floating, q, qp, u, up, joint_q, joint_qd


def _frames(order, hubs, joint_q, joint_qd, w0):
    """Rotation to R, origin in R and angular velocity (own axes) of every body frame, root to leaves; and the
    angular velocity of each body's axes (differs from the body's for the hub frame of a spinning wheel)."""
    frame = {WORLD: (sp.eye(3), sp.zeros(3, 1), w0)}  # name -> (C, p, omega in own axes)
    axes_w = {}
    for j in order:
        C_p, p_p, w_p = frame[j.parent]
        if j.kind == "free":
            frame[j.child] = (sp.eye(3), sp.zeros(3, 1), w0)
            axes_w[j.child] = w0
            continue
        a, o = _vec(j.axis), _vec(j.origin)
        qj = joint_q.get(j.name, 0)
        rotates = j.kind == "revolute" and j.child not in hubs
        C_rel = rotation_about(j.axis, qj) if rotates else sp.eye(3)
        offset = o + a * qj if j.kind == "prismatic" else o
        # angular velocity addition theorem (Kane & Levinson 1985, Eq. 2.4.1), child axes
        w_c = C_rel.T * w_p + (a * joint_qd[j.name] if j.kind == "revolute" else sp.zeros(3, 1))  # hub: C_rel = I
        frame[j.child] = (C_p * C_rel, p_p + C_p * offset, w_c)
        # angular velocity of the axes themselves: the hub frame of a spinning wheel turns with the parent
        axes_w[j.child] = w_p if j.child in hubs else w_c
    return frame, axes_w


def tree_kinematics(model: Model) -> TreeKinematics:
    """Derive :class:`TreeKinematics` for ``model`` (recursive, root to leaves; no simplification).

    Examples
    --------
    >>> from mbs.model import Body, Joint, Model, box_inertia
    >>> bob = Body("bob", 1.0, (0, 0, -1.0), box_inertia(1.0, 0.01, 0.01, 0.01))
    >>> m = Model("pendulum", (bob,), (Joint("hinge", "revolute", "world", "bob", axis=(0, 1, 0)),),
    ...           gravity=(0, 0, -9.81))
    >>> tree_kinematics(m).r[0].T
    Matrix([[-sin(q_hinge), 0, -cos(q_hinge)]])
    """
    order = _topological(model)
    hubs = spin_symmetric_bodies(model)
    floating, q, qp, u, up, joint_q, joint_qd = _coordinates(model)
    u_ext = u + up
    coords, rates = q + qp, [joint_qd[s.name[2:]] for s in q + qp]
    w0 = sp.Matrix(u[3:6]) if floating else sp.zeros(3, 1)
    v0 = sp.Matrix(u[0:3]) if floating else sp.zeros(3, 1)
    frame, axes_w = _frames(order, hubs, joint_q, joint_qd, w0)

    def velocity(r: sp.Matrix) -> sp.Matrix:
        # velocity of a point of the tree, R components (Kane & Levinson 1985, Eq. 3.6.1)
        return v0 + w0.cross(r) + sum((r.diff(s) * sd for s, sd in zip(coords, rates)), sp.zeros(3, 1))

    def rate(expr: sp.Matrix) -> sp.Matrix:
        # time derivative in the frame the components are taken in, at zero du/dt and zero prescribed accel.
        return sum((expr.diff(s) * sd for s, sd in zip(coords, rates)), sp.zeros(3, 1))

    names = tuple(b.name for b in model.bodies)
    C, r, Jv, Jw, a_b, al_b = [], [], [], [], [], []
    for b in model.bodies:
        C_b, p_b, w_b = frame[b.name]
        r_b = p_b + C_b * _vec(b.com)
        v_b = velocity(r_b)
        C.append(C_b)
        r.append(r_b)
        Jv.append(v_b.jacobian(u_ext))
        Jw.append(w_b.jacobian(u_ext))
        # a = d_R v / dt + omega_0 x v (derivative of R components plus transport term)
        a_b.append(rate(v_b) + w0.cross(v_b))
        # alpha = d_A omega / dt + omega_A x omega in axes A (omega_A = omega in body axes, so it vanishes
        # there; in the hub axes of a spinning wheel omega_A is the parent's angular velocity)
        al_b.append(rate(w_b) + axes_w[b.name].cross(w_b))
    p_r, p_J = [], []
    for pt in model.points:
        C_b, p_b, _ = frame[pt.body]
        r_p = p_b + C_b * _vec(pt.position)
        p_r.append(r_p)
        p_J.append(velocity(r_p).jacobian(u_ext))
    return TreeKinematics(
        floating=floating, q=tuple(q), qp=tuple(qp), u=tuple(u), up=tuple(up), body_names=names,
        C=tuple(C), r=tuple(r), Jv=tuple(Jv), Jw=tuple(Jw), a_bias=tuple(a_b), alpha_bias=tuple(al_b),
        point_names=tuple(p.name for p in model.points), point_body=tuple(names.index(p.body) for p in model.points),
        point_r=tuple(p_r), point_Jv=tuple(p_J), joint_q=dict(joint_q),
    )
