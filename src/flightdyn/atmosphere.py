"""International Standard Atmosphere, 0 to 20 km (and on to 32 km).

ICAO Doc 7488 / U.S. Standard Atmosphere 1976: sea level 288.15 K, 101325 Pa,
1.225 kg/m^3; lapse rate -6.5 K/km to the tropopause at 11 km; isothermal 216.65 K to
20 km; +1 K/km to 32 km.  Altitudes are geopotential (the difference from geometric
altitude is below 0.3 % up to 20 km).  Below sea level the tropospheric law is continued
down to -1 km (valley airfields, pressure altitude below zero).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

G0 = 9.80665  # m/s^2, standard gravity
R_AIR = 287.05287  # J/(kg K), specific gas constant of air (USSA 1976)
GAMMA = 1.4
T0, P0, RHO0 = 288.15, 101325.0, 1.225
H_MIN, H_MAX = -1000.0, 32000.0

# layer base altitude [m], base temperature [K], lapse rate [K/m], base pressure [Pa]
_LAYERS = []
_h, _T, _p = 0.0, T0, P0
for _top, _lapse in ((11000.0, -0.0065), (20000.0, 0.0), (32000.0, 0.001)):
    _LAYERS.append((_h, _T, _lapse, _p))
    _Tt = _T + _lapse * (_top - _h)
    if _lapse == 0.0:
        _p = _p * np.exp(-G0 * (_top - _h) / (R_AIR * _T))
    else:
        _p = _p * (_Tt / _T) ** (-G0 / (_lapse * R_AIR))
    _h, _T = _top, _Tt


#: the layers as (base altitude [m], base temperature [K], lapse rate [K/m], base pressure [Pa])
ISA_LAYERS = tuple(_LAYERS)


@dataclass(frozen=True)
class AtmosphereState:
    """The ISA at one or more altitudes (arrays of the altitudes' shape).

    Parameters
    ----------
    temperature : ndarray
        Static temperature [K].
    pressure : ndarray
        Static pressure [Pa].
    density : ndarray
        Density [kg/m^3].
    speed_of_sound : ndarray
        Speed of sound [m/s].
    """

    temperature: np.ndarray  # K
    pressure: np.ndarray  # Pa
    density: np.ndarray  # kg/m^3
    speed_of_sound: np.ndarray  # m/s


def _isa_table(altitude) -> np.ndarray:
    from .engine.models import isa_batch

    h = np.asarray(altitude, dtype=float)
    out = np.empty((h.size, 4))
    isa_batch(np.ascontiguousarray(h.ravel()), out)
    return out.reshape(h.shape + (4,))


def isa(altitude) -> AtmosphereState:
    """The ISA properties at a geopotential altitude.

    Outside -1 km .. 32 km the values are extrapolated; callers that must stay in the
    envelope check :data:`H_MIN`/:data:`H_MAX` (the simulator does).  The equations are the
    compiled kernel :func:`flightdyn.engine.models.isa`, the one the simulator runs.

    Parameters
    ----------
    altitude : array_like
        Geopotential altitude [m], any shape.

    Returns
    -------
    AtmosphereState
        Temperature, pressure, density and speed of sound, of the altitude's shape.

    Examples
    --------
    >>> from flightdyn.atmosphere import isa
    >>> round(float(isa(11000.0).temperature), 2)
    216.65
    >>> [round(float(v), 4) for v in isa([0.0, 5000.0]).density]
    [1.225, 0.7361]
    """
    o = _isa_table(altitude)
    return AtmosphereState(o[..., 0], o[..., 1], o[..., 2], o[..., 3])


def density(altitude):
    """The ISA air density.

    Parameters
    ----------
    altitude : array_like
        Geopotential altitude [m].

    Returns
    -------
    ndarray
        Density [kg/m^3].

    Examples
    --------
    >>> from flightdyn.atmosphere import density
    >>> round(float(density(1000.0)), 4)
    1.1116
    """
    return _isa_table(altitude)[..., 2]


def speed_of_sound(altitude):
    """The ISA speed of sound.

    Parameters
    ----------
    altitude : array_like
        Geopotential altitude [m].

    Returns
    -------
    ndarray
        Speed of sound [m/s].

    Examples
    --------
    >>> from flightdyn.atmosphere import speed_of_sound
    >>> round(float(speed_of_sound(0.0)), 3)
    340.294
    """
    return _isa_table(altitude)[..., 3]


# ------------------------------------------------------------------------------ airspeeds
#: the speed of sound at sea level of the ISA [m/s] (a0 = sqrt(gamma R T0) = 340.294 m/s)
A0 = float(np.sqrt(GAMMA * R_AIR * T0))
AIRSPEED_KINDS = ("TAS", "CAS", "EAS")
_RHO_SL = P0 / (R_AIR * T0)  # the ISA's own sea-level density (1.2250 kg/m^3)
#: qc/p0 at which the calibrated airspeed reaches a0 (the subsonic and Rayleigh branches meet)
_QC_SONIC = (1.0 + 0.5 * (GAMMA - 1.0)) ** (GAMMA / (GAMMA - 1.0)) - 1.0


def impact_pressure(mach, pressure):
    """The impact pressure qc = p_t - p a pitot tube measures.

    Isentropic below Mach 1, qc = p ((1 + (gamma - 1)/2 M^2)^(gamma/(gamma - 1)) - 1), and
    behind the normal shock above it, the Rayleigh pitot formula
    qc = p (((gamma + 1)^2 M^2 / (4 gamma M^2 - 2 (gamma - 1)))^(gamma/(gamma - 1))
    (1 - gamma + 2 gamma M^2)/(gamma + 1) - 1)  (W. Gracey, *Measurement of Aircraft Speed
    and Altitude*, NASA RP-1046, 1980; J. D. Anderson, *Introduction to Flight*, ch. 4, the
    measurement of airspeed).  Continuous at Mach 1.

    Parameters
    ----------
    mach : array_like
        Mach number.
    pressure : array_like
        Static pressure [Pa].

    Returns
    -------
    ndarray
        qc [Pa].

    Examples
    --------
    >>> from flightdyn.atmosphere import impact_pressure
    >>> round(float(impact_pressure(1.0, 101325.0)))     # ((1.2)^3.5 - 1) p
    90476
    """
    M = np.asarray(mach, dtype=float)
    p = np.asarray(pressure, dtype=float)
    g = GAMMA
    M2 = M * M
    sub = (1.0 + 0.5 * (g - 1.0) * M2) ** (g / (g - 1.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        sup = (
            ((g + 1.0) ** 2 * M2 / (4.0 * g * M2 - 2.0 * (g - 1.0))) ** (g / (g - 1.0))
            * (1.0 - g + 2.0 * g * M2)
            / (g + 1.0)
        )
    return p * (np.where(M <= 1.0, sub, sup) - 1.0)


def _mach_from_impact_pressure(qc_over_p):
    """The Mach number whose impact pressure is qc (the inverse of :func:`impact_pressure`,
    ratio qc/p): closed form below Mach 1, the Rayleigh formula solved by bisection above."""
    r0 = np.asarray(qc_over_p, dtype=float)
    r = np.atleast_1d(r0)
    g = GAMMA
    out = np.sqrt(2.0 / (g - 1.0) * ((r + 1.0) ** ((g - 1.0) / g) - 1.0))
    sup = r > _QC_SONIC
    if np.any(sup):
        target = r[sup]
        lo, hi = np.ones(target.size), np.full(target.size, 2.0)
        while np.any(impact_pressure(hi, 1.0) < target):
            hi = np.where(impact_pressure(hi, 1.0) < target, 2.0 * hi, hi)
        for _ in range(100):  # the Rayleigh qc grows monotonically with Mach: bisection
            mid = 0.5 * (lo + hi)
            low = impact_pressure(mid, 1.0) < target
            lo, hi = np.where(low, mid, lo), np.where(low, hi, mid)
        out[sup] = 0.5 * (lo + hi)
    return out.reshape(r0.shape)


def equivalent_airspeed(tas, altitude):
    """The equivalent airspeed EAS = TAS sqrt(rho/rho0): the sea-level speed with the same
    dynamic pressure (rho0 the ISA's sea-level density, p0/(R T0) = 1.2250 kg/m^3).

    Parameters
    ----------
    tas : array_like
        True airspeed [m/s].
    altitude : array_like
        Geopotential altitude [m].

    Returns
    -------
    ndarray
        EAS [m/s].

    Examples
    --------
    >>> from flightdyn.atmosphere import equivalent_airspeed
    >>> round(float(equivalent_airspeed(129.002, 5000.0)), 3)
    100.0
    """
    return np.asarray(tas, dtype=float) * np.sqrt(density(altitude) / _RHO_SL)


def calibrated_airspeed(tas, altitude):
    """The calibrated airspeed: the speed that gives, in the ISA at sea level, the impact pressure the true
    airspeed ``tas`` [m/s] gives at ``altitude`` [m] (what an airspeed indicator without
    instrument and position errors shows): qc from :func:`impact_pressure` at the local
    Mach number and pressure, then, for qc/p0 up to the sonic value,
    CAS = a0 sqrt(2/(gamma - 1) ((qc/p0 + 1)^((gamma - 1)/gamma) - 1)) (Gracey, NASA RP-1046,
    1980), the Rayleigh formula above it.  CAS = TAS = EAS at sea level; CAS > EAS above it.

    Parameters
    ----------
    tas : array_like
        True airspeed [m/s].
    altitude : array_like
        Geopotential altitude [m].

    Returns
    -------
    ndarray
        CAS [m/s].

    Examples
    --------
    >>> from flightdyn.atmosphere import calibrated_airspeed
    >>> round(float(calibrated_airspeed(129.002, 5000.0)), 2)      # a little above its EAS, 100 m/s
    100.92
    """
    o = _isa_table(altitude)
    M = np.asarray(tas, dtype=float) / o[..., 3]
    qc = impact_pressure(M, o[..., 1])
    return A0 * _mach_from_impact_pressure(qc / P0)


def true_airspeed(speed, altitude, kind: str = "TAS"):
    """The true airspeed of a calibrated or equivalent airspeed in the ISA.

    The inverse of :func:`calibrated_airspeed` and :func:`equivalent_airspeed`.

    Parameters
    ----------
    speed : array_like
        The speed [m/s], of the kind ``kind``.
    altitude : array_like
        Geopotential altitude [m].
    kind : {'TAS', 'CAS', 'EAS'}, optional
        What ``speed`` is (case-insensitive).

    Returns
    -------
    ndarray
        True airspeed [m/s].

    Raises
    ------
    ValueError
        For another ``kind``.

    Examples
    --------
    >>> from flightdyn.atmosphere import true_airspeed
    >>> round(float(true_airspeed(100.0, 0.0, "CAS")), 9)
    100.0
    >>> round(float(true_airspeed(100.0, 5000.0, "EAS")), 3)
    129.002
    """
    kind = str(kind).upper()
    v = np.asarray(speed, dtype=float)
    if kind == "TAS":
        return v
    o = _isa_table(altitude)
    if kind == "EAS":
        return v / np.sqrt(o[..., 2] / _RHO_SL)
    if kind == "CAS":
        qc = impact_pressure(v / A0, P0)
        return _mach_from_impact_pressure(qc / o[..., 1]) * o[..., 3]
    raise ValueError(f"kind must be one of {AIRSPEED_KINDS}, got {kind!r}")


def parse_airspeed(
    value, *, field: str | None = None, file: str | None = None, bare_is_si: bool = False
) -> tuple[float, str]:
    """An airspeed written with its kind, in m/s.

    Parameters
    ----------
    value : str or float
        ``'120 kt CAS'``, ``'61 m/s EAS'``, ``'120 KCAS'`` (knots), ``'176 ft/s'`` (true
        airspeed) or a number (true airspeed, m/s).
    field, file : str, optional
        Where the value comes from, for the error message.
    bare_is_si : bool, optional
        Whether a bare number written as text is m/s (as on the command line); else a text
        needs its unit.

    Returns
    -------
    speed : float
        The speed [m/s], of the kind ``kind``.
    kind : str
        ``'TAS'``, ``'CAS'`` or ``'EAS'``.

    Raises
    ------
    flightdyn.errors.InputError
        For a text that is no airspeed.

    Examples
    --------
    >>> from flightdyn.atmosphere import parse_airspeed
    >>> speed, kind = parse_airspeed("120 KCAS")
    >>> round(speed, 4), kind
    (61.7333, 'CAS')
    """
    from .errors import InputError
    from .units import to_si

    if not isinstance(value, str):
        return to_si(value, "speed", field=field, file=file), "TAS"
    import re

    text = value.strip()
    kind = "TAS"
    m = re.match(r"^(.*?)\s*(k?)(tas|cas|eas)$", text, flags=re.IGNORECASE)
    if m:
        kind = m.group(3).upper()
        text = m.group(1).strip() + (" kt" if m.group(2) else "")  # 120 KCAS: knots
    if not text:
        raise InputError(file=file, field=field, value=value, expected="an airspeed such as '120 kt CAS'")
    try:
        float(text)
        bare = True
    except ValueError:
        bare = False
    if bare:
        if not bare_is_si and float(text) != 0.0:
            raise InputError(
                file=file,
                field=field,
                value=value,
                expected="an airspeed with its unit, such as '120 kt CAS' (a bare number is ambiguous)",
            )
        return float(text), kind
    try:
        return to_si(text, "speed", field=field, file=file), kind
    except InputError as exc:
        raise InputError(file=file, field=field, value=value, expected=exc.expected) from None
