"""Controllers flown on random aircraft (tests/strategies.py), checked from the recorded
history against the control laws written out here and against the linear design:

* an LQR state feedback (:func:`flightdyn.analysis.control_design.lqr` on the linearised
  longitudinal model of a mirror-symmetric airplane, flown as a
  :class:`flightdyn.controllers.StateFeedback`) applies u = u0 - K (x - x_ref) at every
  recorded instant, and from a small disturbance of the trim the closed loop flies the
  linear closed-loop response exp((A - B K) t) dz0; the difference is the nonlinearity,
  second order in the disturbance: it halves when the disturbance halves (Khalil,
  *Nonlinear Systems*, 3rd ed., sec. 4.3: the linearisation's error near an equilibrium);
* a PID on the pitch attitude applies u = u_trim + kp e + ki int(e) dt + kd de/dt with
  e = setpoint - theta, de/dt = -theta_dot from the body rates, and its integral state is
  the integral of e.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, reject, settings
from hypothesis import strategies as st
from scipy.linalg import expm
from scipy.sparse.linalg import expm_multiply

import strategies as fst
from flightdyn.analysis.control_design import lqr
from flightdyn.analysis.linearize import linearize
from flightdyn.analysis.trim import trim
from flightdyn.controllers import PID, StateFeedback
from flightdyn.errors import InputError, TrimError
from flightdyn.frames import euler_to_quat
from flightdyn.simulation import simulate

SETTINGS = settings(
    max_examples=15, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow]
)
POWERED = ("constant", "momentum", "twin", "mixed")
LON = ("u", "w", "q", "theta")
PLANE = ("u", "w", "q", "theta", "altitude", "north")
#: Bryson-like scales of the longitudinal states for comparing responses: 1 m/s, 5 deg, 5 deg/s, 5 m
SCALE = np.array([1.0, 1.0, np.radians(5.0), np.radians(5.0), 5.0, 5.0])


def _level_trim(data, ac):
    V = fst.sensible_speed(ac) * data.draw(st.floats(1.2, 1.6), label="speed factor")
    try:
        return trim(ac, V, data.draw(st.floats(200.0, 3000.0), label="altitude"), diagnose=False)
    except TrimError as exc:
        assert exc.constraint in set(ac.controls) | {"alpha", "stall"}, f"trim failed without a physical limit: {exc}"
        reject()


def _theta(res):
    return res.history.channels["theta"]


def _fly(ac, tr, dz, controllers, duration, dt):
    """Fly from the trim disturbed by dz (u, w, q, theta) with the controllers, recorded at
    100 Hz."""
    x0 = tr.state.copy()
    x0[3] += dz[0]
    x0[5] += dz[1]
    x0[7] += dz[2]
    x0[9:13] = euler_to_quat(tr.phi, tr.theta + dz[3], tr.psi)
    return simulate(
        ac, x0=x0, controls=tr.controls, controllers=controllers, duration=duration, dt=dt, output_rate=100.0
    )


def _linear_response(A, z0, t):
    """exp(A t) z0 at the recorded instants: a uniform grid (the output rate), then the end."""
    h = t[1] - t[0]
    n = int(np.sum(np.abs(t - h * np.arange(len(t))) < 1e-9 * t[-1]))
    out = np.empty((len(t), len(z0)))
    out[:n] = expm_multiply(A, z0, start=0.0, stop=h * (n - 1), num=n, endpoint=True)
    for k in range(n, len(t)):
        out[k] = expm(A * t[k]) @ z0
    return out


@SETTINGS
@given(data=st.data())
def test_state_feedback_applies_its_law_and_flies_the_linear_closed_loop(data):
    # constant mass: the linear model of a body whose inertia changes holds at its instant only
    ac = data.draw(fst.aircraft(symmetric=True, mass="constant", propulsion=data.draw(st.sampled_from(POWERED))))
    tr = _level_trim(data, ac)
    ss = linearize(ac, tr, position=True)
    d = lqr(ss, states=LON, inputs=("elevator", "throttle"))
    sf = StateFeedback(states=LON, controls=d.inputs, K=np.array(d.K), reference=dict(zip(LON, d.x0)))
    # a disturbance of the speed, the angle of attack, the pitch rate and attitude, scaled so
    # that the controls it commands stay well inside their limits
    direction = np.array([data.draw(st.floats(-1.0, 1.0)) for _ in range(4)]) * SCALE[:4]
    if np.abs(direction).max() < 1e-3 * SCALE[:4].max():
        reject()
    du = d.K @ direction
    room = [min(u0 - ac.controls[c].min, ac.controls[c].max - u0) for c, u0 in zip(d.inputs, d.u0)]
    eps = 0.2 * min(1.0, *(r / max(abs(x), 1e-300) for r, x in zip(room, du)))
    if eps < 1e-3:
        reject()  # a control trimmed at its stop
    i_lon = [ss.states.index(s) for s in PLANE]
    i_u = [ss.inputs.index(c) for c in d.inputs]
    A, B = ss.A[np.ix_(i_lon, i_lon)], ss.B[np.ix_(i_lon, i_u)]
    K6 = np.hstack([d.K, np.zeros((2, 2))])  # no feedback of altitude and north
    Acl = A - B @ K6
    # a step resolving the fastest closed-loop mode (|lambda| dt <= 0.05: Bryson's default
    # weights put a pitch-rate pole near -1000 1/s on the smallest airplanes)
    T = 2.0
    dt = T / np.ceil(T / min(0.002, 0.05 / np.abs(np.linalg.eigvals(Acl)).max()))
    errors = []
    for amp in (eps, eps / 2):
        dz = amp * direction
        try:
            res = _fly(ac, tr, dz, [sf], T, dt)
        except InputError as exc:  # a loop too stiff for the step
            assert exc.field == "dt", exc
            reject()
        assert res.stop_reason == "duration"
        h = res.history.channels
        t = res.history.t
        z = np.column_stack([h["u"], h["w"], h["q"], h["theta"], h["altitude"], h["north"]])
        z0 = np.r_[d.x0, tr.altitude, 0.0]
        # the law, at every recorded instant (no control reached a limit: the scaling above)
        u_law = d.u0[None, :] - (z[:, :4] - d.x0[None, :]) @ d.K.T
        for j, c in enumerate(d.inputs):
            lo, hi = ac.controls[c].min, ac.controls[c].max
            assert lo < h[c].min() and h[c].max() < hi, c
            np.testing.assert_allclose(h[c], u_law[:, j], rtol=0, atol=1e-12 * max(1.0, abs(d.u0[j])))
        # the flight against the linear closed loop, the along-track distance relative to the trim's
        dz6 = np.r_[dz, 0.0, 0.0]
        lin = _linear_response(Acl, dz6, t)
        dev = z - z0
        dev[:, 5] -= np.cos(tr.gamma) * tr.speed * t  # north: the trim flies on (heading 0)
        err = np.abs((dev - lin) / SCALE).max() / np.abs(lin / SCALE).max()
        errors.append(err)
    assert errors[0] < 0.05, f"the closed loop left its linear response by {errors[0]:.2%}"
    assert errors[1] < 0.6 * errors[0] or errors[1] < 1e-6, errors


@SETTINGS
@given(data=st.data())
def test_pid_on_pitch_applies_its_law(data):
    ac = data.draw(fst.aircraft(propulsion=data.draw(st.sampled_from(POWERED))))
    tr = _level_trim(data, ac)
    kp, ki, kd = (data.draw(st.floats(-2.0, -0.1)), data.draw(st.floats(-1.0, 0.0)), data.draw(st.floats(-0.3, 0.0)))
    sp = tr.theta + np.radians(data.draw(st.floats(-1.0, 1.0)))
    pid = PID("theta", "elevator", kp=kp, ki=ki, kd=kd, setpoint=sp, name="pitch")
    try:
        res = simulate(ac, x0=tr.state, controls=tr.controls, controllers=[pid], duration=1.0, dt=0.002)
    except InputError as exc:
        assert exc.field == "dt", exc
        reject()
    h = res.history.channels
    t = res.history.t
    e = sp - h["theta"]
    theta_dot = h["q"] * np.cos(h["phi"]) - h["r"] * np.sin(h["phi"])
    xi = res.controller_states["pitch.integral"]
    lo, hi = ac.controls["elevator"].min, ac.controls["elevator"].max
    law = np.clip(tr.controls["elevator"] + kp * e + ki * xi + kd * (-theta_dot), lo, hi)
    np.testing.assert_allclose(h["elevator"], law, rtol=0, atol=1e-12)
    if lo < law.min() and law.max() < hi:  # no anti-windup acted: the integral is that of e
        # Simpson's rule on every second sample, a fourth-order quadrature like RK4's integral
        # (their difference measured up to 2.2e-9 of the largest error times the duration), and
        # the round-off of theta (the kernel's and the history's, 1e-16 rad apart)
        k = np.arange(0, len(t) - 2, 2)
        steps = (t[k + 2] - t[k]) / 6 * (e[k] + 4 * e[k + 1] + e[k + 2])
        np.testing.assert_allclose(xi[k + 2], np.cumsum(steps), rtol=0, atol=(2e-8 * np.abs(e).max() + 1e-15) * t[-1])
    assert xi[0] == 0.0 and pytest.approx(e[0]) == sp - tr.theta
