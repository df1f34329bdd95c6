"""exoleg.excite and exoleg.identify: the CLI's `excite` and `identify` from Python.

End to end as tests/cli/test_cli_identify.cpp does it through the tool: an excitation designed
for the leg we believe in (1.75 m, 70 kg), a controlled session that tracks it on another leg
(the plant: 1.90 m, 90 kg, other friction), then identification from the session's log, which
must find the plant's parameters (the model's coefficients of the plant, not anything the
identification computed). Then the limits the excitation promises, the equality with the CLI,
and bad input.
"""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest

import exoleg

BELIEVED = dict(height=1.75, mass=70.0, friction=(0.5, 0.2))
PLANT = dict(height=1.90, mass=90.0, friction=(0.5, 0.2))
NAMES = ("k1", "k4", "k5", "g1", "g2", "b1", "b2")


def base_parameters(leg: exoleg.LegModel) -> dict:
    """k1, k4, k5 [kg m^2], g1, g2 [N m], b1, b2 [N m s/rad] of a model (`exoleg params`)."""
    c = leg.params().coefficients
    b1, b2 = leg.params().friction
    return dict(k1=c.k1, k4=c.k4, k5=c.k5, g1=c.g1, g2=c.g2, b1=b1, b2=b2)


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    """(the excitation, its CSV path, the controlled session on the plant leg)."""
    d = tmp_path_factory.mktemp("ident")
    leg = exoleg.LegModel(**BELIEVED)
    traj = d / "traj.csv"
    ex = exoleg.excite(leg, duration=10, harmonics=3, output=traj)
    s = exoleg.control(
        leg,
        controller="pd-gravity",
        reference=f"mirror:{traj},cutoff=20",
        plant_height=PLANT["height"],
        plant_mass=PLANT["mass"],
        t_end=10.0,
    )
    return ex, traj, s


def test_identify_recovers_the_plant_from_a_package_session(session):
    _, _, s = session
    j = exoleg.identify(s, height=BELIEVED["height"], mass=BELIEVED["mass"], cutoff=5)
    assert isinstance(j, exoleg.Identification)
    assert set(j.parameters) == set(j.std_errors) == set(j.prior) == set(NAMES)
    truth = base_parameters(exoleg.LegModel(**PLANT))
    # The prior is the anthropometric leg of --height and --mass with the default options.
    believed = base_parameters(exoleg.LegModel(height=BELIEVED["height"], mass=BELIEVED["mass"]))
    for name in NAMES:
        got = j.parameters[name]
        # Within 3 % of the plant from this 10 s, 3-harmonic session (the CLI test's bound),
        # and the plant is far enough from the believed leg that the prior alone would fail.
        assert abs(got - truth[name]) < 0.03 * abs(truth[name]), (name, got, truth[name])
        assert j.std_errors[name] > 0
        assert j.prior[name] == pytest.approx(believed[name], rel=1e-12)
    assert abs(believed["g1"] - truth["g1"]) > 0.1 * truth["g1"]
    assert isinstance(j.samples, int) and j.samples >= len(NAMES)
    assert j.rms_residual.shape == (2,) and j.rms_residual.dtype == np.float64
    assert math.isfinite(j.condition_number) and j.condition_number >= 1
    # The estimate predicts the measured torques: much better than the prior does.
    assert j.predicted().shape == j.tau.shape == (len(j.t), 2)
    fit = np.sqrt(np.mean((j.predicted() - j.tau) ** 2))
    prior = np.sqrt(np.mean((j.predicted([j.prior[n] for n in NAMES]) - j.tau) ** 2))
    assert fit < 0.5 * prior, (fit, prior)


def same_numbers(want: dict) -> dict:
    """`want`'s names with its numbers to 1e-9 relative (pytest.approx, compared with ==)."""
    return {name: pytest.approx(value, rel=1e-9) for name, value in want.items()}


def test_identify_takes_a_path_a_session_or_columns_alike(session, tmp_path, cli):
    _, _, s = session
    path = tmp_path / "session.csv"
    s.to_csv(path)
    names = ("t", "theta1", "omega1", "theta2", "omega2", "tau1", "tau2")
    columns = {name: s[name] for name in names}
    args = dict(height=BELIEVED["height"], mass=BELIEVED["mass"], cutoff=5)
    a = exoleg.identify(path, **args)
    b = exoleg.identify(s, **args)
    c = exoleg.identify(columns, **args)
    # The CLI on the same file: the same numbers (one implementation), to the rounding of the
    # regressor batch's sums (ident/batch.hpp), whose fused multiply-adds are the compiler's
    # (the extension's GCC -O2, the test CLI's Clang -O0): 1e-13 of a parameter measured.
    want = cli.json(
        "identify", "--input", str(path), "--height", "1.75", "--mass", "70", "--cutoff", "5"
    )
    for r in (a,):
        assert r.parameters == same_numbers(want["parameters"])
        assert r.std_errors == same_numbers(want["std_errors"])
        assert r.condition_number == pytest.approx(want["condition_number"], rel=1e-9)
        assert r.samples == want["samples"]
        # The residuals come from the normal equations, c - 2 theta' b + theta' A theta: a
        # cancellation, so their rounding is absolute, 1e-16 of the torques' mean square over
        # the residual (2e-12 N m measured here).
        assert r.rms_residual.tolist() == pytest.approx(want["rms_residual"], rel=1e-9, abs=1e-9)
    # The session's own arrays (b, and c of its columns) are not the CSV's rounded text: close
    # to the file's result, and b and c equal to each other (the same numbers in).
    assert b.parameters == c.parameters
    for name in NAMES:
        assert b.parameters[name] == pytest.approx(want["parameters"][name], rel=1e-5)
    # Coulomb friction adds fc1, fc2.
    coulomb = exoleg.identify(path, coulomb=True, **args)
    assert set(coulomb.parameters) == set(NAMES) | {"fc1", "fc2"}


def test_excite_stays_inside_its_limits(session):
    ex, _, _ = session
    leg = exoleg.LegModel(**BELIEVED)
    rate = 200.0  # rows per second of the written trajectory
    assert len(ex) == 2001
    assert np.allclose(ex.t, np.arange(2001) / rate, rtol=0, atol=5e-7)
    deg = math.pi / 180
    margin = 5 * deg
    # The default range of motion (clinical.hpp, seated: theta1 = -knee flexion 0..135 deg,
    # theta2 = 90 deg + dorsiflexion -50..20 deg), 5 deg inside at the points the design checks
    # (100 per 5 s period: every 10th row); between them the trajectory may cross the margin a
    # little (0.06 deg measured), never the range: at least 4.5 deg inside everywhere.
    lo = np.array([-135 * deg, 40 * deg])
    hi = np.array([0 * deg, 110 * deg])
    q = np.stack([ex.theta1, ex.theta2], axis=1)
    design = q[::10]
    assert np.all(design >= lo + margin - 1e-9) and np.all(design <= hi - margin + 1e-9)
    assert np.all(q >= lo + 4.5 * deg) and np.all(q <= hi - 4.5 * deg)
    # Periodic with the base frequency's period (0.2 Hz: 5 s = 1000 rows).
    assert np.max(np.abs(ex.theta1[1000:] - ex.theta1[:-1000])) < 1e-8
    assert np.max(np.abs(ex.theta2[1000:] - ex.theta2[:-1000])) < 1e-8
    # Speed below 90 deg/s and the predicted torque below 80 % of the 15 N m motors. The design
    # checks 100 points per period; between them (and with central differences at 200 Hz) a
    # value may exceed the bound by a little: 2 %.
    qd = np.gradient(q, 1 / rate, axis=0)
    qdd = np.gradient(qd, 1 / rate, axis=0)
    assert np.max(np.abs(qd)) <= 90 * deg * 1.02
    tau = exoleg.inverse_dynamics(leg, q[2:-2], qd[2:-2], qdd[2:-2])
    assert np.max(np.abs(tau[:, 0])) <= 0.8 * 15 * 1.02
    assert np.max(np.abs(tau[:, 1])) <= 0.8 * 15 * 1.02
    # The design's point: a well-conditioned regressor.
    assert 1 <= ex.condition_number < 1e3


def test_excite_is_the_clis_file(session, tmp_path, cli):
    ex, traj, _ = session
    mine = tmp_path / "mine.csv"
    ex.to_csv(mine)
    theirs = tmp_path / "theirs.csv"
    p = cli.run(
        "excite", "--height", "1.75", "--mass", "70", "--friction", "0.5,0.2", "--duration", "10",
        "--harmonics", "3", "--output", str(theirs),
    )
    assert mine.read_text() == theirs.read_text() == pathlib.Path(traj).read_text()
    assert ex.summary == p.stdout.strip().replace(str(theirs), str(traj))
    assert f"condition number {ex.condition_number:.4g}," in p.stdout


def test_bad_input_is_named_as_the_argument_and_refused_by_the_cli_too(session, tmp_path, cli):
    """The library rejects the same values for both faces: the package's ValueError names the
    argument and the allowed range, and the CLI exits 2 on the same input."""
    _, _, s = session
    log = tmp_path / "session.csv"
    s.to_csv(log)
    leg = exoleg.LegModel(height=1.75, mass=70)
    cases = [
        (lambda: exoleg.excite(leg, duration=0.5), ["--duration", "0.5"],
         ["duration = 0.5 s", "[1, 3600] s"]),
        (lambda: exoleg.excite(leg, harmonics=0), ["--harmonics", "0"],
         ["harmonics = 0", "[1, 20]"]),
        (lambda: exoleg.excite(leg, base_frequency=5), ["--base-frequency", "5"],
         ["base_frequency = 5 Hz", "[0.01, 2] Hz"]),
        (lambda: exoleg.identify(log, height=1.75), ["--input", str(log), "--height", "1.75"],
         ["height and mass: give both"]),
        (lambda: exoleg.identify(log, prior_weight=-1),
         ["--input", str(log), "--prior-weight", "-1"], ["prior_weight = -1", "allowed"]),
        (lambda: exoleg.identify(log, cutoff=1000), ["--input", str(log), "--cutoff", "1000"],
         ["cutoff = 1000 Hz", "allowed"]),
    ]
    for call, argv, words in cases:
        with pytest.raises(ValueError) as e:
            call()
        for w in words:
            assert w in str(e.value), (w, str(e.value))
        assert "--" not in str(e.value)
        sub = "excite" if argv[0] != "--input" else "identify"
        extra = []
        if sub == "excite":
            extra = ["--height", "1.75", "--mass", "70", "--output", str(tmp_path / "x.csv")]
        p = cli.run(sub, *extra, *argv, check=False)
        assert p.returncode == 2, p.stderr
    assert not (tmp_path / "x.csv").exists()


def test_bad_logs_are_named(tmp_path, cli):
    # A missing file: the io target's reader, the CLI's, names it (as `log`, not `--input`).
    missing = tmp_path / "missing.csv"
    with pytest.raises(ValueError) as e:
        exoleg.identify(missing)
    assert str(e.value).startswith("log: ") and "cannot open" in str(e.value)
    assert str(missing) in str(e.value)
    p = cli.run("identify", "--input", str(missing), check=False)
    assert p.returncode == 2 and "cannot open" in p.stderr

    n = 2000
    t = np.arange(n) * 1e-3
    good = dict(
        t=t,
        theta1=-1.5 + 0.3 * np.sin(3 * t),
        theta2=1.5 + 0.2 * np.sin(5 * t),
        tau1=np.ones(n),
        tau2=np.full(n, 0.5),
    )
    no_theta2 = {k: v for k, v in good.items() if k != "theta2"}
    with pytest.raises(ValueError, match=r"^log: no column 'theta2'"):
        exoleg.identify(no_theta2)
    bad = dict(good)
    bad["theta1"] = good["theta1"].copy()
    bad["theta1"][5] = np.nan
    with pytest.raises(ValueError, match=r"^log\['theta1'\]\[5\] = nan is not a finite number"):
        exoleg.identify(bad)
    back = dict(good)
    back["t"] = good["t"].copy()
    back["t"][5] = back["t"][3]
    # The library's check of the samples (ident::validate): the row and its time.
    with pytest.raises(ValueError, match=r"^log: t of row 5 = 0.003 s is out of range"):
        exoleg.identify(back)
    with pytest.raises(ValueError, match=r"log\['tau2'\] has 3 values"):
        exoleg.identify(dict(good, tau2=[1.0, 2.0, 3.0]))
    with pytest.raises(TypeError, match="log: expected a path"):
        exoleg.identify(42)
    still = dict(good, theta1=np.full(n, -1.5), theta2=np.full(n, 1.5))
    with pytest.raises(ValueError, match=r"^log: motion = 0 rad is out of range"):
        exoleg.identify(still)


NAMES3 = ("K1", "K2", "K3", "h2", "h3", "h23", "g1", "g2", "g3", "b1", "b2", "b3")


def closed_form_parameters3(leg: exoleg.LegModel) -> dict:
    """K1, K2, K3, h3 [kg m^2] and g1, g2, g3 [N m] of a 3-link leg, read off its mass matrix
    and gravity torques at poses where the cosines vanish (docs/identification.md, "Three
    links": M33 = K3, M22 = K2 + 2 h3 c3, M11 = K1 + 2 h2 c2 + 2 h3 c3 + 2 h23 c23)."""
    m_q3 = exoleg.mass_matrix(leg, [0.0, 0.0, math.pi / 2])  # c3 = 0
    m_0 = exoleg.mass_matrix(leg, [0.0, 0.0, 0.0])
    h3 = (m_0[1, 1] - m_q3[1, 1]) / 2
    m_q2 = exoleg.mass_matrix(leg, [0.0, math.pi / 2, 0.0])  # c2 = c23 = 0, c3 = 1
    g = exoleg.gravity(leg, [0.0, 0.0, 0.0])  # every link horizontal
    return dict(K1=m_q2[0, 0] - 2 * h3, K2=m_q3[1, 1], K3=m_0[2, 2], h3=h3, g1=g[0] - g[1],
                g2=g[1] - g[2], g3=g[2])


def test_identify_three_links_recovers_the_plant_of_a_gait_session(tmp_path, cli):
    leg = exoleg.LegModel(height=1.75, mass=70.0, links=3, torque_limit=(300, 200, 100))
    s = exoleg.control(leg, "pd-gravity", "gait:period=1.1", t_end=11.0, plant_height=1.90,
                       plant_mass=90.0)
    path = tmp_path / "gait3.csv"
    s.to_csv(path)
    j = exoleg.identify(path, height=1.75, mass=70.0, links=3)
    assert j.links == 3
    assert tuple(j.parameters) == NAMES3 and tuple(j.prior) == NAMES3
    assert j.rms_residual.shape == (3,)
    # One implementation: the CLI's numbers on the same file.
    want = cli.json("identify", "--links", "3", "--input", str(path), "--height", "1.75",
                    "--mass", "70")
    assert j.parameters == same_numbers(want["parameters"])
    assert j.std_errors == same_numbers(want["std_errors"])
    assert j.rms_residual.tolist() == pytest.approx(want["rms_residual"], rel=1e-9, abs=1e-9)
    # The plant's parameters, read off its mass matrix and gravity (not the identification's
    # formulas): within 1 %.
    truth = closed_form_parameters3(exoleg.LegModel(height=1.90, mass=90.0, links=3))
    for name, value in truth.items():
        assert abs(j.parameters[name] - value) < 0.01 * abs(value), (name, j.parameters[name])
    # The session itself and its columns: close to the file's rounded text.
    for other in (exoleg.identify(s, height=1.75, mass=70.0, links=3),
                  exoleg.identify({c: getattr(s, c) for c in s.columns}, links=3)):
        for name in truth:
            assert other.parameters[name] == pytest.approx(j.parameters[name], rel=1e-3)
    assert j.predicted().shape == j.tau.shape == (len(j.t), 3)
    fit = np.sqrt(np.mean((j.predicted() - j.tau) ** 2))
    prior = np.sqrt(np.mean((j.predicted([j.prior[n] for n in NAMES3]) - j.tau) ** 2))
    assert fit < 0.2 * prior, (fit, prior)
    coulomb = exoleg.identify(path, links=3, coulomb=True)
    assert tuple(coulomb.parameters) == NAMES3 + ("fc1", "fc2", "fc3")
    png = tmp_path / "fit3.png"
    exoleg.identify(path, links=3, plot=png)
    assert png.read_bytes()[1:4] == b"PNG"
    with pytest.raises(ValueError, match="no column 'theta3'"):
        exoleg.identify({"t": s.t, "theta1": s.theta1, "theta2": s.theta2, "tau1": s.tau1,
                         "tau2": s.tau2}, links=3)
    with pytest.raises(ValueError, match="links = 4"):
        exoleg.identify(path, links=4)


def test_excite_three_links_then_control_on_its_mirror_then_identify(tmp_path, cli):
    leg = exoleg.LegModel(height=1.75, mass=70.0, links=3, torque_limit=(200, 150, 100))
    path = tmp_path / "traj3.csv"
    ex = exoleg.excite(leg, duration=20, harmonics=3, output=path)
    assert ex.columns == ("t", "theta1", "theta2", "theta3") and len(ex) == 4001
    # The CLI's file, byte for byte (one implementation).
    expected = cli.run("excite", *leg.cli_args, "--duration", "20", "--harmonics", "3",
                       "--output", "-").stdout
    assert path.read_text() == expected
    assert ex.summary.startswith("excitation: 3 harmonics of 0.2 Hz, condition number")
    s = exoleg.control(leg, "pd-gravity", f"mirror:{path},cutoff=20", t_end=20.0,
                       plant_height=1.90, plant_mass=90.0)
    assert s.summary.fault == "none"
    j = exoleg.identify(s, height=1.75, mass=70.0, links=3)
    truth = closed_form_parameters3(exoleg.LegModel(height=1.90, mass=90.0, links=3))
    for name, value in truth.items():
        assert abs(j.parameters[name] - value) < 0.01 * abs(value), (name, j.parameters[name])
    for name in ("b1", "b2", "b3"):  # the default friction, 0.3 N m s/rad per joint
        assert abs(j.parameters[name] - 0.3) < 0.015, (name, j.parameters[name])
