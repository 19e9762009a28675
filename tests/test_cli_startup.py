"""Start-up structure of the command line: `flightdyn --help` imports no command module and
no heavy library; a command's --help imports that command's module only; the static command
table (`flightdyn.cli.COMMANDS`) lists every command module and every command.

Structure only: speed is measured by benchmarks/startup.py, never asserted here.
"""

from __future__ import annotations

import inspect
import json
import os
import pkgutil
import subprocess
import sys

import pytest

import flightdyn.cli as cli

HEAVY = ("numpy", "scipy", "pint", "numba", "matplotlib", "pandas", "yaml")
# modules of flightdyn itself that the command line may import before a command runs
LIGHT = {"flightdyn", "flightdyn.errors", "flightdyn.cli", "flightdyn.cli._common"}

_PROBE = """
import json, sys
sys.argv = ["flightdyn", *json.loads(sys.argv[1])]
from flightdyn.cli import main
try:
    code = main(sys.argv[1:])      # what the console script runs (run() then exits at once)
except SystemExit as exc:
    code = exc.code
sys.stdout.flush()
sys.stderr.write("\\n@@" + json.dumps({"code": code, "modules": sorted(sys.modules)}) + "\\n")
"""


def _run(args: list[str], prelude: str = "") -> tuple[int, str, set[str]]:
    """Run the console-script entry point in a fresh interpreter: exit code, stdout, and the
    modules loaded when it exits."""
    env = dict(os.environ, COLUMNS="200", TERM="dumb", PYTHONIOENCODING="utf-8")
    env.pop("FORCE_COLOR", None)
    proc = subprocess.run(
        [sys.executable, "-c", prelude + _PROBE, json.dumps(args)],
        capture_output=True,
        text=True,
        encoding="utf-8",
        env=env,
        timeout=120,
    )
    report = json.loads(proc.stderr.rsplit("\n@@", 1)[1])
    return report["code"], proc.stdout, set(report["modules"])


def _command_modules() -> list[str]:
    return [m.name for m in pkgutil.iter_modules(cli.__path__) if not m.name.startswith("_")]


def _heavy(modules: set[str]) -> list[str]:
    return sorted(m for m in modules if m.split(".")[0] in HEAVY)


def test_root_help_imports_no_command_and_no_heavy_library():
    code, out, modules = _run(["--help"])
    assert code == 0
    assert "Usage: flightdyn" in out
    assert _heavy(modules) == []
    assert sorted(m for m in modules if m.startswith("flightdyn")) == sorted(LIGHT - {"flightdyn.cli._common"})


def test_root_help_lists_every_command():
    code, out, _ = _run(["--help"])
    assert code == 0
    listed = [
        line.strip("│ ").split()[0]
        for line in out.split("Commands", 1)[1].splitlines()
        if line.startswith("│ ") and not line.startswith("│  ")
    ]
    assert listed == list(cli.COMMANDS)


@pytest.mark.parametrize("name", list(cli.COMMANDS))
def test_command_help_imports_its_module_only(name):
    code, out, modules = _run([name, "--help"])
    assert code == 0
    assert f"Usage: flightdyn {name}" in out
    assert _heavy(modules) == []
    module = f"flightdyn.cli.{cli.COMMANDS[name][0]}"
    assert module in modules
    # its own module and the cli modules that one imports (linearize and modes use trim's
    # option parsing), nothing of the physics
    assert all(m in LIGHT or m.startswith("flightdyn.cli.") for m in modules if m.startswith("flightdyn"))


def test_simulate_help_imports_simulate_only():
    _, _, modules = _run(["simulate", "--help"])
    assert sorted(m for m in modules if m.startswith("flightdyn")) == sorted(LIGHT | {"flightdyn.cli.simulate"})


def test_every_command_module_is_in_the_table():
    tabled = {mod for mod, _ in cli.COMMANDS.values()}
    missing = sorted(set(_command_modules()) - tabled)
    assert not missing, f"add the commands of {missing} to flightdyn.cli.COMMANDS"
    assert tabled <= set(_command_modules()), "flightdyn.cli.COMMANDS names a module that does not exist"


def test_table_matches_the_registered_commands():
    """Name, module and one-line help of the table are those of the commands themselves."""
    from typer.main import get_command_name

    cli._load_commands()
    registered = {}
    for info in cli.app.registered_commands:
        name = info.name or get_command_name(info.callback.__name__)
        help_text = info.help if info.help is not None else inspect.getdoc(info.callback)
        # typer's list shows the first paragraph with the single line breaks removed
        first = inspect.cleandoc(help_text).split("\n\n")[0].replace("\n", " ").strip()
        registered[name] = (info.callback.__module__.rsplit(".", 1)[1], first)
    assert set(registered) == set(cli.COMMANDS)
    for name, (module, text) in cli.COMMANDS.items():
        assert registered[name] == (module, text), f"fix the entry {name!r} of flightdyn.cli.COMMANDS"


def test_listing_from_the_table_equals_listing_from_the_commands():
    """`flightdyn --help` printed from the table (fresh process) is the help typer prints when
    every command is imported."""
    _, lazy, _ = _run(["--help"])
    _, eager, modules = _run(["--help"], prelude="import flightdyn.cli as c; c._load_commands()\n")
    assert "flightdyn.cli.vlm" in modules
    assert lazy == eager


def test_a_module_missing_from_the_table_still_works():
    prelude = "import flightdyn.cli as c; del c.COMMANDS['vlm']\n"
    code, out, _ = _run(["--help"], prelude=prelude)
    assert code == 0 and "│ vlm " in out
    code, out, _ = _run(["vlm", "--help"], prelude=prelude)
    assert code == 0 and "Usage: flightdyn vlm" in out


def test_unknown_command_is_a_usage_error():
    code, _, modules = _run(["no-such-command"])
    assert code == 2
    assert _heavy(modules) == []


def test_import_flightdyn_is_cheap():
    proc = subprocess.run(
        [sys.executable, "-c", "import sys, json, flightdyn; print(json.dumps(sorted(sys.modules)))"],
        capture_output=True,
        text=True,
        check=True,
    )
    modules = set(json.loads(proc.stdout))
    assert _heavy(modules) == [] and "typer" not in modules
    assert sorted(m for m in modules if m.startswith("flightdyn")) == ["flightdyn", "flightdyn.errors"]


def test_console_script_exits_with_the_command_code_and_flushed_output(tmp_path):
    """run() skips the interpreter's teardown (os._exit) after flushing: the exit code and
    every line of output still arrive."""
    ok = subprocess.run(
        [sys.executable, "-c", "from flightdyn.cli import run; run()", "examples", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert ok.returncode == 0 and json.loads(ok.stdout)
    bad = subprocess.run(
        [
            sys.executable,
            "-c",
            "from flightdyn.cli import run; run()",
            "simulate",
            "navion",
            "--dt",
            "5",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert bad.returncode == 2 and "stability limit" in bad.stderr


def test_version_flag_prints_the_package_version():
    import flightdyn

    code, out, modules = _run(["--version"])
    assert code == 0 and out.strip() == f"flightdyn {flightdyn.__version__}"
    assert not any(m.startswith(("numpy", "scipy", "numba", "pint")) for m in modules)


def test_help_shows_ranges_as_typed(capsys):
    """A range 'A:B:STEP' in an option's help stays text (typer's markdown help would turn the
    ':B:' of it into an emoji)."""
    from flightdyn.cli import main

    assert main(["modes", "--help"]) == 0
    out = capsys.readouterr().out
    assert "A:B:STEP" in out and "\U0001f171" not in out
