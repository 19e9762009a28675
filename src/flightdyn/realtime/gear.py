"""Landing gear of a flight that starts on a runway: contact points, their springs, dampers,
friction, brakes and nose-wheel steering, read from a gear file or estimated for a tricycle
airplane (the compiled kernel is :mod:`flightdyn.engine.ground`).

A gear file (YAML, units allowed)::

    contacts:
      - name: nose
        position: [1.8 m, 0 m, 1.3 m]      # body axes from the aircraft's origin, z down
        stiffness: 20000 N/m
        damping: 2000 N*s/m
        steerable: true
      - {name: left main, position: [-0.3 m, -1.3 m, 1.3 m], stiffness: 60000 N/m, damping: 6000 N*s/m, brake: left}
      - {name: right main, position: [-0.3 m, 1.3 m, 1.3 m], stiffness: 60000 N/m, damping: 6000 N*s/m, brake: right}
      - {name: tail, position: [-4.3 m, 0 m, 0.5 m], kind: structure}
    max_steer: 20 deg

Friction coefficients (``rolling``, ``side``, ``braking``) default to a tyre on dry
concrete: rolling 0.02, side 0.8, braking 0.5 (Raymer, *Aircraft Design: A Conceptual
Approach*, 5th ed., Table 17.1, mu 0.02-0.03 rolling, 0.3-0.5 braking).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..engine import ground as G
from ..errors import InputError

G0 = 9.80665
#: the estimate's static deflection of a wheel under its share of the weight [m]
STATIC_DEFLECTION = 0.10
#: the estimate's damping ratio of each wheel on its share of the mass
DAMPING_RATIO = 0.5
#: friction of a tyre on dry concrete (Raymer, Table 17.1): rolling, side, braking
MU_ROLL, MU_SIDE, MU_BRAKE = 0.02, 0.8, 0.5
#: the travel of a gear leg beyond which it collapses [m] (the estimate: 3 static deflections)
MAX_COMPRESSION = 0.3


@dataclass(frozen=True)
class Contact:
    """One contact point: position [m, body axes from the aircraft's origin], stiffness [N/m],
    damping [N s/m], friction coefficients, steering, brake group and kind."""

    name: str
    position: tuple[float, float, float]
    stiffness: float
    damping: float
    rolling: float = MU_ROLL
    side: float = MU_SIDE
    braking: float = MU_BRAKE
    steerable: bool = False
    brake: str = "none"  # none, left, right, both
    kind: str = "wheel"  # wheel or structure
    max_compression: float = MAX_COMPRESSION


@dataclass(frozen=True)
class Gear:
    """The contact points and the steering range of an aircraft on the ground."""

    contacts: tuple[Contact, ...]
    max_steer: float = math.radians(20.0)
    source: str = "estimate"
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def wheels(self) -> tuple[Contact, ...]:
        return tuple(c for c in self.contacts if c.kind == "wheel")

    def pack(self) -> np.ndarray:
        """The kernel's contact rows (layout of :mod:`flightdyn.engine.ground`)."""
        rows = []
        for c in self.contacts:
            row = np.zeros(G.NGP)
            row[G.GP_POS : G.GP_POS + 3] = c.position
            row[G.GP_K], row[G.GP_C] = c.stiffness, c.damping
            row[G.GP_MU_ROLL], row[G.GP_MU_SIDE], row[G.GP_MU_BRAKE] = c.rolling, c.side, c.braking
            row[G.GP_STEER] = float(c.steerable)
            row[G.GP_BRAKE] = {"none": 0, "left": 1, "right": 2, "both": 3}[c.brake]
            row[G.GP_KIND] = G.WHEEL if c.kind == "wheel" else G.STRUCTURE
            row[G.GP_MAX] = c.max_compression
            rows.append(row)
        return np.ascontiguousarray(np.array(rows, dtype=float).reshape(len(rows), G.NGP))

    def height(self, cg) -> float:
        """Height of the cg above the ground when every wheel just touches, level [m]."""
        return max(c.position[2] for c in self.wheels) - float(cg[2])


def estimate_gear(aircraft) -> Gear:
    """A tricycle gear for an aircraft that has none given (an estimate, said so in ``notes``):
    mains 0.15 chord behind the cg at 0.13 span either side, the steerable nose wheel 1.2
    chords ahead (it carries about 11 % of the weight), wheels 0.7 chord below the cg; every
    wheel's spring is that of a main leg, which deflects 0.1 m under its share of the weight,
    damped at 0.5 of critical; the wing
    tips and the tail (2.5 chords behind the cg) are structure."""
    ms = aircraft.mass.state(0.0)
    m, cg = float(ms.mass), np.asarray(ms.cg, float)
    b, c = aircraft.reference.span, aircraft.reference.chord
    xm, xn, ym, z = cg[0] - 0.15 * c, cg[0] + 1.2 * c, 0.13 * b, cg[2] + 0.7 * c
    share_n = (cg[0] - xm) / (xn - xm)
    share_m = 0.5 * (1.0 - share_n)

    def spring(share):
        k = share * m * G0 / STATIC_DEFLECTION
        return k, 2.0 * DAMPING_RATIO * math.sqrt(k * share * m)

    km, cm = spring(share_m)
    kn, cn = km, cm  # an oleo as stiff as a main leg: the nose is not pressed flat in a push-over
    ks, cs = 5.0 * km, 2.0 * cm
    contacts = (
        Contact("nose", (xn, 0.0, z), kn, cn, steerable=True, braking=0.0),
        Contact("left main", (xm, -ym, z), km, cm, brake="left"),
        Contact("right main", (xm, ym, z), km, cm, brake="right"),
        Contact("tail", (cg[0] - 2.5 * c, 0.0, cg[2] + 0.3 * c), ks, cs, kind="structure"),
        Contact("left wing tip", (cg[0], -0.5 * b, cg[2] + 0.3 * c), ks, cs, kind="structure"),
        Contact("right wing tip", (cg[0], 0.5 * b, cg[2] + 0.3 * c), ks, cs, kind="structure"),
    )
    return Gear(
        contacts,
        source="estimate",
        notes=(
            f"landing gear estimated for a tricycle airplane (no --gear file): wheelbase "
            f"{xn - xm:.2f} m, track {2 * ym:.2f} m, cg {z - cg[2]:.2f} m above the ground",
        ),
    )


def _si(value, unit: str, file: str, fld: str) -> float:
    """A number (SI) or a text with a unit ('60000 N/m', '340 lbf/in') in ``unit``."""
    from ..units import ureg

    try:
        v = (
            float(value)
            if isinstance(value, (int, float)) and not isinstance(value, bool)
            else float(ureg.Quantity(str(value).replace("^", "**")).to(unit).magnitude)
        )
    except Exception:
        raise InputError(
            file=file, field=fld, value=value, expected=f"a value in {unit} or with a unit of that dimension"
        ) from None
    if not math.isfinite(v):
        raise InputError(file=file, field=fld, value=value, expected="a finite value")
    return v


def load_gear(path: str | Path) -> Gear:
    """A gear file (module docstring) as a :class:`Gear`; errors name the file and field."""
    from ..io.strict_yaml import load_yaml
    from ..units import to_si

    p = Path(path)
    if not p.is_file():
        raise InputError(file=str(p), field="--gear", value=str(p), expected="an existing gear file (YAML)")
    data = load_yaml(p.read_text(encoding="utf-8"), str(p))
    f = str(p)
    if not isinstance(data, dict) or not isinstance(data.get("contacts"), list) or not data["contacts"]:
        raise InputError(
            file=f,
            field="contacts",
            value=None if not isinstance(data, dict) else data.get("contacts"),
            expected="a list of contact points (name, position, stiffness, damping, ...)",
        )
    unknown = set(data) - {"contacts", "max_steer", "description"}
    if unknown:
        raise InputError(f"{f}: field '{sorted(unknown)[0]}' is not a known key (contacts, max_steer, description)")
    keys = {
        "name",
        "position",
        "stiffness",
        "damping",
        "rolling",
        "side",
        "braking",
        "steerable",
        "brake",
        "kind",
        "max_compression",
    }
    out = []
    for i, c in enumerate(data["contacts"]):
        fld = f"contacts[{i}]"
        if not isinstance(c, dict):
            raise InputError(file=f, field=fld, value=c, expected="a mapping")
        bad = set(c) - keys
        if bad:
            raise InputError(f"{f}: field '{fld}.{sorted(bad)[0]}' is not a known key ({', '.join(sorted(keys))})")
        pos = c.get("position")
        if not isinstance(pos, list) or len(pos) != 3:
            raise InputError(file=f, field=f"{fld}.position", value=pos, expected="[x, y, z] (body axes, z down)")
        xyz = tuple(to_si(v, "length", field=f"{fld}.position", file=f) for v in pos)
        kind = c.get("kind", "wheel")
        if kind not in ("wheel", "structure"):
            raise InputError(file=f, field=f"{fld}.kind", value=kind, expected="wheel or structure")
        k = _si(c["stiffness"], "N/m", f, f"{fld}.stiffness") if "stiffness" in c else None
        if k is None or not k > 0:
            raise InputError(
                file=f, field=f"{fld}.stiffness", value=c.get("stiffness"), expected="a positive stiffness (N/m)"
            )
        damp = _si(c["damping"], "N*s/m", f, f"{fld}.damping") if "damping" in c else 0.0
        if damp < 0:
            raise InputError(file=f, field=f"{fld}.damping", value=c.get("damping"), expected="a damping >= 0 (N*s/m)")
        brake = c.get("brake", "none")
        if brake not in ("none", "left", "right", "both"):
            raise InputError(file=f, field=f"{fld}.brake", value=brake, expected="none, left, right or both")
        mu = {}
        for name, dflt in (("rolling", MU_ROLL), ("side", MU_SIDE), ("braking", MU_BRAKE)):
            v = float(c.get(name, dflt))
            if not (0.0 <= v <= 2.0):
                raise InputError(file=f, field=f"{fld}.{name}", value=v, expected="a friction coefficient in [0, 2]")
            mu[name] = v
        mc = to_si(c.get("max_compression", MAX_COMPRESSION), "length", field=f"{fld}.max_compression", file=f)
        out.append(
            Contact(
                str(c.get("name", f"contact {i}")),
                xyz,
                k,
                damp,
                steerable=bool(c.get("steerable", False)),
                brake=brake,
                kind=kind,
                max_compression=mc,
                **mu,
            )
        )
    steer = to_si(data.get("max_steer", "20 deg"), "angle", field="max_steer", file=f)
    if not any(c.kind == "wheel" for c in out):
        raise InputError(file=f, field="contacts", value=len(out), expected="at least one wheel (kind: wheel)")
    return Gear(tuple(out), max_steer=steer, source=f)
