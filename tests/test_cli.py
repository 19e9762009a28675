"""The command line does what its help says: files written, JSON parseable, units accepted."""

import json

import numpy as np
import pytest

from flightdyn.cli import main


def test_simulate_writes_history_summary_and_plot(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(
        [
            "simulate",
            "navion",
            "--duration",
            "5",
            "--out",
            str(out),
            "--plot",
            "--json",
            "--speed",
            "176 ft/s",
            "--altitude",
            "1000 ft",
        ]
    )
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["stop_reason"] == "duration"
    assert (out / "simulation.png").stat().st_size > 10_000
    header = (out / "history.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "t [s]" and "alpha [deg]" in header and "altitude [m]" in header
    data = np.loadtxt(out / "history.csv", delimiter=",", skiprows=1)
    V = data[:, header.index("V [m/s]")]
    assert V[0] == pytest.approx(176 * 0.3048, rel=1e-6)  # the unit on --speed was honoured
    assert data[-1, 0] == pytest.approx(5.0)


def test_scenario_file_runs_and_applies_its_inputs(tmp_path, capsys):
    code = main(["simulate", "navion", "--scenario", "navion-scenario", "--out", str(tmp_path), "--json"])
    assert code == 0
    s = json.loads(capsys.readouterr().out)
    assert s["stop_time"] == pytest.approx(40.0)
    # the aileron pulse (positive: rolls left) banks the airplane left
    assert s["extremes"]["phi_deg"]["min"] < -2.0


def test_ground_impact_stops_the_run_and_says_so(tmp_path, capsys):
    sc = tmp_path / "dive.yaml"
    sc.write_text(
        "initial:\n  state: {altitude: 50 m, u: 50 m/s, theta: -30 deg, controls: {throttle: 0}}\nduration: 20 s\n"
    )
    code = main(["simulate", "navion", "--scenario", str(sc), "--out", str(tmp_path), "--json"])
    assert code == 0
    s = json.loads(capsys.readouterr().out)
    assert s["stop_reason"] == "ground_impact"
    assert s["final"]["altitude"] == pytest.approx(0.0, abs=0.05)
    assert 1.0 < s["stop_time"] < 3.0  # 50 m at ~25 m/s sink


def test_bad_scenario_input_names_the_field(tmp_path, capsys):
    sc = tmp_path / "bad.yaml"
    sc.write_text("inputs:\n  elevator: {type: doublet, start: 1 s, amplitude: 2 deg}\n")
    assert main(["simulate", "navion", "--scenario", str(sc), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "inputs.elevator.duration" in err and str(sc) in err


def test_examples_lists_the_navions(capsys):
    assert main(["examples", "--json"]) == 0
    ex = json.loads(capsys.readouterr().out)
    assert {"navion", "navion-textbook"} <= set(ex)


def test_simulate_summary_and_trim_json_share_one_unit_rule(tmp_path, capsys):
    """docs/conventions.md, "Units": summary.json and `trim --json` name angles *_deg (degrees)
    and the throttle plainly (a fraction 0..1); for the same condition the initial controls of
    the run are the trim's, key for key, and the CSV's last row says the same as `final`."""
    assert (
        main(
            [
                "simulate",
                "navion",
                "--duration",
                "1",
                "--out",
                str(tmp_path),
                "--json",
                "--speed",
                "176 ft/s",
                "--altitude",
                "1000 ft",
            ]
        )
        == 0
    )
    capsys.readouterr()
    s = json.loads((tmp_path / "summary.json").read_text())
    assert set(s["initial_controls"]) == {"elevator_deg", "aileron_deg", "rudder_deg", "throttle"}
    assert 0.0 < s["initial_controls"]["throttle"] < 1.0
    assert main(["trim", "navion", "--speed", "176 ft/s", "--altitude", "1000 ft", "--json"]) == 0
    tr = json.loads(capsys.readouterr().out)
    assert set(tr["controls"]) == set(s["initial_controls"]) and "controls_units" not in tr
    for k, v in s["initial_controls"].items():
        assert v == pytest.approx(tr["controls"][k], rel=1e-6, abs=1e-9), k
    assert abs(tr["controls"]["elevator_deg"]) > 0.1  # a real deflection, so rad vs deg matters
    assert s["final"]["alpha_deg"] == pytest.approx(tr["alpha_deg"], abs=1e-6)  # held for 1 s from the trim
    for key, unit in s["units"].items():  # every angle and rate says its unit in its name
        assert unit not in ("rad", "rad/s", "fraction")
        assert (unit == "deg") == key.endswith("_deg") and (unit == "deg/s") == key.endswith("_deg_s"), key
    header = (tmp_path / "history.csv").read_text().splitlines()[0].split(",")
    last = np.loadtxt(tmp_path / "history.csv", delimiter=",", skiprows=1)[-1]
    for col, value in zip(header, last):
        name, unit = col[:-1].split(" [")
        key = name + {"deg": "_deg", "deg/s": "_deg_s"}.get(unit, "")
        if key in s["final"]:
            assert s["units"][key] == unit and value == pytest.approx(s["final"][key], rel=1e-8, abs=1e-9), col
