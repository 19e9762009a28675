"""Benchmark: all TM-4009 tables for one tail (4 alphas x 10 omegas x all components + build-ups).

    .venv/bin/python benchmarks/spin_tables.py            # prints the best of 5 runs per tail
    .venv/bin/python benchmarks/spin_tables.py --quick    # one run, for CI

Target (issue 5): under 1 s per tail.  Also times a rotary-balance grid (18 alphas x 21
omegas) as the rotary AeroModel builds it.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from flightdyn.aero.spin import load_spin_airplane, spin_tables


def best_of(fn, n):
    t = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return min(t)


def main(argv=None):
    quick = "--quick" in (argv or sys.argv[1:])
    n = 1 if quick else 5
    ap = load_spin_airplane("model-a")
    spin_tables(ap, 4)  # warm-up (imports, table reads)
    ok = True
    for tail in (3, 4, 5):
        dt = best_of(lambda: spin_tables(ap, tail), n)
        ok &= dt < 1.0
        print(f"tail {tail}: all tables (4 alpha x 10 omega, 7 components, 8 build-ups, 25 strips): {dt * 1e3:8.2f} ms")
    a = np.arange(0, 91, 5.0)
    w = np.linspace(-1, 1, 21)
    dt = best_of(lambda: spin_tables(ap, 4, alpha_deg=a, omega=w), n)
    print(f"tail 4: rotary grid {a.size} alpha x {w.size} omega: {dt * 1e3:8.2f} ms")
    dt = best_of(lambda: spin_tables(ap, 4, strips=100), n)
    print(f"tail 4: all tables with 100 strips: {dt * 1e3:8.2f} ms")
    # the rotary AeroModel in the 6-DOF engine (informational)
    from flightdyn.aero.base import FlowState
    from flightdyn.io.files import load_aircraft
    from flightdyn.simulation import simulate
    from flightdyn.dynamics import initial_state

    ac = load_aircraft("model-a")
    flow = FlowState(V=40.0, alpha=0.6, beta=-0.2, p=1.2, q=0.0, r=0.9)
    ctl = {"elevator": -0.4, "rudder": -0.4, "aileron": 0.0}
    m = 200 if quick else 2000
    dt = best_of(lambda: [ac.aero.coefficients(flow, ctl) for _ in range(m)], 1)
    print(f"rotary AeroModel: {m / dt:10.0f} single-point evaluations/s")
    x0 = initial_state(altitude=3000.0, u=31.7, w=4.45, theta=0.087)
    dt = best_of(lambda: simulate(ac, duration=10.0, dt=0.02, x0=x0, controls=ctl), 1)
    print(f"6-DOF with the rotary model, 10 s at dt = 0.02 s (RK4): {dt:6.2f} s ({10.0 / dt:.1f}x real time)")
    print("target < 1 s per tail:", "met" if ok else "NOT met")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
