"""TimeHistory: the recorded channels of a run, with units; CSV/JSON/pandas export.

Also the one unit rule of every file and JSON flightdyn writes (docs/conventions.md,
"Units"): values are SI, except angles, written in degrees under a name ending in ``_deg``,
and angular rates, in deg/s under ``_deg_s`` (``alpha_deg``, ``elevator_deg``, ``p_deg_s``);
a fraction such as the throttle is a number 0..1 of unit ``"1"``.  CSV headers say
``name [unit]``.  Python objects and their attributes stay SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .atmosphere import calibrated_airspeed, equivalent_airspeed
from .dynamics import Environment, evaluate
from .frames import quat_to_euler

ANGLE_CHANNELS = {"alpha", "beta", "phi", "theta", "psi", "p", "q", "r"}

#: SI unit -> (suffix of the field name, factor, unit) in files and JSON
OUTPUT_UNITS = {"rad": ("_deg", 180.0 / math.pi, "deg"), "rad/s": ("_deg_s", 180.0 / math.pi, "deg/s")}


def output_value(name: str, value, unit: str):
    """A value as files and JSON write it: the unit rule of the module.

    Parameters
    ----------
    name : str
        The value's name in Python.
    value : float, ndarray or None
        The SI value.
    unit : str
        Its SI unit (``'rad'``, ``'rad/s'``, ``'m/s'``, ``'1'``, ...).

    Returns
    -------
    name : str
        ``name_deg`` for an angle, ``name_deg_s`` for an angular rate, else ``name``.
    value : float, ndarray or None
        In degrees or deg/s for those, else as it is (SI).
    unit : str
        The unit written.

    Examples
    --------
    >>> from flightdyn.results import output_value
    >>> output_value("alpha", 0.1, "rad")
    ('alpha_deg', 5.729577951308233, 'deg')
    >>> output_value("throttle", 0.5, "1")
    ('throttle', 0.5, '1')
    """
    rule = OUTPUT_UNITS.get(unit)
    if rule is None:
        return name, value, unit
    suffix, factor, out_unit = rule
    return name + suffix, (value * factor if value is not None else None), out_unit


def output_dict(values: dict, units: dict) -> dict:
    """A mapping of SI values as files and JSON write it (:func:`output_value`).

    Parameters
    ----------
    values : dict
        Name -> SI value.
    units : dict
        Name -> SI unit; a name without one is written as it is.

    Returns
    -------
    dict
        Output name -> output value.

    Examples
    --------
    >>> from flightdyn.results import output_dict
    >>> output_dict({"theta": 0.0, "V": 50.0}, {"theta": "rad", "V": "m/s"})
    {'theta_deg': 0.0, 'V': 50.0}
    """
    out = {}
    for name, value in values.items():
        key, val, _ = output_value(name, value, units.get(name, ""))
        out[key] = val
    return out


def jsonable(obj):
    """A JSON-ready copy of ``obj``: numpy arrays and tuples become lists, numpy scalars
    Python numbers, non-finite floats None, and an object with ``to_dict`` its dict.

    >>> jsonable({"a": (1.0, float("nan")), "b": np.float64(2.5), "c": np.bool_(True)})
    {'a': [1.0, None], 'b': 2.5, 'c': True}
    """
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        f = float(obj)
        return f if math.isfinite(f) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if hasattr(obj, "to_dict"):
        return jsonable(obj.to_dict())
    return obj


def control_units(aircraft) -> dict:
    """The SI unit of each control of an aircraft.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft

    Returns
    -------
    dict of str to str
        Control name -> ``'rad'`` for a surface, ``'1'`` for a throttle.

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.results import control_units
    >>> control_units(fd.load_aircraft("navion"))
    {'elevator': 'rad', 'aileron': 'rad', 'rudder': 'rad', 'throttle': '1'}
    """
    return {name: ("1" if spec.unit == "1" else "rad") for name, spec in aircraft.controls.items()}


@dataclass
class TimeHistory:
    """The recorded channels of a run, SI, with their units.

    ``history["alpha"]`` is a channel, ``history["t"]`` the time.  The channels of a
    simulation: north, east, altitude, u, v, w, p, q, r, phi, theta, psi, V, alpha, beta, nz,
    ny, qbar, mach, thrust, CAS, EAS, Fx, Fy, Fz, L, M, N, each control and each
    configuration variable.

    Parameters
    ----------
    t : ndarray
        (n,) time [s].
    channels : dict of str to ndarray
        (n,) each, SI (m, m/s, rad, rad/s, N, N m).
    units : dict of str to str
        The SI unit of each channel.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.results import TimeHistory
    >>> h = TimeHistory(np.array([0.0, 0.1]), {"alpha": np.array([0.05, 0.06])}, {"alpha": "rad"})
    >>> h["alpha"].tolist(), h.to_pandas().index.name
    ([0.05, 0.06], 't')
    """

    t: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str]

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "t":
            return self.t
        return self.channels[name]

    def to_pandas(self):
        """The channels as a :class:`pandas.DataFrame` indexed by ``t`` (SI, as in Python).

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        df = pd.DataFrame({"t": self.t, **self.channels})
        return df.set_index("t")

    def to_csv(self, path: str | Path) -> Path:
        """Write the history as CSV with a header ``name [unit]``.

        SI, except angles and angular rates, in degrees and deg/s (the unit rule of the
        module; the header keeps the Python names, ``alpha [deg]``).

        Parameters
        ----------
        path : str or pathlib.Path
            The file.

        Returns
        -------
        pathlib.Path
            The file written.
        """
        path = Path(path)
        names = ["t"] + list(self.channels)
        cols, heads = [self.t], ["t [s]"]
        for n in names[1:]:
            _, v, u = output_value(n, self.channels[n], self.units.get(n, ""))  # degrees, deg/s
            cols.append(v)
            heads.append(f"{n} [{u}]")
        np.savetxt(path, np.column_stack(cols), delimiter=",", header=",".join(heads), comments="", fmt="%.10g")
        return path


_UNITS = {
    "north": "m",
    "east": "m",
    "altitude": "m",
    "u": "m/s",
    "v": "m/s",
    "w": "m/s",
    "p": "rad/s",
    "q": "rad/s",
    "r": "rad/s",
    "phi": "rad",
    "theta": "rad",
    "psi": "rad",
    "V": "m/s",
    "alpha": "rad",
    "beta": "rad",
    "nz": "1",
    "ny": "1",
    "qbar": "Pa",
    "mach": "1",
    "thrust": "N",
    "Fx": "N",
    "Fy": "N",
    "Fz": "N",
    "L": "N*m",
    "M": "N*m",
    "N": "N*m",
    "alpha_dot": "rad/s",
    "CAS": "m/s",
    "EAS": "m/s",
}


def build_history(ac, env: Environment, ts, xs, controls: dict[str, np.ndarray], schedule=None) -> TimeHistory:
    """The time history of a stored trajectory: every channel, from the model evaluated once more.

    One batched call of the engine at each sample's own time and configuration.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
        The aircraft flown.
    env : flightdyn.dynamics.Environment
        Its environment.
    ts : array_like
        (n,) sample times [s].
    xs : array_like
        (n, 13) states.
    controls : dict of str to ndarray
        (n,) each, the controls at the samples [rad or fraction].
    schedule : flightdyn.configuration.ConfigSchedule, optional
        The configuration over time (a morphing aircraft).

    Returns
    -------
    TimeHistory
    """
    ts, xs = np.asarray(ts, dtype=float), np.asarray(xs, dtype=float)
    cfg, crate = {}, {}
    if schedule is not None:
        val, rate = schedule.sample(ts)
        for k, n in enumerate(schedule.names):
            cfg[n] = val[:, k]
            crate[n] = rate[:, k]
    ev = _evaluate_along(ac, env, ts, xs, controls, cfg, crate)
    phi, theta, psi = quat_to_euler(xs[:, 9:13])
    force, moment = np.asarray(ev["force"]), np.asarray(ev["moment"])
    ch = {
        "north": xs[:, 0],
        "east": xs[:, 1],
        "altitude": -xs[:, 2],
        "u": xs[:, 3],
        "v": xs[:, 4],
        "w": xs[:, 5],
        "p": xs[:, 6],
        "q": xs[:, 7],
        "r": xs[:, 8],
        "phi": phi,
        "theta": theta,
        "psi": psi,
        "V": ev["V"],
        "alpha": ev["alpha"],
        "beta": ev["beta"],
        "nz": ev["nz"],
        "ny": ev["ny"],
        "qbar": ev["qbar"],
        "mach": ev["mach"],
        "thrust": ev["thrust"],
        # the airspeed as an indicator shows it (ISA): calibrated and equivalent (atmosphere.py)
        "CAS": calibrated_airspeed(ev["V"], -xs[:, 2]),
        "EAS": equivalent_airspeed(ev["V"], -xs[:, 2]),
        "Fx": force[:, 0],
        "Fy": force[:, 1],
        "Fz": force[:, 2],
        "L": moment[:, 0],
        "M": moment[:, 1],
        "N": moment[:, 2],
    }
    units = dict(_UNITS)
    for name, vals in controls.items():
        ch[name] = np.asarray(vals, dtype=float)
        spec = ac.controls.get(name)
        units[name] = "1" if (spec is not None and spec.unit == "1") else "rad"
    specs = getattr(ac, "configuration", {}) or {}
    for name, vals in cfg.items():
        if name not in ch:
            ch[name] = vals
            units[name] = specs[name].unit if name in specs else "rad"
    return TimeHistory(t=ts, channels=ch, units={k: units.get(k, "") for k in ch})


def _evaluate_along(ac, env, ts, xs, controls, cfg, crate) -> dict:
    """Engine outputs at every sample (compiled batch when the aircraft packs)."""
    from .dynamics import packed_for
    from .engine import layout as L
    from .mass import PrescribedInertia

    N = len(ts)
    packed = None
    if isinstance(ac.mass, PrescribedInertia):
        from .engine.pack import NotCompilable, pack_aircraft

        try:
            packed = pack_aircraft(ac, env, times=ts)
        except NotCompilable:
            packed = None
    else:
        packed = packed_for(ac, env)
    if packed is None:  # a Python model: sample by sample at the right time
        evs = [
            evaluate(
                t,
                x,
                {k: v[i] for k, v in controls.items()},
                ac,
                env,
                config={k: v[i] for k, v in cfg.items()},
                config_rate={k: v[i] for k, v in crate.items()},
            )
            for i, (t, x) in enumerate(zip(ts, xs))
        ]
        return {
            a: np.array([getattr(e, a) for e in evs])
            for a in ("force", "moment", "V", "alpha", "beta", "nz", "ny", "qbar", "mach", "thrust")
        }
    from .engine.core import evaluate_batch

    U = np.zeros((N, len(packed.control_names)))
    for j, n in enumerate(packed.control_names):
        if n in controls:
            U[:, j] = controls[n]
    specs = getattr(ac, "configuration", {}) or {}
    CF = np.zeros((N, len(packed.config_names)))
    CR = np.zeros_like(CF)
    for j, n in enumerate(packed.config_names):
        CF[:, j] = cfg.get(n, specs[n].default if n in specs else 0.0)
        CR[:, j] = crate.get(n, 0.0)
    XD = np.empty((N, 13))
    OUT = np.empty((N, L.NOUT))
    evaluate_batch(
        np.ascontiguousarray(ts), np.ascontiguousarray(xs), U, CF, CR, packed.M, False, XD, OUT, np.empty_like(U)
    )
    return {
        "force": OUT[:, L.OUT_F : L.OUT_F + 3],
        "moment": OUT[:, L.OUT_M : L.OUT_M + 3],
        "V": OUT[:, L.OUT_V],
        "alpha": OUT[:, L.OUT_ALPHA],
        "beta": OUT[:, L.OUT_BETA],
        "nz": OUT[:, L.OUT_NZ],
        "ny": OUT[:, L.OUT_NY],
        "qbar": OUT[:, L.OUT_QBAR],
        "mach": OUT[:, L.OUT_MACH],
        "thrust": OUT[:, L.OUT_THRUST],
    }
