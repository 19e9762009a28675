"""YAML for user files: PyYAML's safe loader, refusing a key written twice in one mapping.

Plain ``yaml.safe_load`` keeps the last of two equal keys and says nothing, so a derivative
written twice (``Cma: -0.683`` and, forty lines below, ``Cma: 0.2``) silently flies the
second one.  :func:`load_yaml` raises :class:`~flightdyn.errors.InputError` naming the file,
the dotted key path and both line numbers instead.  Merge keys (``<<: *base``) keep their
YAML meaning: a key written next to a merge overrides the merged one, which is not a
duplicate.  Only PyYAML is imported (no pydantic), so geometry readers can use it cheaply.
"""

from __future__ import annotations

from typing import Any

import yaml
from yaml.nodes import MappingNode, ScalarNode, SequenceNode

from ..errors import InputError

_MERGE = "tag:yaml.org,2002:merge"


def _key_text(node) -> str:
    return str(node.value) if isinstance(node, ScalarNode) else f"<{node.tag.rsplit(':', 1)[-1]} key>"


def _check(node, file: str, path: str, seen_nodes: set) -> None:
    if id(node) in seen_nodes:  # an alias met again (or a recursive structure)
        return
    seen_nodes.add(id(node))
    if isinstance(node, MappingNode):
        first: dict[tuple, int] = {}
        for key_node, value_node in node.value:
            if key_node.tag == _MERGE:
                continue
            name = _key_text(key_node)
            here = f"{path}.{name}" if path else name
            if isinstance(key_node, ScalarNode):
                ident = (key_node.tag, key_node.value)
                line = key_node.start_mark.line + 1
                if ident in first:
                    raise InputError(
                        f"{file}: key '{here}' is written twice (line {first[ident]} and line {line}); "
                        f"YAML would keep the second silently: keep one",
                        file=file,
                        field=here,
                        value=f"lines {first[ident]} and {line}",
                        expected="each key once in its mapping",
                    )
                first[ident] = line
            _check(value_node, file, here, seen_nodes)
    elif isinstance(node, SequenceNode):
        for i, item in enumerate(node.value):
            _check(item, file, f"{path}[{i}]", seen_nodes)


def load_yaml(text: str, file: str = "input") -> Any:
    """Parse one YAML document like ``yaml.safe_load``; a mapping key written twice raises
    :class:`~flightdyn.errors.InputError` (file, key path, both lines).  Syntax errors are
    PyYAML's ``yaml.YAMLError``, as from ``safe_load``.

    >>> load_yaml("a: 1\\nb: {c: 2}\\n")
    {'a': 1, 'b': {'c': 2}}
    >>> load_yaml("CLa: 4.4\\nCma: -0.7\\nCma: 0.2\\n", "plane.yaml")
    Traceback (most recent call last):
    ...
    flightdyn.errors.InputError: plane.yaml: key 'Cma' is written twice (line 2 and line 3); ...
    """
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check(node, str(file), "", set())
        return loader.construct_document(node)
    finally:
        loader.dispose()
