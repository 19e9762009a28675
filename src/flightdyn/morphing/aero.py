"""Aerodynamics of the morphing MAV over its configuration space: the package's vortex
lattice at each sweep set, normalised to one common reference and tabulated for
:class:`flightdyn.aero.config_table.ConfigTableModel` (docs/morphing.md, "Aerodynamics").

The thesis this vehicle comes from (D. T. Grant, *Modeling and Dynamic Analysis of a
Multi-Joint Morphing Aircraft*, M.S. thesis, University of Florida, 2009) runs AVL at every
configuration and uses its perturbation (stability-derivative) model there (sec. 3.3).  Here:

* **Lattice.** :func:`flightdyn.morphing.lattice_geometry` at the configuration, solved by
  :class:`flightdyn.aero.vlm.VortexLattice` at ``alpha0`` (default 0, within a degree of the
  cruise trim) with its own reference area S_i, span b_i and chord c_i (Table 3-1's
  quantities) and the moment reference at the fixed cg.  The derivatives are AVL's full
  stability matrix, the cross-coupling ones of an asymmetric configuration included (CLb,
  Cmp, Clq, Cnq, ...; :func:`flightdyn.aero.vlm.derivatives_from_vlm`), with the static
  Cl0, Cn0, CY0 of the asymmetric wing.
* **One reference.** The engine dimensionalises every coefficient with the aircraft's one
  reference, and a table interpolates coefficients, so every node is rescaled to the unswept
  configuration's S, b, c (:func:`common_reference`).  A force F = qbar S_i C_i = qbar S C
  gives C = C_i S_i/S; a pitching moment C = C_i S_i c_i/(S c); rolling and yawing moments
  C = C_i S_i b_i/(S b).  A rate derivative also changes with the nondimensional rate it is
  taken by: q c_i/2V = (c_i/c) q c/2V, p b_i/2V = (b_i/b) p b/2V, so d C/d(q c/2V) gains
  c_i/c and d C/d(p b/2V), d C/d(r b/2V) gain b_i/b.  The polar's k (CD = ... + k CL^2)
  becomes k S/S_i.  :func:`rescale` writes this out; the tests compare it with a lattice
  solved with the common reference forced into the geometry.
* **Induced drag** from the Trefftz plane at alpha0 - 2 deg, alpha0, alpha0 + 2 deg, fitted as
  CDi = CDi0 + CDa alpha + k CL^2 (exact for the lattice's quadratic Trefftz drag): wing and
  tail together, so the tail's download is in it.
* **Profile drag** (:class:`ProfileDrag`): one coefficient on the configuration's own area,
  as an AVL file's CDp (so it falls as the wings sweep back and lose area, the thesis's
  reading of its drag curves, Fig. 3-29), 0.068: a thin cambered plate's few hundredths plus
  the pod, motor, boom and mechanism; the unswept airplane then trims on its 2 N at 22 m/s,
  the low end of the speeds of the thesis's Fig. 3-29.
* **Fuselage** (:func:`fuselage_terms`): not in the lattice (the thesis's advice for AVL,
  p. 51), but its slender-body side force and yawing moment in sideslip (Munk, NACA Report
  184, 1924, with the separation station of the USAF Stability and Control DATCOM, Finck,
  1978) are added to every configuration's CYb and Cnb; without them sideslip and rudder act
  at the same arm and the wings-level trims of asymmetric configurations are nearly
  singular.  Its pitching moment is reported, not added (the thesis's Cma is wing and tails).
* **Roll control**: the lattice's ``aileron`` on the outboard sections, a documented
  substitute (the airframe has none, thesis p. 47; its AVL trims use one, pp. 64, 79).
  Elevator and rudder as in :mod:`flightdyn.morphing.lattice`; all per radian, flightdyn's
  sign conventions (positive aileron rolls left, positive rudder yaws left).

Tables: :func:`table_model` over the four angles (a coarse grid: 13^4 nodes at 5 deg would
be 28,561 lattice solves), :func:`family_model` over one variable d driving the joints with
gains (:data:`FAMILIES`: the thesis's dive and turn families).  A configuration and its
mirror image (left and right exchanged) have the same symmetric derivatives and opposite
lateral ones, so only one of each pair is solved.  A built table is kept on disk in the
user cache folder (``$FLIGHTDYN_CACHE_DIR``, else ``$XDG_CACHE_HOME/flightdyn`` or
``~/.cache/flightdyn``, sub-folder ``morphing``) under a hash of the vehicle, the grid, the
drag model, the sources of the lattice code and a table version.

SI and radians throughout.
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
_ANTISYMMETRIC = ("aileron", "rudder")       # a mirror image of +delta is -delta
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
    """Profile (viscous) drag, added to the lattice's induced drag: CD0 = (CDp S_i + drag_area)
    / S on the common reference S, for a configuration of wing area S_i.

    ``CDp``: a coefficient on the configuration's own area, the way an AVL file carries it
    (AVL's CDp is referred to the file's Sref, which the thesis sets to each configuration's
    Table 3-1 area).  Drag then falls with the wing area as the wings sweep back, which is the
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
    m^2).  ``drag_area`` [m^2]: a part that does not scale with the wing (0 by default; move
    the airframe's share here for a drag that does not follow the area)."""

    CDp: float = 0.068
    drag_area: float = 0.0
    #: maximum lift coefficient of the wing on its own area (the stall of the derivative
    #: model; the lattice itself is linear): about 1 for thin cambered plates at these
    #: Reynolds numbers (Pelletier and Mueller 2000, above), an assumption.  Referred to the
    #: common reference it scales with the wing area, CLmax S_i/S.
    CLmax: float = 1.0

    def cd0(self, wing_area: float, sref: float) -> float:
        """CD0 referred to ``sref`` at a configuration whose wing area is ``wing_area``."""
        return (self.CDp * wing_area + self.drag_area) / sref


# ----------------------------------------------------------------------------- reference
def common_reference(v: Vehicle | None = None) -> Reference:
    """The one reference of the tabulated model: area, span and chord of the unswept
    configuration (Table 3-1's 0/0 row), moment point at the fixed cg (body axes, from the
    Table 3-8 origin, the mass model's origin)."""
    from .lattice import lattice_geometry
    from .mass import reference_cg
    v = v or _bundled()
    g = lattice_geometry(REFERENCE_CONFIG, v)
    return Reference(area=float(g.sref), span=float(g.bref), chord=float(g.cref),
                     point=tuple(float(c) for c in reference_cg(v, axes="body")))


def _split(name: str) -> tuple[str, str]:
    """'Clp' -> ('Cl', 'p'), 'CLad' -> ('CL', 'ad'), 'Cm0' -> ('Cm', '0')."""
    for c in _COEFFS:
        if name.startswith(c) and name[len(c):] in ("0", "a", "b", "p", "q", "r", "ad"):
            return c, name[len(c):]
    raise KeyError(name)


def scale_factors(own: tuple[float, float, float], common: tuple[float, float, float]) -> dict:
    """Factors that refer a coefficient from the reference ``own`` = (S_i, b_i, c_i) to
    ``common`` = (S, b, c): per coefficient (force S_i/S, pitching moment S_i c_i/(S c),
    rolling and yawing moment S_i b_i/(S b)) and per rate (q and alpha-dot: c_i/c; p, r:
    b_i/b)."""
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

    k2 - k1 tends to 1 for a slender body (0.915 at fineness 8)."""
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
    tail of this reconstruction is sized against the thesis's Cma maps on that basis)."""

    length: float          # m
    diameter: float        # m (the vehicle's fuselage width)
    fineness: float        # length / diameter
    k1: float
    k2: float
    K: float               # k2 - k1
    volume: float          # m^3, the whole spheroid
    x0: float              # m from the nose, where the flow stops being potential
    S0: float              # m^2, the cross-section there
    volume_x0: float       # m^3, the volume ahead of x0
    x_ref: float           # m from the nose, the moment reference (the fixed cg)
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
    only (:class:`FuselageTerms`)."""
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
    x1 = l                                     # dS/dx = -4 S_max (2x/l - 1)/l is most negative at the tail
    x0 = l * (0.378 + 0.527 * x1 / l)
    xi0 = 2.0 * x0 / l - 1.0
    s0 = smax * (1.0 - xi0**2)
    vol0 = smax * l / 2.0 * ((xi0 - xi0**3 / 3.0) + 2.0 / 3.0)
    x_m = float(reference_cg(v, axes="avl")[0]) - float(F.x_nose)
    moment = vol0 - s0 * (x0 - x_m)            # integral_0^x0 dS/dx (x_m - x) dx
    return FuselageTerms(length=l, diameter=d, fineness=f, k1=k1, k2=k2, K=K, volume=vol, x0=x0, S0=s0,
                         volume_x0=vol0, x_ref=x_m,
                         CYb=-2.0 * K * s0 / ref.area,
                         Cnb=-2.0 * K * moment / (ref.area * ref.span),
                         Cma=2.0 * K * moment / (ref.area * ref.chord))


# ----------------------------------------------------------------------------- one configuration
_FIELDS = tuple(n for n in DERIVATIVE_NAMES)


def lattice_derivatives(geom, alpha0: float = 0.0) -> tuple[dict, dict]:
    """Derivative values and control derivatives of the lattice ``geom`` in ITS reference:
    AVL's stability matrix at ``alpha0`` and the Trefftz-plane polar fitted through
    alpha0 and alpha0 +/- 2 deg (``CD0`` is the induced part at zero angle of attack)."""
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
    """The derivative set of one configuration, referred to the common reference."""

    values: dict
    controls: dict
    CLmax: float = float("inf")

    def derivatives(self) -> StabilityDerivatives:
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


def configuration_data(config, v: Vehicle | None = None, *, profile: ProfileDrag | None = None,
                       alpha0: float = 0.0, reference: Reference | None = None,
                       fuselage: bool = True) -> NodeData:
    """The derivatives at ``config`` (four angles [rad] or a mapping mu1..mu4), referred to the
    common reference (``reference``, default :func:`common_reference`): the lattice's, plus
    the fuselage's side force and yawing moment in sideslip (:func:`fuselage_terms`; leave
    them out with ``fuselage=False``)."""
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
    """The :class:`DerivativeModel` of one configuration on the common reference."""
    v = v or _bundled()
    ref = kw.pop("reference", None) or common_reference(v)
    return _NodeModel(configuration_data(config, v, reference=ref, **kw).derivatives(), ref)


def mirror(node: NodeData) -> NodeData:
    """The derivatives of the mirror image (left and right exchanged, mu1 mu2 <-> mu3 mu4): a
    derivative of a lateral coefficient (CY, Cl, Cn) with respect to a longitudinal variable
    (1, alpha, q), or of a longitudinal one (CL, CD, Cm) with respect to a lateral variable
    (beta, p, r), changes sign; an antisymmetric control (aileron, rudder: the mirror of +delta
    is -delta) flips its longitudinal derivatives, a symmetric one (elevator) its lateral ones."""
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
    for p in (here / "aero.py", here / "lattice.py", here / "planform.py", here / "vehicle.py",
              vlm / "solver.py", vlm / "kernel.py", vlm / "geometry.py", vlm / "panelling.py", vlm / "model.py",
              aero / "derivatives.py"):
        try:
            h.update(p.read_bytes())
        except OSError:
            pass
    return h.hexdigest()


#: bumped when the content of a table changes (2: the fuselage's CYb and Cnb added)
_TABLE_VERSION = 2


def cache_folder() -> Path:
    """The folder built tables are kept in (the package's user cache folder, ``morphing``)."""
    from ..engine import user_cache_root
    return user_cache_root() / "morphing"


def _key(v: Vehicle, names, grids, gains, profile: ProfileDrag, alpha0: float) -> str:
    design = {k: asdict(getattr(v, k)) for k in ("wing", "htail", "vtail", "fuselage", "mass")}
    text = repr((_TABLE_VERSION, design, float(v.joint_range), tuple(names), [np.round(np.asarray(g, float), 12).tolist() for g in grids],
                 None if gains is None else tuple(float(x) for x in gains), asdict(profile), float(alpha0),
                 _source_hash()))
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
    nodes = [NodeData(dict(zip(_FIELDS, map(float, row[:-1]))),
                      {c: dict(zip(_COEFFS, map(float, C[k, j]))) for j, c in enumerate(CONTROLS)}, float(row[-1]))
             for k, row in enumerate(V)]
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

    def __init__(self, names: Sequence[str], grids: Sequence[Sequence[float]], models, reference: Reference, *,
                 vehicle: Vehicle, family_gains: tuple[float, float, float, float] | None,
                 build_seconds: float = 0.0):
        super().__init__(names, grids, models, reference)
        self.vehicle = vehicle
        self.family_gains = family_gains
        self.build_seconds = float(build_seconds)

    @property
    def config_names(self) -> tuple[str, ...]:
        """The configuration variables of the table (``names``)."""
        return self.names


def tabulate(names: Sequence[str], grids: Sequence[Sequence[float]], gains=None, v: Vehicle | None = None, *,
             profile: ProfileDrag | None = None, alpha0: float = 0.0, cache: bool = True):
    """A :class:`MorphingTableModel` over ``names`` on ``grids`` [rad]: the four angles
    (``gains`` None, ``names`` = mu1..mu4) or one family variable (``gains``: mu = gains * d).
    ``cache``: read and write the built table in :func:`cache_folder`.  The model carries
    ``config_names`` and ``family_gains`` for :func:`flightdyn.morphing.aircraft.config_for`,
    and ``build_seconds`` (0 when read from the cache)."""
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
            parse_config(to_mu([x] * len(names)) if gains is not None else [x] * 4, unit="rad",
                         joint_range=v.joint_range, field=f"grid of {n}")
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
        except Exception:       # an unreadable or foreign file: build again (and replace it)
            models = None
    if models is None:
        if n > 40:
            _say(f"{v.name}: building the configuration table ({n} nodes over {', '.join(names)}, about "
                 f"{0.03 * n:.0f} s; kept in {cache_folder()})")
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
                pass            # a read-only cache: build each time
    shape = tuple(g.size for g in grids)
    arr = np.empty(shape, dtype=object)
    arr.reshape(-1)[:] = models
    models = arr
    return MorphingTableModel(names, grids, models.tolist() if len(shape) > 1 else list(models), ref,
                              vehicle=v, family_gains=gains, build_seconds=seconds)


def grid(step: float, joint_range: float) -> np.ndarray:
    """Angles from -joint_range to +joint_range [rad] at ``step`` [rad] (the range must be a
    whole number of steps)."""
    n = joint_range / step
    if not (step > 0 and math.isfinite(n)) or abs(n - round(n)) > 1e-9 or round(n) < 1:
        raise InputError(field="table_step", value=f"{math.degrees(step):g} deg",
                         expected=f"a step that divides the joint range {math.degrees(joint_range):g} deg "
                                  f"(15, 10, 7.5, 6, 5 deg ...)")
    m = round(n)
    return np.linspace(-joint_range, joint_range, 2 * m + 1)


def table_model(step: float = math.radians(15.0), v: Vehicle | None = None, *, nodes=None, **kw):
    """The four-angle table: every mu_i on the same grid, from -30 to +30 deg at ``step``
    (default 15 deg: 5^4 = 625 nodes, 325 lattice solves with the mirror images), or on
    ``nodes`` [rad] when given."""
    v = v or _bundled()
    g = np.asarray(nodes, float) if nodes is not None else grid(step, v.joint_range)
    return tabulate(CONFIG_NAMES, (g, g, g, g), None, v, **kw)


def family_model(family: str | Sequence[float] = "dive", step: float = math.radians(5.0), v: Vehicle | None = None,
                 *, nodes=None, **kw):
    """A one-variable table over ``d``: ``family`` is a name of :data:`FAMILIES` or four
    gains (mu_i = gain_i d); d spans the range that keeps every joint within its limit, at
    ``step`` (default 5 deg), or ``nodes`` [rad]."""
    v = v or _bundled()
    gains = family_gains(family)
    dmax = v.joint_range / max(abs(g) for g in gains)
    g = np.asarray(nodes, float) if nodes is not None else grid(step, dmax)
    return tabulate(("d",), (g,), gains, v, **kw)


def family_gains(family) -> tuple[float, float, float, float]:
    """The four gains of a family name or a sequence of four gains."""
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
