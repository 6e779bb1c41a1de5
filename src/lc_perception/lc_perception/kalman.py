"""Linear Kalman filters for surrounding vehicles, batched over all tracks.

Thesis section 4.2.1 predicts a vehicle with the constant-velocity model of
eq. 4.2.2-4.2.3, X(k+1) = A X(k) + B u, A = [[1, dT], [0, 1]], and propagates its
covariance with eq. 4.2.4-4.2.5.  Eq. 4.2.4 is printed as P(k+1) = A^T P(k) A + Q;
the covariance of A X is A P A^T (docs/thesis-deviations.md D13), which is what
``predict`` does.  Two models per track (parameter ``motion_model``):

* ``cv``: state [x, vx, y, vy], white-noise acceleration (eq. 4.2.2 with u as noise);
* ``ca``: state [x, vx, ax, y, vy], white-noise jerk along the road, the CA extension
  of eq. 4.2.2 (u = ax becomes a state), CV across it.

Measurements are [x, y, vx, vy] (object-level radar/fusion output).  All functions
take arrays of N tracks at once: x (N, n), P (N, n, n).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Model:
    name: str
    n: int
    ix: int
    ivx: int
    iy: int
    ivy: int
    iax: int | None

    def H(self) -> np.ndarray:
        """Measurement matrix: z = [x, y, vx, vy] = H s."""
        h = np.zeros((4, self.n))
        h[0, self.ix], h[1, self.iy], h[2, self.ivx], h[3, self.ivy] = 1.0, 1.0, 1.0, 1.0
        return h


CV = Model("cv", 4, 0, 1, 2, 3, None)
CA = Model("ca", 5, 0, 1, 3, 4, 2)
MODELS = {"cv": CV, "ca": CA}


def transition(m: Model, dt: float) -> np.ndarray:
    """A of eq. 4.2.3 (and its CA extension) for a step dt."""
    a = np.eye(m.n)
    a[m.ix, m.ivx] = dt
    a[m.iy, m.ivy] = dt
    if m.iax is not None:
        a[m.ix, m.iax] = 0.5 * dt * dt
        a[m.ivx, m.iax] = dt
    return a


def process_noise(m: Model, dt: float, q_long: float, q_lat: float) -> np.ndarray:
    """Q of eq. 4.2.5 from continuous white noise (acceleration for CV, jerk for CA)."""
    q = np.zeros((m.n, m.n))
    if m.iax is None:
        blk, idx = q_long * np.array([[dt ** 3 / 3, dt ** 2 / 2], [dt ** 2 / 2, dt]]), [m.ix, m.ivx]
    else:
        blk = q_long * np.array([[dt ** 5 / 20, dt ** 4 / 8, dt ** 3 / 6],
                                 [dt ** 4 / 8, dt ** 3 / 3, dt ** 2 / 2],
                                 [dt ** 3 / 6, dt ** 2 / 2, dt]])
        idx = [m.ix, m.ivx, m.iax]
    q[np.ix_(idx, idx)] = blk
    q[np.ix_([m.iy, m.ivy], [m.iy, m.ivy])] = q_lat * np.array([[dt ** 3 / 3, dt ** 2 / 2], [dt ** 2 / 2, dt]])
    return q


def predict(x: np.ndarray, P: np.ndarray, A: np.ndarray, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x+ = A x, P+ = A P A^T + Q for every track (eq. 4.2.3-4.2.4, D13)."""
    return x @ A.T, A @ P @ A.T + Q


def innovations(x: np.ndarray, P: np.ndarray, z: np.ndarray, H: np.ndarray, R: np.ndarray):
    """Innovation nu (N, M, 4), its covariance S (N, 4, 4) and S^-1 for N tracks x M measurements."""
    zp = x @ H.T                                   # (N, 4)
    S = H @ P @ H.T + R                            # (N, 4, 4)
    Si = np.linalg.inv(S)
    nu = z[None, :, :] - zp[:, None, :]            # (N, M, 4)
    return nu, S, Si


def mahalanobis2(nu: np.ndarray, Si: np.ndarray) -> np.ndarray:
    """d^2 = nu^T S^-1 nu for every track/measurement pair: (N, M)."""
    return np.einsum("nmi,nij,nmj->nm", nu, Si, nu)


def update(x: np.ndarray, P: np.ndarray, z: np.ndarray, H: np.ndarray, R: np.ndarray):
    """Kalman update of each track with its own measurement (rows paired), Joseph form."""
    S = H @ P @ H.T + R
    K = P @ H.T @ np.linalg.inv(S)                 # (N, n, 4)
    nu = z - x @ H.T
    x_new = x + np.einsum("nij,nj->ni", K, nu)
    I_KH = np.eye(x.shape[1])[None] - K @ H
    P_new = I_KH @ P @ np.transpose(I_KH, (0, 2, 1)) + K @ R @ np.transpose(K, (0, 2, 1))
    return x_new, P_new


def predict_horizon(x: np.ndarray, P: np.ndarray, m: Model, horizon_s: float, dt: float,
                    q_long: float, q_lat: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean and covariance of one track over [0, horizon] every dt (eq. 4.2.3-4.2.4 iterated).

    Returns t (K,), means (K, n), covs (K, n, n) with t[0] = 0 the current estimate.
    Used by the planner for collision checks with a margin that grows with the
    predicted standard deviation.
    """
    k = int(np.ceil(horizon_s / dt - 1e-9)) + 1
    A, Q = transition(m, dt), process_noise(m, dt, q_long, q_lat)
    means, covs = np.empty((k, m.n)), np.empty((k, m.n, m.n))
    means[0], covs[0] = x, P
    for i in range(1, k):
        means[i] = A @ means[i - 1]
        covs[i] = A @ covs[i - 1] @ A.T + Q
    return np.arange(k) * dt, means, covs
