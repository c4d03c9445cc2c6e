"""Reference time-optimal trajectory with hard constraints, solved by CasADi/IPOPT.

Reads one JSON object on stdin: {"poses": [[x, y, th], ...], "dts": [...] (the initial band),
"start_vel": v0, "limits": {"max_vel_x", "max_vel_theta", "acc_lim_x", "acc_lim_theta"},
"min_obstacle_dist": d, "radius": r, "obstacles": [[x, y], ...], "max_dt": optional upper bound
of every interval [s], default 2.0} and prints
{"status": str, "duration_s": float, "poses": [...], "dts": [...]}.

The problem: minimise the total time sum(dt) over poses (x, y, th) and intervals dt with the first
and last pose fixed, subject to the non-holonomic constraint, forward speed <= max_vel_x, turn
rate <= max_vel_theta, translational and angular acceleration limits (start from v0, stop at the
goal), and the clearance of every pose and every interval midpoint from every point obstacle.

Intervals lie in [0.01, max_dt] s. With the loose default the optimum exploits the discrete
accelerations: a first interval of 2 s reaches full speed from rest (v0 / dt0 <= acc_lim_x), and
0.01 s intervals separate 2 s ones. A band resized as teb does never has an interval longer than
dt_ref + dt_hysteresis; passing that as max_dt gives the optimum of the band's own problem.
"""
import json
import sys

import casadi as ca


def main():
    req = json.load(sys.stdin)
    p0 = req["poses"]
    n = len(p0)
    lim = req["limits"]
    vmax, wmax = lim["max_vel_x"], lim["max_vel_theta"]
    amax, almax = lim["acc_lim_x"], lim["acc_lim_theta"]
    clear = req["min_obstacle_dist"] + req["radius"]
    obs = req["obstacles"]
    opti = ca.Opti()
    X = opti.variable(3, n)
    T = opti.variable(n - 1)
    opti.minimize(ca.sum1(T))
    for j in range(3):
        opti.subject_to(X[j, 0] == p0[0][j])
        opti.subject_to(X[j, n - 1] == p0[n - 1][j])
    opti.subject_to(opti.bounded(0.01, T, req.get("max_dt", 2.0)))
    v, w = [], []
    for k in range(n - 1):
        dx = X[0, k + 1] - X[0, k]
        dy = X[1, k + 1] - X[1, k]
        th0, th1 = X[2, k], X[2, k + 1]
        opti.subject_to((ca.cos(th0) + ca.cos(th1)) * dy - (ca.sin(th0) + ca.sin(th1)) * dx == 0)
        opti.subject_to(dx * ca.cos(th0) + dy * ca.sin(th0) >= 0)
        dist = ca.sqrt(dx * dx + dy * dy + 1e-12)
        vk = dist / T[k]
        wk = (th1 - th0) / T[k]
        opti.subject_to(vk <= vmax)
        opti.subject_to(opti.bounded(-wmax, wk, wmax))
        v.append(vk)
        w.append(wk)
        mx, my = 0.5 * (X[0, k] + X[0, k + 1]), 0.5 * (X[1, k] + X[1, k + 1])
        for ox, oy in obs:
            opti.subject_to((mx - ox) ** 2 + (my - oy) ** 2 >= clear**2)
    for k in range(n):
        for ox, oy in obs:
            opti.subject_to((X[0, k] - ox) ** 2 + (X[1, k] - oy) ** 2 >= clear**2)
    opti.subject_to(opti.bounded(-amax, (v[0] - req["start_vel"]) / T[0], amax))
    opti.subject_to(opti.bounded(-almax, w[0] / T[0], almax))
    for k in range(n - 2):
        s = 0.5 * (T[k] + T[k + 1])
        opti.subject_to(opti.bounded(-amax, (v[k + 1] - v[k]) / s, amax))
        opti.subject_to(opti.bounded(-almax, (w[k + 1] - w[k]) / s, almax))
    opti.subject_to(opti.bounded(-amax, -v[-1] / T[n - 2], amax))
    opti.subject_to(opti.bounded(-almax, -w[-1] / T[n - 2], almax))
    for k in range(n):
        for j in range(3):
            opti.set_initial(X[j, k], p0[k][j])
    for k in range(n - 1):
        opti.set_initial(T[k], req["dts"][k])
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "max_iter": 3000, "tol": 1e-8})
    try:
        sol = opti.solve()
        status = "ok"
    except RuntimeError:
        sol = opti.debug
        status = "failed"
    xs = sol.value(X)
    ts = sol.value(T)
    json.dump(
        {
            "status": status,
            "duration_s": float(sum(ts)),
            "poses": [[float(xs[0, k]), float(xs[1, k]), float(xs[2, k])] for k in range(n)],
            "dts": [float(t) for t in ts],
        },
        sys.stdout,
    )


if __name__ == "__main__":
    main()
