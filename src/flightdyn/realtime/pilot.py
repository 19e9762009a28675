"""Pilot input: a joystick or the keyboard (through pygame/SDL), FlightGear as the cockpit
(its native-controls packets), or nobody (the scenario's programmed inputs alone).

Every device yields a :class:`PilotCommand` in FlightGear's normalised conventions: stick
and pedals in -1..1 with the elevator positive forward (nose down), the aileron positive
right (roll right) and the rudder positive right (yaw right); throttle 0..1; brakes 0..1.
:func:`to_controls` turns a command into the aircraft's control deflections about the trim:
a normalised -1..1 spans the control's range on its own side of zero (``max`` at +1, ``min``
at -1), with the signs of flightdyn's conventions (docs/conventions.md: positive aileron
rolls left and positive rudder yaws left, so both flip).

A joystick mapping file (YAML)::

    device: 0                       # joystick number
    axes:
      aileron:  {axis: 0, dead_zone: 0.05, expo: 0.3}
      elevator: {axis: 1, invert: true}        # pygame: stick back is +1
      rudder:   {axis: 3, dead_zone: 0.08}
      throttle: {axis: 2, invert: true}        # mapped from -1..1 to 0..1
    buttons:
      elevator_trim_down: 4         # nose down, one step per press
      elevator_trim_up: 5
      brakes: 0                     # held
    trim_step: 0.02

Dead zone and expo (the radio-control convention): y = (|x| - dz)/(1 - dz), then
(1 - e) y + e y^3, with the sign of x.
"""

from __future__ import annotations

import os
import socket
from dataclasses import dataclass, replace
from pathlib import Path

from ..errors import InputError
from . import netfdm

AXES = ("aileron", "elevator", "rudder", "throttle")
BUTTONS = (
    "elevator_trim_down",
    "elevator_trim_up",
    "aileron_trim_left",
    "aileron_trim_right",
    "rudder_trim_left",
    "rudder_trim_right",
    "brakes",
    "quit",
)


@dataclass(frozen=True)
class PilotCommand:
    """One frame of pilot input (FlightGear's normalised conventions, module docstring);
    ``throttle`` None: the pilot does not hold the throttle (the trim's stays)."""

    aileron: float = 0.0
    elevator: float = 0.0
    rudder: float = 0.0
    throttle: float | None = None
    aileron_trim: float = 0.0
    elevator_trim: float = 0.0
    rudder_trim: float = 0.0
    flaps: float | None = None
    brake_left: float = 0.0
    brake_right: float = 0.0
    quit: bool = False


def _span(norm: float, spec) -> float:
    n = min(max(float(norm), -1.0), 1.0)
    return n * spec.max if n >= 0.0 else -n * spec.min


def to_controls(cmd: PilotCommand, aircraft) -> tuple[dict, dict]:
    """(deltas, absolutes): control deflections that add to the trim (stick, pedals and trim),
    and those that replace it (throttle, flaps), for ``aircraft``'s controls."""
    sign = {"elevator": 1.0, "aileron": -1.0, "rudder": -1.0}
    delta, absolute = {}, {}
    for name, (value, trim) in {
        "elevator": (cmd.elevator, cmd.elevator_trim),
        "aileron": (cmd.aileron, cmd.aileron_trim),
        "rudder": (cmd.rudder, cmd.rudder_trim),
    }.items():
        spec = aircraft.controls.get(name)
        if spec is not None:
            delta[name] = _span(sign[name] * (value + trim), spec)
    if cmd.throttle is not None:
        for name in aircraft.controls:
            if name == "throttle":
                absolute[name] = min(max(cmd.throttle, 0.0), 1.0)
    if cmd.flaps is not None and "flap" in aircraft.controls:
        absolute["flap"] = cmd.flaps * aircraft.controls["flap"].max
    return delta, absolute


def shape_axis(x: float, dead_zone: float = 0.0, expo: float = 0.0) -> float:
    """Dead zone then expo of an axis value in -1..1 (module docstring)."""
    a = abs(max(min(float(x), 1.0), -1.0))
    if a <= dead_zone:
        return 0.0
    y = (a - dead_zone) / (1.0 - dead_zone)
    y = (1.0 - expo) * y + expo * y**3
    return y if x >= 0 else -y


@dataclass(frozen=True)
class AxisMap:
    axis: int
    invert: bool = False
    dead_zone: float = 0.0
    expo: float = 0.0


@dataclass(frozen=True)
class JoystickMapping:
    """Axes and buttons of a joystick (module docstring)."""

    device: int = 0
    axes: tuple = (
        ("aileron", AxisMap(0, dead_zone=0.03)),
        ("elevator", AxisMap(1, invert=True, dead_zone=0.03)),
        ("rudder", AxisMap(3, dead_zone=0.05)),
        ("throttle", AxisMap(2, invert=True)),
    )
    buttons: tuple = (("elevator_trim_down", 4), ("elevator_trim_up", 5), ("brakes", 0))
    trim_step: float = 0.02
    source: str = "default mapping"

    def check(self, n_axes: int, n_buttons: int, name: str = "the joystick") -> None:
        """A mapped axis or button the device does not have is an :class:`InputError`."""
        for control, m in self.axes:
            if not 0 <= m.axis < n_axes:
                raise InputError(
                    file=self.source,
                    field=f"axes.{control}.axis",
                    value=m.axis,
                    expected=f"an axis of {name}, which has {n_axes} (0 to {n_axes - 1})",
                )
        for what, b in self.buttons:
            if not 0 <= b < n_buttons:
                raise InputError(
                    file=self.source,
                    field=f"buttons.{what}",
                    value=b,
                    expected=f"a button of {name}, which has {n_buttons} (0 to {max(n_buttons - 1, 0)})",
                )


def load_mapping(path: str | Path) -> JoystickMapping:
    """A joystick mapping file (module docstring); errors name the file and field."""
    from ..io.strict_yaml import load_yaml

    p = Path(path)
    if not p.is_file():
        raise InputError(file=str(p), field="--mapping", value=str(p), expected="an existing mapping file (YAML)")
    f = str(p)
    data = load_yaml(p.read_text(encoding="utf-8"), f) or {}
    if not isinstance(data, dict):
        raise InputError(file=f, field="(top)", value=data, expected="a mapping with axes: and buttons:")
    bad = set(data) - {"device", "axes", "buttons", "trim_step", "description"}
    if bad:
        raise InputError(f"{f}: field '{sorted(bad)[0]}' is not a known key (device, axes, buttons, trim_step)")
    axes = []
    for name, spec in (data.get("axes") or {}).items():
        if name not in AXES:
            raise InputError(file=f, field=f"axes.{name}", value=name, expected=f"one of {', '.join(AXES)}")
        if isinstance(spec, int):
            spec = {"axis": spec}
        if not isinstance(spec, dict) or not isinstance(spec.get("axis"), int):
            raise InputError(file=f, field=f"axes.{name}", value=spec, expected="{axis: N, invert, dead_zone, expo}")
        extra = set(spec) - {"axis", "invert", "dead_zone", "expo"}
        if extra:
            raise InputError(
                f"{f}: field 'axes.{name}.{sorted(extra)[0]}' is not a known key (axis, invert, dead_zone, expo)"
            )
        dz, ex = float(spec.get("dead_zone", 0.0)), float(spec.get("expo", 0.0))
        if not 0.0 <= dz < 1.0:
            raise InputError(file=f, field=f"axes.{name}.dead_zone", value=dz, expected="a fraction in [0, 1)")
        if not 0.0 <= ex <= 1.0:
            raise InputError(file=f, field=f"axes.{name}.expo", value=ex, expected="a fraction in [0, 1]")
        axes.append((name, AxisMap(spec["axis"], bool(spec.get("invert", False)), dz, ex)))
    buttons = []
    for name, b in (data.get("buttons") or {}).items():
        if name not in BUTTONS:
            raise InputError(file=f, field=f"buttons.{name}", value=name, expected=f"one of {', '.join(BUTTONS)}")
        if not isinstance(b, int):
            raise InputError(file=f, field=f"buttons.{name}", value=b, expected="a button number")
        buttons.append((name, b))
    dev = data.get("device", 0)
    if not isinstance(dev, int) or dev < 0:
        raise InputError(file=f, field="device", value=dev, expected="a joystick number (0, 1, ...)")
    return JoystickMapping(
        device=dev, axes=tuple(axes), buttons=tuple(buttons), trim_step=float(data.get("trim_step", 0.02)), source=f
    )


class Unavailable(Exception):
    """A device that cannot be opened here; the message says why (the caller falls back)."""


def _pygame(video: bool):
    """pygame, initialised for joysticks (and a window, for the keyboard)."""
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    try:
        import pygame
    except ImportError as exc:
        raise Unavailable("pygame is not installed (pip install pygame)") from exc
    if video and not (
        os.environ.get("DISPLAY")
        or os.environ.get("WAYLAND_DISPLAY")
        or os.environ.get("SDL_VIDEODRIVER")
        or os.name == "nt"
    ):
        raise Unavailable("no display for the keyboard window (DISPLAY is not set)")
    pygame.display.init() if video else None
    pygame.joystick.init()
    return pygame


class JoystickPilot:
    """A joystick read through pygame's events (so injected events drive it too)."""

    name = "joystick"

    def __init__(self, mapping: JoystickMapping = JoystickMapping(), *, device=None, pg=None):
        self.pg = pg or _pygame(video=False)
        pg = self.pg
        if device is None:
            pg.event.init() if hasattr(pg.event, "init") else None
            if pg.joystick.get_count() <= mapping.device:
                raise Unavailable(f"no joystick number {mapping.device} ({pg.joystick.get_count()} found)")
            device = pg.joystick.Joystick(mapping.device)
            device.init()
        self.device = device
        self.mapping = mapping
        mapping.check(device.get_numaxes(), device.get_numbuttons(), f"joystick {device.get_name()!r}")
        self.values = [float(device.get_axis(i)) for i in range(device.get_numaxes())]
        self.held = [False] * device.get_numbuttons()
        self.trim = 0.0  # elevator trim
        self.aileron_trim = 0.0
        self.rudder_trim = 0.0

    def poll(self) -> PilotCommand:
        pg, m = self.pg, self.mapping
        buttons = dict(m.buttons)
        quit_ = False
        for ev in pg.event.get():
            if ev.type == pg.JOYAXISMOTION and 0 <= ev.axis < len(self.values):
                self.values[ev.axis] = float(ev.value)
            elif ev.type == pg.JOYBUTTONDOWN and 0 <= ev.button < len(self.held):
                self.held[ev.button] = True
                step = {
                    "elevator_trim_down": ("trim", 1),
                    "elevator_trim_up": ("trim", -1),
                    "aileron_trim_right": ("aileron_trim", 1),
                    "aileron_trim_left": ("aileron_trim", -1),
                    "rudder_trim_right": ("rudder_trim", 1),
                    "rudder_trim_left": ("rudder_trim", -1),
                }
                for what, (attr, sign) in step.items():
                    if ev.button == buttons.get(what):
                        setattr(self, attr, min(max(getattr(self, attr) + sign * m.trim_step, -1.0), 1.0))
                if ev.button == buttons.get("quit"):
                    quit_ = True
            elif ev.type == pg.JOYBUTTONUP and 0 <= ev.button < len(self.held):
                self.held[ev.button] = False
            elif ev.type == pg.QUIT:
                quit_ = True
        vals = {}
        for control, am in m.axes:
            x = self.values[am.axis]
            x = -x if am.invert else x
            if control == "throttle":
                vals[control] = 0.5 * (x + 1.0)
            else:
                vals[control] = shape_axis(x, am.dead_zone, am.expo)
        b = buttons.get("brakes")
        brake = 1.0 if b is not None and self.held[b] else 0.0
        return PilotCommand(
            aileron=vals.get("aileron", 0.0),
            elevator=vals.get("elevator", 0.0),
            rudder=vals.get("rudder", 0.0),
            throttle=vals.get("throttle"),
            elevator_trim=self.trim,
            aileron_trim=self.aileron_trim,
            rudder_trim=self.rudder_trim,
            brake_left=brake,
            brake_right=brake,
            quit=quit_,
        )

    def close(self) -> None:
        pass


class KeyboardPilot:
    """The keyboard, FlightGear's keys: arrows elevator (up: nose down) and aileron, ``,``/``.``
    (or Insert/Enter) rudder, Page Up/Down throttle, Home/End elevator trim, ``5`` or ``c``
    centres stick and pedals, ``b`` brakes (held), Esc or ``q`` stops.  Each press moves a
    control by ``step``; a small window takes the keys."""

    name = "keyboard"

    def __init__(self, *, step: float = 0.05, throttle: float | None = None, pg=None, window: bool = True):
        self.pg = pg or _pygame(video=True)
        if window:
            try:
                self.pg.display.set_mode((320, 80))
                self.pg.display.set_caption("flightdyn fly: keys go here")
            except Exception as exc:  # pygame.error: no video device
                raise Unavailable(f"no window for the keyboard ({exc})") from exc
        self.step = step
        self.state = PilotCommand(throttle=throttle)
        self.braking = False
        #: the throttle of the start (set by the flight loop): the first Page Up/Down moves it
        self.base_throttle: float | None = None

    def poll(self) -> PilotCommand:
        pg, s, st = self.pg, self.state, self.step
        quit_ = False

        def clip(v):
            return min(max(v, -1.0), 1.0)

        for ev in pg.event.get():
            if ev.type == pg.QUIT:
                quit_ = True
            elif ev.type == pg.KEYDOWN:
                k = ev.key
                if k == pg.K_UP:
                    s = replace(s, elevator=clip(s.elevator + st))
                elif k == pg.K_DOWN:
                    s = replace(s, elevator=clip(s.elevator - st))
                elif k == pg.K_LEFT:
                    s = replace(s, aileron=clip(s.aileron - st))
                elif k == pg.K_RIGHT:
                    s = replace(s, aileron=clip(s.aileron + st))
                elif k in (pg.K_COMMA, pg.K_INSERT):
                    s = replace(s, rudder=clip(s.rudder - st))
                elif k in (pg.K_PERIOD, pg.K_RETURN):
                    s = replace(s, rudder=clip(s.rudder + st))
                elif k in (pg.K_PAGEUP, pg.K_PAGEDOWN):
                    held = s.throttle if s.throttle is not None else (self.base_throttle or 0.0)
                    s = replace(s, throttle=min(max(held + (st if k == pg.K_PAGEUP else -st), 0.0), 1.0))
                elif k == pg.K_HOME:
                    s = replace(s, elevator_trim=clip(s.elevator_trim + 0.5 * st))
                elif k == pg.K_END:
                    s = replace(s, elevator_trim=clip(s.elevator_trim - 0.5 * st))
                elif k in (pg.K_5, pg.K_KP5, pg.K_c):
                    s = replace(s, elevator=0.0, aileron=0.0, rudder=0.0)
                elif k == pg.K_b:
                    self.braking = True
                elif k in (pg.K_ESCAPE, pg.K_q):
                    quit_ = True
            elif ev.type == pg.KEYUP and ev.key == pg.K_b:
                self.braking = False
        brake = 1.0 if self.braking else 0.0
        self.state = s
        return replace(s, brake_left=brake, brake_right=brake, quit=quit_)

    def close(self) -> None:
        try:
            self.pg.display.quit()
        except Exception:
            pass


class FlightGearPilot:
    """FlightGear as the cockpit: its ``--native-ctrls=socket,out,HZ,HOST,PORT,udp`` packets
    (FGNetCtrls v27) received on a UDP socket bound to ``host`` (127.0.0.1 unless named).
    Each poll reads at most ``max_per_poll`` waiting packets (a flood cannot stall the loop;
    the rest wait or are dropped by the system's socket buffer) and keeps the newest valid one;
    packets of the wrong size, version or with non-finite values are dropped and counted."""

    name = "flightgear"

    def __init__(self, port: int, host: str = "127.0.0.1", *, max_per_poll: int = 64):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.bind((host, int(port)))
        except OSError as exc:
            self.sock.close()
            raise InputError(
                file="argument",
                field="--controls-from-flightgear",
                value=f"{host}:{port}",
                expected=f"a free UDP port to listen on ({exc.strerror or exc})",
            ) from None
        self.sock.setblocking(False)
        self.max_per_poll = max_per_poll
        self.received = 0
        self.dropped = 0
        self.drop_reasons: dict[str, int] = {}
        self.last: PilotCommand | None = None

    def poll(self) -> PilotCommand:
        for _ in range(self.max_per_poll):
            try:
                data = self.sock.recv(4096)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                break
            try:
                d = netfdm.decode_ctrls(data)
            except netfdm.BadPacket as exc:
                self.dropped += 1
                why = str(exc).split(",")[0].split(" ")[0]
                self.drop_reasons[why] = self.drop_reasons.get(why, 0) + 1
                continue
            self.received += 1
            self.last = PilotCommand(
                aileron=d["aileron"],
                elevator=d["elevator"],
                rudder=d["rudder"],
                throttle=d["throttle"][0],
                aileron_trim=d["aileron_trim"],
                elevator_trim=d["elevator_trim"],
                rudder_trim=d["rudder_trim"],
                flaps=d["flaps"],
                brake_left=max(d["brake_left"], d["brake_parking"]),
                brake_right=max(d["brake_right"], d["brake_parking"]),
            )
        return self.last if self.last is not None else PilotCommand()

    def stats(self) -> dict:
        return {"received": self.received, "dropped": self.dropped, "drop_reasons": dict(self.drop_reasons)}

    def close(self) -> None:
        self.sock.close()


class ScriptedPilot:
    """Pilot commands from a function ``fn(t)`` or ``fn(t, x)`` of the time and the state
    (13 states, as the pilot sees the airplane), for tests and programmed demonstrations."""

    name = "scripted"

    def __init__(self, fn):
        import inspect

        self.fn = fn
        self.t = 0.0
        self.x = None
        try:
            self._with_state = len(inspect.signature(fn).parameters) >= 2
        except (TypeError, ValueError):
            self._with_state = False

    def poll(self) -> PilotCommand:
        return self.fn(self.t, self.x) if self._with_state else self.fn(self.t)

    def close(self) -> None:
        pass
