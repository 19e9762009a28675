"""Running a scenario file: its sections turned into the arguments of :func:`~flightdyn.simulate`.

A scenario file (docs/aircraft-files.md, "Scenario files") names an ``aircraft:``, a start
(``initial: {trim: ...}`` or ``initial: {state: ...}``), ``inputs``, ``wind``, ``stop``
criteria, ``controllers`` and a ``config`` schedule.  :func:`run_scenario` flies it, with
any keyword of :func:`~flightdyn.simulate` replacing what the file says.
:func:`flight_setup` is what ``flightdyn simulate`` flies: a scenario, or an aircraft's
default flight (:func:`default_flight`), with the warnings of loading it.
"""

from __future__ import annotations

import inspect
from pathlib import Path
from typing import Any

from .errors import InputError


def scenario_environment(sc, file: str | None = None):
    """The environment of a scenario's ``wind`` section.

    Parameters
    ----------
    sc : flightdyn.io.files.ScenarioSpec
        The scenario, as :func:`flightdyn.io.files.load_scenario` reads it.
    file : str, optional
        Its file, for the error message.

    Returns
    -------
    flightdyn.dynamics.Environment
        The steady wind, its 1-cosine gust and, where given, continuous turbulence.

    Examples
    --------
    >>> from flightdyn.io.files import load_scenario
    >>> from flightdyn.scenario import scenario_environment
    >>> sc, file = load_scenario("navion-altitude-hold")
    >>> scenario_environment(sc, file).gust is not None
    True
    """
    from .dynamics import Environment, OneMinusCosineGust

    g = sc.wind.gust
    extra = {}
    turbulence = getattr(sc.wind, "turbulence", None)
    if turbulence is not None:
        extra["turbulence"] = turbulence.build(file)
    return Environment(
        wind_ned=(sc.wind.north, sc.wind.east, sc.wind.down),
        gust=OneMinusCosineGust(g.amplitude, g.start, g.duration, g.direction) if g else None,
        **extra,
    )


def _check_control(ac, name: str, field: str, file: str) -> None:
    if name not in ac.controls:
        from .io.files import _suggest

        raise InputError(
            f"{file}: field '{field}' names no control of {ac.name}"
            f"{_suggest(name, list(ac.controls))} (its controls: {', '.join(ac.controls)})",
            file=file,
            field=field,
        )


def prepare_scenario(scenario: str | Path | tuple, aircraft: Any = None) -> tuple[Any, dict, str]:
    """The aircraft and the arguments of :func:`flightdyn.simulation.simulate` of a scenario.

    Values are SI; a trim start holds only the keys the file gives (speed and altitude
    default to the aircraft's start, :func:`flightdyn.simulation.default_start`).

    Parameters
    ----------
    scenario : str, pathlib.Path or tuple
        A scenario file, a bundled scenario's name, or the ``(spec, file)`` pair of
        :func:`flightdyn.io.files.load_scenario` (a scenario changed in Python).
    aircraft : Aircraft, str or pathlib.Path, optional
        Flies the scenario instead of the one its ``aircraft:`` key names (an aircraft, a
        file or a bundled name).

    Returns
    -------
    aircraft : flightdyn.aircraft.Aircraft
        The aircraft.
    kwargs : dict
        Keyword arguments of :func:`flightdyn.simulation.simulate`.
    file : str
        The scenario's file.

    Raises
    ------
    flightdyn.errors.InputError
        A malformed scenario, no aircraft, a control the aircraft does not have.

    Examples
    --------
    >>> from flightdyn.scenario import prepare_scenario
    >>> ac, kw, file = prepare_scenario("navion-hold")
    >>> ac.name, sorted(kw["trim"]), len(kw["controllers"])
    ('Ryan Navion', ['altitude', 'heading', 'speed'], 2)
    """
    from .io.files import load_aircraft, load_scenario
    from .simulation import DEFAULT_DURATION, StopCriteria

    sc, file = scenario if isinstance(scenario, tuple) else load_scenario(scenario)
    if aircraft is None or (isinstance(aircraft, str) and aircraft == "-"):
        if not sc.aircraft:
            raise InputError(
                f"{file}: the scenario names no aircraft (an 'aircraft:' key such as 'aircraft: navion'); give one",
                file=file,
                field="aircraft",
            )
        aircraft = sc.aircraft
    ac = aircraft if hasattr(aircraft, "controls") else load_aircraft(aircraft)
    stop = StopCriteria(
        altitude_min=sc.stop.altitude_min,
        altitude_max=sc.stop.altitude_max,
        nz_min=sc.stop.nz_min,
        nz_max=sc.stop.nz_max,
        speed_max=sc.stop.speed_max,
        rate_max=sc.stop.rate_max,
    )
    from .inputs import signal_from_spec

    inputs = {}
    for name, spec in sc.inputs.items():
        _check_control(ac, name, f"inputs.{name}", file)
        inputs[name] = signal_from_spec(spec, control=name, file=file, throttle=ac.controls[name].unit == "1")
    kw: dict = {
        "duration": DEFAULT_DURATION if sc.duration is None else sc.duration,
        "dt": sc.dt,
        "integrator": sc.integrator,
        "env": scenario_environment(sc, file),
        "stop": stop,
        "inputs": inputs,
        "rtol": sc.rtol,
        "atol": sc.atol,
    }
    if sc.initial.state is not None:
        from .dynamics import initial_state
        from .units import to_si

        s = sc.initial.state
        kw["x0"] = initial_state(
            north=s.north,
            east=s.east,
            altitude=s.altitude,
            u=s.u,
            v=s.v,
            w=s.w,
            p=s.p,
            q=s.q,
            r=s.r,
            phi=s.phi,
            theta=s.theta,
            psi=s.psi,
        )
        ctrl = {}
        for k, v in s.controls.items():
            _check_control(ac, k, f"initial.state.controls.{k}", file)
            ctrl[k] = to_si(
                v,
                "dimensionless" if ac.controls[k].unit == "1" else "angle",
                field=f"initial.state.controls.{k}",
                file=file,
            )
        kw["controls"] = ctrl
    else:
        tr = sc.initial.trim
        kw["trim"] = (
            {k: v for k, v in tr.model_dump().items() if v is not None and k != "controls"} if tr is not None else {}
        )
        if tr is not None and tr.controls:  # held in the trim: a flap, an engine out (throttle_2: 0)
            from .units import to_si

            held = {}
            for k, v in tr.controls.items():
                _check_control(ac, k, f"initial.trim.controls.{k}", file)
                held[k] = to_si(
                    v,
                    "dimensionless" if ac.controls[k].unit == "1" else "angle",
                    field=f"initial.trim.controls.{k}",
                    file=file,
                )
            kw["controls"] = held
    if sc.controllers:
        from .controllers import from_spec

        kw["controllers"] = from_spec(sc.controllers, ac, file=file)
    if sc.config is not None:
        from .configuration import schedule_from_spec

        kw["config"] = schedule_from_spec(sc.config, ac.configuration, file=file)
    if sc.output_rate is not None:
        kw["output_rate"] = sc.output_rate
    return ac, kw, file


def apply_overrides(kw: dict, overrides: dict, file: str | None = None) -> dict:
    """A scenario's arguments with keywords of simulate in their place.

    A ``trim`` override keeps the scenario's trim keys it does not name and replaces a start
    from a state; an ``x0`` override replaces a trim start.

    Parameters
    ----------
    kw : dict
        The scenario's arguments (:func:`prepare_scenario`).
    overrides : dict
        Keywords of :func:`flightdyn.simulation.simulate`.
    file : str, optional
        The scenario's file.

    Returns
    -------
    dict
        The arguments to fly.

    Raises
    ------
    flightdyn.errors.InputError
        For a keyword that is not an argument of simulate, naming the nearest one.

    Examples
    --------
    >>> from flightdyn.scenario import apply_overrides
    >>> apply_overrides({"trim": {"speed": 50.0, "altitude": 300.0}, "duration": 60.0},
    ...                 {"trim": {"speed": "60 m/s"}, "duration": 10.0})
    {'duration': 10.0, 'trim': {'speed': '60 m/s', 'altitude': 300.0}}
    """
    from .simulation import simulate

    known = [p for p in inspect.signature(simulate).parameters if p != "aircraft"]
    out = dict(kw)
    for key, value in overrides.items():
        if key not in known:
            from .io.files import _suggest

            raise InputError(f"run_scenario: '{key}' is not an argument of simulate{_suggest(key, known)}", field=key)
        if key == "trim" and value is not None:
            base = out.pop("trim", None) or {}
            if "x0" in out:
                out.pop("x0")
                out.pop("controls", None)
                base = {}
            out["trim"] = {**base, **dict(value)}
        elif key == "x0" and value is not None:
            out.pop("trim", None)
            out["x0"] = value
        else:
            out[key] = value
    return out


def run_scenario(scenario: str | Path, aircraft: Any = None, **overrides):
    """Fly a scenario file, or a bundled scenario by name (``'navion-hold'``).

    Parameters
    ----------
    scenario : str or pathlib.Path
        Path of a scenario YAML file, or the name of a bundled one (``flightdyn examples``).
    aircraft : Aircraft, str or pathlib.Path, optional
        Fly this aircraft (an :class:`~flightdyn.aircraft.Aircraft`, a file or a bundled
        name) instead of the one the scenario's ``aircraft:`` key names.
    **overrides
        Keywords of :func:`~flightdyn.simulate` that replace what the file says, e.g.
        ``duration=10.0``, ``dt=0.005``, ``output_rate=50.0``, ``trim={'speed': '60 m/s'}``
        (merged with the file's trim), ``stop=StopCriteria(...)``.

    Returns
    -------
    SimulationResult
        As :func:`~flightdyn.simulate` returns it (``result.history``, ``result.summary()``).

    Raises
    ------
    flightdyn.errors.InputError
        A malformed scenario (naming the file, field and value), an aircraft it cannot fly
        (a control it does not have), or an unknown override.

    Examples
    --------
    >>> import flightdyn as fd
    >>> res = fd.run_scenario("navion-hold", duration=2.0)
    >>> res.stop_reason, float(res.history.t[-1])
    ('duration', 2.0)
    """
    from .simulation import simulate

    ac, kw, file = prepare_scenario(scenario, aircraft)
    return simulate(ac, **apply_overrides(kw, overrides, file))


def is_scenario(name: str) -> bool:
    """Whether ``name`` is a scenario file or a bundled scenario (rather than an aircraft).

    Parameters
    ----------
    name
        A file path or a bundled example name.

    Returns
    -------
    bool
        True for a readable YAML file that holds a scenario's sections; False otherwise
        (an aircraft file, a file that cannot be read: loading it as an aircraft says what
        is wrong).

    Examples
    --------
    >>> is_scenario("navion-hold"), is_scenario("navion")
    (True, False)
    """
    from .examples import resolve
    from .io.files import looks_like_scenario
    from .io.strict_yaml import load_yaml

    try:
        p = resolve(name, kind="file")
        if p.suffix not in (".yaml", ".yml"):
            return False
        return looks_like_scenario(load_yaml(p.read_text(encoding="utf-8"), str(p)))
    except Exception:  # not a readable YAML file: load_aircraft says what is wrong
        return False


def default_flight(aircraft) -> dict:
    """The keyword arguments of :func:`~flightdyn.simulate` for a flight without a scenario.

    A trim start at the aircraft's default speed and altitude
    (:func:`flightdyn.simulation.default_start`), the default duration (60 s) at 0.01 s
    steps of RK4 and, when the aircraft has an elevator, a 2 deg, 1 s elevator doublet at
    5 s, so that there is something to see.

    Parameters
    ----------
    aircraft
        An :class:`~flightdyn.aircraft.Aircraft`.

    Returns
    -------
    dict
        ``trim`` (empty: the default start), ``duration``, ``dt``, ``integrator`` and, with
        an elevator, ``inputs``.

    Examples
    --------
    >>> import flightdyn as fd
    >>> sorted(default_flight(fd.load_aircraft("navion")))
    ['dt', 'duration', 'inputs', 'integrator', 'trim']
    """
    from .simulation import DEFAULT_DURATION

    kw: dict = {"trim": {}, "duration": DEFAULT_DURATION, "dt": 0.01, "integrator": "rk4"}
    if "elevator" in aircraft.controls:
        import numpy as np

        from .inputs import Doublet

        kw["inputs"] = {"elevator": Doublet(start=5.0, duration=1.0, amplitude=float(np.radians(2.0)))}
    return kw


def _recording_warnings(fn, *args, **kwargs) -> tuple[Any, list[str]]:
    """``fn(*args, **kwargs)`` and the texts of the UserWarnings it raised, each once, in order."""
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        value = fn(*args, **kwargs)
    return value, list(dict.fromkeys(str(w.message) for w in caught if issubclass(w.category, UserWarning)))


def flight_setup(aircraft: Any = None, scenario: str | Path | None = None) -> tuple[Any, dict, str | None, list[str]]:
    """The flight of ``flightdyn simulate``: a scenario, or an aircraft's default flight.

    Parameters
    ----------
    aircraft
        An aircraft file or bundled name (or an :class:`~flightdyn.aircraft.Aircraft`). With
        ``scenario``, it flies the scenario instead of the one its ``aircraft:`` key names
        (None or ``'-'``: that one); without, a scenario file or bundled scenario given here
        is flown as the scenario.
    scenario
        A scenario file or bundled scenario name.

    Returns
    -------
    aircraft : Aircraft
        The aircraft to fly.
    arguments : dict
        The keyword arguments of :func:`~flightdyn.simulate`: the scenario's
        (:func:`prepare_scenario`) or :func:`default_flight`; change them with
        :func:`apply_overrides`.
    file : str or None
        The scenario file, None for a default flight.
    warnings : list of str
        The warnings of loading the aircraft and the scenario (implausible derivatives...).

    Raises
    ------
    InputError
        No aircraft and no scenario, or a malformed file.

    Examples
    --------
    >>> ac, kw, file, said = flight_setup("navion-hold")
    >>> ac.name, kw["trim"]["altitude"], said
    ('Ryan Navion', 1000.0, [])
    """
    from .io.files import load_aircraft

    if scenario is None and isinstance(aircraft, str) and aircraft != "-" and is_scenario(aircraft):
        scenario, aircraft = aircraft, None  # flightdyn simulate navion-hold
    if scenario is not None:
        (ac, kw, file), said = _recording_warnings(prepare_scenario, scenario, aircraft)
        return ac, kw, file, said
    if aircraft is None or (isinstance(aircraft, str) and aircraft == "-"):
        raise InputError("give an aircraft (a file or a bundled name such as navion), or a scenario", field="aircraft")
    if hasattr(aircraft, "controls"):
        ac, said = aircraft, []
    else:
        ac, said = _recording_warnings(load_aircraft, aircraft)
    return ac, default_flight(ac), None, said


def simulate_with_warnings(aircraft, arguments: dict, progress=None) -> tuple[Any, list[str]]:
    """Simulate, recording the warnings of the flight.

    Parameters
    ----------
    aircraft
        The :class:`~flightdyn.aircraft.Aircraft`.
    arguments
        Keyword arguments of :func:`~flightdyn.simulate` (:func:`flight_setup`).
    progress
        Called with the fraction done, as :func:`~flightdyn.simulate` calls it.

    Returns
    -------
    result : SimulationResult
        The flight.
    warnings : list of str
        The texts of the UserWarnings the flight raised (clipped inputs, a start at the
        ground level...), each once, in order.
    """
    from .simulation import simulate

    return _recording_warnings(simulate, aircraft, progress=progress, **arguments)


__all__ = [
    "run_scenario",
    "prepare_scenario",
    "apply_overrides",
    "scenario_environment",
    "is_scenario",
    "default_flight",
    "flight_setup",
    "simulate_with_warnings",
]
