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
    fraction = np.where(span > 0.0, (theta_1 - theta_k) / np.where(span > 0.0, span, 1.0), 1.0)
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
    # the region ends (theta_1, theta_m, theta_2, front breaks, rear breaks) as one row per wheel ...
    ends = np.empty(lead + (3 + 2 * n_b,))
    ends[..., 0:1], ends[..., 1:2], ends[..., 2:3] = theta_1, theta_m, theta_2
    if n_b:
        ends[..., 3:3 + n_b], ends[..., 3 + n_b:] = front, rear
    # ... times the coefficients of every node and weight (:func:`rule_coefficients`): one product
    rule = ends @ rule_coefficients(n_b)
    n = rule.shape[-1] // 2
    theta, w = rule[..., :n], rule[..., n:]
    sunk = theta_1 > 0
    if not sunk.all():
        # no rear arc behind a wheel that has not sunk in
        np.multiply(w[..., n // 2:], sunk, out=w[..., n // 2:])
    return theta, w


@lru_cache(maxsize=8)
def rule_coefficients(n_breaks: int) -> np.ndarray:
    r"""Coefficients of the nodes and weights of :func:`contact_rule` in the region ends: every node and every
    weight is a linear combination of θ_1, θ_m, θ_2 and the breaks, so the rule is ``ends @ coefficients``.

    Rows: θ_1, θ_m, θ_2, the front breaks b_1..b_B, the rear breaks c_1..c_B; columns: the nodes, then the
    weights, in the order of :func:`contact_rule`. The end-clustered pieces are

    .. math:: \theta = (1 - u^3)\,\theta_1 + u^3 b_1, \quad w = 3u^2 w_u (\theta_1 - b_1) \quad\text{(front)},
              \qquad \theta = -(1 - u^3)\,\theta_2 + u^3 c_1, \quad w = 3u^2 w_u (c_1 + \theta_2)
              \quad\text{(rear)}

    (b_1 = c_1 = θ_m without breaks), the plain pieces between lo and hi :math:`\theta = (1 - v)\,lo + v\,hi`,
    :math:`w = w_v (hi - lo)`.

    Examples
    --------
    >>> c = rule_coefficients(1)
    >>> c.shape                         # (theta_1, theta_m, theta_2, b_1, c_1) x (60 nodes, 60 weights)
    (5, 120)
    >>> rule = np.array([0.5, 0.2, 0.1, 0.3, 0.0]) @ c
    >>> round(float(rule[60:].sum()), 12), float(rule[:60].max()) <= 0.5    # the weights sum to theta_1 + theta_2
    (0.6, True)
    """
    n_half = N_NODES + n_breaks * N_PLAIN
    n = 2 * n_half
    c = np.zeros((3 + 2 * n_breaks, 2 * n))
    theta_1, theta_m, theta_2 = 0, 1, 2
    front = [3 + k for k in range(n_breaks)] + [theta_m]
    rear = [3 + n_breaks + k for k in range(n_breaks)] + [theta_m]
    # front end piece from theta_1 down to b_1, rear end piece from -theta_2 up to c_1
    ends = np.s_[:N_NODES]
    c[theta_1, ends], c[front[0], ends] = 1.0 - U3, U3
    c[theta_1, n:n + N_NODES], c[front[0], n:n + N_NODES] = DW, -DW
    ends = np.s_[n_half:n_half + N_NODES]
    c[theta_2, ends], c[rear[0], ends] = U3 - 1.0, U3
    c[theta_2, n + n_half:n + n_half + N_NODES], c[rear[0], n + n_half:n + n_half + N_NODES] = DW, DW
    # the plain pieces: front ones from hi = b_k down to lo = b_k+1 (theta_m last), rear ones from lo = c_k up
    pieces = [(front[k + 1], front[k], N_NODES + k * N_PLAIN) for k in range(n_breaks)]
    pieces += [(rear[k], rear[k + 1], n_half + N_NODES + k * N_PLAIN) for k in range(n_breaks)]
    for lo, hi, at in pieces:
        nodes = np.s_[at:at + N_PLAIN]
        c[lo, nodes], c[hi, nodes] = 1.0 - V, V
        nodes = np.s_[n + at:n + at + N_PLAIN]
        c[lo, nodes], c[hi, nodes] = -WV, WV
    c.setflags(write=False)
    return c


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
