"""Controllers: systems with states, compiled like the airplane they fly.

Blocks (Python objects, or a scenario file's ``controllers:`` list) run in order at every
evaluation of the equations of motion; their states are appended to the aircraft's 13
and integrated with them (so RK4 sees a controller exactly as it sees the airplane):

* :class:`PID`: ``u = u_trim + kp e + ki int(e) dt + kd de/dt``, ``e = setpoint - measure``,
  gains in SI units (radians for angles).  Output limits and anti-windup by conditional
  integration (Astrom & Hagglund, *Advanced PID Control*, 2006, sec. 3.5).  de/dt is the
  exact kinematic rate of the measure where the state gives one (altitude, north, east and
  the Euler angles), else the rate of a first-order filter of e (``derivative_filter`` s).
* :class:`StateFeedback`: ``u = u_trim - K [x - x_ref; xi]`` with integrators
  ``xi_dot = setpoint - measure``: an LQR design with integral action
  (:func:`flightdyn.analysis.control_design.lqr` gives ``K`` and the spec directly).
* :class:`FirstOrderFilter`: ``y_dot = (input - y)/tau``, its output a new signal that later
  blocks may measure (a sensor lag, a washout's low-pass part).
* :class:`LinearSystem`: a linear controller ``xc_dot = A xc + B (y - y_ref)``, ``u += C xc +
  D (y - y_ref) + u_bias`` (a designed loop with filters and feedforwards, as one block).
* :class:`GainSchedule`: any block's gains interpolated over a signal (flight condition,
  configuration, time), or switched between gain sets (``interpolation: step``).

Measurable signals (the "bus", all functions of the state, so no block closes an algebraic
loop): t, north, east, altitude, u, v, w, p, q, r, phi, theta, psi, V, alpha, beta, qbar,
mach, h_dot, phi_dot, theta_dot, psi_dot, north_dot, east_dot, gamma, the aircraft's
configuration variables, and the outputs of earlier filters.  ``psi`` wraps at +/-180 deg.

File form (scenario):

    controllers:
      - {type: pid, measure: theta, setpoint: 5 deg, control: elevator, kp: -2.0, ki: -0.5, kd: -0.3}
      - {type: state_feedback, states: [u, w, q, theta, altitude], controls: [elevator, throttle],
         K: [[...], [...]], integrators: [{measure: altitude, setpoint: 1000 m}]}
      - {type: filter, input: q, output: q_filtered, tau: 0.05 s}
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from .engine import layout as L
from .errors import InputError


@dataclass(frozen=True)
class GainSchedule:
    """A block's gains as a function of a bus signal.

    Parameters
    ----------
    variable : str
        The signal scheduled on (a flight condition, a configuration variable, ``t``).
    points : tuple of float
        Increasing values of the signal [SI].
    gains : ndarray
        ``gains[k]`` the gain set at ``points[k]``: (n_points, 3) kp, ki, kd for a
        :class:`PID`, (n_points, n_controls, n_states + n_integrators) for a
        :class:`StateFeedback`, (n_points, n_gains) for a :class:`LinearSystem`.
    interpolation : {'linear', 'step'}, optional
        Linear between the points (held beyond the ends), or the set of the last point at or
        below the signal's value (a switch).

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.controllers import PID, GainSchedule
    >>> sched = GainSchedule("V", (40.0, 60.0), np.array([[-3.0, -1.0, -0.5], [-1.5, -0.5, -0.25]]))
    >>> pitch = PID("theta", "elevator", setpoint=0.05, schedule=sched)
    """

    variable: str
    points: tuple[float, ...]
    gains: np.ndarray
    interpolation: str = "linear"


@dataclass(frozen=True)
class Integrator:
    """An integral state of a :class:`StateFeedback`, xi_dot = setpoint - measure.

    Parameters
    ----------
    measure : str
        The bus signal.
    setpoint : float or None, optional
        [SI]; None: the signal's initial value.
    """

    measure: str
    setpoint: float | None = None


@dataclass(frozen=True)
class PID:
    """A PID loop: ``u = u_trim + kp e + ki int(e) dt + kd de/dt``, ``e = setpoint - measure``.

    Output limits with anti-windup by conditional integration (Astrom & Hagglund, *Advanced
    PID Control*, 2006, sec. 3.5).  de/dt is the exact kinematic rate of the measure where the
    state gives one (altitude, north, east and the Euler angles), else the rate of a
    first-order filter of e.

    Parameters
    ----------
    measure : str
        The bus signal measured (module docstring).
    control : str
        The control it moves.
    kp, ki, kd : float, optional
        Gains in SI units (radians for angles): control per unit of e, of e s, of e/s.
    setpoint : float or None, optional
        [SI]; None: the measure's initial value.
    output_min, output_max : float or None, optional
        Absolute control values; None: the control's limits.
    derivative_filter : float, optional
        Time constant [s] of the filter of e, when the measure has no exact rate.
    schedule : GainSchedule or None, optional
        Gains (n_points, 3), kp ki kd, over a signal.
    name : str, optional
        A label (of its states in a history).

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.controllers import PID
    >>> pitch = PID("theta", "elevator", kp=-2.0, ki=-1.0, kd=-0.5, setpoint=0.05)     # hold 2.9 deg
    >>> res = fd.simulate(fd.load_aircraft("navion"), duration=60.0, trim={"speed": 53.64, "altitude": 1000.0},
    ...                   controllers=[pitch], output_rate=10.0)
    >>> round(float(res.history["theta"][-1]), 3)
    0.05
    """

    measure: str
    control: str
    kp: float = 0.0
    ki: float = 0.0
    kd: float = 0.0
    setpoint: float | None = None  # None: the measure's initial value
    output_min: float | None = None  # absolute control values; None: the control's limits
    output_max: float | None = None
    derivative_filter: float = 0.05  # s, when the measure has no exact rate
    schedule: GainSchedule | None = None  # gains (n_points, 3): kp ki kd
    name: str = ""

    def n_states(self) -> int:
        """The number of states the block adds to the aircraft's 13 (the integral and the derivative filter)."""
        return 2


@dataclass(frozen=True)
class StateFeedback:
    """State feedback with integral action: ``u = u_trim - K [x - x_ref; xi]``, ``xi_dot = setpoint - measure``.

    An LQR design (:func:`flightdyn.analysis.control_design.lqr` gives ``K`` and the block
    directly).

    Parameters
    ----------
    states : tuple of str
        The bus signals fed back (x).
    controls : tuple of str
        The controls it moves (u).
    K : ndarray
        (n_controls, n_states + n_integrators) gains [SI].
    integrators : tuple of Integrator, optional
        The integral states (xi).
    reference : mapping of str to float, optional
        x_ref by state; the initial values by default.
    schedule : GainSchedule or None, optional
        Gains (n_points, n_controls, n_states + n_integrators) over a signal.
    name : str, optional
        A label (of its states in a history).
    """

    states: tuple[str, ...]
    controls: tuple[str, ...]
    K: np.ndarray  # (n_controls, n_states + n_integrators)
    integrators: tuple[Integrator, ...] = ()
    reference: Mapping[str, float] = field(default_factory=dict)  # x_ref; default initial values
    schedule: GainSchedule | None = None  # gains (n_points, n_controls, n_states + n_integrators)
    name: str = ""

    def n_states(self) -> int:
        """The number of states the block adds to the aircraft's 13 (one per integrator)."""
        return len(self.integrators)


@dataclass(frozen=True)
class FirstOrderFilter:
    """A first-order lag ``y_dot = (input - y)/tau``, its output a new bus signal.

    Later blocks may measure it (a sensor lag, a washout's low-pass part); it starts at its
    input's initial value.

    Parameters
    ----------
    input : str
        The bus signal filtered.
    output : str
        The name of the new signal.
    tau : float
        Time constant [s].
    name : str, optional
        A label.

    Examples
    --------
    >>> from flightdyn.controllers import PID, FirstOrderFilter
    >>> blocks = [FirstOrderFilter("q", "q_f", 0.05), PID("q_f", "elevator", kp=-0.5, setpoint=0.0)]
    """

    input: str
    output: str
    tau: float
    name: str = ""

    def n_states(self) -> int:
        """The number of states the block adds to the aircraft's 13 (its output)."""
        return 1


@dataclass(frozen=True)
class LinearSystem:
    """A linear time-invariant controller (python-control's state-space form).

    xc_dot = A xc + B (y - y_ref) and u += C xc + D (y - y_ref) + u_bias,
    with ``y`` the bus signals ``inputs``, ``u`` the ``controls`` (added to their trim and
    open-loop values), ``xc`` the controller's own ``n`` states (starting at zero).
    ``reference`` (y_ref; default: the inputs' initial values) and ``bias`` (u_bias; default
    zero) are part of the system, so a :class:`GainSchedule` switches or blends the matrices,
    the references and the biases together: its gains are, per point, the vector
    :meth:`gain_vector` ``[A, B, C, D (row-major), y_ref, u_bias]`` (build one with
    :meth:`scheduled`).  This is how a designed loop (an LQR tracker with its filters and
    feedforwards, trim re-referencing per configuration) flies on the compiled engine.
    No anti-windup: keep the loop inside the control limits.

    Parameters
    ----------
    inputs : tuple of str
        The bus signals y.
    controls : tuple of str
        The controls u.
    A, B, C, D : ndarray
        (n, n), (n, m), (p, n), (p, m) with m inputs and p controls.
    reference : mapping of str to float, optional
        y_ref by input; the initial values by default.
    bias : mapping of str to float, optional
        u_bias by control; zero by default.
    schedule : GainSchedule or None, optional
        Gain vectors (n_points, n_gains) over a signal (:meth:`scheduled`).
    state_names : tuple of str, optional
        Names of the n states (in a history).
    name : str, optional
        A label.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.controllers import LinearSystem
    >>> lag = LinearSystem(("theta",), ("elevator",), A=[[-2.0]], B=[[2.0]], C=[[-1.5]], D=[[0.0]])
    >>> lag.n_states(), lag.n_gains()
    (1, 6)
    """

    inputs: tuple[str, ...]
    controls: tuple[str, ...]
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    reference: Mapping[str, float] = field(default_factory=dict)
    bias: Mapping[str, float] = field(default_factory=dict)
    schedule: GainSchedule | None = None
    state_names: tuple[str, ...] = ()
    name: str = ""

    def n_states(self) -> int:
        """The number of controller states n (the size of A)."""
        import math

        return math.isqrt(np.asarray(self.A).size)

    def n_gains(self) -> int:
        """The length of :meth:`gain_vector`: n^2 + n m + p n + p m + m + p."""
        n, m, p = self.n_states(), len(self.inputs), len(self.controls)
        return n * n + n * m + p * n + p * m + m + p

    @staticmethod
    def gain_vector(A, B, C, D, y_ref, u_bias) -> np.ndarray:
        """The flat gain vector of one system (the layout the kernel reads).

        Parameters
        ----------
        A, B, C, D : array_like
            The system matrices.
        y_ref : array_like
            (m,) the input references.
        u_bias : array_like
            (p,) the control biases.

        Returns
        -------
        ndarray
            ``[A, B, C, D (row-major), y_ref, u_bias]``.
        """
        return np.concatenate([np.asarray(v, float).ravel() for v in (A, B, C, D, y_ref, u_bias)])

    @classmethod
    def scheduled(
        cls,
        variable: str,
        points,
        systems,
        *,
        inputs,
        controls,
        interpolation: str = "step",
        state_names=(),
        name: str = "",
    ) -> "LinearSystem":
        """A system switched or blended over a signal.

        Parameters
        ----------
        variable : str
            The bus signal scheduled on.
        points : sequence of float
            Its values at the systems.
        systems : sequence of tuple
            ``systems[k] = (A, B, C, D, y_ref, u_bias)`` at ``points[k]``, all of one shape.
        inputs, controls : sequence of str
            The bus signals y and the controls u.
        interpolation : {'step', 'linear'}, optional
            Switched (the system of the last point at or below the signal) or blended.
        state_names : sequence of str, optional
            Names of the states.
        name : str, optional
            A label.

        Returns
        -------
        LinearSystem
            With the first system's matrices and a :class:`GainSchedule` of all of them.

        Examples
        --------
        >>> from flightdyn.controllers import LinearSystem
        >>> s = LinearSystem.scheduled("V", [40.0, 60.0],
        ...                            [([[-2.0]], [[2.0]], [[-1.5]], [[0.0]], [0.0], [0.0]),
        ...                             ([[-2.0]], [[2.0]], [[-1.0]], [[0.0]], [0.0], [0.01])],
        ...                            inputs=["theta"], controls=["elevator"])
        >>> s.schedule.gains.shape
        (2, 6)
        """
        vecs = np.array([cls.gain_vector(*sys_) for sys_ in systems])
        A, B, C, D, y_ref, u_bias = systems[0]
        return cls(
            inputs=tuple(inputs),
            controls=tuple(controls),
            A=np.asarray(A, float),
            B=np.asarray(B, float),
            C=np.asarray(C, float),
            D=np.asarray(D, float),
            reference=dict(zip(inputs, map(float, y_ref))),
            bias=dict(zip(controls, map(float, u_bias))),
            schedule=GainSchedule(variable, tuple(float(p) for p in points), vecs, interpolation),
            state_names=tuple(state_names),
            name=name,
        )


Controller = PID | StateFeedback | FirstOrderFilter | LinearSystem


def _finite(v, field_, file):
    a = np.asarray(v, dtype=float)
    if not np.all(np.isfinite(a)):
        raise InputError(file=file, field=field_, value=np.asarray(v).tolist(), expected="finite numbers")
    return a


def validate(blocks: Sequence, aircraft, file: str | None = None, field_: str = "controllers") -> None:
    """Check controller blocks against an aircraft before they fly.

    Parameters
    ----------
    blocks : sequence of PID, StateFeedback, FirstOrderFilter or LinearSystem
        The blocks, in the order they run.
    aircraft : flightdyn.aircraft.Aircraft
        The aircraft (its controls and configuration variables).
    file : str, optional
        The file they come from, for the error message.
    field_ : str, optional
        Their field in the file.

    Raises
    ------
    flightdyn.errors.InputError
        For an unknown signal or control, a gain matrix of the wrong shape, non-finite gains.

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.controllers import PID, validate
    >>> validate([PID("theta", "flaps", kp=-1.0)], fd.load_aircraft("navion"))
    Traceback (most recent call last):
    ...
    flightdyn.errors.InputError: ...
    """
    cfg = tuple(getattr(aircraft, "configuration", {}) or {})
    signals = list(L.BUS_NAMES) + list(cfg)
    for k, b in enumerate(blocks):
        where = f"{field_}[{k}]"

        def need_signal(name, sub):
            if name not in signals:
                if name == "nz":
                    raise InputError(
                        file=file,
                        field=f"{where}.{sub}",
                        value=name,
                        expected="a signal that depends on the state only (nz depends on the "
                        "controls: an algebraic loop); signals: " + ", ".join(signals),
                    )
                raise InputError(
                    file=file, field=f"{where}.{sub}", value=name, expected="a measurable signal: " + ", ".join(signals)
                )

        def need_control(name, sub):
            if name not in aircraft.controls:
                raise InputError(
                    file=file,
                    field=f"{where}.{sub}",
                    value=name,
                    expected=f"a control of {aircraft.name}: {', '.join(aircraft.controls)}",
                )

        if isinstance(b, FirstOrderFilter):
            need_signal(b.input, "input")
            if b.output in signals:
                raise InputError(
                    file=file,
                    field=f"{where}.output",
                    value=b.output,
                    expected="a new signal name (not one of the existing signals)",
                )
            if not (np.isfinite(b.tau) and b.tau > 0):
                raise InputError(file=file, field=f"{where}.tau", value=b.tau, expected="a positive time constant")
            signals.append(b.output)
        elif isinstance(b, PID):
            need_signal(b.measure, "measure")
            need_control(b.control, "control")
            for nm in ("kp", "ki", "kd", "derivative_filter"):
                _finite(getattr(b, nm), f"{where}.{nm}", file)
            if b.setpoint is not None:
                _finite(b.setpoint, f"{where}.setpoint", file)
            if not b.derivative_filter > 0:
                raise InputError(
                    file=file,
                    field=f"{where}.derivative_filter",
                    value=b.derivative_filter,
                    expected="a positive time constant",
                )
            if b.output_min is not None and b.output_max is not None and not b.output_min < b.output_max:
                raise InputError(
                    file=file,
                    field=f"{where}.output_min",
                    value=[b.output_min, b.output_max],
                    expected="output_min < output_max",
                )
            if b.schedule is not None:
                _check_schedule(b.schedule, (3,), signals, f"{where}.schedule", file)
        elif isinstance(b, StateFeedback):
            if not b.states or not b.controls:
                raise InputError(
                    file=file,
                    field=f"{where}.states",
                    value=list(b.states),
                    expected="at least one state and one control",
                )
            for s in b.states:
                need_signal(s, "states")
            for c in b.controls:
                need_control(c, "controls")
            for i in b.integrators:
                need_signal(i.measure, "integrators.measure")
                if i.setpoint is not None:
                    _finite(i.setpoint, f"{where}.integrators.setpoint", file)
            ncol = len(b.states) + len(b.integrators)
            K = _finite(b.K, f"{where}.K", file)
            if K.shape != (len(b.controls), ncol):
                raise InputError(
                    file=file,
                    field=f"{where}.K",
                    value=f"shape {K.shape}",
                    expected=f"{len(b.controls)} rows (controls {', '.join(b.controls)}) x {ncol} "
                    f"columns (states {', '.join(b.states)}"
                    + (f", then integrators of {', '.join(i.measure for i in b.integrators)}" if b.integrators else "")
                    + ")",
                )
            if len(b.controls) * ncol > 64:
                raise InputError(
                    file=file, field=f"{where}.K", value=f"shape {K.shape}", expected="at most 64 gains per block"
                )
            for s in b.reference:
                if s not in b.states:
                    raise InputError(
                        file=file,
                        field=f"{where}.reference.{s}",
                        value=s,
                        expected=f"one of the block's states: {', '.join(b.states)}",
                    )
                _finite(b.reference[s], f"{where}.reference.{s}", file)
            if b.schedule is not None:
                _check_schedule(b.schedule, (len(b.controls), ncol), signals, f"{where}.schedule", file)
        elif isinstance(b, LinearSystem):
            for sname in b.inputs:
                need_signal(sname, "inputs")
            for c in b.controls:
                need_control(c, "controls")
            if not b.controls:
                raise InputError(file=file, field=f"{where}.controls", value=[], expected="at least one control")
            n, m, p = b.n_states(), len(b.inputs), len(b.controls)
            for nm, shape in (("A", (n, n)), ("B", (n, m)), ("C", (p, n)), ("D", (p, m))):
                M = _finite(getattr(b, nm), f"{where}.{nm}", file)
                if (
                    M.size != shape[0] * shape[1]
                    or (M.ndim == 2 and M.size and M.shape != shape)
                    or (nm == "A" and M.size != n * n)
                ):
                    raise InputError(
                        file=file,
                        field=f"{where}.{nm}",
                        value=f"shape {M.shape}",
                        expected=f"shape {shape} ({n} states, {m} inputs, {p} controls)",
                    )
            if b.n_gains() > 64:
                raise InputError(
                    file=file,
                    field=where,
                    value=f"{b.n_gains()} gains",
                    expected="at most 64 numbers in [A, B, C, D, references, biases]",
                )
            if b.state_names and len(b.state_names) != n:
                raise InputError(
                    file=file, field=f"{where}.state_names", value=list(b.state_names), expected=f"{n} names"
                )
            for key, allowed in (("reference", b.inputs), ("bias", b.controls)):
                for k2, v in getattr(b, key).items():
                    if k2 not in allowed:
                        raise InputError(
                            file=file, field=f"{where}.{key}.{k2}", value=k2, expected="one of " + ", ".join(allowed)
                        )
                    _finite(v, f"{where}.{key}.{k2}", file)
            if b.schedule is not None:
                _check_schedule(b.schedule, (b.n_gains(),), signals, f"{where}.schedule", file)
        else:
            raise InputError(
                file=file,
                field=where,
                value=type(b).__name__,
                expected="a PID, StateFeedback, FirstOrderFilter or LinearSystem block",
            )


def _check_schedule(s: GainSchedule, shape, signals, where, file):
    if s.variable not in signals:
        raise InputError(
            file=file,
            field=f"{where}.variable",
            value=s.variable,
            expected="a measurable signal: " + ", ".join(signals),
        )
    pts = _finite(s.points, f"{where}.points", file)
    if pts.ndim != 1 or pts.size < 1 or np.any(np.diff(pts) <= 0):
        raise InputError(
            file=file, field=f"{where}.points", value=pts.tolist(), expected="one or more strictly increasing values"
        )
    g = _finite(s.gains, f"{where}.gains", file)
    if g.shape != (pts.size,) + tuple(shape):
        raise InputError(
            file=file,
            field=f"{where}.gains",
            value=f"shape {g.shape}",
            expected=f"one gain set of shape {tuple(shape)} per point ({pts.size} points)",
        )
    if s.interpolation not in ("linear", "step"):
        raise InputError(
            file=file, field=f"{where}.interpolation", value=s.interpolation, expected="'linear' or 'step'"
        )


def pack_controllers(blocks, ctx, bus_names, CI, model_of, *, t0, x0, controls0):
    """The controller arrays of the kernels (``engine/control.py``) and the initial controller states.

    Parameters
    ----------
    blocks : sequence
        The controller blocks.
    ctx : flightdyn.engine.pack.PackContext
        The packing context of the aircraft.
    bus_names : sequence of str
        The signals of the bus before the filters' outputs.
    CI : ndarray
        The engine's integer configuration row.
    model_of : callable
        ``model_of(TG, TI, TV, CI)``: a model tuple (without controllers) to evaluate the
        initial bus with, for the reference values and the filters' initial outputs.
    t0 : float
        Initial time [s].
    x0 : ndarray
        Initial state (13,).
    controls0 : mapping
        Initial control values.

    Returns
    -------
    tuple
        ``(KI, KF, KL, bus_names, xc0, state_names, CI)``: the blocks' integer, float and
        link arrays, every bus signal, the initial controller states and their names, the
        updated configuration row.
    """
    from .engine.core import bus_batch

    bus_names = list(bus_names)
    for b in blocks:
        if isinstance(b, FirstOrderFilter):
            bus_names.append(b.output)
    if len(bus_names) > 256:
        raise InputError(field="controllers", value=len(bus_names), expected="at most 256 signals")
    CI = CI.copy()
    CI[L.CFG_NBUS] = len(bus_names)
    idx = {n: i for i, n in enumerate(bus_names)}
    # the initial bus (filters start at their input's initial value, in order)
    TG, TI, TV = ctx.tables.arrays()
    M0 = model_of(TG, TI, TV, CI)
    from .engine.core import config_at

    cfg = np.zeros(len(ctx.config_names))
    crate = np.zeros(len(ctx.config_names))
    config_at(CI, TG, TI, TV, float(t0), cfg, crate)
    bus0 = np.zeros((1, len(bus_names)))
    xaug = np.r_[x0[:13], np.zeros(sum(b.n_states() for b in blocks))]
    bus_batch(
        np.array([float(t0)]),
        xaug[None, :],
        np.zeros((1, len(ctx.control_names))),
        cfg[None, :],
        M0,
        len(bus_names),
        bus0,
    )
    bus0 = bus0[0]
    KI, KF, KL, xc0, names = [], [], [], [], []
    s_off = 0
    for k, b in enumerate(blocks):
        row = [0] * L.NKI
        row[L.KI_STATE] = s_off
        row[L.KI_GAINS] = -1
        row[L.KI_SCHED] = -1
        row[L.KI_KF] = len(KF)
        row[L.KI_KL] = len(KL)
        label = b.name or f"{type(b).__name__.lower()}{k}"
        if isinstance(b, FirstOrderFilter):
            row[L.KI_TYPE] = L.CTL_FILTER
            row[L.KI_A] = idx[b.input]
            row[L.KI_B] = idx[b.output]
            KF += [b.tau]
            xc0 += [bus0[idx[b.input]]]
            bus0[idx[b.output]] = bus0[idx[b.input]]
            names += [f"{label}.{b.output}"]
        elif isinstance(b, PID):
            j = ctx.control_index(b.control)
            row[L.KI_TYPE] = L.CTL_PID
            row[L.KI_A] = idx[b.measure]
            row[L.KI_B] = j
            rate = L.BUS_RATE.get(b.measure)
            row[L.KI_C] = idx[rate] if rate else -1
            sp = bus0[idx[b.measure]] if b.setpoint is None else float(b.setpoint)
            lo = -np.inf if b.output_min is None else float(b.output_min)
            hi = np.inf if b.output_max is None else float(b.output_max)
            KF += [sp, lo, hi, float(b.derivative_filter), float(b.kp), float(b.ki), float(b.kd)]
            if b.schedule is not None:
                row[L.KI_GAINS], row[L.KI_SCHED] = _pack_schedule(b.schedule, ctx, idx)
            e0 = sp - bus0[idx[b.measure]]
            xc0 += [0.0, e0]
            names += [f"{label}.integral", f"{label}.derivative_filter"]
        elif isinstance(b, LinearSystem):
            n, m, p = b.n_states(), len(b.inputs), len(b.controls)
            row[L.KI_TYPE] = L.CTL_LINEAR
            row[L.KI_A], row[L.KI_B], row[L.KI_C] = n, m, p
            ref = [float(b.reference[s]) if s in b.reference else bus0[idx[s]] for s in b.inputs]
            bias = [float(b.bias.get(c, 0.0)) for c in b.controls]
            KF += LinearSystem.gain_vector(
                np.reshape(b.A, (n, n)),
                np.reshape(b.B, (n, m)),
                np.reshape(b.C, (p, n)),
                np.reshape(b.D, (p, m)),
                ref,
                bias,
            ).tolist()
            KL += [idx[s] for s in b.inputs] + [ctx.control_index(c) for c in b.controls]
            if b.schedule is not None:
                row[L.KI_GAINS], row[L.KI_SCHED] = _pack_schedule(b.schedule, ctx, idx)
            xc0 += [0.0] * n
            names += [f"{label}.{b.state_names[i]}" if b.state_names else f"{label}.x{i}" for i in range(n)]
        else:
            ns, nc, ni = len(b.states), len(b.controls), len(b.integrators)
            row[L.KI_TYPE] = L.CTL_STATE_FEEDBACK
            row[L.KI_A], row[L.KI_B], row[L.KI_C] = ns, nc, ni
            ref = [float(b.reference[s]) if s in b.reference else bus0[idx[s]] for s in b.states]
            sps = [bus0[idx[i.measure]] if i.setpoint is None else float(i.setpoint) for i in b.integrators]
            KF += ref + sps + np.asarray(b.K, float).ravel().tolist()
            KL += (
                [idx[s] for s in b.states]
                + [ctx.control_index(c) for c in b.controls]
                + [idx[i.measure] for i in b.integrators]
            )
            if b.schedule is not None:
                row[L.KI_GAINS], row[L.KI_SCHED] = _pack_schedule(b.schedule, ctx, idx)
            xc0 += [0.0] * ni
            names += [f"{label}.integral_{i.measure}" for i in b.integrators]
        s_off += b.n_states()
        KI.append(row)
    KI_a = np.array(KI, dtype=np.int64).reshape(len(KI), L.NKI)
    KF_a = np.array(KF if KF else [0.0], dtype=float)
    KL_a = np.array(KL if KL else [0], dtype=np.int64)
    return KI_a, KF_a, KL_a, bus_names, np.array(xc0, float), names, CI


def _pack_schedule(s: GainSchedule, ctx, idx) -> tuple[int, int]:
    g = np.asarray(s.gains, float)
    n = g.shape[0]
    mode = L.TAB_STEP if s.interpolation == "step" else L.TAB_LINEAR
    return ctx.tables.add([np.asarray(s.points, float)], g.reshape(n, -1), mode), idx[s.variable]


# ------------------------------------------------------------------------------ files
def _num(spec, key, kind, file, where, default=None, unit_default=None):
    from .units import to_si

    if key not in spec:
        return default
    try:
        return (
            float(to_si(spec[key], kind, field=f"{where}.{key}", file=file, default_unit=unit_default))
            if kind
            else float(spec[key])
        )
    except (TypeError, ValueError):
        raise InputError(file=file, field=f"{where}.{key}", value=spec[key], expected="a number") from None


def _signal_kind(name: str) -> str:
    u = L.BUS_UNITS.get(name, "")
    return {"rad": "angle", "rad/s": "angular_rate", "m": "length", "m/s": "speed", "s": "time"}.get(u, "dimensionless")


def from_spec(specs: Any, aircraft, file: str | None = None, field_: str = "controllers") -> tuple:
    """Controller blocks from a scenario file's ``controllers:`` list (module docstring).

    Units are accepted on setpoints, limits and time constants; gains are SI numbers.

    Parameters
    ----------
    specs : list of dict or None
        The list; None: no controllers.
    aircraft : flightdyn.aircraft.Aircraft
        The aircraft (its controls and signals).
    file : str, optional
        The file, for the error message.
    field_ : str, optional
        The field of the list in the file.

    Returns
    -------
    tuple
        The blocks, validated (:func:`validate`).

    Raises
    ------
    flightdyn.errors.InputError
        Naming the field: an unknown type or key, a value of the wrong dimension.

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.controllers import from_spec
    >>> (pid,) = from_spec([{"type": "pid", "measure": "V", "setpoint": "176 ft/s", "control": "throttle",
    ...                      "kp": 0.1, "ki": 0.02}], fd.load_aircraft("navion"))
    >>> round(pid.setpoint, 4)
    53.6448
    """
    if specs is None:
        return ()
    if not isinstance(specs, list):
        raise InputError(file=file, field=field_, value=type(specs).__name__, expected="a list of controller blocks")
    blocks: list[Controller] = []
    keys = {
        "pid": {
            "type",
            "measure",
            "control",
            "kp",
            "ki",
            "kd",
            "setpoint",
            "output_min",
            "output_max",
            "derivative_filter",
            "schedule",
            "name",
        },
        "state_feedback": {"type", "states", "controls", "K", "integrators", "reference", "schedule", "name"},
        "filter": {"type", "input", "output", "tau", "name"},
    }
    for k, s in enumerate(specs):
        where = f"{field_}[{k}]"
        if not isinstance(s, dict) or s.get("type") not in keys:
            raise InputError(
                file=file,
                field=f"{where}.type",
                value=s.get("type") if isinstance(s, dict) else s,
                expected="one of " + ", ".join(keys),
            )
        extra = set(s) - keys[s["type"]]
        if extra:
            raise InputError(
                file=file,
                field=f"{where}.{sorted(extra)[0]}",
                value=sorted(extra)[0],
                expected=f"a key of a {s['type']} block: {', '.join(sorted(keys[s['type']]))}",
            )
        try:
            if s["type"] == "filter":
                for req in ("input", "output", "tau"):
                    if req not in s:
                        raise InputError(file=file, field=f"{where}.{req}", value=None, expected="a value")
                blocks.append(
                    FirstOrderFilter(
                        input=str(s["input"]),
                        output=str(s["output"]),
                        tau=_num(s, "tau", "time", file, where, unit_default="s"),
                        name=str(s.get("name", "")),
                    )
                )
            elif s["type"] == "pid":
                for req in ("measure", "control"):
                    if req not in s:
                        raise InputError(
                            file=file, field=f"{where}.{req}", value=None, expected="a signal or control name"
                        )
                meas = str(s["measure"])
                ctl = str(s["control"])
                ckind = "dimensionless" if ctl in aircraft.controls and aircraft.controls[ctl].unit == "1" else "angle"
                blocks.append(
                    PID(
                        measure=meas,
                        control=ctl,
                        kp=_num(s, "kp", None, file, where, 0.0),
                        ki=_num(s, "ki", None, file, where, 0.0),
                        kd=_num(s, "kd", None, file, where, 0.0),
                        setpoint=_num(s, "setpoint", _signal_kind(meas), file, where),
                        output_min=_num(s, "output_min", ckind, file, where),
                        output_max=_num(s, "output_max", ckind, file, where),
                        derivative_filter=_num(s, "derivative_filter", "time", file, where, 0.05, unit_default="s"),
                        schedule=_schedule_spec(s.get("schedule"), (3,), file, f"{where}.schedule", pid=True),
                        name=str(s.get("name", "")),
                    )
                )
            else:
                states = s.get("states")
                controls = s.get("controls")
                if not isinstance(states, list) or not isinstance(controls, list):
                    raise InputError(
                        file=file,
                        field=f"{where}.states",
                        value=states,
                        expected="lists 'states' and 'controls' of names",
                    )
                ints = []
                for i, it in enumerate(s.get("integrators") or []):
                    if isinstance(it, str):
                        it = {"measure": it}
                    if not isinstance(it, dict) or "measure" not in it:
                        raise InputError(
                            file=file,
                            field=f"{where}.integrators[{i}]",
                            value=it,
                            expected="{measure: NAME, setpoint: VALUE}",
                        )
                    ints.append(
                        Integrator(
                            str(it["measure"]),
                            _num(it, "setpoint", _signal_kind(str(it["measure"])), file, f"{where}.integrators[{i}]"),
                        )
                    )
                if "K" not in s:
                    raise InputError(file=file, field=f"{where}.K", value=None, expected="a gain matrix")
                try:
                    K = np.asarray(s["K"], dtype=float)
                except (TypeError, ValueError):
                    raise InputError(
                        file=file, field=f"{where}.K", value=s["K"], expected="a matrix of numbers (a list of rows)"
                    ) from None
                if K.ndim == 1 and len(controls) == 1:
                    K = K[None, :]
                ref = {
                    str(n): _num(s["reference"], n, _signal_kind(str(n)), file, f"{where}.reference")
                    for n in (s.get("reference") or {})
                }
                blocks.append(
                    StateFeedback(
                        states=tuple(map(str, states)),
                        controls=tuple(map(str, controls)),
                        K=K,
                        integrators=tuple(ints),
                        reference=ref,
                        schedule=_schedule_spec(s.get("schedule"), None, file, f"{where}.schedule"),
                        name=str(s.get("name", "")),
                    )
                )
        except KeyError as exc:
            raise InputError(file=file, field=f"{where}.{exc.args[0]}", value=None, expected="a value") from None
    out = tuple(blocks)
    validate(out, aircraft, file, field_)
    return out


def _schedule_spec(s, shape, file, where, pid=False):
    if s is None:
        return None
    if not isinstance(s, dict) or "variable" not in s or "points" not in s:
        raise InputError(
            file=file,
            field=where,
            value=s,
            expected="{variable: SIGNAL, points: [...], "
            + ("kp: [...], ki: [...], kd: [...]" if pid else "K: [[[...]], ...]")
            + "}",
        )
    var = str(s["variable"])
    kind = _signal_kind(var)
    from .units import to_si

    pts = [float(to_si(p, kind, field=f"{where}.points", file=file)) for p in s["points"]]
    if pid:
        n = len(pts)
        cols = []
        for g in ("kp", "ki", "kd"):
            v = s.get(g, [0.0] * n)
            v = [v] * n if isinstance(v, (int, float)) else v
            if len(v) != n:
                raise InputError(file=file, field=f"{where}.{g}", value=v, expected=f"{n} values, one per point")
            cols.append(v)
        gains = np.array(cols, dtype=float).T
    else:
        if "K" not in s:
            raise InputError(file=file, field=f"{where}.K", value=None, expected="one gain matrix per point")
        gains = np.asarray(s["K"], dtype=float)
    return GainSchedule(var, tuple(pts), gains, str(s.get("interpolation", "linear")))
