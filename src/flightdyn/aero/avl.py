"""AVL geometry files: this path gives the names of :mod:`flightdyn.aero.vlm.avl`."""

from .vlm.avl import geometry_from_mapping, load_geometry, read_avl

__all__ = ["geometry_from_mapping", "load_geometry", "read_avl"]
