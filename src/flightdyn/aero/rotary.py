"""Rotary-balance aerodynamic model: ``aerodynamics: {model: rotary, ...}`` for the 6-DOF engine.

The data of a rotary balance (or TM-4009 strip theory), C_rot(alpha, omega) with omega the
body rate along the velocity vector, blended above the stall with the conventional static
model, whose rates perpendicular to V, sideslip and controls act as increments
(Bihrle & Barnhart, AIAA-80-1564).  :class:`RotaryTable` holds the data, :class:`RotaryModel`
answers the aero-model protocol; ``load_aircraft("model-a", tail=3)`` builds the tables of
another spin_geometry tail.  The file form and the equations are in docs/rotary-model.md.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Mapping

import numpy as np

from ..io.schema.rotary import RotarySpec
from .base import AeroCoefficients, AeroModelBase, FlowState, Reference
from .registry import BuildContext, build_aero_model, register_aero_model

_ORDER = ("CX", "CY", "CZ", "Cl", "Cm", "Cn")


@dataclass(frozen=True)
class RotaryTable:
    """Rotary-balance data: body-axis coefficients about the cg on an (alpha, omega) grid.

    Parameters
    ----------
    alpha : ndarray
        Increasing angles of attack [rad].
    omega : ndarray
        Increasing nondimensional spin rates Omega_V b / 2V.
    values : dict
        CX, CY, CZ, Cl, Cm, Cn, each of shape (alpha, omega).
    source : str, optional
        Where the data come from.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.aero.rotary import RotaryTable
    >>> a, w = np.radians([0.0, 90.0]), np.array([0.0, 1.0])
    >>> vals = {c: np.zeros((2, 2)) for c in ("CX", "CY", "CZ", "Cl", "Cm", "Cn")}
    >>> vals["Cn"] = np.array([[0.0, 0.1], [0.0, 0.3]])
    >>> round(float(RotaryTable(a, w, vals)(np.radians(45.0), 0.5)["Cn"]), 6)      # bilinear
    0.1
    """

    alpha: np.ndarray  # rad, increasing
    omega: np.ndarray  # increasing
    values: dict
    source: str = ""

    def grid_values(self) -> np.ndarray:
        """The values as one array.

        Returns
        -------
        ndarray
            (alpha, omega, 6) in the order CX CY CZ Cl Cm Cn.
        """
        return np.stack([np.asarray(self.values[c], dtype=float) for c in _ORDER], axis=-1)

    def __call__(self, alpha, omega) -> dict:
        """Bilinear interpolation in (alpha, omega), held at the edges (the engine's table kernel)."""
        from ..engine.api import table_lookup

        a, w = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(omega, float))
        o = table_lookup([self.alpha, self.omega], self.grid_values(), np.stack([a, w], axis=-1))
        return {c: o[..., k] for k, c in enumerate(_ORDER)}

    @classmethod
    def from_strip_theory(cls, ap, tail: int, alpha_deg, omega) -> "RotaryTable":
        """The table of TM-4009 strip theory (the BWHV build-up, :func:`flightdyn.aero.spin.buildup.spin_tables`).

        Parameters
        ----------
        ap : flightdyn.aero.spin.geometry.SpinAirplane
            The spin geometry.
        tail : int
            Which of its tails.
        alpha_deg : array_like
            The alpha grid [deg].
        omega : array_like
            The omega grid.

        Returns
        -------
        RotaryTable
        """
        from .spin.buildup import spin_tables

        t = spin_tables(ap, tail, alpha_deg=alpha_deg, omega=omega, configs=("BWHV",))
        co = t.configurations["BWHV"]
        vals = {"CX": -co["CA"], "CY": co["CY"], "CZ": -co["CN"], "Cl": co["Cl"], "Cm": co["Cm"], "Cn": co["Cn"]}
        return cls(
            np.radians(np.asarray(alpha_deg, float)),
            np.asarray(omega, float),
            vals,
            source=f"TM-4009 strip theory, {ap.name} tail {tail}, BWHV",
        )

    @classmethod
    def from_csv(cls, path: Path, file: str = "") -> "RotaryTable":
        """The table of a rotary-balance CSV file.

        Parameters
        ----------
        path : pathlib.Path
            Columns alpha_deg, omega, CX, CY, CZ, Cl, Cm, Cn, one row per grid point (a full
            grid); lines starting with ``#`` are comments.
        file : str, optional
            The aircraft file that names it.

        Returns
        -------
        RotaryTable

        Raises
        ------
        flightdyn.errors.InputError
            For missing columns, non-numeric cells or an incomplete grid.
        """
        from ..errors import InputError

        with path.open(encoding="utf-8") as fh:
            rows = list(csv.DictReader(ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")))
        need = ("alpha_deg", "omega") + _ORDER
        if not rows or any(c not in rows[0] for c in need):
            raise InputError(
                file=str(path),
                field="header",
                value=list(rows[0]) if rows else None,
                expected=f"columns {', '.join(need)}",
            )
        try:
            arr = np.array([[float(r[c]) for c in need] for r in rows])
        except ValueError:
            raise InputError(file=str(path), field="(values)", value="non-numeric cell", expected="numbers") from None
        A = np.unique(arr[:, 0])
        W = np.unique(arr[:, 1])
        if A.size < 2 or W.size < 2 or arr.shape[0] != A.size * W.size:
            raise InputError(
                file=str(path),
                field="alpha_deg/omega",
                value=f"{arr.shape[0]} rows",
                expected=f"a full grid ({A.size} alphas x {W.size} omegas = {A.size * W.size} rows)",
            )
        vals = {c: np.zeros((A.size, W.size)) for c in _ORDER}
        ia = np.searchsorted(A, arr[:, 0])
        iw = np.searchsorted(W, arr[:, 1])
        for k, c in enumerate(_ORDER):
            vals[c][ia, iw] = arr[:, 2 + k]
        return cls(np.radians(A), W, vals, source=str(path))


def _smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(np.pi * x)


class RotaryModel(AeroModelBase):
    """A static model blended with rotary-balance data (answers :class:`~flightdyn.aero.base.AeroModel`).

    The equations (docs/rotary-model.md) are the compiled kernel
    :func:`flightdyn.engine.models.rotary_coeffs`, which :meth:`coefficients` runs.

    Parameters
    ----------
    table : RotaryTable
        The rotary data.
    static : flightdyn.aero.derivatives.DerivativeModel
        The conventional model.
    reference : flightdyn.aero.base.Reference
    alpha_start, alpha_full : float
        The blend from the static model (0) to the rotary data (1) [rad].
    rudder_fraction : tuple of ndarray, optional
        The unshielded fin fraction tabulated as (|alpha| grid [rad], fraction).
    spin_airplane : flightdyn.aero.spin.geometry.SpinAirplane, optional
        The strip-theory geometry the table comes from.
    tail : int, optional
        Its tail.

    Raises
    ------
    TypeError
        For a static model that is not a stability-derivative model.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.io.files import load_aircraft
    >>> from flightdyn.aero.base import FlowState
    >>> ac = load_aircraft("model-a")
    >>> round(float(ac.aero.weight(np.radians(30.0))), 3), type(ac.aero).__name__
    (1.0, 'RotaryModel')
    >>> co = ac.aero.coefficients(FlowState(V=40.0, alpha=np.radians(45.0), beta=0.0, r=1.5), {"rudder": 0.0})
    >>> bool(np.isfinite(co.as_array()).all())
    True
    """

    uses_alpha_dot = False

    def __init__(
        self,
        table: RotaryTable,
        static,
        reference: Reference,
        alpha_start: float,
        alpha_full: float,
        rudder_fraction: tuple | None = None,
        spin_airplane=None,
        tail: int | None = None,
    ):
        from .derivatives import DerivativeModel

        if not isinstance(static, DerivativeModel):
            raise TypeError(
                f"the static model of a rotary model is a stability-derivative model (got {type(static).__name__})"
            )
        self.table = table
        self.static = static
        self.reference = reference
        self.alpha_start, self.alpha_full = float(alpha_start), float(alpha_full)
        self.rudder_fraction = (
            None
            if rudder_fraction is None
            else (np.asarray(rudder_fraction[0], float), np.asarray(rudder_fraction[1], float))
        )
        self.spin_airplane = spin_airplane
        self.tail = tail

    def weight(self, alpha):
        """The blend weight of the rotary data.

        Parameters
        ----------
        alpha : array_like
            Angle of attack [rad].

        Returns
        -------
        ndarray
            0 below alpha_start (and at negative alpha, where the table has no data and the
            static model's flat-plate branch holds), 1 above alpha_full, a cosine between.
        """
        a = np.asarray(alpha, float)
        return _smoothstep((a - self.alpha_start) / (self.alpha_full - self.alpha_start))

    def spin_rate(self, flow: FlowState):
        """The body rate along the velocity vector and the rest.

        Parameters
        ----------
        flow : flightdyn.aero.base.FlowState

        Returns
        -------
        Omega_V : ndarray
            [rad/s].
        omega : ndarray
            Omega_V b / 2V.
        perpendicular : tuple of ndarray
            (p, q, r) - Omega_V V_hat [rad/s].
        """
        a, b = np.asarray(flow.alpha, float), np.asarray(flow.beta, float)
        vx, vy, vz = np.cos(a) * np.cos(b), np.sin(b), np.sin(a) * np.cos(b)
        p, q, r = (np.asarray(x, float) for x in (flow.p, flow.q, flow.r))
        Om = p * vx + q * vy + r * vz
        V = np.maximum(np.asarray(flow.V, float), 1e-6)
        return Om, Om * self.reference.span / (2 * V), (p - Om * vx, q - Om * vy, r - Om * vz)

    def control_power_code(self, name: str) -> int:
        """The kernel's code of a control's separated-flow factor (:meth:`control_power`)."""
        from ..engine import layout as L

        if name == "rudder" and self.rudder_fraction is not None:
            return L.CP_RUDDER
        if name in ("elevator", "aileron", "stabilizer"):
            return L.CP_COS
        return L.CP_ONE

    def control_power(self, name: str, alpha):
        """The factor on a control's static increment in the separated-flow branch (docs/rotary-model.md).

        Parameters
        ----------
        name : str
            The control.
        alpha : array_like
            Angle of attack [rad].

        Returns
        -------
        ndarray
            |cos(alpha)| for elevator, aileron and stabilizer, the unshielded fin fraction for
            the rudder (with ``rudder_fraction``), 1 otherwise.
        """
        from ..engine import layout as L

        a = np.asarray(alpha, float)
        code = self.control_power_code(name)
        if code == L.CP_RUDDER:
            return np.interp(np.abs(a), *self.rudder_fraction)
        if code == L.CP_COS:
            return np.abs(np.cos(a))
        return np.ones_like(a)

    def pack(self, ctx):
        """The engine's flat arrays of this model (``engine/pack.py``).

        Parameters
        ----------
        ctx : flightdyn.engine.pack.PackContext

        Returns
        -------
        AF : ndarray
            The static model's parameters, then the blend angles.
        AI : ndarray
            The integer slots, the tables and each control's power code.
        """
        from ..engine import layout as L

        AF_s, _ = self.static.pack(ctx)
        AI = np.zeros(L.NAI + len(ctx.control_names), dtype=np.int64)
        AI[L.AI_TYPE] = L.AERO_ROTARY
        AI[L.AI_NC] = len(ctx.control_names)
        AI[L.AI_USES_AD] = 0
        AI[L.AI_TABLE_A] = ctx.tables.add([self.table.alpha, self.table.omega], self.table.grid_values())
        AI[L.AI_TABLE_B] = -1
        if self.rudder_fraction is not None:
            AI[L.AI_TABLE_B] = ctx.tables.add([self.rudder_fraction[0]], self.rudder_fraction[1][:, None])
        for j, name in enumerate(ctx.control_names):
            AI[L.NAI + j] = self.control_power_code(name)
        return np.r_[AF_s, self.alpha_start, self.alpha_full], AI

    def coefficients(self, flow: FlowState, controls: Mapping[str, np.ndarray]) -> AeroCoefficients:
        """The body-axis coefficients of a flow state (the aero-model protocol; alpha-dot not used).

        Parameters
        ----------
        flow : flightdyn.aero.base.FlowState
        controls : mapping of str to array_like
            Deflections by control name [rad].

        Returns
        -------
        flightdyn.aero.base.AeroCoefficients
        """
        from ..engine.api import aero_coefficients

        controls = {k: v for k, v in (controls or {}).items() if not k.startswith("__")}
        names = tuple(dict.fromkeys(list(self.static.d.controls) + list(controls)))
        return aero_coefficients(self, replace(flow, alpha_dot=0.0), controls, names)[0]


@register_aero_model("rotary", schema=RotarySpec)
def build(spec: RotarySpec, ctx: BuildContext) -> RotaryModel:
    """The :class:`RotaryModel` of a validated ``aerodynamics: {model: rotary, ...}`` section.

    Parameters
    ----------
    spec : RotarySpec
        The section, validated (:mod:`flightdyn.io.schema.rotary`; angles SI).
    ctx : BuildContext
        The aircraft's reference, the file's folder and where the section is.

    Returns
    -------
    RotaryModel
        Its static model built from ``spec.static``; its rotary table read from
        ``spec.table`` or computed by strip theory from ``spec.spin_geometry``.

    Raises
    ------
    InputError
        For a table or a spin geometry that cannot be read, or a tail it does not define.
    """
    static = build_aero_model(spec.static, ctx.at("static"))
    ap = None
    tail = None
    frac = None
    if spec.table is not None:
        table = RotaryTable.from_csv(spec.table, ctx.file)
    else:
        from .spin.geometry import spin_airplane_from_dict

        assert spec.spin_geometry is not None  # the schema asks for it without a table
        ref = ctx.reference
        ap = spin_airplane_from_dict(
            spec.spin_geometry, file=ctx.file, base=ctx.base_dir, reference=(ref.area, ref.span, ref.chord)
        )
        tail = min(ap.tails) if spec.tail is None else spec.tail
        ap.tail(tail)
        table = RotaryTable.from_strip_theory(ap, tail, spec.alpha_grid, spec.omega_grid)
        if spec.rudder_shielding:
            from .spin.vtail import shielded_area

            tc = ap.tail(tail)
            ag_f = np.radians(np.arange(0.0, 180.01, 0.5))
            fr_tab = 1.0 - shielded_area(ap, tc, ag_f) / ap.fin.area  # tabulated once (0.5 deg)
            frac = (ag_f, fr_tab)
    return RotaryModel(
        table,
        static,
        ctx.reference,
        spec.blend.alpha_start,
        spec.blend.alpha_full,
        rudder_fraction=frac,
        spin_airplane=ap,
        tail=tail,
    )
