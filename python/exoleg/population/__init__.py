"""Population studies with exoleg (docs/python.md, "The population study").

- sample_subjects(n, seed): adults' height, mass and sex drawn from the summary statistics of
  a published anthropometric survey (SURVEY below; the source, its numbers and the model of
  the draw are in docs/python.md).
- sweep(task, subjects, executor=None): maps a task over chunks of subjects with any
  concurrent.futures.Executor (serial by default, a ProcessPoolExecutor, or Dask's
  distributed.Client(...).get_executor()); the results are the same, bit for bit, whatever
  the executor and the chunking, because every subject's result depends on that subject only
  and the chunks are put back in order.
- KneeExtension: the seated knee extension of ``python -m exoleg.population knee-extension``
  (peak knee and ankle torques by inverse dynamics, vectorised in C++ over all subjects and
  samples).
- Gait: a stride of normal walking on the 3-link leg of ``python -m exoleg.population gait``
  (peak hip, knee and ankle torques, the same way).
"""

from __future__ import annotations

import concurrent.futures as cf
import math
from typing import Any, Callable, Dict, Iterable, Mapping, Optional, Sequence

import numpy as np

from .. import _core
from .._api import LegModel

__all__ = ["SURVEY", "sample_subjects", "sweep", "KneeExtension", "Gait", "Subjects"]

#: Summary statistics of the 2012 Anthropometric Survey of U.S. Army Personnel (ANSUR II):
#: C. C. Gordon, C. L. Blackwell, B. Bradtmiller et al., "2012 Anthropometric Survey of U.S.
#: Army Personnel: Methods and Summary Statistics", Technical Report NATICK/TR-15/007, U.S. Army
#: Natick Soldier RD&E Center, December 2014 (DTIC ADA611869; public release), the statistics
#: pages of STATURE and WEIGHT: 4082 men, 1986 women; stature [m] and body weight [kg] by sex,
#: mean and standard deviation. The four means and four SDs were checked against the
#: transcription of those pages in github.com/scottcampbelldata/margoengine,
#: packages/rigging/src/anatomy-data-ansur2.ts (commit 9047b04), which gives stature
#: 162.85/6.42 cm (F), 175.62/6.86 cm (M) and weight 67.76/10.98 kg (F), 85.52/14.22 kg (M).
#: The correlations are those of stature and ln(weight) (what the draw uses) in the survey's
#: public data, the files "ANSUR II MALE Public.csv" (4082 men) and "ANSUR II FEMALE
#: Public.csv" (1986 women) of the Penn State OPEN Design Lab (openlab.psu.edu/ansur2), computed
#: from a copy in github.com/coleharlow12/ANSURDataAnalysis (commit c313806): men 0.4706, women
#: 0.5388 (of stature and weight themselves: 0.4689, 0.5335). The same files give every mean
#: and SD above to the digits shown (stature [mm] / 1000, weightkg [0.1 kg] / 10).
SURVEY: Dict[str, Dict[str, float]] = {
    "M": {
        "share": 0.5,
        "height_mean": 1.7562,
        "height_sd": 0.0686,
        "mass_mean": 85.52,
        "mass_sd": 14.22,
        "correlation": 0.471,
    },
    "F": {
        "share": 0.5,
        "height_mean": 1.6285,
        "height_sd": 0.0642,
        "mass_mean": 67.76,
        "mass_sd": 10.98,
        "correlation": 0.539,
    },
}

#: Subjects: a dict of equal-length NumPy arrays "height" [m], "mass" [kg], "sex" ("M"/"F").
Subjects = Dict[str, np.ndarray]


def sample_subjects(
    n: int, seed: int = 0, survey: Optional[Mapping[str, Mapping[str, float]]] = None
) -> Subjects:
    """n adults drawn from the survey (default SURVEY), reproducibly from `seed`.

    Sex by the survey's shares; per sex, (height, ln mass) bivariate normal: height normal with
    the survey's mean and SD, mass log-normal with the survey's mean and SD (ln-space
    parameters by moment matching: s^2 = ln(1 + (sd/mean)^2), m = ln(mean) - s^2/2), their
    correlation the survey's stature-weight correlation. Draws outside the model's valid range
    (height 0.5-2.5 m, mass 5-300 kg) are drawn again. Returns {"height" [m], "mass" [kg],
    "sex"}.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1 or n > 100_000_000:
        raise ValueError(f"n = {n!r} is out of range; allowed: an integer in [1, 100000000]")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed = {seed!r} is out of range; allowed: an integer >= 0")
    survey = SURVEY if survey is None else survey
    h_min, h_max, m_min, m_max = _core.subject_range()
    rng = np.random.Generator(np.random.PCG64(int(seed)))
    sexes = sorted(survey)
    shares = np.array([survey[s]["share"] for s in sexes], dtype=np.float64)
    sex_index = rng.choice(len(sexes), size=int(n), p=shares / shares.sum())
    height = np.empty(int(n))
    mass = np.empty(int(n))
    for i, s in enumerate(sexes):
        p = survey[s]
        idx = np.flatnonzero(sex_index == i)
        s2 = math.log1p((p["mass_sd"] / p["mass_mean"]) ** 2)
        mean = np.array([p["height_mean"], math.log(p["mass_mean"]) - s2 / 2])
        sd = np.array([p["height_sd"], math.sqrt(s2)])
        rho = p["correlation"]
        cov = np.array([[sd[0] ** 2, rho * sd[0] * sd[1]], [rho * sd[0] * sd[1], sd[1] ** 2]])
        todo = idx
        while todo.size:
            z = rng.multivariate_normal(mean, cov, size=todo.size, method="cholesky")
            h, m = z[:, 0], np.exp(z[:, 1])
            ok = (h >= h_min) & (h <= h_max) & (m >= m_min) & (m <= m_max)
            height[todo[ok]] = h[ok]
            mass[todo[ok]] = m[ok]
            todo = todo[~ok]
    return {"height": height, "mass": mass, "sex": np.array(sexes, dtype="<U1")[sex_index]}


def _chunks(subjects: Subjects, chunk_size: int) -> list:
    n = len(subjects["height"])
    return [
        {k: np.asarray(v)[i : i + chunk_size] for k, v in subjects.items()}
        for i in range(0, n, chunk_size)
    ]


def sweep(
    task: Callable[[Subjects], Mapping[str, np.ndarray]],
    subjects: Subjects,
    executor: Optional[cf.Executor] = None,
    *,
    chunk_size: int = 10_000,
    progress: Optional[Callable[[int], Any]] = None,
) -> Dict[str, np.ndarray]:
    """Maps `task` over chunks of `subjects` and joins the results in order.

    task(chunk) -> dict of arrays with one entry per subject of the chunk (a picklable callable
    for a process pool or Dask: a module-level function or an object such as KneeExtension).
    executor: any concurrent.futures.Executor (None: in this process, one chunk after the
    other), e.g. ProcessPoolExecutor(2) or distributed.Client(...).get_executor().
    progress(k): called with the number of subjects of each chunk as it completes (e.g. a
    tqdm bar's update). The result does not depend on the executor or on chunk_size.
    """
    if (
        isinstance(chunk_size, bool)
        or not isinstance(chunk_size, (int, np.integer))
        or chunk_size < 1
    ):
        raise ValueError(f"chunk_size = {chunk_size!r} is out of range; allowed: an integer >= 1")
    lengths = {k: len(v) for k, v in subjects.items()}
    if len(set(lengths.values())) != 1 or "height" not in lengths:
        raise ValueError(
            f"subjects: expected equal-length arrays including 'height', got {lengths}"
        )
    parts = _chunks(subjects, int(chunk_size))
    if executor is None:
        results = []
        for p in parts:
            results.append(task(p))
            if progress is not None:
                progress(len(p["height"]))
    else:
        futures = [executor.submit(task, p) for p in parts]
        if progress is not None:
            sizes = {f: len(p["height"]) for f, p in zip(futures, parts)}
            for f in cf.as_completed(futures):
                progress(sizes[f])
        results = [f.result() for f in futures]
    if not results:
        return {}
    return {k: np.concatenate([np.asarray(r[k]) for r in results]) for k in results[0]}


class KneeExtension:
    """A seated knee extension (thigh horizontal): from the hanging rest theta1 = -90 deg to
    full extension theta1 = 0 and back, each way the library's minimum-jerk move of
    `duration` seconds (Flash & Hogan 1985), the ankle held at neutral theta2 = 90 deg, torques
    by inverse dynamics at `samples_per_second` (the samples include t = 0, duration and
    2 duration). Calling it on subjects gives {"peak_tau1", "peak_tau2" [N m], "feasible"}:
    feasible when both peaks are within the torque limit.

    model_options: the LegModel keyword overrides (exo_mass_shank, exo_mass_foot, friction,
    gravity, torque_limit) shared by every subject.
    """

    #: The joints of the results' peak_tau1, peak_tau2.
    joints = ("knee", "ankle")

    def __init__(
        self, duration: float = 2.0, samples_per_second: int = 100, **model_options: Any
    ) -> None:
        if not (
            isinstance(duration, (int, float))
            and math.isfinite(duration)
            and 0.01 <= duration <= 100
        ):
            raise ValueError(f"duration = {duration!r} is out of range; allowed: [0.01, 100] s")
        if (
            isinstance(samples_per_second, bool)
            or not isinstance(samples_per_second, int)
            or not 1 <= samples_per_second <= 100_000
        ):
            raise ValueError(
                f"samples_per_second = {samples_per_second!r} is out of range; "
                "allowed: an integer in [1, 100000]"
            )
        self.duration = float(duration)
        self.samples_per_second = samples_per_second
        self.model_options = dict(model_options)
        like = self._like()  # validates the options once, here
        if like.links != 2:
            raise ValueError(
                "model_options: links=3: the knee-extension study sizes the 2-link leg's knee "
                "and ankle; the 3-link leg's study is Gait (python -m exoleg.population gait)"
            )
        self.torque_limit = tuple(float(v) for v in like.torque_limit)

    def _like(self) -> LegModel:
        # Height and mass of this model are not used: each subject brings its own.
        return LegModel(height=1.75, mass=70.0, **self.model_options)

    def motion(self) -> Dict[str, np.ndarray]:
        """t [s], q [rad], qd [rad/s], qdd [rad/s^2] of the motion, (n,) and (n, 2)."""
        steps = int(round(2 * self.duration * self.samples_per_second))
        t = np.linspace(0.0, 2 * self.duration, steps + 1)
        t[-1] = 2 * self.duration
        half = math.pi / 2
        up = _core.min_jerk([-half, half], [0.0, half], 0.0, self.duration, t)
        down = _core.min_jerk([0.0, half], [-half, half], self.duration, self.duration, t)
        first = (t <= self.duration)[:, None]
        q = np.where(first, up[0], down[0])
        qd = np.where(first, up[1], down[1])
        qdd = np.where(first, up[2], down[2])
        return {"t": t, "q": q, "qd": qd, "qdd": qdd}

    def __call__(self, subjects: Subjects) -> Dict[str, np.ndarray]:
        m = self.motion()
        h = np.ascontiguousarray(subjects["height"], dtype=np.float64)
        mass = np.ascontiguousarray(subjects["mass"], dtype=np.float64)
        peaks = _core.peak_torques(self._like()._model, h, mass, m["q"], m["qd"], m["qdd"])
        return {
            "peak_tau1": peaks[:, 0].copy(),
            "peak_tau2": peaks[:, 1].copy(),
            "feasible": _feasible(peaks, self.torque_limit),
        }


def _feasible(peaks: np.ndarray, limit: Sequence[float]) -> np.ndarray:
    """Whether each subject's peaks (n, joints) are all within the torque limit."""
    return np.all(peaks <= np.asarray(limit, dtype=np.float64)[None, :], axis=1)


class Gait:
    """One stride of normal walking on the 3-link leg (hip, knee, ankle; docs/control.md,
    "Three links: gait"): the library's gait reference (control::GaitReference: the mean
    curves of Schwartz et al. 2008, data/gait/) with the stride time `period` [s], the leg
    passive (the device moves it: the Lokomat case), torques by inverse dynamics at
    `samples_per_second` (the samples include t = 0 and t = period). Calling it on subjects
    gives {"peak_tau1", "peak_tau2", "peak_tau3" [N m] (hip, knee, ankle), "feasible"}:
    feasible when every peak is within the torque limit.

    model_options: the 3-link LegModel keyword overrides (exo_mass_thigh, exo_mass_shank,
    exo_mass_foot, friction, gravity, torque_limit: three values) shared by every subject.
    """

    #: The joints of the results' peak_tau1 .. peak_tau3.
    joints = ("hip", "knee", "ankle")

    def __init__(
        self, period: float = 1.1, samples_per_second: int = 200, **model_options: Any
    ) -> None:
        lo, hi = 0.5, 20.0  # control::kGaitMinPeriod, kGaitMaxPeriod
        if not (isinstance(period, (int, float)) and math.isfinite(period) and lo <= period <= hi):
            raise ValueError(f"period = {period!r} is out of range; allowed: [{lo}, {hi}] s")
        if (
            isinstance(samples_per_second, bool)
            or not isinstance(samples_per_second, int)
            or not 1 <= samples_per_second <= 100_000
        ):
            raise ValueError(
                f"samples_per_second = {samples_per_second!r} is out of range; "
                "allowed: an integer in [1, 100000]"
            )
        self.period = float(period)
        self.samples_per_second = samples_per_second
        self.model_options = dict(model_options)
        self.torque_limit = tuple(float(v) for v in self._like().torque_limit)

    def _like(self) -> LegModel:
        # Height and mass of this model are not used: each subject brings its own.
        return LegModel(height=1.75, mass=70.0, links=3, **self.model_options)

    def motion(self) -> Dict[str, np.ndarray]:
        """t [s], q [rad], qd [rad/s], qdd [rad/s^2] of the stride, (n,) and (n, 3)."""
        steps = max(1, int(round(self.period * self.samples_per_second)))
        t = np.linspace(0.0, self.period, steps + 1)
        q, qd, qdd = _core.gait_reference(self.period, t)
        return {"t": t, "q": q, "qd": qd, "qdd": qdd}

    def __call__(self, subjects: Subjects) -> Dict[str, np.ndarray]:
        m = self.motion()
        h = np.ascontiguousarray(subjects["height"], dtype=np.float64)
        mass = np.ascontiguousarray(subjects["mass"], dtype=np.float64)
        peaks = _core.peak_torques(self._like()._model, h, mass, m["q"], m["qd"], m["qdd"])
        out = {f"peak_tau{i + 1}": peaks[:, i].copy() for i in range(3)}
        out["feasible"] = _feasible(peaks, self.torque_limit)
        return out
