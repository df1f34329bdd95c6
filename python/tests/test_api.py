"""exoleg in Python against the C++ CLI, broadcasting, bad input, physics and Pinocchio."""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import exoleg

TIGHT = dict(rtol=1e-13, atol=1e-13)


def csv_rows(text: str) -> np.ndarray:
    return np.loadtxt(text.splitlines()[1:], delimiter=",", ndmin=2)


# ---- the same numbers as the C++ tool ----


@pytest.mark.parametrize(
    "kwargs, options",
    [
        (dict(height=1.90, mass=90.0), []),
        (
            dict(
                height=1.62,
                mass=55.5,
                exo_mass_shank=0.4,
                exo_mass_foot=1.1,
                friction=(0.1, 0.25),
                gravity=9.81,
                torque_limit=(20, 8),
                armature=(0.01, 0.02),
            ),
            [
                "--exo-mass-shank",
                "0.4",
                "--exo-mass-foot",
                "1.1",
                "--friction",
                "0.1,0.25",
                "--gravity",
                "9.81",
                "--torque-limit",
                "20,8",
                "--armature",
                "0.01,0.02",
            ],
        ),
    ],
)
def test_params_are_the_cli_json(cli, kwargs, options):
    leg = exoleg.LegModel(**kwargs)
    expected = cli.json(
        "params", "--height", repr(kwargs["height"]), "--mass", repr(kwargs["mass"]), *options
    )
    p = leg.params()
    assert {"height": p.subject.height, "mass": p.subject.mass} == expected["subject"]
    assert p.density == expected["density"]
    link_keys = ("length", "segment_mass", "mass", "com", "inertia", "radius_proximal",
                 "radius_distal")
    for name in ("shank", "foot"):
        assert {k: getattr(getattr(p, name), k) for k in link_keys} == expected[name]
    thigh_keys = ("length", "mass", "radius_proximal", "radius_distal")
    assert {k: getattr(p.thigh, k) for k in thigh_keys} == expected["thigh"]
    assert p.friction.tolist() == expected["friction"]
    assert p.gravity == expected["gravity"]
    assert p.torque_limit.tolist() == expected["torque_limit"]
    assert p.armature.tolist() == expected["armature"]
    assert {k: getattr(p.coefficients, k) for k in expected["coefficients"]} == expected[
        "coefficients"
    ]
    # The typed result has every key of the CLI's JSON and nothing is left out.
    assert set(expected) == {"subject", "density", "shank", "foot", "thigh", "friction",
                             "gravity", "torque_limit", "armature", "coefficients"}


@pytest.mark.parametrize("links", [2, 3])
def test_dynamics_equal_the_cli_eval(cli, links):
    friction = (0.2, 0.4, 0.1)[:links]
    leg = exoleg.LegModel(height=1.75, mass=70.0, links=links, friction=friction)
    rng = np.random.default_rng(1)
    for _ in range(5):
        x = rng.uniform(np.tile([-3, -4], links), np.tile([3, 4], links))
        tau = rng.uniform(-10, 10, links)
        j = cli.json(
            "eval",
            *leg.cli_args,
            "--state",
            ",".join(map(repr, x.tolist())),
            "--torque",
            ",".join(map(repr, tau.tolist())),
        )
        q, qd = x[0::2], x[1::2]
        np.testing.assert_allclose(exoleg.mass_matrix(leg, q), j["M"], **TIGHT)
        np.testing.assert_allclose(exoleg.coriolis(leg, q, qd), j["coriolis"], **TIGHT)
        np.testing.assert_allclose(exoleg.gravity(leg, q), j["gravity"], **TIGHT)
        np.testing.assert_allclose(exoleg.friction(leg, qd), j["friction"], **TIGHT)
        np.testing.assert_allclose(
            exoleg.forward_dynamics(leg, q, qd, tau), j["acceleration"], **TIGHT
        )
        np.testing.assert_allclose(
            exoleg.kinetic_energy(leg, q, qd), j["energy"]["kinetic"], **TIGHT
        )
        np.testing.assert_allclose(
            exoleg.potential_energy(leg, q), j["energy"]["potential"], **TIGHT
        )
        xdot = exoleg.state_derivative(leg, x, tau)
        np.testing.assert_allclose(xdot[0::2], qd, **TIGHT)
        np.testing.assert_allclose(xdot[1::2], j["acceleration"], **TIGHT)


@pytest.mark.parametrize("integrator", ["cvode-bdf", "rk4", "dopri5", "dop853", "taylor"])
def test_simulate_equals_the_cli(cli, tmp_path: pathlib.Path, integrator):
    leg = exoleg.LegModel(height=1.90, mass=90.0)
    sim = exoleg.simulate(
        leg,
        state=(-1.0, 0.5, 0.2, 0.0),
        torque=(1.0, 0.5),
        t_end=2.0,
        dt_out=0.01,
        integrator=integrator,
    )
    out = tmp_path / "cli.csv"
    cli.run(
        "simulate",
        "--height",
        "1.9",
        "--mass",
        "90",
        "--state",
        "-1.0,0.5,0.2,0.0",
        "--torque",
        "1.0,0.5",
        "--t-end",
        "2",
        "--dt-out",
        "0.01",
        "--integrator",
        integrator,
        "--output",
        str(out),
    )
    ref = csv_rows(out.read_text())
    assert sim.t.shape == (201,) and sim.x.shape == (201, 4) and sim.tau.shape == (201, 2)
    mine = np.column_stack([sim.t, sim.x, sim.tau, sim.energy])
    np.testing.assert_allclose(mine, ref, rtol=1e-9, atol=1e-12)  # the CSV has 10-15 digits
    sim.to_csv(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_text() == out.read_text()
    assert sim.stats.method == integrator and sim.stats.steps > 0


def test_simulate_defaults_are_the_clis(cli, tmp_path):
    leg = exoleg.LegModel(height=1.70, mass=65.0)
    sim = exoleg.simulate(leg)
    out = tmp_path / "cli.csv"
    cli.run("simulate", "--height", "1.7", "--mass", "65", "--output", str(out))
    sim.to_csv(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_text() == out.read_text()
    assert sim.t[-1] == 10.0 and len(sim) == 10001


def test_linearize_and_equilibria_equal_the_cli(cli):
    leg = exoleg.LegModel(height=1.90, mass=90.0)
    for kw, opts in [
        ({}, []),
        (
            dict(state=(-1.2, 0.0, 0.3, 0.0), torque=(2.0, 0.5), outputs="full"),
            ["--state", "-1.2,0.0,0.3,0.0", "--torque", "2.0,0.5", "--outputs", "full"],
        ),
        (dict(equilibrium_for=(1.0, 0.5)), ["--equilibrium-for", "1.0,0.5"]),
    ]:
        r = exoleg.linearize(leg, **kw)
        j = cli.json("linearize", "--height", "1.9", "--mass", "90", *opts)
        assert list(exoleg.STATE_ORDER) == j["state_order"]
        assert list(exoleg.INPUT_ORDER) == j["input_order"]
        np.testing.assert_array_equal(r.state, j["operating_point"]["state"])
        np.testing.assert_array_equal(r.torque, j["operating_point"]["torque"])
        for key in ("A", "B", "C", "D"):
            assert isinstance(getattr(r, key), np.ndarray)
            np.testing.assert_array_equal(getattr(r, key), np.array(j[key]))
        np.testing.assert_array_equal(r.eigenvalues.real, [e["re"] for e in j["eigenvalues"]])
        np.testing.assert_array_equal(r.eigenvalues.imag, [e["im"] for e in j["eigenvalues"]])
        for key in ("controllability", "observability"):
            assert getattr(r, key).rank == j[key]["rank"]
            np.testing.assert_array_equal(getattr(r, key).singular_values,
                                          j[key]["singular_values"])
    e = exoleg.equilibria(leg, torque=(0, 1))
    j = cli.json("equilibria", "--height", "1.9", "--mass", "90", "--torque", "0,1")
    assert len(e.equilibria) == len(j["equilibria"]) > 0
    np.testing.assert_array_equal(e.torque, j["torque"])
    for a, b in zip(e.equilibria, j["equilibria"]):
        np.testing.assert_array_equal(a.angles, b["angles"])
        assert a.stable == b["stable"]
        np.testing.assert_array_equal(a.eigenvalues.real, [v["re"] for v in b["eigenvalues"]])
    assert e.max_ankle_torque == j["max_ankle_torque"]
    # Physics: at each equilibrium the gravity torque is the applied torque.
    for b in e.equilibria:
        np.testing.assert_allclose(exoleg.gravity(leg, b.angles), [0, 1], atol=1e-9)


def test_control_session_is_the_cli_csv(cli, tmp_path):
    leg = exoleg.LegModel(height=1.75, mass=70.0)
    s = exoleg.control(
        leg, controller="lqr", reference="sine:knee=70,period=2", t_end=1.0, plant="rk4"
    )
    p = cli.run(
        "control",
        "--height",
        "1.75",
        "--mass",
        "70",
        "--controller",
        "lqr",
        "--reference",
        "sine:knee=70,period=2",
        "--t-end",
        "1.0",
        "--plant",
        "rk4",
    )
    s.to_csv(tmp_path / "s.csv")
    assert (tmp_path / "s.csv").read_text() == p.stdout
    assert s.columns == (
        "t",
        "theta1",
        "omega1",
        "theta2",
        "omega2",
        "ref_theta1",
        "ref_theta2",
        "tau1",
        "tau2",
        "clipped",
        "fault",
    )
    assert s.t.shape == s.tau1.shape and s.t[0] == 0.0
    # The summary is the library's: the numbers of `exoleg control --json`.
    j = cli.json("control", "--height", "1.75", "--mass", "70", "--controller", "lqr",
                 "--reference", "sine:knee=70,period=2", "--t-end", "1.0", "--plant", "rk4")
    assert s.summary.rms_tracking_error.tolist() == j["rms_tracking_error"]
    assert s.summary.peak_torque.tolist() == j["peak_torque"]
    assert s.summary.saturated_ticks == j["saturated_ticks"]
    assert s.summary.clipped_ticks == j["clipped_ticks"]
    assert s.summary.fault == j["fault"] and s.reference == j["reference"]
    # The peak torque is the rows' largest |tau| (the summary agrees with the arrays).
    assert s.summary.peak_torque.tolist() == [np.abs(s.tau1).max(), np.abs(s.tau2).max()]


# ---- broadcasting ----


def test_broadcasting_shapes_and_values():
    leg = exoleg.LegModel(height=1.80, mass=80.0)
    rng = np.random.default_rng(2)
    q = rng.uniform(-3, 3, (5, 1, 2))
    qd = rng.uniform(-3, 3, (3, 2))
    tau = np.array([1.0, -0.5])
    qdd = exoleg.forward_dynamics(leg, q, qd, tau)
    assert qdd.shape == (5, 3, 2) and qdd.dtype == np.float64
    for i in range(5):
        for j in range(3):
            np.testing.assert_array_equal(
                qdd[i, j], exoleg.forward_dynamics(leg, q[i, 0], qd[j], tau)
            )
    assert exoleg.inverse_dynamics(leg, q, qd, qdd).shape == (5, 3, 2)
    assert exoleg.mass_matrix(leg, q).shape == (5, 1, 2, 2)
    assert exoleg.mass_matrix(leg, [0.1, 0.2]).shape == (2, 2)
    assert exoleg.total_energy(leg, q, qd).shape == (5, 3)
    assert exoleg.total_energy(leg, [0.0, 0.0], [0.0, 0.0]).shape == ()
    assert exoleg.gravity(leg, np.zeros((0, 2))).shape == (0, 2)
    x = rng.uniform(-2, 2, (4, 1, 4))
    assert exoleg.state_derivative(leg, x, rng.uniform(-1, 1, (6, 2))).shape == (4, 6, 4)
    # A million states in one call.
    big = rng.uniform(-3, 3, (1_000_000, 2))
    assert exoleg.forward_dynamics(leg, big, big, [0, 0]).shape == (1_000_000, 2)


def test_batches_agree_on_every_isa_the_cpu_runs():
    """forward/inverse dynamics and the energy are one batch call (dynamics/batch.hpp); every
    ISA this CPU runs gives the same numbers to rounding, and the torques come back."""
    leg = exoleg.LegModel(height=1.70, mass=65.0)
    rng = np.random.default_rng(5)
    q = rng.uniform(-3, 3, (10_001, 2))
    qd = rng.uniform(-10, 10, (10_001, 2))
    tau = rng.uniform(-15, 15, (10_001, 2))
    default = exoleg.simd_isa()
    assert default in ("baseline", "avx2", "avx512")
    results = {}
    try:
        for isa in ("baseline", "avx2", "avx512"):
            try:
                assert exoleg.simd_isa(isa) == isa
            except ValueError as e:
                assert "not supported by this CPU" in str(e)
                continue
            qdd = exoleg.forward_dynamics(leg, q, qd, tau)
            back = exoleg.inverse_dynamics(leg, q, qd, qdd)
            np.testing.assert_allclose(back, tau, rtol=0, atol=1e-9)
            results[isa] = (qdd, exoleg.total_energy(leg, q, qd))
    finally:
        exoleg.simd_isa(default)
    base_qdd, base_e = results["baseline"]
    for qdd, e in results.values():
        np.testing.assert_allclose(qdd, base_qdd, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(e, base_e, rtol=1e-13, atol=1e-13)
    with pytest.raises(ValueError, match="unknown; allowed: baseline, avx2, avx512"):
        exoleg.simd_isa("avx3")
    assert exoleg.simd_isa() == default


def test_results_are_copies():
    leg = exoleg.LegModel(height=1.80, mass=80.0)
    q = np.zeros((3, 2))
    g1 = exoleg.gravity(leg, q)
    g1[:] = 7
    np.testing.assert_array_equal(exoleg.gravity(leg, q)[0], exoleg.gravity(leg, [0.0, 0.0]))


# ---- bad input: ValueError naming the argument, its value and the allowed range ----


@pytest.mark.parametrize(
    "kwargs, words",
    [
        (dict(height=3.0, mass=70), ["height", "= 3", "[0.5, 2.5]"]),
        (dict(height=1.7, mass=2), ["mass", "= 2", "[5, 300]"]),
        (dict(height=float("nan"), mass=70), ["height", "nan"]),
        (dict(height=1.7, mass=70, friction=(0.3, -1)), ["friction (b2)", "-1", "allowed"]),
        (dict(height=1.7, mass=70, friction=(0.3, 0.3, 0.3)), ["friction", "expected 2"]),
        (dict(height=1.7, mass=70, torque_limit=(15, float("inf"))), ["torque_limit", "inf"]),
        (dict(height=1.7, mass=70, gravity=-9.8), ["gravity", "-9.8", "allowed"]),
        (dict(height=1.7, mass=70, exo_mass_foot="heavy"), ["exo_mass_foot", "'heavy'"]),
    ],
)
def test_model_value_errors(kwargs, words):
    with pytest.raises(ValueError) as e:
        exoleg.LegModel(**kwargs)
    for w in words:
        assert w in str(e.value), (w, str(e.value))
    assert "--" not in str(e.value)


def test_call_value_errors():
    leg = exoleg.LegModel(height=1.7, mass=70)
    cases = [
        (lambda: exoleg.simulate(leg, t_end=-1), ["t_end", "-1", "allowed"]),
        (lambda: exoleg.simulate(leg, dt_out=0), ["dt_out", "allowed"]),
        (lambda: exoleg.simulate(leg, rtol=float("nan")), ["rtol", "nan"]),
        (lambda: exoleg.simulate(leg, state=(0, 0, 0)), ["state", "expected 4"]),
        (lambda: exoleg.simulate(leg, integrator="euler"), ["integrator", "euler"]),
        (
            lambda: exoleg.forward_dynamics(leg, [0, np.nan], [0, 0], [0, 0]),
            ["q[1]", "nan", "finite"],
        ),
        (lambda: exoleg.forward_dynamics(leg, [0, 0, 0], [0, 0], [0, 0]), ["q", "(..., 2)"]),
        (
            lambda: exoleg.forward_dynamics(leg, np.zeros((3, 2)), np.zeros((4, 2)), [0, 0]),
            ["broadcast", "q (3, 2)", "qd (4, 2)"],
        ),
        (lambda: exoleg.equilibria(leg, torque=(0, 50)), ["torque (ankle)", "50"]),
        (lambda: exoleg.linearize(leg, outputs="some"), ["outputs", "some"]),
        (lambda: exoleg.control(leg, controller="magic"), ["controller", "magic"]),
        (lambda: exoleg.control(leg, controller="pd-gravity", t_end=0), ["t_end"]),
    ]
    for call, words in cases:
        with pytest.raises(ValueError) as e:
            call()
        for w in words:
            assert w in str(e.value), (w, str(e.value))


# ---- physics (hypothesis) ----

finite = st.floats(-4.0, 4.0, allow_nan=False)
vec2 = st.tuples(finite, finite)
subject = st.tuples(st.floats(0.6, 2.4), st.floats(10.0, 250.0))


@settings(max_examples=200, deadline=None)
@given(subject, vec2, vec2, st.tuples(st.floats(-50, 50), st.floats(-50, 50)))
def test_inverse_of_forward_is_the_torque(s, q, qd, tau):
    leg = exoleg.LegModel(height=s[0], mass=s[1])
    qdd = exoleg.forward_dynamics(leg, q, qd, tau)
    back = exoleg.inverse_dynamics(leg, q, qd, qdd)
    np.testing.assert_allclose(back, tau, rtol=1e-10, atol=1e-9)


@settings(max_examples=200, deadline=None)
@given(subject, vec2, vec2, st.tuples(st.floats(-20, 20), st.floats(-20, 20)))
def test_power_balance(s, q, qd, tau):
    """dE/dt along the flow = qd' (tau - B qd): the power of the motors minus friction
    (central difference of the total energy along xdot)."""
    leg = exoleg.LegModel(height=s[0], mass=s[1])
    x = np.array([q[0], qd[0], q[1], qd[1]])
    xdot = exoleg.state_derivative(leg, x, tau)
    h = 1e-6
    xp, xm = x + h * xdot, x - h * xdot
    de = (
        exoleg.total_energy(leg, xp[[0, 2]], xp[[1, 3]])
        - exoleg.total_energy(leg, xm[[0, 2]], xm[[1, 3]])
    ) / (2 * h)
    power = float(np.dot(qd, np.asarray(tau) - exoleg.friction(leg, qd)))
    scale = 1.0 + abs(power) + float(np.abs(xdot).max()) * float(exoleg.mass_matrix(leg, q).max())
    assert abs(de - power) <= 1e-5 * scale


# ---- against Pinocchio ----


def pinocchio_model(leg: exoleg.LegModel):
    pin = pytest.importorskip("pinocchio")
    p = leg.params()
    model = pin.Model()
    model.gravity.linear = np.array([0.0, -p.gravity, 0.0])
    placement = pin.SE3.Identity()
    parent = 0
    names = ("thigh", "shank", "foot")[3 - leg.links:]  # links=3: the hip's thigh first
    for name in names:
        link = getattr(p, name)
        joint = model.addJoint(parent, pin.JointModelRZ(), placement, name)
        inertia = pin.Inertia(
            link.mass, np.array([link.com, 0.0, 0.0]), np.diag([0.0, 0.0, link.inertia])
        )
        model.appendBodyToJoint(joint, inertia, pin.SE3.Identity())
        placement = pin.SE3(np.eye(3), np.array([link.length, 0.0, 0.0]))
        parent = joint
    return pin, model


@pytest.mark.parametrize("links", [2, 3])
def test_against_pinocchio_at_random_states(links):
    leg = exoleg.LegModel(height=1.90, mass=90.0, links=links)
    pin, model = pinocchio_model(leg)
    data = model.createData()
    rng = np.random.default_rng(3)
    q = rng.uniform(-math.pi, math.pi, (200, links))
    qd = rng.uniform(-5, 5, (200, links))
    qdd = rng.uniform(-20, 20, (200, links))
    tau = exoleg.inverse_dynamics(leg, q, qd, qdd) - exoleg.friction(leg, qd)
    M = exoleg.mass_matrix(leg, q)
    G = exoleg.gravity(leg, q)
    for i in range(200):
        np.testing.assert_allclose(
            tau[i], pin.rnea(model, data, q[i], qd[i], qdd[i]), rtol=1e-10, atol=1e-10
        )
        # crba fills the upper triangle.
        np.testing.assert_allclose(M[i], _sym(pin.crba(model, data, q[i])), rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(
            G[i], pin.computeGeneralizedGravity(model, data, q[i]), rtol=1e-10, atol=1e-10
        )


def _sym(m: np.ndarray) -> np.ndarray:
    m = np.array(m)
    return np.triu(m) + np.triu(m, 1).T


def test_stubs_typed_marker_and_docstrings():
    pkg = pathlib.Path(exoleg.__file__).parent
    assert (pkg / "py.typed").is_file()
    stub = (pkg / "_core.pyi").read_text()
    assert "def forward_dynamics(" in stub and "def simulate(" in stub
    assert "[rad/s^2]" in exoleg.forward_dynamics.__doc__
    assert "allowed range" in exoleg.LegModel.__doc__


def test_dormand_prince_options_and_export_equal_the_cli(cli, tmp_path):
    leg = exoleg.LegModel(height=1.90, mass=90.0)
    assert {"dopri5", "dop853"} <= set(exoleg.INTEGRATORS)
    sim = exoleg.simulate(
        leg, t_end=1.0, dt_out=0.01, integrator="dop853", rtol=1e-10, atol=1e-12, min_step=1e-12
    )
    out = tmp_path / "cli.csv"
    cli.run("simulate", "--height", "1.9", "--mass", "90", "--t-end", "1", "--dt-out", "0.01",
            "--integrator", "dop853", "--rtol", "1e-10", "--atol", "1e-12", "--min-step", "1e-12",
            "--output", str(out))
    sim.to_csv(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_text() == out.read_text()
    with pytest.raises(ValueError, match="min_step"):
        exoleg.simulate(leg, integrator="dopri5", min_step=-1)
    for fmt, f in (("urdf", exoleg.export_urdf), ("mjcf", exoleg.export_mjcf)):
        expected = cli.run("export", "--height", "1.9", "--mass", "90", "--format", fmt).stdout
        assert f(leg) == expected
        assert f(leg, tmp_path / f"leg.{fmt}") == expected
        assert (tmp_path / f"leg.{fmt}").read_text() == expected
