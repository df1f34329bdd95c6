#!/usr/bin/python3
"""`exoleg animate` end to end (Debian's python3-pil reads the GIFs):

  - a 2-s `exoleg simulate` run at 20 frames/s gives a GIF of 41 frames, each at least
    640 x 480 pixels, 50 ms apart; a 1-s `exoleg control` run (with ref_theta1,ref_theta2, the
    ghost) at 10 frames/s gives 11 frames; the frames differ (the leg moves); the same for
    the 3-link leg (--links 3: a release and a gait session);
  - bad input (no angle columns, a time column that does not increase, an unwritable or
    unsupported output, a missing input, an fps out of range, an MP4 without ffmpeg) gets exit
    status 2, one line on stderr, nothing on stdout, and no file (no temporary file either).

Usage: check_animate.py EXOLEG WORKDIR
"""
import os
import shutil
import sys

from PIL import Image, ImageChops

from cli_checks import Checks, run

SUBJECT = ["--height", "1.90", "--mass", "90"]
check = Checks("check_animate")


def gif_frames(path):
    im = Image.open(path)
    frames, durations = [], []
    for k in range(im.n_frames):
        im.seek(k)
        frames.append(im.convert("RGB"))
        durations.append(im.info.get("duration"))
    return im.format, frames, durations


def check_gif(exe, work, name, run_args, fps, want_frames, links=()):
    csv = os.path.join(work, name + ".csv")
    r = run(exe, *run_args, "--output", csv)
    check(r.returncode == 0, f"{name}: the run failed: {r.stderr}")
    gif = os.path.join(work, name + ".gif")
    a = run(exe, "animate", "--input", csv, *SUBJECT, *links, "--output", gif, "--fps",
            str(fps))
    check(a.returncode == 0 and a.stderr == "", f"{name}: animate exit {a.returncode}: {a.stderr}")
    check(f"{want_frames} frames" in a.stdout, f"{name}: animate said {a.stdout!r}")
    fmt, frames, durations = gif_frames(gif)
    check(fmt == "GIF", f"{name}: {fmt}, not a GIF")
    check(len(frames) == want_frames, f"{name}: {len(frames)} frames, expected {want_frames}")
    w, h = frames[0].size
    check(w >= 640 and h >= 480, f"{name}: frames of {w} x {h} pixels")
    check(all(d == round(1000 / fps) for d in durations[:-1]),
          f"{name}: frame durations {set(durations)} ms, expected {1000 / fps:g}")
    check(ImageChops.difference(frames[0], frames[-1]).getbbox() is not None,
          f"{name}: the first and last frames are the same")


def check_rejected(exe, work):
    good = os.path.join(work, "sim.csv")
    noangles = os.path.join(work, "noangles.csv")
    with open(noangles, "w") as f:
        f.write("t,theta1,omega1,omega2\n0,0,0,0\n0.1,0,0,0\n")
    backwards = os.path.join(work, "backwards.csv")
    with open(backwards, "w") as f:
        f.write("t,theta1,omega1,theta2,omega2\n0,0,0,0,0\n0.2,0,0,0,0\n0.1,0,0,0,0\n")
    notnum = os.path.join(work, "notnum.csv")
    with open(notnum, "w") as f:
        f.write("t,theta1,theta2\n0,0,0\n0.1,abc,0\n")
    out = os.path.join(work, "bad.gif")
    cases = [
        ["--input", noangles, "--output", out],
        ["--input", backwards, "--output", out],
        ["--input", notnum, "--output", out],
        ["--input", os.path.join(work, "missing.csv"), "--output", out],
        ["--input", good, "--output", os.path.join(work, "no-such-dir", "leg.gif")],
        ["--input", good, "--output", os.path.join(work, "leg.png")],
        ["--input", good, "--output", work + "/"],
        ["--input", good, "--output", out, "--fps", "0"],
        ["--input", good, "--output", out, "--fps", "abc"],
        ["--input", good, "--output", out, "--links", "3"],  # a 2-link run: no theta3
        ["--input", good, "--output", out, "--links", "4"],
    ]
    if shutil.which("ffmpeg") is None:
        cases.append(["--input", good, "--output", os.path.join(work, "leg.mp4")])
    for args in cases:
        r = run(exe, "animate", *SUBJECT, *args)
        check.rejected(r, f"animate {' '.join(args)}")
    for f in ("bad.gif", "leg.png", "leg.mp4", "no-such-dir"):
        check(not os.path.exists(os.path.join(work, f)), f"a rejected animate left {f}")
    check.no_temporary_files(work)


def main(argv):
    exe, work = argv[1], argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    check_gif(exe, work, "sim", ["simulate", *SUBJECT, "--t-end", "2", "--dt-out", "0.01"], 20,
              41)
    check_gif(exe, work, "control",
              ["control", *SUBJECT, "--controller", "pd-gravity", "--t-end", "1"], 10, 11)
    with open(os.path.join(work, "control.csv")) as f:
        check("ref_theta1" in f.readline(), "the control CSV has no reference (no ghost tested)")
    # The 3-link leg: a release from the hip and a gait session (the ghost: ref_theta1..3).
    links3 = ("--links", "3")
    check_gif(exe, work, "sim3",
              ["simulate", *SUBJECT, *links3, "--state", "-1.2,0,0.3,0,0,0", "--t-end", "1",
               "--dt-out", "0.01"], 10, 11, links3)
    check_gif(exe, work, "gait3",
              ["control", *SUBJECT, *links3, "--controller", "pd-gravity", "--reference", "gait",
               "--t-end", "1"], 10, 11, links3)
    with open(os.path.join(work, "gait3.csv")) as f:
        check("ref_theta3" in f.readline(), "the 3-link control CSV has no ref_theta3")
    check_rejected(exe, work)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
