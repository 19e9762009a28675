"""Dynamic stability of the steady spins of model A: the 6-DOF model linearised about each spin.

What is checked (physics, not our own numbers):

* the state linearised about is an equilibrium of the reduced 6-DOF equations: the steady
  helical spin has z_dot ~ 0 (z = u, v, w, p, q, r, phi, theta) while the wings-level
  rotary-balance state has exactly the unbalanced horizontal force m Omega^2 R and rolling
  moment C_l that its own balance leaves out (so it is not one);
* the eigenvalues do not depend on the finite-difference step (1e-4 ... 1e-6 agree to 1e-6 1/s),
  which is what the stability tolerance STABILITY_TOL = 1e-3 1/s is set against;
* the spins the 6-DOF flight of ``simulate_spin_entry`` settles on (tails 3, 4, 5, pro-spin
  controls) come out linearly stable;
* a spin flagged linearly unstable, perturbed along its unstable eigenvector and flown in the
  simulator, diverges at the predicted rate; the settled spin of tail 4, perturbed by a gust-like
  change of alpha and beta, decays at the rate and frequency of its least-damped root.

Tolerances of the rate checks (1 % of the predicted rate, and of the frequency, for the modal
coordinate; 10 % of the rate for the raw deviation norm): the simulator integrates the same equations that were linearised, so the
differences come from (i) RK4 truncation, (lambda dt)^4/120 < 1e-7 relative at the steps
used; (ii) the nonlinear terms, of the order of the perturbation (< 2e-3 rad here, which also
keeps it inside one cell of the rotary table's 2.5 deg x 0.05 grid, where the bilinear
interpolation is smooth); (iii) for the raw norm only, the other modes still present in the
fitting window.  1 % bounds (i)+(ii) with margin; 10 % bounds (iii) for the windows chosen
(the next-slowest root decays at least 2.4 times faster).
"""

from __future__ import annotations

import numpy as np
import pytest

from flightdyn.analysis.spin.entry import simulate_spin_entry
from flightdyn.analysis.spin.equilibrium import find_spin_modes_model, model_residuals
from flightdyn.analysis.spin.helical import find_helical_spins
from flightdyn.analysis.spin.mass import mass_data
from flightdyn.analysis.spin.stability import (
    SPIN_STATES,
    STABILITY_TOL,
    constant_density_environment,
    helical_state,
    helical_with_linear_stability,
    linear_spin_stability,
    spin_state,
    stationarity_residual,
    wings_level_state,
)
from flightdyn.dynamics import initial_state
from flightdyn.io.files import load_aircraft
from flightdyn.simulation import StopCriteria, simulate

PRO = {"elevator": np.radians(-25.0), "rudder": np.radians(-25.0), "aileron": 0.0}
RHO = 1.225


@pytest.fixture(scope="module")
def aircraft():
    return {t: load_aircraft("model-a", tail=t) for t in (3, 4, 5)}


@pytest.fixture(scope="module")
def flights(aircraft):
    """The pro-spin entry of tests/test_spin_rotary.py (32 s, dt 0.02 s), tails 3, 4, 5."""
    return {t: simulate_spin_entry(aircraft[t], duration=32.0, recovery_time=25.0, dt=0.02) for t in (3, 4, 5)}


CASES = [(3, None), (3, PRO), (4, PRO), (5, None), (5, PRO)]


def _key(tail, controls):
    return tail, "pro" if controls else "zero"


@pytest.fixture(scope="module")
def helical(aircraft):
    """Steady helical spins of the rotary model from a 3 x 4 grid of seeds (it finds the same
    spins as the default 14 x 7 grid of find_helical_spins, at a tenth of the cost)."""
    return {
        _key(t, c): find_helical_spins(
            aircraft[t].aero,
            mass_data(aircraft[t]),
            c,
            RHO,
            alpha_seeds_deg=(25, 40, 70),
            omega_seeds=(0.15, 0.3, 0.5, 0.9),
        )
        for t, c in CASES
    }


def _z(x):
    """Reduced state (SPIN_STATES order) of a 13-state vector."""
    from flightdyn.frames import quat_to_euler

    phi, th, _ = (float(np.ravel(v)[0]) for v in quat_to_euler(np.asarray(x)[None, 9:13]))
    u, v, w, p, q, r = x[3:9]
    return np.array([u, w, q, th, v, p, r, phi])


def _x(z, altitude):
    g = dict(zip(SPIN_STATES, z))
    return initial_state(
        altitude=altitude, u=g["u"], v=g["v"], w=g["w"], p=g["p"], q=g["q"], r=g["r"], phi=g["phi"], theta=g["theta"]
    )


def _fly_from(ac, z, controls, rho, duration, dt, altitude=3000.0):
    ctl = {c: 0.0 for c in ac.controls}
    ctl.update(controls or {})
    run = simulate(
        ac,
        duration=duration,
        dt=dt,
        x0=_x(z, altitude),
        controls=ctl,
        env=constant_density_environment(rho),
        stop=StopCriteria(altitude_min=-1e6, rate_max=50.0),
    )
    h = run.history
    return h.t, np.stack([h[n] for n in SPIN_STATES], axis=1)


def _scale(z0):
    """Dimensionless deviations: velocities over the airspeed, rates over the spin rate, angles in rad."""
    V = np.linalg.norm(z0[[0, 1, 4]])
    Om = np.linalg.norm(z0[[2, 5, 6]])
    return np.array([V, V, Om, 1.0, V, Om, Om, 1.0])


# -- the point of the linearisation ------------------------------------------------------------
@pytest.mark.parametrize("tail, controls", CASES)
def test_wings_level_state_is_not_stationary_the_helical_spin_is(aircraft, helical, tail, controls):
    ac = aircraft[tail]
    md = mass_data(ac)
    env = constant_density_environment(RHO)
    eqs = find_spin_modes_model(ac.aero, md, controls, RHO, d_alpha=2.0, d_omega=0.02)
    assert eqs
    for e in eqs:
        r = stationarity_residual(ac, wings_level_state(e), controls, env)
        # the translational residual is the horizontal force the wings-level balance leaves over:
        # none along the (vertical) velocity, the centripetal force m Omega^2 R it reports in the
        # plane of symmetry, and the side force across it
        a = np.radians(e.alpha_deg)
        along = r["u_dot"] * np.cos(a) + r["w_dot"] * np.sin(a)
        normal = -r["u_dot"] * np.sin(a) + r["w_dot"] * np.cos(a)
        qS = 0.5 * RHO * e.descent_speed**2 * ac.reference.area
        CY = float(model_residuals(ac.aero, md, a, e.omega, controls, RHO)[2]["CY"])
        assert abs(along) < 1e-9 * 9.81
        assert normal == pytest.approx(-(e.spin_rate**2) * e.spin_radius, rel=1e-9)
        assert r["v_dot"] == pytest.approx(qS * CY / md.mass, rel=1e-9)
        # the pitch and yaw balances hold; what is left is the rolling moment C_l
        I = ac.mass.state(0.0).inertia
        Iw = I @ np.array([r["p_dot"], r["q_dot"], r["r_dot"]])
        qSb = 0.5 * RHO * e.descent_speed**2 * ac.reference.area * ac.reference.span
        assert Iw[0] == pytest.approx(qSb * e.Cl_residual, rel=1e-6, abs=1e-6 * qSb)
        assert abs(Iw[1]) < 1e-6 * qSb and abs(Iw[2]) < 1e-6 * qSb
        assert r["accel_g"] > 0.05  # far from stationary (0.3-3 g for model A)
    # the steady helical spins are stationary in all eight states
    hel = helical[_key(tail, controls)]
    assert hel
    for h in hel:
        r = stationarity_residual(ac, helical_state(h), controls, env)
        assert r["max"] < 1e-9, r


def test_eigenvalues_do_not_depend_on_the_difference_step(aircraft, helical):
    """Numerical uncertainty of the eigenvalues << STABILITY_TOL (the reason for its size)."""
    for tail, ctl in CASES:
        ac = aircraft[tail]
        for h in helical[_key(tail, ctl)]:
            lam = [
                linear_spin_stability(ac, helical_state(h), ctl, RHO, step=s).eigenvalues for s in (1e-4, 1e-5, 1e-6)
            ]
            spread = max(np.abs(lam[0] - lam[1]).max(), np.abs(lam[2] - lam[1]).max())
            assert spread < 1e-6 < STABILITY_TOL / 100, (tail, h.alpha_deg, spread)


def test_spin_modes_json_carries_the_linear_assessment(capsys):
    import json

    from flightdyn.cli import main

    assert main(["spin-modes", "model-a", "--tail", "3", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assessed = [e for e in d["equilibria"] if e["stable_linear"] is not None]
    assert assessed
    for e in assessed:
        re = np.array([ev[0] for ev in e["eigenvalues"]])
        assert len(re) == len(SPIN_STATES)
        assert e["unstable_roots"] == int(np.sum(re > STABILITY_TOL))
        assert e["stable_linear"] is (e["unstable_roots"] == 0)
        assert isinstance(e["stable"], bool)  # the slope criterion stays
        ld = e["least_damped"]
        osc = [ev for ev in e["eigenvalues"] if ev[1] > 0]
        assert ld["zeta"] == pytest.approx(min(-a / np.hypot(a, b) for a, b in osc))
        assert ld["frequency"] > 0 and ld["period"] == pytest.approx(2 * np.pi / ld["frequency"])
        assert e["linear_point"]["residual"]["max"] < 1e-9
        assert e["wings_level_residual"]["accel_g"] > 0.05
        # a statically divergent pitch balance (dF1/dalpha > 0) is a real divergence of the 6-DOF model
        if e["dF1_dalpha"] > 0:
            assert any(a > STABILITY_TOL and b == 0.0 for a, b in e["eigenvalues"])


# -- the flown spins ----------------------------------------------------------------------------
@pytest.mark.parametrize("tail", [3, 4, 5])
def test_the_spin_the_flight_settles_on_is_linearly_stable(flights, tail):
    r = flights[tail]
    w, h = r.window, r.helical
    assert w["alpha_deg_std"] < 3.0 and w["omega_std"] < 0.03 and w["omega_mean"] > 0.05  # a steady right spin
    assert h is not None and abs(h["d_alpha_deg"]) < 1.5 and abs(h["d_omega"]) < 0.01  # ... on this helix
    assert h["linear_point"]["residual"]["max"] < 1e-9
    assert h["stable_linear"] is True and h["unstable_roots"] == 0
    assert max(ev[0] for ev in h["eigenvalues"]) < -STABILITY_TOL


def _unstable_spins(aircraft, helical):
    out = []
    for tail, ctl in CASES:
        for h in helical[_key(tail, ctl)]:
            h = helical_with_linear_stability(aircraft[tail], h, ctl, RHO)
            if not h.stable_linear:
                out.append((tail, ctl, h))
    return out


def test_an_unstable_spin_diverges_at_the_predicted_rate(aircraft, helical):
    """Every linearly unstable helical spin found (sea level), flown from its unstable eigenvector."""
    cases = _unstable_spins(aircraft, helical)
    assert cases, "no linearly unstable spin to check (use the decay check only)"
    for tail, ctl, h in cases:
        ac = aircraft[tail]
        lin = h.linear
        A = lin.state_space.A
        lam, V = np.linalg.eig(A)
        k = int(np.argmax(lam.real))
        assert abs(lam[k].imag) < 1e-9  # a real divergence here
        z0 = _z(helical_state(h))
        sc = _scale(z0)
        v = np.real(V[:, k])
        dz = 1e-6 * v / np.abs(v / sc).max()  # 1e-6 of airspeed / spin rate / rad
        T = np.log(1e3) / lam[k].real  # grows to 1e-3
        dt = min(0.01, 0.05 / np.abs(lam).max())
        t, Z = _fly_from(ac, z0 + dz, ctl, RHO, T, dt)
        D = Z - z0
        eta = np.linalg.solve(V, D.T)[k]  # modal coordinate (left eigenvector)
        sel = t >= 0.2 * T
        rate = np.polyfit(t[sel], np.log(np.abs(eta[sel].real)), 1)[0]
        assert rate == pytest.approx(lam[k].real, rel=0.01), (tail, h.alpha_deg, rate, lam[k])
        n = np.linalg.norm(D / sc, axis=1)
        assert n[-1] > 300 * n[0]  # it does leave the equilibrium
        rate_n = np.polyfit(t[sel], np.log(n[sel]), 1)[0]
        assert rate_n == pytest.approx(lam[k].real, rel=0.10), (tail, h.alpha_deg, rate_n, lam[k])


def test_the_settled_spin_decays_at_its_least_damped_rate(aircraft, flights):
    """Tail 4, pro-spin, at the flight's density: a gust-like 0.1 deg change of alpha and of
    beta decays at the real part and oscillates at the frequency of the dominant root."""
    r = flights[4]
    hd = r.helical
    rho = r.window["rho"]
    ac = aircraft[4]
    x0 = spin_state(
        *np.radians([hd["alpha_deg"], hd["beta_deg"], hd["theta_deg"], hd["phi_deg"], hd["spin_rate_deg_s"]]),
        hd["airspeed"],
    )
    lin = linear_spin_stability(ac, x0, PRO, rho)
    assert lin.stable
    lam, V = np.linalg.eig(lin.state_space.A)
    k = int(np.argmax(lam.real + 1e-12 * lam.imag))  # the dominant root, Im > 0 of its pair
    dom = lin.dominant["eigenvalue"]
    assert lam[k].real == pytest.approx(dom[0]) and abs(lam[k].imag) == pytest.approx(dom[1])
    # the perturbation: the air velocity turned by 0.1 deg in alpha and in beta, rates and attitude unchanged
    a, b = np.radians(hd["alpha_deg"] + 0.1), np.radians(hd["beta_deg"] + 0.1)
    Vt = hd["airspeed"]
    z0 = _z(x0)
    zp = z0.copy()
    zp[[0, 1, 4]] = Vt * np.cos(a) * np.cos(b), Vt * np.sin(a) * np.cos(b), Vt * np.sin(b)
    T = 24.0
    t, Z = _fly_from(ac, zp, PRO, rho, T, 0.01)
    D = Z - z0
    eta = np.linalg.solve(V, D.T)[k]
    sel = t >= 2.0
    rate = np.polyfit(t[sel], np.log(np.abs(eta[sel])), 1)[0]
    freq = np.polyfit(t[sel], np.unwrap(np.angle(eta[sel])), 1)[0]
    assert rate == pytest.approx(lam[k].real, rel=0.01), (rate, lam[k])
    assert abs(freq) == pytest.approx(abs(lam[k].imag), rel=0.01), (freq, lam[k])
    # the raw deviation, without eigenvectors: the peaks of its norm over the last 12 s (one per
    # period of the dominant root) decay at its rate
    n = np.linalg.norm(D / _scale(z0), axis=1)
    late = t >= T - 12.0
    period = 2 * np.pi / abs(lam[k].imag)
    edges = np.arange(T - 12.0, T + 1e-9, period)
    peaks_t = [
        t[late][(t[late] >= e0) & (t[late] < e0 + period)][
            np.argmax(n[late][(t[late] >= e0) & (t[late] < e0 + period)])
        ]
        for e0 in edges[:-1]
    ]
    peaks = [n[np.searchsorted(t, tp)] for tp in peaks_t]
    rate_n = np.polyfit(peaks_t, np.log(peaks), 1)[0]
    assert rate_n == pytest.approx(lam[k].real, rel=0.10), (rate_n, lam[k])
