"""LQR design on the linearised model: control theory, not just running code.

The augmented altitude-hold model is rebuilt here from ``ss.subsystem`` (not taken from
the design), and the Riccati solution is checked three ways: its residual, scipy's
``solve_continuous_are`` and the stable invariant subspace of the Hamiltonian matrix
(Anderson & Moore, *Optimal Control: Linear Quadratic Methods*, 1990, ch. 3; Stevens,
Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., ch. 5).
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest
import scipy.linalg

from flightdyn.analysis.control_design import DEFAULT_INTEGRAL_TIME, DEFAULT_MAX, LQRDesign, bryson, lqr
from flightdyn.analysis.linearize import StateSpace, linearize
from flightdyn.analysis.trim import trim
from flightdyn.errors import InputError
from flightdyn.io.files import load_aircraft

control = pytest.importorskip("control")

LON = ["u", "w", "q", "theta", "altitude"]
INPUTS = ["elevator", "throttle"]
DEG = np.pi / 180


@pytest.fixture(scope="module")
def ss():
    ac = load_aircraft("navion-textbook")
    return linearize(ac, trim(ac, 53.64, 1000.0), position=True)


@pytest.fixture(scope="module")
def design(ss):
    return lqr(ss, None, None, states=LON, inputs=INPUTS, integrators=[{"measure": "altitude"}])


def augmented(ss):
    """[[A, 0], [-e_h', 0]], [[B], [0]] for xi_dot = setpoint - altitude, built from scratch."""
    sub = ss.subsystem(LON, INPUTS)
    A = np.zeros((6, 6))
    A[:5, :5] = sub.A
    A[5, LON.index("altitude")] = -1.0
    B = np.zeros((6, 2))
    B[:5] = sub.B
    return A, B


def test_altitude_hold_closed_loop_is_stable(ss, design):
    A, B = augmented(ss)
    np.testing.assert_array_equal(design.A, A)
    np.testing.assert_array_equal(design.B, B)
    assert design.K.shape == (2, 6)
    assert design.states == tuple(LON) and design.inputs == tuple(INPUTS)
    assert design.integrators == ("altitude",)
    assert design.augmented_states == (*LON, "integral_altitude")
    ev = np.linalg.eigvals(A - B @ design.K)
    assert ev.real.max() < -1e-3
    # the open loop is not asymptotically stable: altitude and its integral are neutral
    assert np.linalg.eigvals(A).real.max() > -1e-6


def test_reported_eigenvalues_are_those_of_A_minus_BK(design):
    ev = np.linalg.eigvals(design.A - design.B @ design.K)
    np.testing.assert_allclose(
        np.sort_complex(design.closed_loop_eigenvalues), np.sort_complex(ev), rtol=1e-12, atol=1e-12
    )
    assert np.all(np.diff(design.closed_loop_eigenvalues.real) >= 0)  # slowest last


def test_gain_is_R_inverse_Bt_P_and_P_solves_the_riccati_equation(design):
    A, B, Q, R, P, K = design.A, design.B, design.Q, design.R, design.P, design.K
    np.testing.assert_allclose(K, np.linalg.solve(R, B.T @ P), rtol=1e-9, atol=1e-12 * np.abs(K).max())
    terms = [A.T @ P, P @ A, P @ B @ np.linalg.solve(R, B.T @ P), Q]
    residual = terms[0] + terms[1] - terms[2] + terms[3]
    assert np.linalg.norm(residual) <= 1e-9 * sum(np.linalg.norm(t) for t in terms)
    np.testing.assert_allclose(P, P.T, atol=1e-12 * np.abs(P).max())
    assert np.linalg.eigvalsh(P).min() > 0  # Q > 0: the cost z' P z is positive definite


def test_python_control_and_scipy_agree(ss, design):
    A, B = augmented(ss)
    P_scipy = scipy.linalg.solve_continuous_are(A, B, design.Q, design.R)
    np.testing.assert_allclose(design.P, P_scipy, rtol=1e-8, atol=1e-10 * np.abs(P_scipy).max())
    K_scipy = np.linalg.solve(design.R, B.T @ P_scipy)
    np.testing.assert_allclose(design.K, K_scipy, rtol=1e-8, atol=1e-10 * np.abs(K_scipy).max())
    # and an independent algorithm: the stable invariant subspace of the Hamiltonian
    Rinv = np.linalg.inv(design.R)
    H = np.block([[A, -B @ Rinv @ B.T], [-design.Q, -A.T]])
    lam, V = np.linalg.eig(H)
    X = V[:, lam.real < 0]
    assert X.shape[1] == 6
    P_ham = np.real(X[6:] @ np.linalg.inv(X[:6]))
    np.testing.assert_allclose(design.P, P_ham, rtol=1e-6, atol=1e-8 * np.abs(P_ham).max())


def test_integrator_sign_against_python_control_integral_action(ss, design):
    """python-control's integral_action integrates +C x; ours integrates setpoint - measure
    = -C x.  Same cost, so the same gain with the integrator column negated."""
    sub = ss.subsystem(LON, INPUTS).to_control()
    C = np.zeros((1, 5))
    C[0, LON.index("altitude")] = 1.0
    K, P, _ = control.lqr(sub, design.Q, design.R, integral_action=C)
    np.testing.assert_allclose(design.K_x, K[:, :5], rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(design.K_i, -K[:, 5:], rtol=1e-8, atol=1e-12)
    # a low altitude (error > 0) winds the integrator up and pulls the nose up (elevator TE up < 0)
    # and opens the throttle
    u = design.control(design.x0, [10.0])
    assert u[0] < design.u0[0] and u[1] > design.u0[1]


def test_integral_action_removes_the_steady_state_error(design):
    """z_dot = (A - BK) z + b: a setpoint step (b in the integrator row) or a constant
    disturbance (b in the u row) leaves no altitude error in steady state."""
    Acl = design.A - design.B @ design.K
    h = design.states.index("altitude")
    step = np.zeros(6)
    step[5] = 10.0  # setpoint 10 m above the trim
    z = np.linalg.solve(Acl, -step)
    assert z[h] == pytest.approx(10.0, rel=1e-9)
    dist = np.zeros(6)
    dist[0] = 0.3  # 0.3 m/s^2 along x (a thrust or drag change)
    z = np.linalg.solve(Acl, -dist)
    assert abs(z[h]) < 1e-9
    # without integral action the same disturbance leaves an altitude offset
    d0 = lqr_without_integrator(design)
    z0 = np.linalg.solve(d0.A - d0.B @ d0.K, -dist[:5])
    assert abs(z0[h]) > 1e-2


def lqr_without_integrator(design):
    A, B = design.A[:5, :5], design.B[:5]
    K, _, _ = control.lqr(A, B, design.Q[:5, :5], design.R)
    return dataclasses.replace(design, A=A, B=B, K=np.asarray(K))


def test_the_gain_is_optimal(design):
    """J(K) = z0' X z0 with (A-BK)' X + X (A-BK) + Q + K'RK = 0: X(K_lqr) = P and any
    other stabilising gain costs more."""
    A, B, Q, R = design.A, design.B, design.Q, design.R

    def cost_matrix(K):
        Acl = A - B @ K
        assert np.linalg.eigvals(Acl).real.max() < 0
        return scipy.linalg.solve_continuous_lyapunov(Acl.T, -(Q + K.T @ R @ K))

    np.testing.assert_allclose(cost_matrix(design.K), design.P, rtol=1e-7, atol=1e-9 * np.abs(design.P).max())
    rng = np.random.default_rng(1)
    z0 = np.array([1.0, 0.5, 2 * DEG, 2 * DEG, 5.0, 0.0])
    J = z0 @ design.P @ z0
    for _ in range(5):
        dK = 0.02 * rng.standard_normal(design.K.shape) * np.abs(design.K)
        assert z0 @ cost_matrix(design.K + dK) @ z0 > J


def test_lqr_margins(design):
    """Kalman's return-difference inequality (I+L)^H R (I+L) >= R, L = K (jwI - A)^-1 B,
    hence a gain margin of (1/2, inf) in each channel for diagonal R."""
    A, B, K, R = design.A, design.B, design.K, design.R
    for w in np.logspace(-3, 2, 60):
        L = K @ np.linalg.solve(1j * w * np.eye(6) - A, B)
        F = np.eye(2) + L
        assert np.linalg.eigvalsh(F.conj().T @ R @ F - R).min() >= -1e-9 * np.abs(R).max()
    for beta in ([0.55, 0.55], [0.55, 20.0], [20.0, 0.55], [20.0, 20.0]):
        assert np.linalg.eigvals(A - B @ np.diag(beta) @ K).real.max() < 0


def test_bryson_rule_default(ss, design):
    """With no weights, Q and R are diagonal with 1/limit^2 at the documented limits:
    1 m/s, 5 deg, 5 deg/s, 5 m (an integral: the limit times 5 s), throttle 0.1,
    surfaces 5 deg."""
    assert DEFAULT_MAX == {
        "m/s": 1.0,
        "rad": pytest.approx(5 * DEG),
        "rad/s": pytest.approx(5 * DEG),
        "m": 5.0,
        "1": 0.1,
    }
    assert DEFAULT_INTEGRAL_TIME == 5.0
    qmax = np.array([1.0, 1.0, 5 * DEG, 5 * DEG, 5.0, 25.0])
    rmax = np.array([5 * DEG, 0.1])
    np.testing.assert_allclose(design.Q, np.diag(1 / qmax**2), rtol=1e-15)
    np.testing.assert_allclose(design.R, np.diag(1 / rmax**2), rtol=1e-15)
    # each term of the cost is 1 when its variable sits at its limit
    for i, mx in enumerate(qmax):
        e = np.zeros(6)
        e[i] = mx
        assert e @ design.Q @ e == pytest.approx(1.0)
    # the same design from explicit weights, from bryson(), and with a partial override
    names = design.augmented_states
    explicit = lqr(
        ss,
        bryson(dict(zip(names, qmax))),
        bryson(dict(zip(INPUTS, rmax))),
        states=LON,
        inputs=INPUTS,
        integrators=["altitude"],
    )
    np.testing.assert_allclose(explicit.K, design.K, rtol=1e-12)
    assert bryson({"altitude": 2.0, "elevator": 0.05}) == {"altitude": 0.25, "elevator": 400.0}
    tight = lqr(
        ss,
        {"altitude": bryson({"altitude": 1.0})["altitude"]},
        None,
        states=LON,
        inputs=INPUTS,
        integrators=["altitude"],
    )
    assert tight.Q[4, 4] == 1.0
    np.testing.assert_array_equal(np.delete(np.diag(tight.Q), 4), np.delete(np.diag(design.Q), 4))
    # a tighter altitude limit gives a larger altitude gain
    assert abs(tight.K[0, 4]) > abs(design.K[0, 4])
    with pytest.raises(InputError, match="max_acceptable.altitude"):
        bryson({"altitude": 0.0})


def test_matrix_weights_equal_dict_weights(ss, design):
    d = lqr(ss, design.Q.tolist(), design.R, states=LON, inputs=INPUTS, integrators=["altitude"])
    np.testing.assert_allclose(d.K, design.K, rtol=1e-12)


def test_setpoint_and_controller_spec(ss, design):
    spec = design.controller_spec()
    assert set(spec) == {"type", "states", "controls", "K", "integrators"}
    assert spec["type"] == "state_feedback"
    assert spec["states"] == LON and spec["controls"] == INPUTS
    assert np.array(spec["K"]).shape == (2, 6)
    assert spec["integrators"] == [{"measure": "altitude", "setpoint": pytest.approx(1000.0, abs=1e-6)}]
    d = lqr(ss, None, None, states=LON, inputs=INPUTS, integrators=[{"measure": "altitude", "setpoint": 1050.0}])
    assert d.controller_spec()["integrators"][0]["setpoint"] == 1050.0
    np.testing.assert_array_equal(d.K, design.K)  # the setpoint does not change the gain
    out = json.loads(json.dumps(design.to_dict()))
    assert out["controller"] == json.loads(json.dumps(spec))
    assert len(out["closed_loop_eigenvalues"]) == 6 and out["augmented_states"][-1] == "integral_altitude"
    assert out["u0"]["throttle"] == pytest.approx(ss.u0[ss.inputs.index("throttle")])
    # no integrators: the key stays, empty
    d = lqr(ss, None, None, states=["u", "w", "q", "theta"], inputs=INPUTS)
    assert d.controller_spec()["integrators"] == [] and d.K.shape == (2, 4)
    np.testing.assert_allclose(d.control(d.x0), d.u0)


def test_design_is_immutable(design):
    assert isinstance(design, LQRDesign)
    with pytest.raises(dataclasses.FrozenInstanceError):
        design.K = np.zeros((2, 6))
    with pytest.raises(ValueError):
        design.K[0, 0] = 1.0


def test_to_control_round_trips(ss):
    ac = load_aircraft("navion-textbook")
    full = linearize(ac, trim(ac, 53.64, 1000.0), outputs=("alpha", "nz", "q"))
    for model in (ss, full, ss.subsystem(LON, INPUTS)):
        sys_ = model.to_control()
        assert isinstance(sys_, control.StateSpace) and sys_.dt == 0
        for m in "ABCD":
            np.testing.assert_array_equal(np.asarray(getattr(sys_, m)), getattr(model, m))
        assert tuple(sys_.state_labels) == model.states
        assert tuple(sys_.input_labels) == model.inputs
        assert tuple(sys_.output_labels) == model.outputs
        back = StateSpace.from_control(sys_, x0=model.x0, u0=model.u0, condition=model.condition)
        for m in ("A", "B", "C", "D", "x0", "u0"):
            np.testing.assert_array_equal(getattr(back, m), getattr(model, m))
        assert (back.states, back.inputs, back.outputs) == (model.states, model.inputs, model.outputs)
        assert back.condition == model.condition
    # the python-control poles are the model's eigenvalues
    np.testing.assert_allclose(
        np.sort_complex(ss.to_control().poles()), np.sort_complex(np.linalg.eigvals(ss.A)), atol=1e-12
    )
    zero = StateSpace.from_control(ss.to_control())
    assert np.all(zero.x0 == 0) and np.all(zero.u0 == 0)


def test_from_control_refuses(ss):
    with pytest.raises(InputError, match="sys"):
        StateSpace.from_control(control.tf([1], [1, 1]))
    with pytest.raises(InputError, match="continuous"):
        StateSpace.from_control(control.ss([[0.5]], [[1.0]], [[1.0]], [[0.0]], dt=0.1))
    with pytest.raises(InputError, match="x0"):
        StateSpace.from_control(ss.to_control(), x0=[1.0, 2.0])
    with pytest.raises(InputError, match="u0"):
        StateSpace.from_control(ss.to_control(), u0=[np.nan] * 4)


def test_control_is_imported_lazily():
    code = (
        "import sys, flightdyn.analysis.linearize, flightdyn.analysis.control_design; print('control' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(states=["u", "w", "gforce"]), "states"),
        (dict(states=["u", "u", "w"]), "states"),
        (dict(states=[]), "states"),
        (dict(inputs=["elevator", "flaperon"]), "inputs"),
        (dict(integrators=[{"measure": "gforce"}]), r"integrators\[0\]\.measure"),
        (dict(integrators=[{"measure": "north"}]), r"integrators\[0\]\.measure"),  # not a design state
        (dict(integrators=["altitude", "altitude"]), r"integrators\[1\]\.measure"),
        (dict(integrators=[{"measure": "altitude", "setpoint": float("nan")}]), "setpoint"),
        (dict(integrators=[{"measure": "altitude", "gain": 2}]), "gain"),
        (dict(Q={"altitude": float("nan")}), "Q.altitude"),
        (dict(Q={"altitude": float("inf")}), "Q.altitude"),
        (dict(Q={"altitude": -1.0}), "Q.altitude"),
        (dict(Q={"gforce": 1.0}), "Q.gforce"),
        (dict(R={"throttle": 0.0}), "R.throttle"),
        (dict(R={"elevator": -5.0}), "R.elevator"),
        (dict(Q=np.eye(3)), "Q"),
        (dict(Q=np.diag([1, 1, 1, 1, -1.0])), "Q"),
        (dict(Q=np.eye(5) + np.eye(5, k=1)), "Q"),
        (dict(R=np.diag([1.0, 0.0])), "R"),
        (dict(R=[[1.0, np.inf], [np.inf, 1.0]]), "R"),
    ],
)
def test_bad_inputs(ss, kwargs, field):
    kw = dict(states=LON, inputs=INPUTS, Q=None, R=None)
    kw.update(kwargs)
    with pytest.raises(InputError, match=field) as info:
        lqr(ss, kw.pop("Q"), kw.pop("R"), **kw)
    assert info.value.field is not None and info.value.expected


def test_not_stabilisable_names_the_mode(ss):
    """Heading is not moved by the elevator: the uncontrollable neutral mode lives in psi."""
    with pytest.raises(InputError, match="psi") as info:
        lqr(ss, None, None, states=["u", "w", "q", "theta", "psi"], inputs=["elevator"])
    assert info.value.field == "states" and "stabilisable" in info.value.expected
    # the lateral states alone with the elevator: every lateral mode is out of reach
    with pytest.raises(InputError, match="stabilisable"):
        lqr(ss, None, None, states=["v", "p", "r", "phi", "psi"], inputs=["elevator", "throttle"])
    # with the lateral controls the same states (and a heading integrator) are fine
    d = lqr(ss, None, None, states=["v", "p", "r", "phi", "psi"], inputs=["aileron", "rudder"], integrators=["psi"])
    assert d.closed_loop_eigenvalues.real.max() < 0


def test_marginal_mode_unseen_by_Q_is_refused(ss):
    with pytest.raises(InputError, match="integral_altitude") as info:
        lqr(ss, {"altitude": 0.0, "integral_altitude": 0.0}, None, states=LON, inputs=INPUTS, integrators=["altitude"])
    assert info.value.field == "Q"


def test_stable_uncontrollable_mode_is_accepted():
    """Stabilisable, not controllable: a decoupled stable state the input cannot reach."""
    ss = StateSpace(
        A=np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -2.0]]),
        B=np.array([[0.0], [1.0], [0.0]]),
        C=np.eye(3),
        D=np.zeros((3, 1)),
        states=("h", "hdot", "x"),
        inputs=("a",),
        outputs=("h", "hdot", "x"),
        x0=np.zeros(3),
        u0=np.zeros(1),
    )
    d = lqr(ss, {"h": 1.0, "hdot": 1.0, "x": 1.0}, {"a": 1.0})
    # double integrator with Q = I, R = 1: K = [1, sqrt(3)] (closed form)
    np.testing.assert_allclose(d.K, [[1.0, np.sqrt(3.0), 0.0]], rtol=1e-10, atol=1e-12)
    assert -2.0 == pytest.approx(min(d.closed_loop_eigenvalues.real))
    with pytest.raises(InputError, match=r"0\.5 1/s in x cannot be moved by a"):
        lqr(dataclasses.replace(ss, A=np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.5]])), None, None)


def test_the_design_flies_the_nonlinear_model(ss):
    """The gain from the linear model, on the nonlinear 6-DOF model (RK4, 0.02 s, surfaces
    clipped to their limits): a 30 m altitude step is captured with no steady-state error."""
    from flightdyn.dynamics import Environment, evaluate
    from flightdyn.frames import quat_to_euler

    ac = load_aircraft("navion-textbook")
    tr = trim(ac, 53.64, 1000.0)
    d = lqr(ss, None, None, states=LON, inputs=INPUTS, integrators=[{"measure": "altitude", "setpoint": 1030.0}])
    env = Environment()
    base = {k: np.array([v]) for k, v in tr.controls.items() if k != "__config__"}

    def rhs(t, y):
        x = y[:13]
        theta = quat_to_euler(x[None, 9:13])[1][0]
        z = np.array([x[3], x[5], x[7], theta, -x[2]])
        u = d.control(z, y[13:])
        ctrl = dict(base)
        for name, val in zip(INPUTS, u):
            ctrl[name] = np.array([np.clip(val, ac.controls[name].min, ac.controls[name].max)])
        xdot = evaluate(t, x[None], ctrl, ac, env).xdot[0]
        return np.concatenate([xdot, [d.setpoints[0] - z[4]]])

    y, h = np.concatenate([tr.state, [0.0]]), 0.02
    alt = []
    for k in range(int(40 / h)):
        t = k * h
        k1 = rhs(t, y)
        k2 = rhs(t + h / 2, y + h / 2 * k1)
        k3 = rhs(t + h / 2, y + h / 2 * k2)
        k4 = rhs(t + h, y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        y[9:13] /= np.linalg.norm(y[9:13])
        alt.append(-y[2])
    alt = np.array(alt)
    assert alt.max() < 1030.0 + 3.0  # little overshoot
    assert abs(alt[-1] - 1030.0) < 0.1
    assert np.ptp(alt[-100:]) < 0.1  # settled
