"""The geometry of a vortex-lattice configuration: lifting surfaces, their sections,
controls and camber lines, and the reference quantities (AVL's header).

Every object is an immutable dataclass in AVL's geometry axes (x downstream, y out the
right wing, z up; angles in radians); :func:`~flightdyn.aero.vlm.panelling.panel` turns a
:class:`Geometry` into its lattice.  The conventions and their sources are in
``docs/vlm.md`` ("Geometry and panelling").

Usage::

    from flightdyn.aero.vlm import DEG, Geometry, Section, Surface, naca4
    wing = Surface(
        name="wing", n_chord=8, c_space=1.0, n_span=12, s_space=-2.0, y_duplicate=0.0,
        sections=(Section(leading_edge=(0, 0, 0), chord=1.0, camber=naca4("2412")),
                  Section(leading_edge=(0.2, 5, 0.3), chord=0.6, incidence=-2 * DEG)))
    geom = Geometry(surfaces=(wing,), sref=8.0, cref=0.8, bref=10.0, xyz_ref=(0.25, 0, 0))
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
    """Camber line z/c(x/c) of a section; its :meth:`slope` is what the lattice uses.

    Parameters
    ----------
    name : str
        For reports (``"flat"``, ``"NACA 2412"``, the airfoil file's stem).
    x, z : tuple of float
        Tabulated camber points, x/c ascending from 0 to 1.
    analytic : (m, p) or None
        NACA 4-digit maximum camber and its position (chord fractions), for exact slopes;
        None: the tabulated points are splined.
    x_range : (float, float)
        The part of the airfoil the surface chord maps onto (AVL's X1 X2).

    Examples
    --------
    >>> float(CamberLine.flat().slope(0.5))
    0.0
    """

    name: str = "flat"
    x: tuple[float, ...] = (0.0, 1.0)
    z: tuple[float, ...] = (0.0, 0.0)
    analytic: tuple[float, float] | None = None  # NACA 4-digit (m, p) for exact slopes
    x_range: tuple[float, float] = (0.0, 1.0)

    @classmethod
    def flat(cls) -> "CamberLine":
        """The camber line of a flat plate (zero slope everywhere)."""
        return cls()

    def slope(self, xc: np.ndarray) -> np.ndarray:
        """Slope dz/dx of the camber line.

        Parameters
        ----------
        xc : array_like
            Chord fractions of the surface (mapped onto ``x_range`` of the airfoil).

        Returns
        -------
        numpy.ndarray
            dz/dx at each ``xc``, same shape.
        """
        xc = np.asarray(xc, dtype=float)
        x1, x2 = self.x_range
        xa = x1 + (x2 - x1) * xc  # position on the airfoil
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
    """Camber line of a NACA 4-digit section.

    Parameters
    ----------
    code : str
        The four digits, e.g. ``"2412"`` (2 % camber at 40 % chord).
    x_range : (float, float), optional
        The part of the airfoil the surface chord maps onto (AVL's X1 X2).

    Returns
    -------
    CamberLine
        With the mean line's exact slopes (Abbott & von Doenhoff, sec. 6.4).

    Raises
    ------
    GeometryError
        A code that is not four digits.

    Examples
    --------
    >>> c = naca4("2412")
    >>> c.name, round(float(c.slope(0.4)), 12)
    ('NACA 2412', 0.0)
    """
    digits = str(code).strip()
    if len(digits) != 4 or not digits.isdigit():
        raise GeometryError(field="NACA", value=code, expected="a 4-digit NACA code such as '2412'")
    m = int(digits[0]) / 100.0
    p = int(digits[1]) / 10.0
    return CamberLine(name=f"NACA {digits}", analytic=(m, p), x_range=x_range)


def camber_from_coordinates(
    x: Sequence[float],
    y: Sequence[float],
    name: str = "airfoil",
    x_range: tuple[float, float] = (0.0, 1.0),
    source: str = "airfoil",
) -> CamberLine:
    """Camber line of an airfoil given by its contour, as AVL's AIRFOIL and AFILE read it.

    The contour is splined against arc length and split at the leading edge (the smallest
    x on the splined contour, which reproduces AVL's slopes); the camber is the mean of the
    two sides at equal x, slopes relative to the file's x axis (``docs/vlm.md``).

    Parameters
    ----------
    x, y : sequence of float
        Contour points x/c, y/c running trailing edge -> leading edge -> trailing edge.
    name : str, optional
        For reports.
    x_range : (float, float), optional
        The part of the airfoil the surface chord maps onto (AVL's X1 X2).
    source : str, optional
        Where the points came from, for error messages.

    Returns
    -------
    CamberLine
        201 cosine-spaced camber points.

    Raises
    ------
    GeometryError
        Fewer than 5 finite points, a degenerate contour or one without a leading edge.
    """
    from scipy.interpolate import CubicSpline

    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.size < 5 or x.size != y.size or not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise GeometryError(
            file=source,
            field="airfoil coordinates",
            value=f"{x.size} points",
            expected="at least 5 finite x/c, y/c pairs running TE -> LE -> TE",
        )
    ds = np.hypot(np.diff(x), np.diff(y))
    keep = np.concatenate([[True], ds > 1e-12])
    x, y = x[keep], y[keep]
    sarc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    if x.size < 5 or sarc[-1] <= 0:
        raise GeometryError(
            file=source,
            field="airfoil coordinates",
            value="degenerate contour",
            expected="points spanning a nonzero chord",
        )
    sx, sy = CubicSpline(sarc, x), CubicSpline(sarc, y)
    ss = np.linspace(0.0, sarc[-1], 4001)
    xs, ys = sx(ss), sy(ss)
    te = 0.5 * np.array([x[0] + x[-1], y[0] + y[-1]])
    ile = int(np.argmin(xs))
    chord = float(te[0] - xs[ile])
    if chord <= 0 or ile in (0, ss.size - 1):
        raise GeometryError(
            file=source,
            field="airfoil coordinates",
            value="no leading edge",
            expected="coordinates that run TE -> LE -> TE",
        )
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

    Parameters
    ----------
    name : str
        The control variable it follows (sections sharing a name form one surface).
    gain : float
        Degrees of deflection per unit of the control variable.
    x_hinge : float
        Hinge chord fraction: positive, a trailing-edge surface from x_hinge to 1; negative,
        a leading-edge surface from 0 to -x_hinge.
    hinge_vector : (float, float, float)
        The hinge axis; (0, 0, 0) is along the hinge line.
    sgn_dup : float
        The deflection sign on the YDUPLICATE image (+1 elevator, -1 aileron).
    """

    name: str
    gain: float = 1.0
    x_hinge: float = 0.75
    hinge_vector: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sgn_dup: float = 1.0


@dataclass(frozen=True)
class Section:
    """An airfoil section of a surface (AVL SECTION).

    Parameters
    ----------
    leading_edge : (float, float, float)
        Leading-edge point [length], geometry axes.
    chord : float
        Chord [length], along x.
    incidence : float
        Incidence [rad] (tilts the tangency normal only).
    camber : CamberLine
        The section's camber line (flat plate by default).
    n_span, s_space : int or None, float
        Spanwise vortices and spacing of the interval to the next section (unless the
        surface sets them).
    controls : tuple of Control
        Control surfaces at this section.
    claf : float
        AVL's CLAF: the section lift slope over 2 pi (moves the control points).
    where : str
        ``"file.avl:line"`` for error messages.
    """

    leading_edge: tuple[float, float, float]
    chord: float
    incidence: float = 0.0
    camber: CamberLine = field(default_factory=CamberLine.flat)
    n_span: int | None = None
    s_space: float = 1.0
    controls: tuple[Control, ...] = ()
    claf: float = 1.0
    where: str = ""  # "file.avl:line" for error messages

    def moved(self, leading_edge) -> "Section":
        """A copy with its leading edge at ``leading_edge``."""
        return replace(self, leading_edge=tuple(float(v) for v in leading_edge))


@dataclass(frozen=True)
class Surface:
    """A lifting surface (AVL SURFACE): ordered sections and the lattice counts.

    Parameters
    ----------
    name : str
        The surface's name.
    sections : tuple of Section
        Root to tip, at least two.
    n_chord, c_space : int, float
        Chordwise vortices and AVL spacing parameter (-3..3).
    n_span, s_space : int or None, float
        Spanwise vortices and spacing over the whole surface; they override the per-section
        values (AVL's rule); None: the sections'.
    y_duplicate : float or None
        Mirror the surface about the plane y = y_duplicate (None: no image).
    component : int or None
        AVL COMPONENT: surfaces of one component see each other without a finite core.
    nowake, noalbe, noload : bool
        As in AVL (NOWAKE is refused by the solver).
    where : str
        ``"file.avl:line"`` for error messages.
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
        """Sweep every section outboard of a joint back by an angle.

        The outboard leading edges rotate in the x-y plane about the leading edge of
        section ``joint``.  Apply it twice (shoulder at 0, elbow at 1) for the
        inboard/outboard joints of Grant's morphing wing.

        Parameters
        ----------
        joint : int
            Index of the section the rotation is about, 0 .. len(sections) - 2.
        angle : float
            Sweep angle [rad]; positive moves the tip aft (Grant's mu > 0).

        Returns
        -------
        Surface
            A new surface; this one is unchanged.

        Raises
        ------
        GeometryError
            A joint index outside the sections.

        Examples
        --------
        >>> import math
        >>> s = Surface("w", (Section((0, 0, 0), 1.0), Section((0, 1, 0), 1.0)))
        >>> tip = s.with_joint_sweep(0, math.radians(30)).sections[-1].leading_edge
        >>> [round(float(v), 6) for v in tip]
        [0.5, 0.866025, 0.0]
        """
        if not 0 <= joint < len(self.sections) - 1:
            raise GeometryError(
                field=f"{self.name}.joint", value=joint, expected=f"a section index 0..{len(self.sections) - 2}"
            )
        pivot = np.asarray(self.sections[joint].leading_edge, dtype=float)
        c, s = math.cos(angle), math.sin(angle)
        sign = 1.0 if self.sections[-1].leading_edge[1] >= pivot[1] else -1.0
        out = list(self.sections[: joint + 1])
        for sec in self.sections[joint + 1 :]:
            d = np.asarray(sec.leading_edge, dtype=float) - pivot
            dx = c * d[0] + sign * s * d[1]
            dy = -sign * s * d[0] + c * d[1]
            out.append(sec.moved(pivot + np.array([dx, dy, d[2]])))
        return replace(self, sections=tuple(out))


@dataclass(frozen=True)
class Geometry:
    """A configuration: surfaces, reference quantities and symmetry (AVL header).

    Parameters
    ----------
    surfaces : tuple of Surface
        The lifting surfaces.
    sref, cref, bref : float
        Reference area, chord and span (the whole configuration, also with iYsym).
    xyz_ref : (float, float, float)
        Moment reference point, geometry axes.
    mach : float
        Mach number (Prandtl-Glauert), 0 <= M < 1.
    iysym, izsym, zsym : int, int, float
        AVL's symmetry: -1, 0 or 1 about y = 0 and about z = zsym.
    cdp : float
        Profile drag coefficient added along the wind (AVL's header CDp).
    title, source : str
        The file's title and name (for messages).
    warnings : tuple of str
        What the reader skipped (BODY, CDCL, DESIGN).
    """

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
        """The control variables in order of first appearance."""
        names: list[str] = []
        for srf in self.surfaces:
            for sec in srf.sections:
                for c in sec.controls:
                    if c.name not in names:
                        names.append(c.name)
        return tuple(names)

    def replace_surface(self, name: str, surface: Surface) -> "Geometry":
        """A copy with one surface replaced (for morphing studies).

        Parameters
        ----------
        name : str
            The name of the surface to replace.
        surface : Surface
            Its replacement.

        Returns
        -------
        Geometry
            A new geometry; this one is unchanged.

        Raises
        ------
        GeometryError
            No surface of that name.
        """
        if name not in [s.name for s in self.surfaces]:
            raise GeometryError(
                file=self.source, field="surface", value=name, expected=f"one of {[s.name for s in self.surfaces]}"
            )
        return replace(self, surfaces=tuple(surface if s.name == name else s for s in self.surfaces))
