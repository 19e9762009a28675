"""The trim equations of one steady flight condition, and their solution.

:func:`trim_problem` sets up the unknowns (the angle of attack; the sideslip, bank or turn
rate the condition leaves free; the solved controls; a glider's flight-path angle) with
their bounds and first guesses, and the residual: the body accelerations u_dot, w_dot,
q_dot (with v_dot, p_dot, r_dot when the aircraft has roll and yaw controls) and, in a
turn, the lateral load factor times g.  The Jacobian is a batched central difference, one
vectorised call of the right-hand side per iteration.  :func:`solve` runs damped Newton
iterations and, where they do not converge cleanly, scipy's bounded least squares; a solve
that fails raises :class:`Infeasible` naming what is at its limit, one that converges gives
a :class:`~flightdyn.analysis.trim.TrimResult`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ...aircraft import Aircraft
from ...dynamics import Environment, evaluate, evaluate_points, input_arrays
from ...errors import InputError, TrimError
from .kinematics import assemble_state
from .result import TrimResult
from .stall import _stall_alpha

#: the controls that trim each axis, in order of preference
ROLES = {
    "pitch": ("elevator", "stabilizer", "elevon_sym"),
    "roll": ("aileron",),
    "yaw": ("rudder",),
    "thrust": ("throttle",),
}
RESIDUAL_TOL = 1e-6  # m/s^2 and rad/s^2: largest acceptable trim acceleration
BANK_MAX = np.radians(89.0)
_NEWTON_TOL = 1e-12  # Newton's convergence: every residual below this
_AT_BOUND = 1e-9  # an unknown this close to a bound is at it


class Infeasible(Exception):
    """A solve that did not balance the forces: the message, the constraint it names (a
    control at its limit, 'alpha', 'stall' or 'equilibrium'), the controls at their limits,
    whether alpha ended at its search bound, and the alpha it ended at."""

    def __init__(self, message, constraint, at_limit, alpha_bound, alpha=float("nan")):
        super().__init__(message)
        self.constraint, self.at_limit, self.alpha_bound, self.alpha = constraint, at_limit, alpha_bound, alpha


def _find_control(ac: Aircraft, role: str) -> str | None:
    """The aircraft's control for ``role`` (ROLES), or None."""
    for name in ROLES[role]:
        if name in ac.controls:
            return name
    return None


def _thrust_control(ac: Aircraft) -> str | None:
    """The throttle the trim solves for: the aircraft's throttle when it has an engine (every
    engine's thrust scales with it), else None."""
    thr = _find_control(ac, "thrust")
    return thr if ac.propulsion else None


def _idle_throttle(ac: Aircraft) -> str | None:
    """A throttle control of an aircraft without engines (it drives no thrust), or None."""
    return None if ac.propulsion else _find_control(ac, "thrust")


def _has_lateral_controls(ac: Aircraft) -> bool:
    """Whether the aircraft has both a roll and a yaw control (then the trim is six-axis)."""
    return _find_control(ac, "roll") is not None and _find_control(ac, "yaw") is not None


def solved_controls(ac: Aircraft) -> tuple[str, ...]:
    """The controls a trim solves for.

    Parameters
    ----------
    ac : Aircraft
        The aircraft.

    Returns
    -------
    tuple of str
        The pitch control and the throttle, with the roll and yaw controls when the aircraft
        has both; every other control is held (``trim(controls=)``).  A throttle that drives
        no engine (an aircraft without propulsion) is held, not solved for.

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> solved_controls(load_aircraft("navion"))
    ('elevator', 'aileron', 'rudder', 'throttle')
    """
    pitch, roll, yaw = (_find_control(ac, r) for r in ("pitch", "roll", "yaw"))
    thr = _thrust_control(ac)
    lateral = roll is not None and yaw is not None
    return tuple(c for c in ((pitch, roll, yaw, thr) if lateral else (pitch, thr)) if c is not None)


def control_bounds(ac: Aircraft, control_limits) -> dict[str, tuple[float, float]]:
    """Each control's (min, max): its own limits, intersected with ``control_limits`` (a
    number, +/- that for every surface, or ``{name: (min, max)}``; None: the aircraft's)."""
    out = {n: (s.min, s.max) for n, s in ac.controls.items()}
    if control_limits is None:
        return out
    if np.isscalar(control_limits):
        lim = abs(float(control_limits))
        return {n: ((max(lo, -lim), min(hi, lim)) if n != "throttle" else (lo, hi)) for n, (lo, hi) in out.items()}
    for n, (lo, hi) in dict(control_limits).items():
        if n not in out:
            raise InputError(
                field="control_limits", value=n, expected=f"a control of {ac.name}: {', '.join(ac.controls)}"
            )
        out[n] = (max(out[n][0], float(lo)), min(out[n][1], float(hi)))
        if out[n][0] > out[n][1]:
            raise InputError(
                field=f"control_limits.{n}", value=(lo, hi), expected="limits overlapping the control's range"
            )
    return out


# -- the unknowns ------------------------------------------------------------------------------------
def _check_thrust_for(ac: Aircraft, gamma, turning: bool, sideslip) -> None:
    """Refuse a level or climbing trim of an aircraft whose throttle drives no engine: with
    no thrust the only steady flight is a glide."""
    idle = _idle_throttle(ac)
    if idle is None or gamma < 0:
        return
    cond = "turn" if turning else "sideslip" if sideslip is not None else "level" if gamma == 0 else "climb"
    raise TrimError(
        f"no {cond} trim of {ac.name or 'the aircraft'}: it has no thrust (its control '{idle}' drives no "
        f"engine: the aircraft has no propulsion); without thrust the steady flight is a glide: give a "
        f"negative flight-path angle gamma (e.g. gamma=-0.05 rad, or --climb-angle '-3 deg') and the trim "
        f"solves for the glide angle of the speed",
        constraint="thrust",
    )


def _still_air_wind(env: Environment, altitude, turning: bool) -> np.ndarray:
    """The steady wind at the trim altitude; a turn is refused in wind (not an equilibrium)."""
    wind = np.asarray(env.wind(0.0, np.array([0.0, 0.0, -altitude])), float)
    if turning and np.any(wind != 0):
        raise TrimError(
            "a steady turn is not an equilibrium in a uniform wind (the wind turns in body axes); "
            "trim the turn in still air",
            constraint="wind",
        )
    return wind


def _turn_rate_of_load_factor(load_factor, gamma, speed, g):
    """psi_dot of a steady turn at load factor n normal to the path: g sqrt(n^2 - cos^2 gamma)
    / (V cos gamma)."""
    cg = np.cos(gamma)
    return g * np.sqrt(max(load_factor**2 - cg * cg, 0.0)) / (speed * cg) * np.sign(load_factor or 1.0)


def _attitude_unknowns(speed, g, bank, turn_rate, sideslip) -> dict[str, tuple[float, float, float]]:
    """(first guess, min, max) of the sideslip and of the bank or turn rate the condition
    leaves free (six-axis trim)."""
    unk: dict[str, tuple[float, float, float]] = {}
    if sideslip is None:
        unk["beta"] = (0.0, -np.pi / 4, np.pi / 4)
    if bank is not None:
        unk["psi_dot"] = (g * np.tan(bank) / speed, -5.0, 5.0)
    elif turn_rate is not None:
        unk["phi"] = (float(np.arctan(turn_rate * speed / g)), -BANK_MAX, BANK_MAX)
    elif sideslip is not None:
        unk["phi"] = (0.0, -np.pi / 3, np.pi / 3)
    return unk


def _control_unknowns(ac: Aircraft, bounds) -> dict[str, tuple[float, float, float]]:
    """(first guess, min, max) of each solved control: surfaces at 0, the throttle at 0.5,
    within the bounds."""
    unk = {}
    for c in solved_controls(ac):
        lo, hi = bounds[c]
        unk[c] = (float(np.clip(0.0 if c != "throttle" else 0.5, lo, hi)), lo, hi)
    return unk


def _warm_start(unk: dict[str, tuple[float, float, float]], x0: Mapping | None) -> None:
    """Replace the first guesses by the finite values of ``x0`` (clipped to the bounds)."""
    if x0:
        for k, v in x0.items():
            if k in unk and np.isfinite(v):
                unk[k] = (float(np.clip(v, unk[k][1], unk[k][2])), unk[k][1], unk[k][2])


# -- the equations -----------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class TrimProblem:
    """The trim equations of one steady condition: the unknowns (``names``, first guesses
    ``z0`` within ``lo``..``hi``) and the residual of :meth:`residual`."""

    aircraft: Aircraft
    speed: float
    altitude: float
    gamma: float
    env: Environment
    config: Mapping[str, float] | None
    wind: np.ndarray
    names: list[str]
    z0: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    residual_rows: list[int]  # of the state derivative: u_dot, (v_dot,) w_dot, (p_dot,) q_dot, (r_dot)
    fixed_beta: float
    fixed_phi: float
    fixed_turn_rate: float
    held: dict[str, float]  # every control's value when not solved for
    turning: bool
    glide: bool
    sideslip: float | None

    def start(self) -> np.ndarray:
        """The first guesses, strictly inside the bounds."""
        return np.clip(self.z0, self.lo + 1e-12, self.hi - 1e-12)

    def unpack(self, Z):
        """(alpha, beta, phi, psi_dot, controls, gamma) of the batch of unknowns ``Z``."""
        Z = np.atleast_2d(Z)
        gz = {n: Z[:, i] for i, n in enumerate(self.names)}
        beta = gz.get("beta", np.full(len(Z), self.fixed_beta))
        phi = gz.get("phi", np.full(len(Z), self.fixed_phi))
        psi_dot = gz.get("psi_dot", np.full(len(Z), self.fixed_turn_rate))
        ctrl = {c: gz[c] if c in gz else np.full(len(Z), v) for c, v in self.held.items()}
        return gz["alpha"], beta, phi, psi_dot, ctrl, gz.get("gamma", np.full(len(Z), self.gamma))

    def residual_batch(self, Z) -> np.ndarray:
        """The residuals of a batch of unknowns, one row each."""
        from ...engine.layout import OUT_NY

        alpha, beta, phi, psi_dot, ctrl, gam = self.unpack(Z)
        x, _ = assemble_state(self.speed, self.altitude, alpha, beta, phi, gam, psi_dot, wind_ned=self.wind)
        U, CF, CR = input_arrays(self.aircraft, (len(alpha),), ctrl, self.config, None)
        X = np.ascontiguousarray(x.reshape(-1, 13))
        XD, OUT = evaluate_points(0.0, X, U, CF, CR, self.aircraft, self.env, ctrl, self.config)
        R = XD[:, self.residual_rows]
        if self.turning:
            R = np.concatenate([R, OUT[:, OUT_NY, None] * self.env.gravity], axis=1)
        return R

    def residual(self, z) -> np.ndarray:
        """The residual at the unknowns ``z``."""
        return self.residual_batch(z[None, :])[0]

    def jacobian(self, z) -> np.ndarray:
        """d residual / d z by central differences, all columns in one batched call."""
        return self.residual_and_jacobian(z, with_residual=False)[1]

    def residual_and_jacobian(self, z, with_residual: bool = True) -> tuple[np.ndarray | None, np.ndarray]:
        """The residual at ``z`` and d residual / d z (central differences), in one batched
        call: what a Newton step tries, with the Jacobian the next step needs if it is taken."""
        h = 1e-6 * np.maximum(1.0, np.abs(z))
        n = len(z)
        Z = np.concatenate(([z[None, :]] if with_residual else []) + [z + np.diag(h), z - np.diag(h)])
        R = self.residual_batch(Z)
        R, r = (R[1:], R[0]) if with_residual else (R, None)
        return r, ((R[:n] - R[n:]) / (2 * h)[:, None]).T

    def condition(self, gamma) -> str:
        """The name of the condition: turn, sideslip, glide, level, climb or descent."""
        return (
            "turn"
            if self.turning
            else "sideslip"
            if self.sideslip is not None
            else "glide"
            if self.glide
            else "level"
            if gamma == 0
            else "climb"
            if gamma > 0
            else "descent"
        )


def trim_problem(
    ac: Aircraft,
    speed,
    altitude,
    gamma,
    bank,
    turn_rate,
    load_factor,
    sideslip,
    env,
    x0,
    bounds,
    config=None,
    controls=None,
) -> TrimProblem:
    """The trim equations of a condition; exactly one of ``bank`` / ``turn_rate`` /
    ``load_factor`` or ``sideslip`` (or none) is given.  Raises :class:`TrimError` for a
    condition the aircraft's controls or the wind rule out."""
    if _find_control(ac, "pitch") is None:
        raise TrimError(
            "the aircraft has no pitch control (elevator or stabilizer) to trim with", constraint="controls"
        )
    lateral = _has_lateral_controls(ac)
    g = env.gravity
    turning = bank is not None or turn_rate is not None or load_factor is not None
    _check_thrust_for(ac, gamma, turning, sideslip)
    wind = _still_air_wind(env, altitude, turning)
    if load_factor is not None:
        turn_rate = _turn_rate_of_load_factor(load_factor, gamma, speed, g)
    if not lateral and (turning or sideslip is not None):
        raise TrimError("a turn or a sideslip needs roll and yaw controls (aileron and rudder)", constraint="controls")
    unk: dict[str, tuple[float, float, float]] = {"alpha": (0.05, -np.pi / 4, np.pi / 4)}
    if lateral:
        unk.update(_attitude_unknowns(speed, g, bank, turn_rate, sideslip))
    unk.update(_control_unknowns(ac, bounds))
    glide = not ac.propulsion
    if glide:
        # no engine (a throttle, if any, drives nothing): the flight-path angle is not free to
        # choose, it is what the speed gives
        unk["gamma"] = (-0.1, -np.pi / 3, np.pi / 6)
    _warm_start(unk, x0)
    names = list(unk)
    held = ac.neutral_controls()  # the controls not solved for: neutral, or as given
    held.update(controls or {})
    return TrimProblem(
        aircraft=ac,
        speed=speed,
        altitude=altitude,
        gamma=gamma,
        env=env,
        config=config,
        wind=wind,
        names=names,
        z0=np.array([unk[n][0] for n in names]),
        lo=np.array([unk[n][1] for n in names]),
        hi=np.array([unk[n][2] for n in names]),
        residual_rows=[3, 4, 5, 6, 7, 8] if lateral else [3, 5, 7],
        fixed_beta=sideslip if sideslip is not None else 0.0,
        fixed_phi=bank if bank is not None else 0.0,
        fixed_turn_rate=turn_rate if turn_rate is not None else 0.0,
        held=held,
        turning=turning,
        glide=glide,
        sideslip=sideslip,
    )


# -- the solution ------------------------------------------------------------------------------------
def _newton_step(J, r):
    """The Newton step -J^-1 r, or None for a Jacobian that is not square, finite and regular."""
    if J.shape[0] != J.shape[1] or not np.all(np.isfinite(J)):
        return None
    try:
        return np.linalg.solve(J, -r)
    except np.linalg.LinAlgError:
        return None


def _damped_step(fun, z, dz, r, lo, hi, fun_jac=None):
    """(z, residual, Jacobian or None) after the longest of the steps dz, dz/2, dz/4 ... that
    stays inside the bounds and lowers the residual norm; None when even dz/2^20 does not.
    ``fun_jac`` evaluates the full step's residual together with its Jacobian (one batched
    call), which the next Newton step needs when the full step is taken, as it usually is."""
    step, n0 = 1.0, float(np.linalg.norm(r))
    while True:
        zn = z + step * dz
        if np.all(zn > lo) and np.all(zn < hi):
            rn, Jn = fun_jac(zn) if fun_jac is not None and step == 1.0 else (fun(zn), None)
            if np.all(np.isfinite(rn)) and np.linalg.norm(rn) < n0:
                return zn, rn, Jn
        step *= 0.5
        if step < 1e-6:
            return None


def _newton(fun, jac, z0, lo, hi, max_iter: int = 30, fun_jac=None):
    """Damped Newton iterations for the square trim equations, staying inside the bounds:
    the solution, or None when they do not converge cleanly (no bound touched, residual
    below 1e-12), in which case the caller runs scipy's bounded least-squares search, which
    also diagnoses an impossible trim.  Newton converges quadratically from the usual
    starting point and needs no optimisation library (a faster start of a fresh process).
    ``fun_jac(z) -> (residual, Jacobian)`` in one evaluation, optional: the residuals and
    Jacobians are the same, in about half the evaluations."""
    z = np.array(z0, dtype=float)
    r, J = fun_jac(z) if fun_jac is not None else (fun(z), None)
    if not np.all(np.isfinite(r)):
        return None
    for _ in range(max_iter):
        if np.max(np.abs(r)) < _NEWTON_TOL:
            return z
        dz = _newton_step(J if J is not None else jac(z), r)
        if dz is None:
            return None
        stepped = _damped_step(fun, z, dz, r, lo, hi, fun_jac)
        if stepped is None:
            return None
        z, r, J = stepped
    return z if np.max(np.abs(r)) < _NEWTON_TOL else None


def _least_squares(p: TrimProblem, max_nfev: int) -> np.ndarray:
    """The bounded least-squares minimum of the residual (scipy's trust-region reflective)."""
    from scipy.optimize import least_squares

    sol = least_squares(
        p.residual,
        p.start(),
        jac=p.jacobian,
        bounds=(p.lo, p.hi),
        method="trf",
        xtol=1e-14,
        ftol=1e-14,
        gtol=1e-14,
        max_nfev=max_nfev,
    )
    return sol.x


def _root(p: TrimProblem, a_stall: float | None, max_nfev: int) -> np.ndarray:
    """The unknowns that zero the residual: Newton's root when it converges before the stall
    angle ``a_stall``, else the bounded least-squares minimum (which may leave a residual)."""
    z = _newton(p.residual, p.jacobian, p.start(), p.lo, p.hi, fun_jac=p.residual_and_jacobian)
    if z is not None and a_stall is not None and z[p.names.index("alpha")] > a_stall:
        z = None  # a post-stall root: let the bounded least-squares search decide
    if z is None:
        z = _least_squares(p, max_nfev)
    return z


def _controls_at_limit(p: TrimProblem, z) -> list[str]:
    """The solved controls that ended at a bound."""
    return [
        n
        for i, n in enumerate(p.names)
        if n in p.aircraft.controls and (z[i] <= p.lo[i] + _AT_BOUND or z[i] >= p.hi[i] - _AT_BOUND)
    ]


def _alpha_at_bound(p: TrimProblem, z) -> bool:
    """Whether alpha ended at its search bound (+/-45 deg)."""
    ia = p.names.index("alpha")
    return bool(z[ia] >= p.hi[ia] - 1e-6 or z[ia] <= p.lo[ia] + 1e-6)


def _limits_reached(p: TrimProblem, z, at_limit: list[str], alpha_bound: bool) -> list[str]:
    """'elevator at its min limit (-15 deg)', 'bank angle at the search bound', ...: what
    ended at a limit."""
    parts = []
    for n in at_limit:
        i = p.names.index(n)
        side = "max" if z[i] >= p.hi[i] - _AT_BOUND else "min"
        val, unit = (z[i], "") if n == "throttle" else (np.degrees(z[i]), " deg")
        parts.append(f"{n} at its {side} limit ({val:.3g}{unit})")
    if alpha_bound:
        parts.append("angle of attack at the search bound")
    for n in ("phi", "psi_dot", "beta"):
        if n in p.names:
            i = p.names.index(n)
            if z[i] <= p.lo[i] + _AT_BOUND or z[i] >= p.hi[i] - _AT_BOUND:
                parts.append(
                    {"phi": "bank angle", "psi_dot": "turn rate", "beta": "sideslip"}[n] + " at the search bound"
                )
    return parts


def _failure(p: TrimProblem, z, resid, cond: str) -> Infeasible:
    """The :class:`Infeasible` of a solve that left a residual, naming what is at its limit."""
    at_limit = _controls_at_limit(p, z)
    alpha_bound = _alpha_at_bound(p, z)
    parts = _limits_reached(p, z, at_limit, alpha_bound)
    why = "; ".join(parts) if parts else "no combination of the free variables balances the forces"
    return Infeasible(
        f"no {cond} trim at {p.speed:.2f} m/s, {p.altitude:.0f} m: {why} "
        f"(largest residual acceleration {np.max(np.abs(resid)):.3g})",
        at_limit[0] if at_limit else ("alpha" if alpha_bound else "equilibrium"),
        at_limit,
        alpha_bound,
        float(z[p.names.index("alpha")]),
    )


def _path_forces(ev, x, alpha: float, beta: float, W: float) -> tuple[float, float, float]:
    """(load factor normal to the path, drag, lift) of the evaluated trim state ``x``."""
    F = np.asarray(ev.force, float)
    vhat = x[3:6] / np.linalg.norm(x[3:6])
    f_par = float(F @ vhat)
    n_perp = float(np.sqrt(max(F @ F - f_par * f_par, 0.0)) / W)
    Fa = np.asarray(ev.aero_force, float)
    vair = np.array([np.cos(alpha) * np.cos(beta), np.sin(beta), np.sin(alpha) * np.cos(beta)])
    drag = float(-Fa @ vair)
    lift = float(Fa[0] * np.sin(alpha) - Fa[2] * np.cos(alpha))
    return n_perp, drag, lift


def _result(p: TrimProblem, z, resid, gamma, cond: str) -> TrimResult:
    """The :class:`TrimResult` of the converged unknowns ``z``."""
    from ...mass import state_of

    alpha, beta, phi, psi_dot, ctrl, _ = p.unpack(z)
    ac, env = p.aircraft, p.env
    x, theta = assemble_state(p.speed, p.altitude, alpha, beta, phi, gamma, psi_dot, wind_ned=p.wind)
    controls = {c: float(v[0]) for c, v in ctrl.items()}
    ev = evaluate(0.0, x[0], controls, ac, env, config=p.config)
    W = state_of(ac.mass, 0.0, p.config).mass * env.gravity
    a, b = float(alpha[0]), float(beta[0])
    n_perp, drag, lift = _path_forces(ev, x[0], a, b, W)
    return TrimResult(
        state=x[0],
        controls=controls,
        speed=float(p.speed),
        altitude=float(p.altitude),
        alpha=a,
        beta=b,
        phi=float(phi[0]),
        theta=float(theta[0]),
        psi=0.0,
        gamma=float(gamma),
        turn_rate=float(psi_dot[0]),
        thrust=float(ev.thrust),
        nz=float(ev.nz),
        residual=resid,
        condition=cond,
        environment=env,
        load_factor=n_perp,
        drag=drag,
        lift=lift,
        climb_rate=float(-ev.xdot[2]),
        weight=float(W),
        config=dict(p.config or {}),
    )


def solve(
    ac: Aircraft,
    speed,
    altitude,
    gamma,
    bank,
    turn_rate,
    load_factor,
    sideslip,
    env,
    x0,
    bounds,
    max_nfev=100,
    config=None,
    controls=None,
) -> TrimResult:
    """One trim solve of the condition (see :func:`trim_problem`), without the search for
    the nearest achievable value.  Raises :class:`Infeasible` when the forces do not
    balance within :data:`RESIDUAL_TOL` or the only equilibrium is beyond the stall angle,
    :class:`TrimError` for a condition ruled out before solving."""
    p = trim_problem(
        ac, speed, altitude, gamma, bank, turn_rate, load_factor, sideslip, env, x0, bounds, config, controls
    )
    a_stall = _stall_alpha(ac, speed, env.density(altitude), config)
    z = _root(p, a_stall, max_nfev)
    resid = p.residual(z)
    gam = p.unpack(z)[5]
    gamma = float(gam[0]) if p.glide else gamma
    cond = p.condition(gamma)
    if not np.all(np.isfinite(resid)) or np.max(np.abs(resid)) > RESIDUAL_TOL:
        raise _failure(p, z, resid, cond)
    a = float(z[p.names.index("alpha")])
    # stall: a solution beyond the angle of maximum lift is a post-stall equilibrium, not a trim
    if a_stall is not None and a > a_stall + 1e-6:
        raise Infeasible(
            f"no {cond} trim at {speed:.2f} m/s, {altitude:.0f} m before the stall: the only "
            f"equilibrium found is post-stall (alpha {np.degrees(a):.1f} deg > stall angle "
            f"{np.degrees(a_stall):.1f} deg)",
            "stall",
            [],
            True,
            a,
        )
    return _result(p, z, resid, gamma, cond)
