"""Each thing decoded and built once: a study's world sections are decoded once per variant
(when the config is read), not again by the plan or the builder, and each arena geometry
is built once per process; the process configuration is applied once, inherited or not."""

import os

from aspjax.sim import arenas
from aspjax.sim.env import EnvConfig


def test_a_world_is_decoded_once_per_variant_and_each_geometry_built_once(smoke, monkeypatch):
    from aspjax.sweep import load_config
    from aspjax.sweep.plan import planned_programs

    made, original = [], EnvConfig.__post_init__
    monkeypatch.setattr(EnvConfig, "__post_init__", lambda self: (made.append(self), original(self))[1])
    config = load_config(smoke, {"seeds": 1, "duration": 0.32, "start_poses": [], "random_starts": 2, "variants": {"grid": {"world.corridor_width": [0.8, 0.9]}}})
    assert len(made) == 3  # the study's own world section, then each variant's
    arenas._built_arena.cache_clear()
    plan = planned_programs(config)
    assert len(made) == 3, "the plan or the builder decoded a world again"
    assert [c.world.corridor_width for c in plan.configs] == [0.8, 0.9]
    assert arenas._built_arena.cache_info().misses == 2  # one geometry per variant, however often asked for


def test_a_plain_sweep_decodes_its_world_once(smoke, monkeypatch):
    from aspjax.sweep import load_config
    from aspjax.sweep.plan import planned_programs

    made, original = [], EnvConfig.__post_init__
    monkeypatch.setattr(EnvConfig, "__post_init__", lambda self: (made.append(self), original(self))[1])
    planned_programs(load_config(smoke, {"seeds": 1, "duration": 0.32}))
    assert len(made) == 1


def test_the_isa_cap_is_appended_once_whoever_set_it_first(monkeypatch):
    """A process started by a configured one inherits its XLA_FLAGS: configuring again must
    not append the cap a second time, since JAX's compilation cache keys hash XLA_FLAGS as
    written (every CLI the tests started compiled its programs again)."""
    from aspjax import processor

    monkeypatch.setattr(processor, "_backend_started", lambda: False)
    cap = "--xla_cpu_max_isa=" + processor.PORTABLE_ISA
    monkeypatch.setenv("XLA_FLAGS", f"--xla_dump_to=/x {cap}")  # as a configured parent leaves it
    assert processor.configure_process(native=False) and processor.configure_process(native=False)
    assert os.environ["XLA_FLAGS"] == f"--xla_dump_to=/x {cap}"
    assert processor.configure_process(native=True) and os.environ["XLA_FLAGS"] == "--xla_dump_to=/x"  # native: the cap removed
    monkeypatch.setenv("XLA_FLAGS", "--xla_cpu_max_isa=AVX512")  # a user's own: kept, the cap after it wins
    processor.configure_process(native=False)
    assert os.environ["XLA_FLAGS"] == f"--xla_cpu_max_isa=AVX512 {cap}"


def test_a_tune_decodes_its_experiment_once(root, monkeypatch):
    """The tune's experiment is decoded when the config is read; its training and held-out
    sweeps are typed changes of it (aspjax.decoding.with_changes), never a re-decode."""
    from aspjax.sweep import config as sweep_config
    from aspjax.tune.config import load_tune_config

    decoded, original = [], sweep_config.decode
    monkeypatch.setattr(sweep_config, "decode", lambda cls, raw, *args, **kwargs: (decoded.append(cls.__name__), original(cls, raw, *args, **kwargs))[1])
    tune = load_tune_config(root / "configs" / "tune_sensitivity.yaml")
    assert decoded == ["SweepConfig"]
    for geometry in tune.training.geometries + tune.heldout.geometries:
        changed = tune.sweep(**geometry.world(), seeds=1, rates=(0.1,))
        assert (changed.world.arena, changed.seeds, changed.rates, changed.train) == (geometry.arena, 1, (0.1,), tune.experiment.train)
    tune.fingerprint()
    assert decoded == ["SweepConfig"]
