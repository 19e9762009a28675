"""Geometry of the multi-joint morphing MAV (Grant, *Modeling and Dynamic Analysis of a
Multi-Joint Morphing Aircraft*, M.S. thesis, University of Florida, 2009): rigid-section
kinematics, closed-form span and area, the thesis's Table 3-1, the lattice against AVL
itself, and refused inputs."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

from flightdyn.aero.vlm import DEG, VortexLattice, read_avl
from flightdyn.cli import main
from flightdyn.errors import InputError
from flightdyn.morphing import lattice_geometry, parse_config, planform, vehicle, write_avl
from flightdyn.morphing.data import table_3_1

V = vehicle()
W = V.wing
R = math.radians


def cfg(*deg):
    return tuple(R(d) for d in deg)


def union_area(p, n=1500):
    """Area of the union of the planform's pieces (rigid sections, fans) by point sampling,
    independent of the outline construction (each side clipped at the centreline)."""
    total = 0.0
    for s, sg in ((p.right, 1.0), (p.left, -1.0)):
        polys = [P * np.array([1.0, sg]) for P in s.pieces.values()]  # right-wing coordinates
        xs = np.linspace(min(P[:, 0].min() for P in polys), max(P[:, 0].max() for P in polys), n)
        ys = np.linspace(0.0, max(P[:, 1].max() for P in polys), n)
        X, Y = np.meshgrid(xs, ys)
        inside = np.zeros(X.shape, bool)
        for P in polys:
            ok = np.ones(X.shape, bool)
            sgn = np.sign(np.sum(P[:, 0] * np.roll(P[:, 1], -1) - np.roll(P[:, 0], -1) * P[:, 1]))
            for a, b in zip(P, np.roll(P, -1, axis=0)):
                ok &= sgn * ((b[0] - a[0]) * (Y - a[1]) - (b[1] - a[1]) * (X - a[0])) >= 0
            inside |= ok
        total += inside.sum() * (xs[1] - xs[0]) * (ys[1] - ys[0])
    return total


# ----------------------------------------------------------------------------- kinematics
@pytest.mark.parametrize("mu", [cfg(0, 0, 0, 0), cfg(15, 30, -10, 25), cfg(-30, 30, 30, -30), cfg(7, -22, 0, 13)])
def test_sections_are_rigid_and_rotate_about_their_joints(mu):
    """The spar keeps its lengths; the inboard spar is at mu_in, the outboard at mu_in + mu_out
    (the elbow rides on the inboard section) from the perpendicular to the fuselage."""
    p = planform(V, mu)
    for s, (mi, mo), sg in ((p.right, mu[:2], 1.0), (p.left, mu[2:], -1.0)):
        assert s.shoulder == pytest.approx([0.0, sg * W.shoulder_y], abs=1e-15)
        e = s.shoulder + W.inboard_length * np.array([math.sin(mi), sg * math.cos(mi)])
        t = e + W.outboard_length * np.array([math.sin(mi + mo), sg * math.cos(mi + mo)])
        np.testing.assert_allclose(s.elbow, e, atol=1e-14)
        np.testing.assert_allclose(s.tip, t, atol=1e-14)
        for name, L in (("inboard", W.inboard_length), ("outboard", W.outboard_length)):
            P = s.pieces[name]
            edges = np.linalg.norm(np.roll(P, -1, axis=0) - P, axis=1)
            np.testing.assert_allclose(edges, [L, W.chord, L, W.chord], rtol=1e-12)  # still a rectangle
    ms = p.stations()
    assert np.all(ms[:, 2] > 0) and np.all(np.diff(ms[:, 0]) > 0)  # one continuous surface, left to right
    # the elbow and the shoulders are sections of the lattice (the surface bends there, no gap)
    for s in (p.right, p.left):
        for j in (s.shoulder, s.elbow):
            k = np.argmin(np.abs(ms[:, 0] - j[1]))
            assert ms[k, 0] == pytest.approx(j[1], abs=1e-12) and ms[k, 1] == pytest.approx(j[0], abs=1e-12)


def test_span_and_area_closed_forms():
    """Spar span 2 (w + a cos mu_in + L cos(mu_in + mu_out)); unswept area b c; a forward
    shoulder with a straight outboard adds exactly the feather fan at each shoulder (the
    polygon of the sector of radius c), nothing else overlaps."""
    p0 = planform(V, cfg(0, 0, 0, 0))
    assert p0.span == pytest.approx(2 * W.semi_span, rel=1e-14)
    assert p0.area == pytest.approx(p0.span * W.chord, rel=1e-12)
    assert p0.chord == pytest.approx(W.chord, rel=1e-12)
    for d in (10.0, 25.0):
        lam = R(d)
        p = planform(V, cfg(-d, 0, -d, 0))
        assert p.span == pytest.approx(
            2 * (W.shoulder_y + (W.inboard_length + W.outboard_length) * math.cos(lam)), rel=1e-12
        )
        fan = 0.5 * W.chord**2 * 6 * math.sin(lam / 6)  # 6-segment fan polygon
        assert p.area == pytest.approx(2 * (W.semi_span * W.chord + fan), rel=2e-4)  # the pointed tip's 2 % sliver
    p = planform(V, cfg(12, -20, 3, 17))
    assert p.span == pytest.approx(
        W.shoulder_y * 2
        + W.inboard_length * (math.cos(R(12)) + math.cos(R(3)))
        + W.outboard_length * (math.cos(R(-8)) + math.cos(R(20))),
        rel=1e-12,
    )


@pytest.mark.parametrize("mu", [cfg(15, 30, 15, 30), cfg(-15, -30, -15, -30), cfg(-30, 30, 20, -25), cfg(0, 0, 15, 15)])
def test_lattice_outline_is_the_union_of_the_sections_and_fans(mu):
    """The lattice's area (AVL's surface area) is the area of the rigid sections plus fans
    counted once, from an independent point-sampling of the pieces (0.3 %: sampling)."""
    p = planform(V, mu)
    assert p.area == pytest.approx(union_area(p), rel=3e-3)


def test_symmetric_configurations_are_mirror_images():
    for mu in (cfg(10, 20, 10, 20), cfg(-25, 5, -25, 5), cfg(30, -30, 30, -30)):
        st = planform(V, mu).stations()
        np.testing.assert_allclose(st[:, 0], -st[::-1, 0], atol=1e-14)
        np.testing.assert_allclose(st[:, 1:], st[::-1, 1:], atol=1e-14)


# ----------------------------------------------------------------------------- Table 3-1
def test_table_3_1_reproduced():
    """The seven symmetric configurations of Table 3-1 (outboard = 2 x inboard).

    Tolerances: span 0.5 %: this model's span is even in the sweep (spar tips), the
    table's forward and back rows differ by up to 0.45 cm (0.7 %), so no even model does
    better than about 0.35 %.  Area 3.5 %: the feather fans and overlaps carry the table's
    asymmetry (+8.6 % forward, -9.8 % back) to within 3 %.  Chord: 1 % unswept, 15 % swept:
    for the swept-back rows the table's chord is below S/b, which no mean aerodynamic chord
    of a planform inside the span can be (MAC >= S/b, Cauchy-Schwarz), so the table's chord
    there is not a MAC of any wing of that span and area, and ours (a true MAC) lies above
    it (docs/morphing.md)."""
    rows = table_3_1()
    assert len(rows) == 7
    for (inb, outb), t in rows.items():
        assert outb == 2 * inb
        p = planform(V, cfg(inb, outb, inb, outb))
        assert p.span == pytest.approx(t["span"], rel=5e-3), (inb, outb)
        assert p.area == pytest.approx(t["area"], rel=3.5e-2), (inb, outb)
        extent = np.ptp(p.stations()[:, 0])  # >= span when a tip is swept forward
        assert p.chord >= p.area / extent * (1 - 1e-12)  # ours is a MAC
        if inb == 0:
            assert p.chord == pytest.approx(t["chord"], rel=1e-2)
        else:
            assert p.chord == pytest.approx(t["chord"], rel=0.15), (inb, outb)
        if inb > 0:  # the table's back rows
            assert t["chord"] < t["area"] / t["span"]
    # the trends the table shows: area falls with back sweep, span peaks unswept
    keys = sorted(rows)
    areas = [planform(V, cfg(i, o, i, o)).area for i, o in keys]
    assert np.all(np.diff(areas) < 0)
    spans = [planform(V, cfg(i, o, i, o)).span for i, o in keys]
    assert int(np.argmax(spans)) == 3


# ----------------------------------------------------------------------------- lattice and AVL
def _avl(path: Path, alpha: float) -> dict:
    optvl_mod = pytest.importorskip("optvl", reason="optvl (AVL) is not installed: pip install optvl")
    cwd = os.getcwd()
    os.chdir(path.parent)
    try:
        s = optvl_mod.OVLSolver(geo_file=path.name)
        s.set_variable("alpha", alpha)
        s.set_variable("beta", 0.0)
        s.execute_run()
        t, d, ref = s.get_total_forces(), s.get_stab_derivs(), s.get_reference_data()
    finally:
        os.chdir(cwd)
    return {
        "CL": t["CL"],
        "Cl": t["Cl'"],
        "Cm": t["Cm"],
        "Cn": t["Cn'"],
        "CY": t["CY"],
        "CLa": d["dCL/dalpha"],
        "Cma": d["dCm/dalpha"],
        "Clp": d["dCl'/dp'"],
        "Cnb": d["dCn'/dbeta"],
        "Cmq": d["dCm/dq'"],
        "Cnr": d["dCn'/dr'"],
        "Clb": d["dCl'/dbeta"],
        "Sref": ref["Sref"],
        "Cref": ref["Cref"],
        "Bref": ref["Bref"],
    }


@pytest.mark.parametrize(
    "mu",
    [cfg(0, 0, 0, 0), cfg(10, 20, 10, 20), cfg(0, 0, 15, 15)],
    ids=["unswept", "symmetric 10/20", "asymmetric 0/0/15/15"],
)
def test_avl_reads_the_written_file_and_agrees_with_the_package_vlm(mu, tmp_path):
    """AVL 3.36 (optvl) on the written file against the package's lattice of the same
    configuration: CLa, Cma, Clp, Cnb (and Cmq, Cnr, Clb) and, asymmetric, the static
    rolling and yawing moments Cl0, Cn0.  Tolerance 0.1 % (1e-5 absolute): one lattice, two
    codes (the project's AVL cross-check allows 0.5 %)."""
    path = write_avl(mu, tmp_path / "mav.avl")
    alpha = 3.0
    a = _avl(path, alpha)
    g = lattice_geometry(mu)
    res = VortexLattice(g).solve(alpha=alpha * DEG)
    mine = {"CL": res.CL, "Cl": res.Cl, "Cm": res.Cm, "Cn": res.Cn, "CY": res.CY, **res.derivatives}
    for k in ("CL", "Cm", "CLa", "Cma", "Clp", "Cnb", "Cmq", "Cnr", "Clb", "Cl", "Cn"):
        assert mine[k] == pytest.approx(a[k], rel=1e-3, abs=1e-5), k
    assert (a["Sref"], a["Cref"], a["Bref"]) == pytest.approx((g.sref, g.cref, g.bref), rel=1e-8)
    # the package's reader gives the same lattice
    back = VortexLattice(read_avl(path)).solve(alpha=alpha * DEG)
    assert back.CL == pytest.approx(res.CL, rel=1e-7) and back.Cl == pytest.approx(res.Cl, abs=1e-9)
    if mu[0] == mu[2] and mu[1] == mu[3]:
        assert abs(res.Cl) < 1e-12 and abs(res.Cn) < 1e-12 and abs(res.CY) < 1e-12
        assert abs(a["Cl"]) < 1e-7 and abs(a["Cn"]) < 1e-7
    else:
        # the left wing swept back carries less lift: the airplane rolls left (Cl < 0), and the
        # right wing's larger induced drag yaws it right (Cn > 0); AVL agrees on both
        assert res.Cl < -1e-3 and a["Cl"] < -1e-3
        assert res.Cn > 1e-4 and a["Cn"] > 1e-4


def test_lattice_carries_the_controls_with_flightdyn_signs():
    res = VortexLattice(lattice_geometry(cfg(0, 0, 0, 0))).solve(alpha=2 * DEG)
    c = res.controls
    assert c["elevator"]["Cm"] < 0 and c["aileron"]["Cl"] < 0 and c["rudder"]["Cn"] < 0
    assert abs(c["aileron"]["CL"]) < 1e-10 and abs(c["aileron"]["Cm"]) < 1e-10


def test_cma_grows_with_forward_sweep_as_the_thesis_reports():
    """Thesis p. 53-54 (Fig. 3-12): Cma becomes positive as the wings sweep forward (cg held)."""
    cma = [VortexLattice(lattice_geometry(cfg(d, d, d, d))).solve().derivatives["Cma"] for d in (-20, 0, 20)]
    assert cma[0] > 0 > cma[1] > cma[2]


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "value,rad,field",
    [
        ("0,0,31,0", [0, 0, R(31), 0], "mu3"),
        ("-30.5,0,0,0", [R(-30.5), 0, 0, 0], "mu1"),
        ("0,0,0,nan", [0, 0, 0, float("nan")], "mu4"),
        ("0,inf,0,0", [0, float("inf"), 0, 0], "mu2"),
        ("0,0,x,0", [0, 0, "x", 0], "mu3"),
    ],
)
def test_bad_angles_are_refused_naming_the_angle(value, rad, field):
    with pytest.raises(InputError, match=field):
        parse_config(value, joint_range=V.joint_range)
    with pytest.raises(InputError, match=field):  # the Python API (radians) refuses them too
        planform(V, rad)
    with pytest.raises(InputError, match=field):
        lattice_geometry(rad)


def test_wrong_counts_are_refused():
    for bad in ([0, 0, 0], [0, 0, 0, 0, 0], "0,0,0", {"mu1": 0, "mu2": 0, "mu3": 0}, {"mu5": 0}):
        with pytest.raises(InputError, match="config"):
            planform(V, bad)


@pytest.mark.parametrize(
    "args",
    [
        ["--config", "0,0,31,0"],
        ["--config", "0,0,0"],
        ["--config", "0,0,0,0,0"],
        ["--config", "0,nan,0,0"],
        ["--config", "a,b,c,d"],
    ],
)
def test_cli_refuses_bad_configurations_with_exit_code_2(args, capsys):
    assert main(["geometry", "morphing-mav", *args]) == 2
    err = capsys.readouterr().err
    assert "--config" in err


def test_cli_refuses_an_unknown_vehicle_and_a_non_morphing_file(capsys):
    assert main(["geometry", "no-such-vehicle"]) == 2
    assert main(["geometry", "navion"]) == 2
    assert "morphing" in capsys.readouterr().err


def test_vehicle_file_errors_name_the_field(tmp_path):
    from flightdyn.morphing import load_vehicle

    src = (Path(__file__).parents[1] / "src" / "flightdyn" / "examples" / "morphing_mav.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(src.replace("chord: 11.8 cm", "chord: -11.8 cm"))
    with pytest.raises(InputError, match="morphing.wing.chord"):
        load_vehicle(bad)
    bad.write_text(src.replace("joint_range: 30 deg", "joint_range: 30 kg"))
    with pytest.raises(InputError, match="morphing.joint_range"):
        load_vehicle(bad)


# ----------------------------------------------------------------------------- command line
def test_geometry_cli_json_avl_and_plot(tmp_path, capsys):
    avl = tmp_path / "mav.avl"
    code = main(
        [
            "geometry",
            "morphing-mav",
            "--config",
            "10,20,10,20",
            "--json",
            "--avl",
            str(avl),
            "--plot",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    p = planform(V, cfg(10, 20, 10, 20))
    assert (d["span"], d["chord"], d["area"]) == pytest.approx((p.span, p.chord, p.area), rel=1e-12)
    assert d["thesis_table_3_1"]["span"] == pytest.approx(0.7361)
    assert d["planform"]["right"]["elbow"] == pytest.approx(p.right.elbow.tolist())
    assert read_avl(avl).sref == pytest.approx(p.area, rel=1e-8)
    assert (tmp_path / "planform.png").stat().st_size > 10_000
    assert main(["geometry", "morphing-mav", "--config", "0,0,15,15"]) == 0
    assert "reference span" in capsys.readouterr().out


def test_morphing_mav_is_a_listed_example(capsys):
    assert main(["examples", "--json"]) == 0
    assert "morphing-mav" in json.loads(capsys.readouterr().out)
