"""Trim of a steady flight condition: level, climb, descent, coordinated turn, sideslip.

:func:`trim` checks the condition (finite values, an altitude inside the atmosphere, the
structural load factor, the bank angle), solves the trim equations
(:mod:`~flightdyn.analysis.trim.solver`) and, when they have no solution, names the
violated constraint and the nearest achievable value
(:mod:`~flightdyn.analysis.trim.nearest`).
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ...aircraft import Aircraft
from ...dynamics import Environment
from ...errors import InputError, TrimError
from .nearest import explain
from .result import TrimResult
from .solver import BANK_MAX, Infeasible, control_bounds, solve, solved_controls


def _check_finite_condition(speed, altitude, gamma) -> None:
    """Speed, altitude and flight-path angle: finite, a positive speed, an altitude inside
    the atmosphere model, |gamma| < 89 deg."""
    for name, val in (("speed", speed), ("altitude", altitude), ("gamma", gamma)):
        if not np.isfinite(val):
            raise InputError(field=name, value=val, expected="a finite number")
    if speed <= 0:
        raise TrimError(f"speed must be positive, got {speed!r} m/s", constraint="speed")
    from ...atmosphere import H_MAX, H_MIN

    if not H_MIN <= altitude <= H_MAX:
        raise InputError(
            field="altitude",
            value=float(altitude),
            expected=f"an altitude inside the atmosphere model (ISA), {H_MIN:g} m to {H_MAX:g} m",
        )


def _check_one_condition(bank, turn_rate, load_factor, sideslip, gamma) -> None:
    """At most one of bank, turn rate, load factor and sideslip; a flight-path angle below
    89 deg."""
    given = [
        n
        for n, v in (("bank", bank), ("turn_rate", turn_rate), ("load_factor", load_factor), ("sideslip", sideslip))
        if v is not None
    ]
    if len(given) > 1:
        raise TrimError(
            f"give one of bank, turn rate, load factor (turn) or sideslip, not {' and '.join(given)}",
            constraint="condition",
        )
    if abs(gamma) >= np.radians(89.0):
        raise TrimError(
            f"flight-path angle {np.degrees(gamma):.1f} deg: a steady trim needs |gamma| < 89 deg",
            constraint="gamma",
            nearest=float(np.sign(gamma) * np.radians(89.0)),
        )


def _check_bank(bank, nz_max) -> None:
    """A bank below 89 deg whose load factor 1/cos(bank) is within the structural limit."""
    bank_struct = float(np.arccos(1 / nz_max)) if nz_max > 1 and np.isfinite(nz_max) else BANK_MAX
    if abs(bank) >= BANK_MAX:
        need = (
            f"needs a load factor of {1.0 / np.cos(bank):.1f}"
            if abs(bank) < np.pi / 2
            else "cannot hold altitude at all (lift points below the horizon)"
        )
        raise TrimError(
            f"bank {np.degrees(bank):.1f} deg {need}; a steady level turn "
            f"needs |bank| < 89 deg (structural limit nz_max = {nz_max:g} allows "
            f"{np.degrees(bank_struct):.1f} deg)",
            constraint="bank",
            nearest=float(np.sign(bank) * min(bank_struct, BANK_MAX)),
        )
    if 1.0 / np.cos(bank) > nz_max:
        raise TrimError(
            f"bank {np.degrees(bank):.1f} deg needs a load factor of {1 / np.cos(bank):.2f}, above "
            f"the structural limit nz_max = {nz_max:g}; nearest achievable bank "
            f"{np.degrees(bank_struct):.1f} deg",
            constraint="load factor",
            nearest=float(np.sign(bank) * bank_struct),
        )


def _check_load_factor(load_factor, gamma, nz_max) -> None:
    """A turn's load factor between cos(gamma) and the structural limit."""
    if load_factor < np.cos(gamma):
        raise TrimError(
            f"a steady turn needs a load factor of at least cos(gamma) = {np.cos(gamma):.3f}, got {load_factor:g}",
            constraint="load factor",
            nearest=float(np.cos(gamma)),
        )
    if load_factor > nz_max:
        raise TrimError(
            f"load factor {load_factor:g} exceeds the structural limit nz_max = {nz_max:g}",
            constraint="load factor",
            nearest=float(nz_max),
        )


def _check_turn_rate(turn_rate, speed, gamma, g, nz_max) -> None:
    """A turn rate whose load factor sqrt(cos^2 gamma + (V cos gamma psi_dot / g)^2) is
    within the structural limit."""
    n_req = np.sqrt(np.cos(gamma) ** 2 + (speed * np.cos(gamma) * turn_rate / g) ** 2)
    if n_req > nz_max:
        tr_max = g * np.sqrt(nz_max**2 - np.cos(gamma) ** 2) / (speed * np.cos(gamma))
        raise TrimError(
            f"turn rate {np.degrees(turn_rate):.1f} deg/s at {speed:.1f} m/s needs a load factor of "
            f"{n_req:.2f}, above the structural limit nz_max = {nz_max:g}; nearest achievable "
            f"turn rate {np.degrees(tr_max):.1f} deg/s",
            constraint="load factor",
            nearest=float(np.sign(turn_rate) * tr_max),
        )


def _held_controls(ac: Aircraft, controls: Mapping[str, float] | None) -> dict[str, float]:
    """``trim(controls=)`` checked: controls of the aircraft that the trim does not solve
    for, finite and within their limits."""
    held: dict[str, float] = {}
    solved = solved_controls(ac)
    for name, value in (controls or {}).items():
        spec = ac.controls.get(name)
        if spec is None:
            from ...io.files import _suggest

            raise InputError(
                f"trim: controls.{name} names no control of {ac.name}{_suggest(name, list(ac.controls))} "
                f"(its controls: {', '.join(ac.controls)})",
                field=f"controls.{name}",
                value=name,
            )
        if name in solved:
            raise InputError(
                field=f"controls.{name}",
                value=value,
                expected=f"a control the trim holds; {name} is one it solves for "
                f"({', '.join(solved)}): give a first guess in x0 instead",
            )
        v = float(value)
        if not (np.isfinite(v) and spec.min <= v <= spec.max):
            raise InputError(
                field=f"controls.{name}",
                value=value,
                expected=f"a value within the limits of {name}, {spec.min:g} to {spec.max:g}",
            )
        held[name] = v
    return held


def trim(
    aircraft: Aircraft,
    speed: float,
    altitude: float,
    *,
    gamma: float = 0.0,
    bank: float | None = None,
    sideslip: float | None = None,
    turn_rate: float | None = None,
    load_factor: float | None = None,
    env: Environment = Environment(),
    x0: Mapping | None = None,
    control_limits=None,
    diagnose: bool = True,
    max_nfev: int = 100,
    config: Mapping[str, float] | None = None,
    controls: Mapping[str, float] | None = None,
) -> TrimResult:
    """Trim an aircraft in steady flight: level, climb, coordinated turn or sideslip.

    The unknowns (alpha, the free one of beta, bank and turn rate, the solved controls)
    zero the six body accelerations, and in a turn the lateral load factor (docs/analysis.md,
    "Trim").  Exactly one of ``bank``, ``turn_rate``, ``load_factor`` (a steady coordinated
    turn, ny = 0) or ``sideslip`` (a steady-heading sideslip, bank free) may be given;
    with none the flight is straight and wings level.

    Parameters
    ----------
    aircraft : Aircraft
        The aircraft.
    speed : float
        True airspeed [m/s].
    altitude : float
        Altitude [m].
    gamma : float
        Flight-path (climb) angle [rad], air-relative.  An aircraft without engines glides:
        the flight-path angle is solved for, the one the speed gives (condition ``'glide'``).
        One that declares a throttle but has no engine asks for that glide with a negative
        ``gamma``; a level or climbing trim of it is refused (no thrust).
    bank : float, optional
        Bank angle of a coordinated turn [rad].
    sideslip : float, optional
        Sideslip of a steady-heading sideslip [rad].
    turn_rate : float, optional
        Turn rate of a coordinated turn [rad/s, positive right].
    load_factor : float, optional
        Load factor of a coordinated turn, normal to the path (> 1).
    env : Environment
        Density, gravity and a steady wind (a turn needs still air).
    x0 : mapping, optional
        First guesses by unknown name (alpha, beta, phi, psi_dot, control names), e.g.
        ``other.initial_guess()``.
    control_limits : float or mapping, optional
        A number (+/- that limit for every surface) or ``{name: (min, max)}``, intersected
        with the aircraft's limits.
    diagnose : bool
        On failure, search for the nearest achievable value (False: name the constraint only).
    max_nfev : int
        Largest number of evaluations of the bounded least-squares search.
    config : mapping, optional
        Configuration (morphing) variables passed to the aero model (``FlowState.config``),
        held fixed.
    controls : mapping, optional
        Values [rad, or a fraction] of the controls the trim does not solve for
        (:func:`solved_controls`: the pitch control, the throttle, aileron and rudder), held
        there, e.g. a flap, or an engine's own throttle (``{'throttle_2': 0.0}``: engine 2
        out, the others trim the thrust); by default each is at its neutral value (surfaces
        0, an engine's own throttle 1).

    Returns
    -------
    TrimResult
        The trimmed state, controls and forces.

    Raises
    ------
    TrimError
        A trim that cannot exist, naming the violated constraint (``constraint``) and the
        nearest achievable value (``nearest``).
    InputError
        A malformed argument (not finite, an altitude outside the atmosphere model, an
        unknown or solved control in ``controls``).

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> t = trim(load_aircraft("navion-textbook"), 53.64, 0.0)
    >>> abs(t.alpha) < 0.01
    True
    """
    ac = aircraft
    _check_finite_condition(speed, altitude, gamma)
    _check_one_condition(bank, turn_rate, load_factor, sideslip, gamma)
    nz_max = ac.limits.nz_max
    if bank is not None:
        _check_bank(bank, nz_max)
    if load_factor is not None:
        _check_load_factor(load_factor, gamma, nz_max)
    if turn_rate is not None:
        _check_turn_rate(turn_rate, speed, gamma, env.gravity, nz_max)
    bounds = control_bounds(ac, control_limits)
    held = _held_controls(ac, controls)
    args = dict(
        gamma=gamma,
        bank=bank,
        turn_rate=turn_rate,
        load_factor=load_factor,
        sideslip=sideslip,
        config=dict(config) if config else None,
        controls=held,
    )
    try:
        return solve(
            ac,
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
            max_nfev,
            args["config"],
            held,
        )
    except Infeasible as exc:
        if not diagnose:
            raise TrimError(str(exc), constraint=exc.constraint) from None
        raise explain(ac, speed, altitude, args, env, bounds, exc) from None
