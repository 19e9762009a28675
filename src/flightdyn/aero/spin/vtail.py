"""Vertical tail in spin (TM-4009 eqs. 49-72): shielding, direct method, secondary flow.

Usage::

    from flightdyn.aero.spin import vtail
    Ss = vtail.shielded_area(ap, ap.tail(4), np.radians([30, 45, 60, 90]))   # m^2
    co = vtail.fin_coefficients(ap, ap.tail(4), alpha[:, None], omega[None, :])
    co["V"]["CY"], co["V_sec"]["Cn"]                                         # [alpha, omega]

Shielding (eqs. 49-51, Fig. 12).  The stalled outboard horizontal-tail panel is a flat plate
of chord c_f (the tail's mean aerodynamic chord) at angle of attack alpha.  Its recirculating
wake is an ellipse in the plane of symmetry, with its major axis along the local flow
(Arie & Rouse 1956; Abernathy 1962):

    a  = 3.8 c_f sin(alpha)            major axis (eq. 50), 1.4 c_f sin(alpha) of it upstream
    a1 = 0.5 c_f sin(alpha)            plate mid-chord to ellipse centre, downstream (eq. 51)
    d_f = k_d c_f sin(alpha)           width (eq. 49)

The numeric factor k_d of eq. (49) did not survive the extraction.  k_d = 1.04 would make the
ellipse pass through the plate's edges ((d_f/2) sqrt(1 - (0.5/1.9)^2) = c_f sin(alpha)/2); the
model A file uses k_d = 1.95, fitted together with the tail positions to the shielded
fractions the paper's Table II implies (a normal plate's bubble is about twice its height
wide).  Only the part of the ellipse downstream of the plate counts.
The shielded area S_s is the part of the fin planform inside that region, evaluated with
this model for alpha >= 40 deg (where Abernathy's data hold), interpolated linearly from
S_s = 0 at the horizontal tail's stall angle up to 40 deg, and zero below stall.  A T-tail
(``shielding: false``) has S_s = 0 at every alpha.

Direct method (eqs. 52-60), unshielded area S_V,unsh = S_V - S_s:

    beta_V = -asin( w / sqrt(1 + w^2) ),  w = Omega l_V sin(alpha)/U = 2 omega (l_V/b_W) sin(alpha)   (52)
    q_V    = q_inf (1 + w^2)                                                                  (53)
    C_Y,V  = (q_V/q_inf) (S_V,unsh/S_W) C*_Y,V(|beta_V|) sign(-beta_V)                        (54-57)
    C_l,V  = C_Y,V h_V/b_W,   C_n,V = -C_Y,V l_V/b_W,   C_N,V = C_m,V = C_A,V = 0              (58-60)

with C*_Y,V the side-force coefficient of the unshielded fin on its own area (table
``side_force``) and h_V the height of the centroid of the unshielded area above the X axis.

Secondary flow (eqs. 61-72).  The wake fluid, at rest relative to the air, meets the spinning
fin's shielded part with the transverse velocity U_j = Omega l_V sin(alpha).  Stagnation-point
flow of a jet of radius r_j = c_V (Schlichting) gives the windward pressure
p = p_w + rho U_j^2/2 [1 - (r/r_j)^2] against p_w on the lee side, so

    C'_Y,V = sign(omega) K (S_s/S_W) (2 omega l_V sin(alpha)/b_W)^2                         (70-71)
    C'_l,V = C'_Y,V h_s/b_W,    C'_n,V = -C'_Y,V l_V/b_W                                      (72)

h_s: centroid height of the shielded area.  The chordwise integral of eq. (69) with the
stagnation line at mid-chord gives 11/12; the paper's eq. (71) keeps an "11" and its
Table II tail-3 column at 90 deg (fully shielded) equals 0.059 omega^2, which is
K = 11/18 with l_V = 3.48 m.  K = 11/18 is used (per tail: ``secondary_K``).

Left spins (omega < 0) follow from the same formulas: beta_V > 0, C_Y,V < 0, and C_l, C_n
change sign with it, as the text says below eq. (59).
"""

from __future__ import annotations

import numpy as np

from .geometry import SpinAirplane, TailConfig

_GRID = 48  # fin planform sampling for the shielded area (per direction)


def fin_planform(ap: SpinAirplane, tail: TailConfig, n: int = _GRID):
    """Sample points (x, z) of the fin planform and their areas; fin root at z = 0 (X axis).

    The fin quarter-chord of its mean aerodynamic chord lies at x = -l_V.
    """
    f = ap.fin
    lam = f.tip_chord / f.root_chord
    mac = 2.0 / 3.0 * f.root_chord * (1 + lam + lam**2) / (1 + lam)
    zbar = f.span * (1 + 2 * lam) / (3 * (1 + lam))
    t = np.tan(f.le_sweep)
    x_le_root = -tail.l_V + 0.25 * mac + zbar * t
    s = (np.arange(n) + 0.5) / n  # along span
    u = (np.arange(n) + 0.5) / n  # along chord
    S, U = np.meshgrid(s, u, indexing="ij")
    c = f.root_chord + (f.tip_chord - f.root_chord) * S
    x = x_le_root - S * f.span * t - U * c
    z = -S * f.span
    dA = c * f.span / (n * n)
    return x.ravel(), z.ravel(), dA.ravel(), x_le_root


def _inside_wake(ap: SpinAirplane, tail: TailConfig, alpha, x, z):
    """Boolean [..., points]: point in the recirculation region of the horizontal tail's wake."""
    f = ap.fin
    c_f = ap.htail.mac
    x_le_root = fin_planform(ap, tail, 2)[3]
    xh = x_le_root - 0.25 * f.root_chord + tail.htail_dx  # HT mid-chord x
    zh = -tail.htail_dz  # HT height above fin root (up = -z)
    a = np.asarray(alpha)[..., None]
    sa = np.abs(np.sin(a))
    dx, dz = -np.cos(a), -np.sin(a)  # air moves aft and up in body axes
    nx, nz = -dz, dx
    half_major = 0.5 * ap.wake.major_axis * c_f * sa
    half_minor = 0.5 * ap.wake.width * c_f * sa
    cx = xh + ap.wake.center_offset * c_f * sa * dx
    cz = zh + ap.wake.center_offset * c_f * sa * dz
    rx, rz = x - cx, z - cz
    s_par = rx * dx + rz * dz
    s_per = rx * nx + rz * nz
    with np.errstate(divide="ignore", invalid="ignore"):
        inside = (s_par / half_major) ** 2 + (s_per / half_minor) ** 2 <= 1.0
    downstream = (x - xh) * dx + (z - zh) * dz >= 0.0
    return inside & downstream & (sa > 1e-6)


def shielded_region(ap: SpinAirplane, tail: TailConfig, alpha):
    """(S_s [m^2], h_s [m], h_unsh [m]) at alpha [rad], any shape: area, centroid heights.

    See the module docstring for the model (geometric for alpha >= 40 deg, linear from the
    horizontal tail's stall angle to 40 deg, zero below stall or for a T-tail).
    """
    alpha = np.asarray(alpha, dtype=float)
    x, z, dA, _ = fin_planform(ap, tail)
    S_V = ap.fin.area
    h_full = float(np.sum(-z * dA) / np.sum(dA))
    if not tail.shielding:
        zero = np.zeros_like(alpha)
        return zero, zero, np.full_like(alpha, h_full)
    a40 = np.radians(ap.wake.alpha_full_model_deg)
    a_s = ap.htail.section.alpha_stall
    a_eval = np.clip(np.abs(alpha), a40, np.pi / 2)
    ins = _inside_wake(ap, tail, a_eval, x, z)
    Ss_geo = np.sum(ins * dA, axis=-1)
    mom = np.sum(ins * dA * (-z), axis=-1)
    frac = np.clip((np.abs(alpha) - a_s) / (a40 - a_s), 0.0, 1.0)
    Ss = np.where(np.abs(alpha) >= a40, Ss_geo, Ss_geo * frac)
    with np.errstate(invalid="ignore", divide="ignore"):
        h_s = np.where(Ss_geo > 0, mom / np.where(Ss_geo > 0, Ss_geo, 1.0), 0.0)
        # the unshielded part keeps the remainder of the first moment (linear scaling of S_s
        # between stall and 40 deg keeps the shielded centroid)
        h_u = np.where(S_V - Ss > 1e-12, (h_full * S_V - h_s * Ss) / np.maximum(S_V - Ss, 1e-12), h_full)
    return Ss, h_s, h_u


def shielded_area(ap: SpinAirplane, tail: TailConfig, alpha):
    """Shielded fin area S_s [m^2] at alpha [rad] (Fig. 28 of TM-4009)."""
    return shielded_region(ap, tail, alpha)[0]


def fin_side_force_star(ap: SpinAirplane, beta_abs):
    """C*_Y,V(|beta|) >= 0 on the fin's own area, from the ``side_force`` table."""
    return np.interp(np.degrees(beta_abs), ap.fin.beta_deg, ap.fin.cy_star)


def fin_coefficients(ap: SpinAirplane, tail: TailConfig, alpha, omega):
    """Direct-method fin ('V') and secondary-flow ('V_sec') coefficients, shape of alpha*omega.

    Returns ``{"V": {...}, "V_sec": {...}}`` with CX, CY, CN, Cl, Cm, Cn (CN = Cm = CA = 0).
    """
    alpha, omega = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(omega, float))
    Ss, h_s, h_u = shielded_region(ap, tail, alpha)
    S_V, S, b = ap.fin.area, ap.S, ap.b
    w = 2.0 * omega * (tail.l_V / b) * np.sin(alpha)
    beta_V = -np.arcsin(w / np.sqrt(1.0 + w**2))  # (52)
    qv = 1.0 + w**2  # (53)
    CY = qv * (S_V - Ss) / S * fin_side_force_star(ap, np.abs(beta_V)) * np.sign(-beta_V)
    zero = np.zeros_like(CY)
    V = {"CA": zero, "CY": CY, "CN": zero, "Cl": CY * h_u / b, "Cm": zero, "Cn": -CY * tail.l_V / b}
    CYs = np.sign(omega) * tail.secondary_K * (Ss / S) * w**2  # (70-71)
    Vs = {"CA": zero, "CY": CYs, "CN": zero, "Cl": CYs * h_s / b, "Cm": zero, "Cn": -CYs * tail.l_V / b}
    return {"V": V, "V_sec": Vs}
