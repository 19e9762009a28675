"""``aerodynamics: {model: derivatives, ...}``: the stability-derivative model of a file.

The section's schema (names, units, the hints for a misspelt name) is
:mod:`flightdyn.io.schema.derivatives`; this module builds the model of a validated spec.
"""

from __future__ import annotations

from ..errors import InputError
from ..io.schema.derivatives import OPTIONS, DerivativesSpec
from .derivatives import DerivativeModel, StabilityDerivatives
from .registry import BuildContext, register_aero_model


@register_aero_model("derivatives", schema=DerivativesSpec)
def build(spec, ctx: BuildContext) -> DerivativeModel:
    """The :class:`~flightdyn.aero.derivatives.DerivativeModel` of a validated section.

    Parameters
    ----------
    spec : DerivativesSpec
        The section, validated (values SI, in the file's order).
    ctx : BuildContext
        The aircraft's reference and where the section is, for messages.

    Returns
    -------
    DerivativeModel

    Raises
    ------
    InputError
        If the stall of ``CLmax`` cannot be placed on the lift curve.

    Examples
    --------
    >>> from flightdyn.aero.base import Reference
    >>> from flightdyn.aero.registry import BuildContext, build_aero_model
    >>> ctx = BuildContext(file="plane.yaml", base_dir=".", reference=Reference(16.0, 10.0, 1.6))
    >>> build_aero_model({"model": "derivatives", "CLa": 4.4, "Cmde": "-0.016 1/deg"}, ctx).d.controls
    {'elevator': {'Cm': -0.9167324722093172}}
    """
    given = spec.given()
    options = {k: v for k, v in given.items() if k in OPTIONS}
    values = {k: v for k, v in given.items() if k not in OPTIONS}
    derivs = StabilityDerivatives.from_flat(values, axes=spec.axes, **options)
    try:
        return DerivativeModel(derivs, ctx.reference, uses_alpha_dot=bool(derivs.CLad or derivs.Cmad))
    except InputError as exc:  # the stall cannot be placed: name this file and its CLmax
        raise ctx.error("CLmax", spec.written("CLmax"), exc.expected or str(exc)) from None
