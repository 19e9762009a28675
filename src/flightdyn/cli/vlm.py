"""``flightdyn vlm GEOMETRY``: vortex-lattice forces and stability derivatives (AVL files)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import echo_json, quantity, console
from ..errors import InputError


def _panels(geom, spec: str):
    """Apply ``--panels``: 'x2' (or '2x') scales every count; 'NC,NS' sets Nchord and Nspan."""
    s = spec.strip().lower()
    try:
        if s.startswith("x") or s.endswith("x"):
            f = float(s.strip("x"))
            if not f > 0:
                raise ValueError
            surfs = []
            for srf in geom.surfaces:
                secs = tuple(
                    replace(sec, n_span=None if sec.n_span is None else max(1, round(sec.n_span * f)))
                    for sec in srf.sections
                )
                surfs.append(
                    replace(
                        srf,
                        n_chord=max(1, round(srf.n_chord * f)),
                        sections=secs,
                        n_span=None if srf.n_span is None else max(1, round(srf.n_span * f)),
                    )
                )
            return replace(geom, surfaces=tuple(surfs))
        nc, ns = (int(v) for v in s.replace("x", ",").split(","))
        if nc < 1 or ns < 1:
            raise ValueError
        return replace(geom, surfaces=tuple(replace(srf, n_chord=nc, n_span=ns) for srf in geom.surfaces))
    except ValueError:
        raise InputError(
            file="argument",
            field="--panels",
            value=spec,
            expected="a scale factor like 'x2', or 'NCHORD,NSPAN' like '8,24'",
        ) from None


def _controls(items: list[str] | None) -> dict[str, float]:
    """``--control NAME=DEGREES`` -> {name: rad} (the lattice takes SI deflections)."""
    out = {}
    for it in items or []:
        if "=" not in it:
            raise InputError(file="argument", field="--control", value=it, expected="NAME=DEGREES, e.g. elevator=-2")
        name, val = it.split("=", 1)
        try:
            out[name.strip()] = math.radians(float(val))
        except ValueError:
            raise InputError(
                file="argument", field="--control", value=it, expected="NAME=DEGREES with a number"
            ) from None
    return out


def plot_vlm(vl, res, path: Path) -> Path:
    """PNG with the lattice seen from above (panels, bound legs, control points) and the
    span loading c cl / Cref per surface."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    L = vl.lattice
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 9), gridspec_kw={"height_ratios": [3, 2]})
    polys = L.corners[:, :, [1, 0]]  # (y, x) top view, x aft downwards
    ax1.add_collection(PolyCollection(polys, facecolors="none", edgecolors="0.6", linewidths=0.4))
    for k in range(L.n):
        ax1.plot([L.rv1[k, 1], L.rv2[k, 1]], [L.rv1[k, 0], L.rv2[k, 0]], "b-", lw=0.5)
    ax1.plot(L.rc[:, 1], L.rc[:, 0], "r.", ms=1.5)
    ax1.set_xlabel("y")
    ax1.set_ylabel("x (aft)")
    ax1.invert_yaxis()
    ax1.set_aspect("equal", adjustable="datalim")
    ax1.set_title(f"{vl.geometry.title or 'lattice'}: {L.n} vortices")
    sp = res.span
    names = sorted(set(sp.surface), key=list(sp.surface).index)
    for nm in names:
        idx = [i for i, s in enumerate(sp.surface) if s == nm]
        idx.sort(key=lambda i: sp.y[i])
        ax2.plot(sp.y[idx], sp.ccl_cref[idx], ".-", label=nm)
    ax2.set_xlabel("y")
    ax2.set_ylabel("c cl / Cref")
    ax2.set_title(
        f"span loading: alpha {math.degrees(res.alpha):.2f} deg, CL {res.CL:.4f}, "
        f"CDi(Trefftz) {res.CDi_trefftz:.5f}, e {res.e:.3f}"
    )
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def _read_yaml(p: Path):
    from ..io.strict_yaml import load_yaml

    try:
        return load_yaml(p.read_text(encoding="utf-8"), str(p))
    except Exception:
        return None


def bundled_lattices() -> list[str]:
    """Names of the bundled examples that have a vortex-lattice geometry: AVL files, YAML
    geometries (``surfaces:``) and aircraft with ``aerodynamics: {model: vlm}``."""
    from ..examples import list_examples

    out = []
    for name, (path, _) in list_examples().items():
        if path.suffix == ".avl":
            out.append(name)
            continue
        data = _read_yaml(path)
        aero = data.get("aerodynamics") if isinstance(data, dict) else None
        if isinstance(data, dict) and ("surfaces" in data or (isinstance(aero, dict) and aero.get("model") == "vlm")):
            out.append(name)
    return out


def _geometry_path(name: str):
    """An aircraft file with ``aerodynamics: {model: vlm, geometry: ...}`` stands for its geometry;
    an aircraft file with other aerodynamics is refused with the bundled files that have one."""
    from ..examples import resolve

    try:
        p = resolve(name, kind="geometry file")
    except Exception:
        return name
    if p.suffix in (".yaml", ".yml"):
        data = _read_yaml(p)
        aero = data.get("aerodynamics") if isinstance(data, dict) else None
        if isinstance(aero, dict) and aero.get("model") == "vlm" and isinstance(aero.get("geometry"), str):
            g = Path(aero["geometry"])
            return str(g if g.is_absolute() else p.parent / g)
        if isinstance(aero, dict) and "surfaces" not in data:
            model = aero.get("model", "derivatives")
            who = f"{p.name} ({data['name']})" if isinstance(data.get("name"), str) else p.name
            raise InputError(
                f"{who} has no vortex-lattice geometry: its aerodynamics are 'model: {model}', not "
                f"'model: vlm' with a geometry file (aerodynamics.geometry), so there is no lattice to solve. "
                f"Give an AVL file, a YAML geometry or an aircraft with 'model: vlm'; bundled ones: "
                f"{', '.join(bundled_lattices())} (the morphing MAV's lattice at a configuration: "
                f"flightdyn geometry morphing-mav --config 0,0,0,0 --avl mav.avl)",
                file=str(p),
                field="aerodynamics.geometry",
                value=None,
                expected="a vortex-lattice geometry (aerodynamics: {model: vlm, geometry: FILE.avl})",
            )
    return name


@app.command()
def vlm(
    geometry: str = typer.Argument(
        ...,
        help="AVL .avl file, YAML geometry, or a bundled example (e.g. vlm-uav.avl), or an aircraft YAML with 'model: vlm'.",
    ),
    alpha: str = typer.Option(
        "0",
        "--alpha",
        help="Angle of attack [deg] (a unit such as '0.05 rad' is accepted); "
        "a list '0,2,4' or a range 'A:B:STEP' ('-4:12:2 deg') runs a sweep.",
    ),
    beta: str = typer.Option("0", "--beta", help="Sideslip [deg]."),
    mach: Optional[float] = typer.Option(None, "--mach", help="Mach number (default: the file's)."),
    p: float = typer.Option(0.0, "--p", help="Roll rate p'b/2V (stability axes, as AVL)."),
    q: float = typer.Option(0.0, "--q", help="Pitch rate qc/2V."),
    r: float = typer.Option(0.0, "--r", help="Yaw rate r'b/2V (stability axes)."),
    control: Optional[list[str]] = typer.Option(None, "--control", "-d", help="NAME=DEGREES deflection (repeatable)."),
    panels: Optional[str] = typer.Option(
        None, "--panels", help="Panelling: 'x2' scales all counts, 'NC,NS' sets Nchord,Nspan."
    ),
    json_out: bool = typer.Option(
        False,
        "--json",
        help="Print CL, CD, CDi, CDi_trefftz, CY, Cl, Cm, Cn, e, Xnp, derivatives as JSON "
        "(a sweep: a list of those, one per alpha).",
    ),
    plot: Optional[Path] = typer.Option(
        None,
        "--plot",
        help="Write a PNG of the panels and the span loading to this path (a sweep: CL, CD and Cm against alpha).",
    ),
):
    """Vortex-lattice solution AVL-style: forces in stability axes, derivatives per radian.

    Rates are nondimensional (p'b/2V, qc/2V, r'b/2V), controls in degrees (AVL control
    units).  Derivatives are named as AVL names them (CLa, Cmq, Clp, Cnb, ...; controls as
    CLd1.. and by name); Cl, Cn are stability-axis moments, body-axis values under "body".
    Several angles of attack (--alpha 0,2,4 or --alpha -4:12:2) solve the same lattice at
    each: a table of the coefficients against alpha, and with --plot their curves.
    """
    from ..aero.vlm import VortexLattice, load_geometry
    from ._common import output_file, print_warnings, quantity_list, recorded_warnings

    if plot is not None:
        plot = output_file(plot, "--plot")  # before the work: a bad path fails at once
    if any(c in beta for c in ",:"):
        raise InputError(
            file="argument",
            field="--beta",
            value=beta,
            expected="one sideslip angle (sweeps run over --alpha: --alpha 0,2,4 or -4:12:2)",
        )
    with recorded_warnings() as said:
        geom = load_geometry(_geometry_path(geometry))
        if panels:
            geom = _panels(geom, panels)
        alphas = quantity_list(alpha, "angle", "--alpha", default_unit="deg")
        b = quantity(beta, "angle", "--beta", default_unit="deg")
        for name, v in (("--p", p), ("--q", q), ("--r", r)):
            if not math.isfinite(v):
                raise InputError(file="argument", field=name, value=v, expected="a finite number")
        vl = VortexLattice(geom, mach=mach)
        ctl = _controls(control)
    said = list(dict.fromkeys(list(geom.warnings) + said))
    rows, points = [], []
    for a in alphas:
        with recorded_warnings() as here:  # outside the lattice's range (large angles, high Mach)
            res = vl.solve(alpha=a, beta=b, p=p, q=q, r=r, controls=ctl)
        d = res.to_dict()
        out = {k: d[k] for k in ("CL", "CD", "CDi", "CDi_trefftz", "CY", "Cl", "Cm", "Cn", "e", "Xnp")}
        out.update(
            {
                "alpha_deg": d["alpha_deg"],
                "beta_deg": d["beta_deg"],
                "mach": d["mach"],
                "static_margin": d["static_margin"],
                "vortices": vl.lattice.n,
                "derivatives": d["derivatives"],
                "controls": d["controls"],
                "body": d["body"],
                "body_derivatives": d["body_derivatives"],
                "warnings": list(dict.fromkeys(said + here)),
            }
        )
        rows.append((res, d, out))
        points.append(out)
    print_warnings(dict.fromkeys(w for o in points for w in o["warnings"]))  # 'warning:' lines on stderr
    if len(alphas) > 1:
        _print_sweep(geometry, geom, vl, rows, plot, json_out)
        return
    res, d, out = rows[0]
    if plot is not None:
        out["plot"] = str(plot_vlm(vl, res, plot))
    if json_out:
        out["span"] = d["span"]
        echo_json(out)
        return
    from rich.table import Table

    con = console()
    t = Table(
        title=f"{geom.title or geometry}: {vl.lattice.n} vortices, alpha {d['alpha_deg']:.3f} deg, "
        f"beta {d['beta_deg']:.3f} deg, Mach {res.mach:.3f}"
    )
    t.add_column("quantity")
    t.add_column("value", justify="right")
    for k in ("CL", "CD", "CDi", "CDi_trefftz", "CY", "Cl", "Cm", "Cn", "e", "Xnp", "static_margin"):
        t.add_row(k, f"{out[k]:.6g}" if out[k] is not None else "-")
    con.print(t)
    dt = Table(title="stability derivatives (per rad; rates p'b/2V, qc/2V, r'b/2V; Cl, Cn stability axes)")
    dt.add_column("")
    for v in ("a", "b", "p", "q", "r"):
        dt.add_column(v, justify="right")
    for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn"):
        dt.add_row(c, *(f"{res.derivatives[c + v]:.5g}" for v in ("a", "b", "p", "q", "r")))
    con.print(dt)
    if res.controls:
        ct = Table(title="control derivatives (per rad of control variable)")
        ct.add_column("control")
        for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn"):
            ct.add_column(c, justify="right")
        for name, vals in res.controls.items():
            ct.add_row(name, *(f"{vals[c]:.5g}" for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn")))
        con.print(ct)
    if plot is not None:
        con.print(f"wrote {out['plot']}")


#: the columns of the sweep table (stability axes; derivatives per rad)
SWEEP_COLUMNS = ("CL", "CD", "CDi_trefftz", "Cm", "CY", "Cl", "Cn", "e", "CLa", "Cma", "Xnp")


def _print_sweep(name, geom, vl, rows, plot, json_out) -> None:
    """The output of an alpha sweep: a JSON list (one single-angle object per alpha), or a
    table; with --plot, CL, CD and Cm against alpha."""
    points = [out for _, _, out in rows]
    if plot is not None:
        from ..plots import plot_vlm_sweep

        first = rows[0][0]
        plot_vlm_sweep(
            [o["alpha_deg"] for o in points],
            {k: [o[k] for o in points] for k in ("CL", "CD", "Cm")},
            plot,
            title=f"{geom.title or name}: {vl.lattice.n} vortices, beta {math.degrees(first.beta):.3g} deg, "
            f"Mach {first.mach:.3g}",
        )
    if json_out:
        echo_json(points)
        return
    from rich.markup import escape
    from rich.table import Table

    con = console()
    t = Table(
        title=f"{geom.title or name}: {vl.lattice.n} vortices, alpha sweep, beta {points[0]['beta_deg']:.3f} deg, "
        f"Mach {points[0]['mach']:.3f}",
        caption="stability axes (Cl, Cn as AVL's Cl', Cn'); CLa, Cma per rad; Xnp as the geometry's length unit",
    )
    t.add_column(escape("alpha [deg]"), justify="right")
    for c in SWEEP_COLUMNS:
        t.add_column(c, justify="right")
    for o in points:
        vals = [o["derivatives"][c] if c in ("CLa", "Cma") else o[c] for c in SWEEP_COLUMNS]
        t.add_row(f"{o['alpha_deg']:.3f}", *("-" if v is None else f"{v:.5g}" for v in vals))
    con.print(t)
    if plot is not None:
        con.print(f"wrote {plot}")
