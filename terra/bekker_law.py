r"""Bekker's pressure–sinkage law for a wheel: Eq. (1) of the ASTRA 2006 paper with the wheel's width as the plate
dimension and, where the soil has one, the slip-sinkage exponent, as the callable p(z) the contact integrals take.

:func:`bekker_law` builds it from a :class:`terra.Wheel` and a :class:`terra.Soil`; :class:`BekkerLaw` is the
callable (frozen data, so that the quadrature can take the rows of a batch from it). The law itself is
:func:`terra.pressure_sinkage.bekker_pressure`, the exponent n(i) :func:`terra.slip_sinkage.sinkage_exponent`.
Both names are re-exported by :mod:`terra.contact`.

Symbol table
------------
======  ==========  ===============================================  ==========
symbol  Python      meaning                                          unit
======  ==========  ===============================================  ==========
p       ``p``       normal pressure on the rim                       Pa
z       ``z``       sinkage                                          m
k_c     ``k_c``     cohesive modulus of deformation                  N/m^(n+1)
k_phi   ``k_phi``   frictional modulus of deformation                N/m^(n+2)
n       ``n``       sinkage exponent (n(i) with slip-sinkage)        --
b       ``b``       wheel width (the plate dimension of Eq. 1)       m
i       ``slip``    signed slip (for n(i))                           --
======  ==========  ===============================================  ==========

References
----------
.. [1] M. G. Bekker, *Off-the-Road Locomotion*, University of Michigan Press, 1960.
.. [2] L. Ding, H. Gao, Z. Deng, J. Song, Y. Liu, G. Liu, K. Iagnemma, "Experimental study and analysis on
       driving wheels' performance for planetary exploration rovers moving in deformable soil", Journal of
       Terramechanics 48(1), 27–45, 2011 (the slip-sinkage exponent).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terra.parameters import Soil, Wheel
from terra.pressure_sinkage import bekker_pressure
from terra.slip_sinkage import sinkage_exponent


def bekker_law(wheel: Wheel, soil: Soil, slip=None):
    r"""Bekker's Eq. (1) for this wheel width as a callable p(z), with the slip-sinkage exponent if the soil has one.

    .. math:: p(z) = \left(\frac{k_c}{b} + k_\phi\right) z^{n(i)} \qquad \text{(Eq. 1; } n(i) \text{ of
              :mod:`terra.slip_sinkage`, } n(i) = n \text{ when } n_1 = n_2 = 0)

    Parameters
    ----------
    wheel : Wheel
        Its width b is the plate dimension of Eq. (1).
    soil : Soil
        Supplies k_c, k_φ, n (and n_1, n_2).
    slip : float or ndarray, optional
        Signed slip i for the slip-sinkage exponent (ignored when the soil has none). The law is then called
        with sinkages of shape ``shape(slip) + (m,)``.

    Returns
    -------
    callable
        p(z), Pa, for sinkage z in m (float or ndarray; z <= 0 gives 0).

    Examples
    --------
    >>> import terra
    >>> soil = terra.soils.get("dry_sand")
    >>> p = bekker_law(terra.wheels.MER, soil)
    >>> by_hand = (soil.k_c / 0.16 + soil.k_phi) * 0.01**soil.n
    >>> bool(abs(p(0.01) - by_hand) < 1e-9 * by_hand), float(p(-0.01))
    (True, 0.0)
    >>> sand = terra.soils.get("marssim_sand")                 # n = 0.92 + 0.5 i
    >>> q = bekker_law(terra.wheels.MER, sand, slip=np.array([0.0, 0.4]))
    >>> bool(np.isclose(q(np.full((2, 1), 0.01))[1, 0], (sand.k_c / 0.16 + sand.k_phi) * 0.01**1.12))
    True
    """
    n = soil.n
    if slip is not None and soil.slip_sinkage:
        # Ding et al. (2011): the exponent of Eq. (1) depends on the slip
        n = sinkage_exponent(soil.n, soil.n_1, soil.n_2, slip)[..., None]
    return BekkerLaw(soil.k_c, soil.k_phi, n, wheel.width)


@dataclass(frozen=True)
class BekkerLaw:
    """Bekker's Eq. (1) as a callable pressure law p(z) (:func:`bekker_law`); the exponent n may be per element
    (an array with a trailing axis of length 1, from the slip-sinkage law).

    Examples
    --------
    >>> law = BekkerLaw(990.0, 1528430.0, np.array([[1.1], [1.2]]), 0.16)
    >>> law(np.full((2, 1), 0.01)).shape, law.rows(np.array([1])).n.tolist()
    ((2, 1), [[1.2]])
    """

    k_c: float
    k_phi: float
    n: object
    b: float

    def __call__(self, z):
        # Bekker pressure-sinkage, Eq. (1): p = (k_c/b + k_phi) z^n
        return bekker_pressure(z, self.k_c, self.k_phi, self.n, self.b)

    def rows(self, rows) -> "BekkerLaw":
        """The law of the batch elements ``rows`` (a flat batch: the exponent's leading axis)."""
        if np.ndim(self.n) == 0:
            return self
        return BekkerLaw(self.k_c, self.k_phi, np.reshape(self.n, (-1, 1))[rows], self.b)
