r"""The quadrature rule of the contact integrals (Eqs. 14–17, the side force): region-wise Gauss–Legendre.

One rule for every contact integral in terra (:mod:`terra.contact`, :mod:`terra.lateral` and the fused kernel
:mod:`terra.batch_contact`), so that the public laws and the rover's hot path integrate on the same nodes.

The Wong–Reece normal stress σ behaves like a power :math:`(\theta_1 - \theta)^n` at the entry angle and like
:math:`(\theta + \theta_2)^n` at the exit, and has a kink at θ_m. The arc is therefore split at θ_m into a front
region :math:`[\theta_m, \theta_1]` and a rear region :math:`[-\theta_2, \theta_m]`. Each region may be split
further at *breaks*: where a skidding wheel's shear displacement reverses (τ has a jump in its second
derivative there), and where the pressure–sinkage law itself has a kink (:class:`KinkedLaw`: a rut's reloading
line meeting the virgin curve, the threshold sinkage of the rheological quasi-static curve). The piece that
holds the region's power-law end (θ_1 in front, −θ_2 behind) uses ``N_NODES`` Gauss–Legendre nodes after the
substitution

.. math:: \theta = \theta_1 - (\theta_1 - b_1) u^3 \quad\text{(front)}, \qquad
          \theta = -\theta_2 + (c_1 + \theta_2) u^3 \quad\text{(rear)},

which turns the end behaviour into :math:`u^{3n+2}` and restores fast convergence for every n > 0; the other
pieces are plain (``N_PLAIN`` nodes). Measured against scipy's quad: 3.5e-9 (the worst of the steady-state
benchmark's 200 points; 1.35e-9 with 24 and 12 nodes, 3.9e-8 with 16 and 8), 1e-10 split at a kink
(tests/terra/test_quadrature.py). The counts do not depend on the breaks, so a wheel integrates on the same
nodes alone and in a batch. A break that a wheel does not have sits at θ_m (a piece of zero width), so
that every wheel of a batch has the same number of nodes.

A break of the pressure law at sinkage :math:`z_k` lies at :math:`\theta_k = \arccos(\cos\theta_1 + z_k/r)` in
front and, behind, at the angle whose Wong–Reece image :math:`\theta^*` is θ_k (:func:`rear_image`); the rear
piece with parameter u then carries the stress of the front piece with the same u (:func:`shared_stress_index`),
so p(z) is evaluated once per pair.

Symbol table
------------
========  ==============  ===================================================  ======
symbol    Python          meaning                                              unit
========  ==============  ===================================================  ======
theta_1   ``theta_1``     entry angle                                          rad
theta_2   ``theta_2``     exit angle (magnitude)                               rad
theta_m   ``theta_m``     angle of maximum normal stress                       rad
b, c      ``front``,      breaks of the front and rear regions                 rad
          ``rear``
z_k       ``kink``        sinkage where the pressure law has a kink            m
u, v      --              Gauss–Legendre nodes on (0, 1)                       --
========  ==============  ===================================================  ======

References
----------
.. [1] P. J. Davis, P. Rabinowitz, *Methods of Numerical Integration*, 2nd ed., Academic Press, 1984
       (Gauss–Legendre rules; substitutions for algebraic end-point behaviour).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

#: Gauss–Legendre nodes on each piece that holds a power-law end (entry, exit), and on each plain piece.
N_NODES = 20
N_PLAIN = 10


def gauss_legendre_01(n: int):
    """Gauss–Legendre nodes and weights on (0, 1), n points.

    Examples
    --------
    >>> u, w = gauss_legendre_01(3)
    >>> round(float(w.sum()), 15), round(float((w * u**5).sum()), 15)      # exact to degree 2n - 1 = 5
    (1.0, 0.166666666666667)
    """
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


_U, _W = gauss_legendre_01(N_NODES)
#: end-clustered rule: nodes u^3 and weights w 3u^2 (the substitution theta = end + span u^3)
U3 = _U**3
DW = _W * 3.0 * _U**2
#: plain rule on (0, 1)
V, WV = gauss_legendre_01(N_PLAIN)


@dataclass(frozen=True)
class KinkedLaw:
    """A pressure–sinkage law p(z) with a kink at the sinkage ``kink`` (the quadrature splits the arc there).

    Parameters
    ----------
    law : callable
        p(z), Pa, for sinkage z in m (arrays; per-wheel parameters as (k, 1) arrays).
    kink : float or ndarray
        Sinkage of the kink below the wheel's local surface, m (shape () or (k, 1)); a value <= 0 means no kink.

    Examples
    --------
    >>> law = KinkedLaw(lambda z: 1e6 * np.maximum(z - 0.002, 0.0), 0.002)     # carries nothing above 2 mm
    >>> float(law(np.array(0.012)))
    10000.0
    """

    law: object
    kink: object

    def __call__(self, z):
        return self.law(z)


def kink_sinkage(pressure):
    """The kink sinkage of a pressure law (a :class:`KinkedLaw`), or None for a plain callable.

    Examples
    --------
    >>> kink_sinkage(lambda z: z) is None, kink_sinkage(KinkedLaw(lambda z: z, 0.01))
    (True, 0.01)
    """
    return pressure.kink if isinstance(pressure, KinkedLaw) else None


def front_break(theta_1, theta_m, z_k, radius: float):
    r"""Front-region angle of a kink at sinkage z_k: :math:`\theta_k = \arccos(\cos\theta_1 + z_k/r)`, where it
    lies inside :math:`(\theta_m, \theta_1)`, else θ_m (no break).

    Examples
    --------
    >>> t = front_break(0.5, 0.2, 0.13 * (np.cos(0.3) - np.cos(0.5)), 0.13)
    >>> round(float(t), 12), float(front_break(0.5, 0.2, 0.0, 0.13))
    (0.3, 0.2)
    """
    if isinstance(z_k, float) and z_k > 0.0:
        # one kink below the surface for every wheel: cos theta_1 + z_k / r > -1, only the upper clip can act
        theta_k = np.arccos(np.minimum(np.cos(theta_1) + z_k / radius, 1.0))
        return np.where((theta_k > theta_m) & (theta_k < theta_1), theta_k, theta_m)
    z_k = np.asarray(z_k, dtype=float)
    c = np.cos(theta_1) + z_k / radius
    # z(theta) = r (cos theta - cos theta_1) = z_k, solved for theta
    theta_k = np.arccos(np.minimum(np.maximum(c, -1.0), 1.0))
    inside = (z_k > 0.0) & (theta_k > theta_m) & (theta_k < theta_1)
    return np.where(inside, theta_k, theta_m)


def rear_image(theta_k, theta_1, theta_m, theta_2):
    r"""The rear-region angle whose Wong–Reece image θ* is the front angle θ_k (inverse of
    :func:`terra.stress_distribution.equivalent_front_angle`); θ_m maps to θ_m.

    .. math:: \theta = \frac{(\theta_1 - \theta_k)(\theta_m + \theta_2)}{\theta_1 - \theta_m} - \theta_2

    Examples
    --------
    >>> from terra.stress_distribution import equivalent_front_angle
    >>> t = rear_image(0.3, 0.5, 0.2, 0.1)
    >>> round(float(equivalent_front_angle(t, 0.5, 0.2, 0.1)), 12), float(rear_image(0.2, 0.5, 0.2, 0.1))
    (0.3, 0.2)
    """
    span = np.asarray(theta_1 - theta_m, dtype=float)
    positive = span > 0.0
    fraction = np.where(positive, (theta_1 - theta_k) / np.where(positive, span, 1.0), 1.0)
    # inverse Wong-Reece map: theta* = theta_1 - (theta + theta_2)/(theta_m + theta_2) (theta_1 - theta_m)
    theta = fraction * (theta_m + theta_2) - theta_2
    return theta


def contact_rule(theta_1, theta_m, theta_2, front, rear):
    r"""Nodes and weights of the contact arc :math:`[-\theta_2, \theta_1]` split at θ_m and at the breaks.

    Parameters
    ----------
    theta_1, theta_m, theta_2 : ndarray, shape (..., 1)
        Entry angle, angle of maximum stress and exit angle, rad (theta_2 may be a float).
    front : ndarray, shape (..., B)
        Breaks of the front region, in :math:`[\theta_m, \theta_1]`, **sorted in decreasing order**; a wheel
        without a break has θ_m there.
    rear : ndarray, shape (..., B)
        Breaks of the rear region, in :math:`[-\theta_2, \theta_m]`, sorted in increasing order, θ_m where absent.

    Returns
    -------
    theta, weights : ndarray, shape (..., 2 (N_NODES + B N_PLAIN))
        Front pieces first (N_NODES end-clustered nodes from θ_1, then B plain pieces), then the rear pieces
        (N_NODES from −θ_2, then B plain pieces). The rear arc exists only behind a wheel that has sunk in
        (θ_1 > 0): elsewhere its weights are 0.

    Examples
    --------
    Without breaks the rule integrates a power-law end to machine precision:

    >>> t1, tm = np.array([[0.5]]), np.array([[0.2]])
    >>> none = np.zeros((1, 0))
    >>> theta, w = contact_rule(t1, tm, 0.0, none, none)
    >>> theta.shape, round(float((w * np.maximum(0.5 - theta, 0) ** 1.3).sum() / (0.5 ** 2.3 / 2.3)), 12)
    ((1, 40), 1.0)
    """
    n_b = front.shape[-1]
    shapes = [getattr(a, "shape", ())[:-1] for a in (theta_1, theta_m, theta_2, front, rear)]
    lead = shapes[0]
    if any(s != lead for s in shapes[1:] if s):
        lead = np.broadcast_shapes(*shapes)
    # the region ends (theta_1, theta_m, -theta_2, front breaks, rear breaks) as one row per wheel ...
    ends = np.empty(lead + (3 + 2 * n_b,))
    ends[..., 0:1], ends[..., 1:2], ends[..., 2:3] = theta_1, theta_m, -theta_2
    if n_b:
        ends[..., 3:3 + n_b], ends[..., 3 + n_b:] = front, rear
    # ... gathered onto the nodes as the start and the signed length of each node's piece (:func:`rule_pieces`):
    # theta = start + length * node, w = length * weight (theta_1 - (theta_1 - b_1) u^3 and 3 u^2 w_u (theta_1 - b_1)
    # at the front end, the same numbers as piece by piece)
    pieces = rule_pieces(n_b)
    start = np.take(ends, pieces.start, axis=-1)
    length = np.take(ends, pieces.end, axis=-1) - start
    theta, w = start + length * pieces.node, length * pieces.weight
    sunk = theta_1 > 0
    if not sunk.all():
        # no rear arc behind a wheel that has not sunk in
        n_half = theta.shape[-1] // 2
        np.multiply(w[..., n_half:], sunk, out=w[..., n_half:])
    return theta, w


@dataclass(frozen=True)
class RulePieces:
    """Where each node of :func:`contact_rule` lies: on the piece from the region end ``start`` to ``end``
    (columns of (theta_1, theta_m, -theta_2, front breaks, rear breaks)), at ``node`` (u^3 or v) of its length, with
    the weight ``weight`` per unit (signed) length. Arrays of shape (2 (N_NODES + B N_PLAIN),).

    Examples
    --------
    >>> p = rule_pieces(0)                      # no breaks: theta_1 -> theta_m, then -theta_2 -> theta_m
    >>> sorted(set(p.start.tolist())), sorted(set(p.end.tolist())), p.node.shape
    ([0, 2], [1], (40,))
    """

    start: np.ndarray
    end: np.ndarray
    node: np.ndarray
    weight: np.ndarray


@lru_cache(maxsize=8)
def rule_pieces(n_breaks: int) -> RulePieces:
    r"""The pieces of :func:`contact_rule` with ``n_breaks`` breaks per region, node by node.

    Every node is :math:`\theta = s + (e - s)\,x` and its weight :math:`w = (e - s)\,\omega` on the piece from s
    to e: the front end piece runs from θ_1 to b_1 with x = u^3, ω = −3u^2 w_u (so θ = θ_1 − (θ_1 − b_1) u^3,
    w = 3u^2 w_u (θ_1 − b_1)), the rear end piece from −θ_2 to c_1 with x = u^3, ω = 3u^2 w_u, the plain pieces
    from lo to hi with x = v, ω = w_v (b_1 = c_1 = θ_m without breaks).

    Examples
    --------
    >>> p = rule_pieces(1)          # the first node on theta_1 -> b_1, the last on c_1 -> theta_m
    >>> p.start.shape, int(p.start[0]), int(p.end[0]), int(p.start[-1]), int(p.end[-1])
    ((60,), 0, 3, 4, 1)
    """
    theta_1, theta_m, minus_theta_2 = 0, 1, 2
    front = [3 + k for k in range(n_breaks)] + [theta_m]
    rear = [3 + n_breaks + k for k in range(n_breaks)] + [theta_m]
    ones, plain = np.ones(N_NODES, dtype=np.intp), np.ones(N_PLAIN, dtype=np.intp)
    # front: the end piece theta_1 -> b_1, then b_k+1 -> b_k (lo -> hi); rear: -theta_2 -> c_1, then c_k -> c_k+1
    start = [theta_1 * ones] + [front[k + 1] * plain for k in range(n_breaks)]
    end = [front[0] * ones] + [front[k] * plain for k in range(n_breaks)]
    start += [minus_theta_2 * ones] + [rear[k] * plain for k in range(n_breaks)]
    end += [rear[0] * ones] + [rear[k + 1] * plain for k in range(n_breaks)]
    node = [U3] + [V] * n_breaks
    weight = [-DW] + [WV] * n_breaks + [DW] + [WV] * n_breaks
    pieces = RulePieces(np.concatenate(start), np.concatenate(end), np.concatenate(node + node),
                        np.concatenate(weight))
    for a in (pieces.start, pieces.end, pieces.node, pieces.weight):
        a.setflags(write=False)
    return pieces


@lru_cache(maxsize=8)
def shared_stress_index(n_breaks: int) -> np.ndarray:
    """Column index that spreads the stress of the front nodes onto all nodes of :func:`contact_rule` when the
    rear breaks are the Wong–Reece images of the front breaks (:func:`rear_image`): the rear end-clustered node u
    carries the stress of the front node u, the rear plain node v that of the front plain node 1 - v.

    Examples
    --------
    >>> idx = shared_stress_index(1)
    >>> idx.shape, int(idx[N_NODES + N_PLAIN]), int(idx[-1])
    ((60,), 0, 20)
    """
    n_e, n_p = N_NODES, N_PLAIN
    front = list(range(n_e + n_breaks * n_p))
    rear = list(range(n_e))
    for k in range(n_breaks):
        # the rear plain piece k is the Wong-Reece image of the front plain piece k, traversed backwards
        start = n_e + k * n_p
        rear += list(range(start + n_p - 1, start - 1, -1))
    return np.array(front + rear, dtype=np.intp)
