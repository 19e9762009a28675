"""Schema of ``aerodynamics: {model: rotary, ...}``: the rotary-balance model for spins.

Keys: ``static`` (the attached-flow model, validated by its own model's schema), ``blend``
(``alpha_start`` < ``alpha_full``, within 0-90 deg), and the rotary data: ``spin_geometry``
(TM-4009 strip theory, read by :func:`flightdyn.aero.spin.geometry.spin_airplane_from_dict`)
with ``tail``, ``alpha_grid`` [deg], ``omega_grid`` and ``rudder_shielding``, or ``table``
(a rotary-balance CSV).  The builder is :func:`flightdyn.aero.rotary.build`.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field, model_validator

from ...units import to_si
from .aero import AeroSection
from .base import Strict
from .errors import Problem
from .units import ExistingFile, quantity

#: blend angles: a bare number is read in radians
BlendAngle = quantity("angle", bare="si")


class BlendSpec(Strict):
    """``blend``: where the rotary data take over from the static model (cosine blend)."""

    alpha_start: BlendAngle = to_si("12 deg", "angle")
    alpha_full: BlendAngle = to_si("20 deg", "angle")

    @model_validator(mode="after")
    def _order(self):
        if not 0 <= self.alpha_start < self.alpha_full <= math.pi / 2:
            raise Problem("0 <= alpha_start < alpha_full <= 90 deg")
        return self


def _grid(v):
    try:
        ok = isinstance(v, list) and len(v) >= 2 and all(float(b) > float(a) for a, b in zip(v, v[1:]))
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise Problem("a list of at least 2 increasing numbers")
    return [float(x) for x in v]


#: an increasing grid of at least 2 numbers
Grid = Annotated[list[float], BeforeValidator(_grid)]


def _tail(v):
    if isinstance(v, bool) or not (isinstance(v, int) or (isinstance(v, (float, str)) and _whole(v))):
        raise Problem("a tail number defined under spin_geometry.tails")
    return int(float(v))


def _whole(v) -> bool:
    try:
        return float(v) == int(float(v))
    except (TypeError, ValueError, OverflowError):
        return False


def _blend(v):
    return {} if v is None else v


class RotarySpec(Strict):
    """``aerodynamics: {model: rotary, ...}``."""

    model: Literal["rotary"]
    static: AeroSection = Field(
        description="the conventional aerodynamic model for attached flow, e.g. "
        "{model: derivatives, CL0: 0.4, CLa: 4.5, ...}"
    )
    blend: Annotated[BlendSpec, BeforeValidator(_blend)] = BlendSpec()
    table: ExistingFile = None
    spin_geometry: dict[str, Any] | None = None
    tail: Annotated[int | None, BeforeValidator(_tail)] = None
    alpha_grid: Grid = Field(default_factory=lambda: [float(a) for a in range(0, 91, 5)])
    omega_grid: Grid = Field(default_factory=lambda: [round(-1 + 0.1 * i, 1) for i in range(21)])
    rudder_shielding: bool = True

    @model_validator(mode="wrap")
    @classmethod
    def _rotary_data(cls, data, handler):
        spec = handler(data)
        if spec.table is None and spec.spin_geometry is None:
            raise Problem(
                "either 'spin_geometry' (strip theory) or 'table' (rotary-balance CSV)",
                value=sorted(k for k in data if k != "model"),
            )
        return spec
