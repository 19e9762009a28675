"""Linearisation: against the classical small-disturbance matrices, coupling, inertia rates.

The classical matrices are written out independently from the derivative definitions of
Nelson, *Flight Stability and Automatic Control*, 2nd ed., ch. 4 (longitudinal) and ch. 5
(lateral), i.e. Etkin & Reid, *Dynamics of Flight*, 3rd ed., ch. 4, in stability
axes with theta0 = 0, constant thrust, CLad = 0.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from flightdyn.aero.derivatives import DerivativeModel
from flightdyn.analysis.linearize import inertia_rate_terms, linearize, state_names
from flightdyn.analysis.trim import trim
from flightdyn.dynamics import Environment
from flightdyn.errors import InputError
from flightdyn.io.files import load_aircraft
from flightdyn.mass import PrescribedInertia, inertia_tensor

V0 = 176 * 0.3048  # 53.6448 m/s


@pytest.fixture(scope="module")
def navion():
    return load_aircraft("navion-textbook")


def _with_derivatives(ac, **changes):
    d = dataclasses.replace(ac.aero.d, **changes)
    return dataclasses.replace(ac, aero=DerivativeModel(d, ac.aero.reference))


@pytest.fixture(scope="module")
def navion_alpha0(navion):
    """The textbook set with CL0 = W/(qS) at 176 ft/s, sea level: the trim is exactly at
    alpha = 0, so body and stability axes coincide as in the textbook matrices.  No stall
    model (CLmax = inf): the textbook matrices are those of the linear lift curve."""
    rho = Environment().density(0.0)
    W = navion.mass.state(0.0).mass * 9.80665
    cl = W / (0.5 * rho * V0**2 * navion.reference.area)
    return _with_derivatives(navion, CL0=cl, CLmax=float("inf"))


def classical_matrices(ac, V, rho, g=9.80665):
    """Nelson's longitudinal (u, w, q, theta) and lateral (v, p, r, phi, psi) A matrices."""
    d = ac.aero.d
    ref = ac.reference
    ms = ac.mass.state(0.0)
    m, Ix, Iy, Iz = ms.mass, ms.inertia[0, 0], ms.inertia[1, 1], ms.inertia[2, 2]
    S, b, c = ref.area, ref.span, ref.chord
    Q = 0.5 * rho * V * V
    CL, CD = d.CL0, d.CD0  # at alpha = 0 with zero elevator
    Xu = -2 * CD * Q * S / (m * V)
    Xw = (CL - d.CDa) * Q * S / (m * V)
    Zu = -2 * CL * Q * S / (m * V)
    Zw = -(d.CLa + CD) * Q * S / (m * V)
    Zq = -d.CLq * Q * S * c / (2 * m * V)
    Mw = d.Cma * Q * S * c / (Iy * V)
    Mwd = d.Cmad * Q * S * c * c / (2 * Iy * V * V)
    Mq = d.Cmq * Q * S * c * c / (2 * Iy * V)
    lon = np.array(
        [
            [Xu, Xw, 0.0, -g],
            [Zu, Zw, V + Zq, 0.0],
            [Mwd * Zu, Mw + Mwd * Zw, Mq + Mwd * (V + Zq), 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ]
    )
    Yv = d.CYb * Q * S / (m * V)
    Lv, Lp, Lr = (
        d.Clb * Q * S * b / (Ix * V),
        d.Clp * Q * S * b * b / (2 * Ix * V),
        d.Clr * Q * S * b * b / (2 * Ix * V),
    )
    Nv, Np, Nr = (
        d.Cnb * Q * S * b / (Iz * V),
        d.Cnp * Q * S * b * b / (2 * Iz * V),
        d.Cnr * Q * S * b * b / (2 * Iz * V),
    )
    lat = np.array(
        [
            [Yv, 0.0, -V, g, 0.0],
            [Lv, Lp, Lr, 0.0, 0.0],
            [Nv, Np, Nr, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0, 0.0],
        ]
    )
    return lon, lat


def test_state_names():
    assert state_names() == ("u", "w", "q", "theta", "v", "p", "r", "phi", "psi")
    assert state_names("wind", position=True) == (
        "V",
        "alpha",
        "q",
        "theta",
        "altitude",
        "north",
        "beta",
        "p",
        "r",
        "phi",
        "psi",
        "east",
    )
    with pytest.raises(InputError):
        state_names("polar")


def test_matches_classical_small_disturbance_matrices(navion_alpha0):
    ac = navion_alpha0
    tr = trim(ac, V0, 0.0)
    assert abs(tr.alpha) < 1e-9
    ss = linearize(ac, tr)
    lon, lat = classical_matrices(ac, V0, Environment().density(0.0))
    A_lon = ss.longitudinal().A
    A_lat = ss.lateral().A
    np.testing.assert_allclose(A_lon, lon, rtol=1e-6, atol=1e-7 * np.abs(lon).max())
    np.testing.assert_allclose(A_lat, lat, rtol=1e-6, atol=1e-7 * np.abs(lat).max())


def test_velocity_choices_give_the_same_eigenvalues(navion):
    tr = trim(navion, V0, 0.0)
    ref = np.sort_complex(np.linalg.eigvals(linearize(navion, tr).A))
    for vel in ("angles", "wind"):
        ev = np.sort_complex(np.linalg.eigvals(linearize(navion, tr, velocity=vel).A))
        np.testing.assert_allclose(ev, ref, rtol=1e-7, atol=1e-9)


def test_steady_wind_does_not_change_the_modes(navion):
    """A uniform steady wind is a Galilean change of frame: same air-relative dynamics."""
    env = Environment(wind_ned=(5.0, -3.0, 0.0))
    tr0 = trim(navion, V0, 0.0)
    trw = trim(navion, V0, 0.0, env=env)
    ref = np.sort_complex(np.linalg.eigvals(linearize(navion, tr0, velocity="wind").A))
    ev = np.sort_complex(np.linalg.eigvals(linearize(navion, trw, velocity="wind").A))
    np.testing.assert_allclose(ev, ref, rtol=1e-6, atol=1e-8)


def test_step_size_insensitive(navion):
    tr = trim(navion, V0, 0.0)
    a = linearize(navion, tr, step=1e-4).A
    b = linearize(navion, tr, step=1e-6).A
    np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-8 * np.abs(a).max())


def test_input_matrix_elevator_column(navion_alpha0):
    """Z_de = -CLde qS/m, M_de = Cmde qSc/Iy + M_wdot Z_de (Nelson ch. 4)."""
    ac = navion_alpha0
    ss = linearize(ac, trim(ac, V0, 0.0))
    d, ref, ms = ac.aero.d, ac.reference, ac.mass.state(0.0)
    Q = 0.5 * Environment().density(0.0) * V0**2
    Zde = -d.controls["elevator"]["CL"] * Q * ref.area / ms.mass
    Mwd = d.Cmad * Q * ref.area * ref.chord**2 / (2 * ms.inertia[1, 1] * V0**2)
    Mde = d.controls["elevator"]["Cm"] * Q * ref.area * ref.chord / ms.inertia[1, 1] + Mwd * Zde
    j = ss.inputs.index("elevator")
    assert ss.B[ss.index("w"), j] == pytest.approx(Zde, rel=1e-6)
    assert ss.B[ss.index("q"), j] == pytest.approx(Mde, rel=1e-6)


def test_symmetric_aircraft_is_decoupled(navion):
    ss = linearize(navion, trim(navion, V0, 0.0))
    c = ss.coupling()
    assert c["norm"] < 1e-12
    assert ss.decoupled
    assert ss.longitudinal().states == ("u", "w", "q", "theta")
    assert ss.lateral().states == ("v", "p", "r", "phi", "psi")
    assert set(ss.longitudinal().inputs) == {"elevator", "throttle"}


def test_ixz_couples_roll_and_yaw_but_not_the_planes(navion):
    """Ixz enters p_dot and r_dot through Gamma = Ix Iz - Ixz^2 (Etkin & Reid ch. 4):
    p_dot = (Iz L + Ixz N)/Gamma; straight flight stays decoupled."""
    ms = navion.mass.state(0.0)
    Ix, Iy, Iz, Ixz = ms.inertia[0, 0], ms.inertia[1, 1], ms.inertia[2, 2], 200.0
    I = inertia_tensor(Ix, Iy, Iz, Ixz=Ixz)
    from flightdyn.mass import ConstantMass

    ac = dataclasses.replace(navion, mass=ConstantMass(ms.mass, ms.cg, I))
    tr = trim(ac, V0, 0.0)
    ss = linearize(ac, tr)
    ss0 = linearize(navion, trim(navion, V0, 0.0))
    assert ss.coupling()["norm"] < 1e-12
    # moments per unit state from the symmetric model (same aero): L = Ix * p_dot0, N = Iz * r_dot0
    G = Ix * Iz - Ixz**2
    for s in ("v", "p", "r"):
        L = Ix * ss0.A[ss0.index("p"), ss0.index(s)]
        N = Iz * ss0.A[ss0.index("r"), ss0.index(s)]
        assert ss.A[ss.index("p"), ss.index(s)] == pytest.approx((Iz * L + Ixz * N) / G, rel=1e-5)
        assert ss.A[ss.index("r"), ss.index(s)] == pytest.approx((Ixz * L + Ix * N) / G, rel=1e-5)


def test_ixz_in_a_turn_gives_the_inertial_coupling(navion):
    """In a steady turn q_dot = [(Iz - Ix) p r + Ixz (r^2 - p^2) + M]/Iy, and Cm has no p or
    r term, so dq_dot/dp = ((Iz - Ix) r0 - 2 Ixz p0)/Iy and dq_dot/dr = ((Iz - Ix) p0 +
    2 Ixz r0)/Iy exactly (the moment equations of Grant's thesis, eq. 2-53).  Cmad is set to zero here: with sideslip
    in the turn, alpha-dot depends on p and r kinematically (w_dot = ... - p v) and would add
    an aerodynamic part to these entries."""
    from flightdyn.mass import ConstantMass

    ms = navion.mass.state(0.0)
    Ix, Iy, Iz, Ixz = ms.inertia[0, 0], ms.inertia[1, 1], ms.inertia[2, 2], 200.0
    ac = dataclasses.replace(
        _with_derivatives(navion, Cmad=0.0), mass=ConstantMass(ms.mass, ms.cg, inertia_tensor(Ix, Iy, Iz, Ixz=Ixz))
    )
    tr = trim(ac, V0, 0.0, bank=np.radians(30))
    p0, _, r0 = tr.state[6:9]
    ss = linearize(ac, tr)
    assert ss.coupling()["norm"] > 1e-3
    assert not ss.decoupled
    q = ss.index("q")
    assert ss.A[q, ss.index("p")] == pytest.approx(((Iz - Ix) * r0 - 2 * Ixz * p0) / Iy, rel=1e-6)
    assert ss.A[q, ss.index("r")] == pytest.approx(((Iz - Ix) * p0 + 2 * Ixz * r0) / Iy, rel=1e-6)


class _AsymmetricAero:
    """The textbook model plus a rolling moment proportional to alpha (an asymmetric wing):
    Cl += Cl_alpha (alpha - alpha_ref)."""

    uses_alpha_dot = True

    def __init__(self, base, cl_alpha, alpha_ref):
        self.base, self.reference = base, base.reference
        self.cl_alpha, self.alpha_ref = cl_alpha, alpha_ref

    def coefficients(self, flow, controls):
        co = self.base.coefficients(flow, controls)
        return dataclasses.replace(co, Cl=co.Cl + self.cl_alpha * (np.asarray(flow.alpha) - self.alpha_ref))


def test_asymmetric_derivative_gives_the_expected_coupling(navion_alpha0):
    """dp_dot/dw = qSb Cl_alpha / (Ix u0) (alpha = atan(w/u)), and only that block appears."""
    ac0 = navion_alpha0
    cla = 0.05
    ac = dataclasses.replace(ac0, aero=_AsymmetricAero(ac0.aero, cla, 0.0))
    tr = trim(ac, V0, 0.0)
    assert abs(tr.alpha) < 1e-9
    ss = linearize(ac, tr)
    ms, ref = ac.mass.state(0.0), ac.reference
    Q = 0.5 * Environment().density(0.0) * V0**2
    expected = Q * ref.area * ref.span * cla / (ms.inertia[0, 0] * V0)
    assert ss.A[ss.index("p"), ss.index("w")] == pytest.approx(expected, rel=1e-5)
    assert ss.coupling()["A_lat_lon"] > 1e-3
    assert not ss.decoupled


def test_elevator_roll_derivative_couples_through_B(navion_alpha0):
    ac = _with_derivatives(
        navion_alpha0,
        controls={
            **navion_alpha0.aero.d.controls,
            "elevator": {**navion_alpha0.aero.d.controls["elevator"], "Cl": 0.02},
        },
    )
    ss = linearize(ac, trim(ac, V0, 0.0))
    ms, ref = ac.mass.state(0.0), ac.reference
    Q = 0.5 * Environment().density(0.0) * V0**2
    assert ss.B[ss.index("p"), ss.inputs.index("elevator")] == pytest.approx(
        Q * ref.area * ref.span * 0.02 / ms.inertia[0, 0], rel=1e-6
    )
    assert ss.coupling()["B_lat_lon"] > 1e-3


def test_inertia_rate_terms_of_a_time_varying_mass(navion):
    """Grant's thesis, eqs. 2-62/2-63: the rate block gains -I^-1 I_dot about a trim with w = 0."""
    ms = navion.mass.state(0.0)
    Idot = np.array([[30.0, 0.0, -8.0], [0.0, -20.0, 0.0], [-8.0, 0.0, 12.0]])
    tv = PrescribedInertia(ms.mass, ms.cg, lambda t: ms.inertia, lambda t: Idot)
    ac = dataclasses.replace(navion, mass=tv)
    tr = trim(navion, V0, 0.0)
    ss0 = linearize(navion, tr)
    ss = linearize(ac, tr, t=0.5)
    assert ss.time_varying and ss.t == 0.5
    rates = [ss.index(s) for s in ("p", "q", "r")]
    dA = ss.A[np.ix_(rates, rates)] - ss0.A[np.ix_(rates, rates)]
    np.testing.assert_allclose(dA, -np.linalg.solve(ms.inertia, Idot), rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(dA, inertia_rate_terms(ac), rtol=1e-6, atol=1e-9)
    # everything else unchanged
    other = np.ones_like(ss.A, dtype=bool)
    other[np.ix_(rates, rates)] = False
    np.testing.assert_allclose(ss.A[other], ss0.A[other], rtol=1e-9, atol=1e-9)


def test_outputs_C_and_D(navion):
    tr = trim(navion, V0, 0.0)
    ss = linearize(navion, tr, outputs=("alpha", "nz", "q"))
    assert ss.C.shape == (3, len(ss.states)) and ss.D.shape == (3, len(ss.inputs))
    # alpha = atan(w/u): d alpha/dw = u/V^2
    u, w = tr.state[3], tr.state[5]
    assert ss.C[0, ss.index("w")] == pytest.approx(u / (u * u + w * w), rel=1e-6)
    assert ss.C[2, ss.index("q")] == pytest.approx(1.0)
    # normal load factor per elevator: -Z_de m / W  (Nelson: nz = -Z/W)
    assert ss.D[1, ss.inputs.index("elevator")] == pytest.approx(
        -ss.B[ss.index("w"), ss.inputs.index("elevator")] / 9.80665, rel=1e-3
    )


def test_bad_arguments(navion):
    tr = trim(navion, V0, 0.0)
    with pytest.raises(InputError, match="inputs"):
        linearize(navion, tr, inputs=("flaperon",))
    with pytest.raises(InputError, match="outputs"):
        linearize(navion, tr, outputs=("gforce",))
    with pytest.raises(InputError, match="step"):
        linearize(navion, tr, step=0.0)
    with pytest.raises(InputError, match="velocity"):
        linearize(navion, tr, velocity="polar")


def test_json_dict(navion):
    d = linearize(navion, trim(navion, V0, 0.0)).to_dict()
    assert d["states"][0] == "u" and len(d["A"]) == 9 and len(d["B"][0]) == 4
    assert d["decoupled"] is True


class _MorphingAero:
    """Textbook aero plus two configuration (morphing) variables, seed-002 style: an
    asymmetric one giving a rolling moment, Cl += k_l * d_asym, and a symmetric one adding
    drag, CD += k_d * d_sym (as a body-axis CX change at small alpha)."""

    uses_alpha_dot = True

    def __init__(self, base, k_l=0.02, k_d=0.01):
        self.base, self.reference, self.k_l, self.k_d = base, base.reference, k_l, k_d

    def coefficients(self, flow, controls):
        co = self.base.coefficients(flow, controls)
        d_asym = np.asarray(flow.config.get("d_asym", 0.0))
        d_sym = np.asarray(flow.config.get("d_sym", 0.0))
        a = np.asarray(flow.alpha)
        dCD = self.k_d * d_sym
        return dataclasses.replace(
            co, Cl=co.Cl + self.k_l * d_asym, CX=co.CX - dCD * np.cos(a), CZ=co.CZ - dCD * np.sin(a)
        )


def test_configuration_variables_as_inputs(navion):
    ac = dataclasses.replace(navion, aero=_MorphingAero(navion.aero))
    tr = trim(ac, V0, 0.0, config={"d_asym": 0.1, "d_sym": 0.0})
    assert tr.config == {"d_asym": 0.1, "d_sym": 0.0}
    assert tr.controls["aileron"] != 0.0  # the aileron holds the asymmetry
    ss = linearize(ac, tr, inputs=("elevator", "aileron", "rudder", "throttle", "d_asym"))
    ms, ref = ac.mass.state(0.0), ac.reference
    qS = 0.5 * Environment().density(0.0) * V0**2 * ref.area
    assert ss.B[ss.index("p"), ss.inputs.index("d_asym")] == pytest.approx(
        qS * ref.span * 0.02 / ms.inertia[0, 0], rel=1e-6
    )
    with pytest.raises(InputError, match="configuration"):
        linearize(ac, tr, inputs=("d_wing",))


def test_morphing_states_and_rate_inputs(navion):
    """A configuration variable as a state driven by its rate: A gets its aerodynamic
    column (dp_dot/d(d_asym) = qSb k_l / Ix), B the integrator entry and, with an inertia
    sensitivity, -I^-1 (dI/d(config)) omega0 (zero about straight flight, not in a turn)."""
    ac = dataclasses.replace(navion, aero=_MorphingAero(navion.aero))
    tr = trim(ac, V0, 0.0, config={"d_asym": 0.0, "d_sym": 0.0})
    ss = linearize(ac, tr, morphing=("d_asym",))
    assert ss.states[-1] == "d_asym" and ss.inputs[-1] == "d_asym_rate"
    ms, ref = ac.mass.state(0.0), ac.reference
    qS = 0.5 * Environment().density(0.0) * V0**2 * ref.area
    k = ss.index("d_asym")
    assert ss.A[ss.index("p"), k] == pytest.approx(qS * ref.span * 0.02 / ms.inertia[0, 0], rel=1e-6)
    assert ss.B[k, -1] == 1.0 and np.all(ss.B[:k, -1] == 0.0)
    assert np.all(ss.A[k] == 0.0)
    # with an inertia sensitivity, in a turn
    dI = np.diag([5.0, 0.0, -5.0])

    class Sens:
        time_varying = False

        def state(self, t):
            return ms

        def inertia_sensitivity(self, name, t):
            return dI

    ac2 = dataclasses.replace(ac, mass=Sens())
    trt = trim(ac2, V0, 0.0, bank=np.radians(30), config={"d_asym": 0.0})
    sst = linearize(ac2, trt, morphing=("d_asym",))
    w0 = trt.state[6:9]
    rows = [sst.index(r) for r in ("p", "q", "r")]
    np.testing.assert_allclose(sst.B[rows, -1], -np.linalg.solve(ms.inertia, dI @ w0), rtol=1e-12)
    with pytest.raises(InputError, match="morphing"):
        linearize(ac, tr, morphing=("d_wing",))


def test_input_at_its_limit_gets_a_one_sided_difference(navion):
    """Throttle trimmed at 0 (a glide): the central difference would straddle the throttle
    clip and halve dT/d(throttle); the one-sided one matches the slope just inside."""
    from flightdyn.analysis.linearize import linearize
    from flightdyn.analysis.trim import trim

    tr = trim(navion, 55.0, 1000.0)
    at_zero = {"state": tr.state, "controls": {**tr.controls, "throttle": 0.0}}
    inside = {"state": tr.state, "controls": {**tr.controls, "throttle": 1e-3}}
    b0 = linearize(navion, at_zero).B
    b1 = linearize(navion, inside).B
    j = list(linearize(navion, at_zero).inputs).index("throttle")
    i = 0  # u
    assert b0[i, j] == pytest.approx(b1[i, j], rel=1e-3)
