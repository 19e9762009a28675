"""The optional members of the aero- and mass-model protocols: a model written in Python that
leaves them out flies exactly as one that declares their defaults, and the package's models
declare their own values at construction."""

from __future__ import annotations

import dataclasses

import numpy as np

from flightdyn.aero.base import AeroModelBase, aero_member


class _Wrapped:
    """A Python aero model answering only ``reference`` and ``coefficients`` (the wrapped
    model's values)."""

    def __init__(self, model):
        self.model = model
        self.reference = model.reference

    def coefficients(self, flow, controls):
        return self.model.coefficients(flow, controls)


class _WrappedWithDefaults(AeroModelBase, _Wrapped):
    """The same model, deriving the protocol's declared defaults."""


def test_a_model_without_the_optional_members_flies_as_one_with_their_defaults(navion):
    from flightdyn.analysis.trim import trim
    from flightdyn.dynamics import evaluate

    t = trim(navion, 50.0, 1000.0)
    x = np.stack([t.state, t.state * [1, 1, 1, 1.1, 1, 1.2, 0.05, -0.03, 0.02, 1, 0, 0, 0]])
    bare = dataclasses.replace(navion, aero=_Wrapped(navion.aero))
    declared = dataclasses.replace(navion, aero=_WrappedWithDefaults(navion.aero))
    a = evaluate(0.0, x, t.controls, bare).xdot
    b = evaluate(0.0, x, t.controls, declared).xdot
    assert np.array_equal(a, b)
    assert aero_member(bare.aero, "uses_alpha_dot") is True
    assert aero_member(bare.aero, "a_stall_pos") == np.inf
    assert aero_member(bare.aero, "config_ranges")() is None


def test_bundled_models_declare_their_values():
    from flightdyn.io.files import load_aircraft

    navion = load_aircraft("navion")
    d = navion.aero.d
    assert navion.aero.uses_alpha_dot == bool(d.CLad or d.Cmad)
    uav = load_aircraft("vlm-uav")
    # the model: vlm aero model keeps the lattice solution its derivatives come from
    res = uav.aero.vlm_result
    assert uav.aero.d.CLa == res.derivatives["CLa"] and uav.aero.d.Cmq == res.derivatives["Cmq"]
    assert uav.aero.uses_alpha_dot is True  # the derivative model's default
