"""A pytree's structure as plain data (JSON), for what the compile cache stores: no pickle,
so a file planted in a shared cache folder can at worst be read as "not stored", never run.

A structure is encoded node by node: its type by module and qualified name, resolved on
reading only from the modules whose pytrees the package stores (:data:`ALLOWED_MODULES`)
and only if it is a class, and its static data as tagged JSON (None, bools, numbers,
strings, tuples, lists, NumPy scalars and arrays, MJX's hashable array wrapper, classes of
the same modules). Anything else cannot be encoded: :func:`encode` raises ``TypeError``
and the caller stores nothing.
"""

from __future__ import annotations

import base64
import importlib
import json

import numpy as np

#: Module prefixes whose classes a stored structure may name.
ALLOWED_MODULES = ("builtins", "collections", "aspjax.", "mujoco.mjx.", "jax.", "jaxlib.")


def _class_name(cls: type) -> str:
    return f"{cls.__module__}:{cls.__qualname__}"


def _resolve(name: str) -> type:
    """The class ``module:qualname``, from an allowed module only; ``ValueError`` otherwise."""
    module, _, qualname = name.partition(":")
    if name == "builtins:NoneType":
        return type(None)
    if not (module in ("builtins", "collections") or module.startswith(ALLOWED_MODULES[2:])):
        raise ValueError(f"a stored tree names a class of module {module!r}, which the cache never stores")
    value = importlib.import_module(module)
    for part in qualname.split("."):
        value = getattr(value, part)
    if not isinstance(value, type):
        raise ValueError(f"a stored tree names {name!r}, which is not a class")
    return value


def _array(x: np.ndarray) -> dict:
    x = np.asarray(x)  # its shape before ascontiguousarray, which makes a 0-d array 1-d
    return {"dtype": x.dtype.str, "shape": list(x.shape), "bytes": base64.b64encode(np.ascontiguousarray(x).tobytes()).decode()}


def _unarray(d: dict) -> np.ndarray:
    dtype = np.dtype(d["dtype"])
    if dtype.hasobject:
        raise ValueError("a stored tree holds an object array")
    return np.frombuffer(base64.b64decode(d["bytes"]), dtype).reshape(d["shape"]).copy()


def _data(value):
    """Static node data as tagged JSON."""
    if value is None or isinstance(value, (bool, str)):
        return {"v": value}
    if isinstance(value, (int, float)) and type(value) in (int, float):
        return {"v": value}
    if isinstance(value, np.generic):
        return {"scalar": _array(np.asarray(value))}
    if isinstance(value, np.ndarray):
        return {"array": _array(value)}
    if isinstance(value, tuple):
        return {"tuple": [_data(v) for v in value]}
    if isinstance(value, list):
        return {"list": [_data(v) for v in value]}
    if isinstance(value, type):
        return {"class": _class_name(value)}
    wrapped = getattr(value, "array", None)
    if type(value).__name__ == "_NumPyArrayHashWrapper" and isinstance(wrapped, np.ndarray):
        return {"wrapped": _class_name(type(value)), "array": _array(wrapped)}
    raise TypeError(f"no plain-data form for {type(value).__qualname__} in a pytree's static data")


def _undata(d: dict):
    if "wrapped" in d:
        return _resolve(d["wrapped"])(_unarray(d["array"]))
    (tag, value), = d.items()
    if tag == "v":
        return value
    if tag == "scalar":
        return _unarray(value)[()]
    if tag == "array":
        return _unarray(value)
    if tag in ("tuple", "list"):
        items = [_undata(v) for v in value]
        return tuple(items) if tag == "tuple" else items
    if tag == "class":
        return _resolve(value)
    raise ValueError(f"a stored tree holds an unknown tag {tag!r}")


def _node(tree) -> dict:
    if tree.num_nodes == 1 and tree.num_leaves == 1 and tree.node_data() is None:
        return {"leaf": True}
    node_type, data = tree.node_data()
    return {"type": _class_name(node_type), "data": _data(data), "children": [_node(c) for c in tree.children()]}


def encode(tree) -> bytes:
    """``tree`` (a ``PyTreeDef``) as JSON bytes; ``TypeError`` if some node's data has no
    plain form, ``ValueError`` if the encoding does not read back as the same structure."""
    text = json.dumps(_node(tree), separators=(",", ":")).encode()
    again = decode(text)
    # the same structure, and every node's data of the same types, shapes and values
    if again != tree or json.dumps(_node(again), separators=(",", ":")).encode() != text:
        raise ValueError("a pytree's structure does not read back as itself from its plain form")
    return text


def decode(text: bytes):
    """The ``PyTreeDef`` of :func:`encode`'s bytes; ``ValueError`` (or ``TypeError``,
    ``KeyError``) for anything else: read as not stored."""
    import jax
    from jax._src import tree_util

    leaf = jax.tree_util.tree_structure(0)

    def build(node):
        if node.get("leaf"):
            return leaf
        children = [build(c) for c in node["children"]]
        return jax.tree_util.PyTreeDef.from_node_data_and_children(tree_util.default_registry, (_resolve(node["type"]), _undata(node["data"])),
                                                                     children)

    return build(json.loads(text))
