"""The spin-mode survey of the library is what ``flightdyn spin-modes --json`` prints, number for
number; the aircraft of another tail comes from the one loader; the old module name re-exports."""

from __future__ import annotations

import json

import numpy as np
import pytest

from flightdyn.aero.spin import load_spin_airplane, spin_tables
from flightdyn.analysis.spin.controls import spin_setting
from flightdyn.analysis.spin.survey import survey_spin_modes
from flightdyn.cli import main
from flightdyn.errors import InputError
from flightdyn.io.files import load_aircraft
from flightdyn.results import jsonable


@pytest.mark.parametrize("tail, controls, linear", [(3, None, True), (4, "pro-spin", False)])
def test_survey_gives_the_numbers_of_the_cli_json(tail, controls, linear, capsys):
    args = ["spin-modes", "model-a", "--tail", str(tail), "--json"]
    args += ["--controls", controls] if controls else []
    args += [] if linear else ["--no-linear"]
    assert main(args) == 0
    cli = json.loads(capsys.readouterr().out)
    ac = load_aircraft("model-a", tail=tail)
    setting, ctl = spin_setting(controls, ac)
    ap = load_spin_airplane("model-a")
    ap.tail(tail)
    survey = survey_spin_modes(ap, ac, tail, controls=ctl, setting=setting, linear=linear)
    assert survey.modes.equilibria
    assert json.loads(json.dumps(jsonable(survey.to_dict()))) == cli  # every key, every number exactly
    assert any(e.stable_linear is not None for e in survey.modes.equilibria) == linear


def test_load_aircraft_tail_builds_the_strip_theory_of_that_tail():
    """The rotary table of ``load_aircraft(..., tail=3)`` is the BWHV strip theory of tail 3."""
    from flightdyn.aero.base import FlowState

    ac = load_aircraft("model-a", tail=3)
    assert ac.aero.tail == 3 and ac.name.endswith("(tail 3)")
    a_deg, w = np.array([30.0, 60.0, 90.0]), np.array([0.3, 0.6])
    t = spin_tables(load_spin_airplane("model-a"), 3, alpha_deg=a_deg, omega=w, configs=("BWHV",)).configurations[
        "BWHV"
    ]
    A, W = np.meshgrid(np.radians(a_deg), w, indexing="ij")
    Om = 2 * W * 30.0 / ac.reference.span
    co = ac.aero.coefficients(
        FlowState(V=30.0, alpha=A, beta=0.0, p=Om * np.cos(A), q=0.0, r=Om * np.sin(A)),
        {"elevator": 0.0, "aileron": 0.0, "rudder": 0.0},
    )
    for c in ("CY", "Cl", "Cm", "Cn"):
        assert np.allclose(getattr(co, c), t[c], atol=1e-12), c


def test_load_aircraft_tail_needs_rotary_spin_geometry():
    with pytest.raises(InputError) as exc:
        load_aircraft("navion", tail=3)
    assert "aerodynamics.tail" in str(exc.value) and "spin_geometry" in str(exc.value)


def test_spin_equilibrium_re_exports_the_spin_package():
    """Every name of the old module is the object of the package (users' scripts keep working)."""
    import importlib

    from flightdyn.analysis import spin_equilibrium
    from flightdyn.atmosphere import G0

    modules = [
        importlib.import_module(f"flightdyn.analysis.spin.{m}")
        for m in ("controls", "entry", "equilibrium", "helical", "mass", "sideslip", "stability", "survey")
    ]
    assert spin_equilibrium.G0 is G0
    for name in set(spin_equilibrium.__all__) - {"G0"}:
        assert any(getattr(m, name, None) is getattr(spin_equilibrium, name) for m in modules), name
