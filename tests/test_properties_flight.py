"""Flights of random aircraft (tests/strategies.py) against the laws of mechanics, checked
from the recorded history of :func:`flightdyn.simulate`:

* with no aerodynamic force and no thrust the centre of mass is a projectile:
  position p0 + v0 t + g t^2/2 and velocity v0 + g t in earth axes, whatever the body does;
* a body with no moment about its centre of mass keeps its angular momentum in earth axes,
  H = C^T I omega (Euler's torque-free motion; Goldstein, *Classical Mechanics*, ch. 5),
  also while its inertia changes (I(t) of a morphing body: d(I omega)/dt + omega x I omega
  = 0 in body axes); with constant inertia its rotational energy is kept too, and with I(t)
  it changes at the rate -omega' I_dot omega / 2;
* along any flight (aerodynamics, thrust, steady wind) the mechanical energy
  E = m |v|^2/2 + m g h + omega' I omega/2 changes at the power of the non-gravity forces
  and moments: dE/dt = F . v + M . omega - omega' I_dot omega/2 (F, M the history's Fx..Fz,
  L, M, N about the centre of mass, v the inertial velocity).

The integrator is RK4: the tolerances are its truncation error at the step used (fourth
order), each a few times what was measured, far below any modelling error.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import strategies as fst
from flightdyn.dynamics import Environment
from flightdyn.inputs import Table
from flightdyn.simulation import StopCriteria, simulate

#: random states include fast flights high up and tumbling bodies: the Mach warning of a low-speed
#: model and the large-alpha warning of a derivative model are expected there
pytestmark = [
    pytest.mark.filterwarnings("ignore:.* starts at Mach:UserWarning"),
    pytest.mark.filterwarnings(r"ignore:.*\|alpha\| reached:UserWarning"),
]
SETTINGS = settings(
    max_examples=20, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow]
)
G = fst.G0
#: no stop at the ground or at a speed: a projectile or a tumbling body may go anywhere
FREE = StopCriteria(altitude_min=-4000.0, speed_max=1e4, rate_max=1e3)


def _history_arrays(res):
    h = res.history.channels
    t = res.history.t
    v = np.column_stack([h["u"], h["v"], h["w"]])
    w = np.column_stack([h["p"], h["q"], h["r"]])
    pos = np.column_stack([h["north"], h["east"], -h["altitude"]])
    return t, pos, v, w


def _attitudes(x0, res):
    """Earth -> body DCMs along the history, from the recorded Euler angles."""
    h = res.history.channels
    out = []
    for phi, th, psi in zip(h["phi"], h["theta"], h["psi"]):
        cf, sf, ct, s_t, cp, sp = np.cos(phi), np.sin(phi), np.cos(th), np.sin(th), np.cos(psi), np.sin(psi)
        out.append(
            np.array(
                [
                    [ct * cp, ct * sp, -s_t],
                    [sf * s_t * cp - cf * sp, sf * s_t * sp + cf * cp, sf * ct],
                    [cf * s_t * cp + sf * sp, cf * s_t * sp - sf * cp, cf * ct],
                ]
            )
        )
    return np.array(out)


def _free_body(data, mass=None):
    """A random airframe (reference, mass, controls) with no aerodynamics and no engine,
    from a random state (any attitude, the rates of a manoeuvring airplane) at least 2000 m
    up, its controls anywhere."""
    ac = replace(fst.zero_aero(data.draw(fst.aircraft(mass=mass))), propulsion=())
    x0 = data.draw(fst.flight_states(ac))
    x0[2] -= 2000.0
    return ac, x0, data.draw(fst.control_values(ac))


def _step(x0, duration=1.0):
    """An RK4 step resolving the body's rotation (|omega| dt <= 0.005), an even number of
    steps in the run (the quadrature's panels)."""
    n = 2 * int(np.ceil(max(250.0, 100.0 * np.linalg.norm(x0[6:9]) * duration)))
    return duration / n


@SETTINGS
@given(data=st.data())
def test_no_aerodynamics_no_thrust_is_a_projectile(data):
    ac, x0, controls = _free_body(data)
    res = simulate(ac, x0=x0, controls=controls, duration=1.0, dt=_step(x0), stop=FREE)
    assert res.stop_reason == "duration"
    t, pos, v, _ = _history_arrays(res)
    C = _attitudes(x0, res)
    assert np.abs(res.history.channels["Fx"]).max() == 0.0 and np.abs(res.history.channels["thrust"]).max() == 0.0
    v0 = fst.earth_to_body(x0[9:13]).T @ x0[3:6]
    g = np.array([0.0, 0.0, G])
    v_ned = np.einsum("nji,nj->ni", C, v)
    V = np.linalg.norm(v0) + G
    np.testing.assert_allclose(v_ned, v0 + t[:, None] * g, rtol=0, atol=1e-9 * V)
    np.testing.assert_allclose(pos, x0[0:3] + t[:, None] * v0 + 0.5 * t[:, None] ** 2 * g, rtol=0, atol=1e-9 * V)


@SETTINGS
@given(data=st.data())
def test_torque_free_body_keeps_its_angular_momentum(data):
    """Constant and time-varying inertia (the prescribed I(t) holds for 1 s)."""
    ac, x0, controls = _free_body(data)
    res = simulate(ac, x0=x0, controls=controls, duration=1.0, dt=_step(x0), stop=FREE)
    assert res.stop_reason == "duration"
    t, _, _, w = _history_arrays(res)
    C = _attitudes(x0, res)
    assert np.abs(res.history.channels["L"]).max() == 0.0
    I = np.array([ac.mass.state(tk).inertia for tk in t])
    Iw = np.einsum("nij,nj->ni", I, w)
    H = np.einsum("nji,nj->ni", C, Iw)  # earth axes
    Hn = max(np.linalg.norm(H[0]), 1e-300)
    np.testing.assert_allclose(H, np.broadcast_to(H[0], H.shape), rtol=0, atol=1e-10 * Hn)
    # the rotational energy: kept, or changed by the inertia rate alone
    E = 0.5 * np.einsum("ni,ni->n", w, Iw)
    Idot = np.array([ac.mass.state(tk).inertia_rate for tk in t])
    rate = -0.5 * np.einsum("ni,nij,nj->n", w, Idot, w)
    change = _integral(t, rate)
    np.testing.assert_allclose(E - E[0], change, rtol=0, atol=1e-10 * max(E[0], 1e-300))
    if not getattr(ac.mass, "time_varying", False):
        assert np.all(change == 0.0)


def _integral(t, y):
    """Running integral of samples y(t) on a uniform grid: Simpson's rule on every pair of
    intervals, the odd points by the cubic through their neighbours (fourth order)."""
    n = len(t)
    h = t[1] - t[0]
    out = np.zeros(n)
    for k in range(2, n, 2):
        out[k] = out[k - 2] + h / 3 * (y[k - 2] + 4 * y[k - 1] + y[k])
    for k in range(1, n, 2):
        if k + 2 < n:  # the integral over [t(k-1), t(k)] of the cubic through k-1 .. k+2
            out[k] = out[k - 1] + h / 24 * (9 * y[k - 1] + 19 * y[k] - 5 * y[k + 1] + y[k + 2])
        else:
            out[k] = (
                out[k - 1] + h / 24 * (-y[k - 2] + 13 * y[k - 1] + 13 * y[k] - y[k + 1])
                if k + 1 < n
                else out[k - 1] + h / 12 * (-y[k - 2] + 8 * y[k - 1] + 5 * y[k])
            )
    return out


def _energy_balance(ac, x0, controls, env, inputs, dt):
    """max |E(t) - E(0) - work(t)| over a flight at step dt, and the work done [J]."""
    res = simulate(ac, x0=x0, controls=controls, duration=1.0, dt=dt, env=env, stop=FREE, inputs=inputs)
    t, pos, v, w = _history_arrays(res)
    n = len(t) - (res.stop_reason != "duration")  # a stop's last point is off the grid
    # the derivative model is not periodic in alpha (a linear lift CLa alpha, the coupling terms
    # of an asymmetric airplane): its force jumps where a tumbling airplane's alpha wraps through
    # +/-180 deg; and alpha is undefined in a flow from the side (beta = +/-90 deg), about which
    # the force swings as fast as alpha does.  The integration converges slowly across such
    # jumps: the balance is checked up to the first of them (a wrap, or |beta| past 60 deg)
    ch = res.history.channels
    rough = np.flatnonzero((np.abs(np.diff(ch["alpha"][:n])) > np.pi) | (np.abs(ch["beta"][1:n]) > np.radians(60.0)))
    if rough.size:
        n = rough[0] + 1
    n -= (n + 1) % 2  # whole panels of the quadrature
    t, pos, v, w = t[:n], pos[:n], v[:n], w[:n]
    F = np.column_stack([ch["Fx"], ch["Fy"], ch["Fz"]])[:n]
    M = np.column_stack([ch["L"], ch["M"], ch["N"]])[:n]
    states = [ac.mass.state(tk) for tk in t]
    m = states[0].mass
    I = np.array([s.inertia for s in states])
    Idot = np.array([s.inertia_rate for s in states])
    E = 0.5 * m * np.einsum("ni,ni->n", v, v) - m * G * pos[:, 2] + 0.5 * np.einsum("ni,nij,nj->n", w, I, w)
    P = np.einsum("ni,ni->n", F, v) + np.einsum("ni,ni->n", M, w) - 0.5 * np.einsum("ni,nij,nj->n", w, Idot, w)
    work = _integral(t, P)
    scale = float(np.sum(np.abs(P)) * (t[1] - t[0])) + 1e-9 * abs(E[0])
    return np.abs(E - E[0] - work), scale, t


@SETTINGS
@given(data=st.data())
def test_energy_changes_at_the_power_of_the_forces(data):
    """A random aircraft (aerodynamics, engines, any mass model) from a random state in a
    random steady wind, its elevator and throttle moved by ramped doublets whose corners lie
    on the integration grid (so the fourth-order quadrature below sees smooth pieces); the
    run may stop early (ground, divergence): the energy balance holds up to where it stops.
    Its error is RK4's and the quadrature's: fourth order in the step for a smooth flight, of
    a lower order across the model's kinks (the drag held at zero where the linear polar
    would turn negative, a propeller in reverse flow) and its sharp stall blends.  Measured
    over 900 flights: at 0.5 ms the balance holds to 2.4e-6 of the work done (2e-5 asserted),
    and halving the step from 1 ms shrank its error by 1.56 at least (16 when smooth); a
    shrinking error is asserted, unless it is at round-off already."""
    ac = data.draw(fst.aircraft())
    wind = data.draw(fst.winds(ac))
    x0 = data.draw(fst.flight_states(ac, wind_ned=wind))
    x0[2] -= 2000.0
    controls = data.draw(fst.control_values(ac))
    knots = (0.2, 0.3, 0.5, 0.6, 0.8, 0.9)
    inputs = {}
    for name, most in (("elevator", 0.1), ("throttle", 0.2)):
        # inside the limits: a clipped input would put corners off the grid
        lo, hi = ac.controls[name].min, ac.controls[name].max
        amp = data.draw(st.floats(-1.0, 1.0)) * min(most, controls[name] - lo, hi - controls[name])
        inputs[name] = Table(knots, (0.0, amp, amp, -amp, -amp, 0.0))
    env = Environment(wind_ned=tuple(float(c) for c in wind))
    err1, scale, t1 = _energy_balance(ac, x0, controls, env, inputs, 0.001)
    err2, _, t2 = _energy_balance(ac, x0, controls, env, inputs, 0.0005)
    assert len(t1) > 20
    k = min(len(t1), (len(t2) + 1) // 2)  # the instants of both
    e1, e2 = err1[:k].max(), err2[: 2 * k - 1 : 2].max()
    assert e2 < 2e-5 * scale, f"energy balance off by {e2:.3g} J of {scale:.3g} J"
    assert e2 < e1 or e2 < 1e-9 * scale, f"energy balance off by {e1:.3g} J, then {e2:.3g} J at half the step"
