"""Reference runs of filterpy's KalmanFilter for navband's tests.

Reads one JSON object on stdin: {"dim": 2|3, "x0": [...], "P0": [[...]], "sigma_a": float,
"r": float, "dt": [...], "z": [...]} and prints {"x": [[...] per step], "P": [[[...]]] per step},
one predict + update per (dt, z) pair, with F the Taylor transition and
Q = Q_discrete_white_noise(dim, dt, sigma_a**2) (= sigma_a^2 * Gamma Gamma^T).
"""
import json
import sys

import numpy as np
from filterpy.common import Q_discrete_white_noise
from filterpy.kalman import KalmanFilter


def transition(dim, dt):
    f = np.eye(dim)
    f[0, 1] = dt
    if dim == 3:
        f[0, 2] = 0.5 * dt * dt
        f[1, 2] = dt
    return f


def main():
    req = json.load(sys.stdin)
    dim = req["dim"]
    kf = KalmanFilter(dim_x=dim, dim_z=1)
    kf.x = np.array(req["x0"], dtype=float).reshape(dim, 1)
    kf.P = np.array(req["P0"], dtype=float)
    kf.H = np.zeros((1, dim))
    kf.H[0, 0] = 1.0
    kf.R = np.array([[req["r"]]])
    xs, ps = [], []
    for dt, z in zip(req["dt"], req["z"]):
        kf.F = transition(dim, dt)
        kf.Q = Q_discrete_white_noise(dim=dim, dt=dt, var=req["sigma_a"] ** 2)
        kf.predict()
        kf.update(np.array([[z]]))
        xs.append(kf.x.flatten().tolist())
        ps.append(kf.P.tolist())
    json.dump({"x": xs, "P": ps}, sys.stdout)


if __name__ == "__main__":
    main()
