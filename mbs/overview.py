"""Readable Markdown overview of a model's equations of motion (``rovermob derive ROVER --markdown FILE``).

The document is generated from the code (never typed by hand) and is byte-for-byte reproducible: no timings,
no paths, sorted output. It holds the DOF, coordinates and speeds, the bodies and joints, the linear constraints
(the MER differential), the operation counts of the generated code before and after common-subexpression
elimination, the sparsity pattern of M(q), and entries of M and f written out after a cheap simplification
(:func:`tidy`). For small models (``full=True``) every nonzero entry is written out.

Symbol table
------------
=========  ==============  ================================================  ==========
symbol     Python name     meaning                                           SI unit
=========  ==============  ================================================  ==========
M          ``M``           mass matrix M(q), Kane & Levinson (1985) Eq. 6.1.2  kg, kg m^2
f          ``f``           forcing f(q, u, t) of M du/dt = f (no contacts)   N, N m
q_j, u_j   ``q_<joint>``   joint coordinate and speed                        rad or m, rad/s or m/s
m_b, I_b   ``m_<body>``    mass and central inertia of body b                kg, kg m^2
g          ``g_x``...      gravity in root axes                              m/s^2
=========  ==============  ================================================  ==========
"""
from __future__ import annotations

import sympy as sp

from .derivation import Derivation

__all__ = ["tidy", "markdown_overview"]

#: relative size below which a float coefficient is round-off (dropped by :func:`tidy`)
_ROUNDOFF = 1e-12


def _clean_floats(expr: sp.Expr, digits: int) -> sp.Expr:
    """Integers without ``1.0*``, round-off coefficients dropped, other floats to ``digits`` significant digits."""
    rep = {}
    for x in expr.atoms(sp.Float):
        v = float(x)
        if abs(v) < _ROUNDOFF:
            rep[x] = sp.Integer(0)
        elif v == int(v):
            rep[x] = sp.Integer(int(v))
        else:
            rep[x] = sp.Float(float(f"{v:.{digits}g}"), digits)
    return expr.xreplace(rep)


def tidy(expr: sp.Expr, angles=(), parameters=(), digits: int = 6, product_to_sum: bool = True) -> sp.Expr:
    """Cheap simplification for printing: expand, sin^2 = 1 - cos^2, products of sin/cos to sums of angles,
    drop round-off, collect by parameters.

    Much cheaper than :func:`sympy.trigsimp` (tens of milliseconds per entry on the planar rocker-bogie instead
    of seconds) and exact up to the dropped round-off terms (|coefficient| < 1e-12) and the printed digits.

    Examples
    --------
    >>> q, m = sp.symbols("q m")
    >>> tidy(1.0 * m * sp.sin(q)**2 + 1.0 * m * sp.cos(q)**2 + 1e-17 * q, angles=[q], parameters=[m])
    m
    >>> a, b = sp.symbols("a b")
    >>> tidy(sp.sin(a) * sp.sin(b) + sp.cos(a) * sp.cos(b))
    cos(a - b)

    References
    ----------
    Fu, H., Zhong, X. and Zeng, Z., Automated and readable simplification of trigonometric expressions,
    Mathematical and Computer Modelling 44, 2006 (rule TR8, :mod:`sympy.simplify.fu`).
    """
    from sympy.simplify.fu import TR8

    e = _clean_floats(sp.expand(expr), 15)
    for s in angles:
        e = e.subs(sp.sin(s) ** 2, 1 - sp.cos(s) ** 2)
    if product_to_sum:
        # sin(a) sin(b) = (cos(a - b) - cos(a + b)) / 2 etc. (Fu et al. 2006, rule TR8): relative angles appear
        e = TR8(_clean_floats(sp.expand(e), 15))
    e = _clean_floats(sp.expand(e), digits)
    return sp.collect(e, sorted(parameters, key=str)) if parameters else e


def _md_table(header, rows) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out + [""]


def _vec(v) -> str:
    return "(" + ", ".join(f"{float(x):g}" for x in v) + ")"


def _structure(model, kin, code) -> list[str]:
    n = len(kin.u)
    out = ["## Size", "", f"- degrees of freedom: **{model.dof}** (generalized speeds u, {n} entries)",
           f"- bodies {len(model.bodies)} ({sum(b.mass_kg == 0.0 for b in model.bodies)} massless), "
           f"joints {len(model.joints)}, points of interest {len(model.points)}, "
           f"prescribed (steering) joints {len(kin.qp)}, linear constraints {len(model.constraints)}",
           f"- floating base: {'yes (position + quaternion in q; v, w in base axes in u)' if kin.floating else 'no'}",
           "", "## Coordinates and speeds", "",
           "q (joint part): " + ", ".join(f"`{s.name}`" for s in kin.q), "",
           "u: " + ", ".join(f"`{s.name}`" for s in kin.u), ""]
    if kin.qp:
        out += ["prescribed (not in u): " + ", ".join(f"`{s.name}`" for s in kin.qp), ""]
    out += ["## Bodies", ""]
    out += _md_table(["body", "mass / kg", "centre of mass / m (body axes)", "diag. inertia / kg m^2"],
                     [(f"`{b.name}`", f"{b.mass_kg:g}", _vec(b.com), _vec(b.inertia[i][i] for i in range(3)))
                      for b in model.bodies])
    out += ["## Joints", ""]
    out += _md_table(["joint", "kind", "parent", "child", "origin / m", "axis", "prescribed"],
                     [(f"`{j.name}`", j.kind, f"`{j.parent}`", f"`{j.child}`", _vec(j.origin), _vec(j.axis),
                       "yes" if j.prescribed else "no") for j in model.joints])
    out += ["## Constraints", ""]
    if not model.constraints:
        out += ["none", ""]
    for c in model.constraints:
        lhs = " + ".join(f"{v:g}\\,q_{{\\mathrm{{{j}}}}}".replace("_{", "@").replace("_", "\\_").replace("@", "_{")
                         for j, v in c.coefficients)
        out += [f"- `{c.name}`: ${lhs} = {c.rhs:g}$, eliminates `q_{c.dependent}` "
                f"(it is not a coordinate: it is computed from the others)", ""]
    out += ["## Generated code: operation counts", "",
            "Counted by `sympy.count_ops` on the expressions of `mbs.derivation.generate` (deterministic).", ""]
    rows, tb, ta = [], 0, 0
    for name in sorted(code.functions):
        src = code.functions[name].source
        tb, ta = tb + src.n_ops_before_cse, ta + src.n_ops_after_cse
        rows.append((f"`{name}`", len(code.functions[name].var_index), src.n_ops_before_cse, src.n_ops_after_cse))
    rows.append(("total", "", tb, ta))
    return out + _md_table(["function", "variable outputs", "ops before CSE", "ops after CSE"], rows)


def _sparsity(M, speeds) -> list[str]:
    n = M.shape[0]
    out = ["## Sparsity of M(q)", "", "`X`: structurally nonzero (for any masses and inertias); `.`: zero. "
           f"{sum(M[r, c] != 0 for r in range(n) for c in range(n))} of {n * n} entries are nonzero.", "", "```"]
    width = max(len(s.name) for s in speeds)
    for r in range(n):
        cells = ["." if M[r, c] == 0 else "X" for c in range(n)]
        out.append(f"{speeds[r].name:>{width}s} {r + 1:2d}  " + " ".join(cells))
    return out + ["```", ""]


def coordinates_in(M):
    """The coordinate symbols (names starting with ``q_``) that occur in ``M``.

    Examples
    --------
    The mass matrix of a double pendulum depends on the relative (elbow) angle only, not on the shoulder's:

    >>> from mbs.derivation import derive
    >>> from mbs.examples import double_pendulum
    >>> coordinates_in(derive(double_pendulum()).mass_matrix())
    {q_elbow}
    >>> import sympy as sp
    >>> sorted(s.name for s in coordinates_in(sp.Matrix([sp.Symbol("q_a") * sp.Symbol("u_a"), sp.Symbol("m")])))
    ['q_a']
    """
    return {s for s in M.free_symbols if s.name.startswith("q_")}


def _entries(title, label, mat, keys, tidy_args, names, max_chars=6000) -> list[str]:
    out = [title, ""]
    for key in keys:
        e = tidy(mat[key], *tidy_args)
        idx = f"{key[0] + 1},{key[1] + 1}" if label == "M" else f"{key[0] + 1}"
        tex = sp.latex(e, symbol_names=names)
        if len(tex) > max_chars:  # unreadable as one line: point to the full LaTeX document
            tex = f"\\text{{({len(tex)} characters after tidy; see --latex)}}"
        out += [f"$${label}_{{{idx}}} = {tex}$$", ""]
    return out


def _kinematics(model, kin, names) -> list[str]:
    """Per-body r, J_v, J_omega after :func:`tidy`."""
    out = ["## Per-body kinematics", "",
           "Centre-of-mass position $r$ and velocity Jacobian $J_v$ (root axes), angular-velocity Jacobian "
           "$J_\\omega$ (body axes): $v = J_v u$, $\\omega = J_\\omega u$ (columns in the order of u). "
           "Simplified with `tidy` (as the entries below).", ""]
    simp = lambda e: tidy(e, kin.q)  # noqa: E731
    for i, name in enumerate(kin.body_names):
        if model.body(name).mass_kg == 0.0:
            continue
        n = len(kin.u)
        out += [f"### `{name}`", ""]
        for label, mat in (("r", kin.r[i]), ("J_v", kin.Jv[i][:, :n]), ("J_\\omega", kin.Jw[i][:, :n])):
            out += [f"$${label} = {sp.latex(mat.applyfunc(simp), symbol_names=names)}$$", ""]
    return out


def markdown_overview(derivation: Derivation, code, *, full: bool = False, n_entries: int = 4) -> str:
    """The Markdown overview of a derivation and its generated code (``code``: :class:`mbs.GeneratedCode`
    generated with ``count_ops=True``).

    ``full`` writes the per-body kinematics and every nonzero entry of M (upper triangle); otherwise the
    ``n_entries`` shortest q-dependent entries of M; the same for f. Entries longer than a few thousand
    characters after :func:`tidy` are replaced by a note (all of them: :func:`mbs.latex.equations_latex`).

    Examples
    --------
    >>> from mbs.examples import pendulum
    >>> from mbs.derivation import derive, generate
    >>> d = derive(pendulum())
    >>> text = markdown_overview(d, generate(d, count_ops=True), full=True)
    >>> "## Sparsity of M(q)" in text and "M_{1,1} = I_{\\\\mathrm{bob\\\\_yy}}" in text
    True
    """
    from .latex import _symbol_names, _tex_name, symbolic_equations

    kin, model = derivation.kinematics, derivation.model
    M, f, params = symbolic_equations(derivation)
    names = _symbol_names(derivation)
    names.update({s: _tex_name(k) for k, s in params.items()})
    tidy_args = (tuple(kin.q), tuple(params.values()))
    out = [f"# Equations of motion of `{model.name}`", "",
           f"Generated by `rovermob derive {model.name} --markdown FILE{' --full' if full else ''}` from the code "
           "(`mbs.overview`); do not edit by hand.", "",
           "Kane's equations $M(q)\\,\\dot u = f(q, u, t) + J_P^T F_P + B^T \\tau$ with "
           "$M = \\sum_b m_b J_{v,b}^T J_{v,b} + J_{\\omega,b}^T I_b J_{\\omega,b}$ and "
           "$f = \\sum_b J_{v,b}^T m_b (g - a_b^0) - "
           "J_{\\omega,b}^T (I_b \\alpha_b^0 + \\omega_b \\times I_b \\omega_b)$"
           " (Kane & Levinson 1985, Eq. 6.1.2). Masses $m_b$ and inertias $I_{b,ij}$ are kept as symbols; the "
           "numbers are the geometry. Entries are printed after `mbs.overview.tidy` (expand, "
           "$\\sin^2 = 1 - \\cos^2$, products of sines and cosines to sums of angles, round-off below 1e-12 "
           "dropped, 6 significant digits).", ""]
    out += _structure(model, kin, code)
    out += _sparsity(M, kin.u)
    if full:
        out += _kinematics(model, kin, names)
    n = M.shape[0]
    m_keys = [(r, c) for r in range(n) for c in range(r, n) if M[r, c] != 0]
    f_keys = [(r, 0) for r in range(n) if f[r] != 0]
    if not full:
        size = lambda k, mat: (sp.count_ops(mat[k]), k)  # noqa: E731
        m_keys = sorted(sorted((k for k in m_keys if M[k].free_symbols & coordinates_in(M)), key=lambda k: size(k, M))
                        [:n_entries])
    if not full:  # f of the 3D rovers is tens of kB per entry: only the shortest ones (all: --latex)
        f_keys = sorted(sorted(f_keys, key=lambda k: (sp.count_ops(f[k]), k))[:n_entries])
    label = "all nonzero entries, upper triangle" if full else f"the {len(m_keys)} shortest q-dependent entries"
    out += _entries(f"## Mass matrix entries ({label})", "M", M, m_keys, tidy_args, names)
    label = "all nonzero entries" if full else f"the {len(f_keys)} shortest entries; all of them: `--latex`"
    out += _entries(f"## Forcing entries ({label}; contacts and drive torques enter through $J_P^T F_P + B^T \\tau$)",
                    "f", f, f_keys, tidy_args, names, max_chars=9000 if full else 3000)
    return "\n".join(out).rstrip("\n") + "\n"
