"""Compiled kernels of the aircraft's parts: atmosphere, tables, aerodynamics, mass, propulsion,
wind, configuration schedules.  Arithmetic only, scalar, one kernel per model; each model's
Python class (aero/derivatives.py, aero/rotary.py, mass.py, ...) packs its parameters into the
flat arrays these kernels read (slots named in :mod:`flightdyn.engine.layout`) and calls the
same kernel for its own numpy-facing methods, so every equation exists once.

Sources are cited where each equation is used; the model classes' docstrings give the
complete description.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..atmosphere import G0, GAMMA, ISA_LAYERS, R_AIR, RHO0
from . import layout as L

_B0, _T0b, _L0, _P0b = ISA_LAYERS[0]
_B1, _T1b, _L1, _P1b = ISA_LAYERS[1]
_B2, _T2b, _L2, _P2b = ISA_LAYERS[2]


# ------------------------------------------------------------------------------ atmosphere
@njit(cache=True, error_model="numpy", inline="always")
def isa(h):
    """(T [K], p [Pa], rho [kg/m^3], a [m/s]) of the ISA at geopotential altitude h [m]
    (U.S. Standard Atmosphere 1976, three layers; the troposphere continued below 0 m and the
    top layer above 32 km)."""
    if h < _B1:
        T = _T0b + _L0 * (h - _B0)
        p = _P0b * (T / _T0b) ** (-G0 / (_L0 * R_AIR))
    elif h < _B2:
        T = _T1b
        p = _P1b * math.exp(-G0 * (h - _B1) / (R_AIR * T))
    else:
        T = _T2b + _L2 * (h - _B2)
        p = _P2b * (T / _T2b) ** (-G0 / (_L2 * R_AIR))
    return T, p, p / (R_AIR * T), math.sqrt(GAMMA * R_AIR * T)


@njit(cache=True, error_model="numpy")
def isa_batch(h, out):
    """ISA over a flat array of altitudes: out[:, 0..3] = T, p, rho, a."""
    for i in range(h.shape[0]):
        T, p, rho, a = isa(h[i])
        out[i, 0] = T
        out[i, 1] = p
        out[i, 2] = rho
        out[i, 3] = a


# ------------------------------------------------------------------------------ tables
@njit(cache=True, error_model="numpy", inline="always")
def _interval(TG, goff, n, x):
    """The segment i (0 <= i <= n - 2) of the increasing grid TG[goff:goff + n] that holds x
    (the last one whose left end is <= x), by bisection."""
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if TG[goff + mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo


@njit(cache=True, error_model="numpy", inline="always")
def lookup_1d(tid, xv, TG, TI, TV, out):
    """A one-dimensional table ``tid`` at the value ``xv`` into ``out``: the case of
    :func:`table_lookup` that gain schedules and configuration families meet on every
    evaluation, without its work arrays."""
    nv = TI[tid, L.TAB_NV]
    n = TI[tid, L.TAB_SIZE]
    goff = TI[tid, L.TAB_GRID]
    voff = TI[tid, L.TAB_VAL]
    if n == 1:
        for k in range(nv):
            out[k] = TV[voff + k]
        return
    xd = min(max(xv, TG[goff]), TG[goff + n - 1])
    i = _interval(TG, goff, n, xd)
    g0, g1 = TG[goff + i], TG[goff + i + 1]
    f = (xd - g0) / (g1 - g0)
    if TI[tid, L.TAB_MODE] == L.TAB_STEP:
        f = 1.0 if xd >= g1 else 0.0
    b0 = voff + i * nv
    b1 = b0 + nv
    if f == 0.0:
        for k in range(nv):
            out[k] = TV[b0 + k]
    elif f == 1.0:
        for k in range(nv):
            out[k] = TV[b1 + k]
    else:
        for k in range(nv):
            out[k] = (1.0 - f) * TV[b0 + k] + f * TV[b1 + k]


@njit(cache=True, error_model="numpy")
def table_lookup(tid, x, TG, TI, TV, out):
    """N-dimensional table ``tid`` at point ``x`` (ndim values) into ``out`` (n_values).

    Multilinear interpolation (mode TAB_LINEAR) or the previous grid point in every
    dimension (TAB_STEP, a switch); outside the grid the edge values are held.  The grid of
    dimension d is TG[grid_off + sum(sizes[:d]) ...]; the values are stored C-ordered over
    the grid, n_values per point.
    """
    nd = TI[tid, L.TAB_NDIM]
    if nd == 1:
        lookup_1d(tid, x[0], TG, TI, TV, out)
        return
    nv = TI[tid, L.TAB_NV]
    step = TI[tid, L.TAB_MODE] == L.TAB_STEP
    goff = TI[tid, L.TAB_GRID]
    voff = TI[tid, L.TAB_VAL]
    idx = np.zeros(L.TAB_MAXDIM, dtype=np.int64)
    frac = np.zeros(L.TAB_MAXDIM)
    stride = np.ones(L.TAB_MAXDIM, dtype=np.int64)
    for d in range(nd):
        n = TI[tid, L.TAB_SIZE + d]
        if n == 1:
            idx[d] = 0
            frac[d] = 0.0
        else:
            xd = min(max(x[d], TG[goff]), TG[goff + n - 1])
            i = _interval(TG, goff, n, xd)
            idx[d] = i
            g0, g1 = TG[goff + i], TG[goff + i + 1]
            f = (xd - g0) / (g1 - g0)
            if step:
                f = 1.0 if xd >= g1 else 0.0
            frac[d] = f
        goff += n
    for d in range(nd - 2, -1, -1):
        stride[d] = stride[d + 1] * TI[tid, L.TAB_SIZE + d + 1]
    for k in range(nv):
        out[k] = 0.0
    for corner in range(1 << nd):
        w = 1.0
        flat = 0
        for d in range(nd):
            if (corner >> d) & 1:
                w *= frac[d]
                flat += (idx[d] + 1) * stride[d]
            else:
                w *= 1.0 - frac[d]
                flat += idx[d] * stride[d]
        if w != 0.0:
            base = voff + flat * nv
            for k in range(nv):
                out[k] += w * TV[base + k]


@njit(cache=True, error_model="numpy", inline="always")
def schedule(tid, smooth, t, TG, TI, TV, val, rate):
    """A time schedule (1-D table over t, n values): value and rate at t.  Piecewise linear,
    or with ``smooth`` a cosine (smoothstep) transition between knots whose rate is
    continuous and zero at each knot.  Held (rate 0) before the first and after the last knot."""
    n = TI[tid, L.TAB_SIZE]
    nv = TI[tid, L.TAB_NV]
    goff = TI[tid, L.TAB_GRID]
    voff = TI[tid, L.TAB_VAL]
    if n == 1 or t <= TG[goff] or t >= TG[goff + n - 1]:
        j = 0 if (n == 1 or t <= TG[goff]) else n - 1
        for k in range(nv):
            val[k] = TV[voff + j * nv + k]
            rate[k] = 0.0
        return
    i = _interval(TG, goff, n, t)
    t0, t1 = TG[goff + i], TG[goff + i + 1]
    s = (t - t0) / (t1 - t0)
    if smooth:
        w = 0.5 - 0.5 * math.cos(math.pi * s)
        dw = 0.5 * math.pi * math.sin(math.pi * s) / (t1 - t0)
    else:
        w = s
        dw = 1.0 / (t1 - t0)
    for k in range(nv):
        a, b = TV[voff + i * nv + k], TV[voff + (i + 1) * nv + k]
        val[k] = a + w * (b - a)
        rate[k] = dw * (b - a)


# ------------------------------------------------------------------------------ aerodynamics
@njit(cache=True, error_model="numpy", inline="always")
def _logistic(z):
    return 1.0 / (1.0 + math.exp(min(700.0, max(-700.0, z))))


@njit(cache=True, error_model="numpy", inline="always")
def stall_blend(D, alpha):
    """sigma(alpha) in [0, 1]: 0 attached, 1 fully stalled (Beard & McLain, *Small Unmanned
    Aircraft*, 2012, eq. 4.10: sigma = (1 + e^-M(a-a+) + e^M(a-a-)) / ((1 + e^-M(a-a+))(1 + e^M(a-a-))),
    that is up + dn - up dn with the two logistic sides; the centres a+, a- solved so the
    lift peaks at CLmax)."""
    if not math.isfinite(D[L.A_STALL_POS]):
        return 0.0
    M = D[L.STALL_SHARP]
    up = _logistic(-M * (alpha - D[L.A_STALL_POS]))
    dn = _logistic(M * (alpha - D[L.A_STALL_NEG]))
    return up + dn - up * dn


@njit(cache=True, error_model="numpy", inline="always")
def control_increments(Dc, deltas):
    """The controls' increments (dCL, dCD, dCY, dCl, dCm, dCn) of the stability-derivative
    model: ``Dc`` the flat (n_controls x 6) control-derivative matrix (CL CD CY Cl Cm Cn per
    control), ``deltas`` the control values in the same order."""
    dCL = 0.0
    dCD = 0.0
    dCY = 0.0
    dCl = 0.0
    dCm = 0.0
    dCn = 0.0
    for j in range(deltas.shape[0]):
        dj = deltas[j]
        if dj != 0.0:
            o = j * L.NCO
            dCL += Dc[o] * dj
            dCD += Dc[o + 1] * dj
            dCY += Dc[o + 2] * dj
            dCl += Dc[o + 3] * dj
            dCm += Dc[o + 4] * dj
            dCn += Dc[o + 5] * dj
    return dCL, dCD, dCY, dCl, dCm, dCn


@njit(cache=True, error_model="numpy", inline="always")
def derivative_coeffs(D, Dc, deltas, V, alpha, beta, P, Q, R, alpha_dot, span, chord, out, slope):
    """The stability-derivative model (aero/derivatives.py docstring: the Navion
    report's equations, polar, stall blend), body-axis coefficients into out[0:6], CL and CD into
    out[6:8], and their derivatives with respect to alpha-dot (the model is affine in it) into
    slope[0:6].  ``Dc`` is the flat (n_controls x 6) control-derivative matrix (CL CD CY Cl Cm
    Cn per control), ``deltas`` the control values in the same order."""
    dCL, dCD, dCY, dCl, dCm, dCn = control_increments(Dc, deltas)
    derivative_core(D, dCL, dCD, dCY, dCl, dCm, dCn, V, alpha, beta, P, Q, R, alpha_dot, span, chord, out, slope)


@njit(cache=True, error_model="numpy", inline="always")
def derivative_core(D, dCL, dCD, dCY, dCl, dCm, dCn, V, alpha, beta, P, Q, R, alpha_dot, span, chord, out, slope):
    """:func:`derivative_coeffs` given the controls' increments (:func:`control_increments`):
    loop-free, so that the lane engine (:mod:`flightdyn.engine.lanes`) runs it on SIMD lanes."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    stab = D[L.AXES] == 0.0
    if stab:  # body rates into stability axes (Stevens, Lewis & Johnson, 3rd ed., sec. 2.3)
        ps, rs = P * ca + R * sa, R * ca - P * sa
    else:
        ps, rs = P, R
    inv2V = 1.0 / (2.0 * max(V, 1e-6))
    ph, rh, qh = ps * span * inv2V, rs * span * inv2V, Q * chord * inv2V
    ad_hat = chord * inv2V  # d(alpha-dot c / 2V) / d(alpha-dot)
    adh = alpha_dot * ad_hat
    sigma = stall_blend(D, alpha)
    CN = D[L.CN90] * sa
    CL_att = D[L.CL0] + D[L.CLA] * alpha + dCL
    CL = (1.0 - sigma) * (
        CL_att + D[L.CLAD] * adh + D[L.CLQ] * qh + D[L.CLIFTB] * beta + D[L.CLIFTP] * ph + D[L.CLIFTR] * rh
    ) + sigma * CN * ca
    # the polar squares the static lift CL_att (no rate or alpha-dot lift): the model stays
    # affine in alpha-dot, which the exact alpha-dot solution needs (module docstring of
    # aero/derivatives.py); drag never pulls forward: the linear CDa term is a local fit
    CD = max(
        (1.0 - sigma) * (D[L.CD0] + D[L.CDA] * alpha + D[L.K] * CL_att * CL_att)
        + sigma * (D[L.CD0] + CN * sa)
        + dCD * (1.0 - sigma),
        0.0,
    )
    # lateral-directional, with the coupling terms of an asymmetric airplane (alpha and q)
    CY = D[L.CY0] + D[L.CYB] * beta + D[L.CYP] * ph + D[L.CYR] * rh + D[L.CYA] * alpha + D[L.CYQ] * qh + dCY
    Cls = D[L.CROLL0] + D[L.CLLB] * beta + D[L.CLLP] * ph + D[L.CLLR] * rh + D[L.CLLA] * alpha + D[L.CLLQ] * qh + dCl
    Cns = D[L.CN0] + D[L.CNB] * beta + D[L.CNP] * ph + D[L.CNR] * rh + D[L.CNA] * alpha + D[L.CNQ] * qh + dCn
    # static stability term: Cma alpha attached, Cma sin(alpha) stalled (periodic through 180 deg)
    Cm = (
        D[L.CM0]
        + D[L.CMA] * ((1.0 - sigma) * alpha + sigma * sa)
        + D[L.CMAD] * adh
        + D[L.CMQ] * qh
        + D[L.CMB] * beta
        + D[L.CMP] * ph
        + D[L.CMR] * rh
        + dCm
    )
    # lift and drag in body axes; stability-axis moments rotated back
    out[0] = -CD * ca + CL * sa
    out[1] = CY
    out[2] = -CD * sa - CL * ca
    if stab:
        out[3] = Cls * ca - Cns * sa
        out[5] = Cls * sa + Cns * ca
    else:
        out[3] = Cls
        out[5] = Cns
    out[4] = Cm
    out[6] = CL
    out[7] = CD
    # alpha-dot enters CL (attached part) and Cm only; the polar squares CL_att, without it
    dCL_ad = (1.0 - sigma) * D[L.CLAD] * ad_hat
    slope[0] = dCL_ad * sa
    slope[1] = 0.0
    slope[2] = -dCL_ad * ca
    slope[3] = 0.0
    slope[4] = D[L.CMAD] * ad_hat
    slope[5] = 0.0


@njit(cache=True, error_model="numpy")
def _rotary_static(D, Dc, deltas, V, alpha, beta, P, Q, R, span, chord, tmp, acc, factor):
    derivative_coeffs(D, Dc, deltas, V, alpha, beta, P, Q, R, 0.0, span, chord, tmp, tmp[8:])
    for k in range(6):
        acc[k] += factor * tmp[k]


@njit(cache=True, error_model="numpy")
def rotary_coeffs(AF, AI, TG, TI, TV, deltas, V, alpha, beta, P, Q, R, span, chord, out):
    """Static model blended with rotary-balance data (aero/rotary.py docstring; Bihrle &
    Barnhart, AIAA-80-1564):  C = (1 - w) C_s + w [C_rot(alpha, omega) + C_s(perp) - C_s(alpha, 0)]."""
    nc = AI[L.AI_NC]
    D = AF[0 : L.ND]
    Dc = AF[L.ND : L.ND + L.NCO * nc]
    a0, a1 = AF[L.ND + L.NCO * nc], AF[L.ND + L.NCO * nc + 1]
    s = min(1.0, max(0.0, (alpha - a0) / (a1 - a0)))
    w = 0.5 - 0.5 * math.cos(math.pi * s)
    tmp = np.empty(L.NAERO_OUT + 6)  # coefficients, then the unused alpha-dot slope
    full = np.zeros(6)
    _rotary_static(D, Dc, deltas, V, alpha, beta, P, Q, R, span, chord, tmp, full, 1.0)
    if w == 0.0:
        for k in range(6):
            out[k] = full[k]
        return
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    vx, vy, vz = ca * cb, sb, sa * cb
    Om = P * vx + Q * vy + R * vz
    omega = Om * span / (2.0 * max(V, 1e-6))
    pp, qp, rp = P - Om * vx, Q - Om * vy, R - Om * vz
    zero = np.zeros(nc)
    acc = np.zeros(6)
    _rotary_static(D, Dc, zero, V, alpha, beta, pp, qp, rp, span, chord, tmp, acc, 1.0)
    only = np.zeros(nc)
    for j in range(nc):
        if deltas[j] == 0.0:
            continue
        code = AI[L.NAI + j]
        if code == L.CP_COS:
            cp = abs(ca)
        elif code == L.CP_RUDDER:
            xa = np.empty(1)
            xa[0] = abs(alpha)
            fr = np.empty(1)
            table_lookup(AI[L.AI_TABLE_B], xa, TG, TI, TV, fr)
            cp = fr[0]
        else:
            cp = 1.0
        only[j] = deltas[j]
        _rotary_static(D, Dc, only, V, alpha, beta, pp, qp, rp, span, chord, tmp, acc, cp)
        _rotary_static(D, Dc, zero, V, alpha, beta, pp, qp, rp, span, chord, tmp, acc, -cp)
        only[j] = 0.0
    _rotary_static(D, Dc, zero, V, alpha, 0.0, 0.0, 0.0, 0.0, span, chord, tmp, acc, -1.0)
    xr = np.empty(2)
    xr[0] = alpha
    xr[1] = omega
    rot = np.empty(6)
    table_lookup(AI[L.AI_TABLE_A], xr, TG, TI, TV, rot)
    for k in range(6):
        out[k] = (1.0 - w) * full[k] + w * (rot[k] + acc[k])


@njit(cache=True, error_model="numpy", inline="always")
def aero_coeffs(
    AF, AI, TG, TI, TV, deltas, config, V, alpha, beta, P, Q, R, alpha_dot, span, chord, out, slope, work, w0
):
    """Dispatch on the aero model type (AI[0]); body-axis coefficients into out[0:6], their
    derivatives with respect to alpha-dot into slope[0:6] (zero for a model without it).

    ``work[w0:]`` (at least :func:`aero_work_size` values, zero on the first call) keeps the
    derivative set interpolated at the last configuration: [valid, config (n), set], so a
    configuration that holds (a stepped or fixed schedule) is not interpolated again."""
    kind = AI[L.AI_TYPE]
    nc = AI[L.AI_NC]
    if kind == L.AERO_DERIVATIVE:
        derivative_coeffs(
            AF[0 : L.ND],
            AF[L.ND : L.ND + L.NCO * nc],
            deltas,
            V,
            alpha,
            beta,
            P,
            Q,
            R,
            alpha_dot,
            span,
            chord,
            out,
            slope,
        )
    elif kind == L.AERO_ROTARY:
        rotary_coeffs(AF, AI, TG, TI, TV, deltas, V, alpha, beta, P, Q, R, span, chord, out)
        for k in range(6):
            slope[k] = 0.0
    else:  # derivative sets over the configuration space, interpolated multilinearly
        n = config.shape[0]
        o = w0 + 1 + n
        p = work[o : o + L.ND + L.NCO * nc]
        same = work[w0] == 1.0
        if same:
            for k in range(n):
                if work[w0 + 1 + k] != config[k]:
                    same = False
                    break
        if not same:
            table_lookup(AI[L.AI_TABLE_A], config, TG, TI, TV, p)
            work[w0] = 1.0
            for k in range(n):
                work[w0 + 1 + k] = config[k]
        derivative_coeffs(p[0 : L.ND], p[L.ND :], deltas, V, alpha, beta, P, Q, R, alpha_dot, span, chord, out, slope)


@njit(cache=True, error_model="numpy", inline="always")
def aero_work_size(n_config, n_controls):
    """The length of :func:`aero_coeffs`'s work array."""
    return 1 + n_config + L.ND + L.NCO * n_controls


@njit(cache=True, error_model="numpy")
def aero_batch(AF, AI, TG, TI, TV, deltas, config, flow, span, chord, out):
    """aero_coeffs over N flow points: flow[i] = V, alpha, beta, p, q, r, alpha_dot;
    deltas (N, n_controls), config (N, n_config); out (N, 8)."""
    o = np.zeros(L.NAERO_OUT)
    slope = np.zeros(6)
    work = np.zeros(aero_work_size(config.shape[1], deltas.shape[1]))
    for i in range(flow.shape[0]):
        f = flow[i]
        aero_coeffs(
            AF,
            AI,
            TG,
            TI,
            TV,
            deltas[i],
            config[i],
            f[0],
            f[1],
            f[2],
            f[3],
            f[4],
            f[5],
            f[6],
            span,
            chord,
            o,
            slope,
            work,
            0,
        )
        for k in range(L.NAERO_OUT):
            out[i, k] = o[k]


# ------------------------------------------------------------------------------ propulsion
@njit(cache=True, error_model="numpy", inline="always")
def induced_velocity(V, K):
    """The positive root v of v (V + v)^2 = K (V >= 0, K >= 0), Cardano's closed form plus one
    Newton step (propulsion.py docstring; McCormick, *Aerodynamics, Aeronautics and Flight
    Mechanics*, 2nd ed., sec. 6.2).  K <= 0 (no power) gives v = 0 exactly: the closed form
    would leave a rounding residue there."""
    if K <= 0.0:
        return 0.0
    half_q = V * V * V / 27.0 + 0.5 * K
    disc = half_q * half_q - V**6 / 729.0
    A = max((half_q + math.sqrt(max(disc, 0.0))) ** (1.0 / 3.0), 1e-300)
    v = V / 3.0 + A + V * V / (9.0 * A) - V
    f = v * (V + v) ** 2 - K
    df = (V + v) * (V + 3.0 * v)
    v = v - f / max(df, 1e-300)
    return max(v, 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def engine_thrust(Ek, u_axial, rho, throttle):
    """Thrust [N] of one engine row: constant ``max_thrust * throttle``, or the momentum-theory
    propeller T = 2 rho A v_i (V + v_i) with eta P_shaft = T (V + v_i), P_shaft = throttle
    P_rated rho/rho0 (the Navion report, eqs. 32-33)."""
    if Ek[0] == L.ENG_CONSTANT:
        return Ek[1] * throttle
    Va = max(u_axial, 0.0)
    A = Ek[2]
    Pw = Ek[4] * Ek[3] * max(throttle, 0.0) * rho / RHO0
    vi = induced_velocity(Va, Pw / (2.0 * rho * A))
    return 2.0 * rho * A * vi * (Va + vi)


@njit(cache=True, error_model="numpy")
def thrust_batch(Ek, u_axial, rho, throttle, out):
    for i in range(u_axial.shape[0]):
        out[i] = engine_thrust(Ek, u_axial[i], rho[i], throttle[i])


# ------------------------------------------------------------------------------ mass
@njit(cache=True, error_model="numpy", inline="always")
def inv3(A, out, o):
    """Inverse of the row-major 3x3 matrix A[0:9] into out[o:o+9] (cofactors)."""
    a, b, c, d, e, f, g, h, i = A[0], A[1], A[2], A[3], A[4], A[5], A[6], A[7], A[8]
    co0, co1, co2 = e * i - f * h, f * g - d * i, d * h - e * g
    det = a * co0 + b * co1 + c * co2
    r = 1.0 / det
    out[o + 0] = co0 * r
    out[o + 1] = (c * h - b * i) * r
    out[o + 2] = (b * f - c * e) * r
    out[o + 3] = co1 * r
    out[o + 4] = (a * i - c * g) * r
    out[o + 5] = (c * d - a * f) * r
    out[o + 6] = co2 * r
    out[o + 7] = (b * g - a * h) * r
    out[o + 8] = (a * e - b * d) * r


@njit(cache=True, error_model="numpy", inline="always")
def _rot(axis0, axis1, axis2, angle, Rm):
    """Rotation matrix (row-major) about the unit axis by ``angle`` (Rodrigues)."""
    c, s = math.cos(angle), math.sin(angle)
    C = 1.0 - c
    x, y, z = axis0, axis1, axis2
    Rm[0] = c + x * x * C
    Rm[1] = x * y * C - z * s
    Rm[2] = x * z * C + y * s
    Rm[3] = y * x * C + z * s
    Rm[4] = c + y * y * C
    Rm[5] = y * z * C - x * s
    Rm[6] = z * x * C - y * s
    Rm[7] = z * y * C + x * s
    Rm[8] = c + z * z * C


@njit(cache=True, error_model="numpy", inline="always")
def _add_point(I, Id, m, d0, d1, d2, e0, e1, e2):
    """Parallel-axis term m (|d|^2 E - d d^T) and its rate for d_dot = e (Etkin & Reid,
    *Dynamics of Flight*, 3rd ed., eq. 4.5,6; Grant's thesis, eqs. 2-35 to 2-41)."""
    dd = d0 * d0 + d1 * d1 + d2 * d2
    de = 2.0 * (d0 * e0 + d1 * e1 + d2 * e2)
    d = (d0, d1, d2)
    e = (e0, e1, e2)
    for r in range(3):
        for c in range(3):
            k = 3 * r + c
            I[k] += m * ((dd if r == c else 0.0) - d[r] * d[c])
            Id[k] += m * ((de if r == c else 0.0) - e[r] * d[c] - d[r] * e[c])


@njit(cache=True, error_model="numpy")
def point_mass_state(MF, MI, config, config_rate, out):
    """Mass, cg, inertia and inertia rate of a fixed part plus point masses moved by the
    configuration: each moving mass (with its own inertia) is carried through a chain of
    rotations, innermost first, x <- pivot + R(axis, gain mu_j) (x - pivot), pivots given in
    the unmorphed airframe.  Inertia about the cg (the moving cg with MI_CG_MOVES, else the
    cg of the reference configuration, MF[...]), with I_dot from the analytic rates.  One
    work array (positions, velocities, orientations, segment rates, then 3x3 scratch) per
    call: this runs at every evaluation of a morphing flight."""
    nmov = MI[L.MI_TABLE]
    cg_moves = MI[L.MI_CG_MOVES] != 0
    mf = MF[0]
    M = mf
    cgx, cgy, cgz = mf * MF[1], mf * MF[2], mf * MF[3]
    vx, vy, vz = 0.0, 0.0, 0.0
    # work layout: pos 3n, vel 3n, Q 9n, Om 3n, then Rm, Qk, Qn, J, I, Id (9 each)
    wk = np.empty(18 * nmov + 54)
    oP, oV, oQ, oW = 0, 3 * nmov, 6 * nmov, 15 * nmov
    oR = 18 * nmov
    oK, oN, oJ, oI, oD = oR + 9, oR + 18, oR + 27, oR + 36, oR + 45
    Rm = wk[oR : oR + 9]
    o = L.PM_FIXED + 3
    for k in range(nmov):
        m = MF[o]
        x0, x1, x2 = MF[o + 1], MF[o + 2], MF[o + 3]
        v0, v1, v2 = 0.0, 0.0, 0.0
        W0, W1, W2 = 0.0, 0.0, 0.0
        for q in range(9):
            wk[oK + q] = 0.0
        wk[oK], wk[oK + 4], wk[oK + 8] = 1.0, 1.0, 1.0
        ns = int(MF[o + 13])
        so = o + 14
        for s in range(ns):
            px, py, pz = MF[so], MF[so + 1], MF[so + 2]
            ax, ay, az = MF[so + 3], MF[so + 4], MF[so + 5]
            j = int(MF[so + 6])
            gain = MF[so + 7]
            _rot(ax, ay, az, gain * config[j], Rm)
            wr = gain * config_rate[j]
            w0, w1, w2 = ax * wr, ay * wr, az * wr
            r0, r1, r2 = x0 - px, x1 - py, x2 - pz
            y0 = Rm[0] * r0 + Rm[1] * r1 + Rm[2] * r2
            y1 = Rm[3] * r0 + Rm[4] * r1 + Rm[5] * r2
            y2 = Rm[6] * r0 + Rm[7] * r1 + Rm[8] * r2
            # x_dot <- R x_dot + w x (R (x - p))
            u0 = Rm[0] * v0 + Rm[1] * v1 + Rm[2] * v2 + (w1 * y2 - w2 * y1)
            u1 = Rm[3] * v0 + Rm[4] * v1 + Rm[5] * v2 + (w2 * y0 - w0 * y2)
            u2 = Rm[6] * v0 + Rm[7] * v1 + Rm[8] * v2 + (w0 * y1 - w1 * y0)
            x0, x1, x2 = px + y0, py + y1, pz + y2
            v0, v1, v2 = u0, u1, u2
            # segment angular velocity Omega <- w + R Omega; orientation Q <- R Q
            n0 = w0 + Rm[0] * W0 + Rm[1] * W1 + Rm[2] * W2
            n1 = w1 + Rm[3] * W0 + Rm[4] * W1 + Rm[5] * W2
            n2 = w2 + Rm[6] * W0 + Rm[7] * W1 + Rm[8] * W2
            W0, W1, W2 = n0, n1, n2
            for r in range(3):
                for c in range(3):
                    wk[oN + 3 * r + c] = (
                        Rm[3 * r] * wk[oK + c] + Rm[3 * r + 1] * wk[oK + 3 + c] + Rm[3 * r + 2] * wk[oK + 6 + c]
                    )
            for q in range(9):
                wk[oK + q] = wk[oN + q]
            so += L.PM_STAGE
        wk[oP + 3 * k], wk[oP + 3 * k + 1], wk[oP + 3 * k + 2] = x0, x1, x2
        wk[oV + 3 * k], wk[oV + 3 * k + 1], wk[oV + 3 * k + 2] = v0, v1, v2
        wk[oW + 3 * k], wk[oW + 3 * k + 1], wk[oW + 3 * k + 2] = W0, W1, W2
        for q in range(9):
            wk[oQ + 9 * k + q] = wk[oK + q]
        M += m
        cgx += m * x0
        cgy += m * x1
        cgz += m * x2
        vx += m * v0
        vy += m * v1
        vz += m * v2
        o = so
    if cg_moves:
        cx, cy, cz = cgx / M, cgy / M, cgz / M
        cvx, cvy, cvz = vx / M, vy / M, vz / M
    else:
        cx, cy, cz = MF[L.PM_FIXED], MF[L.PM_FIXED + 1], MF[L.PM_FIXED + 2]
        cvx, cvy, cvz = 0.0, 0.0, 0.0
    I = wk[oI : oI + 9]
    Id = wk[oD : oD + 9]
    J = wk[oJ : oJ + 9]
    for q in range(9):
        I[q] = MF[4 + q]
        Id[q] = 0.0
    _add_point(I, Id, mf, MF[1] - cx, MF[2] - cy, MF[3] - cz, -cvx, -cvy, -cvz)
    o = L.PM_FIXED + 3
    for k in range(nmov):
        m = MF[o]
        _add_point(
            I,
            Id,
            m,
            wk[oP + 3 * k] - cx,
            wk[oP + 3 * k + 1] - cy,
            wk[oP + 3 * k + 2] - cz,
            wk[oV + 3 * k] - cvx,
            wk[oV + 3 * k + 1] - cvy,
            wk[oV + 3 * k + 2] - cvz,
        )
        # own inertia rotated with the segment, Q I Q^T, and its rate [W]x J - J [W]x
        qo = oQ + 9 * k
        for r in range(3):
            for c in range(3):
                acc = 0.0
                for a in range(3):
                    for b in range(3):
                        acc += wk[qo + 3 * r + a] * MF[o + 4 + 3 * a + b] * wk[qo + 3 * c + b]
                J[3 * r + c] = acc
        W0, W1, W2 = wk[oW + 3 * k], wk[oW + 3 * k + 1], wk[oW + 3 * k + 2]
        Wx = (0.0, -W2, W1, W2, 0.0, -W0, -W1, W0, 0.0)
        for r in range(3):
            for c in range(3):
                acc = 0.0
                for a in range(3):
                    acc += Wx[3 * r + a] * J[3 * a + c] - J[3 * r + a] * Wx[3 * a + c]
                I[3 * r + c] += J[3 * r + c]
                Id[3 * r + c] += acc
        o += 14 + int(MF[o + 13]) * L.PM_STAGE
    out[L.MS_M] = M
    out[L.MS_CG] = cx
    out[L.MS_CG + 1] = cy
    out[L.MS_CG + 2] = cz
    for q in range(9):
        out[L.MS_I + q] = I[q]
        out[L.MS_IDOT + q] = Id[q]
    inv3(I, out, L.MS_IINV)


@njit(cache=True, error_model="numpy")
def mass_state(MF, MI, TG, TI, TV, t, config, config_rate, out):
    """Dispatch on the mass model type (MI[0]) into the mass-state vector (layout.MS_*).

    Called, not inlined (nor is :func:`point_mass_state`): the right-hand side calls it at
    three sites, and numba compiled an inlined copy of the point-mass kernel at each, most
    of a first run's compilation; the right-hand side holds a constant mass state, and the
    point masses' while the configuration holds (a moving configuration calls it at every
    evaluation: a small cost beside the point-mass kernel's own work)."""
    kind = MI[L.MI_TYPE]
    if kind == L.MASS_CONSTANT:  # MF: m, cg(3), I(9), Iinv(9)
        out[L.MS_M] = MF[0]
        for q in range(3):
            out[L.MS_CG + q] = MF[1 + q]
        for q in range(9):
            out[L.MS_I + q] = MF[4 + q]
            out[L.MS_IDOT + q] = 0.0
            out[L.MS_IINV + q] = MF[13 + q]
    elif kind == L.MASS_TIME_TABLE:  # MF: m, cg(3); table over t of I(9), Idot(9)
        out[L.MS_M] = MF[0]
        for q in range(3):
            out[L.MS_CG + q] = MF[1 + q]
        x = np.empty(1)
        x[0] = t
        v = np.empty(18)
        table_lookup(MI[L.MI_TABLE], x, TG, TI, TV, v)
        for q in range(9):
            out[L.MS_I + q] = v[q]
            out[L.MS_IDOT + q] = v[9 + q]
        inv3(v, out, L.MS_IINV)
    else:
        point_mass_state(MF, MI, config, config_rate, out)


@njit(cache=True, error_model="numpy")
def mass_batch(MF, MI, TG, TI, TV, t, config, config_rate, out):
    o = np.empty(L.NMS)
    for i in range(t.shape[0]):
        mass_state(MF, MI, TG, TI, TV, t[i], config[i], config_rate[i], o)
        for k in range(L.NMS):
            out[i, k] = o[k]


# ------------------------------------------------------------------------------ wind
@njit(cache=True, error_model="numpy", inline="always")
def turbulence(tid, TG, TI, TV, t, w, dw):
    """Add a turbulence record (table ``tid``: a uniform time grid, NED velocities; see
    flightdyn/turbulence.py) at t to w[0:3], linear between samples, and its slope to
    dw[0:3]; held, with zero rate, outside the record."""
    n = TI[tid, L.TAB_SIZE]
    goff = TI[tid, L.TAB_GRID]
    voff = TI[tid, L.TAB_VAL]
    t0 = TG[goff]
    h = TG[goff + 1] - t0
    s = (t - t0) / h
    if s <= 0.0:
        i, f, inside = 0, 0.0, False
    elif s >= n - 1:
        i, f, inside = n - 2, 1.0, False
    else:
        i = min(int(s), n - 2)
        f, inside = s - i, True
    for k in range(3):
        a = TV[voff + 3 * i + k]
        b = TV[voff + 3 * (i + 1) + k]
        w[k] += a + f * (b - a)
        if inside:
            dw[k] += (b - a) / h


@njit(cache=True, error_model="numpy")
def turbulence_batch(tid, ts, TG, TI, TV, W, DW):
    """:func:`turbulence` at N instants into W, DW (N, 3), which it adds to."""
    w = np.zeros(3)
    dw = np.zeros(3)
    for i in range(ts.shape[0]):
        for k in range(3):
            w[k] = 0.0
            dw[k] = 0.0
        turbulence(tid, TG, TI, TV, ts[i], w, dw)
        for k in range(3):
            W[i, k] += w[k]
            DW[i, k] += dw[k]


@njit(cache=True, error_model="numpy", inline="always")
def wind(ENV, G, TG, TI, TV, t, w, dw):
    """Steady wind plus "1 - cosine" gusts (MIL-F-8785C, sec. 3.7.2) plus a turbulence record
    (ENV[ENV_TURB] >= 0, :func:`turbulence`): NED velocity of the air in w[0:3] and its time
    rate in dw[0:3]."""
    for k in range(3):
        w[k] = ENV[L.ENV_WIND + k]
        dw[k] = 0.0
    tid = int(ENV[L.ENV_TURB])
    if tid >= 0:
        turbulence(tid, TG, TI, TV, t, w, dw)
    for j in range(G.shape[0]):
        A, t0, T = G[j, 0], G[j, 1], G[j, 2]
        tau = (t - t0) / T
        if 0.0 <= tau <= 1.0:
            mag = 0.5 * A * (1.0 - math.cos(2.0 * math.pi * tau))
            rate = A * math.pi / T * math.sin(2.0 * math.pi * tau)
            for k in range(3):
                w[k] += mag * G[j, 3 + k]
                dw[k] += rate * G[j, 3 + k]


@njit(cache=True, error_model="numpy")
def table_batch(tid, X, TG, TI, TV, out):
    """table_lookup at N points X (N, ndim) into out (N, n_values)."""
    o = np.empty(out.shape[1])
    for i in range(X.shape[0]):
        table_lookup(tid, X[i], TG, TI, TV, o)
        for k in range(out.shape[1]):
            out[i, k] = o[k]


@njit(cache=True, error_model="numpy")
def schedule_batch(tid, smooth, ts, TG, TI, TV, val, rate):
    """schedule at N instants: val, rate (N, n_values)."""
    nv = val.shape[1]
    v = np.empty(nv)
    r = np.empty(nv)
    for i in range(ts.shape[0]):
        schedule(tid, smooth, ts[i], TG, TI, TV, v, r)
        for k in range(nv):
            val[i, k] = v[k]
            rate[i, k] = r[k]
