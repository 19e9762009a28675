"""Simulation speed: long flights on the compiled engine against JSBSim, warm and fresh.

    python benchmarks/sim_speed.py [--quick] [--cold-cache] [--wait-load L] [--no-fresh]

Four groups, all in one run, each printed as a table with ratios to JSBSim, each with the
load average of the machine (``os.getloadavg()``) when it was measured:

1. Warm process, long flights (600 s, ``--quick`` 120 s) at dt = 0.01 s, RK4, history at
   10 Hz (``output_rate=10``), each on the compiled engine (``res.compiled`` is asserted):
   navion, navion-textbook, model-a through the model-a-spin scenario (its initial state
   and inputs, at dt = 0.01 s; it flies until it reaches the ground: the steps actually
   flown are reported), vlm-uav, the Navion with a prescribed I(t) (10 % sinusoidal
   variation), the Navion holding pitch attitude with a PID and holding altitude with the
   LQR loop of the navion-altitude-hold scenario (its 1-cosine gust included); and, for
   contrast, the slow Python path (the Navion with a ``flightdyn.inputs.Callback`` input, a
   shorter run).  The whole ``simulate()`` call is timed (trim, packing and the recorded
   history included), best of 3, after one 1 s warm-up run per case.
2. JSBSim peer, same run: the c172p shipped with the jsbsim package (3000 ft, 100 kt,
   JSBSim's own trim), flown for the same number of steps at dt = 0.01 s, driven from Python
   as a user drives it (set the elevator, ``fdm.run()``, read 5 properties a step) and as
   bare ``fdm.run()`` calls; best of 3 of the loop (model loading and trim not timed).
   Ratio = flightdyn steps/s over JSBSim steps/s.
3. Same airplane in both: navion-textbook against its JSBSim mirror
   ``tests/data/jsbsim/aircraft/fd_navion_textbook`` from flightdyn's trim through the same
   doublet, with the trajectories compared at the 10 Hz samples.
4. Fresh processes, as a user meets them: ``flightdyn simulate navion --duration 60 --out
   TMP`` 5 times (the first reported apart: it pays the disk cache, or the compilation of the
   kernels when their cache is cold), ``flightdyn --help``, a JSBSim process loading the
   c172p and flying 6000 steps, ``python -c pass``, and, as a what-if, the same simulate
   ending in ``os._exit(0)`` (no interpreter teardown); then where a fresh ``simulate`` spends its
   time: phases timed inside one fresh process (imports, load_aircraft, simulate, CSV) and
   ``python -X importtime`` of the same command summed by top-level package.
   ``--cold-cache`` adds one run with an empty kernel cache (a fresh
   ``FLIGHTDYN_CACHE_DIR``: the first run after installing; about half a minute).

``--wait-load L`` waits (up to 10 min) until the 1-minute load average is below L before
measuring.  Skips JSBSim with a note when it is not installed.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from flightdyn.controllers import PID, from_spec
from flightdyn.dynamics import Environment, OneMinusCosineGust, initial_state
from flightdyn.inputs import Callback, Doublet, signal_from_spec
from flightdyn.io.files import load_aircraft, load_scenario
from flightdyn.mass import PrescribedInertia
from flightdyn.simulation import StopCriteria, simulate
from flightdyn.units import to_si

DT = 0.01
RATE = 10.0
REPEAT = 3
JSBSIM_ROOT = Path(__file__).resolve().parents[1] / "tests" / "data" / "jsbsim"
FT = 0.3048


def load() -> str:
    return "/".join(f"{v:.2f}" for v in os.getloadavg())


def wait_for_load(limit: float, max_wait: float = 600.0) -> None:
    t0 = time.time()
    while os.getloadavg()[0] >= limit and time.time() - t0 < max_wait:
        print(f"  load average {load()} >= {limit}: waiting", flush=True)
        time.sleep(15.0)


# --------------------------------------------------------------------------- cases


def doublet():
    return Doublet(5.0, 1.0, float(np.radians(2.0)))


def scenario_run(name: str) -> tuple:
    """(aircraft, simulate() keywords) of a bundled scenario: the glue of `flightdyn simulate
    --scenario` (flightdyn.cli.simulate), for the features the bundled scenarios use."""
    sc, file = load_scenario(name)
    ac = load_aircraft(sc.aircraft)
    g = sc.wind.gust
    kw: dict = {
        "env": Environment(
            wind_ned=(sc.wind.north, sc.wind.east, sc.wind.down),
            gust=OneMinusCosineGust(g.amplitude, g.start, g.duration, g.direction) if g else None,
        ),
        "stop": StopCriteria(
            altitude_min=sc.stop.altitude_min,
            altitude_max=sc.stop.altitude_max,
            nz_min=sc.stop.nz_min,
            nz_max=sc.stop.nz_max,
            speed_max=sc.stop.speed_max,
            rate_max=sc.stop.rate_max,
        ),
        "inputs": {
            n: signal_from_spec(s, control=n, file=file, throttle=ac.controls[n].unit == "1")
            for n, s in sc.inputs.items()
        },
    }
    if sc.initial.state is not None:
        s = sc.initial.state
        kw["x0"] = initial_state(
            north=s.north,
            east=s.east,
            altitude=s.altitude,
            u=s.u,
            v=s.v,
            w=s.w,
            p=s.p,
            q=s.q,
            r=s.r,
            phi=s.phi,
            theta=s.theta,
            psi=s.psi,
        )
        kw["controls"] = {
            k: to_si(v, "dimensionless" if ac.controls[k].unit == "1" else "angle") for k, v in s.controls.items()
        }
    else:
        tr = sc.initial.trim
        kw["trim"] = {"speed": tr.speed, "altitude": tr.altitude, "heading": tr.heading}
    if sc.controllers:
        kw["controllers"] = from_spec(sc.controllers, ac, file=file)
    return ac, kw


def prescribed_navion(table: bool = False):
    """The Navion with I(t) = I0 (1 + 0.1 sin(2 pi t / 20 s)) (mass and CG unchanged): given
    as Python functions (sampled at every RK4 stage time: two Python calls per half step), or
    tabulated every 0.1 s (``PrescribedInertia.from_table``, packed without Python calls)."""
    ac = load_aircraft("navion")
    m = ac.mass.state(0.0)
    I0, w = m.inertia.copy(), 2 * np.pi / 20.0
    if table:
        ts = np.arange(0.0, 600.0 + 1e-9, 0.1)
        mass = PrescribedInertia.from_table(
            m.mass,
            m.cg,
            ts,
            I0[None] * (1.0 + 0.1 * np.sin(w * ts))[:, None, None],
            I0[None] * (0.1 * w * np.cos(w * ts))[:, None, None],
        )
    else:
        mass = PrescribedInertia(
            m.mass, m.cg, lambda t: I0 * (1.0 + 0.1 * np.sin(w * t)), lambda t: I0 * (0.1 * w * np.cos(w * t))
        )
    return dataclasses.replace(ac, mass=mass)


TRIM_NAVION = {"speed": 53.64, "altitude": 1000.0}


def cases() -> list[tuple[str, object, dict]]:
    """(label, aircraft, simulate() keywords without duration/dt/output_rate)."""
    out = []
    nav = load_aircraft("navion")
    out.append(("navion (doublet)", nav, {"trim": TRIM_NAVION, "inputs": {"elevator": doublet()}}))
    out.append(
        (
            "navion-textbook (doublet)",
            load_aircraft("navion-textbook"),
            {"trim": TRIM_NAVION, "inputs": {"elevator": doublet()}},
        )
    )
    ac, kw = scenario_run("model-a-spin")
    out.append(("model-a rotary, model-a-spin scenario", ac, kw))
    out.append(
        (
            "vlm-uav (18 m/s, doublet)",
            load_aircraft("vlm-uav"),
            {"trim": {"speed": 18.0, "altitude": 1000.0}, "inputs": {"elevator": doublet()}},
        )
    )
    out.append(
        (
            "navion, prescribed I(t) table (+/-10 %, 20 s)",
            prescribed_navion(table=True),
            {"trim": TRIM_NAVION, "inputs": {"elevator": doublet()}},
        )
    )
    out.append(
        (
            "navion, prescribed I(t) Python functions",
            prescribed_navion(),
            {"trim": TRIM_NAVION, "inputs": {"elevator": doublet()}},
        )
    )
    out.append(
        (
            "navion, pitch-attitude PID (2.5 deg)",
            nav,
            {
                "trim": TRIM_NAVION,
                "controllers": [PID("theta", "elevator", kp=-2.0, ki=-1.0, kd=-0.5, setpoint=float(np.radians(2.5)))],
            },
        )
    )
    ac, kw = scenario_run("navion-altitude-hold")
    out.append(("navion, LQR altitude hold (navion-altitude-hold, gust)", ac, kw))
    return out


def jsbsim_steps(fdm, control: str, values, out, io: bool) -> float:
    """Wall time of len(values) JSBSim steps as a user drives them from Python: set the
    ``control`` property, ``fdm.run()``, read alpha, q, theta, V, altitude into ``out``; or,
    without ``io``, bare ``fdm.run()`` calls."""
    n = len(values)
    t0 = time.perf_counter()
    if io:
        for i in range(n):
            fdm[control] = values[i]
            fdm.run()
            out[i] = (
                fdm["aero/alpha-rad"],
                fdm["velocities/q-rad_sec"],
                fdm["attitude/theta-rad"],
                fdm["velocities/vt-fps"],
                fdm["position/h-sl-ft"],
            )
    else:
        for _ in range(n):
            fdm.run()
    return time.perf_counter() - t0


def time_case(ac, kw, duration, repeat=REPEAT, warm=True):
    """Best wall time of the whole simulate() call, with the result of the best run."""
    if warm:
        simulate(ac, duration=1.0, dt=DT, output_rate=RATE, **kw)  # warm-up
    best, res = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = simulate(ac, duration=duration, dt=DT, output_rate=RATE, **kw)
        w = time.perf_counter() - t0
        if w < best:
            best, res = w, r
    return best, res


# --------------------------------------------------------------------------- JSBSim


def jsbsim_c172p(n: int, io: bool = True, repeat: int = REPEAT) -> float:
    """Best wall time of n JSBSim steps of the c172p at dt = 0.01 s from its own trim at
    3000 ft, 100 kt; ``io``: a user's loop (set the elevator, run(), read 5 properties), else
    bare run() calls."""
    import jsbsim

    best = np.inf
    for _ in range(repeat):
        fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
        fdm.set_debug_level(0)
        fdm.load_model("c172p")
        fdm["ic/h-sl-ft"], fdm["ic/vc-kts"] = 3000.0, 100.0
        fdm.set_dt(DT)
        fdm["propulsion/set-running"] = -1
        fdm["fcs/mixture-cmd-norm"], fdm["fcs/throttle-cmd-norm"] = 0.87, 0.8
        fdm.run_ic()
        fdm["simulation/do_simple_trim"] = 1
        de0 = fdm["fcs/elevator-cmd-norm"]
        # a 0.05 doublet on the normalised elevator command, sampled beforehand (the cost of
        # computing a signal is not JSBSim's)
        t = np.arange(1, n + 1) * DT
        de = (de0 + 0.05 * (((t >= 5) & (t < 5.5)) * 1.0 - ((t >= 5.5) & (t < 6)))).tolist()
        out = np.empty((n, 5))
        best = min(best, jsbsim_steps(fdm, "fcs/elevator-cmd-norm", de, out, io))
        if io and not np.all(np.isfinite(out)):
            raise RuntimeError("JSBSim c172p run went non-finite")
    return best


def stall_centres(ac):
    """Centres of flightdyn's stall blend (sigma = 1/2), for the JSBSim mirror's properties."""
    from scipy.optimize import brentq

    f = lambda a: float(ac.aero.stall_blend(np.asarray(a))) - 0.5
    return brentq(f, 0.0, 1.5, xtol=1e-14), brentq(f, -1.5, 0.0, xtol=1e-14)


def jsbsim_textbook(n: int, io: bool = True, repeat: int = REPEAT):
    """JSBSim, fd_navion_textbook from flightdyn's trim through the doublet: best wall time,
    and the recorded (alpha [rad], q, theta, V [m/s], h [m]) at the end of each step."""
    import jsbsim

    from flightdyn.analysis.trim import trim

    ac = load_aircraft("navion-textbook")
    tr = trim(ac, TRIM_NAVION["speed"], TRIM_NAVION["altitude"])
    centres = stall_centres(ac)
    best, rec = np.inf, None
    for _ in range(repeat):
        fdm = jsbsim.FGFDMExec(root_dir=str(JSBSIM_ROOT))
        fdm.set_debug_level(0)
        fdm.load_model("fd_navion_textbook")
        fdm["simulation/gravity-model"] = 0
        fdm["aero/fd/stall-centre-pos-rad"], fdm["aero/fd/stall-centre-neg-rad"] = centres
        fdm.set_dt(DT)
        x = tr.state
        fdm["ic/h-sl-ft"] = -x[2] / FT
        fdm["ic/theta-rad"] = tr.theta
        fdm["ic/u-fps"], fdm["ic/v-fps"], fdm["ic/w-fps"] = x[3] / FT, x[4] / FT, x[5] / FT
        fdm["propulsion/fd/thrust-lbf"] = tr.controls["throttle"] * 800.0
        de0 = tr.controls["elevator"]
        fdm["fcs/fd/elevator-rad"] = de0
        fdm.run_ic()
        out = np.empty((n, 5))
        # the doublet sampled at the end of each frame (JSBSim computes the forces after
        # propagating), vectorised: a Signal called per step would cost 3 JSBSim steps
        de = (de0 + doublet().sample(np.arange(1, n + 1) * DT)).tolist()
        w = jsbsim_steps(fdm, "fcs/fd/elevator-rad", de, out, io)
        if w < best:
            best, rec = w, out
    if rec is not None:
        rec[:, 3] *= FT
        rec[:, 4] *= FT
    return best, rec


# --------------------------------------------------------------------------- fresh processes


def _flightdyn() -> list[str]:
    script = Path(sys.executable).with_name("flightdyn" + (".exe" if os.name == "nt" else ""))
    return [str(script)] if script.exists() else [sys.executable, "-c", "from flightdyn.cli import run; run()"]


def wall(cmd, env=None) -> float:
    t0 = time.perf_counter()
    p = subprocess.run(cmd, check=False, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, text=True)
    w = time.perf_counter() - t0
    if p.returncode:
        raise SystemExit(f"{' '.join(cmd)} exited with {p.returncode}:\n{p.stderr[-2000:]}")
    return w


JSBSIM_FRESH = (
    "import jsbsim\n"
    "fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir()); fdm.set_debug_level(0)\n"
    "fdm.load_model('c172p'); fdm['ic/h-sl-ft'] = 3000; fdm['ic/vc-kts'] = 100\n"
    "fdm.set_dt(0.01); fdm['propulsion/set-running'] = -1; fdm.run_ic()\n"
    "for i in range(6000):\n    fdm.run()\n"
)

# the phases of `flightdyn simulate navion --duration 60 --out DIR`, timed inside one fresh
# process (same calls as flightdyn.cli.simulate; scipy.optimize and numba imported apart
# first, wherever the package imports them, so that each import's share shows)
PHASES = r"""
import time, sys, json
T = [time.perf_counter()]; P = []
def lap(name):
    T.append(time.perf_counter()); P.append((name, T[-1] - T[-2]))
import typer, flightdyn.cli, flightdyn.cli.simulate; lap("import typer, rich, flightdyn.cli")
import numpy; lap("import numpy")
from flightdyn.io.files import load_aircraft; lap("import flightdyn.io.files (pydantic, pint, yaml)")
import scipy.optimize; lap("import scipy.optimize (trim: least_squares, brentq)")
import flightdyn.engine; lap("import numba (flightdyn.engine)")
ac = load_aircraft("navion"); lap("load_aircraft('navion') (first kernel load from cache)")
from flightdyn.simulation import simulate; from flightdyn.inputs import Doublet; lap("import flightdyn.simulation")
kw = dict(duration=60.0, dt=0.01, trim={"speed": 53.6448, "altitude": 1000.0},
          inputs={"elevator": Doublet(start=5.0, duration=1.0, amplitude=float(numpy.radians(2.0)))})
from rich.progress import Progress
with Progress(transient=True, disable=True) as bar:
    res = simulate(ac, **kw)
lap("simulate() 60 s, first in process (trim, pack, kernels, run)")
import pathlib; out = pathlib.Path(sys.argv[1]); out.mkdir(parents=True, exist_ok=True)
res.history.to_csv(out / "history.csv"); lap("history.csv (6001 rows)")
from flightdyn.cli.simulate import _clean
(out / "summary.json").write_text(json.dumps(_clean(res.summary()), indent=2)); lap("summary.json")
simulate(ac, **kw); lap("(a second simulate() 60 s, same process)")
print(json.dumps(P))
"""


def phases(tmp: str, runs: int = 3) -> tuple[list, float]:
    """Median of each phase over ``runs`` fresh processes, and the median process wall time."""
    import json

    per, walls = [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        p = subprocess.run([sys.executable, "-c", PHASES, tmp], check=False, capture_output=True, text=True)
        walls.append(time.perf_counter() - t0)
        if p.returncode:
            raise SystemExit(p.stderr[-2000:])
        per.append(json.loads(p.stdout.strip().splitlines()[-1]))
    names = [n for n, _ in per[0]]
    return [(n, statistics.median(r[i][1] for r in per)) for i, n in enumerate(names)], statistics.median(walls)


def importtime(tmp: str) -> tuple[list, float]:
    """`python -X importtime` of the CLI's simulate: each module's own (self) import time,
    summed by top-level package (s), so a package's share excludes what it imports."""
    code = (
        "import sys; sys.argv = ['flightdyn', 'simulate', 'navion', '--duration', '60', '--out', "
        f"{tmp!r}]\nfrom flightdyn.cli import run\nrun()"
    )
    p = subprocess.run([sys.executable, "-X", "importtime", "-c", code], check=False, capture_output=True, text=True)
    tot: dict[str, float] = {}
    mods = []
    for line in p.stderr.splitlines():
        if not line.startswith("import time:") or "cumulative" in line:
            continue
        own, _, name = line.split("|")
        root = name.strip().split(".")[0]
        tot[root] = tot.get(root, 0.0) + int(own.split(":")[1]) * 1e-6
        mods.append((name.strip(), int(own.split(":")[1]) * 1e-6))
    return sorted(tot.items(), key=lambda kv: -kv[1]), sum(tot.values()), sorted(mods, key=lambda kv: -kv[1])


# --------------------------------------------------------------------------- main


def table(title, header, rows):
    print(f"\n{title}")
    w = [max(len(str(r[i])) for r in [header] + rows) for i in range(len(header))]
    for k, r in enumerate([header] + rows):
        print("  " + " | ".join(str(c).ljust(w[i]) if i == 0 else str(c).rjust(w[i]) for i, c in enumerate(r)))
        if k == 0:
            print("  " + "-+-".join("-" * x for x in w))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="120 s flights instead of 600 s")
    ap.add_argument("--cold-cache", action="store_true", help="also one fresh run with an empty kernel cache")
    ap.add_argument("--wait-load", type=float, default=None, help="wait until the 1-min load average is below this")
    ap.add_argument("--no-fresh", action="store_true", help="skip the fresh-process group")
    a = ap.parse_args()
    duration = 120.0 if a.quick else 600.0
    n = round(duration / DT)
    try:
        import jsbsim
    except ImportError:
        jsbsim = None
        print("JSBSim: not installed (pip install jsbsim), peer comparison skipped")
    try:
        root = Path(__file__).resolve().parents[1]
        rev = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "--short", "HEAD"], check=False, capture_output=True, text=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--", "src"], check=False, capture_output=True, text=True
        ).stdout.strip()
        rev = f"git {rev}" + (" (src/ modified)" if dirty else "") if rev else "git -"
    except OSError:
        rev = "git -"
    print(
        f"python {sys.version.split()[0]}, {os.cpu_count()} cores; jsbsim {getattr(jsbsim, '__version__', '-')}; "
        f"{rev}; {' '.join(sys.argv)}"
    )
    if a.wait_load is not None:
        wait_for_load(a.wait_load)

    # ---- group 1 and 2: warm process, long flights, against the c172p
    l0 = load()
    rows1 = []
    for label, ac, kw in cases():
        w, res = time_case(ac, kw, duration)
        assert res.compiled, f"{label}: not on the compiled engine ({res.python_path_reason})"
        steps = round(res.stop_time / DT)
        rows1.append((label, w, steps, res.stop_time, res.compiled, res.stop_reason))
        if label.startswith("navion-textbook"):
            textbook = (w, steps, res)
    ac = load_aircraft("navion")
    slow_T = 10.0 if a.quick else 30.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sig = doublet()
        w, res = time_case(
            ac, {"trim": TRIM_NAVION, "inputs": {"elevator": Callback(lambda t, x: sig(t))}}, slow_T, repeat=1
        )
    assert not res.compiled
    slow = (
        "navion, Callback input (slow Python path)",
        w,
        round(res.stop_time / DT),
        res.stop_time,
        res.compiled,
        res.stop_reason,
    )
    jsb = {}
    if jsbsim is not None:
        jsb["io"] = n / jsbsim_c172p(n, io=True)
        jsb["bare"] = n / jsbsim_c172p(n, io=False)
    l1 = load()
    hdr = ["case (dt 0.01 s, RK4, 10 Hz history)", "compiled", "steps flown", "wall s", "steps/s", "x real time"]
    if jsb:
        hdr += ["/ c172p user loop", "/ c172p run()"]
    rows = []
    for label, w, steps, T, comp, why in rows1 + [slow]:
        r = [
            label + ("" if why == "duration" else f" [{why} at {T:.1f} s]"),
            str(comp),
            f"{steps:,}",
            f"{w:.3f}",
            f"{steps / w:,.0f}",
            f"{T / w:,.0f}",
        ]
        if jsb:
            r += [f"{steps / w / jsb['io']:.2f}x", f"{steps / w / jsb['bare']:.2f}x"]
        rows.append(r)
    if jsb:
        for k, name in (
            ("io", "JSBSim c172p from Python: set elevator, run(), read 5"),
            ("bare", "JSBSim c172p, bare run()"),
        ):
            rows.append(
                [
                    name,
                    "-",
                    f"{n:,}",
                    f"{n / jsb[k]:.3f}",
                    f"{jsb[k]:,.0f}",
                    f"{jsb[k] * DT:,.0f}",
                    f"{jsb[k] / jsb['io']:.2f}x",
                    f"{jsb[k] / jsb['bare']:.2f}x",
                ]
            )
    table(
        f"Warm process, {duration:.0f} s flights (best of {REPEAT}; slow path: {slow_T:.0f} s, one run); "
        f"load average {l0} -> {l1}",
        hdr,
        rows,
    )
    fast = [r for r in rows1]
    miss = [r[0] for r in fast if r[3] / r[1] < 1000 or (jsb and r[2] / r[1] < jsb["io"])]
    print(
        "  targets (>= 1,000x real time and >= the c172p user loop's steps/s): "
        + ("all met" if not miss else "MISSED by " + "; ".join(miss))
    )

    # ---- group 3: same airplane in both
    if jsbsim is not None:
        l0 = load()
        tw, ts, tres = textbook
        jw, rec = jsbsim_textbook(n)
        rw, _ = jsbsim_textbook(n, io=False)
        h = tres.history
        k = np.arange(1, len(h.t))  # 10 Hz samples after t = 0
        j = np.round(h.t[k] / DT).astype(int) - 1  # JSBSim step ending there
        da = np.max(np.abs(h.channels["alpha"][k] - rec[j, 0]))
        dV = np.max(np.abs(h.channels["V"][k] - rec[j, 3]))
        dh = np.max(np.abs(h.channels["altitude"][k] - rec[j, 4]))
        rows = [
            [
                "flightdyn compiled RK4 (trim, history included)",
                f"{tw:.3f}",
                f"{ts / tw:,.0f}",
                f"{duration / tw:,.0f}",
                f"{(ts / tw) / (n / jw):.2f}x",
            ],
            [
                "JSBSim from Python: set elevator, run(), read 5",
                f"{jw:.3f}",
                f"{n / jw:,.0f}",
                f"{duration / jw:,.0f}",
                "1.00x",
            ],
            [
                "JSBSim bare run()",
                f"{rw:.3f}",
                f"{n / rw:,.0f}",
                f"{duration / rw:,.0f}",
                f"{(n / rw) / (n / jw):.2f}x",
            ],
        ]
        table(
            f"navion-textbook in both, {duration:.0f} s, dt 0.01 (best of {REPEAT}); load average {l0} -> {load()}",
            ["run", "wall s", "steps/s", "x real time", "/ JSBSim user loop"],
            rows,
        )
        print(
            f"  same trajectory at the 10 Hz samples: max |d alpha| = {da:.1e} rad, |d V| = {dV:.1e} m/s, "
            f"|d h| = {dh:.1e} m"
        )

    # ---- group 4: fresh processes
    if a.no_fresh:
        return
    with tempfile.TemporaryDirectory() as tmp:
        l0 = load()
        fd = _flightdyn()
        sim = fd + ["simulate", "navion", "--duration", "60", "--out", tmp]
        cold = None
        if a.cold_cache:
            with tempfile.TemporaryDirectory() as cache:
                cold = wall(sim, env=dict(os.environ, FLIGHTDYN_CACHE_DIR=cache))
        # what-if: the same command ending in os._exit(0) after flushing (no interpreter
        # teardown of numpy, scipy, numba and the loaded kernels)
        no_teardown = (
            "import os, sys\nsys.argv = ['flightdyn', 'simulate', 'navion', '--duration', '60', "
            f"'--out', {tmp!r}]\nfrom flightdyn.cli import run\ntry:\n    run()\nfinally:\n"
            "    sys.stdout.flush(); sys.stderr.flush(); os._exit(0)"
        )
        runs = {
            "flightdyn simulate navion --duration 60": [wall(sim) for _ in range(5)],
            "  same, ending in os._exit(0): no teardown (what-if)": [
                wall([sys.executable, "-c", no_teardown]) for _ in range(5)
            ],
            "flightdyn --help": [wall(fd + ["--help"]) for _ in range(5)],
        }
        if jsbsim is not None:
            runs["python -c: JSBSim c172p, load + 6000 steps"] = [
                wall([sys.executable, "-c", JSBSIM_FRESH]) for _ in range(5)
            ]
        runs["python -c pass"] = [wall([sys.executable, "-c", "pass"]) for _ in range(5)]
        targets = {"flightdyn simulate navion --duration 60": 1.0, "flightdyn --help": 0.3}
        rows = []
        ref = runs.get("python -c: JSBSim c172p, load + 6000 steps")
        for name, ts in runs.items():
            rest = ts[1:]
            tgt = targets.get(name)
            rows.append(
                [
                    name,
                    f"{ts[0]:.3f}",
                    f"{min(rest):.3f}",
                    f"{statistics.median(rest):.3f}",
                    f"{min(rest) / min(ref[1:]):.2f}x" if ref else "-",
                    "-" if tgt is None else (f"< {tgt:g} s: " + ("met" if min(rest) < tgt else "MISSED")),
                ]
            )
        if cold is not None:
            rows.insert(1, ["  same, empty kernel cache (compiles the kernels)", f"{cold:.3f}", "-", "-", "-", "-"])
        table(
            f"Fresh processes (5 runs each; load average {l0} -> {load()})",
            ["command", "first s", "best of rest s", "median of rest s", "/ JSBSim fresh", "target"],
            rows,
        )

        ph, pw = phases(tmp)
        inside = sum(t for name, t in ph if not name.startswith("("))
        rows = [[name, f"{t:.3f}"] for name, t in ph]
        rows.append(
            [
                "interpreter start-up, shutdown (module teardown), process spawn: wall - the phases above",
                f"{pw - inside:.3f}",
            ]
        )
        rows.append(["process wall time (median of 3)", f"{pw:.3f}"])
        table(
            "Where a fresh `flightdyn simulate navion --duration 60` spends its time "
            "(phases inside one fresh process, median of 3)",
            ["phase", "s"],
            rows,
        )
        imp, tot, mods = importtime(tmp)
        table(
            f"python -X importtime of the same command: own import time by top-level package "
            f"(total {tot:.3f} s, inflated by the measurement)",
            ["package", "s"],
            [[k, f"{v:.3f}"] for k, v in imp[:12]],
        )
        print("  largest single modules (own time): " + ", ".join(f"{k} {v * 1e3:.0f} ms" for k, v in mods[:10]))


if __name__ == "__main__":
    main()
