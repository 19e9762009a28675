"""The vortex-lattice solver: :class:`VortexLattice` builds and LU-factors the influence
matrix of a geometry once, then solves any alpha, beta, rates and controls, AVL-style
(forces in stability axes, exact derivatives, Trefftz-plane drag, span loading).

The method and its sources (Katz & Plotkin, *Low-Speed Aerodynamics*; the AVL 3.36 primer)
are in ``docs/vlm.md`` ("Method", "AVL conventions").

Usage::

    from flightdyn.aero.vlm import DEG, VortexLattice, load_geometry
    vl = VortexLattice(load_geometry("vlm-uav.avl"))     # builds and LU-factors once
    res = vl.solve(alpha=5 * DEG)                         # forces, derivatives, span loading
    res.CL, res.CDi_trefftz, res.derivatives["Cma"], res.to_dict()
    vl.solve(alpha=2 * DEG)                               # re-solve: no new factorisation
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np
import scipy.linalg as sla

from ...errors import GeometryError, InputError
from .. import vlm as _package  # holds the USE_COMPILED switch users set
from . import kernel as _kernel
from .geometry import DEG, Geometry
from .panelling import Lattice, panel

_FOUR_PI = 4.0 * math.pi


# ----------------------------------------------------------------------------- influence
def _mirror(P: np.ndarray, axis: int, plane: float) -> np.ndarray:
    Q = np.array(P, dtype=float, copy=True)
    if axis in (1, 3):
        Q[..., 1] = -Q[..., 1]
    if axis in (2, 3):
        Q[..., 2] = 2.0 * plane - Q[..., 2]
    return Q


class _Sources:
    """Horseshoe sources prepared for the block kernel (PG-stretched coordinates).

    The semi-infinite legs start at lattice nodes shared by neighbouring strips, so the
    leg velocity is computed once per node and differenced per element (halves that work).
    """

    def __init__(self, A: np.ndarray, B: np.ndarray, beta: float, core: np.ndarray | None):
        sx = np.array([1.0 / beta, 1.0, 1.0])
        A = np.asarray(A, float) * sx
        B = np.asarray(B, float) * sx
        self.A, self.B = A, B
        self.L = B - A
        self.l2 = np.einsum("nk,nk->n", self.L, self.L)
        self.core = core  # per source element, or None
        nodes, inv = np.unique(np.concatenate([A, B]), axis=0, return_inverse=True)
        inv = inv.ravel()
        self.nodes = nodes
        self.iA, self.iB = inv[: len(A)], inv[len(A) :]


def _block(Pt: np.ndarray, src: _Sources, sign: float, out: tuple, core_mask: np.ndarray | None) -> None:
    """Add the velocities of unit horseshoes ``src`` at points ``Pt`` (stretched) to
    ``out`` = (vx, vy, vz), each (m, N).  Component-wise, small blocks stay in cache.

    Segment (Katz & Plotkin eq. 10.115): v = (r1 x r2) (|r1|+|r2|) / (|r1||r2|(|r1||r2|+r1.r2)) / 4pi;
    leg from node to +x: v = (x^ x r) / (|r| (|r| - r_x)) / 4pi.  With a core (AVL's
    finite core between components, radius rc): 1/h^2 -> 1/sqrt(h^4 + rc^4).
    """
    vx, vy, vz = out
    px, py, pz = Pt[:, 0:1], Pt[:, 1:2], Pt[:, 2:3]
    A, L = src.A, src.L
    r1x = px - A[:, 0]
    r1y = py - A[:, 1]
    r1z = pz - A[:, 2]
    r2x = r1x - L[:, 0]
    r2y = r1y - L[:, 1]
    r2z = r1z - L[:, 2]
    n1 = r1x * r1x
    n1 += r1y * r1y
    n1 += r1z * r1z
    np.sqrt(n1, out=n1)
    n2 = r2x * r2x
    n2 += r2y * r2y
    n2 += r2z * r2z
    np.sqrt(n2, out=n2)
    cx = r1y * r2z
    cx -= r1z * r2y
    cy = r1z * r2x
    cy -= r1x * r2z
    cz = r1x * r2y
    cz -= r1y * r2x
    rc2 = None
    if core_mask is not None:
        rc2 = np.where(core_mask, src.core[None, :] ** 2, 0.0)
    if rc2 is None:
        # in-place arithmetic: this is the hot loop of the pure-numpy path
        t = n1 * n2
        den = r1x * r2x
        den += r1y * r2y
        den += r1z * r2z
        den += t
        den *= t
        bad = den <= 1e-10 * t * t
        den[bad] = np.inf
        f = np.add(n1, n2, out=t)
        f /= den
    else:
        c2 = cx * cx + cy * cy + cz * cz
        with np.errstate(divide="ignore", invalid="ignore"):
            num = (L[:, 0] * r1x + L[:, 1] * r1y + L[:, 2] * r1z) / n1 - (
                L[:, 0] * r2x + L[:, 1] * r2y + L[:, 2] * r2z
            ) / n2
        den = np.sqrt(c2 * c2 + (src.l2 * rc2) ** 2)
        bad = (den <= 1e-24 * src.l2 * src.l2) | ~np.isfinite(num)
        den[bad] = np.inf
        num[bad] = 0.0
        f = num / den
    f *= sign / _FOUR_PI
    cx *= f
    vx += cx
    cy *= f
    vy += cy
    cz *= f
    vz += cz
    if rc2 is None:
        # legs, once per node, then B-leg minus A-leg per element
        Nd = src.nodes
        rx = px - Nd[:, 0]
        ry = py - Nd[:, 1]
        rz = pz - Nd[:, 2]
        n = rx * rx
        n += ry * ry
        n += rz * rz
        np.sqrt(n, out=n)
        den = n - rx
        den *= n
        bad = den <= 1e-10 * n * n
        den[bad] = np.inf
        g = np.divide(sign / _FOUR_PI, den, out=den)
        rz *= g  # -(y-velocity) per node
        ry *= g  # z-velocity per node
        vy -= rz[:, src.iB]
        vy += rz[:, src.iA]
        vz += ry[:, src.iB]
        vz -= ry[:, src.iA]
    else:
        for node, sg in ((src.B, sign), (src.A, -sign)):
            rx = px - node[:, 0]
            ry = py - node[:, 1]
            rz = pz - node[:, 2]
            n = np.sqrt(rx * rx + ry * ry + rz * rz)
            h2 = ry * ry + rz * rz
            den = np.sqrt(h2 * h2 + rc2 * rc2)
            bad = (den <= 1e-300) | (n <= 1e-300)
            den[bad] = np.inf
            n[bad] = 1.0
            g = sg / _FOUR_PI * (1.0 + rx / n) / den
            vy -= rz * g
            vz += ry * g


def _velocities(
    P: np.ndarray,
    sources: list,
    beta: float,
    comp_p: np.ndarray | None = None,
    comp_s: np.ndarray | None = None,
    block: int = 60_000,
):
    """(vx, vy, vz) arrays (M, N) at points P from the source sets (real + images)."""
    M = P.shape[0]
    N = sources[0][0].A.shape[0]
    vx = np.zeros((M, N))
    vy = np.zeros((M, N))
    vz = np.zeros((M, N))
    Pt = np.asarray(P, float) * np.array([1.0 / beta, 1.0, 1.0])
    if _kernel.AVAILABLE and _package.USE_COMPILED:
        cp = np.zeros(M, np.int64) if comp_p is None else np.asarray(comp_p, np.int64)
        cs = np.zeros(N, np.int64) if comp_s is None else np.asarray(comp_s, np.int64)
        for src, sign in sources:
            rc = np.zeros(0) if src.core is None else np.asarray(src.core, float)
            _kernel.velocities(Pt, src.A, src.B, float(sign), rc, cp, cs, vx, vy, vz)
        if beta != 1.0:
            vx /= beta
        return vx, vy, vz
    rows = max(1, block // max(N, 1))
    for lo in range(0, M, rows):
        hi = min(M, lo + rows)
        mask = None
        if comp_p is not None and sources[0][0].core is not None:
            mask = comp_p[lo:hi, None] != comp_s[None, :]
            if not mask.any():
                mask = None
        o = (vx[lo:hi], vy[lo:hi], vz[lo:hi])
        for src, sign in sources:
            _block(Pt[lo:hi], src, sign, o, mask)
    if beta != 1.0:
        vx /= beta  # u = (1/beta) d(phi)/d(x') (Prandtl-Glauert)
    return vx, vy, vz


def _source_sets(A, B, beta, images, core):
    sets = [(_Sources(A, B, beta, core), 1.0)]
    for axis, plane, sign in images:
        sets.append((_Sources(_mirror(A, axis, plane), _mirror(B, axis, plane), beta, core), sign))
    return sets


def horseshoe_velocity(
    P: np.ndarray,
    A: np.ndarray,
    B: np.ndarray,
    beta: float = 1.0,
    images: tuple = (),
    core: np.ndarray | None = None,
    comp_p: np.ndarray | None = None,
    comp_s: np.ndarray | None = None,
) -> np.ndarray:
    """Velocities of unit-strength horseshoe vortices (bound leg A -> B, legs to +x).

    Parameters
    ----------
    P : array_like
        (M, 3) points.
    A, B : array_like
        (N, 3) ends of the bound legs.
    beta : float, optional
        sqrt(1 - M^2), Prandtl-Glauert (1: incompressible).
    images : tuple, optional
        (axis, plane, sign) mirror copies (AVL iYsym/iZsym: axis 1 about y = 0, 2 about
        z = plane, 3 both).
    core : array_like or None, optional
        (N,) finite-core radii, applied where the point's component differs from the
        source's.
    comp_p, comp_s : array_like or None, optional
        (M,) and (N,) component indices of the points and the sources.

    Returns
    -------
    numpy.ndarray
        (M, N, 3): the velocity at point m of horseshoe n.  A point on a filament gets
        nothing from it.

    Examples
    --------
    >>> import numpy as np
    >>> v = horseshoe_velocity([[0.5, 0.5, 0.0]], [[0.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    >>> v.shape, bool(v[0, 0, 2] < 0)          # downwash behind a positive bound vortex
    ((1, 1, 3), True)
    """
    P = np.atleast_2d(np.asarray(P, float))
    if core is not None and (comp_p is None or comp_s is None):
        comp_p = np.zeros(P.shape[0], int)
        comp_s = np.ones(np.asarray(A).shape[0], int)
    vx, vy, vz = _velocities(P, _source_sets(A, B, beta, images, core), beta, comp_p, comp_s)
    return np.stack([vx, vy, vz], axis=-1)


# ----------------------------------------------------------------------------- results
@dataclass(frozen=True)
class SpanLoading:
    """The span loading of a solution, per strip: the surface name, centre y and z
    [length], chord, width, circulation Gamma (per unit V), section cl and c cl / Cref."""

    surface: tuple[str, ...]
    y: np.ndarray
    z: np.ndarray
    chord: np.ndarray
    width: np.ndarray
    gamma: np.ndarray
    cl: np.ndarray
    ccl_cref: np.ndarray

    def to_dict(self) -> dict:
        """The fields as a dict (arrays kept as arrays)."""
        return {
            "surface": list(self.surface),
            "y": self.y,
            "z": self.z,
            "chord": self.chord,
            "width": self.width,
            "gamma": self.gamma,
            "cl": self.cl,
            "ccl_cref": self.ccl_cref,
        }


@dataclass(frozen=True)
class VLMResult:
    """One operating point.  Coefficients AVL-style (stability axes; Cl, Cn = Cl', Cn').

    ``derivatives``: per radian and per p b/2V, q c/2V, r b/2V (stability axes), AVL names
    (CLa, CYb, Clp, Cmq, Cnr, ...); control derivatives ``CLd1``... per radian of the
    control variable and also by name in ``controls`` ({name: {CL, CD, CY, Cl, Cm, Cn}}).
    ``body`` holds body-axis coefficients (x fwd, y right, z down) and ``body_derivatives``
    their derivatives with respect to alpha, beta and body rates.
    """

    alpha: float
    beta: float
    mach: float
    CL: float
    CD: float
    CDi: float
    CDi_trefftz: float
    CL_trefftz: float
    CY_trefftz: float
    CY: float
    Cl: float
    Cm: float
    Cn: float
    e: float
    Xnp: float
    static_margin: float
    body: Mapping[str, float]
    derivatives: Mapping[str, float]
    controls: Mapping[str, Mapping[str, float]]
    body_derivatives: Mapping[str, float]
    span: SpanLoading
    gamma: np.ndarray = field(repr=False)

    def to_dict(self) -> dict:
        """JSON-ready dict with the keys of ``flightdyn vlm --json``."""
        return {
            "alpha_deg": self.alpha / DEG,
            "beta_deg": self.beta / DEG,
            "mach": self.mach,
            "CL": self.CL,
            "CD": self.CD,
            "CDi": self.CDi,
            "CDi_trefftz": self.CDi_trefftz,
            "CL_trefftz": self.CL_trefftz,
            "CY": self.CY,
            "Cl": self.Cl,
            "Cm": self.Cm,
            "Cn": self.Cn,
            "e": self.e,
            "Xnp": self.Xnp,
            "static_margin": self.static_margin,
            "body": dict(self.body),
            "derivatives": dict(self.derivatives),
            "controls": {k: dict(v) for k, v in self.controls.items()},
            "body_derivatives": dict(self.body_derivatives),
            "span": self.span.to_dict(),
        }


# ----------------------------------------------------------------------------- solver
class VortexLattice:
    """AVL-equivalent vortex lattice of a :class:`Geometry` at one Mach number.

    Building factors the influence matrix once (one LU for every right-hand side);
    :meth:`solve` is then cheap for any alpha, beta, rates and controls (a deflected
    setting needs one more multi-column back-substitution, cached per setting).

    Parameters
    ----------
    geometry : Geometry
        The configuration.
    mach : float or None, optional
        Mach number, 0 <= M < 1; None: the geometry's.
    lattice : Lattice or None, optional
        A lattice of ``geometry`` already made (None: :func:`panel` makes it).

    Raises
    ------
    InputError
        A Mach number outside 0 <= M < 1.
    GeometryError
        A NOWAKE surface, a geometry that cannot be panelled or a singular system.

    Examples
    --------
    >>> from flightdyn.aero.vlm import DEG, load_geometry
    >>> vl = VortexLattice(load_geometry("vlm-uav.avl"))
    >>> res = vl.solve(alpha=4 * DEG)
    >>> bool(res.CL > 0 and res.derivatives["Cma"] < 0)
    True
    """

    #: finite-core radius / strip width between different COMPONENTs (AVL's VRCOREW = 2;
    #: the AVL primer, rule 1 of "Vortex Lattice Spacing Distributions").  0 disables it.
    core_width = 2.0

    def __init__(self, geometry: Geometry, mach: float | None = None, lattice: Lattice | None = None):
        self.geometry = geometry
        self.mach = float(geometry.mach if mach is None else mach)
        if not 0.0 <= self.mach < 1.0:
            raise InputError(
                file=geometry.source or "argument",
                field="mach",
                value=self.mach,
                expected="0 <= Mach < 1 (Prandtl-Glauert)",
            )
        for srf in geometry.surfaces:
            if srf.nowake:
                raise GeometryError(
                    file=srf.where or geometry.source,
                    field=f"surface '{srf.name}'",
                    value="NOWAKE",
                    expected="surfaces that shed a wake (NOWAKE is not supported)",
                )
        self.lattice = lattice if lattice is not None else panel(geometry)
        self.beta_pg = math.sqrt(1.0 - self.mach**2)
        self.ref = np.asarray(geometry.xyz_ref, dtype=float)
        self._cache: dict[tuple, dict] = {}
        ys = int(np.sign(geometry.iysym))
        # iYsym = 1: AVL reports the whole symmetric configuration (longitudinal parts
        # doubled, lateral zero); iYsym = -1: AVL reports the real half as it is
        self._sym = (np.array([2.0, 0.0, 2.0]), np.array([0.0, 2.0, 0.0])) if ys > 0 else (np.ones(3), np.ones(3))
        self._threads = 1 if self.lattice.n <= self.single_thread_limit else None
        with _kernel.blas_threads(self._threads):
            self._influence()
            self._factor()
            self._Ec = self._unit_fields(self.lattice.rc)
            self._Eb = self._unit_fields(self.lattice.rv)
            self._system(())

    #: above this many vortices the bound-point velocity matrix (3 N^2 doubles) is not
    #: stored; its products are evaluated on the fly (compiled kernel) to bound memory
    store_limit = 3000
    #: up to this many vortices BLAS runs single-threaded during VLM work (faster, and
    #: robust on shared machines); larger problems use the library default
    single_thread_limit = 2500

    # -- influence matrices and the one factorisation
    def _influence(self) -> None:
        """AIC (control-point normal velocities) and, for moderate N, the bound-point
        velocity matrices Wx, Wy, Wz (used as W @ X with BLAS)."""
        L = self.lattice
        multi = len(np.unique(L.component)) > 1
        core = self.core_width * L.strip_width[L.strip] if (self.core_width > 0 and multi) else None
        self._sets = _source_sets(L.rv1, L.rv2, self.beta_pg, L.images, core)
        self._comp = L.component.astype(np.int64) if core is not None else np.zeros(L.n, np.int64)
        self.W = None
        if _kernel.AVAILABLE and _package.USE_COMPILED:
            sx = np.array([1.0 / self.beta_pg, 1.0, 1.0])
            self._Pt_rv = L.rv * sx
            aic = np.zeros((L.n, L.n))
            for src, sign in self._sets:
                rc = np.zeros(0) if src.core is None else src.core
                _kernel.normalwash(
                    L.rc * sx, L.normal, 1.0 / self.beta_pg, src.A, src.B, float(sign), rc, self._comp, self._comp, aic
                )
            self.aic = aic
            if L.n <= self.store_limit:
                self.W = _velocities(L.rv, self._sets, self.beta_pg, self._comp, self._comp)
            return
        comp = L.component if core is not None else None
        vx, vy, vz = _velocities(L.rc, self._sets, self.beta_pg, comp, comp)
        nx, ny, nz = (L.normal[:, k : k + 1] for k in range(3))
        vx *= nx
        vy *= ny
        vz *= nz
        vx += vy
        vx += vz
        self.aic = vx
        del vy, vz
        self.W = _velocities(L.rv, self._sets, self.beta_pg, comp, comp)

    def _apply_W(self, X: np.ndarray) -> np.ndarray:
        """Induced velocity (N, 3, K) at the bound points for circulation columns X (N, K)."""
        if self.W is not None:
            return np.stack([w @ X for w in self.W], axis=1)
        out = np.zeros((self.lattice.n, 3, X.shape[1]))
        X = np.ascontiguousarray(X)
        for src, sign in self._sets:
            rc = np.zeros(0) if src.core is None else src.core
            _kernel.apply(
                self._Pt_rv, 1.0 / self.beta_pg, src.A, src.B, float(sign), rc, self._comp, self._comp, X, out
            )
        return out

    def _unit_fields(self, pts: np.ndarray) -> np.ndarray:
        """(N, 3, 6) onset velocity per unit u = (Vx, Vy, Vz, Wx, Wy, Wz): V - W x (r - r_ref)."""
        L = self.lattice
        rel = pts - self.ref
        E = np.zeros((pts.shape[0], 3, 6))
        E[:, :, :3] = np.eye(3)
        for k in range(3):
            ek = np.zeros(3)
            ek[k] = 1.0
            E[:, :, 3 + k] = np.cross(rel, ek)  # -(e_k x r) = r x e_k
        E[~L.sees_freestream] = 0.0  # NOALBE surfaces see perturbations only
        return E

    def _system(self, deflection: tuple) -> dict:
        """Unit solutions for a control setting: G (N, 6) for the six onset components and
        Gd (N, 6, nc) for the control derivatives, with their bound-point velocities.

        AVL tilts only the normals that multiply the onset velocity; the induced part keeps
        the undeflected normals (linearised theory; AVL's own finite-difference control
        derivatives confirm it), so every setting reuses the one LU factorisation."""
        if deflection in self._cache:
            return self._cache[deflection]
        L = self.lattice
        nrm = self._normals(deflection)
        n = L.n
        ncon = len(L.control_names)
        rhs = [-np.einsum("nk,nkj->nj", nrm, self._Ec)]
        if ncon:
            dn = L.dcontrol[:, :, None] * np.cross(L.hinge, L.normal[:, None, :])  # (N, nc, 3)
            rhs.append(-np.einsum("nck,nkj->njc", dn, self._Ec).reshape(n, 6 * ncon))
        X = sla.lu_solve(self._lu, np.concatenate(rhs, axis=1), check_finite=False)
        HX = self._apply_W(X)
        G, H = X[:, :6], self._Eb + HX[:, :, :6]
        sysd = {
            "G": G,
            "H": H,
            "normal": nrm,
            "Gd": X[:, 6:].reshape(n, 6, ncon),
            "Hd": HX[:, :, 6:].reshape(n, 3, 6, ncon),
        }
        if len(self._cache) > 16:
            self._cache.clear()
        self._cache[deflection] = sysd
        return sysd

    def _factor(self) -> None:
        aic = self.aic
        if not np.all(np.isfinite(aic)):
            raise GeometryError(
                file=self.geometry.source or "geometry",
                field="lattice",
                value="non-finite influence",
                expected="a lattice without coincident vortices",
            )
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sla.LinAlgWarning)  # singularity is diagnosed below
            lu, piv = sla.lu_factor(aic, overwrite_a=True, check_finite=False)
        d = np.abs(np.diag(lu))
        if not np.all(np.isfinite(d)) or d.min() <= 1e-10 * max(d.max(), 1e-300):
            raise GeometryError(
                file=self.geometry.source or "geometry",
                field="lattice",
                value=f"singular influence matrix (pivot ratio {d.min() / max(d.max(), 1e-300):.1e})",
                expected="a geometry whose control points do not lie on other vortices "
                "(coincident surfaces or zero-size panels make the system singular)",
            )
        self._lu = (lu, piv)
        del self.aic

    def _normals(self, deflection: tuple) -> np.ndarray:
        """Tangency normals with controls deflected: AVL tilts them linearly,
        n + delta w (h x n), without renormalising (AVL primer, "Control deflections via
        normal-vector tilting"; matches AVL's deflected solutions to 1e-6)."""
        L = self.lattice
        nrm = L.normal.copy()
        for ic, delta in deflection:
            phi = L.dcontrol[:, ic] * delta
            if np.any(phi):
                nrm = nrm + phi[:, None] * np.cross(L.hinge[:, ic, :], L.normal)
        return nrm

    # -- operating point
    def solve(
        self,
        alpha: float = 0.0,
        beta: float = 0.0,
        p: float = 0.0,
        q: float = 0.0,
        r: float = 0.0,
        controls: Mapping[str, float] | None = None,
    ) -> VLMResult:
        """Solve one operating point.

        Parameters
        ----------
        alpha, beta : float, optional
            Angle of attack and sideslip [rad].
        p, q, r : float, optional
            Nondimensional stability-axis rates p'b/2V, qc/2V, r'b/2V (AVL's).
        controls : mapping or None, optional
            Control variable name -> deflection [rad] (for a control of AVL gain g the
            surface turns g times that angle, as in AVL with the variable in degrees).

        Returns
        -------
        VLMResult
            Coefficients, derivatives, control derivatives and span loading.

        Raises
        ------
        InputError
            A non-finite value or an unknown control.

        Warns
        -----
        UserWarning
            |alpha| or |beta| above 20 deg, or Mach above 0.7 (outside the lattice's
            attached, linear flow).
        """
        for nm, v in (("alpha", alpha), ("beta", beta), ("p", p), ("q", q), ("r", r)):
            if not math.isfinite(float(v)):
                raise InputError(file="argument", field=nm, value=v, expected="a finite number")
        # outside attached flow at small angles, or beyond Prandtl-Glauert: legal, but say so
        from ..checks import vlm_flow_warnings

        src = str(self.geometry.source or "the geometry").replace("\\", "/").rsplit("/", 1)[-1]
        for msg in vlm_flow_warnings(alpha, beta, self.mach, where=f"vortex lattice of {src}"):
            warnings.warn(msg, UserWarning, stacklevel=2)
        L, g = self.lattice, self.geometry
        deflection = []
        for name, val in (controls or {}).items():
            if name not in L.control_names:
                raise InputError(
                    file="argument", field="controls", value=name, expected=f"one of {list(L.control_names)}"
                )
            if not math.isfinite(float(val)):
                raise InputError(file="argument", field=f"controls.{name}", value=val, expected="a finite number")
            if val != 0.0:  # the lattice tilts by the control variable in AVL's units (deg)
                deflection.append((L.control_names.index(name), float(val) / DEG))
        with _kernel.blas_threads(self._threads):
            S = self._system(tuple(sorted(deflection)))
        ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
        bref, cref, sref = g.bref, g.cref, g.sref

        # body rates (standard axes) from stability-axis rates, then geometry axes
        def u_of(a, b_, ps, qs, rs):
            ca_, sa_ = math.cos(a), math.sin(a)
            pb = ps * ca_ - rs * sa_
            rb = ps * sa_ + rs * ca_
            U = np.array([math.cos(a) * math.cos(b_), -math.sin(b_), math.sin(a) * math.cos(b_)])
            W = np.array([-2 * pb / bref, 2 * qs / cref, -2 * rb / bref])
            return np.concatenate([U, W])

        u0 = u_of(alpha, beta, p, q, r)
        G, H = S["G"], S["H"]
        gam = G @ u0  # (N,)
        V = H @ u0  # (N, 3)
        lvec = L.rv2 - L.rv1
        w = L.loaded.astype(float)
        relv = L.rv - self.ref

        def totals(gm, Vv):
            f = 2.0 / sref * (gm * w)[:, None] * np.cross(Vv, lvec)
            F = f.sum(axis=0)
            M = np.cross(relv, f).sum(axis=0)
            return F, M

        F, M = totals(gam, V)
        # iYsym: forces act on the real half only; AVL reports the whole configuration
        # (primer: "Sref and Bref are assumed to correspond to the total geometry")
        sf, sm = self._sym
        F, M = F * sf, M * sm
        Fi = F.copy()
        # header CDp acts along the freestream at XYZref (AVL primer, header data); AVL
        # leaves it out of the derivatives, and so does this
        F = F + g.cdp * u0[:3]
        # derivatives w.r.t. the six velocity components: dF/du_k (bilinear force)
        Gk = G.T  # (6, N)
        Hk = np.moveaxis(H, 2, 0)  # (6, N, 3)
        fk = (
            2.0
            / sref
            * (w[None, :, None])
            * (Gk[:, :, None] * np.cross(V, lvec)[None] + gam[None, :, None] * np.cross(Hk, lvec[None]))
        )
        dF_du = fk.sum(axis=1) * sf  # (6, 3)
        dM_du = np.cross(relv[None], fk).sum(axis=1) * sm  # (6, 3)
        # control derivatives: d(normal)/d(delta) = w (h x n); RHS = -(onset velocity) . dn,
        # linear in u, so Gamma_d = sum_k u_k Gd_k from the precomputed unit solutions
        ncon = len(L.control_names)
        if ncon:
            Gd = np.einsum("njc,j->nc", S["Gd"], u0)
            Vd = np.einsum("nkjc,j->cnk", S["Hd"], u0)  # (nc, N, 3)
            fd = (
                2.0
                / sref
                * w[None, :, None]
                * (Gd.T[:, :, None] * np.cross(V, lvec)[None] + gam[None, :, None] * np.cross(Vd, lvec[None]))
            )
            dF_dd = fd.sum(axis=1) * sf
            dM_dd = np.cross(relv[None], fd).sum(axis=1) * sm
        # geometry -> standard body axes: x_b = -x_g, y_b = y_g, z_b = -z_g
        flip = np.array([-1.0, 1.0, -1.0])
        mscale = np.array([bref, cref, bref])

        def body_coeffs(Fg, Mg):
            Fb = Fg * flip
            Mb = Mg * flip / mscale
            return Fb, Mb

        def stab(Fb, Mb, a):
            c_, s_ = math.cos(a), math.sin(a)
            CX, CY, CZ = Fb
            Clb, Cmb, Cnb = Mb
            CL = CX * s_ - CZ * c_
            CD = -CX * c_ - CZ * s_
            return np.array([CL, CD, CY, Clb * c_ + Cnb * s_, Cmb, -Clb * s_ + Cnb * c_])

        Fb, Mb = body_coeffs(F, M)
        Fib, _ = body_coeffs(Fi, M)
        st = stab(Fb, Mb, alpha)  # CL CD CY Cl' Cm Cn'
        # du/d(state): alpha, beta, p', q, r' (stability rates held), body rates
        eps_names = ("a", "b", "p", "q", "r")
        du = np.zeros((5, 6))
        du[0, :3] = [-sa * cb, 0.0, ca * cb]
        # holding p', r' fixed while alpha changes rotates the body rates.  (AVL's printed
        # CLa etc. at nonzero p', r' differ from finite differences of AVL's own forces;
        # these values match those finite differences; at zero rates both agree.)
        du[0, 3:] = [-2 * (-p * sa - r * ca) / bref, 0.0, -2 * (p * ca - r * sa) / bref]
        du[1, :3] = [-ca * sb, -cb, -sa * sb]
        du[2, 3:] = [-2 * ca / bref, 0.0, -2 * sa / bref]
        du[3, 4] = 2 / cref
        du[4, 3:] = [2 * sa / bref, 0.0, -2 * ca / bref]
        dF = du @ dF_du  # (5, 3) geometry axes
        dM = du @ dM_du
        deriv: dict[str, float] = {}
        names = ("CL", "CD", "CY", "Cl", "Cm", "Cn")
        for i, en in enumerate(eps_names):
            Fbk, Mbk = body_coeffs(dF[i], dM[i])
            dst = stab(Fbk, Mbk, alpha)
            if en == "a":  # stability axes rotate with alpha (CDp excluded, as AVL)
                CX, CY_, CZ = Fib
                Clb_, _, Cnb_ = Mb
                dst = dst + np.array(
                    [CX * ca + CZ * sa, CX * sa - CZ * ca, 0.0, -Clb_ * sa + Cnb_ * ca, 0.0, -Clb_ * ca - Cnb_ * sa]
                )
            for nm, val in zip(names, dst):
                deriv[f"{nm}{en}"] = float(val)
        con: dict[str, dict[str, float]] = {}
        for ic, cname in enumerate(L.control_names):
            Fbk, Mbk = body_coeffs(dF_dd[ic], dM_dd[ic])
            dst = stab(Fbk, Mbk, alpha) / DEG  # per radian of control variable
            con[cname] = {nm: float(v) for nm, v in zip(names, dst)}
            for nm, v in zip(names, dst):
                deriv[f"{nm}d{ic + 1}"] = float(v)
        # body-axis derivatives w.r.t. alpha, beta and body rates p b/2V, q c/2V, r b/2V
        dub = np.zeros((5, 6))
        dub[0], dub[1] = du[0].copy(), du[1]
        dub[0, 3:] = 0.0
        dub[2, 3] = -2 / bref
        dub[3, 4] = 2 / cref
        dub[4, 5] = -2 / bref
        bder: dict[str, float] = {}
        for i, en in enumerate(eps_names):
            Fbk, Mbk = body_coeffs(dub[i] @ dF_du, dub[i] @ dM_du)
            for nm, val in zip(("CX", "CY", "CZ", "Cl", "Cm", "Cn"), np.concatenate([Fbk, Mbk])):
                bder[f"{nm}{en}"] = float(val)
        # Trefftz plane
        CLff, CYff, CDff, strip_gam = self._trefftz(gam, alpha)
        AR = bref**2 / sref
        e = (CLff**2 + CYff**2) / (math.pi * AR * CDff) if CDff > 1e-14 else float("nan")
        CLa = deriv["CLa"]
        Xnp = float(self.ref[0] - cref * deriv["Cma"] / CLa) if abs(CLa) > 1e-12 else float("nan")
        sm = (Xnp - self.ref[0]) / cref if math.isfinite(Xnp) else float("nan")
        span = SpanLoading(
            surface=tuple(L.surface_names[k] for k in L.strip_surface),
            y=L.strip_le[:, :, 1].mean(axis=1),
            z=L.strip_le[:, :, 2].mean(axis=1),
            chord=L.strip_chord,
            width=L.strip_width,
            gamma=strip_gam,
            cl=2.0 * strip_gam / L.strip_chord,
            ccl_cref=2.0 * strip_gam / cref,
        )
        CDi = float(stab(*body_coeffs(Fi, M), alpha)[1])
        # AVL adds CDp whole to the stability-axis CD (and its sideslip part to CY)
        return VLMResult(
            alpha=float(alpha),
            beta=float(beta),
            mach=self.mach,
            CL=float(st[0]),
            CD=CDi + g.cdp,
            CDi=CDi,
            CDi_trefftz=CDff,
            CL_trefftz=CLff,
            CY_trefftz=CYff,
            CY=float(st[2]),
            Cl=float(st[3]),
            Cm=float(st[4]),
            Cn=float(st[5]),
            e=float(e),
            Xnp=Xnp,
            static_margin=float(sm),
            body={
                "CX": float(Fb[0]),
                "CY": float(Fb[1]),
                "CZ": float(Fb[2]),
                "Cl": float(Mb[0]),
                "Cm": float(Mb[1]),
                "Cn": float(Mb[2]),
            },
            derivatives=deriv,
            controls=con,
            body_derivatives=bder,
            span=span,
            gamma=gam,
        )

    def _trefftz(self, gam: np.ndarray, alpha: float):
        """Far-field lift, side force and induced drag from the strip wakes (2-D vortices)."""
        L, g = self.lattice, self.geometry
        ns = L.strip_chord.shape[0]
        sg = np.bincount(L.strip, weights=gam, minlength=ns)
        A = L.strip_le[:, 0, 1:]  # (S, 2) y, z of edge 1
        B = L.strip_le[:, 1, 1:]
        mid = L.strip_cp[:, 1:]  # AVL's evaluation station (control-point y, z)
        ds = B - A
        srcs = [(A, B, 1.0)]
        for axis, plane, sign in L.images:
            Am = A.copy()
            Bm = B.copy()
            if axis in (1, 3):
                Am[:, 0] *= -1
                Bm[:, 0] *= -1
            if axis in (2, 3):
                Am[:, 1] = 2 * plane - Am[:, 1]
                Bm[:, 1] = 2 * plane - Bm[:, 1]
            srcs.append((Am, Bm, sign))
        vel = np.zeros((ns, 2))
        scomp = np.zeros(ns, dtype=L.component.dtype)
        scomp[L.strip] = L.component
        rc4 = None
        if self.core_width > 0 and len(np.unique(scomp)) > 1:
            rc = np.where(scomp[:, None] != scomp[None, :], self.core_width * L.strip_width[None, :], 0.0)
            rc4 = rc**4
        for Aa, Bb, sign in srcs:
            for pt, sgn in ((Bb, 1.0), (Aa, -1.0)):
                d = mid[:, None, :] - pt[None, :, :]
                r2 = np.einsum("mnk,mnk->mn", d, d)
                if rc4 is not None:
                    r2 = np.sqrt(r2 * r2 + rc4)
                f = np.where(r2 > 1e-24, sign * sgn * sg[None, :] / (2 * np.pi * np.where(r2 > 1e-24, r2, 1.0)), 0.0)
                vel[:, 0] += (-d[..., 1] * f).sum(axis=1)
                vel[:, 1] += (d[..., 0] * f).sum(axis=1)
        # normal of each wake strip n = x^ x t (t along ds)
        nrm = np.stack([-ds[:, 1], ds[:, 0]], axis=-1)  # times |ds|
        wn_ds = np.einsum("sk,sk->s", vel, nrm)
        loaded = np.bincount(L.strip, weights=L.loaded.astype(float), minlength=ns) > 0
        sref = g.sref
        ys = int(np.sign(g.iysym))
        fl, fy = (2.0, 0.0) if ys > 0 else (1.0, 1.0)
        CD = float(-(sg * wn_ds)[loaded].sum() / sref) * (2.0 if ys > 0 else 1.0)
        CL = float(2.0 / sref * (sg * ds[:, 0])[loaded].sum()) * fl
        CY = float(-2.0 / sref * (sg * ds[:, 1])[loaded].sum()) * fy
        return CL, CY, CD, sg
