"""Aerodynamics over a configuration space: stability-derivative sets tabulated on a grid of
configuration variables (the sweep angles of a morphing wing, say) and interpolated
multilinearly in between, as Grant's thesis uses AVL's perturbation models at each
configuration (ch. 3, derivative maps over the sweep space).

Usage (Python)::

    from flightdyn.aero.config_table import ConfigTableModel
    model = ConfigTableModel(("mu1", "mu2"), (grid1, grid2), models, reference)
    # models: DerivativeModel objects, shape (len(grid1), len(grid2)) as a nested list

Every node holds a complete derivative set (static, rate and control derivatives, the
polar and the stall parameters); all of them, the solved stall-blend centres included,
are interpolated together, then the derivative model's equations
(:mod:`flightdyn.aero.derivatives`) run with the result.  Outside the grid the edge values
are held; the simulator refuses a configuration schedule that leaves the grid.  The kernel is
:func:`flightdyn.engine.models.aero_coeffs` (type AERO_CONFIG_TABLE).
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from .base import AeroCoefficients, AeroModelBase, FlowState, Reference
from .derivatives import DerivativeModel


class ConfigTableModel(AeroModelBase):
    """Derivative models on a grid over configuration variables (answers
    :class:`~flightdyn.aero.base.AeroModel`; ``flow.config`` gives the configuration)."""

    def __init__(self, names: Sequence[str], grids: Sequence[Sequence[float]], models, reference: Reference):
        self.names = tuple(names)
        self.grids = tuple(np.asarray(g, dtype=float).ravel() for g in grids)
        if len(self.names) != len(self.grids) or not 1 <= len(self.names) <= 8:
            raise ValueError("one grid per configuration variable, 1 to 8 variables")
        for n, g in zip(self.names, self.grids):
            if g.size < 1 or np.any(np.diff(g) <= 0) or not np.all(np.isfinite(g)):
                raise ValueError(f"the grid of {n} must be finite and strictly increasing")
        arr = np.empty(tuple(g.size for g in self.grids), dtype=object)
        flat = list(_flatten(models))
        if len(flat) != arr.size:
            raise ValueError(f"{len(flat)} models for a grid of {arr.size} nodes")
        for k, m in enumerate(flat):
            if not isinstance(m, DerivativeModel):
                raise TypeError(f"node {k}: a DerivativeModel, got {type(m).__name__}")
        arr.reshape(-1)[:] = flat
        self.models = arr
        self.reference = reference
        self.uses_alpha_dot = any(m.d.CLad != 0.0 or m.d.Cmad != 0.0 for m in flat)
        names_c: list[str] = []
        for m in flat:
            for c in m.d.controls:
                if c not in names_c:
                    names_c.append(c)
        self.control_names = tuple(names_c)
        for m in flat:
            if np.isfinite(m.a_stall_pos) != np.isfinite(flat[0].a_stall_pos):
                raise ValueError("either every node has a CLmax (stall) or none has")

    def config_ranges(self) -> dict[str, tuple[float, float]]:
        """The range of each configuration variable the table covers (outside it the edge
        values would be held: the simulator refuses a schedule that leaves it)."""
        return {n: (float(g[0]), float(g[-1])) for n, g in zip(self.names, self.grids)}

    def node_parameters(self, control_names) -> np.ndarray:
        """(grid shape..., 28 + 6 n_controls): each node's kernel parameters."""
        vals = [np.r_[m.parameter_vector(), m.control_matrix(control_names).ravel()] for m in self.models.reshape(-1)]
        return np.array(vals).reshape(self.models.shape + (-1,))

    def pack(self, ctx):
        from ..engine import layout as L

        AI = np.zeros(L.NAI, dtype=np.int64)
        AI[L.AI_TYPE] = L.AERO_CONFIG_TABLE
        AI[L.AI_NC] = len(ctx.control_names)
        AI[L.AI_USES_AD] = int(self.uses_alpha_dot)
        # the table is over the aircraft's configuration vector: map our variables onto it
        idx = [ctx.config_index(n) for n in self.names]
        if idx != list(range(len(ctx.config_names)))[: len(idx)] or len(idx) != len(ctx.config_names):
            raise _order_error(self.names, ctx.config_names)
        AI[L.AI_TABLE_A] = ctx.tables.add(self.grids, self.node_parameters(ctx.control_names))
        AI[L.AI_TABLE_B] = -1
        AI[L.AI_NCFG] = len(self.names)
        return np.zeros(1), AI

    def coefficients(self, flow: FlowState, controls: Mapping[str, np.ndarray]) -> AeroCoefficients:
        from ..engine.api import aero_coefficients

        names = tuple(dict.fromkeys(list(self.control_names) + [k for k in (controls or {}) if not k.startswith("__")]))
        return aero_coefficients(self, flow, controls, names, self.names)[0]


def _order_error(mine, theirs):
    from ..engine.pack import NotCompilable

    return NotCompilable(
        f"a configuration table over {', '.join(mine)} needs the aircraft's configuration "
        f"variables to be exactly these, in this order (the aircraft has {', '.join(theirs)})"
    )


def _flatten(x):
    if isinstance(x, DerivativeModel):
        yield x
        return
    if isinstance(x, np.ndarray) and x.dtype != object:
        raise TypeError("models must be DerivativeModel objects")
    for item in x.reshape(-1) if isinstance(x, np.ndarray) else x:
        yield from _flatten(item)
