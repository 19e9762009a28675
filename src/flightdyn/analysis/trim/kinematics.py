"""The state vector of a steady flight condition.

The pitch angle from the flight-path constraint (Stevens, Lewis & Johnson, *Aircraft
Control and Simulation*, 3rd ed., eq. 3.6-3) and the body rates of a steady turn (ibid.
eq. 3.6-1), assembled into 13-state vectors, batched over a leading axis: the arrays'
side of the engine's kernels :func:`flightdyn.engine.core.steady_states` and
:func:`~flightdyn.engine.core.pitch_batch`, where the equations are.
"""

from __future__ import annotations

import numpy as np

from ...engine.core import pitch_batch, steady_states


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
    shape, flats = _flat(alpha, beta, phi, gamma)
    theta = np.empty(shape)
    pitch_batch(*flats, theta.reshape(-1))
    return theta


def _flat(*args):
    """The shape of the arguments broadcast together, and each as a flat contiguous float array."""
    arrays = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in args))
    return arrays[0].shape, [np.ascontiguousarray(x).ravel() for x in arrays]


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
    shape, flats = _flat(V, h, alpha, beta, phi, gamma, psi_dot, psi)
    wn = np.zeros(3) if wind_ned is None else np.ascontiguousarray(np.broadcast_to(np.asarray(wind_ned, float), (3,)))
    X = np.empty(shape + (13,))
    theta = np.empty(shape)
    steady_states(*flats, wn, X.reshape(-1, 13), theta.reshape(-1))
    return X, theta
