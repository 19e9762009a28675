"""The lane engine: a batch's members flown in lockstep, :data:`NB` at a time, on SIMD lanes.

:mod:`flightdyn.engine.batch` flies each member on its own (one right-hand side after
another).  Here a block of up to NB members advances together: every quantity of the
right-hand side is stored *lane-major* in one block buffer (member ``l`` of the block at
element ``row * NB + l``), and each part of the evaluation is a loop over the lanes that
calls the engine's own scalar kernel on strided views (:func:`lane`).  The rows sit at
offsets fixed at compile time, so the compiler proves the lanes independent and runs four
or eight members per instruction (AVX2/AVX-512); the elementary functions (atan2, pow, ...)
stay the C library's, called lane by lane.  The kernels are the single run's kernels, in the
same order of operations, so a member's flight is bit for bit the single run's.

It flies the members whose models have loop-free kernels (:func:`capable`): the
stability-derivative aerodynamics, a constant mass, any engines (up to :data:`ENG_MAX`),
steady wind, "1 - cosine" gusts and turbulence records (lane by lane), no controllers.  Every other
batch runs on :func:`flightdyn.engine.batch.rk4_batch`.  Stop criteria, histories and
summaries are per member, as there: a member that stops leaves its lane idle.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange, types
from numba.core import cgutils
from numba.extending import intrinsic

from . import layout as L
from .batch import _k, channel_values, finish, keep_point, member_model, record_scratch, start_summary, summarise
from .core import NAIR, NU_MAX, _stop_code, forget, air_data, assemble_core, engine_load, engine_throttle
from .models import derivative_core, isa, mass_state, wind
from .refs import borrow_model, borrowed, borrowed_all, keep_alive

#: members per block: the lanes of one pass over a part of the right-hand side
NB = 32
#: engines a lane-engine aircraft may have
ENG_MAX = 4
NREF = 8
NX = 13
# the block buffer's rows (each NB values): states, the stage state, the four RK4 stages,
# the state before the last step, outputs, air data, wind and its rate, density, speed of
# sound, coefficients and their alpha-dot part, the controls' increments, the engines' sums;
# the members' parameters: derivatives, mass state, reference, gravity, alpha-dot flag,
# control limits, control derivatives, engine rows; the stage controls and applied controls
R_X = 0
R_XT = R_X + NX
R_K = R_XT + NX
R_XL0 = R_K + 4 * NX
R_OUT = R_XL0 + NX
R_A = R_OUT + L.NOUT
R_WN = R_A + NAIR
R_DWN = R_WN + 3
R_RHO = R_DWN + 3
R_ASND = R_RHO + 1
R_CO = R_ASND + 1
R_DCO = R_CO + L.NAERO_OUT
R_INC = R_DCO + 6
R_TS = R_INC + 6
R_UA = R_TS + 7
R_UB = R_UA + NU_MAX
R_UC = R_UB + NU_MAX
R_UIN = R_UC + NU_MAX
R_UAPP = R_UIN + NU_MAX
R_UL1 = R_UAPP + NU_MAX
R_TH = R_UL1 + NU_MAX
R_KD = R_TH + ENG_MAX
NROWS = R_KD + NX
# the parameter buffer's rows (read only while flying: the compiler sees that no store of
# the block buffer changes them)
P_D = 0
P_MS = P_D + L.ND
P_REF = P_MS + L.NMS
P_G = P_REF + NREF
P_UAD = P_G + 1
P_UMIN = P_UAD + 1
P_UMAX = P_UMIN + NU_MAX
P_DC = P_UMAX + NU_MAX
P_E = P_DC + L.NCO * NU_MAX
NPROWS = P_E + L.NE * ENG_MAX


@intrinsic
def lane(typingctx, buf, start, n):
    """The view ``v`` of the block buffer with ``v[k] = buf[start + k * NB]`` (n elements),
    borrowed (:mod:`flightdyn.engine.refs`): a kernel given it reads and writes one lane."""
    if not (isinstance(buf, types.Array) and buf.ndim == 1 and buf.dtype == types.float64):
        return None
    rt = types.Array(types.float64, 1, "A")

    def codegen(context, builder, signature, args):
        src = context.make_array(signature.args[0])(context, builder, value=args[0])
        dst = context.make_array(rt)(context, builder)
        start_v = context.cast(builder, args[1], signature.args[1], types.intp)
        n_v = context.cast(builder, args[2], signature.args[2], types.intp)
        context.populate_array(
            dst,
            data=builder.gep(src.data, [start_v]),
            shape=cgutils.pack_array(builder, [n_v]),
            strides=cgutils.pack_array(builder, [context.get_constant(types.intp, NB * 8)]),
            itemsize=context.get_constant(types.intp, 8),
            meminfo=None,
        )
        return dst._getvalue()

    return rt(buf, start, n), codegen


def capable(slots: list, nx: int, nu: int) -> bool:
    """Whether a batch of these stacked model slots (:func:`flightdyn.engine.batch.stack`)
    runs on the lane engine (see the module docstring)."""
    AF, AI, MF, MI, E, ENV, G, TG, TI, TV, CI, KI, KF, KL, UMIN, UMAX, REF = slots
    return bool(
        nx == NX
        and nu <= NU_MAX
        and KI.shape[1] == 0
        and np.all(AI[:, L.AI_TYPE] == L.AERO_DERIVATIVE)
        and np.all(AI[:, L.AI_NC] == nu)
        and AF.shape[1] >= L.ND + L.NCO * nu
        and np.all(MI[:, L.MI_TYPE] == L.MASS_CONSTANT)
        and E.shape[1] <= ENG_MAX
        and REF.shape[1] <= NREF
    )


@njit(cache=True, error_model="numpy", inline="always")
def _controls(B, row, BASE, SIG, MODE, b0, nl, nu, step, s):
    """The open-loop controls of stage s of ``step`` into rows ``row``: as
    :func:`flightdyn.engine.batch._member` builds them."""
    for j in range(nu):
        m = MODE[j]
        for l in range(nl):
            i = b0 + l
            if m == 0:
                v = BASE[i, j]
            elif m == 1:
                v = BASE[i, j] + SIG[step, s, j]
            else:
                v = SIG[step, s, j]
            B[(row + j) * NB + l] = v


@njit(cache=True, error_model="numpy")
def _evaluate(t, B, P, nl, nu, ne, b0, ENV, G, TG, TI, TV):
    """The right-hand side of :func:`flightdyn.engine.core.rhs` (open-loop controls clipped
    to their limits, no controllers) at time t for the lanes' stage states (rows R_XT) and
    stage controls (R_UIN): derivatives into rows R_KD, outputs into R_OUT, applied controls
    into R_UAPP.  Each loop over the lanes runs a kernel of the single run on every lane."""
    B, P = borrowed(B), borrowed(P)
    ENV, G, TG, TI, TV = borrowed(ENV), borrowed(G), borrowed(TG), borrowed(TI), borrowed(TV)
    for l in range(nl):  # loops over the gusts and a turbulence record inside: lane by lane
        i = b0 + l
        wind(
            ENV[_k(ENV, i)],
            G[_k(G, i)],
            TG[_k(TG, i)],
            TI[_k(TI, i)],
            TV[_k(TV, i)],
            t,
            lane(B, R_WN * NB + l, 3),
            lane(B, R_DWN * NB + l, 3),
        )
    for l in range(nl):
        T, p, rho, asound = isa(-B[(R_XT + 2) * NB + l])
        B[R_RHO * NB + l] = rho
        B[R_ASND * NB + l] = asound
    for l in range(nl):
        air_data(lane(B, R_XT * NB + l, NX), lane(B, R_WN * NB + l, 3), lane(B, R_A * NB + l, NAIR))
    for j in range(nu):
        for l in range(nl):
            v = B[(R_UIN + j) * NB + l]
            B[(R_UAPP + j) * NB + l] = min(max(v, P[(P_UMIN + j) * NB + l]), P[(P_UMAX + j) * NB + l])
    # the controls' increments, in the order and with the zero skip of control_increments
    for k in range(6):
        for l in range(nl):
            B[(R_INC + k) * NB + l] = 0.0
    for j in range(nu):
        for l in range(nl):
            dj = B[(R_UAPP + j) * NB + l]
            if dj != 0.0:
                o = (P_DC + j * L.NCO) * NB + l
                B[R_INC * NB + l] += P[o] * dj
                B[(R_INC + 1) * NB + l] += P[o + NB] * dj
                B[(R_INC + 2) * NB + l] += P[o + 2 * NB] * dj
                B[(R_INC + 3) * NB + l] += P[o + 3 * NB] * dj
                B[(R_INC + 4) * NB + l] += P[o + 4 * NB] * dj
                B[(R_INC + 5) * NB + l] += P[o + 5 * NB] * dj
    for l in range(nl):
        a = R_A * NB + l
        xt = R_XT * NB + l
        derivative_core(
            lane(P, P_D * NB + l, L.ND),
            B[R_INC * NB + l],
            B[(R_INC + 1) * NB + l],
            B[(R_INC + 2) * NB + l],
            B[(R_INC + 3) * NB + l],
            B[(R_INC + 4) * NB + l],
            B[(R_INC + 5) * NB + l],
            B[a + 3 * NB],
            B[a + 4 * NB],
            B[a + 5 * NB],
            B[xt + 6 * NB],
            B[xt + 7 * NB],
            B[xt + 8 * NB],
            0.0,
            P[(P_REF + 1) * NB + l],
            P[(P_REF + 2) * NB + l],
            lane(B, R_CO * NB + l, L.NAERO_OUT),
            lane(B, R_DCO * NB + l, 6),
        )
    # the engines' throttles (an indexed read: lane by lane), then their sums row by row as
    # assemble adds them
    for k in range(ne):
        for l in range(nl):
            B[(R_TH + k) * NB + l] = engine_throttle(
                lane(P, (P_E + k * L.NE) * NB + l, L.NE), lane(B, R_UAPP * NB + l, nu)
            )
    for k in range(7):
        for l in range(nl):
            B[(R_TS + k) * NB + l] = 0.0
    for k in range(ne):
        for l in range(nl):
            T, fx, fy, fz, mx, my, mz = engine_load(
                lane(P, (P_E + k * L.NE) * NB + l, L.NE),
                lane(B, R_A * NB + l, NAIR),
                lane(P, P_MS * NB + l, L.NMS),
                B[(R_TH + k) * NB + l],
                B[R_RHO * NB + l],
            )
            B[R_TS * NB + l] += fx
            B[(R_TS + 1) * NB + l] += fy
            B[(R_TS + 2) * NB + l] += fz
            B[(R_TS + 3) * NB + l] += mx
            B[(R_TS + 4) * NB + l] += my
            B[(R_TS + 5) * NB + l] += mz
            B[(R_TS + 6) * NB + l] += T
    for l in range(nl):
        assemble_core(
            lane(B, R_XT * NB + l, NX),
            lane(B, R_A * NB + l, NAIR),
            lane(B, R_CO * NB + l, L.NAERO_OUT),
            lane(B, R_DCO * NB + l, 6),
            P[P_UAD * NB + l] != 0.0,
            lane(P, P_REF * NB + l, NREF),
            lane(P, P_MS * NB + l, L.NMS),
            B[R_TS * NB + l],
            B[(R_TS + 1) * NB + l],
            B[(R_TS + 2) * NB + l],
            B[(R_TS + 3) * NB + l],
            B[(R_TS + 4) * NB + l],
            B[(R_TS + 5) * NB + l],
            B[(R_TS + 6) * NB + l],
            B[R_RHO * NB + l],
            B[R_ASND * NB + l],
            lane(B, R_DWN * NB + l, 3),
            P[P_G * NB + l],
            lane(B, R_KD * NB + l, NX),
            lane(B, R_OUT * NB + l, L.NOUT),
        )


@njit(cache=True, error_model="numpy", inline="always")
def _run(t, B, P, nl, nu, ne, b0, ENV, G, TG, TI, TV, ru, dest):
    """:func:`_evaluate` with the stage controls of rows ``ru``, its derivatives into rows
    ``dest`` (copied: inside the evaluation every row's offset is a constant)."""
    for j in range(nu):
        for l in range(nl):
            B[(R_UIN + j) * NB + l] = B[(ru + j) * NB + l]
    _evaluate(t, B, P, nl, nu, ne, b0, ENV, G, TG, TI, TV)
    for j in range(NX):
        for l in range(nl):
            B[(dest + j) * NB + l] = B[(R_KD + j) * NB + l]


@njit(cache=True, error_model="numpy", inline="always")
def _stage(B, nl, src, h):
    """Rows R_XT = R_X + h * rows ``src`` (an RK4 stage's state)."""
    for j in range(NX):
        for l in range(nl):
            B[(R_XT + j) * NB + l] = B[(R_X + j) * NB + l] + h * B[(src + j) * NB + l]


@njit(cache=True, error_model="numpy")
def _block(b0, nl, X0, BASE, SIG, MODE, dt, n, chunk, every, SL, LIMITS, hist, R):
    """Fly members b0 .. b0 + nl - 1 in lockstep (arguments as :func:`rk4_lanes`): the steps
    of :func:`flightdyn.engine.core.rk4` in the same time chunks, its stop criteria, records
    and final point per member."""
    X0, BASE, SIG, MODE, LIMITS = borrowed(X0), borrowed(BASE), borrowed(SIG), borrowed(MODE), borrowed(LIMITS)
    AF, AI, MF, MI, E, ENV, G, TG, TI, TV, CI, KI, KF, KL, UMIN, UMAX, REF = borrow_model(SL)
    R = borrowed_all(R)  # owned by the caller: passed on to the records without counting
    nu = BASE.shape[1]
    ne = E.shape[1]
    buf = np.zeros(NROWS * NB)
    B = borrowed(buf)
    pbuf = np.zeros(NPROWS * NB)
    P = borrowed(pbuf)
    # the members' parameters and start, lane-major
    ms = np.zeros(L.NMS)
    for l in range(nl):
        i = b0 + l
        af = AF[_k(AF, i)]
        for k in range(L.ND):
            P[(P_D + k) * NB + l] = af[k]
        for k in range(L.NCO * nu):
            P[(P_DC + k) * NB + l] = af[L.ND + k]
        ncfg = CI[_k(CI, i)][L.CFG_N]
        mass_state(
            MF[_k(MF, i)],
            MI[_k(MI, i)],
            TG[_k(TG, i)],
            TI[_k(TI, i)],
            TV[_k(TV, i)],
            0.0,
            np.zeros(ncfg),
            np.zeros(ncfg),
            ms,
        )
        for k in range(L.NMS):
            P[(P_MS + k) * NB + l] = ms[k]
        ref = REF[_k(REF, i)]
        for k in range(ref.shape[0]):
            P[(P_REF + k) * NB + l] = ref[k]
        for k in range(ne):
            for q in range(L.NE):
                P[(P_E + k * L.NE + q) * NB + l] = E[_k(E, i), k, q]
        P[P_G * NB + l] = ENV[_k(ENV, i), L.ENV_G]
        P[P_UAD * NB + l] = 1.0 if AI[_k(AI, i), L.AI_USES_AD] != 0 else 0.0
        for j in range(nu):
            P[(P_UMIN + j) * NB + l] = UMIN[_k(UMIN, i), j]
            P[(P_UMAX + j) * NB + l] = UMAX[_k(UMAX, i), j]
        for j in range(NX):
            B[(R_X + j) * NB + l] = X0[i, j]
        start_summary(i, R)
    # one member's scratch for the records and its end (the final point's right-hand side)
    scratch_owner = record_scratch(NX, nu, CI[0][L.CFG_N])
    K = borrowed_all(scratch_owner)
    W, out, ch = K[0], K[4], K[7]
    xv = np.zeros(NX)
    uv = np.zeros(nu)
    XL = np.zeros((2, NX))
    UL = np.zeros((2, nu))
    active = np.ones(nl, np.bool_)
    rec = np.zeros(nl, np.int64)
    t_rec = np.zeros(nl)
    h = 0.5 * dt
    start = 0
    left = nl
    first = True
    while start < n and left > 0:
        k = min(chunk, n - start)
        t0 = start * dt
        _controls(B, R_UA, BASE, SIG, MODE, b0, nl, nu, start, 0)
        for j in range(NX):
            for l in range(nl):
                B[(R_XT + j) * NB + l] = B[(R_X + j) * NB + l]
        _run(t0, B, P, nl, nu, ne, b0, ENV, G, TG, TI, TV, R_UA, R_K)
        if first:
            for l in range(nl):
                _lane_record(B, l, b0 + l, 0, 0.0, xv, uv, out, ch, hist, R)
                rec[l] = 1
            first = False
        for j in range(nu):
            for l in range(nl):
                B[(R_UL1 + j) * NB + l] = B[(R_UAPP + j) * NB + l]
        for a in range(k):
            t = t0 + a * dt
            _controls(B, R_UB, BASE, SIG, MODE, b0, nl, nu, start + a, 1)
            _controls(B, R_UC, BASE, SIG, MODE, b0, nl, nu, start + a, 2)
            _stage(B, nl, R_K, h)
            _run(t + h, B, P, nl, nu, ne, b0, ENV, G, TG, TI, TV, R_UB, R_K + NX)
            _stage(B, nl, R_K + NX, h)
            _run(t + h, B, P, nl, nu, ne, b0, ENV, G, TG, TI, TV, R_UB, R_K + 2 * NX)
            _stage(B, nl, R_K + 2 * NX, dt)
            _run(t + dt, B, P, nl, nu, ne, b0, ENV, G, TG, TI, TV, R_UC, R_K + 3 * NX)
            for j in range(NX):
                r, q1, q2, q3, q4 = (
                    (R_X + j) * NB,
                    (R_K + j) * NB,
                    (R_K + NX + j) * NB,
                    (R_K + 2 * NX + j) * NB,
                    (R_K + 3 * NX + j) * NB,
                )
                for l in range(nl):
                    B[(R_XL0 + j) * NB + l] = B[r + l]
                    B[r + l] = B[r + l] + dt / 6.0 * (B[q1 + l] + 2.0 * B[q2 + l] + 2.0 * B[q3 + l] + B[q4 + l])
            for l in range(nl):
                q0, q1, q2, q3 = (
                    B[(R_X + 9) * NB + l],
                    B[(R_X + 10) * NB + l],
                    B[(R_X + 11) * NB + l],
                    B[(R_X + 12) * NB + l],
                )
                nq = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
                for j in range(9, 13):
                    B[(R_X + j) * NB + l] /= nq
            for j in range(NX):
                for l in range(nl):
                    B[(R_XT + j) * NB + l] = B[(R_X + j) * NB + l]
            tt = t0 + (a + 1) * dt
            _run(tt, B, P, nl, nu, ne, b0, ENV, G, TG, TI, TV, R_UC, R_K)
            for j in range(nu):
                for l in range(nl):
                    B[(R_UL1 + j) * NB + l] = B[(R_UAPP + j) * NB + l]
            for l in range(nl):
                if not active[l]:
                    continue
                i = b0 + l
                code = _stop_code(lane(B, R_X * NB + l, NX), lane(B, R_OUT * NB + l, L.NOUT), LIMITS[_k(LIMITS, i)])
                if code == 0 and (a + 1) % every != 0:
                    continue
                if code != 0:
                    M = member_model(i, SL)
                    forget(W)  # the scratch serves every lane's member
                    _lane_end(B, l, i, rec[l], code, start + a + 1, dt, t_rec[l], XL, UL, xv, LIMITS, hist, R, M, K)
                    active[l] = False
                    left -= 1
                    continue
                _lane_record(B, l, i, rec[l], tt, xv, uv, out, ch, hist, R)
                t_rec[l] = tt
                rec[l] += 1
            if left == 0:
                break
        start += k
    for l in range(nl):
        if active[l]:
            i = b0 + l
            M = member_model(i, SL)
            forget(W)
            _lane_end(B, l, i, rec[l], 0, start, dt, t_rec[l], XL, UL, xv, LIMITS, hist, R, M, K)
    keep_alive(buf)
    keep_alive(pbuf)
    keep_alive(scratch_owner)


@njit(cache=True, error_model="numpy")
def _lane_record(B, l, i, rec, t, x, u, out, ch, hist, R):
    """Lane l's member i records its point ``rec`` at time t from the lane's state, applied
    controls and outputs of the evaluation just made there.  That is the open-loop
    evaluation :func:`flightdyn.engine.batch._record` makes at the point: the applied
    controls are already within their limits (clipping them again changes no bit), and a
    lane-engine model depends on no configuration; so it is not evaluated a second time."""
    for j in range(NX):
        x[j] = B[(R_X + j) * NB + l]
    for j in range(u.shape[0]):
        u[j] = B[(R_UAPP + j) * NB + l]
    for k in range(L.NOUT):
        out[k] = B[(R_OUT + k) * NB + l]
    keep_point(i, rec, t, x, u, hist, R)
    channel_values(x, out, ch)
    summarise(i, ch, R)


@njit(cache=True, error_model="numpy")
def _lane_end(B, l, i, rec, code, steps, dt, t_rec, XL, UL, x, LIMITS, hist, R, M, K):
    """Lane l's member i ends after ``steps`` steps with stop code ``code``
    (:func:`flightdyn.engine.batch.finish`, from the lane's last two states and controls)."""
    for j in range(NX):
        XL[0, j] = B[(R_XL0 + j) * NB + l]
        XL[1, j] = B[(R_X + j) * NB + l]
    for j in range(UL.shape[1]):
        UL[1, j] = B[(R_UL1 + j) * NB + l]
    lim = LIMITS[_k(LIMITS, i)].copy()
    finish(i, rec, code, steps, dt, t_rec, XL, UL, lim, x, hist, R, M, K)


@njit(cache=True, parallel=True, error_model="numpy")
def rk4_lanes(X0, BASE, SIG, MODE, dt, n, chunk, every, SL, LIMITS, hist, R):
    """:func:`flightdyn.engine.batch.rk4_batch` for a batch the lane engine can fly
    (:func:`capable`): the same arguments and results, in blocks of NB members, the blocks
    in parallel over the cores."""
    N = X0.shape[0]
    for bi in prange((N + NB - 1) // NB):
        b0 = bi * NB
        _block(b0, min(NB, N - b0), X0, BASE, SIG, MODE, dt, n, chunk, every, SL, LIMITS, hist, R)
