"""Component build-ups of TM-4009 (eqs. 73-80) and the Tables II-VI layout.

Usage::

    from flightdyn.aero.spin import load_spin_airplane, spin_tables
    ap = load_spin_airplane("model-a")
    t = spin_tables(ap, tail=4)                         # alpha 30/45/60/90, omega 0...0.9
    t.components["W_rot"]["CN"]                          # array [alpha, omega]
    t.configurations["BWHV"]["Cn"]
    t.to_dict()                                          # the `flightdyn spin --json` layout
    t.to_csv_rows()                                      # long format like the reference tables

Component codes (those of the bundled TM-4009 reconstruction, ``data/tm4009/reference/README.md``): B body, W wing strip theory,
W_rot McCormick increment, H horizontal tail, H_rot its rotational-flow increment, V fin
(direct method, unshielded area), V_sec secondary-flow increment.  Build-ups (eqs. 73-80):

    B = B                      BW = B + W + W'            BH = B + H + H'
    BV = B + V + V'            BWH = B + W + W' + H + H'  BWV = B + W + W' + V + V'
    BHV = B + H + H' + V + V'  BWHV = B + W + W' + H + H' + V + V'

(the prime is the rotational or secondary flow increment; mutual interference other than
the tail shielding is ignored, as in the paper).  All coefficients: right spin for omega > 0,
body axes about the cg, wing reference (S_W, b_W for forces/C_l/C_n, c_W for C_m); CN = -CZ,
CA = -CX.  Left spins: pass omega < 0; the physics is written for a signed Omega, so a left
spin mirrors a right spin (CY, Cl, Cn change sign, CN, CA, Cm do not).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import body, htail, rotational_flow, vtail, wing
from .geometry import SpinAirplane

COEFFS = ("CY", "CN", "Cn", "Cl", "Cm")
ALL_COEFFS = ("CA", "CY", "CN", "Cl", "Cm", "Cn")
COMPONENTS = ("B", "W", "W_rot", "H", "H_rot", "V", "V_sec")
CONFIGURATIONS = {
    "B": ("B",),
    "BW": ("B", "W", "W_rot"),
    "BH": ("B", "H", "H_rot"),
    "BV": ("B", "V", "V_sec"),
    "BWH": ("B", "W", "W_rot", "H", "H_rot"),
    "BWV": ("B", "W", "W_rot", "V", "V_sec"),
    "BHV": ("B", "H", "H_rot", "V", "V_sec"),
    "BWHV": ("B", "W", "W_rot", "H", "H_rot", "V", "V_sec"),
}
TABLE_ALPHA_DEG = (30.0, 45.0, 60.0, 90.0)
TABLE_OMEGA = tuple(round(0.1 * i, 1) for i in range(10))


def components(ap: SpinAirplane, tail: int, alpha, omega, strips: int | None = None) -> dict[str, dict]:
    """Every component's coefficients at broadcast(alpha [rad], omega); see module doc."""
    tc = ap.tail(tail)
    alpha, omega = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(omega, float))
    out = {
        "B": body.strip_coefficients(ap, alpha, omega, strips=strips),
        "W": wing.strip_coefficients(ap.wing, ap, alpha, omega, strips=strips),
        "W_rot": rotational_flow.wing_increment(ap, alpha, omega),
        "H": htail.strip_coefficients(ap, tc, alpha, omega, strips=strips),
        "H_rot": htail.rotational_increment(ap, tc, alpha, omega),
    }
    out.update(vtail.fin_coefficients(ap, tc, alpha, omega))
    return out


def configuration(comps: dict[str, dict], code: str) -> dict[str, np.ndarray]:
    """Sum the components of build-up ``code`` (eqs. 73-80)."""
    if code not in CONFIGURATIONS:
        from ...errors import InputError

        raise InputError(file="argument", field="config", value=code, expected=f"one of {', '.join(CONFIGURATIONS)}")
    parts = CONFIGURATIONS[code]
    return {c: sum(comps[p][c] for p in parts) for c in ALL_COEFFS}


@dataclass(frozen=True)
class SpinTables:
    """Component and configuration coefficients on an (alpha, omega) grid for one tail."""

    tail: int
    alpha_deg: np.ndarray
    omega: np.ndarray
    components: dict[str, dict[str, np.ndarray]]
    configurations: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)

    def to_dict(self) -> dict:
        """The ``flightdyn spin --json`` layout: arrays indexed [alpha][omega]."""
        return {
            "tail": int(self.tail),
            "alpha_deg": [float(a) for a in self.alpha_deg],
            "omega": [float(w) for w in self.omega],
            "components": {k: {c: np.round(v[c], 6).tolist() for c in COEFFS} for k, v in self.components.items()},
            "configurations": {
                k: {c: np.round(v[c], 6).tolist() for c in COEFFS} for k, v in self.configurations.items()
            },
        }

    def to_csv_rows(self) -> list[dict]:
        rows = []
        for kind, group in (("component", self.components), ("configuration", self.configurations)):
            for code, co in group.items():
                for c in COEFFS:
                    for i, a in enumerate(self.alpha_deg):
                        for j, w in enumerate(self.omega):
                            rows.append(
                                {
                                    "tail": self.tail,
                                    "kind": kind,
                                    "code": code,
                                    "coefficient": c,
                                    "alpha_deg": float(a),
                                    "omega": float(w),
                                    "value": float(co[c][i, j]),
                                }
                            )
        return rows


def spin_tables(
    ap: SpinAirplane,
    tail: int,
    alpha_deg=TABLE_ALPHA_DEG,
    omega=TABLE_OMEGA,
    strips: int | None = None,
    configs=tuple(CONFIGURATIONS),
) -> SpinTables:
    """All components and build-ups on the grid alpha_deg x omega (right spin for omega > 0)."""
    a = np.asarray(alpha_deg, float)
    w = np.asarray(omega, float)
    comps = components(ap, tail, np.radians(a)[:, None], w[None, :], strips=strips)
    confs = {c: configuration(comps, c) for c in configs}
    return SpinTables(tail=tail, alpha_deg=a, omega=w, components=comps, configurations=confs)
