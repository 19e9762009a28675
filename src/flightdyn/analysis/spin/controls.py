"""The control settings of a right spin: pro-spin, anti-spin and neutral, at an aircraft's limits.

Signs are flightdyn's (docs/conventions.md); the settings and their sources are in docs/spin.md,
"With the pro-spin controls of the free-spin tests".
"""

from __future__ import annotations

import numpy as np

#: The named control settings of a right spin: 'pro-spin' is the setting of the free-spinning
#: model tests (stick full back: elevator at its trailing-edge-up limit; full rudder with the
#: spin: trailing edge right, its negative limit; ailerons neutral), 'anti-spin' the recovery
#: setting of :func:`~flightdyn.analysis.spin.entry.recovery_inputs` (full rudder against the
#: spin, stick forward: elevator +5 deg, ailerons neutral), 'neutral' all zero.  "limit" takes
#: the aircraft's own limit (model A: elevator -25 deg, rudder -25 / +25 deg); the degrees
#: beside it are used for an aircraft that declares no limits.
CONTROL_SETS: dict[str, dict[str, tuple[str, float]]] = {
    "neutral": {"elevator": ("value", 0.0), "rudder": ("value", 0.0), "aileron": ("value", 0.0)},
    "pro-spin": {"elevator": ("min", -25.0), "rudder": ("min", -25.0), "aileron": ("value", 0.0)},
    "anti-spin": {"elevator": ("value", 5.0), "rudder": ("max", 25.0), "aileron": ("value", 0.0)},
}


def spin_controls(
    name: str = "neutral",
    aircraft=None,
    *,
    elevator: float | None = None,
    rudder: float | None = None,
    aileron: float | None = None,
    field_prefix: str = "",
) -> dict[str, float]:
    """Control deflections of a named setting of :data:`CONTROL_SETS` for a right spin.

    Parameters
    ----------
    name : str, optional
        'neutral' (default), 'pro-spin' or 'anti-spin'.
    aircraft : Aircraft or None, optional
        Whose control limits the setting takes; None: the degrees of :data:`CONTROL_SETS`.
    elevator, rudder, aileron : float, optional
        Deflections [rad] given explicitly in place of the set's value.
    field_prefix : str, optional
        Prefix of the field an error names (e.g. '--' for a command-line option).

    Returns
    -------
    dict
        ``{"elevator", "rudder", "aileron"}`` deflections [rad].

    Raises
    ------
    InputError
        An unknown setting, or a value outside the aircraft's control limits.

    Examples
    --------
    >>> spin_controls("neutral")
    {'elevator': 0.0, 'rudder': 0.0, 'aileron': 0.0}
    """
    from ...errors import InputError

    if name not in CONTROL_SETS:
        raise InputError(
            file="argument", field=f"{field_prefix}controls", value=name, expected=f"one of {', '.join(CONTROL_SETS)}"
        )
    specs = getattr(aircraft, "controls", None) or {}
    out = {}
    for surface, (rule, deg) in CONTROL_SETS[name].items():
        spec = specs.get(surface)
        out[surface] = float(getattr(spec, rule)) if (rule != "value" and spec is not None) else float(np.radians(deg))
    for surface, v in (("elevator", elevator), ("rudder", rudder), ("aileron", aileron)):
        if v is not None:
            out[surface] = float(v)
    for surface, v in out.items():
        spec = specs.get(surface)
        if not np.isfinite(v) or (spec is not None and not spec.min - 1e-12 <= v <= spec.max + 1e-12):
            lim = (
                f"within the {surface}'s limits {np.degrees(spec.min):+.1f} to {np.degrees(spec.max):+.1f} deg"
                if spec is not None
                else "a finite angle"
            )
            raise InputError(
                file="argument", field=f"{field_prefix}{surface}", value=f"{np.degrees(v):.4g} deg", expected=lim
            )
    return out


def spin_setting(
    name: str | None,
    aircraft,
    *,
    elevator: float | None = None,
    rudder: float | None = None,
    aileron: float | None = None,
    config: str = "BWHV",
    field_prefix: str = "",
) -> tuple[str, dict[str, float] | None]:
    """The control setting of the equilibria: a named set, with single surfaces replaced.

    Parameters
    ----------
    name : str or None
        A setting of :data:`CONTROL_SETS`; None: 'neutral'.
    aircraft : Aircraft
        The rotary 6-DOF model whose limits bound the deflections.
    elevator, rudder, aileron : float, optional
        Deflections [rad] in place of the setting's values.
    config : str, optional
        The build-up balanced; deflections need 'BWHV' (the rotary model), the TM-4009
        build-ups have no control surfaces.
    field_prefix : str, optional
        Prefix of the field an error names (e.g. '--').

    Returns
    -------
    label : str
        The setting's name, 'selected' for single surfaces alone, or '<name> (edited)'.
    controls : dict or None
        The deflections [rad]; None for the all-neutral setting (the TM-4009 build-up is
        balanced then, without the rotary model).

    Raises
    ------
    InputError
        An unknown setting, a deflection beyond the limits, or deflections with another
        build-up than BWHV.

    Examples
    --------
    >>> spin_setting(None, None)
    ('neutral', None)
    """
    from ...errors import InputError

    name = name or "neutral"
    if name not in CONTROL_SETS:
        raise InputError(
            file="argument", field=f"{field_prefix}controls", value=name, expected=f"one of {', '.join(CONTROL_SETS)}"
        )
    given = {k: v for k, v in (("elevator", elevator), ("rudder", rudder), ("aileron", aileron)) if v is not None}
    if name == "neutral" and not any(given.values()):
        if given:  # explicit zeros: the neutral setting, said so
            spin_controls("neutral", None, **given, field_prefix=field_prefix)
        return name, None
    if config != "BWHV":
        raise InputError(
            file="argument",
            field=f"{field_prefix}config",
            value=config,
            expected="BWHV with control deflections: the TM-4009 build-ups have no control surfaces; "
            "the rotary 6-DOF model of the tail (BWHV) carries the controls",
        )
    ctl = spin_controls(name, aircraft, **given, field_prefix=field_prefix)
    label = name if not given else ("selected" if name == "neutral" else f"{name} (edited)")
    return label, ctl
