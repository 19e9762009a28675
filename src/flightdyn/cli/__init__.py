"""The ``flightdyn`` command line.

Each sub-command lives in its own module of this package and registers itself on
:data:`app` with ``@app.command()``; a new command is a new file plus one line in
:data:`COMMANDS`, the static table from which ``flightdyn --help`` lists the commands without
importing them.  A command's module (and, through it, numpy, scipy, pint and the physics) is
imported only when that command runs or its own ``--help`` is asked, so start-up stays fast.
A module missing from the table still works (it is found and imported when the command list
is needed), only slower; ``tests/test_cli_startup.py`` fails until it is listed.

Errors of type :class:`~flightdyn.errors.FlightdynError` are shown as one clear line and
exit with code 2 (a traceback only with ``--debug``).
"""

from __future__ import annotations

import importlib
import sys

import typer
from typer.core import TyperCommand, TyperGroup
from typer.main import get_command_from_info, get_command_name

from ..errors import FlightdynError

#: command name -> (module of this package that defines it, the first paragraph of its
#: docstring: the one-line help of ``flightdyn --help``), in the order ``--help`` lists them.
COMMANDS: dict[str, tuple[str, str]] = {
    "trim": (
        "trim",
        "Trim an aircraft: level, climb, coordinated turn, steady sideslip, constant thrust, "
        "or the largest trimmable sideslip.  A trim that cannot exist exits with code 2 and "
        "names the violated constraint and the nearest achievable value.",
    ),
    "linearize": (
        "linearize",
        "Linearise the nonlinear 6-DOF model about a trim (central differences): "
        "prints the state and input names, A and B, and the longitudinal/lateral "
        "coupling norm.",
    ),
    "modes": (
        "modes",
        "Dynamic modes about a trim: eigenvalues, natural frequency, damping, period, time "
        "constant, time to half (or double) amplitude and mode shapes, named short period, "
        "phugoid, roll, spiral and Dutch roll; counts of unstable and oscillatory poles.",
    ),
    "examples": ("simulate", "List the bundled example aircraft, geometries and scenarios (usable by name)."),
    "simulate": ("simulate", "Fly an aircraft in the nonlinear 6-DOF simulator."),
    "spin": (
        "spin",
        "Rotary (spin) coefficients by TM-4009 strip theory: components and build-ups, Tables II-VI layout.",
    ),
    "spin-modes": (
        "spin",
        "Steady spin equilibria: pitch and yaw moments balance inertia, weight balances the aerodynamic force.",
    ),
    "vlm": ("vlm", "Vortex-lattice solution AVL-style: forces in stability axes, derivatives per radian."),
    "geometry": (
        "geometry",
        "Geometry of a morphing vehicle at a sweep configuration: reference span, chord and area, planform, AVL file.",
    ),
    "mass": (
        "mass",
        "Mass properties of a morphing vehicle at a sweep configuration: mass, cg, inertia tensor and its rate.",
    ),
    "sweep": (
        "sweep",
        "Maps over the configuration space of a morphing vehicle: derivatives, trim and pole counts per sweep point.",
    ),
    "drag-curves": (
        "drag_curves",
        "Drag-velocity curves of a morphing family: required thrust per airspeed and configuration, and the trim speed at a constant thrust.",
    ),
    "export": ("export", "Write an aircraft for another flight-dynamics program: a JSBSim aircraft folder."),
    "fly": ("fly", "Fly an aircraft in real time: a live panel in the terminal, FlightGear to watch it."),
    "mission": (
        "mission",
        "Fly a window mission of the morphing MAV: the dive (sweep back to dive 10 m, back to "
        "nominal for the window) or the coordinated turn (equal-but-opposite asymmetric sweep, "
        "270 deg), with the controllers designed on the package's linear models.",
    ),
    "montecarlo": (
        "montecarlo",
        "Monte Carlo study: dispersed aircraft, start, wind and stop criteria, seeded runs in batches on a Dask cluster, statistics with confidence intervals.",
    ),
}


def _flags_without_type() -> None:
    """On/off options (``--json``, ``--plot/--no-plot``, ``--help``) take no value, so their help
    shows no type: typer's rich help would print ``<bool>`` beside each (typer 0.2x), which
    reads as if a value were expected.  One rule for every command, set once here."""
    from typer.core import TyperOption

    shown = getattr(TyperOption, "display_type_rich", None)
    if shown is None or getattr(shown, "_flightdyn", False):
        return

    def display_type_rich(self, ctx):
        return None if getattr(self, "is_flag", False) else shown(self, ctx)

    display_type_rich._flightdyn = True
    TyperOption.display_type_rich = display_type_rich


_flags_without_type()


def _help_without_emoji() -> None:
    """Help texts are plain: typer's markdown help replaces ``:name:`` emoji codes, so a range
    written ``A:B:STEP`` would show a symbol for ``:B:``.  Patched only when help is shown
    (it imports rich)."""
    import typer.rich_utils as ru

    class _Plain:
        @staticmethod
        def replace(text: str) -> str:
            return text

    ru.Emoji = _Plain


class _Listed(TyperCommand):
    """Stand-in for a command that is not imported yet: its name and one-line help only."""


class LazyGroup(TyperGroup):
    """The ``flightdyn`` group: commands come from :data:`COMMANDS` and are imported on use.

    Listing them (``flightdyn --help``) uses the table; resolving one to run it or to show
    its own ``--help`` imports its module and builds the command from what the module
    registered on :data:`app`, exactly as typer would have built it up front.
    """

    def __init__(self, *, commands=None, **attrs):
        listed: dict = {name: _Listed(name=name, help=text) for name, (_, text) in COMMANDS.items()}
        listed.update(commands or {})  # commands of modules imported already
        super().__init__(commands=listed, **attrs)
        self._listing = False
        self._searched = False

    def _unlisted(self) -> None:
        """Import the command modules that the table forgot, once, so that they still work."""
        if self._searched:
            return
        self._searched = True
        import pkgutil

        known = {mod for mod, _ in COMMANDS.values()}
        for mod in pkgutil.iter_modules(__path__):
            if not mod.name.startswith("_") and mod.name not in known:
                importlib.import_module(f"{__name__}.{mod.name}")
        self.commands.update(_registered(skip=self.commands))

    def list_commands(self, ctx) -> list[str]:
        self._unlisted()
        return super().list_commands(ctx)

    def get_command(self, ctx, cmd_name: str):
        if cmd_name not in self.commands:
            self._unlisted()
        cmd = self.commands.get(cmd_name)
        if isinstance(cmd, _Listed) and not self._listing:
            importlib.import_module(f"{__name__}.{COMMANDS[cmd_name][0]}")
            cmd = _registered(cmd_name).get(cmd_name)
            if cmd is None:
                raise RuntimeError(
                    f"{__name__}.{COMMANDS[cmd_name][0]} defines no command {cmd_name!r}: fix flightdyn.cli.COMMANDS"
                )
            self.commands[cmd_name] = cmd
        return cmd

    def format_help(self, ctx, formatter) -> None:
        self._listing = True  # the command list needs names and one-line helps only
        try:
            return super().format_help(ctx, formatter)
        finally:
            self._listing = False


app = typer.Typer(
    name="flightdyn",
    help="Flight dynamics of light airplanes and small morphing UAVs: simulate, trim, "
    "find modes, vortex-lattice and spin aerodynamics.\n\n"
    "AIRCRAFT is a YAML file or the name of a bundled example (see `flightdyn examples`). "
    "Numbers accept units: --speed '176 ft/s', --altitude '5000 ft'.",
    cls=LazyGroup,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode="markdown",  # reflows the docstring paragraphs of every command
)

_state = {"debug": False}


def _version(value: bool) -> None:
    if value:
        from .. import __version__

        typer.echo(f"flightdyn {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="Show full tracebacks on errors."),
    version: bool = typer.Option(
        False, "--version", help="Print the version and exit.", is_eager=True, callback=_version
    ),
):
    _state["debug"] = debug


def _registered(only: str | None = None, skip=()) -> dict:
    """The click commands registered on :data:`app` so far (only the one named *only*, none
    named in *skip*), by name."""
    out = {}
    for info in app.registered_commands:
        name = info.name or get_command_name(info.callback.__name__)
        if (only is None or name == only) and name not in skip:
            out[name] = get_command_from_info(
                info, pretty_exceptions_short=app.pretty_exceptions_short, rich_markup_mode=app.rich_markup_mode
            )
    return out


def _load_commands() -> None:
    """Import every command module (start-up does not: commands are imported on use)."""
    import pkgutil

    for mod in pkgutil.iter_modules(__path__):
        if not mod.name.startswith("_"):
            importlib.import_module(f"{__name__}.{mod.name}")


def _is_usage_error(exc: BaseException) -> bool:
    # click's exceptions (typer ships its own copy of click, so match by shape, not import)
    return hasattr(exc, "show") and hasattr(exc, "exit_code")


#: the commands that trim or fly, and so compile the engine's kernels on a first run
_FLYING = (
    "trim",
    "linearize",
    "modes",
    "simulate",
    "spin-modes",
    "sweep",
    "drag-curves",
    "fly",
    "mission",
    "montecarlo",
)


def _first_run_note(command: str = "simulate") -> None:
    """Say on stderr, when a flying command starts compiling one of the engine's kernels
    (rather than loading it from the cache), why it takes a while."""
    import numba

    from ..engine import announce_compilation

    def say(kernel: str) -> None:
        typer.echo(
            f"flightdyn: {command} compiles the flight engine's kernels for this kind of model ({kernel} "
            "first), once for this installation: up to a minute or two on two cores; later runs load "
            f"them from {numba.config.CACHE_DIR}",  # type: ignore[attr-defined]
            err=True,
        )

    announce_compilation(say)


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point: exit 0 on success, 2 on a user error (bad file, option,
    value or an impossible request), 1 on an internal error, 130 when interrupted."""
    args = sys.argv[1:] if argv is None else argv
    debug = "--debug" in args
    if not debug:
        import warnings

        # commands print the warnings they know about in their own output (geometry warnings
        # and the like); the library's Python warnings would only repeat them with a path
        warnings.filterwarnings("ignore", category=UserWarning, module=r"flightdyn\.")
    if not args or "--help" in args or "-h" in args:
        _help_without_emoji()
    elif args[0] in _FLYING:
        _first_run_note(args[0])
    try:
        # outside standalone mode typer returns the exit code of a typer.Exit, and 130 for an
        # interrupt (it turns KeyboardInterrupt into Exit(130))
        code = app(args=args, standalone_mode=False)
        if isinstance(code, int) and not isinstance(code, bool) and code:
            if code == 130:
                typer.secho("aborted", err=True)
            return code
    except FlightdynError as exc:
        if debug:
            raise
        typer.secho(f"error: {exc}", err=True, fg="red")
        return 2
    except (typer.Exit, SystemExit) as exc:
        code = getattr(exc, "exit_code", getattr(exc, "code", 0))
        return int(code or 0)
    except (typer.Abort, KeyboardInterrupt):
        typer.secho("aborted", err=True)
        return 130
    except OSError as exc:  # unwritable --out, a missing folder for a plot file...
        if debug:
            raise
        where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
        typer.secho(f"error: {exc.strerror or exc}{where}", err=True, fg="red")
        return 2
    except MemoryError:
        typer.secho(
            "error: not enough memory for this request (a smaller one: fewer runs, members, panels, strips or points)",
            err=True,
            fg="red",
        )
        return 2
    except Exception as exc:
        if _is_usage_error(exc):
            exc.show()
            return int(exc.exit_code)
        if debug:
            raise
        typer.secho(
            f"internal error: {type(exc).__name__}: {exc} (run with --debug for a traceback)", err=True, fg="red"
        )
        return 1
    return 0


def run() -> None:
    """The console script: run the command, flush its output, and exit without the
    interpreter's teardown, which unloads numba's compiled kernels one by one (0.1-0.4 s of a
    fresh process; the command has written everything it writes by then)."""
    import os

    code = main()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: nothing more to say
            pass
    os._exit(code)
