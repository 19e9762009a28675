"""Independent runs in chunks, on this process or on a Dask cluster, gathered into one netCDF
file that survives a lost worker and resumes an interrupted study.

A study (a Monte Carlo, a sweep) is ``n`` independent items (runs, points) and a function
that computes the results of a chunk of them as an ``xarray.Dataset``; :func:`map_chunks`
runs the chunks, writes each finished one at once and gathers them (docs/scale.md, "On a
cluster").
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import sys
import time
import warnings
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .errors import InputError

#: what ``scheduler`` may be besides an address
SCHEDULERS = ("local", "serial")


def study_key(*parts: Any) -> str:
    """A hash of everything that defines a study: the name under which its results are stored and recognised.

    Parameters
    ----------
    *parts
        JSON-serialisable parts; numpy arrays by their bytes and shape.

    Returns
    -------
    str
        20 hexadecimal digits.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.distributed import study_key
    >>> study_key("navion", {"runs": 8}, np.zeros(3)) == study_key("navion", {"runs": 8}, np.zeros(3))
    True
    >>> len(study_key("navion"))
    20
    """
    h = hashlib.sha256()
    for p in parts:
        if isinstance(p, np.ndarray):
            h.update(np.ascontiguousarray(p).tobytes())
            h.update(str(p.shape).encode())
        else:
            h.update(json.dumps(p, sort_keys=True, default=str).encode())
    return h.hexdigest()[:20]


def check_scheduler(scheduler: str | None, option: str = "--scheduler") -> str | None:
    """Check a scheduler option.

    Parameters
    ----------
    scheduler : str or None
        None (the default), ``'local'``, ``'serial'`` or a Dask scheduler address
        (``tcp://HOST:PORT``, ``tls://...``, ``ucx://...``, ``inproc://...``).
    option : str, optional
        The option's name, for the error message.

    Returns
    -------
    str or None
        The scheduler.

    Raises
    ------
    flightdyn.errors.InputError
        For anything else.

    Examples
    --------
    >>> from flightdyn.distributed import check_scheduler
    >>> check_scheduler("tcp://10.0.0.5:8786")
    'tcp://10.0.0.5:8786'
    """
    if scheduler is None or scheduler in SCHEDULERS:
        return scheduler
    s = str(scheduler)
    if "://" in s and s.split("://", 1)[1]:
        return s
    raise InputError(
        file="argument",
        field=option,
        value=scheduler,
        expected="'local' (a cluster over this machine's cores), 'serial' (this process) or the address "
        "of a running Dask scheduler such as tcp://10.0.0.5:8786",
    )


def default_workers() -> int:
    """The number of worker processes of a local cluster: the cores this process may use.

    Returns
    -------
    int
        The environment variable ``FLIGHTDYN_WORKERS`` where set, else the cores.

    Raises
    ------
    flightdyn.errors.InputError
        For a ``FLIGHTDYN_WORKERS`` that is not a whole number 1 or more.
    """
    env = os.environ.get("FLIGHTDYN_WORKERS")
    if env:
        try:
            n = int(env)
        except ValueError:
            raise InputError(field="FLIGHTDYN_WORKERS", value=env, expected="a whole number of processes") from None
        if n < 1:
            raise InputError(field="FLIGHTDYN_WORKERS", value=env, expected="a whole number of processes, 1 or more")
        return n
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def _chunk_files(folder: Path) -> list[Path]:
    return sorted(folder.glob("chunk-*.nc")) if folder.is_dir() else []


def _local_files():
    """dask's synchronous scheduler while a file is read or written here: xarray then takes
    its local file lock even where a Dask client is the default scheduler (a notebook's),
    not a lock held on the cluster's scheduler (a round trip per variable)."""
    import dask

    return dask.config.set(scheduler="synchronous")


def _read(path: Path):
    import xarray as xr

    with _local_files(), xr.open_dataset(path, engine="scipy") as ds:
        return ds.load()


def _write(ds, path: Path) -> None:
    """Write atomically: a temporary file in the same folder, then a rename."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with _local_files():
        ds.to_netcdf(tmp, engine="scipy")
    os.replace(tmp, path)


class StudyFileWarning(UserWarning):
    """A study's output folder holds files it will replace or remove (another study's, or an
    unreadable one): said as it starts, not when it ends."""


def existing(out: Path, key: str, dim: str) -> tuple[Any, set[int]]:
    """What a previous run of a study left at its output file.

    A chunk of another study is removed, and a complete output of another study (or an
    unreadable file) is replaced when this study completes, each with a warning.

    Parameters
    ----------
    out : pathlib.Path
        The output file (its chunks in ``OUT.chunks/``).
    key : str
        The study's key (:func:`study_key`).
    dim : str
        The dimension of the items.

    Returns
    -------
    dataset : xarray.Dataset or None
        The complete output of this study, or None.
    done : set of int
        The items of its finished chunks.
    """
    out = Path(out)
    if out.is_file():
        try:
            ds = _read(out)
        except Exception as exc:  # a truncated or foreign file: say so, recompute
            why = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            warnings.warn(f"{out}: not a readable result file ({why}); it is replaced", StudyFileWarning, stacklevel=3)
        else:
            if ds.attrs.get("study") == key and int(ds.attrs.get("complete", 0)) == 1:
                return ds, set(int(i) for i in ds[dim].values)
            warnings.warn(
                f"{out} holds another study (key {ds.attrs.get('study')}, this one {key}); it is replaced "
                f"when this study completes",
                StudyFileWarning,
                stacklevel=3,
            )
    done: set[int] = set()
    for f in _chunk_files(out.with_suffix(".chunks")):
        try:
            ds = _read(f)
        except Exception:
            f.unlink(missing_ok=True)  # a chunk cut short (it cannot be: written then renamed)
            continue
        if ds.attrs.get("study") != key:
            warnings.warn(f"{f} belongs to another study; removed", StudyFileWarning, stacklevel=3)
            f.unlink(missing_ok=True)
            continue
        done.update(int(i) for i in ds[dim].values)
    return None, done


def split(items, chunk: int) -> list[np.ndarray]:
    """Consecutive chunks of at most ``chunk`` items.

    Parameters
    ----------
    items : iterable of int
        The items (sorted here).
    chunk : int
        The largest chunk.

    Returns
    -------
    list of ndarray

    Examples
    --------
    >>> from flightdyn.distributed import split
    >>> [c.tolist() for c in split([4, 0, 1, 2, 3], 2)]
    [[0, 1], [2, 3], [4]]
    """
    items = np.asarray(sorted(items), dtype=np.int64)
    return [items[k : k + chunk] for k in range(0, items.size, chunk)]


def default_chunk(n: int) -> int:
    """The items per chunk of a study of n items: about 16 chunks, 10 to 500 items each.

    Finer chunks cost a task and a file each; coarser ones balance badly and lose more to a
    dead worker.

    Parameters
    ----------
    n : int
        Number of items.

    Returns
    -------
    int

    Examples
    --------
    >>> from flightdyn.distributed import default_chunk
    >>> default_chunk(40), default_chunk(1000), default_chunk(100000)
    (10, 63, 500)
    """
    return int(min(500, max(10, math.ceil(n / 16))))


def worker_start_method() -> str:
    """How the worker processes of a local cluster start.

    ``"fork"`` on Linux where it is safe: the workers are copies of this process, with
    Python, numpy, numba, xarray and flightdyn already imported (a spawned worker starts a
    new interpreter and imports them all again, about a second of each worker's CPU before
    its first run).  It is safe while numba's threading layer has not started here, or is
    one that survives a fork (workqueue, TBB); GNU OpenMP does not (numba's documentation,
    "The Threading Layers"), so a process that has already run a parallel kernel on it
    spawns its workers.  Elsewhere, and where Dask's
    ``distributed.worker.multiprocessing-method`` is set to anything but its default
    ``"spawn"``, Dask's setting.

    Returns
    -------
    str
        ``"fork"``, ``"spawn"`` or ``"forkserver"``.
    """
    import dask

    configured = str(dask.config.get("distributed.worker.multiprocessing-method", "spawn"))
    if configured != "spawn" or not sys.platform.startswith("linux"):
        return configured
    import numba

    try:
        layer = numba.threading_layer()
    except ValueError:  # not started in this process
        return "fork"
    return "fork" if layer in ("workqueue", "tbb") else "spawn"


def _local_cluster(workers: int):
    """A local cluster of one-thread worker processes, started as :func:`worker_start_method` says."""
    import dask
    from distributed import LocalCluster

    method = worker_start_method()
    if method == "fork":
        # what a chunk's first run imports, so that the workers inherit it: the results'
        # xarray (which imports dask.array and pandas on its first dataset)
        import xarray  # noqa: F401

        try:
            import dask.array  # noqa: F401
        except ImportError:  # pragma: no cover - an installation without dask's array extras
            pass
    # the workers ignore SIGINT (a disposition they inherit, forked or spawned): a Ctrl-C at
    # the terminal reaches the whole process group, and it is this process that stops the
    # study, closing the cluster; the workers would only print their own tracebacks
    import signal
    import threading

    main = threading.current_thread() is threading.main_thread()
    old = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        with dask.config.set({"distributed.worker.multiprocessing-method": method}), warnings.catch_warnings():
            # Python 3.12 and later warn of any fork of a process with threads (the cluster's
            # event loop runs in one); the workers use none of this process's other threads
            warnings.filterwarnings("ignore", message=".*fork.*", category=DeprecationWarning)
            return LocalCluster(
                n_workers=workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=40,
            )
    finally:
        if main:
            signal.signal(signal.SIGINT, old)


def _client(scheduler: str, workers: int | None, timeout: float = 30.0):
    """A client of a local cluster started for the study, or of the scheduler at an address;
    (client, the cluster to close or None).  The client is not made dask's default
    scheduler: the chunks are submitted to it by name, and the chunk files written here
    then take xarray's local file lock, not a lock held on the scheduler (one round trip to
    the scheduler per variable written, most of a study's wall time on a running cluster)."""
    try:
        from distributed import Client
    except ImportError:  # pragma: no cover - a dependency of the package
        raise InputError(
            field="scheduler",
            value=scheduler,
            expected="dask.distributed installed (pip install 'dask[distributed]') for a Dask "
            "scheduler; or scheduler='serial'",
        ) from None
    if scheduler == "local":
        cluster = _local_cluster(workers or default_workers())
        return Client(cluster, set_as_default=False), cluster
    try:
        return Client(scheduler, timeout=timeout, set_as_default=False), None
    except OSError as exc:
        raise InputError(
            file="argument",
            field="--scheduler",
            value=scheduler,
            expected=f"the address of a running Dask scheduler (cannot connect: {exc})",
        ) from None


def map_chunks(
    fn: Callable,
    payload: Any,
    n: int,
    *,
    out: str | Path,
    key: str,
    dim: str = "run",
    chunk: int | None = None,
    scheduler: str | None = "serial",
    workers: int | None = None,
    retries: int = 2,
    progress: Callable[[int, int], None] | None = None,
    attrs: dict | None = None,
    keep_chunks: bool = False,
    connect_timeout: float = 30.0,
):
    """The results of items 0..n-1 of a study as one dataset, written to a netCDF file.

    ``map_chunks``

    * runs the chunks in this process (``scheduler="serial"``), on a local Dask cluster over
      the cores of the machine (``"local"``: a ``distributed.LocalCluster`` of one-thread
      worker processes) or on any running cluster (``"tcp://HOST:PORT"``), with retries of
      failed tasks (Dask's ``retries``; a task whose worker dies is rescheduled by the
      scheduler on another worker);
    * writes every finished chunk at once, from the client, as its own netCDF file in the
      folder ``OUT.chunks/`` next to the output file (written to a temporary name and
      renamed, so a file is whole or absent): a worker that dies, or a client that is
      stopped, loses no finished chunk;
    * on a second run with the same output file, reads what is there: a complete output of
      the same study (the same ``key``) is returned as it is, and finished chunks of an
      interrupted run are kept, only the missing items computed;
    * gathers the chunks into one dataset ordered by item and writes it as ``OUT`` (netCDF,
      scipy engine), then removes the chunk folder.

    Results do not depend on the scheduler, the number of workers or the chunking (each
    item is computed on its own: :func:`flightdyn.batch.simulate_batch` flies each member
    independently), so the serial and the distributed outputs are identical (tested).

    Parameters
    ----------
    fn : callable
        ``fn(payload, items, threads) -> xarray.Dataset``: the results of a chunk of items
        along ``dim`` (its coordinate the item numbers); ``threads`` is None in this
        process, 1 on a worker.
    payload : object
        What ``fn`` needs (picklable: it is sent to the workers).
    n : int
        Number of items.
    out : str or pathlib.Path
        The output file.
    key : str
        The study's key (:func:`study_key`), a hash of everything that defines it.
    dim : str, optional
        The dimension of the items.
    chunk : int or None, optional
        Items per chunk; :func:`default_chunk` by default.
    scheduler : str or None, optional
        ``'serial'``, ``'local'`` (``workers`` processes, default one per core) or an
        address; None: ``'local'`` when there are at least two chunks to compute and two
        cores, else ``'serial'``.
    workers : int or None, optional
        Worker processes of a local cluster.
    retries : int, optional
        Retries of a failed task on a cluster.
    progress : callable, optional
        ``progress(done, n)`` after each chunk (reused items count as done).
    attrs : dict, optional
        Attributes of the output file.
    keep_chunks : bool, optional
        Leave the chunk files once the study is gathered.
    connect_timeout : float, optional
        How long to try a scheduler's address [s].

    Returns
    -------
    dataset : xarray.Dataset
        Every item's results, ordered by item.
    info : dict
        ``computed`` (items computed now), ``reused`` (items read from a previous run),
        ``chunks``, ``scheduler``, ``workers``, ``seconds``.

    Raises
    ------
    flightdyn.errors.InputError
        For a bad scheduler, number of items, chunk or retries.

    Examples
    --------
    >>> import tempfile
    >>> import numpy as np, xarray as xr
    >>> from flightdyn.distributed import map_chunks
    >>> def squares(payload, items, threads):
    ...     return xr.Dataset({"y": ("run", items.astype(float) ** 2)}, coords={"run": items})
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     ds, info = map_chunks(squares, None, 25, out=f"{folder}/squares.nc", key="squares", chunk=10)
    ...     again, info2 = map_chunks(squares, None, 25, out=f"{folder}/squares.nc", key="squares", chunk=10)
    >>> ds["y"].values[:4].tolist(), info["chunks"], info2["reused"]
    ([0.0, 1.0, 4.0, 9.0], 3, 25)
    """
    import xarray as xr

    t0 = time.perf_counter()
    scheduler = check_scheduler(scheduler)
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise InputError(field="runs", value=n, expected="a whole number of runs, 1 or more")
    if retries < 0:
        raise InputError(field="retries", value=retries, expected="0 or more")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    folder = out.with_suffix(".chunks")
    complete, done = existing(out, key, dim)
    info = {"computed": 0, "reused": 0, "chunks": 0, "scheduler": "none", "workers": 0, "seconds": 0.0}
    if complete is not None:
        info.update(reused=n, seconds=time.perf_counter() - t0)
        if progress:
            progress(n, n)
        return complete, info
    done &= set(range(n))
    todo = sorted(set(range(n)) - done)
    chunk = default_chunk(n) if chunk is None else int(chunk)
    if chunk < 1:
        raise InputError(field="chunk", value=chunk, expected="a whole number of items per chunk, 1 or more")
    jobs = split(todo, chunk)
    info["reused"] = len(done)
    info["chunks"] = len(jobs)
    if scheduler is None:
        scheduler = "local" if len(jobs) >= 2 and (workers or default_workers()) >= 2 else "serial"
    info["scheduler"] = scheduler
    count = len(done)
    if progress:
        progress(count, n)
    if jobs:
        folder.mkdir(parents=True, exist_ok=True)

    kept: dict[Path, Any] = {}  # the chunks computed here, gathered without reading them back

    def store(items, ds):
        nonlocal count
        ds = ds.assign_attrs(study=key, **(attrs or {}))
        path = folder / f"chunk-{int(items[0]):08d}-{int(items[-1]):08d}.nc"
        _write(ds, path)
        kept[path] = ds
        count += len(items)
        info["computed"] += len(items)
        if progress:
            progress(count, n)

    if jobs and scheduler == "serial":
        info["workers"] = 1
        for items in jobs:
            store(items, fn(payload, items, None))
    elif jobs:
        try:
            client, cluster = _client(scheduler, workers, connect_timeout)
        except InputError:
            try:
                folder.rmdir()  # made for this run's chunks; nothing in it
            except OSError:
                pass
            raise
        try:
            from distributed import as_completed

            info["workers"] = len(client.scheduler_info().get("workers", {}))
            futures = {
                client.submit(
                    fn, payload, items, 1, retries=retries, pure=False, key=f"flightdyn-{key}-{int(items[0])}"
                ): items
                for items in jobs
            }
            for fut in as_completed(futures, loop=client.loop):
                store(futures[fut], fut.result())
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    parts = [kept[f] if f in kept else _read(f) for f in _chunk_files(folder)]
    ds = xr.concat(parts, dim=dim, combine_attrs="override") if len(parts) > 1 else parts[0]
    said = [str(p.attrs["errors"]) for p in parts if p.attrs.get("errors")]
    ds.attrs["errors"] = "\n".join(said)[:8000]  # what each chunk said about its failed items, a line each
    _, first = np.unique(ds[dim].values, return_index=True)
    ds = ds.isel({dim: np.sort(first)}).sortby(dim)
    got = ds[dim].values
    if got.size != n or not np.array_equal(got, np.arange(n)):
        missing = sorted(set(range(n)) - set(int(i) for i in got))
        raise RuntimeError(f"the gathered results miss {len(missing)} of {n} items (first: {missing[:5]})")
    ds.attrs.update(attrs or {})
    ds.attrs.update(study=key, complete=1)
    _write(ds, out)
    if not keep_chunks:
        for f in _chunk_files(folder):
            f.unlink(missing_ok=True)
        try:
            folder.rmdir()
        except OSError:
            pass
    info["seconds"] = time.perf_counter() - t0
    return ds, info
