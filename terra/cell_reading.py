r"""Reading cell fields at a point: the tensor-product quadratic B-spline of the cell values (a C^1 reading).

A :class:`terra.terrain.DeformableTerrain` keeps its soil memory (rut depth, largest depth, its pressure, the
unloading slope, the shear left behind) as one value per square cell of edge :math:`\Delta`. A wheel's contact
reads these fields at one point, its lowest rim point. The reading is the quadratic B-spline whose coefficients
are the cell values, centred on the cell centres:

.. math::

    f(x, y) = \sum_{i, j} v_{ij}\, B\!\left(\frac{x - x_i}{\Delta}\right) B\!\left(\frac{y - y_j}{\Delta}\right),
    \qquad
    B(s) = \begin{cases} \frac{3}{4} - s^2, & |s| \le \frac{1}{2} \\
    \frac{1}{2}\left(\frac{3}{2} - |s|\right)^2, & \frac{1}{2} \le |s| \le \frac{3}{2} \\
    0, & |s| \ge \frac{3}{2} \end{cases}

(the uniform quadratic B-spline, de Boor [1]). Along one axis, with i the nearest cell centre and
:math:`u = (x - x_i)/\Delta \in [-\frac{1}{2}, \frac{1}{2}]`, three cells enter with the weights

.. math::

    w_{i-1} = \tfrac{1}{2}\left(\tfrac{1}{2} - u\right)^2, \quad w_i = \tfrac{3}{4} - u^2, \quad
    w_{i+1} = \tfrac{1}{2}\left(\tfrac{1}{2} + u\right)^2 \qquad (w_{i-1} + w_i + w_{i+1} = 1),

nine cells in the plane. Properties: the weights are non-negative and sum to 1 (a reading lies between the cell
values: a rut depth, a pressure are never negative); a field linear in the cell indices is read exactly
(:math:`\sum_k k\, w_k = i + u`: flat and uniformly sloping cell fields read as before); the reading is C^1 (its
gradient is continuous across the cell boundaries and through the cell centres).

Why not bilinear interpolation between cell centres: it is only C^0. Its gradient jumps at every cell centre, so a
rut that begins with a step of one cell, or along a ramp of several cells, is a chain of kinks in a contact's
right-hand side; a stiff (rheological) wheel crossing a kink makes an implicit integrator (BDF) cut its step and
refresh its Jacobian. The B-spline smooths a step over two cells (from half a cell before the last cell centre of
the old level to half a cell after the first of the new: the same largest slope as bilinear, no kink). It does not
interpolate (a lone rutted cell reads 3/4 of its depth at its centre, 9/16 in the plane); it changes the reading
only, not the cells, so the mass conservation of ``record_pass`` is untouched.

Outside the grid the cells are virgin: every cell beyond the grid's edge counts with the virgin value of each
field (0 for the rut depth, the largest depth, its pressure and the shear; the terrain's k_0 for the unloading
slope), so the reading is continuous across the grid's edge, too.

Symbol table
------------
=========  =============  ================================================================  ====
symbol     Python         meaning                                                           unit
=========  =============  ================================================================  ====
Delta      ``cell_size``  edge of a square cell                                             m
x_i, y_j   --             cell centres (grid origin + (index + 1/2) Delta)                  m
u          ``u``          offset from the nearest cell centre, in cells                     --
w_k        ``weights``    B-spline weights of the three (nine in the plane) nearest cells   --
v_ij       ``cells``      cell values of a field                                            (field's)
=========  =============  ================================================================  ====

References
----------
.. [1] C. de Boor, *A Practical Guide to Splines*, revised ed., Springer, 2001, Ch. IX (B-splines; the uniform
   quadratic B-spline).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np


#: the offsets of the three cells a reading takes along an axis from the nearest one, shaped (3, 1, 1)
_NEIGHBOURS = np.array([-1, 0, 1])[:, None, None]


@dataclass(frozen=True)
class CellStencil:
    """The nine cells a reading takes at each of N points and their weights.

    Attributes
    ----------
    cells : ndarray of int, shape (9, N)
        Flat indices (row-major over the grid's (n_x, n_y)) of the nine nearest cells, clamped into the grid.
    weights : ndarray, shape (9, N)
        Their quadratic B-spline weights; 0 for a cell beyond the grid's edge (it counts with the virgin value).
    outside : ndarray, shape (N,)
        The weight of the cells beyond the grid's edge, 1 - sum of ``weights`` (0 well inside the grid).
    shape : tuple
        The shape of the query points.
    inside : bool
        All nine cells of every point are in the grid (``outside`` is 0 everywhere).

    Examples
    --------
    On a grid's edge, half of the weight is on the virgin cells beyond it:

    >>> s = cell_stencil(np.array([0.0]), np.array([0.25]), (0.0, 0.0), 0.1, (5, 5))
    >>> s.cells.shape, float(s.outside[0]), s.shape
    ((9, 1), 0.5, (1,))
    """

    cells: np.ndarray
    weights: np.ndarray
    outside: np.ndarray
    shape: tuple
    inside: bool = False


def quadratic_bspline_weights(u):
    r"""Weights of the three nearest cells (before, nearest, after) at the offset ``u`` from the nearest centre.

    .. math::

        w_{i-1} = \tfrac{1}{2}\left(\tfrac{1}{2} - u\right)^2, \quad w_i = \tfrac{3}{4} - u^2, \quad
        w_{i+1} = \tfrac{1}{2}\left(\tfrac{1}{2} + u\right)^2

    Parameters
    ----------
    u : ndarray
        Offset from the nearest cell centre, in cells, in [-1/2, 1/2].

    Returns
    -------
    ndarray, shape (3,) + u.shape
        The weights of the cells i - 1, i, i + 1 (each in [0, 3/4], summing to 1).

    Examples
    --------
    >>> quadratic_bspline_weights(np.array([0.0, 0.5])).tolist()
    [[0.125, 0.0], [0.75, 0.5], [0.125, 0.5]]
    """
    u = np.asarray(u, dtype=float)
    # quadratic B-spline (de Boor): the three pieces of B at the offsets u + 1, u, u - 1 from the three centres
    return np.array([0.5 * (0.5 - u) ** 2, 0.75 - u * u, 0.5 * (0.5 + u) ** 2])


@lru_cache(maxsize=16)
def _grid_counts(n_x: int, n_y: int) -> np.ndarray:
    """The cell counts (n_x, n_y) as a read-only (2, 1) column (one per grid, for the hot path)."""
    n = np.array([[n_x], [n_y]])
    n.setflags(write=False)
    return n


def cell_stencil(x, y, origin, cell_size: float, n_cells) -> CellStencil:
    """The :class:`CellStencil` of the quadratic B-spline reading at the points (x, y) (arrays of one shape).

    Parameters
    ----------
    x, y : ndarray
        Query points, m (same shape).
    origin : (float, float)
        The grid's corner (x_0, y_0), m.
    cell_size : float
        Delta, m.
    n_cells : (int, int)
        Cells along x and y, (n_x, n_y).

    Examples
    --------
    At a cell centre well inside the grid: 3/4 of the cell itself along each axis, 1/8 of each neighbour.

    >>> s = cell_stencil(np.array([0.25]), np.array([0.25]), (0.0, 0.0), 0.1, (5, 5))
    >>> s.cells[:, 0].tolist(), np.round(s.weights[:, 0] * 64, 12).tolist(), float(s.outside[0])
    ([6, 7, 8, 11, 12, 13, 16, 17, 18], [1.0, 6.0, 1.0, 6.0, 36.0, 6.0, 1.0, 6.0, 1.0], 0.0)
    """
    n_x, n_y = n_cells
    n = _grid_counts(n_x, n_y)
    # position of x and y in cells from the grid's corner (cell k spans [k, k + 1), its centre at k + 1/2), the
    # rows of one (2, N) array; beyond two cells outside the grid every cell the reading takes is virgin
    f = np.empty((2, np.size(x)))
    np.subtract(np.reshape(x, -1), origin[0], out=f[0])
    np.subtract(np.reshape(y, -1), origin[1], out=f[1])
    f *= 1.0 / cell_size
    np.maximum(f, -2.0, out=f)
    np.minimum(f, n + 1.5, out=f)
    # the nearest cell centre i and g = u + 1/2 in [0, 1), u the offset from it
    nearest = np.floor(f)
    g = f - nearest
    h = 1.0 - g
    # quadratic B-spline weights of the cells i - 1, i, i + 1 along each axis, (3, 2, N), with u = g - 1/2:
    # (1/2 - u)^2 / 2 = h^2 / 2, 3/4 - u^2 = 1/2 + g h, (1/2 + u)^2 / 2 = g^2 / 2
    w = np.empty((3,) + f.shape)
    np.multiply(0.5 * h, h, out=w[0])
    np.multiply(g, h, out=w[1])
    w[1] += 0.5
    np.multiply(0.5 * g, g, out=w[2])
    index = nearest.astype(int)[None] + _NEIGHBOURS                                     # (3, 2, N)
    # all nine cells in the grid: 1 <= i <= n_x - 2 and 1 <= j <= n_y - 2 (the least and largest i, j)
    (i_lo, j_lo), (i_hi, j_hi) = np.minimum.reduce(nearest, axis=1).tolist(), np.maximum.reduce(nearest, 1).tolist()
    inside = 1.0 <= i_lo and 1.0 <= j_lo and i_hi <= n_x - 2 and j_hi <= n_y - 2
    if not inside:
        # near or beyond the grid's edge: the cells beyond it weigh 0 here (they count with the virgin value)
        in_grid = (index >= 0) & (index < n[None])
        w = np.where(in_grid, w, 0.0)
        np.clip(index, 0, n[None] - 1, out=index)
    # the nine cells, [a, b] = (i + a - 1, j + b - 1), their tensor-product weights w_x[a] w_y[b]
    cells = (index[:, None, 0] * n_y + index[None, :, 1]).reshape(9, -1)
    weights = (w[:, None, 0] * w[None, :, 1]).reshape(9, -1)
    # the weight of the virgin cells beyond the edge (exactly 0 where all nine are in the grid)
    if inside:
        outside = np.zeros(weights.shape[1])
    else:
        outside = np.where(in_grid.all(axis=0).all(axis=0), 0.0, 1.0 - _over_cells(weights))
        np.maximum(outside, 0.0, out=outside)
    return CellStencil(cells, weights, outside, np.shape(x), inside)


@dataclass(frozen=True)
class TouchedCells:
    r"""Which cells of a grid some wheel has touched, as a summed-area table: tells, for boxes of query points,
    whether every cell a reading in the box takes is untouched (its reading is then the virgin values exactly, no
    stencil needed).

    A reading at a point takes the cells ``floor(f) - 1`` to ``floor(f) + 1`` along each axis (f the point's position
    in cells from the grid's corner, :func:`cell_stencil`); a box of points takes at most the cells from the least
    to the largest of those (the position in cells computed as :func:`cell_stencil` does it: rounding is monotone, so
    no point of the box lies beyond its corners). :meth:`untouched` counts the touched cells in that range from the
    table (four look-ups a box):

    .. math:: S_{ij} = \sum_{i' < i,\ j' < j} \mathrm{touched}_{i'j'}, \qquad
              N = S_{i_1 j_1} - S_{i_0 j_1} - S_{i_1 j_0} + S_{i_0 j_0}

    (the count in the cells [i_0, i_1) x [j_0, j_1)).

    Attributes
    ----------
    table : ndarray of int, shape (n_x + 1, n_y + 1)
        S, the number of touched cells below each index pair.
    origin : (float, float)
        The grid's corner (x_0, y_0), m.
    cell_size : float
        Delta, m.

    Examples
    --------
    One touched cell, (5, 5) of a 10 x 10 grid of 0.1 m cells: a box from cell 3 to cell 4 along x (its readings
    take cells 2 to 5) meets it, one in cell 3 (cells 2 to 4) does not:

    >>> touched = np.zeros((10, 10), dtype=bool)
    >>> touched[5, 5] = True
    >>> t = TouchedCells.of(touched, (0.0, 0.0), 0.1)
    >>> t.untouched(np.array([0.365, 0.34]), np.array([0.55, 0.55]), np.array([0.045, 0.02])).tolist()
    [False, True]
    """

    table: np.ndarray
    origin: tuple
    cell_size: float

    def __post_init__(self):
        # the corner and the cell counts shaped for the (axis, low/high, N) corners of untouched (made once)
        corner = np.array(self.origin, dtype=float).reshape(2, 1, 1)
        counts = (np.array(self.table.shape, dtype=float) - 1.0).reshape(2, 1, 1)
        for name, value in (("_corner", corner), ("_counts", counts)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    @classmethod
    def of(cls, touched, origin, cell_size: float) -> "TouchedCells":
        """The table of a boolean grid ``touched`` (n_x, n_y)."""
        touched = np.asarray(touched, dtype=bool)
        table = np.zeros((touched.shape[0] + 1, touched.shape[1] + 1), dtype=np.int64)
        # S_ij = sum of touched over i' < i, j' < j
        np.cumsum(np.cumsum(touched, axis=0, dtype=np.int64), axis=1, out=table[1:, 1:])
        table.setflags(write=False)
        return cls(table, (float(origin[0]), float(origin[1])), float(cell_size))

    def untouched(self, x, y, half_x=0.0, half_y=0.0) -> np.ndarray:
        """True for each box [x - half_x, x + half_x] x [y - half_y, y + half_y] (arrays of one shape, m; half
        extents >= 0) whose readings take untouched cells only (cells beyond the grid count as untouched: they are
        virgin)."""
        shape = np.shape(x)
        # the box's corners in cells, (axis, low/high, N), as cell_stencil computes a position (rounding is
        # monotone: the position of every point in the box lies between those of its corners)
        f = np.empty((2, 2, math.prod(shape)))
        x, y, half_x, half_y = (np.reshape(a, -1) if np.ndim(a) else a for a in (x, y, half_x, half_y))
        np.subtract(x, half_x, out=f[0, 0])
        np.add(x, half_x, out=f[0, 1])
        np.subtract(y, half_y, out=f[1, 0])
        np.add(y, half_y, out=f[1, 1])
        f -= self._corner
        f *= 1.0 / self.cell_size
        if not math.isfinite(np.add.reduce(f, axis=None)):
            return np.zeros(shape, dtype=bool)   # a position that is not finite: read from the cells (their NaN)
        # the cells [i_0, i_1) x [j_0, j_1) the readings take: from floor(f_lo) - 1 to floor(f_hi) + 1, in the grid
        np.floor(f, out=f)
        f += _BOX_OFFSETS
        np.maximum(f, 0.0, out=f)
        np.minimum(f, self._counts, out=f)
        index = f.astype(np.intp)
        # the four corners' entries of the summed-area table, (x end, y end, N), and the count of touched cells
        S = self.table.ravel()[index[0][:, None] * self.table.shape[1] + index[1][None, :]]
        return (S[1, 1] - S[0, 1] - S[1, 0] + S[0, 0] == 0).reshape(shape)


#: the offsets from floor(f) of the first cell and of the end (exclusive) of the cells a box's readings take, for
#: the low and the high corner
_BOX_OFFSETS = np.array([-1.0, 2.0]).reshape(1, 2, 1)
_BOX_OFFSETS.setflags(write=False)


def _over_cells(a):
    """The sum over the nine cells (axis -2) of ``a`` (..., 9, N), the terms added in order for any number of points
    N (np.add.reduce pairs the terms of an axis where it is contiguous, for one point: a reading would then depend
    in its last bit on how many points are read with it)."""
    if a.shape[-1] > 1:
        return np.add.reduce(a, axis=-2)
    total = a[..., 0, :].copy()
    for c in range(1, a.shape[-2]):
        total += a[..., c, :]
    return total


def read_cells(cells, stencil: CellStencil, virgin, complement=None):
    r"""The fields ``cells`` (shape (k, n_x, n_y)) read at the stencil's points: :math:`\sum w\, v` plus the virgin
    value ``virgin`` (shape (k,)) times the weight of the cells beyond the grid's edge.

    ``complement``: if given, the first field enters as ``complement - v`` (a terrain's thickness t read as the rut
    depth H - t; exactly 0 where every cell is virgin, t = H).

    Returns
    -------
    ndarray, shape (k,) + stencil.shape

    Examples
    --------
    A field linear in x is read exactly, at a cell centre and between two:

    >>> v = np.tile(np.arange(5.0)[:, None], (1, 5))[None]          # v_ij = i
    >>> s = cell_stencil(np.array([0.25, 0.3]), np.array([0.25, 0.25]), (0.0, 0.0), 0.1, (5, 5))
    >>> np.round(read_cells(v, s, np.zeros(1)), 12).tolist()
    [[2.0, 2.5]]
    """
    taken = cells.reshape(cells.shape[0], -1)[:, stencil.cells]                # (k, 9, N)
    if complement is not None:
        np.subtract(complement, taken[0], out=taken[0])
    taken *= stencil.weights
    # f = sum_ij v_ij B_i B_j, the cells beyond the edge at their virgin value
    read = _over_cells(taken)
    if not stencil.inside:
        read += np.asarray(virgin, dtype=float)[:, None] * stencil.outside
    return read.reshape((cells.shape[0],) + stencil.shape)
