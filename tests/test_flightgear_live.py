"""End to end with the real FlightGear: it is started headless (under Xvfb), a flight is
streamed to its native-FDM input, and its property tree must show the aircraft where the
last packet put it.  Skipped, with the reason printed, where FlightGear or Xvfb is not
installed (Debian: apt-get install flightgear xvfb dbus)."""

from __future__ import annotations

import math
import os
import shutil
import signal
import socket
import subprocess
import time

import pytest

from flightdyn.realtime.flightgear import PropertyClient, fgfs_binary, fgfs_command, find_runway, fg_root

FGFS = fgfs_binary()
XVFB = shutil.which("Xvfb")
if FGFS is None or XVFB is None or fg_root() is None:
    pytest.skip(
        f"FlightGear end-to-end test skipped: {'fgfs' if FGFS is None else 'Xvfb' if XVFB is None else 'FG_ROOT'} "
        f"is not installed here (Debian: apt-get install flightgear xvfb dbus)",
        allow_module_level=True,
    )

STARTUP = 240.0  # s: FlightGear loads scenery and aircraft with software rendering


def _free_port(kind=socket.SOCK_STREAM) -> int:
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def _free_display() -> int:
    for n in range(90, 200):
        if not os.path.exists(f"/tmp/.X11-unix/X{n}") and not os.path.exists(f"/tmp/.X{n}-lock"):
            return n
    raise RuntimeError("no free X display number")


@pytest.fixture(scope="module")
def flightgear(tmp_path_factory):
    log = tmp_path_factory.mktemp("fgfs")
    disp = _free_display()
    fdm_port, props_port, ctrls_port = _free_port(socket.SOCK_DGRAM), _free_port(), _free_port(socket.SOCK_DGRAM)
    xvfb = subprocess.Popen(
        [XVFB, f":{disp}", "-screen", "0", "800x600x24", "-nolisten", "tcp"],
        stdout=open(log / "xvfb.log", "w"),
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    env = dict(os.environ, DISPLAY=f":{disp}", FG_HOME=str(log / "fghome"))
    from flightdyn.realtime.pilot import FlightGearPilot

    cockpit = FlightGearPilot(ctrls_port)  # listening before FlightGear sends
    # the ufo: FlightGear's lightest aircraft, whose controls are plain properties (the c172p's
    # scripts hold its throttle and parking brake while its engine is not running)
    cmd = fgfs_command(
        port=fdm_port, props=props_port, ctrls_port=ctrls_port, airport="KSFO", display=False, aircraft="ufo"
    )
    cmd = [c.replace(f",,{fdm_port},", f",127.0.0.1,{fdm_port},") for c in cmd]
    runner = ["dbus-run-session", "--"] if shutil.which("dbus-run-session") else []
    fg = subprocess.Popen(
        runner + cmd, env=env, stdout=open(log / "fgfs.log", "w"), stderr=subprocess.STDOUT, start_new_session=True
    )
    props = None
    t0 = time.time()
    try:
        while time.time() - t0 < STARTUP:
            if fg.poll() is not None:
                pytest.fail(f"fgfs exited with {fg.returncode}; its log: {log / 'fgfs.log'}")
            try:
                props = PropertyClient("127.0.0.1", props_port, timeout=30.0)
                if props.get("/sim/fdm-initialized") == "true":
                    break
                props.close()
                props = None
            except OSError:
                props = None
            time.sleep(2.0)
        if props is None:
            pytest.fail(f"FlightGear did not start within {STARTUP:.0f} s; its log: {log / 'fgfs.log'}")
        print(f"\nFlightGear up after {time.time() - t0:.0f} s")
        yield props, fdm_port, cockpit
    finally:
        cockpit.close()
        if props is not None:
            props.close()
        for p in (fg, xvfb):
            try:
                os.killpg(p.pid, signal.SIGTERM)
                p.wait(timeout=20)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass


def test_flightgear_shows_the_aircraft_where_the_simulation_says(flightgear, navion):
    """A 6 s flight in a 20 deg banked turn at 300 m over KSFO runway 28R streamed once a
    frame (50 Hz);
    then the last packet repeated for 2 s (FlightGear applies what it received last).  Its
    property tree must agree with that packet: altitude within 1 m, roll, pitch and heading
    within 0.5 deg (measured: equal to the digits FlightGear prints); latitude and longitude
    within 1e-5 deg (about 1 m; measured 2e-6 and 7e-6 deg, 0.2 and 0.6 m: FlightGear's own
    placing of the model, the packet holds doubles)."""
    from flightdyn.realtime import netfdm
    from flightdyn.realtime.flightgear import FlightGearSender
    from flightdyn.realtime.fly import fly

    props, port, _ = flightgear
    origin = find_runway("KSFO", "28R")
    sender = FlightGearSender("127.0.0.1", port)
    try:
        r = fly(
            navion,
            trim={"speed": 50.0, "altitude": origin.elevation + 300.0, "bank": math.radians(20.0)},
            duration=6.0,
            origin=origin,
            sender=sender,
            fdm_rate=60.0,
        )
        assert r.outcome == "duration" and sender.sent == 300 and sender.errors == 0  # one a 20 ms frame
        last = sender.last
        for _ in range(120):
            sender.sock.send(last)
            time.sleep(1 / 60)
        time.sleep(0.3)
        d = netfdm.unpack_fdm(last)
        props.sock.settimeout(180.0)  # FlightGear may be busy loading the scenery the flight reached
        got = {
            k: props.get_float(p)
            for k, p in (
                ("alt_ft", "/position/altitude-ft"),
                ("roll", "/orientation/roll-deg"),
                ("pitch", "/orientation/pitch-deg"),
                ("heading", "/orientation/heading-deg"),
                ("lat", "/position/latitude-deg"),
                ("lon", "/position/longitude-deg"),
            )
        }
    finally:
        sender.close()
    print(
        f"\nFlightGear: {got}\npacket: alt {d['altitude']:.3f} m, roll {math.degrees(d['phi']):.3f}, "
        f"pitch {math.degrees(d['theta']):.3f}, heading {math.degrees(d['psi']):.3f} deg"
    )
    assert got["alt_ft"] * 0.3048 == pytest.approx(d["altitude"], abs=1.0)
    assert got["roll"] == pytest.approx(math.degrees(d["phi"]), abs=0.5)
    assert got["pitch"] == pytest.approx(math.degrees(d["theta"]), abs=0.5)
    dh = (got["heading"] - math.degrees(d["psi"]) + 180.0) % 360.0 - 180.0
    assert abs(dh) < 0.5
    print(
        f"latitude {got['lat'] - math.degrees(d['latitude']):.2e} deg, longitude "
        f"{got['lon'] - math.degrees(d['longitude']):.2e} deg off"
    )
    assert got["lat"] == pytest.approx(math.degrees(d["latitude"]), abs=1e-5)
    assert got["lon"] == pytest.approx(math.degrees(d["longitude"]), abs=1e-5)
    # and the last packet is the flight's last recorded state
    h = r.history.channels
    assert d["altitude"] == pytest.approx(h["altitude"][-1], abs=1e-9)
    assert math.degrees(d["latitude"]) == pytest.approx(h["latitude"][-1], abs=1e-9)
    assert math.degrees(d["phi"]) == pytest.approx(math.degrees(h["phi"][-1]), abs=1e-4)  # a float32


def test_flightgear_as_the_cockpit(flightgear):
    """FlightGear's controls (set here through its property tree, as its joystick or keyboard
    would) reach flightdyn through --native-ctrls: the stick, the throttle and the brakes."""
    props, _, cockpit = flightgear
    props.set("/controls/flight/elevator", 0.25)
    props.set("/controls/flight/aileron", -0.5)
    props.set("/controls/engines/engine[0]/throttle", 0.8)
    props.set("/controls/gear/brake-parking", 0)
    cmd = None
    t0 = time.time()
    while time.time() - t0 < 30.0:
        cmd = cockpit.poll()
        if cmd.elevator == pytest.approx(0.25) and cmd.throttle == pytest.approx(0.8):
            break
        time.sleep(0.2)
    print(f"\nfrom FlightGear: {cmd}; {cockpit.stats()}")
    assert cmd.elevator == pytest.approx(0.25) and cmd.aileron == pytest.approx(-0.5)
    assert cmd.throttle == pytest.approx(0.8) and cmd.brake_left == 0.0
    assert cockpit.stats()["dropped"] == 0 and cockpit.stats()["received"] > 0


def test_ground_elevation_from_flightgear(flightgear, navion):
    """The ground elevation read from FlightGear's terrain at KSFO runway 28R (its scenery
    puts the threshold near sea level, the airport data says 13 ft for the field): a runway
    start on it streamed to FlightGear sits on FlightGear's runway, the height above its
    ground equal to the flight's cg height above the ground within 0.1 m."""
    from dataclasses import replace

    from flightdyn.realtime.flightgear import FlightGearSender, ground_elevation
    from flightdyn.realtime.fly import fly

    props, port, _ = flightgear
    origin = find_runway("KSFO", "28R")
    sender = FlightGearSender("127.0.0.1", port)
    try:
        h = ground_elevation(props, sender, origin, wait=60.0)
        o = replace(origin, elevation=h)
        r = fly(navion, runway=True, duration=2.0, origin=o, sender=sender)
        last = sender.last
        for _ in range(60):
            sender.sock.send(last)
            time.sleep(1 / 60)
        agl = props.get_float("/position/altitude-agl-ft") * 0.3048
    finally:
        sender.close()
    cg = r.history.channels["altitude"][-1] - h
    print(
        f"\nFlightGear's ground at KSFO 28R: {h:.2f} m (airport data {origin.elevation:.2f} m); height above it "
        f"in FlightGear {agl:.3f} m, in the flight {cg:.3f} m"
    )
    assert r.outcome == "duration" and 0.5 < cg < 2.0
    assert agl == pytest.approx(cg, abs=0.1)
