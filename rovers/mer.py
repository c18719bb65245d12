"""NASA MER (Spirit / Opportunity) rocker-bogie with differential, as an :mod:`mbs` model (data only).

Side view (left side; x forward, z up; the right side mirrors it in y)::

                     rocker pivot R (on chassis)
         chassis ====[R]===================
                    /   \\
        bogie pivot B     \\  rocker
                /  \\        \\
               /    \\        | steering axis (z)
             (W)    (W)     (W)
             rear   middle  front         wheel spin axis: y

    differential (bar on the chassis top): theta_rocker_left = -theta_rocker_right (chassis pitch is the mean)

Bodies: chassis (free 6-DOF base), rocker_left/right (revolute y on the chassis, tied by the differential),
bogie_left/right (revolute y on the rocker), steer_{front,rear}_{left,right} (prescribed revolute z: the four
corner wheels steer), wheel_{front,middle,rear}_{left,right} (revolute y: wheel spin). 15 DOF
(6 base + 1 differential + 2 bogies + 6 spins) and 4 prescribed steering angles.

Frames (rovers.md): chassis frame x forward, y left, z up, origin at ground level below the chassis reference
point with the rover at rest on flat ground, so ``initial_state()`` (identity attitude, zero joint angles)
puts every wheel centre at z = 0.13 m, i.e. the wheels touch z = 0.

Symbol table
------------
==========  ====================  ==============================================  =======
symbol      Python name           meaning                                         SI unit
==========  ====================  ==============================================  =======
r_w         ``WHEEL_RADIUS_M``    wheel radius                                    m
b_w         ``WHEEL_WIDTH_M``     wheel width                                     m
m_c         ``MASS_KG["chassis"]`` chassis mass (incl. deck, solar array, mast)   kg
g           ``gravity``           gravity, world axes                             m/s^2
theta_L/R   ``q_rocker_left``     rocker angles relative to the chassis           rad
==========  ====================  ==============================================  =======

References
----------
rovers.md (project reference facts): total mass 174 kg (JPL); wheel radius 0.13 m; geometry PLACEHOLDER from
Project Chrono's public Curiosity model scaled by 0.52; mass split PLACEHOLDER.
"""
from __future__ import annotations

from mbs.model import Body, Joint, LinearConstraint, Model, Point, box_inertia, cylinder_inertia

__all__ = ["model", "initial_state", "straight_steering", "GRAVITY_MARS", "GRAVITY_EARTH", "STEERING_JOINTS",
           "SPIN_JOINTS", "WHEEL_POINTS", "WHEEL_RADIUS_M", "GEOMETRY_M", "MASS_KG"]

#: gravity vectors, world axes, m/s^2 (rovers.md)
GRAVITY_MARS = (0.0, 0.0, -3.71)
GRAVITY_EARTH = (0.0, 0.0, -9.81)

WHEEL_RADIUS_M = 0.13  # rovers.md: 26 cm diameter (JPL)
WHEEL_WIDTH_M = 0.16  # rovers.md: commonly quoted, not verified

#: left-side points in the chassis frame at rest, m; right side mirrors y (rovers.md)
GEOMETRY_M = {
    "front_wheel": (0.569, 0.553, 0.130),  # PLACEHOLDER: Chrono Curiosity x 0.52
    "middle_wheel": (-0.046, 0.621, 0.130),  # PLACEHOLDER: Chrono Curiosity x 0.52
    "rear_wheel": (-0.605, 0.553, 0.130),  # PLACEHOLDER: Chrono Curiosity x 0.52
    "rocker_pivot": (0.111, 0.314, 0.455),  # PLACEHOLDER: Chrono Curiosity x 0.52
    "bogie_pivot": (-0.281, 0.439, 0.335),  # PLACEHOLDER: Chrono Curiosity x 0.52
}

#: masses, kg (sum 174 kg = JPL total; the split is rovers.md's PLACEHOLDER)
MASS_KG = {
    "chassis": 145.0,  # PLACEHOLDER: body, deck, solar array, mast
    "rocker": 4.0,  # PLACEHOLDER
    "bogie": 3.0,  # PLACEHOLDER
    "steer": 0.5,  # PLACEHOLDER: steering actuator + bracket, part of the 2.5 kg "wheel with its drive"
    "corner_wheel": 2.0,  # PLACEHOLDER: 2.5 kg wheel with drive minus the 0.5 kg steering bracket
    "middle_wheel": 2.5,  # PLACEHOLDER: wheel with its drive
}

CHASSIS_COM_M = (0.0, 0.0, 0.45)  # PLACEHOLDER (rovers.md): 0.45 m above ground at x = 0
CHASSIS_BOX_M = (1.0, 0.8, 0.4)  # PLACEHOLDER: inertia of a uniform box of this size
ROCKER_BOX_M = (0.85, 0.1, 0.3)  # PLACEHOLDER: box spanning pivot -> front wheel -> bogie pivot
BOGIE_BOX_M = (0.6, 0.1, 0.2)  # PLACEHOLDER: box spanning middle and rear wheels
STEER_BOX_M = (0.1, 0.1, 0.1)  # PLACEHOLDER
STEER_COM_HEIGHT_M = 0.1  # PLACEHOLDER: steering bracket centre of mass above the wheel centre

SIDES = {"left": 1.0, "right": -1.0}
STEERING_JOINTS = tuple(f"steer_{p}_{s}" for s in SIDES for p in ("front", "rear"))
SPIN_JOINTS = tuple(f"spin_{p}_{s}" for s in SIDES for p in ("front", "middle", "rear"))
WHEEL_POINTS = tuple(f"centre_{p}_{s}" for s in SIDES for p in ("front", "middle", "rear"))


def _sub(a, b, sign=1.0):
    """a - b with the y components mirrored by ``sign`` (left +1, right -1)."""
    return (a[0] - b[0], sign * (a[1] - b[1]), a[2] - b[2])


def wheel_assembly(position: str, side: str, parent: str, origin, steered: bool, wheel_mass_kg: float):
    """Bodies, joints and centre point of one wheel (with an optional steering bracket) at ``origin``.

    ``origin`` is the wheel centre in the parent frame. A steered wheel hangs from a bracket on a prescribed
    revolute joint about z through the wheel centre; the spin joint is about y.

    Examples
    --------
    A steered corner wheel: bracket on a prescribed steering joint (z), the wheel spinning about y below it, with
    the spin inertia of a solid disc, m r^2 / 2:

    >>> bodies, joints, centre = wheel_assembly("front", "left", "rocker_left", (0.5, 0.1, -0.2), True, 2.0)
    >>> [b.name for b in bodies], centre.name, centre.body
    (['steer_front_left', 'wheel_front_left'], 'centre_front_left', 'wheel_front_left')
    >>> for j in joints:
    ...     print(j.name, j.parent, j.axis, j.prescribed)
    steer_front_left rocker_left (0.0, 0.0, 1.0) True
    spin_front_left steer_front_left (0.0, 1.0, 0.0) False
    >>> round(bodies[1].inertia[1][1], 12) == round(2.0 * WHEEL_RADIUS_M ** 2 / 2, 12)
    True

    An unsteered middle wheel spins directly on its parent, at ``origin``:

    >>> bodies, joints, _ = wheel_assembly("middle", "right", "bogie_right", (0.3, 0.0, -0.1), False, 2.5)
    >>> len(bodies), joints[0].parent, joints[0].origin
    (1, 'bogie_right', (0.3, 0.0, -0.1))
    """
    tag = f"{position}_{side}"
    bodies, joints = [], []
    wheel_parent, wheel_origin = parent, origin
    if steered:
        steer_mass = MASS_KG["steer"]
        bodies.append(Body(f"steer_{tag}", steer_mass, (0.0, 0.0, STEER_COM_HEIGHT_M),
                           box_inertia(steer_mass, *STEER_BOX_M)))
        joints.append(Joint(f"steer_{tag}", "revolute", parent, f"steer_{tag}", origin=origin, axis=(0, 0, 1),
                            prescribed=True))
        wheel_parent, wheel_origin = f"steer_{tag}", (0.0, 0.0, 0.0)
    bodies.append(Body(f"wheel_{tag}", wheel_mass_kg, (0.0, 0.0, 0.0),
                       cylinder_inertia(wheel_mass_kg, WHEEL_RADIUS_M, WHEEL_WIDTH_M, axis=1)))
    joints.append(Joint(f"spin_{tag}", "revolute", wheel_parent, f"wheel_{tag}", origin=wheel_origin, axis=(0, 1, 0)))
    return bodies, joints, Point(f"centre_{tag}", f"wheel_{tag}", (0.0, 0.0, 0.0))


def model(gravity) -> Model:
    """The MER model for ``gravity`` (m/s^2, world axes: e.g. :data:`GRAVITY_MARS`).

    Examples
    --------
    >>> m = model(GRAVITY_MARS)
    >>> m.dof, len(m.bodies), round(m.total_mass_kg, 6)
    (15, 15, 174.0)
    """
    g = GEOMETRY_M
    bodies = [Body("chassis", MASS_KG["chassis"], CHASSIS_COM_M, box_inertia(MASS_KG["chassis"], *CHASSIS_BOX_M))]
    joints = [Joint("base", "free", "world", "chassis")]
    points = []
    for side, sgn in SIDES.items():
        pivot = (g["rocker_pivot"][0], sgn * g["rocker_pivot"][1], g["rocker_pivot"][2])
        rocker_com = (0.022, sgn * 0.121, -0.082)  # PLACEHOLDER: centroid of pivot, front mount, bogie pivot
        bodies.append(Body(f"rocker_{side}", MASS_KG["rocker"], rocker_com, box_inertia(MASS_KG["rocker"], *ROCKER_BOX_M)))
        joints.append(Joint(f"rocker_{side}", "revolute", "chassis", f"rocker_{side}", origin=pivot, axis=(0, 1, 0)))
        bogie_origin = _sub(g["bogie_pivot"], g["rocker_pivot"], sgn)
        bogie_com = (-0.03, sgn * 0.1, -0.1)  # PLACEHOLDER: between the middle and rear wheel mounts
        bodies.append(Body(f"bogie_{side}", MASS_KG["bogie"], bogie_com, box_inertia(MASS_KG["bogie"], *BOGIE_BOX_M)))
        joints.append(Joint(f"bogie_{side}", "revolute", f"rocker_{side}", f"bogie_{side}", origin=bogie_origin,
                            axis=(0, 1, 0)))
        for position, parent, ref, steered in (("front", f"rocker_{side}", "rocker_pivot", True),
                                               ("middle", f"bogie_{side}", "bogie_pivot", False),
                                               ("rear", f"bogie_{side}", "bogie_pivot", True)):
            mass = MASS_KG["corner_wheel"] if steered else MASS_KG["middle_wheel"]
            b, j, p = wheel_assembly(position, side, parent, _sub(g[f"{position}_wheel"], g[ref], sgn), steered, mass)
            bodies += b
            joints += j
            points.append(p)
    # MER differential: theta_left = -theta_right relative to the chassis (rovers.md)
    differential = LinearConstraint("differential", (("rocker_left", 1.0), ("rocker_right", 1.0)),
                                    dependent="rocker_right")
    return Model("mer", tuple(bodies), tuple(joints), tuple(points), (differential,), gravity=gravity)


def initial_state(x: float = 0.0, y: float = 0.0, z: float = 0.0):
    """q0, u0 at rest: chassis frame origin at (x, y, z) in the world, level, all joint angles zero.

    Examples
    --------
    >>> q0, u0 = initial_state()
    >>> q0.shape, u0.shape
    ((16,), (15,))
    """
    import numpy as np

    q0 = np.zeros(16)
    q0[:3] = (x, y, z)
    q0[3] = 1.0
    return q0, np.zeros(15)


def straight_steering():
    """Prescribed motion holding the four steering angles at zero (for :func:`mbs.simulate`).

    Examples
    --------
    >>> sorted(straight_steering())[0]
    'steer_front_left'
    """
    from mbs.simulate import constant

    return {name: constant(0.0) for name in STEERING_JOINTS}
