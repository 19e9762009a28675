"""Compiled kernels of the controllers: the measurement bus and the controller blocks.

The bus holds quantities that are functions of the state alone (layout.BUS_NAMES, then the
configuration variables, then the outputs of filters), so no controller closes an algebraic
loop.  Blocks run in their order; each adds its output to one or more controls, the sum with
the trim value and the open-loop inputs is clipped at the control limits, and the
controller states' derivatives are returned with the plant's.  The Python classes and the
file format are in :mod:`flightdyn.controllers`.
"""

from __future__ import annotations

import math

from numba import njit

from . import layout as L
from .models import lookup_1d


@njit(cache=True, error_model="numpy", inline="always")
def bus_base(t, x, A, rho, asound, config, bus):
    """Fill the state-only part of the bus from the state x (13), its air data A
    (core.air_data: air-relative velocity, V, alpha, beta, body wind, the DCM) and the
    density and speed of sound; then the configuration values."""
    c00, c01, c02, c12, c22 = A[9], A[10], A[11], A[14], A[17]
    # Euler angles from the DCM (Stevens, Lewis & Johnson, 3rd ed., eq. 1.3-11)
    phi = math.atan2(c12, c22)
    theta = -math.asin(min(1.0, max(-1.0, c02)))
    psi = math.atan2(c01, c00)
    P, Q, R = x[6], x[7], x[8]
    sp, cp = math.sin(phi), math.cos(phi)
    ct = math.cos(theta)
    ct = max(ct, 1e-9) if ct >= 0 else min(ct, -1e-9)
    # Euler-angle rates (Stevens, Lewis & Johnson, 3rd ed., eq. 1.4-4)
    phi_d = P + math.tan(theta) * (Q * sp + R * cp)
    theta_d = Q * cp - R * sp
    psi_d = (Q * sp + R * cp) / ct
    u, v, w = x[3], x[4], x[5]
    vn = c00 * u + A[12] * v + A[15] * w  # NED velocity, C^T v
    ve = c01 * u + A[13] * v + A[16] * w
    vd = c02 * u + c12 * v + c22 * w
    vg = math.sqrt(vn * vn + ve * ve + vd * vd)
    V = A[3]
    vals = (
        t,
        x[0],
        x[1],
        -x[2],
        u,
        v,
        w,
        P,
        Q,
        R,
        phi,
        theta,
        psi,
        V,
        A[4],
        A[5],
        0.5 * rho * V * V,
        V / asound,
        -vd,
        phi_d,
        theta_d,
        psi_d,
        vn,
        ve,
        math.asin(min(1.0, max(-1.0, -vd / vg))) if vg > 1e-9 else 0.0,
    )
    for k in range(L.NBUS_BASE):
        bus[k] = vals[k]
    for k in range(config.shape[0]):
        bus[L.NBUS_BASE + k] = config[k]


@njit(cache=True, error_model="numpy", inline="always")
def _gains(KI, KF, TG, TI, TV, b, W, bo, n, const_off, g):
    """The block's gains: constant (KF) or scheduled on a bus signal (its gain table)."""
    tid = KI[b, L.KI_GAINS]
    if tid < 0:
        for k in range(n):
            g[k] = KF[const_off + k]
    else:
        lookup_1d(tid, W[bo + KI[b, L.KI_SCHED]], TG, TI, TV, g)


@njit(cache=True, error_model="numpy", inline="always")
def controllers(KI, KF, KL, TG, TI, TV, x, xo, W, bo, so, u, umin, umax, xd):
    """Run every block: filters write their outputs on the bus, PID and state-feedback blocks
    add to ``u`` (open-loop values in, closed-loop and clipped values out); the derivatives
    of the controller states go to ``xcd``.

    PID (u += kp e + ki xi + kd de/dt, e = setpoint - measure, SI gains): the derivative is
    the exact kinematic rate of the measure where it has one (altitude, Euler angles), else
    the rate of a first-order filter of e with time constant tf; the output is limited to
    [out_min, out_max] (absolute control values); anti-windup by conditional integration
    (the integrator stops while its control is saturated in the direction it pushes;
    Astrom & Hagglund, *Advanced PID Control*, 2006, sec. 3.5).
    State feedback: u += -K [x - x_ref; xi], xi_dot = setpoint - measure (LQR with
    integral action; Stevens, Lewis & Johnson, 3rd ed., sec. 5.7), same anti-windup.
    Linear system: xc_dot = A xc + B (y - y_ref), u += C xc + D (y - y_ref) + u_bias, every
    matrix (and y_ref, u_bias) in one gain vector, so a schedule switches or blends them
    together (no anti-windup: a general linear controller has no single integrator to stop).

    Arrays are passed whole with offsets: the controller states are x[xo:], their
    derivatives xd[xo:], the bus W[bo:], the scratch (64 gains, then 2 n_controls) W[so:].
    """
    nb = KI.shape[0]
    nu = u.shape[0]
    # first pass: filter outputs (their states) on the bus
    for b in range(nb):
        if KI[b, L.KI_TYPE] == L.CTL_FILTER:
            W[bo + KI[b, L.KI_B]] = x[xo + KI[b, L.KI_STATE]]
    g = W[so : so + 64]
    ao = so + 64  # W[ao + j]: the controllers' sum on control j
    sa = so + 64 + nu  # W[sa + j]: +1 saturated high, -1 low
    for j in range(nu):
        W[ao + j] = 0.0
        W[sa + j] = 0.0
    for b in range(nb):
        kind = KI[b, L.KI_TYPE]
        if kind == L.CTL_PID:
            ko = KI[b, L.KI_KF]
            s = KI[b, L.KI_STATE]
            e = KF[ko] - W[bo + KI[b, L.KI_A]]
            _gains(KI, KF, TG, TI, TV, b, W, bo, 3, ko + 4, g)
            if KI[b, L.KI_C] >= 0:
                ed = -W[bo + KI[b, L.KI_C]]
            else:
                ed = (e - x[xo + s + 1]) / KF[ko + 3]
            out = g[0] * e + g[1] * x[xo + s] + g[2] * ed
            j = KI[b, L.KI_B]
            W[ao + j] += out
        elif kind == L.CTL_STATE_FEEDBACK:
            ns, nc, ni = KI[b, L.KI_A], KI[b, L.KI_B], KI[b, L.KI_C]
            ko, lo, s = KI[b, L.KI_KF], KI[b, L.KI_KL], KI[b, L.KI_STATE]
            ncol = ns + ni
            _gains(KI, KF, TG, TI, TV, b, W, bo, nc * ncol, ko + ns + ni, g)
            for r in range(nc):
                acc = 0.0
                for c in range(ns):
                    acc += g[r * ncol + c] * (W[bo + KL[lo + c]] - KF[ko + c])
                for c in range(ni):
                    acc += g[r * ncol + ns + c] * x[xo + s + c]
                W[ao + KL[lo + ns + r]] -= acc
        elif kind == L.CTL_LINEAR:
            n, m, p = KI[b, L.KI_A], KI[b, L.KI_B], KI[b, L.KI_C]
            lo, s = KI[b, L.KI_KL], KI[b, L.KI_STATE]
            ng = n * n + n * m + p * n + p * m + m + p
            _gains(KI, KF, TG, TI, TV, b, W, bo, ng, KI[b, L.KI_KF], g)
            oc, od, oy = n * n + n * m, n * n + n * m + p * n, n * n + n * m + p * n + p * m
            for r in range(p):
                acc = g[oy + m + r]
                for c in range(n):
                    acc += g[oc + r * n + c] * x[xo + s + c]
                for c in range(m):
                    acc += g[od + r * m + c] * (W[bo + KL[lo + c]] - g[oy + c])
                W[ao + KL[lo + m + r]] += acc
    # PID output limits act on the PID's own control value
    for b in range(nb):
        if KI[b, L.KI_TYPE] == L.CTL_PID:
            ko = KI[b, L.KI_KF]
            j = KI[b, L.KI_B]
            v = u[j] + W[ao + j]
            if v > KF[ko + 2]:
                W[ao + j] = KF[ko + 2] - u[j]
            elif v < KF[ko + 1]:
                W[ao + j] = KF[ko + 1] - u[j]
    for j in range(nu):  # sat: +1 saturated high, -1 low
        v = u[j] + W[ao + j]
        if v >= umax[j]:
            v = umax[j]
            W[sa + j] = 1.0
        elif v <= umin[j]:
            v = umin[j]
            W[sa + j] = -1.0
        u[j] = v
    for b in range(nb):
        kind = KI[b, L.KI_TYPE]
        s = KI[b, L.KI_STATE]
        if kind == L.CTL_FILTER:
            ko = KI[b, L.KI_KF]
            xd[xo + s] = (W[bo + KI[b, L.KI_A]] - x[xo + s]) / KF[ko]
        elif kind == L.CTL_PID:
            ko = KI[b, L.KI_KF]
            j = KI[b, L.KI_B]
            e = KF[ko] - W[bo + KI[b, L.KI_A]]
            _gains(KI, KF, TG, TI, TV, b, W, bo, 3, ko + 4, g)
            push = g[1] * e
            hi_lim = min(KF[ko + 2], umax[j])
            lo_lim = max(KF[ko + 1], umin[j])
            frozen = (u[j] >= hi_lim and push > 0.0) or (u[j] <= lo_lim and push < 0.0)
            xd[xo + s] = 0.0 if frozen else e
            xd[xo + s + 1] = (e - x[xo + s + 1]) / KF[ko + 3] if KI[b, L.KI_C] < 0 else 0.0
        elif kind == L.CTL_STATE_FEEDBACK:
            ns, nc, ni = KI[b, L.KI_A], KI[b, L.KI_B], KI[b, L.KI_C]
            ko, lo = KI[b, L.KI_KF], KI[b, L.KI_KL]
            ncol = ns + ni
            _gains(KI, KF, TG, TI, TV, b, W, bo, nc * ncol, ko + ns + ni, g)
            for c in range(ni):
                e = KF[ko + ns + c] - W[bo + KL[lo + ns + nc + c]]
                frozen = False
                for r in range(nc):
                    j = KL[lo + ns + r]
                    push = -g[r * ncol + ns + c] * e
                    if (W[sa + j] > 0 and push > 0) or (W[sa + j] < 0 and push < 0):
                        frozen = True
                xd[xo + s + c] = 0.0 if frozen else e
        elif kind == L.CTL_LINEAR:
            n, m, p = KI[b, L.KI_A], KI[b, L.KI_B], KI[b, L.KI_C]
            lo = KI[b, L.KI_KL]
            ng = n * n + n * m + p * n + p * m + m + p
            _gains(KI, KF, TG, TI, TV, b, W, bo, ng, KI[b, L.KI_KF], g)
            oy = n * n + n * m + p * n + p * m
            for r in range(n):
                acc = 0.0
                for c in range(n):
                    acc += g[r * n + c] * x[xo + s + c]
                for c in range(m):
                    acc += g[n * n + r * m + c] * (W[bo + KL[lo + c]] - g[oy + c])
                xd[xo + s + r] = acc
