"""Agreement with the solid cells of the reconstructed TM-4009 Tables II-VI.

Tolerances (flightdyn.aero.spin.validation, decided from what each cell depends on): 0.005 +
5 % for cells that follow from geometry and the model equations (McCormick increments, fin
moments given the side force, secondary flow), 0.02 + 10 % for cells that depend on a
reconstructed input curve (section data, body cross-flow data, fitted shielded area).
Cells used to build inputs are not counted; the known, explained disagreements are listed in
validation.KNOWN_DISAGREEMENTS and discussed in docs/validation/tm4009.md.
"""

from __future__ import annotations

import pytest

from flightdyn.aero.spin import load_spin_airplane
from flightdyn.aero.spin.validation import compare, known_disagreement


@pytest.fixture(scope="module")
def cells():
    return compare(load_spin_airplane("model-a"))


def test_solid_cells_agree_within_tolerance(cells):
    solid = [c for c in cells if c.confidence == "high" and c.role == "validation"]
    assert len(solid) > 600
    bad = [c for c in solid if not c.within and known_disagreement(c) is None]
    msg = "\n".join(
        f"Table {c.table} {c.code} a={c.alpha_deg} w={c.omega}: paper {c.paper} ours {c.ours:.4f} "
        f"(tol {c.tolerance:.4f})"
        for c in bad
    )
    assert not bad, msg


def test_known_disagreements_are_a_small_part(cells):
    solid = [c for c in cells if c.confidence == "high" and c.role == "validation"]
    excused = [c for c in solid if known_disagreement(c) is not None]
    assert len(excused) <= 0.1 * len(solid)


def test_inputs_reproduce_their_anchor_cells(cells):
    """Cells the inputs were built from come back (checks the recovery, not the theory)."""
    for c in cells:
        if c.role == "input" and c.confidence == "high":
            assert abs(c.diff) <= 0.005 + 0.05 * abs(c.paper), (c.table, c.code, c.alpha_deg, c.omega)
