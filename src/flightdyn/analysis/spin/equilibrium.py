"""Wings-level equilibrium spins: the rotary-balance condition of Bihrle & Barnhart (AIAA-80-1564).

Steady rotation about the vertical, no wing tilt, zero sideslip at the cg: the pitch and yaw
moments balance the inertia moments, the weight the vertical aerodynamic force.  Roots of the
two moment balances on an (alpha, omega) grid, refined; the derivation, the stability criteria
and the results for model A are in docs/spin.md ("Equilibrium spin modes").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import root

from ...atmosphere import G0
from ...results import jsonable
from .mass import MassData


@dataclass(frozen=True)
class SpinEquilibrium:
    """A wings-level steady spin (right spin; angles in degrees as named, SI otherwise).

    ``stable`` is the quasi-static slope criterion; the fields after ``beta_deg`` are the
    dynamic stability of the linearised 6-DOF model
    (:func:`~flightdyn.analysis.spin.stability.with_linear_stability`; None or empty until
    assessed).
    """

    alpha_deg: float
    omega: float  # Omega b / 2U (positive: right spin)
    descent_speed: float  # U [m/s]
    spin_rate: float  # Omega [rad/s]
    spin_rate_deg_s: float
    turn_time_s: float
    spin_radius: float  # R [m]
    stable: bool
    Cl_residual: float
    CN: float
    Cm: float
    Cn: float
    dF1_dalpha: float
    dCn_domega: float
    beta_deg: float = 0.0  # sideslip at the cg (0 unless refined with sideslip)
    # dynamic stability from the linearised 6-DOF model about the helical spin of this mode
    stable_linear: bool | None = None
    unstable_roots: int | None = None
    eigenvalues: tuple = ()  # ((re, im), ...) [1/s], largest real part first
    least_damped: dict | None = None  # the oscillatory mode of smallest damping ratio
    dominant: dict | None = None  # the root of largest real part (decay/divergence rate)
    linear_point: dict | None = None  # the helical spin linearised about, and its stationarity residual
    wings_level_residual: dict | None = None  # the same residual of this wings-level state
    linear: object = field(default=None, repr=False, compare=False)  # the LinearSpinStability

    def to_dict(self) -> dict:
        """JSON-ready; the spin rate as ``spin_rate_deg_s`` only (files and JSON write angular
        rates in deg/s, docs/conventions.md "Units"; the attribute ``spin_rate`` is rad/s)."""
        return {k: jsonable(v) for k, v in self.__dict__.items() if k not in ("linear", "spin_rate")}


@dataclass(frozen=True)
class SpinModes:
    """The equilibria of one tail and build-up, with the observed modes of that tail."""

    tail: int
    config: str
    rho: float
    equilibria: list[SpinEquilibrium] = field(default_factory=list)
    observed: list[dict] = field(default_factory=list)

    def to_dict(self) -> dict:
        """``{"tail", "config", "rho", "equilibria": [...], "observed": [...]}``, JSON-ready."""
        return {
            "tail": self.tail,
            "config": self.config,
            "rho": self.rho,
            "equilibria": [e.to_dict() for e in self.equilibria],
            "observed": self.observed,
        }


def _coeffs(ap, tail, config, alpha, omega, strips=None):
    from ...aero.spin.buildup import components, configuration

    return configuration(components(ap, tail, alpha, omega, strips=strips), config)


def residuals(ap, md: MassData, tail: int, alpha, omega, rho: float = 1.225, config: str = "BWHV"):
    """The pitch and yaw balances of the rotary-balance condition with the TM-4009 build-up.

    Parameters
    ----------
    ap : SpinAirplane
        The strip-theory airplane (:func:`flightdyn.aero.spin.load_spin_airplane`).
    md : MassData
        Mass and inertias.
    tail : int
        Tail arrangement.
    alpha, omega : array_like
        Angle of attack [rad] and reduced spin rate Omega b/2U (broadcast together).
    rho : float, optional
        Air density [kg/m^3].
    config : str, optional
        Build-up (default 'BWHV').

    Returns
    -------
    F1, F2 : ndarray
        F1 = C_m - 8 omega^2 [(I_x - I_z) sin a cos a + I_xz cos 2a] / (rho S c b^2) and
        F2 = C_n (both zero at an equilibrium; docs/spin.md).
    coefficients : dict
        The build-up's coefficients (CA, CY, CN, Cl, Cm, Cn).
    """
    co = _coeffs(ap, tail, config, alpha, omega)
    k = 8.0 * np.asarray(omega) ** 2 / (rho * ap.S * ap.c * ap.b**2)
    a = np.asarray(alpha)
    inertia = k * ((md.Ixx - md.Izz) * np.sin(a) * np.cos(a) + md.Ixz * np.cos(2 * a))
    return co["Cm"] - inertia, co["Cn"], co


def _equilibrium(res, md, S, b, a, w, rho) -> SpinEquilibrium:
    F1, F2, co = res(a, w)
    h_a, h_w = np.radians(0.5), 0.005
    F1a = (res(a + h_a, w)[0] - res(a - h_a, w)[0]) / (2 * h_a)
    F1w = (res(a, w + h_w)[0] - res(a, w - h_w)[0]) / (2 * h_w)
    F2a = (res(a + h_a, w)[1] - res(a - h_a, w)[1]) / (2 * h_a)
    F2w = (res(a, w + h_w)[1] - res(a, w - h_w)[1]) / (2 * h_w)
    dCn_dw_total = F2w - F2a * F1w / F1a if F1a != 0 else np.nan
    CN, CA = float(np.asarray(co["CN"])), float(np.asarray(co["CA"]))
    fz = CN * np.sin(a) + CA * np.cos(a)
    U = np.sqrt(2 * md.mass * G0 / (rho * S * fz)) if fz > 0 else np.nan
    Om = 2 * w * U / b
    q = 0.5 * rho * U**2
    R = q * S * (CN * np.cos(a) - CA * np.sin(a)) / (md.mass * Om**2) if Om > 0 else np.nan
    stable = bool(F1a < 0 and dCn_dw_total < 0)
    return SpinEquilibrium(
        alpha_deg=float(np.degrees(a)),
        omega=float(w),
        descent_speed=float(U),
        spin_rate=float(Om),
        spin_rate_deg_s=float(np.degrees(Om)),
        turn_time_s=float(2 * np.pi / Om) if Om > 0 else np.nan,
        spin_radius=float(R),
        stable=stable,
        Cl_residual=float(np.asarray(co["Cl"])),
        CN=CN,
        Cm=float(np.asarray(co["Cm"])),
        Cn=float(np.asarray(co["Cn"])),
        dF1_dalpha=float(F1a),
        dCn_domega=float(dCn_dw_total),
    )


def find_spin_modes(
    ap,
    md: MassData,
    tail: int,
    rho: float = 1.225,
    config: str = "BWHV",
    alpha_deg=(15.0, 90.0),
    omega_max: float = 1.2,
    d_alpha: float = 1.0,
    d_omega: float = 0.01,
) -> SpinModes:
    """All right-spin equilibria of a TM-4009 build-up (left spins mirror them).

    Parameters
    ----------
    ap : SpinAirplane
        The strip-theory airplane (:func:`flightdyn.aero.spin.load_spin_airplane`).
    md : MassData
        Mass and inertias (:func:`~flightdyn.analysis.spin.mass.mass_data`).
    tail : int
        Tail arrangement.
    rho : float, optional
        Air density [kg/m^3] (default sea level).
    config : str, optional
        Build-up whose coefficients balance the inertia (default 'BWHV').
    alpha_deg : (float, float), optional
        Range of the angle of attack searched [deg].
    omega_max : float, optional
        Largest reduced spin rate searched.
    d_alpha, d_omega : float, optional
        Grid steps of the search [deg], [-].

    Returns
    -------
    SpinModes
        The equilibria by angle of attack, and the observed modes of the tail.

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.aero.spin import load_spin_airplane
    >>> from flightdyn.analysis.spin.mass import mass_data
    >>> modes = find_spin_modes(load_spin_airplane("model-a"), mass_data(fd.load_aircraft("model-a")), tail=3)
    >>> [(round(e.alpha_deg, 1), round(e.omega, 3), e.stable) for e in modes.equilibria]
    [(26.7, 0.451, False), (40.3, 0.46, True), (70.9, 0.872, True)]
    """
    from ...errors import InputError

    if not (rho > 0 and np.isfinite(rho)):
        raise InputError(file="argument", field="rho", value=rho, expected="a positive density [kg/m^3]")
    res = lambda a, w: residuals(ap, md, tail, a, w, rho, config)
    sols = _search(res, md, ap.S, ap.b, rho, alpha_deg, omega_max, d_alpha, d_omega)
    return SpinModes(tail=tail, config=config, rho=rho, equilibria=sols, observed=observed_modes(tail))


def model_residuals(aero, md: MassData, alpha, omega, controls=None, rho: float = 1.225, V: float = 30.0):
    """The pitch and yaw balances of the rotary-balance condition with any aero model.

    Beta = 0, p = Omega cos a, q = 0, r = Omega sin a, Omega = 2 omega V/b.

    Parameters
    ----------
    aero : AeroModel
        E.g. the rotary model of a loaded aircraft (``aircraft.aero``).
    md : MassData
        Mass and inertias.
    alpha, omega : array_like
        Angle of attack [rad] and reduced spin rate (broadcast together).
    controls : dict, optional
        Fixed control deflections [rad].
    rho : float, optional
        Air density [kg/m^3].
    V : float, optional
        Airspeed the coefficients are taken at [m/s] (they do not depend on it at fixed omega).

    Returns
    -------
    F1, F2 : ndarray
        As :func:`residuals`.
    coefficients : dict
        CA = -CX, CY, CN = -CZ, Cl, Cm, Cn.
    """
    from ...aero.base import FlowState

    ref = aero.reference
    a, w = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(omega, float))
    Om = 2 * w * V / ref.span
    ctl = {k: np.full(a.shape, float(v)) for k, v in (controls or {}).items()}
    c = aero.coefficients(
        FlowState(
            V=np.full(a.shape, V),
            alpha=a,
            beta=np.zeros(a.shape),
            p=Om * np.cos(a),
            q=np.zeros(a.shape),
            r=Om * np.sin(a),
            rho=rho,
        ),
        ctl,
    )
    co = {
        "CA": -np.asarray(c.CX),
        "CY": np.asarray(c.CY),
        "CN": -np.asarray(c.CZ),
        "Cl": np.asarray(c.Cl),
        "Cm": np.asarray(c.Cm),
        "Cn": np.asarray(c.Cn),
    }
    k = 8.0 * w**2 / (rho * ref.area * ref.chord * ref.span**2)
    inertia = k * ((md.Ixx - md.Izz) * np.sin(a) * np.cos(a) + md.Ixz * np.cos(2 * a))
    return co["Cm"] - inertia, co["Cn"], co


def find_spin_modes_model(
    aero,
    md: MassData,
    controls=None,
    rho: float = 1.225,
    alpha_deg=(15.0, 90.0),
    omega_max: float = 1.2,
    d_alpha: float = 1.0,
    d_omega: float = 0.01,
) -> list:
    """Right-spin equilibria of any aero model with fixed controls (e.g. pro-spin).

    Parameters
    ----------
    aero : AeroModel
        E.g. the rotary model of a loaded aircraft (``aircraft.aero``).
    md : MassData
        Mass and inertias.
    controls : dict, optional
        Fixed control deflections [rad] (:func:`~flightdyn.analysis.spin.controls.spin_controls`).
    rho, alpha_deg, omega_max, d_alpha, d_omega
        As :func:`find_spin_modes`.

    Returns
    -------
    list of SpinEquilibrium
        By angle of attack.
    """
    ref = aero.reference
    res = lambda a, w: model_residuals(aero, md, a, w, controls, rho)
    return _search(res, md, ref.area, ref.span, rho, alpha_deg, omega_max, d_alpha, d_omega)


def _search(res, md, S, b, rho, alpha_deg, omega_max, d_alpha, d_omega) -> list:
    A = np.radians(np.arange(alpha_deg[0], alpha_deg[1] + 1e-9, d_alpha))
    W = np.arange(d_omega, omega_max + 1e-9, d_omega)
    F1, F2, _ = res(A[:, None], W[None, :])
    s1, s2 = np.sign(F1), np.sign(F2)

    def changes(s):
        c = np.stack([s[:-1, :-1], s[1:, :-1], s[:-1, 1:], s[1:, 1:]])
        return (c.max(0) > 0) & (c.min(0) < 0)

    cand = np.argwhere(changes(s1) & changes(s2))
    sols: list[SpinEquilibrium] = []
    for i, j in cand:
        x0 = np.array([0.5 * (A[i] + A[i + 1]), 0.5 * (W[j] + W[j + 1])])
        f = lambda x: np.array([float(v) for v in res(x[0], x[1])[:2]])
        r = root(f, x0, method="hybr", options={"xtol": 1e-10})
        if not r.success:
            continue
        a, w = r.x
        if not (A[0] - 1e-6 <= a <= A[-1] + 1e-6 and 0 < w <= omega_max + 1e-9):
            continue
        if np.abs(r.x - x0).max() > 3 * max(np.radians(d_alpha), d_omega):
            continue
        if any(abs(np.radians(e.alpha_deg) - a) < np.radians(1.5) and abs(e.omega - w) < 0.015 for e in sols):
            continue
        sols.append(_equilibrium(res, md, S, b, a, w, rho))
    sols.sort(key=lambda e: e.alpha_deg)
    return sols


def observed_modes(tail: int) -> list[dict]:
    """The spins of the free-spinning model tests (NASA TP-1009, reported in NASA TM-4009).

    Parameters
    ----------
    tail : int
        Tail arrangement of model A.

    Returns
    -------
    list of dict
        ``{"mode", "alpha_deg", "omega"}`` per observed mode of that tail.

    Examples
    --------
    >>> [o["mode"] for o in observed_modes(3)]
    ['moderately steep', 'flat']
    """
    import csv
    from ...aero.spin.validation import REF_DIR

    out = []
    with (REF_DIR / "spin_modes_observed.csv").open() as fh:
        for r in csv.DictReader(fh):
            if int(r["tail"]) == tail:
                out.append({"mode": r["mode"], "alpha_deg": float(r["alpha_deg"]), "omega": float(r["omega"])})
    return out
