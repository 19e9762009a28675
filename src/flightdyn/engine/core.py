"""The compiled executive: air data, the assembly of forces and moments, the rigid-body
equations, the right-hand side of any packed aircraft, the RK4 loop and batched evaluation.

State (13 + controller states): NED position of the cg [m], inertial velocity in body axes
[m/s], body rates [rad/s], unit quaternion NED -> body (scalar first), then the states of the
controllers.  Equations (Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed.,
sec. 1.7; Grant's thesis eq. 2-46 for the inertia-rate term):

    m (v_dot + w x v)             = F_aero + F_thrust + m C g_ned
    I w_dot + I_dot w + w x (I w) = M_aero + M_thrust            (about the cg)
    pos_dot = C^T v,   q_dot = 1/2 Omega(w) q

Aerodynamics see the air-relative velocity v - C wind_ned.  A model affine in alpha-dot is
solved exactly: the implied alpha-dot (cos(beta)^2 weighted, (u w_dot - w u_dot)/V^2 with
air-relative u, w, so that it stays bounded in a flat sideslip) is affine in the alpha-dot
the model sees; the model kernel gives its coefficients at zero alpha-dot and their slope in
one evaluation, and the fixed point follows in closed form.

Model tuple ``M`` (built by :mod:`flightdyn.engine.pack`): AF, AI (aero), MF, MI (mass), E
(engines), ENV, G (wind, gusts), TG, TI, TV (tables), CI (configuration), KI, KF, KL
(controllers), UMIN, UMAX (control limits), REF (S, b, c, reference point).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..atmosphere import G0
from . import layout as L
from .control import bus_base, controllers
from .models import aero_coeffs, engine_thrust, isa, mass_state, schedule, wind
from .refs import borrow_model, borrowed, keep_alive

NAIR = 18  # air-data vector: u v w (air-relative), V, alpha, beta, wind body (3), DCM (9)
# workspace slots of one right-hand-side evaluation
_W_MS, _W_WIND, _W_DWIND, _W_CO, _W_DCO, _W_AIR, _W_BUS = 0, 31, 34, 37, 45, 53, 71
NBUS_MAX = 256
NU_MAX = 32
_W_SCR = _W_BUS + NBUS_MAX
NCFG_MAX = 16
# the configuration (and rate) of the last point-mass evaluation: [valid, cfg (16), rate (16)]
_W_MEMO = _W_SCR + 64 + 2 * NU_MAX
# the aero model's work array (models.aero_coeffs: the derivative set at the last configuration)
_W_AERO = _W_MEMO + 1 + 2 * NCFG_MAX
NW = _W_AERO + 1 + NCFG_MAX + L.ND + L.NCO * NU_MAX
#: the ``closed_loop`` flags of :func:`rhs` as booleans of the runtime type: a literal True or
#: False at a call site would make numba compile another specialisation of the whole
#: right-hand side (about a minute each) for the literal
CLOSED_LOOP, OPEN_LOOP = np.bool_(True), np.bool_(False)


@njit(cache=True, error_model="numpy", inline="always")
def dcm(x):
    """The direction cosine matrix NED -> body (rows: the body axes in NED) of the quaternion
    x[9:13], normalised first; its nine elements row by row."""
    q0, q1, q2, q3 = x[9], x[10], x[11], x[12]
    n = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    q0, q1, q2, q3 = q0 / n, q1 / n, q2 / n, q3 / n
    c00 = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3
    c01 = 2.0 * (q1 * q2 + q0 * q3)
    c02 = 2.0 * (q1 * q3 - q0 * q2)
    c10 = 2.0 * (q1 * q2 - q0 * q3)
    c11 = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3
    c12 = 2.0 * (q2 * q3 + q0 * q1)
    c20 = 2.0 * (q1 * q3 + q0 * q2)
    c21 = 2.0 * (q2 * q3 - q0 * q1)
    c22 = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    return c00, c01, c02, c10, c11, c12, c20, c21, c22


@njit(cache=True, error_model="numpy", inline="always")
def pitch_from_path(alpha, beta, phi, gamma):
    """The pitch angle that gives the air-path angle ``gamma`` at (alpha, beta, phi) [rad].

    The solution of sin(gamma) = a sin(theta) - b cos(theta), a = cos(alpha) cos(beta),
    b = sin(phi) sin(beta) + cos(phi) sin(alpha) cos(beta) (Stevens, Lewis & Johnson eq.
    3.6-3), as theta = atan2(b, a) + asin(sin(gamma) / sqrt(a^2 + b^2)): the upright branch,
    which stays in the right quadrant for steep climbs and dives (the textbook's arctan form
    picks the wrong one when alpha > 90 deg - |gamma|)."""
    a = math.cos(alpha) * math.cos(beta)
    b = math.sin(phi) * math.sin(beta) + math.cos(phi) * math.sin(alpha) * math.cos(beta)
    R = math.sqrt(a * a + b * b)
    if R < 1e-12:
        R = 1e-12
    s = math.sin(gamma) / R
    if s > 1.0:
        s = 1.0
    elif s < -1.0:
        s = -1.0
    return math.atan2(b, a) + math.asin(s)


@njit(cache=True, error_model="numpy")
def pitch_batch(alpha, beta, phi, gamma, theta):
    """:func:`pitch_from_path` over flat arrays, into ``theta``."""
    for k in range(theta.size):
        theta[k] = pitch_from_path(alpha[k], beta[k], phi[k], gamma[k])


@njit(cache=True, error_model="numpy")
def steady_states(V, h, alpha, beta, phi, gamma, psi_dot, psi, wn, X, theta):
    """The 13-state vectors of steady flight conditions (trim's unknowns -> states), over
    flat arrays of airspeed V [m/s], altitude h [m], angle of attack, sideslip, bank, air-path
    angle [rad], turn rate [rad/s] and heading [rad], in a steady wind ``wn`` (NED) [m/s].

    The pitch from the path (:func:`pitch_from_path`); the air-relative velocity V (cos a cos
    b, sin b, sin a cos b) plus the wind in body axes (:func:`dcm` of the attitude, as the
    air data take it out again); the body rates of a steady turn psi_dot (-sin th, sin ph cos
    th, cos ph cos th) (Stevens, Lewis & Johnson eq. 3.6-1); the quaternion of the 3-2-1
    Euler angles.  Into X (n, 13) and theta (n,)."""
    windy = wn[0] != 0.0 or wn[1] != 0.0 or wn[2] != 0.0
    for k in range(theta.size):
        a, b, ph = alpha[k], beta[k], phi[k]
        th = pitch_from_path(a, b, ph, gamma[k])
        theta[k] = th
        x = X[k]
        cb = math.cos(b)
        u, v, w = V[k] * math.cos(a) * cb, V[k] * math.sin(b), V[k] * math.sin(a) * cb
        st, ct, sp, cp = math.sin(th), math.cos(th), math.sin(ph), math.cos(ph)
        x[0] = 0.0
        x[1] = 0.0
        x[2] = 0.0 - h[k]
        x[6] = -psi_dot[k] * st
        x[7] = psi_dot[k] * sp * ct
        x[8] = psi_dot[k] * cp * ct
        f, t, s = ph / 2.0, th / 2.0, psi[k] / 2.0
        cf, sf, ct2, st2, cs, ss = math.cos(f), math.sin(f), math.cos(t), math.sin(t), math.cos(s), math.sin(s)
        x[9] = cf * ct2 * cs + sf * st2 * ss
        x[10] = sf * ct2 * cs - cf * st2 * ss
        x[11] = cf * st2 * cs + sf * ct2 * ss
        x[12] = cf * ct2 * ss - sf * st2 * cs
        if windy:
            c00, c01, c02, c10, c11, c12, c20, c21, c22 = dcm(x)
            u += c00 * wn[0] + c01 * wn[1] + c02 * wn[2]
            v += c10 * wn[0] + c11 * wn[1] + c12 * wn[2]
            w += c20 * wn[0] + c21 * wn[1] + c22 * wn[2]
        x[3] = u
        x[4] = v
        x[5] = w


@njit(cache=True, error_model="numpy", inline="always")
def air_data(x, wn, A):
    """Air data of state x in wind wn (NED) into A (layout NAIR)."""
    c00, c01, c02, c10, c11, c12, c20, c21, c22 = dcm(x)
    wxb = c00 * wn[0] + c01 * wn[1] + c02 * wn[2]
    wyb = c10 * wn[0] + c11 * wn[1] + c12 * wn[2]
    wzb = c20 * wn[0] + c21 * wn[1] + c22 * wn[2]
    u, v, w = x[3] - wxb, x[4] - wyb, x[5] - wzb
    V = math.sqrt(u * u + v * v + w * w)
    # element by element: a loop over a tuple indexes it by a switch, which keeps the lane
    # engine's loop from running on SIMD lanes
    A[0], A[1], A[2], A[3] = u, v, w, V
    A[4] = math.atan2(w, u)
    A[5] = math.asin(min(1.0, max(-1.0, v / (V if V > 1e-9 else 1e-9))))
    A[6], A[7], A[8] = wxb, wyb, wzb
    A[9], A[10], A[11] = c00, c01, c02
    A[12], A[13], A[14] = c10, c11, c12
    A[15], A[16], A[17] = c20, c21, c22


@njit(cache=True, error_model="numpy", inline="always")
def engine_throttle(Ek, u_ctl):
    """One engine row's throttle setting from the applied controls u_ctl."""
    j = int(Ek[L.ENG_THROTTLE])
    th = u_ctl[j] if j >= 0 else 0.0
    jk = int(Ek[L.ENG_OWN_THROTTLE])  # a multi-engine airplane: this engine's share
    if jk >= 0:
        th *= u_ctl[jk]
    return th


@njit(cache=True, error_model="numpy", inline="always")
def engine_load(Ek, A, ms, th, rho):
    """One engine row's thrust [N] at throttle th and its force and moment about the cg
    (body axes): (T, Fx, Fy, Fz, Mx, My, Mz), at the air data A and the mass state ms."""
    u, v, w = A[0], A[1], A[2]
    cgx, cgy, cgz = ms[L.MS_CG], ms[L.MS_CG + 1], ms[L.MS_CG + 2]
    d0, d1, d2 = Ek[8], Ek[9], Ek[10]
    T = engine_thrust(Ek, u * d0 + v * d1 + w * d2, rho, th)
    rx, ry, rz = Ek[5] - cgx, Ek[6] - cgy, Ek[7] - cgz
    return T, T * d0, T * d1, T * d2, T * (ry * d2 - rz * d1), T * (rz * d0 - rx * d2), T * (rx * d1 - ry * d0)


@njit(cache=True, error_model="numpy", inline="always")
def assemble(x, A, co, dco, uses_ad, REF, ms, E, u_ctl, rho, asound, dwn, g, xd, out):
    """Forces and moments about the cg (aero with the moment transfer from the reference
    point, engines), the exact alpha-dot, and the 13 rigid-body state derivatives into xd."""
    # engines: force and moment about the cg, summed in the order of the rows
    Tx = Ty = Tz = TMx = TMy = TMz = Ttot = 0.0
    for k in range(E.shape[0]):
        T, fx, fy, fz, mx, my, mz = engine_load(E[k], A, ms, engine_throttle(E[k], u_ctl), rho)
        Tx += fx
        Ty += fy
        Tz += fz
        TMx += mx
        TMy += my
        TMz += mz
        Ttot += T
    assemble_core(x, A, co, dco, uses_ad, REF, ms, Tx, Ty, Tz, TMx, TMy, TMz, Ttot, rho, asound, dwn, g, xd, out)


@njit(cache=True, error_model="numpy", inline="always")
def assemble_core(x, A, co, dco, uses_ad, REF, ms, Tx, Ty, Tz, TMx, TMy, TMz, Ttot, rho, asound, dwn, g, xd, out):
    """:func:`assemble` given the engines' sums (thrust force, moment about the cg, total
    thrust): loop-free, so that the lane engine (:mod:`flightdyn.engine.lanes`) runs it on
    SIMD lanes."""
    ub, vb, wb, P, Q, R = x[3], x[4], x[5], x[6], x[7], x[8]
    u, v, w, V = A[0], A[1], A[2], A[3]
    wxb, wyb, wzb = A[6], A[7], A[8]
    c00, c01, c02, c10, c11, c12, c20, c21, c22 = A[9], A[10], A[11], A[12], A[13], A[14], A[15], A[16], A[17]
    m = ms[L.MS_M]
    cgx, cgy, cgz = ms[L.MS_CG], ms[L.MS_CG + 1], ms[L.MS_CG + 2]
    qbar = 0.5 * rho * V * V
    S, b, c = REF[0], REF[1], REF[2]
    qS = qbar * S
    ax, ay, az = REF[3] - cgx, REF[4] - cgy, REF[5] - cgz
    V2 = max(V * V, 1e-12)
    dwx = c00 * dwn[0] + c01 * dwn[1] + c02 * dwn[2]
    dwz = c20 * dwn[0] + c21 * dwn[1] + c22 * dwn[2]
    ad = 0.0
    CX, CY, CZ, Cl, Cm, Cn = co[0], co[1], co[2], co[3], co[4], co[5]
    if uses_ad:
        # forces are affine in the alpha-dot the model sees, and so is the implied alpha-dot
        ud0 = (qS * CX + Tx) / m + g * c02 - (Q * wb - R * vb)
        wd0 = (qS * CZ + Tz) / m + g * c22 - (P * vb - Q * ub)
        g0 = (u * (wd0 + P * wyb - Q * wxb - dwz) - w * (ud0 + Q * wzb - R * wyb - dwx)) / V2
        slope = (u * qS * dco[2] - w * qS * dco[0]) / (m * V2)
        ad = g0 / (1.0 - slope) if abs(1.0 - slope) > 1e-9 else g0
        CX += ad * dco[0]
        CY += ad * dco[1]
        CZ += ad * dco[2]
        Cl += ad * dco[3]
        Cm += ad * dco[4]
        Cn += ad * dco[5]
    Fax, Fay, Faz = qS * CX, qS * CY, qS * CZ
    Max = qS * b * Cl + ay * Faz - az * Fay
    May = qS * c * Cm + az * Fax - ax * Faz
    Maz = qS * b * Cn + ax * Fay - ay * Fax
    Fx, Fy, Fz = Fax + Tx, Fay + Ty, Faz + Tz
    Mx, My, Mz = Max + TMx, May + TMy, Maz + TMz
    # rigid body
    xd[0] = c00 * ub + c10 * vb + c20 * wb
    xd[1] = c01 * ub + c11 * vb + c21 * wb
    xd[2] = c02 * ub + c12 * vb + c22 * wb
    ud = Fx / m + g * c02 - (Q * wb - R * vb)
    vd = Fy / m + g * c12 - (R * ub - P * wb)
    wd = Fz / m + g * c22 - (P * vb - Q * ub)
    xd[3] = ud
    xd[4] = vd
    xd[5] = wd
    I0, Id0, Ii0 = L.MS_I, L.MS_IDOT, L.MS_IINV
    h0 = ms[I0] * P + ms[I0 + 1] * Q + ms[I0 + 2] * R
    h1 = ms[I0 + 3] * P + ms[I0 + 4] * Q + ms[I0 + 5] * R
    h2 = ms[I0 + 6] * P + ms[I0 + 7] * Q + ms[I0 + 8] * R
    r0 = Mx - (ms[Id0] * P + ms[Id0 + 1] * Q + ms[Id0 + 2] * R) - (Q * h2 - R * h1)
    r1 = My - (ms[Id0 + 3] * P + ms[Id0 + 4] * Q + ms[Id0 + 5] * R) - (R * h0 - P * h2)
    r2 = Mz - (ms[Id0 + 6] * P + ms[Id0 + 7] * Q + ms[Id0 + 8] * R) - (P * h1 - Q * h0)
    xd[6] = ms[Ii0] * r0 + ms[Ii0 + 1] * r1 + ms[Ii0 + 2] * r2
    xd[7] = ms[Ii0 + 3] * r0 + ms[Ii0 + 4] * r1 + ms[Ii0 + 5] * r2
    xd[8] = ms[Ii0 + 6] * r0 + ms[Ii0 + 7] * r1 + ms[Ii0 + 8] * r2
    q0, q1, q2, q3 = x[9], x[10], x[11], x[12]
    xd[9] = 0.5 * (-P * q1 - Q * q2 - R * q3)
    xd[10] = 0.5 * (P * q0 + R * q2 - Q * q3)
    xd[11] = 0.5 * (Q * q0 - R * q1 + P * q3)
    xd[12] = 0.5 * (R * q0 + Q * q1 - P * q2)
    if not uses_ad:  # report the implied alpha-dot
        ad = (u * (wd + P * wyb - Q * wxb - dwz) - w * (ud + Q * wzb - R * wyb - dwx)) / V2
    W = m * G0  # load factor in standard g, defined even with gravity off
    out[L.OUT_V] = V
    out[L.OUT_ALPHA] = A[4]
    out[L.OUT_BETA] = A[5]
    out[L.OUT_NZ] = -Fz / W
    out[L.OUT_NY] = Fy / W
    out[L.OUT_NX] = Fx / W
    out[L.OUT_QBAR] = qbar
    out[L.OUT_MACH] = V / asound
    out[L.OUT_THRUST] = Ttot
    out[L.OUT_ALPHA_DOT] = ad
    out[L.OUT_RHO] = rho
    out[L.OUT_F], out[L.OUT_F + 1], out[L.OUT_F + 2] = Fx, Fy, Fz
    out[L.OUT_M], out[L.OUT_M + 1], out[L.OUT_M + 2] = Mx, My, Mz
    out[L.OUT_FA], out[L.OUT_FA + 1], out[L.OUT_FA + 2] = Fax, Fay, Faz
    out[L.OUT_MA], out[L.OUT_MA + 1], out[L.OUT_MA + 2] = Max, May, Maz
    out[L.OUT_CO], out[L.OUT_CO + 1], out[L.OUT_CO + 2] = CX, CY, CZ
    out[L.OUT_CO + 3], out[L.OUT_CO + 4], out[L.OUT_CO + 5] = Cl, Cm, Cn
    out[L.OUT_UAIR], out[L.OUT_UAIR + 1], out[L.OUT_UAIR + 2] = u, v, w


@njit(cache=True, error_model="numpy", inline="always")
def forget(W):
    """Invalidate the memos of the workspace W (the mass state, the aero model's derivative
    set): its next evaluation may be of another aircraft."""
    W[_W_MEMO] = 0.0
    W[_W_AERO] = 0.0


@njit(cache=True, error_model="numpy")
def scratch():
    """The scratch arrays of one right-hand-side evaluation: mass state, wind and its rate,
    coefficients and their alpha-dot part, air data."""
    return (np.zeros(L.NMS), np.zeros(3), np.zeros(3), np.zeros(L.NAERO_OUT), np.zeros(L.NAERO_OUT), np.zeros(NAIR))


@njit(cache=True, error_model="numpy")
def rhs(t, x, u_ol, cfg, crate, M, W, S, closed_loop, out, u, xd):
    """State derivative xd of the packed aircraft M at (t, x) with open-loop control values
    u_ol and configuration cfg (rate crate); the controls actually applied (controllers
    added, clipped) go to u, the outputs (layout.OUT_*) to out.  W: workspace (NW) of the
    controllers; S: the scratch arrays of :func:`scratch`, allocated once by the caller."""
    # borrowed views (flightdyn.engine.refs): no reference counting in the evaluation
    AF, AI, MF, MI, E, ENV, G, TG, TI, TV, CI, KI, KF, KL, UMIN, UMAX, REF = borrow_model(M)
    ms, wn, dwn, co, dco, A = (
        borrowed(S[0]),
        borrowed(S[1]),
        borrowed(S[2]),
        borrowed(S[3]),
        borrowed(S[4]),
        borrowed(S[5]),
    )
    x, u_ol, cfg, crate, W = borrowed(x), borrowed(u_ol), borrowed(cfg), borrowed(crate), borrowed(W)
    out, u, xd = borrowed(out), borrowed(u), borrowed(xd)
    if MI[L.MI_TYPE] == L.MASS_CONSTANT:
        # a constant mass state: computed at the first evaluation with this workspace
        if W[_W_MEMO] != 1.0:
            mass_state(MF, MI, TG, TI, TV, t, cfg, crate, ms)
            W[_W_MEMO] = 1.0
    elif MI[L.MI_TYPE] == L.MASS_POINT_MASSES:
        # moving point masses depend on the configuration and its rate only: recomputed when
        # they change (a stepped or fixed configuration holds them over most evaluations)
        n = cfg.shape[0]
        same = W[_W_MEMO] == 1.0
        if same:
            for k in range(n):
                if W[_W_MEMO + 1 + k] != cfg[k] or W[_W_MEMO + 1 + NCFG_MAX + k] != crate[k]:
                    same = False
                    break
        if not same:
            mass_state(MF, MI, TG, TI, TV, t, cfg, crate, ms)
            W[_W_MEMO] = 1.0
            for k in range(n):
                W[_W_MEMO + 1 + k] = cfg[k]
                W[_W_MEMO + 1 + NCFG_MAX + k] = crate[k]
    else:
        mass_state(MF, MI, TG, TI, TV, t, cfg, crate, ms)
    if CI[L.CFG_IDOT] == 0:
        for k in range(9):
            ms[L.MS_IDOT + k] = 0.0
    wind(ENV, G, TG, TI, TV, t, wn, dwn)
    air_data(x, wn, A)
    Tk, pk, rho, asound = isa(-x[2])
    nu = u_ol.shape[0]
    for j in range(nu):
        u[j] = u_ol[j]
    if closed_loop and KI.shape[0] > 0:
        bus = W[_W_BUS : _W_BUS + CI[L.CFG_NBUS]]
        bus_base(t, x, A, rho, asound, cfg, bus)
        controllers(KI, KF, KL, TG, TI, TV, x, 13, W, _W_BUS, _W_SCR, u, UMIN, UMAX, xd)
    elif closed_loop:
        for j in range(nu):
            u[j] = min(max(u[j], UMIN[j]), UMAX[j])
    V, alpha, beta = A[3], A[4], A[5]
    span, chord = REF[1], REF[2]
    # the coefficients at zero alpha-dot and their alpha-dot slope, solved for in assemble
    aero_coeffs(AF, AI, TG, TI, TV, u, cfg, V, alpha, beta, x[6], x[7], x[8], 0.0, span, chord, co, dco, W, _W_AERO)
    uses_ad = AI[L.AI_USES_AD] != 0
    assemble(x, A, co, dco, uses_ad, REF, ms, E, u, rho, asound, dwn, ENV[L.ENV_G], xd, out)


@njit(cache=True, error_model="numpy", inline="always")
def config_at(CI, TG, TI, TV, t, cfg, crate):
    """The configuration vector and its rate from the schedule (zeros without one)."""
    if CI[L.CFG_TABLE] >= 0:
        schedule(CI[L.CFG_TABLE], CI[L.CFG_SMOOTH] != 0, t, TG, TI, TV, cfg, crate)
    else:
        for k in range(cfg.shape[0]):
            cfg[k] = 0.0
            crate[k] = 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _stop_code(x, out, limits):
    for j in range(x.shape[0]):
        if not math.isfinite(x[j]):
            return 6
    h = -x[2]
    if h <= limits[0]:
        return 1
    if h > limits[5]:
        return 7
    if out[L.OUT_NZ] > limits[2]:
        return 2
    if out[L.OUT_NZ] < limits[1]:
        return 3
    if out[L.OUT_V] > limits[3]:
        return 4
    if max(abs(x[6]), abs(x[7]), abs(x[8])) > limits[4]:
        return 5
    return 0


@njit(cache=True, error_model="numpy", inline="always")
def scratch_views(b, o):
    """The arrays of :func:`scratch` as views of ``b`` from offset o (NSCRATCH values)."""
    o1 = o + L.NMS
    o2 = o1 + 3
    o3 = o2 + 3
    o4 = o3 + L.NAERO_OUT
    o5 = o4 + L.NAERO_OUT
    return (b[o:o1], b[o1:o2], b[o2:o3], b[o3:o4], b[o4:o5], b[o5 : o5 + NAIR])


NSCRATCH = L.NMS + 6 + 2 * L.NAERO_OUT + NAIR


@njit(cache=True, error_model="numpy", inline="always")
def loop_size(nu, ncfg):
    """The length of an RK4 loop's scratch before its states (:func:`loop_views`)."""
    return NW + NSCRATCH + L.NOUT + 4 * nu + 2 * ncfg


@njit(cache=True, error_model="numpy", inline="always")
def loop_views(b, nu, ncfg):
    """An RK4 loop's scratch as views of ``b``: the workspace W, the evaluation's scratch S,
    the outputs, the applied and the three stages' controls, the configuration and its rate,
    and the offset after them (:func:`loop_size`)."""
    W = b[0:NW]
    S = scratch_views(b, NW)
    o = NW + NSCRATCH
    out = b[o : o + L.NOUT]
    o += L.NOUT
    u, ua, ub, uc = b[o : o + nu], b[o + nu : o + 2 * nu], b[o + 2 * nu : o + 3 * nu], b[o + 3 * nu : o + 4 * nu]
    o += 4 * nu
    cfg, crate = b[o : o + ncfg], b[o + ncfg : o + 2 * ncfg]
    return W, S, out, u, ua, ub, uc, cfg, crate, o + 2 * ncfg


@njit(cache=True, error_model="numpy")
def rk4(x0, U, t0, dt, n, M, limits, every, XS, US, TS, XL, UL, OL, U0):
    """Integrate n fixed RK4 steps from (t0, x0); U (n, 3, nu) holds the open-loop controls at
    t, t + dt/2, t + dt of every step.  The quaternion is renormalised after each step.  Every
    ``every`` steps the state, the applied controls and the time are recorded in XS, US, TS.
    XL[0], XL[1] (and UL, OL) hold the previous and the last state; U0 the controls applied at t0.  Returns (steps done,
    records written, stop code): 0 ok, 1 ground, 2 nz high, 3 nz low, 4 speed, 5 rate,
    6 non-finite, 7 altitude above the envelope.  The loop works on borrowed views
    (:mod:`flightdyn.engine.refs`) of its arguments and of its one scratch buffer."""
    M = borrow_model(M)
    U, limits, XS, US, TS = borrowed(U), borrowed(limits), borrowed(XS), borrowed(US), borrowed(TS)
    XL, UL, OL, U0 = borrowed(XL), borrowed(UL), borrowed(OL), borrowed(U0)
    CI, TG, TI, TV = M[10], M[7], M[8], M[9]
    nx = x0.shape[0]
    nu = U.shape[2]
    ncfg = CI[L.CFG_N]
    buf = np.zeros(loop_size(nu, ncfg) + 6 * nx)
    b = borrowed(buf)
    W, S, out, u, ua, ub, uc, cfg, crate, o = loop_views(b, nu, ncfg)
    K = b[o : o + 4 * nx].reshape((4, nx))  # k1 .. k4
    xt, x = b[o + 4 * nx : o + 5 * nx], b[o + 5 * nx : o + 6 * nx]
    for j in range(nx):
        x[j] = x0[j]
    for j in range(nu):
        ua[j] = U[0, 0, j]
    config_at(CI, TG, TI, TV, t0, cfg, crate)
    nrec = 0
    h = 0.5 * dt
    # one evaluation per pass: the start (k1 at t0), then per step the stages k2, k3, k4 and
    # the new point, which serves the stop criteria and the next step's k1
    for e in range(4 * n + 1):
        i = (e - 1) // 4
        stage = (e - 1) % 4 if e > 0 else 3
        t = t0 + i * dt
        if e == 0:
            tt, uu, dest = t0, ua, 0
            for j in range(nx):
                xt[j] = x[j]
        elif stage == 0:
            for j in range(nu):
                ub[j] = U[i, 1, j]
                uc[j] = U[i, 2, j]
            config_at(CI, TG, TI, TV, t + h, cfg, crate)
            for j in range(nx):
                xt[j] = x[j] + h * K[0, j]
            tt, uu, dest = t + h, ub, 1
        elif stage == 1:
            for j in range(nx):
                xt[j] = x[j] + h * K[1, j]
            tt, uu, dest = t + h, ub, 2
        elif stage == 2:
            config_at(CI, TG, TI, TV, t + dt, cfg, crate)
            for j in range(nx):
                xt[j] = x[j] + dt * K[2, j]
            tt, uu, dest = t + dt, uc, 3
        else:
            XL[0, :] = x
            UL[0, :] = UL[1, :]
            OL[0, :] = OL[1, :]
            for j in range(nx):
                x[j] = x[j] + dt / 6.0 * (K[0, j] + 2.0 * K[1, j] + 2.0 * K[2, j] + K[3, j])
            nq = math.sqrt(x[9] * x[9] + x[10] * x[10] + x[11] * x[11] + x[12] * x[12])
            for j in range(9, 13):
                x[j] /= nq
            for j in range(nx):
                xt[j] = x[j]
            tt, uu, dest = t0 + (i + 1) * dt, uc, 0
        rhs(tt, xt, uu, cfg, crate, M, W, S, CLOSED_LOOP, out, u, K[dest])
        if stage != 3:
            continue
        XL[1, :] = x
        UL[1, :] = u
        OL[1, :] = out
        if e == 0:
            U0[:] = u
            continue
        code = _stop_code(x, out, limits)
        if code != 0:
            keep_alive(buf)
            return i + 1, nrec, code
        if (i + 1) % every == 0:
            XS[nrec, :] = x
            US[nrec, :] = u
            TS[nrec] = tt
            nrec += 1
    keep_alive(buf)
    return n, nrec, 0


@njit(cache=True, error_model="numpy")
def evaluate_batch(ts, X, U, CFG, CFGR, M, closed_loop, XD, OUT, UOUT):
    """The right-hand side at N points (ts[i], X[i], U[i], CFG[i], CFGR[i])."""
    M = borrow_model(M)
    X, U, CFG, CFGR, XD, OUT, UOUT = (
        borrowed(X),
        borrowed(U),
        borrowed(CFG),
        borrowed(CFGR),
        borrowed(XD),
        borrowed(OUT),
        borrowed(UOUT),
    )
    nx, nu, nc = X.shape[1], U.shape[1], CFG.shape[1]
    buf = np.zeros(NW + NSCRATCH + 2 * nx + 2 * nu + 2 * nc + L.NOUT)
    b = borrowed(buf)
    W = b[0:NW]
    S = scratch_views(b, NW)
    o = NW + NSCRATCH
    x, xd = b[o : o + nx], b[o + nx : o + 2 * nx]
    o += 2 * nx
    u, uo = b[o : o + nu], b[o + nu : o + 2 * nu]
    o += 2 * nu
    cf, cr = b[o : o + nc], b[o + nc : o + 2 * nc]
    o += 2 * nc
    out = b[o : o + L.NOUT]
    for i in range(X.shape[0]):
        for j in range(nx):
            x[j] = X[i, j]
        for j in range(nu):
            u[j] = U[i, j]
        for j in range(nc):
            cf[j] = CFG[i, j]
            cr[j] = CFGR[i, j]
        rhs(ts[i], x, u, cf, cr, M, W, S, closed_loop, out, uo, xd)
        for j in range(nx):
            XD[i, j] = xd[j]
        for j in range(nu):
            UOUT[i, j] = uo[j]
        for k in range(L.NOUT):
            OUT[i, k] = out[k]
    keep_alive(buf)


@njit(cache=True, error_model="numpy")
def air_batch(X, WN, OUT):
    """Air data (layout NAIR) of N states in the winds WN (N, 3)."""
    for i in range(X.shape[0]):
        air_data(X[i], WN[i], OUT[i])


@njit(cache=True, error_model="numpy")
def assemble_batch(X, A, CO, DCO, uses_ad, REF, MS, E, U, RHO, ASOUND, DWN, g, XD, OUT):
    """:func:`assemble` over N points, for aerodynamic models written in Python."""
    for i in range(X.shape[0]):
        assemble(X[i], A[i], CO[i], DCO[i], uses_ad, REF, MS[i], E, U[i], RHO[i], ASOUND[i], DWN[i], g, XD[i], OUT[i])


@njit(cache=True, error_model="numpy")
def bus_batch(ts, X, U, CFG, M, NBUS, BUS):
    """The controllers' measurement bus at N points (filter outputs from the states X[:, 13:])."""
    W = np.zeros(NW)
    KI = M[11]
    for i in range(X.shape[0]):
        A = W[_W_AIR : _W_AIR + NAIR]
        wn = W[_W_WIND : _W_WIND + 3]
        dwn = W[_W_DWIND : _W_DWIND + 3]
        wind(M[5], M[6], M[7], M[8], M[9], ts[i], wn, dwn)
        air_data(X[i], wn, A)
        Tk, pk, rho, asound = isa(-X[i, 2])
        bus = BUS[i]
        bus_base(ts[i], X[i], A, rho, asound, CFG[i], bus)
        for b in range(KI.shape[0]):
            if KI[b, L.KI_TYPE] == L.CTL_FILTER:
                bus[KI[b, L.KI_B]] = X[i, 13 + KI[b, L.KI_STATE]]
