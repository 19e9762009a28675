"""Equilibrium spin modes of model A (flightdyn.analysis.spin) against TP-1009.

Stated tolerance for "the prediction finds the observed mode": a predicted *stable*
equilibrium within 10 deg of alpha and 0.15 of omega.  That is the accuracy rotary-balance
spin-mode estimates are usually credited with when the measured rotary data are used
(Bihrle & Barnhart, AIAA-80-1564) widened for the missing pro-spin controls of the free-spin
tests; it is not adjusted to the result.  Modes this model cannot reproduce are strict
xfails with the reason: TM-4009's own tabulated BWHV yawing moments (Tables IV) for tails 4
and 5 are anti-spin at 30-60 deg for every omega, so no zero-control strip-theory spin exists
there either (docs/spin.md).
"""

from __future__ import annotations

import numpy as np
import pytest

from flightdyn.aero.spin import load_spin_airplane
from flightdyn.analysis.spin.equilibrium import find_spin_modes, observed_modes, residuals
from flightdyn.analysis.spin.mass import mass_data
from flightdyn.io.files import load_aircraft

TOL_ALPHA, TOL_OMEGA = 10.0, 0.15


@pytest.fixture(scope="module")
def ap():
    return load_spin_airplane("model-a")


@pytest.fixture(scope="module")
def md():
    return mass_data(load_aircraft("model-a"))


@pytest.fixture(scope="module")
def modes(ap, md):
    return {t: find_spin_modes(ap, md, t, d_alpha=2.0, d_omega=0.02) for t in (3, 4, 5)}


def _match(modes, tail, mode):
    obs = next(o for o in observed_modes(tail) if o["mode"] == mode)
    cands = [e for e in modes[tail].equilibria if e.stable]
    return any(
        abs(e.alpha_deg - obs["alpha_deg"]) <= TOL_ALPHA and abs(e.omega - obs["omega"]) <= TOL_OMEGA for e in cands
    )


def test_equilibria_satisfy_the_balance_equations(ap, md, modes):
    g = 9.80665
    for t, m in modes.items():
        for e in m.equilibria:
            F1, F2, co = residuals(ap, md, t, np.radians(e.alpha_deg), e.omega)
            assert abs(F1) < 1e-6 and abs(F2) < 1e-6
            q = 0.5 * 1.225 * e.descent_speed**2
            lift_vertical = (
                q * ap.S * (co["CN"] * np.sin(np.radians(e.alpha_deg)) + co["CA"] * np.cos(np.radians(e.alpha_deg)))
            )
            assert lift_vertical == pytest.approx(md.mass * g, rel=1e-9)
            assert e.spin_rate == pytest.approx(2 * e.omega * e.descent_speed / ap.b)


def test_left_spin_residuals_mirror(ap, md):
    a = np.radians(50.0)
    r = residuals(ap, md, 3, a, 0.4)
    l = residuals(ap, md, 3, a, -0.4)
    assert l[0] == pytest.approx(r[0]) and l[1] == pytest.approx(-r[1])


def test_tail3_moderately_steep_mode(modes):
    assert _match(modes, 3, "moderately steep")


@pytest.mark.xfail(
    strict=True,
    reason="predicted flat mode of tail 3 at about 71 deg / omega 0.87 against 80 deg / 0.62: "
    "omega off by more than 0.15 (TM-4009: C_Y, C_n poorly predicted in flat spins)",
)
def test_tail3_flat_mode(modes):
    assert _match(modes, 3, "flat")


@pytest.mark.xfail(
    strict=True, reason="zero-control BWHV C_n of tail 4 is anti-spin at 30-60 deg (ours and TM-4009 Table IV)"
)
@pytest.mark.parametrize("mode", ["moderately steep", "flat"])
def test_tail4_modes(modes, mode):
    assert _match(modes, 4, mode)


@pytest.mark.xfail(
    strict=True, reason="zero-control BWHV C_n of tail 5 is anti-spin at 30-90 deg (ours and TM-4009 Table IV)"
)
def test_tail5_mode(modes):
    assert _match(modes, 5, "moderately steep")


# -- with the pro-spin controls of the free-spin tests (rotary AeroModel) ----------------------
PRO = {"elevator": np.radians(-25.0), "rudder": np.radians(-25.0), "aileron": 0.0}


@pytest.fixture(scope="module")
def pro_modes(md):
    from flightdyn.analysis.spin.equilibrium import find_spin_modes_model

    return {
        t: find_spin_modes_model(load_aircraft("model-a", tail=t).aero, md, PRO, d_alpha=2.0, d_omega=0.02)
        for t in (3, 4, 5)
    }


def _match_pro(pro_modes, tail, mode):
    obs = next(o for o in observed_modes(tail) if o["mode"] == mode)
    return any(
        e.stable and abs(e.alpha_deg - obs["alpha_deg"]) <= TOL_ALPHA and abs(e.omega - obs["omega"]) <= TOL_OMEGA
        for e in pro_modes[tail]
    )


@pytest.mark.parametrize("tail", [4, 5])
def test_pro_spin_moderately_steep_modes(pro_modes, tail):
    assert _match_pro(pro_modes, tail, "moderately steep")


@pytest.mark.xfail(
    strict=True,
    reason="with stick back the tail-3 steep branch (41-43 deg fold at zero controls) "
    "disappears; only a flat mode near 73 deg / 0.87 remains",
)
def test_pro_spin_tail3_steep(pro_modes):
    assert _match_pro(pro_modes, 3, "moderately steep")


@pytest.mark.xfail(
    strict=True,
    reason="flat modes: tail 3 predicted at 73 deg / 0.87 against 80 deg / 0.62; "
    "tail 4 none (TM-4009: C_Y and C_n of flat spins are the weak part)",
)
@pytest.mark.parametrize("tail", [3, 4])
def test_pro_spin_flat_modes(pro_modes, tail):
    assert _match_pro(pro_modes, tail, "flat")
