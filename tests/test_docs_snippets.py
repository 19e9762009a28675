"""Every code snippet of README.md and docs/*.md runs, so a stale example fails here.

What a fenced block is, by its info string:

* ``python``: the blocks of one page run in order in one namespace (a later block may use
  what an earlier one defined), in an empty working folder.
* ``sh`` (or an untagged block of ``flightdyn ...`` lines): each ``flightdyn`` command runs
  through the CLI entry point and must exit 0 (a ``--json`` one must print JSON).  Optional
  parts written in brackets (``[--json]``) are left out; the placeholders of :data:`PLACEHOLDERS`
  stand for bundled files; the other commands of a line (``pip install``) are listed in
  :data:`NOT_FLIGHTDYN` with the reason they do not run here.  Commands of :data:`LONG` are
  the slow ones: they run only with ``FLIGHTDYN_DOCS_ALL=1`` and are reported as skipped
  (with that reason) otherwise, never left out silently.
* ``console``: a transcript; each ``$ flightdyn ...`` line runs and the lines after it must
  appear in its output (an ``error:`` line: exit code 2).
* ``yaml``: a scenario file runs (``flightdyn simulate``); a scenario fragment
  (``controllers:``) runs in a short Navion scenario; an aircraft fragment is merged into the
  bundled example of :data:`AIRCRAFT_BASE` and loaded; an outline line ``...`` is left out;
  a block preceded by ``<!-- snippet: alternatives -->`` holds one alternative per line.
* ``text``: output or a synopsis, not run.
"""

from __future__ import annotations

import json
import os
import re
import shlex
from pathlib import Path

import pytest
import yaml

from flightdyn.cli import main

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```(\S*)\s*$")

#: words of the docs that stand for a file of the reader's
PLACEHOLDERS = {"GEOMETRY.avl": "vlm-uav.avl", "my_scenario.yaml": "navion-scenario"}
#: commands in shell blocks that are not flightdyn's, and why they are not run here
NOT_FLIGHTDYN = {
    "pip install .": "installs the package; the suite runs on the installed package",
    "pip install '.[test]'": "installs the test extras; the suite runs with them",
    "python -m pytest -q": "the test suite itself",
}
#: flightdyn commands of the docs that take tens of seconds (6-DOF spin flights, helical
#: spin searches): run with FLIGHTDYN_DOCS_ALL=1
LONG = ("--fly", "--helix")
#: and single commands measured above 5 s whose work another command of the docs repeats
#: (the tail-3 equilibria: also in their --json form; the spin tables: also without plots)
LONG_COMMANDS = {"spin-modes model-a --tail 3", "spin model-a --tail 5 --plot --out out/"}
RUN_ALL = os.environ.get("FLIGHTDYN_DOCS_ALL") == "1"
#: the bundled aircraft an aircraft-file fragment of a page is merged into
AIRCRAFT_BASE = {"vlm.md": "vlm_uav.yaml"}
SCENARIO_KEYS = {
    "initial",
    "inputs",
    "duration",
    "dt",
    "wind",
    "stop",
    "controllers",
    "config",
    "output_rate",
    "integrator",
    "aircraft",
    "turbulence",
}


def _blocks(page: Path):
    """(line of the fence, info string, text, marker of the line before) of every fenced block."""
    lines = page.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        j = i + 1
        while not lines[j].startswith("```"):
            j += 1
        marker = lines[i - 1].strip() if i else ""
        yield i + 1, m.group(1), "\n".join(lines[i + 1 : j]), marker
        i = j + 1


def _kind(lang: str, text: str) -> str:
    if lang in ("", "sh", "bash", "shell"):
        rows = [r for r in text.splitlines() if r.strip()]
        if lang == "" and not all(r.lstrip().startswith(("flightdyn", "$ ")) for r in rows):
            raise AssertionError("an untagged block that is not flightdyn commands: tag it (text, python, ...)")
        return "console" if rows and rows[0].startswith("$ ") else "sh"
    return lang


def _commands(text: str):
    """flightdyn argument lists of a shell block (comments, brackets and placeholders
    handled); other commands must be in NOT_FLIGHTDYN."""
    for row in text.splitlines():
        row = row.strip()
        if not row:
            continue
        for part in row.split("&&"):
            words = shlex.split(re.sub(r"\[[^\]]*\]", " ", part), comments=True)  # optional parts left out
            if not words:
                continue
            if words[0] != "flightdyn":
                assert part.strip() in NOT_FLIGHTDYN, f"not a flightdyn command and not in NOT_FLIGHTDYN: {part!r}"
                continue
            yield [PLACEHOLDERS.get(w, w) for w in words[1:]]


def _cases():
    py, sh, console, yml = [], [], [], []
    for page in PAGES:
        rel = page.relative_to(ROOT).as_posix()
        code = []
        for line, lang, text, marker in _blocks(page):
            kind = _kind(lang, text)
            where = f"{rel}:{line}"
            if kind == "python":
                code.append((line, text))
            elif kind == "sh":
                for args in _commands(text):
                    long = any(w in args for w in LONG) or " ".join(args) in LONG_COMMANDS
                    marks = (
                        [
                            pytest.mark.skipif(
                                not RUN_ALL,
                                reason=f"{where}: flightdyn {' '.join(args)} is a "
                                f"long run; FLIGHTDYN_DOCS_ALL=1 runs it",
                            )
                        ]
                        if long
                        else []
                    )
                    sh.append(pytest.param(args, id=f"{where} {' '.join(args)}", marks=marks))
            elif kind == "console":
                console.append(pytest.param(text, id=where))
            elif kind == "yaml":
                rows = text.splitlines() if "snippet: alternatives" in marker else [text]
                for k, t in enumerate(rows):
                    yml.append(pytest.param(rel, t, id=f"{where}" + (f" #{k + 1}" if len(rows) > 1 else "")))
            else:
                assert kind == "text", f"{where}: unknown block kind {lang!r}"
        if code:
            py.append(pytest.param(code, id=rel))
    return py, sh, console, yml


PYTHON, SHELL, CONSOLE, YAML = _cases()


def test_the_pages_have_snippets_of_every_kind():
    """The collection itself found what the docs hold (a fence syntax change would empty it)."""
    assert len(PYTHON) >= 5 and len(SHELL) >= 20 and CONSOLE and len(YAML) >= 5


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_code_is_fenced(page):
    """An indented block would escape this test: code (a command, a transcript, Python) is
    fenced.  Indented text that is not code (an error message quoted in prose, a diagram) is
    allowed."""
    lines = page.read_text(encoding="utf-8").splitlines()
    inside = False
    for i, row in enumerate(lines):
        if row.startswith("```"):
            inside = not inside
            continue
        if not inside and row.startswith("    ") and (i == 0 or not lines[i - 1].strip()):
            text = row.strip()
            assert not text.startswith(("$ ", "flightdyn ", "import ", "from ", ">>>")), (
                f"{page.name}:{i + 1}: indented code; fence it (```python, ```sh, ```console)"
            )


@pytest.mark.parametrize("blocks", PYTHON)
def test_python_snippets_run(blocks, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ns: dict = {"__name__": "__docs__"}
    for line, text in blocks:
        try:
            exec(compile(text, f"block at line {line}", "exec"), ns)
        except Exception as exc:  # name the block, then fail with the original error
            raise AssertionError(f"the python block at line {line} fails: {type(exc).__name__}: {exc}") from exc


@pytest.mark.parametrize("args", SHELL)
def test_shell_snippets_run(args, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code = main(list(args))
    out = capsys.readouterr()
    assert code == 0, f"flightdyn {' '.join(args)} exited {code}: {out.err[-800:]}"
    if "--json" in args:
        json.loads(out.out)


@pytest.mark.parametrize("text", CONSOLE)
def test_console_transcripts_say_what_the_docs_say(text, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    runs, cur = [], None
    for row in text.splitlines():
        if row.startswith("$ "):
            cur = [shlex.split(row[2:]), []]
            runs.append(cur)
        elif row.strip() and cur is not None:
            cur[1].append(row.strip())
    assert runs
    for words, expected in runs:
        assert words[0] == "flightdyn"
        code = main(words[1:])
        out = capsys.readouterr()
        said = " ".join((out.out + "\n" + out.err).split())
        if any(e.startswith("error:") for e in expected):
            assert code == 2
        else:
            assert code == 0
        for e in expected:
            assert " ".join(e.split()) in said, (e, said)


def _without_outline(text: str) -> str:
    return "\n".join(r for r in text.splitlines() if r.split("#")[0].strip() != "...")


@pytest.mark.parametrize("page, text", YAML)
def test_yaml_snippets_load_or_run(page, text, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    from flightdyn.examples import HERE
    from flightdyn.io.files import load_aircraft

    data = yaml.safe_load(_without_outline(text))
    assert isinstance(data, dict)
    if set(data) <= SCENARIO_KEYS:
        full = (
            {"aircraft": "navion", "initial": {"trim": {"speed": "176 ft/s", "altitude": "1000 ft"}}, "duration": "5 s"}
            if "initial" not in data
            else {}
        )
        aircraft = data.get("aircraft", "navion")
        if "config" in data:
            aircraft = "morphing-mav"
            full = {"initial": {"trim": {"speed": "22 m/s", "altitude": "50 m"}}, "duration": "1 s"}
        full.update(data)
        p = tmp_path / "scenario.yaml"
        p.write_text(yaml.safe_dump(full), encoding="utf-8")
        code = main(["simulate", aircraft, "--scenario", str(p), "--out", str(tmp_path / "out")])
        assert code == 0, capsys.readouterr().err[-800:]
        assert (tmp_path / "out" / "summary.json").exists()
        return
    base = AIRCRAFT_BASE.get(Path(page).name)
    if base is not None:  # a fragment: the bundled aircraft with it in place
        full = yaml.safe_load((HERE / base).read_text(encoding="utf-8"))
        full.update(data)
        for name in os.listdir(HERE):  # the files the aircraft names, beside it
            if name.endswith((".avl", ".csv", ".dat")):
                (tmp_path / name).write_bytes((HERE / name).read_bytes())
        data = full
    p = tmp_path / "aircraft.yaml"
    p.write_text(yaml.safe_dump(data), encoding="utf-8")
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # an outline has implausible (zero) derivatives
        ac = load_aircraft(p)
    assert ac.name
