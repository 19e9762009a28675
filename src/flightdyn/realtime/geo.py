"""Geodetic position of a flat-earth flight about a start location.

flightdyn flies over a flat, non-rotating earth: north and east distances from the start.
To show the flight on FlightGear's round earth they become latitude and longitude through
the WGS84 radii of curvature at the start (Stevens, Lewis & Johnson, *Aircraft Control and
Simulation*, 3rd ed., sec. 1.6, the flat-earth approximation):

    lat = lat0 + north / (R_M + h),    lon = lon0 + east / ((R_N + h) cos lat0)

with the meridian radius R_M = a (1 - e^2) / (1 - e^2 sin^2 lat0)^1.5 and the prime-vertical
radius R_N = a / (1 - e^2 sin^2 lat0)^0.5 (a = 6378137 m, e^2 = 6.69437999014e-3, WGS84).
The heading of the start rotates the flat-earth frame: the run's x axis (north of the
simulation) points along the runway heading.  Over a few kilometres the approximation is
exact to centimetres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

WGS84_A = 6378137.0
WGS84_E2 = 6.69437999014e-3


@dataclass(frozen=True)
class Origin:
    """A start location: geodetic latitude and longitude [rad], the heading of the flat-earth
    north axis [rad, true], and the ground elevation there [m above sea level]."""

    lat: float
    lon: float
    heading: float = 0.0
    elevation: float = 0.0
    name: str = ""

    def radii(self) -> tuple[float, float]:
        s2 = math.sin(self.lat) ** 2
        w = 1.0 - WGS84_E2 * s2
        return WGS84_A * (1.0 - WGS84_E2) / w**1.5, WGS84_A / math.sqrt(w)

    def geodetic(self, north, east, altitude):
        """(lat, lon) [rad] of flat-earth positions (in the frame rotated by the heading) at
        ``altitude`` [m above sea level]."""
        ch, sh = math.cos(self.heading), math.sin(self.heading)
        n = np.asarray(north, float) * ch - np.asarray(east, float) * sh
        e = np.asarray(north, float) * sh + np.asarray(east, float) * ch
        rm, rn = self.radii()
        h = np.asarray(altitude, float)
        return self.lat + n / (rm + h), self.lon + e / ((rn + h) * math.cos(self.lat))

    def true_heading(self, psi):
        """A flat-earth heading [rad] as a true heading."""
        return (np.asarray(psi, float) + self.heading) % (2.0 * math.pi)


def parse_origin(text: str, elevation: float = 0.0) -> Origin:
    """``'LAT,LON[,HEADING]'`` in degrees (north and east positive) as an :class:`Origin`."""
    parts = [p.strip() for p in str(text).split(",")]
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        vals = []
    if len(vals) not in (2, 3) or not all(math.isfinite(v) for v in vals):
        raise InputError(
            file="argument",
            field="--origin",
            value=text,
            expected="LAT,LON[,HEADING] in degrees, e.g. 37.6135,-122.3574,298 (KSFO runway 28R)",
        )
    lat, lon = vals[0], vals[1]
    if not (-90.0 < lat < 90.0 and -180.0 <= lon <= 360.0):
        raise InputError(
            file="argument",
            field="--origin",
            value=text,
            expected="a latitude inside (-90, 90) deg and a longitude in [-180, 360] deg",
        )
    hdg = vals[2] if len(vals) == 3 else 0.0
    return Origin(math.radians(lat), math.radians(lon), math.radians(hdg), float(elevation))
