"""The morphing MAV's design description and its configuration (the four sweep angles).

A vehicle is read from a YAML file with a ``morphing:`` section (the bundled
``morphing-mav``, ``src/flightdyn/examples/morphing_mav.yaml``, is the vehicle of Grant,
*Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis,
University of Florida, 2009).  Lengths accept units ('3 cm', '13.5 in'); everything is SI
inside.  Coordinates are in AVL geometry axes (x aft, y right, z up) with the origin at the
wing root leading edge on the centreline, which is the origin of the thesis's Table 3-8.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

from ..errors import InputError

#: configuration variable names, in the thesis's order (Grant 2009, sec. 3.2.2):
#: right inboard, right outboard, left inboard, left outboard
CONFIG_NAMES = ("mu1", "mu2", "mu3", "mu4")
CONFIG_MEANING = {
    "mu1": "right inboard sweep",
    "mu2": "right outboard sweep",
    "mu3": "left inboard sweep",
    "mu4": "left outboard sweep",
}


@dataclass(frozen=True)
class WingDesign:
    """The wing of a morphing vehicle (each side), AVL geometry axes, SI.

    Parameters
    ----------
    shoulder_y : float
        The shoulder joint (leading-edge spar pivot) from the centreline [m].
    inboard_length, outboard_length : float
        Shoulder to elbow and elbow to tip along the spar [m].
    chord : float
        The constant chord, perpendicular to the spar [m].
    z : float
        The wing plane [m].
    incidence : float
        [rad].
    naca : str
        The NACA 4-digit mean line.
    spar_fraction : float
        The share of a section's mass in its leading-edge spar.
    feathers : bool
        Whether the gaps at the joints are filled (fans of radius = chord).
    aileron_hinge : float
        The hinge chord fraction of the (modelling) aileron.
    n_chord : int
        Chordwise vortices.
    strip_width : float
        The spanwise vortex spacing target [m].
    """

    shoulder_y: float  # m, shoulder joint (leading-edge spar pivot) from the centreline
    inboard_length: float  # m, shoulder to elbow along the spar
    outboard_length: float  # m, elbow to tip along the spar
    chord: float  # m, constant chord (perpendicular to the spar)
    z: float  # m, wing plane
    incidence: float  # rad
    naca: str  # NACA 4-digit mean line
    spar_fraction: float  # share of a section's mass in its leading-edge spar
    feathers: bool  # gaps at the joints filled (fans of radius = chord)
    aileron_hinge: float  # hinge chord fraction of the (modelling) aileron
    n_chord: int
    strip_width: float  # m, spanwise vortex spacing target

    @property
    def elbow_y(self) -> float:
        """The elbow joint from the centreline, unswept [m]."""
        return self.shoulder_y + self.inboard_length

    @property
    def semi_span(self) -> float:
        """The unswept semi-span [m]."""
        return self.shoulder_y + self.inboard_length + self.outboard_length

    @property
    def mass_centroid(self) -> float:
        """Chord fraction of a wing section's mass centroid: a uniform skin (centroid at half
        chord) carrying ``spar_fraction`` of the mass in the leading-edge spar."""
        return 0.5 * (1.0 - self.spar_fraction)


@dataclass(frozen=True)
class TailDesign:
    """A tail surface of a morphing vehicle, AVL geometry axes, SI.

    Parameters
    ----------
    span : float
        Tip to tip (horizontal) or height (vertical) [m].
    chord : float
        [m].
    x_centroid : float
        The area centroid (= Table 3-8 mass centroid) [m].
    z : float
        The plane (horizontal) or root (vertical) [m].
    incidence : float
        [rad].
    hinge : float
        The elevator / rudder hinge chord fraction.
    n_chord, n_span : int
        Vortices.
    """

    span: float  # m, tip to tip (horizontal) or height (vertical)
    chord: float  # m
    x_centroid: float  # m, area centroid (= Table 3-8 mass centroid)
    z: float  # m, plane (horizontal) or root (vertical)
    incidence: float  # rad
    hinge: float  # elevator / rudder hinge chord fraction
    n_chord: int
    n_span: int

    @property
    def x_le(self) -> float:
        """The leading edge [m]."""
        return self.x_centroid - 0.5 * self.chord


@dataclass(frozen=True)
class FuselageDesign:
    """The fuselage of a morphing vehicle: ``length``, ``width`` and ``x_nose`` [m]."""

    length: float
    width: float
    x_nose: float


@dataclass(frozen=True)
class MassDesign:
    """The wing masses of a morphing vehicle: ``wing_mass`` [kg] each, ``inboard_fraction`` on its inboard section."""

    wing_mass: float  # kg, each wing
    inboard_fraction: float  # share of a wing's mass on its inboard section


@dataclass(frozen=True)
class Vehicle:
    """A multi-joint morphing vehicle (:func:`load_vehicle`).

    Parameters
    ----------
    name, description : str
    joint_range : float
        |mu_i| <= joint_range [rad].
    wing : WingDesign
    htail, vtail : TailDesign
    fuselage : FuselageDesign
    mass : MassDesign
    source : str, optional
        Its file.
    sources : mapping, optional
        Where its values come from, by field.

    Examples
    --------
    >>> from flightdyn.morphing.vehicle import vehicle
    >>> v = vehicle()
    >>> round(v.wing.semi_span, 4), v.joint_range > 0.5
    (0.402, True)
    """

    name: str
    description: str
    joint_range: float  # rad, |mu_i| <= joint_range
    wing: WingDesign
    htail: TailDesign
    vtail: TailDesign
    fuselage: FuselageDesign
    mass: MassDesign
    source: str = ""
    sources: Mapping[str, str] | None = None


# ----------------------------------------------------------------------------- loading
def _get(d: Mapping, key: str, file: str, field: str, default: Any = ...):
    if not isinstance(d, Mapping):
        raise InputError(file=file, field=field.rsplit(".", 1)[0], value=d, expected="a mapping")
    if key not in d:
        if default is ...:
            raise InputError(file=file, field=field, value=None, expected="a value (the field is missing)")
        return default
    return d[key]


def _length(d, key, file, sect, default=..., positive=True) -> float:
    from ..units import to_si

    field = f"morphing.{sect}.{key}"
    v = to_si(_get(d, key, file, field, default), "length", field=field, file=file, default_unit="m")
    if positive and not v > 0:
        raise InputError(file=file, field=field, value=v, expected="a positive length")
    return v


def _angle(d, key, file, sect, default=...) -> float:
    from ..units import to_si

    field = f"morphing.{sect}.{key}"
    return to_si(_get(d, key, file, field, default), "angle", field=field, file=file, default_unit="deg")


def _fraction(d, key, file, sect, default=..., lo=0.0, hi=1.0) -> float:
    field = f"morphing.{sect}.{key}"
    v = _get(d, key, file, field, default)
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise InputError(file=file, field=field, value=v, expected=f"a number from {lo} to {hi}") from None
    if not (math.isfinite(f) and lo <= f <= hi):
        raise InputError(file=file, field=field, value=v, expected=f"a number from {lo} to {hi}")
    return f


def _count(d, key, file, sect, default) -> int:
    field = f"morphing.{sect}.{key}"
    v = _get(d, key, file, field, default)
    if isinstance(v, bool) or not isinstance(v, int) or v < 1:
        raise InputError(file=file, field=field, value=v, expected="a positive whole number")
    return v


def vehicle_from_mapping(raw: Mapping, source: str = "vehicle") -> Vehicle:
    """A vehicle from the parsed YAML of a vehicle file (``examples/morphing_mav.yaml``).

    Parameters
    ----------
    raw : mapping
        The file's mapping, with its ``morphing:`` section.
    source : str, optional
        The file, for the error messages.

    Returns
    -------
    Vehicle

    Raises
    ------
    flightdyn.errors.InputError
        Naming the field: a missing or malformed value.
    """
    from ..units import to_si

    file = source
    if not isinstance(raw, Mapping) or not isinstance(raw.get("morphing"), Mapping):
        raise InputError(
            file=file,
            field="morphing",
            value=None if not isinstance(raw, Mapping) else raw.get("morphing"),
            expected="a 'morphing:' section (wing, horizontal_tail, vertical_tail, fuselage, mass)",
        )
    m = raw["morphing"]
    jr = to_si(
        _get(m, "joint_range", file, "morphing.joint_range", "30 deg"),
        "angle",
        field="morphing.joint_range",
        file=file,
        default_unit="deg",
    )
    if not 0 < jr < math.radians(80):
        raise InputError(
            file=file,
            field="morphing.joint_range",
            value=math.degrees(jr),
            expected="a joint range between 0 and 80 deg",
        )
    w = _get(m, "wing", file, "morphing.wing")
    naca = str(_get(w, "naca", file, "morphing.wing.naca", "0000")).strip()
    if len(naca) != 4 or not naca.isdigit():
        raise InputError(
            file=file, field="morphing.wing.naca", value=naca, expected="a 4-digit NACA code such as '3403'"
        )
    wing = WingDesign(
        shoulder_y=_length(w, "shoulder_y", file, "wing"),
        inboard_length=_length(w, "inboard_length", file, "wing"),
        outboard_length=_length(w, "outboard_length", file, "wing"),
        chord=_length(w, "chord", file, "wing"),
        z=_length(w, "z", file, "wing", 0.0, positive=False),
        incidence=_angle(w, "incidence", file, "wing", 0.0),
        naca=naca,
        spar_fraction=_fraction(w, "spar_fraction", file, "wing", 0.0),
        feathers=bool(_get(w, "feathers", file, "morphing.wing.feathers", True)),
        aileron_hinge=_fraction(w, "aileron_hinge", file, "wing", 0.75, lo=0.05, hi=0.95),
        n_chord=_count(w, "n_chord", file, "wing", 6),
        strip_width=_length(w, "strip_width", file, "wing", 0.016),
    )

    def tail(key, vertical):
        sect = key
        t = _get(m, key, file, f"morphing.{key}")
        return TailDesign(
            span=_length(t, "height" if vertical else "span", file, sect),
            chord=_length(t, "chord", file, sect),
            x_centroid=_length(t, "x_centroid", file, sect, positive=False),
            z=_length(t, "z_root" if vertical else "z", file, sect, 0.0, positive=False),
            incidence=0.0 if vertical else _angle(t, "incidence", file, sect, 0.0),
            hinge=_fraction(t, "rudder_hinge" if vertical else "elevator_hinge", file, sect, 0.7, lo=0.05, hi=0.95),
            n_chord=_count(t, "n_chord", file, sect, 4),
            n_span=_count(t, "n_span", file, sect, 6),
        )

    f = _get(m, "fuselage", file, "morphing.fuselage")
    fus = FuselageDesign(
        length=_length(f, "length", file, "fuselage"),
        width=_length(f, "width", file, "fuselage"),
        x_nose=_length(f, "x_nose", file, "fuselage", positive=False),
    )
    ms = _get(m, "mass", file, "morphing.mass")
    mass = MassDesign(
        wing_mass=to_si(
            _get(ms, "wing_mass", file, "morphing.mass.wing_mass"),
            "mass",
            field="morphing.mass.wing_mass",
            file=file,
            default_unit="kg",
        ),
        inboard_fraction=_fraction(ms, "inboard_fraction", file, "mass", 0.5),
    )
    if not mass.wing_mass > 0:
        raise InputError(file=file, field="morphing.mass.wing_mass", value=mass.wing_mass, expected="a positive mass")
    return Vehicle(
        name=str(raw.get("name", Path(source).stem)),
        description=str(raw.get("description", "")).strip(),
        joint_range=jr,
        wing=wing,
        htail=tail("horizontal_tail", False),
        vtail=tail("vertical_tail", True),
        fuselage=fus,
        mass=mass,
        source=source,
        sources=raw.get("sources") if isinstance(raw.get("sources"), Mapping) else None,
    )


_CACHE: dict[str, Vehicle] = {}


def load_vehicle(name_or_path: str | Path = "morphing-mav") -> Vehicle:
    """Read a vehicle file (YAML with a ``morphing:`` section) or a bundled example by name.

    Parameters
    ----------
    name_or_path : str or pathlib.Path, optional
        A file or a bundled name; the thesis's vehicle by default.

    Returns
    -------
    Vehicle
        Read once per file and kept.

    Examples
    --------
    >>> from flightdyn.morphing.vehicle import load_vehicle
    >>> load_vehicle("morphing-mav").name
    'morphing-mav'
    """
    from ..examples import resolve
    from ..io.files import read_yaml

    path = resolve(name_or_path, kind="vehicle file")
    key = str(path.resolve())
    if key not in _CACHE:
        raw = read_yaml(path, "a morphing vehicle description (name, morphing: {wing, horizontal_tail, ...})")
        file = str(name_or_path) if not Path(name_or_path).exists() else str(path)
        if not isinstance(raw, Mapping) or "morphing" not in raw:
            raise InputError(
                file=file,
                field="morphing",
                value=None,
                expected="a morphing vehicle file with a 'morphing:' section, such as the bundled 'morphing-mav'",
            )
        _CACHE[key] = vehicle_from_mapping(raw, source=file)
    return _CACHE[key]


def vehicle() -> Vehicle:
    """The bundled ``morphing-mav`` (Grant 2009).

    Returns
    -------
    Vehicle
    """
    return load_vehicle("morphing-mav")


# ----------------------------------------------------------------------------- configuration
def parse_config(
    values, *, unit: str = "deg", joint_range: float | None = None, file: str = "argument", field: str = "--config"
) -> tuple[float, float, float, float]:
    """The four sweep angles (mu1, mu2, mu3, mu4) in radians.

    Parameters
    ----------
    values : str, sequence or mapping
        ``'MU1,MU2,MU3,MU4'``, a sequence of four numbers (or quantities such as
        ``'5 deg'``), or a mapping name -> value.
    unit : str, optional
        The unit of plain numbers (degrees, as on the command line).
    joint_range : float, optional
        The largest |mu| [rad]; 30 deg by default.
    file : str, optional
        Where the values come from, for the error message.
    field : str, optional
        Their field, for the error message.

    Returns
    -------
    tuple of 4 float
        [rad], positive swept back.

    Raises
    ------
    flightdyn.errors.InputError
        Naming the angle: a wrong count, a non-finite value, an angle outside the joint range.

    Examples
    --------
    >>> from flightdyn.morphing.vehicle import parse_config
    >>> [round(a, 6) for a in parse_config("0, 0, 15, 15")]
    [0.0, 0.0, 0.261799, 0.261799]
    >>> parse_config("0, 0, 15, 15") == parse_config({"mu1": 0, "mu2": 0, "mu3": "15 deg", "mu4": "15 deg"})
    True
    """
    from ..units import to_si

    if isinstance(values, str):
        items: Sequence = [v.strip() for v in values.replace(";", ",").split(",")]
    elif isinstance(values, Mapping):
        unknown = [k for k in values if k not in CONFIG_NAMES]
        if unknown:
            raise InputError(file=file, field=field, value=unknown[0], expected=f"the angles {', '.join(CONFIG_NAMES)}")
        missing = [k for k in CONFIG_NAMES if k not in values]
        if missing:
            raise InputError(
                file=file,
                field=f"{field} {missing[0]}",
                value=None,
                expected=f"a value for each of {', '.join(CONFIG_NAMES)}",
            )
        items = [values[k] for k in CONFIG_NAMES]
    else:
        try:
            items = list(values)
        except TypeError:
            raise InputError(
                file=file, field=field, value=values, expected="four sweep angles MU1,MU2,MU3,MU4"
            ) from None
    if len(items) != 4:
        raise InputError(
            file=file,
            field=field,
            value=values if isinstance(values, str) else list(items),
            expected="four sweep angles MU1,MU2,MU3,MU4 (right inboard, right outboard, left inboard, "
            "left outboard; degrees, positive swept back)",
        )
    lim = math.radians(30.0) if joint_range is None else float(joint_range)
    out = []
    for name, v in zip(CONFIG_NAMES, items):
        fld = f"{field} {name}"
        if isinstance(v, str) and v == "":
            raise InputError(file=file, field=fld, value=v, expected="a number (an empty item)")
        a = to_si(v, "angle", field=fld, file=file, default_unit=unit)
        if abs(a) > lim * (1 + 1e-12):
            raise InputError(
                file=file,
                field=fld,
                value=f"{math.degrees(a):g} deg",
                expected=f"an angle within the joint range -{math.degrees(lim):g} to "
                f"+{math.degrees(lim):g} deg ({CONFIG_MEANING[name]})",
            )
        out.append(a)
    return tuple(out)


def parse_rates(
    values, *, unit: str = "deg/s", file: str = "argument", field: str = "--rates"
) -> tuple[float, float, float, float]:
    """The four sweep rates in rad/s.

    Parameters
    ----------
    values : str, sequence or mapping
        ``'R1,R2,R3,R4'``, a sequence, or a mapping name -> rate (a missing one is zero).
    unit : str, optional
        The unit of plain numbers (deg/s, as on the command line).
    file : str, optional
        Where the values come from, for the error message.
    field : str, optional
        Their field, for the error message.

    Returns
    -------
    tuple of 4 float
        [rad/s].

    Raises
    ------
    flightdyn.errors.InputError
        Naming the rate: a wrong count, a non-finite value.

    Examples
    --------
    >>> from flightdyn.morphing.vehicle import parse_rates
    >>> [round(r, 6) for r in parse_rates({"mu3": 20.0})]
    [0.0, 0.0, 0.349066, 0.0]
    """
    from ..units import to_si

    if isinstance(values, Mapping):
        unknown = [k for k in values if k not in CONFIG_NAMES]
        if unknown:
            raise InputError(file=file, field=field, value=unknown[0], expected=f"rates of {', '.join(CONFIG_NAMES)}")
        items = [values.get(k, 0.0) for k in CONFIG_NAMES]
    elif isinstance(values, str):
        items = [v.strip() for v in values.replace(";", ",").split(",")]
    else:
        try:
            items = list(values)
        except TypeError:
            raise InputError(file=file, field=field, value=values, expected="four sweep rates R1,R2,R3,R4") from None
    if len(items) != 4:
        raise InputError(
            file=file,
            field=field,
            value=values if isinstance(values, str) else list(items),
            expected="four sweep rates R1,R2,R3,R4 [deg/s]",
        )
    return tuple(
        to_si(v, "angular_rate", field=f"{field} {n}", file=file, default_unit=unit)
        for n, v in zip(CONFIG_NAMES, items)
    )


def config_specs(v: Vehicle | None = None):
    """The four configuration variables of a vehicle.

    Parameters
    ----------
    v : Vehicle, optional
        The bundled one by default.

    Returns
    -------
    dict of str to flightdyn.configuration.ConfigSpec
        mu1..mu4, within the joint range, default 0 [rad].
    """
    from ..configuration import ConfigSpec

    v = v or vehicle()
    return {n: ConfigSpec(n, -v.joint_range, v.joint_range, 0.0, "rad", CONFIG_MEANING[n]) for n in CONFIG_NAMES}
