r"""The diagnosis of the rover loop's held-out residuals: the single-wheel loop's :mod:`validation.diagnosis` on
the slopes.

For each channel (slip; the mean wheel sinkage when the file has it) the held-out residuals
e_i = measured - predicted at the held-out slopes (each predicted by the fit of the fold that left it out) are
tested by :func:`validation.diagnosis.diagnose` with the covariate ``slope`` (the rover's pitch): a bias (t test)
and a polynomial trend in the slope of degree up to 3 (nested F test against the mean), all p-values of one
diagnosis Holm-adjusted together, a pair *structured* when its adjusted p is below the rule's alpha.

The diagnosis is reported (baseline, and the final model when an effect was added) and it is *not* a gate: unlike
the single-wheel loop, whose many rows let the diagnosis choose which candidates to try, every candidate of the
rover loop is tried and the acceptance rule decides. With the 7-15 held-out slopes of a rover test an F test of a
cubic trend has few residual degrees of freedom, and the effects bend the slip curve over its upper third, which
phi and K absorb in part: a gate there would refuse effects the held-out criteria can establish. What the
diagnosis adds is the trace: which structure the baseline leaves, and whether the final model still leaves it.

Symbol table
------------
=========  ==================  ===============================================  ======
symbol     Python name         meaning                                          unit
=========  ==================  ===============================================  ======
e_i        ``residuals[c]``    held-out residual of channel c, measured -       1 or m
                               predicted
vartheta   ``slope``           slope as the rover's pitch (the covariate)       rad
alpha      ``rule.alpha``      family-wise level of the diagnosis               1
=========  ==================  ===============================================  ======
"""
from __future__ import annotations

import numpy as np

from validation.diagnosis import StructureTest, diagnose

__all__ = ["held_out_residuals", "rover_diagnosis", "structured_pairs", "unexplained_sentence"]


def held_out_residuals(setup, held_out) -> dict:
    """{channel: measured - predicted at the held-out slopes} of ``held_out`` (a
    :class:`validation.rover_loop.HeldOut`) on ``setup`` (:class:`validation.rover_loop_setup.RoverLoopSetup`);
    NaN where the channel is not measured or the model gives no value.

    Examples
    --------
    >>> import types
    >>> setup = types.SimpleNamespace(channels=("slip",), columns={"slip": np.array([0.1, 0.2, 0.3])})
    >>> ho = types.SimpleNamespace(rows=np.array([1, 2]), predicted={"slip": np.array([0.25, 0.3])})
    >>> np.round(held_out_residuals(setup, ho)["slip"], 12).tolist()
    [-0.05, 0.0]
    """
    out = {}
    for c in setup.channels:
        measured = np.asarray(setup.columns[c], dtype=float)[held_out.rows]
        predicted = np.asarray(held_out.predicted[c], dtype=float)
        # e_i = measured - predicted (NaN where either is missing)
        out[c] = measured - predicted
    return out


def rover_diagnosis(setup, held_out) -> list[StructureTest]:
    """The diagnosis (:func:`validation.diagnosis.diagnose`, covariate ``slope``, alpha the rule's) of the held-out
    residuals of ``held_out``.

    Examples
    --------
    Residuals that grow with the slope are structured; noise about zero is not:

    >>> import types
    >>> from validation.acceptance import AcceptanceRule
    >>> slope = np.radians(np.linspace(2.0, 20.0, 15))
    >>> rng = np.random.default_rng(1)
    >>> setup = types.SimpleNamespace(channels=("slip",), rule=AcceptanceRule(), columns={"slope": slope,
    ...                               "slip": 0.01 * rng.standard_normal(15) + np.linspace(0.0, 0.2, 15) ** 2})
    >>> ho = types.SimpleNamespace(rows=np.arange(15), predicted={"slip": np.zeros(15)})
    >>> [(t.covariate, t.structured) for t in rover_diagnosis(setup, ho)]
    [('constant', True), ('slope', True)]
    """
    residuals = held_out_residuals(setup, held_out)
    return diagnose(residuals, {"slope": np.asarray(setup.columns["slope"], dtype=float)[held_out.rows]},
                    setup.rule.alpha)


def structured_pairs(tests) -> list:
    """[{"channel", "covariate"}] of the structured tests (loop.json's ``unexplained`` form).

    Examples
    --------
    >>> structured_pairs([StructureTest("slip", "slope", "F(3,10)", 9.0, 1e-3, 2e-3, True)])
    [{'channel': 'slip', 'covariate': 'slope'}]
    """
    return [{"channel": t.channel, "covariate": t.covariate} for t in tests if t.structured]


def unexplained_sentence(tests) -> str:
    """The report's words for the structure left in the final model's held-out residuals.

    Examples
    --------
    >>> s = unexplained_sentence([StructureTest("slip", "slope", "F(3,12)", 11.5, 7.7e-4, 1.5e-3, True)])
    >>> s.split(": ", 1)[1]
    'slip against slope (F(3,12), Holm p = 0.0015)'
    >>> unexplained_sentence([StructureTest("slip", "slope", "F(3,12)", 1.0, 0.4, 0.8, False)])
    "no structure left in the final model's held-out residuals (Holm-adjusted p >= alpha)"
    """
    left = [t for t in tests if t.structured]
    if not left:
        return "no structure left in the final model's held-out residuals (Holm-adjusted p >= alpha)"
    what = ", ".join(f"{t.channel} {'bias' if t.covariate == 'constant' else 'against ' + t.covariate} "
                     f"({t.test}, Holm p = {t.p_adjusted:.2g})" for t in left)
    return f"structure left in the final model's held-out residuals: {what}"
