"""Batched flight on the compiled engine: N members of one aircraft structure integrated at
once, in parallel over the cores (numba ``prange`` over the members).

Each member is the model tuple ``M`` of :mod:`flightdyn.engine.core` with its own values.
The members' arrays are stacked along a leading member axis, one stacked array per slot of
``M`` (AF, AI, MF, ... REF); a slot whose array is the same for every member is stored once
(a member axis of length 1) and shared.  Members must therefore have the same *structure*:
the same shapes of every slot (the same aircraft with other parameter values: mass,
inertia, derivatives, engines' data, wind, gusts, turbulence records of one length, other
controller gains or references) -- :func:`flightdyn.batch.simulate_batch` groups members of
different structure into separate batches.  The one-dimensional table stores (TG, TV) may
differ in length: they are padded at the end, which no kernel reads (tables are addressed
by the offsets of TI).

Every member runs :func:`flightdyn.engine.core.rk4` itself, in the same time chunks as
:func:`flightdyn.engine.run.run_rk4`, with its own stop criteria, so a member's flight is
the single run's to the last bit.  The open-loop controls are the member's base values
(trim) plus the shared input signals sampled once on the run's grid.  Besides the history
(optional), every member gets a summary of named channels (:data:`CHANNELS`: minimum,
maximum and last value over the recorded points, the final point included), evaluated at
each recorded point as the history would evaluate it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from . import layout as L
from .core import NW, OPEN_LOOP, config_at, dcm, rhs, rk4, scratch
from .refs import borrowed, borrowed_all, keep_alive

#: the channels of a member's summary, in the order of the summary arrays
CHANNELS = (
    "altitude",
    "north",
    "east",
    "V",
    "alpha",
    "beta",
    "nz",
    "ny",
    "p",
    "q",
    "r",
    "phi",
    "theta",
    "psi",
    "qbar",
    "mach",
    "thrust",
)
#: their units (SI; the unit rule of docs/conventions.md converts angles on output)
CHANNEL_UNITS = {
    "altitude": "m",
    "north": "m",
    "east": "m",
    "V": "m/s",
    "alpha": "rad",
    "beta": "rad",
    "nz": "1",
    "ny": "1",
    "p": "rad/s",
    "q": "rad/s",
    "r": "rad/s",
    "phi": "rad",
    "theta": "rad",
    "psi": "rad",
    "qbar": "Pa",
    "mach": "1",
    "thrust": "N",
}
NCH = len(CHANNELS)
#: the model-tuple slots, in the order of ``Packed.M``
SLOTS = ("AF", "AI", "MF", "MI", "E", "ENV", "G", "TG", "TI", "TV", "CI", "KI", "KF", "KL", "UMIN", "UMAX", "REF")
#: the result arrays the batch kernels write, in the order of their tuple ``R``
RESULTS = ("TS", "XS", "US", "NREC", "CODE", "STEPS", "TEND", "XEND", "UEND", "SMIN", "SMAX", "SEND")


@njit(cache=True, error_model="numpy", inline="always")
def _k(A, i):
    return i if A.shape[0] > 1 else i - i  # (i - i: the index's own integer type)


@njit(cache=True, error_model="numpy")
def _channels(t, x, u, M, W, S, cfg, crate, out, ua, xd, ch):
    """The summary channels at (t, x) with the applied controls u: the right-hand side
    evaluated open loop at the point's own configuration, as the recorded history is."""
    CI, TG, TI, TV = M[10], M[7], M[8], M[9]
    config_at(CI, TG, TI, TV, t, cfg, crate)
    rhs(t, x, u, cfg, crate, M, W, S, OPEN_LOOP, out, ua, xd)
    channel_values(x, out, ch)


@njit(cache=True, error_model="numpy", inline="always")
def channel_values(x, out, ch):
    """The summary channels (:data:`CHANNELS`) of the state x with the right-hand side's
    outputs ``out`` there."""
    c00, c01, c02, c10, c11, c12, c20, c21, c22 = dcm(x)
    ct = math.hypot(c00, c01)
    theta = math.atan2(-c02, ct)
    if ct < 1e-8:  # gimbal lock: as frames.dcm_to_euler, psi = 0
        st = 1.0 if -c02 > 0 else (-1.0 if -c02 < 0 else 0.0)
        phi = math.atan2(st * c10, c11)
        psi = 0.0
    else:
        phi = math.atan2(c12, c22)
        psi = math.atan2(c01, c00)
    ch[0] = -x[2]
    ch[1] = x[0]
    ch[2] = x[1]
    ch[3] = out[L.OUT_V]
    ch[4] = out[L.OUT_ALPHA]
    ch[5] = out[L.OUT_BETA]
    ch[6] = out[L.OUT_NZ]
    ch[7] = out[L.OUT_NY]
    ch[8] = x[6]
    ch[9] = x[7]
    ch[10] = x[8]
    ch[11] = phi
    ch[12] = theta
    ch[13] = psi
    ch[14] = out[L.OUT_QBAR]
    ch[15] = out[L.OUT_MACH]
    ch[16] = out[L.OUT_THRUST]


@njit(cache=True, error_model="numpy")
def _record(i, rec, t, x, u, hist, R, M, K):
    """Member i's recorded point ``rec`` (t, x, u): kept, and its summary channels from the
    open-loop right-hand side there.  R: the result arrays (:data:`RESULTS`); M: the member's
    model tuple; K: its record scratch (:func:`record_scratch`)."""
    W, S, cfg, crate, out, ua, xd, ch = K
    keep_point(i, rec, t, x, u, hist, R)
    _channels(t, x, u, M, W, S, cfg, crate, out, ua, xd, ch)
    summarise(i, ch, R)


@njit(cache=True, error_model="numpy", inline="always")
def keep_point(i, rec, t, x, u, hist, R):
    """Member i's recorded point ``rec`` (t, x, u): the last point, and into the history."""
    TS, XS, US, TEND, XEND, UEND = R[0], R[1], R[2], R[6], R[7], R[8]
    TEND[i] = t
    for j in range(x.shape[0]):
        XEND[i, j] = x[j]
    for j in range(u.shape[0]):
        UEND[i, j] = u[j]
    if hist:
        TS[i, rec] = t
        for j in range(x.shape[0]):
            XS[i, rec, j] = x[j]
        for j in range(u.shape[0]):
            US[i, rec, j] = u[j]


@njit(cache=True, error_model="numpy", inline="always")
def summarise(i, ch, R):
    """Member i's summary (minimum, maximum, last value) with the channels ch of a point."""
    SMIN, SMAX, SEND = R[9], R[10], R[11]
    for c in range(ch.shape[0]):
        v = ch[c]
        if v < SMIN[i, c]:
            SMIN[i, c] = v
        if v > SMAX[i, c]:
            SMAX[i, c] = v
        SEND[i, c] = v


@njit(cache=True, error_model="numpy", inline="always")
def member_model(i, SL):
    """Member i's model tuple as borrowed views of the stacked slots SL
    (:mod:`flightdyn.engine.refs`: the members' threads do not count references of the
    shared slots)."""
    return (
        borrowed(SL[0][_k(SL[0], i)]),
        borrowed(SL[1][_k(SL[1], i)]),
        borrowed(SL[2][_k(SL[2], i)]),
        borrowed(SL[3][_k(SL[3], i)]),
        borrowed(SL[4][_k(SL[4], i)]),
        borrowed(SL[5][_k(SL[5], i)]),
        borrowed(SL[6][_k(SL[6], i)]),
        borrowed(SL[7][_k(SL[7], i)]),
        borrowed(SL[8][_k(SL[8], i)]),
        borrowed(SL[9][_k(SL[9], i)]),
        borrowed(SL[10][_k(SL[10], i)]),
        borrowed(SL[11][_k(SL[11], i)]),
        borrowed(SL[12][_k(SL[12], i)]),
        borrowed(SL[13][_k(SL[13], i)]),
        borrowed(SL[14][_k(SL[14], i)]),
        borrowed(SL[15][_k(SL[15], i)]),
        borrowed(SL[16][_k(SL[16], i)]),
    )


@njit(cache=True, error_model="numpy")
def finish(i, rec, code, start, dt, t_rec, XL, UL, lim, x, hist, R, M, K):
    """Member i's end after ``start`` steps with stop code ``code``: its final point recorded
    as simulate() appends it (see the body), its record count, stop code and steps.  XL, UL:
    the states before and after the last step and the controls applied at its end; t_rec
    the time of the last record; x scratch of the state's length; R, M, K as
    :func:`_record` takes them."""
    NREC, CODE, STEPS = R[3], R[4], R[5]
    nx = x.shape[0]
    t_last = start * dt
    # the final point, as simulate() appends it: the last state (the ground contact located
    # on the last step for a ground impact), unless the state became non-finite
    if code != 6 and (code != 0 or t_rec < t_last - 1e-12):
        t1 = t_last
        for j in range(nx):
            x[j] = XL[1, j]
        if code == 1:
            finite = True
            for j in range(nx):
                if not math.isfinite(XL[1, j]):
                    finite = False
            h0 = -XL[0, 2] - lim[0]
            h1 = -XL[1, 2] - lim[0]
            if finite and h0 > 0 and h1 < h0:
                s = h0 / (h0 - h1)
                t1 = (t_last - dt) + s * (t_last - (t_last - dt))
                for j in range(13):
                    x[j] = XL[0, j] + s * (XL[1, j] - XL[0, j])
                nq = math.sqrt(x[9] * x[9] + x[10] * x[10] + x[11] * x[11] + x[12] * x[12])
                for j in range(9, 13):
                    x[j] /= nq
        u1 = UL[1].copy()
        _record(i, rec, t1, x, u1, hist, R, M, K)
        rec += 1
    NREC[i] = rec
    CODE[i] = code
    STEPS[i] = start


@njit(cache=True, error_model="numpy")
def record_scratch(nx, nu, ncfg):
    """A member's scratch for :func:`_record`: the right-hand side's workspace and arrays,
    the configuration and its rate, outputs, applied controls, derivatives, channels."""
    return (
        np.zeros(NW),
        scratch(),
        np.zeros(ncfg),
        np.zeros(ncfg),
        np.zeros(L.NOUT),
        np.zeros(nu),
        np.zeros(nx),
        np.zeros(NCH),
    )


@njit(cache=True, error_model="numpy", inline="always")
def start_summary(i, R):
    """Member i's summary before its first point: minimum +inf, maximum -inf."""
    SMIN, SMAX = R[9], R[10]
    for c in range(SMIN.shape[1]):
        SMIN[i, c] = np.inf
        SMAX[i, c] = -np.inf


@njit(cache=True, error_model="numpy")
def _member(i, X0, BASE, SIG, MODE, dt, n, chunk, every, SL, LIMITS, hist, R):
    """Fly member i (see :func:`rk4_batch`); its model slots as borrowed views
    (:mod:`flightdyn.engine.refs`: the members' threads do not count references of the
    shared slots)."""
    M = member_model(i, SL)
    R = borrowed_all(R)  # owned by the caller: passed on to the records without counting
    nx = X0.shape[1]
    nu = BASE.shape[1]
    ncfg = M[10][L.CFG_N]
    lim = LIMITS[_k(LIMITS, i)].copy()
    x = X0[i].copy()
    XL = np.zeros((2, nx))
    UL = np.zeros((2, nu))
    OL = np.zeros((2, L.NOUT))
    U0 = np.zeros(nu)
    nb = chunk // every + 1
    xs = np.empty((nb, nx))
    us = np.empty((nb, nu))
    ts = np.empty(nb)
    scratch_owner = record_scratch(nx, nu, ncfg)
    K = borrowed_all(scratch_owner)
    start_summary(i, R)
    start = 0
    rec = 0
    code = 0
    t_rec = 0.0
    first = True
    while start < n:
        k = min(chunk, n - start)
        t0 = start * dt
        U = np.empty((k, 3, nu))
        for a in range(k):
            for s in range(3):
                for j in range(nu):
                    m = MODE[j]
                    if m == 0:
                        U[a, s, j] = BASE[i, j]
                    elif m == 1:
                        U[a, s, j] = BASE[i, j] + SIG[start + a, s, j]
                    else:
                        U[a, s, j] = SIG[start + a, s, j]
        steps, nrec, code = rk4(x, U, t0, dt, k, M, lim, every, xs, us, ts, XL, UL, OL, U0)
        if first:
            _record(i, rec, 0.0, x, U0, hist, R, M, K)
            rec += 1
            first = False
        for r in range(nrec):
            _record(i, rec, ts[r], xs[r], us[r], hist, R, M, K)
            t_rec = ts[r]
            rec += 1
        start += steps
        for j in range(nx):
            x[j] = XL[1, j]
        if code != 0:
            break
    finish(i, rec, code, start, dt, t_rec, XL, UL, lim, x, hist, R, M, K)
    keep_alive(scratch_owner)


@njit(cache=True, error_model="numpy", parallel=True)
def rk4_batch(X0, BASE, SIG, MODE, dt, n, chunk, every, SL, LIMITS, hist, R):
    """Fly N members, in parallel over the cores.

    X0 (N, nx) initial states; BASE (N, nu) the members' base controls; SIG (n, 3, nu) the
    shared input signals at t, t + dt/2, t + dt of every step, MODE (nu,) per control: 0 no
    signal, 1 added to the base, 2 absolute; SL the tuple of the model slots (:data:`SLOTS`)
    stacked (member axis N or 1); LIMITS (N or 1, 6) the stop criteria of
    :func:`flightdyn.engine.core.rk4`.  Writes into the tuple R (:data:`RESULTS`) the
    history (``hist``: TS (N, records), XS (N, records, nx), US (N, records, nu)), the records
    per member NREC, the stop code, steps and final time, the final state and controls, and
    the summary channels' minimum, maximum and final value (N, NCH).  The threads are numba's
    (``numba.set_num_threads``; one thread inside a worker process of a cluster)."""
    for i in prange(X0.shape[0]):
        _member(i, X0, BASE, SIG, MODE, dt, n, chunk, every, SL, LIMITS, hist, R)


def structure(M: tuple) -> tuple:
    """The structure of a model tuple: the shape and type of each slot, the table stores'
    lengths left out (they are padded)."""
    return tuple((a.dtype.str, a.shape if k not in (7, 9) else (a.ndim,)) for k, a in enumerate(M))


def stack(models: list[tuple]) -> tuple[list[np.ndarray], int]:
    """The members' model tuples (one structure) as stacked slots, a slot equal in every
    member stored once; returns (slots, bytes of the stacked slots)."""
    out = []
    nbytes = 0
    for k in range(len(SLOTS)):
        arrays = [m[k] for m in models]
        first = arrays[0]
        if all(a is first or (a.shape == first.shape and np.array_equal(a, first)) for a in arrays[1:]):
            s = np.ascontiguousarray(first[None])
        elif k in (7, 9):  # the table stores: padded at the end to the longest
            n = max(a.shape[0] for a in arrays)
            s = np.zeros((len(arrays), n))
            for j, a in enumerate(arrays):
                s[j, : a.shape[0]] = a
        else:
            s = np.ascontiguousarray(np.stack(arrays))
        out.append(s)
        nbytes += s.nbytes
    return out, nbytes
