"""The thesis data bundled with the package (``flightdyn/data/morphing``, provenance in its
README.md): Tables 3-1, 3-7 and 3-8 of Grant, *Modeling and Dynamic Analysis of a Multi-Joint
Morphing Aircraft*, M.S. thesis, University of Florida, 2009, as restored from a damaged text."""

from __future__ import annotations

import csv
from functools import lru_cache
from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "data" / "morphing"
INCH = 0.0254
GRAM = 1e-3
G_IN2 = GRAM * INCH**2  # 1 g in^2 = 6.4516e-7 kg m^2

#: the six fixed elements (their names in both tables' CSVs)
FIXED = ("battery", "fuselage", "motor", "tail boom", "vertical tail", "horizontal tail")


def _read_csv(name: str) -> list[dict]:
    with (DATA / name).open(encoding="utf-8", newline="") as fh:
        return [row for row in csv.DictReader(fh) if row.get("element") or row.get("quantity")]


@lru_cache(maxsize=None)
def table_3_7() -> dict[str, float]:
    """The element masses of the thesis's Table 3-7 (restored).

    Returns
    -------
    dict of str to float
        Element -> mass [kg].

    Examples
    --------
    >>> from flightdyn.morphing.data import table_3_7
    >>> round(table_3_7()["battery"], 3)
    0.13
    """
    out = {}
    for row in _read_csv("table3_7_point_masses.csv"):
        if row["quantity"] == "mass" and row["unit"] == "g":
            out[row["element"]] = float(row["value"]) * GRAM
    return out


@lru_cache(maxsize=None)
def table_3_8(which: str = "corrected") -> dict[str, dict[str, float]]:
    """The rows of the thesis's Table 3-8 in the table's own units and frame (in, g in^2; X aft, Z up).

    Parameters
    ----------
    which : {'corrected', 'printed', 'recomputed'}, optional
        ``'printed'``: the restored printed cells; ``'recomputed'``: each cell from the row's
        mass and centroid by the point-mass formulas; ``'corrected'``: printed, except the
        one cell flagged low, the battery's Ixz (-568.75 for the printed -596).

    Returns
    -------
    dict
        Element -> {X, Y, Z, Ixx, Iyy, Izz, Ixy, Ixz, Iyz}.

    Raises
    ------
    ValueError
        For another ``which``.

    Examples
    --------
    >>> from flightdyn.morphing.data import table_3_8
    >>> table_3_8()["battery"]["Ixz"], table_3_8("printed")["battery"]["Ixz"]
    (-568.75, -596.0)
    """
    if which not in ("printed", "recomputed", "corrected"):
        raise ValueError(f"which={which!r}: expected 'printed', 'recomputed' or 'corrected'")
    out: dict[str, dict[str, float]] = {}
    for row in _read_csv("table3_8_element_inertias.csv"):
        use_rec = which == "recomputed" or (which == "corrected" and row["confidence"] == "low")
        out.setdefault(row["element"], {})[row["quantity"]] = float(row["recomputed" if use_rec else "value"])
    return out


@lru_cache(maxsize=None)
def table_3_1() -> dict[tuple[float, float], dict[str, float]]:
    """The reference geometry of the thesis's Table 3-1 (restored).

    Returns
    -------
    dict
        (inboard, outboard) sweep [deg] -> ``span`` [m], ``chord`` [m], ``area`` [m^2] of the
        seven symmetric configurations with the outboard at twice the inboard.

    Examples
    --------
    >>> from flightdyn.morphing.data import table_3_1
    >>> sorted(table_3_1())[:2]
    [(-15.0, -30.0), (-10.0, -20.0)]
    """
    scale = {"reference span": ("span", 0.01), "reference chord": ("chord", 0.01), "reference area": ("area", 1e-4)}
    out: dict[tuple[float, float], dict[str, float]] = {}
    for row in _read_csv("table3_1_reference_geometry.csv"):
        key = (float(row["inboard_sweep_deg"]), float(row["outboard_sweep_deg"]))
        name, f = scale[row["quantity"]]
        out.setdefault(key, {})[name] = float(row["value"]) * f
    return out


@lru_cache(maxsize=None)
def inertia_derived() -> dict[str, float]:
    """The numeric rows of ``inertia_derived.csv``.

    Returns
    -------
    dict of str to float
        Quantity -> value in its unit.
    """
    out = {}
    for row in _read_csv("inertia_derived.csv"):
        try:
            out[row["quantity"]] = float(row["value"])
        except ValueError:
            pass
    return out
