"""Trim: steady-flight identities, constant thrust, largest sideslip, infeasibility."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from flightdyn.analysis.trim import max_sideslip, required_thrust_curve, stall_speed, trim, trim_constant_thrust
from flightdyn.cli import main
from flightdyn.dynamics import evaluate
from flightdyn.errors import FlightdynError, TrimError
from flightdyn.io.files import load_aircraft
from flightdyn.morphing.aircraft import config_for

V0 = 176 * 0.3048
G = 9.80665


@pytest.fixture(scope="module")
def navion():
    return load_aircraft("navion-textbook")


@pytest.fixture(scope="module")
def navion_prop():
    return load_aircraft("navion")


def _accel(ac, tr):
    return evaluate(0.0, tr.state, tr.controls, ac).xdot[3:9]


def test_level_trim_is_an_equilibrium(navion):
    tr = trim(navion, V0, 0.0)
    assert np.max(np.abs(_accel(navion, tr))) < 1e-8
    assert tr.condition == "level"
    assert tr.load_factor == pytest.approx(1.0, abs=1e-9)
    # lift = weight and (thrust along the path) = drag
    assert tr.lift == pytest.approx(tr.weight, rel=1e-3)
    assert tr.thrust * np.cos(tr.alpha) == pytest.approx(tr.drag, rel=1e-9)
    assert abs(tr.beta) < 1e-12 and abs(tr.phi) < 1e-12


@pytest.mark.parametrize("bank_deg", [30.0, 60.0])
def test_level_turn_identities(navion, bank_deg):
    """Steady level coordinated turn: the specific force is f = a - g with |a| = V psi_dot
    horizontal, so n = sqrt(1 + (V psi_dot/g)^2) = 1/cos(mu), tan(mu) = V psi_dot / g
    exactly (mu: bank of the lift about the velocity), and the body bank obeys
    sin(phi) cos(theta) = cos(beta) sin(mu) (Stevens & Lewis sec. 3.6)."""
    tr = trim(navion, V0, 0.0, bank=np.radians(bank_deg))
    ev = evaluate(0.0, tr.state, tr.controls, navion)
    assert np.max(np.abs(ev.xdot[3:9])) < 1e-8
    assert abs(float(ev.ny)) < 1e-9  # ball centred
    assert abs(tr.climb_rate) < 1e-9
    x = V0 * tr.turn_rate / G
    assert tr.load_factor == pytest.approx(np.sqrt(1 + x * x), rel=1e-9)
    mu = np.arccos(1 / tr.load_factor)
    assert np.sin(tr.phi) * np.cos(tr.theta) == pytest.approx(np.cos(tr.beta) * np.sin(mu), rel=1e-9)


def test_level_turn_textbook_relations(navion):
    """n = 1/cos(bank), psi_dot = g tan(bank)/V: exact for the bank of the lift, and for the
    body bank up to a relative error of order theta^2 (theta ~ alpha cos(bank) ~ 0.01 rad at
    30 deg here), so 1e-3 bounds it."""
    b = np.radians(30.0)
    tr = trim(navion, V0, 0.0, bank=b)
    assert tr.theta**2 < 1e-3
    assert tr.load_factor == pytest.approx(1 / np.cos(b), rel=1e-3)
    assert tr.turn_rate == pytest.approx(G * np.tan(b) / V0, rel=1e-3)


def test_turn_by_rate_and_by_load_factor_agree_with_bank(navion):
    ref = trim(navion, V0, 0.0, bank=np.radians(45))
    by_rate = trim(navion, V0, 0.0, turn_rate=ref.turn_rate)
    by_n = trim(navion, V0, 0.0, load_factor=ref.load_factor)
    for tr in (by_rate, by_n):
        assert tr.phi == pytest.approx(ref.phi, abs=1e-7)
        assert tr.turn_rate == pytest.approx(ref.turn_rate, rel=1e-7)
        assert tr.controls["elevator"] == pytest.approx(ref.controls["elevator"], abs=1e-7)


def test_climb_and_excess_power(navion):
    """Steady climb: climb rate = V sin(gamma), and along the path
    T cos(alpha) cos(beta) - D = W sin(gamma), i.e. excess power (T_path - D) V = W * climb
    rate (Anderson, *Aircraft Performance and Design*, ch. 5)."""
    g = np.radians(4.0)
    tr = trim(navion, V0, 1000.0, gamma=g)
    assert tr.condition == "climb"
    assert tr.climb_rate == pytest.approx(V0 * np.sin(g), rel=1e-9)
    t_path = tr.thrust * np.cos(tr.alpha) * np.cos(tr.beta)
    assert (t_path - tr.drag) * V0 == pytest.approx(tr.weight * tr.climb_rate, rel=1e-8)
    level = trim(navion, V0, 1000.0)
    assert tr.thrust > level.thrust


def test_steepest_climb_uses_full_throttle(navion):
    with pytest.raises(TrimError) as e:
        trim(navion, V0, 0.0, gamma=np.radians(30))
    assert e.value.constraint == "throttle"
    g_max = e.value.nearest
    assert 0 < g_max < np.radians(30)
    tr = trim(navion, V0, 0.0, gamma=g_max)
    assert tr.controls["throttle"] == pytest.approx(1.0, abs=2e-3)
    # the 800 lbf engine: sin(gamma_max) ~ (T_max - D)/W
    assert np.sin(g_max) == pytest.approx((navion.propulsion[0].max_thrust - tr.drag) / tr.weight, rel=0.01)


def test_steady_sideslip(navion):
    b = np.radians(5.0)
    tr = trim(navion, V0, 0.0, sideslip=b)
    assert np.max(np.abs(_accel(navion, tr))) < 1e-8
    assert tr.beta == pytest.approx(b)
    assert tr.controls["rudder"] > 0  # rudder TE left (positive) holds +beta (Cnb > 0, Cndr < 0)
    assert tr.phi != 0


def test_max_sideslip_matches_the_linear_moment_balance(navion):
    """Grant's thesis, Fig. 3-27 search with +/-15 deg surfaces.  For the derivative model the
    rolling and yawing moment balance is linear in beta, da, dr:
    [Clda Cldr; Cnda Cndr] [da; dr] = -[Clb; Cnb] beta; the rudder saturates at 15 deg."""
    res = max_sideslip(navion, V0, 0.0, limit=np.radians(15))
    assert res.saturating == "rudder"
    d = navion.aero.d
    c = d.controls
    M = np.array([[d.Clb, c["aileron"]["Cl"]], [d.Cnb, c["aileron"]["Cn"]]])
    rhs = -np.array([c["rudder"]["Cl"], c["rudder"]["Cn"]]) * np.radians(15)
    beta_lin, _ = np.linalg.solve(M, rhs)
    assert res.beta == pytest.approx(beta_lin, abs=np.radians(0.02))  # bisection tolerance 0.01 deg
    assert res.trim.controls["rudder"] == pytest.approx(np.radians(15), abs=np.radians(0.05))
    small = max_sideslip(navion, V0, 0.0, limit=np.radians(10))
    assert small.beta == pytest.approx(beta_lin * 10 / 15, abs=np.radians(0.02))
    neg = max_sideslip(navion, V0, 0.0, limit=np.radians(15), direction=-1)
    assert neg.beta == pytest.approx(-res.beta, abs=np.radians(0.02))


def test_constant_thrust_both_branches(navion_prop):
    """Grant's thesis, sec. 3.4: at a given thrust the aircraft trims where the drag curve meets
    the thrust line -- with induced drag there are two speeds, either side of the
    minimum-drag speed."""
    T = 1600.0
    res = trim_constant_thrust(navion_prop, 1000.0, thrust=T)
    assert res.fast is not None and res.slow is not None
    for tr in (res.fast, res.slow):
        assert tr.thrust == pytest.approx(T, rel=1e-7)
        assert np.max(np.abs(_accel(navion_prop, tr))) < 1e-6
        assert tr.thrust * np.cos(tr.alpha) == pytest.approx(tr.drag, rel=1e-9)
    ok = np.isfinite(res.required_thrust)
    v_md = res.speeds[ok][np.argmin(res.required_thrust[ok])]
    assert res.slow.speed < v_md < res.fast.speed
    assert np.nanmin(res.required_thrust) < T


def test_constant_thrust_with_linear_drag_has_one_branch(navion):
    """The textbook set has CD = CD0 + CDa alpha: with alpha = (W/qS - CL0)/CLa the drag is
    qS (CD0 - CDa CL0/CLa) + W CDa/CLa, rising monotonically with speed (CD0 > CDa CL0/CLa),
    so only the fast branch exists."""
    d = navion.aero.d
    assert d.CD0 > d.CDa * d.CL0 / d.CLa
    level = trim(navion, V0, 0.0)
    res = trim_constant_thrust(navion, 0.0, thrust=level.thrust)
    assert res.slow is None
    assert res.fast.speed == pytest.approx(V0, rel=1e-6)


def test_constant_thrust_between_the_samples_and_at_the_ends(navion_prop):
    """Crossings the sampled curve does not show by a change of sign: a thrust just above the
    minimum drag (both trims between the samples next to the minimum-drag speed), one between
    the last sampled speed's requirement and full throttle's (trimmed between that speed and
    the top speed), and full throttle itself (at the top speed).  Each is the thrust of a
    level trim at a speed: it flies there again."""
    grid = trim_constant_thrust(navion_prop, 1000.0, thrust=1600.0)
    T = grid.required_thrust
    j = int(np.nanargmin(T))
    v_top_sampled = grid.speeds[np.isfinite(T)][-1]
    for V, branch in ((0.5 * (grid.speeds[j - 1] + grid.speeds[j]), "slow"), (1.02 * v_top_sampled, "fast")):
        ref = trim(navion_prop, float(V), 1000.0)
        assert ref.thrust < T[j] or ref.thrust > np.nanmax(T)  # not a crossing of the samples
        res = trim_constant_thrust(navion_prop, 1000.0, thrust=ref.thrust)
        assert getattr(res, branch).speed == pytest.approx(V, rel=1e-8)
        assert getattr(res, branch).thrust == pytest.approx(ref.thrust, rel=1e-8)
        if branch == "slow":  # and its other branch past the minimum-drag speed
            assert grid.speeds[j - 1] < res.slow.speed < res.fast.speed < grid.speeds[j + 1]
    full = trim_constant_thrust(navion_prop, 1000.0, throttle=1.0)
    assert full.fast.controls["throttle"] == pytest.approx(1.0, abs=1e-9) and full.fast.speed > v_top_sampled
    with pytest.raises(TrimError) as e:
        trim_constant_thrust(navion_prop, 1000.0, thrust=full.fast.thrust * 1.01)
    assert e.value.nearest == pytest.approx(full.fast.thrust, rel=1e-6)


def test_constant_thrust_below_minimum_drag(navion_prop):
    with pytest.raises(TrimError) as e:
        trim_constant_thrust(navion_prop, 1000.0, thrust=1000.0)
    assert e.value.constraint == "thrust"
    speeds, T, D, _ = required_thrust_curve(navion_prop, 1000.0, np.linspace(36, 60, 13))
    assert e.value.nearest == pytest.approx(np.nanmin(T), rel=0.02)


def test_below_the_least_thrust_at_the_lowest_trimmable_speed_says_what_limits_it():
    """The morphing MAV at 0/0/15/15 deg trims level from about 15.5 m/s up: at the sampled
    speeds below it the elevator is at its -15 deg limit.  The least required thrust of the
    trimmable speeds is then at the lowest one, not at the minimum-drag speed (the
    required thrust still falls towards lower speeds there), and the error says so."""
    mav = load_aircraft("morphing-mav")
    cfg = config_for(mav, [0, 0, np.radians(15), np.radians(15)])
    with pytest.raises(TrimError) as e:
        trim_constant_thrust(mav, 50.0, thrust=0.5, config=cfg, speed_range=(12.0, 40.0), n_grid=15)
    speeds, T, _, _ = required_thrust_curve(mav, 50.0, np.geomspace(12.0, 40.0, 15), config=cfg)
    ok = np.flatnonzero(np.isfinite(T))
    j = ok[0]
    assert j > 0 and T[j + 1] > T[j]  # the curve rises from the lowest trimmable speed
    assert e.value.constraint == "thrust" and e.value.nearest == T[j]
    with pytest.raises(TrimError) as below:
        trim(mav, float(speeds[j - 1]), 50.0, config=cfg, diagnose=False)
    assert below.value.constraint == "elevator"
    msg = str(e.value)
    assert f"at {speeds[j]:.2f} m/s" in msg and "lowest trimmable speed, not the minimum-drag speed" in msg
    assert f"at {speeds[j - 1]:.2f} m/s the elevator reaches its limit" in msg
    # a drag polar with its minimum inside the trimmable speeds: the minimum-drag speed
    navion_prop = load_aircraft("navion")
    with pytest.raises(TrimError) as e:
        trim_constant_thrust(navion_prop, 1000.0, thrust=1000.0)
    assert str(e.value).endswith("(minimum-drag speed)")


def test_constant_throttle(navion_prop):
    res = trim_constant_thrust(navion_prop, 1000.0, throttle=0.6)
    assert res.fast is not None
    assert res.fast.controls["throttle"] == pytest.approx(0.6, abs=1e-7)


def test_constant_throttle_json_has_no_nulls_and_stops_at_full_throttle(navion_prop, capsys):
    """docs/analysis.md: the required-thrust curve is sampled up to full throttle and stops
    there.  The JSON holds no null numbers: every curve sample is a trim (drag = thrust
    along the path, throttle within its limit) and the thrust of a throttle trim is the
    thrust at the fast-branch trim."""
    assert main(["trim", "navion", "--throttle", "0.9", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert isinstance(out["thrust"], float) and out["thrust_source"] == "fast trim"
    assert out["thrust"] == pytest.approx(out["fast"]["thrust"], rel=1e-12)
    assert out["fast"]["controls"]["throttle"] == pytest.approx(0.9, abs=1e-7)
    c = out["curve"]
    assert len(c["speed"]) == len(c["required_thrust"]) == len(c["drag"]) > 5
    for key in ("speed", "required_thrust", "drag"):
        assert all(isinstance(v, float) and np.isfinite(v) for v in c[key]), key
    assert np.all(np.diff(c["speed"]) > 0)
    # the last sample still trims (at most full throttle); the next grid speed would not
    res = trim_constant_thrust(navion_prop, 0.0, throttle=0.9)
    v_last = res.speeds[-1]
    assert trim(navion_prop, v_last, 0.0).controls["throttle"] <= 1.0
    step = res.speeds[-1] / res.speeds[-2]
    with pytest.raises(TrimError) as e:
        trim(navion_prop, v_last * step**2, 0.0)
    assert e.value.constraint == "throttle"
    # a given thrust is reported as given
    assert res.to_dict()["thrust"] == pytest.approx(res.fast.thrust)
    assert trim_constant_thrust(navion_prop, 0.0, thrust=1600.0).to_dict()["thrust"] == 1600.0


def test_below_stall_speed(navion):
    with pytest.raises(TrimError) as e:
        trim(navion, 20.0, 0.0)
    assert e.value.constraint == "stall speed"
    assert "stall" in str(e.value)
    v_s, _ = stall_speed(navion, 0.0)
    near = e.value.nearest
    assert v_s <= near < 1.05 * v_s
    trim(navion, near, 0.0)  # the nearest value trims


def test_bank_89_and_structural_limit(navion):
    with pytest.raises(TrimError) as e:
        trim(navion, V0, 0.0, bank=np.radians(89))
    assert e.value.constraint == "bank" and "89" in str(e.value)
    with pytest.raises(TrimError) as e:
        trim(navion, V0, 0.0, bank=np.radians(80))
    assert e.value.constraint == "load factor"
    assert e.value.nearest == pytest.approx(np.arccos(1 / navion.limits.nz_max))
    with pytest.raises(TrimError, match="structural"):
        trim(navion, V0, 0.0, load_factor=5.0)


def test_beyond_full_throttle(navion):
    with pytest.raises(TrimError) as e:
        trim(navion, 150.0, 0.0)
    assert e.value.constraint == "throttle"
    v_max = e.value.nearest
    assert 60 < v_max < 150
    assert trim(navion, v_max, 0.0).controls["throttle"] == pytest.approx(1.0, abs=5e-3)
    with pytest.raises(TrimError):
        trim(navion, 1.01 * v_max, 0.0, diagnose=False)


def test_sideslip_beyond_rudder(navion):
    with pytest.raises(TrimError) as e:
        trim(navion, V0, 0.0, sideslip=np.radians(30))
    assert e.value.constraint == "rudder"
    assert np.degrees(e.value.nearest) == pytest.approx(15.38, abs=0.1)


def test_conflicting_conditions(navion):
    with pytest.raises(TrimError, match="not"):
        trim(navion, V0, 0.0, bank=0.3, sideslip=0.1)
    with pytest.raises(FlightdynError):
        trim(navion, -5.0, 0.0)


def test_turn_in_wind_is_refused(navion):
    from flightdyn.dynamics import Environment

    with pytest.raises(TrimError, match="wind"):
        trim(navion, V0, 0.0, bank=0.3, env=Environment(wind_ned=(5.0, 0.0, 0.0)))


def test_trim_in_a_steady_wind_is_air_relative(navion):
    from flightdyn.dynamics import Environment

    env = Environment(wind_ned=(-10.0, 4.0, 0.0))
    tr = trim(navion, V0, 0.0, env=env)
    ev = evaluate(0.0, tr.state, tr.controls, navion, env)
    assert float(ev.V) == pytest.approx(V0, rel=1e-12)
    assert float(ev.alpha) == pytest.approx(tr.alpha, abs=1e-12)
    still = trim(navion, V0, 0.0)
    assert tr.controls["elevator"] == pytest.approx(still.controls["elevator"], abs=1e-9)


def test_simulate_still_trims(navion):
    from flightdyn.simulation import simulate

    res = simulate(navion, duration=1.0, trim={"speed": V0, "altitude": 1000.0}, integrator="adaptive")
    assert res.stop_reason == "duration"
    assert res.history["altitude"][-1] == pytest.approx(1000.0, abs=1e-3)


def test_cli_trim(capsys):
    assert main(["trim", "navion-textbook", "--speed", "176 ft/s", "--altitude", "0 m", "--bank", "30", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["condition"] == "turn" and out["phi_deg"] == pytest.approx(30.0)
    assert out["load_factor"] == pytest.approx(1 / np.cos(np.radians(30)), rel=1e-3)
    assert main(["trim", "navion", "--thrust", "1600 N", "--altitude", "1000 m", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["fast"]["speed"] > out["slow"]["speed"]
    assert main(["trim", "navion-textbook", "--speed", "176 ft/s", "--max-sideslip", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["saturating"] == "rudder" and out["limit_deg"] == pytest.approx(15.0)


def test_cli_trim_errors_exit_2(capsys):
    assert main(["trim", "navion-textbook", "--speed", "176 ft/s", "--bank", "89"]) == 2
    err = capsys.readouterr().err
    assert "bank" in err and "89" in err
    assert main(["trim", "navion-textbook", "--speed", "40 ft/s"]) == 2
    assert "stall" in capsys.readouterr().err
    assert main(["trim", "navion-textbook", "--speed", "50", "--thrust", "1000"]) == 2
    assert main(["trim", "navion-textbook"]) == 2


class _DragConfigAero:
    """The aircraft's aero plus a configuration variable adding drag, CD += k_d * d_sym."""

    uses_alpha_dot = True

    def __init__(self, base, k_d):
        self.base, self.reference, self.k_d = base, base.reference, k_d

    def coefficients(self, flow, controls):
        co = self.base.coefficients(flow, controls)
        dCD = self.k_d * np.asarray(flow.config.get("d_sym", 0.0))
        a = np.asarray(flow.alpha)
        return dataclasses.replace(co, CX=co.CX - dCD * np.cos(a), CZ=co.CZ - dCD * np.sin(a))


def test_constant_thrust_speed_follows_the_configuration_drag(navion_prop):
    """Grant's thesis, Fig. 3-29: at one thrust, a configuration with more drag trims slower on the
    fast branch (drag = thrust is met at a lower dynamic pressure)."""
    ac = dataclasses.replace(navion_prop, aero=_DragConfigAero(navion_prop.aero, k_d=0.01))
    speeds = [trim_constant_thrust(ac, 1000.0, thrust=2000.0, config={"d_sym": s}).fast.speed for s in (0.0, 0.5, 1.0)]
    assert speeds[0] > speeds[1] > speeds[2]
    base = trim_constant_thrust(navion_prop, 1000.0, thrust=2000.0).fast.speed
    assert speeds[0] == pytest.approx(base, rel=1e-9)


def test_cli_constant_thrust_plot(tmp_path, capsys):
    png = tmp_path / "drag.png"
    assert main(["trim", "navion", "--thrust", "1600", "--altitude", "1000", "--plot", str(png)]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert "fast" in capsys.readouterr().out


def test_docs_examples_are_real_output(capsys):
    """docs/analysis.md quotes `$ flightdyn trim ...` commands with their error line: each is
    run and must exit 2 with exactly that line; the glide example trims a descending glide
    whose drag is balanced by the weight along the path.  docs/spin.md points to a README
    the package ships."""
    import re
    import shlex
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    lines = (root / "docs" / "analysis.md").read_text().splitlines()
    pairs = [
        (lines[i].strip()[2:], lines[i + 1].strip())
        for i in range(len(lines) - 1)
        if lines[i].strip().startswith("$ flightdyn trim") and lines[i + 1].strip().startswith("error:")
    ]
    assert len(pairs) >= 2
    for cmd, expected in pairs:
        args = shlex.split(cmd)[1:]
        assert main(args) == 2, cmd
        err = capsys.readouterr().err
        assert expected in err.splitlines(), (cmd, err)
    assert "12.19 m/s" not in "\n".join(lines)
    assert any(
        l.strip().removeprefix("$ ") == "flightdyn trim model-a --speed 36" for l in lines
    )  # runs: test_docs_snippets
    assert "--no-linear" in "\n".join(lines) and "stable_linear" in "\n".join(lines)
    ac = load_aircraft("model-a")
    tr = trim(ac, 36.0, 0.0)
    assert tr.condition == "glide" and tr.gamma < 0 and tr.thrust == 0.0
    assert tr.climb_rate == pytest.approx(36.0 * np.sin(tr.gamma), rel=1e-9)
    assert tr.drag == pytest.approx(tr.weight * np.sin(-tr.gamma), rel=1e-3)
    doc = " ".join(re.findall(r"-?\d+\.\d+", "\n".join(l for l in lines if "glide," in l or "drag 618" in l)))
    for v in (f"{np.degrees(tr.alpha):.2f}", f"{np.degrees(tr.gamma):.2f}", f"{tr.climb_rate:.2f}", f"{tr.drag:.2f}"):
        assert v in doc, (v, doc)
    spin_md = (root / "docs" / "spin.md").read_text()
    assert "reference README" not in spin_md
    assert "src/flightdyn/data/tm4009/reference/README.md" in spin_md
    assert (root / "src" / "flightdyn" / "data" / "tm4009" / "reference" / "README.md").exists()


# Trims of the bundled navion and of the morphing MAV at the configuration 0/0/15/15 deg, each
# checked against the steady-flight force balance and the turn kinematics below.
STEADY_TRIMS = {
    "navion level": ("navion", 60.0, 1000.0, {}),
    "navion climb": ("navion", 55.0, 1000.0, {"gamma": 2.0}),
    "navion turn": ("navion", 60.0, 1000.0, {"bank": 30.0}),
    "mav level": ("morphing-mav", 22.0, 50.0, {}),
    "mav climb": ("morphing-mav", 22.0, 50.0, {"gamma": 3.0}),
    "mav turn": ("morphing-mav", 22.0, 50.0, {"bank": 20.0}),
}


@pytest.mark.parametrize("case", list(STEADY_TRIMS))
def test_trims_balance_the_forces(case):
    """Each trim is a steady flight: every body
    acceleration vanishes (and the lateral load factor in a turn); along the air path
    T cos(alpha) cos(beta) = D + W sin(gamma) (thrust along body x); normal to it the force
    is W cos(gamma) in straight flight, L + T sin(alpha) = W cos(gamma) up to the side force
    of the MAV's small sideslip; in a level turn of radius R = V/psi_dot the wind-axis bank mu
    (n = 1/cos(mu)) obeys tan(mu) = V^2/(g R), sin(phi) cos(theta) = cos(beta) sin(mu), so
    tan(phi) = V^2/(g R) to within (theta^2 + beta^2)/cos^2(phi) (Stevens & Lewis sec. 3.6)."""
    name, V, h, cond = STEADY_TRIMS[case]
    ac = load_aircraft(name)
    cfg = config_for(ac, [0, 0, np.radians(15), np.radians(15)]) if name == "morphing-mav" else None
    kw = {k: np.radians(v) for k, v in cond.items()}
    tr = trim(ac, V, h, config=cfg, **kw)
    if "gamma" in kw:
        assert tr.gamma == pytest.approx(kw["gamma"], abs=1e-12)
    if "bank" in kw:
        assert tr.phi == pytest.approx(kw["bank"], abs=1e-12)
    ev = evaluate(0.0, tr.state, tr.controls, ac, config=cfg)
    assert np.max(np.abs(ev.xdot[3:9])) < 1e-12 and abs(float(ev.ny)) < 1e-12
    a, b, gam, W = tr.alpha, tr.beta, tr.gamma, tr.weight
    assert W == pytest.approx(ac.mass.state(0.0).mass * G, rel=1e-12)
    vhat = np.array([np.cos(a) * np.cos(b), np.sin(b), np.sin(a) * np.cos(b)])
    Fa, F, T = np.asarray(ev.aero_force), np.asarray(ev.force), float(ev.thrust)
    D, L = -Fa @ vhat, Fa[0] * np.sin(a) - Fa[2] * np.cos(a)
    assert T * np.cos(a) * np.cos(b) == pytest.approx(D + W * np.sin(gam), rel=1e-12, abs=1e-12 * W)
    assert -ev.xdot[2] == pytest.approx(V * np.sin(gam), abs=1e-12)
    n = np.sqrt(F @ F - (F @ vhat) ** 2) / W  # load factor normal to the path
    if tr.turn_rate == 0.0:
        assert n == pytest.approx(np.cos(gam), rel=1e-12)
        assert L + T * np.sin(a) == pytest.approx(W * np.cos(gam), rel=1e-12 if b == 0.0 else 1e-8)
    else:
        R = V / tr.turn_rate
        mu = np.arccos(1.0 / n)
        assert np.tan(mu) == pytest.approx(V**2 / (G * R), rel=1e-12)
        assert np.sin(tr.phi) * np.cos(tr.theta) == pytest.approx(np.cos(b) * np.sin(mu), rel=1e-12)
        assert abs(np.tan(tr.phi) / (V**2 / (G * R)) - 1) < (tr.theta**2 + b**2) / np.cos(tr.phi) ** 2
