"""The rover-level loop: its model against the quasi-static prediction it wraps, its rule (validation.acceptance's,
pinned on both sides of each threshold with stand-in fits), its refusals, and two real runs on synthetic data made
by the rover model itself (a hidden slip-sinkage exponent is named; data from the baseline get nothing).

Multi-seed robustness (detection and spurious rates) is measured in benchmarks/bench_rover_loop.py, not here.
"""
import contextlib
import io
import json
import math
import types

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

import terra
import validation.acceptance as acceptance
import validation.rover_indication as rover_indication
import validation.rover_loop as rover_loop
import validation.rover_loop_report as rover_loop_report
from rovers.cli import main
from rovers.quasi_static import QuasiStaticOptions, QuasiStaticRover
from validation.acceptance import sign_flip_p
from validation.fitting import Fit
from validation.multistart import Convergence
from validation.rover_level import chassis_pitch, predict_rover_slip
from validation.rover_level_scarecrow import scarecrow_data
from validation.rover_loop import HeldOut, min_held_out, noise_estimate, rover_loop_setup, run_rover_loop
from validation.rover_loop_model import RoverSlipModel, linear_pitch, rover_model
from validation.rover_loop_report import write_rover_loop_report
from validation.rover_measured import RoverLevelData, write_rover_level_csv
from validation.rover_synthetic import synthetic_rover_data

G = 9.81
SOIL = terra.soils.get("dry_sand").replace(phi=0.55, K=0.02)
SLOPES_DEG = np.arange(2.0, 16.0)        # 14 slopes: 7 held out, the fewest a Wilcoxon test at 0.01 can use


def _data(n, rover="scarecrow"):
    slope = np.radians(np.linspace(2.0, 15.0, n))
    return RoverLevelData("demo", rover, G, None, {"slope": slope, "slip": 0.1 + slope}, {"soil": "dry_sand"}, {})


# --- the model: the quasi-static prediction it wraps, with each effect through an independent path -------------

def test_model_is_the_quasi_static_prediction_with_each_effect():
    sc = rover_model("scarecrow", G)
    a = np.radians([4.0, 9.0, 13.0])
    m = RoverSlipModel("scarecrow", SOIL, G)

    def direct(options, soil=SOIL, slopes=a):
        return predict_rover_slip(sc, soil, G, 0.05, slopes, options, slope_is_pitch=True,
                                  model=QuasiStaticRover.of(sc, options), with_limit=False, pitch_steps=1,
                                  pitch_of=linear_pitch("scarecrow", G)).slip

    base = m.predict(m.start_values(), {"slope": a})["slip"]
    np.testing.assert_allclose(base, direct(QuasiStaticOptions(False, False)), rtol=1e-12)
    # grousers h_g = 7.5 mm: the rover's own grousered wheel (its description's 24 x 7.5 mm)
    g = m.with_effect("grousers")
    got = g.predict(dict(g.start_values(), h_g=0.0075), {"slope": a})["slip"]
    np.testing.assert_allclose(got, direct(QuasiStaticOptions(True, False)), rtol=1e-12)
    s = m.with_effect("slip_sinkage")
    got = s.predict(dict(s.start_values(), n_1=0.3), {"slope": a})["slip"]
    np.testing.assert_allclose(got, direct(QuasiStaticOptions(False, False, slip_sinkage=0.3)), rtol=1e-12)
    mp = m.with_effect("multipass")
    np.testing.assert_allclose(mp.predict(mp.start_values(), {"slope": a})["slip"],
                               direct(QuasiStaticOptions(False, True)), rtol=1e-12)
    # phi(vartheta) = phi + d_phi vartheta: each slope on its own soil
    d = m.with_effect("phi_slope")
    got = d.predict(dict(d.start_values(), d_phi=0.5), {"slope": a})["slip"]
    one = [direct(QuasiStaticOptions(False, False), SOIL.replace(phi=SOIL.phi + 0.5 * x), [x])[0] for x in a]
    np.testing.assert_allclose(got, one, rtol=1e-12)
    # d_phi > 0 raises phi on every slope > 0: the slip falls at each
    assert np.all(np.diff(base) > 0) and np.all(got < base)


def test_linear_pitch_is_the_exact_pitch_to_first_order():
    sc = rover_model("scarecrow", G)
    lin = linear_pitch("scarecrow", G)
    depths = 0.03 + 0.02 * np.random.default_rng(3).random((40, 6))     # depth differences up to 20 mm
    exact = chassis_pitch(sc, depths)
    err = np.abs(lin(depths) - exact)
    # second order in the differences: 1e-3 deg at 20 mm against pitches of a few tenths of a degree
    assert np.degrees(err.max()) < 2e-3 and np.degrees(np.abs(exact).max()) > 0.2
    # halving the differences quarters the error (a first-order expansion)
    half = 0.04 + 0.5 * (depths - 0.04)
    assert np.abs(lin(half) - chassis_pitch(sc, half)).max() < 0.3 * err.max()
    # the loop's model with it against the exact pitch: slips within 1e-4
    m = RoverSlipModel("scarecrow", SOIL, G)
    a = np.radians([4.0, 9.0, 13.0])
    exact_slip = predict_rover_slip(sc, SOIL, G, 0.05, a, QuasiStaticOptions(False, False), slope_is_pitch=True,
                                    with_limit=False, pitch_steps=1).slip
    assert np.abs(m.predict(m.start_values(), {"slope": a})["slip"] - exact_slip).max() < 1e-4


def test_one_pitch_step_is_close_to_the_converged_pitch():
    sc = rover_model("scarecrow", G)
    o = QuasiStaticOptions(False, False)
    a = np.radians(np.arange(4.0, 15.0))
    full = predict_rover_slip(sc, SOIL, G, 0.05, a, o, slope_is_pitch=True, with_limit=False)
    one = predict_rover_slip(sc, SOIL, G, 0.05, a, o, slope_is_pitch=True, with_limit=False, pitch_steps=1)
    assert np.nanmax(np.abs(one.slip - full.slip)) < 1e-3
    assert np.nanmax(np.abs(one.slip - full.slip)) > 0.0       # one step is not the converged answer
    with pytest.raises(ValueError, match="pitch_steps"):
        predict_rover_slip(sc, SOIL, G, 0.05, a, o, slope_is_pitch=True, pitch_steps=0)


# --- the split and the refusals -------------------------------------------------------------------------------

@pytest.mark.parametrize("alpha", [0.01, 0.05, 0.2])
def test_min_held_out_is_the_floor_of_both_paired_tests(alpha):
    n = min_held_out(alpha)
    # scipy's exact one-sided signed-rank p of n pairs all improved is 2^-n: below alpha at n, not at n - 1
    assert stats.wilcoxon(np.arange(1.0, n + 1), alternative="greater").pvalue < alpha
    assert stats.wilcoxon(np.arange(1.0, n), alternative="greater").pvalue >= alpha
    # the sign-flip test's too: only the observed pattern of n improvements reaches their total
    for k, below in ((n, True), (n - 1, False)):
        ref = types.SimpleNamespace(channel_loss={"slip": np.full(k, 9.0)}, point_loss=None)
        cand = types.SimpleNamespace(channel_loss={"slip": 9.0 - np.arange(1.0, k + 1)}, point_loss=None)
        assert (sign_flip_p(ref, cand, ["slip"]) < alpha) is below


def test_setup_holds_out_interior_slopes_in_interleaved_folds_and_refuses_too_few():
    s = rover_loop_setup(_data(14))
    # interior row k held out in fold (k - 1) mod 5; the lowest and highest slope in every training set
    assert [f.tolist() for f in s.folds] == [[1, 6, 11], [2, 7, 12], [3, 8], [4, 9], [5, 10]]
    assert s.held.tolist() == list(range(1, 13))
    for k in range(5):
        assert set(s.train(k)) | set(s.folds[k]) == set(range(14)) and {0, 13} <= set(s.train(k))
    assert np.all(np.diff(s.columns["slope"]) > 0)
    # at alpha 0.01 a Wilcoxon test needs 7 held-out slopes: 9 slopes (7 interior) suffice, 8 do not
    assert rover_loop_setup(_data(9)).held.size == 7
    with pytest.raises(ValueError, match="8 slopes are too few for 5-fold.*at least 9 slopes"):
        rover_loop_setup(_data(8))
    u = rover_loop_setup(_data(14), held_out="upper_half")
    assert u.train(0).tolist() == list(range(7)) and u.held.tolist() == list(range(7, 14))
    assert rover_loop_setup(_data(13), held_out="upper_half").held.size == 7   # the upper half of an odd count
    with pytest.raises(ValueError, match="12 slopes are too few for the upper half.*at least 13 slopes"):
        rover_loop_setup(_data(12), held_out="upper_half")
    with pytest.raises(ValueError, match="held_out = 'random' must be one of kfold, upper_half"):
        rover_loop_setup(_data(14), held_out="random")
    with pytest.raises(ValueError, match=r"folds = 1 must be a whole number in \[2, 20\]"):
        rover_loop_setup(_data(14), folds=1)
    # criterion (b) by the sign-flip test unless asked otherwise; an unknown test refused before any fit
    assert s.rule.paired_test == "sign_flip" and rover_loop_setup(_data(14), paired_test="wilcoxon").rule.paired_test \
        == "wilcoxon"
    with pytest.raises(ValueError, match="paired_test = 't' must be one of wilcoxon, sign_flip"):
        rover_loop_setup(_data(14), paired_test="t")
    with pytest.raises(ValueError, match="rover 'curiosity' is not a shipped rover"):
        rover_loop_setup(_data(14, rover="curiosity"))
    with pytest.raises(ValueError, match="this file is sinkage_vs_slip"):
        rover_loop_setup(scarecrow_data()[1])
    with pytest.raises(ValueError, match="max_effects"):
        rover_loop_setup(_data(14), max_effects=-1)
    with pytest.raises(ValueError, match="unknown or repeated"):
        rover_loop_setup(_data(14), candidates=("grousers", "bulldozing"))
    d = _data(14)
    d.columns["slope"][3] = d.columns["slope"][4]
    with pytest.raises(ValueError, match="repeated slopes"):
        rover_loop_setup(d)


def test_cli_refuses_single_wheel_options_before_any_work(tmp_path):
    path = tmp_path / "rover.csv"
    write_rover_level_csv(_data(14), path)
    for extra, word in ((["--folds", "1"], "folds = 1"), (["--plates", "pavlov"], "--plates"),
                        (["--fit", "phi"], "--fit"), (["--soil", "moon_dust"], "moon_dust")):
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            code = main(["loop", str(path), "--out", str(tmp_path / "out")] + extra)
        assert code == 2 and word in err.getvalue()
        assert not (tmp_path / "out").exists()


# --- the sinkage channel and its weight --------------------------------------------------------------------

@settings(max_examples=30, deadline=None)
@given(sigma=st.floats(1e-4, 0.1), slope=st.floats(-5.0, 5.0), seed=st.integers(0, 2 ** 16))
def test_noise_estimate_recovers_the_noise_of_a_line(sigma, slope, seed):
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(0.0, 1.0, 2000))
    y = 0.2 + slope * x + sigma * rng.standard_normal(x.size)
    # Gasser et al. 1986: unbiased on a line; 2000 points give the standard deviation to a few per cent
    assert abs(noise_estimate(x, y) / sigma - 1.0) < 0.08


def test_noise_estimate_is_exact_on_a_line_and_sees_curvature():
    x = np.array([0.0, 0.1, 0.35, 0.5, 0.9, 1.0])
    assert noise_estimate(x, 3.0 - 2.0 * x) < 1e-15
    assert noise_estimate(x, x ** 2) > 1e-3          # the bias: curvature between neighbours


def test_a_sinkage_column_adds_the_channel_weighed_by_the_noise_ratio_and_fits_k_phi():
    slopes = np.linspace(2.0, 14.0, 13)
    d = synthetic_rover_data("scarecrow", SOIL, G, slopes, {}, noise=0.005, seed=4, sinkage_noise=0.002)
    s = rover_loop_setup(d)
    assert s.channels == ("slip", "sinkage")
    ratio = noise_estimate(s.columns["slope"], s.columns["sinkage"]) / noise_estimate(s.columns["slope"],
                                                                                       s.columns["slip"])
    assert s.scales["slip"] == 0.01 and abs(s.scales["sinkage"] / (0.01 * ratio) - 1.0) < 1e-12
    # the ratio is near the true 0.002 / 0.005 (the estimator's curvature bias aside)
    assert 0.2 < ratio < 0.8
    m = RoverSlipModel("scarecrow", SOIL, G, fit_k_phi=True)
    assert [p.name for p in m.parameters] == ["phi", "K", "k_phi"] and m.dof == 3
    # k_phi sets the sinkage's level: a softer soil sinks deeper at the same slope
    base = m.predict(m.start_values(), {"slope": np.radians([6.0])})["sinkage"]
    soft = m.predict(dict(m.start_values(), k_phi=0.5 * SOIL.k_phi), {"slope": np.radians([6.0])})["sinkage"]
    assert soft[0] > 1.1 * base[0]
    # no sinkage column, or a sinkage on a straight line (no noise to weigh it by)
    assert rover_loop_setup(synthetic_rover_data("scarecrow", SOIL, G, slopes, {}, noise=0.005)).channels == ("slip",)
    with pytest.raises(ValueError, match=r"sinkage_noise = 0.1 m must lie in \[0, 0.05\] m"):
        synthetic_rover_data("scarecrow", SOIL, G, slopes, {}, noise=0.005, sinkage_noise=0.1)
    d.columns["sinkage"] = 0.02 + 0.001 * d.columns["slope"]
    with pytest.raises(ValueError, match="noise of the sinkage .* must be > 0"):
        rover_loop_setup(d)


# --- the rule: validation.acceptance's, pinned with stand-in fits ---------------------------------------------

def test_the_rover_loop_uses_validation_acceptance():
    assert rover_loop.judge is acceptance.judge and rover_loop.likelihood_ratio is acceptance.likelihood_ratio
    assert rover_loop.judge_full_fit is acceptance.judge_full_fit


class _Stand:
    """Stand-in fits and held-out losses: cost of each (model, rows, first start) and losses of each model."""

    def __init__(self, costs, losses):
        self.costs, self.losses, self.calls = costs, losses, []

    def fit_many(self, jobs, executor=None):
        out = []
        for job in jobs:
            n = len(job.columns["slip"])
            label = job.starts[0][0]
            key = (job.model.name, "all" if n == 18 else "lower", "nested" if label == "candidate's optimum" else "")
            cost = self.costs.get(key, self.costs.get(key[:2] + ("",), 10.0))
            self.calls.append(key)
            values = {p.name: p.from_unit(float(u)) for p, u in zip(job.model.parameters, job.starts[0][1])}
            out.append(Fit(values=values, stderr={p.name: 0.01 for p in job.model.parameters},
                           correlation=np.eye(len(values)), cost=cost, n_residuals=n, success=True, message="",
                           poorly_identified=(), channel_cost={"slip": cost}, channel_rows={"slip": n}, nfev=1,
                           convergence=Convergence(("declared", "sobol 0"), (cost, cost), (1, 1), (True, True), 0)))
        return out

    def held_out(self, setup, model, fits):
        losses = np.asarray(self.losses[model.name], dtype=float)
        assert losses.size == setup.held.size == 16          # the 16 interior slopes of the Scarecrow file
        return HeldOut(tuple(fits), setup.held, {"slip": np.zeros(16)}, {"slip": losses}, setup.scales)


def _run(monkeypatch, costs, losses, candidates=("slip_sinkage",), max_effects=1):
    stand = _Stand(costs, losses)
    monkeypatch.setattr(rover_loop, "fit_many", stand.fit_many)
    monkeypatch.setattr(rover_loop, "_held_out", stand.held_out)
    return run_rover_loop(scarecrow_data()[0], max_effects=max_effects, candidates=candidates), stand


def _cost_for(lam, base=100.0, n=18):
    # Lambda = n ln(S_ref / S_cand)
    return base * math.exp(-lam / n)


@pytest.mark.parametrize("lam, accepted", [(6.7, True), (6.5, False)])   # chi2_1 p = 0.0096 / 0.0108
def test_likelihood_ratio_threshold(monkeypatch, lam, accepted):
    costs = {("baseline", "all", ""): 100.0, ("baseline", "lower", ""): 50.0,
             ("baseline + slip_sinkage", "all", ""): _cost_for(lam), ("baseline + slip_sinkage", "lower", ""): 40.0}
    r, _ = _run(monkeypatch, costs, {"baseline": np.ones(16), "baseline + slip_sinkage": np.full(16, 0.5)})
    t = r.steps[0].trials[0]
    assert t.accepted is accepted and r.effects_added == (("slip_sinkage",) if accepted else ())
    assert (t.stage == "held out") is accepted     # failing (d) on the full-data fits: not held out


@pytest.mark.parametrize("ratio, accepted", [(0.89, True), (0.91, False)])   # held-out gain 0.11 / 0.09
def test_held_out_gain_threshold(monkeypatch, ratio, accepted):
    costs = {("baseline", "all", ""): 100.0, ("baseline", "lower", ""): 50.0,
             ("baseline + slip_sinkage", "all", ""): _cost_for(30.0), ("baseline + slip_sinkage", "lower", ""): 40.0}
    r, _ = _run(monkeypatch, costs, {"baseline": np.ones(16), "baseline + slip_sinkage": np.full(16, ratio)})
    t = r.steps[0].trials[0]
    assert t.stage == "held out" and t.accepted is accepted
    assert abs(t.gain - (1.0 - ratio)) < 1e-12 and t.verdict.p_value < 0.01


def test_paired_test_refuses_a_gain_carried_by_one_slope(monkeypatch):
    costs = {("baseline", "all", ""): 100.0, ("baseline", "lower", ""): 50.0,
             ("baseline + slip_sinkage", "all", ""): _cost_for(30.0), ("baseline + slip_sinkage", "lower", ""): 40.0}
    # a large gain carried by one slope: the paired test (15 of 16 slopes worse) refuses it
    cand = np.r_[np.full(15, 1.05), 0.0]
    r, _ = _run(monkeypatch, costs, {"baseline": np.r_[np.ones(15), 9.0], "baseline + slip_sinkage": cand})
    t = r.steps[0].trials[0]
    assert t.verdict.gain > 0.1 and t.verdict.p_value >= 0.01 and not t.accepted and "b" in t.verdict.failed


@pytest.mark.parametrize("paired_test, accepted", [("sign_flip", True), ("wilcoxon", False)])
def test_two_slopes_slightly_worse_pass_the_sign_flip_test_not_wilcoxon(monkeypatch, paired_test, accepted):
    # 14 held-out slopes halve their loss, the two worse by a little more than that are Wilcoxon's top ranks:
    # sign-flip p = 137 / 2^16 = 0.0021 (the patterns whose flipped drops sum to <= 0), Wilcoxon p = 0.019
    costs = {("baseline", "all", ""): 100.0, ("baseline", "lower", ""): 50.0,
             ("baseline + slip_sinkage", "all", ""): _cost_for(30.0), ("baseline + slip_sinkage", "lower", ""): 40.0}
    cand = np.r_[np.full(14, 0.5), 1.55, 1.6]
    stand = _Stand(costs, {"baseline": np.ones(16), "baseline + slip_sinkage": cand})
    monkeypatch.setattr(rover_loop, "fit_many", stand.fit_many)
    monkeypatch.setattr(rover_loop, "_held_out", stand.held_out)
    r = run_rover_loop(scarecrow_data()[0], max_effects=1, candidates=("slip_sinkage",), paired_test=paired_test)
    t = r.steps[0].trials[0]
    assert t.accepted is accepted and t.verdict.gain > 0.1
    assert t.verdict.p_value == pytest.approx(137 / 2 ** 16 if accepted else 0.01887, rel=1e-3)
    assert ("b" in t.verdict.failed) is not accepted


def test_reference_is_the_nested_refit_when_it_is_better(monkeypatch):
    # against the current fit (100) Lambda = 6.7 passes; the current model refitted from the candidate's optimum
    # reaches 90: Lambda = 18 ln(90 / 68.9) = 4.8, p 0.03: the gain was the optimizer's
    costs = {("baseline", "all", ""): 100.0, ("baseline", "all", "nested"): 90.0, ("baseline", "lower", ""): 50.0,
             ("baseline + slip_sinkage", "all", ""): _cost_for(6.7), ("baseline + slip_sinkage", "lower", ""): 40.0}
    r, stand = _run(monkeypatch, costs, {"baseline": np.ones(16), "baseline + slip_sinkage": np.full(16, 0.5)})
    t = r.steps[0].trials[0]
    assert ("baseline", "all", "nested") in stand.calls
    assert t.reference_label == "refit from the candidate's optimum" and not t.accepted
    assert abs(t.lr.statistic - 18 * math.log(90.0 / _cost_for(6.7))) < 1e-9


def test_greedy_adds_the_largest_gain_then_tries_the_rest(monkeypatch, tmp_path):
    costs = {("baseline", "all", ""): 100.0, ("baseline", "lower", ""): 50.0,
             ("baseline + slip_sinkage", "all", ""): _cost_for(30.0),
             ("baseline + grousers", "all", ""): _cost_for(30.0),
             ("baseline + slip_sinkage + grousers", "all", ""): _cost_for(2.0, _cost_for(30.0))}
    losses = {"baseline": np.ones(16), "baseline + slip_sinkage": np.full(16, 0.5),
              "baseline + grousers": np.full(16, 0.7), "baseline + slip_sinkage + grousers": np.full(16, 0.45)}
    r, _ = _run(monkeypatch, costs, losses, candidates=("grousers", "slip_sinkage"), max_effects=2)
    assert [s.added for s in r.steps] == ["slip_sinkage", None]
    assert [t.effect for t in r.steps[1].trials] == ["grousers"] and not r.steps[1].trials[0].accepted
    assert r.effects_added == ("slip_sinkage",) and r.final_held_out.score == 0.5
    # the outputs: strict JSON, every null with its reason, the report's table (a coarse curve: speed only)
    monkeypatch.setattr(rover_loop_report, "CURVE_POINTS", 6)
    paths = write_rover_loop_report(r, tmp_path)
    text = open(paths["loop.json"], encoding="utf-8").read()
    doc = json.loads(text)
    assert "NaN" not in text and doc["effects_added"] == ["slip_sinkage"] and doc["steps"][1]["added"] is None
    assert doc["null_reasons"]["steps[1].added"].startswith("no candidate passed")
    assert doc["steps"][1]["trials"][0]["held_out_gain"] is None
    assert "not held out" in doc["null_reasons"]["steps[1].trials[0].held_out_gain"]
    # grousers failed (c) and (d) at the last step: nothing indicated
    assert doc["indicated"] is None and doc["null_reasons"]["indicated"].startswith("no candidate of the last step")
    html = open(paths["report.html"], encoding="utf-8").read()
    assert "<img" in html and "slip_sinkage" in html and "sign-flip p" in html
    # the diagnosis of the held-out residuals (the stand-in predicts 0: the residual is the measured slip, which
    # grows with the slope): baseline and final, in loop.json and the report
    assert [(d["channel"], d["covariate"]) for d in doc["diagnosis"]] == [("slip", "constant"), ("slip", "slope")]
    assert all(d["structured"] for d in doc["diagnosis"])
    assert doc["unexplained"][0]["covariate"] in ("constant", "slope")
    assert "Diagnosis of the baseline&#x27;s held-out residuals" in html and "Diagnosis of the final model" in html
    # 18 slopes: the verdicts carry the caveat on their power, in the JSON and in the report
    assert doc["power_note"].startswith("18 slopes: a candidate not accepted is not shown absent")
    assert "Note: 18 slopes" in html


_FULL = {("baseline", "all", ""): 100.0, ("baseline", "lower", ""): 50.0,
         ("baseline + slip_sinkage", "all", ""): _cost_for(30.0), ("baseline + slip_sinkage", "lower", ""): 40.0,
         ("baseline + grousers", "all", ""): _cost_for(20.0), ("baseline + grousers", "lower", ""): 40.0}


@pytest.mark.parametrize("carried, indicated", [(9.0, True), (1.2, False)])   # held-out gain 0.60 / 0.036
def test_a_gain_carried_by_three_slopes_is_indicated_not_added(monkeypatch, tmp_path, carried, indicated):
    # three of 16 held-out slopes carry the drop: sign-flip p = 1/8 fails (b); with gain 0.60 the candidate
    # fails (b) alone (indicated), with 0.036 it fails (a) as well (not indicated)
    base = np.r_[np.ones(13), np.full(3, carried)]
    r, _ = _run(monkeypatch, _FULL, {"baseline": base, "baseline + slip_sinkage": np.ones(16)})
    t = r.steps[0].trials[0]
    assert r.effects_added == () and t.verdict.p_value == pytest.approx(1 / 8)
    assert t.verdict.failed == (("b",) if indicated else ("a", "b"))
    ind = rover_indication.indication(r)
    assert (ind is not None) is indicated
    monkeypatch.setattr(rover_loop_report, "CURVE_POINTS", 6)
    paths = write_rover_loop_report(r, tmp_path)
    doc = json.loads(open(paths["loop.json"], encoding="utf-8").read())
    html = open(paths["report.html"], encoding="utf-8").read()
    if indicated:
        assert ind.effect == "slip_sinkage" and ind.gain == pytest.approx(0.6) and ind.n_slopes == 18
        assert doc["indicated"]["effect"] == "slip_sinkage" and doc["indicated"]["paired_p"] == pytest.approx(0.125)
        assert "Indicated, not established: slip_sinkage" in html
        assert "indicated, not established (fails (b) alone); rejected: (b)" in html
        # its curve beside the baseline's (the candidate's full-data fit, not added to the final model)
        assert len(doc["curves"]["indicated_slip"]) == 6
        assert doc["curves"]["final_slip"] == doc["curves"]["baseline_slip"]
        assert "the indicated slip_sinkage, not added" in html
    else:
        assert doc["indicated"] is None and "indicated" in doc["null_reasons"]
        assert "not established" not in html and "indicated_slip" not in doc["curves"]


def test_the_indicated_effect_is_the_largest_gain_failing_b_alone(monkeypatch):
    losses = {"baseline": np.r_[np.ones(13), np.full(3, 9.0)],
              "baseline + slip_sinkage": np.ones(16), "baseline + grousers": np.r_[np.ones(13), np.full(3, 5.0)]}
    r, _ = _run(monkeypatch, _FULL, losses, candidates=("grousers", "slip_sinkage"))
    ind = rover_indication.indication(r)
    assert r.effects_added == () and ind.effect == "slip_sinkage" and ind.others == ("grousers",)
    assert ind.lr_p == pytest.approx(stats.chi2.sf(30.0, 1), rel=1e-9)


def test_an_accepted_effect_leaves_nothing_indicated(monkeypatch):
    r, _ = _run(monkeypatch, _FULL, {"baseline": np.ones(16), "baseline + slip_sinkage": np.full(16, 0.5)})
    assert r.effects_added == ("slip_sinkage",) and rover_indication.indication(r) is None
    assert rover_indication.no_indication_reason(r).startswith("the last step added an effect")


def test_the_diagnosis_is_validation_diagnosis_on_the_held_out_residuals_at_the_rules_alpha():
    from validation.diagnosis import diagnose
    from validation.rover_diagnosis import held_out_residuals, rover_diagnosis
    s = rover_loop_setup(scarecrow_data()[0])
    rng = np.random.default_rng(4)
    slip = s.columns["slip"][s.held]
    # a held-out prediction off by a trend in the slope plus noise: e = measured - predicted
    ho = HeldOut((None,), s.held, {"slip": slip - 0.004 * np.linspace(-1, 1, 16) ** 2
                                   - 0.003 * rng.standard_normal(16)}, {"slip": np.ones(16)}, s.scales)
    e = held_out_residuals(s, ho)["slip"]
    assert np.allclose(e, slip - ho.predicted["slip"], rtol=0, atol=1e-15)
    tests = rover_diagnosis(s, ho)
    direct = diagnose({"slip": e}, {"slope": s.columns["slope"][s.held]}, 0.01)
    assert [(t.covariate, t.p_adjusted) for t in tests] == [(t.covariate, t.p_adjusted) for t in direct]
    # the rule's alpha is the diagnosis's: an adjusted p between two alphas flips the verdict
    p = next(t.p_adjusted for t in tests if t.covariate == "slope")
    above, below = (rover_loop_setup(scarecrow_data()[0], alpha=a) for a in (min(0.5, 1.5 * p), 0.5 * p))
    assert next(t for t in rover_diagnosis(above, ho) if t.covariate == "slope").structured
    assert not next(t for t in rover_diagnosis(below, ho) if t.covariate == "slope").structured


def test_the_power_note_threshold_is_pinned_on_both_sides():
    assert rover_loop.POWER_SLOPES == 25
    assert rover_loop.power_note(24).startswith("24 slopes") and rover_loop.power_note(25) is None


# --- real runs on the rover model's own data ------------------------------------------------------------------

@pytest.mark.slow
def test_hidden_slip_sinkage_is_named_and_cuts_the_held_out_error():
    # slip and sinkage at 13 slopes to slip 0.45, Ding's n_1 = 0.5 hidden, 3 folds (the default 5 cost twice the
    # fits); benchmarks/bench_rover_loop.py measures the rates over seeded designs (grids, noise, sinkage or not)
    d = synthetic_rover_data("scarecrow", SOIL, G, np.linspace(2.0, 14.0, 13), {"slip_sinkage": 0.5}, noise=0.003,
                             seed=3, sinkage_noise=0.001)
    r = run_rover_loop(d, max_effects=1, candidates=("slip_sinkage",), baseline_sobol=0, candidate_sobol=0, folds=3)
    assert r.setup.channels == ("slip", "sinkage") and r.effects_added == ("slip_sinkage",)
    assert r.final_held_out.rms_slip < r.baseline_held_out.rms_slip
    assert r.final_held_out.rms_sinkage < 0.7 * r.baseline_held_out.rms_sinkage
    lo, hi = (r.final_fit.values["n_1"] + k * 1.96 * r.final_fit.stderr["n_1"] for k in (-1, 1))
    assert lo < 0.5 < hi


@pytest.mark.slow
def test_data_from_the_baseline_get_no_effect():
    d = synthetic_rover_data("scarecrow", SOIL, G, SLOPES_DEG, {}, noise=0.005, seed=2)
    r = run_rover_loop(d, max_effects=1, candidates=("grousers",), baseline_sobol=0, candidate_sobol=0, folds=3)
    assert r.effects_added == () and r.steps[0].trials[0].effect == "grousers"
    # held out, the baseline predicts each interior slope at the noise (14 draws of sigma = 0.005)
    assert 0.5 * 0.005 < r.baseline_held_out.rms_slip < 2.0 * 0.005
    # the baseline recovers the soil, and its residual is the noise (RMS over 14 draws of sigma = 0.005)
    assert abs(r.baseline_fit.values["phi"] - SOIL.phi) < 0.02
    assert abs(math.log(r.baseline_fit.values["K"] / SOIL.K)) < 0.2
    assert 0.5 * 0.005 < 0.01 * math.sqrt(r.baseline_fit.cost / SLOPES_DEG.size) < 1.5 * 0.005
    # the diagnosis finds no structure in its held-out residuals, and nothing is indicated
    assert not any(t.structured for t in r.baseline_diagnosis) and rover_indication.indication(r) is None
