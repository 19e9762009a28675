"""Stability-and-control-derivative aerodynamic model (the Navion report, eqs. 20-25, extended).

Coefficients linear in the flow angles, the nondimensional rates and the control
deflections (with the cross derivatives of an asymmetric airplane), an induced-drag polar,
and a stall that blends into a flat-plate normal force (Beard & McLain, *Small Unmanned
Aircraft*, 2012, eq. 4.10).  :class:`StabilityDerivatives` holds the derivatives,
:class:`DerivativeModel` answers the aero-model protocol; the equations are in
docs/derivative-model.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .base import AeroCoefficients, AeroModelBase, FlowState, Reference

#: File suffix of a control derivative -> the control it belongs to (the Navion report / textbook
#: names; ``df``, the flap, positive trailing edge down: CLdf, CDdf, Cmdf)
CONTROL_SUFFIXES: dict[str, str] = {"de": "elevator", "da": "aileron", "dr": "rudder", "ih": "stabilizer", "df": "flap"}

#: The coefficient each control derivative may act on
CONTROL_COEFFS = ("CL", "CD", "CY", "Cl", "Cm", "Cn")

#: Every static/rate derivative name the model knows (controls come from CONTROL_SUFFIXES)
DERIVATIVE_NAMES = (
    "CL0",
    "CLa",
    "CLad",
    "CLq",
    "CD0",
    "CDa",
    "k",
    "Cm0",
    "Cma",
    "Cmad",
    "Cmq",
    "CY0",
    "CYb",
    "CYp",
    "CYr",
    "Cl0",
    "Clb",
    "Clp",
    "Clr",
    "Cn0",
    "Cnb",
    "Cnp",
    "Cnr",
    # cross-coupling derivatives of an asymmetric airplane (AVL's names; zero when symmetric)
    "CLb",
    "CLp",
    "CLr",
    "CYa",
    "CYq",
    "Cla",
    "Clq",
    "Cmb",
    "Cmp",
    "Cmr",
    "Cna",
    "Cnq",
)


#: the blend centres of each lift curve solved so far (``DerivativeModel._blend_centres``)
_CENTRES: dict[tuple[float, ...], tuple[float, float]] = {}


@dataclass(frozen=True)
class StabilityDerivatives:
    """The derivatives of the model (docs/derivative-model.md), per radian.

    Every field named in :data:`DERIVATIVE_NAMES` is a derivative, zero by default: the
    static ones (CL0, CLa, CD0, CDa, Cm0, Cma, CYb, Clb, Cnb, ...), the nondimensional rate
    ones (CLq, Cmq, CLad, Cmad with q c/2V and a_dot c/2V; CYp, CYr, Clp, Clr, Cnp, Cnr with
    p b/2V and r b/2V), the induced-drag factor ``k`` and the cross derivatives of an
    asymmetric airplane (CLb, CLp, CLr, CYa, CYq, Cla, Clq, Cmb, Cmp, Cmr, Cna, Cnq).

    Parameters
    ----------
    controls : mapping of str to mapping of str to float, optional
        Control name -> its derivatives per radian by coefficient, e.g.
        ``{"elevator": {"CL": 0.355, "Cm": -0.923}}``.
    CLmax : float, optional
        The maximum lift coefficient; no stall by default.
    CN90 : float, optional
        The normal-force coefficient of the stalled wing at 90 deg.
    stall_sharpness : float, optional
        M of the stall blend [1/rad].
    axes : {'stability', 'body'}, optional
        The axes of p, r, Cl and Cn.

    Examples
    --------
    >>> from flightdyn.aero.derivatives import StabilityDerivatives
    >>> d = StabilityDerivatives(CL0=0.41, CLa=4.44, Cma=-0.683, controls={"elevator": {"Cm": -0.923}})
    >>> d.CLa, d.controls["elevator"]["Cm"]
    (4.44, -0.923)
    """

    CL0: float = 0.0
    CLa: float = 0.0
    CLad: float = 0.0
    CLq: float = 0.0
    CD0: float = 0.0
    CDa: float = 0.0
    k: float = 0.0
    Cm0: float = 0.0
    Cma: float = 0.0
    Cmad: float = 0.0
    Cmq: float = 0.0
    CY0: float = 0.0
    CYb: float = 0.0
    CYp: float = 0.0
    CYr: float = 0.0
    Cl0: float = 0.0
    Clb: float = 0.0
    Clp: float = 0.0
    Clr: float = 0.0
    Cn0: float = 0.0
    Cnb: float = 0.0
    Cnp: float = 0.0
    Cnr: float = 0.0
    CLb: float = 0.0
    CLp: float = 0.0
    CLr: float = 0.0
    CYa: float = 0.0
    CYq: float = 0.0
    Cla: float = 0.0
    Clq: float = 0.0
    Cmb: float = 0.0
    Cmp: float = 0.0
    Cmr: float = 0.0
    Cna: float = 0.0
    Cnq: float = 0.0
    controls: Mapping[str, Mapping[str, float]] = field(default_factory=dict)
    CLmax: float = float("inf")
    CN90: float = 1.2
    stall_sharpness: float = 50.0
    axes: str = "stability"

    @classmethod
    def from_flat(cls, values: Mapping[str, float], **options) -> "StabilityDerivatives":
        """The derivatives from flat AVL-like names (``CLde``, ``Cnda``, ...).

        Parameters
        ----------
        values : mapping of str to float
            Name -> value; a control derivative is a coefficient and a suffix of
            :data:`CONTROL_SUFFIXES` (``de`` elevator, ``da`` aileron, ``dr`` rudder, ``ih``
            stabilizer, ``df`` flap).
        **options
            ``CLmax``, ``CN90``, ``stall_sharpness``, ``axes``.

        Returns
        -------
        StabilityDerivatives

        Raises
        ------
        KeyError
            For an unknown name.

        Examples
        --------
        >>> from flightdyn.aero.derivatives import StabilityDerivatives
        >>> d = StabilityDerivatives.from_flat({"CLa": 4.44, "Cmde": -0.923, "Cnda": -0.0053})
        >>> d.controls
        {'elevator': {'Cm': -0.923}, 'aileron': {'Cn': -0.0053}}
        """
        plain: dict[str, float] = {}
        controls: dict[str, dict[str, float]] = {}
        for name, val in values.items():
            if name in DERIVATIVE_NAMES:
                plain[name] = float(val)
                continue
            for coeff in CONTROL_COEFFS:
                suffix = name[len(coeff) :]
                if name.startswith(coeff) and suffix in CONTROL_SUFFIXES:
                    controls.setdefault(CONTROL_SUFFIXES[suffix], {})[coeff] = float(val)
                    break
            else:
                raise KeyError(name)
        return cls(**plain, controls=controls, **options)


class DerivativeModel(AeroModelBase):
    """The aerodynamic model of :class:`StabilityDerivatives` (answers :class:`~flightdyn.aero.base.AeroModel`).

    Its equations are the compiled kernel :func:`flightdyn.engine.models.derivative_coeffs`
    (docs/derivative-model.md); :meth:`coefficients` runs that kernel over any batch, and the
    simulator runs the same kernel inside its compiled loop.

    Parameters
    ----------
    derivatives : StabilityDerivatives
        The derivative set (``d`` on the model).
    reference : Reference
        Reference area, span, chord and moment point of the coefficients.
    uses_alpha_dot : bool, optional
        The protocol's flag (:class:`~flightdyn.aero.base.AeroModel`) for a model evaluated
        in Python; the compiled kernel reads CLad and Cmad themselves.  Default True.

    Raises
    ------
    ValueError
        For ``axes`` other than ``'stability'`` or ``'body'``.
    flightdyn.errors.InputError
        For a CLmax the lift curve cannot peak at.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.aero.base import FlowState, Reference
    >>> from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
    >>> ref = Reference(17.09, 10.18, 1.74)
    >>> def lift(model, alpha):                                  # CL from the body-axis CX, CZ
    ...     co = model.coefficients(FlowState(V=50.0, alpha=alpha, beta=0.0), {})
    ...     return co.CX * np.sin(alpha) - co.CZ * np.cos(alpha)
    >>> linear = DerivativeModel(StabilityDerivatives(CL0=0.41, CLa=4.44, CD0=0.05, k=0.0663), ref)
    >>> [round(float(v), 4) for v in lift(linear, np.radians([0.0, 5.0]))]      # CL0 + CLa alpha
    [0.41, 0.7975]
    >>> stalling = DerivativeModel(StabilityDerivatives(CL0=0.41, CLa=4.44, CD0=0.05, k=0.0663, CLmax=1.2), ref)
    >>> round(float(lift(stalling, np.radians(np.linspace(0.0, 30.0, 3001))).max()), 4)       # peaks at CLmax
    1.2
    """

    def __init__(self, derivatives: StabilityDerivatives, reference: Reference, uses_alpha_dot: bool = True):
        if derivatives.axes not in ("stability", "body"):
            raise ValueError(f"axes must be 'stability' or 'body', got {derivatives.axes!r}")
        self.d = derivatives
        self.reference = reference
        self.uses_alpha_dot = bool(uses_alpha_dot)
        d = derivatives
        self.a_stall_pos, self.a_stall_neg = np.inf, -np.inf
        if np.isfinite(d.CLmax) and d.CLa > 0:
            self.a_stall_pos = (d.CLmax - d.CL0) / d.CLa
            self.a_stall_neg = (-d.CLmax - d.CL0) / d.CLa
            self.a_stall_pos, self.a_stall_neg = self._blend_centres()

    # ---- kernel parameters
    def parameter_vector(self) -> np.ndarray:
        """The derivative vector of the kernel.

        Returns
        -------
        ndarray
            ``engine/layout.py``'s order: :data:`DERIVATIVE_NAMES`, then the blend centres,
            the sharpness, CN90 and the axes flag.
        """
        d = self.d
        return np.array(
            [getattr(d, n) for n in DERIVATIVE_NAMES]
            + [self.a_stall_pos, self.a_stall_neg, d.stall_sharpness, d.CN90, 0.0 if d.axes == "stability" else 1.0],
            dtype=float,
        )

    def control_matrix(self, control_names) -> np.ndarray:
        """The control derivatives as a matrix.

        Parameters
        ----------
        control_names : sequence of str
            The aircraft's controls, in order.

        Returns
        -------
        ndarray
            (n_controls, 6) CL CD CY Cl Cm Cn per radian; zero rows for controls this model
            does not know.
        """
        d = self.d
        return np.array(
            [[d.controls.get(n, {}).get(c, 0.0) for c in CONTROL_COEFFS] for n in control_names], dtype=float
        ).reshape(len(tuple(control_names)), 6)

    def pack(self, ctx):
        """The engine's flat arrays of this model (``engine/pack.py``).

        Parameters
        ----------
        ctx : flightdyn.engine.pack.PackContext
            The packing context (the aircraft's controls).

        Returns
        -------
        AF : ndarray
            :meth:`parameter_vector` then the :meth:`control_matrix`, flat.
        AI : ndarray
            The integer slots (type code, number of controls, alpha-dot flag).
        """
        from ..engine import layout as L

        AI = np.zeros(L.NAI, dtype=np.int64)
        AI[L.AI_TYPE] = L.AERO_DERIVATIVE
        AI[L.AI_NC] = len(ctx.control_names)
        AI[L.AI_USES_AD] = 1 if (self.d.CLad != 0.0 or self.d.Cmad != 0.0) else 0
        AI[L.AI_TABLE_A] = AI[L.AI_TABLE_B] = -1
        return np.r_[self.parameter_vector(), self.control_matrix(ctx.control_names).ravel()], AI

    def _lift_drag(self, alpha):
        from ..engine.api import aero_coefficients

        flow = FlowState(V=1.0, alpha=np.asarray(alpha, dtype=float), beta=0.0)
        self.__dict__.pop("_kernel_pack_cache", None)  # the blend centres may just have moved
        return aero_coefficients(self, flow, {}, ())[1]

    def _static_lift(self, alpha):
        return self._lift_drag(alpha)[0]

    def _blend_centres(self) -> tuple[float, float]:
        """Place each blend centre so that the blended lift curve peaks at exactly +CLmax
        (and -CLmax): a blend centred on the linear stall angle would cut the peak to about
        (CLmax + CL_flat_plate)/2.  The peak grows with the centre: a scan brackets the root,
        bisection refines it to 1e-10 rad.

        The lift curve at zero sideslip, rates and controls depends on CL0, CLa, CLmax, the
        stall sharpness and CN90 only, so the centres are kept per those five values (a
        Monte Carlo that disperses other derivatives builds an aircraft per run: 30 ms each
        otherwise)."""
        d = self.d
        key = (float(d.CL0), float(d.CLa), float(d.CLmax), float(d.stall_sharpness), float(d.CN90))
        got = _CENTRES.get(key)
        if got is None:
            got = self._solve_blend_centres()
            if len(_CENTRES) >= 4096:
                _CENTRES.clear()
            _CENTRES[key] = got
        return got

    def _solve_blend_centres(self) -> tuple[float, float]:
        """:meth:`_blend_centres`, solved."""
        from ..errors import InputError

        d = self.d
        from ..engine import layout as L
        from ..engine.models import aero_batch

        lin_pos, lin_neg = self.a_stall_pos, self.a_stall_neg
        grid = np.linspace(0.0, 1.5, 6001)
        flows = {
            s: np.ascontiguousarray(np.column_stack([np.ones_like(grid), s * grid, np.zeros((grid.size, 5))]))
            for s in (1.0, -1.0)
        }
        D = self.parameter_vector()
        AI = np.zeros(L.NAI, dtype=np.int64)
        AI[L.AI_TABLE_A] = AI[L.AI_TABLE_B] = -1
        none = np.zeros((grid.size, 0))
        TG, TI, TV = np.zeros(1), np.zeros((0, L.NTI), dtype=np.int64), np.zeros(1)
        out = np.empty((grid.size, L.NAERO_OUT))

        def peak_error(centre, sign):  # the lift kernel on the grid, this centre
            D[L.A_STALL_POS if sign > 0 else L.A_STALL_NEG] = centre
            aero_batch(D, AI, TG, TI, TV, none, none, flows[sign], 1.0, 1.0, out)
            return float(sign * (np.max(out[:, 6]) if sign > 0 else np.min(out[:, 6]))) - d.CLmax

        def solve(sign, lin):
            cs = lin + sign * np.linspace(-0.3, 0.5, 9)
            errs = [peak_error(c, sign) for c in cs]
            k = next((i for i in range(1, len(cs)) if errs[i - 1] <= 0.0 < errs[i]), None)
            if k is None:
                flat = 0.5 * d.CN90
                raise InputError(
                    field="aerodynamics.CLmax",
                    value=d.CLmax,
                    expected=f"a maximum lift coefficient the lift curve can peak at: above "
                    f"the flat-plate lift of the stalled wing (CN90/2 = {flat:.3g}; lower "
                    f"CN90 for a smaller CLmax) and reached by the linear lift within about "
                    f"30 deg (CL0 {d.CL0:.3g}, CLa {d.CLa:.3g} per rad)",
                )
            # regula falsi with the Illinois modification (Dowell & Jarratt, BIT 11, 1971)
            a, b, fa, fb = cs[k - 1], cs[k], errs[k - 1], errs[k]
            side = 0
            c = b
            for _ in range(100):
                c = (a * fb - b * fa) / (fb - fa)
                fc = peak_error(c, sign)
                if abs(b - a) < 1e-10 or fc == 0.0:
                    break
                if (fc > 0) == (fb > 0):
                    b, fb = c, fc
                    if side == -1:
                        fa *= 0.5
                    side = -1
                else:
                    a, fa = c, fc
                    if side == 1:
                        fb *= 0.5
                    side = 1
            return c

        pos = solve(1.0, lin_pos)
        D[L.A_STALL_POS] = pos
        neg = solve(-1.0, lin_neg)
        self.__dict__.pop("_kernel_pack_cache", None)
        return pos, neg

    def stall_blend(self, alpha):
        """The stall blend sigma(alpha) (Beard & McLain eq. 4.10).

        Parameters
        ----------
        alpha : array_like
            Angle of attack [rad].

        Returns
        -------
        ndarray
            In [0, 1]: 0 attached, 1 fully stalled.
        """
        from ..engine.models import stall_blend

        a = np.asarray(alpha, dtype=float)
        if not np.isfinite(self.a_stall_pos):  # no stall: attached at every angle, as the kernel
            return np.zeros(a.shape)
        D = self.parameter_vector()
        return (
            np.vectorize(lambda x: stall_blend(D, x), otypes=[float])(a)
            if a.ndim
            else np.asarray(stall_blend(D, float(a)))
        )

    def coefficients(self, flow: FlowState, controls: Mapping[str, np.ndarray]) -> AeroCoefficients:
        """The body-axis coefficients of a flow state (the aero-model protocol).

        Parameters
        ----------
        flow : flightdyn.aero.base.FlowState
            Any batch shape.
        controls : mapping of str to array_like
            Deflections by control name [rad].

        Returns
        -------
        flightdyn.aero.base.AeroCoefficients
        """
        from ..engine.api import aero_coefficients

        return aero_coefficients(self, flow, controls, tuple(self.d.controls))[0]
