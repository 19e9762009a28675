"""Schema of the aircraft file: ``name``, ``description``, ``reference``, ``mass``,
``aerodynamics`` (its model's schema), ``propulsion``, ``controls``, ``limits``, ``sources``.

Values are validated into SI, and every check that needs only the file is made here (a
positive mass, a physically possible inertia tensor, min < max, an engine's throttle of an
engine that exists); :mod:`flightdyn.io.build` turns the spec into the aircraft's objects.
See docs/aircraft-files.md.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any, ClassVar, Literal

from pydantic import BeforeValidator, Field, field_validator, model_validator

from .aero import AeroSection
from .base import Strict, entries
from .errors import Expect, Problem
from .units import Angle, Area, Coefficient, Force, Inertia, Length, Mass, Number, Power, Vector3, quantity


class ReferenceSpec(Strict):
    """``reference``: the area, span and chord the coefficients are made dimensionless
    with, and the moment reference point (body axes)."""

    area: Area
    span: Length
    chord: Length
    point: Vector3 = (0.0, 0.0, 0.0)

    @field_validator("area", "span", "chord")
    @classmethod
    def _positive(cls, v):
        if v <= 0:
            raise Problem("a positive value")
        return v


class MassSpec(Strict):
    """``mass``: the mass, the centre of gravity and the inertia tensor (body axes)."""

    mass: Mass
    cg: Vector3 = (0.0, 0.0, 0.0)
    Ixx: Inertia
    Iyy: Inertia
    Izz: Inertia
    Ixy: Inertia = 0.0
    Ixz: Inertia = 0.0
    Iyz: Inertia = 0.0

    @field_validator("mass")
    @classmethod
    def _positive_mass(cls, v):
        if v <= 0:
            raise Problem("a positive mass")
        return v

    @model_validator(mode="after")
    def _possible_tensor(self):
        from ...mass import check_inertia

        why = check_inertia(self.inertia())
        if why:
            raise Problem(
                f"a physically possible inertia tensor: {why}",
                value={k: getattr(self, k) for k in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")},
            )
        return self

    def inertia(self):
        """The inertia tensor (3 x 3, kg m^2)."""
        from ...mass import inertia_tensor

        return inertia_tensor(self.Ixx, self.Iyy, self.Izz, self.Ixy, self.Ixz, self.Iyz)


class PropulsionSpec(Strict):
    """One engine of ``propulsion``: constant thrust, or a momentum-theory propeller."""

    type: Literal["constant", "propeller"]
    max_thrust: Force | None = None  # constant
    diameter: Length | None = None  # propeller
    rated_power: Power | None = None
    efficiency: Number = 0.8
    position: Vector3 = (0.0, 0.0, 0.0)
    angle: Angle = 0.0  # thrust-line up-tilt
    toe: Angle = 0.0

    @model_validator(mode="after")
    def _complete(self):
        if self.type == "constant":
            if self.max_thrust is None or self.max_thrust < 0:
                raise Problem(
                    "a non-negative force such as '500 lbf' for type 'constant'",
                    at=("max_thrust",),
                    value=self.max_thrust,
                )
            return self
        for key in ("diameter", "rated_power"):
            val = getattr(self, key)
            if val is None or val <= 0:
                raise Problem(f"a positive {key.replace('_', ' ')} for type 'propeller'", at=(key,), value=val)
        if not 0 < self.efficiency <= 1:
            raise Problem("0 < efficiency <= 1", at=("efficiency",), value=self.efficiency)
        return self


def _bounds_in_order(data, model):
    if model.min >= model.max:
        raise Problem("min < max", value={"min": data.get("min"), "max": data.get("max")})
    return model


#: a control surface's deflection limit: an angle with its unit (zero may be bare)
SurfaceAngle = quantity("angle", bare_expected="an angle with a unit, such as '25 deg'")


class ControlEntry(Strict):
    """A control under ``controls``: a surface's deflection limits (angles)."""

    #: the unit of min and max in the aircraft's objects
    unit: ClassVar[str] = "rad"
    min: SurfaceAngle
    max: SurfaceAngle
    description: Annotated[str, BeforeValidator(str)] = ""

    @model_validator(mode="wrap")
    @classmethod
    def _order(cls, data, handler):
        return _bounds_in_order(data, handler(data))


class ThrottleEntry(Strict):
    """A control under ``controls`` named ``throttle...``: limits as fractions."""

    unit: ClassVar[str] = "1"
    min: Coefficient
    max: Coefficient
    description: Annotated[str, BeforeValidator(str)] = ""

    @model_validator(mode="wrap")
    @classmethod
    def _order(cls, data, handler):
        return _bounds_in_order(data, handler(data))


def control_schema(name: str) -> type[ControlEntry] | type[ThrottleEntry]:
    """The schema of the control ``name``: a throttle's fractions, or a surface's angles."""
    return ThrottleEntry if name.startswith("throttle") else ControlEntry


class LimitsSpec(Strict):
    """``limits``: the structural load factors (g)."""

    nz_max: Number = math.inf
    nz_min: Number = -math.inf

    @model_validator(mode="after")
    def _order(self):
        if self.nz_min >= self.nz_max:
            raise Problem("nz_min < nz_max", value={"nz_min": self.nz_min, "nz_max": self.nz_max})
        return self


def _engines(v):
    return [v] if isinstance(v, dict) else v


class AircraftSpec(Strict):
    """An aircraft file: every section validated, values in SI.

    ``aerodynamics`` is the spec of its model's schema (see :mod:`flightdyn.io.schema.aero`);
    ``propulsion`` a list (one engine may be written as a mapping); ``controls`` maps each
    control's name to its :class:`ControlEntry` (or :class:`ThrottleEntry`).
    """

    name: str
    description: str = ""
    reference: ReferenceSpec
    mass: MassSpec
    aerodynamics: AeroSection
    propulsion: Annotated[
        list[PropulsionSpec],
        BeforeValidator(_engines),
        Expect("an engine (a mapping with a 'type') or a list of engines"),
    ] = Field(default_factory=list)
    controls: dict[str, ControlEntry] = Field(default_factory=dict)
    limits: LimitsSpec = LimitsSpec()
    sources: dict[str, str] | str | None = None

    @field_validator("controls", mode="wrap")
    @classmethod
    def _controls(cls, v, handler, info):
        if not isinstance(v, dict):
            return handler(v)
        return entries(v, control_schema, info.context)

    @model_validator(mode="after")
    def _engine_throttles(self):
        """An engine's own throttle ``throttle_k`` names an engine of a list of two or more."""
        n = len(self.propulsion) if len(self.propulsion) > 1 else 0
        for name in self.controls:
            m = re.fullmatch(r"throttle_(\d+)", name)
            if m and not 1 <= int(m.group(1)) <= n:
                k = len(self.propulsion)
                raise Problem(
                    f"a throttle of one of the {n} engines (throttle_1 .. throttle_{n})"
                    if n
                    else "an engine's own throttle, which only a propulsion list of two or more engines has "
                    f"(this aircraft has {k or 'no'} engine{'s' if k != 1 else ''}); 'throttle' moves "
                    "the engine",
                    at=("controls", name),
                    value=name,
                )
        return self


def aircraft_aliases(raw: Any) -> dict[str, str]:
    """Field paths as the file writes them: one engine written as a mapping has no ``[0]``."""
    return {"propulsion[0]": "propulsion"} if isinstance(raw, dict) and isinstance(raw.get("propulsion"), dict) else {}


__all__ = [
    "AircraftSpec",
    "ControlEntry",
    "LimitsSpec",
    "MassSpec",
    "PropulsionSpec",
    "ReferenceSpec",
    "ThrottleEntry",
    "aircraft_aliases",
    "control_schema",
]
