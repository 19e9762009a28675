"""Cross-checks of flightdyn's nonlinear 6-DOF engine against JSBSim (peer code).

The tumbling bodies are in ``tests/data/jsbsim/aircraft`` (written for these tests); the
navion-textbook airplane is flightdyn's JSBSim export (:mod:`flightdyn.io.jsbsim`, written
afresh for each test session), so these tests check the export too.  All of
them fly on a JSBSim planet made to look like flightdyn's flat, non-rotating earth: radius
1e9 m, no rotation, spherical point-mass gravity GM/r^2 with GM = g0 R^2.  What that leaves:
curvature 1e-9 rad per metre travelled and a gravity gradient of 2e-9 g per metre of height
(so g is 2e-6 below g0 at 1000 m), below anything asserted here.  With JSBSim's default WGS84 earth the body rates would
differ by the earth rate (7.29e-5 rad/s) and gravity by up to 0.5 % (see
docs/validation/jsbsim.md).

Tolerances are set from the measured, explained residuals (docs/validation/jsbsim.md has the
full tables), each with a margin of about 2-3; none is widened to make a test pass.
"""

from __future__ import annotations

import inspect
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

# exc_type=ImportError (pytest >= 8.2): a broken install (e.g. a missing shared library) skips too
_SKIP_ON = {"exc_type": ImportError} if "exc_type" in inspect.signature(pytest.importorskip).parameters else {}
jsbsim = pytest.importorskip(
    "jsbsim",
    reason="JSBSim's Python bindings (pip install jsbsim, the 'peers' extra) are needed for the JSBSim cross-check",
    **_SKIP_ON,
)

from conftest import bare_body  # noqa: E402
from flightdyn import atmosphere  # noqa: E402
from flightdyn.dynamics import initial_state  # noqa: E402
from flightdyn.frames import euler_to_dcm, quat_to_euler  # noqa: E402
from flightdyn.inputs import Table  # noqa: E402
from flightdyn.io.files import load_aircraft  # noqa: E402
from flightdyn.mass import ConstantMass, inertia_tensor  # noqa: E402
from flightdyn.simulation import simulate  # noqa: E402

ROOT = Path(__file__).parent / "data" / "jsbsim"
FT = 0.3048  # m
LB = 0.45359237  # kg (pound-mass)
SLUG = LB * atmosphere.G0 / FT  # kg, 14.5939...
SLUG_FT2 = SLUG * FT * FT  # kg m^2, 1.35582
AB4 = (5, 5, 5, 5)  # Adams-Bashforth 4 for all four JSBSim integrators
_INTEGRATORS = ("rate/rotational", "rate/translational", "position/rotational", "position/translational")


_EXPORTS: dict = {}


def exported(name: str = "navion-textbook", planet: str = "flat", model: str = "fd_navion_textbook") -> str:
    """The folder holding flightdyn's JSBSim export of a bundled aircraft (written once per
    session into a temporary folder)."""
    key = (name, planet, model)
    if key not in _EXPORTS:
        import tempfile

        from flightdyn.io.jsbsim import export_jsbsim

        folder = tempfile.mkdtemp(prefix="flightdyn-jsbsim-")
        info = export_jsbsim(load_aircraft(name), folder, name=model, planet=planet, speed=NAV_SPEED, altitude=NAV_ALT)
        _EXPORTS[key] = (folder, info)
    return _EXPORTS[key][0]


def new_fdm(model: str, dt: float, integrators=AB4):
    fdm = jsbsim.FGFDMExec(root_dir=str(ROOT))
    fdm.set_debug_level(0)
    if model == "fd_navion_textbook":  # flightdyn's export, not a file of tests/data
        fdm.set_aircraft_path(exported())
    assert fdm.load_model(model), f"JSBSim could not load {model}"
    fdm["simulation/gravity-model"] = 0  # spherical GM/r^2 (the model's <planet>), not WGS84+J2
    if integrators is not None:
        for name, code in zip(_INTEGRATORS, integrators):
            fdm[f"simulation/integrator/{name}"] = code
    fdm.set_dt(dt)
    return fdm


def set_ic(fdm, x) -> None:
    """JSBSim initial conditions from a flightdyn 13-state vector (attitude first, then the
    body velocity, so JSBSim keeps the body components as given)."""
    phi, theta, psi = (float(a) for a in quat_to_euler(x[9:13]))
    fdm["ic/lat-gc-deg"], fdm["ic/long-gc-deg"] = 0.0, 0.0
    fdm["ic/h-sl-ft"] = -x[2] / FT
    fdm["ic/phi-rad"], fdm["ic/theta-rad"], fdm["ic/psi-true-rad"] = phi, theta, psi
    fdm["ic/u-fps"], fdm["ic/v-fps"], fdm["ic/w-fps"] = (x[i] / FT for i in (3, 4, 5))
    fdm["ic/p-rad_sec"], fdm["ic/q-rad_sec"], fdm["ic/r-rad_sec"] = x[6], x[7], x[8]


def _value(el, tag: str, unit: str) -> float:
    e = el.find(tag)
    if e is None:
        return 0.0
    assert e.get("unit") == unit, f"{tag}: the test reads {unit} only (JSBSim's KG*M2 factor is 9e-5 off)"
    return float(e.text)


def body_mass_properties(model: str):
    """Mass [kg] and body-axis inertia tensor [kg m^2] about the CG, in flightdyn's convention,
    read from a JSBSim aircraft file.

    JSBSim takes the tensor in the *structural* frame (x aft, y right, z up); with
    negated_crossproduct_inertia="false", ixy = +integral(x y dm) etc. there.  Body axes flip
    x and z, so the body-axis products are Ixy = -ixy, Ixz = +ixz, Iyz = -iyz.  Point masses
    contribute m (|r|^2 1 - r r^T) about the CG, r in body axes = (-x, y, -z) structural.
    """
    root = ET.parse(ROOT / "aircraft" / model / f"{model}.xml").getroot()
    mb = root.find("mass_balance")
    assert mb.get("negated_crossproduct_inertia") == "false"
    ixx, iyy, izz, ixy, ixz, iyz = (_value(mb, t, "SLUG*FT2") for t in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"))
    I = inertia_tensor(ixx, iyy, izz, -ixy, ixz, -iyz) * SLUG_FT2
    cg0 = mb.find("location[@name='CG']")
    scale = {"IN": FT / 12.0, "FT": FT}[cg0.get("unit")]
    xs, ys, zs = (float(cg0.findtext(a)) for a in "xyz")
    masses, pos = [_value(mb, "emptywt", "LBS") * LB], [np.array([-xs, ys, -zs]) * scale]
    for pm in mb.findall("pointmass"):
        loc = pm.find("location")
        assert loc.get("unit") == "FT" and pm.find("weight").get("unit") == "LBS"
        xs, ys, zs = (float(loc.findtext(a)) for a in "xyz")
        masses.append(float(pm.findtext("weight")) * LB)
        pos.append(np.array([-xs, ys, -zs]) * FT)
    m = sum(masses)
    cg = sum(mi * ri for mi, ri in zip(masses, pos)) / m
    assert np.allclose(cg, 0.0, atol=1e-12), "the test bodies keep the CG at the origin"
    for mi, ri in zip(masses[1:], pos[1:]):
        r = ri - cg
        I = I + mi * (r @ r * np.eye(3) - np.outer(r, r))
    return m, I


# ---------------------------------------------------------------------------------------------
# (a) torque-free tumbling bodies with full, asymmetric inertia tensors
# ---------------------------------------------------------------------------------------------

TUMBLE_X0 = initial_state(altitude=10000.0, p=1.0, q=0.5, r=-0.3)
TUMBLE_T, TUMBLE_DT = 10.0, 0.001


def jsbsim_tumble(model: str):
    """Inertial body rates (velocities/pi-rad_sec...; with the planet at rest they equal the
    ECEF-relative velocities/p-rad_sec) and the local->body DCM from attitude/phi-rad... every step."""
    fdm = new_fdm(model, TUMBLE_DT)
    set_ic(fdm, TUMBLE_X0)
    fdm.run_ic()
    n = int(round(TUMBLE_T / TUMBLE_DT))
    pqr, euler = np.empty((n + 1, 3)), np.empty((n + 1, 3))
    for i in range(n + 1):
        if i:
            fdm.run()
        pqr[i] = fdm["velocities/pi-rad_sec"], fdm["velocities/qi-rad_sec"], fdm["velocities/ri-rad_sec"]
        euler[i] = fdm["attitude/phi-rad"], fdm["attitude/theta-rad"], fdm["attitude/psi-rad"]
    assert abs(fdm["simulation/sim-time-sec"] - TUMBLE_T) < 1e-9
    assert abs(fdm["velocities/p-rad_sec"] - pqr[-1, 0]) < 1e-12, "a planet at rest: inertial = ECEF rates"
    return pqr, euler_to_dcm(euler[:, 0], euler[:, 1], euler[:, 2])


def flightdyn_tumble(inertia: np.ndarray, mass: float):
    h = simulate(
        bare_body(ConstantMass(mass, [0.0, 0.0, 0.0], inertia)), x0=TUMBLE_X0, duration=TUMBLE_T, dt=TUMBLE_DT
    ).history
    pqr = np.column_stack([h.channels["p"], h.channels["q"], h.channels["r"]])
    return pqr, euler_to_dcm(h.channels["phi"], h.channels["theta"], h.channels["psi"])


# Integration residual, measured (docs/validation/jsbsim.md): JSBSim AB4 at 1 ms against RK4,
# max |d(p, q, r)| = 8.9e-8 (fd_tumbler) / 2.0e-8 (fd_pointmasses) rad/s and max |d C| = 1.6e-7,
# shrinking as dt^2 with JSBSim's step (3.6e-7 at 2 ms, 2.2e-8 at 0.5 ms; flightdyn's RK4 error
# is far below).  A wrong sign of any one product of inertia moves the rates by 0.18-0.57 rad/s
# (test_tumble_check_sees_a_product_sign_error).  Tolerance 1e-6 (rates, rad/s, and DCM
# entries): 6-11x the integration residual, 1e5 below a convention error.
RATE_TOL = 1e-6
DCM_TOL = 1e-6


@pytest.mark.parametrize("model", ["fd_tumbler", "fd_pointmasses"])
def test_torque_free_tumble_matches_jsbsim(model):
    m, I = body_mass_properties(model)
    assert abs(I[0, 1]) > 0 and abs(I[0, 2]) > 0 and abs(I[1, 2]) > 0, "a full tensor: every product non-zero"
    js_pqr, js_dcm = jsbsim_tumble(model)
    fd_pqr, fd_dcm = flightdyn_tumble(I, m)
    assert fd_pqr.shape == js_pqr.shape
    # the motion is a real tumble, not a spin about a principal axis
    assert np.ptp(js_pqr, axis=0).min() > 0.3
    err = np.abs(fd_pqr - js_pqr).max(axis=0)
    derr = np.abs(fd_dcm - js_dcm).max()
    print(f"\n{model}: max |d(p, q, r)| = {err} rad/s, max |d C| = {derr:.2e} (excursion {np.ptp(js_pqr, axis=0)})")
    assert np.all(err < RATE_TOL), f"{model}: max |d(p, q, r)| = {err} rad/s"
    assert derr < DCM_TOL, f"{model}: max |d C_local->body| = {derr}"


def test_tumble_check_sees_a_product_sign_error():
    """The comparison is sensitive: flightdyn with the sign of any one product of inertia
    flipped (Ixy or Iyz copied from the structural-frame file without the x/z flip, or Ixz
    flipped) misses JSBSim by 0.18-0.57 rad/s, against 9e-8 with the right mapping."""
    m, I = body_mass_properties("fd_tumbler")
    js_pqr, _ = jsbsim_tumble("fd_tumbler")
    for flip in ((0, 1), (0, 2), (1, 2)):
        J = I.copy()
        J[flip], J[flip[::-1]] = -I[flip], -I[flip]
        pqr, _ = flightdyn_tumble(J, m)
        miss = np.abs(pqr - js_pqr).max()
        print(f"\nI{flip} sign flipped: max |d(p, q, r)| = {miss:.3f} rad/s")
        assert miss > 0.05, f"flipping I{flip} went unnoticed"


# ---------------------------------------------------------------------------------------------
# (b) navion-textbook mirrored in JSBSim: coefficients, then elevator and lateral doublets
#     from a level trim
# ---------------------------------------------------------------------------------------------

NAV_SPEED, NAV_ALT, NAV_T = 53.64, 1000.0, 20.0  # 176 ft/s, m, s


def stall_centres(ac) -> tuple[float, float]:
    """The centres of flightdyn's logistic stall blend (where sigma = 1/2 on each side)."""
    from scipy.optimize import brentq

    f = lambda a: float(ac.aero.stall_blend(np.asarray(a))) - 0.5  # noqa: E731
    return brentq(f, 0.0, 1.5, xtol=1e-14), brentq(f, -1.5, 0.0, xtol=1e-14)


def load_navion_mirror(ac, dt: float, integrators=AB4):
    fdm = new_fdm("fd_navion_textbook", dt, integrators)
    # the export writes the blend centres flightdyn solved; an independent root-finding agrees
    pos, neg = stall_centres(ac)
    assert fdm["aero/fd/stall-centre-pos-rad"] == pytest.approx(pos, abs=1e-9)
    assert fdm["aero/fd/stall-centre-neg-rad"] == pytest.approx(neg, abs=1e-9)
    return fdm


def test_navion_mirror_coefficients():
    """The JSBSim functions give flightdyn's six body-axis coefficients, lateral terms and the
    stall blend included, at random states (alpha -10..35 deg, sideslip, rates, all three
    surfaces), each fed the same flow (JSBSim's V, alpha, beta, rates and alpha-dot).
    Both sides evaluate the same closed-form expressions: agreement to round-off (1e-12)."""
    from flightdyn.aero.base import FlowState

    ac = load_aircraft("navion-textbook")
    fdm = load_navion_mirror(ac, 0.01)
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(12):
        V = rng.uniform(30.0, 80.0)
        a, b = rng.uniform(np.radians(-10.0), np.radians(35.0)), rng.uniform(-0.2, 0.2)
        ctl = {
            "elevator": rng.uniform(-0.3, 0.2),
            "aileron": rng.uniform(-0.3, 0.3),
            "rudder": rng.uniform(-0.25, 0.25),
        }
        x = initial_state(
            altitude=1000.0,
            u=V * np.cos(a) * np.cos(b),
            v=V * np.sin(b),
            w=V * np.sin(a) * np.cos(b),
            p=rng.normal(0, 0.5),
            q=rng.normal(0, 0.3),
            r=rng.normal(0, 0.3),
            phi=rng.normal(0, 0.3),
            theta=rng.normal(0, 0.2),
            psi=rng.uniform(-3, 3),
        )
        set_ic(fdm, x)
        for name, val in ctl.items():
            fdm[f"fcs/fd/{name}-cmd-rad"] = val
        fdm["fcs/fd/throttle-cmd"] = 0.0
        fdm.run_ic()
        flow = FlowState(
            V=fdm["velocities/vt-fps"] * FT,
            alpha=fdm["aero/alpha-rad"],
            beta=fdm["aero/beta-rad"],
            p=fdm["velocities/p-aero-rad_sec"],
            q=fdm["velocities/q-aero-rad_sec"],
            r=fdm["velocities/r-aero-rad_sec"],
            alpha_dot=fdm["aero/alphadot-rad_sec"],
        )
        assert flow.V == pytest.approx(V, rel=1e-12) and flow.alpha == pytest.approx(a, abs=1e-12)
        assert flow.beta == pytest.approx(b, abs=1e-12) and flow.p == pytest.approx(x[6], abs=1e-12)
        fd = ac.aero.coefficients(flow, ctl).as_array()
        qS = fdm["aero/qbar-psf"] * 184.0
        js = np.array(
            [
                fdm["forces/fbx-aero-lbs"] / qS,
                fdm["forces/fby-aero-lbs"] / qS,
                fdm["forces/fbz-aero-lbs"] / qS,
                fdm["moments/l-aero-lbsft"] / (qS * 33.4),
                fdm["moments/m-aero-lbsft"] / (qS * 5.7),
                fdm["moments/n-aero-lbsft"] / (qS * 33.4),
            ]
        )
        worst = max(worst, np.abs(js - fd).max())
        assert np.abs(js - fd).max() < 1e-12, (np.degrees(a), js, fd)
    print(f"\nmax |d(CX, CY, CZ, Cl, Cm, Cn)| over 12 random states: {worst:.2e}")


DE = np.radians(2.0)
# a doublet with 0.1 s ramps (an actuator-shaped doublet): both integrators then see a
# continuous input, so the comparison does not depend on where a step edge falls in a step
DOUBLET = Table((1.0, 1.1, 2.0, 2.2, 3.0, 3.1), (0.0, DE, DE, -DE, -DE, 0.0))


DA, DR = np.radians(3.0), np.radians(2.0)
# lateral-directional case: an aileron doublet followed by a rudder doublet (same ramps)
AILERON_DOUBLET = Table((1.0, 1.1, 2.0, 2.2, 3.0, 3.1), (0.0, DA, DA, -DA, -DA, 0.0))
RUDDER_DOUBLET = Table((5.0, 5.1, 6.0, 6.2, 7.0, 7.1), (0.0, DR, DR, -DR, -DR, 0.0))
CASES = {"elevator": {"elevator": DOUBLET}, "lateral": {"aileron": AILERON_DOUBLET, "rudder": RUDDER_DOUBLET}}


@pytest.fixture(scope="module")
def navion_flightdyn():
    """flightdyn runs (RK4, dt 0.01) of both cases from the level trim at 176 ft/s, 1000 m."""
    ac = load_aircraft("navion-textbook")
    runs = {}
    for case, inputs in CASES.items():
        res = simulate(ac, duration=NAV_T, dt=0.01, trim={"speed": NAV_SPEED, "altitude": NAV_ALT}, inputs=inputs)
        assert res.stop_reason == "duration"
        runs[case] = res
    return ac, runs


def jsbsim_density(fdm) -> float:
    return fdm["atmosphere/rho-slugs_ft3"] * SLUG / FT**3


def jsbsim_navion(ac, res, inputs, dt: float, integrators=AB4, match_density: bool = True):
    """Fly fd_navion_textbook from flightdyn's initial state and trim controls with the same
    input signals (added to the trim values, as flightdyn does).  JSBSim runs Propagate first
    in each frame, then computes the forces at the new time: the inputs for the frame ending
    at t(n+1) are therefore set to their values at t(n+1).  Returns the channels (SI, rad)."""
    h, c = res.history, res.initial_controls
    x0 = initial_state(
        **{
            k: h.channels[k][0]
            for k in ("north", "east", "altitude", "u", "v", "w", "p", "q", "r", "phi", "theta", "psi")
        }
    )
    fdm = load_navion_mirror(ac, dt, integrators)
    set_ic(fdm, x0)
    fdm["fcs/fd/throttle-cmd"] = c["throttle"]  # the export: constant thrust, 800 lbf x throttle
    for name in ("elevator", "aileron", "rudder"):
        fdm[f"fcs/fd/{name}-cmd-rad"] = c.get(name, 0.0)
    fdm.run_ic()
    offset = jsbsim_density(fdm) / float(atmosphere.density(NAV_ALT)) - 1.0
    if match_density:
        # remove the known atmosphere offset (test_atmosphere_offset) by scaling JSBSim's
        # sea-level pressure: density is proportional to it at a given temperature profile
        fdm["atmosphere/P-sl-psf"] = fdm["atmosphere/P-sl-psf"] / (1.0 + offset)
        fdm.run_ic()
    n = int(round(NAV_T / dt))
    out = np.empty((n + 1, 9))
    for i in range(n + 1):
        if i:
            for name, sig in inputs.items():
                fdm[f"fcs/fd/{name}-cmd-rad"] = c.get(name, 0.0) + sig(i * dt)
            fdm.run()
        u, v, w = fdm["velocities/u-fps"], fdm["velocities/v-fps"], fdm["velocities/w-fps"]
        V = np.sqrt(u * u + v * v + w * w)
        out[i] = (
            np.arctan2(w, u),
            np.arcsin(v / V),
            fdm["velocities/p-rad_sec"],
            fdm["velocities/q-rad_sec"],
            fdm["velocities/r-rad_sec"],
            fdm["attitude/phi-rad"],
            fdm["attitude/theta-rad"],
            V * FT,
            fdm["position/h-sl-ft"] * FT,
        )
    assert abs(fdm["simulation/sim-time-sec"] - NAV_T) < 1e-6
    return dict(zip(("alpha", "beta", "p", "q", "r", "phi", "theta", "V", "altitude"), out.T)), offset


def compare(ac, res, inputs, channels, dt_js):
    """Max |flightdyn - JSBSim| per channel on flightdyn's 0.01 s grid, and the excursions."""
    js, _ = jsbsim_navion(ac, res, inputs, dt_js)
    k = int(round(0.01 / dt_js))
    fd = res.history.channels
    err = {c: float(np.abs(js[c][::k] - fd[c]).max()) for c in channels}
    return err, {c: float(np.ptp(fd[c])) for c in channels}


NAV_CHANNELS = ("alpha", "q", "theta", "V", "altitude")

# Residuals measured with the density offset removed (docs/validation/jsbsim.md), JSBSim AB4:
#                       alpha [rad]  q [rad/s]  theta [rad]  V [m/s]   altitude [m]
#   JSBSim dt 0.01       1.5e-4      7.3e-4     2.0e-4       6.2e-4    2.4e-3   (flightdyn RK4 dt 0.01)
#   JSBSim dt 0.005      7.4e-5      3.1e-4     1.0e-4       3.2e-4    1.2e-3
#   doublet excursion    6.8e-2      1.9e-1     8.5e-2       1.1       5.7
# The residual halves with JSBSim's step: it is JSBSim's alpha-dot, which FGAuxiliary computes
# from the previous frame's accelerations (one step late); with Cmad = 0 in both models alpha
# agrees to 1e-6 rad.  Tolerances at dt = 0.005: about 2.5x the measured residual.
NAV_TOL = {"alpha": 2e-4, "q": 8e-4, "theta": 2.5e-4, "V": 1e-3, "altitude": 4e-3}

# Lateral case (aileron doublet 3 deg at 1-3 s, rudder doublet 2 deg at 5-7 s), JSBSim AB4:
#                       beta [rad]   p [rad/s]  r [rad/s]   phi [rad]
#   JSBSim dt 0.01       4.8e-6      6.7e-4     7.6e-5      2.6e-5
#   JSBSim dt 0.005      7.7e-7      1.3e-4     1.4e-5      3.0e-6
#   excursion            1.3e-1      3.7e-1     2.7e-1      2.0e-1
# No alpha-dot in the lateral equations: the residual is JSBSim's multistep integration
# error, shrinking 4-8x per halving of its step (p, the fast roll mode, the largest).
# Tolerances at dt = 0.005: about 3x the measured residual.
LAT_CHANNELS = ("beta", "p", "r", "phi")
LAT_TOL = {"beta": 3e-6, "p": 4e-4, "r": 5e-5, "phi": 1e-5}


def test_atmosphere_offset():
    """JSBSim's standard atmosphere is 8e-6 denser at sea level (its own constants) and 2.3e-5
    at 1000 m: it converts geometric to geopotential altitude with a fixed earth radius
    (h_gp = h R/(R + h), 0.16 m at 1000 m), flightdyn takes altitude as geopotential."""
    fdm = new_fdm("fd_navion_textbook", 0.01)
    for h, lo, hi in ((0.0, 5e-6, 1.2e-5), (1000.0, 1.8e-5, 3e-5)):
        fdm["ic/h-sl-ft"] = h / FT
        fdm.run_ic()
        off = jsbsim_density(fdm) / float(atmosphere.density(h)) - 1.0
        print(f"\ndensity offset JSBSim/flightdyn - 1 at {h:g} m: {off:.3g}")
        assert lo < off < hi, f"density offset at {h} m: {off:.3g}"


def _check_case(navion_flightdyn, case, channels, tol, converging):
    ac, runs = navion_flightdyn
    res = runs[case]
    errs = {}
    for dt in (0.01, 0.005):
        errs[dt], excursion = compare(ac, res, CASES[case], channels, dt)
        print(f"\nnavion {case}, JSBSim dt {dt}: " + ", ".join(f"{k} {v:.2e}" for k, v in errs[dt].items()))
    print("excursion: " + ", ".join(f"{k} {v:.3g}" for k, v in excursion.items()))
    e = errs[0.005]
    bad = {k: f"{e[k]:.3g} > {tol[k]:g}" for k in channels if not e[k] < tol[k]}
    assert not bad, f"navion {case}, JSBSim dt 0.005: {bad}"
    # the residual is JSBSim's step-size error (first order: the one-step-late alpha-dot):
    # halving JSBSim's step must shrink it by about 2 in the channels it dominates
    for name in converging:
        assert errs[0.005][name] < 0.65 * errs[0.01][name], f"{name}: {errs[0.005][name]:.3g} vs {errs[0.01][name]:.3g}"
    return excursion


def test_navion_elevator_doublet_matches_jsbsim(navion_flightdyn):
    excursion = _check_case(navion_flightdyn, "elevator", NAV_CHANNELS, NAV_TOL, NAV_CHANNELS)
    assert excursion["alpha"] > np.radians(3.0) and excursion["q"] > 0.15  # a real short-period response


def test_navion_lateral_doublets_match_jsbsim(navion_flightdyn):
    excursion = _check_case(navion_flightdyn, "lateral", LAT_CHANNELS, LAT_TOL, LAT_CHANNELS)
    assert excursion["phi"] > np.radians(5.0) and excursion["beta"] > np.radians(1.0)
