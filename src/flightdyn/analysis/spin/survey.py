"""The spin modes of one aircraft and tail: what ``flightdyn spin-modes`` computes.

The equilibria (the TM-4009 build-up with neutral controls, else the rotary 6-DOF model with
the deflections), their dynamic stability, optionally the helical spins and a flown spin entry,
in one typed result (docs/spin.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .controls import spin_controls
from .entry import SpinEntryResult
from .equilibrium import SpinModes, find_spin_modes, find_spin_modes_model, observed_modes
from .helical import HelicalSpin, find_helical_spins
from .mass import mass_data
from .stability import helical_with_linear_stability, with_linear_stability

#: The note of a survey whose build-up has no 6-DOF model to linearise.
LINEAR_ONLY_BWHV = "dynamic stability: only for BWHV (the build-up the 6-DOF rotary model carries)"


@dataclass(frozen=True)
class SpinModeSurvey:
    """The result of :func:`survey_spin_modes` (angles in rad as attributes, degrees in :meth:`to_dict`)."""

    modes: SpinModes  # the equilibria (with their linear stability if assessed)
    setting: str  # name of the control setting ('neutral', 'pro-spin', ...)
    controls: dict[str, float] | None  # the deflections of the equilibria [rad]; None: neutral
    linear: bool  # dynamic stability asked for
    linear_note: str | None  # why it was not assessed, or None
    helical: dict[str, list[HelicalSpin]] | None  # helical spins per control set (``helix``)
    helical_controls: dict[str, dict[str, float] | None]  # the deflections [rad] of each set (None: zero)
    flight: SpinEntryResult | None  # the flown spin entry (``fly``)

    @property
    def shown_controls(self) -> dict[str, float]:
        """The deflections of the equilibria [rad], zeros for the neutral setting."""
        return self.controls or {"elevator": 0.0, "rudder": 0.0, "aileron": 0.0}

    @property
    def linear_assessed(self) -> bool:
        """Whether the equilibria went through the linear stability analysis."""
        return self.linear and not self.linear_note

    def to_dict(self) -> dict:
        """The JSON of ``flightdyn spin-modes --json``: the modes' keys, then ``controls``,
        ``controls_deg`` and, where computed, ``helical`` and ``flight``."""
        d = self.modes.to_dict()
        d["controls"] = self.setting
        d["controls_deg"] = {k: math.degrees(v) for k, v in self.shown_controls.items()}
        if self.helical is not None:
            d["helical"] = {k: [h.to_dict() for h in v] for k, v in self.helical.items()}
        if self.flight is not None:
            d["flight"] = self.flight.to_dict()
        return d


def survey_spin_modes(
    airplane,
    aircraft,
    tail: int,
    *,
    config: str = "BWHV",
    rho: float = 1.225,
    controls: dict[str, float] | None = None,
    setting: str = "neutral",
    linear: bool = True,
    helix: bool = False,
    fly: bool = False,
) -> SpinModeSurvey:
    """The equilibrium spins of one tail, their stability, and optionally helical spins and a flight.

    Parameters
    ----------
    airplane : SpinAirplane
        The strip-theory airplane (:func:`flightdyn.aero.spin.load_spin_airplane`), balanced
        when ``controls`` is None.
    aircraft : Aircraft
        The 6-DOF model with the rotary aerodynamics of the same tail
        (``flightdyn.load_aircraft(name, tail=tail)``): its mass data, the equilibria with
        deflections, the linear stability, the helical spins and the flight.
    tail : int
        Tail arrangement.
    config : str, optional
        Build-up balanced with neutral controls (default 'BWHV'); deflections need 'BWHV'.
    rho : float, optional
        Air density [kg/m^3] (default sea level).
    controls : dict, optional
        Deflections [rad] of the equilibria (:func:`~flightdyn.analysis.spin.controls.spin_setting`);
        None: neutral, the TM-4009 build-up.
    setting : str, optional
        The name of that setting (reported).
    linear : bool, optional
        Assess the dynamic stability of each equilibrium (BWHV only).
    helix : bool, optional
        Also find the helical spins with zero and pro-spin controls (and ``controls`` if they
        are another setting), with their dynamic stability.
    fly : bool, optional
        Also fly the spin entry and recovery
        (:func:`~flightdyn.analysis.spin.entry.simulate_spin_entry`) with ``controls``, or the
        pro-spin setting when none are given.

    Returns
    -------
    SpinModeSurvey
        The equilibria and what else was asked for.
    """
    from . import entry

    md = mass_data(aircraft)
    if controls is None:
        modes = find_spin_modes(airplane, md, tail, rho=rho, config=config)
    else:  # the rotary 6-DOF model (BWHV) with the deflections
        modes = SpinModes(
            tail=tail,
            config=config,
            rho=rho,
            observed=observed_modes(tail),
            equilibria=find_spin_modes_model(aircraft.aero, md, controls, rho=rho),
        )
    linear_note = None
    if linear and config != "BWHV":
        linear_note = LINEAR_ONLY_BWHV
    elif linear:
        modes = with_linear_stability(modes, aircraft, controls)
    helical = None
    sets: dict[str, dict[str, float] | None] = {}
    if helix:
        sets = {"zero_controls": None, "pro_spin": spin_controls("pro-spin", aircraft)}
        if controls is not None and not any(controls == c for c in sets.values()):
            sets["anti_spin" if setting == "anti-spin" else "selected_controls"] = controls
        helical = {
            k: [
                helical_with_linear_stability(aircraft, h, c, rho)
                for h in find_helical_spins(aircraft.aero, md, c, rho)
            ]
            for k, c in sets.items()
        }
    flight = None
    if fly:
        flown = controls if controls is not None else spin_controls("pro-spin", aircraft)
        flight = entry.simulate_spin_entry(aircraft, **{f"{k}_deg": math.degrees(v) for k, v in flown.items()})
    return SpinModeSurvey(
        modes=modes,
        setting=setting,
        controls=controls,
        linear=linear,
        linear_note=linear_note,
        helical=helical,
        helical_controls=sets,
        flight=flight,
    )
