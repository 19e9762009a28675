"""`flightdyn spin` and `flightdyn spin-modes`: JSON layouts of issue 5, files, clear errors."""

import csv
import json

import numpy as np
import pytest

from flightdyn.cli import main


def test_spin_json_layout(capsys):
    assert main(["spin", "model-a", "--tail", "3", "--json", "--alpha", "45,90", "--omega", "0,0.5,0.9"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["tail"] == 3 and d["alpha_deg"] == [45.0, 90.0] and d["omega"] == [0.0, 0.5, 0.9]
    assert set(d["components"]) == {"B", "W", "W_rot", "H", "H_rot", "V", "V_sec"}
    assert set(d["configurations"]) == {"B", "BW", "BH", "BV", "BWH", "BWV", "BHV", "BWHV"}
    for group in (d["components"], d["configurations"]):
        for co in group.values():
            assert set(co) == {"CY", "CN", "Cn", "Cl", "Cm"}
            assert np.asarray(co["CN"]).shape == (2, 3)  # [alpha][omega]
    # a build-up is the sum of its parts (eq. 80)
    tot = sum(np.asarray(d["components"][k]["Cn"]) for k in ("B", "W", "W_rot", "H", "H_rot", "V", "V_sec"))
    assert np.allclose(tot, d["configurations"]["BWHV"]["Cn"], atol=5e-6)


def test_spin_writes_csv_json_and_plots(tmp_path, capsys):
    assert main(["spin", "model-a", "--tail", "5", "--config", "BWHV", "--out", str(tmp_path), "--plot"]) == 0
    rows = list(csv.DictReader((tmp_path / "spin_tail5.csv").open()))
    assert {"tail", "kind", "code", "coefficient", "alpha_deg", "omega", "value"} <= set(rows[0])
    assert json.loads((tmp_path / "spin_tail5.json").read_text())["tail"] == 5
    for name in ("spin_BWHV_tail5.png", "spin_static_body.png", "spin_shielded_area.png"):
        assert (tmp_path / name).stat().st_size > 10_000


def test_spin_modes_json_layout(capsys):
    assert main(["spin-modes", "model-a", "--tail", "3", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["equilibria"], "tail 3 has zero-control equilibria"
    for e in d["equilibria"]:
        assert {"alpha_deg", "omega", "descent_speed", "spin_rate_deg_s", "stable"} <= set(e)
        assert "spin_rate" not in e  # rates in files and JSON are deg/s, named so
        assert isinstance(e["stable"], bool)
    assert {o["mode"] for o in d["observed"]} == {"moderately steep", "flat"}


@pytest.mark.parametrize(
    "args, words",
    [
        (["spin", "model-a", "--tail", "7"], ["tails", "7"]),
        (["spin", "model-a", "--alpha", "3x"], ["--alpha", "3x"]),
        (["spin", "model-a", "--config", "BXW"], ["--config", "BXW", "BWHV"]),
        (["spin", "navion"], ["navion.yaml", "aerodynamics.spin_geometry", "no spin geometry", "model-a"]),
        (["spin-modes", "model-a", "--density", "-1 kg/m^3"], ["rho", "-1"]),
    ],
)
def test_bad_arguments_are_clear_errors(args, words, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err
    for w in words:
        assert w in err, (w, err)


def test_spin_modes_table_has_units_and_obeys_omega_b_over_2u(monkeypatch, capsys):
    """Column headers carry their units (rich must not eat '[deg]' as markup), and each row
    obeys the definition of the reduced spin rate, omega = Omega b / 2U: Omega/(U omega) is
    the same 2/b for every equilibrium."""
    monkeypatch.setenv("COLUMNS", "200")
    assert main(["spin-modes", "model-a", "--tail", "3", "--no-linear"]) == 0
    out = capsys.readouterr().out
    for h in ("alpha [deg]", "U [m/s]", "Omega [deg/s]", "R [m]"):
        assert h in out, (h, out)
    rows = [[c.strip() for c in line.split("│")[1:-1]] for line in out.splitlines() if line.startswith("│")]
    assert len(rows) == 3
    ratios = [np.radians(float(r[3])) / (float(r[2]) * float(r[1])) for r in rows]
    assert np.allclose(ratios, ratios[0], rtol=0.01)


def test_spin_modes_without_equilibria_says_so(capsys):
    assert main(["spin-modes", "model-a", "--tail", "4", "--no-linear"]) == 0
    out = capsys.readouterr().out
    assert "no equilibrium spin" in out
    assert "┏" not in out and "alpha [deg]" not in out  # no empty table


def test_spin_modes_plot_needs_fly(capsys):
    assert main(["spin-modes", "model-a", "--plot"]) == 2
    err = capsys.readouterr().err
    assert "--plot" in err and "--fly" in err


def test_spin_modes_fly_prints_controls_as_text(monkeypatch, capsys):
    """The flight line reads 'elevator -25.0 deg, rudder -25.0 deg, aileron +0.0 deg', not a dict
    (the 6-DOF flight itself is replaced by a stand-in: this checks the printing)."""
    from types import SimpleNamespace

    from flightdyn.analysis.spin import entry
    from flightdyn.cli.spin import controls_text

    assert (
        controls_text({"elevator": -25, "rudder": 25.04, "aileron": 0.0})
        == "elevator -25.0 deg, rudder +25.0 deg, aileron +0.0 deg"
    )
    window = {
        "alpha_deg_mean": 35.4,
        "alpha_deg_std": 0.2,
        "omega_mean": 0.139,
        "omega_std": 0.001,
        "descent_speed_mean": 42.4,
        "spin_rate_deg_s_mean": 90.0,
        "beta_deg_mean": -13.0,
    }
    fake = SimpleNamespace(
        window=window,
        pro_spin_controls_deg={"elevator": -25.0, "rudder": -25.0, "aileron": 0.0},
        predicted=[],
        nearest_with_sideslip=None,
        helical=None,
        settled=True,
        recovered=False,
    )
    monkeypatch.setattr(entry, "simulate_spin_entry", lambda aircraft, **controls: fake)
    assert main(["spin-modes", "model-a", "--tail", "4", "--no-linear", "--fly"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "pro-spin controls elevator -25.0 deg, rudder -25.0 deg, aileron +0.0 deg:" in out
    assert "{" not in out and "'elevator'" not in out


@pytest.mark.parametrize(
    "omega, sense",
    [("-0.3", "left spin"), ("0.3", "right spin"), ("-0.3,0.3", "right spin for omega > 0, left for omega < 0")],
)
def test_spin_table_title_follows_the_sign_of_omega(omega, sense, capsys):
    assert main(["spin", "model-a", "--tail", "4", "--config", "BWHV", "--alpha", "45", "--omega", omega]) == 0
    out = " ".join(capsys.readouterr().out.split())  # the title wraps at the table width
    assert f"({sense}, body axes, cg)" in out


def test_spin_help_names_the_file_written(tmp_path, capsys):
    from typer.testing import CliRunner

    from flightdyn.cli import app

    text = " ".join(CliRunner().invoke(app, ["spin", "--help"], env={"COLUMNS": "300"}).output.split())
    assert "spin_tail4.csv" in text and "spin_tail.csv" not in text
    assert (
        main(
            [
                "spin",
                "model-a",
                "--tail",
                "4",
                "--config",
                "BWHV",
                "--alpha",
                "45",
                "--omega",
                "0.3",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    assert (tmp_path / "spin_tail4.csv").exists()
