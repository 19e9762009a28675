"""Steady-flight trim of the nonlinear 6-DOF model.

A trim finds the state and controls at which the six body accelerations
(u_dot, v_dot, w_dot, p_dot, q_dot, r_dot) vanish for a steady flight condition:

* straight flight at airspeed V, altitude h and flight-path angle gamma (level: gamma = 0),
  wings level with the sideslip the controls need (zero for a symmetric aircraft);
* a steady coordinated turn (lateral load factor ny = 0, ball centred) given by its bank
  angle, its turn rate or its load factor.  In a level turn the specific force is
  f = a - g with |a| = V psi_dot horizontal, so the load factor normal to the path is exactly
  n = sqrt(1 + (V psi_dot / g)^2), and with the wind-axis bank mu: n = 1/cos(mu),
  psi_dot = g tan(mu)/V (Stevens,
  Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., sec. 3.6).  The body bank phi
  differs from mu by a term of order alpha^2 (the coordinated-turn constraint, Stevens & Lewis sec. 3.6);
* a steady-heading sideslip at a given beta (bank angle free);
* **constant thrust** (Grant's thesis, sec. 3.4, Figs. 3-29 and 3-38): given the thrust (or the
  throttle) find the airspeed at which the aircraft trims, i.e. where the drag-velocity
  curve meets the thrust line -- both the fast (front-side) and the slow (back-side) branch
  where they exist: :func:`trim_constant_thrust`, :func:`required_thrust_curve`;
* the largest sideslip the controls can hold (Grant's thesis, Fig. 3-27, +/-15 deg limits):
  :func:`max_sideslip`, a continuation in beta with a bisection at the limit.

Speeds, alpha, beta and gamma are air-relative: in a uniform steady wind the inertial
velocity is the air velocity plus the wind (a steady turn in wind is not an equilibrium and
is refused).  Attitude follows from the flight-path constraint (Stevens & Lewis eq. 3.6-3) and body rates
from the turn rate (p, q, r) = psi_dot (-sin th, sin ph cos th, cos ph cos th) (ibid.
eq. 3.6-1).  Unknowns are solved by bounded least squares (controls within their limits);
the Jacobian is a batched central difference: one vectorised call of the right-hand side
per iteration.  A trim that cannot exist raises :class:`~flightdyn.errors.TrimError` that
names the violated constraint (stall speed, a control limit, the structural load factor,
the bank angle) and the nearest achievable value of what was asked (found by bisection
between the request and a trimmable condition).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..aero.base import FlowState
from ..aircraft import Aircraft
from ..dynamics import Environment, evaluate
from ..errors import InputError, TrimError
from ..frames import euler_to_quat

ROLES = {"pitch": ("elevator", "stabilizer", "elevon_sym"), "roll": ("aileron",), "yaw": ("rudder",),
         "thrust": ("throttle",)}
RESIDUAL_TOL = 1e-6          # m/s^2 and rad/s^2: largest acceptable trim acceleration
BANK_MAX = np.radians(89.0)


def _find_control(ac: Aircraft, role: str) -> str | None:
    for name in ROLES[role]:
        if name in ac.controls:
            return name
    return None


@dataclass(frozen=True)
class TrimResult:
    """A trimmed flight condition: the 13-state vector, the controls, and what was asked.

    ``nz`` is the body-axis normal load factor (-Z/W), ``load_factor`` the load factor normal
    to the flight path (sqrt(|F|^2 - (F.v)^2)/W, F = aero + thrust), ``drag``/``lift`` the
    aerodynamic force along/normal to the air velocity [N], ``climb_rate`` = -down_dot [m/s].
    """

    state: np.ndarray
    controls: dict[str, float]
    speed: float
    altitude: float
    alpha: float
    beta: float
    phi: float
    theta: float
    psi: float
    gamma: float
    turn_rate: float
    thrust: float
    nz: float
    residual: np.ndarray
    condition: str
    environment: Environment = field(default_factory=Environment, repr=False)
    load_factor: float = 1.0
    drag: float = float("nan")
    lift: float = float("nan")
    climb_rate: float = 0.0
    weight: float = float("nan")
    config: dict = field(default_factory=dict)

    def to_dict(self, config_units: Mapping[str, str] | None = None) -> dict:
        """JSON-ready, by the unit rule of every output (docs/conventions.md, "Units"): angles
        in degrees under ``*_deg`` (``alpha_deg``, ``controls.elevator_deg``), rates in deg/s
        under ``*_deg_s`` (``turn_rate_deg_s``, ``state.p_deg_s``), the throttle a fraction,
        the rest SI (speed m/s, altitude m, forces N).  ``config`` values are angles [rad]
        unless ``config_units`` names another unit."""
        from ..results import output_dict
        deg = np.degrees
        names = ("north", "east", "down", "u", "v", "w", "p", "q", "r", "q0", "q1", "q2", "q3")
        state_units = {"p": "rad/s", "q": "rad/s", "r": "rad/s"}
        cfg_units = {k: (config_units or {}).get(k, "rad") for k in self.config}
        return {
            "condition": self.condition,
            "speed": self.speed, "altitude": self.altitude,
            "alpha_deg": float(deg(self.alpha)), "beta_deg": float(deg(self.beta)),
            "phi_deg": float(deg(self.phi)), "theta_deg": float(deg(self.theta)),
            "psi_deg": float(deg(self.psi)),
            "gamma_deg": float(deg(self.gamma)), "turn_rate_deg_s": float(deg(self.turn_rate)),
            "thrust": self.thrust, "drag": self.drag, "lift": self.lift, "nz": self.nz,
            "load_factor": self.load_factor, "climb_rate": self.climb_rate,
            "controls": output_dict({k: float(v) for k, v in self.controls.items()},
                                    {k: ("1" if k.startswith("throttle") else "rad") for k in self.controls}),
            "state": output_dict({n: float(v) for n, v in zip(names, self.state)}, state_units),
            "residual_norm": float(np.linalg.norm(self.residual)),
            **({"config": output_dict({k: float(v) for k, v in self.config.items()}, cfg_units)}
               if self.config else {}),
        }

    def initial_guess(self) -> dict:
        """The unknowns of this trim, for warm-starting a neighbouring one (``x0=``)."""
        return {"alpha": self.alpha, "beta": self.beta, "phi": self.phi, "psi_dot": self.turn_rate,
                **self.controls}


def theta_from_gamma(alpha, beta, phi, gamma):
    """Pitch angle giving flight-path angle gamma: the solution of
    sin(gamma) = a sin(theta) - b cos(theta), a = cos(alpha) cos(beta),
    b = sin(phi) sin(beta) + cos(phi) sin(alpha) cos(beta) (Stevens & Lewis eq. 3.6-3).
    Written as theta = atan2(b, a) + asin(sin(gamma) / sqrt(a^2 + b^2)), the upright branch,
    which stays in the right quadrant for steep climbs and dives (the textbook's arctan form
    picks the wrong one when alpha > 90 deg - |gamma|)."""
    a = np.cos(alpha) * np.cos(beta)
    b = np.sin(phi) * np.sin(beta) + np.cos(phi) * np.sin(alpha) * np.cos(beta)
    R = np.sqrt(a * a + b * b)
    return np.arctan2(b, a) + np.arcsin(np.clip(np.sin(gamma) / np.maximum(R, 1e-12), -1.0, 1.0))


def assemble_state(V, h, alpha, beta, phi, gamma, psi_dot, psi=0.0, wind_ned=None):
    """13-state vectors (batched) of a steady condition: airspeed V at alpha, beta (air-relative),
    plus the wind (NED, m/s) for the inertial velocity; gamma is the air-path angle."""
    alpha, beta, phi, psi_dot, V = np.broadcast_arrays(*(np.asarray(x, float) for x in (alpha, beta, phi, psi_dot, V)))
    theta = theta_from_gamma(alpha, beta, phi, gamma)
    cb = np.cos(beta)
    u, v, w = V * np.cos(alpha) * cb, V * np.sin(beta), V * np.sin(alpha) * cb
    st, ct, sp, cp = np.sin(theta), np.cos(theta), np.sin(phi), np.cos(phi)
    p, q, r = -psi_dot * st, psi_dot * sp * ct, psi_dot * cp * ct
    quat = euler_to_quat(phi, theta, np.broadcast_to(psi, phi.shape))
    if wind_ned is not None and np.any(np.asarray(wind_ned) != 0):
        from ..frames import quat_to_dcm
        wb = np.einsum("...ij,j->...i", quat_to_dcm(quat), np.asarray(wind_ned, float))
        u, v, w = u + wb[..., 0], v + wb[..., 1], w + wb[..., 2]
    zeros = np.zeros_like(alpha)
    x = np.stack([zeros, zeros, zeros - h, u, v, w, p, q, r], axis=-1)
    return np.concatenate([x, quat], axis=-1), theta


class _Infeasible(Exception):
    def __init__(self, message, constraint, at_limit, alpha_bound, alpha=float("nan")):
        super().__init__(message)
        self.constraint, self.at_limit, self.alpha_bound, self.alpha = constraint, at_limit, alpha_bound, alpha


def _bounds(ac: Aircraft, control_limits) -> dict[str, tuple[float, float]]:
    out = {n: (s.min, s.max) for n, s in ac.controls.items()}
    if control_limits is None:
        return out
    if np.isscalar(control_limits):
        lim = abs(float(control_limits))
        return {n: ((max(lo, -lim), min(hi, lim)) if n != "throttle" else (lo, hi)) for n, (lo, hi) in out.items()}
    for n, (lo, hi) in dict(control_limits).items():
        if n not in out:
            raise InputError(field="control_limits", value=n, expected=f"a control of {ac.name}: {', '.join(ac.controls)}")
        out[n] = (max(out[n][0], float(lo)), min(out[n][1], float(hi)))
        if out[n][0] > out[n][1]:
            raise InputError(field=f"control_limits.{n}", value=(lo, hi), expected="limits overlapping the control's range")
    return out


def _newton(fun, jac, z0, lo, hi, max_iter: int = 30):
    """Damped Newton iterations for the square trim equations, staying inside the bounds:
    the solution, or None when they do not converge cleanly (no bound touched, residual
    below 1e-12), in which case the caller runs scipy's bounded least-squares search, which
    also diagnoses an impossible trim.  Newton converges quadratically from the usual
    starting point and needs no optimisation library (a faster start of a fresh process)."""
    z = np.array(z0, dtype=float)
    r = fun(z)
    if not np.all(np.isfinite(r)):
        return None
    for _ in range(max_iter):
        if np.max(np.abs(r)) < 1e-12:
            return z
        J = jac(z)
        if J.shape[0] != J.shape[1] or not np.all(np.isfinite(J)):
            return None
        try:
            dz = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            return None
        step, n0 = 1.0, float(np.linalg.norm(r))
        while True:
            zn = z + step * dz
            if np.all(zn > lo) and np.all(zn < hi):
                rn = fun(zn)
                if np.all(np.isfinite(rn)) and np.linalg.norm(rn) < n0:
                    break
            step *= 0.5
            if step < 1e-6:
                return None
        z, r = zn, rn
    return z if np.max(np.abs(r)) < 1e-12 else None


def solved_controls(ac: Aircraft) -> tuple[str, ...]:
    """The controls a trim solves for: the pitch control and the throttle, and the roll and
    yaw controls when the aircraft has both; every other control is held (``trim(controls=)``)."""
    pitch, roll, yaw, thr = (_find_control(ac, r) for r in ("pitch", "roll", "yaw", "thrust"))
    lateral = roll is not None and yaw is not None
    return tuple(c for c in ((pitch, roll, yaw, thr) if lateral else (pitch, thr)) if c is not None)


def _solve(ac: Aircraft, speed, altitude, gamma, bank, turn_rate, load_factor, sideslip, env, x0, bounds,
           max_nfev=100, config=None, controls=None):
    """One trim solve; raises _Infeasible.  Exactly one of bank / turn_rate / load_factor or
    sideslip (or none) is given."""
    pitch, roll, yaw, thr = (_find_control(ac, r) for r in ("pitch", "roll", "yaw", "thrust"))
    if pitch is None:
        raise TrimError("the aircraft has no pitch control (elevator or stabilizer) to trim with", constraint="controls")
    lateral = roll is not None and yaw is not None
    g = env.gravity
    turning = bank is not None or turn_rate is not None or load_factor is not None
    wind = np.asarray(env.wind(0.0, np.array([0.0, 0.0, -altitude])), float)
    if turning and np.any(wind != 0):
        raise TrimError("a steady turn is not an equilibrium in a uniform wind (the wind turns in body axes); "
                        "trim the turn in still air", constraint="wind")
    if load_factor is not None:
        cg = np.cos(gamma)
        turn_rate = g * np.sqrt(max(load_factor ** 2 - cg * cg, 0.0)) / (speed * cg) * np.sign(load_factor or 1.0)
    unk: dict[str, tuple[float, float, float]] = {"alpha": (0.05, -np.pi / 4, np.pi / 4)}
    if lateral:
        if sideslip is None:
            unk["beta"] = (0.0, -np.pi / 4, np.pi / 4)
        if bank is not None:
            unk["psi_dot"] = (g * np.tan(bank) / speed, -5.0, 5.0)
        elif turn_rate is not None:
            unk["phi"] = (float(np.arctan(turn_rate * speed / g)), -BANK_MAX, BANK_MAX)
        elif sideslip is not None:
            unk["phi"] = (0.0, -np.pi / 3, np.pi / 3)
    elif turning or sideslip is not None:
        raise TrimError("a turn or a sideslip needs roll and yaw controls (aileron and rudder)", constraint="controls")
    for c in (pitch, roll, yaw, thr) if lateral else (pitch, thr):
        if c is not None:
            lo, hi = bounds[c]
            unk[c] = (float(np.clip(0.0 if c != "throttle" else 0.5, lo, hi)), lo, hi)
    glide = thr is None and not ac.propulsion
    if glide:
        # no engine: the flight-path angle is not free to choose, it is what the speed gives
        unk["gamma"] = (-0.1, -np.pi / 3, np.pi / 6)
    if x0:
        for k, v in x0.items():
            if k in unk and np.isfinite(v):
                unk[k] = (float(np.clip(v, unk[k][1], unk[k][2])), unk[k][1], unk[k][2])
    names = list(unk)
    z0 = np.array([unk[n][0] for n in names])
    lo = np.array([unk[n][1] for n in names])
    hi = np.array([unk[n][2] for n in names])
    res_idx = [3, 4, 5, 6, 7, 8] if lateral else [3, 5, 7]
    fixed_beta = sideslip if sideslip is not None else 0.0
    fixed_phi = bank if bank is not None else 0.0
    fixed_psid = turn_rate if turn_rate is not None else 0.0
    neutral = ac.neutral_controls()          # the controls not solved for: neutral, or as given
    neutral.update(controls or {})

    def unpack(Z):
        Z = np.atleast_2d(Z)
        gz = {n: Z[:, i] for i, n in enumerate(names)}
        beta = gz.get("beta", np.full(len(Z), fixed_beta))
        phi = gz.get("phi", np.full(len(Z), fixed_phi))
        psi_dot = gz.get("psi_dot", np.full(len(Z), fixed_psid))
        ctrl = {c: gz[c] if c in gz else np.full(len(Z), v) for c, v in neutral.items()}
        return gz["alpha"], beta, phi, psi_dot, ctrl, gz.get("gamma", np.full(len(Z), gamma))

    def residual_batch(Z):
        alpha, beta, phi, psi_dot, ctrl, gam = unpack(Z)
        x, _ = assemble_state(speed, altitude, alpha, beta, phi, gam, psi_dot, wind_ned=wind)
        ev = evaluate(0.0, x, ctrl, ac, env, config=config)
        R = ev.xdot[:, res_idx]
        if turning:
            R = np.concatenate([R, ev.ny[:, None] * g], axis=1)
        return R

    def fun(z):
        return residual_batch(z[None, :])[0]

    def jac(z):
        h = 1e-6 * np.maximum(1.0, np.abs(z))
        Z = np.concatenate([z + np.diag(h), z - np.diag(h)])
        R = residual_batch(Z)
        n = len(z)
        return ((R[:n] - R[n:]) / (2 * h)[:, None]).T

    z = _newton(fun, jac, np.clip(z0, lo + 1e-12, hi - 1e-12), lo, hi)
    if z is not None and "alpha" in names:
        a_st = _stall_alpha(ac, speed, env.density(altitude), config)
        if a_st is not None and z[names.index("alpha")] > a_st:
            z = None          # a post-stall root: let the bounded least-squares search decide
    if z is None:
        from scipy.optimize import least_squares
        sol = least_squares(fun, np.clip(z0, lo + 1e-12, hi - 1e-12), jac=jac, bounds=(lo, hi), method="trf",
                            xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=max_nfev)
        z = sol.x
    resid = fun(z)
    alpha, beta, phi, psi_dot, ctrl, gam = unpack(z)
    if glide:
        gamma = float(gam[0])
    cond = ("turn" if turning else "sideslip" if sideslip is not None else "glide" if glide else
            "level" if gamma == 0 else "climb" if gamma > 0 else "descent")
    if not np.all(np.isfinite(resid)) or np.max(np.abs(resid)) > RESIDUAL_TOL:
        at_limit = [n for i, n in enumerate(names) if n in ac.controls and (z[i] <= lo[i] + 1e-9 or z[i] >= hi[i] - 1e-9)]
        ia = names.index("alpha")
        alpha_bound = bool(z[ia] >= hi[ia] - 1e-6 or z[ia] <= lo[ia] + 1e-6)
        parts = []
        for n in at_limit:
            i = names.index(n)
            side = "max" if z[i] >= hi[i] - 1e-9 else "min"
            val, unit = (z[i], "") if n == "throttle" else (np.degrees(z[i]), " deg")
            parts.append(f"{n} at its {side} limit ({val:.3g}{unit})")
        if alpha_bound:
            parts.append("angle of attack at the search bound")
        for n in ("phi", "psi_dot", "beta"):
            if n in names:
                i = names.index(n)
                if z[i] <= lo[i] + 1e-9 or z[i] >= hi[i] - 1e-9:
                    parts.append({"phi": "bank angle", "psi_dot": "turn rate", "beta": "sideslip"}[n] + " at the search bound")
        why = "; ".join(parts) if parts else "no combination of the free variables balances the forces"
        raise _Infeasible(f"no {cond} trim at {speed:.2f} m/s, {altitude:.0f} m: {why} "
                          f"(largest residual acceleration {np.max(np.abs(resid)):.3g})",
                          at_limit[0] if at_limit else ("alpha" if alpha_bound else "equilibrium"), at_limit, alpha_bound,
                          float(z[ia]))
    x, theta = assemble_state(speed, altitude, alpha, beta, phi, gamma, psi_dot, wind_ned=wind)
    controls = {c: float(v[0]) for c, v in ctrl.items()}
    ev = evaluate(0.0, x[0], controls, ac, env, config=config)
    from ..mass import state_of
    W = state_of(ac.mass, 0.0, config).mass * g
    F = np.asarray(ev.force, float)
    vhat = x[0, 3:6] / np.linalg.norm(x[0, 3:6])
    f_par = float(F @ vhat)
    n_perp = float(np.sqrt(max(F @ F - f_par * f_par, 0.0)) / W)
    Fa = np.asarray(ev.aero_force, float)
    a, b = float(alpha[0]), float(beta[0])
    vair = np.array([np.cos(a) * np.cos(b), np.sin(b), np.sin(a) * np.cos(b)])
    drag = float(-Fa @ vair)
    lift = float(Fa[0] * np.sin(a) - Fa[2] * np.cos(a))
    # stall: a solution beyond the angle of maximum lift is a post-stall equilibrium, not a trim
    a_stall = _stall_alpha(ac, speed, env.density(altitude), config)
    if a_stall is not None and a > a_stall + 1e-6:
        raise _Infeasible(f"no {cond} trim at {speed:.2f} m/s, {altitude:.0f} m before the stall: the only "
                          f"equilibrium found is post-stall (alpha {np.degrees(a):.1f} deg > stall angle "
                          f"{np.degrees(a_stall):.1f} deg)", "stall", [], True, a)
    return TrimResult(state=x[0], controls=controls, speed=float(speed), altitude=float(altitude),
                      alpha=a, beta=b, phi=float(phi[0]), theta=float(theta[0]),
                      psi=0.0, gamma=float(gamma), turn_rate=float(psi_dot[0]), thrust=float(ev.thrust),
                      nz=float(ev.nz), residual=resid, condition=cond, environment=env,
                      load_factor=n_perp, drag=drag, lift=lift, climb_rate=float(-ev.xdot[2]), weight=float(W),
                      config=dict(config or {}))


def _lift_curve(ac: Aircraft, speed, rho, alphas, config=None):
    ref = ac.aero.reference
    flow = FlowState(V=np.full_like(alphas, speed), alpha=alphas, beta=np.zeros_like(alphas), rho=rho,
                     config={k: np.full_like(alphas, v) for k, v in (config or {}).items()})
    co = ac.aero.coefficients(flow, ac.neutral_controls())
    return np.asarray(co.CX) * np.sin(alphas) - np.asarray(co.CZ) * np.cos(alphas), ref


_ALPHA_GRID = np.radians(np.linspace(-10.0, 50.0, 601))


def _stall_alpha(ac: Aircraft, speed, rho, config=None) -> float | None:
    """Angle of maximum lift (neutral controls), if the lift curve has an interior maximum."""
    CL, _ = _lift_curve(ac, speed, rho, _ALPHA_GRID, config)
    k = int(np.argmax(CL))
    return float(_ALPHA_GRID[k]) if 0 < k < len(CL) - 1 else None


def stall_speed(aircraft: Aircraft, altitude: float = 0.0, load_factor: float = 1.0,
                env: Environment = Environment(), config: Mapping[str, float] | None = None
                ) -> tuple[float, float]:
    """(V_stall, CLmax): V_s = sqrt(2 n W / (rho S CLmax)) with CLmax the maximum of the lift
    curve at neutral controls (Anderson, *Aircraft Performance and Design*, ch. 5)."""
    rho = float(env.density(altitude))
    CL, ref = _lift_curve(aircraft, 50.0, rho, _ALPHA_GRID, config)
    k = int(np.argmax(CL))
    clmax = float(CL[k])
    if 0 < k < len(CL) - 1:
        # the 0.1 deg grid can straddle a sharp peak (a steep lift slope stalls within a
        # fraction of a degree): refine twice, so the CLmax reported is the model's (the file's)
        lo, hi = _ALPHA_GRID[k - 1], _ALPHA_GRID[k + 1]
        for _ in range(2):
            fine = np.linspace(lo, hi, 201)
            CLf, _ = _lift_curve(aircraft, 50.0, rho, fine, config)
            j = int(np.argmax(CLf))
            clmax = max(clmax, float(CLf[j]))
            lo, hi = fine[max(j - 1, 0)], fine[min(j + 1, fine.size - 1)]
    W = aircraft.mass.state(0.0).mass * env.gravity
    return float(np.sqrt(2 * load_factor * W / (rho * ref.area * clmax))), clmax


def _clmax_text(ac: Aircraft, clmax: float) -> str:
    """'CLmax 1.47': the lift curve's maximum, which is the declared CLmax of a derivative
    model; when the curve cannot reach the declared value (stall blends that overlap, as with a
    lift slope given per degree by mistake), both are named."""
    from ..aero.derivatives import DerivativeModel
    declared = ac.aero.d.CLmax if isinstance(ac.aero, DerivativeModel) else None
    if declared is not None and np.isfinite(declared) and abs(clmax - declared) > 1e-3 * declared:
        return (f"CLmax {clmax:.3g}, the maximum of the lift curve: the declared aerodynamics.CLmax "
                f"{declared:.3g} is not reached (check CLa and CL0)")
    return f"CLmax {clmax:.3g}"


def trim(aircraft: Aircraft, speed: float, altitude: float, *, gamma: float = 0.0, bank: float | None = None,
         sideslip: float | None = None, turn_rate: float | None = None, load_factor: float | None = None,
         env: Environment = Environment(), x0: Mapping | None = None, control_limits=None,
         diagnose: bool = True, max_nfev: int = 100, config: Mapping[str, float] | None = None,
         controls: Mapping[str, float] | None = None) -> TrimResult:
    """Trim ``aircraft`` at ``speed`` [m/s] and ``altitude`` [m].

    >>> from flightdyn.io.files import load_aircraft
    >>> t = trim(load_aircraft("navion-textbook"), 53.64, 0.0)
    >>> abs(t.alpha) < 0.01
    True

    ``gamma`` climb angle [rad]; a steady coordinated turn (ny = 0) is given by one of
    ``bank`` [rad], ``turn_rate`` [rad/s, positive right] or ``load_factor`` (normal to the
    path, > 1); ``sideslip`` [rad] gives a steady-heading sideslip (bank free).
    ``control_limits``: a number (+/- limit for every surface) or ``{name: (min, max)}``,
    intersected with the aircraft's limits.  ``config``: configuration (morphing) variables
    passed to the aero model (``FlowState.config``), held fixed.  ``x0``: initial guesses by unknown name
    (alpha, beta, phi, psi_dot, control names), e.g. ``other.initial_guess()``.
    ``controls``: values [rad, or a fraction] of the controls the trim does not solve for
    (:func:`solved_controls`: the pitch control, the throttle, aileron and rudder), held
    there, e.g. a flap, or an engine's own throttle (``{'throttle_2': 0.0}``: engine 2 out,
    the others trim the thrust); by default each is at its neutral value (surfaces 0, an
    engine's own throttle 1).
    Raises :class:`TrimError` naming the violated constraint and the nearest achievable
    value (``diagnose=False`` skips the search for that value).
    """
    ac = aircraft
    for name, val in (("speed", speed), ("altitude", altitude), ("gamma", gamma)):
        if not np.isfinite(val):
            raise InputError(field=name, value=val, expected="a finite number")
    if speed <= 0:
        raise TrimError(f"speed must be positive, got {speed!r} m/s", constraint="speed")
    from ..atmosphere import H_MAX, H_MIN
    if not H_MIN <= altitude <= H_MAX:
        raise InputError(field="altitude", value=float(altitude),
                         expected=f"an altitude inside the atmosphere model (ISA), {H_MIN:g} m to {H_MAX:g} m")
    given = [n for n, v in (("bank", bank), ("turn_rate", turn_rate), ("load_factor", load_factor),
                            ("sideslip", sideslip)) if v is not None]
    if len(given) > 1:
        raise TrimError(f"give one of bank, turn rate, load factor (turn) or sideslip, not {' and '.join(given)}",
                        constraint="condition")
    if abs(gamma) >= np.radians(89.0):
        raise TrimError(f"flight-path angle {np.degrees(gamma):.1f} deg: a steady trim needs |gamma| < 89 deg",
                        constraint="gamma", nearest=float(np.sign(gamma) * np.radians(89.0)))
    nz_max = ac.limits.nz_max
    bank_struct = float(np.arccos(1 / nz_max)) if nz_max > 1 and np.isfinite(nz_max) else BANK_MAX
    if bank is not None:
        if abs(bank) >= BANK_MAX:
            need = (f"needs a load factor of {1.0 / np.cos(bank):.1f}" if abs(bank) < np.pi / 2
                    else "cannot hold altitude at all (lift points below the horizon)")
            raise TrimError(f"bank {np.degrees(bank):.1f} deg {need}; a steady level turn "
                            f"needs |bank| < 89 deg (structural limit nz_max = {nz_max:g} allows "
                            f"{np.degrees(bank_struct):.1f} deg)", constraint="bank",
                            nearest=float(np.sign(bank) * min(bank_struct, BANK_MAX)))
        if 1.0 / np.cos(bank) > nz_max:
            raise TrimError(f"bank {np.degrees(bank):.1f} deg needs a load factor of {1 / np.cos(bank):.2f}, above "
                            f"the structural limit nz_max = {nz_max:g}; nearest achievable bank "
                            f"{np.degrees(bank_struct):.1f} deg", constraint="load factor",
                            nearest=float(np.sign(bank) * bank_struct))
    if load_factor is not None:
        if load_factor < np.cos(gamma):
            raise TrimError(f"a steady turn needs a load factor of at least cos(gamma) = {np.cos(gamma):.3f}, got "
                            f"{load_factor:g}", constraint="load factor", nearest=float(np.cos(gamma)))
        if load_factor > nz_max:
            raise TrimError(f"load factor {load_factor:g} exceeds the structural limit nz_max = {nz_max:g}",
                            constraint="load factor", nearest=float(nz_max))
    if turn_rate is not None:
        n_req = np.sqrt(np.cos(gamma) ** 2 + (speed * np.cos(gamma) * turn_rate / env.gravity) ** 2)
        if n_req > nz_max:
            tr_max = env.gravity * np.sqrt(nz_max ** 2 - np.cos(gamma) ** 2) / (speed * np.cos(gamma))
            raise TrimError(f"turn rate {np.degrees(turn_rate):.1f} deg/s at {speed:.1f} m/s needs a load factor of "
                            f"{n_req:.2f}, above the structural limit nz_max = {nz_max:g}; nearest achievable "
                            f"turn rate {np.degrees(tr_max):.1f} deg/s", constraint="load factor",
                            nearest=float(np.sign(turn_rate) * tr_max))
    bounds = _bounds(ac, control_limits)
    held = _held_controls(ac, controls)
    args = dict(gamma=gamma, bank=bank, turn_rate=turn_rate, load_factor=load_factor, sideslip=sideslip,
                config=dict(config) if config else None, controls=held)
    try:
        return _solve(ac, speed, altitude, gamma, bank, turn_rate, load_factor, sideslip, env, x0, bounds, max_nfev,
                      args["config"], held)
    except _Infeasible as exc:
        if not diagnose:
            raise TrimError(str(exc), constraint=exc.constraint) from None
        raise _explain(ac, speed, altitude, args, env, bounds, exc) from None


def _held_controls(ac: Aircraft, controls: Mapping[str, float] | None) -> dict[str, float]:
    """``trim(controls=)`` checked: controls of the aircraft that the trim does not solve
    for, finite and within their limits."""
    held: dict[str, float] = {}
    solved = solved_controls(ac)
    for name, value in (controls or {}).items():
        spec = ac.controls.get(name)
        if spec is None:
            from ..io.files import _suggest
            raise InputError(f"trim: controls.{name} names no control of {ac.name}{_suggest(name, list(ac.controls))} "
                             f"(its controls: {', '.join(ac.controls)})", field=f"controls.{name}", value=name)
        if name in solved:
            raise InputError(field=f"controls.{name}", value=value,
                             expected=f"a control the trim holds; {name} is one it solves for "
                                      f"({', '.join(solved)}): give a first guess in x0 instead")
        v = float(value)
        if not (np.isfinite(v) and spec.min <= v <= spec.max):
            raise InputError(field=f"controls.{name}", value=value,
                             expected=f"a value within the limits of {name}, {spec.min:g} to {spec.max:g}")
        held[name] = v
    return held


def _feasible(ac, speed, altitude, args, env, bounds):
    try:
        return _solve(ac, speed, altitude, args["gamma"], args["bank"], args["turn_rate"], args["load_factor"],
                      args["sideslip"], env, None, bounds, max_nfev=40, config=args["config"],
                      controls=args.get("controls"))
    except (_Infeasible, TrimError):
        return None


def _bisect(ok_value, bad_value, is_ok, rel_tol=1e-3, n_max=30):
    """Boundary between a feasible and an infeasible value (returns the feasible side)."""
    a, b = ok_value, bad_value
    for _ in range(n_max):
        if abs(b - a) <= rel_tol * max(abs(a), abs(b), 1e-3):
            break
        m = 0.5 * (a + b)
        if is_ok(m):
            a = m
        else:
            b = m
    return a


def _explain(ac, speed, altitude, args, env, bounds, exc: _Infeasible) -> TrimError:
    """Turn a failed solve into an error that names the constraint and the nearest value."""
    msg = str(exc)
    vary = next((k for k in ("bank", "turn_rate", "load_factor", "sideslip") if args[k] is not None), None)
    if vary is None and args["gamma"] != 0.0:
        vary = "gamma"
    n_req = 1.0
    if args["bank"] is not None:
        n_req = 1.0 / np.cos(args["bank"])
    elif args["load_factor"] is not None:
        n_req = args["load_factor"]
    elif args["turn_rate"] is not None:
        n_req = float(np.sqrt(1 + (speed * args["turn_rate"] / env.gravity) ** 2))
    if args.get("load_factor") is None:       # a given load factor is already normal to the path
        n_req *= np.cos(args["gamma"])
    v_s, clmax = stall_speed(ac, altitude, n_req, env, args.get("config"))
    a_stall = _stall_alpha(ac, speed, env.density(altitude), args.get("config"))
    near_stall_alpha = a_stall is not None and np.isfinite(exc.alpha) and exc.alpha > a_stall - np.radians(1.0)
    stalled = exc.alpha_bound or exc.constraint == "stall" or speed < v_s or (near_stall_alpha and not exc.at_limit)
    if vary is not None:
        base = dict(args)
        neutral_val = 1.0 if vary == "load_factor" else 0.0
        base[vary] = neutral_val

        def ok(val):
            a = dict(args)
            a[vary] = val
            return _feasible(ac, speed, altitude, a, env, bounds) is not None
        if ok(neutral_val):
            near = _bisect(neutral_val, args[vary], ok)
            label = {"bank": ("bank", "deg", np.degrees), "turn_rate": ("turn rate", "deg/s", np.degrees),
                     "load_factor": ("load factor", "", float), "sideslip": ("sideslip", "deg", np.degrees),
                     "gamma": ("flight-path angle", "deg", np.degrees)}[vary]
            why = "the stall (maximum lift)" if stalled else (exc.constraint if exc.at_limit else "the equilibrium")
            return TrimError(f"{msg}; limited by {why}; nearest achievable {label[0]} at {speed:.2f} m/s: "
                             f"{label[2](near):.3g} {label[1]}".rstrip(),
                             constraint="stall speed" if stalled else exc.constraint, nearest=float(near))
    # vary the speed: up from a stall, down from a power / control limit at high speed
    going_up = stalled or (exc.at_limit and any(
        (c in ac.controls and c != "throttle" and bounds[c][0] == ac.controls[c].min) for c in exc.at_limit)
        and speed < 1.3 * v_s)
    ref = None
    start = max(speed, 0.98 * v_s) if stalled else speed
    cands = [start * f for f in (1.0, 1.02, 1.05, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0, 2.5, 3.0)] if going_up else \
        [speed * f for f in (0.98, 0.95, 0.9, 0.8, 0.7, 0.6, 0.5)] + [1.5 * v_s, 1.2 * v_s]
    bad = speed
    for v in cands:
        if v > 0 and v != speed and _feasible(ac, v, altitude, args, env, bounds) is not None:
            ref = v
            break
        if going_up and v > bad:
            bad = v
    if ref is None and not going_up:
        for v in [speed * f for f in (1.1, 1.3, 1.6, 2.0)]:
            if _feasible(ac, v, altitude, args, env, bounds) is not None:
                ref, going_up = v, True
                break
    if ref is None:
        return TrimError(f"{msg}; no trimmable speed found near {speed:.2f} m/s "
                         f"(estimated stall speed {v_s:.2f} m/s, {_clmax_text(ac, clmax)})", constraint=exc.constraint)
    near = _bisect(ref, bad, lambda v: _feasible(ac, v, altitude, args, env, bounds) is not None)
    if stalled and near > speed:
        cond = ("turn" if any(args[k] is not None for k in ("bank", "turn_rate", "load_factor")) else
                "sideslip" if args["sideslip"] is not None else "glide" if not ac.propulsion else
                "level" if args["gamma"] == 0 else
                "climb" if args["gamma"] > 0 else "descent")
        return TrimError(f"no {cond} trim at {speed:.2f} m/s, {altitude:.0f} m: "
                         f"below the stall speed ({v_s:.2f} m/s with {_clmax_text(ac, clmax)} at load factor {n_req:.2f}); "
                         f"nearest achievable speed {near:.2f} m/s", constraint="stall speed", nearest=float(near))
    side = "minimum" if near > speed else "maximum"
    return TrimError(f"{msg}; {side} trimmable speed under this constraint: {near:.2f} m/s",
                     constraint=exc.constraint, nearest=float(near))


# -- constant thrust (Grant's thesis, sec. 3.4, Figs. 3-29 and 3-38) --------------------------------
@dataclass(frozen=True)
class ConstantThrustTrim:
    """Trims at a given thrust (or throttle): the fast (front-side) and slow (back-side)
    branch of the drag-velocity curve, and the curve itself (required thrust per speed,
    NaN where a sampled speed does not trim).  ``thrust``/``throttle`` are the inputs (one of
    them None); :meth:`to_dict` reports the thrust as a number either way."""

    fast: TrimResult | None
    slow: TrimResult | None
    thrust: float | None
    throttle: float | None
    speeds: np.ndarray
    required_thrust: np.ndarray
    drag: np.ndarray

    @property
    def solutions(self) -> list[TrimResult]:
        return [t for t in (self.slow, self.fast) if t is not None]

    def to_dict(self) -> dict:
        """JSON-ready: ``thrust`` is always a number [N] -- the given thrust, or for a throttle
        trim the thrust at the fast-branch trim (the slow one when only that exists; a
        propeller's thrust at fixed throttle varies with speed, so each branch also carries
        its own), ``thrust_source`` says which.  The curve holds only the sampled speeds
        that trim (no nulls)."""
        if self.thrust is not None:
            thrust, source = float(self.thrust), "given"
        else:
            tr, source = (self.fast, "fast trim") if self.fast is not None else (self.slow, "slow trim")
            thrust = float(tr.thrust)
        ok = np.isfinite(self.required_thrust) & np.isfinite(self.drag)
        return {"thrust": thrust, "thrust_source": source, "throttle": self.throttle,
                "fast": self.fast.to_dict() if self.fast else None,
                "slow": self.slow.to_dict() if self.slow else None,
                "curve": {"speed": self.speeds[ok].tolist(), "required_thrust": self.required_thrust[ok].tolist(),
                          "drag": self.drag[ok].tolist()}}


def required_thrust_curve(aircraft: Aircraft, altitude: float, speeds, *, gamma: float = 0.0, bank: float | None = None,
                          env: Environment = Environment(), config: Mapping[str, float] | None = None
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list]:
    """Trim at each speed: (speeds, required thrust [N], drag [N], trims); NaN where no trim.
    The throttle is free within its limits.  Sampling stops after two failures in a row that
    follow a trimmed speed (past full throttle, the top speed): the arrays returned then end
    at the last trimmed speed, so they may be shorter than ``speeds``."""
    speeds = np.asarray(speeds, float)
    T = np.full(len(speeds), np.nan)
    D = np.full(len(speeds), np.nan)
    trims = [None] * len(speeds)
    guess = None
    fails_after_ok = 0
    last_ok = -1
    for i, v in enumerate(speeds):
        if fails_after_ok >= 2:       # past the top speed (full throttle): stop sampling
            n = last_ok + 1
            return speeds[:n], T[:n], D[:n], trims[:n]
        try:
            tr = trim(aircraft, float(v), altitude, gamma=gamma, bank=bank, env=env, x0=guess, diagnose=False,
                      max_nfev=40, config=config)
        except TrimError:
            fails_after_ok += guess is not None
            continue
        fails_after_ok = 0
        last_ok = i
        trims[i] = tr
        T[i], D[i] = tr.thrust, tr.drag
        guess = tr.initial_guess()
    return speeds, T, D, trims


def trim_constant_thrust(aircraft: Aircraft, altitude: float, *, thrust: float | None = None,
                         throttle: float | None = None, gamma: float = 0.0, bank: float | None = None,
                         speed_range: tuple[float, float] | None = None, n_grid: int = 40,
                         env: Environment = Environment(), config: Mapping[str, float] | None = None
                         ) -> ConstantThrustTrim:
    """Find the airspeeds at which ``aircraft`` trims with the given ``thrust`` [N] (or
    ``throttle`` fraction), Grant's thesis, sec. 3.4: where the required-thrust (drag) curve crosses
    the thrust line.  The curve is sampled on ``n_grid`` speeds in ``speed_range`` (default
    1.01 V_stall .. 6 V_stall), every crossing is refined by Brent's method, and the result
    holds the fast branch (front side, dT/dV > 0) and the slow branch (back side) when they
    exist.  Raises :class:`TrimError` when the thrust is below the minimum drag (nearest
    achievable: that minimum) or above the drag at every trimmable speed.
    """
    if (thrust is None) == (throttle is None):
        raise TrimError("give exactly one of thrust or throttle for a constant-thrust trim", constraint="condition")
    if thrust is not None and not (np.isfinite(thrust) and thrust > 0):
        raise InputError(field="thrust", value=thrust, expected="a positive thrust in N")
    if throttle is not None:
        spec = aircraft.controls.get("throttle")
        if spec is None:
            raise TrimError("the aircraft has no throttle", constraint="controls")
        if not spec.min <= throttle <= spec.max:
            raise TrimError(f"throttle {throttle:g} is outside its limits [{spec.min:g}, {spec.max:g}]",
                            constraint="throttle", nearest=float(np.clip(throttle, spec.min, spec.max)))
    n_req = 1.0 / np.cos(bank) if bank is not None else 1.0
    v_s, _ = stall_speed(aircraft, altitude, n_req * np.cos(gamma), env, config)
    lo, hi = speed_range if speed_range is not None else (1.01 * v_s, 6.0 * v_s)
    speeds = np.geomspace(lo, hi, n_grid)
    speeds, T, D, trims = required_thrust_curve(aircraft, altitude, speeds, gamma=gamma, bank=bank, env=env,
                                                config=config)
    if thrust is not None:
        excess = T - thrust
        value_of = lambda tr: tr.thrust - thrust  # noqa: E731
    else:
        excess = np.array([t.controls.get("throttle", np.nan) - throttle if t is not None else np.nan for t in trims])
        value_of = lambda tr: tr.controls["throttle"] - throttle  # noqa: E731
    ok = np.isfinite(excess)
    if not np.any(ok):
        raise TrimError(f"no trimmable speed between {lo:.2f} and {hi:.2f} m/s at {altitude:.0f} m",
                        constraint="equilibrium")
    found: list[TrimResult] = []
    guesses = {}

    def f(v):
        tr = trim(aircraft, float(v), altitude, gamma=gamma, bank=bank, env=env, x0=guesses.get("x0"),
                  diagnose=False, max_nfev=40, config=config)
        guesses["x0"] = tr.initial_guess()
        guesses["tr"] = tr
        return value_of(tr)

    for i in range(len(speeds) - 1):
        if ok[i] and ok[i + 1] and np.sign(excess[i]) != np.sign(excess[i + 1]):
            guesses["x0"] = trims[i].initial_guess()
            from scipy.optimize import brentq
            v = brentq(f, speeds[i], speeds[i + 1], xtol=1e-9, rtol=1e-12)
            tr = trim(aircraft, float(v), altitude, gamma=gamma, bank=bank, env=env, x0=guesses["x0"], config=config)
            found.append(tr)
        elif ok[i] and excess[i] == 0.0:
            found.append(trims[i])
    fast = slow = None
    for tr in found:
        # slope of the required thrust at the crossing decides the branch
        k = int(np.argmin(np.abs(speeds - tr.speed)))
        kk = [j for j in (k - 1, k + 1) if 0 <= j < len(speeds) and ok[j]]
        dT = np.polyfit(speeds[[k] + kk], excess[[k] + kk], 1)[0] if kk else 1.0
        if dT >= 0 and (fast is None or tr.speed > fast.speed):
            fast = tr
        elif dT < 0 and (slow is None or tr.speed < slow.speed):
            slow = tr
    if fast is None and slow is None:
        what = f"thrust {thrust:.4g} N" if thrust is not None else f"throttle {throttle:g}"
        j = int(np.nanargmin(np.where(ok, excess, np.inf)))
        if np.nanmax(excess[ok]) < 0:
            jm = int(np.nanargmax(np.where(ok, excess, -np.inf)))
            near = (T[jm] if thrust is not None else trims[jm].controls["throttle"])
            raise TrimError(f"{what} exceeds what level flight needs at every trimmable speed up to "
                            f"{speeds[ok][-1]:.2f} m/s; the largest requirement is {near:.4g} at "
                            f"{speeds[jm]:.2f} m/s (the aircraft would accelerate or climb)",
                            constraint="thrust", nearest=float(near))
        near = (T[j] if thrust is not None else trims[j].controls["throttle"])
        raise TrimError(f"{what} is below the minimum drag of steady flight: the least thrust that trims is "
                        f"{near:.4g}{' N' if thrust is not None else ''} at {speeds[j]:.2f} m/s (minimum-drag speed)",
                        constraint="thrust", nearest=float(near))
    return ConstantThrustTrim(fast=fast, slow=slow, thrust=thrust, throttle=throttle, speeds=speeds,
                              required_thrust=T, drag=D)


# -- largest trimmable sideslip (Grant's thesis, sec. 3.3.2.3, Fig. 3-27) ---------------------------
@dataclass(frozen=True)
class SideslipLimit:
    """The largest steady sideslip with every control within ``limit``: the angle, the
    control that saturates (or 'search bound'), and the trim at that angle."""

    beta: float
    saturating: str
    trim: TrimResult | None
    limit: float | None

    def to_dict(self) -> dict:
        return {"beta_deg": float(np.degrees(self.beta)), "saturating": self.saturating,
                "limit_deg": None if self.limit is None else float(np.degrees(self.limit)),
                "trim": self.trim.to_dict() if self.trim else None}


def max_sideslip(aircraft: Aircraft, speed: float, altitude: float, *, limit: float | None = np.radians(15.0),
                 direction: int = 1, step: float = np.radians(2.0), tol: float = np.radians(0.01),
                 beta_max: float = np.radians(45.0), env: Environment = Environment(),
                 config: Mapping[str, float] | None = None) -> SideslipLimit:
    """Largest steady-heading sideslip at ``speed``, ``altitude`` with every surface within
    +/- ``limit`` [rad] (None: the aircraft's own limits), Grant's thesis, Fig. 3-27.

    Continuation in beta (steps of ``step``, each trim warm-started from the last), then a
    bisection to ``tol`` between the last trimmable and the first untrimmable angle.  The
    saturating control is the one closest to its limit at the largest angle.
    """
    if direction not in (1, -1):
        raise InputError(field="direction", value=direction, expected="+1 or -1")
    bounds = _bounds(aircraft, limit)
    state = {"x0": None, "tr": None}

    def attempt(beta):
        try:
            tr = trim(aircraft, speed, altitude, sideslip=direction * beta, env=env, x0=state["x0"],
                      control_limits=limit, diagnose=False, max_nfev=40, config=config)
        except TrimError:
            return None
        return tr

    last = attempt(0.0)
    if last is None:
        raise TrimError(f"no wings-level trim at {speed:.2f} m/s, {altitude:.0f} m with the controls within "
                        f"the limits: the sideslip search needs a trimmable start", constraint="equilibrium")
    state["x0"] = last.initial_guess()
    b_ok, b_bad = 0.0, None
    b = step
    while b <= beta_max + 1e-12:
        tr = attempt(b)
        if tr is None:
            b_bad = b
            break
        last, b_ok = tr, b
        state["x0"] = tr.initial_guess()
        b += step
    if b_bad is None:
        return SideslipLimit(beta=direction * b_ok, saturating="search bound", trim=last, limit=limit)
    while b_bad - b_ok > tol:
        m = 0.5 * (b_ok + b_bad)
        tr = attempt(m)
        if tr is None:
            b_bad = m
        else:
            last, b_ok = tr, m
            state["x0"] = tr.initial_guess()
    ratios = {}
    for c, v in last.controls.items():
        lo, hi = bounds[c]
        ratios[c] = (v - lo) / (hi - lo) if hi > lo else 0.5
    # closeness to either limit: 0 at a limit
    sat = min(ratios, key=lambda c: min(ratios[c], 1 - ratios[c]))
    if min(ratios[sat], 1 - ratios[sat]) > 0.01:
        sat = "bank angle" if abs(last.phi) > np.radians(59) else "equilibrium"
    return SideslipLimit(beta=direction * b_ok, saturating=sat, trim=last, limit=limit)
