"""Stored traces (aspjax.compile_cache.compile_traced): a warm run neither traces nor
compiles what it ran before, gives the bits of a freshly traced run, and a stored trace is
never used for another program."""

import json
import os
import pathlib

import jax
import numpy as np
import pytest

from aspjax import compile_cache
from aspjax.sweep import load_config, run


def _bits(res):
    return {**{k: np.asarray(v) for k, v in res.metrics.items()}, **{f"trace:{k}": np.asarray(res.traces[k]) for k in res.traces.keys()},
            "failed_step": res.failed_step}


def _assert_same(a, b):
    assert a.keys() == b.keys()
    for k in a:
        assert a[k].dtype == b[k].dtype and a[k].tobytes() == b[k].tobytes(), k


@pytest.fixture
def no_cache(monkeypatch):
    """Every program traced and compiled afresh by jax.jit, as without a cache."""
    monkeypatch.setitem(compile_cache._ENABLED, "folder", None)


@pytest.mark.xdist_group("smoke")  # tests/shapes.py
def test_stored_trace_gives_the_bits_of_a_fresh_trace(smoke, monkeypatch):
    config = load_config(smoke)  # the session's cache: the other tests' runs of smoke.yaml share its traces
    run(config)  # traces and stores, or reads what an earlier test stored
    assert {p.name.split("-")[0] for p in compile_cache.traced_folder().iterdir()} >= {"chunk", "init"}
    warm = run(config)
    monkeypatch.setitem(compile_cache._ENABLED, "folder", None)
    fresh = run(config)
    assert fresh.timing.trace_s > 1.0
    # deserialised, not traced: a fraction of a fresh trace (~3 s; an absolute 0.5 s bound
    # failed at 0.52 s on a loaded 2-core AMD EPYC)
    assert warm.timing.trace_s < 0.4 * fresh.timing.trace_s
    _assert_same(_bits(warm), _bits(fresh))


def test_an_unreadable_stored_trace_is_traced_again(monkeypatch, tmp_path):
    monkeypatch.setitem(compile_cache._ENABLED, "folder", tmp_path)
    fn = jax.jit(lambda x, n: jax.numpy.sin(x) * n, static_argnames="n")
    x = jax.numpy.linspace(0.0, 1.0, 7)
    args = dict(name="toy", description="toy")
    call, _, _ = compile_cache.compile_traced(fn, (x,), {"n": 3}, **args)
    reference = np.asarray(call(x))
    (path,) = (tmp_path / "traced").iterdir()
    size = path.stat().st_size
    path.write_bytes(path.read_bytes()[:100])  # truncated, as by a killed writer
    call, trace_s, _ = compile_cache.compile_traced(fn, (x,), {"n": 3}, **args)
    assert np.asarray(call(x)).tobytes() == reference.tobytes() == np.asarray(fn(x, n=3)).tobytes()
    assert path.stat().st_size == size  # replaced by a whole one
    call, _, _ = compile_cache.compile_traced(fn, (x,), {"n": 4}, **args)  # another static argument: another trace
    assert np.asarray(call(x)).tobytes() == np.asarray(fn(x, n=4)).tobytes() and len(list((tmp_path / "traced").iterdir())) == 2


def test_the_key_changes_with_everything_a_trace_depends_on(monkeypatch):
    x = jax.numpy.zeros((4, 3), jax.numpy.float32)
    base = dict(name="chunk", description={"structures": ["a"]}, args=(x,), static={"records": 2}, compiler_options={"o": 1})
    key = lambda **changes: compile_cache.trace_key(**{**base, **changes})
    reference = key()
    assert key() == reference  # deterministic
    changed = [key(name="init"), key(description={"structures": ["b"]}), key(args=(x[:2],)), key(args=(x.astype(jax.numpy.int32),)),
               key(args=((x,),)), key(static={"records": 3}), key(compiler_options={"o": 2})]
    monkeypatch.setitem(compile_cache._SOURCE, "digest", "another source")
    changed.append(key())
    monkeypatch.undo()
    with jax.numpy_dtype_promotion("strict"):
        changed.append(key())
    assert len(set(changed)) == len(changed) and reference not in changed


def test_the_key_reads_arrays_by_value_not_address():
    class Wrapped:  # as MJX keeps its static NumPy arrays in a pytree's data
        def __init__(self, array):
            self.array = array

    a, b = compile_cache._stable(Wrapped(np.arange(3))), compile_cache._stable(Wrapped(np.arange(3)))
    assert a == b and "0x" not in a
    assert compile_cache._stable(Wrapped(np.arange(4))) != a
    with pytest.raises(TypeError, match="no stable key"):
        compile_cache._stable(object())


def test_stored_result_is_read_back_bit_for_bit_and_keyed_by_xla_flags(monkeypatch, tmp_path):
    monkeypatch.setitem(compile_cache._ENABLED, "folder", tmp_path)
    calls = []
    compute = lambda: calls.append(1) or {"w": jax.numpy.asarray(np.random.default_rng(0).normal(size=(3, 2)), jax.numpy.float32)}
    first = compile_cache.stored_result("thing", {"seed": 0}, compute)
    second = compile_cache.stored_result("thing", {"seed": 0}, compute)
    assert len(calls) == 1 and np.asarray(second["w"]).tobytes() == np.asarray(first["w"]).tobytes()
    compile_cache.stored_result("thing", {"seed": 1}, compute)
    monkeypatch.setenv("XLA_FLAGS", os.environ.get("XLA_FLAGS", "") + " --xla_cpu_max_isa=SSE4_2")  # other flags than this process's
    compile_cache.stored_result("thing", {"seed": 0}, compute)
    assert len(calls) == 3


def test_stored_numbers_are_read_back_exactly_and_a_damaged_file_is_measured_again(monkeypatch, tmp_path):
    """The reports' measured coverages: read back as the same floats, keyed by the
    description; a damaged file is measured again, never trusted; no cache, no file."""
    calls = []
    compute = lambda: calls.append(1) or [0.9925, 1 / 3, 400]
    assert compile_cache.stored_numbers("coverage", {"design": [1, 3, 30]}, compute) == [0.9925, 1 / 3, 400] and not list(tmp_path.iterdir())
    monkeypatch.setitem(compile_cache._ENABLED, "folder", tmp_path)
    first = compile_cache.stored_numbers("coverage", {"design": [1, 3, 30]}, compute)
    assert compile_cache.stored_numbers("coverage", {"design": [1, 3, 30]}, compute) == first == [0.9925, 1 / 3, 400] and len(calls) == 2
    compile_cache.stored_numbers("coverage", {"design": [1, 6, 30]}, compute)
    assert len(calls) == 3
    for path in (tmp_path / "numbers").iterdir():
        path.write_text('["not a number"]')
    assert compile_cache.stored_numbers("coverage", {"design": [1, 3, 30]}, compute) == first and len(calls) == 4


class _Payload:
    """A pickle that, if ever loaded, creates the file ``marker``: what a writer of a shared
    cache folder could plant."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (pathlib.Path.touch, (pathlib.Path(self.marker),))


def test_a_planted_pickle_in_the_cache_is_never_executed(monkeypatch, tmp_path):
    """Stored results and traces keep their tree structure as plain data
    (aspjax.tree_codec): a malicious pickle written over either, in the old layout or
    inside the new one, is read as not stored, recomputed and replaced, and never run."""
    import pickle

    cache = tmp_path / "cache"
    monkeypatch.setitem(compile_cache._ENABLED, "folder", cache)
    marker = tmp_path / "executed"
    payload = pickle.dumps(_Payload(marker))
    calls = []
    compute = lambda: calls.append(1) or {"w": jax.numpy.arange(6.0).reshape(3, 2), "b": (jax.numpy.ones(2), None)}
    first = compile_cache.stored_result("thing", {"seed": 0}, compute)
    (stored,) = (cache / "results").iterdir()
    for planted in ({"tree": np.frombuffer(payload, np.uint8)}, {"tree_json": np.frombuffer(payload, np.uint8)}):
        with open(stored, "wb") as f:
            np.savez(f, **planted, leaf0=np.zeros(2), leaf1=np.zeros(6))
        again = compile_cache.stored_result("thing", {"seed": 0}, compute)
        assert not marker.exists()
        assert jax.tree_util.tree_structure(again) == jax.tree_util.tree_structure(first)
        assert np.asarray(again["w"]).tobytes() == np.asarray(first["w"]).tobytes()
    assert len(calls) == 3  # recomputed after each planting

    fn = jax.jit(lambda x: {"s": jax.numpy.sin(x), "c": (jax.numpy.cos(x),)})
    x = jax.numpy.linspace(0.0, 1.0, 5)
    call, _, _ = compile_cache.compile_traced(fn, (x,), name="toy", description="toy")
    reference = np.asarray(call(x)["s"])
    (path,) = (cache / "traced").iterdir()
    whole = path.read_bytes()
    start = len(compile_cache.TRACE_MAGIC) + 8
    size = int.from_bytes(whole[start - 8:start], "little")
    assert whole.startswith(compile_cache.TRACE_MAGIC) and json.loads(whole[start:start + size])["type"] == "builtins:dict"  # plain data
    exported = whole[start + size:]
    for planted in (len(payload).to_bytes(8, "little") + payload + exported,  # the old layout: size, pickle, export
                    compile_cache.TRACE_MAGIC + len(payload).to_bytes(8, "little") + payload + exported):  # a pickle where the plain data goes
        path.write_bytes(planted)
        call, trace_s, _ = compile_cache.compile_traced(fn, (x,), name="toy", description="toy")
        assert not marker.exists()
        assert np.asarray(call(x)["s"]).tobytes() == reference.tobytes()
        assert path.read_bytes()[:start + size] == whole[:start + size]  # traced again, replaced in the plain-data layout


def test_a_stored_tree_names_only_the_packages_classes():
    from aspjax import tree_codec

    tree = jax.tree_util.tree_structure({"a": (1, [2, None])})
    text = tree_codec.encode(tree)
    assert tree_codec.decode(text) == tree
    foreign = text.replace(b"builtins:dict", b"os:system")
    with pytest.raises(ValueError, match="module 'os'"):
        tree_codec.decode(foreign)
    with pytest.raises(TypeError, match="no plain-data form"):
        tree_codec.encode(jax.tree_util.tree_structure(jax.tree_util.Partial(print)))
