"""Flaps as a control (positive trailing edge down) with CLdf, CDdf, Cmdf: the coefficients
against the derivative model's closed form, the forces of the compiled engine, the trim with
the flap held, and the checks of the file."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import flightdyn as fd
from flightdyn.aero.base import FlowState
from flightdyn.analysis.trim import trim
from flightdyn.dynamics import evaluate, initial_state
from flightdyn.engine.api import aero_coefficients
from flightdyn.errors import InputError

CLDF, CDDF, CMDF = 0.9, 0.12, -0.25  # per rad of flap
DF = np.radians(20.0)


def _flap_file(tmp_path, extra: str = "", stall: bool = False):
    from flightdyn.examples import resolve

    src = resolve("navion-textbook", kind="aircraft file").read_text()
    if not stall:  # no stall blend: the linear model holds exactly
        src = "\n".join(line for line in src.splitlines() if not line.strip().startswith("CLmax:")) + "\n"
    src = src.replace("  CLde:", f"  CLdf: {CLDF}\n  CDdf: {CDDF}\n  Cmdf: {CMDF}\n{extra}  CLde:", 1)
    src = src.replace(
        "controls:\n", "controls:\n  flap: {min: 0 deg, max: 40 deg, description: trailing edge down}\n", 1
    )
    f = tmp_path / "flapped.yaml"
    f.write_text(src)
    return f


@pytest.fixture(scope="module")
def flapped(tmp_path_factory):
    return fd.load_aircraft(_flap_file(tmp_path_factory.mktemp("flap")))


def test_flap_coefficients_are_the_derivative_closed_form(flapped):
    d = flapped.aero.d
    assert d.controls["flap"] == {"CL": CLDF, "CD": CDDF, "Cm": CMDF}
    a = np.radians(np.array([-2.0, 0.0, 3.0, 8.0]))
    flow = FlowState(V=np.full_like(a, 50.0), alpha=a, beta=np.zeros_like(a))
    names = tuple(flapped.controls)
    up = aero_coefficients(flapped.aero, flow, {"flap": 0.0}, names)
    down = aero_coefficients(flapped.aero, flow, {"flap": DF}, names)
    CL0, CD0 = up[1]
    CL1, CD1 = down[1]
    np.testing.assert_allclose(CL1 - CL0, CLDF * DF, rtol=0, atol=1e-14)  # delta CL = CLdf df
    CL_att = d.CL0 + d.CLa * a
    np.testing.assert_allclose(CD1 - CD0, CDDF * DF + d.k * ((CL_att + CLDF * DF) ** 2 - CL_att**2), atol=1e-14)
    np.testing.assert_allclose(np.asarray(down[0].Cm) - np.asarray(up[0].Cm), CMDF * DF, atol=1e-14)


def test_the_compiled_engine_feels_the_flap(flapped):
    """Body-axis aerodynamic force and pitching moment change by qS (dCL sin a - dCD cos a,
    -dCL cos a - dCD sin a) and qSc (Cmdf df + Cmad d(alpha_dot) c/2V) at an unchanged state (the
    flap's lift changes w_dot, so the alpha-dot the engine solves; CLad is zero here)."""
    V, a = 50.0, np.radians(4.0)
    x = initial_state(altitude=500.0, u=V * np.cos(a), w=V * np.sin(a), theta=a)
    base = {"elevator": -0.02, "throttle": 0.5}
    e0 = evaluate(0.0, x, {**base, "flap": 0.0}, flapped)
    e1 = evaluate(0.0, x, {**base, "flap": DF}, flapped)
    d = flapped.aero.d
    qS = 0.5 * float(e0.rho) * V * V * flapped.reference.area
    CL_att = d.CL0 + d.CLa * a + d.controls["elevator"]["CL"] * base["elevator"]
    dCL = CLDF * DF
    dCD = CDDF * DF + d.k * ((CL_att + dCL) ** 2 - CL_att**2)
    dF = np.asarray(e1.aero_force) - np.asarray(e0.aero_force)
    np.testing.assert_allclose(
        dF,
        qS * np.array([dCL * np.sin(a) - dCD * np.cos(a), 0.0, -dCL * np.cos(a) - dCD * np.sin(a)]),
        rtol=1e-12,
        atol=1e-9,
    )
    assert d.CLad == 0.0 and np.allclose(flapped.reference.point, flapped.mass.state(0.0).cg)
    dM = np.asarray(e1.aero_moment) - np.asarray(e0.aero_moment)
    c = flapped.reference.chord
    dad = float(e1.alpha_dot - e0.alpha_dot)
    assert abs(dad) > 0.01
    assert dM[1] == pytest.approx(qS * c * (CMDF * DF + d.Cmad * dad * c / (2 * V)), rel=1e-12)
    from flightdyn.dynamics import packed_for

    assert packed_for(flapped, fd.dynamics.Environment()) is not None  # compiled


def test_trim_with_the_flap_held(flapped):
    """The trimmed lift and pitching moment are the derivative model's, flap term included
    (reference point at the cg, thrust through it: Cm = 0); the flap's lift lowers the trim
    angle of attack."""
    V, h = 45.0, 300.0
    clean = trim(flapped, V, h)
    down = trim(flapped, V, h, controls={"flap": DF})
    d = flapped.aero.d
    qS = 0.5 * float(fd.atmosphere.density(h)) * V * V * flapped.reference.area
    de = down.controls["elevator"]
    CL = d.CL0 + d.CLa * down.alpha + d.controls["elevator"]["CL"] * de + CLDF * DF
    assert down.lift / qS == pytest.approx(CL, rel=1e-9)
    Cm = d.Cm0 + d.Cma * down.alpha + d.controls["elevator"]["Cm"] * de + CMDF * DF
    assert Cm == pytest.approx(0.0, abs=1e-9)
    assert down.controls["flap"] == DF and clean.controls["flap"] == 0.0
    assert down.alpha < clean.alpha - 0.5 * CLDF * DF / d.CLa
    # simulate holds the flap in its trim: the flight stays steady
    r = fd.simulate(flapped, duration=2.0, trim={"speed": V, "altitude": h}, controls={"flap": DF})
    assert r.initial_controls["flap"] == DF
    assert np.ptp(r.history["alpha"]) < 1e-7 and np.ptp(r.history["V"]) < 1e-6


def test_a_flap_step_pitches_the_airplane_on_the_compiled_engine(flapped):
    from flightdyn.inputs import Step

    r = fd.simulate(
        flapped, duration=3.0, trim={"speed": 45.0, "altitude": 300.0}, inputs={"flap": Step(start=1.0, amplitude=DF)}
    )
    assert r.compiled
    h = r.history
    i = int(np.searchsorted(h.t, 1.0 - 1e-9))  # t = 1 s: the flap is down, the state still the trim's
    assert h["flap"][i] == DF and h["flap"][i - 1] == 0.0
    W = flapped.mass.state(0.0).mass * 9.80665
    jump = h["qbar"][i] * flapped.reference.area * CLDF * DF / W  # the flap's lift, qS CLdf df / W
    assert h["nz"][i] - h["nz"][i - 1] == pytest.approx(jump, rel=0.02)
    assert np.min(h["q"][i:]) < -0.05  # Cmdf < 0: the flap pitches the nose down


def test_flap_checks(tmp_path, flapped):
    with pytest.raises(InputError, match="within the limits of flap"):
        trim(flapped, 45.0, 300.0, controls={"flap": np.radians(50.0)})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        f = _flap_file(tmp_path)
        f.write_text(f.read_text().replace(f"CLdf: {CLDF}", "CLdf: -0.9"))
        fd.load_aircraft(f)
    assert any("CLdf" in str(w.message) and "trailing edge down" in str(w.message) for w in caught)
    f.write_text(_flap_file(tmp_path).read_text().replace(f"Cmdf: {CMDF}", f"Cm_delta_f: {CMDF}"))
    with pytest.raises(InputError, match="a flap derivative written 'Cmdf'"):
        fd.load_aircraft(f)
    assert "flap" not in fd.load_aircraft("navion-textbook").controls
