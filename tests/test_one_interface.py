"""One consistent interface: every command answers a typo, a missing capability or a list of
values the same clear way (a message naming the field and the fix, exit code 2), writes its
output folder the same way, and draws plots where no line hides another.

1. a scenario's control name with a typo gets "did you mean";
2. ``vlm --alpha 0,2,4`` and ``modes --speed 40,50,60`` are sweeps (lists, ranges A:B:STEP, units);
3. an aircraft with no lattice or no spin geometry says so and names the bundled files that have one;
4. a flap derivative of an aircraft without flaps says "this aircraft has no flaps";
5. output folders: one helper (created with parents; a file, or a folder under a file, refused);
6. on/off flags show no ``<bool>`` in --help;
7. ``spin-modes --controls pro-spin|neutral|anti-spin`` and ``--elevator/--rudder/--aileron``;
9. plots: throttle on its own panel, control lines in distinct styles, the pole plot's inset
   on the slow modes, the ground track.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from flightdyn.cli import COMMANDS, main
from flightdyn.errors import InputError
from flightdyn.examples import HERE

TEXTBOOK = (HERE / "navion_textbook.yaml").read_text(encoding="utf-8")
DEG = math.pi / 180.0


def _err(capsys) -> str:
    return " ".join(capsys.readouterr().err.split())


def _run(args: list[str]) -> tuple[int, str, str]:
    """The CLI in this process, for module fixtures (capsys is per test): code, stdout, stderr."""
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(args)
    return code, out.getvalue(), err.getvalue()


# ------------------------------------------------------------ 1. scenario control names
@pytest.mark.parametrize(
    "section, typo, meant",
    [
        (
            "inputs:\n  elevatr: {type: doublet, start: 1 s, duration: 1 s, amplitude: 2 deg}\n",
            "inputs.elevatr",
            "elevator",
        ),
        (
            "initial:\n  state: {altitude: 500 m, u: 50 m/s, controls: {throtle: 0.6}}\n",
            "initial.state.controls.throtle",
            "throttle",
        ),
    ],
)
def test_a_scenario_control_typo_gets_did_you_mean(section, typo, meant, tmp_path, capsys):
    sc = tmp_path / "typo.yaml"
    sc.write_text(section + "duration: 1 s\n")
    assert main(["simulate", "navion", "--scenario", str(sc), "--out", str(tmp_path / "out")]) == 2
    err = _err(capsys)
    assert typo in err and f"did you mean '{meant}'" in err and str(sc) in err


def test_an_unknown_control_far_from_any_lists_them_without_a_guess(tmp_path, capsys):
    sc = tmp_path / "spoiler.yaml"
    sc.write_text("inputs:\n  spoiler: {type: step, start: 1 s, amplitude: 2 deg}\nduration: 1 s\n")
    assert main(["simulate", "navion", "--scenario", str(sc), "--out", str(tmp_path / "out")]) == 2
    err = _err(capsys)
    assert "inputs.spoiler" in err and "elevator, aileron, rudder, throttle" in err and "did you mean" not in err


# ------------------------------------------------------------ 2. sweeps
def test_value_lists_and_ranges_with_units():
    from flightdyn.cli._common import quantity_list as ql

    deg = lambda text: [round(v / DEG, 9) for v in ql(text, "angle", "--alpha", "deg")]  # noqa: E731
    assert deg("0,2,4") == deg("0,2,4deg") == deg("0:4:2") == deg("0:4:2 deg") == [0.0, 2.0, 4.0]
    assert deg("10:0:-5") == [10.0, 5.0, 0.0] and deg("-4:4:4,8") == [-4.0, 0.0, 4.0, 8.0]
    assert deg("0:1:0.1")[-1] == 1.0 and len(deg("0:1:0.1")) == 11  # B included despite round-off
    assert deg("0, 0.1 rad") == [0.0, round(0.1 / DEG, 9)]  # the last item's unit for all
    assert ql("100,120 kt", "speed", "--speed") == pytest.approx([100 * 0.514444, 120 * 0.514444], rel=1e-5)
    for bad, words in (
        ("0:10:0", "STEP is non-zero"),
        ("0:10:-1", "towards B"),
        ("0:1e6:1", "at most 1000"),
        ("0,2,4 m", "wrong dimension"),
        ("", "at least one value"),
    ):
        with pytest.raises(InputError, match=re.escape(words)):
            ql(bad, "angle", "--alpha", "deg")


@pytest.fixture(scope="module")
def vlm_sweep():
    code, out, err = _run(["vlm", "vlm-uav.avl", "--alpha", "-4:8:4", "--json"])
    assert code == 0, err
    return json.loads(out)


def test_vlm_alpha_sweep_is_a_list_of_single_angle_results(vlm_sweep, capsys):
    assert isinstance(vlm_sweep, list) and [p["alpha_deg"] for p in vlm_sweep] == pytest.approx([-4, 0, 4, 8])
    # each element is what that one angle prints (units accepted the same way)
    assert main(["vlm", "vlm-uav.avl", "--alpha", "0.0698132 rad", "--json"]) == 0
    one = json.loads(capsys.readouterr().out)
    for k in ("CL", "CD", "Cm", "CDi_trefftz", "e"):
        assert vlm_sweep[2][k] == pytest.approx(one[k], rel=1e-6, abs=1e-12), k
    assert vlm_sweep[2]["derivatives"]["CLa"] == pytest.approx(one["derivatives"]["CLa"], rel=1e-6)


def test_vlm_sweep_lift_is_the_integral_of_its_lift_slope(vlm_sweep):
    """CL(b) - CL(a) = integral of dCL/dalpha: the trapezoid of the lattice's own CLa at the two
    ends (per rad) gives the lift change between neighbouring angles to 1 % (the lattice is
    nearly linear: CLa changes by 3 % over the sweep); and Cm falls with CL (Cma < 0)."""
    for a, b in zip(vlm_sweep, vlm_sweep[1:]):
        dalpha = (b["alpha_deg"] - a["alpha_deg"]) * DEG
        slope = 0.5 * (a["derivatives"]["CLa"] + b["derivatives"]["CLa"])
        assert b["CL"] - a["CL"] == pytest.approx(slope * dalpha, rel=0.01)
        assert b["Cm"] < a["Cm"]


def test_vlm_sweep_table_plot_and_errors(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "250")
    png = tmp_path / "plots" / "polar.png"
    assert main(["vlm", "vlm-uav.avl", "--alpha", "0,2,4deg", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    rows = [r for r in out.splitlines() if r.startswith("│")]
    assert [float(r.split("│")[1]) for r in rows] == [0.0, 2.0, 4.0]  # one row per alpha
    assert png.stat().st_size > 10_000  # the folder was made
    assert main(["vlm", "vlm-uav.avl", "--beta", "0,2"]) == 2
    assert "sweeps run over --alpha" in _err(capsys)
    assert main(["vlm", "vlm-uav.avl", "--alpha", "0:10:0"]) == 2
    assert "--alpha" in _err(capsys)


def test_vlm_sweep_figure_draws_the_coefficients():
    from flightdyn.plots import vlm_sweep_figure

    fig = vlm_sweep_figure([0, 2, 4], {"CL": [0.1, 0.3, 0.5], "CD": [0.01, 0.02, 0.04], "Cm": [0.05, 0.0, -0.05]})
    got = {ax.get_ylabel(): list(ax.lines[0].get_ydata()) for ax in fig.axes}
    assert got == {"CL": [0.1, 0.3, 0.5], "CD": [0.01, 0.02, 0.04], "Cm": [0.05, 0.0, -0.05]}
    assert fig.axes[-1].get_xlabel() == "alpha [deg]"


@pytest.fixture(scope="module")
def speed_sweep():
    code, out, err = _run(["modes", "navion", "--speed", "20,40:60:10", "--altitude", "1000", "--json"])
    assert code == 0, err
    return json.loads(out), err


def test_modes_speed_sweep_lists_each_speed_and_the_untrimmable_ones(speed_sweep, capsys):
    sweep, err = speed_sweep
    assert [p["speed"] for p in sweep] == pytest.approx([20, 40, 50, 60])
    assert "stall" in sweep[0]["error"] and "no trim at 20 m/s" in err  # said, not dropped
    # each element is what that one speed prints
    assert main(["modes", "navion", "--speed", "50", "--altitude", "1000", "--json"]) == 0
    one = json.loads(capsys.readouterr().out)
    flat = lambda modes: [x for m in modes for x in m["eigenvalue"]]  # noqa: E731
    assert flat(sweep[2]["modes"]) == pytest.approx(flat(one["modes"]), rel=1e-9, abs=1e-12)


def test_modes_speed_sweep_phugoid_frequency_falls_as_one_over_speed(speed_sweep):
    """Lanchester's phugoid (Etkin & Reid, 3rd ed., 1996, sec. 6.4; Nelson, 2nd ed., 1998,
    sec. 4.4): omega_n = sqrt(2) g / V, so omega_n V is the same at every speed.  The full
    model's omega_n V agrees across 40-60 m/s to 3 % (its value is below the approximation's
    13.9 m/s^2 by the drag and the propeller terms that Lanchester leaves out)."""
    sweep, _ = speed_sweep
    wv = []
    for p in sweep[1:]:
        ph = next(m for m in p["modes"] if m["name"] == "phugoid")
        wv.append(ph["wn"] * p["speed"])
    assert max(wv) / min(wv) < 1.03
    assert 0.7 * math.sqrt(2) * 9.80665 < np.mean(wv) < 1.05 * math.sqrt(2) * 9.80665


def test_modes_speed_sweep_table_plot_and_refusals(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "250")
    png = tmp_path / "locus" / "poles.png"
    assert main(["modes", "navion", "--speed", "100,120 kt", "--plot-file", str(png)]) == 0
    out = capsys.readouterr().out
    rows = [r for r in out.splitlines() if r.startswith("│")]
    assert [float(r.split("│")[1]) for r in rows] == pytest.approx([51.44, 61.73], abs=0.01)
    assert png.stat().st_size > 10_000
    assert main(["modes", "navion", "--speed", "40,50", "--shapes"]) == 2
    assert "single --speed" in _err(capsys)


def test_root_locus_figure_has_a_track_per_mode_and_the_speed_scale():
    from flightdyn.analysis.modes import analyze
    from flightdyn.io.files import load_aircraft
    from flightdyn.plots import root_locus_figure

    ac = load_aircraft("navion")
    speeds = [40.0, 50.0, 60.0]
    analyses = [analyze(ac, v, 1000.0)[2] for v in speeds]
    fig = root_locus_figure(speeds, analyses)
    ax = fig.axes[0]
    tracks = {ln.get_label(): ln for ln in ax.lines if not ln.get_label().startswith("_")}
    assert {"short period", "phugoid", "Dutch roll", "roll", "spiral"} <= set(tracks)
    sp = [next(m for m in ma.modes if m.name == "short period").eigenvalue for ma in analyses]
    assert list(tracks["short period"].get_xdata()) == pytest.approx([s.real for s in sp])
    colorbar = next(a for a in fig.axes if a.get_ylabel() == "airspeed [m/s]")
    assert colorbar.get_ylim() == pytest.approx((40.0, 60.0))


# ------------------------------------------------------------ 3. no lattice, no spin geometry
@pytest.mark.parametrize(
    "args, words",
    [
        (["vlm", "navion"], ["Ryan Navion", "has no vortex-lattice geometry", "model: derivatives", "vlm-uav.avl"]),
        (["spin", "navion"], ["navion.yaml", "aerodynamics.spin_geometry", "has no spin geometry", "model-a"]),
        (["spin-modes", "navion-textbook"], ["has no spin geometry", "model-a"]),
    ],
)
def test_a_missing_geometry_is_named_with_the_files_that_have_one(args, words, capsys):
    assert main(args) == 2
    err = _err(capsys)
    for w in words:
        assert w in err, (w, err)
    assert "got None" not in err


# ------------------------------------------------------------ 4. flaps
def test_a_flap_derivative_without_flaps_says_so(tmp_path):
    from flightdyn.io.files import load_aircraft

    for name in ("CLdf", "Cm_delta_f"):
        p = tmp_path / f"{name}.yaml"
        p.write_text(TEXTBOOK.replace("  CLde:", f"  {name}: 0.5\n  CLde:", 1))
        with pytest.raises(InputError) as exc:
            load_aircraft(p)
        msg = str(exc.value)
        assert "this aircraft has no flaps (no 'flap' control under controls:)" in msg and name in msg
        assert "did you mean" not in msg


def test_a_flap_derivative_of_a_model_with_flaps_but_no_flap_control_says_so():
    """The same words when the derivative model knows flaps but the aircraft declares none."""
    from flightdyn.aero.base import Reference
    from flightdyn.aero.checks import check_control_derivatives
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives

    model = DerivativeModel(StabilityDerivatives(CLa=4.4, controls={"flap": {"CL": 0.5}}), Reference(1, 1, 1))
    with pytest.raises(InputError, match=re.escape("this aircraft has no flaps (no 'flap' control under controls:)")):
        check_control_derivatives(model, {"CLdf": 0.5}, {"elevator": None}, "plane.yaml")


# ------------------------------------------------------------ 5. output folders
def test_output_folder_is_created_or_refused_clearly(tmp_path, monkeypatch):
    from flightdyn.cli._common import output_file, output_folder

    deep = tmp_path / "a" / "b" / "c"
    assert output_folder(deep) == deep and deep.is_dir()
    afile = tmp_path / "afile"
    afile.write_text("x")
    with pytest.raises(InputError, match=r"--out.*existing file"):
        output_folder(afile)
    with pytest.raises(InputError, match=re.escape(f"({afile} is a file, not a folder)")):
        output_folder(afile / "sub")
    with pytest.raises(InputError, match=r"--plot.*a file name \(this is a folder\)"):
        output_file(tmp_path, "--plot")
    import os

    monkeypatch.setattr(os, "access", lambda *a, **k: False)
    with pytest.raises(InputError, match="no write permission"):
        output_folder(tmp_path / "a")


@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "navion", "--duration", "1", "--out", "{file}"],
        ["spin", "model-a", "--out", "{file}"],
        ["spin-modes", "model-a", "--fly", "--plot", "--out", "{file}/sub"],
        ["vlm", "vlm-uav.avl", "--plot", "{file}/x.png"],
        ["modes", "navion", "--speed", "50", "--plot-file", "{file}/x.png"],
    ],
)
def test_every_command_refuses_an_output_path_under_a_file(args, tmp_path, capsys):
    afile = tmp_path / "afile"
    afile.write_text("x")
    assert main([a.format(file=afile) for a in args]) == 2
    err = _err(capsys)
    assert str(afile) in err and ("is a file" in err or "existing file" in err)


# ------------------------------------------------------------ 6. flags in --help
@pytest.mark.parametrize("name", [None, *COMMANDS])
def test_help_shows_flags_without_a_type(name):
    from typer.testing import CliRunner

    from flightdyn.cli import app

    res = CliRunner().invoke(app, [name, "--help"] if name else ["--help"], env={"COLUMNS": "200"})
    assert res.exit_code == 0
    assert "<bool>" not in res.output and "BOOLEAN" not in res.output
    row = next(r for r in res.output.splitlines() if "--help" in r)
    assert row.split("--help", 1)[1].strip(" │").startswith("Show this message")


# ------------------------------------------------------------ 7. spin-modes control settings
@pytest.fixture(scope="module")
def pro_spin_tail4():
    code, out, err = _run(["spin-modes", "model-a", "--tail", "4", "--controls", "pro-spin", "--no-linear", "--json"])
    assert code == 0, err
    return json.loads(out)


def test_spin_modes_pro_spin_controls_are_the_free_spin_test_setting(pro_spin_tail4):
    """The free-spinning model tests (NASA TP-1009, reported in NASA TM-4009) were made with
    pro-spin controls: stick full back, full rudder with the spin, ailerons neutral.  Model A's
    limits are elevator -25 deg and rudder -25 deg (right spin); with them tail 4 has a stable
    equilibrium within the stated tolerance (10 deg, 0.15; docs/spin.md) of the observed
    moderately steep spin (35 deg, 0.22), which with neutral controls it has not."""
    d = pro_spin_tail4
    assert d["controls"] == "pro-spin"
    assert d["controls_deg"] == pytest.approx({"elevator": -25.0, "rudder": -25.0, "aileron": 0.0})
    steep = next(o for o in d["observed"] if o["mode"] == "moderately steep")
    assert any(
        e["stable"] and abs(e["alpha_deg"] - steep["alpha_deg"]) <= 10 and abs(e["omega"] - steep["omega"]) <= 0.15
        for e in d["equilibria"]
    )


def test_spin_modes_equilibria_balance_the_rotary_model_with_those_controls(pro_spin_tail4):
    """Each equilibrium solves the spin balance (pitch: aerodynamic = inertia moment; yaw:
    C_n = 0; Bihrle & Barnhart, AIAA-80-1564) of the rotary 6-DOF model with the deflections."""
    from flightdyn.analysis.spin.equilibrium import model_residuals
    from flightdyn.analysis.spin.mass import mass_data
    from flightdyn.io.files import load_aircraft

    ac = load_aircraft("model-a", tail=4)
    ctl = {k: v * DEG for k, v in pro_spin_tail4["controls_deg"].items()}
    assert pro_spin_tail4["equilibria"]
    for e in pro_spin_tail4["equilibria"]:
        F1, F2, _ = model_residuals(ac.aero, mass_data(ac), e["alpha_deg"] * DEG, e["omega"], ctl)
        assert abs(float(F1)) < 1e-6 and abs(float(F2)) < 1e-6


def test_spin_modes_anti_spin_controls_leave_no_spin_and_limits_are_enforced(pro_spin_tail4, capsys):
    # full rudder against the spin with the stick forward (the recovery setting): no right spin
    assert main(["spin-modes", "model-a", "--tail", "4", "--controls", "anti-spin", "--no-linear", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["controls_deg"] == pytest.approx({"elevator": 5.0, "rudder": 25.0, "aileron": 0.0})
    assert d["equilibria"] == []
    # the surfaces one by one are the same setting as the named one
    assert (
        main(
            [
                "spin-modes",
                "model-a",
                "--tail",
                "4",
                "--elevator",
                "-25",
                "--rudder",
                "-25 deg",
                "--no-linear",
                "--json",
            ]
        )
        == 0
    )
    same = json.loads(capsys.readouterr().out)
    pairs = lambda d: [x for e in d["equilibria"] for x in (e["alpha_deg"], e["omega"])]  # noqa: E731
    assert pairs(same) == pytest.approx(pairs(pro_spin_tail4))
    for args, words in (
        (["--rudder", "40"], ["--rudder", "40 deg", "-25.0 to +25.0 deg"]),
        (["--controls", "sideways"], ["--controls", "neutral, pro-spin, anti-spin"]),
        (["--controls", "pro-spin", "--config", "BW"], ["--config", "BWHV", "no control surfaces"]),
    ):
        assert main(["spin-modes", "model-a", "--no-linear", *args]) == 2
        err = _err(capsys)
        for w in words:
            assert w in err, (w, err)


def test_spin_controls_follow_the_aircraft_limits():
    from flightdyn.analysis.spin.controls import spin_controls
    from flightdyn.io.files import load_aircraft

    navion = load_aircraft("navion")
    pro = spin_controls("pro-spin", navion)
    assert pro["elevator"] == navion.controls["elevator"].min and pro["rudder"] == navion.controls["rudder"].min
    assert spin_controls("anti-spin", navion)["rudder"] == navion.controls["rudder"].max
    assert spin_controls("neutral") == {"elevator": 0.0, "rudder": 0.0, "aileron": 0.0}
    assert spin_controls("pro-spin") == pytest.approx({"elevator": -25 * DEG, "rudder": -25 * DEG, "aileron": 0.0})


# ------------------------------------------------------------ 9. plots
@pytest.fixture(scope="module")
def flight():
    import flightdyn as fd
    from flightdyn.inputs import Doublet, Pulse, Step

    ac = fd.load_aircraft("navion")
    return fd.simulate(
        ac,
        duration=12.0,
        trim={"speed": 55.0, "altitude": 1000.0},
        output_rate=20.0,
        inputs={
            "elevator": Doublet(start=1.0, duration=1.0, amplitude=2 * DEG),
            "aileron": Pulse(start=4.0, duration=1.0, amplitude=3 * DEG),
            "throttle": Step(start=6.0, amplitude=0.2),
        },
    ).history


def _boxes_overlap(a, b, tol=1.0) -> bool:
    return a.x0 < b.x1 - tol and b.x0 < a.x1 - tol and a.y0 < b.y1 - tol and b.y0 < a.y1 - tol


def test_history_plot_gives_throttle_its_own_panel_and_no_label_collides(flight):
    from flightdyn.plots import history_figure

    fig = history_figure(flight, "test")
    axes = fig._flightdyn_axes
    thr, ctl = axes["throttle [%]"], axes["control surfaces [deg]"]
    assert thr is not ctl and len(fig.axes) == 10  # ten panels, no twin axes
    assert [ln.get_label() for ln in thr.lines] == ["throttle"]
    assert "throttle" not in [ln.get_label() for ln in ctl.lines]
    assert thr.lines[0].get_ydata() == pytest.approx(100 * np.asarray(flight["throttle"]))
    renderer = fig.canvas.get_renderer()
    boxes = {k: ax.get_tightbbox(renderer) for k, ax in axes.items()}  # with tick and axis labels
    names = list(boxes)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            assert not _boxes_overlap(boxes[a], boxes[b]), (a, b)


def test_history_plot_control_lines_differ_in_style(flight):
    from flightdyn.plots import history_figure

    ctl = history_figure(flight)._flightdyn_axes["control surfaces [deg]"]
    lines = {ln.get_label(): ln for ln in ctl.lines}
    assert {"elevator", "aileron", "rudder"} <= set(lines)
    styles = {(ln.get_color(), ln.get_linestyle(), ln.get_linewidth()) for ln in lines.values()}
    assert len(styles) == len(lines)
    # drawn first = widest: a line drawn over another at the same value leaves it visible
    widths = [ln.get_linewidth() for ln in ctl.lines]
    assert widths == sorted(widths, reverse=True) and widths[0] > widths[1]
    assert lines["aileron"].get_ydata() == pytest.approx(np.degrees(flight["aileron"]))


def test_history_plot_ground_track_is_north_against_east(flight):
    from flightdyn.plots import history_figure

    ax = history_figure(flight)._flightdyn_axes["ground track"]
    track = next(ln for ln in ax.lines if ln.get_label() == "track")
    assert track.get_xdata() == pytest.approx(np.asarray(flight["east"]))
    assert track.get_ydata() == pytest.approx(np.asarray(flight["north"]))
    assert ax.get_xlabel() == "east [m]" and ax.get_ylabel() == "north [m]" and ax.get_aspect() == 1.0


def test_spin_entry_plot_keeps_the_elevator_visible_under_the_rudder(monkeypatch, tmp_path):
    """In the pro-spin entry elevator and rudder are both at -25 deg: two lines on one."""
    import matplotlib.pyplot as plt
    from types import SimpleNamespace

    from flightdyn.aero.spin.plots import plot_spin_entry
    from flightdyn.results import TimeHistory

    t = np.linspace(0.0, 10.0, 101)
    same = np.where(t > 2.0, -25 * DEG, 0.0)
    zero = np.zeros_like(t)
    h = TimeHistory(
        t=t,
        channels={
            "alpha": zero,
            "beta": zero,
            "V": zero + 30,
            "altitude": zero + 1000,
            "elevator": same,
            "rudder": same,
            "aileron": zero,
        },
        units={
            "alpha": "rad",
            "beta": "rad",
            "V": "m/s",
            "altitude": "m",
            "elevator": "rad",
            "rudder": "rad",
            "aileron": "rad",
        },
    )
    res = SimpleNamespace(histories={"run": SimpleNamespace(history=h), "omega": zero}, predicted=[], tail=4)
    kept = []
    monkeypatch.setattr(plt, "close", lambda fig=None: kept.append(fig))
    plot_spin_entry(res, tmp_path / "entry.png")
    ax = next(a for a in kept[0].axes if a.get_ylabel() == "controls [deg]")
    lines = {ln.get_label(): ln for ln in ax.lines}
    el, ru = lines["elevator"], lines["rudder"]
    assert el.get_ydata() == pytest.approx(ru.get_ydata())  # the same values ...
    assert el.get_linestyle() != ru.get_linestyle() and el.get_linewidth() > ru.get_linewidth()  # ... both seen
    assert el.get_ydata().min() == pytest.approx(-25.0)


def test_pole_plot_zooms_on_the_slow_modes(flight):
    from flightdyn.analysis.modes import analyze
    from flightdyn.io.files import load_aircraft
    from flightdyn.plots import poles_figure

    _, _, ma = analyze(load_aircraft("navion"), 55.0, 1000.0)
    fig = poles_figure(ma)
    ins = fig._flightdyn_inset
    assert ins is not None
    (x0, x1), (y0, y1) = ins.get_xlim(), ins.get_ylim()
    main_ax = fig.axes[0]
    by_name = {m.name: m.eigenvalue for m in ma.modes}
    for slow in ("phugoid", "spiral"):
        lam = by_name[slow]
        assert x0 < lam.real < x1 and y0 < lam.imag < y1 and y0 < -lam.imag < y1, slow
    sp = by_name["short period"]
    assert not (x0 < sp.real < x1 and y0 < sp.imag < y1)
    mx = main_ax.get_xlim()
    assert (x1 - x0) < 0.2 * (mx[1] - mx[0])  # a zoom, not a copy
    # the inset's poles are the same points as the main axes' (it redraws, it does not move them)
    assert sorted(round(float(x), 9) for ln in ins.lines for x in ln.get_xdata() if ln.get_marker() == "x") == sorted(
        round(float(x), 9) for ln in main_ax.lines for x in ln.get_xdata() if ln.get_marker() == "x"
    )
