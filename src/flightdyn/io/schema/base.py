"""The base of every file schema: sections are frozen pydantic models that refuse unknown
keys, and a section validated by a schema its own value selects (:func:`nested`) reports
its problems under its own field path.
"""

from __future__ import annotations

from typing import Any, Mapping

from pydantic import BaseModel, ConfigDict, ValidationError

from .errors import reraise


class Strict(BaseModel):
    """A file section: unknown keys are errors, the validated spec is immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True)


def nested(model: type[BaseModel], data: Any, context: Mapping | None = None, at: tuple = ()) -> BaseModel:
    """Validate ``data`` with ``model`` inside a validator: its errors become the calling
    field's, below ``at`` (raise them from the validator)."""
    try:
        return model.model_validate(data, context=context)
    except ValidationError as exc:
        raise reraise(exc, at) from None


def entries(data: Mapping, choose, context: Mapping | None = None) -> dict:
    """Validate each entry of the mapping ``data`` with the schema ``choose(name)`` selects;
    the errors of all entries are raised together, each under its entry's name."""
    from pydantic_core import InitErrorDetails

    out, errors = {}, []
    for name, entry in data.items():
        try:
            out[name] = choose(name).model_validate(entry, context=context)
        except ValidationError as exc:
            errors += [
                InitErrorDetails(
                    type=e["type"],
                    loc=(name,) + tuple(e["loc"]),
                    input=e["input"],  # type: ignore[typeddict-item]
                    ctx=e.get("ctx", {}),
                )
                for e in exc.errors()
            ]
    if errors:
        raise ValidationError.from_exception_data("entries", errors)
    return out
