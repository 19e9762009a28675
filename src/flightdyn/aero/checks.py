"""Checks that turn silent wrong answers into errors and warnings.

* :func:`check_control_derivatives`: a control derivative (``Clda``, a lattice control) of a
  control the aircraft does not declare under ``controls:`` is an error; it would otherwise be
  dropped without a word.
* :func:`derivative_warnings`: stability derivatives far outside the ranges of real airplanes
  (a lift slope above 2 pi or negative, positive pitch or roll damping, negative weathercock
  stability, static instability in pitch), with the value, its unit and what real airplanes
  have.  Legal, so warnings.
* :func:`vlm_flow_warnings`: an operating point outside the range where a linear vortex
  lattice holds (large angles, high subsonic Mach).
* :func:`mach_warnings`: a flight that starts at a Mach number where the low-speed
  aerodynamic models of flightdyn (none of which models compressibility) no longer hold.
* :func:`large_alpha_warnings`: a flight whose angle of attack passes 90 deg on a
  stability-derivative model (docs/derivative-model.md, "Large angles of attack").

Ranges of real airplanes: the data of Nelson, *Flight Stability and Automatic Control*,
2nd ed., 1998, Appendix B (from a light airplane to a jet transport), and Etkin & Reid,
*Dynamics of Flight: Stability and Control*, 3rd ed., 1996.  The limits are deliberately
wide: a warning means "almost certainly a typo, a unit or a sign", not "unusual".
"""

from __future__ import annotations

import math
from typing import Any, Iterator, Mapping

from ..errors import InputError

#: a lift slope above this margin times thin-airfoil theory's 2 pi per rad is not a wing's
CLA_MARGIN = 1.25
#: beyond this |alpha| or |beta| [deg] a linear vortex lattice is outside its assumptions
VLM_ANGLE_LIMIT_DEG = 20.0
#: above this Mach the Prandtl-Glauert correction of the vortex lattice is unreliable
VLM_MACH_LIMIT = 0.7
#: above this Mach low-speed stability derivatives no longer describe the airplane
DERIVATIVE_MACH_LIMIT = 0.5
#: beyond this |alpha| [deg] a stability-derivative model is far past any stall
DERIVATIVE_ALPHA_LIMIT_DEG = 90.0

_BOOKS = (
    "Nelson, *Flight Stability and Automatic Control*, 2nd ed., 1998, Appendix B; "
    "Etkin & Reid, *Dynamics of Flight*, 3rd ed., 1996"
)
_LATTICE_BOOKS = "Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., 2001; Drela & Youngren, *AVL 3.36 User Primer*"


#: the surface a control name stands for, as a pilot says it ("this aircraft has no flaps")
_SURFACE_WORDS = {
    "flap": "flaps",
    "aileron": "ailerons",
    "elevator": "elevator",
    "rudder": "rudder",
    "stabilizer": "movable stabilizer",
}


def missing_control_text(control: str) -> str:
    """'this aircraft has no flaps (no 'flap' control under controls:)': what a derivative of
    an undeclared control is told, for any control name."""
    return f"this aircraft has no {_SURFACE_WORDS.get(control, control)} (no '{control}' control under controls:)"


def _derivative_models(aero, raw: Mapping | None, field: str = "aerodynamics") -> Iterator[tuple[Any, dict, str]]:
    """(DerivativeModel, its raw file block, its field path) inside an aircraft's aero model:
    the model itself, or the ``static`` model of a rotary model."""
    from .derivatives import DerivativeModel
    from .rotary import RotaryModel

    raw = dict(raw or {})
    if isinstance(aero, DerivativeModel):
        yield aero, raw, field
    if isinstance(aero, RotaryModel):  # its static model is a DerivativeModel
        yield aero.static, dict(raw.get("static") or {}), f"{field}.static"


def _suffix_of(control: str) -> str | None:
    from .derivatives import CONTROL_SUFFIXES

    return next((s for s, c in CONTROL_SUFFIXES.items() if c == control), None)


def check_control_derivatives(aero, raw_aero: Mapping | None, declared: Mapping, file: str) -> None:
    """Raise :class:`InputError` for a control derivative of a control not in ``declared``
    (the aircraft's ``controls``).  For ``model: derivatives`` the non-zero ``C..d.`` keys of
    the file are named; for ``model: vlm`` the lattice's control (from the AVL file, or the
    ``aerodynamics.controls`` map) is."""
    from .derivatives import CONTROL_COEFFS

    have = ", ".join(declared) if declared else "none: the file has no 'controls:' section"
    for model, raw, field in _derivative_models(aero, raw_aero):
        kind = raw.get("model", "derivatives")
        for control, coeffs in model.d.controls.items():
            if control in declared:
                continue
            if kind == "vlm":
                explicit = isinstance(raw.get("controls"), dict)
                where = f"{field}.controls.{control}" if explicit else f"{field}.geometry"
                src = (
                    f"the control map sends the lattice control '{raw['controls'][control]}' to '{control}'"
                    if explicit
                    else f"the lattice of {raw.get('geometry', 'the geometry')} has a control '{control}'"
                )
                raise InputError(
                    f"{file}: field '{where}': {src}, but the aircraft declares no control '{control}' under "
                    f"'controls:' (declared: {have}); its derivatives would be dropped silently. Declare it "
                    f"(controls: {control}: {{min: -20 deg, max: 20 deg}}) or list only the controls to fly in "
                    f"{field}.controls (model-control: lattice-control)",
                    file=file,
                    field=where,
                    value=control,
                    expected="a control declared under 'controls:'",
                )
            suffix = _suffix_of(control)
            names = [
                c + suffix for c in CONTROL_COEFFS if suffix and coeffs.get(c, 0.0) != 0.0 and (c + suffix) in raw
            ] or [c + (suffix or "") for c in coeffs if coeffs[c] != 0.0]
            if not names:  # only zeros: nothing is lost
                continue
            raise InputError(
                f"{file}: field '{field}.{names[0]}': {missing_control_text(control)}, but {names[0]} is a "
                f"derivative of the {control}: the aircraft declares no control '{control}' (declared: {have}); "
                f"{', '.join(names)} would be dropped silently. Declare it (controls: {control}: "
                f"{{min: -20 deg, max: 20 deg}}) or remove {'these derivatives' if len(names) > 1 else 'it'}",
                file=file,
                field=f"{field}.{names[0]}",
                value=raw.get(names[0], coeffs),
                expected=f"a derivative of a declared control ('{control}' is missing under 'controls:')",
            )


def _as_written(raw: Mapping, name: str) -> str:
    v = raw.get(name)
    return f" (written '{v}')" if isinstance(v, str) else ""


def derivative_warnings(aero, raw_aero: Mapping | None, file: str) -> list[str]:
    """Plausibility of the stability derivatives (values per rad, rates nondimensional)."""
    out = []
    for model, raw, field in _derivative_models(aero, raw_aero):
        d = model.d
        lattice = raw.get("model") == "vlm"

        def where(name):
            return f"{file}: {field} (from the vortex lattice) {name}" if lattice else f"{file}: {field}.{name}"

        cla = float(d.CLa)
        top = CLA_MARGIN * 2.0 * math.pi
        if cla > top:
            msg = (
                f"{where('CLa')} = {cla:.3g} per rad{_as_written(raw, 'CLa')} is far above the 2 pi = 6.28 per "
                f"rad of thin-airfoil theory (a wing of infinite span; real airplanes have about 3.5 to 6.5 "
                f"per rad; {_BOOKS})"
            )
            as_deg = cla * math.pi / 180.0  # the number as written, if the unit was 1/deg
            if 2.0 <= as_deg <= top:
                msg += (
                    f"; {as_deg:.3g} per degree is {cla:.3g} per rad: {as_deg:.3g} looks like a per-radian "
                    f"value given a per-degree unit (a per-degree lift slope is about 0.06 to 0.11): write "
                    f"'CLa: {as_deg:.3g}' (per rad) or 'CLa: {as_deg * math.pi / 180.0:.3g} 1/deg'"
                )
            out.append(msg)
        elif 0.0 < cla < 1.0 and not lattice:
            out.append(
                f"{where('CLa')} = {cla:.3g} per rad{_as_written(raw, 'CLa')} is far below the lift slope "
                f"of any airplane (about 3.5 to 6.5 per rad; {_BOOKS}); it looks like a per-degree value "
                f"written without its unit: {cla:.3g} per degree is {cla * 180.0 / math.pi:.3g} per rad "
                f"(write 'CLa: {cla:.3g} 1/deg')"
            )
        elif cla <= 0.0:
            what = "zero (or not given)" if cla == 0.0 else "negative"
            out.append(
                f"{where('CLa')} = {cla:.3g} per rad is {what}: lift does not rise with angle of attack, "
                f"so the airplane cannot trim by angle of attack and has no stall; real airplanes have "
                f"about +3.5 to +6.5 per rad ({_BOOKS})"
            )
        if d.Cma > 0.0:
            out.append(
                f"{where('Cma')} = {d.Cma:+.3g} per rad{_as_written(raw, 'Cma')} is positive: the airplane "
                f"is statically unstable in pitch (neutral point ahead of the moment reference point) and "
                f"diverges in pitch without a controller; legal, but check the sign: real airplanes have "
                f"about -0.3 to -3 per rad ({_BOOKS})"
            )
        if d.Cmq > 0.0:
            out.append(
                f"{where('Cmq')} = {d.Cmq:+.3g} per rad (per unit q c/2V) is positive: pitch damping of the "
                f"wrong sign (a pitch rate would grow instead of being damped by the tail); real airplanes "
                f"have about -3 to -40 per rad ({_BOOKS})"
            )
        if d.Clp > 0.0:
            out.append(
                f"{where('Clp')} = {d.Clp:+.3g} per rad (per unit p b/2V) is positive: roll damping of the "
                f"wrong sign (a roll rate would grow instead of being damped by the wing); real airplanes "
                f"have about -0.3 to -0.8 per rad ({_BOOKS})"
            )
        if d.Cnb < 0.0:
            out.append(
                f"{where('Cnb')} = {d.Cnb:+.3g} per rad{_as_written(raw, 'Cnb')} is negative: the airplane "
                f"is directionally unstable (no weathercock stability); real airplanes have about +0.05 to "
                f"+0.25 per rad ({_BOOKS})"
            )
        flap = d.controls.get("flap", {})
        if flap.get("CL", 0.0) < 0.0:
            out.append(
                f"{where('CLdf')} = {flap['CL']:+.3g} per rad{_as_written(raw, 'CLdf')} is negative: a flap "
                f"deflected trailing edge down (flightdyn's positive flap, docs/conventions.md) raises the "
                f"lift; check the sign"
            )
        if flap.get("CD", 0.0) < 0.0:
            out.append(
                f"{where('CDdf')} = {flap['CD']:+.3g} per rad{_as_written(raw, 'CDdf')} is negative: a flap "
                f"deflected trailing edge down adds drag; check the sign"
            )
    return out


def vlm_flow_warnings(alpha: float, beta: float, mach: float, where: str = "vortex lattice") -> list[str]:
    """Warnings for an operating point where the linear lattice does not hold (alpha, beta in rad)."""
    out = []
    for name, val in (("alpha", alpha), ("beta", beta)):
        deg = math.degrees(float(val))
        if abs(deg) > VLM_ANGLE_LIMIT_DEG:
            out.append(
                f"{where}: {name} = {deg:.3g} deg is outside the range of a linear vortex lattice "
                f"(|{name}| up to about {VLM_ANGLE_LIMIT_DEG:g} deg): it assumes attached flow at small "
                f"angles, with no stall and no separation, so its forces here are not the airplane's "
                f"({_LATTICE_BOOKS})"
            )
    if mach > VLM_MACH_LIMIT:
        out.append(
            f"{where}: Mach {mach:.3g} is beyond the range of the Prandtl-Glauert correction (up to about "
            f"Mach {VLM_MACH_LIMIT:g}): local supersonic flow and shocks, which a linear lattice cannot "
            f"represent, are likely; the results are not the airplane's ({_LATTICE_BOOKS})"
        )
    return out


def mach_warnings(aircraft, x0, env) -> list[str]:
    """A flight that starts above :data:`DERIVATIVE_MACH_LIMIT`: flightdyn's aerodynamic models
    (stability derivatives, a lattice linearised once, rotary tables) have no compressibility."""
    import numpy as np

    from ..frames import quat_to_dcm

    x0 = np.asarray(x0, dtype=float)
    h = float(-x0[2])
    try:
        wind = np.asarray(env.wind(0.0, x0[0:3]), dtype=float)
        v_air = x0[3:6] - quat_to_dcm(x0[9:13]) @ wind
        V = float(np.linalg.norm(v_air))
        mach = V / float(env.speed_of_sound(h))
    except (TypeError, ValueError, ArithmeticError):
        return []
    if not (math.isfinite(mach) and mach > DERIVATIVE_MACH_LIMIT):
        return []
    pg = (
        f"the Prandtl-Glauert factor 1/sqrt(1 - M^2) alone is {1.0 / math.sqrt(1.0 - mach * mach):.2f} here"
        if mach < 1.0
        else "here the flow is supersonic (wave drag, a rearward aerodynamic centre)"
    )
    return [
        f"{aircraft.name} starts at Mach {mach:.2f} ({V:.0f} m/s at {h:.0f} m): its aerodynamic model has no "
        f"compressibility; stability derivatives fitted at low speed hold to about Mach "
        f"{DERIVATIVE_MACH_LIMIT:g}, beyond which the lift slope, the aerodynamic centre and the drag change "
        f"with Mach; {pg}; the results at this speed are not the airplane's (Etkin & Reid, *Dynamics of "
        f"Flight*, 3rd ed., 1996)"
    ]


def _derivative_sets(aero) -> list:
    """The stability-derivative sets (``StabilityDerivatives``) of a model whose coefficients
    are the derivative model's equations (a derivative model, or a table of them over a
    configuration space); empty for any other model."""
    from .config_table import ConfigTableModel
    from .derivatives import DerivativeModel

    if isinstance(aero, DerivativeModel):
        return [aero]
    if isinstance(aero, ConfigTableModel):
        return list(aero.models.reshape(-1))
    return []


def large_alpha_risks(aircraft) -> list[str]:
    """What a stability-derivative model does past :data:`DERIVATIVE_ALPHA_LIMIT_DEG` of
    angle of attack: the risks :func:`large_alpha_warnings` names (none for another
    aerodynamic model, or one with nothing that depends on alpha there).

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft

    Returns
    -------
    list of str
    """
    models = _derivative_sets(aircraft.aero)
    if not models:
        return []
    sets = [m.d for m in models]
    risks = []
    if not all(math.isfinite(m.a_stall_pos) for m in models):
        if any(d.CLa != 0.0 or d.CDa != 0.0 or d.Cma != 0.0 for d in sets):
            cl180 = max(abs(d.CL0 + d.CLa * math.pi) for d in sets)
            risks.append(
                "it has no stall (no CLmax): the attached-flow lift, drag and pitching moment, linear in "
                f"alpha, act at every angle (|CL0 + CLa alpha| reaches {cl180:.3g} at 180 deg) and jump when "
                "alpha wraps through +/-180 deg"
            )
    else:
        risks.append(
            "past the stall its lift, drag and pitching moment are a flat-plate normal force blended in "
            "(Beard & McLain, *Small Unmanned Aircraft*, 2012), not data of the airplane"
        )
    linear = [f"{n} alpha" for n in ("CYa", "Cla", "Cna") if any(getattr(d, n) != 0.0 for d in sets)]
    if linear:
        risks.append(
            f"{', '.join(linear)} stay linear in alpha at every angle and jump by 2 pi times their "
            "derivative when alpha wraps through +/-180 deg"
        )
    return risks


#: the end of a large-alpha warning: where the model's validity is described
_LARGE_ALPHA_TAIL = '(docs/derivative-model.md, "Large angles of attack")'


def large_alpha_warnings(aircraft, t, alpha) -> list[str]:
    """The first recorded instant at which |alpha| passes :data:`DERIVATIVE_ALPHA_LIMIT_DEG`
    on a stability-derivative model, and what the model does there.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
        The aircraft flown.
    t, alpha : array_like
        The recorded times [s] and angles of attack [rad] of the flight.

    Returns
    -------
    list of str
        One warning, or none (another aerodynamic model, |alpha| within the limit, or a model
        with nothing that depends on alpha there: no stall blend and no term linear in alpha,
        such as the all-zero model of a body without aerodynamics).
    """
    import numpy as np

    a = np.abs(np.asarray(alpha, dtype=float))
    past = np.flatnonzero(a > math.radians(DERIVATIVE_ALPHA_LIMIT_DEG))
    if past.size == 0:
        return []
    risks = large_alpha_risks(aircraft)
    if not risks:
        return []
    k = int(past[0])
    return [
        f"{aircraft.name or 'the aircraft'}: |alpha| reached {math.degrees(float(a[k])):.1f} deg at "
        f"t = {float(np.asarray(t)[k]):.3f} s, beyond {DERIVATIVE_ALPHA_LIMIT_DEG:g} deg and far past the "
        f"stall, where its stability-derivative model does not describe the airplane: {'; '.join(risks)}; "
        f"the flight from there on is not the airplane's {_LARGE_ALPHA_TAIL}"
    ]


def batch_large_alpha_warnings(aircraft, peak_alpha) -> list[str]:
    """:func:`large_alpha_warnings` for the members of a batch, from their summaries: one
    warning per aircraft (by name: the dispersed copies of one airplane together) whose
    members' largest |alpha| passes the limit, with how many and the first of them (whose
    model's risks it names).

    Parameters
    ----------
    aircraft : sequence of flightdyn.aircraft.Aircraft or None
        Each member's aircraft (None for a member not flown).
    peak_alpha : array_like
        Each member's largest |alpha| over its recorded points [rad] (NaN for one not flown).

    Returns
    -------
    list of str
    """
    import numpy as np

    peak = np.asarray(peak_alpha, dtype=float)
    limit = math.radians(DERIVATIVE_ALPHA_LIMIT_DEG)
    groups: dict[str, list[int]] = {}  # by aircraft name: dispersed members of one airplane warn once
    for i in range(peak.size):
        if aircraft[i] is not None and peak[i] > limit:
            groups.setdefault(aircraft[i].name or "the aircraft", []).append(i)
    out = []
    for name, mine in groups.items():
        first = mine[0]
        risks = large_alpha_risks(aircraft[first])
        if not risks:
            continue
        out.append(
            f"{name}: {len(mine)} of {peak.size} members passed {DERIVATIVE_ALPHA_LIMIT_DEG:g} "
            f"deg of |alpha| (member {first}: {math.degrees(float(peak[first])):.1f} deg), far past the stall, "
            f"where its stability-derivative model does not describe the airplane: {'; '.join(risks)}; their "
            f"flights from there on are not the airplane's {_LARGE_ALPHA_TAIL}"
        )
    return out
