"""The morphing MAV's window missions as a user runs them.

* Design (once per mission and vehicle): the 2 N trims and linear models of the seven
  configuration nodes and the controller design (LQR), ``flightdyn.morphing.mission.design``.
* Flight, warm process: ``fly(mission, variant)`` for each variant, the whole call (packing,
  the step-size checks, the compiled RK4 run with the controllers, the recorded history and
  the outcome geometry), best of 5; and the compiled RK4 run alone (``engine.run.run_rk4``).
  Real-time factor = simulated seconds / wall seconds; the whole mission duration is computed
  (the engine knows no buildings; the outcome cuts the path at the impact afterwards).
* The LPV form of the same flight (numpy, per-step Python), best of 3.
* Fresh process: ``flightdyn mission dive --schedule fast --json`` (start-up, the aircraft's
  cached table, the design, the flight, the files), best of 2.

Run: ``python benchmarks/mission.py``.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def best(f, n):
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        r = f()
        out.append(time.perf_counter() - t0)
    return min(out), r


def main() -> None:
    from flightdyn.engine import run as R
    from flightdyn.morphing.mission import design, fly, load_mission

    orig = R.run_rk4
    kernel: list[float] = []

    def timed(*a, **k):
        t0 = time.perf_counter()
        r = orig(*a, **k)
        kernel.append(time.perf_counter() - t0)
        return r

    R.run_rk4 = timed
    rows = []
    for kind in ("dive", "turn"):
        m = load_mission(kind)
        t_design, des = best(lambda: design(m), 1)
        print(f"{kind}: design (7 trims, linear models, gains) {t_design:.2f} s")
        for v in ("fast", "slow", "swept", "straight"):
            fly(m, v, des=des)
            kernel.clear()
            t_fly, r = best(lambda: fly(m, v, des=des), 5)
            t_k = min(kernel)
            t_lpv, r2 = best(lambda: fly(m, v, des=des, model="lpv"), 3)
            T = float(r.t[-1])
            rows.append((kind, v, T, m.duration, t_fly, t_k, t_lpv, r.outcome.outcome, r2.outcome.outcome))
    print()
    print(
        "| mission | variant | to the impact [s] | computed [s] | fly() wall | x real time (computed) | "
        "RK4 run alone | x real time | LPV wall | LPV x | outcome (nonlinear / LPV) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for kind, v, T, D, tf, tk, tl, o1, o2 in rows:
        print(
            f"| {kind} | {v} | {T:.2f} | {D:.0f} | {tf * 1e3:.1f} ms | {D / tf:,.0f}x | {tk * 1e3:.1f} ms | "
            f"{D / tk:,.0f}x | {tl:.2f} s | {T / tl:,.0f}x | {o1} / {o2} |"
        )
    with tempfile.TemporaryDirectory() as d:
        walls = []
        for _ in range(2):
            t0 = time.perf_counter()
            subprocess.run(
                [
                    str(Path(sys.executable).with_name("flightdyn")),
                    "mission",
                    "dive",
                    "--schedule",
                    "fast",
                    "--json",
                    "--out",
                    d,
                ],
                check=True,
                capture_output=True,
            )
            walls.append(time.perf_counter() - t0)
    print(
        f"\nfresh process, flightdyn mission dive --schedule fast --json: best {min(walls):.2f} s "
        f"(median {statistics.median(walls):.2f} s)"
    )


if __name__ == "__main__":
    main()
