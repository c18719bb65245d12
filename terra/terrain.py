r"""Terrains: continuous ground shapes and a deformable height field that remembers ruts (multipass).

A terrain answers, at a horizontal position (x, y) in the world frame (x forward, y left, z up, metres):
``height(x, y)`` [m], ``normal(x, y)`` (unit vector, shape ``(..., 3)``), ``soil(x, y)`` (a :class:`terra.Soil`)
and, for multipass, ``loading_state(x, y)`` -> (z_s, z_u, p_u, k_u) of :mod:`terra.multipass`. Calling the
terrain, ``terrain(x, y)``, returns all three of height, normal and soil as a :class:`TerrainSample`.

The shapes (:class:`FlatSurface`, :class:`SlopeSurface`, :class:`CosineBump` and :func:`surface_normal`) live in
:mod:`terra.surfaces` and are re-exported here.

:class:`DeformableTerrain` adds a regular grid of soil columns. Each cell keeps its layer thickness t, bulk
density rho, largest depth z_u and pressure p_u reached. A wheel that has passed leaves the rut
z_s = z_u - p_u / k_u (Wong's unloading line, :mod:`terra.multipass`); the next wheel reloads along that line.
A contact reads the cells at a point as their quadratic B-spline (:mod:`terra.cell_reading`: C^1, so that a rut's
entry puts no kink in a wheel's forces; virgin cells beyond the grid).

Conservation rule
-----------------
Soil mass is conserved cell by cell: a rut deepening dz in a cell of area A either compacts the column
(its mass rho t A stays, its thickness drops by dz, its density rises) or, for the berm fraction f of the swept
volume, moves the mass f dz rho A in two equal parts to the cells just outside the two side edges of the wheel
(raising them). If a berm cell lies outside the grid, that mass stays in its column. A berm cell never lies under
its own wheel: its centre is at least (1 - 1/sqrt 2) Delta farther from the mid-plane than b/2 (the footprint holds
the cells whose centre is within b/2 of it).
Hence :meth:`DeformableTerrain.total_mass` never changes, and cells no wheel touched keep their height.

Symbol table
------------
=======  ===============  =======================================================  =======
symbol   Python           meaning                                                  unit
=======  ===============  =======================================================  =======
h        ``height``       terrain height                                           m
n        ``normal``       unit normal of the (undeformed) surface                  --
H        ``layer_thickness``  initial thickness of the deformable layer            m
t        ``thickness``    current thickness of a cell's column                     m
rho      ``density``      bulk density of a cell's column                          kg/m^3
z_s      ``z_s``          rut depth H - t (negative on a berm)                     m
z_u      ``z_u``          largest depth below the original surface so far          m
p_u      ``p_u``          pressure at z_u                                          Pa
f        ``berm_fraction``  fraction of a rut's volume pushed into side berms      --
=======  ===============  =======================================================  =======
"""
from __future__ import annotations

import math

from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from terra._checks import check_range, check_scalar
from terra.cell_reading import CellStencil, TouchedCells, cell_stencil, read_cells
from terra.multipass import RepetitiveLoading, rut_depth
from terra.rut_footprint import rut_footprints, wheels_share_cells
from terra.surfaces import CosineBump, FlatSurface, SlopeSurface, surface_normal  # noqa: F401  (re-exported)


@dataclass(frozen=True)
class TerrainSample:
    """What a terrain returns at (x, y): height [m], unit normal (shape (..., 3)) and the soil there.

    Examples
    --------
    >>> s = Terrain(CosineBump(FlatSurface(0.0), 0.0, 1.0, 0.2), None)(0.5, 0.0)    # on the crest
    >>> round(float(s.height), 12), s.normal.tolist(), s.soil
    (0.2, [-0.0, -0.0, 1.0], None)
    """

    height: object
    normal: np.ndarray
    soil: object


@dataclass(frozen=True)
class SoilMemory:
    """What the soil at contact points remembers of earlier wheels (arrays of the query shape).

    Attributes
    ----------
    z_s, z_u, p_u, k_u : ndarray
        Rut depth, largest depth below the original surface, its pressure and the unloading slope of Wong's line
        (:func:`terra.multipass.reloading_pressure`), m, m, Pa, Pa/m. Virgin soil: 0, 0, 0 and any k_u.
    shear_x, shear_y : ndarray
        Shear displacement the last wheel left, world x and y, m (:mod:`terra.repetitive_shear`); 0 in virgin
        soil.
    reload_fraction : float
        K_e / K of the repetitive shear (``RepetitiveLoading.shear_reload``).
    virgin : bool
        True where no wheel has passed anywhere in the query (no rut: z_u = z_s = 0 everywhere); computed from
        z_u and z_s when not given (a terrain without memory states it).

    Examples
    --------
    >>> m = Terrain(FlatSurface(0.0), None).soil_memory(np.zeros(2), np.zeros(2))
    >>> m.z_u.tolist(), m.shear_x.tolist(), m.virgin
    ([0.0, 0.0], [0.0, 0.0], True)
    >>> SoilMemory(np.zeros(1), np.array([0.01]), np.array([5e3]), np.ones(1), np.zeros(1), np.zeros(1)).virgin
    False
    """

    z_s: np.ndarray
    z_u: np.ndarray
    p_u: np.ndarray
    k_u: np.ndarray
    shear_x: np.ndarray
    shear_y: np.ndarray
    reload_fraction: float = 0.1
    virgin: bool = None

    def __post_init__(self) -> None:
        if self.virgin is None:
            object.__setattr__(self, "virgin", not (self.z_u.any() or self.z_s.any()))


# ---------------------------------------------------------------------------------------- plain terrain
@dataclass(frozen=True)
class Terrain:
    """A terrain without memory: a continuous surface and a soil (a :class:`terra.Soil` or a callable (x, y) -> Soil).

    Examples
    --------
    >>> import terra.soils
    >>> t = Terrain(FlatSurface(0.0), terra.soils.get("dry_sand"))
    >>> s = t(0.5, 0.0)
    >>> float(s.height), s.normal.tolist()
    (0.0, [0.0, 0.0, 1.0])
    """

    surface: object
    soil_map: object

    def height(self, x, y):
        return self.surface.height(x, y)

    def normal(self, x, y):
        return surface_normal(self.surface, x, y)

    def soil(self, x, y):
        return self.soil_map(x, y) if callable(self.soil_map) else self.soil_map

    def loading_state(self, x, y):
        """Virgin soil everywhere: (z_s, z_u, p_u, k_u) = (0, 0, 0, 1) (k_u plays no role where z_u = 0)."""
        zero = 0.0 * (np.asarray(x, dtype=float) + np.asarray(y, dtype=float))
        return zero, zero, zero, zero + 1.0

    def soil_memory(self, x, y, lateral=None, width=None) -> SoilMemory:
        """Virgin soil everywhere (:class:`SoilMemory` with zeros; ``lateral``, ``width`` as for a terrain with
        memory, nothing to read across)."""
        zero = 0.0 * (np.asarray(x, dtype=float) + np.asarray(y, dtype=float))
        return SoilMemory(zero, zero, zero, zero + 1.0, zero, zero, virgin=True)

    def __call__(self, x, y) -> TerrainSample:
        return TerrainSample(self.height(x, y), self.normal(x, y), self.soil(x, y))


# ----------------------------------------------------------------------------------- deformable terrain
#: the cell fields of a DeformableTerrain that contacts read, in the order of its one array of them
_CELL_FIELDS = ("thickness", "z_u", "p_u", "k_u", "shear_x", "shear_y")


@lru_cache(maxsize=16)
def _midpoints(width: float, m: int) -> np.ndarray:
    """The midpoints s_l b = ((l + 1/2) / m - 1/2) b of m equal parts of a segment of length b = ``width`` centred
    on 0 (read-only, one per width and count)."""
    s = ((np.arange(m) + 0.5) / m - 0.5) * width
    s.setflags(write=False)
    return s


@dataclass
class DeformableTerrain:
    """A surface plus a grid of soil columns that keep plastic sinkage and compaction (multipass ruts).

    Parameters
    ----------
    surface : surface
        The undeformed shape (:class:`FlatSurface`, :class:`SlopeSurface`, :class:`CosineBump`).
    soil_map : terra.Soil or callable
        Soil, or (x, y) -> Soil.
    x_range, y_range : (float, float)
        Extent of the grid, m; outside it the terrain has no memory.
    cell_size : float
        Edge of a square cell, m.
    repetitive_loading : terra.multipass.RepetitiveLoading
        Wong's unloading–reloading parameters.
    layer_thickness : float
        H, thickness of the deformable layer, m (a rut may not exceed it).
    density : float
        Initial bulk density rho_0, kg/m^3.
    berm_fraction : float
        f in [0, 1]: share of a rut's volume pushed into side berms (0 = pure compaction).

    Examples
    --------
    >>> import terra.soils
    >>> from terra.multipass import RepetitiveLoading
    >>> t = DeformableTerrain(FlatSurface(0.0), terra.soils.get("dry_sand"), (0.0, 2.0), (-0.5, 0.5), 0.01,
    ...                       RepetitiveLoading(k_0=2e7, A_u=5e8), layer_thickness=0.3, density=1600.0,
    ...                       berm_fraction=0.0)
    >>> t.thickness.shape
    (200, 100)
    """

    surface: object
    soil_map: object
    x_range: tuple
    y_range: tuple
    cell_size: float
    repetitive_loading: RepetitiveLoading
    layer_thickness: float
    density: float
    berm_fraction: float
    thickness: np.ndarray = field(init=False, repr=False)
    rho: np.ndarray = field(init=False, repr=False)
    z_u: np.ndarray = field(init=False, repr=False)
    p_u: np.ndarray = field(init=False, repr=False)
    k_u: np.ndarray = field(init=False, repr=False)
    shear_x: np.ndarray = field(init=False, repr=False)
    shear_y: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        x0, x1 = (float(v) for v in self.x_range)
        y0, y1 = (float(v) for v in self.y_range)
        h = check_scalar("cell_size", self.cell_size, 0.0, lo_open=True, unit="m")
        check_scalar("x_range[1]", x1, x0 + h, unit="m")
        check_scalar("y_range[1]", y1, y0 + h, unit="m")
        self.layer_thickness = check_scalar("layer_thickness H", self.layer_thickness, 0.0, lo_open=True, unit="m")
        self.density = check_scalar("density rho_0", self.density, 0.0, lo_open=True, unit="kg/m^3")
        self.berm_fraction = check_scalar("berm_fraction f", self.berm_fraction, 0.0, 1.0)
        if not isinstance(self.repetitive_loading, RepetitiveLoading):
            raise ValueError(f"repetitive_loading must be a terra.multipass.RepetitiveLoading, "
                             f"got {type(self.repetitive_loading).__name__}")
        self.n_x, self.n_y = int(round((x1 - x0) / h)), int(round((y1 - y0) / h))
        self.x_0, self.y_0 = x0, y0
        self.rho = np.full((self.n_x, self.n_y), self.density)
        # the fields a contact reads, one (6, n_x, n_y) array (one gather for all of them); the unloading
        # slope each cell was unloaded along (Wong's k_u at its z_u), and the shear it keeps
        cells = np.zeros((len(_CELL_FIELDS), self.n_x, self.n_y))
        cells[0], cells[3] = self.layer_thickness, self.repetitive_loading.k_0
        self._bind(cells)
        self._last_stencil = None       # (key, stencil) of the last reading (see _stencil)
        self._touched = None            # TouchedCells inside frozen_cells(), else None

    def _bind(self, cells) -> None:
        """The cell fields (thickness, z_u, p_u, k_u, shear_x, shear_y) as views of one array."""
        self._cells = cells
        for k, name in enumerate(_CELL_FIELDS):
            setattr(self, name, cells[k])

    def _cell_fields(self):
        """The (6, n_x, n_y) array of the cell fields (stacked again if one was replaced rather than written)."""
        if not all(getattr(self, name).base is self._cells for name in _CELL_FIELDS):
            self._bind(np.stack([np.asarray(getattr(self, name), dtype=float) for name in _CELL_FIELDS]))
        return self._cells

    # -- queries -------------------------------------------------------------------------------------
    def cell_centres(self):
        """(X, Y) arrays of shape (n_x, n_y), m."""
        xs = self.x_0 + (np.arange(self.n_x) + 0.5) * self.cell_size
        ys = self.y_0 + (np.arange(self.n_y) + 0.5) * self.cell_size
        return np.meshgrid(xs, ys, indexing="ij")

    def cell_centres_at(self, cells):
        """(x, y) of the cells listed in ``cells`` (shape (k, 2) of indices), m."""
        return (self.x_0 + (cells[:, 0] + 0.5) * self.cell_size, self.y_0 + (cells[:, 1] + 0.5) * self.cell_size)

    def _stencil(self, x, y) -> CellStencil:
        """The :class:`terra.cell_reading.CellStencil` of the reading at (x, y) (the nine nearest cells and their
        quadratic B-spline weights). It depends on (x, y) and the grid alone (fixed at construction), so the last
        one is kept: a wheel's contact asks for the rut depth under its rim and then for the soil memory at the
        same point."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if x.shape != y.shape:
            x, y = np.broadcast_arrays(x, y)
        key = (x.shape, x.tobytes(), y.tobytes())
        last = getattr(self, "_last_stencil", None)   # (a terrain unpickled from a version without it: None)
        if last is not None and last[0] == key:
            return last[1]
        stencil = cell_stencil(x, y, (self.x_0, self.y_0), self.cell_size, (self.n_x, self.n_y))
        self._last_stencil = (key, stencil)
        return stencil

    def _read(self, x, y, fields: slice, lateral=None, width=None):
        """Values of the cell fields ``fields`` (a slice of thickness, z_u, p_u, k_u, shear_x, shear_y) at (x, y),
        the C^1 quadratic B-spline reading of the cell values (:mod:`terra.cell_reading`; virgin cells beyond the
        grid's edge); the thickness t comes out as the rut depth z_s = H - t. With ``lateral`` (the horizontal
        components (..., 2) of a direction e) and ``width`` b [m]: the mean over the segment (x, y) + s b e,
        -1/2 <= s <= 1/2, by the midpoint rule on m = max(2, ceil(b / Delta)) points (at most a cell apart: the
        reading is a quadratic between cell edges, so the rule is off by at most (b / m)^2 max|f''| / 24).

        Inside :meth:`frozen_cells` a reading whose cells no wheel touched is the virgin values (0, and k_0 for
        k_u), the numbers the cells give there, without the stencil."""
        virgin = np.array([0.0, 0.0, 0.0, self.repetitive_loading.k_0, 0.0, 0.0])[fields]
        complement = self.layer_thickness if (fields.start or 0) == 0 else None
        e = s = None
        if width is not None:
            if not (width > 0.0 and math.isfinite(width)):
                raise ValueError(f"width {width!r} m is outside the allowed range (0, inf): the width a wheel reads "
                                 f"the cells across")
            x, y, e = np.asarray(x, dtype=float), np.asarray(y, dtype=float), np.asarray(lateral, dtype=float)
            if e.shape != np.shape(x) + (2,):
                raise ValueError(f"lateral must have shape {np.shape(x) + (2,)} (the horizontal components of each "
                                 f"wheel's lateral axis), got {e.shape}")
            # the midpoints s_l b of m equal parts of the segment across the wheel
            s = _midpoints(width, max(2, math.ceil(width / self.cell_size)))
        touched = getattr(self, "_touched", None)     # (a terrain unpickled from a version without it: None)
        if touched is None:
            return self._read_cells(x, y, fields, virgin, complement, e, s)
        # frozen cells: the readings that take untouched cells only are the virgin values
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if x.shape != y.shape:
            x, y = np.broadcast_arrays(x, y)
        # the box of the reading's points: (x, y) +- (b / 2) |e| (the midpoints s_l lie inside it)
        half = np.zeros(x.shape + (2,)) if e is None else np.abs(e) * (0.5 * width)
        clean = touched.untouched(x, y, half[..., 0], half[..., 1])
        out = np.empty((len(virgin),) + x.shape)
        out[...] = virgin.reshape((-1,) + (1,) * x.ndim)
        if not clean.all():
            rest = ~clean
            out[:, rest] = self._read_cells(x[rest], y[rest], fields, virgin, complement,
                                            None if e is None else e[rest], s)
        return out

    def _read_cells(self, x, y, fields: slice, virgin, complement, e, s):
        """:meth:`_read` from the cells: at (x, y), or (``e`` the lateral directions, ``s`` the midpoints) the mean
        over the points (x, y) + s_l e."""
        if e is None:
            return read_cells(self._cell_fields()[fields], self._stencil(x, y), virgin, complement)
        m = len(s)
        read = read_cells(self._cell_fields()[fields], self._stencil(x[..., None] + e[..., 0, None] * s,
                                                                       y[..., None] + e[..., 1, None] * s),
                          virgin, complement)
        # width mean (docs/equations.md): f_bar(q) = (1/m) sum_l f(q + s_l b e_y)
        return np.add.reduce(read, axis=-1) * (1.0 / m)

    def touched_cells(self) -> np.ndarray:
        """(n_x, n_y) booleans: the cells some wheel (or the user) changed, any read field away from its virgin value
        (thickness H; z_u, p_u and the shear 0). k_u is left out: it enters a reading only where z_u > 0."""
        cells = self._cell_fields()
        return ((cells[0] != self.layer_thickness) | (cells[1] != 0.0) | (cells[2] != 0.0) | (cells[4] != 0.0)
                | (cells[5] != 0.0))

    @contextmanager
    def frozen_cells(self):
        """A context in which the cells do not change: the readings inside it skip the stencil wherever they take
        only cells no wheel touched (:class:`terra.cell_reading.TouchedCells`, made once on entry), the same
        numbers as outside it. For a run's chunk between two commits of the ruts (``rovers.simulation.run``);
        :meth:`record_pass` and :meth:`record_passes` are refused inside it, and the cell arrays must not be
        written there.

        Examples
        --------
        >>> import terra
        >>> from terra.multipass import RepetitiveLoading
        >>> g = DeformableTerrain(FlatSurface(0.0), terra.soils.get("dry_sand"), (-0.5, 0.5), (-0.5, 0.5), 0.02,
        ...                       RepetitiveLoading(2e7, 5e8), 0.3, 1600.0, 0.0)
        >>> g.thickness[g.cell_centres()[1] > 0.0] -= 0.02
        >>> x, y = np.zeros(2), np.array([0.02, -0.2])
        >>> with g.frozen_cells():
        ...     inside = g.height_and_memory(x, y)[0]
        >>> bool(np.array_equal(inside, g.height_and_memory(x, y)[0])), np.round(inside, 12).tolist()
        (True, [-0.02, 0.0])
        """
        before = getattr(self, "_touched", None)
        self._touched = TouchedCells.of(self.touched_cells(), (self.x_0, self.y_0), self.cell_size)
        try:
            yield self
        finally:
            self._touched = before

    def rut_depth(self, x, y):
        """Rut depth z_s = H - t at (x, y), the C^1 reading of the cells (:mod:`terra.cell_reading`), 0 well outside
        the grid; m."""
        # z_s = H - t at the cell centres, read as their quadratic B-spline
        return self._read(x, y, slice(0, 1))[0]

    def height(self, x, y):
        """Height of the (rutted) surface at (x, y), m."""
        return self.surface.height(x, y) - self.rut_depth(x, y)

    def normal(self, x, y):
        """Normal of the undeformed surface (ruts change the height, not the contact plane)."""
        return surface_normal(self.surface, x, y)

    def soil(self, x, y):
        return self.soil_map(x, y) if callable(self.soil_map) else self.soil_map

    def _cell_index(self, x, y):
        i = np.floor((np.asarray(x, dtype=float) - self.x_0) / self.cell_size).astype(int)
        j = np.floor((np.asarray(y, dtype=float) - self.y_0) / self.cell_size).astype(int)
        inside = (i >= 0) & (i < self.n_x) & (j >= 0) & (j < self.n_y)
        return np.minimum(np.maximum(i, 0), self.n_x - 1), np.minimum(np.maximum(j, 0), self.n_y - 1), inside

    def loading_state(self, x, y):
        """(z_s, z_u, p_u, k_u) at (x, y) for :func:`terra.multipass.reloading_pressure`, the same C^1 reading of
        the cells as the rut depth (virgin cells beyond the grid), so that a wheel moving over the cells (in any
        direction: a rover sliding back into its ruts) sees its soil change continuously."""
        z_s, z_u, p_u, k_u = self._read(x, y, slice(0, 4))
        # k_u: the slope of Wong's line the cells were unloaded along, k_u = k_0 + A_u z_u (or the contact's own)
        return np.maximum(z_s, 0.0), z_u, p_u, np.where(z_u > 0.0, k_u, self.repetitive_loading.k_0)

    def soil_memory(self, x, y, lateral=None, width=None) -> SoilMemory:
        """:meth:`loading_state` and :meth:`shear_history` in one :class:`SoilMemory` (one reading); with
        ``lateral`` (horizontal components (k, 2) of a wheel's lateral axis e_y) and its ``width`` b [m]: the mean
        of the cells' reading across the wheel (see :meth:`height_and_memory`)."""
        return self._memory_of(self._read(x, y, slice(0, 6), lateral, width))

    def height_and_memory(self, x, y, lateral=None, width=None):
        r"""(:meth:`height`, :meth:`soil_memory`) at (x, y) from one reading of the cells (the same numbers).

        With ``lateral`` (the horizontal components (k, 2) of a wheel's lateral axis e_y) and the wheel's ``width``
        b [m], the cell fields f (rut depth, loading state, shear history) are their mean across the wheel, over
        the segment (x, y) + s b e_y, -1/2 <= s <= 1/2, by the midpoint rule (this project; docs/equations.md,
        "the cells read across a wheel's width"):

        .. math:: \bar f(q) = \frac{1}{m}\sum_{l=1}^{m} f\left(q + s_l\, b\, e_y\right), \qquad
                  s_l = \frac{l - 1/2}{m} - \frac12, \qquad m = \max\left(2, \lceil b / \Delta \rceil\right)

        A wheel half over a rut sees half its depth, as the soil under its whole width would carry it, not the cell
        under its mid-plane. The undeformed surface is read at (x, y).

        Examples
        --------
        A rut 20 mm deep on the left (y > 0, cells of 0.02 m) and a wheel 0.16 m wide whose mid-plane runs 0.02 m
        inside it: the mid-plane reads the whole rut, the wheel's width (5/8 of it over the rut) 12.5 mm:

        >>> import terra
        >>> from terra.multipass import RepetitiveLoading
        >>> g = DeformableTerrain(FlatSurface(0.0), terra.soils.get("dry_sand"), (-0.5, 0.5), (-0.5, 0.5), 0.02,
        ...                       RepetitiveLoading(2e7, 5e8), 0.3, 1600.0, 0.0)
        >>> left = g.cell_centres()[1] > 0.0
        >>> g.thickness[left] -= 0.02
        >>> h_mid = g.height_and_memory(np.array([0.0]), np.array([0.02]))[0]
        >>> h_wide = g.height_and_memory(np.array([0.0]), np.array([0.02]), np.array([[0.0, 1.0]]), 0.16)[0]
        >>> round(float(h_mid[0]) * 1e3, 9), round(float(h_wide[0]) * 1e3, 9)
        (-20.0, -12.5)
        """
        fields = self._read(x, y, slice(0, 6), lateral, width)
        return self.surface.height(x, y) - fields[0], self._memory_of(fields)

    def _memory_of(self, fields) -> SoilMemory:
        """The :class:`SoilMemory` of the fields (z_s, z_u, p_u, k_u, h_x, h_y) read by :meth:`_read`."""
        z_s, z_u, p_u, k_u, h_x, h_y = fields
        return SoilMemory(np.maximum(z_s, 0.0), z_u, p_u, np.where(z_u > 0.0, k_u, self.repetitive_loading.k_0),
                          h_x, h_y, self.repetitive_loading.shear_reload)

    def shear_history(self, x, y):
        """(h_x, h_y): the shear displacement the last wheel left in the soil at (x, y), world axes, m (the C^1
        reading of the cells, 0 where no wheel passed; :mod:`terra.repetitive_shear`)."""
        h_x, h_y = self._read(x, y, slice(4, 6))
        return h_x, h_y

    def total_mass(self) -> float:
        """Mass of soil on the grid, sum of rho t A, kg."""
        return float(np.sum(self.rho * self.thickness) * self.cell_size**2)

    def __call__(self, x, y) -> TerrainSample:
        return TerrainSample(self.height(x, y), self.normal(x, y), self.soil(x, y))

    # -- memory --------------------------------------------------------------------------------------
    def record_pass(self, point, normal, heading, width, length_behind, virgin, unloading=None, shear=None) -> int:
        """Commit the rut of a wheel whose lowest rim point is ``point`` (world, m) on a contact plane ``normal``.

        Cells between 1.5 cell sizes and ``length_behind`` behind the contact point (along ``heading``, a
        horizontal direction in rad) and within ``width``/2 of the wheel's mid-plane were pressed down to the
        contact plane: their depth below the original surface is z = h_0(x, y) - plane(x, y). A cell loaded
        beyond its z_u follows the virgin curve ``virgin(z)`` [Pa] to its new (z_u, p_u) and is left with the rut
        z_s = z_u - p_u / k_u (Wong); a cell reloaded within z_u keeps its rut (elastic reloading). The depth does
        not depend on the cell's state, so committing the same position twice changes nothing. Call it between
        integration steps, never inside a right-hand side.

        ``unloading`` (a :class:`terra.multipass.RepetitiveLoading`) is the unloading line of the soil model that
        made the rut (the rheological element unloads along its c_f); default the terrain's own. ``shear``, the
        shear displacement (world x, y, m) the wheel's contact left at its exit, is what the cells keep for a
        following wheel (:mod:`terra.repetitive_shear`); default: the cells keep theirs.

        Returns
        -------
        int
            Number of cells whose rut deepened.
        """
        # the one-wheel case of record_passes (one footprint and one unloading rule for both)
        return self.record_passes(np.reshape(np.asarray(point, dtype=float), (1, 3)),
                                  np.reshape(np.asarray(normal, dtype=float), (1, 3)), [heading], width,
                                  [length_behind], [virgin], unloading, None if shear is None else [shear])

    def _load_cells(self, i, j, depth, p_virgin, unloading):
        """Cells (i, j) loaded to ``depth`` [m] by a pass (``p_virgin`` [Pa] the virgin curve at that depth): those
        loaded beyond z_u take (depth, p_virgin) and the unloading stiffness of ``unloading`` (None: the terrain's);
        returns how much deeper each rut became [m] (the soil lowered by the caller)."""
        z_s_old = self.layer_thickness - self.thickness[i, j]
        deeper = depth > self.z_u[i, j]
        z_u = np.where(deeper, depth, self.z_u[i, j])
        p_u = np.where(deeper, p_virgin, self.p_u[i, j])
        law = self.repetitive_loading if unloading is None else unloading
        k_u = np.where(deeper, law.unloading_stiffness(z_u), self.k_u[i, j])
        # Wong's unloading line: rut z_s = z_u - p_u / k_u
        z_s_new = rut_depth(z_u, p_u, k_u)
        self.z_u[i, j], self.p_u[i, j], self.k_u[i, j] = z_u, p_u, k_u
        return np.maximum(z_s_new - z_s_old, 0.0)

    def record_passes(self, points, normals, headings, width, lengths_behind, virgins, unloading=None,
                      shears=None) -> int:
        """:meth:`record_pass` of k wheels (``points``, ``normals`` (k, 3), ``headings``, ``lengths_behind`` (k,), k
        ``virgins``, ``shears`` (k, 2) or None) in one pass (:func:`terra.rut_footprint.rut_footprints`), or wheel by
        wheel where two share a cell (rut or berm): the terrain of k record_pass calls in order, bit for bit."""
        if getattr(self, "_touched", None) is not None:
            raise RuntimeError("record_passes inside DeformableTerrain.frozen_cells(): the cells are frozen there; "
                               "record the ruts after the context")
        P, N = np.asarray(points, dtype=float).reshape(-1, 3), np.asarray(normals, dtype=float).reshape(-1, 3)
        headings, lengths = np.asarray(headings, dtype=float), np.asarray(lengths_behind, dtype=float).reshape(-1)
        if {len(N), len(headings), len(lengths), len(virgins)} != {len(P)}:
            raise ValueError(f"record_passes: {len(P)} points, {len(N)} normals, {len(headings)} headings, "
                             f"{len(lengths)} lengths_behind and {len(virgins)} virgin laws (one of each per wheel)")
        check_range("contact normal n_z", N[:, 2], 0.0, lo_open=True)
        check_scalar("width", width, 0.0, lo_open=True, unit="m")
        check_range("length_behind", lengths, 0.0, unit="m")
        fp = rut_footprints((self.x_0, self.y_0), self.cell_size, (self.n_x, self.n_y), P, headings, width, lengths)
        w, i, j = fp.wheel, fp.i, fp.j
        if not len(w):
            return 0
        # berm cells on the grid (never under their own wheel: tests/terra/test_record_passes.py)
        bi, bj, ok = self._berm_cells(i, j, fp.d_lat, fp.e_x[w], fp.e_y[w], width)
        if len(P) > 1 and wheels_share_cells(np.concatenate([w, w[ok]]), np.concatenate([i, bi[ok]]),
                                             np.concatenate([j, bj[ok]])):
            return sum(self.record_pass(P[k], N[k], float(headings[k]), width, float(lengths[k]), virgins[k],
                                        unloading, None if shears is None else shears[k]) for k in range(len(P)))
        px, py, pz, nx, ny, nz = (a[w] for a in (*P.T, *N.T))      # per cell: its wheel's point and normal
        # depth below the original surface of the contact plane through the lowest rim point
        depth = self.surface.height(fp.x, fp.y) - (pz - (nx * (fp.x - px) + ny * (fp.y - py)) / nz)
        # each wheel's virgin curve on its own cells
        ends = np.searchsorted(w, np.arange(len(P) + 1))
        p_virgin = np.concatenate([virgins[k](np.maximum(depth[ends[k]:ends[k + 1]], 0.0)) for k in range(len(P))
                                   if ends[k + 1] > ends[k]])
        dz = self._load_cells(i, j, depth, p_virgin, unloading)
        if shears is not None:
            self.shear_x[i, j], self.shear_y[i, j] = np.asarray(shears, dtype=float)[w].T
        self._lower(i, j, dz, bi, bj, ok)
        return int(np.count_nonzero(dz > 0.0))

    def _berm_cells(self, i, j, d_lat, ex, ey, width):
        """Berm cells (bi, bj) of cells (i, j) at d_lat from a wheel's mid-plane, heading (ex, ey); on the grid?"""
        # berm cells just outside the wheel's side edges, on the side of each cell
        side = np.where(d_lat >= 0.0, 1.0, -1.0)
        offset = side * 0.5 * width + side * self.cell_size - d_lat
        bx = self.x_0 + (i + 0.5) * self.cell_size + offset * (-ey)
        by = self.y_0 + (j + 0.5) * self.cell_size + offset * ex
        return self._cell_index(bx, by)

    def _lower(self, i, j, dz, bi, bj, ok) -> None:
        """Lower cells (i, j) by dz, conserving mass: compaction, and the berm share moved to (bi, bj) where ok."""
        t_old = self.thickness[i, j]
        if np.any(t_old - dz <= 0.0):
            raise ValueError(f"rut depth {float(np.max(self.layer_thickness - t_old + dz)):g} m is outside the "
                             f"allowed range [0, {self.layer_thickness:g}) m (deformable layer thickness H)")
        mass = self.rho[i, j] * t_old
        moved = self.berm_fraction * dz * self.rho[i, j]           # per unit area, kg/m^2
        moved = np.where(ok, moved, 0.0)
        # conservation: the column keeps the mass it does not push away; thickness drops by dz
        self.thickness[i, j] = t_old - dz
        self.rho[i, j] = (mass - moved) / (t_old - dz)
        # the berm cell receives that mass at its own density
        np.add.at(self.thickness, (bi[ok], bj[ok]), moved[ok] / self.rho[bi[ok], bj[ok]])
