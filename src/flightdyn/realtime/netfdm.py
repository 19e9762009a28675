"""FlightGear's native network protocols: the flight-dynamics packet ``FGNetFDM`` (version
24, what ``fgfs --native-fdm=socket,in,...`` reads) and the controls packet ``FGNetCtrls``
(version 27, what ``fgfs --native-ctrls=socket,out,...`` writes).

Both are C structures sent field by field in network byte order (big-endian), with the
natural alignment of their C layout: 4-byte integers and floats, 8-byte doubles aligned to
8 (FlightGear's ``src/Network/net_fdm.hxx`` and ``net_ctrls.hxx``, by Curtis Olson).  The
layouts below are written from those published headers as tables of (name, type, count);
:func:`struct_format` turns a table into a :mod:`struct` format with the C padding made
explicit, so the sizes follow from the tables: 408 bytes for FGNetFDM v24, 744 for
FGNetCtrls v27.

Units of FGNetFDM: geodetic longitude and latitude in radians, altitude above sea level in
metres, angles and body rates in radians (per second), the climb rate and the velocities in
feet per second, the pilot accelerations in ft/s^2, the calibrated airspeed in knots,
control-surface positions normalised to -1..1.
"""

from __future__ import annotations

import math
import struct
from typing import Mapping, Sequence

FDM_VERSION = 24
CTRLS_VERSION = 27
FT = 0.3048  # m
KT = 1852.0 / 3600.0  # m/s

_MAX_ENGINES, _MAX_WHEELS, _MAX_TANKS = 4, 3, 4

#: FGNetFDM, version 24 (net_fdm.hxx): (name, C type, count)
FDM_LAYOUT: tuple[tuple[str, str, int], ...] = (
    ("version", "I", 1),
    ("padding", "I", 1),
    ("longitude", "d", 1),
    ("latitude", "d", 1),
    ("altitude", "d", 1),
    ("agl", "f", 1),
    ("phi", "f", 1),
    ("theta", "f", 1),
    ("psi", "f", 1),
    ("alpha", "f", 1),
    ("beta", "f", 1),
    ("phidot", "f", 1),
    ("thetadot", "f", 1),
    ("psidot", "f", 1),
    ("vcas", "f", 1),
    ("climb_rate", "f", 1),
    ("v_north", "f", 1),
    ("v_east", "f", 1),
    ("v_down", "f", 1),
    ("v_wind_body_north", "f", 1),
    ("v_wind_body_east", "f", 1),
    ("v_wind_body_down", "f", 1),
    ("A_X_pilot", "f", 1),
    ("A_Y_pilot", "f", 1),
    ("A_Z_pilot", "f", 1),
    ("stall_warning", "f", 1),
    ("slip_deg", "f", 1),
    ("num_engines", "I", 1),
    ("eng_state", "I", _MAX_ENGINES),
    ("rpm", "f", _MAX_ENGINES),
    ("fuel_flow", "f", _MAX_ENGINES),
    ("fuel_px", "f", _MAX_ENGINES),
    ("egt", "f", _MAX_ENGINES),
    ("cht", "f", _MAX_ENGINES),
    ("mp_osi", "f", _MAX_ENGINES),
    ("tit", "f", _MAX_ENGINES),
    ("oil_temp", "f", _MAX_ENGINES),
    ("oil_px", "f", _MAX_ENGINES),
    ("num_tanks", "I", 1),
    ("fuel_quantity", "f", _MAX_TANKS),
    ("num_wheels", "I", 1),
    ("wow", "I", _MAX_WHEELS),
    ("gear_pos", "f", _MAX_WHEELS),
    ("gear_steer", "f", _MAX_WHEELS),
    ("gear_compression", "f", _MAX_WHEELS),
    ("cur_time", "I", 1),
    ("warp", "i", 1),
    ("visibility", "f", 1),
    ("elevator", "f", 1),
    ("elevator_trim_tab", "f", 1),
    ("left_flap", "f", 1),
    ("right_flap", "f", 1),
    ("left_aileron", "f", 1),
    ("right_aileron", "f", 1),
    ("rudder", "f", 1),
    ("nose_wheel", "f", 1),
    ("speedbrake", "f", 1),
    ("spoilers", "f", 1),
)

_CE, _CW, _CT = 4, 16, 8  # FGNetCtrls: engines, wheels, tanks
#: FGNetCtrls, version 27 (net_ctrls.hxx): (name, C type, count)
CTRLS_LAYOUT: tuple[tuple[str, str, int], ...] = (
    ("version", "I", 1),
    ("aileron", "d", 1),
    ("elevator", "d", 1),
    ("rudder", "d", 1),
    ("aileron_trim", "d", 1),
    ("elevator_trim", "d", 1),
    ("rudder_trim", "d", 1),
    ("flaps", "d", 1),
    ("spoilers", "d", 1),
    ("speedbrake", "d", 1),
    ("flaps_power", "I", 1),
    ("flap_motor_ok", "I", 1),
    ("num_engines", "I", 1),
    ("master_bat", "I", _CE),
    ("master_alt", "I", _CE),
    ("magnetos", "I", _CE),
    ("starter_power", "I", _CE),
    ("throttle", "d", _CE),
    ("mixture", "d", _CE),
    ("condition", "d", _CE),
    ("fuel_pump_power", "I", _CE),
    ("prop_advance", "d", _CE),
    ("feed_tank_to", "I", 4),
    ("reverse", "I", 4),
    ("engine_ok", "I", _CE),
    ("mag_left_ok", "I", _CE),
    ("mag_right_ok", "I", _CE),
    ("spark_plugs_ok", "I", _CE),
    ("oil_press_status", "I", _CE),
    ("fuel_pump_ok", "I", _CE),
    ("num_tanks", "I", 1),
    ("fuel_selector", "I", _CT),
    ("xfer_pump", "I", 5),
    ("cross_feed", "I", 1),
    ("brake_left", "d", 1),
    ("brake_right", "d", 1),
    ("copilot_brake_left", "d", 1),
    ("copilot_brake_right", "d", 1),
    ("brake_parking", "d", 1),
    ("gear_handle", "I", 1),
    ("master_avionics", "I", 1),
    ("comm_1", "d", 1),
    ("comm_2", "d", 1),
    ("nav_1", "d", 1),
    ("nav_2", "d", 1),
    ("wind_speed_kt", "d", 1),
    ("wind_dir_deg", "d", 1),
    ("turbulence_norm", "d", 1),
    ("temp_c", "d", 1),
    ("press_inhg", "d", 1),
    ("hground", "d", 1),
    ("magvar", "d", 1),
    ("icing", "I", 1),
    ("speedup", "I", 1),
    ("freeze", "I", 1),
    ("reserved", "I", 25),
)

_SIZES = {"I": 4, "i": 4, "f": 4, "d": 8}


def struct_format(layout: Sequence[tuple[str, str, int]]) -> tuple[str, list[tuple[str, int, int]]]:
    """The big-endian :mod:`struct` format of a C layout with natural alignment (each field at
    a multiple of its size, the whole a multiple of the largest), and the (name, first value,
    count) of each field in the unpacked tuple."""
    fmt, off, k, fields = "!", 0, 0, []
    for name, code, count in layout:
        size = _SIZES[code]
        pad = (-off) % size
        if pad:
            fmt += f"{pad}x"
            off += pad
        fmt += f"{count}{code}" if count > 1 else code
        fields.append((name, k, count))
        off += size * count
        k += count
    align = max(_SIZES[c] for _, c, _ in layout)
    if off % align:
        fmt += f"{(-off) % align}x"
    return fmt, fields


_FDM_FMT, _FDM_FIELDS = struct_format(FDM_LAYOUT)
_CTRLS_FMT, _CTRLS_FIELDS = struct_format(CTRLS_LAYOUT)
FDM_SIZE = struct.calcsize(_FDM_FMT)  # 408
CTRLS_SIZE = struct.calcsize(_CTRLS_FMT)  # 744


def _flatten(fields, values: Mapping[str, object], layout) -> list:
    codes = {n: c for n, c, _ in layout}
    out: list = []
    for name, _, count in fields:
        v = values.get(name, 0)
        seq = list(v) if isinstance(v, (list, tuple)) else [v]
        if len(seq) > count:
            raise ValueError(f"{name}: at most {count} values, got {len(seq)}")
        seq = seq + [0] * (count - len(seq))
        if codes[name] in "Ii":
            seq = [int(x) for x in seq]
        else:
            seq = [float(x) for x in seq]
        out.extend(seq)
    return out


def pack_fdm(values: Mapping[str, object]) -> bytes:
    """One FGNetFDM v24 packet (408 bytes) from a mapping of its field names (SI is not
    converted here: give FlightGear's units, see :func:`fdm_fields`); fields not given are 0,
    ``version`` is always 24."""
    vals = dict(values)
    vals["version"] = FDM_VERSION
    return struct.pack(_FDM_FMT, *_flatten(_FDM_FIELDS, vals, FDM_LAYOUT))


def _unpack(fmt, fields, data: bytes) -> dict:
    raw = struct.unpack(fmt, data)
    return {name: (raw[k] if n == 1 else list(raw[k : k + n])) for name, k, n in fields}


def unpack_fdm(data: bytes) -> dict:
    """The fields of an FGNetFDM packet (for tests and tools)."""
    return _unpack(_FDM_FMT, _FDM_FIELDS, data)


def pack_ctrls(values: Mapping[str, object]) -> bytes:
    """One FGNetCtrls v27 packet (744 bytes); fields not given are 0."""
    vals = dict(values)
    vals.setdefault("version", CTRLS_VERSION)
    return struct.pack(_CTRLS_FMT, *_flatten(_CTRLS_FIELDS, vals, CTRLS_LAYOUT))


class BadPacket(ValueError):
    """A packet that is not a valid FGNetCtrls v27: the reason in words."""


#: the FGNetCtrls fields a pilot flies with (all must be finite in an accepted packet)
CTRLS_USED = (
    "aileron",
    "elevator",
    "rudder",
    "aileron_trim",
    "elevator_trim",
    "rudder_trim",
    "flaps",
    "throttle",
    "brake_left",
    "brake_right",
    "brake_parking",
)


def decode_ctrls(data: bytes) -> dict:
    """The controls of an FGNetCtrls v27 packet; :class:`BadPacket` when its size or version is
    wrong or a control value is not finite (the caller drops and counts it)."""
    if len(data) != CTRLS_SIZE:
        raise BadPacket(f"size {len(data)} bytes, expected {CTRLS_SIZE} (FGNetCtrls version {CTRLS_VERSION})")
    version = struct.unpack_from("!I", data, 0)[0]
    if version != CTRLS_VERSION:
        raise BadPacket(f"version {version}, expected {CTRLS_VERSION}")
    d = _unpack(_CTRLS_FMT, _CTRLS_FIELDS, data)
    for name in CTRLS_USED:
        v = d[name]
        if not all(math.isfinite(x) for x in (v if isinstance(v, list) else [v])):
            raise BadPacket(f"non-finite {name}")
    return d
