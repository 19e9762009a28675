"""flightdyn.dynamics.evaluate against the independent oracle (tests/oracle.py) on random
aircraft (tests/strategies.py): stability and body axes, offset reference point and CG,
alpha-dot terms, stall, constant-thrust and momentum-theory engines (single, twin, mixed),
constant and time-varying inertia, steady wind, troposphere and isothermal layer.

The oracle's documented reading and flightdyn at a11b176 differed in two named places
(oracle.py docstring, "Interpretation switches"): the stall blend (the package was changed
to the documented Beard & McLain form) and the lift the polar squares (the documentation
was corrected: the static lift, which keeps the model affine in alpha-dot).  The parity
tests run the oracle with its documented readings.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import oracle
import strategies as fst
from flightdyn.dynamics import Environment, evaluate

RTOL = 1e-9
PARITY = settings(
    max_examples=200,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
FEW = settings(PARITY, max_examples=40)


# ---------------------------------------------------------------- comparison helpers
def _norm(a) -> float:
    return float(np.linalg.norm(np.asarray(a, dtype=float)))


def _close(name, got, want, scale, failures):
    """|got - want| <= RTOL (|want| + scale), element-wise; collects the failures."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    err = np.abs(got - want)
    tol = RTOL * (np.abs(want) + scale)
    if not np.all(err <= tol):
        failures.append(f"{name}: got {got}, package {want}, |diff| {err.max():.3g} > tol {tol.min():.3g}")


def compare(oa: oracle.OracleAircraft, ac, x, controls, wind, t=0.0) -> list[str]:
    """Every output of evaluate() against the oracle; returns the list of mismatches."""
    ev = evaluate(t, x, controls, ac, Environment(wind_ned=tuple(float(v) for v in wind)))
    xd, out = oracle.xdot(oa, x, controls, wind)
    I = np.asarray(oa.inertia, dtype=float)
    omega, v_b = x[6:9], x[3:6]
    qS = out["qbar"] * oa.S
    F_scale = qS * (1.0 + _norm(out["coefficients"][:3])) + out["thrust"] + _norm(out["force"])
    arms = [_norm(np.subtract(oa.ref_point, oa.cg))] + [_norm(np.subtract(e.position, oa.cg)) for e in oa.engines]
    M_scale = qS * (oa.b + oa.c) * (1.0 + _norm(out["coefficients"][3:])) + max(arms) * F_scale + _norm(out["moment"])
    acc_scale = F_scale / oa.m + oracle.G0 + _norm(omega) * _norm(v_b)
    rate_scale = np.linalg.norm(np.linalg.inv(I), 2) * (
        M_scale + np.linalg.norm(oa.inertia_rate, 2) * _norm(omega) + _norm(omega) ** 2 * np.linalg.norm(I, 2)
    )
    V = out["V"]
    f: list[str] = []
    _close("xdot[pos]", xd[0:3], ev.xdot[0:3], _norm(v_b), f)
    _close("xdot[vel]", xd[3:6], ev.xdot[3:6], acc_scale, f)
    _close("xdot[rates]", xd[6:9], ev.xdot[6:9], rate_scale, f)
    _close("xdot[quat]", xd[9:13], ev.xdot[9:13], _norm(omega), f)
    _close("V", out["V"], ev.V, V, f)
    _close("alpha", out["alpha"], ev.alpha, 1.0, f)
    _close("beta", out["beta"], ev.beta, 1.0, f)
    _close("qbar", out["qbar"], ev.qbar, out["qbar"], f)
    _close("rho", out["rho"], ev.rho, out["rho"], f)
    _close("mach", out["mach"], ev.mach, out["mach"], f)
    _close("thrust", out["thrust"], ev.thrust, out["thrust"] + oa.m * oracle.G0, f)
    _close("alpha_dot", out["alpha_dot"], ev.alpha_dot, acc_scale / V / max(abs(1.0 - out["slope"]), 1e-3), f)
    W = oa.m * oracle.G0
    for n in ("nx", "ny", "nz"):
        _close(n, out[n], getattr(ev, n), F_scale / W, f)
    _close("force", out["force"], ev.force, F_scale, f)
    _close("aero_force", out["aero_force"], ev.aero_force, F_scale, f)
    _close("moment", out["moment"], ev.moment, M_scale, f)
    _close("aero_moment", out["aero_moment"], ev.aero_moment, M_scale, f)
    _close(
        "coefficients",
        out["coefficients"],
        ev.coefficients,
        _norm(out["coefficients"]) + 1.0 + abs(out["alpha_dot"]) * oa.c / V * 10.0,
        f,
    )
    return f


def _draw_case(data, t=0.0, max_altitude=10000.0, tail_slide=False, **aircraft_options):
    ac = data.draw(fst.aircraft(**aircraft_options), label="aircraft")
    wind = data.draw(fst.winds(ac), label="wind_ned")
    x = data.draw(fst.flight_states(ac, wind_ned=wind, max_altitude=max_altitude, tail_slide=tail_slide), label="x")
    u = data.draw(fst.control_values(ac), label="controls")
    return ac, wind, x, u


# ---------------------------------------------------------------- parity with the package
@PARITY
@given(st.data())
def test_evaluate_matches_oracle_on_random_aircraft(data):
    """Everything random (axes, stall, alpha-dot, offset, propulsion, mass model, wind,
    state, controls); the oracle in the package's reading of the two switches."""
    t = data.draw(st.sampled_from([0.0, 0.7]), label="t")
    ac, wind, x, u = _draw_case(data, t=t)
    oa = oracle.OracleAircraft.from_flightdyn(ac, t=t)
    failures = compare(oa, ac, x, u, wind, t=t)
    assert not failures, f"{ac.name}\n" + "\n".join(failures)


@FEW
@given(st.data(), st.sampled_from(["stability", "body"]), st.sampled_from(["constant", "momentum", "mixed"]))
def test_stalled_offset_alpha_dot_aircraft_in_wind(data, axes, propulsion):
    """The hardest combination on purpose: stall, alpha-dot terms, offset reference point."""
    ac, wind, x, u = _draw_case(data, axes=axes, stall=True, alpha_dot=True, offset=True, propulsion=propulsion)
    oa = oracle.OracleAircraft.from_flightdyn(ac)
    failures = compare(oa, ac, x, u, wind)
    assert not failures, f"{ac.name}\n" + "\n".join(failures)


@FEW
@given(st.data(), st.sampled_from(["momentum", "mixed", "twin"]))
def test_tail_slide(data, propulsion):
    """|alpha| 90..180 deg: the propeller's axial speed clipped at zero, the periodic stalled
    Cma sin(alpha), the drag floor."""
    ac, wind, x, u = _draw_case(data, tail_slide=True, propulsion=propulsion)
    oa = oracle.OracleAircraft.from_flightdyn(ac)
    failures = compare(oa, ac, x, u, wind)
    assert not failures, f"{ac.name}\n" + "\n".join(failures)


@FEW
@given(st.data())
def test_isothermal_layer(data):
    """States between 11 and 19 km: ISA's isothermal layer."""
    ac = data.draw(fst.aircraft())
    x = data.draw(fst.flight_states(ac, max_altitude=19000.0))
    x[2] = -data.draw(st.floats(11000.0, 19000.0))
    u = data.draw(fst.control_values(ac))
    oa = oracle.OracleAircraft.from_flightdyn(ac)
    failures = compare(oa, ac, x, u, np.zeros(3))
    assert not failures, f"{ac.name}\n" + "\n".join(failures)


# ---------------------------------------------------------------- the two disagreements
def _hand_built(stall=True, CLq=0.0, k=0.0, sharpness=30.0):
    """A small fixed UAV (no engine) for the explicit disagreement cases."""
    from flightdyn.aero.base import Reference
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
    from flightdyn.aircraft import Aircraft
    from flightdyn.mass import ConstantMass, inertia_tensor

    ref = Reference(0.5, 2.0, 0.25)
    opts = dict(CLmax=1.0, stall_sharpness=sharpness) if stall else {}
    d = StabilityDerivatives(
        CL0=0.0, CLa=6.5, CLq=CLq, CD0=0.03, k=k, Cma=-0.5, Cmq=-10.0, CYb=-0.3, Clp=-0.5, Cnb=0.05, **opts
    )
    return Aircraft(
        "hand-built", ref, ConstantMass(5.0, (0, 0, 0), inertia_tensor(0.5, 0.6, 1.0)), DerivativeModel(d, ref)
    )


def _level_state(V, alpha, q=0.0):
    return np.array([0, 0, -100.0, V * np.cos(alpha), 0, V * np.sin(alpha), 0, q, 0, 1.0, 0, 0, 0])


def test_stall_blend_is_beard_and_mclain_eq_4_10():
    """Resolved disagreement: the package computed min(up + dn, 1); it now computes the
    documented blend up + dn - up dn (here the two differ by 1e-6 in sigma)."""
    ac = _hand_built(stall=True, sharpness=30.0)
    alpha = 0.05
    x = _level_state(20.0, alpha)
    ev = evaluate(0.0, x, {}, ac, Environment())
    _, out = oracle.xdot(oracle.OracleAircraft.from_flightdyn(ac), x, {})
    CL_package = ev.coefficients[0] * np.sin(alpha) - ev.coefficients[2] * np.cos(alpha)
    assert abs(CL_package - out["CL"]) <= 1e-9 * abs(out["CL"])
    old = oracle.OracleAircraft.from_flightdyn(ac, stall_blend="clipped_sum")
    assert abs(oracle.xdot(old, x, {})[1]["CL"] - out["CL"]) > 1e-7


def test_no_stall_means_attached_flow_at_every_angle():
    """A model without CLmax is attached at every angle: its stall blend is exactly zero, with
    no floating-point warning, and its lift is the linear CL0 + CLa alpha even at 60 deg."""
    import warnings

    ac = _hand_built(stall=False, sharpness=30.0)
    alpha = np.radians(np.linspace(-60.0, 60.0, 121))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sigma = ac.aero.stall_blend(alpha)
        scalar = ac.aero.stall_blend(0.3)
    assert np.array_equal(sigma, np.zeros_like(alpha)) and float(scalar) == 0.0
    a = np.radians(60.0)
    ev = evaluate(0.0, _level_state(20.0, a), {}, ac, Environment())
    CL = ev.coefficients[0] * np.sin(a) - ev.coefficients[2] * np.cos(a)
    d = ac.aero.d
    assert CL == pytest.approx(d.CL0 + d.CLa * a, rel=1e-9)


def test_polar_squares_the_static_lift():
    """Resolved disagreement: the documentation now says what the package computes, k CL_att^2
    with the static lift (affine in alpha-dot); the textbook reading with the rate lift
    included gives a different drag here (0.04411 against 0.03634)."""
    ac = _hand_built(stall=False, CLq=8.0, k=0.06)
    V, alpha = 20.0, 0.05
    x = _level_state(V, alpha, q=0.02 * 2 * V / 0.25)
    ev = evaluate(0.0, x, {}, ac, Environment())
    _, out = oracle.xdot(oracle.OracleAircraft.from_flightdyn(ac), x, {})
    CD_package = -(ev.coefficients[0] * np.cos(alpha) + ev.coefficients[2] * np.sin(alpha))
    assert abs(CD_package - out["CD"]) <= 1e-9 * out["CD"]
    textbook = oracle.OracleAircraft.from_flightdyn(ac, induced_drag_lift="linear")
    assert oracle.xdot(textbook, x, {})[1]["CD"] == pytest.approx(0.04411, abs=1e-5)


# ---------------------------------------------------------------- the oracle on its own
def _euler_dcm(phi, theta, psi):
    """3-2-1 elementary rotations, earth -> body (SLJ eq. 1.3-20)."""
    c, s = np.cos, np.sin
    R1 = np.array([[1, 0, 0], [0, c(phi), s(phi)], [0, -s(phi), c(phi)]])
    R2 = np.array([[c(theta), 0, -s(theta)], [0, 1, 0], [s(theta), 0, c(theta)]])
    R3 = np.array([[c(psi), s(psi), 0], [-s(psi), c(psi), 0], [0, 0, 1]])
    return R1 @ R2 @ R3


@settings(FEW)
@given(st.floats(-3.1, 3.1), st.floats(-1.55, 1.55), st.floats(-3.1, 3.1))
def test_oracle_quaternion_dcm_is_the_euler_dcm(phi, theta, psi):
    """The quaternion of a 3-2-1 rotation is the product of the three half-angle quaternions
    (q_psi (x) q_theta (x) q_phi); its DCM must equal the product of elementary rotations."""
    qz = np.array([np.cos(psi / 2), 0, 0, np.sin(psi / 2)])
    qy = np.array([np.cos(theta / 2), 0, np.sin(theta / 2), 0])
    qx = np.array([np.cos(phi / 2), np.sin(phi / 2), 0, 0])
    q = oracle.quat_product(oracle.quat_product(qz, qy), qx)
    np.testing.assert_allclose(oracle.dcm_ned_to_body(q), _euler_dcm(phi, theta, psi), atol=1e-14)


def test_oracle_isa_table_values():
    """USSA 1976 table: 22632.06 Pa / 0.36392 kg/m^3 / 216.65 K at 11 km, 5474.89 Pa at 20 km."""
    T, p, rho, a = oracle.isa(0.0)
    assert (T, p) == (288.15, 101325.0) and abs(rho - 1.2250) < 1e-4 and abs(a - 340.294) < 1e-3
    T, p, rho, a = oracle.isa(11000.0)
    assert abs(T - 216.65) < 1e-9 and abs(p - 22632.06) < 0.05 and abs(rho - 0.363918) < 1e-5
    T, p, rho, a = oracle.isa(19999.999)
    assert abs(p - 5474.89) < 0.05 and abs(rho - 0.0880348) < 1e-6


@settings(FEW)
@given(st.floats(0.0, 150.0), st.floats(0.0, 1e6))
def test_oracle_propeller_root(V, K):
    v = oracle.propeller_induced_velocity(V, K)
    assert v >= 0.0
    assert abs(v * (V + v) ** 2 - K) <= 1e-12 * max(K, 1e-300) + 1e-300
    roots = np.roots([1.0, 2.0 * V, V * V, -K])
    real_pos = [r.real for r in roots if abs(r.imag) < 1e-6 * (1 + abs(r)) and r.real > -1e-12]
    if K > 0:
        assert min(abs(r - v) for r in real_pos) <= 1e-6 * (v + 1e-9)


def test_oracle_static_thrust_closed_form():
    """propulsion.py: at V = 0 the static thrust is T0 = (2 rho A)^(1/3) (eta P)^(2/3)."""
    e = oracle.OracleEngine("momentum", diameter=1.8, rated_power=150e3, efficiency=0.8)
    T_atm, p, rho, a = oracle.isa(1000.0)
    T = oracle.engine_thrust(e, np.zeros(3), rho, 0.7)
    A = np.pi * 1.8**2 / 4
    P = 0.8 * 150e3 * 0.7 * rho / oracle.RHO_SL
    assert abs(T - (2 * rho * A) ** (1 / 3) * P ** (2 / 3)) <= 1e-12 * T


@settings(FEW)
@given(st.data(), st.sampled_from([oracle.READINGS_PACKAGE_A11B176, oracle.READINGS_DOCUMENTED]))
def test_oracle_alpha_dot_is_the_rate_of_alpha(data, readings):
    """The solved alpha-dot equals cos(beta)^2 d(alpha)/dt of the air-relative velocity along
    the oracle's own xdot (central difference in time, the attitude moving too), in wind;
    in both readings (the documented polar makes the model quadratic in alpha-dot)."""
    ac, wind, x, u = _draw_case(data, alpha_dot=True)
    oa = oracle.OracleAircraft.from_flightdyn(ac, **readings)
    xd, out = oracle.xdot(oa, x, u, wind)
    h = 1e-6 / max(1.0, _norm(xd[3:13]) / max(out["V"], 1.0))

    def alpha_at(xx):
        va = xx[3:6] - oracle.dcm_ned_to_body(xx[9:13]) @ wind
        return np.arctan2(va[2], va[0])

    da = np.angle(np.exp(1j * (alpha_at(x + h * xd) - alpha_at(x - h * xd)))) / (2 * h)
    expected = np.cos(out["beta"]) ** 2 * da
    scale = _norm(xd[3:6]) / out["V"] + _norm(x[6:9])
    assert abs(out["alpha_dot"] - expected) <= 1e-5 * scale


@settings(FEW)
@given(fst.aircraft(stall=True))
def test_blended_lift_peaks_at_CLmax(ac):
    """aero/derivatives.py: the blend centres are solved so that the blended static lift peaks
    at "exactly" CLmax.  Checked with the package's blend form (the one the centres were
    solved for) by a bounded Brent maximisation: the peak is CLmax to within 5e-5, not to
    round-off, because the package maximises on a 2.5e-4 rad grid (measured overshoot up to
    2e-5 at stall_sharpness 100: curvature ~ M^2/4 times (half the grid step)^2 / 2)."""
    from scipy.optimize import minimize_scalar

    oa = oracle.OracleAircraft.from_flightdyn(ac)
    oa = dataclasses.replace(oa, derivatives={**oa.derivatives, "CLq": 0.0, "CLad": 0.0})
    lift = lambda a: oracle.aero_coefficients(oa, 10.0, a, 0.0, 0.0, 0.0, 0.0, 0.0, {})["CL"]
    for sign, centre in ((1, oa.alpha_stall_pos), (-1, oa.alpha_stall_neg)):
        bounds = (centre - 0.2, centre + 0.1) if sign > 0 else (centre - 0.1, centre + 0.2)
        res = minimize_scalar(lambda a: -sign * lift(a), bounds=bounds, method="bounded", options={"xatol": 1e-12})
        assert abs(-res.fun - oa.CLmax) <= 5e-5, (sign, -res.fun, oa.CLmax)


@settings(FEW)
@given(
    st.lists(
        st.tuples(st.floats(0.1, 10.0), st.floats(-3, 3), st.floats(-3, 3), st.floats(-3, 3)), min_size=3, max_size=8
    )
)
def test_inertia_tensor_convention(points):
    """mass.py / Etkin & Reid eq. 4.5,6: for point masses I = sum m (|r|^2 1 - r r^T), i.e.
    Ixx = sum m (y^2 + z^2) and the product Ixy = sum m x y enters with a minus sign; the
    oracle takes the tensor as numbers, so the convention is checked here on its own."""
    from flightdyn.mass import inertia_tensor

    m = np.array([p[0] for p in points])
    r = np.array([p[1:] for p in points])
    I_ref = sum(mi * (ri @ ri * np.eye(3) - np.outer(ri, ri)) for mi, ri in zip(m, r))
    Ixx, Iyy, Izz = (np.sum(m * (r[:, (i + 1) % 3] ** 2 + r[:, (i + 2) % 3] ** 2)) for i in range(3))
    Ixy, Ixz, Iyz = (np.sum(m * r[:, i] * r[:, j]) for i, j in ((0, 1), (0, 2), (1, 2)))
    np.testing.assert_allclose(
        inertia_tensor(Ixx, Iyy, Izz, Ixy, Ixz, Iyz), I_ref, rtol=1e-12, atol=1e-12 * np.abs(I_ref).max()
    )


@settings(FEW)
@given(fst.aircraft())
def test_strategy_aircraft_are_plausible(ac):
    """The strategies' inertia is positive definite with the triangle inequality, the
    engines' directions are unit vectors and the sizes are in range."""
    ms = ac.mass.state(0.7)
    ev = np.linalg.eigvalsh(ms.inertia)
    assert ev[0] > 0 and ev[0] + ev[1] >= ev[2] * (1 - 1e-12)
    assert 0.3 <= ms.mass <= 2000.0 and 0.5 <= ac.reference.span <= 15.0
    for e in ac.propulsion:
        assert abs(np.linalg.norm(e.direction) - 1.0) < 1e-12
