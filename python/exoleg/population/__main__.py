"""python -m exoleg.population knee-extension|gait --subjects N --seed S [--executor
serial|process|dask] [--workers W] [--torque-limit 15,15] [--period 1.1] [--chunk-size C]
[--quiet] --out DIR

Which fraction of adults can the exoskeleton take through a full seated knee extension (or,
with gait, a stride of normal walking on the hip-knee-ankle leg), and what motors would serve
95 %? Writes DIR/subjects.csv, DIR/summary.json, DIR/histogram.png (docs/python.md). Bad
input: exit status 2 and one line on stderr.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import contextlib
import io
import json
import os
import sys
from typing import Any, Dict, Iterator, List, Optional

import numpy as np

from .. import _core
from . import Gait, KneeExtension, sample_subjects, sweep

QUANTILES = ("50", "90", "95", "99")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2 (as the exoleg CLI)
        self.exit(2, f"{self.prog}: {message} (see --help)\n")


def _positive_int(name: str, upper: int):
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not an integer") from None
        if not 1 <= v <= upper:
            raise argparse.ArgumentTypeError(f"{name} = {v} is out of range; allowed: [1, {upper}]")
        return v

    return parse


def _seed(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not an integer") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"--seed = {v} is out of range; allowed: >= 0")
    return v


def _add_common(k: argparse.ArgumentParser, limit_default: str, limit_help: str) -> None:
    """The options every study takes."""
    k.add_argument(
        "--subjects",
        type=_positive_int("--subjects", 100_000_000),
        required=True,
        help="number of subjects to sample",
    )
    k.add_argument("--seed", type=_seed, required=True, help="random seed (>= 0)")
    k.add_argument(
        "--executor",
        choices=("serial", "process", "dask"),
        default="serial",
        help="where the chunks run: this process, a process pool, or a Dask "
        "LocalCluster (default serial)",
    )
    k.add_argument(
        "--workers",
        type=_positive_int("--workers", 1024),
        default=2,
        help="processes of the pool or Dask workers (default 2)",
    )
    k.add_argument(
        "--scheduler",
        default=None,
        help="with --executor dask: the address of a running Dask scheduler "
        "(tcp://host:8786) instead of a local cluster",
    )
    k.add_argument("--torque-limit", default=limit_default, help=limit_help)
    k.add_argument(
        "--chunk-size",
        type=_positive_int("--chunk-size", 100_000_000),
        default=10_000,
        help="subjects per task (default 10000; the results do not depend on it)",
    )
    k.add_argument("--out", required=True, help="output directory (created if missing)")
    k.add_argument("--quiet", action="store_true", help="no progress bar on stderr")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m exoleg.population", description=__doc__.split("\n\n")[1])
    sub = p.add_subparsers(dest="study", required=True, metavar="STUDY")
    k = sub.add_parser(
        "knee-extension",
        help="peak knee/ankle torques of a seated knee extension over a sampled population",
        description=(
            "For each subject: thigh horizontal, from the hanging rest theta1 = -90 deg to full "
            "extension theta1 = 0 and back, each way a minimum-jerk move of 2 s, the ankle at "
            "neutral theta2 = 90 deg; torques by inverse dynamics "
            "(exoleg.population.KneeExtension)."
        ),
    )
    k.error = p.error  # type: ignore[method-assign]
    _add_common(k, "15,15", "motor peak torque knee,ankle [N m] (default 15,15)")
    g = sub.add_parser(
        "gait",
        help="peak hip/knee/ankle torques of a stride of normal walking over a sampled population",
        description=(
            "For each subject: the 3-link leg (hip, knee, ankle) through one stride of normal "
            "walking (Schwartz et al. 2008, data/gait/), the leg passive; torques by inverse "
            "dynamics (exoleg.population.Gait)."
        ),
    )
    g.error = p.error  # type: ignore[method-assign]
    _add_common(g, "15,15,15", "motor peak torque hip,knee,ankle [N m] (default 15,15,15)")
    g.add_argument(
        "--period", type=float, default=1.1, help="stride time [s], 0.5 to 20 (default 1.1)"
    )
    return p


def subjects_csv(
    subjects: Dict[str, np.ndarray], result: Dict[str, np.ndarray], joints: int = 2
) -> str:
    """height,mass,sex,peak_tau1,...,peak_tauN,feasible; numbers by repr (full round-trip
    precision), feasible as true/false."""
    names = [f"peak_tau{i + 1}" for i in range(joints)]
    lines = ["height,mass,sex," + ",".join(names) + ",feasible"]
    columns = [result[n].tolist() for n in names]
    for k, (h, m, s) in enumerate(
        zip(subjects["height"].tolist(), subjects["mass"].tolist(), subjects["sex"].tolist())
    ):
        peaks = ",".join(repr(c[k]) for c in columns)
        ok = bool(result["feasible"][k])
        lines.append(f"{h!r},{m!r},{s},{peaks},{'true' if ok else 'false'}")
    return "\n".join(lines) + "\n"


def summary(
    result: Dict[str, np.ndarray], torque_limit: List[float], joints: tuple = ("knee", "ankle")
) -> Dict[str, Any]:
    q = [float(x) / 100 for x in QUANTILES]
    out: Dict[str, Any] = {
        "subjects": int(result["feasible"].size),
        "feasible_fraction": float(np.mean(result["feasible"])),
        "torque_limit": [float(x) for x in torque_limit],
    }
    for i, name in enumerate(joints):
        values = np.quantile(result[f"peak_tau{i + 1}"], q)
        out[f"{name}_torque_quantiles"] = {k: float(v) for k, v in zip(QUANTILES, values)}
    return out


def histogram_png(
    result: Dict[str, np.ndarray],
    torque_limit: List[float],
    path: str,
    joint: str = "knee",
    motion: str = "the seated knee extension",
) -> None:
    """The histogram of the first joint's peak torque (the knee's, or the hip's for gait)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
    ax.hist(result["peak_tau1"], bins=80, color="#4878a8")
    ax.axvline(
        torque_limit[0], color="#c03028", lw=2, label=f"{joint} motor limit {torque_limit[0]:g} N m"
    )
    p95 = float(np.quantile(result["peak_tau1"], 0.95))
    ax.axvline(p95, color="#303030", ls="--", lw=1, label=f"95th percentile {p95:.1f} N m")
    ax.set_xlabel(f"peak {joint} torque of {motion} [N m]")
    ax.set_ylabel("subjects")
    ax.set_title(
        f"{result['feasible'].size} subjects, feasible {100 * np.mean(result['feasible']):.1f} %"
    )
    ax.legend()
    fig.tight_layout()
    png = io.BytesIO()
    try:
        fig.savefig(png, format="png", metadata={"Software": None})
    finally:
        plt.close(fig)
    _core.write_file(path, png.getvalue(), "--out")


@contextlib.contextmanager
def _executor(kind: str, workers: int, scheduler: Optional[str]) -> Iterator[Optional[cf.Executor]]:
    if kind == "serial":
        yield None
    elif kind == "process":
        with cf.ProcessPoolExecutor(max_workers=workers) as ex:
            yield ex
    else:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise ValueError("--executor dask needs Dask: pip install exoleg[dask]") from None
        if scheduler:
            with Client(scheduler) as client:
                yield client.get_executor()
        else:
            with (
                LocalCluster(
                    n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
                ) as cluster,
                Client(cluster) as client,
            ):
                yield client.get_executor()


def run(args: argparse.Namespace) -> None:
    gait = args.study == "gait"
    names = "hip,knee,ankle" if gait else "knee,ankle"
    count = 3 if gait else 2
    try:
        limit = [float(x) for x in args.torque_limit.split(",")]
    except ValueError:
        raise ValueError(f"--torque-limit: '{args.torque_limit}' is not {names} in N m") from None
    if len(limit) != count:
        raise ValueError(
            f"--torque-limit: expected {count} comma-separated numbers ({names} in N m), "
            f"got {len(limit)} in '{args.torque_limit}'"
        )
    # The library validates the limits (and the period).
    if gait:
        try:
            task: Any = Gait(period=args.period, torque_limit=tuple(limit))
        except ValueError as e:
            raise ValueError(str(e).replace("period", "--period", 1)) from None
    else:
        task = KneeExtension(torque_limit=tuple(limit))
    subjects = sample_subjects(args.subjects, args.seed)
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    bar = None
    if not args.quiet:
        from tqdm import tqdm

        bar = tqdm(total=args.subjects, unit="subject", file=sys.stderr, desc=args.study)
    try:
        with _executor(args.executor, args.workers, args.scheduler) as ex:
            result = sweep(
                task,
                subjects,
                ex,
                chunk_size=args.chunk_size,
                progress=bar.update if bar is not None else None,
            )
    finally:
        if bar is not None:
            bar.close()
    limit = list(task.torque_limit)
    joints = task.joints
    # Every file through the io target's writer (atomically), as the CLI writes its files.
    _core.write_file(
        os.path.join(out, "subjects.csv"), subjects_csv(subjects, result, len(joints)), "--out"
    )
    _core.write_file(
        os.path.join(out, "summary.json"),
        json.dumps(summary(result, limit, joints), indent=2) + "\n",
        "--out",
    )
    motion = "a stride of normal walking" if gait else "the seated knee extension"
    histogram_png(result, limit, os.path.join(out, "histogram.png"), joints[0], motion)


def main(argv: Optional[List[str]] = None) -> int:
    args = _parser().parse_args(argv)
    try:
        run(args)
    except ValueError as e:
        msg = str(e).replace("torque_limit", "--torque-limit")
        print(f"python -m exoleg.population: {msg}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"python -m exoleg.population: --out: {e}", file=sys.stderr)
        return 3
    except RuntimeError as e:  # the io target's writer failed (the system's reason)
        print(f"python -m exoleg.population: {e}", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
