"""The stall of the lift curve at neutral controls: the stall angle and the stall speed.

The lift curve is sampled every 0.1 deg from -10 to 50 deg; its interior maximum is the
stall angle (the trim refuses an equilibrium beyond it) and CLmax, from which
V_s = sqrt(2 n W / (rho S CLmax)) (Anderson, *Aircraft Performance and Design*, ch. 5).
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ...aero.base import FlowState
from ...aircraft import Aircraft
from ...dynamics import Environment

#: angles of attack at which the lift curve is sampled [rad]
_ALPHA_GRID = np.radians(np.linspace(-10.0, 50.0, 601))


def _lift_curve(ac: Aircraft, speed, rho, alphas, config=None):
    """(CL at each of ``alphas`` with neutral controls, the aero model's reference)."""
    ref = ac.aero.reference
    flow = FlowState(
        V=np.full_like(alphas, speed),
        alpha=alphas,
        beta=np.zeros_like(alphas),
        rho=rho,
        config={k: np.full_like(alphas, v) for k, v in (config or {}).items()},
    )
    co = ac.aero.coefficients(flow, ac.neutral_controls())
    return np.asarray(co.CX) * np.sin(alphas) - np.asarray(co.CZ) * np.cos(alphas), ref


def _stall_alpha(ac: Aircraft, speed, rho, config=None) -> float | None:
    """Angle of maximum lift (neutral controls) [rad], if the lift curve has an interior
    maximum; None otherwise."""
    CL, _ = _lift_curve(ac, speed, rho, _ALPHA_GRID, config)
    k = int(np.argmax(CL))
    return float(_ALPHA_GRID[k]) if 0 < k < len(CL) - 1 else None


def stall_speed(
    aircraft: Aircraft,
    altitude: float = 0.0,
    load_factor: float = 1.0,
    env: Environment = Environment(),
    config: Mapping[str, float] | None = None,
) -> tuple[float, float]:
    """Stall speed and CLmax of the lift curve at neutral controls.

    V_s = sqrt(2 n W / (rho S CLmax)) with CLmax the maximum of the lift curve (Anderson,
    *Aircraft Performance and Design*, ch. 5).  The 0.1 deg grid is refined twice around the
    maximum, so that the CLmax reported is the model's (the file's) even for a sharp peak.

    Parameters
    ----------
    aircraft : Aircraft
        The aircraft.
    altitude : float
        Altitude [m] (ISA density, or the environment's).
    load_factor : float
        Load factor n normal to the path.
    env : Environment
        Density and gravity.
    config : mapping, optional
        Configuration (morphing) variables, held fixed.

    Returns
    -------
    v_stall : float
        The stall speed [m/s].
    clmax : float
        The maximum lift coefficient.

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> v_s, clmax = stall_speed(load_aircraft("navion"), 1000.0)
    >>> round(v_s, 2), round(clmax, 2)
    (30.64, 1.47)
    """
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
    from ...aero.derivatives import DerivativeModel

    declared = ac.aero.d.CLmax if isinstance(ac.aero, DerivativeModel) else None
    if declared is not None and np.isfinite(declared) and abs(clmax - declared) > 1e-3 * declared:
        return (
            f"CLmax {clmax:.3g}, the maximum of the lift curve: the declared aerodynamics.CLmax "
            f"{declared:.3g} is not reached (check CLa and CL0)"
        )
    return f"CLmax {clmax:.3g}"
