"""Steady-flight trim of the nonlinear 6-DOF model, and the analyses built on it.

A trim finds the state and controls at which the body accelerations vanish for a steady
condition: level, climb, glide, coordinated turn or sideslip (:func:`trim`); at a given
thrust (:func:`trim_constant_thrust`); at the largest sideslip the controls hold
(:func:`max_sideslip`).  The equations, the solution and the derivations are described in
docs/analysis.md, "Trim".

Modules: :mod:`.solver` (unknowns, residual, Jacobian, Newton and least squares),
:mod:`.nearest` (the nearest achievable condition of a failed trim), :mod:`.steady`,
:mod:`.constant_thrust`, :mod:`.sideslip_limit`, :mod:`.stall`, :mod:`.kinematics` and
:mod:`.result`.
"""

from .constant_thrust import ConstantThrustTrim, required_thrust_curve, trim_constant_thrust
from .kinematics import assemble_state, theta_from_gamma
from .result import TrimResult
from .sideslip_limit import SideslipLimit, max_sideslip
from .solver import BANK_MAX, RESIDUAL_TOL, ROLES, solved_controls
from .stall import _stall_alpha as _stall_alpha  # the default start's stall check (flightdyn.simulation)
from .stall import stall_speed
from .steady import trim

__all__ = [
    "trim",
    "TrimResult",
    "trim_constant_thrust",
    "ConstantThrustTrim",
    "required_thrust_curve",
    "max_sideslip",
    "SideslipLimit",
    "stall_speed",
    "solved_controls",
    "theta_from_gamma",
    "assemble_state",
    "BANK_MAX",
    "RESIDUAL_TOL",
    "ROLES",
]
