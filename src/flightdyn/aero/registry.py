"""Aerodynamic model registry: the aircraft file's ``aerodynamics: {model: NAME, ...}``.

A builder takes the ``aerodynamics`` mapping of the file (without ``model``) and a
:class:`BuildContext`, and returns an object answering :class:`~flightdyn.aero.base.AeroModel`.
Builders raise :class:`~flightdyn.errors.InputError` (use ``ctx.error``) for bad data.

Register with::

    @register_aero_model("vlm")
    def build(data: dict, ctx: BuildContext) -> AeroModel: ...
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from ..errors import InputError
from ..units import to_si
from .base import AeroModel, Reference


@dataclass(frozen=True)
class BuildContext:
    """Where the aerodynamics block came from, for resolving paths and naming errors."""

    file: str                # the aircraft file name, for messages
    base_dir: Path           # relative paths (geometry files, tables) resolve against this
    reference: Reference     # the aircraft's reference area/span/chord/point, SI
    field: str = "aerodynamics"

    def error(self, subfield: str, value: Any, expected: str) -> InputError:
        return InputError(file=self.file, field=f"{self.field}.{subfield}", value=value, expected=expected)

    def quantity(self, value: Any, dimension: str, subfield: str, default_unit: str | None = None) -> float:
        return to_si(value, dimension, field=f"{self.field}.{subfield}", file=self.file,
                     default_unit=default_unit)

    def path(self, value: Any, subfield: str) -> Path:
        if not isinstance(value, str) or not value:
            raise self.error(subfield, value, "a file path")
        p = Path(value)
        if not p.is_absolute():
            p = self.base_dir / p
        if not p.exists():
            raise self.error(subfield, value, f"an existing file (looked for {p})")
        return p


Builder = Callable[[dict, BuildContext], AeroModel]
_BUILDERS: dict[str, Builder] = {}

#: modules that register builders when imported (import lazily: the VLM is not needed to fly)
_PROVIDERS = {
    "derivatives": "flightdyn.aero.derivatives_file",
    "vlm": "flightdyn.aero.vlm.model",
    "rotary": "flightdyn.aero.rotary",
}


def register_aero_model(name: str) -> Callable[[Builder], Builder]:
    def deco(fn: Builder) -> Builder:
        _BUILDERS[name] = fn
        return fn
    return deco


def build_aero_model(data: dict, ctx: BuildContext) -> AeroModel:
    if not isinstance(data, dict):
        raise InputError(file=ctx.file, field=ctx.field, value=data, expected="a mapping with a 'model' key")
    name = data.get("model")
    if name not in _BUILDERS and name in _PROVIDERS:
        try:
            importlib.import_module(_PROVIDERS[name])
        except ModuleNotFoundError:
            pass
    if name not in _BUILDERS:
        raise ctx.error("model", name, f"one of {sorted(set(_BUILDERS) | set(_PROVIDERS))}")
    rest = {k: v for k, v in data.items() if k != "model"}
    return _BUILDERS[name](rest, ctx)
