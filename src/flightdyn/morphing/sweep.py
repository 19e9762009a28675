"""Maps over the configuration space of the morphing MAV (Grant, *Modeling and Dynamic
Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis, University of Florida, 2009, sec.
3.3.2, Figs. 3-11 to 3-25): at every point of an inboard x outboard grid of sweep angles the
vortex-lattice derivatives, a trim, the linear model and the counts of its unstable and
oscillatory poles.

``symmetric``: both wings at (inboard, outboard), mu1 = mu3 = inboard, mu2 = mu4 =
outboard; ``asymmetric``: the left wing at (inboard, outboard), the right wing straight
(the thesis's Figs. 3-19 to 3-25).  :func:`sweep_map` makes the maps, in parallel over the
rows; what each point computes, how the poles are counted and what the maps show are in
docs/morphing.md, "Maps over the configuration space".
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..errors import InputError, TrimError

#: the derivative maps, in output order (names of :mod:`flightdyn.aero.derivatives`)
DERIVATIVES = ("CLa", "Cma", "Clp", "Cnb", "Cmp", "Clq", "Cnq")
#: the pole-count maps, in output order
POLE_COUNTS = (
    "unstable_poles_long",
    "unstable_poles_lat",
    "unstable_poles_coupled",
    "oscillatory_poles_long",
    "oscillatory_poles_lat",
    "oscillatory_poles_coupled",
)
MAPS = DERIVATIVES + POLE_COUNTS
MODES = ("symmetric", "asymmetric")
#: altitude of the maps' trims [m] (the thesis's representative flights, thesis_trim's default)
ALTITUDE = 50.0

_LONG = ("u", "w", "q", "theta")
_LAT = ("beta", "p", "r", "phi")

_DESCRIPTION = {
    "CLa": ("lift-curve slope dCL/dalpha", "1/rad"),
    "Cma": ("pitch stiffness dCm/dalpha", "1/rad"),
    "Clp": ("roll damping dCl/d(pb/2V)", "1/rad"),
    "Cnb": ("weathercock stability dCn/dbeta", "1/rad"),
    "Cmp": ("pitching moment from roll rate dCm/d(pb/2V)", "1/rad"),
    "Clq": ("rolling moment from pitch rate dCl/d(qc/2V)", "1/rad"),
    "Cnq": ("yawing moment from pitch rate dCn/d(qc/2V)", "1/rad"),
    "unstable_poles_long": ("unstable poles of the 4-state longitudinal block (u, w, q, theta)", "1"),
    "unstable_poles_lat": ("unstable poles of the 4-state lateral block (beta, p, r, phi)", "1"),
    "unstable_poles_coupled": ("unstable poles of the full 8-state model", "1"),
    "oscillatory_poles_long": ("complex poles of the longitudinal block (a pair counts two)", "1"),
    "oscillatory_poles_lat": ("complex poles of the lateral block (a pair counts two)", "1"),
    "oscillatory_poles_coupled": ("complex poles of the full 8-state model (a pair counts two)", "1"),
    "trim_speed": ("trimmed airspeed", "m/s"),
}


# ----------------------------------------------------------------------------- input
def parse_range(text: str, option: str, joint_range: float = math.radians(30.0)) -> np.ndarray:
    """The angles of a range option ``A:B:STEP`` [deg].

    Parameters
    ----------
    text : str
        ``A:B:STEP`` in degrees.
    option : str
        The option's name, for the error message.
    joint_range : float, optional
        [rad].

    Returns
    -------
    ndarray
        A, A + STEP, ... up to B (inclusive) [rad].

    Raises
    ------
    flightdyn.errors.InputError
        Naming the option, for anything but three finite numbers with A <= B, STEP > 0,
        both ends within +/- the joint range and at most 1001 points.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.morphing.sweep import parse_range
    >>> np.degrees(parse_range("-30:30:15", "--inboard")).round(6).tolist()
    [-30.0, -15.0, 0.0, 15.0, 30.0]
    """
    lim = math.degrees(joint_range)
    expected = f"A:B:STEP in degrees with -{lim:g} <= A <= B <= {lim:g} and STEP > 0 (e.g. -30:30:5)"
    parts = str(text).split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        a, b, s = (float(p) for p in parts)
    except ValueError:
        raise InputError(file="argument", field=option, value=text, expected=expected) from None
    if not all(math.isfinite(x) for x in (a, b, s)):
        raise InputError(file="argument", field=option, value=text, expected=expected)
    if s <= 0:
        raise InputError(file="argument", field=option, value=text, expected=f"a positive STEP; {expected}")
    if a < -lim - 1e-9 or b > lim + 1e-9:
        raise InputError(
            file="argument",
            field=option,
            value=text,
            expected=f"angles within the joint range +/-{lim:g} deg; {expected}",
        )
    if a > b:
        raise InputError(file="argument", field=option, value=text, expected=f"A <= B; {expected}")
    n = int(math.floor((b - a) / s + 1e-9)) + 1
    if n > 1001:
        raise InputError(file="argument", field=option, value=text, expected="at most 1001 angles")
    return np.radians(a + s * np.arange(n))


def configuration(mode: str, inboard: float, outboard: float) -> tuple[float, float, float, float]:
    """The four sweep angles of a map point.

    Parameters
    ----------
    mode : {'symmetric', 'asymmetric'}
    inboard, outboard : float
        [rad].

    Returns
    -------
    tuple of 4 float
        mu1..mu4 [rad].

    Examples
    --------
    >>> from flightdyn.morphing.sweep import configuration
    >>> configuration("symmetric", 0.1, 0.2), configuration("asymmetric", 0.1, 0.2)
    ((0.1, 0.2, 0.1, 0.2), (0.0, 0.0, 0.1, 0.2))
    """
    if mode == "symmetric":
        return (inboard, outboard, inboard, outboard)
    if mode == "asymmetric":
        return (0.0, 0.0, inboard, outboard)
    raise InputError(field="mode", value=mode, expected="symmetric or asymmetric")


# ----------------------------------------------------------------------------- one point
def _count(A: np.ndarray) -> tuple[int, int]:
    lam = np.linalg.eigvals(A)
    tol = 1e-7 * max(1.0, float(np.max(np.abs(lam))))
    return int(np.sum(lam.real > tol)), int(np.sum(np.abs(lam.imag) > tol))


def pole_counts(ss) -> dict[str, int]:
    """The unstable and oscillatory pole counts of the longitudinal block, the lateral block and the full model.

    A pole is unstable when its real part exceeds 1e-7 max(1, |largest pole|), oscillatory
    when its imaginary part does; a complex pair counts as two.

    Parameters
    ----------
    ss : flightdyn.analysis.linearize.StateSpace
        In Nelson's states (u, w, q, theta, beta, p, r, phi).

    Returns
    -------
    dict of str to int
        ``unstable_poles_long``, ``unstable_poles_lat``, ``unstable_poles_coupled``,
        ``oscillatory_poles_long``, ``oscillatory_poles_lat``, ``oscillatory_poles_coupled``.
    """
    A = np.asarray(ss.A, float)
    ix = {n: k for k, n in enumerate(ss.states)}
    L = [ix[n] for n in _LONG]
    X = [ix[n] for n in _LAT]
    out = {}
    for tag, M in (("long", A[np.ix_(L, L)]), ("lat", A[np.ix_(X, X)]), ("coupled", A)):
        u, o = _count(M)
        out[f"unstable_poles_{tag}"] = u
        out[f"oscillatory_poles_{tag}"] = o
    return out


def trim_at_thrust(ac, config: dict, altitude: float, thrust: float, guess: dict | None = None):
    """The level trim where the required thrust is ``thrust``, on the front side of the drag curve.

    A secant iteration on the speed over level trims (each warm-started); it falls back to
    :func:`flightdyn.analysis.trim.trim_constant_thrust` when the iteration does not
    converge or lands on the back side.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
    config : dict
        The configuration [rad].
    altitude : float
        [m].
    thrust : float
        [N].
    guess : dict, optional
        ``{"speed", "x0"}``: a neighbouring point's; 22 m/s (the unswept 2 N trim) by default.

    Returns
    -------
    flightdyn.analysis.trim.TrimResult

    Raises
    ------
    flightdyn.errors.TrimError
        If there is no front-side trim between 12 and 40 m/s.
    """
    from ..analysis.trim import trim, trim_constant_thrust

    g = guess or {}
    v0 = float(g.get("speed", 22.0))
    x0 = g.get("x0")
    try:
        t0 = trim(ac, v0, altitude, config=config, x0=x0, diagnose=False, max_nfev=40)
        v1 = v0 * 1.03
        t1 = trim(ac, v1, altitude, config=config, x0=t0.initial_guess(), diagnose=False, max_nfev=40)
        f0, f1 = t0.thrust - thrust, t1.thrust - thrust
        for _ in range(30):
            if abs(f1) < 1e-9 * thrust or abs(v1 - v0) < 1e-10:
                break
            if f1 == f0:
                raise TrimError("flat drag curve", constraint="thrust")
            v2 = v1 - f1 * (v1 - v0) / (f1 - f0)
            v2 = min(max(v2, 0.7 * v1), 1.4 * v1)  # keep the step on this branch
            t2 = trim(ac, v2, altitude, config=config, x0=t1.initial_guess(), diagnose=False, max_nfev=40)
            v0, f0, v1, f1, t1 = v1, f1, v2, t2.thrust - thrust, t2
        slope = (f1 - f0) / (v1 - v0) if v1 != v0 else 0.0
        if abs(f1) < 1e-6 * thrust and slope > 0:
            return t1
    except TrimError:
        pass
    res = trim_constant_thrust(ac, altitude, thrust=thrust, config=config, speed_range=(12.0, 40.0), n_grid=15)
    if res.fast is None:
        raise TrimError(f"no front-side trim at {thrust:g} N between 12 and 40 m/s", constraint="thrust")
    return res.fast


def _model(node, ref):
    """The point's DerivativeModel, stall-blend centres at the linear stall angles (see the
    module docstring)."""
    from .aero import _NodeModel

    d = node.derivatives()
    if np.isfinite(d.CLmax) and d.CLa > 0:
        centres = ((d.CLmax - d.CL0) / d.CLa, (-d.CLmax - d.CL0) / d.CLa)
    else:
        centres = (np.inf, -np.inf)
    return _NodeModel(d, ref, centres)


def base_aircraft(v=None):
    """The vehicle as an aircraft whose aerodynamics each map point replaces with its own lattice solution.

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.

    Returns
    -------
    flightdyn.aircraft.Aircraft
        The mass model, engine and controls of :func:`flightdyn.morphing.aircraft.build`.
    """
    from .aircraft import build

    return build(nodes=[0.0], v=v, cache=False)


def point(
    ac,
    ref,
    mu,
    *,
    speed: float | None = None,
    altitude: float = ALTITUDE,
    guess: dict | None = None,
    exact_centres: bool = False,
):
    """The derivatives, the trim and the pole counts of one configuration.

    The lattice solved at the configuration (no table), the stall-blend centres at the linear
    stall angles unless ``exact_centres`` (the trims lie far below the stall: the trim speed
    agrees with the exact route to 1e-5 and the poles to 0.03 %).

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
        :func:`base_aircraft`.
    ref : flightdyn.aero.base.Reference
        The common reference.
    mu : sequence of 4 float
        mu1..mu4 [rad].
    speed : float, optional
        Trim at this speed [m/s]; at the thesis's constant 2 N by default.
    altitude : float, optional
        [m].
    guess : dict, optional
        A neighbouring point's trim, ``{"speed", "x0"}``.
    exact_centres : bool, optional
        Solve the stall-blend centres for the exact CLmax peak.

    Returns
    -------
    derivatives : dict of str to float
        :data:`DERIVATIVES`.
    counts : dict of str to int or None
        :func:`pole_counts`; None when the trim fails.
    trim : flightdyn.analysis.trim.TrimResult or None
    ss : flightdyn.analysis.linearize.StateSpace or None
        In Nelson's states.
    """
    from ..analysis.linearize import linearize
    from .aero import configuration_data, configuration_model
    from .aircraft import THRUST, nelson_state_space, vehicle_of
    from .vehicle import CONFIG_NAMES

    v = vehicle_of(ac)
    node = configuration_data(mu, v, reference=ref)
    ders = {n: float(node.values[n]) for n in DERIVATIVES}
    model = configuration_model(mu, v, reference=ref) if exact_centres else _model(node, ref)
    a = replace(ac, aero=model)
    cfg = dict(zip(CONFIG_NAMES, (float(m) for m in mu)))
    try:
        if speed is None:
            tr = trim_at_thrust(a, cfg, altitude, THRUST, guess)
        else:
            from ..analysis.trim import trim

            tr = trim(a, speed, altitude, config=cfg, x0=(guess or {}).get("x0"), diagnose=False)
    except TrimError:
        return ders, None, None, None
    ss = nelson_state_space(linearize(a, tr, velocity="body", heading=False), tr)
    return ders, pole_counts(ss), tr, ss


# ----------------------------------------------------------------------------- the map
@dataclass
class SweepMap:
    """The maps of one sweep (:func:`sweep_map`).

    Parameters
    ----------
    mode : {'symmetric', 'asymmetric'}
    inboard, outboard : ndarray
        The angles [rad].
    maps : dict
        Name (:data:`MAPS`) -> array ``[inboard, outboard]`` (NaN where the trim failed, for
        the pole counts).
    trim_speed : ndarray
        [m/s], NaN where the trim failed.
    speed : float or None
        The trim speed asked for; None: the thesis's constant 2 N.
    altitude : float
        [m].
    seconds : float, optional
        The time it took.
    failed : list, optional
        (inboard, outboard) [rad] of the failed trims.
    """

    mode: str
    inboard: np.ndarray
    outboard: np.ndarray
    maps: dict
    trim_speed: np.ndarray
    speed: float | None
    altitude: float
    seconds: float = 0.0
    failed: list = field(default_factory=list)  # (inboard, outboard) [rad] of failed trims

    @property
    def n_points(self) -> int:
        """The number of points of the grid."""
        return self.inboard.size * self.outboard.size

    def to_json(self) -> dict:
        """The maps as ``flightdyn sweep --json`` prints them.

        Returns
        -------
        dict
            ``{"inboard_deg", "outboard_deg", "maps": {name: [[...]]}, "trim_speed": [[...]]}``,
            each map indexed ``[inboard][outboard]``, null where NaN; the trim speed in m/s.
        """
        out = {}
        for name in MAPS:
            out[name] = [
                [None if not np.isfinite(x) else (int(x) if name in POLE_COUNTS else float(x)) for x in r]
                for r in self.maps[name]
            ]
        return {
            "inboard_deg": [float(x) for x in np.round(np.degrees(self.inboard), 10)],
            "outboard_deg": [float(x) for x in np.round(np.degrees(self.outboard), 10)],
            "maps": out,
            "trim_speed": [[None if not np.isfinite(x) else float(x) for x in r] for r in self.trim_speed],
        }

    def to_dataset(self):
        """The maps as a dataset.

        Returns
        -------
        xarray.Dataset
            Over (inboard_deg, outboard_deg): the maps and the trim speed, with units and
            descriptions.
        """
        import xarray as xr

        coords = {
            "inboard_deg": np.round(np.degrees(self.inboard), 10),
            "outboard_deg": np.round(np.degrees(self.outboard), 10),
        }
        data = {}
        for name in MAPS + ("trim_speed",):
            arr = self.trim_speed if name == "trim_speed" else self.maps[name]
            desc, unit = _DESCRIPTION[name]
            data[name] = (("inboard_deg", "outboard_deg"), np.asarray(arr, float), {"long_name": desc, "units": unit})
        which = (
            "both wings at (inboard, outboard): mu1 = mu3 = inboard, mu2 = mu4 = outboard"
            if self.mode == "symmetric"
            else "left wing at (inboard, outboard), right wing straight: mu1 = mu2 = 0, mu3 = inboard, mu4 = outboard"
        )
        trim = (
            f"level at {self.speed:g} m/s" if self.speed is not None else "level at a constant 2 N of thrust"
        ) + f", {self.altitude:g} m"
        ds = xr.Dataset(
            data,
            coords=coords,
            attrs={
                "title": f"morphing MAV, {self.mode} configuration-space maps",
                "configuration": which,
                "sweep_convention": "positive swept back; the outboard angle is measured from its inboard section",
                "trim": trim,
                "derivatives": "vortex lattice at each configuration, referred to the unswept configuration's "
                "area, span and chord; per radian",
                "poles": "long: 4-state longitudinal block (u, w, q, theta); lat: 4-state lateral block "
                "(beta, p, r, phi); coupled: the full 8-state model; a complex pair counts two",
                "failed_trims": len(self.failed),
                "source": "after Grant, Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft, "
                "M.S. thesis, University of Florida, 2009, Figs. 3-11 to 3-25",
            },
        )
        ds["inboard_deg"].attrs = {
            "long_name": "inboard sweep" + (" (left wing)" if self.mode == "asymmetric" else ""),
            "units": "deg",
        }
        ds["outboard_deg"].attrs = {
            "long_name": "outboard sweep from the inboard section"
            + (" (left wing)" if self.mode == "asymmetric" else ""),
            "units": "deg",
        }
        return ds

    def write(self, folder) -> list[Path]:
        """Write the netCDF file (xarray, scipy engine) and a CSV (one row per point).

        Parameters
        ----------
        folder : str or pathlib.Path

        Returns
        -------
        list of pathlib.Path
            ``morphing_sweep_MODE.nc`` and ``morphing_sweep_MODE.csv``.
        """
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        stem = folder / f"morphing_sweep_{self.mode}"
        nc = stem.with_suffix(".nc")
        self.to_dataset().to_netcdf(nc, engine="scipy")
        csv = stem.with_suffix(".csv")
        names = MAPS + ("trim_speed",)
        with open(csv, "w") as fh:
            fh.write("inboard_deg,outboard_deg," + ",".join(names) + "\n")
            for i, a in enumerate(self.inboard):
                for j, b in enumerate(self.outboard):
                    vals = [self.trim_speed[i, j] if n == "trim_speed" else self.maps[n][i, j] for n in names]
                    cells = [
                        "nan" if not np.isfinite(x) else (f"{int(x)}" if n in POLE_COUNTS else f"{x:.10g}")
                        for n, x in zip(names, vals)
                    ]
                    fh.write(f"{math.degrees(a):.6g},{math.degrees(b):.6g}," + ",".join(cells) + "\n")
        return [nc, csv]

    def plot(self, folder) -> list[Path]:
        """One contour plot (PNG) per map, inboard sweep across, outboard sweep up, as the thesis's Figs. 3-11 to 3-25.

        Parameters
        ----------
        folder : str or pathlib.Path

        Returns
        -------
        list of pathlib.Path
            ``morphing_sweep_MODE_NAME.png``.
        """
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        x = np.degrees(self.inboard)
        y = np.degrees(self.outboard)
        side = " (left wing; right wing straight)" if self.mode == "asymmetric" else ""
        paths = []
        for name in MAPS:
            Z = np.asarray(self.maps[name], float).T  # rows: outboard, columns: inboard
            desc, unit = _DESCRIPTION[name]
            fig, ax = plt.subplots(figsize=(6.0, 4.8))
            finite = Z[np.isfinite(Z)]
            if x.size > 1 and y.size > 1 and finite.size and np.ptp(finite) > 0:
                if name in POLE_COUNTS:
                    lv = np.arange(finite.min() - 0.5, finite.max() + 1.5, 1.0)
                    cs = ax.contourf(x, y, Z, levels=lv, cmap="viridis")
                    cb = fig.colorbar(cs, ax=ax, ticks=np.arange(finite.min(), finite.max() + 1))
                else:
                    cs = ax.contourf(x, y, Z, levels=14, cmap="viridis")
                    ax.contour(x, y, Z, levels=cs.levels, colors="k", linewidths=0.4)
                    cb = fig.colorbar(cs, ax=ax)
            else:  # a constant map or a single row: show the values as a scatter
                X, Y = np.meshgrid(x, y)
                cs = ax.scatter(X.ravel(), Y.ravel(), c=Z.ravel(), cmap="viridis", s=60)
                cb = fig.colorbar(cs, ax=ax)
            cb.set_label(f"{name} [{unit}]" if unit != "1" else name)
            X, Y = np.meshgrid(x, y)
            bad = ~np.isfinite(Z)
            if bad.any():
                ax.plot(X[bad], Y[bad], "rx", ms=6, label="trim failed")
                ax.legend(fontsize=7, loc="upper right")
            ax.set_xlabel(f"inboard sweep [deg]{side}")
            ax.set_ylabel("outboard sweep [deg]")
            ax.set_title(f"{self.mode}: {desc}", fontsize=9)
            ax.grid(True, alpha=0.3)
            fig.tight_layout()
            p = folder / f"morphing_sweep_{self.mode}_{name}.png"
            fig.savefig(p, dpi=110)
            plt.close(fig)
            paths.append(p)
        return paths


def _point_row(ac, ref, mode, a, outboard, speed, altitude, guess):
    """The points (inboard ``a``, each of ``outboard``) of one row, in order, each trim
    warm-started from the previous successful one (from ``guess`` at the first):
    [(derivatives, counts or None, trim speed or None, warm-start guess or None)]."""
    out = []
    for b in outboard:
        ders, counts, tr, _ = point(
            ac, ref, configuration(mode, float(a), float(b)), speed=speed, altitude=altitude, guess=guess
        )
        if counts is None:
            out.append((ders, None, None, None))
        else:
            guess = {"speed": tr.speed, "x0": tr.initial_guess()}
            out.append((ders, counts, float(tr.speed), guess))
    return out


#: what a forked worker computes with (set by :func:`sweep_map` just before the pool forks)
_WORK: tuple | None = None


def _worker_row(args):
    ac, ref, mode, speed, altitude = _WORK
    i, a, outboard, guess = args
    rows = _point_row(ac, ref, mode, a, outboard, speed, altitude, guess)
    return i, [(d, c, sp) for d, c, sp, _ in rows]


def default_workers(n_rows: int, n_points: int) -> int:
    """The worker processes of a map.

    Parameters
    ----------
    n_rows : int
        Rows of the map.
    n_points : int
        Its points.

    Returns
    -------
    int
        One per CPU core (``FLIGHTDYN_WORKERS`` overrides), at most one per row, and 1
        (serial, in this process) for a map of fewer than 30 points, where starting the
        workers would cost more than it saves, or where processes cannot be forked.

    Examples
    --------
    >>> from flightdyn.morphing.sweep import default_workers
    >>> default_workers(5, 25)
    1
    """
    import multiprocessing as mp
    import os

    env = os.environ.get("FLIGHTDYN_WORKERS")
    try:
        cores = (
            int(env)
            if env
            else (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1))
        )
    except ValueError:
        raise InputError(field="FLIGHTDYN_WORKERS", value=env, expected="a whole number of processes") from None
    if n_points < 30 or "fork" not in mp.get_all_start_methods():
        return 1
    return max(1, min(cores, n_rows))


def _rows_chunk(payload, rows, threads=None):
    """The rows ``rows`` of a map (after its first column) as an xarray Dataset over
    (row, column): what :func:`flightdyn.distributed.map_chunks` gathers for a sweep on a
    Dask scheduler."""
    import xarray as xr

    ac, ref, mode, speed, altitude, inboard, rest, starts = payload
    rows = np.asarray(rows, dtype=np.int64)
    data = {n: np.full((rows.size, rest.size), np.nan) for n in MAPS + ("trim_speed",)}
    for k, i in enumerate(rows):
        for j, (d, c, sp, _) in enumerate(_point_row(ac, ref, mode, inboard[i], rest, speed, altitude, starts[i])):
            for name, val in d.items():
                data[name][k, j] = val
            if c is not None:
                for name, val in c.items():
                    data[name][k, j] = val
                data["trim_speed"][k, j] = sp
    return xr.Dataset(
        {n: (("row", "column"), a) for n, a in data.items()},
        coords={"row": rows.astype(np.int32), "column": np.arange(rest.size, dtype=np.int32)},
    )


def sweep_map(
    mode: str,
    inboard: Sequence[float],
    outboard: Sequence[float],
    *,
    speed: float | None = None,
    altitude: float = ALTITUDE,
    v=None,
    progress: Callable[[int, int], None] | None = None,
    ac=None,
    workers: int | None = None,
    scheduler: str | None = None,
    rows_file: str | Path | None = None,
) -> SweepMap:
    """The maps over an inboard x outboard grid (docs/morphing.md, "Maps over the configuration space").

    The trims are warm-started along each row from its first point, and the first point of a
    row from the first point of the row above.  So the first column is solved first, in this
    process, and then the rows, each independent of the others, by ``workers`` forked
    processes (default :func:`default_workers`: one per core; 1: all in this process).  Every
    point then sees the same starting guess as in a serial run, and the maps are the same,
    whatever the number of workers.

    ``scheduler`` (``'local'``, ``'serial'`` or a Dask scheduler's address ``tcp://HOST:PORT``):
    the rows go to :func:`flightdyn.distributed.map_chunks` instead, one task per row, each
    finished row written at once to ``rows_file`` (a netCDF file, default
    ``morphing_sweep_rows.nc`` in the working folder), so that a lost worker loses no row
    and the same sweep again resumes; the maps are the same as the forked workers'.

    Parameters
    ----------
    mode : {'symmetric', 'asymmetric'}
    inboard, outboard : sequence of float
        The angles [rad].
    speed : float, optional
        Level trims at that speed [m/s]; None: at the thesis's constant 2 N.
    altitude : float, optional
        [m].
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    progress : callable, optional
        ``progress(k, n)`` after each point (after each row when run in parallel).
    ac : flightdyn.aircraft.Aircraft, optional
        :func:`base_aircraft` by default.
    workers : int, optional
        Forked worker processes.
    scheduler : str, optional
        ``'local'``, ``'serial'`` or a Dask scheduler's address.
    rows_file : str or pathlib.Path, optional
        The rows' file with a scheduler.

    Returns
    -------
    SweepMap

    Raises
    ------
    flightdyn.errors.InputError
        For an unknown mode, a speed that is not positive, a bad number of workers.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.morphing.sweep import sweep_map
    >>> m = sweep_map("asymmetric", np.radians([15.0]), np.radians([15.0]))      # 0/0/15/15
    >>> round(float(m.trim_speed[0, 0]), 2)                                       # on 2 N
    22.26
    >>> int(m.maps["unstable_poles_coupled"][0, 0]), int(m.maps["oscillatory_poles_coupled"][0, 0])
    (1, 6)
    """
    from .aero import common_reference
    from .aircraft import vehicle_of

    global _WORK
    if mode not in MODES:
        raise InputError(field="mode", value=mode, expected="symmetric or asymmetric")
    if speed is not None and not (math.isfinite(speed) and speed > 0):
        raise InputError(file="argument", field="--speed", value=speed, expected="a positive airspeed")
    if workers is not None and not (isinstance(workers, (int, np.integer)) and workers >= 1):
        raise InputError(field="workers", value=workers, expected="a whole number of processes, 1 or more")
    inboard = np.asarray(inboard, float).ravel()
    outboard = np.asarray(outboard, float).ravel()
    t0 = time.perf_counter()
    ac = ac or base_aircraft(v)
    vv = vehicle_of(ac)
    ref = common_reference(vv)
    shape = (inboard.size, outboard.size)
    maps = {n: np.full(shape, np.nan) for n in MAPS}
    speeds = np.full(shape, np.nan)
    n = inboard.size * outboard.size
    nw = default_workers(inboard.size, n) if workers is None else int(workers)
    done = 0

    def store(i, j, ders, counts, sp):
        for name, val in ders.items():
            maps[name][i, j] = val
        if counts is not None:
            for name, val in counts.items():
                maps[name][i, j] = val
            speeds[i, j] = sp

    def tick(k):
        nonlocal done
        done += k
        if progress is not None:
            progress(done, n)

    # the first column, serially: each row's starting guess
    starts = []  # (the guess for the rest of row i)
    row_start = None
    for i, a in enumerate(inboard):
        ((ders, counts, sp, g),) = _point_row(ac, ref, mode, a, outboard[:1], speed, altitude, row_start)
        store(i, 0, ders, counts, sp)
        if g is not None:
            row_start = g
        starts.append(g if g is not None else row_start)
        tick(1)
    rest = outboard[1:]
    if rest.size:
        jobs = [(i, float(a), rest, starts[i]) for i, a in enumerate(inboard)]
        if scheduler is not None:
            from .. import __version__
            from ..distributed import map_chunks, study_key

            starts_ = [g if g is not None else None for g in starts]
            key = study_key(
                "sweep",
                __version__,
                mode,
                inboard,
                outboard,
                speed,
                altitude,
                [None if g is None else float(g["speed"]) for g in starts_],
            )
            ds, _ = map_chunks(
                _rows_chunk,
                (ac, ref, mode, speed, altitude, inboard, rest, starts_),
                inboard.size,
                out=Path(rows_file or "morphing_sweep_rows.nc"),
                key=key,
                dim="row",
                chunk=1,
                scheduler=scheduler,
                workers=workers,
                progress=None if progress is None else (lambda k, total: progress(inboard.size + k * rest.size, n)),
            )
            for name in MAPS:
                maps[name][:, 1:] = ds[name].values
            speeds[:, 1:] = ds["trim_speed"].values
        elif nw <= 1:
            results = (
                (i, [(d, c, sp) for d, c, sp, _ in _point_row(ac, ref, mode, a, r, speed, altitude, g)])
                for i, a, r, g in jobs
            )
            for i, row in results:
                for j, (d, c, sp) in enumerate(row, start=1):
                    store(i, j, d, c, sp)
                tick(len(row))
        else:
            import multiprocessing as mp
            from concurrent.futures import ProcessPoolExecutor, as_completed

            _WORK = (ac, ref, mode, speed, altitude)
            try:
                with ProcessPoolExecutor(max_workers=nw, mp_context=mp.get_context("fork")) as pool:
                    futures = [pool.submit(_worker_row, job) for job in jobs]
                    for f in as_completed(futures):
                        i, row = f.result()
                        for j, (d, c, sp) in enumerate(row, start=1):
                            store(i, j, d, c, sp)
                        tick(len(row))
            finally:
                _WORK = None
    failed = [
        (float(inboard[i]), float(outboard[j]))
        for i in range(shape[0])
        for j in range(shape[1])
        if not np.isfinite(speeds[i, j])
    ]
    return SweepMap(mode, inboard, outboard, maps, speeds, speed, altitude, time.perf_counter() - t0, failed)
