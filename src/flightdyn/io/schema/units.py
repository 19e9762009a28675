"""Field types that carry a unit: a file's ``'184 ft^2'`` validated into an SI float.

Each type converts with :func:`flightdyn.units.to_si` and says, when it cannot, what it
expected ("an area such as '184 ft^2' (the unit has the wrong dimension)").  A bare number
is refused where the dimension has a unit (it is ambiguous), unless the type says how to
read it.  :class:`Dim` marks each type with its dimension, so the dimension of any field
of a file can be read from the schema (:func:`dimension_of`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

from pydantic import BeforeValidator, Field, ValidationInfo

from ...errors import InputError
from ...units import DIMENSIONS, describe, to_si
from .errors import Expect, Problem


class Dim:
    """Annotation metadata: the dimension of a unit-carrying field (``"length"``)."""

    def __init__(self, dimension: str):
        self.dimension = dimension

    def __repr__(self) -> str:
        return f"Dim({self.dimension!r})"


def quantity(dimension: str, *, bare: str = "refuse", bare_expected: str | None = None):
    """A pydantic field type: a value with a unit of ``dimension``, converted to an SI float.

    Parameters
    ----------
    dimension : str
        A dimension of :data:`flightdyn.units.DIMENSIONS` (``"length"``, ``"angle"``, ...).
    bare : str, optional
        How a bare number reads: ``"refuse"`` (the default: an error where the dimension
        has a unit, unless it is zero; true/false refused), ``"si"`` (in SI, as
        :func:`~flightdyn.units.to_si` reads it: angles in radians), or a unit (``"deg"``).
    bare_expected : str, optional
        With ``bare="refuse"``: the expectation a refused bare number is told.

    Returns
    -------
    type
        ``Annotated[float, ...]`` for a pydantic model field.

    Examples
    --------
    >>> from pydantic import TypeAdapter
    >>> round(TypeAdapter(quantity("length")).validate_python("5.7 ft"), 4)
    1.7374
    >>> TypeAdapter(quantity("angle", bare="deg")).validate_python(90) == math.pi / 2
    True
    """
    unitful = bool(DIMENSIONS[dimension])

    def conv(v):
        if bare == "refuse":
            if isinstance(v, bool):
                raise ValueError(describe(dimension))
            if isinstance(v, (int, float)) and unitful and v != 0:
                if bare_expected:
                    raise ValueError(bare_expected)
                if not math.isfinite(v):
                    raise ValueError(f"a finite value: {describe(dimension)}")
                raise ValueError(f"{describe(dimension)}, with its unit (a bare number is ambiguous)")
        try:
            return to_si(v, dimension, default_unit=None if bare in ("refuse", "si") else bare)
        except InputError as exc:
            raise ValueError(exc.expected or describe(dimension)) from None

    return Annotated[float, BeforeValidator(conv), Dim(dimension)]


Length = quantity("length")
Area = quantity("area")
Mass = quantity("mass")
Inertia = quantity("inertia")
Force = quantity("force")
Power = quantity("power")
Speed = quantity("speed")
Angle = quantity("angle")
Time = quantity("time")
AngularRate = quantity("angular_rate")
Frequency = quantity("frequency")
#: a dimensionless number (bare; true/false refused)
Number = quantity("dimensionless")
#: a dimensionless coefficient read as :func:`~flightdyn.units.to_si` reads it
Coefficient = quantity("dimensionless", bare="si")
#: a derivative per angle ('0.08 1/deg'); bare: per radian
PerAngle = quantity("per_angle", bare="si")
#: a body-axes vector [x, y, z] of lengths
Vector3 = Annotated[
    tuple[Length, Length, Length],
    Field(description="[x, y, z] body axes"),
    Expect("a list [x, y, z] of three values with units"),
]


def _trim_speed(v):
    """A trim speed: a true airspeed with its unit (SI float out), or a calibrated or
    equivalent one (``120 kt CAS``, ``61 m/s EAS``), kept as an SI text with its kind
    (``'61.733 m/s CAS'``) for :func:`flightdyn.simulation.trim_condition` to convert at the
    trim altitude."""
    from ...atmosphere import parse_airspeed

    if isinstance(v, bool):
        raise ValueError(describe("speed"))
    if isinstance(v, (int, float)) and v != 0:
        raise ValueError(
            f"{describe('speed')}, with its unit (a bare number is ambiguous), or a calibrated or "
            f"equivalent airspeed such as '120 kt CAS'"
        )
    try:
        value, kind = parse_airspeed(v)
    except InputError as exc:
        msg = exc.expected or describe("speed")
        raise ValueError(
            msg if "CAS" in msg else msg + " (or a calibrated or equivalent airspeed such as '120 kt CAS')"
        ) from None
    return value if kind == "TAS" else f"{value!r} m/s {kind}"


#: a trim speed: TAS, or CAS / EAS written with the kind ('120 kt CAS')
TrimSpeed = Annotated[float | str, BeforeValidator(_trim_speed), Dim("speed")]


def _existing_file(v, info: ValidationInfo):
    if not isinstance(v, str) or not v:
        raise Problem("a file path")
    p = Path(v)
    if not p.is_absolute():
        p = Path((info.context or {}).get("base_dir", ".")) / p
    if not p.exists():
        raise Problem(f"an existing file (looked for {p})")
    return p


#: a file named relative to the file that names it (validation context ``base_dir``);
#: validated into the absolute :class:`~pathlib.Path` of an existing file
ExistingFile = Annotated[Any, BeforeValidator(_existing_file)]


def dimension_of(model, path: tuple, raw: Any = None) -> str | None:
    """The dimension of the field at ``path`` of a file validated by ``model``.

    Parameters
    ----------
    model : pydantic model class
        The file's schema (:class:`~flightdyn.io.schema.AircraftSpec`, ...).
    path : tuple
        Keys and list indices (``("propulsion", 0, "diameter")``).
    raw : object, optional
        The file's data, for a section whose schema depends on its value (``aerodynamics``).

    Returns
    -------
    str or None
        The dimension (``"length"``), or None for a field without one.

    Examples
    --------
    >>> from flightdyn.io.schema import AircraftSpec
    >>> dimension_of(AircraftSpec, ("mass", "cg", 1))
    'length'
    >>> dimension_of(AircraftSpec, ("aerodynamics", "Cmde"), {"aerodynamics": {"model": "derivatives"}})
    'per_angle'
    """
    from .errors import _annotation_at, _metadata

    found = _metadata(_annotation_at(model, tuple(path), raw), Dim)
    return None if found is None else found.dimension
