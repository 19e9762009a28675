"""Monte Carlo studies: dispersions of an aircraft file and a scenario, seeded runs flown in
batches (:func:`flightdyn.batch.simulate_batch`), in this process or on a Dask cluster
(:mod:`flightdyn.distributed`), gathered into one netCDF file, with summary statistics and
their confidence intervals.

A dispersion file (YAML) maps dotted paths into the aircraft file (``mass.mass``,
``aerodynamics.Cma``) or into the scenario (``initial.trim.speed``, ``wind.east``) to a
distribution (``{normal: {std: 5 %}}``, ``{uniform: {low: -10 %, high: +10 %}}``), with
optional ``correlation``, ``outcomes`` and ``events``.  The file form, the random streams
(reproducible: a study with more runs extends one with fewer) and the statistics (Wilson
score intervals of probabilities, intervals of means, standard deviations and quantiles)
are in docs/scale.md, "Monte Carlo".
"""

from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .batch import CHANNEL_UNITS, CHANNELS, STOP_REASONS
from .errors import FlightdynError, InputError

#: keys of a dispersion file that are not parameter paths
RESERVED = ("correlation", "outcomes", "events")
#: scenario settings shared by every run of a study (one grid, one input, one design)
SHARED = (
    "duration",
    "dt",
    "inputs",
    "config",
    "output_rate",
    "controllers",
    "integrator",
    "rtol",
    "atol",
    "aircraft",
    "description",
)
AIRCRAFT_SECTIONS = ("reference", "mass", "aerodynamics", "propulsion", "controls", "limits")
SCENARIO_SECTIONS = ("initial", "wind", "stop")
#: the statistics reported for every study (besides the stop reasons), by result variable
DEFAULT_OUTCOMES = (
    "stop_time",
    "altitude_min",
    "altitude_final",
    "V_min",
    "V_max",
    "alpha_max",
    "nz_min",
    "nz_max",
    "start_speed",
)
CONFIDENCE = 0.95
#: ... and for a mission study
MISSION_DEFAULT_OUTCOMES = ("miss_distance", "closest_approach", "impact_time", "nz_max", "alpha_max")

# dimension of a field ('*' matches a list index or any name)
_DIMS = {
    "reference.area": "area",
    "reference.span": "length",
    "reference.chord": "length",
    "reference.point.*": "length",
    "mass.mass": "mass",
    "mass.cg.*": "length",
    "mass.Ixx": "inertia",
    "mass.Iyy": "inertia",
    "mass.Izz": "inertia",
    "mass.Ixy": "inertia",
    "mass.Ixz": "inertia",
    "mass.Iyz": "inertia",
    "propulsion.*.max_thrust": "force",
    "propulsion.*.diameter": "length",
    "propulsion.*.rated_power": "power",
    "propulsion.*.efficiency": "dimensionless",
    "propulsion.*.position.*": "length",
    "propulsion.*.angle": "angle",
    "propulsion.*.toe": "angle",
    "limits.nz_max": "dimensionless",
    "limits.nz_min": "dimensionless",
    "initial.trim.speed": "speed",
    "initial.trim.altitude": "length",
    "initial.trim.gamma": "angle",
    "initial.trim.bank": "angle",
    "initial.trim.sideslip": "angle",
    "initial.trim.heading": "angle",
    "initial.state.north": "length",
    "initial.state.east": "length",
    "initial.state.altitude": "length",
    "initial.state.u": "speed",
    "initial.state.v": "speed",
    "initial.state.w": "speed",
    "initial.state.p": "angular_rate",
    "initial.state.q": "angular_rate",
    "initial.state.r": "angular_rate",
    "initial.state.phi": "angle",
    "initial.state.theta": "angle",
    "initial.state.psi": "angle",
    "wind.north": "speed",
    "wind.east": "speed",
    "wind.down": "speed",
    "wind.gust.amplitude": "speed",
    "wind.gust.start": "time",
    "wind.gust.duration": "time",
    "wind.gust.direction.*": "dimensionless",
    "wind.turbulence.wind_20ft": "speed",
    "stop.altitude_min": "length",
    "stop.altitude_max": "length",
    "stop.nz_max": "dimensionless",
    "stop.nz_min": "dimensionless",
    "stop.speed_max": "speed",
    "stop.rate_max": "angular_rate",
}
# defaults of fields a file may leave out (the schema's)
_DEFAULTS = {
    "mass.Ixy": 0.0,
    "mass.Ixz": 0.0,
    "mass.Iyz": 0.0,
    "wind.north": 0.0,
    "wind.east": 0.0,
    "wind.down": 0.0,
    "initial.trim.heading": 0.0,
    "initial.state.north": 0.0,
    "initial.state.east": 0.0,
    "initial.state.v": 0.0,
    "initial.state.w": 0.0,
    "initial.state.p": 0.0,
    "initial.state.q": 0.0,
    "initial.state.r": 0.0,
    "initial.state.phi": 0.0,
    "initial.state.theta": 0.0,
    "initial.state.psi": 0.0,
    "stop.altitude_min": 0.0,
    "stop.altitude_max": 32000.0,
    "stop.speed_max": 300.0,
    "stop.rate_max": 50.0,
    "propulsion.*.efficiency": 0.8,
    "propulsion.*.angle": 0.0,
    "propulsion.*.toe": 0.0,
}
_SI = {
    "length": "m",
    "area": "m^2",
    "mass": "kg",
    "inertia": "kg*m^2",
    "force": "N",
    "power": "W",
    "speed": "m/s",
    "angle": "rad",
    "angular_rate": "rad/s",
    "time": "s",
    "dimensionless": "1",
    "per_angle": "1/rad",
}
_PERCENT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*%\s*$")


# ----------------------------------------------------------------------------- dispersions
@dataclass(frozen=True)
class Parameter:
    """One dispersed field of a dispersion file.

    Parameters
    ----------
    name : str
        Its dotted path as the file writes it (``'mass.mass'``).
    target : {'aircraft', 'scenario'}
        The file it disperses.
    path : tuple
        The path's tokens (``('propulsion', 1, 'diameter')``).
    kind : {'normal', 'uniform'}
        The distribution.
    a, b : float
        ``normal``: the mean and the standard deviation; ``uniform``: the bounds (SI).
    nominal : float or None
        The nominal value (SI), None if the files give none.
    dimension : str
        Its dimension (:data:`flightdyn.units.DIMENSIONS`).
    speed_kind : str, optional
        A trim speed given as CAS or EAS keeps its kind.
    """

    name: str
    target: str
    path: tuple
    kind: str
    a: float
    b: float
    nominal: float | None
    dimension: str
    speed_kind: str = "TAS"  # a trim speed given as CAS or EAS keeps its kind

    @property
    def unit(self) -> str:
        """Its SI unit (``'kg'``, ``'rad'``, ``'1'``)."""
        return _SI.get(self.dimension, "")

    def describe(self) -> str:
        """The distribution in words, SI (``'normal, mean 1247 kg, std 62.4 kg'``)."""
        u = f" {self.unit}" if self.unit not in ("", "1") else ""
        if self.kind == "normal":
            return f"normal, mean {self.a:.6g}{u}, std {self.b:.6g}{u}"
        return f"uniform on [{self.a:.6g}, {self.b:.6g}]{u}"


@dataclass
class Dispersions:
    """The parameters of a dispersion file (:func:`load_dispersions`).

    Parameters
    ----------
    parameters : list of Parameter
        The dispersed fields, in the file's order.
    correlation : ndarray
        (k, k) their correlation matrix.
    file : str
        The file.
    outcomes : tuple of str, optional
        Extra result variables whose statistics are reported.
    events : dict, optional
        Name -> a parsed condition (:func:`parse_event`).
    raw : dict, optional
        The file's mapping.
    """

    parameters: list[Parameter]
    correlation: np.ndarray
    file: str
    outcomes: tuple[str, ...] = ()
    events: dict = field(default_factory=dict)
    raw: dict = field(default_factory=dict, repr=False)

    @property
    def names(self) -> list[str]:
        """The parameters' names."""
        return [p.name for p in self.parameters]

    def sample(self, runs: int, seed: int) -> np.ndarray:
        """Draw the parameter values of a study.

        Run i's values are the i-th row of the draws of ``numpy.random.default_rng`` seeded
        with the first child of ``SeedSequence(seed)`` (docs/scale.md, "Reproducible").

        Parameters
        ----------
        runs : int
            Number of runs.
        seed : int
            The study's seed.

        Returns
        -------
        ndarray
            (runs, k) values, SI.
        """
        k = len(self.parameters)
        ss = np.random.SeedSequence(int(seed)).spawn(2)[0]
        rng = np.random.default_rng(ss)
        Z = rng.standard_normal((runs, k))
        if k and not np.array_equal(self.correlation, np.eye(k)):
            Z = Z @ _factor(self.correlation).T
        out = np.empty((runs, k))
        from scipy.special import ndtr

        for j, p in enumerate(self.parameters):
            out[:, j] = p.a + p.b * Z[:, j] if p.kind == "normal" else p.a + (p.b - p.a) * ndtr(Z[:, j])
        return out


#: the largest seed: the result files (netCDF classic, as scipy writes it) keep it as a 32-bit integer
SEED_MAX = 2**31 - 1


def _check_seed(seed) -> None:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed <= SEED_MAX:
        raise InputError(file="argument", field="--seed", value=seed, expected=f"a whole number from 0 to {SEED_MAX}")


def turbulence_seeds(runs: int, seed: int) -> np.ndarray:
    """The turbulence record's seed of each run (the second child stream of the seed).

    Parameters
    ----------
    runs : int
        Number of runs.
    seed : int
        The study's seed.

    Returns
    -------
    ndarray
        (runs,) integer seeds.
    """
    rng = np.random.default_rng(np.random.SeedSequence(int(seed)).spawn(2)[1])
    return rng.integers(0, 2**31 - 1, size=runs)


def _factor(C: np.ndarray) -> np.ndarray:
    """L with L L^T = C for a positive semi-definite C (Cholesky, or the symmetric square
    root where C is singular)."""
    try:
        return np.linalg.cholesky(C)
    except np.linalg.LinAlgError:
        w, V = np.linalg.eigh(C)
        return V @ np.diag(np.sqrt(np.clip(w, 0.0, None)))


def _tokens(path: str) -> tuple:
    """'propulsion[1].diameter' or 'propulsion.1.diameter' -> ('propulsion', 1, 'diameter')."""
    out: list = []
    for part in re.sub(r"\[(\d+)\]", r".\1", path).split("."):
        if part == "":
            return ()
        out.append(int(part) if part.isdigit() else part)
    return tuple(out)


def _pattern(tokens: tuple) -> str:
    return ".".join(str(t) for t in tokens)


def _dimension_of(tokens: tuple, aero_model: str | None) -> str | None:
    text = _pattern(tokens)
    for key, dim in _DIMS.items():
        pat = "^" + re.escape(key).replace(r"\*", r"[^.]+") + "$"
        if re.match(pat, text):
            return dim
    if tokens[0] == "aerodynamics" and len(tokens) == 2 and aero_model == "derivatives":
        from .io.schema.derivatives import dimension

        return dimension(str(tokens[1]))
    return None


def _known_paths(raw: dict, prefix: tuple = ()) -> list[str]:
    out = []
    if isinstance(raw, dict):
        for k, v in raw.items():
            out += _known_paths(v, prefix + (k,))
    elif isinstance(raw, list):
        for i, v in enumerate(raw):
            out += _known_paths(v, prefix + (i,))
    elif prefix:
        out.append(_pattern(prefix))
    return out


def _candidates(aircraft_raw: dict, scenario_raw: dict | None) -> list[str]:
    names = set(_known_paths({k: v for k, v in aircraft_raw.items() if k in AIRCRAFT_SECTIONS}))
    names |= set(_known_paths({k: v for k, v in (scenario_raw or {}).items() if k in SCENARIO_SECTIONS}))
    names |= {k for k in _DIMS if "*" not in k}
    aero = aircraft_raw.get("aerodynamics")
    if isinstance(aero, dict) and aero.get("model") == "derivatives":
        from .io.schema.derivatives import ALL_NAMES

        names |= {f"aerodynamics.{n}" for n in ALL_NAMES if n != "axes"}
    return sorted(names)


def _near(name: str, candidates: Sequence[str]) -> str:
    """'; did you mean 'mass.mass'?' for a path near ``name``, else where paths start."""
    import difflib

    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    if close:
        return f"; did you mean '{close[0]}'?"
    return (
        f"; a path starts with a section of the aircraft file ({', '.join(AIRCRAFT_SECTIONS)}) or of the "
        f"scenario ({', '.join(SCENARIO_SECTIONS)})"
    )


def _lookup(raw: Any, tokens: tuple):
    """(found, value) of the leaf at tokens; a single-engine propulsion mapping answers
    index 0."""
    node = raw
    for t in tokens:
        if isinstance(t, int):
            if isinstance(node, list) and 0 <= t < len(node):
                node = node[t]
            elif isinstance(node, dict) and t == 0 and tokens[0] == "propulsion":
                continue
            else:
                return False, None
        elif isinstance(node, dict) and t in node:
            node = node[t]
        else:
            return False, None
    return True, node


def _set(raw: dict, tokens: tuple, value) -> None:
    node = raw
    for t in tokens[:-1]:
        if isinstance(t, int):
            if isinstance(node, dict) and t == 0:
                continue
            node = node[t]
        else:
            if t not in node or node[t] is None:
                node[t] = {}
            node = node[t]
    last = tokens[-1]
    if isinstance(last, int) and isinstance(node, dict):
        raise KeyError(last)
    node[last] = value


def _si(value, dimension: str, *, file: str, fld: str) -> float:
    from .units import to_si

    if isinstance(value, bool):
        raise InputError(file=file, field=fld, value=value, expected=f"a number: {_describe(dimension)}")
    if isinstance(value, (int, float)) and value != 0 and dimension not in ("dimensionless", "per_angle"):
        raise InputError(
            file=file,
            field=fld,
            value=value,
            expected=f"{_describe(dimension)} with its unit (a bare number is ambiguous), or a "
            f"percentage of the nominal value such as '5 %'",
        )
    return to_si(value, dimension, field=fld, file=file)


def _describe(dimension: str) -> str:
    from .units import describe

    return describe(dimension)


def _value(value, dimension: str, nominal: float | None, relative: str, *, file: str, fld: str) -> float:
    """A distribution's number in SI: with a unit, bare where allowed, or a percentage of
    the nominal value (``relative``: 'scale' for a std, 'offset' for a mean or a bound)."""
    if isinstance(value, str) and _PERCENT.match(value):
        pct = float(_PERCENT.match(value).group(1))
        if nominal is None:
            raise InputError(
                file=file,
                field=fld,
                value=value,
                expected="a value with its unit: this field has no nominal value in the files for a "
                "percentage to refer to",
            )
        if nominal == 0:
            raise InputError(
                file=file,
                field=fld,
                value=value,
                expected="a value with its unit: the nominal value is 0, a percentage of it is 0",
            )
        return abs(nominal) * pct / 100.0 if relative == "scale" else nominal * (1.0 + pct / 100.0)
    return _si(value, dimension, file=file, fld=fld)


def _dispersion_path(source) -> Path:
    """A dispersion file, or a bundled one by name (``navion-dispersions``)."""
    from .examples import resolve

    path = resolve(source, kind="dispersion file")
    if not path.is_file():
        raise InputError(
            file=str(path), field="dispersions", value=str(path), expected="an existing dispersion file (YAML)"
        )
    return path


def load_dispersions(
    source: str | Path | Mapping,
    *,
    aircraft_raw: dict,
    scenario_raw: dict | None = None,
    file: str | None = None,
    mission: bool = False,
) -> Dispersions:
    """Read and check a dispersion file against the aircraft file and the scenario (their nominal values).

    Parameters
    ----------
    source : str, pathlib.Path or mapping
        A dispersion file, a bundled one by name (``'navion-dispersions'``), or a mapping as
        read from one.
    aircraft_raw : dict
        The aircraft file's mapping.
    scenario_raw : dict, optional
        The scenario's mapping.
    file : str, optional
        The name of a mapping's file, for the error messages.
    mission : bool, optional
        Whether it disperses a window mission (its outcomes and paths).

    Returns
    -------
    Dispersions

    Raises
    ------
    flightdyn.errors.InputError
        Naming the file, the field, the value and what was expected (an unknown path names
        the nearest known one).

    Examples
    --------
    >>> from flightdyn.montecarlo import load_dispersions
    >>> d = load_dispersions({"mass.mass": {"normal": {"std": "5 %"}}},
    ...                      aircraft_raw={"mass": {"mass": "2750 lb"}})
    >>> d.parameters[0].describe()
    'normal, mean 1247.38 kg, std 62.369 kg'
    >>> d.sample(3, seed=1).shape
    (3, 1)
    """
    from .io.files import _suggest, read_yaml

    if isinstance(source, Mapping):
        raw = dict(source)
        file = file or "dispersions"
    else:
        path = _dispersion_path(source)
        file = str(path)
        raw = read_yaml(path, "dispersions (dotted paths to {normal: {std, mean}} or {uniform: {low, high}})")
    aero = aircraft_raw.get("aerodynamics") if isinstance(aircraft_raw, dict) else None
    aero_model = aero.get("model") if isinstance(aero, dict) else None
    params: list[Parameter] = []
    for name, spec in raw.items():
        if name in RESERVED:
            continue
        name = str(name)
        tokens = _tokens(name)
        if tokens and tokens[0] in ("aircraft", "scenario"):
            tokens = tokens[1:]
        if not tokens:
            raise InputError(file=file, field=name, value=name, expected="a dotted path such as mass.mass")
        head = tokens[0]
        if head in SHARED:
            raise InputError(
                f"{file}: field '{name}' cannot be dispersed: {head} is shared by every run of a "
                f"study (one time grid, one input signal, one controller design); disperse the "
                f"aircraft, the start, the wind or the stop criteria",
                file=file,
                field=name,
            )
        if head in AIRCRAFT_SECTIONS:
            target, where = "aircraft", aircraft_raw
        elif head in SCENARIO_SECTIONS:
            target, where = "scenario", scenario_raw or {}
        else:
            raise InputError(
                f"{file}: field '{name}' is not a path into the aircraft file or the scenario"
                f"{_near(name, _candidates(aircraft_raw, scenario_raw))}",
                file=file,
                field=name,
            )
        if head == "wind" and len(tokens) > 1 and tokens[1] == "turbulence":
            if len(tokens) > 2 and tokens[2] == "seed":
                raise InputError(
                    f"{file}: field '{name}': the turbulence seeds come from the study's seed (each run "
                    f"flies its own record); give --seed instead",
                    file=file,
                    field=name,
                )
        found, nominal_raw = _lookup(where, tokens)
        dim = _dimension_of(tokens, aero_model)
        if found and isinstance(nominal_raw, (dict, list)):
            sub = [p for p in _known_paths(nominal_raw, tokens)][:4]
            raise InputError(
                f"{file}: field '{name}' is a section, not a value; name one of its values"
                + (f" ({', '.join(sub)})" if sub else ""),
                file=file,
                field=name,
            )
        if not found:
            default = next(
                (
                    v
                    for k, v in _DEFAULTS.items()
                    if re.match("^" + re.escape(k).replace(r"\*", r"[^.]+") + "$", _pattern(tokens))
                ),
                None,
            )
            parent_ok = len(tokens) == 1 or _lookup(where, tokens[:-1])[0] or tokens[:-1] in (("wind",), ("stop",))
            if dim is None or not parent_ok:
                what = "aircraft file" if target == "aircraft" else "scenario"
                hint = _near(name, _candidates(aircraft_raw, scenario_raw))
                if dim is not None and not parent_ok:
                    hint = (
                        f" (the {what} has no '{_pattern(tokens[:-1])}' section to disperse; add one with its "
                        f"nominal values)"
                    )
                raise InputError(f"{file}: field '{name}' is not a value of the {what}{hint}", file=file, field=name)
            nominal = default
            if head == "aerodynamics" and aero_model == "derivatives":  # a derivative the file leaves at 0
                from .io.schema.derivatives import OPTIONS

                nominal = None if str(tokens[1]) in OPTIONS else 0.0
        else:
            nominal = None
            if nominal_raw is not None:
                if dim is None:
                    dim = _infer_dimension(nominal_raw, file=file, fld=name)
                nominal = _nominal_si(nominal_raw, dim, tokens, file=file, fld=name)
        speed_kind = "TAS"
        if _pattern(tokens) == "initial.trim.speed" and isinstance(nominal_raw, str):
            from .atmosphere import parse_airspeed

            nominal, speed_kind = parse_airspeed(nominal_raw, field=name, file=file, bare_is_si=True)
        if not isinstance(spec, Mapping) or len(spec) != 1 or next(iter(spec)) not in ("normal", "uniform"):
            raise InputError(
                file=file,
                field=name,
                value=spec,
                expected="one distribution: {normal: {std: ..., mean: ...}} or {uniform: {low: ..., high: ...}}",
            )
        kind, body = next(iter(spec.items()))
        allowed = ("std", "mean") if kind == "normal" else ("low", "high")
        if not isinstance(body, Mapping):
            raise InputError(
                file=file, field=f"{name}.{kind}", value=body, expected=f"a mapping of {' and '.join(allowed)}"
            )
        for key in body:
            if key not in allowed:
                raise InputError(
                    f"{file}: field '{name}.{kind}.{key}' is not a parameter of a {kind} distribution"
                    f"{_suggest(str(key), allowed)} (its parameters: {', '.join(allowed)})",
                    file=file,
                    field=f"{name}.{kind}.{key}",
                )
        if kind == "normal":
            if "std" not in body:
                raise InputError(
                    file=file,
                    field=f"{name}.normal.std",
                    value=None,
                    expected="a standard deviation (with its unit, or a percentage such as '5 %')",
                )
            std = _value(body["std"], dim, nominal, "scale", file=file, fld=f"{name}.normal.std")
            if not std >= 0:
                raise InputError(
                    file=file, field=f"{name}.normal.std", value=body["std"], expected="a standard deviation >= 0"
                )
            if "mean" in body:
                mean = _value(body["mean"], dim, nominal, "offset", file=file, fld=f"{name}.normal.mean")
            elif nominal is None:
                raise InputError(
                    file=file,
                    field=f"{name}.normal.mean",
                    value=None,
                    expected="a mean: the files give this field no nominal value to default to",
                )
            else:
                mean = nominal
            a, b = mean, std
        else:
            for key in ("low", "high"):
                if key not in body:
                    raise InputError(
                        file=file,
                        field=f"{name}.uniform.{key}",
                        value=None,
                        expected=f"the {'lower' if key == 'low' else 'upper'} bound (with its unit, or "
                        f"a percentage of the nominal value such as '-10 %')",
                    )
            a = _value(body["low"], dim, nominal, "offset", file=file, fld=f"{name}.uniform.low")
            b = _value(body["high"], dim, nominal, "offset", file=file, fld=f"{name}.uniform.high")
            pct = [_PERCENT.match(v) if isinstance(v, str) else None for v in (body["low"], body["high"])]
            if all(pct) and float(pct[0].group(1)) < float(pct[1].group(1)):
                a, b = min(a, b), max(a, b)  # a negative nominal: -10 % .. +10 % is 1.1 .. 0.9 times it
            if not a < b:
                raise InputError(
                    file=file,
                    field=f"{name}.uniform",
                    value=dict(body),
                    expected=f"low < high (here {a:.6g} >= {b:.6g} {_SI.get(dim, '')})",
                )
        if any(p.name == name for p in params):
            raise InputError(file=file, field=name, value=name, expected="each path once")
        params.append(
            Parameter(
                name,
                target,
                tokens,
                kind,
                float(a),
                float(b),
                None if nominal is None else float(nominal),
                dim,
                speed_kind,
            )
        )
    if not params:
        raise InputError(
            file=file,
            field="dispersions",
            value=None,
            expected="at least one dispersed parameter (a dotted path such as mass.mass: {normal: {std: 5 %}})",
        )
    C = _correlation(raw.get("correlation"), [p.name for p in params], file)
    outcomes = raw.get("outcomes") or ()
    if isinstance(outcomes, str) or not all(isinstance(o, str) for o in outcomes):
        raise InputError(file=file, field="outcomes", value=outcomes, expected="a list of result names")
    names = outcome_names(mission)
    outcomes = [_result_name(o, names) for o in outcomes]
    for o in outcomes:
        if o not in names:
            raise InputError(
                f"{file}: field 'outcomes': '{o}' is not a result of a run{_suggest(o, names)}",
                file=file,
                field="outcomes",
                value=o,
            )
    events = raw.get("events") or {}
    if not isinstance(events, Mapping):
        raise InputError(
            file=file,
            field="events",
            value=events,
            expected="a mapping name -> condition, e.g. {low_pass: 'altitude_min < 900 m'}",
        )
    parsed = {str(k): parse_event(v, file=file, fld=f"events.{k}", mission=mission) for k, v in events.items()}
    return Dispersions(params, C, file, tuple(outcomes), parsed, raw)


def _infer_dimension(value, *, file: str, fld: str) -> str:
    """The dimension of a nominal value written with a unit ('2948 lb' -> mass)."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return "dimensionless"
    from .units import to_si

    for dim in (
        "length",
        "area",
        "mass",
        "inertia",
        "force",
        "power",
        "speed",
        "angle",
        "angular_rate",
        "time",
        "per_angle",
        "dimensionless",
    ):
        try:
            to_si(value, dim)
            return dim
        except InputError:
            continue
    raise InputError(file=file, field=fld, value=value, expected="a number or a value with a unit to disperse")


def _nominal_si(value, dim: str, tokens: tuple, *, file: str, fld: str) -> float:
    from .units import to_si

    if _pattern(tokens) == "initial.trim.speed":
        from .atmosphere import parse_airspeed

        return parse_airspeed(value, field=fld, file=file, bare_is_si=True)[0]
    try:
        return to_si(value, dim)
    except InputError:
        raise InputError(
            file=file, field=fld, value=value, expected=f"a nominal value that can be dispersed ({_describe(dim)})"
        ) from None


def _correlation(spec, names: list[str], file: str) -> np.ndarray:
    k = len(names)
    C = np.eye(k)
    if spec is None:
        return C
    if not isinstance(spec, list):
        raise InputError(
            file=file,
            field="correlation",
            value=spec,
            expected="a list of [path, path, coefficient] triples, e.g. [[mass.mass, mass.Iyy, 0.8]]",
        )
    from .io.files import _suggest

    for i, item in enumerate(spec):
        fld = f"correlation[{i}]"
        if not (isinstance(item, list) and len(item) == 3 and all(isinstance(x, str) for x in item[:2])):
            raise InputError(file=file, field=fld, value=item, expected="[path, path, coefficient]")
        a, b, rho = item
        for p in (a, b):
            if p not in names:
                raise InputError(
                    f"{file}: field '{fld}': '{p}' is not a dispersed parameter{_suggest(p, names)} "
                    f"(dispersed: {', '.join(names)})",
                    file=file,
                    field=fld,
                    value=p,
                )
        if a == b:
            raise InputError(file=file, field=fld, value=item, expected="two different parameters")
        if isinstance(rho, bool) or not isinstance(rho, (int, float)) or not -1.0 <= rho <= 1.0:
            raise InputError(file=file, field=fld, value=rho, expected="a correlation coefficient from -1 to 1")
        ia, ib = names.index(a), names.index(b)
        if C[ia, ib] != 0 and C[ia, ib] != rho:
            raise InputError(file=file, field=fld, value=item, expected="each pair once")
        C[ia, ib] = C[ib, ia] = float(rho)
    w = np.linalg.eigvalsh(C)
    if w.min() < -1e-10:
        raise InputError(
            file=file,
            field="correlation",
            value=spec,
            expected=f"a consistent (positive semi-definite) correlation matrix: these coefficients "
            f"cannot hold together (the matrix's smallest eigenvalue is {w.min():.3g})",
        )
    return C


# ----------------------------------------------------------------------------- outcomes
_OWN_UNITS = {
    "stop_time": "s",
    "start_speed": "m/s",
    "start_altitude": "m",
    "miss_distance": "m",
    "closest_approach": "m",
    "impact_time": "s",
    "outcome": "1",
}


def outcome_names(mission: bool = False) -> list[str]:
    """The result variables of a run (SI), the variables of a study's dataset.

    Parameters
    ----------
    mission : bool, optional
        Of a window-mission run.

    Returns
    -------
    list of str
        The stop time, the start's speed and altitude (a mission run: its outcome code, the
        miss distance at the window plane, the closest approach to the window centre, the
        impact time), and the min, max and final value of every summary channel
        (``altitude_min``, ``V_max``, ...).

    Examples
    --------
    >>> from flightdyn.montecarlo import outcome_names
    >>> outcome_names()[:5]
    ['stop_time', 'start_speed', 'start_altitude', 'altitude_min', 'altitude_max']
    """
    own = (
        ["stop_time", "outcome", "miss_distance", "closest_approach", "impact_time"]
        if mission
        else ["stop_time", "start_speed", "start_altitude"]
    )
    return own + [f"{c}_{s}" for c in CHANNELS for s in ("min", "max", "final")]


def outcome_unit(name: str) -> str:
    """The SI unit of a result variable (:func:`outcome_names`)."""
    if name in _OWN_UNITS:
        return _OWN_UNITS[name]
    return CHANNEL_UNITS[name.rsplit("_", 1)[0]]


_DIM_OF_UNIT = {
    "m": "length",
    "m/s": "speed",
    "rad": "angle",
    "rad/s": "angular_rate",
    "s": "time",
    "1": "dimensionless",
    "Pa": "pressure",
    "N": "force",
}
_EVENT = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(<=|>=|==|!=|<|>)\s*([^<>=!\s].*?)\s*$")


def _result_name(name: str, names) -> str:
    """A result's name as the runs store it: an angle's ``*_deg`` name of the statistics
    (``theta_max_deg``, the unit rule of the outputs) is the result ``theta_max``."""
    base = name[:-4] if name.endswith("_deg") else None
    return base if base is not None and name not in names and base in names and outcome_unit(base) == "rad" else name


_PLAIN = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


def parse_event(text, *, file: str, fld: str, mission: bool = False) -> tuple:
    """An event of a dispersion file: a condition on a result variable.

    Parameters
    ----------
    text : str
        ``'altitude_min < 900 m'`` (a value with its unit) or ``'stop_reason == ground_impact'``.
    file : str
        The file, for the error message.
    fld : str
        The field, for the error message.
    mission : bool, optional
        Of a window mission (its outcomes).

    Returns
    -------
    tuple
        ``(name, operator, value)``, the value SI.

    Raises
    ------
    flightdyn.errors.InputError
        For a text that is no condition, an unknown variable, a value of the wrong dimension.

    Examples
    --------
    >>> from flightdyn.montecarlo import parse_event
    >>> parse_event("altitude_min < 900 m", file="dispersions.yaml", fld="events.low")
    ('altitude_min', '<', 900.0)
    """
    from .io.files import _suggest

    m = _EVENT.match(str(text)) if isinstance(text, str) else None
    if m is None:
        raise InputError(
            file=file,
            field=fld,
            value=text,
            expected="a condition NAME OP VALUE, e.g. 'altitude_min < 900 m' or 'stop_reason == ground_impact'",
        )
    name, op, rhs = m.groups()
    if name == "stop_reason":
        reasons = sorted(set(STOP_REASONS.values()))
        if op not in ("==", "!=") or rhs not in reasons:
            raise InputError(
                file=file, field=fld, value=text, expected=f"stop_reason == or != one of {', '.join(reasons)}"
            )
        return name, op, rhs
    names = outcome_names(mission)
    name = _result_name(name, names)
    if name not in names:
        raise InputError(
            f"{file}: field '{fld}': '{name}' is not a result of a run{_suggest(name, names)}",
            file=file,
            field=fld,
            value=text,
        )
    dim = _DIM_OF_UNIT[outcome_unit(name)]
    if dim != "dimensionless" and _PLAIN.match(rhs) and float(rhs) != 0.0:
        # the unit rule of the dispersions: a bare number only where the quantity has no unit
        raise InputError(
            file=file,
            field=fld,
            value=text,
            expected=f"{_describe(dim)} after {op}, with its unit (a bare number is ambiguous)",
        )
    try:
        value = float(rhs) if dim == "dimensionless" else _si(rhs, dim, file=file, fld=fld)
    except ValueError:
        raise InputError(file=file, field=fld, value=text, expected=f"a number after {op}") from None
    return name, op, value


def event_mask(ds, event: tuple) -> np.ndarray:
    """Which runs of a study satisfy an event.

    Parameters
    ----------
    ds : xarray.Dataset
        A study's dataset.
    event : tuple
        As :func:`parse_event` returns it.

    Returns
    -------
    ndarray
        (runs,) bool; a failed run never satisfies it.
    """
    name, op, value = event
    ok = ds["stop_code"].values >= 0
    if name == "stop_reason":
        code = ds["stop_code"].values
        hit = np.isin(code, [k for k, v in STOP_REASONS.items() if v == value])
        return (hit if op == "==" else ~hit) & ok
    x = ds[name].values
    ops = {
        "<": np.less,
        "<=": np.less_equal,
        ">": np.greater,
        ">=": np.greater_equal,
        "==": np.equal,
        "!=": np.not_equal,
    }
    with np.errstate(invalid="ignore"):
        return ops[op](x, value) & ok


# ----------------------------------------------------------------------------- the study
@dataclass
class Study:
    """Everything a run of a study needs, picklable (sent to the workers); made by :func:`prepare_study`.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
        The nominal aircraft.
    aircraft_raw : dict
        The aircraft file's mapping.
    aircraft_file, aircraft_path : str
        The aircraft as given and its file.
    scenario_raw : dict or None
        The scenario's mapping.
    scenario_file, scenario_path : str or None
        The scenario as given and its file.
    shared : dict
        Keywords of :func:`flightdyn.batch.simulate_batch` shared by the runs.
    base : dict
        The nominal member (start, env, stop).
    dispersions : Dispersions
    runs : int
    seed : int
    values : ndarray
        (runs, k) the drawn parameter values, SI.
    seeds : ndarray or None
        The turbulence seeds, or None.
    key : str
        The study's key (:func:`flightdyn.distributed.study_key`).
    summary_rate : float, optional
        The rate of the summary points [Hz].
    """

    aircraft: Any
    aircraft_raw: dict
    aircraft_file: str
    aircraft_path: str
    scenario_raw: dict | None
    scenario_file: str | None
    scenario_path: str | None
    shared: dict  # keywords of simulate_batch shared by the runs
    base: dict  # the nominal member (start, env, stop)
    dispersions: Dispersions
    runs: int
    seed: int
    values: np.ndarray  # (runs, k) SI
    seeds: np.ndarray | None  # turbulence seeds, or None
    key: str
    summary_rate: float | None = None

    @property
    def names(self) -> list[str]:
        """The dispersed parameters' names."""
        return self.dispersions.names

    def member(self, i: int) -> dict:
        """Run i's member settings for :func:`flightdyn.batch.simulate_batch`."""
        return build_member(self, i)


def _mass_only(nominal, raw: dict, file: str):
    """The aircraft with only its mass section rebuilt (as load_aircraft builds it)."""
    from .io.build import mass_model
    from .io.schema import MassSpec, validate

    return replace(nominal, mass=mass_model(validate(MassSpec, raw["mass"], file=file, field="mass")))


def _written(p: Parameter, v: float):
    """A sampled SI value as the files write it (with its SI unit where it has one)."""
    if p.dimension in ("dimensionless", "per_angle"):
        return float(v)
    if p.speed_kind != "TAS":
        return f"{float(v)!r} m/s {p.speed_kind}"
    return f"{float(v)!r} {_SI[p.dimension]}"


def _copy_sections(raw: dict, dispersed) -> dict:
    """A copy of a file's mapping that the dispersed values can be written into: the
    sections they are in copied whole, the others shared with the nominal (never written)."""
    out = dict(raw)
    for key in {p.path[0] for p, _ in dispersed}:
        if key in out:
            out[key] = copy.deepcopy(out[key])
    return out


def build_member(study: Study, i: int) -> dict:
    """The member settings of run i of a study.

    Parameters
    ----------
    study : Study
    i : int
        The run.

    Returns
    -------
    dict
        Member settings of :func:`flightdyn.batch.simulate_batch`: the dispersed aircraft
        (only its mass section rebuilt when only the mass is dispersed, else the whole
        file), start, wind and stop criteria.
    """
    from .io.files import aircraft_from_mapping, scenario_from_mapping

    vals = study.values[i]
    params = study.dispersions.parameters
    ac = study.aircraft
    a_par = [(p, v) for p, v in zip(params, vals) if p.target == "aircraft"]
    if a_par:
        raw = _copy_sections(study.aircraft_raw, a_par)
        for p, v in a_par:
            _set(raw, p.path, _written(p, v))
        from .mass import ConstantMass

        if (
            all(p.path[0] == "mass" for p, _ in a_par)
            and isinstance(ac.mass, ConstantMass)
            and not getattr(ac, "configuration", None)
        ):
            ac = _mass_only(ac, raw, study.aircraft_file)
        else:
            import warnings

            with warnings.catch_warnings():  # the nominal file's warnings were shown once
                warnings.simplefilter("ignore", UserWarning)
                ac = aircraft_from_mapping(raw, study.aircraft_file, Path(study.aircraft_path))
    member = dict(study.base)
    member["aircraft"] = ac
    s_par = [(p, v) for p, v in zip(params, vals) if p.target == "scenario"]
    if s_par:
        from .scenario import prepare_scenario

        raw = _copy_sections(study.scenario_raw or {}, s_par)
        for p, v in s_par:
            _set(raw, p.path, _written(p, v))
        for shared in ("controllers", "inputs", "config"):  # shared: the nominal's (controllers designed
            raw.pop(shared, None)  # once, on the nominal aircraft)
        spec, file = scenario_from_mapping(raw, study.scenario_file or "scenario", Path(study.scenario_path or "."))
        _, kw, _ = prepare_scenario((spec, file), aircraft=ac)
        member.update(_start_of(kw))
        member["env"] = kw["env"]
        member["stop"] = kw["stop"]
    if study.seeds is not None and getattr(member["env"], "turbulence", None) is not None:
        member["env"] = replace(member["env"], turbulence=replace(member["env"].turbulence, seed=int(study.seeds[i])))
    return member


def _start_of(kw: dict) -> dict:
    if "x0" in kw:
        return {"x0": kw["x0"], "controls": kw.get("controls") or {}}
    out = {"trim": kw.get("trim") or {}}
    if kw.get("controls"):
        out["controls"] = kw["controls"]
    return out


#: which limit each stop code names where two codes share a reason
_STOP_DETAIL = {2: "nz above nz_max", 3: "nz below nz_min", 4: "speed above speed_max", 5: "a rate above rate_max"}
#: the ``long_name`` of a result file's ``stop_code``
STOP_CODE_NAME = "why the run stopped: " + ", ".join(
    f"{k} {v}" + (f" ({_STOP_DETAIL[k]})" if k in _STOP_DETAIL else "") for k, v in STOP_REASONS.items()
)


def _flown(raw) -> dict:
    """What of a dispersion file's mapping decides the runs (the study's key): all but its
    ``events:`` and ``outcomes:``, which only the statistics read, so that a finished study
    given a new event is read back, not flown again."""
    return {k: v for k, v in dict(raw or {}).items() if k not in ("events", "outcomes")}


def _other_file(name: str, path: Path) -> bool:
    """Whether the aircraft file or bundled name ``name`` is another file than ``path``."""
    from .examples import resolve

    try:
        return resolve(name, kind="aircraft file").resolve() != Path(path).resolve()
    except (InputError, OSError):
        return True


def prepare_study(
    aircraft: str | Path,
    dispersions: str | Path | Mapping,
    *,
    scenario: str | Path | None = None,
    runs: int = 100,
    seed: int = 0,
    duration: float | None = None,
) -> Study:
    """A Monte Carlo study: an aircraft flying a scenario with the dispersions of a file.

    Parameters
    ----------
    aircraft : str or pathlib.Path
        An aircraft file or a bundled name.
    dispersions : str, pathlib.Path or mapping
        A dispersion file, a bundled name or a mapping (:func:`load_dispersions`).
    scenario : str or pathlib.Path, optional
        A scenario file or a bundled name; None: a level flight from the aircraft's default
        start.
    runs : int, optional
        Number of runs, 1 or more.
    seed : int, optional
        The seed of the draws, 0 or more.
    duration : float, optional
        Replaces the scenario's [s].

    Returns
    -------
    Study

    Raises
    ------
    flightdyn.errors.InputError
        For a bad number of runs or seed, or a problem of the files.

    Examples
    --------
    >>> from flightdyn.montecarlo import prepare_study
    >>> study = prepare_study("navion", "navion-dispersions", scenario="navion-scenario", runs=8, duration=5.0)
    >>> study.values.shape[0], study.names[:2]
    (8, ['mass.mass', 'mass.Iyy'])
    """
    from .examples import resolve
    from .io.files import read_yaml, scenario_from_mapping
    from .scenario import prepare_scenario
    from .simulation import DEFAULT_DURATION

    if isinstance(runs, bool) or not isinstance(runs, (int, np.integer)) or runs < 1:
        raise InputError(file="argument", field="--runs", value=runs, expected="a whole number of runs, 1 or more")
    _check_seed(seed)
    apath = resolve(aircraft, kind="aircraft file")
    afile = str(aircraft) if not Path(aircraft).exists() else str(apath)
    araw = read_yaml(apath, "an aircraft description (name, reference, mass, aerodynamics, ...)")
    if isinstance(araw, dict) and "morphing" in araw and "reference" not in araw:
        raise InputError(
            f"{afile}: a morphing vehicle file: its aircraft is built from the vehicle (no aircraft file "
            f"fields to disperse); fly its missions' dispersions with flightdyn.montecarlo.mission_study",
            file=afile,
        )
    from .io.files import aircraft_from_mapping

    nominal = aircraft_from_mapping(araw, afile, apath, name=aircraft)
    sraw = spath = sfile = None
    if scenario is not None:
        spath = resolve(scenario, kind="scenario file")
        sfile = str(spath)
        sraw = read_yaml(spath, "a scenario (initial, inputs, duration, dt, ...)")
        spec, sfile = scenario_from_mapping(sraw, sfile, spath)
        if spec.aircraft and _other_file(spec.aircraft, apath):
            import warnings

            warnings.warn(
                f"{sfile}: the scenario is written for the aircraft '{spec.aircraft}'; the study flies "
                f"{afile} through it (its start, inputs and stop criteria)",
                UserWarning,
                stacklevel=2,
            )
        if spec.integrator != "rk4":
            raise InputError(
                file=sfile,
                field="integrator",
                value=spec.integrator,
                expected="rk4 for a Monte Carlo (its runs fly in batches on the compiled engine)",
            )
        _, kw, _ = prepare_scenario((spec, sfile), aircraft=nominal)
    else:
        from .dynamics import Environment
        from .simulation import StopCriteria

        kw = {
            "duration": DEFAULT_DURATION,
            "dt": 0.01,
            "env": Environment(),
            "stop": StopCriteria(),
            "trim": {},
            "inputs": {},
        }
    disp = load_dispersions(dispersions, aircraft_raw=araw, scenario_raw=sraw)
    if duration is not None:
        if not (math.isfinite(duration) and duration > 0):
            raise InputError(file="argument", field="--duration", value=duration, expected="a positive duration")
        kw["duration"] = float(duration)
    shared = {k: kw[k] for k in ("duration", "dt", "inputs", "config", "output_rate", "controllers") if k in kw}
    base = {"env": kw["env"], "stop": kw["stop"], **_start_of(kw)}
    values = disp.sample(int(runs), int(seed))
    turb = getattr(kw["env"], "turbulence", None)
    seeds = turbulence_seeds(int(runs), int(seed)) if turb is not None else None
    from . import __version__
    from .distributed import study_key

    key = study_key(
        "montecarlo", __version__, araw, sraw, _flown(disp.raw), int(runs), int(seed), shared.get("duration")
    )
    return Study(
        nominal,
        araw,
        afile,
        str(apath),
        sraw,
        sfile,
        None if spath is None else str(spath),
        shared,
        base,
        disp,
        int(runs),
        int(seed),
        values,
        seeds,
        key,
    )


def run_chunk(study: Study, items, threads: int | None = None):
    """Fly some runs of a study (the chunk function :func:`flightdyn.distributed.map_chunks` calls).

    Parameters
    ----------
    study : Study
    items : array_like
        The runs' indices.
    threads : int or None, optional
        Threads of the batch kernel.

    Returns
    -------
    xarray.Dataset
        Over ``run``: every result variable (:func:`outcome_names`), the stop code and the
        dispersed parameters as coordinates.
    """
    import warnings

    import xarray as xr

    from .batch import simulate_batch

    items = np.asarray(items, dtype=np.int64)
    members, errors = [], {}
    for j, i in enumerate(items):
        try:
            members.append(build_member(study, int(i)))
        except FlightdynError as exc:
            members.append(None)
            errors[j] = str(exc)
    ok = [m for m in members if m is not None]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # per-run warnings: the nominal run's were shown
        res = (
            simulate_batch(study.aircraft, ok, summary_only=True, threads=threads, on_error="skip", **study.shared)
            if ok
            else None
        )
    n = items.size
    data: dict = {
        "stop_code": np.full(n, -1, np.int32),
        "stop_time": np.full(n, np.nan),
        "start_speed": np.full(n, np.nan),
        "start_altitude": np.full(n, np.nan),
    }
    for c in CHANNELS:
        for s in ("min", "max", "final"):
            data[f"{c}_{s}"] = np.full(n, np.nan)
    k = 0
    for j, m in enumerate(members):
        if m is None:
            continue
        if k in res.errors:
            errors[j] = res.errors[k]
        else:
            data["stop_code"][j] = res.stop_code[k]
            data["stop_time"][j] = res.stop_time[k]
            st = res.starts[k] or {}
            data["start_speed"][j] = st.get("speed", np.nan)
            data["start_altitude"][j] = st.get("altitude", np.nan)
            for ci, c in enumerate(CHANNELS):
                data[f"{c}_min"][j] = res.summary_min[k, ci]
                data[f"{c}_max"][j] = res.summary_max[k, ci]
                data[f"{c}_final"][j] = res.summary_final[k, ci]
        k += 1
    ds = xr.Dataset(
        {
            name: ("run", arr, {"units": outcome_unit(name) if name != "stop_code" else "1"})
            for name, arr in data.items()
        },
        coords={"run": items.astype(np.int32)},
    )
    for jp, p in enumerate(study.dispersions.parameters):
        ds.coords[p.name] = (
            "run",
            study.values[items, jp],
            {"units": p.unit, "long_name": f"{p.name}: {p.describe()}"},
        )
    if study.seeds is not None:
        ds.coords["turbulence_seed"] = ("run", study.seeds[items].astype(np.int32))
    ds["stop_code"].attrs["long_name"] = STOP_CODE_NAME
    # one line a failed run (a message has semicolons of its own: "...; expected ...")
    ds.attrs["errors"] = "\n".join(f"run {int(items[j])}: {e}" for j, e in sorted(errors.items()))[:4000]
    return ds


@dataclass
class MonteCarloResult:
    """A finished study.

    Parameters
    ----------
    dataset : xarray.Dataset
        One row per run, the dispersed parameters as coordinates.
    file : pathlib.Path
        The netCDF file it is stored in.
    study : Study or MissionStudy
    info : dict
        How it was computed (:func:`flightdyn.distributed.map_chunks`).
    """

    dataset: Any
    file: Path
    study: Study
    info: dict

    @property
    def mission(self) -> bool:
        """Whether it is a window-mission study."""
        return isinstance(self.study, MissionStudy)

    def statistics(self) -> dict:
        """The study's statistics (:func:`statistics`) with the default outcomes, the file's
        outcomes and events and the parameters."""
        base = MISSION_DEFAULT_OUTCOMES if self.mission else DEFAULT_OUTCOMES
        return statistics(
            self.dataset,
            outcomes=base + tuple(self.study.dispersions.outcomes),
            events=self.study.dispersions.events,
            parameters=self.study.dispersions.parameters,
        )

    def plot(self, folder: str | Path) -> list[Path]:
        """The study's plots (:func:`plot`) in ``folder``; the files written."""
        base = (
            ("miss_distance", "closest_approach", "nz_max")
            if self.mission
            else ("altitude_min", "nz_max", "V_min", "alpha_max")
        )
        return plot(
            self.dataset, folder, outcomes=tuple(self.study.dispersions.outcomes) or base, parameters=self.study.names
        )


def run_montecarlo(
    study: Study,
    *,
    out: str | Path = "out",
    scheduler: str | None = None,
    workers: int | None = None,
    chunk: int | None = None,
    retries: int = 2,
    progress: Callable[[int, int], None] | None = None,
    keep_chunks: bool = False,
) -> MonteCarloResult:
    """Fly a study: chunks of runs in this process or on a Dask cluster.

    The chunks (:func:`flightdyn.distributed.map_chunks`) are gathered into
    ``OUT/montecarlo.nc``; a second call with the same folder and study resumes (returns the
    finished file, or computes only the runs an interrupted call did not finish).

    Parameters
    ----------
    study : Study
        From :func:`prepare_study`.
    out : str or pathlib.Path, optional
        The folder.
    scheduler : str or None, optional
        ``'serial'`` (this process), ``'local'`` (a Dask cluster over this machine's cores) or
        a Dask scheduler's address; None: ``'local'`` when there are two chunks to compute and
        two cores, else this process.
    workers : int or None, optional
        Workers of a local cluster.
    chunk : int or None, optional
        Runs per chunk (:func:`flightdyn.distributed.default_chunk`).
    retries : int, optional
        Retries of a failed chunk on a cluster.
    progress : callable, optional
        ``progress(done, total)`` after each chunk.
    keep_chunks : bool, optional
        Keep the chunk files after gathering.

    Returns
    -------
    MonteCarloResult

    Examples
    --------
    >>> import tempfile
    >>> from flightdyn.montecarlo import prepare_study, run_montecarlo
    >>> study = prepare_study("navion", "navion-dispersions", scenario="navion-scenario", runs=8, duration=5.0)
    >>> with tempfile.TemporaryDirectory() as out:
    ...     result = run_montecarlo(study, out=out)
    ...     stats = result.statistics()
    >>> stats["runs"], stats["failed"], sorted(stats["stop_reasons"])
    (8, 0, ['duration'])
    """
    from .distributed import map_chunks

    out = Path(out)
    file = out / "montecarlo.nc"
    attrs = {
        "title": f"Monte Carlo: {study.aircraft.name}"
        + (f", {study.scenario_file}" if study.scenario_file else ", level flight from the default start"),
        "aircraft": study.aircraft_file,
        "scenario": study.scenario_file or "",
        "dispersions": study.dispersions.file,
        "runs": study.runs,
        "seed": study.seed,
        "parameters": ", ".join(f"{p.name}: {p.describe()}" for p in study.dispersions.parameters),
    }
    ds, info = map_chunks(
        run_chunk,
        study,
        study.runs,
        out=file,
        key=study.key,
        dim="run",
        chunk=chunk,
        scheduler=scheduler,
        workers=workers,
        retries=retries,
        progress=progress,
        attrs=attrs,
        keep_chunks=keep_chunks,
    )
    return MonteCarloResult(ds, file, study, info)


# ----------------------------------------------------------------------------- missions
#: outcome codes of a mission run (flightdyn.morphing.mission.judge)
MISSION_OUTCOMES = {0: "hit-window", 1: "hit-building", 2: "miss"}


@dataclass
class MissionStudy:
    """A Monte Carlo of a window mission of the morphing MAV (:mod:`flightdyn.morphing.mission`).

    Made by :func:`mission_study`.

    Parameters
    ----------
    mission : flightdyn.morphing.mission.Mission
    design : flightdyn.morphing.mission.Design
        Its controllers, designed once, on the linear models of the undisturbed airplane.
    variant : str
        The schedule flown.
    environment_raw : dict
        The nominal wind section (north, east, down, gust, turbulence).
    file : str
        The dispersion file.
    dispersions : Dispersions
    runs : int
    seed : int
    values : ndarray
        (runs, k) the drawn values, SI.
    seeds : ndarray or None
        The turbulence seeds.
    key : str
        The study's key.
    output_rate : float, optional
        [Hz] of the recorded points.
    """

    mission: Any
    design: Any
    variant: str
    environment_raw: dict  # the nominal wind section (north, east, down, gust, turbulence)
    file: str
    dispersions: Dispersions
    runs: int
    seed: int
    values: np.ndarray
    seeds: np.ndarray | None
    key: str
    output_rate: float = 100.0

    @property
    def names(self) -> list[str]:
        """The dispersed parameters' names."""
        return self.dispersions.names

    def env(self, i: int):
        """Run i's environment (:class:`flightdyn.dynamics.Environment`), its turbulence seed its own."""
        from .io.files import scenario_from_mapping
        from .scenario import scenario_environment

        raw = {"wind": copy.deepcopy(self.environment_raw)}
        for p, v in zip(self.dispersions.parameters, self.values[i]):
            _set(raw, p.path, _written(p, v))
        spec, file = scenario_from_mapping(raw, self.file, Path(self.file).parent)
        env = scenario_environment(spec, file)
        if self.seeds is not None and env.turbulence is not None:
            env = replace(env, turbulence=replace(env.turbulence, seed=int(self.seeds[i])))
        return env

    def flight(self) -> dict:
        """What every run shares, as :func:`flightdyn.morphing.mission.fly` flies them.

        Returns
        -------
        dict
            Keywords of :func:`flightdyn.batch.simulate_batch`: the start state and controls,
            the schedule, the controllers, the duration, step, output rate and stop criteria.
        """
        from dataclasses import replace as dc_replace

        from .morphing.mission import _start_state, config_schedule, profile
        from .simulation import StopCriteria

        m, des = self.mission, self.design
        times, vals = profile(m, self.variant)
        start = des.starts[float(vals[0])]
        ctl = dc_replace(des.controller, start=start)
        blocks = ctl.blocks() if hasattr(ctl, "blocks") else (ctl.block(),)
        return {
            "x0": _start_state(m, start),
            "controls": start.controls,
            "config": config_schedule(m, self.variant),
            "controllers": blocks,
            "duration": m.duration,
            "dt": m.step,
            "output_rate": self.output_rate,
            "stop": StopCriteria(altitude_min=0.0),
        }


def mission_study(
    mission: str | Path,
    dispersions: str | Path | Mapping,
    *,
    runs: int = 100,
    seed: int = 0,
    variant: str = "fast",
    vehicle: str | Path | None = None,
    design=None,
) -> MissionStudy:
    """A Monte Carlo of a window mission flown by the morphing MAV, with the environment dispersed.

    The dispersion file's ``environment:`` key is the nominal wind section (as a scenario's
    ``wind:``: ``north``, ``east``, ``down``, ``gust``, ``turbulence``), its paths
    ``wind.east``, ``wind.gust.amplitude``, ... disperse it; a turbulence record of its own
    seed per run.

    Parameters
    ----------
    mission : str or pathlib.Path
        ``'dive'``, ``'turn'`` or a mission file.
    dispersions : str, pathlib.Path or mapping
        The dispersion file.
    runs : int, optional
        Number of runs.
    seed : int, optional
        The seed of the draws.
    variant : str, optional
        The schedule flown (:func:`flightdyn.morphing.mission.profile`).
    vehicle : str or pathlib.Path, optional
        A vehicle file; the bundled one by default.
    design : flightdyn.morphing.mission.Design, optional
        A :func:`flightdyn.morphing.mission.design` made already.

    Returns
    -------
    MissionStudy
    """
    from .io.files import _suggest, read_yaml
    from .morphing.mission import load_mission
    from .morphing.mission import design as make_design

    if isinstance(runs, bool) or not isinstance(runs, (int, np.integer)) or runs < 1:
        raise InputError(file="argument", field="--runs", value=runs, expected="a whole number of runs, 1 or more")
    _check_seed(seed)
    m = load_mission(str(mission))
    if variant not in m.schedules:
        raise InputError(
            f"argument: field '--variant': '{variant}' is not a schedule of the {m.name} mission"
            f"{_suggest(variant, list(m.schedules))}",
            file="argument",
            field="--variant",
            value=variant,
        )
    if isinstance(dispersions, Mapping):
        raw, file = dict(dispersions), "dispersions"
    else:
        path = _dispersion_path(dispersions)
        raw, file = read_yaml(path, "dispersions"), str(path)
    env_raw = raw.pop("environment", None) or {}
    if not isinstance(env_raw, Mapping):
        raise InputError(
            file=file,
            field="environment",
            value=env_raw,
            expected="a wind section: north, east, down, gust, turbulence",
        )
    for key in raw:
        if key not in RESERVED and not str(key).startswith("wind."):
            raise InputError(
                f"{file}: field '{key}' cannot be dispersed in a mission study: its runs share the "
                f"airplane, its start and its controllers; disperse the environment (wind.north, "
                f"wind.east, wind.down, wind.gust.amplitude, wind.gust.start, ...)",
                file=file,
                field=key,
            )
    disp = load_dispersions(raw, aircraft_raw={}, scenario_raw={"wind": dict(env_raw)}, file=file, mission=True)
    from .io.files import scenario_from_mapping

    spec, _ = scenario_from_mapping({"wind": dict(env_raw)}, file, Path(file).parent)  # checks the section
    des = design if design is not None else make_design(m, v=None if vehicle is None else _vehicle(vehicle))
    values = disp.sample(int(runs), int(seed))
    seeds = turbulence_seeds(int(runs), int(seed)) if spec.wind.turbulence is not None else None
    from . import __version__
    from .distributed import study_key

    key = study_key(
        "mission", __version__, m.raw, str(vehicle), variant, dict(env_raw), _flown(disp.raw), int(runs), int(seed)
    )
    return MissionStudy(m, des, variant, dict(env_raw), file, disp, int(runs), int(seed), values, seeds, key)


def _vehicle(name):
    from .morphing import load_vehicle

    return load_vehicle(name)


def run_mission_chunk(study: MissionStudy, items, threads: int | None = None):
    """Fly some runs of a mission study (the chunk function of :func:`run_mission_montecarlo`).

    Parameters
    ----------
    study : MissionStudy
    items : array_like
        The runs' indices.
    threads : int or None, optional
        Threads of the batch kernel.

    Returns
    -------
    xarray.Dataset
        Over ``run``: ``outcome`` (0 hit-window, 1 hit-building, 2 miss), the miss distance at
        the window plane and the closest approach to the window centre [m], the impact time
        [s], the stop code and the summary channels.
    """
    import warnings

    import xarray as xr

    from .batch import simulate_batch
    from .morphing.mission import judge

    items = np.asarray(items, dtype=np.int64)
    shared = study.flight()
    members = [{"env": study.env(int(i))} for i in items]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        res = simulate_batch(study.design.aircraft, members, inertia_rates=True, threads=threads, **shared)
    n = items.size
    code = {v: k for k, v in MISSION_OUTCOMES.items()}
    data: dict = {
        "outcome": np.zeros(n, np.int32),
        "miss_distance": np.full(n, np.nan),
        "closest_approach": np.full(n, np.nan),
        "impact_time": np.full(n, np.nan),
        "stop_code": res.stop_code.astype(np.int32),
        "stop_time": res.stop_time,
    }
    for ci, c in enumerate(CHANNELS):
        data[f"{c}_min"], data[f"{c}_max"], data[f"{c}_final"] = (
            res.summary_min[:, ci],
            res.summary_max[:, ci],
            res.summary_final[:, ci],
        )
    for j in range(n):
        t, xs, _ = res.histories[j]
        P = np.column_stack([xs[:, 0], xs[:, 1], -xs[:, 2]])
        o = judge(t, P, study.mission)
        data["outcome"][j] = code[o.outcome]
        data["miss_distance"][j] = np.nan if o.miss_distance is None else o.miss_distance
        data["closest_approach"][j] = o.closest_approach
        data["impact_time"][j] = np.nan if o.time is None else o.time
    units = {
        "outcome": "1",
        "miss_distance": "m",
        "closest_approach": "m",
        "impact_time": "s",
        "stop_code": "1",
        "stop_time": "s",
    }
    ds = xr.Dataset(
        {k: ("run", v, {"units": units.get(k) or outcome_unit(k)}) for k, v in data.items()},
        coords={"run": items.astype(np.int32)},
    )
    ds["outcome"].attrs["long_name"] = "mission outcome: " + ", ".join(f"{k} {v}" for k, v in MISSION_OUTCOMES.items())
    ds["stop_code"].attrs["long_name"] = STOP_CODE_NAME
    for jp, p in enumerate(study.dispersions.parameters):
        ds.coords[p.name] = (
            "run",
            study.values[items, jp],
            {"units": p.unit, "long_name": f"{p.name}: {p.describe()}"},
        )
    if study.seeds is not None:
        ds.coords["turbulence_seed"] = ("run", study.seeds[items].astype(np.int32))
    return ds


def run_mission_montecarlo(
    study: MissionStudy,
    *,
    out: str | Path = "out",
    scheduler: str | None = None,
    workers: int | None = None,
    chunk: int | None = None,
    retries: int = 2,
    progress: Callable[[int, int], None] | None = None,
) -> MonteCarloResult:
    """Fly a mission study (as :func:`run_montecarlo`), into ``OUT/montecarlo_MISSION.nc``.

    Parameters
    ----------
    study : MissionStudy
    out : str or pathlib.Path, optional
    scheduler : str or None, optional
    workers : int or None, optional
    chunk : int or None, optional
    retries : int, optional
    progress : callable, optional
        As for :func:`run_montecarlo`.

    Returns
    -------
    MonteCarloResult
    """
    from .distributed import map_chunks

    file = Path(out) / f"montecarlo_{study.mission.name}.nc"
    attrs = {
        "title": f"Monte Carlo: the {study.mission.kind} mission ({study.mission.name}), {study.variant} schedule",
        "mission": study.mission.file,
        "variant": study.variant,
        "dispersions": study.file,
        "runs": study.runs,
        "seed": study.seed,
        "parameters": ", ".join(f"{p.name}: {p.describe()}" for p in study.dispersions.parameters),
    }
    ds, info = map_chunks(
        run_mission_chunk,
        study,
        study.runs,
        out=file,
        key=study.key,
        dim="run",
        chunk=chunk,
        scheduler=scheduler,
        workers=workers,
        retries=retries,
        progress=progress,
        attrs=attrs,
    )
    return MonteCarloResult(ds, file, study, info)


# ----------------------------------------------------------------------------- statistics
def _normal_quantile(p: float) -> float:
    """The standard normal distribution's quantile (scipy.special's ``ndtri``: the
    statistics need no ``scipy.stats``, whose import takes longer than the statistics)."""
    from scipy.special import ndtri

    return float(ndtri(p))


def wilson(k: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The Wilson score interval of a probability from k successes in n trials (Wilson 1927).

    Parameters
    ----------
    k : int
        Successes.
    n : int
        Trials.
    confidence : float, optional
        The confidence level.

    Returns
    -------
    tuple of float
        (low, high); NaN for no trials.

    Examples
    --------
    >>> from flightdyn.montecarlo import wilson
    >>> [round(v, 4) for v in wilson(0, 100)]          # none in 100: still up to 3.7 %
    [0.0, 0.037]
    """
    if n <= 0:
        return (math.nan, math.nan)
    z = _normal_quantile(0.5 + confidence / 2)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z / d * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # at k = 0 the lower limit is 0 and at k = n the upper is 1, exactly (c = h there); the
    # rounding of c - h would leave 1e-19 or 0.9999999999999999
    return (0.0 if k == 0 else max(0.0, c - h)), (1.0 if k == n else min(1.0, c + h))


def mean_interval(x: np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The normal (central-limit) interval of the mean: mean +/- z s / sqrt(n).

    Parameters
    ----------
    x : ndarray
        The sample.
    confidence : float, optional
        The confidence level.

    Returns
    -------
    tuple of float
        (low, high); NaN for fewer than two values.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.montecarlo import mean_interval
    >>> [round(v, 3) for v in mean_interval(np.array([1.0, 2.0, 3.0, 4.0]))]
    [1.235, 3.765]
    """
    n = x.size
    if n < 2:
        return (math.nan, math.nan)
    z = _normal_quantile(0.5 + confidence / 2)
    m, s = float(np.mean(x)), float(np.std(x, ddof=1))
    return m - z * s / math.sqrt(n), m + z * s / math.sqrt(n)


def std_interval(x: np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The chi-square interval of the standard deviation (exact for a normal sample).

    Parameters
    ----------
    x : ndarray
        The sample.
    confidence : float, optional
        The confidence level.

    Returns
    -------
    tuple of float
        (low, high); NaN for fewer than two values.
    """
    from scipy.special import chdtri  # the chi-square quantile of the upper tail

    n = x.size
    if n < 2:
        return (math.nan, math.nan)
    s = float(np.std(x, ddof=1))
    a = (1 - confidence) / 2
    return s * math.sqrt((n - 1) / chdtri(n - 1, a)), s * math.sqrt((n - 1) / chdtri(n - 1, 1 - a))


def quantile_interval(x: np.ndarray, q: float, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The distribution-free interval of a quantile between two order statistics.

    Their ranks bracket n q with binomial probability >= confidence (Hahn & Meeker 1991).

    Parameters
    ----------
    x : ndarray
        The sample.
    q : float
        The quantile, 0 < q < 1.
    confidence : float, optional
        The confidence level.

    Returns
    -------
    tuple of float
        (low, high); infinite where the sample is too small to bound it, NaN for fewer than
        two values.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.montecarlo import quantile_interval
    >>> quantile_interval(np.arange(1.0, 101.0), 0.5)
    (40.0, 61.0)
    """
    from scipy.special import bdtr  # the binomial distribution function

    n = x.size
    if n < 2:
        return (math.nan, math.nan)
    xs = np.sort(x)
    a = (1 - confidence) / 2
    cdf = bdtr(np.arange(n + 1), n, q)  # P(B <= k), k = 0..n
    # the binomial quantile: the least k with P(B <= k) >= p
    lo = int(np.searchsorted(cdf, a, side="left"))  # rank (1-based) l: P(B < l) <= a
    hi = int(np.searchsorted(cdf, 1 - a, side="left")) + 1  # rank u: P(B >= u) <= a
    return (float(xs[lo - 1]) if lo >= 1 else -math.inf, float(xs[hi - 1]) if hi <= n else math.inf)


def _output(name: str, unit: str, value):
    from .results import output_value

    return output_value(name, value, unit)


def statistics(
    ds,
    *,
    outcomes: Sequence[str] = DEFAULT_OUTCOMES,
    events: Mapping | None = None,
    parameters: Sequence[Parameter] = (),
    confidence: float = CONFIDENCE,
) -> dict:
    """Summary statistics of a study's dataset, JSON-ready by the unit rule (angles in degrees under ``*_deg``).

    Parameters
    ----------
    ds : xarray.Dataset
        A study's dataset.
    outcomes : sequence of str, optional
        The result variables to report.
    events : mapping, optional
        Name -> a parsed event (:func:`parse_event`).
    parameters : sequence of Parameter, optional
        The dispersed parameters.
    confidence : float, optional
        The confidence level of the intervals.

    Returns
    -------
    dict
        ``runs``, ``flown``, ``failed``, ``stop_reasons``, ``events`` and a mission's
        ``mission_outcomes`` (count, ``of``: the runs the probability is over, probability and
        its Wilson interval: a stop reason's is over every run, ``failed`` being one of them, a
        mission outcome's over every run too (a failed run has none), an event's over the
        runs that flew), ``outcomes`` (mean and its interval, standard deviation and
        its chi-square interval, min, max, the 5, 50 and 95 % quantiles with their
        order-statistic intervals; over the runs that flew), ``parameters`` (the sample's
        mean and standard deviation against the distribution's).
    """
    code = ds["stop_code"].values
    n = int(code.size)
    flew = code >= 0
    nf = int(flew.sum())
    out: dict = {"runs": n, "flown": nf, "failed": n - nf, "confidence": confidence}
    if n - nf:
        msgs = str(ds.attrs.get("errors", ""))
        out["failed_runs"] = {"count": n - nf, "first": msgs.split("\n")[0] if msgs else ""}
    reasons: dict = {}
    for reason in sorted(set(STOP_REASONS.values())):
        k = int(np.isin(code, [c for c, v in STOP_REASONS.items() if v == reason]).sum())
        if k or reason == "duration":
            lo, hi = wilson(k, n, confidence)
            reasons[reason] = {"count": k, "of": n, "probability": k / n, "interval": [lo, hi]}
    out["stop_reasons"] = reasons
    if "outcome" in ds:  # a mission study: the outcomes' probabilities
        oc = ds["outcome"].values
        out["mission_outcomes"] = {}
        for c, label in MISSION_OUTCOMES.items():
            k = int(np.sum(oc == c))
            lo, hi = wilson(k, n, confidence)
            out["mission_outcomes"][label] = {"count": k, "of": n, "probability": k / n, "interval": [lo, hi]}
    ev = {}
    for name, e in (events or {}).items():
        mask = event_mask(ds, e)
        k = int(mask.sum())
        lo, hi = wilson(k, nf, confidence)
        cond = (
            f"{e[0]} {e[1]} {e[2]}"
            if e[0] == "stop_reason"
            else f"{e[0]} {e[1]} {e[2]:.6g}" + ("" if outcome_unit(e[0]) == "1" else f" {outcome_unit(e[0])}")
        )
        ev[name] = {
            "condition": cond,
            "count": k,
            "of": nf,
            "probability": k / nf if nf else math.nan,
            "interval": [lo, hi],
        }
    out["events"] = ev
    stats: dict = {}
    for name in dict.fromkeys(outcomes):
        x = ds[name].values[flew]
        x = x[np.isfinite(x)]
        unit = outcome_unit(name)
        if x.size == 0:
            key, _, u = _output(name, unit, None)
            stats[key] = {"unit": u, "n": 0}
            continue

        def conv(v):
            return _output(name, unit, v)[1]

        key, _, u = _output(name, unit, 0.0)
        m_lo, m_hi = mean_interval(x, confidence)
        s_lo, s_hi = std_interval(x, confidence)
        entry = {
            "unit": u,
            "n": int(x.size),
            "mean": conv(float(np.mean(x))),
            "mean_interval": [conv(m_lo), conv(m_hi)],
            "std": conv(float(np.std(x, ddof=1))) if x.size > 1 else math.nan,
            "std_interval": [conv(s_lo), conv(s_hi)],
            "min": conv(float(np.min(x))),
            "max": conv(float(np.max(x))),
        }
        for q in (0.05, 0.5, 0.95):
            lo, hi = quantile_interval(x, q, confidence)
            entry[f"p{int(round(q * 100)):02d}"] = {
                "value": conv(float(np.quantile(x, q))),
                "interval": [conv(lo), conv(hi)],
            }
        stats[key] = entry
    out["outcomes"] = stats
    par = {}
    for p in parameters:
        if p.name not in ds.coords:
            continue
        x = ds[p.name].values
        if p.kind == "normal":
            want_m, want_s = p.a, p.b
        else:
            want_m, want_s = 0.5 * (p.a + p.b), (p.b - p.a) / math.sqrt(12.0)
        key, _, u = _output(p.name, p.unit, 0.0)
        par[key] = {
            "unit": u,
            "distribution": p.describe(),
            "nominal": _output(p.name, p.unit, p.nominal)[1],
            "sample_mean": _output(p.name, p.unit, float(np.mean(x)))[1],
            "sample_std": _output(p.name, p.unit, float(np.std(x, ddof=1)) if x.size > 1 else math.nan)[1],
            "mean": _output(p.name, p.unit, want_m)[1],
            "std": _output(p.name, p.unit, want_s)[1],
        }
    out["parameters"] = par
    return out


# ----------------------------------------------------------------------------- plots
def plot(ds, folder: str | Path, *, outcomes: Sequence[str], parameters: Sequence[str]) -> list[Path]:
    """Plots of a study: histograms of the outcomes and scatter plots against the parameters.

    SI except angles, in degrees.

    Parameters
    ----------
    ds : xarray.Dataset
        A study's dataset.
    folder : str or pathlib.Path
        Where to write them.
    outcomes : sequence of str
        The result variables (the first six).
    parameters : sequence of str
        The dispersed parameters (the first six).

    Returns
    -------
    list of pathlib.Path
        ``montecarlo_histograms.png`` and ``montecarlo_scatter.png``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    flew = ds["stop_code"].values >= 0
    outcomes = list(dict.fromkeys(outcomes))[:6]
    params = list(parameters)[:6]

    def values(name, unit):
        x = np.asarray(ds[name].values, float)
        key, x, u = _output(name, unit, x)
        return x, f"{key} [{u}]" if u not in ("", "1") else key

    paths = []
    nc = min(3, len(outcomes))
    nr = math.ceil(len(outcomes) / nc)
    fig, axes = plt.subplots(nr, nc, figsize=(4.2 * nc, 3.2 * nr), squeeze=False)
    for ax, name in zip(axes.ravel(), outcomes):
        x, label = values(name, outcome_unit(name))
        x = x[flew & np.isfinite(x)]
        ax.hist(x, bins=max(10, min(60, int(math.sqrt(max(x.size, 1))) * 2)), color="C0", alpha=0.8)
        if x.size:
            ax.axvline(float(np.mean(x)), color="k", lw=1, label="mean")
            ax.axvline(float(np.quantile(x, 0.05)), color="k", lw=0.8, ls="--", label="5 / 95 %")
            ax.axvline(float(np.quantile(x, 0.95)), color="k", lw=0.8, ls="--")
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
        ax.grid(True, alpha=0.3)
    for ax in axes.ravel()[len(outcomes) :]:
        ax.set_visible(False)
    axes.ravel()[0].legend(fontsize=7)
    fig.suptitle(f"{ds.attrs.get('title', 'Monte Carlo')}: {int(flew.sum())} runs", fontsize=9)
    fig.tight_layout()
    p = folder / "montecarlo_histograms.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    paths.append(p)
    if params:
        fig, axes = plt.subplots(
            len(outcomes), len(params), figsize=(3.2 * len(params), 2.6 * len(outcomes)), squeeze=False
        )
        for i, name in enumerate(outcomes):
            y, ylabel = values(name, outcome_unit(name))
            for j, par in enumerate(params):
                unit = str(ds[par].attrs.get("units", ""))
                x, xlabel = values(par, unit)
                ax = axes[i, j]
                ax.scatter(x[flew], y[flew], s=4, alpha=0.5)
                if (~flew).any():
                    ax.scatter(
                        x[~flew],
                        np.full(int((~flew).sum()), np.nanmin(y) if np.isfinite(y).any() else 0),
                        s=8,
                        marker="x",
                        color="r",
                        label="failed",
                    )
                if i == len(outcomes) - 1:
                    ax.set_xlabel(xlabel, fontsize=8)
                if j == 0:
                    ax.set_ylabel(ylabel, fontsize=8)
                ax.tick_params(labelsize=7)
                ax.grid(True, alpha=0.3)
        fig.tight_layout()
        p = folder / "montecarlo_scatter.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        paths.append(p)
    return paths


__all__ = [
    "load_dispersions",
    "prepare_study",
    "run_montecarlo",
    "run_chunk",
    "statistics",
    "wilson",
    "mean_interval",
    "std_interval",
    "quantile_interval",
    "plot",
    "Study",
    "Dispersions",
    "Parameter",
    "MonteCarloResult",
    "outcome_names",
    "DEFAULT_OUTCOMES",
]
