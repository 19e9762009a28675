"""Stability-and-control-derivative aerodynamic model (the Navion report, eqs. 20-25, extended).

Coefficients are linear in the flow angles, the nondimensional rates and the control
deflections, with two documented nonlinearities: the induced-drag polar and stall.

    CL = CL0 + CLa a + CLad a_dot c/2V + CLq q c/2V + sum_j CL_dj d_j
    CD = CD0 + CDa a + k CL_att^2 + sum_j CD_dj d_j,   CL_att = CL0 + CLa a + sum_j CL_dj d_j
    CY = CY0 + CYb b + CYp p b/2V + CYr r b/2V + sum_j CY_dj d_j
    Cl = Cl0 + Clb b + Clp p b/2V + Clr r b/2V + sum_j Cl_dj d_j       (likewise Cn)
    Cm = Cm0 + Cma a + Cmad a_dot c/2V + Cmq q c/2V + sum_j Cm_dj d_j

An asymmetric airplane (a morphing wing swept on one side) couples the two planes: the
cross derivatives of AVL's full stability matrix add CLb b + CLp p b/2V + CLr r b/2V to
the lift (attached part), Cmb b + Cmp p b/2V + Cmr r b/2V to the pitching moment, and
Xa a + Xq q c/2V to X = CY, Cl, Cn (Drela & Youngren, *AVL 3.36 User Primer*; Grant's
thesis, sec. 3.4.2).  All are zero by default and for a symmetric airplane.

The polar squares the static lift CL_att, not the rate and alpha-dot lift: the model then
stays affine in alpha-dot, so the engine solves the implicit alpha-dot exactly with two
evaluations; the induced drag of the rate terms (k (2 CL_att CLq q c/2V + ...)) is of the
order of the rate terms squared and is left out (a choice, stated here; the textbook
polar with the whole CL would make the alpha-dot equation quadratic).

Flaps are a control like the others (``flap``, positive trailing edge down, declared under
``controls:`` with its limits): ``CLdf``, ``CDdf`` and ``Cmdf`` add CLdf df, CDdf df and
Cmdf df (per radian of flap), and the flap's lift is part of CL_att, so it also pays its
induced drag k CL_att^2.  The stall is an angle of attack (below): with the flap down the
lift curve is shifted by CLdf df up to the same stall angle, so the maximum lift rises by
CLdf df (an upper bound: real flaps raise CLmax by less than their lift at a given angle and
stall a little earlier; a stall with flaps that matters needs a CLmax for that setting).

``axes: stability`` (the default, as in most textbooks and in AVL) means p, r, Cl and Cn
are stability-axis quantities: the body rates are rotated into stability axes before use
and the moments are rotated back.  ``axes: body`` takes p, r, Cl, Cn as body-axis
quantities.  CL and CD are always lift and drag (perpendicular and parallel to the
relative wind in the symmetry plane).

Stall
-----
Lift follows the linear model until it reaches ``CLmax`` (or ``-CLmax`` at negative
angles), then blends within a few degrees into a flat-plate normal-force model

    CN = CN90 sin(a),  CL_fp = CN cos(a),  CD_fp = CD0 + CN sin(a)

using the sigmoid blend of Beard & McLain, *Small Unmanned Aircraft* (2012), eq. 4.10,
sigma = (1 + e^-M(a-a+) + e^M(a-a-)) / ((1 + e^-M(a-a+)) (1 + e^M(a-a-))), with
sharpness M = ``stall_sharpness`` [1/rad].  Beard & McLain centre the blend on the stall
angle; flightdyn moves each centre a little past the linear stall angle
(CLmax - CL0)/CLa, solved once at construction, so that the blended curve peaks at
CLmax (centred on the stall angle, the peak would be only about (CLmax + CL_fp)/2).  CN90 = 1.2 by default: the normal-force
coefficient of a flat plate of aspect ratio about 6 at 90 deg (Hoerner, *Fluid-Dynamic
Drag*, 1965, fig. 3-16).  So lift at 60 deg is about 0.5, never the 4.6 a linear slope
would give.  Rate and control terms are kept after stall (scaled by 1 - sigma for lift).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .base import AeroCoefficients, AeroModelBase, FlowState, Reference

#: File suffix of a control derivative -> the control it belongs to (the Navion report / textbook
#: names; ``df``, the flap, positive trailing edge down: CLdf, CDdf, Cmdf)
CONTROL_SUFFIXES: dict[str, str] = {"de": "elevator", "da": "aileron", "dr": "rudder", "ih": "stabilizer",
                                    "df": "flap"}

#: The coefficient each control derivative may act on
CONTROL_COEFFS = ("CL", "CD", "CY", "Cl", "Cm", "Cn")

#: Every static/rate derivative name the model knows (controls come from CONTROL_SUFFIXES)
DERIVATIVE_NAMES = (
    "CL0", "CLa", "CLad", "CLq",
    "CD0", "CDa", "k",
    "Cm0", "Cma", "Cmad", "Cmq",
    "CY0", "CYb", "CYp", "CYr",
    "Cl0", "Clb", "Clp", "Clr",
    "Cn0", "Cnb", "Cnp", "Cnr",
    # cross-coupling derivatives of an asymmetric airplane (AVL's names; zero when symmetric)
    "CLb", "CLp", "CLr", "CYa", "CYq", "Cla", "Clq", "Cmb", "Cmp", "Cmr", "Cna", "Cnq",
)


@dataclass(frozen=True)
class StabilityDerivatives:
    """Derivatives per radian; rates nondimensional (p b/2V, q c/2V, r b/2V, a_dot c/2V).

    ``controls`` maps a control name to its derivatives, e.g.
    ``{"elevator": {"CL": 0.355, "Cm": -0.923}}``.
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
        """Build from flat AVL-like names (``CLde``, ``Cnda``...); raises KeyError on unknown."""
        plain: dict[str, float] = {}
        controls: dict[str, dict[str, float]] = {}
        for name, val in values.items():
            if name in DERIVATIVE_NAMES:
                plain[name] = float(val)
                continue
            for coeff in CONTROL_COEFFS:
                suffix = name[len(coeff):]
                if name.startswith(coeff) and suffix in CONTROL_SUFFIXES:
                    controls.setdefault(CONTROL_SUFFIXES[suffix], {})[coeff] = float(val)
                    break
            else:
                raise KeyError(name)
        return cls(**plain, controls=controls, **options)


class DerivativeModel(AeroModelBase):
    """Aerodynamic model built from :class:`StabilityDerivatives` (answers :class:`AeroModel`).

    Its equations are the compiled kernel :func:`flightdyn.engine.models.derivative_coeffs`
    (the module docstring describes them); :meth:`coefficients` runs that kernel over any
    batch, and the simulator runs the same kernel inside its compiled loop.

    Parameters
    ----------
    derivatives : StabilityDerivatives
        The derivative set (``d`` on the model).
    reference : Reference
        Reference area, span, chord and moment point of the coefficients.
    uses_alpha_dot : bool, optional
        The protocol's flag (:class:`~flightdyn.aero.base.AeroModel`) for a model evaluated
        in Python; the compiled kernel reads CLad and Cmad themselves.  Default True.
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
        """The derivative vector of the kernel (engine/layout.py: DERIVATIVE_NAMES, then the
        blend centres, sharpness, CN90 and the axes flag)."""
        d = self.d
        return np.array([getattr(d, n) for n in DERIVATIVE_NAMES]
                        + [self.a_stall_pos, self.a_stall_neg, d.stall_sharpness, d.CN90,
                           0.0 if d.axes == "stability" else 1.0], dtype=float)

    def control_matrix(self, control_names) -> np.ndarray:
        """(n_controls x 6) control derivatives (CL CD CY Cl Cm Cn) in the order of
        ``control_names``; zero rows for controls this model does not know."""
        d = self.d
        return np.array([[d.controls.get(n, {}).get(c, 0.0) for c in CONTROL_COEFFS] for n in control_names],
                        dtype=float).reshape(len(tuple(control_names)), 6)

    def pack(self, ctx):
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
        self.__dict__.pop("_kernel_pack_cache", None)     # the blend centres may just have moved
        return aero_coefficients(self, flow, {}, ())[1]

    def _static_lift(self, alpha):
        return self._lift_drag(alpha)[0]

    def _blend_centres(self) -> tuple[float, float]:
        """Place each blend centre so that the blended lift curve peaks at exactly +CLmax
        (and -CLmax): a blend centred on the linear stall angle would cut the peak to about
        (CLmax + CL_flat_plate)/2.  The peak grows with the centre: a scan brackets the root,
        bisection refines it to 1e-10 rad."""
        from ..errors import InputError
        d = self.d
        from ..engine import layout as L
        from ..engine.models import aero_batch
        lin_pos, lin_neg = self.a_stall_pos, self.a_stall_neg
        grid = np.linspace(0.0, 1.5, 6001)
        flows = {s: np.ascontiguousarray(np.column_stack([np.ones_like(grid), s * grid, np.zeros((grid.size, 5))]))
                 for s in (1.0, -1.0)}
        D = self.parameter_vector()
        AI = np.zeros(L.NAI, dtype=np.int64)
        AI[L.AI_TABLE_A] = AI[L.AI_TABLE_B] = -1
        none = np.zeros((grid.size, 0))
        TG, TI, TV = np.zeros(1), np.zeros((0, L.NTI), dtype=np.int64), np.zeros(1)
        out = np.empty((grid.size, L.NAERO_OUT))

        def peak_error(centre, sign):   # the lift kernel on the grid, this centre
            D[L.A_STALL_POS if sign > 0 else L.A_STALL_NEG] = centre
            aero_batch(D, AI, TG, TI, TV, none, none, flows[sign], 1.0, 1.0, out)
            return float(sign * (np.max(out[:, 6]) if sign > 0 else np.min(out[:, 6]))) - d.CLmax

        def solve(sign, lin):
            cs = lin + sign * np.linspace(-0.3, 0.5, 9)
            errs = [peak_error(c, sign) for c in cs]
            k = next((i for i in range(1, len(cs)) if errs[i - 1] <= 0.0 < errs[i]), None)
            if k is None:
                flat = 0.5 * d.CN90
                raise InputError(field="aerodynamics.CLmax", value=d.CLmax,
                                 expected=f"a maximum lift coefficient the lift curve can peak at: above "
                                          f"the flat-plate lift of the stalled wing (CN90/2 = {flat:.3g}; lower "
                                          f"CN90 for a smaller CLmax) and reached by the linear lift within about "
                                          f"30 deg (CL0 {d.CL0:.3g}, CLa {d.CLa:.3g} per rad)")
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
        """sigma(alpha) in [0, 1]: 0 attached, 1 fully stalled (Beard & McLain eq. 4.10)."""
        from ..engine.models import stall_blend
        D = self.parameter_vector()
        a = np.asarray(alpha, dtype=float)
        return np.vectorize(lambda x: stall_blend(D, x), otypes=[float])(a) if a.ndim else \
            np.asarray(stall_blend(D, float(a)))

    def coefficients(self, flow: FlowState, controls: Mapping[str, np.ndarray]) -> AeroCoefficients:
        from ..engine.api import aero_coefficients
        return aero_coefficients(self, flow, controls, tuple(self.d.controls))[0]


