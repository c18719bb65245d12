"""The parameter-dependence family and the per-row soils behind it: each law against terra evaluated row by row
with that row's own parameter value (an independent path), neutral at beta = 0, and the batched per-row soil
equal to one terra call per soil."""
import numpy as np
import pytest
import terra
from hypothesis import given, strategies as st

from validation.dependence import DEPENDENT_PARAMETERS, dependence, family
from validation.row_soil import row_soil
from validation.wheel_model import WheelModel, baseline_values
from validation.wheel_prediction import _predict_by_soil, _predict_group

WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")
COLS = {"slip": np.array([-0.4, 0.1, 0.3, 0.6, 0.85]), "normal_load": np.array([40.0, 60.0, 50.0, 80.0, 70.0]),
        "run_index": np.array([1.0, 2.0, 3.0, 4.0, 5.0])}
CHANNELS = ("drawbar_pull", "torque", "sinkage")


def _row_by_row(values, per_row_soil):
    """terra's steady state, one call per row with that row's soil: the reference."""
    k_eq = values["k_eq"]
    out = {c: [] for c in CHANNELS}
    for k in range(len(COLS["slip"])):
        soil = terra.Soil(k_c=0.0, k_phi=k_eq[k] if np.ndim(k_eq) else k_eq, n=values["n"], c=values["c"],
                          phi=values["phi"], K=values["K"], a_0=values["a_0"], a_1=values["a_1"])
        soil = soil.replace(**{name: float(a[k]) for name, a in per_row_soil.items()})
        r = terra.steady_state(WHEEL, soil, COLS["normal_load"][k], COLS["slip"][k])
        for c in CHANNELS:
            out[c].append(getattr(r, c))
    return {c: np.array(v) for c, v in out.items()}


@pytest.mark.parametrize("parameter", ["c", "phi", "K", "a_0", "a_1"])
def test_a_soil_parameter_depending_on_load_is_terra_with_each_rows_own_value(parameter):
    e = dependence(parameter, "normal_load", COLS)
    base = WheelModel(WHEEL, SOIL, fixed={}, fitted=(parameter,))
    m = base.with_effect(e)
    v = dict(base.start_values(), a_1=0.1, **{e.beta_name: 0.7})
    P = e.pointwise(v, COLS)[parameter]
    # power law: P(W) = P_0 (W / W_ref)^beta with W_ref the geometric mean load
    W_ref = np.exp(np.mean(np.log(COLS["normal_load"])))
    lo, hi = 1e-12 if parameter in ("c", "a_1") else 0.0, np.inf
    assert np.allclose(P, np.clip(v[parameter] * (COLS["normal_load"] / W_ref) ** 0.7, lo, hi), rtol=1e-12)
    ref = _row_by_row(v, {parameter: P})
    got = m.predict(v, COLS)
    for c in CHANNELS:
        np.testing.assert_allclose(got[c], ref[c], rtol=1e-9, atol=1e-12)


def test_the_modulus_depending_on_run_order_is_a_per_row_bekker_modulus():
    e = dependence("k_eq", "run_index", COLS)
    assert e.form == "power"                                     # run index > 0: a power law
    base = WheelModel(WHEEL, SOIL, fixed={}, fitted=("k_eq",))
    v = dict(base.start_values(), **{e.beta_name: -0.5})
    k_row = v["k_eq"] * (COLS["run_index"] / e.x_ref) ** -0.5
    ref = _row_by_row(dict(v, k_eq=k_row), {})
    got = base.with_effect(e).predict(v, COLS)
    np.testing.assert_allclose(got["sinkage"], ref["sinkage"], rtol=1e-9)


def test_a_dependence_on_a_signed_covariate_is_linear_in_the_normalised_covariate():
    e = dependence("K", "slip", COLS)
    x = COLS["slip"]
    assert e.form == "linear" and e.x_ref == pytest.approx(x.mean()) and e.x_scale == pytest.approx(np.ptp(x))
    K = e.pointwise({"K": 0.02, e.beta_name: 0.5}, COLS)["K"]
    np.testing.assert_allclose(K, 0.02 * (1 + 0.5 * (x - x.mean()) / np.ptp(x)), rtol=1e-12)


@pytest.mark.parametrize("parameter", DEPENDENT_PARAMETERS)
def test_every_dependence_at_beta_zero_is_the_baseline(parameter):
    e = dependence(parameter, "normal_load", COLS, WHEEL)
    base = WheelModel(WHEEL, SOIL, fixed={}, fitted=())
    v = dict(base.start_values(), **{e.beta_name: 0.0})
    a, b = base.predict(v, COLS), base.with_effect(e).predict(v, COLS)
    for c in CHANNELS:
        np.testing.assert_allclose(b[c], a[c], rtol=1e-12, atol=1e-14)


def test_the_shear_radius_dependence_moves_terras_shear_radius_row_by_row():
    e = dependence("r_s", "normal_load", COLS, WHEEL)
    base = WheelModel(WHEEL, SOIL, fixed={}, fitted=())
    v = dict(base.start_values(), **{e.beta_name: 1.0})
    h = e.pointwise(v, COLS)["shear_height"]
    got = base.with_effect(e).predict(v, COLS)["torque"]
    for k in range(5):
        w = terra.Wheel(WHEEL.radius, WHEEL.width, grouser_height=float(h[k]))
        soil = SOIL.replace(k_c=0.0, k_phi=SOIL.k_c / WHEEL.width + SOIL.k_phi)
        ref = terra.steady_state(w, soil, COLS["normal_load"][k], COLS["slip"][k])
        assert got[k] == pytest.approx(ref.torque, rel=1e-9)
    assert np.all(h >= 0.0)             # never below the rim


def test_family_lists_every_fitted_parameter_and_the_shear_radius_for_each_covariate():
    names = [e.name for e in family(("k_eq", "phi"), ["slip", "normal_load"], COLS, WHEEL)]
    assert names == ["depends:k_eq~slip", "depends:phi~slip", "depends:r_s~slip",
                     "depends:k_eq~normal_load", "depends:phi~normal_load", "depends:r_s~normal_load"]


@given(st.lists(st.floats(0.004, 0.05), min_size=4, max_size=4), st.lists(st.floats(0.2, 0.9), min_size=4,
                                                                          max_size=4))
def test_batched_per_row_soils_equal_one_terra_call_per_soil(K, phi):
    cols = {"slip": np.array([-0.3, 0.0, 0.4, 0.8]), "normal_load": np.array([45.0, 60.0, 75.0, 60.0])}
    base = WheelModel(WHEEL, SOIL, fixed={}, fitted=())
    v = base.start_values()
    per_row = {"K": np.array(K), "phi": np.array(phi)}
    batched = base.predict_rows(dict(v, K=np.array(K), phi=np.array(phi)), cols)
    # the batched path itself (predict_rows falls back to one call per soil on a TypeError: a per-row phi
    # once took that path silently, through terra's math.tan)
    direct, _, _ = _predict_group(base, dict(v, K=np.array(K), phi=np.array(phi)), cols, per_row)
    one_by_one = _predict_by_soil(base, v, cols, per_row, 4)
    for c in CHANNELS:
        np.testing.assert_allclose(batched.outputs[c], one_by_one.outputs[c], rtol=1e-11, atol=1e-13)
        np.testing.assert_allclose(direct[c], one_by_one.outputs[c], rtol=1e-11, atol=1e-13)


@pytest.mark.parametrize("hidden", [None, "lateral_bulldozing", "multipass", "rate_dependence"])
def test_per_row_soils_run_batched_under_declared_physics(hidden):
    """A declared slip angle, pass index or velocity (terra's lateral, multipass, rate laws) takes per-row phi and
    K in one batched call, equal to one terra call per soil (a per-row phi or K once raised inside terra.lateral)."""
    from validation.loop_setup import prepare
    from validation.synthetic import synthetic_data
    s = prepare(synthetic_data(hidden, n_points=12, seed=3), None, None, None, 2, 0)
    v = s.model.start_values()
    per_row = {"phi": v["phi"] * np.linspace(0.8, 1.2, 12), "K": v["K"] * np.linspace(1.3, 0.7, 12)}
    direct, _, _ = _predict_group(s.model, dict(v, **per_row), s.columns, per_row)
    one_by_one = _predict_by_soil(s.model, v, s.columns, per_row, 12)
    for c in s.channels:
        np.testing.assert_allclose(direct[c], one_by_one.outputs[c], rtol=1e-11, atol=1e-13)


def test_row_soil_refuses_a_row_outside_terras_range_naming_the_row():
    with pytest.raises(ValueError, match=r"row 2: soil shear modulus K = -0.01 m"):
        row_soil(SOIL, {"K": np.array([0.01, 0.02, -0.01])})
    # rows repeated (a tiled batch, each distinct soil checked once): the first bad row is named
    with pytest.raises(ValueError, match=r"row 3: soil friction angle phi = 2 rad"):
        row_soil(SOIL, {"K": np.array([0.01, 0.01, 0.02, 0.02, 0.02]), "phi": np.array([0.3, 0.3, 0.5, 2.0, 2.0])})


@given(st.lists(st.tuples(st.floats(-0.01, 0.05), st.floats(-0.1, 1.7), st.floats(-0.1, 0.7), st.floats(-0.1, 0.6)),
                min_size=1, max_size=6))
def test_row_soil_refuses_exactly_the_rows_terra_refuses(rows):
    per_row = {name: np.array([r[k] for r in rows]) for k, name in enumerate(("K", "phi", "a_0", "a_1"))}
    first_bad = None
    for k in range(len(rows)):        # the reference: terra's own checks, row by row
        try:
            SOIL.replace(**{name: float(a[k]) for name, a in per_row.items()})
        except ValueError as exc:
            first_bad = f"row {k}: {exc}"
            break
    if first_bad is None:
        assert row_soil(SOIL, per_row).K.shape == (len(rows), 1)
    else:
        with pytest.raises(ValueError) as err:
            row_soil(SOIL, per_row)
        assert str(err.value) == first_bad


def test_describe_states_the_law_with_its_uncertainty():
    e = dependence("K", "normal_load", COLS)
    assert e.describe({e.beta_name: 1.4}, {e.beta_name: 0.2}) == "K grows with normal load, K ∝ W^1.4 ± 0.2"
    assert e.describe({e.beta_name: -0.5}, {}).startswith("K falls with normal load")
    assert baseline_values(SOIL, WHEEL.width)["K"] == SOIL.K
