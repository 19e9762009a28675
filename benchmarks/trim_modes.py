"""Trim + linearise + modes of the Navion in one call (issue 3 goal: under 50 ms after import).

    python benchmarks/trim_modes.py [--repeat N]

Prints the best and median wall time of `analyze(aircraft, V, h)` (level trim by bounded
least squares with batched finite-difference Jacobians, a 9-state central-difference
linearisation in one batched call of the 6-DOF right-hand side, the eigen-analysis and mode
naming), and of each stage alone; and, for comparison, a turn trim and the largest-sideslip
search.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from flightdyn.analysis.linearize import linearize
from flightdyn.analysis.modes import analyze, modes
from flightdyn.analysis.trim import max_sideslip, trim
from flightdyn.io.files import load_aircraft


def timeit(fn, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return min(ts), statistics.median(ts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=30)
    args = ap.parse_args()
    ac = load_aircraft("navion-textbook")
    V = 176 * 0.3048
    analyze(ac, V, 0.0)  # warm-up (imports, caches)
    tr = trim(ac, V, 0.0)
    ss = linearize(ac, tr)
    rows = [
        ("trim + linearize + modes (analyze)", lambda: analyze(ac, V, 0.0)),
        ("  level trim", lambda: trim(ac, V, 0.0)),
        ("  linearize (9 states, 4 inputs)", lambda: linearize(ac, tr)),
        ("  modes", lambda: modes(ss)),
        ("coordinated turn trim, 30 deg", lambda: trim(ac, V, 0.0, bank=np.radians(30))),
    ]
    print(f"{'case':40s} {'best [ms]':>10s} {'median [ms]':>12s}")
    for name, fn in rows:
        b, m = timeit(fn, args.repeat)
        print(f"{name:40s} {1e3 * b:10.1f} {1e3 * m:12.1f}")
    b, m = timeit(lambda: max_sideslip(ac, V, 0.0), 3)
    print(f"{'largest trimmable sideslip (+/-15 deg)':40s} {1e3 * b:10.1f} {1e3 * m:12.1f}")


if __name__ == "__main__":
    main()
