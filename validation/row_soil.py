"""A soil whose scalar parameters take one value per row, so that terra solves all rows at once.

An effect that makes c, phi, K, a_0, a_1 or the shear radius a function of a covariate gives every row its own
soil. terra's laws are numpy expressions that broadcast, so :func:`terra.steady_state` evaluates such rows in
one batch when the parameters are arrays of shape (N, 1) (they broadcast against the contact nodes, shape
(N, n)). :class:`RowSoil` carries such arrays: it is terra's own dataclass with the per-row values checked here,
row by row, against terra's ranges (:func:`row_soil` builds a terra.Soil at each row's values) instead of
terra's scalar checks. (A per-row wheel radius would not broadcast: it multiplies both (N,) sums and (N, n)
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
    names = list(arrays)
    # each distinct row once (a batched Jacobian tiles the data: a few distinct soils over many rows), in row order
    _, first = np.unique(np.column_stack([arrays[k] for k in names]), axis=0, return_index=True)
    for k in np.sort(first):
        try:
            soil.replace(**{name: float(arrays[name][k]) for name in names})
        except ValueError as exc:
            raise ValueError(f"row {k}: {exc}") from None
    fields = {f.name: getattr(soil, f.name) for f in dataclasses.fields(soil)}
    fields.update({name: a[:, None] for name, a in arrays.items()})
    return RowSoil(**fields)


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
