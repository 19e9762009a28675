"""``flightdyn export jsbsim``: write an aircraft for another flight-dynamics program."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import echo_json, output_folder, quantity

FORMATS = ("jsbsim",)


@app.command()
def export(
    format: str = typer.Argument(..., help="Format to write: jsbsim."),
    aircraft: str = typer.Argument(..., help="Aircraft file or bundled example name (a stability-derivative model)."),
    out: Path = typer.Option(Path("out"), "--out", "-o", help="Folder to write into (the aircraft goes to OUT/NAME/)."),
    speed: Optional[str] = typer.Option(
        None,
        "--speed",
        help="Trim airspeed of the initial-conditions file, e.g. '176 ft/s' [m/s] (default 1.3 x the stall speed).",
    ),
    altitude: Optional[str] = typer.Option(
        None, "--altitude", help="Trim altitude of the initial-conditions file, e.g. '5000 ft' [m] (default 1000 m)."
    ),
    gear: Optional[Path] = typer.Option(
        None, "--gear", help="Landing-gear file for the ground reactions (default: an estimated tricycle gear)."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print name, path and reset as JSON."),
):
    """Write an aircraft for another flight-dynamics program: a JSBSim aircraft folder.

    OUT/NAME/NAME.xml holds the metrics, the mass balance with the full inertia tensor, the
    derivative model as JSBSim aerodynamics functions (the same coefficients, axes and rate
    normalisation), each engine as a thrust force (constant or momentum-theory propeller),
    flight controls (fcs/elevator-cmd-norm and the rest, or fcs/fd/NAME-cmd-rad directly)
    and the landing gear; OUT/NAME/reset00.xml starts it at the level trim at --speed and
    --altitude.  Load it with JSBSim's aircraft path set to OUT.
    """
    from ..errors import InputError
    from ..io.jsbsim import export_jsbsim
    from ..realtime.gear import load_gear
    from ._common import load_aircraft_warned

    if format not in FORMATS:
        raise InputError(file="argument", field="FORMAT", value=format, expected=f"one of {', '.join(FORMATS)}")
    ac = load_aircraft_warned(aircraft)
    folder = output_folder(out)
    g = load_gear(gear) if gear is not None else None
    info = export_jsbsim(
        ac,
        folder,
        speed=quantity(speed, "speed", "--speed"),
        altitude=quantity(altitude, "length", "--altitude"),
        gear=g,
    )
    if json_out:
        echo_json({"name": info["name"], "path": info["path"], "reset": info["reset"]})
        return
    typer.echo(f"{ac.name}: JSBSim aircraft {info['name']}")
    typer.echo(f"  wrote {info['path']} and {info['reset']}")
    typer.echo(f"  fly it: JSBSim --aircraft={info['name']} --initfile=reset00 with the aircraft path {folder}")
