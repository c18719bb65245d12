r"""The cells a wheel's rut covers on a regular grid, for k wheels at once: the footprint of
:meth:`terra.terrain.DeformableTerrain.record_passes` (and of ``record_pass``, its one-wheel case; the geometry
only, no soil state).

A wheel whose lowest rim point is p = (p_x, p_y), heading the horizontal direction e = (cos psi, sin psi), presses
the cells whose centre c lies between 1.5 cell sizes and l behind p along e and within b/2 of its mid-plane:

.. math:: d_{long} = (c - p)\cdot e, \quad d_{lat} = (c - p)\cdot e_\perp, \quad
          -l \le d_{long} \le -1.5\,\Delta, \quad \lvert d_{lat}\rvert \le b/2, \qquad e_\perp = (-\sin\psi, \cos\psi)

Each wheel's cells are searched in its window (the grid within l + b + 2 Delta of p); the k windows are padded to
one array, so that the k footprints are one pass. The cells come out wheel by wheel, each wheel's in the row-major
order of its window (the order of k one-wheel passes).

Symbol table
------------
=========  ==================  ===================================================  ======
symbol     Python              meaning                                              unit
=========  ==================  ===================================================  ======
p_x, p_y   ``points``          lowest rim point of each wheel (world x, y)          m
psi        ``headings``        heading of each wheel (horizontal, 0 = +x)           rad
b          ``width``           wheel width                                          m
l          ``lengths_behind``  length of each rut behind its contact point          m
Delta      ``cell_size``       edge of a square cell                                m
d_long     ``d_long``          distance of a cell centre ahead of p along e         m
d_lat      ``d_lat``           distance of a cell centre left of the mid-plane      m
=========  ==================  ===================================================  ======
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RutFootprints:
    """The cells under k wheels' ruts (m cells in all, wheel by wheel).

    Attributes
    ----------
    i, j : ndarray, shape (m,)
        Grid indices of the cells.
    wheel : ndarray, shape (m,)
        Index of the wheel each cell is under (non-decreasing).
    x, y : ndarray, shape (m,)
        Cell centres, m.
    d_lat : ndarray, shape (m,)
        Lateral distance of each cell centre from its wheel's mid-plane (left positive), m.
    e_x, e_y : ndarray, shape (k,)
        Heading direction of each wheel, cos psi and sin psi.
    window_start : ndarray, shape (k, 2)
        First grid index (i, j) of each wheel's window.
    mask : ndarray, shape (k, n_i, n_j)
        The footprint in each (padded) window: True under the wheel.

    Examples
    --------
    >>> fp = rut_footprints((0.0, 0.0), 0.1, (20, 10), np.array([[1.02, 0.5], [1.02, -0.5]]), np.zeros(2), 0.2,
    ...                     np.array([0.45, 0.45]))                     # the second wheel off the grid (y < 0)
    >>> fp.wheel.tolist(), bool(fp.contains(0, 7, 4)), bool(fp.contains(0, 9, 4))
    ([0, 0, 0, 0, 0, 0], True, False)
    """

    i: np.ndarray
    j: np.ndarray
    wheel: np.ndarray
    x: np.ndarray
    y: np.ndarray
    d_lat: np.ndarray
    e_x: np.ndarray
    e_y: np.ndarray
    window_start: np.ndarray
    mask: np.ndarray

    def contains(self, wheel, i, j):
        """Whether cell (i, j) lies in the footprint of ``wheel`` (arrays of one shape)."""
        k_i, k_j = self.mask.shape[1:]
        li, lj = i - self.window_start[wheel, 0], j - self.window_start[wheel, 1]
        in_window = (li >= 0) & (li < k_i) & (lj >= 0) & (lj < k_j)
        return in_window & self.mask[wheel, np.clip(li, 0, k_i - 1), np.clip(lj, 0, k_j - 1)]


def rut_footprints(origin, cell_size: float, shape, points, headings, width: float, lengths_behind) -> RutFootprints:
    """The cells of a grid under the ruts of k wheels (inputs already checked).

    Parameters
    ----------
    origin : (float, float)
        (x_0, y_0), the grid's corner, m.
    cell_size : float
        Delta, m.
    shape : (int, int)
        (n_x, n_y), the grid's cells.
    points : ndarray, shape (k, 2) or (k, 3)
        Lowest rim points (their x, y), m.
    headings : ndarray, shape (k,)
        psi, rad.
    width : float
        b, m.
    lengths_behind : ndarray, shape (k,)
        l, m.

    Examples
    --------
    A wheel at x = 1.02 m heading +x, its rut 0.45 m long: cell centres from 0.57 to 0.87 m behind it in x, within
    0.1 m of y = 0.5 m:

    >>> fp = rut_footprints((0.0, 0.0), 0.1, (20, 10), np.array([[1.02, 0.5]]), np.zeros(1), 0.2, np.array([0.45]))
    >>> fp.i.tolist(), fp.j.tolist()
    ([6, 6, 7, 7, 8, 8], [4, 5, 4, 5, 4, 5])
    """
    (x_0, y_0), h, (n_x, n_y) = origin, cell_size, shape
    p_x, p_y = points[:, 0], points[:, 1]
    e_x = np.array([math.cos(a) for a in headings])
    e_y = np.array([math.sin(a) for a in headings])
    half = lengths_behind + width + 2 * h
    # each wheel's window: the grid within `half` of its point
    i0 = np.maximum(np.trunc((p_x - half - x_0) / h).astype(int), 0)
    i1 = np.minimum(np.trunc((p_x + half - x_0) / h).astype(int) + 2, n_x)
    j0 = np.maximum(np.trunc((p_y - half - y_0) / h).astype(int), 0)
    j1 = np.minimum(np.trunc((p_y + half - y_0) / h).astype(int) + 2, n_y)
    i1, j1 = np.maximum(i1, i0), np.maximum(j1, j0)
    I = i0[:, None] + np.arange(max(int(np.max(i1 - i0)), 0))
    J = j0[:, None] + np.arange(max(int(np.max(j1 - j0)), 0))
    X = (x_0 + (I + 0.5) * h)[:, :, None]
    Y = (y_0 + (J + 0.5) * h)[:, None, :]
    p_x, p_y, ex, ey = (a[:, None, None] for a in (p_x, p_y, e_x, e_y))
    d_long = (X - p_x) * ex + (Y - p_y) * ey
    d_lat = -(X - p_x) * ey + (Y - p_y) * ex
    inside = (I < i1[:, None])[:, :, None] & (J < j1[:, None])[:, None, :]
    under = ((d_long <= -1.5 * h) & (d_long >= -lengths_behind[:, None, None]) & (np.abs(d_lat) <= 0.5 * width)
             & inside)
    wheel, li, lj = np.nonzero(under)
    i, j = li + i0[wheel], lj + j0[wheel]
    return RutFootprints(i, j, wheel, x_0 + (i + 0.5) * h, y_0 + (j + 0.5) * h, d_lat[under], e_x, e_y,
                         np.column_stack([i0, j0]), under)


def wheels_share_cells(wheel, i, j) -> bool:
    """Whether some cell (i, j) appears for two different wheels (arrays (m,) of wheel and cell indices).

    Examples
    --------
    >>> wheels_share_cells(np.array([0, 0, 1]), np.array([3, 3, 4]), np.array([1, 1, 1]))   # one wheel's twice
    False
    >>> wheels_share_cells(np.array([0, 1]), np.array([3, 3]), np.array([1, 1]))
    True
    """
    order = np.lexsort((wheel, j, i))
    i, j, wheel = i[order], j[order], wheel[order]
    same_cell = (i[1:] == i[:-1]) & (j[1:] == j[:-1])
    return bool(np.any(same_cell & (wheel[1:] != wheel[:-1])))
