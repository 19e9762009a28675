"""``model: vlm`` in an aircraft file, the engine on VLM aerodynamics, and ``flightdyn vlm``."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import pytest

from flightdyn.aero.base import FlowState
from flightdyn.aero.vlm import DEG, VortexLattice, load_geometry
from flightdyn.errors import InputError

EXAMPLES = Path(__file__).parents[1] / "src" / "flightdyn" / "examples"


def _direct(alpha):
    """Direct VLM solve with the example aircraft's reference (cg at AVL x = 0.12)."""
    g = load_geometry(EXAMPLES / "vlm_uav.avl")
    g = replace(g, sref=0.56, bref=2.0, cref=0.285, xyz_ref=(0.12, 0.0, 0.0))
    return VortexLattice(g).solve(alpha=alpha)


def test_aircraft_file_with_model_vlm_matches_a_direct_solve():
    from flightdyn.io.files import load_aircraft

    ac = load_aircraft("vlm-uav")
    d = ac.aero.d
    r = _direct(2 * DEG)
    for name in ("CLa", "CLq", "Cma", "Cmq", "CYb", "CYp", "CYr", "Clb", "Clp", "Clr", "Cnb", "Cnp", "Cnr"):
        assert getattr(d, name) == pytest.approx(r.derivatives[name], rel=1e-12), name
    assert d.CL0 + d.CLa * 2 * DEG == pytest.approx(r.CL, rel=1e-12)
    assert d.Cm0 + d.Cma * 2 * DEG == pytest.approx(r.Cm, rel=1e-12, abs=1e-15)
    assert d.CD0 == 0.030
    assert d.k == pytest.approx(r.CDi_trefftz / r.CL_trefftz**2, rel=1e-12)
    for c in ("elevator", "aileron", "rudder"):
        for coef in ("CL", "Cl", "Cm", "Cn"):
            assert d.controls[c][coef] == pytest.approx(r.controls[c][coef], rel=1e-12)
    # flightdyn sign conventions (docs/conventions.md) hold for the example's AVL hinges
    assert d.controls["elevator"]["Cm"] < 0 and d.controls["aileron"]["Cl"] < 0 and d.controls["rudder"]["Cn"] < 0
    # the engine's body-axis coefficients at the linearisation point are the lattice's
    # (the derivative model's CLmax stall blend sigma is ~6e-5 here; it is applied as it defines)
    a = 2 * DEG
    co = ac.aero.coefficients(FlowState(V=20.0, alpha=a, beta=0.0), {})
    sig = float(ac.aero.stall_blend(a))
    CL = co.CX * math.sin(a) - co.CZ * math.cos(a)
    assert float(CL) == pytest.approx((1 - sig) * r.CL + sig * d.CN90 * math.sin(a) * math.cos(a), rel=1e-10)
    # the static pitch term carries the same blend: Cma ((1 - sigma) alpha + sigma sin(alpha))
    assert float(co.Cm) == pytest.approx(r.Cm + d.Cma * sig * (math.sin(a) - a), rel=1e-10)


def test_vlm_aircraft_trims_and_is_statically_stable():
    from flightdyn.io.files import load_aircraft
    from flightdyn.analysis.trim import trim

    ac = load_aircraft("vlm-uav")
    t = trim(ac, 18.0, 0.0)
    assert 0.0 < math.degrees(t.alpha) < 6.0
    assert ac.aero.d.Cma < 0


def test_builder_errors_are_clear(tmp_path):
    from flightdyn.aero.registry import BuildContext, build_aero_model
    from flightdyn.aero.base import Reference

    ctx = BuildContext(file="plane.yaml", base_dir=EXAMPLES, reference=Reference(0.56, 2.0, 0.285))
    with pytest.raises(InputError, match=r"'aerodynamics\.geometry' is missing; it is required: the AVL \(\.avl\)"):
        build_aero_model({"model": "vlm"}, ctx)
    with pytest.raises(InputError, match="existing file"):
        build_aero_model({"model": "vlm", "geometry": "nope.avl"}, ctx)
    with pytest.raises(InputError, match="aerodynamics.controls.elevator"):
        build_aero_model({"model": "vlm", "geometry": "vlm_uav.avl", "controls": {"elevator": "flap"}}, ctx)
    with pytest.raises(
        InputError, match=r"'aerodynamics\.cd0' is not a known key of 'aerodynamics'; did you mean 'CD0'"
    ):
        build_aero_model({"model": "vlm", "geometry": "vlm_uav.avl", "cd0": 0.02}, ctx)
    m = build_aero_model(
        {
            "model": "vlm",
            "geometry": "vlm_uav.avl",
            "controls": {"rudder": "-rudder"},
            "polar": {"CL": [0.0, 0.5, 1.0], "CD": [0.02, 0.025, 0.04]},
        },
        ctx,
    )
    assert m.d.CD0 == pytest.approx(0.02, abs=2e-3)
    assert m.d.controls["rudder"]["Cn"] > 0  # sign flipped by '-rudder'


def test_cli_json_keys_and_plot(tmp_path):
    from flightdyn.cli import main
    import contextlib
    import io

    buf = io.StringIO()
    png = tmp_path / "uav.png"
    with contextlib.redirect_stdout(buf):
        rc = main(["vlm", "vlm-uav.avl", "--alpha", "3", "--beta", "1", "--json", "--plot", str(png)])
    assert rc == 0
    out = json.loads(buf.getvalue())
    for k in ("CL", "CD", "CDi", "CDi_trefftz", "CY", "Cl", "Cm", "Cn", "e", "Xnp", "derivatives"):
        assert k in out
    for k in ("CLa", "CYb", "Clb", "Cnb", "Cmq", "Clp", "Cnr", "Cnp", "Clr", "CLd1"):
        assert k in out["derivatives"]
    assert png.exists() and png.stat().st_size > 10_000
    r = VortexLattice(load_geometry("vlm-uav.avl")).solve(alpha=3 * DEG, beta=1 * DEG)
    assert out["CL"] == pytest.approx(r.CL, rel=1e-12)


def test_cli_bad_input_exits_2(capsys):
    from flightdyn.cli import main

    assert main(["vlm", "vlm-uav.avl", "--panels", "lots"]) == 2
    assert "--panels" in capsys.readouterr().err
    assert main(["vlm", "no-such-plane.avl"]) == 2


def test_cli_panels_option_refines():
    from flightdyn.cli.vlm import _panels

    g = load_geometry("vlm-uav.avl")
    g2 = _panels(g, "x2")
    n1 = VortexLattice(g).lattice.n
    n2 = VortexLattice(g2).lattice.n
    assert n2 == 4 * n1
