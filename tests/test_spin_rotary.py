"""The rotary-balance AeroModel (flightdyn.aero.rotary) and a spin flown in the 6-DOF engine."""

from __future__ import annotations

import numpy as np
import pytest

from flightdyn.aero.base import FlowState
from flightdyn.aero.spin import load_spin_airplane, spin_tables
from flightdyn.analysis.spin.entry import simulate_spin_entry
from flightdyn.analysis.spin.equilibrium import find_spin_modes, find_spin_modes_model
from flightdyn.analysis.spin.mass import mass_data
from flightdyn.io.files import load_aircraft

ZERO = {"elevator": 0.0, "aileron": 0.0, "rudder": 0.0}


@pytest.fixture(scope="module")
def ac():
    return load_aircraft("model-a")


def _spin_flow(alpha, omega, V=30.0, b=7.46, beta=0.0):
    Om = 2 * omega * V / b
    return FlowState(V=V, alpha=alpha, beta=beta, p=Om * np.cos(alpha), q=0.0, r=Om * np.sin(alpha))


def test_rotary_model_returns_the_strip_theory_on_its_grid(ac):
    ap = load_spin_airplane("model-a")
    a_deg = np.array([20.0, 30.0, 45.0, 60.0, 90.0])
    w = np.array([0.0, 0.3, 0.6, 0.9])
    t = spin_tables(ap, 4, alpha_deg=a_deg, omega=w, configs=("BWHV",)).configurations["BWHV"]
    A, Wg = np.meshgrid(np.radians(a_deg), w, indexing="ij")
    co = ac.aero.coefficients(_spin_flow(A, Wg), ZERO)
    assert np.allclose(co.CX, -t["CA"], atol=1e-12) and np.allclose(co.CZ, -t["CN"], atol=1e-12)
    for c in ("CY", "Cl", "Cm", "Cn"):
        assert np.allclose(getattr(co, c), t[c], atol=1e-12), c


def test_below_the_blend_it_is_the_static_model(ac):
    flow = FlowState(V=40.0, alpha=np.radians(3.0), beta=np.radians(4.0), p=0.2, q=0.1, r=-0.1)
    ctl = {"elevator": -0.05, "aileron": 0.02, "rudder": 0.03}
    a = ac.aero.coefficients(flow, ctl).as_array()
    b = ac.aero.static.coefficients(flow, ctl).as_array()
    assert np.allclose(a, b, atol=1e-14)


def test_zero_rate_rotary_equals_static_strip_theory(ac):
    """omega = 0 in the stalled range: the rotary table's static column (strip theory at rest)."""
    ap = load_spin_airplane("model-a")
    t = spin_tables(ap, 4, alpha_deg=[25.0, 50.0, 85.0], omega=[0.0], configs=("BWHV",)).configurations["BWHV"]
    co = ac.aero.coefficients(_spin_flow(np.radians(np.array([25.0, 50.0, 85.0])), 0.0), ZERO)
    assert np.allclose(co.CZ, -t["CN"][:, 0]) and np.allclose(co.Cm, t["Cm"][:, 0])
    assert np.allclose(co.Cn, 0.0, atol=1e-12) and np.allclose(co.Cl, 0.0, atol=1e-12)


@pytest.mark.parametrize("alpha_deg", [5.0, 15.0, 40.0, 70.0])
def test_left_spin_mirrors_right_spin_in_the_rotary_model(ac, alpha_deg):
    a = np.radians(alpha_deg)
    r = ac.aero.coefficients(
        _spin_flow(a, 0.4, beta=np.radians(3.0)), {"elevator": -0.1, "aileron": 0.05, "rudder": -0.2}
    )
    l = ac.aero.coefficients(
        _spin_flow(a, -0.4, beta=np.radians(-3.0)), {"elevator": -0.1, "aileron": -0.05, "rudder": 0.2}
    )
    for c in ("CX", "CZ", "Cm"):
        assert float(getattr(l, c)) == pytest.approx(float(getattr(r, c)), abs=1e-12)
    for c in ("CY", "Cl", "Cn"):
        assert float(getattr(l, c)) == pytest.approx(-float(getattr(r, c)), abs=1e-12)


def test_rotary_model_equilibria_match_the_strip_theory_ones():
    """Zero controls: the tabulated model finds the strip theory's stable tail-3 modes
    (bilinear table, 2.5 deg x 0.05 grid: within 1 deg and 0.01)."""
    md = mass_data(load_aircraft("model-a"))
    ref = [e for e in find_spin_modes(load_spin_airplane("model-a"), md, 3).equilibria if e.stable]
    got = [e for e in find_spin_modes_model(load_aircraft("model-a", tail=3).aero, md) if e.stable]
    for e in ref:
        assert any(abs(g.alpha_deg - e.alpha_deg) < 1.0 and abs(g.omega - e.omega) < 0.01 for g in got), e


def test_spin_entry_settles_on_the_predicted_equilibrium_and_recovers():
    """Tail 4, stick back and right rudder: the 6-DOF motion settles within 5 deg of alpha and
    0.05 of omega of the stable equilibrium the same model predicts with those controls, and
    opposite rudder with forward stick stops the rotation within 3 s."""
    r = simulate_spin_entry(load_aircraft("model-a", tail=4), duration=32.0, recovery_time=25.0, dt=0.02)
    assert r.settled, (r.window, r.nearest)
    assert abs(r.nearest["d_alpha_deg"]) <= 5.0 and abs(r.nearest["d_omega"]) <= 0.05
    assert r.window["omega_mean"] > 0.05  # a right spin
    assert r.recovered and r.recovery_time_s < 3.0


def test_the_developed_spin_is_the_steady_helical_spin_of_the_model():
    """Consistency of the 6-DOF engine and the helical-spin equations: the motion the simulator
    settles into (tail 4, pro-spin controls) is the steady helical solution of the same model
    (attitude, sideslip and radius included) to within 1.5 deg, 0.01 in omega and 3 % in speed."""
    r = simulate_spin_entry(load_aircraft("model-a", tail=4), duration=32.0, recovery_time=25.0, dt=0.02)
    h = r.helical
    assert h is not None
    assert abs(h["d_alpha_deg"]) < 1.5 and abs(h["d_omega"]) < 0.01 and abs(h["d_beta_deg"]) < 1.5
    assert abs(h["d_airspeed"]) < 0.03 * h["airspeed"]
