"""Controllers with states on the compiled engine: closed-loop physics, closed forms, the
anti-windup and the refusals of bad designs."""

import numpy as np
import pytest

from flightdyn.controllers import PID, FirstOrderFilter, GainSchedule, Integrator, StateFeedback, from_spec, validate
from flightdyn.errors import InputError
from flightdyn.simulation import simulate

TRIM = {"speed": 53.64, "altitude": 1000.0}


def test_pid_holds_pitch_attitude_with_zero_steady_error(navion):
    """theta held 3 deg above trim by the elevator: the integral action removes the
    steady-state error (e = setpoint - theta -> 0); without ki a proportional loop leaves one."""
    from flightdyn.analysis.trim import trim

    th0 = float(trim(navion, TRIM["speed"], TRIM["altitude"]).theta)
    sp = th0 + np.radians(3.0)
    # elevator trailing edge down pitches nose down: negative gains
    pid = PID("theta", "elevator", kp=-2.0, ki=-1.0, kd=-0.5, setpoint=sp)
    res = simulate(navion, duration=60.0, trim=TRIM, controllers=[pid])
    assert res.compiled
    th = res.history["theta"]
    assert abs(th[-1] - sp) < np.radians(0.01)
    assert np.max(np.abs(th[res.history.t > 40] - sp)) < np.radians(0.02)
    p_only = simulate(navion, duration=60.0, trim=TRIM, controllers=[PID("theta", "elevator", kp=-2.0, setpoint=sp)])
    assert abs(p_only.history["theta"][-1] - sp) > np.radians(0.2)
    # the applied elevator is recorded in the history (trim value + PID output, clipped)
    assert np.ptp(res.history["elevator"]) > np.radians(0.5)


def test_pid_anti_windup_freezes_the_integrator_at_the_limit(navion):
    """An unreachable setpoint drives the elevator to its output limit; conditional
    integration keeps the integrator from winding up, so the loop leaves the limit at once
    when the setpoint comes back within reach."""
    lo = -np.radians(3.0)
    pid = PID("theta", "elevator", kp=-2.0, ki=-1.0, setpoint=np.radians(25.0), output_min=lo, name="hold")
    res = simulate(navion, duration=20.0, trim=TRIM, controllers=[pid])
    el = res.history["elevator"]
    assert np.min(el) >= lo - 1e-12
    assert np.mean(np.isclose(el, lo)) > 0.5  # it sits on the limit
    xi = res.controller_states["hold.integral"]
    assert np.all(np.isfinite(xi))
    # frozen while saturated: the integral stays far below e * t
    assert np.max(np.abs(xi)) < 0.2 * np.radians(25.0) * 20.0


def test_first_order_filter_matches_its_closed_form(navion):
    """A filter of the ramp t: y = t - tau (1 - exp(-t/tau)) from y(0) = 0."""
    tau = 0.7
    f = FirstOrderFilter("t", "t_lag", tau, name="lag")
    res = simulate(navion, duration=5.0, dt=0.01, trim=TRIM, controllers=[f])
    t = res.history.t
    np.testing.assert_allclose(res.controller_states["lag.t_lag"], t - tau * (1 - np.exp(-t / tau)), rtol=0, atol=1e-9)


def test_switched_gains_act_only_after_the_switch(navion):
    """A state-feedback block whose gain set switches at t = 5 s (step schedule on t): the
    controls equal the trim before, the feedback law after."""
    K = np.array([[0.0, 0.0, -0.5, -2.0]])
    sched = GainSchedule("t", (0.0, 5.0), np.stack([np.zeros_like(K), K]), interpolation="step")
    sf = StateFeedback(("u", "w", "q", "theta"), ("elevator",), K, schedule=sched)
    pulse = {"elevator": __import__("flightdyn.inputs", fromlist=["Pulse"]).Pulse(1.0, 0.5, 0.02)}
    res = simulate(navion, duration=10.0, trim=TRIM, controllers=[sf], inputs=pulse)
    h = res.history
    base = res.initial_controls["elevator"]
    before = (h.t < 4.99) & ((h.t < 0.99) | (h.t > 1.51))
    np.testing.assert_allclose(h["elevator"][before], base, atol=1e-15)
    after = h.t > 5.01
    expect = base - (K[0, 2] * (h["q"] - h["q"][0]) + K[0, 3] * (h["theta"] - h["theta"][0]))
    np.testing.assert_allclose(h["elevator"][after], expect[after], atol=1e-12)


def test_lqr_altitude_hold_flies_the_design(navion_textbook):
    """The LQR design with integral action on the linearised model (python-control) flown by
    the nonlinear 6-DOF: a 20 m altitude step is captured with no steady-state error."""
    from flightdyn.analysis.control_design import lqr
    from flightdyn.analysis.linearize import linearize
    from flightdyn.analysis.trim import trim

    ac = navion_textbook
    tr = trim(ac, TRIM["speed"], TRIM["altitude"])
    d = lqr(
        linearize(ac, tr, position=True),
        states=["u", "w", "q", "theta", "altitude"],
        inputs=["elevator", "throttle"],
        integrators=[{"measure": "altitude", "setpoint": 1020.0}],
    )
    spec = d.controller_spec()
    blocks = from_spec([spec], ac)
    res = simulate(ac, duration=60.0, trim=TRIM, controllers=blocks, output_rate=10.0)
    h = res.history["altitude"]
    assert abs(h[-1] - 1020.0) < 0.1
    assert np.max(h) < 1020.0 + 5.0  # a modest overshoot
    assert np.diff(res.history.t)[1] == pytest.approx(0.1)


def test_output_rate_records_the_same_trajectory(navion):
    full = simulate(navion, duration=30.0, trim=TRIM, inputs={"elevator": 0.01})
    thin = simulate(navion, duration=30.0, trim=TRIM, inputs={"elevator": 0.01}, output_rate=10.0)
    assert len(thin.history.t) == 301
    idx = np.searchsorted(full.history.t, thin.history.t)
    for ch in ("altitude", "theta", "V", "nz", "elevator"):
        np.testing.assert_allclose(thin.history[ch], full.history[ch][idx], rtol=0, atol=1e-12)


# ------------------------------------------------------------------ bad designs
@pytest.mark.parametrize(
    "block, field, words",
    [
        (PID("thetta", "elevator", kp=-1.0), "controllers[0].measure", "measurable signal"),
        (PID("theta", "elevon", kp=-1.0), "controllers[0].control", "control of"),
        (PID("nz", "elevator", kp=-1.0), "controllers[0].measure", "algebraic loop"),
        (PID("theta", "elevator", kp=float("nan")), "controllers[0].kp", "finite"),
        (StateFeedback(("u", "q"), ("elevator",), np.zeros((1, 3))), "controllers[0].K", "1 rows"),
        (
            StateFeedback(("u", "q"), ("elevator",), np.zeros((1, 3)), integrators=(Integrator("altitud"),)),
            "controllers[0].integrators.measure",
            "measurable",
        ),
        (StateFeedback(("u", "q"), ("elevator",), np.array([[0.0, np.inf]])), "controllers[0].K", "finite"),
        (FirstOrderFilter("q", "q_f", 0.0), "controllers[0].tau", "positive"),
        (
            PID("theta", "elevator", schedule=GainSchedule("V", (30.0, 20.0), np.zeros((2, 3)))),
            "controllers[0].schedule.points",
            "increasing",
        ),
    ],
)
def test_bad_controllers_are_refused(navion, block, field, words):
    with pytest.raises(InputError) as e:
        validate([block], navion)
    assert e.value.field == field
    assert words in str(e.value)


def test_bad_controller_specs_name_the_file_and_field(navion, tmp_path):
    with pytest.raises(InputError) as e:
        from_spec([{"type": "pid", "measure": "theta", "control": "elevator", "kq": 1.0}], navion, file="s.yaml")
    assert "s.yaml" in str(e.value) and "kq" in str(e.value)
    with pytest.raises(InputError) as e:
        from_spec(
            [{"type": "state_feedback", "states": ["u"], "controls": ["elevator"], "K": [[1, 2]]}],
            navion,
            file="s.yaml",
        )
    assert "controllers[0].K" in str(e.value)
    blocks = from_spec(
        [{"type": "pid", "measure": "theta", "control": "elevator", "kp": -1.0, "setpoint": "5 deg"}], navion
    )
    assert blocks[0].setpoint == pytest.approx(np.radians(5.0))


def test_scenario_controllers_from_the_command_line(tmp_path, capsys):
    """The bundled hold scenarios fly from the CLI; a bad controller in a file exits 2 with
    the file and the field named, nothing run."""
    import json

    from flightdyn.cli import main

    assert main(["simulate", "-", "--scenario", "navion-altitude-hold", "--out", str(tmp_path / "a"), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["samples"] == 1201  # 120 s at 10 Hz
    assert abs(s["final"]["altitude"] - 1000.0) < 0.05  # the integrator removes the error
    assert s["extremes"]["altitude"]["max"] > 1002.0  # the gust did lift it
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "aircraft: navion\ninitial: {trim: {speed: 53.64 m/s, altitude: 1000 m}}\n"
        "controllers:\n  - {type: state_feedback, states: [u, w, q], controls: [elevator],"
        " K: [[1, 2]]}\n"
    )
    assert main(["simulate", "-", "--scenario", str(bad), "--out", str(tmp_path / "b")]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "controllers[0].K" in err and "3 columns" in err
    assert not (tmp_path / "b").exists()


def test_configuration_schedule_outside_the_joint_range_is_refused():
    from flightdyn.configuration import ConfigSchedule, ConfigSpec

    specs = {"mu1": ConfigSpec("mu1", -0.52, 0.52)}
    s = ConfigSchedule.linear(["mu1"], [0.0, 1.0], [[0.0], [0.7]])
    with pytest.raises(InputError) as e:
        s.check(specs, file="run.yaml")
    assert e.value.field == "config.mu1" and "run.yaml" in str(e.value)
    with pytest.raises(InputError):
        ConfigSchedule.linear(["mu2"], [0.0], [[0.0]]).check(specs)
    with pytest.raises(InputError):
        ConfigSchedule.linear(["mu1"], [0.0, 0.0], [[0.0], [0.1]])  # times must increase


def _poorly_resolved(record):
    return [str(w.message) for w in record if "poorly resolved" in str(w.message)]


def test_a_stiff_loop_at_a_coarse_step_warns_naming_the_pole_and_the_safe_step(navion):
    """The derivative gain puts a closed-loop pole far beyond the airplane's modes.  At a step
    between half of RK4's stability limit for that pole and the limit, RK4's one-step decay
    R(dt lambda) misses the exact exp(dt lambda) by a large fraction: the run warns, naming
    the pole, the step and the largest step that resolves it; at a tenth of the limit RK4
    follows the exact decay and no warning is given (Butcher, *Numerical Methods for Ordinary
    Differential Equations*, 2016, sec. 238)."""
    import re
    import warnings

    from flightdyn.simulation import _rk4_amplification, rk4_step_limit

    stiff = PID("theta", "elevator", kp=-2.0, kd=-60.0, setpoint=0.05, output_min=-0.5, output_max=0.5)
    with pytest.raises(InputError) as e:
        simulate(navion, duration=0.5, dt=0.01, trim=TRIM, controllers=[stiff])
    lim = float(str(e.value).split("dt < ")[1].split(" s")[0])
    coarse = 0.75 * lim
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        assert simulate(navion, duration=0.5, dt=coarse, trim=TRIM).stop_reason == "duration"
    assert not _poorly_resolved(rec), "the airplane alone is resolved at this step: the pole is the loop's"
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        res = simulate(navion, duration=0.5, dt=coarse, trim=TRIM, controllers=[stiff])
    assert res.stop_reason == "duration"
    (msg,) = _poorly_resolved(rec)
    pole = complex(re.search(r"closed-loop pole (\S+) 1/s", msg).group(1))
    dt = float(re.search(r"dt = (\S+) s", msg).group(1))
    safe = float(re.search(r"the largest step that resolves it is (\S+) s", msg).group(1))
    assert dt == pytest.approx(coarse, rel=0.01)
    assert rk4_step_limit(pole) == pytest.approx(lim, rel=0.01)
    assert 0.49 * lim <= safe <= 0.5 * rk4_step_limit(pole)
    assert abs(_rk4_amplification(dt * pole) - np.exp(dt * pole)) > 0.1
    fine = 0.1 * lim
    assert abs(_rk4_amplification(fine * pole) - np.exp(fine * pole)) < 1e-4
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        assert simulate(navion, duration=0.5, dt=fine, trim=TRIM, controllers=[stiff]).stop_reason == "duration"
    assert not _poorly_resolved(rec)


def test_python_callables_still_work_on_the_slow_path_with_a_warning(navion):
    """A Python function of the state as an input (or a user event) runs in Python; a long
    run says so before it starts, and the result says why it was not compiled."""
    from flightdyn.inputs import Callback
    from flightdyn.simulation import StopCriteria

    stop = StopCriteria(events=(lambda t, x, ev: "done" if t >= 0.05 else None,))
    with pytest.warns(UserWarning, match="slow Python path"):
        res = simulate(
            navion, duration=60.0, trim=TRIM, stop=stop, inputs={"elevator": Callback(lambda t, x: -0.1 * x[7])}
        )
    assert not res.compiled and "Python" in res.python_path_reason
    assert res.stop_reason == "event" and res.stop_time == pytest.approx(0.05)
    with pytest.raises(InputError, match="compiled engine"):
        simulate(navion, duration=1.0, trim=TRIM, stop=stop, controllers=[PID("theta", "elevator", kp=-1.0)])


def test_a_loop_too_stiff_for_the_step_is_refused(navion):
    """A pitch loop with a huge derivative gain makes a closed-loop mode far faster than the
    airplane's: the step check of the closed loop refuses dt = 0.01 s before flying, while
    the same loop at a small enough step, and the ordinary gains at 0.01 s, fly."""
    stiff = PID("theta", "elevator", kp=-2.0, kd=-60.0, setpoint=0.05, output_min=-0.5, output_max=0.5)
    with pytest.raises(InputError) as e:
        simulate(navion, duration=2.0, dt=0.01, trim=TRIM, controllers=[stiff])
    assert e.value.field == "dt" and "closed loop" in str(e.value)
    lim = float(str(e.value).split("dt < ")[1].split(" s")[0])
    # at half the limit (the step fitted to the duration lands just above it) the loop flies,
    # with the warning that its fast pole is poorly resolved
    with pytest.warns(UserWarning, match="poorly resolved"):
        res = simulate(navion, duration=2.0, dt=0.5 * lim, trim=TRIM, controllers=[stiff])
    assert res.stop_reason == "duration"
    ok = simulate(
        navion,
        duration=2.0,
        dt=0.01,
        trim=TRIM,
        controllers=[PID("theta", "elevator", kp=-2.0, ki=-1.0, kd=-0.5, setpoint=0.05)],
    )
    assert ok.stop_reason == "duration"
