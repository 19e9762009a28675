"""The morphing MAV's configuration-space map: flightdyn's lattice against AVL (optvl) on the
same geometries, and the whole `flightdyn sweep` map as a user runs it.

* Lattice, per configuration, side by side: flightdyn builds the vortex lattice of the
  configuration (``flightdyn.morphing.lattice_geometry``) and solves it with all stability and
  control derivatives (``VortexLattice(...).solve``); AVL (optvl) reads the same configuration
  written as an AVL file (``flightdyn.morphing.write_avl``), runs it and returns its stability
  and control derivatives.  Both over the 13 x 13 symmetric grid (inboard and outboard
  -30..30 deg in 5 deg steps), timed per configuration; the file writing is not timed.
* The map: ``flightdyn sweep morphing-mav --symmetric --inboard -30:30:5 --outboard -30:30:5
  --json`` in a fresh process (lattice, trim at 2 N and poles at every point, start-up
  included), best of 2.

Run: ``python benchmarks/morphing_map.py [--quick]`` (``--quick``: a 5 x 5 grid for the lattice
comparison).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from vlm_vs_avl import _quiet  # AVL's Fortran output to /dev/null (this folder)


def configurations(step_deg: float):
    n = int(round(60.0 / step_deg)) + 1
    angles = [math.radians(-30.0 + step_deg * k) for k in range(n)]
    return [(a, b, a, b) for a in angles for b in angles]


def time_flightdyn(mu) -> float:
    from flightdyn.aero.vlm import VortexLattice
    from flightdyn.morphing import lattice_geometry

    t0 = time.perf_counter()
    VortexLattice(lattice_geometry(mu)).solve(alpha=math.radians(2.0))
    return time.perf_counter() - t0


def time_avl(path: Path) -> float:
    import optvl

    t0 = time.perf_counter()
    s = optvl.OVLSolver(geo_file=str(path))
    s.set_variable("alpha", 2.0)
    s.execute_run()
    s.get_stab_derivs()
    s.get_control_stab_derivs()
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="a 5 x 5 grid (15 deg steps) for the lattice comparison")
    args = ap.parse_args()
    from flightdyn.morphing import write_avl

    configs = configurations(15.0 if args.quick else 5.0)
    tmp = Path(tempfile.mkdtemp(prefix="morph_bench_"))
    files = []
    for k, mu in enumerate(configs):
        files.append(write_avl(mu, tmp / f"c{k}.avl"))
    time_flightdyn(configs[0])  # warm-up: kernels and BLAS loaded once
    fd_t = [time_flightdyn(mu) for mu in configs]
    try:
        import optvl  # noqa: F401

        _quiet(time_avl, files[0])
        avl_t = [_quiet(time_avl, f) for f in files]
    except ImportError:
        avl_t = []
    print(f"lattice per configuration, {len(configs)} symmetric configurations (load {os.getloadavg()[0]:.2f})")
    print("  code       | total s | median ms | min ms")
    print(f"  flightdyn  | {sum(fd_t):7.2f} | {1e3 * statistics.median(fd_t):9.1f} | {1e3 * min(fd_t):6.1f}")
    if avl_t:
        print(f"  AVL optvl  | {sum(avl_t):7.2f} | {1e3 * statistics.median(avl_t):9.1f} | {1e3 * min(avl_t):6.1f}")
        print(f"  ratio flightdyn / AVL (medians): {statistics.median(fd_t) / statistics.median(avl_t):.2f}")
    cmd = [
        sys.executable,
        "-c",
        "from flightdyn.cli import run; run()",
        "sweep",
        "morphing-mav",
        "--symmetric",
        "--inboard=-30:30:5",
        "--outboard=-30:30:5",
        "--json",
        "--out",
        str(tmp / "map"),
    ]
    walls = []
    for _ in range(2):
        t0 = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, text=True)
        walls.append(time.perf_counter() - t0)
        if r.returncode != 0:
            print("sweep failed:", r.stderr[-500:])
            return
    print(
        f"flightdyn sweep 13 x 13 symmetric map, fresh process: best {min(walls):.2f} s, "
        f"{1e3 * min(walls) / 169:.0f} ms a point (target: under 10 s)"
    )


if __name__ == "__main__":
    main()
