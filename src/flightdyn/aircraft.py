"""The Aircraft: reference geometry, mass model, aero model, propulsion, controls, limits.

Built from a file by :func:`flightdyn.io.files.load_aircraft`, or in Python directly.
Immutable; analyses take it and never change it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Mapping

import numpy as np

from .aero.base import AeroModel, Reference
from .mass import MassModel

if TYPE_CHECKING:
    from .configuration import ConfigSpec


@dataclass(frozen=True)
class ControlSpec:
    """A control input and its limits (SI: rad for surfaces, 0..1 for a throttle).

    Parameters
    ----------
    name : str
        The control's name, e.g. ``'elevator'`` (the key of every controls mapping).
    min, max : float
        Its limits [rad, or a fraction for a throttle].
    unit : str, optional
        ``'rad'`` (a surface) or ``'1'`` (a throttle, a fraction).
    description : str, optional
        In words (its sign convention: docs/conventions.md).
    neutral : float or None, optional
        The value where nothing sets it (a trim holds the controls it does not solve for
        here): None is zero clipped into the limits; an engine's own throttle is 1 (running).

    Examples
    --------
    >>> from flightdyn.aircraft import ControlSpec
    >>> elevator = ControlSpec("elevator", -0.35, 0.35)
    >>> elevator.clip(0.5), elevator.neutral_value
    (0.35, 0.0)
    """

    name: str
    min: float
    max: float
    unit: str = "rad"  # 'rad' (surface) or '1' (throttle, fraction)
    description: str = ""
    #: the value where nothing sets it (a trim holds the controls it does not solve for here):
    #: None is zero clipped into the limits; an engine's own throttle is 1 (running)
    neutral: float | None = None

    @property
    def neutral_value(self) -> float:
        """The neutral value clipped into the limits (zero where ``neutral`` is None)."""
        v = 0.0 if self.neutral is None else float(self.neutral)
        return min(max(v, self.min), self.max)

    def clip(self, value):
        """A value (a float or an array) clipped into ``[min, max]``.

        Parameters
        ----------
        value : float or array_like
            Deflection(s) [rad] or throttle fraction(s).

        Returns
        -------
        float or ndarray
            The clipped value, a float for a float.
        """
        if isinstance(value, float):
            return min(max(value, self.min), self.max)
        return np.clip(value, self.min, self.max)


@dataclass(frozen=True)
class Limits:
    """Structural load-factor limits (nz along -z body, 1 in level flight).

    A simulation stops when the load factor leaves them (:class:`flightdyn.simulation.StopCriteria`).

    Parameters
    ----------
    nz_min : float, optional
        The negative limit load factor; unlimited by default.
    nz_max : float, optional
        The positive limit load factor; unlimited by default.
    """

    nz_min: float = -np.inf
    nz_max: float = np.inf


@dataclass(frozen=True)
class Aircraft:
    """An airplane as the analyses see it: geometry, mass, aerodynamics, engines, controls.

    Parameters
    ----------
    name : str
        Its name (a file's ``name``).
    reference : flightdyn.aero.base.Reference
        The reference area, span, chord and moment reference point.
    mass : flightdyn.mass.MassModel
        Mass, centre of gravity and inertia at each instant.
    aero : flightdyn.aero.base.AeroModel
        The aerodynamic model (coefficients about ``reference.point``).
    propulsion : tuple, optional
        The engines (:mod:`flightdyn.propulsion`), each with its position and direction.
    controls : mapping of str to ControlSpec, optional
        The control inputs and their limits, by name.
    limits : Limits, optional
        Structural load-factor limits.
    description, source : str, optional
        In words; where its data come from (title and author).
    configuration : mapping of str to flightdyn.configuration.ConfigSpec, optional
        Configuration (morphing) variables by name, e.g. sweep angles; empty for a rigid
        aircraft.

    Raises
    ------
    flightdyn.errors.InputError
        If an engine's own throttle control is not among ``controls``.

    Examples
    --------
    >>> import flightdyn as fd
    >>> ac = fd.load_aircraft("navion")
    >>> ac.control_names
    ('elevator', 'aileron', 'rudder', 'throttle')
    >>> ac.neutral_controls()["throttle"]
    0.0
    """

    name: str
    reference: Reference
    mass: MassModel
    aero: AeroModel
    propulsion: tuple = ()
    controls: Mapping[str, ControlSpec] = field(default_factory=dict)
    limits: Limits = field(default_factory=Limits)
    description: str = ""
    source: str = ""
    #: configuration (morphing) variables by name, e.g. sweep angles; empty for a rigid aircraft
    configuration: Mapping[str, "ConfigSpec"] = field(default_factory=dict)

    @property
    def control_names(self) -> tuple[str, ...]:
        """The names of the controls, in their order of declaration."""
        return tuple(self.controls)

    def clip_controls(self, controls: Mapping[str, float]) -> dict[str, float]:
        """Each control value clipped into its limits.

        Parameters
        ----------
        controls : mapping of str to float
            Values by control name; a name the aircraft does not declare passes unchanged.

        Returns
        -------
        dict of str to float
            The clipped values.
        """
        out = {}
        for name, val in controls.items():
            spec = self.controls.get(name)
            out[name] = spec.clip(val) if spec is not None else val
        return out

    def __post_init__(self):
        for k, e in enumerate(self.propulsion):
            own = getattr(e, "throttle_control", None)
            if own is not None and own not in self.controls:
                from .errors import InputError

                raise InputError(
                    field=f"propulsion[{k}].throttle_control",
                    value=own,
                    expected=f"a control of {self.name or 'the aircraft'} (declare "
                    f"ControlSpec({own!r}, 0.0, 1.0, unit='1', neutral=1.0)); "
                    f"without it the engine would ignore its throttle",
                )

    def neutral_controls(self) -> dict[str, float]:
        """Each control at its neutral value.

        Returns
        -------
        dict of str to float
            Zero deflections (clipped into the limits), the throttle at its minimum, an
            engine's own throttle at 1 (running), by control name.
        """
        return {n: s.neutral_value for n, s in self.controls.items()}
