"""Spin geometry of an airplane (TM-4009 component model), read from the aircraft YAML.

Usage::

    from flightdyn.aero.spin.geometry import load_spin_airplane
    ap = load_spin_airplane("model-a")          # bundled example or a path
    ap.wing.span, ap.tails[4].l_V, ap.body.x     # SI, body axes from the cg

Where it lives in the file: ``aerodynamics.spin_geometry`` (so the same file also flies in
the 6-DOF engine with ``aerodynamics.model: rotary``)::

    spin_geometry:
      wing:   {span: 7.46 m, root_chord: 1.22 m, tip_chord: 1.22 m, x_le: 0.311 m,
               section: tm4009/wing_section.csv, strips: 25}
      body:   {table: tm4009/body_geometry.csv, x_cg: 1.91 m, C1: 1.19, k2_minus_k1: 0.86,
               eta: 1.0, crossflow: tm4009/body_crossflow.csv, side_force_symmetry: odd,
               strips: 25}
      horizontal_tail: {span: 2.34 m, root_chord: 1.10 m, tip_chord: 0.51 m,
               body_half_width: 0.17 m, l_H: 3.48 m, z: -0.05 m, section: ..., strips: 25}
      vertical_tail:   {span: 1.25 m, root_chord: 1.10 m, tip_chord: 0.51 m,
               le_sweep: 35 deg, side_force: tm4009/fin_side_force.csv}
      wake:   {major_axis: 3.8, center_offset: 0.5, width: 1.04, alpha_full_model: 40 deg}
      tails:
        3: {l_V: 3.48 m, htail_dx: ..., htail_dz: ..., shielding: true}
        5: {l_V: 3.36 m, shielding: false, htail_z: -1.30 m}

Axes: x forward, y right, z down, origin at the centre of gravity; lengths in metres.
Relative data paths resolve against the YAML file's folder, then against the package data
folder ``flightdyn/data`` (so ``tm4009/wing_section.csv`` names the bundled table).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ...errors import InputError
from ...units import to_si
from ..sections import SectionPolar

DATA_DIR = Path(__file__).resolve().parents[2] / "data"


@dataclass(frozen=True)
class Surface:
    """A trapezoidal lifting surface split at the plane of symmetry (wing or horizontal tail).

    ``x_ref`` is the body-axis x of the leading edge at the root (wing) or of the quarter
    chord of the mean aerodynamic chord (horizontal tail, = -l_H); the leading edge is
    taken straight across the span (unswept quarter-chord for the tail).
    """

    span: float
    root_chord: float
    tip_chord: float
    x_le_root: float  # x of the root leading edge
    section: SectionPolar
    strips: int = 25
    inner: float = 0.0  # half-width of the part not carrying section loads
    z: float = 0.0

    @property
    def semispan(self) -> float:
        return 0.5 * self.span

    def chord(self, y):
        """Local chord at |y| (linear taper)."""
        u = np.abs(y) / self.semispan
        return self.root_chord + (self.tip_chord - self.root_chord) * u

    @property
    def area(self) -> float:
        return 0.5 * (self.root_chord + self.tip_chord) * self.span

    @property
    def exposed_area(self) -> float:
        yi = self.inner
        return self.area - 2 * yi * 0.5 * (self.root_chord + self.chord(yi))

    @property
    def mac(self) -> float:
        lam = self.tip_chord / self.root_chord
        return 2.0 / 3.0 * self.root_chord * (1 + lam + lam**2) / (1 + lam)

    def x_le(self, y):
        """Leading-edge x at |y|: straight LE for the wing; unswept quarter chord for a tail."""
        return self.x_le_root - 0.25 * (self.root_chord - self.chord(y)) * self.unswept_quarter_chord

    unswept_quarter_chord: float = 0.0  # 1: tails (quarter-chord line straight), 0: wing (LE straight)


@dataclass(frozen=True)
class Body:
    """Fuselage: stations x (body axes from the cg), area S_B(x), width b_h(x)."""

    x: np.ndarray
    area: np.ndarray
    width: np.ndarray
    C1: float
    k2_minus_k1: float
    eta: float
    crossflow_phi_deg: np.ndarray
    cx: np.ndarray
    cy_rotary: np.ndarray
    cy_static: np.ndarray
    side_force_symmetry: str = "odd"
    strips: int = 25
    static_switch_alpha_deg: float = 70.0

    @property
    def length(self) -> float:
        return float(self.x.max() - self.x.min())

    @property
    def volume(self) -> float:
        return float(np.trapezoid(self.area, self.x))

    @property
    def l1(self) -> float:
        """cg to nose [m] (TM-4009 l_1)."""
        return float(self.x.max())

    @property
    def l2(self) -> float:
        """cg to tail end [m] (TM-4009 l_2)."""
        return float(-self.x.min())


@dataclass(frozen=True)
class Fin:
    span: float
    root_chord: float
    tip_chord: float
    le_sweep: float
    beta_deg: np.ndarray
    cy_star: np.ndarray  # side-force coefficient of the unshielded fin, on S_V, >= 0 for beta > 0

    @property
    def area(self) -> float:
        return 0.5 * (self.root_chord + self.tip_chord) * self.span


@dataclass(frozen=True)
class Wake:
    """Flat-plate recirculation ellipse, in chords of the plate times sin(alpha) (eqs. 49-51)."""

    major_axis: float = 3.8
    center_offset: float = 0.5
    width: float = 1.04
    alpha_full_model_deg: float = 40.0


@dataclass(frozen=True)
class TailConfig:
    """One tail arrangement: fin arm, horizontal-tail position relative to the fin."""

    number: int
    l_V: float
    shielding: bool
    htail_dx: float = 0.0  # HT mid-chord x minus fin-root quarter-chord x [m] (+ forward)
    htail_dz: float = 0.0  # HT height above the fin root [m] (+ up)
    htail_z: float = 0.0  # HT chord plane z in body axes [m] (for the wing-wake test)
    secondary_K: float = 11.0 / 18.0


@dataclass(frozen=True)
class SpinAirplane:
    name: str
    S: float
    b: float
    c: float
    wing: Surface
    htail: Surface
    body: Body
    fin: Fin
    wake: Wake
    tails: dict[int, TailConfig]
    wing_z: float = 0.3
    file: str = ""
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    def tail(self, n: int) -> TailConfig:
        if n not in self.tails:
            raise InputError(
                file=self.file,
                field="aerodynamics.spin_geometry.tails",
                value=n,
                expected=f"one of the tails defined there: {sorted(self.tails)}",
            )
        return self.tails[n]


# ---------------------------------------------------------------------------------------
def _get(d: dict, key: str, where: str, file: str, default: Any = ...):
    if not isinstance(d, dict):
        raise InputError(file=file, field=where, value=d, expected="a mapping")
    if key not in d:
        if default is ...:
            raise InputError(file=file, field=f"{where}.{key}", value=None, expected="a value (missing)")
        return default
    return d[key]


def _len(d, key, where, file, default=...):
    v = _get(d, key, where, file, default)
    return to_si(v, "length", field=f"{where}.{key}", file=file)


def _num(d, key, where, file, default=...):
    v = _get(d, key, where, file, default)
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise InputError(file=file, field=f"{where}.{key}", value=v, expected="a number") from None
    if not np.isfinite(f):
        raise InputError(file=file, field=f"{where}.{key}", value=v, expected="a finite number")
    return f


def _positive(v, field, file):
    if not v > 0:
        raise InputError(file=file, field=field, value=v, expected="a positive value")
    return v


def resolve_data(value: Any, field: str, file: str, base: Path) -> Path:
    if not isinstance(value, str) or not value:
        raise InputError(file=file, field=field, value=value, expected="a CSV file path")
    p = Path(value)
    for cand in [p] if p.is_absolute() else [base / p, DATA_DIR / p]:
        if cand.exists():
            return cand
    raise InputError(
        file=file, field=field, value=value, expected=f"an existing file (looked in {base} and {DATA_DIR})"
    )


def read_table(path: Path, columns: tuple[str, ...]) -> dict[str, np.ndarray]:
    """Numeric CSV with a header; ``#`` lines are provenance comments."""
    with path.open(encoding="utf-8") as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    reader = csv.DictReader(lines)
    miss = [c for c in columns if c not in (reader.fieldnames or [])]
    if miss:
        raise InputError(
            file=str(path), field="header", value=reader.fieldnames, expected=f"columns {', '.join(columns)}"
        )
    out: dict[str, list] = {c: [] for c in columns}
    for i, r in enumerate(reader, start=2):
        for c in columns:
            try:
                out[c].append(float(r[c]))
            except (TypeError, ValueError):
                raise InputError(file=str(path), field=f"row {i}.{c}", value=r[c], expected="a number") from None
    return {c: np.array(v) for c, v in out.items()}


def _surface(d, where, file, base, *, is_tail: bool, x_ref: float | None = None) -> Surface:
    span = _positive(_len(d, "span", where, file), f"{where}.span", file)
    cr = _positive(_len(d, "root_chord", where, file), f"{where}.root_chord", file)
    ct = _positive(_len(d, "tip_chord", where, file), f"{where}.tip_chord", file)
    sec = SectionPolar.from_csv(resolve_data(_get(d, "section", where, file), f"{where}.section", file, base))
    strips = int(_num(d, "strips", where, file, 25))
    if strips < 2:
        raise InputError(file=file, field=f"{where}.strips", value=strips, expected="at least 2 strips")
    inner = to_si(_get(d, "body_half_width", where, file, 0.0), "length", field=f"{where}.body_half_width", file=file)
    z = to_si(_get(d, "z", where, file, 0.0), "length", field=f"{where}.z", file=file)
    if is_tail:
        lH = _positive(_len(d, "l_H", where, file), f"{where}.l_H", file)
        lam = ct / cr
        mac = 2.0 / 3.0 * cr * (1 + lam + lam**2) / (1 + lam)
        # unswept quarter chord: x_qc = -l_H everywhere, LE at x_qc + c/4
        _ = mac
        return Surface(span, cr, ct, -lH + 0.25 * cr, sec, strips, inner, z, 1.0)
    xle = to_si(_get(d, "x_le", where, file), "length", field=f"{where}.x_le", file=file)
    return Surface(span, cr, ct, xle, sec, strips, inner, z)


def spin_airplane_from_dict(
    data: dict, *, file: str, base: Path, name: str = "", reference: tuple[float, float, float] | None = None
) -> SpinAirplane:
    """Build from the ``aerodynamics.spin_geometry`` mapping (see module docstring)."""
    W = "aerodynamics.spin_geometry"
    wing = _surface(_get(data, "wing", W, file), f"{W}.wing", file, base, is_tail=False)
    htail = _surface(_get(data, "horizontal_tail", W, file), f"{W}.horizontal_tail", file, base, is_tail=True)
    bd = _get(data, "body", W, file)
    bw = f"{W}.body"
    tab = read_table(
        resolve_data(_get(bd, "table", bw, file), f"{bw}.table", file, base), ("x_from_nose", "area", "width")
    )
    xcg = to_si(_get(bd, "x_cg", bw, file), "length", field=f"{bw}.x_cg", file=file)
    xn = tab["x_from_nose"]
    if np.any(np.diff(xn) <= 0):
        raise InputError(
            file=file, field=f"{bw}.table.x_from_nose", value=xn[:5].tolist(), expected="increasing stations"
        )
    if not (xn[0] < xcg < xn[-1]):
        raise InputError(
            file=file, field=f"{bw}.x_cg", value=xcg, expected=f"a point on the body ({xn[0]} ... {xn[-1]} m)"
        )
    cf = read_table(
        resolve_data(_get(bd, "crossflow", bw, file), f"{bw}.crossflow", file, base),
        ("phi_deg", "cx", "cy_body", "cy_square"),
    )
    sym = _get(bd, "side_force_symmetry", bw, file, "odd")
    if sym not in ("odd", "tm4009"):
        raise InputError(
            file=file,
            field=f"{bw}.side_force_symmetry",
            value=sym,
            expected="'odd' (fore and aft body strips mirror) or 'tm4009' (as the paper's tables imply)",
        )
    body = Body(
        x=(xcg - xn)[::-1].copy(),
        area=tab["area"][::-1].copy(),
        width=tab["width"][::-1].copy(),
        C1=_num(bd, "C1", bw, file),
        k2_minus_k1=_num(bd, "k2_minus_k1", bw, file),
        eta=_num(bd, "eta", bw, file, 1.0),
        crossflow_phi_deg=cf["phi_deg"],
        cx=cf["cx"],
        cy_rotary=cf["cy_body"],
        cy_static=cf["cy_square"],
        side_force_symmetry=sym,
        strips=int(_num(bd, "strips", bw, file, 25)),
        static_switch_alpha_deg=_num(bd, "static_switch_alpha_deg", bw, file, 70.0),
    )
    fd = _get(data, "vertical_tail", W, file)
    fw = f"{W}.vertical_tail"
    sf = read_table(
        resolve_data(_get(fd, "side_force", fw, file), f"{fw}.side_force", file, base), ("beta_deg", "cy_star")
    )
    fin = Fin(
        span=_positive(_len(fd, "span", fw, file), f"{fw}.span", file),
        root_chord=_positive(_len(fd, "root_chord", fw, file), f"{fw}.root_chord", file),
        tip_chord=_positive(_len(fd, "tip_chord", fw, file), f"{fw}.tip_chord", file),
        le_sweep=to_si(_get(fd, "le_sweep", fw, file, "0 deg"), "angle", field=f"{fw}.le_sweep", file=file),
        beta_deg=sf["beta_deg"],
        cy_star=sf["cy_star"],
    )
    wk = _get(data, "wake", W, file, {})
    wake = Wake(
        major_axis=_num(wk, "major_axis", f"{W}.wake", file, 3.8),
        center_offset=_num(wk, "center_offset", f"{W}.wake", file, 0.5),
        width=_num(wk, "width", f"{W}.wake", file, 1.04),
        alpha_full_model_deg=np.degrees(
            to_si(wk.get("alpha_full_model", "40 deg"), "angle", field=f"{W}.wake.alpha_full_model", file=file)
        ),
    )
    tails = {}
    for k, td in (_get(data, "tails", W, file) or {}).items():
        tw = f"{W}.tails.{k}"
        try:
            n = int(k)
        except (TypeError, ValueError):
            raise InputError(file=file, field=tw, value=k, expected="a tail number such as 3") from None
        tails[n] = TailConfig(
            number=n,
            l_V=_positive(_len(td, "l_V", tw, file), f"{tw}.l_V", file),
            shielding=bool(_get(td, "shielding", tw, file, True)),
            htail_dx=to_si(_get(td, "htail_dx", tw, file, 0.0), "length", field=f"{tw}.htail_dx", file=file),
            htail_dz=to_si(_get(td, "htail_dz", tw, file, 0.0), "length", field=f"{tw}.htail_dz", file=file),
            htail_z=to_si(_get(td, "htail_z", tw, file, 0.0), "length", field=f"{tw}.htail_z", file=file),
            secondary_K=_num(td, "secondary_K", tw, file, 11.0 / 18.0),
        )
    if not tails:
        raise InputError(file=file, field=f"{W}.tails", value=None, expected="at least one tail")
    S, b, c = reference if reference else (wing.area, wing.span, wing.mac)
    return SpinAirplane(
        name=name,
        S=S,
        b=b,
        c=c,
        wing=wing,
        htail=htail,
        body=body,
        fin=fin,
        wake=wake,
        tails=tails,
        wing_z=to_si(_get(data, "wing_z", W, file, "0.3 m"), "length", field=f"{W}.wing_z", file=file),
        file=file,
        raw=data,
    )


def load_spin_airplane(name_or_path: str | Path) -> SpinAirplane:
    """Read ``aerodynamics.spin_geometry`` (and ``reference``) of an aircraft YAML file."""
    from ...examples import resolve
    from ...io.strict_yaml import load_yaml

    path = resolve(name_or_path, kind="aircraft file")
    file = str(path)
    try:
        raw = load_yaml(path.read_text(encoding="utf-8"), file)  # duplicate keys refused
    except yaml.YAMLError as exc:
        raise InputError(file=file, field="(file)", value=str(exc).splitlines()[0], expected="valid YAML") from None
    aero = _get(raw, "aerodynamics", "(top level)", file)
    if not isinstance(aero, dict) or "spin_geometry" not in aero:
        from ...examples import list_examples

        have = [
            n
            for n, (p, _) in list_examples().items()
            if p.suffix in (".yaml", ".yml") and "spin_geometry:" in p.read_text(encoding="utf-8")
        ]
        who = raw["name"] if isinstance(raw.get("name"), str) else "this aircraft"
        raise InputError(
            f"{file}: {who} has no spin geometry: no 'aerodynamics.spin_geometry' (the TM-4009 "
            f"component model: wing, body, horizontal_tail, vertical_tail, tails), so there are no "
            f"spin aerodynamics to compute; bundled aircraft with one: {', '.join(have) or 'none'} "
            f"(docs/spin.md)",
            file=file,
            field="aerodynamics.spin_geometry",
            value=None,
            expected="the TM-4009 spin geometry",
        )
    sg = aero["spin_geometry"]
    ref = _get(raw, "reference", "(top level)", file)
    refv = (
        to_si(_get(ref, "area", "reference", file), "area", field="reference.area", file=file),
        to_si(_get(ref, "span", "reference", file), "length", field="reference.span", file=file),
        to_si(_get(ref, "chord", "reference", file), "length", field="reference.chord", file=file),
    )
    return spin_airplane_from_dict(
        sg, file=file, base=path.parent, name=str(raw.get("name", path.stem)), reference=refv
    )
