"""Cross-check of flightdyn's vortex lattice against AVL itself (Drela & Youngren, AVL 3.36
as packaged by optvl 2.5), same files and panelling.

Acceptance (issue 4): CL, CY, Cl, Cm, Cn, CLa, Cma, Clp, Cnb, Cmq, Cnr and all control
derivatives within 0.5 % (absolute 1e-4 for values near zero).  CD, the Trefftz-plane
CDi and e are checked too.  AVL reports control derivatives per degree; flightdyn per
radian of the control variable, so AVL's are multiplied by 180/pi.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest

from flightdyn.aero.vlm import DEG, VortexLattice, read_avl

optvl = pytest.importorskip(
    "optvl", reason="optvl (AVL) is not installed: `pip install optvl` to run the AVL cross-checks"
)

DATA = Path(__file__).parent / "data" / "avl"
REL, ABS = 5e-3, 1e-4
REQUIRED = ("CL", "CY", "Cl", "Cm", "Cn", "CLa", "Cma", "Clp", "Cnb", "Cmq", "Cnr")
VARS = {"alpha": "a", "beta": "b", "p'": "p", "q'": "q", "r'": "r"}


def avl(fn: Path, alpha=0.0, beta=0.0, p=0.0, q=0.0, r=0.0) -> dict:
    """Run AVL through optvl (angles in degrees, rates p'b/2V ...); flat AVL-named dict."""
    cwd = os.getcwd()
    os.chdir(fn.parent)  # AFILE names are relative to the .avl file
    try:
        s = optvl.OVLSolver(geo_file=fn.name)
        s.set_variable("alpha", alpha)
        s.set_variable("beta", beta)
        s.set_variable("roll rate", p)
        s.set_variable("pitch rate", q)
        s.set_variable("yaw rate", r)
        s.execute_run()
        t, d, c = s.get_total_forces(), s.get_stab_derivs(), s.get_control_stab_derivs()
        names = s.get_control_names()
    finally:
        os.chdir(cwd)
    out = {
        "CL": t["CL"],
        "CD": t["CD"],
        "CY": t["CY"],
        "Cl": t["Cl'"],
        "Cm": t["Cm"],
        "Cn": t["Cn'"],
        "CDi_trefftz": t["CDff"],
        "e": t["e"],
        "Xnp": d["neutral point"],
    }
    for k, v in d.items():
        if "/" in k:
            f, x = k.split("/")
            out[f[1:].replace("'", "") + VARS[x[1:]]] = v
    for i, cn in enumerate(names):
        for f in ("CL", "CD", "CY", "Cl'", "Cm", "Cn'"):
            out[f.replace("'", "") + f"d{i + 1}"] = c[f"d{f}/d{cn}"] * 180.0 / math.pi
    return out


def mine(fn: Path, alpha=0.0, beta=0.0, p=0.0, q=0.0, r=0.0) -> dict:
    res = VortexLattice(read_avl(fn)).solve(alpha=alpha * DEG, beta=beta * DEG, p=p, q=q, r=r)
    out = {
        "CL": res.CL,
        "CD": res.CD,
        "CY": res.CY,
        "Cl": res.Cl,
        "Cm": res.Cm,
        "Cn": res.Cn,
        "CDi_trefftz": res.CDi_trefftz,
        "e": res.e,
        "Xnp": res.Xnp,
    }
    out.update(res.derivatives)
    return out


def close(a: float, b: float) -> bool:
    return abs(a - b) <= max(REL * abs(a), ABS)


CASES = [
    ("rect_ar10.avl", dict(alpha=5.0)),
    ("tapered_swept.avl", dict(alpha=4.0, beta=3.0)),
    ("plane_component.avl", dict(alpha=3.0, beta=2.0)),
    ("plane_core.avl", dict(alpha=3.0, beta=2.0)),
    ("features.avl", dict(alpha=5.0, beta=1.0)),
    ("vtail.avl", dict(alpha=2.0, beta=4.0)),
    ("ground_effect.avl", dict(alpha=4.0)),
    ("half_ysym.avl", dict(alpha=4.0)),
    ("scale_translate.avl", dict(alpha=3.0, beta=2.0)),
    ("half_antisym.avl", dict(alpha=4.0, beta=1.0)),
]


@pytest.mark.parametrize("name,state", CASES, ids=[c[0] for c in CASES])
def test_matches_avl(name, state):
    fn = DATA / name
    a, m = avl(fn, **state), mine(fn, **state)
    keys = list(REQUIRED) + ["CD", "CDi_trefftz", "e", "Xnp"] + [k for k in a if "d" in k[2:] and k[-1].isdigit()]
    bad = {k: (a[k], m[k]) for k in keys if k in a and not close(a[k], m[k])}
    assert not bad, f"{name}: differs from AVL (avl, flightdyn): {bad}"


@pytest.mark.parametrize("name", ["tapered_swept.avl", "plane_component.avl", "features.avl"])
def test_all_rate_derivatives_match_avl(name):
    """Every derivative AVL prints (alpha, beta, p', q', r' for CL CD CY Cl Cm Cn) at zero rates."""
    fn = DATA / name
    a, m = avl(fn, alpha=3.0, beta=2.0), mine(fn, alpha=3.0, beta=2.0)
    keys = [c + v for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn") for v in "abpqr"]
    bad = {k: (a[k], m[k]) for k in keys if not close(a[k], m[k])}
    assert not bad, bad


def test_forces_with_rotation_rates_match_avl():
    fn = DATA / "tapered_swept.avl"
    st = dict(alpha=4.0, beta=3.0, p=0.05, q=0.02, r=-0.03)
    a, m = avl(fn, **st), mine(fn, **st)
    for k in ("CL", "CD", "CY", "Cl", "Cm", "Cn", "CDi_trefftz", "Clp", "Cmq", "Cnr", "Cnb"):
        assert close(a[k], m[k]), (k, a[k], m[k])


def test_alpha_derivatives_with_rates_equal_avls_own_finite_differences():
    """With p', r' nonzero AVL's printed CLa, Cla... are not the derivative of its own
    CL(alpha) at fixed p', r'; flightdyn's are (checked against AVL finite differences)."""
    fn = DATA / "tapered_swept.avl"
    st = dict(beta=3.0, p=0.05, q=0.02, r=-0.03)
    h = 0.01
    up, dn = avl(fn, alpha=4.0 + h, **st), avl(fn, alpha=4.0 - h, **st)
    m = mine(fn, alpha=4.0, **st)
    for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn"):
        fd = (up[c] - dn[c]) / (2 * h * DEG)
        assert close(fd, m[c + "a"]), (c, fd, m[c + "a"])


def test_mach_number_prandtl_glauert_matches_avl():
    fn = DATA / "plane_component.avl"  # Mach 0.3 in its header
    a, m = avl(fn, alpha=2.0), mine(fn, alpha=2.0)
    for k in ("CL", "CLa", "Cma", "Cmq", "CLd2", "Cmd2"):
        assert close(a[k], m[k]), (k, a[k], m[k])
    m0 = VortexLattice(read_avl(fn), mach=0.0).solve(alpha=2 * DEG)
    assert m["CLa"] > m0.derivatives["CLa"] * 1.02  # compressibility raises the slope


def test_deflected_control_matches_avl():
    fn = DATA / "tapered_swept.avl"
    cwd = os.getcwd()
    os.chdir(fn.parent)
    try:
        s = optvl.OVLSolver(geo_file=fn.name)
        s.set_variable("alpha", 4.0)
        s.set_control_deflection("flap", 10.0)
        s.execute_run()
        t = s.get_total_forces()
    finally:
        os.chdir(cwd)
    r = VortexLattice(read_avl(fn)).solve(alpha=4 * DEG, controls={"flap": 10.0 * DEG})  # SI: rad
    for k, v in (("CL", r.CL), ("Cm", r.Cm), ("CD", r.CD)):
        assert close(t[k], v), (k, t[k], v)


@pytest.mark.parametrize("name", ["plane_core.avl", "features.avl"])
def test_pure_numpy_path_matches_avl(name, monkeypatch):
    """The numpy reference kernel (used when numba is absent) gives the same answers."""
    from flightdyn.aero import vlm as V

    monkeypatch.setattr(V, "USE_COMPILED", False)
    fn = DATA / name
    a, m = avl(fn, alpha=3.0, beta=2.0), mine(fn, alpha=3.0, beta=2.0)
    bad = {k: (a[k], m[k]) for k in REQUIRED if not close(a[k], m[k])}
    assert not bad, bad
