"""Horizontal tail in steady spin (TM-4009 eqs. 39-45).

Usage::

    from flightdyn.aero.spin import htail
    eta = htail.tail_efficiency(ap, ap.tail(5), np.radians(25.0))
    co = htail.strip_coefficients(ap, ap.tail(4), alpha[:, None], omega[None, :])

Strip theory exactly as for the wing (eqs. 39-43, see :mod:`.wing`) on the exposed tail
panels (outboard of the fuselage half-width at the tail), times the tail efficiency
eta_H = q_H/q_inf, and the rotational-flow increment of :func:`.rotational_flow.htail_increment`
(eqs. 44-45).  The section data are the wing's (the paper's assumption: aspect ratio and
section differences ignored).

Tail efficiency (Fig. 10, ref. 19).  The wake of the stalled wing is bounded by the straight
lines from the wing's leading and trailing edges along the local flow, which in body axes
runs aft and up at the angle alpha.  eta_H = 0 when the tail's chord plane point (x_H, z_H)
lies inside that band, 1 when outside; a 10 % of chord blend avoids a jump.  Below the
wing stall the wing has no separated wake and eta_H = 1 (the attached-flow downwash is not
modelled: this is a spin model).  With model A's positions this reproduces the paper's
statements: tails 3 and 4 out of the wake above 20 deg; the T-tail (tail 5) in it near
20-26 deg and out of it from 30 deg.
"""

from __future__ import annotations

import numpy as np

from . import rotational_flow, wing
from .geometry import SpinAirplane, TailConfig


def tail_efficiency(ap: SpinAirplane, tail: TailConfig, alpha):
    """eta_H in [0, 1] at alpha [rad] from the wing-wake band (see module doc)."""
    alpha = np.asarray(alpha, float)
    w, h = ap.wing, ap.htail
    x_le_w, x_te_w = w.x_le_root, w.x_le_root - w.root_chord
    zw = ap.wing_z
    xh = h.x_le_root - 0.25 * h.root_chord  # tail quarter chord, x = -l_H
    zh = tail.htail_z
    # normal to the flow direction d = (-cos a, -sin a) in (x, z)
    nx, nz = np.sin(alpha), -np.cos(alpha)
    s_le = x_le_w * nx + zw * nz
    s_te = x_te_w * nx + zw * nz
    s_h = xh * nx + zh * nz
    lo, hi = np.minimum(s_le, s_te), np.maximum(s_le, s_te)
    blend = 0.1 * h.mac
    depth = np.minimum(s_h - lo, hi - s_h)  # > 0 inside the band
    inside = np.clip(0.5 + depth / blend, 0.0, 1.0)
    stalled = alpha > w.section.alpha_stall
    return np.where(stalled, 1.0 - inside, 1.0)


def strip_coefficients(ap: SpinAirplane, tail: TailConfig, alpha, omega, strips: int | None = None) -> dict:
    """Horizontal-tail strip theory (H), times eta_H."""
    eta = tail_efficiency(ap, tail, alpha)
    return wing.strip_coefficients(ap.htail, ap, alpha, omega, strips=strips, eta=eta)


def rotational_increment(ap: SpinAirplane, tail: TailConfig, alpha, omega) -> dict:
    """Horizontal-tail rotational-flow increment (H_rot), times eta_H."""
    eta = tail_efficiency(ap, tail, alpha)
    return rotational_flow.htail_increment(ap, alpha, omega, eta_H=eta)
