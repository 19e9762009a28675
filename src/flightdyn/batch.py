"""Batched flights: N variants of a flight integrated at once on the compiled engine, in
parallel over the cores of the machine (:func:`simulate_batch`; docs/scale.md).

A batch is one flight setting (duration, step, input signals, configuration schedule,
output rate) flown by N *members*, each of which may have its own

* ``aircraft`` (the same aircraft with other parameter values: a dispersed mass,
  inertia or derivative set -- or another aircraft altogether),
* start: ``trim`` (a trim condition, as :func:`flightdyn.simulate` takes it), or ``x0``
  with ``controls``; ``controls`` held in a trim (a flap, an engine out),
* ``env`` (steady wind, gusts, turbulence with its own seed),
* ``controllers`` (blocks; their reference values follow the member's own start),
* ``stop`` criteria.

Each member is prepared exactly as :func:`flightdyn.simulate` prepares a run (trim, the
RK4 step check, turbulence realised, packing) and flown by the same compiled RK4 loop, in
the same chunks: a member's history is the single run's (tested to 1e-12 for every bundled
aircraft).  Members of one structure (the same shapes of the packed arrays) fly in one
parallel kernel call (:mod:`flightdyn.engine.batch`); members of different structure are
grouped and each group is flown in its own call.  ``summary_only=True`` keeps no history:
each member's stop reason and time, final state and the minimum, maximum and final value
of the summary channels (:data:`CHANNELS`) at the recorded points (every
``record_every`` steps or at ``output_rate``, the final point included).
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from .engine.batch import CHANNEL_UNITS, CHANNELS
from .errors import InputError

#: what a member may set for itself; every other keyword is shared by the batch
MEMBER_KEYS = ("aircraft", "x0", "trim", "controls", "env", "controllers", "stop")
#: keywords shared by every member of a batch
SHARED_KEYS = ("duration", "dt", "inputs", "config", "record_every", "output_rate", "inertia_rates")
#: the chunk length (steps) of the compiled RK4 driver: the same as a single run's
CHUNK = 20000
#: members prepared and flown at a time when only their summaries are kept (bounded memory)
BLOCK = 4096
STOP_REASONS = {
    -1: "failed",
    0: "duration",
    1: "ground_impact",
    2: "load_factor",
    3: "load_factor",
    4: "diverged",
    5: "diverged",
    6: "non_finite",
    7: "altitude_max",
}


@dataclass
class Member:
    """One prepared member: what :func:`flightdyn.simulation.simulate` would fly.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    env : flightdyn.dynamics.Environment
        Its environment, turbulence realised.
    x0 : ndarray
        (13 + controller states,) initial state.
    base : dict
        The base (trim) controls.
    packed : flightdyn.engine.pack.PackedAircraft
        The aircraft packed for the engine.
    limits : ndarray
        The kernel's stop criteria.
    stop : flightdyn.simulation.StopCriteria
    start : dict
        The start record.
    """

    aircraft: Any
    env: Any
    x0: np.ndarray  # 13 + controller states
    base: dict  # the base (trim) controls
    packed: Any
    limits: np.ndarray  # the kernel's stop criteria
    stop: Any
    start: dict


def _prepare(
    aircraft,
    *,
    duration,
    dt,
    x0,
    trim,
    controls,
    signals,
    env,
    stop,
    schedule,
    controllers,
    inertia_rates,
    check_steps: bool,
    n: int,
    packs: dict | None = None,
) -> Member:
    """A member prepared as :func:`flightdyn.simulate` prepares a run (same checks, same
    trim, same realisation of the turbulence, same packing).  ``packs``: the packed models of
    the members prepared so far in this batch; a member without controllers whose aircraft,
    environment and schedule are those of an earlier one shares its packed model (packing
    reads the initial state and controls only for the controllers' references)."""
    from .engine.pack import NotCompilable
    from .inputs import check_run
    from .simulation import check_closed_loop_step, check_step, pack_run, prepare_start
    from .turbulence import realise_for_run

    cfg0, controllers, x0, base, start, stop = prepare_start(
        aircraft,
        schedule=schedule,
        trim=trim,
        x0=x0,
        controls=controls,
        env=env,
        stop=stop,
        controllers=controllers,
        stacklevel=4,
    )
    for name in signals:
        if name not in aircraft.controls:
            raise InputError(
                field=f"inputs.{name}",
                value=name,
                expected=f"a control of {aircraft.name}: {', '.join(aircraft.controls)}",
            )
    for msg in check_run(aircraft, x0, env, signals, base, duration):
        warnings.warn(msg, UserWarning, stacklevel=3)
    if check_steps:
        check_step(aircraft, x0, base, env, dt, cfg0)
    env = realise_for_run(env, x0, duration, dt)
    if stop.events:
        raise InputError(
            field="stop.events",
            value=len(stop.events),
            expected="no user stop events in a batch (they run in Python); fly such a run with flightdyn.simulate",
        )
    key = (id(aircraft), id(env), id(schedule), bool(inertia_rates))
    held = packs.get(key) if packs is not None and not controllers else None
    try:
        if held is not None and held[0] is aircraft and held[1] is env and held[2] is schedule:
            packed = held[3]
        else:
            packed = pack_run(aircraft, env, n, dt, schedule, controllers, x0, base, inertia_rates)
            if packs is not None and not controllers:
                packs[key] = (aircraft, env, schedule, packed)  # the objects held: their ids stay theirs
    except NotCompilable as exc:
        raise InputError(
            field="aircraft",
            value=aircraft.name,
            expected=f"a model that runs on the compiled engine for a batch (here: {exc}); fly "
            f"it with flightdyn.simulate",
        ) from None
    if controllers and check_steps:
        check_closed_loop_step(packed, x0, base, dt, schedule)
    nz_max = stop.nz_max if stop.nz_max is not None else aircraft.limits.nz_max
    nz_min = stop.nz_min if stop.nz_min is not None else aircraft.limits.nz_min
    limits = np.array([stop.altitude_min, nz_min, nz_max, stop.speed_max, stop.rate_max, stop.altitude_max], float)
    return Member(aircraft, env, np.r_[x0, packed.x_c0], base, packed, limits, stop, start)


def signal_grid(control_names, signals, n: int, dt: float, every: int = 1, chunk: int = CHUNK):
    """The shared input signals on the run's RK4 stage grid.

    Sampled in the chunks of :func:`flightdyn.engine.run.run_rk4`, on the same instants.

    Parameters
    ----------
    control_names : sequence of str
        The packed aircraft's controls, in order.
    signals : mapping of str to flightdyn.inputs.Signal
        The inputs.
    n : int
        Number of steps.
    dt : float
        Step [s].
    every : int, optional
        Recording interval (steps); the chunk is a multiple of it.
    chunk : int, optional
        Chunk length (steps).

    Returns
    -------
    SIG : ndarray
        (n, 3, nu) the signals at t, t + dt/2 and t + dt of every step.
    mode : ndarray
        (nu,) 0 no signal, 1 added to the base value, 2 absolute.
    chunk : int
        The chunk length used.
    """
    every = max(1, int(every))
    chunk = max(every, (chunk // every) * every)
    nu = len(control_names)
    SIG = np.zeros((n, 3, nu))
    mode = np.zeros(nu, dtype=np.int64)
    for j, name in enumerate(control_names):
        s = signals.get(name)
        if s is None:
            continue
        mode[j] = 2 if s.absolute else 1
    if not mode.any():
        return SIG, mode, chunk
    start = 0
    while start < n:
        k = min(chunk, n - start)
        t0 = start * dt
        grid = t0 + np.arange(k)[:, None] * dt + np.array([0.0, 0.5 * dt, dt])[None, :]
        for j, name in enumerate(control_names):
            if mode[j]:
                SIG[start : start + k, :, j] = signals[name].sample(grid)
        start += k
    return SIG, mode, chunk


@dataclass
class BatchResult:
    """The flights of a batch, members in the order given.

    The summary channels by :meth:`channel`, and with histories :meth:`history` /
    :meth:`result` per member.

    Parameters
    ----------
    members : list
        The prepared members (kept with the histories only).
    stop_code : ndarray
        (N,) the kernel's stop codes (:attr:`stop_reason` in words).
    stop_time : ndarray
        (N,) [s].
    steps : ndarray
        (N,) steps flown.
    final_state : ndarray
        (N, 13) the last state.
    final_controls : list
        Per member, control name -> value (SI).
    summary_min, summary_max, summary_final : ndarray
        (N, len(CHANNELS)) the summary channels over the recorded points.
    schedule : flightdyn.configuration.ConfigSchedule, optional
        The shared configuration schedule.
    histories : list or None, optional
        Per member ``(t, x, u)``, when kept.
    seconds : float, optional
        The whole call [s].
    groups : int, optional
        Number of kernel calls (one per structure).
    bytes_per_member : float, optional
        The memory of the stacked models and the results of one member (histories included
        when kept).
    starts : list, optional
        Per member, its start record.
    errors : dict, optional
        Member index -> why it could not be flown (``on_error='skip'``).
    kernel_seconds : float, optional
        Of ``seconds``, the part in the compiled kernel (the rest prepares the members:
        trims, step checks, packing).
    """

    members: list  # the prepared members (kept with the histories only)
    stop_code: np.ndarray
    stop_time: np.ndarray
    steps: np.ndarray
    final_state: np.ndarray
    final_controls: list
    summary_min: np.ndarray
    summary_max: np.ndarray
    summary_final: np.ndarray
    schedule: Any = None
    histories: list | None = None
    seconds: float = 0.0
    groups: int = 1
    bytes_per_member: float = 0.0
    starts: list = field(default_factory=list)
    errors: dict = field(default_factory=dict)  # member -> why it could not be flown
    kernel_seconds: float = 0.0  # of ``seconds``: in the compiled kernel

    @property
    def n(self) -> int:
        """The number of members."""
        return len(self.stop_code)

    @property
    def stop_reason(self) -> list[str]:
        """Each member's stop reason, as :class:`~flightdyn.simulation.SimulationResult` names it
        (``'failed'`` for a member that could not be flown)."""
        return [STOP_REASONS[int(c)] for c in self.stop_code]

    def channel(self, name: str, stat: str = "final") -> np.ndarray:
        """A summary channel of every member.

        Parameters
        ----------
        name : str
            One of :data:`CHANNELS`.
        stat : {'final', 'min', 'max'}, optional
            Its value over the recorded points.

        Returns
        -------
        ndarray
            (N,) SI.

        Raises
        ------
        flightdyn.errors.InputError
            For another channel or statistic.
        """
        if name not in CHANNELS:
            from .io.files import _suggest

            raise InputError(
                f"'{name}' is not a summary channel{_suggest(name, CHANNELS)} (channels: {', '.join(CHANNELS)})",
                field="channel",
                value=name,
            )
        arr = {"min": self.summary_min, "max": self.summary_max, "final": self.summary_final}.get(stat)
        if arr is None:
            raise InputError(field="stat", value=stat, expected="'min', 'max' or 'final'")
        return arr[:, CHANNELS.index(name)]

    def history(self, i: int):
        """Member i's time history, every channel of a single run.

        Parameters
        ----------
        i : int
            The member.

        Returns
        -------
        flightdyn.results.TimeHistory

        Raises
        ------
        flightdyn.errors.InputError
            For a batch flown with ``summary_only=True``.
        """
        from .results import build_history

        if self.histories is None:
            raise InputError(
                field="summary_only", value=True, expected="a batch flown with summary_only=False to have histories"
            )
        m = self.members[i]
        ts, xs, us = self.histories[i]
        controls = {nm: us[:, j] for j, nm in enumerate(m.packed.control_names)}
        return build_history(m.aircraft, m.env, ts, xs[:, :13], controls, schedule=self.schedule)

    def result(self, i: int):
        """Member i as a single run's result.

        Parameters
        ----------
        i : int
            The member.

        Returns
        -------
        flightdyn.simulation.SimulationResult
            Its history, stop reason and time; the message names the reason and the time.
        """
        from .simulation import SimulationResult, _control_unit

        m = self.members[i]
        h = self.history(i)
        reason = self.stop_reason[i]
        msg = (
            f"reached the end of the run ({float(self.stop_time[i]):g} s)"
            if reason == "duration"
            else f"{reason.replace('_', ' ')} at t = {float(self.stop_time[i]):.3f} s"
        )
        ts, xs, _ = self.histories[i]
        ctrl_states = {nm: xs[:, 13 + k] for k, nm in enumerate(m.packed.controller_state_names)}
        res = SimulationResult(
            history=h,
            stop_reason=reason,
            stop_time=float(h.t[-1]),
            message=msg,
            aircraft=m.aircraft.name,
            initial_controls=dict(m.base),
            initial_controls_units={k: _control_unit(m.aircraft.controls.get(k), k) for k in m.base},
            controller_states=ctrl_states,
            compiled=True,
            start=m.start,
        )
        res.turbulence = m.env.turbulence
        return res

    def to_dataset(self, coords: Mapping[str, np.ndarray] | None = None):
        """The summaries as a dataset over ``member``.

        Parameters
        ----------
        coords : mapping of str to ndarray, optional
            Per-member coordinates to add (the parameters that vary).

        Returns
        -------
        xarray.Dataset
            The stop code and time, and every summary channel's min, max and final value
            (SI, ``V_final`` ...).
        """
        import xarray as xr

        data = {
            "stop_code": (
                "member",
                self.stop_code.astype(np.int64),
                {"long_name": "stop code: " + ", ".join(f"{k} {v}" for k, v in STOP_REASONS.items())},
            ),
            "stop_time": ("member", self.stop_time, {"units": "s"}),
        }
        for k, name in enumerate(CHANNELS):
            for stat, arr in (("min", self.summary_min), ("max", self.summary_max), ("final", self.summary_final)):
                data[f"{name}_{stat}"] = ("member", arr[:, k], {"units": CHANNEL_UNITS[name]})
        c = {"member": np.arange(self.n)}
        for key, val in (coords or {}).items():
            c[key] = ("member", np.asarray(val))
        return xr.Dataset(data, coords=c)


def _as_members(members, shared_n=None) -> list[dict]:
    if isinstance(members, (int, np.integer)) and not isinstance(members, bool):
        if members < 1:
            raise InputError(field="members", value=int(members), expected="at least one member")
        return [{} for _ in range(int(members))]
    if not isinstance(members, Sequence) or isinstance(members, (str, bytes)) or not members:
        raise InputError(
            field="members",
            value=type(members).__name__,
            expected="a non-empty list of member settings (mappings of "
            + ", ".join(MEMBER_KEYS)
            + "), or a number of identical members",
        )
    out = []
    for i, m in enumerate(members):
        if not isinstance(m, Mapping):
            raise InputError(
                field=f"members[{i}]", value=type(m).__name__, expected="a mapping of " + ", ".join(MEMBER_KEYS)
            )
        for k in m:
            if k not in MEMBER_KEYS:
                from .io.files import _suggest

                hint = (
                    " (it is shared by every member of a batch: give it to simulate_batch)"
                    if k in SHARED_KEYS
                    else _suggest(str(k), MEMBER_KEYS)
                )
                raise InputError(
                    f"members[{i}]: '{k}' is not a per-member setting{hint}; per-member settings: "
                    + ", ".join(MEMBER_KEYS),
                    field=f"members[{i}].{k}",
                    value=k,
                )
        out.append(dict(m))
    return out


def simulate_batch(
    aircraft,
    members,
    *,
    duration: float | None = None,
    dt: float = 0.01,
    x0=None,
    trim: Mapping | None = None,
    controls: Mapping | None = None,
    inputs: Mapping | None = None,
    env=None,
    stop=None,
    record_every: int = 1,
    output_rate: float | None = None,
    config=None,
    controllers: Sequence = (),
    inertia_rates: bool = True,
    summary_only: bool = False,
    threads: int | None = None,
    check_steps: bool = True,
    on_error: str = "raise",
) -> BatchResult:
    """Fly the members of a batch at once (see the module docstring).

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
        The aircraft every member flies unless it names its own.
    members : list of dict or int
        A list of mappings, one per member, each with any of :data:`MEMBER_KEYS`
        (``aircraft``, ``x0``, ``trim``, ``controls``, ``env``, ``controllers``, ``stop``)
        that replace the shared value for that member; or a number of identical members.
    duration : float, optional
        [s]; :data:`flightdyn.simulation.DEFAULT_DURATION` by default.
    dt : float, optional
        The RK4 step [s].
    x0, trim, controls : optional
        The start, as :func:`flightdyn.simulation.simulate` takes it.
    inputs : mapping, optional
        The input signals (shared by every member).
    env : flightdyn.dynamics.Environment, optional
    stop : flightdyn.simulation.StopCriteria, optional
    record_every : int, optional
    output_rate : float, optional
        [Hz].
    config : optional
        The configuration schedule (shared).
    controllers : sequence, optional
    inertia_rates : bool, optional
        As :func:`flightdyn.simulation.simulate` takes them.  All of these are shared by the
        members; a member's own setting (:data:`MEMBER_KEYS`) replaces the shared one.
    summary_only : bool, optional
        Keep no histories: the stop reason and time, the final state and the summary
        channels only (the memory of a member is then its packed model and a few hundred
        bytes).
    threads : int or None, optional
        Threads of the parallel kernel (None: numba's default, one per core; 1: one thread,
        for a worker process of a cluster).
    check_steps : bool, optional
        Refuse a step beyond RK4's stability limit for each member (as ``simulate`` does).
    on_error : {'raise', 'skip'}, optional
        ``'raise'``: a member that cannot be flown (no trim, a bad start) is an error naming
        the member; ``'skip'``: it is recorded as failed (stop code -1, reason ``'failed'``,
        NaN values, its message in ``BatchResult.errors``) and the others fly.

    Returns
    -------
    BatchResult

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.batch import simulate_batch
    >>> ac = fd.load_aircraft("navion")
    >>> b = simulate_batch(ac, [{"trim": {"speed": v, "altitude": 1000.0}} for v in (50.0, 55.0, 60.0)],
    ...                    duration=2.0)
    >>> b.stop_reason
    ['duration', 'duration', 'duration']
    >>> [round(float(v), 1) for v in b.channel("V", "final")]
    [50.0, 55.0, 60.0]
    """
    from .configuration import as_schedule
    from .dynamics import Environment
    from .engine.batch import rk4_batch, stack, structure
    from .engine.lanes import capable, rk4_lanes
    from .inputs import as_signal
    from .simulation import DEFAULT_DURATION, StopCriteria, steps_for

    t_start = time.perf_counter()
    duration = DEFAULT_DURATION if duration is None else float(duration)
    if not (duration > 0 and 0 < dt <= duration):
        raise InputError(f"need duration > 0 and 0 < dt <= duration (got duration={duration} s, dt={dt} s)")
    if on_error not in ("raise", "skip"):
        raise InputError(field="on_error", value=on_error, expected="'raise' or 'skip'")
    if threads is not None and not (isinstance(threads, (int, np.integer)) and threads >= 1):
        raise InputError(field="threads", value=threads, expected="a whole number of threads, 1 or more")
    specs = getattr(aircraft, "configuration", {}) or {}
    schedule = as_schedule(config, specs)
    members = _as_members(members)
    signals = {nm: as_signal(s) for nm, s in (inputs or {}).items()}
    if any(s.state_dependent for s in signals.values()):
        raise InputError(
            field="inputs",
            value=[k for k, s in signals.items() if s.state_dependent],
            expected="open-loop input signals in a batch (an input given as a Python function of the "
            "state runs in Python: fly it with flightdyn.simulate)",
        )
    if output_rate is not None:
        if not (np.isfinite(output_rate) and output_rate > 0):
            raise InputError(field="output_rate", value=output_rate, expected="a positive rate [Hz]")
        record_every = max(1, int(round(1.0 / (output_rate * dt))))
    n, dt = steps_for(duration, dt)
    every = max(1, int(record_every))
    shared = {
        "aircraft": aircraft,
        "x0": x0,
        "trim": trim,
        "controls": controls,
        "env": Environment() if env is None else env,
        "controllers": controllers,
        "stop": StopCriteria() if stop is None else stop,
    }
    from .errors import FlightdynError

    N = len(members)
    code = np.full(N, -1, np.int64)
    tend = np.full(N, np.nan)
    steps = np.zeros(N, np.int64)
    xend = np.full((N, 13), np.nan)
    uend: list = [None] * N
    smin = np.full((N, len(CHANNELS)), np.nan)
    smax = np.full_like(smin, np.nan)
    send = np.full_like(smin, np.nan)
    hists: list | None = None if summary_only else [None] * N
    kept: list = [None] * N if not summary_only else []
    starts: list = [None] * N
    flown: list = [None] * N  # each member's aircraft, for the large-alpha check
    errors: dict[int, str] = {}
    keys: set = set()
    total_bytes = 0
    kernel_seconds = 0.0
    # summaries only: prepared and flown in blocks, so that the memory stays bounded
    block = BLOCK if summary_only else max(1, N)
    import numba

    old_threads = numba.get_num_threads()
    try:
        if threads is not None:
            numba.set_num_threads(min(int(threads), numba.config.NUMBA_NUM_THREADS))
        packs: dict = {}
        for b0 in range(0, N, block):
            prepared: dict[int, Member] = {}
            for i in range(b0, min(N, b0 + block)):
                m = members[i]
                kw = {**shared, **m}
                if "x0" in m and "trim" not in m:
                    kw["trim"] = None
                if "trim" in m and "x0" not in m:
                    kw["x0"] = None
                try:
                    prepared[i] = _prepare(
                        kw["aircraft"],
                        duration=duration,
                        dt=dt,
                        x0=kw["x0"],
                        trim=kw["trim"],
                        controls=kw["controls"],
                        signals=signals,
                        env=kw["env"],
                        stop=kw["stop"],
                        schedule=schedule,
                        controllers=kw["controllers"],
                        inertia_rates=inertia_rates,
                        check_steps=check_steps,
                        n=n,
                        packs=packs,
                    )
                except FlightdynError as exc:
                    if on_error == "skip":
                        errors[i] = str(exc)
                        continue
                    if N == 1:
                        raise
                    exc.args = (f"member {i}: {exc}",) + exc.args[1:]  # which member, same error
                    raise
                starts[i] = prepared[i].start
                flown[i] = kw["aircraft"]
                if not summary_only:
                    kept[i] = prepared[i]
            # group the members by structure; each group is one kernel call
            groups: dict = {}
            for i, p in prepared.items():
                key = (structure(p.packed.M), p.packed.control_names, p.x0.shape[0])
                groups.setdefault(key, []).append(i)
            keys.update(groups)
            for (_, names, nx), idx in groups.items():
                slots, nbytes = stack([prepared[i].packed.M for i in idx])
                nu = len(names)
                G = len(idx)
                SIG, mode, chunk = signal_grid(names, signals, n, dt, every)
                X0 = np.ascontiguousarray(np.stack([prepared[i].x0 for i in idx]))
                BASE = np.ascontiguousarray(
                    np.array([[float(prepared[i].base.get(c, 0.0)) for c in names] for i in idx]).reshape(G, nu)
                )
                lims = np.stack([prepared[i].limits for i in idx])
                LIM = np.ascontiguousarray(lims[:1] if np.all(lims == lims[:1]) else lims)
                R = n // every + 2
                if summary_only:
                    TS, XS, US = np.zeros((1, 1)), np.zeros((1, 1, nx)), np.zeros((1, 1, nu))
                else:
                    TS, XS, US = np.zeros((G, R)), np.zeros((G, R, nx)), np.zeros((G, R, nu))
                NREC = np.zeros(G, np.int64)
                CODE = np.zeros(G, np.int64)
                STEPS = np.zeros(G, np.int64)
                TEND = np.zeros(G)
                XEND = np.zeros((G, nx))
                UEND = np.zeros((G, nu))
                SMIN = np.zeros((G, len(CHANNELS)))
                SMAX = np.zeros_like(SMIN)
                SEND = np.zeros_like(SMIN)
                kernel = rk4_lanes if capable(slots, nx, nu) else rk4_batch
                tk = time.perf_counter()
                results = (TS, XS, US, NREC, CODE, STEPS, TEND, XEND, UEND, SMIN, SMAX, SEND)  # engine.batch.RESULTS
                kernel(
                    X0,
                    BASE,
                    SIG,
                    mode,
                    float(dt),
                    int(n),
                    int(chunk),
                    int(every),
                    tuple(slots),
                    LIM,
                    not summary_only,
                    results,
                )
                kernel_seconds += time.perf_counter() - tk
                total_bytes += (
                    nbytes
                    + X0.nbytes
                    + BASE.nbytes
                    + LIM.nbytes
                    + TS.nbytes
                    + XS.nbytes
                    + US.nbytes
                    + XEND.nbytes
                    + UEND.nbytes
                    + 3 * SMIN.nbytes
                    + 3 * NREC.nbytes
                    + TEND.nbytes
                )
                for g, i in enumerate(idx):
                    code[i], tend[i], steps[i] = CODE[g], TEND[g], STEPS[g]
                    xend[i] = XEND[g, :13]
                    uend[i] = dict(zip(names, UEND[g].tolist()))
                    smin[i], smax[i], send[i] = SMIN[g], SMAX[g], SEND[g]
                    if hists is not None:
                        r = int(NREC[g])
                        hists[i] = (TS[g, :r], XS[g, :r], US[g, :r])
    finally:
        if numba.get_num_threads() != old_threads:
            numba.set_num_threads(old_threads)
    from .aero.checks import batch_large_alpha_warnings

    ia = CHANNELS.index("alpha")
    for text in batch_large_alpha_warnings(flown, np.fmax(np.abs(smin[:, ia]), np.abs(smax[:, ia]))):
        warnings.warn(text, UserWarning, stacklevel=2)  # in flight: a warning, as a single run's
    return BatchResult(
        members=kept,
        stop_code=code,
        stop_time=tend,
        steps=steps,
        final_state=xend,
        final_controls=uend,
        summary_min=smin,
        summary_max=smax,
        summary_final=send,
        schedule=schedule,
        histories=hists,
        seconds=time.perf_counter() - t_start,
        groups=len(keys),
        bytes_per_member=total_bytes / max(1, N - len(errors)),
        starts=starts,
        errors=errors,
        kernel_seconds=kernel_seconds,
    )


__all__ = ["simulate_batch", "BatchResult", "CHANNELS", "MEMBER_KEYS", "SHARED_KEYS"]
