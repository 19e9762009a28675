"""Units at the edges: parse '184 ft^2', '5 deg', '2750 lb' into SI floats.

One pint registry for the package.  ``lb`` is read as pound-mass in a mass field and as
pound-force in a force field (pint's ``lbf``), because that is what people type.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import pint

from .errors import InputError


def _registry() -> pint.UnitRegistry:
    """pint's registry, its parsed definitions cached on disk (pint's own cache, in the
    user cache folder: about 0.2 s less at every start); without a writable cache folder,
    the plain registry."""
    try:
        return pint.UnitRegistry(autoconvert_offset_to_baseunit=True, cache_folder=":auto:")
    except Exception:  # no cache folder, an unreadable cache: parse the definitions again
        return pint.UnitRegistry(autoconvert_offset_to_baseunit=True)


ureg = _registry()
ureg.define("slug_ft2 = slug * foot ** 2")

# name -> (pint dimensionality string, SI unit to convert to)
DIMENSIONS: dict[str, str] = {
    "length": "m",
    "area": "m^2",
    "mass": "kg",
    "inertia": "kg*m^2",
    "force": "N",
    "power": "W",
    "speed": "m/s",
    "angle": "rad",
    "angular_rate": "rad/s",
    "time": "s",
    "density": "kg/m^3",
    "dimensionless": "",
    "acceleration": "m/s^2",
    "per_angle": "1/rad",
    "frequency": "Hz",
    "pressure": "Pa",
}


@lru_cache(maxsize=None)
def _si_unit(dimension: str):
    return ureg.Unit(DIMENSIONS[dimension]) if DIMENSIONS[dimension] else ureg.dimensionless


#: exponent the angle units must have in a value of this kind ("5 deg", "0.08 1/deg", "10 deg/s")
_ANGULAR = ("angle", "per_angle", "angular_rate")
_ANGLE_EXPONENT = {"angle": 1, "per_angle": -1, "angular_rate": 1}
_ANGLE_UNIT_NAMES = {
    "radian",
    "degree",
    "arcminute",
    "arcsecond",
    "turn",
    "revolution",
    "gradian",
    "milliradian",
    "microradian",
}
_HUMAN = {"per_angle": "per-angle coefficient", "angular_rate": "angular rate", "dimensionless": "number"}


def article(word: str) -> str:
    """A word with its indefinite article.

    Parameters
    ----------
    word : str

    Returns
    -------
    str
        ``'an area'``, ``'a length'``.

    Examples
    --------
    >>> from flightdyn.units import article
    >>> article("angle"), article("speed")
    ('an angle', 'a speed')
    """
    return ("an " if word[:1].lower() in "aeiou" else "a ") + word


#: an example of a value of each dimension, for the error messages
_EXAMPLES = {
    "length": "5.7 ft",
    "area": "184 ft^2",
    "mass": "2750 lb",
    "inertia": "1048 slug*ft^2",
    "force": "500 lbf",
    "power": "285 hp",
    "speed": "176 ft/s",
    "angle": "5 deg",
    "time": "1 s",
    "frequency": "10 Hz",
    "angular_rate": "10 deg/s",
    "density": "1.225 kg/m^3",
    "per_angle": "4.44 1/rad",
    "acceleration": "9.81 m/s^2",
}


def describe(dimension: str) -> str:
    """A person's name for a dimension, with an example (the words of the error messages).

    Parameters
    ----------
    dimension : str
        A key of :data:`DIMENSIONS`.

    Returns
    -------
    str

    Examples
    --------
    >>> from flightdyn.units import describe
    >>> describe("area")
    "an area such as '184 ft^2'"
    """
    name = _HUMAN.get(dimension, dimension.replace("_", " "))
    ex = _EXAMPLES.get(dimension)
    return article(name) + (f" such as '{ex}'" if ex else "")


def _angle_exponent(q) -> int:
    return int(sum(exp for name, exp in q.unit_items() if name in _ANGLE_UNIT_NAMES))


def to_si(
    value: Any, dimension: str, *, field: str | None = None, file: str | None = None, default_unit: str | None = None
) -> float:
    """A number or a text with its unit, as an SI float.

    pint treats angles as dimensionless, so angle units are checked separately: an angle
    must carry an angle unit, a per-angle derivative 1/angle, and no other quantity may
    carry one ('-0.683 deg' is not a valid Cma).  ``lb`` is pound-mass in a mass and
    pound-force in a force.

    Parameters
    ----------
    value : float or str
        A number, or a text ``'<number> <unit>'`` such as ``'184 ft^2'``.
    dimension : str
        What it is, a key of :data:`DIMENSIONS` (``'length'``, ``'speed'``, ``'angle'``, ...).
    field, file : str, optional
        Where the value comes from, for the error message.
    default_unit : str, optional
        The unit of a bare number; SI (angles in radians) by default.

    Returns
    -------
    float
        The value in SI units; never NaN or infinity.

    Raises
    ------
    flightdyn.errors.InputError
        Naming the field, the value and the expected dimension.

    Examples
    --------
    >>> from flightdyn.units import to_si
    >>> round(to_si("184 ft^2", "area"), 4)
    17.0942
    >>> round(to_si("2750 lb", "mass"), 2), round(to_si("5 deg", "angle"), 6)
    (1247.38, 0.087266)
    >>> to_si("5 deg", "length")
    Traceback (most recent call last):
    ...
    flightdyn.errors.InputError: ...
    """
    expected = "a finite value: " + describe(dimension)

    def bad_unit() -> InputError:
        return InputError(
            file=file, field=field, value=value, expected=f"{describe(dimension)} (the unit has the wrong dimension)"
        )

    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise InputError(file=file, field=field, value=value, expected=expected)
    try:
        if isinstance(value, str) and not _is_plain_number(value.strip()):
            kind, out = _parse_si_text(value, dimension)
            if kind == "unit":
                raise bad_unit()
            if kind == "value":
                raise InputError(file=file, field=field, value=value, expected=expected)
        else:
            number = float(value)
            out = (
                float(ureg.Quantity(number, default_unit).to(_si_unit(dimension)).magnitude) if default_unit else number
            )
    except InputError:
        raise
    except pint.DimensionalityError:
        raise bad_unit() from None
    except Exception:
        raise InputError(file=file, field=field, value=value, expected=expected) from None
    if not math.isfinite(out):
        raise InputError(file=file, field=field, value=value, expected=expected)
    return out


def _parse_si_text(value: str, dimension: str) -> tuple[str, float]:
    """:func:`_parse_text`, with a short way for a number followed by a unit that is the SI
    unit of the dimension (factor exactly 1, no offset: the texts a Monte Carlo writes for
    its sampled values, a new text for every run): the number itself, as pint gives it."""
    number, _, unit = value.strip().partition(" ")
    if unit and _is_si_unit(unit.strip(), dimension):
        try:
            return "ok", float(number)
        except ValueError:
            pass
    return _parse_text(value, dimension)


@lru_cache(maxsize=512)
def _is_si_unit(unit: str, dimension: str) -> bool:
    """Whether ``unit`` converts to the dimension's SI unit with factor exactly 1 and no
    offset."""
    return _parse_text(f"1 {unit}", dimension) == ("ok", 1.0) and _parse_text(f"2 {unit}", dimension) == ("ok", 2.0)


@lru_cache(maxsize=8192)
def _parse_text(value: str, dimension: str) -> tuple[str, float]:
    """('ok', SI value), ('unit', nan) for a unit of the wrong dimension, or ('value', nan)
    for a text pint cannot read: the parse of :func:`to_si`, remembered (a file read many
    times, a Monte Carlo's members, parses each text once)."""
    try:
        text = value.strip().replace("^", "**")
        if dimension == "force":
            text = _lb_as_force(text)
        q: Any = ureg.Quantity(text)
        if isinstance(q, (int, float)):
            q = ureg.Quantity(float(q))
        want = _ANGLE_EXPONENT.get(dimension, 0)
        got = _angle_exponent(q)
        if got not in ({0, want} if dimension == "angular_rate" else {want}):
            return "unit", math.nan
        if q.dimensionless and DIMENSIONS[dimension] and dimension not in _ANGULAR:
            return "unit", math.nan
        return "ok", float(q.to(_si_unit(dimension)).magnitude)
    except pint.DimensionalityError:
        return "unit", math.nan
    except Exception:
        return "value", math.nan


def _is_plain_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def _lb_as_force(text: str) -> str:
    import re

    return re.sub(r"\blb\b", "lbf", text)


def parse_cli_quantity(text: str, dimension: str, name: str, default_unit: str | None = None) -> float:
    """A number typed on the command line, e.g. ``--speed '176 ft/s'``, as an SI float.

    Parameters
    ----------
    text : str
        The argument; a bare number is in ``default_unit`` (SI by default).
    dimension : str
        As for :func:`to_si`.
    name : str
        The option's name, for the error message.
    default_unit : str, optional
        The unit of a bare number.

    Returns
    -------
    float
        The SI value.

    Examples
    --------
    >>> from flightdyn.units import parse_cli_quantity
    >>> round(parse_cli_quantity("176 ft/s", "speed", "--speed"), 4), parse_cli_quantity("50", "speed", "--speed")
    (53.6448, 50.0)
    """
    return to_si(
        text if not _is_plain_number(text) else float(text),
        dimension,
        field=name,
        file="argument",
        default_unit=default_unit,
    )
