"""Maps over the morphing MAV's configuration space (flightdyn.morphing.sweep, ``flightdyn
sweep``) against the trends Grant's thesis states for its Figs. 3-11 to 3-25 (Grant,
*Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis, University of
Florida, 2009).  Grids are 3 x 3 (-30, 0, 30 deg) so the tests run in seconds."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from flightdyn.cli import main
from flightdyn.morphing import sweep as S

G = np.radians([-30.0, 0.0, 30.0])
I_FWD, I_0, I_AFT = 0, 1, 2


@pytest.fixture(scope="module")
def ac():
    return S.base_aircraft()


@pytest.fixture(scope="module")
def sym(ac):
    return S.sweep_map("symmetric", G, G, ac=ac)


@pytest.fixture(scope="module")
def asym(ac):
    return S.sweep_map("asymmetric", G, G, ac=ac)


def test_symmetric_configurations_have_no_coupling_derivatives(sym):
    for name in ("Cmp", "Clq", "Cnq"):
        assert np.max(np.abs(sym.maps[name])) < 1e-10, name


def test_asymmetric_configurations_have_coupling_derivatives(asym):
    # zero only at the straight left wing (0, 0): the symmetric airplane
    for name in ("Cmp", "Clq", "Cnq"):
        a = np.abs(asym.maps[name])
        assert a[I_0, I_0] < 1e-10, name
        off = np.delete(a.ravel(), 4)
        assert np.all(off > 1e-3), (name, a)
    # the pitch-roll coupling of a wing swept back on one side is of the order of the thesis's
    # Fig. 3-23 (0.1 to 0.8)
    assert 0.1 < abs(asym.maps["Cmp"][I_AFT, I_AFT]) < 1.0


def test_lift_curve_slope_ridge_and_fall_off(sym):
    """S1: CLa largest for inboard and outboard swept by opposite amounts, falling markedly
    when both are swept the same way."""
    c = sym.maps["CLa"]
    opposite = (c[I_FWD, I_AFT], c[I_AFT, I_FWD])
    same = (c[I_FWD, I_FWD], c[I_AFT, I_AFT])
    assert min(opposite) > max(same)
    assert c[I_AFT, I_AFT] < 0.7 * c[I_0, I_0]  # "falls markedly" swept back
    assert np.all((c > 2.0) & (c < 6.5))


def test_roll_damping_negative_and_weakest_when_swept_alike(sym):
    """S3: Clp < 0 everywhere; its magnitude larger with opposite than with like sweep."""
    p = sym.maps["Clp"]
    assert np.all(p < 0)
    assert min(abs(p[I_FWD, I_AFT]), abs(p[I_AFT, I_FWD])) > max(abs(p[I_FWD, I_FWD]), abs(p[I_AFT, I_AFT]))


def test_pitch_stiffness_and_weathercock_trends(sym):
    """S2: Cma turns positive as the wings sweep forward (cg fixed); S4: Cnb > 0 everywhere,
    growing with back sweep."""
    m = sym.maps["Cma"]
    assert m[I_FWD, I_FWD] > 0 > m[I_0, I_0] > m[I_AFT, I_AFT]
    n = sym.maps["Cnb"]
    assert np.all(n > 0)
    assert n[I_AFT, I_AFT] > n[I_0, I_0] > n[I_FWD, I_FWD]


def test_one_wing_swept_acts_like_both_with_smaller_effect(sym, asym):
    """A1, A3: the asymmetric CLa and Clp maps vary less than the symmetric ones."""
    for name in ("CLa", "Clp"):
        assert np.ptp(asym.maps[name]) < np.ptp(sym.maps[name]), name
    # the straight point is the same airplane in both maps
    for name in S.DERIVATIVES:
        assert asym.maps[name][I_0, I_0] == pytest.approx(sym.maps[name][I_0, I_0], abs=1e-12)


def test_pole_counts_are_consistent(sym, asym):
    for m in (sym, asym):
        for tag in ("long", "lat", "coupled"):
            o = m.maps[f"oscillatory_poles_{tag}"]
            ok = np.isfinite(o)
            assert np.all(o[ok] % 2 == 0), (m.mode, tag)  # complex poles come in pairs
            assert np.all(o[ok] <= (8 if tag == "coupled" else 4))
    # symmetric: the linear model decouples exactly, so the full model's poles are the blocks'
    ok = np.isfinite(sym.maps["unstable_poles_coupled"])
    assert ok.sum() >= 6
    for kind in ("unstable", "oscillatory"):
        tot = sym.maps[f"{kind}_poles_long"] + sym.maps[f"{kind}_poles_lat"]
        assert np.array_equal(tot[ok], sym.maps[f"{kind}_poles_coupled"][ok])
    # S8: a Dutch roll everywhere; S7: phugoid and short period (four poles) with the outboard
    # back (here from the inboard unswept on), and a lost oscillatory mode always comes with an
    # unstable pole
    assert np.all(sym.maps["oscillatory_poles_lat"][ok] == 2)
    back = sym.maps["oscillatory_poles_long"][I_0:, I_AFT]
    assert np.all(back[np.isfinite(back)] == 4)
    lost = ok & (sym.maps["oscillatory_poles_long"] < 4)
    assert np.all(sym.maps["unstable_poles_long"][lost] > 0)
    # the unswept airplane: stable longitudinally, one slow spiral divergence
    assert sym.maps["unstable_poles_long"][I_0, I_0] == 0
    assert sym.maps["unstable_poles_lat"][I_0, I_0] == 1


def test_asymmetric_map_trims_everywhere_with_one_unstable_pole_for_most(asym):
    """A6, A7: with the fuselage's side force and yawing moment every asymmetric point trims
    wings-level (without them the rudder hit its limit at large left-wing sweep), and the
    coupled model has one unstable pole and six oscillatory ones over most of the space; the
    exceptions are where the left wing sweeps forward (a longitudinal divergence, as on the
    symmetric map's forward corner)."""
    assert asym.failed == []
    u, o = asym.maps["unstable_poles_coupled"], asym.maps["oscillatory_poles_coupled"]
    assert np.sum(u == 1) >= 7 and np.all(o[u == 1] == 6)
    assert np.all(u[I_0:, :] == 1)  # left inboard straight or swept back


def test_representative_point_matches_the_thesis_structure(ac):
    """mu = 0/0/15/15 (Tables 3-2 to 3-6): one unstable pole, three oscillatory modes."""
    m = S.sweep_map("asymmetric", [math.radians(15)], [math.radians(15)], ac=ac)
    assert m.maps["unstable_poles_coupled"][0, 0] == 1
    assert m.maps["oscillatory_poles_coupled"][0, 0] == 6
    assert m.trim_speed[0, 0] == pytest.approx(22.26, abs=0.02)  # docs/morphing.md


def test_fast_trim_and_stall_centres_change_nothing(ac):
    """The secant 2 N trim and the linear stall-blend centres give the trim and poles of the
    exact route (trim_constant_thrust, blend centres solved for CLmax)."""
    from flightdyn.analysis.trim import trim_constant_thrust
    from flightdyn.morphing.aero import common_reference

    ref = common_reference()
    mu = (math.radians(10), math.radians(-20), math.radians(10), math.radians(-20))
    _, c1, t1, s1 = S.point(ac, ref, mu)
    _, c2, t2, s2 = S.point(ac, ref, mu, exact_centres=True)
    assert c1 == c2
    assert t1.speed == pytest.approx(t2.speed, rel=1e-5)
    np.testing.assert_allclose(
        np.sort_complex(np.linalg.eigvals(s1.A)), np.sort_complex(np.linalg.eigvals(s2.A)), rtol=1e-3, atol=1e-6
    )
    from dataclasses import replace
    from flightdyn.morphing.aero import configuration_model

    a = replace(ac, aero=configuration_model(mu, reference=ref))
    ref_trim = trim_constant_thrust(
        a, 50.0, thrust=2.0, config=dict(zip(("mu1", "mu2", "mu3", "mu4"), mu)), speed_range=(12.0, 40.0), n_grid=15
    ).fast
    assert t1.speed == pytest.approx(ref_trim.speed, rel=1e-5)


def test_level_trim_at_a_given_speed(ac):
    m = S.sweep_map("symmetric", [0.0], [0.0], speed=25.0, ac=ac)
    assert m.trim_speed[0, 0] == pytest.approx(25.0)
    assert m.maps["unstable_poles_long"][0, 0] == 0


def _row_major_reference(ac, mode, inboard, outboard):
    """The map computed point by point in reading order, each trim warm-started from the
    previous successful point of its row, the first of a row from the first of the row above
    (the serial algorithm the parallel one must reproduce)."""
    from flightdyn.morphing.aero import common_reference

    ref = common_reference()
    shape = (len(inboard), len(outboard))
    maps = {n: np.full(shape, np.nan) for n in S.MAPS}
    speeds = np.full(shape, np.nan)
    row_start = None
    for i, a in enumerate(inboard):
        guess = row_start
        for j, b in enumerate(outboard):
            ders, counts, tr, _ = S.point(ac, ref, S.configuration(mode, a, b), guess=guess)
            for n, x in ders.items():
                maps[n][i, j] = x
            if counts is not None:
                for n, x in counts.items():
                    maps[n][i, j] = x
                speeds[i, j] = tr.speed
                guess = {"speed": tr.speed, "x0": tr.initial_guess()}
                if j == 0:
                    row_start = guess
    return maps, speeds


@pytest.mark.parametrize("mode", ["symmetric", "asymmetric"])
def test_parallel_map_equals_the_serial_one_exactly(ac, mode):
    """The rows of a map run in forked worker processes; every point gets the same warm
    start as in the point-by-point serial run, so the maps are bitwise the same for 1, 2 and
    3 workers (a 4 x 3 grid with a failed trim at inboard 30 / outboard 30, symmetric)."""
    ib = np.radians([-30.0, 0.0, 15.0, 30.0])
    ob = np.radians([-30.0, 0.0, 30.0])
    ref_maps, ref_speeds = _row_major_reference(ac, mode, ib, ob)
    for w in (1, 2, 3):
        m = S.sweep_map(mode, ib, ob, ac=ac, workers=w)
        for n in S.MAPS:
            np.testing.assert_array_equal(m.maps[n], ref_maps[n], err_msg=f"{n}, {w} workers")
        np.testing.assert_array_equal(m.trim_speed, ref_speeds, err_msg=f"speed, {w} workers")
        assert m.failed == [
            (float(a), float(b))
            for i, a in enumerate(ib)
            for j, b in enumerate(ob)
            if not np.isfinite(ref_speeds[i, j])
        ]
    if mode == "symmetric":
        assert len(m.failed) >= 1


def test_workers_option_checked(ac, monkeypatch):
    from flightdyn.errors import InputError

    with pytest.raises(InputError, match="workers"):
        S.sweep_map("symmetric", [0.0], [0.0], ac=ac, workers=0)
    assert S.default_workers(13, 169) >= 1 and S.default_workers(3, 9) == 1
    monkeypatch.setenv("FLIGHTDYN_WORKERS", "3")
    assert S.default_workers(13, 169) == 3 and S.default_workers(2, 40) == 2
    monkeypatch.setenv("FLIGHTDYN_WORKERS", "many")
    with pytest.raises(InputError, match="FLIGHTDYN_WORKERS"):
        S.default_workers(13, 169)


def test_cli_json_shapes_files_and_failed_points(tmp_path, capsys):
    code = main(
        [
            "sweep",
            "morphing-mav",
            "--asymmetric",
            "--inboard",
            "0:30:30",
            "--outboard",
            "-30:30:30",
            "--json",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 0
    cap = capsys.readouterr()
    d = json.loads(cap.out)
    assert set(d) == {"inboard_deg", "outboard_deg", "maps", "trim_speed"}
    assert d["inboard_deg"] == [0.0, 30.0] and d["outboard_deg"] == [-30.0, 0.0, 30.0]
    assert list(d["maps"]) == list(S.MAPS)
    for name, rows in d["maps"].items():
        assert len(rows) == 2 and all(len(r) == 3 for r in rows), name
    nulls = sum(x is None for r in d["maps"]["unstable_poles_coupled"] for x in r)
    assert f"{nulls} of 6 points failed to trim" in cap.err
    import xarray as xr

    ds = xr.open_dataset(tmp_path / "morphing_sweep_asymmetric.nc", engine="scipy")
    assert ds["CLa"].dims == ("inboard_deg", "outboard_deg") and ds["CLa"].shape == (2, 3)
    np.testing.assert_allclose(ds["CLa"].values, np.array(d["maps"]["CLa"], float))
    np.testing.assert_array_equal(ds["trim_speed"].values, np.array(d["trim_speed"], float))  # null -> nan
    assert int(np.isnan(ds["unstable_poles_coupled"].values).sum()) == nulls
    lines = (tmp_path / "morphing_sweep_asymmetric.csv").read_text().splitlines()
    assert len(lines) == 1 + 6 and lines[0].startswith("inboard_deg,outboard_deg,CLa")


@pytest.mark.parametrize(
    "args, option",
    [
        (["--symmetric", "--asymmetric"], "--symmetric/--asymmetric"),
        ([], "--symmetric/--asymmetric"),
        (["--symmetric", "--inboard", "-40:0:10"], "--inboard"),
        (["--symmetric", "--outboard", "0:35:5"], "--outboard"),
        (["--symmetric", "--inboard", "0:10:0"], "--inboard"),
        (["--symmetric", "--outboard", "0:10:-5"], "--outboard"),
        (["--symmetric", "--inboard", "10:0:5"], "--inboard"),
        (["--symmetric", "--inboard", "a:b"], "--inboard"),
        (["--symmetric", "--speed", "-3"], "--speed"),
    ],
)
def test_bad_input_exits_2_naming_the_option(args, option, capsys, tmp_path):
    assert main(["sweep", "morphing-mav", *args, "--out", str(tmp_path)]) == 2
    assert option in capsys.readouterr().err
