"""Talking to FlightGear: the native-FDM packet of a flight state, its UDP sender, the
property-tree client (``fgfs --props=PORT``), airports and runways from FlightGear's data,
and the command line that starts FlightGear to watch a flight.
"""

from __future__ import annotations

import gzip
import math
import os
import shutil
import socket
import time
from pathlib import Path

import numpy as np

from ..errors import InputError
from . import netfdm
from .geo import Origin

FT = netfdm.FT
KT = netfdm.KT
G0 = 9.80665
#: the engine speed shown in FlightGear's cockpit: idle to rated with the throttle (a display
#: value: the propeller model has no engine speed)
RPM_IDLE, RPM_RATED = 600.0, 2700.0


def _norm(value: float, spec) -> float:
    """A deflection as -1..1 of its range on its own side of zero (the inverse of the
    pilot mapping, realtime/pilot.py)."""
    if spec is None:
        return 0.0
    if value >= 0:
        return value / spec.max if spec.max > 0 else 0.0
    return -value / spec.min if spec.min < 0 else 0.0


def fdm_values(
    *,
    origin: Origin,
    x,
    out: dict,
    controls: dict,
    aircraft,
    ground_altitude: float,
    wow=(0, 0, 0),
    compression=(0.0, 0.0, 0.0),
    steer: float = 0.0,
    stall: float = 0.0,
    now: float | None = None,
) -> dict:
    """The FGNetFDM fields (FlightGear's units: rad, m, ft/s, kt) of a flight state.

    ``x``: the 13 states (NED position of the cg [m], body velocity, body rates, quaternion);
    ``out``: ``V``, ``alpha``, ``beta``, ``CAS``, ``nx``, ``ny``, ``nz`` (load factors in g
    along body x, y and -z), ``u_air``, ``v_air``, ``w_air`` (air-relative body velocity);
    ``controls``: the applied deflections [rad] and throttle."""
    from ..frames import quat_to_dcm, quat_to_euler

    x = np.asarray(x, float)
    phi, theta, psi = (float(a) for a in quat_to_euler(x[9:13]))
    C = quat_to_dcm(x[9:13])  # NED -> body
    v_ned = C.T @ x[3:6]
    h = -float(x[2])
    lat, lon = origin.geodetic(x[0], x[1], h)
    ch, sh = math.cos(origin.heading), math.sin(origin.heading)
    vn, ve = v_ned[0] * ch - v_ned[1] * sh, v_ned[0] * sh + v_ned[1] * ch
    P, Q, R = x[6], x[7], x[8]
    # Euler-angle rates from the body rates (Stevens, Lewis & Johnson, eq. 1.4-4)
    cth = math.cos(theta) if abs(math.cos(theta)) > 1e-6 else 1e-6
    phidot = P + (Q * math.sin(phi) + R * math.cos(phi)) * math.tan(theta)
    thetadot = Q * math.cos(phi) - R * math.sin(phi)
    psidot = (Q * math.sin(phi) + R * math.cos(phi)) / cth
    thr = float(controls.get("throttle", 0.0))
    n_eng = max(1, len(aircraft.propulsion)) if aircraft.propulsion else 0
    n_eng = min(n_eng, 4)
    rpm = RPM_IDLE + (RPM_RATED - RPM_IDLE) * min(max(thr, 0.0), 1.0)
    cs = aircraft.controls
    ail = _norm(float(controls.get("aileron", 0.0)), cs.get("aileron"))
    flap = float(controls.get("flap", 0.0))
    flap_n = flap / cs["flap"].max if "flap" in cs and cs["flap"].max > 0 else 0.0
    return {
        "longitude": float(lon),
        "latitude": float(lat),
        "altitude": h,
        "agl": h - ground_altitude,
        "phi": phi,
        "theta": theta,
        "psi": float(origin.true_heading(psi)),
        "alpha": float(out.get("alpha", 0.0)),
        "beta": float(out.get("beta", 0.0)),
        "phidot": phidot,
        "thetadot": thetadot,
        "psidot": psidot,
        "vcas": float(out.get("CAS", out.get("V", 0.0))) / KT,
        "climb_rate": -v_ned[2] / FT,
        "v_north": vn / FT,
        "v_east": ve / FT,
        "v_down": v_ned[2] / FT,
        "v_wind_body_north": float(out.get("u_air", x[3])) / FT,
        "v_wind_body_east": float(out.get("v_air", x[4])) / FT,
        "v_wind_body_down": float(out.get("w_air", x[5])) / FT,
        "A_X_pilot": float(out.get("nx", 0.0)) * G0 / FT,
        "A_Y_pilot": float(out.get("ny", 0.0)) * G0 / FT,
        "A_Z_pilot": -float(out.get("nz", 1.0)) * G0 / FT,
        "stall_warning": float(stall),
        "slip_deg": -math.degrees(math.atan(float(out.get("ny", 0.0)))),
        "num_engines": n_eng,
        "eng_state": [2] * n_eng,
        "rpm": [rpm] * n_eng,
        "num_tanks": 0,
        "num_wheels": 3,
        "wow": [int(w) for w in wow][:3],
        "gear_pos": [1.0, 1.0, 1.0],
        "gear_steer": [float(steer), 0.0, 0.0],
        "gear_compression": [float(c) for c in compression][:3],
        "cur_time": int(time.time() if now is None else now),
        "warp": 0,
        "visibility": 20000.0,
        "elevator": _norm(float(controls.get("elevator", 0.0)), cs.get("elevator")),
        "left_flap": flap_n,
        "right_flap": flap_n,
        "left_aileron": -ail,
        "right_aileron": ail,
        "rudder": -_norm(float(controls.get("rudder", 0.0)), cs.get("rudder")),
        "nose_wheel": float(steer),
    }


def parse_hostport(text: str, default_port: int = 5500, option: str = "--flightgear") -> tuple[str, int]:
    """``HOST:PORT``, ``HOST`` or ``:PORT`` as (host, port)."""
    t = str(text).strip()
    host, _, port = t.rpartition(":") if ":" in t else (t, "", "")
    host = host or "127.0.0.1"
    try:
        p = int(port) if port else default_port
    except ValueError:
        p = -1
    if not 0 < p < 65536:
        raise InputError(
            file="argument", field=option, value=text, expected="HOST:PORT with a port 1-65535, e.g. 127.0.0.1:5500"
        )
    return host, p


class FlightGearSender:
    """FGNetFDM packets over UDP to FlightGear's ``--native-fdm=socket,in,HZ,,PORT,udp``.
    The host is resolved and the socket connected at once, so an unknown or unreachable host
    is a clear error (exit code 2) before the flight; a packet refused later (FlightGear not
    started yet) is counted, not fatal."""

    def __init__(self, host: str = "127.0.0.1", port: int = 5500):
        self.host, self.port = host, int(port)
        try:
            info = socket.getaddrinfo(host, self.port, socket.AF_INET, socket.SOCK_DGRAM)
        except socket.gaierror as exc:
            raise InputError(
                file="argument",
                field="--flightgear",
                value=f"{host}:{port}",
                expected=f"a host name or address that resolves ({exc.strerror or exc})",
            ) from None
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.connect(info[0][4])
        except OSError as exc:
            self.sock.close()
            raise InputError(
                file="argument",
                field="--flightgear",
                value=f"{host}:{port}",
                expected=f"a reachable host ({exc.strerror or exc})",
            ) from None
        self.sock.setblocking(False)
        self.sent = 0
        self.errors = 0
        self.last: bytes | None = None

    def send(self, values: dict) -> None:
        pkt = netfdm.pack_fdm(values)
        self.last = pkt
        try:
            self.sock.send(pkt)
            self.sent += 1
        except OSError:  # refused (nobody listening yet), buffer full: count, go on
            self.errors += 1

    def stats(self) -> dict:
        return {"host": self.host, "port": self.port, "sent": self.sent, "send_errors": self.errors}

    def close(self) -> None:
        self.sock.close()


class PropertyClient:
    """FlightGear's property server (``fgfs --props=PORT``), its telnet interface:
    ``get /position/altitude-ft`` answers ``/position/altitude-ft = '12.3' (double)``."""

    def __init__(self, host: str = "127.0.0.1", port: int = 5401, timeout: float = 30.0):
        self.sock = socket.create_connection((host, port), timeout=timeout)
        self.buf = b""

    def _line(self) -> str:
        while b"\n" not in self.buf:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise ConnectionError("FlightGear closed the property connection")
            self.buf += chunk
        line, _, self.buf = self.buf.partition(b"\n")
        return line.decode("utf-8", "replace").strip().lstrip("/> ").strip()

    def get(self, path: str) -> str:
        self.sock.sendall(f"get {path}\r\n".encode())
        while True:
            line = self._line()
            if "=" in line and line.split("=", 1)[0].strip().endswith(path.rstrip("/").split("/")[-1]):
                val = line.split("=", 1)[1].strip()
                return val.split("'")[1] if val.count("'") >= 2 else val

    def get_float(self, path: str) -> float:
        return float(self.get(path))

    def set(self, path: str, value) -> None:
        """Set a property (the server answers with the new value)."""
        self.sock.sendall(f"set {path} {value}\r\n".encode())
        self.get(path)

    def close(self) -> None:
        try:
            self.sock.sendall(b"quit\r\n")
        except OSError:
            pass
        self.sock.close()


def ground_elevation(
    props: PropertyClient, sender: FlightGearSender, origin: Origin, *, wait: float = 10.0, height: float = 100.0
) -> float:
    """FlightGear's ground elevation [m] at the origin: the aircraft is placed ``height`` above
    the origin's elevation there (native-FDM packets) and ``/position/ground-elev-m`` is read
    until two readings agree (FlightGear finds the terrain under the aircraft)."""
    values = {
        "longitude": origin.lon,
        "latitude": origin.lat,
        "altitude": origin.elevation + height,
        "psi": origin.heading,
    }
    last = None
    t0 = time.time()
    while time.time() - t0 < wait:
        for _ in range(10):
            sender.send(values)
            time.sleep(0.02)
        try:
            v = props.get_float("/position/ground-elev-m")
        except (ValueError, OSError):
            continue
        if last is not None and abs(v - last) < 0.01 and math.isfinite(v):
            return v
        last = v
    if last is None:
        raise InputError(
            file="argument",
            field="--flightgear-props",
            value=None,
            expected="a FlightGear that answers /position/ground-elev-m",
        )
    return last


def fgfs_binary() -> str | None:
    """The FlightGear executable (``fgfs`` on the PATH or Debian's /usr/games/fgfs), or None."""
    found = shutil.which("fgfs")
    if found:
        return found
    return "/usr/games/fgfs" if os.access("/usr/games/fgfs", os.X_OK) else None


def fg_root() -> Path | None:
    """FlightGear's data folder ($FG_ROOT, or Debian's /usr/share/games/flightgear), or None."""
    for p in (os.environ.get("FG_ROOT"), "/usr/share/games/flightgear", "/usr/share/flightgear"):
        if p and (Path(p) / "Airports").is_dir():
            return Path(p)
    return None


def find_runway(airport: str, runway: str | None = None, root: Path | None = None) -> Origin:
    """The threshold of a runway from FlightGear's airport data (``Airports/apt.dat.gz``,
    X-Plane's apt.dat 1000 format, row code 100: land runway with both ends' names and
    threshold coordinates): an :class:`Origin` there, heading along the runway, at the
    airport's elevation (row code 1, feet).  Without ``runway``, the first one listed."""
    root = root or fg_root()
    if root is None:
        raise InputError(
            file="argument",
            field="--origin",
            value=f"{airport}:{runway or ''}",
            expected="LAT,LON[,HEADING]: FlightGear's airport data is not installed here",
        )
    path = root / "Airports" / "apt.dat.gz"
    want = airport.upper()
    elev, found, names = None, None, []
    with gzip.open(path, "rt", encoding="latin-1") as fh:
        inside = False
        for line in fh:
            parts = line.split()
            if not parts:
                continue
            if parts[0] in ("1", "16", "17"):
                if inside:
                    break
                if len(parts) > 4 and parts[4].upper() == want:
                    inside, elev = True, float(parts[1]) * FT
                continue
            if inside and parts[0] == "100" and len(parts) >= 26:
                ends = ((parts[8], float(parts[9]), float(parts[10])), (parts[17], float(parts[18]), float(parts[19])))
                for k, (name, la, lo) in enumerate(ends):
                    names.append(name)
                    other = ends[1 - k]
                    if found is None and (runway is None or name.upper() == runway.upper()):
                        found = (name, la, lo, other[1], other[2])
    if elev is None:
        raise InputError(
            file=str(path), field="--origin", value=airport, expected="an airport ICAO code in FlightGear's data"
        )
    if found is None:
        raise InputError(
            file=str(path),
            field="--origin",
            value=f"{airport}:{runway}",
            expected=f"a runway of {want}: {', '.join(names)}",
        )
    name, la, lo, la2, lo2 = found
    p1, p2 = math.radians(la), math.radians(la2)
    dl = math.radians(lo2 - lo)
    hdg = math.atan2(
        math.sin(dl) * math.cos(p2), math.cos(p1) * math.sin(p2) - math.sin(p1) * math.cos(p2) * math.cos(dl)
    )
    return Origin(p1, math.radians(lo), hdg % (2 * math.pi), elev, name=f"{want} runway {name}")


def fgfs_command(
    *,
    port: int = 5500,
    props: int | None = 5401,
    ctrls_port: int | None = None,
    aircraft: str = "c172p",
    airport: str | None = None,
    origin: Origin | None = None,
    display: bool = True,
) -> list[str]:
    """The fgfs command line that shows a flight streamed to ``port``: FlightGear's own flight
    model off (``--fdm=null``), the native-FDM input on, optionally its controls out to
    ``ctrls_port`` and the property server on ``props``."""
    cmd = [
        fgfs_binary() or "fgfs",
        "--fdm=null",
        f"--native-fdm=socket,in,60,,{port},udp",
        f"--aircraft={aircraft}",
        "--disable-sound",
        "--disable-terrasync",
        "--disable-real-weather-fetch",
        "--disable-ai-traffic",
        "--timeofday=noon",
    ]
    if props:
        cmd.append(f"--props={props}")
    if ctrls_port:
        cmd.append(f"--native-ctrls=socket,out,30,127.0.0.1,{ctrls_port},udp")
    if airport:
        cmd.append(f"--airport={airport}")
    elif origin is not None:
        cmd += [
            f"--lat={math.degrees(origin.lat):.7f}",
            f"--lon={math.degrees(origin.lon):.7f}",
            f"--heading={math.degrees(origin.heading):.1f}",
        ]
    if not display:
        # headless (a test, Xvfb with software rendering): draw as little as possible, so the
        # main loop, which also serves the property tree, keeps running
        cmd += [
            "--geometry=200x150",
            "--visibility=200",
            "--fog-fastest",
            "--disable-clouds",
            "--disable-clouds3d",
            "--disable-random-objects",
            "--disable-random-vegetation",
            "--disable-random-buildings",
            "--disable-specular-highlight",
            "--disable-panel",
            "--disable-hud",
            "--disable-horizon-effect",
            "--disable-splash-screen",
            "--prop:/sim/rendering/shaders/quality-level=0",
            "--prop:/sim/frame-rate-throttle-hz=20",
        ]
    return cmd
