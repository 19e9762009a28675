"""Physics of the TM-4009 spin strip theory (flightdyn.aero.spin): limits, symmetry, convergence."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flightdyn.aero.sections import SectionPolar, flat_plate
from flightdyn.aero.spin import COMPONENTS, load_spin_airplane, spin_tables
from flightdyn.aero.spin import body, rotational_flow, vtail, wing
from flightdyn.aero.spin.buildup import ALL_COEFFS, components
from flightdyn.aero.spin.geometry import Body
from flightdyn.errors import InputError

ODD = ("CY", "Cl", "Cn")
EVEN = ("CA", "CN", "Cm")


@pytest.fixture(scope="module")
def ap():
    return load_spin_airplane("model-a")


def _flat_plate_polar(cn90=1.98):
    a = np.arange(-180.0, 180.5, 0.5)
    cn, ca, xcp = flat_plate(np.radians(a), cn90)
    return SectionPolar(a, cn, ca, xcp, name="flat plate", alpha_stall_deg=10.0)


# -- omega = 0: rotary equals static ---------------------------------------------------------
@pytest.mark.parametrize("alpha_deg", [20.0, 30.0, 45.0, 60.0, 75.0, 90.0])
def test_zero_rate_body_equals_static_body(ap, alpha_deg):
    a = np.radians(alpha_deg)
    ro = body.strip_coefficients(ap, a, 0.0)
    stc = body.static_coefficients(ap, a, 0.0)
    for c in ("CN", "CY", "Cm", "Cn"):
        assert ro[c] == pytest.approx(stc[c], abs=1e-12)


@pytest.mark.parametrize("alpha_deg", [10.0, 30.0, 45.0, 60.0, 90.0, 120.0])
def test_zero_rate_wing_equals_section_data(ap, alpha_deg):
    a = np.radians(alpha_deg)
    co = wing.strip_coefficients(ap.wing, ap, a, 0.0)
    cn, ca, xcp = ap.wing.section.evaluate(a)
    c = ap.wing.root_chord
    assert co["CN"] == pytest.approx(cn * ap.wing.area / ap.S, rel=1e-12)
    assert co["CA"] == pytest.approx(ca * ap.wing.area / ap.S, rel=1e-12)
    assert co["Cm"] == pytest.approx(cn * (ap.wing.x_le_root - xcp * c) * c * ap.wing.span / (ap.S * ap.c), rel=1e-12)
    assert co["Cl"] == pytest.approx(0.0, abs=1e-14) and co["Cn"] == pytest.approx(0.0, abs=1e-14)


@pytest.mark.parametrize("tail", [3, 4, 5])
def test_zero_rate_increments_and_fin_vanish(ap, tail):
    a = np.radians(np.arange(0.0, 91.0, 5.0))
    comps = components(ap, tail, a, 0.0)
    for code in ("W_rot", "H_rot", "V", "V_sec"):
        for c in ALL_COEFFS:
            assert np.allclose(comps[code][c], 0.0, atol=1e-15), (code, c)
    for code in ("B", "W", "H"):
        for c in ODD:
            assert np.allclose(comps[code][c], 0.0, atol=1e-14), (code, c)


# -- shielding -------------------------------------------------------------------------------
def test_tail5_has_no_shielded_area_at_any_alpha(ap):
    a = np.radians(np.linspace(-180.0, 180.0, 721))
    assert np.all(vtail.shielded_area(ap, ap.tail(5), a) == 0.0)
    t = spin_tables(ap, 5, alpha_deg=np.arange(0, 91, 5), omega=np.linspace(-1, 1, 11))
    assert np.all(t.components["V_sec"]["CY"] == 0.0)


def test_shielded_area_zero_below_stall_and_bounded(ap):
    for n in (3, 4):
        a = np.radians(np.linspace(0.0, 90.0, 181))
        s = vtail.shielded_area(ap, ap.tail(n), a)
        below = a <= ap.htail.section.alpha_stall
        assert np.all(s[below] == 0.0)
        assert np.all((s >= 0.0) & (s <= ap.fin.area * (1 + 1e-12)))
    # tail 3 shields more than tail 4 (TM-4009: "tail 3 produces a maximum shielding effect")
    a = np.radians([45.0, 60.0, 90.0])
    assert np.all(vtail.shielded_area(ap, ap.tail(3), a) >= vtail.shielded_area(ap, ap.tail(4), a))


# -- strips ----------------------------------------------------------------------------------
@pytest.mark.parametrize("tail", [3, 4, 5])
def test_25_and_100_strips_agree_within_one_percent(ap, tail):
    a = np.radians([30.0, 45.0, 60.0, 90.0])[:, None]
    w = np.linspace(0.0, 0.9, 10)[None, :]
    c25 = components(ap, tail, a, w, strips=25)
    c100 = components(ap, tail, a, w, strips=100)
    for code in COMPONENTS:
        for c in ALL_COEFFS:
            ref = np.abs(c100[code][c]).max()
            if ref < 1e-6:
                continue
            err = np.abs(c25[code][c] - c100[code][c]).max()
            assert err <= 0.01 * ref, (code, c, err, ref)


# -- mirror symmetry --------------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(alpha=st.floats(0.0, 90.0), omega=st.floats(0.0, 1.0), tail=st.sampled_from([3, 4, 5]))
def test_left_spin_mirrors_right_spin(alpha, omega, tail):
    ap = _AP
    a = np.radians(alpha)
    r = components(ap, tail, a, omega)
    l = components(ap, tail, a, -omega)
    for code in COMPONENTS:
        for c in ODD:
            assert l[code][c] == pytest.approx(-r[code][c], abs=1e-12), (code, c)
        for c in EVEN:
            assert l[code][c] == pytest.approx(r[code][c], abs=1e-12), (code, c)


_AP = load_spin_airplane("model-a")


def test_right_spin_signs_follow_the_paper(ap):
    """Body: C_Y < 0, C_n > 0 (autorotative); fin: C_Y > 0, C_n < 0, C_l > 0 (eqs. 54-59, 72)."""
    t = spin_tables(ap, 4)
    c = t.components
    w = slice(1, None)
    assert np.all(c["B"]["CY"][:, w] < 0) and np.all(c["B"]["Cn"][:, w] > 0)
    assert np.all(c["V"]["CY"][:, w] > 0) and np.all(c["V"]["Cn"][:, w] < 0) and np.all(c["V"]["Cl"][:, w] > 0)
    assert np.all(c["V_sec"]["Cn"] <= 0) and np.all(c["V_sec"]["Cl"] >= 0)


# -- limits the theory knows -------------------------------------------------------------------
def test_flat_plate_wing_at_90_deg(ap):
    """Rectangular flat-plate wing at 90 deg: C_N = cn90 at rest; in spin every strip sees
    sin(90 + theta) (1 + tan^2 theta) = sqrt(1 + (omega eta)^2), so
    C_N = cn90 int_0^1 sqrt(1 + omega^2 eta^2) d eta = cn90 [sqrt(1+w^2) + asinh(w)/w]/2, C_l = 0."""
    plate = dataclasses.replace(ap.wing, section=_flat_plate_polar(1.98), strips=400)
    ap2 = dataclasses.replace(ap, S=plate.area)
    for w in (0.0, 0.3, 0.6, 0.9):
        co = wing.strip_coefficients(plate, ap2, np.pi / 2, w)
        exact = 1.98 if w == 0 else 1.98 * 0.5 * (np.sqrt(1 + w * w) + np.arcsinh(w) / w)
        assert co["CN"] == pytest.approx(exact, rel=2e-5)
        assert co["Cl"] == pytest.approx(0.0, abs=1e-9)
    # centre of pressure at mid-chord at 90 deg
    co = wing.strip_coefficients(plate, ap2, np.pi / 2, 0.0)
    assert co["Cm"] == pytest.approx(1.98 * (plate.x_le_root - 0.5 * plate.root_chord) / ap2.c, rel=1e-9)


def _cylinder(ap, d=1.0, L=5.0, x_cg=2.0, cd=1.2):
    x = np.linspace(0.0, L, 11)
    phi = np.array([0.0, 45.0, 90.0])
    bd = Body(
        x=(x_cg - x)[::-1].copy(),
        area=np.full(11, np.pi * d * d / 4),
        width=np.full(11, d),
        C1=1.0,
        k2_minus_k1=0.9,
        eta=1.0,
        crossflow_phi_deg=phi,
        cx=np.full(3, cd),
        cy_rotary=np.zeros(3),
        cy_static=np.zeros(3),
        side_force_symmetry="odd",
        strips=200,
    )
    return dataclasses.replace(ap, body=bd, S=d * L, c=L, b=L)


@pytest.mark.parametrize("alpha_deg", [20.0, 45.0, 90.0])
def test_circular_cylinder_crossflow_drag(ap, alpha_deg):
    """Constant circular section (no potential force): C_N = C_d sin^2(alpha) on d L (Allen)."""
    cyl = _cylinder(ap)
    co = body.static_coefficients(cyl, np.radians(alpha_deg), 0.0)
    assert co["CN"] == pytest.approx(1.2 * np.sin(np.radians(alpha_deg)) ** 2, rel=1e-12)
    assert co["CY"] == pytest.approx(0.0, abs=1e-14)
    # its moment arm is the centroid of the planform, 0.5 m aft of the cg here
    assert co["Cm"] == pytest.approx(1.2 * np.sin(np.radians(alpha_deg)) ** 2 * (-0.5) / 5.0, rel=1e-9)


def test_circular_cylinder_in_spin(ap):
    """Spinning cylinder at 90 deg: C_N = (C_d d/S) int (1 + (Omega x/U)^2) dx (eqs. 28-34)."""
    cyl = _cylinder(ap)
    for w in (0.2, 0.6, 1.0):
        k = 2 * w / cyl.b
        x1, x2 = -3.0, 2.0
        exact = 1.2 * ((x2 - x1) + k * k * (x2**3 - x1**3) / 3) / 5.0
        co = body.strip_coefficients(cyl, np.pi / 2, w)
        assert co["CN"] == pytest.approx(exact, rel=1e-4)


def test_mccormick_full_stall_two_thirds_omega_squared(ap):
    """Both panels stalled to the tips: Delta C_N = (2/3) omega^2, Delta C_l = 0 (eq. 13)."""
    w = np.linspace(0.0, 0.9, 10)
    d = rotational_flow.wing_increment(ap, np.radians(60.0), w)
    r = ap.wing.area / ap.S  # 9.1012 / 9.11: the reference area is Table I's rounded one
    assert np.allclose(d["CN"], r * 2.0 / 3.0 * w**2, rtol=1e-12, atol=1e-15)
    assert np.allclose(d["Cl"], 0.0, atol=1e-15)
    assert np.allclose(d["Cm"], -d["CN"] * 0.245 * 1.22 / ap.c, rtol=1e-3)


def test_mccormick_partial_stall_closed_form(ap):
    """Left panel stalled to eta_L = tan(alpha - alpha_s)/omega: (13)-(14) in closed form."""
    a, w = np.radians(30.0), 0.7
    eta_L = np.tan(a - ap.wing.section.alpha_stall) / w
    d = rotational_flow.wing_increment(ap, a, w)
    r = ap.wing.area / ap.S
    assert d["CN"] == pytest.approx(r * w * w / 3 * (1 + eta_L**3), rel=1e-10)
    assert d["Cl"] == pytest.approx(-r * w * w / 16 * (1 - eta_L**4), rel=1e-10)


def test_static_body_side_force_is_odd_in_beta(ap):
    for al in (30.0, 80.0):
        p = body.static_coefficients(ap, np.radians(al), np.radians(12.0))
        m = body.static_coefficients(ap, np.radians(al), np.radians(-12.0))
        assert p["CY"] == pytest.approx(-m["CY"]) and p["Cn"] == pytest.approx(-m["Cn"])
        assert p["CN"] == pytest.approx(m["CN"])


# -- inputs ----------------------------------------------------------------------------------
def test_section_polar_rejects_partial_table(tmp_path):
    f = tmp_path / "sec.csv"
    f.write_text("alpha_deg,cn,ca,xcp\n0,0,0,0.25\n10,1,0,0.25\n20,1,0,0.3\n")
    with pytest.raises(InputError) as e:
        SectionPolar.from_csv(f)
    assert "alpha_deg" in str(e.value) and "180" in str(e.value) and str(f) in str(e.value)


def test_section_polar_names_bad_cell(tmp_path):
    f = tmp_path / "sec.csv"
    f.write_text("alpha_deg,cn,ca,xcp\n-180,0,0,0.5\n0,abc,0,0.25\n180,0,0,0.5\n")
    with pytest.raises(InputError) as e:
        SectionPolar.from_csv(f)
    assert "row 3.cn" in str(e.value) and "abc" in str(e.value)


def test_bad_geometry_value_names_file_and_field(tmp_path):
    import yaml
    from flightdyn.examples import resolve

    raw = yaml.safe_load(resolve("model-a").read_text())
    raw["aerodynamics"]["spin_geometry"]["wing"]["span"] = "-3 m"
    raw["aerodynamics"]["spin_geometry"]["wing"]["section"] = "tm4009/wing_section.csv"
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(raw))
    with pytest.raises(InputError) as e:
        load_spin_airplane(f)
    msg = str(e.value)
    assert str(f) in msg and "aerodynamics.spin_geometry.wing.span" in msg and "positive" in msg


def test_unknown_tail_is_a_clear_error(ap):
    with pytest.raises(InputError) as e:
        spin_tables(ap, 7)
    assert "tails" in str(e.value) and "7" in str(e.value)


def test_viterna_corrigan_is_continuous_at_stall_and_a_plate_at_90_deg():
    from flightdyn.aero.sections import lift_drag_to_normal_axial, viterna_corrigan

    a_s, cl_s, cd_s = np.radians(14.0), 1.3, 0.04
    cl, cd = viterna_corrigan(a_s, cl_s, cd_s, a_s, aspect_ratio=10.0)
    assert cl == pytest.approx(cl_s) and cd == pytest.approx(cd_s)
    cl90, cd90 = viterna_corrigan(np.pi / 2, cl_s, cd_s, a_s, aspect_ratio=10.0)
    assert cd90 == pytest.approx(1.11 + 0.018 * 10.0) and cl90 == pytest.approx(0.0, abs=1e-9)
    cn, ca = lift_drag_to_normal_axial(cl90, cd90, np.pi / 2)
    assert cn == pytest.approx(cd90) and ca == pytest.approx(0.0, abs=1e-9)
