"""Builders: the validated specs of :mod:`flightdyn.io.schema` into the package's objects
(the reference, the mass model, the engines, the controls, the limits, the aircraft, the
turbulence of a scenario).  The aerodynamic models build themselves (their builders are
registered in :mod:`flightdyn.aero.registry`).  Nothing here reads a file.
"""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from ..aero.base import Reference
from ..aircraft import Aircraft, ControlSpec, Limits
from ..errors import InputError
from ..mass import ConstantMass
from ..propulsion import ConstantThrust, MomentumPropeller, thrust_direction
from .schema.aircraft import AircraftSpec, LimitsSpec, MassSpec, PropulsionSpec, ReferenceSpec
from .schema.scenario import TurbulenceSpec


def reference(spec: ReferenceSpec) -> Reference:
    """The :class:`~flightdyn.aero.base.Reference` of a ``reference`` section."""
    return Reference(spec.area, spec.span, spec.chord, tuple(spec.point))


def mass_model(spec: MassSpec) -> ConstantMass:
    """The :class:`~flightdyn.mass.ConstantMass` of a ``mass`` section.

    Examples
    --------
    >>> from flightdyn.io.schema import MassSpec, validate
    >>> m = mass_model(validate(MassSpec, {"mass": "1 kg", "Ixx": "1 kg*m^2", "Iyy": "1 kg*m^2",
    ...                                    "Izz": "1.5 kg*m^2"}, file="x", field="mass"))
    >>> m.state(0).mass
    1.0
    """
    return ConstantMass(spec.mass, spec.cg, spec.inertia())


def engine(spec: PropulsionSpec) -> ConstantThrust | MomentumPropeller:
    """The engine of one entry of ``propulsion`` (its values checked by the schema)."""
    pos = np.asarray(spec.position, dtype=float)
    d = thrust_direction(spec.angle, spec.toe)
    if spec.type == "constant":
        assert spec.max_thrust is not None
        return ConstantThrust(spec.max_thrust, pos, d)
    assert spec.diameter is not None and spec.rated_power is not None
    return MomentumPropeller(spec.diameter, spec.rated_power, spec.efficiency, pos, d)


def controls(spec: AircraftSpec, engines: tuple) -> tuple[dict[str, ControlSpec], tuple]:
    """The aircraft's controls and its engines with their throttles.

    Parameters
    ----------
    spec : AircraftSpec
        The validated file.
    engines : tuple
        The engines of ``spec.propulsion``, built.

    Returns
    -------
    controls : dict
        Name -> :class:`~flightdyn.aircraft.ControlSpec` (SI: rad, or fractions), those of
        the file, then ``throttle`` (0..1) if the aircraft has an engine and the file none,
        and, for two or more engines, ``throttle_k`` of each engine k (0..1, neutral 1 =
        running; the file's own limits where it declares one).
    engines : tuple
        The engines; of two or more, engine k with ``throttle_control = 'throttle_k'``: it
        runs at ``throttle`` x ``throttle_k``.
    """
    out = {
        name: ControlSpec(name=name, min=c.min, max=c.max, unit=c.unit, description=c.description)
        for name, c in spec.controls.items()
    }
    if engines and "throttle" not in out:
        out["throttle"] = ControlSpec("throttle", 0.0, 1.0, unit="1")
    n = len(engines) if len(engines) > 1 else 0
    if not n:
        return out, engines
    for k in range(1, n + 1):
        name = f"throttle_{k}"
        own = out.get(name)
        out[name] = (
            ControlSpec(
                name,
                0.0,
                1.0,
                unit="1",
                neutral=1.0,
                description=f"engine {k}: its share of the throttle (1 running, 0 off)",
            )
            if own is None
            else replace(own, neutral=1.0)
        )
    return out, tuple(replace(e, throttle_control=f"throttle_{k + 1}") for k, e in enumerate(engines))


def limits(spec: LimitsSpec) -> Limits:
    """The :class:`~flightdyn.aircraft.Limits` of a ``limits`` section."""
    return Limits(spec.nz_min, spec.nz_max)


def aircraft(spec: AircraftSpec, raw: dict, file: str, path: Path) -> Aircraft:
    """The :class:`~flightdyn.aircraft.Aircraft` of a validated aircraft file.

    Parameters
    ----------
    spec : AircraftSpec
        The validated file.
    raw : dict
        The file's mapping as read (the checks of the aerodynamic model quote values as
        written).
    file : str
        The file's name in messages.
    path : pathlib.Path
        The file: relative paths inside resolve against its folder; the aircraft's source.

    Returns
    -------
    Aircraft

    Raises
    ------
    InputError
        From the aerodynamic model's builder, or for a derivative of a control the aircraft
        does not declare (:func:`flightdyn.aero.checks.check_control_derivatives`).

    Warns
    -----
    UserWarning
        For derivatives unlike any airplane's (:func:`flightdyn.aero.checks.derivative_warnings`).
    """
    from ..aero.checks import check_control_derivatives, derivative_warnings
    from ..aero.registry import BuildContext, build_aero_model

    path = Path(path)
    ref = reference(spec.reference)
    aero = build_aero_model(spec.aerodynamics, BuildContext(file=file, base_dir=path.parent, reference=ref))
    engines = tuple(engine(e) for e in spec.propulsion)
    ctl, engines = controls(spec, engines)
    # the aero model and the controls are both known: a derivative of an undeclared control
    # is an error (it would be dropped), derivatives unlike any airplane's are warnings
    raw_aero = raw.get("aerodynamics")
    check_control_derivatives(aero, raw_aero, ctl, file)
    for msg in derivative_warnings(aero, raw_aero, file):
        warnings.warn(msg, UserWarning, stacklevel=3)
    return Aircraft(
        name=spec.name,
        reference=ref,
        mass=mass_model(spec.mass),
        aero=aero,
        propulsion=engines,
        controls=ctl,
        limits=limits(spec.limits),
        description=spec.description,
        source=str(path),
    )


def turbulence(spec: TurbulenceSpec, file: str | None = None, field: str = "wind.turbulence") -> Any:
    """The :class:`flightdyn.turbulence.Turbulence` a ``wind.turbulence`` section describes;
    an :class:`~flightdyn.errors.InputError` of the combination names ``file`` and ``field``."""
    from ..turbulence import Turbulence

    try:
        return Turbulence(
            spec.model, intensity=spec.intensity, probability=spec.probability, wind_20ft=spec.wind_20ft, seed=spec.seed
        )
    except InputError as exc:
        raise InputError(file=file, field=field, value=exc.value, expected=exc.expected) from None
