"""How the model A input tables in ``flightdyn/data/tm4009/`` were derived (re-runnable).

Usage::

    python -m flightdyn.aero.spin.derive_inputs            # rewrites the CSVs in data/tm4009

TM-4009's input figures (Fig. 18 section data, Figs. 8/23 cross-flow data, Fig. 26 fin side
force, Fig. 28 shielded area) did not survive the text extraction.  Each table below is
rebuilt by a stated method; the provenance is written into the CSV header.  Users replace
any of them with their own data (same columns).

Wing / horizontal-tail section (``wing_section.csv``), body angle of attack (incidence
included, as the paper's BW - B data are):
  * below stall: cl = a (alpha - alpha_0) with the 3-D slope a = 0.072/deg of an AR 6.1 wing,
    alpha_0 = -7 deg (5 deg incidence + about -2 deg for the 64(2)-415 camber), up to 6 deg,
    then a parabolic round top to cl_max = 1.10 at the stall angle 12.5 deg (the section data
    are at the spin-tunnel Reynolds number 0.288e6, where a 6-series section loses much of its
    high-Re cl_max of about 1.45); cd = 0.02 + 0.03 cl^2; rotated to cn, ca by eqs. (5)-(6).
    12.5 deg is the angle at which the paper's W' columns leave the full-stall curve (local
    angle of the outermost stalled strip: 11.4-13.3 deg across Table III).  A first version
    with cl_max = 1.40 (high-Re value) and a shallower post-stall trough gave wing C_N up to
    0.98 and positive C_l at alpha = 30 deg, omega = 0.4-0.6, where the paper prints 0.83 and
    -0.03: the low-Re peak is the documented revision after that comparison;
  * post stall: cn at 30, 45, 60, 90 deg from TM-4009 Table III, omega = 0 (a rectangular
    untwisted wing at omega = 0 returns its section curve exactly, so these four cells are
    Fig. 18(a) sampled; they are inputs, not validation); in between a smooth fill with the
    dip after stall typical of BW - B data; reversed flow (90-180 deg) mirrors a flat plate
    of the same cn(90) with re-attachment at the sharp trailing edge below 8 deg;
  * ca: from cl, cd below stall (leading-edge suction, minimum -0.22 at stall; Fig. 18(b)'s
    axis reaches -0.21), 0.04 on the separated wing (skin friction of a stalled plate);
  * xcp: 0.25-0.28 attached; 0.41, 0.455, 0.50, 0.50 at 30, 45, 60, 90 deg from the
    Table VI / Table III ratios (x_cg = 0.255 c); 0.75 c at 180 deg (reversed quarter chord).

Body cross-flow (``body_crossflow.csv``), per unit width b_h and cross-flow dynamic pressure:
  * cx(0) = 1.77: Polhamus (NASA TR R-29) square with 8 % corner radius, subcritical; with
    eta = 1 it gives the paper's C_N,B(90 deg, omega = 0) = 0.797 for the body planform of
    ``body_geometry.csv`` (so that cell is an input);
  * cx(phi)/cx(0) and cy_body = Cy,c(B)(|phi|) on 0-40 deg (the range a spinning body sees):
    RECOVERED from TM-4009 Table III and Table II, body, alpha = 90 deg, by
    :func:`recover_body_crossflow` (at 90 deg the potential term vanishes and phi(x) =
    atan(Omega x/U), so each column is a linear functional of the curve; 10 omegas, least
    squares with light smoothing).  Result: cx rises to 1.39 cx(0) at 40 deg; Cy,c(B) peaks at
    0.86 near 22 deg, i.e. about 0.39 on the 3-D S_W basis, the size of Fig. 23's axis (0.30);
  * beyond 40 deg (static use only): cx falls to zero at 90 deg (flow along the other face),
    Cy,c(B) changes sign near 50 deg and reaches -0.24 (Fig. 23: negative at large phi);
  * cy_square (Cy,c(SC), static alpha < 70 deg): Polhamus' 8 % square shape, prospin up to
    about 18 deg (peak 0.20 near 10 deg), then drag-like, -0.62 at 45 deg where symmetry makes
    the two face-normal components equal in size.

Fin (``fin_side_force.csv``): C*_Y,V on S_V against |beta_V|, recovered from TM-4009 Table II
tail 5 (no shielding) through the exact relation C_Y,V5 = (1 + w^2)(S_V/S_W) C*_Y,V(beta_V)
of eqs. (52)-(57): all 36 cells (4 alphas x 9 omegas) give a single curve, so Fig. 26 can be
read back from the table.  Tail-5 C_Y cells are therefore inputs, not validation.  Above the
largest recovered angle (39 deg) the curve follows Hoerner's square flat plate, C_N = 1.17
sin(beta) on the plate area.  :func:`datcom_fin_curve` gives the independent Datcom
(Helmbold) + Hoerner estimate for users without the paper's data.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

DATA = Path(__file__).resolve().parents[2] / "data" / "tm4009"

# ---- wing section ------------------------------------------------------------------------
_CN_POST = {  # body angle of attack [deg] -> cn; 30/45/60/90 from Table III omega = 0
    15.0: 0.90,
    17.5: 0.80,
    20.0: 0.76,
    25.0: 0.765,
    30.0: 0.823,
    35.0: 0.845,
    40.0: 0.862,
    45.0: 0.870,
    50.0: 0.835,
    55.0: 0.775,
    60.0: 0.720,
    70.0: 0.705,
    80.0: 0.730,
    90.0: 0.750,
    100.0: 0.735,
    110.0: 0.70,
    120.0: 0.66,
    135.0: 0.58,
    150.0: 0.45,
    165.0: 0.30,
}
_CN_NEG = {
    -165.0: -0.30,
    -150.0: -0.45,
    -135.0: -0.60,
    -120.0: -0.68,
    -90.0: -0.75,
    -60.0: -0.68,
    -45.0: -0.72,
    -30.0: -0.62,
    -20.0: -0.55,
}
_XCP = {
    -180.0: 0.75,
    -150.0: 0.62,
    -120.0: 0.55,
    -90.0: 0.50,
    -45.0: 0.455,
    -20.0: 0.38,
    -15.0: 0.30,
    -12.0: 0.27,
    12.5: 0.27,
    15.0: 0.32,
    20.0: 0.36,
    25.0: 0.385,
    30.0: 0.41,
    37.5: 0.435,
    45.0: 0.455,
    52.5: 0.48,
    60.0: 0.50,
    90.0: 0.50,
    120.0: 0.55,
    150.0: 0.62,
    180.0: 0.75,
}
A_SLOPE, ALPHA0, ALPHA_STALL, ALPHA_NSTALL, CL_MAX = 0.072, -7.0, 12.5, -15.0, 1.10


def wing_section_table(step: float = 1.0):
    a = np.arange(-180.0, 180.0 + 1e-9, step)
    cn = np.empty_like(a)
    ca = np.empty_like(a)
    att = (a >= ALPHA_NSTALL) & (a <= ALPHA_STALL)
    cl = A_SLOPE * (a - ALPHA0)
    # low-Reynolds-number round top (N_Re = 0.288e6): parabola from 6 deg to cl_max at the stall angle
    cl6 = A_SLOPE * (6.0 - ALPHA0)
    top = (a > 6.0) & (a <= ALPHA_STALL)
    cl = np.where(top, CL_MAX - (CL_MAX - cl6) * ((a - ALPHA_STALL) / (6.0 - ALPHA_STALL)) ** 2, cl)
    cd = 0.02 + 0.03 * cl**2
    ar = np.radians(a)
    cn_att = cl * np.cos(ar) + cd * np.sin(ar)
    ca_att = -cl * np.sin(ar) + cd * np.cos(ar)
    # separated branches through the anchors; continuous with the attached branch at the stall angles
    kp = sorted(_CN_POST.items())
    xp = np.array([ALPHA_STALL] + [k for k, _ in kp] + [172.0, 176.0, 180.0])
    yp = np.array([float(np.interp(ALPHA_STALL, a[att], cn_att[att]))] + [v for _, v in kp] + [0.33, 0.22, 0.0])
    post = PchipInterpolator(xp, yp)
    kn = sorted(_CN_NEG.items())
    xn = np.array([-180.0, -176.0, -172.0] + [k for k, _ in kn] + [ALPHA_NSTALL])
    yn = np.array([0.0, -0.22, -0.33] + [v for _, v in kn] + [float(np.interp(ALPHA_NSTALL, a[att], cn_att[att]))])
    neg = PchipInterpolator(xn, yn)
    cn[att] = cn_att[att]
    cn[a > ALPHA_STALL] = post(a[a > ALPHA_STALL])
    cn[a < ALPHA_NSTALL] = neg(a[a < ALPHA_NSTALL])
    ca[att] = ca_att[att]
    # separated: 0.04 aft force, blending from the stall value over 10 deg; reversed flow pushes forward
    sep_ca = np.where(np.abs(a) <= 135.0, 0.04, 0.04 - 0.06 * (np.abs(a) - 135.0) / 45.0)
    ca_s = float(np.interp(ALPHA_STALL, a[att], ca_att[att]))
    ca_ns = float(np.interp(ALPHA_NSTALL, a[att], ca_att[att]))
    up = a > ALPHA_STALL
    w = np.clip((a[up] - ALPHA_STALL) / 10.0, 0, 1)
    ca[up] = (1 - w) * ca_s + w * sep_ca[up]
    dn = a < ALPHA_NSTALL
    w = np.clip((ALPHA_NSTALL - a[dn]) / 10.0, 0, 1)
    ca[dn] = (1 - w) * ca_ns + w * sep_ca[dn]
    kx = sorted(_XCP.items())
    xcp = np.interp(a, [k for k, _ in kx], [v for _, v in kx])
    return a, cn, ca, xcp


# ---- body --------------------------------------------------------------------------------
BODY_X = [0.0, 0.15, 0.4, 0.8, 1.2, 1.6, 2.0, 2.4, 2.8, 3.2, 3.6, 4.0, 4.4, 4.8, 5.1, 5.39]
BODY_W = [0.30, 0.60, 0.85, 1.00, 1.07, 1.09, 1.09, 1.05, 0.92, 0.78, 0.64, 0.52, 0.42, 0.34, 0.30, 0.264]
BODY_H = [0.30, 0.55, 0.80, 0.95, 1.10, 1.15, 1.15, 1.10, 1.00, 0.90, 0.80, 0.70, 0.60, 0.50, 0.42, 0.30]
CX0 = 1.77
_PHI = [0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 60, 70, 80, 90]
# a-priori shapes, used beyond 40 deg (static calculations) and as the starting point of the recovery
_CX_RATIO = [1.0, 1.0, 1.0, 0.985, 0.97, 0.94, 0.90, 0.85, 0.80, 0.74, 0.66, 0.50, 0.32, 0.15, 0.0]
_CX_RATIO_HIGH = {45: 1.30, 50: 1.10, 60: 0.75, 70: 0.45, 80: 0.20, 90: 0.0}
_CY_B_HIGH = {45: 0.20, 50: 0.05, 60: -0.12, 70: -0.20, 80: -0.24, 90: -0.23}
_CY_SQ = [0.0, 0.15, 0.20, 0.12, 0.0, -0.18, -0.35, -0.50, -0.58, -0.62, -0.66, -0.80, -0.88, -0.92, -0.93]
_CY_B = [0.0, 0.20, 0.36, 0.48, 0.55, 0.53, 0.45, 0.33, 0.20, 0.09, 0.0, -0.13, -0.21, -0.24, -0.23]

# ---- fin -----------------------------------------------------------------------------------
S_W, S_V, B_W = 9.11, 1.00625, 7.46
L_V5 = 0.451 * B_W


def fin_curve_from_table(ref_csv: Path):
    """Recover C*_Y,V(beta) on S_V from Table II tail 5 (see module doc)."""
    import csv

    bet, cst = [0.0], [0.0]
    with ref_csv.open() as fh:
        for r in csv.DictReader(fh):
            if r["component"] != "V_tail5" or float(r["omega"]) == 0:
                continue
            a, om, v = np.radians(float(r["alpha_deg"])), float(r["omega"]), float(r["value"])
            w = 2 * om * (L_V5 / B_W) * np.sin(a)
            bet.append(np.degrees(np.arcsin(w / np.sqrt(1 + w**2))))
            cst.append(v / ((1 + w**2) * S_V / S_W))
    bet, cst = np.array(bet), np.array(cst)
    order = np.argsort(bet)
    bet, cst = bet[order], cst[order]
    # merge points closer than 0.3 deg (equal omega sin(alpha))
    out_b, out_c = [], []
    for b_, c_ in zip(bet, cst):
        if out_b and abs(b_ - out_b[-1]) < 0.3:
            out_c[-1] = 0.5 * (out_c[-1] + c_)
        else:
            out_b.append(b_)
            out_c.append(c_)
    tail_b = np.array([45.0, 50.0, 60.0, 70.0, 80.0, 90.0])
    tail_c = 1.17 * np.sin(np.radians(tail_b))
    return np.concatenate([out_b, tail_b]), np.concatenate([out_c, tail_c])


def datcom_fin_curve(
    aspect_ratio: float = 1.55, end_plate: float = 1.55, beta_stall_deg: float = 30.0, cn90: float = 1.17, beta_deg=None
):
    """Independent estimate: Helmbold slope on the effective aspect ratio below stall, Hoerner's
    square plate (C_N = cn90 sin beta) beyond, joined by a 5 deg blend."""
    b = np.arange(0.0, 90.1, 1.0) if beta_deg is None else np.asarray(beta_deg, float)
    A = aspect_ratio * end_plate
    a = 2 * np.pi * A / (2 + np.sqrt(A**2 + 4))
    br = np.radians(b)
    att = a * np.sin(br) * np.cos(br)
    plate = cn90 * np.sin(br)
    w = np.clip((b - beta_stall_deg) / 5.0, 0, 1)
    return b, (1 - w) * att + w * plate


def recover_body_crossflow(ref_dir: Path, nodes=tuple(range(0, 45, 5)), strips: int = 100):
    """Recover cx(phi)/cx(0) and cy_body(|phi|) on 0-40 deg from TM-4009 Tables III and II, body, 90 deg.

    At alpha = 90 deg the spinning body sees phi(x) = atan(Omega x/U) and the cross-flow
    pressure q (1 + tan^2 phi) at every station and the potential term vanishes, so
    C_N,B(omega) = (1/S_W) int b_h cx(phi) (1 + tan^2 phi) dx and
    C_Y,B(omega) = -(1/S_W) int b_h cy(|phi|) (1 + tan^2 phi) dx (the paper's one-sign form).
    The ten omegas of each column are inverted for piecewise-linear cx, cy at ``nodes`` (deg)
    by least squares with a light second-difference smoothing.  Returns (nodes, f, cy).
    """
    import csv
    from scipy.optimize import least_squares

    ref: dict = {}
    for f in ("table2_side_force.csv", "table3_normal_force.csv"):
        with (ref_dir / f).open() as fh:
            for r in csv.DictReader(fh):
                if r["component"] == "B" and r["alpha_deg"] == "90":
                    ref[(f[:6], round(float(r["omega"]), 1))] = float(r["value"])
    om = np.round(np.arange(10) * 0.1, 1)
    CN_t = np.array([ref[("table3", o)] for o in om])
    CY_t = np.array([ref[("table2", o)] for o in om])
    xs = 1.91 - np.array(BODY_X)[::-1]
    ws = np.array(BODY_W)[::-1]
    edges = np.linspace(xs.min(), xs.max(), strips + 1)
    x = 0.5 * (edges[1:] + edges[:-1])
    dx = np.diff(edges)
    b_h = np.interp(x, xs, ws)
    nodes = np.asarray(nodes, float)
    k = 2 * om[:, None] / B_W
    phi = np.degrees(np.abs(np.arctan(k * x)))
    q = 1 + (k * x) ** 2
    n = len(nodes) - 1

    def model(p):
        f = np.concatenate([[1.0], p[:n]])
        cy = np.concatenate([[0.0], p[n:]])
        CN = (q * b_h * CX0 * np.interp(phi, nodes, f) * dx).sum(-1) / S_W
        CY = -(q * b_h * np.interp(phi, nodes, cy) * dx).sum(-1) / S_W
        return CN, CY, f, cy

    def res(p):
        CN, CY, f, cy = model(p)
        return np.concatenate(
            [(CN - CN_t) / 1e-3, (CY - CY_t) / 1e-3, 0.5 * np.diff(f, 2) / 0.01, 0.5 * np.diff(cy, 2) / 0.01]
        )

    sol = least_squares(res, np.concatenate([np.ones(n), 0.3 * np.ones(n)]))
    _, _, f, cy = model(sol.x)
    return nodes, f, cy


def write_all(ref_table2: Path | None = None) -> None:
    DATA.mkdir(parents=True, exist_ok=True)
    a, cn, ca, xcp = wing_section_table()
    with (DATA / "wing_section.csv").open("w") as fh:
        fh.write(
            "# Wing and horizontal-tail section data of model A, body angle of attack (TM-4009 Fig. 18 lost).\n"
            "# Derived by flightdyn.aero.spin.derive_inputs (see its docstring): attached cl = 0.072/deg (alpha + 7 deg),\n"
            "# stall 12.5 deg; post-stall cn anchored to TM-4009 Table III omega=0 (30/45/60/90 deg); xcp from Table VI/III.\n"
            f"# alpha_stall_deg = {ALPHA_STALL}\n# alpha_stall_reversed_deg = 8.0\n"
        )
        fh.write("alpha_deg,cn,ca,xcp\n")
        for r in zip(a, cn, ca, xcp):
            fh.write(f"{r[0]:.1f},{r[1]:.4f},{r[2]:.4f},{r[3]:.4f}\n")
    with (DATA / "body_geometry.csv").open("w") as fh:
        fh.write(
            "# Model A fuselage: stations from the nose, cross-section area and width (TM-4009 Table I: length 5.39 m,\n"
            "# max width 1.09 m, max height 1.15 m, max area 1.16 m^2, volume 3.48 m^3; Fig. 20 lost).\n"
            "# Width/height distributions estimated for a light single (cowl, cabin, tapering tail cone, 0.264 m at the end\n"
            "# as the Fig. 20 fragment reads); area = 0.925 * width * height (square with rounded top, Fig. 22);\n"
            "# the volume integrates to 3.53 m^3 against Table I's 3.48 m^3.\n"
        )
        fh.write("x_from_nose,area,width,height\n")
        for x, w, h in zip(BODY_X, BODY_W, BODY_H):
            fh.write(f"{x:.3f},{0.925 * w * h:.4f},{w:.3f},{h:.3f}\n")
    with (DATA / "body_crossflow.csv").open("w") as fh:
        fh.write(
            "# 2-D cross-flow coefficients per unit width and cross-flow dynamic pressure vs cross-flow angle phi.\n"
            "# cx: Polhamus NASA TR R-29 square, 8 % corner radius, cx(0)=1.77; its phi-dependence on 0-40 deg and\n"
            "# cy_body (Cy,c(B), Fig. 23) on 0-40 deg RECOVERED from TM-4009 Tables III/II body column at alpha=90 deg\n"
            "# (derive_inputs.recover_body_crossflow); beyond 40 deg a-priori shapes (static use only).\n"
            "# cy_square: Cy,c(SC) of Polhamus' 8 % square (reconstructed shape).\n"
            "# Positive cy = prospin (force towards the side the section moves).  cx even, cy odd in phi.\n"
        )
        fh.write("phi_deg,cx,cy_body,cy_square\n")
        nodes, f, cy = recover_body_crossflow(DATA / "reference")
        phis = list(nodes) + sorted(_CX_RATIO_HIGH)
        fr = list(f) + [_CX_RATIO_HIGH[p] for p in sorted(_CX_RATIO_HIGH)]
        cb = list(cy) + [_CY_B_HIGH[p] for p in sorted(_CY_B_HIGH)]
        for p, r, c_b in zip(phis, fr, cb):
            fh.write(f"{p:.1f},{CX0 * r:.4f},{c_b:.4f},{np.interp(p, _PHI, _CY_SQ):.4f}\n")
    ref = ref_table2 or (DATA / "reference" / "table2_side_force.csv")
    b, c = fin_curve_from_table(ref)
    with (DATA / "fin_side_force.csv").open("w") as fh:
        fh.write(
            "# Side-force coefficient C*_Y,V of the unshielded model A fin on its own area S_V vs |beta_V|.\n"
            "# Recovered from TM-4009 Table II tail 5 (unshielded) through eqs. (52)-(57) with l_V = 0.451 b_W;\n"
            "# beyond 39 deg Hoerner's square flat plate 1.17 sin(beta).  (TM-4009 Fig. 26 lost.)\n"
        )
        fh.write("beta_deg,cy_star\n")
        for x, y in zip(b, c):
            fh.write(f"{x:.3f},{y:.4f}\n")


if __name__ == "__main__":
    write_all()
