"""A throttle per engine (throttle_1, throttle_2, ... of a propulsion list): engine k runs
at throttle x throttle_k.  Engine out: the yawing moment is the live engine's thrust times
its arm (closed form), and the trim needs rudder to hold it; the compiled engine and the
Python path agree; a failure in flight (throttle_2 stepped to 0) yaws the airplane toward
the dead engine."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

import flightdyn as fd
from flightdyn.analysis.trim import trim
from flightdyn.atmosphere import density
from flightdyn.dynamics import evaluate, initial_state
from flightdyn.errors import InputError
from flightdyn.inputs import Step

ARM = 1.5  # m, each engine's lateral offset
T_MAX = 4000.0  # N, each engine's maximum thrust


def _twin_file(tmp_path, controls_extra: str = "", engines: int = 2):
    from flightdyn.examples import resolve

    src = resolve("navion", kind="aircraft file").read_text()
    head, tail = src.split("propulsion:", 1)
    tail = tail.split("controls:", 1)[1]
    ys = [-ARM, ARM, 0.0][:engines]
    props = "propulsion:\n" + "".join(
        f"  - {{type: constant, max_thrust: {T_MAX} N, position: [0 m, {y} m, 0 m]}}\n" for y in ys
    )
    f = tmp_path / "twin.yaml"
    f.write_text(head.replace("name: Ryan Navion", "name: Twin Navion") + props + "controls:" + controls_extra + tail)
    return f


@pytest.fixture(scope="module")
def twin(tmp_path_factory):
    return fd.load_aircraft(_twin_file(tmp_path_factory.mktemp("twin")))


def test_a_propulsion_list_gets_a_throttle_per_engine(twin):
    assert [e.throttle_control for e in twin.propulsion] == ["throttle_1", "throttle_2"]
    for k in (1, 2):
        spec = twin.controls[f"throttle_{k}"]
        assert (spec.min, spec.max, spec.unit, spec.neutral_value) == (0.0, 1.0, "1", 1.0)
    assert twin.neutral_controls()["throttle_1"] == 1.0 and twin.neutral_controls()["throttle"] == 0.0


def test_engine_out_yawing_moment_is_thrust_times_arm(twin):
    """Constant-thrust engines: T_k = T_max throttle throttle_k.  Left engine (y = -ARM) alone:
    N = -y T = +ARM T (nose right), L = M = 0; both at equal throttle: no moment."""
    x = initial_state(altitude=1000.0, u=55.0)
    for th, t1, t2 in ((0.6, 1.0, 0.0), (0.6, 0.0, 1.0), (0.8, 1.0, 0.5), (0.5, 1.0, 1.0)):
        ev = evaluate(0.0, x, {"throttle": th, "throttle_1": t1, "throttle_2": t2}, twin)
        thrust_moment = np.asarray(ev.moment) - np.asarray(ev.aero_moment)
        T1, T2 = T_MAX * th * t1, T_MAX * th * t2
        assert float(ev.thrust) == pytest.approx(T1 + T2, rel=1e-12)
        np.testing.assert_allclose(thrust_moment, [0.0, 0.0, ARM * T1 - ARM * T2], atol=1e-9)


def test_engine_out_trim_needs_rudder(twin):
    both = trim(twin, 55.0, 1000.0)
    out = trim(twin, 55.0, 1000.0, controls={"throttle_2": 0.0})
    assert abs(both.controls["rudder"]) < 1e-9 and abs(both.beta) < 1e-9
    # engine 1 alone carries the drag: about twice the common throttle
    T1 = T_MAX * out.controls["throttle"]
    assert T1 == pytest.approx(out.thrust, rel=1e-12)
    assert out.controls["throttle"] == pytest.approx(2.0 * both.controls["throttle"], rel=0.05)
    assert out.controls["throttle_2"] == 0.0 and out.controls["throttle_1"] == 1.0
    # the yawing moment balance: the rudder (and the sideslip it leaves) cancel ARM T1 (nose right);
    # Cndr < 0: a positive rudder (trailing edge left) yaws the nose left, against the live engine
    d = twin.aero.d
    qSb = 0.5 * float(density(1000.0)) * 55.0**2 * twin.reference.area * twin.reference.span
    assert out.controls["rudder"] > np.radians(0.5)
    a, b = out.alpha, out.beta
    Cn_stab = (
        d.Cnb * b
        + d.controls["rudder"]["Cn"] * out.controls["rudder"]
        + d.controls["aileron"]["Cn"] * out.controls["aileron"]
    )
    Cl_stab = (
        d.Clb * b
        + d.controls["rudder"]["Cl"] * out.controls["rudder"]
        + d.controls["aileron"]["Cl"] * out.controls["aileron"]
    )
    Cn_body = Cl_stab * np.sin(a) + Cn_stab * np.cos(a)
    assert qSb * Cn_body == pytest.approx(-ARM * T1, rel=1e-6)
    assert np.max(np.abs(out.residual)) < 1e-6


def test_engine_failure_in_flight_on_the_compiled_engine_and_the_python_path(twin):
    from test_engine_parity import _python_twin

    kw = dict(
        duration=4.0, trim={"speed": 55.0, "altitude": 1000.0}, inputs={"throttle_2": Step(start=1.0, amplitude=-1.0)}
    )
    a = fd.simulate(twin, **kw)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        b = fd.simulate(_python_twin(twin), **kw)
    assert a.compiled and not b.compiled
    h = a.history
    assert h["throttle_2"][0] == 1.0 and h["throttle_2"][-1] == 0.0
    assert h["thrust"][-1] == pytest.approx(0.5 * h["thrust"][0], rel=1e-9)
    assert h["r"][-1] > 0.01  # the live left engine yaws the nose right
    for ch in ("r", "beta", "phi", "V"):
        np.testing.assert_allclose(
            a.history[ch], b.history[ch], rtol=0, atol=1e-9 * (np.max(np.abs(b.history[ch])) + 1.0), err_msg=ch
        )


def test_simulate_holds_an_engine_out_in_its_trim(twin):
    r = fd.simulate(twin, duration=2.0, trim={"speed": 55.0, "altitude": 1000.0}, controls={"throttle_2": 0.0})
    h = r.history
    assert r.initial_controls["rudder"] > np.radians(0.5)
    assert np.max(np.abs(h["r"])) < 1e-6 and np.max(np.abs(h["p"])) < 1e-6  # a trim: it stays put


def test_throttle_of_a_missing_engine_and_bad_held_controls_are_refused(tmp_path, twin):
    with pytest.raises(InputError, match=r"controls\.throttle_3.*throttle_1 \.\. throttle_2"):
        fd.load_aircraft(_twin_file(tmp_path, "\n  throttle_3: {min: 0, max: 1}"))
    with pytest.raises(InputError, match="rudder is one it solves for"):
        trim(twin, 55.0, 1000.0, controls={"rudder": 0.1})
    with pytest.raises(InputError, match="within the limits"):
        trim(twin, 55.0, 1000.0, controls={"throttle_2": 1.5})
    with pytest.raises(InputError, match="did you mean 'throttle_2'"):
        trim(twin, 55.0, 1000.0, controls={"throttle2": 0.0})
    with pytest.raises(InputError, match="throttle_control"):
        dataclasses.replace(twin, controls={k: v for k, v in twin.controls.items() if k != "throttle_2"})
    one = fd.load_aircraft("navion")
    assert "throttle_1" not in one.controls and one.propulsion[0].throttle_control is None


def test_a_scenario_trims_with_an_engine_out(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(
        f"aircraft: {_twin_file(tmp_path)}\nduration: 1 s\n"
        "initial: {trim: {speed: 55 m/s, altitude: 1000 m, controls: {throttle_2: 0}}}\n"
    )
    r = fd.run_scenario(f)
    assert r.initial_controls["throttle_2"] == 0.0 and r.initial_controls["rudder"] > np.radians(0.5)
    assert np.max(np.abs(r.history["r"])) < 1e-6
    f.write_text(
        f"aircraft: {_twin_file(tmp_path)}\n"
        "initial: {trim: {speed: 55 m/s, altitude: 1000 m, controls: {throttle_9: 0}}}\n"
    )
    with pytest.raises(InputError, match=r"initial\.trim\.controls\.throttle_9"):
        fd.run_scenario(f)
