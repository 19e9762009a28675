"""Drive the compiled RK4 loop: open-loop inputs sampled per chunk, progress, recording at
the output rate, and the stop code of the kernel."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import layout as L

STOP_REASONS = {
    1: "ground_impact",
    2: "load_factor",
    3: "load_factor",
    4: "diverged",
    5: "diverged",
    6: "non_finite",
    7: "altitude_max",
}


@dataclass
class Run:
    """What a compiled run returns: recorded times, augmented states and applied controls;
    the previous and last state (for locating a ground contact), the stop code."""

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    code: int
    steps: int
    x_prev: np.ndarray
    x_last: np.ndarray
    u_last: np.ndarray
    t_last: float


def open_loop(control_names, base, signals, grid) -> np.ndarray:
    """Open-loop control values (trim value plus signals, not yet clipped) on a time grid:
    shape grid.shape + (n_controls,)."""
    cols = []
    for name in control_names:
        v = np.full(grid.shape, float(base.get(name, 0.0)))
        s = signals.get(name)
        if s is not None:
            sv = s.sample(grid)
            v = sv if s.absolute else v + sv
        cols.append(v)
    return np.stack(cols, axis=-1) if cols else np.zeros(grid.shape + (0,))


def run_rk4(packed, x0, base, signals, n, dt, limits, every=1, progress=None, chunk=20000) -> Run:
    """Integrate n RK4 steps of dt from x0 (13 + controller states) at t = 0."""
    from .core import rk4

    every = max(1, int(every))
    chunk = max(every, (chunk // every) * every)
    names = packed.control_names
    nu = len(names)
    nx = x0.shape[0]
    nrec_max = n // every + 1
    TS = np.empty(nrec_max + 1)
    XS = np.empty((nrec_max + 1, nx))
    US = np.empty((nrec_max + 1, nu))
    XL = np.zeros((2, nx))
    UL = np.zeros((2, nu))
    OL = np.zeros((2, L.NOUT))
    x = np.ascontiguousarray(x0, dtype=float)
    limits = np.ascontiguousarray(limits, dtype=float)
    start, rec, code = 0, 0, 0
    first = True
    while start < n:
        k = min(chunk, n - start)
        t0 = start * dt
        grid = t0 + np.arange(k)[:, None] * dt + np.array([0.0, 0.5 * dt, dt])[None, :]
        U = np.ascontiguousarray(open_loop(names, base, signals, grid))
        xs = np.empty((k // every + 1, nx))
        us = np.empty((k // every + 1, nu))
        ts = np.empty(k // every + 1)
        U0 = np.zeros(nu)
        steps, nrec, code = rk4(x, U, t0, dt, k, packed.M, limits, every, xs, us, ts, XL, UL, OL, U0)
        if first:
            TS[0] = 0.0
            XS[0] = x
            US[0] = U0
            rec = 1
            first = False
        TS[rec : rec + nrec] = ts[:nrec]
        XS[rec : rec + nrec] = xs[:nrec]
        US[rec : rec + nrec] = us[:nrec]
        rec += nrec
        start += steps
        x = XL[1].copy()
        if progress:
            progress(start / n)
        if code:
            break
    return Run(
        t=TS[:rec],
        x=XS[:rec],
        u=US[:rec],
        code=int(code),
        steps=start,
        x_prev=XL[0].copy(),
        x_last=XL[1].copy(),
        u_last=UL[1].copy(),
        t_last=start * dt,
    )
