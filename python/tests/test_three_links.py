"""The 3-link leg in Python (LegModel(links=3): hip, knee and ankle) against the C++ CLI
(`exoleg params|export --links 3`; eval and Pinocchio: test_api.py's tests with links=3) and
the 2-link leg with the hip held."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

import exoleg

TIGHT = dict(rtol=1e-13, atol=1e-13)


def leg3(**kwargs) -> exoleg.LegModel:
    return exoleg.LegModel(height=1.75, mass=70.0, links=3, **kwargs)


def test_params_and_export_equal_the_cli(cli, tmp_path):
    leg = leg3(torque_limit=(60, 40, 20))
    assert leg.links == 3
    assert leg.cli_args[:6] == ("--height", "1.75", "--mass", "70.0", "--links", "3")
    j = cli.json("params", *leg.cli_args)
    p = leg.params()
    for name in ("thigh", "shank", "foot"):
        for key in ("length", "mass", "com", "inertia", "segment_mass", "radius_proximal",
                    "radius_distal"):
            assert getattr(getattr(p, name), key) == j[name][key], (name, key)
    np.testing.assert_array_equal(p.friction, j["friction"])
    np.testing.assert_array_equal(leg.torque_limit, j["torque_limit"])
    assert p.density == j["density"]
    for fmt, f in (("urdf", exoleg.export_urdf), ("mjcf", exoleg.export_mjcf)):
        expected = cli.run("export", *leg.cli_args, "--format", fmt).stdout
        assert 'name="hip"' in expected
        assert f(leg) == expected
        assert f(leg, tmp_path / f"leg3.{fmt}") == expected


def test_broadcasting_over_three_joints():
    leg = leg3()
    q = np.zeros((4, 1, 3))
    q[..., 0] = -math.pi / 2
    qd = np.linspace(-1, 1, 15).reshape(5, 3)
    tau = np.zeros(3)
    qdd = exoleg.forward_dynamics(leg, q, qd, tau)
    assert qdd.shape == (4, 5, 3)
    assert exoleg.mass_matrix(leg, q).shape == (4, 1, 3, 3)
    assert exoleg.kinetic_energy(leg, q, qd).shape == (4, 5)
    assert exoleg.state_derivative(leg, np.zeros((2, 6)), tau).shape == (2, 6)
    # Row by row, the same numbers.
    for i in range(4):
        for k in range(5):
            np.testing.assert_array_equal(
                qdd[i, k], exoleg.forward_dynamics(leg, q[i, 0], qd[k], tau)
            )
    # The total energy (one batch call of the closed form) is the chain's kinetic plus
    # potential energy (row loops over LegChain) to rounding.
    rng = np.random.default_rng(3)
    qr, qdr = rng.uniform(-3, 3, (101, 3)), rng.uniform(-8, 8, (101, 3))
    e = exoleg.total_energy(leg, qr, qdr)
    assert e.shape == (101,)
    np.testing.assert_allclose(
        e, exoleg.kinetic_energy(leg, qr, qdr) + exoleg.potential_energy(leg, qr),
        rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        exoleg.forward_dynamics(leg, np.zeros(2), np.zeros(3), tau)
    with pytest.raises(ValueError, match=r"x: expected an array of shape \(\.\.\., 6\)"):
        exoleg.state_derivative(leg, np.zeros(4), tau)


def test_hanging_hip_held_still_is_the_two_link_leg():
    """With the thigh hanging and still, the knee and ankle rows of M, c, G equal the 2-link
    leg's at the shank's absolute angle (theta1 + theta2)."""
    two = exoleg.LegModel(height=1.75, mass=70.0)
    three = leg3()
    rng = np.random.default_rng(7)
    q3 = rng.uniform(-3, 3, (50, 3))
    q3[:, 0] = -math.pi / 2
    qd3 = rng.uniform(-5, 5, (50, 3))
    qd3[:, 0] = 0.0
    q2 = np.stack([q3[:, 0] + q3[:, 1], q3[:, 2]], axis=-1)
    qd2 = qd3[:, 1:]
    np.testing.assert_allclose(exoleg.mass_matrix(three, q3)[:, 1:, 1:],
                               exoleg.mass_matrix(two, q2), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(exoleg.coriolis(three, q3, qd3)[:, 1:],
                               exoleg.coriolis(two, q2, qd2), rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(exoleg.gravity(three, q3)[:, 1:], exoleg.gravity(two, q2),
                               rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        (dict(links=4), "links = 4"),
        (dict(links=3, friction=(0.3, 0.3)), "friction"),
        (dict(links=3, friction=(0.3, 0.3, -1.0)), r"friction \(b3\)"),
        (dict(links=3, torque_limit=(15, 0, 15)), r"torque_limit \(knee\)"),
        (dict(links=3, exo_mass_thigh=25.0), "exo_mass_thigh"),
        (dict(exo_mass_thigh=1.0), "needs links=3"),
    ],
)
def test_value_errors(kwargs, words):
    with pytest.raises(ValueError, match=words):
        exoleg.LegModel(height=1.75, mass=70.0, **kwargs)


def test_equilibria_hold_the_leg_still_and_equal_the_cli(cli):
    leg = leg3()
    torque = (3.0, 1.0, 0.5)
    eq = exoleg.equilibria(leg, torque)
    assert len(eq) == 8
    for e in eq.equilibria:
        q = np.asarray(e.angles)
        # G(q) = tau: at rest the leg does not move (exoleg.gravity, the batched dynamics).
        np.testing.assert_allclose(exoleg.gravity(leg, q), torque, atol=1e-9)
        assert len(e.eigenvalues) == 6
    stable = [e for e in eq.equilibria if e.stable]
    assert len(stable) == 1 and stable[0] is not None
    j = cli.json("equilibria", *leg.cli_args, "--torque", "3,1,0.5")
    assert len(j["equilibria"]) == 8
    np.testing.assert_allclose(j["equilibria"][0]["angles"], eq.equilibria[0].angles, atol=0)
    assert j["equilibria"][0]["stable"] and eq.equilibria[0].stable
    with pytest.raises(ValueError, match=r"torque \(ankle\)"):
        exoleg.equilibria(leg, (0.0, 0.0, 1e3))
    with pytest.raises(ValueError, match="torque: expected 3 numbers"):
        exoleg.equilibria(leg, (0.0, 0.0))


@pytest.mark.parametrize("integrator", [i for i in exoleg.INTEGRATORS if i != "taylor"])
def test_simulate_writes_the_cli_csv(cli, tmp_path, integrator):
    leg = leg3(friction=(0.1, 0.2, 0.3))
    state = (-1.2, 0.4, 0.6, -1.0, 0.3, 2.0)
    torque = (2.0, -1.0, 0.5)
    r = exoleg.simulate(leg, state, torque, t_end=0.5, dt_out=0.1, integrator=integrator)
    assert r.x.shape == (6, 6)
    assert r.tau.shape == (6, 3)
    np.testing.assert_array_equal(r.x[0], state)
    np.testing.assert_array_equal(r.tau[-1], torque)
    path = tmp_path / "sim3.csv"
    r.to_csv(path)
    expected = cli.run("simulate", *leg.cli_args, "--state", ",".join(map(repr, state)),
                       "--torque", ",".join(map(repr, torque)), "--t-end", "0.5", "--dt-out",
                       "0.1", "--integrator", integrator).stdout
    assert path.read_text() == expected
    assert expected.startswith("t,theta1,omega1,theta2,omega2,theta3,omega3,tau1,tau2,tau3,energy\n")


def test_simulate_energy_balance():
    """With friction, dE/dt = tau . qd - b . qd^2: the energy at the end equals the start plus
    the integral of that power along the trajectory (trapezoid on a fine output grid)."""
    leg = leg3(friction=(0.2, 0.3, 0.4))
    torque = np.array([1.5, -0.5, 0.2])
    r = exoleg.simulate(leg, (-0.8, 0.0, 0.5, 0.0, 0.2, 0.0), torque, t_end=1.0, dt_out=1e-4,
                        integrator="dop853", **TIGHT)
    qd = r.x[:, 1::2]
    power = qd @ torque - (qd**2) @ np.array([0.2, 0.3, 0.4])
    work = float(np.sum((power[1:] + power[:-1]) * np.diff(r.t)) / 2)
    assert abs(r.energy[-1] - r.energy[0] - work) < 1e-6 * max(1.0, abs(work))
    assert abs(work) > 0.1


def test_simulate_refuses_taylor_and_wrong_lengths():
    leg = leg3()
    with pytest.raises(ValueError, match="taylor.*2-link leg only"):
        exoleg.simulate(leg, integrator="taylor", t_end=0.1)
    with pytest.raises(ValueError, match="state: expected 6 numbers"):
        exoleg.simulate(leg, (0.0, 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="torque: expected 3 numbers"):
        exoleg.simulate(leg, torque=(1.0, 2.0))


@pytest.mark.parametrize("outputs", ["angles", "full"])
def test_linearize_equals_the_cli(cli, outputs):
    leg = leg3(friction=(0.1, 0.2, 0.3))
    state = (-1.0, 0.5, 0.8, -1.0, 0.2, 0.0)
    torque = (1.0, 2.0, 0.5)
    lin = exoleg.linearize(leg, state, torque, outputs=outputs)
    j = cli.json("linearize", *leg.cli_args, "--state", ",".join(map(repr, state)), "--torque",
                 ",".join(map(repr, torque)), "--outputs", outputs)
    assert lin.A.shape == (6, 6) and lin.B.shape == (6, 3)
    assert lin.C.shape == ((3, 6) if outputs == "angles" else (6, 6))
    for key in ("A", "B", "C", "D"):
        np.testing.assert_array_equal(getattr(lin, key), np.array(j[key]))
    assert lin.controllability.rank == j["controllability"]["rank"] == 6
    assert len(lin.input_rank) == 3
    assert len(lin.eigenvalues) == 6


def test_linearize_at_rest_is_the_mass_stiffness_problem():
    """At the hanging rest without friction the modes are +-i w with w^2 the eigenvalues of
    M^-1 K, K = dG/dq (central differences of exoleg.gravity): the frequencies of the
    undamped leg."""
    leg = leg3(friction=(0.0, 0.0, 0.0))
    lin = exoleg.linearize(leg)
    assert np.abs(lin.eigenvalues.real).max() < 1e-9 * np.abs(lin.eigenvalues).max()
    q0 = np.array([-np.pi / 2, 0.0, 0.0])
    h = 1e-6
    K = np.column_stack([(exoleg.gravity(leg, q0 + h * e) - exoleg.gravity(leg, q0 - h * e)) / (2 * h)
                         for e in np.eye(3)])
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(exoleg.mass_matrix(leg, q0), K)).real)
    np.testing.assert_allclose(np.sort(lin.natural_frequency)[::2], np.sqrt(w2), rtol=1e-6)
    assert lin.controllability_gramian is None  # undamped: not asymptotically stable


def test_linearize_refuses_the_two_link_options():
    leg = leg3()
    with pytest.raises(ValueError, match="2-link leg only"):
        exoleg.linearize(leg, paper_style=True)
    with pytest.raises(ValueError, match=r"equilibrium_for \(hip\)"):
        exoleg.linearize(leg, equilibrium_for=(500.0, 2.0, 0.5))
    with pytest.raises(ValueError, match="equilibrium_for: expected 3"):
        exoleg.linearize(leg, equilibrium_for=(1.0, 1.0))
    with pytest.raises(ValueError, match="state: expected 6 numbers"):
        exoleg.linearize(leg, state=(0.0, 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="torque: expected finite"):
        exoleg.linearize(leg, torque=(0.0, np.nan, 0.0))


def test_linearize_at_the_equilibrium_of_a_torque_as_the_cli(cli):
    leg = leg3()
    lin = exoleg.linearize(leg, equilibrium_for=(5.0, 2.0, 0.5), outputs="full")
    j = cli.json("linearize", *leg.cli_args, "--equilibrium-for", "5,2,0.5", "--outputs", "full")
    np.testing.assert_array_equal(lin.state, j["operating_point"]["state"])
    np.testing.assert_array_equal(lin.A, j["A"])
    eq = exoleg.equilibria(leg, (5.0, 2.0, 0.5))
    np.testing.assert_allclose(lin.state[::2], eq.equilibria[0].angles, rtol=0, atol=1e-12)
    assert lin.stable


def test_control_follows_gait_and_writes_the_cli_csv(cli, tmp_path):
    leg = leg3(torque_limit=(200, 150, 100))
    run = exoleg.control(leg, "pd-gravity", "gait:period=1.1", t_end=2.2, rate=500)
    assert run.columns[5:7] == ("theta3", "omega3") and run.columns[-3:] == ("tau3", "clipped",
                                                                              "fault")
    assert len(run.t) == 1101
    s = run.summary
    assert s.fault == "none"
    assert s.patient_work_share == 0.0  # no patient in the leg
    assert np.all(np.degrees(s.rms_tracking_error_settled) < 2.0)
    # The hip carries the whole leg.
    assert s.peak_torque[0] > s.peak_torque[1] > s.peak_torque[2]
    np.testing.assert_allclose(s.rms_torque, np.sqrt(np.mean(np.stack([run.tau1, run.tau2,
                                                                        run.tau3]) ** 2, axis=1)),
                               rtol=1e-6)
    path = tmp_path / "gait.csv"
    run.to_csv(path)
    expected = cli.run("control", *leg.cli_args, "--controller", "pd-gravity", "--reference",
                       "gait:period=1.1", "--t-end", "2.2", "--rate", "500").stdout
    assert path.read_text() == expected


def test_control_lqr_follows_gait_and_writes_the_cli_csv(cli, tmp_path):
    leg = leg3(torque_limit=(200, 150, 100))
    run = exoleg.control(leg, "lqr", "gait", t_end=2.2, rate=500)
    assert run.summary.fault == "none"
    settled = np.degrees(run.summary.rms_tracking_error_settled)
    assert settled.shape == (3,) and np.all(settled < 5.0)
    path = tmp_path / "lqr.csv"
    run.to_csv(path)
    expected = cli.run("control", *leg.cli_args, "--controller", "lqr", "--reference", "gait",
                       "--t-end", "2.2", "--rate", "500").stdout
    assert path.read_text() == expected


def test_control_on_the_cvode_plant_writes_the_cli_csv(cli, tmp_path):
    leg = leg3(torque_limit=(200, 150, 100))
    run = exoleg.control(leg, "pd-gravity", "gait", t_end=0.4, rate=500, plant="cvode")
    assert run.summary.fault == "none"
    rk4 = exoleg.control(leg, "pd-gravity", "gait", t_end=0.4, rate=500)
    assert np.max(np.abs(run.theta1 - rk4.theta1)) < 1e-4
    path = tmp_path / "cvode.csv"
    run.to_csv(path)
    expected = cli.run("control", *leg.cli_args, "--controller", "pd-gravity", "--reference",
                       "gait", "--t-end", "0.4", "--rate", "500", "--plant", "cvode").stdout
    assert path.read_text() == expected


def test_control_refuses_the_two_link_options():
    leg = leg3()
    with pytest.raises(ValueError, match="initial, rom: the 2-link leg's only"):
        exoleg.control(leg, "pd-gravity", initial=(0,) * 6, rom=(0, 135, 20, 50))
    with pytest.raises(ValueError, match="is not one of gravity, pd-gravity"):
        exoleg.control(leg, "stiff", t_end=0.1)
    with pytest.raises(ValueError, match="gait: period = 0.1 is out of range"):
        exoleg.control(leg, "pd-gravity", "gait:period=0.1", t_end=0.1)


def test_pickles_as_itself():
    leg = leg3(exo_mass_thigh=1.2, friction=(0.1, 0.2, 0.3))
    back = pickle.loads(pickle.dumps(leg))
    assert back.links == 3
    assert back.cli_args == leg.cli_args
    q = np.array([-1.0, 0.5, 1.2])
    np.testing.assert_array_equal(exoleg.mass_matrix(back, q), exoleg.mass_matrix(leg, q))


@pytest.mark.parametrize("controller", ["transparent", "impedance", "assist-as-needed"])
def test_cooperative_control_writes_the_cli_csv(cli, tmp_path, controller):
    leg = leg3(torque_limit=(200, 150, 100))
    run = exoleg.control(leg, controller, "gait", t_end=2.2, rate=500)
    path = tmp_path / "coop.csv"
    run.to_csv(path)
    expected = cli.run("control", *leg.cli_args, "--controller", controller, "--reference",
                       "gait", "--t-end", "2.2", "--rate", "500").stdout
    assert path.read_text() == expected
    # The exoskeleton alone (no patient in the leg): it does all the positive work.
    assert run.summary.patient_work_share == 0.0
