"""Steady spins with sideslip: roll, pitch and yaw balanced together (spin axis along the descent).

The wings-level equilibria (:mod:`~flightdyn.analysis.spin.equilibrium`) leave the rolling
moment out; here the sideslip is the third unknown that balances it, at zero spin radius
(docs/spin.md, "Equilibrium spin modes").
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.optimize import root

from ...atmosphere import G0
from .equilibrium import SpinEquilibrium
from .mass import MassData


def sideslip_residuals_grid(aero, md: MassData, alpha, omega, beta, controls=None, rho: float = 1.225, V: float = 30.0):
    """The three moment residuals of :func:`sideslip_residuals` on broadcast arrays.

    Parameters
    ----------
    aero : AeroModel
        E.g. ``aircraft.aero``.
    md : MassData
        Mass and inertias.
    alpha, omega, beta : array_like
        Angle of attack [rad], reduced spin rate, sideslip [rad] (broadcast together).
    controls : dict, optional
        Fixed control deflections [rad].
    rho : float, optional
        Air density [kg/m^3].
    V : float, optional
        Airspeed the coefficients are taken at [m/s].

    Returns
    -------
    R_l, R_m, R_n : ndarray
        Aerodynamic minus inertial moment, as coefficients.
    """
    from ...aero.base import FlowState

    ref = aero.reference
    a, w, bt = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(omega, float), np.asarray(beta, float))
    Om = 2 * w * V / ref.span
    p, q, r = Om * np.cos(a) * np.cos(bt), Om * np.sin(bt), Om * np.sin(a) * np.cos(bt)
    Ix, Iy, Iz, Ixz = md.Ixx, md.Iyy, md.Izz, md.Ixz
    hx, hy, hz = Ix * p - Ixz * r, Iy * q, Iz * r - Ixz * p  # I omega
    Mx, My, Mz = q * hz - r * hy, r * hx - p * hz, p * hy - q * hx  # omega x (I omega)
    qS = 0.5 * rho * V * V * ref.area
    ctl = {k: np.full(a.shape, float(v)) for k, v in (controls or {}).items()}
    c = aero.coefficients(FlowState(V=np.full(a.shape, V), alpha=a, beta=bt, p=p, q=q, r=r, rho=rho), ctl)
    return (
        np.asarray(c.Cl) - Mx / (qS * ref.span),
        np.asarray(c.Cm) - My / (qS * ref.chord),
        np.asarray(c.Cn) - Mz / (qS * ref.span),
    )


def sideslip_residuals(aero, md: MassData, alpha, omega, beta, controls=None, rho: float = 1.225, V: float = 30.0):
    """All three moment residuals of a steady spin with sideslip (spin axis along the descent).

    The velocity and the angular velocity are both vertical, so the body rates are
    (p, q, r) = Omega (cos a cos b, sin b, sin a cos b) with Omega = 2 omega V/b, and a steady
    rotation needs M_aero = omega x (I omega) (Euler; I with I_xz).

    Parameters
    ----------
    aero : AeroModel
        E.g. ``aircraft.aero``.
    md : MassData
        Mass and inertias.
    alpha, omega, beta : float
        Angle of attack [rad], reduced spin rate, sideslip [rad].
    controls : dict, optional
        Fixed control deflections [rad].
    rho : float, optional
        Air density [kg/m^3].
    V : float, optional
        Airspeed the coefficients are taken at [m/s].

    Returns
    -------
    R_l, R_m, R_n : float
        Aerodynamic minus inertial moment, as coefficients.
    coefficients : AeroCoefficients
        The aerodynamic coefficients at the point.
    """
    from ...aero.base import FlowState

    ref = aero.reference
    a, w, bt = (float(alpha), float(omega), float(beta))
    Om = 2 * w * V / ref.span
    om = Om * np.array([np.cos(a) * np.cos(bt), np.sin(bt), np.sin(a) * np.cos(bt)])
    I = np.array([[md.Ixx, 0.0, -md.Ixz], [0.0, md.Iyy, 0.0], [-md.Ixz, 0.0, md.Izz]])
    Min = np.cross(om, I @ om)
    qS = 0.5 * rho * V * V * ref.area
    c = aero.coefficients(FlowState(V=V, alpha=a, beta=bt, p=om[0], q=om[1], r=om[2], rho=rho), dict(controls or {}))
    Rl = float(c.Cl) - Min[0] / (qS * ref.span)
    Rm = float(c.Cm) - Min[1] / (qS * ref.chord)
    Rn = float(c.Cn) - Min[2] / (qS * ref.span)
    return Rl, Rm, Rn, c


def refine_with_sideslip(
    aero, md: MassData, eq: SpinEquilibrium, controls=None, rho: float = 1.225, beta0: float = 0.0
):
    """A wings-level equilibrium with its rolling moment balanced by sideslip.

    Roll, pitch and yaw are solved together for (alpha, omega, beta), starting from ``eq``;
    the descent speed follows from the force along the (vertical) velocity.

    Parameters
    ----------
    aero : AeroModel
        E.g. ``aircraft.aero``.
    md : MassData
        Mass and inertias.
    eq : SpinEquilibrium
        The wings-level equilibrium to start from.
    controls : dict, optional
        Fixed control deflections [rad].
    rho : float, optional
        Air density [kg/m^3].
    beta0 : float, optional
        Starting sideslip [rad].

    Returns
    -------
    SpinEquilibrium or None
        ``eq`` with ``beta_deg`` and the balance at the new point, or None where the solver does
        not converge (or ends beyond 45 deg of sideslip or at a non-positive rate).
    """
    f = lambda x: np.array(sideslip_residuals(aero, md, x[0], x[1], x[2], controls, rho)[:3])
    r = root(f, np.array([np.radians(eq.alpha_deg), eq.omega, beta0]), method="hybr", options={"xtol": 1e-10})
    if not r.success or abs(r.x[2]) > np.radians(45) or r.x[1] <= 0:
        return None
    a, w, bt = r.x
    *_, c = sideslip_residuals(aero, md, a, w, bt, controls, rho)
    ref = aero.reference
    fv = -(float(c.CX) * np.cos(a) * np.cos(bt) + float(c.CY) * np.sin(bt) + float(c.CZ) * np.sin(a) * np.cos(bt))
    U = np.sqrt(2 * md.mass * G0 / (rho * ref.area * fv)) if fv > 0 else np.nan
    Om = 2 * w * U / ref.span
    F = np.array([float(c.CX), float(c.CY), float(c.CZ)])
    vhat = np.array([np.cos(a) * np.cos(bt), np.sin(bt), np.sin(a) * np.cos(bt)])
    Fh = np.linalg.norm(F - (F @ vhat) * vhat) * 0.5 * rho * U * U * ref.area
    return replace(
        eq,
        alpha_deg=float(np.degrees(a)),
        omega=float(w),
        beta_deg=float(np.degrees(bt)),
        descent_speed=float(U),
        spin_rate=float(Om),
        spin_rate_deg_s=float(np.degrees(Om)),
        turn_time_s=float(2 * np.pi / Om),
        spin_radius=float(Fh / (md.mass * Om**2)),
        Cl_residual=0.0,
        CN=-float(c.CZ),
        Cm=float(c.Cm),
        Cn=float(c.Cn),
    )
