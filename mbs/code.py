"""The hand-off between the symbolic and the numeric stage, free of sympy (fast cached loads).

:class:`GeneratedCode` holds the Python source of the generated functions and the index lists that place their
outputs; it round-trips through JSON (:mod:`mbs.cache`). :func:`compile_source` turns a source into a function
whose namespace holds the ``math`` functions.

Symbol table
------------
=======  ============  ==========================================  ========
symbol   Python name   meaning                                     SI unit
=======  ============  ==========================================  ========
n        ``u_names``   generalized speeds (DOF)                    1
B        ``joint_map`` d q_joint / d u, shape (n_joints, n)        1
=======  ============  ==========================================  ========
"""
from __future__ import annotations

import ast
import json
import math
from dataclasses import asdict, dataclass
from functools import lru_cache

import numpy as np

__all__ = ["GeneratedSource", "Block", "FunctionLayout", "GeneratedCode", "compile_source", "unread_entries",
           "CODE_VERSION", "NUMPY_NAMESPACE"]

#: bump when the generated layout changes, so stale cache entries are not loaded
CODE_VERSION = "mbs-codegen-2"


@dataclass(frozen=True)
class GeneratedSource:
    """Source of one generated function, with its argument groups and output count.

    ``arg_groups`` names the entries of each positional argument, in order; ``n_outputs`` is the length of
    the returned tuple; the operation counts are None unless the code was generated with ``count_ops=True``.

    Examples
    --------
    >>> src = GeneratedSource("f", "def f(q, u): return (q[0] * u[0], cos(q[0]))",
    ...                       (("q", ("q_a",)), ("u", ("u_a",))), 2, None, None)
    >>> [group for group, _ in src.arg_groups], compile_source(src)([0.0], [2.0])
    (['q', 'u'], (0.0, 1.0))
    >>> from mbs.examples import pendulum_system
    >>> eom = pendulum_system().code.functions["eom"].source
    >>> eom.arg_groups
    (('q', ('q_hinge',)), ('qp', ()), ('u_ext', ('u_hinge',)))
    >>> len(compile_source(eom)([0.3], [], [1.0])) == eom.n_outputs
    True
    """

    name: str
    source: str
    arg_groups: tuple[tuple[str, tuple[str, ...]], ...]
    n_outputs: int
    n_ops_before_cse: int | None
    n_ops_after_cse: int | None


@dataclass(frozen=True)
class Block:
    """One named array inside a generated function's flat output: offset into the buffer and shape.

    Examples
    --------
    >>> from mbs.examples import pendulum_system
    >>> layout = pendulum_system().code.functions["eom"]
    >>> [(b.name, b.offset, b.shape) for b in layout.blocks]  # J_v, J_omega (3 x 1 each); a^0, alpha^0 (3 x 1)
    [('J', 0, (2, 3, 1)), ('bias', 6, (2, 3, 1))]
    >>> import math
    >>> sum(math.prod(b.shape) for b in layout.blocks) == layout.size  # the blocks tile the buffer
    True
    """

    name: str
    offset: int
    shape: tuple[int, ...]


@dataclass(frozen=True)
class FunctionLayout:
    """Where the outputs of a generated function go: a buffer with constant and variable entries.

    The function returns the ``var_index`` entries; the ``const_index`` entries hold ``const_value`` (they do
    not depend on q). :class:`mbs.system.System` fills the buffer this way.

    Examples
    --------
    >>> import numpy as np
    >>> from mbs.examples import pendulum_system
    >>> layout = pendulum_system().code.functions["eom"]
    >>> buf = np.zeros(layout.size)
    >>> buf[list(layout.const_index)] = layout.const_value
    >>> q = 0.3
    >>> buf[list(layout.var_index)] = compile_source(layout.source)([q], [], [0.0])
    >>> J_v = buf[:3]  # J block, first row group: velocity Jacobian of the bob (hinge -> bob = 1 m along -z)
    >>> np.allclose(J_v, [-np.cos(q), 0.0, np.sin(q)]), sorted(layout.var_index + layout.const_index) == list(
    ...     range(layout.size))
    (True, True)
    """

    source: GeneratedSource
    size: int
    var_index: tuple[int, ...]
    const_index: tuple[int, ...]
    const_value: tuple[float, ...]
    blocks: tuple[Block, ...]


@dataclass(frozen=True)
class GeneratedCode:
    """Hand-off from the symbolic to the numeric stage (strings and indices only; JSON round-trip).

    Examples
    --------
    >>> from mbs.examples import pendulum_system
    >>> code = pendulum_system().code
    >>> code.q_names, code.u_names, code.body_names, code.floating
    (('q_hinge',), ('u_hinge',), ('bob',), False)
    >>> sorted(code.functions)
    ['bodies', 'eom', 'points']
    >>> GeneratedCode.from_json(code.to_json()) == code
    True
    """

    model_hash: str
    version: str
    floating: bool
    q_names: tuple[str, ...]  # independent joint coordinates
    qp_names: tuple[str, ...]  # prescribed joints
    u_names: tuple[str, ...]
    body_names: tuple[str, ...]
    dynamic_bodies: tuple[int, ...]  # indices (into body_names) of the bodies with mass, rows of eom
    point_names: tuple[str, ...]
    point_body: tuple[int, ...]
    joint_names: tuple[str, ...]  # every non-prescribed 1-coordinate joint (incl. dependent ones)
    joint_map: tuple[tuple[float, ...], ...]  # d q_joint / d u
    joint_offset: tuple[float, ...]  # q_joint at q = 0 (constraint right-hand sides)
    functions: dict
    derive_seconds: float
    generate_seconds: float
    cse: bool

    def to_json(self) -> str:
        """Serialise (for the disk cache); strict JSON (mbs does not import rovers' strict writer: allow_nan=False)."""
        return json.dumps(asdict(self), allow_nan=False)

    @classmethod
    def from_json(cls, text: str) -> "GeneratedCode":
        """Inverse of :meth:`to_json`."""
        d = json.loads(text)
        funcs = {}
        for k, f in d["functions"].items():
            src = f["source"]
            src = GeneratedSource(src["name"], src["source"], tuple((g, tuple(s)) for g, s in src["arg_groups"]),
                                  src["n_outputs"], src["n_ops_before_cse"], src["n_ops_after_cse"])
            funcs[k] = FunctionLayout(src, f["size"], tuple(f["var_index"]), tuple(f["const_index"]),
                                      tuple(f["const_value"]), tuple(Block(b["name"], b["offset"], tuple(b["shape"]))
                                                                     for b in f["blocks"]))
        tuples = {k: tuple(v) for k, v in d.items() if isinstance(v, list)}
        tuples["joint_map"] = tuple(tuple(r) for r in d["joint_map"])
        return cls(**{**d, **tuples, "functions": funcs})



_NAMESPACE = {k: getattr(math, k) for k in dir(math) if not k.startswith("_")}
_NAMESPACE.update({"abs": abs, "min": min, "max": max})


#: the ``math`` names of the generated code as numpy's elementwise functions (the same source over arrays)
NUMPY_NAMESPACE = {**_NAMESPACE, "sin": np.sin, "cos": np.cos, "tan": np.tan, "sqrt": np.sqrt, "exp": np.exp,
                   "log": np.log, "asin": np.arcsin, "acos": np.arccos, "atan": np.arctan, "atan2": np.arctan2,
                   "sinh": np.sinh, "cosh": np.cosh, "tanh": np.tanh, "fabs": np.abs, "abs": np.abs,
                   "min": None, "max": None}


def compile_source(generated: GeneratedSource, namespace=None):
    """Compile a :class:`GeneratedSource` into a function (``math`` functions in its namespace, or ``namespace``:
    :data:`NUMPY_NAMESPACE` evaluates it elementwise on arrays, :mod:`mbs.batch`).

    Examples
    --------
    >>> src = GeneratedSource("f", "def f(q): return (sin(q[0]),)", (("q", ("a",)),), 1, None, None)
    >>> compile_source(src)([0.0])
    (0.0,)
    """
    namespace = dict(_NAMESPACE if namespace is None else namespace)
    exec(compile(generated.source, f"<mbs-generated {generated.name}>", "exec"), namespace)
    return namespace[generated.name]


@lru_cache(maxsize=64)  # a System made again with another gravity (System.with_gravity) reads the same sources
def unread_entries(generated: GeneratedSource, group: str) -> tuple[str, ...]:
    r"""The entries of the argument ``group`` that the body of a generated function never reads, in order.

    The generated functions unpack each argument into its named entries (``q_a, q_b, = q``) and compute with the
    names; an entry that no expression loads does not enter the function's outputs (the symbolic simplification
    removed it: a wheel's spin angle from the equations of an axisymmetric wheel). Read from the source's syntax
    tree, not by evaluating it. Conservative: an argument used in any other way than that one unpacking (an index,
    a call) counts as read in full, and so does a function that does not parse.

    Examples
    --------
    >>> src = GeneratedSource("f", "def f(q, u):\n    a, b, = q\n    c, = u\n    return (a * c,)",
    ...                       (("q", ("a", "b")), ("u", ("c",))), 1, None, None)
    >>> unread_entries(src, "q"), unread_entries(src, "u")
    (('b',), ())
    >>> unread_entries(GeneratedSource("g", "def g(q): return (q[1],)", (("q", ("a", "b")),), 1, None, None), "q")
    ()
    """
    names = dict(generated.arg_groups)[group]
    try:
        tree = ast.parse(generated.source)
    except SyntaxError:
        return ()
    unpack = tuple(ast.Name(id=n, ctx=ast.Store()) for n in names)
    allowed = set()  # the one unpacking `entries, = group` of the argument
    for node in ast.walk(tree):
        if (isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.value, ast.Name)
                and node.value.id == group and isinstance(node.targets[0], ast.Tuple)
                and [getattr(e, "id", None) for e in node.targets[0].elts] == [u.id for u in unpack]):
            allowed.add(id(node.value))
    loaded = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load):
            if node.id == group and id(node) not in allowed:
                return ()  # the argument itself is read some other way: every entry counts as read
            loaded.add(node.id)
    if not allowed:
        return ()
    return tuple(n for n in names if n not in loaded)
