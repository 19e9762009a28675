"""The state vector of a steady flight condition.

The pitch angle from the flight-path constraint (Stevens, Lewis & Johnson, *Aircraft
Control and Simulation*, 3rd ed., eq. 3.6-3) and the body rates of a steady turn (ibid.
eq. 3.6-1), assembled into 13-state vectors, batched over a leading axis.
"""

from __future__ import annotations

import numpy as np

from ...frames import euler_to_quat


def theta_from_gamma(alpha, beta, phi, gamma):
    """Pitch angle that gives the flight-path angle ``gamma``.

    The solution of sin(gamma) = a sin(theta) - b cos(theta), a = cos(alpha) cos(beta),
    b = sin(phi) sin(beta) + cos(phi) sin(alpha) cos(beta) (Stevens & Lewis eq. 3.6-3),
    written as theta = atan2(b, a) + asin(sin(gamma) / sqrt(a^2 + b^2)): the upright branch,
    which stays in the right quadrant for steep climbs and dives (the textbook's arctan form
    picks the wrong one when alpha > 90 deg - |gamma|).

    Parameters
    ----------
    alpha, beta, phi, gamma : float or array_like
        Angle of attack, sideslip, bank and flight-path angle [rad] (broadcast together).

    Returns
    -------
    ndarray
        The pitch angle theta [rad].

    Examples
    --------
    >>> import numpy as np
    >>> round(float(np.degrees(theta_from_gamma(np.radians(4.0), 0.0, 0.0, np.radians(3.0)))), 9)
    7.0
    """
    a = np.cos(alpha) * np.cos(beta)
    b = np.sin(phi) * np.sin(beta) + np.cos(phi) * np.sin(alpha) * np.cos(beta)
    R = np.sqrt(a * a + b * b)
    return np.arctan2(b, a) + np.arcsin(np.clip(np.sin(gamma) / np.maximum(R, 1e-12), -1.0, 1.0))


def assemble_state(V, h, alpha, beta, phi, gamma, psi_dot, psi=0.0, wind_ned=None):
    """13-state vectors of a steady condition (batched).

    Parameters
    ----------
    V : float or array_like
        Airspeed [m/s].
    h : float
        Altitude [m].
    alpha, beta, phi : float or array_like
        Air-relative angle of attack and sideslip, and the bank [rad].
    gamma : float or array_like
        The air-path angle [rad].
    psi_dot : float or array_like
        Turn rate [rad/s]; the body rates are psi_dot (-sin th, sin ph cos th, cos ph cos th).
    psi : float
        Heading [rad].
    wind_ned : array_like, optional
        A steady wind (north, east, down) [m/s], added to the air velocity for the inertial
        one.

    Returns
    -------
    x : ndarray
        The states, shape ``(..., 13)``.
    theta : ndarray
        The pitch angle of each [rad].

    Examples
    --------
    >>> x, theta = assemble_state(50.0, 1000.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    >>> x[2:6].tolist(), x[9:].tolist()        # down, u, v, w; the quaternion
    ([-1000.0, 50.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    """
    alpha, beta, phi, psi_dot, V = np.broadcast_arrays(*(np.asarray(x, float) for x in (alpha, beta, phi, psi_dot, V)))
    theta = theta_from_gamma(alpha, beta, phi, gamma)
    cb = np.cos(beta)
    u, v, w = V * np.cos(alpha) * cb, V * np.sin(beta), V * np.sin(alpha) * cb
    st, ct, sp, cp = np.sin(theta), np.cos(theta), np.sin(phi), np.cos(phi)
    p, q, r = -psi_dot * st, psi_dot * sp * ct, psi_dot * cp * ct
    quat = euler_to_quat(phi, theta, np.broadcast_to(psi, phi.shape))
    if wind_ned is not None and np.any(np.asarray(wind_ned) != 0):
        from ...frames import quat_to_dcm

        wb = np.einsum("...ij,j->...i", quat_to_dcm(quat), np.asarray(wind_ned, float))
        u, v, w = u + wb[..., 0], v + wb[..., 1], w + wb[..., 2]
    zeros = np.zeros_like(alpha)
    x = np.stack([zeros, zeros, zeros - h, u, v, w, p, q, r], axis=-1)
    return np.concatenate([x, quat], axis=-1), theta
