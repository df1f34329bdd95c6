#!/usr/bin/python3
"""The leg of an `exoleg simulate` or `exoleg control` run in motion (`exoleg animate`).

A stick figure of thigh, shank and foot drawn to scale (the lengths come from the model, given
by the caller), in exoleg's plane (docs/model.md: knee at the origin, x to the right, y up;
theta1 the shank from +x, theta2 the foot relative to the shank); the reference pose as a faint
ghost when the CSV has ref_theta1,ref_theta2; the knee and ankle torques (tau1, tau2) as bars
scaled to the motor limits; the time. A run of the 3-link leg (its columns name theta3; docs/
model.md, "Three links": the hip at the origin, theta1 the thigh from +x, theta2 the shank
relative to the thigh, theta3 the foot relative to the shank) moves all three segments, with
three bars (hip, knee, ankle) and three limits. One frame every 1/fps s of the run (the angles
interpolated linearly between the CSV's rows), so a 2 s run at 20 fps has 41 frames.
GIF through matplotlib's PillowWriter (Debian: python3-matplotlib, python3-pil), MP4 through
ffmpeg when the output ends in .mp4.

Usage: animate_leg.py --data RUN.f64 --columns t,theta1,theta2[,theta3][,tau1,tau2[,tau3]]
                      [,ref_theta1,ref_theta2[,ref_theta3]] --rows N --output OUT.gif
                      --fps 25 --lengths Lt,L1,L2 [--torque-limit 15,15[,L3]]
                      [--thigh-angle 0] [--title TEXT]
The run's CSV is read and checked by the tool, once (io/animation_run.hpp: the columns,
finite numbers, t strictly increasing); this script is handed only the checked numbers, as
native doubles row after row (--data), and reads no CSV. Exit status 2 with one line on stderr
for a bad option (fps, lengths, limits, output name) or data that is not what the tool hands
over; the caller (exoleg animate) writes OUT atomically.
"""
import argparse
import math
import os
import stat
import sys

REQUIRED = ("t", "theta1", "theta2")
JOINT_NAMES = {2: ("knee", "ankle"), 3: ("hip", "knee", "ankle")}
# The figure size: 6.4 x 4.8 inches at 100 dpi is 640 x 480 pixels (the least the issue allows).
FIG_INCHES = (6.4, 4.8)
DPI = 100


class BadInput(Exception):
    """Input the user can fix: exit status 2."""


def numbers(text, what):
    try:
        vals = [float(x) for x in text.split(",")]
    except ValueError:
        raise BadInput(f"{what}: '{text}' is not a comma-separated list of numbers") from None
    if not all(math.isfinite(v) for v in vals):
        raise BadInput(f"{what}: '{text}' has a value that is not finite")
    return vals


# The columns the tool hands over (io/animation_run.hpp) and the most rows
# (kMaxAnimationRows): the largest data file this script reads is 10 x 8 x 1e6 bytes.
COLUMNS = ("t", "theta1", "theta2", "theta3", "tau1", "tau2", "tau3", "ref_theta1",
           "ref_theta2", "ref_theta3")
MAX_ROWS = 1000000


def read_run(path, names, rows):
    """The run exoleg animate read and checked (io/animation_run.hpp: finite numbers, t
    strictly increasing), as {name: numpy array}. `path` holds rows x len(names) native
    doubles, row after row. Only a regular file of exactly that size is read (opened without
    blocking, checked on the open file)."""
    import numpy as np
    if (not names or names[:3] != list(REQUIRED) or any(n not in COLUMNS for n in names)
            or not 1 <= rows <= MAX_ROWS):
        raise BadInput(f"--columns, --rows: '{','.join(names)}', {rows} is not what exoleg "
                       "animate hands over")
    size = rows * len(names) * 8
    if path == "-":  # the numbers on stdin (exoleg.animate from another interpreter)
        raw = sys.stdin.buffer.read(size + 1)
        if len(raw) != size:
            raise BadInput(f"--data: stdin holds {len(raw)} bytes, not {size}")
        table = np.frombuffer(raw, dtype=np.float64).reshape(rows, len(names))
        return {n: table[:, i] for i, n in enumerate(names)}
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
        with os.fdopen(fd, "rb") as f:
            st = os.fstat(f.fileno())
            if not stat.S_ISREG(st.st_mode):
                raise BadInput(f"--data: '{path}' is not a regular file")
            if st.st_size != size:
                raise BadInput(f"--data: '{path}' has {st.st_size} bytes, not {size}")
            raw = f.read(size + 1)
    except OSError as e:
        raise BadInput(f"--data: cannot read '{path}': {e.strerror or e}") from None
    if len(raw) != size:
        raise BadInput(f"--data: '{path}' changed while it was read")
    table = np.frombuffer(raw, dtype=np.float64).reshape(rows, len(names))
    return {n: table[:, i] for i, n in enumerate(names)}


def frame_times(t0, t1, fps):
    """t0, t0 + 1/fps, ... up to t1: floor((t1 - t0) fps) + 1 frames."""
    count = int(math.floor((t1 - t0) * fps + 1e-9)) + 1
    return [t0 + k / fps for k in range(count)]


def interp(ts, t, y):
    import numpy as np
    return np.interp(ts, t, y)


def joints_of(names):
    """3 when the run has theta3 (the 3-link leg), else 2."""
    return 3 if "theta3" in names else 2


def check(fps, lengths, limits, out, joints=2):
    """The drawing's options: fps in (0, 120], 3 positive lengths, `joints` positive limits
    (2: knee, ankle; 3: hip, knee, ankle), an output ending in .gif or .mp4 (returned: "gif" or
    "mp4"). BadInput otherwise."""
    if not (math.isfinite(fps) and 0 < fps <= 120):
        raise BadInput(f"--fps: {fps:g} is out of range; allowed: (0, 120] frames per second")
    if len(lengths) != 3 or min(lengths) <= 0:
        raise BadInput(f"--lengths: expected 3 positive lengths thigh,shank,foot [m], got "
                       f"'{','.join(map(str, lengths))}'")
    if len(limits) != joints or min(limits) <= 0:
        raise BadInput(f"--torque-limit: expected {joints} positive limits "
                       f"{','.join(JOINT_NAMES[joints])} [N m], got "
                       f"'{','.join(map(str, limits))}'")
    kind = "mp4" if out.lower().endswith(".mp4") else "gif" if out.lower().endswith(".gif") else ""
    if not kind:
        raise BadInput(f"--output: '{out}' must end in .gif or .mp4")
    return kind


def animate(args):
    lengths = numbers(args.lengths, "--lengths")
    limits = numbers(args.torque_limit, "--torque-limit")
    names = args.columns.split(",")
    check(args.fps, lengths, limits, args.output, joints_of(names))
    run = read_run(args.data, names, args.rows)
    return draw(run, args.output, args.fps, lengths, limits, args.thigh_angle, args.title)


def draw(run, out, fps, lengths, limits, thigh_angle=0.0, title=""):
    """Draws the run ({name: array}: t, theta1, theta2 [s, rad], tau1, tau2 [N m] and
    ref_theta1, ref_theta2 [rad] when present, and theta3, tau3, ref_theta3 for the 3-link
    leg; checked: finite, t strictly increasing) into `out` (.gif or .mp4) and returns the
    number of frames. The options as check() wants them.
    """
    joints = joints_of(run)
    kind = check(fps, lengths, limits, out, joints)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation
    import numpy as np

    if kind == "mp4" and not animation.FFMpegWriter.isAvailable():
        raise BadInput("--output: an MP4 needs ffmpeg, which is not installed (apt-get install "
                       "ffmpeg); write a .gif instead")
    lt, l1, l2 = lengths
    t = np.asarray(run["t"])
    ts = np.asarray(frame_times(t[0], t[-1], fps))
    js = range(1, joints + 1)
    th = [interp(ts, t, run[f"theta{j}"]) for j in js]
    has_tau = all(f"tau{j}" in run for j in js)
    tau = [interp(ts, t, run[f"tau{j}"]) for j in js] if has_tau else None
    has_ref = all(f"ref_theta{j}" in run for j in js)
    ref = [interp(ts, t, run[f"ref_theta{j}"]) for j in js] if has_ref else None

    def pose(*a):
        """Hip, knee, ankle and toe (x, y) [m] for the angles [rad] (docs/model.md eq. 6; for
        3 links the hip at the origin and the thigh at the absolute angle a[0])."""
        if joints == 3:
            hip = (0.0, 0.0)
            knee = (lt * math.cos(a[0]), lt * math.sin(a[0]))
            a1, a2 = a[0] + a[1], a[0] + a[1] + a[2]
        else:
            hip = (-lt * math.cos(thigh_angle), -lt * math.sin(thigh_angle))
            knee = (0.0, 0.0)
            a1, a2 = a[0], a[0] + a[1]
        ankle = (knee[0] + l1 * math.cos(a1), knee[1] + l1 * math.sin(a1))
        toe = (ankle[0] + l2 * math.cos(a2), ankle[1] + l2 * math.sin(a2))
        return [hip[0], knee[0], ankle[0], toe[0]], [hip[1], knee[1], ankle[1], toe[1]]

    fig = plt.figure(figsize=FIG_INCHES, dpi=DPI)
    grid = fig.add_gridspec(1, 2, width_ratios=(3, 1), wspace=0.3)
    ax = fig.add_subplot(grid[0])
    reach = 1.08 * (lt + l1 + l2 if joints == 3 else max(lt, l1 + l2))
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)
    if title:
        ax.set_title(title, fontsize=10)
    ghost = None
    if has_ref:
        # Wide and translucent, above the leg: visible also where the leg tracks it closely.
        (ghost,) = ax.plot([], [], "-o", color="0.3", alpha=0.25, lw=14, ms=14, zorder=3,
                           solid_capstyle="round", label="reference")
    (thigh,) = ax.plot([], [], "-", color="0.45", lw=8, solid_capstyle="round", label="thigh")
    (leg,) = ax.plot([], [], "-o", color="tab:blue", lw=6, ms=7, solid_capstyle="round",
                     label="shank, foot")
    clock = ax.text(0.02, 0.96, "", transform=ax.transAxes, va="top", family="monospace")
    ax.legend(loc="lower right", fontsize=8)

    bars_ax = fig.add_subplot(grid[1])
    scale = max(limits)
    if has_tau:
        scale = max([scale] + [float(np.max(np.abs(x))) for x in tau])
    bars_ax.set_ylim(-1.05 * scale, 1.05 * scale)
    bars_ax.set_xlim(-0.6, joints - 0.4)
    bars_ax.set_xticks(list(range(joints)),
                       [f"{n}\ntau{j + 1}" for j, n in enumerate(JOINT_NAMES[joints])])
    if joints == 3:
        bars_ax.tick_params(axis="x", labelsize=8)
    bars_ax.set_ylabel("torque [N m]")
    bars_ax.axhline(0, color="k", lw=0.8)
    for x, lim in enumerate(limits):
        bars_ax.hlines([-lim, lim], x - 0.4, x + 0.4, colors="tab:red", linestyles="dashed", lw=1)
    bars = bars_ax.bar(list(range(joints)), [0] * joints, width=0.6,
                       color=["tab:blue", "tab:orange", "tab:green"][:joints])
    if not has_tau:
        bars_ax.set_title("no torque columns", fontsize=8)

    writer = (animation.FFMpegWriter(fps=fps) if kind == "mp4"
              else animation.PillowWriter(fps=fps))
    with writer.saving(fig, out, DPI):
        for k, tk in enumerate(ts):
            xs, ys = pose(*(x[k] for x in th))
            thigh.set_data(xs[:2], ys[:2])
            leg.set_data(xs[1:], ys[1:])
            if ghost is not None:
                gx, gy = pose(*(x[k] for x in ref))
                ghost.set_data(gx[3 - joints:], gy[3 - joints:])
            if has_tau:
                for j in range(joints):
                    bars[j].set_height(tau[j][k])
            clock.set_text(f"t = {tk:6.2f} s")
            writer.grab_frame()
    plt.close(fig)
    return len(ts)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--data", required=True,
                   help="the checked run: native doubles in this file, or on stdin for -")
    p.add_argument("--columns", required=True, help="its columns, comma-separated")
    p.add_argument("--rows", type=int, required=True, help="its rows")
    p.add_argument("--output", required=True)
    p.add_argument("--fps", type=float, default=25.0)
    p.add_argument("--lengths", required=True, help="thigh,shank,foot [m]")
    p.add_argument("--torque-limit", default="15,15",
                   help="knee,ankle [N m] (hip,knee,ankle for a run with theta3)")
    p.add_argument("--thigh-angle", type=float, default=0.0,
                   help="hip-to-knee direction from +x [rad] (0: seated, thigh horizontal)")
    p.add_argument("--title", default="")
    args = p.parse_args(argv)
    try:
        frames = animate(args)
    except BadInput as e:
        print(e, file=sys.stderr)
        return 2
    print(f"animate_leg: {frames} frames -> {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
