"""Shared fixtures: bundled aircraft and a zero-aerodynamics airframe for conservation tests."""

from __future__ import annotations

import os
import re

import numpy as np
import pytest

from flightdyn.aero.base import AeroCoefficients, Reference
from flightdyn.aircraft import Aircraft
from flightdyn.peers import ensure_optvl_libs

ensure_optvl_libs()  # optvl's fixed library link may point into a deleted environment

#: with FLIGHTDYN_REQUIRE_PEERS=1 (set by .ci/run) a test skipped because a peer code is missing
#: fails instead: the cross-checks against AVL, JSBSim and python-control must run in CI
_PEER = re.compile(r"optvl|AVL|jsbsim|JSBSim|python-control|\bcontrol\b")


def _peer_skip_fails(rep) -> None:
    if os.environ.get("FLIGHTDYN_REQUIRE_PEERS") == "1" and rep.skipped and not hasattr(rep, "wasxfail"):
        reason = str(rep.longrepr[-1] if isinstance(rep.longrepr, tuple) else rep.longrepr)
        if _PEER.search(reason):
            rep.outcome = "failed"
            rep.longrepr = f"a peer code is missing (FLIGHTDYN_REQUIRE_PEERS=1): {reason}"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    _peer_skip_fails(outcome.get_result())


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    outcome = yield
    _peer_skip_fails(outcome.get_result())


class NoAero:
    """An aero model that produces nothing: isolates rigid-body mechanics and gravity."""

    uses_alpha_dot = False

    def __init__(self):
        self.reference = Reference(1.0, 1.0, 1.0)

    def coefficients(self, flow, controls):
        z = np.zeros(np.shape(flow.V))
        return AeroCoefficients(z, z, z, z, z, z)


def bare_body(mass_model, compiled: bool = True) -> Aircraft:
    """A body with no aerodynamic force at all.  ``compiled=True`` uses an all-zero
    derivative model (runs on the compiled RK4 path), else the generic :class:`NoAero`."""
    from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives

    ref = Reference(1.0, 1.0, 1.0)
    aero = DerivativeModel(StabilityDerivatives(), ref) if compiled else NoAero()
    return Aircraft(name="bare body", reference=ref, mass=mass_model, aero=aero)


@pytest.fixture(scope="session")
def navion_textbook():
    from flightdyn.io.files import load_aircraft

    return load_aircraft("navion-textbook")


@pytest.fixture(scope="session")
def navion():
    from flightdyn.io.files import load_aircraft

    return load_aircraft("navion")
