"""The schemas of flightdyn's files: one pydantic model per section of the aircraft file
(:mod:`.aircraft`; the ``aerodynamics`` section by its model: :mod:`.derivatives`,
:mod:`.rotary`, :mod:`.vlm`) and of the scenario file (:mod:`.scenario`), the unit-carrying field
types (:mod:`.units`), and the translation of their errors into messages that name the
file, the field, the value and the expectation (:mod:`.errors`).

>>> from flightdyn.io.schema import ReferenceSpec, validate
>>> round(validate(ReferenceSpec, {"area": "184 ft^2", "span": "33.4 ft", "chord": "5.7 ft"}, file="x").area, 3)
17.094
"""

from __future__ import annotations

from .aircraft import (
    AircraftSpec,
    ControlEntry,
    LimitsSpec,
    MassSpec,
    PropulsionSpec,
    ReferenceSpec,
    ThrottleEntry,
    aircraft_aliases,
)
from .errors import Problem, suggest, validate
from .scenario import GustSpec, InitialSpec, ScenarioSpec, StateInitial, StopSpec, TrimInitial, TurbulenceSpec, WindSpec
from .units import dimension_of, quantity

__all__ = [
    "AircraftSpec",
    "ControlEntry",
    "GustSpec",
    "InitialSpec",
    "LimitsSpec",
    "MassSpec",
    "Problem",
    "PropulsionSpec",
    "ReferenceSpec",
    "ScenarioSpec",
    "StateInitial",
    "StopSpec",
    "ThrottleEntry",
    "TrimInitial",
    "TurbulenceSpec",
    "WindSpec",
    "aircraft_aliases",
    "dimension_of",
    "quantity",
    "suggest",
    "validate",
]
