"""Aerodynamics of the morphing MAV over its configuration space: the package's vortex
lattice at each sweep set, normalised to one common reference and tabulated for
:class:`flightdyn.aero.config_table.ConfigTableModel`.

At each configuration, as the thesis does with AVL (D. T. Grant, *Modeling and Dynamic
Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis, University of Florida, 2009,
sec. 3.3): the lattice's full stability matrix (:func:`lattice_derivatives`), rescaled to
the unswept configuration's S, b, c (:func:`rescale`), with the Trefftz-plane induced drag,
a profile drag on the configuration's own area (:class:`ProfileDrag`) and the fuselage's
slender-body terms in sideslip (:func:`fuselage_terms`).  Tables over the four angles
(:func:`table_model`) or one family variable (:func:`family_model`, :data:`FAMILIES`), a
configuration and its mirror image solved once, kept on disk in :func:`cache_folder`.  The
model, its values and its limits are in docs/morphing.md, "Aerodynamics over the
configuration space and the aircraft".  SI and radians throughout.
"""

from __future__ import annotations

import hashlib
import math
import os
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..aero.base import Reference
from ..aero.config_table import ConfigTableModel
from ..aero.derivatives import DERIVATIVE_NAMES, DerivativeModel, StabilityDerivatives
from ..errors import InputError
from .vehicle import CONFIG_NAMES, Vehicle, parse_config, vehicle as _bundled

#: the configuration whose S, b, c every coefficient is referred to (unswept)
REFERENCE_CONFIG = (0.0, 0.0, 0.0, 0.0)

#: the lattice's controls under the aircraft's names (all in flightdyn's sign convention)
CONTROLS = ("elevator", "aileron", "rudder")
_ANTISYMMETRIC = ("aileron", "rudder")  # a mirror image of +delta is -delta
_COEFFS = ("CL", "CD", "CY", "Cl", "Cm", "Cn")
_LATERAL_COEFFS = ("CY", "Cl", "Cn")

#: one-variable families: mu_i = gain_i * d (d in rad).  "dive": symmetric, the outboard angle
#: twice the inboard one (thesis sec. 3.4.4.1; Table 3-1's configurations 5/10 ... 15/30 are this
#: family, and the geometry reproduces them with the thesis's numbers as this package's angles,
#: the outboard one measured from its inboard section), d = the outboard angle.  "turn": equal
#: but opposite, right wing +d, left wing -d, inboard and outboard alike (sec. 3.4.1.2, 3.4.5).
FAMILIES = {"dive": (0.5, 1.0, 0.5, 1.0), "turn": (1.0, 1.0, -1.0, -1.0)}

_POLAR_STEP = math.radians(2.0)


# ----------------------------------------------------------------------------- drag model
@dataclass(frozen=True)
class ProfileDrag:
    """Profile (viscous) drag, added to the lattice's induced drag.

    CD0 = (CDp S_i + drag_area) / S on the common reference S, for a configuration of wing
    area S_i.  ``CDp`` is a coefficient on the configuration's own area, the way an AVL file
    carries it (AVL's CDp is referred to the file's Sref, which the thesis sets to each
    configuration's Table 3-1 area).  Drag then falls with the wing area as the wings sweep back, which is the
    thesis's explanation of its constant-thrust speeds (sec. 3.4.4.1, Fig. 3-29: "less surface
    area is exposed to the oncoming air flow while the wings are morphed backward"), and the
    trim speed at 2 N rises with back sweep as it reports.  The thesis prints no drag data;
    0.068 makes the unswept airplane trim on 2 N at 22 m/s, the low end of its Fig. 3-29 (22-27
    m/s, the unswept configuration the slowest).  Of it, the thin 3 % cambered plate's section
    drag at chord Reynolds numbers of 1.6-1.9e5 (11.8 cm at 20-24 m/s) is a few hundredths
    (0.02-0.03: Pelletier and Mueller, "Low Reynolds number aerodynamics of low-aspect-ratio,
    thin/flat/cambered-plate wings", *Journal of Aircraft* 37(5), 2000; Mueller and DeLaurier,
    "Aerodynamics of small vehicles", *Annual Review of Fluid Mechanics* 35, 2003); the rest,
    about 0.0042 m^2 of drag area, is the pod, the pusher motor, the boom, the tails and the
    exposed joints and feathers (the 6 x 6 cm pod alone at a drag coefficient near 1 is 0.0036
    m^2).

    Parameters
    ----------
    CDp : float, optional
        The profile drag coefficient on the configuration's own area.
    drag_area : float, optional
        [m^2], a part that does not scale with the wing (0 by default; move the airframe's
        share here for a drag that does not follow the area).
    CLmax : float, optional
        The maximum lift coefficient of the wing on its own area (the stall of the derivative
        model; the lattice itself is linear): about 1 for thin cambered plates at these
        Reynolds numbers (Pelletier and Mueller 2000), an assumption.  Referred to the common
        reference it scales with the wing area, CLmax S_i/S.

    Examples
    --------
    >>> from flightdyn.morphing import ProfileDrag
    >>> round(ProfileDrag().cd0(wing_area=0.0912, sref=0.09487), 4)      # a swept wing, less area
    0.0654
    """

    CDp: float = 0.068
    drag_area: float = 0.0
    #: maximum lift coefficient of the wing on its own area (the stall of the derivative
    #: model; the lattice itself is linear): about 1 for thin cambered plates at these
    #: Reynolds numbers (Pelletier and Mueller 2000, above), an assumption.  Referred to the
    #: common reference it scales with the wing area, CLmax S_i/S.
    CLmax: float = 1.0

    def cd0(self, wing_area: float, sref: float) -> float:
        """CD0 referred to ``sref`` [m^2] at a configuration whose wing area is ``wing_area`` [m^2]."""
        return (self.CDp * wing_area + self.drag_area) / sref


# ----------------------------------------------------------------------------- reference
def common_reference(v: Vehicle | None = None) -> Reference:
    """The one reference of the tabulated model.

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.

    Returns
    -------
    flightdyn.aero.base.Reference
        Area, span and chord of the unswept configuration (Table 3-1's 0/0 row), moment
        point at the fixed cg (body axes, from the Table 3-8 origin, the mass model's origin).

    Examples
    --------
    >>> from flightdyn.morphing import common_reference
    >>> ref = common_reference()
    >>> round(ref.area * 1e4, 1), round(ref.span * 100, 2), round(ref.chord * 100, 2)     # cm^2, cm, cm
    (948.7, 80.4, 11.8)
    """
    from .lattice import lattice_geometry
    from .mass import reference_cg

    v = v or _bundled()
    g = lattice_geometry(REFERENCE_CONFIG, v)
    return Reference(
        area=float(g.sref),
        span=float(g.bref),
        chord=float(g.cref),
        point=tuple(float(c) for c in reference_cg(v, axes="body")),
    )


def _split(name: str) -> tuple[str, str]:
    """'Clp' -> ('Cl', 'p'), 'CLad' -> ('CL', 'ad'), 'Cm0' -> ('Cm', '0')."""
    for c in _COEFFS:
        if name.startswith(c) and name[len(c) :] in ("0", "a", "b", "p", "q", "r", "ad"):
            return c, name[len(c) :]
    raise KeyError(name)


def scale_factors(own: tuple[float, float, float], common: tuple[float, float, float]) -> dict:
    """The factors that refer a coefficient from one reference to another.

    Parameters
    ----------
    own : tuple of 3 float
        (S_i, b_i, c_i) of the configuration [m^2, m, m].
    common : tuple of 3 float
        (S, b, c) of the common reference.

    Returns
    -------
    dict
        ``coef``: per coefficient (force S_i/S, pitching moment S_i c_i/(S c), rolling and
        yawing moment S_i b_i/(S b)); ``rate``: per rate (q and alpha-dot c_i/c; p, r b_i/b);
        ``area``: S_i/S.

    Examples
    --------
    >>> from flightdyn.morphing.aero import scale_factors
    >>> f = scale_factors((0.5, 2.0, 0.25), (1.0, 4.0, 0.5))
    >>> f["coef"]["CL"], f["coef"]["Cm"], f["rate"]["q"]
    (0.5, 0.25, 0.5)
    """
    Si, bi, ci = own
    S, b, c = common
    f = Si / S
    coef = {"CL": f, "CD": f, "CY": f, "Cm": f * ci / c, "Cl": f * bi / b, "Cn": f * bi / b}
    rate = {"0": 1.0, "a": 1.0, "b": 1.0, "q": ci / c, "ad": ci / c, "p": bi / b, "r": bi / b}
    return {"coef": coef, "rate": rate, "area": f}


def rescale(values: dict, controls: dict, own, common) -> tuple[dict, dict]:
    """Derivatives ``values`` (StabilityDerivatives names) and ``controls`` ({control:
    {CL, CD, CY, Cl, Cm, Cn}}) referred to ``own`` = (S_i, b_i, c_i), rewritten for
    ``common`` = (S, b, c):

        C_X' = C_X * F_X                          (X = 0, alpha, beta, a control)
        C_Xq' = C_Xq * F_X * c_i/c,   C_Xp' = C_Xp * F_X * b_i/b,   C_Xr' = C_Xr * F_X * b_i/b
        F_CL = F_CD = F_CY = S_i/S,   F_Cm = S_i c_i/(S c),   F_Cl = F_Cn = S_i b_i/(S b)
        CD0' = CD0 S_i/S,   k' = k S/S_i  (CD = CD0 + CDa a + k CL^2 with CL' = CL S_i/S)

    Parameters
    ----------
    values : dict
        Derivatives by :class:`~flightdyn.aero.derivatives.StabilityDerivatives` name.
    controls : dict
        Control -> {CL, CD, CY, Cl, Cm, Cn}.
    own, common : tuple of 3 float
        (S, b, c) of the configuration and of the common reference.

    Returns
    -------
    values, controls : dict
        On the common reference.

    Examples
    --------
    >>> from flightdyn.morphing import rescale
    >>> vals, ctrl = rescale({"CLa": 4.0, "Cmq": -10.0, "k": 0.05}, {"elevator": {"Cm": -1.0}},
    ...                      (0.5, 2.0, 0.25), (1.0, 4.0, 0.5))
    >>> vals, ctrl
    ({'CLa': 2.0, 'Cmq': -1.25, 'k': 0.1}, {'elevator': {'Cm': -0.25}})
    """
    f = scale_factors(own, common)
    out = {}
    for name, val in values.items():
        if name == "k":
            out[name] = val / f["area"]
        elif name == "CD0" or name == "CDa":
            out[name] = val * f["area"]
        else:
            try:
                c, x = _split(name)
            except KeyError:
                out[name] = val
                continue
            out[name] = val * f["coef"][c] * f["rate"][x]
    ctrl = {n: {c: v * f["coef"][c] for c, v in d.items()} for n, d in controls.items()}
    return out, ctrl


# ----------------------------------------------------------------------------- fuselage
def apparent_mass_factors(fineness: float) -> tuple[float, float]:
    """Lamb's apparent-mass coefficients (k1, k2) of a prolate spheroid of fineness ratio
    ``fineness`` = length / diameter > 1, for motion along and across its axis (Lamb,
    *Hydrodynamics*, 6th ed., 1932, sec. 373; the factors of Munk, "The aerodynamic forces on
    airship hulls", NACA Report 184, 1924).  With e = sqrt(1 - 1/f^2) the eccentricity and
    L = ln((1 + e)/(1 - e)):

        alpha0 = 2 (1 - e^2)/e^3 (L/2 - e),   beta0 = 1/e^2 - (1 - e^2)/(2 e^3) L,
        k1 = alpha0/(2 - alpha0),              k2 = beta0/(2 - beta0).

    k2 - k1 tends to 1 for a slender body (0.915 at fineness 8).

    Parameters
    ----------
    fineness : float
        Length over diameter, above 1.

    Returns
    -------
    k1, k2 : float

    Raises
    ------
    flightdyn.errors.InputError
        For a fineness ratio that is not a finite number above 1.

    Examples
    --------
    >>> from flightdyn.morphing.aero import apparent_mass_factors
    >>> k1, k2 = apparent_mass_factors(8.0)
    >>> round(k2 - k1, 3)
    0.915
    """
    f = float(fineness)
    if not (math.isfinite(f) and f > 1.0):
        raise InputError(field="fuselage fineness ratio (length/width)", value=f, expected="a finite number above 1")
    e = math.sqrt(1.0 - 1.0 / f**2)
    L = math.log((1.0 + e) / (1.0 - e))
    a0 = 2.0 * (1.0 - e * e) / e**3 * (0.5 * L - e)
    b0 = 1.0 / e**2 - (1.0 - e * e) / (2.0 * e**3) * L
    return a0 / (2.0 - a0), b0 / (2.0 - b0)


@dataclass(frozen=True)
class FuselageTerms:
    """The fuselage's share of the derivatives, per radian on the common reference
    (:func:`fuselage_terms`).  ``CYb`` and ``Cnb`` are added to every configuration;
    ``Cma`` (Munk's destabilising pitching moment of the same body) is reported and NOT added
    (docs/morphing.md: the thesis leaves the fuselage out of its AVL models, and the horizontal
    tail of this reconstruction is sized against the thesis's Cma maps on that basis).

    Parameters
    ----------
    length, diameter : float
        Of the spheroid [m] (the vehicle's fuselage length and width).
    fineness : float
        Length / diameter.
    k1, k2 : float
        Lamb's apparent-mass coefficients.
    K : float
        k2 - k1.
    volume : float
        The whole spheroid [m^3].
    x0 : float
        Where the flow stops being potential, from the nose [m].
    S0 : float
        The cross-section there [m^2].
    volume_x0 : float
        The volume ahead of x0 [m^3].
    x_ref : float
        The moment reference (the fixed cg), from the nose [m].
    CYb, Cnb, Cma : float
        Per radian, on the common reference.
    """

    length: float  # m
    diameter: float  # m (the vehicle's fuselage width)
    fineness: float  # length / diameter
    k1: float
    k2: float
    K: float  # k2 - k1
    volume: float  # m^3, the whole spheroid
    x0: float  # m from the nose, where the flow stops being potential
    S0: float  # m^2, the cross-section there
    volume_x0: float  # m^3, the volume ahead of x0
    x_ref: float  # m from the nose, the moment reference (the fixed cg)
    CYb: float
    Cnb: float
    Cma: float

    def lateral(self) -> dict:
        """The terms added to a configuration's derivatives."""
        return {"CYb": self.CYb, "Cnb": self.Cnb}


def fuselage_terms(v: Vehicle | None = None, reference: Reference | None = None) -> FuselageTerms:
    """Slender-body side force and yawing moment of the fuselage in sideslip, the same for
    every configuration (the pod does not move with the wings).

    The pod is taken as a prolate spheroid of the vehicle's length l and width d (the file
    gives no height or shape; the spheroid has closed forms for its volume and apparent mass),
    cross-section S(x) = S_max (1 - (2x/l - 1)^2) from the nose.  Munk's slender-body theory
    ("The aerodynamic forces on airship hulls", NACA Report 184, 1924), corrected for the
    apparent mass by K = k2 - k1 (:func:`apparent_mass_factors`), gives a side force per
    length dY/dx = -2 K qbar beta dS/dx: on a closed body the forces cancel and leave Munk's
    destabilising couple, 2 K qbar Vol beta.  The real flow separates over the closing rear of
    the body, so the potential load stops at x0, the method of the USAF Stability and Control
    DATCOM (Finck, 1978; sec. 4.2.1.1 for the body's normal force, 4.2.2.1 for its moment; the
    same in Roskam, *Airplane Design*, Part VI, sec. 10.2.4.1): x0/l = 0.378 + 0.527 x1/l,
    x1 the station where dS/dx is most negative (the tail for a spheroid: x0 = 0.905 l).  The
    wing-body interference factor DATCOM applies to the side force (sec. 5.2.1.1) is left out:
    the body alone.  Then
    per radian, on the common reference S, b (moment reference at the fixed cg, x_m from the
    nose):

        CYb = -2 K S(x0)/S
        Cnb = -2 K / (S b) * integral_0^x0 dS/dx (x_m - x) dx
            = -2 K [Vol(0..x0) - S(x0) (x0 - x_m)] / (S b)

    which is the volume form -2 K Vol/(S b) when x0 = l (a closed body without separation).
    ``Cma`` is the same moment in pitch, +2 K [Vol(0..x0) - S(x0) (x0 - x_m)]/(S c), reported
    only (:class:`FuselageTerms`).

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    reference : flightdyn.aero.base.Reference, optional
        :func:`common_reference` by default.

    Returns
    -------
    FuselageTerms

    Examples
    --------
    >>> from flightdyn.morphing.aero import fuselage_terms
    >>> f = fuselage_terms()
    >>> round(f.CYb, 3), round(f.Cnb, 3)                  # docs/morphing.md: -0.019, -0.017
    (-0.019, -0.017)
    """
    from .mass import reference_cg

    v = v or _bundled()
    ref = reference or common_reference(v)
    F = v.fuselage
    l, d = float(F.length), float(F.width)
    f = l / d
    k1, k2 = apparent_mass_factors(f)
    K = k2 - k1
    smax = math.pi * d * d / 4.0
    vol = math.pi / 6.0 * l * d * d
    x1 = l  # dS/dx = -4 S_max (2x/l - 1)/l is most negative at the tail
    x0 = l * (0.378 + 0.527 * x1 / l)
    xi0 = 2.0 * x0 / l - 1.0
    s0 = smax * (1.0 - xi0**2)
    vol0 = smax * l / 2.0 * ((xi0 - xi0**3 / 3.0) + 2.0 / 3.0)
    x_m = float(reference_cg(v, axes="avl")[0]) - float(F.x_nose)
    moment = vol0 - s0 * (x0 - x_m)  # integral_0^x0 dS/dx (x_m - x) dx
    return FuselageTerms(
        length=l,
        diameter=d,
        fineness=f,
        k1=k1,
        k2=k2,
        K=K,
        volume=vol,
        x0=x0,
        S0=s0,
        volume_x0=vol0,
        x_ref=x_m,
        CYb=-2.0 * K * s0 / ref.area,
        Cnb=-2.0 * K * moment / (ref.area * ref.span),
        Cma=2.0 * K * moment / (ref.area * ref.chord),
    )


# ----------------------------------------------------------------------------- one configuration
_FIELDS = tuple(n for n in DERIVATIVE_NAMES)


def lattice_derivatives(geom, alpha0: float = 0.0) -> tuple[dict, dict]:
    """The derivatives of a lattice in its own reference.

    AVL's stability matrix at ``alpha0`` and the Trefftz-plane polar fitted through alpha0
    and alpha0 +/- 2 deg.

    Parameters
    ----------
    geom : flightdyn.aero.vlm.Geometry
    alpha0 : float, optional
        [rad].

    Returns
    -------
    values : dict
        Derivatives by :class:`~flightdyn.aero.derivatives.StabilityDerivatives` name
        (``CD0`` is the induced part at zero angle of attack).
    controls : dict
        Control -> {CL, CD, CY, Cl, Cm, Cn} per radian.
    """
    from ..aero.vlm import VortexLattice, derivatives_from_vlm

    vl = VortexLattice(geom)
    res = vl.solve(alpha=alpha0)
    lo, hi = vl.solve(alpha=alpha0 - _POLAR_STEP), vl.solve(alpha=alpha0 + _POLAR_STEP)
    # Trefftz drag against alpha: CDi = A + B da + C da^2 about alpha0 (three points, exact)
    h = _POLAR_STEP
    y0, ym, yp = res.CDi_trefftz, lo.CDi_trefftz, hi.CDi_trefftz
    C2 = (yp - 2 * y0 + ym) / (2 * h * h)
    B = (yp - ym) / (2 * h)
    CLa = res.derivatives["CLa"]
    k = C2 / CLa**2
    sd = derivatives_from_vlm(res, cd0=0.0, k=k, control_map={n: n for n in CONTROLS})
    vals = {n: float(getattr(sd, n)) for n in _FIELDS}
    # CD = CD0 + CDa a + k CL^2, CL = CL0 + CLa a: match A + B (a - a0) + C2 (a - a0)^2
    CL_a0 = res.CL
    vals["CDa"] = B - 2 * k * CL_a0 * CLa
    vals["CD0"] = y0 - vals["CDa"] * alpha0 - k * CL_a0**2
    ctrl = {n: {c: float(v) for c, v in d.items()} for n, d in sd.controls.items()}
    return vals, ctrl


@dataclass(frozen=True)
class NodeData:
    """The derivative set of one configuration, referred to the common reference.

    Parameters
    ----------
    values : dict
        Derivatives by :class:`~flightdyn.aero.derivatives.StabilityDerivatives` name.
    controls : dict
        Control -> {CL, CD, CY, Cl, Cm, Cn}.
    CLmax : float, optional
        The maximum lift coefficient on the common reference.
    """

    values: dict
    controls: dict
    CLmax: float = float("inf")

    def derivatives(self) -> StabilityDerivatives:
        """The set as :class:`~flightdyn.aero.derivatives.StabilityDerivatives` (stability axes)."""
        return StabilityDerivatives(**self.values, controls=self.controls, axes="stability", CLmax=self.CLmax)


class _NodeModel(DerivativeModel):
    """A node's :class:`DerivativeModel` whose stall-blend centres, when known (a table read
    from the cache, a mirror image), are given instead of solved again."""

    def __init__(self, derivatives, reference, centres=None):
        self._centres = centres
        super().__init__(derivatives, reference)

    def _blend_centres(self):
        if self._centres is not None:
            return self._centres
        return super()._blend_centres()


def configuration_data(
    config,
    v: Vehicle | None = None,
    *,
    profile: ProfileDrag | None = None,
    alpha0: float = 0.0,
    reference: Reference | None = None,
    fuselage: bool = True,
) -> NodeData:
    """The derivatives of one configuration, referred to the common reference.

    The lattice's, with the profile drag, plus the fuselage's side force and yawing moment in
    sideslip (:func:`fuselage_terms`).

    Parameters
    ----------
    config : sequence of 4 float or mapping
        mu1..mu4 [rad].
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    profile : ProfileDrag, optional
        The profile drag; the default one by default.
    alpha0 : float, optional
        The lattice's angle of attack [rad].
    reference : flightdyn.aero.base.Reference, optional
        :func:`common_reference` by default.
    fuselage : bool, optional
        Add the fuselage's terms.

    Returns
    -------
    NodeData
    """
    from .lattice import lattice_geometry

    v = v or _bundled()
    profile = profile or ProfileDrag()
    ref = reference or common_reference(v)
    mu = parse_config(config, unit="rad", joint_range=v.joint_range, field="config")
    geom = lattice_geometry(mu, v)
    vals, ctrl = lattice_derivatives(geom, alpha0)
    vals, ctrl = rescale(vals, ctrl, (geom.sref, geom.bref, geom.cref), (ref.area, ref.span, ref.chord))
    vals["CD0"] += profile.cd0(geom.sref, ref.area)
    if fuselage:
        for n, x in fuselage_terms(v, ref).lateral().items():
            vals[n] += x
    return NodeData(vals, ctrl, profile.CLmax * geom.sref / ref.area)


def configuration_model(config, v: Vehicle | None = None, **kw) -> DerivativeModel:
    """The aerodynamic model of one configuration on the common reference.

    Parameters
    ----------
    config : sequence of 4 float or mapping
        mu1..mu4 [rad].
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    **kw
        As for :func:`configuration_data`.

    Returns
    -------
    flightdyn.aero.derivatives.DerivativeModel

    Examples
    --------
    >>> import math
    >>> from flightdyn.morphing import configuration_model
    >>> d = configuration_model([0.0, 0.0, math.radians(15), math.radians(15)]).d
    >>> round(d.CLa, 2), round(d.Cma, 2), d.Cl0 < 0       # docs/morphing.md: 4.42, -2.03; rolls left
    (4.42, -2.03, True)
    """
    v = v or _bundled()
    ref = kw.pop("reference", None) or common_reference(v)
    return _NodeModel(configuration_data(config, v, reference=ref, **kw).derivatives(), ref)


def mirror(node: NodeData) -> NodeData:
    """The derivatives of the mirror image (left and right exchanged, mu1 mu2 <-> mu3 mu4): a
    derivative of a lateral coefficient (CY, Cl, Cn) with respect to a longitudinal variable
    (1, alpha, q), or of a longitudinal one (CL, CD, Cm) with respect to a lateral variable
    (beta, p, r), changes sign; an antisymmetric control (aileron, rudder: the mirror of +delta
    is -delta) flips its longitudinal derivatives, a symmetric one (elevator) its lateral ones.

    Parameters
    ----------
    node : NodeData

    Returns
    -------
    NodeData

    Examples
    --------
    >>> from flightdyn.morphing.aero import NodeData, mirror
    >>> m = mirror(NodeData({"CLa": 4.4, "Cl0": -0.0056, "CLb": -0.062}, {"aileron": {"Cl": -0.2, "CL": 0.28}}))
    >>> m.values, m.controls
    ({'CLa': 4.4, 'Cl0': 0.0056, 'CLb': 0.062}, {'aileron': {'Cl': -0.2, 'CL': -0.28}})
    """
    vals = {}
    for n, x in node.values.items():
        if n == "k":
            vals[n] = x
            continue
        c, var = _split(n)
        flip = (c in _LATERAL_COEFFS) != (var in ("b", "p", "r"))
        vals[n] = -x if flip else x
    ctrl = {}
    for name, d in node.controls.items():
        anti = name in _ANTISYMMETRIC
        ctrl[name] = {c: (-x if ((c in _LATERAL_COEFFS) != anti) else x) for c, x in d.items()}
    return NodeData(vals, ctrl, node.CLmax)


# ----------------------------------------------------------------------------- tables
def _source_hash() -> str:
    here = Path(__file__).parent
    aero = here.parent / "aero"
    h = hashlib.sha1()
    vlm = aero / "vlm"
    for p in (
        here / "aero.py",
        here / "lattice.py",
        here / "planform.py",
        here / "vehicle.py",
        vlm / "solver.py",
        vlm / "kernel.py",
        vlm / "geometry.py",
        vlm / "panelling.py",
        vlm / "model.py",
        aero / "derivatives.py",
    ):
        try:
            h.update(p.read_bytes())
        except OSError:
            pass
    return h.hexdigest()


#: bumped when the content of a table changes (2: the fuselage's CYb and Cnb added)
_TABLE_VERSION = 2


def cache_folder() -> Path:
    """The folder built tables are kept in.

    Returns
    -------
    pathlib.Path
        ``morphing`` in the package's user cache folder (``$FLIGHTDYN_CACHE_DIR``, else
        ``$XDG_CACHE_HOME/flightdyn`` or ``~/.cache/flightdyn``); a table is named by a hash
        of the vehicle, the grid, the drag model, the sources of the lattice code and a
        table version.
    """
    from ..engine import user_cache_root

    return user_cache_root() / "morphing"


def _key(v: Vehicle, names, grids, gains, profile: ProfileDrag, alpha0: float) -> str:
    design = {k: asdict(getattr(v, k)) for k in ("wing", "htail", "vtail", "fuselage", "mass")}
    text = repr(
        (
            _TABLE_VERSION,
            design,
            float(v.joint_range),
            tuple(names),
            [np.round(np.asarray(g, float), 12).tolist() for g in grids],
            None if gains is None else tuple(float(x) for x in gains),
            asdict(profile),
            float(alpha0),
            _source_hash(),
        )
    )
    return hashlib.sha1(text.encode()).hexdigest()[:20]


def _nodes(names, grids, to_mu, v, profile, alpha0, reference, progress=None) -> list[NodeData]:
    """Solve every node (a configuration and its mirror image once)."""
    shape = tuple(len(g) for g in grids)
    done: dict[tuple, NodeData] = {}
    out = []
    n = int(np.prod(shape))
    for k, idx in enumerate(np.ndindex(*shape)):
        mu = tuple(float(x) for x in to_mu([grids[j][i] for j, i in enumerate(idx)]))
        key = tuple(round(m, 12) + 0.0 for m in mu)
        mkey = (key[2], key[3], key[0], key[1])
        if key in done:
            node = done[key]
        elif mkey in done:
            node = mirror(done[mkey])
            done[key] = node
        else:
            node = configuration_data(mu, v, profile=profile, alpha0=alpha0, reference=reference)
            done[key] = node
        out.append(node)
        if progress is not None:
            progress(k + 1, n)
    return out


def _pack(nodes: list[NodeData], centres) -> dict:
    V = np.array([[nd.values[f] for f in _FIELDS] + [nd.CLmax] for nd in nodes])
    C = np.array([[[nd.controls.get(c, {}).get(q, 0.0) for q in _COEFFS] for c in CONTROLS] for nd in nodes])
    return {"values": V, "controls": C, "centres": np.asarray(centres, float).reshape(len(nodes), 2)}


def _unpack(z) -> tuple[list[NodeData], list]:
    V, C, K = z["values"], z["controls"], z["centres"]
    nodes = [
        NodeData(
            dict(zip(_FIELDS, map(float, row[:-1]))),
            {c: dict(zip(_COEFFS, map(float, C[k, j]))) for j, c in enumerate(CONTROLS)},
            float(row[-1]),
        )
        for k, row in enumerate(V)
    ]
    return nodes, [tuple(map(float, c)) for c in K]


def _models(nodes: list[NodeData], ref: Reference, centres=None) -> list[DerivativeModel]:
    """One model per node; a node whose lift curve (CL0, CLa, CLmax) equals one already made
    (its mirror image) takes that one's stall-blend centres."""
    seen: dict[tuple, tuple] = {}
    out = []
    for k, nd in enumerate(nodes):
        lift = (nd.values["CL0"], nd.values["CLa"], nd.CLmax)
        given = centres[k] if centres is not None else seen.get(lift)
        m = _NodeModel(nd.derivatives(), ref, given)
        seen.setdefault(lift, (m.a_stall_pos, m.a_stall_neg))
        out.append(m)
    return out


def _say(text: str) -> None:
    if getattr(sys.stderr, "isatty", lambda: False)():
        sys.stderr.write(text + "\n")
        sys.stderr.flush()


class MorphingTableModel(ConfigTableModel):
    """The morphing MAV's configuration table: a :class:`ConfigTableModel` that also knows
    the vehicle it was built for and how its variables drive the four joints.

    Parameters
    ----------
    names, grids, models, reference
        As :class:`~flightdyn.aero.config_table.ConfigTableModel`.
    vehicle : Vehicle
        The vehicle whose lattice the nodes were solved on.
    family_gains : tuple of four floats or None
        mu_i = gain_i d for a one-variable family table over ``d``; None for a table over the
        four angles mu1..mu4.
    build_seconds : float, optional
        Time spent solving the nodes, 0 when the table was read from the cache.
    """

    def __init__(
        self,
        names: Sequence[str],
        grids: Sequence[Sequence[float]],
        models,
        reference: Reference,
        *,
        vehicle: Vehicle,
        family_gains: tuple[float, float, float, float] | None,
        build_seconds: float = 0.0,
    ):
        super().__init__(names, grids, models, reference)
        self.vehicle = vehicle
        self.family_gains = family_gains
        self.build_seconds = float(build_seconds)

    @property
    def config_names(self) -> tuple[str, ...]:
        """The configuration variables of the table (``names``)."""
        return self.names


def tabulate(
    names: Sequence[str],
    grids: Sequence[Sequence[float]],
    gains=None,
    v: Vehicle | None = None,
    *,
    profile: ProfileDrag | None = None,
    alpha0: float = 0.0,
    cache: bool = True,
):
    """A table of the configuration-space aerodynamics.

    A configuration and its mirror image are solved once.

    Parameters
    ----------
    names : sequence of str
        mu1..mu4 (``gains`` None), or the family variable (``('d',)``).
    grids : sequence of sequence of float
        The nodes of each variable [rad].
    gains : sequence of 4 float, optional
        mu = gains d for a family.
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    profile : ProfileDrag, optional
    alpha0 : float, optional
        The lattice's angle of attack [rad].
    cache : bool, optional
        Read and write the built table in :func:`cache_folder`.

    Returns
    -------
    MorphingTableModel
        Carrying ``config_names`` and ``family_gains`` for
        :func:`flightdyn.morphing.aircraft.config_for`, and ``build_seconds`` (0 when read
        from the cache).
    """
    v = v or _bundled()
    profile = profile or ProfileDrag()
    grids = tuple(np.asarray(g, dtype=float).ravel() for g in grids)
    names = tuple(names)
    if gains is None:
        if names != CONFIG_NAMES or len(grids) != 4:
            raise ValueError("without gains the table is over mu1..mu4")
        to_mu = lambda x: x
    else:
        gains = tuple(float(g) for g in gains)
        if len(names) != 1 or len(grids) != 1 or len(gains) != 4:
            raise ValueError("a family table is over one variable with four gains")
        to_mu = lambda x: [g * x[0] for g in gains]
    for n, g in zip(names, grids):
        if g.size < 1 or np.any(np.diff(g) <= 0) or not np.all(np.isfinite(g)):
            raise InputError(field=f"grid of {n}", value=g.tolist(), expected="finite, strictly increasing angles")
        for x in g:
            parse_config(
                to_mu([x] * len(names)) if gains is not None else [x] * 4,
                unit="rad",
                joint_range=v.joint_range,
                field=f"grid of {n}",
            )
    ref = common_reference(v)
    key = _key(v, names, grids, gains, profile, alpha0)
    path = cache_folder() / f"table-{key}.npz"
    n = int(np.prod([g.size for g in grids]))
    models = None
    seconds = 0.0
    if cache and path.exists():
        try:
            with np.load(path) as z:
                nodes, centres = _unpack(z)
            if len(nodes) == n:
                models = _models(nodes, ref, centres)
        except Exception:  # an unreadable or foreign file: build again (and replace it)
            models = None
    if models is None:
        if n > 40:
            _say(
                f"{v.name}: building the configuration table ({n} nodes over {', '.join(names)}, about "
                f"{0.03 * n:.0f} s; kept in {cache_folder()})"
            )
        t0 = time.perf_counter()
        nodes = _nodes(names, grids, to_mu, v, profile, alpha0, ref)
        models = _models(nodes, ref)
        seconds = time.perf_counter() - t0
        if cache:
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                tmp = path.with_name(path.stem + f".{os.getpid()}.tmp.npz")
                np.savez(tmp, **_pack(nodes, [(m.a_stall_pos, m.a_stall_neg) for m in models]))
                os.replace(tmp, path)
            except OSError:
                pass  # a read-only cache: build each time
    shape = tuple(g.size for g in grids)
    arr = np.empty(shape, dtype=object)
    arr.reshape(-1)[:] = models
    models = arr
    return MorphingTableModel(
        names,
        grids,
        models.tolist() if len(shape) > 1 else list(models),
        ref,
        vehicle=v,
        family_gains=gains,
        build_seconds=seconds,
    )


def grid(step: float, joint_range: float) -> np.ndarray:
    """The nodes of a table: angles from -joint_range to +joint_range at ``step``.

    Parameters
    ----------
    step : float
        [rad]; the range must be a whole number of steps.
    joint_range : float
        [rad].

    Returns
    -------
    ndarray

    Raises
    ------
    flightdyn.errors.InputError
        For a step that does not divide the range.

    Examples
    --------
    >>> import math
    >>> from flightdyn.morphing.aero import grid
    >>> [round(math.degrees(a)) for a in grid(math.radians(15), math.radians(30))]
    [-30, -15, 0, 15, 30]
    """
    n = joint_range / step
    if not (step > 0 and math.isfinite(n)) or abs(n - round(n)) > 1e-9 or round(n) < 1:
        raise InputError(
            field="table_step",
            value=f"{math.degrees(step):g} deg",
            expected=f"a step that divides the joint range {math.degrees(joint_range):g} deg "
            f"(15, 10, 7.5, 6, 5 deg ...)",
        )
    m = round(n)
    return np.linspace(-joint_range, joint_range, 2 * m + 1)


def table_model(step: float = math.radians(15.0), v: Vehicle | None = None, *, nodes=None, **kw):
    """The four-angle table: every mu_i on the same grid.

    Parameters
    ----------
    step : float, optional
        [rad], over the joint range (default 15 deg: 5^4 = 625 nodes, 325 lattice solves
        with the mirror images).
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    nodes : sequence of float, optional
        The nodes [rad] instead.
    **kw
        As for :func:`tabulate`.

    Returns
    -------
    MorphingTableModel
    """
    v = v or _bundled()
    g = np.asarray(nodes, float) if nodes is not None else grid(step, v.joint_range)
    return tabulate(CONFIG_NAMES, (g, g, g, g), None, v, **kw)


def family_model(
    family: str | Sequence[float] = "dive",
    step: float = math.radians(5.0),
    v: Vehicle | None = None,
    *,
    nodes=None,
    **kw,
):
    """A one-variable table over a family variable d, mu_i = gain_i d.

    Parameters
    ----------
    family : str or sequence of 4 float, optional
        A name of :data:`FAMILIES` or four gains.
    step : float, optional
        [rad]; d spans the range that keeps every joint within its limit.
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    nodes : sequence of float, optional
        The nodes of d [rad] instead.
    **kw
        As for :func:`tabulate`.

    Returns
    -------
    MorphingTableModel
    """
    v = v or _bundled()
    gains = family_gains(family)
    dmax = v.joint_range / max(abs(g) for g in gains)
    g = np.asarray(nodes, float) if nodes is not None else grid(step, dmax)
    return tabulate(("d",), (g,), gains, v, **kw)


def family_gains(family) -> tuple[float, float, float, float]:
    """The four gains of a family.

    Parameters
    ----------
    family : str or sequence of 4 float
        A name of :data:`FAMILIES` or four gains.

    Returns
    -------
    tuple of 4 float

    Raises
    ------
    flightdyn.errors.InputError
        For an unknown name, not four finite gains, or all zero.

    Examples
    --------
    >>> from flightdyn.morphing.aero import family_gains
    >>> family_gains("dive"), family_gains("turn")
    ((0.5, 1.0, 0.5, 1.0), (1.0, 1.0, -1.0, -1.0))
    """
    if isinstance(family, str):
        if family not in FAMILIES:
            raise InputError(field="family", value=family, expected=f"one of {', '.join(FAMILIES)} or four gains")
        return FAMILIES[family]
    try:
        gains = tuple(float(g) for g in family)
    except (TypeError, ValueError):
        raise InputError(field="family", value=family, expected="a family name or four gains") from None
    if len(gains) != 4 or not all(math.isfinite(g) for g in gains) or max(abs(g) for g in gains) == 0:
        raise InputError(field="family", value=family, expected="four finite gains, not all zero")
    return gains
