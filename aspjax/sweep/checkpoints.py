"""Checkpoints of a sweep, after each chunk: every batched state leaf of the wave running
and the trials.csv rows of the waves finished before it (the traces are in the run's
TraceStore, written chunk by chunk; a checkpoint of an older engine holds its wave's too).

One file per process (``checkpoint.npz`` for one process), written to a temporary name,
fsynced and renamed. With several processes each also keeps its checkpoint of the chunk
before (``*.prev.npz``): every chunk ends in a gather across processes, so a kill leaves
them at most one chunk apart, and :func:`resume_point` finds the latest chunk all hold.
"""

from __future__ import annotations

import json
import os
import pathlib
from typing import Callable

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.sweep.processes import process_min

CHECKPOINT = "checkpoint.npz"


def checkpoint_name() -> str:
    """``checkpoint.npz`` for one process; one file per process otherwise."""
    if jax.process_count() == 1:
        return CHECKPOINT
    return f"checkpoint-{jax.process_index()}-of-{jax.process_count()}.npz"


def previous_checkpoint(path: pathlib.Path) -> pathlib.Path:
    """Where a multi-process run keeps each process's checkpoint of the chunk before."""
    return path.with_name(path.stem + ".prev.npz")


def save_checkpoint(path: pathlib.Path, chunks_done: int, fingerprint: str, rows: list[int], states,
                    traces: dict[str, np.ndarray], finished: dict[str, np.ndarray] | None = None, wave_blocks: int = 1,
                    keep_previous: bool = False) -> None:
    """Write ``states`` (a pytree of this process's rows of the running wave), ``traces``
    (name -> array) and ``finished`` (trials.csv column -> rows of the finished waves)."""
    leaves = jax.tree_util.tree_leaves(states)
    finished = finished or {}
    arrays = {f"state_{i}": np.asarray(leaf) for i, leaf in enumerate(leaves)}
    arrays.update({f"trace_{name}": np.asarray(v) for name, v in traces.items()})
    arrays.update({f"row_{name}": np.asarray(v) for name, v in finished.items()})
    meta = {"chunks_done": chunks_done, "fingerprint": fingerprint, "n_leaves": len(leaves), "rows": rows, "traces": list(traces),
            "finished": list(finished), "wave_blocks": wave_blocks}
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        np.savez(f, meta=np.array(json.dumps(meta)), **arrays)
        f.flush()
        os.fsync(f.fileno())
    if keep_previous and path.exists():
        os.replace(path, previous_checkpoint(path))
    os.replace(tmp, path)


def load_checkpoint(path: pathlib.Path, rows: list[int], template):
    """``(meta, states like template, traces, finished rows)`` from :func:`save_checkpoint`'s
    file; a one-line ValueError if it holds other rows or another state layout."""
    with np.load(path, allow_pickle=False) as data:
        meta = json.loads(str(data["meta"]))
        leaves_t, treedef = jax.tree_util.tree_flatten(template)
        if meta["n_leaves"] != len(leaves_t) or "finished" not in meta:
            raise ValueError(f"{path}: checkpoint does not match this engine's state layout; pass --fresh")
        if meta["rows"] != rows:
            raise ValueError(f"{path} holds trial rows {meta['rows'][0]}..{meta['rows'][1] - 1}, but this process now owns rows "
                             f"{rows[0]}..{rows[1] - 1}; restart every process with the devices it had (--cpu-devices, --devices) or pass --fresh")
        leaves = [jnp.asarray(data[f"state_{i}"], dtype=t.dtype) for i, t in enumerate(leaves_t)]
        traces = {name: np.asarray(data[f"trace_{name}"]) for name in meta["traces"]}
        finished = {name: np.asarray(data[f"row_{name}"]) for name in meta["finished"]}
    return meta, jax.tree_util.tree_unflatten(treedef, leaves), traces, finished


def checkpoint_meta(path: pathlib.Path) -> dict | None:
    """A checkpoint's metadata (chunks done, fingerprint, ...); None if absent or unreadable."""
    try:
        with np.load(path, allow_pickle=False) as data:
            return json.loads(str(data["meta"]))
    except Exception:  # unreadable checkpoint: treat as absent
        return None


def resume_point(path: pathlib.Path | None, fingerprint: str, sharding: jax.sharding.NamedSharding,
                 note: Callable[[str], None] = lambda message: None,
                 traces_kept: Callable[[dict], bool] = lambda meta: True) -> tuple[int, pathlib.Path | None]:
    """``(chunks done, checkpoint to load)`` to resume from: the latest chunk that every
    process holds a checkpoint of with this config's ``fingerprint`` and, by
    ``traces_kept(meta)``, the trace records up to it; ``(0, None)`` for none. A checkpoint
    that cannot be read is moved aside (``*.unreadable``) and ``note`` told."""
    usable = {}  # chunks done -> this process's checkpoint of this config
    for candidate in ([] if path is None else [path, previous_checkpoint(path)]):
        meta = checkpoint_meta(candidate)
        if meta is None and candidate.exists():
            aside = candidate.with_name(candidate.name + ".unreadable")
            os.replace(candidate, aside)
            note(f"{candidate} cannot be read (moved aside to {aside.name}); starting over")
        if meta is not None and meta["fingerprint"] == fingerprint:
            if not traces_kept(meta):
                note(f"{candidate.parent / 'traces'} holds another run's trace records; starting over")
                continue
            usable.setdefault(meta["chunks_done"], candidate)
    agreed = process_min(max(usable, default=0), sharding)
    if agreed == 0:
        return 0, None
    if agreed not in usable:
        raise ValueError(f"{path}: the processes' checkpoints have no chunk in common (this one holds {sorted(usable)}, "
                         f"another only {agreed}); pass --fresh")
    return agreed, usable[agreed]
