"""Modal analysis of the Navion against published values, naming, pole counts, CLI.

References (../shared/reference/navion/README.md):
* the independent small-disturbance model with every term (stability axes, constant
  thrust, Zq from CLq, alpha-dot terms) -- the *second* table;
* the Navion report, Appendix 2 (textbook figures, which neglect Zq and round).
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from flightdyn.aero.derivatives import DerivativeModel
from flightdyn.analysis.modes import analyze, modal_parameters, plot_poles
from flightdyn.cli import main
from flightdyn.io.files import load_aircraft

V0 = 176 * 0.3048

FULL_REFERENCE = {  # README, second table
    "short period": complex(-2.496, 2.556),
    "phugoid": complex(-0.0169, 0.2149),
    "roll": complex(-8.431, 0.0),
    "spiral": complex(-0.0082, 0.0),
    "Dutch roll": complex(-0.4867, 2.3467),
}
SEED_003 = {  # the Navion report, Appendix 2: (zeta, wn) or real eigenvalue
    "short period": (0.6957, 3.6083),
    "phugoid": (0.0801, 0.2137),
    "Dutch roll": (0.204, 2.385),
    "roll": -8.43,
    "spiral": -0.0088,
}


@pytest.fixture(scope="module")
def navion():
    return load_aircraft("navion-textbook")


@pytest.fixture(scope="module")
def navion_modes(navion):
    return analyze(navion, V0, 0.0)


def test_navion_names_and_counts(navion_modes):
    _, ss, ma = navion_modes
    names = [m.name for m in ma.modes]
    assert names == ["roll", "short period", "Dutch roll", "phugoid", "spiral", "heading"]
    assert ma.unstable_poles == 0
    assert ma.oscillatory_poles == 6
    assert ma.stable


@pytest.mark.parametrize("mode", list(FULL_REFERENCE))
def test_navion_within_one_percent_of_the_full_small_disturbance_model(navion_modes, mode):
    _, _, ma = navion_modes
    lam = ma[mode].eigenvalue
    ref = FULL_REFERENCE[mode]
    assert abs(lam - ref) / abs(ref) < 0.01, (mode, lam, ref)


@pytest.mark.parametrize("mode", ["short period", "Dutch roll"])
def test_navion_oscillatory_modes_within_two_percent_of_seed_003(navion_modes, mode):
    _, _, ma = navion_modes
    zeta, wn = SEED_003[mode]
    assert ma[mode].zeta == pytest.approx(zeta, rel=0.02)
    assert ma[mode].wn == pytest.approx(wn, rel=0.02)


def test_navion_real_modes_against_seed_003(navion_modes):
    _, _, ma = navion_modes
    assert ma["roll"].eigenvalue.real == pytest.approx(SEED_003["roll"], rel=0.02)
    assert ma["roll"].time_constant == pytest.approx(0.119, rel=0.02)
    assert ma["spiral"].eigenvalue.real == pytest.approx(SEED_003["spiral"], rel=0.10)


def test_navion_phugoid_against_seed_003(navion_modes):
    """The phugoid frequency is within 2 % of the Navion report.  Its damping ratio differs from the
    seed's 0.0801 by about 2.6 %, because the report's textbook figure neglects Zq (the CLq
    term; README): the full reference model's own zeta = 0.0169/|lambda| = 0.0784 is 2.1 %
    from the seed too.  So the full model is held to the full reference (1 %) and the
    Zq-free model to the seed (next test)."""
    _, _, ma = navion_modes
    ph = ma["phugoid"]
    assert ph.wn == pytest.approx(SEED_003["phugoid"][1], rel=0.02)
    ref = FULL_REFERENCE["phugoid"]
    assert ph.zeta == pytest.approx(-ref.real / abs(ref), rel=0.01)


def test_zq_free_model_reproduces_every_seed_003_figure(navion):
    """With CLq = 0 (Zq neglected, as in the textbook figures) every the Navion report value is met
    within 2 % (spiral within 10 %)."""
    d = dataclasses.replace(navion.aero.d, CLq=0.0)
    ac = dataclasses.replace(navion, aero=DerivativeModel(d, navion.aero.reference))
    _, _, ma = analyze(ac, V0, 0.0)
    for mode in ("short period", "phugoid", "Dutch roll"):
        zeta, wn = SEED_003[mode]
        assert ma[mode].zeta == pytest.approx(zeta, rel=0.02), mode
        assert ma[mode].wn == pytest.approx(wn, rel=0.02), mode
    assert ma["roll"].eigenvalue.real == pytest.approx(SEED_003["roll"], rel=0.02)
    assert ma["spiral"].eigenvalue.real == pytest.approx(SEED_003["spiral"], rel=0.10)


def test_modal_parameter_definitions():
    p = modal_parameters(complex(-1.0, 2.0))
    assert p["wn"] == pytest.approx(np.sqrt(5))
    assert p["zeta"] == pytest.approx(1 / np.sqrt(5))
    assert p["period"] == pytest.approx(np.pi)
    assert p["time_to_half"] == pytest.approx(np.log(2))
    assert p["time_to_double"] is None
    assert p["time_constant"] == pytest.approx(1.0)
    q = modal_parameters(0.061)  # Grant's thesis, Table 3-3: tau = -16.393 s
    assert q["time_constant"] == pytest.approx(-16.393, rel=1e-4)
    assert q["time_to_double"] == pytest.approx(np.log(2) / 0.061)
    assert q["time_to_half"] is None and q["period"] is None


def test_mode_shapes_are_normalised_eigenvectors(navion_modes):
    _, ss, ma = navion_modes
    for m in ma.modes:
        mags = np.array([v[0] for v in m.shape.values()])
        assert np.sum(mags**2) == pytest.approx(1.0)
        k = int(np.argmax(mags))
        assert list(m.shape.values())[k][1] == pytest.approx(0.0, abs=1e-9)
        lam = m.eigenvalue if m.wn > 0 else 0.0
        np.testing.assert_allclose(ss.A @ m.vector, lam * m.vector, atol=1e-7 * max(1.0, abs(lam)))
    # short period: mostly w (alpha) and q in phase quadrature-ish; phugoid: mostly u
    assert max(ma["phugoid"].shape, key=lambda s: ma["phugoid"].shape[s][0]) == "u"
    assert max(ma["roll"].shape, key=lambda s: ma["roll"].shape[s][0]) == "p"


def test_unstable_spiral_is_counted_and_named(navion):
    """Clb -0.074 -> -0.03 breaks Clb Cnr > Cnb Clr (the spiral stability condition, Etkin &
    Reid ch. 6 / Nelson ch. 5): one unstable real pole, still named spiral."""
    d = dataclasses.replace(navion.aero.d, Clb=-0.03)
    ac = dataclasses.replace(navion, aero=DerivativeModel(d, navion.aero.reference))
    _, _, ma = analyze(ac, V0, 0.0)
    assert ma.unstable_poles == 1
    sp = ma["spiral"]
    assert sp.eigenvalue.real > 0 and not sp.stable
    assert sp.time_to_double == pytest.approx(np.log(2) / sp.eigenvalue.real)
    assert sp.time_constant < 0


def test_naming_in_a_coupled_model(navion):
    """In a 30 deg banked turn the planes couple; the five classical modes are still found
    and marked by their longitudinal fraction."""
    tr, ss, ma = analyze(navion, V0, 0.0, bank=np.radians(30))
    assert not ss.decoupled
    for name in ("short period", "phugoid", "Dutch roll", "roll", "spiral"):
        assert ma.get(name) is not None, [m.name for m in ma.modes]
    assert ma["short period"].longitudinal_fraction > 0.9
    assert ma["Dutch roll"].longitudinal_fraction < 0.1


def test_position_states_add_neutral_modes(navion):
    _, _, ma = analyze(navion, V0, 0.0, position=True)
    names = [m.name for m in ma.modes]
    for name in ("short period", "phugoid", "Dutch roll", "roll", "spiral"):
        assert name in names
    assert ma.unstable_poles == 0


def test_subsystems(navion):
    _, lon, ml = analyze(navion, V0, 0.0, subsystem="longitudinal")
    assert lon.states == ("u", "w", "q", "theta")
    assert [m.name for m in ml.modes] == ["short period", "phugoid"]
    _, lat, mt = analyze(navion, V0, 0.0, subsystem="lateral")
    assert [m.name for m in mt.modes] == ["roll", "Dutch roll", "spiral", "heading"]


def test_plot_poles(navion_modes, tmp_path):
    path = tmp_path / "poles.png"
    plot_poles(navion_modes[2], path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_modes_json_layout(capsys):
    assert main(["modes", "navion-textbook", "--speed", "176 ft/s", "--altitude", "0 m", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["unstable_poles"] == 0 and out["oscillatory_poles"] == 6
    m = {x["name"]: x for x in out["modes"]}
    for key in ("name", "eigenvalue", "wn", "zeta", "period", "time_constant", "time_to_half", "shape"):
        assert key in m["short period"]
    assert m["short period"]["eigenvalue"][1] > 0
    assert set(m["short period"]["shape"]) == {"u", "w", "q", "theta", "v", "p", "r", "phi", "psi"}
    roll = m["roll"]["shape"]  # unit-norm eigenvector: magnitude (SI) and phase_deg per state
    assert set(roll["p"]) == {"magnitude", "phase_deg"}
    assert sum(v["magnitude"] ** 2 for v in roll.values()) == pytest.approx(1.0, rel=1e-9)
    lam = complex(*m["Dutch roll"]["eigenvalue"])
    assert abs(lam - FULL_REFERENCE["Dutch roll"]) / abs(FULL_REFERENCE["Dutch roll"]) < 0.01


def test_cli_modes_table_and_plot(capsys, tmp_path):
    png = tmp_path / "p.png"
    assert main(["modes", "navion-textbook", "--speed", "176 ft/s", "--plot", "--plot-file", str(png)]) == 0
    text = capsys.readouterr().out
    assert "short period" in text and "Dutch roll" in text and "unstable poles: 0" in text
    assert png.exists()


def test_cli_linearize_json(capsys):
    assert main(["linearize", "navion-textbook", "--speed", "53.6448", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["states"] == ["u", "w", "q", "theta", "v", "p", "r", "phi", "psi"]
    assert out["inputs"] == ["elevator", "aileron", "rudder", "throttle"]
    A = np.array(out["A"])
    assert A.shape == (9, 9)
    ev = np.linalg.eigvals(A)
    assert np.min(np.abs(ev - FULL_REFERENCE["roll"])) < 0.01 * 8.431


def test_cli_bad_input_exits_2(capsys):
    assert main(["modes", "navion-textbook", "--speed", "10 ft/s"]) == 2
    assert "stall" in capsys.readouterr().err
    assert main(["modes", "navion-textbook", "--speed", "fast"]) == 2


class _AsymmetricAero:
    """Cl += Cl_alpha alpha and Cm += Cm_beta beta: an asymmetric aircraft (Grant's thesis, sec.
    3.3.2) whose planes couple even in straight flight."""

    uses_alpha_dot = True

    def __init__(self, base, cla, cmb):
        self.base, self.reference, self.cla, self.cmb = base, base.reference, cla, cmb

    def coefficients(self, flow, controls):
        co = self.base.coefficients(flow, controls)
        return dataclasses.replace(
            co, Cl=co.Cl + self.cla * np.asarray(flow.alpha), Cm=co.Cm + self.cmb * np.asarray(flow.beta)
        )


def test_naming_of_an_asymmetric_coupled_aircraft(navion, navion_modes):
    """Moderate asymmetry: the eigenvalues move, the planes couple (coupled flags), and the
    names continue from the symmetric aircraft's (each named oscillation is the coupled
    eigenvalue nearest the symmetric one of that name); the spiral turns unstable and is
    counted."""
    ac = dataclasses.replace(navion, aero=_AsymmetricAero(navion.aero, 0.3, 0.1))
    _, ss, ma = analyze(ac, V0, 0.0)
    sym = navion_modes[2]
    assert not ss.decoupled
    for name in ("short period", "phugoid", "Dutch roll", "roll", "spiral", "heading"):
        assert ma.get(name) is not None, [m.name for m in ma.modes]
    upper = [e for e in ma.eigenvalues if e.imag > 0]
    for name in ("short period", "phugoid", "Dutch roll"):
        ref = sym[name].eigenvalue
        assert ma[name].eigenvalue == min(upper, key=lambda e: abs(e - ref)), name
    assert ma["spiral"].eigenvalue.real > 0 and ma.unstable_poles == 1
    assert ma.oscillatory_poles == 6
    assert any(m.coupled for m in ma.modes)
