"""The trend statements of Grant's thesis about its configuration-space maps, crosswind and
trim-speed figures (D. T. Grant, *Modeling and Dynamic Analysis of a Multi-Joint Morphing
Aircraft*, M.S. thesis, University of Florida, 2009, sec. 3.3.2 and 3.4, Figs. 3-11 to 3-29 and
3-38), each test citing the statement it checks (the labels S1-S8, A1-A7, T1-T2 of
docs/morphing-maps.md, which says for every statement whether these maps show it).  Only the
statements the maps show are asserted here; those they do not show are explained on that page.

Coarse grids (15 deg: -30, -15, 0, 15, 30) keep the file fast; the 13 x 13 maps of the page
give the same picture."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flightdyn.morphing import performance as P
from flightdyn.morphing import sweep as S
from flightdyn.morphing.aircraft import TURN_BANK

G = np.radians([-30.0, -15.0, 0.0, 15.0, 30.0])
FWD, F15, ZERO, B15, BACK = range(5)


@pytest.fixture(scope="module")
def ac():
    return S.base_aircraft()


@pytest.fixture(scope="module")
def sym(ac):
    return S.sweep_map("symmetric", G, G, ac=ac)


@pytest.fixture(scope="module")
def asym(ac):
    return S.sweep_map("asymmetric", G, G, ac=ac)


def _crest(m):
    """The outboard index of each inboard row's maximum."""
    return np.argmax(m, axis=1)


# ----------------------------------------------------------------------------- symmetric maps
def test_S1_lift_slope_ridge_runs_equal_and_opposite(sym):
    """S1 (Fig. 3-11, p. 53): CLa is largest along a ridge where inboard and outboard are swept
    by equal and opposite amounts and falls markedly when both are swept the same way.  The
    ridge's crest moves to more forward outboard sweep as the inboard sweeps back (slope
    negative), the opposite-sweep corners lie above the like-sweep ones, and sweeping both back
    loses more than 30 %."""
    c = sym.maps["CLa"]
    crest = _crest(c)
    assert np.all(np.diff(crest) <= 0) and crest[FWD] > crest[BACK]
    assert min(c[FWD, BACK], c[BACK, FWD]) > max(c[FWD, FWD], c[BACK, BACK])
    assert c[BACK, BACK] < 0.7 * c[ZERO, ZERO] and c[FWD, FWD] < c[ZERO, ZERO]


def test_S2_pitch_stiffness_turns_positive_swept_forward(sym):
    """S2 (Fig. 3-12, pp. 53-54): Cma becomes positive (cg behind the neutral point, the cg held
    fixed) as the wings sweep forward; negative unswept and swept back."""
    m = sym.maps["Cma"]
    assert m[FWD, FWD] > m[F15, F15] > 0 > m[ZERO, ZERO] > m[B15, B15]
    assert m[BACK, BACK] < 0
    assert np.all(np.diff(m[FWD]) < 0)  # sweeping the outboard back stabilises


def test_S3_roll_damping_negative_largest_on_the_ridge(sym):
    """S3 (Fig. 3-13, p. 54): Clp < 0 for every configuration, largest in magnitude on the
    same equal-and-opposite ridge as CLa, smaller when both sections sweep the same way."""
    p = sym.maps["Clp"]
    assert np.all(p < 0)
    np.testing.assert_array_equal(_crest(-p), _crest(sym.maps["CLa"]))
    assert min(-p[FWD, BACK], -p[BACK, FWD]) > max(-p[FWD, FWD], -p[BACK, BACK])


def test_S4_weathercock_stability_positive_growing_swept_back(sym):
    """S4 (Fig. 3-14, p. 55): Cnb > 0 for every symmetric configuration and grows as the back
    sweep grows."""
    n = sym.maps["Cnb"]
    assert np.all(n > 0)
    assert np.all(np.diff(np.diag(n)) > 0)


def test_S5_longitudinal_stability_needs_back_outboard_for_forward_inboard(sym):
    """S5 (Fig. 3-15, pp. 55-56): longitudinally stable for most configurations; a large forward
    inboard sweep needs a large back outboard sweep to stay stable.  Every row's stable points
    are the outboard angles from a threshold up, the threshold rises as the inboard sweeps
    forward, and every trimmed point with the inboard straight or swept back is stable."""
    u = sym.maps["unstable_poles_long"]
    ok = np.isfinite(u)
    stable = ok & (u == 0)
    assert stable.sum() > 0.5 * ok.sum()
    first = []
    for i in range(G.size):
        js = np.flatnonzero(stable[i])
        if js.size:
            assert np.all(stable[i, js[0] :] | ~ok[i, js[0] :])  # an upper interval of outboard
            first.append(js[0])
        else:
            first.append(G.size)
    assert np.all(np.diff(first) <= 0) and first[F15] > first[ZERO]
    assert np.all(stable[ZERO:][ok[ZERO:]])


def test_S7_oscillatory_longitudinal_modes_lost_with_stability(sym):
    """S7 (Fig. 3-17, pp. 56-57): phugoid and short period (four complex poles) where the
    airplane is stable, and the loss of oscillatory modes goes with the appearance of unstable
    poles: fewer than four oscillatory poles exactly where a pole is unstable."""
    u, o = sym.maps["unstable_poles_long"], sym.maps["oscillatory_poles_long"]
    ok = np.isfinite(u)
    np.testing.assert_array_equal((o[ok] < 4), (u[ok] > 0))
    assert np.all(o[ok][u[ok] == 0] == 4)
    assert np.any(o[ok] < 4)


def test_S8_dutch_roll_everywhere(sym):
    """S8 (Fig. 3-18, p. 57): always two lateral-directional oscillatory poles (a Dutch roll);
    the symmetric models decouple (p. 55), so the full model's counts are the blocks' sums."""
    ok = np.isfinite(sym.maps["oscillatory_poles_lat"])
    assert np.all(sym.maps["oscillatory_poles_lat"][ok] == 2)
    for kind in ("unstable", "oscillatory"):
        tot = sym.maps[f"{kind}_poles_long"] + sym.maps[f"{kind}_poles_lat"]
        np.testing.assert_array_equal(tot[ok], sym.maps[f"{kind}_poles_coupled"][ok])


# ----------------------------------------------------------------------------- asymmetric maps
@pytest.mark.parametrize("name", ["CLa", "Cma", "Clp", "Cnb"])
def test_A1_to_A4_one_wing_acts_like_both_with_half_the_effect(sym, asym, name):
    """A1-A4 (Figs. 3-19 to 3-22, pp. 58-59): the asymmetric maps have the shape of the
    symmetric ones with a smaller effect.  Here each derivative's change from the unswept value
    is, at every point, about half the symmetric change (0.4 to 0.6 of it, same sign): the two
    wings' contributions add."""
    s, a = sym.maps[name], asym.maps[name]
    d0 = s[ZERO, ZERO]
    assert a[ZERO, ZERO] == pytest.approx(d0, abs=1e-12)
    big = np.abs(s - d0) > 0.02 * np.ptp(s)
    ratio = (a - d0)[big] / (s - d0)[big]
    assert np.all((ratio > 0.4) & (ratio < 0.6)), (name, ratio)
    assert np.ptp(a) < np.ptp(s)


def test_A5_coupling_derivatives_measure_the_asymmetry(sym, asym):
    """A5 (Fig. 3-23, pp. 59-60): Cmp, Clq, Cnq vanish for symmetric configurations and grow as
    the left wing is swept (magnitudes of order 0.1 to 0.8 in the thesis)."""
    for name in ("Cmp", "Clq", "Cnq"):
        assert np.max(np.abs(sym.maps[name])) < 1e-10
        col = np.abs(asym.maps[name][:, ZERO])  # the left inboard swept, outboard neutral
        assert col[ZERO] < 1e-10
        assert col[F15] < col[FWD] and col[B15] < col[BACK] and min(col[F15], col[B15]) > 1e-3
    for name in ("Cmp", "Clq"):
        assert 0.1 < np.max(np.abs(asym.maps[name])) < 1.0


def test_A6_A7_coupled_model_unstable_everywhere_six_oscillatory(asym):
    """A6 (Fig. 3-24, p. 60): every asymmetric configuration is unstable, with one unstable pole
    for most of the space.  A7 (Fig. 3-25, pp. 60-61): three oscillatory modes (six poles) for
    most configurations, and with the outboard swept forward a region where a mode appears or
    disappears as the inboard sweep changes (the thesis's mode swapping)."""
    u, o = asym.maps["unstable_poles_coupled"], asym.maps["oscillatory_poles_coupled"]
    assert asym.failed == []
    assert np.all(u >= 1)
    assert np.mean(u == 1) >= 0.8
    assert np.all(o[u == 1] == 6)
    assert np.mean(o == 6) >= 0.8
    # outboard 30 deg forward: 6, then 2, then 6 oscillatory poles as the inboard goes -30, -15, 0
    assert (o[FWD, FWD], o[F15, FWD], o[ZERO, FWD]) == (6, 2, 6)


# ----------------------------------------------------------------------------- trim speeds
@pytest.fixture(scope="module")
def dive_curves():
    return P.drag_curves("dive", np.radians(np.arange(0.0, 30.1, 5.0)), np.arange(19.0, 26.01, 1.0))


def test_T1_dive_family_trim_speed_rises_with_back_sweep(dive_curves):
    """T1 (Fig. 3-29, p. 69): in level flight on 2 N the trim speed of the dive family (outboard
    twice the inboard) rises steadily as the wings sweep back, d = 0 to 30 deg."""
    v = dive_curves.trim_speed
    assert np.all(np.isfinite(v)) and np.all(np.diff(v) > 0)


def test_elevator_trim_grows_as_the_wings_sweep_back(dive_curves):
    """'Elevator effectiveness falls as the wings are swept back' (p. 74): the 2 N trims
    of the dive family need ever more trailing-edge-up elevator (the pitch stiffness and the
    nose-down Cm0 grow while the tail's elevator power stays the same, cg fixed)."""
    e = dive_curves.trim_elevator
    assert np.all(np.diff(e) < 0)
    assert math.degrees(e[-1]) < -10.0 and abs(math.degrees(e[0])) < 1.0


def test_T2_turn_family_trim_speed_falls_with_sweep():
    """T2 (Fig. 3-38, p. 77): trimmed in a steady banked turn on 2 N, the equal-and-opposite
    family's speed falls as d grows: from d = 5 deg on, and d = 30 deg below d = 0 (between 0
    and 5 deg these curves move the other way by a few cm/s, docs/morphing-maps.md)."""
    res = P.drag_curves("turn", np.radians(np.arange(0.0, 30.1, 5.0)), np.arange(18.0, 24.01, 1.0))
    assert res.bank == TURN_BANK
    v = res.trim_speed
    assert np.all(np.isfinite(v))
    assert np.all(np.diff(v[1:]) < 0) and v[-1] < v[0]


# ----------------------------------------------------------------------------- inertia
def test_symmetric_morphing_keeps_the_lateral_inertia_terms_zero():
    """The symmetric dive leaves the lateral-directional states at rest because the products of
    inertia that couple them cancel (p. 74); in the asymmetric turn all inertia terms and their
    rates are present (p. 83).  Ixy = Iyz = 0 and their rates vanish along the
    dive family at any morphing rate; along the turn family all three products and rates do not."""
    from flightdyn.morphing import mass_model

    m = mass_model()
    for d in (0.1, 0.3, 0.5):
        dive = m.state(
            0.0,
            dict(zip(("mu1", "mu2", "mu3", "mu4"), (d / 2, d, d / 2, d))),
            dict(zip(("mu1", "mu2", "mu3", "mu4"), (0.25, 0.5, 0.25, 0.5))),
        )
        for M in (dive.inertia, dive.inertia_rate):
            assert abs(M[0, 1]) < 1e-15 and abs(M[1, 2]) < 1e-15
        assert abs(dive.inertia[0, 2]) > 1e-5 and abs(dive.inertia_rate[0, 2]) > 1e-7
        turn = m.state(
            0.0,
            dict(zip(("mu1", "mu2", "mu3", "mu4"), (d, d, -d, -d))),
            dict(zip(("mu1", "mu2", "mu3", "mu4"), (0.5, 0.5, -0.5, -0.5))),
        )
        for M in (turn.inertia, turn.inertia_rate):
            assert min(abs(M[0, 1]), abs(M[0, 2]), abs(M[1, 2])) > 1e-8
