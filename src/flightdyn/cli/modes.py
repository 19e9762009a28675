"""``flightdyn modes``: trim, linearise and list the dynamic modes."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import echo_json, console
from .trim import CONFIG_HELP, condition, configuration


@app.command()
def modes(
    aircraft: str = typer.Argument(..., help="Aircraft file or bundled example name (e.g. navion-textbook)."),
    speed: Optional[str] = typer.Option(
        None,
        "--speed",
        help="Airspeed, e.g. '176 ft/s' [m/s]; a list '40,50,60' or a "
        "range 'A:B:STEP' ('100:160:20 kt') runs a speed sweep.",
    ),
    altitude: Optional[str] = typer.Option(None, "--altitude", help="Altitude, e.g. '0 m' [m] (default 0)."),
    climb_angle: Optional[str] = typer.Option(None, "--climb-angle", help="Flight-path angle [deg]."),
    bank: Optional[str] = typer.Option(None, "--bank", help="About a coordinated turn at this bank [deg]."),
    sideslip: Optional[str] = typer.Option(None, "--sideslip", help="About a steady sideslip [deg]."),
    velocity: str = typer.Option("body", "--velocity", help="Velocity states: body, angles or wind."),
    position: bool = typer.Option(False, "--position", help="Include altitude, north and east states."),
    identify: bool = typer.Option(
        False,
        "--identify",
        help="Also identify the modes from simulated doublet "
        "and pulse responses (the Navion report, eqs. 34-38, least squares).",
    ),
    shapes: bool = typer.Option(
        False,
        "--shapes",
        help="Also print the mode shapes (magnitude and phase per state, as Grant's thesis, Tables 3-4 and 3-6).",
    ),
    plot: bool = typer.Option(
        False,
        "--plot",
        help="Draw the poles in the s-plane (PNG, see --plot-file; a speed "
        "sweep: the poles against speed, root-locus style).",
    ),
    plot_file: Optional[Path] = typer.Option(
        None, "--plot-file", help="File for the s-plane plot (implies --plot; default poles.png)."
    ),
    config: Optional[str] = typer.Option(None, "--config", help=CONFIG_HELP),
    json_out: bool = typer.Option(False, "--json", help="Print the modes as JSON."),
):
    """Dynamic modes about a trim: eigenvalues, natural frequency, damping, period, time
    constant, time to half (or double) amplitude and mode shapes, named short period,
    phugoid, roll, spiral and Dutch roll; counts of unstable and oscillatory poles.

    Several speeds (--speed 40,50,60 or --speed 40:70:5) trim and linearise at each: a table
    of the eigenvalues per speed, a JSON list (one single-speed object per speed) and, with
    --plot, the poles against speed.
    """
    import numpy as np

    from ..analysis.modes import analyze
    from ..plots import plot_poles
    from ._common import output_file

    plot = plot or plot_file is not None
    plot_file = plot_file or Path("poles.png")
    if plot:
        plot_file = output_file(plot_file, "--plot-file")  # before the work: a bad path fails at once

    from ._common import load_aircraft_warned

    ac = load_aircraft_warned(aircraft)  # implausible derivatives: 'warning:' lines on stderr
    if speed is not None and any(ch in speed for ch in ",:"):
        _speed_sweep(
            ac,
            speed,
            condition(None, altitude, climb_angle, bank, sideslip, speed_required=False),
            velocity=velocity,
            position=position,
            config=configuration(ac, config),
            plot_file=plot_file if plot else None,
            json_out=json_out,
            identify=identify,
            shapes=shapes,
        )
        return
    c = condition(speed, altitude, climb_angle, bank, sideslip)
    tr, ss, ma = analyze(
        ac,
        c["speed"],
        c["altitude"],
        velocity=velocity,
        position=position,
        gamma=c["gamma"],
        bank=c["bank"],
        sideslip=c["sideslip"],
        config=configuration(ac, config),
    )
    ident = None
    if identify:
        from ..analysis.identify import identify_modes

        ident = identify_modes(ac, tr, ma)
    if plot:
        plot_poles(ma, plot_file, title=f"{ac.name}: {tr.speed:.1f} m/s, {tr.altitude:.0f} m, {tr.condition}")
    if json_out:
        d = ma.to_dict()
        out = {
            "aircraft": ac.name,
            "trim": tr.to_dict(),
            "modes": d["modes"],
            "unstable_poles": d["unstable_poles"],
            "oscillatory_poles": d["oscillatory_poles"],
            "states": d["states"],
            "coupling": ss.coupling(),
        }
        if ident is not None:
            out["identification"] = ident
        if plot:
            out["plot"] = str(plot_file)
        echo_json(out)
        return
    from rich.table import Table

    con = console()
    tab = Table(title=f"{ac.name}: modes, {tr.condition} trim at {tr.speed:.2f} m/s, {tr.altitude:.0f} m")
    for col in ("mode", "eigenvalue", "wn", "zeta", "period", "tau", "t1/2", "main"):
        tab.add_column(col, justify="left" if col in ("mode", "main") else "right", no_wrap=True)
    for m in ma.modes:
        lam = m.eigenvalue
        ev = f"{lam.real:.4g}±{lam.imag:.4g}i" if m.oscillatory else f"{lam.real:.4g}"
        th = m.time_to_half if m.time_to_half is not None else m.time_to_double
        th_s = "" if th is None else (f"{th:.3g}" if m.time_to_double is None else f"x2 {th:.3g}")
        top = max(m.shape.items(), key=lambda kv: kv[1][0])[0]
        tab.add_row(
            m.name + (" *" if m.coupled else ""),
            ev,
            f"{m.wn:.4g}",
            f"{m.zeta:.4f}" if m.oscillatory else "",
            f"{m.period:.3g}" if m.period else "",
            f"{m.time_constant:.4g}" if np.isfinite(m.time_constant) else "",
            th_s,
            top,
        )
    con.print(tab)
    con.print(
        "units: 1/s, rad/s, s; tau = -1/Re (negative: divergence); t1/2 time to half amplitude "
        "(x2: time to double); main: largest mode-shape component; * coupled mode"
    )
    if shapes:
        st = Table(title="mode shapes: magnitude / phase \\[deg] (unit-norm eigenvectors, SI units)")
        st.add_column("state", style="bold")
        shown = [m for m in ma.modes if m.wn > 0]
        for m in shown:
            st.add_column(m.name, justify="right", no_wrap=True)
        for state in ma.states:
            st.add_row(state, *(f"{m.shape[state][0]:.3f} / {m.shape[state][1]:.1f}" for m in shown))
        con.print(st)
    con.print(
        f"unstable poles: {ma.unstable_poles}   oscillatory poles: {ma.oscillatory_poles}   "
        f"long/lat coupling norm: {ss.coupling()['norm']:.2g}"
    )
    if ident is not None:
        it = Table(title="identified from simulated responses (nonlinear model)")
        for col in ("mode", "input", "channel", "method", "wn", "zeta", "sigma", "diff vs eigenvalue"):
            it.add_column(col)
        for r in ident:
            if "error" in r:
                it.add_row(r["mode"], r["input"], r["channel"], r["method"], "", "", "", r["error"][:40])
                continue
            dp = r.get("diff_percent", {})
            short = {
                "log decrement (the Navion report, eqs. 34-36)": "log decrement (the Navion report)",
                "least-squares damped sinusoid": "LS damped sinusoid",
                "least-squares exponential": "LS exponential",
                "least-squares sum of modes": "LS roll + Dutch roll",
            }.get(r["method"], r["method"])
            it.add_row(
                r["mode"],
                r["input"],
                r["channel"],
                short,
                f"{r['wn']:.4f}",
                f"{r['zeta']:.4f}" if r["eigenvalue"][1] > 0 else "",
                f"{r['eigenvalue'][0]:.4f}",
                f"{dp.get('eigenvalue', float('nan')):.2f} %",
            )
        con.print(it)
    if plot:
        con.print(f"s-plane plot written to {plot_file}")


def _eig_text(lam: complex) -> str:
    return f"{lam.real:.4g}±{abs(lam.imag):.4g}i" if lam.imag != 0.0 else f"{lam.real:.4g}"


def _speed_sweep(ac, speed_text, c, *, velocity, position, config, plot_file, json_out, identify, shapes) -> None:
    """``--speed A,B,C`` (or A:B:STEP): trim, linearise and find the modes at each speed; a
    speed that cannot be trimmed is reported on its row (and as 'error' in --json), the others
    are still computed; with none trimmable the first error is raised."""
    from ..analysis.modes import analyze
    from ..errors import FlightdynError, InputError
    from ._common import print_warnings, quantity_list

    if identify or shapes:
        raise InputError(
            "--identify and --shapes report one trim: give a single --speed with them "
            "(a speed sweep prints the eigenvalues per speed)",
            field="--speed",
        )
    speeds = quantity_list(speed_text, "speed", "--speed")
    bad = [v for v in speeds if not v > 0.0]
    if bad:
        raise InputError(file="argument", field="--speed", value=speed_text, expected="positive airspeeds")
    rows = []
    for V in speeds:
        try:
            tr, ss, ma = analyze(
                ac,
                V,
                c["altitude"],
                velocity=velocity,
                position=position,
                gamma=c["gamma"],
                bank=c["bank"],
                sideslip=c["sideslip"],
                config=config,
            )
            rows.append((V, tr, ss, ma, None))
        except FlightdynError as exc:
            rows.append((V, None, None, None, str(exc)))
    good = [r for r in rows if r[4] is None]
    if not good:
        raise FlightdynError(f"no speed of the sweep could be trimmed; at {rows[0][0]:.4g} m/s: {rows[0][4]}")
    print_warnings(f"no trim at {V:.4g} m/s: {err}" for V, *_, err in rows if err is not None)
    if plot_file is not None:
        from ..plots import plot_root_locus

        tr0 = good[0][1]
        plot_root_locus(
            [r[0] for r in good],
            [r[3] for r in good],
            plot_file,
            title=f"{ac.name}: poles against airspeed, {tr0.altitude:.0f} m, {tr0.condition} trim",
        )
    if json_out:
        out = []
        for V, tr, ss, ma, err in rows:
            if err is not None:
                out.append({"speed": V, "error": err})
                continue
            d = ma.to_dict()
            out.append(
                {
                    "speed": V,
                    "aircraft": ac.name,
                    "trim": tr.to_dict(),
                    "modes": d["modes"],
                    "unstable_poles": d["unstable_poles"],
                    "oscillatory_poles": d["oscillatory_poles"],
                    "states": d["states"],
                    "coupling": ss.coupling(),
                }
            )
        echo_json(out)
        return
    from rich.markup import escape
    from rich.table import Table

    names: list[str] = []
    for *_, ma, err in good:
        for m in ma.modes:
            if m.name not in names:
                names.append(m.name)
    con = console()
    tr0 = good[0][1]
    tab = Table(
        title=f"{ac.name}: eigenvalues against speed, {tr0.condition} trim at {tr0.altitude:.0f} m",
        caption="eigenvalues in 1/s (oscillatory: re±im i, the upper one of the pair); several real roots of "
        "one name separated by ';'",
    )
    tab.add_column(escape("speed [m/s]"), justify="right", no_wrap=True)
    for n in names:
        tab.add_column(n, justify="right", no_wrap=True)
    tab.add_column("unstable", justify="right")
    tab.add_column("note")
    for V, tr, ss, ma, err in rows:
        if err is not None:  # the reason in short (the whole message is a warning line)
            why = err.split(": ", 1)[-1].split(";")[0].split(" (")[0]
            tab.add_row(f"{V:.4g}", *([""] * len(names)), "", escape(f"no trim: {why}"))
            continue
        cells = ["; ".join(_eig_text(m.eigenvalue) for m in ma.modes if m.name == n) for n in names]
        tab.add_row(f"{V:.4g}", *cells, str(ma.unstable_poles), "")
    con.print(tab)
    if plot_file is not None:
        con.print(f"poles against speed written to {plot_file}")
