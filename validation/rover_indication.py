r"""What the rover loop saw but could not establish: an *indicated* effect.

A candidate of the loop's last step (the one that added nothing) *fails the paired test alone* when it passes
criteria (a) held-out gain >= min_gain, (c) Delta AIC < 0 and (d) likelihood-ratio p < alpha of
:func:`validation.acceptance.judge`, and only (b), the point-by-point paired test of the per-slope held-out
losses, refuses it. Such a candidate is not added: the rule is unchanged, (b) still guards against a gain
carried by a few slopes. But it is not absent either, and the loop says so: the indicated effect is the one of
these with the largest held-out gain, the others are listed beside it. No new threshold: the words "indicated,
not established" rest on the rule's own four criteria.

Why it is worth a line (measured, ``benchmarks/bench_rover_loop.py``, docs/rover_level.md): with 11-17 slopes an
effect that bends the upper third of the slip curve is carried by 3-4 held-out slopes, and an exact sign-flip
test of n slopes whose gain is carried by m of them cannot fall below about 2^-m. On seeds 10-20 every visible
hidden effect the loop did not name failed (b) alone, and was the indicated one; no baseline data set had a
candidate failing (b) alone. On the fresh seed 30 one did (slip-sinkage on baseline data: gain 35 %, likelihood
ratio 11, sign-flip p 0.095): an indication is what the run saw, not evidence that the effect is there.

Symbol table
------------
=========  ====================  ===============================================  ======
symbol     Python name           meaning                                          unit
=========  ====================  ===============================================  ======
G          ``gain``              held-out gain (a) of the indicated candidate      1
p_b        ``paired_p``          paired test's p (b), >= alpha                     1
p_LR       ``lr_p``              likelihood-ratio p (d) on the full-data fits      1
n          ``n_slopes``          slopes in the data                                1
=========  ====================  ===============================================  ======
"""
from __future__ import annotations

import dataclasses

__all__ = ["Indication", "fails_paired_test_alone", "indication", "no_indication_reason"]


@dataclasses.dataclass(frozen=True)
class Indication:
    """The indicated effect of a rover loop's last step.

    Attributes
    ----------
    effect : str
        The candidate failing (b) alone with the largest held-out gain.
    gain, paired_p, lr_p : float
        Its held-out gain, paired test's p and likelihood-ratio p.
    alpha : float
        The rule's alpha (p_b >= alpha).
    test_name : str
        The paired test ("sign-flip", "Wilcoxon").
    n_slopes : int
    others : tuple of str
        The other candidates failing (b) alone, by falling gain.

    Examples
    --------
    >>> i = Indication("multipass", 0.49, 0.011, 6e-9, 0.01, "sign-flip", 13, ("slip_sinkage",))
    >>> i.sentence()[:61]
    'indicated, not established: multipass (held-out gain 49.0 %, '
    """

    effect: str
    gain: float
    paired_p: float
    lr_p: float
    alpha: float
    test_name: str
    n_slopes: int
    others: tuple = ()

    def sentence(self) -> str:
        """The report's words for it: "indicated, not established: " and :meth:`finding`."""
        return "indicated, not established: " + self.finding()

    def finding(self) -> str:
        """The effect, its numbers and why it is not added."""
        also = f"; also failing (b) alone: {', '.join(self.others)}" if self.others else ""
        return (f"{self.effect} (held-out gain {100 * self.gain:.1f} %, "
                f"{self.test_name} p = {self.paired_p:.2g} >= {self.alpha:g}, likelihood ratio p = {self.lr_p:.2g}) "
                f"passes every criterion of the rule but the point-by-point test (b), which {self.n_slopes} slopes "
                f"do not meet when the effect is carried by a few of them; it is not added{also}")

    def as_dict(self) -> dict:
        """Plain form (loop.json)."""
        return {"effect": self.effect, "held_out_gain": self.gain, "paired_p": self.paired_p, "lr_p": self.lr_p,
                "others": list(self.others), "sentence": self.sentence()}


def fails_paired_test_alone(trial) -> bool:
    """True when the held-out ``trial`` (a :class:`validation.rover_loop.RoverTrial`) fails criterion (b) and no
    other (not held out: False).

    Examples
    --------
    >>> import types
    >>> fails_paired_test_alone(types.SimpleNamespace(verdict=types.SimpleNamespace(failed=("b",))))
    True
    >>> fails_paired_test_alone(types.SimpleNamespace(verdict=types.SimpleNamespace(failed=("a", "b"))))
    False
    >>> fails_paired_test_alone(types.SimpleNamespace(verdict=None))
    False
    """
    return trial.verdict is not None and tuple(trial.verdict.failed) == ("b",)


def indication(result) -> Indication | None:
    """The indicated effect of ``result`` (a :class:`validation.rover_loop.RoverLoopResult`), or None: no
    greedy step, the last step added an effect (``max_effects`` reached), or no candidate of it failed (b) alone
    (:func:`no_indication_reason` says which).

    Examples
    --------
    >>> import types
    >>> v = lambda failed, gain: types.SimpleNamespace(failed=failed, gain=gain, p_value=0.02,
    ...                                                 lr=types.SimpleNamespace(p_value=1e-5))
    >>> t = lambda e, failed, gain: types.SimpleNamespace(effect=e, verdict=v(failed, gain))
    >>> step = types.SimpleNamespace(added=None, trials=(t("grousers", ("b",), 0.3), t("multipass", ("b",), 0.5),
    ...                                                   t("slip_sinkage", ("a", "b"), 0.05)))
    >>> setup = types.SimpleNamespace(rule=types.SimpleNamespace(alpha=0.01, test_name="sign-flip"),
    ...                               columns={"slip": [0.0] * 13})
    >>> i = indication(types.SimpleNamespace(steps=(step,), setup=setup))
    >>> i.effect, i.others, i.n_slopes
    ('multipass', ('grousers',), 13)
    """
    if not result.steps or result.steps[-1].added is not None:
        return None
    alone = sorted((t for t in result.steps[-1].trials if fails_paired_test_alone(t)),
                   key=lambda t: -t.verdict.gain)
    if not alone:
        return None
    best, rule = alone[0], result.setup.rule
    return Indication(best.effect, float(best.verdict.gain), float(best.verdict.p_value),
                      float(best.verdict.lr.p_value), float(rule.alpha), rule.test_name,
                      len(result.setup.columns["slip"]), tuple(t.effect for t in alone[1:]))


def no_indication_reason(result) -> str:
    """Why :func:`indication` is None for ``result`` (the reason of loop.json's null).

    Examples
    --------
    >>> import types
    >>> no_indication_reason(types.SimpleNamespace(steps=()))
    'no greedy step was run (max_effects = 0)'
    """
    if not result.steps:
        return "no greedy step was run (max_effects = 0)"
    if result.steps[-1].added is not None:
        return "the last step added an effect (max_effects reached): no step was left to refuse one"
    return "no candidate of the last step failed the paired test (b) alone"
