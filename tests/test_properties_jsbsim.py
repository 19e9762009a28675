"""flightdyn's JSBSim export (:mod:`flightdyn.io.jsbsim`) of random aircraft
(tests/strategies.py: both axis systems, stall, alpha-dot, an offset moment reference
point, asymmetric coupling derivatives, every engine kind, full inertia tensors), read
back by JSBSim itself at random states, controls and throttle settings on its flat planet
(tests/test_jsbsim_export.py and test_jsbsim_crosscheck.py fly the Navions):

* JSBSim's aerodynamic forces and moments about the centre of mass are flightdyn's
  coefficients at JSBSim's own flow (airspeed, angles, rates, alpha-dot, dynamic
  pressure), moved from the moment reference point to the centre of mass here;
* each engine's thrust is flightdyn's at JSBSim's density and axial speed, and their
  moments about the centre of mass are r x T;
* JSBSim's angular acceleration is Euler's, I omega_dot = M - omega x I omega, with
  flightdyn's inertia tensor: the exported mass balance is the same body.

Both sides evaluate the same closed forms in double precision: agreement to round-off.
A few examples only: each loads a JSBSim model.
"""

from __future__ import annotations

import inspect
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

_SKIP_ON = {"exc_type": ImportError} if "exc_type" in inspect.signature(pytest.importorskip).parameters else {}
jsbsim = pytest.importorskip(
    "jsbsim",
    reason="JSBSim's Python bindings (pip install jsbsim, the test extra) are needed for the export's cross-check",
    **_SKIP_ON,
)

import strategies as fst  # noqa: E402
from flightdyn.aero.base import FlowState  # noqa: E402
from flightdyn.io.jsbsim import export_jsbsim  # noqa: E402

FT, LBF = 0.3048, 4.4482216152605
SLUG_FT3 = LBF / FT**4  # kg/m^3 per slug/ft^3 (a slug is 1 lbf s^2/ft)
SETTINGS = settings(
    max_examples=20,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


def _euler(quat):
    C = fst.earth_to_body(quat)
    return math.atan2(C[1, 2], C[2, 2]), -math.asin(max(-1.0, min(1.0, C[0, 2]))), math.atan2(C[0, 1], C[0, 0])


def _load(info, folder, x, controls, ac):
    fdm = jsbsim.FGFDMExec(root_dir=str(folder))
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(str(folder))
    assert fdm.load_model(info["name"]), info
    fdm["simulation/gravity-model"] = 0
    phi, theta, psi = _euler(x[9:13])
    fdm["ic/lat-gc-deg"], fdm["ic/long-gc-deg"] = 0.0, 0.0
    fdm["ic/h-sl-ft"] = -x[2] / FT
    fdm["ic/phi-rad"], fdm["ic/theta-rad"], fdm["ic/psi-true-rad"] = phi, theta, psi
    fdm["ic/u-fps"], fdm["ic/v-fps"], fdm["ic/w-fps"] = (x[i] / FT for i in (3, 4, 5))
    fdm["ic/p-rad_sec"], fdm["ic/q-rad_sec"], fdm["ic/r-rad_sec"] = x[6], x[7], x[8]
    for name, value in controls.items():
        unit = ac.controls[name].unit
        fdm[f"fcs/fd/{name}-cmd" + ("" if unit == "1" else "-rad")] = value
    fdm.run_ic()
    return fdm


def _vec(fdm, names, factor):
    return np.array([fdm[n] for n in names]) * factor


@SETTINGS
@given(data=st.data())
def test_random_aircraft_in_jsbsim_has_flightdyns_forces_and_inertia(data, tmp_path_factory):
    ac = data.draw(
        fst.aircraft(
            mass="constant", propulsion=data.draw(st.sampled_from(("none", "constant", "momentum", "twin", "mixed")))
        )
    )
    x = data.draw(fst.flight_states(ac, max_altitude=5000.0))
    controls = data.draw(fst.control_values(ac))
    folder = tmp_path_factory.mktemp("jsbsim")
    start = type("Start", (), {"state": x, "controls": controls})()
    info = export_jsbsim(ac, folder, trim_result=start, planet="flat")
    fdm = _load(info, folder, x, controls, ac)
    for name, value in controls.items():
        unit = ac.controls[name].unit
        assert fdm[f"fcs/fd/{name}" + ("" if unit == "1" else "-rad")] == pytest.approx(value, abs=1e-15)

    # the flow JSBSim sees is the state's
    V = fdm["velocities/vt-fps"] * FT
    alpha, beta = fdm["aero/alpha-rad"], fdm["aero/beta-rad"]
    assert V == pytest.approx(np.linalg.norm(x[3:6]), rel=1e-12)
    assert alpha == pytest.approx(math.atan2(x[5], x[3]), abs=1e-12)
    qbar = fdm["aero/qbar-psf"] * LBF / FT**2
    rho = fdm["atmosphere/rho-slugs_ft3"] * SLUG_FT3
    assert qbar == pytest.approx(0.5 * rho * V * V, rel=1e-12)

    # aerodynamics: flightdyn's coefficients at JSBSim's flow, moved to the centre of mass
    flow = FlowState(
        V=V,
        alpha=alpha,
        beta=beta,
        p=fdm["velocities/p-aero-rad_sec"],
        q=fdm["velocities/q-aero-rad_sec"],
        r=fdm["velocities/r-aero-rad_sec"],
        alpha_dot=fdm["aero/alphadot-rad_sec"],
        rho=rho,
    )
    C = ac.aero.coefficients(flow, controls).as_array()
    ref = ac.reference
    ms = ac.mass.state(0.0)
    F_aero = qbar * ref.area * C[:3]
    M_ref = qbar * ref.area * C[3:] * np.array([ref.span, ref.chord, ref.span])
    M_aero = M_ref + np.cross(np.asarray(ref.point) - ms.cg, F_aero)
    F_js = _vec(fdm, ("forces/fbx-aero-lbs", "forces/fby-aero-lbs", "forces/fbz-aero-lbs"), LBF)
    M_js = _vec(fdm, ("moments/l-aero-lbsft", "moments/m-aero-lbsft", "moments/n-aero-lbsft"), LBF * FT)
    fscale = qbar * ref.area
    np.testing.assert_allclose(F_js, F_aero, rtol=0, atol=1e-11 * fscale * max(1.0, np.abs(C[:3]).max()))
    np.testing.assert_allclose(M_js, M_aero, rtol=0, atol=1e-11 * fscale * ref.span * max(1.0, np.abs(C).max()))

    # engines: thrust at JSBSim's density and axial speed, moments about the centre of mass
    v_air = x[3:6]
    M_ext = np.zeros(3)
    for k, e in enumerate(ac.propulsion):
        d = np.asarray(e.direction, float)
        T = float(e.thrust(float(d @ v_air), rho, controls["throttle"]))
        assert fdm[f"propulsion/fd/thrust-{k + 1}-lbf"] * LBF == pytest.approx(T, rel=1e-9, abs=1e-9 * ms.mass)
        M_ext += np.cross(np.asarray(e.position, float) - ms.cg, T * d)
    M_ext_js = _vec(fdm, ("moments/l-external-lbsft", "moments/m-external-lbsft", "moments/n-external-lbsft"), LBF * FT)
    np.testing.assert_allclose(M_ext_js, M_ext, rtol=0, atol=1e-9 * max(1.0, np.abs(M_ext).max()))

    # the mass balance: JSBSim's angular acceleration from its moments is Euler's with flightdyn's I
    I = ms.inertia
    w = _vec(fdm, ("velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec"), 1.0)
    np.testing.assert_allclose(w, x[6:9], rtol=0, atol=1e-12 * max(1.0, np.abs(x[6:9]).max()))
    M_total = _vec(fdm, ("moments/l-total-lbsft", "moments/m-total-lbsft", "moments/n-total-lbsft"), LBF * FT)
    np.testing.assert_allclose(M_total, M_aero + M_ext, rtol=0, atol=1e-9 * max(1.0, np.abs(M_aero + M_ext).max()))
    w_dot = np.linalg.solve(I, M_total - np.cross(w, I @ w))
    w_dot_js = _vec(
        fdm, ("accelerations/pdot-rad_sec2", "accelerations/qdot-rad_sec2", "accelerations/rdot-rad_sec2"), 1.0
    )
    np.testing.assert_allclose(w_dot_js, w_dot, rtol=0, atol=1e-9 * max(1.0, np.abs(w_dot).max()))
    # the mass goes through the file as a weight in pounds: JSBSim divides it by its own
    # 32.174049 ft/s^2, where g0 is 32.17404855643 ft/s^2: 1.4e-8 lighter than flightdyn's
    assert fdm["inertia/mass-slugs"] * LBF / FT == pytest.approx(ms.mass * (9.80665 / FT) / 32.174049, rel=1e-12)
