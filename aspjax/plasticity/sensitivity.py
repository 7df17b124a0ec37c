"""The paper's Table 1: the sensitivity matrix of the robot experiment.

Defined once here; everything else imports it.
"""

from __future__ import annotations

import numpy as np

#: Table 1 exactly as printed in the paper (Section 4.1): rows are the touch
#: sensors u1...u5 (front_left, left, back, right, front_right), columns the
#: distance sensors c1...c16 (Webots ds0...ds15). Omitted cells are 0.
PAPER_TABLE_1 = np.array(
    [
        # c1  c2   c3   c4   c5   c6  c7   c8   c9   c10  c11 c12  c13  c14  c15  c16
        [0.2, 0.4, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],  # u1
        [0.0, 0.0, 0.4, 0.4, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],  # u2
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.4, 0.4, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],  # u3
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.2, 0.4, 0.4, 0.0, 0.0],  # u4
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.4, 0.4, 0.2],  # u5
    ],
    dtype=np.float32,
)
PAPER_TABLE_1.setflags(write=False)

#: The (q, p) = (16, 5) sensitivity matrix used by :func:`asp_update`:
#: row j is conditioned input c_j, column k is unconditioned input u_k (s_jk).
TABLE_1_SENSITIVITY = PAPER_TABLE_1.T.copy()
TABLE_1_SENSITIVITY.setflags(write=False)


#: The seed of :func:`table1_shuffled`'s permutation, fixed before any run.
SHUFFLE_SEED = 0


def table1_mirrored() -> np.ndarray:
    """An ablation of Table 1: every sonar takes the row of its mirror image (ds_j <-> ds_15-j,
    aspjax.sim.robot's layout), so a left sonar is sensitive to the right bumpers and the
    back sonars swap sides; the rows (and their sums) are Table 1's."""
    return np.ascontiguousarray(TABLE_1_SENSITIVITY[::-1])


def table1_shuffled(seed: int = SHUFFLE_SEED) -> np.ndarray:
    """An ablation of Table 1: its 16 rows on the sonars in a seeded random order (the rows,
    and their sums, are Table 1's; which sonar predicts which bumper is lost)."""
    return np.ascontiguousarray(TABLE_1_SENSITIVITY[np.random.default_rng(seed).permutation(len(TABLE_1_SENSITIVITY))])
