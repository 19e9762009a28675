"""Mass properties as a function of the configuration (moving point masses) and the
inertia-rate term they feed: closed forms, finite differences, conservation."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from flightdyn.configuration import ConfigSchedule, ConfigSpec
from flightdyn.mass import ConfigurationMass, JointRotation, PointMass, inertia_tensor

NAMES = ("mu1", "mu2", "mu3", "mu4")


def wing_mav(cg_moves=False):
    """A four-joint wing: on each side an inboard and an outboard section, sweeping about
    vertical (z) axes at the shoulder and the elbow (positive mu sweeps back)."""
    sh_r, sh_l = (0.0, 0.03, 0.0), (0.0, -0.03, 0.0)
    el_r, el_l = (0.0, 0.20, 0.0), (0.0, -0.20, 0.0)
    z = (0.0, 0.0, 1.0)
    I_in = inertia_tensor(2e-4, 1e-5, 2.1e-4, Ixy=3e-6)
    I_in_left = inertia_tensor(2e-4, 1e-5, 2.1e-4, Ixy=-3e-6)  # the mirror image
    I_out = inertia_tensor(3e-4, 2e-5, 3.2e-4, Ixz=4e-6)
    masses = (
        PointMass(0.05, (0.01, 0.12, 0.0), I_in, (JointRotation(sh_r, z, "mu1", -1.0),)),
        PointMass(
            0.04,
            (0.015, 0.32, -0.005),
            I_out,
            (JointRotation(el_r, z, "mu2", -1.0), JointRotation(sh_r, z, "mu1", -1.0)),
        ),
        PointMass(0.05, (0.01, -0.12, 0.0), I_in_left, (JointRotation(sh_l, z, "mu3", 1.0),)),
        PointMass(
            0.04,
            (0.015, -0.32, -0.005),
            I_out,
            (JointRotation(el_l, z, "mu4", 1.0), JointRotation(sh_l, z, "mu3", 1.0)),
        ),
    )
    return ConfigurationMass(
        0.4, (-0.02, 0.0, 0.01), inertia_tensor(4e-3, 6e-3, 9e-3, Ixz=2e-4), masses, NAMES, cg_moves=cg_moves
    )


def reference_state(model, mu):
    """Independent evaluation with scipy rotations: positions, cg, inertia about the cg."""
    cfg = dict(zip(NAMES, mu))
    pts = [(model.fixed_mass, model.fixed_cg, model.fixed_inertia)]
    for pm in model.masses:
        x = np.asarray(pm.position, float)
        Q = np.eye(3)
        for j in pm.chain:
            R = Rotation.from_rotvec(np.asarray(j.axis) * j.gain * cfg[j.variable]).as_matrix()
            x = np.asarray(j.pivot) + R @ (x - np.asarray(j.pivot))
            Q = R @ Q
        pts.append((pm.mass, x, Q @ np.asarray(pm.inertia) @ Q.T))
    M = sum(p[0] for p in pts)
    cg = sum(p[0] * p[1] for p in pts) / M
    return M, cg, pts


def inertia_about(pts, o):
    I = np.zeros((3, 3))
    for m, x, J in pts:
        d = x - o
        I += J + m * (d @ d * np.eye(3) - np.outer(d, d))
    return I


@pytest.mark.parametrize("cg_moves", [False, True])
def test_inertia_matches_independent_sum(cg_moves):
    model = wing_mav(cg_moves)
    _, cg0, _ = reference_state(model, np.zeros(4))
    rng = np.random.default_rng(2)
    for _ in range(20):
        mu = rng.uniform(-0.5, 0.5, 4)
        M, cg, pts = reference_state(model, mu)
        st = model.state(0.0, dict(zip(NAMES, mu)))
        o = cg if cg_moves else cg0
        assert st.mass == pytest.approx(M, rel=1e-15)
        np.testing.assert_allclose(st.cg, o, atol=1e-15)
        np.testing.assert_allclose(st.inertia, inertia_about(pts, o), rtol=1e-13, atol=1e-17)
        np.testing.assert_allclose(st.inertia_inv @ st.inertia, np.eye(3), atol=1e-11)


@pytest.mark.parametrize("cg_moves", [False, True])
def test_inertia_rate_is_dI_dmu_times_mu_dot(cg_moves):
    """I_dot = dI/dmu mu_dot (Grant's thesis eqs. 2-35 to 2-41), against a central difference."""
    model = wing_mav(cg_moves)
    rng = np.random.default_rng(5)
    for _ in range(10):
        mu = rng.uniform(-0.5, 0.5, 4)
        mud = rng.uniform(-2.0, 2.0, 4)
        st = model.state(0.0, dict(zip(NAMES, mu)), dict(zip(NAMES, mud)))
        h = 1e-6
        Ip = model.state(0.0, dict(zip(NAMES, mu + h * mud))).inertia
        Im = model.state(0.0, dict(zip(NAMES, mu - h * mud))).inertia
        np.testing.assert_allclose(st.inertia_rate, (Ip - Im) / (2 * h), rtol=1e-6, atol=1e-12)


def test_symmetric_sweep_keeps_the_plane_of_symmetry():
    """Equal sweep on both sides: Ixy = Iyz = 0 and the cg stays on the centreline."""
    model = wing_mav(cg_moves=True)
    st = model.state(0.0, {"mu1": 0.3, "mu2": -0.2, "mu3": 0.3, "mu4": -0.2})
    assert abs(st.cg[1]) < 1e-17
    assert abs(st.inertia[0, 1]) < 1e-18 and abs(st.inertia[1, 2]) < 1e-18
    # asymmetric sweep couples roll and pitch: a product of inertia appears
    st = model.state(0.0, {"mu1": 0.3, "mu2": 0.0, "mu3": -0.3, "mu4": 0.0})
    assert abs(st.inertia[0, 1]) > 1e-6


def test_morphing_body_conserves_inertial_angular_momentum():
    """No forces, the wings sweeping on a smooth schedule: I w_dot + I_dot w + w x I w = 0,
    so R(t) I(mu(t)) w(t) is constant in inertial axes (compiled engine)."""
    from flightdyn.aero.base import Reference
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
    from flightdyn.aircraft import Aircraft
    from flightdyn.dynamics import Environment, initial_state
    from flightdyn.frames import euler_to_quat, quat_to_dcm
    from flightdyn.simulation import StopCriteria, simulate

    ref = Reference(0.2, 0.8, 0.25)
    specs = {n: ConfigSpec(n, -0.6, 0.6) for n in NAMES}
    model = wing_mav()
    ac = Aircraft("morphing body", ref, model, DerivativeModel(StabilityDerivatives(), ref), configuration=specs)
    sched = ConfigSchedule.linear(
        NAMES,
        [0.0, 1.0, 2.5, 4.0],
        [[0, 0, 0, 0], [0.5, -0.3, 0.2, 0.4], [-0.4, 0.2, 0.5, -0.5], [0, 0, 0, 0]],
        smooth=True,
    )
    x0 = initial_state(altitude=1000.0, p=3.0, q=-1.5, r=2.0)
    res = simulate(
        ac,
        x0=x0,
        duration=4.0,
        dt=0.0005,
        env=Environment(gravity=0.0),
        config=sched,
        stop=StopCriteria(altitude_min=-1e9, speed_max=1e9, rate_max=1e9),
    )
    assert res.compiled
    h = res.history
    cfg, _ = sched.sample(h.t)
    H = []
    for i in range(len(h.t)):
        R = quat_to_dcm(euler_to_quat(h["phi"][i], h["theta"][i], h["psi"][i])).T
        I = model.state(h.t[i], dict(zip(NAMES, cfg[i]))).inertia
        H.append(R @ I @ np.array([h["p"][i], h["q"][i], h["r"][i]]))
    H = np.array(H)
    drift = np.max(np.linalg.norm(H - H[0], axis=1)) / np.linalg.norm(H[0])
    assert drift < 1e-9, drift
    # the body rates really respond to the moving masses
    assert np.ptp(h["p"]) > 0.05


def test_linearised_morphing_rate_input_carries_the_inertia_rate_term():
    """Seed-document linearisation with the configuration rate as an input (Grant's thesis,
    eqs. 2-62 to 2-64): its B column in the p, q, r rows is -I^-1 (dI/dmu) omega0."""
    from flightdyn.aero.base import Reference
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
    from flightdyn.aircraft import Aircraft, ControlSpec
    from flightdyn.analysis.linearize import linearize
    from flightdyn.dynamics import initial_state

    ref = Reference(0.2, 0.8, 0.25)
    model = wing_mav()
    ac = Aircraft(
        "mav",
        ref,
        model,
        DerivativeModel(StabilityDerivatives(CLa=4.0, Cma=-0.5), ref),
        controls={"elevator": ControlSpec("elevator", -0.4, 0.4)},
        configuration={n: ConfigSpec(n, -0.6, 0.6) for n in NAMES},
    )
    cfg = {"mu1": 0.2, "mu2": -0.1, "mu3": 0.3, "mu4": 0.05}
    x = initial_state(altitude=100.0, u=18.0, w=1.0, p=0.4, q=0.2, r=-0.3)
    ss = linearize(ac, {"state": x, "controls": {"elevator": 0.0}, "config": cfg}, morphing=("mu1", "mu3"))
    st = model.state(0.0, cfg)
    for name in ("mu1", "mu3"):
        h = 1e-6
        dI = (
            model.state(0.0, dict(cfg, **{name: cfg[name] + h})).inertia
            - model.state(0.0, dict(cfg, **{name: cfg[name] - h})).inertia
        ) / (2 * h)
        want = -st.inertia_inv @ (dI @ x[6:9])
        col = ss.B[:, ss.inputs.index(f"{name}_rate")]
        np.testing.assert_allclose([col[ss.states.index(k)] for k in ("p", "q", "r")], want, rtol=1e-6, atol=1e-9)
        assert col[ss.states.index(name)] == 1.0


def test_tabulated_inertia_is_linear_between_knots_and_flies_compiled():
    """PrescribedInertia.from_table: I(t) linear between the knots with the table's slope as
    the rate; the compiled engine and the Python path see the same tensor."""
    from flightdyn.aero.base import Reference
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
    from flightdyn.aircraft import Aircraft
    from flightdyn.dynamics import Environment, evaluate, initial_state
    from flightdyn.mass import PrescribedInertia

    ts = np.linspace(0.0, 4.0, 9)
    I0 = inertia_tensor(2.0, 3.0, 4.0, Ixz=0.2)
    table = np.array([I0 * (1.0 + 0.1 * t) for t in ts])
    m = PrescribedInertia.from_table(5.0, (0, 0, 0), ts, table)
    st = m.state(1.25)
    np.testing.assert_allclose(st.inertia, I0 * 1.125, rtol=1e-14)
    np.testing.assert_allclose(st.inertia_rate, I0 * 0.1, rtol=1e-12)
    ref = Reference(1.0, 1.0, 1.0)
    ac = Aircraft("table", ref, m, DerivativeModel(StabilityDerivatives(), ref))
    x = initial_state(altitude=100.0, u=10.0, p=1.0, q=-0.5, r=0.3)
    a = evaluate(1.25, x, {}, ac, Environment())

    class PyMass:
        time_varying = True

        def state(self, t, config=None, config_rate=None):
            return m.state(t)

    import dataclasses

    b = evaluate(1.25, x, {}, dataclasses.replace(ac, mass=PyMass()), Environment())
    np.testing.assert_allclose(a.xdot, b.xdot, rtol=1e-13, atol=1e-15)
