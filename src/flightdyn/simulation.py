"""Time integration of the 6-DOF model: starts, inputs, integrators, stop criteria, recording.

:func:`simulate` flies an aircraft and returns a :class:`SimulationResult`.  Integrators: ``rk4`` (fixed step, deterministic, real-time capable; the quaternion is
renormalised after every step) and ``adaptive`` (scipy ``solve_ivp``, RK45/DOP853 with
tolerances).  Stop criteria (the Navion report): ground impact (altitude <= ``altitude_min``),
load factor outside the structural limits, non-finite or diverging state, leaving the
atmosphere model, and user events ``event(t, x, evaluation) -> str | None``.  The result
says why and when the run stopped; nothing is returned as NaN.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

import numpy as np

from .aero.base import aero_member
from .aircraft import Aircraft
from .atmosphere import H_MAX, H_MIN
from .dynamics import Environment, Evaluation, evaluate, initial_state, normalize_state
from .errors import FlightdynError, InputError
from .inputs import Signal, as_signal, check_run
from .results import TimeHistory, build_history


#: the run length when none is given: Python, the command line and scenario files alike [s]
DEFAULT_DURATION = 60.0
#: a flight that starts at the ground level stops once it sinks this far below it [m]
GROUND_MARGIN = 0.1
#: the default start's airspeed over the stall speed: the approach-speed margin 1.3 V_stall
#: (Anderson, *Aircraft Performance and Design*, 1999, landing performance)
START_SPEED_FACTOR = 1.3
#: default start altitudes [m]: small unmanned aircraft (under 25 kg, the small-UAS class of
#: the FAA's 14 CFR Part 107) fly at 100 m, below that rule's 400 ft (122 m) ceiling; others at 1000 m
SMALL_UAS_MASS, SMALL_UAS_ALTITUDE, DEFAULT_ALTITUDE = 25.0, 100.0, 1000.0
#: keys of a trim start and the dimension of each (numbers SI, texts with their units)
TRIM_KEYS = {
    "speed": "speed",
    "altitude": "length",
    "gamma": "angle",
    "bank": "angle",
    "sideslip": "angle",
    "heading": "angle",
}


def default_start(
    aircraft: Aircraft, altitude: float | None = None, *, env: Environment = Environment(), config=None
) -> dict:
    """The start of a run that gives no speed or altitude.

    Altitude: 100 m for a small unmanned aircraft (under 25 kg, the small-UAS class of the
    FAA's 14 CFR Part 107, below its 400 ft ceiling), 1000 m otherwise.  Airspeed: 1.3 times
    the stall speed at that altitude (the approach-speed margin; Anderson, *Aircraft
    Performance and Design*, 1999), V_s = sqrt(2 W / (rho S CLmax)) with CLmax the maximum of
    the lift curve (:func:`flightdyn.analysis.trim.stall_speed`); for a model without a stall,
    the speed of the best lift-to-drag ratio.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    altitude : float, optional
        [m]; by the aircraft's mass by default.
    env : flightdyn.dynamics.Environment, optional
        The atmosphere.
    config : mapping of str to float, optional
        The configuration of a morphing aircraft [rad].

    Returns
    -------
    dict
        ``{'speed': m/s, 'altitude': m, 'basis': str}``; ``basis`` says which speed, in words.

    Raises
    ------
    flightdyn.errors.InputError
        For a lift curve with no stall and no positive lift-to-drag ratio.

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.simulation import default_start
    >>> start = default_start(fd.load_aircraft("navion"))
    >>> start["altitude"], start["basis"][:24]
    (1000.0, '1.3 x the stall speed 30')
    """
    from .analysis.trim import _stall_alpha, stall_speed

    if altitude is None:
        m = float(aircraft.mass.state(0.0).mass)
        altitude = SMALL_UAS_ALTITUDE if m < SMALL_UAS_MASS else DEFAULT_ALTITUDE
    rho = float(env.density(altitude))
    if _stall_alpha(aircraft, 50.0, rho, config) is not None:
        vs, clmax = stall_speed(aircraft, altitude, env=env, config=config)
        return {
            "speed": START_SPEED_FACTOR * vs,
            "altitude": float(altitude),
            "basis": f"{START_SPEED_FACTOR:g} x the stall speed {vs:.2f} m/s (CLmax {clmax:.3g}) at {altitude:g} m",
        }
    from .aero.base import FlowState

    a = np.radians(np.linspace(0.0, 20.0, 201))
    flow = FlowState(
        V=np.full_like(a, 50.0),
        alpha=a,
        beta=np.zeros_like(a),
        rho=rho,
        config={k: np.full_like(a, v) for k, v in (config or {}).items()},
    )
    co = aircraft.aero.coefficients(flow, aircraft.neutral_controls())
    CX, CZ = np.asarray(co.CX, float), np.asarray(co.CZ, float)
    CL, CD = CX * np.sin(a) - CZ * np.cos(a), -CX * np.cos(a) - CZ * np.sin(a)
    ok = (CL > 0) & (CD > 0)
    if not ok.any():
        raise InputError(
            field="trim.speed",
            value=None,
            expected=f"a start speed for {aircraft.name}: its lift curve has no stall and no "
            f"positive lift-to-drag ratio to choose one from",
        )
    k = int(np.argmax(np.where(ok, CL / np.where(ok, CD, 1.0), -np.inf)))
    W = float(aircraft.mass.state(0.0).mass) * env.gravity
    V = float(np.sqrt(2 * W / (rho * aircraft.aero.reference.area * CL[k])))
    return {
        "speed": V,
        "altitude": float(altitude),
        "basis": f"the speed of the best lift-to-drag ratio ({CL[k] / CD[k]:.1f} at CL {CL[k]:.3g}; the "
        f"model has no stall) at {altitude:g} m",
    }


def trim_condition(
    aircraft: Aircraft,
    trim: Mapping,
    *,
    env: Environment = Environment(),
    config=None,
    file: str | None = None,
    field: str = "trim",
) -> dict:
    """A trim start as SI floats.

    Numbers are SI (m/s, m, rad); a text (``'176 ft/s'``, ``'5 deg'``) or a pint quantity
    carries its unit (:func:`flightdyn.units.to_si`).  An unknown key is an
    :class:`~flightdyn.errors.InputError` that names the nearest known one (``'alt'``: did
    you mean 'altitude'?).  A missing speed or altitude comes from :func:`default_start`.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    trim : mapping
        ``speed`` (true airspeed, or ``'120 kt CAS'`` / ``'61 m/s EAS'``), ``altitude``,
        ``gamma``, ``bank``, ``sideslip``, ``heading``.
    env : flightdyn.dynamics.Environment, optional
        The atmosphere.
    config : mapping of str to float, optional
        The configuration of a morphing aircraft.
    file : str, optional
        The file, for the error message.
    field : str, optional
        The field of the mapping in the file.

    Returns
    -------
    dict
        ``speed`` (true airspeed, m/s), ``altitude`` (m), the given angles (rad); ``basis``
        where the default start filled in, ``speed_cas`` / ``speed_eas`` as given.

    Raises
    ------
    flightdyn.errors.InputError
        For an unknown key, a value of the wrong dimension or a speed that is not positive.

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.simulation import trim_condition
    >>> round(trim_condition(fd.load_aircraft("navion-textbook"), {"speed": "176 ft/s", "altitude": 0})["speed"], 6)
    53.6448
    """
    from .atmosphere import parse_airspeed, true_airspeed
    from .units import to_si

    kind = "TAS"
    if not isinstance(trim, Mapping):
        raise InputError(
            file=file,
            field=field,
            value=trim,
            expected="a mapping such as {'speed': '176 ft/s', 'altitude': '1000 ft'}",
        )
    out: dict = {}
    for key, value in trim.items():
        if key not in TRIM_KEYS:
            from .io.files import _suggest

            where = f"{file}: " if file else ""
            raise InputError(
                f"{where}field '{field}.{key}' is not a known key of a trim start{_suggest(str(key), TRIM_KEYS)}",
                file=file,
                field=f"{field}.{key}",
            )
        if value is None:
            continue
        if hasattr(value, "magnitude") and hasattr(value, "units"):  # a pint quantity
            value = f"{value.magnitude} {value.units}"
        elif isinstance(value, (np.floating, np.integer)):
            value = float(value)
        if key == "speed":  # '120 kt CAS', '61 m/s EAS': converted to TAS at the altitude below
            out[key], kind = parse_airspeed(value, field=f"{field}.{key}", file=file, bare_is_si=True)
        else:
            out[key] = to_si(value, TRIM_KEYS[key], field=f"{field}.{key}", file=file)
    if "speed" not in out or "altitude" not in out:
        start = default_start(aircraft, out.get("altitude"), env=env, config=config)
        out.setdefault("altitude", start["altitude"])
        out.setdefault("speed", start["speed"])
        out["basis"] = start["basis"]
    if kind != "TAS" and "speed" in trim:
        out[f"speed_{kind.lower()}"] = out["speed"]  # as given, calibrated or equivalent (ISA)
        out["speed"] = float(true_airspeed(out["speed"], out["altitude"], kind))
    if not out["speed"] > 0:
        raise InputError(file=file, field=f"{field}.speed", value=trim.get("speed"), expected="a positive airspeed")
    return out


@dataclass(frozen=True)
class StopCriteria:
    """When a run stops before its end (the result's ``stop_reason`` says which).

    Parameters
    ----------
    altitude_min : float, optional
        The ground level [m]: ``'ground_impact'`` at or below it.
    altitude_max : float, optional
        [m]: ``'altitude_max'`` above it (the top of the atmosphere model by default).
    nz_min, nz_max : float or None, optional
        Load-factor limits (``'load_factor'``); None: the aircraft's structural limits.
    speed_max : float, optional
        [m/s]: ``'diverged'`` above it.
    rate_max : float, optional
        [rad/s], any body rate: ``'diverged'`` above it.
    events : tuple of callable, optional
        ``event(t, x, evaluation) -> str | None``: a text stops the run (``'event'``, the
        text its message).  A run with events is integrated in Python.

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.inputs import Step
    >>> from flightdyn.simulation import StopCriteria
    >>> res = fd.simulate(fd.load_aircraft("navion"), duration=30.0, inputs={"elevator": Step(1.0, 0.05)},
    ...                   stop=StopCriteria(altitude_min=950.0))       # nose down from 1000 m
    >>> res.stop_reason, round(res.stop_time, 2)
    ('ground_impact', 8.96)
    """

    altitude_min: float = 0.0
    altitude_max: float = 32000.0
    nz_min: float | None = None  # None: the aircraft's structural limits
    nz_max: float | None = None
    speed_max: float = 300.0
    rate_max: float = 50.0  # rad/s, any body rate: divergence
    events: tuple[Callable, ...] = ()


@dataclass
class SimulationResult:
    """A run: its :class:`~flightdyn.results.TimeHistory` (SI), why and when it stopped.

    Attributes are SI; :meth:`summary` (= :meth:`to_dict`, what ``summary.json`` holds)
    follows the unit rule of every file and JSON: angles in degrees under ``*_deg``, angular
    rates in deg/s under ``*_deg_s``, the rest SI.

    Parameters
    ----------
    history : flightdyn.results.TimeHistory
        Every channel at the recorded times (SI).
    stop_reason : str
        ``'duration'`` (the end of the run), ``'ground_impact'``, ``'altitude_max'``,
        ``'load_factor'``, ``'diverged'``, ``'non_finite'`` or ``'event'``.
    stop_time : float
        When it stopped [s].
    message : str
        Why, in words.
    aircraft : str, optional
        The aircraft's name.
    initial_controls : dict, optional
        The controls at t = 0: rad for surfaces, a fraction 0..1 for a throttle.
    initial_controls_units : dict, optional
        Control name -> ``'rad'`` or ``'1'``.
    controller_states : dict, optional
        Controller state name -> its values at the recorded times.
    compiled : bool, optional
        Whether it ran on the compiled engine.
    python_path_reason : str or None, optional
        Why not, if it did not.
    start : dict, optional
        The trim start (SI) and how it was chosen.
    turbulence : flightdyn.turbulence.TurbulenceRecord or None, optional
        The turbulence record flown.
    """

    history: TimeHistory
    stop_reason: str
    stop_time: float
    message: str
    aircraft: str = ""
    initial_controls: dict = field(default_factory=dict)  # SI: rad for surfaces, fraction for throttle
    initial_controls_units: dict = field(default_factory=dict)  # name -> 'rad' or '1'
    controller_states: dict = field(default_factory=dict)  # name -> values at the recorded times
    compiled: bool = True  # ran on the compiled engine
    python_path_reason: str | None = None  # why not, if it did not
    start: dict = field(default_factory=dict)  # the trim start (SI) and how it was chosen
    turbulence: object | None = None  # the turbulence record flown (TurbulenceRecord)

    def summary(self) -> dict:
        """The run as JSON writes it (``summary.json``).

        Returns
        -------
        dict
            ``aircraft``, ``stop_reason``, ``stop_time``, ``message``, ``samples``, ``final``
            (the last sample of every channel), ``units`` (of every name of ``final``),
            ``extremes`` (min, max of the main channels), ``initial_controls``, ``start`` and
            ``engine``; names and values by the unit rule (``alpha_deg``, ``p_deg_s``,
            ``elevator_deg``, ``throttle``).

        Examples
        --------
        >>> import flightdyn as fd
        >>> res = fd.simulate(fd.load_aircraft("navion"), duration=2.0)
        >>> s = res.summary()
        >>> s["stop_reason"], s["units"]["theta_deg"], s["engine"]
        ('duration', 'deg', 'compiled')
        """
        from .results import output_value

        h = self.history
        final, units = {}, {}
        for k, v in h.channels.items():
            key, val, unit = output_value(k, float(v[-1]), h.units.get(k, ""))
            final[key], units[key] = val, unit
        extremes = {}
        for k in ("altitude", "V", "alpha", "beta", "nz", "phi", "theta", "p", "q", "r"):
            if k in h.channels:
                key, lo, unit = output_value(k, float(np.min(h.channels[k])), h.units.get(k, ""))
                _, hi, _ = output_value(k, float(np.max(h.channels[k])), h.units.get(k, ""))
                extremes[key] = {"min": lo, "max": hi, "unit": unit}
        controls = {}
        for k, v in self.initial_controls.items():
            key, val, _ = output_value(k, float(v), self.initial_controls_units.get(k) or _control_unit(None, k))
            controls[key] = val
        return {
            "aircraft": self.aircraft,
            "stop_reason": self.stop_reason,
            "stop_time": self.stop_time,
            "message": self.message,
            "samples": len(h.t),
            "final": final,
            "units": units,
            "extremes": extremes,
            "initial_controls": controls,
            "start": _start_dict(self.start),
            "engine": "compiled" if self.compiled else f"python ({self.python_path_reason})",
        }

    def to_dict(self) -> dict:
        """The same as :meth:`summary`."""
        return self.summary()


def _start_dict(start: dict) -> dict:
    """The start as JSON writes it: the trim condition by the unit rule, and its basis."""
    from .results import output_value

    units = {"speed": "m/s", "altitude": "m", "gamma": "rad", "bank": "rad", "sideslip": "rad", "heading": "rad"}
    out = {}
    for k, v in start.items():
        if k in units:
            key, val, _ = output_value(k, float(v), units[k])
            out[key] = val
        else:
            out[k] = v
    return out


def _control_unit(spec, name: str) -> str:
    """'1' (a fraction 0..1) for a throttle-like control (ControlSpec unit '1'), 'rad' for a surface."""
    if spec is not None:
        return "1" if spec.unit == "1" else "rad"
    return "1" if name.startswith("throttle") else "rad"


def _check_stop(t, x, ev: Evaluation, ac: Aircraft, stop: StopCriteria) -> tuple[str, str] | None:
    if not np.all(np.isfinite(x)):
        return "non_finite", "the state became non-finite"
    h = -x[2]
    if h <= stop.altitude_min:
        return "ground_impact", f"reached the ground (altitude {stop.altitude_min:g} m)"
    if h > stop.altitude_max:
        return "altitude_max", f"altitude {h:.0f} m is above the envelope ({stop.altitude_max:g} m)"
    nz_max = stop.nz_max if stop.nz_max is not None else ac.limits.nz_max
    nz_min = stop.nz_min if stop.nz_min is not None else ac.limits.nz_min
    nz = float(ev.nz)
    what_max = "the load-factor stop" if stop.nz_max is not None else "the structural limit"
    what_min = "the load-factor stop" if stop.nz_min is not None else "the structural limit"
    if nz > nz_max:
        return "load_factor", f"load factor {nz:.2f} exceeded {what_max} {nz_max:g}"
    if nz < nz_min:
        return "load_factor", f"load factor {nz:.2f} fell below {what_min} {nz_min:g}"
    if float(ev.V) > stop.speed_max:
        return "diverged", f"airspeed {float(ev.V):.1f} m/s exceeded {stop.speed_max:g} m/s"
    if np.max(np.abs(x[6:9])) > stop.rate_max:
        return "diverged", f"a body rate exceeded {stop.rate_max:g} rad/s"
    for event in stop.events:
        why = event(t, x, ev)
        if why:
            return "event", str(why)
    return None


def prepare_start(
    aircraft: Aircraft,
    *,
    schedule,
    trim,
    x0,
    controls,
    env: Environment,
    stop: StopCriteria,
    controllers: Sequence = (),
    stacklevel: int = 2,
):
    """The checks and the start of a run, for :func:`simulate` and the batch (:func:`flightdyn.batch.simulate_batch`).

    Checks the configuration schedule against the aircraft's variables and its aerodynamic
    table, the controllers, the altitude against the atmosphere and the ground level (a start
    on the ground level lowers it by :data:`GROUND_MARGIN`, with a warning); solves the start
    state (a trim, with ``heading``, or ``x0``) and the base controls.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    schedule : flightdyn.configuration.ConfigSchedule or None
        The configuration over time.
    trim : mapping or None
        A trim start (:func:`trim_condition`); None with ``x0`` None: the default start.
    x0 : array_like or None
        A (13,) initial state instead.
    controls : mapping or None
        Controls held in the trim, or the controls of ``x0``.
    env : flightdyn.dynamics.Environment
    stop : StopCriteria
    controllers : sequence, optional
        Controller blocks, validated here.
    stacklevel : int, optional
        Of the ground-level warning.

    Returns
    -------
    tuple
        ``(config at t = 0, controllers, x0, base controls, start record, stop criteria)``.

    Raises
    ------
    flightdyn.errors.InputError
        For both a trim and ``x0``, an altitude outside the atmosphere or below the ground.
    """
    import warnings
    from dataclasses import replace

    specs = getattr(aircraft, "configuration", {}) or {}
    if schedule is not None:
        schedule.check(specs)
        ranges = aero_member(aircraft.aero, "config_ranges")()
        if ranges is not None:
            schedule.check_ranges(ranges, "the range of the aerodynamic table")
    cfg0 = schedule.at(0.0)[0] if schedule is not None else None
    if controllers:
        from .controllers import validate

        controllers = tuple(controllers)
        validate(controllers, aircraft)
    if trim is not None and x0 is not None:
        raise InputError(
            field="trim", value=dict(trim), expected="either a trim condition or an initial state x0, not both"
        )
    if x0 is None:
        from .analysis.trim import solved_controls
        from .analysis.trim import trim as do_trim

        trim = trim_condition(aircraft, {} if trim is None else trim, env=env, config=cfg0)
        extra = {k: trim[k] for k in ("gamma", "bank", "sideslip") if trim.get(k) is not None}
        held = {k: v for k, v in (controls or {}).items() if k not in solved_controls(aircraft)}
        tr = do_trim(aircraft, trim["speed"], trim["altitude"], env=env, config=cfg0, controls=held, **extra)
        x0 = tr.state.copy()
        start = {"kind": f"{tr.condition} trim", **trim}
        if trim.get("heading"):
            # same air-relative flight on another heading: rotate the attitude about the
            # vertical and re-add the (earth-fixed) wind in the new body axes
            from .frames import euler_to_quat, quat_to_dcm, quat_to_euler

            wind = np.asarray(env.wind(0.0, x0[0:3]), dtype=float)
            v_air = x0[3:6] - quat_to_dcm(x0[9:13]) @ wind
            phi, th, psi = quat_to_euler(x0[9:13])
            x0[9:13] = euler_to_quat(phi, th, float(psi) + float(trim["heading"]))
            x0[3:6] = v_air + quat_to_dcm(x0[9:13]) @ wind
        base = dict(tr.controls)
        if controls:
            base.update(controls)
    else:
        base = aircraft.neutral_controls()
        base.update(controls or {})
        start = {"kind": "initial state"}
    x0 = normalize_state(np.asarray(x0, dtype=float))
    h0 = -x0[2]
    if not (H_MIN <= h0 <= stop.altitude_max):
        raise InputError(
            field="altitude",
            value=float(h0),
            expected=f"an initial altitude inside the atmosphere model, {H_MIN:g} m to "
            f"{min(H_MAX, stop.altitude_max):g} m",
        )
    if h0 < stop.altitude_min:
        raise InputError(
            field="altitude",
            value=float(h0),
            expected=f"an initial altitude at or above the ground level of the stop criteria ({stop.altitude_min:g} m)",
        )
    if h0 < stop.altitude_min + GROUND_MARGIN:
        # a flight at sea level over ground at sea level: legal, but any sink is a ground impact
        where = "at" if h0 == stop.altitude_min else f"{h0 - stop.altitude_min:.3g} m above"
        warnings.warn(
            f"the flight starts {where} the ground level of the stop criteria "
            f"({stop.altitude_min:g} m): it stops as a ground impact once it sinks "
            f"{GROUND_MARGIN:g} m below that level (lower stop.altitude_min to fly lower)",
            UserWarning,
            stacklevel=stacklevel,
        )
        stop = replace(stop, altitude_min=stop.altitude_min - GROUND_MARGIN)
    return cfg0, controllers, x0, base, start, stop


def simulate(
    aircraft: Aircraft,
    *,
    duration: float = DEFAULT_DURATION,
    dt: float = 0.01,
    x0=None,
    trim: Mapping | None = None,
    controls: Mapping[str, float] | None = None,
    inputs: Mapping[str, object] | None = None,
    integrator: str = "rk4",
    env: Environment = Environment(),
    stop: StopCriteria = StopCriteria(),
    rtol: float = 1e-8,
    atol: float = 1e-8,
    record_every: int = 1,
    output_rate: float | None = None,
    config=None,
    controllers: Sequence = (),
    inertia_rates: bool = True,
    progress: Callable[[float], None] | None = None,
) -> SimulationResult:
    """Fly an aircraft for ``duration`` seconds on the 6-DOF equations of motion.

    Start from ``x0`` (13-state vector) with ``controls``, or from a trim
    ``trim={'speed': V, 'altitude': h}``, optionally with ``gamma`` (climb), ``bank``
    (coordinated turn), ``sideslip`` (steady sideslip) and ``heading``: numbers are SI (m/s,
    m, rad), a text or a pint quantity carries its unit (``'176 ft/s'``, ``'5 deg'``), an
    unknown key is refused with the nearest known one (:func:`trim_condition`).  A missing
    speed or altitude, or no start at all, is the aircraft's default start
    (:func:`default_start`: 1.3 times its stall speed).  With a trim, ``controls`` the trim
    does not solve for are held in it (a flap, ``{'throttle_2': 0.0}``: an engine out, the
    trim then needs rudder); those it solves for replace its values afterwards.
    ``inputs`` maps control names to signals
    (:mod:`flightdyn.inputs`), numbers or callables ``f(t, state)``; they add to the
    initial control values unless marked absolute.

    ``config``: the configuration of a morphing aircraft, a
    :class:`~flightdyn.configuration.ConfigSchedule` (values and rates over time, seen by the
    aerodynamics, the mass, the inertia and its rate) or a mapping name -> value (fixed);
    the trim is made in the configuration at t = 0.  ``controllers``: controller blocks
    (:mod:`flightdyn.controllers`), whose states are integrated with the aircraft's and whose
    outputs add to the controls.  ``inertia_rates=False`` drops the I_dot w term of the moment
    equation (to see what the inertia rates of a morphing aircraft do).  ``output_rate`` [Hz]
    (or ``record_every`` steps) records the history at a lower rate than the integration step.

    Every bundled model runs on the compiled engine (:mod:`flightdyn.engine`).  A model
    written in Python, an input given as a Python callable ``f(t, state)``, a user event or
    the adaptive integrator run in Python instead: exact, but hundreds of times slower (a
    warning says so on long runs).

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
        The aircraft (:func:`flightdyn.io.files.load_aircraft`).
    duration : float, optional
        [s]; :data:`DEFAULT_DURATION` (60 s) by default.
    dt : float, optional
        Integration step [s] (RK4), or the first step of the adaptive integrator; refused
        beyond RK4's stability limit for the airplane at the start.
    x0 : array_like, optional
        (13,) initial state: north, east, down [m], u, v, w [m/s], p, q, r [rad/s],
        q0..q3 (the attitude quaternion).
    trim : mapping, optional
        A trim start: ``speed``, ``altitude``, ``gamma``, ``bank``, ``sideslip``, ``heading``.
    controls : mapping of str to float, optional
        With a trim: the controls held in it; with ``x0``: the controls at the start.
    inputs : mapping, optional
        Control name -> a :class:`~flightdyn.inputs.Signal`, a number or ``f(t, state)``.
    integrator : {'rk4', 'adaptive'}, optional
        Fixed-step RK4 or scipy's ``solve_ivp``.
    env : flightdyn.dynamics.Environment, optional
        Atmosphere, wind, gusts, turbulence.
    stop : StopCriteria, optional
        When to stop before the end.
    rtol, atol : float, optional
        Tolerances of the adaptive integrator.
    record_every : int, optional
        Record every n-th step.
    output_rate : float, optional
        Record at this rate [Hz] instead.
    config : ConfigSchedule or mapping, optional
        The configuration of a morphing aircraft.
    controllers : sequence, optional
        Controller blocks (:mod:`flightdyn.controllers`).
    inertia_rates : bool, optional
        Whether the I_dot w term of the moment equation is kept.
    progress : callable, optional
        ``progress(t)`` during a Python-path run.

    Returns
    -------
    SimulationResult
        The history, why and when the run stopped.

    Raises
    ------
    flightdyn.errors.InputError
        For a bad duration, step, integrator, start, input or controller.

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.inputs import Doublet
    >>> ac = fd.load_aircraft("navion-textbook")
    >>> res = fd.simulate(ac, duration=2.0, trim={"speed": 53.64, "altitude": 1000.0})
    >>> res.stop_reason
    'duration'
    >>> res = fd.simulate(ac, duration=10.0, trim={"speed": "176 ft/s", "altitude": "1000 ft"},
    ...                   inputs={"elevator": Doublet(start=1.0, duration=1.0, amplitude=0.035)})
    >>> round(float(res.history["alpha"].max()), 3), len(res.history.t)
    (0.019, 1001)
    """
    import warnings

    from .configuration import as_schedule

    if not (duration > 0 and 0 < dt <= duration):
        raise InputError(f"need duration > 0 and 0 < dt <= duration (got duration={duration} s, dt={dt} s)")
    if integrator not in ("rk4", "adaptive"):
        raise InputError(field="integrator", value=integrator, expected="'rk4' or 'adaptive'")
    specs = getattr(aircraft, "configuration", {}) or {}
    schedule = as_schedule(config, specs)
    cfg0, controllers, x0, base, start, stop = prepare_start(
        aircraft,
        schedule=schedule,
        trim=trim,
        x0=x0,
        controls=controls,
        env=env,
        stop=stop,
        controllers=controllers,
        stacklevel=3,
    )
    for name in inputs or {}:
        if name not in aircraft.controls:
            raise InputError(
                field=f"inputs.{name}",
                value=name,
                expected=f"a control of {aircraft.name}: {', '.join(aircraft.controls)}",
            )
    signals = {n: as_signal(s) for n, s in (inputs or {}).items()}
    for msg in check_run(aircraft, x0, env, signals, base, duration):  # clipped inputs, late starts, Mach
        warnings.warn(msg, UserWarning, stacklevel=2)
    if output_rate is not None:
        if not (np.isfinite(output_rate) and output_rate > 0):
            raise InputError(field="output_rate", value=output_rate, expected="a positive rate [Hz]")
        record_every = max(1, int(round(1.0 / (output_rate * dt))))
    n, dt = steps_for(duration, dt)
    if integrator == "rk4":
        check_step(aircraft, x0, base, env, dt, cfg0)
    from .turbulence import realise_for_run

    env = realise_for_run(env, x0, duration, dt)  # turbulence: a record on the run's grid, frozen at the start

    def config_at(t):
        if schedule is None:
            return None, None
        c, r = schedule.at(t)
        return c, (r if inertia_rates else {k: 0.0 for k in r})

    def control_values(t, x):
        c = dict(base)
        for nm, s in signals.items():
            val = s(t, x)
            c[nm] = val if s.absolute else base.get(nm, 0.0) + val
        return aircraft.clip_controls(c)

    from .engine.pack import NotCompilable

    why_python = None
    if integrator != "rk4":
        why_python = "the adaptive integrator runs in Python"
    elif any(s.state_dependent for s in signals.values()):
        why_python = "an input given as a Python function of the state runs in Python"
    elif stop.events:
        why_python = "user stop events run in Python"
    packed = None
    if why_python is None:
        try:
            packed = pack_run(aircraft, env, n, dt, schedule, controllers, x0, base, inertia_rates)
        except NotCompilable as exc:
            why_python = str(exc)
    if packed is not None and controllers:
        check_closed_loop_step(packed, x0, base, dt, schedule)
    if packed is None and controllers:
        raise InputError(
            field="controllers",
            value=len(controllers),
            expected=f"an aircraft and run on the compiled engine (here: {why_python})",
        )
    if packed is None and n > 5000:
        warnings.warn(
            f"this run takes the slow Python path ({why_python}): a few thousand steps/s instead of "
            f"hundreds of thousands; {n} steps to go",
            UserWarning,
            stacklevel=2,
        )
    ctrl_states: dict = {}
    if packed is not None:
        from .engine.run import run_rk4

        nz_max = stop.nz_max if stop.nz_max is not None else aircraft.limits.nz_max
        nz_min = stop.nz_min if stop.nz_min is not None else aircraft.limits.nz_min
        limits = [stop.altitude_min, nz_min, nz_max, stop.speed_max, stop.rate_max, stop.altitude_max]
        xa0 = np.r_[x0, packed.x_c0]
        run = run_rk4(packed, xa0, base, signals, n, dt, limits, every=record_every, progress=progress)
        ts, xs, us = run.t, run.x, run.u
        reason, msg = "duration", f"reached the end of the run ({duration:g} s)"
        if run.code == 6:
            reason, msg = "non_finite", f"the state became non-finite at t = {run.t_last:.3f} s"
        elif run.code or ts[-1] < run.t_last - 1e-12:
            t1, x1 = run.t_last, run.x_last
            if run.code:
                from .engine.run import STOP_REASONS

                c1, cr1 = config_at(t1)
                ctrl = dict(zip(packed.control_names, run.u_last))
                chk = _check_stop(
                    t1, x1[:13], evaluate(t1, x1[:13], ctrl, aircraft, env, config=c1, config_rate=cr1), aircraft, stop
                ) or (STOP_REASONS[run.code], STOP_REASONS[run.code])
                t1, xl = _locate_ground(t1 - dt, run.x_prev[:13], t1, x1[:13], stop, chk)
                x1 = np.r_[xl, x1[13:]]
                reason, msg = chk[0], f"{chk[1]} at t = {t1:.3f} s"
            ts, xs, us = np.r_[ts, t1], np.vstack([xs, x1]), np.vstack([us, run.u_last])
        controls_hist = {nm: us[:, j] for j, nm in enumerate(packed.control_names)}
        ctrl_states = {nm: xs[:, 13 + k] for k, nm in enumerate(packed.controller_state_names)}
        xs = xs[:, :13]
    else:
        if integrator == "rk4":
            ts, xs, reason, msg = _rk4(aircraft, env, x0, control_values, duration, dt, stop, progress, config_at)
        else:
            ts, xs, reason, msg = _adaptive(
                aircraft, env, x0, control_values, duration, dt, stop, rtol, atol, config_at
            )
        if record_every > 1:
            keep = np.r_[np.arange(0, len(ts) - 1, record_every), len(ts) - 1]
            ts, xs = ts[keep], xs[keep]
        controls_hist = _control_history(aircraft, base, signals, ts, xs, control_values)
    hist = build_history(aircraft, env, ts, xs, controls_hist, schedule=schedule)
    from .aero.checks import large_alpha_warnings

    for text in large_alpha_warnings(aircraft, hist.t, hist["alpha"]):  # in flight: a warning, not a stop
        warnings.warn(text, UserWarning, stacklevel=2)
    res = SimulationResult(
        history=hist,
        stop_reason=reason,
        stop_time=float(ts[-1]),
        message=msg,
        aircraft=aircraft.name,
        initial_controls=dict(base),
        initial_controls_units={k: _control_unit(aircraft.controls.get(k), k) for k in base},
        controller_states=ctrl_states,
        compiled=packed is not None,
        python_path_reason=why_python,
        start=start,
    )
    res.turbulence = env.turbulence
    return res


def _rk4_amplification(z):
    """RK4's amplification factor R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 for the step z = dt lambda."""
    return 1.0 + z + z * z / 2.0 + z**3 / 6.0 + z**4 / 24.0


def rk4_step_limit(lam: complex) -> float:
    """The largest step for which RK4 keeps a mode from growing, |R(dt lam)| <= 1.

    Butcher, *Numerical Methods for Ordinary Differential Equations*, 2016, sec. 238: the
    stability region reaches -2.785 on the real axis, +/-2.83i on the imaginary.

    Parameters
    ----------
    lam : complex
        The eigenvalue [1/s].

    Returns
    -------
    float
        The step [s]; infinite for Re(lam) >= 0.

    Examples
    --------
    >>> from flightdyn.simulation import rk4_step_limit
    >>> round(rk4_step_limit(-100.0), 5)
    0.02785
    """
    lam = complex(lam)
    if lam.real >= 0:
        return float("inf")
    lo, hi = 0.0, 3.0 / abs(lam)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        z = mid * lam  # _rk4_amplification(z), written out: this loop runs for every mode of every run
        if abs(1.0 + z + z * z / 2.0 + z**3 / 6.0 + z**4 / 24.0) <= 1.0:
            lo = mid
        else:
            hi = mid
    return lo


def _eigenvalue_text(lam: complex) -> str:
    """'-12.3 1/s' or '-1.2+3.4j 1/s'."""
    return f"{lam.real:.3g}{lam.imag:+.3g}j 1/s" if abs(lam.imag) > 1e-9 else f"{lam.real:.3g} 1/s"


def _round_down(x: float, digits: int = 3) -> float:
    """``x`` > 0 rounded down to ``digits`` significant digits (a step that stays below a bound)."""
    q = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    return math.floor(x / q) * q


def _check_rk4_modes(lam, dt, refused, poorly_resolved) -> None:
    """RK4's step criteria on the eigenvalues ``lam`` of a linearisation at the start.

    The fastest decaying mode (the one with the smallest :func:`rk4_step_limit`) decides: a
    step beyond its limit is refused (an :class:`~flightdyn.errors.InputError` on ``dt``),
    one above half of it is warned about (the mode is poorly resolved).  ``refused(lim,
    desc)`` and ``poorly_resolved(lim, desc)`` word the error's expectation and the warning
    for the limit ``lim`` [s] and the eigenvalue ``desc``.
    """
    import warnings

    # a mode's conjugate has the same limit (|R(conj z)| = |R(z)|): one of each pair
    stable = [complex(v) for v in lam if np.isfinite(v) and v.real < -1e-9 and v.imag >= 0.0]
    if not stable:
        return
    lim, worst = min(((rk4_step_limit(v), v) for v in stable), key=lambda p: p[0])
    desc = _eigenvalue_text(worst)
    if dt > lim:
        raise InputError(field="dt", value=dt, expected=refused(lim, desc))
    if dt > 0.5 * lim:
        warnings.warn(poorly_resolved(lim, desc), UserWarning, stacklevel=4)


def _state_jacobian(aircraft, x0, controls, env, config=None) -> np.ndarray:
    """The Jacobian of the 13-state equations of motion at ``x0`` (central differences, one
    batched evaluation).  The attitude is the quaternion, so the Jacobian is as good at a
    vertical attitude as at any other (Euler angles are singular at +/-90 deg of pitch); its
    eigenvalues are those of the linearised airplane and, for the position and the
    quaternion's norm, zeros."""
    x0 = np.asarray(x0, dtype=float)
    n = x0.size
    h = 1e-6 * np.maximum(1.0, np.abs(x0))
    X = np.repeat(x0[None, :], 2 * n, axis=0)
    X[:n] += np.diag(h)
    X[n:] -= np.diag(h)
    xd = evaluate(0.0, X, dict(controls or {}), aircraft, env, config=config or None).xdot
    J = ((xd[:n] - xd[n:]) / (2.0 * h)[:, None]).T
    if not np.all(np.isfinite(J)):
        raise ValueError("a non-finite state derivative near the start")
    return J


def pack_run(aircraft, env, n: int, dt: float, schedule, controllers, x0, controls0, inertia_rates):
    """The packed model of a run of ``n`` RK4 steps of ``dt`` (:func:`flightdyn.engine.pack.pack_aircraft`
    with the run's stage times, t and t + dt/2, on which the schedules and gusts are sampled);
    what :func:`simulate` and every member of :func:`flightdyn.batch.simulate_batch` fly.
    Raises :class:`~flightdyn.engine.pack.NotCompilable` for a model the engine cannot run."""
    from .engine.pack import pack_aircraft

    return pack_aircraft(
        aircraft,
        env,
        times=np.arange(2 * n + 1) * (0.5 * dt),
        config_schedule=schedule,
        controllers=controllers,
        x0=x0,
        controls0=controls0,
        inertia_rates=inertia_rates,
    )


def check_step(aircraft, x0, controls, env, dt, config=None) -> None:
    """Check a fixed step against RK4's stability limit for the modes of the airplane at the start.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    x0 : array_like
        (13,) initial state (the equations of motion are linearised there, in the
        quaternion attitude of the state).
    controls : mapping
        The controls at the start.
    env : flightdyn.dynamics.Environment
    dt : float
        The step [s].
    config : mapping, optional
        The configuration at the start.

    Raises
    ------
    flightdyn.errors.InputError
        For a step beyond the limit of a mode (the run would diverge numerically, not
        physically); a warning when the step is more than half of it (the mode is then
        badly resolved).
    """
    try:
        lam = np.linalg.eigvals(_state_jacobian(aircraft, x0, controls, env, config))
    except (FlightdynError, ValueError, np.linalg.LinAlgError):  # no linear model here: nothing to check
        return
    _check_rk4_modes(
        lam,
        dt,
        lambda lim, desc: (
            f"a step inside RK4's stability limit, dt < {lim:.3g} s, for the fastest mode "
            f"of the airplane at the start (eigenvalue {desc}); with this step the "
            f"integration would diverge numerically"
        ),
        lambda lim, desc: (
            f"dt = {dt:g} s is more than half of RK4's stability limit ({lim:.3g} s) for the mode "
            f"{desc}: that mode is poorly resolved; a step below {0.1 * lim:.2g} s is accurate"
        ),
    )


def check_closed_loop_step(packed, x0, controls, dt, schedule=None) -> None:
    """The RK4 step check of :func:`check_step` on the closed loop.

    The eigenvalues of the Jacobian of the compiled right-hand side with the controllers in
    (aircraft and controller states together, central differences at the start), so that a
    high-gain loop stiffer than the airplane is refused before it diverges numerically, and
    a step more than half of the limit of its fastest pole is warned about (the pole is
    poorly resolved), with the same criteria as the open loop's.

    Parameters
    ----------
    packed : flightdyn.engine.pack.PackedAircraft
        The packed aircraft with its controllers.
    x0 : array_like
        (13,) initial state.
    controls : mapping
        The controls at the start.
    dt : float
        The step [s].
    schedule : flightdyn.configuration.ConfigSchedule, optional
        The configuration over time.

    Raises
    ------
    flightdyn.errors.InputError
        For a step beyond the closed loop's limit; a warning, naming the pole, the step and
        the largest step that resolves it, when the step is more than half of that limit.
    """
    from .engine import layout as L
    from .engine.core import evaluate_batch

    xa = np.r_[np.asarray(x0, float), packed.x_c0]
    n = xa.size
    h = 1e-6 * np.maximum(1.0, np.abs(xa))
    X = np.repeat(xa[None, :], 2 * n, axis=0)
    X[:n] += np.diag(h)
    X[n:] -= np.diag(h)
    U = np.repeat(np.array([[float(controls.get(c, 0.0)) for c in packed.control_names]]), 2 * n, axis=0)
    nc = len(packed.config_names)
    cfg = np.zeros((2 * n, nc))
    rate = np.zeros((2 * n, nc))
    if schedule is not None and nc:
        v, r = schedule.sample([0.0])
        for j, name in enumerate(packed.config_names):
            if name in schedule.names:
                k = schedule.names.index(name)
                cfg[:, j], rate[:, j] = v[0, k], r[0, k]
    XD = np.empty_like(X)
    evaluate_batch(
        np.zeros(2 * n),
        np.ascontiguousarray(X),
        np.ascontiguousarray(U),
        cfg,
        rate,
        packed.M,
        True,
        XD,
        np.empty((2 * n, L.NOUT)),
        np.empty_like(U),
    )
    J = ((XD[:n] - XD[n:]) / (2.0 * h)[:, None]).T
    if not np.all(np.isfinite(J)):
        return
    _check_rk4_modes(
        np.linalg.eigvals(J),
        dt,
        lambda lim, desc: (
            f"a step inside RK4's stability limit for the closed loop, dt < {lim:.3g} s "
            f"(its fastest mode with the controllers in has the eigenvalue {desc}); lower "
            f"the gains or the step"
        ),
        lambda lim, desc: (
            f"dt = {dt:g} s is more than half of RK4's stability limit ({lim:.3g} s) for the "
            f"closed-loop pole {desc} (the controllers in): that pole is poorly resolved; the largest "
            f"step that resolves it is {_round_down(0.5 * lim):.3g} s (a step below {0.1 * lim:.2g} s is "
            f"accurate), or lower the gains"
        ),
    )


def steps_for(duration: float, dt: float) -> tuple[int, float]:
    """The number of fixed steps and the step that ends exactly at ``duration``.

    Parameters
    ----------
    duration : float
        [s].
    dt : float
        The requested step [s].

    Returns
    -------
    n : int
        Number of steps.
    dt : float
        The step [s], shortened by less than one part in n when ``duration`` is not a
        multiple of it.

    Examples
    --------
    >>> from flightdyn.simulation import steps_for
    >>> steps_for(1.0, 0.3)
    (4, 0.25)
    """
    n = max(1, int(np.ceil(duration / dt - 1e-9)))
    return n, duration / n


def _control_history(ac, base, signals, ts, xs, control_values):
    """Control values along the trajectory (vectorised for open-loop signals)."""
    if any(s.state_dependent for s in signals.values()):
        rows = [control_values(float(t), x) for t, x in zip(ts, xs)]
        return {n: np.array([float(r[n]) for r in rows]) for n in ac.controls}
    out = {}
    for n, spec in ac.controls.items():
        v = np.full(len(ts), float(base.get(n, 0.0)))
        s = signals.get(n)
        if s is not None:
            sv = s.sample(ts)
            v = sv if s.absolute else v + sv
        out[n] = np.clip(v, spec.min, spec.max)
    return out


def _rk4(ac, env, x0, control_values, duration, dt, stop, progress, config_at=None):
    config_at = config_at or (lambda t: (None, None))
    n, dt = steps_for(duration, dt)
    ts = [0.0]
    xs = [x0]
    x, t = x0, 0.0
    reason, msg = "duration", f"reached the end of the run ({duration:g} s)"

    def f(t, x):
        c, cr = config_at(t)
        return evaluate(t, x, control_values(t, x), ac, env, config=c, config_rate=cr)

    ev = f(t, x)
    chk = _check_stop(t, x, ev, ac, stop)
    if chk:
        return np.array(ts), np.array(xs), chk[0], chk[1]
    for i in range(n):
        k1 = ev.xdot
        k2 = f(t + dt / 2, x + dt / 2 * k1).xdot
        k3 = f(t + dt / 2, x + dt / 2 * k2).xdot
        k4 = f(t + dt, x + dt * k3).xdot
        x_new = normalize_state(x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4))
        t_new = (i + 1) * dt
        ev = f(t_new, x_new) if np.all(np.isfinite(x_new)) else ev
        chk = _check_stop(t_new, x_new, ev, ac, stop)
        if chk:
            t_new, x_new = _locate_ground(t, x, t_new, x_new, stop, chk)
            ts.append(t_new)
            xs.append(x_new if np.all(np.isfinite(x_new)) else x)
            reason, msg = chk
            msg = f"{msg} at t = {t_new:.3f} s"
            break
        t, x = t_new, x_new
        ts.append(t)
        xs.append(x)
        if progress and i % 500 == 0:
            progress(t / duration)
    return np.array(ts), np.array(xs), reason, msg


def _locate_ground(t0, x0, t1, x1, stop, chk):
    """Interpolate the step to the instant of ground contact (linear in altitude)."""
    if chk[0] != "ground_impact" or not np.all(np.isfinite(x1)):
        return t1, x1
    h0, h1 = -x0[2] - stop.altitude_min, -x1[2] - stop.altitude_min
    if h0 <= 0 or h1 >= h0:
        return t1, x1
    s = h0 / (h0 - h1)
    return t0 + s * (t1 - t0), normalize_state(x0 + s * (x1 - x0))


def _adaptive(ac, env, x0, control_values, duration, dt, stop, rtol, atol, config_at):
    from scipy.integrate import solve_ivp

    with np.errstate(invalid="ignore", over="ignore"):  # trial steps the solver rejects
        return _adaptive_run(solve_ivp, ac, env, x0, control_values, duration, dt, stop, rtol, atol, config_at)


def _adaptive_run(solve_ivp, ac, env, x0, control_values, duration, dt, stop, rtol, atol, config_at):

    def ev_at(t, x):
        c, cr = config_at(t)
        return evaluate(t, x, control_values(t, x), ac, env, config=c, config_rate=cr)

    def rhs(t, x):
        return ev_at(t, x).xdot

    def ground(t, x):
        return -x[2] - stop.altitude_min

    ground.terminal, ground.direction = True, -1

    def load(t, x):
        ev = ev_at(t, x)
        nz_max = stop.nz_max if stop.nz_max is not None else ac.limits.nz_max
        nz_min = stop.nz_min if stop.nz_min is not None else ac.limits.nz_min
        margins = [m for m in (nz_max - float(ev.nz), float(ev.nz) - nz_min) if np.isfinite(m)]
        return min(margins) if margins else 1.0

    load.terminal = True

    t_eval = np.arange(0.0, duration + 0.5 * dt, dt)
    t_eval = t_eval[t_eval <= duration]
    sol = solve_ivp(
        rhs, (0.0, duration), x0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol, events=[ground, load]
    )
    ts, xs = sol.t, sol.y.T
    reason, msg = "duration", f"reached the end of the run ({duration:g} s)"
    if sol.status == 1:
        if len(sol.t_events[0]):
            te, xe = sol.t_events[0][0], sol.y_events[0][0]
            reason, msg = "ground_impact", f"reached the ground (altitude {stop.altitude_min:g} m) at t = {te:.3f} s"
        else:
            te, xe = sol.t_events[1][0], sol.y_events[1][0]
            reason, msg = "load_factor", f"load factor reached its limit at t = {te:.3f} s"
        keep = ts < te
        ts, xs = np.r_[ts[keep], te], np.vstack([xs[keep], xe])
    elif sol.status < 0:
        raise FlightdynError(f"the adaptive integrator failed: {sol.message}")
    xs = normalize_state(xs)
    for i, (t, x) in enumerate(zip(ts, xs)):
        chk = _check_stop(
            t,
            x,
            ev_at(t, x),
            ac,
            StopCriteria(
                altitude_min=-np.inf,
                altitude_max=stop.altitude_max,
                nz_min=-np.inf,
                nz_max=np.inf,
                speed_max=stop.speed_max,
                rate_max=stop.rate_max,
            ),
        )
        if chk:
            return ts[: i + 1], xs[: i + 1], chk[0], f"{chk[1]} at t = {t:.3f} s"
    return ts, xs, reason, msg


__all__ = ["simulate", "SimulationResult", "StopCriteria", "Signal", "initial_state"]
