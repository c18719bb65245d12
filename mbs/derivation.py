"""The two symbolic stages: :func:`derive` (model -> Jacobians) and :func:`generate` (Jacobians -> code).

:func:`generate` returns a :class:`GeneratedCode`, the immutable hand-off to the numeric stage
(:class:`mbs.system.System`). It holds only strings and index lists, so it is JSON-serialisable and cached on
disk by :mod:`mbs.cache`, keyed by :meth:`mbs.model.Model.kinematic_hash`.

Generated functions (argument order in each docstring):

``eom(q, qp, u_ext)``
    the variable entries of J = [J_v; J_omega] (shape (2, n_b, 3, n_ext)) and of the bias accelerations
    [a^0; alpha^0] (shape (2, n_b, 3));
``points(q, qp)``
    point positions r_P (n_p, 3) in R axes, rotations C_b(P) (n_p, 3, 3) body -> R, point Jacobians
    J_P (n_p, 3, n_ext) in R axes and the angular-velocity Jacobians of the points' bodies (n_p, 3, n_ext)
    in body axes;
``bodies(q, qp)``
    centre-of-mass positions r_b (n_b, 3) in R axes and rotations C_b (n_b, 3, 3).

Symbol table
------------
=======  ============  ==========================================  ========
symbol   Python name   meaning                                     SI unit
=======  ============  ==========================================  ========
n        ``n_u``       number of generalized speeds (DOF)          1
n_ext    ``n_ext``     n plus the number of prescribed joints      1
n_b      ``n_bodies``  number of bodies                            1
n_p      ``n_points``  number of points of interest                1
B        ``joint_map`` d q_joint / d u, shape (n_joints, n)        1
=======  ============  ==========================================  ========
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import sympy as sp

from .code import CODE_VERSION, Block, FunctionLayout, GeneratedCode
from .codegen import generate_source
from .kinematics import TreeKinematics, tree_kinematics
from .model import Model

__all__ = ["Derivation", "GeneratedCode", "derive", "generate", "CODE_VERSION"]


@dataclass(frozen=True)
class Derivation:
    """Symbolic result of :func:`derive`: the model, its tree kinematics and the derivation time (s).

    Examples
    --------
    A cart (mass m_c) sliding along x with a rod hinged about y, centre of mass 0.3 m below the hinge: the
    textbook mass matrix [[m_c + m_r, -m_r l cos(q)], [-m_r l cos(q), I + m_r l^2]] with l = 0.3 m.

    >>> import sympy as sp
    >>> from mbs.examples import pendulum_on_cart
    >>> d = derive(pendulum_on_cart())
    >>> d.model.name, d.kinematics.q, d.seconds > 0.0
    ('pendulum_on_cart', (q_slide, q_swing), True)
    >>> M = d.mass_matrix()
    >>> s = {x.name: x for x in M.free_symbols}
    >>> m_c, m_r, I_r, q = s["m_cart"], s["m_rod"], s["I_rod_yy"], s["q_swing"]
    >>> expected = sp.Matrix([[m_c + m_r, -0.3 * m_r * sp.cos(q)], [-0.3 * m_r * sp.cos(q), I_r + 0.09 * m_r]])
    >>> sp.simplify(M - expected) == sp.zeros(2, 2), "q_slide" in s  # no dependence on the cart position
    (True, False)
    """

    model: Model
    kinematics: TreeKinematics
    seconds: float

    def mass_matrix(self) -> sp.Matrix:
        """Symbolic mass matrix M(q) (n x n) with masses ``m_<body>`` and inertias ``I_<body>_<ij>`` as symbols.

        Kane & Levinson (1985), Eq. 6.1.2: :math:`M = \\sum_b m_b J_{v,b}^T J_{v,b} + J_{\\omega,b}^T I_b
        J_{\\omega,b}`. Exact integer coefficients print without ``1.0*``. See
        :func:`mbs.latex.symbolic_equations` for the parameters' symbols.

        Examples
        --------
        >>> from mbs.examples import pendulum
        >>> derive(pendulum()).mass_matrix()
        Matrix([[I_bob_yy + m_bob]])
        """
        from .latex import symbolic_equations
        from .overview import tidy

        return symbolic_equations(self)[0].applyfunc(lambda e: tidy(e, self.kinematics.q, digits=15))

    def forcing(self) -> sp.Matrix:
        """Symbolic forcing f(q, u, t) (n x 1) of :math:`M \\dot u = f` without contact loads and drive torques.

        Gravity ``g_x, g_y, g_z`` and prescribed accelerations ``a_<joint>`` are symbols.

        Examples
        --------
        >>> from mbs.examples import pendulum
        >>> derive(pendulum()).forcing()
        Matrix([[-g_x*m_bob*cos(q_hinge) + g_z*m_bob*sin(q_hinge)]])
        """
        from .latex import symbolic_equations
        from .overview import tidy

        return symbolic_equations(self)[1].applyfunc(lambda e: tidy(e, self.kinematics.q, digits=15))


def derive(model: Model) -> Derivation:
    """Kane's method, symbolic part: per-body and per-point Jacobians and bias accelerations.

    Examples
    --------
    >>> from mbs.model import Body, Joint, Model, box_inertia
    >>> bob = Body("bob", 1.0, (0, 0, -1.0), box_inertia(1.0, 0.01, 0.01, 0.01))
    >>> m = Model("pendulum", (bob,), (Joint("hinge", "revolute", "world", "bob", axis=(0, 1, 0)),),
    ...           gravity=(0, 0, -9.81))
    >>> derive(m).kinematics.Jv[0].T
    Matrix([[-cos(q_hinge), 0, sin(q_hinge)]])
    """
    t0 = time.perf_counter()
    kin = tree_kinematics(model)
    return Derivation(model, kin, time.perf_counter() - t0)


def _layout(name, arg_groups, blocks, *, cse, doc, count_ops) -> FunctionLayout:
    flat, meta, offset = [], [], 0
    for bname, matrix_list in blocks:
        entries = [sp.sympify(e) for m in matrix_list for e in (m if isinstance(m, sp.MatrixBase) else [m])]
        shape = (len(matrix_list),) + (tuple(matrix_list[0].shape) if matrix_list and
                                       isinstance(matrix_list[0], sp.MatrixBase) else ())
        meta.append(Block(bname, offset, shape))
        flat += entries
        offset += len(entries)
    var_i, var_e, const_i, const_v = [], [], [], []
    for i, e in enumerate(flat):
        if e.free_symbols:
            var_i.append(i)
            var_e.append(e)
        else:
            const_i.append(i)
            const_v.append(float(e))
    src = generate_source(name, arg_groups, var_e, cse=cse, doc=doc, count_ops=count_ops)
    return FunctionLayout(src, offset, tuple(var_i), tuple(const_i), tuple(const_v), tuple(meta))


def generate(derivation: Derivation, *, cse: bool = True, count_ops: bool = False) -> GeneratedCode:
    """Generate the numeric functions (Python source, CSE) for a :class:`Derivation`.

    Examples
    --------
    >>> from mbs.model import Body, Joint, Model, box_inertia
    >>> bob = Body("bob", 1.0, (0, 0, -1.0), box_inertia(1.0, 0.01, 0.01, 0.01))
    >>> m = Model("pendulum", (bob,), (Joint("hinge", "revolute", "world", "bob", axis=(0, 1, 0)),),
    ...           gravity=(0, 0, -9.81))
    >>> generate(derive(m)).u_names
    ('u_hinge',)
    """
    t0 = time.perf_counter()
    kin, model = derivation.kinematics, derivation.model
    args = [("q", kin.q), ("qp", kin.qp), ("u_ext", kin.u_ext)]
    # massless connector bodies carry no inertia: they are left out of Kane's sums
    dyn = tuple(i for i, b in enumerate(kin.body_names) if model.body(b).mass_kg > 0.0)
    pick = lambda mats: [mats[i] for i in dyn]  # noqa: E731
    # J has shape (2, n_b, 3, n_ext): [0] = J_v (R axes), [1] = J_omega (body axes); bias (2, n_b, 3)
    eom = _layout("eom", args, [("J", pick(kin.Jv) + pick(kin.Jw)),
                                ("bias", pick(kin.a_bias) + pick(kin.alpha_bias))],
                  cse=cse, doc=f"Jacobians and bias accelerations of the {len(dyn)} massive bodies of {model.name}.",
                  count_ops=count_ops)
    geo_args = [("q", kin.q), ("qp", kin.qp)]
    points = _layout("points", geo_args, [("r", list(kin.point_r)), ("C", [kin.C[i] for i in kin.point_body]),
                                          ("J", list(kin.point_Jv)), ("Jw", [kin.Jw[i] for i in kin.point_body])],
                     cse=cse, doc=f"Point positions, body rotations and Jacobians of {model.name}.",
                     count_ops=count_ops)
    bodies = _layout("bodies", geo_args, [("r", list(kin.r)), ("C", list(kin.C))],
                     cse=cse, doc=f"Centre-of-mass positions and body rotations of {model.name}.",
                     count_ops=count_ops)
    joint_names, jmap, joff = [], [], []
    for j in model.joints:
        if j.name in kin.joint_q and not j.prescribed:
            expr = sp.sympify(kin.joint_q[j.name])
            joint_names.append(j.name)
            # d q_joint / d u: the joint coordinate is linear in q (constraints are linear)
            row = [0.0] * (6 if kin.floating else 0) + [float(expr.diff(s)) for s in kin.q]
            jmap.append(tuple(row))
            joff.append(float(expr.subs({s: 0 for s in kin.q})))
    return GeneratedCode(
        model_hash=model.kinematic_hash(), version=CODE_VERSION, floating=kin.floating,
        q_names=tuple(s.name for s in kin.q), qp_names=tuple(s.name for s in kin.qp),
        u_names=tuple(s.name for s in kin.u), body_names=kin.body_names, dynamic_bodies=dyn,
        point_names=kin.point_names,
        point_body=kin.point_body, joint_names=tuple(joint_names), joint_map=tuple(jmap), joint_offset=tuple(joff),
        functions={"eom": eom, "points": points, "bodies": bodies},
        derive_seconds=derivation.seconds, generate_seconds=time.perf_counter() - t0, cse=cse,
    )
