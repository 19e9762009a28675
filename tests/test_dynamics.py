"""Equations of motion: conservation laws and closed-form solutions."""

import numpy as np
import pytest

from flightdyn.dynamics import Environment, initial_state, state_derivative
from flightdyn.frames import quat_to_dcm
from flightdyn.mass import ConstantMass, PrescribedInertia, inertia_tensor
from flightdyn.simulation import StopCriteria, simulate

from conftest import bare_body

NO_GRAVITY = Environment(gravity=0.0)
FREE = StopCriteria(altitude_min=-1e9, altitude_max=1e9, speed_max=1e9, rate_max=1e9)


def _angular_momentum_inertial(xs, I_of_t, ts):
    """H_ned = C^T I(t) w for every sample (C: earth -> body)."""
    C = quat_to_dcm(xs[:, 9:13])
    I = np.array([I_of_t(t) for t in ts])
    return np.einsum("nji,njk,nk->ni", C, I, xs[:, 6:9])


def test_torque_free_asymmetric_body_conserves_momentum_and_energy():
    # full, asymmetric inertia tensor (all products non-zero), tumbling near the unstable axis
    I = inertia_tensor(1200.0, 2700.0, 3300.0, Ixy=80.0, Ixz=150.0, Iyz=-60.0)
    ac = bare_body(ConstantMass(1000.0, [0, 0, 0], I))
    x0 = initial_state(altitude=1000.0, p=0.4, q=1.5, r=-0.3, phi=0.2, theta=0.1, psi=-0.5)
    res = simulate(ac, x0=x0, duration=60.0, dt=0.001, env=NO_GRAVITY, stop=FREE)
    xs = np.column_stack([res.history[n] for n in ("north", "east")] + [-res.history["altitude"]])
    assert res.stop_reason == "duration"
    # recover the state vectors from the recorded channels
    from flightdyn.frames import euler_to_quat

    q = euler_to_quat(res.history["phi"], res.history["theta"], res.history["psi"])
    w = np.column_stack([res.history["p"], res.history["q"], res.history["r"]])
    X = np.column_stack([xs, np.zeros((len(w), 3)), w, q])
    H = _angular_momentum_inertial(X, lambda t: I, res.history.t)
    E = 0.5 * np.einsum("ni,ij,nj->n", w, I, w)
    dH = np.max(np.linalg.norm(H - H[0], axis=1)) / np.linalg.norm(H[0])
    dE = np.max(np.abs(E - E[0])) / E[0]
    assert dH < 1e-8, dH
    assert dE < 1e-8, dE


def _states(res):
    """The 13-state vectors of a run's history (quaternion from the Euler angles)."""
    from flightdyn.frames import euler_to_quat

    h = res.history
    q = np.array([euler_to_quat(a, b, c) for a, b, c in zip(h["phi"], h["theta"], h["psi"])])
    return np.column_stack([h["north"], h["east"], -h["altitude"], h["u"], h["v"], h["w"], h["p"], h["q"], h["r"], q])


def test_time_varying_inertia_conserves_inertial_angular_momentum():
    """M = I w_dot + I_dot w + w x (I w) = 0  =>  R(t) I(t) w(t) is constant (Grant's thesis, eq. 2-46).
    A wrong sign or a missing I_dot w term breaks this at the 1e-2 level."""
    I0 = inertia_tensor(1000.0, 2000.0, 2600.0, Ixz=120.0, Ixy=40.0)
    dI = inertia_tensor(300.0, -200.0, 150.0, Ixz=60.0, Iyz=25.0)

    def I_of_t(t):
        return I0 + dI * np.sin(0.7 * t)

    def Idot(t):
        return dI * 0.7 * np.cos(0.7 * t)

    ac = bare_body(PrescribedInertia(800.0, [0, 0, 0], I_of_t, Idot))
    x0 = initial_state(altitude=1000.0, p=0.8, q=-0.4, r=0.6)
    # the compiled engine (I(t) sampled at the RK4 stage times) and the Python loop
    res = simulate(ac, x0=x0, duration=10.0, dt=0.002, env=NO_GRAVITY, stop=FREE)
    assert res.compiled
    from flightdyn.simulation import _rk4

    ts_py, xs_py, _, _ = _rk4(ac, NO_GRAVITY, x0, lambda t, x: {}, 10.0, 0.002, FREE, None)
    for ts, xs in ((res.history.t, _states(res)), (ts_py, xs_py)):
        H = _angular_momentum_inertial(xs, I_of_t, ts)
        drift = np.max(np.linalg.norm(H - H[0], axis=1)) / np.linalg.norm(H[0])
        assert drift < 1e-8, drift
        # and the body rates really do change (the test is not trivially satisfied)
        assert np.ptp(xs[:, 6]) > 0.1
    xc = _states(res)
    np.testing.assert_allclose(xc[:, :9], xs_py[:, :9], rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.abs(np.sum(xc[:, 9:] * xs_py[:, 9:], axis=1)), 1.0, atol=1e-12)


def test_ballistic_flight_matches_closed_form():
    ac = bare_body(ConstantMass(500.0, [0, 0, 0], np.diag([100.0, 200.0, 250.0])))
    env = Environment()
    u0, w0 = 40.0, -15.0  # body axes, level attitude: w < 0 is climbing
    x0 = initial_state(altitude=2000.0, u=u0, w=w0, theta=0.0)
    res = simulate(ac, x0=x0, duration=8.0, dt=0.01, env=env, stop=FREE)
    t = res.history.t
    g = env.gravity
    np.testing.assert_allclose(res.history["north"], u0 * t, rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(res.history["altitude"], 2000.0 - w0 * t - 0.5 * g * t**2, rtol=1e-10, atol=1e-7)
    assert np.max(np.abs(res.history["east"])) < 1e-9


def test_trimmed_navion_holds_altitude_and_speed(navion):
    res = simulate(navion, duration=60.0, dt=0.01, trim={"speed": 60.0, "altitude": 1000.0})
    h, V = res.history["altitude"], res.history["V"]
    assert np.max(np.abs(h - 1000.0)) < 0.5
    assert np.max(np.abs(V - 60.0)) < 0.05


def _fit_damped(t, y):
    from scipy.optimize import curve_fit

    def model(t, A, s, wd, ph, c0, c1):
        return A * np.exp(-s * t) * np.sin(wd * t + ph) + c0 + c1 * t

    best = None
    for wd0 in (1.5, 2.5, 3.5):
        try:
            p, _ = curve_fit(model, t, y, p0=[np.ptp(y), 1.5, wd0, 0.0, 0.0, 0.0], maxfev=20000)
        except RuntimeError:
            continue
        err = np.sum((model(t, *p) - y) ** 2)
        if best is None or err < best[0]:
            best = (err, p)
    return best[1]


def test_elevator_doublet_excites_the_textbook_short_period(navion_textbook):
    from flightdyn.inputs import Doublet

    res = simulate(
        navion_textbook,
        duration=12.0,
        dt=0.005,
        trim={"speed": 53.6448, "altitude": 0.0 + 10.0},
        inputs={"elevator": Doublet(1.0, 0.6, np.radians(1.0))},
    )
    t, q = res.history.t, res.history["q"]
    m = (t >= 1.6) & (t <= 5.0)
    A, s, wd, ph, c0, c1 = _fit_damped(t[m] - 1.6, q[m])
    wn = np.hypot(s, wd)
    # textbook short period (Nelson; the Navion report, Appendix 2): wn = 3.6083 rad/s, zeta = 0.6957
    assert wn == pytest.approx(3.6083, rel=0.10)
    assert s / wn == pytest.approx(0.6957, rel=0.10)


def test_positive_aileron_rolls_left(navion_textbook):
    """Convention (docs/conventions.md): positive aileron = right aileron trailing edge down,
    a negative (left-wing-down) rolling moment for Clda < 0."""
    from flightdyn.inputs import Pulse

    res = simulate(
        navion_textbook,
        duration=3.0,
        dt=0.01,
        trim={"speed": 53.6448, "altitude": 500.0},
        inputs={"aileron": Pulse(0.5, 1.0, np.radians(5.0))},
    )
    t, p, phi = res.history.t, res.history["p"], res.history["phi"]
    during = (t > 0.5) & (t <= 1.5)
    assert np.all(p[during] < 1e-9) and p.min() < -np.radians(5)
    assert phi[-1] < -np.radians(5)


def test_vertical_dive_through_theta_minus_90(navion):
    x0 = initial_state(altitude=2000.0, u=40.0, theta=-np.pi / 2 + 0.02)
    res = simulate(
        navion,
        x0=x0,
        duration=3.0,
        dt=0.01,
        controls={"throttle": 0.0, "elevator": 0.0},
        stop=StopCriteria(nz_max=20, nz_min=-20),
    )
    assert res.stop_reason == "duration"
    assert np.all(np.isfinite(res.history["theta"]))
    assert res.history["theta"].min() < np.radians(-85)
    assert res.history["altitude"][-1] < 2000.0 - 100.0


def test_loop_passes_theta_plus_90(navion):
    x0 = initial_state(altitude=1500.0, u=85.0)
    res = simulate(
        navion,
        x0=x0,
        duration=12.0,
        dt=0.005,
        controls={"throttle": 1.0, "elevator": np.radians(-12.0)},
        stop=StopCriteria(nz_max=20.0, nz_min=-20.0),
    )
    assert res.stop_reason == "duration", res.message
    # the body x axis in NED: from north, through straight up, to pointing south
    from flightdyn.frames import euler_to_dcm

    C = euler_to_dcm(res.history["phi"], res.history["theta"], res.history["psi"])
    nose = C[:, 0, :]  # rows of C are body axes in NED
    assert nose[:, 2].min() < -0.99  # pointed straight up
    assert nose[:, 0].min() < -0.5  # and then back over the top
    assert np.all(np.isfinite(res.history["q"]))


def test_state_derivative_is_batched(navion):
    x = np.stack([initial_state(altitude=1000.0 + 10 * i, u=50.0 + i, theta=0.01 * i) for i in range(5)])
    xd = state_derivative(0.0, x, {"elevator": np.zeros(5), "throttle": np.full(5, 0.6)}, navion)
    for i in range(5):
        np.testing.assert_allclose(
            xd[i], state_derivative(0.0, x[i], {"elevator": 0.0, "throttle": 0.6}, navion), rtol=1e-12, atol=1e-12
        )


def test_steady_wind_acts_through_the_air_relative_velocity(navion):
    """Trimmed in a steady 10 m/s headwind, the airplane flies the same airspeed and attitude
    and its ground speed is 10 m/s lower (Galilean invariance of a uniform steady wind)."""
    calm = simulate(navion, duration=10.0, dt=0.01, trim={"speed": 60.0, "altitude": 1000.0})
    env = Environment(wind_ned=(-10.0, 0.0, 0.0))
    windy = simulate(navion, duration=10.0, dt=0.01, trim={"speed": 60.0, "altitude": 1000.0}, env=env)
    np.testing.assert_allclose(windy.history["V"], calm.history["V"], atol=1e-9)
    np.testing.assert_allclose(windy.history["theta"], calm.history["theta"], atol=1e-9)
    ground = np.gradient(windy.history["north"], windy.history.t)
    assert np.median(ground) == pytest.approx(
        np.median(np.gradient(calm.history["north"], calm.history.t)) - 10.0, abs=1e-6
    )


def test_up_gust_raises_alpha_by_atan_w_over_v(navion):
    """A sharp-edged-like 1-cosine up-gust: at its peak, before the airplane responds much,
    the angle of attack rises by close to atan(w_g / V) (the classic gust increment)."""
    from flightdyn.dynamics import OneMinusCosineGust

    g = OneMinusCosineGust(amplitude=3.0, start=1.0, duration=0.2)
    res = simulate(navion, duration=1.2, dt=0.002, trim={"speed": 60.0, "altitude": 1000.0}, env=Environment(gust=g))
    a = res.history["alpha"]
    da = a.max() - a[0]
    assert da == pytest.approx(np.arctan(3.0 / 60.0), rel=0.15)
    assert res.history.t[np.argmax(a)] == pytest.approx(1.1, abs=0.03)


def test_stall_limits_lift_at_clmax_and_flat_plate_beyond(navion):
    """Lift follows the linear law, peaks at exactly CLmax, and at 60 deg is the flat-plate
    value CN90 sin(a) cos(a) (docs/aircraft-files.md), not the linear 4.6."""
    from flightdyn.aero.base import FlowState

    m = navion.aero
    d = m.d
    a = np.radians(np.linspace(-40, 89, 25801))
    co = m.coefficients(FlowState(V=60.0, alpha=a, beta=0.0), {})
    CL = -co.CZ * np.cos(a) + co.CX * np.sin(a)
    assert CL.max() == pytest.approx(d.CLmax, rel=1e-4)
    assert CL.min() == pytest.approx(-d.CLmax, rel=1e-4)
    small = np.abs(a) < np.radians(4)
    # the logistic blend leaks exp(-M (a_c - a)) ~ 1e-5 into the attached range (M = 50/rad)
    np.testing.assert_allclose(CL[small], d.CL0 + d.CLa * a[small], rtol=0, atol=5e-5)
    i60 = np.argmin(np.abs(a - np.radians(60)))
    assert CL[i60] == pytest.approx(d.CN90 * np.sin(a[i60]) * np.cos(a[i60]), rel=1e-3)


def test_each_lift_curve_peaks_at_its_own_clmax_when_models_are_built_in_turn(navion):
    """The blend centres are kept per lift curve (CL0, CLa, CLmax, sharpness, CN90): models
    built one after another, as a Monte Carlo builds them, each peak at their own CLmax,
    whether another derivative (Cma) or the lift curve itself differs from the last one."""
    from dataclasses import replace

    from flightdyn.aero.base import FlowState
    from flightdyn.aero.derivatives import _CENTRES, DerivativeModel

    d0 = navion.aero.d
    a = np.radians(np.linspace(0, 30, 30001))
    for d in (replace(d0, Cma=1.3 * d0.Cma), replace(d0, CLmax=1.2), replace(d0, CLa=0.8 * d0.CLa), d0):
        m = DerivativeModel(d, navion.aero.reference)
        co = m.coefficients(FlowState(V=60.0, alpha=a, beta=0.0), {})
        CL = -co.CZ * np.cos(a) + co.CX * np.sin(a)
        assert CL.max() == pytest.approx(d.CLmax, rel=1e-4)
        _CENTRES.clear()  # solved afresh: the kept centres are those bits
        fresh = DerivativeModel(d, navion.aero.reference)
        assert (m.a_stall_pos, m.a_stall_neg) == (fresh.a_stall_pos, fresh.a_stall_neg)


def test_adaptive_and_rk4_integrators_agree(navion):
    """From a perturbed trim (smooth motion, no input edges) RK4 at dt = 0.01 s and DOP853 at
    1e-10 agree to RK4's O(dt^4) truncation error."""
    from flightdyn.analysis.trim import trim

    tr = trim(navion, 55.0, 600.0)
    x0 = tr.state.copy()
    x0[7] += 0.1  # pitch-rate kick
    x0[6] += 0.2  # roll-rate kick
    kw = dict(x0=x0, controls=tr.controls, duration=8.0, dt=0.01)
    a = simulate(navion, integrator="adaptive", rtol=1e-11, atol=1e-11, **kw)
    b = simulate(navion, integrator="rk4", **kw)
    for ch, tol in (("altitude", 1e-6), ("V", 1e-7), ("theta", 1e-8), ("q", 1e-7), ("phi", 1e-8)):
        np.testing.assert_allclose(a.history[ch], b.history[ch], atol=tol)


def test_adaptive_integrator_locates_ground_impact(navion):
    x0 = initial_state(altitude=100.0, u=50.0, theta=np.radians(-30.0))
    res = simulate(navion, x0=x0, duration=20.0, integrator="adaptive", controls={"throttle": 0.0})
    assert res.stop_reason == "ground_impact"
    assert res.history["altitude"][-1] == pytest.approx(0.0, abs=1e-6)
    fast = simulate(navion, x0=x0, duration=20.0, controls={"throttle": 0.0})
    assert res.stop_time == pytest.approx(fast.stop_time, abs=2e-3)


def test_trim_on_another_heading_in_wind_is_the_same_air_relative_flight(navion):
    """Trimmed for heading 90 deg in a north wind, the airplane flies east at the trim airspeed
    with the wind drifting it north; airspeed, alpha and altitude hold."""
    env = Environment(wind_ned=(6.0, 0.0, 0.0))
    res = simulate(
        navion, duration=20.0, dt=0.01, env=env, trim={"speed": 60.0, "altitude": 800.0, "heading": np.radians(90.0)}
    )
    h = res.history
    assert np.max(np.abs(h["V"] - 60.0)) < 0.05
    assert np.max(np.abs(h["altitude"] - 800.0)) < 0.5
    assert np.median(np.gradient(h["east"], h.t)) == pytest.approx(
        60.0 * np.cos(h["alpha"][0] - h["theta"][0]), rel=1e-3
    )
    assert np.median(np.gradient(h["north"], h.t)) == pytest.approx(6.0, abs=0.05)
