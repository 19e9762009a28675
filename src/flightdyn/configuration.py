"""Configuration (morphing) variables and their schedules.

An aircraft declares its configuration variables (``Aircraft.configuration``: name ->
:class:`ConfigSpec`, e.g. the four sweep angles of a multi-joint morphing wing).  A run
takes a :class:`ConfigSchedule`: the configuration vector and its rate over time, which
aerodynamics, mass, inertia and the inertia rate all see (``simulate(..., config=...)``);
trim and linearisation take a fixed configuration (a mapping name -> value).

>>> s = ConfigSchedule.steps(["mu1"], [[0.0], [0.5]], rate=0.25, dwell=2.0)
>>> s.times.tolist(), s.values[:, 0].tolist()
([0.0, 2.0, 4.0, 6.0], [0.0, 0.0, 0.5, 0.5])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from .errors import InputError


@dataclass(frozen=True)
class ConfigSpec:
    """A configuration variable: its range (SI: rad for a joint angle) and default value."""

    name: str
    min: float
    max: float
    default: float = 0.0
    unit: str = "rad"
    description: str = ""


@dataclass(frozen=True)
class ConfigSchedule:
    """Configuration values at knot ``times`` [s] (values: (n_knots, n_variables), SI),
    piecewise linear between knots (the rate is each segment's slope), or with ``smooth`` a
    cosine transition whose rate is continuous and zero at every knot (no jump in I_dot).
    Held before the first and after the last knot."""

    names: tuple[str, ...]
    times: np.ndarray
    values: np.ndarray
    smooth: bool = False

    def __post_init__(self):
        t = np.asarray(self.times, dtype=float).ravel()
        v = np.asarray(self.values, dtype=float).reshape(t.size, -1) if t.size else np.zeros((0, 0))
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "values", v)
        object.__setattr__(self, "names", tuple(self.names))
        if t.size == 0 or v.shape[1] != len(self.names):
            raise InputError(
                field="config",
                value=f"{t.size} knots x {v.shape[1] if v.ndim == 2 else 0} values",
                expected=f"at least one knot with a value for each of {', '.join(self.names)}",
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
            raise InputError(field="config", value="non-finite time or value", expected="finite numbers")
        if t.size > 1 and np.any(np.diff(t) <= 0):
            raise InputError(field="config.time", value=t.tolist(), expected="strictly increasing knot times")

    # ---- constructors
    @classmethod
    def constant(cls, values: Mapping[str, float]) -> "ConfigSchedule":
        """A fixed configuration."""
        names = tuple(values)
        return cls(names, np.zeros(1), np.array([[float(values[n]) for n in names]]))

    @classmethod
    def linear(cls, names: Sequence[str], times, values, smooth: bool = False) -> "ConfigSchedule":
        """Knots (times, values), piecewise linear (or ``smooth``)."""
        return cls(tuple(names), np.asarray(times, float), np.asarray(values, float), smooth)

    @classmethod
    def steps(
        cls, names: Sequence[str], sets, *, rate: float, dwell: float, start: float = 0.0, smooth: bool = False
    ) -> "ConfigSchedule":
        """Move through the configuration ``sets`` one after the other: hold each for
        ``dwell`` seconds, then move to the next with every variable at most at ``rate``
        [unit/s] (all variables arrive together)."""
        sets = np.asarray(sets, dtype=float)
        if sets.ndim != 2 or sets.shape[1] != len(tuple(names)):
            raise InputError(
                field="config.sets", value=sets.shape, expected=f"a list of sets of {len(tuple(names))} values"
            )
        if not (rate > 0 and np.isfinite(rate)) or not (dwell >= 0 and np.isfinite(dwell)):
            raise InputError(
                field="config",
                value={"rate": rate, "dwell": dwell},
                expected="a positive finite rate and a non-negative dwell",
            )
        times, vals = [start], [sets[0]]
        t = start
        for k in range(len(sets)):
            if dwell > 0:
                t += dwell
                times.append(t)
                vals.append(sets[k])
            if k + 1 < len(sets):
                move = float(np.max(np.abs(sets[k + 1] - sets[k])))
                if move == 0:
                    continue
                t += move / rate
                times.append(t)
                vals.append(sets[k + 1])
        return cls(tuple(names), np.array(times), np.array(vals), smooth)

    # ---- evaluation (Python side; the engine runs the same kernel)
    def at(self, t: float) -> tuple[dict[str, float], dict[str, float]]:
        """(values, rates) at time t, by name."""
        from .engine.models import schedule
        from .engine.pack import TableStore

        ts = TableStore()
        tid = ts.add([self.times], self.values)
        TG, TI, TV = ts.arrays()
        val = np.zeros(len(self.names))
        rate = np.zeros(len(self.names))
        schedule(tid, self.smooth, float(t), TG, TI, TV, val, rate)
        return dict(zip(self.names, val.tolist())), dict(zip(self.names, rate.tolist()))

    def sample(self, ts) -> tuple[np.ndarray, np.ndarray]:
        """Values and rates at the instants ``ts``: two arrays (len(ts), n_variables)."""
        from .engine.models import schedule_batch
        from .engine.pack import TableStore

        store = TableStore()
        tid = store.add([self.times], self.values)
        TG, TI, TV = store.arrays()
        ts = np.ascontiguousarray(np.asarray(ts, dtype=float).ravel())
        val = np.empty((ts.size, len(self.names)))
        rate = np.empty_like(val)
        schedule_batch(tid, self.smooth, ts, TG, TI, TV, val, rate)
        return val, rate

    def check(self, specs: Mapping[str, ConfigSpec], file: str | None = None, field: str = "config") -> None:
        """Refuse variables the aircraft does not have and values outside their ranges."""
        for k, n in enumerate(self.names):
            if n not in specs:
                raise InputError(
                    file=file,
                    field=f"{field}.{n}",
                    value=n,
                    expected=f"a configuration variable of the aircraft ({', '.join(specs) or 'it has none'})",
                )
            lo, hi = specs[n].min, specs[n].max
            v = self.values[:, k]
            bad = (v < lo - 1e-12) | (v > hi + 1e-12)
            if np.any(bad):
                i = int(np.argmax(bad))
                raise InputError(
                    file=file,
                    field=f"{field}.{n}",
                    value=float(v[i]),
                    expected=f"a value in the range of {n}, {lo:g} to {hi:g} {specs[n].unit} "
                    f"(knot at t = {self.times[i]:g} s)",
                )

    def check_ranges(
        self, ranges: Mapping[str, tuple[float, float]], what: str, file: str | None = None, field: str = "config"
    ) -> None:
        """Refuse values outside ``ranges`` (name -> (lo, hi)), e.g. the grid of a model's table."""
        for k, n in enumerate(self.names):
            if n not in ranges:
                continue
            lo, hi = ranges[n]
            v = self.values[:, k]
            bad = (v < lo - 1e-12) | (v > hi + 1e-12)
            if np.any(bad):
                i = int(np.argmax(bad))
                raise InputError(
                    file=file,
                    field=f"{field}.{n}",
                    value=float(v[i]),
                    expected=f"a value inside {what}, {lo:g} to {hi:g} (knot at t = {self.times[i]:g} s)",
                )

    def pack(self, ctx) -> int:
        """A 1-D table over time with the aircraft's configuration vector (variables not in
        the schedule stay at 0... at their default, filled by the caller)."""
        order = ctx.config_names
        vals = np.zeros((self.times.size, len(order)))
        for k, n in enumerate(order):
            if n in self.names:
                vals[:, k] = self.values[:, self.names.index(n)]
            else:
                vals[:, k] = getattr(ctx, "config_defaults", {}).get(n, 0.0)
        return ctx.tables.add([self.times], vals)


def as_schedule(config, specs: Mapping[str, ConfigSpec]) -> ConfigSchedule | None:
    """A schedule from a schedule, a mapping (fixed configuration) or None (the defaults)."""
    if config is None:
        return ConfigSchedule.constant({n: s.default for n, s in specs.items()}) if specs else None
    if isinstance(config, ConfigSchedule):
        return config
    if isinstance(config, Mapping):
        full = {n: s.default for n, s in specs.items()}
        full.update({k: float(v) for k, v in config.items()})
        return ConfigSchedule.constant(full)
    raise InputError(
        field="config", value=type(config).__name__, expected="a ConfigSchedule or a mapping name -> value"
    )


def schedule_from_spec(
    spec, specs: Mapping[str, ConfigSpec], file: str | None = None, field: str = "config"
) -> ConfigSchedule:
    """A schedule from a scenario file's ``config:`` section (units accepted)::

        config: {mu1: 10 deg, mu2: 0 deg}                         # fixed
        config: {time: [0 s, 2 s, 4 s], values: {mu1: [0 deg, 30 deg, 30 deg]}, smooth: true}
        config: {steps: [{mu1: 0 deg}, {mu1: 30 deg}], rate: 30 deg/s, dwell: 2 s}

    Variables not named keep their default value."""
    from .units import to_si

    if not isinstance(spec, dict) or not spec:
        raise InputError(
            file=file,
            field=field,
            value=spec,
            expected="a mapping: fixed values {NAME: VALUE}, knots {time: [...], values: {...}} "
            "or steps {steps: [...], rate: ..., dwell: ...}",
        )

    def value(v, where, name):
        unit = specs[name].unit if name in specs else "rad"
        kind = "angle" if unit == "rad" else "length" if unit == "m" else "dimensionless"
        return float(to_si(v, kind, field=where, file=file))

    def names_ok(names, where):
        for n in names:
            if n not in specs:
                raise InputError(
                    file=file,
                    field=f"{where}.{n}",
                    value=n,
                    expected=f"a configuration variable of the aircraft ({', '.join(specs) or 'it has none'})",
                )

    defaults = {n: s.default for n, s in specs.items()}
    smooth = bool(spec.get("smooth", False))
    if "time" in spec or "values" in spec:
        extra = set(spec) - {"time", "values", "smooth"}
        if extra or not isinstance(spec.get("values"), dict) or not isinstance(spec.get("time"), list):
            raise InputError(
                file=file,
                field=field,
                value=sorted(spec),
                expected="{time: [t0, t1, ...], values: {NAME: [v0, v1, ...]}, smooth: false}",
            )
        times = [float(to_si(t, "time", field=f"{field}.time", file=file)) for t in spec["time"]]
        names_ok(spec["values"], f"{field}.values")
        names = tuple(specs)
        vals = np.array([[defaults[n]] * len(times) for n in names], dtype=float).T.reshape(len(times), len(names))
        for n, vs in spec["values"].items():
            if not isinstance(vs, list) or len(vs) != len(times):
                raise InputError(
                    file=file, field=f"{field}.values.{n}", value=vs, expected=f"{len(times)} values, one per time"
                )
            vals[:, names.index(n)] = [value(v, f"{field}.values.{n}", n) for v in vs]
        sch = ConfigSchedule(names, np.array(times), vals, smooth)
    elif "steps" in spec:
        extra = set(spec) - {"steps", "rate", "dwell", "smooth", "start"}
        if extra or not isinstance(spec["steps"], list) or not spec["steps"]:
            raise InputError(
                file=file,
                field=field,
                value=sorted(spec),
                expected="{steps: [{NAME: VALUE, ...}, ...], rate: 30 deg/s, dwell: 2 s}",
            )
        names = tuple(specs)
        sets = []
        for k, st in enumerate(spec["steps"]):
            if not isinstance(st, dict):
                raise InputError(file=file, field=f"{field}.steps[{k}]", value=st, expected="{NAME: VALUE, ...}")
            names_ok(st, f"{field}.steps[{k}]")
            row = dict(defaults)
            row.update({n: value(v, f"{field}.steps[{k}].{n}", n) for n, v in st.items()})
            sets.append([row[n] for n in names])
        rate = float(to_si(spec.get("rate", "30 deg/s"), "angular_rate", field=f"{field}.rate", file=file))
        dwell = float(to_si(spec.get("dwell", "0 s"), "time", field=f"{field}.dwell", file=file))
        start = float(to_si(spec.get("start", "0 s"), "time", field=f"{field}.start", file=file))
        sch = ConfigSchedule.steps(names, sets, rate=rate, dwell=dwell, start=start, smooth=smooth)
    else:
        names_ok(spec, field)
        full = dict(defaults)
        full.update({n: value(v, f"{field}.{n}", n) for n, v in spec.items()})
        sch = ConfigSchedule.constant(full)
    sch.check(specs, file=file, field=field)
    return sch
