"""The mission machinery: the linear-system controller block, the inertia-rate switch, the
mission file's checks, the outcome geometry, and the missions themselves."""

import math

import numpy as np
import pytest

from flightdyn.configuration import ConfigSchedule, ConfigSpec
from flightdyn.controllers import PID, LinearSystem, StateFeedback
from flightdyn.errors import InputError

from test_engine_mass import NAMES, wing_mav


@pytest.fixture(scope="module")
def navion():
    from flightdyn.io.files import load_aircraft

    return load_aircraft("navion")


TRIM = {"speed": 53.6, "altitude": 1000.0}


def test_linear_system_realising_a_pid_flies_identically(navion):
    """A PI law u = kp e + ki int(e), e = sp - theta, written as xc_dot = -(theta - sp),
    u = ki xc - kp (theta - sp): the same equations, so the same flight to round-off."""
    from flightdyn.simulation import simulate

    kp, ki, sp = -2.0, -0.5, math.radians(5)
    a = simulate(navion, duration=6, trim=TRIM, controllers=[PID("theta", "elevator", kp=kp, ki=ki, setpoint=sp)])
    b = simulate(
        navion,
        duration=6,
        trim=TRIM,
        controllers=[
            LinearSystem(
                ("theta",), ("elevator",), A=np.zeros((1, 1)), B=[[-1.0]], C=[[ki]], D=[[-kp]], reference={"theta": sp}
            )
        ],
    )
    for k in ("theta", "elevator", "altitude", "V"):
        np.testing.assert_allclose(a.history[k], b.history[k], rtol=0, atol=1e-12)
    assert abs(a.history["theta"][-1] - sp) < abs(a.history["theta"][0] - sp)  # it does track


def test_linear_system_static_gain_equals_state_feedback(navion):
    """With no states, u = D (y - y_ref) is state feedback with K = -D."""
    from flightdyn.simulation import simulate

    K = np.array([[0.0, 0.02, -0.3, -1.2]])
    states = ("u", "w", "q", "theta")
    a = simulate(navion, duration=5, trim=TRIM, controllers=[StateFeedback(states, ("elevator",), K)])
    b = simulate(
        navion,
        duration=5,
        trim=TRIM,
        controllers=[
            LinearSystem(states, ("elevator",), A=np.zeros((0, 0)), B=np.zeros((0, 4)), C=np.zeros((1, 0)), D=-K)
        ],
    )
    np.testing.assert_allclose(a.history["q"], b.history["q"], atol=1e-12)


def test_scheduled_bias_switches_like_a_step_input(navion):
    """A bias scheduled over the bus signal t with step interpolation (0 before 2 s, 0.02 rad
    after) is the open-loop elevator step of 0.02 rad at 2 s."""
    from flightdyn.inputs import Step
    from flightdyn.simulation import simulate

    sys0 = (np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[0.0]], [0.0], [0.0])
    sys1 = (np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[0.0]], [0.0], [0.02])
    blk = LinearSystem.scheduled("t", [0.0, 2.0], [sys0, sys1], inputs=("t",), controls=("elevator",))
    a = simulate(navion, duration=5, dt=0.01, trim=TRIM, controllers=[blk])
    b = simulate(navion, duration=5, dt=0.01, trim=TRIM, inputs={"elevator": Step(start=2.0, amplitude=0.02)})
    np.testing.assert_allclose(a.history["elevator"], b.history["elevator"], atol=1e-12)
    np.testing.assert_allclose(a.history["q"], b.history["q"], atol=1e-9)


@pytest.mark.parametrize(
    "kw, field",
    [
        (dict(A=np.zeros((2, 3))), "A"),
        (dict(D=np.zeros((2, 1))), "D"),
        (dict(B=[[np.nan]]), "B"),
        (dict(reference={"q": 0.0}), "reference.q"),
    ],
)
def test_linear_system_bad_shapes_are_named(navion, kw, field):
    from flightdyn.controllers import validate

    base = dict(inputs=("theta",), controls=("elevator",), A=np.zeros((1, 1)), B=[[1.0]], C=[[1.0]], D=[[0.0]])
    base.update(kw)
    with pytest.raises(InputError, match=field.replace(".", r"\.")):
        validate([LinearSystem(**base)], navion)


def test_without_inertia_rates_the_angular_momentum_changes_by_the_dropped_term():
    """Torque-free, the wings morphing: with the I_dot w term the inertial angular momentum
    R I w is conserved (tests/test_engine_mass.py); without it the body obeys
    I w_dot + w x I w = 0, so d(R I w)/dt = R I_dot w: the change of H over the flight equals
    the integral of R I_dot w along it (trapezoid rule)."""
    from flightdyn.aero.base import Reference
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
    from flightdyn.aircraft import Aircraft
    from flightdyn.dynamics import Environment, initial_state
    from flightdyn.frames import euler_to_quat, quat_to_dcm
    from flightdyn.simulation import StopCriteria, simulate

    ref = Reference(0.2, 0.8, 0.25)
    model = wing_mav()
    ac = Aircraft(
        "morphing body",
        ref,
        model,
        DerivativeModel(StabilityDerivatives(), ref),
        configuration={n: ConfigSpec(n, -0.6, 0.6) for n in NAMES},
    )
    sched = ConfigSchedule.linear(
        NAMES, [0.0, 1.0, 2.0], [[0, 0, 0, 0], [0.5, -0.3, 0.2, 0.4], [0, 0, 0, 0]], smooth=True
    )
    x0 = initial_state(altitude=1000.0, p=3.0, q=-1.5, r=2.0)
    res = simulate(
        ac,
        x0=x0,
        duration=2.0,
        dt=0.0005,
        env=Environment(gravity=0.0),
        config=sched,
        inertia_rates=False,
        stop=StopCriteria(altitude_min=-1e9, speed_max=1e9, rate_max=1e9),
    )
    assert res.compiled
    h = res.history
    cfg, rate = sched.sample(h.t)
    H, G = [], []
    for i in range(len(h.t)):
        R = quat_to_dcm(euler_to_quat(h["phi"][i], h["theta"][i], h["psi"][i])).T
        s = model.state(h.t[i], dict(zip(NAMES, cfg[i])), dict(zip(NAMES, rate[i])))
        w = np.array([h["p"][i], h["q"][i], h["r"][i]])
        H.append(R @ s.inertia @ w)
        G.append(R @ s.inertia_rate @ w)
    H, G = np.array(H), np.array(G)
    dH = H[-1] - H[0]
    integral = np.trapezoid(G, h.t, axis=0)
    assert np.linalg.norm(dH) > 1e-3 * np.linalg.norm(H[0])  # the term matters here
    np.testing.assert_allclose(dH, integral, atol=1e-6 * np.linalg.norm(H[0]))


# ------------------------------------------------------------------------------ mission files
DIVE = """
mission: dive
start: {altitude: 30 m}
thrust: 2 N
duration: 3 s
nodes: {from: 0 deg, to: 30 deg, step: 5 deg}
controller: {altitude_command: 20 m}
segments: [{at: 0 s, to: 30 deg}, {at: 1.5 s, to: 0 deg}]
schedules:
  fast: {form: stepped, step: 5 deg, rate: 60 deg/s, dwell: 0.1 s}
  continuous: {form: continuous, rate: 30 deg/s}
buildings:
  - {name: block, north: [60 m, 75 m], east: [-20 m, 20 m], height: [0 m, 40 m]}
window: {building: block, north: 60 m, east: 0 m, height: 20 m, size: 1 m}
"""


def _write(tmp_path, text):
    p = tmp_path / "m.yaml"
    p.write_text(text)
    return str(p)


def test_mission_file_reads(tmp_path):
    from flightdyn.morphing.mission import load_mission

    m = load_mission(_write(tmp_path, DIVE))
    assert m.kind == "dive" and m.window.axis == 0 and m.window.side == -1
    assert len(m.nodes) == 7 and math.isclose(m.altitude_command, 20.0)


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("window: {building: block, north: 60 m", "window: {building: block, north: 61 m", "window"),
        ("height: 20 m, size: 1 m}", "height: 39.8 m, size: 1 m}", "window"),
        ("window: {building: block,", "window: {building: tower,", "window.building"),
        (
            "  - {name: block, north: [60 m, 75 m], east: [-20 m, 20 m], height: [0 m, 40 m]}",
            "  - {name: block, north: [60 m, 75 m], east: [-20 m, 20 m], height: [0 m, 40 m]}\n"
            "  - {name: annex, north: [70 m, 90 m], east: [10 m, 30 m], height: [0 m, 10 m]}",
            r"buildings\[1\]",
        ),
        ("rate: 30 deg/s}", "rate: .nan deg/s}", r"schedules\.continuous\.rate"),
        ("rate: 60 deg/s,", "rate: 0 deg/s,", r"schedules\.fast\.rate"),
        ("{at: 1.5 s, to: 0 deg}", "{at: 1.5 s, to: 45 deg}", r"segments\[1\]\.to"),
        ("thrust: 2 N", "thrust: 2 N\nthrus: 3 N", "thrus"),
    ],
)
def test_bad_mission_files_are_refused_naming_the_field(tmp_path, old, new, field):
    from flightdyn.morphing.mission import load_mission

    assert old in DIVE
    with pytest.raises(InputError, match=field):
        load_mission(_write(tmp_path, DIVE.replace(old, new)))


def test_stepped_and_continuous_profiles(tmp_path):
    """Stepped: 5 deg steps at 60 deg/s separated by 0.1 s dwells reach 30 deg after 6 steps
    and 5 dwells (1.0 s); continuous: 30 deg at 30 deg/s in 1 s; then back from 1.5 s."""
    from flightdyn.morphing.mission import load_mission, profile

    m = load_mission(_write(tmp_path, DIVE))
    t, d = profile(m, "fast")
    i = int(np.argmax(d))
    assert math.isclose(t[i], 6 * 5 / 60 + 5 * 0.1, abs_tol=1e-12) and math.isclose(d[i], math.radians(30))
    steps = np.diff(d)
    assert np.all(np.isclose(np.abs(steps[np.abs(steps) > 0]), math.radians(5)))
    t, d = profile(m, "continuous")
    np.testing.assert_allclose(np.interp([0.5, 1.0, 1.5, 2.0, 2.5], t, d), np.radians([15, 30, 30, 15, 0]), atol=1e-12)


def test_outcome_geometry():
    """Straight paths at a wall: through the window, beside it, over the building, and a
    path that turns away before the wall."""
    from flightdyn.morphing.mission import Building, Mission, Window, judge

    b = Building("wall", np.array([10.0, -5.0, 0.0]), np.array([12.0, 5.0, 8.0]))
    w = Window("wall", np.array([10.0, 1.0, 4.0]), 1.0, 0, -1)
    m = Mission("t", "dive", "t", {}, 2.0, 1.0, 0.01, (0.0,), (), {}, (b,), w)
    t = np.linspace(0, 1, 11)

    def path(e, h):
        return np.column_stack([np.linspace(0, 20, 11), np.full(11, e), np.full(11, h)])

    o = judge(t, path(1.3, 4.2), m)
    assert o.outcome == "hit-window" and math.isclose(o.miss_distance, math.hypot(0.3, 0.2))
    assert math.isclose(o.time, 0.5) and o.point[0] == pytest.approx(10.0)
    o = judge(t, path(2.0, 4.0), m)
    assert o.outcome == "hit-building" and math.isclose(o.miss_distance, 1.0)
    o = judge(t, path(0.0, 9.0), m)
    assert o.outcome == "miss" and math.isclose(o.miss_distance, math.hypot(1.0, 5.0))
    assert math.isclose(o.closest_approach, math.hypot(1.0, 5.0))
    away = np.column_stack([np.r_[np.linspace(0, 8, 6), np.linspace(8, 0, 5)], np.zeros(11), np.full(11, 4.0)])
    o = judge(t, away, m)
    assert o.outcome == "miss" and o.miss_distance is None and math.isclose(o.closest_approach, math.hypot(2, 1))


# ------------------------------------------------------------------------------ the missions
@pytest.fixture(scope="module")
def dive():
    from flightdyn.morphing.mission import design, load_mission

    m = load_mission("dive")
    return m, design(m)


def test_mission_outcome_is_identical_run_to_run(dive):
    from flightdyn.morphing.mission import fly

    m, des = dive
    a, b = fly(m, "fast", des=des), fly(m, "fast", des=des)
    assert a.outcome == b.outcome
    np.testing.assert_array_equal(a.position, b.position)


def test_lpv_matches_the_nonlinear_flight_for_a_small_command(dive):
    """A 1 m altitude step, wings fixed: the linear models at the trim and the nonlinear
    6-DOF airplane with the same controller fly the same path to within 1 % of the step."""
    from dataclasses import replace

    from flightdyn.morphing.mission import fly

    m, des = dive
    small = replace(m, altitude_command=m.start["altitude"] - 1.0)
    des = replace(des, controller=replace(des.controller, altitude_command=small.altitude_command))
    a, b = fly(small, "straight", des=des), fly(small, "straight", des=des, model="lpv")
    n = min(len(a.t), len(b.t))
    assert np.ptp(a.channels["altitude"][:n]) > 0.9
    assert np.max(np.abs(a.channels["altitude"][:n] - b.channels["altitude"][:n])) < 0.01


def test_dive_controller_design_is_the_lqr_of_the_short_period_model(dive):
    """The tracker gains solve the Riccati equation of the augmented short-period model
    (recomputed here with scipy from the node's linear model and the documented weights), and
    the feedforward makes the short-period loop's steady pitch rate equal its command."""
    import scipy.linalg as sla

    from flightdyn.analysis.control_design import bryson
    from flightdyn.morphing.control import TRACKER_LIMITS

    m, des = dive
    g = des.controller.nominal
    node = next(n for n in des.controller.nodes if n.d == g.d)
    sub = node.ss.subsystem(["w", "q"], ["elevator"])
    A = np.block([[sub.A, np.zeros((2, 1))], [np.array([[0.0, -1.0]]), np.zeros((1, 1))]])
    B = np.vstack([sub.B, [[0.0]]])
    w = bryson(TRACKER_LIMITS)
    Q, R = np.diag([w["w"], w["q"], w["integral_q"]]), np.array([[w["elevator"]]])
    P = sla.solve_continuous_are(A, B, Q, R)
    K = np.linalg.solve(R, B.T @ P)[0]
    np.testing.assert_allclose([g.Kw, g.Kq, g.Ki], K, rtol=1e-6)
    Acl = sub.A - sub.B @ np.array([[g.Kw, g.Kq]])
    q_ss = -(np.linalg.solve(Acl, sub.B[:, 0] * g.k))[1]
    assert math.isclose(q_ss, 1.0, rel_tol=1e-9)


def test_mission_cli_json_and_files(tmp_path):
    import json

    from typer.testing import CliRunner

    from flightdyn.cli import app

    r = CliRunner().invoke(
        app, ["mission", "dive", "morphing-mav", "--schedule", "straight", "--json", "--out", str(tmp_path)]
    )
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    assert d["outcome"] in ("hit-window", "hit-building", "miss")
    assert d["histories"] == ["history_straight.csv"] and (tmp_path / "history_straight.csv").is_file()
    assert d["outcome"] == "hit-window" and d["miss_distance"] < 0.5 * math.sqrt(2)
    head = (tmp_path / "history_straight.csv").read_text().splitlines()[0]
    assert "theta [deg]" in head and "altitude [m]" in head


def test_mission_cli_bad_input_exits_2(tmp_path, capsys):
    from flightdyn.cli import main

    bad = tmp_path / "bad.yaml"
    bad.write_text(
        DIVE.replace(
            "  - {name: block,",
            "  - {name: annex, north: [70 m, 90 m], east: [0 m, 30 m], height: [0 m, 10 m]}\n  - {name: block,",
        )
    )
    assert main(["mission", "dive", "--file", str(bad), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "buildings[1]" in err and "overlap" in err
    assert main(["mission", "climb"]) == 2
    assert "dive or turn" in capsys.readouterr().err
    assert main(["mission", "turn", "--schedule", "quick"]) == 2
    assert "--schedule" in capsys.readouterr().err


def test_symmetric_dive_keeps_the_lateral_states_at_zero(dive):
    """The thesis (sec. 3.4.4): in the symmetric dive the products of inertia that couple the
    longitudinal and lateral motion cancel, so the lateral-directional states stay at zero,
    however fast the wings move."""
    from flightdyn.morphing.mission import fly

    m, des = dive
    r = fly(m, "fast", des=des)
    assert np.ptp(r.channels["d"]) > math.radians(25)
    for k in ("v", "p", "r", "phi", "beta"):
        assert np.max(np.abs(r.channels[k])) < 1e-9, k
    assert np.max(np.abs(r.channels["east"])) < 1e-9
