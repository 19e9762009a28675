"""``flightdyn drag-curves VEHICLE --family dive|turn``: required thrust against airspeed for
each configuration of a morphing family and the trim speed at a constant thrust
(docs/morphing-maps.md, "Drag-velocity curves")."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import console, echo_json, quantity


@app.command("drag-curves")
def drag_curves(
    vehicle: str = typer.Argument(
        ..., help="Morphing vehicle file (YAML with a 'morphing:' section) or bundled example (morphing-mav)."
    ),
    family: str = typer.Option(
        ...,
        "--family",
        help="dive (mu = d x (0.5, 1, 0.5, 1), level flight) or turn (mu = d x (1, 1, -1, -1), steady banked turn).",
    ),
    angles: str = typer.Option(
        "0:30:5", "--angles", help="Family angles d, FROM:TO:STEP [deg], within the joint range (+/-30 deg)."
    ),
    speeds: str = typer.Option(
        "5:35:0.5", "--speeds", help="Airspeeds FROM:TO:STEP [m/s] (a unit may follow: '20:70:1 kt')."
    ),
    thrust: Optional[str] = typer.Option(
        None, "--thrust", help="The constant thrust whose trim speed is reported [N]; default 2 N, Grant's thesis."
    ),
    bank: Optional[str] = typer.Option(
        None,
        "--bank",
        help="Bank angle of the trims [deg]; default: the turn family's banked turn (flightdyn.morphing.aircraft.TURN_BANK), level (0) for the dive.",
    ),
    altitude: Optional[str] = typer.Option(None, "--altitude", help="Altitude of the trims [m] (default 50 m)."),
    json_out: bool = typer.Option(
        False,
        "--json",
        help="Print the curves as JSON (thrust in N per angle and speed, null where no trim; trim_speed in m/s).",
    ),
    plot: bool = typer.Option(
        False,
        "--plot",
        help="Also write morphing_drag_FAMILY.png (the curves and a panel zoomed on the thrust crossings) into --out.",
    ),
    out: Path = typer.Option(Path("out"), "--out", "-o", help="Folder for the netCDF file, the CSV and the plot."),
):
    """Drag-velocity curves of a morphing family: required thrust per airspeed and configuration, and the trim speed at a constant thrust.

    For each family angle d: the thrust the trim needs (the drag along the flight path; the
    thrust acts along the body x axis) at every airspeed that trims with the elevator,
    aileron and rudder within +/-15 deg and below the stall, in level flight (dive family) or
    in a steady banked turn (turn family, at the bank of flightdyn.morphing.aircraft.TURN_BANK), and the front-side airspeed at which that
    thrust equals --thrust, as Grant's thesis, Figs. 3-29 and 3-38.  Writes
    morphing_drag_FAMILY.nc (netCDF) and .csv into --out.
    """
    import math
    import sys

    import numpy as np

    from ..errors import InputError
    from ..morphing import load_vehicle
    from ..morphing.performance import FAMILY_NAMES, drag_curve_aircraft, drag_curves as run, parse_speeds
    from ..morphing.sweep import ALTITUDE, parse_range

    if family not in FAMILY_NAMES:
        raise InputError(file="argument", field="--family", value=family, expected=" or ".join(FAMILY_NAMES))
    v = load_vehicle(vehicle)
    d = parse_range(angles, "--angles", v.joint_range)
    V = parse_speeds(speeds, "--speeds")
    T = quantity(thrust, "force", "--thrust", "N")
    if T is not None and not T > 0:
        raise InputError(file="argument", field="--thrust", value=thrust, expected="a positive thrust [N]")
    phi = quantity(bank, "angle", "--bank", "deg")
    h = quantity(altitude, "length", "--altitude", "m")
    h = ALTITUDE if h is None else h
    ac = drag_curve_aircraft(family, v)
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    err = Console(stderr=True)
    with Progress(
        TextColumn(f"{family} drag curves"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=err,
        transient=True,
        disable=not sys.stderr.isatty(),
    ) as bar:
        task = bar.add_task("angles", total=d.size)
        res = run(
            family, d, V, thrust=T, bank=phi, altitude=h, ac=ac, progress=lambda k, total: bar.update(task, completed=k)
        )
    files = res.write(out)
    if plot:
        files += res.plot(out)
    for a, note in zip(res.angles, res.notes):
        if note:
            typer.echo(f"d = {math.degrees(a):g} deg: no trim speed at {res.constant_thrust:g} N: {note}", err=True)
    if json_out:
        echo_json(res.to_json())
        return
    from rich.markup import escape
    from rich.table import Table

    con = console()
    con.print(
        f"{v.name}: {family} family, {res.condition()}, {d.size} configurations x {V.size} speeds, {res.seconds:.2f} s"
    )
    tab = Table(title=f"required thrust and the {res.constant_thrust:g} N trim")
    for col in (
        "d [deg]",
        f"speed at {res.constant_thrust:g} N [m/s]",
        "elevator [deg]",
        "trims from [m/s]",
        "least thrust [N]",
        "to [m/s]",
        "thrust there [N]",
    ):
        tab.add_column(escape(col), justify="right")
    for i, a in enumerate(res.angles):
        ok = np.isfinite(res.thrust[i])
        row = [
            f"{math.degrees(a):g}",
            "-" if not np.isfinite(res.trim_speed[i]) else f"{res.trim_speed[i]:.3f}",
            "-" if not np.isfinite(res.trim_elevator[i]) else f"{math.degrees(res.trim_elevator[i]):.2f}",
        ]
        if ok.any():
            k0, k1 = np.flatnonzero(ok)[[0, -1]]
            row += [
                f"{res.speeds[k0]:g}",
                f"{np.nanmin(res.thrust[i]):.3f}",
                f"{res.speeds[k1]:g}",
                f"{res.thrust[i, k1]:.3f}",
            ]
        else:
            row += ["-"] * 4
        tab.add_row(*row)
    con.print(tab)
    for f in files:
        con.print(f"wrote {f}")
