"""``flightdyn simulate`` and ``flightdyn examples``.

``simulate`` parses its options, flies the flight of :func:`flightdyn.scenario.flight_setup`
with them and writes the history, the summary and the plot.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import echo_json, quantity, console, output_folder


@app.command()
def examples(json_out: bool = typer.Option(False, "--json", help="Print the list as JSON.")):
    """List the bundled example aircraft, geometries and scenarios (usable by name)."""
    from ..examples import list_examples

    ex = list_examples()
    if json_out:
        echo_json({name: {"path": str(p), "description": d} for name, (p, d) in ex.items()})
        return
    from rich.table import Table

    tab = Table(title="bundled examples")
    tab.add_column("name", style="bold")
    tab.add_column("description")
    for name, (_, d) in ex.items():
        tab.add_row(name, d)
    console().print(tab)


def _speed_option(text: str | None):
    """--speed: a true airspeed [m/s], or a calibrated or equivalent one ('120 kt CAS',
    '61 m/s EAS'), passed on as an SI text with its kind for the trim to convert at its altitude."""
    if text is None:
        return None
    from ..atmosphere import parse_airspeed

    v, kind = parse_airspeed(text, field="--speed", file="argument", bare_is_si=True)
    return v if kind == "TAS" else f"{v!r} m/s {kind}"


@app.command()
def simulate(
    aircraft: Optional[str] = typer.Argument(
        None,
        help="Aircraft file or bundled example name (e.g. navion), or a scenario file or bundled scenario (e.g. navion-hold).  With --scenario it replaces the scenario's 'aircraft:' (omit it, or '-', to fly that one).",
    ),
    scenario: Optional[str] = typer.Option(
        None,
        "--scenario",
        "-s",
        help="Scenario YAML (aircraft, initial state or trim, inputs, wind, controllers, configuration, stop).",
    ),
    duration: Optional[str] = typer.Option(
        None, "--duration", help="Run length, e.g. 60 or '2 min' [s] (default 60 s, or the scenario's)."
    ),
    dt: Optional[str] = typer.Option(None, "--dt", help="Time step [s] (default 0.01)."),
    speed: Optional[str] = typer.Option(
        None,
        "--speed",
        help="Trim airspeed, e.g. '176 ft/s' [m/s], true unless marked CAS or EAS ('120 kt CAS', ISA) (default 1.3 x the stall speed at the start altitude).",
    ),
    altitude: Optional[str] = typer.Option(
        None,
        "--altitude",
        help="Trim altitude, e.g. '5000 ft' or 0 (sea level) [m] (default 1000 m; 100 m for an aircraft under 25 kg).",
    ),
    climb_angle: Optional[str] = typer.Option(
        None, "--climb-angle", help="Start in a steady climb at this flight-path angle [deg]."
    ),
    bank: Optional[str] = typer.Option(None, "--bank", help="Start in a coordinated turn at this bank angle [deg]."),
    sideslip: Optional[str] = typer.Option(
        None, "--sideslip", help="Start in a steady-heading sideslip at this angle [deg]."
    ),
    integrator: Optional[str] = typer.Option(None, "--integrator", help="rk4 (fixed step) or adaptive."),
    output_rate: Optional[str] = typer.Option(
        None,
        "--output-rate",
        help="Record the history at this rate, e.g. 10 or '10 Hz' (default: every step; a scenario's output_rate).",
    ),
    out: Path = typer.Option(Path("out"), "--out", "-o", help="Folder for history.csv, summary.json and plots."),
    plot: bool = typer.Option(False, "--plot", help="Also write simulation.png with the standard channels."),
    json_out: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
):
    """Fly an aircraft in the nonlinear 6-DOF simulator.

    Without a scenario the run starts from a trim (level, or with --climb-angle, --bank,
    --sideslip) at --speed and --altitude, by default 1.3 times the aircraft's stall speed at
    1000 m (100 m for an aircraft under 25 kg), for 60 s, with an elevator doublet at 5 s so
    there is something to see.  A scenario file (--scenario FILE, or given as AIRCRAFT) says
    its aircraft, start, inputs, wind, controllers (PID, LQR state feedback, filters) and a
    morphing aircraft's configuration; the trim options then replace its trim's values.
    See `flightdyn examples` for the navion-hold and navion-altitude-hold scenarios.

    Writes OUT/history.csv (header 'name [unit]', angles in degrees) and OUT/summary.json
    (angles in degrees under names ending in _deg, rates in deg/s under _deg_s, the rest SI).
    Every bundled model runs on the compiled engine; a step beyond RK4's stability limit is
    refused before flying.
    """
    from ..errors import InputError
    from ..scenario import apply_overrides, flight_setup, simulate_with_warnings

    start = {
        k: v
        for k, v in (
            ("speed", _speed_option(speed)),
            ("altitude", quantity(altitude, "length", "--altitude")),
            ("gamma", quantity(climb_angle, "angle", "--climb-angle", "deg")),
            ("bank", quantity(bank, "angle", "--bank", "deg")),
            ("sideslip", quantity(sideslip, "angle", "--sideslip", "deg")),
        )
        if v is not None
    }
    if scenario is None and aircraft in (None, "-"):
        raise InputError(
            "give an AIRCRAFT (a file or a bundled name such as navion), or a scenario with --scenario FILE",
            field="AIRCRAFT",
        )
    # a scenario (--scenario, or given as AIRCRAFT: flightdyn simulate navion-hold) or the default flight
    ac, kw, sc_file, said_at_load = flight_setup(aircraft, scenario)
    if start:
        if "x0" in kw:
            raise InputError(
                f"{sc_file}: the scenario starts from a state (initial.state); --speed, "
                f"--altitude, --climb-angle, --bank and --sideslip set a trim start: edit the "
                f"scenario's 'initial' section instead",
                field="--speed",
            )
        kw = apply_overrides(kw, {"trim": start}, sc_file)
    T = kw["duration"] if duration is None else quantity(duration, "time", "--duration")
    step = kw["dt"] if dt is None else quantity(dt, "time", "--dt")
    if T <= 0:
        raise InputError(field="--duration", value=duration, file="argument", expected="a positive duration")
    if not 0 < step <= T:
        raise InputError(
            field="--dt", value=dt, file="argument", expected=f"a time step with 0 < dt <= duration ({T:g} s)"
        )
    kw.update(duration=T, dt=step, integrator=integrator or kw["integrator"])
    if output_rate is not None:
        rate = quantity(output_rate, "frequency", "--output-rate")
        if not rate > 0:
            raise InputError(field="--output-rate", value=output_rate, file="argument", expected="a positive rate [Hz]")
        kw["output_rate"] = rate
    out = output_folder(out)  # before flying: a bad --out is refused at once

    import contextlib

    with contextlib.ExitStack() as stack:
        progress = None
        if not json_out and T / step >= 20000:  # a progress bar on long runs only
            from rich.progress import Progress

            bar = stack.enter_context(Progress(transient=True))
            task = bar.add_task(f"simulating {ac.name}", total=1.0)
            progress = lambda f: bar.update(task, completed=f)  # noqa: E731
        res, said_in_flight = simulate_with_warnings(ac, kw, progress=progress)
    said = list(dict.fromkeys(said_at_load + said_in_flight))
    for text in said:
        typer.secho(f"warning: {text}", err=True, fg="yellow")
    res.history.to_csv(out / "history.csv")
    summary = res.summary()
    summary["warnings"] = said
    (out / "summary.json").write_text(json.dumps(_clean(summary), indent=2))
    if plot:
        from ..plots import plot_history

        png = plot_history(res.history, out / "simulation.png", title=f"{ac.name}: {res.message}")
        summary["plot"] = str(png)
    if json_out:
        echo_json(summary)
    else:
        typer.echo(f"{ac.name}: {res.message}")
        st = summary["start"]
        if "speed" in st:
            typer.echo(
                f"  start: {st['kind']} at {st['speed']:.2f} m/s, {st['altitude']:.0f} m"
                + (f" ({st['basis']})" if st.get("basis") else "")
            )
        fin = summary["final"]
        typer.echo(
            f"  final: altitude {fin['altitude']:.1f} m, V {fin['V']:.2f} m/s, "
            f"alpha {fin['alpha_deg']:.2f} deg, nz {fin['nz']:.2f}"
        )
        typer.echo(f"  wrote {out / 'history.csv'}, {out / 'summary.json'}" + (f", {summary['plot']}" if plot else ""))


def _clean(obj):
    from ._common import _jsonable

    return _jsonable(obj)
