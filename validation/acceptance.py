r"""The acceptance rule of the loop: an effect is accepted for its own sake, never for the optimizer's.

A candidate (current model + effect) is compared with its *reference*: the better of the current model's fit
and the current model refitted from the candidate's optimum with the effect at its null value (the nested
model; a gain the nested model also reaches belongs to the optimizer, not to the effect). It is accepted when
all four criteria hold:

(a) **held-out gain**: the held-out score E drops by at least ``min_gain`` (10 %),
    :math:`(E_{ref} - E_{cand}) / E_{ref} \ge` ``min_gain`` (over the cells at least one of the two predicts);
(b) **paired held-out test**: a one-sided paired test of the per-point held-out losses on the channels the
    effect acts on gives p < ``alpha`` (0.01): the Wilcoxon signed-rank test (``paired_test="wilcoxon"``, the
    single-wheel loop's, 24-60 points) or the exact sign-flip (Fisher-Pitman) permutation test of the loss drops
    (``paired_test="sign_flip"``, the rover loop's, 7-15 held-out slopes; :func:`sign_flip_p`);
(c) **AIC** of the full-data fits drops, :math:`\Delta AIC = -\Lambda + 2q < 0`;
(d) **likelihood ratio**: the effect's own parameters are significant, p(chi^2_q >= Lambda) < ``alpha``, with

.. math:: \Lambda = \sum_c n_c \ln\frac{S_{c,ref}}{S_{c,cand}}

the Gaussian likelihood ratio with one unknown residual variance per channel (channels of different noise),
S_c the sum of squared normalised residuals of channel c over its n_c cells, and q the effect's number of
parameters. (c) and (d) use the full-data fits; a candidate failing either is rejected before cross-validation.
The chi^2_q reference is conservative for an effect whose null lies on its parameter's bound.

Symbols
-------
=========  ==============  =========================================================  ======
symbol     Python name     meaning                                                    unit
=========  ==============  =========================================================  ======
E          ``score``       mean normalised squared held-out error                     -
Lambda     ``statistic``   likelihood-ratio statistic                                 -
q          ``dof``         parameters of the effect                                   -
S_c, n_c   ``channel_cost``  per-channel cost and cells of a full-data fit            -
=========  ==============  =========================================================  ======
"""
from __future__ import annotations

import dataclasses

import numpy as np
from scipy import stats

#: significance level of the acceptance tests (b) and (d)
ALPHA = 0.01
#: minimum relative drop of the held-out score, criterion (a)
MIN_GAIN = 0.10
#: Delta AIC must be below this, criterion (c)
MAX_DELTA_AIC = 0.0
#: the paired held-out tests of criterion (b)
PAIRED_TESTS = ("wilcoxon", "sign_flip")
#: the sign-flip test enumerates every sign pattern up to this many points (2^20 sums), draws them above
SIGN_FLIP_EXACT = 20
#: sign patterns drawn (seeded) above SIGN_FLIP_EXACT points
SIGN_FLIP_DRAWS = 2 ** 16
#: the names of the tests in verdicts and reports
TEST_NAMES = {"wilcoxon": "Wilcoxon", "sign_flip": "sign-flip"}


@dataclasses.dataclass(frozen=True)
class AcceptanceRule:
    """The four thresholds of the rule.

    Examples
    --------
    >>> AcceptanceRule().alpha, AcceptanceRule().min_gain
    (0.01, 0.1)
    >>> AcceptanceRule(alpha=1.5)
    Traceback (most recent call last):
    ...
    ValueError: alpha = 1.5 must be in (0, 1)
    >>> AcceptanceRule(paired_test="t")
    Traceback (most recent call last):
    ...
    ValueError: paired_test = 't' must be one of wilcoxon, sign_flip
    """

    alpha: float = ALPHA
    min_gain: float = MIN_GAIN
    max_delta_aic: float = MAX_DELTA_AIC
    paired_test: str = "wilcoxon"

    def __post_init__(self):
        if not 0.0 < self.alpha < 1.0:
            raise ValueError(f"alpha = {self.alpha} must be in (0, 1)")
        if not 0.0 <= self.min_gain < 1.0:
            raise ValueError(f"min_gain = {self.min_gain} must be in [0, 1)")
        if self.paired_test not in PAIRED_TESTS:
            raise ValueError(f"paired_test = {self.paired_test!r} must be one of {', '.join(PAIRED_TESTS)}")

    @property
    def test_name(self) -> str:
        """The paired test's name in verdicts ("Wilcoxon" or "sign-flip")."""
        return TEST_NAMES[self.paired_test]


@dataclasses.dataclass(frozen=True)
class LikelihoodRatio:
    """Lambda, its degrees of freedom q and p = P(chi^2_q >= Lambda).

    Examples
    --------
    >>> LikelihoodRatio(statistic=6.63, dof=1, p_value=0.01).as_dict()["dof"]
    1"""

    statistic: float
    dof: int
    p_value: float

    def as_dict(self) -> dict:
        """JSON-ready record."""
        return {"statistic": self.statistic, "dof": self.dof, "p_value": self.p_value}


def likelihood_ratio(null_fit, alt_fit, dof: int) -> LikelihoodRatio:
    """Gaussian likelihood ratio of two nested full-data fits, one residual variance per channel.

    Examples
    --------
    >>> import types
    >>> null = types.SimpleNamespace(channel_cost={"a": 20.0, "b": 10.0}, channel_rows={"a": 30, "b": 30})
    >>> alt = types.SimpleNamespace(channel_cost={"a": 10.0, "b": 10.0}, channel_rows={"a": 30, "b": 30})
    >>> lr = likelihood_ratio(null, alt, 1)
    >>> bool(abs(lr.statistic - 30 * np.log(2.0)) < 1e-12), lr.p_value < 1e-4
    (True, True)
    """
    lam = 0.0
    for c, n_c in alt_fit.channel_rows.items():
        s_null = max(null_fit.channel_cost[c], 1e-300)
        s_alt = max(alt_fit.channel_cost[c], 1e-300)
        # Lambda = sum_c n_c ln(S_c,null / S_c,alt)
        lam += n_c * np.log(s_null / s_alt)
    lam = float(max(lam, 0.0))
    return LikelihoodRatio(statistic=lam, dof=int(dof), p_value=float(stats.chi2.sf(lam, dof)) if dof > 0 else 1.0)


def delta_aic(lr: LikelihoodRatio) -> float:
    """Delta AIC = -Lambda + 2 q of the same likelihood (a drop is negative).

    Examples
    --------
    >>> delta_aic(LikelihoodRatio(statistic=5.0, dof=2, p_value=0.08))
    -1.0
    """
    # AIC = -2 ln L + 2 p: Delta AIC = -Lambda + 2 q
    return float(-lr.statistic + 2.0 * lr.dof)


def held_out_gain(reference, candidate) -> float:
    """(E_ref - E_cand) / E_ref of two cross-validations (0 when E_ref is 0), over the cells that at least one
    of them predicts: a cell that fails in both (a load neither soil carries) is the same charge on both sides and
    would only dilute the gain.

    Examples
    --------
    >>> import types
    >>> held_out_gain(types.SimpleNamespace(score=2.0), types.SimpleNamespace(score=1.5))
    0.25
    >>> cells = {"a": np.array([True, True, True])}
    >>> ref = types.SimpleNamespace(score=4.0, cells=cells, failed={"a": np.array([False, False, True])},
    ...                             channel_loss={"a": np.array([1.0, 1.0, 10.0])})
    >>> cand = types.SimpleNamespace(score=3.5, cells=cells, failed={"a": np.array([False, False, True])},
    ...                              channel_loss={"a": np.array([0.25, 0.25, 10.0])})
    >>> held_out_gain(ref, cand)     # over the two cells predicted: 1 -> 0.25
    0.75
    """
    e_ref, e_cand = reference.score, candidate.score
    if getattr(reference, "failed", None) and getattr(candidate, "failed", None):
        total_ref = total_cand = count = 0.0
        for c, mask in reference.cells.items():
            # cells counted by both, without those that fail in both
            keep = mask & candidate.cells.get(c, mask) & ~(reference.failed[c] & candidate.failed.get(c, False))
            total_ref += float(np.sum(reference.channel_loss[c][keep]))
            total_cand += float(np.sum(candidate.channel_loss[c][keep]))
            count += float(np.sum(keep))
        if count > 0:
            e_ref, e_cand = total_ref / count, total_cand / count
    return float((e_ref - e_cand) / e_ref) if e_ref > 0 else 0.0


def loss_drops(reference, candidate, channels) -> np.ndarray:
    """Per-point drops d_i of the held-out loss, reference minus candidate, summed over ``channels`` (the
    channels the effect acts on that the candidate predicts; all channels' point losses if none).

    Examples
    --------
    >>> import types
    >>> ref = types.SimpleNamespace(channel_loss={"a": np.array([2.0, 1.0])}, point_loss=np.array([3.0, 3.0]))
    >>> cand = types.SimpleNamespace(channel_loss={"a": np.array([0.5, 1.5])}, point_loss=np.array([1.0, 1.0]))
    >>> loss_drops(ref, cand, ["a"]).tolist(), loss_drops(ref, cand, ["b"]).tolist()
    ([1.5, -0.5], [2.0, 2.0])
    """
    acts_on = [c for c in channels if c in candidate.channel_loss]
    if acts_on:
        d = sum(reference.channel_loss[c] - candidate.channel_loss[c] for c in acts_on)
    else:
        d = reference.point_loss - candidate.point_loss
    return np.asarray(d, dtype=float)


def wilcoxon_p(reference, candidate, channels) -> float:
    """One-sided Wilcoxon signed-rank p of the paired per-point held-out losses on ``channels`` (loss drops).

    Examples
    --------
    >>> import types
    >>> ref = types.SimpleNamespace(channel_loss={"a": np.linspace(1.0, 2.0, 20)}, point_loss=np.linspace(1, 2, 20))
    >>> better = types.SimpleNamespace(channel_loss={"a": np.linspace(0.5, 1.0, 20)}, point_loss=np.zeros(20))
    >>> wilcoxon_p(ref, better, ["a"]) < 1e-4, wilcoxon_p(ref, ref, ["a"])
    (True, 1.0)
    """
    d = loss_drops(reference, candidate, channels)
    if np.allclose(d, 0.0) or not np.all(np.isfinite(d)):
        return 1.0
    return float(stats.wilcoxon(d, alternative="greater", zero_method="zsplit").pvalue)


def sign_flip_distribution(d) -> np.ndarray:
    r"""Every sum :math:`\sum_i s_i |d_i|` over the :math:`2^n` sign patterns :math:`s \in \{-1, 1\}^n` (the
    exact null distribution of the sign-flip test, built one point at a time: n doublings).

    Examples
    --------
    >>> sorted(sign_flip_distribution([1.0, -2.0]).tolist())
    [-3.0, -1.0, 1.0, 3.0]
    """
    sums = np.zeros(1)
    for a in np.abs(np.asarray(d, dtype=float)):
        sums = np.concatenate((sums + a, sums - a))
    return sums


def sign_flip_p(reference, candidate, channels) -> float:
    r"""One-sided sign-flip (Fisher-Pitman) permutation p of the paired held-out loss drops d_i on ``channels``.

    Under the null (the candidate predicts no better than its reference) each paired drop is as likely to have
    either sign, so the observed total drop :math:`T = \sum_i d_i` is compared with the totals of every sign
    pattern of the observed magnitudes (Fisher 1935, *The Design of Experiments* §21; Pitman 1937, J. R. Stat.
    Soc. Suppl. 4, 119-130):

    .. math:: p = \frac{\#\{s \in \{-1, 1\}^n : \sum_i s_i |d_i| \ge T\}}{2^n}

    exact for n <= :data:`SIGN_FLIP_EXACT`; above it :data:`SIGN_FLIP_DRAWS` patterns drawn with a fixed seed,
    :math:`p = (1 + \#\{\ge T\}) / (1 + N)` (Phipson & Smyth 2010, Stat. Appl. Genet. Mol. Biol. 9, 39).
    Unlike Wilcoxon's ranks it weighs each point by the size of its drop: with the 7-15 held-out slopes of a rover
    test, one slope where a candidate is worse by a trifle costs Wilcoxon's p the ranks above it (n = 9: p < 0.01
    needs a negative rank sum of 3 or less), whatever the gain elsewhere, while a gain carried by k slopes alone
    still gives :math:`p \gtrsim 2^{-k}`. The smallest p is :math:`2^{-n}`, as for Wilcoxon.

    Examples
    --------
    >>> import types
    >>> ref = types.SimpleNamespace(channel_loss={"a": np.full(9, 4.0)}, point_loss=None)
    >>> cand = types.SimpleNamespace(channel_loss={"a": np.r_[np.full(8, 1.0), 4.5]}, point_loss=None)
    >>> sign_flip_p(ref, cand, ["a"]) == 2 / 2 ** 9      # the observed pattern and the one flipping the 0.5
    True
    >>> float(sign_flip_p(ref, ref, ["a"]))
    1.0
    """
    d = loss_drops(reference, candidate, channels)
    if np.allclose(d, 0.0) or not np.all(np.isfinite(d)):
        return 1.0
    total = float(np.sum(d))
    # a sum equal to T up to rounding counts as reaching it
    tol = 1e-12 * float(np.sum(np.abs(d)))
    if d.size <= SIGN_FLIP_EXACT:
        sums = sign_flip_distribution(d)
        # p = #{sum_i s_i |d_i| >= T} / 2^n
        return float(np.count_nonzero(sums >= total - tol) / sums.size)
    signs = np.random.default_rng(20100).choice([-1.0, 1.0], size=(SIGN_FLIP_DRAWS, d.size))
    hits = np.count_nonzero(signs @ np.abs(d) >= total - tol)
    # p = (1 + #{>= T}) / (1 + N)
    return float((1 + hits) / (1 + SIGN_FLIP_DRAWS))


def paired_p(rule, reference, candidate, channels) -> float:
    """Criterion (b)'s p by the rule's paired test.

    Examples
    --------
    >>> import types
    >>> ref = types.SimpleNamespace(channel_loss={"a": np.full(9, 4.0)}, point_loss=None)
    >>> cand = types.SimpleNamespace(channel_loss={"a": np.r_[np.full(8, 1.0), 4.5]}, point_loss=None)
    >>> paired_p(AcceptanceRule(paired_test="sign_flip"), ref, cand, ["a"]) == 2 / 2 ** 9
    True
    >>> paired_p(AcceptanceRule(), ref, cand, ["a"]) == wilcoxon_p(ref, cand, ["a"])
    True
    """
    test = sign_flip_p if rule.paired_test == "sign_flip" else wilcoxon_p
    return test(reference, candidate, channels)


@dataclasses.dataclass(frozen=True)
class Verdict:
    """The rule applied to one candidate.

    Attributes
    ----------
    accepted : bool
        All four criteria hold.
    reason : str
        The verdict with every number it rests on.
    gain, p_value : float or None
        Held-out gain (a) and the paired test's p (b); None when not cross-validated.
    delta_aic : float
        (c).
    lr : LikelihoodRatio
        (d).
    failed : tuple of str
        The criteria that failed ("a", "b", "c", "d").

    Examples
    --------
    >>> v = Verdict(accepted=False, reason="rejected: (a) gain below 10 %; ...", gain=0.02, p_value=0.3,
    ...             delta_aic=1.0, lr=LikelihoodRatio(1.0, 1, 0.32), failed=("a", "b", "c", "d"))
    >>> v.accepted, v.failed[0]
    (False, 'a')
    """

    accepted: bool
    reason: str
    gain: float | None
    p_value: float | None
    delta_aic: float
    lr: LikelihoodRatio
    failed: tuple


def judge_full_fit(rule: AcceptanceRule, lr: LikelihoodRatio) -> tuple:
    """The criteria (c), (d) that fail on the full-data fits (before any cross-validation).

    Examples
    --------
    >>> judge_full_fit(AcceptanceRule(), LikelihoodRatio(statistic=6.5, dof=1, p_value=0.0108))
    ('d',)
    >>> judge_full_fit(AcceptanceRule(), LikelihoodRatio(statistic=6.7, dof=1, p_value=0.0096))
    ()
    """
    failed = []
    if not delta_aic(lr) < rule.max_delta_aic:
        failed.append("c")
    if not lr.p_value < rule.alpha:
        failed.append("d")
    return tuple(failed)


def judge(rule: AcceptanceRule, reference, candidate, lr: LikelihoodRatio, channels) -> Verdict:
    """All four criteria on a cross-validated candidate against its reference.

    Examples
    --------
    >>> import types
    >>> ref = types.SimpleNamespace(score=1.0, channel_loss={"a": np.linspace(1.0, 2.0, 20)}, point_loss=None)
    >>> cand = types.SimpleNamespace(score=0.5, channel_loss={"a": np.linspace(0.4, 1.0, 20)}, point_loss=None)
    >>> v = judge(AcceptanceRule(), ref, cand, LikelihoodRatio(30.0, 1, 1e-8), ["a"])
    >>> v.accepted, v.failed, v.gain
    (True, (), 0.5)
    """
    gain = held_out_gain(reference, candidate)
    p = paired_p(rule, reference, candidate, channels)
    daic = delta_aic(lr)
    failed = list(judge_full_fit(rule, lr))
    if not gain >= rule.min_gain:
        failed.insert(0, "a")
    if not p < rule.alpha:
        failed.insert(1 if "a" in failed else 0, "b")
    numbers = (f"held-out score {reference.score:.4g} -> {candidate.score:.4g} ({-100 * gain:+.1f} %), "
               f"{rule.test_name} p = {p:.2g}, likelihood ratio {lr.statistic:.3g} "
               f"(chi2_{lr.dof} p = {lr.p_value:.2g}), Delta AIC = {daic:.1f}")
    return Verdict(accepted=not failed, reason=describe(failed, rule) + numbers, gain=gain, p_value=p,
                   delta_aic=daic, lr=lr, failed=tuple(failed))


def describe(failed, rule: AcceptanceRule) -> str:
    """The verdict's words for a list of failed criteria.

    Examples
    --------
    >>> describe([], AcceptanceRule()), describe(["a", "d"], AcceptanceRule())
    ('accepted: ', 'rejected: (a) gain below 10 %, (d) its parameters not significant (LR p >= 0.01); ')
    """
    words = {"a": f"(a) gain below {100 * rule.min_gain:.0f} %",
             "b": f"(b) not significant point by point ({rule.test_name} p >= {rule.alpha})",
             "c": "(c) AIC does not drop",
             "d": f"(d) its parameters not significant (LR p >= {rule.alpha})"}
    if not failed:
        return "accepted: "
    return "rejected: " + ", ".join(words[f] for f in failed) + "; "
