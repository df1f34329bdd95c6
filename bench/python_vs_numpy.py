#!/usr/bin/env python3
"""exoleg.forward_dynamics on 10^6 states against the same closed form in NumPy array
operations: the ratio python_forward_dynamics_vs_numpy of bench/results.json.

  python bench/python_vs_numpy.py OUT.json [--states N] [--repetitions R]

The reference is the model of docs/model.md written once more, in NumPy, from the leg's
coefficients (exoleg.LegModel.params().coefficients: k1..k5, h, g1, g2, b1, b2):

  M11 = k1 + k2 cos t2,  M12 = k3 + k4 cos t2,  M22 = k5                (paper eq. 20)
  c   = h sin t2 [-(2 w1 w2 + w2^2), w1^2]                             (docs/model.md, erratum 2)
  G   = [g1 cos t1 + g2 cos(t1 + t2), g2 cos(t1 + t2)],  B qd = [b1 w1, b2 w2]
  qdd = M^-1 (tau - c - G - B qd)  by Cramer's rule                    (paper eq. 26-27)

It is checked equal to exoleg's at 1e-12 (relative to each row's scale) before any timing;
a mismatch exits with status 4 and writes nothing. Times: the median over repetitions of the
process CPU time of one call on all N states (exoleg's includes the Python layer's
validation and copies: the call a user makes).
"""
import argparse
import json
import os
import sys
import tempfile
import time

import numpy as np

import exoleg


def numpy_forward_dynamics(k, q, qd, tau):
    """The closed form above over (n, 2) arrays, NumPy operations only."""
    t1, t2 = q[:, 0], q[:, 1]
    w1, w2 = qd[:, 0], qd[:, 1]
    c2, s2 = np.cos(t2), np.sin(t2)
    c1, c12 = np.cos(t1), np.cos(t1 + t2)
    m11 = k.k1 + k.k2 * c2
    m12 = k.k3 + k.k4 * c2
    hs = k.h * s2
    g12 = k.g2 * c12
    r1 = tau[:, 0] + hs * (2.0 * w1 * w2 + w2 * w2) - (k.g1 * c1 + g12) - k.b1 * w1
    r2 = tau[:, 1] - hs * w1 * w1 - g12 - k.b2 * w2
    inv_det = 1.0 / (m11 * k.k5 - m12 * m12)
    return np.stack(((k.k5 * r1 - m12 * r2) * inv_det, (m11 * r2 - m12 * r1) * inv_det), axis=1)


def cpu_median(f, repetitions):
    times = []
    for _ in range(repetitions):
        t0 = time.process_time()
        f()
        times.append(time.process_time() - t0)
    return float(np.median(times))


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--states", type=int, default=1_000_000)
    p.add_argument("--repetitions", type=int, default=10)
    a = p.parse_args(argv)
    if a.states < 1 or a.repetitions < 1:
        print("python_vs_numpy: --states and --repetitions must be positive", file=sys.stderr)
        return 2
    leg = exoleg.LegModel(1.90, 90.0)
    k = leg.params().coefficients
    rng = np.random.default_rng(1)
    q = rng.uniform(-np.pi, np.pi, (a.states, 2))
    qd = rng.uniform(-10.0, 10.0, (a.states, 2))
    tau = rng.uniform(-15.0, 15.0, (a.states, 2))

    ours = exoleg.forward_dynamics(leg, q, qd, tau)
    ref = numpy_forward_dynamics(k, q, qd, tau)
    scale = np.abs(ref).max(axis=1, keepdims=True) + 1.0
    err = float(np.max(np.abs(ours - ref) / scale))
    if not err <= 1e-12:
        print(f"python_vs_numpy: exoleg and the NumPy closed form differ by {err:.3g} "
              "(allowed 1e-12)", file=sys.stderr)
        return 4

    t_ours = cpu_median(lambda: exoleg.forward_dynamics(leg, q, qd, tau), a.repetitions)
    t_numpy = cpu_median(lambda: numpy_forward_dynamics(k, q, qd, tau), a.repetitions)
    result = {"states": a.states, "repetitions": a.repetitions, "simd_isa": exoleg.simd_isa(),
              "max_relative_difference": err, "exoleg_s": t_ours, "numpy_s": t_numpy,
              "exoleg_ns_per_state": t_ours / a.states * 1e9,
              "numpy_ns_per_state": t_numpy / a.states * 1e9,
              "python_forward_dynamics_vs_numpy": t_numpy / t_ours,
              "numpy": np.__version__}
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(a.out)), suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        json.dump(result, f, indent=1)
    os.replace(tmp, a.out)
    print(f"exoleg {result['exoleg_ns_per_state']:.1f} ns/state, NumPy "
          f"{result['numpy_ns_per_state']:.1f} ns/state: "
          f"{result['python_forward_dynamics_vs_numpy']:.1f}x ({result['simd_isa']})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
