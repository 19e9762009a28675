"""Aircraft and scenario files (YAML with units), validated once into immutable objects.

Every dimensional value carries a unit (``184 ft^2``, ``2750 lb``, ``1048 slug*ft^2``,
``5 deg``); a bare number is accepted only where it is dimensionless or zero.  A malformed
file raises :class:`~flightdyn.errors.InputError` naming the file, the field path, the
value and what was expected.

Aircraft file sections: ``name``, ``description``, ``reference``, ``mass``,
``aerodynamics`` (``model`` + its data), ``propulsion``, ``controls``, ``limits``.
See ``docs/aircraft-files.md`` and the bundled examples (``flightdyn examples``).
"""
from __future__ import annotations

import dataclasses
import difflib
import math
import warnings
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, field_validator

from ..aero.base import Reference
from ..aero.registry import BuildContext, build_aero_model
from ..aircraft import Aircraft, ControlSpec, Limits
from ..errors import InputError
from ..examples import resolve
from .strict_yaml import load_yaml
from ..mass import ConstantMass, check_inertia, inertia_tensor
from ..propulsion import ConstantThrust, MomentumPropeller, thrust_direction
from ..units import DIMENSIONS, describe, to_si

_EXAMPLE_UNITS = {"length": "5.7 ft", "area": "184 ft^2", "mass": "2750 lb", "inertia": "1048 slug*ft^2",
                  "force": "500 lbf", "power": "285 hp", "speed": "176 ft/s", "angle": "5 deg",
                  "time": "1 s", "angular_rate": "10 deg/s", "density": "1.225 kg/m^3"}


def _quantity(dimension: str, allow_bare: bool = False):
    """A pydantic field type: a value with a unit of ``dimension``, converted to SI float."""

    def conv(v):
        if isinstance(v, bool):
            raise ValueError(describe(dimension))
        if isinstance(v, (int, float)) and not allow_bare and DIMENSIONS[dimension] and v != 0:
            if not math.isfinite(v):
                raise ValueError(f"a finite value: {describe(dimension)}")
            raise ValueError(f"{describe(dimension)}, with its unit (a bare number is ambiguous)")
        try:
            return to_si(v, dimension)
        except InputError as exc:
            raise ValueError(exc.expected or describe(dimension)) from None

    return Annotated[float, BeforeValidator(conv)]


Length = _quantity("length")
Area = _quantity("area")
Mass = _quantity("mass")
Inertia = _quantity("inertia")
Force = _quantity("force")
Power = _quantity("power")
Speed = _quantity("speed")
Angle = _quantity("angle")
Time = _quantity("time")


def _trim_speed(v):
    """A trim speed: a true airspeed with its unit (SI float out), or a calibrated or
    equivalent one (``120 kt CAS``, ``61 m/s EAS``), kept as an SI text with its kind
    (``'61.733 m/s CAS'``) for :func:`flightdyn.simulation.trim_condition` to convert at the
    trim altitude."""
    from ..atmosphere import parse_airspeed
    if isinstance(v, bool):
        raise ValueError(describe("speed"))
    if isinstance(v, (int, float)) and v != 0:
        raise ValueError(f"{describe('speed')}, with its unit (a bare number is ambiguous), or a calibrated or "
                         f"equivalent airspeed such as '120 kt CAS'")
    try:
        value, kind = parse_airspeed(v)
    except InputError as exc:
        msg = exc.expected or describe("speed")
        raise ValueError(msg if "CAS" in msg else msg + " (or a calibrated or equivalent airspeed such as "
                         "'120 kt CAS')") from None
    return value if kind == "TAS" else f"{value!r} m/s {kind}"


#: a trim speed: TAS, or CAS / EAS written with the kind ('120 kt CAS')
TrimSpeed = Annotated[float | str, BeforeValidator(_trim_speed)]
Number = _quantity("dimensionless", allow_bare=True)
Vector3 = Annotated[tuple[Length, Length, Length], Field(description="[x, y, z] body axes")]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ReferenceSpec(_Strict):
    area: Area
    span: Length
    chord: Length
    point: Vector3 = (0.0, 0.0, 0.0)

    @field_validator("area", "span", "chord")
    @classmethod
    def _positive(cls, v):
        if v <= 0:
            raise ValueError("a positive value")
        return v


class MassSpec(_Strict):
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
            raise ValueError("a positive mass")
        return v


class PropulsionSpec(_Strict):
    type: Literal["constant", "propeller"]
    max_thrust: Force | None = None          # constant
    diameter: Length | None = None           # propeller
    rated_power: Power | None = None
    efficiency: Number = 0.8
    position: Vector3 = (0.0, 0.0, 0.0)
    angle: Angle = 0.0                        # thrust-line up-tilt
    toe: Angle = 0.0


class ControlLimitSpec(_Strict):
    min: Annotated[float, BeforeValidator(lambda v: v)]
    max: Annotated[float, BeforeValidator(lambda v: v)]
    description: str = ""


class LimitsSpec(_Strict):
    nz_max: Number = math.inf
    nz_min: Number = -math.inf


class AircraftSpec(_Strict):
    name: str
    description: str = ""
    reference: ReferenceSpec
    mass: MassSpec
    aerodynamics: dict[str, Any]
    propulsion: Annotated[list[PropulsionSpec], BeforeValidator(lambda v: [v] if isinstance(v, dict) else v)] = \
        Field(default_factory=list)
    controls: dict[str, dict[str, Any]] = Field(default_factory=dict)
    limits: LimitsSpec = LimitsSpec()
    sources: dict[str, str] | str | None = None


def _format_loc(loc) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in ("function-before[conv(), float]",) or str(part).startswith(("function-", "tuple[", "list[")):
            continue
        else:
            out += ("." if out else "") + str(part)
    return out


def _error_from_validation(file: str, exc: ValidationError, raw: Any) -> InputError:
    lines = []
    for err in exc.errors()[:5]:
        loc = _format_loc(err["loc"])
        kind = err["type"]
        value = err.get("input")
        if kind == "missing":
            lines.append(f"{file}: field '{loc}' is missing; it is required")
        elif kind == "extra_forbidden":
            parent = _format_loc(err["loc"][:-1])
            allowed = _allowed_keys(exc, err)
            hint = _suggest(str(err["loc"][-1]), allowed)
            lines.append(f"{file}: field '{loc}' is not a known key{' of ' + repr(parent) if parent else ''}"
                         f"{hint}")
        else:
            lines.append(f"{file}: field '{loc}': got {value!r}; expected {_expected(err)}")
    more = len(exc.errors()) - 5
    if more > 0:
        lines.append(f"... and {more} more problem(s)")
    e = InputError("\n".join(lines), file=file)
    return e


def _expected(err) -> str:
    """What a pydantic error expected, in words (not pydantic's own phrasing)."""
    kind, ctx = err["type"], err.get("ctx") or {}
    if kind == "literal_error":
        return f"one of {ctx.get('expected', '')}".replace("'", "")
    if kind in ("too_long", "too_short"):
        return "a list [x, y, z] of three values with units"
    if kind in ("tuple_type", "list_type"):
        return "a list [x, y, z] of three values with units"
    if kind in ("dict_type", "model_type", "model_attributes_type"):
        return "a mapping (key: value lines)"
    if kind in ("string_type",):
        return "a text string"
    if kind in ("float_type", "float_parsing", "int_type", "int_parsing"):
        return "a number"
    return err["msg"].removeprefix("Value error, ")


def _allowed_keys(exc, err) -> list[str]:
    # walk the pydantic model tree along the error location to list the allowed keys
    model = AircraftSpec if exc.title == "AircraftSpec" else ScenarioSpec
    for part in err["loc"][:-1]:
        if isinstance(part, int):
            continue
        f = model.model_fields.get(str(part))
        if f is None:
            return []
        ann = f.annotation
        cand = [a for a in getattr(ann, "__args__", (ann,)) if isinstance(a, type) and issubclass(a, BaseModel)]
        if not cand:
            return []
        model = cand[0]
    return list(model.model_fields)


def _suggest(name: str, allowed) -> str:
    """'; did you mean 'altitude'?' for the known key nearest ``name`` (similar spelling, or
    the one key that starts with an abbreviation such as 'alt'), else the known keys."""
    allowed = list(allowed)
    close = difflib.get_close_matches(name, allowed, n=1)
    if not close and len(name) >= 2:
        close = [a for a in allowed if str(a).lower().startswith(name.lower())]
        close = close if len(close) == 1 else []
    if close:
        return f"; did you mean '{close[0]}'?"
    if allowed:
        return f"; expected one of {', '.join(allowed)}"
    return ""


def read_yaml(path: Path, what: str) -> dict:
    """Read a YAML mapping with errors that name the file and line."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{path}: cannot read the file ({exc.strerror})") from None
    if not text.strip():
        raise InputError(f"{path}: the file is empty; expected {what} in YAML")
    try:
        data = load_yaml(text, str(path))     # a key written twice is an error, not "the last wins"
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


def _control_spec(file: str, name: str, data: Any) -> ControlSpec:
    field = f"controls.{name}"
    if not isinstance(data, dict):
        raise InputError(file=file, field=field, value=data, expected="a mapping with 'min' and 'max'")
    unknown = set(data) - {"min", "max", "description"}
    if unknown:
        k = sorted(unknown)[0]
        raise InputError(f"{file}: field '{field}.{k}' is not a known key{_suggest(k, ['min', 'max', 'description'])}")
    for key in ("min", "max"):
        if key not in data:
            raise InputError(f"{file}: field '{field}.{key}' is missing; it is required")
    throttle_like = name.startswith("throttle")
    if throttle_like:
        lo = to_si(data["min"], "dimensionless", field=f"{field}.min", file=file)
        hi = to_si(data["max"], "dimensionless", field=f"{field}.max", file=file)
        unit = "1"
    else:
        for key in ("min", "max"):
            v = data[key]
            if isinstance(v, (int, float)) and not isinstance(v, bool) and v != 0:
                raise InputError(file=file, field=f"{field}.{key}", value=v,
                                 expected="an angle with a unit, such as '25 deg'")
        lo = to_si(data["min"], "angle", field=f"{field}.min", file=file)
        hi = to_si(data["max"], "angle", field=f"{field}.max", file=file)
        unit = "rad"
    if lo >= hi:
        raise InputError(file=file, field=field, value={"min": data["min"], "max": data["max"]},
                         expected="min < max")
    return ControlSpec(name=name, min=lo, max=hi, unit=unit, description=str(data.get("description", "")))


def _engine_throttles(props: tuple, controls: dict, file: str) -> tuple:
    """A throttle per engine for a ``propulsion:`` list of two or more: engine k runs at
    ``throttle`` x ``throttle_k`` (declared here, 0..1, neutral 1 = running, unless the file
    declares it); a ``throttle_k`` with no engine k would do nothing and is an error."""
    import re
    from dataclasses import replace
    n = len(props) if len(props) > 1 else 0
    for name in controls:
        m = re.fullmatch(r"throttle_(\d+)", name)
        if m and not 1 <= int(m.group(1)) <= n:
            raise InputError(file=file, field=f"controls.{name}", value=name,
                             expected=(f"a throttle of one of the {n} engines (throttle_1 .. throttle_{n})" if n else
                                       "an engine's own throttle, which only a propulsion list of two or more "
                                       "engines has (this aircraft has "
                                       f"{len(props) or 'no'} engine{'s' if len(props) != 1 else ''}); "
                                       "'throttle' moves the engine"))
    if not n:
        return props
    for k in range(1, n + 1):
        name = f"throttle_{k}"
        spec = controls.get(name)
        controls[name] = (ControlSpec(name, 0.0, 1.0, unit="1", neutral=1.0,
                                      description=f"engine {k}: its share of the throttle (1 running, 0 off)")
                          if spec is None else replace(spec, neutral=1.0))
    return tuple(replace(e, throttle_control=f"throttle_{k + 1}") for k, e in enumerate(props))


def _engine(spec: PropulsionSpec, file: str, field: str):
    pos = np.asarray(spec.position, dtype=float)
    d = thrust_direction(spec.angle, spec.toe)
    if spec.type == "constant":
        if spec.max_thrust is None or spec.max_thrust < 0:
            raise InputError(file=file, field=f"{field}.max_thrust", value=spec.max_thrust,
                             expected="a non-negative force such as '500 lbf' for type 'constant'")
        return ConstantThrust(spec.max_thrust, pos, d)
    for key in ("diameter", "rated_power"):
        val = getattr(spec, key)
        if val is None or val <= 0:
            raise InputError(file=file, field=f"{field}.{key}", value=val,
                             expected=f"a positive {key.replace('_', ' ')} for type 'propeller'")
    if not 0 < spec.efficiency <= 1:
        raise InputError(file=file, field=f"{field}.efficiency", value=spec.efficiency, expected="0 < efficiency <= 1")
    return MomentumPropeller(spec.diameter, spec.rated_power, spec.efficiency, pos, d)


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
        raise InputError(file=file, field="aerodynamics.tail", value=tail,
                         expected="rotary aerodynamics built from a spin geometry (aerodynamics: {model: rotary, "
                                  "spin_geometry: ...}) to build with another tail")
    ac = aircraft_from_mapping(dict(raw, aerodynamics=dict(aero, tail=int(tail))), file, path, name=name_or_path)
    return dataclasses.replace(ac, name=f"{ac.name} (tail {int(tail)})")


def aircraft_from_mapping(raw: dict, file: str, path: Path, name: str | Path | None = None) -> Aircraft:
    """The aircraft of an aircraft file's mapping ``raw`` (as read from the file ``path``,
    named ``file`` in messages; relative paths inside resolve against its folder): what
    :func:`load_aircraft` returns for that file, for a mapping changed in Python (a
    Monte Carlo member's dispersed parameters).  ``name``: how the user named it (messages)."""
    path = Path(path)
    name_or_path = file if name is None else name
    if isinstance(raw, dict) and "morphing" in raw and "reference" not in raw:
        from ..morphing.aircraft import from_mapping   # a morphing vehicle: docs/morphing.md
        return from_mapping(raw, file, path)
    if looks_like_scenario(raw):
        raise InputError(f"{file}: this is a scenario file, not an aircraft; run it with "
                         f"'flightdyn simulate {name_or_path}' (or flightdyn.run_scenario in Python)")
    if "reference" not in raw and set(raw) & {"surfaces", "surface", "Sref"}:
        raise InputError(f"{file}: this is a geometry file, not an aircraft; use 'flightdyn vlm {name_or_path}', "
                         f"or an aircraft file with aerodynamics: {{model: vlm, geometry: ...}}")
    try:
        spec = AircraftSpec.model_validate(raw)
    except ValidationError as exc:
        err = _error_from_validation(file, exc, raw)
        if isinstance(raw.get("propulsion"), dict):   # one engine: no [0] in its field names
            err = InputError(str(err).replace("'propulsion[0]", "'propulsion").replace("'propulsion.0.", "'propulsion."),
                             file=file)
        raise err from None

    m = spec.mass
    I = inertia_tensor(m.Ixx, m.Iyy, m.Izz, m.Ixy, m.Ixz, m.Iyz)
    why = check_inertia(I)
    if why:
        raise InputError(file=file, field="mass",
                         value={k: getattr(m, k) for k in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")},
                         expected=f"a physically possible inertia tensor: {why}")
    mass = ConstantMass(m.mass, m.cg, I)
    r = spec.reference
    ref = Reference(r.area, r.span, r.chord, tuple(r.point))
    ctx = BuildContext(file=file, base_dir=path.parent, reference=ref)
    aero = build_aero_model(dict(spec.aerodynamics), ctx)

    single = isinstance(raw.get("propulsion"), dict)
    props = tuple(_engine(e, file, "propulsion" if single else f"propulsion[{i}]")
                  for i, e in enumerate(spec.propulsion))
    controls = {name: _control_spec(file, name, data) for name, data in spec.controls.items()}
    if props and "throttle" not in controls:
        controls["throttle"] = ControlSpec("throttle", 0.0, 1.0, unit="1")
    props = _engine_throttles(props, controls, file)
    # the aero model and the controls are both known: a derivative of an undeclared control
    # is an error (it would be dropped), derivatives unlike any airplane's are warnings
    from ..aero.checks import check_control_derivatives, derivative_warnings
    check_control_derivatives(aero, spec.aerodynamics, controls, file)
    for msg in derivative_warnings(aero, spec.aerodynamics, file):
        warnings.warn(msg, UserWarning, stacklevel=2)
    lim = spec.limits
    if lim.nz_min >= lim.nz_max:
        raise InputError(file=file, field="limits", value={"nz_min": lim.nz_min, "nz_max": lim.nz_max},
                         expected="nz_min < nz_max")
    return Aircraft(name=spec.name, reference=ref, mass=mass, aero=aero, propulsion=props, controls=controls,
                    limits=Limits(lim.nz_min, lim.nz_max), description=spec.description, source=str(path))


# --------------------------------------------------------------------------- scenarios

class TrimInitial(_Strict):
    """A trim start, the keys of ``simulate(trim=...)``; a missing speed or altitude is the
    aircraft's default start (``simulation.default_start``)."""
    speed: TrimSpeed | None = None      # true airspeed, or '120 kt CAS' / '61 m/s EAS'
    altitude: Length | None = None
    gamma: Angle | None = None          # flight-path angle (climb)
    bank: Angle | None = None           # coordinated turn
    sideslip: Angle | None = None       # steady-heading sideslip
    heading: Angle = 0.0
    #: controls the trim holds where given (a flap, an engine's own throttle: throttle_2: 0)
    controls: dict[str, Any] = Field(default_factory=dict)


class StateInitial(_Strict):
    north: Length = 0.0
    east: Length = 0.0
    altitude: Length
    u: Speed
    v: Speed = 0.0
    w: Speed = 0.0
    p: _quantity("angular_rate") = 0.0
    q: _quantity("angular_rate") = 0.0
    r: _quantity("angular_rate") = 0.0
    phi: Angle = 0.0
    theta: Angle = 0.0
    psi: Angle = 0.0
    controls: dict[str, Any] = Field(default_factory=dict)


class InitialSpec(_Strict):
    trim: TrimInitial | None = None
    state: StateInitial | None = None


class GustSpec(_Strict):
    """A 1-cosine discrete gust (dynamics.OneMinusCosineGust)."""
    amplitude: Speed
    start: Time
    duration: Time
    direction: tuple[Number, Number, Number] = (0.0, 0.0, -1.0)

    @field_validator("duration")
    @classmethod
    def _positive(cls, v):
        if v <= 0:
            raise ValueError("a positive duration")
        return v

    @field_validator("direction")
    @classmethod
    def _unit(cls, v):
        n = math.sqrt(sum(c * c for c in v))
        if n == 0:
            raise ValueError("a non-zero direction vector [north, east, down]")
        return tuple(c / n for c in v)


class TurbulenceSpec(_Strict):
    """Continuous turbulence of MIL-F-8785C (flightdyn.turbulence.Turbulence): an intensity
    (light, moderate, severe), or a probability of exceedance and/or the wind at 20 ft."""
    model: Literal["dryden", "von-karman"] = "dryden"
    intensity: Literal["light", "moderate", "severe"] | None = None
    probability: Number | None = None
    wind_20ft: Speed | None = None
    seed: int = 0

    @field_validator("probability")
    @classmethod
    def _fig7(cls, v):
        from ..turbulence import PROBABILITIES
        if v is not None and not any(abs(v - p) <= 1e-9 * p for p in PROBABILITIES):
            raise ValueError("one of the probabilities of exceedance of MIL-F-8785C fig. 7: "
                             + ", ".join(f"{p:g}" for p in PROBABILITIES) + " (light 1e-2, moderate 1e-3, severe 1e-5)")
        return v

    @field_validator("seed")
    @classmethod
    def _seed(cls, v):
        if v < 0:
            raise ValueError("a non-negative whole number")
        return v

    def build(self, file: str | None = None, field: str = "wind.turbulence"):
        """The :class:`flightdyn.turbulence.Turbulence` it describes."""
        from ..turbulence import Turbulence
        try:
            return Turbulence(self.model, intensity=self.intensity, probability=self.probability,
                              wind_20ft=self.wind_20ft, seed=self.seed)
        except InputError as exc:
            raise InputError(file=file, field=field, value=exc.value, expected=exc.expected) from None


class WindSpec(_Strict):
    north: Speed = 0.0
    east: Speed = 0.0
    down: Speed = 0.0
    gust: GustSpec | None = None
    turbulence: TurbulenceSpec | None = None


class StopSpec(_Strict):
    altitude_min: Length = 0.0
    altitude_max: Length = 32000.0
    nz_max: Number | None = None
    nz_min: Number | None = None
    speed_max: Speed = 300.0
    rate_max: _quantity("angular_rate") = 50.0


class ScenarioSpec(_Strict):
    aircraft: str | None = None
    description: str = ""
    initial: InitialSpec = InitialSpec(trim=None)
    inputs: dict[str, Any] = Field(default_factory=dict)
    duration: Time | None = None        # None: simulation.DEFAULT_DURATION
    dt: Time = 0.01
    integrator: Literal["rk4", "adaptive"] = "rk4"
    rtol: Number = 1e-8
    atol: Number = 1e-8
    wind: WindSpec = WindSpec()
    stop: StopSpec = StopSpec()
    output_rate: _quantity("frequency") | None = None
    #: controller blocks (flightdyn.controllers.from_spec checks them against the aircraft)
    controllers: list[Any] = Field(default_factory=list)
    #: configuration schedule (flightdyn.configuration.schedule_from_spec)
    config: dict[str, Any] | None = None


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
    try:
        spec = ScenarioSpec.model_validate(raw)
    except ValidationError as exc:
        raise _error_from_validation(file, exc, raw) from None
    if spec.initial.trim is not None and spec.initial.state is not None:
        raise InputError(file=file, field="initial", value=raw.get("initial"),
                         expected="either 'trim' or 'state', not both")
    if spec.duration is not None and spec.duration <= 0:
        raise InputError(file=file, field="duration", value=raw.get("duration"), expected="a positive duration")
    from ..simulation import DEFAULT_DURATION
    duration = DEFAULT_DURATION if spec.duration is None else spec.duration
    if spec.dt <= 0 or spec.dt > duration:
        raise InputError(file=file, field="dt", value=raw.get("dt", "0.01 s (default)"),
                         expected=f"a time step with 0 < dt <= duration ({duration:g} s)")
    if spec.aircraft and not Path(spec.aircraft).is_absolute() and (path.parent / spec.aircraft).exists():
        spec = spec.model_copy(update={"aircraft": str(path.parent / spec.aircraft)})
    return spec, file
