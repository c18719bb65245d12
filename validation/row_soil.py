"""A soil whose scalar parameters take one value per row, so that terra solves all rows at once.

An effect that makes c, phi, K, a_0, a_1 or the shear radius a function of a covariate gives every row its own
soil. terra's laws are numpy expressions that broadcast, so :func:`terra.steady_state` evaluates such rows in
one batch when the parameters are arrays of shape (N, 1) (they broadcast against the contact nodes, shape
(N, n)). :class:`RowSoil` carries such arrays: it is terra's own dataclass with the per-row values checked here
against terra's ranges (:func:`row_soil` builds a terra.Soil at the rows that decide it, and names the first row
terra refuses) instead of terra's scalar checks. (A per-row wheel radius would not broadcast: it multiplies both (N,) sums and (N, n)
node arrays in terra's contact integrals; the loop solves such rows one radius at a time.) The loop uses them for
speed only:
:mod:`validation.wheel_prediction` falls back to one terra call per distinct soil when terra refuses arrays
(a test holds the two paths equal).

Symbols
-------
=========  =================  ============================================  ======
symbol     Python name        meaning                                       unit
=========  =================  ============================================  ======
N          ``n_rows``         rows of the batch                             -
=========  =================  ============================================  ======
"""
from __future__ import annotations

import dataclasses

import numpy as np

import terra

#: the soil parameters a row may carry on its own
ROW_PARAMETERS = ("c", "phi", "K", "a_0", "a_1")


@dataclasses.dataclass(frozen=True, eq=False)
class RowSoil(terra.Soil):
    """terra.Soil with per-row arrays (shape (N, 1)) for some of c, phi, K, a_0, a_1; built by :func:`row_soil`.

    Examples
    --------
    >>> s = row_soil(terra.soils.get("dry_sand"), {"K": np.array([0.01, 0.02])})
    >>> s.K.shape, isinstance(s, terra.Soil)
    ((2, 1), True)
    """

    def __post_init__(self) -> None:
        # checked row by row in row_soil() (terra's own checks take scalars only)
        return None


def row_soil(soil, per_row: dict) -> terra.Soil:
    """``soil`` with the parameters of ``per_row`` (name -> array (N,)) taking one value per row.

    Every row's soil is validated by terra (a ValueError names the row). With no per-row parameter the soil
    itself is returned.

    Examples
    --------
    >>> row_soil(terra.soils.get("dry_sand"), {"phi": np.array([0.3, 2.0])})
    Traceback (most recent call last):
    ...
    ValueError: row 1: soil friction angle phi = 2 rad is outside the allowed range [0, 1.5708)
    """
    if not per_row:
        return soil
    unknown = set(per_row) - set(ROW_PARAMETERS)
    if unknown:
        raise ValueError(f"per-row soil parameters {sorted(unknown)} are not among {ROW_PARAMETERS}")
    arrays = {k: np.asarray(v, dtype=float).reshape(-1) for k, v in per_row.items()}
    if any(_fails(soil, arrays, k) for k in _extreme_rows(soil, arrays)):
        # name the first row terra refuses
        for k in range(len(next(iter(arrays.values())))):
            try:
                soil.replace(**{name: float(a[k]) for name, a in arrays.items()})
            except ValueError as exc:
                raise ValueError(f"row {k}: {exc}") from None
    fields = {f.name: getattr(soil, f.name) for f in dataclasses.fields(soil)}
    fields.update({name: a[:, None] for name, a in arrays.items()})
    return RowSoil(**fields)


def _extreme_rows(soil, arrays) -> list:
    """The rows that decide whether terra accepts every row: terra's ranges of c, phi, K, a_0, a_1 are intervals,
    coupled only by a_1 <= a_0 and a_0 + a_1 <= 1, so each parameter's smallest and largest row, the rows of the
    largest a_1 - a_0 and a_0 + a_1, and the first non-finite row are enough (a batched Jacobian has N B rows,
    all distinct under a dependence: checking each built N B terra soils per call, a third of its time).

    Examples
    --------
    >>> _extreme_rows(terra.soils.get("dry_sand"), {"K": np.array([0.02, 0.01, 0.03]), "a_1": np.array([0.1, 0.2, 0.0])})
    [1, 2]
    """
    rows = set()
    for a in arrays.values():
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            rows.add(int(bad[0]))
        else:
            rows.update((int(np.argmin(a)), int(np.argmax(a))))
    a_0 = arrays.get("a_0", soil.a_0)
    a_1 = arrays.get("a_1", soil.a_1)
    for coupled in (np.broadcast_to(a_1 - a_0, (len(next(iter(arrays.values()))),)),
                    np.broadcast_to(a_0 + a_1, (len(next(iter(arrays.values()))),))):
        if np.all(np.isfinite(coupled)):
            rows.add(int(np.argmax(coupled)))
    return sorted(rows)


def _fails(soil, arrays, k) -> bool:
    """terra refuses row k's soil."""
    try:
        soil.replace(**{name: float(a[k]) for name, a in arrays.items()})
    except ValueError:
        return True
    return False


def subset_soil(soil, index):
    """The soil of the rows ``index`` (a plain terra.Soil is shared by every row).

    Examples
    --------
    >>> s = row_soil(terra.soils.get("dry_sand"), {"K": np.array([0.01, 0.02, 0.03])})
    >>> subset_soil(s, np.array([2])).K.ravel().tolist()
    [0.03]
    """
    if not isinstance(soil, RowSoil):
        return soil
    fields = {f.name: getattr(soil, f.name) for f in dataclasses.fields(soil)}
    fields.update({k: v[index] for k, v in fields.items() if isinstance(v, np.ndarray)})
    return RowSoil(**fields)
