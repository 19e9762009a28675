"""Mass model of the multi-joint morphing MAV (Grant, *Modeling and Dynamic Analysis of a
Multi-Joint Morphing Aircraft*, M.S. thesis, University of Florida, 2009, Tables 3-7 and
3-8): the table sums, the products' signs, I_dot against finite differences of I(mu), and
the command line."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from flightdyn.cli import main
from flightdyn.errors import InputError
from flightdyn.mass import check_inertia
from flightdyn.morphing import (
    CONFIG_NAMES,
    fixed_elements,
    fixed_elements_model,
    mass_model,
    mass_properties,
    vehicle,
    wing_sections,
)
from flightdyn.morphing.data import G_IN2, GRAM, INCH, inertia_derived, table_3_7, table_3_8

V = vehicle()
R = math.radians


def cfg(*deg):
    return dict(zip(CONFIG_NAMES, (R(d) for d in deg)))


def about(I_cg, m, cg, point):
    """Parallel-axis theorem: the tensor about ``point`` from the one about the cg."""
    d = np.asarray(cg) - np.asarray(point)
    return I_cg + m * (d @ d * np.eye(3) - np.outer(d, d))


def test_table_3_7_masses_sum_to_the_vehicle_mass():
    m = table_3_7()
    assert sum(m.values()) == pytest.approx(0.596, abs=1e-12)  # thesis p. 49: 596 g
    st = mass_model().state(0.0, cfg(0, 0, 0, 0))
    assert st.mass == pytest.approx(0.596, abs=1e-12)
    wings = sum(pm.mass for _, pm in wing_sections())
    assert wings == pytest.approx(m["right wing (moving)"] + m["left wing (moving)"], abs=1e-15)


def test_fixed_elements_sum_to_table_3_8():
    """The six fixed elements of the model, about the origin of Table 3-8, give the table's
    column sums (point-mass values; the printed cells within their rounding) and the SI sums
    of the derived table.  Frame: the table's X aft, Z up; its products are the matrix
    entries -m x z, which body axes (x = -X, z = -Z) leave unchanged."""
    model = fixed_elements_model()
    st = model.state(0.0, cfg(0, 0, 0, 0))
    I0 = about(st.inertia, st.mass, st.cg, np.zeros(3)) / G_IN2  # g in^2 about the table's origin
    t8, printed = table_3_8("recomputed"), table_3_8("printed")
    sums = {q: sum(t8[e][q] for e in t8) for q in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")}
    assert I0[0, 0] == pytest.approx(1621.0625, abs=1e-6)  # point-mass sums, exact
    assert I0[1, 1] == pytest.approx(7445.8125, abs=1e-6)
    assert I0[2, 2] == pytest.approx(5824.75, abs=1e-6)
    assert I0[0, 2] == pytest.approx(-199.75, abs=1e-6)  # battery product -568.75 (see README)
    assert I0[0, 1] == 0.0 and I0[1, 2] == 0.0
    # against the table's own cells: each printed value is rounded to 1 g in^2 (six cells)
    for (i, j), q in {(0, 0): "Ixx", (1, 1): "Iyy", (2, 2): "Izz", (0, 2): "Ixz"}.items():
        assert I0[i, j] == pytest.approx(sums[q], abs=6 * 0.005 + 1e-9)  # recomputed cells carry 2 decimals
        printed_sum = sum(printed[e][q] for e in printed)
        if q != "Ixz":
            assert abs(I0[i, j] - printed_sum) <= 6 * 0.5 + 1e-9, q
    assert sum(printed[e]["Ixz"] for e in printed) == pytest.approx(-227.0)  # the printed -596 would give this
    d = inertia_derived()
    assert I0[0, 0] * G_IN2 == pytest.approx(d["Ixx, six fixed elements (SI)"], rel=1e-5)
    assert I0[1, 1] * G_IN2 == pytest.approx(d["Iyy, six fixed elements (SI)"], rel=1e-5)
    assert I0[2, 2] * G_IN2 == pytest.approx(d["Izz, six fixed elements (SI)"], rel=1e-5)
    assert -I0[0, 2] * G_IN2 == pytest.approx(d["Ixz (sum m x z), six fixed elements (SI)"], rel=1e-5)
    # first moments of the fixed elements (derived table: sum m X = 243.5 g in, sum m Z = -737.75 g in)
    assert -st.cg[0] * st.mass / (GRAM * INCH) == pytest.approx(243.5, abs=1e-9)
    assert -st.cg[2] * st.mass / (GRAM * INCH) == pytest.approx(-737.75, abs=1e-9)


@pytest.mark.parametrize("name", ["battery", "fuselage", "motor", "tail boom", "vertical tail", "horizontal tail"])
def test_each_element_reproduces_its_table_3_8_row(name):
    pm = dict(fixed_elements())[name]
    x, y, z = pm.position
    r = table_3_8("recomputed")[name]
    assert (x, y, z) == pytest.approx((-r["X"] * INCH, r["Y"] * INCH, -r["Z"] * INCH), abs=1e-15)
    I = pm.mass * ((x * x + y * y + z * z) * np.eye(3) - np.outer([x, y, z], [x, y, z])) / G_IN2
    for (i, j), q in {(0, 0): "Ixx", (1, 1): "Iyy", (2, 2): "Izz", (0, 1): "Ixy", (0, 2): "Ixz", (1, 2): "Iyz"}.items():
        assert I[i, j] == pytest.approx(r[q], abs=0.005 + 1e-9), q  # the column carries 2 decimals
        printed = table_3_8("printed")[name][q]
        if not (name == "battery" and q == "Ixz"):  # the one flagged cell
            assert I[i, j] == pytest.approx(printed, abs=0.5 + 1e-9), q


def independent(mu: dict, cg_moves=False):
    """Mass, cg and inertia from the design numbers alone (plain numpy, no kernel): fixed
    point masses, and per wing two halves at their rotated section centroids with their thin
    plate inertias rotated with the section."""
    W, M = V.wing, V.mass
    pts = []
    for name, (X, Y, Z) in (
        (e, (table_3_8()[e]["X"], table_3_8()[e]["Y"], table_3_8()[e]["Z"])) for e in table_3_7() if e in table_3_8()
    ):
        pts.append((table_3_7()[name], np.array([-X, Y, -Z]) * INCH, np.zeros((3, 3))))
    xc = 0.5 * (1 - W.spar_fraction) * W.chord
    for sg, a1, a2 in ((1.0, mu["mu1"], mu["mu2"]), (-1.0, mu["mu3"], mu["mu4"])):
        for m, lam, start, L in (
            (M.wing_mass * M.inboard_fraction, a1, W.shoulder_y, W.inboard_length),
            (M.wing_mass * (1 - M.inboard_fraction), a1 + a2, W.elbow_y, W.outboard_length),
        ):
            # spar direction (body axes, x forward): swept back by lam
            s = np.array([-math.sin(lam), sg * math.cos(lam), 0.0])
            c = np.array([-math.cos(lam), -sg * math.sin(lam), 0.0])  # chordwise, aft
            sh = np.array([0.0, sg * W.shoulder_y, 0.0])
            el = sh + W.inboard_length * np.array([-math.sin(a1), sg * math.cos(a1), 0.0])
            root = sh if start == W.shoulder_y else el
            p = root + 0.5 * L * s + xc * c
            f = W.spar_fraction
            Ic = m * ((1 - f) * (W.chord**2 / 12 + (0.5 * W.chord - xc) ** 2) + f * xc**2)
            Is = m * L**2 / 12
            E = np.stack([c, s, [0.0, 0.0, 1.0]], axis=1)  # section axes -> body
            J = E @ np.diag([Is, Ic, Ic + Is]) @ E.T  # about the chordwise axis: spanwise spread
            pts.append((m, p, J))
    mt = sum(p[0] for p in pts)
    cg = sum(p[0] * p[1] for p in pts) / mt
    if not cg_moves:
        cg = independent(cfg(0, 0, 0, 0), True)[1]
    I = sum(J + m * ((p - cg) @ (p - cg) * np.eye(3) - np.outer(p - cg, p - cg)) for m, p, J in pts)
    return mt, cg, I


@pytest.mark.parametrize("cg_moves", [False, True])
def test_inertia_matches_an_independent_sum(cg_moves):
    model = mass_model(cg_moves=cg_moves)
    rng = np.random.default_rng(7)
    for mu in [cfg(0, 0, 0, 0), cfg(0, 0, 15, 15)] + [
        dict(zip(CONFIG_NAMES, rng.uniform(-R(30), R(30), 4))) for _ in range(8)
    ]:
        st = model.state(0.0, mu)
        m, cg, I = independent(mu, cg_moves)
        assert st.mass == pytest.approx(m, rel=1e-14)
        np.testing.assert_allclose(st.cg, cg, atol=1e-15)
        np.testing.assert_allclose(st.inertia, I, rtol=1e-12, atol=1e-16)
        assert check_inertia(st.inertia) is None


@pytest.mark.parametrize("cg_moves", [False, True])
def test_inertia_rate_matches_finite_differences(cg_moves):
    """I_dot = dI/dmu mu_dot (thesis eqs. 2-35 to 2-41) against a central difference of I(mu)."""
    model = mass_model(cg_moves=cg_moves)
    rng = np.random.default_rng(11)
    h = 1e-6
    for _ in range(12):
        mu = rng.uniform(-R(28), R(28), 4)
        rate = rng.uniform(-1.0, 1.0, 4)
        st = model.state(0.0, dict(zip(CONFIG_NAMES, mu)), dict(zip(CONFIG_NAMES, rate)))
        Ip = model.state(0.0, dict(zip(CONFIG_NAMES, mu + h * rate))).inertia
        Im = model.state(0.0, dict(zip(CONFIG_NAMES, mu - h * rate))).inertia
        np.testing.assert_allclose(st.inertia_rate, (Ip - Im) / (2 * h), rtol=1e-6, atol=1e-11)


@pytest.mark.parametrize(
    "deg", [(0, 0, 0, 0), (15, 30, 15, 30), (-15, -30, -15, -30), (-30, 30, -30, 30), (22, -7, 22, -7)]
)
def test_symmetric_configurations_have_no_lateral_products(deg):
    """Wings mirror-symmetric about the xz plane: only Ixz appears (thesis p. 67), the cg
    stays on the centreline, and a symmetric sweep rate keeps Ixy_dot = Iyz_dot = 0."""
    r = tuple(R(d) for d in (10, 5, 10, 5))
    for cg_moves in (False, True):
        m = mass_properties(tuple(R(d) for d in deg), r, cg_moves=cg_moves)
        I, Id = m["inertia"], m["inertia_rate"]
        tol = 1e-14 * I[0, 0]  # round-off of the rotations
        assert abs(I[0, 1]) < tol and abs(I[1, 2]) < tol
        assert abs(Id[0, 1]) < tol and abs(Id[1, 2]) < tol
        assert abs(m["cg"][1]) < 1e-15


def test_asymmetric_products_have_the_signs_of_the_geometry():
    """Left wing swept back (mu3 = mu4 = 15 deg): its masses move aft (x < 0 about the cg) on
    the left (y < 0), so Ixy = sum m x y gains a positive part the right wing no longer
    cancels; they also move inboard, so the left wing's share of Iyz = sum m y z (wings
    above the cg, z < 0) shrinks and the right wing's negative share wins.  With the cg free
    it moves aft and to the right."""
    m = mass_properties(tuple(R(d) for d in (0, 0, 15, 15)))
    assert m["moments"]["Ixy"] > 1e-5 and m["moments"]["Iyz"] < -1e-6
    assert m["inertia"][0, 1] == -m["moments"]["Ixy"]  # the tensor holds -Ixy
    free = mass_properties(tuple(R(d) for d in (0, 0, 15, 15)), cg_moves=True)
    fixed = mass_properties((0, 0, 0, 0))
    assert free["cg"][1] > 1e-4 and free["cg"][0] < fixed["cg"][0] - 1e-4
    # mirrored configuration: the lateral products change sign, the rest is the same
    mirror = mass_properties(tuple(R(d) for d in (15, 15, 0, 0)))
    assert mirror["moments"]["Ixy"] == pytest.approx(-m["moments"]["Ixy"], rel=1e-12)
    assert mirror["moments"]["Iyz"] == pytest.approx(-m["moments"]["Iyz"], rel=1e-12)
    for k in ("Ixx", "Iyy", "Izz", "Ixz"):
        assert mirror["moments"][k] == pytest.approx(m["moments"][k], rel=1e-12)


def test_ixz_sign_and_roll_inertia_against_the_thesis():
    """Ixz = sum m x z about the cg is positive: the motor (aft of and above the cg) and the
    battery (ahead of and below it) outweigh the tail boom and horizontal tail (aft, below).
    The roll inertia of the representative configuration lies in the range that the
    thesis's roll eigenvalue (-37.22 1/s, Table 3-2) implies through the one-degree-of-freedom
    roll mode, 0.0035-0.0057 kg m^2 (data/morphing/inertia_derived.csv: an estimate from the
    thesis, not a printed value)."""
    m = mass_properties(tuple(R(d) for d in (0, 0, 15, 15)))
    assert 0.0035 <= m["moments"]["Ixx"] <= 0.0057
    assert mass_properties((0, 0, 0, 0))["moments"]["Ixz"] > 0


def test_cg_translation_is_small_where_the_thesis_flies():
    """The thesis neglects the cg's motion (pp. 66-67).  With the cg free it moves by less
    than 1 cm over the configurations its missions use (the dive family up to 15/30 deg,
    the turn family mu1 = mu2 = d, mu3 = mu4 = -d up to 30 deg, the representative
    0/0/15/15), and by less than 2 cm (2.5 % of the span) anywhere in the joint range."""
    c0 = mass_properties((0, 0, 0, 0))["cg"]

    def shift(deg):
        return float(np.linalg.norm(mass_properties(tuple(R(d) for d in deg), cg_moves=True)["cg"] - c0))

    flown = (
        [(i, 2 * i, i, 2 * i) for i in range(0, 16, 5)] + [(d, d, -d, -d) for d in range(0, 31, 10)] + [(0, 0, 15, 15)]
    )
    assert max(shift(d) for d in flown) < 0.010
    corners = [[30 if (k >> i) & 1 else -30 for i in range(4)] for k in range(16)]
    assert 0.005 < max(shift(d) for d in corners) < 0.020


def test_bad_rates_and_configurations_are_refused():
    with pytest.raises(InputError, match="rates mu2"):
        mass_properties((0, 0, 0, 0), (0, float("nan"), 0, 0))
    with pytest.raises(InputError, match="rates"):
        mass_properties((0, 0, 0, 0), (0, 0, 0))
    with pytest.raises(InputError, match="mu4"):
        mass_properties((0, 0, 0, R(40)))


# ----------------------------------------------------------------------------- command line
def test_mass_cli_json(capsys):
    assert main(["mass", "morphing-mav", "--config", "0,0,15,15", "--rates", "0,0,20,20", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    ref = mass_properties(tuple(R(x) for x in (0, 0, 15, 15)), tuple(R(x) for x in (0, 0, 20, 20)))
    assert d["mass"] == pytest.approx(0.596)
    np.testing.assert_allclose(d["inertia"], ref["inertia"], rtol=1e-12)
    np.testing.assert_allclose(d["inertia_rate"], ref["inertia_rate"], rtol=1e-12)
    np.testing.assert_allclose(d["cg"], ref["cg"], atol=1e-15)
    assert np.array(d["inertia"]).shape == (3, 3)
    assert main(["mass", "morphing-mav", "--config", "0,0,0,0", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert "inertia_rate" not in d
    assert main(["mass", "morphing-mav", "--config", "0,0,15,15", "--rates", "0,0,20,20"]) == 0
    assert "inertia rate" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args",
    [
        ["--config", "0,0,0,45"],
        ["--config", "1,2,3"],
        ["--config", "0,0,inf,0"],
        ["--rates", "0,0,nan,0"],
        ["--rates", "1,2"],
        ["--rates", "a,0,0,0"],
    ],
)
def test_mass_cli_bad_input_exit_code_2(args, capsys):
    assert main(["mass", "morphing-mav", *args]) == 2
    err = capsys.readouterr().err
    assert ("--config" in err) or ("--rates" in err)
