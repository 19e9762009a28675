"""Wing planform of the multi-joint morphing MAV at any sweep set, and its reference span,
area and chord.

Rigid constant-chord sections turned about the shoulder and the elbow on the leading-edge
spar (the outboard angle relative to the inboard section), feather fans filling the gaps
behind the joints, the outline of their union cut into streamwise sections (Grant's thesis,
sec. 3.1.2); the reference quantities as an AVL model of the wing carries them.  The model
and the values chosen where the thesis is silent are in docs/morphing.md, "The geometry
model" and "Reference quantities and Table 3-1".  Coordinates: AVL geometry axes (x aft, y
right, z up), origin at the wing root leading edge on the centreline, metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .vehicle import Vehicle, parse_config

_ARC = 6  # points per feather fan
_MERGE = 1.0e-3  # m: outline vertices closer than this (spanwise) are merged
_TIP_CHORD = 0.02  # a pointed tip is cut where its chord falls to this fraction of the chord


def _rot(d: np.ndarray, lam: float) -> np.ndarray:
    """Rotate (x aft, y) offsets so that +y (a right-wing spar) sweeps back by ``lam``."""
    c, s = math.cos(lam), math.sin(lam)
    d = np.atleast_2d(d)
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)


@dataclass(frozen=True)
class SidePlanform:
    """One wing side (coordinates of the right wing; the left one is mirrored, y -> -y).

    Parameters
    ----------
    side : {'right', 'left'}
    inboard_sweep : float
        The inboard spar from the perpendicular to the fuselage [rad].
    outboard_sweep : float
        The outboard spar from the perpendicular, mu_in + mu_out [rad].
    shoulder, elbow, tip : ndarray
        (x, y) of the leading-edge joints and the tip, signed y of this side [m].
    pieces : dict
        Name -> (n, 2) polygon (x, y): centre, inboard, outboard, fans.
    stations : ndarray
        (k, 3): y (signed, from the centreline outward), x_le, chord [m].
    """

    side: str  # "right" or "left"
    inboard_sweep: float  # rad, inboard spar from the perpendicular to the fuselage
    outboard_sweep: float  # rad, outboard spar from the perpendicular (mu_in + mu_out)
    shoulder: np.ndarray  # (x, y) leading edge joints, signed y of this side
    elbow: np.ndarray
    tip: np.ndarray
    pieces: dict  # name -> (n, 2) polygon (x, y): centre, inboard, outboard, fans
    stations: np.ndarray  # (k, 3): y (signed, from the centreline outward), x_le, chord


def _side(v: Vehicle, mu_in: float, mu_out: float) -> tuple[dict, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Pieces (right-wing coordinates, y >= 0), joints, and the outline stations y, le, te."""
    W = v.wing
    w, a, L, c = W.shoulder_y, W.inboard_length, W.outboard_length, W.chord
    lam1, lam2 = mu_in, mu_in + mu_out
    S = np.array([0.0, w])
    centre = np.array([[0.0, 0.0], [0.0, w], [c, w], [c, 0.0]])
    inboard = S + _rot(np.array([[0.0, 0.0], [0.0, a], [c, a], [c, 0.0]]), lam1)
    E = inboard[1].copy()
    outboard = E + _rot(np.array([[0.0, 0.0], [0.0, L], [c, L], [c, 0.0]]), lam2)
    T = outboard[1].copy()
    pieces = {"centre": centre, "inboard": inboard, "outboard": outboard}
    if W.feathers:
        # an edge along (cos lam, -sin lam) leaves the joint at angle -lam from aft (toward +y)
        if lam1 < 0.0:  # shoulder: between the pod's edge (aft) and the inboard root
            th = np.linspace(0.0, -lam1, _ARC + 1)
            pieces["shoulder fan"] = np.vstack([S, S + c * np.stack([np.cos(th), np.sin(th)], axis=1)])
        if lam2 < lam1:  # elbow: between the inboard tip and the outboard root
            th = np.linspace(-lam1, -lam2, _ARC + 1)
            pieces["elbow fan"] = np.vstack([E, E + c * np.stack([np.cos(th), np.sin(th)], axis=1)])
    polys = list(pieces.values())
    # outline breakpoints: every vertex and every crossing of two edges (y >= 0)
    edges = [(P[i], P[(i + 1) % len(P)]) for P in polys for i in range(len(P))]
    ys = [0.0] + [p[1] for P in polys for p in P]
    for i in range(len(edges)):
        p1, p2 = edges[i]
        for j in range(i + 1, len(edges)):
            q1, q2 = edges[j]
            d1, d2 = p2 - p1, q2 - q1
            den = d1[0] * d2[1] - d1[1] * d2[0]
            if abs(den) < 1e-15:
                continue
            r = q1 - p1
            t = (r[0] * d2[1] - r[1] * d2[0]) / den
            u = (r[0] * d1[1] - r[1] * d1[0]) / den
            if -1e-12 <= t <= 1 + 1e-12 and -1e-12 <= u <= 1 + 1e-12:
                ys.append(p1[1] + t * d1[1])
    ys = np.unique(np.round(np.array([y for y in ys if y >= -1e-12]), 12))
    ys[0] = max(ys[0], 0.0)
    lo, hi = _envelope(polys, ys)
    keep = np.isfinite(lo)
    return pieces, (S, E, T), ys[keep], lo[keep], hi[keep]


def _envelope(polys, ys: np.ndarray):
    """Leading (min x) and trailing (max x) edge of the union of convex polygons at each y."""
    lo = np.full(ys.shape, np.inf)
    hi = np.full(ys.shape, -np.inf)
    tol = 1e-12
    for P in polys:
        n = len(P)
        for i in range(n):
            a, b = P[i], P[(i + 1) % n]
            ymin, ymax = min(a[1], b[1]), max(a[1], b[1])
            on = (ys >= ymin - tol) & (ys <= ymax + tol)
            if not np.any(on):
                continue
            if abs(b[1] - a[1]) < tol:  # streamwise edge: both ends
                x1, x2 = min(a[0], b[0]), max(a[0], b[0])
                lo = np.where(on, np.minimum(lo, x1), lo)
                hi = np.where(on, np.maximum(hi, x2), hi)
            else:
                t = np.clip((ys - a[1]) / (b[1] - a[1]), 0.0, 1.0)
                x = a[0] + t * (b[0] - a[0])
                lo = np.where(on, np.minimum(lo, x), lo)
                hi = np.where(on, np.maximum(hi, x), hi)
    return lo, hi


def _simplify(y, lo, hi, required, chord):
    """Drop outline vertices on straight runs and merge near-coincident ones; cut a pointed
    tip where its chord is ``_TIP_CHORD`` of the chord."""
    y, lo, hi = list(y), list(lo), list(hi)
    # pointed tip (zero chord at the outermost vertex): cut it where the chord is small
    if hi[-1] - lo[-1] < _TIP_CHORD * chord and len(y) > 1:
        c1, c2 = hi[-2] - lo[-2], hi[-1] - lo[-1]
        t = (c1 - _TIP_CHORD * chord) / (c1 - c2) if c1 > _TIP_CHORD * chord else 0.0
        t = min(max(t, 0.0), 1.0)
        y[-1] = y[-2] + t * (y[-1] - y[-2])
        lo[-1] = lo[-2] + t * (lo[-1] - lo[-2])
        hi[-1] = hi[-2] + t * (hi[-1] - hi[-2])
        if y[-1] - y[-2] < _MERGE:
            del y[-1], lo[-1], hi[-1]
    req = [any(abs(yy - r) < 1e-12 for r in required) or k in (0, len(y) - 1) for k, yy in enumerate(y)]
    # merge near-coincident vertices (keep the required one, else the first)
    out = [0]
    for k in range(1, len(y)):
        if y[k] - y[out[-1]] < _MERGE:
            if req[k] and not req[out[-1]]:
                out[-1] = k
            continue
        out.append(k)
    y, lo, hi, req = ([seq[k] for k in out] for seq in (y, lo, hi, req))
    # drop vertices where both edges run straight through
    k = 1
    while k < len(y) - 1:
        if not req[k]:
            t = (y[k] - y[k - 1]) / (y[k + 1] - y[k - 1])
            if (
                abs(lo[k] - (lo[k - 1] + t * (lo[k + 1] - lo[k - 1]))) < 1e-10
                and abs(hi[k] - (hi[k - 1] + t * (hi[k + 1] - hi[k - 1]))) < 1e-10
            ):
                del y[k], lo[k], hi[k], req[k]
                continue
        k += 1
    return np.array(y), np.array(lo), np.array(hi) - np.array(lo)


def side_planform(v: Vehicle, mu_in: float, mu_out: float, side: str = "right") -> SidePlanform:
    """One wing side at its two sweep angles.

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle
    mu_in : float
        The inboard angle [rad], positive swept back.
    mu_out : float
        The outboard angle relative to the inboard section [rad].
    side : {'right', 'left'}, optional

    Returns
    -------
    SidePlanform
    """
    pieces, (S, E, T), ys, lo, hi = _side(v, mu_in, mu_out)
    y, le, ch = _simplify(ys, lo, hi, (0.0, S[1], E[1], T[1]), v.wing.chord)
    sg = 1.0 if side == "right" else -1.0
    flip = np.array([1.0, sg])
    return SidePlanform(
        side=side,
        inboard_sweep=mu_in,
        outboard_sweep=mu_in + mu_out,
        shoulder=S * flip,
        elbow=E * flip,
        tip=T * flip,
        pieces={k: P * flip for k, P in pieces.items()},
        stations=np.stack([sg * y, le, ch], axis=1),
    )


@dataclass(frozen=True)
class Planform:
    """The wing at one configuration, with its reference quantities (SI); made by :func:`planform`.

    Parameters
    ----------
    config : tuple of 4 float
        mu1..mu4 [rad].
    right, left : SidePlanform
    span : float
        Tip to tip of the leading-edge spar [m].
    area : float
        The projected area [m^2].
    chord : float
        The mean aerodynamic chord [m].
    mac_le_x : float
        x of the MAC's leading edge [m].
    mac_y : float
        |y| of the MAC station (mean of both sides) [m].
    """

    config: tuple[float, float, float, float]  # rad
    right: SidePlanform
    left: SidePlanform
    span: float
    area: float
    chord: float  # mean aerodynamic chord
    mac_le_x: float  # x of the MAC's leading edge
    mac_y: float  # |y| of the MAC station (mean of both sides)

    def outline(self) -> np.ndarray:
        """The closed outline of the whole wing.

        Returns
        -------
        ndarray
            (n, 2) x, y: the leading edge from the left tip to the right tip, then the
            trailing edge back [m].
        """
        st = self.stations()
        le = st[:, [1, 0]]
        te = np.stack([st[:, 1] + st[:, 2], st[:, 0]], axis=1)[::-1]
        return np.vstack([le, te, le[:1]])

    def stations(self) -> np.ndarray:
        """The lattice's sections.

        Returns
        -------
        ndarray
            (k, 3): y ascending (left tip to right tip), x_le, chord [m].
        """
        L = self.left.stations[::-1]
        R = self.right.stations
        mid_c = max(L[-1, 2], R[0, 2])
        st = np.vstack([L[:-1], [[0.0, 0.0, mid_c]], R[1:]])
        # the centreline station only where the outline bends there
        if len(st) > 2:
            i = len(L) - 1
            y0, y1, y2 = st[i - 1, 0], st[i, 0], st[i + 1, 0]
            t = (y1 - y0) / (y2 - y0)
            if all(abs(st[i, k] - (st[i - 1, k] + t * (st[i + 1, k] - st[i - 1, k]))) < 1e-10 for k in (1, 2)):
                st = np.delete(st, i, axis=0)
        return st

    def to_dict(self) -> dict:
        """The planform as JSON writes it (``flightdyn geometry --json``): span, chord, area,
        MAC, both sides with their joints and pieces, the sections and the outline (SI; the
        sweeps in degrees)."""

        def side(s: SidePlanform):
            return {
                "inboard_sweep_deg": math.degrees(s.inboard_sweep),
                "outboard_sweep_deg": math.degrees(s.outboard_sweep),
                "shoulder": s.shoulder.tolist(),
                "elbow": s.elbow.tolist(),
                "tip": s.tip.tolist(),
                "pieces": {k: P.tolist() for k, P in s.pieces.items()},
            }

        st = self.stations()
        return {
            "span": self.span,
            "chord": self.chord,
            "area": self.area,
            "mac": {"chord": self.chord, "x_le": self.mac_le_x, "y": self.mac_y},
            "right": side(self.right),
            "left": side(self.left),
            "sections": {"y": st[:, 0].tolist(), "x_le": st[:, 1].tolist(), "chord": st[:, 2].tolist()},
            "outline": self.outline().tolist(),
        }


def _integrals(st: np.ndarray):
    """Exact area, integral of c^2 and of c x_le and c y over a piecewise-linear outline."""
    y, x, c = st[:, 0], st[:, 1], st[:, 2]
    dy = np.diff(y)
    c1, c2, x1, x2 = c[:-1], c[1:], x[:-1], x[1:]
    S = np.sum(dy * (c1 + c2) / 2)
    C2 = np.sum(dy * (c1 * c1 + c1 * c2 + c2 * c2) / 3)
    CX = np.sum(dy * (c1 * (2 * x1 + x2) + c2 * (x1 + 2 * x2)) / 6)
    ay = np.abs(y)
    y1, y2 = ay[:-1], ay[1:]
    CY = np.sum(dy * (c1 * (2 * y1 + y2) + c2 * (y1 + 2 * y2)) / 6)
    return S, C2, CX, CY


def planform(v: Vehicle, config) -> Planform:
    """The wing at a configuration.

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle
    config : sequence of 4 float or mapping
        mu1..mu4 [rad], or a mapping of them; checked against the joint range.

    Returns
    -------
    Planform

    Examples
    --------
    >>> import math
    >>> from flightdyn.morphing import planform, vehicle
    >>> p = planform(vehicle(), [0.0, 0.0, math.radians(15), math.radians(15)])
    >>> round(p.span, 4), round(p.area, 4), round(p.chord, 4)
    (0.7683, 0.0912, 0.1219)
    """
    mu = parse_config(config, unit="rad", joint_range=v.joint_range, field="config")
    R = side_planform(v, mu[0], mu[1], "right")
    L = side_planform(v, mu[2], mu[3], "left")
    span = float(R.tip[1] - L.tip[1])
    tmp = Planform(mu, R, L, span, 0.0, 0.0, 0.0, 0.0)
    S, C2, CX, CY = _integrals(tmp.stations())
    return Planform(mu, R, L, span, float(S), float(C2 / S), float(CX / S), float(CY / S))


def reference(v: Vehicle, config) -> dict:
    """The reference quantities of the wing at a configuration.

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle
    config : sequence of 4 float or mapping
        mu1..mu4 [rad].

    Returns
    -------
    dict
        ``span`` [m], ``chord`` [m] (the mean aerodynamic chord), ``area`` [m^2].

    Examples
    --------
    >>> from flightdyn.morphing import reference, vehicle
    >>> round(reference(vehicle(), [0, 0, 0, 0])["span"], 3)
    0.804
    """
    p = planform(v, config)
    return {"span": p.span, "chord": p.chord, "area": p.area}
