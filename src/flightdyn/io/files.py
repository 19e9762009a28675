"""Aircraft and scenario files (YAML with units): read, validated by their schema
(:mod:`flightdyn.io.schema`) and built into the package's objects (:mod:`flightdyn.io.build`).

Every dimensional value carries a unit (``184 ft^2``, ``2750 lb``, ``1048 slug*ft^2``,
``5 deg``); a bare number is accepted only where it is dimensionless or zero.  A malformed
file raises :class:`~flightdyn.errors.InputError` naming the file, the field path, the
value and what was expected.  See ``docs/aircraft-files.md`` and the bundled examples
(``flightdyn examples``).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import yaml

from ..aircraft import Aircraft
from ..errors import InputError
from ..examples import resolve
from . import build
from .schema import AircraftSpec, ScenarioSpec, aircraft_aliases, validate
from .schema.errors import suggest as _suggest  # noqa: F401  (other modules import it from here)
from .strict_yaml import load_yaml

__all__ = [
    "SCENARIO_KEYS",
    "ScenarioSpec",
    "aircraft_from_mapping",
    "load_aircraft",
    "load_scenario",
    "looks_like_scenario",
    "read_yaml",
    "scenario_from_mapping",
]


def read_yaml(path: Path, what: str) -> dict:
    """Read a YAML mapping with errors that name the file and line."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{path}: cannot read the file ({exc.strerror})") from None
    if not text.strip():
        raise InputError(f"{path}: the file is empty; expected {what} in YAML")
    try:
        data = load_yaml(text, str(path))  # a key written twice is an error, not "the last wins"
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise InputError(f"{path}: not valid YAML{where}: {problem}; expected {what}") from None
    if data is None:
        raise InputError(f"{path}: the file holds no data; expected {what} in YAML")
    if not isinstance(data, dict):
        raise InputError(f"{path}: the file holds a {type(data).__name__}, not a mapping; expected {what}")
    return data


#: top-level keys that only a scenario file has
SCENARIO_KEYS = {"initial", "inputs", "duration", "dt", "integrator", "wind", "stop", "output_rate", "controllers"}


def looks_like_scenario(raw) -> bool:
    """A YAML mapping that is a scenario (it has scenario keys and no aircraft ``reference``)."""
    return isinstance(raw, dict) and "reference" not in raw and "morphing" not in raw and bool(set(raw) & SCENARIO_KEYS)


def load_aircraft(name_or_path: str | Path, *, tail: int | None = None) -> Aircraft:
    """Load an aircraft file (or a bundled example by name, e.g. ``'navion'``).

    Parameters
    ----------
    name_or_path : str or Path
        The file, or the name of a bundled example.
    tail : int, optional
        For rotary aerodynamics built from a spin geometry (``aerodynamics: {model: rotary,
        spin_geometry: ...}``): the tail arrangement to build them with, in place of the
        file's ``aerodynamics.tail``; the aircraft is then named ``"<name> (tail N)"``.

    Returns
    -------
    Aircraft

    Examples
    --------
    >>> ac = load_aircraft("navion-textbook")
    >>> round(ac.reference.area, 2)
    17.09
    >>> load_aircraft("model-a", tail=3).aero.tail
    3
    """
    path = resolve(name_or_path, kind="aircraft file")
    file = str(name_or_path) if not Path(name_or_path).exists() else str(path)
    raw = read_yaml(path, "an aircraft description (name, reference, mass, aerodynamics, ...)")
    if tail is None:
        return aircraft_from_mapping(raw, file, path, name=name_or_path)
    aero = raw.get("aerodynamics") if isinstance(raw, dict) else None
    if not (isinstance(aero, dict) and aero.get("model") == "rotary" and "spin_geometry" in aero):
        raise InputError(
            file=file,
            field="aerodynamics.tail",
            value=tail,
            expected="rotary aerodynamics built from a spin geometry (aerodynamics: {model: rotary, "
            "spin_geometry: ...}) to build with another tail",
        )
    ac = aircraft_from_mapping(dict(raw, aerodynamics=dict(aero, tail=int(tail))), file, path, name=name_or_path)
    return dataclasses.replace(ac, name=f"{ac.name} (tail {int(tail)})")


def aircraft_from_mapping(raw: dict, file: str, path: Path, name: str | Path | None = None) -> Aircraft:
    """The aircraft of an aircraft file's mapping, changed in Python or as read.

    What :func:`load_aircraft` returns for that file, for a mapping changed in Python (a
    Monte Carlo member's dispersed parameters).

    Parameters
    ----------
    raw : dict
        The file's mapping.
    file : str
        The file's name in messages.
    path : pathlib.Path
        The file it was read from: relative paths inside resolve against its folder.
    name : str or pathlib.Path, optional
        How the user named it (messages).

    Returns
    -------
    Aircraft
    """
    path = Path(path)
    name_or_path = file if name is None else name
    if isinstance(raw, dict) and "morphing" in raw and "reference" not in raw:
        from ..morphing.aircraft import from_mapping  # a morphing vehicle: docs/morphing.md

        return from_mapping(raw, file, path)
    if looks_like_scenario(raw):
        raise InputError(
            f"{file}: this is a scenario file, not an aircraft; run it with "
            f"'flightdyn simulate {name_or_path}' (or flightdyn.run_scenario in Python), or give it "
            f"as --scenario {name_or_path} beside the aircraft it is flown with"
        )
    if "reference" not in raw and set(raw) & {"surfaces", "surface", "Sref"}:
        raise InputError(
            f"{file}: this is a geometry file, not an aircraft; use 'flightdyn vlm {name_or_path}', "
            f"or an aircraft file with aerodynamics: {{model: vlm, geometry: ...}}"
        )
    spec = validate(AircraftSpec, raw, file=file, context={"base_dir": path.parent}, aliases=aircraft_aliases(raw))
    return build.aircraft(spec, raw, file, path)


# --------------------------------------------------------------------------- scenarios


def load_scenario(name_or_path: str | Path) -> tuple[ScenarioSpec, str]:
    """Read and check a scenario file (or a bundled scenario by name, e.g. ``'navion-hold'``).

    Returns ``(spec, file)``: the validated :class:`ScenarioSpec` (values SI; its sections
    ``aircraft``, ``initial`` (``trim`` or ``state``), ``inputs``, ``duration``, ``dt``,
    ``integrator``, ``wind``, ``stop``, ``output_rate``, ``controllers``, ``config``; see
    docs/aircraft-files.md) and the file name that error messages name.  An ``aircraft:``
    path is made relative to the scenario's folder.  To fly it, use
    :func:`flightdyn.run_scenario`.

    >>> spec, file = load_scenario("navion-hold")
    >>> spec.aircraft, spec.duration, len(spec.controllers)
    ('navion', 120.0, 2)
    """
    path = resolve(name_or_path, kind="scenario file")
    file = str(path)
    raw = read_yaml(path, "a scenario (initial, inputs, duration, dt, ...)")
    return scenario_from_mapping(raw, file, path)


def scenario_from_mapping(raw: dict, file: str, path: Path) -> tuple[ScenarioSpec, str]:
    """``(spec, file)`` of a scenario file's mapping ``raw`` (read from ``path``): what
    :func:`load_scenario` returns for that file, for a mapping changed in Python."""
    path = Path(path)
    spec = validate(ScenarioSpec, raw, file=file, context={"base_dir": path.parent})
    if spec.aircraft and not Path(spec.aircraft).is_absolute() and (path.parent / spec.aircraft).exists():
        spec = spec.model_copy(update={"aircraft": str(path.parent / spec.aircraft)})
    return spec, file
