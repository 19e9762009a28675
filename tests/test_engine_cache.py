"""The compiled kernels are cached once per installation: a later process loads them
instead of compiling, the cache does not grow run after run, and a read-only cache
location falls back to a writable one."""

import json
import os
import subprocess
import sys
from pathlib import Path

PROBE = r"""
import json, numba
import flightdyn as fd
from flightdyn.engine import core
ac = fd.load_aircraft("navion")
r = fd.simulate(ac, duration=2.0, trim={"speed": 53.64, "altitude": 1000.0}, output_rate=10.0)
s = core.rk4.stats
print(json.dumps({"hits": sum(s.cache_hits.values()), "misses": sum(s.cache_misses.values()),
                  "dir": numba.config.CACHE_DIR, "compiled": r.compiled}))
"""


def _run(code, env=None):
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def _files(folder):
    return sorted(p.name for p in Path(folder).rglob("*") if p.is_file())


def test_a_second_process_loads_the_kernels_from_the_cache():
    _run(PROBE)  # compiles only if this installation has never run it
    second = _run(PROBE)
    assert second["compiled"] and second["hits"] == 1 and second["misses"] == 0
    files = _files(second["dir"])
    third = _run(PROBE)
    assert third["misses"] == 0
    added = set(_files(third["dir"])) - set(files)
    assert not added, added  # nothing added run after run


def test_cache_folder_is_versioned_and_falls_back_when_not_writable(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    env = dict(os.environ, FLIGHTDYN_CACHE_DIR=str(ro))
    env.pop("NUMBA_CACHE_DIR", None)
    code = (
        "import json, numba, flightdyn.engine as e; "
        "print(json.dumps({'dir': numba.config.CACHE_DIR, 'wanted': str(e.cache_dir())}))"
    )
    try:
        got = _run(code, env)
    finally:
        ro.chmod(0o700)
    assert Path(got["wanted"]).parent == ro
    assert Path(got["wanted"]).name.startswith("kernels-")
    if os.geteuid() != 0:  # root can write anywhere: the fallback is then not needed
        assert not got["dir"].startswith(str(ro))
    assert os.access(got["dir"], os.W_OK)


NOTE = r"""
import sys, numba
from flightdyn.cli import _first_run_note
_first_run_note("simulate")
from flightdyn.engine.models import isa
print(numba.config.CACHE_DIR)
isa(1000.0 if sys.argv[1] == "float" else 1000)  # an int altitude: a specialisation of its own
"""


def test_a_run_says_when_it_compiles_a_kernel_and_not_when_it_loads_one(tmp_path):
    """An empty kernel cache (a new installation): a flying command says on stderr that it
    compiles the kernels, which one first, and where they will be kept; the same kernel
    loaded from the cache: silence; a new specialisation of a cached kernel (a kind of model
    this installation has not flown): said again."""
    env = dict(os.environ, FLIGHTDYN_CACHE_DIR=str(tmp_path / "empty"))
    env.pop("NUMBA_CACHE_DIR", None)
    said = []
    for kind in ("float", "float", "int"):
        out = subprocess.run([sys.executable, "-c", NOTE, kind], capture_output=True, text=True, env=env, timeout=300)
        assert out.returncode == 0, out.stderr
        folder = out.stdout.strip()
        assert folder.startswith(str(tmp_path / "empty"))
        said.append(out.stderr)
    first, again, new = said
    assert "simulate compiles the flight engine's kernels" in first
    assert "engine.models.isa first" in first and folder in first
    assert "compiles" not in again
    assert "engine.models.isa first" in new
