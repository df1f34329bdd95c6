#!/usr/bin/python3
"""Writes bench/RESULTS.md, bench/results.json and bench/work_precision.png from one run of
scripts/bench (Google Benchmark JSON of exoleg_bench, the scipy peer's JSON, callgrind
profiles and a machine description).

    /usr/bin/python3 scripts/bench_report.py RUN_DIR OUT_DIR

RUN_DIR holds gbench.json, scipy.json (optional), meta.json and callgrind/*.out (optional).
Times: the median over repetitions of Google Benchmark's CPU time per iteration for the
single-threaded benchmarks and for scipy (process CPU time: the machine is shared, and CPU
time excludes the time a process waits for a core), wall time (and process CPU time) for the
multi-threaded batch sweep. Ratios are
peer time / exoleg time, both from the same run.
"""
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile

TARGETS = {
    "forward_dynamics_vs_pinocchio_aba": 40.0,
    "forward_dynamics3_vs_pinocchio_aba": 20.0,
    "rk4_step_vs_mujoco_step": 50.0,
    "cvode_vs_scipy_at_1e-8": 100.0,
    "best_vs_odeint_dopri5_worst": 1.0 / 1.5,
    "best_vs_scipy_at_1e-8": 100.0,
    "dopri5_vs_odeint_dopri5_worst": 1.0,
    "dop853_vs_scipy_dop853_at_1e-10": 200.0,
    "batch_subject_seconds_per_core_second": 1000000.0,
    "forward_dynamics_batch_vs_pinocchio_aba": 100.0,
    "rk4_step_batch_vs_mujoco_step": 150.0,
    "python_forward_dynamics_vs_numpy": 10.0,
}
TARGET_TEXT = {
    "forward_dynamics_vs_pinocchio_aba": "forward dynamics >= 40x faster than Pinocchio aba",
    "forward_dynamics3_vs_pinocchio_aba":
        "the 3-link leg's forward dynamics >= 20x faster than Pinocchio aba on the same leg",
    "rk4_step_vs_mujoco_step": "one RK4 step (double) >= 50x faster than MuJoCo mj_step (RK4)",
    "cvode_vs_scipy_at_1e-8":
        "CVODE release at 1e-8 >= 100x faster than scipy solve_ivp at the same accuracy",
    "best_vs_odeint_dopri5_worst":
        "best exoleg integrator within 1.5x of odeint dopri5 (ratio >= 0.667) at every "
        "tolerance 1e-4..1e-10",
    "best_vs_scipy_at_1e-8":
        "fastest exoleg integrator reaching error <= 1e-8 at t = 10 s >= 100x faster than the "
        "fastest scipy method reaching it",
    "dopri5_vs_odeint_dopri5_worst":
        "exoleg dopri5 at least as fast as odeint dopri5 at the accuracy odeint reaches, at every "
        "tolerance 1e-4..1e-12",
    "dop853_vs_scipy_dop853_at_1e-10":
        "exoleg dop853 >= 200x faster than scipy DOP853 at the accuracy scipy reaches at tol 1e-10",
    "batch_subject_seconds_per_core_second":
        "batch (the fastest of DOP853, Taylor and RK4 in SIMD lanes, every run within 1e-6 of "
        "DOP853 at 1e-13): >= 1 000 000 simulated seconds per CPU second",
    "forward_dynamics_batch_vs_pinocchio_aba":
        "forward dynamics per state over 4096 states of one leg in one batch (the ISA the "
        "dispatcher chose) >= 100x faster than Pinocchio aba",
    "rk4_step_batch_vs_mujoco_step":
        "one RK4 step per leg, 4096 legs stepped together, >= 150x faster than MuJoCo mj_step",
    "python_forward_dynamics_vs_numpy":
        "exoleg.forward_dynamics on 10^6 states >= 10x faster than the same closed form in NumPy",
}


def load(path, default=None):
    if not os.path.exists(path):
        return default
    with open(path) as f:
        return json.load(f)


def to_seconds(value, unit):
    return value * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[unit]


def collect_benchmarks(gbench):
    """name -> statistics over the repetitions (seconds)."""
    runs = {}
    for b in gbench["benchmarks"]:
        if b.get("run_type") != "iteration" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        runs.setdefault(name, []).append(b)
    out = {}
    for name, reps in runs.items():
        real = name.endswith("/real_time")
        kind = "real" if real else "cpu"
        t = sorted(to_seconds(r["real_time" if real else "cpu_time"], r["time_unit"]) for r in reps)
        wall = sorted(to_seconds(r["real_time"], r["time_unit"]) for r in reps)
        q = statistics.quantiles(t, n=4) if len(t) >= 2 else [t[0], t[0], t[0]]
        cpu = sorted(to_seconds(r["cpu_time"], r["time_unit"]) for r in reps)
        counters = {k: v for k, v in reps[0].items()
                    if k in ("error", "steps", "subjects", "threads", "items_per_second",
                             "rhs_evals", "jac_evals", "simulated_s", "rows")}
        out[name.replace("/real_time", "").replace("/process_time", "")] = {
            "time_kind": kind, "median_s": statistics.median(t), "min_s": t[0], "max_s": t[-1],
            "q1_s": q[0], "q3_s": q[2], "wall_median_s": statistics.median(wall),
            "cpu_median_s": statistics.median(cpu),
            "repetitions": len(t), "iterations": int(reps[0]["iterations"]), **counters,
        }
    return out


def median(bench, name):
    b = bench.get(name)
    return None if b is None else b["median_s"]


def pareto(points):
    """Points (error, time) not dominated by another with both lower error and lower time."""
    front, best = [], math.inf
    for e, t in sorted(points):
        if t < best:
            front.append((e, t))
            best = t
    return front


def time_at(points, eps):
    """Time to reach error <= eps along the work-precision curve (log-log interpolation on
    its Pareto front); None when no run of the curve is that accurate."""
    front = pareto([(e, t) for e, t in points if e > 0 and t > 0])
    if not front or eps < front[0][0]:
        return None
    if eps >= front[-1][0]:
        return front[-1][1]  # the cheapest run is already accurate enough: an upper bound
    for (e0, t0), (e1, t1) in zip(front, front[1:]):
        if e0 <= eps <= e1:
            w = (math.log(eps) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(t0) + w * (math.log(t1) - math.log(t0)))
    return None


def wp_curves(bench, scipy):
    """integrator -> list of {setting, error, time_s}."""
    curves = {}
    for name, b in bench.items():
        m = re.match(r"wp/([^/]+)/(.+)$", name)
        if m and "error" in b:
            curves.setdefault(m.group(1), []).append(
                {"setting": m.group(2), "error": b["error"], "time_s": b["median_s"],
                 "steps": b.get("steps"), "rhs_evals": b.get("rhs_evals")})
    for r in (scipy or {}).get("runs", []):
        curves.setdefault("scipy_" + r["method"], []).append(
            {"setting": f"tol={r['tol']:g}", "error": r["error"], "time_s": r["time_median_s"],
             "steps": r["steps"], "rhs_evals": r["nfev"]})
    return curves


def pts(curve):
    return [(p["error"], p["time_s"]) for p in curve]


def fmt_time(s):
    if s is None:
        return "n/a"
    for unit, f in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if s >= f or unit == "ns":
            return f"{s / f:.3g} {unit}"
    return f"{s:.3g} s"


def fmt_ratio(r):
    return "n/a" if r is None else f"{r:.3g}x"


def callgrind_functions(path):
    """function -> self instruction count of one callgrind run."""
    ann = subprocess.run(["callgrind_annotate", "--inclusive=no", "--threshold=100", path],
                         capture_output=True, text=True).stdout
    funcs, total = {}, None
    for line in ann.splitlines():
        m = re.match(r"\s*([\d,]+)\s+(?:\(\s*[\d.]+%\)\s+)?(.*)$", line)
        if not m:
            continue
        count = int(m.group(1).replace(",", ""))
        if "PROGRAM TOTALS" in line:
            total = count
            continue
        fn = re.sub(r"\s*\[[^\]]*\]\s*$", "", m.group(2)).strip()
        fn = fn[4:] if fn.startswith("???:") else fn
        fn = fn.split(":", 1)[1] if re.match(r"^[\w./-]+\.\w+:", fn) else fn
        funcs[fn] = funcs.get(fn, 0) + count
    return total, funcs


def callgrind_summary(run_dir):
    """Per call, from two callgrind runs of N and 11 N calls (the difference removes start-up):
    instructions, the functions that execute them, and the share in libm's sine/cosine."""
    d = os.path.join(run_dir, "callgrind")
    out = {}
    meta = load(os.path.join(d, "counts.json"), {})
    for name, (n_small, n_large) in meta.items():
        small, large = (os.path.join(d, f"{name}.{k}.out") for k in ("small", "large"))
        if not (os.path.exists(small) and os.path.exists(large)):
            continue
        ts, fs = callgrind_functions(small)
        tl, fl = callgrind_functions(large)
        if ts is None or tl is None:
            continue
        dn = n_large - n_small
        per_call = (tl - ts) / dn
        per_fn = {f: (fl.get(f, 0) - fs.get(f, 0)) / dn for f in fl}
        per_fn = {f: c for f, c in per_fn.items() if c >= 0.5}
        top = sorted(per_fn.items(), key=lambda kv: -kv[1])[:6]
        trig = sum(c for f, c in per_fn.items()
                   if re.search(r"(^|[_ ])(sin|cos|sincos)(_fma|_avx2?|f)?$", f.split("(")[0]))
        out[name] = {"instructions_per_call": per_call, "trig_instructions_per_call": trig,
                     "top_functions": [{"function": f[:110], "instructions_per_call": c,
                                        "share": c / per_call} for f, c in top],
                     "all_functions": [{"function": f[:200], "instructions_per_call": c}
                                       for f, c in sorted(per_fn.items(), key=lambda kv: -kv[1])
                                       if c >= 1.0]}
    return out


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[3].strip(), file=sys.stderr)
        return 2
    run_dir, out_dir = argv[1], argv[2]
    gbench = load(os.path.join(run_dir, "gbench.json"))
    if gbench is None:
        print(f"bench_report: no {run_dir}/gbench.json", file=sys.stderr)
        return 2
    scipy = load(os.path.join(run_dir, "scipy.json"))
    meta = load(os.path.join(run_dir, "meta.json"), {})
    bench = collect_benchmarks(gbench)
    # The ISA the dispatcher chose for the batches (exoleg_bench's context, core/isa.hpp).
    if isinstance(meta.get("machine"), dict):
        meta["machine"]["simd_isa"] = gbench.get("context", {}).get("exoleg_simd_isa")
    curves = wp_curves(bench, scipy)
    profile = callgrind_summary(run_dir)

    ratios, details = {}, {}
    # Forward dynamics against the faster of Pinocchio's two aba conventions.
    fd = median(bench, "exoleg/forward_dynamics/double")
    aba = [t for t in (median(bench, "pinocchio/aba_local/double"),
                       median(bench, "pinocchio/aba_world/double")) if t]
    ratios["forward_dynamics_vs_pinocchio_aba"] = min(aba) / fd if aba and fd else None
    fd3 = median(bench, "exoleg/forward_dynamics3/double")
    aba3 = [t for t in (median(bench, "pinocchio/aba3_local/double"),
                        median(bench, "pinocchio/aba3_world/double")) if t]
    ratios["forward_dynamics3_vs_pinocchio_aba"] = min(aba3) / fd3 if aba3 and fd3 else None
    crba = median(bench, "pinocchio/crba_nle_solve/double")
    details["forward_dynamics_vs_pinocchio_crba_nle_solve"] = crba / fd if crba and fd else None
    rk = median(bench, "exoleg/rk4_step/double")
    mj = median(bench, "mujoco/mj_step_rk4/double")
    ratios["rk4_step_vs_mujoco_step"] = mj / rk if mj and rk else None
    mjf = median(bench, "mujoco/mj_forward/double")
    details["forward_dynamics_vs_mujoco_mj_forward"] = mjf / fd if mjf and fd else None
    # The batches: the time of one call over its rows, per row (the "rows" counter).
    def per_row(name):
        t = median(bench, name)
        rows = bench.get(name, {}).get("rows")
        return t / rows if t and rows else None
    fdb = per_row("exoleg/forward_dynamics_batch/double")
    ratios["forward_dynamics_batch_vs_pinocchio_aba"] = min(aba) / fdb if aba and fdb else None
    rkb = per_row("exoleg/rk4_step_batch/double")
    ratios["rk4_step_batch_vs_mujoco_step"] = mj / rkb if mj and rkb else None
    details["batch_per_isa_ns"] = {
        name.split("/")[1]: per_row(name) * 1e9 for name in sorted(bench)
        if re.match(r"exoleg/(forward_dynamics|rk4_step)_batch_[a-z0-9]+/double$", name)
        and per_row(name)}
    pyn = load(os.path.join(run_dir, "python_numpy.json"))
    ratios["python_forward_dynamics_vs_numpy"] = (
        pyn["python_forward_dynamics_vs_numpy"] if pyn else None)
    details["python_forward_dynamics_vs_numpy"] = pyn
    ork = median(bench, "odeint/rk4_step/double")
    details["rk4_step_vs_odeint_rk4_step"] = ork / rk if ork and rk else None

    # CVODE at rtol 1e-8 against the fastest scipy method at the accuracy CVODE reached.
    scipy_curves = {k: v for k, v in curves.items() if k.startswith("scipy_")}
    cv = []
    for name in ("exoleg_cvode_bdf", "exoleg_cvode_adams"):
        for p in curves.get(name, []):
            if p["setting"] == "rtol=1e-08":
                cv.append((name, p))
    cvode_detail = None
    if cv and scipy_curves:
        name, p = min(cv, key=lambda c: c[1]["time_s"])
        per_method = {k: time_at(pts(v), p["error"]) for k, v in scipy_curves.items()}
        reached = {k: t for k, t in per_method.items() if t is not None}
        if reached:
            best = min(reached, key=reached.get)
            ratios["cvode_vs_scipy_at_1e-8"] = reached[best] / p["time_s"]
            cvode_detail = {"cvode": name, "cvode_error": p["error"], "cvode_time_s": p["time_s"],
                            "scipy_best": best, "scipy_time_s": reached[best],
                            "scipy_per_method_s": per_method}
    ratios.setdefault("cvode_vs_scipy_at_1e-8", None)
    details["cvode_vs_scipy_at_1e-8"] = cvode_detail

    # Best exoleg integrator against odeint dopri5 at the accuracy dopri5 reaches at each tol.
    exo_curves = {k: v for k, v in curves.items() if k.startswith("exoleg_")}
    per_tol = []
    for p in curves.get("odeint_dopri5", []):
        tol = float(p["setting"].split("=")[1])
        if not 1e-10 * 0.99 <= tol <= 1e-4 * 1.01:
            continue
        times = {k: time_at(pts(v), p["error"]) for k, v in exo_curves.items()}
        reached = {k: t for k, t in times.items() if t is not None}
        best = min(reached, key=reached.get) if reached else None
        per_tol.append({"tol": tol, "odeint_error": p["error"], "odeint_time_s": p["time_s"],
                        "best_exoleg": best,
                        "best_exoleg_time_s": reached.get(best) if best else None,
                        "ratio": p["time_s"] / reached[best] if best else None,
                        "exoleg_times_s": times})
    worst = [r["ratio"] for r in per_tol if r["ratio"] is not None]
    ratios["best_vs_odeint_dopri5_worst"] = min(worst) if worst and len(worst) == len(per_tol) else None
    details["best_vs_odeint_dopri5"] = per_tol

    dormand_prince_ratios(curves, bench, ratios, details)

    targets = {}
    for k, target in TARGETS.items():
        r = ratios.get(k)
        targets[k] = {"target": target, "measured": r, "met": None if r is None else r >= target,
                      "fraction_of_target": None if r is None else r / target}

    # Scaling: cost against simulated duration and the batch sweep.
    duration = []
    for name, b in sorted(bench.items()):
        m = re.match(r"scaling/([^/]+)/T=(.+)$", name)
        if m:
            T = float(m.group(2))
            duration.append({"integrator": m.group(1), "duration_s": T, "time_s": b["median_s"],
                             "time_per_simulated_s": b["median_s"] / T})
    duration.sort(key=lambda d: (d["integrator"], d["duration_s"]))
    batch = []
    for name, b in sorted(bench.items()):
        m = re.match(r"batch/([^/]+)/threads=(\d+)$", name)
        if m:
            batch.append({"integrator": m.group(1), "threads": int(m.group(2)),
                          "subjects": int(b.get("subjects", 0)),
                          "wall_s": b["median_s"], "min_s": b["min_s"], "max_s": b["max_s"],
                          "per_subject_s": b["median_s"] / max(1, b.get("subjects", 1)),
                          "process_cpu_per_subject_s":
                              b["cpu_median_s"] / max(1, b.get("subjects", 1))})
    for x in batch:
        t1 = next((y["wall_s"] for y in batch
                   if y["threads"] == 1 and y["integrator"] == x["integrator"]), None)
        x["speedup"] = t1 / x["wall_s"] if t1 else None
        x["efficiency_per_core"] = x["speedup"] / x["threads"] if t1 else None

    firmware = load(os.path.join(run_dir, "firmware.json"))

    results = {
        "date": meta.get("date"), "commit": meta.get("commit"), "dirty": meta.get("dirty"),
        "machine": meta.get("machine"), "time_measure": {
            "single_thread": "median over repetitions of CPU time per iteration",
            "batch": "median wall time per sweep (and process CPU time)",
            "scipy": "median process CPU time per solve"},
        "ratios": ratios, "ratio_details": details, "targets": targets,
        "benchmarks": bench, "work_precision": curves,
        "scaling": {"duration": duration, "batch": batch},
        "profile_callgrind": profile, "firmware": firmware,
        "scipy_versions": None if scipy is None else
        {k: scipy[k] for k in ("python", "numpy", "scipy")},
    }
    results["analysis"] = analysis(results)
    for p in profile.values():  # the full function lists were for the analysis only
        p.pop("all_functions", None)
    os.makedirs(out_dir, exist_ok=True)
    plot = plot_wp(curves, os.path.join(out_dir, "work_precision.png"))
    write_atomic(os.path.join(out_dir, "results.json"), json.dumps(results, indent=1) + "\n")
    write_atomic(os.path.join(out_dir, "RESULTS.md"), markdown(results, plot))
    return 0


def analysis(r):
    """One paragraph per target: met or missed by how much, and what the instruction profile
    says limits it."""
    out = []
    for key in ("best_vs_scipy_at_1e-8", "dopri5_vs_odeint_dopri5_worst",
                "dop853_vs_scipy_dop853_at_1e-10", "batch_subject_seconds_per_core_second",
                "forward_dynamics_batch_vs_pinocchio_aba", "rk4_step_batch_vs_mujoco_step",
                "python_forward_dynamics_vs_numpy"):
        x = r["targets"].get(key)
        if x and x["measured"] is not None:
            state = ("met" if x["met"] else f"missed, a factor {x['target'] / x['measured']:.2f} "
                     "short")
            out.append(f"- `{key}`: {x['measured']:.4g} against {x['target']:.4g}: {state} "
                       "(ratio_details in results.json has the rows).")
        elif x:
            out.append(f"- `{key}`: not measured in this run (a curve is missing or does not "
                       "reach the peer's accuracy).")
    prof = r["profile_callgrind"]
    b = r["benchmarks"]
    t = r["targets"]

    def miss(key):
        x = t[key]
        if x["measured"] is None:
            return None
        if x["met"]:
            return f"met ({x['measured']:.3g}x against {x['target']:.3g}x)"
        return (f"missed: {x['measured']:.3g}x against {x['target']:.3g}x, a factor "
                f"{x['target'] / x['measured']:.2f} short")

    def profile_sentence(ours, theirs, ours_label, theirs_label, trig_bench=None, calls=1):
        po, pt = prof.get(ours), prof.get(theirs)
        if not po or not pt:
            return " (no callgrind profile in this run)"
        io, it, trig = po["instructions_per_call"], pt["instructions_per_call"], \
            po["trig_instructions_per_call"]
        text = (f" callgrind: {ours_label} executes {io:.0f} instructions per call "
                f"({trig:.0f} in libm's sin/cos functions; exoleg::sincos is inlined and counted "
                f"with the caller); {theirs_label} executes {it:.0f}. The instruction ratio is "
                f"{it / io:.1f}x")
        ours_t = b.get(f"exoleg/{ours.replace('exoleg_', '')}/double", {}).get("median_s")
        theirs_t = {"mujoco_mj_step": "mujoco/mj_step_rk4/double"}.get(
            theirs, f"pinocchio/{theirs.replace('pinocchio_', '')}/double")
        theirs_t = b.get(theirs_t, {}).get("median_s")
        if ours_t and theirs_t:
            text += (f", the time ratio {theirs_t / ours_t:.1f}x: exoleg runs at "
                     f"{ours_t / io * 1e12:.0f} ps per instruction, the peer at "
                     f"{theirs_t / it * 1e12:.0f}")
        tb = b.get(trig_bench or "", {}).get("median_s")
        if tb and ours_t:
            text += (f"; the trigonometry (`{trig_bench}`, both angles; once per call: the "
                     f"RK4 kernel rotates the later stages' angles from the first) takes "
                     f"{fmt_time(tb)} a call, {calls} x {fmt_time(tb)} = "
                     f"{tb * calls / ours_t * 100:.0f}% of {ours_label}'s time, and the rest "
                     f"is the closed-form dynamics and its latency chain (the 2x2 solve's "
                     f"division; in RK4 each stage waits for the previous one)")
        return text + "."

    m = miss("forward_dynamics_vs_pinocchio_aba")
    if m:
        aba = min((k for k in ("pinocchio/aba_local/double", "pinocchio/aba_world/double")
                   if k in b), key=lambda k: b[k]["median_s"])
        need = b[aba]["median_s"] / 40
        out.append(f"- Forward dynamics vs Pinocchio aba: {m}. exoleg takes "
                   f"{fmt_time(b['exoleg/forward_dynamics/double']['median_s'])}, {aba} "
                   f"{fmt_time(b[aba]['median_s'])}; 40x would need {fmt_time(need)} per call."
                   + profile_sentence("exoleg_forward_dynamics",
                                      "pinocchio_aba_" + aba.split("_")[1].split("/")[0],
                                      "exoleg forward_dynamics", aba,
                                      "exoleg/sincos2/double", 1))
    m = miss("rk4_step_vs_mujoco_step")
    if m:
        need = b["mujoco/mj_step_rk4/double"]["median_s"] / 50
        out.append(f"- RK4 step vs MuJoCo mj_step: {m}. exoleg takes "
                   f"{fmt_time(b['exoleg/rk4_step/double']['median_s'])}, mj_step "
                   f"{fmt_time(b['mujoco/mj_step_rk4/double']['median_s'])}; 50x would need "
                   f"{fmt_time(need)} for four evaluations of the dynamics."
                   + profile_sentence("exoleg_rk4_step", "mujoco_mj_step", "exoleg rk4_step",
                                      "mj_step", "exoleg/sincos2/double", 1))
    m = miss("cvode_vs_scipy_at_1e-8")
    c = r["ratio_details"].get("cvode_vs_scipy_at_1e-8")
    if m is None or not c:
        out.append("- CVODE vs scipy at 1e-8: not measured in this run (no CVODE benchmarks in "
                   "this build, or no scipy results).")
    else:
        method = c["cvode"].replace("exoleg_cvode_", "")
        wp = next(p for p in r["work_precision"][c["cvode"]] if p["setting"] == "rtol=1e-08")
        text = (f"- CVODE vs scipy at 1e-8: {m}. CVODE {method} at rtol 1e-8 takes "
                f"{fmt_time(c['cvode_time_s'])} for {wp['steps']:.0f} steps "
                f"({fmt_time(c['cvode_time_s'] / wp['steps'])} per step); "
                f"{TARGETS['cvode_vs_scipy_at_1e-8']:.0f}x would need "
                f"{fmt_time(c['scipy_time_s'] / TARGETS['cvode_vs_scipy_at_1e-8'])} per run.")
        pc = prof.get(f"exoleg_cvode_{method}_1e-8_release")
        if pc:
            per_step = pc["instructions_per_call"] / wp["steps"]
            ours = pc["trig_instructions_per_call"] + sum(
                f["instructions_per_call"] for f in pc.get("all_functions", [])
                if "exoleg::" in f["function"])
            text += (f" callgrind: one run executes {pc['instructions_per_call'] / 1e6:.1f} M "
                     f"instructions, {per_step:.0f} per step; exoleg's right-hand side and "
                     f"Jacobian (functions in namespace exoleg plus libm's sin/cos) are "
                     f"{ours / pc['instructions_per_call'] * 100:.0f}% of them, the rest is "
                     "SUNDIALS' own work per step (N_Vector operations through function "
                     "pointers, weighted norms, the dense LU solve, the Nordsieck history), "
                     "which no change to the model can remove.")
        sc = next((p for p in r["work_precision"].get(c["scipy_best"], [])
                   if p["setting"] == "tol=1e-08" and p.get("rhs_evals")), None)
        if sc:
            text += (f" On the other side, {c['scipy_best']} at tol 1e-8 spends "
                     f"{fmt_time(sc['time_s'] / sc['rhs_evals'])} per evaluation of its Python "
                     f"right-hand side, all included ({sc['rhs_evals']:.0f} evaluations in "
                     f"{fmt_time(sc['time_s'])}).")
        out.append(text)
    m = miss("best_vs_odeint_dopri5_worst")
    if m is None:
        out.append("- Best exoleg integrator vs odeint dopri5: not measured (no odeint results, or "
                   "an exoleg curve does not reach dopri5's accuracy at some tolerance).")
    else:
        rows = [x for x in r["ratio_details"]["best_vs_odeint_dopri5"] if x["ratio"] is not None]
        worst = min(rows, key=lambda x: x["ratio"])
        text = (f"- Best exoleg integrator vs odeint dopri5: {m}; the worst tolerance is "
                f"{worst['tol']:g} (dopri5 {fmt_time(worst['odeint_time_s'])}, "
                f"{worst['best_exoleg']} {fmt_time(worst['best_exoleg_time_s'])}).")
        d5 = next((p for p in r["work_precision"].get("odeint_dopri5", [])
                   if abs(float(p["setting"].split("=")[1]) - worst["tol"]) < 1e-3 * worst["tol"]),
                  None)
        rk = r["work_precision"].get("exoleg_rk4", [])
        if d5 and d5.get("rhs_evals") and rk and worst["best_exoleg"] == "exoleg_rk4":
            ev = time_at([(p["error"], p["rhs_evals"]) for p in rk if p.get("rhs_evals")],
                         d5["error"])
            if ev:
                text += (f" dopri5 reaches {d5['error']:.2e} with {d5['rhs_evals']:.0f} "
                         f"evaluations of the right-hand side; fixed-step RK4 (order 4, no "
                         f"error control) needs about {ev:.0f} for the same error, "
                         f"{ev / d5['rhs_evals']:.1f}x as many.")
            p_rk, p_d5 = prof.get("exoleg_rk4_release_1ms"), prof.get("odeint_dopri5_1e-10_release")
            d510 = next((p for p in r["work_precision"].get("odeint_dopri5", [])
                         if p["setting"] == "tol=1e-10"), None)
            if p_rk and p_d5 and d510 and d510.get("rhs_evals"):
                text += (f" callgrind: exoleg's RK4 release at 1 ms executes "
                         f"{p_rk['instructions_per_call'] / 40000:.0f} instructions per "
                         f"evaluation, odeint's dopri5 at 1e-10 "
                         f"{p_d5['instructions_per_call'] / d510['rhs_evals']:.0f} (step "
                         "control included): the cost per evaluation is the same, the gap is "
                         "the number of evaluations, i.e. the order of the method. exoleg has no "
                         "adaptive explicit Runge-Kutta integrator; CVODE, its adaptive one, "
                         "is the slower curve in the table (SUNDIALS' per-step overhead, see "
                         "above).")
        out.append(text)
    return out


def dormand_prince_ratios(curves, bench, ratios, details):
    """The ratios of the adaptive explicit integrators (sim/dormand_prince.hpp): each compares
    times at the same accuracy (the peer's error, interpolated on exoleg's work-precision
    curve), and the same-tolerance ratio is given beside it."""
    exo = {k: v for k, v in curves.items() if k.startswith("exoleg_")}
    sci = {k: v for k, v in curves.items() if k.startswith("scipy_")}
    # Fastest exoleg integrator at error <= 1e-8 vs the fastest scipy method there.
    te = {k: time_at(pts(v), 1e-8) for k, v in exo.items()}
    ts = {k: time_at(pts(v), 1e-8) for k, v in sci.items()}
    te_ok = {k: t for k, t in te.items() if t is not None}
    ts_ok = {k: t for k, t in ts.items() if t is not None}
    r = None
    if te_ok and ts_ok:
        be, bs = min(te_ok, key=te_ok.get), min(ts_ok, key=ts_ok.get)
        r = ts_ok[bs] / te_ok[be]
        details["best_vs_scipy_at_1e-8"] = {"exoleg_best": be, "exoleg_time_s": te_ok[be],
                                            "scipy_best": bs, "scipy_time_s": ts_ok[bs],
                                            "exoleg_per_integrator_s": te,
                                            "scipy_per_method_s": ts}
    ratios["best_vs_scipy_at_1e-8"] = r

    def same_method(peer, ours, lo, hi):
        rows = []
        by_tol = {p["setting"].split("=")[1]: p for p in curves.get(ours, [])}
        for p in curves.get(peer, []):
            tol = float(p["setting"].split("=")[1])
            if not lo * 0.99 <= tol <= hi * 1.01:
                continue
            t = time_at(pts(curves.get(ours, [])), p["error"])
            same = by_tol.get(f"{tol:g}")
            rows.append({"tol": tol, "peer_error": p["error"], "peer_time_s": p["time_s"],
                         "exoleg_time_at_peer_error_s": t,
                         "ratio": p["time_s"] / t if t else None,
                         "exoleg_same_tol_error": same["error"] if same else None,
                         "exoleg_same_tol_time_s": same["time_s"] if same else None,
                         "ratio_same_tol": p["time_s"] / same["time_s"] if same else None})
        return rows

    rows = same_method("odeint_dopri5", "exoleg_dopri5", 1e-12, 1e-4)
    details["dopri5_vs_odeint_dopri5"] = rows
    vals = [x["ratio"] for x in rows]
    ratios["dopri5_vs_odeint_dopri5_worst"] = (min(vals) if vals and None not in vals else None)
    rows = same_method("scipy_DOP853", "exoleg_dop853", 1e-10, 1e-10)
    details["dop853_vs_scipy_dop853_at_1e-10"] = rows
    ratios["dop853_vs_scipy_dop853_at_1e-10"] = rows[0]["ratio"] if rows else None
    # Batch: simulated seconds per second of process CPU time (all threads), best integrator
    # (each checked within 1e-6 by the bench before timing) and thread count.
    runs = []
    for name, b in bench.items():
        m = re.match(r"batch/(dop853_release|taylor_release|rk4_lanes_release)/threads=(\d+)$",
                     name)
        if m and b.get("simulated_s") and b.get("cpu_median_s"):
            runs.append({"integrator": m.group(1), "threads": int(m.group(2)),
                         "simulated_s": b["simulated_s"],
                         "cpu_s": b["cpu_median_s"], "wall_s": b["wall_median_s"],
                         "per_core_second": b["simulated_s"] / b["cpu_median_s"],
                         "per_wall_second": b["simulated_s"] / b["wall_median_s"]})
    details["batch_subject_seconds_per_core_second"] = runs
    ratios["batch_subject_seconds_per_core_second"] = (
        max(x["per_core_second"] for x in runs) if runs else None)


def write_atomic(path, text):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(path)), suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def plot_wp(curves, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    fig, ax = plt.subplots(figsize=(10, 5.5))
    for name in sorted(curves):
        c = sorted(curves[name], key=lambda p: p["error"])
        style = "-o" if name.startswith("exoleg") else ("--s" if name.startswith("odeint") else ":^")
        ax.loglog([p["error"] for p in c], [p["time_s"] * 1e3 for p in c], style, label=name,
                  markersize=4)
    ax.set_xlabel("max-norm error of the state at t = 10 s [rad, rad/s]")
    ax.set_ylabel("run time of the 10 s release [ms] (median)")
    ax.set_title("Work-precision: paper's release, test 1 (1.90 m, 90 kg)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(path)), suffix=".png")
    os.close(fd)
    fig.savefig(tmp, dpi=110)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)
    return os.path.basename(path)


def load_words(m):
    """What the measured load average means on this machine, in words."""
    try:
        one = float(str(m.get("loadavg", "")).split()[0])
        cores = int(m.get("cores") or 0)
    except (ValueError, IndexError):
        return "load not recorded"
    if not cores:
        return "core count not recorded"
    if one <= 0.5 * cores:
        return f"{one:.2f} runnable tasks per {cores} cores at the start: a quiet machine"
    if one <= 1.2 * cores:
        return f"{one:.2f} runnable tasks for {cores} cores at the start: about fully used"
    return (f"{one:.2f} runnable tasks for {cores} cores at the start: oversubscribed "
            f"{one / cores:.1f}x, other processes competed for the cores")


def markdown(r, plot):
    L = []
    m = r.get("machine") or {}
    L += ["# exoleg benchmark results", "",
          "Written by `scripts/bench` (do not edit by hand). Every ratio is measured in one run "
          "on one machine: peer time / exoleg time, so > 1 means exoleg is faster.", "",
          f"- date: {r['date']}", f"- commit: `{r['commit']}`" + (" (with uncommitted changes)"
                                                              if r.get("dirty") else ""),
          f"- machine: {m.get('cpu', '?')}, {m.get('cores', '?')} cores, {m.get('os', '?')}; "
          f"compiler {m.get('compiler', '?')}; flags `{m.get('flags', '?')}` (no -march=native)",
          f"- load average (1, 5, 15 min): {m.get('loadavg', '?')} at the start of the run, "
          f"{m.get('loadavg_end', '?')} at its end, on {m.get('cores', '?')} cores "
          f"({load_words(m)}). Single-threaded figures (scipy's included) are medians of CPU "
          "time over repetitions (Google Benchmark with random interleaving; scipy 3-5 solves "
          "each), with the spread given as min..max: CPU time excludes waiting for a core, but "
          "a loaded machine still slows a running process (shared caches, the sibling "
          "hyper-thread), so the absolute times are upper bounds. Ratios are the stable figures.",
          f"- repetitions: {m.get('repetitions', '?')}; Google Benchmark {m.get('gbench', '?')}; "
          f"Pinocchio {m.get('pinocchio', '?')}, MuJoCo {m.get('mujoco', '?')}, Boost "
          f"{m.get('boost', '?')}, scipy {(r.get('scipy_versions') or {}).get('scipy', '?')}", ""]
    L += ["## Targets", "", "| ratio | target | measured | met |", "|---|---|---|---|"]
    for k, t in r["targets"].items():
        met = "n/a" if t["met"] is None else ("yes" if t["met"] else
                                              f"**no** ({t['fraction_of_target'] * 100:.0f}% of target)")
        L.append(f"| `{k}`: {TARGET_TEXT[k]} | {t['target']:.3g} | {fmt_ratio(t['measured'])} "
                 f"| {met} |")
    L.append("")
    L += ["## Micro-benchmarks (one call)", "",
          "| benchmark | median | min .. max | reps |", "|---|---|---|---|"]
    for name, b in sorted(r["benchmarks"].items()):
        if name.startswith(("wp/", "scaling/", "batch/")):
            continue
        L.append(f"| `{name}` | {fmt_time(b['median_s'])} | {fmt_time(b['min_s'])} .. "
                 f"{fmt_time(b['max_s'])} | {b['repetitions']} |")
    d = r["ratio_details"]
    L += ["", "Further ratios from the same run: forward dynamics vs Pinocchio crba + "
          f"nonLinearEffects + 2x2 solve {fmt_ratio(d.get('forward_dynamics_vs_pinocchio_crba_nle_solve'))}, "
          f"vs MuJoCo mj_forward {fmt_ratio(d.get('forward_dynamics_vs_mujoco_mj_forward'))}; "
          f"exoleg rk4_step vs odeint runge_kutta4 step {fmt_ratio(d.get('rk4_step_vs_odeint_rk4_step'))}.", ""]
    L += ["## Work-precision (the paper's 10 s release, test 1)", "",
          "Error: max-norm of the state at t = 10 s against exoleg RK4 with h = 1e-5 s (checked "
          "against odeint dopri5 at 1e-13 before any timing). Tolerances are rtol = atol.", ""]
    if plot:
        L += [f"![work-precision]({plot})", ""]
    L += ["| integrator | setting | error | time (median) | steps | rhs evaluations | time / "
          "evaluation |", "|---|---|---|---|---|---|---|"]
    for name in sorted(r["work_precision"]):
        for p in sorted(r["work_precision"][name], key=lambda p: -p["error"]):
            steps = "" if p.get("steps") is None else f"{p['steps']:.0f}"
            ev = p.get("rhs_evals")
            per = "" if not ev else fmt_time(p["time_s"] / ev)
            L.append(f"| {name} | {p['setting']} | {p['error']:.2e} | {fmt_time(p['time_s'])} "
                     f"| {steps} | {'' if not ev else f'{ev:.0f}'} | {per} |")
    L += ["", "### Best exoleg integrator vs Boost.Odeint dopri5 at the accuracy dopri5 reaches",
          "", "Time of each exoleg integrator to reach dopri5's error, log-log interpolated on "
          "its work-precision curve (a fixed-step RK4 step chosen from the curve is a step a user "
          "would have to pick in advance).", "",
          "| dopri5 tol | dopri5 error | dopri5 time | best exoleg | its time | ratio |",
          "|---|---|---|---|---|---|"]
    for x in sorted(d.get("best_vs_odeint_dopri5", []), key=lambda x: -x["tol"]):
        L.append(f"| {x['tol']:g} | {x['odeint_error']:.2e} | {fmt_time(x['odeint_time_s'])} | "
                 f"{x['best_exoleg'] or 'none reached'} | {fmt_time(x['best_exoleg_time_s'])} | "
                 f"{fmt_ratio(x['ratio'])} |")
    c = d.get("cvode_vs_scipy_at_1e-8")
    L += ["", "### CVODE at rtol 1e-8 vs scipy at the same accuracy", ""]
    if c:
        L.append(f"{c['cvode']} at rtol 1e-8 reaches {c['cvode_error']:.2e} in "
                 f"{fmt_time(c['cvode_time_s'])}; the fastest scipy method at that error is "
                 f"{c['scipy_best']} with {fmt_time(c['scipy_time_s'])} (interpolated).")
    else:
        L.append("Not measured in this run: no CVODE benchmarks (the CVODE backend was not in "
                 "this build) or no scipy results.")
    s = r["scaling"]
    L += ["", "## Scaling", "", "### Cost against simulated duration", "",
          "| integrator | duration | time (median) | per simulated second |", "|---|---|---|---|"]
    for x in s["duration"]:
        L.append(f"| {x['integrator']} | {x['duration_s']:g} s | {fmt_time(x['time_s'])} | "
                 f"{fmt_time(x['time_per_simulated_s'])} |")
    L += ["", "### Batch sweep over subjects (heights 1.50..2.00 m x masses 50..110 kg; each: "
          "model + 10 s release; rk4_release: RK4 at 1 ms, dop853_release: exoleg::simulate_batch "
          "with DOP853 at rtol = atol = 3e-7, every run within 1e-6 of the run at 1e-13, two "
          "cases at a time in each thread (simulate_pair); dop853_release_one_at_a_time: the "
          "same runs one after the other through simulate(), for the pairing's gain; "
          "taylor_release: simulate_batch with the Taylor series (order 12) at rtol = atol = "
          "3e-6, every run within 1e-6 of DOP853's at 1e-13, one case at a time on each "
          "thread, and taylor_release_one_at_a_time the same runs one after the other "
          "through simulate(); std::thread)", "",
          "| integrator | threads | subjects | wall (median) | min .. max | wall per subject | "
          "process CPU per subject | wall speed-up | per-core efficiency |",
          "|---|---|---|---|---|---|---|---|---|"]
    for x in s["batch"]:
        L.append(f"| {x['integrator']} | {x['threads']} | {x['subjects']} | {fmt_time(x['wall_s'])} | "
                 f"{fmt_time(x['min_s'])} .. {fmt_time(x['max_s'])} | "
                 f"{fmt_time(x['per_subject_s'])} | {fmt_time(x['process_cpu_per_subject_s'])} | "
                 f"{x['speedup']:.2f} | {x['efficiency_per_core']:.2f} |"
                 if x["speedup"] is not None else
                 f"| {x['integrator']} | {x['threads']} | {x['subjects']} | {fmt_time(x['wall_s'])} "
                 "| | | | | |")
    L += ["", "Process CPU per subject is the work (all threads); wall per subject is what the "
          f"shared machine delivered (load average {m.get('loadavg', '?')} at the start, "
          f"{m.get('loadavg_end', '?')} at the end, on {m.get('cores', '?')} cores). When other "
          "processes keep the cores busy, the multi-thread wall figure measures the share of the "
          "cores this run got, not the code's parallel efficiency (the subjects are independent: "
          "no shared state, no locks); equal CPU per subject for 1 and more threads shows the "
          "split itself costs nothing."]
    for integ in sorted({x["integrator"] for x in s["duration"]}):
        xs = {x["duration_s"]: x["time_s"] for x in s["duration"] if x["integrator"] == integ}
        if 10.0 in xs and 100.0 in xs:
            L.append(f"- {integ}: 100 s of simulation cost {xs[100.0] / xs[10.0]:.2f}x the 10 s "
                     "run" + (" (linear: a fixed step)" if "rk4" in integ else
                              " (sub-linear: once the leg has settled at rest, CVODE's steps grow)"))
    L += ["", "## Instruction counts (valgrind --tool=callgrind)", "",
          "Instructions per call from two runs of `exoleg_bench --profile NAME N` (N and 11 N "
          "calls; the difference removes start-up), and the functions with the largest share "
          "of the instructions (self cost).", "",
          "| operation | instructions / call | of which libm sin/cos | top functions (instructions / call) |",
          "|---|---|---|---|"]
    for name, p in r["profile_callgrind"].items():
        top = "; ".join(f"`{t['function']}` {t['instructions_per_call']:.0f}"
                        for t in p["top_functions"][:4])
        L.append(f"| {name} | {p['instructions_per_call']:.0f} | "
                 f"{p['trig_instructions_per_call']:.0f} | {top} |")
    L += ["", "## Firmware instruction counts", ""]
    if r.get("firmware"):
        L.append("```json\n" + json.dumps(r["firmware"], indent=1) + "\n```")
    else:
        L.append("Not available: scripts/firmware-report did not run (no ARM toolchain or QEMU).")
    L += ["", "## What limits the targets that are missed", ""]
    L += r.get("analysis", []) or ["See docs/benchmarks.md and the profile table above."]
    return "\n".join(L) + "\n"


if __name__ == "__main__":
    sys.exit(main(sys.argv))
