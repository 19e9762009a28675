"""The aircraft file's ``aerodynamics: {model: vlm, ...}``: a stability-derivative model
from one vortex-lattice solve at the linearisation point.

:func:`build` is the registered builder (the block's schema is
:class:`flightdyn.io.schema.vlm.VlmSpec`), :func:`derivatives_from_vlm` turns a lattice
solution into derivatives and :class:`VLMDerivativeModel` is the model it returns.  The block's keys, and why the lattice
is linearised once rather than solved at every call, are in ``docs/vlm.md`` ("In an
aircraft file").
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ...io.schema.vlm import VlmSpec
from ..derivatives import DerivativeModel, StabilityDerivatives
from ..registry import BuildContext, register_aero_model
from .avl import load_geometry


class VLMDerivativeModel(DerivativeModel):
    """The ``model: vlm`` aero model: the derivative model of one lattice solution, which it keeps.

    Parameters
    ----------
    derivatives : StabilityDerivatives
        The derivatives of the solution (:func:`derivatives_from_vlm`).
    reference : Reference
        Reference area, span, chord and moment point (the aircraft file's).
    vlm_result : VLMResult
        The lattice solution at the linearisation point, for inspection.
    """

    def __init__(self, derivatives: StabilityDerivatives, reference, vlm_result):
        super().__init__(derivatives, reference)
        self.vlm_result = vlm_result


def derivatives_from_vlm(
    result, cd0: float = 0.0, k: float | None = None, control_map: dict[str, str] | None = None, **options
) -> StabilityDerivatives:
    """Stability derivatives of a lattice solution, linear about its alpha and beta.

    CL0 = CL - CLa alpha0 (and likewise Cm0, CY0, Cl0, Cn0, with the cross-coupling terms of
    an asymmetric configuration), every rate and control derivative of the solution, in AVL's
    stability axes, per radian; CLad and Cmad stay zero (the lattice is quasi-steady).

    Parameters
    ----------
    result : VLMResult
        The solution (:meth:`VortexLattice.solve <flightdyn.aero.vlm.VortexLattice.solve>`).
    cd0 : float, optional
        Profile drag coefficient CD0.
    k : float or None, optional
        Induced-drag factor of CD = CD0 + k CL^2; None: CDi/CL^2 of the Trefftz plane,
        1/(pi e AR) (0 when |CL| < 1e-3).
    control_map : dict or None, optional
        Model control name -> lattice control name (``-name`` flips the sign); None: every
        lattice control under its own name.
    **options
        Further :class:`StabilityDerivatives` fields (``CLmax``, ...).

    Returns
    -------
    StabilityDerivatives
        With ``axes="stability"``.

    Examples
    --------
    >>> from flightdyn.aero.vlm import DEG, VortexLattice, load_geometry
    >>> res = VortexLattice(load_geometry("vlm-uav.avl")).solve(alpha=2 * DEG)
    >>> sd = derivatives_from_vlm(res, cd0=0.03)
    >>> sd.CLa == res.derivatives["CLa"], sorted(sd.controls)
    (True, ['aileron', 'elevator', 'rudder'])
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
    cross = {
        n: (float(d[n]) if abs(float(d[n])) > 1e-9 * scale else 0.0)
        for n in ("CLb", "CLp", "CLr", "CYa", "CYq", "Cla", "Clq", "Cmb", "Cmp", "Cmr", "Cna", "Cnq")
    }
    b0 = result.beta
    vals = dict(
        CL0=result.CL - d["CLa"] * a0 - cross["CLb"] * b0,
        CLa=d["CLa"],
        CLq=d["CLq"],
        CD0=cd0,
        k=k,
        Cm0=result.Cm - d["Cma"] * a0 - cross["Cmb"] * b0,
        Cma=d["Cma"],
        Cmq=d["Cmq"],
        CY0=result.CY - d["CYb"] * b0 - cross["CYa"] * a0,
        CYb=d["CYb"],
        CYp=d["CYp"],
        CYr=d["CYr"],
        Cl0=result.Cl - d["Clb"] * b0 - cross["Cla"] * a0,
        Clb=d["Clb"],
        Clp=d["Clp"],
        Clr=d["Clr"],
        Cn0=result.Cn - d["Cnb"] * b0 - cross["Cna"] * a0,
        Cnb=d["Cnb"],
        Cnp=d["Cnp"],
        Cnr=d["Cnr"],
        **cross,
    )
    return StabilityDerivatives(**vals, controls=controls, axes="stability", **options)


def _scaled(geom, unit: float):
    """Geometry with lengths multiplied by ``unit`` (AVL Lunit -> metres)."""
    if unit == 1.0:
        return geom
    surfaces = []
    for s in geom.surfaces:
        secs = tuple(
            replace(sec, leading_edge=tuple(v * unit for v in sec.leading_edge), chord=sec.chord * unit)
            for sec in s.sections
        )
        surfaces.append(replace(s, sections=secs, y_duplicate=None if s.y_duplicate is None else s.y_duplicate * unit))
    return replace(
        geom,
        surfaces=tuple(surfaces),
        sref=geom.sref * unit**2,
        cref=geom.cref * unit,
        bref=geom.bref * unit,
        xyz_ref=tuple(v * unit for v in geom.xyz_ref),
        zsym=geom.zsym * unit,
    )


@register_aero_model("vlm", schema=VlmSpec)
def build(spec: VlmSpec, ctx: BuildContext) -> VLMDerivativeModel:
    """Build the aero model of an aircraft file's ``aerodynamics: {model: vlm, ...}`` block.

    The geometry is scaled to metres, placed with the body origin at ``origin`` and given
    the aircraft's reference (area, span, chord, moment point: the engine makes every
    coefficient dimensionless with it), then solved once at ``alpha``, ``beta`` and ``mach``.

    Parameters
    ----------
    spec : VlmSpec
        The block, validated (:mod:`flightdyn.io.schema.vlm`; keys in ``docs/vlm.md``).
    ctx : BuildContext
        The aircraft file's name, folder and reference.

    Returns
    -------
    VLMDerivativeModel
        The derivative model of that solution; profile drag from ``CD0`` or the parabolic
        fit CD = CD0 + k_p CL^2 of ``polar`` (k_p added to the induced k).

    Raises
    ------
    InputError
        What needs the geometry: a Mach number outside 0 <= M < 1 (the geometry's own), or
        a control map naming a control the lattice does not have.
    """
    from .solver import VortexLattice

    geom = _scaled(load_geometry(spec.geometry), spec.length_unit)
    # the engine dimensionalises with the aircraft file's reference (area, span, chord,
    # moment point), so the lattice is solved with exactly those values
    R = ctx.reference
    o = spec.origin
    pt = (o[0] - R.point[0], o[1] + R.point[1], o[2] - R.point[2])
    geom = replace(geom, sref=R.area, bref=R.span, cref=R.chord, xyz_ref=pt)
    mach = spec.mach if spec.mach is not None else geom.mach
    if not 0.0 <= mach < 1.0:
        raise ctx.error("mach", mach, "0 <= Mach < 1")
    cd0, k_extra = spec.CD0, 0.0
    if spec.polar is not None:
        CL, CD = spec.polar
        # least-squares CD = CD0 + k_p CL^2 (parabolic profile polar)
        A = np.stack([np.ones_like(CL), CL**2], axis=1)
        (cd0, k_extra), *_ = np.linalg.lstsq(A, CD, rcond=None)
        cd0, k_extra = float(cd0), float(max(k_extra, 0.0))
    vl = VortexLattice(geom, mach=mach)
    cmap = spec.controls
    if cmap is not None:
        for name, src in cmap.items():
            if not isinstance(src, str) or src.lstrip("-") not in vl.lattice.control_names:
                raise ctx.error(f"controls.{name}", src, f"one of the AVL controls {list(vl.lattice.control_names)}")
    res = vl.solve(alpha=spec.alpha, beta=spec.beta)
    options = {} if spec.CLmax is None else {"CLmax": spec.CLmax}
    sd = derivatives_from_vlm(res, cd0=cd0, k=spec.k, control_map=cmap, **options)
    if k_extra:
        sd = replace(sd, k=sd.k + k_extra)
    return VLMDerivativeModel(sd, R, vlm_result=res)
