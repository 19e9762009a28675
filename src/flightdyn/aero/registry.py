"""Aerodynamic model registry: the aircraft file's ``aerodynamics: {model: NAME, ...}``.

A model registers a builder, and, if it has one, the schema of its section (a pydantic
model of :mod:`flightdyn.io.schema`, whose ``model`` field is the model's name).  With a
schema, the section is validated before the builder runs and the builder receives the
validated spec; without, it receives the mapping of the file (without ``model``).  Either
returns an object answering :class:`~flightdyn.aero.base.AeroModel` and raises
:class:`~flightdyn.errors.InputError` (use ``ctx.error``) for data it cannot accept.

Register with::

    @register_aero_model("rotary", schema=RotarySpec)
    def build(spec: RotarySpec, ctx: BuildContext) -> AeroModel: ...
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable

from ..errors import InputError
from ..units import to_si
from .base import AeroModel, Reference


@dataclass(frozen=True)
class BuildContext:
    """Where the aerodynamics block came from, for resolving paths and naming errors."""

    file: str  # the aircraft file name, for messages
    base_dir: Path  # relative paths (geometry files, tables) resolve against this
    reference: Reference  # the aircraft's reference area/span/chord/point, SI
    field: str = "aerodynamics"

    def at(self, subfield: str) -> "BuildContext":
        """The context of a section inside this one (a rotary model's ``static``)."""
        return replace(self, field=f"{self.field}.{subfield}")

    def error(self, subfield: str, value: Any, expected: str) -> InputError:
        return InputError(file=self.file, field=f"{self.field}.{subfield}", value=value, expected=expected)

    def quantity(self, value: Any, dimension: str, subfield: str, default_unit: str | None = None) -> float:
        return to_si(value, dimension, field=f"{self.field}.{subfield}", file=self.file, default_unit=default_unit)

    def path(self, value: Any, subfield: str) -> Path:
        if not isinstance(value, str) or not value:
            raise self.error(subfield, value, "a file path")
        p = Path(value)
        if not p.is_absolute():
            p = self.base_dir / p
        if not p.exists():
            raise self.error(subfield, value, f"an existing file (looked for {p})")
        return p


Builder = Callable[[Any, BuildContext], AeroModel]
_BUILDERS: dict[str, Builder] = {}
_SCHEMAS: dict[str, type] = {}

#: modules that register builders when imported (import lazily: the VLM is not needed to fly)
_PROVIDERS = {
    "derivatives": "flightdyn.aero.derivatives_file",
    "vlm": "flightdyn.aero.vlm.model",
    "rotary": "flightdyn.aero.rotary",
}


def register_aero_model(name: str, schema: type | None = None) -> Callable[[Builder], Builder]:
    """Register the builder of ``aerodynamics: {model: name}`` (a decorator), with the
    schema of its section if it has one."""

    def deco(fn: Builder) -> Builder:
        _BUILDERS[name] = fn
        if schema is not None:
            _SCHEMAS[name] = schema
        return fn

    return deco


def _load(name: Any) -> bool:
    """Whether a builder of ``name`` is registered (its provider imported if need be)."""
    if isinstance(name, str) and name not in _BUILDERS and name in _PROVIDERS:
        try:
            importlib.import_module(_PROVIDERS[name])
        except ModuleNotFoundError:
            pass
    return isinstance(name, str) and name in _BUILDERS


def known_models() -> list[str]:
    """The names ``aerodynamics.model`` accepts."""
    return sorted(set(_BUILDERS) | set(_PROVIDERS))


def schema_of(name: Any) -> type | None:
    """The schema of the section of model ``name``; None for a model registered without
    one.  Raises ``KeyError`` for a name no builder is registered under."""
    if not _load(name):
        raise KeyError(name)
    return _SCHEMAS.get(name)


def build_aero_model(data: Any, ctx: BuildContext) -> AeroModel:
    """The aero model of an ``aerodynamics`` section: the file's mapping (validated here
    with its model's schema) or a spec already validated by it."""
    from pydantic import BaseModel

    if isinstance(data, BaseModel):
        return _BUILDERS[getattr(data, "model")](data, ctx)
    if not isinstance(data, dict):
        raise InputError(file=ctx.file, field=ctx.field, value=data, expected="a mapping with a 'model' key")
    name = data.get("model")
    if not _load(name):
        raise ctx.error("model", name, f"one of {known_models()}")
    assert isinstance(name, str)
    schema = _SCHEMAS.get(name)
    if schema is None:
        return _BUILDERS[name]({k: v for k, v in data.items() if k != "model"}, ctx)
    from ..io.schema import validate

    spec = validate(schema, data, file=ctx.file, field=ctx.field, context={"base_dir": ctx.base_dir})
    return _BUILDERS[name](spec, ctx)
