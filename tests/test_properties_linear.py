"""Linearisation, modes and LQR design over random aircraft (tests/strategies.py), about
level, climbing and turning trims:

* A and B of :func:`flightdyn.analysis.linearize.linearize` are the Jacobians of the
  nonlinear equations of motion, here differentiated afresh: the reduced state (u, w, q,
  theta | v, p, r, phi, psi) mapped to the 13-state by a quaternion product written here,
  the state derivative from :func:`flightdyn.dynamics.evaluate`, the Euler-angle rates from
  the body rates, and Richardson-extrapolated central differences (fourth order);
* the flow-angle state choices ('angles', 'wind') are similarity transforms of the body one:
  the same eigenvalues;
* a mirror-symmetric airplane in wings-level flight has no coupling between the
  longitudinal and lateral planes (the cross blocks of A and B vanish) and every mode lies
  in one plane;
* the eigenvalues do not depend on the heading nor on the position on the flat earth;
* each mode is an eigenpair of A with its textbook parameters (Etkin & Reid, *Dynamics of
  Flight*, 3rd ed., ch. 6): wn = |lambda|, zeta = -Re(lambda)/|lambda|, period 2 pi/Im;
* the LQR gain solves the algebraic Riccati equation (checked here from P, K, Q, R) and
  stabilises the design model.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, reject, settings
from hypothesis import strategies as st

import strategies as fst
from flightdyn.analysis.control_design import lqr
from flightdyn.analysis.linearize import linearize
from flightdyn.analysis.modes import modes
from flightdyn.analysis.trim import trim
from flightdyn.dynamics import evaluate
from flightdyn.errors import TrimError

SETTINGS = settings(
    max_examples=20, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow]
)
DEG = fst.DEG
POWERED = ("constant", "momentum", "twin", "mixed")
BODY = ("u", "w", "q", "theta", "v", "p", "r", "phi", "psi")
LON, LAT = BODY[:4], BODY[4:]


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


def _quat_321(phi, theta, psi):
    """NED -> body quaternion of 3-2-1 Euler angles: a yaw, then a pitch, then a roll."""

    def axis(k, a):
        q = np.zeros(4)
        q[0], q[k] = np.cos(a / 2), np.sin(a / 2)
        return q

    return _quat_mul(axis(3, psi), _quat_mul(axis(2, theta), axis(1, phi)))


def _euler(quat):
    C = fst.earth_to_body(quat)
    return np.arctan2(C[1, 2], C[2, 2]), -np.arcsin(C[0, 2]), np.arctan2(C[0, 1], C[0, 0])


def _reduced_rate(ac, x_trim, controls, z):
    """d/dt of the reduced body-axis state ``z`` (BODY order) at ``z``, the position that of
    the trim: the equations of motion through evaluate, the Euler kinematics here."""
    u, w, q, theta, v, p, r, phi, psi = z
    x = np.concatenate([x_trim[0:3], [u, v, w, p, q, r], _quat_321(phi, theta, psi)])
    xd = evaluate(0.0, x, controls, ac).xdot
    sf, cf = np.sin(phi), np.cos(phi)
    phid = p + (q * sf + r * cf) * np.tan(theta)
    thetad = q * cf - r * sf
    psid = (q * sf + r * cf) / np.cos(theta)
    return np.array([xd[3], xd[5], xd[7], thetad, xd[4], xd[6], xd[8], phid, psid])


def _jacobian(f, z0, h):
    """Richardson-extrapolated central differences of f at z0, steps h (one per column)."""

    def central(hh):
        cols = []
        for j in range(len(z0)):
            e = np.zeros(len(z0))
            e[j] = hh[j]
            cols.append((f(z0 + e) - f(z0 - e)) / (2 * hh[j]))
        return np.array(cols).T

    return (4 * central(h / 2) - central(h)) / 3


def _trimmed(data, ac, kinds=("level", "climb", "turn")):
    kind = data.draw(st.sampled_from(kinds), label="condition")
    kw = {
        "level": {},
        "climb": {"gamma": data.draw(st.floats(-8.0, 8.0)) * DEG},
        "turn": {"bank": data.draw(st.floats(-45.0, 45.0)) * DEG},
    }[kind]
    n = 1.0 / np.cos(kw.get("bank", 0.0))
    V = fst.sensible_speed(ac) * np.sqrt(n) * data.draw(st.floats(1.0, 1.6), label="speed factor")
    try:
        return trim(ac, V, data.draw(st.floats(0.0, 3000.0), label="altitude"), diagnose=False, **kw)
    except TrimError as exc:
        assert exc.constraint in set(ac.controls) | {"alpha", "stall"}, f"trim failed without a physical limit: {exc}"
        reject()


@SETTINGS
@given(data=st.data())
def test_A_and_B_are_the_jacobians_of_the_equations_of_motion(data):
    ac = data.draw(fst.aircraft(propulsion=data.draw(st.sampled_from(POWERED))))
    tr = _trimmed(data, ac)
    ss = linearize(ac, tr)
    assert ss.states == BODY and ss.inputs == tuple(ac.controls)
    x = tr.state
    z0 = np.array([x[3], x[5], x[7], *_euler(x[9:13])[1:2], x[4], x[6], x[8], _euler(x[9:13])[0], _euler(x[9:13])[2]])
    np.testing.assert_allclose(ss.x0, z0, rtol=0, atol=1e-12 * tr.speed)
    A = _jacobian(lambda z: _reduced_rate(ac, x, tr.controls, z), z0, 1e-3 * np.maximum(1.0, np.abs(z0)))
    names = tuple(ac.controls)
    u0 = np.array([tr.controls[n] for n in names])

    def with_controls(u):
        return _reduced_rate(ac, x, dict(zip(names, u)), z0)

    # steps inside the control limits (a throttle trimmed near 0 or 1 is differenced there too:
    # the model is smooth through its limits, evaluate does not clip)
    B = _jacobian(with_controls, u0, np.full(len(u0), 1e-3))
    for M, ref, what in ((ss.A, A, "A"), (ss.B, B, "B")):
        # each row to its own scale (m/s^2 and rad/s^2 rows differ by orders of magnitude)
        scale = np.maximum(np.abs(ref).max(axis=1, keepdims=True), 1e-300)
        err = np.abs(M - ref) / scale
        assert err.max() < 1e-9, (
            f"{what}: worst relative difference {err.max():.2e} at {np.unravel_index(err.argmax(), err.shape)}"
        )


@SETTINGS
@given(data=st.data())
def test_state_choices_have_the_same_eigenvalues(data):
    ac = data.draw(fst.aircraft(propulsion=data.draw(st.sampled_from(POWERED))))
    tr = _trimmed(data, ac)
    ref = np.linalg.eigvals(linearize(ac, tr).A)
    scale = np.abs(ref).max()
    for vel in ("angles", "wind"):
        lam = np.linalg.eigvals(linearize(ac, tr, velocity=vel).A)
        _assert_same_spectrum(lam, ref, 1e-9 * scale)


def _assert_same_spectrum(lam, ref, tol):
    """Two multisets of eigenvalues equal: each of ``lam`` matched to its own nearest of ``ref``."""
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(lam[:, None] - ref[None, :])
    i, j = linear_sum_assignment(cost)
    assert cost[i, j].max() < tol, (np.sort_complex(lam), np.sort_complex(ref))


@SETTINGS
@given(data=st.data())
def test_eigenvalues_do_not_depend_on_heading_or_position(data):
    ac = data.draw(fst.aircraft(propulsion=data.draw(st.sampled_from(POWERED))))
    tr = _trimmed(data, ac)
    dpsi = data.draw(st.floats(-np.pi, np.pi))
    x1 = tr.state.copy()
    x1[0:2] += [data.draw(st.floats(-1e5, 1e5)), data.draw(st.floats(-1e5, 1e5))]
    x1[9:13] = _quat_mul(np.array([np.cos(dpsi / 2), 0.0, 0.0, np.sin(dpsi / 2)]), tr.state[9:13])
    ref = np.linalg.eigvals(linearize(ac, tr).A)
    turned = linearize(ac, {"state": x1, "controls": tr.controls})
    _assert_same_spectrum(np.linalg.eigvals(turned.A), ref, 1e-10 * np.abs(ref).max())
    # the matrices themselves: psi appears in no equation
    np.testing.assert_allclose(turned.A, linearize(ac, tr).A, rtol=0, atol=1e-9 * np.abs(ref).max())


@SETTINGS
@given(data=st.data())
def test_symmetric_airplane_in_wings_level_flight_is_decoupled(data):
    ac = data.draw(fst.aircraft(symmetric=True, propulsion=data.draw(st.sampled_from(POWERED))))
    tr = _trimmed(data, ac, kinds=("level", "climb"))
    ss = linearize(ac, tr)
    lon = [ss.states.index(s) for s in LON]
    lat = [ss.states.index(s) for s in LAT]
    ulon = [ss.inputs.index(c) for c in ("elevator", "throttle")]
    ulat = [ss.inputs.index(c) for c in ("aileron", "rudder")]
    nA, nB = np.abs(ss.A).max(), np.abs(ss.B).max()
    for rows, cols, M, n, what in (
        (lon, lat, ss.A, nA, "A lon<-lat"),
        (lat, lon, ss.A, nA, "A lat<-lon"),
        (lon, ulat, ss.B, nB, "B lon<-lat"),
        (lat, ulon, ss.B, nB, "B lat<-lon"),
    ):
        blk = np.abs(M[np.ix_(rows, cols)]).max()
        assert blk <= 1e-12 * n, f"{what}: {blk:.2e} of {n:.2e}"
    # the planes are real: each has its own dynamics
    assert np.abs(ss.A[np.ix_(lon, lon)]).max() > 1e-3 * nA and np.abs(ss.A[np.ix_(lat, lat)]).max() > 1e-3 * nA
    # the full spectrum is the union of the two planes', every mode in one plane
    ma = modes(ss)
    lam_planes = np.concatenate([np.linalg.eigvals(ss.A[np.ix_(lon, lon)]), np.linalg.eigvals(ss.A[np.ix_(lat, lat)])])
    _assert_same_spectrum(np.linalg.eigvals(ss.A), lam_planes, 1e-10 * np.abs(lam_planes).max())
    for m in ma.modes:
        assert min(m.longitudinal_fraction, 1.0 - m.longitudinal_fraction) < 1e-12, (m.name, m.longitudinal_fraction)
        assert not m.coupled


@SETTINGS
@given(data=st.data())
def test_modes_are_eigenpairs_with_their_textbook_parameters(data):
    ac = data.draw(fst.aircraft(propulsion=data.draw(st.sampled_from(POWERED))))
    tr = _trimmed(data, ac)
    ss = linearize(ac, tr)
    ma = modes(ss)
    lam = np.linalg.eigvals(ss.A)
    scale = np.abs(lam).max()
    # the modes (one per conjugate pair) give back the whole spectrum
    listed = np.concatenate(
        [[m.eigenvalue, np.conj(m.eigenvalue)] if m.oscillatory else [m.eigenvalue] for m in ma.modes]
    )
    _assert_same_spectrum(listed, lam, 1e-11 * scale)
    assert ma.unstable_poles == int(np.sum(lam.real > 1e-7 * max(1.0, scale)))
    assert "heading" in [m.name for m in ma.modes]  # psi appears in no equation: a zero root
    for m in ma.modes:
        v = m.vector
        assert np.linalg.norm(v) == pytest.approx(1.0, rel=1e-12)
        assert np.linalg.norm(ss.A @ v - m.eigenvalue * v) < 1e-11 * scale
        if m.wn == 0.0:
            continue
        lam_m = m.eigenvalue
        assert m.wn == pytest.approx(abs(lam_m), rel=1e-12)
        assert m.zeta == pytest.approx(-lam_m.real / abs(lam_m), rel=1e-12, abs=1e-15)
        assert m.stable == (lam_m.real < 1e-7 * max(1.0, scale))
        if m.oscillatory:
            assert m.period == pytest.approx(2 * np.pi / lam_m.imag, rel=1e-12)


def _check_lqr(d):
    A, B, Q, R, P, K = d.A, d.B, d.Q, d.R, d.P, d.K
    scale = max(np.abs(Q).max(), np.abs(P @ A).max(), 1e-300)
    ric = A.T @ P + P @ A - P @ B @ np.linalg.solve(R, B.T @ P) + Q
    assert np.abs(ric).max() < 1e-10 * scale, f"Riccati residual {np.abs(ric).max():.2e} of {scale:.2e}"
    np.testing.assert_allclose(P, P.T, rtol=0, atol=1e-10 * np.abs(P).max())
    assert np.linalg.eigvalsh(0.5 * (P + P.T)).min() > 0  # positive definite (Q > 0 here)
    np.testing.assert_allclose(K, np.linalg.solve(R, B.T @ P), rtol=0, atol=1e-12 * np.abs(K).max())
    lam = np.linalg.eigvals(A - B @ K)
    assert lam.real.max() < 0
    _assert_same_spectrum(d.closed_loop_eigenvalues, lam, 1e-9 * np.abs(lam).max())


@SETTINGS
@given(data=st.data())
def test_lqr_solves_the_riccati_equation_and_stabilises(data):
    """Longitudinal (elevator, throttle, with an integrator on the speed) and lateral
    (aileron, rudder) designs with Bryson's default weights about wings-level trims."""
    ac = data.draw(fst.aircraft(symmetric=True, propulsion=data.draw(st.sampled_from(POWERED))))
    tr = _trimmed(data, ac, kinds=("level", "climb"))
    ss = linearize(ac, tr)
    lon = lqr(ss, states=LON, inputs=("elevator", "throttle"), integrators=["u"])
    assert lon.K.shape == (2, 5) and lon.augmented_states[-1] == "integral_u"
    _check_lqr(lon)
    _check_lqr(lqr(ss, states=("v", "p", "r", "phi"), inputs=("aileron", "rudder")))
    # heading: a pure integrator (a zero root) the rudder and aileron move
    _check_lqr(lqr(ss, states=LAT, inputs=("aileron", "rudder")))
