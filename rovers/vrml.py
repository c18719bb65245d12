"""VRML97 animation export: every body animated by interpolators, the terrain (with its ruts) as a mesh.

The file follows ISO/IEC 14772-1:1997 (VRML97) as summarised in the project's formats reference: one
``DEF CLOCK TimeSensor`` drives, per body, a ``PositionInterpolator`` and an ``OrientationInterpolator``
(keys are time fractions in [0, 1], non-decreasing, one keyValue per key; rotations as axis-angle in radians)
routed to the body's ``Transform``. The rover world is z-up, VRML is y-up: everything sits inside one
``Transform { rotation 1 0 0 -1.5708 }``. The terrain is a static ``IndexedFaceSet`` built from a height
field, so ruts left by the wheels are visible.

Symbol table
------------
=======  ===================  ===============================================  =======
symbol   Python name          meaning                                          SI unit
=======  ===================  ===============================================  =======
t        ``times``            sample times                                     s
T        ``duration``         cycle interval (t[-1] - t[0])                    s
r        ``positions``        body frame origin in the world frame             m
R        ``rotations``        body-to-world rotation matrix                    1
n, phi   --                   rotation axis (unit) and angle                   1, rad
z(x,y)   ``heights``          terrain height field                             m
=======  ===================  ===============================================  =======
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["BodyTrack", "TerrainMesh", "axis_angle", "write_vrml", "vrml_text"]


@dataclass(frozen=True)
class BodyTrack:
    """The motion of one body and how it looks.

    Parameters
    ----------
    name : str
        VRML DEF name (letters, digits, underscore; must not start with a digit).
    positions : (n_t, 3) array
        Body origin in the world frame [m].
    rotations : (n_t, 3, 3) array
        Body-to-world rotation matrices.
    shape : tuple
        ``("box", (lx, ly, lz))`` or ``("cylinder", radius, width)`` (a wheel; axis along the body y axis) or
        ``("sphere", radius)``.
    colour : tuple of 3 floats in [0, 1]

    Examples
    --------
    A box that moves 0.2 m forward in 2 s without turning; the arrays are stored as floats:

    >>> t = np.linspace(0.0, 2.0, 3)
    >>> body = BodyTrack("chassis", np.column_stack([0.1 * t, 0 * t, 0 * t + 0.45]),
    ...                  np.repeat(np.eye(3)[None], 3, axis=0), ("box", (1.0, 0.6, 0.3)))
    >>> body.positions.shape, body.rotations.shape, body.positions[-1].tolist()
    ((3, 3), (3, 3, 3), [0.2, 0.0, 0.45])

    A name that is not a VRML identifier, or rotations that do not match the positions, are refused:

    >>> BodyTrack("1st wheel", np.zeros((3, 3)), np.repeat(np.eye(3)[None], 3, axis=0), ("sphere", 0.1))
    Traceback (most recent call last):
        ...
    ValueError: VRML body name must be an identifier (letters, digits, _), got '1st wheel'
    >>> BodyTrack("wheel", np.zeros((3, 3)), np.repeat(np.eye(3)[None], 2, axis=0), ("sphere", 0.1))
    Traceback (most recent call last):
        ...
    ValueError: body wheel: positions (n, 3) and rotations (n, 3, 3) disagree: (3, 3) vs (2, 3, 3)
    """

    name: str
    positions: np.ndarray
    rotations: np.ndarray
    shape: tuple
    colour: tuple = (0.7, 0.7, 0.7)

    def __post_init__(self):
        if not self.name or not (self.name[0].isalpha() or self.name[0] == "_") or \
                not all(ch.isalnum() or ch == "_" for ch in self.name):
            raise ValueError(f"VRML body name must be an identifier (letters, digits, _), got {self.name!r}")
        p = np.asarray(self.positions, dtype=float)
        R = np.asarray(self.rotations, dtype=float)
        if p.ndim != 2 or p.shape[1] != 3 or R.shape != (p.shape[0], 3, 3):
            raise ValueError(f"body {self.name}: positions (n, 3) and rotations (n, 3, 3) disagree: "
                             f"{p.shape} vs {R.shape}")
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(R))):
            raise ValueError(f"body {self.name}: positions and rotations must be finite")
        if self.shape[0] not in ("box", "cylinder", "sphere"):
            raise ValueError(f"body {self.name}: shape must be box, cylinder or sphere, got {self.shape[0]!r}")
        object.__setattr__(self, "positions", p)
        object.__setattr__(self, "rotations", R)


@dataclass(frozen=True)
class TerrainMesh:
    """A height field z(x, y) on a regular grid, drawn as a static surface.

    Parameters
    ----------
    x : (n_x,) array, increasing [m]
    y : (n_y,) array, increasing [m]
    heights : (n_x, n_y) array [m]
    colour : tuple of 3 floats

    Examples
    --------
    A 3 x 2 grid with a 2 cm deep rut along x = 0.5 m:

    >>> mesh = TerrainMesh([0.0, 0.5, 1.0], [-0.5, 0.5], [[0.0, 0.0], [-0.02, -0.02], [0.0, 0.0]])
    >>> mesh.heights.shape, float(mesh.heights.min())
    ((3, 2), -0.02)
    >>> TerrainMesh([0.0, 1.0, 0.5], [-0.5, 0.5], np.zeros((3, 2)))
    Traceback (most recent call last):
        ...
    ValueError: terrain grid: x and y must increase strictly and heights be finite
    """

    x: np.ndarray
    y: np.ndarray
    heights: np.ndarray
    colour: tuple = field(default=(0.76, 0.45, 0.28))

    def __post_init__(self):
        x, y, z = (np.asarray(a, dtype=float) for a in (self.x, self.y, self.heights))
        if x.ndim != 1 or y.ndim != 1 or z.shape != (x.size, y.size) or x.size < 2 or y.size < 2:
            raise ValueError(f"terrain grid needs x (n_x>=2,), y (n_y>=2,), heights (n_x, n_y); "
                             f"got {x.shape}, {y.shape}, {z.shape}")
        if not (np.all(np.diff(x) > 0) and np.all(np.diff(y) > 0) and np.all(np.isfinite(z))):
            raise ValueError("terrain grid: x and y must increase strictly and heights be finite")
        for name, a in (("x", x), ("y", y), ("heights", z)):
            object.__setattr__(self, name, a)


def axis_angle(R) -> tuple[np.ndarray, float]:
    r"""Axis n (3,) and angle phi [rad] of a rotation matrix (VRML's rotation field).

    .. math:: \cos\phi = (\mathrm{tr} R - 1)/2, \qquad
              n = \frac{1}{2\sin\phi}(R_{32} - R_{23}, R_{13} - R_{31}, R_{21} - R_{12})

    Near phi = pi the axis comes from the diagonal of (R + I)/2. The identity gives axis (0, 0, 1), angle 0.

    Examples
    --------
    >>> n, phi = axis_angle([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    >>> n.tolist(), round(phi, 12) == round(math.pi / 2, 12)
    ([0.0, 0.0, 1.0], True)
    """
    R = np.asarray(R, dtype=float)
    # rotation angle from the trace: cos(phi) = (tr R - 1) / 2
    c = np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)
    phi = math.acos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if phi < 1e-12:
        return np.array([0.0, 0.0, 1.0]), 0.0
    if math.pi - phi > 1e-6:
        return w / (2.0 * math.sin(phi)), phi
    # near phi = pi: R = 2 n n^T - I, take the largest column of (R + I) / 2
    B = (R + np.eye(3)) / 2.0
    k = int(np.argmax(np.diag(B)))
    n = B[:, k] / math.sqrt(B[k, k])
    return n / np.linalg.norm(n), phi


def _fmt(values) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def _geometry(shape) -> str:
    """The VRML geometry node of a shape tuple."""
    if shape[0] == "box":
        return f"Box {{ size {_fmt(shape[1])} }}"
    if shape[0] == "sphere":
        return f"Sphere {{ radius {shape[1]:.6g} }}"
    # VRML cylinders stand along their local y axis, which is the wheel spin axis already
    return f"Cylinder {{ radius {shape[1]:.6g} height {shape[2]:.6g} }}"


def _body_nodes(body: BodyTrack, keys: np.ndarray, idx: np.ndarray) -> list[str]:
    n0, phi0 = axis_angle(body.rotations[idx[0]])
    geometry = _geometry(body.shape)
    rgb = _fmt(body.colour)
    lines = [f"DEF {body.name} Transform {{",
             f"  translation {_fmt(body.positions[idx[0]])}",
             f"  rotation {_fmt(n0)} {phi0:.6g}",
             f"  children [ Shape {{ appearance Appearance {{ material Material {{ diffuseColor {rgb} }} }}",
             f"                     geometry {geometry} }} ]",
             "}"]
    pos = ",\n    ".join(_fmt(body.positions[i]) for i in idx)
    rots = []
    for i in idx:
        n, phi = axis_angle(body.rotations[i])
        rots.append(f"{_fmt(n)} {phi:.6g}")
    key = _fmt(keys)
    lines += [f"DEF PI_{body.name} PositionInterpolator {{", f"  key [ {key} ]",
              f"  keyValue [ {pos} ]", "}",
              f"DEF OI_{body.name} OrientationInterpolator {{", f"  key [ {key} ]",
              "  keyValue [ " + ",\n    ".join(rots) + " ]", "}"]
    return lines


def _terrain_nodes(terrain: TerrainMesh) -> list[str]:
    X, Y = np.meshgrid(terrain.x, terrain.y, indexing="ij")
    points = np.column_stack([X.ravel(), Y.ravel(), terrain.heights.ravel()])
    n_y = terrain.y.size
    faces = []
    for i in range(terrain.x.size - 1):
        for j in range(n_y - 1):
            a, b, c, d = i * n_y + j, (i + 1) * n_y + j, (i + 1) * n_y + j + 1, i * n_y + j + 1
            faces.append(f"{a} {b} {c} {d} -1")
    coords = ",\n      ".join(_fmt(p) for p in points)
    return ["DEF TERRAIN Shape {",
            f"  appearance Appearance {{ material Material {{ diffuseColor {_fmt(terrain.colour)} }} }}",
            "  geometry IndexedFaceSet {", "    solid FALSE", "    creaseAngle 1.0",
            f"    coord Coordinate {{ point [ {coords} ] }}",
            "    coordIndex [ " + ", ".join(faces) + " ]", "  }", "}"]


def vrml_text(times, bodies, terrain: TerrainMesh | None = None, max_frames: int = 400) -> str:
    """The VRML97 animation as text (see :func:`write_vrml`).

    Examples
    --------
    One body over 2 s on a flat 2 x 2 terrain: the VRML97 header, one clock whose cycle is the duration, the
    terrain as one quad, and four routes per body (clock to both interpolators, interpolators to the Transform):

    >>> t = np.linspace(0.0, 2.0, 5)
    >>> box = BodyTrack("chassis", np.column_stack([0.1 * t, 0 * t, 0 * t + 0.45]),
    ...                 np.repeat(np.eye(3)[None], 5, axis=0), ("box", (1.0, 0.6, 0.3)))
    >>> text = vrml_text(t, [box], TerrainMesh([0.0, 1.0], [-1.0, 1.0], np.zeros((2, 2))))
    >>> lines = text.splitlines()
    >>> lines[0]
    '#VRML V2.0 utf8'
    >>> "DEF CLOCK TimeSensor { cycleInterval 2 loop TRUE }" in lines, "coordIndex [ 0 2 3 1 -1 ]" in text
    (True, True)
    >>> sum(line.startswith("ROUTE") for line in lines)
    4
    >>> next(line for line in lines if line.startswith("  key"))        # time fractions (t - t_0) / T
    '  key [ 0 0.25 0.5 0.75 1 ]'

    Times that do not advance are refused before anything is written:

    >>> vrml_text([1.0, 1.0], [])
    Traceback (most recent call last):
        ...
    ValueError: animation times must be a non-decreasing array of at least 2 samples spanning > 0 s
    """
    t = np.asarray(times, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.diff(t) >= 0) or t[-1] <= t[0]:
        raise ValueError("animation times must be a non-decreasing array of at least 2 samples spanning > 0 s")
    if max_frames < 2:
        raise ValueError(f"max_frames must be >= 2, got {max_frames}")
    for body in bodies:
        if body.positions.shape[0] != t.size:
            raise ValueError(f"body {body.name}: {body.positions.shape[0]} samples for {t.size} times")
    idx = np.unique(np.linspace(0, t.size - 1, min(max_frames, t.size)).round().astype(int))
    duration = t[-1] - t[0]
    # key fractions in [0, 1]: (t - t_0) / T
    keys = (t[idx] - t[0]) / duration
    lines = ["#VRML V2.0 utf8", f"# rovermob animation, {duration:.6g} s, {len(bodies)} bodies",
             "WorldInfo { title \"rovermob\" }", "NavigationInfo { type [ \"EXAMINE\" ] }",
             "Viewpoint { position 0 1.5 4 description \"side\" }",
             f"DEF CLOCK TimeSensor {{ cycleInterval {duration:.6g} loop TRUE }}",
             "Transform { rotation 1 0 0 -1.5708", "children ["]
    if terrain is not None:
        lines += _terrain_nodes(terrain)
    for body in bodies:
        lines += _body_nodes(body, keys, idx)
    lines += ["]", "}"]
    for body in bodies:
        lines += [f"ROUTE CLOCK.fraction_changed TO PI_{body.name}.set_fraction",
                  f"ROUTE CLOCK.fraction_changed TO OI_{body.name}.set_fraction",
                  f"ROUTE PI_{body.name}.value_changed TO {body.name}.set_translation",
                  f"ROUTE OI_{body.name}.value_changed TO {body.name}.set_rotation"]
    return "\n".join(lines) + "\n"


def write_vrml(path, times, bodies, terrain: TerrainMesh | None = None, max_frames: int = 400) -> None:
    """Write a VRML97 animation of ``bodies`` (list of :class:`BodyTrack`) over ``times`` to ``path``.

    At most ``max_frames`` evenly spaced samples are kept (the first and last always).

    Examples
    --------
    >>> import tempfile, os
    >>> t = np.linspace(0.0, 2.0, 5)
    >>> box = BodyTrack("Chassis", np.column_stack([0.1 * t, 0 * t, 0 * t + 0.45]), np.repeat(np.eye(3)[None], 5, 0),
    ...                 ("box", (1.0, 0.6, 0.3)))
    >>> path = os.path.join(tempfile.mkdtemp(), "a.wrl")
    >>> write_vrml(path, t, [box])
    >>> open(path).readline().strip()
    '#VRML V2.0 utf8'
    """
    text = vrml_text(times, bodies, terrain, max_frames)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)
