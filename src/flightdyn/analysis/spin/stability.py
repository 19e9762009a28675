"""Dynamic stability of a steady spin: the 6-DOF model linearised about it, and its eigenvalues.

In a steady helical spin the reduced body-axis state (u, v, w, p, q, r, phi, theta) is an
equilibrium of an autonomous system (heading and position left out); a wings-level mode is
first carried to the helical spin of the same model.  Small-disturbance theory about a steady
spin as in Stengel, *Flight Dynamics* (Princeton, 2004); the reduced state, the tolerance and
the results are in docs/spin.md ("Dynamic stability of the equilibria").
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .equilibrium import SpinEquilibrium, SpinModes
from .helical import HelicalSpin, solve_helical_spin
from .mass import MassData, mass_data

#: The reduced state of the linear spin model: body-axis velocity, rates, bank and pitch.
#: Heading and position are left out: in a steady spin psi grows at Omega and the cg moves on
#: its helix, while these eight stay constant (they are the states of the spin's equilibrium).
SPIN_STATES = ("u", "w", "q", "theta", "v", "p", "r", "phi")

#: A root is unstable when Re(lambda) > STABILITY_TOL [1/s].  1e-3 1/s is a time to double of
#: 690 s, ten times the longest spin model A can fly (3,000 m at ~40 m/s: 75 s), so a root
#: below it is neutral for any practical purpose; and it is > 1e3 times the numerical
#: uncertainty of the eigenvalues (relative steps 1e-4, 1e-5 and 1e-6 of the central
#: differences give eigenvalues within 1e-6 1/s of each other: tests/test_spin_stability.py).
STABILITY_TOL = 1e-3

#: The geometry of a helical spin reported beside the stability of a wings-level mode.
HELICAL_GEOMETRY = (
    "alpha_deg",
    "beta_deg",
    "theta_deg",
    "phi_deg",
    "omega",
    "spin_rate_deg_s",
    "airspeed",
    "descent_speed",
    "spin_radius",
    "helix_angle_deg",
    "residual",
)

#: A helical spin belongs to a wings-level equilibrium when it lies within these of it (the
#: "near" of simulate_spin_entry's settling test).
HELIX_MATCH_ALPHA_DEG, HELIX_MATCH_OMEGA = 5.0, 0.05


def constant_density_environment(rho: float):
    """An :class:`~flightdyn.dynamics.Environment` with density ``rho`` at every altitude.

    The steady spin is a steady state only at a fixed density: the descent through the
    atmosphere makes it drift slowly (about 1 % of density per 10 s near sea level).  The linear
    model freezes the density, as it leaves out the altitude; the perturbed simulations of the
    tests use this environment so that the equilibrium is exact in them too.

    Parameters
    ----------
    rho : float
        Air density [kg/m^3].

    Returns
    -------
    Environment
        The default environment with that density everywhere.
    """
    from ...dynamics import Environment

    r = float(rho)
    return Environment(density=lambda h: np.full(np.shape(h), r) if np.ndim(h) else r)


def _altitude_for(rho: float) -> float:
    """ISA altitude of density ``rho`` (for the speed of sound only; density is held fixed)."""
    from scipy.optimize import brentq

    from ...atmosphere import density

    f = lambda h: float(density(h)) - rho
    try:
        return float(brentq(f, -1000.0, 20000.0, xtol=1e-6))
    except ValueError:
        return 0.0


def spin_state(alpha, beta, theta, phi, Omega, V, altitude: float = 0.0, psi: float = 0.0) -> np.ndarray:
    """The 13-state vector of a steady spin.

    Airspeed V along (cos a cos b, sin b, sin a cos b) (no wind), body rates Omega d with
    d = (-sin th, sin ph cos th, cos ph cos th) the downward vertical in body axes.

    Parameters
    ----------
    alpha, beta, theta, phi : float
        Angle of attack, sideslip, pitch and bank attitude [rad].
    Omega : float
        Spin rate about the vertical [rad/s] (positive: a right spin).
    V : float
        Airspeed [m/s].
    altitude, psi : float, optional
        Altitude [m] and heading [rad].

    Returns
    -------
    ndarray
        The state of :func:`flightdyn.dynamics.initial_state`.
    """
    from ...dynamics import initial_state

    d = np.array([-np.sin(theta), np.sin(phi) * np.cos(theta), np.cos(phi) * np.cos(theta)])
    w = Omega * d
    return initial_state(
        altitude=altitude,
        u=V * np.cos(alpha) * np.cos(beta),
        v=V * np.sin(beta),
        w=V * np.sin(alpha) * np.cos(beta),
        p=w[0],
        q=w[1],
        r=w[2],
        phi=phi,
        theta=theta,
        psi=psi,
    )


def helical_state(hs: HelicalSpin, altitude: float = 0.0) -> np.ndarray:
    """The 13-state vector of a :class:`~flightdyn.analysis.spin.helical.HelicalSpin` (heading 0).

    Parameters
    ----------
    hs : HelicalSpin
        The spin.
    altitude : float, optional
        Altitude [m].

    Returns
    -------
    ndarray
        As :func:`spin_state`.
    """
    return spin_state(
        *np.radians([hs.alpha_deg, hs.beta_deg, hs.theta_deg, hs.phi_deg, hs.spin_rate_deg_s]), hs.airspeed, altitude
    )


def wings_level_state(e: SpinEquilibrium, altitude: float = 0.0) -> np.ndarray:
    """The 13-state vector of a wings-level, zero-sideslip equilibrium.

    Velocity along the spin axis, pitch attitude alpha - 90 deg, no bank.

    Parameters
    ----------
    e : SpinEquilibrium
        The equilibrium.
    altitude : float, optional
        Altitude [m].

    Returns
    -------
    ndarray
        As :func:`spin_state`.
    """
    a = np.radians(e.alpha_deg)
    return spin_state(a, np.radians(e.beta_deg), a - np.pi / 2, 0.0, e.spin_rate, e.descent_speed, altitude)


def _full_controls(aircraft, controls) -> dict:
    out = {c: 0.0 for c in aircraft.controls}
    out.update({k: float(v) for k, v in (controls or {}).items()})
    return out


def stationarity_residual(aircraft, x, controls=None, env=None) -> dict:
    """The derivative of the reduced spin state at ``x``: what is not stationary.

    A steady spin has all of it ~ 0 while psi_dot = Omega and the position moves on the helix.

    Parameters
    ----------
    aircraft : Aircraft
        The 6-DOF model.
    x : array_like
        13-state vector (e.g. :func:`helical_state`).
    controls : dict, optional
        Fixed control deflections [rad] (the others zero).
    env : Environment, optional
        Default: the standard environment.

    Returns
    -------
    dict
        The eight derivatives ``u_dot``, ``v_dot``, ``w_dot`` [m/s^2], ``p_dot``, ``q_dot``,
        ``r_dot`` [rad/s^2], ``phi_dot``, ``theta_dot`` [rad/s], and three dimensionless
        measures: ``accel_g`` = |(u, v, w)_dot| / g, ``ang_accel`` = |(p, q, r)_dot| / Omega^2,
        ``attitude_rate`` = |(phi, theta)_dot| / |Omega|; ``max`` the largest of the three.
    """
    from ...dynamics import Environment, evaluate
    from ...frames import quat_to_euler

    env = env or Environment()
    x = np.asarray(x, float)
    ev = evaluate(0.0, x[None, :], _full_controls(aircraft, controls), aircraft, env)
    xd = ev.xdot[0]
    phi, th, _ = (float(np.asarray(v).ravel()[0]) for v in quat_to_euler(x[None, 9:13]))
    p, q, r = x[6:9]
    phid = p + (q * np.sin(phi) + r * np.cos(phi)) * np.tan(th)
    thd = q * np.cos(phi) - r * np.sin(phi)
    Om = float(np.linalg.norm(x[6:9]))
    out = {
        "u_dot": xd[3],
        "v_dot": xd[4],
        "w_dot": xd[5],
        "p_dot": xd[6],
        "q_dot": xd[7],
        "r_dot": xd[8],
        "phi_dot": phid,
        "theta_dot": thd,
    }
    out = {k: float(v) for k, v in out.items()}
    out["accel_g"] = float(np.linalg.norm(xd[3:6]) / env.gravity)
    out["ang_accel"] = float(np.linalg.norm(xd[6:9]) / max(Om * Om, 1e-12))
    out["attitude_rate"] = float(np.hypot(phid, thd) / max(Om, 1e-12))
    out["max"] = max(out["accel_g"], out["ang_accel"], out["attitude_rate"])
    return out


@dataclass(frozen=True)
class LinearSpinStability:
    """Eigen-analysis of the 6-DOF model linearised about a steady spin (:func:`linear_spin_stability`)."""

    state_space: object  # linearize.StateSpace in SPIN_STATES
    modal: object  # modes.ModalAnalysis
    eigenvalues: np.ndarray  # complex, largest real part first
    unstable_roots: int  # Re > tol
    stable: bool
    least_damped: dict | None  # oscillatory mode of smallest damping ratio
    dominant: dict  # root of largest real part
    residual: dict  # stationarity_residual at the point
    tol: float
    rho: float

    def to_dict(self) -> dict:
        """JSON-ready: the stability fields, the eigenvalues as [re, im] and the state names."""
        return {
            "stable_linear": self.stable,
            "unstable_roots": self.unstable_roots,
            "eigenvalues": [[float(l.real), float(l.imag)] for l in self.eigenvalues],
            "least_damped": self.least_damped,
            "dominant": self.dominant,
            "residual": self.residual,
            "tol": self.tol,
            "states": list(self.state_space.states),
        }


def _mode_dict(lam: complex, name: str) -> dict:
    from ..modes import modal_parameters

    par = modal_parameters(lam)
    return {
        "name": name,
        "eigenvalue": [float(lam.real), float(abs(lam.imag))],
        "wn": float(par["wn"]),
        "zeta": float(par["zeta"]),
        "frequency": float(abs(lam.imag)),
        "period": par["period"],
        "time_to_half": par["time_to_half"],
        "time_to_double": par["time_to_double"],
    }


def linear_spin_stability(
    aircraft, x0, controls=None, rho: float = 1.225, *, tol: float = STABILITY_TOL, step: float | None = None
) -> LinearSpinStability:
    """The 6-DOF model linearised about a spin state, and its eigenvalues.

    Central differences of ``dynamics.evaluate`` in the reduced states :data:`SPIN_STATES`
    (:func:`flightdyn.analysis.linearize.linearize`, ``velocity="body", heading=False``) and
    the modes of :func:`flightdyn.analysis.modes.modes`.  Mode names are those of the classical
    modes, by continuation from the decoupled planes; in a spin every mode is strongly coupled
    and the names only say which classical mode a root is "similar in nature" to.

    Parameters
    ----------
    aircraft : Aircraft
        The 6-DOF model.
    x0 : array_like
        13-state vector of the spin (e.g. :func:`helical_state`).
    controls : dict, optional
        Fixed control deflections [rad].
    rho : float, optional
        Air density [kg/m^3], held constant (:func:`constant_density_environment`).
    tol : float, optional
        A root with Re > tol [1/s] is unstable (default :data:`STABILITY_TOL`).
    step : float, optional
        Relative step of the differences (default that of ``linearize``).

    Returns
    -------
    LinearSpinStability
        The state space, the eigenvalues (largest real part first), the unstable count, the
        least-damped and the dominant mode, and the stationarity residual at ``x0``.
    """
    from ..linearize import DEFAULT_STEP, linearize
    from ..modes import modes as modal

    env = constant_density_environment(rho)
    ctl = _full_controls(aircraft, controls)
    res = stationarity_residual(aircraft, x0, ctl, env)
    ss = linearize(
        aircraft,
        {"state": np.asarray(x0, float), "controls": ctl, "environment": env},
        velocity="body",
        heading=False,
        step=DEFAULT_STEP if step is None else step,
    )
    ma = modal(ss)
    lam = np.linalg.eigvals(ss.A)
    lam = lam[np.lexsort((-lam.imag, -lam.real))]
    n_unst = int(np.sum(lam.real > tol))

    def name_of(l):
        m = min(ma.modes, key=lambda m: abs(m.eigenvalue - complex(l.real, abs(l.imag))))
        return m.name

    osc = [l for l in lam if l.imag > 1e-9 * max(1.0, abs(l))]
    ld = None
    if osc:
        l = min(osc, key=lambda l: -l.real / abs(l))
        ld = _mode_dict(l, name_of(l))
    dom = _mode_dict(lam[0], name_of(lam[0]))
    return LinearSpinStability(
        state_space=ss,
        modal=ma,
        eigenvalues=lam,
        unstable_roots=n_unst,
        stable=n_unst == 0,
        least_damped=ld,
        dominant=dom,
        residual=res,
        tol=tol,
        rho=float(rho),
    )


def _linear_fields(lin: LinearSpinStability, point: dict) -> dict:
    return dict(
        stable_linear=bool(lin.stable),
        unstable_roots=lin.unstable_roots,
        eigenvalues=tuple((float(l.real), float(l.imag)) for l in lin.eigenvalues),
        least_damped=lin.least_damped,
        dominant=lin.dominant,
        linear_point=dict(point, residual=lin.residual),
        linear=lin,
    )


def helical_with_linear_stability(aircraft, hs: HelicalSpin, controls=None, rho: float = 1.225) -> HelicalSpin:
    """A helical spin with its dynamic stability filled in.

    Parameters
    ----------
    aircraft : Aircraft
        The 6-DOF model the spin belongs to.
    hs : HelicalSpin
        The spin (:func:`~flightdyn.analysis.spin.helical.find_helical_spins`).
    controls : dict, optional
        Fixed control deflections [rad].
    rho : float, optional
        Air density [kg/m^3].

    Returns
    -------
    HelicalSpin
        ``hs`` with the fields of :func:`linear_spin_stability` (``stable_linear``,
        ``eigenvalues``, ...).
    """
    lin = linear_spin_stability(aircraft, helical_state(hs, _altitude_for(rho)), controls, rho)
    pt = {k: getattr(hs, k) for k in ("alpha_deg", "beta_deg", "theta_deg", "phi_deg", "omega", "airspeed")}
    return replace(hs, **_linear_fields(lin, pt))


def equilibrium_with_linear_stability(
    aircraft, e: SpinEquilibrium, controls=None, rho: float = 1.225, md: MassData | None = None
) -> SpinEquilibrium:
    """The dynamic stability of one wings-level equilibrium.

    The wings-level state is not an equilibrium of the 6-DOF equations (the horizontal force
    m Omega^2 R and the rolling moment C_l are not balanced; its ``wings_level_residual``
    says by how much), so the linearisation is made about the steady helical spin of the same
    model that :func:`~flightdyn.analysis.spin.helical.solve_helical_spin` finds from it, if
    that lies within HELIX_MATCH_ALPHA_DEG / HELIX_MATCH_OMEGA; else the fields stay None.

    Parameters
    ----------
    aircraft : Aircraft
        The 6-DOF model (e.g. ``flightdyn.load_aircraft("model-a", tail=3)``).
    e : SpinEquilibrium
        The equilibrium.
    controls : dict, optional
        Fixed control deflections [rad].
    rho : float, optional
        Air density [kg/m^3].
    md : MassData, optional
        The aircraft's mass data (default :func:`~flightdyn.analysis.spin.mass.mass_data`).

    Returns
    -------
    SpinEquilibrium
        ``e`` with ``wings_level_residual``, ``linear_point`` and, where a helical spin
        belongs to it, the linear stability fields.
    """
    md = md or mass_data(aircraft)
    alt = _altitude_for(rho)
    env = constant_density_environment(rho)
    wl = (
        stationarity_residual(aircraft, wings_level_state(e, alt), controls, env)
        if np.isfinite(e.descent_speed) and np.isfinite(e.spin_rate)
        else None
    )
    hs = solve_helical_spin(aircraft.aero, md, e, controls, rho)
    if (
        hs is None
        or abs(hs.alpha_deg - e.alpha_deg) > HELIX_MATCH_ALPHA_DEG
        or abs(hs.omega - e.omega) > HELIX_MATCH_OMEGA
    ):
        note = (
            "no steady helical spin of the 6-DOF model within 5 deg / 0.05 of this mode"
            if hs is None
            else f"the nearest helical spin ({hs.alpha_deg:.1f} deg, {hs.omega:.3f}) is another mode"
        )
        return replace(e, wings_level_residual=wl, linear_point={"helical": None, "note": note})
    h2 = helical_with_linear_stability(aircraft, hs, controls, rho)
    fields = {
        k: getattr(h2, k)
        for k in (
            "stable_linear",
            "unstable_roots",
            "eigenvalues",
            "least_damped",
            "dominant",
            "linear_point",
            "linear",
        )
    }
    fields["linear_point"] = dict(fields["linear_point"], helical={k: float(getattr(hs, k)) for k in HELICAL_GEOMETRY})
    return replace(e, wings_level_residual=wl, **fields)


def with_linear_stability(modes: SpinModes, aircraft, controls=None) -> SpinModes:
    """Every equilibrium of ``modes`` with its dynamic stability.

    Only the BWHV build-up has a 6-DOF model (the rotary model of the same tail); other
    build-ups are returned unchanged.

    Parameters
    ----------
    modes : SpinModes
        From :func:`~flightdyn.analysis.spin.equilibrium.find_spin_modes`.
    aircraft : Aircraft
        The 6-DOF model of the same tail: its rotary aerodynamics are the BWHV strip theory
        tabulated on 2.5 deg x 0.05 and interpolated bilinearly
        (``flightdyn.load_aircraft("model-a", tail=modes.tail)``).
    controls : dict, optional
        Fixed control deflections [rad].

    Returns
    -------
    SpinModes
        ``modes`` with each equilibrium through :func:`equilibrium_with_linear_stability`.
    """
    if modes.config != "BWHV" or not modes.equilibria:
        return modes
    md = mass_data(aircraft)
    eqs = [equilibrium_with_linear_stability(aircraft, e, controls, modes.rho, md) for e in modes.equilibria]
    return replace(modes, equilibria=eqs)
