"""The verdict over searches (aspjax.tune.population) on synthetic contrasts whose answer is
known, and the tune's fitness (aspjax.tune.fitness): a trap weighs as a few trials."""

import numpy as np
import pytest

from aspjax.tune.fitness import log_cost, per_metre_fitness, trial_mean
from aspjax.tune.population import BETTER, EQUIVALENT, UNCLEAR, WORSE, judge, population_verdict

K, R, C = 8, 5, 20


def _contrast(search_means, unit_sd=0.1, seed=0):
    rng = np.random.default_rng(seed)
    return np.asarray(search_means)[:, None, None] + unit_sd * rng.standard_normal((len(search_means), R, C))


@pytest.mark.parametrize("means, verdict, below, above", [
    (np.full(K, -0.5), BETTER, K, 0),  # every search better than the reference
    (np.full(K, +0.5), WORSE, 0, K),  # every search worse
    (np.r_[np.full(4, -0.5), np.full(4, +0.5)], UNCLEAR, 4, 4),  # half and half: no verdict over searches
    (np.zeros(K), EQUIVALENT, 0, 0),  # none differs: equivalent within the margin
])
def test_the_verdict_over_searches_on_known_cases(means, verdict, below, above):
    v = population_verdict(_contrast(means), np.random.default_rng(1), margin=0.2, n_resamples=1000)
    assert v.verdict == verdict
    assert (v.below, v.above) == (below, above)
    assert v.low <= v.median <= v.high


def test_the_interval_holds_the_spread_between_searches():
    # searches that disagree widely: the population interval is much wider than any one search's
    means = np.linspace(-1.0, 1.0, K)
    v = population_verdict(_contrast(means, unit_sd=0.05), np.random.default_rng(2), margin=0.1, n_resamples=1000)
    assert (v.high - v.low) > 5 * np.max(v.per_search_high - v.per_search_low)
    assert v.verdict == UNCLEAR


def test_judge_needs_a_finite_interval():
    assert judge(np.nan, 1.0, 0.1) == UNCLEAR
    assert judge(-0.05, 0.05, 0.1) == EQUIVALENT and judge(-0.3, 0.05, 0.1) == UNCLEAR


def test_a_trap_does_not_rule_the_log_cost_but_rules_the_per_metre_sum():
    # two candidates over a generation's 24 trials (4 layouts x 6 starts): A halves the cost on
    # 23 ordinary trials and is trapped in one (3,000 collisions in 1 m). The log bounds the
    # trap's weight to an addend of about 8, some 14 trials' worth of a halved cost.
    ordinary = {"collisions": np.full(23, 5.0), "contact_time_s": np.full(23, 2.0), "path_length_m": np.full(23, 5.0)}
    a = {k: np.r_[v * (0.5 if k != "path_length_m" else 1.0), [3000.0 if k == "collisions" else 60.0 if k == "contact_time_s" else 1.0]]
         for k, v in ordinary.items()}
    b = {k: np.r_[v, v[:1]] for k, v in ordinary.items()}
    columns = {k: np.r_[a[k], b[k]] for k in a}
    group = np.repeat([0, 1], 24)
    log_fitness = trial_mean(log_cost(columns), group, 2)
    assert log_fitness[0] < log_fitness[1]  # the typical trial decides
    assert per_metre_fitness(columns, group, 2)[0] > per_metre_fitness(columns, group, 2)[1]  # the trap decides


def test_stopping_does_not_pay():
    stopped = log_cost({"collisions": np.zeros(1), "contact_time_s": np.zeros(1), "path_length_m": np.zeros(1)})
    driving = log_cost({"collisions": np.full(1, 3.0), "contact_time_s": np.full(1, 2.0), "path_length_m": np.full(1, 10.0)})
    assert driving[0] < stopped[0]
