"""Scale: batched flights against JSBSim, Dask against serial, memory per batched aircraft, and
how the cost grows from 10 to 100,000 runs.

    python benchmarks/scale.py [--quick] [--no-dask] [--out DIR]

1. Batched aircraft-steps per second: N Navions (``flightdyn.batch.simulate_batch``, each
   from its own perturbed trim state, 10 s at dt = 0.01 s, summaries only), the whole call
   and the compiled kernel alone, on 1 and on all threads, on the lane engine (the members on
   SIMD lanes, ``flightdyn.engine.lanes``) and member by member (``rk4_batch``); against
   JSBSim's c172p driven from Python (set the elevator, ``run()``, read 5 properties; 60,000
   steps, best of 3) and a single ``flightdyn.simulate`` in the same run.
2. A 1,000-run Monte Carlo (navion-scenario, 40 s; mass, pitch inertia, trim speed and east
   wind dispersed): serial in this process (the kernel on one thread, then on all threads)
   against a 2-worker Dask LocalCluster (cluster start included), and against a running
   2-worker cluster whose workers are warm from an earlier 40-run study of the same kind (as
   a team's cluster, ``--scheduler ADDRESS``); then the same study as a user meets it, the
   whole ``flightdyn montecarlo`` command in a fresh process: serial on one and on all
   threads, and the default local cluster (its workers forked from the command's process);
   and the ceiling this machine sets on two workers: the study's chunks in two plain,
   warm Python processes at once against all of them in one.
3. Memory per batched aircraft without histories: the stacked model and results
   (``BatchResult.bytes_per_member``) and the resident set size grown by a batch of 20,000,
   and the largest N whose batch fits in 4 GB.
4. Cost from 10 to 100,000 runs: batches of 2 s flights from perturbed states (the engine),
   and Monte Carlo studies with a trim per run (serial, up to 10,000); a table and a log-log
   plot (``OUT/scale_cost.png``).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

DISP = """mass.mass: {normal: {std: 4 %}}
mass.Iyy: {normal: {std: 8 %}}
initial.trim.speed: {uniform: {low: -5 %, high: +5 %}}
wind.east: {normal: {std: 3 m/s}}
correlation:
  - [mass.mass, mass.Iyy, 0.6]
"""


def load() -> str:
    return "/".join(f"{v:.2f}" for v in os.getloadavg())


def fresh(folder: Path) -> Path:
    """An empty folder (a study's folder holding results would be resumed, not computed)."""
    import shutil

    shutil.rmtree(folder, ignore_errors=True)
    return folder


def rss() -> float:
    import psutil

    return psutil.Process().memory_info().rss


def members(ac, n, seed=1):
    from flightdyn.analysis.trim import trim

    tr = trim(ac, 55.0, 1000.0)
    rng = np.random.default_rng(seed)
    dq = rng.normal(0.0, 0.02, (n, 3))
    return [{"x0": tr.state + np.r_[np.zeros(6), d, np.zeros(4)], "controls": tr.controls} for d in dq], tr


def batch_speed(ac, n, duration, threads, lanes=True):
    """(steps/s of the whole call, of the kernel, the result); ``lanes=False`` flies the batch
    on the member-by-member engine (``flightdyn.engine.batch.rk4_batch``) instead of the lane
    engine."""
    import flightdyn.engine.lanes as engine_lanes
    from flightdyn.batch import simulate_batch

    mem, _ = members(ac, n)
    capable = engine_lanes.capable
    if not lanes:
        engine_lanes.capable = lambda *a: False
    try:
        res = simulate_batch(
            ac, mem, duration=duration, summary_only=True, threads=threads, check_steps=False, output_rate=10.0
        )
    finally:
        engine_lanes.capable = capable
    steps = float(res.steps.sum())
    return steps / res.seconds, steps / res.kernel_seconds, res


def _warm():
    """On a worker: import flightdyn and load the batch kernel (what its first task would do)."""
    import flightdyn as fd
    from flightdyn.batch import simulate_batch

    ac = fd.load_aircraft("navion")
    simulate_batch(ac, 1, duration=0.05, trim={"speed": 55.0}, threads=1)
    return True


def table(title, header, rows):
    print(f"\n{title}")
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for r in rows:
        print("| " + " | ".join(str(c) for c in r) + " |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="smaller N and fewer runs")
    ap.add_argument("--no-dask", action="store_true")
    ap.add_argument("--out", default=None)
    ap.add_argument("--only", default="1234", help="the sections to run, e.g. 2 or 14")
    ap.add_argument(
        "--wait-load",
        type=float,
        default=None,
        help="wait (up to 10 min) until the 1-minute load average is below this before measuring",
    )
    args = ap.parse_args()
    if args.wait_load is not None:
        t0 = time.time()
        while os.getloadavg()[0] >= args.wait_load and time.time() - t0 < 600:
            print(f"  load average {load()} >= {args.wait_load}: waiting", flush=True)
            time.sleep(15.0)
    out = Path(args.out or tempfile.mkdtemp(prefix="flightdyn-scale-"))
    out.mkdir(parents=True, exist_ok=True)
    import numba

    import flightdyn as fd
    from flightdyn.batch import simulate_batch

    ac = fd.load_aircraft("navion")
    cores = numba.config.NUMBA_NUM_THREADS
    # compile / load the kernels before anything is timed: the lane engine, the member-by-member
    # engine and a single run's RK4 loop
    simulate_batch(ac, members(ac, 4)[0], duration=0.1)
    batch_speed(ac, 4, 0.1, None, lanes=False)
    fd.simulate(ac, trim={"speed": 55.0, "altitude": 1000.0}, duration=0.1)
    print(
        f"flightdyn {fd.__version__}, {cores} cores, numba {numba.__version__} (threading layer "
        f"{numba.threading_layer()}), load {load()}"
    )

    if "1" in args.only:
        section1(ac, args, cores)
    if "2" in args.only and not args.no_dask:
        section2(args, out, cores)
    if "3" in args.only:
        section3(ac, args)
    if "4" in args.only:
        section4(ac, args, out)


def section1(ac, args, cores):
    """Batched aircraft-steps/s against JSBSim."""
    import flightdyn as fd
    from sim_speed import jsbsim_c172p

    N = 1024 if args.quick else 4096
    rows = []
    jsb_steps = 60000
    t_js = jsbsim_c172p(jsb_steps, io=True)
    js = jsb_steps / t_js
    t0 = time.perf_counter()
    mem, tr = members(ac, 1)
    single = fd.simulate(ac, x0=mem[0]["x0"], controls=tr.controls, duration=60.0, output_rate=10.0)
    single_rate = 6000 / (time.perf_counter() - t0)
    assert single.compiled
    for lanes in (True, False):
        for th in (1, cores):
            whole, kern, res = batch_speed(ac, N, 10.0, th, lanes=lanes)
            how = "lane engine" if lanes else "member by member"
            rows.append(
                (
                    f"batch of {N} Navions, 10 s, {how}, {th} thread{'s' if th > 1 else ''}",
                    f"{whole:,.0f}",
                    f"{whole / js:.2f}x",
                    f"{kern:,.0f}",
                    f"{kern / js:.2f}x",
                )
            )
    rows.append(
        (
            "one flightdyn.simulate, 60 s (trim, packing, 10 Hz history)",
            f"{single_rate:,.0f}",
            f"{single_rate / js:.2f}x",
            "-",
            "-",
        )
    )
    rows.append(("JSBSim c172p from Python (set, run(), read 5), 60,000 steps", f"{js:,.0f}", "1", "-", "-"))
    table(
        f"1. aircraft-steps per second (load {load()})",
        ["case", "steps/s, whole call", "/ JSBSim", "steps/s, kernel", "/ JSBSim"],
        rows,
    )


def section2(args, out, cores):
    """Dask against serial on a 1,000-run Monte Carlo."""
    import numba
    from flightdyn.montecarlo import prepare_study, run_montecarlo

    d = out / "disp.yaml"
    d.write_text(DISP)
    runs = 200 if args.quick else 1000
    study = prepare_study("navion", d, scenario="navion-scenario", runs=runs, seed=1)
    rows = []
    times = {}
    for name, sched, th in (
        ("serial, kernel on 1 thread", "serial", 1),
        (f"serial, kernel on {cores} threads", "serial", cores),
        ("Dask LocalCluster started here, 2 workers x 1 thread (spawned: numba's threads run here)", "local", None),
    ):
        folder = fresh(out / f"mc-{sched}-{th}")
        old = numba.get_num_threads()
        if th:
            numba.set_num_threads(th)
        t0 = time.perf_counter()
        r = run_montecarlo(study, out=folder, scheduler=sched, workers=2)
        times[name] = time.perf_counter() - t0
        numba.set_num_threads(old)
        rows.append((name, f"{times[name]:.1f} s", f"{runs / times[name]:.1f}", r.info["chunks"]))
    # a cluster that is up already (a team's cluster, --scheduler tcp://...): started, and its
    # workers warm from an earlier study of the same kind (flightdyn, xarray and the file
    # schema imported, the kernels loaded), before the clock starts
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40)
    client = Client(cluster)
    client.run(_warm)
    earlier = prepare_study("navion", d, scenario="navion-scenario", runs=40, seed=2)
    run_montecarlo(earlier, out=fresh(out / "mc-earlier"), scheduler=cluster.scheduler_address, chunk=10)
    name = "Dask, a running 2-worker cluster (--scheduler ADDRESS), warmed"
    t0 = time.perf_counter()
    r = run_montecarlo(study, out=fresh(out / "mc-running"), scheduler=cluster.scheduler_address)
    times[name] = time.perf_counter() - t0
    rows.append((name, f"{times[name]:.1f} s", f"{runs / times[name]:.1f}", r.info["chunks"]))
    client.close()
    cluster.close()
    ref = times["serial, kernel on 1 thread"]
    rows = [(*r, f"{ref / times[r[0]]:.2f}x") for r in rows]
    table(
        f"2. {runs}-run Monte Carlo, navion-scenario 40 s, in one process (load {load()})",
        ["how", "wall time", "runs/s", "chunks", "speed-up over serial, 1 thread"],
        rows,
    )
    # what a user meets: the whole command in a fresh process (Python's start, the imports,
    # the study's preparation, the statistics and the files included)
    cli = []
    for name, sched, env in (
        ("flightdyn montecarlo --scheduler serial, kernel on 1 thread", "serial", {"NUMBA_NUM_THREADS": "1"}),
        (f"flightdyn montecarlo --scheduler serial, kernel on {cores} threads", "serial", {}),
        ("flightdyn montecarlo (default: a local cluster, 2 forked workers)", "local", {}),
    ):
        folder = fresh(out / f"cli-{sched}-{len(env)}")
        exe = str(Path(sys.executable).with_name("flightdyn"))  # the console script of this environment
        cmd = [exe, "montecarlo", "navion", "--scenario", "navion-scenario"]
        cmd += ["--dispersions", str(d), "--runs", str(runs), "--seed", "1", "--out", str(folder), "--json"]
        if sched == "serial":
            cmd += ["--scheduler", "serial"]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, env={**os.environ, **env})
        cli.append((name, time.perf_counter() - t0))
    ref = cli[0][1]
    table(
        f"2b. the same study from the command line, fresh processes (load {load()})",
        ["command", "wall time", "speed-up over serial, 1 thread"],
        [(n, f"{t:.1f} s", f"{ref / t:.2f}x") for n, t in cli],
    )
    # the machine's own ceiling for two workers: the study's chunks in two plain Python
    # processes at once (no Dask, nothing shared; each prepared before a common start), against
    # all of them in one
    one = _chunk_processes(d, runs, 1)
    two = _chunk_processes(d, runs, 2)
    table(
        f"2c. the ceiling of two processes on this machine: the study's chunks, no Dask (load {load()})",
        ["how", "chunk phase wall", "CPU time of the chunks", "speed-up"],
        [
            ("one process, every chunk", f"{one[0]:.2f} s", f"{one[1]:.2f} s", "1.00x"),
            (
                "two processes at once, half the chunks each",
                f"{two[0]:.2f} s",
                f"{two[1]:.2f} s",
                f"{one[0] / two[0]:.2f}x",
            ),
        ],
    )


_CHUNKS = r"""
import sys, time
from pathlib import Path
import numpy as np, numba
numba.set_num_threads(1)
from flightdyn.distributed import default_chunk, split
from flightdyn.montecarlo import prepare_study, run_chunk
disp, runs, k, n, go = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), Path(sys.argv[5])
study = prepare_study("navion", disp, scenario="navion-scenario", runs=runs, seed=1)
jobs = split(np.arange(runs), default_chunk(runs))[k::n]
run_chunk(study, np.arange(2), 1)  # the kernels loaded, xarray imported: a warm worker
print("ready", flush=True)
while not go.exists():
    time.sleep(0.002)
t, c = time.perf_counter(), time.process_time()
for items in jobs:
    run_chunk(study, items, 1)
print(time.perf_counter() - t, time.process_time() - c, flush=True)
"""


def _chunk_processes(disp, runs, n):
    """(the wall time until the last of ``n`` processes is done, their CPU time in all) of the
    study's chunks shared out among ``n`` warm processes started together."""
    go = Path(tempfile.mkdtemp()) / "go"
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", _CHUNKS, str(disp), str(runs), str(k), str(n), str(go)],
            stdout=subprocess.PIPE,
            text=True,
        )
        for k in range(n)
    ]
    for p in procs:
        assert p.stdout is not None and p.stdout.readline().strip() == "ready"
    go.touch()
    got = [tuple(map(float, p.communicate()[0].split())) for p in procs]
    return max(w for w, _ in got), sum(c for _, c in got)


def section3(ac, args):
    """Memory per batched aircraft."""
    from flightdyn.batch import simulate_batch

    n_mem = 5000 if args.quick else 20000
    mem, _ = members(ac, n_mem, seed=3)
    import tracemalloc

    base = rss()
    res = simulate_batch(ac, mem, duration=1.0, summary_only=True, check_steps=False)
    grown = rss() - base  # what the allocator kept: it varies run to run (its arenas)
    per_rss = grown / n_mem
    per_arr = res.bytes_per_member
    del res
    # the peak of the batch call's own allocations (Python objects and numpy arrays, which
    # report to tracemalloc): what must fit while it runs
    tracemalloc.start()
    simulate_batch(ac, mem, duration=1.0, summary_only=True, check_steps=False)
    per_peak = tracemalloc.get_traced_memory()[1] / n_mem
    tracemalloc.stop()
    members_bytes = sum(m["x0"].nbytes + 200 for m in mem) / n_mem  # the caller's member settings
    per = max(per_rss, per_arr, per_peak) + members_bytes
    table(
        f"3. memory per batched aircraft, summaries only ({n_mem} members)",
        ["quantity", "bytes per aircraft"],
        [
            ("stacked model slots + results (BatchResult.bytes_per_member)", f"{per_arr:,.0f}"),
            ("peak of the batch call's allocations (tracemalloc)", f"{per_peak:,.0f}"),
            ("resident set grown by the batch call (allocator-dependent)", f"{per_rss:,.0f}"),
            ("the caller's member settings (x0 array + dict)", f"{members_bytes:,.0f}"),
            ("largest N in 4 GB (4e9 / the largest + the settings)", f"{4e9 / per:,.0f}"),
        ],
    )


def section4(ac, args, out):
    """Cost from 10 to 100,000 runs."""
    from flightdyn.batch import simulate_batch

    sizes = [10, 100, 1000, 10000] + ([] if args.quick else [100000])
    rows = []
    eng = []
    for n in sizes:
        mem, _ = members(ac, n, seed=5)
        res = simulate_batch(ac, mem, duration=2.0, summary_only=True, check_steps=False)
        eng.append(res.seconds)
        rows.append(
            (
                f"{n:,}",
                "batch, 2 s from a state",
                f"{res.seconds:.3f} s",
                f"{1e3 * res.seconds / n:.3f} ms",
                f"{res.kernel_seconds / res.seconds:.0%}",
            )
        )
    mc = []
    from flightdyn.montecarlo import prepare_study, run_montecarlo

    d = out / "disp.yaml"
    d.write_text(DISP)
    mc_sizes = [10, 100, 1000] + ([] if args.quick else [10000])
    for n in mc_sizes:
        study = prepare_study("navion", d, scenario="navion-scenario", runs=n, seed=2, duration=2.0)
        t0 = time.perf_counter()
        run_montecarlo(study, out=fresh(out / f"cost-{n}"), scheduler="serial")
        w = time.perf_counter() - t0
        mc.append(w)
        rows.append((f"{n:,}", "Monte Carlo, 2 s, trim per run, serial", f"{w:.3f} s", f"{1e3 * w / n:.3f} ms", "-"))
    table(
        f"4. cost against the number of runs (load {load()})",
        ["runs", "what", "wall time", "per run", "in the kernel"],
        rows,
    )
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.loglog(sizes, eng, "o-", label="batch of 2 s flights from states (engine)")
    ax.loglog(mc_sizes, mc, "s-", label="Monte Carlo, trim per run, serial")
    ax.loglog(sizes, [eng[-1] * n / sizes[-1] for n in sizes], "k:", lw=0.8, label="linear")
    ax.set_xlabel("runs")
    ax.set_ylabel("wall time [s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    p = out / "scale_cost.png"
    fig.savefig(p, dpi=110)
    print(f"\nwrote {p}")


if __name__ == "__main__":
    main()
