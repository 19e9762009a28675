"""The peer codes the tests and benchmarks compare against (AVL through optvl, JSBSim):
keeping them usable across virtual environments.

optvl loads a private copy of its compiled AVL for each solver; on Linux that copy finds its
bundled libraries through a fixed link, ``/tmp/optvl.libs``, which optvl creates once, pointing
into the environment that first ran it, and never updates (optvl 2.5, ``optvl/MExt.py``).  When
that environment is deleted the link dangles, optvl's next attempt to create it fails with
``FileExistsError``, and every ``OVLSolver()`` of every later environment fails;
when it points into another live environment, AVL runs with that environment's libraries.
:func:`ensure_optvl_libs` points the link at this environment's libraries first.
"""

from __future__ import annotations

import importlib.util
import os
import platform

#: the link optvl's loader uses on Linux (fixed in optvl 2.5)
OPTVL_LIBS_LINK = "/tmp/optvl.libs"


def ensure_optvl_libs() -> bool:
    """Point ``/tmp/optvl.libs`` at this environment's optvl libraries (Linux only).

    Returns True when the link is (now) right or not needed, False when it could not be fixed
    (a real folder in its place, or no permission); optvl then fails as it would have.
    """
    if platform.system() != "Linux":
        return True
    spec = importlib.util.find_spec("optvl")
    if spec is None or not spec.submodule_search_locations:
        return True
    src = os.path.realpath(os.path.join(list(spec.submodule_search_locations)[0], "..", "optvl.libs"))
    if not os.path.isdir(src):
        return True
    link = OPTVL_LIBS_LINK
    if os.path.islink(link):
        if os.path.realpath(link) == src:
            return True
        try:
            os.unlink(link)
        except OSError:
            return False
    elif os.path.exists(link):
        return os.path.realpath(link) == src
    try:
        os.symlink(src, link)
    except FileExistsError:
        return os.path.realpath(link) == src
    except OSError:
        return False
    return True
