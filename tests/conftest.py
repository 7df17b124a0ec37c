"""Shared fixtures and helpers: the repository's paths, small configs, the trained reflex."""

import csv
import logging
import os
import pathlib
import tempfile

import pytest
import yaml

from aspjax import compile_cache, numerics
from shapes import ROOT, SMOKE  # the paths, defined once

numerics.configure_process()  # portable math, as the CLIs run it, before any test starts JAX

# One persistent compilation cache for the whole test session, the CLIs started as
# subprocesses included (they read the variable): the many runs of the same small configs
# compile once. CI points it at a fresh folder shared by its two pytest runs.
os.environ.setdefault("JAX_COMPILATION_CACHE_DIR", tempfile.mkdtemp(prefix="aspjax-test-jax-cache-"))
compile_cache.enable(os.environ["JAX_COMPILATION_CACHE_DIR"])


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def smoke():
    """configs/smoke.yaml: the paper's shape (3 poses x 5 rates) with 2 seeds of 4.8 s."""
    return SMOKE


@pytest.fixture
def write_config(tmp_path):
    """``write_config(name="cfg", **changes)``: smoke.yaml with top-level keys changed, as a file."""
    def write(name="cfg", base=SMOKE, **changes):
        raw = yaml.safe_load(pathlib.Path(base).read_text())
        raw.update(changes)
        path = tmp_path / f"{name}.yaml"
        path.write_text(yaml.safe_dump(raw))
        return path

    return write


@pytest.fixture
def read_csv():
    def read(path):
        with open(path) as f:
            return list(csv.DictReader(f))

    return read


@pytest.fixture(scope="session")
def trained_net():
    """The touch reflex as every sweep trains it by default (TrainConfig())."""
    from aspjax.train import TrainConfig, train_touch_network

    return train_touch_network(TrainConfig())


@pytest.fixture(scope="session")
def corridor():
    from aspjax.sim import make_env

    return make_env("corridor")


# ASPJAX_TEST_COMPILE_LOG=FOLDER: each worker appends, per test, the seconds JAX spent
# tracing and compiling in-process (jax.monitoring), to find where the suite's time goes.
if os.environ.get("ASPJAX_TEST_COMPILE_LOG"):
    import jax.monitoring

    _CURRENT = {"test": "(collection)"}
    _LOG = pathlib.Path(os.environ["ASPJAX_TEST_COMPILE_LOG"]) / f"{os.environ.get('PYTEST_XDIST_WORKER', 'main')}.tsv"
    _LOG.parent.mkdir(parents=True, exist_ok=True)

    def _listen(event, duration, **kwargs):
        if "compile" in event or "trace" in event:
            with open(_LOG, "a") as f:
                f.write(f"{_CURRENT['test']}\t{event}\t{duration:.3f}\n")

    jax.monitoring.register_event_duration_secs_listener(_listen)

    class _CacheLog(logging.Handler):
        """Each persistent-cache hit and miss, with the program's key (which tests share a program)."""

        def emit(self, record):
            if record.getMessage().lower().startswith("persistent compilation cache"):
                module, key = record.args[:2]
                with open(_LOG, "a") as f:
                    f.write(f"{_CURRENT['test']}\tcache_{'hit' if 'hit' in record.msg else 'miss'}:{module}:{key}\t0\n")

    _compiler_log = logging.getLogger("jax._src.compiler")
    _compiler_log.addHandler(_CacheLog(logging.DEBUG))
    _compiler_log.setLevel(logging.DEBUG)

    @pytest.fixture(autouse=True)
    def _name_the_test(request):
        _CURRENT["test"] = request.node.nodeid
        yield
