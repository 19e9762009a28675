"""Batched flight (flightdyn.batch.simulate_batch): every member flies as the single run
flightdyn.simulate would fly it, to 1e-12, for every bundled aircraft; stop criteria per
member; summaries equal to the extremes of the single runs' histories; bad input named."""

import math

import numpy as np
import pytest

from flightdyn.batch import CHANNELS, simulate_batch
from flightdyn.dynamics import OneMinusCosineGust
from flightdyn.errors import InputError
from flightdyn.inputs import Doublet, Step
from flightdyn.simulation import StopCriteria, simulate

TOL = 1e-12


def assert_same(batch_hist, single_hist, what=""):
    """Every channel of the member's history equals the single run's to 1e-12 (relative to
    the channel's scale, absolute below 1)."""
    assert len(batch_hist.t) == len(single_hist.t), what
    np.testing.assert_allclose(batch_hist.t, single_hist.t, rtol=0, atol=TOL)
    assert set(batch_hist.channels) == set(single_hist.channels)
    for k, v in single_hist.channels.items():
        b = batch_hist.channels[k]
        scale = max(1.0, float(np.max(np.abs(v))))
        err = float(np.max(np.abs(b - v))) if v.size else 0.0
        assert err <= TOL * scale, f"{what}: channel {k} differs by {err:.3g}"


def assert_summary(res, i, single_hist):
    """The member's summary channels are the min, max and last value of the single run's
    history (the summary evaluates each recorded point as the history does)."""
    names = {"altitude": "altitude", "north": "north", "east": "east"}
    for k, name in enumerate(CHANNELS):
        v = single_hist.channels[names.get(name, name)]
        scale = max(1.0, float(np.max(np.abs(v))))
        for stat, ref in (("min", v.min()), ("max", v.max()), ("final", v[-1])):
            got = res.channel(name, stat)[i]
            assert abs(got - ref) <= 1e-11 * scale, (name, stat, got, ref)


@pytest.fixture(scope="module")
def aircraft():
    from flightdyn.io.files import load_aircraft

    return {n: load_aircraft(n) for n in ("navion", "navion-textbook", "model-a", "vlm-uav")}


@pytest.mark.parametrize(
    "name,speeds", [("navion", (50.0, 56.0, 62.0)), ("navion-textbook", (50.0, 53.64, 60.0)), ("vlm-uav", (17.0, 20.0))]
)
def test_trimmed_members_fly_the_single_runs(aircraft, name, speeds):
    """Members at different trim speeds through a shared elevator doublet: each member's
    history is the single run's."""
    ac = aircraft[name]
    h = 1000.0 if name != "vlm-uav" else 100.0
    inputs = {"elevator": Doublet(start=0.5, duration=0.5, amplitude=math.radians(1.5))}
    members = [{"trim": {"speed": v, "altitude": h}} for v in speeds]
    res = simulate_batch(ac, members, duration=2.0, dt=0.01, inputs=inputs)
    assert res.groups == 1
    for i, v in enumerate(speeds):
        single = simulate(ac, duration=2.0, dt=0.01, trim={"speed": v, "altitude": h}, inputs=inputs)
        assert res.stop_reason[i] == single.stop_reason == "duration"
        assert_same(res.history(i), single.history, f"{name} at {v} m/s")
        assert_summary(res, i, single.history)
        assert res.result(i).initial_controls == pytest.approx(single.initial_controls, abs=0)


def test_model_a_spin_members_from_states(aircraft):
    """Model A (rotary aerodynamics) from the model-a-spin scenario's state with pro-spin
    controls from 2 s, three members with other initial yaw rates."""
    from flightdyn.scenario import prepare_scenario

    ac, kw, _ = prepare_scenario("model-a-spin")
    x0 = np.asarray(kw["x0"], float)
    rates = (0.0, 0.2, -0.3)
    members = [{"x0": x0 + np.r_[np.zeros(8), r, np.zeros(4)]} for r in rates]
    res = simulate_batch(
        ac, members, duration=3.0, dt=0.01, controls=kw["controls"], inputs=kw["inputs"], stop=kw["stop"], env=kw["env"]
    )
    for i, m in enumerate(members):
        single = simulate(
            ac,
            duration=3.0,
            dt=0.01,
            x0=m["x0"],
            controls=kw["controls"],
            inputs=kw["inputs"],
            stop=kw["stop"],
            env=kw["env"],
        )
        assert res.stop_reason[i] == single.stop_reason
        assert_same(res.history(i), single.history, f"model-a r0 = {rates[i]}")


def test_morphing_mav_with_a_configuration_schedule():
    """The morphing MAV (dive family: tabulated lattice aerodynamics, moving point masses,
    I(t) and I_dot(t)) sweeping its wings back along a schedule, members at two speeds."""
    from flightdyn.configuration import ConfigSchedule
    from flightdyn.morphing.aircraft import build

    ac = build(family="dive")
    sched = ConfigSchedule.linear(["d"], [0.0, 0.5, 1.5], np.radians([[0.0], [0.0], [20.0]]))
    members = [{"trim": {"speed": v, "altitude": 50.0}} for v in (19.0, 22.0)]
    res = simulate_batch(ac, members, duration=1.5, dt=0.005, config=sched)
    for i, m in enumerate(members):
        single = simulate(ac, duration=1.5, dt=0.005, trim=m["trim"], config=sched)
        assert_same(res.history(i), single.history, f"morphing-mav at {m['trim']['speed']} m/s")
        np.testing.assert_allclose(res.history(i).channels["d"], single.history.channels["d"], atol=0)


def test_controllers_gusts_and_turbulence_per_member():
    """The navion-altitude-hold scenario (an LQR loop with integral action, its 6 m/s gust):
    members with their own gust amplitude, one with a turbulence record of its own seed."""
    from dataclasses import replace

    from flightdyn.scenario import prepare_scenario
    from flightdyn.turbulence import Turbulence

    ac, kw, _ = prepare_scenario("navion-altitude-hold")
    base_env = kw["env"]
    envs = [
        base_env,
        replace(base_env, gust=OneMinusCosineGust(3.0, 1.0, 1.0, (0.0, 0.0, -1.0))),
        replace(base_env, turbulence=Turbulence("dryden", intensity="moderate", seed=7)),
    ]
    members = [{"env": e} for e in envs]
    res = simulate_batch(
        ac, members, duration=4.0, dt=kw["dt"], trim=kw["trim"], controllers=kw["controllers"], output_rate=20.0
    )
    for i, e in enumerate(envs):
        single = simulate(
            ac, duration=4.0, dt=kw["dt"], trim=kw["trim"], controllers=kw["controllers"], env=e, output_rate=20.0
        )
        assert_same(res.history(i), single.history, f"member {i}")
        for name, v in single.controller_states.items():
            np.testing.assert_allclose(res.result(i).controller_states[name], v, rtol=0, atol=TOL)
    # the three members differ: the batch did not fly one member three times
    assert len({float(v) for v in res.channel("nz", "max")}) == 3


def test_stop_criteria_per_member(navion):
    """One member reaches the end, one the ground (its contact located on the last step as
    the single run locates it), one its load-factor limit; each stops at the single run's
    time with its reason, and the others fly on."""
    trim = {"speed": 55.0, "altitude": 1000.0}
    members = [
        {"trim": trim},
        {"trim": {"speed": 55.0, "altitude": 6.0, "gamma": math.radians(-8.0)}},
        {"trim": trim, "stop": StopCriteria(nz_max=1.3)},
    ]
    inputs = {"elevator": Step(start=1.5, amplitude=math.radians(-3.0))}
    res = simulate_batch(navion, members, duration=5.0, inputs=inputs, output_rate=10.0)
    assert res.stop_reason == ["duration", "ground_impact", "load_factor"]
    for i, m in enumerate(members):
        single = simulate(navion, duration=5.0, inputs=inputs, output_rate=10.0, **m)
        assert res.stop_reason[i] == single.stop_reason
        assert res.stop_time[i] == pytest.approx(single.stop_time, abs=TOL)
        assert_same(res.history(i), single.history, single.stop_reason)
        assert_summary(res, i, single.history)
    assert res.channel("altitude", "final")[1] == pytest.approx(0.0, abs=1e-9)  # on the ground, located
    assert res.channel("nz", "max")[2] <= 1.3 + 0.05


def test_summary_only_keeps_the_summaries_and_no_history(navion):
    members = [{"trim": {"speed": v, "altitude": 1000.0}} for v in (52.0, 58.0)]
    inputs = {"aileron": Doublet(start=0.2, duration=0.4, amplitude=0.05)}
    full = simulate_batch(navion, members, duration=1.5, inputs=inputs)
    small = simulate_batch(navion, members, duration=1.5, inputs=inputs, summary_only=True, threads=1)
    for stat in ("min", "max", "final"):
        for name in CHANNELS:
            np.testing.assert_array_equal(full.channel(name, stat), small.channel(name, stat))
    np.testing.assert_array_equal(full.final_state, small.final_state)
    assert small.bytes_per_member < full.bytes_per_member / 5
    with pytest.raises(InputError, match="summary_only"):
        small.history(0)


def test_members_of_different_aircraft_fly_in_groups(aircraft):
    """Two aircraft of one structure (the Navion's two derivative sets) stack into one kernel
    call; an aircraft of another structure (model A's rotary tables) flies in its own."""
    a, b, c = aircraft["navion"], aircraft["navion-textbook"], aircraft["model-a"]
    members = [
        {"aircraft": a, "trim": {"speed": 55.0}},
        {"aircraft": b, "trim": {"speed": 53.64}},
        {"aircraft": a, "trim": {"speed": 60.0}},
    ]
    res = simulate_batch(a, members, duration=1.0)
    assert res.groups == 1
    res2 = simulate_batch(a, members + [{"aircraft": c}], duration=1.0)
    assert res2.groups == 2
    for i, m in enumerate(members + [{"aircraft": c}]):
        single = simulate(m["aircraft"], duration=1.0, trim=dict(m.get("trim", {})))
        if i < len(members):
            assert_same(res.history(i), single.history, m["aircraft"].name)
        assert_same(res2.history(i), single.history, m["aircraft"].name)


def test_bad_member_settings_are_named(navion):
    with pytest.raises(InputError, match=r"members\[0\]: 'duration' is not a per-member setting \(it is shared"):
        simulate_batch(navion, [{"duration": 3.0}], duration=1.0)
    with pytest.raises(InputError, match="did you mean 'trim'"):
        simulate_batch(navion, [{"trm": {"speed": 50.0}}], duration=1.0)
    from flightdyn.errors import TrimError

    with pytest.raises(TrimError, match="member 1: no level trim at 2.00 m/s"):
        simulate_batch(navion, [{"trim": {"speed": 55.0}}, {"trim": {"speed": 2.0}}], duration=1.0)
    res = simulate_batch(navion, [{"trim": {"speed": 55.0}}, {"trim": {"speed": 2.0}}], duration=1.0, on_error="skip")
    assert res.stop_reason == ["duration", "failed"] and 1 in res.errors
    assert math.isnan(res.channel("V", "final")[1]) and res.channel("V", "final")[0] == pytest.approx(55.0, rel=1e-3)
