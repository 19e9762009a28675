"""The morphing MAV as a vortex-lattice geometry (``flightdyn.aero.vlm.Geometry``) and
as an AVL file.

Surfaces (AVL geometry axes, x aft, y right, z up, metres; origin at the wing root leading
edge on the centreline): the ``wing`` from the left tip to the right tip (the sides sweep
independently, so no YDUPLICATE), sections at every vertex of the planform outline
(:mod:`flightdyn.morphing.planform`), NACA mean line and an ``aileron`` on the outboard
sections (right gain +1, left -1: positive rolls left; the airframe has none, Grant 2009,
p. 47, but the thesis's AVL trims use one, pp. 64, 79); the ``horizontal tail``
(YDUPLICATE) with the ``elevator``; the ``vertical tail`` with the ``rudder`` (hinge vector
0 0 -1: positive trailing edge left).  The fuselage is left out, as the thesis advises for
AVL (p. 51).  The moment reference point is the fixed cg
(:func:`flightdyn.morphing.mass.reference_cg`) for every configuration (pp. 66-67).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..aero.vlm.geometry import Control, Geometry, Section, Surface, naca4
from .planform import Planform, planform
from .vehicle import Vehicle, parse_config, vehicle as _bundled


def _counts(y: np.ndarray, target: float) -> list[int]:
    """Vortices per section interval: about ``target`` wide, at least one; an interval
    that spans the centreline gets an odd count (no trailing leg on the plane of the fin)."""
    n = []
    for y1, y2 in zip(y[:-1], y[1:]):
        k = max(1, int(round((y2 - y1) / target)))
        if y1 < -1e-9 and y2 > 1e-9 and k % 2 == 0:
            k += 1
        n.append(k)
    return n


def wing_surface(v: Vehicle, p: Planform) -> Surface:
    """The wing as one lattice surface from tip to tip, with the ailerons on the outboard sections.

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle
    p : flightdyn.morphing.planform.Planform
        The planform at the configuration.

    Returns
    -------
    flightdyn.aero.vlm.Surface
    """
    W = v.wing
    st = p.stations()
    n = _counts(st[:, 0], W.strip_width) + [None]
    camber = naca4(W.naca)
    yel_r, yel_l = p.right.elbow[1], p.left.elbow[1]
    secs = []
    for (y, x, c), ns in zip(st, n):
        controls = ()
        if y >= yel_r - 1e-9:
            controls = (Control("aileron", gain=1.0, x_hinge=W.aileron_hinge, sgn_dup=-1.0),)
        elif y <= yel_l + 1e-9:
            controls = (Control("aileron", gain=-1.0, x_hinge=W.aileron_hinge, sgn_dup=-1.0),)
        secs.append(
            Section(
                leading_edge=(float(x), float(y), W.z),
                chord=float(c),
                incidence=W.incidence,
                camber=camber,
                n_span=ns,
                s_space=1.0,
                controls=controls,
            )
        )
    return Surface(name="wing", sections=tuple(secs), n_chord=W.n_chord, c_space=1.0, component=1)


def tail_surfaces(v: Vehicle) -> tuple[Surface, Surface]:
    """The horizontal tail (with the elevator, YDUPLICATE) and the vertical tail (with the rudder).

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle

    Returns
    -------
    tuple of flightdyn.aero.vlm.Surface
    """
    H, V = v.htail, v.vtail
    flat = naca4("0000")
    el = (Control("elevator", gain=1.0, x_hinge=H.hinge, sgn_dup=1.0),)
    ht = Surface(
        name="horizontal tail",
        n_chord=H.n_chord,
        c_space=1.0,
        y_duplicate=0.0,
        component=2,
        sections=(
            Section((H.x_le, 0.0, H.z), H.chord, H.incidence, flat, H.n_span, 1.0, el),
            Section((H.x_le, 0.5 * H.span, H.z), H.chord, H.incidence, flat, None, 1.0, el),
        ),
    )
    ru = (Control("rudder", gain=1.0, x_hinge=V.hinge, hinge_vector=(0.0, 0.0, -1.0), sgn_dup=1.0),)
    vt = Surface(
        name="vertical tail",
        n_chord=V.n_chord,
        c_space=1.0,
        component=3,
        sections=(
            Section((V.x_le, 0.0, V.z), V.chord, 0.0, flat, V.n_span, 0.0, ru),
            Section((V.x_le, 0.0, V.z + V.span), V.chord, 0.0, flat, None, 0.0, ru),
        ),
    )
    return ht, vt


def lattice_geometry(config, v: Vehicle | None = None, xyz_ref=None) -> Geometry:
    """The vortex-lattice geometry of a configuration.

    Parameters
    ----------
    config : sequence of 4 float or mapping
        mu1..mu4 [rad].
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    xyz_ref : sequence of 3 float, optional
        The moment reference point (AVL axes) [m]; the fixed cg by default.

    Returns
    -------
    flightdyn.aero.vlm.Geometry
        With Sref, Cref, Bref of that configuration.

    Examples
    --------
    >>> from flightdyn.morphing import lattice_geometry
    >>> g = lattice_geometry([0.0, 0.0, 0.0, 0.0])
    >>> [s.name for s in g.surfaces], round(g.bref, 3)
    (['wing', 'horizontal tail', 'vertical tail'], 0.804)
    """
    v = v or _bundled()
    p = planform(v, config)
    if xyz_ref is None:
        from .mass import reference_cg

        xyz_ref = reference_cg(v, axes="avl")
    deg = [round(math.degrees(m), 6) for m in p.config]
    title = f"{v.name} mu = {deg[0]:g}/{deg[1]:g}/{deg[2]:g}/{deg[3]:g} deg"
    return Geometry(
        surfaces=(wing_surface(v, p), *tail_surfaces(v)),
        sref=p.area,
        cref=p.chord,
        bref=p.span,
        xyz_ref=tuple(float(c) for c in xyz_ref),
        title=title,
        source=f"{v.name} (flightdyn.morphing)",
    )


# ----------------------------------------------------------------------------- AVL file
def _f(x: float) -> str:
    s = f"{x:.9g}"
    return "0" if s in ("-0", "0") else s


def avl_text(geom: Geometry, comments: tuple[str, ...] = ()) -> str:
    """The AVL 3.x geometry file of a geometry.

    The features this package's morphing geometry uses: sections with NACA mean lines,
    controls, YDUPLICATE, COMPONENT, per-section spacing.

    Parameters
    ----------
    geom : flightdyn.aero.vlm.Geometry
    comments : tuple of str, optional
        Comment lines after the title.

    Returns
    -------
    str
        The file's text; lengths in the geometry's unit (metres here).

    Examples
    --------
    >>> from flightdyn.morphing import avl_text, lattice_geometry
    >>> avl_text(lattice_geometry([0.0, 0.0, 0.0, 0.0])).splitlines()[0]
    'morphing-mav mu = 0/0/0/0 deg'
    """
    out = [geom.title or "flightdyn geometry"]
    out += [f"# {c}" for c in comments]
    out += [
        "#Mach",
        _f(geom.mach),
        "#IYsym IZsym Zsym",
        f"{geom.iysym} {geom.izsym} {_f(geom.zsym)}",
        "#Sref Cref Bref",
        f"{_f(geom.sref)} {_f(geom.cref)} {_f(geom.bref)}",
        "#Xref Yref Zref",
        " ".join(_f(c) for c in geom.xyz_ref),
    ]
    if geom.cdp:
        out += ["#CDp", _f(geom.cdp)]
    for srf in geom.surfaces:
        out += [
            "#" + "=" * 70,
            "SURFACE",
            srf.name,
            "#Nchord Cspace" + (" Nspan Sspace" if srf.n_span else ""),
            f"{srf.n_chord} {_f(srf.c_space)}" + (f" {srf.n_span} {_f(srf.s_space)}" if srf.n_span else ""),
        ]
        if srf.component is not None:
            out += ["COMPONENT", str(srf.component)]
        if srf.y_duplicate is not None:
            out += ["YDUPLICATE", _f(srf.y_duplicate)]
        for sec in srf.sections:
            x, y, z = sec.leading_edge
            line = f"{_f(x)} {_f(y)} {_f(z)} {_f(sec.chord)} {_f(math.degrees(sec.incidence))}"
            if sec.n_span is not None:
                line += f" {sec.n_span} {_f(sec.s_space)}"
            out += ["#Xle Yle Zle Chord Ainc" + (" Nspan Sspace" if sec.n_span is not None else ""), "SECTION", line]
            if sec.camber.analytic is not None and sec.camber.name.startswith("NACA "):
                out += ["NACA", sec.camber.name.split()[1]]
            for c in sec.controls:
                hv = " ".join(_f(h) for h in c.hinge_vector)
                out += [
                    "#name gain Xhinge XYZhvec SgnDup",
                    "CONTROL",
                    f"{c.name} {_f(c.gain)} {_f(c.x_hinge)} {hv} {_f(c.sgn_dup)}",
                ]
    return "\n".join(out) + "\n"


def write_avl(config, path: str | Path, v: Vehicle | None = None) -> Path:
    """Write a configuration as an AVL file that AVL (and :func:`flightdyn.aero.vlm.read_avl`) reads.

    Parameters
    ----------
    config : sequence of 4 float or mapping
        mu1..mu4 [rad].
    path : str or pathlib.Path
        The file (its folder is made).
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    v = v or _bundled()
    geom = lattice_geometry(config, v)
    deg = [math.degrees(m) for m in parse_config(config, unit="rad", joint_range=v.joint_range, field="config")]
    comments = (
        f"{v.name}: multi-joint morphing MAV written by flightdyn (flightdyn.morphing.write_avl)",
        (
            "after Grant, Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft, M.S. thesis, "
            "University of Florida, 2009"
        ),
        (
            "sweep mu1..mu4 = " + ", ".join(f"{d:g}" for d in deg) + " deg (right inboard, right outboard "
            "relative to inboard, left inboard, left outboard relative to inboard; + swept back)"
        ),
        "axes: x aft, y right, z up; origin at the wing root leading edge; metres; Xref = fixed cg",
        "Sref = planform area, Cref = mean aerodynamic chord, Bref = spar tip to tip",
    )
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(avl_text(geom, comments), encoding="utf-8")
    return path
