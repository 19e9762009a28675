"""McCormick's rotational-flow increments for a stalled spinning surface (TM-4009 eqs. 13-15, 44-45).

Usage::

    from flightdyn.aero.spin.rotational_flow import wing_increment, htail_increment
    d = wing_increment(ap, alpha[:, None], omega[None, :])     # {"CN": ..., "Cl": ..., "Cm": ...}

Model (McCormick, NASA CR-165680, 1981, as used by Pamadi & Taylor).  The relatively stagnant
air on the lee side of a stalled, spinning wing turns with it; the centrifugal field gives it
a spanwise pressure gradient dp/dy = rho Omega^2 y.  With the pressure equal to the outer
separated-flow value at the outer edge y_s of the stalled region, the lee-side pressure is
reduced inboard by

    Delta p(y) = (rho/2) Omega^2 (y_s^2 - y^2),        |y| <= y_s  (per panel),

which adds suction to the separated upper surface.  With eta = 2y/b, omega = Omega b/2U and
eta_s the stalled extent of each panel, a rectangular wing gives (integrating the above)

    Delta C_N,W = (omega^2/3) (eta_R^3 + eta_L^3)                                 (13)
    Delta C_l,W = -(omega^2/16) (eta_R^4 - eta_L^4)                                (14)
    Delta C_m,W = -Delta C_N,W (x_cp' - x_cg)/c,      x_cp' = 0.5 c                (15)

Full stall (eta = 1 on both panels) gives Delta C_N = (2/3) omega^2, the paper's value.
The paper says McCormick's own C_l expression "seems to be incorrect"; (14) above is what the
stated pressure field integrates to (the moment of Delta p about the x axis), and it is also
what TM-4009's Table V W' column obeys (e.g. alpha = 45 deg, omega = 0.9: eta_L = 0.737 from
Table III gives -0.036, as printed).  So (14) is implemented as the integral of the pressure
field, not as a closed formula: ``wing_increment`` integrates Delta p over the stalled
interval of each panel of any trapezoidal planform with Gauss-Legendre quadrature that is
exact for these polynomials (no strip discretisation error).

The stalled interval of each panel follows from the local angle of attack of eq. (1),
alpha_l = alpha + atan(Omega y/U), which is monotone along a panel, so its ends are found in
closed form from alpha_stall < alpha_l < 180 deg - alpha_stall_reversed.

Horizontal tail (eqs. 44-45).  The paper replaces y by the strip's distance from the spin axis
r = sqrt(l_H^2 + y^2).  Its Table III H' column at full stall equals 0.1235 omega^2, which is

    Delta C_N,H = (1/S_W) int_stalled (2/3) (Omega r/U)^2 c_H(y) dy                 (44)

over the whole tail planform (0.1237 omega^2 for model A), i.e. the wing's full-stall value
(2/3)(Omega y_s/U)^2 applied to each tail strip with y_s -> r; the x-component of the radial
gradient is ignored, as the text says.  Partial stall (45) integrates over the stalled part.
Delta C_l,H = -(1/(S_W b_W)) int y dN', Delta C_m,H = (1/(S_W c_W)) int x_cp' dN' with
x_cp' at half the local chord.  (The form that the y-component of the gradient alone gives,
(rho/2) Omega^2 (s^2 - y^2), would be 8 times smaller: 0.0148 omega^2.)
"""

from __future__ import annotations

import numpy as np

from .geometry import SpinAirplane, Surface

_GL_X, _GL_W = np.polynomial.legendre.leggauss(4)


def stalled_interval(alpha, k, panel: int, surf: Surface, u_min: float = 0.0):
    """Ends (u1, u2) of the stalled part of one panel, |y| in [u_min, semispan].

    ``k`` = Omega/U [1/m] (signed), ``panel`` = +1 right, -1 left.  Empty interval: u1 = u2.
    alpha_l(u) = alpha + atan(panel k u) is monotone in u, so the stalled set
    {alpha_stall < alpha_l < pi - alpha_stall_reversed} is one interval with closed-form ends.
    """
    s = surf.semispan
    sec = surf.section
    a_lo, a_hi = sec.alpha_stall, np.pi - sec.alpha_stall_reversed
    kk = panel * np.asarray(k, float)
    sig = np.sign(kk)
    kabs = np.maximum(np.abs(kk), 1e-300)

    def g(t):
        d = sig * (t - alpha)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            u = np.tan(np.clip(d, 0.0, np.pi / 2 - 1e-12)) / kabs
        return np.where(d < 0, -np.inf, np.where(d >= np.pi / 2, np.inf, u))

    start = np.where(sig >= 0, g(a_lo), g(a_hi))
    end = np.where(sig >= 0, g(a_hi), g(a_lo))
    u1 = np.clip(start, u_min, s)
    u2 = np.maximum(np.clip(end, u_min, s), u1)
    root = (alpha > a_lo) & (alpha < a_hi)
    still = sig == 0
    u1 = np.where(still, u_min, u1)
    u2 = np.where(still, np.where(root, s, u_min), u2)
    return u1, u2


def _quad(u1, u2, f):
    """Gauss-Legendre integral of f(u) over [u1, u2] (broadcast), exact to degree 7."""
    h = 0.5 * (u2 - u1)
    m = 0.5 * (u2 + u1)
    tot = 0.0
    for x, w in zip(_GL_X, _GL_W):
        tot = tot + w * f(m + h * x)
    return h * tot


def wing_increment(ap: SpinAirplane, alpha, omega) -> dict:
    """McCormick increments Delta CN, Cl, Cm (and zero CY, Cn, CA) of the wing, shape alpha*omega."""
    alpha, omega = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(omega, float))
    w = ap.wing
    k = 2.0 * omega / ap.b  # Omega/U per metre
    CN = np.zeros_like(alpha)
    Cl = np.zeros_like(alpha)
    Cm = np.zeros_like(alpha)
    for panel in (+1, -1):
        u1, u2 = stalled_interval(alpha, k, panel, w)
        dp = lambda u: k**2 * (u2**2 - u**2)  # Delta p / q_inf
        CN = CN + _quad(u1, u2, lambda u: dp(u) * w.chord(u)) / ap.S
        Cl = Cl - panel * _quad(u1, u2, lambda u: u * dp(u) * w.chord(u)) / (ap.S * ap.b)
        Cm = Cm + _quad(u1, u2, lambda u: (w.x_le(u) - 0.5 * w.chord(u)) * dp(u) * w.chord(u)) / (ap.S * ap.c)
    z = np.zeros_like(CN)
    return {"CA": z, "CY": z, "CN": CN, "Cl": Cl, "Cm": Cm, "Cn": z}


def htail_increment(ap: SpinAirplane, alpha, omega, eta_H=1.0) -> dict:
    """Rotational-flow increments of the horizontal tail (eqs. 44-45), times tail efficiency."""
    alpha, omega = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(omega, float))
    h = ap.htail
    lH = -(h.x_le_root - 0.25 * h.root_chord)
    k = 2.0 * omega / ap.b
    CN = np.zeros_like(alpha)
    Cl = np.zeros_like(alpha)
    Cm = np.zeros_like(alpha)
    for panel in (+1, -1):
        u1, u2 = stalled_interval(alpha, k, panel, h)
        dp = lambda u: (2.0 / 3.0) * k**2 * (lH**2 + u**2)
        CN = CN + _quad(u1, u2, lambda u: dp(u) * h.chord(u)) / ap.S
        Cl = Cl - panel * _quad(u1, u2, lambda u: u * dp(u) * h.chord(u)) / (ap.S * ap.b)
        Cm = Cm + _quad(u1, u2, lambda u: (h.x_le(u) - 0.5 * h.chord(u)) * dp(u) * h.chord(u)) / (ap.S * ap.c)
    z = np.zeros_like(CN)
    return {"CA": z, "CY": z, "CN": CN * eta_H, "Cl": Cl * eta_H, "Cm": Cm * eta_H, "Cn": z}
