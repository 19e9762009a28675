"""TM-4009 strip-theory aerodynamics of a steadily spinning light airplane.

Usage::

    from flightdyn.aero.spin import load_spin_airplane, spin_tables
    ap = load_spin_airplane("model-a")
    t = spin_tables(ap, tail=4)               # Tables II-VI layout, all components and build-ups
    t.configurations["BWHV"]["Cn"]            # [alpha, omega], right spin, body axes, wing reference

Modules: :mod:`.wing` (eqs. 1-12), :mod:`.rotational_flow` (McCormick, eqs. 13-15, 44-45),
:mod:`.body` (eqs. 19-38), :mod:`.htail` (39-45), :mod:`.vtail` (49-72), :mod:`.buildup`
(73-80), :mod:`.geometry` (file format), :mod:`.derive_inputs` (how the input tables were made),
:mod:`.validation` (comparison with the paper's tables).
"""

from .buildup import COMPONENTS, CONFIGURATIONS, SpinTables, components, configuration, spin_tables  # noqa: F401
from .geometry import SpinAirplane, load_spin_airplane  # noqa: F401
