"""Edge cases of the equations: each asserts the physically right behaviour."""

import numpy as np
import pytest

from flightdyn.aero.base import FlowState
from flightdyn.dynamics import Environment, OneMinusCosineGust, evaluate, initial_state
from flightdyn.frames import wind_to_body_velocity
from flightdyn.simulation import StopCriteria, simulate


def test_alpha_dot_term_stays_bounded_in_a_flat_sideslip(navion_textbook):
    """(u w' - w u')/(u^2 + w^2) is singular as beta -> 90 deg; the model uses the
    cos(beta)^2-weighted form, so the pitch acceleration stays of ordinary size."""
    c = navion_textbook.neutral_controls()
    qd = []
    for b in (0.0, 89.0, 89.9, 89.99):
        u, v, w = wind_to_body_velocity(50.0, np.radians(5.0), np.radians(b))
        ev = evaluate(0.0, initial_state(altitude=500.0, u=u, v=v, w=w), c, navion_textbook)
        qd.append(abs(ev.xdot[7]))
    assert max(qd) < 10.0 * max(qd[0], 1.0)


def test_theta_from_gamma_satisfies_the_flight_path_relation_everywhere():
    from flightdyn.analysis.trim import theta_from_gamma

    rng = np.random.default_rng(3)
    a, b = rng.uniform(-0.5, 1.4, 4000), rng.uniform(-0.5, 0.5, 4000)
    ph, g = rng.uniform(-1.2, 1.2, 4000), rng.uniform(-1.5, 1.5, 4000)
    A = np.cos(a) * np.cos(b)
    B = np.sin(ph) * np.sin(b) + np.cos(ph) * np.sin(a) * np.cos(b)
    ok = np.abs(np.sin(g)) <= np.hypot(A, B)
    th = theta_from_gamma(a, b, ph, g)
    np.testing.assert_allclose((A * np.sin(th) - B * np.cos(th))[ok], np.sin(g)[ok], atol=1e-12)
    # the branch with theta - atan2(B, A) in [-90, 90] deg: wings-level, theta = gamma + alpha
    lev = theta_from_gamma(a, 0.0, 0.0, g)
    np.testing.assert_allclose(lev, g + a, atol=1e-12)
    assert float(np.degrees(theta_from_gamma(np.radians(8), 0, 0, np.radians(-84)))) == pytest.approx(-76.0)


def test_adaptive_integrator_honours_a_one_sided_load_factor_limit(navion_textbook):
    from dataclasses import replace
    from flightdyn.aircraft import Limits
    from flightdyn.inputs import Step

    ac = replace(navion_textbook, limits=Limits(nz_max=2.0))
    kw = dict(duration=10.0, trim={"speed": 53.64, "altitude": 1000.0}, inputs={"elevator": Step(0.5, -0.2)})
    a = simulate(ac, integrator="adaptive", **kw)
    b = simulate(ac, integrator="rk4", **kw)
    assert a.stop_reason == b.stop_reason == "load_factor"
    assert a.stop_time == pytest.approx(b.stop_time, abs=0.02)


def test_alpha_dot_in_a_gust_is_the_rate_of_the_air_relative_alpha(navion_textbook):
    g = OneMinusCosineGust(amplitude=5.0, start=1.0, duration=1.0)
    env = Environment(gust=g)
    res = simulate(navion_textbook, duration=2.2, dt=0.001, env=env, trim={"speed": 53.64, "altitude": 1000.0})
    t, alpha = res.history.t, res.history["alpha"]
    beta = res.history["beta"]
    numeric = np.gradient(alpha, t) * np.cos(beta) ** 2
    model = np.array(
        [
            float(
                evaluate(
                    ti, xi, {k: res.history[k][i] for k in navion_textbook.controls}, navion_textbook, env
                ).alpha_dot
            )
            for i, (ti, xi) in enumerate(zip(t, _states(res)))
        ]
    )
    inside = (t > 1.1) & (t < 1.9)
    np.testing.assert_allclose(model[inside], numeric[inside], atol=2e-3 * np.max(np.abs(numeric[inside])) + 1e-4)
    assert np.max(np.abs(numeric[inside])) > 0.1  # the gust really changes alpha quickly


def _states(res):
    from flightdyn.frames import euler_to_quat

    h = res.history
    q = euler_to_quat(h["phi"], h["theta"], h["psi"])
    return np.column_stack([h["north"], h["east"], -h["altitude"], h["u"], h["v"], h["w"], h["p"], h["q"], h["r"], q])


def test_pitching_moment_is_continuous_through_alpha_180(navion_textbook):
    m = navion_textbook.aero
    a = np.array([np.pi - 1e-6, -np.pi + 1e-6])
    co = m.coefficients(FlowState(V=50.0, alpha=a, beta=0.0), {})
    assert abs(co.Cm[0] - co.Cm[1]) < 1e-5
    assert abs(co.CZ[0] - co.CZ[1]) < 1e-5 and abs(co.CX[0] - co.CX[1]) < 1e-5


def test_drag_never_negative(navion_textbook):
    a = np.radians(np.linspace(-179, 179, 3581))
    co = navion_textbook.aero.coefficients(FlowState(V=50.0, alpha=a, beta=0.0), {})
    CD = -(co.CX * np.cos(a) + co.CZ * np.sin(a))
    assert CD.min() >= -1e-12


def test_fast_path_names_the_stop_reason_in_wind(navion):
    env = Environment(wind_ned=(-20.0, 0.0, 0.0))
    res = simulate(
        navion,
        duration=5.0,
        dt=0.01,
        env=env,
        trim={"speed": 60.0, "altitude": 800.0},
        stop=StopCriteria(speed_max=59.0),
    )
    assert res.stop_reason == "diverged" and "airspeed" in res.message


def test_rk4_run_ends_exactly_at_the_duration(navion):
    res = simulate(navion, duration=1.0, dt=0.15, trim={"speed": 60.0, "altitude": 800.0})
    assert res.history.t[-1] == pytest.approx(1.0)
    assert res.stop_time == pytest.approx(1.0)


def test_clmax_the_lift_curve_cannot_peak_at_is_a_clear_error():
    """CLmax below the stalled flat plate's lift (CN90/2), or barely above CL0: an error that
    names CLmax and says why, not a root-finder's exception."""
    from flightdyn.aero.base import Reference
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
    from flightdyn.errors import InputError

    for clmax in (0.5, 0.12):
        with pytest.raises(InputError) as e:
            DerivativeModel(StabilityDerivatives(CL0=0.1, CLa=4.4, CLmax=clmax), Reference(1.0, 1.0, 1.0))
        assert "CLmax" in str(e.value) and "CN90" in str(e.value)
    # lowering CN90 makes a small CLmax possible, and the lift curve then peaks at it
    m = DerivativeModel(StabilityDerivatives(CL0=0.1, CLa=4.4, CLmax=0.5, CN90=0.8), Reference(1.0, 1.0, 1.0))
    a = np.linspace(-1.5, 1.5, 30001)
    assert float(np.max(m._static_lift(a))) == pytest.approx(0.5, abs=1e-5)


def test_rk4_stability_limit_closed_forms():
    """RK4's stability region crosses the negative real axis at -2.7853 and reaches the
    imaginary axis at +/-2.8284 (2 sqrt 2)."""
    from flightdyn.simulation import _rk4_amplification, rk4_step_limit

    assert rk4_step_limit(-1.0) == pytest.approx(2.785293563, rel=1e-8)
    assert abs(_rk4_amplification(-2.785293563)) == pytest.approx(1.0, abs=1e-8)
    assert rk4_step_limit(-1e-6 + 1j) == pytest.approx(2.0 * np.sqrt(2.0), rel=1e-4)
    assert rk4_step_limit(0.5) == np.inf


def test_the_step_check_at_a_vertical_attitude(navion):
    """At 90 deg of pitch, with the body rates of a pull-up, the step check finds the
    airplane's modes as at any attitude (the Euler angles are singular there, the quaternion
    is not): the same limit as 1 deg away from vertical, and the run flies."""
    from flightdyn.dynamics import initial_state
    from flightdyn.errors import InputError

    limits = []
    for theta in (89.0, 90.0):
        x0 = initial_state(altitude=2000.0, u=50.0, q=0.3, r=0.2, theta=np.radians(theta))
        assert simulate(navion, x0=x0, duration=1.0, dt=0.01).stop_reason == "duration"
        with pytest.raises(InputError) as e:
            simulate(navion, x0=x0, duration=5.0, dt=1.0)
        limits.append(float(str(e.value).split("dt < ")[1].split(" s")[0]))
    assert limits[1] == pytest.approx(limits[0], rel=0.05) and limits[1] > 0.1


def test_a_step_beyond_rk4_stability_is_refused_before_flying(navion):
    """--dt 1 used to fly into a numerical divergence reported as a structural overload:
    it is refused, naming dt, the limit and the mode; a step just inside the limit flies
    (with a warning that the mode is poorly resolved)."""
    from flightdyn.errors import InputError

    trim = {"speed": 53.64, "altitude": 1000.0}
    with pytest.raises(InputError) as e:
        simulate(navion, duration=20.0, dt=1.0, trim=trim)
    assert e.value.field == "dt" and "stability limit" in str(e.value)
    lim = float(str(e.value).split("dt < ")[1].split(" s")[0])
    with pytest.warns(UserWarning, match="poorly resolved"):
        res = simulate(navion, duration=20.0, dt=0.9 * lim, trim=trim)
    assert res.stop_reason == "duration"
    assert abs(res.history["altitude"][-1] - 1000.0) < 5.0
