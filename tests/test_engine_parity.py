"""The compiled engine against reference evaluations on random states: the whole compiled
right-hand side against the Python-orchestrated path (the aero model called through its
Python protocol), the rotary blend against its documented formula, the configuration table
between its nodes, and every controller block against its control law written out here.
(The independent oracle of the derivative-model airplane is tests/test_oracle.py.)"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import strategies as fst
from flightdyn.aero.base import FlowState, Reference
from flightdyn.dynamics import Environment, OneMinusCosineGust, evaluate

SETTINGS = settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)


class PythonAero:
    """The same model seen only through the Python protocol (no ``pack``): forces the
    Python-orchestrated path of :func:`flightdyn.dynamics.evaluate`."""

    def __init__(self, model):
        self.model = model
        self.reference = model.reference
        self.uses_alpha_dot = model.uses_alpha_dot

    def coefficients(self, flow, controls):
        return self.model.coefficients(flow, controls)


def _python_twin(ac):
    import dataclasses

    return dataclasses.replace(ac, aero=PythonAero(ac.aero))


def _assert_same(ev_a, ev_b, rtol=1e-12):
    for name in ("xdot", "force", "moment", "nz", "alpha_dot", "V", "alpha", "beta", "thrust", "coefficients"):
        a, b = np.asarray(getattr(ev_a, name)), np.asarray(getattr(ev_b, name))
        scale = np.max(np.abs(b)) + 1.0
        np.testing.assert_allclose(a, b, rtol=0, atol=rtol * scale, err_msg=name)


@SETTINGS
@given(data=st.data())
def test_compiled_rhs_equals_the_python_orchestrated_path(data):
    """Random aircraft (both axes, offset reference point and cg, alpha-dot, stall, every
    engine and mass kind), random states, wind and a 1-cosine gust."""
    ac = data.draw(fst.aircraft())
    wind = data.draw(fst.winds(ac))
    gust = OneMinusCosineGust(
        amplitude=data.draw(st.floats(-8, 8)), start=0.0, duration=2.0, direction=(0.3, -0.2, -0.93)
    )
    env = Environment(wind_ned=tuple(float(w) for w in wind), gust=gust)
    x = data.draw(fst.flight_states(ac, wind_ned=wind))
    c = data.draw(fst.control_values(ac))
    t = data.draw(st.floats(0.1, 1.9))
    from flightdyn.dynamics import packed_for

    assert packed_for(ac, env, t) is not None
    _assert_same(evaluate(t, x, c, ac, env), evaluate(t, x, c, _python_twin(ac), env))


def test_bundled_aircraft_compiled_equals_python_path():
    """navion, navion-textbook, model-a (rotary model), vlm-uav: batched random states."""
    from flightdyn.io.files import load_aircraft

    rng = np.random.default_rng(7)
    env = Environment(wind_ned=(3.0, -2.0, 0.5))
    for name in ("navion", "navion-textbook", "model-a", "vlm-uav"):
        ac = load_aircraft(name)
        N = 64
        q = rng.normal(size=(N, 4))
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        speed = 15.0 if name == "vlm-uav" else 50.0
        x = np.column_stack(
            [
                rng.normal(size=(N, 2)) * 100,
                -rng.uniform(50, 5000, N),
                speed * rng.uniform(0.5, 1.5, N),
                rng.normal(size=N) * 5,
                speed * rng.uniform(-0.3, 2.0, N),
                rng.normal(size=(N, 3)) * 0.8,
                q,
            ]
        )
        c = {n: rng.uniform(s.min, s.max, N) for n, s in ac.controls.items()}
        _assert_same(evaluate(0.0, x, c, ac, env), evaluate(0.0, x, c, _python_twin(ac), env))


def test_rotary_model_is_its_documented_blend():
    """C = (1 - w) C_s + w [C_rot(alpha, omega) + C_s(perp, controls scaled) - C_s(alpha, 0)],
    assembled here from the static model and the table (aero/rotary.py docstring)."""
    from dataclasses import replace

    from flightdyn.io.files import load_aircraft

    ac = load_aircraft("model-a")
    m = ac.aero
    rng = np.random.default_rng(11)
    for _ in range(30):
        V = rng.uniform(15, 60)
        a = rng.uniform(-0.2, 1.4)
        b = rng.uniform(-0.3, 0.3)
        p, q, r = rng.normal(size=3) * 1.5
        ctl = {"elevator": rng.uniform(-0.4, 0.3), "aileron": rng.uniform(-0.3, 0.3), "rudder": rng.uniform(-0.4, 0.4)}
        flow = FlowState(V=V, alpha=a, beta=b, p=p, q=q, r=r)
        got = m.coefficients(flow, ctl).as_array()
        st_ = lambda f, cc: m.static.coefficients(f, cc).as_array()  # noqa: E731
        zero = {k: 0.0 for k in ctl}
        full = st_(flow, ctl)
        _, omega, (pp, qp, rp) = m.spin_rate(flow)
        perp = replace(flow, p=pp, q=qp, r=rp)
        s_perp = st_(perp, zero)
        for k in ctl:
            s_perp = s_perp + m.control_power(k, a) * (st_(perp, dict(zero, **{k: ctl[k]})) - st_(perp, zero))
        base = st_(replace(flow, beta=0.0, p=0.0, q=0.0, r=0.0), zero)
        rot = m.table(a, omega)
        rot = np.array([rot[k] for k in ("CX", "CY", "CZ", "Cl", "Cm", "Cn")])
        w = float(m.weight(a))
        want = (1 - w) * full + w * (rot + s_perp - base)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-13)


def test_configuration_table_interpolates_the_derivatives():
    """Between nodes the model is the derivative model of the multilinearly interpolated
    derivatives (no stall, so nothing is solved at the nodes); at a node it is that node."""
    from flightdyn.aero.config_table import ConfigTableModel
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives

    ref = Reference(0.3, 0.8, 0.35, (0.02, 0.0, 0.01))
    g1, g2 = np.array([-0.5, 0.0, 0.5]), np.array([-0.3, 0.4])
    rng = np.random.default_rng(3)
    names = ("CL0", "CLa", "CLq", "CLad", "CD0", "k", "Cma", "Cmq", "Cmad", "CYb", "Clb", "Clp", "Cnb", "Cnr")
    P = rng.uniform(0.5, 1.5, (3, 2, len(names))) * np.array(
        [0.2, 4.5, 4.0, 1.0, 0.03, 0.05, -0.8, -8.0, -3.0, -0.3, -0.08, -0.45, 0.07, -0.1]
    )
    Pe = rng.uniform(0.5, 1.5, (3, 2, 2)) * np.array([0.4, -1.0])

    def model(p, pe):
        return DerivativeModel(
            StabilityDerivatives(**dict(zip(names, p)), controls={"elevator": {"CL": pe[0], "Cm": pe[1]}}), ref
        )

    nodes = [[model(P[i, j], Pe[i, j]) for j in range(2)] for i in range(3)]
    tab = ConfigTableModel(("mu1", "mu2"), (g1, g2), nodes, ref)
    for _ in range(20):
        m1, m2 = rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 0.4)
        i = min(int(np.searchsorted(g1, m1, side="right")) - 1, 1)
        f1 = (m1 - g1[i]) / (g1[i + 1] - g1[i])
        f2 = (m2 - g2[0]) / (g2[1] - g2[0])

        def lerp(A):
            return (
                (1 - f1) * (1 - f2) * A[i, 0]
                + f1 * (1 - f2) * A[i + 1, 0]
                + (1 - f1) * f2 * A[i, 1]
                + f1 * f2 * A[i + 1, 1]
            )

        want_model = model(lerp(P), lerp(Pe))
        flow = FlowState(
            V=rng.uniform(10, 30),
            alpha=rng.uniform(-0.1, 0.2),
            beta=rng.uniform(-0.1, 0.1),
            p=rng.normal(),
            q=rng.normal(),
            r=rng.normal(),
            alpha_dot=rng.normal(),
            config={"mu1": m1, "mu2": m2},
        )
        ctl = {"elevator": rng.uniform(-0.2, 0.2)}
        np.testing.assert_allclose(
            tab.coefficients(flow, ctl).as_array(),
            want_model.coefficients(flow, ctl).as_array(),
            rtol=1e-12,
            atol=1e-14,
        )
        at_node = FlowState(V=20.0, alpha=0.05, beta=0.02, config={"mu1": g1[2], "mu2": g2[0]})
        np.testing.assert_allclose(
            tab.coefficients(at_node, ctl).as_array(),
            nodes[2][0].coefficients(at_node, ctl).as_array(),
            rtol=1e-13,
            atol=1e-15,
        )


def test_morphing_aircraft_compiled_equals_python_path():
    """Configuration-table aerodynamics and moving wing masses with I_dot, configuration and
    rate given: compiled evaluation equals the Python-orchestrated one."""
    from test_engine_mass import NAMES, wing_mav

    from flightdyn.aero.config_table import ConfigTableModel
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
    from flightdyn.aircraft import Aircraft, ControlSpec
    from flightdyn.configuration import ConfigSpec
    from flightdyn.propulsion import ConstantThrust

    ref = Reference(0.25, 0.8, 0.3, (0.01, 0.0, 0.0))
    g = np.array([-0.5, 0.5])
    rng = np.random.default_rng(9)
    nodes = np.empty((2, 2, 2, 2), dtype=object)
    for idx in np.ndindex(nodes.shape):
        s = rng.uniform(0.8, 1.2)
        nodes[idx] = DerivativeModel(
            StabilityDerivatives(
                CL0=0.2 * s,
                CLa=4.3 * s,
                CLq=4.0,
                CLad=1.2,
                CD0=0.03,
                k=0.06,
                Cma=-0.6 * s,
                Cmq=-7.0,
                Cmad=-2.5,
                CYb=-0.3,
                Clb=-0.06 * s,
                Clp=-0.4,
                Cnb=0.05,
                Cnr=-0.08,
                CLmax=1.2,
                controls={"elevator": {"CL": 0.4, "Cm": -1.0}, "aileron": {"Cl": 0.2}},
            ),
            ref,
        )
    tab = ConfigTableModel(NAMES, (g, g, g, g), nodes, ref)
    specs = {n: ConfigSpec(n, -0.5, 0.5) for n in NAMES}
    controls = {
        "elevator": ControlSpec("elevator", -0.4, 0.4),
        "aileron": ControlSpec("aileron", -0.4, 0.4),
        "throttle": ControlSpec("throttle", 0.0, 1.0, "1"),
    }
    ac = Aircraft("mav", ref, wing_mav(cg_moves=True), tab, (ConstantThrust(3.0),), controls, configuration=specs)
    env = Environment(wind_ned=(1.0, -2.0, 0.3))
    N = 40
    q = rng.normal(size=(N, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    x = np.column_stack(
        [
            np.zeros((N, 2)),
            -rng.uniform(10, 200, N),
            rng.uniform(12, 25, N),
            rng.normal(size=N),
            rng.uniform(-2, 8, N),
            rng.normal(size=(N, 3)),
            q,
        ]
    )
    c = {"elevator": rng.uniform(-0.3, 0.3, N), "aileron": rng.uniform(-0.3, 0.3, N), "throttle": rng.uniform(0, 1, N)}
    cfg = {n: rng.uniform(-0.5, 0.5, N) for n in NAMES}
    rate = {n: rng.uniform(-1, 1, N) for n in NAMES}
    a = evaluate(0.0, x, c, ac, env, config=cfg, config_rate=rate)
    b = evaluate(0.0, x, c, _python_twin(ac), env, config=cfg, config_rate=rate)
    _assert_same(a, b)
    # the inertia rate is in the equations: without the rate the body accelerations differ
    still = evaluate(0.0, x, c, ac, env, config=cfg)
    assert np.max(np.abs(still.xdot[:, 6:9] - a.xdot[:, 6:9])) > 1e-3


# ------------------------------------------------------------------ controllers
def _euler(x):
    from flightdyn.frames import quat_to_euler

    return quat_to_euler(x[9:13])


@pytest.mark.parametrize("kind", ["pid", "pid_filtered_derivative", "state_feedback", "filter", "scheduled"])
def test_controller_blocks_follow_their_control_laws(navion, kind):
    """The compiled closed-loop right-hand side at random augmented states against the
    control law written out here, with the plant from evaluate()."""
    from flightdyn.controllers import PID, FirstOrderFilter, GainSchedule, Integrator, StateFeedback
    from flightdyn.dynamics import initial_state
    from flightdyn.engine import layout as L
    from flightdyn.engine.core import evaluate_batch
    from flightdyn.engine.pack import pack_aircraft

    ac = navion
    env = Environment()
    x0 = initial_state(altitude=1000.0, u=53.0, w=1.0, theta=0.02)
    base = {"elevator": -0.02, "aileron": 0.0, "rudder": 0.0, "throttle": 0.5}
    if kind == "pid":
        blocks = [PID("theta", "elevator", kp=-2.0, ki=-1.0, kd=-0.5, setpoint=0.05, output_min=-0.1)]
    elif kind == "pid_filtered_derivative":
        blocks = [PID("V", "throttle", kp=0.1, ki=0.02, kd=0.05, setpoint=55.0, derivative_filter=0.2)]
    elif kind == "state_feedback":
        blocks = [
            StateFeedback(
                ("u", "w", "q", "theta", "altitude"),
                ("elevator", "throttle"),
                np.array(
                    [[0.002, -0.006, -1.05, -3.5, -0.028, 0.0034], [0.078, -0.004, -0.0005, 0.26, 0.012, -0.0009]]
                ),
                integrators=(Integrator("altitude", 1010.0),),
            )
        ]
    elif kind == "filter":
        blocks = [FirstOrderFilter("q", "q_f", 0.3), PID("q_f", "elevator", kp=0.5, ki=0.1, setpoint=0.0)]
    else:
        blocks = [
            PID(
                "theta",
                "elevator",
                setpoint=0.05,
                schedule=GainSchedule("V", (40.0, 60.0), np.array([[-3.0, -1.5, -0.6], [-1.0, -0.5, -0.2]])),
            )
        ]
    pk = pack_aircraft(ac, env, times=np.zeros(1), controllers=blocks, x0=x0, controls0=base)
    names = pk.control_names
    rng = np.random.default_rng(4)
    for _ in range(25):
        x = x0.copy()
        x[3:9] += rng.normal(size=6) * [3, 1, 2, 0.2, 0.2, 0.2]
        x[2] += rng.normal() * 30
        xc = rng.normal(size=pk.n_controller_states) * 0.3
        X = np.r_[x, xc][None, :]
        U = np.array([[base[n] for n in names]])
        XD = np.empty_like(X)
        OUT = np.empty((1, L.NOUT))
        UO = np.empty_like(U)
        evaluate_batch(np.zeros(1), X, U, np.zeros((1, 0)), np.zeros((1, 0)), pk.M, True, XD, OUT, UO)
        phi, theta, psi = _euler(x)
        ev0 = evaluate(0.0, x, base, ac, env)
        sig = {"theta": theta, "V": float(ev0.V), "q": x[7], "u": x[3], "w": x[5], "altitude": -x[2]}
        u = dict(base)
        xcd = np.zeros_like(xc)
        b = blocks[-1]
        if kind == "filter":
            sig["q_f"] = xc[0]
            xcd[0] = (x[7] - xc[0]) / 0.3
        if isinstance(b, PID):
            e = b.setpoint - sig[b.measure]
            s = 1 if kind == "filter" else 0
            gains = (b.kp, b.ki, b.kd)
            if b.schedule is not None:
                f = np.clip((sig["V"] - 40.0) / 20.0, 0, 1)
                gains = tuple((1 - f) * b.schedule.gains[0] + f * b.schedule.gains[1])
            if b.measure == "theta":  # exact rate: theta_dot = q cos(phi) - r sin(phi)
                ed = -(x[7] * np.cos(phi) - x[8] * np.sin(phi))
            else:
                ed = (e - xc[s + 1]) / b.derivative_filter
            spec = ac.controls[b.control]
            lo = max(spec.min, b.output_min if b.output_min is not None else -np.inf)
            hi = min(spec.max, b.output_max if b.output_max is not None else np.inf)
            v = base[b.control] + gains[0] * e + gains[1] * xc[s] + gains[2] * ed
            u[b.control] = float(np.clip(v, lo, hi))
            frozen = (u[b.control] >= hi and gains[1] * e > 0) or (u[b.control] <= lo and gains[1] * e < 0)
            xcd[s] = 0.0 if frozen else e
            xcd[s + 1] = 0.0 if b.measure == "theta" else (e - xc[s + 1]) / b.derivative_filter
        elif isinstance(b, StateFeedback):
            ref = {"u": x0[3], "w": x0[5], "q": 0.0, "theta": 0.02, "altitude": 1000.0}
            dz = np.array([sig[s] - ref[s] for s in b.states] + [xc[0]])
            du = -b.K @ dz
            for j, cn in enumerate(b.controls):
                u[cn] = float(np.clip(base[cn] + du[j], ac.controls[cn].min, ac.controls[cn].max))
            e = 1010.0 - sig["altitude"]
            frozen = False
            for j, cn in enumerate(b.controls):  # conditional integration
                push = -b.K[j, -1] * e
                sat = 1 if u[cn] >= ac.controls[cn].max else -1 if u[cn] <= ac.controls[cn].min else 0
                frozen |= (sat > 0 and push > 0) or (sat < 0 and push < 0)
            xcd[0] = 0.0 if frozen else e
        want = evaluate(0.0, x, u, ac, env)
        np.testing.assert_allclose(UO[0], [u[n] for n in names], rtol=0, atol=1e-13)
        np.testing.assert_allclose(XD[0, :13], want.xdot, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(XD[0, 13:], xcd, rtol=1e-12, atol=1e-12)


def test_a_schedule_leaving_the_aerodynamic_table_is_refused():
    """The configuration table holds its edge values outside its grid: a schedule that goes
    there is refused before the run, naming the variable and the table's range."""
    from flightdyn.aero.config_table import ConfigTableModel
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
    from flightdyn.aircraft import Aircraft, ControlSpec
    from flightdyn.configuration import ConfigSchedule, ConfigSpec
    from flightdyn.dynamics import initial_state
    from flightdyn.errors import InputError
    from flightdyn.mass import ConstantMass, inertia_tensor
    from flightdyn.simulation import simulate

    ref = Reference(0.25, 0.8, 0.3)
    nodes = [DerivativeModel(StabilityDerivatives(CLa=4.0 + k, Cma=-0.5, Cmq=-6.0), ref) for k in range(2)]
    ac = Aircraft(
        "t",
        ref,
        ConstantMass(0.6, (0, 0, 0), inertia_tensor(0.005, 0.004, 0.008)),
        ConfigTableModel(("mu",), ([-0.2, 0.2],), nodes, ref),
        controls={"elevator": ControlSpec("elevator", -0.3, 0.3)},
        configuration={"mu": ConfigSpec("mu", -0.5, 0.5)},
    )
    sched = ConfigSchedule.linear(["mu"], [0.0, 1.0], [[0.0], [0.4]])
    with pytest.raises(InputError) as e:
        simulate(ac, duration=1.0, x0=initial_state(altitude=100.0, u=20.0), config=sched)
    assert e.value.field == "config.mu" and "aerodynamic table" in str(e.value)
