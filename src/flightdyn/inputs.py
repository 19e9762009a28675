"""Control inputs: functions of time (and state) added to the initial (trim) control value.

Each signal is a callable ``signal(t, state) -> value`` [SI: rad for surfaces, fraction for
throttle].  Signals add: ``Step(1.0, 0.02) + Doublet(5.0, 2.0, 0.03)``.  The simulator clips
the sum of trim value and signal at the control's limits.

File form (scenario ``inputs:``), one spec or a list of specs (summed) per control:

    elevator: {type: doublet, start: 1 s, duration: 1 s, amplitude: 2 deg}
    aileron:  [{type: pulse, start: 2 s, duration: 0.5 s, amplitude: 5 deg},
               {type: ramp, start: 10 s, duration: 2 s, amplitude: -3 deg}]
    throttle: {type: table, time: [0 s, 10 s, 20 s], value: [0, 0.2, 0.2], absolute: true}

``absolute: true`` makes the signal the control value itself rather than an increment.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np

from .errors import InputError
from .units import describe, to_si


class Signal:
    """A control input: ``signal(t, state) -> value`` [rad for surfaces, a fraction for a throttle].

    Signals add (``a + b`` is a :class:`Sum`).  ``absolute``: the signal is the control
    value itself rather than an increment on the initial (trim) value.

    Examples
    --------
    >>> from flightdyn.inputs import Doublet, Step
    >>> u = Step(1.0, 0.02) + Doublet(5.0, 2.0, 0.03)
    >>> [round(u(t), 3) for t in (0.0, 2.0, 5.5, 6.5, 8.0)]
    [0.0, 0.02, 0.05, -0.01, 0.02]
    """

    absolute: bool = False

    def __call__(self, t: float, state=None) -> float:  # pragma: no cover - interface
        raise NotImplementedError

    def __add__(self, other: "Signal") -> "Signal":
        return Sum((self, other))

    def sample(self, t: np.ndarray) -> np.ndarray:
        """The values on a time grid (open-loop signals only; what the compiled integrator flies).

        Parameters
        ----------
        t : array_like
            Times [s], any shape.

        Returns
        -------
        ndarray
            The values, of the shape of ``t``.
        """
        t = np.asarray(t, dtype=float)
        vec = getattr(self, "_vector", None)
        if vec is not None:
            return np.broadcast_to(vec(t), t.shape).astype(float)
        return np.array([self(float(ti)) for ti in t.ravel()]).reshape(t.shape)

    @property
    def state_dependent(self) -> bool:
        """Whether the value depends on the state (a Python function); such a signal is not sampled."""
        return False


@dataclass(frozen=True)
class Constant(Signal):
    """A constant value.

    Parameters
    ----------
    value : float
        [rad] or a fraction.
    absolute : bool, optional
        Whether it is the control value itself rather than an increment.
    """

    value: float
    absolute: bool = False

    def __call__(self, t, state=None):
        return self.value

    def _vector(self, t):
        return np.full_like(t, self.value)


@dataclass(frozen=True)
class Step(Signal):
    """``amplitude`` from ``start`` on.

    Parameters
    ----------
    start : float
        When it steps [s].
    amplitude : float
        [rad] or a fraction.
    absolute : bool, optional
        Whether it is the control value itself rather than an increment.

    Examples
    --------
    >>> from flightdyn.inputs import Step
    >>> Step(1.0, 0.02).sample([0.5, 1.0]).tolist()
    [0.0, 0.02]
    """

    start: float
    amplitude: float
    absolute: bool = False

    def __call__(self, t, state=None):
        return self.amplitude if t >= self.start else 0.0

    def _vector(self, t):
        return np.where(t >= self.start, self.amplitude, 0.0)


@dataclass(frozen=True)
class _Shaped(Signal):
    """``amplitude * shape(tau)`` with tau = (t - start) / duration; zero before ``start``."""

    start: float
    duration: float
    amplitude: float
    absolute: bool = False

    def shape(self, tau: np.ndarray) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError

    def _vector(self, t):
        return self.amplitude * self.shape((np.asarray(t, dtype=float) - self.start) / self.duration)

    def __call__(self, t, state=None):
        return float(self._vector(t))


class Pulse(_Shaped):
    """+amplitude from ``start`` for ``duration``.

    Parameters
    ----------
    start : float
        When it begins [s].
    duration : float
        Its length [s].
    amplitude : float
        [rad] for a surface, a fraction for a throttle.
    absolute : bool, optional
        Whether it is the control value itself rather than an increment on the initial value.

    Examples
    --------
    >>> from flightdyn.inputs import Pulse
    >>> Pulse(start=2.0, duration=0.5, amplitude=0.1).sample([1.9, 2.0, 2.4, 2.5]).tolist()
    [0.0, 0.1, 0.1, 0.0]
    """

    def shape(self, tau):
        """The unit pulse of tau = (t - start) / duration: 1 on [0, 1), 0 elsewhere."""
        return np.where((tau >= 0) & (tau < 1), 1.0, 0.0)


class Doublet(_Shaped):
    """+amplitude for duration/2, then -amplitude for duration/2.

    Parameters
    ----------
    start : float
        When it begins [s].
    duration : float
        Its length [s].
    amplitude : float
        [rad] for a surface, a fraction for a throttle.
    absolute : bool, optional
        Whether it is the control value itself rather than an increment on the initial value.

    Examples
    --------
    >>> from flightdyn.inputs import Doublet
    >>> Doublet(start=1.0, duration=1.0, amplitude=0.035).sample([1.2, 1.7, 2.1]).tolist()
    [0.035, -0.035, 0.0]
    """

    def shape(self, tau):
        """The unit doublet of tau = (t - start) / duration: 1 on [0, 0.5), -1 on [0.5, 1)."""
        return np.select([(tau >= 0) & (tau < 0.5), (tau >= 0.5) & (tau < 1)], [1.0, -1.0], 0.0)


class Multistep3211(_Shaped):
    """The 3-2-1-1 input: +A for 3 units, -A for 2, +A for 1, -A for 1; ``duration`` = 7 units.

    Parameters
    ----------
    start : float
        When it begins [s].
    duration : float
        Its length [s].
    amplitude : float
        [rad] for a surface, a fraction for a throttle.
    absolute : bool, optional
        Whether it is the control value itself rather than an increment on the initial value.

    Examples
    --------
    >>> from flightdyn.inputs import Multistep3211
    >>> Multistep3211(start=0.0, duration=7.0, amplitude=1.0).sample([0.5, 3.5, 5.5, 6.5, 7.5]).tolist()
    [1.0, -1.0, 1.0, -1.0, 0.0]
    """

    def shape(self, tau):
        """The unit 3-2-1-1 of tau = (t - start) / duration."""
        k = 7.0 * tau
        return np.select(
            [(k >= 0) & (k < 3), (k >= 3) & (k < 5), (k >= 5) & (k < 6), (k >= 6) & (k < 7)],
            [1.0, -1.0, 1.0, -1.0],
            0.0,
        )


class Ramp(_Shaped):
    """Linear from 0 at ``start`` to ``amplitude`` at ``start + duration``, then held.

    Parameters
    ----------
    start : float
        When it begins [s].
    duration : float
        Its length [s].
    amplitude : float
        [rad] for a surface, a fraction for a throttle.
    absolute : bool, optional
        Whether it is the control value itself rather than an increment on the initial value.

    Examples
    --------
    >>> from flightdyn.inputs import Ramp
    >>> Ramp(start=10.0, duration=2.0, amplitude=0.05).sample([9.0, 11.0, 20.0]).tolist()
    [0.0, 0.025, 0.05]
    """

    def shape(self, tau):
        """The unit ramp of tau = (t - start) / duration: tau clipped into [0, 1]."""
        return np.clip(tau, 0.0, 1.0)


@dataclass(frozen=True)
class Table(Signal):
    """Piecewise-linear through (time, value) points, held constant outside them.

    Parameters
    ----------
    time : tuple of float
        Increasing times [s].
    value : tuple of float
        The values there [rad or a fraction].
    absolute : bool, optional
        Whether it is the control value itself rather than an increment.

    Examples
    --------
    >>> from flightdyn.inputs import Table
    >>> throttle = Table(time=(0.0, 10.0, 20.0), value=(0.0, 0.2, 0.2), absolute=True)
    >>> throttle(5.0), throttle(30.0)
    (0.1, 0.2)
    """

    time: tuple[float, ...]
    value: tuple[float, ...]
    absolute: bool = False

    def __call__(self, t, state=None):
        return float(np.interp(t, self.time, self.value))

    def _vector(self, t):
        return np.interp(t, self.time, self.value)


@dataclass(frozen=True)
class Sum(Signal):
    """The sum of signals (what ``a + b`` makes); absolute if one of them is.

    Parameters
    ----------
    parts : tuple of Signal
    """

    parts: tuple[Signal, ...]

    @property
    def absolute(self):  # type: ignore[override]
        """Whether one of the parts is absolute."""
        return any(p.absolute for p in self.parts)

    def __call__(self, t, state=None):
        return sum(p(t, state) for p in self.parts)

    def sample(self, t):
        """The sum of the parts' samples at the times ``t`` [s]."""
        return sum(p.sample(t) for p in self.parts)

    @property
    def state_dependent(self):
        """Whether one of the parts depends on the state."""
        return any(p.state_dependent for p in self.parts)


@dataclass(frozen=True)
class Callback(Signal):
    """Any Python callable ``fn(t, state) -> value`` (closed loops, joysticks).

    A run with one is integrated in Python (the compiled engine samples open-loop signals
    only).

    Parameters
    ----------
    fn : callable
        ``fn(t, state) -> value``; ``state`` is the (13,) state vector.
    absolute : bool, optional
        Whether it is the control value itself rather than an increment.
    """

    fn: Callable[[float, Any], float]
    absolute: bool = False

    def __call__(self, t, state=None):
        return float(self.fn(t, state))

    @property
    def state_dependent(self):
        """True: a Python function of the state."""
        return True


def as_signal(obj) -> Signal:
    """A signal of a number, a callable or a signal.

    Parameters
    ----------
    obj : Signal, callable or float

    Returns
    -------
    Signal
        A :class:`Constant` of a number, a :class:`Callback` of a callable, a signal as it is.

    Examples
    --------
    >>> from flightdyn.inputs import as_signal
    >>> as_signal(0.1)
    Constant(value=0.1, absolute=False)
    """
    if isinstance(obj, Signal):
        return obj
    if callable(obj):
        return Callback(obj)
    return Constant(float(obj))


_TYPES = {
    "constant": Constant,
    "step": Step,
    "pulse": Pulse,
    "doublet": Doublet,
    "3211": Multistep3211,
    "3-2-1-1": Multistep3211,
    "ramp": Ramp,
    "table": Table,
}
_FIELDS = {
    Constant: ("value",),
    Step: ("start", "amplitude"),
    Pulse: ("start", "duration", "amplitude"),
    Doublet: ("start", "duration", "amplitude"),
    Multistep3211: ("start", "duration", "amplitude"),
    Ramp: ("start", "duration", "amplitude"),
    Table: ("time", "value"),
}


def signal_from_spec(spec: Any, *, control: str, file: str, throttle: bool = False) -> Signal:
    """A signal from its file form (the module docstring): one spec or a list (summed).

    Parameters
    ----------
    spec : dict or list of dict
        ``{type: doublet, start: 1 s, duration: 1 s, amplitude: 2 deg}``; times and angles
        with their units.
    control : str
        The control's name, for the error message.
    file : str
        The file, for the error message.
    throttle : bool, optional
        Whether the control is a throttle (values are fractions, not angles).

    Returns
    -------
    Signal

    Raises
    ------
    flightdyn.errors.InputError
        Naming the file and the field: an unknown type or key, a missing field, a bare
        number for a time or an angle, a non-positive duration, a table of unequal lengths.

    Examples
    --------
    >>> from flightdyn.inputs import signal_from_spec
    >>> sig = signal_from_spec({"type": "doublet", "start": "1 s", "duration": "1 s", "amplitude": "2 deg"},
    ...                        control="elevator", file="scenario.yaml")
    >>> type(sig).__name__, round(sig.amplitude, 6)
    ('Doublet', 0.034907)
    """
    field = f"inputs.{control}"
    if isinstance(spec, list):
        if not spec:
            raise InputError(file=file, field=field, value=spec, expected="a non-empty list of input specs")
        parts = tuple(
            signal_from_spec(s, control=f"{control}[{i}]", file=file, throttle=throttle) for i, s in enumerate(spec)
        )
        return parts[0] if len(parts) == 1 else Sum(parts)
    if not isinstance(spec, dict) or "type" not in spec:
        raise InputError(
            file=file, field=field, value=spec, expected=f"a mapping with 'type' (one of {', '.join(_TYPES)})"
        )
    kind = str(spec["type"])
    cls = _TYPES.get(kind)
    if cls is None:
        raise InputError(file=file, field=f"{field}.type", value=kind, expected=f"one of {', '.join(_TYPES)}")
    allowed = set(_FIELDS[cls]) | {"type", "absolute"}
    for key in spec:
        if key not in allowed:
            raise InputError(
                file=file,
                field=f"{field}.{key}",
                value=spec[key],
                expected=f"a key of a '{kind}' input: {', '.join(sorted(allowed))}",
            )
    vdim = "dimensionless" if throttle else "angle"

    def value_of(v, dim, where):
        # a bare non-zero number for a time or an angle is ambiguous (seconds? degrees?)
        if dim != "dimensionless" and isinstance(v, (int, float)) and not isinstance(v, bool) and v != 0:
            raise InputError(
                file=file, field=where, value=v, expected=f"{describe(dim)}, with its unit (a bare number is ambiguous)"
            )
        return to_si(v, dim, field=where, file=file)

    kwargs: dict[str, Any] = {"absolute": bool(spec.get("absolute", False))}
    for key in _FIELDS[cls]:
        if key not in spec:
            raise InputError(
                f"{file}: field '{field}.{key}' is missing; a '{kind}' input needs {', '.join(_FIELDS[cls])}"
            )
        val = spec[key]
        dim = "time" if key in ("start", "duration", "time") else vdim
        if key in ("time", "value"):
            if not isinstance(val, Sequence) or isinstance(val, str) or len(val) < 1:
                raise InputError(file=file, field=f"{field}.{key}", value=val, expected="a list of values")
            kwargs[key] = tuple(value_of(v, dim, f"{field}.{key}[{i}]") for i, v in enumerate(val))
        else:
            kwargs[key] = value_of(val, dim, f"{field}.{key}")
    if cls is Table:
        if len(kwargs["time"]) != len(kwargs["value"]) or np.any(np.diff(kwargs["time"]) <= 0):
            raise InputError(
                file=file, field=field, value=spec, expected="'time' and 'value' of equal length with increasing times"
            )
    if "duration" in kwargs and kwargs["duration"] <= 0:
        raise InputError(file=file, field=f"{field}.duration", value=spec["duration"], expected="a positive duration")
    return cls(**kwargs)


# --------------------------------------------------------------------------- checks before a run


def _parts(sig: Signal):
    if isinstance(sig, Sum):
        for p in sig.parts:
            yield from _parts(p)
    else:
        yield sig


def _breakpoints(sig: Signal) -> list[float]:
    """Instants where an open-loop signal changes shape (its value may jump there)."""
    out: list[float] = []
    for p in _parts(sig):
        if isinstance(p, Step):
            out.append(p.start)
        elif isinstance(p, Multistep3211):
            out += [p.start + k * p.duration / 7.0 for k in (0, 3, 5, 6, 7)]
        elif isinstance(p, Doublet):
            out += [p.start, p.start + 0.5 * p.duration, p.start + p.duration]
        elif isinstance(p, _Shaped):
            out += [p.start, p.start + p.duration]
        elif isinstance(p, Table):
            out += list(p.time)
    return out


def _start(sig: Signal) -> float | None:
    """When the signal begins (None for a constant or a Python function)."""
    starts = [
        p.start if isinstance(p, (Step, _Shaped)) else p.time[0]
        for p in _parts(sig)
        if isinstance(p, (Step, _Shaped, Table))
    ]
    return min(starts) if starts else None


def _fmt(value: float, spec) -> str:
    return f"{np.degrees(value):.3g} deg" if spec.unit == "rad" else f"{value:.3g}"


_CHECKED: dict = {}  # id(signal) -> (signal, duration, t, v): the samples of the last signals checked


def _check_samples(sig: Signal, T: float) -> tuple[np.ndarray, np.ndarray]:
    """The instants (a grid of 4001 points over the run plus each breakpoint and either side
    of it) and the signal's values there, for :func:`check_signals`.  Kept for the signal
    object last checked over the same duration: a batch or a Monte Carlo checks the same
    inputs for every member, against each member's own initial value."""
    hit = _CHECKED.get(id(sig))
    if hit is not None and hit[0] is sig and hit[1] == T:
        return hit[2], hit[3]
    eps = 1e-9 * max(1.0, T)
    bps = [b for b in _breakpoints(sig) if -eps <= b <= T + eps]
    grid = np.linspace(0.0, T, 4001)
    t = np.unique(np.clip(np.r_[grid, bps, np.subtract(bps, eps), np.add(bps, eps)], 0.0, T))
    v = np.asarray(sig.sample(t), dtype=float)
    if len(_CHECKED) > 32:
        _CHECKED.clear()
    _CHECKED[id(sig)] = (sig, T, t, v)
    return t, v


def check_signals(signals: dict, base: dict, controls: dict, duration: float) -> list[str]:
    """Warnings for inputs the run would not fly as written, one line per control.

    What is warned about:

    * A control value (initial value plus the input, or the absolute input) outside the
      control's limits: the simulator clips it silently.  The signal is sampled on a grid of
      the run (4001 points) and at its breakpoints (just before and after each), and the
      largest excess is named with the limit.
    * An input that starts before t = 0 (a pulse that ends before the start is never seen;
      a step is already on at t = 0).

    Python-function inputs (``f(t, state)``) depend on the state and are not sampled.

    Parameters
    ----------
    signals : dict of str to Signal
        The inputs, by control.
    base : dict of str to float
        The initial control values.
    controls : dict of str to flightdyn.aircraft.ControlSpec
        The aircraft's controls and limits.
    duration : float
        The run's length [s].

    Returns
    -------
    list of str
        The warnings; empty when every input flies as written.

    Examples
    --------
    >>> from flightdyn.aircraft import ControlSpec
    >>> from flightdyn.inputs import Step, check_signals
    >>> w = check_signals({"elevator": Step(1.0, 0.3)}, {"elevator": 0.1}, {"elevator": ControlSpec("elevator", -0.35, 0.35)}, 10.0)
    >>> w[0][:61]
    "input 'elevator' reaches 22.9 deg at t = 1 s, 2.86 deg beyond"
    """
    out: list[str] = []
    T = float(duration)
    for name, sig in signals.items():
        spec = controls.get(name)
        if spec is None or sig.state_dependent:
            continue
        t, v = _check_samples(sig, T)
        if not sig.absolute:
            v = v + float(base.get(name, 0.0))
        over, under = v - spec.max, spec.min - v
        tol = 1e-9 * max(1.0, spec.max - spec.min)
        i_hi, i_lo = int(np.argmax(over)), int(np.argmax(under))
        worst = None
        if over[i_hi] > tol and over[i_hi] >= under[i_lo]:
            worst = (i_hi, over[i_hi], "max", spec.max)
        elif under[i_lo] > tol:
            worst = (i_lo, under[i_lo], "min", spec.min)
        if worst is not None:
            i, excess, side, limit = worst
            out.append(
                f"input '{name}' reaches {_fmt(v[i], spec)} at t = {t[i]:.3g} s, "
                f"{_fmt(excess, spec)} beyond its limit ({side} {_fmt(limit, spec)}): the simulator "
                f"clips it at {_fmt(limit, spec)}, so the aircraft does not fly the input as written"
            )
        t0 = _start(sig)
        if t0 is not None and t0 < 0.0:
            out.append(
                f"input '{name}' starts at t = {t0:.3g} s, before the run begins at t = 0: what it does "
                f"before t = 0 is never flown (a pulse that ends before 0 is never seen, a step is "
                f"already on at the start); inputs act from t = 0 on"
            )
    for name, value in base.items():  # initial values given beyond the limits
        spec = controls.get(name)
        if spec is None or name in signals:
            continue
        excess = max(float(value) - spec.max, spec.min - float(value))
        if excess > 1e-9 * max(1.0, spec.max - spec.min):
            side, limit = ("max", spec.max) if value > spec.max else ("min", spec.min)
            out.append(
                f"control '{name}' starts at {_fmt(value, spec)}, {_fmt(excess, spec)} beyond its limit "
                f"({side} {_fmt(limit, spec)}): the simulator clips it at {_fmt(limit, spec)}"
            )
    return out


def check_run(aircraft, x0, env, signals: dict, base: dict, duration: float) -> list[str]:
    """Everything :func:`flightdyn.simulation.simulate` warns about before flying.

    :func:`check_signals`, and a start at a Mach number where the aerodynamic model does not
    hold (:func:`flightdyn.aero.checks.mach_warnings`; once per run, from the initial state).

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    x0 : array_like
        (13,) initial state.
    env : flightdyn.dynamics.Environment
    signals : dict of str to Signal
        The inputs, by control.
    base : dict of str to float
        The initial control values.
    duration : float
        The run's length [s].

    Returns
    -------
    list of str
        The warnings.
    """
    from .aero.checks import mach_warnings

    return check_signals(signals, base, aircraft.controls, duration) + mach_warnings(aircraft, x0, env)
