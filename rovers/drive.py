"""Wheel drive control: per-wheel torque or speed command, PI speed loop, slip-based traction control.

Each of the six wheels is driven by a motor whose torque is limited to ``max_torque`` (saturation). The wheel
is commanded either directly in torque (open loop) or in spin speed through a PI speed controller whose
integrator is one extra state per wheel, integrated by ``solve_ivp`` together with the multibody states. An
optional slip-based traction control after Yoshida et al. (2003) lowers the speed reference of a wheel whose
longitudinal slip exceeds a target, so that the wheel does not dig itself in.

Symbol table
------------
============  ===================  =====================================================  ==========
symbol        Python name          meaning                                                SI unit
============  ===================  =====================================================  ==========
omega         ``omega``            wheel spin rate relative to its carrier                rad/s
omega_ref     ``omega_ref``        commanded spin rate                                    rad/s
e             ``e``                speed error omega_ref - omega                          rad/s
x_I           ``x_i``              integral of the speed error (controller state)         rad
K_p           ``k_p``              proportional gain                                      N m s/rad
K_I           ``k_i``              integral gain                                          N m/rad
T             ``torque``           motor torque on the wheel (about its spin axis)        N m
T_max         ``max_torque``       motor torque limit (saturation)                        N m
v             ``v``                forward speed of the wheel centre over ground          m/s
r             ``radius``           wheel radius                                           m
s             ``slip``             signed longitudinal slip (driving > 0)                 1
s_max         ``slip_target``      slip the traction control holds the wheel at           1
============  ===================  =====================================================  ==========

Gains (documented defaults of :data:`MER_DRIVE`, PLACEHOLDER tuning, not a flight value): the loop sees
the wheel plus its share of the rover mass, J_eff = J_w + m r^2 / 6 ~ 0.5 kg m^2 for the 174 kg rover with
0.13 m wheels. K_p = 10 N m s/rad gives a speed bandwidth K_p / J_eff ~ 20 rad/s, far above the 0.1 Hz
content of a slow drive, and K_I = 20 N m/rad puts the PI zero at K_I / K_p = 2 rad/s, so the integrator
supplies the steady rolling-resistance torque within about a second. The torque limit 30 N m (PLACEHOLDER)
is about twice the torque that fully mobilises the soil shear under a wheel's Earth load
(mu ~ 0.6 x 285 N x 0.13 m ~ 22 N m) and about four times that under the Mars load.
Braked wheels (:data:`MER_BRAKE`, the tilt table) hold their spin angle stiffly instead: with the soft speed
loop the six wheels would share the braking torque equally (their integrators wind up together) and the lightly
loaded uphill wheels would skid long before the rover's friction limit.

References
----------
K. Yoshida, H. Hamano, T. Watanabe (2003). Slip-based traction control of a planetary rover. Experimental
Robotics VIII, Springer STAR 5, 644-653.
K. J. Astrom, T. Hagglund (2006). Advanced PID control, ISA, Sect. 3.5 (anti-windup by conditional
integration).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["DriveParameters", "DriveCommand", "MER_DRIVE", "MER_BRAKE", "reference_speed", "drive_torque",
           "integrator_rate", "traction_control_reference", "motor_torques", "command_torques"]


@dataclass(frozen=True)
class DriveParameters:
    """Parameters of one wheel drive (the same for all six wheels).

    Parameters
    ----------
    k_p : float
        Proportional gain K_p [N m s/rad], >= 0.
    k_i : float
        Integral gain K_I [N m/rad], >= 0.
    max_torque : float
        Motor torque limit T_max [N m], > 0.
    slip_target : float or None
        Traction control: the longitudinal slip s_max the wheel is held at (0 < s_max < 1), or None for no
        traction control.
    min_reference_speed : float
        Traction control: the over-ground speed [m/s] below which the reference is not lowered (so that a
        rover can start from rest), >= 0.

    Examples
    --------
    >>> DriveParameters(k_p=10.0, k_i=20.0, max_torque=30.0)
    DriveParameters(k_p=10.0, k_i=20.0, max_torque=30.0, slip_target=None, min_reference_speed=0.005)
    """

    k_p: float
    k_i: float
    max_torque: float
    slip_target: float | None = None
    min_reference_speed: float = 0.005

    def __post_init__(self):
        for name in ("k_p", "k_i", "min_reference_speed"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"drive {name} must be finite and >= 0, got {value!r}")
        if not (math.isfinite(self.max_torque) and self.max_torque > 0.0):
            raise ValueError(f"drive max_torque must be finite and > 0 N m, got {self.max_torque!r}")
        if self.slip_target is not None and not (0.0 < self.slip_target < 1.0):
            raise ValueError(f"drive slip_target must lie in (0, 1), got {self.slip_target!r}")


#: MER-like drive: gains and torque limit PLACEHOLDER (see the module docstring for how they were chosen)
MER_DRIVE = DriveParameters(k_p=10.0, k_i=20.0, max_torque=30.0)  # PLACEHOLDER tuning

#: Braked wheels (tilt table): a stiff hold of the spin angle, as the non-backdrivable gearmotors of a rover give.
#: K_I = 2000 N m/rad holds a wheel within ~0.01 rad (1.3 mm of rim) under 20 N m; with J_eff ~ 0.5 kg m^2 the
#: hold's natural frequency is sqrt(K_I / J_eff) ~ 63 rad/s and K_p = 50 N m s/rad damps it (zeta ~ 0.8).
#: The holding torque limit 100 N m is a PLACEHOLDER (a gearbox holds far more than its motor drives).
MER_BRAKE = DriveParameters(k_p=50.0, k_i=2000.0, max_torque=100.0)  # PLACEHOLDER tuning


def traction_control_reference(omega_ref, v, radius, slip_target, min_reference_speed):
    r"""Speed reference lowered so that the slip does not exceed ``slip_target`` (after Yoshida et al. 2003).

    .. math::

        \omega_{ref}' = \min\left(\omega_{ref},\ \frac{\max(v, v_{min})}{r (1 - s_{max})}\right)

    which is the spin rate at which a wheel moving at v over ground has the slip s_max
    (from s = 1 - v / (r omega), Eq. 6 of the ASTRA 2006 paper).

    Examples
    --------
    >>> round(float(traction_control_reference(1.0, 0.05, 0.13, 0.2, 0.005)), 6)
    0.480769
    >>> float(traction_control_reference(0.3, 0.05, 0.13, 0.2, 0.005))
    0.3
    """
    v_floor = np.maximum(v, min_reference_speed)
    # Eq. 6 (ASTRA 2006) solved for omega at s = s_max: omega = v / (r (1 - s_max))
    omega_tc = v_floor / (radius * (1.0 - slip_target))
    return np.minimum(omega_ref, omega_tc)


def reference_speed(params: DriveParameters, omega_ref, v, radius):
    """The speed reference after traction control (unchanged when ``params.slip_target`` is None).

    Examples
    --------
    >>> float(reference_speed(MER_DRIVE, 0.4, 0.0, 0.13))
    0.4
    """
    if params.slip_target is None:
        return np.asarray(omega_ref, dtype=float)
    return traction_control_reference(omega_ref, v, radius, params.slip_target, params.min_reference_speed)


def drive_torque(params: DriveParameters, omega_ref, omega, x_i):
    r"""Motor torque of the PI speed loop, saturated at the torque limit.

    .. math::

        T = \mathrm{sat}_{T_{max}}\left(K_p (\omega_{ref} - \omega) + K_I x_I\right),
        \qquad \dot x_I = \omega_{ref} - \omega

    Parameters
    ----------
    params : DriveParameters
    omega_ref, omega, x_i : float or ndarray, broadcast
        Reference spin rate [rad/s], measured spin rate [rad/s], integrator state [rad].

    Returns
    -------
    ndarray
        Motor torque T [N m], in [-T_max, T_max].

    Examples
    --------
    >>> float(drive_torque(MER_DRIVE, 0.5, 0.4, 0.05))
    2.0
    >>> float(drive_torque(MER_DRIVE, 5.0, 0.0, 0.0))
    30.0
    """
    return _pi_speed_loop(params, omega_ref, omega, x_i)[0]


def integrator_rate(params: DriveParameters, omega_ref, omega, x_i):
    r"""Rate of the PI integrator state, with anti-windup by conditional integration.

    .. math::

        \dot x_I = \begin{cases} 0 & |T_{unsat}| > T_{max} \text{ and } e\,T_{unsat} > 0 \\
                                 e & \text{otherwise} \end{cases}

    Examples
    --------
    >>> float(integrator_rate(MER_DRIVE, 0.5, 0.4, 0.0))
    0.1
    >>> float(integrator_rate(MER_DRIVE, 5.0, 0.0, 0.0))  # saturated, error would wind up further
    0.0
    """
    return _pi_speed_loop(params, omega_ref, omega, x_i)[1]


def _pi_speed_loop(params: DriveParameters, omega_ref, omega, x_i):
    """(:func:`drive_torque`, :func:`integrator_rate`): the PI speed loop's torque T [N m] and integrator rate
    [rad/s], their common terms once."""
    # PI speed law: T = K_p e + K_I x_I, e = omega_ref - omega
    e = np.asarray(omega_ref, dtype=float) - omega
    unsaturated = params.k_p * e + params.k_i * np.asarray(x_i, dtype=float)
    # conditional integration (Astrom & Hagglund 2006): freeze x_I while saturated and pushing outwards
    winding = (np.abs(unsaturated) > params.max_torque) & (e * unsaturated > 0.0)
    # motor saturation |T| <= T_max (np.clip's operations without its argument checks)
    torque = np.minimum(np.maximum(unsaturated, -params.max_torque), params.max_torque)
    return torque, np.where(winding, 0.0, e)


@dataclass(frozen=True)
class DriveCommand:
    """What the six wheels are told to do: a spin speed (PI loop) or a torque (open loop), per wheel.

    Parameters
    ----------
    mode : {"speed", "torque"}
    values : tuple of six floats
        Spin rate [rad/s] (mode "speed") or torque [N m] (mode "torque"), wheels FL, FR, ML, MR, RL, RR.

    Examples
    --------
    >>> DriveCommand.uniform_speed(0.05, 0.13).values[0]
    0.38461538461538464
    """

    mode: str
    values: tuple

    def __post_init__(self):
        if self.mode not in ("speed", "torque"):
            raise ValueError(f"drive command mode must be 'speed' or 'torque', got {self.mode!r}")
        values = tuple(float(v) for v in self.values)
        if len(values) != 6 or not all(math.isfinite(v) for v in values):
            raise ValueError(f"drive command needs six finite values (FL, FR, ML, MR, RL, RR), got {self.values!r}")
        object.__setattr__(self, "values", values)

    @classmethod
    def uniform_speed(cls, speed, radius):
        """All wheels commanded to the spin rate omega = v / r of a forward speed ``speed`` [m/s]."""
        return cls("speed", (speed / radius,) * 6)

    @classmethod
    def uniform_torque(cls, torque):
        """All wheels driven by the same torque [N m] (open loop, still limited by T_max)."""
        return cls("torque", (torque,) * 6)


def motor_torques(params: DriveParameters, command: DriveCommand, omega, x_i, v, radius):
    """Motor torques [N m] and integrator rates [rad/s] of the six wheels, shape (6,) each.

    In torque mode the integrator states stay constant (rate 0) and the torque is the saturated command.

    Examples
    --------
    >>> T, dx = motor_torques(MER_DRIVE, DriveCommand.uniform_torque(50.0), 0.0, 0.0, 0.0, 0.13)
    >>> float(T[0]), float(dx[0])
    (30.0, 0.0)
    """
    return command_torques(params, command.mode, np.asarray(command.values), omega, x_i, v, radius)


def command_torques(params: DriveParameters, mode: str, commanded, omega, x_i, v, radius):
    """:func:`motor_torques` with the command as ``mode`` and an array ``commanded`` (6,) (hot loop form); every
    array may carry a leading axis of k states, (k, 6).

    Examples
    --------
    >>> T, dx = command_torques(MER_DRIVE, "speed", np.full(6, 0.5), 0.4, 0.0, 0.0, 0.13)
    >>> float(T[0]), round(float(dx[0]), 12)
    (1.0, 0.1)
    """
    if mode == "torque":
        torque = np.clip(commanded, -params.max_torque, params.max_torque)
        return torque, np.zeros(np.shape(torque))
    omega_ref = reference_speed(params, commanded, v, radius)
    return _pi_speed_loop(params, omega_ref, omega, x_i)
