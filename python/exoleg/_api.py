"""The Python API of exoleg (docs/python.md): the C++ library's names, NumPy in and out.

Every argument is validated by the code the ``exoleg`` command-line tool runs (its parsers and
the library's ``Error`` vocabulary, in the extension ``exoleg._core``): bad input raises
``ValueError`` naming the argument, its value and the allowed range, with the CLI's message
and the argument written as in Python (``--t-end`` -> ``t_end``).

Conventions (docs/model.md): SI units, radians; ``theta1`` is the shank's absolute angle from
the horizontal, ``theta2`` the foot's angle relative to the shank; the leg hangs at rest at
``theta1 = -pi/2, theta2 = 0``. State ``[theta1, omega1, theta2, omega2]``, torque
``[tau1, tau2]`` (knee, ankle).
"""

from __future__ import annotations

import importlib.util
import io
import json
import os
import re
import shutil
import stat
import sys
import tempfile
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core

ArrayLike = Union[float, Sequence[float], np.ndarray]

__all__ = [
    "LegModel",
    "Simulation",
    "ControlSession",
    "forward_dynamics",
    "inverse_dynamics",
    "mass_matrix",
    "coriolis",
    "gravity",
    "friction",
    "kinetic_energy",
    "potential_energy",
    "total_energy",
    "state_derivative",
    "simulate",
    "linearize",
    "equilibria",
    "control",
    "export_urdf",
    "export_mjcf",
    "animate",
    "Excitation",
    "excite",
    "identify",
    "INTEGRATORS",
]

#: The integrators of simulate() in this build (the CLI's list).
INTEGRATORS: Tuple[str, ...] = tuple(n.strip() for n in _core.integrator_names.split(","))


def _text(value: Any) -> str:
    """The CLI text of an argument: '' for None, floats by repr (exact round trip), vectors
    comma-separated. Anything that is not a number is passed on as its str(), so that the
    CLI's parser names it in its message."""
    if value is None:
        return ""
    if isinstance(value, str):
        return value
    if np.ndim(value) == 0:
        try:
            return repr(float(value))
        except (TypeError, ValueError):
            return str(value)
    return ",".join(_text(v) for v in np.asarray(value, dtype=object).ravel())


class LegModel:
    """The model of one subject's leg with the exoskeleton (C++ ``exoleg::LegModeld``).

    Args:
        height: body height H [m], 0.5 to 2.5.
        mass: body mass MT [kg], 5 to 300.
        exo_mass_shank: exoskeleton hardware on the shank [kg] (default 0.13).
        exo_mass_foot: exoskeleton hardware on the foot [kg] (default 0.70).
        friction: viscous friction (b1, b2) [N m s/rad] (default (0.3, 0.3)).
        gravity: gravitational acceleration g [m/s^2] (default 9.8).
        torque_limit: motor peak torque (knee, ankle) [N m] (default (15, 15)).

    The same options, defaults and checks as the CLI's ``--height``, ``--mass``,
    ``--exo-mass-shank``, ``--exo-mass-foot``, ``--friction``, ``--gravity``,
    ``--torque-limit``. Raises ValueError naming the argument, its value and the allowed range.
    """

    def __init__(
        self,
        height: float,
        mass: float,
        *,
        exo_mass_shank: Optional[float] = None,
        exo_mass_foot: Optional[float] = None,
        friction: Optional[Sequence[float]] = None,
        gravity: Optional[float] = None,
        torque_limit: Optional[Sequence[float]] = None,
    ) -> None:
        self._kwargs = dict(
            height=height,
            mass=mass,
            exo_mass_shank=exo_mass_shank,
            exo_mass_foot=exo_mass_foot,
            friction=friction,
            gravity=gravity,
            torque_limit=torque_limit,
        )
        self._model = _core.make_model(
            _text(height),
            _text(mass),
            _text(exo_mass_shank),
            _text(exo_mass_foot),
            _text(friction),
            _text(gravity),
            _text(torque_limit),
        )
        self._params: Optional[Dict[str, Any]] = None

    @property
    def cli_args(self) -> Tuple[str, ...]:
        """The options of the ``exoleg`` CLI that make the same model."""
        return tuple(self._model.args)

    def params(self) -> Dict[str, Any]:
        """Segment parameters and model coefficients: a dict with the keys and values of
        ``exoleg params --json`` (SI units: lengths [m], masses [kg], inertias [kg m^2],
        friction [N m s/rad], gravity [m/s^2], torque_limit [N m])."""
        if self._params is None:
            self._params = json.loads(_core.run_cli(["params", *self._model.args, "--json"])[0])
        return json.loads(json.dumps(self._params))  # a fresh copy for the caller

    @property
    def torque_limit(self) -> np.ndarray:
        """Motor peak torque (knee, ankle) [N m]."""
        return np.array(self.params()["torque_limit"], dtype=np.float64)

    def __getstate__(self) -> Dict[str, Any]:  # picklable (process pools, Dask)
        return self._kwargs

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self.__init__(**state)

    def __repr__(self) -> str:
        given = ", ".join(f"{k}={v!r}" for k, v in self._kwargs.items() if v is not None)
        return f"LegModel({given})"


def _rows(leg: LegModel, args: Sequence[Tuple[str, Any, int, str]]) -> Tuple[Tuple[int, ...], list]:
    """Validates and broadcasts (..., width) arrays: the common batch shape and each argument
    as a C-contiguous (n, width) float64 copy."""
    if not isinstance(leg, LegModel):
        raise TypeError(f"leg: expected an exoleg.LegModel, got {type(leg).__name__}")
    arrays = []
    for name, value, width, unit in args:
        try:
            a = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"{name}: expected numbers [{unit}], got {value!r}") from None
        if a.ndim == 0 or a.shape[-1] != width:
            raise ValueError(
                f"{name}: expected an array of shape (..., {width}) [{unit}], got shape {a.shape}"
            )
        bad = ~np.isfinite(a)
        if bad.any():
            index = tuple(int(i) for i in np.argwhere(bad)[0])
            raise ValueError(
                f"{name}{list(index)} = {a[index]!r} is not a finite number; "
                f"allowed: any finite value [{unit}]"
            )
        arrays.append(a)
    try:
        batch = np.broadcast_shapes(*(a.shape[:-1] for a in arrays))
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for (n, _, _, _), a in zip(args, arrays))
        raise ValueError(f"shapes do not broadcast: {shapes}") from None
    flat = [
        np.ascontiguousarray(np.broadcast_to(a, batch + (w,))).reshape(-1, w)
        for a, (_, _, w, _) in zip(arrays, args)
    ]
    return batch, flat


def _q(q: ArrayLike) -> Tuple[str, Any, int, str]:
    return ("q", q, 2, "rad")


def _qd(qd: ArrayLike) -> Tuple[str, Any, int, str]:
    return ("qd", qd, 2, "rad/s")


def forward_dynamics(leg: LegModel, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> np.ndarray:
    """Joint accelerations qdd = M(q)^-1 (tau - c(q, qd) - G(q) - B qd) [rad/s^2] (paper
    eq. 26-27). q [rad], qd [rad/s], tau [N m]: (..., 2) arrays, broadcast -> (..., 2)."""
    batch, (a, b, c) = _rows(leg, [_q(q), _qd(qd), ("tau", tau, 2, "N m")])
    return _core.forward_dynamics(leg._model, a, b, c).reshape(batch + (2,))


def inverse_dynamics(leg: LegModel, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> np.ndarray:
    """Joint torques tau = M(q) qdd + c(q, qd) + G(q) + B qd [N m] (paper eq. 18-19 with
    friction). q [rad], qd [rad/s], qdd [rad/s^2]: (..., 2), broadcast -> (..., 2)."""
    batch, (a, b, c) = _rows(leg, [_q(q), _qd(qd), ("qdd", qdd, 2, "rad/s^2")])
    return _core.inverse_dynamics(leg._model, a, b, c).reshape(batch + (2,))


def mass_matrix(leg: LegModel, q: ArrayLike) -> np.ndarray:
    """Mass matrix M(q) [kg m^2] (paper eq. 20): q (..., 2) [rad] -> (..., 2, 2)."""
    batch, (a,) = _rows(leg, [_q(q)])
    return _core.mass_matrix(leg._model, a).reshape(batch + (2, 2))


def coriolis(leg: LegModel, q: ArrayLike, qd: ArrayLike) -> np.ndarray:
    """Coriolis/centrifugal torque c(q, qd) = C(q, qd) qd [N m]: (..., 2)."""
    batch, (a, b) = _rows(leg, [_q(q), _qd(qd)])
    return _core.coriolis(leg._model, a, b).reshape(batch + (2,))


def gravity(leg: LegModel, q: ArrayLike) -> np.ndarray:
    """Gravity torque G(q) [N m] (paper eq. 20): q (..., 2) [rad] -> (..., 2)."""
    batch, (a,) = _rows(leg, [_q(q)])
    return _core.gravity(leg._model, a).reshape(batch + (2,))


def friction(leg: LegModel, qd: ArrayLike) -> np.ndarray:
    """Viscous friction torque B qd [N m]: qd (..., 2) [rad/s] -> (..., 2)."""
    batch, (a,) = _rows(leg, [_qd(qd)])
    return _core.friction(leg._model, a).reshape(batch + (2,))


def kinetic_energy(leg: LegModel, q: ArrayLike, qd: ArrayLike) -> np.ndarray:
    """Kinetic energy T = 1/2 qd' M(q) qd [J] (paper eq. 12-13): (...)."""
    batch, (a, b) = _rows(leg, [_q(q), _qd(qd)])
    return _core.kinetic_energy(leg._model, a, b).reshape(batch)


def potential_energy(leg: LegModel, q: ArrayLike) -> np.ndarray:
    """Potential energy V = g1 sin t1 + g2 sin(t1 + t2) [J] (paper eq. 14-15): (...)."""
    batch, (a,) = _rows(leg, [_q(q)])
    return _core.potential_energy(leg._model, a, a).reshape(batch)


def total_energy(leg: LegModel, q: ArrayLike, qd: ArrayLike) -> np.ndarray:
    """Total mechanical energy T + V [J]: q [rad], qd [rad/s] (..., 2) -> (...)."""
    batch, (a, b) = _rows(leg, [_q(q), _qd(qd)])
    return _core.total_energy(leg._model, a, b).reshape(batch)


def state_derivative(leg: LegModel, x: ArrayLike, tau: ArrayLike) -> np.ndarray:
    """State derivative xdot = f(x, tau) = [w1, qdd1, w2, qdd2] (paper eq. 21/27): x (..., 4)
    [rad, rad/s, rad, rad/s], tau (..., 2) [N m], broadcast -> (..., 4)."""
    batch, (a, b) = _rows(leg, [("x", x, 4, "rad, rad/s"), ("tau", tau, 2, "N m")])
    return _core.state_derivative(leg._model, a, b).reshape(batch + (4,))


class Simulation:
    """One run of simulate(): ``t`` (n,) [s], ``x`` (n, 4) [rad, rad/s], ``tau`` (n, 2)
    [N m], ``energy`` (n,) [J], ``stats`` (the integrator's statistics, the keys of
    ``exoleg simulate --stats``); ``to_csv(path)`` writes the CSV of ``exoleg simulate``."""

    def __init__(self, result: Any) -> None:
        self._result = result
        self.t: np.ndarray
        self.x: np.ndarray
        self.tau: np.ndarray
        self.energy: np.ndarray
        self.t, self.x, self.tau, self.energy = result.columns()
        self.stats: Dict[str, Any] = json.loads(result.stats_json)

    def to_csv(self, path: Union[str, os.PathLike]) -> None:
        """Writes t,theta1,omega1,theta2,omega2,tau1,tau2,energy as ``exoleg simulate
        --output`` does (atomically: a failed write leaves no file)."""
        self._result.to_csv(os.fspath(path))

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def __repr__(self) -> str:
        return f"Simulation({len(self)} samples, t_end={self.t[-1] if len(self) else 0!r})"


def simulate(
    leg: LegModel,
    state: ArrayLike = (0.0, 0.0, 0.0, 0.0),
    torque: ArrayLike = (0.0, 0.0),
    t_end: float = 10.0,
    dt_out: float = 0.001,
    integrator: Optional[str] = None,
    rk4_step: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    max_steps: Optional[int] = None,
    initial_step: Optional[float] = None,
    min_step: Optional[float] = None,
) -> Simulation:
    """Simulates the full nonlinear model, as ``exoleg simulate`` with the same defaults.

    Args:
        leg: the model.
        state: initial [theta1, omega1, theta2, omega2] [rad, rad/s] (default: the paper's
            release from the horizontal at rest).
        torque: constant [tau1, tau2] [N m] (default 0).
        t_end: end time [s] (default 10).
        dt_out: output step [s] (default 0.001).
        integrator: one of INTEGRATORS: "cvode-bdf" (the default when built with SUNDIALS),
            "cvode-adams", "rk4", "dopri5", "dop853" (adaptive Dormand-Prince), "taylor"
            (Taylor series; a constant torque only; docs/simulation.md).
        rk4_step: largest RK4 step [s]; rtol, atol: tolerances (CVODE, dopri5, dop853, taylor);
            max_steps: budget of internal steps (CVODE, taylor; dopri5/dop853: attempted steps);
            initial_step: first step [s] (0: estimated); min_step: dopri5/dop853's smallest
            step [s] (0: only the round-off limit). Default: the library's.

    The integration runs in C++ without the GIL. ValueError for bad input (named as the
    argument), RuntimeError when the integrator stops early.
    """
    if not isinstance(leg, LegModel):
        raise TypeError(f"leg: expected an exoleg.LegModel, got {type(leg).__name__}")
    if integrator is not None and not isinstance(integrator, str):
        raise ValueError(
            f"integrator: expected one of {', '.join(INTEGRATORS)}, got {integrator!r}"
        )
    r = _core.simulate(
        leg._model,
        _text(state),
        _text(torque),
        _text(t_end),
        _text(dt_out),
        integrator or "",
        _text(rk4_step),
        _text(rtol),
        _text(atol),
        _text(max_steps),
        _text(initial_step),
        _text(min_step),
    )
    return Simulation(r)


def _complex(values: Sequence[Dict[str, float]]) -> np.ndarray:
    return np.array([complex(v["re"], v["im"]) for v in values], dtype=np.complex128)


def linearize(
    leg: LegModel,
    state: Optional[ArrayLike] = None,
    torque: Optional[ArrayLike] = None,
    equilibrium_for: Optional[ArrayLike] = None,
    outputs: str = "angles",
    paper_style: bool = False,
    paper_m11: Optional[float] = None,
) -> Dict[str, Any]:
    """The state-space model at an operating point, as ``exoleg linearize --json``: a dict
    with its keys (state_order, input_order, operating_point {state, torque}, A, B, C, D,
    eigenvalues [1/s] (complex), controllability and observability {rank, singular_values}),
    the matrices and vectors as NumPy arrays.

    Args:
        state: operating [theta1, omega1, theta2, omega2] [rad, rad/s] (default: the
            hanging rest); torque: operating [tau1, tau2] [N m] (default 0).
        equilibrium_for: linearize at the stable static equilibrium for these torques [N m]
            (instead of state/torque).
        outputs: "angles" (the paper's C) or "full" (y = x).
        paper_style: the paper's approximation (eq. 24/31), for reproducing the paper only;
            paper_m11: its M11(0) [kg m^2].
    """
    argv = ["linearize", *leg._model.args, "--json", "--outputs", _text(outputs)]
    for option, value in (
        ("--state", state),
        ("--torque", torque),
        ("--equilibrium-for", equilibrium_for),
        ("--paper-m11", paper_m11),
    ):
        if value is not None:
            argv += [option, _text(value)]
    if paper_style:
        argv.append("--paper-style")
    j = json.loads(_core.run_cli(argv)[0])
    for key in ("A", "B", "C", "D"):
        j[key] = np.array(j[key], dtype=np.float64)
    j["operating_point"] = {
        k: np.array(v, dtype=np.float64) for k, v in j["operating_point"].items()
    }
    j["eigenvalues"] = _complex(j["eigenvalues"])
    for key in ("controllability", "observability"):
        j[key]["singular_values"] = np.array(j[key]["singular_values"], dtype=np.float64)
    return j


def equilibria(leg: LegModel, torque: ArrayLike) -> Dict[str, Any]:
    """Every static equilibrium G(q) = tau for constant torques [N m], as ``exoleg
    equilibria --json``: {torque, equilibria: [{angles [rad], stable, eigenvalues [1/s]}],
    max_ankle_torque [N m]}, vectors as NumPy arrays. ValueError beyond the torques that have
    an equilibrium."""
    j = json.loads(
        _core.run_cli(["equilibria", *leg._model.args, "--torque", _text(torque), "--json"])[0]
    )
    j["torque"] = np.array(j["torque"], dtype=np.float64)
    for e in j["equilibria"]:
        e["angles"] = np.array(e["angles"], dtype=np.float64)
        e["eigenvalues"] = _complex(e["eigenvalues"])
    return j


class ControlSession:
    """A closed-loop session of control(): one NumPy array per column of the ``exoleg
    control`` CSV (``t`` [s], ``theta1``, ``omega1``, ``theta2``, ``omega2`` [rad, rad/s],
    ``ref_theta1``, ``ref_theta2`` [rad], ``tau1``, ``tau2`` [N m], ``clipped``, ``fault``),
    ``columns`` (their names), ``summary`` (the text the CLI prints on stderr), ``to_csv``."""

    def __init__(self, csv: str, summary: str) -> None:
        self._csv = csv
        self.summary = summary
        header, _, body = csv.partition("\n")
        self.columns: Tuple[str, ...] = tuple(header.strip().split(","))
        data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2, dtype=np.float64)
        for i, name in enumerate(self.columns):
            setattr(self, name, np.ascontiguousarray(data[:, i]))

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.columns:
            raise KeyError(name)
        return getattr(self, name)

    def to_csv(self, path: Union[str, os.PathLike]) -> None:
        """Writes the CSV exactly as ``exoleg control --output`` does (atomically)."""
        _write_atomically(os.fspath(path), self._csv)

    def __repr__(self) -> str:
        return f"ControlSession({len(self.t)} samples, columns={self.columns})"


def _export(leg: LegModel, fmt: str, path: Optional[Union[str, os.PathLike]]) -> str:
    if not isinstance(leg, LegModel):
        raise TypeError(f"leg: expected an exoleg.LegModel, got {type(leg).__name__}")
    argv = ["export", *leg._model.args, "--format", fmt]
    text = _core.run_cli(argv)[0]
    if path is not None:
        # The CLI's writer puts the same text at `path` (docs/inputs.md, "Outputs": atomically;
        # a character device or FIFO written through; anything else that is not a regular file
        # refused, ValueError). Nothing is read back: the package reads no file
        # (docs/python.md).
        _core.run_cli([*argv, "--output", os.fspath(path)])
    return text


def export_urdf(leg: LegModel, path: Optional[Union[str, os.PathLike]] = None) -> str:
    """The leg as URDF (ROS, Gazebo, MoveIt, Pinocchio), as ``exoleg export --format urdf``
    (docs/export.md: the x-z plane with z up, joint positions theta1, theta2 [rad], masses
    [kg], lengths [m], inertias [kg m^2]). Returns the text; with `path`, also writes it there
    (atomically)."""
    return _export(leg, "urdf", path)


def export_mjcf(leg: LegModel, path: Optional[Union[str, os.PathLike]] = None) -> str:
    """The leg as MJCF (MuJoCo), as ``exoleg export --format mjcf`` (docs/export.md). Returns
    the text; with `path`, also writes it there (atomically)."""
    return _export(leg, "mjcf", path)


def _animation_python() -> str:
    """The interpreter that draws: this one when it has matplotlib and Pillow, else Debian's
    (``python3-matplotlib``, ``python3-pil``: scripts/setup-deps animate)."""
    if all(importlib.util.find_spec(m) is not None for m in ("matplotlib", "PIL")):
        return sys.executable
    return "/usr/bin/python3"


def animate(
    leg: LegModel,
    run: Union[str, os.PathLike, "Simulation", "ControlSession"],
    output: Union[str, os.PathLike],
    fps: float = 25.0,
    python: Optional[str] = None,
) -> int:
    """The run in motion, as ``exoleg animate`` (docs/simulation.md): the leg drawn to scale
    from `leg`, the reference pose as a ghost when the run has ``ref_theta1, ref_theta2``, the
    knee and ankle torques [N m] as bars, the time [s]; one frame every 1/fps s of the run.

    Args:
        leg: the model whose lengths [m] are drawn.
        run: a Simulation or ControlSession, or the path of an ``exoleg simulate`` /
            ``exoleg control`` CSV.
        output: ``.gif`` (matplotlib with Pillow) or ``.mp4`` (needs ffmpeg); written
            atomically.
        fps: frames per second of the run's time, (0, 120].
        python: the interpreter with matplotlib and Pillow (default: this one if it has them,
            else /usr/bin/python3).

    Returns the number of frames. ValueError for bad input (the CLI's one-line message),
    RuntimeError when drawing fails.
    """
    if not isinstance(leg, LegModel):
        raise TypeError(f"leg: expected an exoleg.LegModel, got {type(leg).__name__}")
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "animate_leg.py")
    with tempfile.TemporaryDirectory(prefix="exoleg-animate-") as tmp:
        if isinstance(run, (Simulation, ControlSession)):
            source = os.path.join(tmp, "run.csv")
            run.to_csv(source)
        elif isinstance(run, (str, os.PathLike)):
            source = os.fspath(run)
        else:
            raise TypeError(
                "run: expected a Simulation, a ControlSession or the path of a CSV, got "
                f"{type(run).__name__}"
            )
        argv = ["animate", *leg._model.args, "--input", source, "--output", os.fspath(output)]
        argv += ["--fps", _text(fps), "--python", python or _animation_python()]
        argv += ["--script", script]
        out = _core.run_cli(argv)[0]
    # The CLI's report: "OUTPUT: N frames at FPS frames/s".
    return int(out.rsplit(": ", 1)[1].split()[0])


def _write_atomically(path: str, data: Union[str, bytes], what: str = "path") -> None:
    """Writes `data` at `path` by the CLI's output rules (docs/inputs.md): a new or regular file
    (also behind a symbolic link, which stays) through a temporary file next to it, fsynced and
    renamed over it, so it appears whole or not at all; an existing character device or FIFO
    (/dev/null, /dev/stdout) written through, never replaced; anything else (a directory, a
    socket, a block device, a dangling link) refused with ValueError naming `what`."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    try:
        st = os.stat(path)
    except FileNotFoundError:
        st = None
        if os.path.islink(path):
            raise ValueError(
                f"{what}: '{path}' is a dangling symbolic link, not a regular file; it is not "
                "replaced"
            ) from None
    if st is not None and (stat.S_ISCHR(st.st_mode) or stat.S_ISFIFO(st.st_mode)):
        with open(path, "wb") as f:
            f.write(raw)
        return
    if st is not None and not stat.S_ISREG(st.st_mode):
        mode = st.st_mode
        kind = (
            "a directory" if stat.S_ISDIR(mode)
            else "a socket" if stat.S_ISSOCK(mode)
            else "a block device" if stat.S_ISBLK(mode)
            else "a special file"
        )
        raise ValueError(f"{what}: '{path}' exists and is {kind}, not a regular file; it is not "
                         "replaced")
    target = os.path.realpath(path)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(target), prefix=".exoleg-")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def control(
    leg: LegModel,
    controller: str,
    reference: Optional[str] = None,
    rate: Optional[float] = None,
    t_end: Optional[float] = None,
    plant_height: Optional[float] = None,
    plant_mass: Optional[float] = None,
    plant: Optional[str] = None,
    substeps: Optional[int] = None,
    initial: Optional[ArrayLike] = None,
    rom: Optional[ArrayLike] = None,
    safe_damping: Optional[ArrayLike] = None,
) -> ControlSession:
    """A closed-loop therapy session, as ``exoleg control`` with its defaults
    (docs/control.md): controller "gravity", "pd-gravity", "computed-torque" or "lqr";
    reference "sine:...", "minjerk:..." or "mirror:FILE.csv" (the CLI's syntax); rate [Hz];
    t_end [s]; plant_height [m], plant_mass [kg] of the real leg; plant "cvode" or "rk4";
    substeps; initial state [rad, rad/s]; rom [deg]; safe_damping [N m s/rad]."""
    argv = ["control", *leg._model.args, "--controller", _text(controller)]
    for option, value in (
        ("--reference", reference),
        ("--rate", rate),
        ("--t-end", t_end),
        ("--plant-height", plant_height),
        ("--plant-mass", plant_mass),
        ("--plant", plant),
        ("--substeps", substeps),
        ("--initial", initial),
        ("--rom", rom),
        ("--safe-damping", safe_damping),
    ):
        if value is not None:
            text = (
                str(int(value))
                if option == "--substeps" and isinstance(value, int)
                else _text(value)
            )
            argv += [option, text]
    out, err = _core.run_cli(argv)
    return ControlSession(out, err)


def _integer_text(value: Any) -> str:
    """The CLI text of an integer option: "3" for 3 (repr(float) would give "3.0", which the
    CLI's integer options refuse); anything else as _text, for the CLI to name."""
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return str(int(value))
    return _text(value)


class Excitation:
    """An excitation trajectory of excite(): ``t`` (n,) [s], ``theta1``, ``theta2`` (n,) [rad]
    (the rows of the ``mirror:`` reference CSV that ``exoleg excite`` writes, 200 per second),
    ``condition_number`` (of the column-scaled regressor over one period, as the CLI prints
    it: 4 significant digits), ``summary`` (the CLI's line), ``to_csv(path)``."""

    def __init__(self, csv: str, summary: str) -> None:
        self._csv = csv
        self.summary = summary.strip()
        match = re.search(r"condition number ([0-9.eE+-]+)", self.summary)
        self.condition_number = float(match.group(1)) if match else float("nan")
        header, _, body = csv.partition("\n")
        self.columns: Tuple[str, ...] = tuple(header.strip().split(","))
        data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2, dtype=np.float64)
        self.t: np.ndarray = np.ascontiguousarray(data[:, 0])
        self.theta1: np.ndarray = np.ascontiguousarray(data[:, 1])
        self.theta2: np.ndarray = np.ascontiguousarray(data[:, 2])

    def to_csv(self, path: Union[str, os.PathLike]) -> None:
        """Writes the trajectory exactly as ``exoleg excite --output`` does (atomically): the
        file for ``control(..., reference="mirror:PATH")``."""
        _write_atomically(os.fspath(path), self._csv)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def __repr__(self) -> str:
        return f"Excitation({len(self)} samples, condition_number={self.condition_number!r})"


def excite(
    leg: LegModel,
    duration: Optional[float] = None,
    harmonics: Optional[int] = None,
    base_frequency: Optional[float] = None,
    seed: Optional[int] = None,
    output: Optional[Union[str, os.PathLike]] = None,
) -> Excitation:
    """An optimal excitation trajectory for identification, as ``exoleg excite`` with its
    defaults (docs/identification.md; Swevers et al. 1997): per joint a Fourier series of
    `harmonics` (1 to 20, default 5) of `base_frequency` [Hz] (0.01 to 2, default 0.2), its
    coefficients chosen (seeded random search + Nelder-Mead, deterministic for a `seed`,
    default 1) to minimise the regressor's condition number while staying 5 deg inside the
    default range of motion (knee flexion 0-135 deg, ankle 50 deg plantar- to 20 deg
    dorsiflexion), below 90 deg/s per joint and below 80 % of the leg's `torque_limit` [N m]
    (by inverse dynamics of `leg`), for `duration` [s] (1 to 3600, default 20). The design
    checks the limits at 100 points per period; between them a value may exceed its bound
    slightly (docs/python.md). With
    `output`, the CSV is also written there (atomically). ValueError for bad input (the CLI's
    message), RuntimeError when no trajectory inside the limits is found."""
    if not isinstance(leg, LegModel):
        raise TypeError(f"leg: expected an exoleg.LegModel, got {type(leg).__name__}")
    argv = ["excite", *leg._model.args, "--output", "-"]  # the CSV on stdout
    for option, value in (
        ("--duration", _text(duration) if duration is not None else None),
        ("--harmonics", _integer_text(harmonics) if harmonics is not None else None),
        ("--base-frequency", _text(base_frequency) if base_frequency is not None else None),
        ("--seed", _integer_text(seed) if seed is not None else None),
    ):
        if value is not None:
            argv += [option, value]
    csv, summary = _core.run_cli(argv)
    summary = summary.strip()
    if output is not None:  # as the CLI's --output FILE: the file, and its name in the summary
        _write_atomically(os.fspath(output), csv, "output")
        summary += ", written to " + os.fspath(output)
    return Excitation(csv, summary)


#: The columns identify() reads from a log (omega1, omega2 used when both are given).
_LOG_COLUMNS = ("t", "theta1", "omega1", "theta2", "omega2", "tau1", "tau2")


def _log_csv(log: Mapping[str, Any]) -> str:
    """The CSV text of a log given as columns (floats by repr: an exact round trip)."""
    columns = [name for name in log if name in _LOG_COLUMNS]
    arrays = []
    for name in columns:
        try:
            a = np.asarray(log[name], dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"log[{name!r}]: expected numbers, got {log[name]!r}") from None
        if a.ndim != 1:
            raise ValueError(f"log[{name!r}]: expected a 1-D array, got shape {a.shape}")
        arrays.append(a)
    for name, a in zip(columns, arrays):
        if a.shape != arrays[0].shape:
            raise ValueError(
                f"log[{name!r}] has {a.shape[0]} values, log[{columns[0]!r}] {arrays[0].shape[0]}"
            )
    lines = [",".join(columns)]
    if arrays:
        lines += [",".join(repr(float(v)) for v in row) for row in zip(*arrays)]
    return "\n".join(lines) + "\n"


def identify(
    log: Union[str, os.PathLike, Mapping[str, Any], "Simulation", "ControlSession"],
    height: Optional[float] = None,
    mass: Optional[float] = None,
    prior_weight: Optional[float] = None,
    coulomb: bool = False,
    cutoff: Optional[float] = None,
    plot: Optional[Union[str, os.PathLike]] = None,
) -> Dict[str, Any]:
    """The leg's base parameters from a logged session, as ``exoleg identify --json``
    (docs/identification.md): zero-phase low-pass filtering (cut-off [Hz] chosen by
    cross-validation unless `cutoff` is given), least squares on the regressor of the base
    parameters, with the anthropometric prior of a `height` [m] and `mass` [kg] (both or
    neither) weighted by `prior_weight` (W, default 10: relative SD 1/sqrt(W); 0: no prior).

    Args:
        log: the CSV file of a session (``exoleg simulate``/``control`` output: a header naming
            t, theta1, theta2, tau1, tau2 [s, rad, N m], omega1, omega2 [rad/s] optional), a
            Simulation or ControlSession, or a dict of equal-length 1-D arrays with those keys
            (written to a temporary ``log.csv``; its line N is row N - 2 of the arrays).
        coulomb: also identify Coulomb friction fc1, fc2 [N m].
        plot: write a PNG of measured vs predicted torques there (needs /usr/bin/python3 with
            matplotlib, as the CLI).

    Returns a dict with the keys of the CLI's JSON: ``parameters`` and ``std_errors`` (dicts
    k1, k4, k5 [kg m^2], g1, g2 [N m], b1, b2 [N m s/rad], with `coulomb` fc1, fc2 [N m]),
    ``condition_number``, ``samples`` (int), ``rms_residual`` (knee, ankle) [N m] as a NumPy
    array, and ``prior`` (the prior's mean, with a prior only). ValueError with the CLI's
    message (``--input`` written as ``log``) for a bad log or argument.
    """
    directory = tempfile.mkdtemp(prefix="exoleg-identify-")
    try:
        if isinstance(log, (str, os.PathLike)):
            path = os.fspath(log)
        else:
            path = os.path.join(directory, "log.csv")
            if hasattr(log, "to_csv"):
                log.to_csv(path)
            elif isinstance(log, Mapping):
                with open(path, "w", encoding="utf-8", newline="") as f:
                    f.write(_log_csv(log))
            else:
                raise TypeError(
                    "log: expected a path, a Simulation, a ControlSession or a dict of columns, "
                    f"got {type(log).__name__}"
                )
        argv = ["identify", "--input", path, "--json"]
        for option, value in (
            ("--height", height),
            ("--mass", mass),
            ("--prior-weight", prior_weight),
            ("--cutoff", cutoff),
            ("--plot", None if plot is None else os.fspath(plot)),
        ):
            if value is not None:
                argv += [option, _text(value)]
        if coulomb:
            argv.append("--coulomb")
        try:
            out = _core.run_cli(argv)[0]
        except ValueError as e:
            message = str(e).replace(directory + os.sep, "")
            if message.startswith("input: "):
                message = "log: " + message[len("input: ") :]
            raise ValueError(message) from None
    finally:
        shutil.rmtree(directory, ignore_errors=True)
    j = json.loads(out)
    j["rms_residual"] = np.array(j["rms_residual"], dtype=np.float64)
    j["samples"] = int(j["samples"])
    j["condition_number"] = float(j["condition_number"])
    return j
