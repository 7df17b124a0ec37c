"""Plain-NumPy ASP written straight from the paper's equations, loop by loop.

Deliberately independent of aspjax: it is what the JAX code is checked against.
"""

import numpy as np


def ref_target_weights(w_us, s):
    """Eq. 5 with explicit loops: w''_ij = sum_k s_jk w_ik."""
    H, p = w_us.shape
    q = s.shape[0]
    out = np.zeros((H, q))
    for i in range(H):
        for j in range(q):
            out[i, j] = sum(s[j, k] * w_us[i, k] for k in range(p))
    return out


def ref_asp_update(w, w1, w2, u, c, s, alpha):
    """Eqs. 2, 3, 4, 6, 7 evaluated separately (not the combined Eq. 8)."""
    H, q = w.shape
    p = s.shape[1]
    alpha = np.broadcast_to(np.asarray(alpha, dtype=np.float64), (q,))
    new = np.array(w, dtype=np.float64)
    for j in range(q):
        row = sum(s[j, k] for k in range(p))
        s_norm = [s[j, k] / row if row > 0 else 0.0 for k in range(p)]
        weighted_u = sum(s_norm[k] * u[k] for k in range(p))
        assoc = c[j] * weighted_u  # Eq. 6
        dissoc = (1.0 - c[j]) * weighted_u  # Eq. 7
        for i in range(H):
            da = (w2[i, j] - w[i, j]) * assoc  # Eq. 3
            dd = (w[i, j] - w1[i, j]) * dissoc  # Eq. 4
            new[i, j] = w[i, j] + alpha[j] * (da - dd)  # Eq. 2
    return new


def ref_net_bounds(w1, b, x_min, x_max):
    """Eq. 9: underline/overline of x_j w'_ij over x_j in [x_min_j, x_max_j]."""
    H, n = w1.shape
    x_min = np.broadcast_to(x_min, (n,))
    x_max = np.broadcast_to(x_max, (n,))
    lo = np.array(b, dtype=np.float64)
    hi = np.array(b, dtype=np.float64)
    for i in range(H):
        for j in range(n):
            a, z = x_min[j] * w1[i, j], x_max[j] * w1[i, j]
            lo[i] += min(a, z)
            hi[i] += max(a, z)
    return lo, hi


def ref_oja(w, h, c, eta):
    """Oja's rule, element by element: dw_ij = eta h_i (c_j - h_i w_ij)."""
    H, q = w.shape
    new = np.array(w, dtype=np.float64)
    for i in range(H):
        for j in range(q):
            new[i, j] = w[i, j] + eta * h[i] * (c[j] - h[i] * w[i, j])
    return new


def ref_rescorla_wagner(w, w_us, u, c, eta):
    """The delta rule, loop by loop: each hidden unit's US drive y_i = sum_k w_ik u_k, its
    prediction from the CS sum_l w_il c_l, dw_ij = eta c_j (y_i - prediction) / max(1, sum c^2)
    (:func:`ref_rescorla_wagner_gated` with every CS's gate 1)."""
    return ref_rescorla_wagner_gated(w, w_us, u, c, eta, [1.0] * w.shape[1])


def ref_oracle(w1, w2, degree):
    """The fixed association: w' + degree (w'' - w'), element by element."""
    H, q = w1.shape
    return np.array([[w1[i, j] + degree * (w2[i, j] - w1[i, j]) for j in range(q)] for i in range(H)])


def _s_drive(s, u, j):
    """sum_k s'_jk u_k with s' the row-normalised S (a zero row stays zero)."""
    p = s.shape[1]
    row = sum(s[j, k] for k in range(p))
    return sum((s[j, k] / row if row > 0 else 0.0) * u[k] for k in range(p))


def ref_rescorla_wagner_gated(w, w_us, u, c, eta, gate):
    """The delta rule with CS j's step scaled by gate[j], loop by loop."""
    H, q = w.shape
    p = len(u)
    power = max(1.0, sum(c[l] * c[l] for l in range(q)))
    new = np.array(w, dtype=np.float64)
    for i in range(H):
        drive = sum(w_us[i, k] * u[k] for k in range(p))
        prediction = sum(w[i, l] * c[l] for l in range(q))
        for j in range(q):
            new[i, j] = w[i, j] + eta * gate[j] * c[j] * (drive - prediction) / power
    return new


def ref_rescorla_wagner_touch(w, w_us, u, c, eta):
    """The delta rule learning only while some bumper is pressed."""
    touched = 1.0 if max(u) > 0 else 0.0
    return ref_rescorla_wagner_gated(w, w_us, u, c, eta, [touched] * w.shape[1])


def ref_rescorla_wagner_s(w, w_us, u, c, s, eta):
    """The delta rule with CS j learning in proportion to sum_k s'_jk u_k."""
    return ref_rescorla_wagner_gated(w, w_us, u, c, eta, [_s_drive(s, u, j) for j in range(w.shape[1])])


def ref_asp_touch_target(w, w1, w_us, u, c, s, alpha):
    """Eqs. 2-4, 6, 7 with the target w''_ij replaced by the touch's drive y_i = sum_k w_ik u_k."""
    H, q = w.shape
    p = len(u)
    new = np.array(w, dtype=np.float64)
    for i in range(H):
        target = sum(w_us[i, k] * u[k] for k in range(p))
        for j in range(q):
            weighted_u = _s_drive(s, u, j)
            da = (target - w[i, j]) * c[j] * weighted_u  # Eq. 3 with Eq. 6, the target the touch's
            dd = (w[i, j] - w1[i, j]) * (1.0 - c[j]) * weighted_u  # Eq. 4 with Eq. 7
            new[i, j] = w[i, j] + alpha * (da - dd)
    return new


def ref_ico(w, u_prev, w_us, u, c, mu):
    """ICO learning, loop by loop: dw_ij = mu c_j sum_k w_ik max(0, u_k(t) - u_k(t-1))."""
    H, q = w.shape
    p = len(u)
    new = np.array(w, dtype=np.float64)
    for i in range(H):
        rise = sum(w_us[i, k] * max(0.0, u[k] - u_prev[k]) for k in range(p))
        for j in range(q):
            new[i, j] = w[i, j] + mu * c[j] * rise
    return new


def ref_three_factor(w, w1, w_us, u, c, eta):
    """The touch-modulated Hebbian step with hard bounds around w': w_ij - w'_ij + eta y_i c_j
    clipped to [-b_i, b_i], y_i = sum_k w_ik u_k, b_i = max_k |w_ik|."""
    H, q = w.shape
    p = len(u)
    new = np.array(w, dtype=np.float64)
    for i in range(H):
        drive = sum(w_us[i, k] * u[k] for k in range(p))
        bound = max(abs(w_us[i, k]) for k in range(p))
        for j in range(q):
            new[i, j] = w1[i, j] + min(bound, max(-bound, w[i, j] - w1[i, j] + eta * drive * c[j]))
    return new
