"""The compiled engine: every aircraft as data, one compiled executive.

Each model of an aircraft (aerodynamics, mass, propulsion, atmosphere, wind, configuration
schedule, controllers) is its parameters, packed into flat arrays by the model's own class
(:mod:`flightdyn.engine.pack` assembles them), plus one arithmetic-only kernel
(:mod:`.models`, :mod:`.control`); :mod:`.core` composes the kernels into the right-hand
side and runs the RK4 loop.  The same kernels serve the batched evaluations of trim and
linearisation (:func:`flightdyn.dynamics.evaluate`), so every equation exists once.

Kernels are compiled once per installation and cached on disk in a user cache folder
(``$FLIGHTDYN_CACHE_DIR``, else ``$XDG_CACHE_HOME/flightdyn`` or ``~/.cache/flightdyn``),
in a sub-folder named after the package version and a hash of the kernel sources, so a
changed kernel never loads a stale cache and the cache does not grow run after run (folders
of other versions unused for 30 days are removed); a read-only installation runs as well.  ``NUMBA_CACHE_DIR``, when set, wins.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

#: the sources of the kernels: a function numba caches is checked against its own file only,
#: and the loops inline kernels of the others (the lane engine those of core, models and
#: batch), so the cache folder is named after all of them
_KERNEL_FILES = (
    "layout.py",
    "models.py",
    "control.py",
    "core.py",
    "ground.py",
    "refs.py",
    "batch.py",
    "lanes.py",
)


def _kernel_hash() -> str:
    here = Path(__file__).parent
    h = hashlib.sha1()
    for name in _KERNEL_FILES + ("../atmosphere.py",):
        try:
            h.update((here / name).read_bytes())
        except OSError:
            pass
    return h.hexdigest()[:12]


def user_cache_root() -> Path:
    """The package's user cache folder: ``$FLIGHTDYN_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/flightdyn``, else ``~/.cache/flightdyn`` (not created here)."""
    root = os.environ.get("FLIGHTDYN_CACHE_DIR")
    if root:
        return Path(root)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return Path(xdg) / "flightdyn" if xdg else Path.home() / ".cache" / "flightdyn"


def cache_dir() -> Path:
    """The folder the compiled kernels are cached in (created on first use)."""
    from .. import __version__

    return user_cache_root() / f"kernels-{__version__}-{_kernel_hash()}"


def _setup_cache() -> None:
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    import numba

    target = cache_dir()
    try:
        target.mkdir(parents=True, exist_ok=True)
        probe = target / ".write-test"
        probe.write_text("ok")
        probe.unlink()
        os.utime(target)  # the folder's time says when a process last used it
        # kernels of other versions or sources unused for 30 days are stale: remove them (best
        # effort; a second installation in use keeps its own folder)
        import time

        for old in target.parent.glob("kernels-*"):
            if old != target and old.is_dir() and time.time() - old.stat().st_mtime > 30 * 86400:
                shutil.rmtree(old, ignore_errors=True)
    except OSError:
        target = (
            Path(tempfile.gettempdir()) / f"flightdyn-{os.getuid() if hasattr(os, 'getuid') else 'user'}" / target.name
        )
        target.mkdir(parents=True, exist_ok=True)
    numba.config.CACHE_DIR = str(target)  # type: ignore[attr-defined]  # set at run time by numba's config


_announced: list[Callable[[str], None]] = []


def announce_compilation(say: Callable[[str], None]) -> None:
    """Call ``say(kernel)`` once in this process, when one of flightdyn's kernels starts to
    compile (not when it loads from the cache): a new installation, a changed engine, or a
    kind of model whose kernels this installation has not compiled yet (a controller, a
    table, a point mass: each its own specialisation of the loops, up to a minute).

    It listens to numba's ``"numba:compile"`` event, which numba raises only on a cache miss
    (numba's documentation, "Event API").  Worker processes forked after the call inherit
    the listener and say it in their own process.

    Parameters
    ----------
    say : callable
        Called with the kernel's name (``module.function``); later calls of
        ``announce_compilation`` replace it.
    """
    from numba.core import event

    first = not _announced
    _announced[:] = [say]
    if not first:
        return

    class _FirstCompile(event.Listener):
        done = False

        def on_start(self, ev) -> None:
            fn = getattr(ev.data.get("dispatcher"), "py_func", None)
            module = getattr(fn, "__module__", "") or ""
            if fn is not None and not self.done and module.startswith("flightdyn."):
                self.done = True
                _announced[0](f"{module.removeprefix('flightdyn.')}.{fn.__name__}")

        def on_end(self, ev) -> None:
            pass

    event.register("numba:compile", _FirstCompile())


_setup_cache()
