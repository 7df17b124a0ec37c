"""Saving and loading trained networks: ``.npz`` arrays plus JSON metadata and a content hash."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import pathlib
import zipfile

import jax.numpy as jnp
import numpy as np

from aspjax.train.network import N_INPUTS, Params

FORMAT = "aspjax-params/1"
_ARRAYS = ("w1", "b1", "w2", "b2")


class ParamsFileError(ValueError):
    """A parameter file that is missing, unreadable or inconsistent; the message is one line."""


def content_hash(params: Params, train_config: dict) -> str:
    """SHA-256 over the training config and every array's name, dtype, shape and bytes."""
    h = hashlib.sha256(json.dumps(train_config, sort_keys=True).encode())
    for name in _ARRAYS:
        a = np.ascontiguousarray(np.asarray(getattr(params, name)))
        h.update(f"{name}:{a.dtype.str}:{a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def save_params(path: str | os.PathLike, params: Params, train_config, force: bool = False) -> str:
    """Write ``params`` with its training config; refuses to overwrite unless ``force``.

    Returns the content hash. The file is written to a temporary name and renamed, so an
    interrupted save never leaves a half-written file under ``path``.
    """
    path = pathlib.Path(path)
    if path.exists() and not force:
        raise ParamsFileError(f"{path}: exists; pass --force (force=True) to overwrite it")
    config = dataclasses.asdict(train_config) if dataclasses.is_dataclass(train_config) else dict(train_config)
    digest = content_hash(params, config)
    meta = {"format": FORMAT, "n_inputs": int(params.w1.shape[1]), "hidden": int(params.w1.shape[0]), "train_config": config, "sha256": digest}
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        np.savez(f, meta=np.array(json.dumps(meta)), **{n: np.asarray(getattr(params, n)) for n in _ARRAYS})
    os.replace(tmp, path)
    return digest


def load_params(path: str | os.PathLike) -> tuple[Params, dict]:
    """Read a file written by :func:`save_params`; returns ``(params, metadata)``.

    Raises :class:`ParamsFileError` (one line, naming the file) when the file is missing,
    truncated, not an aspjax parameter file, has wrong shapes or input count, or its
    content hash does not match.
    """
    path = pathlib.Path(path)
    if not path.is_file():
        raise ParamsFileError(f"{path}: no such parameter file")
    try:
        with np.load(path, allow_pickle=False) as data:
            files = set(data.files)
            missing = [n for n in ("meta", *_ARRAYS) if n not in files]
            if missing:
                raise ParamsFileError(f"{path}: not an aspjax parameter file (missing {', '.join(missing)})")
            arrays = {n: np.array(data[n]) for n in _ARRAYS}
            meta = json.loads(str(data["meta"]))
    except ParamsFileError:
        raise
    except (zipfile.BadZipFile, EOFError, OSError, ValueError, KeyError) as err:
        raise ParamsFileError(f"{path}: truncated or not an aspjax parameter file ({type(err).__name__})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise ParamsFileError(f"{path}: unknown format {meta.get('format') if isinstance(meta, dict) else meta!r}, expected {FORMAT}")
    w1, b1, w2, b2 = (arrays[n] for n in _ARRAYS)
    if w1.ndim != 2:
        raise ParamsFileError(f"{path}: w1 must be 2-D (hidden, inputs), got shape {w1.shape}")
    hidden, n_in = w1.shape
    if n_in != N_INPUTS:
        raise ParamsFileError(f"{path}: network has {n_in} inputs, expected {N_INPUTS} (5 bumpers + 16 distance sensors)")
    expected = {"b1": (hidden,), "w2": (2, hidden), "b2": (2,)}
    for name, shape in expected.items():
        if arrays[name].shape != shape:
            raise ParamsFileError(f"{path}: {name} has shape {arrays[name].shape}, expected {shape} for {hidden} hidden units")
    params = Params(*(jnp.asarray(arrays[n]) for n in _ARRAYS))
    digest = content_hash(Params(*(arrays[n] for n in _ARRAYS)), meta.get("train_config", {}))
    if digest != meta.get("sha256"):
        raise ParamsFileError(f"{path}: content hash mismatch (file says {str(meta.get('sha256'))[:12]}..., contents give {digest[:12]}...)")
    return params, meta
