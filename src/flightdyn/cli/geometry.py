"""``flightdyn geometry VEHICLE --config MU1,MU2,MU3,MU4``: the morphing vehicle's planform
and reference quantities at one sweep configuration (docs/morphing.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import console, echo_json


def parse_config_option(text: str, v) -> tuple:
    """``--config MU1,MU2,MU3,MU4`` (degrees, or values with units) -> radians; errors name
    the option and the angle."""
    from ..morphing.vehicle import parse_config

    return parse_config(text, unit="deg", joint_range=v.joint_range, field="--config")


@app.command()
def geometry(
    vehicle: str = typer.Argument(
        ..., help="Morphing vehicle file (YAML with a 'morphing:' section) or bundled example (morphing-mav)."
    ),
    config: str = typer.Option(
        "0,0,0,0",
        "--config",
        "-c",
        help="Sweep angles MU1,MU2,MU3,MU4 [deg]: right inboard, right outboard (from its inboard section), left inboard, left outboard; + swept back; each within the joint range (+/-30 deg).",
    ),
    json_out: bool = typer.Option(False, "--json", help="Print span, chord, area (SI) and the planform as JSON."),
    avl: Optional[Path] = typer.Option(None, "--avl", help="Write the configuration as an AVL geometry file."),
    plot: bool = typer.Option(False, "--plot", help="Write planform.png (top view) into --out."),
    out: Path = typer.Option(Path("out"), "--out", "-o", help="Folder for --plot."),
):
    """Geometry of a morphing vehicle at a sweep configuration: reference span, chord and area, planform, AVL file.

    Reference quantities as the thesis's AVL runs carry them: span tip to tip of the
    leading-edge spars, area of the planform (rigid sections plus the feather fans that fill
    the joint gaps), chord = mean aerodynamic chord.  Coordinates are AVL geometry axes
    (x aft, y right, z up; origin at the wing root leading edge), metres.
    """
    import math
    from ..morphing import lattice_geometry, load_vehicle, planform, reference_cg, write_avl

    v = load_vehicle(vehicle)
    mu = parse_config_option(config, v)
    p = planform(v, mu)
    deg = [round(math.degrees(m), 10) for m in mu]
    cg_avl = reference_cg(v, axes="avl")
    geom = lattice_geometry(mu, v)
    res = {
        "vehicle": v.name,
        "config_deg": dict(zip(("mu1", "mu2", "mu3", "mu4"), deg)),
        "span": p.span,
        "chord": p.chord,
        "area": p.area,
        "units": {"span": "m", "chord": "m", "area": "m^2", "coordinates": "m"},
        "axes": "AVL geometry axes: x aft, y right, z up; origin at the wing root leading edge on the centreline",
        "moment_reference": cg_avl.tolist(),
        "planform": p.to_dict(),
        "tails": {
            "horizontal": {
                "span": v.htail.span,
                "chord": v.htail.chord,
                "x_le": v.htail.x_le,
                "z": v.htail.z,
                "incidence_deg": math.degrees(v.htail.incidence),
            },
            "vertical": {"height": v.vtail.span, "chord": v.vtail.chord, "x_le": v.vtail.x_le, "z_root": v.vtail.z},
        },
        "fuselage": {
            "length": v.fuselage.length,
            "width": v.fuselage.width,
            "x_nose": v.fuselage.x_nose,
            "in_lattice": False,
        },
        "lattice": {
            "surfaces": [s.name for s in geom.surfaces],
            "wing_sections": len(geom.surfaces[0].sections),
            "controls": list(geom.control_names),
        },
    }
    sym = abs(deg[0] - deg[2]) < 1e-9 and abs(deg[1] - deg[3]) < 1e-9
    from ..morphing.data import table_3_1

    row = table_3_1().get((round(deg[0], 9), round(deg[1], 9))) if sym else None
    if row is not None:
        res["thesis_table_3_1"] = {
            **row,
            "source": "Grant, Modeling and Dynamic Analysis of a Multi-Joint "
            "Morphing Aircraft, M.S. thesis, University of Florida, 2009, "
            "Table 3-1 (restored)",
        }
    if avl is not None:
        res["avl"] = str(write_avl(mu, avl, v))
    if plot:
        from ..morphing.plot import plot_planform

        res["plot"] = str(plot_planform(v, p, Path(out) / "planform.png", cg=cg_avl))
    if json_out:
        echo_json(res)
        return
    from rich.table import Table

    con = console()
    t = Table(title=f"{v.name}: mu1..mu4 = {', '.join(f'{d:g}' for d in deg)} deg")
    t.add_column("quantity")
    t.add_column("value", justify="right")
    t.add_column("unit")
    if row is not None:
        t.add_column("thesis Table 3-1", justify="right")
    rows = [
        ("reference span", p.span * 100, "cm", "span", 100),
        ("reference chord (MAC)", p.chord * 100, "cm", "chord", 100),
        ("reference area", p.area * 1e4, "cm^2", "area", 1e4),
    ]
    for label, val, unit, key, f in rows:
        cells = [label, f"{val:.2f}", unit]
        if row is not None:
            cells.append(f"{row[key] * f:.2f}")
        t.add_row(*cells)
    con.print(t)
    j = Table(title="joints and sections (AVL axes: x aft, y right; cm)")
    for c in ("side", "shoulder (x, y)", "elbow (x, y)", "tip (x, y)", "inboard sweep", "outboard sweep"):
        j.add_column(c, justify="right")
    for s in (p.right, p.left):
        j.add_row(
            s.side,
            *(f"({q[0] * 100:.2f}, {q[1] * 100:.2f})" for q in (s.shoulder, s.elbow, s.tip)),
            f"{math.degrees(s.inboard_sweep):.1f} deg",
            f"{math.degrees(s.outboard_sweep):.1f} deg",
        )
    con.print(j)
    con.print(
        f"lattice: {', '.join(res['lattice']['surfaces'])}; {res['lattice']['wing_sections']} wing sections; "
        f"controls {', '.join(res['lattice']['controls'])}; moment reference (fixed cg) x {cg_avl[0] * 100:.2f} cm, "
        f"z {cg_avl[2] * 100:.2f} cm"
    )
    for k in ("avl", "plot"):
        if k in res:
            con.print(f"wrote {res[k]}")
