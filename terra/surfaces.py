r"""Continuous ground shapes: a plane, an inclined plane, a cosine bump on either, and their unit normal.

A surface answers, at a horizontal position (x, y) in the world frame (x forward, y left, z up, metres),
``height(x, y)`` [m] and ``gradient(x, y)`` -> (dh/dx, dh/dy); both broadcast. :func:`surface_normal` turns the
gradient into the unit upward normal. Shapes are continuous (the paper: step obstacles are out of scope):
:class:`FlatSurface`, :class:`SlopeSurface`, :class:`CosineBump` (a ridge across the path, on any base surface).
The terrains of :mod:`terra.terrain` (which re-exports these names) put a soil, and ruts, on them.

Symbol table
------------
=========  ===============  =====================================================  ======
symbol     Python           meaning                                                unit
=========  ===============  =====================================================  ======
h          ``height``       surface height                                         m
h_x, h_y   ``gradient``     slopes dh/dx, dh/dy                                    --
n          ``surface_normal``  unit upward normal (-h_x, -h_y, 1)/|..|             --
alpha      ``angle``        inclination of a slope                                 rad
psi        ``azimuth``      horizontal direction a slope rises towards (0 = +x)    rad
x_0        ``x_0``          start of a bump                                        m
L          ``length``       length of a bump along x                               m
a          ``amplitude``    height of a bump (a < 0: a trough)                     m
=========  ===============  =====================================================  ======
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from terra._checks import check_scalar


@dataclass(frozen=True)
class FlatSurface:
    """A horizontal plane at ``level`` m.

    Examples
    --------
    >>> float(FlatSurface(0.0).height(1.0, 2.0))
    0.0
    """

    level: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "level", check_scalar("surface level", self.level, unit="m"))

    def height(self, x, y):
        """Height at (x, y), m; broadcasts."""
        return self.level + 0.0 * (np.asarray(x, dtype=float) + np.asarray(y, dtype=float))

    def gradient(self, x, y):
        """(dh/dx, dh/dy); broadcasts."""
        zero = 0.0 * (np.asarray(x, dtype=float) + np.asarray(y, dtype=float))
        return zero, zero


@dataclass(frozen=True)
class SlopeSurface:
    """A plane inclined by ``angle`` rad, rising towards the horizontal direction ``azimuth`` rad (0 = +x).

    Examples
    --------
    >>> import math
    >>> s = SlopeSurface(angle=math.radians(20), azimuth=math.pi / 2, level=0.0)   # side slope rising to +y
    >>> round(float(s.height(0.0, 1.0)), 6)
    0.36397
    """

    angle: float
    azimuth: float
    level: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "angle", check_scalar("slope angle", self.angle, -math.pi / 2, math.pi / 2,
                                                       lo_open=True, hi_open=True, unit="rad"))
        object.__setattr__(self, "azimuth", check_scalar("slope azimuth", self.azimuth, unit="rad"))
        object.__setattr__(self, "level", check_scalar("slope level at the origin", self.level, unit="m"))

    def gradient(self, x, y):
        """(dh/dx, dh/dy); broadcasts."""
        g = math.tan(self.angle)
        zero = 0.0 * (np.asarray(x, dtype=float) + np.asarray(y, dtype=float))
        return zero + g * math.cos(self.azimuth), zero + g * math.sin(self.azimuth)

    def height(self, x, y):
        """Height at (x, y), m; broadcasts."""
        gx, gy = self.gradient(0.0, 0.0)
        return self.level + gx * np.asarray(x, dtype=float) + gy * np.asarray(y, dtype=float)


@dataclass(frozen=True)
class CosineBump:
    r"""A ridge across x on a base surface: :math:`h = h_{base} + \frac{a}{2}(1 - \cos(2\pi (x - x_0)/L))` on
    :math:`x_0 \le x \le x_0 + L` (continuous height and slope).

    Parameters
    ----------
    base : surface
        Surface the bump sits on (e.g. :class:`FlatSurface`).
    x_0, length, amplitude : float
        Start, length L > 0 and height a of the bump, m (a < 0 gives a trough).

    Examples
    --------
    >>> b = CosineBump(FlatSurface(0.0), x_0=1.0, length=0.4, amplitude=0.1)
    >>> [round(float(b.height(x, 0.0)), 6) for x in (0.9, 1.2, 1.5)]
    [0.0, 0.1, 0.0]
    """

    base: object
    x_0: float
    length: float
    amplitude: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "x_0", check_scalar("bump start x_0", self.x_0, unit="m"))
        object.__setattr__(self, "length", check_scalar("bump length", self.length, 0.0, lo_open=True, unit="m"))
        object.__setattr__(self, "amplitude", check_scalar("bump amplitude", self.amplitude, unit="m"))

    def _phase(self, x):
        u = (np.asarray(x, dtype=float) - self.x_0) / self.length
        return u, (u >= 0.0) & (u <= 1.0)

    def height(self, x, y):
        """Height at (x, y), m; broadcasts."""
        u, on = self._phase(x)
        bump = np.where(on, 0.5 * self.amplitude * (1.0 - np.cos(2.0 * np.pi * u)), 0.0)
        return self.base.height(x, y) + bump

    def gradient(self, x, y):
        """(dh/dx, dh/dy); broadcasts."""
        u, on = self._phase(x)
        gx, gy = self.base.gradient(x, y)
        slope = np.where(on, 0.5 * self.amplitude * 2.0 * np.pi / self.length * np.sin(2.0 * np.pi * u), 0.0)
        return gx + slope, gy


def surface_normal(surface, x, y):
    r"""Unit upward normal of a surface, :math:`n = (-h_x, -h_y, 1)/\sqrt{1 + h_x^2 + h_y^2}`.

    Parameters
    ----------
    surface : surface
        Anything with ``gradient(x, y) -> (dh/dx, dh/dy)`` (:class:`FlatSurface`, :class:`SlopeSurface`,
        :class:`CosineBump`).
    x, y : float or ndarray
        Horizontal position, m (broadcast together).

    Returns
    -------
    ndarray, shape ``broadcast(x, y).shape + (3,)``

    Examples
    --------
    >>> n = surface_normal(SlopeSurface(math.radians(30), 0.0, 0.0), [0.0, 1.0], 0.0)   # rising towards +x
    >>> np.round(n, 12).tolist() == [[-0.5, 0.0, round(math.cos(math.radians(30)), 12)]] * 2
    True
    >>> surface_normal(FlatSurface(0.0), 1.0, 2.0).tolist()
    [0.0, 0.0, 1.0]
    """
    if type(surface) is FlatSurface:
        # fast path (the rover's hot loop): n = (0, 0, 1) everywhere
        n = np.zeros(np.broadcast(np.asarray(x), np.asarray(y)).shape + (3,))
        n[..., 2] = 1.0
        return n
    gx, gy = np.broadcast_arrays(*surface.gradient(x, y))
    inv = 1.0 / np.sqrt(1.0 + gx * gx + gy * gy)
    n = np.empty(gx.shape + (3,))
    n[..., 0], n[..., 1], n[..., 2] = -gx * inv, -gy * inv, inv
    return n
