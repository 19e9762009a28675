"""Ground reactions: gear contact points as springs and dampers with friction, and the RK4
loop of a flight that may roll on a runway.

Each contact point (a row of ``GP``, layout ``GP_*`` below) is fixed in the body at r (from
the cg) and meets flat ground at the altitude ``GE[GE_H]``.  With the penetration
d = z_c + h_ground (NED z of the point, positive when below the ground) and its rate
d_dot, the normal force is N = max(k d + c d_dot, 0) (a spring-damper that can only push;
JSBSim's ``BOGEY`` contact, J. S. Berndt, *JSBSim reference manual*, ground reactions).
Friction acts in the ground plane along the wheel's rolling direction (the body x axis
turned by the steering angle) and across it, Coulomb's law with a linear zone below the
speed ``GE[GE_VEPS]`` so a wheel at rest is held without chatter:

    F_roll = -mu_roll N sat(v_roll / v_eps),   F_side = -mu_side N sat(v_side / v_eps)

with mu_roll = rolling friction + brake x braking friction.  The forces and moments about
the cg are added to the rigid-body derivatives of :func:`flightdyn.engine.core.rhs` (the
same assembly the aircraft's other forces go through) and to its force outputs, so the load
factor includes the gear.  A contact of kind ``STRUCTURE`` (a wing tip, the tail) pushes the
same way but stops the run: the airplane struck the ground.

Ground inputs ``GU``: steering angle [rad, positive turns right], left and right brake
(0..1).  ``GE``: ground altitude [m], friction speed v_eps [m/s].
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import layout as L
from .core import CLOSED_LOOP, _stop_code, config_at, dcm, loop_size, loop_views, rhs
from .refs import borrow_model, borrowed, keep_alive

# contact rows GP[k]: position (3, body axes, from the body origin), spring [N/m], damper
# [N s/m], rolling friction, side friction, braking friction, steerable (1/0), brake group
# (0 none, 1 left, 2 right, 3 both), kind (0 wheel, 1 structure), maximum compression [m]
GP_POS, GP_K, GP_C, GP_MU_ROLL, GP_MU_SIDE, GP_MU_BRAKE, GP_STEER, GP_BRAKE, GP_KIND, GP_MAX = (
    0,
    3,
    4,
    5,
    6,
    7,
    8,
    9,
    10,
    11,
)
NGP = 12
WHEEL, STRUCTURE = 0, 1
GU_STEER, GU_BRAKE_L, GU_BRAKE_R = 0, 1, 2
NGU = 3
GE_H, GE_VEPS = 0, 1
NGE = 2
# per-contact record: compression [m], normal force [N]
NGS = 2
# stop codes of the ground loop beyond the kernel's (core.rk4): 8 structure strike, 9 gear
# compressed beyond its travel
STOP_STRUCTURE, STOP_GEAR = 8, 9


@njit(cache=True, error_model="numpy", inline="always")
def _sat(x):
    return min(max(x, -1.0), 1.0)


@njit(cache=True, error_model="numpy")
def ground_forces(x, GP, GU, GE, ms, F, Mo, GS):
    """Ground reaction force (body axes) and moment about the cg of every contact of GP at
    state x into F, Mo; compression and normal force of each contact into GS.  Returns the
    stop code of the contacts (0, STOP_STRUCTURE or STOP_GEAR)."""
    c00, c01, c02, c10, c11, c12, c20, c21, c22 = dcm(x)
    ub, vb, wb, P, Q, R = x[3], x[4], x[5], x[6], x[7], x[8]
    cgx, cgy, cgz = ms[L.MS_CG], ms[L.MS_CG + 1], ms[L.MS_CG + 2]
    hg = GE[GE_H]
    veps = max(GE[GE_VEPS], 1e-6)
    for j in range(3):
        F[j] = 0.0
        Mo[j] = 0.0
    code = 0
    for k in range(GP.shape[0]):
        rx, ry, rz = GP[k, 0] - cgx, GP[k, 1] - cgy, GP[k, 2] - cgz
        zc = x[2] + c02 * rx + c12 * ry + c22 * rz
        d = zc + hg
        GS[k, 0] = max(d, 0.0)
        GS[k, 1] = 0.0
        if d <= 0.0:
            continue
        # velocity of the point, body then NED
        vx = ub + Q * rz - R * ry
        vy = vb + R * rx - P * rz
        vz = wb + P * ry - Q * rx
        vn = c00 * vx + c10 * vy + c20 * vz
        ve = c01 * vx + c11 * vy + c21 * vz
        vd = c02 * vx + c12 * vy + c22 * vz
        N = max(GP[k, GP_K] * d + GP[k, GP_C] * vd, 0.0)
        GS[k, 1] = N
        if GP[k, GP_KIND] == STRUCTURE:
            code = STOP_STRUCTURE
        elif d > GP[k, GP_MAX] and code == 0:
            code = STOP_GEAR
        # rolling direction: body x turned by the steering angle, in the ground plane
        s = GU[GU_STEER] if GP[k, GP_STEER] != 0.0 else 0.0
        cs, ss = math.cos(s), math.sin(s)
        en, ee = c00 * cs + c10 * ss, c01 * cs + c11 * ss
        nrm = math.sqrt(en * en + ee * ee)
        if nrm < 1e-9:  # the wheel points straight down: no rolling direction
            en, ee = 1.0, 0.0
        else:
            en, ee = en / nrm, ee / nrm
        v_roll = vn * en + ve * ee
        v_side = -vn * ee + ve * en
        g = int(GP[k, GP_BRAKE])
        brake = 0.0
        if g == 1 or g == 3:
            brake = GU[GU_BRAKE_L]
        if g == 2:
            brake = GU[GU_BRAKE_R]
        if g == 3:
            brake = 0.5 * (GU[GU_BRAKE_L] + GU[GU_BRAKE_R])
        mu_r = GP[k, GP_MU_ROLL] + min(max(brake, 0.0), 1.0) * GP[k, GP_MU_BRAKE]
        fr = -mu_r * N * _sat(v_roll / veps)
        fs = -GP[k, GP_MU_SIDE] * N * _sat(v_side / veps)
        Fn = fr * en - fs * ee
        Fe = fr * ee + fs * en
        Fd = -N
        fx = c00 * Fn + c01 * Fe + c02 * Fd
        fy = c10 * Fn + c11 * Fe + c12 * Fd
        fz = c20 * Fn + c21 * Fe + c22 * Fd
        F[0] += fx
        F[1] += fy
        F[2] += fz
        Mo[0] += ry * fz - rz * fy
        Mo[1] += rz * fx - rx * fz
        Mo[2] += rx * fy - ry * fx
    return code


@njit(cache=True, error_model="numpy")
def rhs_ground(t, x, u_ol, cfg, crate, M, W, S, out, u, xd, GP, GU, GE, F, Mo, GS):
    """:func:`flightdyn.engine.core.rhs` plus the ground reactions; returns the contacts'
    stop code.  out's total force, moment and load factors include the gear."""
    rhs(t, x, u_ol, cfg, crate, M, W, S, CLOSED_LOOP, out, u, xd)
    if GP.shape[0] == 0:
        return 0
    ms = S[0]
    code = ground_forces(x, GP, GU, GE, ms, F, Mo, GS)
    m = ms[L.MS_M]
    xd[3] += F[0] / m
    xd[4] += F[1] / m
    xd[5] += F[2] / m
    Ii = L.MS_IINV
    xd[6] += ms[Ii] * Mo[0] + ms[Ii + 1] * Mo[1] + ms[Ii + 2] * Mo[2]
    xd[7] += ms[Ii + 3] * Mo[0] + ms[Ii + 4] * Mo[1] + ms[Ii + 5] * Mo[2]
    xd[8] += ms[Ii + 6] * Mo[0] + ms[Ii + 7] * Mo[1] + ms[Ii + 8] * Mo[2]
    for j in range(3):
        out[L.OUT_F + j] += F[j]
        out[L.OUT_M + j] += Mo[j]
    Wt = m * 9.80665
    out[L.OUT_NX] = out[L.OUT_F] / Wt
    out[L.OUT_NY] = out[L.OUT_F + 1] / Wt
    out[L.OUT_NZ] = -out[L.OUT_F + 2] / Wt
    return code


@njit(cache=True, error_model="numpy")
def rk4_ground(x0, U, t0, dt, n, M, GP, GU, GE, limits, XS, US, OS, GSS):
    """n RK4 steps of dt from (t0, x0) with the ground reactions; U (n, 3, nu) the open-loop
    controls at t, t + dt/2, t + dt of every step.  After every step the state, applied
    controls, outputs and contact records go to XS[i], US[i], OS[i], GSS[i].  limits as
    :func:`flightdyn.engine.core.rk4` (the altitude floor is not used: the ground is the gear
    and the structure contacts).  Returns (steps done, stop code)."""
    M = borrow_model(M)
    U, GP, GU, GE = borrowed(U), borrowed(GP), borrowed(GU), borrowed(GE)
    XS, US, OS, GSS = borrowed(XS), borrowed(US), borrowed(OS), borrowed(GSS)
    CI, TG, TI, TV = M[10], M[7], M[8], M[9]
    nx = x0.shape[0]
    nu = U.shape[2]
    ncfg = CI[L.CFG_N]
    ngs = GP.shape[0] * NGS
    buf = np.zeros(loop_size(nu, ncfg) + 6 + ngs + 6 * nx)
    b = borrowed(buf)
    W, S, out, u, ua, ub, uc, cfg, crate, o = loop_views(b, nu, ncfg)
    F, Mo = b[o : o + 3], b[o + 3 : o + 6]
    o += 6
    GS = b[o : o + ngs].reshape((GP.shape[0], NGS))
    o += ngs
    k1, k2, k3, k4 = b[o : o + nx], b[o + nx : o + 2 * nx], b[o + 2 * nx : o + 3 * nx], b[o + 3 * nx : o + 4 * nx]
    xt, x = b[o + 4 * nx : o + 5 * nx], b[o + 5 * nx : o + 6 * nx]
    for j in range(nx):
        x[j] = x0[j]
    lim = limits.copy()
    lim[0] = -1e9
    for j in range(nu):
        ua[j] = U[0, 0, j]
    config_at(CI, TG, TI, TV, t0, cfg, crate)
    rhs_ground(t0, x, ua, cfg, crate, M, W, S, out, u, k1, GP, GU, GE, F, Mo, GS)
    h = 0.5 * dt
    for i in range(n):
        t = t0 + i * dt
        for j in range(nu):
            ub[j] = U[i, 1, j]
            uc[j] = U[i, 2, j]
        config_at(CI, TG, TI, TV, t + h, cfg, crate)
        for j in range(nx):
            xt[j] = x[j] + h * k1[j]
        rhs_ground(t + h, xt, ub, cfg, crate, M, W, S, out, u, k2, GP, GU, GE, F, Mo, GS)
        for j in range(nx):
            xt[j] = x[j] + h * k2[j]
        rhs_ground(t + h, xt, ub, cfg, crate, M, W, S, out, u, k3, GP, GU, GE, F, Mo, GS)
        config_at(CI, TG, TI, TV, t + dt, cfg, crate)
        for j in range(nx):
            xt[j] = x[j] + dt * k3[j]
        rhs_ground(t + dt, xt, uc, cfg, crate, M, W, S, out, u, k4, GP, GU, GE, F, Mo, GS)
        for j in range(nx):
            x[j] = x[j] + dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
        nq = math.sqrt(x[9] * x[9] + x[10] * x[10] + x[11] * x[11] + x[12] * x[12])
        for j in range(9, 13):
            x[j] /= nq
        code = rhs_ground(t + dt, x, uc, cfg, crate, M, W, S, out, u, k1, GP, GU, GE, F, Mo, GS)
        XS[i, :] = x
        US[i, :] = u
        OS[i, :] = out
        GSS[i, :, :] = GS
        if code == 0:
            code = _stop_code(x, out, lim)
        if code != 0:
            keep_alive(buf)
            return i + 1, code
    keep_alive(buf)
    return n, 0
