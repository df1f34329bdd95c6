#!/usr/bin/env bash
# CI: the benchmark executable of preset bench (what scripts/bench builds: Release, warnings as
# errors, with its peers Boost.Odeint, Pinocchio and MuJoCo) builds and runs in smoke mode
# (short grids, each peer checked against exoleg), and the scipy script and the report
# generator run on its output, so none of them rots. A few minutes on 2 cores; the real run
# is scripts/bench.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
scripts/setup-deps core sim bench
scripts/bench-peers >/dev/null
cmake --preset bench >/dev/null
cmake --build --preset bench --target exoleg_bench -j2
run="$(mktemp -d)"
trap 'rm -rf "$run"' EXIT
exe=build/bench/bench/exoleg_bench
"$exe" --write-model "$run/model.json"
"$exe" --smoke --benchmark_min_time=0.01 --benchmark_repetitions=2 \
  --benchmark_out="$run/gbench.json" --benchmark_out_format=json >/dev/null
/usr/bin/python3 scripts/bench_scipy.py "$run/model.json" "$run/scipy.json" --smoke
echo '{"date": "smoke", "commit": "smoke"}' >"$run/meta.json"
/usr/bin/python3 scripts/bench_report.py "$run" "$run/out"
/usr/bin/python3 - "$run/out/results.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
keys = {"forward_dynamics_vs_pinocchio_aba", "forward_dynamics3_vs_pinocchio_aba",
        "rk4_step_vs_mujoco_step", "cvode_vs_scipy_at_1e-8", "best_vs_odeint_dopri5_worst",
        "best_vs_scipy_at_1e-8", "dopri5_vs_odeint_dopri5_worst",
        "dop853_vs_scipy_dop853_at_1e-10", "batch_subject_seconds_per_core_second"}
missing = keys - set(r["ratios"])
assert not missing, f"results.json lacks ratios {missing}"
for name in ("exoleg/forward_dynamics/double", "exoleg/forward_dynamics3/double",
             "pinocchio/aba3_world/double", "exoleg/rk4_step/float", "wp/exoleg_rk4/h=0.001",
             "wp/exoleg_dopri5/rtol=1e-06", "wp/exoleg_dop853/rtol=1e-06",
             "batch/dop853_release/threads=1"):
    assert r["benchmarks"][name]["median_s"] > 0, name
print("bench smoke: 1 passed, 0 failed")
PY
test -s "$run/out/RESULTS.md"
