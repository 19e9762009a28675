"""Real-time flight: FlightGear's packets decoded independently against the published
layouts, the pacing of the loop on a simulated clock, pilot devices through SDL's dummy
drivers and injected events, FlightGear's controls, and the ``flightdyn fly`` command."""

from __future__ import annotations

import json
import math
import socket
import struct
from pathlib import Path

import numpy as np
import pytest

from flightdyn.realtime import netfdm
from flightdyn.realtime.flightgear import fdm_values
from flightdyn.realtime.fly import fly
from flightdyn.realtime.geo import WGS84_A, WGS84_E2, Origin, parse_origin
from flightdyn.realtime.pacing import Pacer, SimulatedClock
from flightdyn.realtime.pilot import (
    FlightGearPilot,
    JoystickMapping,
    JoystickPilot,
    KeyboardPilot,
    PilotCommand,
    ScriptedPilot,
    load_mapping,
    shape_axis,
    to_controls,
)

FT, KT = 0.3048, 1852.0 / 3600.0
DATA = Path(__file__).parent / "data" / "flightgear"

# FGNetFDM version 24 as FlightGear's net_fdm.hxx publishes it, written out by hand (network
# byte order; every double sits at a multiple of 8, so no padding): not netfdm's tables
FDM24 = "!II ddd 6f 5f 3f 3f 3f 2f I 4I 36f I 4f I 3I 3f 3f 3f I i f 10f"
FDM24_NAMES = (
    [
        "version",
        "padding",
        "longitude",
        "latitude",
        "altitude",
        "agl",
        "phi",
        "theta",
        "psi",
        "alpha",
        "beta",
        "phidot",
        "thetadot",
        "psidot",
        "vcas",
        "climb_rate",
        "v_north",
        "v_east",
        "v_down",
        "v_wind_body_north",
        "v_wind_body_east",
        "v_wind_body_down",
        "A_X_pilot",
        "A_Y_pilot",
        "A_Z_pilot",
        "stall_warning",
        "slip_deg",
        "num_engines",
    ]
    + [f"eng_state{i}" for i in range(4)]
    + [
        f"{n}{i}"
        for n in ("rpm", "fuel_flow", "fuel_px", "egt", "cht", "mp_osi", "tit", "oil_temp", "oil_px")
        for i in range(4)
    ]
)


def test_layout_sizes_match_flightgear():
    """408 bytes for FGNetFDM v24 (the issue's figure), 744 for FGNetCtrls v27 (the size of
    the packet FlightGear 2020.3 sent in tests/data/flightgear)."""
    assert netfdm.FDM_SIZE == 408
    assert netfdm.CTRLS_SIZE == 744 == len((DATA / "native_ctrls_c172p.bin").read_bytes())


def _state():
    from flightdyn.dynamics import initial_state

    return initial_state(
        north=1200.0,
        east=-300.0,
        altitude=850.0,
        u=55.0,
        v=2.0,
        w=4.0,
        p=0.1,
        q=-0.05,
        r=0.2,
        phi=math.radians(20.0),
        theta=math.radians(5.0),
        psi=math.radians(30.0),
    )


def test_fdm_packet_fields_by_an_independent_decoder(navion):
    o = Origin(math.radians(37.6), math.radians(-122.4), math.radians(90.0), 4.0)
    x = _state()
    out = {
        "V": 55.5,
        "alpha": 0.07,
        "beta": 0.035,
        "CAS": 52.0,
        "nx": 0.1,
        "ny": 0.05,
        "nz": 1.3,
        "u_air": 55.0,
        "v_air": 2.0,
        "w_air": 4.0,
    }
    ctl = {"elevator": math.radians(-10.0), "aileron": math.radians(5.0), "rudder": math.radians(-3.0), "throttle": 0.7}
    vals = fdm_values(origin=o, x=x, out=out, controls=ctl, aircraft=navion, ground_altitude=4.0, now=1.7e9)
    pkt = netfdm.pack_fdm(vals)
    assert len(pkt) == 408 and pkt[:4] == b"\x00\x00\x00\x18"  # version 24, big-endian
    raw = struct.unpack(FDM24, pkt)
    d = dict(zip(FDM24_NAMES[:32], raw[:32]))
    # position: heading 90 deg turns the flight's north into east
    s2 = math.sin(o.lat) ** 2
    rm = WGS84_A * (1 - WGS84_E2) / (1 - WGS84_E2 * s2) ** 1.5
    rn = WGS84_A / math.sqrt(1 - WGS84_E2 * s2)
    assert d["latitude"] == pytest.approx(o.lat + 300.0 / (rm + 850.0), abs=1e-12)  # east -300 -> north +300
    assert d["longitude"] == pytest.approx(o.lon + 1200.0 / ((rn + 850.0) * math.cos(o.lat)), abs=1e-12)
    assert d["altitude"] == 850.0 and d["agl"] == pytest.approx(846.0)
    # attitude in radians (floats), the heading turned by the origin's
    assert d["phi"] == pytest.approx(math.radians(20.0), abs=1e-6)
    assert d["theta"] == pytest.approx(math.radians(5.0), abs=1e-6)
    assert d["psi"] == pytest.approx(math.radians(120.0), abs=1e-6)
    assert (d["alpha"], d["beta"]) == pytest.approx((0.07, 0.035), abs=1e-7)
    # Euler rates from p, q, r (the kinematic equations)
    phi, th = math.radians(20.0), math.radians(5.0)
    p, q, r = 0.1, -0.05, 0.2
    assert d["phidot"] == pytest.approx(p + (q * math.sin(phi) + r * math.cos(phi)) * math.tan(th), rel=1e-6)
    assert d["thetadot"] == pytest.approx(q * math.cos(phi) - r * math.sin(phi), rel=1e-6)
    assert d["psidot"] == pytest.approx((q * math.sin(phi) + r * math.cos(phi)) / math.cos(th), rel=1e-6)
    # speeds: knots and feet per second; the NED velocity is C^T v (rotated by the heading)
    from flightdyn.frames import quat_to_dcm

    vn, ve, vd = quat_to_dcm(x[9:13]).T @ x[3:6]
    assert d["vcas"] == pytest.approx(52.0 / KT, rel=1e-6)
    assert d["climb_rate"] == pytest.approx(-vd / FT, rel=1e-6)
    assert (d["v_north"], d["v_east"], d["v_down"]) == pytest.approx((-ve / FT, vn / FT, vd / FT), rel=1e-6)
    assert d["v_wind_body_north"] == pytest.approx(55.0 / FT, rel=1e-6)
    assert d["A_Z_pilot"] == pytest.approx(-1.3 * 9.80665 / FT, rel=1e-6)
    assert d["num_engines"] == 1 and raw[28] == 2  # one engine, running
    # the tail: control surfaces normalised, flightdyn's signs turned into FlightGear's
    tail = raw[-10:]
    assert tail[0] == pytest.approx(-10.0 / 30.0, rel=1e-6)  # elevator up: -1/3 of its 30 deg
    assert tail[4] == pytest.approx(-5.0 / 20.0, rel=1e-6)  # left aileron: positive aileron rolls left
    assert tail[5] == pytest.approx(5.0 / 20.0, rel=1e-6)
    assert tail[6] == pytest.approx(3.0 / 15.0, rel=1e-6)  # rudder right (trailing edge right)
    assert raw[-13] == 1700000000  # cur_time
    # netfdm's own reader agrees field by field
    back = netfdm.unpack_fdm(pkt)
    for name in d:
        if name.startswith("eng_state"):
            assert back["eng_state"][int(name[-1])] == d[name]
        else:
            assert back[name] == d[name]


def test_ctrls_packet_from_flightgear_decodes():
    """A packet FlightGear 2020.3 (c172p on the ground at KSFO) sent with
    --native-ctrls=socket,out: version 27, mixture full rich, parking brake set, the standard
    pressure 29.92 inHg, speed-up 1, surfaces centred."""
    d = netfdm.decode_ctrls((DATA / "native_ctrls_c172p.bin").read_bytes())
    assert d["version"] == 27
    assert d["mixture"] == [1.0, 1.0, 1.0, 1.0]
    assert d["brake_parking"] == 1.0 and d["speedup"] == 1
    assert d["press_inhg"] == pytest.approx(29.92)
    assert (d["aileron"], d["elevator"], d["rudder"]) == (0.0, 0.0, 0.0)
    # by hand: the doubles start at offset 8 (4 bytes of padding after the version)
    raw = (DATA / "native_ctrls_c172p.bin").read_bytes()
    assert struct.unpack_from("!I", raw, 0)[0] == 27
    # then flaps_power .. starter_power (20 uint32 from 80), 4 bytes of padding, throttle[4] at 160
    assert struct.unpack_from("!4d", raw, 192) == (1.0, 1.0, 1.0, 1.0)  # mixture[4]


def test_bad_ctrls_packets_are_refused():
    good = netfdm.pack_ctrls({"elevator": 0.5, "throttle": [0.8]})
    assert netfdm.decode_ctrls(good)["elevator"] == 0.5
    with pytest.raises(netfdm.BadPacket, match="size 743 bytes, expected 744"):
        netfdm.decode_ctrls(good[:-1])
    with pytest.raises(netfdm.BadPacket, match="version 26, expected 27"):
        netfdm.decode_ctrls(netfdm.pack_ctrls({"version": 26}))
    with pytest.raises(netfdm.BadPacket, match="non-finite aileron"):
        netfdm.decode_ctrls(netfdm.pack_ctrls({"aileron": float("nan")}))


def _free_port() -> int:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def test_flightgear_controls_receiver_drops_and_counts(navion):
    port = _free_port()
    fg = FlightGearPilot(port)
    assert fg.sock.getsockname()[0] == "127.0.0.1"  # listens on the loopback unless told
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        for pkt in (
            b"short",
            netfdm.pack_ctrls({"version": 3}),
            netfdm.pack_ctrls({"rudder": float("inf")}),
            netfdm.pack_ctrls({"elevator": -0.5, "aileron": 0.25, "throttle": [0.6], "brake_left": 1.0}),
        ):
            tx.sendto(pkt, ("127.0.0.1", port))
        import time

        time.sleep(0.05)
        cmd = fg.poll()
        assert fg.stats()["dropped"] == 3 and fg.stats()["received"] == 1
        assert (cmd.elevator, cmd.aileron, cmd.throttle, cmd.brake_left) == (-0.5, 0.25, 0.6, 1.0)
        # a flood: one poll reads at most max_per_poll packets, so a frame never stalls on it
        for _ in range(500):
            tx.sendto(b"x" * 744, ("127.0.0.1", port))
        time.sleep(0.05)
        before = fg.dropped
        fg.poll()
        assert 0 < fg.dropped - before <= fg.max_per_poll
        assert fg.poll().elevator == -0.5  # the last good packet still flies
        # the port in use: a clear error (exit code 2 on the command line)
        from flightdyn.errors import InputError

        with pytest.raises(InputError, match="a free UDP port"):
            FlightGearPilot(port)
    finally:
        tx.close()
        fg.close()


# ---------------------------------------------------------------------------------------- pacing


def test_pacing_keeps_a_60_s_flight_to_60_s_of_wall_time():
    """Absolute deadlines: with 5 ms of work per 20 ms frame, 60 s of simulated time end at
    60 s of (simulated) wall time, no frame late; at time scale 2, at 30 s."""
    for scale, wall in ((1.0, 60.0), (2.0, 30.0)):
        clk = SimulatedClock(100.0)
        pacer = Pacer(0.02, scale, clock=clk, sleep=clk.sleep)
        pacer.start()
        for k in range(1, 3001):
            clk.work(0.005)
            pacer.wait(k * 0.02)
        assert pacer.elapsed() == pytest.approx(wall, abs=1e-9)
        assert pacer.stats.late == 0 and pacer.stats.frames == 3000


def test_pacing_reports_late_frames_and_catches_up():
    """One 150 ms hiccup: that frame and the next few are late (counted, worst 130 ms), the
    frames after it run without sleeping until the schedule is met again, and the run still
    ends on time."""
    clk = SimulatedClock()
    pacer = Pacer(0.02, clock=clk, sleep=clk.sleep)
    pacer.start()
    for k in range(1, 501):
        clk.work(0.15 if k == 100 else 0.005)
        pacer.wait(k * 0.02)
    assert pacer.elapsed() == pytest.approx(10.0, abs=1e-9)
    assert pacer.stats.worst_late == pytest.approx(0.13, abs=1e-9)
    assert 1 < pacer.stats.late <= 9 and pacer.stats.slips == 0


def test_an_artificially_slow_step_is_late_every_frame(navion):
    """A step that takes 30 ms of wall time per 20 ms frame: every frame is late, lateness
    grows by 10 ms a frame and past max_lag (1 s) the schedule slips instead of racing."""
    clk = SimulatedClock()
    r = fly(navion, duration=4.0, clock=clk, sleep=clk.sleep, step_hook=lambda: clk.work(0.03))
    p = r.pacing
    assert p["frames"] == 200 and p["late_frames"] == 200
    assert p["worst_late_s"] <= 1.0 + 0.011
    assert r.wall_time == pytest.approx(200 * 0.03, abs=1e-9)
    clk2 = SimulatedClock()
    r2 = fly(navion, duration=4.0, clock=clk2, sleep=clk2.sleep, step_hook=lambda: clk2.work(0.002))
    assert r2.pacing["late_frames"] == 0 and r2.wall_time == pytest.approx(4.0, abs=1e-9)


# ---------------------------------------------------------------------------------------- pilots


def test_dead_zone_and_expo():
    assert shape_axis(0.04, 0.05) == 0.0
    assert shape_axis(1.0, 0.05, 0.3) == pytest.approx(1.0)
    y = (0.5 - 0.1) / 0.9
    assert shape_axis(-0.5, 0.1, 0.4) == pytest.approx(-(0.6 * y + 0.4 * y**3))


def test_pilot_command_to_control_signs(navion):
    """FlightGear's conventions (stick forward, roll right, yaw right positive) against
    flightdyn's (positive elevator nose down, positive aileron rolls left, positive rudder
    yaws left): full forward stick is the elevator's max, full right roll the aileron's min."""
    d, a = to_controls(PilotCommand(elevator=1.0, aileron=1.0, rudder=-0.5, throttle=0.3), navion)
    assert d["elevator"] == pytest.approx(navion.controls["elevator"].max)
    assert d["aileron"] == pytest.approx(navion.controls["aileron"].min)
    assert d["rudder"] == pytest.approx(0.5 * navion.controls["rudder"].max)
    assert a == {"throttle": 0.3}
    d, _ = to_controls(PilotCommand(elevator=-1.0), navion)
    assert d["elevator"] == pytest.approx(navion.controls["elevator"].min)  # full back: 30 deg up


@pytest.fixture
def sdl_dummy(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    monkeypatch.setenv("SDL_AUDIODRIVER", "dummy")
    pygame = pytest.importorskip("pygame", reason="pygame (the joystick and keyboard input) is not installed")
    pygame.display.init()
    pygame.joystick.init()
    yield pygame
    pygame.display.quit()


class FakeStick:
    """A joystick as pygame shows one: 4 axes, 6 buttons (events are injected)."""

    def get_numaxes(self):
        return 4

    def get_numbuttons(self):
        return 6

    def get_axis(self, i):
        return 0.0

    def get_name(self):
        return "scripted stick"


def test_joystick_through_injected_events(sdl_dummy, tmp_path):
    pg = sdl_dummy
    m = tmp_path / "stick.yaml"
    m.write_text(
        "axes:\n  aileron: {axis: 0, dead_zone: 0.1}\n  elevator: {axis: 1, invert: true}\n"
        "  throttle: {axis: 2, invert: true}\nbuttons:\n  elevator_trim_down: 4\n  brakes: 0\n"
        "  rudder_trim_left: 5\n"
        "trim_step: 0.05\n"
    )
    js = JoystickPilot(load_mapping(m), device=FakeStick(), pg=pg)
    for axis, value in ((0, 0.55), (1, -0.4), (2, -1.0)):
        pg.event.post(pg.event.Event(pg.JOYAXISMOTION, joy=0, instance_id=0, axis=axis, value=value))
    pg.event.post(pg.event.Event(pg.JOYBUTTONDOWN, joy=0, instance_id=0, button=4))
    pg.event.post(pg.event.Event(pg.JOYBUTTONDOWN, joy=0, instance_id=0, button=0))
    pg.event.post(pg.event.Event(pg.JOYBUTTONDOWN, joy=0, instance_id=0, button=5))
    cmd = js.poll()
    assert cmd.rudder_trim == pytest.approx(-0.05)
    assert cmd.aileron == pytest.approx((0.55 - 0.1) / 0.9)
    assert cmd.elevator == pytest.approx(0.4)  # stick pushed forward (pygame -0.4, inverted)
    assert cmd.throttle == pytest.approx(1.0)
    assert cmd.elevator_trim == pytest.approx(0.05) and cmd.brake_left == 1.0
    pg.event.post(pg.event.Event(pg.JOYBUTTONUP, joy=0, instance_id=0, button=0))
    assert js.poll().brake_left == 0.0


def test_mapping_naming_a_missing_axis_is_refused(sdl_dummy, tmp_path):
    from flightdyn.errors import InputError

    m = tmp_path / "bad.yaml"
    m.write_text("axes:\n  rudder: {axis: 7}\n")
    with pytest.raises(
        InputError,
        match=r"axes\.rudder\.axis.*got 7.*an axis of joystick 'scripted stick', "
        r"which has 4 \(0 to 3\)",
    ):
        JoystickPilot(load_mapping(m), device=FakeStick(), pg=sdl_dummy)
    m.write_text("axes:\n  flaps: {axis: 1}\n")
    with pytest.raises(InputError, match="one of aileron, elevator, rudder, throttle"):
        load_mapping(m)


def test_no_joystick_is_unavailable(sdl_dummy):
    from flightdyn.realtime.pilot import Unavailable

    with pytest.raises(Unavailable, match="no joystick number 0"):
        JoystickPilot(JoystickMapping(), pg=sdl_dummy)


def test_keyboard_through_injected_keys(sdl_dummy):
    pg = sdl_dummy
    kb = KeyboardPilot(throttle=0.5, pg=pg)
    for key in (pg.K_UP, pg.K_UP, pg.K_LEFT, pg.K_PERIOD, pg.K_PAGEUP, pg.K_HOME, pg.K_b):
        pg.event.post(pg.event.Event(pg.KEYDOWN, key=key, mod=0, unicode="", scancode=0))
    cmd = kb.poll()
    assert cmd.elevator == pytest.approx(0.10) and cmd.aileron == pytest.approx(-0.05)
    assert cmd.rudder == pytest.approx(0.05) and cmd.throttle == pytest.approx(0.55)
    assert cmd.elevator_trim == pytest.approx(0.025) and cmd.brake_left == 1.0
    pg.event.post(pg.event.Event(pg.KEYDOWN, key=pg.K_c, mod=0, unicode="c", scancode=0))
    pg.event.post(pg.event.Event(pg.KEYUP, key=pg.K_b, mod=0, unicode="b", scancode=0))
    cmd = kb.poll()
    assert (cmd.elevator, cmd.aileron, cmd.rudder, cmd.brake_left) == (0.0, 0.0, 0.0, 0.0)
    pg.event.post(pg.event.Event(pg.KEYDOWN, key=pg.K_ESCAPE, mod=0, unicode="", scancode=0))
    assert kb.poll().quit
    kb.close()
    # without a throttle of its own, the first Page Down moves the start's throttle
    kb2 = KeyboardPilot(pg=pg)
    kb2.base_throttle = 0.6
    assert kb2.poll().throttle is None
    pg.event.post(pg.event.Event(pg.KEYDOWN, key=pg.K_PAGEDOWN, mod=0, unicode="", scancode=0))
    assert kb2.poll().throttle == pytest.approx(0.55)
    kb2.close()


def test_pilot_input_flies_the_aircraft(navion):
    """Full back stick for half a second pitches the nose up; the scenario's inputs add."""
    pilot = ScriptedPilot(lambda t: PilotCommand(elevator=-0.3 if 1.0 <= t < 1.5 else 0.0))
    r = fly(navion, duration=3.0, realtime=False, pilot=pilot)
    h = r.history
    i = np.searchsorted(h.t, 1.2)
    assert h.channels["elevator"][i] == pytest.approx(h.channels["elevator"][0] + 0.3 * navion.controls["elevator"].min)
    assert h.channels["q"][np.searchsorted(h.t, 1.6)] > 0.05
    quit_ = fly(navion, duration=3.0, realtime=False, pilot=ScriptedPilot(lambda t: PilotCommand(quit=t >= 1.0)))
    assert quit_.outcome == "interrupted" and quit_.sim_time == pytest.approx(1.0)


def test_origin_parsing():
    o = parse_origin("37.6135,-122.3574,298")
    assert (math.degrees(o.lat), math.degrees(o.lon), math.degrees(o.heading)) == pytest.approx(
        (37.6135, -122.3574, 298)
    )
    from flightdyn.errors import InputError

    with pytest.raises(InputError, match="LAT,LON"):
        parse_origin("north pole")


# ---------------------------------------------------------------------------------------- command


def run_cli(*args):
    from flightdyn.cli import main

    return main(list(args))


def test_fly_command_headless_writes_history_and_summary(tmp_path, capsys):
    """Without a pilot option it flies the programmed inputs, no display needed; packets go to
    a listener standing in for FlightGear, each one a valid FGNetFDM v24."""
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    rx.settimeout(5.0)
    port = rx.getsockname()[1]
    try:
        code = run_cli(
            "fly",
            "navion",
            "--duration",
            "2",
            "--time-scale",
            "20",
            "--origin",
            "37.6,-122.4,90",
            "--flightgear",
            f"127.0.0.1:{port}",
            "--rate",
            "30",
            "--out",
            str(tmp_path),
            "--json",
        )
        assert code == 0
        summary = json.loads(capsys.readouterr().out)
        pkt = rx.recv(2048)
    finally:
        rx.close()
    assert summary["outcome"] == "duration" and summary["flightgear"]["sent"] > 0
    assert len(pkt) == 408 and struct.unpack("!I", pkt[:4])[0] == 24
    head = (tmp_path / "history.csv").read_text().splitlines()[0].split(",")
    assert "latitude [deg]" in head and "longitude [deg]" in head
    data = np.loadtxt(tmp_path / "history.csv", delimiter=",", skiprows=1)
    lat = data[:, head.index("latitude [deg]")]
    assert lat[0] == pytest.approx(37.6) and abs(lat[-1] - 37.6) < 1e-3
    on_file = json.loads((tmp_path / "summary.json").read_text())
    assert on_file["outcome"] == "duration" and on_file["origin"]["latitude_deg"] == pytest.approx(37.6)


def test_fly_command_bad_input_exit_codes(tmp_path, capsys):
    assert run_cli("fly", "navion", "--flightgear", "no-such-host.invalid:5500", "--out", str(tmp_path)) == 2
    assert "a host name or address that resolves" in capsys.readouterr().err
    blocker = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    blocker.bind(("127.0.0.1", 0))
    try:
        port = blocker.getsockname()[1]
        assert run_cli("fly", "navion", "--controls-from-flightgear", str(port), "--out", str(tmp_path)) == 2
        assert "a free UDP port" in capsys.readouterr().err
    finally:
        blocker.close()
    assert run_cli("fly", "navion", "--origin", "somewhere", "--out", str(tmp_path)) == 2
    assert run_cli("fly", "navion", "--flightgear-props", "5401", "--out", str(tmp_path)) == 2
    assert "--flightgear HOST:PORT too" in capsys.readouterr().err
    tcp = socket.socket()  # a TCP port nobody listens on: no FlightGear property server there
    tcp.bind(("127.0.0.1", 0))
    closed = tcp.getsockname()[1]
    tcp.close()
    assert (
        run_cli(
            "fly", "navion", "--flightgear", "127.0.0.1:5500", "--flightgear-props", str(closed), "--out", str(tmp_path)
        )
        == 2
    )
    assert "FlightGear's property server" in capsys.readouterr().err


def test_fly_command_falls_back_without_joystick_or_display(tmp_path, capsys, monkeypatch):
    """--joystick with none attached: the keyboard, with a notice; no display for its window
    either: the scenario's inputs, with a notice, and the flight still runs."""
    for var in ("DISPLAY", "WAYLAND_DISPLAY", "SDL_VIDEODRIVER"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("SDL_JOYSTICK_DISABLE", "1")
    code = run_cli("fly", "navion", "--joystick", "--duration", "1", "--time-scale", "20", "--out", str(tmp_path))
    err = capsys.readouterr().err
    assert code == 0
    assert "notice: no joystick" in err and "flying with the keyboard" in err
    assert "notice: no keyboard input: no display" in err
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["pilot"] == "none" and any("no joystick" in n for n in summary["notices"])


def test_fly_command_runway_take_off(tmp_path, capsys):
    code = run_cli(
        "fly",
        "navion",
        "--runway",
        "--throttle",
        "1",
        "--duration",
        "20",
        "--time-scale",
        "100",
        "--out",
        str(tmp_path),
        "--json",
    )
    assert code == 0
    s = json.loads(capsys.readouterr().out)
    assert s["start"]["kind"] == "runway" and s["final"]["V"] > 25.0
    assert s["extremes"]["nz"]["max"] < 2.0


def test_ctrl_c_stops_cleanly_and_keeps_the_flight(navion):
    """Ctrl-C (KeyboardInterrupt) in the middle of a flight: the outcome says so and the
    history up to that moment is kept (the command writes it)."""

    def pilot(t):
        if t >= 1.5:
            raise KeyboardInterrupt
        return PilotCommand()

    r = fly(navion, duration=10.0, realtime=False, pilot=ScriptedPilot(pilot))
    assert r.outcome == "interrupted" and "Ctrl-C" in r.message
    assert r.history.t[-1] == pytest.approx(1.5) and len(r.history.t) == 151


def test_panel_shows_the_flight_and_its_warnings(navion):
    """The live panel: airspeed, altitude, attitude, alpha, nz, throttle and, when they
    happen, the overload and ground-contact warnings."""
    from rich.console import Console

    from flightdyn.cli.fly import _Panel

    shown = []

    class Live:
        def update(self, table):
            con = Console(width=120, record=True)
            con.print(table)
            shown.append(con.export_text())

    pilot = ScriptedPilot(lambda t: PilotCommand(elevator=-1.0 if t > 1.0 else 0.0))
    r = fly(
        navion,
        trim={"speed": 60.0, "altitude": 1000.0},
        duration=4.0,
        realtime=False,
        pilot=pilot,
        panel=_Panel(navion.name, Live()),
    )
    assert shown and "airspeed" in shown[0] and "nz" in shown[0] and "throttle" in shown[0]
    assert any("overload" in s for s in shown), r.outcome
    rw = []

    class Live2(Live):
        def update(self, table):
            super().update(table)
            rw.append(shown[-1])

    fly(navion, runway=True, duration=1.0, realtime=False, panel=_Panel(navion.name, Live2()))
    assert all("ground contact" in s for s in rw)
