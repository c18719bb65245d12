"""Validation report, section 6: the derivation summary of mbs (sizes, operation counts, timings and
mass-matrix checks of each rover's equations of motion).

The section function returns ``(html_parts, json_dict)`` (:mod:`validation.report_terra`'s convention).
"""
from __future__ import annotations

import numpy as np

from validation import html as H
from validation.report_terra import need_module

__all__ = ["ROVERS", "derivation_summary", "derivation_section"]

#: the shipped rovers the section derives (rovers/data/<name>.toml)
ROVERS = ("mer", "rcle", "scarecrow")


def derivation_summary(name: str, system, q):
    """One model's derivation figures: sizes, operation counts, timings and mass-matrix checks at ``q``.

    The model is derived afresh with operation counts (``rovermob derive NAME --summary``; the cached code of
    ``system`` does not count them); the mass matrix of ``system`` is checked for symmetry and positive
    definiteness at ``q``.

    Parameters
    ----------
    name : str
        Model name known to ``rovermob derive`` (:data:`mbs.cli.MODELS`).
    system : mbs.System
        The numeric system of that model.
    q : array_like
        Generalized coordinates at which M(q) is checked (``system.q_names``).

    Returns
    -------
    row : list
        Name, bodies, n_q, n_u, prescribed joints, operations before / after CSE (None when not counted),
        derivation and generation time (s), relative asymmetry of M and its smallest eigenvalue.
    data : dict
        The same figures by name (the report's JSON).
    text : str or None
        The ``rovermob derive --summary`` lines (None when :mod:`mbs.cli` is unavailable).

    Examples
    --------
    The 1 kg pendulum on a 1 m rod with a 1 cm box bob: M = m l^2 + I_yy, I_yy = m (2 (0.01 m)^2) / 12.

    >>> from mbs.examples import pendulum_system
    >>> row, data, text = derivation_summary("pendulum", pendulum_system(), [0.3])
    >>> row[:5], data["ops_after_cse"] < data["ops_before_cse"], data["mass_matrix_asymmetry"]
    (['pendulum', 1, 1, 1, 0], True, 0.0)
    >>> abs(data["mass_matrix_min_eig"] - (1.0 + 2 * 0.01**2 / 12)) < 1e-12
    True
    >>> text.splitlines()[0]
    'model pendulum: 1 DOF; q has 1 entries (1 joint coordinates), u has 1'
    """
    derivation = need_module("mbs.derivation")
    try:
        from mbs.cli import load_model, summary_lines
    except ImportError:
        load_model = summary_lines = None
    code, text = system.code, None
    if load_model is not None:
        # derive afresh with operation counts (the cached code does not count them)
        model = load_model(name)
        code = derivation.generate(derivation.derive(model), count_ops=True)
        text = "\n".join(summary_lines(model, code))
    counts = [(f.source.n_ops_before_cse, f.source.n_ops_after_cse) for f in code.functions.values()]
    # operation counts are only recorded when the code was generated with count_ops=True
    ops_before = None if any(a is None for a, _ in counts) else sum(a for a, _ in counts)
    ops_after = None if any(b is None for _, b in counts) else sum(b for _, b in counts)
    M = np.asarray(system.mass_matrix(q))
    sym = float(np.max(np.abs(M - M.T)) / np.max(np.abs(M)))
    eig = float(np.min(np.linalg.eigvalsh(0.5 * (M + M.T))))
    row = [name, len(code.body_names), system.n_q, system.n_u, len(code.qp_names), ops_before, ops_after,
           code.derive_seconds, code.generate_seconds, sym, eig]
    data = {"bodies": len(code.body_names), "n_q": system.n_q, "n_u": system.n_u, "prescribed": len(code.qp_names),
            "ops_before_cse": ops_before, "ops_after_cse": ops_after, "derive_s": code.derive_seconds,
            "generate_s": code.generate_seconds, "mass_matrix_asymmetry": sym, "mass_matrix_min_eig": eig}
    return row, data, text


def derivation_section(ctx: dict):
    """Summary of the symbolic derivation of the shipped rovers (mbs): sizes, operation counts, timings, checks.

    Each rover's figures come from :func:`derivation_summary`; each of :data:`ROVERS` is derived afresh (2-3 s
    each), under its description's default gravity (M(q) does not depend on it).

    Parameters
    ----------
    ctx : dict
        Report context (not used by this section).

    Returns
    -------
    parts : list of str
        HTML fragments (paragraph, table, the ``rovermob derive --summary`` text of each rover).
    data : dict
        ``{"mer": {...}, "rcle": {...}, "scarecrow": {...}}``, the ``data`` of :func:`derivation_summary`.

    Examples
    --------
    >>> parts, data = derivation_section({})
    >>> [(n, data[n]["n_u"], data[n]["prescribed"]) for n in ROVERS]  # 15 DOF; 4, 6 and 4 steering joints
    [('mer', 15, 4), ('rcle', 15, 6), ('scarecrow', 15, 4)]
    >>> all(d["mass_matrix_asymmetry"] < 1e-12 and d["mass_matrix_min_eig"] > 0.0 for d in data.values())
    True
    >>> sum(p.startswith("<pre>model ") for p in parts)  # the rovermob derive --summary text of each rover
    3
    """
    need_module("mbs.derivation")
    rm = need_module("rovers.rover_models")
    rows, out, texts = [], {}, []
    for name in ROVERS:
        rover = rm.load_rover(name)
        q, _ = rover.rest_state()
        row, out[name], text = derivation_summary(name, rover.system, q)
        rows.append(row)
        if text is not None:
            texts.append(text)
    parts = [H.paragraph("Kane's method (mbs) derives each rover's equations symbolically and generates numeric code "
                         "with common-subexpression elimination (rovermob derive ROVER --summary; the full "
                         "equations: rovermob derive ROVER --latex FILE). Mass matrix checked at the rest pose. MER "
                         "and Scarecrow are the same rocker-bogie tree with other numbers (geometry as constants, "
                         "masses as symbols), hence the same operation counts."),
             H.table(["rover", "bodies", "n_q", "n_u (DOF)", "prescribed joints", "operations before CSE",
                      "operations after CSE", "derivation [s]", "code generation [s]",
                      "mass-matrix asymmetry (rest pose)", "smallest mass-matrix eigenvalue"], rows,
                     "Derivation summary.")]
    parts += [f"<pre>{H.html.escape(t)}</pre>" for t in texts]
    return parts, out
