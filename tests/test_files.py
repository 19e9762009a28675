"""Malformed aircraft files: one clear message naming file, field, value and expectation,
and exit code 2 from the CLI (no traceback)."""

import re
from pathlib import Path

import pytest
import yaml

from flightdyn.cli import main
from flightdyn.errors import InputError
from flightdyn.examples import HERE
from flightdyn.io.files import load_aircraft

BASE = yaml.safe_load((HERE / "navion_textbook.yaml").read_text())


def _write(tmp_path: Path, data, name="plane.yaml") -> Path:
    p = tmp_path / name
    p.write_text(data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False))
    return p


def _with(path_keys, value):
    import copy

    d = copy.deepcopy(BASE)
    node = d
    for k in path_keys[:-1]:
        node = node[k]
    if value is KeyError:
        del node[path_keys[-1]]
    else:
        node[path_keys[-1]] = value
    return d


CASES = {
    "missing required field": (_with(["reference", "span"], KeyError), [r"reference\.span", "missing"]),
    "wrong dimension": (_with(["reference", "area"], "5 kg"), [r"reference\.area", "5 kg", "area", "dimension"]),
    "negative mass": (_with(["mass", "mass"], "-2750 lb"), [r"mass\.mass", "positive mass"]),
    "not positive definite": (_with(["mass", "Ixx"], "-1048 slug*ft^2"), ["mass", "positive definite"]),
    "triangle inequality": (_with(["mass", "Izz"], "9000 slug*ft^2"), ["mass", "triangle inequality"]),
    "unknown key (typo)": (_with(["reference", "aera"], "184 ft^2"), [r"reference\.aera", "did you mean 'area'"]),
    "unknown derivative": (_with(["aerodynamics", "Cmalpha"], -0.683), [r"aerodynamics\.Cmalpha", "did you mean"]),
    "non-numeric value": (_with(["reference", "chord"], "five feet"), [r"reference\.chord", "five feet", "length"]),
    "NaN": (_with(["aerodynamics", "CLa"], float("nan")), [r"aerodynamics\.CLa", "nan", "finite"]),
    "infinity": (_with(["reference", "span"], ".inf ft"), [r"reference\.span", "inf"]),
    "bare number for a dimensional value": (_with(["reference", "span"], 10.2), [r"reference\.span", "unit"]),
}


@pytest.mark.parametrize("case", list(CASES))
def test_malformed_file_gives_clear_error(tmp_path, case):
    data, patterns = CASES[case]
    p = _write(tmp_path, data)
    with pytest.raises(InputError) as exc:
        load_aircraft(p)
    msg = str(exc.value)
    assert str(p) in msg
    for pat in patterns:
        assert re.search(pat, msg, re.IGNORECASE), f"{pat!r} not in {msg!r}"


@pytest.mark.parametrize(
    "text,pattern",
    [
        ("", "empty"),
        ("name: [unclosed\n  x: {", "not valid YAML.*line"),
        ("- just\n- a list\n", "not a mapping"),
        ("# only a comment\n", "no data"),
    ],
)
def test_empty_or_non_yaml_file(tmp_path, text, pattern):
    p = _write(tmp_path, text)
    with pytest.raises(InputError, match=pattern):
        load_aircraft(p)


@pytest.mark.parametrize("case", list(CASES))
def test_cli_exit_code_and_no_traceback(tmp_path, case, capsys):
    p = _write(tmp_path, CASES[case][0])
    code = main(["simulate", str(p), "--duration", "1", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2
    assert "Traceback" not in err and str(p) in err


def test_unknown_example_name_lists_the_examples():
    with pytest.raises(InputError, match="navion-textbook"):
        load_aircraft("navoin")


def test_units_are_converted_to_si():
    ac = load_aircraft("navion-textbook")
    assert ac.reference.area == pytest.approx(184 * 0.09290304)
    assert ac.reference.span == pytest.approx(33.4 * 0.3048)
    assert ac.mass.state(0).mass == pytest.approx(2750 * 0.45359237)
    assert ac.mass.state(0).inertia[0, 0] == pytest.approx(1048 * 14.593903 * 0.3048**2, rel=1e-6)
    assert ac.controls["elevator"].min == pytest.approx(-0.5235988, rel=1e-6)


def test_a_scenario_or_geometry_file_given_as_the_aircraft_is_explained(tmp_path):
    """A scenario (or a geometry) where an aircraft file is expected: an error that says what
    the file is and how to fly it, not a schema error about missing aircraft fields."""
    with pytest.raises(InputError) as exc:
        load_aircraft("navion-scenario")
    text = str(exc.value)
    assert "a scenario file, not an aircraft" in text
    assert "flightdyn simulate navion-scenario" in text and "--scenario navion-scenario" in text
    g = tmp_path / "wing.yaml"
    g.write_text("surfaces:\n  - name: wing\n")
    with pytest.raises(InputError, match="a geometry file, not an aircraft"):
        load_aircraft(g)
