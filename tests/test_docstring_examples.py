"""The usage examples in the docstrings run and print what they say (doctest on the
installed package, so a stale example fails here)."""

import doctest
import importlib
import pkgutil

import pytest

import flightdyn


def _modules():
    """Modules whose docstrings hold at least one example (the package's own docstring too)."""
    names = ["flightdyn"]
    for mod in pkgutil.walk_packages(flightdyn.__path__, "flightdyn."):
        if ".cli" in mod.name or mod.name.endswith("derive_inputs"):
            continue
        module = importlib.import_module(mod.name)
        tests = doctest.DocTestFinder().find(module)
        if any(t.examples for t in tests):
            names.append(mod.name)
    return names


@pytest.mark.parametrize("name", _modules())
def test_docstring_examples(name):
    module = importlib.import_module(name)
    failures, _ = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert failures == 0
