"""Python-facing calls of the model kernels (batched): what the numpy methods of the model
classes (``coefficients``, ``state``, ``thrust``) run, so they share the simulator's equations."""

from __future__ import annotations

from typing import Mapping

import numpy as np

from . import layout as L
from .pack import PackContext


def _packed(model, control_names: tuple[str, ...], config_names: tuple[str, ...]):
    cache = model.__dict__.setdefault("_kernel_pack_cache", {})
    key = (control_names, config_names)
    if key not in cache:
        ctx = PackContext(control_names=control_names, config_names=config_names)
        AF, AI = model.pack(ctx)
        TG, TI, TV = ctx.tables.arrays()
        cache[key] = (np.ascontiguousarray(AF, float), np.ascontiguousarray(AI, np.int64), TG, TI, TV)
    return cache[key]


def aero_coefficients(model, flow, controls: Mapping | None, control_names, config_names=()):
    """Coefficients of a packable aero ``model`` at ``flow`` (any broadcastable batch shape):
    an :class:`~flightdyn.aero.base.AeroCoefficients`, plus (CL, CD) as the second value."""
    from ..aero.base import AeroCoefficients
    from .models import aero_batch

    control_names = tuple(control_names)
    config_names = tuple(config_names)
    AF, AI, TG, TI, TV = _packed(model, control_names, config_names)
    controls = controls or {}
    cfg = flow.config or {}
    parts = [flow.V, flow.alpha, flow.beta, flow.p, flow.q, flow.r, flow.alpha_dot]
    parts += [controls.get(n, 0.0) for n in control_names]
    parts += [cfg.get(n, 0.0) for n in config_names]
    arrs = np.broadcast_arrays(*(np.asarray(p, dtype=float) for p in parts))
    shape = arrs[0].shape
    flat = [a.reshape(-1) for a in arrs]
    n = flat[0].size
    F = np.ascontiguousarray(np.stack(flat[:7], axis=-1)) if n else np.zeros((0, 7))
    nc, ng = len(control_names), len(config_names)
    U = np.ascontiguousarray(np.stack(flat[7 : 7 + nc], axis=-1)) if nc else np.zeros((n, 0))
    C = np.ascontiguousarray(np.stack(flat[7 + nc :], axis=-1)) if ng else np.zeros((n, 0))
    out = np.empty((n, L.NAERO_OUT))
    ref = model.reference
    aero_batch(AF, AI, TG, TI, TV, U, C, F, float(ref.span), float(ref.chord), out)
    o = out.reshape(shape + (L.NAERO_OUT,))
    return AeroCoefficients(*(o[..., k] for k in range(6))), (o[..., 6], o[..., 7])


def table_lookup(grids, values, points, mode: int = L.TAB_LINEAR) -> np.ndarray:
    """Interpolate the table (``grids``, ``values`` of shape sizes + (n,)) at ``points``
    (..., ndim) with the kernel the engine uses; returns (..., n)."""
    from .models import table_batch
    from .pack import TableStore

    ts = TableStore()
    tid = ts.add(grids, values, mode)
    TG, TI, TV = ts.arrays()
    P = np.asarray(points, dtype=float)
    nd = len(grids)
    shape = P.shape[:-1]
    P2 = np.ascontiguousarray(P.reshape(-1, nd))
    out = np.empty((P2.shape[0], np.asarray(values).shape[-1]))
    table_batch(tid, P2, TG, TI, TV, out)
    return out.reshape(shape + (out.shape[-1],))


def mass_state(model, t: float, config, config_rate, config_names):
    """(m, cg, I, Idot, Iinv) of a packable mass model from its kernel."""
    from .models import mass_batch

    ctx = PackContext(control_names=(), config_names=tuple(config_names), times=np.array([float(t)]))
    MF, MI = model.pack(ctx)
    TG, TI, TV = ctx.tables.arrays()
    cfg = np.array([[float((config or {}).get(n, 0.0)) for n in config_names]], dtype=float).reshape(1, -1)
    rate = np.array([[float((config_rate or {}).get(n, 0.0)) for n in config_names]], dtype=float).reshape(1, -1)
    out = np.empty((1, L.NMS))
    mass_batch(
        np.ascontiguousarray(MF, float),
        np.ascontiguousarray(MI, np.int64),
        TG,
        TI,
        TV,
        np.array([float(t)]),
        cfg,
        rate,
        out,
    )
    o = out[0]
    return (
        o[L.MS_M],
        o[L.MS_CG : L.MS_CG + 3].copy(),
        o[L.MS_I : L.MS_I + 9].reshape(3, 3).copy(),
        o[L.MS_IDOT : L.MS_IDOT + 9].reshape(3, 3).copy(),
        o[L.MS_IINV : L.MS_IINV + 9].reshape(3, 3).copy(),
    )


def engine_thrust(engine, u_axial, rho, throttle):
    """Thrust of one packable engine (any broadcastable shapes)."""
    from .models import thrust_batch

    row = np.asarray(engine.pack_row(PackContext(control_names=("throttle",))), dtype=float)
    a, r, th = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (u_axial, rho, throttle)))
    out = np.empty(a.size)
    thrust_batch(
        row, np.ascontiguousarray(a.ravel()), np.ascontiguousarray(r.ravel()), np.ascontiguousarray(th.ravel()), out
    )
    return out.reshape(a.shape)
