"""The file schemas (flightdyn.io.schema): each section's bad inputs give one message that
names the file, the field (dotted path), the value and the expectation; the CLI exits 2.

A table per file: (base file, the change to it, the pieces the message must hold).  The
pieces are the field path in quotes, the value as written (repr) and the words of the
expectation, so a message that loses any of them fails.
"""

from __future__ import annotations

import copy
import shutil
from pathlib import Path

import pytest
import yaml

from flightdyn.cli import main
from flightdyn.errors import InputError
from flightdyn.examples import HERE
from flightdyn.io.files import load_aircraft, load_scenario

GONE = object()  # the key removed
BASES = {
    name: yaml.safe_load((HERE / f"{name.replace('-', '_')}.yaml").read_text(encoding="utf-8"))
    for name in ("navion-textbook", "model-a", "vlm-uav", "navion-scenario")
}


def _changed(base: str, path: tuple, value):
    data = copy.deepcopy(BASES[base])
    node = data
    for key in path[:-1]:
        node = node[key]
    if value is GONE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


#: (base, path, new value, pieces of the message); a piece "'x.y'" is the field as quoted
AIRCRAFT = {
    # reference
    "reference area, wrong dimension": (
        "navion-textbook",
        ("reference", "area"),
        "5 kg",
        ["'reference.area'", "'5 kg'", "an area such as '184 ft^2'", "wrong dimension"],
    ),
    "reference span not positive": (
        "navion-textbook",
        ("reference", "span"),
        "-3 ft",
        ["'reference.span'", "'-3 ft'", "a positive value"],
    ),
    "reference chord bare": (
        "navion-textbook",
        ("reference", "chord"),
        5.7,
        ["'reference.chord'", "5.7", "a length", "a bare number is ambiguous"],
    ),
    "reference point of two": (
        "navion-textbook",
        ("reference", "point"),
        ["1 m", "2 m"],
        ["'reference.point'", "['1 m', '2 m']", "a list [x, y, z] of three values with units"],
    ),
    "reference point not a list": (
        "navion-textbook",
        ("reference", "point"),
        "x",
        ["'reference.point'", "'x'", "a list [x, y, z] of three values with units"],
    ),
    "reference misspelt key": (
        "navion-textbook",
        ("reference", "chrod"),
        "5.7 ft",
        ["'reference.chrod' is not a known key of 'reference'", "did you mean 'chord'?"],
    ),
    # mass
    "mass negative": (
        "navion-textbook",
        ("mass", "mass"),
        "-2750 lb",
        ["'mass.mass'", "'-2750 lb'", "a positive mass"],
    ),
    "mass impossible tensor": (
        "navion-textbook",
        ("mass", "Izz"),
        "9000 slug*ft^2",
        ["'mass'", "'Izz': 12202.36", "a physically possible inertia tensor", "triangle inequality"],
    ),
    "mass missing inertia": ("navion-textbook", ("mass", "Iyy"), GONE, ["'mass.Iyy' is missing", "required"]),
    # propulsion
    "propulsion type": (
        "navion-textbook",
        ("propulsion", "type"),
        "jet",
        ["'propulsion.type'", "'jet'", "one of constant or propeller"],
    ),
    "propulsion constant without thrust": (
        "navion-textbook",
        ("propulsion", "max_thrust"),
        GONE,
        ["'propulsion.max_thrust'", "got None", "a non-negative force", "for type 'constant'"],
    ),
    "propulsion efficiency": (
        "vlm-uav",
        ("propulsion", "efficiency"),
        1.5,
        ["'propulsion.efficiency'", "1.5", "0 < efficiency <= 1"],
    ),
    "propulsion list, second engine": (
        "navion-textbook",
        ("propulsion",),
        [{"type": "constant", "max_thrust": "400 lbf"}, {"type": "propeller", "diameter": "6 ft"}],
        ["'propulsion[1].rated_power'", "got None", "a positive rated power"],
    ),
    "propulsion not an engine": (
        "navion-textbook",
        ("propulsion",),
        5,
        ["'propulsion'", "got 5", "an engine (a mapping with a 'type') or a list of engines"],
    ),
    # controls
    "control bare angle": (
        "navion-textbook",
        ("controls", "elevator", "min"),
        -30,
        ["'controls.elevator.min'", "-30", "an angle with a unit, such as '25 deg'"],
    ),
    "control limits reversed": (
        "navion-textbook",
        ("controls", "rudder", "min"),
        "20 deg",
        ["'controls.rudder'", "{'min': '20 deg', 'max': '15 deg'}", "min < max"],
    ),
    "control misspelt key": (
        "navion-textbook",
        ("controls", "aileron", "mx"),
        "20 deg",
        ["'controls.aileron.mx' is not a known key of 'controls.aileron'", "did you mean 'max'?"],
    ),
    "throttle with an angle": (
        "navion-textbook",
        ("controls", "throttle", "max"),
        "1 deg",
        ["'controls.throttle.max'", "'1 deg'", "a number", "wrong dimension"],
    ),
    "engine throttle of no engine": (
        "navion-textbook",
        ("controls", "throttle_2"),
        {"min": 0, "max": 1},
        ["'controls.throttle_2'", "'throttle_2'", "an engine's own throttle", "this aircraft has 1 engine"],
    ),
    # limits
    "limits reversed": (
        "navion-textbook",
        ("limits", "nz_min"),
        5,
        ["'limits'", "{'nz_min': 5.0, 'nz_max': 3.8}", "nz_min < nz_max"],
    ),
    "limits not a number": ("navion-textbook", ("limits", "nz_max"), "high", ["'limits.nz_max'", "'high'", "a number"]),
    # top level
    "name missing": ("navion-textbook", ("name",), GONE, ["'name' is missing", "required"]),
    "sources neither mapping nor text": (
        "navion-textbook",
        ("sources",),
        [1],
        ["'sources'", "[1]", "a mapping (key: value lines) or a text string"],
    ),
    # aerodynamics: the model's schema
    "aerodynamics not a mapping": (
        "navion-textbook",
        ("aerodynamics",),
        5,
        ["'aerodynamics'", "got 5", "a mapping with a 'model' key"],
    ),
    "aerodynamics unknown model": (
        "navion-textbook",
        ("aerodynamics", "model"),
        "panel",
        ["'aerodynamics.model'", "'panel'", "one of ['derivatives', 'rotary', 'vlm']"],
    ),
    # derivatives
    "derivative long name": (
        "navion-textbook",
        ("aerodynamics", "Cmalpha"),
        -0.683,
        ["'aerodynamics.Cmalpha'", "-0.683", "a known derivative name", "did you mean 'Cma'?"],
    ),
    "derivative flap spelling": (
        "navion-textbook",
        ("aerodynamics", "CL_delta_f"),
        0.5,
        ["'aerodynamics.CL_delta_f'", "0.5", "a flap derivative written 'CLdf'"],
    ),
    "derivative unit": (
        "navion-textbook",
        ("aerodynamics", "Cmq"),
        "-9.96 1/deg",
        ["'aerodynamics.Cmq'", "'-9.96 1/deg'", "a number", "wrong dimension"],
    ),
    "derivative not finite": (
        "navion-textbook",
        ("aerodynamics", "CLa"),
        float("nan"),
        ["'aerodynamics.CLa'", "nan", "a finite value: a per-angle coefficient"],
    ),
    "derivative axes": (
        "navion-textbook",
        ("aerodynamics", "axes"),
        "wind",
        ["'aerodynamics.axes'", "'wind'", "'stability' or 'body'"],
    ),
    "derivative CLmax": (
        "navion-textbook",
        ("aerodynamics", "CLmax"),
        -1,
        ["'aerodynamics.CLmax'", "got -1", "a positive maximum lift coefficient"],
    ),
    "derivative CLmax the curve cannot reach": (
        "navion-textbook",
        ("aerodynamics", "CLmax"),
        50,
        ["'aerodynamics.CLmax'", "got 50;", "the lift curve can peak at"],
    ),
    # rotary
    "rotary misspelt key": (
        "model-a",
        ("aerodynamics", "blnd"),
        {},
        ["'aerodynamics.blnd' is not a known key of 'aerodynamics'", "did you mean 'blend'?"],
    ),
    "rotary without static": (
        "model-a",
        ("aerodynamics", "static"),
        GONE,
        ["'aerodynamics.static' is missing", "the conventional aerodynamic model"],
    ),
    "rotary static not a mapping": (
        "model-a",
        ("aerodynamics", "static"),
        5,
        ["'aerodynamics.static'", "got 5", "a mapping with a 'model' key"],
    ),
    "rotary static derivative": (
        "model-a",
        ("aerodynamics", "static", "Cnbeta"),
        0.07,
        ["'aerodynamics.static.Cnbeta'", "0.07", "did you mean 'Cnb'?"],
    ),
    "rotary blend reversed": (
        "model-a",
        ("aerodynamics", "blend"),
        {"alpha_start": "30 deg", "alpha_full": "20 deg"},
        ["'aerodynamics.blend'", "'alpha_start': '30 deg'", "0 <= alpha_start < alpha_full <= 90 deg"],
    ),
    "rotary blend misspelt": (
        "model-a",
        ("aerodynamics", "blend"),
        {"alpha_strat": "5 deg"},
        ["'aerodynamics.blend.alpha_strat'", "did you mean 'alpha_start'?"],
    ),
    "rotary blend not a mapping": (
        "model-a",
        ("aerodynamics", "blend"),
        5,
        ["'aerodynamics.blend'", "got 5", "a mapping"],
    ),
    "rotary tail not whole": (
        "model-a",
        ("aerodynamics", "tail"),
        4.7,
        ["'aerodynamics.tail'", "4.7", "a tail number defined under spin_geometry.tails"],
    ),
    "rotary tail not defined": (
        "model-a",
        ("aerodynamics", "tail"),
        9,
        ["'aerodynamics.spin_geometry.tails'", "got 9", "one of the tails defined there"],
    ),
    "rotary grid": (
        "model-a",
        ("aerodynamics", "omega_grid"),
        [0.1, 0.0, 0.2],
        ["'aerodynamics.omega_grid'", "[0.1, 0.0, 0.2]", "a list of at least 2 increasing numbers"],
    ),
    "rotary grid of text": (
        "model-a",
        ("aerodynamics", "alpha_grid"),
        [0, "x"],
        ["'aerodynamics.alpha_grid'", "[0, 'x']", "a list of at least 2 increasing numbers"],
    ),
    "rotary shielding": (
        "model-a",
        ("aerodynamics", "rudder_shielding"),
        "maybe",
        ["'aerodynamics.rudder_shielding'", "'maybe'", "true or false"],
    ),
    "rotary no rotary data": (
        "model-a",
        ("aerodynamics", "spin_geometry"),
        GONE,
        ["'aerodynamics'", "'static'", "either 'spin_geometry' (strip theory) or 'table'"],
    ),
    "rotary table not there": (
        "model-a",
        ("aerodynamics", "table"),
        "nope.csv",
        ["'aerodynamics.table'", "'nope.csv'", "an existing file (looked for"],
    ),
    # vortex lattice
    "vlm misspelt key": (
        "vlm-uav",
        ("aerodynamics", "cd0"),
        0.03,
        ["'aerodynamics.cd0' is not a known key of 'aerodynamics'", "did you mean 'CD0'?"],
    ),
    "vlm without geometry": (
        "vlm-uav",
        ("aerodynamics", "geometry"),
        GONE,
        ["'aerodynamics.geometry' is missing", "the AVL (.avl) or YAML geometry file"],
    ),
    "vlm geometry not there": (
        "vlm-uav",
        ("aerodynamics", "geometry"),
        "nope.avl",
        ["'aerodynamics.geometry'", "'nope.avl'", "an existing file (looked for"],
    ),
    "vlm length unit": (
        "vlm-uav",
        ("aerodynamics", "length_unit"),
        "1 kg",
        ["'aerodynamics.length_unit'", "'1 kg'", "a length", "wrong dimension"],
    ),
    "vlm origin of two": (
        "vlm-uav",
        ("aerodynamics", "origin"),
        ["1 m", "0 m"],
        ["'aerodynamics.origin'", "['1 m', '0 m']", "three lengths [x, y, z] in AVL axes"],
    ),
    "vlm origin text": (
        "vlm-uav",
        ("aerodynamics", "origin"),
        ["x", "0 m", "0 m"],
        ["'aerodynamics.origin[0]'", "'x'", "a finite value: a length"],
    ),
    "vlm alpha unit": (
        "vlm-uav",
        ("aerodynamics", "alpha"),
        "2 m",
        ["'aerodynamics.alpha'", "'2 m'", "an angle such as '5 deg'", "wrong dimension"],
    ),
    "vlm mach": ("vlm-uav", ("aerodynamics", "mach"), 1.2, ["'aerodynamics.mach'", "1.2", "0 <= Mach < 1"]),
    "vlm polar keys": (
        "vlm-uav",
        ("aerodynamics", "polar"),
        {"CL": [0, 1]},
        ["'aerodynamics.polar'", "{'CL': [0, 1]}", "{CL: [...], CD: [...]} with at least 3 points"],
    ),
    "vlm polar short": (
        "vlm-uav",
        ("aerodynamics", "polar"),
        {"CL": [0, 1], "CD": [0.02, 0.03]},
        ["'aerodynamics.polar'", "equal-length finite CL and CD lists with at least 3 points"],
    ),
    "vlm controls not a mapping": (
        "vlm-uav",
        ("aerodynamics", "controls"),
        ["elevator"],
        ["'aerodynamics.controls'", "['elevator']", "a mapping model-control-name: AVL-control-name"],
    ),
    "vlm control the lattice lacks": (
        "vlm-uav",
        ("aerodynamics", "controls"),
        {"elevator": "flap"},
        ["'aerodynamics.controls.elevator'", "'flap'", "one of the AVL controls"],
    ),
    "vlm k": ("vlm-uav", ("aerodynamics", "k"), "x", ["'aerodynamics.k'", "'x'", "a finite value: a number"]),
}

SCENARIO = {
    "unknown key": (
        "navion-scenario",
        ("durration",),
        "1 s",
        ["'durration' is not a known key", "did you mean 'duration'?"],
    ),
    "trim misspelt": (
        "navion-scenario",
        ("initial", "trim", "alt"),
        "1000 ft",
        ["'initial.trim.alt' is not a known key of 'initial.trim'", "did you mean 'altitude'?"],
    ),
    "trim speed unit": (
        "navion-scenario",
        ("initial", "trim", "speed"),
        "176 ft",
        ["'initial.trim.speed'", "'176 ft'", "a speed such as '176 ft/s'", "'120 kt CAS'"],
    ),
    "trim and state": (
        "navion-scenario",
        ("initial", "state"),
        {"altitude": "1000 ft", "u": "176 ft/s"},
        ["'initial'", "'state': {'altitude': '1000 ft'", "either 'trim' or 'state', not both"],
    ),
    "state without speed": (
        "navion-scenario",
        ("initial",),
        {"state": {"altitude": "1000 ft"}},
        ["'initial.state.u' is missing", "required"],
    ),
    "state rate bare": (
        "navion-scenario",
        ("initial",),
        {"state": {"altitude": "1000 ft", "u": "50 m/s", "q": 1}},
        ["'initial.state.q'", "got 1", "an angular rate such as '10 deg/s'", "bare number"],
    ),
    "duration": ("navion-scenario", ("duration",), "-1 s", ["'duration'", "'-1 s'", "a positive duration"]),
    "time step": (
        "navion-scenario",
        ("dt",),
        "100 s",
        ["'dt'", "'100 s'", "a time step with 0 < dt <= duration (40 s)"],
    ),
    "integrator": ("navion-scenario", ("integrator",), "euler", ["'integrator'", "'euler'", "one of rk4 or adaptive"]),
    "gust duration": (
        "navion-scenario",
        ("wind",),
        {"gust": {"amplitude": "1 m/s", "start": "1 s", "duration": "0 s"}},
        ["'wind.gust.duration'", "'0 s'", "a positive duration"],
    ),
    "gust direction": (
        "navion-scenario",
        ("wind",),
        {"gust": {"amplitude": "1 m/s", "start": "1 s", "duration": "1 s", "direction": [0, 0, 0]}},
        ["'wind.gust.direction'", "[0, 0, 0]", "a non-zero direction vector"],
    ),
    "turbulence probability": (
        "navion-scenario",
        ("wind",),
        {"turbulence": {"probability": 0.5}},
        ["'wind.turbulence.probability'", "0.5", "MIL-F-8785C fig. 7"],
    ),
    "turbulence seed": (
        "navion-scenario",
        ("wind",),
        {"turbulence": {"seed": -1}},
        ["'wind.turbulence.seed'", "-1", "a non-negative whole number"],
    ),
    "stop misspelt": (
        "navion-scenario",
        ("stop", "altitude_mn"),
        "0 m",
        ["'stop.altitude_mn' is not a known key of 'stop'", "did you mean 'altitude_min'?"],
    ),
    "output rate": ("navion-scenario", ("output_rate",), "fast", ["'output_rate'", "'fast'", "a frequency"]),
    "controllers not a list": (
        "navion-scenario",
        ("controllers",),
        {"type": "pid"},
        ["'controllers'", "{'type': 'pid'}", "a list of controller blocks"],
    ),
}


def _file(tmp_path: Path, case) -> Path:
    base, path, value, _ = case
    p = tmp_path / "bad.yaml"
    if base == "vlm-uav":
        shutil.copy(HERE / "vlm_uav.avl", tmp_path / "vlm_uav.avl")
    p.write_text(yaml.safe_dump(_changed(base, path, value), sort_keys=False), encoding="utf-8")
    return p


def _assert_names(msg: str, p: Path, pieces) -> None:
    assert msg.startswith(f"{p}: field "), msg
    for piece in pieces:
        assert piece in msg, f"{piece!r} not in {msg!r}"
    assert "Traceback" not in msg and "pydantic" not in msg and "Input should be" not in msg, msg


@pytest.mark.parametrize("case", list(AIRCRAFT))
def test_each_aircraft_section_names_file_field_value_expectation(tmp_path, case):
    p = _file(tmp_path, AIRCRAFT[case])
    with pytest.raises(InputError) as exc:
        load_aircraft(p)
    _assert_names(str(exc.value), p, AIRCRAFT[case][3])
    assert exc.value.file == str(p)


@pytest.mark.parametrize("case", list(SCENARIO))
def test_each_scenario_section_names_file_field_value_expectation(tmp_path, case):
    p = _file(tmp_path, SCENARIO[case])
    with pytest.raises(InputError) as exc:
        load_scenario(p)
    _assert_names(str(exc.value), p, SCENARIO[case][3])


@pytest.mark.parametrize("case", ["reference chord bare", "rotary blend reversed", "derivative long name"])
def test_cli_exit_code_2_with_the_message(tmp_path, case, capsys):
    p = _file(tmp_path, AIRCRAFT[case])
    assert main(["trim", str(p), "--speed", "50 m/s"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    for piece in AIRCRAFT[case][3]:
        assert piece in err, (piece, err)


def test_one_problem_sets_the_error_attributes(tmp_path):
    p = _file(tmp_path, AIRCRAFT["control bare angle"])
    with pytest.raises(InputError) as exc:
        load_aircraft(p)
    e = exc.value
    assert (e.file, e.field, e.value, e.expected) == (
        str(p),
        "controls.elevator.min",
        -30,
        "an angle with a unit, such as '25 deg'",
    )


def test_every_problem_of_a_file_is_listed_up_to_five(tmp_path):
    data = _changed("navion-textbook", ("reference",), {"area": 184, "span": "33.4 ft", "chord": "5.7 kg"})
    data["mass"]["mass"] = "-1 lb"
    data["aerodynamics"]["CLalpha"] = 4.4
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(data), encoding="utf-8")
    with pytest.raises(InputError) as exc:
        load_aircraft(p)
    lines = str(exc.value).splitlines()
    assert [ln.split("'")[1] for ln in lines] == [
        "reference.area",
        "reference.chord",
        "mass.mass",
        "aerodynamics.CLalpha",
    ]
    assert all(ln.startswith(f"{p}: field ") for ln in lines)
    data["reference"] = {"x": 1, "y": 2, "z": 3, "w": 4}
    p.write_text(yaml.safe_dump(data), encoding="utf-8")
    with pytest.raises(InputError) as exc:
        load_aircraft(p)
    assert str(exc.value).splitlines()[-1] == "... and 4 more problem(s)"


def test_a_section_alone_is_named_by_its_path():
    from flightdyn.io.schema import MassSpec, validate

    with pytest.raises(InputError, match=r"^plane\.yaml: field 'mass\.Ixx': got 5; expected an inertia"):
        validate(
            MassSpec, {"mass": "1 kg", "Ixx": 5, "Iyy": "1 kg*m^2", "Izz": "1 kg*m^2"}, file="plane.yaml", field="mass"
        )


def test_the_schema_knows_the_dimension_of_every_dispersible_field():
    """The Monte Carlo's table of dimensions agrees with the schema (dimension_of)."""
    from flightdyn.io.schema import AircraftSpec, ScenarioSpec, dimension_of
    from flightdyn.montecarlo import _DIMS

    for key, dim in _DIMS.items():
        tokens = tuple(0 if t == "*" else t for t in key.split("."))
        model = AircraftSpec if tokens[0] in AircraftSpec.model_fields else ScenarioSpec
        assert dimension_of(model, tokens) == dim, key
    raw = BASES["navion-textbook"]
    assert dimension_of(AircraftSpec, ("aerodynamics", "Clda"), raw) == "per_angle"
    assert dimension_of(AircraftSpec, ("aerodynamics", "Clp"), raw) == "dimensionless"
    assert dimension_of(AircraftSpec, ("name",), raw) is None
