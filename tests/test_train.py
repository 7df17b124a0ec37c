"""The reflex network: training quality, the zero distance weights, file round-trip and errors."""

import json
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aspjax.plasticity import clamp_net
from aspjax.sim.robot import REFLEX_MATRIX
from aspjax.train import (
    N_INPUTS,
    ParamsFileError,
    TrainConfig,
    apply,
    net_input,
    readout,
    load_params,
    pattern_table,
    reflex_dataset,
    save_params,
    train_touch_network,
    trained_bounds,
)
from aspjax.commands.train import main as train_main


def test_dataset_is_the_authors_reflex():
    x, y = reflex_dataset()
    assert x.shape == (32, 5) and y.shape == (32, 2)
    assert len({tuple(p) for p in x}) == 32
    np.testing.assert_allclose(y[0], [1.3, 1.3])  # no contact: straight ahead
    front_left = np.array([1, 0, 0, 0, 0])
    np.testing.assert_allclose(y[[np.array_equal(p, front_left) for p in x].index(True)], [2.3, -2.2])  # turn right
    for p, t in zip(x, y):  # the FACTS formula, written out once more here
        np.testing.assert_allclose(t, 0.1 * sum(REFLEX_MATRIX[i] * (1 - p[i]) for i in range(5)))


def test_every_pattern_within_tolerance(trained_net):
    table = pattern_table(trained_net)
    assert len(table) == 32
    worst = max(err for *_, err in table)
    assert worst <= 0.05, worst


def test_distance_weights_exactly_zero_and_deterministic(trained_net):
    assert trained_net.w1.shape == (10, N_INPUTS)
    assert np.all(np.asarray(trained_net.w1[:, 5:]) == 0.0)
    again = train_touch_network(TrainConfig())
    for a, b in zip(trained_net, again):
        np.testing.assert_array_equal(a, b)
    other = train_touch_network(TrainConfig(seed=1, steps=50))
    assert not np.array_equal(other.w1, trained_net.w1)


def test_clamped_network_equals_plain_one_on_trained_inputs(trained_net):
    lo, hi = trained_bounds(trained_net)
    x, _ = reflex_dataset()
    full = jnp.concatenate([jnp.asarray(x, jnp.float32), jnp.zeros((32, 16))], axis=1)
    plain = jax.vmap(apply, (None, 0))(trained_net, full)
    clamped = jax.vmap(lambda x: readout(trained_net, clamp_net(net_input(trained_net, x), lo, hi)))(full)  # Eq. 9
    np.testing.assert_allclose(plain, clamped, atol=1e-6)


def test_hidden_size_is_configurable():
    p = train_touch_network(TrainConfig(hidden=4, steps=10))
    assert p.w1.shape == (4, N_INPUTS) and p.w2.shape == (2, 4)


def test_save_load_round_trip_exact(tmp_path, trained_net):
    path = tmp_path / "net.npz"
    digest = save_params(path, trained_net, TrainConfig())
    loaded, meta = load_params(path)
    for a, b in zip(trained_net, loaded):
        np.testing.assert_array_equal(a, b)
        assert np.asarray(a).dtype == np.asarray(b).dtype
    assert meta["sha256"] == digest and meta["train_config"]["hidden"] == 10


def test_no_overwrite_without_force(tmp_path, trained_net):
    path = tmp_path / "net.npz"
    save_params(path, trained_net, TrainConfig())
    before = path.read_bytes()
    with pytest.raises(ParamsFileError, match="exists"):
        save_params(path, trained_net, TrainConfig(seed=3))
    assert path.read_bytes() == before
    save_params(path, trained_net, TrainConfig(seed=3), force=True)
    assert load_params(path)[1]["train_config"]["seed"] == 3


def _rewrite(path, **changes):
    """Rewrite an npz with some members replaced (arrays or meta dict)."""
    with np.load(path) as data:
        members = {k: np.array(data[k]) for k in data.files}
    for k, v in changes.items():
        members[k] = np.array(json.dumps(v)) if k == "meta" else v
    with open(path, "wb") as f:
        np.savez(f, **members)


def test_error_cases_are_one_line_and_name_the_file(tmp_path, trained_net):
    good = tmp_path / "good.npz"
    save_params(good, trained_net, TrainConfig())
    cases = {}

    cases["missing"] = (tmp_path / "nope.npz", "no such")

    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(good.read_bytes()[:300])
    cases["truncated"] = (truncated, "truncated")

    shapes = tmp_path / "shapes.npz"
    shapes.write_bytes(good.read_bytes())
    _rewrite(shapes, w2=np.zeros((2, 7), np.float32))
    cases["wrong shapes"] = (shapes, "w2 has shape")

    inputs = tmp_path / "inputs.npz"
    inputs.write_bytes(good.read_bytes())
    _rewrite(inputs, w1=np.zeros((10, 5), np.float32))
    cases["input count"] = (inputs, "5 inputs, expected 21")

    tampered = tmp_path / "tampered.npz"
    tampered.write_bytes(good.read_bytes())
    w1 = np.asarray(trained_net.w1).copy()
    w1[0, 0] += 1e-3
    _rewrite(tampered, w1=w1)
    cases["hash mismatch"] = (tampered, "hash mismatch")

    foreign = tmp_path / "foreign.npz"
    np.savez(foreign, x=np.zeros(3))
    cases["not ours"] = (foreign, "not an aspjax parameter file")

    for label, (path, message) in cases.items():
        with pytest.raises(ParamsFileError) as err:
            load_params(path)
        text = str(err.value)
        assert str(path) in text and message in text and "\n" not in text, label


def test_cli_trains_prints_table_and_refuses_overwrite(tmp_path, capsys):
    out = tmp_path / "reflex.npz"
    assert train_main(["--out", str(out), "--steps", "3000"]) == 0
    printed = capsys.readouterr().out
    assert "00000" in printed and "11111" in printed and "max error" in printed
    assert len([l for l in printed.splitlines() if l[:5].strip("01") == "" and len(l) > 5]) == 32
    load_params(out)
    before = out.read_bytes()
    assert train_main(["--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "exists" in err and "--force" in err
    assert out.read_bytes() == before


def test_cli_rejects_bad_yaml(tmp_path, capsys):
    cfg = tmp_path / "t.yaml"
    cfg.write_text("hidden: 10\nhiden: 4\n")
    assert train_main(["--config", str(cfg), "--out", str(tmp_path / "x.npz")]) == 2
    err = capsys.readouterr().err
    assert "unknown key 'hiden'" in err and len(err.strip().splitlines()) == 1
    cfg.write_text("hidden: ten\n")
    assert train_main(["--config", str(cfg), "--out", str(tmp_path / "x.npz")]) == 2
    assert "must be an integer" in capsys.readouterr().err
    assert not (tmp_path / "x.npz").exists()


def test_cli_entry_point_installed():
    res = subprocess.run([sys.executable, "-m", "aspjax.commands.train", "--help"], capture_output=True, text=True)
    assert res.returncode == 0 and "--force" in res.stdout
