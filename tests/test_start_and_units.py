"""One interface, part A: one unit rule for every output, the start of a run (climb, turn,
sideslip, sea level, the aircraft's own default speed and altitude), scenarios run from the
command line and from Python, and Python errors as clear as the command line's.

Physics: a coordinated turn turns at psi_dot = g tan(mu) / V (mu the bank of the lift about
the velocity, sin(phi) cos(theta) = cos(beta) sin(mu); Stevens & Lewis sec. 3.6), a steady
climb rises at V sin(gamma), the sea-level ISA density is 1.225 kg/m^3 and the stall speed is
sqrt(2 W / (rho S CLmax)) (Anderson, *Aircraft Performance and Design*).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import flightdyn as fd
from flightdyn.cli import main
from flightdyn.errors import InputError

G0 = 9.80665  # standard gravity [m/s^2]
RHO0 = 1.225  # ISA sea-level density [kg/m^3]
FT = 0.3048


def _isa_density(h: float) -> float:
    """ISA troposphere density, written out here (U.S. Standard Atmosphere 1976)."""
    T0, L, R = 288.15, 0.0065, 287.05287
    return RHO0 * (1.0 - L * h / T0) ** (G0 / (R * L) - 1.0)


def _csv(path):
    header = path.read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return {h.split(" [")[0]: data[:, i] for i, h in enumerate(header)}


def _climb_rate(h, k=0):
    """-down_dot from the body velocity and the Euler angles of a CSV row (degrees):
    u sin(theta) - v sin(phi) cos(theta) - w cos(phi) cos(theta)."""
    ph, th = math.radians(h["phi"][k]), math.radians(h["theta"][k])
    return h["u"][k] * math.sin(th) - h["v"][k] * math.sin(ph) * math.cos(th) - h["w"][k] * math.cos(ph) * math.cos(th)


def _turn_rate_expected(phi, theta, beta, V):
    """g tan(mu) / V with the lift's bank mu from the body angles (level turn)."""
    mu = math.asin(math.sin(phi) * math.cos(theta) / math.cos(beta))
    return G0 * math.tan(mu) / V


# ---------------------------------------------------------------- start conditions
def test_simulate_bank_climb_and_sideslip_options_start_in_that_steady_flight(tmp_path, capsys):
    out = tmp_path / "turn"
    assert (
        main(["simulate", "navion", "--speed", "50", "--bank", "30", "--duration", "4", "--out", str(out), "--json"])
        == 0
    )
    s = json.loads(capsys.readouterr().out)
    assert s["start"]["kind"] == "turn trim" and s["start"]["bank_deg"] == pytest.approx(30.0)
    h = _csv(out / "history.csv")
    assert h["phi"][0] == pytest.approx(30.0, abs=1e-9)
    rate = np.polyfit(h["t"], np.unwrap(np.radians(h["psi"])), 1)[0]
    want = _turn_rate_expected(*np.radians([h["phi"][0], h["theta"][0], h["beta"][0]]), h["V"][0])
    assert rate == pytest.approx(want, rel=1e-6)
    assert np.ptp(h["altitude"]) < 1e-4  # level: a steady turn

    out = tmp_path / "climb"
    assert (
        main(
            [
                "simulate",
                "navion",
                "--speed",
                "50",
                "--climb-angle",
                "3",
                "--duration",
                "4",
                "--out",
                str(out),
                "--json",
            ]
        )
        == 0
    )
    capsys.readouterr()
    h = _csv(out / "history.csv")
    assert _climb_rate(h) == pytest.approx(50.0 * math.sin(math.radians(3.0)), rel=1e-8)
    assert (h["altitude"][1] - h["altitude"][0]) / (h["t"][1] - h["t"][0]) == pytest.approx(
        50.0 * math.sin(math.radians(3.0)), rel=1e-4
    )  # and it climbs at that rate

    out = tmp_path / "slip"
    assert (
        main(["simulate", "navion", "--speed", "50", "--sideslip", "4", "--duration", "4", "--out", str(out), "--json"])
        == 0
    )
    capsys.readouterr()
    h = _csv(out / "history.csv")
    assert h["beta"][0] == pytest.approx(4.0, abs=1e-9) and h["beta"][-1] == pytest.approx(4.0, abs=1e-4)


def test_scenario_trim_takes_gamma_bank_and_sideslip_as_python_does(tmp_path):
    sc = tmp_path / "turn.yaml"
    sc.write_text(
        "aircraft: navion\ninitial:\n  trim: {speed: 100 kt, altitude: 2000 ft, bank: 20 deg}\nduration: 3 s\n"
    )
    res = fd.run_scenario(sc)
    h = res.history
    V = 100 * 1852 / 3600
    assert h["V"][0] == pytest.approx(V, rel=1e-9) and h["altitude"][0] == pytest.approx(2000 * FT)
    assert h["phi"][0] == pytest.approx(math.radians(20.0), abs=1e-12)
    rate = np.polyfit(h.t, np.unwrap(h["psi"]), 1)[0]
    assert rate == pytest.approx(_turn_rate_expected(h["phi"][0], h["theta"][0], h["beta"][0], V), rel=1e-6)
    py = fd.simulate(
        fd.load_aircraft("navion"), duration=3.0, trim={"speed": V, "altitude": 2000 * FT, "bank": math.radians(20.0)}
    )
    np.testing.assert_allclose(py.history["psi"], h["psi"], rtol=1e-9, atol=1e-12)  # the file's trim is Python's

    sc.write_text(
        "aircraft: navion\ninitial:\n  trim: {speed: 50 m/s, altitude: 500 m, gamma: 4 deg, "
        "sideslip: 2 deg}\nduration: 2 s\n"
    )
    h = fd.run_scenario(sc).history
    assert h["beta"][0] == pytest.approx(math.radians(2.0), abs=1e-12)
    assert (h["altitude"][1] - h["altitude"][0]) / (h.t[1] - h.t[0]) == pytest.approx(
        50.0 * math.sin(math.radians(4.0)), rel=1e-4
    )

    sc.write_text("aircraft: navion\ninitial:\n  trim: {speed: 50 m/s, alt: 500 m}\n")
    with pytest.raises(InputError, match=r"initial\.trim\.alt.*did you mean 'altitude'"):
        fd.run_scenario(sc)


def test_a_flight_may_start_at_sea_level_with_a_warning_about_the_ground(tmp_path, capsys):
    assert (
        main(
            [
                "simulate",
                "navion",
                "--speed",
                "50",
                "--altitude",
                "0",
                "--duration",
                "3",
                "--out",
                str(tmp_path),
                "--json",
            ]
        )
        == 0
    )
    s = json.loads(capsys.readouterr().out)
    assert s["stop_reason"] == "duration"  # the doublet at 5 s is not reached
    h = _csv(tmp_path / "history.csv")
    assert h["altitude"][0] == 0.0
    assert h["qbar"][0] == pytest.approx(0.5 * RHO0 * 50.0**2, rel=1e-7)  # p0/(R T0) = 1.2250000 kg/m^3
    assert any("ground level" in w and "ground impact" in w for w in s["warnings"])
    with pytest.raises(InputError, match="ground level"):  # below the ground: refused
        fd.simulate(
            fd.load_aircraft("navion"),
            duration=1.0,
            trim={"speed": 50.0, "altitude": 0.0},
            stop=fd.simulation.StopCriteria(altitude_min=10.0),
        )


@pytest.mark.parametrize("name, altitude", [("vlm-uav", 100.0), ("navion-textbook", 1000.0)])
def test_the_default_start_is_13_times_the_stall_speed_of_the_aircraft(name, altitude, tmp_path, capsys):
    """The file's own numbers: W, S and CLmax give V_s = sqrt(2 W / (rho S CLmax)); a small
    UAV (under 25 kg) starts at 100 m, a light airplane at 1000 m."""
    from flightdyn.examples import resolve
    from flightdyn.io.strict_yaml import load_yaml
    from flightdyn.units import to_si

    raw = load_yaml(resolve(name).read_text(encoding="utf-8"), name)
    W = to_si(raw["mass"]["mass"], "mass") * G0
    S = to_si(raw["reference"]["area"], "area")
    vs = math.sqrt(2 * W / (_isa_density(altitude) * S * float(raw["aerodynamics"]["CLmax"])))
    assert main(["simulate", name, "--duration", "2", "--out", str(tmp_path), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["stop_reason"] == "duration"
    assert s["start"]["altitude"] == altitude
    assert s["start"]["speed"] == pytest.approx(1.3 * vs, rel=1e-6)
    assert "stall speed" in s["start"]["basis"]


def test_one_default_duration_everywhere(tmp_path):
    from flightdyn.simulation import DEFAULT_DURATION

    assert DEFAULT_DURATION == 60.0
    ac = fd.load_aircraft("navion-textbook")
    assert fd.simulate(ac, output_rate=1.0).stop_time == DEFAULT_DURATION
    sc = tmp_path / "plain.yaml"
    sc.write_text("aircraft: navion-textbook\ninitial:\n  trim: {speed: 50 m/s, altitude: 1000 m}\n")
    assert fd.run_scenario(sc, output_rate=1.0).stop_time == DEFAULT_DURATION


def test_a_scenario_runs_by_its_aircraft_key_and_as_the_aircraft_argument(tmp_path, capsys):
    runs = {}
    for key, args in (
        ("named", ["simulate", "navion-hold"]),
        ("option", ["simulate", "--scenario", "navion-hold"]),
        ("dash", ["simulate", "-", "--scenario", "navion-hold"]),
    ):
        assert main([*args, "--duration", "2", "--out", str(tmp_path / key), "--json"]) == 0
        runs[key] = json.loads(capsys.readouterr().out)
    assert runs["named"]["aircraft"] == "Ryan Navion"
    assert runs["named"]["final"] == runs["option"]["final"] == runs["dash"]["final"]
    py = fd.run_scenario("navion-hold", duration=2.0).summary()
    assert py["final"] == runs["named"]["final"]  # Python and the command line: one run
    # the AIRCRAFT argument replaces the scenario's aircraft
    assert (
        main(
            [
                "simulate",
                "navion-textbook",
                "--scenario",
                "navion-hold",
                "--duration",
                "1",
                "--out",
                str(tmp_path / "other"),
                "--json",
            ]
        )
        == 0
    )
    assert json.loads(capsys.readouterr().out)["aircraft"] == "Ryan Navion (textbook)"
    # a scenario without an aircraft key needs one
    sc = tmp_path / "noac.yaml"
    sc.write_text("initial:\n  trim: {speed: 50 m/s, altitude: 500 m}\nduration: 1 s\n")
    assert main(["simulate", "--scenario", str(sc), "--out", str(tmp_path / "x")]) == 2
    assert "names no aircraft" in capsys.readouterr().err


def test_the_command_line_flies_the_library_flight_setup(tmp_path, capsys):
    """`flightdyn simulate` is flightdyn.scenario.flight_setup and simulate_with_warnings: the
    same flight, exactly, for the default flight of an aircraft and for a scenario named as
    the aircraft.  The default flight starts in level trim (no climb rate, still none before
    the input) and its elevator doublet is +2 deg for 0.5 s from 5 s, then -2 deg for 0.5 s,
    about the trim elevator."""
    from flightdyn.scenario import apply_overrides, flight_setup, simulate_with_warnings

    for name in ("navion", "navion-hold"):
        assert (
            main(["simulate", name, "--duration", "6", "--output-rate", "20", "--out", str(tmp_path / name), "--json"])
            == 0
        )
        cli = json.loads(capsys.readouterr().out)
        ac, kw, file, said = flight_setup(name)
        assert (file is None) == (name == "navion") and said == []
        res, said = simulate_with_warnings(ac, apply_overrides(kw, {"duration": 6.0, "output_rate": 20.0}))
        assert said == cli["warnings"] == []
        assert res.summary()["final"] == cli["final"] and res.summary()["start"] == cli["start"]
    ac, kw, _, _ = flight_setup("navion")
    res, _ = simulate_with_warnings(ac, apply_overrides(kw, {"duration": 6.0, "output_rate": 20.0}))
    h, t = res.history, res.history.t
    de = np.asarray(h["elevator"]) - h["elevator"][0]
    assert np.all(de[t < 5.0] == 0.0)
    assert de[(t > 5.0) & (t < 5.5)] == pytest.approx(math.radians(2.0), abs=1e-12)
    assert de[(t > 5.5) & (t < 6.0)] == pytest.approx(-math.radians(2.0), abs=1e-12)
    assert abs(_climb_rate_py(res, 0)) < 1e-9 and abs(_climb_rate_py(res, int(np.searchsorted(t, 4.9)))) < 1e-6


def _climb_rate_py(res, k):
    """-down_dot of sample k of a history in SI (radians)."""
    h = res.history
    ph, th = h["phi"][k], h["theta"][k]
    return h["u"][k] * math.sin(th) - h["v"][k] * math.sin(ph) * math.cos(th) - h["w"][k] * math.cos(ph) * math.cos(th)


def test_run_scenario_overrides_and_its_errors():
    res = fd.run_scenario("navion-hold", duration=1.0, trim={"speed": "60 m/s"})
    assert res.history["V"][0] == pytest.approx(60.0) and res.history["altitude"][0] == pytest.approx(1000.0)
    assert res.stop_time == 1.0
    with pytest.raises(InputError, match="did you mean 'duration'"):
        fd.run_scenario("navion-hold", durration=1.0)
    with pytest.raises(InputError, match="scenario file"):
        fd.run_scenario("no-such-scenario")


# ---------------------------------------------------------------- the Python API
def test_python_trim_takes_units_and_answers_typos():
    ac = fd.load_aircraft("navion-textbook")
    res = fd.simulate(ac, duration=1.0, trim={"speed": "176 ft/s", "altitude": "1000 ft", "bank": "10 deg"})
    assert res.history["V"][0] == pytest.approx(176 * FT, rel=1e-12)
    assert res.history["altitude"][0] == pytest.approx(1000 * FT, rel=1e-12)
    assert res.history["phi"][0] == pytest.approx(math.radians(10.0), abs=1e-12)
    from flightdyn.units import ureg

    q = fd.simulate(ac, duration=1.0, trim={"speed": ureg.Quantity(176, "ft/s"), "altitude": 1000 * FT})
    assert q.history["V"][0] == pytest.approx(176 * FT, rel=1e-12)
    with pytest.raises(InputError, match=r"'trim\.alt'.*did you mean 'altitude'\?"):
        fd.simulate(ac, duration=1.0, trim={"speed": 50.0, "alt": 0})
    with pytest.raises(InputError, match=r"trim\.speed.*'176 ft'.*a speed"):
        fd.simulate(ac, duration=1.0, trim={"speed": "176 ft", "altitude": 0})
    with pytest.raises(InputError, match="not both"):
        fd.simulate(ac, duration=1.0, trim={"speed": 50.0}, x0=np.zeros(13))


def test_the_package_names_its_api_lazily():
    names = dir(fd)
    for name in ("simulate", "load_aircraft", "load_scenario", "run_scenario", "trim"):
        assert name in names and callable(getattr(fd, name))
    code = "import flightdyn, sys; dir(flightdyn); print(any(m in sys.modules for m in ('numpy', 'pint', 'numba')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60).stdout
    assert out.strip() == "False"  # import flightdyn stays cheap


# ---------------------------------------------------------------- the unit rule
def test_vlm_controls_are_radians_in_python_and_degrees_on_the_command_line(capsys):
    from flightdyn.aero.vlm import VortexLattice, load_geometry

    assert main(["vlm", "vlm-uav.avl", "--alpha", "4", "--control", "elevator=3", "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)
    vl = VortexLattice(load_geometry("vlm-uav.avl"))
    py = vl.solve(alpha=math.radians(4.0), controls={"elevator": math.radians(3.0)})
    zero = vl.solve(alpha=math.radians(4.0))
    assert cli["CL"] == pytest.approx(py.CL, rel=1e-12) and cli["Cm"] == pytest.approx(py.Cm, rel=1e-12)
    # a small deflection [rad] changes Cm by the control derivative (per rad) times it
    small = vl.solve(alpha=math.radians(4.0), controls={"elevator": math.radians(0.01)})
    assert small.Cm - zero.Cm == pytest.approx(zero.controls["elevator"]["Cm"] * math.radians(0.01), rel=1e-4)


def test_json_outputs_name_every_angle_with_its_unit(capsys):
    """trim, modes and spin-modes JSON hold no angle or rate under a bare name; the trim's
    state and controls are in degrees, consistent with its SI attributes."""
    from flightdyn.analysis.trim import trim

    assert main(["trim", "navion", "--speed", "50", "--bank", "20", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    tr = trim(fd.load_aircraft("navion"), 50.0, 0.0, bank=math.radians(20.0))
    assert d["controls"]["elevator_deg"] == pytest.approx(math.degrees(tr.controls["elevator"]), rel=1e-9)
    assert d["controls"]["throttle"] == pytest.approx(tr.controls["throttle"], rel=1e-9)
    assert d["state"]["r_deg_s"] == pytest.approx(math.degrees(tr.state[8]), rel=1e-9)
    assert d["turn_rate_deg_s"] == pytest.approx(math.degrees(tr.turn_rate), rel=1e-9)
    bare = {
        "alpha",
        "beta",
        "phi",
        "theta",
        "psi",
        "gamma",
        "elevator",
        "aileron",
        "rudder",
        "p",
        "q",
        "r",
        "turn_rate",
        "spin_rate",
        "bank",
        "sideslip",
        "heading",
    }

    def walk(obj, path=""):
        if isinstance(obj, dict):
            for k, v in obj.items():
                assert not (k in bare and isinstance(v, float)), f"{path}.{k} is an angle without its unit"
                walk(v, f"{path}.{k}")
        elif isinstance(obj, list):
            for v in obj:
                walk(v, path)

    walk(d)
    assert main(["modes", "navion", "--speed", "50", "--json"]) == 0
    m = json.loads(capsys.readouterr().out)
    walk({k: v for k, v in m.items() if k != "coupling"})
