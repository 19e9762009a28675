"""The ``aerodynamics`` section: a mapping whose ``model`` key selects the schema of the
rest (the one its model registered in :mod:`flightdyn.aero.registry`; derivatives,
rotary, ...).  A model registered without a schema keeps its mapping for its builder.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BeforeValidator, ValidationInfo

from .base import nested
from .errors import Dispatch, Problem


def _schema(raw: Any):
    from ...aero.registry import schema_of

    try:
        return schema_of(raw.get("model")) if isinstance(raw, dict) else None
    except KeyError:
        return None


def _section(v, info: ValidationInfo):
    from ...aero.registry import known_models, schema_of

    if not isinstance(v, dict):
        raise Problem("a mapping with a 'model' key")
    name = v.get("model")
    try:
        schema = schema_of(name)
    except KeyError:
        raise Problem(f"one of {known_models()}", at=("model",), value=name) from None
    return dict(v) if schema is None else nested(schema, v, info.context)


#: an ``aerodynamics`` mapping validated by its model's schema (the spec), or kept as a
#: mapping for a model registered without one
AeroSection = Annotated[Any, BeforeValidator(_section), Dispatch(_schema)]
