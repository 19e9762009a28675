"""Compiled influence kernel of the vortex lattice (numba, when installed), and the BLAS
thread control of small factorisations.

The equations are those of the numpy reference in :mod:`flightdyn.aero.vlm.solver`
(``docs/vlm.md``, "Method"), evaluated pair by pair.  ``AVAILABLE`` is False when numba is
missing or ``FLIGHTDYN_NO_NUMBA=1``; the solver then uses numpy.  Compiled code is cached
next to this file (numba ``cache=True``), so only the first use pays the compilation.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os


AVAILABLE = False
if os.environ.get("FLIGHTDYN_NO_NUMBA", "") not in ("1", "true", "yes"):
    try:
        import numba as _nb

        AVAILABLE = True
    except Exception:  # pragma: no cover - numba absent
        AVAILABLE = False

if AVAILABLE:

    @_nb.njit(inline="always", cache=True)
    def _pair(px, py, pz, A, B, j, rcj):  # pragma: no cover - compiled
        r1x = px - A[j, 0]
        r1y = py - A[j, 1]
        r1z = pz - A[j, 2]
        r2x = px - B[j, 0]
        r2y = py - B[j, 1]
        r2z = pz - B[j, 2]
        n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
        n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
        cx = r1y * r2z - r1z * r2y
        cy = r1z * r2x - r1x * r2z
        cz = r1x * r2y - r1y * r2x
        ux = 0.0
        uy = 0.0
        uz = 0.0
        if rcj == 0.0:
            t = n1 * n2
            den = t * (t + r1x * r2x + r1y * r2y + r1z * r2z)
            if den > 1e-10 * t * t:
                f = (n1 + n2) / den
                ux = cx * f
                uy = cy * f
                uz = cz * f
            den = n2 * (n2 - r2x)
            if den > 1e-10 * n2 * n2:
                uy -= r2z / den
                uz += r2y / den
            den = n1 * (n1 - r1x)
            if den > 1e-10 * n1 * n1:
                uy += r1z / den
                uz -= r1y / den
        else:
            lx = B[j, 0] - A[j, 0]
            ly = B[j, 1] - A[j, 1]
            lz = B[j, 2] - A[j, 2]
            l2 = lx * lx + ly * ly + lz * lz
            c2 = cx * cx + cy * cy + cz * cz
            r2c = rcj * rcj
            den = math.sqrt(c2 * c2 + (l2 * r2c) ** 2)
            if den > 1e-24 * l2 * l2 and n1 > 0.0 and n2 > 0.0:
                num = (lx * r1x + ly * r1y + lz * r1z) / n1 - (lx * r2x + ly * r2y + lz * r2z) / n2
                f = num / den
                ux = cx * f
                uy = cy * f
                uz = cz * f
            h2 = r2y * r2y + r2z * r2z
            den = math.sqrt(h2 * h2 + r2c * r2c)
            if den > 1e-300 and n2 > 1e-300:
                g = (1.0 + r2x / n2) / den
                uy -= r2z * g
                uz += r2y * g
            h2 = r1y * r1y + r1z * r1z
            den = math.sqrt(h2 * h2 + r2c * r2c)
            if den > 1e-300 and n1 > 1e-300:
                g = (1.0 + r1x / n1) / den
                uy += r1z * g
                uz -= r1y * g
        return ux, uy, uz

    @_nb.njit(cache=True)
    def velocities(P, A, B, sign, rc, cp, cs, vx, vy, vz):  # pragma: no cover - compiled
        """Add velocities at P (M,3) of unit horseshoes A->B (N,3), legs to +x, times
        ``sign``; rc (N,) core radii used where cp[i] != cs[j] (empty rc: no core)."""
        M = P.shape[0]
        N = A.shape[0]
        use_core = rc.shape[0] == N
        s = sign / (4.0 * math.pi)
        for i in range(M):
            for j in range(N):
                rcj = rc[j] if (use_core and cp[i] != cs[j]) else 0.0
                ux, uy, uz = _pair(P[i, 0], P[i, 1], P[i, 2], A, B, j, rcj)
                vx[i, j] += ux * s
                vy[i, j] += uy * s
                vz[i, j] += uz * s

    @_nb.njit(cache=True)
    def normalwash(P, nrm, xs, A, B, sign, rc, cp, cs, out):  # pragma: no cover - compiled
        """out[i, j] += (velocity of horseshoe j at P[i]) . nrm[i]; x-velocity scaled by xs
        (1/beta, Prandtl-Glauert)."""
        M = P.shape[0]
        N = A.shape[0]
        use_core = rc.shape[0] == N
        s = sign / (4.0 * math.pi)
        for i in range(M):
            nx = nrm[i, 0] * xs
            ny = nrm[i, 1]
            nz = nrm[i, 2]
            for j in range(N):
                rcj = rc[j] if (use_core and cp[i] != cs[j]) else 0.0
                ux, uy, uz = _pair(P[i, 0], P[i, 1], P[i, 2], A, B, j, rcj)
                out[i, j] += (ux * nx + uy * ny + uz * nz) * s

    @_nb.njit(cache=True)
    def apply(P, xs, A, B, sign, rc, cp, cs, X, out):  # pragma: no cover - compiled
        """out[i, :, k] += sum_j v_ij X[j, k] without storing v (large lattices)."""
        M = P.shape[0]
        N = A.shape[0]
        K = X.shape[1]
        use_core = rc.shape[0] == N
        s = sign / (4.0 * math.pi)
        for i in range(M):
            for j in range(N):
                rcj = rc[j] if (use_core and cp[i] != cs[j]) else 0.0
                ux, uy, uz = _pair(P[i, 0], P[i, 1], P[i, 2], A, B, j, rcj)
                ux *= s * xs
                uy *= s
                uz *= s
                for k in range(K):
                    x = X[j, k]
                    out[i, 0, k] += ux * x
                    out[i, 1, k] += uy * x
                    out[i, 2, k] += uz * x


# ----------------------------------------------------------------------------- BLAS threads

_BLAS_FUNCS: list | None = None


def _blas_funcs() -> list:
    """(set, get) pairs of every OpenBLAS loaded in this process (Linux; else empty)."""
    global _BLAS_FUNCS
    if _BLAS_FUNCS is not None:
        return _BLAS_FUNCS
    found = []
    try:
        paths = {ln.split()[-1] for ln in open("/proc/self/maps") if "openblas" in ln.lower()}
    except OSError:
        paths = set()
    for p in sorted(paths):
        try:
            lib = ctypes.CDLL(p)
        except OSError:
            continue
        for stem in ("scipy_openblas", "openblas"):
            for suffix in ("64_", ""):
                try:
                    s = getattr(lib, f"{stem}_set_num_threads{suffix}")
                    g = getattr(lib, f"{stem}_get_num_threads{suffix}")
                except AttributeError:
                    continue
                g.restype = ctypes.c_int
                found.append((s, g))
                break
            else:
                continue
            break
    _BLAS_FUNCS = found
    return found


@contextlib.contextmanager
def blas_threads(n: int | None):
    """Run OpenBLAS with ``n`` threads inside the ``with`` block.

    Small dense factorisations are fastest on one thread, and on a shared machine a
    multi-threaded OpenBLAS can be several times slower than one thread for N ~ 10^3.

    Parameters
    ----------
    n : int or None
        Threads inside the block; None leaves the setting alone.

    Examples
    --------
    >>> with blas_threads(1):
    ...     pass
    """
    if n is None:
        yield
        return
    funcs = _blas_funcs()
    old = []
    for s, g in funcs:
        try:
            old.append(g())
            s(int(n))
        except Exception:  # pragma: no cover
            old.append(None)
    try:
        yield
    finally:
        for (s, _), o in zip(funcs, old):
            if o:
                s(int(o))
