"""Wing in steady spin by strip theory (TM-4009 eqs. 1-12).

Usage::

    from flightdyn.aero.spin import wing
    co = wing.strip_coefficients(ap.wing, ap, alpha[:, None], omega[None, :])   # dict of arrays
    co["CN"], co["Cl"], co["Cm"], co["Cn"]

The airplane turns at Omega about the vertical spin axis through its cg, with the free
stream U along that axis (rotary-balance condition, zero sideslip and bank).  In body axes
Omega = Omega (cos alpha, 0, sin alpha); a strip at span station y moves with Omega y
perpendicular to the stream, so (eqs. 1-3)

    alpha_l = alpha + theta,   theta = atan(Omega y / U)        (+ right wing in a right spin)
    q_l     = q_inf [1 + (Omega y / U)^2]

with Omega y/U = omega eta, eta = 2y/b.  Near the outer right tip alpha_l passes 90 deg at
high rates: the flow there comes from the trailing edge, which the 0-180 deg section table
covers.  Normal and axial strip forces (eqs. 4-6, written with the section's cn and ca,
which are eqs. 5-6 applied to cl, cd) and their integrals over the span (eqs. 7-11):

    C_N = (1/S) int (q_l/q) c_n c dy               C_A = (1/S) int (q_l/q) c_a c dy
    C_l = -(1/(S b)) int y (q_l/q) c_n c dy         C_n = (1/(S b)) int y (q_l/q) c_a c dy
    C_m = (1/(S c_ref)) int (x_le - x_cp c) (q_l/q) c_n c dy,     C_Y = 0   (12)

x_le is the leading edge in body axes (x forward from the cg), x_cp the section centre of
pressure in chords.  (The paper writes eqs. 7-11 with y = (U/Omega) tan(theta); the
tan(theta) sec^4(theta) d theta of its eq. (9) is y q_l dy in that variable.)  Strips are
an array axis: midpoint rule, ``strips`` strips over the span.
"""

from __future__ import annotations

import numpy as np

from .geometry import SpinAirplane, Surface


def strip_stations(surf: Surface, strips: int | None = None):
    """Midpoints y [m] (signed), widths dy and chords of the strips of both panels."""
    n = int(strips or surf.strips)
    n_half = max(1, (n + 1) // 2)
    edges = np.linspace(surf.inner, surf.semispan, n_half + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])
    dy = np.diff(edges)
    y = np.concatenate([-mid[::-1], mid])
    dyy = np.concatenate([dy[::-1], dy])
    return y, dyy, surf.chord(y)


def strip_coefficients(surf: Surface, ap: SpinAirplane, alpha, omega, strips: int | None = None, eta=1.0) -> dict:
    """Body-axis coefficients of a surface by strip theory; shape of broadcast(alpha, omega).

    ``eta`` multiplies everything (tail efficiency, eq. 39 ff.).  Returns CA (axial, + aft),
    CX = -CA, CY = 0, CN (+ up), CZ = -CN, Cl, Cm, Cn about the cg on the wing reference.
    """
    alpha, omega = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(omega, float))
    y, dy, c = strip_stations(surf, strips)
    a = alpha[..., None]
    ky = (2.0 * omega / ap.b)[..., None] * y  # Omega y / U
    al = a + np.arctan(ky)  # (1)
    ql = 1.0 + ky**2  # (3)
    cn, ca, xcp = surf.section.evaluate(al)
    dN = ql * cn * c * dy  # per q_inf
    dA = ql * ca * c * dy
    x_cp = surf.x_le(y) - xcp * c
    e = np.asarray(eta, float)
    CN = e * dN.sum(-1) / ap.S
    CA = e * dA.sum(-1) / ap.S
    Cl = -e * (y * dN).sum(-1) / (ap.S * ap.b)
    Cn = e * (y * dA).sum(-1) / (ap.S * ap.b)
    Cm = e * (x_cp * dN).sum(-1) / (ap.S * ap.c)
    zero = np.zeros_like(CN)
    return {"CA": CA, "CY": zero, "CN": CN, "Cl": Cl, "Cm": Cm, "Cn": Cn}
