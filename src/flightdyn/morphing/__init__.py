"""The multi-joint variable-sweep morphing MAV of D. T. Grant, *Modeling and Dynamic
Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis, University of Florida, 2009:
geometry, mass model and vortex-lattice aerodynamics at any sweep set, and the vehicle as an
aircraft over its configuration space (docs/morphing.md).

The vehicle itself is the bundled file ``morphing-mav`` (``examples/morphing_mav.yaml``);
:func:`load_vehicle` reads a variant (heavier wings, another joint layout) from a copy.
Command line: ``flightdyn geometry morphing-mav --config 0,0,15,15``,
``flightdyn mass morphing-mav --config 0,0,15,15 --rates 0,0,20,20`` and
``flightdyn trim morphing-mav --speed 22 --altitude 50 --config 0,0,15,15``.

Examples
--------
>>> import math
>>> from flightdyn.morphing import (CONFIG_NAMES, build_aircraft, lattice_geometry, mass_model, planform,
...                                 reference, thesis_modes, vehicle)
>>> mu = [0.0, 0.0, math.radians(15), math.radians(15)]   # mu1..mu4 [rad], + swept back
>>> p = planform(vehicle(), mu)           # joints, pieces, outline; p.span, p.chord, p.area (SI)
>>> geom = lattice_geometry(mu)           # flightdyn.aero.vlm.Geometry for VortexLattice
>>> s = mass_model().state(0.0, dict(zip(CONFIG_NAMES, mu)), {"mu3": 0.2})    # mass, cg, I, I_dot
>>> round(reference(vehicle(), [0, 0, 0, 0])["span"], 3)
0.804
>>> ac = build_aircraft()                 # mu1..mu4, table at 15 deg (cached on disk); or family="dive"
>>> tr, ss, ma = thesis_modes(ac)         # 0/0/15/15 trimmed on 2 N, Nelson's states, the modes
"""

from __future__ import annotations

from .aero import FAMILIES, ProfileDrag, common_reference, configuration_model, family_model, rescale, table_model
from .aircraft import REPRESENTATIVE, build as build_aircraft, config_for, nelson_state_space, thesis_modes, thesis_trim
from .lattice import avl_text, lattice_geometry, write_avl
from .mass import fixed_elements, fixed_elements_model, mass_model, mass_properties, reference_cg, wing_sections
from .planform import Planform, planform, reference
from .vehicle import (
    CONFIG_MEANING,
    CONFIG_NAMES,
    Vehicle,
    config_specs,
    load_vehicle,
    parse_config,
    parse_rates,
    vehicle,
)

__all__ = [
    "CONFIG_MEANING",
    "CONFIG_NAMES",
    "FAMILIES",
    "Planform",
    "ProfileDrag",
    "REPRESENTATIVE",
    "Vehicle",
    "avl_text",
    "build_aircraft",
    "common_reference",
    "config_for",
    "config_specs",
    "configuration_model",
    "family_model",
    "fixed_elements",
    "fixed_elements_model",
    "lattice_geometry",
    "load_vehicle",
    "mass_model",
    "mass_properties",
    "nelson_state_space",
    "parse_config",
    "parse_rates",
    "planform",
    "reference",
    "reference_cg",
    "rescale",
    "table_model",
    "thesis_modes",
    "thesis_trim",
    "vehicle",
    "wing_sections",
    "write_avl",
]
