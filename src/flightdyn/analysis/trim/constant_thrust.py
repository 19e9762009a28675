"""Trim at a given thrust or throttle: where the drag-velocity curve meets the thrust line.

Grant's thesis (D. T. Grant, *Modeling and Dynamic Analysis of a Multi-Joint Morphing
Aircraft*, M.S. thesis, University of Florida, 2009), sec. 3.4, Figs. 3-29 and 3-38: the
required thrust is sampled over airspeed (:func:`required_thrust_curve`, the throttle free),
each crossing with the thrust line is refined by Brent's method, and the result holds the
fast (front-side) and the slow (back-side) branch where they exist
(:func:`trim_constant_thrust`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ...aircraft import Aircraft
from ...dynamics import Environment
from ...errors import InputError, TrimError
from .result import TrimResult
from .stall import stall_speed
from .steady import trim


@dataclass(frozen=True)
class ConstantThrustTrim:
    """Trims at a given thrust (or throttle), and the drag-velocity curve they lie on.

    Attributes
    ----------
    fast, slow : TrimResult or None
        The fast (front-side, dT/dV > 0) and slow (back-side) branch, where it exists.
    thrust, throttle : float or None
        The input: a thrust [N] or a throttle fraction (the other None).
    speeds : ndarray
        The sampled airspeeds [m/s].
    required_thrust, drag : ndarray
        The thrust and drag [N] of the trim at each sampled speed, NaN where it does not trim.
    """

    fast: TrimResult | None
    slow: TrimResult | None
    thrust: float | None
    throttle: float | None
    speeds: np.ndarray
    required_thrust: np.ndarray
    drag: np.ndarray

    @property
    def solutions(self) -> list[TrimResult]:
        """The branches found, slow first."""
        return [t for t in (self.slow, self.fast) if t is not None]

    def to_dict(self) -> dict:
        """The trims and the curve as a JSON-ready dictionary.

        Returns
        -------
        dict
            ``thrust`` is always a number [N]: the given thrust, or for a throttle trim the
            thrust at the fast-branch trim (the slow one when only that exists; a
            propeller's thrust at fixed throttle varies with speed, so each branch also
            carries its own); ``thrust_source`` says which.  ``fast`` and ``slow`` are
            :meth:`TrimResult.to_dict` or None; the ``curve`` holds only the sampled speeds
            that trim (no nulls).
        """
        if self.thrust is not None:
            thrust, source = float(self.thrust), "given"
        else:
            tr, source = (self.fast, "fast trim") if self.fast is not None else (self.slow, "slow trim")
            thrust = float(tr.thrust)
        ok = np.isfinite(self.required_thrust) & np.isfinite(self.drag)
        return {
            "thrust": thrust,
            "thrust_source": source,
            "throttle": self.throttle,
            "fast": self.fast.to_dict() if self.fast else None,
            "slow": self.slow.to_dict() if self.slow else None,
            "curve": {
                "speed": self.speeds[ok].tolist(),
                "required_thrust": self.required_thrust[ok].tolist(),
                "drag": self.drag[ok].tolist(),
            },
        }


def required_thrust_curve(
    aircraft: Aircraft,
    altitude: float,
    speeds,
    *,
    gamma: float = 0.0,
    bank: float | None = None,
    env: Environment = Environment(),
    config: Mapping[str, float] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list]:
    """Trim at each of ``speeds``: the required thrust and the drag against airspeed.

    The throttle is free within its limits; each trim is warm-started from the last.
    Sampling stops after two failures in a row that follow a trimmed speed (past full
    throttle, the top speed).

    Parameters
    ----------
    aircraft : Aircraft
        The aircraft.
    altitude : float
        Altitude [m].
    speeds : array_like
        Airspeeds [m/s], increasing.
    gamma : float
        Flight-path angle [rad].
    bank : float, optional
        Bank angle of a coordinated turn [rad].
    env : Environment
        The environment.
    config : mapping, optional
        Configuration (morphing) variables, held fixed.

    Returns
    -------
    speeds : ndarray
        The speeds sampled: ``speeds``, or its first part up to the last trimmed speed when
        sampling stopped at the top speed.
    required_thrust, drag : ndarray
        Thrust and drag [N] at each, NaN where no trim.
    trims : list
        The :class:`TrimResult` at each, None where no trim.

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> v, T, D, _ = required_thrust_curve(load_aircraft("navion"), 1000.0, [40.0, 50.0])
    >>> bool(T[0] < T[1])                   # the front side: thrust rises with speed
    True
    """
    speeds = np.asarray(speeds, float)
    T = np.full(len(speeds), np.nan)
    D = np.full(len(speeds), np.nan)
    trims: list[TrimResult | None] = [None] * len(speeds)
    guess = None
    fails_after_ok = 0
    last_ok = -1
    for i, v in enumerate(speeds):
        if fails_after_ok >= 2:  # past the top speed (full throttle): stop sampling
            n = last_ok + 1
            return speeds[:n], T[:n], D[:n], trims[:n]
        try:
            tr = trim(
                aircraft,
                float(v),
                altitude,
                gamma=gamma,
                bank=bank,
                env=env,
                x0=guess,
                diagnose=False,
                max_nfev=40,
                config=config,
            )
        except TrimError:
            fails_after_ok += guess is not None
            continue
        fails_after_ok = 0
        last_ok = i
        trims[i] = tr
        T[i], D[i] = tr.thrust, tr.drag
        guess = tr.initial_guess()
    return speeds, T, D, trims


def _check_thrust_or_throttle(aircraft: Aircraft, thrust, throttle) -> None:
    """Exactly one of a positive finite thrust and a throttle within its limits."""
    if (thrust is None) == (throttle is None):
        raise TrimError("give exactly one of thrust or throttle for a constant-thrust trim", constraint="condition")
    if thrust is not None and not (np.isfinite(thrust) and thrust > 0):
        raise InputError(field="thrust", value=thrust, expected="a positive thrust in N")
    if throttle is not None:
        spec = aircraft.controls.get("throttle")
        if spec is None:
            raise TrimError("the aircraft has no throttle", constraint="controls")
        if not spec.min <= throttle <= spec.max:
            raise TrimError(
                f"throttle {throttle:g} is outside its limits [{spec.min:g}, {spec.max:g}]",
                constraint="throttle",
                nearest=float(np.clip(throttle, spec.min, spec.max)),
            )


def _branch(speeds, excess, ok, tr: TrimResult) -> str | None:
    """'fast' or 'slow': the sign of the slope of the required thrust (or throttle) at the
    crossing, from the crossing's nearest sampled speed and its trimmed neighbours (None
    for a slope that is not a number)."""
    k = int(np.argmin(np.abs(speeds - tr.speed)))
    kk = [j for j in (k - 1, k + 1) if 0 <= j < len(speeds) and ok[j]]
    dT = np.polyfit(speeds[[k] + kk], excess[[k] + kk], 1)[0] if kk else 1.0
    return "fast" if dT >= 0 else "slow" if dT < 0 else None


def _least_thrust_speed(aircraft, altitude, speeds, ok, j, *, gamma, bank, env, config) -> str | None:
    """What the sampled speed ``speeds[j]`` of the least required thrust is: None for the
    minimum-drag speed (trimmed speeds on both sides need more), else a text naming it the
    lowest (or highest) trimmable speed, with what stops the trim at the next sampled speed
    (a control at its limit, the stall, no equilibrium) or the end of the sampled range."""
    below = j > 0 and bool(ok[j - 1])
    above = j + 1 < len(speeds) and bool(ok[j + 1])
    if below and above:
        return None
    if below == above:
        return "the only sampled speed that trims, not necessarily the minimum-drag speed"
    edge, k = ("lowest", j - 1) if above else ("highest", j + 1)
    if not 0 <= k < len(speeds):
        return f"the {edge} speed sampled, not necessarily the minimum-drag speed"
    try:
        trim(
            aircraft,
            float(speeds[k]),
            altitude,
            gamma=gamma,
            bank=bank,
            env=env,
            diagnose=False,
            max_nfev=40,
            config=config,
        )
    except TrimError as exc:
        c = exc.constraint
        reason = (
            "the wing stalls"
            if c in ("alpha", "stall")
            else f"the {c} reaches its limit"
            if c in aircraft.controls
            else "the forces do not balance"
        )
        return f"the {edge} trimmable speed, not the minimum-drag speed (at {speeds[k]:.2f} m/s {reason})"
    return f"the {edge} trimmable speed sampled, not necessarily the minimum-drag speed"


def _heads_away(excess, ok, k: int, step: int) -> bool:
    """Whether the sampled curve at its end sample ``k`` runs away from the thrust line
    outward (in the direction ``step``): the excess there is not zero and grows in size
    from the trimmed sample inside it.  A crossing beyond that end would need an
    extremum between the end and the speed that does not trim, the same as between any
    two samples, so that end is not searched (the usual top speed of a thrust within the
    curve; searching it costs some 30 trims)."""
    inner = k - step
    if excess[k] == 0.0 or not 0 <= inner < len(excess) or not ok[inner]:
        return False
    return bool(np.sign(excess[k] - excess[inner]) == np.sign(excess[k]))


def _hidden_crossings(grid, speeds, excess, ok, trims, trim_at, value_of, crossing, scale) -> list:
    """Crossings of the thrust line that the sampled curve does not show by a change of sign:
    two either side of a sampled extremum (a thrust just above the minimum drag, whose two
    trims lie between the samples next to the minimum-drag speed) and one between an end
    of the trimmable speeds and the sample next to it that does not trim (a thrust just
    below full throttle's, trimmed between the last sampled speed and the top speed; full
    throttle itself at the top speed).  ``trim_at(v)`` is the trim at v, ``value_of`` its
    excess over the thrust line, ``crossing(a, b, start, fa, fb)`` the trim where that is
    zero in [a, b] (fa, fb its values there), ``scale`` the size of the given thrust or
    throttle.  A search that meets a speed that does not trim finds nothing.  Returns the
    (trim, branch) pairs and the trims at the ends found."""
    from scipy.optimize import minimize_scalar

    out = []
    ends = []
    idx = np.flatnonzero(ok)
    # an extremum of the excess at a sampled speed, of the sign of its neighbours
    for j in idx:
        if j == 0 or j + 1 >= len(speeds) or not (ok[j - 1] and ok[j + 1]):
            continue
        e0, e1, e2 = excess[j - 1], excess[j], excess[j + 1]
        s = np.sign(e1)
        if s == 0 or np.sign(e0) != s or np.sign(e2) != s or not (s * e1 < s * e0 and s * e1 < s * e2):
            continue
        try:
            trim_at(speeds[j])  # the warm start
            res = minimize_scalar(
                lambda v: s * value_of(trim_at(v)),
                bounds=(speeds[j - 1], speeds[j + 1]),
                method="bounded",
                options={"xatol": 1e-9 * speeds[j]},
            )
            if res.fun < 0:  # the extremum is across the thrust line: a crossing on each side
                first, second = ("slow", "fast") if s > 0 else ("fast", "slow")
                pair = [(crossing(speeds[j - 1], res.x, trims[j - 1], e0, s * res.fun), first)]
                pair.append((crossing(res.x, speeds[j + 1], trims[j + 1], s * res.fun, e2), second))
                out += pair
        except TrimError:
            pass
    # the ends of the trimmable speeds, where the next sample does not trim
    for k, step in ((idx[0], -1), (idx[-1], 1)):
        n = k + step
        if not 0 <= n < len(grid) or (n < len(speeds) and ok[n]):
            continue
        if _heads_away(excess, ok, k, step):
            continue
        a, b, edge = grid[k], grid[n], trims[k]
        try:
            trim_at(a)  # the warm start
        except TrimError:
            continue
        for _ in range(60):  # bisection for the trimmable speed nearest the sample that is not
            if abs(b - a) <= 1e-9 * abs(a):
                break
            m = 0.5 * (a + b)
            try:
                edge = trim_at(m)
            except TrimError:
                b = m
                continue
            a = m
        ends.append(edge)
        value = value_of(edge)
        rising = (value > excess[k]) == (step > 0)
        if np.sign(value) != np.sign(excess[k]) and value != 0.0:
            lo_v, hi_v, f_lo, f_hi = (a, grid[k], value, excess[k]) if step < 0 else (grid[k], a, excess[k], value)
            try:
                out.append((crossing(lo_v, hi_v, trims[k], f_lo, f_hi), "fast" if rising else "slow"))
            except TrimError:
                pass
        elif abs(value) <= 1e-7 * scale:  # the end itself: the thrust line meets the curve at its limit
            out.append((edge, "fast" if rising else "slow"))
    return out, ends


def _no_crossing(
    aircraft, altitude, thrust, throttle, speeds, T, trims, excess, ok, *, gamma, bank, env, config, ends=()
) -> TrimError:
    """The error of a thrust (throttle) that meets the curve nowhere: above the requirement
    at every trimmable speed (the sampled ones and the ``ends`` of the trimmable range), or
    below its least value (nearest achievable: that value)."""
    what = f"thrust {thrust:.4g} N" if thrust is not None else f"throttle {throttle:g}"
    if np.nanmax(excess[ok]) < 0:
        jm = int(np.nanargmax(np.where(ok, excess, -np.inf)))
        need = [(T[jm] if thrust is not None else trims[jm].controls["throttle"], speeds[jm])]
        need += [(tr.thrust if thrust is not None else tr.controls["throttle"], tr.speed) for tr in ends]
        near, v_near = max(need)
        top = max([speeds[ok][-1]] + [tr.speed for tr in ends])
        return TrimError(
            f"{what} exceeds what level flight needs at every trimmable speed up to "
            f"{top:.2f} m/s; the largest requirement is {near:.4g} at "
            f"{v_near:.2f} m/s (the aircraft would accelerate or climb)",
            constraint="thrust",
            nearest=float(near),
        )
    j = int(np.nanargmin(np.where(ok, excess, np.inf)))
    near = T[j] if thrust is not None else trims[j].controls["throttle"]
    least = f"{near:.4g}{' N' if thrust is not None else ''} at {speeds[j]:.2f} m/s"
    where = _least_thrust_speed(aircraft, altitude, speeds, ok, j, gamma=gamma, bank=bank, env=env, config=config)
    if where is None:
        return TrimError(
            f"{what} is below the minimum drag of steady flight: the least thrust that trims is "
            f"{least} (minimum-drag speed)",
            constraint="thrust",
            nearest=float(near),
        )
    return TrimError(
        f"{what} is below the least thrust that trims, {least}: {where}", constraint="thrust", nearest=float(near)
    )


def trim_constant_thrust(
    aircraft: Aircraft,
    altitude: float,
    *,
    thrust: float | None = None,
    throttle: float | None = None,
    gamma: float = 0.0,
    bank: float | None = None,
    speed_range: tuple[float, float] | None = None,
    n_grid: int = 40,
    env: Environment = Environment(),
    config: Mapping[str, float] | None = None,
) -> ConstantThrustTrim:
    """Find the airspeeds at which the aircraft trims with a given thrust or throttle.

    Where the required-thrust (drag) curve crosses the thrust line (Grant's thesis, sec.
    3.4): the curve is sampled on ``n_grid`` speeds in ``speed_range``, every crossing is
    refined by Brent's method, and the result holds the fast branch (front side,
    dT/dV > 0) and the slow branch (back side) when they exist.  Crossings between the
    samples that no change of sign shows are sought too: the sampled minimum of the
    required thrust is refined (a thrust just above the minimum drag meets the curve twice
    between two samples), and so is each end of the trimmable speeds where the next sample
    does not trim (the top speed at full throttle: a thrust above the last sample's
    requirement, or full throttle itself, trims between that sample and the top speed).

    Parameters
    ----------
    aircraft : Aircraft
        The aircraft.
    altitude : float
        Altitude [m].
    thrust : float, optional
        The thrust [N]; give this or ``throttle``.
    throttle : float, optional
        The throttle fraction, within its limits.
    gamma : float
        Flight-path angle [rad].
    bank : float, optional
        Bank angle of a coordinated turn [rad].
    speed_range : (float, float), optional
        The sampled airspeeds [m/s] (default 1.01 V_stall to 6 V_stall).
    n_grid : int
        Number of sampled speeds (geometric spacing).
    env : Environment
        The environment.
    config : mapping, optional
        Configuration (morphing) variables, held fixed.

    Returns
    -------
    ConstantThrustTrim
        The branches found and the sampled curve.

    Raises
    ------
    TrimError
        ``constraint='thrust'`` when the thrust is below the least required thrust of the
        trimmable speeds (``nearest``: that least value; the message says whether its speed
        is the minimum-drag speed or the lowest trimmable one, and what stops the trim
        below it: a control limit such as the elevator's, or the stall) or above the
        requirement at every trimmable speed (``nearest``: the requirement at the top
        speed).

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> res = trim_constant_thrust(load_aircraft("navion"), 1000.0, thrust=1800.0, n_grid=12)
    >>> res.slow.speed < res.fast.speed
    True
    """
    _check_thrust_or_throttle(aircraft, thrust, throttle)
    n_req = 1.0 / np.cos(bank) if bank is not None else 1.0
    v_s, _ = stall_speed(aircraft, altitude, n_req * np.cos(gamma), env, config)
    lo, hi = speed_range if speed_range is not None else (1.01 * v_s, 6.0 * v_s)
    grid = np.geomspace(lo, hi, n_grid)
    speeds, T, D, trims = required_thrust_curve(
        aircraft, altitude, grid, gamma=gamma, bank=bank, env=env, config=config
    )
    if thrust is not None:
        excess = T - thrust
        value_of = lambda tr: tr.thrust - thrust  # noqa: E731
    else:
        excess = np.array([t.controls.get("throttle", np.nan) - throttle if t is not None else np.nan for t in trims])
        value_of = lambda tr: tr.controls["throttle"] - throttle  # noqa: E731
    ok = np.isfinite(excess)
    if not np.any(ok):
        raise TrimError(
            f"no trimmable speed between {lo:.2f} and {hi:.2f} m/s at {altitude:.0f} m", constraint="equilibrium"
        )
    from scipy.optimize import brentq

    found: list[tuple[TrimResult, str | None]] = []  # each crossing, and its branch where known
    guesses: dict[str, dict] = {}

    def trim_at(v):
        tr = trim(
            aircraft,
            float(v),
            altitude,
            gamma=gamma,
            bank=bank,
            env=env,
            x0=guesses.get("x0"),
            diagnose=False,
            max_nfev=40,
            config=config,
        )
        guesses["x0"] = tr.initial_guess()
        return tr

    def f(v):
        return value_of(trim_at(v))

    def crossing(a, b, start, fa, fb):
        """The trim where the excess is zero between a and b (fa, fb: its values there,
        of opposite signs; not evaluated again, a speed at the edge of the trimmable ones
        may not trim again from another start)."""
        guesses["x0"] = start.initial_guess()
        v = brentq(lambda x: fa if x == a else fb if x == b else f(x), a, b, xtol=1e-9, rtol=1e-12)
        return trim(aircraft, float(v), altitude, gamma=gamma, bank=bank, env=env, x0=guesses["x0"], config=config)

    for i in range(len(speeds) - 1):
        if ok[i] and ok[i + 1] and np.sign(excess[i]) != np.sign(excess[i + 1]):
            found.append((crossing(speeds[i], speeds[i + 1], trims[i], excess[i], excess[i + 1]), None))
        elif ok[i] and excess[i] == 0.0:
            found.append((trims[i], None))
    hidden, ends = _hidden_crossings(
        grid, speeds, excess, ok, trims, trim_at, value_of, crossing, thrust if thrust is not None else 1.0
    )
    found += hidden
    fast = slow = None
    for tr, side in found:
        side = side or _branch(speeds, excess, ok, tr)
        if side == "fast" and (fast is None or tr.speed > fast.speed):
            fast = tr
        elif side == "slow" and (slow is None or tr.speed < slow.speed):
            slow = tr
    if fast is None and slow is None:
        raise _no_crossing(
            aircraft,
            altitude,
            thrust,
            throttle,
            speeds,
            T,
            trims,
            excess,
            ok,
            gamma=gamma,
            bank=bank,
            env=env,
            config=config,
            ends=ends,
        )
    return ConstantThrustTrim(
        fast=fast, slow=slow, thrust=thrust, throttle=throttle, speeds=speeds, required_thrust=T, drag=D
    )
