"""Studies on a Dask cluster (flightdyn.distributed.map_chunks through flightdyn.montecarlo):
two LocalCluster workers give the serial result exactly; a worker killed mid-run loses no
finished chunk and the study completes with the same result; an interrupted study resumes
with only its missing runs; a finished one is read, not recomputed."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from flightdyn.errors import InputError
from flightdyn.montecarlo import prepare_study, run_montecarlo

DISP = (
    "mass.mass: {normal: {std: 4 %}}\nmass.Iyy: {normal: {std: 8 %}}\n"
    "initial.trim.speed: {uniform: {low: -5 %, high: +5 %}}\nwind.east: {normal: {std: 3 m/s}}\n"
    "correlation:\n  - [mass.mass, mass.Iyy, 0.6]\n"
)
RUNS, CHUNK = 24, 3


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    d = tmp_path_factory.mktemp("disp") / "disp.yaml"
    d.write_text(DISP)
    return prepare_study("navion", d, scenario="navion-scenario", runs=RUNS, seed=9, duration=3.0)


@pytest.fixture(scope="module")
def serial(study, tmp_path_factory):
    return run_montecarlo(study, out=tmp_path_factory.mktemp("serial"), scheduler="serial", chunk=CHUNK).dataset


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40)
    client = Client(c)
    yield c, client
    client.close()
    c.close()


def same(a, b):
    assert set(a.variables) == set(b.variables)
    for v in a.variables:
        assert np.array_equal(a[v].values, b[v].values, equal_nan=True), v


def test_two_workers_give_the_serial_result_exactly(study, serial, cluster, tmp_path):
    c, _ = cluster
    res = run_montecarlo(study, out=tmp_path, scheduler=c.scheduler_address, chunk=CHUNK)
    assert res.info["scheduler"] == c.scheduler_address and res.info["workers"] == 2
    assert res.info["computed"] == RUNS
    same(res.dataset, serial)
    # another chunking, the same runs
    res = run_montecarlo(study, out=tmp_path / "other", scheduler="serial", chunk=7)
    same(res.dataset, serial)


def test_a_killed_worker_loses_no_finished_chunk(study, serial, cluster, tmp_path):
    """One of the two workers is killed (SIGKILL) once the first chunk is stored: the chunks
    stored before stay as they were (not rewritten), the killed worker's chunk is computed
    again elsewhere, and the gathered study equals the serial one."""
    c, client = cluster
    pids = client.run(os.getpid)
    before: dict = {}
    folder = tmp_path / "montecarlo.chunks"

    def progress(done, n):
        if done and not before:
            for f in folder.glob("chunk-*.nc"):
                before[f.name] = f.stat().st_mtime_ns
            assert done < n  # mid-run
            os.kill(sorted(pids.values())[-1], signal.SIGKILL)

    res = run_montecarlo(
        study, out=tmp_path, scheduler=c.scheduler_address, chunk=CHUNK, progress=progress, keep_chunks=True
    )
    assert before
    for name, mtime in before.items():
        assert (folder / name).stat().st_mtime_ns == mtime
    assert res.info["computed"] == RUNS  # every run stored once
    same(res.dataset, serial)
    # the nanny brings the worker back for the next test
    deadline = time.time() + 60
    while len(client.scheduler_info()["workers"]) < 2 and time.time() < deadline:
        time.sleep(0.5)


class Stop(Exception):
    pass


def test_an_interrupted_study_resumes_with_its_missing_runs(study, serial, tmp_path):
    def interrupt(done, n):
        if done >= 2 * CHUNK:
            raise Stop

    with pytest.raises(Stop):
        run_montecarlo(study, out=tmp_path, scheduler="serial", chunk=CHUNK, progress=interrupt)
    assert len(list((tmp_path / "montecarlo.chunks").glob("chunk-*.nc"))) == 2
    res = run_montecarlo(study, out=tmp_path, scheduler="serial", chunk=CHUNK)
    assert res.info["reused"] == 2 * CHUNK and res.info["computed"] == RUNS - 2 * CHUNK
    same(res.dataset, serial)
    assert not (tmp_path / "montecarlo.chunks").exists()
    again = run_montecarlo(study, out=tmp_path, scheduler="serial", chunk=CHUNK)
    assert again.info["computed"] == 0 and again.info["reused"] == RUNS
    same(again.dataset, serial)


@pytest.mark.parametrize("scheduler", ["serial", "local"])
def test_ctrl_c_stops_a_study_with_code_130_and_keeps_its_chunks(scheduler, tmp_path):
    """A Ctrl-C at the terminal (SIGINT to the whole process group, workers included) once a
    chunk is written: exit code 130, 'aborted' and how to resume on stderr, no worker's
    traceback; the finished chunks stay, and the same command resumes from them."""
    exe = os.path.join(os.path.dirname(sys.executable), "flightdyn")
    cmd = [exe, "montecarlo", "navion", "-d", "navion-dispersions", "-s", "navion-scenario"]
    cmd += ["--runs", "400", "--duration", "5", "--chunk", "10", "--out", str(tmp_path), "--scheduler", scheduler]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    chunks = tmp_path / "montecarlo.chunks"
    t0 = time.time()
    while not (chunks.exists() and any(chunks.glob("chunk-*.nc"))) and time.time() - t0 < 120:
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert "aborted" in err and "resumes" in err and "Traceback" not in err, err
    kept = len(list(chunks.glob("chunk-*.nc")))
    assert 1 <= kept < 40
    done = subprocess.run(cmd[:-2] + ["--scheduler", "serial", "--json"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    import json

    assert json.loads(done.stdout)["resumed"] == 10 * kept


def test_another_study_in_the_same_file_is_not_taken_for_this_one(study, tmp_path):
    from dataclasses import replace

    run_montecarlo(study, out=tmp_path, scheduler="serial")
    other = replace(study, key=study.key + "x", values=study.values * 1.0)
    with pytest.warns(UserWarning, match="holds another study"):
        res = run_montecarlo(other, out=tmp_path, scheduler="serial")
    assert res.info["computed"] == RUNS


def test_the_command_line_says_at_once_that_it_replaces_another_study(tmp_path):
    """The warnings about another study's files reach the user as the study starts (the CLI
    silences the library's other Python warnings): another study's output, an unreadable
    file."""
    exe = os.path.join(os.path.dirname(sys.executable), "flightdyn")
    cmd = [exe, "montecarlo", "navion", "-d", "navion-dispersions", "-s", "navion-scenario", "--runs", "8"]
    cmd += ["--duration", "1", "--scheduler", "serial", "--out", str(tmp_path), "--json", "--seed"]
    said = []
    for seed, garble in (("1", False), ("2", False), ("2", True)):
        if garble:
            (tmp_path / "montecarlo.nc").write_text("garbage")
        p = subprocess.run(cmd + [seed], capture_output=True, text=True, timeout=300)
        assert p.returncode == 0, p.stderr
        said.append(p.stderr)
    assert "warning" not in said[0]
    assert "holds another study" in said[1] and "replaced when this study completes" in said[1]
    assert "not a readable result file" in said[2] and said[2].count("\n") <= 3


def test_a_bad_scheduler_is_named(tmp_path):
    from flightdyn.distributed import check_scheduler

    with pytest.raises(InputError, match="address of a running Dask scheduler"):
        check_scheduler("10.0.0.5:8786")
    assert check_scheduler("tcp://10.0.0.5:8786") == "tcp://10.0.0.5:8786"
    from flightdyn.distributed import map_chunks

    with pytest.raises(InputError, match="cannot connect"):
        map_chunks(
            lambda p, i, t: None,
            None,
            4,
            out=tmp_path / "x.nc",
            key="k",
            scheduler="tcp://127.0.0.1:1",
            chunk=2,
            connect_timeout=2.0,
        )
    assert not (tmp_path / "x.chunks").exists()  # no empty chunk folder left behind


def test_a_sweep_on_two_workers_equals_the_serial_sweep_and_resumes(cluster, tmp_path):
    """flightdyn sweep's rows as Dask tasks (each finished row stored at once) give the
    forked / serial map bitwise, a failed trim included; the same sweep again reads its rows."""
    from flightdyn.morphing import sweep as S

    c, _ = cluster
    ac = S.base_aircraft()
    ib = np.radians([-30.0, 0.0, 15.0, 30.0])
    ob = np.radians([-30.0, 0.0, 30.0])
    ref = S.sweep_map("symmetric", ib, ob, ac=ac, workers=1)
    store = tmp_path / "rows.nc"
    m = S.sweep_map("symmetric", ib, ob, ac=ac, scheduler=c.scheduler_address, rows_file=store)
    for n in S.MAPS:
        np.testing.assert_array_equal(m.maps[n], ref.maps[n], err_msg=n)
    np.testing.assert_array_equal(m.trim_speed, ref.trim_speed)
    assert m.failed == ref.failed and len(m.failed) >= 1 and store.is_file()
    calls = []
    again = S.sweep_map(
        "symmetric", ib, ob, ac=ac, scheduler="serial", rows_file=store, progress=lambda k, n: calls.append(k)
    )
    np.testing.assert_array_equal(again.trim_speed, ref.trim_speed)
    assert calls[-1] == ib.size * ob.size


LOCAL_SCRIPT = """
import sys, numpy as np, numba
from flightdyn.distributed import worker_start_method
from flightdyn.montecarlo import prepare_study, run_montecarlo
study = prepare_study("navion", sys.argv[1], scenario="navion-scenario", runs=12, seed=9, duration=2.0)
before = worker_start_method()
local = run_montecarlo(study, out=sys.argv[2] + "/local", scheduler="local", workers=2, chunk=3)
serial = run_montecarlo(study, out=sys.argv[2] + "/serial", scheduler="serial", chunk=5)  # numba threads start here
a, b = local.dataset, serial.dataset
same = set(a.variables) == set(b.variables) and all(
    np.array_equal(a[v].values, b[v].values, equal_nan=True) for v in a.variables
)
print(before, local.info["workers"], same, numba.threading_layer(), worker_start_method())
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="forked workers: Linux only")
def test_a_local_cluster_forks_its_workers_while_that_is_safe_and_gives_the_serial_result(tmp_path):
    """A fresh process (the command line's) forks its workers, which inherit its imports;
    the results equal the serial ones exactly; once numba's threads run on a layer that does
    not survive a fork (GNU OpenMP), a cluster spawns its workers."""
    d = tmp_path / "disp.yaml"
    d.write_text(DISP)
    r = subprocess.run(
        [sys.executable, "-c", LOCAL_SCRIPT, str(d), str(tmp_path)], capture_output=True, text=True, timeout=600
    )
    assert r.returncode == 0, r.stderr
    before, workers, same, layer, after = r.stdout.split()
    assert before == "fork" and workers == "2" and same == "True"
    assert after == ("fork" if layer in ("workqueue", "tbb") else "spawn")
