"""Helpers shared by the CLI commands: JSON output, quantity and value-list parsing, output folders."""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import typer

# numpy and the unit registry (pint) are imported on first use, not with the command modules:
# `flightdyn X --help` needs neither


def quantity(text: str | None, dimension: str, name: str, default_unit: str | None = None) -> float | None:
    """Parse an option value that may carry a unit; ``None`` passes through."""
    if text is None:
        return None
    from ..units import parse_cli_quantity

    return parse_cli_quantity(str(text), dimension, name, default_unit)


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
#: a value list may not name more points than this (a typo in a range step, not a sweep)
MAX_POINTS = 1000


def quantity_list(text: str, dimension: str, name: str, default_unit: str | None = None) -> list[float]:
    """Parse a list of values for a sweep, SI out: ``'4'``, ``'0,2,4'``, ``'0:10:2'`` (A to B in
    steps of STEP, B included when the steps land on it), or a mix (``'-4:4:2,8,12'``).

    A unit may follow any value or range (``'0.05 rad'``, ``'0:10:2 deg'``); one written on
    the last item applies to every item written without one (``'0,2,4deg'``), else
    ``default_unit`` does.  A bad item is an :class:`InputError` naming the option and the item.
    """
    import re

    from ..errors import InputError

    item = re.compile(rf"^\s*({_NUMBER})(?:\s*:\s*({_NUMBER})\s*:\s*({_NUMBER}))?\s*(.*?)\s*$")
    tokens = [t for t in str(text).replace(";", ",").split(",") if t.strip()]
    if not tokens:
        raise InputError(
            file="argument",
            field=name,
            value=text,
            expected="at least one value (a list such as 0,2,4 or a range A:B:STEP such as 0:10:2)",
        )
    parsed = [item.match(t) for t in tokens]
    last = parsed[-1]
    inherited = last.group(4) if last is not None and last.group(4) else default_unit
    out: list[float] = []
    for tok, m in zip(tokens, parsed):
        if m is None:  # not a number (or range) with a unit: the unit parser says why
            out.append(quantity(tok.strip(), dimension, name, default_unit))
            continue
        unit = m.group(4) or inherited

        def si(number: str) -> float:
            return quantity(f"{number} {unit}" if unit else number, dimension, name)

        if m.group(2) is None:
            if m.group(4):  # the item as written, so a wrong unit is named as typed
                out.append(quantity(tok.strip(), dimension, name))
            else:
                out.append(si(m.group(1)))
            continue
        a, b = float(m.group(1)), float(m.group(2))
        step = float(m.group(3))
        if step == 0.0 or (b - a) * step < 0.0:
            raise InputError(
                file="argument",
                field=name,
                value=tok.strip(),
                expected=f"a range A:B:STEP whose STEP is non-zero and goes from A towards B "
                f"(e.g. {m.group(1)}:{m.group(2)}:{abs(step) or 1:g} or "
                f"{m.group(2)}:{m.group(1)}:-{abs(step) or 1:g})",
            )
        n = int(math.floor((b - a) / step + 1e-9)) + 1
        if len(out) + n > MAX_POINTS:
            raise InputError(
                file="argument",
                field=name,
                value=tok.strip(),
                expected=f"at most {MAX_POINTS} values in all (this range alone has {n}; a larger STEP?)",
            )
        lo, hi, d = si(m.group(1)), si(m.group(2)), si(m.group(3)) - si("0")
        pts = [lo + k * d for k in range(n)]
        if abs(pts[-1] - hi) <= 1e-9 * max(abs(d), abs(hi)):
            pts[-1] = hi  # B itself, not B plus round-off
        out.extend(pts)
    if len(out) > MAX_POINTS:
        raise InputError(file="argument", field=name, value=text, expected=f"at most {MAX_POINTS} values")
    return out


def output_folder(path: str | Path, option: str = "--out") -> Path:
    """The folder a command writes into, created with its parents; an :class:`InputError`
    (exit code 2) before any work when it is an existing file, sits under a file, cannot be
    created or is not writable.  Every command that writes files calls this first."""
    import os

    from ..errors import InputError

    p = Path(path)
    if p.exists() and not p.is_dir():
        raise InputError(
            file="argument",
            field=option,
            value=str(p),
            expected="a folder to write into (this is an existing file; the folder is created "
            "with its parents when missing)",
        )
    blocker = next((a for a in p.absolute().parents if a.exists() and not a.is_dir()), None)
    if blocker is not None:
        raise InputError(
            file="argument",
            field=option,
            value=str(p),
            expected=f"a folder that can be created ({blocker} is a file, not a folder)",
        )
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(
            file="argument",
            field=option,
            value=str(p),
            expected=f"a folder that can be created ({exc.strerror or exc})",
        ) from None
    if not os.access(p, os.W_OK | os.X_OK):
        raise InputError(
            file="argument",
            field=option,
            value=str(p),
            expected="a folder this user may write into (no write permission)",
        )
    return p


def output_file(path: str | Path, option: str) -> Path:
    """A file a command writes (``--plot FILE``): its folder made by :func:`output_folder`,
    an :class:`InputError` when the path is an existing folder."""
    from ..errors import InputError

    p = Path(path)
    if p.is_dir():
        raise InputError(
            file="argument",
            field=option,
            value=str(p),
            expected="a file name (this is a folder), e.g. " + str(p / "plot.png"),
        )
    output_folder(p.parent if str(p.parent) else ".", option)
    return p


def _jsonable(obj: Any):
    """:func:`flightdyn.results.jsonable` (imported when first used: the CLI starts faster)."""
    from ..results import jsonable

    return jsonable(obj)


def echo_json(obj: Any) -> None:
    """Print ``obj`` as JSON (numpy arrays become lists, non-finite floats null)."""
    typer.echo(json.dumps(_jsonable(obj), indent=2))


def console():
    """A rich console; when the output is not a terminal (a pipe, a file) it is wide enough
    that matrices and tables are never cut to '...'."""
    import sys
    from rich.console import Console

    return Console() if sys.stdout.isatty() else Console(width=250)


class recorded_warnings:
    """``with recorded_warnings() as said:`` collects the texts of the UserWarnings raised in
    the block (in order, each once) into the list ``said``; the CLI otherwise silences the
    library's Python warnings (``main``), and each command prints them its own way."""

    def __enter__(self) -> list[str]:
        import warnings

        self._ctx = warnings.catch_warnings(record=True)
        self._caught = self._ctx.__enter__()
        warnings.simplefilter("always", UserWarning)
        self.said: list[str] = []
        return self.said

    def __exit__(self, *exc) -> bool:
        self._ctx.__exit__(*exc)
        texts = (str(w.message) for w in self._caught if issubclass(w.category, UserWarning))
        self.said.extend(t for t in dict.fromkeys(texts) if t not in self.said)
        return False


class live_warnings:
    """``with live_warnings():`` prints each warning of the category ``category`` (by default
    :class:`flightdyn.distributed.StudyFileWarning`) raised in the block as a ``warning:`` line
    on stderr when it is raised, each text once: for long work whose warnings matter before it
    ends (a study about to replace another study's files)."""

    def __init__(self, category: type[Warning] | None = None) -> None:
        self.category = category

    def __enter__(self) -> None:
        import warnings

        if self.category is None:
            from ..distributed import StudyFileWarning

            self.category = StudyFileWarning
        category = self.category
        self._ctx = warnings.catch_warnings()
        self._ctx.__enter__()
        warnings.filterwarnings("always", category=category)
        shown: set[str] = set()
        default = warnings.showwarning

        def show(message, cat, filename, lineno, file=None, line=None):
            if not issubclass(cat, category):
                default(message, cat, filename, lineno, file, line)
            elif str(message) not in shown:
                shown.add(str(message))
                print_warnings([str(message)])

        warnings.showwarning = show

    def __exit__(self, *exc) -> bool:
        self._ctx.__exit__(*exc)
        return False


def print_warnings(texts) -> None:
    """One ``warning: ...`` line per text on stderr (stdout stays clean for --json)."""
    for text in texts:
        typer.secho(f"warning: {text}", err=True, fg="yellow")


def load_aircraft_warned(name, into: list[str] | None = None):
    """``load_aircraft`` whose warnings (implausible derivatives...) are printed as
    ``warning:`` lines, or appended to ``into`` for the command to report."""
    from ..io.files import load_aircraft

    with recorded_warnings() as said:
        ac = load_aircraft(name)
    if into is None:
        print_warnings(said)
    else:
        into.extend(t for t in said if t not in into)
    return ac


@contextmanager
def resumable(folder) -> Iterator[None]:
    """On an interrupt, say (on stderr) that the finished chunks of the study are kept and that
    the same command resumes them, then let the interrupt go on (exit code 130)."""
    try:
        yield
    except KeyboardInterrupt:
        typer.echo(
            f"interrupted: the finished chunks are kept in {folder}; the same command (the same --out) "
            "resumes from them",
            err=True,
        )
        raise
