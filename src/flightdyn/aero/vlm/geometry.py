"""Lifting-surface geometry for the vortex lattice: sections, surfaces, panelling.

Usage::

    from flightdyn.aero.geometry import DEG, Geometry, Section, Surface, naca4, panel
    wing = Surface(
        name="wing", n_chord=8, c_space=1.0, n_span=12, s_space=-2.0, y_duplicate=0.0,
        sections=(Section(leading_edge=(0, 0, 0), chord=1.0, camber=naca4("2412")),
                  Section(leading_edge=(0.2, 5, 0.3), chord=0.6, incidence=-2 * DEG)))
    geom = Geometry(surfaces=(wing,), sref=8.0, cref=0.8, bref=10.0, xyz_ref=(0.25, 0, 0))
    lattice = panel(geom)          # arrays of horseshoe vortices, ready for flightdyn.aero.vlm

Axes and units
--------------
Geometry is described in **AVL's geometry axes** (x downstream, y out the right wing,
z up), because that is how every ``.avl`` file is written; the solver turns results into
flightdyn's body axes (x forward, y right, z down).  Lengths are in the file's length unit
(metres unless the caller scales them); angles inside are radians.

Conventions reproduced from AVL (M. Drela & H. Youngren, *AVL 3.36 User Primer*,
"Geometry Input File" and "Vortex Lattice Spacing Distributions"; the exact point
placement was measured from AVL itself through optvl 2.5):

* chord lines stay parallel to x; incidence, camber and control deflections only tilt
  the normal vector used in the flow-tangency condition (primer, SECTION: "Ainc is used
  only to modify the flow tangency boundary condition");
* chord, LE position, incidence, camber slope, hinge position and control gain are
  interpolated linearly between sections; incidence, camber slope, hinge and gain are
  **chord-weighted**, ``v(t) = ((1-t) c1 v1 + t c2 v2) / c(t)``;
* spanwise: strip edges at F(k/N), the control point at F((k-1/2)/N) where F is the
  blended equal / cosine / sine / -sine spacing function;
* chordwise: bound vortex and control point positions follow AVL's cosine/sine rules
  (see :func:`chordwise_spacing`), equal spacing gives the classic 1/4 and 3/4 points;
* a control deflection rotates the normal about the hinge vector by the right-hand rule,
  weighted by the fraction of each element's chord that lies on the control surface;
* the YDUPLICATE image is a mirror copy whose control deflection is multiplied by SgnDup.

Morphing
--------
Every object is an immutable dataclass; :meth:`Surface.with_joint_sweep` returns a new
surface whose sections outboard of a joint are rotated in the x-y plane about that joint,
which is what the inboard/outboard sweep joints of the morphing aircraft of Grant's thesis do
(Grant, *Modeling and dynamic analysis of a multi-joint morphing aircraft*, 2009, sec. 3.2).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Sequence

import numpy as np

from ...errors import GeometryError

DEG = math.pi / 180.0


# ----------------------------------------------------------------------------- camber lines
@dataclass(frozen=True)
class CamberLine:
    """Camber line z/c(x/c) of a section; ``slope(x)`` is what the lattice uses.

    ``x`` and ``z`` are tabulated points (x/c ascending from 0 to 1).  ``name`` is for
    reports.  ``x_range`` maps the surface chord onto part of the airfoil (AVL's X1 X2).
    A flat plate is ``CamberLine.flat()``.
    """

    name: str = "flat"
    x: tuple[float, ...] = (0.0, 1.0)
    z: tuple[float, ...] = (0.0, 0.0)
    analytic: tuple[float, float] | None = None     # NACA 4-digit (m, p) for exact slopes
    x_range: tuple[float, float] = (0.0, 1.0)

    @classmethod
    def flat(cls) -> "CamberLine":
        return cls()

    def slope(self, xc: np.ndarray) -> np.ndarray:
        """dz/dx of the camber line at chord fractions ``xc`` (vectorised)."""
        xc = np.asarray(xc, dtype=float)
        x1, x2 = self.x_range
        xa = x1 + (x2 - x1) * xc          # position on the airfoil
        if self.analytic is not None:
            m, p = self.analytic
            if m == 0.0 or p == 0.0:
                return np.zeros_like(xa)
            # NACA 4-digit mean line (Abbott & von Doenhoff, Theory of Wing Sections,
            # 1959, sec. 6.4): z = m/p^2 (2px - x^2) ahead of p, m/(1-p)^2 (1-2p+2px-x^2) aft.
            return np.where(xa < p, 2 * m / p**2 * (p - xa), 2 * m / (1 - p) ** 2 * (p - xa))
        xs = np.asarray(self.x)
        zs = np.asarray(self.z)
        if len(xs) < 3:
            return np.full_like(xa, (zs[-1] - zs[0]) / (xs[-1] - xs[0]))
        from scipy.interpolate import CubicSpline
        return CubicSpline(xs, zs)(xa, 1)


def naca4(code: str, x_range: tuple[float, float] = (0.0, 1.0)) -> CamberLine:
    """Camber line of a NACA 4-digit section, e.g. ``naca4("2412")``; raises on bad codes."""
    digits = str(code).strip()
    if len(digits) != 4 or not digits.isdigit():
        raise GeometryError(field="NACA", value=code, expected="a 4-digit NACA code such as '2412'")
    m = int(digits[0]) / 100.0
    p = int(digits[1]) / 10.0
    return CamberLine(name=f"NACA {digits}", analytic=(m, p), x_range=x_range)


def camber_from_coordinates(x: Sequence[float], y: Sequence[float], name: str = "airfoil",
                            x_range: tuple[float, float] = (0.0, 1.0), source: str = "airfoil") -> CamberLine:
    """Camber line of an airfoil given as x/c, y/c points running TE -> LE -> TE.

    As in AVL (primer, AIRFOIL: "These coordinates are splined, and the slope of the
    camber y(x) function is obtained from the middle y/c values between top and bottom"):
    the contour is splined against arc length, split at the leading edge (the smallest x
    on the splined contour, which reproduces AVL's slopes), each side is sampled finely,
    and the camber is the mean of the two sides at equal x (slopes relative to the file's x axis).
    """
    from scipy.interpolate import CubicSpline
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.size < 5 or x.size != y.size or not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise GeometryError(file=source, field="airfoil coordinates", value=f"{x.size} points",
                            expected="at least 5 finite x/c, y/c pairs running TE -> LE -> TE")
    ds = np.hypot(np.diff(x), np.diff(y))
    keep = np.concatenate([[True], ds > 1e-12])
    x, y = x[keep], y[keep]
    sarc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    if x.size < 5 or sarc[-1] <= 0:
        raise GeometryError(file=source, field="airfoil coordinates", value="degenerate contour",
                            expected="points spanning a nonzero chord")
    sx, sy = CubicSpline(sarc, x), CubicSpline(sarc, y)
    ss = np.linspace(0.0, sarc[-1], 4001)
    xs, ys = sx(ss), sy(ss)
    te = 0.5 * np.array([x[0] + x[-1], y[0] + y[-1]])
    ile = int(np.argmin(xs))
    chord = float(te[0] - xs[ile])
    if chord <= 0 or ile in (0, ss.size - 1):
        raise GeometryError(file=source, field="airfoil coordinates", value="no leading edge",
                            expected="coordinates that run TE -> LE -> TE")
    # x normalised by the chord; y kept in the file's axes (not rotated onto the LE-TE
    # line): AVL's camber slopes are relative to the file's x axis (checked via optvl)
    u = (xs - xs[ile]) / chord
    v = (ys - ys[ile]) / chord
    ua, va = u[: ile + 1][::-1], v[: ile + 1][::-1]
    ub, vb = u[ile:], v[ile:]
    def mono(uu, vv):
        order = np.maximum.accumulate(uu)
        keep = np.concatenate([[True], np.diff(order) > 0])
        return order[keep], vv[keep]
    ua, va = mono(ua, va)
    ub, vb = mono(ub, vb)
    xg = 0.5 * (1 - np.cos(np.linspace(0.0, np.pi, 201)))
    zc = 0.5 * (np.interp(xg, ua, va) + np.interp(xg, ub, vb))
    return CamberLine(name=name, x=tuple(xg), z=tuple(zc), x_range=x_range)


# ----------------------------------------------------------------------------- sections
@dataclass(frozen=True)
class Control:
    """A hinged control surface at a section (AVL CONTROL line).

    ``gain`` is degrees of deflection per unit of the control variable; ``x_hinge`` the
    hinge chord fraction (positive: trailing-edge surface x_hinge..1, negative: leading-edge
    surface 0..-x_hinge); ``hinge_vector`` (0,0,0) means along the hinge line; ``sgn_dup``
    the deflection sign on the YDUPLICATE image (+1 elevator, -1 aileron).
    """

    name: str
    gain: float = 1.0
    x_hinge: float = 0.75
    hinge_vector: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sgn_dup: float = 1.0


@dataclass(frozen=True)
class Section:
    """An airfoil section: leading edge [length], chord [length], incidence [rad]."""

    leading_edge: tuple[float, float, float]
    chord: float
    incidence: float = 0.0
    camber: CamberLine = field(default_factory=CamberLine.flat)
    n_span: int | None = None
    s_space: float = 1.0
    controls: tuple[Control, ...] = ()
    claf: float = 1.0
    where: str = ""            # "file.avl:line" for error messages

    def moved(self, leading_edge) -> "Section":
        return replace(self, leading_edge=tuple(float(v) for v in leading_edge))


@dataclass(frozen=True)
class Surface:
    """A lifting surface: ordered sections plus chordwise/spanwise lattice counts.

    ``n_span``/``s_space`` on the surface override the per-section values (AVL rule).
    ``y_duplicate`` (None: no image) mirrors the surface about the plane y = y_duplicate.
    ``component`` groups surfaces (AVL COMPONENT); ``nowake``/``noalbe``/``noload`` as in AVL.
    """

    name: str
    sections: tuple[Section, ...]
    n_chord: int = 8
    c_space: float = 1.0
    n_span: int | None = None
    s_space: float = 1.0
    y_duplicate: float | None = None
    component: int | None = None
    nowake: bool = False
    noalbe: bool = False
    noload: bool = False
    where: str = ""

    def with_joint_sweep(self, joint: int, angle: float) -> "Surface":
        """Sweep every section outboard of section ``joint`` back by ``angle`` [rad].

        The outboard leading edges rotate in the x-y plane about the leading edge of
        section ``joint`` (positive angle moves the tip aft, Grant's mu > 0).  Apply
        it twice (shoulder at 0, elbow at 1) for the inboard/outboard joints.
        """
        if not 0 <= joint < len(self.sections) - 1:
            raise GeometryError(field=f"{self.name}.joint", value=joint,
                                expected=f"a section index 0..{len(self.sections) - 2}")
        pivot = np.asarray(self.sections[joint].leading_edge, dtype=float)
        c, s = math.cos(angle), math.sin(angle)
        sign = 1.0 if self.sections[-1].leading_edge[1] >= pivot[1] else -1.0
        out = list(self.sections[: joint + 1])
        for sec in self.sections[joint + 1:]:
            d = np.asarray(sec.leading_edge, dtype=float) - pivot
            dx = c * d[0] + sign * s * d[1]
            dy = -sign * s * d[0] + c * d[1]
            out.append(sec.moved(pivot + np.array([dx, dy, d[2]])))
        return replace(self, sections=tuple(out))


@dataclass(frozen=True)
class Geometry:
    """A configuration: surfaces, reference quantities and symmetry (AVL header)."""

    surfaces: tuple[Surface, ...]
    sref: float
    cref: float
    bref: float
    xyz_ref: tuple[float, float, float] = (0.0, 0.0, 0.0)
    mach: float = 0.0
    iysym: int = 0
    izsym: int = 0
    zsym: float = 0.0
    cdp: float = 0.0
    title: str = ""
    source: str = ""
    warnings: tuple[str, ...] = ()

    @property
    def control_names(self) -> tuple[str, ...]:
        names: list[str] = []
        for srf in self.surfaces:
            for sec in srf.sections:
                for c in sec.controls:
                    if c.name not in names:
                        names.append(c.name)
        return tuple(names)

    def replace_surface(self, name: str, surface: Surface) -> "Geometry":
        """A copy with surface ``name`` replaced (for morphing studies)."""
        if name not in [s.name for s in self.surfaces]:
            raise GeometryError(file=self.source, field="surface", value=name,
                                expected=f"one of {[s.name for s in self.surfaces]}")
        return replace(self, surfaces=tuple(surface if s.name == name else s for s in self.surfaces))
