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
