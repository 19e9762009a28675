"""The full steady spin on a helix about the vertical: attitude, sideslip, rate, speed and radius.

Bihrle & Barnhart's formulation (AIAA-80-1564): unknowns alpha, beta, pitch and bank attitude,
Omega and V; equations: the three moment balances M_aero = omega x (I omega) and the three
force balances with the centripetal acceleration.  With any aero model; the equations are
written out in docs/spin.md ("The steady helical spin").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import root

from ...atmosphere import G0
from ...results import jsonable
from .equilibrium import SpinEquilibrium
from .mass import MassData


@dataclass(frozen=True)
class HelicalSpin:
    """A steady spin on a helix about the vertical (angles in degrees as named, SI otherwise).

    The fields after ``residual`` are its dynamic stability
    (:func:`~flightdyn.analysis.spin.stability.helical_with_linear_stability`; None until
    assessed).
    """

    alpha_deg: float
    beta_deg: float
    theta_deg: float  # pitch attitude
    phi_deg: float  # bank attitude (wing tilt relative to the horizontal)
    omega: float  # Omega b / 2V (Omega about the vertical, V the airspeed)
    spin_rate_deg_s: float
    airspeed: float  # V [m/s]
    descent_speed: float  # vertical component of V [m/s]
    spin_radius: float  # R [m]
    helix_angle_deg: float  # angle of the velocity to the vertical
    residual: float  # max |equation residual| at the solution (coefficients / g)
    # dynamic stability (linear_spin_stability; None until assessed)
    stable_linear: bool | None = None
    unstable_roots: int | None = None
    eigenvalues: tuple = ()
    least_damped: dict | None = None
    dominant: dict | None = None
    linear_point: dict | None = None
    linear: object = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict:
        """JSON-ready (without the ``linear`` object)."""
        return {k: jsonable(v) for k, v in self.__dict__.items() if k != "linear"}


def helical_spin_equations(aero, md: MassData, x, controls=None, rho: float = 1.225):
    """Residuals of the steady helical spin at x = (alpha, beta, theta, phi, Omega, V).

    Body rates Omega d (d the downward vertical in body axes, (-sin th, sin ph cos th,
    cos ph cos th)); velocity V v_hat, v_hat = (cos a cos b, sin b, sin a cos b), at the helix
    angle gamma = acos(v_hat . d) to the vertical; radius R = V sin(gamma)/|Omega|.

    Parameters
    ----------
    aero : AeroModel
        E.g. ``aircraft.aero``.
    md : MassData
        Mass and inertias.
    x : array_like
        (alpha, beta, theta, phi [rad], Omega [rad/s], V [m/s]).
    controls : dict, optional
        Fixed control deflections [rad].
    rho : float, optional
        Air density [kg/m^3].

    Returns
    -------
    residuals : ndarray
        Six: M_aero - omega x (I omega) over q S (b, c, b), then
        (F_aero + m g d + m Omega^2 R e_out) / (m g), e_out the outward radial direction.
    geometry : tuple
        (d, v_hat, R, cos gamma).
    """
    from ...aero.base import FlowState

    a, b, th, ph, Om, V = x
    ref = aero.reference
    d = np.array([-np.sin(th), np.sin(ph) * np.cos(th), np.cos(ph) * np.cos(th)])
    v = np.array([np.cos(a) * np.cos(b), np.sin(b), np.sin(a) * np.cos(b)])
    w = Om * d
    c = aero.coefficients(FlowState(V=V, alpha=a, beta=b, p=w[0], q=w[1], r=w[2], rho=rho), dict(controls or {}))
    qS = 0.5 * rho * V * V * ref.area
    I = np.array([[md.Ixx, 0.0, -md.Ixz], [0.0, md.Iyy, 0.0], [-md.Ixz, 0.0, md.Izz]])
    Min = np.cross(w, I @ w)
    Rm = np.array(
        [
            float(c.Cl) - Min[0] / (qS * ref.span),
            float(c.Cm) - Min[1] / (qS * ref.chord),
            float(c.Cn) - Min[2] / (qS * ref.span),
        ]
    )
    cg = float(np.clip(v @ d, -1.0, 1.0))
    hor = v - cg * d
    sg = np.linalg.norm(hor)
    t = (
        hor / sg
        if sg > 1e-9
        else np.cross(d, [0.0, 1.0, 0.0]) / max(np.linalg.norm(np.cross(d, [0.0, 1.0, 0.0])), 1e-9)
    )
    e_out = np.cross(t, d) * np.sign(Om)
    R = V * sg / max(abs(Om), 1e-9)
    F = qS * np.array([float(c.CX), float(c.CY), float(c.CZ)])
    W = md.mass * G0
    Rf = (F + W * d + md.mass * Om**2 * R * e_out) / W
    return np.concatenate([Rm, Rf]), (d, v, R, cg)


def solve_helical_spin(aero, md: MassData, start: SpinEquilibrium, controls=None, rho: float = 1.225):
    """The helical spin nearest a wings-level, zero-radius equilibrium.

    Parameters
    ----------
    aero : AeroModel
        E.g. ``aircraft.aero``.
    md : MassData
        Mass and inertias.
    start : SpinEquilibrium
        The equilibrium (or a seed with ``alpha_deg``, ``omega``, ``descent_speed``) to start from.
    controls : dict, optional
        Fixed control deflections [rad].
    rho : float, optional
        Air density [kg/m^3].

    Returns
    -------
    HelicalSpin or None
        None where the solver does not converge to 1e-6 (or ends at a non-positive speed or
        beyond 45 deg of sideslip).
    """
    a0 = np.radians(start.alpha_deg)
    V0 = start.descent_speed if np.isfinite(start.descent_speed) else 40.0
    x0 = np.array([a0, 0.0, a0 - np.pi / 2, 0.0, 2 * start.omega * V0 / aero.reference.span, V0])
    f = lambda x: helical_spin_equations(aero, md, x, controls, rho)[0]
    r = root(f, x0, method="hybr", options={"xtol": 1e-11})
    if not r.success:
        r = root(f, x0, method="lm", options={"xtol": 1e-11})
    res = float(np.abs(f(r.x)).max())
    if res > 1e-6 or r.x[5] <= 0 or abs(r.x[1]) > np.radians(45):
        return None
    a, b, th, ph, Om, V = r.x
    _, (d, v, R, cg) = helical_spin_equations(aero, md, r.x, controls, rho)
    return HelicalSpin(
        alpha_deg=float(np.degrees(a)),
        beta_deg=float(np.degrees(b)),
        theta_deg=float(np.degrees(th)),
        phi_deg=float(np.degrees(ph)),
        omega=float(Om * aero.reference.span / (2 * V)),
        spin_rate_deg_s=float(np.degrees(Om)),
        airspeed=float(V),
        descent_speed=float(V * cg),
        spin_radius=float(R),
        helix_angle_deg=float(np.degrees(np.arccos(cg))),
        residual=res,
    )


def find_helical_spins(
    aero,
    md: MassData,
    controls=None,
    rho: float = 1.225,
    alpha_seeds_deg=tuple(range(20, 90, 5)),
    omega_seeds=(0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0),
) -> list:
    """Steady helical spins found from a grid of seeds (alpha, omega); duplicates merged.

    Stability is not assessed here: pass each through
    :func:`~flightdyn.analysis.spin.stability.helical_with_linear_stability`.

    Parameters
    ----------
    aero : AeroModel
        E.g. ``aircraft.aero``.
    md : MassData
        Mass and inertias.
    controls : dict, optional
        Fixed control deflections [rad].
    rho : float, optional
        Air density [kg/m^3].
    alpha_seeds_deg, omega_seeds : sequence of float, optional
        The seeds [deg], [-].

    Returns
    -------
    list of HelicalSpin
        By angle of attack.
    """
    out: list[HelicalSpin] = []
    for a in alpha_seeds_deg:
        for w in omega_seeds:
            seed = SpinEquilibrium(
                float(a),
                float(w),
                40.0 * np.sqrt(1.225 / rho) * (1.0 if a < 60 else 0.6),
                0,
                0,
                0,
                0,
                False,
                0,
                0,
                0,
                0,
                0,
                0,
            )
            h = solve_helical_spin(aero, md, seed, controls, rho)
            if h is None or h.omega <= 0.02 or not 0 < h.alpha_deg < 90:
                continue
            if any(abs(x.alpha_deg - h.alpha_deg) < 0.5 and abs(x.omega - h.omega) < 0.005 for x in out):
                continue
            out.append(h)
    out.sort(key=lambda h: h.alpha_deg)
    return out
