"""The lane engine (flightdyn.engine.lanes): members flown in lockstep on SIMD lanes give the
member-by-member engine's results bit for bit -- histories, summaries, stop reasons and
times, final states -- across block boundaries, with members that differ in mass, inertia
and start, in wind, a gust and a shared input, and with members stopping at different steps;
batches it cannot fly go to the member-by-member engine."""

import math
from dataclasses import replace

import numpy as np
import pytest

import flightdyn.engine.lanes as lanes
from flightdyn.batch import CHANNELS, simulate_batch
from flightdyn.dynamics import Environment, OneMinusCosineGust
from flightdyn.inputs import Doublet
from flightdyn.io.files import load_aircraft
from flightdyn.mass import ConstantMass, inertia_tensor


def _members(ac, n, v0=50.0, dv=0.12, dh=0.12):
    """n members: dispersed mass and pitch inertia, trim speeds and altitudes; the lowest
    ones descend into the ground at different times."""
    rng = np.random.default_rng(7)
    st = ac.mass.state(0.0)
    out = []
    for i in range(n):
        m = st.mass * (1.0 + 0.05 * rng.standard_normal())
        Ixx, Iyy, Izz = np.diag(st.inertia) * (1.0 + 0.05 * rng.standard_normal(3))
        I = inertia_tensor(Ixx, Iyy, Izz, Ixz=-st.inertia[0, 2])
        low = i % 5 == 0
        out.append(
            {
                "aircraft": replace(ac, mass=ConstantMass(m, st.cg, I)),
                "trim": {
                    "speed": v0 + dv * i,
                    "altitude": 2.0 + dh * i if low else 1000.0,
                    "gamma": math.radians(-5.0) if low else 0.0,
                },
            }
        )
    return out


def _fly(ac, members, engine, monkeypatch, **kw):
    with monkeypatch.context() as mp:
        if engine == "members":
            mp.setattr(lanes, "capable", lambda *a: False)
        else:  # the lane engine must be the one chosen
            real = lanes.capable
            mp.setattr(lanes, "capable", lambda *a: real(*a) or pytest.fail("not lane-capable"))
        return simulate_batch(ac, members, **kw)


@pytest.mark.parametrize("name,v0,dv,dh", [("navion", 50.0, 0.12, 0.12), ("vlm-uav", 17.0, 0.06, 0.03)])
def test_lanes_give_the_member_engine_bit_for_bit(name, v0, dv, dh, monkeypatch):
    """70 members (two full blocks and a partial one) in a steady wind with a gust and an
    elevator doublet, recorded every third step: every array of the two engines' results is
    identical, bit for bit; some members stop on the ground, each at its own step."""
    ac = load_aircraft(name)
    members = _members(ac, 2 * lanes.NB + 6, v0, dv, dh)
    env = Environment(wind_ned=(2.0, -3.0, 0.0), gust=OneMinusCosineGust(4.0, 0.6, 0.8, (0.0, 0.6, -0.8)))
    kw = dict(
        duration=3.0,
        dt=0.01,
        env=env,
        inputs={"elevator": Doublet(start=0.3, duration=0.6, amplitude=math.radians(2.0))},
        record_every=3,
    )
    a = _fly(ac, members, "lanes", monkeypatch, **kw)
    b = _fly(ac, members, "members", monkeypatch, **kw)
    assert a.stop_reason == b.stop_reason
    assert "ground_impact" in a.stop_reason and "duration" in a.stop_reason
    assert len(set(a.stop_time[np.array(a.stop_reason) == "ground_impact"])) > 1
    for attr in ("stop_code", "stop_time", "steps", "final_state", "summary_min", "summary_max", "summary_final"):
        np.testing.assert_array_equal(getattr(a, attr), getattr(b, attr), err_msg=attr)
    for i in range(len(members)):
        ha, hb = a.history(i), b.history(i)
        np.testing.assert_array_equal(ha.t, hb.t)
        for k, v in hb.channels.items():
            np.testing.assert_array_equal(ha.channels[k], v, err_msg=f"member {i}, {k}")
    # the summaries are the histories' extremes (the same points evaluated)
    alt = np.array([a.history(i).channels["altitude"].min() for i in range(len(members))])
    np.testing.assert_array_equal(a.channel("altitude", "min"), alt)
    assert CHANNELS[0] == "altitude"


def test_members_in_their_own_turbulence(monkeypatch):
    """Members in turbulence records of their own seeds (and some in calm air) beside each
    other in a block: the lane engine flies each in its own record, bit for bit as the
    member-by-member engine."""
    from flightdyn.turbulence import Turbulence

    ac = load_aircraft("navion")
    members = _members(ac, lanes.NB + 8)
    for i, m in enumerate(members):
        if i % 3:
            m["env"] = Environment(turbulence=Turbulence("dryden", intensity="moderate", seed=i))
    kw = dict(duration=2.0, output_rate=20.0)
    a = _fly(ac, members, "lanes", monkeypatch, **kw)
    b = _fly(ac, members, "members", monkeypatch, **kw)
    for attr in ("stop_code", "stop_time", "final_state", "summary_min", "summary_max", "summary_final"):
        np.testing.assert_array_equal(getattr(a, attr), getattr(b, attr), err_msg=attr)
    for i in range(len(members)):
        for k, v in b.history(i).channels.items():
            np.testing.assert_array_equal(a.history(i).channels[k], v, err_msg=f"member {i}, {k}")
    # the records differ from member to member: each member flew its own
    nz = a.channel("nz", "max")[1::3]
    assert len(set(nz.tolist())) == len(nz)


def test_summary_only_lanes_on_one_and_two_threads(monkeypatch):
    """The blocks are independent: one thread or two give the same bits, and summaries only
    give the summaries of the full histories."""
    ac = load_aircraft("navion")
    members = _members(ac, lanes.NB + 3)
    kw = dict(duration=2.0, inputs={"aileron": Doublet(start=0.2, duration=0.4, amplitude=0.05)})
    full = _fly(ac, members, "lanes", monkeypatch, **kw)
    one = _fly(ac, members, "lanes", monkeypatch, summary_only=True, threads=1, **kw)
    two = _fly(ac, members, "lanes", monkeypatch, summary_only=True, threads=2, **kw)
    for attr in ("final_state", "summary_min", "summary_max", "summary_final", "stop_time"):
        np.testing.assert_array_equal(getattr(one, attr), getattr(two, attr), err_msg=attr)
        np.testing.assert_array_equal(getattr(one, attr), getattr(full, attr), err_msg=attr)


def test_what_the_lane_engine_flies():
    """Stability derivatives, a constant mass, engines, wind, gusts and turbulence: lanes;
    rotary balance tables (model A): the member-by-member engine."""
    from flightdyn.engine.batch import stack

    def slots_of(ac, **kw):
        from flightdyn.batch import _prepare
        from flightdyn.simulation import StopCriteria, steps_for

        n, dt = steps_for(1.0, 0.01)
        kw.setdefault("env", Environment())
        p = _prepare(
            ac,
            duration=1.0,
            dt=dt,
            x0=None,
            trim={"speed": kw.pop("speed", 55.0), "altitude": 500.0},
            controls=None,
            signals={},
            stop=StopCriteria(),
            schedule=kw.pop("schedule", None),
            controllers=kw.pop("controllers", ()),
            inertia_rates=True,
            check_steps=True,
            n=n,
            **kw,
        )
        return stack([p.packed.M])[0], p.x0.shape[0], len(p.packed.control_names)

    assert lanes.capable(*slots_of(load_aircraft("navion")))
    assert lanes.capable(*slots_of(load_aircraft("vlm-uav"), speed=20.0))
    assert not lanes.capable(*slots_of(load_aircraft("model-a"), speed=60.0))
