"""No silent wrong answers: a typo or an unwise input is an error or a warning, never a
plausible wrong number.

1. a key written twice in a YAML file (aircraft, scenario, geometry) is an error naming the
   file, the key and both lines;
2. a derivative of a control the aircraft does not declare is an error naming both;
3. inputs beyond a control's limits, or starting before t = 0, are warned about before the run;
4. derivatives unlike any real airplane's are warned about (value, unit, what airplanes have),
   and the CLmax a trim reports is the file's;
5. a vortex lattice outside small angles or beyond Prandtl-Glauert, and a flight above the
   Mach number of low-speed derivatives, are warned about;
and the bundled aircraft load and fly without any of these warnings.
"""

from __future__ import annotations

import json
import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

import flightdyn as fd
from flightdyn.aero.checks import check_control_derivatives, derivative_warnings
from flightdyn.cli import main
from flightdyn.errors import InputError
from flightdyn.examples import HERE
from flightdyn.inputs import Pulse, Step, Table, check_signals
from flightdyn.io.files import load_aircraft, load_scenario
from flightdyn.io.strict_yaml import load_yaml

TEXTBOOK = (HERE / "navion_textbook.yaml").read_text(encoding="utf-8")
VLM_UAV = (HERE / "vlm_uav.yaml").read_text(encoding="utf-8")
DEG = math.pi / 180.0


def _write(tmp_path: Path, text: str, name: str = "plane.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _line_of(text: str, line: str, nth: int = 0) -> int:
    hits = [i + 1 for i, ln in enumerate(text.splitlines()) if ln.strip() == line.strip()]
    return hits[nth]


def _user_warnings(record) -> list[str]:
    """UserWarnings of flightdyn (its own, or pointed at the caller), not other packages'."""

    def ours(filename: str) -> bool:
        f = str(filename).replace("\\", "/")
        return "/flightdyn/" in f or "site-packages" not in f  # flightdyn installed or in place

    return [str(w.message) for w in record if issubclass(w.category, UserWarning) and ours(w.filename)]


def _textbook_with(**subs) -> str:
    text = TEXTBOOK
    for old, new in subs.items():
        assert old in text, old
        text = text.replace(old, new)
    return text


# ----------------------------------------------------------------- 1. duplicate keys


def test_a_derivative_written_twice_is_an_error_with_both_lines(tmp_path):
    text = TEXTBOOK.replace("  Cmq: -9.96\n", "  Cmq: -9.96\n  Cma: 0.2\n")
    p = _write(tmp_path, text)
    first, second = _line_of(text, "Cma: -0.683"), _line_of(text, "Cma: 0.2")
    with pytest.raises(InputError) as exc:
        load_aircraft(p)
    msg = str(exc.value)
    assert str(p) in msg and "'aerodynamics.Cma'" in msg
    assert f"line {first}" in msg and f"line {second}" in msg and "twice" in msg
    assert exc.value.field == "aerodynamics.Cma" and exc.value.file == str(p)


def test_duplicate_keys_in_a_scenario_and_a_geometry_file(tmp_path):
    sc = _write(
        tmp_path,
        "initial:\n  trim: {speed: 50 m/s, altitude: 500 m}\nduration: 10 s\ndt: 0.01 s\nduration: 20 s\n",
        "sc.yaml",
    )
    with pytest.raises(InputError, match=r"key 'duration' is written twice \(line 3 and line 5\)"):
        load_scenario(sc)
    geom = {
        "title": "w",
        "reference": {"area": "10 m^2", "chord": "1 m", "span": "10 m"},
        "surfaces": [
            {
                "name": "Wing",
                "n_chord": 4,
                "n_span": 6,
                "y_duplicate": 0.0,
                "sections": [{"le": [0, 0, 0], "chord": 1.0}, {"le": [0, 5, 0], "chord": 1.0}],
            }
        ],
    }
    text = yaml.safe_dump(geom, sort_keys=False).replace("  chord: 1 m\n", "  chord: 1 m\n  chord: 2 m\n", 1)
    g = _write(tmp_path, text, "wing.yaml")
    from flightdyn.aero.vlm import load_geometry

    with pytest.raises(InputError, match=r"wing\.yaml: key 'reference\.chord' is written twice"):
        load_geometry(g)


def test_duplicate_key_exits_2_from_the_cli(tmp_path, capsys):
    p = _write(tmp_path, TEXTBOOK.replace("  CLa: 4.44\n", "  CLa: 4.44\n  CLa: 5.0\n"))
    assert main(["trim", str(p), "--speed", "53.6"]) == 2
    err = capsys.readouterr().err
    assert "aerodynamics.CLa" in err and "twice" in err


def test_strict_loader_reads_what_safe_load_reads_and_keeps_merge_keys():
    for p in sorted(HERE.glob("*.yaml")):
        text = p.read_text(encoding="utf-8")
        assert load_yaml(text, p.name) == yaml.safe_load(text), p.name
    # a key next to a merge overrides the merged one: YAML's meaning, not a duplicate
    data = load_yaml("base: &b {CLa: 4.4, Cma: -0.7}\nother: {<<: *b, Cma: -0.9}\n")
    assert data["other"] == {"CLa": 4.4, "Cma": -0.9}
    # equal keys in different mappings are fine; in a list item's mapping they are not
    assert load_yaml("a: {x: 1}\nb: {x: 2}\n") == {"a": {"x": 1}, "b": {"x": 2}}
    with pytest.raises(InputError, match=r"key 'items\[1\]\.x' is written twice \(line 3 and line 4\)"):
        load_yaml("items:\n  - {x: 1}\n  - x: 1\n    x: 2\n", "f.yaml")


# ----------------------------------------------------------------- 2. undeclared controls


def test_aileron_derivatives_without_an_aileron_are_an_error(tmp_path):
    text = re.sub(r"  aileron: \{.*\}\n", "", TEXTBOOK)
    p = _write(tmp_path, text)
    with pytest.raises(InputError) as exc:
        load_aircraft(p)
    msg = str(exc.value)
    assert "Clda" in msg and "Cnda" in msg and "'aileron'" in msg and str(p) in msg
    assert "declared: elevator, rudder, throttle" in msg
    assert exc.value.field == "aerodynamics.Clda"


def test_no_controls_section_with_elevator_derivatives_is_an_error(tmp_path, capsys):
    text = re.sub(r"controls:\n(  .*\n)+", "", TEXTBOOK)
    assert "\ncontrols:" not in text
    p = _write(tmp_path, text)
    with pytest.raises(InputError) as exc:
        load_aircraft(p)
    msg = str(exc.value)
    assert "'elevator'" in msg and "CLde" in msg and "Cmde" in msg
    assert main(["trim", str(p), "--speed", "53.6"]) == 2  # not "no pitch control"
    assert "elevator" in capsys.readouterr().err


def test_a_zero_derivative_of_an_undeclared_control_is_accepted(tmp_path):
    text = (
        re.sub(r"  aileron: \{.*\}\n", "", TEXTBOOK)
        .replace("  Clda: -0.134\n", "  Clda: 0\n")
        .replace("  Cnda: -0.0035\n", "")
    )
    ac = load_aircraft(_write(tmp_path, text))  # nothing is lost: no error
    assert "aileron" not in ac.controls


def test_vlm_controls_must_be_declared_or_mapped(tmp_path):
    base = VLM_UAV.replace("geometry: vlm_uav.avl", f"geometry: {HERE / 'vlm_uav.avl'}")
    no_rudder = re.sub(r"  rudder: \{.*\}\n", "", base)
    with pytest.raises(InputError) as exc:
        load_aircraft(_write(tmp_path, no_rudder))
    assert "'rudder'" in str(exc.value) and "lattice" in str(exc.value)
    # an explicit map that leaves the rudder out is a choice, not a silent drop
    mapped = no_rudder.replace("  CLmax: 1.2\n", "  CLmax: 1.2\n  controls: {elevator: elevator, aileron: aileron}\n")
    ac = load_aircraft(_write(tmp_path, mapped, "mapped.yaml"))
    assert set(ac.aero.d.controls) == {"elevator", "aileron"}
    # ... but a map onto an undeclared control is refused, naming the map entry
    bad = mapped.replace("aileron: aileron}", "aileron: aileron, rudder: -rudder}")
    with pytest.raises(InputError, match=r"aerodynamics\.controls\.rudder"):
        load_aircraft(_write(tmp_path, bad, "bad.yaml"))


def test_rotary_static_model_controls_are_checked():
    ac = load_aircraft("model-a")
    raw = load_yaml((HERE / "model_a.yaml").read_text(encoding="utf-8"))["aerodynamics"]
    declared = {k: v for k, v in ac.controls.items() if k != "aileron"}
    with pytest.raises(InputError, match=r"aerodynamics\.static\.Clda.*'aileron'"):
        check_control_derivatives(ac.aero, raw, declared, "model_a.yaml")


# ----------------------------------------------------------------- 3. inputs beyond limits


@pytest.fixture(scope="module")
def navion():
    return load_aircraft("navion")


def test_throttle_step_beyond_its_limit_warns_and_is_clipped(navion):
    with pytest.warns(UserWarning) as rec:
        res = fd.simulate(
            navion, duration=2.0, trim={"speed": 53.6, "altitude": 1000.0}, inputs={"throttle": Step(1.0, 5.0)}
        )
    msgs = [m for m in _user_warnings(rec) if "'throttle'" in m]
    assert len(msgs) == 1
    thr0 = res.initial_controls["throttle"]
    assert f"reaches {thr0 + 5.0:.3g}" in msgs[0] and f"{thr0 + 4.0:.3g} beyond" in msgs[0]
    assert "max 1" in msgs[0] and "clips" in msgs[0]
    # what was flown: the throttle at its limit from t = 1 s
    thr = res.history.channels["throttle"]
    assert np.max(thr) == pytest.approx(1.0) and thr[-1] == pytest.approx(1.0)


def test_elevator_of_90_deg_warns_in_degrees(navion):
    sig = {"elevator": Pulse(1.0, 0.5, 90 * DEG)}
    with pytest.warns(UserWarning, match=r"'elevator' reaches .* deg .* beyond its limit \(max 20 deg\)"):
        fd.simulate(navion, duration=1.2, trim={"speed": 53.6, "altitude": 1000.0}, inputs=sig)
    # one line per control, with the largest excess: 90 deg plus the trim elevator, minus 20
    base = {"elevator": -0.01}
    (msg,) = check_signals(sig, base, navion.controls, 2.0)
    assert f"{90 - 20 + np.degrees(-0.01):.3g} deg beyond" in msg


def test_input_that_starts_before_t0_warns(navion):
    with pytest.warns(UserWarning, match=r"'aileron' starts at t = -1 s, before the run begins"):
        fd.simulate(
            navion,
            duration=1.0,
            trim={"speed": 53.6, "altitude": 1000.0},
            inputs={"aileron": Pulse(-1.0, 0.5, 2 * DEG)},
        )


def test_signal_check_sees_a_pulse_between_grid_points(navion):
    # 0.1 ms wide, far narrower than the 0.025 s spacing of the 4001-point grid of a 100 s run
    sig = {"rudder": Pulse(37.01234, 1e-4, 30 * DEG)}
    (msg,) = check_signals(sig, {"rudder": 0.0}, navion.controls, 100.0)
    assert "'rudder' reaches 30 deg" in msg and "15 deg beyond" in msg and "max 15 deg" in msg
    # a table passing beyond the lower limit only at one of its points
    tab = {"elevator": Table((0.0, 3.3333, 10.0), (0.0, -35 * DEG, 0.0), absolute=True)}
    (msg,) = check_signals(tab, {}, navion.controls, 10.0)
    assert "t = 3.33 s" in msg and "min -30 deg" in msg and "5 deg beyond" in msg
    # inside the limits: nothing to say
    assert check_signals({"elevator": Pulse(1.0, 1.0, 5 * DEG)}, {"elevator": 0.0}, navion.controls, 10.0) == []


def test_cli_scenario_with_a_clipped_input_reports_it(tmp_path, capsys):
    sc = _write(
        tmp_path,
        "initial:\n  trim: {speed: 53.6 m/s, altitude: 1000 m}\n"
        "inputs:\n  throttle: {type: step, start: 1 s, amplitude: 5}\nduration: 2 s\n",
        "sc.yaml",
    )
    assert main(["simulate", "navion", "--scenario", str(sc), "--out", str(tmp_path), "--json"]) == 0
    out = capsys.readouterr()
    assert "warning: input 'throttle' reaches" in out.err
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert any("'throttle'" in w and "max 1" in w for w in summary["warnings"])


# ----------------------------------------------------------------- 4. plausibility


def test_lift_slope_per_degree_by_mistake_warns(tmp_path):
    p = _write(tmp_path, _textbook_with(**{"  CLa: 4.44\n": "  CLa: 4.44 1/deg\n"}))
    with pytest.warns(UserWarning) as rec:
        ac = load_aircraft(p)
    assert ac.aero.d.CLa == pytest.approx(4.44 * 180 / math.pi)
    (msg,) = [m for m in _user_warnings(rec) if "CLa" in m]
    assert str(p) in msg and "aerodynamics.CLa = 254 per rad" in msg and "'4.44 1/deg'" in msg
    assert "per-degree" in msg and "2 pi" in msg and "Nelson" in msg


@pytest.mark.parametrize(
    "old, new, words",
    [
        ("  Cmq: -9.96\n", "  Cmq: 9.96\n", ["aerodynamics.Cmq = +9.96 per rad", "pitch damping", "-3 to -40"]),
        ("  Clp: -0.410\n", "  Clp: 0.41\n", ["aerodynamics.Clp = +0.41 per rad", "roll damping", "-0.3 to -0.8"]),
        ("  Cnb: 0.071\n", "  Cnb: -0.071\n", ["aerodynamics.Cnb = -0.071 per rad", "directionally unstable"]),
        ("  Cma: -0.683\n", "  Cma: 0.2\n", ["aerodynamics.Cma = +0.2 per rad", "statically unstable", "legal"]),
        ("  CLa: 4.44\n", "  CLa: -4.44\n", ["aerodynamics.CLa = -4.44 per rad", "negative"]),
        # (without a stall: with CLmax, a lift that never reaches it within 30 deg is an error first)
        ("  CLa: 4.44\n", "  CLa: 0.0775\n", ["aerodynamics.CLa = 0.0775 per rad", "per-degree value", "4.44 per rad"]),
    ],
)
def test_implausible_derivative_warns(tmp_path, old, new, words):
    subs = {old: new, "  CLmax: 1.47\n": ""} if new == "  CLa: 0.0775\n" else {old: new}
    p = _write(tmp_path, _textbook_with(**subs))
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        try:
            load_aircraft(p)
        except InputError:  # a negative lift slope has no stall to place: the warning came first
            pass
    msgs = _user_warnings(rec)
    assert len(msgs) == 1, msgs
    for w in words + [str(p), "Etkin & Reid"]:
        assert w in msgs[0], (w, msgs[0])


def test_cli_trim_prints_the_plausibility_warning(tmp_path, capsys):
    p = _write(tmp_path, _textbook_with(**{"  CLa: 4.44\n": "  CLa: 4.44 1/deg\n"}))
    main(["trim", str(p), "--speed", "53.6"])
    err = capsys.readouterr().err
    assert "warning:" in err and "aerodynamics.CLa = 254 per rad" in err


def test_cli_simulate_lists_load_warnings_in_the_summary(tmp_path, capsys):
    p = _write(tmp_path, _textbook_with(**{"  Clp: -0.410\n": "  Clp: 0.41\n"}))
    assert main(["simulate", str(p), "--duration", "1", "--out", str(tmp_path), "--json"]) == 0
    assert "warning: " in capsys.readouterr().err
    said = json.loads((tmp_path / "summary.json").read_text())["warnings"]
    assert len(said) == 1 and "aerodynamics.Clp = +0.41 per rad" in said[0]


def test_stall_cl_reported_is_the_files_clmax(tmp_path):
    from flightdyn.analysis.trim import stall_speed
    from flightdyn.errors import TrimError

    # a sharp stall (the 0.1 deg grid alone misses its peak by 1e-4)
    p = _write(tmp_path, _textbook_with(**{"  CLmax: 1.47\n": "  CLmax: 1.2345\n  stall_sharpness: 200\n"}))
    ac = load_aircraft(p)
    v_s, clmax = stall_speed(ac)
    assert clmax == pytest.approx(1.2345, abs=5e-6)
    W, S = ac.mass.state(0.0).mass * 9.80665, ac.reference.area
    assert v_s == pytest.approx(math.sqrt(2 * W / (1.225 * S * 1.2345)), rel=1e-5)
    with pytest.raises(TrimError, match=r"with CLmax 1\.23 at load factor"):
        fd.trim(ac, 0.9 * v_s, 0.0)


def test_trim_names_both_clmax_when_the_curve_cannot_reach_the_files(tmp_path):
    from flightdyn.errors import TrimError

    p = _write(tmp_path, _textbook_with(**{"  CLa: 4.44\n": "  CLa: 4.44 1/deg\n"}))
    with pytest.warns(UserWarning):
        ac = load_aircraft(p)
    with pytest.raises(TrimError) as exc:
        fd.trim(ac, 20.0, 0.0)
    assert "declared aerodynamics.CLmax 1.47 is not reached" in str(exc.value)


# ----------------------------------------------------------------- 5. VLM range, Mach


def test_vlm_at_95_deg_warns_in_text_and_json(capsys):
    assert main(["vlm", "vlm-uav.avl", "--alpha", "95", "--json"]) == 0
    out = capsys.readouterr()
    d = json.loads(out.out)
    (msg,) = d["warnings"]
    assert "alpha = 95 deg" in msg and "attached flow" in msg and "Katz & Plotkin" in msg
    assert "warning: vortex lattice of vlm_uav.avl: alpha = 95 deg" in out.err
    assert main(["vlm", "vlm-uav.avl", "--alpha", "95"]) == 0
    assert "alpha = 95 deg" in capsys.readouterr().err
    # inside the range: nothing to say
    assert main(["vlm", "vlm-uav.avl", "--alpha", "4", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["warnings"] == []


def test_vlm_sideslip_and_mach_beyond_the_lattice_warn():
    from flightdyn.aero.vlm import VortexLattice, load_geometry

    g = load_geometry("vlm-uav.avl")
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        VortexLattice(g, mach=0.8).solve(alpha=2 * DEG, beta=30 * DEG)
    msgs = _user_warnings(rec)
    assert any("beta = 30 deg" in m for m in msgs)
    assert any("Mach 0.8" in m and "Prandtl-Glauert" in m for m in msgs)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        VortexLattice(g, mach=0.3).solve(alpha=10 * DEG, beta=-5 * DEG)
    assert _user_warnings(rec) == []


def test_derivative_model_flight_at_high_mach_warns(navion):
    from flightdyn.dynamics import initial_state

    with pytest.warns(UserWarning, match=r"Ryan Navion starts at Mach 2\.0\d .*no compressibility"):
        fd.simulate(navion, duration=0.02, dt=0.01, x0=initial_state(altitude=10000.0, u=2.0 * 299.53))
    with pytest.warns(UserWarning, match=r"Mach 0\.7\d .*Prandtl-Glauert factor .* is 1\.4\d"):
        fd.simulate(navion, duration=0.02, dt=0.01, x0=initial_state(altitude=0.0 + 100.0, u=0.7 * 340.0))


def _tail_slide(ac):
    """A climb at 85 deg of pitch that runs out of speed: the airplane slides back, the air
    comes from behind (u < 0) and |alpha| passes 90 deg; the run is not stopped for it."""
    from flightdyn.dynamics import initial_state

    x0 = initial_state(altitude=3000.0, u=15.0, theta=85 * DEG)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        res = fd.simulate(ac, duration=3.0, dt=0.005, x0=x0, controls={"throttle": 0.0})
    said = [m for m in _user_warnings(rec) if "|alpha| reached" in m]
    h = res.history
    # in still air alpha = atan2(w, u) is beyond 90 deg exactly when the air comes from behind
    behind = h["u"] < 0.0
    assert np.array_equal(np.abs(h["alpha"]) > np.pi / 2, behind) and behind.any()
    assert res.stop_reason == "duration"
    (msg,) = said
    t_first = h.t[np.argmax(behind)]
    assert float(re.search(r"at t = (\S+) s", msg).group(1)) == pytest.approx(t_first, abs=5e-4)
    assert h.t[-1] > t_first + 1.0  # a warning, not a stop
    return msg


def test_derivative_model_flight_past_90_deg_of_alpha_warns_and_flies_on(navion):
    from dataclasses import replace

    from flightdyn.aero.derivatives import DerivativeModel

    msg = _tail_slide(navion)
    assert "Ryan Navion" in msg and "flat-plate" in msg and "Beard & McLain" in msg
    assert "no stall" not in msg and "jump" not in msg
    # no stall and a cross derivative: the linear terms at every angle are named
    d = replace(navion.aero.d, CLmax=float("inf"), Cna=-0.03)
    bare = replace(navion, aero=DerivativeModel(d, navion.reference))
    msg = _tail_slide(bare)
    assert "no stall (no CLmax)" in msg and "Cna alpha" in msg and "2 pi" in msg
    assert "CYa alpha" not in msg


def test_a_body_without_aerodynamics_past_90_deg_of_alpha_does_not_warn(navion):
    """An all-zero derivative model has no force at any angle: nothing to warn about."""
    from dataclasses import replace

    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
    from flightdyn.dynamics import initial_state

    bare = replace(navion, aero=DerivativeModel(StabilityDerivatives(), navion.reference))
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        x0 = initial_state(altitude=3000.0, u=15.0, theta=85 * DEG)
        res = fd.simulate(bare, duration=3.0, dt=0.005, x0=x0, controls={"throttle": 0.0})
    assert np.any(np.abs(res.history["alpha"]) > np.pi / 2)  # it falls back: the air comes from behind
    assert not [m for m in _user_warnings(rec) if "|alpha| reached" in m]


# ----------------------------------------------------------------- clean bundled aircraft


@pytest.mark.parametrize(
    "name, start",
    [
        ("navion", {"trim": {"speed": 53.6, "altitude": 1000.0}}),
        ("navion-textbook", {"trim": {"speed": 53.6, "altitude": 1000.0}}),
        ("vlm-uav", {"trim": {"speed": 18.0, "altitude": 200.0}}),
        ("model-a", {"state": dict(altitude=3000.0, u=31.69, w=4.45, theta=5 * DEG)}),
    ],
)
def test_bundled_aircraft_load_and_fly_without_warnings(name, start):
    from flightdyn.dynamics import initial_state

    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        ac = load_aircraft(name)
        kw = {"trim": start["trim"]} if "trim" in start else {"x0": initial_state(**start["state"])}
        inputs = {"elevator": Pulse(0.5, 0.5, 2 * DEG)}
        res = fd.simulate(ac, duration=2.0, inputs=inputs, **kw)
    assert _user_warnings(rec) == []
    assert res.stop_reason == "duration"
    assert derivative_warnings(ac.aero, None, name) == []


@pytest.mark.parametrize("scenario", ["navion-scenario", "navion-hold", "navion-altitude-hold", "model-a-spin"])
def test_bundled_scenarios_report_no_warnings(tmp_path, capsys, scenario):
    aircraft = "model-a" if scenario.startswith("model-a") else "navion"
    assert (
        main(["simulate", aircraft, "--scenario", scenario, "--duration", "3", "--out", str(tmp_path), "--json"]) == 0
    )
    capsys.readouterr()
    assert json.loads((tmp_path / "summary.json").read_text())["warnings"] == []


def test_batch_members_past_90_deg_of_alpha_warn_once_as_a_single_run_does(navion):
    """A batch of a tail slide and a level flight: one warning, naming one member of two and
    the slide's peak |alpha| from its summary, with the model's risks as a single run names
    them; the member's own flight is the single run's (its peak beyond 90 deg)."""
    from flightdyn.batch import simulate_batch
    from flightdyn.dynamics import initial_state

    slide = initial_state(altitude=3000.0, u=15.0, theta=85 * DEG)
    level = initial_state(altitude=3000.0, u=55.0)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        res = simulate_batch(
            navion,
            [{"x0": level}, {"x0": slide}],
            duration=3.0,
            dt=0.005,
            controls={"throttle": 0.0},
            summary_only=True,
        )
    (msg,) = [m for m in _user_warnings(rec) if "deg of |alpha|" in m]
    peak = max(abs(res.channel("alpha", "min")[1]), abs(res.channel("alpha", "max")[1]))
    assert peak > np.pi / 2 and max(abs(res.channel("alpha", "max")[0]), abs(res.channel("alpha", "min")[0])) < 0.5
    assert "1 of 2 members" in msg and "member 1:" in msg and f"{np.degrees(peak):.1f} deg" in msg
    assert "flat-plate" in msg and "Beard & McLain" in msg
