"""``flightdyn sweep VEHICLE --symmetric|--asymmetric --inboard A:B:STEP --outboard A:B:STEP``:
maps of derivatives and pole counts over the morphing vehicle's configuration space
(docs/morphing.md, "Maps over the configuration space"); ``--crosswind --right A:B:STEP
--left A:B:STEP``: the largest trimmable sideslip over the inboard = outboard grid
(docs/morphing-maps.md, "Crosswind rejection")."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import console, echo_json, live_warnings, quantity, resumable


@app.command()
def sweep(
    vehicle: str = typer.Argument(
        ..., help="Morphing vehicle file (YAML with a 'morphing:' section) or bundled example (morphing-mav)."
    ),
    symmetric: bool = typer.Option(False, "--symmetric", help="Both wings at (inboard, outboard)."),
    asymmetric: bool = typer.Option(
        False, "--asymmetric", help="The left wing at (inboard, outboard), the right wing straight."
    ),
    crosswind: bool = typer.Option(
        False,
        "--crosswind",
        help="Crosswind rejection map: the largest trimmable positive sideslip with elevator, aileron and rudder within +/-15 deg, over right wing mu1 = mu2 and left wing mu3 = mu4 (Grant's thesis, Fig. 3-27).",
    ),
    inboard: Optional[str] = typer.Option(
        None,
        "--inboard",
        help="Inboard sweep FROM:TO:STEP [deg], + swept back, within the joint range (+/-30 deg); default -30:30:15.",
    ),
    outboard: Optional[str] = typer.Option(
        None,
        "--outboard",
        help="Outboard sweep FROM:TO:STEP [deg], measured from the inboard section, within the joint range; default -30:30:15.",
    ),
    right: Optional[str] = typer.Option(
        None,
        "--right",
        help="With --crosswind: right wing sweep mu1 = mu2, FROM:TO:STEP [deg] within the joint range; default -30:30:15.",
    ),
    left: Optional[str] = typer.Option(
        None,
        "--left",
        help="With --crosswind: left wing sweep mu3 = mu4, FROM:TO:STEP [deg] within the joint range; default -30:30:15.",
    ),
    speed: Optional[str] = typer.Option(
        None,
        "--speed",
        help="Trim level at this airspeed [m/s]; default: each configuration at the speed where it trims on the constant 2 N thrust of Grant's thesis.",
    ),
    altitude: Optional[str] = typer.Option(None, "--altitude", help="Altitude of the trims [m] (default 50 m)."),
    json_out: bool = typer.Option(
        False,
        "--json",
        help="Print the maps as JSON ([inboard][outboard], SI per rad; null where the trim failed; --crosswind: [right][left], the sideslip in deg).",
    ),
    plot: bool = typer.Option(False, "--plot", help="Also write one contour plot (PNG) per map into --out."),
    out: Path = typer.Option(Path("out"), "--out", "-o", help="Folder for the netCDF file, the CSV and the plots."),
    scheduler: Optional[str] = typer.Option(
        None,
        "--scheduler",
        help="Compute the rows on Dask: 'local' (a cluster over this machine's cores) or a running scheduler's address tcp://HOST:PORT; each finished row is kept in OUT/morphing_sweep_MODE_rows.nc, so the same sweep again resumes (docs/scale.md). Default: forked worker processes.",
    ),
):
    """Maps over the configuration space of a morphing vehicle: derivatives, trim and pole counts per sweep point.

    At every (inboard, outboard) point: the vortex-lattice derivatives CLa, Cma, Clp, Cnb,
    Cmp, Clq, Cnq (referred to the unswept configuration's area, span and chord), a level
    trim, the linear model in Nelson's states and the number of unstable and of oscillatory
    poles (a complex pair counts two) of the longitudinal block (u, w, q, theta), the lateral
    block (beta, p, r, phi) and the full coupled 8-state model, as Grant's thesis maps them
    (Figs. 3-11 to 3-25).  Writes morphing_sweep_MODE.nc (netCDF) and .csv into --out.

    With --crosswind instead: at every (right, left) wing sweep (inboard = outboard on each
    wing) the largest positive sideslip (wind from the right) that trims in level flight with
    elevator, aileron and rudder within +/-15 deg (Fig. 3-27), at each configuration's 2 N
    trim speed or --speed; writes morphing_crosswind.nc and .csv.
    """
    import sys

    from ..errors import InputError
    from ..morphing import load_vehicle
    from ..morphing.sweep import ALTITUDE, base_aircraft, parse_range, sweep_map

    chosen = [
        n for n, on in (("--symmetric", symmetric), ("--asymmetric", asymmetric), ("--crosswind", crosswind)) if on
    ]
    if len(chosen) != 1:
        raise InputError(
            file="argument",
            field="--symmetric/--asymmetric/--crosswind",
            value=" ".join(chosen) or "none",
            expected="exactly one of --symmetric, --asymmetric, --crosswind",
        )
    for name, given, applies in (
        ("--inboard", inboard, not crosswind),
        ("--outboard", outboard, not crosswind),
        ("--right", right, crosswind),
        ("--left", left, crosswind),
    ):
        if given is not None and not applies:
            raise InputError(
                file="argument",
                field=name,
                value=given,
                expected=(
                    "no value: the crosswind map takes --right and --left"
                    if crosswind
                    else "no value: --right and --left belong to --crosswind; the maps take --inboard and --outboard"
                ),
            )
    if crosswind and scheduler is not None:
        raise InputError(
            file="argument",
            field="--scheduler",
            value=scheduler,
            expected="no value with --crosswind (the rows of the derivative and pole maps go to Dask)",
        )
    v = load_vehicle(vehicle)
    V = quantity(speed, "speed", "--speed", "m/s")
    if V is not None and not V > 0:
        raise InputError(file="argument", field="--speed", value=speed, expected="a positive airspeed")
    h = quantity(altitude, "length", "--altitude", "m")
    h = ALTITUDE if h is None else h
    if crosswind:
        _crosswind(
            v,
            parse_range(right or "-30:30:15", "--right", v.joint_range),
            parse_range(left or "-30:30:15", "--left", v.joint_range),
            V,
            h,
            json_out,
            plot,
            out,
        )
        return
    mode = "symmetric" if symmetric else "asymmetric"
    ib = parse_range(inboard or "-30:30:15", "--inboard", v.joint_range)
    ob = parse_range(outboard or "-30:30:15", "--outboard", v.joint_range)
    ac = base_aircraft(v)
    n = ib.size * ob.size
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    err = Console(stderr=True)
    with Progress(
        TextColumn(f"{mode} map"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=err,
        transient=True,
        disable=not sys.stderr.isatty(),
    ) as bar:
        task = bar.add_task("points", total=n)
        if scheduler is not None:
            from ..distributed import check_scheduler

            check_scheduler(scheduler)
            out.mkdir(parents=True, exist_ok=True)
        with resumable(out), live_warnings():
            m = sweep_map(
                mode,
                ib,
                ob,
                speed=V,
                altitude=h,
                ac=ac,
                scheduler=scheduler,
                rows_file=out / f"morphing_sweep_{mode}_rows.nc",
                progress=lambda k, total: bar.update(task, completed=k),
            )
    files = m.write(out)
    if plot:
        files += m.plot(out)
    failed = len(m.failed)
    typer.echo(f"{failed} of {n} points failed to trim" + (" (pole counts null/NaN there)" if failed else ""), err=True)
    if json_out:
        echo_json(m.to_json())
        return
    import numpy as np
    from rich.table import Table

    con = console()
    trim = f"level at {V:g} m/s" if V is not None else "level on 2 N of thrust"
    con.print(
        f"{v.name}: {mode} map, {ib.size} x {ob.size} points, {trim} at {h:g} m, "
        f"{m.seconds:.2f} s ({1e3 * m.seconds / n:.1f} ms a point); {failed} failed trims"
    )
    tab = Table(title="ranges over the map (SI, per rad)")
    for col in ("map", "min", "max"):
        tab.add_column(col, justify="left" if col == "map" else "right")
    for name, arr in m.maps.items():
        ok = np.isfinite(arr)
        lo, hi = (np.min(arr[ok]), np.max(arr[ok])) if ok.any() else (np.nan, np.nan)
        fmt = "{:.0f}" if "poles" in name else "{:.4g}"
        tab.add_row(name, fmt.format(lo), fmt.format(hi))
    con.print(tab)
    for f in files:
        con.print(f"wrote {f}")


def _crosswind(v, right, left, V, h, json_out: bool, plot: bool, out: Path) -> None:
    """``--crosswind``: the largest trimmable sideslip map (flightdyn.morphing.performance)."""
    import math
    import sys

    import numpy as np
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from ..morphing.performance import crosswind_map
    from ..morphing.sweep import base_aircraft

    ac = base_aircraft(v)
    n = right.size * left.size
    err = Console(stderr=True)
    with Progress(
        TextColumn("crosswind map"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=err,
        transient=True,
        disable=not sys.stderr.isatty(),
    ) as bar:
        task = bar.add_task("points", total=n)
        m = crosswind_map(
            right, left, speed=V, altitude=h, ac=ac, progress=lambda k, total: bar.update(task, completed=k)
        )
    files = m.write(out)
    if plot:
        files += m.plot(out)
    failed = len(m.failed)
    typer.echo(f"{failed} of {n} points have no level trim" + (" (null/NaN there)" if failed else ""), err=True)
    if json_out:
        echo_json(m.to_json())
        return
    from rich.markup import escape
    from rich.table import Table

    con = console()
    con.print(
        f"{v.name}: crosswind map, {right.size} x {left.size} points, {m._trim_text()}, controls within "
        f"+/-{math.degrees(m.limit):g} deg, {m.seconds:.2f} s; {failed} without a level trim"
    )
    tab = Table(
        title=escape(
            "largest trimmable positive sideslip [deg] (rows: right wing mu1 = mu2, columns: left wing mu3 = mu4)"
        )
    )
    tab.add_column("right \\ left", justify="right")
    for b in left:
        tab.add_column(f"{math.degrees(b):g}", justify="right")
    for i, a in enumerate(right):
        cells = [("-" if not np.isfinite(x) else f"{math.degrees(x):.2f}") for x in m.max_sideslip[i]]
        tab.add_row(f"{math.degrees(a):g}", *cells)
    con.print(tab)
    labels = sorted({x for r in m.limited_by for x in r})
    con.print("limited by: " + ", ".join(f"{lab} ({sum(x == lab for r in m.limited_by for x in r)})" for lab in labels))
    for f in files:
        con.print(f"wrote {f}")
