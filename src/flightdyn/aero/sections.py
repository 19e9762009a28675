"""Sectional (two-dimensional) force data over the whole circle, -180 ... 180 deg.

Usage::

    from flightdyn.aero.sections import SectionPolar
    polar = SectionPolar.from_csv("wing_section.csv")      # alpha_deg, cn, ca, xcp
    cn, ca, xcp = polar.evaluate(np.radians([30.0, 45.0]))  # any array shape
    polar.alpha_stall                                        # rad, first maximum of cn

A :class:`SectionPolar` holds the normal-force coefficient ``cn`` (perpendicular to the
chord, positive towards the suction side, i.e. "up" for a wing), the axial-force
coefficient ``ca`` (along the chord, positive towards the trailing edge) and the centre of
pressure ``xcp`` (fraction of chord from the leading edge), tabulated against the angle of
attack of the chord.  Between table points it interpolates linearly (monotone and cheap; a
table fine enough for strip theory is about 2-5 deg).  Angles outside the table are wrapped
into (-180, 180].

Normal and axial force follow from lift and drag by the rotation of TM-4009 eqs. (5)-(6):

    cn = cl cos(a) + cd sin(a),     ca = -cl sin(a) + cd cos(a)

and :func:`viterna_corrigan` gives the usual post-stall extrapolation of a pre-stall polar
(Viterna & Corrigan, "Fixed pitch rotor performance of large horizontal axis wind
turbines", NASA CP-2230, 1982):

    cd = B1 sin^2(a) + B2 cos(a),       cl = A1 sin(2a) + A2 cos^2(a)/sin(a)
    B1 = cd_max,  B2 = (cd_s - cd_max sin^2 a_s)/cos a_s
    A1 = B1/2,    A2 = (cl_s - cd_max sin a_s cos a_s) sin a_s / cos^2 a_s

with cd_max = 1.11 + 0.018 AR (AR <= 50).  :func:`flat_plate` is the thin-plate limit
cn = cn90 sin(a), ca = 0, xcp moving from 0.25 at small angles to 0.5 at 90 deg.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["SectionPolar", "viterna_corrigan", "flat_plate", "lift_drag_to_normal_axial"]


def lift_drag_to_normal_axial(cl, cd, alpha):
    """TM-4009 eqs. (5)-(6): cn = cl cos a + cd sin a, ca = -cl sin a + cd cos a."""
    ca_, sa_ = np.cos(alpha), np.sin(alpha)
    return cl * ca_ + cd * sa_, -cl * sa_ + cd * ca_


def _wrap_deg(a_deg):
    """Wrap degrees into (-180, 180]."""
    w = np.mod(np.asarray(a_deg, dtype=float) + 180.0, 360.0) - 180.0
    return np.where(w == -180.0, 180.0, w)


@dataclass(frozen=True)
class SectionPolar:
    """Tabulated cn, ca, xcp against the chord angle of attack (degrees in the table).

    ``alpha_stall`` and ``alpha_stall_reversed`` bound the angles at which the upper (lee)
    surface is separated: a strip is stalled when
    ``alpha_stall < alpha < pi - alpha_stall_reversed`` (reversed flow near 180 deg
    re-attaches on the sharp trailing edge).  If not given, ``alpha_stall`` is the first
    maximum of cn above zero angle and ``alpha_stall_reversed`` is 8 deg.
    """

    alpha_deg: np.ndarray
    cn: np.ndarray
    ca: np.ndarray
    xcp: np.ndarray
    name: str = "section"
    source: str = ""
    alpha_stall_deg: float | None = None
    alpha_stall_reversed_deg: float = 8.0
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self):
        a = np.asarray(self.alpha_deg, dtype=float)
        for nm in ("cn", "ca", "xcp"):
            v = np.asarray(getattr(self, nm), dtype=float)
            if v.shape != a.shape:
                raise InputError(
                    file=self.name,
                    field=nm,
                    value=f"{v.size} values",
                    expected=f"as many values as alpha_deg ({a.size})",
                )
            if not np.all(np.isfinite(v)):
                raise InputError(file=self.name, field=nm, value="non-finite entry", expected="finite numbers")
        if a.ndim != 1 or a.size < 3 or np.any(np.diff(a) <= 0):
            raise InputError(
                file=self.name,
                field="alpha_deg",
                value=a.tolist()[:6],
                expected="at least 3 strictly increasing angles in degrees",
            )
        if a[0] > -180.0 + 1e-9 or a[-1] < 180.0 - 1e-9:
            raise InputError(
                file=self.name,
                field="alpha_deg",
                value=f"{a[0]} ... {a[-1]}",
                expected="a table covering -180 ... 180 deg (extrapolate with viterna_corrigan or flat_plate first)",
            )

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_csv(cls, path: str | Path, **kw) -> "SectionPolar":
        """Read ``alpha_deg, cn, ca, xcp`` columns (``#`` lines are comments/provenance)."""
        path = Path(path)
        if not path.exists():
            raise InputError(file=str(path), field="(file)", value=str(path), expected="an existing CSV file")
        rows, comments = [], []
        with path.open(encoding="utf-8") as fh:
            lines = [ln for ln in fh if ln.strip()]
        comments = [ln[1:].strip() for ln in lines if ln.lstrip().startswith("#")]
        data = [ln for ln in lines if not ln.lstrip().startswith("#")]
        reader = csv.DictReader(data)
        need = ("alpha_deg", "cn", "ca", "xcp")
        missing = [c for c in need if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError(
                file=str(path), field="header", value=reader.fieldnames, expected=f"columns {', '.join(need)}"
            )
        for i, r in enumerate(reader, start=2):
            try:
                rows.append([float(r[c]) for c in need])
            except (TypeError, ValueError):
                bad = next(c for c in need if not _isfloat(r.get(c)))
                raise InputError(
                    file=str(path), field=f"row {i}.{bad}", value=r.get(bad), expected="a number"
                ) from None
        arr = np.array(rows, dtype=float)
        meta = {}
        for c in comments:
            if "=" in c and c.split("=", 1)[0].strip() in ("alpha_stall_deg", "alpha_stall_reversed_deg"):
                k, v = c.split("=", 1)
                meta[k.strip()] = float(v.split()[0])
        meta.update(kw)
        return cls(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3], name=str(path), source="\n".join(comments), **meta)

    # -- evaluation ---------------------------------------------------------------------
    def evaluate(self, alpha):
        """(cn, ca, xcp) at chord angle(s) ``alpha`` [rad], any shape."""
        a = _wrap_deg(np.degrees(alpha))
        return (
            np.interp(a, self.alpha_deg, self.cn),
            np.interp(a, self.alpha_deg, self.ca),
            np.interp(a, self.alpha_deg, self.xcp),
        )

    @property
    def alpha_stall(self) -> float:
        """Stall angle [rad]: given, or the first local maximum of cn above 0 deg."""
        if self.alpha_stall_deg is not None:
            return float(np.radians(self.alpha_stall_deg))
        if "stall" not in self._cache:
            a, cn = np.asarray(self.alpha_deg), np.asarray(self.cn)
            idx = np.where(a >= 0)[0]
            k = idx[0]
            while k + 1 < a.size and cn[k + 1] >= cn[k]:
                k += 1
            self._cache["stall"] = float(np.radians(a[k]))
        return self._cache["stall"]

    @property
    def alpha_stall_reversed(self) -> float:
        return float(np.radians(self.alpha_stall_reversed_deg))

    def stalled(self, alpha):
        """True where the lee side is separated (see class docstring)."""
        a = np.radians(_wrap_deg(np.degrees(alpha)))
        return (a > self.alpha_stall) & (a < np.pi - self.alpha_stall_reversed)

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "alpha_deg": np.asarray(self.alpha_deg).tolist(),
            "cn": np.asarray(self.cn).tolist(),
            "ca": np.asarray(self.ca).tolist(),
            "xcp": np.asarray(self.xcp).tolist(),
            "alpha_stall_deg": float(np.degrees(self.alpha_stall)),
        }


def _isfloat(x) -> bool:
    try:
        float(x)
        return True
    except (TypeError, ValueError):
        return False


def viterna_corrigan(alpha, cl_stall: float, cd_stall: float, alpha_stall: float, aspect_ratio: float = 10.0):
    """Post-stall (cl, cd) at ``alpha`` [rad, alpha_stall < alpha <= pi/2], see module doc."""
    cd_max = 1.11 + 0.018 * min(aspect_ratio, 50.0)
    ss, cs = np.sin(alpha_stall), np.cos(alpha_stall)
    b1 = cd_max
    b2 = (cd_stall - cd_max * ss**2) / cs
    a1 = b1 / 2.0
    a2 = (cl_stall - cd_max * ss * cs) * ss / cs**2
    a = np.asarray(alpha, dtype=float)
    s = np.sin(a)
    cd = b1 * s**2 + b2 * np.cos(a)
    cl = a1 * np.sin(2 * a) + a2 * np.cos(a) ** 2 / np.where(np.abs(s) < 1e-9, 1e-9, s)
    return cl, cd


def flat_plate(alpha, cn90: float = 1.98):
    """Thin flat plate: (cn, ca, xcp) with cn = cn90 sin(a) (Hoerner: 2-D plate cn90 ~ 1.98)."""
    a = np.asarray(alpha, dtype=float)
    ad = np.abs(_wrap_deg(np.degrees(a)))
    xcp = np.where(ad <= 90, 0.25 + 0.25 * ad / 90.0, 0.75 - 0.25 * (180.0 - ad) / 90.0)
    return cn90 * np.sin(a), np.zeros_like(a), xcp
