"""exoleg.animate: the drawing of `exoleg animate` (scripts/animate_leg.py) from Python
(docs/python.md).

The frame count is read back from the written GIF by Pillow in Debian's interpreter (the one
that draws), and checked against the issue's rule (one frame every 1/fps s of the run, both
ends included): a 2 s run at 20 fps has 41 frames, each at least 640 x 480 pixels.
"""

from __future__ import annotations

import pathlib
import subprocess

import pytest

import exoleg

DEBIAN_PYTHON = "/usr/bin/python3"

COUNT_FRAMES = (
    "import sys; from PIL import Image; im = Image.open(sys.argv[1]); "
    "print(getattr(im, 'n_frames', 1), im.size[0], im.size[1])"
)


def gif_frames(path: pathlib.Path):
    p = subprocess.run(
        [DEBIAN_PYTHON, "-c", COUNT_FRAMES, str(path)], capture_output=True, text=True, check=True
    )
    n, w, h = (int(v) for v in p.stdout.split())
    return n, w, h


def test_animate_a_simulation_and_a_csv(tmp_path: pathlib.Path):
    leg = exoleg.LegModel(height=1.75, mass=70.0)
    sim = exoleg.simulate(leg, t_end=2.0, dt_out=0.01, integrator="rk4")
    gif = tmp_path / "sim.gif"
    frames = exoleg.animate(leg, sim, gif, fps=20, python=DEBIAN_PYTHON)
    n, w, h = gif_frames(gif)
    assert frames == n == 41  # 2 s * 20 frames/s + the frame at t = 0
    assert w >= 640 and h >= 480
    # The same run as a CSV path, at another rate.
    csv = tmp_path / "sim.csv"
    sim.to_csv(csv)
    gif2 = tmp_path / "csv.gif"
    assert exoleg.animate(leg, csv, gif2, fps=10, python=DEBIAN_PYTHON) == 21
    assert gif_frames(gif2)[0] == 21
    # Drawn in this interpreter (it has matplotlib and Pillow: the package's dependencies).
    gif3 = tmp_path / "here.gif"
    assert exoleg.animate(leg, sim, gif3, fps=5) == 11
    assert gif_frames(gif3)[0] == 11


def test_animate_a_control_session_with_its_reference(tmp_path: pathlib.Path):
    leg = exoleg.LegModel(height=1.75, mass=70.0)
    s = exoleg.control(leg, "pd-gravity", t_end=1.0)
    gif = tmp_path / "session.gif"
    assert exoleg.animate(leg, s, gif, fps=10, python=DEBIAN_PYTHON) == 11
    assert gif_frames(gif)[0] == 11


def test_animate_bad_input_leaves_no_file(tmp_path: pathlib.Path):
    leg = exoleg.LegModel(height=1.75, mass=70.0)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,omega1\n0,0\n0.1,0\n")
    out = tmp_path / "out.gif"
    with pytest.raises(ValueError, match="theta1"):
        exoleg.animate(leg, bad, out, python=DEBIAN_PYTHON)
    assert not out.exists()
    good = tmp_path / "good.csv"
    exoleg.simulate(leg, t_end=0.2, dt_out=0.05, integrator="rk4").to_csv(good)
    with pytest.raises(ValueError, match=r"fps: 0 is out of range"):
        exoleg.animate(leg, good, out, fps=0, python=DEBIAN_PYTHON)
    with pytest.raises(ValueError, match=r"\.gif or \.mp4"):
        exoleg.animate(leg, good, tmp_path / "out.png", python=DEBIAN_PYTHON)
    with pytest.raises(TypeError, match="run"):
        exoleg.animate(leg, 42, out)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.csv", "good.csv"]


def test_animate_the_three_link_leg(tmp_path: pathlib.Path):
    leg3 = exoleg.LegModel(height=1.75, mass=70.0, links=3)
    sim = exoleg.simulate(leg3, state=[-1.2, 0, 0.3, 0, 0, 0], t_end=1.0, dt_out=0.01,
                          integrator="rk4")
    gif = tmp_path / "sim3.gif"
    assert exoleg.animate(leg3, sim, gif, fps=10, python=DEBIAN_PYTHON) == 11
    assert gif_frames(gif)[0] == 11
    session = exoleg.control(leg3, "pd-gravity", reference="gait", t_end=1.0)
    gif2 = tmp_path / "gait3.gif"
    assert exoleg.animate(leg3, session, gif2, fps=5) == 6
    assert gif_frames(gif2)[0] == 6
    csv = tmp_path / "sim3.csv"
    sim.to_csv(csv)
    assert exoleg.animate(leg3, csv, tmp_path / "csv3.gif", fps=5, python=DEBIAN_PYTHON) == 6
    # A run of the other leg: a clear error, no file.
    leg2 = exoleg.LegModel(height=1.75, mass=70.0)
    sim2 = exoleg.simulate(leg2, t_end=0.2, dt_out=0.05, integrator="rk4")
    with pytest.raises(ValueError, match="joints"):
        exoleg.animate(leg3, sim2, tmp_path / "x.gif")
    with pytest.raises(ValueError, match="joints"):
        exoleg.animate(leg2, sim, tmp_path / "y.gif")
    two = tmp_path / "two.csv"
    sim2.to_csv(two)
    with pytest.raises(ValueError, match="theta3"):
        exoleg.animate(leg3, two, tmp_path / "z.gif")
    assert not any(p.name in ("x.gif", "y.gif", "z.gif") for p in tmp_path.iterdir())
