r"""Contact frame on the road-tangential plane, penetration, contact velocities and the regularised slip.

The geometry every wheel–ground model of :mod:`terra.interface` shares (see that module for the protocol).
With the terrain normal n and the axle direction y_w (the carrier's y axis, world coordinates):

.. math::

    d = \frac{n - (n\cdot y_w) y_w}{|n - (n\cdot y_w) y_w|}, \quad q = c - r d, \quad
    z = (h(q) - q_z) n_z, \quad P = q + z n, \quad
    e_x = \frac{y_w \times n}{|y_w \times n|}, \quad e_y = n \times e_x

(q the lowest rim point towards the ground, z the penetration below the local surface, P the contact point; the
normal is sampled below the centre, then at q, one fixed-point step), and the velocities v_x = v.e_x,
v_y = v.e_y, v_n = v.n, spin omega = w.y_w.

On a terrain with memory (ruts, :class:`terra.terrain.DeformableTerrain`) and a wheel of width b, the rut depth in
h(q) and the soil memory are their mean across the wheel, over the segment q + s b e_y, -1/2 <= s <= 1/2
(:meth:`terra.terrain.DeformableTerrain.height_and_memory`): a wheel partly over a rut rests on what lies under
its whole width, not on the cell under its mid-plane (the lateral counterpart of the effective road height a
tyre's enveloping model takes over its contact patch). The undeformed surface is read at q.

Symbol table
------------
=======  ============  ====================================================  ======
symbol   Python        meaning                                               unit
=======  ============  ====================================================  ======
c        ``centre``    wheel centre                                          m
q        ``q``         lowest rim point towards the ground                   m
P        ``point``     contact point on the surface                          m
n        ``n``         terrain normal at q                                   --
z        ``z``         penetration (sinkage below the local surface)         m
v_x      ``v_x``       centre velocity along e_x                             m/s
v_y      ``v_y``       centre velocity along e_y                             m/s
v_n      ``v_n``       centre velocity along n                               m/s
omega    ``omega``     wheel spin about the axle                             rad/s
i        ``slip``      signed longitudinal slip                              --
=======  ============  ====================================================  ======

References
----------
.. [1] ASTRA 2006 paper, Fig. 7 (tyre coordinate system e_H on the road) and Eqs. (3)–(5) (slip).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_add = np.add.reduce          # ndarray.sum without the Python wrapper (hot path)


def cross_rows(a, b):
    """Row-wise cross product of (k, 3) arrays, a x b (np.cross is slow for small arrays): with the columns
    repeated, [1:4] and [2:5] are the cyclic shifts (a_y, a_z, a_x) and (a_z, a_x, a_y), as views.

    Examples
    --------
    >>> cross_rows(np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]])).tolist()
    [[0.0, 0.0, 1.0]]
    """
    # [a, a, b, b] in one array: a's shifts at [1:4], [2:5], b's at [7:10], [8:11]
    ab = np.concatenate([a, a, b, b], axis=1)
    return ab[:, 1:4] * ab[:, 8:11] - ab[:, 2:5] * ab[:, 7:10]


@dataclass(frozen=True, slots=True)
class ContactGeometry:
    """Contact frame, penetration and velocities of k wheels (:func:`contact_geometry`).

    Attributes
    ----------
    point : ndarray, shape (k, 3)
        Contact point P on the surface, world frame, m.
    frame : ndarray, shape (k, 3, 3)
        Columns e_x, e_y, n in world coordinates.
    z : ndarray, shape (k,)
        Penetration below the local surface, m.
    v_x, v_y, v_n : ndarray, shape (k,)
        Centre velocity along e_x, e_y, n, m/s.
    omega : ndarray, shape (k,)
        Spin about the axle, rad/s.
    centre : ndarray, shape (k, 3)
        Wheel centres, m.
    rotation : ndarray, shape (k, 3, 3)
        Carrier-to-world rotations.
    in_contact : ndarray of bool, shape (k,)
        z > 0: the wheel is in the soil.
    touching : bool
        Every wheel is in the soil (``in_contact.all()``).
    memory : terra.terrain.SoilMemory or None
        What the soil remembers at the lowest rim points' (x, y), read with the height there from one reading of a
        terrain's cells (a terrain with ``height_and_memory``); None for a terrain without memory.

    Examples
    --------
    >>> from terra.terrain import FlatSurface, Terrain
    >>> g = contact_geometry([[0.0, 0.0, 0.12]], [np.eye(3)], [[0.05, 0, 0]], [[0, 0.5, 0]], 0.13,
    ...                      Terrain(FlatSurface(0.0), None))
    >>> isinstance(g, ContactGeometry), g.frame.shape, float(g.v_x[0])
    (True, (1, 3, 3), 0.05)
    """

    point: np.ndarray
    frame: np.ndarray
    z: np.ndarray
    v_x: np.ndarray
    v_y: np.ndarray
    v_n: np.ndarray
    omega: np.ndarray
    centre: np.ndarray
    rotation: np.ndarray
    in_contact: np.ndarray
    touching: bool
    memory: object = None


def contact_geometry(positions, rotations, velocities, angular_velocities, radius: float,
                     terrain, width=None) -> ContactGeometry:
    """Contact frame, penetration and velocities for k wheels (arrays (k, 3), (k, 3, 3), (k, 3), (k, 3)).

    Returns a :class:`ContactGeometry`. See the module docstring.

    Parameters
    ----------
    positions, rotations, velocities, angular_velocities : array_like
        Wheel centres (k, 3), m; carrier-to-world rotations (k, 3, 3) (only the axle column enters);
        centre velocities (k, 3), m/s; wheel angular velocities (k, 3), rad/s; world frame.
    radius : float
        Wheel radius r, m.
    terrain : terrain
        Anything with ``normal(x, y)`` and ``height(x, y)``, or ``height_and_memory(x, y, lateral, width)``
        (:mod:`terra.terrain`).
    width : float, optional
        Wheel width b, m: a terrain with memory is read across it (its mean, see the module docstring); None: at
        the mid-plane point q.

    Returns
    -------
    ContactGeometry

    Examples
    --------
    >>> import terra
    >>> from terra.terrain import FlatSurface, Terrain
    >>> g = contact_geometry([[0.0, 0.0, 0.12]], [np.eye(3)], [[0.05, 0.01, 0.0]], [[0.0, 0.5, 0.0]], 0.13,
    ...                      Terrain(FlatSurface(0.0), None))
    >>> round(float(g.z[0]), 12), g.point[0].tolist(), float(g.v_y[0]), float(g.omega[0])
    (0.01, [0.0, 0.0, 0.0], 0.01, 0.5)
    """
    c = np.asarray(positions, dtype=float)
    rotation = np.asarray(rotations, dtype=float)
    y_w = rotation[:, :, 1]
    n = terrain.normal(c[:, 0], c[:, 1])
    # lowest rim point towards the ground: in the wheel plane, opposite to the normal (one fixed-point step)
    d = n - _add(n * y_w, axis=1, keepdims=True) * y_w
    d /= np.sqrt(_add(d * d, axis=1, keepdims=True))
    q = c - radius * d
    q_x, q_y = q[:, 0], q[:, 1]
    n = terrain.normal(q_x, q_y)
    e_x = cross_rows(y_w, n)
    e_x /= np.sqrt(_add(e_x * e_x, axis=1, keepdims=True))
    e_y = cross_rows(n, e_x)
    height_and_memory = getattr(terrain, "height_and_memory", None)
    if height_and_memory is None:
        h, memory = terrain.height(q_x, q_y), None
    elif width is None:
        # a terrain with memory: the height and the soil memory at (q_x, q_y) from one reading of its cells
        h, memory = height_and_memory(q_x, q_y)
    else:
        # ... their mean across the wheel, along e_y (its horizontal components) over the width b
        h, memory = height_and_memory(q_x, q_y, e_y[:, :2], width)
    # penetration of the lowest rim point below the tangent plane through (q_x, q_y, h(q))
    z = (h - q[:, 2]) * n[:, 2]
    frame = np.concatenate([e_x[:, :, None], e_y[:, :, None], n[:, :, None]], axis=2)
    # v_x = v.e_x, v_y = v.e_y, v_n = v.n (one product with the frame)
    v_c = _add(np.asarray(velocities, dtype=float)[:, :, None] * frame, axis=1)
    in_contact = z > 0
    return ContactGeometry(point=q + z[:, None] * n, frame=frame, z=z, v_x=v_c[:, 0], v_y=v_c[:, 1], v_n=v_c[:, 2],
                           omega=_add(np.asarray(angular_velocities, dtype=float) * y_w, axis=1), centre=c,
                           rotation=rotation, in_contact=in_contact, touching=bool(in_contact.all()), memory=memory)


#: half-width delta of the C^1 corner where the slip saturates at +-1 (see :func:`regularised_slip`)
SLIP_CORNER = 0.05


def regularised_slip(v_x, omega, radius: float, speed_floor: float):
    r"""Slip of Eqs. (3)–(5) (errata convention) floored at ``speed_floor``, and the forward-rolling weight.

    Returns (slip, weight):

    .. math::

        i = \operatorname{sat}\left(\frac{r\omega - v_x}{\max(|r\omega|, |v_x|, v_{floor})}\right),
        \qquad
        w_l = \frac{1}{2}\left(1 + \frac{v_x + r\omega}{\max(|v_x| + |r\omega|, v_{floor})}\right),
        \qquad
        w = 3 w_l^2 - 2 w_l^3

    sat is the saturation to [-1, 1] with a C^1 corner of half-width delta = ``SLIP_CORNER``: sat(x) = x for |x| <=
    1 - delta, sign(x) for |x| >= 1 + delta, and x - sign(x)(|x| - 1 + delta)^2 / (4 delta) between (a hard clip
    would put a kink in the forces where a spinning wheel's centre stops, v_x = 0, and stall a stiff integrator
    there; the corner changes the slip only above 1 - delta). i is the slip of a wheel rolling forwards; the same
    wheel seen rolling backwards (x mirrored) has slip -i. A wheel–soil law F(i) that is not odd in the slip
    (compaction resistance opposes the travel) is evaluated for both and blended, F = w F(i) + (1 - w)
    F_mirror(-i). w is 1 where the centre and the rim both move forwards, 0 where both move backwards, and varies
    continuously through the two quadrants where they move in opposite directions (a wheel spinning forwards while
    the rover slides back downhill: no jump between the two branches; the smoothing w(w_l) has zero slope at 0 and
    1, so that the blend also has no kink where a wheel's centre or rim speed changes sign, which would stall a
    stiff integrator) and through rest (w = 1/2 at rest: the forward and backward compaction resistances cancel,
    and what remains is the odd part of F(i) with i ~ slip velocity / v_floor, a regularised static friction).
    The blended force is therefore a continuous function of (v_x, r omega) everywhere.

    Parameters
    ----------
    v_x : ndarray
        Centre velocity along e_x, m/s.
    omega : ndarray
        Spin about the axle, rad/s.
    radius : float
        Wheel radius r, m.
    speed_floor : float
        v_floor, m/s, > 0.

    Returns
    -------
    slip, weight : ndarray
        Slip of forward rolling in [-1, 1]; weight of the forward-rolling branch in [0, 1].

    Examples
    --------
    >>> s, w = regularised_slip(np.array([0.8, 1.0, 0.0, -0.5, -0.1]), np.array([10.0, 5.0, 0.0, -4.0, 3.0]),
    ...                         0.1, 1e-3)
    >>> np.round(s, 12).tolist()          # the fourth wheel rolls backwards, the last spins forwards sliding back
    [0.2, -0.5, 0.0, 0.2, 1.0]
    >>> np.round(w, 12).tolist()
    [1.0, 1.0, 0.5, 0.0, 0.84375]
    """
    rim = radius * omega
    abs_v, abs_rim = np.abs(v_x), np.abs(rim)
    slip = forward_slip(v_x, omega, radius, speed_floor)
    # linear forward weight w_l = (1 + (v_x + r omega)/max(|v_x| + |r omega|, v_floor))/2 ...
    w_l = 0.5 + 0.5 * (v_x + rim) / np.maximum(abs_v + abs_rim, speed_floor)
    # ... smoothed, w = 3 w_l^2 - 2 w_l^3 (flat at w_l = 0 and 1: C^1 across v_x = 0 and omega = 0)
    weight = w_l * w_l * (3.0 - 2.0 * w_l)
    return slip, weight


def forward_slip(v_x, omega, radius: float, speed_floor: float):
    r"""The slip i of :func:`regularised_slip` alone (the slip of the wheel rolling forwards; no branch weight).

    .. math:: i = \operatorname{sat}\left(\frac{r\omega - v_x}{\max(|r\omega|, |v_x|, v_{floor})}\right)

    Examples
    --------
    >>> np.round(forward_slip(np.array([0.8, -0.1]), np.array([10.0, 3.0]), 0.1, 1e-3), 12).tolist()
    [0.2, 1.0]
    """
    rim = radius * omega
    scale = np.maximum(np.maximum(np.abs(rim), np.abs(v_x)), speed_floor)
    # Eqs. (3)-(5), signed: i = (r omega - v)/max(|r omega|, |v|), floored at v_floor, saturated at +-1
    slip = saturated_slip((rim - v_x) / scale)
    return slip


def saturated_slip(raw):
    r"""The slip saturated at ±1 with a C¹ corner of half-width δ = ``SLIP_CORNER`` (see :func:`regularised_slip`).

    .. math:: \operatorname{sat}(x) = x - \operatorname{sign}(x)\frac{(|x| - 1 + \delta)^2}{4\delta}
              \quad (1 - \delta \le |x| \le 1 + \delta)

    Examples
    --------
    >>> saturated_slip(np.array([0.5, 1.0, 3.0, -3.0])).tolist()
    [0.5, 0.9875, 1.0, -1.0]
    """
    a = np.abs(raw)
    if a.max(initial=0.0) <= 1.0 - SLIP_CORNER:
        return raw                          # no slip in the corner: the saturation changes nothing
    # |i| - (|i| - 1 + delta)^2 / (4 delta) in the corner, sign(i) beyond it
    corner = np.minimum(np.maximum(a - (1.0 - SLIP_CORNER), 0.0), 2.0 * SLIP_CORNER)
    slip = np.sign(raw) * (np.minimum(a, 1.0 + SLIP_CORNER) - corner * corner / (4.0 * SLIP_CORNER))
    return slip


def slip_of_ratios(rolling, slip_x):
    r"""The regularised slip of :func:`regularised_slip` from the rolling and slip ratios of
    :func:`terra.combined_shear.slip_ratios`: :math:`i = \operatorname{sat}(s_x / \max(1, |\rho - s_x|))` (the
    same number: r ω - v_x = s_x D and max(|r ω|, |v_x|, v_floor) = D max(1, |ρ - s_x|)).

    Examples
    --------
    >>> slip_of_ratios(np.array([1.0, 1.0, 0.0]), np.array([0.2, -0.25, -4.0])).tolist()    # driving, skid, locked
    [0.2, -0.2, -1.0]
    """
    # Eqs. (3)-(5) in the ratios: i = s_x / max(1, |rho - s_x|), saturated at +-1
    return saturated_slip(slip_x / np.maximum(1.0, np.abs(rolling - slip_x)))


def travel_weight(v_x, speed_floor: float):
    r"""Weight w of the forward-travelling branch: which side of the contact meets fresh soil.

    .. math:: w_l = \frac12\left(1 + \frac{v_x}{\max(|v_x|, v_{floor})}\right), \qquad w = 3 w_l^2 - 2 w_l^3

    The leading side of the contact, where the wheel meets fresh soil, compacts it (the compaction resistance
    opposes the travel) and where the entry angle θ_1 lies, follows the centre's velocity v_x: w = 1 for a
    wheel travelling forwards faster than v_floor, 0 backwards, smooth (C¹) in between and 1/2 at rest, where
    the two compaction resistances cancel. The shear follows the slip velocity in each branch
    (:mod:`terra.combined_shear`), so the two roles are separate: a wheel spinning forwards while its centre
    slides back meets fresh soil behind it (compaction resistance forwards, against the travel) and drives the
    soil backwards with its rim (shear forwards).

    Parameters
    ----------
    v_x : ndarray
        Centre velocity along e_x, m/s.
    speed_floor : float
        v_floor, m/s, > 0.

    Returns
    -------
    ndarray
        w in [0, 1].

    Examples
    --------
    >>> travel_weight(np.array([0.05, 0.0, -0.05, 5e-4]), 1e-3).tolist()
    [1.0, 0.5, 0.0, 0.84375]
    """
    if v_x.min(initial=np.inf) >= speed_floor:
        return np.ones(v_x.shape)           # every wheel travels forwards faster than v_floor
    # linear travel weight w_l = (1 + v_x / max(|v_x|, v_floor)) / 2 ...
    w_l = 0.5 + 0.5 * v_x / np.maximum(np.abs(v_x), speed_floor)
    # ... smoothed, w = 3 w_l^2 - 2 w_l^3 (flat at w_l = 0 and 1)
    weight = w_l * w_l * (3.0 - 2.0 * w_l)
    return weight
