"""Flying into a spin in the 6-DOF engine: a stall with pro-spin controls, the developed spin, a recovery.

The flight is compared with the equilibria of the same model (wings-level, with sideslip, and
the full helical spin with its linear stability); docs/spin.md, "Rotary-balance model in the
6-DOF engine", has the measured results of model A.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .equilibrium import SpinEquilibrium, find_spin_modes_model
from .helical import solve_helical_spin
from .mass import mass_data
from .sideslip import refine_with_sideslip
from .stability import helical_with_linear_stability


@dataclass(frozen=True)
class SpinEntryResult:
    """A stall with pro-spin controls flown in the 6-DOF simulator, then a recovery input."""

    tail: int | None
    pro_spin_controls_deg: dict
    predicted: list  # equilibria of the same model with those controls
    settled: bool  # last window steady and near a predicted stable equilibrium
    nearest: dict | None
    nearest_with_sideslip: dict | None  # the same equilibrium with roll balanced by sideslip
    helical: dict | None  # the full steady helical spin nearest the flight (seeded from it),
    # with its linear stability (stable_linear, eigenvalues, ...)
    window: dict  # mean/std of alpha, omega, descent speed, spin rate over the window
    recovered: bool
    recovery_time_s: float | None  # from the recovery input to |Omega_down| < 20 % of its value and alpha < 20 deg
    recovery_turns: float | None
    altitude_lost_m: float  # from the recovery input to the lowest point of the pull-out
    histories: dict = field(default_factory=dict, repr=False)

    def to_dict(self) -> dict:
        """JSON-ready (without the recorded histories)."""
        d = {k: v for k, v in self.__dict__.items() if k != "histories"}
        d["predicted"] = [e.to_dict() for e in self.predicted]
        return d


def _spin_channels(h, b):
    p, q, r = h["p"], h["q"], h["r"]
    phi, th = h["phi"], h["theta"]
    om_down = -np.sin(th) * p + np.sin(phi) * np.cos(th) * q + np.cos(phi) * np.cos(th) * r
    return om_down, om_down * b / (2 * h["V"])


def recovery_inputs(de, dr, da, t_entry, t_rec):
    """The control schedules of the spin entry and the recovery.

    Parameters
    ----------
    de, dr, da : float
        Pro-spin elevator, rudder and aileron [rad].
    t_entry : float
        Time the pro-spin elevator and aileron are applied [s] (the rudder 1 s later).
    t_rec : float
        Time of the recovery input [s]: opposite rudder, then stick forward (elevator +5 deg)
        from 0.5 s after it, ailerons neutral, then all controls neutral.

    Returns
    -------
    dict
        ``{"elevator", "rudder", "aileron"}``: absolute :class:`~flightdyn.inputs.Table` schedules [rad].
    """
    from ...inputs import Table

    return {
        "elevator": Table(
            (0.0, t_entry, t_entry + 1.5, t_rec + 0.5, t_rec + 0.8, t_rec + 2.0, t_rec + 2.3),
            (0.0, 0.0, de, de, np.radians(5.0), np.radians(5.0), 0.0),
            absolute=True,
        ),
        "rudder": Table(
            (0.0, t_entry + 1.0, t_entry + 1.5, t_rec, t_rec + 0.3, t_rec + 2.0, t_rec + 2.3),
            (0.0, 0.0, dr, dr, -dr, -dr, 0.0),
            absolute=True,
        ),
        "aileron": Table((0.0, t_entry, t_rec, t_rec + 0.3), (0.0, da, da, 0.0), absolute=True),
    }


def simulate_spin_entry(
    aircraft,
    *,
    elevator_deg: float = -25.0,
    rudder_deg: float = -25.0,
    aileron_deg: float = 0.0,
    entry_time: float = 2.0,
    recovery_time: float = 45.0,
    duration: float = 70.0,
    dt: float = 0.01,
    altitude: float = 3000.0,
    speed: float = 32.0,
    alpha0_deg: float = 8.0,
    window_s: float = 10.0,
    tol_alpha_deg: float = 5.0,
    tol_omega: float = 0.05,
) -> SpinEntryResult:
    """Stall at idle, apply pro-spin controls, let the spin develop, then recover.

    Controls (flightdyn signs, docs/conventions.md): elevator negative = trailing edge up (stick
    back); rudder negative = trailing edge right (right pedal) for a right spin.  Recovery at
    ``recovery_time`` (:func:`recovery_inputs`): full opposite rudder for 2 s, stick forward
    (elevator +5 deg) from 0.5 s after it for 1.5 s, ailerons neutral, then all controls neutral
    (anti-spin rudder followed by forward stick with ailerons centred: the recovery that worked
    best in the NASA flight tests of this airplane, TP-2644).
    Settled: over the last ``window_s`` before the recovery, std(alpha) < 3 deg, std(omega) < 0.03,
    and the means within ``tol_alpha_deg`` / ``tol_omega`` of a stable predicted equilibrium
    (wings-level, beta = 0; computed at the density of the window's mean altitude).  The same
    equilibrium with the roll equation balanced by sideslip
    (:func:`~flightdyn.analysis.spin.sideslip.refine_with_sideslip`) is reported beside it.

    Parameters
    ----------
    aircraft : Aircraft
        The 6-DOF model with rotary aerodynamics, e.g. ``flightdyn.load_aircraft("model-a", tail=4)``.
    elevator_deg, rudder_deg, aileron_deg : float, optional
        The pro-spin controls [deg].
    entry_time, recovery_time, duration, dt : float, optional
        Time of the pro-spin input, of the recovery input, of the whole flight, and the step [s].
    altitude, speed, alpha0_deg : float, optional
        The start: altitude [m], airspeed [m/s], angle of attack [deg] (pitch 3 deg below it).
    window_s : float, optional
        Length of the window before the recovery that is averaged [s].
    tol_alpha_deg, tol_omega : float, optional
        Tolerances of "settled" [deg], [-].

    Returns
    -------
    SpinEntryResult
        The window's means, the predicted equilibria, the nearest ones (wings-level, with
        sideslip, helical with its linear stability), the recovery, and the run.
    """
    from ...atmosphere import density
    from ...dynamics import initial_state
    from ...simulation import StopCriteria, simulate

    ac = aircraft
    md = mass_data(ac)
    a0 = np.radians(alpha0_deg)
    x0 = initial_state(altitude=altitude, u=speed * np.cos(a0), w=speed * np.sin(a0), theta=a0 - np.radians(3.0))
    de, dr, da = np.radians(elevator_deg), np.radians(rudder_deg), np.radians(aileron_deg)
    t1 = entry_time
    tr = recovery_time
    rec_inputs = recovery_inputs(de, dr, da, t1, tr)
    stop = StopCriteria(altitude_min=0.0, rate_max=20.0)
    ctl0 = {"elevator": 0.0, "rudder": 0.0, "aileron": 0.0}
    run_rec = simulate(ac, duration=duration, dt=dt, x0=x0, controls=ctl0, inputs=rec_inputs, stop=stop)
    h = run_rec.history
    t = h.t
    om_down, om = _spin_channels(h, ac.reference.span)
    win = (t >= tr - window_s) & (t < tr)
    alpha = h["alpha"]
    W = {
        "alpha_deg_mean": float(np.degrees(alpha[win].mean())),
        "alpha_deg_std": float(np.degrees(alpha[win].std())),
        "omega_mean": float(om[win].mean()),
        "omega_std": float(om[win].std()),
        "descent_speed_mean": float(h["V"][win].mean()),
        "spin_rate_deg_s_mean": float(np.degrees(om_down[win].mean())),
    }
    pro = {"elevator": de, "rudder": dr, "aileron": da}
    rho_w = float(density(float(h["altitude"][win].mean())))  # the spin's own altitude
    W["rho"] = rho_w
    pred = find_spin_modes_model(ac.aero, md, pro, rho=rho_w)
    pred_b = [
        e2 for e2 in (refine_with_sideslip(ac.aero, md, e, pro, rho=rho_w) for e in pred if e.stable) if e2 is not None
    ]
    W["beta_deg_mean"] = float(np.degrees(h["beta"][win].mean()))
    sign = np.sign(W["omega_mean"]) or 1.0
    stable = [e for e in pred if e.stable]
    nearest = None
    if stable:
        e = min(
            stable, key=lambda e: abs(e.alpha_deg - W["alpha_deg_mean"]) / 10 + abs(e.omega - sign * W["omega_mean"])
        )
        nearest = {
            "alpha_deg": e.alpha_deg,
            "omega": e.omega,
            "d_alpha_deg": W["alpha_deg_mean"] - e.alpha_deg,
            "d_omega": abs(W["omega_mean"]) - e.omega,
            "descent_speed": e.descent_speed,
            "spin_rate_deg_s": e.spin_rate_deg_s,
        }
    steady = W["alpha_deg_std"] < 3.0 and W["omega_std"] < 0.03 and abs(W["omega_mean"]) > 0.05
    settled = bool(
        steady
        and nearest is not None
        and abs(nearest["d_alpha_deg"]) <= tol_alpha_deg
        and abs(nearest["d_omega"]) <= tol_omega
    )
    with_beta = None
    if pred_b:
        e = min(
            pred_b, key=lambda e: abs(e.alpha_deg - W["alpha_deg_mean"]) / 10 + abs(e.omega - sign * W["omega_mean"])
        )
        with_beta = {
            "alpha_deg": e.alpha_deg,
            "omega": e.omega,
            "beta_deg": e.beta_deg,
            "descent_speed": e.descent_speed,
            "spin_rate_deg_s": e.spin_rate_deg_s,
            "d_alpha_deg": W["alpha_deg_mean"] - e.alpha_deg,
            "d_omega": abs(W["omega_mean"]) - e.omega,
            "d_beta_deg": W["beta_deg_mean"] - e.beta_deg,
        }
    seed = SpinEquilibrium(
        W["alpha_deg_mean"], abs(W["omega_mean"]), W["descent_speed_mean"], 0, 0, 0, 0, False, 0, 0, 0, 0, 0, 0
    )
    hs = solve_helical_spin(ac.aero, md, seed, pro, rho_w) if steady else None
    if hs is not None:  # its dynamic stability (linearised 6-DOF model)
        hs = helical_with_linear_stability(ac, hs, pro, rho_w)
    helical = None
    if hs is not None:
        helical = hs.to_dict()
        helical.update(
            d_alpha_deg=W["alpha_deg_mean"] - hs.alpha_deg,
            d_omega=abs(W["omega_mean"]) - hs.omega,
            d_beta_deg=W["beta_deg_mean"] - hs.beta_deg,
            d_airspeed=W["descent_speed_mean"] - hs.airspeed,
        )
    after = t >= tr
    spin_level = abs(W["spin_rate_deg_s_mean"])
    done = after & (np.abs(np.degrees(om_down)) < 0.2 * max(spin_level, 1e-9)) & (np.degrees(np.abs(alpha)) < 20.0)
    rec_t = float(t[done][0] - tr) if done.any() else None
    turns = (
        float(np.trapezoid(np.abs(om_down[after & (t <= tr + rec_t)]), t[after & (t <= tr + rec_t)]) / (2 * np.pi))
        if rec_t is not None
        else None
    )
    return SpinEntryResult(
        tail=getattr(ac.aero, "tail", None),
        pro_spin_controls_deg={"elevator": elevator_deg, "rudder": rudder_deg, "aileron": aileron_deg},
        predicted=pred,
        settled=settled,
        nearest=nearest,
        nearest_with_sideslip=with_beta,
        helical=helical,
        window=W,
        recovered=rec_t is not None,
        recovery_time_s=rec_t,
        recovery_turns=turns,
        altitude_lost_m=float(np.interp(tr, t, h["altitude"]) - h["altitude"][after].min())
        if after.any()
        else float("nan"),
        histories={"run": run_rec, "omega": om, "omega_down": om_down},
    )
