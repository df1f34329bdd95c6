"""exoleg.population: the survey draw, the sweep on every executor, the knee-extension study."""

from __future__ import annotations

import concurrent.futures as cf
import json
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import exoleg
from exoleg import population as pop


def test_sample_subjects_follows_the_survey():
    s = pop.sample_subjects(40_000, seed=5)
    again = pop.sample_subjects(40_000, seed=5)
    for k in ("height", "mass", "sex"):
        np.testing.assert_array_equal(s[k], again[k])
    assert not np.array_equal(s["height"], pop.sample_subjects(40_000, seed=6)["height"])
    for sex, p in pop.SURVEY.items():
        sel = s["sex"] == sex
        assert abs(sel.mean() - p["share"]) < 0.01
        h, m = s["height"][sel], s["mass"][sel]
        assert abs(h.mean() - p["height_mean"]) < 3 * p["height_sd"] / math.sqrt(sel.sum()) * 2
        assert abs(h.std() / p["height_sd"] - 1) < 0.03
        assert abs(m.mean() / p["mass_mean"] - 1) < 0.01
        assert abs(m.std() / p["mass_sd"] - 1) < 0.05
        assert abs(np.corrcoef(h, m)[0, 1] - p["correlation"]) < 0.03
        assert (m > 0).all() and np.median(m) < m.mean()  # log-normal: right-skewed
    h_min, h_max, m_min, m_max = exoleg._core.subject_range()
    assert s["height"].min() >= h_min and s["height"].max() <= h_max
    assert s["mass"].min() >= m_min and s["mass"].max() <= m_max


@pytest.mark.parametrize("bad", [0, -1, 2.5, True])
def test_sample_subjects_rejects_bad_n(bad):
    with pytest.raises(ValueError, match="n = "):
        pop.sample_subjects(bad, seed=0)


def test_knee_extension_physics():
    task = pop.KneeExtension()
    m = task.motion()
    t = m["t"]
    for end in (0.0, 2.0, 4.0):
        assert end in t  # the motion's end points are samples
    np.testing.assert_allclose(m["q"][0], [-math.pi / 2, math.pi / 2])
    np.testing.assert_allclose(m["q"][t == 2.0][0], [0.0, math.pi / 2])
    subjects = {
        "height": np.array([1.90, 1.60]),
        "mass": np.array([90.0, 55.0]),
        "sex": np.array(["M", "F"]),
    }
    r = task(subjects)
    for i in range(2):
        leg = exoleg.LegModel(height=subjects["height"][i], mass=subjects["mass"][i])
        tau = exoleg.inverse_dynamics(leg, m["q"], m["qd"], m["qdd"])
        np.testing.assert_allclose(
            [r["peak_tau1"][i], r["peak_tau2"][i]], np.abs(tau).max(axis=0), rtol=1e-12
        )
        # Holding the shank horizontal (theta1 = 0, foot at right angles) takes G1 = g1.
        g1 = leg.params().coefficients.g1
        assert r["peak_tau1"][i] >= g1 * (1 - 1e-12)
    # The numbers: ~19 N m for 1.90 m, 90 kg, beyond the 15 N m motor.
    assert 18 < r["peak_tau1"][0] < 21 and not r["feasible"][0]


def test_sweep_is_the_same_on_every_executor_and_chunking():
    subjects = pop.sample_subjects(3_000, seed=11)
    task = pop.KneeExtension(torque_limit=(12, 5))
    whole = task(subjects)
    serial = pop.sweep(task, subjects)
    small = pop.sweep(task, subjects, chunk_size=7)
    with cf.ProcessPoolExecutor(2) as ex:
        pool = pop.sweep(task, subjects, ex, chunk_size=500)
    with cf.ThreadPoolExecutor(2) as ex:
        threads = pop.sweep(task, subjects, ex, chunk_size=333)
    for other in (serial, small, pool, threads):
        assert set(other) == set(whole)
        for k in whole:
            np.testing.assert_array_equal(other[k], whole[k])
    seen = []
    pop.sweep(task, subjects, chunk_size=1000, progress=seen.append)
    assert seen == [1000, 1000, 1000]


def run_study(out: pathlib.Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "exoleg.population",
            "knee-extension",
            "--subjects",
            "4000",
            "--seed",
            "3",
            "--out",
            str(out),
            *extra,
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_study_serial_and_dask_write_identical_files(tmp_path):
    pytest.importorskip("distributed")
    a = run_study(tmp_path / "serial", "--quiet")
    b = run_study(
        tmp_path / "dask", "--executor", "dask", "--workers", "2", "--chunk-size", "900", "--quiet"
    )
    assert a.returncode == 0, a.stderr
    assert b.returncode == 0, b.stderr
    assert a.stdout == "" and a.stderr == ""
    for name in ("subjects.csv", "summary.json", "histogram.png"):
        assert (tmp_path / "serial" / name).read_bytes() == (
            tmp_path / "dask" / name
        ).read_bytes(), name
    summary = json.loads((tmp_path / "serial" / "summary.json").read_text())
    assert summary["subjects"] == 4000 and summary["torque_limit"] == [15.0, 15.0]
    assert set(summary["knee_torque_quantiles"]) == {"50", "90", "95", "99"}
    rows = (tmp_path / "serial" / "subjects.csv").read_text().splitlines()
    assert rows[0] == "height,mass,sex,peak_tau1,peak_tau2,feasible" and len(rows) == 4001
    fields = rows[1].split(",")
    assert fields[5] in ("true", "false") and float(repr(float(fields[0]))) == float(fields[0])
    feasible = np.array([r.rsplit(",", 1)[1] == "true" for r in rows[1:]])
    assert summary["feasible_fraction"] == feasible.mean()
    knee = np.array([float(r.split(",")[3]) for r in rows[1:]])
    assert summary["knee_torque_quantiles"]["95"] == float(np.quantile(knee, 0.95))
    assert (knee[feasible] <= 15).all() and (knee[~feasible] > 15).any()


def test_study_progress_bar_and_bad_input(tmp_path):
    p = run_study(tmp_path / "p", "--chunk-size", "1000")
    assert p.returncode == 0 and "subject" in p.stderr and p.stdout == ""
    for args, words in [
        (["--subjects", "0"], ["--subjects", "0", "allowed"]),
        (["--torque-limit", "15"], ["--torque-limit", "expected 2"]),
        (["--torque-limit", "15,-3"], ["torque", "-3", "allowed"]),
        (["--executor", "mpi"], ["--executor", "mpi"]),
    ]:
        base = ["--subjects", "10", "--seed", "1", "--out", str(tmp_path / "bad")]
        r = subprocess.run(
            [sys.executable, "-m", "exoleg.population", "knee-extension", *base, *args],
            capture_output=True,
            text=True,
        )
        assert r.returncode == 2, (args, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1 and r.stdout == ""
        for w in words:
            assert w in r.stderr, (w, r.stderr)
    assert not (tmp_path / "bad").exists() or not any((tmp_path / "bad").iterdir())


def test_gait_physics():
    """The gait study's peaks are exoleg.inverse_dynamics' along the stride (the batched C++
    loop against the package's own function), the reference is the control session's, and the
    hip needs the most torque."""
    task = pop.Gait(period=1.1)
    m = task.motion()
    assert m["t"][0] == 0.0 and m["t"][-1] == 1.1 and m["q"].shape == (len(m["t"]), 3)
    np.testing.assert_allclose(m["q"][0], m["q"][-1], atol=1e-12)  # one whole stride
    subjects = {
        "height": np.array([1.90, 1.60]),
        "mass": np.array([90.0, 55.0]),
        "sex": np.array(["M", "F"]),
    }
    r = task(subjects)
    for i in range(2):
        leg = exoleg.LegModel(height=subjects["height"][i], mass=subjects["mass"][i], links=3)
        tau = exoleg.inverse_dynamics(leg, m["q"], m["qd"], m["qdd"])
        peaks = [r["peak_tau1"][i], r["peak_tau2"][i], r["peak_tau3"][i]]
        np.testing.assert_allclose(peaks, np.abs(tau).max(axis=0), rtol=1e-12)
        assert peaks[0] > peaks[1] > peaks[2]
        assert not r["feasible"][i]  # 15 N m motors cannot walk a leg
    assert r["peak_tau1"][0] > r["peak_tau1"][1]  # the heavier subject needs more
    strong = pop.Gait(torque_limit=(300, 200, 100))(subjects)
    assert strong["feasible"].all()
    with pytest.raises(ValueError, match="period"):
        pop.Gait(period=0.1)


def test_gait_study_writes_three_joints(tmp_path):
    out = tmp_path / "gait"
    p = subprocess.run(
        [sys.executable, "-m", "exoleg.population", "gait", "--subjects", "500", "--seed", "2",
         "--torque-limit", "120,60,20", "--out", str(out), "--quiet"],
        capture_output=True, text=True, timeout=600,
    )
    assert p.returncode == 0, p.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["subjects"] == 500 and summary["torque_limit"] == [120.0, 60.0, 20.0]
    for joint in ("hip", "knee", "ankle"):
        assert set(summary[f"{joint}_torque_quantiles"]) == {"50", "90", "95", "99"}
    rows = (out / "subjects.csv").read_text().splitlines()
    assert rows[0] == "height,mass,sex,peak_tau1,peak_tau2,peak_tau3,feasible"
    assert len(rows) == 501 and (out / "histogram.png").stat().st_size > 1000
    bad = subprocess.run(
        [sys.executable, "-m", "exoleg.population", "gait", "--subjects", "5", "--seed", "1",
         "--torque-limit", "15,15", "--out", str(tmp_path / "bad")],
        capture_output=True, text=True,
    )
    assert bad.returncode == 2 and "expected 3" in bad.stderr and bad.stdout == ""
