"""flightdyn: flight dynamics of light airplanes and small morphing UAVs.

Library first, command line on top.  Everything inside is SI (m, kg, s, rad, N); units are
accepted at the edges (files, the command line, texts such as ``'176 ft/s'`` in Python)
through :mod:`flightdyn.units`.  Files and JSON write angles in degrees under names that
say so (``alpha_deg``); docs/conventions.md, "Units".

The top-level names (``load_aircraft``, ``load_scenario``, ``simulate``, ``run_scenario``,
``trim``) are imported on first use, so ``import flightdyn`` stays cheap.

Examples
--------
>>> import flightdyn as fd
>>> ac = fd.load_aircraft("navion")
>>> result = fd.simulate(ac, duration=30.0, trim={"speed": "176 ft/s", "altitude": "1000 ft"})
>>> result.stop_reason
'duration'
>>> fd.run_scenario("navion-hold", duration=5.0).stop_reason     # a scenario file, or a bundled one
'duration'
>>> round(fd.trim(ac, 53.64, 1000.0).controls["elevator"], 4)
-0.0122
"""

from __future__ import annotations

#: the version, defined here only (pyproject.toml reads it); see CHANGELOG.md
__version__ = "0.2.0"

from .errors import FlightdynError, InputError  # noqa: F401

#: the lazily imported top-level API: name -> (module, attribute)
_LAZY = {
    "load_aircraft": ("flightdyn.io.files", "load_aircraft"),
    "load_scenario": ("flightdyn.io.files", "load_scenario"),
    "simulate": ("flightdyn.simulation", "simulate"),
    "run_scenario": ("flightdyn.scenario", "run_scenario"),
    "trim": ("flightdyn.analysis.trim", "trim"),
}

__all__ = [
    "FlightdynError",
    "InputError",
    "__version__",
    "load_aircraft",
    "load_scenario",
    "run_scenario",
    "simulate",
    "trim",
]


def __getattr__(name):  # lazy top-level API keeps `import flightdyn` cheap
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        return getattr(importlib.import_module(module), attr)
    raise AttributeError(f"module 'flightdyn' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
