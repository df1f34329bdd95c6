"""The Python API of exoleg (docs/python.md): the C++ library's names, NumPy in and out.

Every function calls the C++ library through the extension ``exoleg._core`` (nanobind), which
binds the library's functions and returns its typed results; the library validates every
number (its ``Error`` vocabulary): bad input raises ``ValueError`` naming the argument (as in
Python), its value and the allowed range. This layer checks only types and shapes.

Conventions (docs/model.md): SI units, radians; ``theta1`` is the shank's absolute angle from
the horizontal, ``theta2`` the foot's angle relative to the shank; the leg hangs at rest at
``theta1 = -pi/2, theta2 = 0``. State ``[theta1, omega1, theta2, omega2]``, torque
``[tau1, tau2]`` (knee, ankle).
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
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
    "simd_isa",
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
    "Identification",
    "INTEGRATORS",
    "STATE_ORDER",
    "INPUT_ORDER",
]

#: The integrators of simulate() in this build (sim/integrator.hpp).
INTEGRATORS: Tuple[str, ...] = tuple(_core.integrators)


def _number(name: str, value: Any) -> float:
    """A scalar argument as a float (NaN and infinities pass: the library names them)."""
    if isinstance(value, (bool, np.bool_)) or np.ndim(value) != 0:
        raise ValueError(f"{name}: expected a number, got {value!r}")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number, got {value!r}") from None


def _integer(name: str, value: Any) -> int:
    """An integer argument (a float with an integral value is refused, as the CLI does)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name}: expected an integer, got {value!r}")
    return int(value)


def _vector(name: str, value: Any, n: int, unit: str) -> np.ndarray:
    """A vector argument of n numbers as a float64 array."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected {n} numbers [{unit}], got {value!r}") from None
    if a.shape != (n,):
        raise ValueError(f"{name}: expected {n} numbers [{unit}], got {value!r}")
    return a


def _or(value: Any, default: Any) -> Any:
    return default if value is None else value


def _check_leg(leg: Any) -> None:
    """TypeError unless leg is a LegModel."""
    if not isinstance(leg, LegModel):
        raise TypeError(f"leg: expected an exoleg.LegModel, got {type(leg).__name__}")


class LegModel:
    """The model of one subject's leg with the exoskeleton (C++ ``exoleg::LegModeld``, or with
    ``links=3`` ``exoleg::LegChain<double, 3>``).

    Args:
        height: body height H [m], 0.5 to 2.5.
        mass: body mass MT [kg], 5 to 300.
        links: 2 (shank and foot, the knee at the origin: the paper's model) or 3 (thigh,
            shank and foot, the hip at the origin; docs/model.md, "Three links").
        exo_mass_thigh: with links=3, exoskeleton hardware on the thigh [kg] (default 0.70).
        exo_mass_shank: exoskeleton hardware on the shank [kg] (default 0.13).
        exo_mass_foot: exoskeleton hardware on the foot [kg] (default 0.70).
        friction: viscous friction (b1, b2) [N m s/rad] (default (0.3, 0.3)); with links=3
            (b1, b2, b3).
        gravity: gravitational acceleration g [m/s^2] (default 9.8).
        torque_limit: motor peak torque (knee, ankle) [N m] (default (15, 15)); with links=3
            (hip, knee, ankle).
        armature: the motors' rotor inertia through the gear, J_rotor ratio^2, (knee, ankle)
            [kg m^2], added to M's diagonal (MuJoCo's armature; default (0, 0), allowed 0 to
            10); two links only.

    The same options, defaults and checks as the CLI's ``--height``, ``--mass``, ``--links``,
    ``--exo-mass-thigh``, ``--exo-mass-shank``, ``--exo-mass-foot``, ``--friction``,
    ``--gravity``, ``--torque-limit``, ``--armature``. Raises ValueError naming the argument,
    its value and the allowed range. The arrays of the dynamics functions have ``links``
    joints: q of shape (..., links), x of shape (..., 2 * links).
    """

    def __init__(
        self,
        height: float,
        mass: float,
        *,
        links: int = 2,
        exo_mass_thigh: Optional[float] = None,
        exo_mass_shank: Optional[float] = None,
        exo_mass_foot: Optional[float] = None,
        friction: Optional[Sequence[float]] = None,
        gravity: Optional[float] = None,
        torque_limit: Optional[Sequence[float]] = None,
        armature: Optional[Sequence[float]] = None,
    ) -> None:
        if isinstance(links, bool) or links not in (2, 3):
            raise ValueError(f"links = {links!r}: allowed 2 (knee, ankle) or 3 (hip, knee, ankle)")
        if links == 2 and exo_mass_thigh is not None:
            raise ValueError("exo_mass_thigh: an option of the 3-link leg; it needs links=3")
        if links == 3 and armature is not None:
            raise ValueError("armature: an option of the 2-link leg; the 3-link model has no "
                             "armature term")
        self.links = int(links)
        self._kwargs = dict(
            height=height,
            mass=mass,
            links=links if links != 2 else None,
            exo_mass_thigh=exo_mass_thigh,
            exo_mass_shank=exo_mass_shank,
            exo_mass_foot=exo_mass_foot,
            friction=friction,
            gravity=gravity,
            torque_limit=torque_limit,
            armature=armature,
        )
        # The library's defaults fill what is not given; the model is built by its checks.
        three = links == 3
        d = list(_core.model3_defaults() if three else _core.model_defaults())
        if not three:
            d = [None] + d  # no thigh: the 2-link defaults start with the shank's hardware
        n = 3 if three else 2
        values = [
            _number("height", height),
            _number("mass", mass),
            _number("exo_mass_shank", _or(exo_mass_shank, d[1])),
            _number("exo_mass_foot", _or(exo_mass_foot, d[2])),
            _vector("friction", _or(friction, d[3:3 + n]), n, "N m s/rad"),
            _number("gravity", _or(gravity, d[3 + n])),
            _vector("torque_limit", _or(torque_limit, d[4 + n:4 + 2 * n]), n, "N m"),
        ]
        if three:
            values.insert(2, _number("exo_mass_thigh", _or(exo_mass_thigh, d[0])))
        else:
            values.append(_vector("armature", _or(armature, d[8:10]), 2, "kg m^2"))
        if three:
            self._model = _core.make_model3(*values)
        else:
            self._model = _core.make_model(*values)

    @property
    def cli_args(self) -> Tuple[str, ...]:
        """The options of the ``exoleg`` CLI that make the same model (floats by repr)."""
        names = {
            "height": "--height",
            "mass": "--mass",
            "links": "--links",
            "exo_mass_thigh": "--exo-mass-thigh",
            "exo_mass_shank": "--exo-mass-shank",
            "exo_mass_foot": "--exo-mass-foot",
            "friction": "--friction",
            "gravity": "--gravity",
            "torque_limit": "--torque-limit",
            "armature": "--armature",
        }
        args = []
        for key, option in names.items():
            value = self._kwargs[key]
            if value is not None:
                if key == "links":
                    args += [option, str(int(value))]
                    continue
                text = ",".join(repr(float(v)) for v in np.ravel(value))
                args += [option, text]
        return tuple(args)

    def params(self) -> Any:
        """The segment parameters and the model's coefficients (C++ ``exoleg::Anthropometry``,
        ``LegModel``, ``DynamicsCoefficients``): ``subject`` (height [m], mass [kg]),
        ``hardware`` (shank_mass, foot_mass [kg]), ``density`` [kg/m^3], ``shank`` and ``foot``
        (length, segment_mass, mass, com, inertia, radius_proximal, radius_distal [m, kg,
        kg m^2]), ``thigh`` (length, mass, radius_proximal, radius_distal), ``friction``
        [N m s/rad], ``gravity`` [m/s^2], ``torque_limit`` [N m], ``armature`` [kg m^2],
        ``coefficients`` (k1 ... k5,
        h [kg m^2], g1, g2 [N m], b1, b2 [N m s/rad]): the values of ``exoleg params``.
        With links=3: ``links``, ``subject``, ``exo_mass`` (thigh, shank, foot [kg]),
        ``density``, ``thigh``, ``shank`` and ``foot`` as links (the thigh with its link mass,
        centre of mass and inertia), ``friction`` (b1, b2, b3), ``gravity``, ``torque_limit``
        (hip, knee, ankle): the values of ``exoleg params --links 3``."""
        return self._model

    @property
    def torque_limit(self) -> np.ndarray:
        """Motor peak torque per joint [N m]: (knee, ankle), or (hip, knee, ankle)."""
        return np.array(self._model.torque_limit, dtype=np.float64)

    def __getstate__(self) -> Dict[str, Any]:  # picklable (process pools, Dask)
        return self._kwargs

    def __setstate__(self, state: Dict[str, Any]) -> None:
        state = dict(state)
        links = state.pop("links", None)
        self.__init__(**state, links=links if links is not None else 2)

    def __repr__(self) -> str:
        given = ", ".join(f"{k}={v!r}" for k, v in self._kwargs.items() if v is not None)
        return f"LegModel({given})"


def _rows(leg: LegModel, args: Sequence[Tuple[str, Any, int, str]]) -> Tuple[Tuple[int, ...], list]:
    """Validates and broadcasts (..., width) arrays: the common batch shape and each argument
    as a C-contiguous (n, width) float64 copy."""
    _check_leg(leg)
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
        # One sum first (finite unless an entry is NaN or infinite, or the sum overflows),
        # the element-wise test only then: a million rows cost a pass, not three temporaries.
        if not np.isfinite(np.sum(a)):
            bad = ~np.isfinite(a)
            if bad.any():
                index = tuple(int(i) for i in np.argwhere(bad)[0])
                raise ValueError(
                    f"{name}{list(index)} = {float(a[index])!r} is not a finite number; "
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


def _q(leg: LegModel, q: ArrayLike) -> Tuple[str, Any, int, str]:
    return ("q", q, _width(leg), "rad")


def _qd(leg: LegModel, qd: ArrayLike) -> Tuple[str, Any, int, str]:
    return ("qd", qd, _width(leg), "rad/s")


def _width(leg: LegModel) -> int:
    """The number of joints of a leg, before _rows checks its type (2 for anything else)."""
    return int(getattr(leg, "links", 2))


def _n(leg: LegModel) -> int:
    """The number of joints (after _rows checked the type)."""
    return int(leg.links)


def simd_isa(name: Optional[str] = None) -> str:
    """The SIMD instruction set the batched dynamics run on: "baseline" (SSE2), "avx2" or
    "avx512", the widest this CPU has unless forced (C++ core/isa.hpp; the environment
    variable EXOLEG_SIMD forces one at import). With a name, forces that ISA (ValueError if it
    is unknown or this CPU cannot run it) and returns it."""
    if name is not None and not isinstance(name, str):
        raise ValueError(f"name: expected 'baseline', 'avx2' or 'avx512', got {name!r}")
    return str(_core.simd_isa(name or ""))


def forward_dynamics(leg: LegModel, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> np.ndarray:
    """Joint accelerations qdd = M(q)^-1 (tau - c(q, qd) - G(q) - B qd) [rad/s^2] (paper
    eq. 26-27). q [rad], qd [rad/s], tau [N m]: (..., 2) arrays, broadcast -> (..., 2). For the
    2-link leg one call of the library's batch over all rows (SIMD lanes, simd_isa())."""
    batch, (a, b, c) = _rows(leg, [_q(leg, q), _qd(leg, qd), ("tau", tau, _width(leg), "N m")])
    return _core.forward_dynamics(leg._model, a, b, c).reshape(batch + (_n(leg),))


def inverse_dynamics(leg: LegModel, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> np.ndarray:
    """Joint torques tau = M(q) qdd + c(q, qd) + G(q) + B qd [N m] (paper eq. 18-19 with
    friction). q [rad], qd [rad/s], qdd [rad/s^2]: (..., 2), broadcast -> (..., 2)."""
    batch, (a, b, c) = _rows(
        leg, [_q(leg, q), _qd(leg, qd), ("qdd", qdd, _width(leg), "rad/s^2")]
    )
    return _core.inverse_dynamics(leg._model, a, b, c).reshape(batch + (_n(leg),))


def mass_matrix(leg: LegModel, q: ArrayLike) -> np.ndarray:
    """Mass matrix M(q) [kg m^2] (paper eq. 20): q (..., 2) [rad] -> (..., 2, 2)."""
    batch, (a,) = _rows(leg, [_q(leg, q)])
    return _core.mass_matrix(leg._model, a).reshape(batch + (_n(leg), _n(leg)))


def coriolis(leg: LegModel, q: ArrayLike, qd: ArrayLike) -> np.ndarray:
    """Coriolis/centrifugal torque c(q, qd) = C(q, qd) qd [N m]: (..., 2)."""
    batch, (a, b) = _rows(leg, [_q(leg, q), _qd(leg, qd)])
    return _core.coriolis(leg._model, a, b).reshape(batch + (_n(leg),))


def gravity(leg: LegModel, q: ArrayLike) -> np.ndarray:
    """Gravity torque G(q) [N m] (paper eq. 20): q (..., 2) [rad] -> (..., 2)."""
    batch, (a,) = _rows(leg, [_q(leg, q)])
    return _core.gravity(leg._model, a).reshape(batch + (_n(leg),))


def friction(leg: LegModel, qd: ArrayLike) -> np.ndarray:
    """Viscous friction torque B qd [N m]: qd (..., 2) [rad/s] -> (..., 2)."""
    batch, (a,) = _rows(leg, [_qd(leg, qd)])
    return _core.friction(leg._model, a).reshape(batch + (_n(leg),))


def kinetic_energy(leg: LegModel, q: ArrayLike, qd: ArrayLike) -> np.ndarray:
    """Kinetic energy T = 1/2 qd' M(q) qd [J] (paper eq. 12-13): (...)."""
    batch, (a, b) = _rows(leg, [_q(leg, q), _qd(leg, qd)])
    return _core.kinetic_energy(leg._model, a, b).reshape(batch)


def potential_energy(leg: LegModel, q: ArrayLike) -> np.ndarray:
    """Potential energy V = g1 sin t1 + g2 sin(t1 + t2) [J] (paper eq. 14-15): (...)."""
    batch, (a,) = _rows(leg, [_q(leg, q)])
    return _core.potential_energy(leg._model, a, a).reshape(batch)


def total_energy(leg: LegModel, q: ArrayLike, qd: ArrayLike) -> np.ndarray:
    """Total mechanical energy T + V [J]: q [rad], qd [rad/s] (..., 2) -> (...)."""
    batch, (a, b) = _rows(leg, [_q(leg, q), _qd(leg, qd)])
    return _core.total_energy(leg._model, a, b).reshape(batch)


def state_derivative(leg: LegModel, x: ArrayLike, tau: ArrayLike) -> np.ndarray:
    """State derivative xdot = f(x, tau) = [w1, qdd1, w2, qdd2] (paper eq. 21/27): x (..., 4)
    [rad, rad/s, rad, rad/s], tau (..., 2) [N m], broadcast -> (..., 4)."""
    batch, (a, b) = _rows(
        leg, [("x", x, 2 * _width(leg), "rad, rad/s"), ("tau", tau, _width(leg), "N m")]
    )
    return _core.state_derivative(leg._model, a, b).reshape(batch + (2 * _n(leg),))


class Simulation:
    """One run of simulate(): ``t`` (n,) [s], ``x`` (n, 2 links) [rad, rad/s], ``tau``
    (n, links) [N m], ``energy`` (n,) [J], ``stats`` (the integrator's statistics, C++
    ``IntegratorStats``: method, steps, rhs_evals, ..., t_reached); ``to_csv(path)`` writes
    the CSV of ``exoleg simulate`` (``--links 3``'s for the 3-link leg)."""

    def __init__(self, result: Any) -> None:
        self._result = result
        self.t: np.ndarray = result.t
        self.x: np.ndarray = result.x
        self.tau: np.ndarray = result.tau
        self.energy: np.ndarray = result.energy
        self.stats: Any = result.stats

    def to_csv(self, path: Union[str, os.PathLike]) -> None:
        """Writes t,theta1,omega1,theta2,omega2,tau1,tau2,energy (3 links:
        t,theta1,omega1,theta2,omega2,theta3,omega3,tau1,tau2,tau3,energy) as ``exoleg simulate
        --output`` does (the io target's writer: atomically, a failed write leaves no file)."""
        self._result.to_csv(os.fspath(path))

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def __repr__(self) -> str:
        return f"Simulation({len(self)} samples, t_end={self.t[-1] if len(self) else 0!r})"


def simulate(
    leg: LegModel,
    state: Optional[ArrayLike] = None,
    torque: Optional[ArrayLike] = None,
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
    """Simulates the full nonlinear model, as ``exoleg simulate`` with the same defaults
    (C++ ``exoleg::simulate`` with an ``IntegratorKind`` and ``IntegratorSettings``,
    sim/integrator.hpp).

    Args:
        leg: the model (2 or 3 links).
        state: initial [theta1, omega1, theta2, omega2] [rad, rad/s]; with links=3
            [theta1, omega1, theta2, omega2, theta3, omega3] (default: zeros, the paper's
            release from the horizontal at rest).
        torque: constant [tau1, tau2] [N m]; with links=3 [tau1, tau2, tau3] (hip, knee,
            ankle) (default 0).
        t_end: end time [s] (default 10).
        dt_out: output step [s] (default 0.001).
        integrator: one of INTEGRATORS: "cvode-bdf" (the default when built with SUNDIALS),
            "cvode-adams", "rk4", "dopri5", "dop853" (adaptive Dormand-Prince), "taylor"
            (Taylor series; a constant torque and the 2-link leg only; docs/simulation.md).
        rk4_step: largest RK4 step [s]; rtol, atol: tolerances (CVODE, dopri5, dop853, taylor);
            max_steps: budget of internal steps (CVODE, taylor; dopri5/dop853: attempted steps);
            initial_step: first step [s] (0: estimated); min_step: dopri5/dop853's smallest
            step [s] (0: only the round-off limit). Default: the library's.

    The integration runs in C++ without the GIL. ValueError for bad input (named as the
    argument), RuntimeError when the integrator stops early.
    """
    _check_leg(leg)
    n = leg.links
    name = _core.default_integrator if integrator is None else integrator
    if not isinstance(name, str) or name not in INTEGRATORS:
        raise ValueError(
            f"integrator: {integrator!r} is not one of {', '.join(INTEGRATORS)} (this build)"
        )
    opt = lambda n, v: None if v is None else _number(n, v)  # noqa: E731
    r = _core.simulate(
        leg._model,
        _vector("state", np.zeros(2 * n) if state is None else state, 2 * n, "rad, rad/s"),
        _vector("torque", np.zeros(n) if torque is None else torque, n, "N m"),
        _number("t_end", t_end),
        _number("dt_out", dt_out),
        name,
        opt("rk4_step", rk4_step),
        opt("rtol", rtol),
        opt("atol", atol),
        None if max_steps is None else _integer("max_steps", max_steps),
        opt("initial_step", initial_step),
        opt("min_step", min_step),
    )
    return Simulation(r)


#: The order of the state and of the input of linearize() (docs/model.md).
STATE_ORDER: Tuple[str, ...] = ("theta1", "omega1", "theta2", "omega2")
INPUT_ORDER: Tuple[str, ...] = ("tau1", "tau2")


def linearize(
    leg: LegModel,
    state: Optional[ArrayLike] = None,
    torque: Optional[ArrayLike] = None,
    equilibrium_for: Optional[ArrayLike] = None,
    outputs: str = "angles",
    paper_style: bool = False,
    paper_m11: Optional[float] = None,
) -> Any:
    """The state-space model at an operating point with its analysis, as ``exoleg linearize``
    (C++ ``exoleg::try_linearize`` and ``exoleg::analyze``): a ``Linearization`` with
    ``state`` [rad, rad/s], ``torque`` [N m] (the operating point), ``xdot0``, ``A``, ``B``,
    ``C``, ``D`` (NumPy), ``eigenvalues`` [1/s] (complex, ascending modulus),
    ``natural_frequency`` [rad/s], ``damping_ratio``, ``stable``, ``controllability`` and
    ``observability`` (``rank``, ``singular_values``, ``tolerance``), ``input_rank``,
    ``output_rank``, ``controllability_gramian``, ``observability_gramian`` (None unless A is
    stable). The state's order is STATE_ORDER, the input's INPUT_ORDER.

    Args:
        state: operating [theta1, omega1, theta2, omega2] [rad, rad/s] (default: the
            hanging rest); torque: operating [tau1, tau2] [N m] (default 0). With links=3:
            6 states and 3 torques (hip, knee, ankle); A, B, C, D, the modes, ranks and
            Gramians have its sizes (6 states).
        equilibrium_for: linearize at the stable static equilibrium for these torques [N m]
            (instead of state/torque; 3 torques with links=3).
        outputs: "angles" (the paper's C) or "full" (y = x).
        paper_style: the paper's approximation (eq. 24/31), for reproducing the paper only;
            paper_m11: its M11(0) [kg m^2]. 2-link only.
    """
    _check_leg(leg)
    if outputs not in ("angles", "full"):
        raise ValueError(f"outputs: expected 'angles' or 'full', got {outputs!r}")
    if leg.links == 3:
        if paper_style or paper_m11 is not None:
            raise ValueError(
                "paper_style, paper_m11: the paper's approximation is of the 2-link leg only; "
                "give the 3-link operating point as state and torque, or equilibrium_for"
            )
        x3 = _vector("state", _or(state, (-np.pi / 2, 0.0, 0.0, 0.0, 0.0, 0.0)), 6, "rad, rad/s")
        if equilibrium_for is not None:
            u3 = _vector("equilibrium_for", equilibrium_for, 3, "N m")
        else:
            u3 = _vector("torque", _or(torque, (0.0, 0.0, 0.0)), 3, "N m")
        for name, v in (("state", x3), ("torque", u3)):
            if not np.all(np.isfinite(v)):
                raise ValueError(f"{name}: expected finite numbers, got {v.tolist()!r}")
        return _core.linearize3(leg._model, 1 if equilibrium_for is not None else 0, x3, u3,
                                outputs == "full")
    kind = 2 if paper_style else (1 if equilibrium_for is not None else 0)
    x0 = _vector("state", _or(state, (-np.pi / 2, 0.0, 0.0, 0.0)), 4, "rad, rad/s")
    if equilibrium_for is not None:
        u0 = _vector("equilibrium_for", equilibrium_for, 2, "N m")
    else:
        u0 = _vector("torque", _or(torque, (0.0, 0.0)), 2, "N m")
    m11 = np.nan if paper_m11 is None else _number("paper_m11", paper_m11)
    return _core.linearize(leg._model, kind, x0, u0, m11, outputs == "full")


def equilibria(leg: LegModel, torque: ArrayLike) -> Any:
    """Every static equilibrium G(q) = tau for constant torques [N m], as ``exoleg
    equilibria`` (C++ ``exoleg::try_equilibria``): ``torque``, ``equilibria`` (a list, each
    with ``angles`` [rad], ``stable``, ``eigenvalues`` [1/s]), ``min_ankle_torque`` and
    ``max_ankle_torque`` [N m] (the ankle torques with an equilibrium at this knee torque).
    ValueError beyond the torques that have an equilibrium. With links=3: torque (hip, knee,
    ankle), up to eight equilibria of three angles, the ankle torques [-g3, g3]."""
    _check_leg(leg)
    return _core.equilibria(leg._model, _vector("torque", torque, leg.links, "N m"))


class ControlSession:
    """A closed-loop session of control(): one NumPy array per column of the ``exoleg
    control`` CSV (``t`` [s], ``theta1``, ``omega1``, ``theta2``, ``omega2`` [rad, rad/s],
    ``ref_theta1``, ``ref_theta2`` [rad], ``tau1``, ``tau2`` [N m], ``clipped``, ``fault``),
    ``columns`` (their names; with links=3 also ``theta3``, ``omega3``, ``ref_theta3`` and
    ``tau3``, as ``exoleg control --links 3``), ``summary`` (C++ ``control::SessionSummary``:
    rms_tracking_error [rad], peak_torque [N m], saturated_ticks, clipped_ticks, fault,
    fault_time [s]), ``reference`` (the specification), ``to_csv``."""

    def __init__(self, run: Any) -> None:
        self._run = run
        self.summary: Any = run.summary
        self.reference: str = run.reference
        self.columns: Tuple[str, ...] = tuple(run.columns)
        values = run.values
        for i, name in enumerate(self.columns):
            setattr(self, name, np.ascontiguousarray(values[:, i]))

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.columns:
            raise KeyError(name)
        return getattr(self, name)

    def to_csv(self, path: Union[str, os.PathLike]) -> None:
        """Writes the CSV exactly as ``exoleg control --output`` does (the io target's writer:
        atomically)."""
        self._run.to_csv(os.fspath(path))

    def __repr__(self) -> str:
        return f"ControlSession({len(self.t)} samples, columns={self.columns})"


def _export(leg: LegModel, fmt: str, path: Optional[Union[str, os.PathLike]]) -> str:
    _check_leg(leg)
    text = _core.export_text(leg._model, fmt)
    if path is not None:
        # The io target's writer (docs/inputs.md, "Outputs": atomically; a character device or
        # FIFO written through; anything else that is not a regular file refused, ValueError).
        _core.write_file(os.fspath(path), text, "path")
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


def _run_columns(run: Any, joints: int = 2) -> Dict[str, np.ndarray]:
    """The columns animate() draws, in the order scripts/animate_leg.py takes them: t, theta1,
    theta2 (theta3 for 3 joints), then tau1, tau2 (tau3) and ref_theta1, ref_theta2
    (ref_theta3) when the run has them."""
    js = range(1, joints + 1)
    if isinstance(run, Simulation):
        if run.x.shape[1] != 2 * joints:
            raise ValueError(
                f"run: a simulation of {run.x.shape[1] // 2} joints, the leg has {joints}"
            )
        cols = {"t": run.t}
        cols.update({f"theta{j}": run.x[:, 2 * j - 2] for j in js})
        cols.update({f"tau{j}": run.tau[:, j - 1] for j in js})
        return cols
    if isinstance(run, ControlSession):
        if f"theta{joints}" not in run.columns or (joints == 2 and "theta3" in run.columns):
            raise ValueError("run: a session of another number of joints than the leg's")
        names = (["t"] + [f"theta{j}" for j in js] + [f"tau{j}" for j in js]
                 + [f"ref_theta{j}" for j in js])
        return {n: run[n] for n in names}
    if isinstance(run, (str, os.PathLike)):
        names, values = _core.read_animation_run(os.fspath(run), "run", joints)
        return {n: np.ascontiguousarray(values[:, i]) for i, n in enumerate(names)}
    raise TypeError(
        "run: expected a Simulation, a ControlSession or the path of a CSV, got "
        f"{type(run).__name__}"
    )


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
    With a 3-link leg (links=3) the run is of the 3-link leg (theta3; a Simulation or
    ControlSession of it, or a CSV of ``exoleg simulate/control --links 3``): the hip at the
    origin, every segment moving, the hip, knee and ankle torques as bars.

    Args:
        leg: the model whose lengths [m] are drawn.
        run: a Simulation or ControlSession, or the path of an ``exoleg simulate`` /
            ``exoleg control`` CSV (read by the io target's reader, as the CLI reads it).
        output: ``.gif`` (matplotlib with Pillow) or ``.mp4`` (needs ffmpeg); written
            atomically (the io target's writer).
        fps: frames per second of the run's time, (0, 120].
        python: the interpreter with matplotlib and Pillow (default: this one if it has them,
            else /usr/bin/python3); another interpreter gets the numbers on its stdin.

    Returns the number of frames. ValueError for bad input, RuntimeError when drawing fails.
    """
    _check_leg(leg)
    from . import animate_leg  # the drawing's one source (scripts/animate_leg.py)

    fps = _number("fps", fps)
    out = os.fspath(output)
    joints = leg.links
    columns = _run_columns(run, joints)
    p = leg.params()
    lengths = [p.thigh.length, p.shank.length, p.foot.length]
    limits = [float(v) for v in p.torque_limit]
    title = f"exoleg: {p.subject.height:g} m, {p.subject.mass:g} kg"
    if joints == 3:
        title += ", 3 links"
    if isinstance(run, (str, os.PathLike)):
        title += ", " + os.fspath(run)
    try:
        kind = animate_leg.check(fps, lengths, limits, out, joints)
    except animate_leg.BadInput as e:
        raise ValueError(str(e).lstrip("-")) from None
    t = columns["t"]
    frames = len(animate_leg.frame_times(float(t[0]), float(t[-1]), fps))
    interpreter = python or _animation_python()

    def produce(tmp: str) -> None:
        if interpreter == sys.executable:
            animate_leg.draw(columns, tmp, fps, lengths, limits, 0.0, title)
            return
        names = list(columns)
        table = np.ascontiguousarray(np.column_stack([columns[n] for n in names]))
        argv = [interpreter, animate_leg.__file__, "--data", "-", "--columns", ",".join(names),
                "--rows", str(table.shape[0]), "--output", tmp, "--fps", repr(fps),
                "--lengths", ",".join(map(repr, lengths)), "--torque-limit",
                ",".join(map(repr, limits)), "--title", title]
        done = subprocess.run(argv, input=table.tobytes(), capture_output=True)
        if done.returncode != 0:
            lines = done.stderr.decode(errors="replace").strip().splitlines()
            raise RuntimeError(
                f"{interpreter} {animate_leg.__file__} failed (exit status {done.returncode})"
                + (": " + lines[-1] if lines else "")
            )

    _core.produce_file(out, "." + kind, produce, "output")
    return frames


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
    (docs/control.md; C++ ``control::simulate_session``): controller "gravity", "pd-gravity",
    "computed-torque" or "lqr" (or a cooperative one: "transparent", "impedance",
    "assist-as-needed"); reference "sine:...", "minjerk:..." or "mirror:FILE.csv" (the CLI's
    syntax, parsed by the io target); rate [Hz]; t_end [s]; plant_height [m], plant_mass [kg]
    of the real leg; plant "cvode" or "rk4"; substeps; initial state [rad, rad/s]; rom [deg]
    (knee flexion min, max, dorsiflexion max, plantarflexion max); safe_damping [N m s/rad].
    The session runs in C++ without the GIL.

    With a 3-link leg (links=3): controller "gravity", "pd-gravity", "computed-torque", "lqr" or
    a cooperative one (their default gains of three joints; docs/control.md, "Three links:
    cooperative control"), reference "gait[:period=S]" (normal walking, the default;
    docs/control.md, "Three links: gait") or "mirror:FILE.csv", the RK4 plant by default (plant="cvode": CVODE restarted every sample, as
    ``exoleg control --links 3 --plant cvode``); initial, rom and safe_damping are the 2-link
    leg's (ValueError). Its columns are those of ``exoleg control --links 3``, and the summary has
    3-vectors (``rms_tracking_error_settled``: after the first stride; ``rms_torque``)."""
    _check_leg(leg)
    if not isinstance(controller, str):
        raise ValueError(f"controller: expected a name, got {controller!r}")
    if reference is not None and not isinstance(reference, str):
        raise ValueError(f"reference: expected a specification (str), got {reference!r}")
    rate_default, t_end_default, substeps_default = _core.control_defaults
    if leg.links == 3:
        given = [name for name, v in (("initial", initial), ("rom", rom),
                                      ("safe_damping", safe_damping)) if v is not None]
        if given:
            raise ValueError(
                f"{', '.join(given)}: the 2-link leg's only so far (control() with links=3 "
                "runs from the reference's start)"
            )
        run = _core.control3(
            leg._model,
            controller,
            reference or "",
            _number("rate", _or(rate, rate_default)),
            _number("t_end", _or(t_end, t_end_default)),
            None if plant_height is None else _number("plant_height", plant_height),
            None if plant_mass is None else _number("plant_mass", plant_mass),
            _integer("substeps", _or(substeps, int(substeps_default))),
            "rk4" if plant is None else str(plant),
        )
        return ControlSession(run)
    run = _core.control(
        leg._model,
        controller,
        reference or "",
        _number("rate", _or(rate, rate_default)),
        _number("t_end", _or(t_end, t_end_default)),
        None if plant_height is None else _number("plant_height", plant_height),
        None if plant_mass is None else _number("plant_mass", plant_mass),
        _core.default_plant if plant is None else str(plant),
        _integer("substeps", _or(substeps, int(substeps_default))),
        None if initial is None else _vector("initial", initial, 4, "rad, rad/s"),
        None if rom is None else _vector("rom", rom, 4, "deg"),
        None if safe_damping is None else _vector("safe_damping", safe_damping, 2, "N m s/rad"),
    )
    return ControlSession(run)


class Excitation:
    """An excitation trajectory of excite() (C++ ``ident::design_excitation``): ``t`` (n,)
    [s], ``theta1``, ``theta2`` (and for a 3-link leg ``theta3``) (n,) [rad] (200 samples per
    second: the rows of the ``mirror:`` reference CSV that ``exoleg excite`` writes),
    ``condition_number`` (of the column-scaled regressor over one period), ``harmonics``,
    ``base_frequency`` [Hz], ``summary`` (the line ``exoleg excite`` prints), ``to_csv(path)``."""

    def __init__(self, design: Any, output: Optional[str] = None) -> None:
        self._design = design
        self.t: np.ndarray = design.t
        self.theta1: np.ndarray = design.theta1
        self.theta2: np.ndarray = design.theta2
        self.condition_number: float = design.condition_number
        self.harmonics: int = design.harmonics
        self.base_frequency: float = design.base_frequency
        self.columns: Tuple[str, ...] = ("t", "theta1", "theta2")
        if hasattr(design, "theta3"):
            self.theta3: np.ndarray = design.theta3
            self.columns += ("theta3",)
        self.summary = (
            f"excitation: {self.harmonics} harmonics of {self.base_frequency:.3g} Hz, "
            f"condition number {self.condition_number:.4g}"
        )
        if output is not None:
            self.summary += ", written to " + output

    def to_csv(self, path: Union[str, os.PathLike]) -> None:
        """Writes the trajectory exactly as ``exoleg excite --output`` does (atomically): the
        file for ``control(..., reference="mirror:PATH")``."""
        _core.write_excitation_csv(os.fspath(path), self._design, "path")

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
    slightly (docs/python.md). With `output`, the CSV is also written there (atomically).
    A 3-link leg (links=3) gets the hip's series too, inside the default range of motion with
    the hip's (AAOS), below 80 % of each of its three torque limits, minimising the condition
    number of the 12-parameter regressor (docs/identification.md, "Three links"), as
    ``exoleg excite --links 3``; its CSV is the ``mirror:`` reference of
    ``control(leg3, ..., reference="mirror:PATH")``.
    ValueError for bad input, RuntimeError when no trajectory inside the limits is found."""
    _check_leg(leg)
    design = _core.excite(
        leg._model,
        _number("duration", _or(duration, 20.0)),
        _integer("harmonics", _or(harmonics, 5)),
        _number("base_frequency", _or(base_frequency, 0.2)),
        _integer("seed", _or(seed, 1)),
    )
    ex = Excitation(design, None if output is None else os.fspath(output))
    if output is not None:
        ex.to_csv(output)
    return ex


class Identification:
    """What identify() found (C++ ``ident::Identification``): ``parameters`` and
    ``std_errors`` (dicts k1, k4, k5 [kg m^2], g1, g2 [N m], b1, b2 [N m s/rad], with Coulomb
    friction fc1, fc2 [N m]; for links=3 K1, K2, K3, h2, h3, h23 [kg m^2], g1, g2, g3 [N m],
    b1, b2, b3 [N m s/rad], fc1, fc2, fc3 [N m]), ``prior`` (the prior's mean, a dict; None
    without a prior), ``links``, ``condition_number``, ``samples``, ``rms_residual`` (knee,
    ankle; hip, knee, ankle) [N m], ``cutoff`` [Hz] (the low-pass filter's), ``theta`` (the
    estimate as an array), ``t``, ``tau`` (the filtered samples and their measured torques)
    and ``predicted(parameters)``."""

    def __init__(self, result: Any) -> None:
        self._result = result
        self.links: int = int(result.rms_residual.shape[0])
        all_names = (
            _core.parameter_names3 if self.links == 3
            else _core.parameter_names_armature if len(result.theta) in (8, 10)
            else _core.parameter_names
        )
        names = all_names[: len(result.theta)]
        self.theta: np.ndarray = result.theta
        self.parameters: Dict[str, float] = dict(zip(names, map(float, result.theta)))
        self.std_errors: Dict[str, float] = dict(zip(names, map(float, result.std_errors)))
        self.prior: Optional[Dict[str, float]] = (
            dict(zip(names, map(float, result.prior_mean))) if len(result.prior_mean) else None
        )
        self.condition_number: float = result.condition_number
        self.samples: int = int(result.samples)
        self.rms_residual: np.ndarray = result.rms_residual
        self.cutoff: float = result.cutoff
        self.t: np.ndarray = result.t
        self.tau: np.ndarray = result.tau

    def predicted(self, parameters: Optional[ArrayLike] = None) -> np.ndarray:
        """The torques [N m] (n, links) the regressor predicts at ``t`` with `parameters`
        (default the estimate ``theta``)."""
        p = self.theta if parameters is None else np.asarray(parameters, dtype=np.float64)
        return self._result.predicted(p)

    def __repr__(self) -> str:
        return f"Identification({self.samples} samples, parameters={self.parameters})"


def _log_columns(links: int) -> Tuple[str, ...]:
    """The columns identify() reads from a log of `links` joints (the omegas used when all are
    given)."""
    joints = range(1, links + 1)
    return ("t",) + tuple(f"{c}{j}" for c in ("theta", "omega", "tau") for j in joints)


def _log_arrays(
    log: Any, links: int = 2
) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """t (n,), q (n, links), tau (n, links), qd (n, links) or (0, links) of a log given as a
    Simulation, a ControlSession or a dict of columns (equal-length 1-D arrays of numbers)."""
    if isinstance(log, Simulation):
        x = log.x
        if x.shape[1] != 2 * links:
            raise ValueError(
                f"log: a simulation of the {x.shape[1] // 2}-link leg; identify(links={links}) "
                f"needs the {links}-link leg's"
            )
        return log.t, x[:, 0::2], log.tau, x[:, 1::2]
    if isinstance(log, ControlSession):
        columns = {name: getattr(log, name) for name in log.columns}
    elif isinstance(log, Mapping):
        columns = dict(log)
    else:
        raise TypeError(
            "log: expected a path, a Simulation, a ControlSession or a dict of columns, "
            f"got {type(log).__name__}"
        )
    arrays = {}
    for name in _log_columns(links):
        if name not in columns:
            continue
        try:
            a = np.asarray(columns[name], dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"log[{name!r}]: expected numbers, got {columns[name]!r}") from None
        if a.ndim != 1:
            raise ValueError(f"log[{name!r}]: expected a 1-D array, got shape {a.shape}")
        arrays[name] = a
    joints = range(1, links + 1)
    needed = ["t"] + [f"theta{j}" for j in joints] + [f"tau{j}" for j in joints]
    for name in needed:
        if name not in arrays:
            omegas = ", ".join(f"omega{j}" for j in joints)
            raise ValueError(
                f"log: no column {name!r}; needed: {', '.join(needed)} [s, rad, N m] "
                f"({omegas} [rad/s] optional)"
            )
    first = next(iter(arrays))
    for name, a in arrays.items():
        if a.shape != arrays[first].shape:
            raise ValueError(
                f"log[{name!r}] has {a.shape[0]} values, log[{first!r}] {arrays[first].shape[0]}"
            )
    for name, a in arrays.items():
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            i = int(bad[0])
            raise ValueError(f"log[{name!r}][{i}] = {float(a[i])!r} is not a finite number")
    n = arrays["t"].shape[0]
    q = np.column_stack([arrays[f"theta{j}"] for j in joints])
    tau = np.column_stack([arrays[f"tau{j}"] for j in joints])
    if all(f"omega{j}" in arrays for j in joints):
        qd = np.column_stack([arrays[f"omega{j}"] for j in joints])
    else:
        qd = np.zeros((0, links))
    return arrays["t"], q.reshape(n, links), tau.reshape(n, links), qd


def identify(
    log: Union[str, os.PathLike, Mapping[str, Any], "Simulation", "ControlSession"],
    height: Optional[float] = None,
    mass: Optional[float] = None,
    prior_weight: Optional[float] = None,
    coulomb: bool = False,
    cutoff: Optional[float] = None,
    plot: Optional[Union[str, os.PathLike]] = None,
    links: int = 2,
    armature: bool = False,
) -> Identification:
    """The leg's base parameters from a logged session, as ``exoleg identify``
    (docs/identification.md; C++ ``ident::identify``): zero-phase low-pass filtering (cut-off
    [Hz] chosen by cross-validation unless `cutoff` is given), least squares on the regressor
    of the base parameters, with the anthropometric prior of a `height` [m] and `mass` [kg]
    (both or neither) weighted by `prior_weight` (W, default 10: relative SD 1/sqrt(W); 0: no
    prior).

    Args:
        log: the CSV file of a session (``exoleg simulate``/``control`` output: a header naming
            t, theta1, theta2, tau1, tau2 [s, rad, N m], omega1, omega2 [rad/s] optional; read
            by the io target's log reader), a Simulation or ControlSession, or a dict of
            equal-length 1-D arrays with those keys (no file is written).
        coulomb: also identify Coulomb friction fc1, fc2 [N m] (fc3 with links=3).
        armature: also identify the ankle motor's armature ja2 [kg m^2] (its rotor inertia
            through the gear, in M22 alone; two links only), as ``exoleg identify --armature``.
        plot: write a PNG of measured vs predicted torques there (matplotlib).
        links: 2 (knee, ankle) or 3 (hip, knee, ankle: the log has theta3, tau3 and optionally
            omega3; the 12 base parameters of docs/identification.md, "Three links"; the prior
            the 3-link leg of `height`, `mass`), as ``exoleg identify --links``.

    Returns an Identification. ValueError for a bad log (naming it ``log``) or argument.
    """
    if (height is None) != (mass is None):
        raise ValueError("height and mass: give both (for the prior) or neither")
    if isinstance(links, bool) or links not in (2, 3):
        raise ValueError(f"links = {links!r}: allowed 2 (knee, ankle) or 3 (hip, knee, ankle)")
    if armature and links == 3:
        raise ValueError("armature: the 3-link model has no armature term (two links only)")
    if isinstance(log, (str, os.PathLike)):
        read = _core.read_session_log3 if links == 3 else _core.read_session_log
        t, q, tau, qd = read(os.fspath(log), "log")
    else:
        t, q, tau, qd = _log_arrays(log, links)
    r = (_core.identify3 if links == 3 else _core.identify)(
        np.ascontiguousarray(t, dtype=np.float64),
        np.ascontiguousarray(q, dtype=np.float64),
        np.ascontiguousarray(tau, dtype=np.float64),
        np.ascontiguousarray(qd, dtype=np.float64),
        height is not None,
        _number("height", _or(height, 1.75)),
        _number("mass", _or(mass, 70.0)),
        _number("prior_weight", _or(prior_weight, 10.0)),
        bool(coulomb),
        bool(armature),
        _number("cutoff", _or(cutoff, 0.0)),
    )
    result = Identification(r)
    if plot is not None:
        from . import plot_identification  # the CLI's figure (scripts/plot_identification.py)

        png = plot_identification.figure_png(
            result.t, result.tau, result.predicted(), r.predicted(r.prior_mean) if result.prior
            else None
        )
        _core.write_file(os.fspath(plot), png, "plot")
    return result
