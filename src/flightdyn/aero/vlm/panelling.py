"""The lattice of a :class:`~flightdyn.aero.vlm.geometry.Geometry`: horseshoe vortices,
control points and normals, placed as AVL 3.36 places them.

:func:`panel` turns the geometry into a :class:`Lattice` (arrays in AVL's geometry axes);
:func:`spanwise_spacing` and :func:`chordwise_spacing` are AVL's spacing rules.  The
conventions and how they were measured are in ``docs/vlm.md`` ("Panelling").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import GeometryError
from .geometry import DEG, Geometry, Surface


# ----------------------------------------------------------------------------- spacing
def _blend_weights(space: float) -> tuple[float, float, float]:
    """Weights (equal, cosine, sine) of AVL's blended spacing parameter (primer table)."""
    a = abs(space)
    if a <= 1.0:
        return 1.0 - a, a, 0.0
    if a <= 2.0:
        return 0.0, 2.0 - a, a - 1.0
    return a - 2.0, 0.0, 3.0 - a


def spanwise_spacing(n: int, space: float) -> tuple[np.ndarray, np.ndarray]:
    """AVL's spanwise spacing: strip edges and control-point stations.

    F(t) = w_eq t + w_cos (1 - cos(pi t))/2 + w_sin S(t), S = 1 - cos(pi t/2) for sine
    (+2) and sin(pi t/2) for -sine (-2) (AVL primer, spacing table); edges at F(k/n),
    control points at F((k - 1/2)/n) (measured from AVL 3.36 via optvl).

    Parameters
    ----------
    n : int
        Number of strips.
    space : float
        AVL spacing parameter, -3..3 (0 equal, 1 cosine, 2 sine, -2 -sine, blends between).

    Returns
    -------
    edges : numpy.ndarray
        (n + 1,) strip edges as fractions 0..1.
    stations : numpy.ndarray
        (n,) control-point stations.

    Examples
    --------
    >>> e, c = spanwise_spacing(4, 0.0)
    >>> e.tolist(), c.tolist()
    ([0.0, 0.25, 0.5, 0.75, 1.0], [0.125, 0.375, 0.625, 0.875])
    """
    weq, wcos, wsin = _blend_weights(space)

    def F(t):
        s = (1.0 - np.cos(0.5 * np.pi * t)) if space >= 0 else np.sin(0.5 * np.pi * t)
        return weq * t + wcos * 0.5 * (1.0 - np.cos(np.pi * t)) + wsin * s

    k = np.arange(n + 1) / n
    return F(k), F((np.arange(n) + 0.5) / n)


def chordwise_spacing(n: int, space: float, claf=1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """AVL's chordwise spacing: panel edges, bound vortices and control points.

    Equal: vortex at 1/4 and control point at 3/4 of each panel.  Cosine: x = (1-cos th)/2
    with th = pi/(4n+2) times (4i+2) for the vortex and (4i+4) for the control point
    (i = 0..n-1), interior edges at (4i+1).  Sine: x = 1 - cos(phi), phi = (pi/2)/(4n+1)
    times the same integers.  -Sine: x = sin(phi) with vortex (4i+1), control (4i+3) and
    edges 4i.  Intermediate parameters blend linearly (AVL primer; positions measured
    from AVL 3.36 through optvl 2.5, which they reproduce to 1e-6).  ``claf`` (AVL CLAF,
    scalar or per strip) scales the vortex-to-control-point offset in each distribution's
    own parameter (th, phi or x), so the control points come out with shape (..., n).

    Parameters
    ----------
    n : int
        Number of chordwise vortices.
    space : float
        AVL spacing parameter, -3..3.
    claf : float or array_like, optional
        AVL CLAF, scalar or per strip.

    Returns
    -------
    edges : numpy.ndarray
        (n + 1,) panel edges as chord fractions.
    vortices : numpy.ndarray
        (n,) bound-vortex chord fractions.
    controls : numpy.ndarray
        (..., n) control-point chord fractions (the shape of ``claf`` first).

    Examples
    --------
    >>> e, v, c = chordwise_spacing(2, 0.0)
    >>> v.tolist(), c.tolist()
    ([0.125, 0.625], [0.375, 0.875])
    """
    weq, wcos, wsin = _blend_weights(space)
    k = np.asarray(claf, dtype=float)[..., None]
    i = np.arange(n)
    eq = (np.arange(n + 1) / n, (i + 0.25) / n, (i + 0.25) / n + k * 0.5 / n)
    dth = np.pi / (4 * n + 2)
    fc = lambda th: 0.5 * (1 - np.cos(th))
    cos_ = (
        np.concatenate([[0.0], fc((4 * i[1:] + 1) * dth), [1.0]]),
        fc((4 * i + 2) * dth),
        fc((4 * i + 2 + 2 * k) * dth),
    )
    dph = 0.5 * np.pi / (4 * n + 1)
    if space >= 0:
        fs = lambda ph: 1 - np.cos(ph)
        sin_ = (
            np.concatenate([[0.0], fs((4 * i[1:] + 1) * dph), [1.0]]),
            fs((4 * i + 2) * dph),
            fs((4 * i + 2 + 2 * k) * dph),
        )
    else:
        fs = np.sin
        sin_ = (np.concatenate([fs(4 * i * dph), [1.0]]), fs((4 * i + 1) * dph), fs((4 * i + 1 + 2 * k) * dph))
    edges, xv, xc = (weq * a + wcos * b + wsin * c for a, b, c in zip(eq, cos_, sin_))
    return edges, xv, xc


# ----------------------------------------------------------------------------- lattice
@dataclass(frozen=True)
class Lattice:
    """Horseshoe vortices of a configuration (arrays, geometry axes, file length unit),
    made by :func:`panel`.

    Per element (N): ``rv1``, ``rv2`` bound-vortex ends, ``rc`` control point, ``normal``
    (tangency normal at zero deflection), ``strip`` index, ``dcontrol`` (N, ncontrol)
    deflection weight in rad per unit control, ``hinge`` (N, ncontrol, 3) unit hinge axes,
    ``component`` index (surfaces sharing one see no core), ``corners`` (N, 4, 3) panel
    outline for plots.  Per strip (S): ``strip_le`` (S, 2, 3) LE edge points, ``strip_chord``,
    ``strip_width``, ``strip_surface`` index.  ``images``: (mirror axis, plane, sign) tuples.
    """

    rv1: np.ndarray
    rv2: np.ndarray
    rc: np.ndarray
    normal: np.ndarray
    strip: np.ndarray
    surface: np.ndarray
    component: np.ndarray
    dcontrol: np.ndarray
    hinge: np.ndarray
    corners: np.ndarray
    strip_le: np.ndarray
    strip_chord: np.ndarray
    strip_width: np.ndarray
    strip_surface: np.ndarray
    surface_names: tuple[str, ...]
    control_names: tuple[str, ...]
    loaded: np.ndarray  # per element: counts in the totals (not NOLOAD)
    sees_freestream: np.ndarray  # per element: False for NOALBE
    rv: np.ndarray  # force point on each bound leg, at the control point's station
    strip_cp: np.ndarray  # (S, 3) strip LE at the control-point station (Trefftz points)
    images: tuple[tuple[int, float, float], ...] = ()

    @property
    def n(self) -> int:
        """The number of horseshoe vortices."""
        return int(self.rv1.shape[0])


def _check_surface(srf: Surface, geom: Geometry) -> None:
    where = srf.where or geom.source or "geometry"
    if len(srf.sections) < 2:
        raise GeometryError(
            file=where,
            field=f"surface '{srf.name}'",
            value=f"{len(srf.sections)} section(s)",
            expected="at least two SECTIONs (root and tip)",
        )
    if srf.n_chord < 1:
        raise GeometryError(
            file=where,
            field=f"surface '{srf.name}'.Nchord",
            value=srf.n_chord,
            expected="a positive number of chordwise vortices",
        )
    for sec in srf.sections:
        w = sec.where or where
        vals = list(sec.leading_edge) + [sec.chord, sec.incidence]
        if not all(math.isfinite(v) for v in vals):
            raise GeometryError(file=w, field=f"surface '{srf.name}' section", value=vals, expected="finite numbers")
        if not sec.chord > 0.0:
            raise GeometryError(
                file=w,
                field=f"surface '{srf.name}' section chord",
                value=sec.chord,
                expected="a chord > 0 (zero chord gives a singular system)",
            )
    for a, b in zip(srf.sections[:-1], srf.sections[1:]):
        d = np.subtract(b.leading_edge, a.leading_edge)
        if math.hypot(d[1], d[2]) <= 1e-9 * max(1.0, a.chord):
            raise GeometryError(
                file=b.where or where,
                field=f"surface '{srf.name}' section",
                value=tuple(b.leading_edge),
                expected="a section at a different spanwise (y, z) position from the previous "
                "one (coincident sections give zero-span strips)",
            )
        if srf.n_span is None and (a.n_span is None or a.n_span < 1):
            raise GeometryError(
                file=a.where or where,
                field=f"surface '{srf.name}' section Nspan",
                value=a.n_span,
                expected="Nspan >= 1 on the section or on the SURFACE line",
            )
    if srf.y_duplicate is not None:
        ys = np.array([s.leading_edge[1] for s in srf.sections]) - srf.y_duplicate
        if ys.min() < -1e-9 * geom.bref and ys.max() > 1e-9 * geom.bref:
            raise GeometryError(
                file=where,
                field=f"surface '{srf.name}'",
                value=f"y from {ys.min() + srf.y_duplicate:g} to {ys.max() + srf.y_duplicate:g}",
                expected=f"a surface on one side of its YDUPLICATE plane y = {srf.y_duplicate:g} "
                "(it crosses the plane and would overlap its own image)",
            )
    if geom.iysym != 0:
        ys = np.array([s.leading_edge[1] for s in srf.sections])
        if ys.min() < -1e-9 * geom.bref:
            raise GeometryError(
                file=where,
                field=f"surface '{srf.name}'",
                value=f"y down to {ys.min():g}",
                expected="only the y >= 0 half when iYsym is set (the image supplies the rest)",
            )


def _strip_fractions(srf: Surface) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """Per section interval: (interval index, edge fractions, control fractions)."""
    secs = srf.sections
    if srf.n_span is None:
        return [(j, *spanwise_spacing(int(a.n_span), a.s_space)) for j, a in enumerate(secs[:-1])]
    # Surface-level spacing over the whole surface (by y-z arc length of the LEs), with
    # the nearest edge moved onto each interior section ("fudged as needed to ensure that
    # a point falls exactly on the section location", AVL primer rule 2).
    le = np.array([s.leading_edge for s in secs], dtype=float)
    seg = np.hypot(np.diff(le[:, 1]), np.diff(le[:, 2]))
    s_sec = np.concatenate([[0.0], np.cumsum(seg)]) / seg.sum()
    edges, ctrl = spanwise_spacing(int(srf.n_span), srf.s_space)
    knot = [0]
    for s in s_sec[1:-1]:
        k = int(np.argmin(np.abs(edges - s)))
        k = min(max(k, knot[-1] + 1), len(edges) - 2)
        knot.append(k)
    knot.append(len(edges) - 1)
    out = []
    for j in range(len(secs) - 1):
        k0, k1 = knot[j], knot[j + 1]
        if k1 <= k0:
            raise GeometryError(
                file=srf.where,
                field=f"surface '{srf.name}' Nspan",
                value=srf.n_span,
                expected=f"more spanwise vortices than section intervals ({len(secs) - 1})",
            )
        e = edges[k0 : k1 + 1]
        c = ctrl[k0:k1]
        span = e[-1] - e[0]
        out.append((j, (e - e[0]) / span, (c - e[0]) / span))
    return out


def _surface_elements(srf: Surface, isurf: int, control_names: tuple[str, ...]) -> dict:
    """Elements of one (non-duplicated) surface as arrays."""
    xe, xv, _ = chordwise_spacing(srf.n_chord, srf.c_space)
    nc = srf.n_chord
    ncon = len(control_names)
    out = {
        k: []
        for k in (
            "rv1",
            "rv2",
            "rv",
            "rc",
            "normal",
            "dcontrol",
            "hinge",
            "corners",
            "strip_le",
            "strip_cp",
            "strip_chord",
            "strip_width",
        )
    }
    xhat = np.array([1.0, 0.0, 0.0])
    for j, te, tc in _strip_fractions(srf):
        A, B = srf.sections[j], srf.sections[j + 1]
        la, lb = np.asarray(A.leading_edge, float), np.asarray(B.leading_edge, float)
        ca, cb = A.chord, B.chord
        le_e = la + te[:, None] * (lb - la)  # (ns+1, 3)
        ch_e = ca + te * (cb - ca)
        le_c = la + tc[:, None] * (lb - la)  # (ns, 3)
        ch_c = ca + tc * (cb - ca)
        wa = (1 - tc) * ca / ch_c  # chord weights (AVL interpolation)
        wb = tc * cb / ch_c
        claf = wa * A.claf + wb * B.claf
        xc = chordwise_spacing(nc, srf.c_space, claf)[2]  # (ns, nc) with CLAF shift
        ainc = wa * A.incidence + wb * B.incidence
        slope = wa[:, None] * A.camber.slope(xc) + wb[:, None] * B.camber.slope(xc)
        rv1 = le_e[:-1, None, :] + (xv[None, :, None] * ch_e[:-1, None, None]) * xhat
        rv2 = le_e[1:, None, :] + (xv[None, :, None] * ch_e[1:, None, None]) * xhat
        rc = le_c[:, None, :] + (xc[:, :, None] * ch_c[:, None, None]) * xhat
        # AVL applies Kutta-Joukowski at the point of the bound leg that lies at the
        # control point's spanwise station (measured through optvl), not at its midpoint
        fr = ((tc - te[:-1]) / (te[1:] - te[:-1]))[:, None, None]
        rvf = rv1 + fr * (rv2 - rv1)
        # spanwise unit vector of the strip in the y-z plane, and the untilted normal x^ s
        d = le_e[1:] - le_e[:-1]
        syz = np.stack([np.zeros(len(d)), d[:, 1], d[:, 2]], axis=-1)
        syz /= np.linalg.norm(syz, axis=-1, keepdims=True)
        n0 = np.cross(xhat, syz)
        th = ainc[:, None] - np.arctan(slope)  # (ns, nc)
        cvec = np.cos(th)[..., None] * xhat - np.sin(th)[..., None] * n0[:, None, :]
        nrm = np.cross(cvec, rv2 - rv1)
        nrm /= np.linalg.norm(nrm, axis=-1, keepdims=True)
        # controls: chord-weighted gain and hinge; weight = fraction of panel on the flap
        dcon = np.zeros(rv1.shape[:2] + (ncon,))
        hin = np.zeros(rv1.shape[:2] + (ncon, 3))
        ca_by_name = {c.name: c for c in A.controls}
        for cb_ in B.controls:
            if cb_.name not in ca_by_name:
                continue
            cA = ca_by_name[cb_.name]
            ic = control_names.index(cb_.name)
            gain = (1 - tc) * cA.gain + tc * cb_.gain  # gain: plain linear (as AVL)
            xh = wa * cA.x_hinge + wb * cb_.x_hinge
            p0, p1 = xe[:-1][None, :], xe[1:][None, :]
            ah = np.abs(xh)[:, None]
            if cA.x_hinge >= 0 and cb_.x_hinge >= 0:
                frac = np.clip((p1 - np.maximum(p0, ah)) / (p1 - p0), 0.0, 1.0)
            else:
                frac = np.clip((np.minimum(p1, ah) - p0) / (p1 - p0), 0.0, 1.0)
            hv = np.asarray(cA.hinge_vector, dtype=float)
            if np.linalg.norm(hv) == 0.0:
                ha = la + abs(cA.x_hinge) * ca * xhat
                hb = lb + abs(cb_.x_hinge) * cb * xhat
                hv = hb - ha
            hv = hv / np.linalg.norm(hv)
            dcon[:, :, ic] = frac * gain[:, None] * DEG
            hin[:, :, ic, :] = hv
        # panel outlines
        x0 = xe[:-1][None, :, None]
        x1 = xe[1:][None, :, None]
        c0 = ch_e[:-1, None, None]
        c1 = ch_e[1:, None, None]
        corners = np.stack(
            [
                le_e[:-1, None, :] + x0 * c0 * xhat,
                le_e[1:, None, :] + x0 * c1 * xhat,
                le_e[1:, None, :] + x1 * c1 * xhat,
                le_e[:-1, None, :] + x1 * c0 * xhat,
            ],
            axis=2,
        )
        out["rv1"].append(rv1.reshape(-1, 3))
        out["rv2"].append(rv2.reshape(-1, 3))
        out["rc"].append(rc.reshape(-1, 3))
        out["rv"].append(rvf.reshape(-1, 3))
        out["strip_cp"].append(le_c)
        out["normal"].append(nrm.reshape(-1, 3))
        out["dcontrol"].append(dcon.reshape(rv1.shape[0] * rv1.shape[1], ncon))
        out["hinge"].append(hin.reshape(rv1.shape[0] * rv1.shape[1], ncon, 3))
        out["corners"].append(corners.reshape(-1, 4, 3))
        out["strip_le"].append(np.stack([le_e[:-1], le_e[1:]], axis=1))
        out["strip_chord"].append(ch_c)
        out["strip_width"].append(np.hypot(d[:, 1], d[:, 2]))
    res = {k: np.concatenate(v, axis=0) for k, v in out.items()}
    res["nchord"] = nc
    return res


def _mirror(el: dict, y0: float, sgn: np.ndarray) -> dict:
    """YDUPLICATE image: reflect about y = y0, swap bound ends, mirror hinge, times -SgnDup."""

    def m(p):
        q = p.copy()
        q[..., 1] = 2 * y0 - q[..., 1]
        return q

    def mv(v):
        q = v.copy()
        q[..., 1] = -q[..., 1]
        return q

    out = dict(el)
    out["rv1"], out["rv2"] = m(el["rv2"]), m(el["rv1"])
    out["rc"] = m(el["rc"])
    out["rv"] = m(el["rv"])
    out["strip_cp"] = m(el["strip_cp"])
    out["normal"] = mv(el["normal"])
    out["hinge"] = mv(el["hinge"])
    out["dcontrol"] = -el["dcontrol"] * sgn[None, :]
    out["corners"] = m(el["corners"][:, ::-1, :])
    out["strip_le"] = m(el["strip_le"][:, ::-1, :])
    return out


def panel(geom: Geometry) -> Lattice:
    """Discretise a geometry into horseshoe vortices, as AVL does.

    Parameters
    ----------
    geom : Geometry
        The configuration; each surface is checked (at least two sections, positive
        chords, sections at distinct spanwise positions, spanwise counts given, no surface
        crossing its own YDUPLICATE plane or below y = 0 with iYsym set).

    Returns
    -------
    Lattice
        The elements of every surface and of its YDUPLICATE image, with the symmetry images.

    Raises
    ------
    GeometryError
        A geometry that cannot be panelled, naming the surface and the fix.

    Examples
    --------
    >>> from flightdyn.aero.vlm import Geometry, Section, Surface
    >>> wing = Surface("w", (Section((0, 0, 0), 1.0), Section((0, 5, 0), 1.0)), n_chord=4, n_span=10,
    ...                y_duplicate=0.0)
    >>> panel(Geometry((wing,), sref=10.0, cref=1.0, bref=10.0)).n
    80
    """
    if not geom.surfaces:
        raise GeometryError(file=geom.source or "geometry", field="surfaces", value=0, expected="at least one SURFACE")
    for name, v in (("Sref", geom.sref), ("Cref", geom.cref), ("Bref", geom.bref)):
        if not (math.isfinite(v) and v > 0):
            raise GeometryError(file=geom.source or "geometry", field=name, value=v, expected="a positive number")
    names = geom.control_names
    parts, strip_surface, surf_names, comps, loaded, albe = [], [], [], [], [], []
    next_comp = 1000
    for isurf, srf in enumerate(geom.surfaces):
        _check_surface(srf, geom)
        el = _surface_elements(srf, isurf, names)
        comp = srf.component if srf.component is not None else (next_comp := next_comp + 1)
        copies = [(srf.name, el)]
        if srf.y_duplicate is not None:
            sgn = np.ones(len(names))
            for sec in srf.sections:
                for c in sec.controls:
                    sgn[names.index(c.name)] = c.sgn_dup
            copies.append((srf.name + " (YDUP)", _mirror(el, srf.y_duplicate, sgn)))
        for nm, e in copies:
            k = len(surf_names)
            surf_names.append(nm)
            nstrip = e["strip_chord"].shape[0]
            parts.append((k, e))
            strip_surface.append(np.full(nstrip, k))
            comps.append(comp)
            loaded.append(not srf.noload)
            albe.append(not srf.noalbe)
    cat = lambda key: np.concatenate([e[key] for _, e in parts], axis=0)
    strip_ids, surf_ids, comp_ids, load_ids, albe_ids = [], [], [], [], []
    s0 = 0
    for k, e in parts:
        ns = e["strip_chord"].shape[0]
        strip_ids.append(np.repeat(np.arange(s0, s0 + ns), e["nchord"]))
        surf_ids.append(np.full(ns * e["nchord"], k))
        comp_ids.append(np.full(ns * e["nchord"], comps[k]))
        load_ids.append(np.full(ns * e["nchord"], loaded[k]))
        albe_ids.append(np.full(ns * e["nchord"], albe[k]))
        s0 += ns
    images = []
    if geom.iysym != 0:
        images.append((1, 0.0, -float(np.sign(geom.iysym))))
    if geom.izsym != 0:
        images.append((2, float(geom.zsym), -float(np.sign(geom.izsym))))
    if len(images) == 2:
        images.append((3, float(geom.zsym), float(np.sign(geom.iysym) * np.sign(geom.izsym))))
    return Lattice(
        rv1=cat("rv1"),
        rv2=cat("rv2"),
        rc=cat("rc"),
        normal=cat("normal"),
        rv=cat("rv"),
        strip_cp=cat("strip_cp"),
        strip=np.concatenate(strip_ids),
        surface=np.concatenate(surf_ids),
        component=np.concatenate(comp_ids),
        dcontrol=cat("dcontrol"),
        hinge=cat("hinge"),
        corners=cat("corners"),
        strip_le=cat("strip_le"),
        strip_chord=cat("strip_chord"),
        strip_width=cat("strip_width"),
        strip_surface=np.concatenate(strip_surface),
        surface_names=tuple(surf_names),
        control_names=names,
        loaded=np.concatenate(load_ids).astype(bool),
        sees_freestream=np.concatenate(albe_ids).astype(bool),
        images=tuple(images),
    )
