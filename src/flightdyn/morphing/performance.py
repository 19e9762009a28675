"""Performance of the morphing MAV over its configuration space (D. T. Grant, *Modeling and
Dynamic Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis, University of Florida,
2009): the crosswind rejection map (the largest trimmable sideslip with every surface within
its limit, Fig. 3-27; :func:`crosswind_map`) and the drag-velocity curves of the dive and
turn families (the thrust each trim needs and the speed on a constant 2 N, Figs. 3-29 and
3-38; :func:`drag_curves`).  What they compute and show is in docs/morphing-maps.md.  SI and
radians inside; the outputs name their units (``_deg`` for degrees, otherwise SI).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..errors import InputError, TrimError
from .sweep import ALTITUDE, default_workers

#: the largest sideslip the crosswind search tries [rad]: the end of the thesis's Fig. 3-27 axis
CROSSWIND_BETA_MAX = math.radians(50.0)
#: full-throttle thrust of the aircraft the drag curves are trimmed with [N]: the required
#: thrust does not depend on the engine (the thrust acts along the body x axis through the cg),
#: and a full throttle well above the airplane's 4 N lets the trim report the drag at every
#: speed of the curves instead of stopping where the airplane's engine would saturate
DRAG_CURVE_MAX_THRUST = 20.0
#: the one-variable families the drag curves are defined for
FAMILY_NAMES = ("dive", "turn")


# ----------------------------------------------------------------------------- input
def parse_speeds(text: str, option: str = "--speeds") -> np.ndarray:
    """The speeds of a range option ``A:B:STEP``.

    Parameters
    ----------
    text : str
        ``A:B:STEP`` [m/s], optionally followed by a unit (``'30:70:2 kt'``).
    option : str, optional
        The option's name, for the error message.

    Returns
    -------
    ndarray
        A, A + STEP, ... up to B (inclusive) [m/s].

    Raises
    ------
    flightdyn.errors.InputError
        Naming the option, unless 0 < A <= B, STEP > 0, all finite and at most 1001 speeds.

    Examples
    --------
    >>> from flightdyn.morphing.performance import parse_speeds
    >>> parse_speeds("18:24:2").tolist()
    [18.0, 20.0, 22.0, 24.0]
    """
    from ..units import to_si

    expected = "A:B:STEP airspeeds [m/s] with 0 < A <= B and STEP > 0 (e.g. 5:35:0.5), optionally with a unit"
    raw = str(text).strip()
    rng, _, unit = raw.partition(" ")
    parts = rng.split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        vals = [float(p) for p in parts]
    except ValueError:
        raise InputError(file="argument", field=option, value=text, expected=expected) from None
    if not all(math.isfinite(x) for x in vals):
        raise InputError(file="argument", field=option, value=text, expected=f"finite numbers; {expected}")
    if unit.strip():
        a, b, s = (to_si(f"{x} {unit.strip()}", "speed", field=option, file="argument") for x in vals)
    else:
        a, b, s = vals
    if s <= 0:
        raise InputError(file="argument", field=option, value=text, expected=f"a positive STEP; {expected}")
    if a <= 0:
        raise InputError(file="argument", field=option, value=text, expected=f"positive airspeeds; {expected}")
    if a > b:
        raise InputError(file="argument", field=option, value=text, expected=f"A <= B; {expected}")
    n = int(math.floor((b - a) / s + 1e-9)) + 1
    if n > 1001:
        raise InputError(file="argument", field=option, value=text, expected="at most 1001 speeds")
    return a + s * np.arange(n)


def _check_positive(value, field_name: str, what: str) -> float:
    if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value) and value > 0):
        raise InputError(file="argument", field=field_name, value=value, expected=f"a positive, finite {what}")
    return float(value)


# ----------------------------------------------------------------------------- workers
#: what a forked worker computes with (set just before a pool forks)
_WORK: tuple | None = None


def _run_job(job):
    fn, args = _WORK
    return job[0], fn(*args, *job[1:])


def _map_jobs(fn: Callable, common: tuple, jobs: list, workers: int, done: Callable):
    """``fn(*common, *job[1:])`` for every job (``job[0]`` is its key), in forked worker
    processes when ``workers`` > 1; ``done(key, result)`` as each finishes."""
    global _WORK
    if workers <= 1:
        for job in jobs:
            done(job[0], fn(*common, *job[1:]))
        return
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    _WORK = (fn, common)
    try:
        with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("fork")) as pool:
            for f in as_completed([pool.submit(_run_job, job) for job in jobs]):
                done(*f.result())
    finally:
        _WORK = None


# ----------------------------------------------------------------------------- crosswind
def crosswind_configuration(right: float, left: float) -> tuple[float, float, float, float]:
    """The four sweep angles of a crosswind-map point: inboard = outboard on each wing (the thesis's Fig. 3-27).

    The outboard angle is measured from its inboard section (docs/morphing.md, "Sweep angles").

    Parameters
    ----------
    right, left : float
        [rad].

    Returns
    -------
    tuple of 4 float
        mu1 = mu2 = ``right``, mu3 = mu4 = ``left`` [rad].
    """
    return (right, right, left, left)


@dataclass(frozen=True)
class CrosswindPoint:
    """One configuration of the crosswind map.

    Parameters
    ----------
    beta : float
        The largest trimmable positive sideslip [rad] (NaN when the configuration has no
        level trim to start from).
    limited_by : str
        The control on its limit there (or why there is no value).
    speed : float
        The airspeed of the trims [m/s] (NaN when no 2 N trim exists).
    trim : flightdyn.analysis.trim.TrimResult, optional
        The trim at ``beta``.
    """

    beta: float
    limited_by: str
    speed: float
    trim: object = None


def crosswind_point(
    ac,
    ref,
    mu,
    *,
    speed: float | None = None,
    altitude: float = ALTITUDE,
    limit: float | None = None,
    beta_max: float = CROSSWIND_BETA_MAX,
    guess: dict | None = None,
    direction: int = 1,
) -> CrosswindPoint:
    """The largest trimmable sideslip of one configuration, every surface within its limit.

    The lattice is solved at ``mu`` and the search is
    :func:`flightdyn.analysis.trim.max_sideslip` (a continuation in beta with a bisection at
    the limit); the throttle is free in the sideslipping trims.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
        :func:`flightdyn.morphing.sweep.base_aircraft`.
    ref : flightdyn.aero.base.Reference
        The common reference.
    mu : sequence of 4 float
        mu1..mu4 [rad].
    speed : float, optional
        Level flight at this speed [m/s]; None: at the configuration's 2 N trim speed
        (:func:`flightdyn.morphing.sweep.trim_at_thrust`).
    altitude : float, optional
        [m].
    limit : float, optional
        The surface limit [rad]; the thesis's 15 deg by default.
    beta_max : float, optional
        The largest sideslip tried [rad].
    guess : dict, optional
        A neighbouring point's 2 N trim, ``{"speed", "x0"}``.
    direction : {1, -1}, optional
        1: positive sideslip (wind from the right); -1: negative (``beta`` then negative).

    Returns
    -------
    CrosswindPoint
    """
    from ..analysis.trim import max_sideslip
    from .aero import configuration_data
    from .aircraft import SURFACE_LIMIT, THRUST, vehicle_of
    from .sweep import _model, trim_at_thrust
    from .vehicle import CONFIG_NAMES

    limit = SURFACE_LIMIT if limit is None else limit
    v = vehicle_of(ac)
    a = replace(ac, aero=_model(configuration_data(mu, v, reference=ref), ref))
    cfg = dict(zip(CONFIG_NAMES, (float(m) for m in mu)))
    if speed is None:
        try:
            V = float(trim_at_thrust(a, cfg, altitude, THRUST, guess).speed)
        except TrimError:
            return CrosswindPoint(float("nan"), f"no {THRUST:g} N trim", float("nan"))
    else:
        V = float(speed)
    try:
        res = max_sideslip(a, V, altitude, limit=limit, config=cfg, beta_max=beta_max, direction=direction)
    except TrimError:
        return CrosswindPoint(float("nan"), "no level trim", V)
    return CrosswindPoint(float(res.beta), res.saturating, V, res.trim)


@dataclass
class CrosswindMap:
    """The crosswind map (:func:`crosswind_map`).

    Parameters
    ----------
    right, left : ndarray
        The wings' angles [rad].
    max_sideslip : ndarray
        ``[i, j]`` the largest trimmable sideslip [rad] at right wing ``right[i]``, left wing
        ``left[j]`` (NaN where the configuration has no level trim).
    trim_speed : ndarray
        [m/s].
    limited_by : list
        The saturating control, per point.
    speed : float or None
        The speed asked for; None: each configuration's 2 N speed.
    altitude : float
        [m].
    limit : float
        The surface limit [rad].
    seconds : float, optional
        The time it took.
    """

    right: np.ndarray
    left: np.ndarray
    max_sideslip: np.ndarray
    trim_speed: np.ndarray
    limited_by: list
    speed: float | None
    altitude: float
    limit: float
    seconds: float = 0.0

    @property
    def n_points(self) -> int:
        """The number of points of the grid."""
        return self.right.size * self.left.size

    @property
    def failed(self) -> list[tuple[float, float]]:
        """(right, left) [rad] of the points without a value."""
        return [
            (float(self.right[i]), float(self.left[j]))
            for i in range(self.right.size)
            for j in range(self.left.size)
            if not np.isfinite(self.max_sideslip[i, j])
        ]

    def to_json(self) -> dict:
        """The map as ``flightdyn sweep --crosswind --json`` prints it.

        Returns
        -------
        dict
            ``{"right_deg", "left_deg", "maps": {"max_sideslip_deg", "trim_speed"},
            "limited_by", "limit_deg", "speed"}``, maps indexed ``[right][left]``, null where
            there is no value.
        """

        def grid(a, f):
            return [[None if not np.isfinite(x) else f(x) for x in row] for row in a]

        return {
            "right_deg": [float(x) for x in np.round(np.degrees(self.right), 10)],
            "left_deg": [float(x) for x in np.round(np.degrees(self.left), 10)],
            "maps": {
                "max_sideslip_deg": grid(np.degrees(self.max_sideslip), float),
                "trim_speed": grid(self.trim_speed, float),
            },
            "limited_by": [list(r) for r in self.limited_by],
            "limit_deg": float(np.degrees(self.limit)),
            "speed": self.speed,
        }

    def _trim_text(self) -> str:
        return (
            f"level at {self.speed:g} m/s"
            if self.speed is not None
            else "level at each configuration's 2 N trim speed (throttle free in sideslip)"
        ) + f", {self.altitude:g} m"

    def to_dataset(self):
        """The map as an :class:`xarray.Dataset` over (right_deg, left_deg)."""
        import xarray as xr

        coords = {"right_deg": np.round(np.degrees(self.right), 10), "left_deg": np.round(np.degrees(self.left), 10)}
        dims = ("right_deg", "left_deg")
        ds = xr.Dataset(
            {
                "max_sideslip_deg": (
                    dims,
                    np.degrees(self.max_sideslip),
                    {"long_name": "largest trimmable positive sideslip (wind from the right)", "units": "deg"},
                ),
                "trim_speed": (
                    dims,
                    np.asarray(self.trim_speed, float),
                    {"long_name": "airspeed of the trims", "units": "m/s"},
                ),
                "limited_by": (
                    dims,
                    np.asarray(self.limited_by, dtype=str),
                    {"long_name": "the control on its limit at the largest sideslip, or why no value"},
                ),
            },
            coords=coords,
            attrs={
                "title": "morphing MAV, crosswind rejection map",
                "configuration": "inboard = outboard on each wing: mu1 = mu2 = right, mu3 = mu4 = left",
                "sweep_convention": "positive swept back; the outboard angle is measured from its inboard section",
                "trim": self._trim_text(),
                "control_limit_deg": float(np.degrees(self.limit)),
                "source": "after Grant, Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft, "
                "M.S. thesis, University of Florida, 2009, Fig. 3-27",
            },
        )
        ds["right_deg"].attrs = {"long_name": "right wing sweep mu1 = mu2", "units": "deg"}
        ds["left_deg"].attrs = {"long_name": "left wing sweep mu3 = mu4", "units": "deg"}
        return ds

    def write(self, folder) -> list[Path]:
        """Write ``morphing_crosswind.nc`` (netCDF, scipy engine) and ``morphing_crosswind.csv``.

        The CSV has one row per point; the header names each column's unit
        (docs/conventions.md).

        Parameters
        ----------
        folder : str or pathlib.Path

        Returns
        -------
        list of pathlib.Path
        """
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        nc = folder / "morphing_crosswind.nc"
        self.to_dataset().to_netcdf(nc, engine="scipy")
        csv = folder / "morphing_crosswind.csv"
        with open(csv, "w") as fh:
            fh.write("right [deg],left [deg],max_sideslip [deg],trim_speed [m/s],limited_by\n")
            for i, r in enumerate(self.right):
                for j, lft in enumerate(self.left):
                    b, s = math.degrees(self.max_sideslip[i, j]), self.trim_speed[i, j]
                    fh.write(
                        f"{math.degrees(r):.6g},{math.degrees(lft):.6g},"
                        f"{'nan' if not math.isfinite(b) else f'{b:.6f}'},"
                        f"{'nan' if not math.isfinite(s) else f'{s:.6f}'},{self.limited_by[i][j]}\n"
                    )
        return [nc, csv]

    def plot(self, folder) -> list[Path]:
        """Plot ``morphing_crosswind.png``: contours of the largest sideslip [deg].

        Right wing across, left wing up (the axes of the thesis's Fig. 3-27), the value at
        each point and a cross where there is none.

        Parameters
        ----------
        folder : str or pathlib.Path

        Returns
        -------
        list of pathlib.Path
        """
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        x, y = np.degrees(self.right), np.degrees(self.left)
        Z = np.degrees(self.max_sideslip).T  # rows: left, columns: right
        X, Y = np.meshgrid(x, y)
        fig, ax = plt.subplots(figsize=(6.2, 5.0))
        finite = Z[np.isfinite(Z)]
        if x.size > 1 and y.size > 1 and finite.size and np.ptp(finite) > 0:
            cs = ax.contourf(x, y, Z, levels=14, cmap="viridis")
            ax.contour(x, y, Z, levels=cs.levels, colors="k", linewidths=0.4)
        else:
            cs = ax.scatter(X.ravel(), Y.ravel(), c=Z.ravel(), cmap="viridis", s=60)
        fig.colorbar(cs, ax=ax).set_label("largest trimmable sideslip [deg]")
        if self.n_points <= 81:
            for i in range(x.size):
                for j in range(y.size):
                    if np.isfinite(Z[j, i]):
                        ax.annotate(f"{Z[j, i]:.1f}", (x[i], y[j]), fontsize=7, ha="center", va="bottom")
        bad = ~np.isfinite(Z)
        if bad.any():
            ax.plot(X[bad], Y[bad], "rx", ms=7, label="no trim (see limited_by)")
            ax.legend(fontsize=7, loc="upper right")
        if x.size > 1 and y.size > 1:
            ax.set_xlim(x.min() - 0.04 * np.ptp(x), x.max() + 0.04 * np.ptp(x))
            ax.set_ylim(y.min() - 0.04 * np.ptp(y), y.max() + 0.08 * np.ptp(y))
        ax.set_xlabel("right wing sweep mu1 = mu2 [deg]")
        ax.set_ylabel("left wing sweep mu3 = mu4 [deg]")
        ax.set_title(
            f"largest trimmable sideslip, controls within +/-{math.degrees(self.limit):g} deg\n{self._trim_text()}",
            fontsize=8,
        )
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        p = folder / "morphing_crosswind.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        return [p]


def _crosswind_row(ac, ref, speed, altitude, limit, beta_max, right, left):
    """The points (``right``, each of ``left``) of one row, each 2 N speed search warm-started
    from the previous point of the row: [(beta, limited_by, speed)]."""
    out, guess = [], None
    for lft in left:
        p = crosswind_point(
            ac,
            ref,
            crosswind_configuration(float(right), float(lft)),
            speed=speed,
            altitude=altitude,
            limit=limit,
            beta_max=beta_max,
            guess=guess,
        )
        out.append((p.beta, p.limited_by, p.speed))
        if speed is None and np.isfinite(p.speed):
            guess = {"speed": p.speed}
    return out


def crosswind_map(
    right: Sequence[float],
    left: Sequence[float],
    *,
    speed: float | None = None,
    altitude: float = ALTITUDE,
    limit: float | None = None,
    beta_max: float = CROSSWIND_BETA_MAX,
    v=None,
    ac=None,
    progress: Callable[[int, int], None] | None = None,
    workers: int | None = None,
) -> CrosswindMap:
    """The crosswind map over a right x left grid of wing angles (the thesis's Fig. 3-27).

    The rows are independent (each starts its 2 N speed search cold), so they run in forked
    worker processes with the same result as a serial run.

    Parameters
    ----------
    right, left : sequence of float
        The wings' angles [rad] (inboard = outboard on each wing).
    speed : float, optional
        Every trim at that airspeed [m/s]; None: each configuration at its own 2 N trim speed.
    altitude : float, optional
        [m].
    limit : float, optional
        The surface limit [rad]; the thesis's 15 deg by default.
    beta_max : float, optional
        The largest sideslip tried [rad].
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    ac : flightdyn.aircraft.Aircraft, optional
        :func:`flightdyn.morphing.sweep.base_aircraft` by default.
    progress : callable, optional
        ``progress(k, n)`` after each row.
    workers : int, optional
        Forked worker processes; one per core by default, serial below 3 points.

    Returns
    -------
    CrosswindMap

    Raises
    ------
    flightdyn.errors.InputError
        For a speed that is not positive, a limit beyond 15 deg, a bad number of workers.
    """
    from .aero import common_reference
    from .aircraft import SURFACE_LIMIT, vehicle_of
    from .sweep import base_aircraft

    if speed is not None:
        _check_positive(speed, "--speed", "airspeed [m/s]")
    limit = SURFACE_LIMIT if limit is None else float(limit)
    if not (math.isfinite(limit) and 0 < limit <= SURFACE_LIMIT + 1e-12):
        raise InputError(
            field="limit", value=limit, expected=f"a surface limit in (0, {math.degrees(SURFACE_LIMIT):g} deg] [rad]"
        )
    if workers is not None and not (isinstance(workers, (int, np.integer)) and workers >= 1):
        raise InputError(field="workers", value=workers, expected="a whole number of processes, 1 or more")
    right = np.asarray(right, float).ravel()
    left = np.asarray(left, float).ravel()
    t0 = time.perf_counter()
    ac = ac or base_aircraft(v)
    ref = common_reference(vehicle_of(ac))
    shape = (right.size, left.size)
    beta = np.full(shape, np.nan)
    speeds = np.full(shape, np.nan)
    why = [[""] * left.size for _ in range(right.size)]
    n = right.size * left.size
    # a crosswind point (2 N speed search and some 15 sideslip trims) costs about ten map points
    # of flightdyn.morphing.sweep, so the workers start from 3 points on
    nw = default_workers(right.size, 10 * n) if workers is None else int(workers)
    count = 0

    def done(i, row):
        nonlocal count
        for j, (b, lab, sp) in enumerate(row):
            beta[i, j], why[i][j], speeds[i, j] = b, lab, sp
        count += len(row)
        if progress is not None:
            progress(count, n)

    jobs = [(i, float(r), left) for i, r in enumerate(right)]
    _map_jobs(_crosswind_row, (ac, ref, speed, altitude, limit, beta_max), jobs, nw, done)
    return CrosswindMap(right, left, beta, speeds, why, speed, altitude, limit, time.perf_counter() - t0)


# ----------------------------------------------------------------------------- drag curves
def default_bank(family: str) -> float:
    """The bank angle of a family's trims.

    Parameters
    ----------
    family : {'dive', 'turn'}

    Returns
    -------
    float
        [rad]: the turn family's banked turn (:data:`flightdyn.morphing.aircraft.TURN_BANK`),
        level flight (0) for the dive.

    Examples
    --------
    >>> import math
    >>> from flightdyn.morphing.performance import default_bank
    >>> round(math.degrees(default_bank("turn"))), default_bank("dive")
    (55, 0.0)
    """
    from .aircraft import TURN_BANK

    return TURN_BANK if family == "turn" else 0.0


def drag_curve_aircraft(family: str, v=None):
    """The family aircraft the drag curves are trimmed with.

    Parameters
    ----------
    family : {'dive', 'turn'}
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.

    Returns
    -------
    flightdyn.aircraft.Aircraft
        :func:`flightdyn.morphing.aircraft.build` on the family's 5 deg table, with a full
        throttle of :data:`DRAG_CURVE_MAX_THRUST`.
    """
    from .aircraft import build

    if family not in FAMILY_NAMES:
        raise InputError(file="argument", field="--family", value=family, expected=" or ".join(FAMILY_NAMES))
    return build(family, v=v, max_thrust=DRAG_CURVE_MAX_THRUST)


@dataclass
class DragCurves:
    """The required thrust against airspeed for each configuration of a family (:func:`drag_curves`).

    Parameters
    ----------
    family : str
    angles : ndarray
        The family angles [rad].
    speeds : ndarray
        [m/s].
    thrust : ndarray
        ``[i, k]`` the thrust the trim needs [N] at ``angles[i]`` and ``speeds[k]`` (NaN
        where no trim).
    drag : ndarray
        ``[i, k]`` the drag [N].
    trim_speed : ndarray
        ``[i]`` the front-side speed [m/s] at which the thrust equals ``constant_thrust``
        (NaN where the thrust line does not cross the curve within the speeds).
    trim_elevator : ndarray
        ``[i]`` the elevator there [rad].
    constant_thrust : float
        [N].
    bank : float
        The trims' bank angle [rad].
    altitude : float
        [m].
    notes : list, optional
        Why a configuration has no value.
    seconds : float, optional
        The time it took.
    """

    family: str
    angles: np.ndarray
    speeds: np.ndarray
    thrust: np.ndarray
    drag: np.ndarray
    trim_speed: np.ndarray
    trim_elevator: np.ndarray
    constant_thrust: float
    bank: float
    altitude: float
    notes: list = field(default_factory=list)
    seconds: float = 0.0

    def condition(self) -> str:
        """The trims' flight condition in words."""
        return (
            f"steady banked turn at {math.degrees(self.bank):g} deg" if self.bank != 0.0 else "level flight"
        ) + f", {self.altitude:g} m"

    def to_json(self) -> dict:
        """The curves as ``flightdyn drag-curves --json`` prints them.

        Returns
        -------
        dict
            ``{"family", "angles_deg", "speeds", "thrust", "trim_speed", ...}``: ``thrust`` one
            list per angle (N, null where no trim), ``trim_speed`` m/s per angle (null where
            the thrust line does not cross the curve).
        """

        def fin(x):
            return float(x) if np.isfinite(x) else None

        return {
            "family": self.family,
            "angles_deg": [float(x) for x in np.round(np.degrees(self.angles), 10)],
            "speeds": [float(x) for x in self.speeds],
            "thrust": [[fin(x) for x in row] for row in self.thrust],
            "trim_speed": [fin(x) for x in self.trim_speed],
            "trim_elevator_deg": [fin(x) for x in np.degrees(self.trim_elevator)],
            "constant_thrust": self.constant_thrust,
            "bank_deg": float(np.degrees(self.bank)),
            "altitude": self.altitude,
        }

    def to_dataset(self):
        """The curves as an :class:`xarray.Dataset` over (angle_deg, speed)."""
        import xarray as xr

        coords = {"angle_deg": np.round(np.degrees(self.angles), 10), "speed": self.speeds}
        ds = xr.Dataset(
            {
                "thrust": (
                    ("angle_deg", "speed"),
                    self.thrust,
                    {"long_name": "required thrust of the trim", "units": "N"},
                ),
                "drag": (
                    ("angle_deg", "speed"),
                    self.drag,
                    {"long_name": "aerodynamic drag of the trim", "units": "N"},
                ),
                "trim_speed": (
                    ("angle_deg",),
                    self.trim_speed,
                    {"long_name": f"front-side airspeed at {self.constant_thrust:g} N", "units": "m/s"},
                ),
                "trim_elevator_deg": (
                    ("angle_deg",),
                    np.degrees(self.trim_elevator),
                    {"long_name": f"elevator of the {self.constant_thrust:g} N trim", "units": "deg"},
                ),
            },
            coords=coords,
            attrs={
                "title": f"morphing MAV, drag-velocity curves of the {self.family} family",
                "trim": self.condition(),
                "constant_thrust_N": self.constant_thrust,
                "source": "after Grant, Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft, "
                "M.S. thesis, University of Florida, 2009, Figs. 3-29 and 3-38",
            },
        )
        ds["angle_deg"].attrs = {"long_name": f"{self.family} family angle d", "units": "deg"}
        ds["speed"].attrs = {"long_name": "airspeed", "units": "m/s"}
        return ds

    def write(self, folder) -> list[Path]:
        """Write ``morphing_drag_FAMILY.nc`` and ``.csv`` (one row per angle and speed).

        Parameters
        ----------
        folder : str or pathlib.Path

        Returns
        -------
        list of pathlib.Path
        """
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        stem = folder / f"morphing_drag_{self.family}"
        nc = stem.with_suffix(".nc")
        self.to_dataset().to_netcdf(nc, engine="scipy")
        csv = stem.with_suffix(".csv")
        with open(csv, "w") as fh:
            fh.write("angle [deg],speed [m/s],thrust [N],drag [N]\n")
            for i, a in enumerate(self.angles):
                for k, s in enumerate(self.speeds):
                    t, d = self.thrust[i, k], self.drag[i, k]
                    fh.write(
                        f"{math.degrees(a):.6g},{s:.6g},{'nan' if not np.isfinite(t) else f'{t:.8g}'},"
                        f"{'nan' if not np.isfinite(d) else f'{d:.8g}'}\n"
                    )
        return [nc, csv]

    def plot(self, folder) -> list[Path]:
        """Plot ``morphing_drag_FAMILY.png``: one required-thrust curve per angle with the thrust line.

        A second panel zooms on the crossings, as the thesis's Figs. 3-29 and 3-38 with their
        insets.

        Parameters
        ----------
        folder : str or pathlib.Path

        Returns
        -------
        list of pathlib.Path
        """
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        fig, (ax, az) = plt.subplots(1, 2, figsize=(11.0, 4.6), gridspec_kw={"width_ratios": [1.5, 1.0]})
        colours = plt.cm.viridis(np.linspace(0.0, 0.9, max(self.angles.size, 1)))
        T0 = self.constant_thrust
        for i, a in enumerate(self.angles):
            ok = np.isfinite(self.thrust[i])
            lab = f"d = {math.degrees(a):g} deg"
            for axis in (ax, az):
                axis.plot(self.speeds[ok], self.thrust[i, ok], "-", color=colours[i], lw=1.2, label=lab)
                if np.isfinite(self.trim_speed[i]):
                    axis.plot([self.trim_speed[i]], [T0], "o", color=colours[i], ms=4)
        for axis in (ax, az):
            axis.axhline(T0, color="k", ls="--", lw=0.8)
            axis.grid(True, alpha=0.3)
            axis.set_xlabel("airspeed [m/s]")
        ax.set_ylabel("required thrust [N]")
        ax.set_title(f"{self.family} family: {self.condition()}; {T0:g} N line dashed", fontsize=9)
        ax.legend(fontsize=7, loc="upper left")
        good = self.trim_speed[np.isfinite(self.trim_speed)]
        if good.size:
            pad = max(0.25 * np.ptp(good), 0.15)
            lo, hi = good.min() - pad, good.max() + pad
            inside = (self.speeds >= lo) & (self.speeds <= hi)
            vals = self.thrust[:, inside]
            vals = vals[np.isfinite(vals)]
            span = max(np.max(np.abs(vals - T0)) if vals.size else 0.0, 0.01 * T0)
            az.set_xlim(lo, hi)
            az.set_ylim(T0 - 1.05 * span, T0 + 1.05 * span)
            az.set_title(f"at the {T0:g} N crossings: trim speeds {good.min():.2f} to {good.max():.2f} m/s", fontsize=9)
        else:
            az.set_title(f"no crossing of the {T0:g} N line", fontsize=9)
        fig.tight_layout()
        p = folder / f"morphing_drag_{self.family}.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        return [p]


def _drag_curve(ac, speeds, thrust, bank, altitude, d):
    """One configuration d [rad]: (required thrust [N] per speed, drag [N], trim speed, elevator, note)."""
    from ..analysis.trim import required_thrust_curve, trim_constant_thrust

    cfg = {"d": float(d)}
    b = None if bank == 0.0 else bank
    _, T, D, _ = required_thrust_curve(ac, altitude, speeds, bank=b, config=cfg)
    Tf = np.full(speeds.size, np.nan)
    Df = np.full(speeds.size, np.nan)
    Tf[: T.size], Df[: D.size] = T, D
    ok = np.isfinite(Tf)
    if not ok.any():
        return Tf, Df, float("nan"), float("nan"), "no trim at any of the speeds"
    lo, hi = float(speeds[ok][0]), float(speeds[ok][-1])
    if hi <= lo:
        return Tf, Df, float("nan"), float("nan"), f"trims only at {lo:g} m/s"
    try:
        res = trim_constant_thrust(
            ac, altitude, thrust=thrust, bank=b, config=cfg, speed_range=(lo, hi), n_grid=max(8, min(40, int(ok.sum())))
        )
    except TrimError as exc:
        return Tf, Df, float("nan"), float("nan"), str(exc)
    if res.fast is None:
        return (
            Tf,
            Df,
            float("nan"),
            float("nan"),
            (f"{thrust:g} N crosses only the back side of the curve (at {res.slow.speed:.2f} m/s)"),
        )
    return Tf, Df, float(res.fast.speed), float(res.fast.controls.get("elevator", np.nan)), ""


def drag_curves(
    family: str,
    angles: Sequence[float],
    speeds: Sequence[float],
    *,
    thrust: float | None = None,
    bank: float | None = None,
    altitude: float = ALTITUDE,
    v=None,
    ac=None,
    progress: Callable[[int, int], None] | None = None,
    workers: int | None = None,
) -> DragCurves:
    """The drag-velocity curves of a family: the thrust each trim needs, and the front-side speed on a constant thrust.

    The thrust the trim needs is the drag along the flight path, the thrust along the body x
    axis.  One configuration per job, in forked workers for 4 angles or more.

    Parameters
    ----------
    family : {'dive', 'turn'}
    angles : sequence of float
        The family angles [rad].
    speeds : sequence of float
        Increasing airspeeds [m/s].
    thrust : float, optional
        The constant thrust [N]; the thesis's 2 N by default.
    bank : float, optional
        The trims' bank angle [rad]; :func:`default_bank` by default (0 is level flight).
    altitude : float, optional
        [m].
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    ac : flightdyn.aircraft.Aircraft, optional
        The family aircraft; :func:`drag_curve_aircraft` by default.
    progress : callable, optional
        ``progress(k, n)`` after each configuration.
    workers : int, optional
        Forked worker processes.

    Returns
    -------
    DragCurves

    Raises
    ------
    flightdyn.errors.InputError
        For an unknown family, a thrust that is not positive, a bad bank or speeds.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.morphing.performance import drag_curves
    >>> c = drag_curves("dive", np.radians([0.0, 30.0]), np.arange(18.0, 30.0, 1.0))
    >>> [round(float(v), 1) for v in c.trim_speed]          # sweeping back flies faster on 2 N
    [22.0, 22.8]
    """
    from ..analysis.trim import BANK_MAX
    from .aircraft import THRUST

    if family not in FAMILY_NAMES:
        raise InputError(file="argument", field="--family", value=family, expected=" or ".join(FAMILY_NAMES))
    thrust = THRUST if thrust is None else _check_positive(thrust, "--thrust", "thrust [N]")
    bank = default_bank(family) if bank is None else bank
    if not (isinstance(bank, (int, float, np.floating)) and math.isfinite(bank) and abs(bank) < BANK_MAX):
        raise InputError(
            file="argument",
            field="--bank",
            value=bank,
            expected=f"a bank angle with |bank| < {math.degrees(BANK_MAX):g} deg [rad]",
        )
    angles = np.asarray(angles, float).ravel()
    speeds = np.asarray(speeds, float).ravel()
    if not (speeds.size and np.all(np.isfinite(speeds)) and np.all(speeds > 0) and np.all(np.diff(speeds) > 0)):
        raise InputError(
            file="argument",
            field="--speeds",
            value=speeds.tolist()[:5],
            expected="positive, finite airspeeds in increasing order [m/s]",
        )
    t0 = time.perf_counter()
    ac = ac or drag_curve_aircraft(family, v)
    nz_max = ac.limits.nz_max
    if bank != 0.0 and 1.0 / math.cos(bank) > nz_max:
        raise InputError(
            file="argument",
            field="--bank",
            value=f"{math.degrees(bank):g} deg",
            expected=f"a bank whose load factor 1/cos(bank) stays within the structural limit nz_max = {nz_max:g}",
        )
    specs = getattr(ac, "configuration", {}) or {}
    if "d" in specs:
        lo, hi = specs["d"].min, specs["d"].max
        bad = [a for a in angles if not lo - 1e-12 <= a <= hi + 1e-12]
        if bad:
            raise InputError(
                file="argument",
                field="--angles",
                value=f"{math.degrees(bad[0]):g} deg",
                expected=f"family angles within {math.degrees(lo):g} to {math.degrees(hi):g} deg",
            )
    n = angles.size
    shape = (n, speeds.size)
    T = np.full(shape, np.nan)
    D = np.full(shape, np.nan)
    vt = np.full(n, np.nan)
    el = np.full(n, np.nan)
    notes = [""] * n
    count = 0

    def done(i, out):
        nonlocal count
        T[i], D[i], vt[i], el[i], notes[i] = out
        count += 1
        if progress is not None:
            progress(count, n)

    nw = (1 if n < 4 else default_workers(n, 30 * n)) if workers is None else int(workers)
    _map_jobs(
        _drag_curve,
        (ac, speeds, thrust, float(bank), altitude),
        [(i, float(a)) for i, a in enumerate(angles)],
        nw,
        done,
    )
    return DragCurves(
        family,
        angles,
        speeds,
        T,
        D,
        vt,
        el,
        float(thrust),
        float(bank),
        float(altitude),
        notes,
        time.perf_counter() - t0,
    )
