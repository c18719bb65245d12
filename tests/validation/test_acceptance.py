"""The acceptance rule: every threshold pinned by a case on each side of it, the likelihood ratio against an
independent Gaussian likelihood, and its null distribution on data where the null is true."""
import types

import numpy as np
import pytest
from scipy import stats

from validation.acceptance import (AcceptanceRule, LikelihoodRatio, delta_aic, held_out_gain, judge,
                                   judge_full_fit, likelihood_ratio, wilcoxon_p)
from validation.multistart import AGREEMENT, MIN_AGREEING, Convergence


def _cv(score, loss):
    loss = np.asarray(loss, dtype=float)
    return types.SimpleNamespace(score=score, channel_loss={"sinkage": loss}, point_loss=loss)


def _fit(costs, rows):
    return types.SimpleNamespace(channel_cost=dict(costs), channel_rows=dict(rows))


REF = _cv(1.0, np.linspace(1.0, 2.0, 24))
BETTER = _cv(0.5, np.linspace(0.4, 1.1, 24) + 0.05 * np.sin(np.arange(24)))
STRONG_LR = LikelihoodRatio(statistic=40.0, dof=1, p_value=float(stats.chi2.sf(40.0, 1)))


def test_likelihood_ratio_is_twice_the_gaussian_log_likelihood_gain_with_one_variance_per_channel():
    rng = np.random.default_rng(3)
    r_null = {"a": rng.normal(0, 2.0, 30), "b": rng.normal(0, 0.5, 20)}
    r_alt = {"a": 0.7 * r_null["a"], "b": 0.9 * r_null["b"]}

    def loglik(res):
        # the maximised Gaussian log-likelihood of each channel: its own variance S_c / n_c
        return sum(stats.norm.logpdf(r, scale=np.sqrt(np.mean(r ** 2))).sum() for r in res.values())

    null = _fit({c: r @ r for c, r in r_null.items()}, {c: len(r) for c, r in r_null.items()})
    alt = _fit({c: r @ r for c, r in r_alt.items()}, {c: len(r) for c, r in r_alt.items()})
    lr = likelihood_ratio(null, alt, 2)
    assert lr.statistic == pytest.approx(2 * (loglik(r_alt) - loglik(r_null)), rel=1e-10)
    assert lr.p_value == pytest.approx(stats.chi2.sf(lr.statistic, 2), rel=1e-12)
    assert delta_aic(lr) == pytest.approx(-lr.statistic + 4.0)


def test_likelihood_ratio_of_a_useless_parameter_follows_chi2_one():
    # y = noise; null: a constant, alternative: constant + slope (the slope is truly 0): P(p < 0.05) ~ 5 %
    rng = np.random.default_rng(11)
    x = np.linspace(-1.0, 1.0, 30)
    A0, A1 = np.ones((30, 1)), np.column_stack([np.ones(30), x])
    p = []
    for _ in range(2000):
        y = rng.normal(0.0, 1.0, 30)
        s0 = np.sum((y - A0 @ np.linalg.lstsq(A0, y, rcond=None)[0]) ** 2)
        s1 = np.sum((y - A1 @ np.linalg.lstsq(A1, y, rcond=None)[0]) ** 2)
        p.append(likelihood_ratio(_fit({"y": s0}, {"y": 30}), _fit({"y": s1}, {"y": 30}), 1).p_value)
    rate = np.mean(np.asarray(p) < 0.05)
    assert 0.04 < rate < 0.08      # the Gaussian LR is slightly liberal at n = 30 (chi2 is asymptotic)


def test_alpha_of_the_likelihood_ratio_is_pinned_on_both_sides():
    lr = LikelihoodRatio(statistic=7.0, dof=1, p_value=float(stats.chi2.sf(7.0, 1)))
    assert "d" not in judge_full_fit(AcceptanceRule(alpha=lr.p_value * 1.001), lr)
    assert "d" in judge_full_fit(AcceptanceRule(alpha=lr.p_value * 0.999), lr)
    assert "d" in judge_full_fit(AcceptanceRule(alpha=lr.p_value), lr)      # p < alpha, strictly


def test_aic_threshold_is_pinned_on_both_sides():
    # Delta AIC = -Lambda + 2 q: Lambda just above 2 q drops the AIC, just below does not
    below = LikelihoodRatio(statistic=2.0 + 1e-9, dof=1, p_value=1e-9)
    above = LikelihoodRatio(statistic=2.0 - 1e-9, dof=1, p_value=1e-9)
    assert delta_aic(below) < 0 and "c" not in judge_full_fit(AcceptanceRule(), below)
    assert delta_aic(above) > 0 and "c" in judge_full_fit(AcceptanceRule(), above)


def test_min_gain_is_pinned_on_both_sides():
    gain = held_out_gain(REF, BETTER)
    assert gain == pytest.approx(0.5)
    assert judge(AcceptanceRule(min_gain=gain - 1e-9), REF, BETTER, STRONG_LR, ["sinkage"]).accepted
    v = judge(AcceptanceRule(min_gain=gain + 1e-9), REF, BETTER, STRONG_LR, ["sinkage"])
    assert not v.accepted and v.failed == ("a",) and "(a) gain below" in v.reason


def test_alpha_of_the_wilcoxon_test_is_pinned_on_both_sides():
    p = wilcoxon_p(REF, BETTER, ["sinkage"])
    assert 0 < p < 1e-3
    lr = LikelihoodRatio(statistic=100.0, dof=1, p_value=1e-20)
    assert judge(AcceptanceRule(alpha=p * 1.001), REF, BETTER, lr, ["sinkage"]).accepted
    v = judge(AcceptanceRule(alpha=p * 0.999), REF, BETTER, lr, ["sinkage"])
    assert not v.accepted and v.failed == ("b",)


def test_every_failed_criterion_is_named():
    worse = _cv(1.2, np.linspace(1.2, 2.4, 24))
    v = judge(AcceptanceRule(), REF, worse, LikelihoodRatio(statistic=0.5, dof=1, p_value=0.48), ["sinkage"])
    assert v.failed == ("a", "b", "c", "d")
    assert all(f"({k})" in v.reason for k in "abcd")


def test_start_agreement_of_one_percent_is_pinned_on_both_sides():
    inside = Convergence(labels=("a", "b"), costs=(10.0, 10.0 * (1 + AGREEMENT) - 1e-9), nfev=(1, 1),
                         converged=(True, True), best=0)
    outside = Convergence(labels=("a", "b"), costs=(10.0, 10.0 * (1 + AGREEMENT) + 1e-9), nfev=(1, 1),
                          converged=(True, True), best=0)
    assert inside.n_agree == 2 and outside.n_agree == 1


def test_fewer_than_two_agreeing_starts_is_flagged_and_two_are_not():
    assert MIN_AGREEING == 2
    one = Convergence(labels=("a", "b", "c"), costs=(1.0, 2.0, 3.0), nfev=(1, 1, 1), converged=(True,) * 3, best=0)
    two = Convergence(labels=("a", "b", "c"), costs=(1.0, 1.0, 3.0), nfev=(1, 1, 1), converged=(True,) * 3, best=0)
    assert one.flagged and one.n_agree == 1
    assert not two.flagged and two.n_agree == 2


def test_score_test_finds_a_missing_slope_and_ignores_what_the_model_absorbs():
    from validation.score_test import score_test

    rng = np.random.default_rng(1)
    x = np.linspace(-1.0, 1.0, 50)
    noise = 0.1 * rng.standard_normal(50)
    A = np.ones((50, 1))                            # the current model: a constant
    # the residual holds a slope: LM is n R^2 of the residual on the (projected) slope column
    r = noise - 0.05 * x
    lm = score_test(r, A, -x[:, None], [50])
    rc = r - r.mean()
    xc = x - x.mean()
    r2 = (rc @ xc) ** 2 / ((xc @ xc) * (rc @ rc))
    assert lm.statistic == pytest.approx(50 * r2 * (rc @ rc) / (r @ r), rel=1e-9)
    assert score_test(noise + 0.3, A, -np.ones((50, 1)), [50]).statistic < 1e-9


# --- the sign-flip test of criterion (b) (the rover loop's) ---------------------------------------------------

from hypothesis import given, settings, strategies as st  # noqa: E402

from validation import acceptance  # noqa: E402
from validation.acceptance import sign_flip_p  # noqa: E402


def _pair(drops):
    """A reference and a candidate whose per-point loss drops are ``drops``."""
    drops = np.asarray(drops, dtype=float)
    ref, cand = np.full(drops.size, 25.0), 25.0 - drops
    return _cv(float(ref.mean()), ref), _cv(float(cand.mean()), cand)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-5.0, 5.0, allow_nan=False), min_size=1, max_size=10))
def test_sign_flip_p_is_the_share_of_sign_patterns_reaching_the_observed_drop(drops):
    import itertools

    ref, cand = _pair(drops)
    d = ref.channel_loss["sinkage"] - cand.channel_loss["sinkage"]   # the drops as the rule sees them
    if np.allclose(d, 0.0):
        assert sign_flip_p(ref, cand, ["sinkage"]) == 1.0
        return
    total, tol = d.sum(), 1e-9 * np.abs(d).sum()
    # independent: every sign pattern, one by one
    hits = sum(np.dot(s, np.abs(d)) >= total - tol for s in itertools.product((-1.0, 1.0), repeat=d.size))
    assert sign_flip_p(ref, cand, ["sinkage"]) == pytest.approx(hits / 2 ** d.size, abs=1e-12)


def test_sign_flip_p_drawn_above_the_exact_size_agrees_with_the_exact_distribution(monkeypatch):
    rng = np.random.default_rng(5)
    drops = rng.normal(0.4, 1.0, 21)
    ref, cand = _pair(drops)
    drawn = sign_flip_p(ref, cand, ["sinkage"])                       # 21 points > SIGN_FLIP_EXACT: drawn
    monkeypatch.setattr(acceptance, "SIGN_FLIP_EXACT", 21)
    exact = sign_flip_p(ref, cand, ["sinkage"])
    n = acceptance.SIGN_FLIP_DRAWS
    assert 0.01 < exact < 0.5
    assert abs(drawn - exact) < 4 * np.sqrt(exact * (1 - exact) / n) + 1 / n


def test_sign_flip_p_under_the_null_is_uniform_at_most():
    # symmetric drops (no candidate is better): P(p <= 0.05) <= 0.05 (an exact, discrete test)
    rng = np.random.default_rng(8)
    p = np.array([sign_flip_p(*_pair(rng.normal(0.0, 1.0, 9)), ["sinkage"]) for _ in range(1500)])
    assert 0.03 < np.mean(p <= 0.05) <= 0.055
    assert 0.005 <= np.mean(p <= 0.01) <= 0.016


def test_alpha_of_the_sign_flip_test_is_pinned_on_both_sides():
    p = sign_flip_p(REF, BETTER, ["sinkage"])
    assert 0 < p < 1e-3
    lr = LikelihoodRatio(statistic=100.0, dof=1, p_value=1e-20)
    assert judge(AcceptanceRule(alpha=p * 1.001, paired_test="sign_flip"), REF, BETTER, lr, ["sinkage"]).accepted
    v = judge(AcceptanceRule(alpha=p * 0.999, paired_test="sign_flip"), REF, BETTER, lr, ["sinkage"])
    assert not v.accepted and v.failed == ("b",) and "sign-flip p" in v.reason


def test_nine_slopes_one_worse_by_a_trifle_pass_the_sign_flip_test_not_wilcoxon():
    # five held-out slopes gain 8-40, three gain about 1, one loses 1.5 (rank 4 of 9): Wilcoxon counts the negative
    # rank sum 4, p = 7 / 512; the sign patterns reaching the observed total drop are the observed one, the one
    # flipping the loss, and the three flipping the loss with one of the small gains (each pair of small gains
    # outweighs the loss): p = 5 / 512
    ref, cand = _pair([40.0, 25.0, 18.0, 12.0, 8.0, 1.0, 1.2, 1.4, -1.5])
    assert wilcoxon_p(ref, cand, ["sinkage"]) == pytest.approx(7 / 512)
    assert sign_flip_p(ref, cand, ["sinkage"]) == pytest.approx(5 / 512)
    lr = LikelihoodRatio(statistic=100.0, dof=1, p_value=1e-20)
    assert wilcoxon_p(ref, cand, ["sinkage"]) > 0.01
    assert sign_flip_p(ref, cand, ["sinkage"]) < 0.01
    assert not judge(AcceptanceRule(), ref, cand, lr, ["sinkage"]).accepted
    assert judge(AcceptanceRule(paired_test="sign_flip"), ref, cand, lr, ["sinkage"]).accepted


def test_a_gain_carried_by_two_slopes_fails_the_sign_flip_test():
    # two slopes gain a lot, seven are noise of either sign: the gain is the two slopes', not the model's
    ref, cand = _pair([20.0, 15.0, 0.3, -0.2, 0.1, -0.4, 0.2, -0.1, 0.05])
    assert held_out_gain(ref, cand) > AcceptanceRule().min_gain           # (a) holds: 15.5 %
    assert sign_flip_p(ref, cand, ["sinkage"]) > 0.1                  # about 2^-2 times the noise part's share
    v = judge(AcceptanceRule(paired_test="sign_flip"), ref, cand, STRONG_LR, ["sinkage"])
    assert not v.accepted and v.failed == ("b",)
