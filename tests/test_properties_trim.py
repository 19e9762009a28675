"""Trim over random aircraft (tests/strategies.py): the physics a steady flight must obey,
checked with forces and kinematics computed here from :func:`flightdyn.dynamics.evaluate`.

* every trim is an equilibrium: the six body accelerations vanish;
* straight level flight: the aerodynamic and thrust forces hold the weight (their sum is
  W straight up) and the thrust along the path balances the drag;
* a climb or descent at gamma: sin(gamma) = (T - D)/W (T the thrust along the path); a
  glider's angle is the drag over the weight, sin(gamma) = -D/W, also with a throttle that
  drives no engine (whose level trim is refused for the missing thrust);
* a steady level coordinated turn: no lateral load (ny = 0), the force bank mu of the
  non-gravity force obeys tan(mu) = V^2/(g R) = V psi_dot/g and the load factor is
  n = |F|/W = 1/cos(mu) (Stevens, Lewis & Johnson, *Aircraft Control and Simulation*,
  3rd ed., sec. 3.6), with psi_dot from the state's Euler-angle kinematics;
* a trim flown on another heading, elsewhere on the flat earth, is the same equilibrium;
* a mirror-symmetric airplane trims wings level with no sideslip and no lateral controls,
  and its left turn and left sideslip are the mirror images of the right ones;
* a constant-thrust trim flies at a speed where the given thrust meets the drag.

A random aircraft that cannot trim at the drawn condition (a control at its stop, the
stall) is not a counterexample: it is rejected after the check that the trim named such
a physical limit.  Hypothesis's filter health check fails the test if that happens often.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, reject, settings
from hypothesis import strategies as st

import strategies as fst
from flightdyn.analysis.trim import RESIDUAL_TOL, trim, trim_constant_thrust
from flightdyn.dynamics import evaluate
from flightdyn.errors import TrimError

SETTINGS = settings(
    max_examples=25, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow]
)
G = fst.G0
DEG = fst.DEG
#: what the trim's own acceptance test promises [m/s^2, rad/s^2]
ACC = RESIDUAL_TOL


def _trim_or_reject(ac, speed, altitude, **kw):
    """The trim, or a rejection of the example when the trim names a physical limit."""
    try:
        return trim(ac, speed, altitude, diagnose=False, **kw)
    except TrimError as exc:
        limits = set(ac.controls) | {"alpha", "stall"}
        assert exc.constraint in limits, f"trim failed without a physical limit: {exc}"
        reject()


def _airplane(data, **kw):
    """A random aircraft; one without engines is a glider (no throttle control either)."""
    ac = data.draw(fst.aircraft(**kw))
    if not ac.propulsion:
        ac = replace(ac, controls={k: v for k, v in ac.controls.items() if k != "throttle"})
    return ac


def _speed(data, ac, n=1.0):
    """A speed between the CL 0.5 speed and 1.6 times it at load factor n (sea level)."""
    return fst.sensible_speed(ac) * np.sqrt(n) * data.draw(st.floats(1.0, 1.6), label="speed factor")


class Forces:
    """The forces of a trimmed flight in still air, decomposed here: ``F`` aero + thrust
    (body), ``F_ned`` the same in earth axes, ``D`` the drag (aero force against the air
    velocity), ``T`` the thrust force's component along it, ``W`` the weight."""

    def __init__(self, ac, tr):
        x = tr.state
        self.ev = ev = evaluate(0.0, x, tr.controls, ac)
        self.C = fst.earth_to_body(x[9:13])
        self.V = float(np.linalg.norm(x[3:6]))
        self.vhat = x[3:6] / self.V
        self.m = float(ac.mass.state(0.0).mass)
        self.W = self.m * G
        self.F = np.asarray(ev.force, float)
        self.Fa = np.asarray(ev.aero_force, float)
        self.Ft = self.F - self.Fa
        self.F_ned = self.C.T @ self.F
        self.v_ned = self.C.T @ x[3:6]
        self.D = float(-self.Fa @ self.vhat)
        self.T = float(self.Ft @ self.vhat)


def _euler_rates(x):
    """(phi_dot, theta_dot, psi_dot) of the state's body rates, 3-2-1 Euler kinematics
    (Stevens, Lewis & Johnson eq. 1.4-4)."""
    C = fst.earth_to_body(x[9:13])
    phi, theta = np.arctan2(C[1, 2], C[2, 2]), -np.arcsin(C[0, 2])
    p, q, r = x[6:9]
    sf, cf = np.sin(phi), np.cos(phi)
    return (p + (q * sf + r * cf) * np.tan(theta), q * cf - r * sf, (q * sf + r * cf) / np.cos(theta))


def _assert_equilibrium(f):
    np.testing.assert_allclose(f.ev.xdot[3:9], 0.0, atol=ACC)


@SETTINGS
@given(data=st.data())
def test_level_trim_holds_the_weight_and_balances_the_drag(data):
    ac = data.draw(fst.aircraft(propulsion=data.draw(st.sampled_from(("constant", "momentum", "twin", "mixed")))))
    tr = _trim_or_reject(ac, _speed(data, ac), data.draw(st.floats(0.0, 3000.0)))
    f = Forces(ac, tr)
    _assert_equilibrium(f)
    tol = f.m * ACC * 2
    # aero + thrust = the weight, straight up; along the (horizontal) path thrust = drag
    np.testing.assert_allclose(f.F_ned, [0.0, 0.0, -f.W], atol=tol)
    assert abs(f.T - f.D) < tol
    assert abs(f.v_ned[2]) < 1e-9 * f.V and f.D > 0
    # what the trim reports is what the forces say
    assert tr.drag == pytest.approx(f.D, rel=1e-12, abs=1e-9)
    assert tr.weight == pytest.approx(f.W, rel=1e-12)
    assert tr.load_factor == pytest.approx(1.0, abs=2 * ACC / G)
    assert np.max(np.abs(f.ev.xdot[9:13])) < 1e-12 * max(1.0, np.abs(tr.state[6:9]).max())


@SETTINGS
@given(data=st.data())
def test_climb_angle_is_the_excess_thrust_over_the_weight(data):
    ac = data.draw(fst.aircraft(propulsion=data.draw(st.sampled_from(("constant", "momentum", "twin", "mixed")))))
    gamma = data.draw(st.floats(-10.0, 10.0)) * DEG
    tr = _trim_or_reject(ac, _speed(data, ac), data.draw(st.floats(0.0, 3000.0)), gamma=gamma)
    f = Forces(ac, tr)
    _assert_equilibrium(f)
    tol = 2 * ACC / G
    assert np.sin(gamma) == pytest.approx((f.T - f.D) / f.W, abs=tol)
    # the path really climbs at gamma, at the trim speed
    assert -f.v_ned[2] / f.V == pytest.approx(np.sin(gamma), abs=1e-12)
    assert f.V == pytest.approx(tr.speed, rel=1e-12)
    assert tr.climb_rate == pytest.approx(f.V * np.sin(gamma), abs=1e-9 * f.V)


@SETTINGS
@given(data=st.data())
def test_glide_angle_is_the_drag_over_the_weight(data):
    """A glider (no engine, no throttle): the trim finds the flight-path angle, and
    sin(gamma) = -D/W."""
    ac = _airplane(data, propulsion="none")
    tr = _trim_or_reject(ac, _speed(data, ac), data.draw(st.floats(0.0, 3000.0)))
    f = Forces(ac, tr)
    _assert_equilibrium(f)
    assert tr.condition == "glide" and f.T == 0.0 and f.D > 0
    assert np.sin(tr.gamma) == pytest.approx(-f.D / f.W, abs=2 * ACC / G)
    assert -f.v_ned[2] / f.V == pytest.approx(np.sin(tr.gamma), abs=1e-12)


@SETTINGS
@given(data=st.data())
def test_a_throttle_without_engines_glides_or_names_the_missing_thrust(data):
    """A throttle that drives no engine gives no thrust: a level trim is refused naming
    it, and a trim asked to descend is the glide, sin(gamma) = -D/W."""
    ac = data.draw(fst.aircraft(propulsion="none"))
    assert "throttle" in ac.controls and not ac.propulsion
    speed, altitude = _speed(data, ac), data.draw(st.floats(0.0, 3000.0))
    with pytest.raises(TrimError, match="'throttle' drives no engine") as err:
        trim(ac, speed, altitude, diagnose=False)
    assert err.value.constraint == "thrust"
    tr = _trim_or_reject(ac, speed, altitude, gamma=-data.draw(st.floats(0.5, 10.0)) * DEG)
    f = Forces(ac, tr)
    _assert_equilibrium(f)
    assert tr.condition == "glide" and tr.thrust == 0.0 and f.T == 0.0 and f.D > 0
    assert np.sin(tr.gamma) == pytest.approx(-f.D / f.W, abs=2 * ACC / G)


@SETTINGS
@given(data=st.data())
def test_coordinated_turn_bank_and_load_factor(data):
    ac = data.draw(fst.aircraft(propulsion=data.draw(st.sampled_from(("constant", "momentum", "twin", "mixed")))))
    bank = data.draw(st.floats(5.0, 60.0)) * DEG * data.draw(st.sampled_from((-1, 1)))
    n = 1.0 / np.cos(bank)
    tr = _trim_or_reject(ac, _speed(data, ac, n), data.draw(st.floats(0.0, 3000.0)), bank=bank)
    f = Forces(ac, tr)
    _assert_equilibrium(f)
    assert abs(float(f.ev.ny)) < ACC / G  # coordinated: the ball centred
    assert abs(f.v_ned[2]) < 1e-9 * f.V  # level
    assert abs(f.F @ f.vhat) < 2 * f.m * ACC  # steady speed: thrust = drag
    psi_dot = _euler_rates(tr.state)[2]
    assert psi_dot == pytest.approx(tr.turn_rate, rel=1e-9)
    assert np.sign(psi_dot) == np.sign(bank)
    R = f.V / abs(psi_dot)
    # the non-gravity force: W up, and m V psi_dot towards the centre of the turn
    F_h = np.hypot(f.F_ned[0], f.F_ned[1])
    assert -f.F_ned[2] == pytest.approx(f.W, abs=2 * f.m * ACC)
    mu = np.arctan2(F_h, -f.F_ned[2])
    assert np.tan(mu) == pytest.approx(f.V**2 / (G * R), abs=4 * ACC / G)
    load = np.linalg.norm(f.F) / f.W
    assert load == pytest.approx(1.0 / np.cos(mu), abs=4 * ACC / G)
    assert tr.load_factor == pytest.approx(load, abs=4 * ACC / G)
    # the force points to the inside of the turn: centre = right of the path for psi_dot > 0
    right = np.array([-f.v_ned[1], f.v_ned[0], 0.0]) / f.V
    assert np.sign(f.F_ned @ right) == np.sign(psi_dot)


def _quat_mul(a, b):
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return np.array(
        [
            a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
            a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
            a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
        ]
    )


@SETTINGS
@given(data=st.data())
def test_trim_is_invariant_to_heading_and_position(data):
    """The trim state turned to any heading and moved anywhere north and east (same
    altitude): the same body accelerations, the earth-axis rates turned with it."""
    ac = _airplane(data)
    kind = data.draw(st.sampled_from(("level", "climb", "turn")))
    kw = {
        "level": {},
        "climb": {"gamma": data.draw(st.floats(-8.0, 8.0)) * DEG},
        "turn": {"bank": data.draw(st.floats(-50.0, 50.0)) * DEG},
    }[kind]
    tr = _trim_or_reject(
        ac, _speed(data, ac, 1.0 / np.cos(kw.get("bank", 0.0))), data.draw(st.floats(0.0, 3000.0)), **kw
    )
    dpsi = data.draw(st.floats(-np.pi, np.pi))
    shift = [data.draw(st.floats(-1e5, 1e5)), data.draw(st.floats(-1e5, 1e5))]
    x0 = tr.state
    x1 = x0.copy()
    x1[0:2] += shift
    qz = np.array([np.cos(dpsi / 2), 0.0, 0.0, np.sin(dpsi / 2)])  # about the NED z axis
    x1[9:13] = _quat_mul(qz, x0[9:13])
    d0 = evaluate(0.0, x0, tr.controls, ac).xdot
    d1 = evaluate(0.0, x1, tr.controls, ac).xdot
    np.testing.assert_allclose(d1[3:9], d0[3:9], rtol=0, atol=1e-12 * max(1.0, fst.sensible_speed(ac)))
    Rz = np.array([[np.cos(dpsi), -np.sin(dpsi), 0.0], [np.sin(dpsi), np.cos(dpsi), 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(d1[0:3], Rz @ d0[0:3], rtol=0, atol=1e-12 * tr.speed)
    np.testing.assert_allclose(d1[9:13], _quat_mul(qz, d0[9:13]), rtol=0, atol=1e-14)


def _mirrored(a, b, tol=1e-9):
    """b is a's mirror image in the x-z plane of the airplane."""
    same = ("alpha", "theta", "speed", "gamma", "thrust", "nz", "load_factor")
    flip = ("beta", "phi", "turn_rate")
    for k in same:
        assert getattr(b, k) == pytest.approx(getattr(a, k), rel=tol, abs=tol), k
    for k in flip:
        assert getattr(b, k) == pytest.approx(-getattr(a, k), rel=tol, abs=tol), k
    for c in ("elevator", "throttle"):
        assert b.controls[c] == pytest.approx(a.controls[c], rel=tol, abs=tol), c
    for c in ("aileron", "rudder"):
        assert b.controls[c] == pytest.approx(-a.controls[c], rel=tol, abs=tol), c


@SETTINGS
@given(data=st.data())
def test_symmetric_airplane_trims_wings_level_and_mirrors(data):
    ac = data.draw(
        fst.aircraft(symmetric=True, propulsion=data.draw(st.sampled_from(("constant", "momentum", "twin", "mixed"))))
    )
    V, h = _speed(data, ac, 1.3), data.draw(st.floats(0.0, 3000.0))
    level = _trim_or_reject(ac, V, h)
    for k in ("beta", "phi", "turn_rate"):
        assert abs(getattr(level, k)) < 1e-10, k
    for c in ("aileron", "rudder"):
        assert abs(level.controls[c]) < 1e-10, c
    kind = data.draw(st.sampled_from(("bank", "sideslip")))
    angle = data.draw(st.floats(3.0, 40.0 if kind == "bank" else 6.0)) * DEG
    right = _trim_or_reject(ac, V, h, **{kind: angle})
    left = _trim_or_reject(ac, V, h, **{kind: -angle})
    _mirrored(right, left)


@settings(SETTINGS, max_examples=8)
@given(data=st.data())
def test_constant_thrust_trim_flies_where_thrust_meets_drag(data):
    """The thrust of a level trim at a drawn speed, given back as a constant thrust: one of
    the solutions flies at that speed, and at every solution the thrust along the path is
    the drag and the body accelerations vanish."""
    ac = data.draw(fst.aircraft(propulsion="constant"))
    V, h = _speed(data, ac, 1.2), data.draw(st.floats(0.0, 3000.0))
    ref = _trim_or_reject(ac, V, h)
    try:
        res = trim_constant_thrust(ac, h, thrust=ref.thrust)
    except TrimError as exc:
        assert False, f"the thrust of a level trim at {V:.3f} m/s did not trim: {exc}"
    assert res.solutions
    for tr in res.solutions:
        f = Forces(ac, tr)
        _assert_equilibrium(f)
        assert float(f.ev.thrust) == pytest.approx(ref.thrust, rel=1e-8)
        assert abs(f.T - f.D) < 2 * f.m * ACC
    assert min(abs(tr.speed - V) for tr in res.solutions) < 1e-6 * V
