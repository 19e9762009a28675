"""``flightdyn linearize``: A, B, C, D of the nonlinear model about a trim."""

from __future__ import annotations

from typing import Optional

import typer

from . import app
from ._common import echo_json, console
from .trim import CONFIG_HELP, condition, configuration


@app.command()
def linearize(
    aircraft: str = typer.Argument(..., help="Aircraft file or bundled example name (e.g. navion-textbook)."),
    speed: Optional[str] = typer.Option(None, "--speed", help="Airspeed, e.g. '176 ft/s' [m/s]."),
    altitude: Optional[str] = typer.Option(None, "--altitude", help="Altitude, e.g. '0 m' [m] (default 0)."),
    climb_angle: Optional[str] = typer.Option(None, "--climb-angle", help="Flight-path angle [deg]."),
    bank: Optional[str] = typer.Option(None, "--bank", help="Linearise about a coordinated turn at this bank [deg]."),
    sideslip: Optional[str] = typer.Option(None, "--sideslip", help="Linearise about a steady sideslip [deg]."),
    velocity: str = typer.Option(
        "body", "--velocity", help="Velocity states: body (u, w, v), angles (u, alpha, beta) or wind (V, alpha, beta)."
    ),
    position: bool = typer.Option(False, "--position", help="Include altitude, north and east states."),
    subsystem: str = typer.Option("full", "--subsystem", help="full, longitudinal or lateral."),
    config: Optional[str] = typer.Option(None, "--config", help=CONFIG_HELP),
    json_out: bool = typer.Option(False, "--json", help="Print A, B, C, D, state and input names as JSON."),
):
    """Linearise the nonlinear 6-DOF model about a trim (central differences): prints the
    state and input names, A and B, and the longitudinal/lateral coupling norm."""
    from ..analysis.linearize import linearize as lin
    from ..analysis.trim import trim

    from ._common import load_aircraft_warned

    ac = load_aircraft_warned(aircraft)  # implausible derivatives: 'warning:' lines on stderr
    c = condition(speed, altitude, climb_angle, bank, sideslip)
    tr = trim(
        ac,
        c["speed"],
        c["altitude"],
        gamma=c["gamma"],
        bank=c["bank"],
        sideslip=c["sideslip"],
        config=configuration(ac, config),
    )
    ss = lin(ac, tr, velocity=velocity, position=position)
    coupling = ss.coupling()
    if subsystem != "full" and coupling["norm"] >= 1e-7:
        typer.secho(
            f"warning: the model is coupled (coupling norm {coupling['norm']:.3g}); the {subsystem} "
            f"subset drops the coupling terms -- use the full model",
            err=True,
            fg="yellow",
        )
    ss = ss.select(subsystem)
    if json_out:
        d = ss.to_dict()
        d["coupling"] = coupling
        d["decoupled"] = coupling["norm"] < 1e-7
        echo_json({"aircraft": ac.name, "trim": tr.to_dict(), **d})
        return
    from rich.table import Table

    con = console()
    con.print(
        f"[bold]{ac.name}[/]: {tr.condition} trim at {tr.speed:.3f} m/s, {tr.altitude:.0f} m; "
        f"states {', '.join(ss.states)}; inputs {', '.join(ss.inputs)} (SI, rad)"
    )
    for name, M, rows, cols in (("A", ss.A, ss.states, ss.states), ("B", ss.B, ss.states, ss.inputs)):
        tab = Table(title=name)
        tab.add_column("", style="bold")
        for cname in cols:
            tab.add_column(cname, justify="right")
        for rname, row in zip(rows, M):
            tab.add_row(rname, *(f"{v:.5g}" if abs(v) > 1e-12 else "0" for v in row))
        con.print(tab)
    con.print(
        f"longitudinal/lateral coupling norm {coupling['norm']:.3g} "
        f"({'decoupled' if coupling['norm'] < 1e-7 else 'coupled: use the full model'})"
    )
