"""AVL/YAML geometry input and bad-geometry errors: clear messages, never NaN."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from flightdyn.aero.vlm import (
    DEG,
    Geometry,
    Section,
    Surface,
    VortexLattice,
    geometry_from_mapping,
    load_geometry,
    panel,
    read_avl,
)
from flightdyn.errors import GeometryError, InputError

DATA = Path(__file__).parent / "data" / "avl"

HEADER = """Test
0.0
0 0 0.0
10.0 1.0 10.0
0.25 0.0 0.0
"""
WING = """SURFACE
Wing
4 1.0 6 1.0
YDUPLICATE
0.0
SECTION
0.0 0.0 0.0 1.0 0.0
SECTION
0.0 5.0 0.0 1.0 0.0
"""


def parse(text: str, name="t.avl"):
    return read_avl(Path(name), text=text)


def test_header_and_keywords_are_read():
    g = read_avl(DATA / "features.avl")
    assert g.mach == pytest.approx(0.2)
    assert (g.sref, g.cref, g.bref) == (3.0, 0.6, 5.0)
    srf = g.surfaces[0]
    assert srf.y_duplicate == 0.0
    s0 = srf.sections[0]
    assert s0.leading_edge == pytest.approx((0.1, 0.3, 0.05))  # TRANSLATE
    assert s0.incidence == pytest.approx(2.0 * DEG)  # ANGLE added
    assert s0.claf == pytest.approx(1.1)
    assert [c.name for c in s0.controls] == ["slat", "flap"]
    assert s0.controls[0].x_hinge == pytest.approx(-0.15)
    assert srf.sections[2].camber.name == "NACA 0010"
    assert g.control_names == ("slat", "flap")


def test_cdp_line_is_optional_and_comments_are_skipped():
    g = parse("# comment\n" + HEADER + "! another\n" + WING)
    assert g.cdp == 0.0 and len(g.surfaces) == 1
    g = parse(HEADER + "0.015\n" + WING.replace("0.0 5.0 0.0 1.0 0.0", "0.0 5.0 0.0 1.0 0.0   ! tip"))
    assert g.cdp == pytest.approx(0.015)


def test_body_is_skipped_with_a_warning():
    text = HEADER + "BODY\nFuse\n12 1.0\nTRANSLATE\n-1 0 0\nBFILE\nfuse.dat\n" + WING
    with pytest.warns(UserWarning, match="BODY 'Fuse' skipped"):
        g = parse(text)
    assert len(g.surfaces) == 1
    assert any("BODY 'Fuse' skipped" in w and "t.avl:6" in w for w in g.warnings)


@pytest.mark.parametrize(
    "text,where,what",
    [
        (HEADER + WING.replace("0.0 5.0 0.0 1.0 0.0", "0.0 5.0 0.0 0.0 0.0"), "t.avl:14", "chord"),
        (HEADER + WING.replace("4 1.0 6 1.0", "4 1.0 6"), "t.avl:8", "Nchord Cspace"),
        (HEADER + WING + "WINGLET\n", "t.avl:15", "surface keyword"),
        (
            HEADER + WING.replace("SECTION\n0.0 5.0 0.0 1.0 0.0\n", "SECTION\n0.0 5.0 zero 1.0 0.0\n"),
            "t.avl:14",
            "Xle Yle Zle",
        ),
        (HEADER + WING + "NACA\n23012\n", "t.avl:16", "4-digit"),
        (HEADER + WING + "CONTROL\nflap 1.0 0.7\n", "t.avl:16", "name gain Xhinge"),
        (HEADER + WING + "AFILE\nmissing.dat\n", "t.avl:16", "cannot be read"),
        (HEADER.replace("10.0 1.0 10.0", "10.0 0.0 10.0") + WING, "t.avl:4", "positive Sref Cref Bref"),
        (HEADER + "SURFACE\nWing\n4 1.0\nSECTION\n0 0 0 1 0\nSECTION\n0 5 0 1 0\n", "t.avl:10", "Nspan"),
        (HEADER + "SURFACE\nWing\n4 1.0 6 1.0\nSECTION\n0 0 0 1 0\n", "t.avl:6", "at least two"),
    ],
)
def test_parse_errors_name_file_line_and_text(text, where, what):
    with pytest.raises(GeometryError) as ei:
        parse(text)
    msg = str(ei.value)
    assert where in msg and what in msg, msg


def test_truncated_file():
    with pytest.raises(GeometryError, match="file ends"):
        parse(HEADER + "SURFACE\nWing\n")


def test_yaml_form_equals_avl_form():
    data = {
        "title": "Test",
        "reference": {"area": "10 m^2", "chord": "1 m", "span": "10 m", "point": [0.25, 0, 0]},
        "surfaces": [
            {
                "name": "Wing",
                "n_chord": 4,
                "c_space": 1.0,
                "n_span": 6,
                "s_space": 1.0,
                "y_duplicate": 0.0,
                "sections": [
                    {"le": [0, 0, 0], "chord": 1.0, "naca": "2412", "incidence": "2 deg"},
                    {"le": [0, 5, 0], "chord": "1 m", "naca": 2412},
                ],
            }
        ],
    }
    gy = geometry_from_mapping(data, source="t.yaml")
    ga = parse(
        HEADER
        + WING.replace("0.0 0.0 0.0 1.0 0.0", "0.0 0.0 0.0 1.0 2.0\nNACA\n2412").replace(
            "0.0 5.0 0.0 1.0 0.0", "0.0 5.0 0.0 1.0 0.0\nNACA\n2412"
        )
    )
    ry = VortexLattice(gy).solve(alpha=3 * DEG)
    ra = VortexLattice(ga).solve(alpha=3 * DEG)
    assert ry.CL == pytest.approx(ra.CL, rel=1e-12)
    assert ry.derivatives["Cma"] == pytest.approx(ra.derivatives["Cma"], rel=1e-12)


def test_yaml_errors_name_the_field():
    with pytest.raises(InputError, match=r"surfaces\[0\].sections\[1\].le"):
        geometry_from_mapping(
            {
                "reference": {"area": 1, "chord": 1, "span": 1},
                "surfaces": [{"sections": [{"le": [0, 0, 0], "chord": 1}, {"le": [0, 1], "chord": 1}]}],
            },
            source="g.yaml",
        )


def test_bundled_example_loads_by_name():
    g = load_geometry("vlm-uav.avl")
    assert [s.name for s in g.surfaces] == ["Wing", "Stabilizer", "Fin"]
    assert set(g.control_names) == {"aileron", "elevator", "rudder"}


# ----------------------------------------------------------------------------- bad geometry
def _wing(sections, **kw):
    return Geometry((Surface("w", tuple(sections), n_chord=2, n_span=4, **kw),), sref=1.0, cref=1.0, bref=1.0)


def test_zero_chord_is_an_error():
    with pytest.raises(GeometryError, match="chord > 0"):
        panel(_wing([Section((0, 0, 0), 1.0), Section((0, 1, 0), 0.0)]))


def test_zero_span_and_coincident_sections_are_errors():
    with pytest.raises(GeometryError, match="coincident"):
        panel(_wing([Section((0, 1, 0), 1.0), Section((0.5, 1, 0), 1.0)]))  # zero span
    with pytest.raises(GeometryError, match="coincident"):
        panel(_wing([Section((0, 0, 0), 1.0), Section((0, 1, 0), 1.0), Section((0, 1, 0), 0.5)]))


def test_surface_crossing_its_symmetry_plane_is_an_error():
    with pytest.raises(GeometryError, match="crosses the plane"):
        panel(_wing([Section((0, -1, 0), 1.0), Section((0, 1, 0), 1.0)], y_duplicate=0.0))
    g = Geometry(
        (Surface("w", (Section((0, -1, 0), 1.0), Section((0, 1, 0), 1.0)), n_chord=2, n_span=4),),
        sref=1.0,
        cref=1.0,
        bref=1.0,
        iysym=1,
    )
    with pytest.raises(GeometryError, match="iYsym"):
        panel(g)


def test_singular_system_is_an_error_not_nan():
    # the same surface twice, on top of itself, in one component: identical equations
    s = Surface("w", (Section((0, 0, 0), 1.0), Section((0, 2, 0), 1.0)), n_chord=2, n_span=4, component=1)
    g = Geometry((s, s), sref=2.0, cref=1.0, bref=2.0)
    with pytest.raises(GeometryError, match="singular"):
        VortexLattice(g)


def test_bad_flight_inputs_are_errors():
    vl = VortexLattice(read_avl(DATA / "tapered_swept.avl"))
    with pytest.raises(InputError, match="alpha"):
        vl.solve(alpha=float("nan"))
    with pytest.raises(InputError, match="one of"):
        vl.solve(controls={"elevator": 1.0})
    with pytest.raises(InputError, match="Mach"):
        VortexLattice(read_avl(DATA / "tapered_swept.avl"), mach=1.2)


def test_results_are_finite():
    r = VortexLattice(read_avl(DATA / "plane_core.avl")).solve(alpha=4 * DEG, beta=2 * DEG, p=0.02)
    d = r.to_dict()
    flat = [d[k] for k in ("CL", "CD", "CDi", "CDi_trefftz", "CY", "Cl", "Cm", "Cn", "e", "Xnp")]
    flat += list(d["derivatives"].values())
    assert np.all(np.isfinite(flat))


def test_public_names_of_the_package_and_the_re_exporting_paths():
    """``flightdyn.aero.vlm`` gives the names of its modules; ``flightdyn.aero.avl`` and
    ``flightdyn.aero.geometry`` give the same objects."""
    import importlib
    import flightdyn.aero.avl as avl_path
    import flightdyn.aero.geometry as geometry_path
    import flightdyn.aero.vlm as V

    for name, module in V._EXPORTS.items():
        assert getattr(V, name) is getattr(importlib.import_module(f"flightdyn.aero.vlm.{module}"), name)
    assert set(V.__all__) == set(V._EXPORTS) | {"USE_COMPILED"}
    for path in (avl_path, geometry_path):
        for name in path.__all__:
            assert getattr(path, name) is getattr(V, name)


def test_importing_the_geometry_loads_neither_scipy_nor_numba():
    import subprocess
    import sys

    code = (
        "import sys, flightdyn.aero.vlm, flightdyn.aero.avl, flightdyn.aero.geometry, flightdyn.morphing; "
        "print(sorted(m for m in ('scipy', 'numba') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
