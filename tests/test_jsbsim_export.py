"""flightdyn's JSBSim export (io/jsbsim.py) flown in JSBSim itself.

The navion-textbook cross-check of test_jsbsim_crosscheck.py flies the export on a flat
planet (coefficients to round-off, doublets to the integrators' residual).  Here: the Ryan
Navion with its momentum-theory propeller on JSBSim's own round, rotating WGS84 earth
(what a FlightGear user flies), its trim and doublet responses compared as perturbations
from the undisturbed flight; the propeller function against flightdyn's thrust; the full
inertia tensor through a torque-free tumble; the pilot's normalised controls; the ground
reactions at rest; the command line.
"""

from __future__ import annotations

import inspect
import json
import math
from dataclasses import replace

import numpy as np
import pytest

_SKIP_ON = {"exc_type": ImportError} if "exc_type" in inspect.signature(pytest.importorskip).parameters else {}
jsbsim = pytest.importorskip(
    "jsbsim",
    reason="JSBSim's Python bindings (pip install jsbsim, the test extra) are needed for the export's cross-check",
    **_SKIP_ON,
)

import flightdyn as fd  # noqa: E402
from flightdyn.inputs import Table  # noqa: E402
from flightdyn.io.jsbsim import export_jsbsim  # noqa: E402

FT, LBF = 0.3048, 4.4482216152605
V0, H0, T = 53.64, 1000.0, 20.0
DT_JS = 0.005


def load(info, folder, dt=DT_JS, flat=False):
    fdm = jsbsim.FGFDMExec(root_dir=str(folder))
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(str(folder))
    assert fdm.load_model(info["name"]), info
    if flat:
        fdm["simulation/gravity-model"] = 0
    fdm.set_dt(dt)
    assert fdm.load_ic(info["reset"], False)
    fdm.run_ic()
    return fdm


@pytest.fixture(scope="module")
def navion_export(tmp_path_factory):
    folder = tmp_path_factory.mktemp("jsbsim")
    ac = fd.load_aircraft("navion")
    return (
        ac,
        folder,
        export_jsbsim(ac, folder, speed=V0, altitude=H0),
        export_jsbsim(ac, folder, name="navion_flat", speed=V0, altitude=H0, planet="flat"),
    )


def test_trim_holds_in_jsbsim(navion_export):
    """At the exported trim (reset00.xml) JSBSim's accelerations vanish on the flat planet:
    what is left is JSBSim's atmosphere, 2.3e-5 denser at 1000 m (test_jsbsim_crosscheck.
    test_atmosphere_offset), i.e. about 2e-4 m/s^2 of lift.  Measured: |du/dt| 4.1e-6,
    |dw/dt| 2.5e-4 m/s^2, |dq/dt| 4.1e-6 rad/s^2; tolerances about 3x."""
    ac, folder, _, flat = navion_export
    fdm = load(flat, folder, flat=True)
    ud, wd = fdm["accelerations/udot-ft_sec2"] * FT, fdm["accelerations/wdot-ft_sec2"] * FT
    qd = fdm["accelerations/qdot-rad_sec2"]
    print(f"\ntrim in JSBSim: du/dt {ud:.2e}, dw/dt {wd:.2e} m/s^2, dq/dt {qd:.2e} rad/s^2")
    assert abs(ud) < 1.5e-5 and abs(wd) < 8e-4 and abs(qd) < 1.2e-5
    # the trim's controls went into the file as the commands' defaults
    tr = fd.simulate(ac, duration=0.01, trim={"speed": V0, "altitude": H0})
    assert fdm["fcs/fd/elevator-rad"] == pytest.approx(tr.initial_controls["elevator"], abs=1e-12)
    assert fdm["fcs/fd/throttle"] == pytest.approx(tr.initial_controls["throttle"], abs=1e-12)


DE, DA, DR = math.radians(2.0), math.radians(3.0), math.radians(2.0)


def _doublet(t0, amp):
    return Table((t0, t0 + 0.1, t0 + 1.0, t0 + 1.2, t0 + 2.0, t0 + 2.1), (0.0, amp, amp, -amp, -amp, 0.0))


CASES = {
    "elevator": {"elevator": _doublet(1.0, DE)},
    "lateral": {"aileron": _doublet(1.0, DA), "rudder": _doublet(5.0, DR)},
}
CHANNELS = ("altitude", "theta", "alpha", "q", "phi", "beta", "p", "r")


def fly_jsbsim(info, folder, inputs):
    fdm = load(info, folder)
    base = {n: fdm[f"fcs/fd/{n}-cmd-rad"] for n in ("elevator", "aileron", "rudder")}
    n = int(round(T / DT_JS))
    out = np.empty((n + 1, len(CHANNELS)))
    for i in range(n + 1):
        if i:
            for name, sig in inputs.items():
                fdm[f"fcs/fd/{name}-cmd-rad"] = base[name] + sig(i * DT_JS)
            fdm.run()
        out[i] = (
            fdm["position/h-sl-ft"] * FT,
            fdm["attitude/theta-rad"],
            fdm["aero/alpha-rad"],
            fdm["velocities/q-rad_sec"],
            fdm["attitude/phi-rad"],
            fdm["aero/beta-rad"],
            fdm["velocities/p-rad_sec"],
            fdm["velocities/r-rad_sec"],
        )
    return out[:: int(round(0.01 / DT_JS))]


def fly_flightdyn(ac, inputs):
    h = fd.simulate(ac, duration=T, dt=0.01, trim={"speed": V0, "altitude": H0}, inputs=inputs).history.channels
    return np.column_stack([h[c] for c in CHANNELS])


# Measured on JSBSim's WGS84 rotating earth (JSBSim dt 0.005, flightdyn RK4 0.01), max over
# 20 s of |(doublet - undisturbed)_JSBSim - (doublet - undisturbed)_flightdyn|:
#   elevator doublet 2 deg: altitude 0.018 m, theta 0.025, alpha 0.021 deg, q 0.063 deg/s
#                           (excursions 4.4 m, 4.9 deg, 4.0 deg, 11 deg/s)
#   aileron 3 deg then rudder 2 deg: phi 0.071, beta 0.088 deg, p 0.16, r 0.18 deg/s
#                           (excursions 9.6 deg, 6.5 deg, 21 deg/s, 14 deg/s)
# The undisturbed JSBSim flight drifts (1.2 m in 20 s: centrifugal relief of gravity and the
# Coriolis force of the rotating earth), the differences remove most of that; what remains is
# the earth's part that changes with the response itself (the Coriolis force turns with the
# heading the lateral doublets change; the same export on the flat planet of
# test_jsbsim_crosscheck agrees to 1e-4 deg).  The aim: 1 m and 0.2 deg; asserted:
# 2.5-3x the measured residuals, within that aim.
TOL = {
    "altitude": 0.06,
    "theta": math.radians(0.08),
    "alpha": math.radians(0.07),
    "q": math.radians(0.2),
    "phi": math.radians(0.2),
    "beta": math.radians(0.2),
    "p": math.radians(0.5),
    "r": math.radians(0.5),
}


@pytest.mark.parametrize("case", ["elevator", "lateral"])
def test_doublet_on_the_round_earth_matches_flightdyn(navion_export, case):
    ac, folder, info, _ = navion_export
    js0, js1 = fly_jsbsim(info, folder, {}), fly_jsbsim(info, folder, CASES[case])
    fd0, fd1 = fly_flightdyn(ac, {}), fly_flightdyn(ac, CASES[case])
    djs, dfd = js1 - js0, fd1 - fd0
    err = np.abs(djs - dfd).max(axis=0)
    exc = np.ptp(dfd, axis=0)
    print(
        f"\n{case}: "
        + ", ".join(
            f"{c} {e if c == 'altitude' else math.degrees(e):.3g} (of {x if c == 'altitude' else math.degrees(x):.3g})"
            for c, e, x in zip(CHANNELS, err, exc)
        )
    )
    drift = np.ptp(js0[:, 0])
    assert drift > 0.1, "JSBSim flies its round rotating earth here: the undisturbed flight drifts"
    active = ("altitude", "theta", "alpha", "q") if case == "elevator" else ("phi", "beta", "p", "r")
    for c in active:
        k = CHANNELS.index(c)
        assert err[k] < TOL[c], f"{c}: {err[k]:.3g} >= {TOL[c]:.3g}"
        assert exc[k] > 10 * TOL[c], f"{c}: the doublet must move it well beyond the tolerance"


def test_propeller_function_is_flightdyns_thrust(navion_export):
    """The momentum-theory thrust written as a JSBSim function equals flightdyn's engine at
    any airspeed, altitude and throttle (the same closed form: round-off)."""
    ac, folder, _, flat = navion_export
    fdm = load(flat, folder, flat=True)
    (eng,) = ac.propulsion
    worst = 0.0
    for V, h, th in ((0.0, 0.0, 1.0), (20.0, 500.0, 0.3), (53.6, 1000.0, 0.67), (80.0, 3000.0, 1.0), (40.0, 0.0, 0.0)):
        fdm["ic/h-sl-ft"], fdm["ic/u-fps"], fdm["ic/v-fps"], fdm["ic/w-fps"] = h / FT, V / FT, 0.0, 0.0
        fdm["ic/theta-rad"] = 0.0
        fdm["fcs/fd/throttle-cmd"] = th
        fdm.run_ic()
        rho = fdm["atmosphere/rho-slugs_ft3"] * 515.3788184
        T_fd = float(eng.thrust(V, rho, th))
        T_js = fdm["propulsion/fd/thrust-1-lbf"] * LBF
        worst = max(worst, abs(T_js - T_fd) / max(T_fd, 1.0))
        assert T_js == pytest.approx(T_fd, rel=1e-9, abs=1e-9), (V, h, th)
    print(f"\nmax relative thrust difference {worst:.1e}")


def test_full_inertia_tensor_through_a_torque_free_tumble(tmp_path):
    """A body with every product of inertia non-zero and the cg away from the origin,
    exported and tumbled in JSBSim without aerodynamics or thrust: its body rates follow
    flightdyn's (a wrong sign of any product misses by 0.1 rad/s and more)."""
    from conftest import bare_body
    from flightdyn.dynamics import initial_state
    from flightdyn.mass import ConstantMass, inertia_tensor

    I = inertia_tensor(1000.0, 2500.0, 3000.0, 150.0, -220.0, 90.0)
    ac = replace(bare_body(ConstantMass(1200.0, [0.4, -0.05, 0.2], I)), name="tumbler")
    x0 = initial_state(altitude=10000.0, p=1.0, q=0.5, r=-0.3)
    tr = type("T", (), {"state": x0, "controls": {}})()
    info = export_jsbsim(ac, tmp_path, trim_result=tr, planet="flat")
    fdm = load(info, tmp_path, dt=0.001, flat=True)
    for name in ("rate/rotational", "rate/translational", "position/rotational", "position/translational"):
        fdm[f"simulation/integrator/{name}"] = 5  # Adams-Bashforth 4, as test_jsbsim_crosscheck
    for k, v in zip(("p", "q", "r"), (1.0, 0.5, -0.3)):
        fdm[f"ic/{k}-rad_sec"] = v
    fdm.run_ic()
    for k, v in zip(("p", "q", "r"), (1.0, 0.5, -0.3)):
        assert fdm[f"velocities/{k}-rad_sec"] == pytest.approx(v, abs=1e-12)
    n = 5000
    js = np.empty((n + 1, 3))
    for i in range(n + 1):
        if i:
            fdm.run()
        js[i] = fdm["velocities/p-rad_sec"], fdm["velocities/q-rad_sec"], fdm["velocities/r-rad_sec"]
    h = fd.simulate(ac, x0=x0, duration=5.0, dt=0.001).history.channels
    fdr = np.column_stack([h["p"], h["q"], h["r"]])
    err = np.abs(js - fdr).max()
    print(f"\ntumble: max |d(p, q, r)| = {err:.2e} rad/s over an excursion of {np.ptp(fdr, axis=0)}")
    assert np.ptp(fdr, axis=0).min() > 0.1 and err < 1e-6
    for flip in ((0, 1), (0, 2), (1, 2)):  # the check sees a sign error of any product
        J = I.copy()
        J[flip], J[flip[::-1]] = -I[flip], -I[flip]
        h = fd.simulate(
            replace(ac, mass=ConstantMass(1200.0, [0.4, -0.05, 0.2], J)), x0=x0, duration=5.0, dt=0.001
        ).history.channels
        assert np.abs(js - np.column_stack([h["p"], h["q"], h["r"]])).max() > 0.01, flip


def test_pilot_commands_map_onto_the_control_ranges(navion_export):
    """JSBSim's normalised pilot commands with FlightGear's signs: full forward stick is the
    elevator's max (nose down), full right roll the aileron's min (flightdyn's positive aileron
    rolls left), full right pedal the rudder's min; clipped at the limits."""
    ac, folder, _, flat = navion_export
    fdm = load(flat, folder, flat=True)
    c = ac.controls
    for n in ("elevator", "aileron", "rudder"):
        fdm[f"fcs/fd/{n}-cmd-rad"] = 0.0
    fdm["fcs/elevator-cmd-norm"], fdm["fcs/aileron-cmd-norm"], fdm["fcs/rudder-cmd-norm"] = 1.0, 1.0, -0.5
    fdm.run_ic()
    assert fdm["fcs/fd/elevator-rad"] == pytest.approx(c["elevator"].max)
    assert fdm["fcs/fd/aileron-rad"] == pytest.approx(c["aileron"].min)
    assert fdm["fcs/fd/rudder-rad"] == pytest.approx(0.5 * c["rudder"].max)
    fdm["fcs/elevator-cmd-norm"], fdm["fcs/pitch-trim-cmd-norm"] = -1.0, -0.5
    fdm.run_ic()
    assert fdm["fcs/fd/elevator-rad"] == pytest.approx(c["elevator"].min)  # clipped at full up


def test_ground_reactions_hold_the_weight_in_jsbsim(tmp_path):
    """The exported gear in JSBSim at rest on the runway settles at flightdyn's static
    equilibrium (runway_state: cg height and pitch).  Measured: 0.3 mm and 0.015 deg (JSBSim
    holds the wheels with static friction where they touched down); tolerances 1 mm, 0.05 deg."""
    from flightdyn.frames import quat_to_euler
    from flightdyn.realtime.fly import runway_state
    from flightdyn.realtime.gear import estimate_gear

    ac = fd.load_aircraft("navion")
    x0 = runway_state(ac, estimate_gear(ac), 0.0)
    tr = type("T", (), {"state": x0, "controls": {"throttle": 0.0}})()
    info = export_jsbsim(ac, tmp_path, trim_result=tr, planet="flat")
    fdm = load(info, tmp_path, dt=0.002, flat=True)
    for _ in range(5000):
        fdm.run()
    h, th = fdm["position/h-sl-ft"] * FT, fdm["attitude/theta-rad"]
    theta0 = float(quat_to_euler(x0[9:13])[1])
    print(
        f"\nJSBSim at rest: cg {h:.4f} m (flightdyn {-x0[2]:.4f}), pitch {math.degrees(th):.3f} deg "
        f"(flightdyn {math.degrees(theta0):.3f})"
    )
    assert h == pytest.approx(-x0[2], abs=1e-3)
    assert th == pytest.approx(theta0, abs=math.radians(0.05))
    assert fdm["gear/unit[0]/WOW"] == 1 and fdm["gear/unit[1]/WOW"] == 1


def test_export_command(tmp_path, capsys):
    from flightdyn.cli import main

    assert main(["export", "jsbsim", "navion", "--out", str(tmp_path), "--speed", "100 kt", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert set(d) == {"name", "path", "reset"} and d["name"] == "ryan_navion"
    assert d["path"] == str(tmp_path / "ryan_navion" / "ryan_navion.xml")
    fdm = load(d, tmp_path)
    assert fdm["velocities/vt-fps"] * FT == pytest.approx(100 * 1852 / 3600, rel=1e-6)
    assert main(["export", "jsbsim", "morphing-mav", "--out", str(tmp_path)]) == 2
    assert "a stability-derivative model" in capsys.readouterr().err
    assert main(["export", "xplane", "navion", "--out", str(tmp_path)]) == 2


def test_twin_with_flaps_exports_its_engines_and_flap(tmp_path):
    """A Navion made a twin (two propellers 1 m either side of the cg) with flaps: each
    engine is its own force with its own throttle share, and the flap moves the lift as in
    flightdyn.  At the engine-out trim (throttle_2 = 0, solved by flightdyn with rudder) the
    JSBSim export is in equilibrium too: the live engine's yawing moment T1 x 1 m is balanced."""
    import yaml
    from flightdyn.examples import resolve

    data = yaml.safe_load(resolve("navion", kind="file").read_text())
    prop = dict(data["propulsion"])
    data["propulsion"] = [{**prop, "position": ["0 m", f"{y} m", "0 m"]} for y in (-1.0, 1.0)]
    data["controls"]["flap"] = {"min": "0 deg", "max": "40 deg"}
    data["aerodynamics"].update({"CLdf": 0.8, "CDdf": 0.06, "Cmdf": -0.15})
    path = tmp_path / "twin.yaml"
    path.write_text(yaml.safe_dump(data))
    ac = fd.load_aircraft(path)
    from flightdyn.analysis.trim import trim

    tr = trim(ac, V0, H0, controls={"throttle_2": 0.0, "flap": math.radians(10.0)})
    info = export_jsbsim(ac, tmp_path / "out", trim_result=tr, planet="flat")
    fdm = load(info, tmp_path / "out", flat=True)
    T1, T2 = fdm["propulsion/fd/thrust-1-lbf"] * LBF, fdm["propulsion/fd/thrust-2-lbf"] * LBF
    assert abs(T2) < 1e-9 and T1 > 500.0
    assert fdm["fcs/fd/flap-rad"] == pytest.approx(math.radians(10.0))
    assert fdm["fcs/fd/throttle_2"] == 0.0 and tr.controls["rudder"] != 0.0
    acc = [fdm[f"accelerations/{k}"] for k in ("udot-ft_sec2", "vdot-ft_sec2", "wdot-ft_sec2")]
    rot = [fdm[f"accelerations/{k}dot-rad_sec2"] for k in "pqr"]
    print(f"\nengine-out trim in JSBSim: T1 {T1:.0f} N, accelerations {acc} ft/s^2, {rot} rad/s^2")
    assert max(abs(a) for a in acc) * FT < 1e-3 and max(abs(a) for a in rot) < 1e-4
    # the yawing moment of the live engine, seen by JSBSim's external forces
    assert abs(fdm["moments/n-external-lbsft"]) * LBF * FT == pytest.approx(T1 * 1.0, rel=1e-6)
