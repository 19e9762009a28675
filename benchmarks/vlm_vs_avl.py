"""flightdyn's vortex lattice vs AVL (optvl 2.5), side by side in one run.

    .venv/bin/python benchmarks/vlm_vs_avl.py            # 294 and 1176 vortices, 5 repeats
    .venv/bin/python benchmarks/vlm_vs_avl.py --quick    # 2 repeats
    .venv/bin/python benchmarks/vlm_vs_avl.py --memory   # also peak memory at ~5000 vortices

Same AVL file, same panelling, same process.  For each size it times, interleaved and
repeated (minimum and median reported, because the machine is shared):

* first solve on a fresh geometry with all derivatives: flightdyn ``read_avl`` +
  ``VortexLattice`` + ``solve`` (forces, stability and control derivatives, Trefftz
  plane); AVL ``OVLSolver(geo_file)`` + ``execute_run`` + ``get_stab_derivs`` +
  ``get_control_stab_derivs``;
* re-solve at a new angle of attack on the same object, with all derivatives again.

Ratios are flightdyn / AVL (below 1: flightdyn faster).  The compiled influence kernel
(numba) is warmed up on a tiny geometry first (its code is cached on disk; the first use
in a fresh installation compiles for a few seconds); the pure-numpy path is timed too.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from flightdyn.aero import vlm as V  # noqa: E402
from flightdyn.peers import ensure_optvl_libs  # noqa: E402

ensure_optvl_libs()  # optvl's fixed library link may point into a deleted environment
from flightdyn.aero.vlm import read_avl  # noqa: E402


def plane_avl(ns: int, nc: int) -> str:
    """Wing (ailerons) + stabilizer (elevator), one component; 2*nc*ns + 2*(nc/2)(ns/3) vortices."""
    return f"""Benchmark wing and tail
0.0
0 0 0.0
1.8 0.35 5.2
0.30 0.0 0.05
SURFACE
Wing
{nc} 1.0 {ns} -1.5
COMPONENT
1
YDUPLICATE
0.0
SECTION
0.0 0.0 0.0 0.45 1.0
NACA
2412
CONTROL
aileron 1.0 0.72 0 0 0 -1
SECTION
0.16 2.6 0.2 0.22 -2.0
NACA
0012
CONTROL
aileron 1.0 0.72 0 0 0 -1
SURFACE
Stab
{max(2, nc // 2)} 1.0 {max(2, ns // 3)} 1.0
COMPONENT
1
YDUPLICATE
0.0
TRANSLATE
1.6 0.0 0.15
SECTION
0.0 0.0 0.0 0.28 -2.0
CONTROL
elevator 1.0 0.65 0 1 0 1
SECTION
0.06 0.75 0.0 0.18 -2.0
CONTROL
elevator 1.0 0.65 0 1 0 1
"""


SIZES = {"~300": (21, 6), "~1200": (42, 12), "~5000": (89, 24)}


def time_flightdyn(path: Path):
    t0 = time.perf_counter()
    vl = V.VortexLattice(read_avl(path))
    vl.solve(alpha=4 * math.pi / 180)
    t1 = time.perf_counter()
    vl.solve(alpha=2 * math.pi / 180)
    t2 = time.perf_counter()
    return t1 - t0, t2 - t1, vl.lattice.n


def time_avl(path: Path):
    import optvl

    t0 = time.perf_counter()
    s = optvl.OVLSolver(geo_file=str(path))
    s.set_variable("alpha", 4.0)
    s.execute_run()
    s.get_stab_derivs()
    s.get_control_stab_derivs()
    t1 = time.perf_counter()
    s.set_variable("alpha", 2.0)
    s.execute_run()
    s.get_stab_derivs()
    s.get_control_stab_derivs()
    t2 = time.perf_counter()
    return t1 - t0, t2 - t1, int(s.get_avl_fort_arr("CASE_I", "NVOR"))


def _quiet(fn, *a):
    """Run fn with AVL's terminal output sent to /dev/null (it prints from Fortran)."""
    sys.stdout.flush()
    fd = os.dup(1)
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    try:
        return fn(*a)
    finally:
        sys.stdout.flush()
        os.dup2(fd, 1)
        os.close(fd)
        os.close(null)


def _vm(key: str) -> float:
    """VmHWM / VmRSS of this process in MB (Linux /proc; reset by exec, unlike ru_maxrss)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(key + ":"):
            return float(line.split()[1]) / 1024
    return float("nan")


def memory_child(path: str) -> None:
    """Subprocess: peak memory of building and solving one lattice (printed as JSON):
    the process high-water mark and the numpy allocations' peak (tracemalloc)."""
    import tracemalloc

    V.VortexLattice(read_avl(ROOT / "tests" / "data" / "avl" / "rect_ar10.avl")).solve()
    base = _vm("VmRSS")
    tracemalloc.start()
    t0 = time.perf_counter()
    vl = V.VortexLattice(read_avl(Path(path)))
    vl.solve(alpha=0.05)
    dt = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    print(
        json.dumps(
            {
                "n": vl.lattice.n,
                "time_s": dt,
                "hwm_MB": _vm("VmHWM"),
                "rss_before_MB": base,
                "arrays_peak_MB": peak / 2**20,
            }
        )
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="2 repeats instead of 5")
    ap.add_argument("--memory", action="store_true", help="peak memory and time at ~5000 vortices")
    ap.add_argument("--memory-child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.memory_child:
        memory_child(args.memory_child)
        return
    try:
        import optvl  # noqa: F401
    except ImportError:
        print("optvl is not installed (pip install optvl): nothing to compare against")
        return
    reps = 2 if args.quick else 5
    tmp = Path(tempfile.mkdtemp(prefix="vlm_bench_"))
    # warm-up: load the compiled kernels and BLAS once (see module docstring)
    V.VortexLattice(read_avl(ROOT / "tests" / "data" / "avl" / "rect_ar10.avl")).solve()
    rows = []
    for label in ("~300", "~1200"):
        ns, nc = SIZES[label]
        path = tmp / f"bench_{ns}x{nc}.avl"
        path.write_text(plane_avl(ns, nc))
        fd, av, fdn = [], [], []
        for _ in range(reps):
            fd.append(time_flightdyn(path))
            av.append(_quiet(time_avl, path))
            V.USE_COMPILED = False
            try:
                fdn.append(time_flightdyn(path))
            finally:
                V.USE_COMPILED = True
        n_f, n_a = fd[0][2], av[0][2]
        assert n_f == n_a, (n_f, n_a)

        def stat(xs, i):
            v = [x[i] for x in xs]
            return min(v), statistics.median(v)

        r = {"size": label, "vortices": n_f}
        for key, data in (("flightdyn", fd), ("avl", av), ("numpy", fdn)):
            r[f"{key}_first"] = stat(data, 0)
            r[f"{key}_resolve"] = stat(data, 1)
        rows.append(r)
    print(
        f"\nflightdyn VLM vs AVL (optvl), {reps} repeats, min / median wall time; ratio = flightdyn / AVL (min/min)\n"
    )
    print(
        "| vortices | first solve flightdyn | first solve AVL | ratio | re-solve flightdyn | re-solve AVL | ratio | numpy-only first (ratio) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        f1, a1, f2, a2, n1 = (
            r["flightdyn_first"],
            r["avl_first"],
            r["flightdyn_resolve"],
            r["avl_resolve"],
            r["numpy_first"],
        )
        ms = lambda t: f"{t[0] * 1e3:.1f} / {t[1] * 1e3:.1f} ms"
        print(
            f"| {r['vortices']} | {ms(f1)} | {ms(a1)} | {f1[0] / a1[0]:.3f} | {ms(f2)} | {ms(a2)} | "
            f"{f2[0] / a2[0]:.4f} | {n1[0] * 1e3:.1f} ms ({n1[0] / a1[0]:.3f}) |"
        )
    if args.memory:
        ns, nc = SIZES["~5000"]
        path = tmp / f"bench_{ns}x{nc}.avl"
        path.write_text(plane_avl(ns, nc))
        out = (
            subprocess.run(
                [sys.executable, __file__, "--memory-child", str(path)], capture_output=True, text=True, check=True
            )
            .stdout.strip()
            .splitlines()[-1]
        )
        m = json.loads(out)
        print(
            f"\npeak memory at {m['n']} vortices: numpy arrays {m['arrays_peak_MB']:.0f} MB at peak; "
            f"process high-water mark {m['hwm_MB']:.0f} MB ({m['rss_before_MB']:.0f} MB resident before "
            f"the lattice: interpreter, numpy, scipy, numba); first solve {m['time_s']:.2f} s"
        )


if __name__ == "__main__":
    main()
