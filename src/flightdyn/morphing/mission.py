"""The window missions of the morphing MAV (docs/missions.md): a mission file (start, morphing
segments and schedules, buildings, a window), the controllers of :mod:`flightdyn.morphing.control`,
the nonlinear 6-DOF flight with I(t), I_dot(t) and the tabulated lattice aerodynamics (or the
thesis's linear-parameter-varying form, :mod:`flightdyn.morphing.lpv`), and the outcome:
``hit-window``, ``hit-building`` or ``miss``.

D. T. Grant, *Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis,
University of Florida, 2009, sec. 3.4.4 (the dive: cruise unswept, sweep back for the dive with
the outboard at twice the inboard, back to nominal for the window) and 3.4.5 (the turn:
equal-but-opposite asymmetric sweep).  The thesis gives no coordinates, dwell times or gains;
the bundled mission files say what was designed and why.  :func:`load_mission` reads a
mission, :func:`fly` flies one of its variants (fast, slow, continuous, swept, straight).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError

MISSIONS = ("dive", "turn")
VARIANTS = ("fast", "slow", "continuous", "swept", "straight")
AXES = ("north", "east", "height")


# ------------------------------------------------------------------------------ geometry
@dataclass(frozen=True)
class Building:
    """An axis-aligned block of a mission.

    Parameters
    ----------
    name : str
    lo, hi : ndarray
        (north, east, height) of its low and high corners [m] (height above the ground).
    """

    name: str
    lo: np.ndarray  # (north, east, height)
    hi: np.ndarray

    def to_dict(self) -> dict:
        """The block as JSON writes it: its name and the north, east, height ranges [m]."""
        return {"name": self.name, **{a: [float(self.lo[i]), float(self.hi[i])] for i, a in enumerate(AXES)}}


@dataclass(frozen=True)
class Window:
    """A square opening in a face of a building.

    Parameters
    ----------
    building : str
        The building's name.
    centre : ndarray
        (north, east, height) [m].
    size : float
        Its side [m].
    axis : int
        The axis the face is normal to (0 north, 1 east, 2 height).
    side : int
        -1: the face at the low end, which a path enters moving in +axis; +1 the other.
    """

    building: str
    centre: np.ndarray
    size: float
    axis: int
    side: int

    def to_dict(self) -> dict:
        """The window as JSON writes it: building, size, centre and face."""
        return {
            "building": self.building,
            "size": self.size,
            **{a: float(self.centre[i]) for i, a in enumerate(AXES)},
            "face": f"{'-' if self.side < 0 else '+'}{AXES[self.axis]}",
        }


@dataclass(frozen=True)
class Schedule:
    """How the wings move between the segments' targets.

    Parameters
    ----------
    form : {'stepped', 'continuous', 'fixed'}
        Steps of ``step`` at ``rate``, each followed by ``dwell``; continuous at ``rate``; or
        ``value`` for the whole flight.
    step : float, optional
        [rad].
    rate : float, optional
        [rad/s].
    dwell : float, optional
        [s].
    value : float, optional
        [rad].
    """

    form: str
    step: float = 0.0
    rate: float = 0.0
    dwell: float = 0.0
    value: float = 0.0


@dataclass(frozen=True)
class Mission:
    """A window mission (:func:`load_mission`), SI.

    Parameters
    ----------
    name, kind, file : str
        Its name, ``'dive'`` or ``'turn'``, its file.
    start : dict
        north, east, altitude [m], heading [rad].
    thrust : float
        [N].
    duration : float
        [s].
    step : float
        The integration step [s].
    nodes : tuple of float
        d of the configuration nodes the controllers are designed at [rad].
    segments : tuple of (float, float)
        (time [s], target d [rad]).
    schedules : dict
        Variant -> :class:`Schedule`.
    buildings : tuple of Building
    window : Window
    altitude_command : float or None, optional
        The dive's altitude command [m].
    nominal, swept : float, optional
        The dive's nominal and swept d [rad].
    bank : float, optional
        The turn's bank at the largest node [rad].
    raw : dict, optional
        The file's mapping.
    """

    name: str
    kind: str  # dive | turn
    file: str
    start: dict  # north, east, altitude [m], heading [rad]
    thrust: float  # N
    duration: float  # s
    step: float  # s (integration)
    nodes: tuple[float, ...]  # d of the configuration nodes [rad]
    segments: tuple[tuple[float, float], ...]  # (time [s], target d [rad])
    schedules: dict  # variant -> Schedule
    buildings: tuple[Building, ...]
    window: Window
    altitude_command: float | None = None  # dive [m]
    nominal: float = 0.0
    swept: float = 0.0
    bank: float = 0.0  # turn: bank at the largest node [rad]
    raw: dict = field(default_factory=dict, repr=False)

    def bank_of(self, d: float) -> float:
        """The turn's bank at the family variable ``d`` [rad] (in proportion to the largest node); 0 for a dive."""
        return self.bank * d / max(abs(n) for n in self.nodes) if self.kind == "turn" else 0.0


def _open(name_or_path: str) -> tuple[str, str]:
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if not p.is_file():
            raise InputError(file=str(p), field="mission", value=str(p), expected="an existing mission file")
        return p.read_text(), str(p)
    if name_or_path in MISSIONS:
        res = resources.files("flightdyn.examples").joinpath(f"mission_{name_or_path}.yaml")
        return res.read_text(), f"mission_{name_or_path}.yaml"
    raise InputError(
        field="mission",
        value=name_or_path,
        expected=f"a bundled mission ({', '.join(MISSIONS)}) or a mission file (.yaml)",
    )


def _q(raw, key, kind, file, where, default=None):
    from ..units import to_si

    if key not in raw:
        if default is None:
            raise InputError(file=file, field=f"{where}.{key}" if where else key, value=None, expected="a value")
        return default
    v = float(to_si(raw[key], kind, field=f"{where}.{key}" if where else key, file=file))
    if not math.isfinite(v):
        raise InputError(file=file, field=f"{where}.{key}" if where else key, value=raw[key], expected="a finite value")
    return v


def _keys(raw, allowed, file, where):
    if not isinstance(raw, dict):
        raise InputError(file=file, field=where, value=raw, expected="a mapping")
    for k in raw:
        if k not in allowed:
            import difflib

            close = difflib.get_close_matches(str(k), sorted(allowed), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise InputError(
                file=file,
                field=f"{where}.{k}" if where else k,
                value=k,
                expected=f"one of {', '.join(sorted(allowed))}{hint}",
            )


def _range(raw, key, file, where):
    from ..units import to_si

    v = raw.get(key)
    if not isinstance(v, list) or len(v) != 2:
        raise InputError(file=file, field=f"{where}.{key}", value=v, expected="[low, high] in metres")
    lo, hi = (float(to_si(x, "length", field=f"{where}.{key}", file=file)) for x in v)
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise InputError(file=file, field=f"{where}.{key}", value=v, expected="finite low < high")
    return lo, hi


def _schedule(raw, file, where) -> Schedule:
    _keys(raw, {"form", "step", "rate", "dwell", "value"}, file, where)
    form = raw.get("form")
    if form not in ("stepped", "continuous", "fixed"):
        raise InputError(file=file, field=f"{where}.form", value=form, expected="stepped, continuous or fixed")
    if form == "fixed":
        return Schedule("fixed", value=_q(raw, "value", "angle", file, where))
    rate = _q(raw, "rate", "angular_rate", file, where)
    if not rate > 0:
        raise InputError(file=file, field=f"{where}.rate", value=raw["rate"], expected="a positive finite rate")
    if form == "continuous":
        return Schedule("continuous", rate=rate)
    step = _q(raw, "step", "angle", file, where)
    dwell = _q(raw, "dwell", "time", file, where)
    if not step > 0:
        raise InputError(file=file, field=f"{where}.step", value=raw["step"], expected="a positive angle")
    if not dwell >= 0:
        raise InputError(file=file, field=f"{where}.dwell", value=raw["dwell"], expected="a non-negative time")
    return Schedule("stepped", step=step, rate=rate, dwell=dwell)


def _window(raw, buildings, file) -> Window:
    _keys(raw, {"building", "north", "east", "height", "size"}, file, "window")
    c = np.array([_q(raw, a, "length", file, "window") for a in AXES])
    size = _q(raw, "size", "length", file, "window")
    if not size > 0:
        raise InputError(file=file, field="window.size", value=raw["size"], expected="a positive length")
    name = raw.get("building")
    owners = [b for b in buildings if b.name == name]
    if not owners:
        raise InputError(
            file=file,
            field="window.building",
            value=name,
            expected="the name of a building of the mission: " + ", ".join(b.name for b in buildings),
        )
    b = owners[0]
    tol = 1e-6
    for axis in range(3):
        for side, plane in ((-1, b.lo[axis]), (1, b.hi[axis])):
            if abs(c[axis] - plane) > tol:
                continue
            others = [i for i in range(3) if i != axis]
            if all(b.lo[i] + 0.5 * size <= c[i] + tol and c[i] - tol <= b.hi[i] - 0.5 * size for i in others):
                return Window(b.name, c, size, axis, side)
    raise InputError(
        file=file,
        field="window",
        value={a: float(c[i]) for i, a in enumerate(AXES)},
        expected=f"a window of {size:g} m whose centre lies on a face of building '{b.name}' "
        f"(north {b.lo[0]:g}..{b.hi[0]:g} m, east {b.lo[1]:g}..{b.hi[1]:g} m, height "
        f"{b.lo[2]:g}..{b.hi[2]:g} m) and which that face holds whole",
    )


def load_mission(name_or_path: str) -> Mission:
    """Read and check a mission file (docs/missions.md).

    Parameters
    ----------
    name_or_path : str
        A bundled name (``'dive'``, ``'turn'``) or a path.

    Returns
    -------
    Mission

    Raises
    ------
    flightdyn.errors.InputError
        Naming the file and the field.

    Examples
    --------
    >>> from flightdyn.morphing.mission import load_mission
    >>> m = load_mission("dive")
    >>> m.kind, m.duration, m.window.size
    ('dive', 5.0, 1.0)
    """
    from ..io.strict_yaml import load_yaml

    text, file = _open(str(name_or_path))
    raw = load_yaml(text, file)
    top = {
        "mission",
        "description",
        "start",
        "thrust",
        "duration",
        "step",
        "nodes",
        "segments",
        "schedules",
        "buildings",
        "window",
        "controller",
        "turn",
    }
    _keys(raw, top, file, "")
    kind = raw.get("mission")
    if kind not in MISSIONS:
        raise InputError(file=file, field="mission", value=kind, expected="dive or turn")
    st = raw.get("start") or {}
    _keys(st, {"north", "east", "altitude", "heading"}, file, "start")
    start = {
        "north": _q(st, "north", "length", file, "start", 0.0),
        "east": _q(st, "east", "length", file, "start", 0.0),
        "altitude": _q(st, "altitude", "length", file, "start"),
        "heading": _q(st, "heading", "angle", file, "start", 0.0),
    }
    if not start["altitude"] > 0:
        raise InputError(file=file, field="start.altitude", value=st["altitude"], expected="a height above the ground")
    thrust = _q(raw, "thrust", "force", file, "")
    duration = _q(raw, "duration", "time", file, "")
    step = _q(raw, "step", "time", file, "", 0.005)
    for nm, v in (("thrust", thrust), ("duration", duration), ("step", step)):
        if not v > 0:
            raise InputError(file=file, field=nm, value=raw.get(nm), expected="a positive value")
    nd = raw.get("nodes") or {}
    _keys(nd, {"from", "to", "step"}, file, "nodes")
    a, b, s = (_q(nd, k, "angle", file, "nodes") for k in ("from", "to", "step"))
    if not (s > 0 and b > a):
        raise InputError(file=file, field="nodes", value=nd, expected="from < to and a positive step")
    nodes = tuple(float(x) for x in np.arange(a, b + 0.5 * s, s))
    segs = []
    for k, sg in enumerate(raw.get("segments") or []):
        _keys(sg, {"at", "to"}, file, f"segments[{k}]")
        t, d = _q(sg, "at", "time", file, f"segments[{k}]"), _q(sg, "to", "angle", file, f"segments[{k}]")
        if segs and t <= segs[-1][0]:
            raise InputError(file=file, field=f"segments[{k}].at", value=sg["at"], expected="times in increasing order")
        if not (nodes[0] - 1e-9 <= d <= nodes[-1] + 1e-9):
            raise InputError(
                file=file,
                field=f"segments[{k}].to",
                value=sg["to"],
                expected=f"a configuration within the nodes, {math.degrees(nodes[0]):g} to "
                f"{math.degrees(nodes[-1]):g} deg",
            )
        segs.append((t, d))
    scheds = {}
    for nm, sr in (raw.get("schedules") or {}).items():
        if nm not in VARIANTS:
            raise InputError(file=file, field=f"schedules.{nm}", value=nm, expected="one of " + ", ".join(VARIANTS))
        scheds[nm] = _schedule(sr, file, f"schedules.{nm}")
        if scheds[nm].form == "fixed" and not (nodes[0] - 1e-9 <= scheds[nm].value <= nodes[-1] + 1e-9):
            raise InputError(
                file=file,
                field=f"schedules.{nm}.value",
                value=sr["value"],
                expected=f"a configuration within the nodes, {math.degrees(nodes[0]):g} to "
                f"{math.degrees(nodes[-1]):g} deg",
            )
    blds = []
    for k, br in enumerate(raw.get("buildings") or []):
        _keys(br, {"name", "north", "east", "height"}, file, f"buildings[{k}]")
        rng = [_range(br, a, file, f"buildings[{k}]") for a in AXES]
        if rng[2][0] < 0:
            raise InputError(file=file, field=f"buildings[{k}].height", value=br["height"], expected="heights >= 0")
        blds.append(
            Building(str(br.get("name", f"building{k}")), np.array([r[0] for r in rng]), np.array([r[1] for r in rng]))
        )
    if not blds:
        raise InputError(file=file, field="buildings", value=None, expected="at least one building")
    for i in range(len(blds)):
        for j in range(i):
            if np.all(blds[i].lo < blds[j].hi) and np.all(blds[j].lo < blds[i].hi):
                raise InputError(
                    file=file,
                    field=f"buildings[{i}]",
                    value=blds[i].name,
                    expected=f"a building that does not overlap building '{blds[j].name}'",
                )
    if len({b.name for b in blds}) != len(blds):
        raise InputError(file=file, field="buildings", value=[b.name for b in blds], expected="distinct names")
    window = _window(raw.get("window") or {}, blds, file)
    ctl = raw.get("controller") or {}
    extra: dict[str, Any] = {}
    if kind == "dive":
        _keys(ctl, {"altitude_command", "nominal", "swept"}, file, "controller")
        extra = {
            "altitude_command": _q(ctl, "altitude_command", "length", file, "controller"),
            "nominal": _q(ctl, "nominal", "angle", file, "controller", nodes[0]),
            "swept": _q(ctl, "swept", "angle", file, "controller", nodes[-1]),
        }
        for nm in ("nominal", "swept"):
            if not any(abs(extra[nm] - n) < 1e-9 for n in nodes):
                raise InputError(file=file, field=f"controller.{nm}", value=ctl.get(nm), expected="one of the nodes")
    else:
        tr = raw.get("turn") or {}
        _keys(tr, {"bank"}, file, "turn")
        from .aircraft import TURN_BANK

        extra = {"bank": _q(tr, "bank", "angle", file, "turn", TURN_BANK)}
    return Mission(
        name=Path(file).stem,
        kind=kind,
        file=file,
        start=start,
        thrust=thrust,
        duration=duration,
        step=step,
        nodes=nodes,
        segments=tuple(segs),
        schedules=scheds,
        buildings=tuple(blds),
        window=window,
        raw=raw,
        **extra,
    )


# ------------------------------------------------------------------------------ schedules
def profile(m: Mission, variant: str) -> tuple[np.ndarray, np.ndarray]:
    """The configuration over the flight of a variant, piecewise linear.

    The stepped form's steps at their rate, dwells, segment changes.

    Parameters
    ----------
    m : Mission
    variant : str
        A schedule of the mission.

    Returns
    -------
    times : ndarray
        Knot times [s].
    values : ndarray
        d there [rad].

    Raises
    ------
    flightdyn.errors.InputError
        For a variant the mission has no schedule for.

    Examples
    --------
    >>> import math
    >>> from flightdyn.morphing.mission import load_mission, profile
    >>> t, d = profile(load_mission("dive"), "fast")
    >>> [round(math.degrees(x)) for x in d[:4]]            # 5 deg steps with dwells
    [0, 5, 5, 10]
    """
    if variant not in m.schedules:
        raise InputError(
            file=m.file,
            field="schedules",
            value=variant,
            expected="a variant of this mission: " + ", ".join(m.schedules),
        )
    s = m.schedules[variant]
    if s.form == "fixed":
        return np.array([0.0, m.duration]), np.array([s.value, s.value])
    d0 = m.nominal if m.kind == "dive" else m.nodes[0]
    times, vals = [0.0], [d0]
    t, d = 0.0, d0
    segs = list(m.segments) + [(math.inf, None)]
    for k in range(len(segs) - 1):
        t_at, target = segs[k]
        t_next = segs[k + 1][0]
        if t_at > t:
            t = t_at
            times.append(t)
            vals.append(d)
        while abs(target - d) > 1e-12 and t < t_next:
            move = target - d if s.form == "continuous" else math.copysign(min(s.step, abs(target - d)), target - d)
            t_end = t + abs(move) / s.rate
            if s.form == "continuous" and t_end > t_next:  # the next segment interrupts the move
                move *= (t_next - t) / (t_end - t)
                t_end = t_next
            t, d = t_end, d + move  # a step in progress is completed
            times.append(t)
            vals.append(d)
            if s.form == "stepped" and abs(target - d) > 1e-12 and s.dwell > 0 and t < t_next:
                t = min(t + s.dwell, t_next)
                times.append(t)
                vals.append(d)
    if times[-1] < m.duration:
        times.append(m.duration)
        vals.append(d)
    tt, vv = np.array(times), np.array(vals)
    keep = np.r_[True, np.diff(tt) > 1e-12]
    return tt[keep], vv[keep]


def config_schedule(m: Mission, variant: str):
    """The :func:`profile` of a variant as a :class:`flightdyn.configuration.ConfigSchedule` of ``d``."""
    from ..configuration import ConfigSchedule

    t, v = profile(m, variant)
    return ConfigSchedule.linear(["d"], t, v[:, None])


# ------------------------------------------------------------------------------ outcome
@dataclass(frozen=True)
class Outcome:
    """The outcome of a mission flight (:func:`judge`).

    Parameters
    ----------
    outcome : {'hit-window', 'hit-building', 'miss'}
    time : float or None
        Of the impact [s].
    point : list or None
        The impact point (north, east, height) [m].
    building : str or None
        The building hit.
    miss_distance : float or None
        From the window centre where the window plane is crossed [m].
    crossing : list or None
        That point.
    closest_approach : float
        The least distance of the path from the window centre [m].
    """

    outcome: str  # hit-window | hit-building | miss
    time: float | None  # of the impact [s]
    point: list | None  # impact point (north, east, height) [m]
    building: str | None
    miss_distance: float | None  # from the window centre where the window plane is crossed [m]
    crossing: list | None  # that point
    closest_approach: float  # least distance of the path from the window centre [m]


def _enter(p0, p1, b: Building):
    """Entry parameter s in [0, 1] and face (axis, side) where the segment p0->p1 enters the
    box b (slab method), or None."""
    d = p1 - p0
    s_in, s_out, face = 0.0, 1.0, None
    for i in range(3):
        if abs(d[i]) < 1e-15:
            if p0[i] <= b.lo[i] or p0[i] >= b.hi[i]:
                return None
            continue
        s1, s2 = (b.lo[i] - p0[i]) / d[i], (b.hi[i] - p0[i]) / d[i]
        side = -1 if d[i] > 0 else 1
        if s1 > s2:
            s1, s2 = s2, s1
        if s1 > s_in:
            s_in, face = s1, (i, side)
        s_out = min(s_out, s2)
        if s_in > s_out:
            return None
    if face is None:  # started inside
        return (0.0, None)
    return s_in, face


def _first_segment(P: np.ndarray, b: Building) -> int | None:
    """The first segment of the path P (n, 3) that enters or touches the box b (the slab
    method over all segments at once), or None."""
    P0, D = P[:-1], np.diff(P, axis=0)
    s_in = np.zeros(len(D))
    s_out = np.ones(len(D))
    with np.errstate(divide="ignore", invalid="ignore"):
        for i in range(3):
            s1 = (b.lo[i] - P0[:, i]) / D[:, i]
            s2 = (b.hi[i] - P0[:, i]) / D[:, i]
            still = D[:, i] == 0
            inside = (P0[:, i] > b.lo[i]) & (P0[:, i] < b.hi[i])
            lo_ = np.where(still, np.where(inside, -np.inf, np.inf), np.minimum(s1, s2))
            hi_ = np.where(still, np.where(inside, np.inf, -np.inf), np.maximum(s1, s2))
            s_in = np.maximum(s_in, lo_)
            s_out = np.minimum(s_out, hi_)
    k = np.flatnonzero(s_in <= s_out)
    return int(k[0]) if k.size else None


def judge(t: np.ndarray, P: np.ndarray, m: Mission) -> Outcome:
    """The outcome of a flight path against the mission's buildings and window.

    Parameters
    ----------
    t : ndarray
        (n,) times [s].
    P : ndarray
        (n, 3) north, east, height [m] (the cg).
    m : Mission

    Returns
    -------
    Outcome
    """
    w = m.window
    i_ax = w.axis
    impact = None
    first = [(_first_segment(P, b), b) for b in m.buildings]
    first = [(k, b) for k, b in first if k is not None]
    if first:
        k = min(k for k, _ in first)
        hits = [(e[0], e[1], b) for kb, b in first if kb == k and (e := _enter(P[k], P[k + 1], b)) is not None]
        s, face, b = min(hits, key=lambda h: h[0])
        impact = (k, s, face, b)
    end = len(t) - 1 if impact is None else impact[0] + 1
    # the window plane, crossed moving into the face
    cross = None
    plane = w.centre[i_ax]
    a_, c_ = P[:end, i_ax] - plane, P[1 : end + 1, i_ax] - plane
    ks = np.flatnonzero((a_ < 0) & (c_ >= 0) if w.side < 0 else (a_ > 0) & (c_ <= 0))
    if ks.size:
        k = int(ks[0])
        s = a_[k] / (a_[k] - c_[k])
        if not (impact is not None and k == impact[0] and s > impact[1] + 1e-12):
            cross = P[k] + s * (P[k + 1] - P[k])
    # closest approach over the flown path (segment-wise)
    seg = P[1 : end + 1] - P[:end]
    rel = w.centre - P[:end]
    lam = np.clip(np.einsum("ij,ij->i", rel, seg) / np.maximum(np.einsum("ij,ij->i", seg, seg), 1e-30), 0, 1)
    closest = (
        float(np.min(np.linalg.norm(P[:end] + lam[:, None] * seg - w.centre, axis=1)))
        if end
        else float(np.linalg.norm(P[0] - w.centre))
    )
    miss = None if cross is None else float(np.linalg.norm(cross - w.centre))
    if impact is None:
        return Outcome("miss", None, None, None, miss, None if cross is None else cross.tolist(), closest)
    k, s, face, b = impact
    pt = P[k] + s * (P[k + 1] - P[k])
    ti = float(t[k] + s * (t[k + 1] - t[k]))
    inside = (
        b.name == w.building
        and face == (w.axis, w.side)
        and all(abs(pt[i] - w.centre[i]) <= 0.5 * w.size for i in range(3) if i != w.axis)
    )
    return Outcome(
        "hit-window" if inside else "hit-building",
        ti,
        pt.tolist(),
        b.name,
        miss,
        None if cross is None else cross.tolist(),
        closest,
    )


# ------------------------------------------------------------------------------ flight
@dataclass
class MissionResult:
    """A mission flight (:func:`fly`).

    Parameters
    ----------
    mission : Mission
    variant : str
    model : {'nonlinear', 'lpv'}
    inertia_rates : bool
        Whether the I_dot w term was kept.
    t : ndarray
        (n,) [s].
    position : ndarray
        (n, 3) north, east, height [m].
    channels : dict
        Name -> array (SI).
    units : dict
        Their units.
    outcome : Outcome
    schedule : tuple
        (times, d values) flown.
    controller : dict
        The controller's description.
    flight_seconds : float, optional
        The wall time of the flight itself [s].
    """

    mission: Mission
    variant: str
    model: str  # nonlinear | lpv
    inertia_rates: bool
    t: np.ndarray
    position: np.ndarray  # (n, 3) north, east, height [m]
    channels: dict  # name -> array (SI)
    units: dict
    outcome: Outcome
    schedule: tuple  # (times, d values)
    controller: dict
    flight_seconds: float = float("nan")  # wall time of the flight itself [s]

    def to_dict(self) -> dict:
        """The flight as ``flightdyn mission --json`` prints it: the outcome, the miss distance,
        the impact, the window and the controller."""
        o = self.outcome
        return {
            "mission": self.mission.name,
            "kind": self.mission.kind,
            "variant": self.variant,
            "model": self.model,
            "inertia_rates": self.inertia_rates,
            "outcome": o.outcome,
            "miss_distance": o.miss_distance,
            "crossing": o.crossing,
            "closest_approach": o.closest_approach,
            "impact_time": o.time,
            "impact_point": o.point,
            "building": o.building,
            "window": self.mission.window.to_dict(),
            "duration": float(self.t[-1]),
            "controller": self.controller,
        }


@dataclass
class Design:
    """What a mission flies, designed once per mission and aircraft (:func:`design`).

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
        The family aircraft.
    controller : object
        :class:`flightdyn.morphing.control.AltitudeController` (dive) or
        :class:`flightdyn.morphing.control.TurnController` (turn).
    starts : dict, optional
        The start trim by node d.
    """

    aircraft: Any
    controller: Any
    starts: dict = field(default_factory=dict)


def design(m: Mission, aircraft=None, v=None) -> Design:
    """Build the family aircraft and design the mission's controller on its own linear models.

    Parameters
    ----------
    m : Mission
    aircraft : flightdyn.aircraft.Aircraft, optional
        The dive or turn family of the vehicle ``v`` by default.
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.

    Returns
    -------
    Design
        The controllers of :mod:`flightdyn.morphing.control`.
    """
    from . import control as C
    from .aircraft import build

    ac = aircraft if aircraft is not None else build(family=m.kind, v=v)
    h = m.start["altitude"]
    if m.kind == "dive":
        ctl = C.design_altitude(
            ac,
            m.nodes,
            altitude=h,
            altitude_command=m.altitude_command,
            thrust=m.thrust,
            nominal=m.nominal,
            swept=m.swept,
        )
    else:
        ctl = C.design_turn(ac, m.nodes, altitude=h, thrust=m.thrust, bank_of=m.bank_of)
    return Design(ac, ctl, {n.d: n.trim for n in ctl.nodes})


def _start_state(m: Mission, tr):
    """The trim state moved to the mission's start point and heading."""
    from ..frames import euler_to_quat, quat_to_euler

    x = np.array(tr.state, float)
    x[0], x[1], x[2] = m.start["north"], m.start["east"], -m.start["altitude"]
    if m.start["heading"]:
        phi, th, psi = quat_to_euler(x[9:13])
        x[9:13] = euler_to_quat(phi, th, float(psi) + m.start["heading"])
    return x


def fly(
    m: Mission,
    variant: str = "fast",
    *,
    inertia_rates: bool = True,
    model: str = "nonlinear",
    des: Design | None = None,
    output_rate: float = 100.0,
) -> MissionResult:
    """Fly one variant of a mission; the outcome from the path (cg) against the buildings.

    Parameters
    ----------
    m : Mission
    variant : str, optional
        ``'fast'``, ``'slow'``, ``'continuous'``, ``'swept'`` or ``'straight'`` (the mission's
        schedules).
    inertia_rates : bool, optional
        Keep the I_dot w term of the moment equation.
    model : {'nonlinear', 'lpv'}, optional
        The 6-DOF flight, or the thesis's linear-parameter-varying form
        (:mod:`flightdyn.morphing.lpv`).
    des : Design, optional
        A :func:`design` made already.
    output_rate : float, optional
        [Hz] of the recorded channels.

    Returns
    -------
    MissionResult

    Raises
    ------
    flightdyn.errors.InputError
        For another model, or a schedule that starts off the design's nodes.

    Examples
    --------
    >>> from flightdyn.morphing.mission import fly, load_mission
    >>> r = fly(load_mission("dive"), "fast")
    >>> r.outcome.outcome, round(r.outcome.miss_distance, 2)
    ('hit-window', 0.22)
    """
    import time
    from dataclasses import replace as dc_replace

    if model not in ("nonlinear", "lpv"):
        raise InputError(field="model", value=model, expected="nonlinear or lpv")
    des = des or design(m)
    times, vals = profile(m, variant)
    d0 = float(vals[0])
    start = des.starts.get(d0)
    if start is None:
        raise InputError(
            file=m.file,
            field=f"schedules.{variant}",
            value=f"{math.degrees(d0):g} deg",
            expected="a start configuration on one of the nodes",
        )
    ctl = dc_replace(des.controller, start=start)
    x0 = _start_state(m, start)
    sched = config_schedule(m, variant)
    t0 = time.perf_counter()
    if model == "nonlinear":
        from ..simulation import StopCriteria, simulate

        blocks = ctl.blocks() if hasattr(ctl, "blocks") else (ctl.block(),)
        res = simulate(
            des.aircraft,
            duration=m.duration,
            dt=m.step,
            x0=x0,
            controls=start.controls,
            config=sched,
            controllers=blocks,
            inertia_rates=inertia_rates,
            output_rate=output_rate,
            stop=StopCriteria(altitude_min=0.0),
        )
        wall = time.perf_counter() - t0
        h = res.history
        t = np.asarray(h.t)
        ch = {k: np.asarray(v) for k, v in h.channels.items()}
        units = dict(h.units)
        ch["d"] = np.interp(t, times, vals)
        units["d"] = "rad"
    else:
        from .lpv import fly_lpv

        t, ch, units = fly_lpv(
            des, ctl, m, x0, start, (times, vals), inertia_rates=inertia_rates, output_rate=output_rate
        )
        wall = time.perf_counter() - t0
    P = np.column_stack([ch["north"], ch["east"], ch["altitude"]])
    out = judge(t, P, m)
    if out.time is not None:  # the flight ends at the impact
        keep = t < out.time
        ch = {k: np.r_[v[keep], np.interp(out.time, t, v)] for k, v in ch.items()}
        t = np.r_[t[keep], out.time]
        P = np.column_stack([ch["north"], ch["east"], ch["altitude"]])
    return MissionResult(m, variant, model, inertia_rates, t, P, ch, units, out, (times, vals), ctl.to_dict(), wall)
