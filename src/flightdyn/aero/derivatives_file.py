"""``aerodynamics: {model: derivatives, ...}``: the stability-derivative model from a file.

Coefficient names are flat, as AVL names them (``CLa``, ``Cmq``, ``CYdr``, ``Clda`` ...; the
full list is in :mod:`flightdyn.aero.derivatives`).  Missing derivatives are zero; an
unknown name is an error (with the closest known name suggested).  Values are per radian;
a unit such as ``0.08 /deg`` is converted.
"""
from __future__ import annotations

import difflib
import re

from ..errors import InputError
from .derivatives import (CONTROL_COEFFS, CONTROL_SUFFIXES, DERIVATIVE_NAMES, DerivativeModel,
                          StabilityDerivatives)
from .registry import BuildContext, register_aero_model

OPTIONS = {"CLmax": "dimensionless", "CN90": "dimensionless", "stall_sharpness": "per_angle"}
ALL_NAMES = list(DERIVATIVE_NAMES) + [c + s for c in CONTROL_COEFFS for s in CONTROL_SUFFIXES] + list(OPTIONS) + ["axes"]
_ANGLE_FREE = {"CL0", "CD0", "Cm0", "CY0", "Cl0", "Cn0", "k", "CLq", "CLad", "Cmq", "Cmad", "CYp", "CYr",
               "Clp", "Clr", "Cnp", "Cnr", "CLp", "CLr", "CYq", "Clq", "Cmp", "Cmr", "Cnq"}


def _short_form(name: str) -> str:
    """'CLalpha' -> 'CLa', 'Cnbeta' -> 'Cnb', 'Cm_delta_e' -> 'Cmde': the long spellings people
    type, mapped onto AVL's short names for the suggestion in an error message."""
    out = name.replace("_", "")
    for long, short in (("alphadot", "ad"), ("alpha", "a"), ("beta", "b"), ("deltae", "de"), ("deltaa", "da"),
                        ("deltar", "dr"), ("delta", "d"), ("elevator", "de"), ("aileron", "da"), ("rudder", "dr")):
        out = out.replace(long, short)
    return out


def _is_flap_derivative(name: str) -> bool:
    """'CLdf', 'Cm_delta_f', 'CDflap', 'CL_df': a coefficient's derivative with respect to a flap."""
    import re
    short = re.sub(r"d?flaps?", "df", _short_form(name))
    return re.fullmatch(r"C[LDYlmn]df", short) is not None


@register_aero_model("derivatives")
def build(data: dict, ctx: BuildContext) -> DerivativeModel:
    axes = data.get("axes", "stability")
    if axes not in ("stability", "body"):
        raise ctx.error("axes", axes, "'stability' or 'body'")
    values, options = {}, {}
    for name, val in data.items():
        if name == "axes":
            continue
        if name not in ALL_NAMES and _is_flap_derivative(name):
            # a flap derivative spelled another way (Cm_delta_f, CDflap): its name, and what it needs
            from .checks import missing_control_text
            short = re.sub(r"d?flaps?", "df", _short_form(name))
            raise ctx.error(name, val, f"a flap derivative written '{short}' (CLdf, CDdf, Cmdf: per radian of flap, "
                                       f"positive trailing edge down); it acts through a 'flap' control, and if "
                                       f"{missing_control_text('flap')}, remove it")
        if name not in ALL_NAMES:
            close = difflib.get_close_matches(_short_form(name), ALL_NAMES, n=1, cutoff=0.75) or \
                difflib.get_close_matches(name, ALL_NAMES, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else "; see the list of derivative names in docs/aircraft-files.md"
            raise ctx.error(name, val, f"a known derivative name (this key is not one){hint}")
        if name in OPTIONS:
            options[name] = ctx.quantity(val, OPTIONS[name], name)
        elif name in _ANGLE_FREE:
            values[name] = ctx.quantity(val, "dimensionless", name)
        else:
            values[name] = ctx.quantity(val, "per_angle", name)
    if "CLmax" in options and options["CLmax"] <= 0:
        raise ctx.error("CLmax", data["CLmax"], "a positive maximum lift coefficient")
    derivs = StabilityDerivatives.from_flat(values, axes=axes, **options)
    try:
        return DerivativeModel(derivs, ctx.reference, uses_alpha_dot=bool(derivs.CLad or derivs.Cmad))
    except InputError as exc:      # the stall cannot be placed: name this file and its CLmax
        raise ctx.error("CLmax", data.get("CLmax"), exc.expected or str(exc)) from None
