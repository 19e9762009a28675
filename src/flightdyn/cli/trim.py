"""``flightdyn trim``: steady flight conditions of the nonlinear model.

Also holds the option parsing shared by ``linearize`` and ``modes`` (:func:`condition`).
Speeds and altitudes accept units and are SI by default ('176 ft/s', '0 m', 53.6);
angles accept units and are **degrees** by default ('5', '0.1 rad'); thrust is N by default
('180 lbf').
"""

from __future__ import annotations

from typing import Optional

import typer

from . import app
from ._common import echo_json, quantity, console


def condition(
    speed, altitude, climb_angle, bank, sideslip, turn_rate=None, load_factor=None, *, speed_required=True
) -> dict:
    """Parse the flight-condition options into SI keyword arguments of ``trim``; a speed
    marked CAS or EAS ('120 kt CAS') is converted to the true airspeed at the altitude (ISA)."""
    from ..atmosphere import parse_airspeed, true_airspeed
    from ..errors import InputError

    V, kind = (
        parse_airspeed(speed, field="--speed", file="argument", bare_is_si=True) if speed is not None else (None, "TAS")
    )
    out = {
        "speed": V,
        "altitude": quantity(altitude, "length", "--altitude") if altitude is not None else 0.0,
        "gamma": quantity(climb_angle, "angle", "--climb-angle", "deg") if climb_angle is not None else 0.0,
        "bank": quantity(bank, "angle", "--bank", "deg"),
        "sideslip": quantity(sideslip, "angle", "--sideslip", "deg"),
        "turn_rate": quantity(turn_rate, "angular_rate", "--turn-rate", "deg/s"),
        "load_factor": quantity(load_factor, "dimensionless", "--load-factor"),
    }
    if speed_required and out["speed"] is None:
        raise InputError("--speed is required (e.g. --speed '176 ft/s')", field="--speed")
    if V is not None and kind != "TAS":
        out["speed"] = float(true_airspeed(V, out["altitude"], kind))
    return out


def configuration(ac, text):
    """``--config``: the configuration (morphing) variables of ``ac`` (for the morphing MAV the
    sweep angles MU1,MU2,MU3,MU4 in degrees); None when not given."""
    if text is None:
        return None
    from ..morphing.aircraft import config_option

    return config_option(ac, text)


CONFIG_HELP = (
    "Configuration of a morphing aircraft: sweep angles MU1,MU2,MU3,MU4 [deg] of morphing-mav "
    "(right inboard, right outboard from its inboard section, left inboard, left outboard; + swept "
    "back; within +/-30 deg)."
)


def _fmt_trim(tr, title: str):
    from rich.table import Table

    tab = Table(title=title, show_header=True)
    tab.add_column("quantity", style="bold")
    tab.add_column("value", justify="right")
    tab.add_column("unit")
    d = tr.to_dict()
    rows = [
        ("condition", d["condition"], ""),
        ("airspeed", f"{tr.speed:.3f}", "m/s"),
        ("altitude", f"{tr.altitude:.1f}", "m"),
        ("alpha", f"{d['alpha_deg']:.4f}", "deg"),
        ("beta", f"{d['beta_deg']:.4f}", "deg"),
        ("theta", f"{d['theta_deg']:.4f}", "deg"),
        ("phi (bank)", f"{d['phi_deg']:.4f}", "deg"),
        ("flight-path angle", f"{d['gamma_deg']:.4f}", "deg"),
        ("turn rate", f"{d['turn_rate_deg_s']:.4f}", "deg/s"),
        ("climb rate", f"{tr.climb_rate:.3f}", "m/s"),
        ("load factor", f"{tr.load_factor:.4f}", ""),
        ("thrust", f"{tr.thrust:.2f}", "N"),
        ("drag", f"{tr.drag:.2f}", "N"),
        ("lift", f"{tr.lift:.2f}", "N"),
    ]
    for k, v in d["controls"].items():  # elevator_deg [deg], throttle (a fraction 0..1)
        name, unit = (k[:-4], "deg") if k.endswith("_deg") else (k, "0..1")
        rows.append((name, f"{v:.4f}", unit))
    rows.append(("residual norm", f"{d['residual_norm']:.2e}", "m/s^2, rad/s^2"))
    for r in rows:
        tab.add_row(*r)
    return tab


def _plot_drag_curve(res, path, title):
    """Required thrust (= drag along the path in level flight) against airspeed with the
    thrust line and the trims found (Grant's thesis, Figs. 3-29 and 3-38)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ok = np.isfinite(res.required_thrust)
    ax.plot(res.speeds[ok], res.required_thrust[ok], "-", label="required thrust (trim)")
    if res.thrust is not None:
        ax.axhline(res.thrust, color="k", ls="--", lw=1, label=f"thrust {res.thrust:.4g} N")
    for tr, lab in ((res.fast, "fast branch"), (res.slow, "slow branch")):
        if tr is not None:
            ax.plot([tr.speed], [tr.thrust], "o", label=f"{lab}: {tr.speed:.2f} m/s")
    ax.set_xlabel("airspeed [m/s]")
    ax.set_ylabel("thrust [N]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


@app.command()
def trim(
    aircraft: str = typer.Argument(..., help="Aircraft file or bundled example name (e.g. navion-textbook)."),
    speed: Optional[str] = typer.Option(
        None,
        "--speed",
        help="Airspeed, e.g. '176 ft/s' [m/s], true unless marked CAS or EAS ('120 kt CAS', ISA); not with --thrust.",
    ),
    altitude: Optional[str] = typer.Option(None, "--altitude", help="Altitude, e.g. '5000 ft' [m] (default 0)."),
    climb_angle: Optional[str] = typer.Option(None, "--climb-angle", help="Flight-path angle [deg]."),
    bank: Optional[str] = typer.Option(None, "--bank", help="Coordinated turn at this bank angle [deg]."),
    turn_rate: Optional[str] = typer.Option(None, "--turn-rate", help="Coordinated turn at this turn rate [deg/s]."),
    load_factor: Optional[str] = typer.Option(None, "--load-factor", help="Coordinated turn at this load factor."),
    sideslip: Optional[str] = typer.Option(None, "--sideslip", help="Steady-heading sideslip [deg]."),
    thrust: Optional[str] = typer.Option(
        None, "--thrust", help="Constant-thrust trim: find the airspeeds where drag = this thrust, e.g. '400 lbf' [N]."
    ),
    throttle: Optional[float] = typer.Option(
        None, "--throttle", help="Constant-throttle trim (0..1): find the airspeeds where the aircraft trims."
    ),
    max_sideslip: bool = typer.Option(
        False, "--max-sideslip", help="Find the largest trimmable sideslip with every surface within --limit."
    ),
    limit: str = typer.Option("15", "--limit", help="Surface limit for --max-sideslip [deg] (Grant's thesis uses 15)."),
    plot: Optional[str] = typer.Option(
        None,
        "--plot",
        help="With --thrust/--throttle: write the required-thrust (drag) curve and the thrust line to this PNG.",
    ),
    config: Optional[str] = typer.Option(None, "--config", help=CONFIG_HELP),
    json_out: bool = typer.Option(False, "--json", help="Print the result as JSON."),
):
    """Trim an aircraft: level, climb, coordinated turn, steady sideslip, constant thrust,
    or the largest trimmable sideslip.  A trim that cannot exist exits with code 2 and names
    the violated constraint and the nearest achievable value."""
    import numpy as np

    from ..analysis import trim as T
    from ..errors import InputError

    from ._common import load_aircraft_warned

    constant = thrust is not None or throttle is not None
    if plot and not constant:
        raise InputError(
            "--plot draws the required-thrust (drag) curve of a constant-thrust trim: give it "
            "with --thrust or --throttle",
            field="--plot",
        )
    # the options first: a missing --speed is said before the aircraft is built (which loads
    # or, on a first run, compiles the aero kernel)
    c = condition(speed, altitude, climb_angle, bank, sideslip, turn_rate, load_factor, speed_required=not constant)
    ac = load_aircraft_warned(aircraft)  # implausible derivatives: 'warning:' lines on stderr
    cfg = configuration(ac, config)
    if constant:
        if c["speed"] is not None:
            raise InputError(
                "--speed and --thrust/--throttle exclude each other: a constant-thrust trim finds the speed",
                field="--speed",
            )
        if c["sideslip"] is not None or c["turn_rate"] is not None or c["load_factor"] is not None:
            raise InputError("a constant-thrust trim takes --climb-angle and --bank only", field="--thrust")
        res = T.trim_constant_thrust(
            ac,
            c["altitude"],
            thrust=quantity(thrust, "force", "--thrust"),
            throttle=throttle,
            gamma=c["gamma"],
            bank=c["bank"],
            config=cfg,
        )
        if plot:
            _plot_drag_curve(res, plot, f"{ac.name}, {c['altitude']:.0f} m")
            typer.echo(f"drag curve written to {plot}", err=True)
        if json_out:
            echo_json({"aircraft": ac.name, **res.to_dict()})
            return
        con = console()
        for name, tr in (("fast (front side)", res.fast), ("slow (back side)", res.slow)):
            if tr is None:
                con.print(f"[bold]{name}[/]: no trim on this branch above the stall speed")
            else:
                con.print(_fmt_trim(tr, f"{ac.name}: constant-thrust trim, {name} branch"))
        return
    if max_sideslip:
        lim = quantity(limit, "angle", "--limit", "deg")
        if not 0 < lim < np.pi / 2:
            from ..errors import InputError

            raise InputError(
                file="argument", field="--limit", value=limit, expected="a surface limit between 0 and 90 deg"
            )
        res = T.max_sideslip(ac, c["speed"], c["altitude"], limit=lim, config=cfg)
        if json_out:
            echo_json({"aircraft": ac.name, **res.to_dict()})
            return
        con = console()
        con.print(
            f"largest trimmable sideslip: [bold]{np.degrees(res.beta):.2f} deg[/] "
            f"(saturating: {res.saturating}, surface limit +/-{np.degrees(lim):.1f} deg)"
        )
        if res.trim is not None:
            con.print(_fmt_trim(res.trim, f"{ac.name}: trim at the largest sideslip"))
        return
    tr = T.trim(
        ac,
        c["speed"],
        c["altitude"],
        gamma=c["gamma"],
        bank=c["bank"],
        sideslip=c["sideslip"],
        turn_rate=c["turn_rate"],
        load_factor=c["load_factor"],
        config=cfg,
    )
    if json_out:
        echo_json({"aircraft": ac.name, **tr.to_dict()})
        return
    console().print(_fmt_trim(tr, f"{ac.name}: {tr.condition} trim"))
