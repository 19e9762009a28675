"""What a trim that cannot exist is limited by, and the nearest achievable condition.

A failed solve (:class:`~flightdyn.analysis.trim.solver.Infeasible`) becomes a
:class:`~flightdyn.errors.TrimError` that names the violated constraint (the stall, a
control limit, the equilibrium) and the nearest achievable value of what was asked: the
bank, turn rate, load factor, sideslip or flight-path angle when the condition has one,
else the airspeed.  That value is found by bisection between the request and a trimmable
condition.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from ...aircraft import Aircraft
from ...dynamics import Environment
from ...errors import TrimError
from .solver import Infeasible, solve
from .stall import _clmax_text, _stall_alpha, stall_speed

#: each condition variable's name, unit and conversion in the messages
_LABELS: dict[str, tuple[str, str, Callable[[float], float]]] = {
    "bank": ("bank", "deg", np.degrees),
    "turn_rate": ("turn rate", "deg/s", np.degrees),
    "load_factor": ("load factor", "", float),
    "sideslip": ("sideslip", "deg", np.degrees),
    "gamma": ("flight-path angle", "deg", np.degrees),
}


def feasible(ac: Aircraft, speed, altitude, args: dict, env: Environment, bounds):
    """The trim of the condition ``args`` at ``speed`` (a cold start, at most 40 evaluations
    of the least-squares search), or None when it does not exist."""
    try:
        return solve(
            ac,
            speed,
            altitude,
            args["gamma"],
            args["bank"],
            args["turn_rate"],
            args["load_factor"],
            args["sideslip"],
            env,
            None,
            bounds,
            max_nfev=40,
            config=args["config"],
            controls=args.get("controls"),
        )
    except (Infeasible, TrimError):
        return None


def bisect(ok_value, bad_value, is_ok: Callable[[float], bool], rel_tol=1e-3, n_max=30):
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


def _varied_variable(args: dict) -> str | None:
    """The condition variable to move towards a trimmable value: the turn or sideslip the
    condition gives, or a non-zero flight-path angle; None: vary the speed."""
    vary = next((k for k in ("bank", "turn_rate", "load_factor", "sideslip") if args[k] is not None), None)
    if vary is None and args["gamma"] != 0.0:
        vary = "gamma"
    return vary


def _required_load_factor(args: dict, speed, g) -> float:
    """The load factor the condition needs, normal to the path (times cos(gamma) unless the
    load factor itself is given): the one of the stall speed it is compared with."""
    n_req = 1.0
    if args["bank"] is not None:
        n_req = 1.0 / np.cos(args["bank"])
    elif args["load_factor"] is not None:
        n_req = args["load_factor"]
    elif args["turn_rate"] is not None:
        n_req = float(np.sqrt(1 + (speed * args["turn_rate"] / g) ** 2))
    if args.get("load_factor") is None:  # a given load factor is already normal to the path
        n_req *= np.cos(args["gamma"])
    return n_req


def _condition_name(ac: Aircraft, args: dict) -> str:
    """turn, sideslip, glide, level, climb or descent, from the condition asked."""
    return (
        "turn"
        if any(args[k] is not None for k in ("bank", "turn_rate", "load_factor"))
        else "sideslip"
        if args["sideslip"] is not None
        else "glide"
        if not ac.propulsion
        else "level"
        if args["gamma"] == 0
        else "climb"
        if args["gamma"] > 0
        else "descent"
    )


def _nearest_condition(
    ac, speed, altitude, args, env, bounds, exc: Infeasible, vary: str, stalled: bool
) -> TrimError | None:
    """The error naming the nearest achievable value of ``vary`` at this speed, or None when
    not even its neutral value (wings level, straight, n = 1) trims."""
    msg = str(exc)
    neutral_val = 1.0 if vary == "load_factor" else 0.0

    def ok(val):
        a = dict(args)
        a[vary] = val
        return feasible(ac, speed, altitude, a, env, bounds) is not None

    if not ok(neutral_val):
        return None
    near = bisect(neutral_val, args[vary], ok)
    label = _LABELS[vary]
    why = "the stall (maximum lift)" if stalled else (exc.constraint if exc.at_limit else "the equilibrium")
    return TrimError(
        f"{msg}; limited by {why}; nearest achievable {label[0]} at {speed:.2f} m/s: "
        f"{label[2](near):.3g} {label[1]}".rstrip(),
        constraint="stall speed" if stalled else exc.constraint,
        nearest=float(near),
    )


def _trimmable_speed(ac, speed, altitude, args, env, bounds, v_s, stalled, going_up):
    """(a trimmable speed near ``speed``, the closest untrimmable one on the way, the
    direction of the search): up from a stall or a low-speed control limit, down from a
    power or control limit at high speed (then up, if nothing below trims).  The first is
    None when none of the candidates trims."""
    ref = None
    start = max(speed, 0.98 * v_s) if stalled else speed
    cands = (
        [start * f for f in (1.0, 1.02, 1.05, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0, 2.5, 3.0)]
        if going_up
        else [speed * f for f in (0.98, 0.95, 0.9, 0.8, 0.7, 0.6, 0.5)] + [1.5 * v_s, 1.2 * v_s]
    )
    bad = speed
    for v in cands:
        if v > 0 and v != speed and feasible(ac, v, altitude, args, env, bounds) is not None:
            ref = v
            break
        if going_up and v > bad:
            bad = v
    if ref is None and not going_up:
        for v in [speed * f for f in (1.1, 1.3, 1.6, 2.0)]:
            if feasible(ac, v, altitude, args, env, bounds) is not None:
                ref, going_up = v, True
                break
    return ref, bad, going_up


def _nearest_speed(
    ac, speed, altitude, args, env, bounds, exc: Infeasible, stalled: bool, v_s, clmax, n_req
) -> TrimError:
    """The error naming the nearest trimmable airspeed (or that none was found)."""
    msg = str(exc)
    going_up = stalled or (
        exc.at_limit
        and any((c in ac.controls and c != "throttle" and bounds[c][0] == ac.controls[c].min) for c in exc.at_limit)
        and speed < 1.3 * v_s
    )
    ref, bad, going_up = _trimmable_speed(ac, speed, altitude, args, env, bounds, v_s, stalled, going_up)
    if ref is None:
        return TrimError(
            f"{msg}; no trimmable speed found near {speed:.2f} m/s "
            f"(estimated stall speed {v_s:.2f} m/s, {_clmax_text(ac, clmax)})",
            constraint=exc.constraint,
        )
    near = bisect(ref, bad, lambda v: feasible(ac, v, altitude, args, env, bounds) is not None)
    if stalled and near > speed:
        return TrimError(
            f"no {_condition_name(ac, args)} trim at {speed:.2f} m/s, {altitude:.0f} m: "
            f"below the stall speed ({v_s:.2f} m/s with {_clmax_text(ac, clmax)} at load factor {n_req:.2f}); "
            f"nearest achievable speed {near:.2f} m/s",
            constraint="stall speed",
            nearest=float(near),
        )
    side = "minimum" if near > speed else "maximum"
    return TrimError(
        f"{msg}; {side} trimmable speed under this constraint: {near:.2f} m/s",
        constraint=exc.constraint,
        nearest=float(near),
    )


def explain(ac: Aircraft, speed, altitude, args: dict, env: Environment, bounds, exc: Infeasible) -> TrimError:
    """Turn a failed solve into an error that names the constraint and the nearest value.

    Parameters
    ----------
    ac : Aircraft
        The aircraft.
    speed, altitude : float
        The condition's airspeed [m/s] and altitude [m].
    args : dict
        The condition: ``gamma``, ``bank``, ``turn_rate``, ``load_factor``, ``sideslip``,
        ``config`` and the held ``controls``, as :func:`~flightdyn.analysis.trim.trim` got them.
    env : Environment
        The environment.
    bounds : dict
        Each control's (min, max).
    exc : Infeasible
        The failed solve.

    Returns
    -------
    TrimError
        Naming the constraint ('stall speed' when the stall limits it) with ``nearest``, the
        nearest achievable value of the condition variable, or of the airspeed.
    """
    vary = _varied_variable(args)
    n_req = _required_load_factor(args, speed, env.gravity)
    v_s, clmax = stall_speed(ac, altitude, n_req, env, args.get("config"))
    a_stall = _stall_alpha(ac, speed, env.density(altitude), args.get("config"))
    near_stall_alpha = a_stall is not None and np.isfinite(exc.alpha) and exc.alpha > a_stall - np.radians(1.0)
    stalled = exc.alpha_bound or exc.constraint == "stall" or speed < v_s or (near_stall_alpha and not exc.at_limit)
    if vary is not None:
        err = _nearest_condition(ac, speed, altitude, args, env, bounds, exc, vary, stalled)
        if err is not None:
            return err
    return _nearest_speed(ac, speed, altitude, args, env, bounds, exc, stalled, v_s, clmax, n_req)
