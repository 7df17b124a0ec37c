"""The crossed model of two arms' collisions that :func:`aspjax.reports.coverage.synthetic_coverage`
draws experiments from (:class:`CrossedModel`, :func:`fit_crossed`: a Gaussian copula of
network, start and interaction effects fitted to a reference's cell means), and the
reduction both the model and the coverage measure (:func:`reduction`)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.stats


def reduction(a: np.ndarray) -> np.ndarray:
    """A reduction claim's effect, 100 (1 - AR r / AR 0), of (..., 2) arm means (claims reads it here)."""
    return 100.0 * (1.0 - a[..., 1] / a[..., 0])


class CrossedModel(NamedTuple):
    """Two arms' collisions in a crossed design, fitted to a reference (:func:`fit_crossed`): a
    Gaussian copula. Each (network, start) cell has a latent normal score per arm, ``network +
    start + network x start`` (each effect normal with a (2, 2) covariance over the arms: AR 0
    and AR r move together from the same network or start); the score's quantile maps it to a
    cell mean through the reference's own cell means of that arm, and the cell's seeds are
    that mean plus the seed deviations of the reference cell of the same rank. The marginal
    of the cell means, and so the true reduction, is the reference's; the arrangement over
    networks and starts is the fitted one."""

    networks: np.ndarray  # (2, 2) covariance of the normal scores' network effects
    starts: np.ndarray  # (2, 2)
    cells: np.ndarray  # (2, 2) the interaction's
    quantiles: list[np.ndarray]  # per arm, the reference's cell means, sorted
    deviations: list[list[np.ndarray]]  # per arm, the seed deviations of the cells in that order

    def truth(self) -> float:
        """The model's reduction: 100 (1 - mean cell mean at AR r / at AR 0), exact."""
        return float(reduction(np.array([q.mean() for q in self.quantiles])))

    def draw(self, design, rng: np.random.Generator) -> list[list[np.ndarray]]:
        """The two arms of one experiment of ``design`` (an :class:`aspjax.reports.coverage.Design`): per arm, each (network, start) cell's
        ``design.seeds`` values, network-major."""
        normal = lambda cov, n: rng.multivariate_normal(np.zeros(2), cov, n, method="eigh")
        net, start = normal(self.networks, design.networks), normal(self.starts, design.starts)
        cell = normal(self.cells, design.networks * design.starts).reshape(design.networks, design.starts, 2)
        score = (net[:, None] + start[None, :] + cell).reshape(-1, 2) / np.sqrt(np.diag(self.networks + self.starts + self.cells))
        arms = []
        for a in range(2):
            rank = np.minimum((scipy.stats.norm.cdf(score[:, a]) * len(self.quantiles[a])).astype(int), len(self.quantiles[a]) - 1)
            arms.append([self.quantiles[a][k] + rng.choice(self.deviations[a][k], design.seeds, replace=design.seeds > len(self.deviations[a][k]))
                         for k in rank])
        return arms


def _psd(m: np.ndarray) -> np.ndarray:
    """The nearest positive semi-definite matrix (negative eigenvalues set to 0)."""
    w, v = np.linalg.eigh((m + m.T) / 2.0)
    return (v * np.maximum(w, 0.0)) @ v.T


def fit_crossed(base: np.ndarray, treated: np.ndarray) -> CrossedModel:
    """:class:`CrossedModel` of two arms' (networks, starts) grids of cells (each cell's seeds;
    :func:`aspjax.reports.coverage.reference_cells`): the cell means' normal scores (their ranks), and the covariance
    of their network, start and interaction effects by the method of moments of the two-way
    random model (Searle, Casella & McCulloch 1992, ch. 4; as
    :func:`~aspjax.reports.statistics.variance_shares`, the arms' covariance by cross products)."""
    rows, cols = base.shape
    if rows < 2 or cols < 2:
        raise ValueError(f"a crossed model needs >= 2 networks and starts, got {rows} x {cols}")
    means = np.stack([np.array([[np.mean(c) for c in row] for row in grid]) for grid in (base, treated)], -1)  # (N, S, 2)
    flat = means.reshape(-1, 2)
    scores = scipy.stats.norm.ppf((scipy.stats.rankdata(flat, axis=0) - 0.5) / len(flat)).reshape(means.shape)
    grand = scores.mean((0, 1))
    row, col = scores.mean(1) - grand, scores.mean(0) - grand
    inter = scores - grand - row[:, None] - col[None, :]
    ms_rows = cols * row.T @ row / (rows - 1)
    ms_cols = rows * col.T @ col / (cols - 1)
    ms_cells = np.einsum("ija,ijb->ab", inter, inter) / ((rows - 1) * (cols - 1))
    cells = [np.asarray(c, np.float64) for grid in (base, treated) for c in grid.ravel()]
    order = [np.argsort(flat[:, a], kind="stable") for a in range(2)]
    k = len(flat)
    return CrossedModel(_psd((ms_rows - ms_cells) / cols), _psd((ms_cols - ms_cells) / rows), _psd(ms_cells),
                        [flat[order[a], a] for a in range(2)], [[cells[a * k + i] - cells[a * k + i].mean() for i in order[a]] for a in range(2)])
