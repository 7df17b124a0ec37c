"""One closed-loop trial: metrics agree with the per-step trace, and ASP acts only with rate > 0."""

import jax
import numpy as np
import pytest

from aspjax.plasticity import TABLE_1_SENSITIVITY
from aspjax.sim import make_env
from aspjax.train import TrainConfig, train_touch_network
from aspjax.trial import GRID_CELL, GRID_N, explored_area, run_single

STEPS = 1500  # 48 s


@pytest.fixture(scope="module")
def net():
    return train_touch_network(TrainConfig())


@pytest.fixture(scope="module")
def corridor():
    return make_env("corridor")


def test_metrics_agree_with_the_trace(net, corridor):
    final, log = run_single(corridor, net, TABLE_1_SENSITIVITY, corridor.start_poses[2], 0.1, jax.random.key(0), STEPS)
    m = final.metrics
    touching = np.asarray(log.touching)
    onsets = touching & ~np.concatenate([[False], touching[:-1]])
    assert int(m.collisions) == onsets.sum() == np.asarray(log.collision).sum()
    assert int(m.collisions) > 0
    assert int(m.contact_steps) == touching.sum()
    pose = np.concatenate([np.asarray(corridor.start_poses[2])[None], np.asarray(log.pose)])
    np.testing.assert_allclose(float(m.path_length), np.linalg.norm(np.diff(pose[:, :2], axis=0), axis=1).sum(), rtol=1e-4)
    assert int(final.step) == STEPS and int(m.failed_step) == -1


def test_rate_zero_keeps_weights_and_rate_positive_associates(net, corridor):
    pose = corridor.start_poses[2]
    zero, log0 = run_single(corridor, net, TABLE_1_SENSITIVITY, pose, 0.0, jax.random.key(1), STEPS)
    np.testing.assert_array_equal(zero.w, net.w1[:, 5:])
    assert float(log0.association[-1]) == 0.0
    one, log1 = run_single(corridor, net, TABLE_1_SENSITIVITY, pose, 0.1, jax.random.key(1), STEPS)
    assert 0.0 < float(log1.association[-1]) <= 1.0
    # c6 and c11 have no sensitivity: their weights never move
    np.testing.assert_array_equal(one.w[:, [5, 10]], 0.0)


def test_explored_area_of_a_single_cell_is_the_body_disc():
    visited = np.zeros(GRID_N * GRID_N, bool)
    visited[20 * GRID_N + 20] = True
    area = float(explored_area(visited))
    assert area == pytest.approx(np.pi * 0.219**2, rel=0.1)
    # a straight line of cells sweeps about length x body diameter
    line = np.zeros((GRID_N, GRID_N), bool)
    line[20, 5:35] = True
    assert float(explored_area(line.ravel())) == pytest.approx(30 * GRID_CELL * 0.438 + np.pi * 0.219**2, rel=0.1)


def test_trapped_in_the_corner_is_detected(net, corridor):
    # start 3 faces the bottom-left corner; without association the reflex backs straight
    # out and drives straight back in (docs/modelling.md)
    final, _ = run_single(corridor, net, TABLE_1_SENSITIVITY, corridor.start_poses[2], 0.0, jax.random.key(2), 2200)
    assert int(final.metrics.trapped_step) == int(round(60 / 0.032))
