"""``flightdyn spin`` (TM-4009 component tables) and ``flightdyn spin-modes`` (equilibrium spins)."""

from __future__ import annotations

import math

import csv
import json
from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import echo_json, output_folder
from ..errors import InputError


def controls_text(controls_deg: dict) -> str:
    """'elevator -25.0 deg, rudder -25.0 deg, aileron +0.0 deg' from {name: deg}."""
    return ", ".join(f"{k} {float(v):+.1f} deg" for k, v in controls_deg.items())


def spin_sense(omegas) -> str:
    """The spin direction of a table: omega b/2U > 0 is a right spin, < 0 a left spin."""
    right = any(w > 0 for w in omegas)
    left = any(w < 0 for w in omegas)
    if right and left:
        return "right spin for omega > 0, left for omega < 0"
    return "left spin" if left else "right spin"


def _floats(text: Optional[str], name: str, default):
    if text is None:
        return list(default)
    out = []
    for tok in text.replace(";", ",").split(","):
        tok = tok.strip()
        if not tok:
            continue
        try:
            val = float(tok)
        except ValueError:
            val = float("nan")
        if not math.isfinite(val):
            raise InputError(
                file="argument",
                field=name,
                value=tok,
                expected="a comma-separated list of finite numbers, e.g. 30,45,60,90",
            )
        out.append(val)
    if not out:
        raise InputError(file="argument", field=name, value=text, expected="at least one number")
    return out


@app.command()
def spin(
    aircraft: str = typer.Argument(
        ..., help="Aircraft file with aerodynamics.spin_geometry, or a bundled example (model-a)."
    ),
    tail: int = typer.Option(4, "--tail", help="Tail arrangement (model A: 3, 4 or 5)."),
    config: Optional[list[str]] = typer.Option(
        None, "--config", help="Build-up(s) to report: B BW BH BV BWH BWV BHV BWHV (default all)."
    ),
    alpha: Optional[str] = typer.Option(
        None, "--alpha", help="Angles of attack [deg], comma-separated (default 30,45,60,90)."
    ),
    omega: Optional[str] = typer.Option(
        None,
        "--omega",
        help="Reduced spin rates Omega b/2U, comma-separated (default 0,0.1,...,0.9; negative = left spin).",
    ),
    strips: Optional[int] = typer.Option(
        None, "--strips", help="Strips for wing, tail and body (default: the file's, 25)."
    ),
    json_out: bool = typer.Option(
        False, "--json", help="Print {tail, alpha_deg, omega, components, configurations} as JSON."
    ),
    out: Optional[Path] = typer.Option(
        None,
        "--out",
        "-o",
        help="Write spin_tailN.csv and spin_tailN.json, N the --tail number (e.g. spin_tail4.csv), and the plots into this folder.",
    ),
    plot: bool = typer.Option(
        False, "--plot", help="Write PNGs (build-ups vs omega, static body, shielded area) into --out (default ./out)."
    ),
):
    """Rotary (spin) coefficients by TM-4009 strip theory: components and build-ups, Tables II-VI layout.

    Arrays are indexed [alpha][omega]; right spin for omega > 0, left for omega < 0; body axes about the cg; wing
    reference (S, b for CY, CN, Cl, Cn; c for Cm); CN is the normal force (= -CZ).
    """
    from ..aero.spin import CONFIGURATIONS, load_spin_airplane, spin_tables
    from ..aero.spin.buildup import TABLE_ALPHA_DEG, TABLE_OMEGA

    if out is not None or plot:
        output_folder(out or Path("out"))  # before the work: a bad folder fails at once
    ap = load_spin_airplane(aircraft)
    ap.tail(tail)
    confs = tuple(config) if config else tuple(CONFIGURATIONS)
    for c in confs:
        if c not in CONFIGURATIONS:
            raise InputError(file="argument", field="--config", value=c, expected=f"one of {', '.join(CONFIGURATIONS)}")
    a = _floats(alpha, "--alpha", TABLE_ALPHA_DEG)
    w = _floats(omega, "--omega", TABLE_OMEGA)
    for v in a:
        if not -180.0 <= v <= 180.0:
            raise InputError(
                file="argument", field="--alpha", value=v, expected="angles in degrees within -180 ... 180"
            )
    if strips is not None and strips < 2:
        raise InputError(file="argument", field="--strips", value=strips, expected="at least 2")
    t = spin_tables(ap, tail, alpha_deg=a, omega=w, strips=strips, configs=confs)
    written = []
    if out is not None or plot:
        folder = output_folder(out or Path("out"))
        rows = t.to_csv_rows()
        p = folder / f"spin_tail{tail}.csv"
        with p.open("w", newline="") as fh:
            wr = csv.DictWriter(fh, fieldnames=list(rows[0]))
            wr.writeheader()
            wr.writerows(rows)
        written.append(p)
        p = folder / f"spin_tail{tail}.json"
        p.write_text(json.dumps(t.to_dict(), indent=1))
        written.append(p)
        if plot:
            from ..aero.spin import plots

            written += plots.plot_configurations(t, folder, name=ap.name)
            written.append(plots.plot_static_body(ap, folder))
            written.append(plots.plot_shielded_area(ap, folder))
    if json_out:
        echo_json(t.to_dict())
        return
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    con = Console()
    sense = spin_sense(t.omega)
    for code in confs:
        co = t.configurations[code]
        tab = Table(title=f"{ap.name} {code}, tail {tail} ({sense}, body axes, cg)")
        tab.add_column(escape("alpha [deg]"))
        tab.add_column("omega")
        for c in ("CY", "CN", "Cn", "Cl", "Cm"):
            tab.add_column(c, justify="right")
        for i, av in enumerate(t.alpha_deg):
            for j, wv in enumerate(t.omega):
                tab.add_row(f"{av:g}", f"{wv:.2f}", *(f"{co[c][i, j]:+.3f}" for c in ("CY", "CN", "Cn", "Cl", "Cm")))
        con.print(tab)
    for p in written:
        typer.echo(f"  wrote {p}")


@app.command("spin-modes")
def spin_modes(
    aircraft: str = typer.Argument(
        ..., help="Aircraft file with spin_geometry and mass, or a bundled example (model-a)."
    ),
    tail: int = typer.Option(4, "--tail", help="Tail arrangement (model A: 3, 4 or 5)."),
    config: str = typer.Option(
        "BWHV", "--config", help="Build-up whose coefficients balance the inertia (default BWHV)."
    ),
    density: Optional[str] = typer.Option(
        None, "--density", help="Air density, e.g. '1.225 kg/m^3' (default sea level)."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print {equilibria: [...], observed: [...]} as JSON."),
    fly: bool = typer.Option(
        False,
        "--fly",
        help="Also fly a stall with pro-spin controls and a recovery in the 6-DOF "
        "engine (rotary model) and compare with its predicted equilibria.",
    ),
    helix: bool = typer.Option(
        False,
        "--helix",
        help="Also solve the full steady helical spins (attitude, sideslip, "
        "radius) of the rotary model, zero and pro-spin controls (slow: ~30 s).",
    ),
    linear: bool = typer.Option(
        True,
        "--linear/--no-linear",
        help="Dynamic stability of each equilibrium: eigenvalues "
        "of the 6-DOF model (rotary aerodynamics) linearised about its steady helical spin "
        "(BWHV only; default on).",
    ),
    plot: bool = typer.Option(
        False,
        "--plot",
        help="With --fly (required): write spin_entry_tailN.png "
        "(N the --tail number; the flown spin entry and recovery) into --out.",
    ),
    out: Path = typer.Option(Path("out"), "--out", "-o", help="Folder for --plot (with --fly)."),
    controls: Optional[str] = typer.Option(
        None,
        "--controls",
        help="Control setting of the equilibria (right spin): "
        "neutral (default), pro-spin (stick full back, full rudder with the spin, "
        "ailerons neutral: the free-spin test setting) or anti-spin (full rudder "
        "against, stick forward); deflections at the aircraft's limits.",
    ),
    elevator: Optional[str] = typer.Option(
        None,
        "--elevator",
        help="Elevator of the equilibria [deg] (negative: trailing edge up), in place of the --controls value.",
    ),
    rudder: Optional[str] = typer.Option(
        None,
        "--rudder",
        help="Rudder [deg] (negative: trailing edge right, with a right spin), in place of the --controls value.",
    ),
    aileron: Optional[str] = typer.Option(
        None, "--aileron", help="Aileron [deg] (positive: right aileron down), in place of the --controls value."
    ),
):
    """Steady spin equilibria: pitch and yaw moments balance inertia, weight balances the aerodynamic force.

    Right spins (omega > 0); left spins mirror them; no wing tilt (see docs/spin.md).  With
    neutral controls (the default) the TM-4009 build-up is balanced; with --controls pro-spin
    or anti-spin, or --elevator/--rudder/--aileron, the rotary 6-DOF model of the same tail
    (BWHV) with those deflections is.  With --fly, a stall with those controls (pro-spin when
    none are given) is flown and compared with the equilibria of the same rotary model.
    """
    from ..aero.spin import CONFIGURATIONS, load_spin_airplane
    from ..analysis.spin.controls import spin_setting
    from ..analysis.spin.survey import survey_spin_modes
    from ..io.files import load_aircraft
    from ._common import quantity

    if config not in CONFIGURATIONS:
        raise InputError(
            file="argument", field="--config", value=config, expected=f"one of {', '.join(CONFIGURATIONS)}"
        )
    if plot and not fly:
        raise InputError(
            "--plot draws the flown spin entry and recovery: give it with --fly "
            "(e.g. flightdyn spin-modes model-a --fly --plot --out out)",
            field="--plot",
        )
    if plot:
        output_folder(out)  # before the flight: a bad folder fails at once
    ap = load_spin_airplane(aircraft)
    ap.tail(tail)
    rho = quantity(density, "density", "--density", "kg/m^3") if density is not None else 1.225
    given = {
        k: quantity(v, "angle", f"--{k}", "deg")
        for k, v in (("elevator", elevator), ("rudder", rudder), ("aileron", aileron))
        if v is not None
    }
    ac = load_aircraft(aircraft, tail=tail)  # the rotary 6-DOF model of the tail: mass, controls, stability
    setting, ctl = spin_setting(controls, ac, **given, config=config, field_prefix="--")
    survey = survey_spin_modes(
        ap, ac, tail, config=config, rho=rho, controls=ctl, setting=setting, linear=linear, helix=helix, fly=fly
    )
    if survey.flight is not None and plot:
        from ..aero.spin.plots import plot_spin_entry

        plot_spin_entry(survey.flight, out / f"spin_entry_tail{tail}.png")
    if json_out:
        echo_json(survey.to_dict())
        return
    _print_survey(survey, ap.name, tail, config, rho)


def _print_survey(survey, name: str, tail: int, config: str, rho: float) -> None:
    """The tables and lines of ``flightdyn spin-modes`` (without --json)."""
    from rich import box
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    modes, setting, shown, flight = survey.modes, survey.setting, survey.shown_controls, survey.flight
    yn = lambda v: "-" if v is None else ("yes" if v else "no")  # noqa: E731
    con = Console()
    if modes.equilibria:
        tab = Table(
            title=f"{name}, tail {tail}, {config}: equilibrium spins (right spin, rho {rho:.3f} kg/m^3, "
            f"{setting} controls: {_deg_text(shown)})",
            caption="omega = Omega b/2U (reduced spin rate); U descent speed, Omega spin rate, R spin radius",
        )
        for c in (
            "alpha [deg]",
            "omega",
            "U [m/s]",
            "Omega [deg/s]",
            "R [m]",
            "stable",
            "Cl residual",
            "stable linear",
        ):
            tab.add_column(escape(c), justify="right")  # escape: rich would read '[deg]' as markup
        for e in modes.equilibria:
            tab.add_row(
                f"{e.alpha_deg:.1f}",
                f"{e.omega:.3f}",
                f"{e.descent_speed:.1f}",
                f"{e.spin_rate_deg_s:.0f}",
                f"{e.spin_radius:.2f}",
                yn(e.stable),
                f"{e.Cl_residual:+.3f}",
                yn(e.stable_linear),
            )
        con.print(tab)
    else:
        con.print(
            f"{name}, tail {tail}, {config}: no equilibrium spin ({setting} controls: {_deg_text(shown)}, "
            f"rho {rho:.3f} kg/m^3) for alpha 15-90 deg and omega 0-1.2."
        )
    if survey.linear_note:
        con.print(survey.linear_note)
    assessed = [e for e in modes.equilibria if e.stable_linear is not None]
    if assessed:
        lt = Table(
            title="dynamic stability: 6-DOF model linearised about the steady helical spin",
            caption="states u v w p q r phi theta; n_unst: roots with Re > 1e-3 1/s; max Re in 1/s; "
            "w_ld (rad/s), zeta_ld, T_ld (s): the oscillatory mode of smallest damping ratio",
            box=box.SIMPLE,
        )
        for c in ("alpha", "omega", "stable_linear", "n_unst", "max Re", "w_ld", "zeta_ld", "T_ld"):
            lt.add_column(c, justify="right")
        for e in assessed:
            ld = e.least_damped
            lt.add_row(
                f"{e.alpha_deg:.1f}",
                f"{e.omega:.3f}",
                yn(e.stable_linear),
                str(e.unstable_roots),
                f"{e.dominant['eigenvalue'][0]:+.3f}",
                f"{ld['frequency']:.2f}" if ld else "-",
                f"{ld['zeta']:.3f}" if ld else "-",
                f"{ld['period']:.2f}" if ld else "-",
            )
        con.print(lt)

    def eig_text(ev):
        return ", ".join(f"{re:+.3f}{im:+.3f}j" if abs(im) > 0 else f"{re:+.3f}" for re, im in ev if im >= 0)

    if survey.linear_assessed and modes.equilibria:
        con.print(
            "stable: rotary-balance slope criteria; stable linear (stable_linear in --json): no eigenvalue with Re > 1e-3 1/s of the "
            f"6-DOF model (rotary aerodynamics, {setting} controls) about the steady helical spin (docs/spin.md):"
        )
        for e in modes.equilibria:
            lp = e.linear_point or {}
            if e.stable_linear is None:
                con.print(f"  {e.alpha_deg:.1f} deg / {e.omega:.3f}: {lp.get('note', 'not assessed')}")
                continue
            h = lp["helical"]
            con.print(
                f"  {e.alpha_deg:.1f} deg / {e.omega:.3f} -> helical spin {h['alpha_deg']:.1f} deg, omega "
                f"{h['omega']:.3f}, beta {h['beta_deg']:+.1f} deg, bank {h['phi_deg']:+.1f} deg (residual "
                f"{lp['residual']['max']:.0e}; wings-level state: {e.wings_level_residual['accel_g']:.2f} g): "
                f"eigenvalues [1/s] {eig_text(e.eigenvalues)}"
            )
    if survey.helical is not None:
        for k, v in survey.helical.items():
            con.print(
                f"helical spins, rotary model, {k.replace('_', ' ')}"
                f"{'' if k == 'zero_controls' else ' (' + _deg_text(survey.helical_controls[k]) + ')'}:"
            )
            for h in v:
                con.print(
                    f"  alpha {h.alpha_deg:.1f} deg, omega {h.omega:.3f}, beta {h.beta_deg:+.1f} deg, bank {h.phi_deg:+.1f} deg, "
                    f"V {h.airspeed:.1f} m/s, {h.spin_rate_deg_s:.0f} deg/s, radius {h.spin_radius:.2f} m, "
                    f"{'linearly stable' if h.stable_linear else 'linearly unstable'} "
                    f"(max Re {h.dominant['eigenvalue'][0]:+.3f} 1/s)"
                )
            if not v:
                con.print("  none")
    for o in modes.observed:
        con.print(
            f"observed (free-spinning model, TP-1009): {o['mode']}: alpha {o['alpha_deg']:g} deg, omega {o['omega']:g}"
        )
    if flight is not None:
        w = flight.window
        con.print(
            f"6-DOF flight, {setting if survey.controls is not None else 'pro-spin'} controls "
            f"{controls_text(flight.pro_spin_controls_deg)}: last 10 s before recovery "
            f"alpha {w['alpha_deg_mean']:.1f} +- {w['alpha_deg_std']:.1f} deg, omega {w['omega_mean']:.3f} +- "
            f"{w['omega_std']:.3f}, V {w['descent_speed_mean']:.1f} m/s, spin rate {w['spin_rate_deg_s_mean']:.0f} deg/s"
        )
        for e in flight.predicted:
            con.print(
                f"  predicted with those controls: alpha {e.alpha_deg:.1f} deg, omega {e.omega:.3f}, "
                f"{'stable' if e.stable else 'unstable'}"
            )
        nb = flight.nearest_with_sideslip
        if nb:
            con.print(
                f"  the same with roll balanced by sideslip: alpha {nb['alpha_deg']:.1f} deg, omega {nb['omega']:.3f}, "
                f"beta {nb['beta_deg']:.1f} deg (flight: {w['beta_deg_mean']:.1f}), V {nb['descent_speed']:.1f} m/s"
            )
        hx = flight.helical
        if hx:
            con.print(
                f"  steady helical spin of the same model nearest the flight: alpha {hx['alpha_deg']:.1f} deg, "
                f"omega {hx['omega']:.3f}, beta {hx['beta_deg']:.1f} deg, bank {hx['phi_deg']:.1f} deg, "
                f"V {hx['airspeed']:.1f} m/s, radius {hx['spin_radius']:.1f} m; "
                f"{'linearly stable' if hx.get('stable_linear') else 'linearly unstable'}, max Re "
                f"{hx['dominant']['eigenvalue'][0]:+.3f} 1/s"
            )
        con.print(f"  settled near a predicted (wings-level) equilibrium: {'yes' if flight.settled else 'no'}")
        if flight.recovered:
            con.print(
                f"  recovery (opposite rudder, stick forward): rotation stopped after {flight.recovery_time_s:.1f} s, "
                f"{flight.recovery_turns:.2f} turns; {flight.altitude_lost_m:.0f} m from the recovery input to the bottom of the pull-out"
            )
        else:
            con.print("  recovery input did not stop the rotation within the run")


def _deg_text(controls_rad: dict) -> str:
    import math

    return controls_text({k: math.degrees(v) for k, v in controls_rad.items()})
