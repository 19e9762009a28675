"""Aerodynamics of the morphing MAV over its configuration space and the vehicle as an
aircraft (Grant, *Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft*, M.S.
thesis, University of Florida, 2009, sec. 3.3 and Tables 3-2 to 3-6): the rescaling to one
reference against a lattice solved with that reference, the mirror symmetry, zero coupling
of symmetric configurations and the signs of an asymmetric one, the table against the
direct lattice model at its nodes, the poles of the representative asymmetric
configuration, the constant-thrust speed trend of the dive family, and the command line.

Tables are small here (nodes at 0 and 15 deg) and not written to the user cache."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from flightdyn.aero.base import FlowState
from flightdyn.cli import main
from flightdyn.errors import InputError
from flightdyn.morphing import CONFIG_NAMES, lattice_geometry, mass_model, mass_properties
from flightdyn.morphing import aero as MA
from flightdyn.morphing import aircraft as MC

R = math.radians
CROSS = ("CLb", "CLp", "CLr", "CYa", "CYq", "Cla", "Clq", "Cmb", "Cmp", "Cmr", "Cna", "Cnq")
STATIC_LATERAL = ("CY0", "Cl0", "Cn0")


def deg(*a):
    return [R(x) for x in a]


@pytest.fixture(scope="module")
def small():
    """The four-angle aircraft on the nodes 0 and 15 deg (16 nodes; 0/0/15/15 is one)."""
    return MC.build(nodes=deg(0, 15), cache=False)


@pytest.fixture(autouse=True)
def _private_cache(tmp_path, monkeypatch):
    """Tables built by a test go to its own folder, not the user cache."""
    monkeypatch.setattr(MA, "cache_folder", lambda: tmp_path / "morphing")


# ----------------------------------------------------------------------------- one reference
def test_scale_factors_closed_form():
    """F_force = S_i/S, F_Cm = S_i c_i/(S c), F_Cl = F_Cn = S_i b_i/(S b); the rates add c_i/c
    (q) and b_i/b (p, r); k = CDi/CL^2 becomes k S/S_i."""
    own, com = (2.0, 4.0, 0.5), (1.0, 2.0, 1.0)
    vals = {"CLa": 1.0, "CLq": 1.0, "Cma": 1.0, "Cmp": 1.0, "Clq": 1.0, "Cnr": 1.0, "CYb": 1.0, "k": 1.0, "CD0": 1.0}
    out, ctrl = MA.rescale(vals, {"elevator": {"CL": 1.0, "Cm": 1.0, "Cl": 1.0}}, own, com)
    f = 2.0
    assert out["CLa"] == pytest.approx(f)
    assert out["CLq"] == pytest.approx(f * 0.5)
    assert out["Cma"] == pytest.approx(f * 0.5)
    assert out["Cmp"] == pytest.approx(f * 0.5 * 2.0)
    assert out["Clq"] == pytest.approx(f * 2.0 * 0.5)
    assert out["Cnr"] == pytest.approx(f * 2.0 * 2.0)
    assert out["CYb"] == pytest.approx(f)
    assert out["k"] == pytest.approx(1 / f)
    assert out["CD0"] == pytest.approx(f)
    assert ctrl["elevator"] == pytest.approx({"CL": f, "Cm": f * 0.5, "Cl": f * 2.0})


@pytest.mark.parametrize("config", [(10, -20, 25, 5), (15, 30, 15, 30)])
def test_rescaling_equals_the_lattice_solved_on_the_common_reference(config):
    """The rescaled derivatives of a configuration (solved on its own S_i, b_i, c_i) equal
    those of the same lattice solved with the unswept configuration's S, b, c forced into its
    header: every static, rate, cross and control derivative and the polar, to round-off."""
    mu = deg(*config)
    g = lattice_geometry(mu)
    ref = MA.common_reference()
    assert abs(g.sref - ref.area) > 1e-3 * ref.area  # the references do differ
    own_v, own_c = MA.lattice_derivatives(g)
    res_v, res_c = MA.rescale(own_v, own_c, (g.sref, g.bref, g.cref), (ref.area, ref.span, ref.chord))
    forced = replace(g, sref=ref.area, bref=ref.span, cref=ref.chord)
    dir_v, dir_c = MA.lattice_derivatives(forced)
    scale = max(abs(x) for x in dir_v.values())
    for n, x in dir_v.items():
        assert res_v[n] == pytest.approx(x, rel=1e-9, abs=1e-12 * scale), n
    for c in dir_c:
        for k, x in dir_c[c].items():
            assert res_c[c][k] == pytest.approx(x, rel=1e-9, abs=1e-12), (c, k)


# ----------------------------------------------------------------------------- symmetry and coupling
@pytest.mark.parametrize("config", [(0, 0, 0, 0), (15, 30, 15, 30), (-10, 20, -10, 20)])
def test_symmetric_configurations_have_no_coupling(config):
    """A mirror-symmetric wing: no static side force, roll or yaw, every cross derivative
    zero (the model separates into longitudinal and lateral parts, thesis sec. 3.3.1), the
    aileron and rudder without lift or pitch, the elevator without lateral effect, and
    Ixy = Iyz = 0 ("only the xz inertial product term appears", thesis p. 67)."""
    nd = MA.configuration_data(deg(*config))
    for n in CROSS:
        assert nd.values[n] == 0.0, n
    for n in STATIC_LATERAL:
        assert abs(nd.values[n]) < 1e-12, n
    for c in ("aileron", "rudder"):
        assert abs(nd.controls[c]["CL"]) < 1e-12 and abs(nd.controls[c]["Cm"]) < 1e-12
    for k in ("CY", "Cl", "Cn"):
        assert abs(nd.controls["elevator"][k]) < 1e-12
    mom = mass_properties(deg(*config))["moments"]
    assert mom["Ixy"] == pytest.approx(0.0, abs=1e-15) and mom["Iyz"] == pytest.approx(0.0, abs=1e-15)
    assert mom["Ixz"] > 0


def test_asymmetric_configuration_couples_with_the_signs_of_its_geometry():
    """0/0/15/15 (the thesis's representative configuration: the left wing swept back).  The
    thesis says the coupling derivatives "measure the asymmetry" and grow as one wing sweeps
    (Fig. 3-23, of order 0.1-0.8); their signs follow from where the left wing's lift moves:
    it carries less lift (Cl0 < 0, rolls left); a roll rate p > 0 raises the lift of the
    forward (right, unswept) wing and lowers that of the aft (left) one: nose up, Cmp > 0; a
    pitch rate q > 0 raises the angle of attack the most far aft, on the swept left wing: roll
    right, Clq > 0; a sideslip from the right unloads the trailing back-swept left wing: less
    lift (CLb < 0), behind the cg: nose up (Cmb > 0).  Its masses move aft on the left:
    Ixy > 0, and inboard: Iyz < 0."""
    nd = MA.configuration_data(MC.REPRESENTATIVE)
    v = nd.values
    assert v["Cl0"] < -1e-3
    assert 0.1 < v["Cmp"] < 0.8 and 0.1 < v["Clq"] < 0.8
    assert v["CLb"] < -0.01 and v["Cmb"] > 0.01
    assert all(abs(v[n]) > 1e-4 for n in CROSS)
    mom = mass_properties(MC.REPRESENTATIVE)["moments"]
    assert mom["Ixy"] > 1e-5 and mom["Iyz"] < -1e-6
    # the mirror image (right wing swept) has every lateral-longitudinal term reversed
    mirrored = MA.configuration_data(deg(15, 15, 0, 0))
    for n in CROSS + STATIC_LATERAL:
        assert mirrored.values[n] == pytest.approx(-v[n], rel=1e-9, abs=1e-14), n
    assert mass_properties(deg(15, 15, 0, 0))["moments"]["Ixy"] == pytest.approx(-mom["Ixy"], rel=1e-12)


def test_mirror_image_equals_the_mirrored_lattice():
    """The table solves a configuration or its mirror image, not both: the mirror rule
    (lateral-by-longitudinal derivatives change sign; aileron and rudder, antisymmetric, flip
    their longitudinal derivatives) equals the lattice of the mirrored configuration."""
    a, b = deg(0, 15, -30, 15), deg(-30, 15, 0, 15)
    m = MA.mirror(MA.configuration_data(a))
    d = MA.configuration_data(b)
    for n, x in d.values.items():
        assert m.values[n] == pytest.approx(x, rel=1e-9, abs=1e-13), n
    for c in d.controls:
        for k, x in d.controls[c].items():
            assert m.controls[c][k] == pytest.approx(x, rel=1e-9, abs=1e-13), (c, k)


# ----------------------------------------------------------------------------- tables
def _coefficients(model, config, controls):
    flow = FlowState(
        V=np.array([21.0]),
        alpha=np.array([0.04]),
        beta=np.array([-0.03]),
        p=np.array([0.4]),
        q=np.array([-0.3]),
        r=np.array([0.2]),
        rho=np.array([1.2]),
        config={k: np.array([x]) for k, x in config.items()},
    )
    return model.coefficients(flow, {k: np.array([x]) for k, x in controls.items()}).as_array()[0]


def test_table_equals_the_direct_lattice_model_at_its_nodes(small):
    """At a node the interpolated table is that node's derivative model (the lattice solved
    there, rescaled), for any flow and deflection: forces, moments, coupling included."""
    ctrl = {"elevator": R(-3), "aileron": R(2), "rudder": R(1.5)}
    for mu in (deg(0, 0, 0, 0), MC.REPRESENTATIVE, deg(15, 0, 15, 15)):
        direct = MA.configuration_model(mu)
        cfg = dict(zip(CONFIG_NAMES, mu))
        np.testing.assert_allclose(
            _coefficients(small.aero, cfg, ctrl), _coefficients(direct, {}, ctrl), rtol=1e-10, atol=1e-13
        )
    # between nodes the parameters are interpolated multilinearly: at the centre of a cell in
    # mu3, mu4 a static coefficient is the mean of its four corners
    corners = [small.aero.models[0, 0, i, j].d.Cl0 for i in (0, 1) for j in (0, 1)]
    mid = dict(zip(CONFIG_NAMES, deg(0, 0, 7.5, 7.5)))
    f = FlowState(
        V=np.array([21.0]),
        alpha=np.array([0.0]),
        beta=np.array([0.0]),
        rho=np.array([1.2]),
        config={k: np.array([x]) for k, x in mid.items()},
    )
    assert small.aero.coefficients(f, {}).Cl[0] == pytest.approx(np.mean(corners), rel=1e-9)


def test_family_table_and_mass_follow_the_gains():
    """A family aircraft (one variable d, mu = gains x d) has the four-angle model's
    aerodynamics and inertia at mu = gains x d; configurations off the family are refused."""
    ac = MC.build(family="turn", nodes=deg(0, 15), cache=False)
    d = R(15)
    mu = [g * d for g in MA.FAMILIES["turn"]]
    ctrl = {"elevator": R(1)}
    np.testing.assert_allclose(
        _coefficients(ac.aero, {"d": d}, ctrl),
        _coefficients(MA.configuration_model(mu), {}, ctrl),
        rtol=1e-10,
        atol=1e-13,
    )
    I_fam = ac.mass.state(0.0, {"d": d}).inertia
    I_4 = mass_model().state(0.0, dict(zip(CONFIG_NAMES, mu))).inertia
    np.testing.assert_allclose(I_fam, I_4, rtol=1e-12, atol=1e-15)
    assert MC.config_for(ac, mu) == pytest.approx({"d": d})
    with pytest.raises(InputError, match="family"):
        MC.config_for(ac, deg(15, 15, 15, 15))
    dive = MC.build(family="dive", nodes=deg(0, 30), cache=False)
    assert MC.config_for(dive, deg(5, 10, 5, 10)) == pytest.approx({"d": R(10)})
    assert dive.configuration["d"].max == pytest.approx(R(30))


def test_table_cache_round_trip(tmp_path):
    """A built table is kept in the cache folder and read back to the same models."""
    a = MA.family_model("dive", nodes=deg(0, 10, 20))
    files = list(MA.cache_folder().glob("table-*.npz"))
    assert len(files) == 1 and str(MA.cache_folder()).startswith(str(tmp_path))
    b = MA.family_model("dive", nodes=deg(0, 10, 20))
    assert b.build_seconds == 0.0 < a.build_seconds
    for ma, mb in zip(a.models.ravel(), b.models.ravel()):
        np.testing.assert_array_equal(ma.parameter_vector(), mb.parameter_vector())
        np.testing.assert_array_equal(ma.control_matrix(MA.CONTROLS), mb.control_matrix(MA.CONTROLS))


# ----------------------------------------------------------------------------- the fuselage
@pytest.mark.parametrize(
    "fineness, k1, k2",
    [(2.99, 0.122, 0.803), (3.99, 0.082, 0.860), (6.01, 0.045, 0.918), (8.01, 0.029, 0.945), (9.97, 0.021, 0.960)],
)
def test_apparent_mass_factors_of_a_prolate_spheroid(fineness, k1, k2):
    """Lamb's coefficients (Lamb, *Hydrodynamics*, 1932, sec. 373; the factors of Munk, NACA
    Report 184, 1924), against Lamb's table (printed to three decimals, at his fineness
    ratios); a sphere has k1 = k2 = 1/2, a slender body k1 -> 0, k2 -> 1."""
    assert MA.apparent_mass_factors(fineness) == pytest.approx((k1, k2), abs=1.2e-3)
    assert MA.apparent_mass_factors(1.0 + 1e-6) == pytest.approx((0.5, 0.5), abs=1e-3)
    a1, a2 = MA.apparent_mass_factors(1e3)
    assert a1 < 1e-4 and a2 > 0.999
    with pytest.raises(InputError, match="fineness"):
        MA.apparent_mass_factors(0.8)


def _slender_body(l, d, x_ref, x0, S, b, K, n=200001):
    """Slender-body side force and yawing moment of a spheroid by quadrature of the local load
    dY/dx = -2 K qbar beta dS/dx from the nose to x0 (per radian, on S and b)."""
    x = np.linspace(0.0, x0, n)
    area = math.pi * d * d / 4 * (1 - (2 * x / l - 1) ** 2)
    dsdx = np.gradient(area, x)
    trap = lambda y: float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))
    return -2 * K * trap(dsdx) / S, -2 * K * trap(dsdx * (x_ref - x)) / (S * b)


def test_fuselage_terms_against_slender_body_theory():
    """The vehicle's 48 x 6 cm pod (fineness 8) as a prolate spheroid: Munk's slender-body
    load integrated to DATCOM's x0 = (0.378 + 0.527) l (the closing tail is where dS/dx is most
    negative), side force -2 K S(x0)/S and yawing moment -2 K [Vol(0..x0) - S(x0)(x0 - x_m)]/(S b);
    without the cut (x0 = l) the side force vanishes and the moment is Munk's volume form
    -2 K Vol/(S b).  Both destabilise: CYb < 0 (a force away from the wind's side, like the
    fin's), Cnb < 0 (the fin's Cnb > 0)."""
    from flightdyn.morphing import vehicle

    v = vehicle()
    ref = MA.common_reference(v)
    t = MA.fuselage_terms(v, ref)
    l, d = v.fuselage.length, v.fuselage.width
    assert (l, d, t.fineness) == pytest.approx((0.48, 0.06, 8.0))
    assert t.K == pytest.approx(0.9447 - 0.0293, abs=2e-4)
    assert t.volume == pytest.approx(math.pi / 6 * l * d * d, rel=1e-12)
    assert t.x0 == pytest.approx(0.905 * l, rel=1e-12)
    x_m = -ref.point[0] - v.fuselage.x_nose  # the fixed cg from the nose (x aft)
    assert t.x_ref == pytest.approx(x_m, rel=1e-12) and 0.5 * l < x_m < 0.6 * l
    cy, cn = _slender_body(l, d, x_m, t.x0, ref.area, ref.span, t.K)
    assert t.CYb == pytest.approx(cy, rel=1e-6)
    assert t.Cnb == pytest.approx(cn, rel=1e-6)
    assert t.CYb == pytest.approx(-2 * t.K * t.S0 / ref.area, rel=1e-12)
    assert t.Cma == pytest.approx(-t.Cnb * ref.span / ref.chord, rel=1e-12)
    cy_l, cn_l = _slender_body(l, d, x_m, l, ref.area, ref.span, t.K)
    assert abs(cy_l) < 1e-6 * abs(t.CYb)
    assert cn_l == pytest.approx(-2 * t.K * t.volume / (ref.area * ref.span), rel=1e-6)
    # magnitudes: a side force a tenth of the fin's, a yawing moment a quarter of its Cnb
    assert -0.025 < t.CYb < -0.015 and -0.022 < t.Cnb < -0.013
    assert 0.08 < t.Cma < 0.15


@pytest.mark.parametrize("config", [(0, 0, 0, 0), (0, 0, 15, 15), (-30, 30, 20, -10)])
def test_fuselage_terms_are_added_to_every_configuration(config):
    """The fuselage adds the same CYb and Cnb to every configuration (the pod does not sweep)
    and nothing else: the longitudinal derivatives, Cma included, stay the lattice's."""
    mu = deg(*config)
    with_f, without = MA.configuration_data(mu), MA.configuration_data(mu, fuselage=False)
    t = MA.fuselage_terms()
    for n, x in with_f.values.items():
        extra = {"CYb": t.CYb, "Cnb": t.Cnb}.get(n, 0.0)
        assert x == pytest.approx(without.values[n] + extra, rel=1e-12, abs=1e-15), n
    assert with_f.controls == without.controls


def test_fuselage_separates_sideslip_from_rudder():
    """Without the fuselage the side force and yawing moment of a sideslip and of the rudder
    come from the fin at the same arm, and the determinant of the wings-level trim's lateral
    equations CYb Cn_dr - CY_dr Cnb nearly vanishes (2 % of either product); the pod's side
    force near the cg and its couple make it a third of them."""

    def det(nd):
        v, r = nd.values, nd.controls["rudder"]
        a, b = v["CYb"] * r["Cn"], r["CY"] * v["Cnb"]
        return abs(a - b) / max(abs(a), abs(b))

    assert det(MA.configuration_data(MC.REPRESENTATIVE, fuselage=False)) < 0.03
    assert det(MA.configuration_data(MC.REPRESENTATIVE)) > 0.25


def test_turn_family_trims_straight_and_level_to_full_sweep():
    """The turn family (right wing +d, left wing -d, thesis sec. 3.4.1.2) trims wings-level on
    the constant 2 N at every d to 30 deg (it failed from d = 10 deg without the fuselage, the
    rudder at its limit), with small sideslip and rudder and the aileron growing with d."""
    ac = MC.build(family="turn", cache=False)
    ail = []
    for d in range(0, 31, 5):
        tr = MC.thesis_trim(ac, [g * R(d) for g in MA.FAMILIES["turn"]])
        assert tr.thrust == pytest.approx(2.0, rel=1e-6) and 21.0 < tr.speed < 23.0, d
        assert abs(tr.beta) < R(3) and abs(tr.controls["rudder"]) < R(4), d
        ail.append(tr.controls["aileron"])
    assert ail[0] == pytest.approx(0.0, abs=1e-6) and np.all(np.diff(ail) > 0)


def test_table_cache_key_names_the_table_version(monkeypatch):
    """Tables built before the fuselage terms are not reused: the key carries a version."""
    from flightdyn.morphing import vehicle

    args = (vehicle(), ("d",), (np.array([0.0, 0.1]),), (1.0, 1.0, -1.0, -1.0), MA.ProfileDrag(), 0.0)
    k = MA._key(*args)
    monkeypatch.setattr(MA, "_TABLE_VERSION", MA._TABLE_VERSION - 1)
    assert MA._key(*args) != k


# ----------------------------------------------------------------------------- the aircraft
def test_aircraft_parts(small):
    """Controls within the thesis's +/-15 deg, a throttle whose half is the thesis's 2 N along
    the body x axis through the cg, the four sweep angles within +/-30 deg, one reference
    (the unswept configuration's S, b, c, moment point at the cg)."""
    ac = small
    assert tuple(ac.configuration) == CONFIG_NAMES
    assert all(s.max == pytest.approx(R(30)) and s.min == pytest.approx(-R(30)) for s in ac.configuration.values())
    for c in ("elevator", "aileron", "rudder"):
        assert ac.controls[c].max == pytest.approx(R(15)) and ac.controls[c].min == pytest.approx(-R(15))
    eng = ac.propulsion[0]
    st = ac.mass.state(0.0, dict(zip(CONFIG_NAMES, MC.REPRESENTATIVE)))
    assert eng.max_thrust * 0.5 == pytest.approx(MC.THRUST)
    np.testing.assert_allclose(eng.direction, [1, 0, 0])
    np.testing.assert_allclose(eng.position, st.cg, atol=1e-15)
    ref = MA.common_reference()
    g0 = lattice_geometry(MA.REFERENCE_CONFIG)
    assert (ac.reference.area, ac.reference.span, ac.reference.chord) == pytest.approx((g0.sref, g0.bref, g0.cref))
    np.testing.assert_allclose(ac.reference.point, st.cg, atol=1e-15)
    assert ref == ac.reference


def test_load_aircraft_returns_the_morphing_mav(monkeypatch):
    """``load_aircraft("morphing-mav")`` is :func:`build`'s aircraft (a coarse grid here)."""
    from flightdyn.io.files import load_aircraft

    monkeypatch.setattr(MC, "DEFAULT_STEP", R(30))
    ac = load_aircraft("morphing-mav")
    assert ac.name == "morphing-mav" and tuple(ac.configuration) == CONFIG_NAMES
    assert [g.size for g in ac.aero.grids] == [3, 3, 3, 3]


def test_representative_configuration_poles(small):
    """mu1 = mu2 = 0, mu3 = mu4 = 15 deg, trimmed level on the constant 2 N (thesis sec.
    3.4.4.1), linearised in Nelson's states [u, w, q, theta, beta, p, r, phi].  The thesis
    (Tables 3-2, 3-3, 3-5) reports seven stable poles and one unstable one: a roll-like
    convergence -37.22 1/s, an unstable spiral-like divergence +0.061 1/s (time constant
    -16.4 s), and three oscillatory modes, short-period-like -17.594 +/- 26.41i, Dutch-roll-like
    -2.784 +/- 13.394i and phugoid-like -0.192 +/- 0.685i.  The geometry and the mass are this
    package's reconstruction, so the test asserts the structure the physics fixes: the counts,
    the order of the modes, and each pole within the band the reconstruction reaches
    (docs/morphing.md gives the comparison and where the differences come from)."""
    tr, ss, ma = MC.thesis_modes(small)
    assert ss.states == MC.NELSON_STATES
    assert tr.thrust == pytest.approx(2.0, rel=1e-6) and 20.0 < tr.speed < 24.0
    lam = ma.eigenvalues
    assert len(lam) == 8
    assert ma.unstable_poles == 1 and sum(lam.real < 0) == 7
    assert ma.oscillatory_poles == 6
    real = np.sort(lam[np.abs(lam.imag) < 1e-9].real)
    assert real[0] == pytest.approx(-37.22, rel=0.15)  # roll-like convergence
    assert 0.02 < real[1] < 0.12  # slow spiral-like divergence
    assert -real[0] / real[1] > 100  # "two orders of magnitude" apart
    osc = sorted((m for m in ma.modes if m.oscillatory), key=lambda m: -m.wn)
    assert [m.name for m in osc] == ["short period", "Dutch roll", "phugoid"]
    assert osc[0].wn == pytest.approx(31.73, rel=0.35) and 0.2 < osc[0].zeta < 0.7
    assert osc[1].wn == pytest.approx(13.68, rel=0.15) and 0.05 < osc[1].zeta < 0.3
    assert osc[2].wn == pytest.approx(0.711, rel=0.25) and 0.1 < osc[2].zeta < 0.4
    # the model is coupled (thesis sec. 3.3.2: "the dynamics do not separate")
    assert np.abs(ss.A[:4, 4:]).max() > 1e-2 and np.abs(ss.A[4:, :4]).max() > 1e-2
    # the spiral-like mode is mostly bank and yaw, as Table 3-4 has it (phi 0.91, r 0.38)
    sp = ma["spiral"]
    assert sp.shape["phi"][0] > 0.8 and 0.2 < sp.shape["r"][0] < 0.6
    # stability axes: the real modes obey phi = p / lambda exactly (Table 3-4's check)
    assert sp.shape["p"][0] == pytest.approx(sp.shape["phi"][0] * sp.eigenvalue.real, rel=1e-6)


def test_symmetric_configuration_decouples(small):
    """The unswept airplane's linear model separates into the longitudinal and lateral
    blocks (no poles cross), and its modes are the classical five."""
    _, ss, ma = MC.thesis_modes(small, deg(0, 0, 0, 0))
    assert np.abs(ss.A[:4, 4:]).max() < 1e-7 and np.abs(ss.A[4:, :4]).max() < 1e-7
    assert {m.name for m in ma.modes} == {"short period", "phugoid", "roll", "spiral", "Dutch roll"}


def test_dive_family_trims_faster_as_it_sweeps_back():
    """Thesis Fig. 3-29 (sec. 3.4.4.1): at a constant 2 N "as the wings are morphed further
    back, the intersection ... steadily increases" (less area exposed).  Here the rise is
    smaller than the figure's 22-27 m/s axis suggests (docs/morphing.md)."""
    ac = MC.build(family="dive", nodes=deg(0, 15, 30), cache=False)
    speeds = [MC.thesis_trim(ac, [g * R(d) for g in MA.FAMILIES["dive"]]).speed for d in (0, 15, 30)]
    assert np.all(np.diff(speeds) > 0.1)
    assert speeds[0] == pytest.approx(22.0, abs=0.2)


# ----------------------------------------------------------------------------- command line
@pytest.fixture(scope="module")
def mav_file(tmp_path_factory):
    """A copy of the bundled vehicle with a small table (nodes 0 and 15 deg)."""
    from flightdyn.examples import resolve

    text = resolve("morphing-mav").read_text(encoding="utf-8")
    p = tmp_path_factory.mktemp("mav") / "mav.yaml"
    p.write_text(text + "\naircraft:\n  nodes: [0, 15]\n", encoding="utf-8")
    return p


def test_cli_trim_and_modes_with_config(mav_file, capsys):
    assert main(["trim", str(mav_file), "--speed", "22", "--altitude", "50", "--config", "0,0,15,15", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["speed"] == pytest.approx(22.0)
    assert d["controls"]["aileron_deg"] != 0.0 and d["beta_deg"] != 0.0  # the asymmetric wing rolls and yaws
    assert main(["trim", str(mav_file), "--thrust", "2", "--altitude", "50", "--config", "0,0,15,15", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert 20.0 < d["fast"]["speed"] < 24.0
    assert main(["modes", str(mav_file), "--speed", "22", "--altitude", "50", "--config", "0,0,15,15", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["unstable_poles"] == 1 and d["oscillatory_poles"] == 6
    assert main(["linearize", str(mav_file), "--speed", "22", "--config", "0,0,0,0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["decoupled"] is True


@pytest.mark.parametrize(
    "config, field", [("0,0,35,15", "mu3"), ("0,0,15", "--config"), ("0,0,x,0", "mu3"), ("0,0,nan,0", "mu3")]
)
def test_cli_bad_config_exits_2(mav_file, capsys, config, field):
    assert main(["trim", str(mav_file), "--speed", "22", "--config", config]) == 2
    err = capsys.readouterr().err
    assert "--config" in err and field in err


def test_cli_config_of_a_rigid_aircraft_exits_2(capsys):
    assert main(["modes", "navion-textbook", "--speed", "53.6", "--config", "0,0,15,15"]) == 2
    assert "no configuration" in capsys.readouterr().err


def test_bad_aircraft_section_names_the_field(tmp_path):
    from flightdyn.examples import resolve
    from flightdyn.io.files import load_aircraft

    text = resolve("morphing-mav").read_text(encoding="utf-8")
    for extra, field in (
        ("  family: glide\n", "aircraft.family"),
        ("  table_step: 7 deg\n", "aircraft.table_step"),
        ("  wings: 2\n", "aircraft.wings"),
    ):
        p = tmp_path / "bad.yaml"
        p.write_text(text + "\naircraft:\n" + extra, encoding="utf-8")
        with pytest.raises(InputError) as exc:
            load_aircraft(p)
        assert exc.value.field == field and exc.value.file == str(p)
