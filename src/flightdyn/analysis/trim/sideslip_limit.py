"""The largest steady sideslip the controls can hold within given surface limits.

Grant's thesis (D. T. Grant, *Modeling and Dynamic Analysis of a Multi-Joint Morphing
Aircraft*, M.S. thesis, University of Florida, 2009), Fig. 3-27, with +/-15 deg surfaces: a
continuation of steady-heading sideslip trims in beta, each warm-started from the last,
bisected at the first angle that does not trim.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ...aircraft import Aircraft
from ...dynamics import Environment
from ...errors import InputError, TrimError
from .result import TrimResult
from .solver import control_bounds
from .steady import trim


@dataclass(frozen=True)
class SideslipLimit:
    """The largest steady sideslip with every control within ``limit``.

    Attributes
    ----------
    beta : float
        The sideslip [rad], signed as the search direction.
    saturating : str
        The control closest to its limit there, 'bank angle', 'equilibrium', or 'search
        bound' when the search reached ``beta_max``.
    trim : TrimResult or None
        The trim at that sideslip.
    limit : float or None
        The surface limit [rad] (None: the aircraft's own limits).
    """

    beta: float
    saturating: str
    trim: TrimResult | None
    limit: float | None

    def to_dict(self) -> dict:
        """JSON-ready: ``beta_deg``, ``saturating``, ``limit_deg`` and the ``trim``'s
        :meth:`TrimResult.to_dict`."""
        return {
            "beta_deg": float(np.degrees(self.beta)),
            "saturating": self.saturating,
            "limit_deg": None if self.limit is None else float(np.degrees(self.limit)),
            "trim": self.trim.to_dict() if self.trim else None,
        }


def _saturating(tr: TrimResult, bounds) -> str:
    """The control closest to either of its limits in ``tr`` (within 1 % of its range);
    otherwise 'bank angle' above 59 deg of bank, else 'equilibrium'."""
    ratios = {}
    for c, v in tr.controls.items():
        lo, hi = bounds[c]
        ratios[c] = (v - lo) / (hi - lo) if hi > lo else 0.5
    # closeness to either limit: 0 at a limit
    sat = min(ratios, key=lambda c: min(ratios[c], 1 - ratios[c]))
    if min(ratios[sat], 1 - ratios[sat]) > 0.01:
        sat = "bank angle" if abs(tr.phi) > np.radians(59) else "equilibrium"
    return sat


def max_sideslip(
    aircraft: Aircraft,
    speed: float,
    altitude: float,
    *,
    limit: float | None = np.radians(15.0),
    direction: int = 1,
    step: float = np.radians(2.0),
    tol: float = np.radians(0.01),
    beta_max: float = np.radians(45.0),
    env: Environment = Environment(),
    config: Mapping[str, float] | None = None,
) -> SideslipLimit:
    """Largest steady-heading sideslip with every surface within +/- ``limit``.

    Continuation in beta (steps of ``step``, each trim warm-started from the last), then a
    bisection to ``tol`` between the last trimmable and the first untrimmable angle
    (Grant's thesis, Fig. 3-27).  The saturating control is the one closest to its limit
    at the largest angle.

    Parameters
    ----------
    aircraft : Aircraft
        The aircraft (with aileron and rudder).
    speed, altitude : float
        Airspeed [m/s] and altitude [m].
    limit : float or None
        Surface limit [rad]; None: the aircraft's own limits.
    direction : int
        +1 (positive sideslip) or -1.
    step, tol, beta_max : float
        Continuation step, bisection tolerance and the largest angle searched [rad].
    env : Environment
        The environment.
    config : mapping, optional
        Configuration (morphing) variables, held fixed.

    Returns
    -------
    SideslipLimit
        The angle, the saturating control and the trim there.

    Raises
    ------
    TrimError
        When the wings-level trim (beta = 0) does not exist within the limits.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.io.files import load_aircraft
    >>> res = max_sideslip(load_aircraft("navion-textbook"), 53.64, 0.0, step=np.radians(5.0))
    >>> res.saturating
    'rudder'
    """
    if direction not in (1, -1):
        raise InputError(field="direction", value=direction, expected="+1 or -1")
    bounds = control_bounds(aircraft, limit)
    state = {"x0": None}

    def attempt(beta):
        try:
            tr = trim(
                aircraft,
                speed,
                altitude,
                sideslip=direction * beta,
                env=env,
                x0=state["x0"],
                control_limits=limit,
                diagnose=False,
                max_nfev=40,
                config=config,
            )
        except TrimError:
            return None
        return tr

    last = attempt(0.0)
    if last is None:
        raise TrimError(
            f"no wings-level trim at {speed:.2f} m/s, {altitude:.0f} m with the controls within "
            f"the limits: the sideslip search needs a trimmable start",
            constraint="equilibrium",
        )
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
    return SideslipLimit(beta=direction * b_ok, saturating=_saturating(last, bounds), trim=last, limit=limit)
