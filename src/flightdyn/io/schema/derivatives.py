"""Schema of ``aerodynamics: {model: derivatives, ...}``: the stability-derivative model.

Coefficient names are flat, as AVL names them (``CLa``, ``Cmq``, ``CYdr``, ``Clda`` ...; the
list is :data:`ALL_NAMES`).  Missing derivatives are zero; an unknown name is an error that
suggests the closest known one (``Cmalpha``: did you mean ``Cma``?) or, for a flap derivative
spelled another way, how to write it.  Values are per radian; a unit such as ``0.08 /deg``
is converted.  The builder is :func:`flightdyn.aero.derivatives_file.build`.
"""

from __future__ import annotations

import difflib
import re
from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, PrivateAttr, create_model, field_validator, model_validator

from ...aero.derivatives import CONTROL_COEFFS, CONTROL_SUFFIXES, DERIVATIVE_NAMES
from .base import Strict
from .errors import Problem
from .units import Coefficient, PerAngle

#: the stall options and their dimensions
OPTIONS = {"CLmax": "dimensionless", "CN90": "dimensionless", "stall_sharpness": "per_angle"}
#: every key of the section but ``model``
ALL_NAMES = (
    list(DERIVATIVE_NAMES) + [c + s for c in CONTROL_COEFFS for s in CONTROL_SUFFIXES] + list(OPTIONS) + ["axes"]
)
#: the derivatives that are not per angle (constants, the polar factor, rate derivatives)
ANGLE_FREE = {
    "CL0",
    "CD0",
    "Cm0",
    "CY0",
    "Cl0",
    "Cn0",
    "k",
    "CLq",
    "CLad",
    "Cmq",
    "Cmad",
    "CYp",
    "CYr",
    "Clp",
    "Clr",
    "Cnp",
    "Cnr",
    "CLp",
    "CLr",
    "CYq",
    "Clq",
    "Cmp",
    "Cmr",
    "Cnq",
}


def dimension(name: str) -> str | None:
    """The dimension of the key ``name`` of the section (``"per_angle"`` for ``CLa``), or
    None for ``axes`` and for a name that is not a key.

    Examples
    --------
    >>> dimension("Cmde"), dimension("Cmq"), dimension("CLmax")
    ('per_angle', 'dimensionless', 'dimensionless')
    """
    if name in OPTIONS:
        return OPTIONS[name]
    if name in ALL_NAMES and name != "axes":
        return "dimensionless" if name in ANGLE_FREE else "per_angle"
    return None


def short_form(name: str) -> str:
    """'CLalpha' -> 'CLa', 'Cnbeta' -> 'Cnb', 'Cm_delta_e' -> 'Cmde': the long spellings people
    type, mapped onto AVL's short names for the suggestion in an error message."""
    out = name.replace("_", "")
    for long, short in (
        ("alphadot", "ad"),
        ("alpha", "a"),
        ("beta", "b"),
        ("deltae", "de"),
        ("deltaa", "da"),
        ("deltar", "dr"),
        ("delta", "d"),
        ("elevator", "de"),
        ("aileron", "da"),
        ("rudder", "dr"),
    ):
        out = out.replace(long, short)
    return out


def is_flap_derivative(name: str) -> bool:
    """'CLdf', 'Cm_delta_f', 'CDflap', 'CL_df': a coefficient's derivative with respect to a flap."""
    short = re.sub(r"d?flaps?", "df", short_form(name))
    return re.fullmatch(r"C[LDYlmn]df", short) is not None


def _axes(v):
    if v not in ("stability", "body"):
        raise Problem("'stability' or 'body'")
    return v


class _Derivatives(Strict):
    """The keys every derivative section has; the derivative names are added below."""

    model: Literal["derivatives"]
    axes: Annotated[str, BeforeValidator(_axes)] = "stability"
    _written: dict = PrivateAttr(default_factory=dict)

    @model_validator(mode="wrap")
    @classmethod
    def _keep_written(cls, data, handler):
        spec = handler(data)
        if isinstance(data, dict):
            spec._written = dict(data)
        return spec

    @field_validator("CLmax", check_fields=False)
    @classmethod
    def _positive_clmax(cls, v):
        if v <= 0:
            raise Problem("a positive maximum lift coefficient")
        return v

    @classmethod
    def unknown_key(cls, name: str) -> str:
        """The expectation told about a key that is not a derivative name."""
        if is_flap_derivative(name):
            from ...aero.checks import missing_control_text

            short = re.sub(r"d?flaps?", "df", short_form(name))
            return (
                f"a flap derivative written '{short}' (CLdf, CDdf, Cmdf: per radian of flap, positive trailing "
                f"edge down); it acts through a 'flap' control, and if {missing_control_text('flap')}, remove it"
            )
        close = difflib.get_close_matches(short_form(name), ALL_NAMES, n=1, cutoff=0.75) or difflib.get_close_matches(
            name, ALL_NAMES, n=1
        )
        hint = (
            f"; did you mean '{close[0]}'?" if close else "; see the list of derivative names in docs/aircraft-files.md"
        )
        return f"a known derivative name (this key is not one){hint}"

    def given(self) -> dict[str, float]:
        """The derivatives and stall options the file gives, SI, in the file's order."""
        return {k: getattr(self, k) for k in self._written if k not in ("model", "axes")}

    def written(self, name: str) -> Any:
        """The value of ``name`` as the file writes it (None if it does not)."""
        return self._written.get(name)


_FIELDS: dict[str, Any] = {
    name: (PerAngle if dimension(name) == "per_angle" else Coefficient, None) for name in ALL_NAMES if name != "axes"
}

#: the schema of the section (fields: ``model``, ``axes`` and every name of :data:`ALL_NAMES`)
DerivativesSpec = create_model(
    "DerivativesSpec",
    __base__=_Derivatives,
    __module__=__name__,  # type: ignore[call-overload]
    __doc__="``aerodynamics: {model: derivatives, ...}``: derivatives per radian "
    "(rates nondimensional), stall options, axes.",
    **_FIELDS,
)
