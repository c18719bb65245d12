r"""The six wheels of a rover in steady state at given loads and slips, optionally in each other's ruts.

Each wheel is terra's steady state (:func:`terra.steady_state`: the entry angle that carries the load, then
Eqs. 2 and 14-17) with two optional changes to its pressure-sinkage law p(z):

Slip-dependent sinkage exponent (Ding et al. 2011)
    The exponent of Bekker's Eq. (1) grows with the slip, n(s) = n + n_1 s (n_1 = 0: law off):

    .. math:: p(z) = \left(\frac{k_c}{b} + k_\phi\right) z^{\,n + n_1 s}

Multipass (a wheel in the ruts of the wheels ahead)
    A wheel whose width overlaps the rut of a wheel ahead of it (|y_i - y_j| < b, x_j > x_i) reloads the soil
    that wheel left: Wong's unloading-reloading line (:mod:`terra.multipass`), with the local sinkage z'
    measured from the rut surface z_s, as terra's :class:`terra.interface.SoftSoilContact` does, on the means
    over the wheel's width of the strips s under it (shares f_is):

    .. math::

        p(z') = p_{reload}(\bar z_s + z'), \qquad \bar z_s = \sum_s f_{is}\,(z_{u,s} - p_{u,s} / k_{u,s}),
        \qquad k_{u,s} = k_0 + A_u z_{u,s}, \qquad \bar z_u = \sum_s f_{is} z_{u,s}, \ \bar p_u, \ \bar k_u, \ \bar h

    The ground across the wheels is cut into lateral strips at the wheels' side edges y_i +- b/2. The loading
    state (z_u, p_u) of a strip is that of the soil after every wheel over it has passed, in the order they
    passed: a pass to the total depth z_t = z_s + z' > z_u leaves z_u = z_t and p_u = p_virgin(z_t); a shallower
    pass leaves the state unchanged. A wheel reads the mean over its width of its strips' z_s, z_u, p_u, k_u (and
    of the shear h they keep; virgin strips 0, 0, 0, k_0), as the dynamic model's contact reads the deformable
    terrain's cells across its width (:func:`terra.contact_frame.contact_geometry`): a wheel a fraction f of whose
    width lies in the rut ahead meets f of that rut. The reported sinkage is the total depth below the
    undisturbed surface, z_s + z'.

Repetitive shear in the rut (:mod:`terra.repetitive_shear`, as the dynamic model's terrain keeps it)
    The rut also keeps the shear displacement h that the last wheel over it left at its exit; the
    following wheel mobilises Janosi-Hanamoto's stress at j_m = |j| + h (1 - exp(-|j| / K_e)) with
    K_e = ``shear_reload`` K (``terra.steady_state(..., shear_history=(h, 0, K_e))``), and itself leaves, at its
    exit (rim angle -theta_2), Eq. (12) continued from the history:

    .. math::

        j_{exit} = r_s\left[(\theta_1 + \theta_2)\rho - (\sin\theta_1 + \sin\theta_2)(\rho - s_x)\right],
        \qquad h_{next} = j_{exit} + h\left(1 - e^{-j_{exit}/K_e}\right)

Wheels are evaluated by rank (rank 0: no wheel ahead overlaps it; rank r: every wheel ahead has rank < r), one
:func:`terra.steady_state` call per rank, vectorised over any leading shape.

Symbol table
------------
=========  ====================  =====================================================  ==========
symbol     Python name           meaning                                                SI unit
=========  ====================  =====================================================  ==========
N_i        ``loads``             normal load of wheel i                                 N
s          ``slip``              slip of the wheel                                      1
n_1        ``slip_sinkage``      growth of the sinkage exponent with slip               1
z'         ``local_sinkage``     sinkage below the local (rutted) surface               m
z_s        ``rut_depth``         rut left by the wheels ahead                           m
z_u, p_u   ``z_u, p_u``          largest depth so far and its pressure                  m, Pa
f_is       ``cover``             fraction of wheel i's width over strip s               1
h          ``history``           shear displacement the rut keeps (along the heading)   m
K_e        ``K_e``               elastic reloading displacement, shear_reload K         m
k_0, A_u   ``repetitive``        Wong's unloading slope k_u = k_0 + A_u z_u             Pa/m, Pa/m^2
F_d, M     ``drawbar_pull, torque``  drawbar pull and drive torque                      N, N m
=========  ====================  =====================================================  ==========

References
----------
L. Ding, H. Gao, Z. Deng, K. Nagatani, K. Yoshida (2011). Experimental study and analysis on driving wheels'
performance for planetary exploration rovers moving in deformable soil. J. Terramechanics 48(1), 27-45
(n = n_0 + n_1 s).
J. Y. Wong (2001). Theory of Ground Vehicles, 3rd ed., Sect. 2.4 (repetitive loading).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import terra
from terra.combined_shear import shear_displacement_vector, slip_ratios
from terra.multipass import RepetitiveLoading, reloading_pressure, rut_depth
from terra.repetitive_shear import reloaded_displacement

__all__ = ["RutLayout", "WheelStates", "rut_layout", "no_ruts", "wheel_steady_states"]


@dataclass(frozen=True)
class RutLayout:
    """Which wheels run in which ruts: for each wheel, the wheels ahead whose ruts it overlaps, in passing order,
    and the lateral strips of ground under each wheel.

    Attributes
    ----------
    ahead : tuple of tuples of int, length 6
        ``ahead[i]``: indices of the wheels whose ruts wheel i's width overlaps, front-most first.
    ranks : tuple of tuples of int
        Wheels grouped by rank (0: on fresh soil), evaluated group after group.
    cover : ndarray (6, n_s), optional
        f_is, the fraction of wheel i's width over strip s (rows sum to 1). Default: one strip per line of
        wheels, wheel i wholly in the ruts of ``ahead[i]`` (and they in each other's).

    Examples
    --------
    >>> no_ruts().ranks
    ((0, 1, 2, 3, 4, 5),)
    >>> RutLayout(((), (), (0,), (1,), (0, 2), (1, 3)), ((0, 1), (2, 3), (4, 5))).cover.tolist()
    [[1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.0, 1.0]]
    """

    ahead: tuple
    ranks: tuple
    cover: np.ndarray = None

    def __post_init__(self):
        if self.cover is None:
            # one strip per line: the wheels joined by "in the rut of", each wholly on its line's strip
            line = list(range(6))

            def root(i):
                while line[i] != i:
                    i = line[i]
                return i

            for i, js in enumerate(self.ahead):
                for j in js:
                    line[root(i)] = root(j)
            roots = sorted({root(i) for i in range(6)})
            cover = np.zeros((6, len(roots)))
            cover[np.arange(6), [roots.index(root(i)) for i in range(6)]] = 1.0
            object.__setattr__(self, "cover", cover)
        cover = np.asarray(self.cover, dtype=float)
        if (cover.ndim != 2 or cover.shape[0] != 6 or not np.all(np.isfinite(cover)) or np.any(cover < 0.0)
                or not np.allclose(cover.sum(axis=1), 1.0, rtol=0.0, atol=1e-9)):
            raise ValueError(f"cover must be a (6, n_s) array of shares >= 0 whose rows sum to 1 (each wheel's "
                             f"width over the strips), got shape {cover.shape}")
        object.__setattr__(self, "cover", cover)


def no_ruts() -> RutLayout:
    """Every wheel on fresh soil (multipass off).

    Examples
    --------
    >>> no_ruts().ahead
    ((), (), (), (), (), ())
    """
    return RutLayout(((),) * 6, (tuple(range(6)),))


def rut_layout(centres, width: float) -> RutLayout:
    """The :class:`RutLayout` of wheels at ``centres`` (6, 3) [m] (x forward, y left) of width ``width`` [m].

    Wheel j is ahead of wheel i in its rut when x_j > x_i and their widths overlap, |y_i - y_j| < b; the strips
    are cut at every wheel's side edges y_j +- b/2, and f_is is the share of wheel i's width over strip s.

    Examples
    --------
    MER's placeholder layout: the middle wheels (track 1.242 m) run 0.068 m outboard of the front wheels' ruts
    (track 1.106 m), 1 - 0.068 / 0.16 = 57.5 % of their width in them; the rear wheels in both:

    >>> centres = [[0.569, 0.553, 0], [0.569, -0.553, 0], [-0.046, 0.621, 0], [-0.046, -0.621, 0],
    ...            [-0.605, 0.553, 0], [-0.605, -0.553, 0]]
    >>> layout = rut_layout(centres, 0.16)
    >>> layout.ahead[2], layout.ahead[4], layout.ranks
    ((0,), (0, 2), ((0, 1), (2, 3), (4, 5)))
    >>> round(float(layout.cover[2] @ (layout.cover[0] > 0)), 12)      # the middle wheel's share of the front rut
    0.575
    >>> rut_layout(centres, 0.06).ahead[2]                  # narrower wheels: the middle ones miss the ruts
    ()
    """
    c = np.asarray(centres, dtype=float)
    if c.shape != (6, 3) or not np.all(np.isfinite(c)):
        raise ValueError(f"centres must be a finite (6, 3) array, got shape {c.shape}")
    if not (np.isfinite(width) and width > 0.0):
        raise ValueError(f"wheel width must be finite and > 0 m, got {width!r}")
    ahead = []
    for i in range(6):
        js = [j for j in range(6) if c[j, 0] > c[i, 0] and abs(c[i, 1] - c[j, 1]) < width]
        ahead.append(tuple(sorted(js, key=lambda j: -c[j, 0])))
    rank = [0] * 6
    for i in sorted(range(6), key=lambda i: -c[i, 0]):
        rank[i] = 1 + max((rank[j] for j in ahead[i]), default=-1)
    ranks = tuple(tuple(i for i in range(6) if rank[i] == r) for r in range(max(rank) + 1))
    # the strips between the wheels' side edges, and f_is = |strip s within wheel i| / b
    edges = np.unique(np.concatenate([c[:, 1] - 0.5 * width, c[:, 1] + 0.5 * width]))
    lo = np.maximum(edges[None, :-1], c[:, 1, None] - 0.5 * width)
    hi = np.minimum(edges[None, 1:], c[:, 1, None] + 0.5 * width)
    cover = np.maximum(hi - lo, 0.0) / width
    return RutLayout(tuple(ahead), ranks, cover)


@dataclass(frozen=True)
class WheelStates:
    """Steady states of the six wheels, arrays of the input shape (..., 6).

    Attributes
    ----------
    drawbar_pull : F_d [N]
    torque : drive torque M [N m]
    sinkage : depth below the undisturbed surface, z_s + z' [m]
    rut_depth : z_s [m] (0 on fresh soil)

    Examples
    --------
    >>> w = wheel_steady_states(terra.wheels.MER, terra.soils.get("dry_sand"), np.full(6, 80.0), np.full(6, 0.2))
    >>> w.sinkage.shape, bool(np.all(w.rut_depth == 0.0))
    ((6,), True)
    """

    drawbar_pull: np.ndarray
    torque: np.ndarray
    sinkage: np.ndarray
    rut_depth: np.ndarray


def _virgin_law(wheel, soil, exponent):
    """Bekker's Eq. (1) with a per-element exponent (..., 1), Ding's n + n_1 s."""
    modulus = soil.k_c / wheel.width + soil.k_phi

    def virgin(z):
        # Bekker pressure-sinkage, Eq. (1), with Ding's exponent: p = (k_c/b + k_phi) z^(n + n_1 s)
        return modulus * np.maximum(z, 0.0) ** exponent
    return virgin


def _exit_shear(wheel, state, slip, history, K_e):
    """Shear displacement a wheel leaves at its exit, -theta_2 (module docstring), continued from ``history``."""
    s = np.asarray(slip, dtype=float)
    # the paper's slip as ratios at unit speed: driving r omega = 1, v_x = 1 - s; skidding v_x = 1, r omega = 1 + s
    rolling, slip_x, _ = slip_ratios(np.where(s >= 0.0, 1.0, 1.0 + s), np.where(s >= 0.0, 1.0 - s, 1.0), 0.0, 0.0)
    theta_1, theta_2 = np.asarray(state.entry_angle), np.asarray(state.exit_angle)
    # Eq. (12) at the exit: j_x = r_s [(Delta - C) rho + C s_x], Delta = theta_1 + theta_2
    j_exit, _ = shear_displacement_vector(-theta_2, theta_1, theta_2, rolling, slip_x, 0.0, wheel.radius,
                                          wheel.shear_radius)
    # what the rut keeps: j_m = |j| + h_par (1 - exp(-|j| / K_e)) along j (terra.repetitive_shear)
    return np.sign(j_exit) * reloaded_displacement(j_exit, 0.0, history, 0.0, K_e)


def wheel_steady_states(wheel, soil, loads, slip, *, layout: RutLayout | None = None, slip_sinkage: float = 0.0,
                        repetitive: RepetitiveLoading | None = None) -> WheelStates:
    """Steady states of six wheels at ``loads`` (..., 6) [N] and ``slip`` (..., 6) [-] (module docstring).

    Parameters
    ----------
    wheel : terra.Wheel
    soil : terra.Soil
    loads, slip : array_like, shape (..., 6)
        Normal loads (> 0) and slips (in [-1, 1]) in the order FL, FR, ML, MR, RL, RR.
    layout : RutLayout, optional
        Which wheels follow which ruts; None: every wheel on fresh soil.
    slip_sinkage : float
        n_1 of the sinkage exponent n + n_1 s, in [0, 2] (0: law off).
    repetitive : terra.multipass.RepetitiveLoading
        Wong's unloading slope and the rut's shear reloading K_e / K; required when ``layout`` puts a wheel in a
        rut.

    Examples
    --------
    On fresh soil with the law off this is terra's steady state wheel by wheel. A wheel in the rut of an
    identical wheel ahead reloads soil that is already compacted: it sinks only a little below the rut floor
    (its total depth is still the larger), so its contact arc is short and it pulls less at the same slip:

    >>> sand = terra.soils.get("dry_sand")
    >>> fresh = wheel_steady_states(terra.wheels.MER, sand, np.full(6, 100.0), np.full(6, 0.3))
    >>> one = terra.steady_state(terra.wheels.MER, sand, 100.0, 0.3)
    >>> bool(np.allclose(fresh.drawbar_pull, one.drawbar_pull)), bool(np.allclose(fresh.sinkage, one.sinkage))
    (True, True)
    >>> line = RutLayout(((), (), (0,), (1,), (0, 2), (1, 3)), ((0, 1), (2, 3), (4, 5)))
    >>> ruts = wheel_steady_states(terra.wheels.MER, sand, np.full(6, 100.0), np.full(6, 0.3), layout=line,
    ...                            repetitive=RepetitiveLoading(2e7, 5e8))
    >>> bool(ruts.sinkage[4] > ruts.sinkage[0])
    True

    The rut also keeps the shear the wheel ahead mobilised: with a reloading displacement K_e of 0.1 K the
    following wheels reach the soil's strength almost at once and pull more than the front wheel at the same slip
    (Holm 1969); with a K_e so large that the history is never recovered, the compacted rut alone pulls less:

    >>> bool(ruts.drawbar_pull[4] > ruts.drawbar_pull[0])
    True
    >>> plain = wheel_steady_states(terra.wheels.MER, sand, np.full(6, 100.0), np.full(6, 0.3), layout=line,
    ...                             repetitive=RepetitiveLoading(2e7, 5e8, shear_reload=1e9))
    >>> bool(plain.drawbar_pull[4] < plain.drawbar_pull[0] < ruts.drawbar_pull[4])
    True
    """
    N = np.asarray(loads, dtype=float)
    s = np.broadcast_to(np.asarray(slip, dtype=float), N.shape)
    if N.shape[-1:] != (6,):
        raise ValueError(f"loads must have shape (..., 6), got {N.shape}")
    if not (np.isfinite(slip_sinkage) and 0.0 <= slip_sinkage <= 2.0):
        raise ValueError(f"slip-sinkage coefficient n_1 must lie in [0, 2], got {slip_sinkage!r}")
    layout = no_ruts() if layout is None else layout
    if any(layout.ahead) and repetitive is None:
        raise ValueError("a wheel runs in a rut: give the repetitive-loading law (Wong's k_0, A_u)")
    DP, M, z, z_rut = (np.zeros(N.shape) for _ in range(4))
    # loading state (z_u, p_u) and exit shear h of each lateral strip of ground, as the wheels pass rank by rank
    cover = layout.cover
    strips = N.shape[:-1] + (cover.shape[1],)
    z_u_strip, p_u_strip, h_strip = np.zeros(strips), np.zeros(strips), np.zeros(strips)
    K_e = None if repetitive is None else repetitive.shear_reload * soil.K
    for group in layout.ranks:
        g = list(group)
        exponent = (soil.n + slip_sinkage * s[..., g])[..., None]
        virgin = _virgin_law(wheel, soil, exponent)
        f = cover[g].T                                              # (n_s, len(g)): the group's shares
        # width mean over the strips: z_u = sum_s f_is z_u,s, the same for p_u and the shear h they keep
        z_u, p_u, h = z_u_strip @ f, p_u_strip @ f, h_strip @ f
        law = None
        z_s = np.zeros_like(z_u)
        if np.any(z_u > 0.0):
            # Wong's unloading line of each strip: k_u = k_0 + A_u z_u (k_0 on virgin soil), rut z_s = z_u - p_u / k_u
            k_u_strip = repetitive.unloading_stiffness(z_u_strip)
            z_s = rut_depth(z_u_strip, p_u_strip, k_u_strip) @ f
            # ... their means across each wheel (k_u: that of virgin soil where nothing passed)
            k_u = np.where(z_u > 0.0, k_u_strip @ f, repetitive.k_0)
            zs, zu, pu, ku = (a[..., None] for a in (z_s, z_u, p_u, k_u))

            def law(zp, zs=zs, zu=zu, pu=pu, ku=ku, virgin=virgin):
                # Wong's reloading in the rut: depth below the undisturbed surface is z_s + z'
                return reloading_pressure(zs + zp, zu, pu, ku, virgin)
        elif slip_sinkage:
            law = virgin
        history = (h, 0.0, K_e) if np.any(h != 0.0) else None
        state = terra.steady_state(wheel, soil, N[..., g], s[..., g], pressure=law, shear_history=history)
        h_exit = _exit_shear(wheel, state, s[..., g], h, 1.0 if K_e is None else K_e)
        DP[..., g], M[..., g] = state.drawbar_pull, state.torque
        z_rut[..., g] = z_s
        z[..., g] = z_s + state.sinkage
        # what each wheel leaves on the strips under it: a pass deeper than a strip's z_u loads it along the virgin
        # curve, a shallower one reloads it elastically; the strips keep the shear of the last wheel over them
        own = z[..., g]
        p_own = virgin(own[..., None])[..., 0]
        for k, i in enumerate(g):
            under = cover[i] > 0.0
            deeper = own[..., k, None] > z_u_strip[..., under]
            z_u_strip[..., under] = np.where(deeper, own[..., k, None], z_u_strip[..., under])
            p_u_strip[..., under] = np.where(deeper, p_own[..., k, None], p_u_strip[..., under])
            h_strip[..., under] = h_exit[..., k, None]
    return WheelStates(DP, M, z, z_rut)
