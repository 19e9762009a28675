"""``aerodynamics: {model: vlm, ...}``: stability derivatives from the vortex lattice.

Usage (aircraft YAML)::

    aerodynamics:
      model: vlm
      geometry: plane.avl        # AVL file or YAML geometry, relative to the aircraft file
      CD0: 0.025                 # profile drag (or `polar: {CL: [...], CD: [...]}`)
      k: 0.045                   # optional; default 1/(pi e AR) from the VLM's Trefftz plane
      alpha: 2 deg               # linearisation point (default 0)
      mach: 0.1                  # default: the AVL header's Mach
      length_unit: 1 in          # unit of the AVL lengths (default 1 m)
      controls: {elevator: elevator, aileron: aileron, rudder: -rudder}   # optional map
      CLmax: 1.4                 # optional, passed to the derivative model (stall)

What it builds, and why
-----------------------
A :class:`~flightdyn.aero.derivatives.DerivativeModel` whose derivatives come from one
VLM solve at the linearisation point (CL0 = CL - CLa alpha0, Cm0 likewise; CLa, CLq, Cma,
Cmq, CYb, CYp, CYr, Clb, Clp, Clr, Cnb, Cnp, Cnr and every control, in AVL's stability
axes and per radian; CLad and Cmad stay zero, the lattice being quasi-steady like AVL).  It does not re-run the lattice at every call: the VLM is linear in
the flow angles and rates to within the small Kutta-Joukowski nonlinearity, the
derivative model is vectorised over any batch of states (simulations of thousands of
aircraft, trim and linearisation by finite differences), and this is exactly how Grant's thesis
uses AVL (perturbation models at each configuration).  Profile drag comes from ``CD0`` or a
parabolic fit of ``polar`` (CD = CD0 + k_p CL^2 is added to the induced k).

Axes and reference: the AVL file's x aft / z up become body x forward / z down; the
aircraft's body origin is the AVL origin unless ``origin: [x, y, z]`` (AVL coordinates,
after ``length_unit``) is given.  The aircraft file's ``reference`` (area, span, chord,
moment point) replaces the AVL header's Sref, Bref, Cref and XYZref, because the engine
dimensionalises every coefficient with it; the lattice is solved with those values.  A control name prefixed by ``-`` in ``controls`` flips its sign (AVL's
positive rudder with a hinge along +z is trailing edge right; flightdyn's is left).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .avl import load_geometry
from ..derivatives import DerivativeModel, StabilityDerivatives
from ..registry import BuildContext, register_aero_model

_KEYS = {"geometry", "CD0", "k", "polar", "alpha", "beta", "mach", "length_unit", "controls", "CLmax",
         "origin"}


def derivatives_from_vlm(result, cd0: float = 0.0, k: float | None = None,
                         control_map: dict[str, str] | None = None, **options) -> StabilityDerivatives:
    """Turn a :class:`~flightdyn.aero.vlm.VLMResult` into :class:`StabilityDerivatives`.

    ``control_map`` maps model control names to VLM control names (``-name`` flips sign).
    """
    d = result.derivatives
    a0 = result.alpha
    if k is None:
        # induced drag factor from the Trefftz plane: k = CDi / CL^2 = 1/(pi e AR)
        k = result.CDi_trefftz / result.CL_trefftz**2 if abs(result.CL_trefftz) > 1e-3 else 0.0
    cmap = control_map or {n: n for n in result.controls}
    controls = {}
    for name, src in cmap.items():
        sign = -1.0 if src.startswith("-") else 1.0
        c = result.controls[src.lstrip("-")]
        controls[name] = {coef: sign * c[coef] for coef in ("CL", "CD", "CY", "Cl", "Cm", "Cn")}
    # the cross-coupling derivatives of an asymmetric configuration; a symmetric lattice gives
    # them as round-off, which is set to zero (relative to the largest derivative of the set)
    scale = max(abs(float(v)) for v in d.values())
    cross = {n: (float(d[n]) if abs(float(d[n])) > 1e-9 * scale else 0.0)
             for n in ("CLb", "CLp", "CLr", "CYa", "CYq", "Cla", "Clq", "Cmb", "Cmp", "Cmr", "Cna", "Cnq")}
    b0 = result.beta
    vals = dict(
        CL0=result.CL - d["CLa"] * a0 - cross["CLb"] * b0, CLa=d["CLa"], CLq=d["CLq"],
        CD0=cd0, k=k,
        Cm0=result.Cm - d["Cma"] * a0 - cross["Cmb"] * b0, Cma=d["Cma"], Cmq=d["Cmq"],
        CY0=result.CY - d["CYb"] * b0 - cross["CYa"] * a0, CYb=d["CYb"], CYp=d["CYp"], CYr=d["CYr"],
        Cl0=result.Cl - d["Clb"] * b0 - cross["Cla"] * a0, Clb=d["Clb"], Clp=d["Clp"], Clr=d["Clr"],
        Cn0=result.Cn - d["Cnb"] * b0 - cross["Cna"] * a0, Cnb=d["Cnb"], Cnp=d["Cnp"], Cnr=d["Cnr"],
        **cross,
    )
    return StabilityDerivatives(**vals, controls=controls, axes="stability", **options)


def _scaled(geom, unit: float):
    """Geometry with lengths multiplied by ``unit`` (AVL Lunit -> metres)."""
    if unit == 1.0:
        return geom
    surfaces = []
    for s in geom.surfaces:
        secs = tuple(replace(sec, leading_edge=tuple(v * unit for v in sec.leading_edge), chord=sec.chord * unit)
                     for sec in s.sections)
        surfaces.append(replace(s, sections=secs, y_duplicate=None if s.y_duplicate is None else s.y_duplicate * unit))
    return replace(geom, surfaces=tuple(surfaces), sref=geom.sref * unit**2, cref=geom.cref * unit,
                   bref=geom.bref * unit, xyz_ref=tuple(v * unit for v in geom.xyz_ref), zsym=geom.zsym * unit)


@register_aero_model("vlm")
def build(data: dict, ctx: BuildContext) -> DerivativeModel:
    """Builder for the aircraft file's ``aerodynamics: {model: vlm, ...}`` block."""
    from .solver import VortexLattice
    for key in data:
        if key not in _KEYS:
            raise ctx.error(key, data[key], f"one of {sorted(_KEYS)}")
    if "geometry" not in data:
        raise ctx.error("geometry", None, "the AVL (.avl) or YAML geometry file of the lifting surfaces")
    path = ctx.path(data["geometry"], "geometry")
    geom = load_geometry(path)
    unit = ctx.quantity(data.get("length_unit", "1 m"), "length", "length_unit")
    geom = _scaled(geom, unit)
    origin = (0.0, 0.0, 0.0)
    if "origin" in data:
        v = data["origin"]
        if not isinstance(v, (list, tuple)) or len(v) != 3:
            raise ctx.error("origin", v, "three lengths [x, y, z] in AVL axes")
        origin = tuple(ctx.quantity(x, "length", "origin", default_unit="m") for x in v)
    # the engine dimensionalises with the aircraft file's reference (area, span, chord,
    # moment point), so the lattice is solved with exactly those values
    R = ctx.reference
    pt = (origin[0] - R.point[0], origin[1] + R.point[1], origin[2] - R.point[2])
    geom = replace(geom, sref=R.area, bref=R.span, cref=R.chord, xyz_ref=pt)
    alpha = ctx.quantity(data.get("alpha", 0.0), "angle", "alpha", default_unit="deg")
    beta = ctx.quantity(data.get("beta", 0.0), "angle", "beta", default_unit="deg")
    mach = ctx.quantity(data["mach"], "dimensionless", "mach") if "mach" in data else geom.mach
    if not 0.0 <= mach < 1.0:
        raise ctx.error("mach", mach, "0 <= Mach < 1")
    cd0 = ctx.quantity(data.get("CD0", 0.0), "dimensionless", "CD0")
    k_extra = 0.0
    if "polar" in data:
        pol = data["polar"]
        try:
            CL = np.asarray(pol["CL"], dtype=float)
            CD = np.asarray(pol["CD"], dtype=float)
        except (TypeError, KeyError, ValueError):
            raise ctx.error("polar", pol, "{CL: [...], CD: [...]} with at least 3 points") from None
        if CL.shape != CD.shape or CL.size < 3 or not (np.all(np.isfinite(CL)) and np.all(np.isfinite(CD))):
            raise ctx.error("polar", pol, "equal-length finite CL and CD lists with at least 3 points")
        # least-squares CD = CD0 + k_p CL^2 (parabolic profile polar)
        A = np.stack([np.ones_like(CL), CL**2], axis=1)
        (cd0, k_extra), *_ = np.linalg.lstsq(A, CD, rcond=None)
        cd0, k_extra = float(cd0), float(max(k_extra, 0.0))
    cmap = data.get("controls")
    vl = VortexLattice(geom, mach=mach)
    if cmap is not None:
        if not isinstance(cmap, dict):
            raise ctx.error("controls", cmap, "a mapping model-control-name: AVL-control-name (prefix - to flip)")
        for name, src in cmap.items():
            if not isinstance(src, str) or src.lstrip("-") not in vl.lattice.control_names:
                raise ctx.error(f"controls.{name}", src, f"one of the AVL controls {list(vl.lattice.control_names)}")
    res = vl.solve(alpha=alpha, beta=beta)
    k = ctx.quantity(data["k"], "dimensionless", "k") if "k" in data else None
    options = {}
    if "CLmax" in data:
        options["CLmax"] = ctx.quantity(data["CLmax"], "dimensionless", "CLmax")
    sd = derivatives_from_vlm(res, cd0=cd0, k=k, control_map=cmap, **options)
    if k_extra:
        sd = replace(sd, k=sd.k + k_extra)
    model = DerivativeModel(sd, R)
    model.vlm_result = res          # for inspection and tests
    return model
