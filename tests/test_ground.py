"""The ground model (engine/ground.py, realtime/gear.py) against closed forms, and flights
that take off, land and crash on it (realtime/fly.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import bare_body
from flightdyn.dynamics import initial_state
from flightdyn.frames import quat_to_euler
from flightdyn.mass import ConstantMass
from flightdyn.realtime.fly import fly, limit_sink_rate, runway_state
from flightdyn.realtime.gear import Contact, Gear, estimate_gear
from flightdyn.realtime.pilot import PilotCommand, ScriptedPilot

G0 = 9.80665
M, K = 1000.0, 50000.0  # kg, N/m per wheel


def box(c=0.0, mu_roll=0.0, mu_side=0.0, braking=0.0, brake="none"):
    """A body without aerodynamics on four equal wheels around the cg, 1 m below it."""
    wheels = tuple(
        Contact(
            f"w{i}",
            (sx, sy, 1.0),
            K,
            c,
            rolling=mu_roll,
            side=mu_side,
            braking=braking,
            brake=brake,
            max_compression=10.0,
        )
        for i, (sx, sy) in enumerate(((1, -1), (1, 1), (-1, -1), (-1, 1)))
    )
    ac = bare_body(ConstantMass(M, [0.0, 0.0, 0.0], np.diag([800.0, 1200.0, 1800.0])))
    return ac, Gear(wheels)


def test_static_deflection_is_weight_over_stiffness():
    """At rest on four equal springs the cg sits W / (4 k) lower than the wheels' free
    length, level; the start solved by runway_state is that equilibrium, and stays there."""
    ac, gear = box(c=2000.0)
    x0 = runway_state(ac, gear, 0.0)
    d = M * G0 / (4 * K)
    assert -x0[2] == pytest.approx(1.0 - d, abs=1e-12)
    r = fly(ac, x0=x0, gear=gear, duration=2.0, realtime=False)
    h = r.history.channels
    assert r.outcome == "duration"
    assert np.abs(h["altitude"] - (1.0 - d)).max() < 1e-9
    assert h["ground_force"] == pytest.approx(M * G0, rel=1e-9)
    assert h["nz"] == pytest.approx(1.0, abs=1e-9)  # the accelerometer reads 1 g at rest


def test_static_deflection_with_unequal_springs_balances_moments():
    """An estimated tricycle gear: the solved start has no pitching acceleration and the
    wheel loads sum to the weight (the moment balance of runway_state)."""
    import flightdyn as fd

    ac = fd.load_aircraft("navion")
    gear = estimate_gear(ac)
    x0 = runway_state(ac, gear, 10.0)
    r = fly(
        ac,
        x0=x0,
        gear=gear,
        duration=1.0,
        realtime=False,
        origin=__import__("flightdyn.realtime.geo", fromlist=["Origin"]).Origin(0.0, 0.0, elevation=10.0),
    )
    h = r.history.channels
    W = float(ac.mass.state(0.0).mass) * G0
    assert h["ground_force"][-1] == pytest.approx(W, rel=1e-6)
    assert np.abs(h["q"]).max() < 1e-6 and np.ptp(h["theta"]) < 1e-6
    assert h["wheels_on_ground"][-1] == 3


def test_drop_conserves_energy():
    """Dropped from 0.4 m onto undamped, frictionless springs: the deepest compression is the
    root of m g (h + d) = 1/2 (4 k) d^2, and the body rebounds to its drop height (a touchdown
    at 2.8 m/s, inside the 3.05 m/s limit, so the flight goes on)."""
    ac, gear = box()
    h0 = 0.4
    x0 = initial_state(altitude=1.0 + h0)
    r = fly(ac, x0=x0, gear=gear, duration=1.2, dt=0.001, frame=0.01, realtime=False)
    alt = r.history.channels["altitude"]
    kt = 4 * K
    w = M * G0
    d = (w + math.sqrt(w * w + 2 * kt * w * h0)) / kt
    assert 1.0 - alt.min() == pytest.approx(d, rel=1e-4)
    # energy: kinetic + potential + spring, constant to the integrator's error
    v = r.history.channels["w"]
    comp = np.maximum(1.0 - alt, 0.0)
    E = 0.5 * M * v**2 + M * G0 * alt + 0.5 * kt * comp**2
    assert np.ptp(E) / E[0] < 1e-5
    assert r.outcome in ("duration", "landed") and r.touchdowns[0]["within_limits"]
    low = int(np.argmin(alt))
    assert alt[low:].max() == pytest.approx(1.0 + h0, abs=2e-4)


@pytest.mark.parametrize("mu,brake", [(0.05, 0.0), (0.02, 1.0)])
def test_rolling_friction_deceleration(mu, brake):
    """Rolling at 15 m/s: friction decelerates at (mu_roll + brake mu_brake) g, so the speed
    falls linearly and the roll ends after v0^2 / (2 a)."""
    ac, gear = box(c=20000.0, mu_roll=mu, mu_side=0.8, braking=0.3, brake="both")
    x0 = runway_state(ac, gear, 0.0)
    x0[3] = 15.0
    pilot = ScriptedPilot(lambda t: PilotCommand(brake_left=brake, brake_right=brake))
    r = fly(ac, x0=x0, gear=gear, duration=60.0, realtime=False, pilot=pilot, stop_when_stopped=False)
    t, u, north = r.history.t, r.history.channels["u"], r.history.channels["north"]
    a = (mu + brake * 0.3) * G0
    rolling = u > 1.0
    k = np.polyfit(t[rolling & (t > 1.0)], u[rolling & (t > 1.0)], 1)
    assert -k[0] == pytest.approx(a, rel=2e-3)
    assert north[-1] == pytest.approx(15.0**2 / (2 * a), rel=5e-3)
    assert abs(u[-1]) < 0.01


def test_side_friction_holds_a_crosswise_slide():
    """A sideways slide of 2 m/s stops in v^2 / (2 mu_side g)."""
    ac, gear = box(c=20000.0, mu_roll=0.02, mu_side=0.5)
    x0 = runway_state(ac, gear, 0.0)
    x0[4] = 2.0
    r = fly(ac, x0=x0, gear=gear, duration=3.0, realtime=False, stop_when_stopped=False)
    east = r.history.channels["east"]
    assert east[-1] == pytest.approx(2.0**2 / (2 * 0.5 * G0), rel=0.03)


class Circuit:
    """A pilot that takes off, climbs to 30 m, descends, flares and brakes to a stop
    (pitch-attitude and wing-levelling stick)."""

    def __init__(self, h0):
        self.h0, self.phase = h0, "roll"

    def __call__(self, t, x):
        agl = -x[2] - self.h0
        phi, th, _ = quat_to_euler(x[9:13])
        if self.phase == "roll" and t > 8:
            self.phase = "climb"
        if self.phase == "climb" and agl > 30:
            self.phase = "descend"
        if self.phase == "descend" and agl < 4:
            self.phase = "flare"
        if self.phase == "flare" and agl < 0.05:
            self.phase = "rollout"
        thc, thr, brake = {
            "roll": (None, 1.0, 0.0),
            "climb": (8.0, 1.0, 0.0),
            "descend": (-1.0, 0.25, 0.0),
            "flare": (4.0, 0.0, 0.0),
            "rollout": (0.0, 0.0, 1.0),
        }[self.phase]
        e = 0.0 if thc is None else 3.0 * (th - math.radians(thc)) + x[7]
        return PilotCommand(
            elevator=float(np.clip(e, -1, 1)),
            aileron=float(np.clip(2.0 * phi + 0.5 * x[6], -1, 1)),
            throttle=thr,
            brake_left=brake,
            brake_right=brake,
        )


def test_take_off_circuit_and_landing_end_landed(navion):
    gear = estimate_gear(navion)
    h0 = -runway_state(navion, gear, 0.0)[2]
    r = fly(navion, runway=True, throttle=1.0, duration=150.0, realtime=False, pilot=ScriptedPilot(Circuit(h0)))
    h = r.history.channels
    assert r.outcome == "landed", r.message
    assert h["altitude"].max() - h0 > 25.0  # it flew
    (td,) = r.touchdowns
    assert td["within_limits"] and td["sink_rate"] < limit_sink_rate(navion)
    assert math.hypot(h["u"][-1], h["v"][-1]) < 0.5  # and stopped on its wheels
    assert h["wheels_on_ground"][-1] == 3


def test_approach_and_landing_end_landed(navion):
    """A trimmed 3 deg approach from 15 m: touchdown at V sin(3 deg), then idle and brakes."""
    pilot = ScriptedPilot(lambda t: PilotCommand(throttle=None if t < 9 else 0.0, brake_left=1.0, brake_right=1.0))
    r = fly(
        navion,
        trim={"speed": 35.0, "altitude": 15.0, "gamma": math.radians(-3.0)},
        duration=60.0,
        realtime=False,
        pilot=pilot,
    )
    assert r.outcome == "landed", r.message
    (td,) = r.touchdowns
    assert td["sink_rate"] == pytest.approx(35.0 * math.sin(math.radians(3.0)), rel=0.05)


def test_steep_descent_into_the_ground_is_a_crash(navion):
    x0 = initial_state(
        altitude=20.0, u=50 * math.cos(math.radians(5)), w=50 * math.sin(math.radians(5)), theta=math.radians(-25)
    )
    r = fly(navion, x0=x0, controls={"throttle": 0.5}, duration=20.0, realtime=False)
    assert r.outcome == "crashed"
    assert "sink rate" in r.message and r.touchdowns[0]["sink_rate"] > 20.0


def test_limit_sink_rate_is_the_far23_formula(navion):
    """14 CFR 23.473(d): 4.4 (W/S)^(1/4) ft/s, between 7 and 10 ft/s: the Navion (2948 lb,
    184 ft^2) 8.66 ft/s."""
    assert limit_sink_rate(navion) / 0.3048 == pytest.approx(4.4 * (2948 / 184) ** 0.25, rel=1e-4)
