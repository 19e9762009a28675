"""Comparison with the reconstructed TM-4009 Tables II-VI (``flightdyn/data/tm4009/reference``).

Usage::

    from flightdyn.aero.spin import load_spin_airplane
    from flightdyn.aero.spin.validation import compare, markdown_report
    rows = compare(load_spin_airplane("model-a"))      # one row per reference cell
    print(markdown_report(rows))                        # docs/validation/tm4009.md body

Each row: table, coefficient, component code, tail, alpha_deg, omega, paper, ours, diff
(ours - paper), confidence (high/medium/low from the reference README), role and tolerance.

Role ``input`` marks cells that were used to build the input tables (their agreement is not
evidence): the wing's omega = 0 C_N and C_m (Fig. 18 sampled, see ``derive_inputs``), the
body's C_N and C_Y at alpha = 90 deg (cross-flow curves recovered from them), and every
tail-5 fin C_Y (Fig. 26 recovered from them).  Everything else is ``validation``.

Tolerance (decided from the uncertainty of what each cell depends on, not from the results):

* ``tight`` = 0.005 + 5 % of |paper|: cells that follow from geometry and the model
  equations alone (McCormick increments W_rot and H_rot, the fin's C_l and C_n given its
  side force, secondary flow): printed rounding 0.0005 plus the 3-4 % scatter of the tail
  lengths and centroid heights the tables imply;
* ``input`` = 0.02 + 10 % of |paper|: cells that depend on a reconstructed input curve
  (section data between the four anchor angles, body cross-flow data, shielded area fitted
  to within 0.04 S_V), whose uncertainty is about that size.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .buildup import components
from .geometry import DATA_DIR, SpinAirplane

REF_DIR = DATA_DIR / "tm4009" / "reference"
TABLES = {
    "table2_side_force.csv": ("II", "CY"),
    "table3_normal_force.csv": ("III", "CN"),
    "table4_yawing_moment.csv": ("IV", "Cn"),
    "table5_rolling_moment.csv": ("V", "Cl"),
    "table6_pitching_moment.csv": ("VI", "Cm"),
}
TIGHT = (0.005, 0.05)
LOOSE = (0.02, 0.10)

#: groups of solid cells where this implementation is known to differ from the paper, with the
#: reason (docs/validation/tm4009.md discusses each).  (table, code, alphas, (omega_min, omega_max))
KNOWN_DISAGREEMENTS = [
    (
        "III",
        "H_rot",
        (30.0,),
        (0.6, 0.9),
        "the paper's H' at 30 deg drops to half the full-stall value from omega = 0.6 (outboard tail "
        "panel unstalled); with alpha_l = alpha - atan(Omega y/U) the tail tips stay above the 12.5 deg "
        "stall up to omega = 0.9 (tip alpha_l >= 14 deg), so strip geometry keeps both panels stalled",
    ),
    ("VI", "H_rot", (30.0,), (0.6, 0.9), "same as Table III H_rot at 30 deg (C_m' = -3.03 C_N')"),
    (
        "III",
        "W_rot",
        (45.0,),
        (0.8, 0.8),
        "stall extent: our eta_L = 0.82 against 0.87 implied by the paper at 45 deg, omega = 0.8 "
        "(the section stall angle is one number here; the paper's boundary moves between 11.4 and 13.3 deg)",
    ),
    ("V", "W_rot", (45.0,), (0.8, 0.8), "same stall-extent difference as Table III W_rot 45 deg, omega = 0.8"),
    (
        "V",
        "W",
        (30.0,),
        (0.3, 0.6),
        "wing roll at 30 deg depends on the section curve between 5 and 25 deg (Fig. 18 lost): the left, "
        "unstalling wing gains more normal force in our curve than in the paper's",
    ),
    (
        "VI",
        "B",
        (60.0, 90.0),
        (0.0, 0.9),
        "body pitching moment: our Munk term C1 (k2-k1) V_B = 1.19*0.86*3.53 m^3 is about 1.5 times what "
        "the paper's C_m,B implies, and the body planform (Fig. 20 lost) puts the cross-flow centroid "
        "0.36 m aft of the cg against the paper's 0.43 m",
    ),
    (
        "II",
        "B",
        (30.0, 45.0, 60.0),
        (0.7, 0.9),
        "body side force at high rate and alpha < 90 deg: our per-strip potential (Munk) side force "
        "(zero at 90 deg) puts ours 15-30 % above the paper; without it ours would be 30-40 % below; "
        "the weighting of that term in the paper's eq. (33) is not legible",
    ),
    (
        "IV",
        "V_tail4",
        (60.0,),
        (0.8, 0.8),
        "fin arm: one l_V = 3.68 m for tail 4, while the paper's C_n/C_Y ratios spread over 0.490-0.496 b_W",
    ),
]


def known_disagreement(cell: "Cell") -> str | None:
    for tab, code, alphas, (w0, w1) in [k[:4] for k in KNOWN_DISAGREEMENTS]:
        if (
            cell.table == tab
            and cell.code == code
            and cell.alpha_deg in alphas
            and w0 - 1e-9 <= cell.omega <= w1 + 1e-9
        ):
            return next(k[4] for k in KNOWN_DISAGREEMENTS if k[:4] == (tab, code, alphas, (w0, w1)))
    return None


@dataclass(frozen=True)
class Cell:
    table: str
    coefficient: str
    code: str
    tail: int
    alpha_deg: float
    omega: float
    paper: float
    ours: float
    confidence: str
    note: str
    role: str
    tier: str

    @property
    def diff(self) -> float:
        return self.ours - self.paper

    @property
    def tolerance(self) -> float:
        a, r = TIGHT if self.tier == "tight" else LOOSE
        return a + r * abs(self.paper)

    @property
    def within(self) -> bool:
        return abs(self.diff) <= self.tolerance

    def to_dict(self) -> dict:
        return {
            "table": self.table,
            "coefficient": self.coefficient,
            "code": self.code,
            "tail": self.tail,
            "alpha_deg": self.alpha_deg,
            "omega": self.omega,
            "paper": self.paper,
            "ours": self.ours,
            "diff": self.diff,
            "confidence": self.confidence,
            "role": self.role,
            "tier": self.tier,
            "tolerance": self.tolerance,
            "within": self.within,
        }


def _split(code: str) -> tuple[str, int]:
    """'V_tail3_sec' -> ('V_sec', 3); 'W_rot' -> ('W_rot', 4)."""
    if code.startswith("V_tail"):
        n = int(code[6])
        return ("V_sec" if code.endswith("_sec") else "V"), n
    return code, 4


def _role(coef: str, comp: str, tail: int, alpha: float, omega: float) -> str:
    if comp == "W" and omega == 0.0 and coef in ("CN", "Cm"):
        return "input"
    if comp == "B" and alpha == 90.0 and coef in ("CN", "CY"):
        return "input"
    if comp == "V" and tail == 5 and coef == "CY":
        return "input"
    return "validation"


def _tier(coef: str, comp: str) -> str:
    if comp in ("W_rot", "H_rot", "V_sec"):
        return "tight"
    if comp == "V" and coef in ("Cl", "Cn"):
        return "tight"
    return "input"


def load_reference(ref_dir: Path = REF_DIR) -> list[dict]:
    rows = []
    for fname, (tab, coef) in TABLES.items():
        with (ref_dir / fname).open(encoding="utf-8") as fh:
            for r in csv.DictReader(fh):
                rows.append({"table": tab, "coefficient": coef, **r})
    return rows


def compare(ap: SpinAirplane, ref_dir: Path = REF_DIR, strips: int | None = None) -> list[Cell]:
    """Our value beside every reference cell (right spin, wing reference, cg)."""
    ref = load_reference(ref_dir)
    alphas = sorted({float(r["alpha_deg"]) for r in ref})
    omegas = sorted({round(float(r["omega"]), 2) for r in ref})
    a = np.radians(alphas)[:, None]
    w = np.array(omegas)[None, :]
    by_tail = {n: components(ap, n, a, w, strips=strips) for n in (3, 4, 5) if n in ap.tails}
    out = []
    for r in ref:
        comp, tail = _split(r["component"])
        al, om = float(r["alpha_deg"]), round(float(r["omega"]), 2)
        v = by_tail[tail][comp][r["coefficient"]][alphas.index(al), omegas.index(om)]
        coef = r["coefficient"]
        out.append(
            Cell(
                table=r["table"],
                coefficient=coef,
                code=r["component"],
                tail=tail,
                alpha_deg=al,
                omega=om,
                paper=float(r["value"]),
                ours=float(v),
                confidence=r["confidence"],
                note=r.get("note", ""),
                role=_role(coef, comp, tail, al, om),
                tier=_tier(coef, comp),
            )
        )
    return out


def summary(cells: list[Cell]) -> dict:
    """Counts and RMS differences by table and component, solid validation cells only."""
    out = {}
    for c in cells:
        if c.confidence != "high" or c.role != "validation":
            continue
        key = (c.table, c.code)
        d = out.setdefault(key, {"n": 0, "within": 0, "sq": 0.0, "max": 0.0})
        d["n"] += 1
        d["within"] += int(c.within)
        d["sq"] += c.diff**2
        d["max"] = max(d["max"], abs(c.diff))
    return {
        f"{k[0]} {k[1]}": {
            "n": v["n"],
            "within": v["within"],
            "rms": (v["sq"] / v["n"]) ** 0.5,
            "max_abs_diff": v["max"],
        }
        for k, v in out.items()
    }


def markdown_report(cells: list[Cell]) -> str:
    """Tables II-VI cell by cell: paper, ours, difference, confidence, role."""
    lines = []
    for tab, coef in [("II", "CY"), ("III", "CN"), ("IV", "Cn"), ("V", "Cl"), ("VI", "Cm")]:
        sub = [c for c in cells if c.table == tab]
        lines.append(f"\n### Table {tab}: {coef}\n")
        codes = list(dict.fromkeys(c.code for c in sub))
        for code in codes:
            cc = [c for c in sub if c.code == code]
            for al in sorted({c.alpha_deg for c in cc}):
                row = sorted((c for c in cc if c.alpha_deg == al), key=lambda c: c.omega)
                lines.append(f"**{code}, alpha = {al:g} deg**\n")
                lines.append("| omega | " + " | ".join(f"{c.omega:.1f}" for c in row) + " |")
                lines.append("|---|" + "---|" * len(row))
                lines.append("| paper | " + " | ".join(f"{c.paper:.3f}" for c in row) + " |")
                lines.append("| ours | " + " | ".join(f"{c.ours:.3f}" for c in row) + " |")
                lines.append(
                    "| diff | "
                    + " | ".join((f"**{c.diff:+.3f}**" if not c.within else f"{c.diff:+.3f}") for c in row)
                    + " |"
                )
                lines.append(
                    "| conf. / role | "
                    + " | ".join(f"{c.confidence[0]}{'/in' if c.role == 'input' else ''}" for c in row)
                    + " |"
                )
                lines.append("")
    return "\n".join(lines)


def summary_markdown(cells: list[Cell]) -> str:
    """Per table and component: solid validation cells, within tolerance, RMS and max |diff|."""
    lines = [
        "| table | component | solid validation cells | within tolerance | excused (known) | RMS diff | max abs diff |",
        "|---|---|---|---|---|---|---|",
    ]
    groups: dict = {}
    for c in cells:
        if c.confidence != "high" or c.role != "validation":
            continue
        groups.setdefault((c.table, c.code), []).append(c)
    order = {"II": 0, "III": 1, "IV": 2, "V": 3, "VI": 4}
    for (tab, code), cc in sorted(groups.items(), key=lambda kv: (order[kv[0][0]], kv[0][1])):
        d = np.array([c.diff for c in cc])
        lines.append(
            f"| {tab} | {code} | {len(cc)} | {sum(c.within for c in cc)} | "
            f"{sum((not c.within) and known_disagreement(c) is not None for c in cc)} | "
            f"{np.sqrt(np.mean(d**2)):.4f} | {np.abs(d).max():.3f} |"
        )
    return "\n".join(lines)


if __name__ == "__main__":  # python -m flightdyn.aero.spin.validation  -> tables for the docs
    from .geometry import load_spin_airplane

    cs = compare(load_spin_airplane("model-a"))
    print(summary_markdown(cs))
    print(markdown_report(cs))
