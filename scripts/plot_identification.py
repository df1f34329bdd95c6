#!/usr/bin/python3
"""The figure of `exoleg identify --plot` and `exoleg.identify(plot=...)`: the measured joint
torques of a log against those predicted by the identified parameters (and by the
anthropometric prior, when there is one), one joint a panel: knee above, ankle below (hip,
knee, ankle for a 3-link leg).

Usage (the CLI): plot_identification.py TORQUES.csv OUT.png, the CSV with the columns
t,tau1,tau2,fit1,fit2,prior1,prior2 [s, N m] (prior NaN without a prior), or for three links
t,tau1,tau2,tau3,fit1,fit2,fit3,prior1,prior2,prior3. From Python: figure_png(t, tau, fit,
prior) returns the PNG's bytes (matplotlib, Agg).
"""
import csv
import io
import math
import sys


def figure_png(t, tau, fit, prior=None):
    """The PNG of the figure: t (n,) [s], tau, fit, prior (n, 2) or (n, 3) [N m] (prior None
    or NaN: not drawn)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = ["knee", "ankle"] if len(tau[0]) == 2 else ["hip", "knee", "ankle"]
    fig, axes = plt.subplots(len(names), 1, sharex=True, figsize=(9, 3 * len(names)))
    for k, name in enumerate(names):
        ax = axes[k]
        ax.plot(t, [r[k] for r in tau], color="0.6", lw=0.6, label="measured")
        if prior is not None and not all(math.isnan(r[k]) for r in prior):
            ax.plot(t, [r[k] for r in prior], "--", color="tab:red", lw=1,
                    label="prior (anthropometric)")
        ax.plot(t, [r[k] for r in fit], color="tab:blue", lw=1, label="identified")
        ax.set_ylabel(name + " torque [N m]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("exoleg identify: measured and predicted joint torques")
    fig.tight_layout()
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=110)
    plt.close(fig)
    return out.getvalue()


def main(argv):
    with open(argv[0], newline="") as f:
        rows = list(csv.DictReader(f))
    t = [float(r["t"]) for r in rows]
    joints = 3 if rows and "tau3" in rows[0] else 2

    def columns(name):
        return [tuple(float(r[name + str(k)]) for k in range(1, joints + 1)) for r in rows]

    png = figure_png(t, columns("tau"), columns("fit"), columns("prior"))
    with open(argv[1], "wb") as f:
        f.write(png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
