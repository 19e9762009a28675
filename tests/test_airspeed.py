"""True, calibrated and equivalent airspeed (ISA): closed forms, the pitot identity that
defines CAS, JSBSim's airspeeds (peer), and airspeeds given as CAS or EAS in Python, in
scenario files and on the command line, with the CAS and EAS channels of the history."""

from __future__ import annotations

import numpy as np
import pytest

from flightdyn.atmosphere import (
    A0,
    P0,
    calibrated_airspeed,
    equivalent_airspeed,
    impact_pressure,
    isa,
    parse_airspeed,
    true_airspeed,
)
from flightdyn.errors import InputError

KT = 1852.0 / 3600.0
H = np.array([0.0, 1000.0, 3048.0, 5000.0, 11000.0, 15000.0])


def test_eas_is_tas_times_the_square_root_of_the_density_ratio():
    V = np.array([30.0, 60.0, 120.0])[:, None]
    s = isa(H)
    rho0 = float(isa(0.0).density)
    np.testing.assert_allclose(equivalent_airspeed(V, H), V * np.sqrt(s.density / rho0), rtol=1e-14)
    assert rho0 == pytest.approx(1.225, rel=1e-6)


@pytest.mark.parametrize("V", [10.0, 100.0, 300.0, 400.0, 700.0])  # up to Mach 2 (Rayleigh branch)
def test_cas_equals_eas_equals_tas_at_sea_level(V):
    assert float(calibrated_airspeed(V, 0.0)) == pytest.approx(V, rel=1e-12)
    assert float(equivalent_airspeed(V, 0.0)) == pytest.approx(V, rel=1e-14)


@pytest.mark.parametrize("mach", [0.1, 0.5, 0.95, 1.0, 1.4, 2.5])
def test_cas_is_the_sea_level_speed_with_the_same_impact_pressure(mach):
    """The definition: qc(CAS, ISA sea level) = qc(TAS, altitude), both branches; and the
    round trip TAS -> CAS -> TAS."""
    s = isa(H)
    tas = mach * s.speed_of_sound
    cas = calibrated_airspeed(tas, H)
    np.testing.assert_allclose(impact_pressure(cas / A0, P0), impact_pressure(mach, s.pressure), rtol=1e-12)
    np.testing.assert_allclose(true_airspeed(cas, H, "CAS"), tas, rtol=1e-12)
    np.testing.assert_allclose(true_airspeed(equivalent_airspeed(tas, H), H, "EAS"), tas, rtol=1e-13)


def test_impact_pressure_closed_forms_meet_at_mach_1():
    """Isentropic: qc/p = 1.2^3.5 - 1 = 0.8929 at Mach 1; Rayleigh: 166.92 M^7/(7 M^2 - 1)^2.5 - 1
    (gamma = 1.4), equal at Mach 1."""
    assert float(impact_pressure(1.0, 1.0)) == pytest.approx(1.2**3.5 - 1.0, rel=1e-14)
    M = np.array([1.0, 1.5, 2.0, 3.0])
    rayleigh = 7.2**3.5 / 6.0 * M**7 / (7 * M**2 - 1) ** 2.5 - 1.0  # 7.2^3.5/6 = 166.92
    assert 7.2**3.5 / 6.0 == pytest.approx(166.92, abs=0.005)
    np.testing.assert_allclose(impact_pressure(M, 1.0), rayleigh, rtol=1e-9)
    assert float(impact_pressure(1.0 - 1e-9, 1.0)) == pytest.approx(float(impact_pressure(1.0 + 1e-9, 1.0)), rel=1e-8)


def test_compressibility_makes_cas_exceed_eas_above_sea_level_and_vanishes_at_low_speed():
    cas, eas = calibrated_airspeed(200.0, 9000.0), equivalent_airspeed(200.0, 9000.0)
    assert cas > eas
    # the compressibility correction grows like M^2: at Mach 0.01 CAS and EAS agree to 1e-5
    a = float(isa(9000.0).speed_of_sound)
    assert float(calibrated_airspeed(0.01 * a, 9000.0) / equivalent_airspeed(0.01 * a, 9000.0)) == pytest.approx(
        1.0, abs=1e-5
    )
    assert A0 / KT == pytest.approx(661.48, abs=0.005)  # a0 = 340.294 m/s = 661.48 kt (ICAO)


def test_cas_and_eas_match_jsbsim():
    """JSBSim's velocities/vc-kts and ve-kts (FGAuxiliary: the same isentropic and Rayleigh
    pitot formulas) at geometric altitude h, against flightdyn's at the geopotential
    altitude h R/(R + h) (R = 6356766 m, U.S. Standard Atmosphere 1976).  Measured residual
    below 3e-6 (the two atmospheres' constants differ by a few parts per million, see
    test_jsbsim_crosscheck.test_atmosphere_offset); tolerance 1e-5."""
    jsbsim = pytest.importorskip("jsbsim", reason="JSBSim's Python bindings (the 'peers' extra) are needed")
    from test_jsbsim_crosscheck import FT, new_fdm

    fdm = new_fdm("fd_navion_textbook", 0.01)
    R = 6356766.0
    for h, mach in ((0.0, 0.3), (1000.0, 0.2), (5000.0, 0.5), (10000.0, 0.8), (11000.0, 1.3), (15000.0, 2.0)):
        fdm["ic/h-sl-ft"], fdm["ic/mach"] = h / FT, mach
        fdm.run_ic()
        vt, hgp = fdm["velocities/vt-fps"] * FT, h * R / (R + h)
        assert fdm["velocities/vc-kts"] * KT == pytest.approx(float(calibrated_airspeed(vt, hgp)), rel=1e-5), h
        assert fdm["velocities/ve-kts"] * KT == pytest.approx(float(equivalent_airspeed(vt, hgp)), rel=1e-5), h
    assert jsbsim is not None


def test_parse_airspeed():
    assert parse_airspeed("120 kt CAS") == (pytest.approx(120 * KT), "CAS")
    assert parse_airspeed("120 KCAS") == (pytest.approx(120 * KT), "CAS")
    assert parse_airspeed("61 m/s eas") == (61.0, "EAS")
    assert parse_airspeed("176 ft/s") == (pytest.approx(53.6448), "TAS")
    assert parse_airspeed(55.0) == (55.0, "TAS")
    with pytest.raises(InputError, match="bare number is ambiguous"):
        parse_airspeed("55 CAS")
    assert parse_airspeed("55 CAS", bare_is_si=True) == (55.0, "CAS")
    with pytest.raises(InputError, match="'100 kg CAS'.*wrong dimension"):
        parse_airspeed("100 kg CAS", field="--speed")


# ------------------------------------------------------------------ flying at a calibrated airspeed
@pytest.fixture(scope="module")
def navion():
    import flightdyn as fd

    return fd.load_aircraft("navion")


def test_simulate_at_a_calibrated_airspeed_records_cas_and_eas(navion):
    import flightdyn as fd

    r = fd.simulate(navion, duration=1.0, trim={"speed": "100 kt CAS", "altitude": "5000 ft"})
    h = r.history
    assert h["CAS"][0] == pytest.approx(100 * KT, rel=1e-9)
    assert r.start["speed_cas"] == pytest.approx(100 * KT) and r.start["speed"] == pytest.approx(h["V"][0], rel=1e-9)
    np.testing.assert_allclose(h["EAS"], h["V"] * np.sqrt(isa(h["altitude"]).density / isa(0.0).density), rtol=1e-12)
    np.testing.assert_allclose(h["CAS"], calibrated_airspeed(h["V"], h["altitude"]), rtol=1e-12)
    assert h.units["CAS"] == h.units["EAS"] == "m/s"
    e = fd.simulate(navion, duration=1.0, trim={"speed": "100 kt EAS", "altitude": "5000 ft"})
    assert e.history["EAS"][0] == pytest.approx(100 * KT, rel=1e-9)


def test_scenario_and_command_line_take_cas(tmp_path, navion):
    from flightdyn.cli import main
    from flightdyn.io.files import load_scenario

    f = tmp_path / "s.yaml"
    f.write_text("aircraft: navion\ninitial: {trim: {speed: 100 kt CAS, altitude: 5000 ft}}\nduration: 1 s\n")
    sc, _ = load_scenario(f)
    assert sc.initial.trim.speed.endswith("m/s CAS")
    f.write_text("aircraft: navion\ninitial: {trim: {speed: 100, altitude: 5000 ft}}\n")
    with pytest.raises(InputError, match=r"initial\.trim\.speed.*bare number.*'120 kt CAS'"):
        load_scenario(f)
    out = tmp_path / "o"
    assert (
        main(
            [
                "simulate",
                "navion",
                "--speed",
                "100 kt CAS",
                "--altitude",
                "5000 ft",
                "--duration",
                "1",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    import csv

    rows = list(csv.reader((out / "history.csv").open()))
    col = rows[0].index("CAS [m/s]")
    assert float(rows[1][col]) == pytest.approx(100 * KT, rel=1e-6)
    assert main(["simulate", "navion", "--speed", "100 kg CAS", "--out", str(out)]) == 2


def test_trim_command_takes_cas(capsys):
    import json

    from flightdyn.cli import main

    assert main(["trim", "navion", "--speed", "100 kt CAS", "--altitude", "5000 ft", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["speed"] == pytest.approx(float(true_airspeed(100 * KT, 5000 * 0.3048, "CAS")), rel=1e-12)
    assert float(calibrated_airspeed(out["speed"], out["altitude"])) == pytest.approx(100 * KT, rel=1e-12)
