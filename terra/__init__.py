"""terra: wheel–soil terramechanics for planetary rovers.

Steady-state rigid wheel on soft soil after Bekker, Wong–Reece and Janosi–Hanamoto (Eqs. 1–17 of the ASTRA 2006
paper), the tractive prediction module, and rigid-ground friction. One module per law:

- :mod:`terra.pressure_sinkage` — Bekker, Eq. 1
- :mod:`terra.bekker_law` — Eq. 1 for a wheel (its width, the slip-sinkage exponent) as the law p(z) a contact takes
- :mod:`terra.slip` — slip of driven and braked wheels, Eqs. 3–7
- :mod:`terra.shear_displacement` — Eqs. 11–12
- :mod:`terra.shear` — Janosi–Hanamoto, Eq. 13
- :mod:`terra.combined_shear` — shear in one direction: the shear-displacement vector, isotropic Janosi–Hanamoto
- :mod:`terra.repetitive_shear` — the shear a rut keeps for following wheels (multipass)
- :mod:`terra.transient_shear` — the contact deflection: shear that builds up as the rim travels
- :mod:`terra.slip_sinkage` — slip-dependent sinkage exponent (Ding et al. 2011)
- :mod:`terra.bulldozing` — front bulldozing of a deeply sunk wheel
- :mod:`terra.grousers` — grouser thrust (passive earth pressure on the grouser faces)
- :mod:`terra.quadrature` — the quadrature rule of the contact integrals
- :mod:`terra.stress_distribution` — Wong–Reece normal stress
- :mod:`terra.contact` — Eqs. 2, 14–17
- :mod:`terra.steady_state` — load-carrying entry angle, TPM
- :mod:`terra.rigid_ground` — μ–slip curve (Fig. 3)
- :mod:`terra.rheology` — the rheological (elasto-plastic, viscous) soil, Eqs. 18–24
- :mod:`terra.rheology_curves` — its loading curves: closed form Eq. 22, quasi-static, steady rolling
- :mod:`terra.rheology_fit` — the rheological soil fitted to Bekker's Eq. 1
- :mod:`terra.multipass` — Wong's unloading–reloading relation, rut depth
- :mod:`terra.lateral` — side force at a slip angle (Ishigami et al. 2007)
- :mod:`terra.surfaces` — terrain shapes (plane, slope, cosine bump) and their normal
- :mod:`terra.terrain` — terrains on those shapes, and the deformable terrain with ruts
- :mod:`terra.protocol` — the STI-style wheel–ground protocol (wheel state, outputs, base class)
- :mod:`terra.interface` — its soft-soil implementations for multibody codes
- :mod:`terra.soft_soil_base` — the evaluation they share (branch blend, transient shear, rut commit)
- :mod:`terra.batch_contact` — the same contact laws fused into one pass over k wheels (the rover's hot path)
- :mod:`terra.rigid_contact` — rigid ground for the interface (penalty normal force, μ–slip curve)
- :mod:`terra.tydex` — TYDEX 1.3 files
- :mod:`terra.tydex_constants` — the project's TYDEX CONSTANTS: Wheel, Soil, RheologicalSoil in and out of a file

Examples
--------
>>> import terra
>>> r = terra.steady_state(terra.wheels.MER, terra.soils.get("dry_sand"), load=60.0, slip=0.3)
>>> r.normal_force
60.0...
"""
from terra import soils, wheels  # noqa: I001  (the law modules below need the parameter sets first)
from terra.contact import ContactForces, contact_forces
from terra.parameters import Soil, Wheel
from terra.steady_state import SteadyState, steady_state, tpm
from terra import interface, lateral, multipass, rheology, rheology_curves, rheology_fit, terrain
from terra import tydex, tydex_constants
from terra import batch_contact, protocol, rigid_contact

__all__ = ["Soil", "Wheel", "soils", "wheels", "steady_state", "tpm", "SteadyState", "contact_forces",
           "ContactForces", "interface", "lateral", "multipass", "rheology", "rheology_curves", "rheology_fit",
           "terrain", "tydex", "batch_contact", "protocol", "rigid_contact", "tydex_constants"]
