"""Pack an aircraft, its environment, a configuration schedule and controllers into the flat
arrays of the compiled engine (the model tuple ``M`` of :mod:`flightdyn.engine.core`).

Each model packs itself: aero models answer ``pack(ctx) -> (AF, AI)``, mass models
``pack(ctx) -> (MF, MI)``, engines ``pack_row(ctx) -> row``, controllers
``pack(ctx, bus)``.  A model that cannot run compiled (an aero model written in Python, say)
has no ``pack`` or raises :class:`NotCompilable`, and the caller takes the Python path.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from . import layout as L


class NotCompilable(Exception):
    """A model the compiled engine cannot run; the message says which and why."""


class TableStore:
    """N-dimensional tables for the kernels: grids, values and a descriptor row each."""

    def __init__(self):
        self._grids: list[np.ndarray] = []
        self._values: list[np.ndarray] = []
        self._rows: list[list[int]] = []
        self._ng = 0
        self._nv = 0

    def add(self, grids: Sequence[np.ndarray], values: np.ndarray, mode: int = L.TAB_LINEAR) -> int:
        """Add a table over ``grids`` (increasing 1-D arrays) whose ``values`` have the shape
        ``tuple(len(g) for g in grids) + (n_values,)``; returns its id."""
        grids = [np.asarray(g, dtype=float).ravel() for g in grids]
        if not 1 <= len(grids) <= L.TAB_MAXDIM:
            raise ValueError(f"a table has 1 to {L.TAB_MAXDIM} dimensions, got {len(grids)}")
        sizes = [g.size for g in grids]
        values = np.asarray(values, dtype=float)
        if values.shape[:-1] != tuple(sizes):
            raise ValueError(f"table values of shape {values.shape} do not match the grid {sizes}")
        for g in grids:
            if g.size > 1 and np.any(np.diff(g) <= 0):
                raise ValueError("table grids must increase strictly")
        nv = values.shape[-1]
        row = [len(grids), self._ng, self._nv, nv, mode] + sizes + [0] * (L.TAB_MAXDIM - len(sizes))
        self._rows.append(row)
        self._grids.extend(grids)
        self._values.append(values.reshape(-1))
        self._ng += sum(sizes)
        self._nv += values.size
        return len(self._rows) - 1

    def arrays(self):
        TG = np.concatenate(self._grids) if self._grids else np.zeros(1)
        TV = np.concatenate(self._values) if self._values else np.zeros(1)
        TI = np.array(self._rows, dtype=np.int64).reshape(len(self._rows), L.NTI)
        return np.ascontiguousarray(TG), np.ascontiguousarray(TI), np.ascontiguousarray(TV)


@dataclass
class PackContext:
    """What a model needs to know to pack itself: the aircraft's control and configuration
    names (their order in the kernels' vectors), the table store, and, for a mass model given
    as functions of time, the instants it will be asked about."""

    control_names: tuple[str, ...]
    config_names: tuple[str, ...] = ()
    tables: TableStore = field(default_factory=TableStore)
    times: np.ndarray | None = None

    def control_index(self, name: str) -> int:
        return self.control_names.index(name) if name in self.control_names else -1

    def config_index(self, name: str) -> int:
        if name not in self.config_names:
            raise NotCompilable(
                f"configuration variable {name!r} is not declared by the aircraft "
                f"(declared: {', '.join(self.config_names) or 'none'})"
            )
        return self.config_names.index(name)


@dataclass(frozen=True)
class Packed:
    """An aircraft as data: the model tuple of the kernels and the names of its vectors."""

    M: tuple
    control_names: tuple[str, ...]
    config_names: tuple[str, ...]
    bus_names: tuple[str, ...]
    n_controller_states: int
    controller_state_names: tuple[str, ...]
    x_c0: np.ndarray  # initial controller states

    @property
    def n_states(self) -> int:
        return 13 + self.n_controller_states


def _pack_env(env, tables: TableStore) -> tuple[np.ndarray, np.ndarray]:
    from .. import atmosphere
    from ..dynamics import OneMinusCosineGust

    if env.density is not atmosphere.density or env.speed_of_sound is not atmosphere.speed_of_sound:
        raise NotCompilable("a user-defined atmosphere (Environment.density) runs in Python")
    gusts = env.gust
    if gusts is None:
        items: tuple = ()
    elif isinstance(gusts, OneMinusCosineGust):
        items = (gusts,)
    elif isinstance(gusts, (tuple, list)) and all(isinstance(g, OneMinusCosineGust) for g in gusts):
        items = tuple(gusts)
    else:
        raise NotCompilable("a gust model other than the 1 - cosine gust runs in Python")
    # a turbulence record is a table over time; a description not yet realised (the
    # simulator realises it at the start of a run) is not felt: the mean wind only
    turb = getattr(env, "turbulence", None)
    tid = turb.pack(tables) if turb is not None and getattr(turb, "realised", False) else -1
    ENV = np.array([env.gravity, *env.wind_ned, tid], dtype=float)
    G = np.array([[g.amplitude, g.start, g.duration, *g.direction] for g in items], dtype=float).reshape(-1, L.NG)
    return ENV, G


def pack_aircraft(
    aircraft,
    env,
    *,
    times=None,
    config_schedule=None,
    controllers: Sequence = (),
    t0: float = 0.0,
    x0=None,
    controls0: Mapping[str, float] | None = None,
    inertia_rates: bool = True,
) -> Packed:
    """The model tuple for ``aircraft`` in ``env``; raises :class:`NotCompilable`.

    ``times``: instants a mass model given as functions of time is sampled at (the RK4 stage
    times of a run); ``config_schedule``: a :class:`flightdyn.configuration.ConfigSchedule`;
    ``controllers``: controller blocks (:mod:`flightdyn.controllers`), which need the
    initial state ``x0`` and controls ``controls0`` for their reference values.
    ``inertia_rates=False`` drops the I_dot w term of the moment equation (a morphing study's
    comparison; the mass and inertia still follow the configuration).
    """
    ac = aircraft
    cnames = tuple(ac.controls)
    if len(cnames) > 32:
        raise NotCompilable("at most 32 controls")
    cfg_names = tuple(getattr(ac, "configuration", {}) or {})
    if len(cfg_names) > 16:
        raise NotCompilable("at most 16 configuration variables")
    ctx = PackContext(control_names=cnames, config_names=cfg_names, times=times)
    pack = getattr(ac.aero, "pack", None)
    if pack is None:
        raise NotCompilable(f"the aero model {type(ac.aero).__name__} is written in Python")
    AF, AI = pack(ctx)
    mpack = getattr(ac.mass, "pack", None)
    if mpack is None:
        raise NotCompilable(f"the mass model {type(ac.mass).__name__} is written in Python")
    MF, MI = mpack(ctx)
    rows = []
    for e in ac.propulsion:
        prow = getattr(e, "pack_row", None)
        if prow is None:
            raise NotCompilable(f"the propulsion model {type(e).__name__} is written in Python")
        rows.append(prow(ctx))
    E = np.array(rows, dtype=float).reshape(len(rows), L.NE)
    ENV, G = _pack_env(env, ctx.tables)
    CI = np.array([-1, 0, len(cfg_names), L.NBUS_BASE + len(cfg_names), int(bool(inertia_rates))], dtype=np.int64)
    if config_schedule is not None:
        CI[L.CFG_TABLE] = config_schedule.pack(ctx)
        CI[L.CFG_SMOOTH] = int(config_schedule.smooth)
    UMIN = np.array([ac.controls[n].min for n in cnames], dtype=float)
    UMAX = np.array([ac.controls[n].max for n in cnames], dtype=float)
    r = ac.reference
    REF = np.array([r.area, r.span, r.chord, *r.point], dtype=float)
    KI = np.zeros((0, L.NKI), dtype=np.int64)
    KF = np.zeros(1)
    KL = np.zeros(1, dtype=np.int64)
    bus_names = list(L.BUS_NAMES) + list(cfg_names)
    xc0 = np.zeros(0)
    state_names: list[str] = []

    def model(TG, TI, TV, CI, KI, KF, KL):
        return (
            np.ascontiguousarray(AF, dtype=float),
            np.ascontiguousarray(AI, dtype=np.int64),
            np.ascontiguousarray(MF, dtype=float),
            np.ascontiguousarray(MI, dtype=np.int64),
            np.ascontiguousarray(E),
            ENV,
            np.ascontiguousarray(G),
            TG,
            TI,
            TV,
            CI,
            KI,
            KF,
            KL,
            UMIN,
            UMAX,
            REF,
        )

    if controllers:
        from ..controllers import pack_controllers

        if x0 is None:
            raise ValueError("controllers need the initial state x0 for their reference values")
        KI, KF, KL, bus_names, xc0, state_names, CI = pack_controllers(
            controllers,
            ctx,
            bus_names,
            CI,
            lambda TG, TI, TV, CI_: model(TG, TI, TV, CI_, KI, KF, KL),
            t0=t0,
            x0=np.asarray(x0, float),
            controls0=dict(controls0 or {}),
        )
    TG, TI, TV = ctx.tables.arrays()
    return Packed(
        M=model(TG, TI, TV, CI, KI, KF, KL),
        control_names=cnames,
        config_names=cfg_names,
        bus_names=tuple(bus_names),
        n_controller_states=len(xc0),
        controller_state_names=tuple(state_names),
        x_c0=np.asarray(xc0, float),
    )


def compilable(aircraft, env) -> str | None:
    """None if the aircraft runs on the compiled engine in ``env``, else the reason it does not."""
    try:
        pack_aircraft(aircraft, env, times=np.zeros(1))
    except NotCompilable as exc:
        return str(exc)
    return None
