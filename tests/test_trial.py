"""One closed-loop trial: the metric fold agrees with the per-step records, and ASP acts
only with rate > 0."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aspjax.metrics import GRID_CELL, GRID_N, collision_onsets, degree_of_association, explored_area
from aspjax.plasticity import TABLE_1_SENSITIVITY
from aspjax.stimulus import Bell, Distractors, Sonar
from aspjax.rollout import run_single
from aspjax.trial import blank_record, make_trial

#: 70.4 s, every single-trial rollout here: one compiled program (the scan's length is in
#: it) for the plain trial, long enough for start 3's 60 s in its corner
STEPS = 2200
# ... compiled once: the module's trials run on one xdist worker
pytestmark = pytest.mark.xdist_group("trial")


def test_metrics_agree_with_the_records(trained_net, corridor):
    pose0 = corridor.start_poses[2]
    final, m, rec = run_single(corridor, trained_net, TABLE_1_SENSITIVITY, pose0, 0.1, jax.random.key(0), STEPS)
    touching = np.asarray(rec.touch).any(axis=1)
    onsets = touching & ~np.concatenate([[False], touching[:-1]])  # written out here, not collision_onsets
    assert int(m.collisions) == onsets.sum() == collision_onsets(touching).sum()
    assert int(m.collisions) > 0
    assert int(m.contact_steps) == touching.sum()
    pose = np.concatenate([np.asarray(pose0)[None], np.asarray(rec.pose)])
    np.testing.assert_allclose(float(m.path_length), np.linalg.norm(np.diff(pose[:, :2], axis=0), axis=1).sum(), rtol=1e-4)
    np.testing.assert_array_equal(np.asarray(rec.step), np.arange(1, STEPS + 1))
    np.testing.assert_array_equal(final.w, rec.weights[-1])
    assert int(final.step) == STEPS and int(m.failed_step) == -1


def test_rate_zero_keeps_weights_and_rate_positive_associates(trained_net, corridor):
    pose = corridor.start_poses[2]
    trial = make_trial(corridor, trained_net, TABLE_1_SENSITIVITY)
    association = lambda w: float(degree_of_association(w, trial.params.w_init, trial.params.w_target))
    zero, _, _ = run_single(corridor, trained_net, TABLE_1_SENSITIVITY, pose, 0.0, jax.random.key(1), STEPS)
    hidden = trained_net.w1.shape[0]
    np.testing.assert_array_equal(zero.w[:hidden], trained_net.w1[:, 5:])  # the rest: zero padding units
    assert association(zero.w) == 0.0
    one, _, _ = run_single(corridor, trained_net, TABLE_1_SENSITIVITY, pose, 0.1, jax.random.key(1), STEPS)
    assert 0.0 < association(one.w) <= 1.0
    # c6 and c11 have no sensitivity: their weights never move
    np.testing.assert_array_equal(one.w[:, [5, 10]], 0.0)
    # ASP keeps the padding units' weights at zero (their w'' is zero, Eq. 5)
    assert one.w.shape[0] > hidden and not np.any(np.asarray(one.w[hidden:]))


def test_explored_area_of_a_single_cell_is_the_body_disc():
    visited = np.zeros(GRID_N * GRID_N, bool)
    visited[20 * GRID_N + 20] = True
    area = float(explored_area(visited))
    assert area == pytest.approx(np.pi * 0.219**2, rel=0.1)
    # a straight line of cells sweeps about length x body diameter
    line = np.zeros((GRID_N, GRID_N), bool)
    line[20, 5:35] = True
    assert float(explored_area(line.ravel())) == pytest.approx(30 * GRID_CELL * 0.438 + np.pi * 0.219**2, rel=0.1)


def test_trapped_in_the_corner_is_detected(trained_net, corridor):
    # start 3 faces the bottom-left corner; without association the reflex backs straight
    # out and drives straight back in (docs/modelling.md)
    _, m, _ = run_single(corridor, trained_net, TABLE_1_SENSITIVITY, corridor.start_poses[2], 0.0, jax.random.key(2), STEPS)
    assert int(m.confined_step) == int(round(60 / 0.032))  # 60 s within 0.3 m
    # and bumping: trapped (>= 3 collisions within the stay) as soon as it is confined
    assert int(m.collisions) >= 3 and int(m.trapped_step) == int(m.confined_step)


@pytest.mark.parametrize("stimulus", [Sonar(), Bell(), Sonar(distractors=Distractors(count=2))])
def test_blank_record_is_shaped_as_the_steps_record(trained_net, corridor, stimulus):
    # memory_plan sizes the traces from blank_record instead of tracing a step
    sensitivity = stimulus.named_matrix()
    trial = make_trial(corridor, trained_net, sensitivity, stimulus=stimulus)
    state = trial.init(corridor.start_poses[0], jnp.float32(0.1), trial.params)
    _, record = jax.eval_shape(lambda s: trial.step(s, 0.1, jax.random.key(0), trial.params), state)
    blank = blank_record(state)
    assert jax.tree_util.tree_structure(blank) == jax.tree_util.tree_structure(record)
    for name, got, want in zip(record._fields, blank, record):
        assert (got.shape, got.dtype) == (want.shape, want.dtype), name
        assert not np.any(np.asarray(got)), name


def test_distractors_with_zero_rows_change_nothing_and_fire_as_configured(trained_net, corridor):
    """Table 1 with zero rows for two distractors: the same trial, pose for pose, as without
    them (their w' and w'' are 0, so ASP never moves them); the distractors fire in whole
    bursts with about the configured probability, from the trial's key alone."""
    key, steps = jax.random.key(5), STEPS
    plain = run_single(corridor, trained_net, TABLE_1_SENSITIVITY, corridor.start_poses[0], 1.0, key, steps)
    with_d = Sonar(distractors=Distractors(count=2, burst=0.64, probability=0.25))
    s, m, r = run_single(corridor, trained_net, with_d.named_matrix("table1"), corridor.start_poses[0], 1.0, key, steps, stimulus=with_d)
    np.testing.assert_array_equal(np.asarray(r.pose), np.asarray(plain[2].pose))
    assert int(m.collisions) == int(plain[1].collisions) and int(m.collisions) > 0
    d = np.asarray(r.conditioned)[:, 16:]
    assert np.all(np.asarray(s.w)[:, 16:] == 0)
    bursts = d.reshape(-1, 20, 2)  # 0.64 s = 20 control steps: constant within a burst
    assert np.all(bursts == bursts[:, :1])
    assert 0.1 < d.mean() < 0.4
    # another trial key draws other bursts
    _, _, r2 = run_single(corridor, trained_net, with_d.named_matrix("table1"), corridor.start_poses[0], 1.0, jax.random.key(6), steps, stimulus=with_d)
    assert not np.array_equal(np.asarray(r2.conditioned)[:, 16:], d)
