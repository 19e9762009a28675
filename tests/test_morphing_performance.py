"""Crosswind rejection and drag-velocity curves of the morphing MAV
(flightdyn.morphing.performance, ``flightdyn sweep --crosswind``, ``flightdyn drag-curves``),
after Grant, *Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis,
University of Florida, 2009, Figs. 3-27, 3-29 and 3-38: the physics each analysis must obey
(moment balance at the sideslip limit, mirror symmetry, the parabolic polar behind the drag
curve, the constant-thrust crossing) and its bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from flightdyn.analysis.trim import trim
from flightdyn.atmosphere import density
from flightdyn.cli import main
from flightdyn.errors import InputError, TrimError
from flightdyn.morphing import performance as P
from flightdyn.morphing import sweep as S
from flightdyn.morphing.aero import common_reference, configuration_data
from flightdyn.morphing.aircraft import SURFACE_LIMIT, THRUST, TURN_BANK

r = math.radians


@pytest.fixture(scope="module")
def base():
    return S.base_aircraft(), common_reference()


@pytest.fixture(scope="module")
def dive_ac():
    return P.drag_curve_aircraft("dive")


@pytest.fixture(scope="module")
def turn_ac():
    return P.drag_curve_aircraft("turn")


def _point_aircraft(base, mu):
    from dataclasses import replace

    ac, ref = base
    return replace(ac, aero=S._model(configuration_data(mu, reference=ref), ref))


# ----------------------------------------------------------------------------- crosswind
def test_sideslip_limit_is_where_a_control_saturates(base):
    """At the reported largest sideslip one surface sits on its 15 deg limit (the thesis's
    deflection limit, p. 64) and a slightly larger sideslip does not trim."""
    ac, ref = base
    mu = P.crosswind_configuration(r(30), r(-30))
    p = P.crosswind_point(ac, ref, mu)
    assert p.limited_by in ("elevator", "aileron", "rudder")
    surf = {c: v for c, v in p.trim.controls.items() if c != "throttle"}
    assert max(abs(v) for v in surf.values()) == pytest.approx(SURFACE_LIMIT, abs=r(0.05))
    assert abs(surf[p.limited_by]) == pytest.approx(SURFACE_LIMIT, abs=r(0.05))
    assert all(abs(v) <= SURFACE_LIMIT + 1e-9 for v in surf.values())
    a = _point_aircraft(base, mu)
    cfg = dict(zip(("mu1", "mu2", "mu3", "mu4"), mu))
    ok = trim(a, p.speed, 50.0, sideslip=p.beta, config=cfg, control_limits=SURFACE_LIMIT, diagnose=False)
    assert ok.beta == pytest.approx(p.beta)
    with pytest.raises(TrimError):
        trim(
            a,
            p.speed,
            50.0,
            sideslip=p.beta + r(0.05),
            config=cfg,
            control_limits=SURFACE_LIMIT,
            x0=ok.initial_guess(),
            diagnose=False,
        )
    # the airspeed is the configuration's own 2 N level trim (throttle 0.5 of the 4 N engine)
    level = trim(a, p.speed, 50.0, config=cfg, diagnose=False)
    assert level.thrust == pytest.approx(THRUST, rel=1e-6)


def test_rudder_limited_sideslip_is_the_yawing_moment_balance(base):
    """In steady straight sideslip (no rates) the yawing moment vanishes, so with the rudder
    on its limit beta = -(Cn0 + sum Cn_delta delta)/Cnb from the configuration's own
    derivatives (unswept: 0.0422 x 15 deg / 0.0558, about 11.4 deg)."""
    ac, ref = base
    mu = P.crosswind_configuration(0.0, 0.0)
    p = P.crosswind_point(ac, ref, mu)
    assert p.limited_by == "rudder"
    node = configuration_data(mu, reference=ref)
    v, c = node.values, node.controls
    cn = v["Cn0"] + sum(c[s]["Cn"] * p.trim.controls[s] for s in ("elevator", "aileron", "rudder"))
    assert p.beta == pytest.approx(-cn / v["Cnb"], rel=1e-6)
    assert abs(p.trim.controls["rudder"]) == pytest.approx(SURFACE_LIMIT, abs=r(0.02))


def test_mirror_image_mirrors_the_sideslip(base):
    """Exchanging the left and right wings is a mirror image of the airplane, which turns a
    sideslip from the right into one from the left: the largest positive sideslip of (R, L)
    is the largest negative one of (L, R), and a symmetric configuration (R = L) holds the
    same sideslip either way.  (So the map is not symmetric under R <-> L itself.)"""
    ac, ref = base
    a = P.crosswind_point(ac, ref, P.crosswind_configuration(r(30), r(-15)))
    b = P.crosswind_point(ac, ref, P.crosswind_configuration(r(-15), r(30)), direction=-1)
    assert b.beta == pytest.approx(-a.beta, abs=r(0.02))
    assert b.speed == pytest.approx(a.speed, rel=1e-6)
    s1 = P.crosswind_point(ac, ref, P.crosswind_configuration(r(15), r(15)))
    s2 = P.crosswind_point(ac, ref, P.crosswind_configuration(r(15), r(15)), direction=-1)
    assert s2.beta == pytest.approx(-s1.beta, abs=r(0.02))


def test_map_points_without_level_trim_and_json(base, tmp_path):
    """Both wings fully swept back (30/30/30/30) have no 2 N level trim (the elevator reaches
    its limit, docs/morphing.md): no value, and the reason, in the map."""
    ac, _ = base
    m = P.crosswind_map(np.radians([0.0, 30.0]), np.radians([0.0, 30.0]), ac=ac, workers=1)
    assert np.isfinite(m.max_sideslip[0, 0]) and not np.isfinite(m.max_sideslip[1, 1])
    assert m.limited_by[1][1] == "no 2 N trim"
    assert m.failed == [(r(30), r(30))]
    d = m.to_json()
    assert d["right_deg"] == [0.0, 30.0] and d["left_deg"] == [0.0, 30.0]
    assert d["maps"]["max_sideslip_deg"][1][1] is None
    assert d["maps"]["max_sideslip_deg"][0][0] == pytest.approx(math.degrees(m.max_sideslip[0, 0]))
    files = m.write(tmp_path) + m.plot(tmp_path)
    assert all(f.exists() for f in files)
    import xarray as xr

    ds = xr.open_dataset(tmp_path / "morphing_crosswind.nc", engine="scipy")
    np.testing.assert_allclose(ds["max_sideslip_deg"].values, np.degrees(m.max_sideslip))
    assert ds["max_sideslip_deg"].dims == ("right_deg", "left_deg")


def test_parallel_crosswind_map_equals_serial(base):
    ac, _ = base
    g = np.radians([-30.0, 0.0, 30.0])
    m1 = P.crosswind_map(g[:2], g, ac=ac, workers=1)
    m2 = P.crosswind_map(g[:2], g, ac=ac, workers=2)
    np.testing.assert_array_equal(m1.max_sideslip, m2.max_sideslip)
    np.testing.assert_array_equal(m1.trim_speed, m2.trim_speed)
    assert m1.limited_by == m2.limited_by


# ----------------------------------------------------------------------------- drag curves
def test_required_thrust_at_the_trim_speed_is_the_constant_thrust(dive_ac):
    """The reported trim speed is where the curve meets the 2 N line (front side): a level
    trim there needs 2 N, the sampled curve interpolated there gives 2 N, and the curve rises
    through it (dT/dV > 0)."""
    V = np.arange(18.0, 27.01, 0.5)
    res = P.drag_curves("dive", [0.0, r(30)], V, ac=dive_ac)
    for i, d in enumerate(res.angles):
        vt = res.trim_speed[i]
        tr = trim(dive_ac, vt, 50.0, config={"d": float(d)}, diagnose=False)
        assert tr.thrust == pytest.approx(THRUST, rel=1e-6)
        ok = np.isfinite(res.thrust[i])
        assert np.interp(vt, V[ok], res.thrust[i, ok]) == pytest.approx(THRUST, abs=2e-3)
        assert np.all(np.diff(res.thrust[i, ok]) > 0)
    assert res.notes == ["", ""]


def test_level_drag_curve_is_the_parabolic_polar(dive_ac):
    """Level flight on the lattice's parabolic polar (CD = CD0 + CDa alpha + k CL^2): the
    required thrust is T = A V^2 + C + B / V^2 with A = 1/2 rho S CD at zero lift (the trim
    at CL = 0 with its elevator) and B = k W^2 / (1/2 rho S) (Anderson, *Aircraft Performance
    and Design*, ch. 5).  The fit leaves micro-newtons; A agrees to 0.3 %, B to 2 % (the
    tail's trim load and the thrust's lift component, which the closed form leaves out)."""
    V = np.arange(14.0, 35.01, 1.0)
    ref = common_reference()
    rho = density(50.0)
    W = dive_ac.mass.state(0.0, {"d": 0.0}).mass * 9.80665
    for d in (0.0, r(30)):
        res = P.drag_curves("dive", [d], V, ac=dive_ac)
        T = res.thrust[0]
        ok = np.isfinite(T)
        M = np.c_[V[ok] ** 2, np.ones(ok.sum()), V[ok] ** -2]
        (A, C, B), *_ = np.linalg.lstsq(M, T[ok], rcond=None)
        assert np.max(np.abs(M @ (A, C, B) - T[ok])) < 1e-4
        node = configuration_data((d / 2, d, d / 2, d), reference=ref)
        v, e = node.values, node.controls["elevator"]
        alpha, de = np.linalg.solve([[v["CLa"], e["CL"]], [v["Cma"], e["Cm"]]], [-v["CL0"], -v["Cm0"]])
        cd_zero_lift = v["CD0"] + v["CDa"] * alpha + e.get("CD", 0.0) * de
        assert A == pytest.approx(0.5 * rho * ref.area * cd_zero_lift, rel=3e-3)
        assert B == pytest.approx(v["k"] * W**2 / (0.5 * rho * ref.area), rel=0.02)


def test_banked_turn_raises_only_the_induced_drag(turn_ac):
    """The same configuration (unswept) level and in the family's banked turn: the profile
    term A of T = A V^2 + C + B / V^2 does not depend on the load factor, the induced term B
    grows with it (n = 1/cos(bank); B/B_level a little under n^2 because the turn's pitch
    rate adds lift through CLq), and the 2 N speed falls (the curve moves up)."""
    V = np.arange(17.0, 35.01, 1.0)
    fits, speeds = [], []
    for bank in (0.0, TURN_BANK):
        res = P.drag_curves("turn", [0.0], V, bank=bank, ac=turn_ac)
        T = res.thrust[0]
        ok = np.isfinite(T)
        M = np.c_[V[ok] ** 2, np.ones(ok.sum()), V[ok] ** -2]
        fits.append(np.linalg.lstsq(M, T[ok], rcond=None)[0])
        speeds.append(res.trim_speed[0])
        assert res.bank == bank
    (A0, _, B0), (A1, _, B1) = fits
    n2 = 1.0 / math.cos(TURN_BANK) ** 2
    assert A1 == pytest.approx(A0, rel=2e-3)
    assert 0.85 * n2 < B1 / B0 < n2
    assert speeds[1] < speeds[0]


def test_default_bank_and_json(turn_ac, dive_ac):
    V = np.arange(18.0, 25.01, 1.0)
    t = P.drag_curves("turn", [0.0], V, ac=turn_ac)
    assert t.bank == TURN_BANK
    d = P.drag_curves("dive", [0.0], V, ac=dive_ac)
    assert d.bank == 0.0
    js = t.to_json()
    assert set(js) >= {"family", "angles_deg", "speeds", "thrust", "trim_speed"}
    assert js["family"] == "turn" and js["angles_deg"] == [0.0] and len(js["thrust"][0]) == V.size
    assert js["bank_deg"] == pytest.approx(math.degrees(TURN_BANK))


def test_no_crossing_gives_null_trim_speed(dive_ac):
    """A thrust above the drag at every speed sampled has no trim speed (null), with the reason."""
    res = P.drag_curves("dive", [0.0], np.arange(15.0, 20.01, 1.0), ac=dive_ac)
    assert not np.isfinite(res.trim_speed[0])
    assert res.notes[0]
    assert res.to_json()["trim_speed"] == [None]


def test_cli_drag_curves_json_and_files(tmp_path, capsys):
    code = main(
        [
            "drag-curves",
            "morphing-mav",
            "--family",
            "dive",
            "--angles",
            "0:30:30",
            "--speeds",
            "20:24:1",
            "--thrust",
            "2N",
            "--json",
            "--plot",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    assert d["family"] == "dive" and d["angles_deg"] == [0.0, 30.0] and d["speeds"] == [20.0, 21.0, 22.0, 23.0, 24.0]
    assert len(d["thrust"]) == 2 and all(len(row) == 5 for row in d["thrust"])
    assert d["trim_speed"][0] < d["trim_speed"][1]  # the thesis's Fig. 3-29 trend
    for f in ("morphing_drag_dive.nc", "morphing_drag_dive.csv", "morphing_drag_dive.png"):
        assert (tmp_path / f).exists()


def test_cli_crosswind_json(tmp_path, capsys):
    code = main(
        [
            "sweep",
            "morphing-mav",
            "--crosswind",
            "--right",
            "0:0:15",
            "--left",
            "-30:0:30",
            "--json",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 0
    cap = capsys.readouterr()
    d = json.loads(cap.out)
    assert d["right_deg"] == [0.0] and d["left_deg"] == [-30.0, 0.0]
    assert len(d["maps"]["max_sideslip_deg"]) == 1 and len(d["maps"]["max_sideslip_deg"][0]) == 2
    assert "0 of 2 points have no level trim" in cap.err
    lines = (tmp_path / "morphing_crosswind.csv").read_text().splitlines()
    assert lines[0] == "right [deg],left [deg],max_sideslip [deg],trim_speed [m/s],limited_by" and len(lines) == 3


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "args, option",
    [
        (["sweep", "morphing-mav", "--crosswind", "--right", "-40:0:10"], "--right"),
        (["sweep", "morphing-mav", "--crosswind", "--left", "0:35:5"], "--left"),
        (["sweep", "morphing-mav", "--crosswind", "--left", "0:10:0"], "--left"),
        (["sweep", "morphing-mav", "--crosswind", "--speed", "-3"], "--speed"),
        (["sweep", "morphing-mav", "--crosswind", "--speed", "nan"], "--speed"),
        (["sweep", "morphing-mav", "--crosswind", "--inboard", "0:10:5"], "--inboard"),
        (["sweep", "morphing-mav", "--symmetric", "--right", "0:10:5"], "--right"),
        (["sweep", "morphing-mav", "--symmetric", "--crosswind"], "--symmetric/--asymmetric/--crosswind"),
        (["drag-curves", "morphing-mav", "--family", "climb"], "--family"),
        (["drag-curves", "morphing-mav", "--family", "dive", "--angles", "-40:0:5"], "--angles"),
        (["drag-curves", "morphing-mav", "--family", "turn", "--angles", "0:31:1"], "--angles"),
        (["drag-curves", "morphing-mav", "--family", "dive", "--speeds", "0:35:1"], "--speeds"),
        (["drag-curves", "morphing-mav", "--family", "dive", "--speeds", "10:35:0"], "--speeds"),
        (["drag-curves", "morphing-mav", "--family", "dive", "--speeds", "10:inf:1"], "--speeds"),
        (["drag-curves", "morphing-mav", "--family", "dive", "--speeds", "30:10:1"], "--speeds"),
        (["drag-curves", "morphing-mav", "--family", "dive", "--thrust", "inf"], "--thrust"),
        (["drag-curves", "morphing-mav", "--family", "dive", "--thrust", "nan"], "--thrust"),
        (["drag-curves", "morphing-mav", "--family", "dive", "--thrust", "-2"], "--thrust"),
        (["drag-curves", "morphing-mav", "--family", "dive", "--thrust", "2 m"], "--thrust"),
        (["drag-curves", "morphing-mav", "--family", "turn", "--bank", "95"], "--bank"),
        (["drag-curves", "morphing-mav", "--family", "turn", "--bank", "nan"], "--bank"),
    ],
)
def test_bad_input_exits_2_naming_the_option(args, option, capsys, tmp_path):
    assert main([*args, "--out", str(tmp_path)]) == 2
    assert option in capsys.readouterr().err


def test_library_checks(dive_ac, base):
    with pytest.raises(InputError, match="--thrust"):
        P.drag_curves("dive", [0.0], [20.0, 21.0], thrust=float("inf"), ac=dive_ac)
    with pytest.raises(InputError, match="--speeds"):
        P.drag_curves("dive", [0.0], [21.0, 20.0], ac=dive_ac)
    with pytest.raises(InputError, match="--angles"):
        P.drag_curves("dive", [r(35)], [20.0, 21.0], ac=dive_ac)
    with pytest.raises(InputError, match="--speed"):
        P.crosswind_map([0.0], [0.0], speed=float("nan"), ac=base[0])
    with pytest.raises(InputError, match="limit"):
        P.crosswind_map([0.0], [0.0], limit=r(20), ac=base[0])
