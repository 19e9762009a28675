"""Fly an aircraft in real time: the compiled right-hand side with the ground reactions
(:mod:`flightdyn.engine.ground`) stepped in frames of a few RK4 steps, paced against the
wall clock (:mod:`.pacing`), the pilot's input read once a frame (:mod:`.pilot`) and added
to the scenario's programmed inputs, the state streamed to FlightGear (:mod:`.flightgear`).

The outcome of a flight: ``duration`` (the run ended in the air or taxiing), ``landed``
(after a touchdown within the limits the airplane rolled to a stop, or was still rolling out
when the run ended), ``crashed`` (a structure contact such as a wing tip or the tail, a gear
leg compressed beyond its travel, a touchdown sinking faster than the limit descent
velocity or outside the attitude limits, or the structural load factor exceeded on the
ground), ``load_factor``, ``diverged``, ``non_finite``, ``altitude_max`` (as
:func:`flightdyn.simulate` says them) or ``interrupted`` (Ctrl-C, or the pilot's quit key).

The limit descent velocity of a touchdown is that of the landing-load rule for light
airplanes, 14 CFR 23.473(d): V = 4.4 (W/S)^(1/4) ft/s with W/S in lb/ft^2, not less than
7 and not more than 10 ft/s.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np

from ..aero.base import aero_member
from ..engine import ground as G
from ..engine import layout as L
from ..errors import InputError
from .gear import Gear, estimate_gear
from .geo import Origin
from .pacing import Pacer
from .pilot import PilotCommand, to_controls

#: touchdown attitude limits: bank [rad], pitch below and above [rad]
TOUCHDOWN_BANK = math.radians(10.0)
TOUCHDOWN_PITCH = (math.radians(-5.0), math.radians(20.0))
#: speed under which a landed airplane has stopped [m/s]
STOPPED_SPEED = 0.5
#: how long it must stay under that speed [s]
STOPPED_TIME = 1.0
#: friction speed of the tyre model [m/s] (engine/ground.py)
FRICTION_SPEED = 0.2


def limit_sink_rate(aircraft) -> float:
    """The limit descent velocity of a touchdown, 14 CFR 23.473(d).

    V = 4.4 (W/S)^(1/4) ft/s with W/S in lb/ft^2, not less than 7 and not more than 10 ft/s.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft

    Returns
    -------
    float
        [m/s].

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.realtime.fly import limit_sink_rate
    >>> round(limit_sink_rate(fd.load_aircraft("navion")) / 0.3048, 2)        # ft/s: 2948 lb on 184 ft^2
    8.8
    """
    W = float(aircraft.mass.state(0.0).mass) * 9.80665 / 4.4482216152605  # lbf
    S = aircraft.reference.area / 0.3048**2  # ft^2
    v = min(max(4.4 * (W / S) ** 0.25, 7.0), 10.0)
    return v * 0.3048


@dataclass
class FlyResult:
    """A real-time flight and its outcome.

    Parameters
    ----------
    history : flightdyn.results.TimeHistory
        SI channels plus latitude and longitude in degrees.
    outcome : str
        ``'duration'``, ``'landed'``, ``'crashed'``, ``'load_factor'``, ``'diverged'``,
        ``'non_finite'``, ``'altitude_max'`` or ``'interrupted'`` (module docstring).
    message : str
        Why, in words.
    aircraft : str
        Its name.
    touchdowns : list, optional
        Each touchdown: time, sink rate, attitude, judged within the limits or not.
    pacing : dict, optional
        What the pacer counted (frames, late frames, the real-time ratio).
    flightgear : dict or None, optional
        What was sent to FlightGear.
    controls_input : dict or None, optional
        The source of the pilot's controls.
    pilot : str, optional
        The pilot device.
    notices : list, optional
        Messages of the run.
    start : dict, optional
        The start.
    origin : dict, optional
        The geodetic origin of the flat earth.
    gear : str, optional
        Where the landing gear comes from.
    wall_time, sim_time : float, optional
        The loop's wall-clock and simulated time [s].
    """

    history: object
    outcome: str
    message: str
    aircraft: str
    touchdowns: list = field(default_factory=list)
    pacing: dict = field(default_factory=dict)
    flightgear: dict | None = None
    controls_input: dict | None = None
    pilot: str = "none"
    notices: list = field(default_factory=list)
    start: dict = field(default_factory=dict)
    origin: dict = field(default_factory=dict)
    gear: str = ""
    wall_time: float = 0.0
    sim_time: float = 0.0

    def summary(self) -> dict:
        """The flight as JSON writes it (``flightdyn fly --json``): the outcome, the counts,
        ``final`` and ``extremes`` by the unit rule (``theta_deg``, ...)."""
        from ..results import output_value

        h = self.history
        final = {}
        for k, v in h.channels.items():
            key, val, _ = output_value(k, float(v[-1]), h.units.get(k, ""))
            final[key] = val
        extremes = {}
        for k in ("altitude", "V", "nz", "alpha", "phi", "theta"):
            key, lo, unit = output_value(k, float(np.min(h.channels[k])), h.units.get(k, ""))
            _, hi, _ = output_value(k, float(np.max(h.channels[k])), h.units.get(k, ""))
            extremes[key] = {"min": lo, "max": hi, "unit": unit}
        return {
            "aircraft": self.aircraft,
            "outcome": self.outcome,
            "stop_reason": self.outcome,
            "message": self.message,
            "sim_time": self.sim_time,
            "wall_time": self.wall_time,
            "samples": len(h.t),
            "touchdowns": self.touchdowns,
            "pacing": self.pacing,
            "flightgear": self.flightgear,
            "controls_input": self.controls_input,
            "pilot": self.pilot,
            "notices": self.notices,
            "start": self.start,
            "origin": self.origin,
            "gear": self.gear,
            "final": final,
            "extremes": extremes,
        }

    def to_dict(self) -> dict:
        """The same as :meth:`summary`."""
        return self.summary()


def runway_state(aircraft, gear: Gear, ground_altitude: float) -> np.ndarray:
    """The state at rest on the runway, heading along it (north of the flight's frame).

    The wheels are pressed in by the static load (the weight shared as the springs'
    stiffness and the moment balance share it: solved for the cg height and the pitch).

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    gear : flightdyn.realtime.gear.Gear
        Its landing gear.
    ground_altitude : float
        The runway's altitude [m].

    Returns
    -------
    ndarray
        (13,) the state.

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.realtime.fly import runway_state
    >>> from flightdyn.realtime.gear import estimate_gear
    >>> ac = fd.load_aircraft("navion")
    >>> x = runway_state(ac, estimate_gear(ac), 100.0)
    >>> bool(-x[2] > 100.0), float(x[3])                  # cg above the runway, at rest
    (True, 0.0)
    """
    from ..dynamics import initial_state

    ms = aircraft.mass.state(0.0)
    m, cg = float(ms.mass), np.asarray(ms.cg, float)
    wheels = gear.wheels
    k = np.array([c.stiffness for c in wheels])
    xr = np.array([c.position[0] - cg[0] for c in wheels])
    zr = np.array([c.position[2] - cg[2] for c in wheels])
    W = m * 9.80665
    # small pitch th, cg height h above the ground: wheel i is pressed in by
    # d_i = zr_i - h - xr_i th  (zr, xr: its depth below and distance ahead of the cg);
    # sum k (zr - h + xr th) = W ; sum k xr (zr - h + xr th) = 0
    A = np.array([[k.sum(), (k * xr).sum()], [(k * xr).sum(), (k * xr * xr).sum()]])
    b = np.array([(k * zr).sum() - W, (k * xr * zr).sum()])
    try:
        h, th = np.linalg.solve(A, b)
    except np.linalg.LinAlgError:
        h, th = float(np.max(zr)), 0.0
    # then exactly (the rotated geometry), Newton from the small-angle solution

    def residual(v):
        hh, tt = v
        dz = zr * math.cos(tt) - xr * math.sin(tt) - hh
        d = np.maximum(dz, 0.0)
        arm = xr * math.cos(tt) + zr * math.sin(tt)  # horizontal distance ahead of the cg
        return [(k * d).sum() - W, (k * d * arm).sum()]

    from scipy.optimize import fsolve

    sol, _, ok, _ = fsolve(residual, [h, th], full_output=True, xtol=1e-13)
    if ok == 1 or abs(residual(sol)[0]) < 1e-9 * W:
        h, th = sol
    return initial_state(altitude=ground_altitude + float(h), theta=float(th))


class Recorder:
    """The frames of a flight: states, controls, outputs and contacts, joined at the end."""

    def __init__(self):
        self.t, self.x, self.u, self.o, self.g = [], [], [], [], []

    def add(self, t, x, u, o, g):
        """Add a frame's times, states, controls, outputs and contacts."""
        self.t.append(t)
        self.x.append(x)
        self.u.append(u)
        self.o.append(o)
        self.g.append(g)

    def arrays(self):
        """The frames joined: ``(t, x, u, outputs, contacts)``."""
        return (
            np.concatenate(self.t),
            np.concatenate(self.x),
            np.concatenate(self.u),
            np.concatenate(self.o),
            np.concatenate(self.g),
        )


def fly(
    aircraft,
    *,
    x0=None,
    controls: Mapping[str, float] | None = None,
    trim: Mapping | None = None,
    runway: bool = False,
    throttle: float | None = None,
    inputs: Mapping | None = None,
    env=None,
    duration: float = 60.0,
    dt: float = 0.01,
    frame: float = 0.02,
    time_scale: float = 1.0,
    realtime: bool = True,
    origin: Origin = Origin(0.0, 0.0),
    gear: Gear | None = None,
    pilot=None,
    sender=None,
    fdm_rate: float = 60.0,
    panel: Callable | None = None,
    clock: Callable[[], float] = time.perf_counter,
    sleep: Callable[[float], None] = time.sleep,
    step_hook: Callable[[], None] | None = None,
    stop_when_stopped: bool = True,
    notices: list | None = None,
) -> FlyResult:
    """Fly an aircraft in real time, with its landing gear, for ``duration`` s of simulated time.

    The outcomes are those of the module docstring; the ground is at ``origin.elevation``.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    x0 : array_like, optional
        (13,) initial state, with ``controls``.
    controls : mapping of str to float, optional
        The start's controls (with ``x0``), or controls held in the trim.
    trim : mapping, optional
        A trim start (as :func:`flightdyn.simulation.simulate`); the default start by default.
    runway : bool, optional
        Start at rest on the runway at the origin, ``throttle`` set, neutral surfaces.
    throttle : float, optional
        The runway start's throttle.
    inputs : mapping, optional
        The scenario's programmed inputs (signals of time added to the start's controls).
    env : flightdyn.dynamics.Environment, optional
    duration : float, optional
        Simulated time [s].
    dt : float, optional
        RK4 step [s].
    frame : float, optional
        The frame [s]: a few steps, paced against the wall clock; the pilot is read once a frame.
    time_scale : float, optional
        > 1 runs faster than real time.
    realtime : bool, optional
        False runs as fast as it can (tests, batch runs).
    origin : flightdyn.realtime.geo.Origin, optional
        The geodetic origin and ground elevation.
    gear : flightdyn.realtime.gear.Gear, optional
        The landing gear; the tricycle estimate by default.
    pilot : object, optional
        A device of :mod:`flightdyn.realtime.pilot` (its commands add to the inputs).
    sender : flightdyn.realtime.flightgear.FlightGearSender, optional
        Streams the state to FlightGear.
    fdm_rate : float, optional
        Packets per second to FlightGear [Hz].
    panel : callable, optional
        ``panel(state)``, called at about 5 Hz with what the panel shows.
    clock : callable, optional
        The wall clock of the pacer (a simulated clock in tests).
    sleep : callable, optional
        The pacer's sleep.
    step_hook : callable, optional
        Called after every frame's computation.
    stop_when_stopped : bool, optional
        End the run once a landed airplane has stopped.
    notices : list, optional
        Messages of the run are appended here.

    Returns
    -------
    FlyResult

    Raises
    ------
    flightdyn.errors.InputError
        For a bad duration, step, frame or time scale, a start below the ground, a model
        that does not compile, inputs that depend on the state.

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.realtime.fly import fly
    >>> res = fly(fd.load_aircraft("navion"), duration=2.0, realtime=False)
    >>> res.outcome, round(res.sim_time, 2)
    ('duration', 2.0)
    """
    from ..dynamics import Environment, normalize_state
    from ..engine.pack import NotCompilable, pack_aircraft
    from ..engine.run import open_loop
    from ..inputs import as_signal
    from ..simulation import StopCriteria, trim_condition

    notices = [] if notices is None else notices
    env = env or Environment()
    if not (duration > 0 and 0 < dt <= frame <= duration + 1e-12):
        raise InputError(
            f"need duration > 0 and 0 < dt <= frame <= duration (got duration={duration} s, dt={dt} s, frame={frame} s)"
        )
    if not (time_scale > 0 and math.isfinite(time_scale)):
        raise InputError(file="argument", field="--time-scale", value=time_scale, expected="a positive factor")
    gear = gear or estimate_gear(aircraft)
    hg = float(origin.elevation)
    start: dict
    if runway:
        x0 = runway_state(aircraft, gear, hg)
        base = aircraft.neutral_controls()
        if "throttle" in base:
            base["throttle"] = 0.0 if throttle is None else float(throttle)
        base.update(controls or {})
        start = {"kind": "runway", "altitude": float(-x0[2])}
    elif x0 is None:
        from ..analysis.trim import solved_controls
        from ..analysis.trim import trim as do_trim

        tc = trim_condition(aircraft, {} if trim is None else trim, env=env)
        if tc["altitude"] < hg + gear.height(aircraft.mass.state(0.0).cg):
            raise InputError(
                field="trim.altitude",
                value=tc["altitude"],
                expected=f"a start above the ground at {hg:g} m (or a runway start)",
            )
        held = {k: v for k, v in (controls or {}).items() if k not in solved_controls(aircraft)}
        extra = {k: tc[k] for k in ("gamma", "bank", "sideslip") if tc.get(k) is not None}
        tr = do_trim(aircraft, tc["speed"], tc["altitude"], env=env, controls=held, **extra)
        x0 = tr.state.copy()
        base = dict(tr.controls)
        base.update(controls or {})
        start = {"kind": f"{tr.condition} trim", **{k: v for k, v in tc.items() if k != "basis"}}
    else:
        base = aircraft.neutral_controls()
        base.update(controls or {})
        start = {"kind": "initial state"}
    x0 = normalize_state(np.asarray(x0, float))
    if pilot is not None and hasattr(pilot, "base_throttle"):
        pilot.base_throttle = base.get("throttle")  # the keyboard's throttle starts at the start's
    try:
        packed = pack_aircraft(aircraft, env, times=np.zeros(1))
    except NotCompilable as exc:
        raise InputError(f"flightdyn fly runs on the compiled engine only: {exc}") from None
    names = packed.control_names
    nu = len(names)
    signals = {n: as_signal(s) for n, s in (inputs or {}).items()}
    for n in signals:
        if n not in aircraft.controls:
            raise InputError(field=f"inputs.{n}", value=n, expected=f"a control of {aircraft.name}: {', '.join(names)}")
    if any(s.state_dependent for s in signals.values()):
        raise InputError(
            field="inputs",
            value="a function of the state",
            expected="inputs as signals of time (the real-time loop is compiled)",
        )
    stop = StopCriteria()
    limits = np.array(
        [-1e9, aircraft.limits.nz_min, aircraft.limits.nz_max, stop.speed_max, stop.rate_max, stop.altitude_max],
        dtype=float,
    )
    GP = gear.pack()
    GE = np.array([hg, FRICTION_SPEED])
    GU = np.zeros(G.NGU)
    wheel_idx = [i for i, c in enumerate(gear.contacts) if c.kind == "wheel"]
    nsteps = max(1, int(round(frame / dt)))
    frame = nsteps * dt
    n_total = int(round(duration / dt))
    pacer = Pacer(frame, time_scale, clock=clock, sleep=sleep)
    rec = Recorder()
    x = np.r_[x0, packed.x_c0]
    t_step = 0
    outcome, message = "duration", f"reached the end of the run ({duration:g} s)"
    sink_limit = limit_sink_rate(aircraft)
    on_ground = bool(np.any(_contacts(x, GP, GE, packed)[wheel_idx, 1] > 0)) if GP.shape[0] else False
    airborne_once = not on_ground
    touchdowns: list = []
    last_sink = 0.0
    landed_ok = False
    stopped_since = None
    fdm_every = max(1, int(round(1.0 / (fdm_rate * frame)))) if sender is not None else 0
    panel_every = max(1, int(round(0.2 / frame)))
    frame_no = 0
    cmd = PilotCommand()
    steer_max = gear.max_steer
    # warm up (the kernels load from the cache on their first call) before the clock starts
    U1 = np.ascontiguousarray(open_loop(names, base, signals, np.zeros((1, 3))))
    G.rk4_ground(
        x,
        U1,
        0.0,
        dt,
        1,
        packed.M,
        GP,
        GU,
        GE,
        limits,
        np.empty((1, x.shape[0])),
        np.empty((1, nu)),
        np.empty((1, L.NOUT)),
        np.empty((1, GP.shape[0], G.NGS)),
    )
    _outputs_at(x, U1[0, 0], packed, GP, GU, GE, np.zeros((1, L.NOUT)))
    if realtime:
        pacer.start()
    t_wall0 = clock()
    try:
        while t_step < n_total:
            k = min(nsteps, n_total - t_step)
            t0 = t_step * dt
            if pilot is not None:
                if hasattr(pilot, "t"):
                    pilot.t = t0
                if hasattr(pilot, "x"):
                    pilot.x = x[:13].copy()
                cmd = pilot.poll()
                if cmd.quit:
                    outcome, message = "interrupted", f"the pilot stopped the flight at t = {t0:.2f} s"
                    break
            delta, absolute = to_controls(cmd, aircraft)
            grid = t0 + np.arange(k)[:, None] * dt + np.array([0.0, 0.5 * dt, dt])[None, :]
            U = open_loop(names, base, signals, grid)
            for j, n in enumerate(names):
                if n in absolute:
                    U[:, :, j] = absolute[n] + (
                        signals[n].sample(grid) if n in signals and not signals[n].absolute else 0.0
                    )
                elif n in delta:
                    U[:, :, j] += delta[n]
            U = np.ascontiguousarray(U)
            GU[G.GU_STEER] = min(max(cmd.rudder + cmd.rudder_trim, -1.0), 1.0) * steer_max
            GU[G.GU_BRAKE_L], GU[G.GU_BRAKE_R] = cmd.brake_left, cmd.brake_right
            XS = np.empty((k, x.shape[0]))
            US = np.empty((k, nu))
            OS = np.empty((k, L.NOUT))
            GSS = np.empty((k, GP.shape[0], G.NGS))
            steps, code = G.rk4_ground(x, U, t0, dt, k, packed.M, GP, GU, GE, limits, XS, US, OS, GSS)
            ts = t0 + dt * np.arange(1, steps + 1)
            if t_step == 0:  # the start itself
                o0 = np.zeros((1, L.NOUT))
                rec.add(
                    np.array([0.0]),
                    x[None, :],
                    U[:1, 0, :],
                    _outputs_at(x, U[0, 0], packed, GP, GU, GE, o0),
                    _contacts(x, GP, GE, packed)[None],
                )
            rec.add(ts, XS[:steps], US[:steps], OS[:steps], GSS[:steps])
            x = XS[steps - 1].copy()
            t_step += steps
            # touchdowns and the landing
            for i in range(steps):
                wow = bool(np.any(GSS[i, wheel_idx, 1] > 0)) if wheel_idx else False
                v_ned = _v_ned(XS[i])
                if not wow:
                    last_sink = v_ned[2]
                    on_ground = False
                    if not airborne_once and _height_agl(XS[i], GP, GE, packed) > 0.05:
                        airborne_once = True  # a runway start has left the ground
                    continue
                if not on_ground and airborne_once:
                    from ..frames import quat_to_euler

                    phi, th, _ = (float(a) for a in quat_to_euler(XS[i, 9:13]))
                    td = {
                        "t": float(ts[i]),
                        "sink_rate": float(max(last_sink, v_ned[2])),
                        "bank_deg": math.degrees(phi),
                        "pitch_deg": math.degrees(th),
                        "ground_speed": float(math.hypot(v_ned[0], v_ned[1])),
                    }
                    ok = (
                        td["sink_rate"] <= sink_limit
                        and abs(phi) <= TOUCHDOWN_BANK
                        and TOUCHDOWN_PITCH[0] <= th <= TOUCHDOWN_PITCH[1]
                    )
                    td["within_limits"] = bool(ok)
                    touchdowns.append(td)
                    if not ok:
                        why = []
                        if td["sink_rate"] > sink_limit:
                            why.append(f"sink rate {td['sink_rate']:.2f} m/s above the limit {sink_limit:.2f} m/s")
                        if abs(phi) > TOUCHDOWN_BANK:
                            why.append(f"bank {math.degrees(phi):.1f} deg beyond {math.degrees(TOUCHDOWN_BANK):g} deg")
                        if not TOUCHDOWN_PITCH[0] <= th <= TOUCHDOWN_PITCH[1]:
                            why.append(
                                f"pitch {math.degrees(th):.1f} deg outside "
                                f"{math.degrees(TOUCHDOWN_PITCH[0]):g}..{math.degrees(TOUCHDOWN_PITCH[1]):g} deg"
                            )
                        outcome, message = "crashed", f"touched down at t = {ts[i]:.2f} s with " + ", ".join(why)
                        code = -1
                        break
                    landed_ok = True
                on_ground = True
            if code == -1:
                break
            if code:
                outcome, message = _stop_outcome(
                    code, x, OS[steps - 1], ts[-1], on_ground, aircraft, gear, GSS[steps - 1]
                )
                break
            if landed_ok and on_ground and stop_when_stopped:
                if float(np.linalg.norm(x[3:6])) < STOPPED_SPEED:
                    if stopped_since is None:
                        stopped_since = float(ts[-1])
                    elif ts[-1] - stopped_since >= STOPPED_TIME:
                        outcome, message = "landed", f"landed and stopped at t = {stopped_since:.2f} s"
                        break
                else:
                    stopped_since = None
            frame_no += 1
            if step_hook is not None:
                step_hook()
            if sender is not None and frame_no % fdm_every == 0:
                sender.send(
                    _packet(
                        origin,
                        x,
                        OS[steps - 1],
                        US[steps - 1],
                        names,
                        aircraft,
                        hg,
                        GSS[steps - 1],
                        wheel_idx,
                        GU[G.GU_STEER] / steer_max if steer_max else 0.0,
                        packed,
                    )
                )
            if panel is not None and frame_no % panel_every == 0:
                nz = float(OS[steps - 1, L.OUT_NZ])
                warn = []
                if nz > 0.9 * aircraft.limits.nz_max or nz < 0.9 * aircraft.limits.nz_min:
                    warn.append(f"overload: nz {nz:.2f}")
                if on_ground:
                    warn.append("ground contact")
                panel(
                    {
                        "t": float(ts[-1]),
                        "V": float(OS[steps - 1, L.OUT_V]),
                        "altitude": float(-x[2]),
                        "agl": float(-x[2] - hg),
                        "x": x,
                        "alpha": float(OS[steps - 1, L.OUT_ALPHA]),
                        "nz": nz,
                        "controls": dict(zip(names, US[steps - 1])),
                        "warnings": warn,
                        "late": pacer.stats.late,
                        "dropped": getattr(pilot, "dropped", 0),
                        "pilot": getattr(pilot, "name", "none"),
                    }
                )
            if realtime:
                pacer.wait(t_step * dt)
    except KeyboardInterrupt:
        outcome, message = "interrupted", f"stopped by Ctrl-C at t = {t_step * dt:.2f} s"
    t_wall1 = clock()
    if outcome == "duration" and landed_ok and on_ground:
        outcome, message = "landed", f"landed; still rolling out at the end of the run ({t_step * dt:.2f} s)"
    ts, xs, us, os_, gs = rec.arrays()
    hist = _history(aircraft, origin, ts, xs, us, os_, gs, names, gear)
    res = FlyResult(
        history=hist,
        outcome=outcome,
        message=message,
        aircraft=aircraft.name,
        touchdowns=touchdowns,
        pacing=pacer.stats.to_dict() if realtime else {"realtime": False},
        flightgear=sender.stats() if sender is not None and hasattr(sender, "stats") else None,
        controls_input=pilot.stats() if pilot is not None and hasattr(pilot, "stats") else None,
        pilot=getattr(pilot, "name", "none") if pilot is not None else "none",
        notices=list(notices),
        start=start,
        origin={
            "latitude_deg": math.degrees(origin.lat),
            "longitude_deg": math.degrees(origin.lon),
            "heading_deg": math.degrees(origin.heading),
            "elevation": hg,
            "name": origin.name,
        },
        gear=gear.source,
        wall_time=float(t_wall1 - t_wall0),
        sim_time=float(ts[-1]),
    )
    return res


def _contacts(x, GP, GE, packed):
    """Contact records (compression, normal force) at the state x."""
    GS = np.zeros((GP.shape[0], G.NGS))
    if GP.shape[0] == 0:
        return GS
    ms = np.zeros(L.NMS)
    _mass_state(packed, ms)
    G.ground_forces(np.ascontiguousarray(x[:13]), GP, np.zeros(G.NGU), GE, ms, np.zeros(3), np.zeros(3), GS)
    return GS


def _mass_state(packed, ms):
    from ..engine.models import mass_state

    M = packed.M
    ncfg = int(M[10][L.CFG_N])
    mass_state(M[2], M[3], M[7], M[8], M[9], 0.0, np.zeros(ncfg), np.zeros(ncfg), ms)


def _outputs_at(x, u, packed, GP, GU, GE, out):
    from ..engine.core import NW, scratch

    S = scratch()
    xd = np.zeros(x.shape[0])
    uo = np.zeros(len(u))
    ncfg = int(packed.M[10][L.CFG_N])
    G.rhs_ground(
        0.0,
        np.ascontiguousarray(x),
        np.ascontiguousarray(u, dtype=float),
        np.zeros(ncfg),
        np.zeros(ncfg),
        packed.M,
        np.zeros(NW),
        S,
        out[0],
        uo,
        xd,
        GP,
        GU,
        GE,
        np.zeros(3),
        np.zeros(3),
        np.zeros((GP.shape[0], G.NGS)),
    )
    return out


def _v_ned(x):
    from ..frames import quat_to_dcm

    return quat_to_dcm(x[9:13]).T @ x[3:6]


def _height_agl(x, GP, GE, packed):
    """Height of the lowest wheel above the ground [m]."""
    from ..frames import quat_to_dcm

    ms = np.zeros(L.NMS)
    _mass_state(packed, ms)
    C = quat_to_dcm(x[9:13])
    cg = ms[L.MS_CG : L.MS_CG + 3]
    z = [x[2] + (C.T @ (GP[k, 0:3] - cg))[2] for k in range(GP.shape[0]) if GP[k, G.GP_KIND] == G.WHEEL]
    return -(max(z) + GE[G.GE_H]) if z else float("inf")


def _stop_outcome(code, x, out, t, on_ground, aircraft, gear, GS):
    from ..engine.run import STOP_REASONS

    if code == G.STOP_STRUCTURE:
        hit = [c.name for c, g in zip(gear.contacts, GS) if c.kind == "structure" and g[1] > 0]
        return "crashed", f"the {', '.join(hit) or 'structure'} struck the ground at t = {t:.2f} s"
    if code == G.STOP_GEAR:
        hit = [c.name for c, g in zip(gear.contacts, GS) if c.kind == "wheel" and g[0] > c.max_compression]
        return (
            "crashed",
            f"the {', '.join(hit) or 'gear'} compressed beyond its travel at t = {t:.2f} s (gear collapse)",
        )
    if code in (2, 3):
        nz = float(out[L.OUT_NZ])
        lim = aircraft.limits.nz_max if code == 2 else aircraft.limits.nz_min
        if on_ground:
            return "crashed", f"load factor {nz:.2f} beyond the structural limit {lim:g} on the ground at t = {t:.2f} s"
        return "load_factor", f"load factor {nz:.2f} exceeded the structural limit {lim:g} at t = {t:.2f} s"
    reason = STOP_REASONS.get(code, "diverged")
    return reason, f"{reason.replace('_', ' ')} at t = {t:.2f} s"


def _packet(origin, x, out, u, names, aircraft, hg, GS, wheel_idx, steer, packed):
    from ..atmosphere import calibrated_airspeed
    from .flightgear import fdm_values

    ctl = dict(zip(names, u))
    o = {
        "V": out[L.OUT_V],
        "alpha": out[L.OUT_ALPHA],
        "beta": out[L.OUT_BETA],
        "nx": out[L.OUT_NX],
        "ny": out[L.OUT_NY],
        "nz": out[L.OUT_NZ],
        "u_air": out[L.OUT_UAIR],
        "v_air": out[L.OUT_UAIR + 1],
        "w_air": out[L.OUT_UAIR + 2],
        "CAS": float(calibrated_airspeed(out[L.OUT_V], -x[2])),
    }
    wow = [int(GS[i, 1] > 0) for i in wheel_idx[:3]]
    comp = [float(GS[i, 0]) for i in wheel_idx[:3]]
    # the stall warning: 0 three degrees below the stall (the blend centre of the model), 1 at it
    a_stall = aero_member(aircraft.aero, "a_stall_pos")
    stall = min(max((o["alpha"] - a_stall) / math.radians(3.0) + 1.0, 0.0), 1.0) if math.isfinite(a_stall) else 0.0
    return fdm_values(
        origin=origin,
        x=x[:13],
        out=o,
        controls=ctl,
        aircraft=aircraft,
        ground_altitude=hg,
        wow=wow,
        compression=comp,
        steer=steer,
        stall=stall,
    )


def _history(aircraft, origin, ts, xs, us, os_, gs, names, gear):
    from ..atmosphere import calibrated_airspeed
    from ..frames import quat_to_euler
    from ..results import TimeHistory, _UNITS

    phi, theta, psi = quat_to_euler(xs[:, 9:13])
    lat, lon = origin.geodetic(xs[:, 0], xs[:, 1], -xs[:, 2])
    ch = {
        "north": xs[:, 0],
        "east": xs[:, 1],
        "altitude": -xs[:, 2],
        "latitude": np.degrees(lat),
        "longitude": np.degrees(lon),
        "u": xs[:, 3],
        "v": xs[:, 4],
        "w": xs[:, 5],
        "p": xs[:, 6],
        "q": xs[:, 7],
        "r": xs[:, 8],
        "phi": phi,
        "theta": theta,
        "psi": psi,
        "V": os_[:, L.OUT_V],
        "alpha": os_[:, L.OUT_ALPHA],
        "beta": os_[:, L.OUT_BETA],
        "nz": os_[:, L.OUT_NZ],
        "ny": os_[:, L.OUT_NY],
        "qbar": os_[:, L.OUT_QBAR],
        "mach": os_[:, L.OUT_MACH],
        "thrust": os_[:, L.OUT_THRUST],
        "CAS": calibrated_airspeed(os_[:, L.OUT_V], -xs[:, 2]),
        "Fx": os_[:, L.OUT_F],
        "Fy": os_[:, L.OUT_F + 1],
        "Fz": os_[:, L.OUT_F + 2],
        "L": os_[:, L.OUT_M],
        "M": os_[:, L.OUT_M + 1],
        "N": os_[:, L.OUT_M + 2],
    }
    units = dict(_UNITS)
    units.update({"latitude": "deg", "longitude": "deg"})
    for j, n in enumerate(names):
        ch[n] = us[:, j]
        spec = aircraft.controls.get(n)
        units[n] = "1" if (spec is not None and spec.unit == "1") else "rad"
    wheels = [i for i, c in enumerate(gear.contacts) if c.kind == "wheel"]
    ch["ground_force"] = gs[:, :, 1].sum(axis=1) if gs.shape[1] else np.zeros(len(ts))
    units["ground_force"] = "N"
    ch["wheels_on_ground"] = (gs[:, wheels, 1] > 0).sum(axis=1).astype(float) if wheels else np.zeros(len(ts))
    units["wheels_on_ground"] = "1"
    return TimeHistory(t=ts, channels=ch, units={k: units.get(k, "") for k in ch})
