"""Vortex lattice against closed-form theory and a published worked example.

References
----------
* Prandtl lifting-line theory, elliptic loading: CL_alpha = 2 pi AR / (AR + 2) and
  CDi = CL^2 / (pi AR) (Anderson, Fundamentals of Aerodynamics, 5th ed., eqs. 5.43, 5.70).
  Lifting-line theory is the large-aspect-ratio limit of lifting-surface theory, so the
  lift slope is compared at AR = 200 and the approach to it is shown for AR 8 ... 200.
* Bertin & Cummings, Aerodynamics for Engineers, 4th ed. (2002), Example 7.2: untapered
  wing, AR 5, 45 deg sweep, one chordwise row of 4 horseshoes per semispan (bound leg on the
  quarter chord, control points on the three-quarter chord, legs parallel to x):
  Gamma_n / (4 pi b U alpha) = 0.0273, 0.0287, 0.0286, 0.0250 and CL = 0.0601 alpha (deg),
  i.e. CL_alpha = 3.443 per radian.
* Biot-Savart: a straight segment induces Gamma/(4 pi h) (cos b1 - cos b2); an infinite
  line Gamma/(2 pi h), a semi-infinite one half of that in its end plane (Katz & Plotkin,
  Low-Speed Aerodynamics, 2nd ed., ch. 2, Biot-Savart law).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flightdyn.aero import vlm as V
from flightdyn.aero.vlm import (
    DEG,
    Geometry,
    Section,
    Surface,
    VortexLattice,
    chordwise_spacing,
    horseshoe_velocity,
    kernel,
    spanwise_spacing,
)


def elliptic_wing(AR: float, nsec: int, n_chord: int, c0: float = 1.0) -> Geometry:
    """Flat elliptic planform, straight quarter-chord line; sections at y = b/2 sin(theta)
    (so strips are cosine-spaced across the span), one strip per section interval."""
    b = AR * math.pi * c0 / 4.0
    th = np.linspace(0.0, math.pi / 2, nsec)
    ys = b / 2 * np.sin(th)
    cs = c0 * np.cos(th)
    cs[-1] = 1e-3 * c0  # a chord must be positive
    secs = tuple(Section(leading_edge=(-0.25 * c, y, 0.0), chord=c, n_span=1, s_space=0.0) for y, c in zip(ys, cs))
    S = 2 * float(np.sum(np.diff(ys) * (cs[:-1] + cs[1:]) / 2))
    srf = Surface("wing", secs, n_chord=n_chord, c_space=1.0, y_duplicate=0.0)
    return Geometry((srf,), sref=S, cref=S / b, bref=b)


def _solve(g, alpha=2 * DEG):
    return VortexLattice(g).solve(alpha=alpha)


def test_elliptic_induced_drag_converges_to_lifting_line():
    """CDi (Trefftz) / (CL^2 / pi AR) -> 1 with refinement; the error at least halves per doubling."""
    errs = []
    for nsec in (17, 33, 65, 129):
        g = elliptic_wing(8.0, nsec, 2)
        r = _solve(g)
        AR = g.bref**2 / g.sref
        errs.append(abs(r.CDi_trefftz / (r.CL_trefftz**2 / (math.pi * AR)) - 1.0))
    assert all(b < a for a, b in zip(errs, errs[1:])), errs
    ratios = [a / b for a, b in zip(errs, errs[1:])]
    assert all(q > 1.8 for q in ratios), ratios  # at least first-order convergence
    assert errs[-1] < 0.01


def test_elliptic_lift_slope_approaches_lifting_line_at_large_aspect_ratio():
    devs = []
    for AR in (8.0, 20.0, 50.0, 200.0):
        g = elliptic_wing(AR, 65, 2)
        r = _solve(g)
        ARr = g.bref**2 / g.sref
        ll = 2 * math.pi * ARr / (ARr + 2)
        devs.append(r.derivatives["CLa"] / ll - 1.0)
    # lifting-surface effects make the slope smaller than lifting line, less so as AR grows
    assert all(d < 0 for d in devs), devs
    assert all(abs(b) < abs(a) for a, b in zip(devs, devs[1:])), devs
    assert abs(devs[-1]) < 2e-3, devs


def test_elliptic_loading_is_elliptic():
    """Span loading of the elliptic planform follows sqrt(1 - (2y/b)^2)."""
    g = elliptic_wing(20.0, 65, 2)
    r = _solve(g)
    sp = r.span
    right = sp.y > 0
    y = sp.y[right]
    ell = np.sqrt(1 - (2 * y / g.bref) ** 2)
    scale = np.sum(sp.gamma[right] * ell) / np.sum(ell * ell)
    assert np.max(np.abs(sp.gamma[right] - scale * ell)) < 0.01 * scale


def test_bertin_cummings_swept_wing_example():
    c, b = 1.0, 5.0
    secs = (Section((0.0, 0.0, 0.0), c, n_span=4, s_space=0.0), Section((b / 2 * math.tan(45 * DEG), b / 2, 0.0), c))
    g = Geometry((Surface("wing", secs, n_chord=1, c_space=0.0, y_duplicate=0.0),), sref=b * c, cref=c, bref=b)
    alpha = 1 * DEG
    r = VortexLattice(g).solve(alpha=alpha)
    gam = r.gamma[:4] / (4 * math.pi * b * alpha)  # U = 1
    np.testing.assert_allclose(gam, [0.0273, 0.0287, 0.0286, 0.0250], atol=5e-5)
    assert r.derivatives["CLa"] * DEG == pytest.approx(0.0601, abs=5e-5)
    assert r.derivatives["CLa"] == pytest.approx(3.443, abs=3e-3)


def test_biot_savart_limits():
    # long segment along y: at distance h from its middle -> Gamma / (2 pi h)
    # horseshoe with bound leg from (0,-L,0) to (0,L,0), point a distance h ahead of its
    # middle: bound leg 2L/(h R), legs -2L/(R (R + h)) (all over 4 pi), R = sqrt(L^2 + h^2)
    L, h = 100.0, 0.7
    A = np.array([[0.0, -L, 0.0]])
    B = np.array([[0.0, L, 0.0]])
    R = math.hypot(L, h)
    v = horseshoe_velocity(np.array([[-h, 0.0, 0.0]]), A, B)[0, 0]
    assert v[2] == pytest.approx((2 * L / (h * R) - 2 * L / (R * (R + h))) / (4 * math.pi), rel=1e-12)
    assert abs(v[0]) < 1e-15 and abs(v[1]) < 1e-15
    # far from the legs the bound leg alone tends to the infinite-line value 1/(2 pi h)
    assert 2 * L / (h * R) / (4 * math.pi) == pytest.approx(1 / (2 * math.pi * h), rel=1e-4)
    # semi-infinite legs seen from their end plane: half the infinite value each
    vv = horseshoe_velocity(np.array([[0.0, 0.5, 0.0]]), np.array([[0.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]]))[0, 0]
    # point midway between the two legs on the bound line: both legs give 1/(4 pi 0.5) down
    assert vv[2] == pytest.approx(-2 * (1 / (4 * math.pi * 0.5)), rel=1e-12)
    assert np.all(np.isfinite(vv))


def test_point_on_a_filament_gets_nothing_from_it():
    A = np.array([[0.0, 0.0, 0.0]])
    B = np.array([[0.0, 1.0, 0.0]])
    on = np.array([[0.0, 0.5, 0.0], [0.0, 0.0, 0.0], [3.0, 1.0, 0.0]])
    v = horseshoe_velocity(on, A, B)
    assert np.all(np.isfinite(v))


@pytest.mark.skipif(not kernel.AVAILABLE, reason="numba not installed: compiled kernel not used")
def test_compiled_kernel_matches_numpy_reference():
    rng = np.random.default_rng(3)
    P = rng.normal(size=(40, 3))
    A = rng.normal(size=(30, 3))
    B = A + rng.normal(scale=0.3, size=(30, 3))
    cs = np.r_[np.zeros(15, int), np.ones(15, int)]
    cp = rng.integers(0, 2, 40)
    for core in (None, np.full(30, 0.2)):
        out = []
        for compiled in (True, False):
            V.USE_COMPILED = compiled
            try:
                out.append(horseshoe_velocity(P, A, B, 0.8, ((1, 0.0, -1.0), (2, -0.3, -1.0)), core, cp, cs))
            finally:
                V.USE_COMPILED = True
        np.testing.assert_allclose(out[0], out[1], rtol=1e-10, atol=1e-12)


@pytest.mark.skipif(not kernel.AVAILABLE, reason="numba not installed: compiled kernel not used")
def test_use_compiled_switch_of_the_package_selects_the_kernel(monkeypatch):
    """``flightdyn.aero.vlm.USE_COMPILED`` decides which path the solver takes (so the
    comparison above compares two different paths)."""
    calls = []
    compiled = kernel.velocities
    monkeypatch.setattr(kernel, "velocities", lambda *a: (calls.append(1), compiled(*a))[1])
    P, A, B = [[0.5, 0.5, 0.0]], [[0.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]]
    monkeypatch.setattr(V, "USE_COMPILED", False)
    horseshoe_velocity(P, A, B)
    assert calls == []
    monkeypatch.setattr(V, "USE_COMPILED", True)
    horseshoe_velocity(P, A, B)
    assert calls == [1]


def test_spacing_closed_forms():
    e, yc = spanwise_spacing(6, 1.0)  # cosine: (1 - cos(pi t))/2
    np.testing.assert_allclose(e, 0.5 * (1 - np.cos(np.pi * np.arange(7) / 6)))
    np.testing.assert_allclose(yc, 0.5 * (1 - np.cos(np.pi * (np.arange(6) + 0.5) / 6)))
    e, xv, xc = chordwise_spacing(5, 0.0)  # equal: 1/4 and 3/4 points
    np.testing.assert_allclose(xv, (np.arange(5) + 0.25) / 5)
    np.testing.assert_allclose(xc, (np.arange(5) + 0.75) / 5)
    e, xv, xc = chordwise_spacing(5, 3.0)
    np.testing.assert_allclose(xc, (np.arange(5) + 0.75) / 5)


def test_flat_plate_two_dimensional_limit():
    """A very long rectangular wing has a mid-span section lift slope near 2 pi."""
    secs = (Section((0, 0, 0), 1.0), Section((0, 500.0, 0), 1.0))
    g = Geometry(
        (Surface("w", secs, n_chord=6, c_space=1.0, n_span=40, s_space=-2.0, y_duplicate=0.0),),
        sref=1000.0,
        cref=1.0,
        bref=1000.0,
    )
    r = VortexLattice(g).solve(alpha=1 * DEG)
    mid = np.argmin(np.abs(r.span.y))
    assert r.span.cl[mid] / DEG == pytest.approx(2 * math.pi, rel=3e-3)


def test_derivatives_match_finite_differences_of_the_solution():
    from dataclasses import replace
    from flightdyn.aero.vlm import read_avl
    from pathlib import Path

    g = read_avl(Path(__file__).parent / "data" / "avl" / "plane_component.avl")
    # header CDp is a constant added along the wind (left out of derivatives, as in AVL)
    vl = VortexLattice(replace(g, cdp=0.0))
    st = dict(alpha=4 * DEG, beta=3 * DEG, p=0.03, q=0.01, r=-0.02)
    r0 = vl.solve(**st)
    h = 1e-6
    for var, key in (("alpha", "a"), ("beta", "b"), ("p", "p"), ("q", "q"), ("r", "r")):
        up = vl.solve(**{**st, var: st[var] + h})
        dn = vl.solve(**{**st, var: st[var] - h})
        for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn"):
            fd = (getattr(up, c) - getattr(dn, c)) / (2 * h)
            assert r0.derivatives[c + key] == pytest.approx(fd, rel=1e-5, abs=1e-7), (c, key)
    for i, name in enumerate(vl.lattice.control_names):
        up = vl.solve(**st, controls={name: 1e-4 * DEG})
        dn = vl.solve(**st, controls={name: -1e-4 * DEG})
        for c in ("CL", "Cl", "Cm", "Cn"):
            fd = (getattr(up, c) - getattr(dn, c)) / (2e-4 * DEG)
            assert r0.controls[name][c] == pytest.approx(fd, rel=1e-5, abs=1e-7), (name, c)


def test_symmetric_wing_has_no_lateral_force_at_zero_sideslip():
    from flightdyn.aero.vlm import read_avl
    from pathlib import Path

    r = VortexLattice(read_avl(Path(__file__).parent / "data" / "avl" / "tapered_swept.avl")).solve(alpha=5 * DEG)
    assert abs(r.CY) < 1e-12 and abs(r.Cl) < 1e-12 and abs(r.Cn) < 1e-12
    assert r.derivatives["Clb"] < 0  # dihedral effect of a dihedral wing
    assert r.derivatives["Clp"] < 0  # roll damping
    assert r.derivatives["Cmq"] < 0


def test_morphing_joint_sweep_moves_neutral_point_aft_and_lowers_lift_slope():
    """Grant's variable-sweep wing: sweeping the joints back moves the neutral point aft
    and lowers the lift slope (swept-wing theory: the normal-to-span flow shrinks with cos)."""
    from dataclasses import replace

    secs = (Section((0, 0, 0), 0.15), Section((0, 0.1, 0), 0.14), Section((0, 0.35, 0), 0.10))
    wing = Surface("wing", secs, n_chord=6, c_space=1.0, n_span=16, s_space=-2.0, y_duplicate=0.0)
    g = Geometry((wing,), sref=0.08, cref=0.13, bref=0.7, xyz_ref=(0.04, 0, 0))
    base = VortexLattice(g).solve(alpha=2 * DEG)
    swept = wing.with_joint_sweep(0, 10 * DEG).with_joint_sweep(1, 20 * DEG)
    tip = np.asarray(swept.sections[2].leading_edge)
    elbow = np.asarray(swept.sections[1].leading_edge)
    assert elbow == pytest.approx([0.1 * math.sin(10 * DEG), 0.1 * math.cos(10 * DEG), 0.0])
    assert np.linalg.norm(tip - elbow) == pytest.approx(0.25)  # segment lengths kept
    assert math.degrees(math.atan2(tip[0] - elbow[0], tip[1] - elbow[1])) == pytest.approx(30.0)
    r = VortexLattice(g.replace_surface("wing", swept)).solve(alpha=2 * DEG)
    assert r.Xnp > base.Xnp
    assert r.derivatives["CLa"] < base.derivatives["CLa"]
    # asymmetric sweep (right wing only, left unchanged) couples roll and yaw into symmetric flight
    left = replace(
        wing,
        name="left",
        y_duplicate=None,
        sections=tuple(s.moved((s.leading_edge[0], -s.leading_edge[1], 0.0)) for s in secs),
    )
    right = replace(wing.with_joint_sweep(1, 25 * DEG), name="right", y_duplicate=None)
    ra = VortexLattice(Geometry((right, left), sref=0.08, cref=0.13, bref=0.7)).solve(alpha=2 * DEG)
    assert abs(ra.Cl) > 1e-4 and abs(ra.Cn) > 1e-6
