"""``flightdyn mission dive|turn VEHICLE``: the window missions of the morphing MAV
(docs/missions.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import console, echo_json

_SCHEDULES = ("fast", "slow", "continuous", "swept", "straight", "all")


@app.command()
def mission(
    kind: str = typer.Argument(..., help="The mission: dive or turn."),
    vehicle: str = typer.Argument(
        "morphing-mav",
        help="Morphing vehicle file (YAML with a 'morphing:' section) or bundled example (morphing-mav).",
    ),
    schedule: str = typer.Option(
        "fast",
        "--schedule",
        "-s",
        help="Morphing variant: fast, slow (stepped, 5 deg steps with a short or long dwell), continuous, swept (fixed swept configuration), straight (fixed unswept), or all.",
    ),
    no_inertia_rates: bool = typer.Option(
        False,
        "--no-inertia-rates",
        help="Leave out the I_dot w term of the moment equation (compare with and without it).",
    ),
    compare_inertia: bool = typer.Option(
        False,
        "--compare-inertia",
        help="Fly each variant with and without the inertia-rate term and report the difference of the paths.",
    ),
    lpv: bool = typer.Option(
        False,
        "--lpv",
        help="Also fly the thesis's linear-parameter-varying form (one linear model per configuration, trim re-referencing) and compare.",
    ),
    mission_file: Optional[Path] = typer.Option(
        None, "--file", "-f", help="A mission file (YAML) instead of the bundled one of KIND."
    ),
    json_out: bool = typer.Option(
        False,
        "--json",
        help="Print the outcome as JSON (outcome, miss_distance [m], the history files, the controller gains).",
    ),
    plot: bool = typer.Option(
        False, "--plot", help="Also write trajectory.png (X, Y, H) and histories.png into --out."
    ),
    out: Path = typer.Option(
        Path("mission"), "--out", "-o", help="Folder for the histories (CSV), summary.json and the plots."
    ),
):
    """Fly a window mission of the morphing MAV: the dive (sweep back to dive 10 m, back to
    nominal for the window) or the coordinated turn (equal-but-opposite asymmetric sweep,
    270 deg), with the controllers designed on the package's linear models.

    The outcome is hit-window, hit-building or miss; miss_distance is the distance of the
    path from the window centre where it crosses the window's plane.  The nonlinear 6-DOF
    flight uses the inertia I(t) and its rate I_dot(t) of the moving wing masses and the
    vortex-lattice aerodynamics tabulated over the sweep (Grant's thesis, secs. 3.4.4-3.4.5).
    """
    from ..errors import InputError
    from ..morphing import load_vehicle
    from ..morphing.mission import MISSIONS, design, fly, load_mission
    from ..morphing.plot import plot_mission_histories, plot_mission_path
    from ._common import output_folder

    if kind not in MISSIONS:
        raise InputError(file="argument", field="KIND", value=kind, expected="dive or turn")
    if schedule not in _SCHEDULES:
        raise InputError(file="argument", field="--schedule", value=schedule, expected=", ".join(_SCHEDULES))
    if no_inertia_rates and compare_inertia:
        raise InputError(
            file="argument",
            field="--no-inertia-rates",
            value="with --compare-inertia",
            expected="one of the two (--compare-inertia flies both)",
        )
    m = load_mission(str(mission_file) if mission_file is not None else kind)
    if m.kind != kind:
        raise InputError(file=m.file, field="mission", value=m.kind, expected=f"a {kind} mission (the command's KIND)")
    variants = [v for v in _SCHEDULES[:-1] if v in m.schedules] if schedule == "all" else [schedule]
    for v in variants:
        if v not in m.schedules:
            raise InputError(
                file=m.file,
                field="schedules",
                value=v,
                expected="a variant the mission file defines: " + ", ".join(m.schedules),
            )
    folder = output_folder(out)
    v = load_vehicle(vehicle)
    con = console()
    with con.status("trimming the configuration nodes and designing the controller ..."):
        des = design(m, v=v)
    runs = []
    rates = [True, False] if compare_inertia else [not no_inertia_rates]
    for var in variants:
        for ir in rates:
            runs.append(fly(m, var, inertia_rates=ir, des=des))
            if lpv:
                runs.append(fly(m, var, inertia_rates=ir, des=des, model="lpv"))
    from ..results import TimeHistory

    entries = []
    for r in runs:
        name = f"history_{r.variant}{'_lpv' if r.model == 'lpv' else ''}{'' if r.inertia_rates else '_no_inertia_rates'}.csv"
        TimeHistory(r.t, r.channels, r.units).to_csv(folder / name)
        e = r.to_dict()
        e["history"] = name
        e["flight_wall_time"] = r.flight_seconds
        entries.append(e)
    if compare_inertia:
        import numpy as np

        for var in variants:
            a = next(r for r in runs if r.variant == var and r.inertia_rates and r.model == "nonlinear")
            b = next(r for r in runs if r.variant == var and not r.inertia_rates and r.model == "nonlinear")
            n = min(len(a.t), len(b.t))
            diff = float(np.max(np.linalg.norm(a.position[:n] - b.position[:n], axis=1)))
            for e in entries:
                if e["variant"] == var and e["model"] == "nonlinear":
                    e["inertia_rate_path_difference"] = diff
    files = {"histories": [e["history"] for e in entries], "summary": "summary.json"}
    if plot:
        files["trajectory"] = plot_mission_path(runs, folder / "trajectory.png").name
        files["histories_plot"] = plot_mission_histories(runs, folder / "histories.png").name
    first = entries[0]
    summary = {
        "mission": m.name,
        "kind": m.kind,
        "file": m.file,
        "vehicle": v.name,
        "outcome": first["outcome"],
        "miss_distance": first["miss_distance"],
        "histories": files["histories"],
        "files": files,
        "window": first["window"],
        "controller": first["controller"],
        "runs": entries,
    }
    from ._common import _jsonable
    import json

    (folder / "summary.json").write_text(json.dumps(_jsonable(summary), indent=2))
    if json_out:
        echo_json(summary)
        return
    from rich.table import Table

    c = summary["controller"]
    if m.kind == "dive":
        for k in ("nominal", "swept"):
            g = c[k]
            con.print(
                f"gain set {k} (d = {g['config_deg']:g} deg, {g['speed']:.2f} m/s): Kw {g['Kw']:.4g} rad/(m/s), "
                f"Kq {g['Kq']:.4g} s, Ki {g['Ki']:.4g}, feedforward k {g['k']:.4g} s"
            )
        con.print(
            f"outer loop: F = {c['filter_gain']:.4g} rad/m / ({c['filter_tau']:.4g} s * s + 1), "
            f"Z = {c['Z']:.4g} 1/s, switch at d = {c['switch_deg']:g} deg; command {c['altitude_command']:g} m"
        )
    else:
        con.print(
            f"turn regulator: LQR per node on {', '.join(c['states'])} -> {', '.join(c['controls'])}; "
            "spiral-like pole open / closed loop [1/s]: "
            + ", ".join(f"{k:g} deg: {v[0]:+.3f} / {v[1]:+.2f}" for k, v in c["spiral"].items())
        )
    t = Table(title=f"{m.name} mission ({m.file}): window {m.window.size:g} m on '{m.window.building}'")
    for col in ("variant", "model", "I_dot", "outcome", "miss distance [m]", "closest [m]", "impact t [s]", "history"):
        t.add_column(col)
    for e in entries:
        md = "-" if e["miss_distance"] is None else f"{e['miss_distance']:.3f}"
        ti = "-" if e["impact_time"] is None else f"{e['impact_time']:.2f}"
        t.add_row(
            e["variant"],
            e["model"],
            "on" if e["inertia_rates"] else "off",
            e["outcome"],
            md,
            f"{e['closest_approach']:.3f}",
            ti,
            e["history"],
        )
    con.print(t)
    if compare_inertia:
        for e in entries:
            if "inertia_rate_path_difference" in e and e["inertia_rates"]:
                con.print(
                    f"{e['variant']}: the inertia-rate term moves the path by at most "
                    f"{100 * e['inertia_rate_path_difference']:.2f} cm"
                )
    con.print(f"wrote {folder}/summary.json" + (", trajectory.png, histories.png" if plot else ""))
