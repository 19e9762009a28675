"""Schema of the scenario file: ``aircraft``, ``initial`` (``trim`` or ``state``),
``inputs``, ``duration``, ``dt``, ``integrator``, ``wind`` (steady, a 1-cosine ``gust``,
``turbulence``), ``stop``, ``output_rate``, ``controllers``, ``config``.

Values are validated into SI; ``inputs``, ``controllers`` and ``config`` are checked against
the aircraft when the scenario is prepared (:mod:`flightdyn.scenario`).  See
docs/aircraft-files.md, "Scenario files".
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, field_validator, model_validator

from .base import Strict
from .errors import Expect, Problem
from .units import Angle, AngularRate, Frequency, Length, Number, Speed, Time, TrimSpeed


class TrimInitial(Strict):
    """A trim start, the keys of ``simulate(trim=...)``; a missing speed or altitude is the
    aircraft's default start (``simulation.default_start``)."""

    speed: TrimSpeed | None = None  # true airspeed, or '120 kt CAS' / '61 m/s EAS'
    altitude: Length | None = None
    gamma: Angle | None = None  # flight-path angle (climb)
    bank: Angle | None = None  # coordinated turn
    sideslip: Angle | None = None  # steady-heading sideslip
    heading: Angle = 0.0
    #: controls the trim holds where given (a flap, an engine's own throttle: throttle_2: 0)
    controls: dict[str, Any] = Field(default_factory=dict)


class StateInitial(Strict):
    """A start from a given state (flat earth, body axes, Euler angles)."""

    north: Length = 0.0
    east: Length = 0.0
    altitude: Length
    u: Speed
    v: Speed = 0.0
    w: Speed = 0.0
    p: AngularRate = 0.0
    q: AngularRate = 0.0
    r: AngularRate = 0.0
    phi: Angle = 0.0
    theta: Angle = 0.0
    psi: Angle = 0.0
    controls: dict[str, Any] = Field(default_factory=dict)


class InitialSpec(Strict):
    """``initial``: either ``trim`` or ``state``."""

    trim: TrimInitial | None = None
    state: StateInitial | None = None

    @model_validator(mode="after")
    def _one_start(self):
        if self.trim is not None and self.state is not None:
            raise Problem("either 'trim' or 'state', not both")
        return self


class GustSpec(Strict):
    """A 1-cosine discrete gust (dynamics.OneMinusCosineGust)."""

    amplitude: Speed
    start: Time
    duration: Time
    direction: tuple[Number, Number, Number] = (0.0, 0.0, -1.0)

    @field_validator("duration")
    @classmethod
    def _positive(cls, v):
        if v <= 0:
            raise Problem("a positive duration")
        return v

    @field_validator("direction")
    @classmethod
    def _unit(cls, v):
        n = math.sqrt(sum(c * c for c in v))
        if n == 0:
            raise Problem("a non-zero direction vector [north, east, down]")
        return tuple(c / n for c in v)


class TurbulenceSpec(Strict):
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
        from ...turbulence import PROBABILITIES

        if v is not None and not any(abs(v - p) <= 1e-9 * p for p in PROBABILITIES):
            raise Problem(
                "one of the probabilities of exceedance of MIL-F-8785C fig. 7: "
                + ", ".join(f"{p:g}" for p in PROBABILITIES)
                + " (light 1e-2, moderate 1e-3, severe 1e-5)"
            )
        return v

    @field_validator("seed")
    @classmethod
    def _seed(cls, v):
        if v < 0:
            raise Problem("a non-negative whole number")
        return v

    def build(self, file: str | None = None, field: str = "wind.turbulence"):
        """The :class:`flightdyn.turbulence.Turbulence` it describes (:func:`flightdyn.io.build.turbulence`)."""
        from ..build import turbulence

        return turbulence(self, file, field)


class WindSpec(Strict):
    """``wind``: a steady wind (north, east, down), a gust, turbulence."""

    north: Speed = 0.0
    east: Speed = 0.0
    down: Speed = 0.0
    gust: GustSpec | None = None
    turbulence: TurbulenceSpec | None = None


class StopSpec(Strict):
    """``stop``: the criteria that end a run early."""

    altitude_min: Length = 0.0
    altitude_max: Length = 32000.0
    nz_max: Number | None = None
    nz_min: Number | None = None
    speed_max: Speed = 300.0
    rate_max: AngularRate = 50.0


class ScenarioSpec(Strict):
    """A scenario file: every section validated, values in SI."""

    aircraft: str | None = None
    description: str = ""
    initial: InitialSpec = InitialSpec(trim=None)
    inputs: dict[str, Any] = Field(default_factory=dict)
    duration: Time | None = None  # None: simulation.DEFAULT_DURATION
    dt: Time = 0.01
    integrator: Literal["rk4", "adaptive"] = "rk4"
    rtol: Number = 1e-8
    atol: Number = 1e-8
    wind: WindSpec = WindSpec()
    stop: StopSpec = StopSpec()
    output_rate: Frequency | None = None
    #: controller blocks (flightdyn.controllers.from_spec checks them against the aircraft)
    controllers: Annotated[list[Any], Expect("a list of controller blocks ({type: pid, ...})")] = Field(
        default_factory=list
    )
    #: configuration schedule (flightdyn.configuration.schedule_from_spec)
    config: dict[str, Any] | None = None

    @field_validator("duration")
    @classmethod
    def _positive(cls, v):
        if v is not None and v <= 0:
            raise Problem("a positive duration")
        return v

    @model_validator(mode="wrap")
    @classmethod
    def _step(cls, data, handler):
        spec = handler(data)
        from ...simulation import DEFAULT_DURATION

        duration = DEFAULT_DURATION if spec.duration is None else spec.duration
        if spec.dt <= 0 or spec.dt > duration:
            raise Problem(
                f"a time step with 0 < dt <= duration ({duration:g} s)",
                at=("dt",),
                value=data.get("dt", "0.01 s (default)") if isinstance(data, dict) else spec.dt,
            )
        return spec
