"""Fuselage: Allen/Jorgensen cross-flow theory, static and in steady spin (TM-4009 eqs. 19-38).

Usage::

    from flightdyn.aero.spin import body
    st = body.static_coefficients(ap, alpha, beta)                        # Figs. 29-31
    ro = body.strip_coefficients(ap, alpha[:, None], omega[None, :])       # Tables II-VI "B"

Static body (Allen, NACA RM A9I26; Jorgensen, NASA TR R-474, extended to sideslip by
Pamadi & Taylor).  For a body of cross-section S_B(x), width b_h(x), volume V_B, a potential
(Munk) term and a viscous cross-flow term:

    C_N,B = C1 (k2-k1) sin(2a_c) cos(a_c/2) S_B(base)/S_W
            + (eta/S_W) int b_h C_x,c(phi) sin^2(a_c) dx                          (22)
    C_m,B = C1 (k2-k1) sin(2a_c) cos(a_c/2) [V_B - S_B(base) (x_base)]/(S_W c_W)
            + (eta/(S_W c_W)) int x b_h C_x,c(phi) sin^2(a_c) dx                   (24)
    C_Y,B = sign terms as above with sin(phi), and C_y,c(phi) instead of C_x,c     (25-26)

where, for combined alpha and beta, the cross-flow makes the angle a_c with the body axis,
cos(a_c) = cos(alpha) cos(beta), and the angle phi with the plane of symmetry (eq. 27),

    tan(phi) = tan(beta) / sin(alpha).

The potential force acts along the cross-flow, split cos(phi) into normal force and
-sin(phi) into side force; the viscous one uses the section-axis coefficients C_x,c (along
-z, "normal") and C_y,c (along y) of the idealised section at phi (Polhamus' square with
8 % corner radius, or the correlated body data; C1 = 1.19 for the square section, Jorgensen).
Static tables: C_y,c(SC) below ``static_switch_alpha_deg`` (70 deg) and C_y,c(B) above, as
the paper does; rotary: C_y,c(B) everywhere.  Implemented as strips along x with the same
formulas per unit length (dS_B/dx for the potential term), which integrates to the above;
x is body axes from the cg (forward +), so the moments are about the cg.

Spinning body (eqs. 28-38).  A station x moves sideways at Omega x sin(alpha), so

    phi(x) = atan(Omega x / U)                        (independent of alpha)       (28)
    q_l(x) = q_inf [1 + (Omega x sin(alpha)/U)^2]                                 (29)

and the cross-flow dynamic pressure is q_inf sin^2(alpha) [1 + (Omega x/U)^2].  Per strip
(eqs. 30-33) the same potential and viscous terms, then

    C_N,B = int dC_N,   C_Y,B = int dC_Y,   C_m,B = (1/c) int x dC_N,   C_n,B = (1/b) int x dC_Y   (34-37)
    C_l,B = 0                                                                    (38)

over -l_2 <= x <= l_1, with 25 or more strips (``strips``).

Side-force symmetry (``side_force_symmetry``).  Physically the fore body (phi > 0 in a right
spin) and the aft body (phi < 0) see mirror-image cross-flows, so C_y,c is odd in phi
(``odd``, the default).  TM-4009's Tables II and IV imply that the paper used C_y,c(|phi|)
with one sign along the whole body: with the odd form the body's C_Y would be about six
times smaller than printed and its C_n about twice as large; the printed ratio C_n/C_Y (a
side-force centre 1.25 m aft of the cg at alpha = 90 deg, omega = 0.5) is what the |phi| form
gives.  ``tm4009`` reproduces that choice; model A's file uses it to follow the paper.
"""

from __future__ import annotations

import numpy as np

from .geometry import Body, SpinAirplane


def _stations(bd: Body, strips: int | None):
    n = int(strips or bd.strips)
    edges = np.linspace(bd.x.min(), bd.x.max(), n + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])
    dx = np.diff(edges)
    S_e = np.interp(edges, bd.x, bd.area)
    dS = np.diff(S_e)  # dS_B/dx * dx, exact for the interpolated area
    b_h = np.interp(mid, bd.x, bd.width)
    return mid, dx, dS, b_h


def _cx(bd: Body, phi):
    return np.interp(np.degrees(np.abs(phi)), bd.crossflow_phi_deg, bd.cx)


def _cy_abs(bd: Body, phi, table):
    return np.interp(np.degrees(np.abs(phi)), bd.crossflow_phi_deg, table)


def _strip_forces(ap: SpinAirplane, sin_ac, cos_ac, phi, qc, ql, cy_table, sign_mode, spin_sign, strips):
    """Per-strip normal and side force over q_inf (arrays [..., strips])."""
    bd = ap.body
    x, dx, dS, b_h = _stations(bd, strips)
    # potential term (Munk), along the cross-flow: a_c is the strip's angle between flow and axis
    # dS is the change of S_B going forward (x forward); Allen's dS_B/dx runs aft from the nose
    pot = -ql * bd.C1 * bd.k2_minus_k1 * (2 * sin_ac * cos_ac) * np.cos(0.5 * np.arctan2(sin_ac, cos_ac)) * dS
    dN = pot * np.cos(phi) + qc * bd.eta * b_h * _cx(bd, phi) * dx
    cy = _cy_abs(bd, phi, cy_table)
    if sign_mode == "odd":
        sgn = np.sign(phi)
    else:  # tm4009: one sign along the body, that of the aft body
        sgn = -spin_sign
    dY = -pot * np.sin(phi) + qc * bd.eta * b_h * cy * sgn * dx
    return x, dN, dY


def strip_coefficients(ap: SpinAirplane, alpha, omega, strips: int | None = None) -> dict:
    """Spinning body (eqs. 28-38): CN, CY, Cm, Cn (Cl = CA = 0), shape of alpha*omega."""
    alpha, omega = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(omega, float))
    bd = ap.body
    x, *_ = _stations(bd, strips)
    a = alpha[..., None]
    k = (2.0 * omega / ap.b)[..., None]
    kx = k * x
    phi = np.arctan(kx)  # (28)
    sa, ca = np.sin(a), np.cos(a)
    ql = 1.0 + (kx * sa) ** 2  # (29)
    cross = sa * np.sqrt(1.0 + kx**2)  # cross-flow speed / U
    V = np.sqrt(ql)
    sin_ac, cos_ac = cross / V, ca / V
    qc = cross**2
    x, dN, dY = _strip_forces(
        ap, sin_ac, cos_ac, phi, qc, ql, bd.cy_rotary, bd.side_force_symmetry, np.sign(omega)[..., None], strips
    )
    CN = dN.sum(-1) / ap.S
    CY = dY.sum(-1) / ap.S
    Cm = (x * dN).sum(-1) / (ap.S * ap.c)
    Cn = (x * dY).sum(-1) / (ap.S * ap.b)
    zero = np.zeros_like(CN)
    return {"CA": zero, "CY": CY, "CN": CN, "Cl": zero, "Cm": Cm, "Cn": Cn}


def static_coefficients(ap: SpinAirplane, alpha, beta, strips: int | None = None) -> dict:
    """Static body at (alpha, beta) [rad], broadcast: CN, CY, Cm, Cn, CL, CD (about the cg)."""
    alpha, beta = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(beta, float))
    bd = ap.body
    a = alpha[..., None]
    bta = beta[..., None]
    cos_ac = np.cos(a) * np.cos(bta)
    sin_ac = np.sqrt(np.clip(1.0 - cos_ac**2, 0.0, 1.0))
    phi = np.arctan2(np.sin(bta), np.sin(a) * np.cos(bta))  # tan(phi) = tan(beta)/sin(alpha)  (27)
    qc = sin_ac**2
    use_body = np.degrees(np.abs(a)) >= bd.static_switch_alpha_deg
    out = {}
    res = []
    for table in (bd.cy_static, bd.cy_rotary):
        res.append(_strip_forces(ap, sin_ac, cos_ac, phi, qc, 1.0, table, "odd", 1.0, strips))
    x = res[0][0]
    dN = res[0][1]
    dY = np.where(use_body, res[1][2], res[0][2])
    CN = dN.sum(-1) / ap.S
    CY = dY.sum(-1) / ap.S
    out["CN"], out["CY"] = CN, CY
    out["Cm"] = (x * dN).sum(-1) / (ap.S * ap.c)
    out["Cn"] = (x * dY).sum(-1) / (ap.S * ap.b)
    out["CL"] = CN * np.cos(alpha)
    out["CD"] = CN * np.sin(alpha)
    return out
