"""Rotations between the earth (NED), body, stability and wind frames.

Conventions (docs/conventions.md): body x forward, y right, z down; earth frame NED;
Euler angles 3-2-1 (psi about z, then theta about y, then phi about x) taking NED into
body; quaternions scalar-first ``[q0, q1, q2, q3]`` (Hamilton), describing the same
rotation, so that ``quat_to_dcm(euler_to_quat(phi, theta, psi)) == euler_to_dcm(...)``.
A DCM here is always **earth -> body**: ``v_body = C @ v_ned``.
References: Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., 2016,
eqs. 1.3-20 (DCM from Euler angles) and 1.8-16/1.8-19 (quaternions).

Every function takes arrays with any leading batch shape.
"""

from __future__ import annotations

import numpy as np


def euler_to_dcm(phi, theta, psi) -> np.ndarray:
    """The earth (NED) -> body DCM of 3-2-1 Euler angles.

    Parameters
    ----------
    phi, theta, psi : array_like
        Bank, pitch and heading [rad], any shapes that broadcast together.

    Returns
    -------
    ndarray
        (..., 3, 3) C with ``v_body = C @ v_ned`` (Stevens, Lewis & Johnson, eq. 1.3-20).

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.frames import euler_to_dcm
    >>> C = euler_to_dcm(0.0, 0.0, np.pi / 2)         # heading east
    >>> np.round(C @ [0.0, 1.0, 0.0], 12)             # east is body x
    array([1., 0., 0.])
    """
    phi, theta, psi = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (phi, theta, psi)))
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    C = np.empty(phi.shape + (3, 3))
    C[..., 0, 0] = ct * cp
    C[..., 0, 1] = ct * sp
    C[..., 0, 2] = -st
    C[..., 1, 0] = sf * st * cp - cf * sp
    C[..., 1, 1] = sf * st * sp + cf * cp
    C[..., 1, 2] = sf * ct
    C[..., 2, 0] = cf * st * cp + sf * sp
    C[..., 2, 1] = cf * st * sp - sf * cp
    C[..., 2, 2] = cf * ct
    return C


def dcm_to_euler(C) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The 3-2-1 Euler angles of an earth -> body DCM.

    At theta = +/-90 deg only phi -/+ psi is defined: psi is reported as 0 and the whole
    angle put in phi.

    Parameters
    ----------
    C : array_like
        (..., 3, 3) earth -> body DCM.

    Returns
    -------
    phi, theta, psi : ndarray
        Bank, pitch and heading [rad]; psi in (-pi, pi].

    Examples
    --------
    >>> from flightdyn.frames import dcm_to_euler, euler_to_dcm
    >>> [round(float(a), 12) for a in dcm_to_euler(euler_to_dcm(0.1, 0.2, -3.0))]
    [0.1, 0.2, -3.0]
    """
    C = np.asarray(C, dtype=float)
    ct = np.hypot(C[..., 0, 0], C[..., 0, 1])  # |cos(theta)|, accurate near +/-90 deg
    theta = np.arctan2(-C[..., 0, 2], ct)
    lock = ct < 1e-8  # ~sqrt(eps): below it the locked form is the more accurate one
    # at theta = +/-90 deg only phi -/+ psi is defined: report psi = 0 and put it all in phi
    sin_t = np.sign(-C[..., 0, 2])
    # theta = +90: C10 = sin(phi - psi), C11 = cos(phi - psi); theta = -90: C10 = -sin(phi + psi)
    phi = np.where(lock, np.arctan2(sin_t * C[..., 1, 0], C[..., 1, 1]), np.arctan2(C[..., 1, 2], C[..., 2, 2]))
    psi = np.where(lock, 0.0, np.arctan2(C[..., 0, 1], C[..., 0, 0]))
    return phi, theta, psi


def euler_to_quat(phi, theta, psi) -> np.ndarray:
    """The unit quaternion of 3-2-1 Euler angles (the rotation NED -> body).

    Parameters
    ----------
    phi, theta, psi : array_like
        Bank, pitch and heading [rad].

    Returns
    -------
    ndarray
        (..., 4), scalar first ``[q0, q1, q2, q3]``.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.frames import euler_to_quat
    >>> np.round(euler_to_quat(0.0, 0.0, np.pi), 12)
    array([0., 0., 0., 1.])
    """
    phi, theta, psi = np.broadcast_arrays(*(np.asarray(x, dtype=float) / 2.0 for x in (phi, theta, psi)))
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    return np.stack(
        [
            cf * ct * cp + sf * st * sp,
            sf * ct * cp - cf * st * sp,
            cf * st * cp + sf * ct * sp,
            cf * ct * sp - sf * st * cp,
        ],
        axis=-1,
    )


def quat_to_dcm(q) -> np.ndarray:
    """The earth -> body DCM of a quaternion.

    Parameters
    ----------
    q : array_like
        (..., 4) quaternion, scalar first; normalised first.

    Returns
    -------
    ndarray
        (..., 3, 3) DCM, equal to :func:`euler_to_dcm` of the same rotation.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.frames import euler_to_dcm, euler_to_quat, quat_to_dcm
    >>> bool(np.allclose(quat_to_dcm(euler_to_quat(0.3, -0.2, 1.0)), euler_to_dcm(0.3, -0.2, 1.0)))
    True
    """
    q = quat_normalize(q)
    q0, q1, q2, q3 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    C = np.empty(q.shape[:-1] + (3, 3))
    C[..., 0, 0] = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3
    C[..., 0, 1] = 2.0 * (q1 * q2 + q0 * q3)
    C[..., 0, 2] = 2.0 * (q1 * q3 - q0 * q2)
    C[..., 1, 0] = 2.0 * (q1 * q2 - q0 * q3)
    C[..., 1, 1] = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3
    C[..., 1, 2] = 2.0 * (q2 * q3 + q0 * q1)
    C[..., 2, 0] = 2.0 * (q1 * q3 + q0 * q2)
    C[..., 2, 1] = 2.0 * (q2 * q3 - q0 * q1)
    C[..., 2, 2] = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    return C


def dcm_to_quat(C) -> np.ndarray:
    """The quaternion of an earth -> body DCM.

    Uses the branch with the largest pivot (Shepperd's method) so it stays accurate near
    180 deg rotations.

    Parameters
    ----------
    C : array_like
        (..., 3, 3) earth -> body DCM.

    Returns
    -------
    ndarray
        (..., 4) unit quaternion, scalar first, with q0 >= 0.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.frames import dcm_to_quat, euler_to_quat, euler_to_dcm
    >>> bool(np.allclose(dcm_to_quat(euler_to_dcm(0.3, -0.2, 1.0)), euler_to_quat(0.3, -0.2, 1.0)))
    True
    """
    C = np.asarray(C, dtype=float)
    tr = C[..., 0, 0] + C[..., 1, 1] + C[..., 2, 2]
    cands = np.stack([1 + tr, 1 + 2 * C[..., 0, 0] - tr, 1 + 2 * C[..., 1, 1] - tr, 1 + 2 * C[..., 2, 2] - tr], -1)
    k = np.argmax(cands, axis=-1)
    s = np.sqrt(np.maximum(np.take_along_axis(cands, k[..., None], -1)[..., 0], 1e-300)) * 2.0  # = 4 |q_k|
    q = np.empty(C.shape[:-2] + (4,))
    # the "dcm" here is earth->body, i.e. the transpose of the usual body->earth form
    a12, a21 = C[..., 0, 1], C[..., 1, 0]
    a13, a31 = C[..., 0, 2], C[..., 2, 0]
    a23, a32 = C[..., 1, 2], C[..., 2, 1]
    b0 = np.stack([s / 4, (a23 - a32) / s, (a31 - a13) / s, (a12 - a21) / s], -1)
    b1 = np.stack([(a23 - a32) / s, s / 4, (a12 + a21) / s, (a31 + a13) / s], -1)
    b2 = np.stack([(a31 - a13) / s, (a12 + a21) / s, s / 4, (a23 + a32) / s], -1)
    b3 = np.stack([(a12 - a21) / s, (a31 + a13) / s, (a23 + a32) / s, s / 4], -1)
    q = np.choose(k[..., None], [b0, b1, b2, b3])
    q = np.where(q[..., :1] < 0, -q, q)
    return quat_normalize(q)


def quat_to_euler(q):
    """The 3-2-1 Euler angles of a quaternion.

    Parameters
    ----------
    q : array_like
        (..., 4) quaternion, scalar first.

    Returns
    -------
    phi, theta, psi : ndarray
        Bank, pitch and heading [rad] (as :func:`dcm_to_euler`).
    """
    return dcm_to_euler(quat_to_dcm(q))


def quat_normalize(q) -> np.ndarray:
    """A quaternion scaled to unit length.

    Parameters
    ----------
    q : array_like
        (..., 4) quaternion.

    Returns
    -------
    ndarray
        (..., 4) ``q / |q|``.
    """
    q = np.asarray(q, dtype=float)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def quat_rate(q, p, r_q, r) -> np.ndarray:
    """The quaternion derivative of body rates, q_dot = 1/2 Omega(omega) q (Stevens & Lewis eq. 1.8-15).

    Parameters
    ----------
    q : array_like
        (..., 4) quaternion, scalar first.
    p, r_q, r : array_like
        Body roll, pitch and yaw rates [rad/s].

    Returns
    -------
    ndarray
        (..., 4) dq/dt [1/s].

    Examples
    --------
    >>> from flightdyn.frames import quat_rate
    >>> float(quat_rate([1.0, 0.0, 0.0, 0.0], 0.2, 0.0, 0.0)[1])     # rolling at 0.2 rad/s: q1' = p/2
    0.1
    """
    q = np.asarray(q, dtype=float)
    q0, q1, q2, q3 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return 0.5 * np.stack(
        [
            -p * q1 - r_q * q2 - r * q3,
            p * q0 + r * q2 - r_q * q3,
            r_q * q0 - r * q1 + p * q3,
            r * q0 + r_q * q1 - p * q2,
        ],
        axis=-1,
    )


def euler_rates(phi, theta, p, q, r):
    """The Euler-angle rates of body rates (singular at theta = +/-90 deg; for output only).

    Parameters
    ----------
    phi, theta : array_like
        Bank and pitch [rad].
    p, q, r : array_like
        Body rates [rad/s].

    Returns
    -------
    phi_dot, theta_dot, psi_dot : ndarray
        [rad/s].

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.frames import euler_rates
    >>> [round(float(x), 6) for x in euler_rates(np.radians(30.0), 0.0, 0.0, 0.05, 0.0866025)]
    [0.0, 0.0, 0.1]
    """
    sf, cf = np.sin(phi), np.cos(phi)
    tt, ct = np.tan(theta), np.cos(theta)
    phi_dot = p + (q * sf + r * cf) * tt
    theta_dot = q * cf - r * sf
    psi_dot = (q * sf + r * cf) / ct
    return phi_dot, theta_dot, psi_dot


def wind_angles(u, v, w):
    """The airspeed and the air-data angles of a body velocity.

    Parameters
    ----------
    u, v, w : array_like
        Air-relative body velocity [m/s].

    Returns
    -------
    V : ndarray
        Airspeed [m/s].
    alpha : ndarray
        Angle of attack atan2(w, u) [rad].
    beta : ndarray
        Sideslip asin(v / V) [rad] (zero at V = 0).

    Examples
    --------
    >>> from flightdyn.frames import wind_angles
    >>> [round(float(x), 6) for x in wind_angles(3.0, 0.0, 4.0)]
    [5.0, 0.927295, 0.0]
    """
    u, v, w = (np.asarray(x, dtype=float) for x in (u, v, w))
    V = np.sqrt(u * u + v * v + w * w)
    alpha = np.arctan2(w, u)
    beta = np.arcsin(np.clip(v / np.where(V > 0, V, 1.0), -1.0, 1.0))
    return V, alpha, beta


def wind_to_body_velocity(V, alpha, beta):
    """The body velocity of an airspeed and air-data angles (the inverse of :func:`wind_angles`).

    Parameters
    ----------
    V : array_like
        Airspeed [m/s].
    alpha, beta : array_like
        Angle of attack and sideslip [rad].

    Returns
    -------
    u, v, w : ndarray
        Air-relative body velocity [m/s].

    Examples
    --------
    >>> from flightdyn.frames import wind_to_body_velocity
    >>> [round(float(x), 5) for x in wind_to_body_velocity(5.0, 0.927295, 0.0)]
    [3.0, 0.0, 4.0]
    """
    cb = np.cos(beta)
    return V * np.cos(alpha) * cb, V * np.sin(beta), V * np.sin(alpha) * cb


def body_to_stability(alpha) -> np.ndarray:
    """The body -> stability-axes DCM (a rotation by alpha about body y).

    Parameters
    ----------
    alpha : array_like
        Angle of attack [rad].

    Returns
    -------
    ndarray
        (..., 3, 3) S with ``v_s = S @ v_b``.
    """
    a = np.asarray(alpha, dtype=float)
    ca, sa = np.cos(a), np.sin(a)
    S = np.zeros(a.shape + (3, 3))
    S[..., 0, 0], S[..., 0, 2] = ca, sa
    S[..., 1, 1] = 1.0
    S[..., 2, 0], S[..., 2, 2] = -sa, ca
    return S


def body_to_wind(alpha, beta) -> np.ndarray:
    """The body -> wind-axes DCM: stability axes rotated by beta about z_s (Stevens & Lewis eq. 2.3-2).

    Parameters
    ----------
    alpha, beta : array_like
        Angle of attack and sideslip [rad].

    Returns
    -------
    ndarray
        (..., 3, 3) W with ``v_w = W @ v_b``; x_w lies along the relative wind.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.frames import body_to_wind, wind_to_body_velocity
    >>> u, v, w = wind_to_body_velocity(50.0, 0.1, 0.05)
    >>> bool(np.allclose(body_to_wind(0.1, 0.05) @ [u, v, w], [50.0, 0.0, 0.0]))
    True
    """
    a, b = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(beta, float))
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    W = np.empty(a.shape + (3, 3))
    W[..., 0, 0], W[..., 0, 1], W[..., 0, 2] = ca * cb, sb, sa * cb
    W[..., 1, 0], W[..., 1, 1], W[..., 1, 2] = -ca * sb, cb, -sa * sb
    W[..., 2, 0], W[..., 2, 1], W[..., 2, 2] = -sa, 0.0, ca
    return W
