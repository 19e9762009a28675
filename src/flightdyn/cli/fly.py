"""``flightdyn fly``: fly an aircraft in real time, watched in FlightGear, with a joystick,
the keyboard, FlightGear's own controls or a scenario's programmed inputs."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import echo_json, output_folder, quantity


def _origin(text: str | None, elevation: str | None):
    """--origin: LAT,LON[,HEADING] or AIRPORT[:RUNWAY] (FlightGear's airport data)."""
    from ..realtime.geo import Origin, parse_origin

    elev = quantity(elevation, "length", "--elevation") if elevation is not None else None
    if text is None:
        return Origin(0.0, 0.0, 0.0, elev or 0.0, name="0 N, 0 E")
    head = text.split(",")[0].strip()
    if head and head[0].isalpha():
        from ..realtime.flightgear import find_runway

        apt, _, rwy = text.partition(":")
        o = find_runway(apt.strip(), rwy.strip() or None)
        if elev is not None:
            from dataclasses import replace

            o = replace(o, elevation=elev)
        return o
    return parse_origin(text, elev or 0.0)


def _pilot(joystick: bool, keyboard: bool, fg_port: Optional[str], mapping: Optional[Path], throttle0, notices):
    """The pilot device asked for, or the fallback with a notice: no joystick -> the
    keyboard, no display for the keyboard -> the scenario alone."""
    from ..realtime import pilot as P

    chosen = [
        n
        for n, v in (
            ("--joystick", joystick),
            ("--keyboard", keyboard),
            ("--controls-from-flightgear", fg_port is not None),
        )
        if v
    ]
    if len(chosen) > 1:
        from ..errors import InputError

        raise InputError(
            file="argument", field=chosen[1], value=True, expected=f"one pilot input ({', '.join(chosen)} were given)"
        )
    if fg_port is not None:
        from ..realtime.flightgear import parse_hostport

        host, port = parse_hostport(
            fg_port if ":" in fg_port else f"127.0.0.1:{fg_port}", 5600, "--controls-from-flightgear"
        )
        return P.FlightGearPilot(port, host)
    if joystick:
        m = P.load_mapping(mapping) if mapping is not None else P.JoystickMapping()
        try:
            return P.JoystickPilot(m)
        except P.Unavailable as exc:
            notices.append(f"no joystick: {exc}; flying with the keyboard")
            keyboard = True
    if keyboard:
        try:
            return P.KeyboardPilot(throttle=throttle0)
        except P.Unavailable as exc:
            notices.append(f"no keyboard input: {exc}; flying the scenario's programmed inputs")
    return None


class _Panel:
    """The live terminal panel (rich), refreshed by the loop at about 5 Hz."""

    def __init__(self, name: str, live):
        self.name, self.live = name, live

    def __call__(self, s: dict) -> None:
        from rich.table import Table
        from ..frames import quat_to_euler

        phi, th, psi = (math.degrees(float(a)) for a in quat_to_euler(s["x"][9:13]))
        tab = Table(title=f"flightdyn fly: {self.name}  (Ctrl-C stops)", show_header=False, min_width=60)
        tab.add_column(style="bold")
        tab.add_column(justify="right")
        tab.add_column(style="bold")
        tab.add_column(justify="right")
        c = s["controls"]
        tab.add_row("time", f"{s['t']:.1f} s", "pilot", s["pilot"])
        tab.add_row(
            "airspeed",
            f"{s['V']:.1f} m/s ({s['V'] / 0.514444:.0f} kt)",
            "altitude",
            f"{s['altitude']:.1f} m (AGL {s['agl']:.1f} m)",
        )
        tab.add_row("bank", f"{phi:.1f} deg", "pitch", f"{th:.1f} deg")
        tab.add_row("heading", f"{psi % 360:.0f} deg", "alpha", f"{math.degrees(s['alpha']):.1f} deg")
        tab.add_row("nz", f"{s['nz']:.2f} g", "throttle", f"{100 * float(c.get('throttle', 0.0)):.0f} %")
        tab.add_row("late frames", str(s["late"]), "dropped packets", str(s["dropped"]))
        if s["warnings"]:
            tab.add_row("[red]warning[/red]", "[red]" + ", ".join(s["warnings"]) + "[/red]", "", "")
        self.live.update(tab)


@app.command()
def fly(
    aircraft: Optional[str] = typer.Argument(
        None,
        help="Aircraft file or bundled example name (e.g. navion); omit it with --scenario to fly the scenario's aircraft.",
    ),
    flightgear: Optional[str] = typer.Option(
        None,
        "--flightgear",
        help="Stream the flight to FlightGear's native-FDM input at HOST:PORT (FlightGear started with --fdm=null --native-fdm=socket,in,60,,PORT,udp; default port 5500).",
    ),
    origin: Optional[str] = typer.Option(
        None,
        "--origin",
        help="Start location LAT,LON[,HEADING] in degrees, or AIRPORT[:RUNWAY] from FlightGear's airport data (e.g. KSFO:28R) when FlightGear is installed (default 0 N, 0 E, heading north).",
    ),
    elevation: Optional[str] = typer.Option(
        None, "--elevation", help="Ground elevation at the origin, e.g. '13 ft' [m] (default: the airport's, or 0)."
    ),
    runway: bool = typer.Option(
        False, "--runway", help="Start at rest on the runway at the origin (landing gear: --gear or an estimate)."
    ),
    throttle: Optional[float] = typer.Option(None, "--throttle", help="Throttle at a runway start, 0..1 (default 0)."),
    gear_file: Optional[Path] = typer.Option(
        None,
        "--gear",
        help="Landing-gear file (contact points, springs, dampers, friction, brakes, steering; see docs/realtime.md).",
    ),
    joystick: bool = typer.Option(False, "--joystick", help="Fly with a joystick (pygame); without one, the keyboard."),
    keyboard: bool = typer.Option(
        False,
        "--keyboard",
        help="Fly with the keyboard (a small window takes the keys: arrows, Page Up/Down, Home/End, b, Esc).",
    ),
    controls_from_flightgear: Optional[str] = typer.Option(
        None,
        "--controls-from-flightgear",
        help="Fly with FlightGear's controls: listen on PORT (or HOST:PORT; 127.0.0.1 unless named) for its --native-ctrls=socket,out,30,127.0.0.1,PORT,udp packets.",
    ),
    mapping: Optional[Path] = typer.Option(
        None, "--mapping", help="Joystick mapping file (axes, dead zones, expo, trim buttons)."
    ),
    scenario: Optional[str] = typer.Option(
        None, "--scenario", "-s", help="Scenario YAML: start, programmed inputs (added to the pilot's), wind, duration."
    ),
    duration: Optional[str] = typer.Option(
        None,
        "--duration",
        help="Run length of simulated time, e.g. 60 or '5 min' [s] (default 60 s, or the scenario's).",
    ),
    time_scale: float = typer.Option(
        1.0, "--time-scale", help="Simulated seconds per wall-clock second (2: twice as fast as real time)."
    ),
    speed: Optional[str] = typer.Option(
        None, "--speed", help="Trim airspeed of an airborne start, e.g. '100 kt' [m/s]."
    ),
    altitude: Optional[str] = typer.Option(
        None, "--altitude", help="Trim altitude of an airborne start above sea level, e.g. '1500 ft' [m]."
    ),
    rate: float = typer.Option(60.0, "--rate", help="FlightGear packets per second."),
    flightgear_props: Optional[int] = typer.Option(
        None,
        "--flightgear-props",
        help="FlightGear's property server port (fgfs --props=PORT, e.g. 5401): the ground elevation at the origin is read from FlightGear's terrain before the flight.",
    ),
    out: Path = typer.Option(Path("out"), "--out", "-o", help="Folder for history.csv and summary.json."),
    json_out: bool = typer.Option(False, "--json", help="Print the summary as JSON (no live panel)."),
):
    """Fly an aircraft in real time: a live panel in the terminal, FlightGear to watch it.

    The compiled flight model runs in frames of 0.02 s paced to the wall clock (late frames
    are counted and shown).  Pilot input: --joystick, --keyboard or
    --controls-from-flightgear PORT (FlightGear's joystick, keyboard and mouse fly the
    package's aircraft); a scenario's programmed inputs add to the pilot's.  Without a pilot
    option it flies the scenario (or a steady trim) and needs no display.  --runway starts at
    rest on the runway with landing gear (springs, dampers, friction, brakes, nose-wheel
    steering); a flight ends 'landed' after a touchdown within the limits, or 'crashed'.

    Ctrl-C stops cleanly; OUT/history.csv (with latitude [deg] and longitude [deg]) and
    OUT/summary.json are written in every case.  Start FlightGear to watch with
    scripts/flightgear-watch.sh, or fgfs --fdm=null --native-fdm=socket,in,60,,5500,udp.
    """
    from ..errors import InputError
    from ..realtime.fly import fly as do_fly
    from ..realtime.gear import load_gear
    from ..scenario import prepare_scenario
    from ..simulation import DEFAULT_DURATION
    from ._common import load_aircraft_warned, recorded_warnings

    notices: list[str] = []
    if not (time_scale > 0 and math.isfinite(time_scale)):
        raise InputError(file="argument", field="--time-scale", value=time_scale, expected="a positive factor")
    if not (rate > 0 and math.isfinite(rate)):
        raise InputError(file="argument", field="--rate", value=rate, expected="a positive packet rate [Hz]")
    if throttle is not None and not 0.0 <= throttle <= 1.0:
        raise InputError(file="argument", field="--throttle", value=throttle, expected="a throttle in 0..1")
    kw: dict = {}
    if scenario is not None:
        with recorded_warnings() as said:
            ac, skw, _ = prepare_scenario(scenario, aircraft)
        notices.extend(said)
        if skw.get("controllers") or skw.get("config") is not None:
            raise InputError(
                file=str(scenario),
                field="controllers",
                expected="a scenario without controllers or a configuration schedule (flightdyn fly "
                "flies open-loop inputs and the pilot)",
            )
        for k in ("x0", "controls", "trim", "inputs", "env"):
            if k in skw:
                kw[k] = skw[k]
        T = skw["duration"]
    else:
        if aircraft in (None, "-"):
            raise InputError(
                "give an AIRCRAFT (a file or a bundled name such as navion), or a scenario with --scenario FILE",
                field="AIRCRAFT",
            )
        ac = load_aircraft_warned(aircraft, into=notices)
        T = DEFAULT_DURATION
    if duration is not None:
        T = quantity(duration, "time", "--duration")
    if not T > 0:
        raise InputError(file="argument", field="--duration", value=duration, expected="a positive duration")
    start = {
        k: v
        for k, v in (
            ("speed", quantity(speed, "speed", "--speed")),
            ("altitude", quantity(altitude, "length", "--altitude")),
        )
        if v is not None
    }
    if start:
        if runway or "x0" in kw:
            raise InputError(
                file="argument",
                field="--speed",
                value=speed or altitude,
                expected="no trim options with a runway start or a scenario that starts from a state",
            )
        kw["trim"] = {**kw.get("trim", {}), **start}
    if runway:
        kw.pop("x0", None)
        kw.pop("trim", None)
    o = _origin(origin, elevation)
    gear = load_gear(gear_file) if gear_file is not None else None
    out = output_folder(out)
    sender = None
    if flightgear is not None:
        from ..realtime.flightgear import FlightGearSender, parse_hostport

        host, _ = parse_hostport(flightgear)
        sender = FlightGearSender(*parse_hostport(flightgear))
        if flightgear_props is not None:
            from dataclasses import replace

            from ..realtime.flightgear import PropertyClient, ground_elevation

            try:
                props = PropertyClient(host, flightgear_props, timeout=10.0)
            except OSError as exc:
                raise InputError(
                    file="argument",
                    field="--flightgear-props",
                    value=f"{host}:{flightgear_props}",
                    expected=f"FlightGear's property server ({exc.strerror or exc})",
                ) from None
            try:
                o = replace(o, elevation=ground_elevation(props, sender, o))
            finally:
                props.close()
            notices.append(f"ground elevation at the origin from FlightGear: {o.elevation:.2f} m")
    elif flightgear_props is not None:
        raise InputError(
            file="argument",
            field="--flightgear-props",
            value=flightgear_props,
            expected="--flightgear HOST:PORT too (the elevation is read where the packets put FlightGear)",
        )
    pilot = _pilot(joystick, keyboard, controls_from_flightgear, mapping, throttle, notices)
    for text in notices:
        typer.secho(f"notice: {text}", err=True, fg="yellow")
    import contextlib
    import warnings

    with contextlib.ExitStack() as stack:
        caught = stack.enter_context(warnings.catch_warnings(record=True))
        warnings.simplefilter("always", UserWarning)
        panel = None
        import sys

        if not json_out and sys.stdout.isatty():
            from rich.live import Live

            live = stack.enter_context(Live(refresh_per_second=5, transient=False))
            panel = _Panel(ac.name, live)
        try:
            res = do_fly(
                ac,
                runway=runway,
                throttle=throttle,
                duration=T,
                time_scale=time_scale,
                origin=o,
                gear=gear,
                pilot=pilot,
                sender=sender,
                fdm_rate=rate,
                panel=panel,
                notices=notices,
                **kw,
            )
        finally:
            if pilot is not None:
                pilot.close()
            if sender is not None:
                sender.close()
    said = [str(w.message) for w in caught if issubclass(w.category, UserWarning)]
    for text in dict.fromkeys(said):
        typer.secho(f"warning: {text}", err=True, fg="yellow")
    res.history.to_csv(out / "history.csv")
    summary = res.summary()
    summary["warnings"] = list(dict.fromkeys(said))
    from ._common import _jsonable

    (out / "summary.json").write_text(json.dumps(_jsonable(summary), indent=2))
    if json_out:
        echo_json(summary)
        return
    typer.echo(f"{ac.name}: {res.outcome}: {res.message}")
    for td in res.touchdowns:
        typer.echo(
            f"  touchdown at {td['t']:.2f} s: sink {td['sink_rate']:.2f} m/s, bank {td['bank_deg']:.1f} deg, "
            f"pitch {td['pitch_deg']:.1f} deg" + ("" if td["within_limits"] else " (outside the limits)")
        )
    p = res.pacing
    if p.get("frames"):
        typer.echo(
            f"  {res.sim_time:.1f} s flown in {res.wall_time:.1f} s of wall time; late frames {p['late_frames']} "
            f"of {p['frames']} (worst {1000 * p['worst_late_s']:.1f} ms)"
        )
    if res.flightgear:
        typer.echo(
            f"  FlightGear: {res.flightgear['sent']} packets to {res.flightgear['host']}:{res.flightgear['port']}"
        )
    if res.controls_input:
        c = res.controls_input
        typer.echo(f"  FlightGear controls: {c['received']} packets, {c['dropped']} dropped")
    typer.echo(f"  wrote {out / 'history.csv'}, {out / 'summary.json'}")
