"""Start-up time of the command line (issue "One compiled engine", start-up part: `flightdyn --help`
under 0.3 s).

    python benchmarks/startup.py [--runs N]

Times each command in fresh processes (one `subprocess.run` per run, output discarded; the
first run of each is a warm-up, not counted) and prints the best and the median wall time:
`flightdyn --help`, `flightdyn simulate --help`, `python -c "import flightdyn"` and, for
comparison, `python -c pass` (the interpreter alone) and `import typer` plus its rich help
renderer (the floor of any typer help screen).  The console script next to this Python is
used when there is one, else `python -c "from flightdyn.cli import run; run()"`.
The subprocesses inherit the environment: `PYTHONPATH=/path/to/other/src` times another
checkout with the same interpreter.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path


def _flightdyn() -> list[str]:
    script = Path(sys.executable).with_name("flightdyn" + (".exe" if os.name == "nt" else ""))
    if script.exists() and not os.environ.get("PYTHONPATH"):
        return [str(script)]
    # with PYTHONPATH set, go through the interpreter so that the other checkout is used
    # (the console script does the same import)
    return [sys.executable, "-c", "from flightdyn.cli import run; run()"]


def cases() -> list[tuple[str, list[str]]]:
    fd = _flightdyn()
    py = sys.executable
    return [
        ("flightdyn --help", fd + ["--help"]),
        ("flightdyn simulate --help", fd + ["simulate", "--help"]),
        ('python -c "import flightdyn"', [py, "-c", "import flightdyn"]),
        ('python -c "import typer, typer.rich_utils"', [py, "-c", "import typer, typer.rich_utils"]),
        ("python -c pass", [py, "-c", "pass"]),
    ]


def timeit(cmd: list[str], runs: int) -> tuple[float, float]:
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # warm-up
    ts = []
    for _ in range(runs):
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        ts.append(time.perf_counter() - t0)
        if proc.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} exited with {proc.returncode}")
    return min(ts), statistics.median(ts)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=20, help="timed runs per command (default 20)")
    args = ap.parse_args()
    rows = [(name, *timeit(cmd, args.runs)) for name, cmd in cases()]
    w = max(len(r[0]) for r in rows)
    print(f"fresh processes, {args.runs} runs each (after one warm-up); {sys.executable}")
    print(f"{'command':<{w}}  {'best':>8}  {'median':>8}")
    for name, best, med in rows:
        print(f"{name:<{w}}  {best:7.3f}s  {med:7.3f}s")


if __name__ == "__main__":
    main()
