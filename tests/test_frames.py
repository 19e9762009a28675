"""Rotations: round trips, known rotations, wind angles (conventions of docs/conventions.md)."""

import numpy as np
import pytest

from flightdyn import frames

rng = np.random.default_rng(42)
N = 500
PHI = rng.uniform(-np.pi, np.pi, N)
THETA = rng.uniform(-np.pi / 2 + 1e-3, np.pi / 2 - 1e-3, N)
PSI = rng.uniform(-np.pi, np.pi, N)


def test_euler_dcm_round_trip():
    C = frames.euler_to_dcm(PHI, THETA, PSI)
    phi, theta, psi = frames.dcm_to_euler(C)
    np.testing.assert_allclose(np.c_[phi, theta, psi], np.c_[PHI, THETA, PSI], atol=1e-9)


def test_dcm_is_orthonormal_with_unit_determinant():
    C = frames.euler_to_dcm(PHI, THETA, PSI)
    np.testing.assert_allclose(C @ np.swapaxes(C, -1, -2), np.broadcast_to(np.eye(3), C.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(C), 1.0, atol=1e-12)


def test_quaternion_and_euler_give_the_same_dcm():
    q = frames.euler_to_quat(PHI, THETA, PSI)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-12)
    np.testing.assert_allclose(frames.quat_to_dcm(q), frames.euler_to_dcm(PHI, THETA, PSI), atol=1e-12)


def test_dcm_quaternion_round_trip_including_near_180_deg():
    C = frames.euler_to_dcm(np.r_[PHI, np.pi - 1e-9, 0.0], np.r_[THETA, 0.0, 0.0], np.r_[PSI, 0.0, np.pi])
    q = frames.dcm_to_quat(C)
    np.testing.assert_allclose(frames.quat_to_dcm(q), C, atol=1e-9)


def test_known_rotations():
    # heading east (psi = 90 deg): the NED east axis is the body x axis
    C = frames.euler_to_dcm(0.0, 0.0, np.pi / 2)
    np.testing.assert_allclose(C @ [0, 1, 0], [1, 0, 0], atol=1e-15)
    # nose up 90 deg: "up" (-down) is body x
    C = frames.euler_to_dcm(0.0, np.pi / 2, 0.0)
    np.testing.assert_allclose(C @ [0, 0, -1], [1, 0, 0], atol=1e-15)
    # right wing down 90 deg (phi = +90): gravity (down) points along body +y (right wing)
    C = frames.euler_to_dcm(np.pi / 2, 0.0, 0.0)
    np.testing.assert_allclose(C @ [0, 0, 1], [0, 1, 0], atol=1e-15)


def test_quaternion_rate_matches_finite_rotation():
    q = frames.euler_to_quat(0.3, -0.2, 1.0)
    w = np.array([0.4, -0.7, 0.2])
    dt = 1e-6
    # exact small rotation about body axis w: q(t+dt) = q * dq(w dt)
    ang = np.linalg.norm(w) * dt
    ax = w / np.linalg.norm(w)
    dq = np.r_[np.cos(ang / 2), np.sin(ang / 2) * ax]
    q0, q1, q2, q3 = q
    a0, a1, a2, a3 = dq
    q_next = np.array(
        [
            q0 * a0 - q1 * a1 - q2 * a2 - q3 * a3,
            q0 * a1 + q1 * a0 + q2 * a3 - q3 * a2,
            q0 * a2 - q1 * a3 + q2 * a0 + q3 * a1,
            q0 * a3 + q1 * a2 - q2 * a1 + q3 * a0,
        ]
    )
    np.testing.assert_allclose(frames.quat_rate(q, *w), (q_next - q) / dt, atol=1e-6)


@pytest.mark.parametrize("alpha,beta", [(0.1, 0.05), (-0.3, 0.2), (1.2, -0.4), (2.5, 0.1)])
def test_wind_angles_round_trip(alpha, beta):
    u, v, w = frames.wind_to_body_velocity(50.0, alpha, beta)
    V, a, b = frames.wind_angles(u, v, w)
    assert V == pytest.approx(50.0)
    assert a == pytest.approx(alpha) and b == pytest.approx(beta)


def test_body_to_wind_puts_velocity_on_x_wind():
    alpha, beta = 0.2, -0.1
    vb = np.array(frames.wind_to_body_velocity(1.0, alpha, beta))
    np.testing.assert_allclose(frames.body_to_wind(alpha, beta) @ vb, [1, 0, 0], atol=1e-15)
    vs = frames.body_to_stability(alpha) @ vb
    assert vs[2] == pytest.approx(0.0, abs=1e-15)  # stability x lies in the plane of V and body x


@pytest.mark.parametrize("theta", [np.pi / 2, -np.pi / 2, np.pi / 2 - 1e-9, -np.pi / 2 + 1e-12])
def test_euler_extraction_at_gimbal_lock_rebuilds_the_same_attitude(theta):
    """At theta = +/-90 deg only phi -/+ psi is defined; the angles returned must rebuild the
    same DCM (psi is reported as 0 exactly at the lock)."""
    for phi, psi in ((0.3, 0.5), (1.0, -0.4), (-2.0, 2.5)):
        q = frames.euler_to_quat(phi, theta, psi)
        e = frames.quat_to_euler(q)
        np.testing.assert_allclose(frames.euler_to_dcm(*e), frames.quat_to_dcm(q), atol=1e-8)
        assert float(e[1]) == pytest.approx(theta, abs=1e-8)
