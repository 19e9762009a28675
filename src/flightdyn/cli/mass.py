"""``flightdyn mass VEHICLE --config MU1,MU2,MU3,MU4 [--rates R1,R2,R3,R4]``: mass, cg,
inertia tensor and its rate of a morphing vehicle (docs/morphing.md)."""

from __future__ import annotations

from typing import Optional

import typer

from . import app
from ._common import console, echo_json


@app.command()
def mass(
    vehicle: str = typer.Argument(
        ..., help="Morphing vehicle file (YAML with a 'morphing:' section) or bundled example (morphing-mav)."
    ),
    config: str = typer.Option(
        "0,0,0,0",
        "--config",
        "-c",
        help="Sweep angles MU1,MU2,MU3,MU4 [deg] (right inboard, right outboard from its inboard section, left inboard, left outboard; + swept back; within +/-30 deg).",
    ),
    rates: Optional[str] = typer.Option(
        None,
        "--rates",
        "-r",
        help="Sweep rates R1,R2,R3,R4 [deg/s]: also print the inertia rate I_dot = dI/dmu mu_dot.",
    ),
    cg_moves: bool = typer.Option(
        False,
        "--cg-moves",
        help="Let the cg follow the wing masses (default: held at the unswept cg, as the thesis holds it).",
    ),
    json_out: bool = typer.Option(False, "--json", help="Print mass, cg, inertia (3x3) and inertia_rate as JSON (SI)."),
):
    """Mass properties of a morphing vehicle at a sweep configuration: mass, cg, inertia tensor and its rate.

    Body axes (x forward, y right, z down), SI: kg, m, kg m^2, kg m^2/s.  The cg is given
    from the reference point of the thesis's Table 3-8 (the wing root leading edge on the
    centreline); the inertia tensor is about the cg, with the products in its off-diagonal
    entries ([[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]], Ixy = sum m x y).
    """
    import math
    from ..morphing import load_vehicle, mass_properties, parse_config, parse_rates

    v = load_vehicle(vehicle)
    mu = parse_config(config, unit="deg", joint_range=v.joint_range, field="--config")
    mu_dot = parse_rates(rates, field="--rates") if rates is not None else None
    m = mass_properties(mu, mu_dot, v, cg_moves=cg_moves)
    names = ("mu1", "mu2", "mu3", "mu4")
    res = {
        "vehicle": v.name,
        "config_deg": dict(zip(names, (round(math.degrees(a), 10) for a in mu))),
        "mass": m["mass"],
        "cg": m["cg"],
        "inertia": m["inertia"],
        "moments": m["moments"],
        "principal_moments": m["principal"],
        "cg_fixed": not cg_moves,
        "units": {"mass": "kg", "cg": "m", "inertia": "kg m^2", "inertia_rate": "kg m^2/s"},
        "axes": "body axes: x forward, y right, z down; cg from the wing root leading edge on the centreline "
        "(origin of the thesis's Table 3-8); inertia about the cg",
    }
    if mu_dot is not None:
        res["rates_deg_s"] = dict(zip(names, (round(math.degrees(r), 10) for r in mu_dot)))
        res["inertia_rate"] = m["inertia_rate"]
    if json_out:
        echo_json(res)
        return
    from rich.table import Table

    con = console()
    deg = ", ".join(f"{d:g}" for d in res["config_deg"].values())
    con.print(
        f"[bold]{v.name}[/]: mu1..mu4 = {deg} deg; mass {m['mass']:.4f} kg; cg "
        f"({', '.join(f'{c:.5f}' for c in m['cg'])}) m, body axes from the wing root leading edge"
        f"{' (held at the unswept cg)' if not cg_moves else ' (follows the wings)'}"
    )

    def matrix(title, M, fmt="{:.6e}"):
        t = Table(title=title)
        t.add_column("")
        for c in ("x", "y", "z"):
            t.add_column(c, justify="right")
        for lab, r in zip(("x", "y", "z"), M):
            t.add_row(lab, *(fmt.format(float(x)) for x in r))
        con.print(t)

    matrix("inertia tensor about the cg (kg m^2)", m["inertia"])
    mo = m["moments"]
    con.print("moments and products (kg m^2): " + ", ".join(f"{k} {mo[k]:.6e}" for k in mo))
    if mu_dot is not None:
        matrix(
            f"inertia rate at mu_dot = {', '.join(f'{d:g}' for d in res['rates_deg_s'].values())} deg/s (kg m^2/s)",
            m["inertia_rate"],
        )
