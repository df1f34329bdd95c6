#!/usr/bin/python3
"""scipy peer of exoleg's benchmarks: solve_ivp (RK45, DOP853, LSODA, BDF) on the paper's 10 s
release, with the same model as exoleg_bench.

    /usr/bin/python3 scripts/bench_scipy.py MODEL.json OUT.json [--smoke]

MODEL.json comes from `exoleg_bench --write-model`: the closed-form coefficients of M, c and G
(exoleg/dynamics/dynamics.hpp), the friction, sample states with exoleg's accelerations, and the tight
reference state at t = 10 s. The right-hand side below is checked against those accelerations
first; a mismatch exits with status 4 and no timing is written. Each (method, tolerance) is
timed several times; the median and the range of the process CPU time (time.process_time, the
same measure as exoleg_bench's CPU time, so that waiting for a core on a shared machine does
not count against either side) are reported, with the median wall time and the max-norm error
of the state at t = 10 s against the reference. rtol = atol = tol everywhere, as
for Boost.Odeint and CVODE in exoleg_bench. BDF and LSODA get no Jacobian (scipy's finite
differences), as a scipy user would call them.
"""
import json
import math
import os
import platform
import statistics
import sys
import tempfile
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp


def make_rhs(model):
    k = model["coefficients"]
    k1, k2, k3, k4, k5 = k["k1"], k["k2"], k["k3"], k["k4"], k["k5"]
    h, g1, g2 = k["h"], k["g1"], k["g2"]
    b1, b2 = model["friction"]

    def accelerations(t1, w1, t2, w2, tau1, tau2):
        # The same closed form as exoleg::forward_dynamics: M qdd = tau - c - G - B qd.
        c2, s2 = math.cos(t2), math.sin(t2)
        g12 = g2 * math.cos(t1 + t2)
        hs = h * s2
        m11 = k1 + k2 * c2
        m12 = k3 + k4 * c2
        m22 = k5
        r1 = tau1 + hs * (2.0 * w1 * w2 + w2 * w2) - (g1 * math.cos(t1) + g12) - b1 * w1
        r2 = tau2 - hs * w1 * w1 - g12 - b2 * w2
        inv_det = 1.0 / (m11 * m22 - m12 * m12)
        return (m22 * r1 - m12 * r2) * inv_det, (m11 * r2 - m12 * r1) * inv_det

    def rhs(_t, x):
        a1, a2 = accelerations(x[0], x[1], x[2], x[3], 0.0, 0.0)
        return np.array([x[1], a1, x[3], a2])

    return accelerations, rhs


def check(model, accelerations):
    worst = 0.0
    for s in model["samples"]:
        x, u, ref = s["x"], s["u"], s["qdd"]
        got = accelerations(x[0], x[1], x[2], x[3], u[0], u[1])
        for a, b in zip(ref, got):
            d = abs(a - b) / max(1.0, abs(a), abs(b))
            worst = max(worst, d)
            if not d <= 1e-12:
                print(f"bench_scipy: cross-check FAILED: accelerations {got} vs exoleg {ref}",
                      file=sys.stderr)
                sys.exit(4)
    return worst


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    smoke = "--smoke" in argv
    if len(args) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    with open(args[0]) as f:
        model = json.load(f)
    accelerations, rhs = make_rhs(model)
    worst = check(model, accelerations)
    print(f"bench_scipy: cross-check passed: accelerations of {len(model['samples'])} samples, "
          f"worst relative difference {worst:.2e}", file=sys.stderr)

    rel = model["release"]
    x0 = np.array(rel["x0"], dtype=float)
    ref = np.array(rel["reference"], dtype=float)
    t_end = rel["t_end"]
    tols = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12]
    methods = {"RK45": tols, "DOP853": tols, "LSODA": tols, "BDF": tols[:-2]}
    if smoke:
        methods = {m: [1e-6] for m in methods}
    runs = []
    for method, method_tols in methods.items():
        for tol in method_tols:
            times, walls = [], []
            sol = None
            budget = time.perf_counter() + 20.0
            while len(times) < 5 and (len(times) < 3 or time.perf_counter() < budget):
                start, start_wall = time.process_time(), time.perf_counter()
                sol = solve_ivp(rhs, (0.0, t_end), x0, method=method, rtol=tol, atol=tol)
                times.append(time.process_time() - start)
                walls.append(time.perf_counter() - start_wall)
                if smoke:
                    break
            err = float(np.max(np.abs(sol.y[:, -1] - ref)))
            runs.append({
                "method": method, "tol": tol, "success": bool(sol.success),
                "error": err, "nfev": int(sol.nfev), "steps": int(sol.t.size - 1),
                "time_median_s": statistics.median(times), "time_min_s": min(times),
                "time_max_s": max(times), "wall_median_s": statistics.median(walls),
                "repetitions": len(times),
            })
            print(f"bench_scipy: {method:6s} tol {tol:.0e}: error {err:.2e}, "
                  f"median {statistics.median(times) * 1e3:.2f} ms over {len(times)} runs",
                  file=sys.stderr)
            if not sol.success:
                print(f"bench_scipy: {method} failed at tol {tol}: {sol.message}", file=sys.stderr)
                return 3
    out = {
        "python": platform.python_version(), "numpy": np.__version__,
        "scipy": scipy.__version__, "check_worst_relative": worst, "runs": runs,
    }
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(args[1])), suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        json.dump(out, f, indent=1)
    os.replace(tmp, args[1])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
