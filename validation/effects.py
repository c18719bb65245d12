r"""The library of candidate model extensions: physical effects the baseline wheel model lacks.

Each effect has its own parameters, the channels it changes and the covariates its residual signature follows
(what the diagnosis must point at before the loop tries it). The effects change the baseline
(:class:`validation.wheel_model.WheelModel`) only through terra's hooks: the ``pressure`` callable p(z), the
wheel's shear radius, and ``exit_angle``; the side force (from :mod:`terra.lateral` at the steady state's
entry angle) and biases are added to the outputs here (terra's steady state is planar, so no hook exists for
them: that part is this module's extension).

============================  ====================  =========================================  ================
effect                        parameter(s)          law                                        signature
============================  ====================  =========================================  ================
``slip_sinkage``              n_1, n_2 [-]          n(s) = n + n_1 s (s >= 0), n + n_2 |s|     slip
                                                    (s < 0) in Eq. (1) (Ding et al. 2011)
``grouser``                   h_s [m]               shear radius r_s = r + h_g + h_s in        slip
                                                    Eqs. 12, 14, 15, 17 (Ding et al. 2011)
``rear_contact``              lambda_e [-]          elastic rebound of lambda_e z_0 behind     slip, load
                                                    the wheel: cos theta_2 = 1 - lambda_e z_0/r
``multipass``                 alpha_p [-]           k_eq (1 + alpha_p (i_p - 1)), pass i_p     pass_index
                                                    (compaction by earlier passes; Holm 1969)
``rate_dependence``           eta_v [Pa s/m]        steady-rolling rate term of the rheological velocity
                                                    soil: p + eta_v v tan(theta) (Eq. 22)
``lateral_bulldozing``        K_y [m], gamma        side force of terra.lateral: lateral shear slip_angle
                              [N/m^3]               + side-wall bulldozing (Ishigami 2007)
``slip_shear_modulus``        K_1 [m]               K(s) = K + K_1 |s| (Ding et al. 2011)      slip
``front_bulldozing``          lambda_b [-]          F_d - lambda_b R_b(z_0), R_b of            slip, load
                                                    terra.bulldozing (Bekker 1969, Wong 2008)
``offset_<channel>``          delta [channel unit]  constant bias added to one channel         constant
============================  ====================  =========================================  ================

Symbols
-------
=========  =================  =====================================================  =========
symbol     Python name        meaning                                                SI unit
=========  =================  =====================================================  =========
s          ``slip``           signed slip                                            -
n_1, n_2   ``n_1, n_2``       slip coefficients of the sinkage exponent              -
h_s        ``h_s``            extra shear radius (grouser / lug effect)              m
lambda_e   ``lambda_e``       elastic rebound ratio of the sinkage                   -
theta_2    ``exit_angle``     exit angle                                             rad
i_p        ``pass_index``     pass number (1 = fresh soil)                           -
alpha_p    ``alpha_p``        modulus increase per pass                              -
v          ``velocity``       travel velocity                                        m/s
eta_v      ``eta_v``          steady-rolling viscous coefficient (Eq. 22)            Pa s/m
K_1        ``K_1``            growth of the shear modulus with |slip|                m
lambda_b   ``lambda_b``       share of Bekker's front bulldozing resistance          -
beta       ``slip_angle``     slip angle                                             rad
K_y        ``K_y``            lateral shear deformation modulus                      m
gamma      ``unit_weight``    soil unit weight rho g (side-wall bulldozing)          N/m^3
delta      ``offset``         channel bias                                           channel
=========  =================  =====================================================  =========

References
----------
Ding, L., Gao, H., Deng, Z. et al. (2011). Experimental study and analysis on driving wheels' performance for
planetary exploration rovers moving in deformable soil. J. Terramechanics 48, 27-45.
Holm, I. C. (1969). Multi-pass behaviour of pneumatic tires. J. Terramechanics 6(3), 47-71.
Ishigami, G., Miwa, A., Nagatani, K., Yoshida, K. (2007). Terramechanics-based model for steering maneuver of
planetary exploration rovers on loose soil. J. Field Robotics 24(3), 233-250 (side bulldozing).
Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed., Wiley (elastic rebound, multipass, bulldozing).
Bekker, M. G. (1969). Introduction to Terrain-Vehicle Systems. University of Michigan Press (bulldozing).

Every physical law is terra's: the slip-sinkage exponent (:func:`terra.slip_sinkage.sinkage_exponent`), front
bulldozing (:func:`terra.bulldozing.front_bulldozing_resistance`), the steady-rolling rate term
(:func:`terra.rheology_curves.rolling_sinkage_rate`, in :mod:`validation.steady_rows`), the side force
(:func:`terra.lateral.lateral_force`, the combined-shear lateral model), grousers as terra's shear radius; the
one law terra lacks, the slip-dependent shear modulus, is :mod:`validation.effect_laws`. The
parameter-dependence family is :mod:`validation.dependence`.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from terra.bulldozing import front_bulldozing_resistance
from terra.lateral import LateralSoil, lateral_force
from terra.slip_sinkage import sinkage_exponent
from validation.effect_base import Effect
from validation.effect_laws import N_MIN, slip_shear_modulus
from validation.wheel_model import Parameter

#: soil density behind the unit weight of the front bulldozing, kg/m^3 (PLACEHOLDER: a dry sand; stated)
BULLDOZING_DENSITY = 1600.0
#: gravity of the front bulldozing when the file declares none, m/s^2 (an Earth testbed; stated)
EARTH_GRAVITY = 9.81


@dataclasses.dataclass(frozen=True)
class SlipSinkage(Effect):
    """Slip-dependent sinkage exponent (Ding et al. 2011), separate coefficients for driving and skidding.

    Examples
    --------
    >>> e = SlipSinkage()
    >>> n_pt, factor = e.pressure_sinkage({"n_1": 0.5, "n_2": 0.8}, {"slip": np.array([0.4, -0.5])},
    ...                                   np.full((2, 1), 1.1), np.ones((2, 1)))
    >>> n_pt.ravel().round(12).tolist()   # 1.1 + 0.5 * 0.4 and 1.1 + 0.8 * 0.5
    [1.3, 1.5]
    """

    name: str = "slip_sinkage"
    parameters: tuple = (Parameter("n_1", "-", -0.25, 2.0, description="exponent slope, driving"),
                         Parameter("n_2", "-", -0.25, 2.0, description="exponent slope, skidding"))
    start: dict = dataclasses.field(default_factory=lambda: {"n_1": 0.0, "n_2": 0.0})
    channels: tuple = ("sinkage", "drawbar_pull", "torque")
    covariates: tuple = ("slip",)
    requires: tuple = ("slip",)
    law: str = "n(s) = n + n_1 s for s >= 0, n + n_2 |s| for s < 0, in Bekker's Eq. (1) (Ding et al. 2011)"

    def pressure_sinkage(self, values, columns, n_pt, factor):
        s = np.asarray(columns["slip"], dtype=float)[:, None]
        # Ding et al. (2011): n(s) = n_0 + n_1 s (s >= 0), n_0 + n_2 |s| (s < 0), terra.slip_sinkage; kept >= N_MIN
        return np.maximum(sinkage_exponent(n_pt, values["n_1"], values["n_2"], s), N_MIN), factor


@dataclasses.dataclass(frozen=True)
class Grouser(Effect):
    """Grouser (lug) thrust as an effective shear radius r_s = r + h_g + h_s (terra's shear-radius hook).

    Examples
    --------
    >>> import terra
    >>> w = Grouser().modify_wheel({"h_s": 0.01}, terra.Wheel(radius=0.13, width=0.16))
    >>> round(w.shear_radius, 12), w.radius
    (0.14, 0.13)
    """

    name: str = "grouser"
    parameters: tuple = (Parameter("h_s", "m", 0.0, 0.05, description="extra shear radius"),)
    start: dict = dataclasses.field(default_factory=lambda: {"h_s": 1e-3})
    neutral: dict = dataclasses.field(default_factory=lambda: {"h_s": 0.0})
    channels: tuple = ("drawbar_pull", "torque")
    # a larger shear radius scales the torque at every slip: a bias, a trend in slip and in load
    covariates: tuple = ("slip", "normal_load", "constant")
    requires: tuple = ("slip",)
    law: str = "shear radius r_s = r + h_g + h_s in Eqs. (12)-(17) (Ding et al. 2011, lambda = 1)"

    def modify_wheel(self, values, wheel):
        # Ding et al. (2011): effective shear radius r_s = r + h; terra shears at r + grouser_height
        h = min(wheel.grouser_height + values["h_s"], 0.99 * wheel.radius)
        return dataclasses.replace(wheel, grouser_height=h)


@dataclasses.dataclass(frozen=True)
class RearContact(Effect):
    """Elastic rebound behind the wheel: a rear contact down to -theta_2 with cos theta_2 = 1 - lambda_e z_0 / r.

    Examples
    --------
    >>> import math, types, terra
    >>> steady = types.SimpleNamespace(sinkage=0.01)           # z_0 = 10 mm
    >>> t2 = RearContact().exit_angle({"lambda_e": 0.5}, terra.Wheel(radius=0.13, width=0.16), steady)
    >>> bool(abs(t2 - math.acos(1 - 0.5 * 0.01 / 0.13)) < 1e-12)
    True
    """

    name: str = "rear_contact"
    # quadratic map: theta_2 ~ sqrt(lambda_e) near 0, linear in the fitted coordinate
    parameters: tuple = (Parameter("lambda_e", "-", 0.0, 0.9, description="elastic rebound ratio", square=True),)
    start: dict = dataclasses.field(default_factory=lambda: {"lambda_e": 0.2})
    neutral: dict = dataclasses.field(default_factory=lambda: {"lambda_e": 0.0})
    channels: tuple = ("sinkage", "drawbar_pull", "torque")
    covariates: tuple = ("slip", "normal_load", "constant")
    requires: tuple = ()
    law: str = "soil rebounds by lambda_e z_0 behind the wheel: cos theta_2 = 1 - lambda_e z_0 / r (Wong 2008)"
    sets_exit_angle = True

    def exit_angle(self, values, wheel, result):
        z_0 = np.asarray(result.sinkage, dtype=float)
        # elastic rebound: the rim meets the rebounded surface where r cos(theta_2) = r - lambda_e z_0
        theta_2 = np.arccos(np.clip(1.0 - values["lambda_e"] * z_0 / wheel.radius, -1.0, 1.0))
        return np.minimum(theta_2, 1.5)


@dataclasses.dataclass(frozen=True)
class Multipass(Effect):
    """Soil compacted by earlier passes: the modulus grows linearly with the pass index.

    Examples
    --------
    >>> n_pt, factor = Multipass().pressure_sinkage({"alpha_p": 0.5}, {"pass_index": np.array([1.0, 2.0, 3.0])},
    ...                                             np.full((3, 1), 1.1), np.ones((3, 1)))
    >>> factor.ravel().tolist(), n_pt.ravel().tolist()   # 1 + 0.5 (i_p - 1); exponent unchanged
    ([1.0, 1.5, 2.0], [1.1, 1.1, 1.1])
    """

    name: str = "multipass"
    parameters: tuple = (Parameter("alpha_p", "-", -0.5, 5.0, description="modulus increase per pass"),)
    start: dict = dataclasses.field(default_factory=lambda: {"alpha_p": 0.0})
    channels: tuple = ("sinkage", "drawbar_pull", "torque")
    covariates: tuple = ("pass_index",)
    requires: tuple = ("pass_index",)
    law: str = "k_eq (1 + alpha_p (i_p - 1)) at pass i_p (compaction; Holm 1969, Wong 2008)"

    def pressure_sinkage(self, values, columns, n_pt, factor):
        i_p = np.asarray(columns["pass_index"], dtype=float)[:, None]
        # multipass compaction: k_eq,i = k_eq (1 + alpha_p (i_p - 1))
        return n_pt, factor * np.maximum(1.0 + values["alpha_p"] * (i_p - 1.0), 0.05)


@dataclasses.dataclass(frozen=True)
class RateDependence(Effect):
    """The rheological soil's rate term in steady rolling: p(z) + eta_v v tan(theta) (Eq. 22, additive, linear in v).

    A soil element under the rim sinks at z' = v tan(theta); the rheological model (Eqs. 18-22) then carries,
    once its transient has decayed, the viscous pressure (mu_v / (c_f + mu_v))^2 eta z' on top of its loading
    curve (the z' of :func:`terra.rheology_curves.rolling_sinkage_rate`, in :mod:`validation.steady_rows`). A file that
    declares a varying velocity has this term in its baseline already (:class:`validation.wheel_model.Declared`);
    the effect adds it to a
    baseline that lacks it. The modulus power law k_eq (v / v_ref)^m of earlier versions is the dependence
    ``depends:k_eq~velocity`` (:mod:`validation.dependence`).

    Examples
    --------
    >>> import terra
    >>> from validation.wheel_model import WheelModel
    >>> m = WheelModel(terra.wheels.MER, terra.soils.get("dry_sand"), fixed={}, fitted=()).with_effect(RateDependence())
    >>> cols = {"slip": np.full(2, 0.2), "normal_load": np.full(2, 60.0), "velocity": np.array([0.01, 0.2])}
    >>> z = m.predict(dict(m.start_values(), eta_v=3.0e4), cols)["sinkage"]
    >>> bool(z[1] < z[0])     # the faster wheel meets a stiffer soil: less sinkage
    True
    """

    name: str = "rate_dependence"
    parameters: tuple = (Parameter("eta_v", "Pa s/m", 0.0, 1.0e5, description="steady-rolling viscous coefficient"),)
    start: dict = dataclasses.field(default_factory=lambda: {"eta_v": 1.0e4})
    neutral: dict = dataclasses.field(default_factory=lambda: {"eta_v": 0.0})
    channels: tuple = ("sinkage", "drawbar_pull", "torque")
    covariates: tuple = ("velocity",)
    requires: tuple = ("velocity",)
    law: str = "p = p_Bekker(z) + eta_v v tan(theta): the steady-rolling rate term of the rheological Eq. (22)"
    rate_law = True


@dataclasses.dataclass(frozen=True)
class LateralBulldozing(Effect):
    """Side force at a slip angle: lateral shear plus side-wall bulldozing (Ishigami et al. 2007, terra.lateral).

    The baseline steady state is planar (no side force); this effect adds terra's Ishigami side force at the
    load-carrying entry angle, with the lateral shear modulus K_y and the soil unit weight gamma fitted. It is
    applicable only when :mod:`terra.lateral` is available.

    Examples
    --------
    >>> import terra
    >>> from validation.wheel_model import WheelModel
    >>> e = LateralBulldozing()
    >>> e.applicable({"slip_angle": np.array([-0.1, 0.1])})   # no lateral force measured: not testable
    False
    >>> m = WheelModel(terra.wheels.MER, terra.soils.get("dry_sand"), fixed={}, fitted=()).with_effect(e)
    >>> cols = {"slip": np.full(3, 0.2), "normal_load": np.full(3, 60.0), "slip_angle": np.array([-0.2, 0.0, 0.2])}
    >>> F_y = m.predict(dict(m.start_values(), K_y=0.05, unit_weight=1.0e4), cols)["lateral_force"]
    >>> bool(abs(F_y[0] + F_y[2]) < 1e-9 * abs(F_y[0]) and F_y[0] != 0), float(F_y[1])   # odd in beta
    (True, 0.0)
    """

    name: str = "lateral_bulldozing"
    parameters: tuple = (Parameter("K_y", "m", 1.0e-3, 0.5, log=True, description="lateral shear modulus"),
                         Parameter("unit_weight", "N/m^3", 0.0, 5.0e4, description="soil unit weight gamma"))
    start: dict = dataclasses.field(default_factory=lambda: {"K_y": 0.05, "unit_weight": 1.0e4})
    channels: tuple = ("lateral_force",)
    covariates: tuple = ("slip_angle",)
    requires: tuple = ("slip_angle", "lateral_force")
    law: str = ("F_y = -sign(beta) [r b int tau_y + |sin beta| int R_b (r - h cos theta)] (Ishigami et al. 2007, "
                "terra.lateral)")

    def modify_outputs(self, values, columns, wheel, result, out, soil=None, law=None):
        beta = np.clip(np.asarray(columns["slip_angle"], dtype=float), -1.5, 1.5)
        # Ishigami et al. (2007): lateral shear (K_y) plus side-wall bulldozing (gamma), terra.lateral
        f = lateral_force(wheel, soil, LateralSoil(K_y=values["K_y"], unit_weight=values["unit_weight"]),
                          np.asarray(result.entry_angle, dtype=float), np.asarray(result.slip, dtype=float), beta,
                          exit_angle=np.asarray(result.exit_angle, dtype=float), pressure=law)
        F_y = np.asarray(f.lateral_force, dtype=float)
        return dict(out, lateral_force=out["lateral_force"] + F_y)


@dataclasses.dataclass(frozen=True)
class SlipShearModulus(Effect):
    """Slip-dependent shear deformation modulus (Ding et al. 2011): K(s) = K + K_1 |s|, row by row.

    Examples
    --------
    >>> e = SlipShearModulus()
    >>> e.pointwise({"K": 0.01, "K_1": 0.02}, {"slip": np.array([-0.5, 0.0, 0.5])})["K"].round(12).tolist()
    [0.02, 0.01, 0.02]
    """

    name: str = "slip_shear_modulus"
    parameters: tuple = (Parameter("K_1", "m", -0.05, 0.2, description="growth of K with |slip|"),)
    start: dict = dataclasses.field(default_factory=lambda: {"K_1": 0.0})
    channels: tuple = ("drawbar_pull", "torque", "sinkage")
    covariates: tuple = ("slip",)
    requires: tuple = ("slip",)
    law: str = "K(s) = K + K_1 |s| in Janosi-Hanamoto's Eq. (13) (Ding et al. 2011)"

    def pointwise(self, values, columns) -> dict:
        # Ding et al. (2011): K(s) = K_0 + K_1 |s| (validation.effect_laws: terra has no such law)
        return {"K": slip_shear_modulus(values["K"], values["K_1"], columns["slip"])}


@dataclasses.dataclass(frozen=True)
class FrontBulldozing(Effect):
    """Soil pushed ahead of a deeply sunk wheel: F_d - lambda_b R_b(z_0), R_b Bekker's bulldozing resistance.

    R_b is terra's law (:func:`terra.bulldozing.front_bulldozing_resistance`, Bekker 1969 via Wong 2008) at the
    steady state's sinkage; lambda_b = 1 is the full resistance (terra finds it far above what contact integrals
    leave over for a sunk wheel, so the fitted share is small: bounds [0, 1]); gamma = rho g with
    rho = :data:`BULLDOZING_DENSITY` (PLACEHOLDER) and g the file's ``gravity_m_s2`` (else 9.81, stated). The
    resistance opposes the travel, so it lowers the drawbar pull at every slip; it grows with z_0.

    Examples
    --------
    >>> import types
    >>> e = FrontBulldozing(unit_weight=1.6e4)
    >>> soil = types.SimpleNamespace(c=0.0, phi=0.5)
    >>> state = types.SimpleNamespace(sinkage=np.array([0.0, 0.05]))
    >>> wheel = types.SimpleNamespace(width=0.05, radius=0.1)
    >>> out = e.modify_outputs({"lambda_b": 0.5}, {}, wheel, state, {"drawbar_pull": np.array([1.0, 1.0])}, soil=soil)
    >>> bool(out["drawbar_pull"][0] == 1.0), bool(np.isclose(1.0 - out["drawbar_pull"][1],
    ...                                       0.5 * front_bulldozing_resistance(0.05, 0.2, 0.05, 0.0, 0.5, 1.6e4)))
    (True, True)
    """

    name: str = "front_bulldozing"
    unit_weight: float = BULLDOZING_DENSITY * EARTH_GRAVITY
    parameters: tuple = (Parameter("lambda_b", "-", 0.0, 1.0, description="share of Bekker's bulldozing"),)
    start: dict = dataclasses.field(default_factory=lambda: {"lambda_b": 0.05})
    neutral: dict = dataclasses.field(default_factory=lambda: {"lambda_b": 0.0})
    channels: tuple = ("drawbar_pull",)
    covariates: tuple = ("slip", "normal_load", "constant")
    requires: tuple = ("drawbar_pull",)
    law: str = "F_d - lambda_b R_b(z_0): Bekker's bulldozing resistance of the soil ahead (terra.bulldozing)"

    def modify_outputs(self, values, columns, wheel, result, out, soil=None, law=None):
        z_0 = np.minimum(np.asarray(result.sinkage, dtype=float) * np.ones(len(out["drawbar_pull"])), wheel.radius)
        c, phi = (np.broadcast_to(np.asarray(x, dtype=float).reshape(-1), z_0.shape) for x in (soil.c, soil.phi))
        # Bekker (1969) via Wong (2008), terra.bulldozing: R_b at the sinkage, per distinct (c, phi) of the rows
        R_b = np.empty_like(z_0)
        for c_k, phi_k in set(zip(c.tolist(), phi.tolist())):
            rows = (c == c_k) & (phi == phi_k)
            R_b[rows] = front_bulldozing_resistance(z_0[rows], 2.0 * wheel.radius, wheel.width, c_k, phi_k,
                                                    self.unit_weight)
        # the resistance opposes the travel: F_d - lambda_b R_b
        return dict(out, drawbar_pull=out["drawbar_pull"] - values["lambda_b"] * R_b)


@dataclasses.dataclass(frozen=True)
class Offset(Effect):
    """A constant bias delta in one measured channel (e.g. carriage friction read as drawbar pull).

    Examples
    --------
    >>> e = offset("drawbar_pull", 1.0, "N")
    >>> out = e.modify_outputs({"delta_drawbar_pull": 2.5}, {}, None, None,
    ...                        {"drawbar_pull": np.array([1.0, -1.0]), "torque": np.array([0.5, 0.5])})
    >>> out["drawbar_pull"].tolist(), out["torque"].tolist()
    ([3.5, 1.5], [0.5, 0.5])
    """

    name: str = "offset"
    channel: str = ""

    def modify_outputs(self, values, columns, wheel, result, out, soil=None, law=None):
        # bias: y_measured = y_model + delta
        return dict(out, **{self.channel: out[self.channel] + values[f"delta_{self.channel}"]})


def offset(channel: str, scale: float, unit: str) -> Offset:
    """The ``offset_<channel>`` effect; bounds +- 10 channel scales.

    A bias shows as a structured mean (``constant``). The sinkage's zero is also tried where the sinkage follows
    slip or load: the rig's zero interacts with the shape of the pressure-sinkage law (k_eq, n), so a wrong zero
    is read as a wrong exponent.

    Examples
    --------
    >>> offset("sinkage", 0.01, "m").name, offset("sinkage", 0.01, "m").covariates
    ('offset_sinkage', ('constant', 'slip', 'normal_load'))
    >>> offset("torque", 0.1, "N m").covariates
    ('constant',)
    """
    p = Parameter(f"delta_{channel}", unit, -10.0 * scale, 10.0 * scale, description=f"bias of {channel}")
    covariates = ("constant", "slip", "normal_load") if channel == "sinkage" else ("constant",)
    return Offset(name=f"offset_{channel}", channel=channel, parameters=(p,), start={p.name: 0.0},
                  channels=(channel,), covariates=covariates, requires=(channel,),
                  law=f"{channel} measured = model + delta_{channel}", physical=False)


#: the physical effects, in the order they are tried (offsets are added per channel by :func:`library`)
PHYSICAL_EFFECTS = ("slip_sinkage", "grouser", "rear_contact", "multipass", "rate_dependence",
                    "lateral_bulldozing", "slip_shear_modulus", "front_bulldozing")


def library(columns: dict, channels, scales: dict, units: dict, gravity: float | None = None) -> dict:
    """Every candidate effect for this data set, by name (physical effects, then one offset per channel).

    ``gravity`` (m/s^2, the file's ``gravity_m_s2``; default 9.81) sets the unit weight of ``front_bulldozing``.

    Examples
    --------
    >>> lib = library({"slip": np.array([0.1, 0.2])}, ["sinkage"], {"sinkage": 0.01}, {"sinkage": "m"})
    >>> list(lib)[:4]
    ['slip_sinkage', 'grouser', 'rear_contact', 'multipass']
    >>> list(lib)[-3:]
    ['slip_shear_modulus', 'front_bulldozing', 'offset_sinkage']
    """
    g = EARTH_GRAVITY if gravity is None else float(gravity)
    out = {"slip_sinkage": SlipSinkage(), "grouser": Grouser(), "rear_contact": RearContact(),
           "multipass": Multipass(), "rate_dependence": RateDependence(), "lateral_bulldozing": LateralBulldozing(),
           "slip_shear_modulus": SlipShearModulus(),
           "front_bulldozing": FrontBulldozing(unit_weight=BULLDOZING_DENSITY * g)}
    for ch in channels:
        out[f"offset_{ch}"] = offset(ch, scales[ch], units.get(ch, ""))
    return out
